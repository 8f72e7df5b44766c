/* The checked-in generated/ folder is exactly what sok3gen writes today (so two runs write the
 * same bytes, whatever the process layout), carries the banner, and compiles clean under the
 * strictest flags. That the certificates catch a corrupted derivation is test_certify.
 *
 * Compile definitions: SOK3GEN_PATH, SOK3_SOURCE_DIR, SOK3_C_COMPILER, SOK3_DEMO_SCENES (the
 * demo scenes of CMakeLists.txt, separated by ','). */
#define _XOPEN_SOURCE 700
#include <criterion/criterion.h>

#include <dirent.h>

#include "proc.h"

enum { MAXSCENES = 16 };

/* The demo scenes and "parametric". */
static int scene_list(char names[MAXSCENES][64])
{
    int n = 0;
    const char *p = SOK3_DEMO_SCENES ",parametric";
    while (*p) {
        size_t k = strcspn(p, ",");
        cr_assert(n < MAXSCENES && k > 0 && k < 64, "bad SOK3_DEMO_SCENES");
        memcpy(names[n], p, k);
        names[n++][k] = '\0';
        p += k + (p[k] == ',');
    }
    return n;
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

/* Generate `scene` into workdir/<scene> and compare the four files with generated/<scene>/. */
static void regenerate_and_compare(const char *scene)
{
    char out[PROC_PATH_LEN], path[PROC_PATH_LEN];
    workdir_path(out, scene);
    snprintf(path, sizeof path, "%s/scenes/%s.toml", SOK3_SOURCE_DIR, scene);
    struct proc_output o = strcmp(scene, "parametric") == 0
                               ? proc_runl(SOK3GEN_PATH, "--parametric", "-o", out, "--quiet", NULL)
                               : proc_runl(SOK3GEN_PATH, path, "-o", out, "--quiet", NULL);
    cr_assert_eq(o.status, 0, "sok3gen failed for %s: %s", scene, o.err);
    cr_expect_str_empty(o.out, "--quiet printed: %s", o.out);
    proc_output_free(&o);
    const char *files[4][2] = {{"sok3_", ".h"}, {"sok3_", ".c"}, {"sok3_", "_impl.h"}, {"", ".audit.md"}};
    for (int i = 0; i < 4; ++i) {
        char a[2 * PROC_PATH_LEN], b[2 * PROC_PATH_LEN];
        snprintf(a, sizeof a, "%s/%s%s%s", out, files[i][0], scene, files[i][1]);
        snprintf(b, sizeof b, "%s/generated/%s/%s%s%s", SOK3_SOURCE_DIR, scene, files[i][0], scene, files[i][1]);
        char *ca = read_text(a), *cb = read_text(b);
        cr_expect(strcmp(ca, cb) == 0,
                  "%s differs from the regenerated %s: run `cmake --build build --target regenerate` and commit", b, a);
        if (i < 3) {
            cr_expect(strstr(cb, "DO NOT EDIT") != NULL, "%s: no DO NOT EDIT banner", b);
            cr_expect(strstr(cb, "Inputs hash") != NULL, "%s: no inputs hash in the banner", b);
            cr_expect(strstr(ca, workdir) == NULL, "%s: a machine path leaked into the generated file", a);
        }
        free(ca);
        free(cb);
    }
    cr_expect_eq(count_entries(out), 4, "sok3gen wrote other files than the model's four");
}

TestSuite(regenerate, .timeout = 300);

Test(regenerate, every_checked_in_model_is_what_sok3gen_writes, .init = workdir_make, .fini = workdir_remove)
{
    char names[MAXSCENES][64];
    int n = scene_list(names);
    cr_assert_geq(n, 2);
    for (int i = 0; i < n; ++i) regenerate_and_compare(names[i]);
}

/* Every generated file compiles with the strictest flags at -O0 and -O2. */
Test(regenerate, generated_code_compiles_with_strict_warnings, .init = workdir_make, .fini = workdir_remove)
{
    char names[MAXSCENES][64];
    int n = scene_list(names);
    char inc_rt[PROC_PATH_LEN];
    snprintf(inc_rt, sizeof inc_rt, "-I%s/runtime/include", SOK3_SOURCE_DIR);
    for (int i = 0; i < n; ++i)
        for (int o = 0; o < 2; ++o) {
            char src[PROC_PATH_LEN], inc[PROC_PATH_LEN], obj[PROC_PATH_LEN];
            snprintf(src, sizeof src, "%s/generated/%s/sok3_%s.c", SOK3_SOURCE_DIR, names[i], names[i]);
            snprintf(inc, sizeof inc, "-I%s/generated/%s", SOK3_SOURCE_DIR, names[i]);
            workdir_path(obj, "x.o");
            const char *argv[] = {SOK3_C_COMPILER, "-std=c11", o ? "-O2" : "-O0", "-Wall", "-Wextra", "-Wpedantic",
                                  "-Wconversion", "-Wdouble-promotion", "-Werror", "-ffp-contract=off", inc_rt, inc,
                                  "-c", src, "-o", obj, NULL};
            struct proc_output r = proc_run(argv);
            cr_expect_eq(r.status, 0, "%s does not compile cleanly at %s: %s", src, o ? "-O2" : "-O0", r.err);
            proc_output_free(&r);
        }
}
