/* Results are reproducible across optimisation levels: the sok3 command (runtime, generated
 * kernels and the command itself, built with -ffp-contract=off and never -ffast-math) compiled
 * by the build as configured and once more at -O0 from the same source lists
 * (tests/CMakeLists.txt, sok3_o0) writes byte-identical trajectories.
 *
 * Compile definitions: SOK3_CLI_PATH, SOK3_CLI_O0_PATH. */
#define _XOPEN_SOURCE 700
#include <criterion/criterion.h>

#include "proc.h"

TestSuite(reproducible, .timeout = 300);

Test(reproducible, trajectories_are_identical_at_o0_and_as_built, .init = workdir_make, .fini = workdir_remove)
{
    /* every attitude method of sok3/methods.def, then the dynamics alone */
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) \
    {"run", "paper_s4", "--attitude", #name, "--t-end", "10", "--every", "8"},
    static const char *const cases[][9] = {
#include "sok3/methods.def"
        {"run", "paper_s4", "--dt", "1/64", "--every", "64"},
        {"run", "paper_s4", "--method", "munthe_kaas", "--every", "8"},
        {"run", "three_gains", "--t-end", "20"},
        {"run", "stabilized_s7", "--t-end", "100", "--every", "100"},
    };
#undef SOK3_ATTITUDE_METHOD
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const char *argv[2][12];
        for (int b = 0; b < 2; ++b) {
            argv[b][0] = b ? SOK3_CLI_O0_PATH : SOK3_CLI_PATH;
            for (int k = 0; k < 9; ++k) argv[b][k + 1] = cases[i][k];
            argv[b][10] = NULL;
        }
        struct proc_output built = proc_run(argv[0]), o0 = proc_run(argv[1]);
        cr_assert(built.status == 0 && o0.status == 0, "case %zu: status %d, %d: %s%s", i, built.status, o0.status,
                  built.err, o0.err);
        cr_assert_gt(strlen(built.out), 100, "case %zu: no output", i);
        cr_expect_str_eq(built.out, o0.out, "case %zu (%s %s ...) differs between -O0 and the build", i, cases[i][0],
                         cases[i][1]);
        proc_output_free(&built);
        proc_output_free(&o0);
    }
}
