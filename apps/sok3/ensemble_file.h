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
enum { NCOMP = 13, MAXLIST = 1000, MAXPCT = 16, NQ = 6, MAXDRAW = 128 };
/* The quantities' names (statistics.quantities), in Q_* order. */
extern const char *const quantity_names[NQ];
enum { Q_PI1, Q_PI2, Q_PI3, Q_ANGLE, Q_DH, Q_DK };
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
    char name[128], description[512];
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
 * then the ensemble part, then what needs both (every divides the base scene's steps; e->steps).
 * Returns 0, or 1 with one line in message ("PATH: ..."), as the scene contract asks. */
int ensemble_parse(char *text, const char *path, ensemble *e, char *message, size_t size);

#endif /* SOK3_APPS_ENSEMBLE_FILE_H */
