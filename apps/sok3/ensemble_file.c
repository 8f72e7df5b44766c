/* The reader of the resolved ensemble (ensemble_file.h). sok3gen wrote the text from an ensemble
 * file whose rules it checked on the exact values (generator/scene.cpp, load_ensemble); the text
 * may also be edited by hand, and it is all `sok3 ensemble` reads, so every key is checked again
 * here with those rules, on its doubles, before anything runs: nothing the command does later
 * (a folder named after ensemble.name, a figure per quantity, a percentile per column) meets a
 * value it cannot use. */
#define _POSIX_C_SOURCE 200809L
#include "ensemble_file.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cnumber.h"

#define SOK3_NAME_(name, NAME) #name,
const char *const quantity_names[NQ] = {SOK3_QUANTITIES(SOK3_NAME_)};
#undef SOK3_NAME_
const char *const comp_keys[NCOMP] = {"inertia.1", "inertia.2", "inertia.3", "gains.1",    "gains.2",
                                      "gains.3",   "pi.1",      "pi.2",      "pi.3",       "attitude.1",
                                      "attitude.2", "attitude.3", "attitude.4"};

/* An integer in lo .. hi, nothing else: 1, or 0. */
static int integer(const char *v, long long lo, long long hi, long long *out)
{
    char *end;
    errno = 0;
    *out = strtoll(v, &end, 10);
    return end != v && !*end && !errno && *out >= lo && *out <= hi;
}

/* One component's distribution, KIND absolute|relative and its parameters, with the rules of
 * the ensemble file's inline tables: NULL, or why not. */
static const char *parse_dist(char *v, dist *d)
{
    char *kind = strtok(v, " "), *rel = strtok(NULL, " "), *rest = strtok(NULL, "");
    if (!kind || !rel || (strcmp(rel, "absolute") && strcmp(rel, "relative")))
        return "expected fixed, uniform, normal or list, then absolute or relative, then the parameters";
    d->relative = strcmp(rel, "relative") == 0;
    if (!rest) rest = (char *)"";
    if (strcmp(kind, "fixed") == 0) {
        d->kind = 0;
        return *rest ? "fixed takes no parameters" : NULL;
    }
    if (strcmp(kind, "uniform") == 0 || strcmp(kind, "normal") == 0) {
        d->kind = kind[0] == 'u' ? 1 : 2;
        double x[3];
        if (!resolved_numbers(rest, x, d->kind == 1 ? 2 : 3))
            return d->kind == 1 ? "expected lo hi, 2 finite numbers" : "expected lo hi sd, 3 finite numbers";
        d->lo = x[0], d->hi = x[1], d->sd = d->kind == 2 ? x[2] : 0;
        if (!(d->lo < d->hi)) return "require lo < hi";
        if (d->kind == 2 && !(d->sd > 0)) return "require sd > 0";
        /* the truncation keeps at least the central part: a sample is drawn by rejection */
        if (d->kind == 2 && !(d->lo <= 0 && d->hi >= 0))
            return "require lo <= 0 <= hi (the normal has mean 0: an offset from the base value)";
        return NULL;
    }
    if (strcmp(kind, "list") == 0) {
        d->kind = 3;
        char *end;
        errno = 0;
        long n = strtol(rest, &end, 10);
        if (end == rest || errno || n < 1 || n > MAXLIST || !resolved_numbers(end, d->values, (int)n))
            return "expected a count of 1 to " SOK3_STR_(SOK3_MAX_LIST) " and that many finite numbers";
        d->n = (int)n;
        return NULL;
    }
    return "unknown distribution, expected fixed, uniform, normal or list";
}

/* statistics.quantities: known names, each once, at least one. */
static const char *parse_quantities(char *v, ensemble *e)
{
    e->nq = 0;
    for (char *w = strtok(v, " "); w; w = strtok(NULL, " ")) {
        int q = 0;
        while (q < NQ && strcmp(quantity_names[q], w) != 0) ++q;
        if (q == NQ) return "unknown quantity, expected pi1, pi2, pi3, angle, dH or dK";
        for (int i = 0; i < e->nq; ++i)
            if (e->q[i] == q) return "a quantity named twice"; /* (its figure would be written twice) */
        e->q[e->nq++] = q;
    }
    return e->nq ? NULL : "expected at least one quantity";
}

/* statistics.percentiles: at most MAXPCT, each in [0, 100], increasing (none is allowed). */
static const char *parse_percentiles(const char *v, ensemble *e)
{
    e->np = 0;
    for (const char *w = v + strspn(v, " "); *w;) {
        if (e->np == MAXPCT) return "more than " SOK3_STR_(SOK3_MAX_PERCENTILES) " percentiles";
        char *end;
        const double x = sok3_c_strtod(w, &end);
        if (end == w || (*end && *end != ' ') || !(x >= 0 && x <= 100)) return "expected percentiles in [0, 100]";
        if (e->np && !(x > e->pct[e->np - 1])) return "require increasing percentiles";
        e->pct[e->np++] = x;
        w = end + strspn(end, " ");
    }
    return NULL;
}

/* The ensemble part of text (after ENSEMBLE_MAGIC), whose first line is line `first` of the file,
 * after the base scene (e->base) was read. 0, or 1 with one line in message. */
static int parse_ensemble(char *text, const char *path, int first, ensemble *e, char *message, size_t size)
{
    enum { K_FORMAT, K_NAME, K_DESCRIPTION, K_SAMPLES, K_SEED, K_DYNAMICS, K_ATTITUDE, K_EVERY, K_QUANTITIES, K_TARGET,
           K_PERCENTILES, K_WRITE_SAMPLES, K_SAMPLES_FORMAT, K_WRITE_FINAL, NK };
    static const char *const keys[NK] = {"format", "name", "description", "samples", "seed", "dynamics", "attitude",
                                         "every", "quantities", "target", "percentiles", "write_samples",
                                         "samples_format", "write_final"};
    int seen[NK + NCOMP] = {0}, line = first - 1; /* seen: the line of each key */
    const char *why = NULL, *key = "";
    char keybuf[64], made[128]; /* made: a reason with numbers in it */
    for (char *p = text; *p && !why;) {
        char *nl = strchr(p, '\n'), *buf = p;
        if (nl) *nl = '\0';
        p = nl ? nl + 1 : p + strlen(p);
        ++line;
        key = "";
        if (buf[0] == '#' || buf[0] == '\0') continue;
        char *eq = strstr(buf, " = ");
        if (!eq || strncmp(buf, "ensemble.", 9) != 0) {
            why = "expected ensemble.KEY = VALUE";
            break;
        }
        *eq = '\0';
        key = buf;
        const char *name = buf + 9;
        char *v = eq + 3;
        int k = 0;
        if (strncmp(name, "vary.", 5) == 0) {
            while (k < NCOMP && strcmp(comp_keys[k], name + 5) != 0) ++k;
            if (k == NCOMP) why = "unknown key";
            else if (seen[NK + k]) why = "given twice";
            else seen[NK + k] = line, why = parse_dist(v, &e->comp[k]);
            continue;
        }
        while (k < NK && strcmp(keys[k], name) != 0) ++k;
        if (k == NK) {
            why = "unknown key";
            continue;
        }
        if (seen[k]) {
            why = "given twice";
            continue;
        }
        seen[k] = line;
        if (k == K_FORMAT) {
            if (strcmp(v, "1") != 0) why = "unknown format (this sok3 reads format 1)";
        } else if (k == K_NAME) {
            why = resolved_identifier(v, 0, e->name); /* (the output folder's name: no path, no quote) */
        } else if (k == K_DESCRIPTION) {
            why = resolved_text(v, e->description);
        } else if (k == K_SAMPLES) {
            if (!integer(v, 1, SOK3_MAX_SAMPLES, &e->samples)) {
                snprintf(made, sizeof made, "expected an integer in 1 .. %lld", SOK3_MAX_SAMPLES);
                why = made;
            }
        } else if (k == K_SEED) {
            if (!integer(v, 0, LLONG_MAX, &e->seed)) why = "expected an integer in 0 .. 9223372036854775807";
        } else if (k == K_EVERY) {
            if (!integer(v, 1, LLONG_MAX, &e->every)) why = "expected a positive integer";
        } else if (k == K_DYNAMICS) {
            if (!(e->dyn = sok3_stepper_find(v))) why = "unknown stepper";
        } else if (k == K_ATTITUDE) {
            e->am = strcmp(v, "none") == 0 ? NULL : sok3_attitude_find(v);
            if (strcmp(v, "none") != 0 && !e->am) why = "unknown attitude method";
        } else if (k == K_QUANTITIES) {
            why = parse_quantities(v, e);
        } else if (k == K_TARGET) {
            const double *t = e->target;
            if (!resolved_numbers(v, e->target, 4)) why = "expected 4 finite numbers";
            else if (!(t[0] != 0 || t[1] != 0 || t[2] != 0 || t[3] != 0)) why = "require a nonzero quaternion";
        } else if (k == K_PERCENTILES) {
            why = parse_percentiles(v, e);
        } else if (k == K_WRITE_SAMPLES || k == K_WRITE_FINAL) {
            if (strcmp(v, "0") && strcmp(v, "1")) why = "expected 0 or 1";
            *(k == K_WRITE_SAMPLES ? &e->write_samples : &e->write_final) = v[0] == '1';
        } else if (k == K_SAMPLES_FORMAT) {
            if (strcmp(v, "csv") && strcmp(v, "hdf5")) why = "expected csv or hdf5";
            e->hdf5 = strcmp(v, "hdf5") == 0;
#ifndef SOK3_HAVE_HDF5
            if (e->hdf5) why = "hdf5: this sok3 was built without HDF5 (Debian: libhdf5-dev)";
#endif
        }
    }
    for (int k = 0; k < NK + NCOMP && !why; ++k)
        if (!seen[k]) {
            snprintf(keybuf, sizeof keybuf, "ensemble.%s%s", k < NK ? "" : "vary.", k < NK ? keys[k] : comp_keys[k - NK]);
            key = keybuf;
            why = "missing (the file is not complete: write it again with sok3gen --resolve)";
            line = 0;
        }
    /* what needs two keys, at the line of the one named; an ensemble's base is a whole number of
     * steps (sok3gen writes steps then, and only then) */
    if (!why && e->base.steps < 1) {
        key = "steps";
        why = "missing: the base scene's t_end / dt is not a whole number of steps";
        line = 0;
    }
    if (!why && e->base.steps / e->every >= 1000000000) { /* outputs (of every sample, in memory) an index fits */
        snprintf(made, sizeof made, "t_end / dt / every = %lld outputs, more than 10^9", e->base.steps / e->every);
        key = "ensemble.every";
        why = made;
        line = seen[K_EVERY];
    }
    if (!why && e->base.steps % e->every) {
        snprintf(made, sizeof made, "t_end / dt = %lld steps is not a multiple of every = %lld", e->base.steps, e->every);
        key = "ensemble.every";
        why = made;
        line = seen[K_EVERY];
    }
    if (!why && !e->am)
        for (int i = 0; i < e->nq; ++i)
            if (e->q[i] == Q_ANGLE) {
                key = "ensemble.quantities";
                why = "\"angle\" needs an attitude method (ensemble.attitude)";
                line = seen[K_QUANTITIES];
            }
    if (!why) return 0;
    if (line) snprintf(message, size, "%s:%d: %s: %s", path, line, key, why);
    else snprintf(message, size, "%s: %s: %s", path, key, why);
    return 1;
}

int ensemble_parse(char *text, const char *path, ensemble *e, char *message, size_t size)
{
    memset(e, 0, sizeof *e);
    char *part = strstr(text, "\n" ENSEMBLE_MAGIC "\n");
    if (!part) {
        snprintf(message, size, "%s: a scene, not an ensemble file (it has no `base`: docs/scene-format.md)", path);
        return 1;
    }
    part[1] = '\0';
    int lines = 1; /* the magic's line */
    for (const char *c = text; *c; ++c) lines += *c == '\n';
    if (resolved_scene_parse(text, path, &e->base, message, size) ||
        parse_ensemble(part + 2 + strlen(ENSEMBLE_MAGIC), path, lines + 1, e, message, size))
        return 1;
    e->steps = e->base.steps;
    return 0;
}
