/* The bounds and names of the scene and ensemble formats (docs/scene-format.md) that both of their
 * readers apply, written once: the generator's on the exact values (generator/scene.cpp) and the
 * resolved texts' on the doubles sok3gen wrote or a hand edited (resolved.c, ensemble_file.c).
 * Preprocessor only, so that C and C++ include it alike. */
#ifndef SOK3_APPS_SCENE_LIMITS_H
#define SOK3_APPS_SCENE_LIMITS_H

/* name and model: C identifiers of at most this many characters; description: at most this many
 * bytes (the resolved scene's buffers, resolved.h, hold them and a NUL) */
#define SOK3_MAX_IDENTIFIER 127
#define SOK3_MAX_DESCRIPTION 511
/* the name no scene and no model may take: the parametric model's */
#define SOK3_RESERVED_MODEL "parametric"
/* initial.attitude: a quaternion whose Euclidean norm is within this of 1 */
#define SOK3_UNIT_TOLERANCE 1e-12
/* an ensemble's samples, a list distribution's values, its percentiles: at most */
#define SOK3_MAX_SAMPLES 1000000000LL
#define SOK3_MAX_LIST 1000
#define SOK3_MAX_PERCENTILES 16

/* a bound's digits in a message (not SOK3_MAX_SAMPLES': its LL) */
#define SOK3_STR2_(x) #x
#define SOK3_STR_(x) SOK3_STR2_(x)

/* run.precision's names, in the order the kernels are emitted: X(name) */
#define SOK3_PRECISIONS(X) X(double) X(long_double) X(float128)
/* statistics.quantities' names, in the order of ensemble_file.h's Q_*: X(name, NAME) */
#define SOK3_QUANTITIES(X) X(pi1, PI1) X(pi2, PI2) X(pi3, PI3) X(angle, ANGLE) X(dH, DH) X(dK, DK)

#endif /* SOK3_APPS_SCENE_LIMITS_H */
