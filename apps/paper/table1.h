/* The paper's published Table 1 (CPU time in s on its 450 MHz Pentium, global error (69)) at
 * dt = 2^-3, 2^-6, 2^-9, 2^-12, rows Heun, AKW, Buss, Hairer; NAN: not given. Shared by
 * `sok3 paper` (apps/paper/table1.c) and bench/bench_attitude.c. */
#ifndef SOK3_PAPER_TABLE1_H
#define SOK3_PAPER_TABLE1_H

#include <math.h>
#include <string.h>

enum { SOK3_TABLE1_NDT = 4, SOK3_TABLE1_NROWS = 4 };

static const double paper_cpu[4][SOK3_TABLE1_NDT] = {
    {NAN, 0.62, 20.97, 183.07}, {0.17, 1.47, 11.17, 83.86}, {0.42, 2.88, 21.21, 142.37}, {8.10, 31.65, 199.56, 986.47}};
static const double paper_err[4][SOK3_TABLE1_NDT] = {{NAN, 0.0026, 4.1345e-5, 7.7044e-7},
                                                     {0.0617, 9.6541e-4, 4.8801e-5, 8.6025e-7},
                                                     {0.1939, 0.0242, 0.0030, 3.7799e-4},
                                                     {0.1198, 0.0123, 0.0015, 1.8883e-4}};
static const char *const paper_rows[4] = {"Heun", "AKW", "Buss", "Hairer"};

/* The paper's row for a kit attitude method (-1: none). */
static inline int paper_row(const char *name)
{
    if (!strcmp(name, "mrp_heun")) return 0;
    if (!strcmp(name, "akw_exp") || !strcmp(name, "akw_cayley")) return 1;
    if (!strcmp(name, "buss") || !strcmp(name, "buss_paper")) return 2;
    if (!strcmp(name, "hairer") || !strcmp(name, "hairer_paper")) return 3;
    return -1;
}

#endif /* SOK3_PAPER_TABLE1_H */
