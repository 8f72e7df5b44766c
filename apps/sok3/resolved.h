/* The resolved scene: a scene file as numbers only, written by `sok3gen --resolve` (the one
 * scene reader, with exact arithmetic), read here without GiNaC. Format: docs/scene-format.md. */
#ifndef SOK3_APPS_RESOLVED_H
#define SOK3_APPS_RESOLVED_H

#include <stddef.h>

#include "scene_limits.h"

#define SOK3_RESOLVED_MAGIC "# sok3 resolved scene"

typedef struct resolved_scene {
    char name[SOK3_MAX_IDENTIFIER + 1];
    char model[SOK3_MAX_IDENTIFIER + 1]; /* the scene's model (its body and gains' generated kernels) */
    char description[SOK3_MAX_DESCRIPTION + 1];
    double inertia[3], gains[3], pi0[3], attitude0[4], dt, t_end;
    long long steps;         /* t_end / dt exactly; 0 when that is not a whole number */
    unsigned methods;        /* SOK3_METHOD_* bits of the dynamics and attitude lists */
    unsigned first_dynamics; /* the SOK3_METHOD_* bit of the first dynamics method */
} resolved_scene;

/* n finite numbers separated by blanks (C99 hexadecimal or decimal, read in the "C" locale),
 * nothing else after them; 1, or 0 if v is not that. Also the ensemble reader's (ensemble_file.c). */
int resolved_numbers(const char *v, double *out, int n);

/* The resolved texts' value checks, also the ensemble reader's: NULL when v is fine, else why not. */
/* A name: a C identifier of at most SOK3_MAX_IDENTIFIER characters into out (and not the
 * parametric model's name, when reserved is set). */
const char *resolved_identifier(const char *v, int reserved, char out[SOK3_MAX_IDENTIFIER + 1]);
/* A description as sok3gen writes it (\\, \n, \r, \t and \xNN escaped, not \x00), unescaped
 * into out: at most SOK3_MAX_DESCRIPTION bytes. */
const char *resolved_text(const char *v, char out[SOK3_MAX_DESCRIPTION + 1]);

/* The body and gains' domain in double, the rules a scene's exact values meet
 * (docs/scene-format.md) and sok3_system_bind applies: of the base scene here, of each sample in
 * `sok3 ensemble` (its reasons). 0 when inside it. */
enum { RESOLVED_ORDER = 1, RESOLVED_TRIANGLE }; /* I1 > I2 > I3 > 0; I2 + I3 >= I1 (then the others hold) */
int resolved_body(const double inertia[3]);
/* i + 1 for the first eps_i = 1 (I_i (1 - eps_i) = 0: H undefined), 0 for none */
int resolved_unit_gain(const double gains[3]);

/* Parses text (NUL-terminated). On error returns non-zero and writes one line without a newline,
 * "PATH:LINE: KEY: REASON", into message; *out is then unspecified. */
int resolved_scene_parse(const char *text, const char *path, resolved_scene *out, char *message, size_t size);

#endif /* SOK3_APPS_RESOLVED_H */
