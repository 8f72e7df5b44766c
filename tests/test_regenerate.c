/* The checked-in generated/ folder is exactly what sok3gen writes today (so two runs write the
 * same bytes, whatever the process layout), carries the banner, and compiles clean under the
 * strictest flags. That the certificates catch a corrupted derivation is test_certify.
 *
 * Compile definitions: SOK3GEN_PATH, SOK3_SOURCE_DIR, SOK3_C_COMPILER, SOK3_DEMO_MODELS (the
 * demo models of CMakeLists.txt with their scenes: "model:scene,scene|model:scene|..."). */
#define _XOPEN_SOURCE 700
#include <criterion/criterion.h>

#include <dirent.h>

#include "proc.h"

enum { MAXMODELS = 16, MAXSCENES = 8 };

struct model {
    char name[64];
    char scenes[MAXSCENES][64];
    int nscenes;
};

/* The demo models, each with its scenes, and "parametric" (no scenes). */
static int model_list(struct model m[MAXMODELS])
{
    int n = 0;
    const char *p = SOK3_DEMO_MODELS "|parametric:";
    while (*p) {
        cr_assert(n < MAXMODELS, "bad SOK3_DEMO_MODELS");
        struct model *x = &m[n++];
        size_t k = strcspn(p, ":");
        cr_assert(k > 0 && k < 64 && p[k] == ':', "bad SOK3_DEMO_MODELS");
        memcpy(x->name, p, k);
        x->name[k] = '\0';
        p += k + 1;
        x->nscenes = 0;
        while (*p && *p != '|') {
            k = strcspn(p, ",|");
            cr_assert(x->nscenes < MAXSCENES && k > 0 && k < 64, "bad SOK3_DEMO_MODELS");
            memcpy(x->scenes[x->nscenes], p, k);
            x->scenes[x->nscenes++][k] = '\0';
            p += k + (p[k] == ',');
        }
        p += *p == '|';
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

/* Generate the model from its scenes into workdir/<model> and compare the four files with
 * generated/<model>/. */
static void regenerate_and_compare(const struct model *m)
{
    char out[PROC_PATH_LEN], paths[MAXSCENES][PROC_PATH_LEN];
    const char *argv[MAXSCENES + 6];
    int a = 0;
    workdir_path(out, m->name);
    argv[a++] = SOK3GEN_PATH;
    if (m->nscenes == 0) argv[a++] = "--parametric";
    for (int i = 0; i < m->nscenes; ++i) {
        snprintf(paths[i], sizeof paths[i], "%s/scenes/%s.toml", SOK3_SOURCE_DIR, m->scenes[i]);
        argv[a++] = paths[i];
    }
    argv[a++] = "-o";
    argv[a++] = out;
    argv[a++] = "--quiet";
    argv[a] = NULL;
    struct proc_output o = proc_run(argv);
    cr_assert_eq(o.status, 0, "sok3gen failed for %s: %s", m->name, o.err);
    cr_expect_str_empty(o.out, "--quiet printed: %s", o.out);
    proc_output_free(&o);
    const char *files[4][2] = {{"sok3_", ".h"}, {"sok3_", ".c"}, {"sok3_", "_impl.h"}, {"", ".audit.md"}};
    for (int i = 0; i < 4; ++i) {
        char fa[2 * PROC_PATH_LEN], fb[2 * PROC_PATH_LEN];
        snprintf(fa, sizeof fa, "%s/%s%s%s", out, files[i][0], m->name, files[i][1]);
        snprintf(fb, sizeof fb, "%s/generated/%s/%s%s%s", SOK3_SOURCE_DIR, m->name, files[i][0], m->name, files[i][1]);
        char *ca = read_text(fa), *cb = read_text(fb);
        cr_expect(strcmp(ca, cb) == 0,
                  "%s differs from the regenerated %s: run `cmake --build build --target regenerate` and commit", fb, fa);
        if (i < 3) {
            cr_expect(strstr(cb, "DO NOT EDIT") != NULL, "%s: no DO NOT EDIT banner", fb);
            cr_expect(strstr(cb, "Inputs hash") != NULL, "%s: no inputs hash in the banner", fb);
            cr_expect(strstr(ca, workdir) == NULL, "%s: a machine path leaked into the generated file", fa);
        }
        free(ca);
        free(cb);
    }
    cr_expect_eq(count_entries(out), 4, "sok3gen wrote other files than the model's four");
    for (int i = 0; i < m->nscenes; ++i) {
        char fb[2 * PROC_PATH_LEN], want[128];
        snprintf(fb, sizeof fb, "%s/generated/%s/sok3_%s_impl.h", SOK3_SOURCE_DIR, m->name, m->name);
        snprintf(want, sizeof want, "SOK3_F(sok3_scene_%s) = {", m->scenes[i]);
        char *cb = read_text(fb);
        cr_expect(strstr(cb, want) != NULL, "%s: no descriptor of the scene %s", fb, m->scenes[i]);
        free(cb);
    }
}

TestSuite(regenerate, .timeout = 300);

Test(regenerate, every_checked_in_model_is_what_sok3gen_writes, .init = workdir_make, .fini = workdir_remove)
{
    struct model models[MAXMODELS];
    int n = model_list(models);
    cr_assert_geq(n, 2);
    for (int i = 0; i < n; ++i) regenerate_and_compare(&models[i]);
}

/* Every generated file compiles with the strictest flags at -O0 and -O2. */
Test(regenerate, generated_code_compiles_with_strict_warnings, .init = workdir_make, .fini = workdir_remove)
{
    struct model models[MAXMODELS];
    int n = model_list(models);
    char inc_rt[PROC_PATH_LEN];
    snprintf(inc_rt, sizeof inc_rt, "-I%s/runtime/include", SOK3_SOURCE_DIR);
    for (int i = 0; i < n; ++i)
        for (int o = 0; o < 2; ++o) {
            char src[PROC_PATH_LEN], inc[PROC_PATH_LEN], obj[PROC_PATH_LEN];
            snprintf(src, sizeof src, "%s/generated/%.63s/sok3_%.63s.c", SOK3_SOURCE_DIR, models[i].name, models[i].name);
            snprintf(inc, sizeof inc, "-I%s/generated/%.63s", SOK3_SOURCE_DIR, models[i].name);
            workdir_path(obj, "x.o");
            const char *argv[] = {SOK3_C_COMPILER, "-std=c11", o ? "-O2" : "-O0", "-Wall", "-Wextra", "-Wpedantic",
                                  "-Wconversion", "-Wdouble-promotion", "-Werror", "-ffp-contract=off", inc_rt, inc,
                                  "-c", src, "-o", obj, NULL};
            struct proc_output r = proc_run(argv);
            cr_expect_eq(r.status, 0, "%s does not compile cleanly at %s: %s", src, o ? "-O2" : "-O0", r.err);
            proc_output_free(&r);
        }
}
