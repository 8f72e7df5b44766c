/* The sok3 command-line tool, run as a program.
 *
 * Each test runs SOK3_CLI_PATH (fork and exec, stdin from /dev/null, stdout and stderr into
 * files of a fresh temporary directory) and checks the exit status and both streams:
 *   - sok3 list, sok3 info, --help on every subcommand;
 *   - sok3 run: the CSV header, the rows and their times, every usage error (status 2, one line
 *     on stderr, nothing on stdout), a failed run (status 1, the rows written before);
 *   - scene files: scenes/paper_s4.toml gives the compiled-in scene's bytes, other bodies run on
 *     the parametric model (H and K conserved, agreement with the specialised kernels), and bad
 *     files give the generator's messages (the same texts as tests/test_scene_errors.c).
 * SOK3_CLI_PATH and SOK3_SOURCE_DIR are string literals given at compile time.
 */
#define _XOPEN_SOURCE 700

#include <criterion/criterion.h>

#include "files.h"

#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef SOK3_CLI_PATH
#error "compile with -DSOK3_CLI_PATH='\"/path/to/sok3\"'"
#endif
#ifndef SOK3_SOURCE_DIR
#error "compile with -DSOK3_SOURCE_DIR='\"/path/to/source\"'"
#endif

TestSuite(cli, .timeout = 120);

/* ------------------------------------------------------------------------------------ */
/* Helpers                                                                              */

enum { PATH_LEN = 4096, MAX_ARGS = 32 };

static char workdir[PATH_LEN];

static void workdir_make(void)
{
    const char *tmp = getenv("TMPDIR");
    if (tmp == NULL || *tmp == '\0') tmp = "/tmp";
    int n = snprintf(workdir, sizeof workdir, "%s/sok3_cli_XXXXXX", tmp);
    cr_assert(n > 0 && (size_t)n < sizeof workdir);
    cr_assert_not_null(mkdtemp(workdir), "mkdtemp(%s): %s", workdir, strerror(errno));
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path);
}

static void workdir_remove(void) { nftw(workdir, remove_entry, 16, FTW_DEPTH | FTW_PHYS); }

static void in_workdir(char *dst, const char *name)
{
    int n = snprintf(dst, PATH_LEN, "%s/%s", workdir, name);
    cr_assert(n > 0 && n < PATH_LEN, "path too long: %s/%s", workdir, name);
}

/* What a run left: the exit status (-1 if it did not exit normally), stdout and stderr. */
struct output {
    int status;
    char *out;
    char *err;
};

static void output_free(struct output *o)
{
    free(o->out);
    free(o->err);
}

/* Runs sok3 with the given arguments (NULL-terminated list). */
static struct output sok3(const char *first, ...)
{
    const char *argv[MAX_ARGS + 2];
    int argc = 0;
    argv[argc++] = SOK3_CLI_PATH;
    va_list ap;
    va_start(ap, first);
    for (const char *a = first; a != NULL; a = va_arg(ap, const char *)) {
        cr_assert_lt(argc, MAX_ARGS);
        argv[argc++] = a;
    }
    va_end(ap);
    argv[argc] = NULL;

    char out_path[PATH_LEN], err_path[PATH_LEN];
    in_workdir(out_path, "stdout.txt");
    in_workdir(err_path, "stderr.txt");
    fflush(NULL);
    pid_t pid = fork();
    cr_assert_neq(pid, -1, "fork: %s", strerror(errno));
    if (pid == 0) {
        int in = open("/dev/null", O_RDONLY);
        int out = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        int err = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (in < 0 || out < 0 || err < 0 || dup2(in, 0) < 0 || dup2(out, 1) < 0 || dup2(err, 2) < 0) _exit(126);
        execv(SOK3_CLI_PATH, (char *const *)argv);
        _exit(127);
    }
    int status;
    while (waitpid(pid, &status, 0) < 0) cr_assert_eq(errno, EINTR, "waitpid: %s", strerror(errno));
    struct output o;
    o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = read_text(out_path);
    o.err = read_text(err_path);
    cr_assert_neq(o.status, 127, "could not execute %s", SOK3_CLI_PATH);
    remove(out_path);
    remove(err_path);
    return o;
}

static bool is_one_line(const char *s)
{
    size_t n = strlen(s);
    return n > 1 && s[n - 1] == '\n' && strchr(s, '\n') == s + n - 1;
}

/* A usage error: status 2, one line on stderr, nothing on stdout. */
static void expect_usage_error(struct output o, const char *what)
{
    cr_expect_eq(o.status, 2, "%s: status %d, expected 2; stderr: %s", what, o.status, o.err);
    cr_expect(is_one_line(o.err), "%s: stderr is not one line: \"%s\"", what, o.err);
    cr_expect_str_empty(o.out, "%s: stdout not empty: %s", what, o.out);
    output_free(&o);
}

/* The CSV on stdout: the header and the rows, with the text of each t field. */
struct csv {
    size_t n;
    double (*row)[6];
    char (*t)[32];
};

static struct csv parse_csv(const char *text)
{
    const char *header = "t,pi1,pi2,pi3,H,K\n";
    cr_assert(strncmp(text, header, strlen(header)) == 0, "header is not t,pi1,pi2,pi3,H,K: %.60s", text);
    struct csv c = {0, NULL, NULL};
    size_t cap = 0;
    for (const char *p = text + strlen(header); *p;) {
        const char *nl = strchr(p, '\n');
        cr_assert_not_null(nl, "unterminated line: %s", p);
        if (c.n == cap) {
            cap = cap ? 2 * cap : 64;
            c.row = realloc(c.row, cap * sizeof *c.row);
            c.t = realloc(c.t, cap * sizeof *c.t);
            cr_assert(c.row && c.t);
        }
        const char *comma = strchr(p, ',');
        cr_assert(comma && comma < nl && (size_t)(comma - p) < sizeof c.t[0], "bad row: %.*s", (int)(nl - p), p);
        memcpy(c.t[c.n], p, (size_t)(comma - p));
        c.t[c.n][comma - p] = '\0';
        const char *q = p;
        for (int k = 0; k < 6; ++k) {
            char *end;
            c.row[c.n][k] = strtod(q, &end);
            cr_assert(end != q && *end == (k < 5 ? ',' : '\n'), "bad field %d in row: %.*s", k, (int)(nl - p), p);
            q = end + 1;
        }
        ++c.n;
        p = nl + 1;
    }
    return c;
}

static void csv_free(struct csv *c)
{
    free(c->row);
    free(c->t);
}

/* src with every occurrence of `from` replaced by `to` (which must occur). */
static char *replace(const char *src, const char *from, const char *to)
{
    cr_assert_not_null(strstr(src, from), "\"%s\" not in the scene", from);
    size_t cap = strlen(src) * 2 + strlen(to) * 8 + 1, len = 0;
    char *out = malloc(cap);
    cr_assert_not_null(out);
    for (const char *p = src; *p;) {
        const char *hit = strstr(p, from);
        size_t keep = hit ? (size_t)(hit - p) : strlen(p);
        cr_assert_lt(len + keep + strlen(to) + 1, cap);
        memcpy(out + len, p, keep);
        len += keep;
        p += keep;
        if (hit) {
            memcpy(out + len, to, strlen(to));
            len += strlen(to);
            p += strlen(from);
        }
    }
    out[len] = '\0';
    return out;
}

#define PAPER_S4_TOML SOK3_SOURCE_DIR "/scenes/paper_s4.toml"

/* ------------------------------------------------------------------------------------ */
/* list, info, --help                                                                   */

Test(cli, list_prints_the_five_scenes, .init = workdir_make, .fini = workdir_remove)
{
    struct output o = sok3("list", NULL);
    cr_expect_eq(o.status, 0);
    cr_expect_str_eq(o.out, "paper_s4\nfree_body\nstabilized_s7\nthree_gains\ndefinite_k\n");
    cr_expect_str_empty(o.err);
    output_free(&o);
}

Test(cli, info_shows_kmat_and_passing_certificates, .init = workdir_make, .fini = workdir_remove)
{
    struct output o = sok3("info", "paper_s4", NULL);
    cr_expect_eq(o.status, 0, "stderr: %s", o.err);
    cr_expect_not_null(strstr(o.out, "\nKmat     diag(-4, -4, 1)\n"), "no Kmat line: %s", o.out);
    const char *c = strstr(o.out, "certificates (checked symbolically by sok3gen):\n");
    cr_assert_not_null(c, "no certificates: %s", o.out);
    c = strchr(c, '\n') + 1;
    int n = 0;
    for (const char *nl; *c && (nl = strchr(c, '\n')) != NULL; c = nl + 1, ++n) {
        size_t len = (size_t)(nl - c);
        cr_expect(len > 8 && strncmp(c, "  ", 2) == 0 && strncmp(nl - 6, ": pass", 6) == 0, "certificate line: %.*s",
                  (int)len, c);
    }
    cr_expect_gt(n, 10, "only %d certificates", n);
    output_free(&o);
}

Test(cli, help_on_every_subcommand_is_status_0, .init = workdir_make, .fini = workdir_remove)
{
    const char *const cmds[][2] = {
        {"--help", NULL}, {"-h", NULL}, {"list", "--help"}, {"info", "--help"}, {"run", "--help"}};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; ++i) {
        struct output o = sok3(cmds[i][0], cmds[i][1], NULL);
        cr_expect_eq(o.status, 0, "sok3 %s %s: status %d", cmds[i][0], cmds[i][1] ? cmds[i][1] : "", o.status);
        cr_expect_not_null(strstr(o.out, "usage: sok3"), "sok3 %s: no usage on stdout", cmds[i][0]);
        output_free(&o);
    }
}

/* ------------------------------------------------------------------------------------ */
/* run                                                                                  */

Test(cli, run_writes_the_header_and_every_8th_step, .init = workdir_make, .fini = workdir_remove)
{
    struct output o = sok3("run", "paper_s4", "--every", "8", NULL);
    cr_assert_eq(o.status, 0, "stderr: %s", o.err);
    cr_expect_str_empty(o.err);
    cr_assert(strncmp(o.out, "t,pi1,pi2,pi3,H,K\n", 18) == 0, "header: %.40s", o.out);
    struct csv c = parse_csv(o.out);
    cr_assert_eq(c.n, 31, "%zu rows, expected 31 (30 s at dt 1/8, every 8th step)", c.n);
    for (size_t k = 0; k < c.n; ++k) {
        char want[32];
        snprintf(want, sizeof want, "%zu", k);
        cr_expect_str_eq(c.t[k], want, "row %zu: t printed as %s", k, c.t[k]);
    }
    /* the first row: t = 0 and pi0 = (0, 2 cos(3/10), 2 sin(3/10)) with 17 significant digits */
    const char *row0 = o.out + 18;
    const long double want[3] = {0.0L, 2 * cosl(0.3L), 2 * sinl(0.3L)};
    cr_expect_eq(strncmp(row0, "0,", 2), 0, "first row: %.60s", row0);
    for (int k = 0; k < 3; ++k) {
        double v = c.row[0][1 + k];
        char s[40];
        snprintf(s, sizeof s, "%.17g", v);
        cr_expect(fabsl((long double)v - want[k]) <= 2.3e-16L * (fabsl(want[k]) > 1 ? fabsl(want[k]) : 1),
                  "pi0[%d] = %.17g", k, v);
        char *field = strchr(row0, ',') + 1;
        for (int j = 0; j < k; ++j) field = strchr(field, ',') + 1;
        cr_expect(strncmp(field, s, strlen(s)) == 0 && field[strlen(s)] == ',',
                  "pi0[%d] is not printed as %%.17g: %.30s", k, field);
    }
    csv_free(&c);
    output_free(&o);
}

Test(cli, run_with_dt_and_t_end_fractions, .init = workdir_make, .fini = workdir_remove)
{
    struct output o = sok3("run", "paper_s4", "--dt", "1/64", "--t-end", "1/8", NULL);
    cr_assert_eq(o.status, 0, "stderr: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq(c.n, 9, "%zu rows, expected 9", c.n);
    cr_expect_eq(c.row[c.n - 1][0], 0.125);
    csv_free(&c);
    output_free(&o);
}

Test(cli, every_usage_error_is_status_2_with_one_line, .init = workdir_make, .fini = workdir_remove)
{
    expect_usage_error(sok3("run", "paper_s4", "--bogus", "1", NULL), "unknown option");
    expect_usage_error(sok3("run", "paper_s4", "--dt", NULL), "missing value");
    expect_usage_error(sok3("run", "paper_s4", "--dt", "abc", NULL), "--dt abc");
    expect_usage_error(sok3("run", "paper_s4", "--dt", "0", NULL), "--dt 0");
    expect_usage_error(sok3("run", "paper_s4", "--dt", "1/0", NULL), "--dt 1/0");
    expect_usage_error(sok3("run", "paper_s4", "--dt", "-1", NULL), "--dt -1");
    expect_usage_error(sok3("run", "paper_s4", "--dt", "1/8", "--t-end", "1/3", NULL), "--t-end not a multiple of dt");
    expect_usage_error(sok3("run", "paper_s4", "--method", "euler", NULL), "unknown method");
    expect_usage_error(sok3("run", "stabilized_s7", "--method", "munthe_kaas", NULL), "method the scene lacks");
    expect_usage_error(sok3("run", "no_such_scene", NULL), "unknown scene");
    expect_usage_error(sok3("run", "paper_s4", "--every", "0", NULL), "--every 0");
    expect_usage_error(sok3("run", "paper_s4", "--max-iter", "0", NULL), "--max-iter 0");
    expect_usage_error(sok3("run", "paper_s4", "extra", NULL), "two scenes");
    expect_usage_error(sok3("bogus", NULL), "unknown command");
    expect_usage_error(sok3("info", "no_such_scene", NULL), "info of an unknown scene");
    expect_usage_error(sok3("list", "x", NULL), "list with an argument");
}

Test(cli, a_failed_run_is_status_1_after_the_rows_before, .init = workdir_make, .fini = workdir_remove)
{
    /* dt = 10 takes the first Cayley step across the pole */
    struct output o = sok3("run", "paper_s4", "--dt", "10", "--t-end", "20", NULL);
    cr_expect_eq(o.status, 1, "status %d; stderr: %s", o.status, o.err);
    cr_expect(is_one_line(o.err), "stderr is not one line: %s", o.err);
    long step = -1;
    char t[64] = "";
    const char *at = strstr(o.err, "step ");
    cr_assert_not_null(at, "no step in: %s", o.err);
    cr_assert_eq(sscanf(at, "step %ld failed at t = %63[^:]", &step, t), 2, "message: %s", o.err);
    cr_expect_not_null(strstr(o.err, "Cayley pole"), "reason missing: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq((long)c.n, step, "%zu rows before failing step %ld", c.n, step);
    cr_expect_eq(strtod(t, NULL), 10.0 * (double)(step - 1), "t = %s for step %ld", t, step);
    csv_free(&c);
    output_free(&o);
}

/* ------------------------------------------------------------------------------------ */
/* Scene files                                                                          */

Test(cli, the_paper_s4_file_gives_the_compiled_in_output, .init = workdir_make, .fini = workdir_remove)
{
    struct output a = sok3("run", "paper_s4", NULL);
    struct output b = sok3("run", PAPER_S4_TOML, NULL);
    cr_assert_eq(a.status, 0, "stderr: %s", a.err);
    cr_assert_eq(b.status, 0, "stderr: %s", b.err);
    cr_expect_str_empty(b.err);
    cr_expect(strlen(a.out) > 1000);
    cr_expect_str_eq(b.out, a.out, "the file's output differs from the compiled-in scene's");
    output_free(&a);
    output_free(&b);
}

/* A copy of paper_s4.toml with one replacement, written to the work directory. */
static void write_variant(char *path, const char *name, const char *from, const char *to)
{
    char *src = read_text(PAPER_S4_TOML);
    char *named = replace(src, "name = \"paper_s4\"", name);
    char *text = from ? replace(named, from, to) : named;
    in_workdir(path, "variant.toml");
    write_text(path, text);
    if (text != named) free(text);
    free(named);
    free(src);
}

Test(cli, another_body_runs_on_the_parametric_model, .init = workdir_make, .fini = workdir_remove)
{
    char path[PATH_LEN];
    write_variant(path, "name = \"custom\"", "inertia = [\"1\", \"7/10\", \"2/5\"]",
                  "inertia = [\"1\", \"3/4\", \"1/2\"]");
    struct output o = sok3("run", path, NULL);
    cr_assert_eq(o.status, 0, "stderr: %s", o.err);
    cr_expect_str_empty(o.err);
    struct csv c = parse_csv(o.out);
    cr_assert_eq(c.n, 241, "%zu rows", c.n);
    const double H0 = c.row[0][4], K0 = c.row[0][5];
    double dH = 0, dK = 0;
    for (size_t k = 0; k < c.n; ++k) {
        dH = fmax(dH, fabs(c.row[k][4] - H0) / fabs(H0));
        dK = fmax(dK, fabs(c.row[k][5] - K0) / fabs(K0));
    }
    cr_expect_leq(dH, 1e-12, "H drifts by %g relative", dH);
    cr_expect_leq(dK, 1e-12, "K drifts by %g relative", dK);
    /* it is another body: the motion differs from paper_s4's */
    struct output p = sok3("run", "paper_s4", NULL);
    cr_expect(strcmp(p.out, o.out) != 0);
    output_free(&p);
    csv_free(&c);
    output_free(&o);
}

Test(cli, a_renamed_paper_s4_agrees_with_the_specialised_kernels, .init = workdir_make, .fini = workdir_remove)
{
    char path[PATH_LEN];
    write_variant(path, "name = \"copy\"", NULL, NULL);
    struct output a = sok3("run", "paper_s4", NULL);
    struct output b = sok3("run", path, NULL);
    cr_assert_eq(a.status, 0);
    cr_assert_eq(b.status, 0, "stderr: %s", b.err);
    struct csv ca = parse_csv(a.out), cb = parse_csv(b.out);
    cr_assert_eq(ca.n, cb.n);
    cr_assert_eq(ca.n, 241);
    double worst = 0;
    for (size_t k = 0; k < ca.n; ++k) {
        cr_expect_str_eq(cb.t[k], ca.t[k]);
        for (int j = 1; j < 6; ++j)
            worst = fmax(worst, fabs(cb.row[k][j] - ca.row[k][j]) / fmax(1.0, fabs(ca.row[k][j])));
    }
    cr_expect_leq(worst, 1e-12, "parametric and specialised differ by %g over 30 s", worst);
    csv_free(&ca);
    csv_free(&cb);
    output_free(&a);
    output_free(&b);
}

Test(cli, a_scene_file_may_use_a_method_it_does_not_list, .init = workdir_make, .fini = workdir_remove)
{
    /* stabilized_s7's kernels have no Munthe-Kaas residual: its file runs on the parametric model */
    struct output o =
        sok3("run", SOK3_SOURCE_DIR "/scenes/stabilized_s7.toml", "--method", "munthe_kaas", "--t-end", "1", NULL);
    cr_expect_eq(o.status, 0, "stderr: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq(c.n, 11);
    csv_free(&c);
    output_free(&o);

    char path[PATH_LEN];
    write_variant(path, "name = \"mk_only\"", "dynamics = [\"lewis_simo\", \"munthe_kaas\"]",
                  "dynamics = [\"munthe_kaas\"]");
    o = sok3("run", path, "--method", "lewis_simo", "--t-end", "1", NULL);
    cr_expect_eq(o.status, 0, "stderr: %s", o.err);
    output_free(&o);
    o = sok3("run", path, "--t-end", "1", NULL);
    cr_expect_eq(o.status, 0, "stderr: %s", o.err);
    output_free(&o);
}

Test(cli, a_scene_file_with_a_different_dt_uses_it, .init = workdir_make, .fini = workdir_remove)
{
    char path[PATH_LEN];
    write_variant(path, "name = \"paper_s4\"", "dt = \"1/8\"", "dt = \"1/4\"");
    struct output o = sok3("run", path, "--t-end", "1", NULL);
    cr_assert_eq(o.status, 0, "stderr: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq(c.n, 5);
    cr_expect_eq(c.row[1][0], 0.25);
    csv_free(&c);
    output_free(&o);
}

/* ------------------------------------------------------------------------------------ */
/* Bad scene files: the generator's messages (tests/test_scene_errors.c)                */

#define NAME "name = \"t\"\n"
#define BODY "[body]\ninertia = [\"1\", \"7/10\", \"2/5\"]\n"
#define CONTROL "[control]\ngains = [\"0\", \"0\", \"5\"]\n"
#define INITIAL "[initial]\npi = [\"0\", \"2*cos(3/10)\", \"2*sin(3/10)\"]\n"
#define RUN "[run]\ndt = \"1/8\"\nt_end = 30\n"

#define WITH_INERTIA(v) NAME "[body]\ninertia = " v "\n" CONTROL INITIAL RUN
#define WITH_GAINS(v) NAME BODY "[control]\ngains = " v "\n" INITIAL RUN
#define WITH_PI(v) NAME BODY CONTROL "[initial]\npi = " v "\n" RUN
#define WITH_ATTITUDE(v)                                                                                               \
    NAME BODY CONTROL "[initial]\npi = [\"0\", \"2*cos(3/10)\", \"2*sin(3/10)\"]\n"                                    \
                      "attitude = " v "\n" RUN
#define WITH_RUN(lines) NAME BODY CONTROL INITIAL "[run]\n" lines

/* Writes `toml` as <dir>/scene.toml, runs it, expects status 2, nothing on stdout and exactly
   "<dir>/scene.toml" + tail on stderr. */
static void expect_file_error(const char *toml, const char *tail)
{
    char path[PATH_LEN];
    in_workdir(path, "scene.toml");
    write_text(path, toml);
    struct output o = sok3("run", path, NULL);
    char expected[2 * PATH_LEN];
    snprintf(expected, sizeof expected, "%s%s\n", path, tail);
    cr_expect_eq(o.status, 2, "status %d for: %s", o.status, tail);
    cr_expect_str_eq(o.err, expected);
    cr_expect_str_empty(o.out);
    output_free(&o);
}

Test(cli, bad_files_missing_and_unknown_keys, .init = workdir_make, .fini = workdir_remove)
{
    expect_file_error(NAME BODY INITIAL RUN, ": control.gains: missing required key");
    expect_file_error(BODY CONTROL INITIAL RUN, ": name: missing required key");
    expect_file_error(WITH_RUN("dt = \"1/8\"\n"), ": run.t_end: missing required key");
    expect_file_error(NAME "[body]\ninertia = [\"1\", \"7/10\", \"2/5\"]\nmass = 3\n" CONTROL INITIAL RUN,
                      ": body.mass: unknown key");
    expect_file_error(NAME RUN "zz = 1\n"
                               "[body]\ninertia = [\"1\", \"7/10\", \"2/5\"]\naa = 1\n" CONTROL INITIAL,
                      ": run.zz: unknown key");
    expect_file_error("[body]\nmass = 1\n", ": body.mass: unknown key");
}

Test(cli, bad_files_syntax_and_types, .init = workdir_make, .fini = workdir_remove)
{
    expect_file_error(NAME "[body\n", ":2:6: Error while parsing table header: expected ']', saw '\\n'");
    expect_file_error("name = \"t\n", ":1:10: Error while parsing string: unescaped control characters other than "
                                      "TAB (U+0009) are explicitly prohibited");
    expect_file_error(NAME "name = \"u\"\n" BODY CONTROL INITIAL RUN,
                      ":2:8: Error while parsing key-value pair: cannot redefine existing string 'name'");
    expect_file_error(NAME "[body]\ninertia = [\"1\", \"7/10\", \"2/5\"]\ninertia.x = 1\n" CONTROL INITIAL RUN,
                      ":4:1: Error while parsing key-value pair: cannot redefine existing array as "
                      "dotted key-value pair (key \"inertia.x\")");
    expect_file_error(WITH_INERTIA("[\"1\", true, \"2/5\"]"),
                      ": body.inertia[1]: expected a number or a string, got boolean");
    expect_file_error(WITH_INERTIA("[\"1\", \"7/10\"]"), ": body.inertia: expected an array of 3 values, got 2");
    expect_file_error(WITH_RUN("dt = 1979-05-27\nt_end = 30\n"), ": run.dt: expected a number or a string, got date");
    expect_file_error(NAME "body = 1\n" CONTROL INITIAL RUN, ": body: expected a table, got integer");
}

Test(cli, bad_files_values, .init = workdir_make, .fini = workdir_remove)
{
    expect_file_error(WITH_INERTIA("[\"1\", \"7/10\", \"7//10\"]"),
                      ": body.inertia[2]: malformed number or expression \"7//10\"");
    expect_file_error(WITH_PI("[\"Euler\", 0, 1]"), ": initial.pi[0]: malformed number or expression \"Euler\"");
    expect_file_error(WITH_INERTIA("[nan, \"7/10\", \"2/5\"]"), ": body.inertia[0]: must be finite, got nan");
    expect_file_error(WITH_GAINS("[-inf, 0, 5]"), ": control.gains[0]: must be finite, got -inf");
    expect_file_error(WITH_PI("[\"10^400\", 0, 1]"), ": initial.pi[0]: must be finite, got inf");
    expect_file_error(WITH_INERTIA("[\"1\", \"7/10\", \"1/0\"]"),
                      ": body.inertia[2]: cannot evaluate \"1/0\": division by zero");
    expect_file_error(WITH_PI("[0, 1, \"tan(Pi/2)\"]"), ": initial.pi[2]: cannot evaluate \"tan(Pi/2)\": simple pole");
    expect_file_error(WITH_PI("[0, \"log(0)\", 1]"), ": initial.pi[1]: cannot evaluate \"log(0)\": log(0)");
    expect_file_error(WITH_PI("[\"sqrt(-1)\", 0, 1]"), ": initial.pi[0]: must be a real number, got \"sqrt(-1)\"");
    expect_file_error(WITH_RUN("dt = 'a\"b'\nt_end = 30\n"), ": run.dt: malformed number or expression \"a\\\"b\"");
}

Test(cli, bad_files_body_and_gains, .init = workdir_make, .fini = workdir_remove)
{
    expect_file_error(WITH_INERTIA("[\"1\", \"1/5\", \"2/5\"]"),
                      ": body.inertia: require I1 > I2 > I3, got I2 = 1/5, I3 = 2/5");
    expect_file_error(WITH_INERTIA("[\"2*cos(3/10)^2\", \"1+cos(3/5)\", \"1\"]"),
                      ": body.inertia: require I1 > I2 > I3, got I1 = 2*cos(3/10)^2, I2 = 1+cos(3/5)");
    expect_file_error(WITH_INERTIA("[\"1\", \"2/5\", \"1/5\"]"),
                      ": body.inertia: triangle inequality I2 + I3 >= I1 violated: 2/5 + 1/5 < 1");
    expect_file_error(WITH_INERTIA("[1, 0.7, 0.2]"),
                      ": body.inertia: triangle inequality I2 + I3 >= I1 violated: 7/10 + 1/5 < 1");
    expect_file_error(WITH_INERTIA("[\"1\", \"7/10\", \"-2/5\"]"), ": body.inertia: require I3 > 0, got I3 = -2/5");
    expect_file_error(WITH_INERTIA("[0, \"-1\", \"-2\"]"), ": body.inertia: require I1 > 0, got I1 = 0");
    expect_file_error(WITH_GAINS("[0, 1, 5]"),
                      ": control.gains: eps2 = 1 makes I2 (1 - eps2) = 0, so H (eq. 8) is undefined");
    expect_file_error(WITH_GAINS("[\"2/2\", 0, 5]"),
                      ": control.gains: eps1 = 1 makes I1 (1 - eps1) = 0, so H (eq. 8) is undefined");
}

Test(cli, bad_files_name_attitude_and_run, .init = workdir_make, .fini = workdir_remove)
{
    expect_file_error("name = \"paper-s4\"\n" BODY CONTROL INITIAL RUN, ": name: \"paper-s4\" is not a C identifier");
    expect_file_error("name = \"parametric\"\n" BODY CONTROL INITIAL RUN,
                      ": name: \"parametric\" is reserved for the parametric model");
    expect_file_error(WITH_ATTITUDE("[0, 0, 0, 2]"), ": initial.attitude: require a unit quaternion, got norm 2");
    expect_file_error(WITH_ATTITUDE("[0, 0, 0, \"1 + 10^(-11)\"]"),
                      ": initial.attitude: require a unit quaternion, got norm 1.00000000001");
    expect_file_error(WITH_RUN("dt = \"-1/8\"\nt_end = 30\n"), ": run.dt: require dt > 0, got -1/8");
    expect_file_error(WITH_RUN("dt = -0.125\nt_end = 30\n"), ": run.dt: require dt > 0, got -1/8");
    expect_file_error(WITH_RUN("dt = \"1/8\"\nt_end = 0\n"), ": run.t_end: require t_end > 0, got 0");
    expect_file_error(WITH_RUN("dt = \"1/8\"\nt_end = 30\ndynamics = [\"lewis\"]\n"),
                      ": run.dynamics[0]: unknown method \"lewis\", expected one of: lewis_simo, munthe_kaas");
    expect_file_error(WITH_RUN("dt = \"1/8\"\nt_end = 30\nattitude = [\"akw_cayley\", \"akw_cayley\"]\n"),
                      ": run.attitude[1]: duplicate method \"akw_cayley\"");
}

Test(cli, a_missing_scene_file, .init = workdir_make, .fini = workdir_remove)
{
    char path[PATH_LEN], expected[2 * PATH_LEN];
    in_workdir(path, "missing.toml");
    struct output o = sok3("run", path, NULL);
    snprintf(expected, sizeof expected, "%s: cannot read scene file: %s\n", path, strerror(ENOENT));
    cr_expect_eq(o.status, 2);
    cr_expect_str_eq(o.err, expected);
    cr_expect_str_empty(o.out);
    output_free(&o);
}

/* --attitude appends q1..q4 (and s1..s3 for the MRP methods): unit quaternions from the scene's
   initial attitude. */
static void expect_attitude_columns(const char *method, int mrp)
{
    struct output o = sok3("run", "paper_s4", "--attitude", method, "--every", "8", NULL);
    cr_assert_eq(o.status, 0, "%s: stderr: %s", method, o.err);
    const char *header = mrp ? "t,pi1,pi2,pi3,H,K,q1,q2,q3,q4,s1,s2,s3\n" : "t,pi1,pi2,pi3,H,K,q1,q2,q3,q4\n";
    cr_assert(strncmp(o.out, header, strlen(header)) == 0, "%s: header %.60s", method, o.out);
    int rows = 0;
    for (const char *p = o.out + strlen(header); *p; ++rows) {
        double v[13];
        const int nf = mrp ? 13 : 10;
        const char *q = p;
        for (int k = 0; k < nf; ++k) {
            char *end;
            v[k] = strtod(q, &end);
            cr_assert(end != q && *end == (k < nf - 1 ? ',' : '\n'), "%s: bad row %d", method, rows);
            q = end + 1;
        }
        const double n = sqrt(v[6] * v[6] + v[7] * v[7] + v[8] * v[8] + v[9] * v[9]);
        cr_expect_lt(fabs(n - 1), 1e-12, "%s: |q| = %.17g in row %d", method, n, rows);
        if (mrp) cr_expect_leq(v[10] * v[10] + v[11] * v[11] + v[12] * v[12], 1 + 1e-12, "%s: |s| > 1", method);
        if (rows == 0) cr_expect(v[6] == 0 && v[7] == 0 && v[8] == 0 && v[9] == 1, "%s: q(0) is not the scene's", method);
        p = q;
    }
    cr_expect_eq(rows, 31, "%s: %d rows", method, rows);
    output_free(&o);
}

Test(cli, run_with_an_attitude_method_appends_the_quaternion, .init = workdir_make, .fini = workdir_remove)
{
    const char *const quaternion_methods[] = {"akw_cayley", "akw_exp", "buss", "hairer", "buss_paper", "hairer_paper"};
    for (int i = 0; i < 6; ++i) expect_attitude_columns(quaternion_methods[i], 0);
    expect_attitude_columns("mrp_heun", 1);
    expect_attitude_columns("rk4", 1);
}

Test(cli, attitude_errors_are_status_2, .init = workdir_make, .fini = workdir_remove)
{
    expect_usage_error(sok3("run", "paper_s4", "--attitude", "euler", NULL), "unknown attitude method");
    expect_usage_error(sok3("run", "stabilized_s7", "--attitude", "buss", NULL), "attitude method the scene lacks");
    expect_usage_error(sok3("run", "paper_s4", "--attitude", NULL), "missing attitude value");
}
