/* sok3 paper, run as a program, and the Jacobi-elliptic reference (apps/paper/elliptic.h).
 *
 *   - `sok3 paper --quick --out TMP` (run by tests/proc.h): exit 0; every CSV with its header and
 *     rows, every PNG non-empty with the PNG signature, REPORT.md mentioning every figure, Table 1
 *     and the sections in its title, with every template tag filled; no temporary directory left;
 *     the observed orders within bounds (LS and MK order 2 against the exact solution, the
 *     attitude methods their order in sok3/methods.def: 2, the paper's Buss and Hairer 1, rk4 4);
 *     fig_wp.csv with a row per kit method and dt, the exact flow (error <= 2e-14 on t = k/8) and,
 *     built with SOK3_HAVE_GSL, the GSL peers (rk4 and rk4imp of order 4, rk8pd more accurate at
 *     tighter tolerances), with SOK3_HAVE_SUNDIALS CVODE Adams and BDF; fig_wp_att.csv with the
 *     exact flow and every beyond-the-paper attitude method of sok3/methods.def (of its order),
 *     Lewis-Simo with AKW, and the peers; table_drift.csv: LS, MK, the exact flow and rk4imp keep H
 *     and K to 1e-10 over T = 10^3, GSL's rk4 drifts more than LS, the error at T of the exact flow
 *     below 1e-11 and every row's finite;
 *   - the (Pi, q) figure's reference attitude (attref.c) against the 40-digit sok3ref attitude
 *     (SOK3_ATTITUDE_REFERENCE, the fixture of test_attitude): within 1e-14 on t = k/8;
 *   - usage errors (status 2) and an unwritable DIR (status 1, nothing written);
 *   - the output transaction: a destination that is a directory (REPORT.md) replaces nothing and
 *     DIR's tree is byte for byte as before; a rename failing midway (paper_commit with an
 *     injected failure) puts back what it replaced; a failed run removes the DIR it created;
 *   - sok3_elliptic_pi against `sok3ref scenes/paper_s4.toml --dt 1/8 --t-end 30 --elliptic`
 *     (40 digits): agreement to 1e-17 on t = k/8, k = 0..240, and to 1e-13 at t = 10^4 .. 10^5 (the
 *     drift table's error at T).
 * SOK3_CLI_PATH, SOK3REF_PATH and SOK3_SOURCE_DIR are string literals given at compile time.
 */
#define _XOPEN_SOURCE 700

#include <criterion/criterion.h>

#include "proc.h"
#include "table1.h" /* SOK3_PAPER_* of the paper column */

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "elliptic.h"
#include "paper_impl.h" /* paper_attitude_reference, NOUT */
#include "sok3/sok3.h"
#include "scenes.h"

#ifndef SOK3_CLI_PATH
#error "compile with -DSOK3_CLI_PATH='\"/path/to/sok3\"'"
#endif
#ifndef SOK3REF_PATH
#error "compile with -DSOK3REF_PATH='\"/path/to/sok3ref\"'"
#endif
#ifndef SOK3_ATTITUDE_REFERENCE
#error "compile with -DSOK3_ATTITUDE_REFERENCE='\"/path/to/paper_s4_reference_256.csv\"'"
#endif
#ifndef SOK3_SOURCE_DIR
#error "compile with -DSOK3_SOURCE_DIR='\"/path/to/source\"'"
#endif

TestSuite(paper, .timeout = 300);

enum { PATH_LEN = PROC_PATH_LEN };

#define sok3(...) proc_runl(SOK3_CLI_PATH, __VA_ARGS__)

static void path_in(char *dst, const char *dir, const char *name)
{
    int n = snprintf(dst, PATH_LEN, "%s/%s", dir, name);
    cr_assert(n > 0 && n < PATH_LEN, "path too long: %s/%s", dir, name);
}

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) ++n;
    closedir(d);
    return n;
}

/* A CSV: the header line must be `header`; returns the data lines (malloc'd copy, lines split). */
typedef struct csv {
    char *text;
    char *lines[4096];
    int n;
} csv;

static void csv_read(csv *c, const char *dir, const char *name, const char *header)
{
    char p[PATH_LEN];
    path_in(p, dir, name);
    c->text = read_text(p);
    c->n = 0;
    char *save = NULL, *line = strtok_r(c->text, "\n", &save);
    cr_assert_not_null(line, "%s is empty", name);
    cr_assert_str_eq(line, header, "%s: header", name);
    while ((line = strtok_r(NULL, "\n", &save)) != NULL && c->n < 4096) c->lines[c->n++] = line;
}

/* Field k (0-based) of a CSV line as a number (NAN for an empty field or "nan"). */
static double field(const char *line, int k)
{
    const char *p = line;
    for (int i = 0; i < k; ++i) {
        p = strchr(p, ',');
        cr_assert_not_null(p, "line %s has no field %d", line, k);
        ++p;
    }
    if (*p == ',' || *p == '\0') return NAN;
    return strtod(p, NULL);
}

static int field_is(const char *line, const char *name)
{
    size_t n = strlen(name);
    return strncmp(line, name, n) == 0 && line[n] == ',';
}

Test(paper, quick_run_writes_everything, .init = workdir_make, .fini = workdir_remove)
{
    char out[PATH_LEN];
    workdir_path(out, "paper");
    struct proc_output o = sok3("paper", "--quick", "--out", out, NULL);
    cr_assert_eq(o.status, 0, "sok3 paper --quick: status %d, stderr:\n%s", o.status, o.err);
    cr_assert(strstr(o.err, "ns/step") != NULL, "no progress lines with ns/step on stderr");
    proc_output_free(&o);

    /* exactly the expected files, no temporary directory left */
    static const char *const files[] = {"fig1.csv", "fig1.png", "fig2.csv", "fig2.png", "fig3.csv",   "fig3.png",
                                        "fig4.csv", "fig4.png", "fig5.csv", "fig5.png", "table1.csv", "REPORT.md",
                                        "fig6.csv", "fig6.png", "fig7.csv", "fig7.png", "fig8.csv",   "fig8.png",
                                        "fig9.csv", "fig9.png", "table89.csv", "fig_wp.csv", "fig_wp.png",
                                        "fig_wp_att.csv", "fig_wp_att.png", "table_drift.csv"};
    const int nfiles = (int)(sizeof files / sizeof files[0]);
    cr_assert_eq(count_entries(out), nfiles, "unexpected number of entries in %s", out);
    for (int i = 0; i < nfiles; ++i) {
        char p[PATH_LEN];
        path_in(p, out, files[i]);
        struct stat sb;
        cr_assert_eq(stat(p, &sb), 0, "%s missing", files[i]);
        cr_assert_gt(sb.st_size, 0, "%s empty", files[i]);
        if (strstr(files[i], ".png")) {
            FILE *f = fopen(p, "rb");
            unsigned char sig[8];
            cr_assert_eq(fread(sig, 1, 8, f), 8);
            fclose(f);
            static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
            cr_assert_eq(memcmp(sig, png, 8), 0, "%s is not a PNG", files[i]);
            cr_assert_gt(sb.st_size, 2000, "%s suspiciously small", files[i]);
        }
    }

    /* Figs. 1-2: 2 methods x dt = 2^-3..2^-8 */
    csv c;
    csv_read(&c, out, "fig1.csv", "method,dt_exp,dt,steps,cpu_s,ns_per_step,newton_per_step");
    cr_assert_eq(c.n, 12);
    for (int i = 0; i < c.n; ++i) {
        cr_assert(field_is(c.lines[i], i < 6 ? "lewis_simo" : "munthe_kaas"), "%s", c.lines[i]);
        cr_assert_eq((int)field(c.lines[i], 1), 3 + i % 6);
        cr_assert_gt(field(c.lines[i], 4), 0);
        cr_assert_gt(field(c.lines[i], 5), 0);
    }
    free(c.text);
    csv_read(&c, out, "fig2.csv", "method,dt_exp,dt,cpu_s,err_exact,order_exact,err_ls13,order_ls13");
    cr_assert_eq(c.n, 12);
    for (int i = 0; i < c.n; ++i) {
        const double e = field(c.lines[i], 4), o = field(c.lines[i], 5);
        cr_assert(e > 0 && e < 1, "%s", c.lines[i]);
        if (i % 6 >= 2) cr_assert(o > 1.9 && o < 2.1, "order against the exact solution: %s", c.lines[i]);
        if (i >= 6) { /* MK is the same map as LS (MATH.md 1b) */
            const double ls = field(c.lines[i - 6], 4);
            cr_assert(fabs(e - ls) <= 1e-6 * ls + 1e-13, "MK %g vs LS %g", e, ls);
        }
    }
    free(c.text);

    /* Figs. 3-4: 241 rows; LS and MK conserve H and K to round-off, RK4 does not */
    for (int fig = 0; fig < 2; ++fig) {
        csv_read(&c, out, fig ? "fig4.csv" : "fig3.csv",
                 fig ? "t,H_rel_munthe_kaas,K_rel_munthe_kaas,H_rel_rk4,K_rel_rk4"
                     : "t,H_rel_lewis_simo,K_rel_lewis_simo,H_rel_rk4,K_rel_rk4");
        cr_assert_eq(c.n, 241);
        double hmax = 0, kmax = 0, rk = 0;
        for (int i = 0; i < c.n; ++i) {
            cr_assert_float_eq(field(c.lines[i], 0), i / 8.0, 1e-12);
            hmax = fmax(hmax, fabs(field(c.lines[i], 1)));
            kmax = fmax(kmax, fabs(field(c.lines[i], 2)));
            rk = fmax(rk, fabs(field(c.lines[i], 3)));
        }
        cr_assert_lt(hmax, 1e-12, "fig%d: H drift %g", 3 + fig, hmax);
        cr_assert_lt(kmax, 1e-12, "fig%d: K drift %g", 3 + fig, kmax);
        cr_assert_gt(rk, 1e-9, "fig%d: RK4 H drift %g implausibly small", 3 + fig, rk);
        free(c.text);
    }

    /* Table 1: every attitude method of sok3/methods.def x 3 step sizes; the order per dt / 8 against
       the paper's standard that of the method's order column (rk4's 4: it converges to itself). A
       method beyond the paper (SOK3_PAPER_BEYOND: magnus4, which takes Pi inside the step from the
       exact flow through each given Pi_n) is floored there by the standard's own momentum error (LS
       at 2^-12): its row is written, and its order is test_attitude's, against the 40-digit
       reference. */
    static const struct {
        const char *name;
        int order, beyond;
    } attitude[] = {
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) \
    {#name, order, (paper) == SOK3_PAPER_BEYOND},
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD
    };
    const int nattitude = (int)(sizeof attitude / sizeof attitude[0]);
    csv_read(&c, out, "table1.csv",
             "method,dt_exp,dt,cpu_s,ns_per_step,err_std,order_std,err_exact,order_exact,err_e2e,order_e2e,"
             "paper_row,paper_cpu_s,paper_err,paper_order");
    cr_assert_eq(c.n, 3 * nattitude);
    int checked = 0, beyond = 0;
    for (int k = 0; k < nattitude; ++k) beyond += attitude[k].beyond;
    for (int i = 0; i < c.n; ++i) {
        const double o = field(c.lines[i], 6);
        if (i % 3 == 0) continue;
        for (int k = 0; k < nattitude; ++k)
            if (field_is(c.lines[i], attitude[k].name) && !attitude[k].beyond) {
                cr_assert(o > attitude[k].order - 0.2 && o < attitude[k].order + 0.3, "order %d expected: %s",
                          attitude[k].order, c.lines[i]);
                ++checked;
            }
    }
    cr_assert_eq(checked, 2 * (nattitude - beyond));
    free(c.text);
    csv_read(&c, out, "fig5.csv",
             "method,dt_exp,dt,cpu_s,ns_per_step,err_std,order_std,err_exact,order_exact,err_e2e,order_e2e");
    cr_assert_eq(c.n, 3 * nattitude);
    free(c.text);

    /* Fig. 6: point B (the last row, t = T) within 0.002 of the paper's s, phi within 0.002 of 4.944 */
    csv_read(&c, out, "fig6.csv", "t,s1,s2,s3,phi");
    cr_assert_eq(c.n, 1025, "fig6.csv: %d rows", c.n);
    {
        const char *b = c.lines[c.n - 1];
        const double s[3] = {field(b, 1), field(b, 2), field(b, 3)}, paper[3] = {0, -0.085, -0.337};
        const double d = sqrt((s[0] - paper[0]) * (s[0] - paper[0]) + (s[1] - paper[1]) * (s[1] - paper[1]) +
                              (s[2] - paper[2]) * (s[2] - paper[2]));
        cr_assert_lt(d, 0.002, "point B %s is %g from the paper's", b, d);
        const double phi = field(b, 4);
        cr_assert_lt(fabs(phi - 4.944), 0.002, "phi %g", phi);
        cr_assert_lt(fabs(phi - 4 * atan2(1, sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]))), 1e-8);
    }
    free(c.text);

    /* Fig. 7: L = I1/2 (a2 Pi3^2 - eb3 a3 Pi2^2) conserved along every orbit (relative to its scale) */
    const sok3_scene *s7 = sok3_scene_find("stabilized_s7");
    cr_assert_not_null(s7);
    const double *in = s7->system->inertia, *g = s7->system->gains;
    const double a[3] = {1 / in[2] - 1 / in[1], 1 / in[0] - 1 / in[2], 1 / in[1] - 1 / in[0]}, eb3 = 1 - g[2];
    {
        char p7[PATH_LEN];
        path_in(p7, out, "fig7.csv");
        char *text = read_text(p7);
        char *save = NULL, *line = strtok_r(text, "\n", &save);
        cr_assert_str_eq(line, "meridian,n,t,pi1,pi2,pi3");
        const double scale = in[0] / 2 * (fabs(a[1]) + fabs(eb3 * a[2])) * 4;
        double l0 = 0, worst = 0;
        int orbits = 0, rows = 0;
        while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
            if (field(line, 0) < 0) continue; /* the separatrix */
            const double p2 = field(line, 4), p3 = field(line, 5), l = in[0] / 2 * (a[1] * p3 * p3 - eb3 * a[2] * p2 * p2);
            if (field(line, 2) == 0) l0 = l, ++orbits;
            /* the CSV has 10 digits: the test bound allows for that rounding, the report gives the drift */
            worst = fmax(worst, fabs(l - l0) / scale);
            ++rows;
        }
        free(text);
        cr_assert_eq(orbits, 40);
        cr_assert_eq(rows, 40 * 501);
        cr_assert_lt(worst, 1e-9, "L drift (from the 10-digit CSV) %g", worst);
    }
    /* alpha_s and the L drift as reported, against the closed form recomputed here */
    {
        char rp[PATH_LEN];
        path_in(rp, out, "REPORT.md");
        char *rep = read_text(rp);
        const char *k = strstr(rep, "| alpha_s = arctan sqrt(eb3 a3 / a2) | ");
        cr_assert_not_null(k);
        const double alpha = strtod(k + strlen("| alpha_s = arctan sqrt(eb3 a3 / a2) | "), NULL);
        cr_assert_lt(fabs(alpha - atan(sqrt(eb3 * a[2] / a[1]))), 1e-15, "alpha_s %.17g", alpha);
        const char *num = strstr(k, "| ") + 2;
        num = strstr(num, "| ") + 2;
        const double bis = strtod(num, NULL);
        cr_assert_lt(fabs(bis - alpha), 1e-12, "alpha_s by bisection %.17g", bis);
        const char *dr = strstr(rep, "Max relative drift along the 40 orbits: L ");
        cr_assert_not_null(dr);
        const double drift = strtod(dr + strlen("Max relative drift along the 40 orbits: L "), NULL);
        cr_assert(drift >= 0 && drift < 1e-12, "L drift %g", drift);
        free(rep);
    }

    /* Figs. 8-9: the higher-precision runs keep the sign of L(0) (delta != 0; delta = 0 is the separatrix) */
    csv_read(&c, out, "table89.csv",
             "precision,delta_eps,L0,L_min,L_max,L_end,L_sign_changes,pi3_sign_changes,pi2_sign_changes,keeps_sign");
    cr_assert(c.n == 6 || c.n == 9, "%d rows", c.n);
    int high = 0;
    for (int i = 0; i < c.n; ++i) {
        if (field_is(c.lines[i], "double") || field(c.lines[i], 1) == 0) continue;
        const double l0 = field(c.lines[i], 2), lmin = field(c.lines[i], 3), lmax = field(c.lines[i], 4);
        cr_assert_gt(l0, 0, "delta < 0 gives L > 0: %s", c.lines[i]);
        cr_assert(lmin > 0 && lmax > 0 && field(c.lines[i], 6) == 0 && field(c.lines[i], 9) == 1, "%s", c.lines[i]);
        cr_assert_eq(field(c.lines[i], 8), 0, "an orbit about Pi2 keeps the sign of Pi2: %s", c.lines[i]);
        ++high;
    }
    cr_assert_eq(high, c.n == 9 ? 4 : 2);
    free(c.text);

    /* Speed against error: every kit method at dt = 2^-3..2^-8, the exact flow at 2^-3 and, built with
       GSL and SUNDIALS, the odeiv2 and CVODE peers (5 tolerances with --quick) */
    enum { NWP = 8 };
    static const char *const wp_methods[NWP] = {"lewis_simo", "munthe_kaas", "exact_flow", "gsl_rk4",
                                                "gsl_rk4imp", "gsl_rk8pd", "cvode_adams", "cvode_bdf"};
#ifdef SOK3_HAVE_GSL
    const int have_gsl = 1;
#else
    const int have_gsl = 0;
#endif
#ifdef SOK3_HAVE_SUNDIALS
    const int have_cvode = 1;
#else
    const int have_cvode = 0;
#endif
    const int wp_present[NWP] = {1, 1, 1, have_gsl, have_gsl, have_gsl, have_cvode, have_cvode};
    csv_read(&c, out, "fig_wp.csv", "method,dt_exp,tol,steps,cpu_s,err_exact,rhs_evals");
    {
        int rows[NWP] = {0};
        double prev_err = NAN;
        for (int i = 0; i < c.n; ++i) {
            int k = -1;
            for (int m = 0; m < NWP; ++m)
                if (field_is(c.lines[i], wp_methods[m])) k = m;
            cr_assert(k >= 0 && wp_present[k], "fig_wp.csv: unexpected row %s", c.lines[i]);
            const double cpu = field(c.lines[i], 4), e = field(c.lines[i], 5);
            cr_assert(cpu > 0 && isfinite(cpu) && e > 0 && e < 1, "%s", c.lines[i]);
            if (k < 2 || k == 3 || k == 4) cr_assert_eq((int)field(c.lines[i], 1), 3 + rows[k], "%s", c.lines[i]);
            if (k == 2) {
                cr_assert_eq((int)field(c.lines[i], 1), 3, "%s", c.lines[i]);
                cr_assert_eq(field(c.lines[i], 3), 240, "%s", c.lines[i]);
                cr_assert_leq(e, 2e-14, "the exact flow's error on t = k/8: %s", c.lines[i]);
            }
            /* the fourth-order GSL steppers: the error falls by 16 per halving of dt */
            if ((k == 3 || k == 4) && rows[k] > 0) {
                const double o = log2(prev_err / e);
                cr_assert(o > 3.5 && o < 4.5, "order 4 expected: %s (order %g)", c.lines[i], o);
            }
            /* rk8pd: at least the 240 steps of the output grid; a tighter tolerance, no larger error */
            if (k == 5) cr_assert_geq(field(c.lines[i], 3), 240, "%s", c.lines[i]);
            if (k == 5 && rows[k] > 0) cr_assert_leq(e, prev_err, "rk8pd: a tighter tolerance, a larger error: %s", c.lines[i]);
            /* CVODE: steps and rhs evaluations counted, the error falling with the tolerance */
            if (k >= 6) {
                cr_assert(field(c.lines[i], 3) > 0 && field(c.lines[i], 6) >= field(c.lines[i], 3), "%s", c.lines[i]);
                if (rows[k] > 0) cr_assert_lt(e, prev_err, "%s: a tighter tolerance, no smaller error: %s", wp_methods[k], c.lines[i]);
            }
            prev_err = e;
            ++rows[k];
        }
        cr_assert_eq(rows[0], 6);
        cr_assert_eq(rows[1], 6);
        cr_assert_eq(rows[2], 1);
        for (int m = 3; m < NWP; ++m) cr_assert_eq(rows[m], wp_present[m] ? (m < 5 ? 6 : 5) : 0, "%s rows", wp_methods[m]);
    }
    free(c.text);
    /* (Pi, q) on t = k T/20: the exact flow with every beyond-the-paper attitude method at dt =
       T/(20 k), k = 1, 2, 3, 4, 6, 8, 12, 16, 24, 32 steps per output (its order between the two
       coarsest), stepped and with the monodromy (the same errors to round-off, one period of
       steps), Lewis-Simo with AKW at T/20, T/80, T/320, the peers */
    csv_read(&c, out, "fig_wp_att.csv", "method,dt,tol,steps,rhs_evals,cpu_s,err_pi,err_q,err");
    {
        int exact_rows = 0, mono_rows = 0, kit_rows = 0, peer_rows[3] = {0};
        for (int k = 0; k < nattitude; ++k) {
            if (!attitude[k].beyond) continue;
            char name[64], mono[80];
            snprintf(name, sizeof name, "exact_flow+%s", attitude[k].name);
            snprintf(mono, sizeof mono, "%s+monodromy", name);
            static const int per[] = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32};
            enum { NPER = sizeof per / sizeof per[0] };
            double prev = NAN, prev_dt = NAN, stepped[NPER] = {0};
            int j = 0;
            for (int i = 0; i < c.n; ++i) {
                if (!field_is(c.lines[i], name)) continue;
                const double e = field(c.lines[i], 8), ep = field(c.lines[i], 6), dt = field(c.lines[i], 1);
                cr_assert_lt(j, NPER, "%s", c.lines[i]);
                cr_assert(e > 0 && e < 1 && field(c.lines[i], 5) > 0 && dt > 0.12 / per[j] && dt < 0.13 / per[j], "%s",
                          c.lines[i]);
                cr_assert_leq(ep, 5e-14, "the exact flow's Pi: %s", c.lines[i]);
                if (j == 1) {
                    const double o = log2(prev / e);
                    cr_assert_eq(prev_dt, 2 * dt, "%s", c.lines[i]);
                    cr_assert(o > attitude[k].order - 0.3 && o < attitude[k].order + 0.5, "order %d expected: %s (%g)",
                              attitude[k].order, c.lines[i], o);
                }
                stepped[j++] = e;
                prev = e;
                prev_dt = dt;
                ++exact_rows;
            }
            j = 0;
            for (int i = 0; i < c.n; ++i) {
                if (!field_is(c.lines[i], mono)) continue;
                const double e = field(c.lines[i], 8);
                cr_assert_lt(j, NPER, "%s", c.lines[i]);
                cr_assert_eq((long)field(c.lines[i], 3), 20L * per[j], "one period of steps: %s", c.lines[i]);
                cr_assert_leq(fabs(e - stepped[j]), 1e-13 + 1e-6 * stepped[j], "monodromy against stepping: %s (%g)",
                              c.lines[i], stepped[j]);
                ++j;
                ++mono_rows;
            }
        }
        for (int i = 0; i < c.n; ++i) {
            const double e = field(c.lines[i], 8);
            cr_assert(isfinite(e) && e > 0 && isfinite(field(c.lines[i], 5)), "%s", c.lines[i]);
            if (field_is(c.lines[i], "lewis_simo+akw_exp")) ++kit_rows;
            for (int m = 0; m < 3; ++m)
                if (field_is(c.lines[i], wp_methods[5 + m])) ++peer_rows[m];
        }
        int beyond_n = 0;
        for (int k = 0; k < nattitude; ++k) beyond_n += attitude[k].beyond;
        cr_assert_eq(exact_rows, 10 * beyond_n);
        cr_assert_eq(mono_rows, 10 * beyond_n);
        cr_assert_eq(kit_rows, 3);
        cr_assert_eq(peer_rows[0], have_gsl ? 5 : 0);
        cr_assert_eq(peer_rows[1], have_cvode ? 5 : 0);
        cr_assert_eq(peer_rows[2], have_cvode ? 5 : 0);
        cr_assert_eq(c.n, exact_rows + mono_rows + kit_rows + peer_rows[0] + peer_rows[1] + peer_rows[2]);
    }
    free(c.text);
    /* the drift over T = 10^3 at dt = 1/8: LS, MK, the exact flow and rk4imp keep H and K; GSL's rk4
       does not; the error at T of every row finite, the exact flow's below 1e-11 */
    csv_read(&c, out, "table_drift.csv", "method,dt,tol,t_end,steps,cpu_s,max_dH_rel,max_dK_rel,err_T");
    {
        int nd = 0;
        for (int m = 0; m < NWP; ++m) nd += wp_present[m];
        cr_assert_eq(c.n, nd);
        double dh[NWP], dk[NWP];
        for (int i = 0, m = 0; i < c.n; ++i, ++m) {
            while (!wp_present[m]) ++m;
            cr_assert(field_is(c.lines[i], wp_methods[m]), "table_drift.csv row %d: %s", i, c.lines[i]);
            cr_assert_eq(field(c.lines[i], 3), 1000);
            dh[m] = field(c.lines[i], 6);
            dk[m] = field(c.lines[i], 7);
            const double et = field(c.lines[i], 8);
            cr_assert(dh[m] >= 0 && dk[m] >= 0 && isfinite(dh[m]) && isfinite(dk[m]), "%s", c.lines[i]);
            cr_assert(et >= 0 && isfinite(et), "err_T: %s", c.lines[i]);
            if (m == 2) cr_assert_lt(et, 1e-11, "the exact flow's error at T: %s", c.lines[i]);
            if (m >= 5) cr_assert_eq(field(c.lines[i], 2), 1e-12, "tolerance of the long run: %s", c.lines[i]);
        }
        cr_assert_eq(field(c.lines[0], 4), 8000);
        for (int i = 0; i < 3; ++i) {
            cr_assert_lt(dh[i], 1e-10, "%s: |dH| %g", wp_methods[i], dh[i]);
            cr_assert_lt(dk[i], 1e-10, "%s: |dK| %g", wp_methods[i], dk[i]);
        }
        cr_assert_lt(fmax(dh[2], dk[2]), 1e-14, "the exact flow's drift %g, %g", dh[2], dk[2]);
        if (have_gsl) {
            cr_assert_lt(dh[4], 1e-10, "rk4imp: |dH| %g", dh[4]);
            cr_assert_lt(dk[4], 1e-10, "rk4imp: |dK| %g", dk[4]);
            cr_assert_gt(dh[3], dh[0], "GSL rk4's H drift %g not larger than LS's %g", dh[3], dh[0]);
            cr_assert_gt(dk[3], dk[0], "GSL rk4's K drift %g not larger than LS's %g", dk[3], dk[0]);
            cr_assert_gt(dh[3], 1e-10, "GSL rk4's H drift %g implausibly small", dh[3]);
        }
    }
    free(c.text);

    /* REPORT.md shows every figure and the table */
    char p[PATH_LEN];
    path_in(p, out, "REPORT.md");
    char *rep = read_text(p);
    static const char *const needles[] = {"![Fig. 1](fig1.png)", "![Fig. 2](fig2.png)", "![Fig. 3](fig3.png)",
                                          "![Fig. 4](fig4.png)", "![Fig. 5](fig5.png)", "## Table 1",
                                          "MATH.md",             "Where we differ",     "0.0617",
                                          "![Fig. 6](fig6.png)", "![Fig. 7](fig7.png)", "![Fig. 8](fig8.png)",
                                          "![Fig. 9](fig9.png)", "## Section 7",
                                          "![Fig. WP](fig_wp.png)", "Where each method wins",
                                          "reproducing the paper's sections 4, 6 and 7",
                                          "![Fig. WP att](fig_wp_att.png)", "exact_flow+",
#ifdef SOK3_HAVE_SUNDIALS
                                          "cvode_adams", "cvode_bdf",
#else
                                          "CVODE was not measured",
#endif
#ifdef SOK3_HAVE_GSL
                                          "gsl_rk4imp", "gsl_rk8pd"
#else
                                          "the peers (GSL's rk4, rk4imp and rk8pd) were not measured"
#endif
    };
    for (size_t k = 0; k < sizeof needles / sizeof needles[0]; ++k)
        cr_assert(strstr(rep, needles[k]) != NULL, "REPORT.md does not mention %s", needles[k]);
    cr_assert_null(strstr(rep, "{{"), "REPORT.md has an unfilled template tag: %.80s", strstr(rep, "{{"));
    free(rep);
}

Test(paper, usage_errors, .init = workdir_make, .fini = workdir_remove)
{
    struct proc_output o = sok3("paper", "--bogus", NULL);
    cr_assert_eq(o.status, 2);
    proc_output_free(&o);
    o = sok3("paper", "--out", NULL);
    cr_assert_eq(o.status, 2);
    proc_output_free(&o);
    o = sok3("paper", "--help", NULL);
    cr_assert_eq(o.status, 0);
    cr_assert(strstr(o.out, "usage: sok3 paper") != NULL);
    proc_output_free(&o);
}

/* An output folder that cannot be created: its parent is a regular file (root ignores permission
 * bits, so a read-only folder would not fail in CI). Exit status 1, a message, nothing written. */
Test(paper, an_output_folder_that_cannot_be_created_is_an_error, .init = workdir_make, .fini = workdir_remove)
{
    char blocker[PATH_LEN], out[PATH_LEN];
    workdir_path(blocker, "blocker");
    FILE *f = fopen(blocker, "w");
    cr_assert_not_null(f);
    fclose(f);
    path_in(out, blocker, "paper");
    struct proc_output o = sok3("paper", "--quick", "--out", out, NULL);
    cr_assert_eq(o.status, 1);
    cr_assert(strlen(o.err) > 0, "no message on stderr");
    proc_output_free(&o);
    struct stat st;
    cr_assert(stat(blocker, &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 0, "the blocking file was touched");
}

Test(paper, elliptic_matches_sok3ref, .init = workdir_make, .fini = workdir_remove)
{
    struct proc_output o = proc_runl(SOK3REF_PATH, SOK3_SOURCE_DIR "/scenes/paper_s4.toml", "--dt", "1/8", "--t-end",
                                     "30", "--elliptic", NULL);
    cr_assert_eq(o.status, 0, "sok3ref --elliptic: status %d, stderr:\n%s", o.status, o.err);
    const long double inertia[3] = {1, 7.0L / 10, 2.0L / 5}, gains[3] = {0, 0, 5},
                      pi0[3] = {0, 2 * cosl(0.3L), 2 * sinl(0.3L)};
    sok3_elliptic_orbit orbit;
    cr_assert_eq(sok3_elliptic_orbit_init(&orbit, inertia, gains, pi0), 0);
    FILE *f = fmemopen(o.out, strlen(o.out), "r");
    cr_assert_not_null(f);
    char line[1024];
    cr_assert_not_null(fgets(line, sizeof line, f));
    cr_assert_str_eq(line, "t,pi1,pi2,pi3\n");
    int n = 0;
    long double worst = 0;
    while (fgets(line, sizeof line, f)) {
        long double t, p[3], q[3];
        cr_assert_eq(sscanf(line, "%Lf,%Lf,%Lf,%Lf", &t, &p[0], &p[1], &p[2]), 4, "%s", line);
        cr_assert(fabsl(t - n / 8.0L) < 1e-15L);
        sok3_elliptic_pi(&orbit, n / 8.0L, q);
        for (int i = 0; i < 3; ++i) worst = fmaxl(worst, fabsl(p[i] - q[i]));
        ++n;
    }
    fclose(f);
    proc_output_free(&o);
    cr_assert_eq(n, 241);
    cr_assert_lt((double)worst, 1e-17, "elliptic vs sok3ref: %Lg", worst);
    /* at large t (the drift table's error at T): the phase lambda t in long double */
    o = proc_runl(SOK3REF_PATH, SOK3_SOURCE_DIR "/scenes/paper_s4.toml", "--dt", "10000", "--t-end", "100000",
                  "--elliptic", NULL);
    cr_assert_eq(o.status, 0, "sok3ref --elliptic (t = 10^5): status %d, stderr:\n%s", o.status, o.err);
    f = fmemopen(o.out, strlen(o.out), "r");
    cr_assert_not_null(f);
    cr_assert_not_null(fgets(line, sizeof line, f));
    n = 0;
    worst = 0;
    while (fgets(line, sizeof line, f)) {
        long double t, p[3], q[3];
        cr_assert_eq(sscanf(line, "%Lf,%Lf,%Lf,%Lf", &t, &p[0], &p[1], &p[2]), 4, "%s", line);
        sok3_elliptic_pi(&orbit, t, q);
        for (int i = 0; i < 3; ++i) worst = fmaxl(worst, fabsl(p[i] - q[i]));
        ++n;
    }
    fclose(f);
    proc_output_free(&o);
    cr_assert_eq(n, 11);
    cr_assert_lt((double)worst, 1e-13, "elliptic vs sok3ref up to t = 10^5: %Lg", worst);
    /* the period: Pi returns to Pi0 */
    long double q[3];
    sok3_elliptic_pi(&orbit, orbit.period, q);
    for (int i = 0; i < 3; ++i) cr_assert_lt((double)fabsl(q[i] - pi0[i]), 1e-16);
}

Test(paper, jacobi_identities)
{
    /* sn^2 + cn^2 = 1, dn^2 + m sn^2 = 1, also for m < 0 (imaginary-modulus transformation) and the
     * limits m = 0 (sin, cos) */
    static const long double ms[] = {0, 0.1L, 0.5L, 0.9L, 0.999L, -0.5L, -3};
    for (size_t k = 0; k < sizeof ms / sizeof ms[0]; ++k)
        for (long double u = -7; u < 7; u += 0.37L) {
            long double s, c, d;
            cr_assert_eq(sok3_jacobi_sncndn(u, ms[k], &s, &c, &d), 0);
            cr_assert_lt((double)fabsl(s * s + c * c - 1), 1e-17);
            cr_assert_lt((double)fabsl(d * d + ms[k] * s * s - 1), 1e-17);
            if (ms[k] == 0) cr_assert_lt((double)fabsl(s - sinl(u)), 1e-18);
        }
    long double s, c, d;
    cr_assert_neq(sok3_jacobi_sncndn(1, 1, &s, &c, &d), 0);
}

/* The reference attitude of the (Pi, q) figure (attref.c: RK4 in long double at 2^-14 on the exact
 * Pi) against the 40-digit sok3ref attitude on t = k/256 (the rows k/8 of it). */
Test(paper, attitude_reference_matches_sok3ref)
{
    static long double q[NOUT + 1][4], pi[NOUT + 1][3];
    cr_assert_eq(paper_attitude_reference(q, pi, NOUT, 0.125), 1);
    FILE *f = fopen(SOK3_ATTITUDE_REFERENCE, "r");
    cr_assert_not_null(f, "%s missing (ctest runs the fixture reference_for_test_attitude)", SOK3_ATTITUDE_REFERENCE);
    char line[1024];
    cr_assert_not_null(fgets(line, sizeof line, f));
    cr_assert_eq(strncmp(line, "t,pi1,pi2,pi3,q1,q2,q3,q4", 25), 0, "%s", line);
    long k = 0;
    int n = 0;
    long double worst = 0;
    while (fgets(line, sizeof line, f)) {
        long double v[8];
        cr_assert_eq(sscanf(line, "%Lf,%Lf,%Lf,%Lf,%Lf,%Lf,%Lf,%Lf", v, v + 1, v + 2, v + 3, v + 4, v + 5, v + 6, v + 7),
                     8, "%s", line);
        cr_assert_lt(fabsl(v[0] - k / 256.0L), 1e-15L, "%s", line);
        if (k % 32 == 0) {
            long double dm = 0, dp = 0;
            for (int i = 0; i < 4; ++i) {
                dm += (q[k / 32][i] - v[4 + i]) * (q[k / 32][i] - v[4 + i]);
                dp += (q[k / 32][i] + v[4 + i]) * (q[k / 32][i] + v[4 + i]);
            }
            worst = fmaxl(worst, sqrtl(fminl(dm, dp)));
            ++n;
        }
        ++k;
    }
    fclose(f);
    cr_assert_eq(n, NOUT + 1);
    cr_log_info("the reference attitude is %.3Lg from sok3ref's", worst);
    cr_assert_leq((double)worst, 1e-14, "the reference attitude is %Lg from sok3ref's", worst);
}

/* With stderr closed (`2>&-`) the progress lines once landed in fig6.csv and fig7.csv, which
 * took descriptor 2 (issue 13, item 4): every command opens /dev/null on a closed 0-2 first. */
Test(paper, a_closed_stderr_leaves_the_csv_files_clean, .init = workdir_make, .fini = workdir_remove)
{
    char out[PATH_LEN];
    workdir_path(out, "paper");
    proc_stderr_closed = 1;
    struct proc_output o = sok3("paper", "--quick", "--out", out, NULL);
    proc_stderr_closed = 0;
    cr_assert_eq(o.status, 0, "sok3 paper --quick with stderr closed: status %d", o.status);
    proc_output_free(&o);
    static const char *const csvs[][2] = {{"fig6.csv", "t,s1,s2,s3,phi\n"}, {"fig7.csv", "meridian,n,t,pi1,pi2,pi3\n"}};
    for (size_t i = 0; i < sizeof csvs / sizeof csvs[0]; ++i) {
        char p[2 * PATH_LEN];
        snprintf(p, sizeof p, "%s/%s", out, csvs[i][0]);
        char *t = read_text(p);
        cr_expect(strncmp(t, csvs[i][1], strlen(csvs[i][1])) == 0, "%s starts with: %.40s", csvs[i][0], t);
        cr_expect_null(strstr(t, "sok3 paper"), "%s holds a progress line", csvs[i][0]);
        free(t);
    }
}

/* ---- the output transaction (issue 13, item 4): all files or none, DIR as it was ---- */

/* DIR's tree as text, byte for byte: each entry in name order, a directory as "name/" followed by
 * its own tree, a file as "name" and its bytes (malloc'd). */
static char *tree_text(const char *dir)
{
    struct dirent **e;
    const int n = scandir(dir, &e, NULL, alphasort);
    cr_assert_geq(n, 0, "cannot list %s", dir);
    size_t len = 0, cap = 1024;
    char *t = malloc(cap);
    cr_assert_not_null(t);
    t[0] = '\0';
    for (int i = 0; i < n; ++i) {
        const char *name = e[i]->d_name;
        if (strcmp(name, ".") && strcmp(name, "..")) {
            char p[PATH_LEN];
            path_in(p, dir, name);
            struct stat st;
            cr_assert_eq(lstat(p, &st), 0);
            char *body = S_ISDIR(st.st_mode) ? tree_text(p) : S_ISREG(st.st_mode) ? read_text(p) : strdup("?");
            const size_t need = len + strlen(name) + strlen(body) + 8;
            if (need > cap) {
                cap = 2 * need;
                t = realloc(t, cap);
                cr_assert_not_null(t);
            }
            len += (size_t)sprintf(t + len, "%s%s\n%s\n", name, S_ISDIR(st.st_mode) ? "/" : "", body);
            free(body);
        }
        free(e[i]);
    }
    free(e);
    return t;
}

static void write_in(const char *dir, const char *name, const char *text)
{
    char p[PATH_LEN];
    path_in(p, dir, name);
    write_text(p, text);
}

/* The last line of a text (without its newline), in a static buffer. */
static const char *last_line(const char *t)
{
    static char buf[1024];
    size_t n = strlen(t);
    while (n > 0 && t[n - 1] == '\n') --n;
    size_t b = n;
    while (b > 0 && t[b - 1] != '\n') --b;
    snprintf(buf, sizeof buf, "%.*s", (int)(n - b), t + b);
    return buf;
}

/* The reproducer: a directory named REPORT.md in DIR. Once the other files were renamed over the
 * old ones before the rename of REPORT.md failed, and the message said DIR was as it was. Now
 * every destination is checked first: one line names it, nothing is replaced, and DIR's tree is
 * byte for byte what it was. */
Test(paper, a_destination_that_is_not_a_file_replaces_nothing, .init = workdir_make, .fini = workdir_remove)
{
    char out[PATH_LEN], sub[PATH_LEN];
    workdir_path(out, "paper");
    cr_assert_eq(mkdir(out, 0777), 0);
    path_in(sub, out, "REPORT.md");
    cr_assert_eq(mkdir(sub, 0777), 0);
    write_in(sub, "keep", "inside the directory\n");
    write_in(out, "fig1.csv", "an old fig1\n");
    write_in(out, "fig2.png", "an old fig2\n");
    write_in(out, "notes.txt", "not ours\n");
    char *before = tree_text(out);
    struct proc_output o = sok3("paper", "--quick", "--out", out, NULL);
    cr_expect_eq(o.status, 1, "status %d", o.status);
    char line[2 * PATH_LEN];
    snprintf(line, sizeof line, "sok3 paper: %s: exists and is not a regular file; nothing was replaced\n", sub);
    cr_expect(strstr(o.err, line) != NULL, "no line \"%s\" in stderr:\n%s", line, o.err);
    snprintf(line, sizeof line, "sok3 paper: failed; %s is as it was", out);
    cr_expect_str_eq(last_line(o.err), line);
    proc_output_free(&o);
    char *after = tree_text(out);
    cr_expect_str_eq(after, before, "DIR changed");
    free(before);
    free(after);
}

/* A rename that fails midway (injected: the 3rd) puts back every file replaced so far and removes
 * every file added: outdir byte for byte as before, no hard link left in tmpdir. Without the
 * failure all files move. The same where the file system has no hard links (link fails with
 * EPERM, as on vfat: the earlier files are moved aside instead, and back). */
static int renames_left;
static int link_refused(const char *from, const char *to)
{
    (void)from, (void)to;
    errno = EPERM;
    return -1;
}
static int rename_failing(const char *from, const char *to)
{
    if (--renames_left == 0) {
        errno = EIO;
        return -1;
    }
    return rename(from, to);
}

Test(paper, a_rename_that_fails_midway_puts_back_what_it_replaced, .init = workdir_make, .fini = workdir_remove)
{
    char tmp[PATH_LEN], out[PATH_LEN];
    workdir_path(tmp, "tmp");
    workdir_path(out, "out");
    static const char names[5][64] = {"fig1.csv", "fig1.png", "fig2.csv", "fig2.png", "REPORT.md"};
    for (int run = 0; run < 4; ++run) {
        const int attempt = run % 2, nolink = run / 2;
        if (run == 2) workdir_path(out, "out_nolink");
        cr_assert_eq(mkdir(tmp, 0777), 0);
        if (attempt == 0) cr_assert_eq(mkdir(out, 0777), 0);
        for (int i = 0; i < 5; ++i) write_in(tmp, names[i], names[i]); /* the new files */
        if (attempt == 0) {
            write_in(out, "fig1.csv", "old fig1.csv\n"); /* replaced before the failure */
            write_in(out, "fig2.csv", "old fig2.csv\n"); /* reached after it */
            write_in(out, "other", "not ours\n");
        }
        char *before = tree_text(out);
        renames_left = attempt == 0 ? 3 : 0;
        const int rc = paper_commit("sok3 paper", tmp, out, names, 5, rename_failing, nolink ? link_refused : link);
        char *after = tree_text(out);
        if (attempt == 0) {
            cr_expect_eq(rc, PAPER_COMMIT_UNDONE);
            cr_expect_str_eq(after, before, "outdir changed by a failed commit");
        } else {
            cr_expect_eq(rc, PAPER_COMMIT_OK);
            for (int i = 0; i < 5; ++i) {
                char p[PATH_LEN];
                path_in(p, out, names[i]);
                char *t = read_text(p);
                cr_expect_str_eq(t, names[i], "%s is not the new file", names[i]);
                free(t);
            }
        }
        DIR *d = opendir(tmp);
        cr_assert_not_null(d);
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            cr_expect(strncmp(e->d_name, ".old-", 5) != 0, "%s left in tmpdir", e->d_name);
            if (e->d_name[0] != '.') {
                char p[PATH_LEN];
                path_in(p, tmp, e->d_name);
                remove(p);
            }
        }
        closedir(d);
        cr_assert_eq(rmdir(tmp), 0);
        free(before);
        free(after);
    }
}

/* A DIR the run created is removed when the run fails (here gnuplot passes the start-up check and
 * then fails on the figures: a stand-in on PATH), with its new parents; an existing parent stays. */
Test(paper, a_failed_run_removes_the_dir_it_created, .init = workdir_make, .fini = workdir_remove)
{
    char bin[PATH_LEN], out[PATH_LEN], top[PATH_LEN], path[2 * PATH_LEN];
    workdir_path(bin, "bin");
    cr_assert_eq(mkdir(bin, 0777), 0);
    write_in(bin, "gnuplot", "#!/bin/sh\n[ \"$1\" = -e ] && exit 0\nexit 3\n");
    char g[PATH_LEN];
    path_in(g, bin, "gnuplot");
    cr_assert_eq(chmod(g, 0755), 0);
    snprintf(path, sizeof path, "%s:%s", bin, getenv("PATH") ? getenv("PATH") : "/usr/bin:/bin");
    cr_assert_eq(setenv("PATH", path, 1), 0); /* this test's process only */
    workdir_path(top, "new");
    path_in(out, top, "paper");
    struct proc_output o = sok3("paper", "--quick", "--out", out, NULL);
    cr_expect_eq(o.status, 1, "status %d", o.status);
    char line[2 * PATH_LEN];
    snprintf(line, sizeof line, "sok3 paper: failed; %s is as it was", out);
    cr_expect_str_eq(last_line(o.err), line);
    proc_output_free(&o);
    struct stat st;
    cr_expect(stat(top, &st) != 0 && errno == ENOENT, "%s was left behind", top);
    cr_expect(stat(bin, &st) == 0, "the existing parent was removed");
}
