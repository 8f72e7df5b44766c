/* The hardware floors of an addition-theorem step (sok3/exact.h's cursor and batch, the Magnus
 * nodes), 8 lanes x 4 independent chains as the batch runs them, ns per lane-step, the best of 21
 * batches (CPU time), compiled with libsok3's floating-point flags and vector clones
 * (SOK3_BATCH_CLONES):
 *   - its arithmetic: OPS independent multiplications and additions per lane-step, the count of
 *     runtime/exact_add_impl.h's EXACT_ADD_STEP_ with the batch's Pi and finiteness sum (30
 *     multiplications, 12 additions, 2 integer operations; Pi 3 multiplications, the sum 3
 *     additions). No stepper with this formula can beat it on this machine;
 *   - one division and one square root per lane-step: the floor of the earlier step, which had
 *     both (docs/MATH.md 2c: why the step needs neither).
 * The batched exact flow's own figure is bench_steppers' "batch" row. A benchmark: it prints,
 * asserts nothing. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <time.h>

#define SOK3_REAL SOK3_REAL_DOUBLE
#include "sok3/real.h" /* SOK3_BATCH_CLONES */

enum { CHAINS = 4, LANES = 8, OPS = 50 };

static double cpu_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* one division and one square root per lane-step */
SOK3_BATCH_CLONES static void div_sqrt(double (*restrict x)[LANES], double (*restrict y)[LANES], long n)
{
    for (long k = 0; k < n; ++k)
        for (int j = 0; j < CHAINS; ++j)
            for (int l = 0; l < LANES; ++l) {
                const double r = 1 / (1 + x[j][l] * x[j][l]);
                y[j][l] = sqrt(0.5 + r * y[j][l]);
                x[j][l] = r;
            }
}

#if defined(__GNUC__)
/* OPS / 2 pairs of a multiplication and an addition per lane-step, x <- x a + a on OPS / 2
 * independent vectors of the lanes held in registers (GCC's vector types: an array in memory would
 * time its loads and stores instead), so only the throughput of the arithmetic counts */
typedef double lanes_v __attribute__((vector_size(LANES * sizeof(double))));
SOK3_BATCH_CLONES static double arithmetic(long n)
{
    lanes_v x[OPS / 2];
    const lanes_v a = {0.999, 0.999, 0.999, 0.999, 0.999, 0.999, 0.999, 0.999};
    for (int j = 0; j < OPS / 2; ++j)
        for (int l = 0; l < LANES; ++l) x[j][l] = 0.01 * (j + l);
    for (long k = 0; k < n; ++k) {
#pragma GCC unroll 32
        for (int j = 0; j < OPS / 2; ++j) x[j] = x[j] * a + a;
    }
    double sum = 0;
    for (int j = 0; j < OPS / 2; ++j)
        for (int l = 0; l < LANES; ++l) sum += x[j][l];
    return sum;
}
#endif

int main(void)
{
    static double x[CHAINS][LANES], y[CHAINS][LANES];
    for (int j = 0; j < CHAINS; ++j)
        for (int l = 0; l < LANES; ++l) x[j][l] = 0.1 * l, y[j][l] = 0.3;
    const long n = 200000;
    double best_arith = INFINITY, best_div = INFINITY, sum = 0;
    for (int r = 0; r < 21; ++r) {
        double t0 = cpu_seconds(), t;
#if defined(__GNUC__)
        /* n CHAINS lane-steps of the step's arithmetic: n CHAINS rounds of OPS operations */
        sum += arithmetic(n * CHAINS);
        t = (cpu_seconds() - t0) * 1e9 / ((double)n * CHAINS * LANES);
        best_arith = t < best_arith ? t : best_arith;
        t0 = cpu_seconds();
#endif
        div_sqrt(x, y, n);
        t = (cpu_seconds() - t0) * 1e9 / ((double)n * CHAINS * LANES);
        best_div = t < best_div ? t : best_div;
    }
    for (int j = 0; j < CHAINS; ++j) /* the results, so that nothing is optimised away */
        for (int l = 0; l < LANES; ++l) sum += x[j][l] + y[j][l];
#if defined(__GNUC__)
    printf("floor of an addition-theorem step, its arithmetic (%d operations per lane): %.2f ns per lane-step\n", OPS,
           best_arith);
#else
    printf("floor of an addition-theorem step, its arithmetic: not measured (it needs GCC's vector types)\n");
#endif
    printf("floor of one division and one square root per lane (the earlier step's): %.2f ns per lane-step (check "
           "%.6f)\n",
           best_div, sum);
    return 0;
}
