/* sok3 paper [--out DIR] [--quick]: the experiments of the paper's sections 4, 6 and 7 on the scenes
 * paper_s4 and stabilized_s7. This file: the arguments, the references every experiment shares
 * (setup), and the output transaction.
 *
 * Writes into DIR (default out/paper/):
 *   fig1.csv, fig1.png   CPU time vs dt, Lewis-Simo and Munthe-Kaas (median of repeats)
 *   fig2.csv, fig2.png   error (53) vs CPU time, against the Jacobi-elliptic exact solution
 *                        (MATH.md 2, elliptic.h) and against the paper's "LS at 2^-13"
 *   fig3.csv, fig3.png   relative errors of H and K along the trajectory, LS at dt = 1/8 (+ RK4)
 *   fig4.csv, fig4.png   the same for Munthe-Kaas (+ RK4)
 *   table1.csv           the attitude methods: CPU time and error (69), beside the paper's Table 1
 *   fig5.csv, fig5.png   error (69) vs CPU time of the attitude methods
 *   fig6.csv, fig6.png   the MRP curve over one period of Pi, point B
 *   fig7.csv, fig7.png   section 7: orbits of the stabilized body and the separatrix
 *   fig8/9.csv, .png     orbits near the separatrix in double, long double and binary128;
 *   table89.csv          the sign of L along them
 *   fig_wp.csv, .png     work-precision: error (53) vs CPU time of LS, MK and the exact flow beside
 *                        GSL's odeiv2 rk4, rk4imp (fixed dt) and rk8pd (tolerances) when built with
 *                        GSL (SOK3_HAVE_GSL) and CVODE Adams and BDF when built with SUNDIALS
 *                        (SOK3_HAVE_SUNDIALS); without them only the kit's methods, and REPORT.md
 *                        says so
 *   fig_wp_att.csv, .png the same for (Pi, q): the exact flow with the Magnus methods, LS with AKW,
 *                        rk8pd and CVODE on the 7-dimensional system
 *   table_drift.csv      max |H/H0 - 1|, |K/K0 - 1| over T = 10^5 (--quick 10^3) and the error at T,
 *                        dt = 1/8 (rk8pd and CVODE at tol 1e-12)
 *   REPORT.md            every figure, the table beside the paper's numbers, and where and why
 *                        our results differ (MATH.md errata); its prose is report.md.in
 * Everything is first written into DIR/.tmp-XXXXXX; the files are then renamed into DIR, REPORT.md
 * last, so an interrupted or failed run never leaves a half-written report. Before the first
 * rename every destination is checked (absent, or a regular file, hard-linked aside for the undo),
 * and a rename that fails still puts back the files replaced so far (paper_commit): a failed run
 * leaves DIR as it was, and removes DIR (and the parents) if it created them. gnuplot (pngcairo) is
 * checked before anything runs. Progress lines go to stderr.
 *
 * Exit status: 0 success, 2 usage error, 1 a failure (no gnuplot, unwritable DIR, failed step).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "elliptic.h"
#include "harness.h"
#include "paper.h"
#include "paper_impl.h"
#include "scenes.h"

static const char paper_usage[] =
    "usage: sok3 paper [--out DIR] [--quick]\n"
    "Runs the experiments of the paper's sections 4, 6 and 7 on the scenes paper_s4 and stabilized_s7\n"
    "and writes into DIR (default out/paper/) fig1..fig9 (.csv and .png, drawn by gnuplot's pngcairo\n"
    "terminal), table1.csv, table89.csv, fig_wp (error vs CPU time of the kit and its exact flow beside\n"
    "GSL's odeiv2 rk4, rk4imp and rk8pd and CVODE when built with them), fig_wp_att (the same for\n"
    "(Pi, q)), table_drift.csv (H and K drift and the error over T = 10^5) and\n"
    "REPORT.md (the figures, Table 1 beside the paper's numbers, where and why the results differ, and\n"
    "where each method wins). Progress on stderr.\n"
    "  --out DIR   output directory (created if missing)\n"
    "  --quick     fewer step sizes and repeats (Figs. 1-2 and fig_wp: 2^-3..2^-8, 3 repeats; Table 1:\n"
    "              2^-3, 2^-6, 2^-9; drift over T = 10^3)\n"
    "Exit status: 0 success, 2 usage error, 1 failure (gnuplot missing, DIR not writable, a failed\n"
    "step); on failure nothing is left in DIR but what was there before.\n";

void paper_progress(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("sok3 paper: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

/* ---- files in the temporary directory ---- */

/* dst = a "/" b (truncated if too long; the lengths are checked at start-up). */
void paper_join(char *dst, size_t n, const char *a, const char *b)
{
    if (snprintf(dst, n, "%s/%s", a, b) >= (int)n) dst[n - 1] = '\0';
}

FILE *paper_open_out(paper_ctx *c, const char *name)
{
    char path[PATHMAX];
    paper_join(path, sizeof path, c->tmpdir, name);
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "sok3 paper: %s: %s\n", path, strerror(errno));
        return NULL;
    }
    if (strcmp(name, "REPORT.md") != 0 && c->nwritten < MAXOUT && strlen(name) < sizeof c->written[0])
        strcpy(c->written[c->nwritten++], name);
    return f;
}

int paper_close_out(const paper_ctx *c, FILE *f, const char *name)
{
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        fprintf(stderr, "sok3 paper: %s/%s: write failed\n", c->tmpdir, name);
        return 0;
    }
    return 1;
}

static void remove_tmpdir(paper_ctx *c)
{
    if (!c->tmpdir[0]) return;
    static const char *const extra[] = {"REPORT.md", "plots.gp"};
    char path[PATHMAX];
    for (int i = 0; i < c->nwritten; ++i) {
        const char *w = c->written[i];
        paper_join(path, sizeof path, c->tmpdir, w);
        remove(path);
        if (strlen(w) > 4 && strcmp(w + strlen(w) - 4, ".csv") == 0) {
            char png[64];
            memcpy(png, w, strlen(w) - 4);
            strcpy(png + strlen(w) - 4, ".png");
            paper_join(path, sizeof path, c->tmpdir, png);
            remove(path);
        }
    }
    for (size_t i = 0; i < 2; ++i) {
        paper_join(path, sizeof path, c->tmpdir, extra[i]);
        remove(path);
    }
    rmdir(c->tmpdir);
    c->tmpdir[0] = '\0';
}

int paper_make_dirs(const char *dir, size_t made[], int *nmade)
{
    char p[PATHMAX];
    *nmade = 0;
    if (strlen(dir) >= sizeof p) {
        errno = ENAMETOOLONG;
        return 0;
    }
    strcpy(p, dir);
    for (char *s = p + 1;; ++s) {
        if (*s != '/' && *s != '\0') continue;
        const char end = *s;
        *s = '\0';
        if (mkdir(p, 0777) == 0) {
            if (*nmade < PAPER_MAXDEPTH) made[(*nmade)++] = (size_t)(s - p);
        } else if (errno != EEXIST) {
            return 0;
        }
        if (!end) return 1;
        *s = '/';
    }
}

void paper_remove_made_dirs(const char *dir, const size_t made[], int nmade)
{
    char p[PATHMAX];
    for (int k = nmade - 1; k >= 0; --k) {
        memcpy(p, dir, made[k]);
        p[made[k]] = '\0';
        rmdir(p);
    }
}

/* Runs argv (argv[0] found on PATH) in directory dir (or here), stdout (and stderr if quiet) to
 * /dev/null; returns the exit status, -1 if it could not run. */
int paper_run_program(const char *dir, char *const argv[], int quiet)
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

/* ---- the references of section 4 ---- */

static int setup(paper_ctx *c)
{
    c->scene = sok3_scene_find("paper_s4");
    if (!c->scene) {
        fprintf(stderr, "sok3 paper: the scene paper_s4 is not compiled in\n");
        return 0;
    }
    const sok3_scene *sc = c->scene;
    const sok3_system *sys = sc->system;
    /* The scene's exact values (scenes/paper_s4.toml) in long double; they round to the model's. */
    const long double inertia[3] = {1, 7.0L / 10, 2.0L / 5}, gains[3] = {0, 0, 5},
                      pi0[3] = {0, 2 * cosl(0.3L), 2 * sinl(0.3L)};
    for (int i = 0; i < 3; ++i)
        if ((double)inertia[i] != sys->inertia[i] || (double)gains[i] != sys->gains[i] ||
            (double)pi0[i] != sc->pi0[i]) {
            fprintf(stderr, "sok3 paper: paper_s4 is not the paper's scene\n");
            return 0;
        }
    sok3_elliptic_orbit orbit;
    if (sok3_elliptic_orbit_init(&orbit, inertia, gains, pi0) != SOK3_OK) {
        fprintf(stderr, "sok3 paper: paper_s4: no elliptic orbit about Pi2\n");
        return 0;
    }
    c->exact = malloc(sizeof *c->exact * (NFINE + 1));
    c->ls13 = malloc(sizeof *c->ls13 * (NFINE + 1));
    c->pi_fine = malloc(sizeof *c->pi_fine * (NFINE + 1));
    c->pi_exact = malloc(sizeof *c->pi_exact * (NFINE + 1));
    if (!c->exact || !c->ls13 || !c->pi_fine || !c->pi_exact) {
        fprintf(stderr, "sok3 paper: out of memory\n");
        return 0;
    }
    c->period = orbit.period;
    c->orbit = orbit;
    paper_progress("the exact solution (Jacobi elliptic, m = %.6Lf, period %.6Lf) on t = k 2^-12", orbit.m,
                   orbit.period);
    for (long k = 0; k <= NFINE; ++k) {
        sok3_elliptic_pi(&orbit, (long double)k / (1L << EFINE), c->exact[k]);
        for (int i = 0; i < 3; ++i) c->pi_exact[k][i] = (double)c->exact[k][i];
    }
    paper_progress("the paper's standards: Lewis-Simo at 2^-13 and at 2^-12");
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {sc->pi0[0], sc->pi0[1], sc->pi0[2]};
    memcpy(c->ls13[0], pi, sizeof pi);
    memcpy(c->pi_fine[0], pi, sizeof pi);
    c->std13_bias = 0;
    for (long k = 1; k <= NFINE; ++k) {
        for (int h = 0; h < 2; ++h)
            if (sok3_lewis_simo.step(sys, &w, ldexp(1.0, -(EFINE + 1)), pi, NULL)) {
                fprintf(stderr, "sok3 paper: Lewis-Simo at 2^-13 failed\n");
                return 0;
            }
        memcpy(c->ls13[k], pi, sizeof pi);
        const double d = paper_dist_l(pi, c->exact[k]);
        if (d > c->std13_bias) c->std13_bias = d;
        memcpy(c->pi_fine[k], c->pi_fine[k - 1], sizeof pi);
        if (sok3_lewis_simo.step(sys, &w, ldexp(1.0, -EFINE), c->pi_fine[k], NULL)) {
            fprintf(stderr, "sok3 paper: Lewis-Simo at 2^-12 failed\n");
            return 0;
        }
    }
    paper_progress("LS at 2^-13 (the paper's standard for Figs. 1-2) is %.3e from the exact solution", c->std13_bias);
    return 1;
}

void paper_old_path(char *dst, size_t len, const char *tmpdir, const char *name)
{
    char n[72];
    snprintf(n, sizeof n, ".old-%s", name);
    paper_join(dst, len, tmpdir, n);
}

/* Puts back names[0..done-1], renamed into outdir (had[i]: replacing a file, kept at .old-NAME:
 * HAD_LINK a second link, HAD_MOVED the file itself), drops the other links and moves the other
 * files back. Returns 0 if anything could not be put back. */
enum { HAD_NONE, HAD_LINK, HAD_MOVED };
static int commit_undo(const char *program, const char *tmpdir, const char *outdir, const char (*names)[64], int n,
                       int done, const unsigned char *had)
{
    char to[PATHMAX], old[PATHMAX];
    int ok = 1;
    for (int i = 0; i < n; ++i) {
        paper_join(to, sizeof to, outdir, names[i]);
        paper_old_path(old, sizeof old, tmpdir, names[i]);
        if (i < done && had[i]) {
            if (rename(old, to) != 0) {
                fprintf(stderr, "%s: cannot put back %s: %s\n", program, to, strerror(errno));
                ok = 0;
            }
        } else if (i < done) {
            if (unlink(to) != 0) {
                fprintf(stderr, "%s: cannot remove %s: %s\n", program, to, strerror(errno));
                ok = 0;
            }
        } else if (had[i] == HAD_MOVED) {
            if (rename(old, to) != 0) {
                fprintf(stderr, "%s: cannot put back %s: %s\n", program, to, strerror(errno));
                ok = 0;
            }
        } else if (had[i]) {
            unlink(old);
        }
    }
    return ok;
}

int paper_commit(const char *program, const char *tmpdir, const char *outdir, const char (*names)[64], int n,
                 int (*ren)(const char *from, const char *to), int (*lnk)(const char *from, const char *to))
{
    char from[PATHMAX], to[PATHMAX], old[PATHMAX];
    unsigned char had[2 * MAXOUT + 1];
    if (n < 0 || n > 2 * MAXOUT + 1) return PAPER_COMMIT_UNDONE;
    /* first every destination, before anything is replaced */
    for (int i = 0; i < n; ++i) {
        paper_join(to, sizeof to, outdir, names[i]);
        struct stat st;
        had[i] = 0;
        const char *why = NULL;
        if (lstat(to, &st) == 0) {
            paper_old_path(old, sizeof old, tmpdir, names[i]);
            if (!S_ISREG(st.st_mode))
                why = "exists and is not a regular file";
            else if (lnk(to, old) == 0)
                had[i] = HAD_LINK;
            else if ((errno == EPERM || errno == ENOTSUP || errno == EOPNOTSUPP || errno == EMLINK) && rename(to, old) == 0)
                had[i] = HAD_MOVED; /* a file system without hard links (vfat, some CIFS): the file itself aside */
            else
                why = strerror(errno);
        } else if (errno != ENOENT) {
            why = strerror(errno);
        }
        if (why) {
            fprintf(stderr, "%s: %s: %s; nothing was replaced\n", program, to, why);
            commit_undo(program, tmpdir, outdir, names, n, 0, had);
            return PAPER_COMMIT_UNDONE;
        }
    }
    for (int i = 0; i < n; ++i) {
        paper_join(from, sizeof from, tmpdir, names[i]);
        paper_join(to, sizeof to, outdir, names[i]);
        if (ren(from, to) != 0) {
            fprintf(stderr, "%s: rename %s -> %s: %s\n", program, from, to, strerror(errno));
            return commit_undo(program, tmpdir, outdir, names, n, i, had) ? PAPER_COMMIT_UNDONE : PAPER_COMMIT_BROKEN;
        }
    }
    for (int i = 0; i < n; ++i)
        if (had[i]) {
            paper_old_path(old, sizeof old, tmpdir, names[i]);
            unlink(old);
        }
    return PAPER_COMMIT_OK;
}

/* Moves the written files (and the PNG beside each figure's CSV) into outdir, REPORT.md last. */
static int finish(paper_ctx *c)
{
    char names[2 * MAXOUT + 1][64];
    int n = 0;
    for (int i = 0; i <= c->nwritten; ++i) {
        const char *name = i < c->nwritten ? c->written[i] : "REPORT.md";
        const size_t len = strlen(name);
        if (len + 1 > sizeof names[0]) continue;
        strcpy(names[n++], name);
        if (i < c->nwritten && len >= 4 && strcmp(name + len - 4, ".csv") == 0 && strncmp(name, "table", 5) != 0) {
            strcpy(names[n], name);
            strcpy(names[n++] + len - 4, ".png");
        }
    }
    const int rc = paper_commit("sok3 paper", c->tmpdir, c->outdir, (const char (*)[64])names, n, rename, link);
    c->commit = rc;
    if (rc != PAPER_COMMIT_OK) return 0;
    rmdir(c->tmpdir);
    c->tmpdir[0] = '\0';
    return 1;
}

static int run(paper_ctx *c)
{
    const int emax = c->quick ? 8 : 12;
    return setup(c) && paper_fig12(c, emax) && paper_fig34(c) && paper_figwp(c, emax) && paper_figwp_att(c) && paper_table1(c) &&
           paper_fig6(c) && paper_sec7(c) && paper_fig7(c) && paper_fig89(c) && paper_plots(c) && paper_report(c) &&
           finish(c);
}

static void release(paper_ctx *c)
{
    free(c->exact);
    free(c->ls13);
    free(c->pi_fine);
    free(c->pi_exact);
    free(c->f89.traj);
    free(c);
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
    paper_ctx *c = calloc(1, sizeof *c);
    if (!c) {
        fprintf(stderr, "sok3 paper: out of memory\n");
        return 1;
    }
    strcpy(c->outdir, out);
    c->quick = quick;
    c->repeats = quick ? 3 : 5;

    char *check[] = {"gnuplot", "-e", "set terminal pngcairo", NULL};
    if (paper_run_program(NULL, check, 1) != 0) {
        fprintf(stderr, "sok3 paper: gnuplot with the pngcairo terminal is required to draw the figures "
                        "(not found on PATH, or it lacks pngcairo); nothing was written\n");
        free(c);
        return 1;
    }
    size_t made[PAPER_MAXDEPTH];
    int nmade;
    if (!paper_make_dirs(c->outdir, made, &nmade)) {
        fprintf(stderr, "sok3 paper: --out %s: cannot create the directory: %s\n", c->outdir, strerror(errno));
        paper_remove_made_dirs(c->outdir, made, nmade);
        free(c);
        return 1;
    }
    paper_join(c->tmpdir, sizeof c->tmpdir, c->outdir, ".tmp-XXXXXX");
    if (!mkdtemp(c->tmpdir)) {
        fprintf(stderr, "sok3 paper: --out %s: not writable: %s\n", c->outdir, strerror(errno));
        paper_remove_made_dirs(c->outdir, made, nmade);
        free(c);
        return 1;
    }
    paper_progress("writing into %s (via %s)%s", c->outdir, c->tmpdir, quick ? ", quick" : "");
    const double t0 = sok3_bench_cpu_now();
    const int ok = run(c);
    if (!ok) {
        remove_tmpdir(c);
        if (c->commit == PAPER_COMMIT_BROKEN) {
            fprintf(stderr, "sok3 paper: failed; %s could not be put back as it was (see above)\n", c->outdir);
        } else {
            paper_remove_made_dirs(c->outdir, made, nmade);
            fprintf(stderr, "sok3 paper: failed; %s is as it was\n", c->outdir);
        }
    } else {
        paper_progress("done in %.1f s CPU: %s/REPORT.md", sok3_bench_cpu_now() - t0, c->outdir);
    }
    release(c);
    return ok ? 0 : 1;
}
