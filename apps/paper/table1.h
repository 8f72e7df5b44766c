/* The paper's Table 1 and the experiment behind it, shared by `sok3 paper` (table1.c, report.c,
 * sec7.c) and bench/bench_attitude.c.
 *
 * The published table: CPU time in s on the paper's 450 MHz Pentium and global error (69) at
 * dt = 2^-3, 2^-6, 2^-9, 2^-12, rows Heun, AKW, Buss, Hairer; NAN: not given. Which kit method
 * stands for which row is in sok3/methods.def (its table1 and paper columns).
 *
 * The experiment (table1_runs.c): an attitude method on the paper's scene over [0, 30] from the
 * scene's attitude0 and pi0 at dt = 2^-e, driven as in the paper by Pi from Lewis-Simo at 2^-12
 * sampled at dt (or by Lewis-Simo at dt itself, end to end), the error (69) on t = k/8 against
 * given standards, and the CPU time of the attitude steps alone. No printing. */
#ifndef SOK3_PAPER_TABLE1_H
#define SOK3_PAPER_TABLE1_H

#include <math.h>
#include <string.h>

#include "sok3/attitude.h"
#include "sok3/sok3.h"

enum {
    SOK3_TABLE1_NDT = 4,
    SOK3_TABLE1_NROWS = 4,
    SOK3_TABLE1_EFINE = 12,                        /* the stored Pi: t = k 2^-12 ... */
    SOK3_TABLE1_NFINE = 30 << SOK3_TABLE1_EFINE,   /* ... k = 0..NFINE */
    SOK3_TABLE1_NREF = 241                         /* the standards: t = k/8, k = 0..240 */
};

static const double paper_cpu[4][SOK3_TABLE1_NDT] = {
    {NAN, 0.62, 20.97, 183.07}, {0.17, 1.47, 11.17, 83.86}, {0.42, 2.88, 21.21, 142.37}, {8.10, 31.65, 199.56, 986.47}};
static const double paper_err[4][SOK3_TABLE1_NDT] = {{NAN, 0.0026, 4.1345e-5, 7.7044e-7},
                                                     {0.0617, 9.6541e-4, 4.8801e-5, 8.6025e-7},
                                                     {0.1939, 0.0242, 0.0030, 3.7799e-4},
                                                     {0.1198, 0.0123, 0.0015, 1.8883e-4}};
static const char *const paper_rows[4] = {"Heun", "AKW", "Buss", "Hairer"};

/* The names of the table1 and paper columns of sok3/methods.def: a kit attitude method's row of
 * Table 1 (an index of the arrays above) and its part in the paper. */
enum { SOK3_TABLE1_NONE = -1, SOK3_TABLE1_HEUN, SOK3_TABLE1_AKW, SOK3_TABLE1_BUSS, SOK3_TABLE1_HAIRER };
enum { SOK3_PAPER_KIT, SOK3_PAPER_LITERAL, SOK3_PAPER_VARIANT, SOK3_PAPER_STANDARD, SOK3_PAPER_BEYOND };

static const struct paper_method {
    const char *name;
    int row, part;
} paper_methods[] = {
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) {#name, table1, paper},
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD
};

/* A kit attitude method's line of methods.def (NULL: none). */
static inline const struct paper_method *paper_method_of(const char *name)
{
    for (size_t k = 0; k < sizeof paper_methods / sizeof paper_methods[0]; ++k)
        if (!strcmp(paper_methods[k].name, name)) return &paper_methods[k];
    return NULL;
}

/* The paper's row for a kit attitude method (SOK3_TABLE1_NONE: none). */
static inline int paper_row(const char *name)
{
    const struct paper_method *p = paper_method_of(name);
    return p ? p->row : SOK3_TABLE1_NONE;
}

/* Its part in the paper (SOK3_PAPER_*; -1: not a kit attitude method). */
static inline int paper_part(const char *name)
{
    const struct paper_method *p = paper_method_of(name);
    return p ? p->part : -1;
}

/* The kit's attitude method with that row and part (the first in methods.def; NULL: none). */
static inline const sok3_attitude_method *paper_method(int row, int part)
{
    for (size_t k = 0; k < sok3_nattitude_methods; ++k)
        if (paper_row(sok3_attitude_methods[k]->name) == row && paper_part(sok3_attitude_methods[k]->name) == part)
            return sok3_attitude_methods[k];
    return NULL;
}

/* am at dt = 2^-e (3 <= e <= 12) over [0, 30]. Pi from pi (t = k 2^-12, sampled every 2^(12-e))
 * or, if pi is NULL, from Lewis-Simo at dt. At t = k/8: the error (69) against std[0] and std[1]
 * (NULL: none, error 0) into err[0], err[1], and the attitude into out[k] (if out is not NULL).
 * The method's Newton iterations per step into *iterations (if not NULL). Returns 0 if a step
 * fails. */
int sok3_table1_run(const sok3_scene *sc, const sok3_attitude_method *am, int e, double (*pi)[3],
                    double (*const std[2])[4], double (*out)[4], double err[2], double *iterations);

/* The CPU time [s] of the attitude steps alone of one such run on the stored pi: the median over
 * `batches` batches (bench/harness.h). Returns 0 if a step fails. */
int sok3_table1_time(const sok3_scene *sc, const sok3_attitude_method *am, int e, double (*pi)[3], int batches,
                     double *seconds);

#endif /* SOK3_PAPER_TABLE1_H */
