/* The checked-in generated/ folder is exactly what sok3gen writes today, and it compiles
 * clean under the strictest flags; a failed certificate writes nothing.
 *
 * Compile definitions: SOK3GEN_PATH (the generator), SOK3_SOURCE_DIR, SOK3_C_COMPILER.
 */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>

#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const char *const scenes[] = {"paper_s4", "free_body", "stabilized_s7", "three_gains", "definite_k", "parametric"};
enum { nscenes = sizeof scenes / sizeof scenes[0] };

/* Runs argv with stdout+stderr to the file `log`; returns the exit status (or -1). */
static int run(char *const argv[], const char *log)
{
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        execv(argv[0], argv);
        _exit(127);
    }
    int st = 0;
    if (waitpid(pid, &st, 0) != pid) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    size_t r;
    while (buf && (r = fread(buf + len, 1, cap - len, f)) > 0) {
        len += r;
        if (len == cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                buf = NULL;
            }
            buf = nb;
        }
    }
    fclose(f);
    *n = len;
    return buf;
}

static void make_tmp(char *dir, size_t n)
{
    snprintf(dir, n, "/tmp/sok3_regen.XXXXXX");
    cr_assert_not_null(mkdtemp(dir), "mkdtemp failed");
}

static void remove_tree(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    cr_expect_eq(system(cmd), 0);
}

static int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) ++n;
    closedir(d);
    return n;
}

/* Generate `scene` into tmp/<scene> and return 1 if the three files equal generated/<scene>/. */
static void regenerate_and_compare(const char *scene)
{
    char tmp[256], out[512], path[512], log[512];
    make_tmp(tmp, sizeof tmp);
    snprintf(out, sizeof out, "%s/%s", tmp, scene);
    snprintf(log, sizeof log, "%s/log", tmp);
    snprintf(path, sizeof path, "%s/scenes/%s.toml", SOK3_SOURCE_DIR, scene);
    int parametric = strcmp(scene, "parametric") == 0;
    char *argv_scene[] = {SOK3GEN_PATH, path, "-o", out, "--quiet", NULL};
    char *argv_param[] = {SOK3GEN_PATH, "--parametric", "-o", out, "--quiet", NULL};
    cr_assert_eq(run(parametric ? argv_param : argv_scene, log), 0, "sok3gen failed for %s (see %s)", scene, log);
    const char *files[3][2] = {{"sok3_", ".h"}, {"sok3_", ".c"}, {"", ".audit.md"}};
    for (int i = 0; i < 3; ++i) {
        char a[600], b[600];
        snprintf(a, sizeof a, "%s/%s%s%s", out, files[i][0], scene, files[i][1]);
        snprintf(b, sizeof b, "%s/generated/%s/%s%s%s", SOK3_SOURCE_DIR, scene, files[i][0], scene, files[i][1]);
        size_t na = 0, nb = 0;
        char *ca = slurp(a, &na), *cb = slurp(b, &nb);
        cr_assert_not_null(ca, "%s not written", a);
        cr_assert_not_null(cb, "%s missing: regenerate with `cmake --build build --target regenerate`", b);
        cr_expect(na == nb && memcmp(ca, cb, na) == 0,
                  "%s differs from the regenerated %s: run `cmake --build build --target regenerate` and commit", b, a);
        free(ca);
        free(cb);
    }
    cr_expect_eq(count_entries(out), 3, "sok3gen wrote other files than the model's three");
    remove_tree(tmp);
}

TestSuite(regenerate, .timeout = 300);

Test(regenerate, paper_s4_is_identical_to_checked_in) { regenerate_and_compare("paper_s4"); }
Test(regenerate, free_body_is_identical_to_checked_in) { regenerate_and_compare("free_body"); }
Test(regenerate, stabilized_s7_is_identical_to_checked_in) { regenerate_and_compare("stabilized_s7"); }
Test(regenerate, three_gains_is_identical_to_checked_in) { regenerate_and_compare("three_gains"); }
Test(regenerate, definite_k_is_identical_to_checked_in) { regenerate_and_compare("definite_k"); }
Test(regenerate, parametric_is_identical_to_checked_in) { regenerate_and_compare("parametric"); }

Test(regenerate, two_runs_write_identical_files)
{
    char tmp[256], a[512], b[512], path[512], log[512];
    make_tmp(tmp, sizeof tmp);
    snprintf(path, sizeof path, "%s/scenes/three_gains.toml", SOK3_SOURCE_DIR);
    snprintf(log, sizeof log, "%s/log", tmp);
    snprintf(a, sizeof a, "%s/1/three_gains", tmp);
    snprintf(b, sizeof b, "%s/2/three_gains", tmp);
    char *av[] = {SOK3GEN_PATH, path, "-o", a, "--quiet", NULL};
    char *bv[] = {SOK3GEN_PATH, path, "-o", b, "--quiet", NULL};
    cr_assert_eq(run(av, log), 0);
    cr_assert_eq(run(bv, log), 0);
    char fa[600], fb[600];
    snprintf(fa, sizeof fa, "%s/sok3_three_gains.c", a);
    snprintf(fb, sizeof fb, "%s/sok3_three_gains.c", b);
    size_t na = 0, nb = 0;
    char *ca = slurp(fa, &na), *cb = slurp(fb, &nb);
    cr_assert(ca && cb);
    cr_expect(na == nb && memcmp(ca, cb, na) == 0, "two runs differ");
    cr_expect(strstr(ca, "DO NOT EDIT") != NULL, "no DO NOT EDIT banner");
    cr_expect(strstr(ca, "Inputs hash") != NULL, "no inputs hash in the banner");
    cr_expect(strstr(ca, "/tmp") == NULL, "a machine path leaked into the generated file");
    free(ca);
    free(cb);
    remove_tree(tmp);
}

/* Every generated file compiles with the strictest flags at -O0 and -O2. */
Test(regenerate, generated_code_compiles_with_strict_warnings)
{
    char tmp[256], log[512];
    make_tmp(tmp, sizeof tmp);
    snprintf(log, sizeof log, "%s/log", tmp);
    char inc_rt[600];
    snprintf(inc_rt, sizeof inc_rt, "-I%s/runtime/include", SOK3_SOURCE_DIR);
    for (int i = 0; i < nscenes; ++i)
        for (int o = 0; o < 2; ++o) {
            char src[600], inc[600], obj[600];
            snprintf(src, sizeof src, "%s/generated/%s/sok3_%s.c", SOK3_SOURCE_DIR, scenes[i], scenes[i]);
            snprintf(inc, sizeof inc, "-I%s/generated/%s", SOK3_SOURCE_DIR, scenes[i]);
            snprintf(obj, sizeof obj, "%s/%s.o", tmp, scenes[i]);
            char *argv[] = {SOK3_C_COMPILER, "-std=c11", o ? "-O2" : "-O0", "-Wall", "-Wextra", "-Wpedantic",
                            "-Wconversion", "-Wdouble-promotion", "-Werror", "-ffp-contract=off", inc_rt, inc,
                            "-c", src, "-o", obj, NULL};
            cr_expect_eq(run(argv, log), 0, "%s does not compile cleanly at %s (see %s)", src, o ? "-O2" : "-O0", log);
        }
    remove_tree(tmp);
}

/* A failed certificate is a generator error: exit 1, a message naming it, nothing written. */
static void fault_is_caught(const char *fault, const char *certificate)
{
    char tmp[256], out[512], path[512], log[512], opt[64];
    make_tmp(tmp, sizeof tmp);
    snprintf(out, sizeof out, "%s/out", tmp);
    snprintf(log, sizeof log, "%s/log", tmp);
    snprintf(path, sizeof path, "%s/scenes/paper_s4.toml", SOK3_SOURCE_DIR);
    snprintf(opt, sizeof opt, "--inject-fault=%s", fault);
    char *argv[] = {SOK3GEN_PATH, path, "-o", out, opt, NULL};
    cr_expect_eq(run(argv, log), 1);
    size_t n = 0;
    char *text = slurp(log, &n);
    cr_assert_not_null(text);
    char expect[200];
    snprintf(expect, sizeof expect, "sok3gen: paper_s4: certificate %s failed", certificate);
    cr_expect(strstr(text, expect) != NULL, "expected \"%s\" in: %.*s", expect, (int)n, text);
    free(text);
    struct stat st;
    cr_expect(stat(out, &st) != 0 || count_entries(out) == 0, "files were written despite a failed certificate");
    remove_tree(tmp);
}

Test(regenerate, wrong_rhs_sign_fails_its_certificate) { fault_is_caught("rhs_sign", "rhs_is_forced_euler"); }
Test(regenerate, wrong_jacobian_fails_its_certificate) { fault_is_caught("jacobian", "ls_jacobian_is_derivative"); }
Test(regenerate, cay_in_place_of_c_fails_its_certificates) { fault_is_caught("cayley", "c_is_inverse_of_cayley"); }
