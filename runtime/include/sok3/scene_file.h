/* sok3: reading a scene file (scenes/NAME.toml) without the generator.
 *
 * The runtime has no GiNaC, so it reads the scene format itself: TOML 1.0 as the generator's
 * toml++ reads it (comments, `key = value`, dotted and quoted keys, `[table]` and `[[array]]`
 * headers, inline tables, basic and literal strings with the TOML escapes, multi-line strings,
 * integers, floats incl. nan/inf, booleans, dates and times (only to be refused by type),
 * arrays, possibly spanning lines).
 *
 * Values are exact expressions ("7/10", "2*cos(3/10)", "sqrt(3)/2"), TOML integers, or TOML
 * floats read as the shortest decimal that round-trips (0.7 means 7/10), as in the generator.
 * They are evaluated in long double (exactly while they stay small rationals or rational
 * multiples of Pi) and rounded to double; validation makes the generator's checks in the
 * generator's order and reports its one-line messages "PATH: KEY: REASON" (syntax errors:
 * "PATH:LINE:COLUMN: Error while parsing ...", as toml++ says them). See scene_file.c for where
 * long double arithmetic stands in for the generator's exact arithmetic.
 *
 * Like the rest of libsok3 the reader never prints and never exits. */
#ifndef SOK3_SCENE_FILE_H
#define SOK3_SCENE_FILE_H

#include <stddef.h>

#include "sok3/model.h"
#include "sok3/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Sizes of the text fields, with the terminating NUL. A longer name is refused (the generator
 * would accept it); a longer description is cut at a UTF-8 character boundary. */
#define SOK3_SCENE_NAME_SIZE 128
#define SOK3_SCENE_DESCRIPTION_SIZE 512

/* Bits of sok3_scene_file.precisions (run.precision; double is always present). */
enum sok3_scene_precision_bit {
    SOK3_SCENE_DOUBLE = 1u << 0,
    SOK3_SCENE_LONG_DOUBLE = 1u << 1,
    SOK3_SCENE_FLOAT128 = 1u << 2
};

/* A validated scene, its values rounded to double. */
typedef struct sok3_scene_file {
    char name[SOK3_SCENE_NAME_SIZE];               /* a C identifier, not "parametric" */
    char description[SOK3_SCENE_DESCRIPTION_SIZE]; /* may be empty */
    double inertia[3];   /* I1 > I2 > I3 > 0, I_i + I_j >= I_k (checked before rounding) */
    double gains[3];     /* eps_i != 1 */
    double pi0[3];       /* initial body angular momentum */
    double attitude0[4]; /* unit quaternion, scalar last (normalised like the generator does) */
    double dt, t_end;    /* > 0 before rounding */
    unsigned methods;    /* SOK3_METHOD_* bits of run.dynamics and run.attitude */
    unsigned first_dynamics; /* the SOK3_METHOD_* bit of the first run.dynamics entry */
    unsigned precisions; /* SOK3_SCENE_* bits of run.precision */
} sok3_scene_file;

/* Read and validate the scene file at path.
 * Out: *out (only on success); message (if not NULL and message_size > 0): "" on success, else
 *      the one-line message without a newline, cut to message_size - 1 bytes.
 * Returns SOK3_OK; SOK3_EINVAL (NULL argument, unreadable file, TOML syntax, unknown or missing
 *      key, wrong type, malformed expression, bad name or method list); SOK3_EDOMAIN (a value
 *      that cannot be evaluated or is not real, or outside the scene's domain: inertia order and
 *      triangle, eps_i = 1, non-unit quaternion, dt or t_end not positive); SOK3_ENONFINITE (nan,
 *      inf, or a value beyond the double range). */
int sok3_scene_file_read(const char *path, sok3_scene_file *out, char *message, size_t message_size);

#ifdef __cplusplus
}
#endif

#endif /* SOK3_SCENE_FILE_H */
