/* The sok3 command-line tool, run as a program.
 *
 * Each test runs SOK3_CLI_PATH (tests/proc.h: stdin from /dev/null, stdout and stderr captured,
 * a fresh temporary folder) and checks the exit status and both streams:
 *   - sok3 list, sok3 info, --help on every subcommand;
 *   - sok3 run: the CSV header, the rows and their times, every usage error (status 2, one line
 *     on stderr, nothing on stdout), a failed run (status 1, the rows written before);
 *   - scene files: scenes/paper_s4.toml gives the compiled-in scene's bytes, other bodies run on
 *     the parametric model (H and K conserved, agreement with the specialised kernels); files are
 *     read by `sok3gen --resolve`, so a bad file gets exactly the generator's message (whose
 *     texts tests/test_scene_errors.c checks); resolved scenes run without the generator, and a
 *     damaged one is refused; without a generator a scene file gets a clear message.
 * SOK3_CLI_PATH, SOK3GEN_PATH, SOK3_DEMO_SCENES and SOK3_SOURCE_DIR are given at compile time.
 */
#define _XOPEN_SOURCE 700

#include <criterion/criterion.h>

#include "proc.h"
#include "sok3/model.h" /* SOK3_NEEDS_* */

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

/* sok3 with the given arguments (NULL-terminated list). */
#define sok3(...) proc_runl(SOK3_CLI_PATH, __VA_ARGS__)
#define sok3gen(...) proc_runl(SOK3GEN_PATH, __VA_ARGS__)

static bool is_one_line(const char *s)
{
    size_t n = strlen(s);
    return n > 1 && s[n - 1] == '\n' && strchr(s, '\n') == s + n - 1;
}

/* A usage error: status 2, one line on stderr, nothing on stdout. */
static void expect_usage_error(struct proc_output o, const char *what)
{
    cr_expect_eq(o.status, 2, "%s: status %d, expected 2; stderr: %s", what, o.status, o.err);
    cr_expect(is_one_line(o.err), "%s: stderr is not one line: \"%s\"", what, o.err);
    cr_expect_str_empty(o.out, "%s: stdout not empty: %s", what, o.out);
    proc_output_free(&o);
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

#define PAPER_S4_TOML SOK3_SOURCE_DIR "/scenes/paper_s4.toml"

/* The attitude methods (all of which paper_s4 lists), whether each integrates the MRP s and the
   kernels it calls, from the runtime's table (sok3/methods.def; SOK3_NEEDS_* of sok3/model.h). */
static const struct {
    const char *name;
    int mrp;
    unsigned kernels;
} attitude_methods[] = {
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) {#name, mrp, kernels},
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD
};
enum { NATTITUDE = sizeof attitude_methods / sizeof attitude_methods[0] };

/* The first attitude method that calls a kernel of `kernels`. */
static const char *method_needing(unsigned kernels)
{
    for (int k = 0; k < NATTITUDE; ++k)
        if (attitude_methods[k].kernels & kernels) return attitude_methods[k].name;
    cr_assert_fail("no attitude method calls kernels %#x", kernels);
    return NULL;
}

/* ------------------------------------------------------------------------------------ */
/* list, info, --help                                                                   */

Test(cli, list_prints_the_demo_scenes_in_order, .init = workdir_make, .fini = workdir_remove)
{
    /* SOK3_DEMO_SCENES: CMakeLists.txt's list, comma-separated */
    char expected[1024];
    snprintf(expected, sizeof expected, "%s\n", SOK3_DEMO_SCENES);
    for (char *c = expected; *c; ++c)
        if (*c == ',') *c = '\n';
    struct proc_output o = sok3("list", NULL);
    cr_expect_eq(o.status, 0);
    cr_expect_str_eq(o.out, expected);
    cr_expect_str_empty(o.err);
    proc_output_free(&o);
}

Test(cli, info_shows_kmat_and_passing_certificates, .init = workdir_make, .fini = workdir_remove)
{
    struct proc_output o = sok3("info", "paper_s4", NULL);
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
    proc_output_free(&o);
}

Test(cli, help_on_every_subcommand_is_status_0, .init = workdir_make, .fini = workdir_remove)
{
    const char *const cmds[][2] = {
        {"--help", NULL}, {"-h", NULL}, {"list", "--help"}, {"info", "--help"}, {"run", "--help"}};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; ++i) {
        struct proc_output o = sok3(cmds[i][0], cmds[i][1], NULL);
        cr_expect_eq(o.status, 0, "sok3 %s %s: status %d", cmds[i][0], cmds[i][1] ? cmds[i][1] : "", o.status);
        cr_expect_not_null(strstr(o.out, "usage: sok3"), "sok3 %s: no usage on stdout", cmds[i][0]);
        proc_output_free(&o);
    }
}

/* ------------------------------------------------------------------------------------ */
/* run                                                                                  */

Test(cli, run_writes_the_header_and_every_8th_step, .init = workdir_make, .fini = workdir_remove)
{
    struct proc_output o = sok3("run", "paper_s4", "--every", "8", NULL);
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
    proc_output_free(&o);
}

Test(cli, run_with_dt_and_t_end_fractions, .init = workdir_make, .fini = workdir_remove)
{
    struct proc_output o = sok3("run", "paper_s4", "--dt", "1/64", "--t-end", "1/8", NULL);
    cr_assert_eq(o.status, 0, "stderr: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq(c.n, 9, "%zu rows, expected 9", c.n);
    cr_expect_eq(c.row[c.n - 1][0], 0.125);
    csv_free(&c);
    proc_output_free(&o);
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
    expect_usage_error(sok3("run", "three_gains", "--attitude", method_needing(SOK3_NEEDS_MRP_RATE), NULL),
                       "method the scene's model lacks");
    expect_usage_error(sok3("run", "no_such_scene", NULL), "unknown scene");
    expect_usage_error(sok3("run", "paper_s4", "--every", "0", NULL), "--every 0");
    expect_usage_error(sok3("run", "paper_s4", "--max-iter", "0", NULL), "--max-iter 0");
    expect_usage_error(sok3("run", "paper_s4", "extra", NULL), "two scenes");
    expect_usage_error(sok3("bogus", NULL), "unknown command");
    expect_usage_error(sok3("info", "no_such_scene", NULL), "info of an unknown scene");
    expect_usage_error(sok3("list", "x", NULL), "list with an argument");
}

/* The command-line contract as a table (issue 13): each bad input, its status, its one line on
 * stderr exactly, and nothing on stdout. The first rows once ran zero steps with status 0, or
 * blamed the step count on "not a whole number of steps", or printed the usage on several lines. */
Test(cli, the_command_line_contract, .init = workdir_make, .fini = workdir_remove)
{
    static const struct {
        const char *argv[8];
        int status;
        const char *err;
    } rows[] = {
        {{"run", "paper_s4", "--dt", "1e11"}, 2, "sok3 run: --dt 1e11: a step longer than t_end = 30"},
        {{"run", "paper_s4", "--dt", "1e300"}, 2, "sok3 run: --dt 1e300: a step longer than t_end = 30"},
        {{"run", "paper_s4", "--dt", "31"}, 2, "sok3 run: --dt 31: a step longer than t_end = 30"},
        {{"run", "paper_s4", "--t-end", "1e-12"}, 2, "sok3 run: --t-end 1e-12: shorter than one step of size dt = 0.125"},
        {{"run", "paper_s4", "--dt", "1e-300"}, 2, "sok3 run: --dt 1e-300: 3e+301 steps of size dt = 1e-300, more than 1e12"},
        {{"run", "paper_s4", "--t-end", "1e300"}, 2, "sok3 run: --t-end 1e300: 8e+300 steps of size dt = 0.125, more than 1e12"},
        {{"run", "paper_s4", "--dt", "1/8", "--t-end", "1e300"},
         2,
         "sok3 run: --t-end 1e300: 8e+300 steps of size dt = 0.125, more than 1e12"},
        {{"run"}, 2, "sok3 run: expected a SCENE: a compiled-in scene (see sok3 list) or a scene file (see sok3 run --help)"},
        {{NULL}, 2, "sok3: expected a command: list, info, run, paper or ensemble (see sok3 --help)"},
        {{"bogus"}, 2, "sok3: bogus: unknown command (expected list, info, run, paper or ensemble)"},
        {{"b\033[2Jx\ny"}, 2, "sok3: b\\x1b[2Jx\\ny: unknown command (expected list, info, run, paper or ensemble)"},
        {{"run", "paper_s4", "--dt", "1/8", "--t-end", "1/3"}, 2, "sok3 run: --t-end 0.33333333333333331: not a whole number of steps of size dt"},
        {{"run", "paper_s4", "--dt", "abc"}, 2, "sok3 run: --dt abc: expected a positive decimal or fraction"},
        {{"run", "paper_s4", "--dt", "0"}, 2, "sok3 run: --dt 0: expected a positive decimal or fraction"},
        {{"run", "paper_s4", "--dt", "1/0"}, 2, "sok3 run: --dt 1/0: expected a positive decimal or fraction"},
        {{"run", "paper_s4", "--dt"}, 2, "sok3 run: option --dt: missing value"},
        {{"run", "paper_s4", "--bogus", "1"}, 2, "sok3 run: option --bogus: unknown (see sok3 run --help)"},
        {{"run", "no_such_scene"}, 2, "sok3 run: scene no_such_scene: not a compiled-in scene (see sok3 list)"},
        {{"run", "paper_s4", "--every", "0"}, 2, "sok3 run: --every 0: expected a positive integer"},
        {{"run", "paper_s4", "--max-iter", "0"}, 2, "sok3 run: --max-iter 0: expected an integer in 1..100000"},
        {{"run", "paper_s4", "extra"}, 2, "sok3 run: argument extra: more than one SCENE"},
        {{"info"}, 2, "sok3 info: expected one SCENE argument: a compiled-in scene (see sok3 list) or a scene file"},
        {{"info", "no_such_scene"}, 2, "sok3 info: no_such_scene: not a compiled-in scene (see sok3 list) nor a scene file"},
        {{"list", "x"}, 2, "sok3 list: takes no arguments"},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
        const char *argv[10] = {SOK3_CLI_PATH};
        for (int k = 0; k < 8 && rows[i].argv[k]; ++k) argv[k + 1] = rows[i].argv[k];
        struct proc_output o = proc_run(argv);
        char want[512];
        snprintf(want, sizeof want, "%s\n", rows[i].err);
        cr_expect_eq(o.status, rows[i].status, "row %zu: status %d", i, o.status);
        cr_expect_str_eq(o.err, want, "row %zu", i);
        cr_expect_str_empty(o.out, "row %zu: stdout: %s", i, o.out);
        proc_output_free(&o);
    }
    /* t_end = 0 asks for no step: the initial row only */
    struct proc_output o = sok3("run", "paper_s4", "--t-end", "0", NULL);
    cr_expect_eq(o.status, 0);
    struct csv c = parse_csv(o.out);
    cr_expect_eq(c.n, 1);
    csv_free(&c);
    proc_output_free(&o);
}

Test(cli, a_failed_run_is_status_1_after_the_rows_before, .init = workdir_make, .fini = workdir_remove)
{
    /* dt = 10 takes the first Cayley step across the pole */
    struct proc_output o = sok3("run", "paper_s4", "--dt", "10", "--t-end", "20", NULL);
    cr_expect_eq(o.status, 1, "status %d; stderr: %s", o.status, o.err);
    cr_expect(is_one_line(o.err), "stderr is not one line: %s", o.err);
    long step = -1;
    char t[64] = "";
    const char *at = strstr(o.err, "step ");
    cr_assert_not_null(at, "no step in: %s", o.err);
    cr_assert_eq(sscanf(at, "step %ld failed at t = %63[^:]", &step, t), 2, "message: %s", o.err);
    cr_expect_not_null(strstr(o.err, "Cayley pole"), "reason missing: %s", o.err);
    cr_expect_not_null(strstr(o.err, "(a smaller --dt may succeed)"), "recoverable, but not said so: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq((long)c.n, step, "%zu rows before failing step %ld", c.n, step);
    cr_expect_eq(strtod(t, NULL), 10.0 * (double)(step - 1), "t = %s for step %ld", t, step);
    csv_free(&c);
    proc_output_free(&o);
}

/* Output that cannot be written (issue 13, item 3): every command checks its writes and the
 * close of stdout, says "PROG: cannot write output: REASON" once and exits 1; a full stdout is
 * not a failed step. Table: the command, then for stdout on /dev/full and closed. */
Test(cli, output_that_cannot_be_written_is_status_1_with_the_reason, .init = workdir_make, .fini = workdir_remove)
{
    static const struct {
        const char *argv[6];
        const char *prog;
    } cases[] = {
        {{SOK3_CLI_PATH, "list", NULL}, "sok3 list"},
        {{SOK3_CLI_PATH, "info", "paper_s4", NULL}, "sok3 info"},
        {{SOK3_CLI_PATH, "--help", NULL}, "sok3"},
        {{SOK3_CLI_PATH, "list", "--help", NULL}, "sok3 list"},
        {{SOK3_CLI_PATH, "run", "--help", NULL}, "sok3 run"},
        {{SOK3_CLI_PATH, "run", "paper_s4", NULL}, "sok3 run"},
        {{SOK3_CLI_PATH, "run", "paper_s4", "--attitude", "rk4", NULL}, "sok3 run"},
        {{SOK3_CLI_PATH, "run", PAPER_S4_TOML, NULL}, "sok3 run"},
        {{SOK3GEN_PATH, "--help", NULL}, "sok3gen"},
        {{SOK3GEN_PATH, "--version", NULL}, "sok3gen"},
        {{SOK3GEN_PATH, "--resolve", PAPER_S4_TOML, NULL}, "sok3gen"},
        {{SOK3REF_PATH, PAPER_S4_TOML, "--t-end", "1", NULL}, "sok3ref"},
    };
    static const struct {
        const char *to, *reason;
    } sinks[] = {{"/dev/full", "No space left on device"}, {"", "Bad file descriptor"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i)
        for (size_t k = 0; k < 2; ++k) {
            char want[256];
            snprintf(want, sizeof want, "%s: cannot write output: %s\n", cases[i].prog, sinks[k].reason);
            proc_stdout = sinks[k].to;
            struct proc_output o = proc_run(cases[i].argv);
            proc_stdout = NULL;
            cr_expect_eq(o.status, 1, "%s %s, stdout %s: status %d", cases[i].argv[0], cases[i].argv[1],
                         sinks[k].to[0] ? sinks[k].to : "closed", o.status);
            cr_expect_str_eq(o.err, want, "%s %s, stdout %s", cases[i].argv[0], cases[i].argv[1],
                             sinks[k].to[0] ? sinks[k].to : "closed");
            proc_output_free(&o);
        }
}

/* With stderr closed, the descriptor 2 gets /dev/null at start-up: a message cannot land in the
 * output a command opens later (or in a pipe), and the status still says what happened. */
Test(cli, a_closed_stderr_changes_only_the_messages, .init = workdir_make, .fini = workdir_remove)
{
    proc_stderr_closed = 1;
    struct proc_output o = sok3("run", "paper_s4", "--dt", "10", "--t-end", "20", NULL);
    struct proc_output bad = sok3("run", PAPER_S4_TOML, "--dt", "x", NULL);
    proc_stderr_closed = 0;
    cr_expect_eq(o.status, 1);
    struct csv c = parse_csv(o.out);
    cr_expect_gt(c.n, 0);
    csv_free(&c);
    cr_expect_eq(bad.status, 2);
    cr_expect_str_empty(bad.out);
    proc_output_free(&o);
    proc_output_free(&bad);
}

/* ------------------------------------------------------------------------------------ */
/* Scene files                                                                          */

Test(cli, the_paper_s4_file_gives_the_compiled_in_output, .init = workdir_make, .fini = workdir_remove)
{
    struct proc_output a = sok3("run", "paper_s4", NULL);
    struct proc_output b = sok3("run", PAPER_S4_TOML, NULL);
    cr_assert_eq(a.status, 0, "stderr: %s", a.err);
    cr_assert_eq(b.status, 0, "stderr: %s", b.err);
    cr_expect_str_empty(b.err);
    cr_expect(strlen(a.out) > 1000);
    cr_expect_str_eq(b.out, a.out, "the file's output differs from the compiled-in scene's");
    proc_output_free(&a);
    proc_output_free(&b);
}

/* A copy of paper_s4.toml with one replacement, written to the work directory. */
static void write_variant(char *path, const char *name, const char *from, const char *to)
{
    char *src = read_text(PAPER_S4_TOML);
    char *named = replace(src, "name = \"paper_s4\"", name);
    char *text = from ? replace(named, from, to) : named;
    workdir_path(path, "variant.toml");
    write_text(path, text);
    if (text != named) free(text);
    free(named);
    free(src);
}

/* The exact flow from the command line: rows of the closed form, H and K to round-off. */
Test(cli, the_exact_flow_runs_every_scene_of_bounded_orbits, .init = workdir_make, .fini = workdir_remove)
{
    struct proc_output o = sok3("run", "paper_s4", "--method", "exact_flow", "--t-end", "30", NULL);
    cr_assert_eq(o.status, 0, "stderr: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq(c.n, 241);
    proc_output_free(&o);
    csv_free(&c);
    struct proc_output f = sok3("run", SOK3_SOURCE_DIR "/scenes/three_gains.toml", "--method", "exact_flow", NULL);
    cr_expect_eq(f.status, 0, "a scene file on its own model: %s", f.err);
    proc_output_free(&f);
}

/* A body whose every orbit blows up (eps2 = 2: all b_i > 0): Lewis-Simo fails near t* and says
 * when the solution ends, as does the exact flow, at once; status 1 either way. */
Test(cli, a_blowup_scene_says_when_the_solution_ends, .init = workdir_make, .fini = workdir_remove)
{
    char path[PROC_PATH_LEN];
    write_variant(path, "name = \"blowup\"", "gains = [\"0\", \"0\", \"5\"]", "gains = [\"0\", \"2\", \"0\"]");
    struct proc_output info = sok3("info", path, NULL);
    cr_assert_eq(info.status, 0, "%s", info.err);
    cr_expect(strstr(info.out, "orbit    blow-up in finite time at t = ") != NULL, "sok3 info: %s", info.out);
    proc_output_free(&info);
    const char *methods[] = {"lewis_simo", "exact_flow"};
    for (int k = 0; k < 2; ++k) {
        struct proc_output o = sok3("run", path, "--method", methods[k], NULL);
        cr_expect_eq(o.status, 1, "%s: status %d", methods[k], o.status);
        cr_expect(is_one_line(o.err) && strstr(o.err, "blows up") && strstr(o.err, " at t = "),
                  "%s: %s", methods[k], o.err);
        proc_output_free(&o);
    }
}

Test(cli, another_body_runs_on_the_parametric_model, .init = workdir_make, .fini = workdir_remove)
{
    char path[PROC_PATH_LEN];
    write_variant(path, "name = \"custom\"", "inertia = [\"1\", \"7/10\", \"2/5\"]",
                  "inertia = [\"1\", \"3/4\", \"1/2\"]");
    struct proc_output o = sok3("run", path, NULL);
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
    struct proc_output p = sok3("run", "paper_s4", NULL);
    cr_expect(strcmp(p.out, o.out) != 0);
    proc_output_free(&p);
    csv_free(&c);
    proc_output_free(&o);
}

Test(cli, a_renamed_paper_s4_agrees_with_the_specialised_kernels, .init = workdir_make, .fini = workdir_remove)
{
    char path[PROC_PATH_LEN];
    write_variant(path, "name = \"copy\"", NULL, NULL);
    struct proc_output a = sok3("run", "paper_s4", NULL);
    struct proc_output b = sok3("run", path, NULL);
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
    proc_output_free(&a);
    proc_output_free(&b);
}

Test(cli, a_scene_file_may_use_a_method_it_does_not_list, .init = workdir_make, .fini = workdir_remove)
{
    /* stabilized_s7's file lists only lewis_simo (its model paper_s4, shared with paper_s4, has
     * munthe_kaas's kernels too) */
    struct proc_output o =
        sok3("run", SOK3_SOURCE_DIR "/scenes/stabilized_s7.toml", "--method", "munthe_kaas", "--t-end", "1", NULL);
    cr_expect_eq(o.status, 0, "stderr: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq(c.n, 11);
    csv_free(&c);
    /* and so does the compiled-in scene, on the same kernels: the same rows */
    struct proc_output b = sok3("run", "stabilized_s7", "--method", "munthe_kaas", "--t-end", "1", NULL);
    cr_expect_eq(b.status, 0, "stderr: %s", b.err);
    cr_expect_str_eq(b.out, o.out);
    proc_output_free(&b);
    proc_output_free(&o);

    char path[PROC_PATH_LEN];
    write_variant(path, "name = \"mk_only\"", "dynamics = [\"lewis_simo\", \"munthe_kaas\"]",
                  "dynamics = [\"munthe_kaas\"]");
    o = sok3("run", path, "--method", "lewis_simo", "--t-end", "1", NULL);
    cr_expect_eq(o.status, 0, "stderr: %s", o.err);
    proc_output_free(&o);
    o = sok3("run", path, "--t-end", "1", NULL);
    cr_expect_eq(o.status, 0, "stderr: %s", o.err);
    proc_output_free(&o);
}

Test(cli, a_scene_file_with_a_different_dt_uses_it, .init = workdir_make, .fini = workdir_remove)
{
    char path[PROC_PATH_LEN];
    write_variant(path, "name = \"paper_s4\"", "dt = \"1/8\"", "dt = \"1/4\"");
    struct proc_output o = sok3("run", path, "--t-end", "1", NULL);
    cr_assert_eq(o.status, 0, "stderr: %s", o.err);
    struct csv c = parse_csv(o.out);
    cr_expect_eq(c.n, 5);
    cr_expect_eq(c.row[1][0], 0.25);
    csv_free(&c);
    proc_output_free(&o);
}

/* ------------------------------------------------------------------------------------ */
/* Scene files are read by the generator: its messages, resolved scenes, no generator        */

/* A bad scene file gets exactly the message `sok3gen --resolve` gives (status 2, one line,
 * nothing on stdout). The messages themselves are tested once, in tests/test_scene_errors.c. */
static void expect_generator_message(const char *toml)
{
    char path[PROC_PATH_LEN];
    workdir_path(path, "scene.toml");
    write_text(path, toml);
    struct proc_output gen = sok3gen("--resolve", path, NULL), run = sok3("run", path, NULL),
                       info = sok3("info", path, NULL);
    cr_expect_eq(gen.status, 2, "sok3gen --resolve: status %d", gen.status);
    cr_expect_eq(run.status, 2, "sok3 run: status %d", run.status);
    cr_expect_eq(info.status, 2, "sok3 info: status %d", info.status);
    cr_expect(is_one_line(gen.err) && strncmp(gen.err, path, strlen(path)) == 0, "%s", gen.err);
    cr_expect_str_eq(run.err, gen.err);
    cr_expect_str_eq(info.err, gen.err);
    cr_expect_str_empty(run.out);
    cr_expect_str_empty(info.out);
    proc_output_free(&gen);
    proc_output_free(&run);
    proc_output_free(&info);
}

Test(cli, a_bad_scene_file_gets_the_generators_message, .init = workdir_make, .fini = workdir_remove)
{
    char *src = read_text(PAPER_S4_TOML);
    char *syntax = replace(src, "[body]", "[body");
    char *domain = replace(src, "[body]", "[body]\nmass = 1");
    expect_generator_message(syntax);
    expect_generator_message(domain);
    expect_generator_message("name = \"t\"\n");
    free(syntax);
    free(domain);
    free(src);
}

/* Scene text printed to a terminal carries no raw control byte (issue 13, item 1): ESC, C1
 * controls and newlines are shown escaped, other UTF-8 as it is; the same for an argument in a
 * message. */
Test(cli, info_shows_scene_text_without_control_bytes, .init = workdir_make, .fini = workdir_remove)
{
    char *src = read_text(PAPER_S4_TOML), path[PROC_PATH_LEN];
    char *toml = replace(src, "description = \"", "description = \"\\u001b[2J\\u0085\\n\\\\ \\u00e9 ");
    workdir_path(path, "scene.toml");
    write_text(path, toml);
    struct proc_output o = sok3("info", path, NULL);
    cr_expect_eq(o.status, 0, "status %d: %s", o.status, o.err);
    for (const unsigned char *p = (const unsigned char *)o.out; *p; ++p)
        cr_expect((*p >= 0x20 && *p != 0x7f && !(p[0] == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f)) || *p == '\n',
                  "raw control byte 0x%02x in: %s", *p, o.out);
    cr_expect_not_null(strstr(o.out, "\n         \\x1b[2J\\u0085\\n\\\\ \303\251 Paper"), "%s", o.out);
    proc_output_free(&o);
    expect_usage_error(sok3("run", "paper_s4", "--dt", "1\033[2J", NULL), "--dt with ESC");
    o = sok3("run", "paper_s4", "--dt", "1\033[2J\n", NULL);
    cr_expect_str_eq(o.err, "sok3 run: --dt 1\\x1b[2J\\n: expected a positive decimal or fraction\n");
    proc_output_free(&o);
    free(toml);
    free(src);
}

Test(cli, a_missing_scene_file, .init = workdir_make, .fini = workdir_remove)
{
    char path[PROC_PATH_LEN], expected[2 * PROC_PATH_LEN];
    workdir_path(path, "missing.toml");
    struct proc_output o = sok3("run", path, NULL);
    snprintf(expected, sizeof expected, "%s: cannot read scene file: %s\n", path, strerror(ENOENT));
    cr_expect_eq(o.status, 2);
    cr_expect_str_eq(o.err, expected);
    cr_expect_str_empty(o.out);
    proc_output_free(&o);
    /* a directory is said to be one (it opens, and reads as EISDIR) */
    workdir_path(path, "folder.toml");
    cr_assert_eq(mkdir(path, 0700), 0);
    o = sok3("run", path, NULL);
    snprintf(expected, sizeof expected, "%s: a directory, not a scene file\n", path);
    cr_expect_eq(o.status, 2);
    cr_expect_str_eq(o.err, expected);
    proc_output_free(&o);
}

/* `sok3gen --resolve FILE > R`: R runs as FILE does, without the generator. */
static void write_resolved(char *path, const char *toml)
{
    struct proc_output gen = sok3gen("--resolve", toml, NULL);
    cr_assert_eq(gen.status, 0, "%s", gen.err);
    cr_assert(strncmp(gen.out, "# sok3 resolved scene", 21) == 0, "%s", gen.out);
    workdir_path(path, "resolved.txt");
    write_text(path, gen.out);
    proc_output_free(&gen);
}

Test(cli, a_resolved_scene_runs_as_its_scene_file, .init = workdir_make, .fini = workdir_remove)
{
    char resolved[PROC_PATH_LEN];
    write_resolved(resolved, PAPER_S4_TOML);
    /* and --attitude with every method: the optional kernels they need come along */
    const char *variants[2 + NATTITUDE][3] = {{"--every", "8", NULL}, {"--method", "munthe_kaas", NULL}};
    for (int k = 0; k < NATTITUDE; ++k) {
        variants[2 + k][0] = "--attitude";
        variants[2 + k][1] = attitude_methods[k].name;
    }
    for (int i = 0; i < 2 + NATTITUDE; ++i) {
        struct proc_output a = sok3("run", PAPER_S4_TOML, variants[i][0], variants[i][1], NULL);
        struct proc_output b = sok3("run", resolved, variants[i][0], variants[i][1], NULL);
        struct proc_output c = sok3("run", "paper_s4", variants[i][0], variants[i][1], NULL);
        cr_assert(a.status == 0 && b.status == 0 && c.status == 0, "%s%s%s", a.err, b.err, c.err);
        cr_expect(strlen(a.out) > 1000);
        cr_expect_str_eq(b.out, a.out, "%s %s", variants[i][0], variants[i][1]);
        cr_expect_str_eq(c.out, a.out, "%s %s", variants[i][0], variants[i][1]);
        proc_output_free(&a);
        proc_output_free(&b);
        proc_output_free(&c);
    }
    struct proc_output a = sok3("info", PAPER_S4_TOML, NULL), b = sok3("info", resolved, NULL),
                       c = sok3("info", "paper_s4", NULL);
    cr_assert(a.status == 0 && b.status == 0 && c.status == 0);
    cr_expect_str_eq(b.out, a.out);
    cr_expect_str_eq(c.out, a.out);
    proc_output_free(&a);
    proc_output_free(&b);
    proc_output_free(&c);
}

static void expect_resolved_error(const char *from, const char *to, const char *tail);

/* Every scene sok3gen resolves, sok3 reads (found by fuzz_scene's round trip): a description of
 * 511 control bytes is a resolved line of 2058 bytes, once "line too long"; a step count beyond
 * long long is not written, and a resolved file that has one is refused. */
Test(cli, a_resolved_scene_of_the_longest_description_runs, .init = workdir_make, .fini = workdir_remove)
{
    static char toml[8192], path[PROC_PATH_LEN], resolved[PROC_PATH_LEN];
    char *p = toml + sprintf(toml, "name = \"t\"\ndescription = \"");
    for (int i = 0; i < 511; ++i) p += sprintf(p, "\\u0001");
    sprintf(p, "\"\n[body]\ninertia = [1, 0.7, 0.4]\n[control]\ngains = [0, 0, 5]\n[initial]\npi = [0, 1, 0]\n"
               "[run]\ndt = \"1e-300\"\nt_end = \"1e300\"\n");
    workdir_path(path, "long.toml");
    write_text(path, toml);
    write_resolved(resolved, path);
    char *text = read_text(resolved);
    cr_expect(strstr(text, "\nsteps = ") == NULL, "%s", text);
    free(text);
    struct proc_output o = sok3("info", resolved, NULL);
    cr_expect_eq(o.status, 0, "status %d: %s", o.status, o.err);
    proc_output_free(&o);
    expect_resolved_error("dt = 0x1p-3\n", "dt = 0x1p-3\nsteps = 9223372036854775808\n",
                          ":12: steps: expected a positive integer of at most 2^63 - 1");
}

/* A damaged resolved scene: status 2, one line "PATH:LINE: KEY: REASON" (or "PATH: KEY: REASON"
 * for a missing key), nothing on stdout. */
static void expect_resolved_error(const char *from, const char *to, const char *tail)
{
    char resolved[PROC_PATH_LEN], expected[2 * PROC_PATH_LEN];
    write_resolved(resolved, PAPER_S4_TOML);
    char *text = read_text(resolved);
    char *bad = replace(text, from, to);
    write_text(resolved, bad);
    struct proc_output o = sok3("run", resolved, NULL);
    snprintf(expected, sizeof expected, "%s%s\n", resolved, tail);
    cr_expect_eq(o.status, 2, "status %d for %s", o.status, tail);
    cr_expect_str_eq(o.err, expected);
    cr_expect_str_empty(o.out);
    proc_output_free(&o);
    free(bad);
    free(text);
}

Test(cli, a_damaged_resolved_scene_is_refused, .init = workdir_make, .fini = workdir_remove)
{
    expect_resolved_error("dt = 0x1p-3\n", "", ": dt: missing (the file is not complete: write it again with sok3gen --resolve)");
    expect_resolved_error("dt = 0x1p-3\n", "dt = 0x1p-3 7\n", ":11: dt: expected finite numbers");
    expect_resolved_error("dt = 0x1p-3\n", "dt = -0x1p-3\n", ":11: dt: expected a positive number");
    expect_resolved_error("dt = 0x1p-3\n", "dt = inf\n", ":11: dt: expected finite numbers");
    expect_resolved_error("gains = 0x0p+0 0x0p+0 0x1.4p+2\n", "gains = 0x0p+0 0x0p+0\n", ":8: gains: expected finite numbers");
    expect_resolved_error("format = 1\n", "format = 2\n", ":3: format: unknown format (this sok3 reads format 1)");
    expect_resolved_error("dt = 0x1p-3\n", "dt = 0x1p-3\ndt = 0x1p-3\n", ":12: dt: given twice");
    expect_resolved_error("dt = 0x1p-3\n", "dt: 0x1p-3\n", ":11: expected KEY = VALUE");
    expect_resolved_error("dt = 0x1p-3\n", "mass = 1\n", ":11: mass: unknown key");
    expect_resolved_error("dynamics = lewis_simo", "dynamics = lewis", ":14: dynamics: unknown method name");
    expect_resolved_error("name = paper_s4", "name = paper s4", ":4: name: expected a C identifier of at most 127 characters");
    expect_resolved_error("model = paper_s4", "model = paper s4", ":5: model: expected a C identifier of at most 127 characters");
}

/* A resolved scene edited by hand is held to the scene's rules (docs/scene-format.md, "Validation,
 * in order"), on its doubles: what sok3gen checked on the exact values, checked again on the text
 * the command reads. */
Test(cli, a_resolved_scene_is_held_to_the_scenes_rules, .init = workdir_make, .fini = workdir_remove)
{
    expect_resolved_error("name = paper_s4", "name = 4paper", ":4: name: expected a C identifier of at most 127 characters");
    expect_resolved_error("model = paper_s4", "model = parametric", ":5: model: \"parametric\" is reserved for the parametric model");
    expect_resolved_error("inertia = 0x1p+0 ", "inertia = 0x1.6p-1 ", ":7: inertia: require I1 > I2 > I3 > 0 (in double)");
    expect_resolved_error("inertia = 0x1p+0 ", "inertia = 0x1p+1 ", ":7: inertia: triangle inequality I2 + I3 >= I1 violated (in double)");
    expect_resolved_error("gains = 0x0p+0 0x0p+0 0x1.4p+2", "gains = 0x0p+0 0x1p+0 0x1.4p+2",
                          ":8: gains: eps2 = 1 (in double) makes I2 (1 - eps2) = 0, so H (eq. 8) is undefined");
    expect_resolved_error("attitude0 = 0x0p+0 0x0p+0 0x0p+0 0x1p+0", "attitude0 = 0x0p+0 0x0p+0 0x0p+0 0x0p+0",
                          ":10: attitude0: require a unit quaternion, got norm 0");
    expect_resolved_error("steps = 240", "steps = 241", ":13: steps: not t_end / dt = 240 (in double)");
    expect_resolved_error("dynamics = lewis_simo munthe_kaas", "dynamics = lewis_simo lewis_simo", ":14: dynamics: a method named twice");
    expect_resolved_error("attitude = mrp_heun", "attitude = rk4 mrp_heun", ":15: attitude: a method named twice");
    expect_resolved_error("precision = double", "precision = double quad", ":16: precision: unknown real type");
    expect_resolved_error("precision = double", "precision = long_double double", ":16: precision: expected double first");
    expect_resolved_error("precision = double", "precision = double float128 float128", ":16: precision: a real type named twice");
}

Test(cli, without_the_generator_a_scene_file_gets_a_clear_message, .init = workdir_make, .fini = workdir_remove)
{
    /* A copy of sok3 in a folder without sok3gen, with no sok3gen on PATH and SOK3GEN unset. */
    char copy[PROC_PATH_LEN], resolved[PROC_PATH_LEN];
    workdir_path(copy, "sok3");
    char *bin = read_text(SOK3_CLI_PATH);
    struct stat st;
    cr_assert_eq(stat(SOK3_CLI_PATH, &st), 0);
    FILE *f = fopen(copy, "wb");
    cr_assert_not_null(f);
    cr_assert_eq(fwrite(bin, 1, (size_t)st.st_size, f), (size_t)st.st_size);
    cr_assert_eq(fclose(f), 0);
    cr_assert_eq(chmod(copy, 0700), 0);
    free(bin);
    write_resolved(resolved, PAPER_S4_TOML);
    struct proc_output o = proc_runl("/usr/bin/env", "-i", "PATH=/nonexistent", copy, "run", PAPER_S4_TOML, NULL);
    cr_expect_eq(o.status, 2);
    cr_expect(is_one_line(o.err) && strstr(o.err, "needs the generator sok3gen, and none was found") &&
                  strstr(o.err, PAPER_S4_TOML) && strstr(o.err, "sok3gen --resolve"),
              "%s", o.err);
    cr_expect_str_empty(o.out);
    proc_output_free(&o);
    /* ... and a resolved scene still runs. */
    o = proc_runl("/usr/bin/env", "-i", "PATH=/nonexistent", copy, "run", resolved, "--t-end", "1", NULL);
    cr_expect_eq(o.status, 0, "%s", o.err);
    cr_expect_str_empty(o.err);
    proc_output_free(&o);
    /* SOK3GEN names the generator; one that cannot run is said so. */
    o = proc_runl("/usr/bin/env", "-i", "SOK3GEN=/nonexistent/sok3gen", copy, "run", PAPER_S4_TOML, NULL);
    cr_expect_eq(o.status, 2);
    cr_expect(is_one_line(o.err) && strstr(o.err, "cannot run /nonexistent/sok3gen"), "%s", o.err);
    proc_output_free(&o);
    o = proc_runl("/usr/bin/env", "-i", "SOK3GEN=" SOK3GEN_PATH, copy, "run", PAPER_S4_TOML, "--t-end", "1", NULL);
    cr_expect_eq(o.status, 0, "%s", o.err);
    proc_output_free(&o);
}

/* --attitude appends q1..q4 (and s1..s3 for the MRP methods): unit quaternions from the scene's
   initial attitude. */
static void expect_attitude_columns(const char *method, int mrp)
{
    struct proc_output o = sok3("run", "paper_s4", "--attitude", method, "--every", "8", NULL);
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
    proc_output_free(&o);
}

Test(cli, run_with_an_attitude_method_appends_the_quaternion, .init = workdir_make, .fini = workdir_remove)
{
    for (int k = 0; k < NATTITUDE; ++k)
        expect_attitude_columns(attitude_methods[k].name, attitude_methods[k].mrp);
}

Test(cli, attitude_errors_are_status_2, .init = workdir_make, .fini = workdir_remove)
{
    expect_usage_error(sok3("run", "paper_s4", "--attitude", "euler", NULL), "unknown attitude method");
    /* three_gains (its own model) lists no attitude method: its model has the core kernels and the
     * dynamics', so a method runs on it exactly when it needs neither mrp_rate nor omega_dot */
    int refused = 0, ran = 0;
    for (int k = 0; k < NATTITUDE; ++k) {
        struct proc_output o = sok3("run", "three_gains", "--attitude", attitude_methods[k].name, "--t-end", "1", NULL);
        if (attitude_methods[k].kernels & (SOK3_NEEDS_MRP_RATE | SOK3_NEEDS_OMEGA_DOT)) {
            expect_usage_error(o, "attitude method the scene's model lacks");
            ++refused;
        } else {
            cr_expect_eq(o.status, 0, "%s on three_gains: %s", attitude_methods[k].name, o.err);
            proc_output_free(&o);
            ++ran;
        }
    }
    cr_expect(refused > 0 && ran > 0, "%d refused, %d ran", refused, ran);
    expect_usage_error(sok3("run", "paper_s4", "--attitude", NULL), "missing attitude value");
}
