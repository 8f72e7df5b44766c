/* sok3 paper: the small template language of report.md.in.
 *
 * The template is Markdown with tags in double braces:
 *   {{name}}           a text or integer value
 *   {{name:%.3e}}      a number through one printf conversion: f F e E g G for a double, Lf Le Lg
 *                      for a long double, ld for an integer (flags, width and precision allowed)
 *   {{#if name}} ... {{else}} ... {{/if}}
 *                      kept or dropped by a condition (nestable; {{#if !name}} negates); the
 *                      conditions are computed from the measurements by report.c, so a sentence
 *                      that concludes something appears only when the numbers say so
 *   {{! comment }}     dropped
 * A control tag (#if, else, /if, !) that is alone on its line takes the line with it.
 * The values are set by name before rendering. Rendering fails, with the template's line number,
 * on a tag that is not closed, a name that was not set (values: only where rendered; conditions:
 * everywhere), a value of the wrong kind for its conversion, or an unbalanced if. */
#ifndef SOK3_PAPER_TEMPLATE_H
#define SOK3_PAPER_TEMPLATE_H

#include <stddef.h>
#include <stdio.h>

typedef struct tpl tpl;

tpl *tpl_new(void);
void tpl_free(tpl *t);

/* Set a value (names are string literals: they are not copied). Setting a name twice replaces the
 * value. An allocation failure is remembered and reported by tpl_render. */
void tpl_double(tpl *t, const char *name, double v);
void tpl_ldouble(tpl *t, const char *name, long double v);
void tpl_long(tpl *t, const char *name, long v);
void tpl_bool(tpl *t, const char *name, int v);
void tpl_text(tpl *t, const char *name, const char *s);  /* copied */
void tpl_text_own(tpl *t, const char *name, char *s);    /* takes s (malloc'd; NULL: out of memory) */

/* Writes text[0..len) with the tags replaced into f. Returns 1, or 0 with a message (naming the
 * line) in err. */
int tpl_render(FILE *f, const char *text, size_t len, const tpl *t, char *err, size_t nerr);

#endif /* SOK3_PAPER_TEMPLATE_H */
