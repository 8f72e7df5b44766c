/* Reading a resolved scene (resolved.h). The writer is the generator, which checked the scene's
 * rules on its exact values; but a resolved file may also be edited by hand or cut short, and it
 * is all the command reads, so the rules are checked again here on the doubles it holds: the
 * syntax, every key once, the counts, finite numbers, the names (identifiers, known methods and
 * real types, each once), the body and gains' domain, a unit quaternion, dt, t_end and steps. The
 * bounds both readers apply are scene_limits.h's. */
#define _POSIX_C_SOURCE 200809L /* newlocale, uselocale (cnumber.h) */
#include "resolved.h"
#include "cnumber.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sok3/attitude.h"
#include "sok3/stepper.h"

enum { KEY_FORMAT, KEY_NAME, KEY_MODEL, KEY_DESCRIPTION, KEY_INERTIA, KEY_GAINS, KEY_PI0, KEY_ATTITUDE0, KEY_DT, KEY_T_END,
       KEY_STEPS, KEY_DYNAMICS, KEY_ATTITUDE, KEY_PRECISION, NKEYS };
static const char *const keys[NKEYS] = {"format", "name", "model", "description", "inertia", "gains", "pi0", "attitude0",
                                        "dt", "t_end", "steps", "dynamics", "attitude", "precision"};

int resolved_numbers(const char *v, double *out, int n)
{
    char *end;
    for (int i = 0; i < n; ++i) {
        out[i] = sok3_c_strtod(v, &end);
        if (end == v || !isfinite(out[i])) return 0;
        v = end;
    }
    return strspn(v, " \t") == strlen(v);
}

/* A blank-separated list of method names; bits into *bits, the first into *first. */
static const char *methods(char *v, int dynamics, unsigned *bits, unsigned *first)
{
    unsigned these = 0;
    for (char *w = strtok(v, " \t"); w; w = strtok(NULL, " \t")) {
        const sok3_stepper *st = dynamics ? sok3_stepper_find(w) : NULL;
        const sok3_attitude_method *am = dynamics ? NULL : sok3_attitude_find(w);
        unsigned bit = st ? st->method : am ? am->method : 0;
        if (!bit) return "unknown method name";
        if (these & bit) return "a method named twice";
        if (first && !*first) *first = bit;
        these |= bit;
    }
    *bits |= these;
    return NULL;
}

/* run.precision's names (not needed to run: the real types the kernels were generated for),
 * "double" first as sok3gen writes it, none twice. */
static const char *precisions(char *v)
{
#define SOK3_NAME_(name) #name,
    static const char *const names[] = {SOK3_PRECISIONS(SOK3_NAME_)};
#undef SOK3_NAME_
    enum { N = sizeof names / sizeof names[0] };
    int seen[N] = {0}, count = 0;
    for (char *w = strtok(v, " \t"); w; w = strtok(NULL, " \t"), ++count) {
        int i = 0;
        while (i < N && strcmp(names[i], w) != 0) ++i;
        if (i == N) return "unknown real type";
        if (seen[i]++) return "a real type named twice";
        if (count == 0 && i != 0) return "expected double first";
    }
    return count ? NULL : "expected double first";
}

const char *resolved_identifier(const char *v, int reserved, char out[SOK3_MAX_IDENTIFIER + 1])
{
    static const char letters[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_";
    const size_t n = strlen(v);
    /* (an identifier is a path component: the ensemble's output folder, out/ensemble/NAME) */
    if (!n || n > SOK3_MAX_IDENTIFIER || !strchr(letters, v[0]) ||
        strspn(v, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_0123456789") != n)
        return "expected a C identifier of at most " SOK3_STR_(SOK3_MAX_IDENTIFIER) " characters";
    if (reserved && strcmp(v, SOK3_RESERVED_MODEL) == 0) return "\"" SOK3_RESERVED_MODEL "\" is reserved for the parametric model";
    memcpy(out, v, n + 1);
    return NULL;
}

const char *resolved_text(const char *v, char out[SOK3_MAX_DESCRIPTION + 1])
{
    size_t k = 0;
    for (; *v; ++v) {
        char c = *v;
        if (c == '\\') {
            ++v;
            if (*v == 'x' && isxdigit((unsigned char)v[1]) && isxdigit((unsigned char)v[2])) {
                char hex[3] = {v[1], v[2], 0};
                c = (char)strtol(hex, NULL, 16);
                v += 2;
            } else {
                c = *v == '\\' ? '\\' : *v == 'n' ? '\n' : *v == 'r' ? '\r' : *v == 't' ? '\t' : 0;
            }
            if (!c) return "bad escape or longer than " SOK3_STR_(SOK3_MAX_DESCRIPTION) " bytes";
        }
        if (k == SOK3_MAX_DESCRIPTION) return "bad escape or longer than " SOK3_STR_(SOK3_MAX_DESCRIPTION) " bytes";
        out[k++] = c;
    }
    out[k] = '\0';
    return NULL;
}

int resolved_body(const double inertia[3])
{
    const double *I = inertia;
    if (!(I[2] > 0 && I[1] > I[2] && I[0] > I[1])) return RESOLVED_ORDER;
    if (!(I[1] + I[2] >= I[0])) return RESOLVED_TRIANGLE;
    return 0;
}

int resolved_unit_gain(const double gains[3])
{
    for (int i = 0; i < 3; ++i)
        if (gains[i] == 1) return i + 1;
    return 0;
}

/* The checks of a line's numbers beyond their count (the rules of docs/scene-format.md,
 * "Validation, in order", on the doubles): NULL, or why not; why[] holds a message made here. A
 * rule sok3gen's exact values met can fail once they are rounded (I1 = I2 + 1e-20, a subnormal
 * dt): such a reason says "(in double)". */
static const char *numbers_rule(int k, const resolved_scene *s, char *why, size_t size)
{
    if (k == KEY_INERTIA) {
        const int b = resolved_body(s->inertia);
        if (b == RESOLVED_ORDER) return "require I1 > I2 > I3 > 0 (in double)";
        if (b == RESOLVED_TRIANGLE) return "triangle inequality I2 + I3 >= I1 violated (in double)";
    } else if (k == KEY_GAINS) {
        const int g = resolved_unit_gain(s->gains);
        if (g) {
            snprintf(why, size, "eps%d = 1 (in double) makes I%d (1 - eps%d) = 0, so H (eq. 8) is undefined", g, g, g);
            return why;
        }
    } else if (k == KEY_ATTITUDE0) {
        const double *q = s->attitude0;
        const double norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (!(fabs(norm - 1) <= SOK3_UNIT_TOLERANCE)) {
            snprintf(why, size, "require a unit quaternion, got norm %.17g", norm);
            return why;
        }
    } else if ((k == KEY_DT || k == KEY_T_END) && !(k == KEY_DT ? s->dt > 0 : s->t_end > 0)) {
        return "expected a positive number";
    }
    return NULL;
}

int resolved_scene_parse(const char *text, const char *path, resolved_scene *out, char *message, size_t size)
{
    memset(out, 0, sizeof *out);
    int seen[NKEYS] = {0}, line = 0;
    const char *why = NULL, *key = "";
    char buf[4096]; /* the longest line sok3gen writes: "description = " and 511 bytes as \xNN */
    char made[256]; /* a reason with numbers in it */
    for (const char *p = text; *p && !why;) {
        size_t n = strcspn(p, "\n");
        ++line;
        key = "";
        if (n >= sizeof buf) {
            why = "line too long";
            break;
        }
        memcpy(buf, p, n);
        buf[n] = '\0';
        p += n + (p[n] == '\n');
        if (buf[0] == '#' || buf[0] == '\0') continue;
        char *eq = strstr(buf, " = ");
        if (!eq) {
            why = "expected KEY = VALUE";
            break;
        }
        *eq = '\0';
        char *v = eq + 3;
        key = buf;
        int k = 0;
        while (k < NKEYS && strcmp(keys[k], key) != 0) ++k;
        if (k == NKEYS) {
            why = "unknown key";
        } else if (seen[k]) {
            why = "given twice";
        } else if (k == KEY_FORMAT) {
            if (strcmp(v, "1") != 0) why = "unknown format (this sok3 reads format 1)";
        } else if (k == KEY_NAME || k == KEY_MODEL) {
            why = resolved_identifier(v, 1, k == KEY_NAME ? out->name : out->model);
        } else if (k == KEY_DESCRIPTION) {
            why = resolved_text(v, out->description);
        } else if (k == KEY_STEPS) {
            char *end;
            errno = 0;
            out->steps = strtoll(v, &end, 10);
            if (end == v || *end || out->steps < 1 || errno == ERANGE) why = "expected a positive integer of at most 2^63 - 1";
        } else if (k == KEY_DYNAMICS || k == KEY_ATTITUDE) {
            why = methods(v, k == KEY_DYNAMICS, &out->methods, k == KEY_DYNAMICS ? &out->first_dynamics : NULL);
        } else if (k == KEY_PRECISION) {
            why = precisions(v);
        } else {
            double *dst[] = {out->inertia, out->gains, out->pi0, out->attitude0, &out->dt, &out->t_end};
            static const int count[] = {3, 3, 3, 4, 1, 1};
            if (!resolved_numbers(v, dst[k - KEY_INERTIA], count[k - KEY_INERTIA])) why = "expected finite numbers";
            else why = numbers_rule(k, out, made, sizeof made);
        }
        if (k < NKEYS && !seen[k]) seen[k] = line;
    }
    for (int k = 0; k < NKEYS && !why; ++k)
        if (!seen[k] && k != KEY_STEPS) {
            key = keys[k];
            why = "missing (the file is not complete: write it again with sok3gen --resolve)";
            line = 0;
        }
    if (!why && !out->first_dynamics) {
        key = keys[KEY_DYNAMICS];
        why = "no dynamics method";
        line = seen[KEY_DYNAMICS];
    }
    /* steps is t_end / dt, exactly (sok3gen); the doubles' ratio is within a few roundings of it */
    if (!why && seen[KEY_STEPS] && !(fabs(out->t_end / out->dt - (double)out->steps) <= 1e-12 * (double)out->steps)) {
        key = keys[KEY_STEPS];
        snprintf(made, sizeof made, "not t_end / dt = %.17g (in double)", out->t_end / out->dt);
        why = made;
        line = seen[KEY_STEPS];
    }
    if (!why) return 0;
    if (line && !*key)
        snprintf(message, size, "%s:%d: %s", path, line, why);
    else if (line)
        snprintf(message, size, "%s:%d: %s: %s", path, line, key, why);
    else
        snprintf(message, size, "%s: %s: %s", path, key, why);
    return 1;
}
