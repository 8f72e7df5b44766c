/* `sok3 ensemble` (apps/sok3/ensemble.c; docs/scene-format.md, "The ensemble file"): the same bits
 * for any number of threads; the statistics equal those computed here sample by sample through
 * the single-trajectory API (sok3_trajectory_attitude on the parametric model); a sample is its
 * index's alone (the counter-based draws); samples outside the domain are counted by reason; bad
 * ensemble files get one line, exit 2, and nothing written.
 *
 * Compile definitions: SOK3_CLI_PATH, SOK3_SOURCE_DIR. */
#define _XOPEN_SOURCE 700
#include <criterion/criterion.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <dirent.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ensemble_g17.h"
#include "ensemble_hash.h"
#include "exact_moments.h"
#include "files.h"
#include "proc.h"
#include "rng.h"
#include "sok3/sok3.h"
#include "sok3/trajectory.h"
#include "sok3_parametric.h"
#include <xxhash.h>

#define sok3(...) proc_runl(SOK3_CLI_PATH, __VA_ARGS__)

TestSuite(ensemble, .timeout = 300);

/* An ensemble of paper_s4 in the work folder: `extra` goes after the common keys (its sections). */
static void ensemble_file(const char *name, long samples, const char *extra)
{
    char path[PROC_PATH_LEN], text[8192];
    workdir_path(path, name);
    snprintf(text, sizeof text,
             "name = \"test_ensemble\"\n"
             "base = \"%s/scenes/paper_s4.toml\"\n"
             "samples = %ld\n"
             "seed = 7\n"
             "%s",
             SOK3_SOURCE_DIR, samples, extra);
    write_text(path, text);
}

static const char *const dispersion =
    "[vary]\n"
    "inertia = [{ dist = \"normal\", relative = true, sd = \"0.01\", lo = \"-0.03\", hi = \"0.03\" }, {},\n"
    "           { dist = \"uniform\", relative = true, lo = \"-0.02\", hi = \"0.02\" }]\n"
    "gains = [{}, {}, { dist = \"list\", values = [\"-0.1\", \"0\", \"0.1\"] }]\n"
    "pi = [{ dist = \"uniform\", lo = \"-0.05\", hi = \"0.05\" }, {}, {}]\n"
    "attitude = [{ dist = \"uniform\", lo = \"-0.1\", hi = \"0.1\" }, {}, {}, {}]\n"
    "[run]\n"
    "dynamics = \"exact_flow\"\n"
    "attitude = \"magnus4\"\n"
    "every = 16\n"
    "[statistics]\n"
    "percentiles = [0, 10, 50, 90, 100]\n"
    "[output]\n"
    "samples = true\n";

static char *out_file(const char *dir, const char *name)
{
    char path[2 * PROC_PATH_LEN];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return read_text(path);
}

static void run_ok(const char *file, const char *dir, const char *threads)
{
    char in[PROC_PATH_LEN], out[PROC_PATH_LEN];
    workdir_path(in, file);
    workdir_path(out, dir);
    struct proc_output o = sok3("ensemble", in, "--out", out, "--threads", threads, NULL);
    cr_assert_eq(o.status, 0, "sok3 ensemble --threads %s: %s", threads, o.err);
    cr_assert_str_eq(o.out, "");
    proc_output_free(&o);
}

Test(ensemble, any_number_of_threads_gives_the_same_bits, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 200, dispersion);
    static const char *const threads[] = {"1", "2", "4"}, *const dirs[] = {"t1", "t2", "t4"};
    for (int i = 0; i < 3; ++i) run_ok("e.toml", dirs[i], threads[i]);
    static const char *const files[] = {"statistics.csv", "failures.csv", "samples.csv", "states.csv"};
    for (int f = 0; f < 4; ++f) {
        char a[PROC_PATH_LEN];
        workdir_path(a, dirs[0]);
        char *ref = out_file(a, files[f]);
        for (int i = 1; i < 3; ++i) {
            char b[PROC_PATH_LEN];
            workdir_path(b, dirs[i]);
            char *other = out_file(b, files[f]);
            cr_expect_str_eq(other, ref, "%s: %s threads differ from 1", files[f], threads[i]);
            free(other);
        }
        free(ref);
    }
}

/* A sample is drawn from its index alone: the first 16 samples of a 200-sample ensemble are those of
 * a 16-sample one. */
Test(ensemble, a_sample_depends_on_its_index_alone, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("big.toml", 200, dispersion);
    ensemble_file("small.toml", 16, dispersion);
    run_ok("big.toml", "big", "2");
    run_ok("small.toml", "small", "1");
    char a[PROC_PATH_LEN], b[PROC_PATH_LEN];
    workdir_path(a, "big");
    workdir_path(b, "small");
    char *big = out_file(a, "samples.csv"), *small = out_file(b, "samples.csv");
    cr_assert(strncmp(big, small, strlen(small)) == 0, "the first 16 samples differ");
    free(big);
    free(small);
}

/* ---- final.csv's numbers: g17 (apps/sok3/ensemble_g17.h) writes the text of printf's %.17g ---- */

static long g17_differ(const g17_table *t, double x)
{
    char a[32], b[32];
    const size_t n = g17(t, x, a);
    const int m = snprintf(b, sizeof b, "%.17g", x);
    if (m >= 0 && n == (size_t)m && strcmp(a, b) == 0) return 0;
    cr_expect_fail("g17(%a) = \"%s\", %%.17g \"%s\"", x, a, b);
    return 1;
}

Test(ensemble, g17_writes_the_text_of_printf)
{
    static g17_table t;
    g17_init(&t);
    long bad = 0;
    static const double edge[] = {0.0, -0.0, 1, -1, 0.1, 0.5, 2.5, 1e-5, 1e-4, 9.999999999999999e-5, 1e16, 1e17,
                                  1e17 - 16, 99999999999999992.0, 1e-300, 1e300, DBL_MIN, -DBL_MIN, DBL_TRUE_MIN,
                                  -DBL_TRUE_MIN, DBL_MAX, -DBL_MAX, INFINITY, -INFINITY, NAN, 0x1.fffffffffffffp-1};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; ++i) bad += g17_differ(&t, edge[i]);
    uint64_t g = 2026;
    for (long i = 0; i < 500000 && bad < 10; ++i) {
        /* any bits (every exponent, subnormals, NaNs), the unit interval and below, integers */
        const uint64_t u = sok3_rng_next(&g);
        double x;
        memcpy(&x, &u, sizeof x);
        bad += g17_differ(&t, x);
        const double y = sok3_rng_uniform(&g, -1, 1);
        bad += g17_differ(&t, y) + g17_differ(&t, y * 1e-15);
        bad += g17_differ(&t, (double)(sok3_rng_next(&g) % 100000000000000000u));
        const uint64_t sub = sok3_rng_next(&g) & (((uint64_t)1 << 52) - 1);
        memcpy(&x, &sub, sizeof x);
        bad += g17_differ(&t, x);
        /* a 2^-3 with a odd and a 125 of 18 digits: exact ties at the 17th digit, and their scalings */
        const uint64_t a = (8000000000000000u + sok3_rng_next(&g) % 1000000000000000u) | 1;
        bad += g17_differ(&t, ldexp((double)a, -3)) + g17_differ(&t, ldexp((double)a, -4));
        bad += g17_differ(&t, ldexp((double)a, (int)(sok3_rng_next(&g) % 400) - 200));
    }
    for (int p = -330; p <= 310 && bad < 10; ++p) { /* around each power of ten */
        double up = pow(10, p), down = up;
        for (int j = 0; j < 40; ++j, up = nextafter(up, INFINITY), down = nextafter(down, 0))
            bad += g17_differ(&t, up) + g17_differ(&t, down);
    }
    cr_assert_eq(bad, 0);
}

/* ---- the statistics, sample by sample through the single-trajectory API ---- */

enum { NOUT = 240 / 16 + 1, NQ = 6, MAXS = 200 };

typedef struct qs {
    double v[NOUT][NQ];
    int j;
    double h0, k0;
} qs;

static int q_write(void *ctx, const sok3_row *r)
{
    qs *s = ctx;
    const double c[4] = {0, 0, 0, 1}; /* the target: the base scene's attitude0 (the identity) */
    double *v = s->v[s->j++];
    v[0] = r->pi[0], v[1] = r->pi[1], v[2] = r->pi[2];
    v[3] = sok3_quat_angle(c, r->q); /* the attitude error angle (sok3/attitude.h) */
    v[4] = r->energy / s->h0 - 1;
    v[5] = r->casimir / s->k0 - 1;
    return SOK3_OK;
}

/* IEEE 754's total order (-0 before +0): the command's order of the percentiles */
static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    const int c = (x > y) - (x < y);
    return c ? c : (!signbit(x) && signbit(y)) - (signbit(x) && !signbit(y));
}

/* statistics.csv's row (from its n, its newline included) of the values x[0 .. n-1] (sorted here)
 * for the percentiles pct[0 .. np), as docs/scene-format.md ("Statistics") defines them: the mean
 * and sd exactly rounded (exact_moments.h; no sd for n = 1), min, percentile p linear between the
 * order statistics at h = (n - 1) p / 100 in IEEE 754's total order, max. Its length. */
static int stats_row(double *x, int n, const double *pct, int np, char *want, size_t size)
{
    double mean, sd;
    exact_moments(x, (size_t)n, &mean, &sd);
    qsort(x, (size_t)n, sizeof x[0], cmp);
    int len = snprintf(want, size, "%d,%.17g,", n, mean); /* (no sd of one value: 0/0) */
    if (n > 1) len += snprintf(want + len, size - (size_t)len, "%.17g", sd);
    len += snprintf(want + len, size - (size_t)len, ",%.17g", x[0]);
    for (int p = 0; p < np; ++p) {
        const double h = (n - 1) * pct[p] / 100;
        const int lo = (int)floor(h), hi = lo + 1 < n ? lo + 1 : lo;
        len += snprintf(want + len, size - (size_t)len, ",%.17g", x[lo] + (h - lo) * (x[hi] - x[lo]));
    }
    return len + snprintf(want + len, size - (size_t)len, ",%.17g\n", x[n - 1]);
}

/* The dispersion with another [run] dynamics and attitude, and another gains line unless NULL. */
static const char *dispersion_with(const char *dynamics, const char *attitude, const char *gains)
{
    static char text[4096];
    const char *g = strstr(dispersion, "gains = "), *pi = strstr(dispersion, "pi = ");
    const char *run = strstr(dispersion, "dynamics = "), *tail = strstr(dispersion, "every = ");
    snprintf(text, sizeof text, "%.*s%s%s%.*sdynamics = \"%s\"\nattitude = \"%s\"\n%s", (int)(g - dispersion), dispersion,
             gains ? gains : "", gains ? "\n" : "", (int)(run - (gains ? pi : g)), gains ? pi : g, dynamics, attitude, tail);
    return text;
}

/* The command's statistics.csv of the dispersion run with dyn and am (and the gains line, unless
 * NULL) against the statistics of its samples (samples.csv) run one by one through
 * sok3_trajectory_attitude, byte for byte; a sample the command counts as failed fails alone too,
 * with the reason failures.csv gives it. Returns the number of failed samples. */
static int statistics_equal_those_computed_sample_by_sample(const sok3_stepper *dyn, const sok3_attitude_method *am,
                                                            const char *gains)
{
    ensemble_file("e.toml", MAXS, dispersion_with(dyn->name, am->name, gains));
    run_ok("e.toml", "out", "2");
    char dir[PROC_PATH_LEN];
    workdir_path(dir, "out");
    char *samples = out_file(dir, "samples.csv"), *stats = out_file(dir, "statistics.csv");
    static qs runs[MAXS];
    int n = 0, failed[64] = {0};
    char *line = strchr(samples, '\n') + 1;
    for (int k = 0; k < MAXS; ++k) {
        long idx;
        int status;
        double p[16];
        cr_assert_eq(sscanf(line, "%ld,%d,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la", &idx, &status, p, p + 1,
                            p + 2, p + 3, p + 4, p + 5, p + 6, p + 7, p + 8, p + 9, p + 10, p + 11, p + 12),
                     15, "%.80s", line);
        cr_assert_eq(idx, k);
        line = strchr(line, '\n') + 1;
        double par[SOK3_PARAMETRIC_NPAR];
        sok3_system sys;
        cr_assert_eq(sok3_system_bind(&sys, &sok3_parametric, p, p + 3, par, SOK3_PARAMETRIC_NPAR), SOK3_OK);
        qs *q = &runs[n];
        q->j = 0;
        q->h0 = sys.model->energy(sys.par, p + 6);
        q->k0 = sys.model->casimir(sys.par, p + 6);
        const sok3_sink sink = {q_write, q};
        sok3_workspace w;
        sok3_workspace_init(&w);
        sok3_attitude_workspace aw;
        sok3_attitude_workspace_init(&aw);
        sok3_attitude_state st;
        cr_assert_eq(sok3_attitude_init(&st, p + 9), SOK3_OK);
        double pi[3] = {p[6], p[7], p[8]};
        const int rc = sok3_trajectory_attitude(&sys, dyn, &w, am, &aw, 0.125, 240, 16, pi, &st, &sink, NULL);
        if (status) { /* failed in the command: alone too, for the reason it counts */
            cr_assert_neq(rc, SOK3_OK, "sample %d: status %d in the command, none alone", k, status);
            ++failed[rc < 64 ? rc : 63];
            continue;
        }
        cr_assert_eq(rc, SOK3_OK, "sample %d: %s alone, not in the command", k, sok3_strerror(rc));
        cr_assert_eq(q->j, NOUT);
        ++n;
    }
    /* failures.csv: the reasons of the failed samples here, with their counts */
    char *fails = out_file(dir, "failures.csv"), want_fails[4096] = "reason,count\n";
    int nfailed = 0;
    for (int rc = 1; rc < 64; ++rc)
        if (failed[rc]) {
            nfailed += failed[rc];
            snprintf(want_fails + strlen(want_fails), sizeof want_fails - strlen(want_fails), "\"%s\",%d\n", sok3_strerror(rc),
                     failed[rc]);
        }
    cr_expect_str_eq(fails, want_fails);
    free(fails);
    /* the rows, as the command writes them, from the runs here */
    static const char *const names[NQ] = {"pi1", "pi2", "pi3", "angle", "dH", "dK"};
    static const double pct[] = {0, 10, 50, 90, 100};
    char *row = strchr(stats, '\n') + 1;
    int rows = 0;
    for (int i = 0; i < NQ; ++i)
        for (int j = 0; j < NOUT; ++j) {
            double x[MAXS];
            for (int k = 0; k < n; ++k) x[k] = runs[k].v[j][i];
            char want[1024];
            const int len = snprintf(want, sizeof want, "%.17g,%s,", (double)(j * 16) * 0.125, names[i]);
            stats_row(x, n, pct, 5, want + len, sizeof want - (size_t)len);
            cr_assert(strncmp(row, want, strlen(want)) == 0, "t = %g, %s:\n  command %.200s\n  here    %s", j * 2.0, names[i],
                      row, want);
            row += strlen(want);
            ++rows;
        }
    cr_expect_eq(*row, '\0');
    cr_expect_eq(rows, NOUT * NQ);
    free(samples);
    free(stats);
    return nfailed;
}

/* the exact flow's samples run eight at a time on the lanes of sok3_exact_batch and
 * sok3_attitude_batch, Lewis-Simo's on those of sok3_lewis_simo_batch_step, Munthe-Kaas's one by one */
Test(ensemble, statistics_equal_those_computed_sample_by_sample, .init = workdir_make, .fini = workdir_remove)
{
    cr_expect_eq(statistics_equal_those_computed_sample_by_sample(&sok3_exact_flow, &sok3_attitude_magnus4, NULL), 0);
}

Test(ensemble, statistics_equal_those_computed_sample_by_sample_with_lewis_simo, .init = workdir_make, .fini = workdir_remove)
{
    cr_expect_eq(statistics_equal_those_computed_sample_by_sample(&sok3_lewis_simo, &sok3_attitude_akw_exp, NULL), 0);
}

Test(ensemble, statistics_equal_those_computed_sample_by_sample_with_munthe_kaas, .init = workdir_make, .fini = workdir_remove)
{
    cr_expect_eq(statistics_equal_those_computed_sample_by_sample(&sok3_munthe_kaas, &sok3_attitude_hairer, NULL), 0);
}

/* Failed lanes: gains spread across a sign of b_i make some orbits blow up (refused at their
 * set-up, in the middle of a lane group); they are counted by reason and the other lanes' values
 * are those of their samples run alone. */
static const char *const blowup_gains =
    "gains = [{ dist = \"uniform\", lo = \"-2\", hi = \"2\" }, { dist = \"uniform\", lo = \"-2\", hi = \"2\" },\n"
    "         { dist = \"uniform\", lo = \"-7\", hi = \"-3\" }]";

Test(ensemble, failed_lanes_are_counted_and_leave_the_others_as_run_alone, .init = workdir_make, .fini = workdir_remove)
{
    const int failed = statistics_equal_those_computed_sample_by_sample(&sok3_exact_flow, &sok3_attitude_magnus4, blowup_gains);
    cr_expect(failed > 10 && failed < MAXS - 10, "%d of %d samples blew up", failed, MAXS);
    /* Lewis-Simo's lanes on the same bodies: those that fail (a Cayley pole, no convergence near
     * the blow-up) fail alone too, the others equal their runs alone */
    const int ls_failed = statistics_equal_those_computed_sample_by_sample(&sok3_lewis_simo, &sok3_attitude_akw_exp,
                                                                           blowup_gains);
    fprintf(stderr, "[ensemble] failed lanes: exact flow %d of %d (blow-up), Lewis-Simo %d\n", failed, MAXS, ls_failed);
}

/* ---- the statistics of the final time against final.csv ---- */

enum { MAXF = 400 };

/* The rows of statistics.csv at the final time (t = 30: with every = 240 the outputs are t = 0 and
 * 30) against those computed here (stats_row) from the per-sample values of final.csv (%.17g: the
 * doubles themselves), byte for byte: every quantity of final.csv, the percentiles pct[0 .. np).
 * Returns the number of samples that succeeded. */
static int final_statistics_are_those_of_final_csv(const char *dir, const double *pct, int np)
{
    char *fin = out_file(dir, "final.csv"), *stats = out_file(dir, "statistics.csv");
    char names[NQ][16];
    int nq = 0, n = 0;
    const char *c = strchr(fin, ',');
    for (const char *eol = strchr(fin, '\n'); c && c < eol; c = strchr(c + 1, ','), ++nq) {
        cr_assert_lt(nq, NQ);
        const size_t len = strcspn(c + 1, ",\n");
        snprintf(names[nq], sizeof names[nq], "%.*s", (int)len, c + 1);
    }
    static double x[NQ][MAXF];
    for (const char *line = strchr(fin, '\n') + 1; *line; line = strchr(line, '\n') + 1, ++n) {
        cr_assert_lt(n, MAXF);
        char *end;
        strtol(line, &end, 10);
        for (int i = 0; i < nq; ++i) {
            cr_assert_eq(*end, ',', "%.80s", line);
            x[i][n] = strtod(end + 1, &end);
        }
        cr_assert_eq(*end, '\n', "%.80s", line);
    }
    for (int i = 0; i < nq; ++i) {
        char key[128], want[1024];
        snprintf(key, sizeof key, "\n30,%s,", names[i]);
        const char *row = strstr(stats, key);
        cr_assert_not_null(row, "%s: no row at t = 30", names[i]);
        row += strlen(key);
        const int len = stats_row(x[i], n, pct, np, want, sizeof want);
        cr_expect(strncmp(row, want, (size_t)len) == 0, "%s, t = 30, %d samples:\n  command %.*s\n  here    %s", names[i], n,
                  (int)strcspn(row, "\n") + 1, row, want);
    }
    free(fin);
    free(stats);
    return n;
}

/* The percentiles of small ensembles and of percentiles that share order statistics (n = 2: every
 * percentile lies between ranks 0 and 1; 50 and 50.01 of 200 between 99 and 100; 0, 0.1 and 0.2 of
 * 300) and of values with ties (a list of three), on one thread with chunks of 7 samples and on two
 * with one chunk: those of a sort of the values. */
Test(ensemble, percentiles_are_those_of_the_sorted_values, .init = workdir_make, .fini = workdir_remove)
{
    static const char *const pi_uniform = "pi = [{ dist = \"uniform\", lo = \"-0.05\", hi = \"0.05\" }, {}, {}]\n",
                             *const pi_list = "pi = [{ dist = \"list\", values = [\"-0.05\", \"0\", \"0.05\"] }, {}, {}]\n";
    static const struct {
        long samples;
        const char *pi;
        int np;
        double pct[16]; /* (statistics.percentiles: at most 16) */
    } cases[] = {
        {1, NULL, 3, {5, 50, 95}},
        {2, NULL, 3, {5, 50, 95}},
        {3, NULL, 3, {5, 50, 95}},
        {200, NULL, 2, {50, 50.01}},
        {300, NULL, 10, {0, 0.1, 0.2, 25, 33.3, 33.4, 50, 66.7, 99.9, 100}},
        {257, pi_list, 5, {10, 10.1, 50, 90, 100}},
    };
    for (size_t t = 0; t < sizeof cases / sizeof cases[0]; ++t) {
        char extra[2048];
        int len = snprintf(extra, sizeof extra,
                           "[vary]\n%sinertia = [{ dist = \"normal\", relative = true, sd = \"0.01\", lo = \"-0.03\", hi = "
                           "\"0.03\" }, {}, {}]\n[run]\nevery = 240\n[statistics]\npercentiles = [",
                           cases[t].pi ? cases[t].pi : pi_uniform);
        for (int p = 0; p < cases[t].np; ++p)
            len += snprintf(extra + len, sizeof extra - (size_t)len, "%s%.17g", p ? ", " : "", cases[t].pct[p]);
        snprintf(extra + len, sizeof extra - (size_t)len, "]\n");
        ensemble_file("p.toml", cases[t].samples, extra);
        char in[PROC_PATH_LEN];
        workdir_path(in, "p.toml");
        static const char *const threads[] = {"1", "2"}, *const chunks[] = {"7", "4096"};
        for (int r = 0; r < 2; ++r) {
            char dir[PROC_PATH_LEN], name[32];
            snprintf(name, sizeof name, "p%zu-%d", t, r);
            workdir_path(dir, name);
            struct proc_output o = sok3("ensemble", in, "--out", dir, "--threads", threads[r], "--chunk", chunks[r], NULL);
            cr_assert_eq(o.status, 0, "case %zu: %s", t, o.err);
            proc_output_free(&o);
            cr_expect_eq(final_statistics_are_those_of_final_csv(dir, cases[t].pct, cases[t].np), cases[t].samples,
                         "case %zu: samples failed", t);
        }
    }
}

/* ---- drifts without a reference ---- */

/* A sample whose dH (dK) is asked for while its H(0) (K(0)) is 0 fails, counted by the first of the
 * two in statistics.quantities (docs/scene-format.md, "Samples": statuses 6 and 7), and the
 * statistics are those of the other samples (states.csv here), with no NaN; one whose drifts are not
 * asked for runs. paper_s4 with Pi0 = 0 (base.toml here) and Pi0, eps3 from lists: among the
 * samples Pi0 = 0 (H(0) = K(0) = 0), (0, 1, 2) (K(0) = 0: k2 = -4, k3 = 1) and (1, 0, 1) with
 * eps3 = 7/2 (H(0) = 0: 1/s1 = 1, 1/s3 = -1, whatever I2); I2 and q0 spread. */
Test(ensemble, a_drift_without_its_reference_fails_the_sample_by_its_reason, .init = workdir_make, .fini = workdir_remove)
{
    char path[PROC_PATH_LEN], base[PROC_PATH_LEN], text[8192];
    snprintf(path, sizeof path, "%s/scenes/paper_s4.toml", SOK3_SOURCE_DIR);
    char *scene = read_text(path), *pi = strstr(scene, "pi = [\"0\", \"2*cos(3/10)\", \"2*sin(3/10)\"]");
    cr_assert_not_null(pi);
    workdir_path(base, "base.toml");
    snprintf(text, sizeof text, "%.*spi = [\"0\", \"0\", \"0\"]%s", (int)(pi - scene), scene, strchr(pi, '\n'));
    write_text(base, text);
    free(scene);
    static const struct {
        const char *quantities, *run;
        int dh, dk; /* the quantities' order of dH and dK (-1: not asked for) */
    } cases[] = {{NULL, "", 4, 5}, /* Lewis-Simo's lanes, the exact flow's, Munthe-Kaas's samples one by one */
                 {"[\"dK\", \"pi2\", \"dH\"]", "dynamics = \"exact_flow\"\nattitude = \"magnus4\"\n", 2, 0},
                 {NULL, "dynamics = \"munthe_kaas\"\nattitude = \"hairer\"\n", 4, 5},
                 {"[\"pi1\", \"pi2\", \"pi3\", \"angle\"]", "", -1, -1}};
    for (int v = 0; v < 4; ++v) {
        char file[16], in[PROC_PATH_LEN], name[16], dir[PROC_PATH_LEN];
        snprintf(text, sizeof text,
                 "name = \"drifts\"\nbase = \"%s\"\nsamples = 300\nseed = 3\n[vary]\n"
                 "pi = [{ dist = \"list\", values = [\"0\", \"1\"] }, { dist = \"list\", values = [\"0\", \"1\"] },\n"
                 "      { dist = \"list\", values = [\"0\", \"1\", \"2\"] }]\n"
                 "gains = [{}, {}, { dist = \"list\", values = [\"0\", \"-3/2\"] }]\n"
                 "inertia = [{}, { dist = \"normal\", relative = true, sd = \"0.01\", lo = \"-0.03\", hi = \"0.03\" }, {}]\n"
                 "attitude = [{ dist = \"uniform\", lo = \"-0.1\", hi = \"0.1\" }, {}, {}, {}]\n"
                 "[run]\n%severy = 240\n[statistics]\n%s%s%s[output]\nsamples = true\n",
                 base, cases[v].run, cases[v].quantities ? "quantities = " : "", cases[v].quantities ? cases[v].quantities : "",
                 cases[v].quantities ? "\n" : "");
        snprintf(file, sizeof file, "z%d.toml", v);
        snprintf(name, sizeof name, "z%d", v);
        workdir_path(in, file);
        write_text(in, text);
        run_ok(file, name, "2");
        workdir_path(dir, name);
        /* each sample's status from its H(0) and K(0), computed here */
        char *samples = out_file(dir, "samples.csv"), *stats = out_file(dir, "statistics.csv");
        int ok[300], count[8] = {0};
        const char *line = strchr(samples, '\n') + 1;
        for (int k = 0; k < 300; ++k, line = strchr(line, '\n') + 1) {
            long idx;
            int status;
            double p[13];
            cr_assert_eq(sscanf(line, "%ld,%d,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la", &idx, &status, p, p + 1,
                                p + 2, p + 3, p + 4, p + 5, p + 6, p + 7, p + 8, p + 9, p + 10, p + 11, p + 12),
                         15, "%.80s", line);
            double par[SOK3_PARAMETRIC_NPAR];
            sok3_system sys;
            cr_assert_eq(sok3_system_bind(&sys, &sok3_parametric, p, p + 3, par, SOK3_PARAMETRIC_NPAR), SOK3_OK);
            const int h0 = cases[v].dh >= 0 && sys.model->energy(sys.par, p + 6) == 0,
                      k0 = cases[v].dk >= 0 && sys.model->casimir(sys.par, p + 6) == 0;
            const int want = h0 && (!k0 || cases[v].dh < cases[v].dk) ? 6 : k0 ? 7 : 0;
            cr_assert_eq(status, want, "case %d, sample %d: status %d, H(0) = 0: %d, K(0) = 0: %d", v, k, status, h0, k0);
            ok[k] = status == 0;
            ++count[want];
        }
        char want[1024] = "reason,count\n", *fails = out_file(dir, "failures.csv");
        static const char *const reason[2] = {"quantity: dH undefined, H(0) = 0", "quantity: dK undefined, K(0) = 0"};
        for (int w = 6; w < 8; ++w)
            if (count[w]) snprintf(want + strlen(want), sizeof want - strlen(want), "\"%s\",%d\n", reason[w - 6], count[w]);
        cr_expect_str_eq(fails, want, "case %d", v);
        if (cases[v].dh >= 0)
            cr_expect(count[6] > 0 && count[7] > 0 && count[0] > 0, "case %d: %d, %d, %d", v, count[0], count[6], count[7]);
        cr_log_info("case %d: %d succeeded, %d dH, %d dK", v, count[0], count[6], count[7]);
        free(fails);
        /* the statistics: those of the samples that succeeded, from their values in states.csv */
        char *states = out_file(dir, "states.csv"), names[NQ][16];
        int nq = 0;
        for (const char *c = strchr(strchr(states, ',') + 1, ','); c && c < strchr(states, '\n'); c = strchr(c + 1, ','), ++nq)
            snprintf(names[nq], sizeof names[nq], "%.*s", (int)strcspn(c + 1, ",\n"), c + 1);
        static double x[2][NQ][300];
        int n = 0;
        for (const char *r = strchr(states, '\n') + 1; *r; r = strchr(r, '\n') + 1) {
            char *end;
            const long k = strtol(r, &end, 10);
            cr_assert(k >= 0 && k < 300 && ok[k], "states.csv: sample %ld", k);
            const double t = strtod(end + 1, &end);
            cr_assert(t == 0 || t == 30);
            for (int i = 0; i < nq; ++i) x[t == 30][i][n] = strtod(end + 1, &end);
            n += t == 30;
        }
        cr_expect_eq(n, count[0]);
        static const double pct[] = {5, 50, 95};
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < nq; ++i) {
                char key[128], row[1024];
                snprintf(key, sizeof key, "\n%s,%s,", j ? "30" : "0", names[i]);
                const char *at = strstr(stats, key);
                cr_assert_not_null(at, "%s", key + 1);
                at += strlen(key);
                const int len = stats_row(x[j][i], n, pct, 3, row, sizeof row);
                cr_expect(strncmp(at, row, (size_t)len) == 0, "case %d, %s:\n  command %.*s\n  here    %s", v, key + 1,
                          (int)strcspn(at, "\n") + 1, at, row);
            }
        cr_expect_null(strstr(stats, "nan"), "case %d: %s", v, stats);
        free(states);
        free(samples);
        free(stats);
    }
}

/* Bodies outside the domain are counted by reason, not dropped: a 40 % spread of I2 breaks the
 * ordering I1 > I2 > I3 in some samples. */
Test(ensemble, samples_outside_the_domain_are_counted_by_reason, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 400,
                  "[vary]\n"
                  "inertia = [{}, { dist = \"uniform\", relative = true, lo = \"-0.6\", hi = \"0.6\" }, {}]\n"
                  "[run]\ndynamics = \"exact_flow\"\nattitude = \"none\"\nevery = 240\n");
    run_ok("e.toml", "out", "2");
    char dir[PROC_PATH_LEN];
    workdir_path(dir, "out");
    char *fail = out_file(dir, "failures.csv"), *stats = out_file(dir, "statistics.csv");
    long count = 0, n = -1;
    const char *order = strstr(fail, "\"body: not I1 > I2 > I3 > 0\",");
    cr_assert_not_null(order, "%s", fail);
    count = strtol(order + strlen("\"body: not I1 > I2 > I3 > 0\","), NULL, 10);
    const char *r = strstr(stats, "\n0,pi1,");
    cr_assert_not_null(r);
    n = strtol(r + strlen("\n0,pi1,"), NULL, 10);
    cr_log_info("failures: %s", fail);
    cr_expect(count > 0 && count < 400, "%ld samples outside the ordering", count);
    long triangle = 0;
    const char *t = strstr(fail, "triangle inequality");
    if (t) triangle = strtol(strchr(t, ',') + 1, NULL, 10);
    cr_expect_eq(n + count + triangle, 400, "n = %ld, failed %ld + %ld", n, count, triangle);
    cr_expect_null(strstr(stats, "angle"), "no attitude: no angle");
    free(fail);
    free(stats);
}

/* Bad ensemble files: exit 2, one line naming the file and key, nothing written. */
Test(ensemble, bad_files_are_refused_with_one_line_and_nothing_written, .init = workdir_make, .fini = workdir_remove)
{
    static const struct {
        const char *extra, *message;
        long samples;
    } cases[] = {
        {"[statistics]\nquantities = [\"pi1\", \"spin\"]\n", "statistics.quantities[1]: unknown quantity \"spin\", expected one of: pi1, pi2, pi3, angle, dH, dK", 10},
        {"[run]\nattitude = \"none\"\n[statistics]\nquantities = [\"angle\"]\n",
         "statistics.quantities: \"angle\" needs an attitude method (run.attitude)", 10},
        {"[run]\nevery = 7\n", "run.every: t_end / dt = 240 steps is not a multiple of every = 7", 10},
        {"[vary]\npi = [{ dist = \"uniform\", lo = \"1\", hi = \"0\" }, {}, {}]\n", "vary.pi[0]: require lo < hi, got lo = 1, hi = 0",
         10},
        {"[vary]\ngains = [{}, {}]\n", "vary.gains: expected an array of 3 tables (one per component; {} keeps it fixed)", 10},
        {"[vary]\ninertia = [{ dist = \"gamma\" }, {}, {}]\n",
         "vary.inertia[0].dist: unknown distribution \"gamma\", expected one of: fixed, uniform, normal, list", 10},
        {"[run]\ndynamics = \"rk45\"\n",
         "run.dynamics: unknown method \"rk45\", expected one of: lewis_simo, munthe_kaas, exact_flow", 10},
        {"", "samples: expected an integer in 1 .. 1000000000, got 0", 0},
        {"colour = 3\n", "colour: unknown key", 10},
        {"[output]\nfinal = 1\n", "output.final: expected true or false", 10},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        ensemble_file("bad.toml", cases[i].samples, cases[i].extra);
        char in[PROC_PATH_LEN], out[PROC_PATH_LEN], want[PROC_PATH_LEN + 1024];
        workdir_path(in, "bad.toml");
        workdir_path(out, "never");
        snprintf(want, sizeof want, "%s: %s\n", in, cases[i].message);
        struct proc_output o = sok3("ensemble", in, "--out", out, NULL);
        cr_expect_eq(o.status, 2, "case %zu: status %d", i, o.status);
        cr_expect_str_eq(o.err, want, "case %zu", i);
        struct stat st;
        cr_expect_neq(stat(out, &st), 0, "case %zu: %s was created", i, out);
        proc_output_free(&o);
    }
    /* the name is checked as a scene's; a file without base, with keys only an ensemble has, is an
     * ensemble file without its base (not a scene with unknown keys); a directory is said to be one */
    char name[200];
    memset(name, 'n', 128);
    name[128] = '\0';
    static char text[3][1024];
    snprintf(text[0], sizeof text[0], "name = \"a b\"\nbase = \"%s/scenes/paper_s4.toml\"\nsamples = 10\n", SOK3_SOURCE_DIR);
    snprintf(text[1], sizeof text[1], "name = \"%s\"\nbase = \"%s/scenes/paper_s4.toml\"\nsamples = 10\n", name, SOK3_SOURCE_DIR);
    snprintf(text[2], sizeof text[2], "name = \"e\"\nsamples = 10\n[run]\nevery = 8\n");
    const char *const message[] = {"name: \"a b\" is not a C identifier", "name: longer than 127 characters",
                                   "base: missing required key (the scene file the samples vary)", "a directory, not an ensemble file"};
    for (int i = 0; i < 4; ++i) {
        char in[PROC_PATH_LEN], out[PROC_PATH_LEN], want[PROC_PATH_LEN + 1024];
        workdir_path(in, i < 3 ? "bad.toml" : "folder.toml");
        workdir_path(out, "never");
        if (i < 3) write_text(in, text[i]);
        else cr_assert_eq(mkdir(in, 0700), 0);
        snprintf(want, sizeof want, "%s: %s\n", in, message[i]);
        struct proc_output o = sok3("ensemble", in, "--out", out, NULL);
        cr_expect_eq(o.status, 2, "%s: status %d", message[i], o.status);
        cr_expect_str_eq(o.err, want);
        cr_expect_neq(access(out, F_OK), 0, "%s: %s was created", message[i], out);
        proc_output_free(&o);
    }
}

/* A resolved ensemble (sok3gen --resolve, given to sok3 ensemble as FILE) edited by hand: every key,
 * of the base scene and of the ensemble, is held to the ensemble file's rules (docs/scene-format.md)
 * on its doubles: exit 2, one line FILE:LINE: KEY: REASON (FILE: KEY: ... for a missing one), nothing
 * written. (The base scene's own rules: tests/test_cli.c, a_resolved_scene_is_held_to_the_scenes_rules.) */
Test(ensemble, a_hand_edited_resolved_ensemble_is_held_to_the_files_rules, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 10, dispersion);
    char in[PROC_PATH_LEN], resolved[PROC_PATH_LEN];
    workdir_path(in, "e.toml");
    workdir_path(resolved, "e.resolved");
    struct proc_output gen = proc_runl(SOK3GEN_PATH, "--resolve", in, NULL);
    cr_assert_eq(gen.status, 0, "%s", gen.err);
    static const struct {
        const char *from, *to, *message;
    } cases[] = {
        /* the base scene: the classes whose every sample would fail */
        {"inertia = 0x1p+0 ", "inertia = 0x1.6p-1 ", ":7: inertia: require I1 > I2 > I3 > 0 (in double)"},
        {"gains = 0x0p+0 ", "gains = 0x1p+0 ", ":8: gains: eps1 = 1 (in double) makes I1 (1 - eps1) = 0, so H (eq. 8) is undefined"},
        {"attitude0 = 0x0p+0 0x0p+0 0x0p+0 0x1p+0", "attitude0 = 0 0 0 0", ":10: attitude0: require a unit quaternion, got norm 0"},
        {"steps = 240\n", "", ": steps: missing: the base scene's t_end / dt is not a whole number of steps"},
        /* the ensemble's keys */
        {"ensemble.name = test_ensemble", "ensemble.name = ../../../escaped", ":19: ensemble.name: expected a C identifier of at most 127 characters"},
        {"ensemble.name = test_ensemble", "ensemble.name = a b", ":19: ensemble.name: expected a C identifier of at most 127 characters"},
        {"ensemble.description = ", "ensemble.description = \\x00", ":20: ensemble.description: bad escape or longer than 511 bytes"},
        {"ensemble.samples = 10", "ensemble.samples = 1000000001", ":21: ensemble.samples: expected an integer in 1 .. 1000000000"},
        {"ensemble.seed = 7", "ensemble.seed = -7", ":22: ensemble.seed: expected an integer in 0 .. 9223372036854775807"},
        {"ensemble.vary.inertia.1 = normal relative -0x1.eb851eb851eb8p-6", "ensemble.vary.inertia.1 = normal relative 0x1p-9",
         ":23: ensemble.vary.inertia.1: require lo <= 0 <= hi (the normal has mean 0: an offset from the base value)"},
        {"0x1.47ae147ae147bp-7\n", "-0x1.47ae147ae147bp-7\n", ":23: ensemble.vary.inertia.1: require sd > 0"},
        {"ensemble.vary.inertia.2 = fixed absolute", "ensemble.vary.inertia.2 = fixed absolute 1", ":24: ensemble.vary.inertia.2: fixed takes no parameters"},
        {"ensemble.vary.pi.1 = uniform absolute -0x1.999999999999ap-5 0x1.999999999999ap-5",
         "ensemble.vary.pi.1 = uniform absolute 0x1.999999999999ap-5 -0x1.999999999999ap-5", ":29: ensemble.vary.pi.1: require lo < hi"},
        {"list absolute 3 ", "list absolute 4 ", ":28: ensemble.vary.gains.3: expected a count of 1 to 1000 and that many finite numbers"},
        {"ensemble.vary.pi.2 = fixed absolute", "ensemble.vary.pi.2 = gamma absolute", ":30: ensemble.vary.pi.2: unknown distribution, expected fixed, uniform, normal or list"},
        {"ensemble.dynamics = exact_flow", "ensemble.dynamics = rk45", ":36: ensemble.dynamics: unknown stepper"},
        {"ensemble.every = 16", "ensemble.every = 7", ":38: ensemble.every: t_end / dt = 240 steps is not a multiple of every = 7"},
        {"ensemble.quantities = pi1 pi2 pi3 angle dH dK", "ensemble.quantities = pi1 pi1", ":39: ensemble.quantities: a quantity named twice"},
        {"ensemble.attitude = magnus4", "ensemble.attitude = none",
         ":39: ensemble.quantities: \"angle\" needs an attitude method (ensemble.attitude)"},
        {"ensemble.target = 0x0p+0 0x0p+0 0x0p+0 0x1p+0", "ensemble.target = 0 0 0 0", ":40: ensemble.target: require a nonzero quaternion"},
        {"ensemble.percentiles = 0x0p+0 0x1.4p+3", "ensemble.percentiles = 0x1.4p+3 0x0p+0", ":41: ensemble.percentiles: require increasing percentiles"},
        {"ensemble.percentiles = 0x0p+0", "ensemble.percentiles = 101", ":41: ensemble.percentiles: expected percentiles in [0, 100]"},
        {"ensemble.write_final = 1", "ensemble.write_final = yes", ":44: ensemble.write_final: expected 0 or 1"},
        {"ensemble.write_final = 1", "ensemble.write_final = 1\nensemble.write_final = 1", ":45: ensemble.write_final: given twice"},
        {"ensemble.write_final = 1", "ensemble.colour = 1", ":44: ensemble.colour: unknown key"},
        {"ensemble.write_final = 1\n", "", ": ensemble.write_final: missing (the file is not complete: write it again with sok3gen --resolve)"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char *bad = replace(gen.out, cases[i].from, cases[i].to), want[PROC_PATH_LEN + 1024];
        write_text(resolved, bad);
        free(bad);
        snprintf(want, sizeof want, "%s%s\n", resolved, cases[i].message);
        char out[PROC_PATH_LEN], name[32];
        snprintf(name, sizeof name, "never-%zu", i);
        workdir_path(out, name);
        struct proc_output o = sok3("ensemble", resolved, "--out", out, NULL);
        cr_expect_eq(o.status, 2, "case %zu: status %d", i, o.status);
        cr_expect_str_eq(o.err, want, "case %zu", i);
        struct stat st;
        cr_expect_neq(stat(out, &st), 0, "case %zu: %s was created", i, out);
        proc_output_free(&o);
    }
    /* the name was a path out of DIR's parent: refused before anything is made, without --out too */
    char *bad = replace(gen.out, "ensemble.name = test_ensemble", "ensemble.name = ../../escaped"), sub[PROC_PATH_LEN];
    write_text(resolved, bad);
    free(bad);
    workdir_path(sub, "a");
    cr_assert_eq(mkdir(sub, 0700), 0);
    const char *const argv[] = {SOK3_CLI_PATH, "ensemble", resolved, NULL};
    struct proc_output o = proc_run_in(sub, argv);
    cr_expect_eq(o.status, 2, "%s", o.err);
    char made[2 * PROC_PATH_LEN];
    snprintf(made, sizeof made, "%s/out", sub);
    cr_expect_neq(access(made, F_OK), 0, "%s was made", made);
    workdir_path(made, "escaped");
    cr_expect_neq(access(made, F_OK), 0, "%s was made", made);
    proc_output_free(&o);
    proc_output_free(&gen);
}

/* Every ensemble sok3gen resolves, sok3 ensemble reads: a description of 511 control bytes is 2044
 * bytes of escapes in the resolved text (the reader once took it for "too long"). */
Test(ensemble, the_longest_description_runs, .init = workdir_make, .fini = workdir_remove)
{
    static char extra[8192];
    char *p = extra + sprintf(extra, "description = \"");
    for (int i = 0; i < 511; ++i) p += sprintf(p, "\\u0001");
    sprintf(p, "\"\n");
    ensemble_file("e.toml", 10, extra);
    run_ok("e.toml", "out", "1");
}

/* ---- checkpoint and resume ---- */

/* The files of two runs are the same bytes (with the samples' files when `samples`). */
static void same_files(const char *a_dir, const char *b_dir, int samples, const char *what)
{
    static const char *const files[] = {"statistics.csv", "failures.csv", "final.csv", "hist.csv", "samples.csv", "states.csv"};
    for (int f = 0; f < (samples ? 6 : 4); ++f) {
        char *a = out_file(a_dir, files[f]), *b = out_file(b_dir, files[f]);
        cr_expect_str_eq(b, a, "%s %s differs", files[f], what);
        free(a);
        free(b);
    }
}

#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* 1 if DIR has an entry whose name begins with prefix */
static int has_entry(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    int found = 0;
    for (struct dirent *en; d && !found && (en = readdir(d));) found = strncmp(en->d_name, prefix, strlen(prefix)) == 0;
    if (d) closedir(d);
    return found;
}

/* Starts sok3 ensemble FILE --out DIR --chunk CHUNK --threads 2, waits until `path` (under DIR)
 * exists, or with prefix set an entry of DIR begins with it, sends sig, and returns the exit status
 * (-signal when it was killed); what: the moment waited for, for the messages. */
static int signalled_run(const char *file, const char *dir, const char *chunk, const char *path, int prefix, int sig,
                         const char *what)
{
    fflush(NULL);
    pid_t pid = fork();
    cr_assert_neq(pid, -1);
    if (pid == 0) {
        int null = open("/dev/null", O_RDWR);
        dup2(null, 0), dup2(null, 1), dup2(null, 2);
        execl(SOK3_CLI_PATH, SOK3_CLI_PATH, "ensemble", file, "--out", dir, "--chunk", chunk, "--threads", "2", (char *)NULL);
        _exit(127);
    }
    char full[2 * PROC_PATH_LEN];
    snprintf(full, sizeof full, "%s/%s", dir, path);
    const struct timespec us = {0, 100000};
    int status = 0;
    for (int waited = 0; prefix ? !has_entry(dir, path) : access(full, F_OK) != 0; ++waited) {
        cr_assert_lt(waited, 600000, "%s: not in 60 s", what);
        if (waitpid(pid, &status, WNOHANG) == pid) cr_assert_fail("the run ended before %s (status %d)", what, status);
        nanosleep(&us, NULL);
    }
    kill(pid, sig);
    cr_assert_eq(waitpid(pid, &status, 0), pid);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

/* sok3 ensemble FILE --out DIR --chunk 50 --threads 2 sent sig once `chunks` chunk files are in
 * DIR/.checkpoint */
static int interrupted_run(const char *file, const char *dir, int chunks, int sig)
{
    char last[64], what[64];
    snprintf(last, sizeof last, ".checkpoint/chunk-%08d.bin", chunks - 1);
    snprintf(what, sizeof what, "%d chunks", chunks);
    return signalled_run(file, dir, "50", last, 0, sig, what);
}

/* A run stopped by SIGTERM (it finishes its chunk, says how to resume, writes no output) or killed
 * (SIGKILL: whatever it was doing), then run again with the same command, gives the files of an
 * uninterrupted run byte for byte; the checkpoint is gone after it. */
Test(ensemble, a_resumed_run_equals_an_uninterrupted_one, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 1000, dispersion);
    run_ok("e.toml", "whole", "2");
    char in[PROC_PATH_LEN], whole[PROC_PATH_LEN];
    workdir_path(in, "e.toml");
    workdir_path(whole, "whole");
    static const int sigs[] = {SIGTERM, SIGKILL};
    static const char *const dirs[] = {"term", "kill"};
    for (int i = 0; i < 2; ++i) {
        char dir[PROC_PATH_LEN], stats[2 * PROC_PATH_LEN], cp[2 * PROC_PATH_LEN];
        workdir_path(dir, dirs[i]);
        const int rc = interrupted_run(in, dir, 3, sigs[i]);
        if (sigs[i] == SIGTERM) cr_expect_eq(rc, 128 + SIGTERM, "SIGTERM: status %d", rc);
        else cr_expect_eq(rc, -SIGKILL, "SIGKILL: status %d", rc);
        snprintf(stats, sizeof stats, "%s/statistics.csv", dir);
        cr_expect_neq(access(stats, F_OK), 0, "%s: an interrupted run wrote statistics.csv", dirs[i]);
        struct proc_output o = sok3("ensemble", in, "--out", dir, "--chunk", "50", "--threads", "1", NULL);
        cr_assert_eq(o.status, 0, "resume after %s: %s", dirs[i], o.err);
        cr_expect(strstr(o.err, "some chunks resumed") != NULL, "%s", o.err);
        proc_output_free(&o);
        static const char *const files[] = {"statistics.csv", "failures.csv", "samples.csv", "states.csv", "final.csv"};
        for (int f = 0; f < 5; ++f) {
            char *a = out_file(whole, files[f]), *b = out_file(dir, files[f]);
            cr_expect_str_eq(b, a, "%s after %s differs from the uninterrupted run", files[f], dirs[i]);
            free(a);
            free(b);
        }
        snprintf(cp, sizeof cp, "%s/.checkpoint", dir);
        cr_expect_neq(access(cp, F_OK), 0, "%s: the checkpoint is still there", dirs[i]);
    }
}

/* The checkpoint chunks' hash (apps/sok3/ensemble_hash.c, written from the specification) is
 * libxxhash's XXH64: every length 0 .. 1100 (every tail and stripe count) at every alignment 0 .. 7,
 * with random bytes and seeds, and the empty input. */
Test(ensemble, the_chunk_hash_is_libxxhash_s_xxh64)
{
    static unsigned char buf[1100 + 8];
    uint64_t g = 0x5eed;
    for (size_t i = 0; i < sizeof buf; ++i) buf[i] = (unsigned char)(sok3_rng_next(&g) >> 56);
    long differ = 0;
    for (size_t len = 0; len <= 1100; ++len)
        for (size_t at = 0; at < 8; ++at) {
            const uint64_t seed = at ? sok3_rng_next(&g) : 0;
            differ += ensemble_xxh64(buf + at, len, seed) != (uint64_t)XXH64(buf + at, len, (XXH64_hash_t)seed);
        }
    cr_expect_eq(differ, 0, "%ld of %d hashes differ from libxxhash's", differ, 1101 * 8);
    cr_expect_eq(ensemble_xxh64(NULL, 0, 0), (uint64_t)XXH64(NULL, 0, 0));
}

/* The values are kept chunk by chunk, column by column in a chunk (apps/sok3/ensemble.c, geom_at):
 * --chunk changes no byte of the files, for chunks of one sample, of 13 (a lane group and a part of
 * one, samples that failed among them) and of all, for the lanes of the exact flow and Lewis-Simo and
 * the single samples of Munthe-Kaas. */
Test(ensemble, the_chunk_size_changes_no_byte, .init = workdir_make, .fini = workdir_remove)
{
    static const sok3_stepper *const dyn[] = {&sok3_exact_flow, &sok3_lewis_simo, &sok3_munthe_kaas};
    static const sok3_attitude_method *const am[] = {&sok3_attitude_magnus4, &sok3_attitude_akw_exp, &sok3_attitude_hairer};
    static const char *const chunks[] = {"4096", "1", "13"};
    static const char *const files[] = {"statistics.csv", "failures.csv", "samples.csv", "states.csv", "final.csv", "hist.csv"};
    for (int d = 0; d < 3; ++d) {
        ensemble_file("e.toml", 203, dispersion_with(dyn[d]->name, am[d]->name, blowup_gains));
        char in[PROC_PATH_LEN], dir[3][PROC_PATH_LEN];
        workdir_path(in, "e.toml");
        for (int c = 0; c < 3; ++c) {
            char name[64];
            snprintf(name, sizeof name, "%s-%s", dyn[d]->name, chunks[c]);
            workdir_path(dir[c], name);
            struct proc_output o = sok3("ensemble", in, "--out", dir[c], "--chunk", chunks[c], "--threads", "2", NULL);
            cr_assert_eq(o.status, 0, "%s --chunk %s: %s", dyn[d]->name, chunks[c], o.err);
            proc_output_free(&o);
        }
        char *fail = out_file(dir[0], "failures.csv");
        cr_expect(strchr(strchr(fail, '\n') + 1, '\n') != NULL, "%s: no sample failed: %s", dyn[d]->name, fail);
        free(fail);
        for (int f = 0; f < 6; ++f) {
            char *a = out_file(dir[0], files[f]);
            for (int c = 1; c < 3; ++c) {
                char *b = out_file(dir[c], files[f]);
                cr_expect_str_eq(b, a, "%s: %s with --chunk %s differs from --chunk %s", dyn[d]->name, files[f], chunks[c],
                                 chunks[0]);
                free(b);
            }
            free(a);
        }
    }
}

/* A checkpoint of another ensemble in DIR is refused (exit 2), not mixed in. */
Test(ensemble, a_checkpoint_of_another_ensemble_is_refused, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("a.toml", 1000, dispersion);
    ensemble_file("b.toml", 999, dispersion);
    char a[PROC_PATH_LEN], b[PROC_PATH_LEN], dir[PROC_PATH_LEN];
    workdir_path(a, "a.toml");
    workdir_path(b, "b.toml");
    workdir_path(dir, "out");
    cr_assert_eq(interrupted_run(a, dir, 2, SIGTERM), 128 + SIGTERM);
    struct proc_output o = sok3("ensemble", b, "--out", dir, NULL);
    cr_expect_eq(o.status, 2);
    char want[2 * PROC_PATH_LEN];
    snprintf(want, sizeof want,
             "sok3 ensemble: %s/.checkpoint: a checkpoint of another ensemble (or of another version of this one): remove "
             "it, or write into another --out DIR\n",
             dir);
    cr_expect_str_eq(o.err, want);
    proc_output_free(&o);
}

/* The checkpoint is of the ensemble, not of the file's name: a byte-identical copy under another
 * name and folder resumes it, and so does the resolved text of that copy (whose first line names
 * the copy); the files equal those of an uninterrupted run. */
Test(ensemble, a_copy_of_the_file_resumes_its_checkpoint, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 1000, dispersion);
    run_ok("e.toml", "whole", "2");
    char in[PROC_PATH_LEN], sub[PROC_PATH_LEN], copy[PROC_PATH_LEN], resolved[PROC_PATH_LEN], whole[PROC_PATH_LEN];
    workdir_path(in, "e.toml");
    workdir_path(whole, "whole");
    workdir_path(sub, "elsewhere");
    workdir_path(copy, "elsewhere/copy.toml");
    workdir_path(resolved, "elsewhere/copy.resolved");
    cr_assert_eq(mkdir(sub, 0700), 0);
    char *text = read_text(in);
    write_text(copy, text);
    free(text);
    struct proc_output gen = proc_runl(SOK3GEN_PATH, "--resolve", copy, NULL);
    cr_assert_eq(gen.status, 0, "%s", gen.err);
    cr_assert(strstr(gen.out, "--resolve copy.toml\n") != NULL, "%s", gen.out);
    write_text(resolved, gen.out);
    proc_output_free(&gen);
    const char *const by[] = {copy, resolved}, *const dirs[] = {"by-copy", "by-resolved"};
    for (int i = 0; i < 2; ++i) {
        char dir[PROC_PATH_LEN];
        workdir_path(dir, dirs[i]);
        cr_assert_eq(interrupted_run(in, dir, 2, SIGTERM), 128 + SIGTERM);
        struct proc_output o = sok3("ensemble", by[i], "--out", dir, "--chunk", "50", NULL);
        cr_assert_eq(o.status, 0, "resumed by %s: %s", by[i], o.err);
        cr_expect(strstr(o.err, "some chunks resumed") != NULL, "%s", o.err);
        proc_output_free(&o);
        same_files(whole, dir, 1, dirs[i]);
    }
}

/* Chunk 0 of DIR's checkpoint with byte `at` (from the end when negative) set to c. */
static void chunk_poke(const char *dir, long at, int c)
{
    char chunk[2 * PROC_PATH_LEN];
    snprintf(chunk, sizeof chunk, "%s/.checkpoint/chunk-%08d.bin", dir, 0);
    FILE *f = fopen(chunk, "r+b");
    cr_assert_not_null(f);
    cr_assert_eq(fseek(f, at, at < 0 ? SEEK_END : SEEK_SET), 0);
    cr_assert_eq(fputc(c, f), c);
    cr_assert_eq(fclose(f), 0);
}

/* A checkpoint chunk of an older layout ("sok3 chunk 1"; "sok3 chunk 2", without the hash) is named
 * as another version's, and one of another --chunk says so: each a one-line refusal, exit 2 (the
 * user's to settle), no output written. */
Test(ensemble, an_old_checkpoint_chunk_is_named_so, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 1000, dispersion);
    char in[PROC_PATH_LEN], dir[PROC_PATH_LEN];
    workdir_path(in, "e.toml");
    for (int kind = 0; kind < 3; ++kind) {
        workdir_path(dir, kind == 2 ? "resized" : kind ? "version2" : "version1");
        cr_assert_eq(interrupted_run(in, dir, 2, SIGTERM), 128 + SIGTERM);
        char chunk[2 * PROC_PATH_LEN], stats[2 * PROC_PATH_LEN], want[4 * PROC_PATH_LEN];
        snprintf(chunk, sizeof chunk, "%s/.checkpoint/chunk-%08d.bin", dir, 0);
        if (kind < 2) chunk_poke(dir, 11, kind ? '2' : '1'); /* "sok3 chunk 3" -> "sok3 chunk 1", "sok3 chunk 2" */
        struct proc_output o = sok3("ensemble", in, "--out", dir, "--chunk", kind == 2 ? "40" : "50", NULL);
        cr_expect_eq(o.status, 2, "%s", o.err);
        if (kind == 2)
            snprintf(want, sizeof want,
                     "sok3 ensemble: %s: a checkpoint chunk of 50 samples, where this run's chunks have 40: the --chunk of "
                     "the interrupted run resumes it\n",
                     chunk);
        else
            snprintf(want, sizeof want,
                     "sok3 ensemble: %s: a checkpoint chunk of another version of sok3 (\"sok3 chunk %d\", this one writes "
                     "\"sok3 chunk 3\"): remove the checkpoint folder to start again\n",
                     chunk, kind + 1);
        cr_expect_str_eq(o.err, want);
        snprintf(stats, sizeof stats, "%s/statistics.csv", dir);
        cr_expect_neq(access(stats, F_OK), 0, "statistics.csv written after a refused chunk");
        proc_output_free(&o);
    }
}

/* A damaged checkpoint chunk (one byte of its values changed, its header's index changed, cut short)
 * is found by its hash, header or size and computed again (the samples are drawn from their index:
 * the same values), with one line naming it: the files equal an uninterrupted run's byte for byte. */
Test(ensemble, a_damaged_checkpoint_chunk_is_computed_again, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 1000, dispersion);
    run_ok("e.toml", "whole", "2");
    char in[PROC_PATH_LEN], whole[PROC_PATH_LEN];
    workdir_path(in, "e.toml");
    workdir_path(whole, "whole");
    static const char *const dirs[] = {"value", "header", "short"};
    static const char *const why[] = {"its statuses and values do not match their hash", "its header is not this chunk's",
                                      "its size is not this chunk's"};
    for (int kind = 0; kind < 3; ++kind) {
        char dir[PROC_PATH_LEN], chunk[2 * PROC_PATH_LEN], want[4 * PROC_PATH_LEN];
        workdir_path(dir, dirs[kind]);
        cr_assert_eq(interrupted_run(in, dir, 2, SIGTERM), 128 + SIGTERM);
        snprintf(chunk, sizeof chunk, "%s/.checkpoint/chunk-%08d.bin", dir, 0);
        if (kind == 0) {
            size_t n;
            char *bytes = read_bytes(chunk, &n);
            chunk_poke(dir, -1000, (unsigned char)bytes[n - 1000] ^ 0x10); /* a bit of a value */
            free(bytes);
        } else if (kind == 1) {
            chunk_poke(dir, 16, 7); /* the index: 7, not 0 */
        } else {
            cr_assert_eq(truncate(chunk, 40), 0);
        }
        struct proc_output o = sok3("ensemble", in, "--out", dir, "--chunk", "50", NULL);
        cr_expect_eq(o.status, 0, "%s: %s", dirs[kind], o.err);
        snprintf(want, sizeof want, "sok3 ensemble: %s: a damaged checkpoint chunk (%s): it is computed again\n", chunk, why[kind]);
        cr_expect(strncmp(o.err, want, strlen(want)) == 0, "%s", o.err);
        proc_output_free(&o);
        same_files(whole, dir, 1, dirs[kind]);
    }
}

/* output.final = false: no final.csv (10^9 rows would be rank 0's to write); hist.csv, counted by
 * the ranks from the values they hold, and the other files are those of a run that writes it. */
Test(ensemble, without_final_csv_the_other_files_are_the_same, .init = workdir_make, .fini = workdir_remove)
{
    char text[4096], *gains;
    snprintf(text, sizeof text, "%s", dispersion);
    strcpy(strstr(text, "samples = true\n"), "samples = false\n");
    /* blowing-up bodies: failures.csv has counts, counted by the ranks */
    gains = strstr(text, "gains = ");
    const char *rest = strchr(gains, '\n');
    char tail[2048];
    snprintf(tail, sizeof tail, "%s", rest);
    snprintf(gains, sizeof text - (size_t)(gains - text), "%s%s", blowup_gains, tail);
    ensemble_file("with.toml", 500, text);
    strcat(text, "final = false\n");
    ensemble_file("without.toml", 500, text);
    run_ok("with.toml", "with", "2");
    run_ok("without.toml", "without", "2");
    char with[PROC_PATH_LEN], without[PROC_PATH_LEN], path[2 * PROC_PATH_LEN];
    workdir_path(with, "with");
    workdir_path(without, "without");
    static const char *const files[] = {"statistics.csv", "failures.csv", "hist.csv"};
    for (int f = 0; f < 3; ++f) {
        char *a = out_file(with, files[f]), *b = out_file(without, files[f]);
        cr_expect_str_eq(b, a, "%s differs without final.csv", files[f]);
        free(a);
        free(b);
    }
    snprintf(path, sizeof path, "%s/final.csv", without);
    cr_expect_neq(access(path, F_OK), 0, "final.csv written with output.final = false");
    char *fails = out_file(without, "failures.csv");
    cr_expect(strstr(fails, "\n\"") != NULL, "no failure counted: %s", fails);
    free(fails);
#ifdef SOK3_MPIEXEC
    char in[PROC_PATH_LEN], np2[PROC_PATH_LEN];
    workdir_path(in, "without.toml");
    workdir_path(np2, "np2");
    struct proc_output o = proc_runl(SOK3_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", "2", SOK3_CLI_PATH,
                                     "ensemble", in, "--out", np2, "--chunk", "64", "--threads", "1", NULL);
    cr_assert_eq(o.status, 0, "mpirun -np 2: %s", o.err);
    proc_output_free(&o);
    for (int f = 0; f < 3; ++f) {
        char *a = out_file(with, files[f]), *b = out_file(np2, files[f]);
        cr_expect_str_eq(b, a, "%s differs without final.csv on 2 ranks", files[f]);
        free(a);
        free(b);
    }
#endif
}

/* Beyond its memory (--memory here) a run without output.samples keeps the values in the checkpoint
 * on disk and the statistics read them from there: the same bytes as a run in memory, for a fresh run
 * and for a resumed one; a run whose values fit neither way is refused with its sizes. */
Test(ensemble, values_kept_on_disk_give_the_same_bytes, .init = workdir_make, .fini = workdir_remove)
{
    char text[4096];
    snprintf(text, sizeof text, "%s", dispersion);
    memcpy(strstr(text, "every = 16\n"), "every =  2\n", 11);             /* (121 outputs) */
    strcpy(strstr(text, "samples = true\n"), "samples = false\n"); /* (its last line) */
    ensemble_file("d.toml", 4000, text);
    char in[PROC_PATH_LEN], mem[PROC_PATH_LEN];
    workdir_path(in, "d.toml");
    run_ok("d.toml", "memory", "2");
    workdir_path(mem, "memory");
    for (int resumed = 0; resumed < 2; ++resumed) {
        char dir[PROC_PATH_LEN];
        workdir_path(dir, resumed ? "disk-resumed" : "disk");
        if (resumed) cr_assert_eq(interrupted_run(in, dir, 7, SIGTERM), 128 + SIGTERM);
        struct proc_output o = sok3("ensemble", in, "--out", dir, "--chunk", "50", "--threads", "2", "--memory", "16M", NULL);
        cr_assert_eq(o.status, 0, "--memory 16M: status %d: %s", o.status, o.err);
        cr_expect(strstr(o.err, ", the values kept on disk") != NULL, "%s", o.err);
        proc_output_free(&o);
        same_files(mem, dir, 0, resumed ? "with the values on disk, resumed" : "with the values on disk");
    }
    char dir[PROC_PATH_LEN];
    workdir_path(dir, "refused");
    struct proc_output o = sok3("ensemble", in, "--out", dir, "--memory", "1M", NULL);
    cr_expect_eq(o.status, 2, "%s", o.err);
    cr_expect(strstr(o.err, "more than --memory (0.00105 GB) (with the values on disk still") != NULL, "%s", o.err);
    cr_expect_neq(access(dir, F_OK), 0, "a refused run made %s", dir);
    proc_output_free(&o);
    static const char *const bad[] = {"5X", "0.5M", "nanG", "-1G", "", "1e6T"};
    static const char *const why[] = {"expected a number of bytes, with an optional suffix K, M, G or T (powers of 1024)",
                                      "less than 1M, the least a run is given", "more than 10^18 bytes"};
    static const int which[] = {0, 1, 0, 1, 0, 2};
    for (int i = 0; i < 6; ++i) {
        o = sok3("ensemble", in, "--out", dir, "--memory", bad[i], NULL);
        char want[256];
        snprintf(want, sizeof want, "sok3 ensemble: --memory %s: %s\n", bad[i], why[which[i]]);
        cr_expect_eq(o.status, 2, "--memory %s: %s", bad[i], o.err);
        cr_expect_str_eq(o.err, want);
        cr_expect_neq(access(dir, F_OK), 0, "--memory %s made %s", bad[i], dir);
        proc_output_free(&o);
    }
    /* 10^8 samples of 241 outputs: 1.2 TB of values, on this machine neither in memory nor on disk */
    char huge[PROC_PATH_LEN];
    workdir_path(huge, "huge.toml");
    memcpy(strstr(text, "every =  2\n"), "every =  1\n", 11);
    ensemble_file("huge.toml", 100000000, text);
    o = sok3("ensemble", huge, "--out", dir, NULL);
    cr_expect_eq(o.status, 2, "%s", o.err);
    cr_expect(strstr(o.err, "the checkpoint needs 1.16e+03 GB for the chunks still to run (the values are kept there)") ||
                  strstr(o.err, "more than 3/4 of this machine's memory"),
              "%s", o.err);
    cr_expect_neq(access(dir, F_OK), 0, "a refused run made %s", dir);
    proc_output_free(&o);
}

/* ---- a file system that fills ---- */

static char full_mnt[PROC_PATH_LEN]; /* the tmpfs of the test below, unmounted by its fini */

static void full_fini(void)
{
    if (*full_mnt) umount2(full_mnt, MNT_DETACH);
    workdir_remove();
}

/* The names in dir other than the checkpoint (.checkpoint), one per line */
static void names_but_checkpoint(const char *dir, char *out, size_t size)
{
    *out = '\0';
    DIR *d = opendir(dir);
    cr_assert_not_null(d, "%s: %s", dir, strerror(errno));
    for (struct dirent *en; (en = readdir(d));)
        if (strcmp(en->d_name, ".") && strcmp(en->d_name, "..") && strcmp(en->d_name, ".checkpoint"))
            snprintf(out + strlen(out), size - strlen(out), "%s\n", en->d_name);
    closedir(d);
}

/* A run that failed writing its files (o, freed here): exit 1, why in its message, the closing
 * line, and nothing in DIR but the checkpoint and `left` */
static void no_file_written(struct proc_output *o, const char *why, const char *dir, const char *left)
{
    char names[4096];
    cr_expect_eq(o->status, 1, "status %d: %s", o->status, o->err);
    cr_expect(strstr(o->err, why) != NULL, "%s", o->err);
    cr_expect(strstr(o->err, "out: no file written; the checkpoint is kept in ") != NULL, "%s", o->err);
    proc_output_free(o);
    names_but_checkpoint(dir, names, sizeof names);
    cr_expect_str_eq(names, left, "left in DIR by the run that could not write its files");
}

/* On a tmpfs of a set size (mounted here, so root only): a run whose checkpoint needs more room
 * than is free is refused up front (exit 2, DIR not made); one whose checkpoint fits with 64 kB to
 * spare, so that its files do not, fails when it writes them ("No space left on device", exit 1),
 * leaves none of them and no temporary folder in DIR, and keeps its checkpoint: the same command
 * with room again (the tmpfs remounted larger, its files kept) resumes it into the files of a run
 * elsewhere, byte for byte. */
Test(ensemble, a_full_file_system_leaves_no_half_written_file, .init = workdir_make, .fini = full_fini)
{
    char text[4096];
    snprintf(text, sizeof text, "%s", dispersion);
    strcpy(strstr(text, "samples = true\n"), "samples = false\n"); /* (its last line) */
    ensemble_file("full.toml", 2000, text);
    run_ok("full.toml", "reference", "2");
    char in[PROC_PATH_LEN], ref[PROC_PATH_LEN], dir[2 * PROC_PATH_LEN], opt[64];
    workdir_path(in, "full.toml");
    workdir_path(ref, "reference");
    workdir_path(full_mnt, "mnt");
    cr_assert_eq(mkdir(full_mnt, 0700), 0);
    if (geteuid() != 0 || mount("tmpfs", full_mnt, "tmpfs", 0, "size=128k") != 0) {
        *full_mnt = '\0';
        proc_skip_unless_strict("cannot mount a tmpfs (that needs root): a full file system is not tested");
    }
    snprintf(dir, sizeof dir, "%s/out", full_mnt);
    struct proc_output o = sok3("ensemble", in, "--out", dir, "--chunk", "256", NULL);
    cr_expect_eq(o.status, 2, "the checkpoint does not fit: status %d: %s", o.status, o.err);
    const char *at = strstr(o.err, "the checkpoint needs ");
    double need = 0;
    cr_assert(at && sscanf(at, "the checkpoint needs %lf GB for the chunks still to run, and", &need) == 1, "%s", o.err);
    cr_expect_neq(access(dir, F_OK), 0, "a refused run made %s", dir);
    proc_output_free(&o);
    /* room for the checkpoint (its files' last pages included) and 64 kB */
    snprintf(opt, sizeof opt, "size=%ldk", (long)(need * 1e9 / 1024) + 8 * 4 + 64);
    cr_assert_eq(mount("tmpfs", full_mnt, "tmpfs", MS_REMOUNT, opt), 0, "remount %s: %s", opt, strerror(errno));
    o = sok3("ensemble", in, "--out", dir, "--chunk", "256", NULL);
    no_file_written(&o, "No space left on device", dir, "");
    cr_assert_eq(mount("tmpfs", full_mnt, "tmpfs", MS_REMOUNT, "size=64m"), 0, "remount: %s", strerror(errno));
    o = sok3("ensemble", in, "--out", dir, "--chunk", "256", NULL);
    cr_assert_eq(o.status, 0, "with room again: status %d: %s", o.status, o.err);
    cr_expect(strstr(o.err, ", some chunks resumed") != NULL, "%s", o.err);
    proc_output_free(&o);
    same_files(ref, dir, 0, "resumed after the file system had filled");
}

/* A file that cannot take its place in DIR (failures.csv is a folder there, which a rename cannot
 * replace) fails the run after statistics.csv was renamed in: that one is removed again, so DIR has
 * none of the run's files, and the checkpoint is kept (exit 1, the file named). */
Test(ensemble, a_file_that_cannot_be_renamed_in_leaves_none, .init = workdir_make, .fini = workdir_remove)
{
    char text[4096], in[PROC_PATH_LEN], dir[PROC_PATH_LEN], sub[2 * PROC_PATH_LEN];
    snprintf(text, sizeof text, "%s", dispersion);
    strcpy(strstr(text, "samples = true\n"), "samples = false\n"); /* (its last line) */
    ensemble_file("r.toml", 300, text);
    workdir_path(in, "r.toml");
    workdir_path(dir, "out");
    cr_assert_eq(mkdir(dir, 0700), 0);
    snprintf(sub, sizeof sub, "%s/failures.csv", dir);
    cr_assert_eq(mkdir(sub, 0700), 0);
    snprintf(sub, sizeof sub, "%s/failures.csv/x", dir);
    write_text(sub, "x\n");
    struct proc_output o = sok3("ensemble", in, "--out", dir, NULL);
    no_file_written(&o, "/failures.csv: exists and is not a regular file; nothing was replaced", dir, "failures.csv\n");
}

/* DIR's names and files, but the checkpoint (which a run keeps until its files are in), each name
 * and its bytes: the state of DIR a run leaves when it fails or is stopped */
static char *dir_state(const char *dir)
{
    char names[4096];
    names_but_checkpoint(dir, names, sizeof names);
    size_t size = strlen(names) + 1;
    char *all = malloc(size);
    cr_assert_not_null(all);
    strcpy(all, names);
    for (char *n = names, *nl; (nl = strchr(n, '\n')); n = nl + 1) {
        *nl = '\0';
        char path[2 * PROC_PATH_LEN];
        snprintf(path, sizeof path, "%s/%s", dir, n);
        struct stat st;
        if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) continue;
        char *text = read_text(path);
        all = realloc(all, size += strlen(n) + strlen(text) + 2);
        cr_assert_not_null(all);
        strcat(strcat(strcat(all, n), "\n"), text);
        free(text);
    }
    return all;
}

/* sok3 ensemble FILE --out DIR sent sig as soon as its output phase has begun (DIR/.tmp-* is there:
 * the integration and statistics are done, the figures and files being written) */
static int stopped_in_output(const char *file, const char *dir, int sig)
{
    return signalled_run(file, dir, "4096", ".tmp-", 1, sig, "its output phase");
}

/* The output phase is a transaction over DIR (apps/sok3/ensemble.c, output_transaction; the figures
 * take long enough that the signal lands inside it). In a DIR that holds an earlier run's output
 * (of another ensemble, one quantity and no attitude):
 *   - SIGINT once the output phase has begun: exit 130, DIR exactly as it was (no temporary
 *     folder, no lock), the checkpoint complete;
 *   - SIGKILL there: DIR's files as they were (the temporary folder is left);
 *   - the same command then cleans that folder up and writes the uninterrupted run's files byte for
 *     byte, and nothing else is left;
 *   - the first ensemble run into DIR again leaves only its own files (the other run's figures and
 *     samples are removed), equal to a run into an empty DIR;
 *   - a run whose file cannot be renamed in (a folder in its way) changes no file of DIR. */
Test(ensemble, the_output_replaces_an_earlier_runs_as_a_whole, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 2000, dispersion);
    ensemble_file("one.toml", 300,
                  "[vary]\npi = [{ dist = \"uniform\", lo = \"-0.05\", hi = \"0.05\" }, {}, {}]\n[run]\n"
                  "dynamics = \"exact_flow\"\nattitude = \"none\"\n[statistics]\nquantities = [\"pi1\"]\n");
    run_ok("e.toml", "whole", "2");
    run_ok("one.toml", "alone", "2");
    run_ok("one.toml", "d", "2");
    char in[PROC_PATH_LEN], dir[PROC_PATH_LEN], whole[PROC_PATH_LEN], alone[PROC_PATH_LEN];
    workdir_path(in, "e.toml");
    workdir_path(dir, "d");
    workdir_path(whole, "whole");
    workdir_path(alone, "alone");
    char *earlier = dir_state(dir), *ref = dir_state(whole), *ref_one = dir_state(alone);
    cr_expect_str_eq(earlier, ref_one, "a run into a new DIR");

    int rc = stopped_in_output(in, dir, SIGINT);
    cr_expect_eq(rc, 128 + SIGINT, "SIGINT in the output phase: status %d", rc);
    char *now = dir_state(dir);
    cr_expect_str_eq(now, earlier, "DIR after SIGINT in the output phase");
    free(now);

    rc = stopped_in_output(in, dir, SIGKILL);
    cr_expect_eq(rc, -SIGKILL, "status %d", rc);
    cr_expect(has_entry(dir, ".tmp-"), "a run killed in its output phase leaves its temporary folder");
    struct proc_output o = sok3("ensemble", in, "--out", dir, "--threads", "1", NULL);
    cr_assert_eq(o.status, 0, "after SIGKILL: %s", o.err);
    proc_output_free(&o);
    now = dir_state(dir);
    cr_expect_str_eq(now, ref, "DIR after the run that followed the killed one");
    free(now);
    cr_expect(!has_entry(dir, ".tmp-") && !has_entry(dir, ".lock") && !has_entry(dir, ".checkpoint"),
              "a temporary folder, the lock or the checkpoint left");

    run_ok("one.toml", "d", "1");
    now = dir_state(dir);
    cr_expect_str_eq(now, ref_one, "DIR after the other ensemble ran into it again: only its files");
    free(now);

    char sub[2 * PROC_PATH_LEN];
    snprintf(sub, sizeof sub, "%s/fig_angle.png", dir); /* one of e.toml's files, not one.toml's */
    cr_assert_eq(mkdir(sub, 0700), 0);
    snprintf(sub, sizeof sub, "%s/fig_angle.png/x", dir);
    write_text(sub, "x\n");
    char *before = dir_state(dir);
    o = sok3("ensemble", in, "--out", dir, NULL);
    cr_expect_eq(o.status, 1, "status %d: %s", o.status, o.err);
    cr_expect(strstr(o.err, "fig_angle.png: exists and is not a regular file; nothing was replaced") != NULL, "%s", o.err);
    proc_output_free(&o);
    now = dir_state(dir);
    cr_expect_str_eq(now, before, "DIR after a run whose figure could not be renamed in");
    free(now), free(before), free(earlier), free(ref), free(ref_one);
}

/* What a run killed inside paper_commit leaves (its temporary folder, with a new file not yet
 * renamed in and .old-NAME hard links to DIR's earlier files): the next run removes the folder and
 * writes the uninterrupted run's files. */
Test(ensemble, a_commit_killed_midway_is_cleaned_up_by_the_next_run, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 200, dispersion);
    run_ok("e.toml", "whole", "2");
    run_ok("e.toml", "d", "2");
    char dir[PROC_PATH_LEN], whole[PROC_PATH_LEN], tmp[2 * PROC_PATH_LEN], a[3 * PROC_PATH_LEN], b[3 * PROC_PATH_LEN];
    workdir_path(dir, "d");
    workdir_path(whole, "whole");
    snprintf(tmp, sizeof tmp, "%s/.tmp-Killed", dir);
    cr_assert_eq(mkdir(tmp, 0700), 0);
    static const char *const linked[] = {"statistics.csv", "hist.csv"};
    for (int i = 0; i < 2; ++i) {
        snprintf(a, sizeof a, "%s/%s", dir, linked[i]);
        snprintf(b, sizeof b, "%s/.old-%s", tmp, linked[i]);
        cr_assert_eq(link(a, b), 0, "%s", strerror(errno));
    }
    snprintf(b, sizeof b, "%s/failures.csv", tmp);
    write_text(b, "reason,count\n");
    run_ok("e.toml", "d", "1");
    cr_expect(!has_entry(dir, ".tmp-"), "the killed commit's folder is left");
    char *now = dir_state(dir), *ref = dir_state(whole);
    cr_expect_str_eq(now, ref, "DIR after the run that followed the killed commit");
    free(now), free(ref);
}

/* A run into a DIR another run holds (its DIR/.lock locked: here by this process) is refused, exit 1,
 * the lock named, nothing written (no checkpoint). */
Test(ensemble, a_second_run_into_a_locked_folder_is_refused, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 100, dispersion);
    char in[PROC_PATH_LEN], dir[PROC_PATH_LEN], lock[2 * PROC_PATH_LEN];
    workdir_path(in, "e.toml");
    workdir_path(dir, "d");
    cr_assert_eq(mkdir(dir, 0700), 0);
    snprintf(lock, sizeof lock, "%s/.lock", dir);
    const int fd = open(lock, O_RDWR | O_CREAT, 0600);
    cr_assert_geq(fd, 0);
    struct flock l;
    memset(&l, 0, sizeof l);
    l.l_type = F_WRLCK;
    l.l_whence = SEEK_SET;
    cr_assert_eq(fcntl(fd, F_SETLK, &l), 0, "%s", strerror(errno));
    struct proc_output o = sok3("ensemble", in, "--out", dir, NULL);
    cr_expect_eq(o.status, 1, "status %d: %s", o.status, o.err);
    cr_expect(strstr(o.err, "another sok3 ensemble is writing into this folder") != NULL, "%s", o.err);
    proc_output_free(&o);
    close(fd);
    char names[4096];
    names_but_checkpoint(dir, names, sizeof names);
    cr_expect_str_eq(names, ".lock\n", "DIR of a refused run");
    char cp[2 * PROC_PATH_LEN];
    snprintf(cp, sizeof cp, "%s/.checkpoint", dir);
    cr_expect_neq(access(cp, F_OK), 0, "a refused run made a checkpoint");
}

/* A DIR that cannot be made (a name longer than the file system takes, below two new folders):
 * exit 1, the reason named, and none of the folders the run made is left. */
Test(ensemble, a_folder_that_cannot_be_made_leaves_none_of_its_parents, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("e.toml", 100, dispersion);
    char in[PROC_PATH_LEN], top[PROC_PATH_LEN], dir[PROC_PATH_LEN + 400];
    workdir_path(in, "e.toml");
    workdir_path(top, "p");
    snprintf(dir, sizeof dir, "%s/q/%0300d/r", top, 0);
    struct proc_output o = sok3("ensemble", in, "--out", dir, NULL);
    cr_expect_eq(o.status, 1, "status %d: %s", o.status, o.err);
    cr_expect(strstr(o.err, ": cannot create: File name too long") != NULL, "%s", o.err);
    proc_output_free(&o);
    cr_expect_neq(access(top, F_OK), 0, "%s: made by the run, and left", top);
}

/* Every sample outside the domain: the run succeeds (exit 0) with every file, failures.csv
 * counting them all, statistics.csv with n = 0 and empty cells, and a figure per quantity (PNG)
 * that says so. */
Test(ensemble, an_ensemble_whose_samples_all_fail_writes_its_files, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("f.toml", 100, "[vary]\ninertia = [{ dist = \"uniform\", lo = \"-10\", hi = \"-5\" }, {}, {}]\n");
    run_ok("f.toml", "d", "2");
    char dir[PROC_PATH_LEN];
    workdir_path(dir, "d");
    char *failures = out_file(dir, "failures.csv"), *stats = out_file(dir, "statistics.csv");
    cr_expect_str_eq(failures, "reason,count\n\"body: not I1 > I2 > I3 > 0\",100\n");
    cr_expect(strstr(stats, "\n0,pi1,0,,,,,,,\n") != NULL, "%.200s", stats);
    free(failures), free(stats);
    static const char *const q[] = {"pi1", "pi2", "pi3", "angle", "dH", "dK"};
    for (int i = 0; i < 6; ++i) {
        char path[2 * PROC_PATH_LEN];
        snprintf(path, sizeof path, "%s/fig_%s.png", dir, q[i]);
        FILE *f = fopen(path, "rb");
        unsigned char head[8] = {0};
        cr_expect(f && fread(head, 1, 8, f) == 8 && memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0, "%s: not a PNG", path);
        if (f) fclose(f);
    }
}

/* ---- MPI: the same bits for any number of ranks ---- */

#ifdef SOK3_MPIEXEC
/* `mpirun -np 1`, `-np 2` and `-np 3` (one thread per rank) write the files of the run without MPI
 * byte for byte, with every sample's states sent to rank 0 (output.samples) and without (each rank
 * keeps its own chunks' values for the statistics and sends only their final values): the
 * statistics come from exact sums and integer histograms reduced over the ranks. A run interrupted
 * alone is resumed by 2 and by 3 ranks (each reads its own chunks from the checkpoint) into the same
 * files. (Run as root here, so OpenMPI needs --allow-run-as-root; --oversubscribe for machines with
 * fewer cores.) */
static void mpi_run(const char *in, const char *dir, const char *np, const char *chunk)
{
    struct proc_output o = proc_runl(SOK3_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", np, SOK3_CLI_PATH,
                                     "ensemble", in, "--out", dir, "--chunk", chunk, "--threads", "1", NULL);
    cr_assert_eq(o.status, 0, "mpirun -np %s: %s", np, o.err);
    char want[64];
    snprintf(want, sizeof want, np[0] == '1' ? "on 1 thread " : "on %s threads (MPI ranks x threads)", np);
    cr_expect(strstr(o.err, want) != NULL, "%s", o.err);
    proc_output_free(&o);
}

Test(ensemble, mpirun_with_one_and_two_ranks_gives_the_same_bits, .init = workdir_make, .fini = workdir_remove)
{
    char no_samples[4096];
    snprintf(no_samples, sizeof no_samples, "%s", dispersion);
    strcpy(strstr(no_samples, "samples = true\n"), "samples = false\n"); /* (its last line) */
    ensemble_file("s.toml", 600, dispersion);
    ensemble_file("n.toml", 600, no_samples);
    static const char *const np[] = {"1", "2", "3"};
    for (int kind = 0; kind < 2; ++kind) {
        char in[PROC_PATH_LEN], plain[PROC_PATH_LEN];
        workdir_path(in, kind ? "n.toml" : "s.toml");
        run_ok(kind ? "n.toml" : "s.toml", kind ? "plain-n" : "plain-s", "2");
        workdir_path(plain, kind ? "plain-n" : "plain-s");
        for (int i = 0; i < 3; ++i) {
            char dir[PROC_PATH_LEN], what[64], name[32];
            snprintf(name, sizeof name, "np%s-%d", np[i], kind);
            workdir_path(dir, name);
            mpi_run(in, dir, np[i], "64");
            snprintf(what, sizeof what, "with mpirun -np %s%s", np[i], kind ? "" : " (output.samples)");
            same_files(plain, dir, !kind, what);
        }
    }
    /* resumed by more ranks */
    char in[PROC_PATH_LEN], whole[PROC_PATH_LEN];
    ensemble_file("r.toml", 1000, no_samples);
    workdir_path(in, "r.toml");
    run_ok("r.toml", "whole", "2");
    workdir_path(whole, "whole");
    for (int i = 1; i < 3; ++i) {
        char dir[PROC_PATH_LEN], name[32], what[64];
        snprintf(name, sizeof name, "resumed-np%s", np[i]);
        workdir_path(dir, name);
        cr_assert_eq(interrupted_run(in, dir, 5, SIGTERM), 128 + SIGTERM);
        mpi_run(in, dir, np[i], "50");
        snprintf(what, sizeof what, "resumed by mpirun -np %s", np[i]);
        same_files(whole, dir, 0, what);
    }
}
#else
Test(ensemble, mpirun_with_one_and_two_ranks_gives_the_same_bits)
{
    proc_skip_unless_strict("built without MPI (or no mpiexec found): the ranks are not tested");
}
#endif

/* ---- HDF5 ---- */

#ifdef SOK3_HAVE_HDF5
#include <hdf5.h>

/* output.format = "hdf5": samples.h5 holds what samples.csv and states.csv hold, as the same doubles. */
Test(ensemble, hdf5_samples_hold_the_csv_values, .init = workdir_make, .fini = workdir_remove)
{
    ensemble_file("csv.toml", 50, dispersion);
    char extra[4096];
    snprintf(extra, sizeof extra, "%sformat = \"hdf5\"\n", dispersion);
    ensemble_file("h5.toml", 50, extra);
    run_ok("csv.toml", "csv", "2");
    run_ok("h5.toml", "h5", "2");
    char dir[PROC_PATH_LEN], path[2 * PROC_PATH_LEN];
    workdir_path(dir, "h5");
    snprintf(path, sizeof path, "%s/samples.h5", dir);
    const hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    cr_assert_geq(f, 0, "%s", path);
    static double par[50][13], vals[50][NOUT][NQ];
    int status[50];
    const hid_t p = H5Dopen2(f, "parameters", H5P_DEFAULT), v = H5Dopen2(f, "values", H5P_DEFAULT),
                s = H5Dopen2(f, "status", H5P_DEFAULT);
    cr_assert(p >= 0 && v >= 0 && s >= 0);
    cr_assert_geq(H5Dread(p, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, par), 0);
    cr_assert_geq(H5Dread(v, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, vals), 0);
    cr_assert_geq(H5Dread(s, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, status), 0);
    H5Dclose(p), H5Dclose(v), H5Dclose(s), H5Fclose(f);
    char csvdir[PROC_PATH_LEN];
    workdir_path(csvdir, "csv");
    char *samples = out_file(csvdir, "samples.csv"), *states = out_file(csvdir, "states.csv");
    const char *line = strchr(samples, '\n') + 1, *row = strchr(states, '\n') + 1;
    for (int k = 0; k < 50; ++k) {
        long idx;
        int st;
        double q[13];
        cr_assert_eq(sscanf(line, "%ld,%d,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la,%la", &idx, &st, q, q + 1, q + 2, q + 3,
                            q + 4, q + 5, q + 6, q + 7, q + 8, q + 9, q + 10, q + 11, q + 12),
                     15);
        cr_expect_eq(st, status[k]);
        cr_expect(memcmp(q, par[k], sizeof q) == 0, "sample %d: parameters differ", k);
        line = strchr(line, '\n') + 1;
        for (int j = 0; j < NOUT; ++j) {
            long kk;
            double t, x[NQ];
            cr_assert_eq(sscanf(row, "%ld,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &kk, &t, x, x + 1, x + 2, x + 3, x + 4, x + 5), 8);
            cr_assert_eq(kk, k);
            cr_expect(memcmp(x, vals[k][j], sizeof x) == 0, "sample %d, output %d: values differ", k, j);
            row = strchr(row, '\n') + 1;
        }
    }
    free(samples);
    free(states);
    /* no times in the file: another run (on one thread) writes the same bytes */
    run_ok("h5.toml", "h5-again", "1");
    char again[PROC_PATH_LEN], path2[2 * PROC_PATH_LEN];
    workdir_path(again, "h5-again");
    snprintf(path2, sizeof path2, "%s/samples.h5", again);
    size_t na = 0, nb = 0;
    char *a = read_bytes(path, &na), *b = read_bytes(path2, &nb);
    cr_expect(na == nb && memcmp(a, b, na) == 0, "samples.h5 of two runs differ (%zu and %zu bytes)", na, nb);
    free(a);
    free(b);
}
#else
Test(ensemble, hdf5_samples_hold_the_csv_values)
{
    proc_skip_unless_strict("built without HDF5: samples.h5 is not tested");
}
#endif
