/* sok3 paper [--out DIR] [--quick]: the experiments of the paper's sections 4 and 6 on paper_s4.
 *
 * Writes into DIR (default out/paper/):
 *   fig1.csv, fig1.png   CPU time vs dt, Lewis-Simo and Munthe-Kaas (median of repeats)
 *   fig2.csv, fig2.png   error (53) vs CPU time, against the Jacobi-elliptic exact solution
 *                        (MATH.md 2, sok3/elliptic.h) and against the paper's "LS at 2^-13"
 *   fig3.csv, fig3.png   relative errors of H and K along the trajectory, LS at dt = 1/8 (+ RK4)
 *   fig4.csv, fig4.png   the same for Munthe-Kaas (+ RK4)
 *   table1.csv           the attitude methods: CPU time and error (69), beside the paper's Table 1
 *   fig5.csv, fig5.png   error (69) vs CPU time of the attitude methods
 *   fig_wp.csv, .png     work-precision: error (53) vs CPU time of LS and MK beside GSL's odeiv2
 *                        rk4, rk4imp (fixed dt) and rk8pd (tolerances) when built with GSL
 *                        (SOK3_HAVE_GSL; without it only the kit's methods, and REPORT.md says so)
 *   table_drift.csv      max |H/H0 - 1|, |K/K0 - 1| over T = 10^5 (--quick 10^3), dt = 1/8
 *                        (rk8pd at tol 1e-10)
 *   REPORT.md            every figure, the table beside the paper's numbers, and where and why
 *                        our results differ (MATH.md errata)
 * Everything is first written into DIR/.tmp-XXXXXX; the files are then renamed into DIR, REPORT.md
 * last, so an interrupted or failed run never leaves a half-written report. gnuplot (pngcairo) is
 * checked before anything runs. Progress lines go to stderr.
 *
 * Exit status: 0 success, 2 usage error, 1 a failure (no gnuplot, unwritable DIR, failed step).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "paper.h"
#include "sok3/attitude.h"
#include "elliptic.h"
#include "sok3/sok3.h"
#include "scenes.h"
#include "sok3/stepper.h"
#include "table1.h"
#include "sok3_stabilized_s7.h"
#ifdef SOK3_HAVE_GSL
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_version.h>
#define SOK3_GSL_VERSION GSL_VERSION
#else
#define SOK3_GSL_VERSION "(none)"
#endif

enum { EFINE = 12, NFINE = 30 << EFINE, PATHMAX = 4096, MAXREP = 16 };

static const char paper_usage[] =
    "usage: sok3 paper [--out DIR] [--quick]\n"
    "Runs the experiments of the paper's sections 4 and 6 on the scene paper_s4 and writes into\n"
    "DIR (default out/paper/) fig1..fig9 (.csv and .png, drawn by gnuplot's pngcairo terminal),\n"
    "table1.csv, table89.csv, fig_wp (error vs CPU time of the kit beside GSL's odeiv2 rk4, rk4imp\n"
    "and rk8pd when built with GSL), table_drift.csv (H and K drift over T = 10^5) and REPORT.md\n"
    "(the figures, Table 1 beside the paper's numbers, where and why the results differ, and where\n"
    "each method wins). Progress on stderr.\n"
    "  --out DIR   output directory (created if missing)\n"
    "  --quick     fewer step sizes and repeats (Figs. 1-2 and fig_wp: 2^-3..2^-8, 3 repeats; Table 1:\n"
    "              2^-3, 2^-6, 2^-9; drift over T = 10^3)\n"
    "Exit status: 0 success, 2 usage error, 1 failure (gnuplot missing, DIR not writable, a failed\n"
    "step); on failure nothing is left in DIR but what was there before.\n";

/* ---- state shared by the experiments ---- */

static const sok3_model *model;
static long double (*exact)[3];  /* the elliptic solution at t = k 2^-12 */
static double (*ls13)[3];        /* Lewis-Simo at 2^-13, at t = k 2^-12 (the paper's standard) */
static double (*pi_fine)[3];     /* Lewis-Simo at 2^-12 (the paper's Pi for section 6) */
static double (*pi_exact)[3];    /* the elliptic solution at t = k 2^-12, rounded to double */
static double std13_bias;        /* max |ls13 - exact| */
static int repeats;
static char tmpdir[PATHMAX];
static char outdir[PATHMAX];

static void progress(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("sok3 paper: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

static double dist_l(const double p[3], const long double q[3])
{
    long double s = 0;
    for (int i = 0; i < 3; ++i) {
        const long double d = (long double)p[i] - q[i];
        s += d * d;
    }
    return (double)sqrtl(s);
}

static double dist_d(const double p[3], const double q[3])
{
    double s = 0;
    for (int i = 0; i < 3; ++i) s += (p[i] - q[i]) * (p[i] - q[i]);
    return sqrt(s);
}

/* ---- files in the temporary directory ---- */

/* dst = a "/" b (truncated if too long; the lengths are checked at start-up). */
static void join(char *dst, size_t n, const char *a, const char *b)
{
    if (snprintf(dst, n, "%s/%s", a, b) >= (int)n) dst[n - 1] = '\0';
}

static char written[32][64];
static int nwritten;

static FILE *open_out(const char *name)
{
    char path[PATHMAX];
    join(path, sizeof path, tmpdir, name);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "sok3 paper: %s: %s\n", path, strerror(errno));
        return NULL;
    }
    if (strcmp(name, "REPORT.md") != 0 && nwritten < 32 && strlen(name) < sizeof written[0]) strcpy(written[nwritten++], name);
    return f;
}

static int close_out(FILE *f, const char *name)
{
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        fprintf(stderr, "sok3 paper: %s/%s: write failed\n", tmpdir, name);
        return 0;
    }
    return 1;
}

static void remove_tmpdir(void)
{
    if (!tmpdir[0]) return;
    static const char *const extra[] = {"REPORT.md", "plots.gp"};
    char path[PATHMAX];
    for (int i = 0; i < nwritten; ++i) {
        join(path, sizeof path, tmpdir, written[i]);
        remove(path);
        if (strlen(written[i]) > 4 && strcmp(written[i] + strlen(written[i]) - 4, ".csv") == 0) {
            char png[64];
            memcpy(png, written[i], strlen(written[i]) - 4);
            strcpy(png + strlen(written[i]) - 4, ".png");
            join(path, sizeof path, tmpdir, png);
            remove(path);
        }
    }
    for (size_t i = 0; i < 2; ++i) {
        join(path, sizeof path, tmpdir, extra[i]);
        remove(path);
    }
    rmdir(tmpdir);
    tmpdir[0] = '\0';
}

/* mkdir -p */
static int make_dirs(const char *dir)
{
    char p[PATHMAX];
    if (strlen(dir) >= sizeof p) return 0;
    strcpy(p, dir);
    for (char *s = p + 1; *s; ++s) {
        if (*s != '/') continue;
        *s = '\0';
        if (mkdir(p, 0777) != 0 && errno != EEXIST) return 0;
        *s = '/';
    }
    return mkdir(p, 0777) == 0 || errno == EEXIST;
}

/* Runs argv (argv[0] found on PATH) in directory dir (or here), stdout (and stderr if quiet) to
 * /dev/null; returns the exit status, -1 if it could not run. */
static int run_program(const char *dir, char *const argv[], int quiet)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        int null = open("/dev/null", O_RDWR);
        if (null >= 0) {
            dup2(null, 0);
            dup2(null, 1);
            if (quiet) dup2(null, 2);
        }
        if (dir && chdir(dir) != 0) _exit(127);
        execvp(argv[0], argv);
        _exit(127);
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* ---- Figs. 1-2: Lewis-Simo and Munthe-Kaas, CPU time and error (53) ---- */

typedef struct dyn_result {
    int e;
    long steps;
    double cpu, ns_per_step, iter_per_step, err_exact, err_ls13;
} dyn_result;

static dyn_result dyn[2][16];
static int ndyn;
static const sok3_stepper *const steppers[2] = {&sok3_lewis_simo, &sok3_munthe_kaas};

static int dyn_run(const sok3_stepper *st, int e, int check, dyn_result *r)
{
    const double dt = ldexp(1.0, -e);
    const long n = 30L << e;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {model->pi0[0], model->pi0[1], model->pi0[2]};
    double err = 0, err13 = 0;
    const long stride = e <= EFINE ? 1L << (EFINE - e) : 0;
    for (long s = 1; s <= n; ++s) {
        if (st->step(model, &w, dt, pi, NULL)) return 0;
        if (check) {
            const double a = dist_l(pi, exact[s * stride]), b = dist_d(pi, ls13[s * stride]);
            if (a > err) err = a;
            if (b > err13) err13 = b;
        }
    }
    if (check) {
        r->err_exact = err;
        r->err_ls13 = err13;
        r->iter_per_step = (double)w.iterations / (double)n;
    }
    return 1;
}

static double order(double coarse, double fine, double ratio_log2)
{
    if (!(coarse > 0) || !(fine > 0)) return NAN;
    return log2(coarse / fine) / ratio_log2;
}

static int fig12(int emax)
{
    ndyn = emax - 2;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < ndyn; ++j) {
            const int e = 3 + j;
            dyn_result *r = &dyn[k][j];
            r->e = e;
            r->steps = 30L << e;
            double t[MAXREP];
            for (int rep = 0; rep < repeats; ++rep) {
                const double t0 = cpu_now();
                if (!dyn_run(steppers[k], e, 0, r)) goto failed;
                t[rep] = cpu_now() - t0;
            }
            r->cpu = median(t, repeats);
            r->ns_per_step = r->cpu / (double)r->steps * 1e9;
            if (!dyn_run(steppers[k], e, 1, r)) goto failed;
            progress("fig1-2: %-11s dt = 2^-%-2d %8.1f ns/step  %5.2f Newton it/step  error %.3e (exact), %.3e (LS 2^-13)",
                     steppers[k]->name, e, r->ns_per_step, r->iter_per_step, r->err_exact, r->err_ls13);
            continue;
        failed:
            fprintf(stderr, "sok3 paper: %s at dt = 2^-%d failed\n", steppers[k]->name, e);
            return 0;
        }
    FILE *f = open_out("fig1.csv");
    if (!f) return 0;
    fprintf(f, "method,dt_exp,dt,steps,cpu_s,ns_per_step,newton_per_step\n");
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < ndyn; ++j) {
            const dyn_result *r = &dyn[k][j];
            fprintf(f, "%s,%d,%.17g,%ld,%.6e,%.2f,%.3f\n", steppers[k]->name, r->e, ldexp(1.0, -r->e), r->steps, r->cpu,
                    r->ns_per_step, r->iter_per_step);
        }
    if (!close_out(f, "fig1.csv")) return 0;
    f = open_out("fig2.csv");
    if (!f) return 0;
    fprintf(f, "method,dt_exp,dt,cpu_s,err_exact,order_exact,err_ls13,order_ls13\n");
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < ndyn; ++j) {
            const dyn_result *r = &dyn[k][j];
            double o1 = j ? order(dyn[k][j - 1].err_exact, r->err_exact, 1) : NAN;
            double o2 = j ? order(dyn[k][j - 1].err_ls13, r->err_ls13, 1) : NAN;
            fprintf(f, "%s,%d,%.17g,%.6e,%.6e,%.4f,%.6e,%.4f\n", steppers[k]->name, r->e, ldexp(1.0, -r->e), r->cpu,
                    r->err_exact, o1, r->err_ls13, o2);
        }
    return close_out(f, "fig2.csv");
}

/* ---- Figs. 3-4: H and K along the trajectory at dt = 1/8 ---- */

enum { N34 = 240 };
static double hk[3][N34 + 1][2]; /* LS, MK, RK4: relative errors of H, K */
static double hk_max[3][2];

static void rk4_step(double dt, double pi[3])
{
    double k1[3], k2[3], k3[3], k4[3], y[3];
    model->rhs(model->par, pi, k1);
    for (int i = 0; i < 3; ++i) y[i] = pi[i] + dt / 2 * k1[i];
    model->rhs(model->par, y, k2);
    for (int i = 0; i < 3; ++i) y[i] = pi[i] + dt / 2 * k2[i];
    model->rhs(model->par, y, k3);
    for (int i = 0; i < 3; ++i) y[i] = pi[i] + dt * k3[i];
    model->rhs(model->par, y, k4);
    for (int i = 0; i < 3; ++i) pi[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

static int fig34(void)
{
    const double dt = 0.125, h0 = model->energy(model->par, model->pi0), c0 = model->casimir(model->par, model->pi0);
    for (int k = 0; k < 3; ++k) {
        sok3_workspace w;
        sok3_workspace_init(&w);
        double pi[3] = {model->pi0[0], model->pi0[1], model->pi0[2]};
        hk_max[k][0] = hk_max[k][1] = 0;
        hk[k][0][0] = hk[k][0][1] = 0;
        for (int s = 1; s <= N34; ++s) {
            if (k < 2) {
                if (steppers[k]->step(model, &w, dt, pi, NULL)) {
                    fprintf(stderr, "sok3 paper: fig3-4: %s failed at step %d\n", steppers[k]->name, s);
                    return 0;
                }
            } else {
                rk4_step(dt, pi);
            }
            hk[k][s][0] = (model->energy(model->par, pi) - h0) / fabs(h0);
            hk[k][s][1] = (model->casimir(model->par, pi) - c0) / fabs(c0);
            for (int q = 0; q < 2; ++q)
                if (fabs(hk[k][s][q]) > hk_max[k][q]) hk_max[k][q] = fabs(hk[k][s][q]);
        }
    }
    static const char *const names[3] = {"lewis_simo", "munthe_kaas", "rk4"};
    for (int k = 0; k < 3; ++k)
        progress("fig3-4: %-11s dt = 1/8: max |dH/H| = %.3e, max |dK/K| = %.3e", names[k], hk_max[k][0], hk_max[k][1]);
    for (int fig = 0; fig < 2; ++fig) {
        const char *name = fig ? "fig4.csv" : "fig3.csv";
        FILE *f = open_out(name);
        if (!f) return 0;
        fprintf(f, "t,H_rel_%s,K_rel_%s,H_rel_rk4,K_rel_rk4\n", names[fig], names[fig]);
        for (int s = 0; s <= N34; ++s)
            fprintf(f, "%.17g,%.6e,%.6e,%.6e,%.6e\n", s * dt, hk[fig][s][0], hk[fig][s][1], hk[2][s][0], hk[2][s][1]);
        if (!close_out(f, name)) return 0;
    }
    return 1;
}

/* ---- Fig. WP + table_drift: speed against error, the kit beside GSL's odeiv2 (when built with it) ---- */

enum { WPMAX = 16, NPEER = 3, NDRIFT = 5 };
typedef struct wp_result {
    int e;             /* fixed steps: dt = 2^-e (0 for the adaptive rk8pd) */
    double tol;        /* rk8pd: epsabs = epsrel = tol (NAN for fixed steps) */
    unsigned long steps;
    double cpu, err;   /* median CPU time [s], error (53) against the elliptic solution */
} wp_result;
static const char *const peer_names[NPEER] = {"gsl_rk4", "gsl_rk4imp", "gsl_rk8pd"};
static wp_result wp_peer[NPEER][WPMAX];
static int nwp_peer[NPEER];
static int have_peers;

typedef struct drift_result {
    const char *name;
    double dt, tol; /* NAN where it does not apply */
    unsigned long steps;
    double cpu, dh, dk; /* max |H/H0 - 1|, max |K/K0 - 1| on t = k/8 */
} drift_result;
static drift_result drift[NDRIFT];
static int ndrift;
static double drift_t;
static const double drift_tol = 1e-10;

static void hk_track(const double pi[3], double h0, double c0, double *dh, double *dk)
{
    const double a = fabs(model->energy(model->par, pi) / h0 - 1), b = fabs(model->casimir(model->par, pi) / c0 - 1);
    if (!(a <= *dh)) *dh = a; /* NaN sticks */
    if (!(b <= *dk)) *dk = b;
}

#ifdef SOK3_HAVE_GSL
static int gsl_rhs(double t, const double y[], double dydt[], void *params)
{
    (void)t;
    (void)params;
    model->rhs(model->par, y, dydt);
    return GSL_SUCCESS;
}

/* rhs is a quadratic form, rhs(y) = B(y, y) with B symmetric bilinear, so its Jacobian is exact by
 * polarisation: J e_j = 2 B(y, e_j) = (rhs(y + e_j) - rhs(y - e_j)) / 2. */
static int gsl_jac(double t, const double y[], double *dfdy, double dfdt[], void *params)
{
    (void)t;
    (void)params;
    for (int j = 0; j < 3; ++j) {
        double yp[3] = {y[0], y[1], y[2]}, ym[3] = {y[0], y[1], y[2]}, fp[3], fm[3];
        yp[j] += 1;
        ym[j] -= 1;
        model->rhs(model->par, yp, fp);
        model->rhs(model->par, ym, fm);
        for (int i = 0; i < 3; ++i) dfdy[3 * i + j] = (fp[i] - fm[i]) / 2;
        dfdt[j] = 0;
    }
    return GSL_SUCCESS;
}

/* A GSL run on [0, t_end] from pi0: kind 0 rk4 and 1 rk4imp with fixed steps 2^-e (rk4imp's Newton
 * iteration at epsabs = epsrel = 1e-14), output at t = k/8; 2 rk8pd adaptive (epsabs = epsrel = tol)
 * with output at t = 1, 2, ... mode 0: time only; 1: *err = error (53) against the elliptic solution
 * (t_end <= 30) at every step (fixed) or output time (rk8pd); 2: the drifts of H and K at the output
 * times. */
static int peer_run(int kind, int e, double tol, double t_end, int mode, double *err, double *dh, double *dk,
                    unsigned long *steps)
{
    static const gsl_odeiv2_step_type *const *types[NPEER] = {&gsl_odeiv2_step_rk4, &gsl_odeiv2_step_rk4imp,
                                                               &gsl_odeiv2_step_rk8pd};
    gsl_odeiv2_system sys = {gsl_rhs, gsl_jac, 3, NULL};
    const double dt = kind < 2 ? ldexp(1.0, -e) : 0.125;
    const double eps = kind == 0 ? 1e-6 : kind == 1 ? 1e-14 : tol;
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, *types[kind], dt, eps, eps);
    if (!d) return 0;
    double y[3] = {model->pi0[0], model->pi0[1], model->pi0[2]}, yerr[3], t = 0;
    const double h0 = model->energy(model->par, y), c0 = model->casimir(model->par, y);
    int ok = 1;
    if (err) *err = 0;
    if (dh) *dh = *dk = 0;
    if (kind < 2) {
        const long n = (long)(t_end / dt), stride = e <= EFINE ? 1L << (EFINE - e) : 0, per8 = 1L << (e - 3);
        for (long s = 1; s <= n && ok; ++s) {
            /* the stepper itself: the driver's fixed-step call would reject a step whose error
             * estimate exceeds the control's tolerance */
            if (gsl_odeiv2_step_apply(d->s, t, dt, y, yerr, NULL, NULL, &sys) != GSL_SUCCESS) ok = 0;
            t = (double)s * dt;
            if (mode == 1) {
                const double a = dist_l(y, exact[s * stride]);
                if (!(a <= *err)) *err = a;
            } else if (mode == 2 && s % per8 == 0) {
                hk_track(y, h0, c0, dh, dk);
            }
        }
    } else {
        /* output at t = 1, 2, ...: the driver ends a step on every output time */
        const long n = (long)t_end;
        for (long k = 1; k <= n && ok; ++k) {
            if (gsl_odeiv2_driver_apply(d, &t, (double)k, y) != GSL_SUCCESS) ok = 0;
            if (mode == 1) {
                const double a = dist_l(y, exact[k << EFINE]);
                if (!(a <= *err)) *err = a;
            } else if (mode == 2) {
                hk_track(y, h0, c0, dh, dk);
            }
        }
    }
    *steps = kind < 2 ? (unsigned long)(t_end / dt) : d->e->count;
    gsl_odeiv2_driver_free(d);
    if (!ok) fprintf(stderr, "sok3 paper: %s failed at t = %g\n", peer_names[kind], t);
    return ok;
}
#endif

static int figwp(int quick, int emax)
{
    /* the kit: the runs of Figs. 1-2; the long run for the drift */
    drift_t = quick ? 1e3 : 1e5;
    ndrift = 0;
    const double h0 = model->energy(model->par, model->pi0), c0 = model->casimir(model->par, model->pi0);
    for (int k = 0; k < 2; ++k) {
        drift_result *r = &drift[ndrift++];
        r->name = steppers[k]->name;
        r->dt = 0.125;
        r->tol = NAN;
        r->steps = (unsigned long)(drift_t * 8);
        r->dh = r->dk = 0;
        sok3_workspace w;
        sok3_workspace_init(&w);
        double pi[3] = {model->pi0[0], model->pi0[1], model->pi0[2]};
        const double t0 = cpu_now();
        for (unsigned long s = 1; s <= r->steps; ++s) {
            if (steppers[k]->step(model, &w, r->dt, pi, NULL)) {
                fprintf(stderr, "sok3 paper: drift: %s failed at step %lu\n", r->name, s);
                return 0;
            }
            hk_track(pi, h0, c0, &r->dh, &r->dk);
        }
        r->cpu = cpu_now() - t0;
    }
    have_peers = 0;
#ifdef SOK3_HAVE_GSL
    gsl_set_error_handler_off();
    have_peers = 1;
    for (int kind = 0; kind < NPEER; ++kind) {
        nwp_peer[kind] = kind < 2 ? emax - 2 : quick ? 5 : 11;
        for (int j = 0; j < nwp_peer[kind]; ++j) {
            wp_result *r = &wp_peer[kind][j];
            r->e = kind < 2 ? 3 + j : 0;
            r->tol = kind < 2 ? NAN : pow(10.0, -(3 + (quick ? 2 : 1) * j));
            double t[MAXREP];
            for (int rep = 0; rep < repeats; ++rep) {
                const double t0 = cpu_now();
                if (!peer_run(kind, r->e, r->tol, 30, 0, NULL, NULL, NULL, &r->steps)) return 0;
                t[rep] = cpu_now() - t0;
            }
            r->cpu = median(t, repeats);
            if (!peer_run(kind, r->e, r->tol, 30, 1, &r->err, NULL, NULL, &r->steps)) return 0;
            if (kind < 2)
                progress("fig_wp: %-10s dt = 2^-%-2d %8.1f ns/step  error %.3e", peer_names[kind], r->e,
                         r->cpu / (double)r->steps * 1e9, r->err);
            else
                progress("fig_wp: %-10s tol = %.0e %6lu steps  cpu %.3e s  error %.3e", peer_names[kind], r->tol,
                         r->steps, r->cpu, r->err);
        }
    }
    for (int kind = 0; kind < NPEER; ++kind) {
        drift_result *r = &drift[ndrift++];
        r->name = peer_names[kind];
        r->dt = kind < 2 ? 0.125 : NAN;
        r->tol = kind < 2 ? NAN : drift_tol;
        const double t0 = cpu_now();
        if (!peer_run(kind, 3, drift_tol, drift_t, 2, NULL, &r->dh, &r->dk, &r->steps)) return 0;
        r->cpu = cpu_now() - t0;
    }
#else
    (void)quick;
    (void)emax;
#endif
    for (int i = 0; i < ndrift; ++i)
        progress("drift: %-11s T = %.0e: max |H/H0 - 1| = %.3e, max |K/K0 - 1| = %.3e (%lu steps, %.2f s)",
                 drift[i].name, drift_t, drift[i].dh, drift[i].dk, drift[i].steps, drift[i].cpu);
    FILE *f = open_out("fig_wp.csv");
    if (!f) return 0;
    fprintf(f, "method,dt_exp,tol,steps,cpu_s,err_exact\n");
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < ndyn; ++j)
            fprintf(f, "%s,%d,,%ld,%.6e,%.6e\n", steppers[k]->name, dyn[k][j].e, dyn[k][j].steps, dyn[k][j].cpu,
                    dyn[k][j].err_exact);
    for (int kind = 0; have_peers && kind < NPEER; ++kind)
        for (int j = 0; j < nwp_peer[kind]; ++j) {
            const wp_result *r = &wp_peer[kind][j];
            if (kind < 2)
                fprintf(f, "%s,%d,,%lu,%.6e,%.6e\n", peer_names[kind], r->e, r->steps, r->cpu, r->err);
            else
                fprintf(f, "%s,,%.0e,%lu,%.6e,%.6e\n", peer_names[kind], r->tol, r->steps, r->cpu, r->err);
        }
    if (!close_out(f, "fig_wp.csv")) return 0;
    f = open_out("table_drift.csv");
    if (!f) return 0;
    fprintf(f, "method,dt,tol,t_end,steps,cpu_s,max_dH_rel,max_dK_rel\n");
    for (int i = 0; i < ndrift; ++i) {
        const drift_result *r = &drift[i];
        fprintf(f, "%s,", r->name);
        if (!isnan(r->dt)) fprintf(f, "%.17g", r->dt);
        fputc(',', f);
        if (!isnan(r->tol)) fprintf(f, "%.0e", r->tol);
        fprintf(f, ",%.0f,%lu,%.6e,%.6e,%.6e\n", drift_t, r->steps, r->cpu, r->dh, r->dk);
    }
    return close_out(f, "table_drift.csv");
}

/* ---- Table 1 + Fig. 5: the attitude methods ---- */

enum { NREF = 241, NTAB = 4 };
static const int tab_exps[NTAB] = {3, 6, 9, 12};
static int ntab;
static double std_q[NREF][4], ex_q[NREF][4]; /* the paper's standard; RK4 at 2^-12 on the exact Pi */
static double std_vs_exact;


typedef struct att_result {
    int ok;
    double cpu, ns_per_step, err_std, err_exact, err_e2e;
} att_result;

static att_result att[16][NTAB];

/* am at dt = 2^-e over [0, 30]: Pi from src (sampled) or, if src is NULL, from Lewis-Simo at dt.
 * Errors (69) at t = k/8 against std_q and ex_q; the attitudes at t = k/8 into out if not NULL. */
static int att_run(const sok3_attitude_method *am, int e, double (*src)[3], double (*out)[4], double *e_std,
                   double *e_ex)
{
    const double dt = ldexp(1.0, -e);
    const long n = 30L << e, stride = 1L << (EFINE - e), every = 1L << (e - 3);
    sok3_attitude_workspace w;
    sok3_attitude_workspace_init(&w);
    sok3_workspace ws;
    sok3_workspace_init(&ws);
    sok3_attitude_state st;
    sok3_attitude_init(&st, model->attitude0);
    double pi[3] = {model->pi0[0], model->pi0[1], model->pi0[2]};
    *e_std = *e_ex = 0;
    if (out) memcpy(out[0], st.q, sizeof out[0]);
    for (long s = 1; s <= n; ++s) {
        double next[3];
        if (src) {
            memcpy(pi, src[(s - 1) * stride], sizeof pi);
            memcpy(next, src[s * stride], sizeof next);
        } else {
            memcpy(next, pi, sizeof next);
            if (sok3_ls_step(model, &ws, dt, next, NULL)) return 0;
        }
        if (am->step(model, &w, dt, pi, next, &st)) return 0;
        memcpy(pi, next, sizeof pi);
        if (s % every == 0) {
            const double a = sok3_quat_distance(st.q, std_q[s / every]), b = sok3_quat_distance(st.q, ex_q[s / every]);
            if (a > *e_std) *e_std = a;
            if (b > *e_ex) *e_ex = b;
            if (out) memcpy(out[s / every], st.q, sizeof out[0]);
        }
    }
    return 1;
}

static int table1(int quick)
{
    ntab = quick ? 3 : 4;
    double dummy;
    if (!att_run(&sok3_attitude_rk4, EFINE, pi_fine, std_q, &dummy, &dummy) ||
        !att_run(&sok3_attitude_rk4, EFINE, pi_exact, ex_q, &dummy, &dummy)) {
        fprintf(stderr, "sok3 paper: table1: the RK4 standards failed\n");
        return 0;
    }
    std_vs_exact = 0;
    for (int k = 0; k < NREF; ++k) {
        const double d = sok3_quat_distance(std_q[k], ex_q[k]);
        if (d > std_vs_exact) std_vs_exact = d;
    }
    progress("table1: the paper's standard (RK4 at 2^-12 on LS at 2^-12) is %.3e from RK4 at 2^-12 on the exact Pi",
             std_vs_exact);
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const sok3_attitude_method *am = sok3_attitude_methods[k];
        for (int j = 0; j < ntab; ++j) {
            const int e = tab_exps[j];
            const double dt = ldexp(1.0, -e);
            const long n = 30L << e, stride = 1L << (EFINE - e);
            att_result *r = &att[k][j];
            r->ok = 1;
            double t[MAXREP];
            for (int rep = 0; rep < repeats && r->ok; ++rep) {
                sok3_attitude_workspace w;
                sok3_attitude_workspace_init(&w);
                sok3_attitude_state st;
                sok3_attitude_init(&st, model->attitude0);
                const double t0 = cpu_now();
                for (long s = 0; s < n; ++s)
                    if (am->step(model, &w, dt, pi_fine[s * stride], pi_fine[(s + 1) * stride], &st)) {
                        r->ok = 0;
                        break;
                    }
                t[rep] = cpu_now() - t0;
            }
            double x;
            if (r->ok) r->ok = att_run(am, e, pi_fine, NULL, &r->err_std, &r->err_exact);
            if (r->ok) r->ok = att_run(am, e, NULL, NULL, &x, &r->err_e2e);
            if (!r->ok) {
                fprintf(stderr, "sok3 paper: table1: %s at dt = 2^-%d failed\n", am->name, e);
                return 0;
            }
            r->cpu = median(t, repeats);
            r->ns_per_step = r->cpu / (double)n * 1e9;
            progress("table1: %-12s dt = 2^-%-2d %8.1f ns/step  error %.3e (paper's std), %.3e (exact Pi), %.3e (end to end)",
                     am->name, e, r->ns_per_step, r->err_std, r->err_exact, r->err_e2e);
        }
    }
    const char *names[2] = {"table1.csv", "fig5.csv"};
    for (int which = 0; which < 2; ++which) {
        FILE *f = open_out(names[which]);
        if (!f) return 0;
        fprintf(f, "method,dt_exp,dt,cpu_s,ns_per_step,err_std,order_std,err_exact,order_exact,err_e2e,order_e2e%s\n",
                which ? "" : ",paper_row,paper_cpu_s,paper_err,paper_order");
        for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
            const int row = paper_row(sok3_attitude_methods[k]->name);
            for (int j = 0; j < ntab; ++j) {
                const att_result *r = &att[k][j];
                const double o[3] = {j ? order(att[k][j - 1].err_std, r->err_std, 3) : NAN,
                                     j ? order(att[k][j - 1].err_exact, r->err_exact, 3) : NAN,
                                     j ? order(att[k][j - 1].err_e2e, r->err_e2e, 3) : NAN};
                fprintf(f, "%s,%d,%.17g,%.6e,%.2f,%.6e,%.4f,%.6e,%.4f,%.6e,%.4f", sok3_attitude_methods[k]->name,
                        tab_exps[j], ldexp(1.0, -tab_exps[j]), r->cpu, r->ns_per_step, r->err_std, o[0], r->err_exact,
                        o[1], r->err_e2e, o[2]);
                if (!which) {
                    if (row >= 0)
                        fprintf(f, ",%s,%g,%g,%.4f", paper_rows[row], paper_cpu[row][j], paper_err[row][j],
                                j ? order(paper_err[row][j - 1], paper_err[row][j], 3) : NAN);
                    else
                        fprintf(f, ",,,,");
                }
                fputc('\n', f);
            }
        }
        if (!close_out(f, names[which])) return 0;
    }
    return 1;
}

/* ---- Fig. 6: the MRP curve over one period of Pi (paper_s4, from the identity) ---- */

#define PI_D 3.14159265358979323846
enum { E6 = 16, N6 = 1 << E6, EVERY6 = 1 << 6 };
static long double period6;  /* the period of Pi (elliptic solution), set by setup() */
static double b_s[2][3], b_phi[2]; /* point B: rk4, mrp_heun */
static unsigned long b_switches;
static const double paper_b[3] = {0, -0.085, -0.337}, paper_phi = 4.944;

static double mrp_angle(const double s[3])
{
    const double n = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    return 4 * atan2(1.0, n); /* 4 arccot |s| */
}

static int fig6(void)
{
    const double dt = (double)(period6 / N6);
    const sok3_attitude_method *am[2] = {&sok3_attitude_rk4, &sok3_attitude_mrp_heun};
    FILE *f = open_out("fig6.csv");
    if (!f) return 0;
    fprintf(f, "t,s1,s2,s3,phi\n");
    for (int k = 0; k < 2; ++k) {
        sok3_workspace ws;
        sok3_workspace_init(&ws);
        sok3_attitude_workspace w;
        sok3_attitude_workspace_init(&w);
        sok3_attitude_state st;
        sok3_attitude_init(&st, model->attitude0);
        double pi[3] = {model->pi0[0], model->pi0[1], model->pi0[2]};
        unsigned long sw = 0;
        if (!k) fprintf(f, "0,%.10f,%.10f,%.10f,%.10f\n", st.s[0], st.s[1], st.s[2], mrp_angle(st.s));
        for (long s = 1; s <= N6; ++s) {
            double next[3] = {pi[0], pi[1], pi[2]};
            if (sok3_ls_step(model, &ws, dt, next, NULL) || am[k]->step(model, &w, dt, pi, next, &st)) {
                fclose(f);
                fprintf(stderr, "sok3 paper: fig6: %s failed at step %ld\n", am[k]->name, s);
                return 0;
            }
            memcpy(pi, next, sizeof pi);
            if (!k && s % EVERY6 == 0) {
                if (w.switches != sw) fputc('\n', f), sw = w.switches; /* the jump A -> A' (shadow set) */
                fprintf(f, "%.10f,%.10f,%.10f,%.10f,%.10f\n", s * dt, st.s[0], st.s[1], st.s[2], mrp_angle(st.s));
            }
        }
        memcpy(b_s[k], st.s, sizeof st.s);
        b_phi[k] = mrp_angle(st.s);
        if (!k) b_switches = w.switches;
    }
    progress("fig6: point B is %.4f from the paper's, phi %.4f from 4.944", dist_d(b_s[0], paper_b),
             fabs(b_phi[0] - paper_phi));
    progress("fig6: period %.6Lf; point B s = (%.4f, %.4f, %.4f), phi = %.4f (rk4); (%.4f, %.4f, %.4f), %.4f (mrp_heun)",
             period6, b_s[0][0], b_s[0][1], b_s[0][2], b_phi[0], b_s[1][0], b_s[1][1], b_s[1][2], b_phi[1]);
    return close_out(f, "fig6.csv");
}

/* ---- Section 7: the stabilized body (stabilized_s7), closed forms and Figs. 7-9 ---- */

static const sok3_model *model7;
/* the exact constants of the scene (scenes/stabilized_s7.toml) */
static const long double I7[3] = {1, 7.0L / 10, 2.0L / 5}, G7[3] = {0, 0, 5};
static long double a7[3], eb7[3], alpha_s_l, tan_s_l;

static long double l_of(const long double p[3])
{
    return I7[0] / 2 * (a7[1] * p[2] * p[2] - eb7[2] * a7[2] * p[1] * p[1]);
}

static double alpha_bisect, sep_dev, sep_plane_dev, lam2[2], stay[2];
static double M_sep, lam_sep;

/* The LS orbit (dt = 0.01, t <= 60) from (0, 2 cos al, 2 sin al): +1 if Pi3 changes sign first
 * (orbit about Pi2), -1 if Pi2 does (about Pi3), 0 neither. */
static int orbit_side(double al)
{
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {0, 2 * cos(al), 2 * sin(al)};
    for (int s = 0; s < 6000; ++s) {
        if (sok3_ls_step(model7, &w, 0.01, pi, NULL)) return 0;
        if (pi[2] < 0) return 1;
        if (pi[1] < 0) return -1;
    }
    return 0;
}

static int sec7(void)
{
    model7 = sok3_scene_find("stabilized_s7");
    const sok3_model *free_body = sok3_scene_find("free_body");
    if (!model7 || !free_body) {
        fprintf(stderr, "sok3 paper: the scenes stabilized_s7 and free_body must be compiled in\n");
        return 0;
    }
    for (int i = 0; i < 3; ++i)
        if ((double)I7[i] != model7->inertia[i] || (double)G7[i] != model7->gains[i] ||
            (double)I7[i] != free_body->inertia[i] || free_body->gains[i] != 0) {
            fprintf(stderr, "sok3 paper: stabilized_s7 / free_body are not the paper's section 7 body\n");
            return 0;
        }
    a7[0] = 1 / I7[2] - 1 / I7[1];
    a7[1] = 1 / I7[0] - 1 / I7[2];
    a7[2] = 1 / I7[1] - 1 / I7[0];
    for (int i = 0; i < 3; ++i) eb7[i] = 1 - G7[i];
    tan_s_l = sqrtl(eb7[2] * a7[2] / a7[1]);
    alpha_s_l = atanl(tan_s_l);
    /* alpha_s from the numerical orbits: bisection on the side of the LS orbit */
    double lo = 0.5, hi = 1.1;
    if (orbit_side(lo) != 1 || orbit_side(hi) != -1) {
        fprintf(stderr, "sok3 paper: sec7: the bisection bracket for alpha_s is wrong\n");
        return 0;
    }
    while (hi - lo > 1e-13) {
        const double mid = (lo + hi) / 2;
        const int side = orbit_side(mid);
        if (side == 0) break;
        if (side > 0) lo = mid; else hi = mid;
    }
    alpha_bisect = (lo + hi) / 2;
    /* the separatrix in closed form against LS at dt = 2^-10 on [0, 8] */
    const double ca = (double)cosl(alpha_s_l), sa = (double)sinl(alpha_s_l);
    M_sep = 2 * ca * sqrt((double)(-a7[0] / a7[1]));
    lam_sep = (double)(-a7[1] * tan_s_l) * M_sep;
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {0, 2 * ca, 2 * sa};
    sep_dev = sep_plane_dev = 0;
    for (int s = 1; s <= 8 << 10; ++s) {
        if (sok3_ls_step(model7, &w, ldexp(1.0, -10), pi, NULL)) return 0;
        const double t = ldexp(s, -10), ch = 1 / cosh(lam_sep * t);
        const double q[3] = {M_sep * tanh(lam_sep * t), 2 * ca * ch, 2 * sa * ch};
        const double d = dist_d(pi, q);
        if (d > sep_dev) sep_dev = d;
        const double dp = fabs(pi[2] - (double)tan_s_l * pi[1]);
        if (dp > sep_plane_dev) sep_plane_dev = dp;
    }
    /* stability of Pi2: lambda^2 of the Pi1-Pi3 block at (0, 2, 0) by central differences, and
     * the largest distance from the Pi2 axis of the LS orbit from (0.01, 2, 0.01) on [0, 50] */
    const sok3_model *ms[2] = {model7, free_body};
    for (int k = 0; k < 2; ++k) {
        double jac[3][3];
        const double h = 1e-6;
        for (int j = 0; j < 3; ++j) {
            double p[3] = {0, 2, 0}, m[3] = {0, 2, 0}, fp[3], fm[3];
            p[j] += h;
            m[j] -= h;
            ms[k]->rhs(ms[k]->par, p, fp);
            ms[k]->rhs(ms[k]->par, m, fm);
            for (int i = 0; i < 3; ++i) jac[i][j] = (fp[i] - fm[i]) / (2 * h);
        }
        lam2[k] = jac[0][2] * jac[2][0];
        sok3_workspace_init(&w);
        double p[3] = {0.01, 2, 0.01};
        stay[k] = 0;
        for (int s = 0; s < 500; ++s) {
            if (sok3_ls_step(ms[k], &w, 0.1, p, NULL)) return 0;
            const double d = hypot(p[0], p[2]);
            if (d > stay[k]) stay[k] = d;
        }
    }
    progress("sec7: alpha_s = %.17Lf (closed form), %.17f (bisection on LS orbits); separatrix: %.2e from LS at 2^-10 "
             "on [0, 8], %.2e off its plane; lambda^2 at Pi2 = %.4f (stabilized), %.4f (free)",
             alpha_s_l, alpha_bisect, sep_dev, sep_plane_dev, lam2[0], lam2[1]);
    return 1;
}

/* Fig. 7: 4 meridians x n = 1..10, LS at dt = 0.1 on [0, 50] */
enum { N7 = 500 };
static double l7_drift, h7_drift, k7_drift;
static double beta7[4];

static int fig7(void)
{
    beta7[0] = 0;
    beta7[1] = PI_D / 20;
    beta7[2] = acos(sqrt((double)(a7[0] / (a7[0] + a7[2]))));
    beta7[3] = PI_D / 2;
    FILE *f = open_out("fig7.csv");
    if (!f) return 0;
    fprintf(f, "meridian,n,t,pi1,pi2,pi3\n");
    l7_drift = h7_drift = k7_drift = 0;
    const long double lscale = I7[0] / 2 * (fabsl(a7[1]) + fabsl(eb7[2] * a7[2])) * 4;
    for (int m = 0; m < 4; ++m)
        for (int n = 1; n <= 10; ++n) {
            const double al = asin(n / 10.0), b = beta7[m]; /* sin alpha = n/10: see the report */
            double pi[3] = {2 * sin(al) * cos(b), 2 * cos(al), 2 * sin(al) * sin(b)};
            const long double p0[3] = {pi[0], pi[1], pi[2]};
            const long double l0 = l_of(p0);
            const double h0 = model7->energy(model7->par, pi), c0 = model7->casimir(model7->par, pi);
            sok3_workspace w;
            sok3_workspace_init(&w);
            fprintf(f, "%d,%d,0,%.10f,%.10f,%.10f\n", m, n, pi[0], pi[1], pi[2]);
            for (int s = 1; s <= N7; ++s) {
                if (sok3_ls_step(model7, &w, 0.1, pi, NULL)) {
                    fclose(f);
                    fprintf(stderr, "sok3 paper: fig7: LS failed (meridian %d, n = %d)\n", m, n);
                    return 0;
                }
                fprintf(f, "%d,%d,%.1f,%.10f,%.10f,%.10f\n", m, n, s * 0.1, pi[0], pi[1], pi[2]);
                const long double p[3] = {pi[0], pi[1], pi[2]};
                const double dl = (double)(fabsl(l_of(p) - l0) / lscale);
                if (dl > l7_drift) l7_drift = dl;
                const double dh = fabs(model7->energy(model7->par, pi) - h0) / fmax(fabs(h0), 1e-300);
                const double dk = fabs(model7->casimir(model7->par, pi) - c0) / fmax(fabs(c0), 1e-300);
                if (dh > h7_drift) h7_drift = dh;
                if (dk > k7_drift) k7_drift = dk;
            }
            fputc('\n', f);
        }
    /* the separatrix (closed form, MATH.md 1d), meridian -1: its four branches */
    const double ca = (double)cosl(alpha_s_l), sa = (double)sinl(alpha_s_l);
    for (int br = 0; br < 4; ++br) {
        const double s2 = br & 1 ? -1 : 1, s3 = br & 2 ? -1 : 1;
        for (int k = -300; k <= 300; ++k) {
            const double t = k * 0.05, ch = 1 / cosh(lam_sep * t);
            fprintf(f, "-1,%d,%.2f,%.10f,%.10f,%.10f\n", br, t, M_sep * tanh(lam_sep * t), s2 * 2 * ca * ch,
                    s3 * 2 * sa * ch);
        }
        fputc('\n', f);
    }
    progress("fig7: 40 orbits, LS dt = 0.1, t in [0, 50]: max L drift %.2e (relative to I1/2 (|a2| + |eb3 a3|) |Pi|^2), "
             "max |dH/H| %.2e, max |dK/K| %.2e", l7_drift, h7_drift, k7_drift);
    return close_out(f, "fig7.csv");
}

/* Figs. 8-9: alpha = alpha_s + delta, beta = pi/2, double / long double / binary128 */
#ifdef SOK3_HAVE_FLOAT128
enum { NPREC = 3 };
#else
enum { NPREC = 2 };
#endif
static const char *const prec_names[3] = {"double", "long_double", "float128"};
static const int delta_eps[3] = {0, -10, -100};
typedef struct run89 {
    double l0, lmin, lmax, lend;
    long l_changes, pi3_changes, pi2_changes;
} run89;
static run89 r89[3][3];
static long n89;
static double (*traj89)[3][3][3]; /* [step][prec][delta][component] */

static int sgn_l(long double x) { return (x > 0) - (x < 0); }

static void track(run89 *r, long double l, const double pi[3], int *ls, int *s2, int *s3)
{
    const double ld = (double)l;
    if (ld < r->lmin) r->lmin = ld;
    if (ld > r->lmax) r->lmax = ld;
    r->lend = ld;
    const int a = sgn_l(l), b = (pi[1] > 0) - (pi[1] < 0), c = (pi[2] > 0) - (pi[2] < 0);
    if (a && *ls && a != *ls) ++r->l_changes;
    if (b && *s2 && b != *s2) ++r->pi2_changes;
    if (c && *s3 && c != *s3) ++r->pi3_changes;
    if (a) *ls = a;
    if (b) *s2 = b;
    if (c) *s3 = c;
}

#ifdef SOK3_HAVE_FLOAT128
static sok3_float128 sqrt_q(sok3_float128 x)
{
    sok3_float128 r = sqrtl((long double)x);
    for (int i = 0; i < 2; ++i) r = (r + x / r) / 2;
    return r;
}
#endif

static int fig89(int quick)
{
    n89 = quick ? 1000 : 10000;
    traj89 = malloc(sizeof *traj89 * (size_t)(n89 + 1));
    if (!traj89) {
        fprintf(stderr, "sok3 paper: out of memory\n");
        return 0;
    }
    const double eps = ldexp(1.0, -52);
    const double alpha_s_d = atan(sqrt((double)(eb7[2] * a7[2] / a7[1])));
    for (int d = 0; d < 3; ++d) {
        /* double, as the paper: alpha in double, Pi(0) by cos and sin in double, Pi1 = 0 exactly */
        {
            run89 *r = &r89[0][d];
            const double al = alpha_s_d + delta_eps[d] * eps;
            double pi[3] = {0, 2 * cos(al), 2 * sin(al)};
            const long double p[3] = {pi[0], pi[1], pi[2]};
            r->l0 = r->lmin = r->lmax = r->lend = (double)l_of(p);
            r->l_changes = r->pi2_changes = r->pi3_changes = 0;
            int ls = sgn_l(l_of(p)), s2 = 1, s3 = 1;
            sok3_workspace w;
            sok3_workspace_init(&w);
            memcpy(traj89[0][0][d], pi, sizeof pi);
            for (long s = 1; s <= n89; ++s) {
                if (sok3_ls_step(&sok3_stabilized_s7, &w, 0.1, pi, NULL)) goto failed;
                const long double q[3] = {pi[0], pi[1], pi[2]};
                track(r, l_of(q), pi, &ls, &s2, &s3);
                memcpy(traj89[s][0][d], pi, sizeof pi);
            }
        }
        /* long double: cosl, sinl, atanl, sqrtl */
        {
            run89 *r = &r89[1][d];
            const long double al = alpha_s_l + delta_eps[d] * (long double)eps;
            long double pi[3] = {0, 2 * cosl(al), 2 * sinl(al)};
            r->l0 = r->lmin = r->lmax = r->lend = (double)l_of(pi);
            r->l_changes = r->pi2_changes = r->pi3_changes = 0;
            int ls = sgn_l(l_of(pi)), s2 = 1, s3 = 1;
            sok3_workspace_l w;
            sok3_workspace_init_l(&w);
            w.tol = 1e-18L;
            for (int i = 0; i < 3; ++i) traj89[0][1][d][i] = (double)pi[i];
            for (long s = 1; s <= n89; ++s) {
                if (sok3_ls_step_l(&sok3_stabilized_s7_l, &w, 0.1L, pi, NULL)) goto failed;
                const double pd[3] = {(double)pi[0], (double)pi[1], (double)pi[2]};
                track(r, l_of(pi), pd, &ls, &s2, &s3);
                memcpy(traj89[s][1][d], pd, sizeof pd);
            }
        }
#ifdef SOK3_HAVE_FLOAT128
        /* binary128: sin and cos of alpha_s are algebraic, t / sqrt(1 + t^2) and 1 / sqrt(1 + t^2) with
         * t^2 = eb3 a3 / a2, computed in binary128 (square roots by Newton from long double); the
         * shift by delta by the addition theorem (Taylor series of sin and cos of delta) */
        {
            run89 *r = &r89[2][d];
            const sok3_float128 i1 = 1, i2 = (sok3_float128)7 / 10, i3 = (sok3_float128)2 / 5;
            const sok3_float128 a1 = 1 / i3 - 1 / i2, a2 = 1 / i1 - 1 / i3, a3 = 1 / i2 - 1 / i1, eb3 = 1 - 5;
            const sok3_float128 t2 = eb3 * a3 / a2, t = sqrt_q(t2), c0 = 1 / sqrt_q(1 + t2), s0 = t * c0;
            const sok3_float128 de = (sok3_float128)delta_eps[d] * (sok3_float128)eps;
            const sok3_float128 cd = 1 - de * de / 2 + de * de * de * de / 24, sd = de - de * de * de / 6;
            sok3_float128 pi[3] = {0, 2 * (c0 * cd - s0 * sd), 2 * (s0 * cd + c0 * sd)};
            (void)a1;
#define L_Q(p) (i1 / 2 * (a2 * (p)[2] * (p)[2] - eb3 * a3 * (p)[1] * (p)[1]))
            const sok3_float128 lq0 = L_Q(pi);
            r->l0 = r->lmin = r->lmax = r->lend = (double)lq0;
            r->l_changes = r->pi2_changes = r->pi3_changes = 0;
            int ls = (lq0 > 0) - (lq0 < 0), s2 = 1, s3 = 1;
            sok3_workspace_q w;
            sok3_workspace_init_q(&w);
            w.tol = (sok3_float128)1e-30L;
            for (int i = 0; i < 3; ++i) traj89[0][2][d][i] = (double)pi[i];
            for (long s = 1; s <= n89; ++s) {
                if (sok3_ls_step_q(&sok3_stabilized_s7_q, &w, (sok3_float128)1 / 10, pi, NULL)) goto failed;
                const double pd[3] = {(double)pi[0], (double)pi[1], (double)pi[2]};
                const sok3_float128 lq = L_Q(pi);
                /* track in long double from the binary128 value (its sign is exact) */
                track(r, (long double)lq, pd, &ls, &s2, &s3);
                memcpy(traj89[s][2][d], pd, sizeof pd);
            }
#undef L_Q
        }
#endif
        for (int p = 0; p < NPREC; ++p)
            progress("fig8-9: %-11s delta = %4d eps: L(0) = %+.3e, L in [%+.3e, %+.3e], %ld sign changes of L, "
                     "%ld of Pi3, %ld of Pi2", prec_names[p], delta_eps[d], r89[p][d].l0, r89[p][d].lmin,
                     r89[p][d].lmax, r89[p][d].l_changes, r89[p][d].pi3_changes, r89[p][d].pi2_changes);
        continue;
    failed:
        fprintf(stderr, "sok3 paper: fig8-9: Lewis-Simo failed (delta = %d eps)\n", delta_eps[d]);
        return 0;
    }
    /* fig8.csv: the orbits (every other step); fig9.csv: Pi3(t) (every step); table89.csv: L */
    FILE *f = open_out("fig8.csv");
    if (!f) return 0;
    fputs("t", f);
    for (int p = 0; p < NPREC; ++p)
        for (int d = 0; d < 3; ++d)
            fprintf(f, ",pi1_%s_%d,pi2_%s_%d,pi3_%s_%d", prec_names[p], -delta_eps[d], prec_names[p], -delta_eps[d],
                    prec_names[p], -delta_eps[d]);
    fputc('\n', f);
    for (long s = 0; s <= n89; s += 2) {
        fprintf(f, "%.1f", s * 0.1);
        for (int p = 0; p < NPREC; ++p)
            for (int d = 0; d < 3; ++d)
                fprintf(f, ",%.6e,%.6e,%.6e", traj89[s][p][d][0], traj89[s][p][d][1], traj89[s][p][d][2]);
        fputc('\n', f);
    }
    if (!close_out(f, "fig8.csv")) return 0;
    f = open_out("fig9.csv");
    if (!f) return 0;
    fputs("t", f);
    for (int p = 0; p < NPREC; ++p)
        for (int d = 0; d < 3; ++d) fprintf(f, ",pi3_%s_%d", prec_names[p], -delta_eps[d]);
    fputc('\n', f);
    for (long s = 0; s <= n89; ++s) {
        fprintf(f, "%.1f", s * 0.1);
        for (int p = 0; p < NPREC; ++p)
            for (int d = 0; d < 3; ++d) fprintf(f, ",%.6e", traj89[s][p][d][2]);
        fputc('\n', f);
    }
    if (!close_out(f, "fig9.csv")) return 0;
    f = open_out("table89.csv");
    if (!f) return 0;
    fputs("precision,delta_eps,L0,L_min,L_max,L_end,L_sign_changes,pi3_sign_changes,pi2_sign_changes,keeps_sign\n", f);
    for (int p = 0; p < NPREC; ++p)
        for (int d = 0; d < 3; ++d) {
            const run89 *r = &r89[p][d];
            const int keeps = r->l_changes == 0 && (r->l0 > 0 ? r->lmin > 0 : r->l0 < 0 ? r->lmax < 0 : 0);
            fprintf(f, "%s,%d,%.6e,%.6e,%.6e,%.6e,%ld,%ld,%ld,%d\n", prec_names[p], delta_eps[d], r->l0, r->lmin,
                    r->lmax, r->lend, r->l_changes, r->pi3_changes, r->pi2_changes, keeps);
        }
    return close_out(f, "table89.csv");
}

/* ---- plots ---- */

static int plots(void)
{
    char path[PATHMAX];
    join(path, sizeof path, tmpdir, "plots.gp");
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "sok3 paper: %s: %s\n", path, strerror(errno));
        return 0;
    }
    fputs("set terminal pngcairo size 900,600 enhanced font 'Sans,11'\n"
          "set datafile separator ','\n"
          "set grid\n"
          "set key top left\n"
          "set format y '%.0e'\n"
          "sel(c, name, v) = (strcol(c) eq name) ? v : 1/0\n"
          "# Fig. 1\n"
          "set output 'fig1.png'\n"
          "set title 'Fig. 1: CPU time vs step size (paper\\_s4, T = 30, median of repeats)'\n"
          "set logscale xy 2\n"
          "set format x '2^{%L}'\n"
          "set xlabel 'dt'\nset ylabel 'CPU time [s]'\n"
          "plot 'fig1.csv' every ::1 using 3:(sel(1,'lewis_simo',$5)) with linespoints lw 2 title 'Lewis-Simo', \\\n"
          "     '' every ::1 using 3:(sel(1,'munthe_kaas',$5)) with linespoints lw 2 title 'Munthe-Kaas'\n"
          "# Fig. 2\n"
          "set output 'fig2.png'\n"
          "set title 'Fig. 2: error (53) vs CPU time'\n"
          "set logscale xy 10\n"
          "set format x '10^{%L}'\nset format y '10^{%L}'\n"
          "set key top right\n"
          "set xlabel 'CPU time [s]'\nset ylabel 'max_i |{/Symbol P}(t_i) - {/Symbol P}^{(s)}(t_i)|'\n"
          "plot 'fig2.csv' every ::1 using 4:(sel(1,'lewis_simo',$5)) with linespoints lw 2 title 'LS vs exact (elliptic)', \\\n"
          "     '' every ::1 using 4:(sel(1,'munthe_kaas',$5)) with linespoints lw 2 dt 2 title 'MK vs exact', \\\n"
          "     '' every ::1 using 4:(sel(1,'lewis_simo',$7)) with linespoints lw 1 title 'LS vs LS at 2^{-13} (paper)', \\\n"
          "     '' every ::1 using 4:(sel(1,'munthe_kaas',$7)) with linespoints lw 1 dt 2 title 'MK vs LS at 2^{-13} (paper)'\n"
          "# Figs. 3, 4\n"
          "unset logscale\n"
          "set logscale y 10\n"
          "set format x '%g'\nset format y '10^{%L}'\n"
          "set xlabel 't'\nset ylabel '|relative error| (+10^{-18})'\n"
          "set key bottom right\n"
          "set output 'fig3.png'\n"
          "set title 'Fig. 3: first integrals, Lewis-Simo at dt = 1/8 (RK4 for comparison)'\n"
          "plot 'fig3.csv' every ::1 using 1:(abs($2)+1e-18) with lines lw 2 title 'H, Lewis-Simo', \\\n"
          "     '' every ::1 using 1:(abs($3)+1e-18) with lines lw 2 title 'K, Lewis-Simo', \\\n"
          "     '' every ::1 using 1:(abs($4)+1e-18) with lines title 'H, RK4', \\\n"
          "     '' every ::1 using 1:(abs($5)+1e-18) with lines title 'K, RK4'\n"
          "set output 'fig4.png'\n"
          "set title 'Fig. 4: first integrals, Munthe-Kaas at dt = 1/8 (RK4 for comparison)'\n"
          "plot 'fig4.csv' every ::1 using 1:(abs($2)+1e-18) with lines lw 2 title 'H, Munthe-Kaas', \\\n"
          "     '' every ::1 using 1:(abs($3)+1e-18) with lines lw 2 title 'K, Munthe-Kaas', \\\n"
          "     '' every ::1 using 1:(abs($4)+1e-18) with lines title 'H, RK4', \\\n"
          "     '' every ::1 using 1:(abs($5)+1e-18) with lines title 'K, RK4'\n"
          "# Fig. 5\n"
          "set output 'fig5.png'\n"
          "set title 'Fig. 5: attitude error (69) vs CPU time (against the paper''s RK4 standard)'\n"
          "set logscale xy 10\n"
          "set format x '10^{%L}'\nset format y '10^{%L}'\n"
          "set xlabel 'CPU time of the attitude steps [s]'\nset ylabel 'max_k d(q(t_k), q^{(s)}(t_k))'\n"
          "set key outside right\n",
          f);
    fputs("plot ", f);
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const char *name = sok3_attitude_methods[k]->name;
        if (!strcmp(name, "rk4")) continue;
        fprintf(f, "%s'fig5.csv' every ::1 using 4:(sel(1,'%s',$6)) with linespoints lw 2 title '%s' noenhanced",
                k ? ", \\\n     " : "", name, name);
    }
    fputs("\n", f);
    fputs("# Fig. WP\n"
          "set output 'fig_wp.png'\n"
          "set title 'Work-precision: error (53) against the elliptic solution vs CPU time (paper\\_s4, [0, 30])'\n"
          "set xlabel 'CPU time [s] (median of repeats)'\nset ylabel 'max_i |{/Symbol P}(t_i) - {/Symbol P}(t_i)_{exact}|'\n"
          "plot 'fig_wp.csv' every ::1 using 5:(sel(1,'lewis_simo',$6)) with linespoints lw 2 title 'Lewis-Simo (dt = 2^{-3}..)', \\\n"
          "     '' every ::1 using 5:(sel(1,'munthe_kaas',$6)) with linespoints lw 2 dt 2 title 'Munthe-Kaas'",
          f);
    if (have_peers)
        fputs(", \\\n     '' every ::1 using 5:(sel(1,'gsl_rk4',$6)) with linespoints lw 2 title 'GSL rk4 (fixed dt)', \\\n"
              "     '' every ::1 using 5:(sel(1,'gsl_rk4imp',$6)) with linespoints lw 2 title 'GSL rk4imp (Gauss, fixed dt)', \\\n"
              "     '' every ::1 using 5:(sel(1,'gsl_rk8pd',$6)) with linespoints lw 2 title 'GSL rk8pd (tol 10^{-3}..)'",
              f);
    fputs("\n", f);
    fprintf(f,
            "# Fig. 6\n"
            "unset logscale\nset format x '%%g'\nset format y '%%g'\nset key off\nset grid\n"
            "set output 'fig6.png'\nset terminal pngcairo size 1200,600 enhanced font 'Sans,11'\n"
            "set multiplot layout 1,2 title 'Fig. 6: MRP s(t) over one period of {/Symbol P} (paper\\_s4, from the identity; B = s(T))'\n"
            "set size ratio -1\n"
            "set title '(a.1) projection on the {/Symbol P}_1{/Symbol P}_2 plane'\nset xlabel 's_1'\nset ylabel 's_2'\n"
            "plot 'fig6.csv' every ::1 using 2:3 with lines lw 2, '' every ::1 using 2:3 with points pt 7 ps 0.3, "
            "'-' using 1:2:3 with labels offset 1,1 font ',12', '-' using 1:2 with points pt 7 ps 1.5\n"
            "%.6f,%.6f,B\ne\n%.6f,%.6f\ne\n"
            "set title '(a.2) projection on the {/Symbol P}_2{/Symbol P}_3 plane'\nset xlabel 's_2'\nset ylabel 's_3'\n"
            "plot 'fig6.csv' every ::1 using 3:4 with lines lw 2, '' every ::1 using 3:4 with points pt 7 ps 0.3, "
            "'-' using 1:2:3 with labels offset 1,1 font ',12', '-' using 1:2 with points pt 7 ps 1.5\n"
            "%.6f,%.6f,B\ne\n%.6f,%.6f\ne\n"
            "unset multiplot\nset size noratio\n",
            b_s[0][0], b_s[0][1], b_s[0][0], b_s[0][1], b_s[0][1], b_s[0][2], b_s[0][1], b_s[0][2]);
    fprintf(f,
            "# Fig. 7\n"
            "set terminal pngcairo size 1200,1100 enhanced font 'Sans,10'\nset output 'fig7.png'\n"
            "set multiplot layout 2,2 title 'Fig. 7: Lewis-Simo orbits, dt = 0.1, t in [0, 50], (72) with sin(alpha) = n/10 (bullets); separatrix dashed'\n"
            "set view 60, 120\nset view equal xyz\nset xlabel '{/Symbol P}_1'\nset ylabel '{/Symbol P}_2'\nset zlabel '{/Symbol P}_3'\n"
            "set xrange [-2.2:2.2]\nset yrange [-2.2:2.2]\nset zrange [-2.2:2.2]\nset xyplane 0\n");
    static const char *const mer[4] = {"(a) beta = 0", "(b) beta = pi/20", "(c) beta = arccos(sqrt(a_1/(a_1+a_3))) = %.4f",
                                       "(d) beta = pi/2"};
    for (int m = 0; m < 4; ++m) {
        fputs("set title '", f);
        fprintf(f, mer[m], beta7[2]);
        fprintf(f, "' noenhanced\n"
                   "splot 'fig7.csv' every ::1 using 4:5:(($1==%d)?$6:1/0) with lines lc rgb '#1f77b4', "
                   "'' every ::1 using 4:5:(($1==%d && $3==0)?$6:1/0) with points pt 7 ps 0.8 lc rgb 'black', "
                   "'' every ::1 using 4:5:(($1==-1)?$6:1/0) with lines dt 2 lw 2 lc rgb 'red'\n",
                m, m);
    }
    fputs("unset multiplot\nunset view\nset xrange [*:*]\nset yrange [*:*]\nset zrange [*:*]\nset size noratio\n", f);
    /* Figs. 8-9 */
    fprintf(f,
            "# Fig. 8\n"
            "set terminal pngcairo size 1200,600 enhanced font 'Sans,10'\nset output 'fig8.png'\nset key outside bottom\n"
            "set multiplot layout 1,2 title 'Fig. 8: orbits near the separatrices, alpha = alpha_s + delta, beta = pi/2, LS dt = 0.1, t in [0, %g]'\n"
            "ts = %.17g\n"
            "set xlabel '{/Symbol P}_2'\nset ylabel '{/Symbol P}_3'\n",
            n89 * 0.1, (double)tan_s_l);
    for (int zoom = 0; zoom < 2; ++zoom) {
        if (zoom)
            fputs("set title 'near the intersection of the separatrix planes'\nset xrange [-0.3:0.3]\nset yrange [-0.3:0.3]\n", f);
        else
            fputs("set title 'projection on the {/Symbol P}_2{/Symbol P}_3 plane'\nset xrange [-2.2:2.2]\nset yrange [-2.2:2.2]\n", f);
        fputs("plot ts*x with lines dt 3 lc rgb 'black' title 'separatrix planes', -ts*x with lines dt 3 lc rgb 'black' notitle", f);
        for (int p = 0; p < NPREC; ++p)
            for (int d = 0; d < 3; ++d)
                fprintf(f, ", 'fig8.csv' every ::1 using %d:%d with lines lw %d dt %d title '%s, delta = %d eps' noenhanced",
                        2 + 3 * (3 * p + d) + 1, 2 + 3 * (3 * p + d) + 2, p ? 1 : 2, p + 1, prec_names[p], delta_eps[d]);
        fputc('\n', f);
    }
    fputs("unset multiplot\nset xrange [*:*]\nset yrange [*:*]\n", f);
    fprintf(f, "# Fig. 9\nset terminal pngcairo size 1000,900 enhanced font 'Sans,10'\nset output 'fig9.png'\nset key outside right\n"
               "set multiplot layout 3,1 title 'Fig. 9: {/Symbol P}_3(t), initial values as in Fig. 8'\n"
               "set xlabel 't'\nset ylabel '{/Symbol P}_3'\n");
    for (int d = 0; d < 3; ++d) {
        fprintf(f, "set title 'delta = %d eps'\nplot ", delta_eps[d]);
        for (int p = 0; p < NPREC; ++p)
            fprintf(f, "%s'fig9.csv' every ::1 using 1:%d with lines lw %d dt %d title '%s' noenhanced", p ? ", " : "",
                    2 + 3 * p + d, NPREC - p, p + 1, prec_names[p]);
        fputc('\n', f);
    }
    fputs("unset multiplot\n", f);
    if (fclose(f) != 0) {
        fprintf(stderr, "sok3 paper: %s: write failed\n", path);
        return 0;
    }
    char *argv[] = {"gnuplot", "plots.gp", NULL};
    const int rc = run_program(tmpdir, argv, 0);
    if (rc != 0) {
        fprintf(stderr, "sok3 paper: gnuplot failed on %s (status %d)\n", path, rc);
        return 0;
    }
    static const char *const pngs[] = {"fig1.png", "fig2.png", "fig3.png", "fig4.png", "fig5.png",
                                       "fig6.png", "fig7.png", "fig8.png", "fig9.png", "fig_wp.png"};
    for (size_t i = 0; i < sizeof pngs / sizeof pngs[0]; ++i) {
        struct stat sb;
        join(path, sizeof path, tmpdir, pngs[i]);
        if (stat(path, &sb) != 0 || sb.st_size == 0) {
            fprintf(stderr, "sok3 paper: gnuplot did not write %s\n", path);
            return 0;
        }
    }
    join(path, sizeof path, tmpdir, "plots.gp");
    remove(path);
    return 1;
}

/* ---- REPORT.md ---- */

static void fmt_num(FILE *f, double v, const char *fmt)
{
    if (isnan(v))
        fputs("–", f);
    else
        fprintf(f, fmt, v);
}

/* The cheapest measured run of fig_wp whose error is at most target: its method and parameter
 * into name/param, its CPU time returned (INFINITY if none reaches it). only: restrict to a method. */
static double wp_cheapest(double target, const char *only, const char **name, char *param, size_t np)
{
    double best = INFINITY;
    *name = NULL;
    param[0] = '\0';
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < ndyn; ++j)
            if (dyn[k][j].err_exact <= target && dyn[k][j].cpu < best && (!only || !strcmp(only, steppers[k]->name))) {
                best = dyn[k][j].cpu;
                *name = steppers[k]->name;
                snprintf(param, np, "dt = 2^-%d", dyn[k][j].e);
            }
    for (int kind = 0; have_peers && kind < NPEER; ++kind)
        for (int j = 0; j < nwp_peer[kind]; ++j) {
            const wp_result *r = &wp_peer[kind][j];
            if (r->err <= target && r->cpu < best && (!only || !strcmp(only, peer_names[kind]))) {
                best = r->cpu;
                *name = peer_names[kind];
                if (kind < 2)
                    snprintf(param, np, "dt = 2^-%d", r->e);
                else
                    snprintf(param, np, "tol = %.0e", r->tol);
            }
        }
    return best;
}

static const drift_result *drift_of(const char *name)
{
    for (int i = 0; i < ndrift; ++i)
        if (!strcmp(drift[i].name, name)) return &drift[i];
    return NULL;
}

static int report_wp(FILE *f)
{
    fprintf(f,
            "\n## Speed against error: the kit beside GSL's odeiv2 ([fig_wp.csv](fig_wp.csv), "
            "[table_drift.csv](table_drift.csv))\n\n![Fig. WP](fig_wp.png)\n\n"
            "Error (53) against the long double elliptic solution on [0, 30] vs CPU time (median of %d repeats). "
            "Lewis–Simo and Munthe–Kaas: the runs of Figs. 1–2 (dt = 2^-3..2^-%d, error over every step). ",
            repeats, dyn[0][ndyn - 1].e);
    if (!have_peers) {
        fputs("**GSL was not found when this sok3 was built: the peers (GSL's rk4, rk4imp and rk8pd) were not "
              "measured**, and the table below has the kit's methods only.\n\n",
              f);
    } else {
        fprintf(f,
                "GSL %s odeiv2: `gsl_odeiv2_step_rk4` and `gsl_odeiv2_step_rk4imp` (2-stage Gauss, preserves "
                "quadratic invariants; the Jacobian of rhs exact by polarisation, rhs being quadratic; Newton at "
                "epsabs = epsrel = 1e-14) called step by step at the same dts, error over every step; "
                "`gsl_odeiv2_step_rk8pd` under `gsl_odeiv2_driver` (epsabs = epsrel = tol, tol = 1e-3..%.0e), "
                "output and error at t = 1, 2, ..., 30 (an output time ends a step, so finer output would cap its "
                "step size). GSL's rk4 and rk4imp estimate their error by step doubling on every step: a step of "
                "size dt is two steps of dt/2 plus one of dt (3x the work), and the result is the two half "
                "steps'; that is what a GSL user pays, and what the figure shows.\n\n",
                SOK3_GSL_VERSION, wp_peer[2][nwp_peer[2] - 1].tol);
    }
    fputs("| method | dt or tol | steps | CPU [s] | error (53) |\n|---|---|---|---|---|\n", f);
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < ndyn; ++j)
            fprintf(f, "| %s | 2^-%d | %ld | %.3e | %.3e |\n", steppers[k]->name, dyn[k][j].e, dyn[k][j].steps,
                    dyn[k][j].cpu, dyn[k][j].err_exact);
    for (int kind = 0; have_peers && kind < NPEER; ++kind)
        for (int j = 0; j < nwp_peer[kind]; ++j) {
            const wp_result *r = &wp_peer[kind][j];
            if (kind < 2)
                fprintf(f, "| %s | 2^-%d | %lu | %.3e | %.3e |\n", peer_names[kind], r->e, r->steps, r->cpu, r->err);
            else
                fprintf(f, "| %s | %.0e | %lu | %.3e | %.3e |\n", peer_names[kind], r->tol, r->steps, r->cpu, r->err);
        }
    fprintf(f,
            "\n### Invariant drift over T = %.0e ([table_drift.csv](table_drift.csv))\n\n"
            "Fixed steps at dt = 1/8 (H and K after every step)%s",
            drift_t, have_peers ? "; rk8pd at tol = " : "");
    if (have_peers) fprintf(f, "%.0e with output at t = 1, 2, ... (H and K there)", drift_tol);
    fputs(".\n\n| method | dt | tol | steps | CPU [s] | max \\|H/H0 - 1\\| | max \\|K/K0 - 1\\| |\n"
          "|---|---|---|---|---|---|---|\n",
          f);
    for (int i = 0; i < ndrift; ++i) {
        const drift_result *r = &drift[i];
        fprintf(f, "| %s | ", r->name);
        fmt_num(f, r->dt, "%g");
        fputs(" | ", f);
        fmt_num(f, r->tol, "%.0e");
        fprintf(f, " | %lu | %.3f | %.3e | %.3e |\n", r->steps, r->cpu, r->dh, r->dk);
    }
    /* where each method wins, from the measured values */
    fputs("\n**Where each method wins.** Cheapest measured run reaching an error (53) of at most", f);
    static const double targets[] = {1e-2, 1e-4, 1e-6, 1e-8, 1e-10};
    int first = 1;
    for (size_t t = 0; t < sizeof targets / sizeof targets[0]; ++t) {
        const char *name, *lsname;
        char param[64], lsparam[64];
        const double c = wp_cheapest(targets[t], NULL, &name, param, sizeof param);
        const double cls = wp_cheapest(targets[t], "lewis_simo", &lsname, lsparam, sizeof lsparam);
        if (!name) continue;
        fprintf(f, "%s %.0e: %s (%s, %.2e s", first ? "" : ";", targets[t], name, param, c);
        if (lsname && strcmp(name, "lewis_simo"))
            fprintf(f, "; Lewis–Simo needs %.2e s, %.1f times more, at %s", cls, cls / c, lsparam);
        else if (!lsname)
            fputs("; no Lewis–Simo run reaches it", f);
        fputc(')', f);
        first = 0;
    }
    fputs(".", f);
    if (first) fputs(" (none of the targets is reached)", f);
    const drift_result *ls = drift_of("lewis_simo"), *mk = drift_of("munthe_kaas");
    fprintf(f,
            " Over T = %.0e at dt = 1/8 Lewis–Simo keeps H and K to %.1e and %.1e, Munthe–Kaas to %.1e and %.1e "
            "(its H as far as the simplified Newton iteration solves the step)",
            drift_t, ls->dh, ls->dk, mk->dh, mk->dk);
    if (have_peers) {
        const drift_result *rk4 = drift_of("gsl_rk4"), *imp = drift_of("gsl_rk4imp"), *p8 = drift_of("gsl_rk8pd");
        const char *n8, *nimp;
        char q8[64], qimp[64];
        const double tight = 1e-8;
        const double c8 = wp_cheapest(tight, "gsl_rk8pd", &n8, q8, sizeof q8);
        const double cimp = wp_cheapest(tight, "gsl_rk4imp", &nimp, qimp, sizeof qimp);
        fprintf(f,
                "; GSL's rk4imp, whose Gauss scheme preserves quadratic invariants, keeps them to %.1e and %.1e "
                "(its Newton tolerance), while GSL's rk4 drifts by %.1e in H and %.1e in K (%.0e times Lewis–Simo's "
                "H drift) and rk8pd at tol = 1e-10 by %.1e and %.1e. ",
                imp->dh, imp->dk, rk4->dh, rk4->dk, rk4->dh / fmax(ls->dh, 1e-300), p8->dh, p8->dk);
        if (n8 && nimp)
            fprintf(f, "For an error of 1e-8 rk8pd costs %.2e s (%s) against rk4imp's %.2e s (%s), %.0f times less. ", c8,
                    q8, cimp, qimp, cimp / c8);
        fputs("So: ", f);
        const char *cheap_name;
        char cheap_param[64];
        wp_cheapest(1e-6, NULL, &cheap_name, cheap_param, sizeof cheap_param);
        if (cheap_name) {
            const drift_result *cd = drift_of(cheap_name);
            fprintf(f, "for accuracy over a finite horizon %s (%s) is the cheapest at an error of 1e-6", cheap_name,
                    cheap_param);
            if (cd && (cd->dh > 100 * ls->dh || cd->dk > 100 * ls->dk))
                fprintf(f, ", but it does not keep H and K (%.1e and %.1e over T = %.0e)", cd->dh, cd->dk, drift_t);
            fputs("; ", f);
        }
        const double ratio = imp->cpu / fmax(ls->cpu, 1e-9);
        fprintf(f,
                "for long runs where H and K must hold, Lewis–Simo (%.1e, %.1e) and rk4imp (%.1e, %.1e) keep them, "
                "and Lewis–Simo takes %.2g times the CPU time of rk4imp over the same long run (%.3f s against "
                "%.3f s, both at dt = 1/8, where rk4imp is the more accurate per step: order 4 against 2); ",
                ls->dh, ls->dk, imp->dh, imp->dk, 1 / ratio, ls->cpu, imp->cpu);
        int rk4_wins = 0;
        for (size_t t = 0; t < sizeof targets / sizeof targets[0]; ++t) {
            const char *name;
            char param[64];
            wp_cheapest(targets[t], NULL, &name, param, sizeof param);
            if (name && !strcmp(name, "gsl_rk4")) rk4_wins = 1;
        }
        fprintf(f, "GSL's explicit rk4 is %s, and it drifts by %.1e in H over T = %.0e (%s rk8pd's %.1e).\n",
                rk4_wins ? "the cheapest at some of these targets" : "the cheapest at none of these targets",
                rk4->dh, drift_t, rk4->dh > p8->dh ? "more than" : "less than", p8->dh);
    } else {
        fputs(". The peers were not measured (no GSL), so there is nothing to compare against here.\n", f);
    }
    return 1;
}

static int report(int quick)
{
    FILE *f = open_out("REPORT.md");
    if (!f) return 0;
    const dyn_result *ls = dyn[0], *mk = dyn[1];
    const int last = ndyn - 1;
    fprintf(f, "# sok3 paper: reproducing the paper's sections 4 and 6\n\n"
               "Scene `paper_s4`: I = (1, 0.7, 0.4), eps = (0, 0, 5), Pi(0) = (0, 2 cos 0.3, 2 sin 0.3), T = 30.\n"
               "Command: `sok3 paper%s`. CPU times are process CPU time, median of %d repeats, on this machine\n"
               "(the paper's: MATLAB on a 450 MHz Pentium, so only ratios between methods are comparable).\n"
               "Corrected mathematics and errata: `docs/MATH.md` in the sok3 repository. Every number below is in\n"
               "the CSV next to its figure.\n\n",
            quick ? " --quick" : "", repeats);

    /* Figs. 1-2 */
    fprintf(f, "## Fig. 1: CPU time vs step size ([fig1.csv](fig1.csv))\n\n![Fig. 1](fig1.png)\n\n"
               "## Fig. 2: error (53) vs CPU time ([fig2.csv](fig2.csv))\n\n![Fig. 2](fig2.png)\n\n"
               "| dt | LS ns/step | LS Newton it/step | MK ns/step | MK it/step | LS error (exact) | order | MK error (exact) | LS error (vs LS 2^-13, paper) | order |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n");
    for (int j = 0; j < ndyn; ++j) {
        fprintf(f, "| 2^-%d | %.1f | %.2f | %.1f | %.2f | %.3e | ", ls[j].e, ls[j].ns_per_step, ls[j].iter_per_step,
                mk[j].ns_per_step, mk[j].iter_per_step, ls[j].err_exact);
        fmt_num(f, j ? order(ls[j - 1].err_exact, ls[j].err_exact, 1) : NAN, "%.2f");
        fprintf(f, " | %.3e | %.3e | ", mk[j].err_exact, ls[j].err_ls13);
        fmt_num(f, j ? order(ls[j - 1].err_ls13, ls[j].err_ls13, 1) : NAN, "%.2f");
        fputs(" |\n", f);
    }
    double ratio_min = INFINITY;
    for (int j = 0; j < ndyn; ++j)
        if (mk[j].cpu / ls[j].cpu < ratio_min) ratio_min = mk[j].cpu / ls[j].cpu;
    char crossover[512];
    snprintf(crossover, sizeof crossover,
             "At small steps we do not: there simplified Newton needs about as few iterations as full Newton "
             "(%.2f against %.2f at dt = 2^-%d) and each is cheaper (no Jacobian rebuilt), so MK is the faster "
             "of the two (%.1f against %.1f ns/step). ",
             mk[last].iter_per_step, ls[last].iter_per_step, mk[last].e, mk[last].ns_per_step, ls[last].ns_per_step);
    double mk_ls_diff = 0;
    for (int j = 0; j < ndyn; ++j) {
        const double d = fabs(mk[j].err_exact - ls[j].err_exact) / ls[j].err_exact;
        if (d > mk_ls_diff) mk_ls_diff = d;
    }
    fprintf(f,
            "\nThe paper publishes Figs. 1–2 only as plots (no numbers), so the comparison is qualitative.\n\n"
            "**Where we differ and why.** The paper finds Lewis–Simo (LS) faster than Munthe-Kaas (MK) and "
            "\"more efficient\". Here MK takes %.2f (dt = 2^-3) to %.2f (dt = 2^-%d) times the CPU time of LS. "
            "At large steps we agree: MK's simplified Newton iteration with the frozen Jacobian DF_MK(0) "
            "converges only linearly (%.1f iterations per step at dt = 2^-3 against %.1f for LS's full Newton; "
            "MATH.md 1b), and it converges at all only once the sign of the J term in (52) is corrected "
            "(MATH.md 1, row (52): with the printed sign it diverges at dt = 1/8). %s"
            "We do not find LS more *accurate*: solved to convergence, "
            "(50) is the LS equation itself (F_MK = S^-1 F_LS, MATH.md 1b), so both give the same map and the "
            "same errors (they differ by at most %.1e relative here); any accuracy gap in the paper's Fig. 2 is "
            "an artefact of its solver settings. Both are second order (observed %.2f for LS between the two "
            "finest steps, against the exact solution). Errors are measured against the Jacobi-elliptic closed "
            "form of MATH.md 2 (long double; checked against the 40-digit `sok3ref --elliptic` to ~1e-18), not "
            "against the paper's standard \"LS at dt = 2^-13\": that standard is itself %.3e from the exact "
            "solution, so errors measured against it are biased low at fine steps (at dt = 2^-%d: %.3e against "
            "it versus %.3e true; apparent order %.2f instead of %.2f) — MATH.md 2.\n\n",
            mk[0].cpu / ls[0].cpu, mk[last].cpu / ls[last].cpu, mk[last].e, mk[0].iter_per_step,
            ls[0].iter_per_step,
            ratio_min < 1 ? crossover : "",
            mk_ls_diff,
            last ? order(ls[last - 1].err_exact, ls[last].err_exact, 1) : NAN, std13_bias, ls[last].e,
            ls[last].err_ls13, ls[last].err_exact, last ? order(ls[last - 1].err_ls13, ls[last].err_ls13, 1) : NAN,
            last ? order(ls[last - 1].err_exact, ls[last].err_exact, 1) : NAN);

    /* Figs. 3-4 */
    fprintf(f,
            "## Fig. 3: first integrals, Lewis–Simo, dt = 1/8 ([fig3.csv](fig3.csv))\n\n![Fig. 3](fig3.png)\n\n"
            "## Fig. 4: first integrals, Munthe-Kaas, dt = 1/8 ([fig4.csv](fig4.csv))\n\n![Fig. 4](fig4.png)\n\n"
            "| method (dt = 1/8, T = 30) | max \\|dH/H\\| | max \\|dK/K\\| |\n|---|---|---|\n"
            "| Lewis–Simo | %.2e | %.2e |\n| Munthe-Kaas | %.2e | %.2e |\n| classical RK4 (comparison) | %.2e | %.2e |\n\n"
            "**Where we differ and why.** The paper shows both methods preserving H and K \"very favorably\" and "
            "gives no numbers. We agree and can be precise: K is conserved to round-off by both for any Newton "
            "iterate (C(X) is in SO_K(3), MATH.md 1a), and H to round-off by LS and by MK solved to the Newton "
            "tolerance 1e-14 (with a fixed small number of simplified-Newton iterations the MK energy error "
            "would be ~1e-3 per step, MATH.md 1b). The paper's text says dt = 2^-3 and its captions 1/8: the "
            "same step. Note that H and K are indefinite for this scene (Kmat = diag(-4, -4, 1), "
            "S = diag(1, 0.7, -1.6); MATH.md 0), and that the dynamics is (5) corrected, "
            "Pi_dot = (Kmat Pi) x (S^-1 Pi), not the printed Pi x S^-1 Pi (MATH.md 1). The non-symplectic RK4 at "
            "the same step drifts in both integrals, by the amounts above.\n\n",
            hk_max[0][0], hk_max[0][1], hk_max[1][0], hk_max[1][1], hk_max[2][0], hk_max[2][1]);

    /* Table 1 + Fig. 5 */
    fprintf(f,
            "## Table 1: attitude methods ([table1.csv](table1.csv))\n\n"
            "Pi from Lewis–Simo at dt = 2^-12 sampled at each dt (as the paper); CPU time of the attitude steps only; "
            "error (69) as the attitude distance min(|q - q_s|, |q + q_s|) maximised over t = k/8. Columns: "
            "*std* against the paper's standard (RK4 on the MRP equation at 2^-12, same Pi); *exact Pi* against "
            "RK4 at 2^-12 driven by the elliptic Pi (the paper's standard is %.2e from it: the floor of that "
            "column is the error of LS at 2^-12 in Pi); *end to end* against the same, the attitude driven by "
            "LS at the step's own dt. Orders are log2 of the error ratio per dt / 8. The paper's rows: Heun = "
            "mrp_heun, AKW (61) = akw_exp (akw_cayley is (59)), Buss and Hairer = buss/buss_paper and "
            "hairer/hairer_paper.\n\n"
            "| method | dt | ns/step | CPU s | error (std) | order | error (exact Pi) | error (end to end) | order | paper | paper CPU s | paper error | paper order |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
            std_vs_exact);
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const char *name = sok3_attitude_methods[k]->name;
        const int row = paper_row(name);
        for (int j = 0; j < ntab; ++j) {
            const att_result *r = &att[k][j];
            fprintf(f, "| %s | 2^-%d | %.1f | %.2e | ", j ? "" : name, tab_exps[j], r->ns_per_step, r->cpu);
            if (r->err_std == 0)
                fputs("(standard) | – | ", f);
            else {
                fprintf(f, "%.3e | ", r->err_std);
                fmt_num(f, j && att[k][j - 1].err_std > 0 ? order(att[k][j - 1].err_std, r->err_std, 3) : NAN, "%.2f");
                fputs(" | ", f);
            }
            fprintf(f, "%.3e | %.3e | ", r->err_exact, r->err_e2e);
            fmt_num(f, j ? order(att[k][j - 1].err_e2e, r->err_e2e, 3) : NAN, "%.2f");
            if (row >= 0) {
                fprintf(f, " | %s | ", j ? "" : paper_rows[row]);
                fmt_num(f, paper_cpu[row][j], "%.2f");
                fputs(" | ", f);
                fmt_num(f, paper_err[row][j], "%.5g");
                fputs(" | ", f);
                fmt_num(f, j ? order(paper_err[row][j - 1], paper_err[row][j], 3) : NAN, "%.2f");
                fputs(" |\n", f);
            } else {
                fputs(" | | | | |\n", f);
            }
        }
    }
    fprintf(f, "\n## Fig. 5: attitude error vs CPU time ([fig5.csv](fig5.csv))\n\n![Fig. 5](fig5.png)\n\n");
    /* the measured orders quoted in the paragraph */
    double o_akw = NAN, o_buss = NAN, o_bussp = NAN, o_hair = NAN, o_hairp = NAN;
    double ns[3][2] = {{NAN, NAN}, {NAN, NAN}, {NAN, NAN}}; /* akw_exp, mrp_heun, hairer: coarsest, finest */
    size_t buss_k = 0, akw_k = 0;
    double speed_lo = INFINITY, speed_hi = 0;                 /* paper CPU / ours */
    double ratio[2][2] = {{INFINITY, 0}, {INFINITY, 0}};      /* ours / paper error: Heun, AKW (61) */
    for (size_t k = 0; k < sok3_nattitude_methods; ++k) {
        const char *name = sok3_attitude_methods[k]->name;
        const double o = order(att[k][0].err_std, att[k][1].err_std, 3);
        const int which = !strcmp(name, "akw_exp") ? 0 : !strcmp(name, "mrp_heun") ? 1 : !strcmp(name, "hairer") ? 2 : -1;
        if (which >= 0) ns[which][0] = att[k][0].ns_per_step, ns[which][1] = att[k][ntab - 1].ns_per_step;
        if (!strcmp(name, "akw_exp")) o_akw = o;
        if (!strcmp(name, "buss")) o_buss = o, buss_k = k;
        if (!strcmp(name, "akw_exp")) akw_k = k;
        if (!strcmp(name, "buss_paper")) o_bussp = o;
        if (!strcmp(name, "hairer")) o_hair = o;
        if (!strcmp(name, "hairer_paper")) o_hairp = o;
        const int row = paper_row(name);
        for (int j = 0; j < ntab && row >= 0; ++j) {
            const double sp = paper_cpu[row][j] / att[k][j].cpu;
            if (sp < speed_lo) speed_lo = sp;
            if (sp > speed_hi) speed_hi = sp;
            if (which == 0 || which == 1) {
                const double r = att[k][j].err_std / paper_err[row][j];
                if (r < ratio[which][0]) ratio[which][0] = r;
                if (r > ratio[which][1]) ratio[which][1] = r;
            }
        }
    }
    const double buss_gain[2] = {att[akw_k][2].err_std / att[buss_k][2].err_std,
                                 att[buss_k][2].cpu / att[akw_k][2].cpu};
    fprintf(f,
            "**Where we differ and why.** The paper's Buss and Hairer rows fall by only 8 per step size / 8 "
            "(order 1) although both are second-order methods; we reproduce that with the literal algorithms "
            "(buss_paper: order %.2f, line 4 of Algorithm 3 omits the torque from Omega_dot; hairer_paper: "
            "order %.2f, (67) evaluates f with Omega_n at both ends) and the corrected ones are second order "
            "(buss %.2f, hairer %.2f) — MATH.md 1c. Heun and AKW are second order as in the paper (akw_exp %.2f). "
            "Our Heun integrates the corrected MRP kinematics, the negative of (58), with shadow-set switching "
            "(MATH.md 1c; the paper's singularity 's = 0' is really at q4 = +1), and starts from q(0) = (0,0,0,1), "
            "the same attitude as the paper's (0,0,0,-1). (59) and (61) are different maps (MATH.md 1c); the "
            "paper's AKW is (61), akw_exp. Our errors against the paper's standard are %.2f–%.2f times the "
            "paper's for Heun and %.2f–%.2f times for AKW (61): the same orders and magnitudes, not the same "
            "digits (the paper's Heun step 'over 0.1035' and its unstated MRP details cannot be matched exactly). "
            "The paper's error column also carries its standard's own bias: the standard is driven by LS at "
            "2^-12, whose Pi puts it %.2e (in attitude) from the attitude of the exact Pi, so errors at or below "
            "that level (the 2^-12 rows) measure agreement with a biased standard, not accuracy; the end-to-end "
            "column shows what a user gets. CPU times: ours are %.0e–%.0e times smaller than MATLAB's on a "
            "450 MHz Pentium. AKW is the cheapest per step at every dt, as in the paper (%.0f ns/step), but it is "
            "not the most efficient here: the corrected Buss method's error is %.0f times smaller than akw_exp's "
            "at dt = 2^-9 for %.1f times its cost (Fig. 5), so the paper's conclusion holds only against its "
            "first-order Buss. Hairer is the dearest at dt = 2^-3 (%.0f ns/step against Heun's %.0f) "
            "but its Newton iteration needs fewer iterations at small steps, so at the finest dt it costs about "
            "as much as Heun (%.0f against %.0f ns/step), where the paper has it 5 times dearer.\n",
            o_bussp, o_hairp, o_buss, o_hair, o_akw, ratio[1][0], ratio[1][1], ratio[0][0], ratio[0][1],
            std_vs_exact, speed_lo, speed_hi, ns[0][1], buss_gain[0], buss_gain[1], ns[2][0], ns[1][0], ns[2][1], ns[1][1]);
    /* Fig. 6 */
    fprintf(f,
            "\n## Fig. 6: the MRP curve over one period of Pi ([fig6.csv](fig6.csv))\n\n![Fig. 6](fig6.png)\n\n"
            "Period of Pi from the elliptic solution (MATH.md 2): T = %.10Lf. Attitude from the identity by RK4 on "
            "the corrected MRP kinematics (shadow-set switching, %lu switch(es)), driven by Lewis–Simo at dt = T/2^%d.\n\n"
            "| | s1 | s2 | s3 | phi = 4 arccot\\|s\\| |\n|---|---|---|---|---|\n"
            "| point B, ours (rk4) | %.4f | %.4f | %.4f | %.4f |\n| point B, ours (mrp_heun) | %.4f | %.4f | %.4f | %.4f |\n"
            "| point B, paper | 0 | -0.085 | -0.337 | 4.944 |\n\n"
            "**Where we differ and why.** We reproduce point B: %.1e from the paper's s and %.1e from its angle; the paper "
            "gives three decimals. This needs the corrected kinematics (the negative of (58), MATH.md 1c) and the "
            "paper's MRP s = q/(1 - q4) with the shadow set |s| <= 1: the jump of the curve is the switch A -> A'.\n\n",
            period6, b_switches, E6, b_s[0][0], b_s[0][1], b_s[0][2], b_phi[0], b_s[1][0], b_s[1][1], b_s[1][2], b_phi[1],
            dist_d(b_s[0], paper_b), fabs(b_phi[0] - paper_phi));
    /* Section 7 */
    fprintf(f,
            "## Section 7: closed forms (scene `stabilized_s7`: the same body, eps = (0, 0, 5); MATH.md 1d)\n\n"
            "a = (%.10Lf, %.10Lf, %.10Lf), eb = 1 - eps = (%.0Lf, %.0Lf, %.0Lf).\n\n"
            "| quantity | closed form | numerical check |\n|---|---|---|\n"
            "| alpha_s = arctan sqrt(eb3 a3 / a2) | %.17Lf | %.17f (bisection on the side of LS orbits, dt = 0.01) |\n"
            "| separatrix planes Pi3 = ± sqrt(eb3 a3/a2) Pi2 | slope %.15Lf | LS orbit from alpha_s (dt = 2^-10, t <= 8) stays within %.2e of the plane |\n"
            "| separatrix Pi(t) = (M tanh lam t, 2 cos a_s sech lam t, 2 sin a_s sech lam t) | M = %.10f, lam = %.10f | that LS orbit is within %.2e of it |\n"
            "| L = K - eb3 I1 H = I1/2 (a2 Pi3^2 - eb3 a3 Pi2^2) conserved | – | max drift %.2e along the 40 Fig. 7 orbits (relative to I1/2 (\\|a2\\| + \\|eb3 a3\\|) \\|Pi\\|^2) |\n"
            "| ±Pi2 a centre iff eb1 eb3 < 0 | eb1 eb3 = %.0Lf: centre; lambda^2 = eb1 eb3 a1 a3 Pi2^2 = %.6Lf | lambda^2 = %.6f by differences of rhs; orbit from (0.01, 2, 0.01) stays within %.3f of the axis (free body: lambda^2 = %.6f, leaves to %.3f) |\n\n"
            "**Where we differ and why.** (78) as printed evaluates to cos(alpha_s) = %.6Lf (its radicand is cos^2 alpha_s; the arccos is missing), not the angle; "
            "arctan sqrt(eb3 a3/a2) is, and the LS orbits agree with it to %.1e. (75) are hyperbolic, not parabolic, "
            "cylinders; the text writes eps for eb3. The stabilization holds for eps3 = 5 (eb1 eb3 < 0), not for the quoted "
            "'eps1 = eps2 = 1, eps3 < -1' (which makes S singular) — MATH.md 1d.\n\n",
            a7[0], a7[1], a7[2], eb7[0], eb7[1], eb7[2], alpha_s_l, alpha_bisect, tan_s_l, sep_plane_dev, M_sep, lam_sep,
            sep_dev, l7_drift, eb7[0] * eb7[2], eb7[0] * eb7[2] * a7[0] * a7[2] * 4, lam2[0], stay[0], lam2[1], stay[1],
            1 / sqrtl(1 + tan_s_l * tan_s_l), fabs(alpha_bisect - (double)alpha_s_l));
    /* Fig. 7 */
    fprintf(f,
            "## Fig. 7: orbits of the stabilized body ([fig7.csv](fig7.csv))\n\n![Fig. 7](fig7.png)\n\n"
            "Lewis–Simo at dt = 0.1, t in [0, 50], Pi(0) by (72) on beta = 0, pi/20, arccos sqrt(a1/(a1+a3)) = %.6f, pi/2. "
            "Max relative drift along the 40 orbits: L %.2e, H %.2e, K %.2e.\n\n"
            "**Where we differ and why.** (72) as printed, alpha = arcsin(2n/10) for n = 1..10, is undefined for n >= 6 "
            "(2n/10 > 1); we use sin alpha = n/10, n = 1..10, which contains the printed points (even n) and covers the "
            "meridian up to the pole alpha = pi/2. The dashed separatrix is the closed form of MATH.md 1d through "
            "alpha_s on beta = pi/2 (it joins the saddles (±M, 0, 0), M = %.4f); |Pi| is not conserved by the forced "
            "motion, so the orbits leave the sphere |Pi| = 2 (only K and H are conserved).\n\n",
            beta7[2], l7_drift, h7_drift, k7_drift, M_sep);
    /* Figs. 8-9 */
    fprintf(f,
            "## Figs. 8–9: near the separatrix ([fig8.csv](fig8.csv), [fig9.csv](fig9.csv), [table89.csv](table89.csv))\n\n"
            "![Fig. 8](fig8.png)\n\n![Fig. 9](fig9.png)\n\n"
            "alpha = alpha_s + delta, beta = pi/2, Lewis–Simo at dt = 0.1 on [0, %g]. Double: alpha and Pi(0) in double "
            "(as MATLAB); long double: atanl, sqrtl, cosl, sinl, Newton tolerance 1e-18; binary128: sin and cos of alpha_s "
            "are algebraic (t/sqrt(1+t^2), 1/sqrt(1+t^2), t^2 = eb3 a3/a2) and computed in binary128 (square roots by "
            "Newton from long double), delta added by the addition theorem, Newton tolerance 1e-30. Pi1(0) = 0 exactly "
            "(not 2 sin alpha cos(pi/2) rounded). L is evaluated in long double (double runs) or the run's precision.\n\n"
            "| precision | delta | L(0) | min L | max L | sign changes of L | of Pi3 | of Pi2 |\n|---|---|---|---|---|---|---|---|\n",
            n89 * 0.1);
    for (int p = 0; p < NPREC; ++p)
        for (int d = 0; d < 3; ++d) {
            const run89 *r = &r89[p][d];
            fprintf(f, "| %s | %d eps | %+.3e | %+.3e | %+.3e | %ld | %ld | %ld |\n", prec_names[p], delta_eps[d], r->l0,
                    r->lmin, r->lmax, r->l_changes, r->pi3_changes, r->pi2_changes);
        }
    const run89 *d10 = &r89[0][1], *l10 = &r89[1][1];
    fprintf(f,
            "\n**Where we differ and why.** L > 0 means an orbit about ±Pi2 (Pi3 changes sign), L < 0 about ±Pi3. "
            "For delta = -10 eps the exact L(0) is %+.3e; in double the rounding of Pi(0) and the round-off of %ld steps "
            "move L over [%+.3e, %+.3e] (a spread of %.1e, %.0f%% of L(0))%s, while in long double it stays in "
            "[%+.3e, %+.3e] and%s keeps its sign. LS conserves L exactly up to round-off (MATH.md 1d), so the step size "
            "plays no part: the paper's 'qualitatively wrong' delta = -10 eps run is a round-off effect of double "
            "precision at the separatrix, where L is a few hundred ulps of its terms. delta = 0 is the separatrix itself: "
            "its L is round-off in every precision and its sign is meaningless.\n",
            l10->l0, n89, d10->lmin, d10->lmax, d10->lmax - d10->lmin, 100 * (d10->lmax - d10->lmin) / fabs(l10->l0),
            d10->l_changes ? "; it changes sign" : "; in this run it does not change sign, but the margin is small",
            l10->lmin, l10->lmax, l10->l_changes ? " does not" : "");
    if (!report_wp(f)) {
        fclose(f);
        return 0;
    }
    return close_out(f, "REPORT.md");
}

/* ---- main ---- */

static int setup(void)
{
    model = sok3_scene_find("paper_s4");
    if (!model) {
        fprintf(stderr, "sok3 paper: the scene paper_s4 is not compiled in\n");
        return 0;
    }
    /* The scene's exact values (scenes/paper_s4.toml) in long double; they round to the model's. */
    const long double inertia[3] = {1, 7.0L / 10, 2.0L / 5}, gains[3] = {0, 0, 5},
                      pi0[3] = {0, 2 * cosl(0.3L), 2 * sinl(0.3L)};
    for (int i = 0; i < 3; ++i)
        if ((double)inertia[i] != model->inertia[i] || (double)gains[i] != model->gains[i] ||
            (double)pi0[i] != model->pi0[i]) {
            fprintf(stderr, "sok3 paper: paper_s4 is not the paper's scene\n");
            return 0;
        }
    sok3_elliptic_orbit orbit;
    if (sok3_elliptic_orbit_init(&orbit, inertia, gains, pi0) != SOK3_OK) {
        fprintf(stderr, "sok3 paper: paper_s4: no elliptic orbit about Pi2\n");
        return 0;
    }
    exact = malloc(sizeof *exact * (NFINE + 1));
    ls13 = malloc(sizeof *ls13 * (NFINE + 1));
    pi_fine = malloc(sizeof *pi_fine * (NFINE + 1));
    pi_exact = malloc(sizeof *pi_exact * (NFINE + 1));
    if (!exact || !ls13 || !pi_fine || !pi_exact) {
        fprintf(stderr, "sok3 paper: out of memory\n");
        return 0;
    }
    period6 = orbit.period;
    progress("the exact solution (Jacobi elliptic, m = %.6Lf, period %.6Lf) on t = k 2^-12", orbit.m, orbit.period);
    for (long k = 0; k <= NFINE; ++k) {
        sok3_elliptic_pi(&orbit, (long double)k / (1L << EFINE), exact[k]);
        for (int i = 0; i < 3; ++i) pi_exact[k][i] = (double)exact[k][i];
    }
    progress("the paper's standards: Lewis-Simo at 2^-13 and at 2^-12");
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {model->pi0[0], model->pi0[1], model->pi0[2]};
    memcpy(ls13[0], pi, sizeof pi);
    memcpy(pi_fine[0], pi, sizeof pi);
    std13_bias = 0;
    for (long k = 1; k <= NFINE; ++k) {
        for (int h = 0; h < 2; ++h)
            if (sok3_ls_step(model, &w, ldexp(1.0, -(EFINE + 1)), pi, NULL)) {
                fprintf(stderr, "sok3 paper: Lewis-Simo at 2^-13 failed\n");
                return 0;
            }
        memcpy(ls13[k], pi, sizeof pi);
        const double d = dist_l(pi, exact[k]);
        if (d > std13_bias) std13_bias = d;
        memcpy(pi_fine[k], pi_fine[k - 1], sizeof pi);
        if (sok3_ls_step(model, &w, ldexp(1.0, -EFINE), pi_fine[k], NULL)) {
            fprintf(stderr, "sok3 paper: Lewis-Simo at 2^-12 failed\n");
            return 0;
        }
    }
    progress("LS at 2^-13 (the paper's standard for Figs. 1-2) is %.3e from the exact solution", std13_bias);
    return 1;
}

static int finish(void)
{
    char from[PATHMAX], to[PATHMAX];
    for (int i = 0; i <= nwritten; ++i) {
        const char *name = i < nwritten ? written[i] : "REPORT.md";
        for (int png = 0; png < 2; ++png) {
            char n[64];
            const size_t len = strlen(name);
            if (len + 1 > sizeof n) continue;
            strcpy(n, name);
            if (png) {
                if (i == nwritten || len < 4 || strcmp(name + len - 4, ".csv") != 0 || !strncmp(name, "table", 5))
                    continue;
                strcpy(n + len - 4, ".png");
            }
            join(from, sizeof from, tmpdir, n);
            join(to, sizeof to, outdir, n);
            if (rename(from, to) != 0) {
                fprintf(stderr, "sok3 paper: rename %s -> %s: %s\n", from, to, strerror(errno));
                return 0;
            }
        }
    }
    rmdir(tmpdir);
    tmpdir[0] = '\0';
    return 1;
}

int sok3_paper_main(int argc, char **argv)
{
    const char *out = "out/paper";
    int quick = 0;
    for (int i = 2; i < argc; ++i) {
        if (!strcmp(argv[i], "--help")) {
            fputs(paper_usage, stdout);
            return 0;
        } else if (!strcmp(argv[i], "--quick")) {
            quick = 1;
        } else if (!strcmp(argv[i], "--out")) {
            if (i + 1 >= argc || !argv[i + 1][0]) {
                fprintf(stderr, "sok3 paper: option --out: missing value\n");
                return 2;
            }
            out = argv[++i];
        } else {
            fprintf(stderr, "sok3 paper: %s: unknown argument (see sok3 paper --help)\n", argv[i]);
            return 2;
        }
    }
    if (strlen(out) > PATHMAX - 64) {
        fprintf(stderr, "sok3 paper: --out %s: path too long\n", out);
        return 2;
    }
    strcpy(outdir, out);
    repeats = quick ? 3 : 5;

    char *check[] = {"gnuplot", "-e", "set terminal pngcairo", NULL};
    if (run_program(NULL, check, 1) != 0) {
        fprintf(stderr, "sok3 paper: gnuplot with the pngcairo terminal is required to draw the figures "
                        "(not found on PATH, or it lacks pngcairo); nothing was written\n");
        return 1;
    }
    if (!make_dirs(outdir)) {
        fprintf(stderr, "sok3 paper: --out %s: cannot create the directory: %s\n", outdir, strerror(errno));
        return 1;
    }
    join(tmpdir, sizeof tmpdir, outdir, ".tmp-XXXXXX");
    if (!mkdtemp(tmpdir)) {
        fprintf(stderr, "sok3 paper: --out %s: not writable: %s\n", outdir, strerror(errno));
        tmpdir[0] = '\0';
        return 1;
    }
    progress("writing into %s (via %s)%s", outdir, tmpdir, quick ? ", quick" : "");
    const double t0 = cpu_now();
    int ok = setup() && fig12(quick ? 8 : 12) && fig34() && figwp(quick, quick ? 8 : 12) && table1(quick) && fig6() && sec7() && fig7() && fig89(quick) && plots() && report(quick) && finish();
    free(exact);
    free(ls13);
    free(pi_fine);
    free(pi_exact);
    free(traj89);
    if (!ok) {
        remove_tmpdir();
        fprintf(stderr, "sok3 paper: failed; %s is as it was\n", outdir);
        return 1;
    }
    progress("done in %.1f s CPU: %s/REPORT.md", cpu_now() - t0, outdir);
    return 0;
}
