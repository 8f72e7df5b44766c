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
#include "sok3/elliptic.h"
#include "sok3/sok3.h"
#include "sok3/stepper.h"

enum { EFINE = 12, NFINE = 30 << EFINE, PATHMAX = 4096, MAXREP = 16 };

static const char paper_usage[] =
    "usage: sok3 paper [--out DIR] [--quick]\n"
    "Runs the experiments of the paper's sections 4 and 6 on the scene paper_s4 and writes into\n"
    "DIR (default out/paper/) fig1..fig5 (.csv and .png, drawn by gnuplot's pngcairo terminal),\n"
    "table1.csv and REPORT.md (the figures, Table 1 beside the paper's numbers, and where and why\n"
    "the results differ). Progress on stderr.\n"
    "  --out DIR   output directory (created if missing)\n"
    "  --quick     fewer step sizes and repeats (Figs. 1-2: 2^-3..2^-8, 3 repeats; Table 1: 2^-3,\n"
    "              2^-6, 2^-9)\n"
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

static char written[16][64];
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
    if (strcmp(name, "REPORT.md") != 0 && nwritten < 16 && strlen(name) < sizeof written[0]) strcpy(written[nwritten++], name);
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

/* ---- Table 1 + Fig. 5: the attitude methods ---- */

enum { NREF = 241, NTAB = 4 };
static const int tab_exps[NTAB] = {3, 6, 9, 12};
static int ntab;
static double std_q[NREF][4], ex_q[NREF][4]; /* the paper's standard; RK4 at 2^-12 on the exact Pi */
static double std_vs_exact;

/* The paper's Table 1 (NAN: not given); rows Heun, AKW, Buss, Hairer. */
static const double paper_cpu[4][NTAB] = {
    {NAN, 0.62, 20.97, 183.07}, {0.17, 1.47, 11.17, 83.86}, {0.42, 2.88, 21.21, 142.37}, {8.10, 31.65, 199.56, 986.47}};
static const double paper_err[4][NTAB] = {{NAN, 0.0026, 4.1345e-5, 7.7044e-7},
                                          {0.0617, 9.6541e-4, 4.8801e-5, 8.6025e-7},
                                          {0.1939, 0.0242, 0.0030, 3.7799e-4},
                                          {0.1198, 0.0123, 0.0015, 1.8883e-4}};
static const char *const paper_rows[4] = {"Heun", "AKW", "Buss", "Hairer"};

static int paper_row(const char *name)
{
    if (!strcmp(name, "mrp_heun")) return 0;
    if (!strcmp(name, "akw_exp") || !strcmp(name, "akw_cayley")) return 1;
    if (!strcmp(name, "buss") || !strcmp(name, "buss_paper")) return 2;
    if (!strcmp(name, "hairer") || !strcmp(name, "hairer_paper")) return 3;
    return -1;
}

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
    static const char *const pngs[] = {"fig1.png", "fig2.png", "fig3.png", "fig4.png", "fig5.png"};
    for (size_t i = 0; i < 5; ++i) {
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
               "Corrected mathematics and errata: `MATH.md` (../shared/design/MATH.md). Every number below is in\n"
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
    int ok = setup() && fig12(quick ? 8 : 12) && fig34() && table1(quick) && plots() && report(quick) && finish();
    free(exact);
    free(ls13);
    free(pi_fine);
    free(pi_exact);
    if (!ok) {
        remove_tmpdir();
        fprintf(stderr, "sok3 paper: failed; %s is as it was\n", outdir);
        return 1;
    }
    progress("done in %.1f s CPU: %s/REPORT.md", cpu_now() - t0, outdir);
    return 0;
}
