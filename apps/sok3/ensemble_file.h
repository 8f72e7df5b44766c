/* `sok3 ensemble`'s resolved ensemble (docs/scene-format.md, "The resolved ensemble"): the base
 * scene's resolved text, the line ENSEMBLE_MAGIC, then ensemble.KEY = VALUE lines as
 * `sok3gen --resolve` writes them; its reader, apart from the command so that a fuzz target
 * (fuzz/fuzz_ensemble.c) drives it as the command does. */
#ifndef SOK3_APPS_ENSEMBLE_FILE_H
#define SOK3_APPS_ENSEMBLE_FILE_H

#include <stddef.h>

#include "resolved.h"
#include "sok3/sok3.h"

#define ENSEMBLE_MAGIC "# sok3 resolved ensemble"
/* The quantities (statistics.quantities: scene_limits.h), Q_PI1 .. Q_DK, NQ of them. */
#define SOK3_Q_(name, NAME) Q_##NAME,
enum { SOK3_QUANTITIES(SOK3_Q_) NQ };
#undef SOK3_Q_
enum { NCOMP = 13, MAXLIST = SOK3_MAX_LIST, MAXPCT = SOK3_MAX_PERCENTILES, MAXDRAW = 128 };
/* The quantities' names, in Q_* order. */
extern const char *const quantity_names[NQ];
/* The varied components (ensemble.vary.KEY), in the order of the draws (256 c + t). */
extern const char *const comp_keys[NCOMP];

typedef struct dist {
    int kind; /* 0 fixed, 1 uniform, 2 normal, 3 list */
    int relative;
    double lo, hi, sd;
    int n;
    double values[MAXLIST];
} dist;

typedef struct ensemble {
    resolved_scene base;
    char name[SOK3_MAX_IDENTIFIER + 1], description[SOK3_MAX_DESCRIPTION + 1];
    long long samples, seed, every, steps;
    dist comp[NCOMP];
    const sok3_stepper *dyn;
    const sok3_attitude_method *am;
    int nq, q[NQ];
    double target[4];
    int np;
    double pct[MAXPCT];
    int write_samples, hdf5; /* samples.csv and states.csv, or samples.h5 */
    int write_final;         /* final.csv */
} ensemble;

/* Reads the whole resolved text (cut up in place) into *e: the base scene (resolved_scene_parse),
 * then the ensemble part, then what needs both (the base scene's steps, which every divides;
 * e->steps), with the rules the ensemble file's reader (generator/scene.cpp, load_ensemble)
 * applies, on the doubles. Returns 0, or 1 with one line in message ("PATH:LINE: KEY: REASON",
 * or "PATH: KEY: REASON" for a key that is missing), as the scene contract asks. */
int ensemble_parse(char *text, const char *path, ensemble *e, char *message, size_t size);

#endif /* SOK3_APPS_ENSEMBLE_FILE_H */
