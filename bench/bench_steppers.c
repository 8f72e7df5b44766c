/* Speed against error of the steppers on the paper's scene (paper_s4, T = 30): ns/step (median of
 * repeats), Newton iterations per step and the error (53) against a high-precision reference, for
 *   - Lewis-Simo and Munthe-Kaas with the specialised kernels; for Lewis-Simo also without the
 *     fused ls_newton kernel (ls_residual and a 3x3 solve) and without the history predictor,
 *     to show what each contributes,
 *   - the same with the parametric kernels bound to the scene, and Lewis-Simo batched
 *     (sok3_lewis_simo_batch_step: 8 trajectories per call on the batched kernels, per trajectory;
 *     and sok3_lewis_simo_batch_walk, the whole run in one call),
 *   - a plain generic Lewis-Simo (3x3 matrices, LU solves, finite-difference Jacobian) as the
 *     baseline a user would write without the generator.
 * Then the batched exact flow by its parts (sok3_exact_batch, 8 lanes of paper_s4 at dt = 1/8): the
 * set-up per lane, a whole T = 30 run per trajectory-step (set-up included: what `sok3 ensemble`
 * does per sample), and the walk alone over long runs (the same batch walked on, 256 points per
 * call into one cache-sized buffer), with the default re-synchronisation and without it.
 * Times: CPU time per step, the median of N batches of whole runs (bench/harness.h; a batch lasts at
 * least 2 ms, its size set by one warm-up run).
 * Usage: bench_steppers --reference FILE [--repeats N]   (N batches, default 31)
 * FILE: CSV t,pi1,pi2,pi3,... of the reference on the grid t = k/8 (sok3ref --dt 1/8 --t-end 30).
 * A benchmark, not a test: it prints measured figures and asserts nothing about time. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "scenes.h"
#include "sok3/sok3.h"
#include "sok3/stepper.h"
#include "sok3_parametric.h"

enum { NREF = 241 }; /* t = 0, 1/8, ..., 30 */

/* ---- the generic baseline: what one writes with 3x3 matrix routines ---- */

typedef struct generic_body {
    double k[3], s[3];
} generic_body;

/* Solve a x = b (3x3, partial pivoting). */
static int lu_solve(const double ain[9], const double bin[3], double x[3])
{
    double a[9], b[3];
    memcpy(a, ain, sizeof a);
    memcpy(b, bin, sizeof b);
    for (int c = 0; c < 3; ++c) {
        int p = c;
        for (int r = c + 1; r < 3; ++r)
            if (fabs(a[3 * r + c]) > fabs(a[3 * p + c])) p = r;
        if (a[3 * p + c] == 0) return 0;
        for (int k = 0; k < 3; ++k) {
            double t = a[3 * c + k];
            a[3 * c + k] = a[3 * p + k];
            a[3 * p + k] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < 3; ++r) {
            double l = a[3 * r + c] / a[3 * c + c];
            for (int k = c; k < 3; ++k) a[3 * r + k] -= l * a[3 * c + k];
            b[r] -= l * b[c];
        }
    }
    for (int c = 2; c >= 0; --c) {
        double s = b[c];
        for (int k = c + 1; k < 3; ++k) s -= a[3 * c + k] * x[k];
        x[c] = s / a[3 * c + c];
    }
    return 1;
}

/* C(X) pi = (1 + Y/2)^-1 (1 - Y/2) pi with Y = hat(x) Kmat. */
static int generic_c_pi(const generic_body *b, const double x[3], const double pi[3], double out[3])
{
    const double hat[9] = {0, -x[2], x[1], x[2], 0, -x[0], -x[1], x[0], 0};
    double y[9], plus[9], rhs[3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) y[3 * i + j] = hat[3 * i + j] * b->k[j];
    for (int i = 0; i < 9; ++i) plus[i] = (i % 4 == 0) + y[i] / 2;
    for (int i = 0; i < 3; ++i) rhs[i] = pi[i] - (y[3 * i] * pi[0] + y[3 * i + 1] * pi[1] + y[3 * i + 2] * pi[2]) / 2;
    return lu_solve(plus, rhs, out);
}

static int generic_f(const generic_body *b, const double x[3], const double pi[3], double dt, double f[3])
{
    double c[3];
    if (!generic_c_pi(b, x, pi, c)) return 0;
    for (int i = 0; i < 3; ++i) f[i] = b->s[i] * x[i] - dt / 2 * (pi[i] + c[i]);
    return 1;
}

static int generic_ls_step(const generic_body *b, double dt, double pi[3], double tol, int max_iter, int *iters)
{
    double x[3], f[3], j[9], dx[3], scale = 0;
    for (int i = 0; i < 3; ++i) {
        x[i] = dt * pi[i] / b->s[i];
        scale = fmax(scale, fabs(x[i]));
    }
    for (int it = 1; it <= max_iter; ++it) {
        if (!generic_f(b, x, pi, dt, f)) return 0;
        for (int c = 0; c < 3; ++c) { /* forward differences */
            double xh[3] = {x[0], x[1], x[2]}, fh[3];
            const double h = 1e-7 * fmax(fabs(x[c]), scale);
            xh[c] += h;
            if (!generic_f(b, xh, pi, dt, fh)) return 0;
            for (int r = 0; r < 3; ++r) j[3 * r + c] = (fh[r] - f[r]) / h;
        }
        if (!lu_solve(j, f, dx)) return 0;
        double n = 0;
        for (int i = 0; i < 3; ++i) {
            x[i] -= dx[i];
            n = fmax(n, fabs(dx[i]));
        }
        if (n <= tol * scale) {
            double c[3];
            if (!generic_c_pi(b, x, pi, c)) return 0;
            memcpy(pi, c, sizeof c);
            *iters += it;
            return 1;
        }
    }
    return 0;
}

/* ---- one measured run ---- */

typedef struct result {
    double ns_per_step, iterations_per_step, error;
    int ok;
} result;

enum kind {
    LS_SPEC,
    LS_RESIDUAL,
    LS_NOHISTORY,
    MK_SPEC,
    LS_PAR,
    LS_BATCH,
    LS_BATCH_WALK,
    MK_PAR,
    LS_GENERIC,
    EXACT_SPEC,
    EXACT_PAR,
    EXACT_CURSOR,
    EXACT_WALK,
    EXACT_BATCH,
    NKINDS
};
static const char *const kind_names[] = {"lewis_simo specialised",
                                         "  ls_residual + solve, no ls_newton",
                                         "  no history predictor",
                                         "munthe_kaas specialised",
                                         "lewis_simo parametric",
                                         "  batch: 8 trajectories (per lane)",
                                         "  batch walk (per lane)",
                                         "munthe_kaas parametric",
                                         "lewis_simo generic (FD Jacobian)",
                                         "exact_flow specialised",
                                         "exact_flow parametric",
                                         "  cursor: sok3_exact_cursor_next",
                                         "  cursor: sok3_exact_cursor_walk",
                                         "  batch: 8 trajectories (per lane)"};

/* One whole run over [0, 30], the unit that is timed: the steps and, every 1/8, the error (53). */
typedef struct run {
    enum kind kind;
    const sok3_system *sys;
    const double *pi0;
    const generic_body *gb;
    double (*ref)[3];
    double dt;
    long n, every;
    double error, iterations_per_step; /* of the last run */
    double (*traj)[3];                  /* EXACT_WALK: n points */
    double (*traj8)[3][SOK3_BATCH_LANES]; /* EXACT_BATCH: n points of each lane, lane-minor */
} run;

/* The error (53) of a walked trajectory, point s at q[(s - 1) stride] (its components `comp`
 * apart), on the reference grid. */
static void walk_errors(run *r, const double *q0, size_t stride, size_t comp)
{
    double err = 0;
    for (long s = r->every; s <= r->n; s += r->every) {
        const double *p = r->ref[s / r->every], *q = q0 + (size_t)(s - 1) * stride;
        const double e0 = q[0] - p[0], e1 = q[comp] - p[1], e2 = q[2 * comp] - p[2];
        const double e = sqrt(e0 * e0 + e1 * e1 + e2 * e2);
        if (e > err) err = e;
    }
    r->error = err;
    r->iterations_per_step = 0;
}

/* The batched Lewis-Simo kinds' lanes: 8 trajectories of sys from pi scaled by 1 + 1e-3 l */
static int ls_lanes(sok3_lewis_simo_batch *b, const sok3_system *sys, const double pi[3], double (*p8)[SOK3_BATCH_LANES])
{
    const sok3_system *sys8[SOK3_BATCH_LANES];
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        sys8[l] = sys;
        for (int i = 0; i < 3; ++i) p8[i][l] = pi[i] * (1 + 1e-3 * l);
    }
    return sok3_lewis_simo_batch_init(b, sys8, SOK3_BATCH_LANES) == SOK3_OK;
}

static int run_once(void *ctx)
{
    run *r = ctx;
    const sok3_system *sys = r->sys;
    sok3_workspace w;
    sok3_workspace_init(&w);
    if (r->kind == LS_NOHISTORY) w.extrapolation = 0;
    double pi[3] = {r->pi0[0], r->pi0[1], r->pi0[2]}, err = 0;
    int generic_iters = 0;
    sok3_exact_cursor cur; /* the cursor kinds: set up in the timed run, as a user would */
    if ((r->kind == EXACT_CURSOR || r->kind == EXACT_WALK) &&
        sok3_exact_cursor_init(&cur, sys, pi, r->dt, w.exact_resync) != SOK3_OK)
        return 0;
    if (r->kind == EXACT_BATCH) { /* 8 lanes of the same scene (lane 0 checked), per lane-step */
        static sok3_exact_batch b;
        const sok3_system *sys8[SOK3_BATCH_LANES];
        double p8[SOK3_BATCH_LANES][3];
        for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
            sys8[l] = sys;
            for (int i = 0; i < 3; ++i) p8[l][i] = pi[i] * (1 + 1e-3 * l);
        }
        if (sok3_exact_batch_init(&b, sys8, (const double(*)[3])p8, SOK3_BATCH_LANES, r->dt, w.exact_resync) ||
            sok3_exact_batch_walk(&b, r->n, r->traj8) || b.status[0])
            return 0;
        walk_errors(r, &r->traj8[0][0][0], 3 * SOK3_BATCH_LANES, SOK3_BATCH_LANES);
        return 1;
    }
    if (r->kind == LS_BATCH) { /* 8 lanes of the parametric scene (lane 0 checked), per lane-step */
        static sok3_lewis_simo_batch b;
        double p8[3][SOK3_BATCH_LANES];
        if (!ls_lanes(&b, sys, pi, p8)) return 0;
        for (long s = 1; s <= r->n; ++s) {
            if (sok3_lewis_simo_batch_step(&b, r->dt, p8) || b.status[0]) return 0;
            if (s % r->every == 0) {
                const double *p = r->ref[s / r->every];
                const double e = sqrt((p8[0][0] - p[0]) * (p8[0][0] - p[0]) + (p8[1][0] - p[1]) * (p8[1][0] - p[1]) +
                                      (p8[2][0] - p[2]) * (p8[2][0] - p[2]));
                if (e > err) err = e;
            }
        }
        r->error = err;
        r->iterations_per_step = (double)b.w[0].iterations / (double)r->n;
        return 1;
    }
    if (r->kind == LS_BATCH_WALK) { /* the same lanes by sok3_lewis_simo_batch_walk: the run in one call */
        static sok3_lewis_simo_batch b;
        double p8[3][SOK3_BATCH_LANES];
        if (!ls_lanes(&b, sys, pi, p8) || sok3_lewis_simo_batch_walk(&b, r->dt, r->n, p8, r->traj8) || b.status[0])
            return 0;
        walk_errors(r, &r->traj8[0][0][0], 3 * SOK3_BATCH_LANES, SOK3_BATCH_LANES);
        r->iterations_per_step = (double)b.w[0].iterations / (double)r->n;
        return 1;
    }
    if (r->kind == EXACT_WALK) { /* the whole trajectory in one call, then the errors */
        if (sok3_exact_cursor_walk(&cur, r->n, r->traj) != SOK3_OK) return 0;
        walk_errors(r, &r->traj[0][0], 3, 1);
        return 1;
    }
    for (long s = 1; s <= r->n; ++s) {
        int rc;
        switch (r->kind) {
        case LS_SPEC:
        case LS_RESIDUAL:
        case LS_NOHISTORY:
        case LS_PAR: rc = sok3_lewis_simo.step(sys, &w, r->dt, pi, NULL); break;
        case MK_SPEC:
        case MK_PAR: rc = sok3_munthe_kaas.step(sys, &w, r->dt, pi, NULL); break;
        case EXACT_SPEC:
        case EXACT_PAR: rc = sok3_exact_flow.step(sys, &w, r->dt, pi, NULL); break;
        case EXACT_CURSOR: rc = sok3_exact_cursor_next(&cur, pi); break;
        default: rc = generic_ls_step(r->gb, r->dt, pi, w.tol, w.max_iter, &generic_iters) ? SOK3_OK : SOK3_ENOCONV;
        }
        if (rc) return 0;
        if (s % r->every == 0) { /* (53), on the reference grid; cheap next to a step */
            const double *p = r->ref[s / r->every];
            const double e = sqrt((pi[0] - p[0]) * (pi[0] - p[0]) + (pi[1] - p[1]) * (pi[1] - p[1]) +
                                  (pi[2] - p[2]) * (pi[2] - p[2]));
            if (e > err) err = e;
        }
    }
    r->error = err;
    r->iterations_per_step =
        r->kind == LS_GENERIC ? (double)generic_iters / (double)r->n : (double)w.iterations / (double)r->n;
    return 1;
}

/* ---- the batched exact flow by its parts ---- */

enum { PART_ROWS = 256 };

typedef struct part_run {
    const sok3_system *sys8[SOK3_BATCH_LANES];
    double pi0[SOK3_BATCH_LANES][3];
    double dt;
    int resync;
    long n;      /* points per call; 0: set-up only */
    int walk_on; /* 1: walk the same batch on (set up once), else set up in every call */
    sok3_exact_batch b;
    double rows[PART_ROWS][3][SOK3_BATCH_LANES];
} part_run;

static int part_once(void *ctx)
{
    part_run *r = ctx;
    if (!r->walk_on &&
        sok3_exact_batch_init(&r->b, r->sys8, (const double(*)[3])r->pi0, SOK3_BATCH_LANES, r->dt, r->resync))
        return 0;
    for (long k = 0; k < r->n; k += PART_ROWS) {
        const long m = r->n - k < PART_ROWS ? r->n - k : PART_ROWS;
        if (sok3_exact_batch_walk(&r->b, m, r->rows)) return 0;
    }
    for (int l = 0; l < SOK3_BATCH_LANES; ++l)
        if (r->b.status[l] || (r->n && !(r->rows[0][0][l] - r->rows[0][0][l] == 0))) return 0;
    return 1;
}

/* ns per lane (n = 0) or per lane-step; a negative number if it fails */
static double part_ns(const sok3_scene *spec, long n, int walk_on, int resync, int repeats)
{
    static part_run r;
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        r.sys8[l] = spec->system;
        for (int i = 0; i < 3; ++i) r.pi0[l][i] = spec->pi0[i] * (1 + 1e-3 * l);
    }
    r.dt = 0.125;
    r.resync = resync;
    r.n = n;
    r.walk_on = walk_on;
    if (walk_on && sok3_exact_batch_init(&r.b, r.sys8, (const double(*)[3])r.pi0, SOK3_BATCH_LANES, r.dt, resync))
        return -1;
    double seconds;
    if (!sok3_bench_measure(part_once, &r, repeats, &seconds)) return -1;
    return seconds * 1e9 / SOK3_BATCH_LANES / (double)(n ? n : 1);
}

static result measure(enum kind k, const sok3_system *sys, const double pi0[3], double (*ref)[3], double dt,
                      int repeats)
{
    result res = {0, 0, 0, 1};
    generic_body gb;
    for (int i = 0; i < 3; ++i) {
        gb.k[i] = sys->kdiag[i];
        gb.s[i] = sys->sdiag[i];
    }
    sok3_model residual_model = *sys->model;
    residual_model.ls_newton = NULL; /* the stepper falls back to ls_residual and a 3x3 solve */
    sok3_system residual_path = *sys;
    residual_path.model = &residual_model;
    run r = {k, k == LS_RESIDUAL ? &residual_path : sys, pi0, &gb, ref, dt, (long)(30 / dt + 0.5),
             (long)(0.125 / dt + 0.5), 0, 0, NULL, NULL};
    double seconds;
    if (k == EXACT_WALK && !(r.traj = malloc((size_t)r.n * sizeof *r.traj))) {
        res.ok = 0;
        return res;
    }
    if ((k == EXACT_BATCH || k == LS_BATCH_WALK) && !(r.traj8 = malloc((size_t)r.n * sizeof *r.traj8))) {
        res.ok = 0;
        return res;
    }
    const int ok = sok3_bench_measure(run_once, &r, repeats, &seconds);
    free(r.traj);
    free(r.traj8);
    if (k == EXACT_BATCH || k == LS_BATCH || k == LS_BATCH_WALK) seconds /= SOK3_BATCH_LANES; /* per trajectory */
    if (!ok) {
        res.ok = 0;
        return res;
    }
    res.ns_per_step = seconds / (double)r.n * 1e9;
    res.error = r.error;
    res.iterations_per_step = r.iterations_per_step;
    return res;
}

int main(int argc, char **argv)
{
    static double ref[NREF][3];
    sok3_bench_args args;
    if (!sok3_bench_parse_args(argc, argv, "bench_steppers", 31, &args)) return 2;
    if (!sok3_bench_read_reference("bench_steppers", args.reference, NREF, 3, "t,pi1,pi2,pi3,...", &ref[0][0])) return 2;
    const char *reference = args.reference;
    const int repeats = args.repeats;
    const sok3_scene *spec = sok3_scene_find("paper_s4");
    sok3_system par;
    double parblock[SOK3_PARAMETRIC_NPAR];
    if (!spec || sok3_system_bind(&par, &sok3_parametric, spec->system->inertia, spec->system->gains, parblock,
                                  SOK3_PARAMETRIC_NPAR) != SOK3_OK) {
        fprintf(stderr, "bench_steppers: cannot set up paper_s4\n");
        return 1;
    }
    printf("paper_s4, T = 30, error (53) against the reference %s; median of %d batches\n\n", reference, repeats);
    printf("%-34s %8s %12s %10s %12s\n", "method", "dt", "ns/step", "iter/step", "error");
    double ls_batch6 = -1; /* the batched Lewis-Simo at dt = 2^-6, for the targets */
    for (int e = 3; e <= 12; e += 3) {
        const double dt = ldexp(1.0, -e);
        for (int k = 0; k < NKINDS; ++k) {
            const int parametric = k == LS_PAR || k == LS_BATCH || k == LS_BATCH_WALK || k == MK_PAR || k == EXACT_PAR;
            result r = measure((enum kind)k, parametric ? &par : spec->system, spec->pi0, ref, dt, repeats);
            if (k == LS_BATCH_WALK && e == 6 && r.ok) ls_batch6 = r.ns_per_step;
            if (!r.ok)
                printf("%-34s   2^-%-3d %12s\n", kind_names[k], e, "failed");
            else
                printf("%-34s   2^-%-3d %12.1f %10.2f %12.3e\n", kind_names[k], e, r.ns_per_step, r.iterations_per_step,
                       r.error);
        }
        printf("\n");
    }
    printf("the batched exact flow by its parts: 8 lanes of paper_s4, dt = 1/8; median of %d batches\n", repeats);
    const struct {
        const char *what;
        long n;
        int walk_on, resync;
    } parts[] = {
        {"set-up (sok3_exact_batch_init), ns per lane", 0, 0, SOK3_EXACT_RESYNC},
        {"T = 30 (240 points), set-up included", 240, 0, SOK3_EXACT_RESYNC},
        {"the walk alone, resync 64 (the default)", 8 * PART_ROWS, 1, SOK3_EXACT_RESYNC},
        {"the walk alone, resync 0 (never)", 8 * PART_ROWS, 1, 0},
    };
    double part[sizeof parts / sizeof parts[0]];
    for (size_t i = 0; i < sizeof parts / sizeof parts[0]; ++i) {
        const double ns = part[i] = part_ns(spec, parts[i].n, parts[i].walk_on, parts[i].resync, repeats);
        if (ns < 0)
            printf("  %-50s %12s\n", parts[i].what, "failed");
        else
            printf("  %-50s %12.1f%s\n", parts[i].what, ns, parts[i].n ? " ns per trajectory-step" : "");
    }
    /* the targets of the ensembles' issue, per trajectory-step on one core */
    printf("\ntargets (per trajectory-step, one core):\n");
    printf("  batched exact flow <= 2 ns: T = 30 with set-up %.1f ns, the walk alone %.1f ns: %s\n", part[1], part[2],
           part[1] >= 0 && part[1] <= 2 ? "met" : "not met (bench_floor prints the floor of the addition step)");
    printf("  batched Lewis-Simo <= 20 ns: %.1f ns at dt = 2^-6 (the walk): %s\n", ls_batch6,
           ls_batch6 >= 0 && ls_batch6 <= 20 ? "met" : "not met");
    return 0;
}
