/* sok3: the command-line tool.
 *
 *   sok3 list          the compiled-in scenes, one per line
 *   sok3 info SCENE    derived constants and the generation-time certificates of a scene
 *
 * Exit status: 0 success, 2 usage error (one line on stderr).
 */
#include <stdio.h>
#include <string.h>

#include "sok3/sok3.h"

static int usage(FILE *to)
{
    fputs("usage: sok3 list\n"
          "       sok3 info SCENE\n"
          "  list   print the compiled-in scenes, one per line\n"
          "  info   print Kmat, S, the Killing metric g, the structure constants, H and K at\n"
          "         the initial momentum, and the certificates checked when the scene was generated\n",
          to);
    return to == stdout ? 0 : 2;
}

static void print_diag(const char *label, const double d[3])
{
    printf("%-8s diag(%.17g, %.17g, %.17g)\n", label, d[0], d[1], d[2]);
}

static int info(const sok3_model *m)
{
    printf("scene    %s\n", m->name);
    if (m->description[0]) printf("         %s\n", m->description);
    printf("I        (%.17g, %.17g, %.17g)\n", m->inertia[0], m->inertia[1], m->inertia[2]);
    printf("eps      (%.17g, %.17g, %.17g)\n", m->gains[0], m->gains[1], m->gains[2]);
    print_diag("Kmat", m->kdiag);
    print_diag("S", m->sdiag);
    print_diag("g", m->gdiag);
    /* C^k_ij = eps_ijk k_k (MATH.md 1, (14)); the generator certified this form. */
    printf("C^k_ij   C^3_12 = -C^3_21 = %.17g, C^1_23 = -C^1_32 = %.17g, C^2_31 = -C^2_13 = %.17g\n", m->kdiag[2],
           m->kdiag[0], m->kdiag[1]);
    printf("pi0      (%.17g, %.17g, %.17g)\n", m->pi0[0], m->pi0[1], m->pi0[2]);
    printf("H(pi0)   %.17g\n", m->energy(m->par, m->pi0));
    printf("K(pi0)   %.17g\n", m->casimir(m->par, m->pi0));
    printf("q0       (%.17g, %.17g, %.17g, %.17g)\n", m->attitude0[0], m->attitude0[1], m->attitude0[2], m->attitude0[3]);
    printf("dt       %.17g\nt_end    %.17g\n", m->dt, m->t_end);
    printf("certificates (checked symbolically by sok3gen):\n");
    const char *c = m->certificates;
    while (*c) {
        const char *nl = strchr(c, '\n');
        size_t n = nl ? (size_t)(nl - c) : strlen(c);
        printf("  %.*s\n", (int)n, c);
        c += n + (nl ? 1 : 0);
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) return usage(stderr);
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) return usage(stdout);
    if (strcmp(cmd, "list") == 0) {
        if (argc == 3 && strcmp(argv[2], "--help") == 0) return usage(stdout);
        if (argc != 2) {
            fprintf(stderr, "sok3 list: takes no arguments\n");
            return 2;
        }
        for (size_t i = 0; i < sok3_nscenes; ++i) printf("%s\n", sok3_scenes[i]->name);
        return 0;
    }
    if (strcmp(cmd, "info") == 0) {
        if (argc == 3 && strcmp(argv[2], "--help") == 0) return usage(stdout);
        if (argc != 3) {
            fprintf(stderr, "sok3 info: expected one SCENE argument (see sok3 list)\n");
            return 2;
        }
        const sok3_model *m = sok3_scene_find(argv[2]);
        if (!m) {
            fprintf(stderr, "sok3 info: %s: no such compiled-in scene (see sok3 list)\n", argv[2]);
            return 2;
        }
        return info(m);
    }
    fprintf(stderr, "sok3: %s: unknown command (expected list or info)\n", cmd);
    return 2;
}
