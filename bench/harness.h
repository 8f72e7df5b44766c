/* The timing harness of the benchmarks (bench_steppers, bench_attitude) and of `sok3 paper`.
 *
 * Times are CPU time (CLOCK_PROCESS_CPUTIME_ID). One read of that clock costs about 1.6 us here,
 * as much as 30 Lewis-Simo steps, so a short repetition is never timed alone: a batch of N
 * repetitions is timed with one pair of reads, and the median over batches of the time per
 * repetition is what is reported. N is chosen from one timed call (which also warms the caches)
 * so that a batch lasts at least SOK3_BENCH_MIN_BATCH seconds.
 *
 * Also the benchmarks' shared command line (--reference FILE [--repeats N]) and the reader of the
 * reference CSV that sok3ref writes. Printing: the command-line helpers print their usage and
 * input errors on stderr; the timing functions never print. */
#ifndef SOK3_BENCH_HARNESS_H
#define SOK3_BENCH_HARNESS_H

#define SOK3_BENCH_MIN_BATCH 2e-3 /* [s]: the two clock reads are < 0.2% of a batch */

/* The process's CPU time [s]. */
double sok3_bench_cpu_now(void);

/* The median of v[0..n) (sorts v; the mean of the middle two for even n). */
double sok3_bench_median(double *v, int n);

/* One repetition of what is timed; returns 0 on failure. */
typedef int (*sok3_bench_fn)(void *ctx);

/* The number of calls of fn(ctx) per batch so that a batch lasts at least min_seconds, from one
 * timed call, in [1, 2^20]; 0 if that call fails. */
long sok3_bench_batch_size(sok3_bench_fn fn, void *ctx, double min_seconds);

/* Times `batches` (1..64) batches of `per_batch` calls of fn(ctx), one pair of clock reads per
 * batch; the median over the batches of the time per call [s] into *seconds. Returns 0 if a call
 * fails (*seconds untouched). */
int sok3_bench_time(sok3_bench_fn fn, void *ctx, long per_batch, int batches, double *seconds);

/* sok3_bench_batch_size with SOK3_BENCH_MIN_BATCH, then sok3_bench_time. */
int sok3_bench_measure(sok3_bench_fn fn, void *ctx, int batches, double *seconds);

/* ---- the benchmarks' command line ---- */

enum { SOK3_BENCH_MAX_REPEATS = 64 };

typedef struct sok3_bench_args {
    const char *reference; /* --reference FILE */
    int repeats;           /* --repeats N: batches per measurement */
} sok3_bench_args;

/* Parses argv[1..argc) as --reference FILE [--repeats N (1..64)] (repeats defaults to
 * default_repeats). Returns 1, or 0 after the usage line on stderr (exit status 2). */
int sok3_bench_parse_args(int argc, char **argv, const char *program, int default_repeats, sok3_bench_args *a);

/* Reads a reference CSV: a header line, then nrows rows t,c1,c2,... at t = k/8, k = 0..nrows-1;
 * c1..c_ncols of row k into rows[k * ncols + i] (further columns are ignored). Returns 1, or 0
 * after a message naming the file and describing the expected columns (what) on stderr. */
int sok3_bench_read_reference(const char *program, const char *path, int nrows, int ncols, const char *what,
                              double *rows);

#endif /* SOK3_BENCH_HARNESS_H */
