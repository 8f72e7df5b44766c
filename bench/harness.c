/* The timing harness shared by the benchmarks and `sok3 paper` (harness.h). */
#define _POSIX_C_SOURCE 200809L
#include "harness.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double sok3_bench_cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double sok3_bench_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

long sok3_bench_batch_size(sok3_bench_fn fn, void *ctx, double min_seconds)
{
    enum { MAX_PER_BATCH = 1 << 20 };
    const double t0 = sok3_bench_cpu_now();
    if (!fn(ctx)) return 0;
    const double once = sok3_bench_cpu_now() - t0;
    if (!(once * MAX_PER_BATCH > min_seconds)) return MAX_PER_BATCH; /* also a clock that did not move */
    const long n = (long)ceil(min_seconds / once);
    return n < 1 ? 1 : n;
}

int sok3_bench_time(sok3_bench_fn fn, void *ctx, long per_batch, int batches, double *seconds)
{
    double per_call[SOK3_BENCH_MAX_REPEATS];
    if (batches < 1 || batches > SOK3_BENCH_MAX_REPEATS || per_batch < 1) return 0;
    for (int b = 0; b < batches; ++b) {
        const double t0 = sok3_bench_cpu_now();
        for (long i = 0; i < per_batch; ++i)
            if (!fn(ctx)) return 0;
        per_call[b] = (sok3_bench_cpu_now() - t0) / (double)per_batch;
    }
    *seconds = sok3_bench_median(per_call, batches);
    return 1;
}

int sok3_bench_measure(sok3_bench_fn fn, void *ctx, int batches, double *seconds)
{
    const long per_batch = sok3_bench_batch_size(fn, ctx, SOK3_BENCH_MIN_BATCH);
    return per_batch > 0 && sok3_bench_time(fn, ctx, per_batch, batches, seconds);
}

/* ---- the benchmarks' command line ---- */

int sok3_bench_parse_args(int argc, char **argv, const char *program, int default_repeats, sok3_bench_args *a)
{
    a->reference = NULL;
    a->repeats = default_repeats;
    int ok = 1;
    for (int i = 1; i < argc && ok; ++i) {
        if (strcmp(argv[i], "--reference") == 0 && i + 1 < argc) {
            a->reference = argv[++i];
        } else if (strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
            char *end;
            errno = 0;
            const long n = strtol(argv[++i], &end, 10);
            ok = errno == 0 && end != argv[i] && *end == '\0' && n >= 1 && n <= SOK3_BENCH_MAX_REPEATS;
            a->repeats = ok ? (int)n : 0;
        } else {
            ok = 0;
        }
    }
    if (ok && a->reference) return 1;
    fprintf(stderr, "usage: %s --reference FILE [--repeats N (1..%d)]\n", program, SOK3_BENCH_MAX_REPEATS);
    return 0;
}

/* Parses "t,c1,...,cn" (n = ncols; more columns may follow). */
static int parse_row(const char *line, int ncols, double *t, double *c)
{
    const char *p = line;
    for (int k = 0; k <= ncols; ++k) {
        char *end;
        const double v = strtod(p, &end);
        if (end == p || (*end != ',' && k < ncols)) return 0;
        if (k == 0)
            *t = v;
        else
            c[k - 1] = v;
        p = end + 1;
    }
    return 1;
}

int sok3_bench_read_reference(const char *program, const char *path, int nrows, int ncols, const char *what,
                              double *rows)
{
    FILE *f = fopen(path, "r");
    int n = -1;
    if (f) {
        char line[2048];
        if (fgets(line, sizeof line, f)) n = 0; /* the header */
        while (n >= 0 && n < nrows && fgets(line, sizeof line, f)) {
            double t = NAN;
            if (!parse_row(line, ncols, &t, rows + (size_t)n * (size_t)ncols) || fabs(t - n / 8.0) > 1e-12) {
                n = -1;
                break;
            }
            ++n;
        }
        fclose(f);
    }
    if (n == nrows) return 1;
    fprintf(stderr, "%s: %s: expected %d rows %s at t = k/8, k = 0..%d, after a header\n", program, path, nrows, what,
            nrows - 1);
    return 0;
}
