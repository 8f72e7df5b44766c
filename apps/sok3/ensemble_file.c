/* The reader of the resolved ensemble (ensemble_file.h). */
#define _POSIX_C_SOURCE 200809L
#include "ensemble_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "cnumber.h"

const char *const quantity_names[NQ] = {"pi1", "pi2", "pi3", "angle", "dH", "dK"};
const char *const comp_keys[NCOMP] = {"inertia.1", "inertia.2", "inertia.3", "gains.1",    "gains.2",
                                      "gains.3",   "pi.1",      "pi.2",      "pi.3",       "attitude.1",
                                      "attitude.2", "attitude.3", "attitude.4"};

static int integer(const char *v, long long lo, long long *out)
{
    char *end;
    errno = 0;
    *out = strtoll(v, &end, 10);
    return end != v && !*end && !errno && *out >= lo;
}

static int parse_dist(char *v, dist *d)
{
    char *kind = strtok(v, " "), *rel = strtok(NULL, " "), *rest = strtok(NULL, "");
    if (!kind || !rel || (strcmp(rel, "absolute") && strcmp(rel, "relative"))) return 0;
    d->relative = strcmp(rel, "relative") == 0;
    if (!rest) rest = (char *)"";
    if (strcmp(kind, "fixed") == 0) {
        d->kind = 0;
        return !*rest;
    }
    if (strcmp(kind, "uniform") == 0 || strcmp(kind, "normal") == 0) {
        d->kind = kind[0] == 'u' ? 1 : 2;
        double x[3];
        if (!resolved_numbers(rest, x, d->kind == 1 ? 2 : 3) || !(x[0] < x[1])) return 0;
        d->lo = x[0], d->hi = x[1], d->sd = d->kind == 2 ? x[2] : 0;
        return d->kind == 1 || (d->sd > 0 && d->lo <= 0 && d->hi >= 0);
    }
    if (strcmp(kind, "list") == 0) {
        d->kind = 3;
        char *end;
        long n = strtol(rest, &end, 10);
        if (end == rest || n < 1 || n > MAXLIST) return 0;
        d->n = (int)n;
        return resolved_numbers(end, d->values, d->n);
    }
    return 0;
}

/* The ensemble part of text (after ENSEMBLE_MAGIC). 0, or 1 with one line in message. */
static int parse_ensemble(char *text, const char *path, ensemble *e, char *message, size_t size)
{
    static const char *const keys[] = {"format", "name", "description", "samples", "seed", "dynamics", "attitude",
                                       "every", "quantities", "target", "percentiles", "write_samples",
                                       "samples_format", "write_final"};
    enum { NK = sizeof keys / sizeof keys[0] };
    int seen[NK + NCOMP] = {0}, line = 0;
    const char *why = NULL, *key = "";
    for (char *p = text; *p && !why;) {
        char *nl = strchr(p, '\n'), *buf = p;
        if (nl) *nl = '\0';
        p = nl ? nl + 1 : p + strlen(p);
        ++line;
        if (buf[0] == '#' || buf[0] == '\0') continue;
        char *eq = strstr(buf, " = ");
        if (!eq || strncmp(buf, "ensemble.", 9) != 0) {
            why = "expected ensemble.KEY = VALUE";
            break;
        }
        *eq = '\0';
        key = buf + 9;
        char *v = eq + 3;
        int k = 0;
        if (strncmp(key, "vary.", 5) == 0) {
            while (k < NCOMP && strcmp(comp_keys[k], key + 5) != 0) ++k;
            if (k == NCOMP) why = "unknown key";
            else if (seen[NK + k]++) why = "given twice";
            else if (!parse_dist(v, &e->comp[k])) why = "expected KIND absolute|relative and its parameters";
            continue;
        }
        while (k < NK && strcmp(keys[k], key) != 0) ++k;
        if (k == NK) {
            why = "unknown key";
        } else if (seen[k]++) {
            why = "given twice";
        } else if (k == 0) {
            if (strcmp(v, "1") != 0) why = "unknown format (this sok3 reads format 1)";
        } else if (k == 1 || k == 2) {
            char *dst = k == 1 ? e->name : e->description;
            if (strlen(v) >= (k == 1 ? sizeof e->name : sizeof e->description)) why = "too long";
            else strcpy(dst, v); /* the name is a C identifier (sok3gen); the description is shown escaped */
        } else if (k == 3 || k == 4 || k == 7) {
            long long *dst = k == 3 ? &e->samples : k == 4 ? &e->seed : &e->every;
            if (!integer(v, k == 4 ? 0 : 1, dst)) why = "expected a positive integer";
        } else if (k == 5) {
            if (!(e->dyn = sok3_stepper_find(v))) why = "unknown stepper";
        } else if (k == 6) {
            e->am = strcmp(v, "none") == 0 ? NULL : sok3_attitude_find(v);
            if (strcmp(v, "none") != 0 && !e->am) why = "unknown attitude method";
        } else if (k == 8) {
            e->nq = 0;
            for (char *w = strtok(v, " "); w && !why; w = strtok(NULL, " ")) {
                int q = 0;
                while (q < NQ && strcmp(quantity_names[q], w) != 0) ++q;
                if (q == NQ || e->nq == NQ) why = "unknown quantity";
                else e->q[e->nq++] = q;
            }
            if (!why && !e->nq) why = "expected at least one quantity";
        } else if (k == 9) {
            if (!resolved_numbers(v, e->target, 4)) why = "expected 4 finite numbers";
        } else if (k == 10) {
            e->np = 0;
            char *end;
            for (const char *w = v; *w && !why;) {
                if (e->np == MAXPCT) {
                    why = "more than 16 percentiles";
                    break;
                }
                double x = sok3_c_strtod(w, &end);
                if (end == w || !(x >= 0 && x <= 100)) why = "expected percentiles in [0, 100]";
                e->pct[e->np++] = x;
                w = end + strspn(end, " ");
            }
        } else if (k == 11) {
            if (strcmp(v, "0") && strcmp(v, "1")) why = "expected 0 or 1";
            e->write_samples = v[0] == '1';
        } else if (k == 12) {
            if (strcmp(v, "csv") && strcmp(v, "hdf5")) why = "expected csv or hdf5";
            e->hdf5 = strcmp(v, "hdf5") == 0;
#ifndef SOK3_HAVE_HDF5
            if (e->hdf5) why = "hdf5: this sok3 was built without HDF5 (Debian: libhdf5-dev)";
#endif
        } else if (k == 13) {
            if (strcmp(v, "0") && strcmp(v, "1")) why = "expected 0 or 1";
            e->write_final = v[0] == '1';
        }
    }
    for (int k = 0; k < NK + NCOMP && !why; ++k)
        if (!seen[k]) {
            key = k < NK ? keys[k] : comp_keys[k - NK];
            why = "missing (the file is not complete: write it again with sok3gen --resolve)";
            line = 0;
        }
    if (!why) return 0;
    if (line) snprintf(message, size, "%s: ensemble line %d: %s: %s", path, line, key, why);
    else snprintf(message, size, "%s: ensemble.%s: %s", path, key, why);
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
    if (resolved_scene_parse(text, path, &e->base, message, size) ||
        parse_ensemble(part + 2 + strlen(ENSEMBLE_MAGIC), path, e, message, size))
        return 1;
    if (e->base.steps < 1 || e->base.steps % e->every) {
        snprintf(message, size, "%s: ensemble.every: not a divisor of the base scene's steps", path);
        return 1;
    }
    e->steps = e->base.steps;
    return 0;
}
