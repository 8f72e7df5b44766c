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
 * The paper's Table 1 (MATLAB, 450 MHz Pentium) is printed beside ours: its Heun is mrp_heun, its
 * AKW quaternion (61) is akw_exp, and its Buss and Hairer rows are first order, like buss_paper
 * and hairer_paper (MATH.md 1c). "order" is log2 of the error ratio per halving of dt, from the
 * previous row (dt * 8).
 *
 * Usage: bench_attitude --reference FILE [--repeats N]
 * FILE: CSV t,pi1,pi2,pi3,q1,q2,q3,q4 on t = k/8, k = 0..240 (sok3ref scenes/paper_s4.toml
 * --dt 1/8 --t-end 30). A benchmark, not a test: it prints measured figures and asserts nothing. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sok3/attitude.h"
#include "sok3/sok3.h"
#include "scenes.h"
#include "sok3/stepper.h"
#include "table1.h"

enum { NREF = 241, EFINE = 12, NFINE = 30 << EFINE, NDT = 4 };
static const int exps[NDT] = {3, 6, 9, 12};
static double ref_q[NREF][4], std_q[NREF][4]; /* the 40-digit reference; the paper's standard */
static double (*pi_fine)[3]; /* Lewis-Simo at 2^-12: pi_fine[k] at t = k 2^-12 */


static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int read_reference(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    char line[2048];
    int n = 0;
    if (!fgets(line, sizeof line, f)) n = -1; /* header */
    while (n >= 0 && n < NREF && fgets(line, sizeof line, f)) {
        double t, p[3];
        if (sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &p[0], &p[1], &p[2], &ref_q[n][0], &ref_q[n][1],
                   &ref_q[n][2], &ref_q[n][3]) != 8 ||
            fabs(t - n / 8.0) > 1e-12) {
            n = -1;
            break;
        }
        ++n;
    }
    fclose(f);
    return n == NREF;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

typedef struct result {
    int ok;
    double cpu, ns_per_step, iterations_per_step;
    double error[3]; /* err(std), err(ref), err(LS dt) */
} result;

/* Run am at dt = 2^-e over [0, 30]: Pi from pi_fine (ls_dt = 0) or from Lewis-Simo at dt; the
 * attitude at t = k/8 into out (if not NULL), the errors against ref_q and std_q into err[2]. */
static int run(const sok3_attitude_method *am, const sok3_model *m, int e, int ls_dt, double (*out)[4], double err[2],
               double *iterations_per_step)
{
    const double dt = ldexp(1.0, -e);
    const long n = 30L << e, stride = 1L << (EFINE - e), every = 1L << (e - 3);
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_workspace ws;
    sok3_workspace_init(&ws);
    sok3_attitude_state st;
    sok3_attitude_init(&st, m->attitude0);
    double pi[3] = {m->pi0[0], m->pi0[1], m->pi0[2]};
    err[0] = err[1] = 0;
    if (out) memcpy(out[0], st.q, sizeof out[0]);
    for (long s = 1; s <= n; ++s) {
        double next[3];
        if (!ls_dt) {
            memcpy(pi, pi_fine[(s - 1) * stride], sizeof pi);
            memcpy(next, pi_fine[s * stride], sizeof next);
        } else {
            memcpy(next, pi, sizeof next);
            if (sok3_ls_step(m, &ws, dt, next, NULL)) return 0;
        }
        if (am->step(m, &w, dt, pi, next, &st)) return 0;
        memcpy(pi, next, sizeof pi);
        if (s % every == 0) {
            const double dr = sok3_quat_distance(st.q, ref_q[s / every]), ds = sok3_quat_distance(st.q, std_q[s / every]);
            if (dr > err[0]) err[0] = dr;
            if (ds > err[1]) err[1] = ds;
            if (out) memcpy(out[s / every], st.q, sizeof out[0]);
        }
    }
    if (iterations_per_step) *iterations_per_step = (double)w.iterations / (double)n;
    return 1;
}

/* One method at dt = 2^-e: timed runs on the stored Pi, then the errors (untimed). */
static result measure(const sok3_attitude_method *am, const sok3_model *m, int e, int repeats)
{
    const double dt = ldexp(1.0, -e);
    const long n = 30L << e, stride = 1L << (EFINE - e);
    result r = {1, 0, 0, 0, {0, 0, 0}};
    double times[64], err[2];
    for (int rep = 0; rep < repeats; ++rep) {
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state st;
        sok3_attitude_init(&st, m->attitude0);
        const double t0 = cpu_now();
        for (long s = 0; s < n; ++s)
            if (am->step(m, &w, dt, pi_fine[s * stride], pi_fine[(s + 1) * stride], &st)) {
                r.ok = 0;
                return r;
            }
        times[rep] = cpu_now() - t0;
    }
    qsort(times, (size_t)repeats, sizeof times[0], cmp);
    r.cpu = times[repeats / 2];
    r.ns_per_step = r.cpu / (double)n * 1e9;
    if (!run(am, m, e, 0, NULL, err, &r.iterations_per_step)) r.ok = 0;
    r.error[0] = err[1];
    r.error[1] = err[0];
    if (!run(am, m, e, 1, NULL, err, NULL)) r.ok = 0;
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

int main(int argc, char **argv)
{
    const char *reference = NULL;
    int repeats = 7;
    for (int i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--reference") == 0 && i + 1 < argc) {
            reference = argv[++i];
        } else if (strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
            repeats = atoi(argv[++i]);
        } else {
            fprintf(stderr, "usage: bench_attitude --reference FILE [--repeats N]\n");
            return 2;
        }
    }
    if (!reference || repeats < 1 || repeats > 64) {
        fprintf(stderr, "usage: bench_attitude --reference FILE [--repeats N (1..64)]\n");
        return 2;
    }
    if (!read_reference(reference)) {
        fprintf(stderr, "bench_attitude: %s: expected %d rows t,pi1,pi2,pi3,q1,q2,q3,q4 at t = k/8, k = 0..240, after a header\n",
                reference, NREF);
        return 2;
    }
    const sok3_model *m = sok3_scene_find("paper_s4");
    pi_fine = malloc(sizeof *pi_fine * (NFINE + 1));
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
            if (sok3_ls_step(m, &ws, ldexp(1.0, -EFINE), pi_fine[k], NULL)) {
                fprintf(stderr, "bench_attitude: Lewis-Simo failed at step %ld\n", k);
                return 1;
            }
        }
    }
    {
        double err[2];
        memcpy(std_q, ref_q, sizeof std_q); /* placeholder while the standard itself is computed */
        if (!run(&sok3_attitude_rk4, m, EFINE, 0, std_q, err, NULL)) {
            fprintf(stderr, "bench_attitude: the RK4 standard failed\n");
            return 1;
        }
        printf("paper_s4, [0, 30], q(0) = identity, Pi from Lewis-Simo at dt = 2^-12; CPU time of the attitude steps,\n"
               "median of %d repeats; errors (69) on t = k/8 against: std = RK4 at 2^-12 on the same Pi (the paper's\n"
               "standard), ref = %s (40 digits; the paper's standard is %.2e from it),\n"
               "LS dt = the same reference with the attitude driven by Lewis-Simo at dt. Paper: Table 1.\n\n",
               repeats, reference, err[0]);
    }
    printf("%-13s %6s %9s %8s %6s %11s %5s %11s %5s %11s %5s | %-6s %7s %11s %5s\n", "method", "dt", "CPU s", "ns/step",
           "iter", "err(std)", "order", "err(ref)", "order", "err(LS dt)", "order", "paper", "CPU s", "error", "order");
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        const int row = paper_row(am->name);
        double prev[3] = {NAN, NAN, NAN}, prev_paper = NAN;
        for (int j = 0; j < NDT; ++j) {
            const result r = measure(am, m, exps[j], repeats);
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
    return 0;
}
