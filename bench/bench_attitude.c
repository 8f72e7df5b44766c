/* The attitude methods on the paper's scene (paper_s4, [0, 30], from the identity): the analog of
 * the paper's Table 1 and ns/step.
 *
 * As in the paper, Pi(t) comes from Lewis-Simo at dt = 2^-12, sampled at each coarser dt. Times
 * are those of the attitude steps alone (CPU time, median of repeats). The error is (69) with
 * attitudes compared, not signs: the maximum over t = k/8 of min(|q - q_std|, |q + q_std|), for
 * three standards q_std:
 *   err(std)   the paper's own: RK4 on the MRP at dt = 2^-12 driven by the same Pi, which leaves
 *              the error of Pi out: the attitude method's error, as in Table 1;
 *   err(ref)   the 40-digit reference (sok3ref): includes the error of Lewis-Simo at 2^-12 in Pi,
 *              about 1.2e-6, the floor of this column;
 *   err(LS dt) the 40-digit reference, the attitude driven by Lewis-Simo at the step's own dt:
 *              end to end, dynamics and attitude (second order for every method but the paper's
 *              first-order variants).
 * The paper's Table 1 (MATLAB, 450 MHz Pentium) is printed beside ours: each of its rows beside
 * the kit's methods of that row (the table1 and paper columns of sok3/methods.def); its Buss and
 * Hairer rows are first order, like the literal variants (MATH.md 1c). "order" is log2 of the error ratio per halving of dt, from the
 * previous row (dt * 8).
 *
 * Times: CPU time per run, the median of N batches of runs (bench/harness.h); the run itself is the
 * Table 1 experiment of `sok3 paper` (apps/paper/table1.h).
 *
 * Usage: bench_attitude --reference FILE [--repeats N]   (N batches, default 7)
 * FILE: CSV t,pi1,pi2,pi3,q1,q2,q3,q4 on t = k/8, k = 0..240 (sok3ref scenes/paper_s4.toml
 * --dt 1/8 --t-end 30). A benchmark, not a test: it prints measured figures and asserts nothing. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "scenes.h"
#include "sok3/attitude.h"
#include "sok3/sok3.h"
#include "sok3/stepper.h"
#include "sok3_parametric.h"
#include "table1.h"

enum { NREF = SOK3_TABLE1_NREF, EFINE = SOK3_TABLE1_EFINE, NFINE = SOK3_TABLE1_NFINE, NDT = 4 };
static const int exps[NDT] = {3, 6, 9, 12};

typedef struct result {
    int ok;
    double cpu, ns_per_step, iterations_per_step;
    double error[3]; /* err(std), err(ref), err(LS dt) */
} result;

/* One method at dt = 2^-e: timed batches on the stored Pi, then the errors (untimed) against the
 * standards std = {ref_q, std_q}. */
static result measure(const sok3_attitude_method *am, const sok3_scene *m, int e, int repeats, double (*pi_fine)[3],
                      double (*const std[2])[4])
{
    result r = {1, 0, 0, 0, {0, 0, 0}};
    double err[2];
    if (!sok3_table1_time(m, am, e, pi_fine, repeats, &r.cpu)) {
        r.ok = 0;
        return r;
    }
    r.ns_per_step = r.cpu / (double)(30L << e) * 1e9;
    if (!sok3_table1_run(m, am, e, pi_fine, std, NULL, err, &r.iterations_per_step)) r.ok = 0;
    r.error[0] = err[1];
    r.error[1] = err[0];
    if (!sok3_table1_run(m, am, e, NULL, std, NULL, err, NULL)) r.ok = 0;
    r.error[2] = err[0];
    return r;
}

static void print_num(double v, const char *fmt, int width)
{
    if (isnan(v))
        printf("%*s", width, "-");
    else
        printf(fmt, width, v);
}

/* ---- Magnus on the exact flow: one trajectory against a batch of eight ---- */

enum { BATCH_STEPS = 240 }; /* [0, 30] at dt = 1/8 */

typedef struct batch_run {
    const sok3_attitude_method *am;
    const sok3_system *sys[SOK3_BATCH_LANES];
    double pi0[SOK3_BATCH_LANES][3], q0[SOK3_BATCH_LANES][4];
    double (*pi1)[3];                   /* lane 0's momenta, BATCH_STEPS + 1 points */
    double (*pi8)[3][SOK3_BATCH_LANES]; /* every lane's, lane-minor */
    double (*q1)[4];
    double (*q8)[4][SOK3_BATCH_LANES];
} batch_run;

/* sok3_attitude_walk over lane 0's track (set-up included, as a user runs it) */
static int walk_one(void *ctx)
{
    batch_run *r = ctx;
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_attitude_state st;
    return sok3_attitude_init(&st, r->q0[0]) == SOK3_OK &&
           sok3_attitude_walk(r->am, r->sys[0], &w, 0.125, BATCH_STEPS, (const double(*)[3])r->pi1, &st, r->q1) == SOK3_OK;
}

/* sok3_attitude_batch_walk over the eight tracks */
static int walk_eight(void *ctx)
{
    batch_run *r = ctx;
    static sok3_attitude_batch b;
    if (sok3_attitude_batch_init(&b, r->am, r->sys, (const double(*)[4])r->q0, SOK3_BATCH_LANES) != SOK3_OK ||
        sok3_attitude_batch_walk(&b, 0.125, BATCH_STEPS, (const double(*)[3][SOK3_BATCH_LANES])r->pi8, r->q8) != SOK3_OK)
        return 0;
    return b.status[0] == SOK3_OK;
}

/* ns per step of magnus4 and magnus6 on paper_s4's exact flow (dt = 1/8), one trajectory by
 * sok3_attitude_walk and eight (the body perturbed by 1e-3 l per lane) by sok3_attitude_batch_walk,
 * per lane; lane 0 of the batch equals the walk bit for bit (tests/test_attitude.cpp). */
static int batch_rows(const sok3_scene *m, int repeats)
{
    static double par[SOK3_BATCH_LANES][SOK3_PARAMETRIC_NPAR];
    static sok3_system sys[SOK3_BATCH_LANES];
    static double pi1[BATCH_STEPS + 1][3], pi8[BATCH_STEPS + 1][3][SOK3_BATCH_LANES], q1[BATCH_STEPS][4],
        q8[BATCH_STEPS][4][SOK3_BATCH_LANES];
    batch_run r = {.pi1 = pi1, .pi8 = pi8, .q1 = q1, .q8 = q8};
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        const double *I0 = m->system->inertia, I[3] = {I0[0] * (1 + 1e-3 * l), I0[1], I0[2]};
        if (sok3_system_bind(&sys[l], &sok3_parametric, I, m->system->gains, par[l], SOK3_PARAMETRIC_NPAR) != SOK3_OK)
            return 1;
        r.sys[l] = &sys[l];
        memcpy(r.pi0[l], m->pi0, sizeof r.pi0[l]);
        memcpy(r.q0[l], m->attitude0, sizeof r.q0[l]);
    }
    sok3_exact_batch eb;
    if (sok3_exact_batch_init(&eb, r.sys, (const double(*)[3])r.pi0, SOK3_BATCH_LANES, 0.125, SOK3_EXACT_RESYNC) != SOK3_OK ||
        sok3_exact_batch_walk(&eb, BATCH_STEPS, pi8 + 1) != SOK3_OK || eb.status[0] != SOK3_OK) {
        fprintf(stderr, "bench_attitude: the exact flow's batch failed\n");
        return 1;
    }
    for (int l = 0; l < SOK3_BATCH_LANES; ++l)
        for (int i = 0; i < 3; ++i) pi8[0][i][l] = r.pi0[l][i];
    for (long k = 0; k <= BATCH_STEPS; ++k)
        for (int i = 0; i < 3; ++i) pi1[k][i] = pi8[k][i][0];
    printf("Magnus on paper_s4's exact flow (dt = 1/8, [0, 30], set-up included): ns per step of one trajectory\n"
           "(sok3_attitude_walk) and per lane of eight (sok3_attitude_batch_walk), median of %d batches\n\n", repeats);
    printf("%-13s %12s %12s %8s\n", "method", "walk", "batch/lane", "ratio");
    const sok3_attitude_method *const methods[2] = {&sok3_attitude_magnus4, &sok3_attitude_magnus6};
    for (int k = 0; k < 2; ++k) {
        r.am = methods[k];
        double one, eight;
        if (!sok3_bench_measure(walk_one, &r, repeats, &one) || !sok3_bench_measure(walk_eight, &r, repeats, &eight) ||
            memcmp(q1[BATCH_STEPS - 1], (double[4]){q8[BATCH_STEPS - 1][0][0], q8[BATCH_STEPS - 1][1][0],
                                                    q8[BATCH_STEPS - 1][2][0], q8[BATCH_STEPS - 1][3][0]},
                   sizeof q1[0]) != 0) {
            fprintf(stderr, "bench_attitude: %s: the walk or the batch failed, or lane 0 differs from the walk\n", r.am->name);
            return 1;
        }
        const double a = one / BATCH_STEPS * 1e9, b = eight / BATCH_STEPS / SOK3_BATCH_LANES * 1e9;
        printf("%-13s %12.1f %12.1f %7.2fx\n", r.am->name, a, b, a / b);
    }
    return 0;
}

/* ---- the attitude error angle: the kit's own arctangent against libm's ---- */

enum { ANGLES = 4096 };

typedef struct angle_run {
    double p[4];
    double (*q)[4][SOK3_BATCH_LANES]; /* ANGLES / SOK3_BATCH_LANES blocks, lane-minor */
    double *out;
} angle_run;

static int angles_batch(void *ctx)
{
    angle_run *r = ctx;
    for (int b = 0; b < ANGLES / SOK3_BATCH_LANES; ++b)
        sok3_quat_angle_batch(r->p, (const double(*)[SOK3_BATCH_LANES])r->q[b], r->out + b * SOK3_BATCH_LANES);
    return 1;
}

/* attitude i of the run's lane-minor blocks */
static void angle_q(const angle_run *r, int i, double q[4])
{
    for (int k = 0; k < 4; ++k) q[k] = r->q[i / SOK3_BATCH_LANES][k][i % SOK3_BATCH_LANES];
}

/* 2 atan2(|v|, |w|) of conj(p) (x) q by libm: the formula sok3_quat_angle replaces */
static double libm_angle(const double p[4], const double q[4])
{
    double d[4];
    sok3_quat_mul((const double[4]){-p[0], -p[1], -p[2], p[3]}, q, d);
    return 2 * atan2(sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), fabs(d[3]));
}

/* one angle at a time, by f */
static int angles_by(angle_run *r, double (*f)(const double *, const double *))
{
    for (int i = 0; i < ANGLES; ++i) {
        double q[4];
        angle_q(r, i, q);
        r->out[i] = f(r->p, q);
    }
    return 1;
}

static int angles_scalar(void *ctx) { return angles_by(ctx, sok3_quat_angle); }

static int angles_libm(void *ctx) { return angles_by(ctx, libm_angle); }

/* ns per angle of random unit attitudes to one target: the batch, the scalar function, libm's
 * atan2; and their largest difference from libm's in ulps */
static int angle_rows(int repeats)
{
    static double q[ANGLES / SOK3_BATCH_LANES][4][SOK3_BATCH_LANES], out[ANGLES];
    angle_run r = {{0.1, -0.2, 0.3, 0.9}, q, out};
    uint64_t g = 0x853c49e6748fea9bu;
    for (int i = 0; i < ANGLES; ++i) {
        double v[4], n = 0;
        for (int k = 0; k < 4; ++k) {
            g = g * 6364136223846793005u + 1442695040888963407u;
            v[k] = (double)(g >> 11) * 0x1p-52 - 1;
            n += v[k] * v[k];
        }
        for (int k = 0; k < 4; ++k) q[i / SOK3_BATCH_LANES][k][i % SOK3_BATCH_LANES] = v[k] / sqrt(n);
    }
    double tb, ts, tl, worst = 0;
    if (!sok3_bench_measure(angles_batch, &r, repeats, &tb) || !sok3_bench_measure(angles_scalar, &r, repeats, &ts) ||
        !sok3_bench_measure(angles_libm, &r, repeats, &tl))
        return 1;
    angles_batch(&r);
    for (int i = 0; i < ANGLES; ++i) {
        double qi[4];
        angle_q(&r, i, qi);
        const double ref = libm_angle(r.p, qi), e = fabs(out[i] - ref) / (nextafter(ref, INFINITY) - ref);
        worst = e > worst ? e : worst;
    }
    printf("\nthe attitude error angle (%d random attitudes to one target), ns per angle, median of %d batches\n"
           "  sok3_quat_angle_batch %6.1f   sok3_quat_angle %6.1f   2 atan2 (libm) %6.1f   "
           "largest difference from libm %.0f ulps\n",
           ANGLES, repeats, tb / ANGLES * 1e9, ts / ANGLES * 1e9, tl / ANGLES * 1e9, worst);
    return 0;
}

int main(int argc, char **argv)
{
    static double ref_q[NREF][4], std_q[NREF][4]; /* the 40-digit reference; the paper's standard */
    static double ref_rows[NREF][7];
    sok3_bench_args args;
    if (!sok3_bench_parse_args(argc, argv, "bench_attitude", 7, &args)) return 2;
    if (!sok3_bench_read_reference("bench_attitude", args.reference, NREF, 7, "t,pi1,pi2,pi3,q1,q2,q3,q4",
                                   &ref_rows[0][0]))
        return 2;
    for (int k = 0; k < NREF; ++k) memcpy(ref_q[k], &ref_rows[k][3], sizeof ref_q[k]);
    const int repeats = args.repeats;
    const sok3_scene *m = sok3_scene_find("paper_s4");
    double (*pi_fine)[3] = malloc(sizeof *pi_fine * (NFINE + 1)); /* Lewis-Simo at 2^-12: t = k 2^-12 */
    if (!m || !pi_fine) {
        fprintf(stderr, "bench_attitude: cannot set up paper_s4\n");
        return 1;
    }
    {
        sok3_workspace ws;
        sok3_workspace_init(&ws);
        memcpy(pi_fine[0], m->pi0, sizeof pi_fine[0]);
        for (long k = 1; k <= NFINE; ++k) {
            memcpy(pi_fine[k], pi_fine[k - 1], sizeof pi_fine[k]);
            if (sok3_lewis_simo.step(m->system, &ws, ldexp(1.0, -EFINE), pi_fine[k], NULL)) {
                fprintf(stderr, "bench_attitude: Lewis-Simo failed at step %ld\n", k);
                return 1;
            }
        }
    }
    double (*const std[2])[4] = {ref_q, std_q};
    {
        double err[2];
        double (*const ref_only[2])[4] = {ref_q, NULL};
        const sok3_attitude_method *standard = paper_method(SOK3_TABLE1_NONE, SOK3_PAPER_STANDARD);
        if (!standard || !sok3_table1_run(m, standard, EFINE, pi_fine, ref_only, std_q, err, NULL)) {
            fprintf(stderr, "bench_attitude: the RK4 standard failed\n");
            return 1;
        }
        printf("paper_s4, [0, 30], q(0) = identity, Pi from Lewis-Simo at dt = 2^-12; CPU time of the attitude steps,\n"
               "median of %d batches; errors (69) on t = k/8 against: std = RK4 at 2^-12 on the same Pi (the paper's\n"
               "standard), ref = %s (40 digits; the paper's standard is %.2e from it),\n"
               "LS dt = the same reference with the attitude driven by Lewis-Simo at dt. Paper: Table 1.\n\n",
               repeats, args.reference, err[0]);
    }
    printf("%-13s %6s %9s %8s %6s %11s %5s %11s %5s %11s %5s | %-6s %7s %11s %5s\n", "method", "dt", "CPU s", "ns/step",
           "iter", "err(std)", "order", "err(ref)", "order", "err(LS dt)", "order", "paper", "CPU s", "error", "order");
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        const int row = paper_row(am->name);
        double prev[3] = {NAN, NAN, NAN}, prev_paper = NAN;
        for (int j = 0; j < NDT; ++j) {
            const result r = measure(am, m, exps[j], repeats, pi_fine, std);
            printf("%-13s  2^-%-2d ", j == 0 ? am->name : "", exps[j]);
            if (!r.ok) {
                printf("%9s\n", "failed");
                prev[0] = prev[1] = prev[2] = NAN;
                continue;
            }
            printf("%9.2e %8.1f %6.2f", r.cpu, r.ns_per_step, r.iterations_per_step);
            for (int c = 0; c < 3; ++c) {
                if (r.error[c] == 0) { /* RK4 at 2^-12 against itself */
                    printf(" %11s %5s", "(standard)", "-");
                    prev[c] = NAN;
                    continue;
                }
                printf(" %11.4e ", r.error[c]);
                print_num(log2(prev[c] / r.error[c]) / 3, "%*.2f", 5);
                prev[c] = r.error[c];
            }
            printf(" | ");
            if (row >= 0) {
                printf("%-6s ", j == 0 ? paper_rows[row] : "");
                print_num(paper_cpu[row][j], "%*.2f", 7);
                printf(" ");
                print_num(paper_err[row][j], "%*.4e", 11);
                printf(" ");
                print_num(log2(prev_paper / paper_err[row][j]) / 3, "%*.2f", 5);
                prev_paper = paper_err[row][j];
            }
            printf("\n");
        }
        printf("\n");
    }
    free(pi_fine);
    return batch_rows(m, args.repeats) || angle_rows(args.repeats);
}
