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
 * and, with GCC's vector types and POSIX threads, the arithmetic run on every online CPU at once
 * (one thread each, wall time): what this machine gives a compute-bound batch on all its cores
 * (bench/bench_ensemble.sh's speed-ups against it). Where the CPUs are the hyperthreads of one core,
 * or the host's cores are shared, it is below their count.
 * The batched exact flow's own figure is bench_steppers' "batch" row. A benchmark: it prints,
 * asserts nothing. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <time.h>
#include <unistd.h>
#if defined(__GNUC__) && defined(SOK3_BENCH_THREADS) /* bench/CMakeLists.txt: Threads found */
#include <pthread.h>
#define FLOOR_THREADS 1
#endif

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

#if defined(FLOOR_THREADS)
enum { MAX_THREADS = 256 };
static double wall_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
typedef struct floor_job {
    long n;
    double sum;
} floor_job;
static void *floor_thread(void *arg)
{
    floor_job *j = arg;
    j->sum = arithmetic(j->n);
    return NULL;
}
/* the arithmetic of n lane-rounds on `threads` threads at once: the wall time per lane-step of one
 * thread's share (as `arithmetic` alone is timed); 0 if a thread could not start */
static double arithmetic_on(int threads, long n, double *sum)
{
    pthread_t id[MAX_THREADS];
    floor_job job[MAX_THREADS];
    const double t0 = wall_seconds();
    int started = 0;
    for (; started < threads; ++started) {
        job[started] = (floor_job){n, 0};
        if (pthread_create(&id[started], NULL, floor_thread, &job[started])) break;
    }
    for (int t = 0; t < started; ++t) pthread_join(id[t], NULL), *sum += job[t].sum;
    return started == threads ? (wall_seconds() - t0) * 1e9 / ((double)n * LANES) : 0;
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
#if defined(FLOOR_THREADS)
    const long online = sysconf(_SC_NPROCESSORS_ONLN);
    const int cpus = online < 1 ? 1 : online > MAX_THREADS ? MAX_THREADS : (int)online;
    double best_one = INFINITY, best_all = INFINITY;
    for (int r = 0; cpus > 1 && r < 21; ++r) { /* alone and all at once, in turn, by the wall clock */
        const double one = arithmetic_on(1, n * CHAINS, &sum), all = arithmetic_on(cpus, n * CHAINS, &sum);
        best_one = one > 0 && one < best_one ? one : best_one;
        best_all = all > 0 && all < best_all ? all : best_all;
    }
#endif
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
#if defined(FLOOR_THREADS)
    if (cpus > 1 && isfinite(best_all))
        printf("the arithmetic on all %d online CPUs at once: %.2f ns per lane-step each, against %.2f alone: this "
               "machine gives a compute-bound batch at most %.2fx on its %d CPUs\n",
               cpus, best_all, best_one, cpus * best_one / best_all, cpus);
    else if (cpus > 1)
        printf("the arithmetic on all %d online CPUs at once: not measured (a thread could not start)\n", cpus);
#endif
    return 0;
}
