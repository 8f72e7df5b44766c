/* Results are reproducible across optimisation levels: the kit (runtime and generated kernels,
 * built with -ffp-contract=off and never -ffast-math) compiled at -O0 and at -O2 writes
 * byte-identical trajectories.
 *
 * Compile definitions: SOK3_SOURCE_DIR, SOK3_BINARY_DIR (for the configured scene table),
 * SOK3_C_COMPILER. */
#define _POSIX_C_SOURCE 200809L
#include <criterion/criterion.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)len + 1);
    *n = buf ? fread(buf, 1, (size_t)len, f) : 0;
    fclose(f);
    return buf;
}

static void build(const char *dir, const char *opt)
{
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && '%s' -std=c11 %s -ffp-contract=off -I'%s/runtime/include' -I'%s/generated/parametric' "
             "$(for d in '%s'/generated/*/; do printf -- '-I%%s ' \"$d\"; done) "
             "'%s'/runtime/*.c '%s'/generated/*/sok3_*.c '%s/scene_table.c' -lm -o '%s/sok3%s' > '%s/build%s.log' 2>&1",
             dir, SOK3_C_COMPILER, opt, SOK3_SOURCE_DIR, SOK3_SOURCE_DIR, SOK3_SOURCE_DIR, SOK3_SOURCE_DIR,
             SOK3_SOURCE_DIR, SOK3_BINARY_DIR, dir, opt, dir, opt);
    cr_assert_eq(system(cmd), 0, "build at %s failed (see %s/build%s.log)", opt, dir, opt);
}

static void run(const char *dir, const char *opt, const char *args, const char *out)
{
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s/sok3%s' run %s > '%s/%s'", dir, opt, args, dir, out);
    cr_assert_eq(system(cmd), 0, "sok3%s run %s failed", opt, args);
}

TestSuite(reproducible, .timeout = 300);

Test(reproducible, trajectories_are_identical_at_o0_and_o2)
{
    char dir[] = "/tmp/sok3_repro.XXXXXX";
    cr_assert_not_null(mkdtemp(dir));
    build(dir, "-O0");
    build(dir, "-O2");
    const char *const cases[] = {"paper_s4 --dt 1/64 --every 64", "paper_s4 --method munthe_kaas --every 8",
                                 "three_gains --t-end 20", "stabilized_s7 --t-end 100 --every 100"};
    for (int i = 0; i < 4; ++i) {
        run(dir, "-O0", cases[i], "o0.csv");
        run(dir, "-O2", cases[i], "o2.csv");
        char a[600], b[600];
        snprintf(a, sizeof a, "%s/o0.csv", dir);
        snprintf(b, sizeof b, "%s/o2.csv", dir);
        size_t na = 0, nb = 0;
        char *ca = slurp(a, &na), *cb = slurp(b, &nb);
        cr_assert(ca && cb && na > 100, "no output for %s", cases[i]);
        cr_expect(na == nb && memcmp(ca, cb, na) == 0, "sok3 run %s differs between -O0 and -O2", cases[i]);
        free(ca);
        free(cb);
    }
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    cr_expect_eq(system(cmd), 0);
}
