/* sok3 paper: the template language of report.md.in (template.h). */
#define _POSIX_C_SOURCE 200809L
#include "template.h"

#include <stdlib.h>
#include <string.h>

enum kind { K_DOUBLE, K_LDOUBLE, K_LONG, K_BOOL, K_TEXT };

typedef struct var {
    const char *name;
    enum kind kind;
    union {
        double d;
        long double ld;
        long l;
        int b;
        char *s;
    } v;
} var;

struct tpl {
    var *vars;
    size_t n, cap;
    int oom;
};

tpl *tpl_new(void) { return calloc(1, sizeof(tpl)); }

void tpl_free(tpl *t)
{
    if (!t) return;
    for (size_t i = 0; i < t->n; ++i)
        if (t->vars[i].kind == K_TEXT) free(t->vars[i].v.s);
    free(t->vars);
    free(t);
}

/* The slot for name, emptied (NULL after an allocation failure, remembered in t). */
static var *slot(tpl *t, const char *name, enum kind kind)
{
    var *v = NULL;
    for (size_t i = 0; i < t->n && !v; ++i)
        if (!strcmp(t->vars[i].name, name)) v = &t->vars[i];
    if (v) {
        if (v->kind == K_TEXT) free(v->v.s);
    } else {
        if (t->n == t->cap) {
            const size_t cap = t->cap ? 2 * t->cap : 64;
            var *grown = realloc(t->vars, cap * sizeof *grown);
            if (!grown) {
                t->oom = 1;
                return NULL;
            }
            t->vars = grown;
            t->cap = cap;
        }
        v = &t->vars[t->n++];
        v->name = name;
    }
    v->kind = kind;
    return v;
}

void tpl_double(tpl *t, const char *name, double x)
{
    var *v = slot(t, name, K_DOUBLE);
    if (v) v->v.d = x;
}

void tpl_ldouble(tpl *t, const char *name, long double x)
{
    var *v = slot(t, name, K_LDOUBLE);
    if (v) v->v.ld = x;
}

void tpl_long(tpl *t, const char *name, long x)
{
    var *v = slot(t, name, K_LONG);
    if (v) v->v.l = x;
}

void tpl_bool(tpl *t, const char *name, int x)
{
    var *v = slot(t, name, K_BOOL);
    if (v) v->v.b = x != 0;
}

void tpl_text_own(tpl *t, const char *name, char *s)
{
    var *v = s ? slot(t, name, K_TEXT) : NULL;
    if (v) {
        v->v.s = s;
    } else {
        free(s);
        t->oom = 1;
    }
}

void tpl_text(tpl *t, const char *name, const char *s)
{
    const size_t n = strlen(s) + 1;
    char *copy = malloc(n);
    if (copy) memcpy(copy, s, n);
    tpl_text_own(t, name, copy);
}

static const var *lookup(const tpl *t, const char *name, size_t len)
{
    for (size_t i = 0; i < t->n; ++i)
        if (strlen(t->vars[i].name) == len && !strncmp(t->vars[i].name, name, len)) return &t->vars[i];
    return NULL;
}

static const char *find(const char *s, const char *end, const char *pat)
{
    for (; s + 1 < end; ++s)
        if (s[0] == pat[0] && s[1] == pat[1]) return s;
    return NULL;
}

static size_t name_len(const char *s, const char *end)
{
    size_t n = 0;
    while (s + n < end && (s[n] == '_' || (s[n] >= 'a' && s[n] <= 'z') || (s[n] >= 'A' && s[n] <= 'Z') ||
                           (s[n] >= '0' && s[n] <= '9')))
        ++n;
    return n;
}

/* One printf conversion "%[flags][width][.prec][L|l]conv" fitting the value's kind, into buf. */
static int conversion(const char *s, size_t n, enum kind kind, char *buf, size_t nbuf)
{
    if (n < 2 || n >= nbuf || s[0] != '%') return 0;
    size_t i = 1;
    while (i < n && strchr("-+ 0#", s[i])) ++i;
    while (i < n && s[i] >= '0' && s[i] <= '9') ++i;
    if (i < n && s[i] == '.') {
        ++i;
        while (i < n && s[i] >= '0' && s[i] <= '9') ++i;
    }
    char length = 0;
    if (i < n && (s[i] == 'L' || s[i] == 'l')) length = s[i++];
    if (i + 1 != n) return 0;
    const char conv = s[i];
    const int real = conv && strchr("fFeEgG", conv) != NULL;
    const int fits = (kind == K_DOUBLE && !length && real) || (kind == K_LDOUBLE && length == 'L' && real) ||
                     (kind == K_LONG && length == 'l' && conv == 'd') || (kind == K_TEXT && !length && conv == 's');
    if (!fits) return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    return 1;
}

static size_t line_of(const char *text, const char *at)
{
    size_t line = 1;
    for (const char *p = text; p < at; ++p) line += *p == '\n';
    return line;
}

enum { MAXDEPTH = 16 };

int tpl_render(FILE *f, const char *text, size_t len, const tpl *t, char *err, size_t nerr)
{
    const char *const end = text + len;
    struct {
        int parent, value, in_else;
        const char *at;
    } stack[MAXDEPTH];
    int depth = 0, emit = 1;
    if (t->oom) {
        snprintf(err, nerr, "out of memory");
        return 0;
    }
    const char *p = text;
    while (p < end) {
        const char *open = find(p, end, "{{");
        if (!open) {
            if (emit) fwrite(p, 1, (size_t)(end - p), f);
            break;
        }
        const char *close = find(open + 2, end, "}}");
        if (!close) {
            snprintf(err, nerr, "line %zu: {{ without }}", line_of(text, open));
            return 0;
        }
        const char *tag = open + 2, *after = close + 2;
        const size_t n = (size_t)(close - tag);
        const int is_if = n > 4 && !strncmp(tag, "#if ", 4), is_else = n == 4 && !strncmp(tag, "else", 4),
                  is_end = n == 3 && !strncmp(tag, "/if", 3), is_comment = n > 0 && tag[0] == '!';
        if (emit) fwrite(p, 1, (size_t)(open - p), f);
        if ((is_if || is_else || is_end || is_comment) && (open == text || open[-1] == '\n') && after < end &&
            *after == '\n')
            ++after; /* a control tag alone on its line takes the line */
        const size_t line = line_of(text, open);
        if (is_if) {
            const char *s = tag + 4;
            const int neg = *s == '!';
            s += neg;
            const size_t k = name_len(s, close);
            const var *v = lookup(t, s, k);
            if (!k || s + k != close) {
                snprintf(err, nerr, "line %zu: {{#if NAME}} or {{#if !NAME}} expected", line);
                return 0;
            }
            if (!v || v->kind != K_BOOL) {
                snprintf(err, nerr, "line %zu: %.*s is not a condition that was set", line, (int)k, s);
                return 0;
            }
            if (depth == MAXDEPTH) {
                snprintf(err, nerr, "line %zu: {{#if}} nested too deep", line);
                return 0;
            }
            stack[depth].parent = emit;
            stack[depth].value = neg ? !v->v.b : v->v.b;
            stack[depth].in_else = 0;
            stack[depth].at = open;
            emit = emit && stack[depth].value;
            ++depth;
        } else if (is_else) {
            if (!depth || stack[depth - 1].in_else) {
                snprintf(err, nerr, "line %zu: {{else}} outside {{#if}}", line);
                return 0;
            }
            stack[depth - 1].in_else = 1;
            emit = stack[depth - 1].parent && !stack[depth - 1].value;
        } else if (is_end) {
            if (!depth) {
                snprintf(err, nerr, "line %zu: {{/if}} without {{#if}}", line);
                return 0;
            }
            emit = stack[--depth].parent;
        } else if (!is_comment) {
            const size_t k = name_len(tag, close);
            if (!k || (tag + k != close && tag[k] != ':')) {
                snprintf(err, nerr, "line %zu: {{NAME}} or {{NAME:%%fmt}} expected", line);
                return 0;
            }
            if (emit) {
                const var *v = lookup(t, tag, k);
                char fmt[16];
                if (!v) {
                    snprintf(err, nerr, "line %zu: %.*s was not set", line, (int)k, tag);
                    return 0;
                }
                if (tag + k == close) {
                    if (v->kind == K_TEXT)
                        fputs(v->v.s, f);
                    else if (v->kind == K_LONG)
                        fprintf(f, "%ld", v->v.l);
                    else {
                        snprintf(err, nerr, "line %zu: %.*s needs a format, {{%.*s:%%...}}", line, (int)k, tag,
                                 (int)k, tag);
                        return 0;
                    }
                } else if (!conversion(tag + k + 1, n - k - 1, v->kind, fmt, sizeof fmt)) {
                    snprintf(err, nerr, "line %zu: %.*s: not a conversion for its value", line, (int)n, tag);
                    return 0;
                } else if (v->kind == K_DOUBLE) {
                    fprintf(f, fmt, v->v.d);
                } else if (v->kind == K_LDOUBLE) {
                    fprintf(f, fmt, v->v.ld);
                } else if (v->kind == K_LONG) {
                    fprintf(f, fmt, v->v.l);
                } else {
                    fprintf(f, fmt, v->v.s);
                }
            }
        }
        p = after;
    }
    if (depth) {
        snprintf(err, nerr, "line %zu: {{#if}} without {{/if}}", line_of(text, stack[depth - 1].at));
        return 0;
    }
    return 1;
}
