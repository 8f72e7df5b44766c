/* sok3: the command-line tool.
 *
 *   sok3 list          the compiled-in scenes, one per line
 *   sok3 info SCENE    derived constants and the generation-time certificates of a scene
 *   sok3 run SCENE [--method M] [--dt DT] [--t-end T] [--every N] [--newton-tol TOL] [--max-iter M]
 *                      CSV t,pi1,pi2,pi3,H,K on stdout
 *
 * SCENE is a compiled-in scene, or else a scene file (scenes/NAME.toml format, read by
 * sok3_scene_file_read). A file whose name is a compiled-in scene with exactly the same inertia
 * and gains (as doubles) runs on that scene's specialised kernels, provided they include the
 * chosen method; any other file runs on the parametric model bound to its inertia and gains
 * (every method is available there). Either way the file's initial momentum, attitude, dt and
 * t_end are used.
 *
 * Exit status: 0 success, 2 usage error, 1 a failed run (one line on stderr).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sok3/scene_file.h"
#include "sok3/sok3.h"
#include "sok3/stepper.h"
#include "sok3/attitude.h"
#include "sok3/trajectory.h"
#include "sok3_parametric.h"
#include "paper.h"

static int usage(FILE *to)
{
    fputs("usage: sok3 list\n"
          "       sok3 info SCENE\n"
          "       sok3 run SCENE [options]   (sok3 run --help)\n"
          "       sok3 paper [--out DIR] [--quick]   (sok3 paper --help)\n"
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

static const char run_usage[] =
    "usage: sok3 run SCENE [--method lewis_simo|munthe_kaas] [--dt DT] [--t-end T] [--every N]\n"
    "                      [--newton-tol TOL] [--max-iter M] [--attitude A]\n"
    "Integrates the scene's dynamics with a fixed step and writes CSV on stdout: the header\n"
    "t,pi1,pi2,pi3,H,K, then one row per output step from t = 0 (17 significant digits).\n"
    "  SCENE         a compiled-in scene (sok3 list), or a scene file (scenes/*.toml format;\n"
    "                its own kernels if it is a compiled-in scene's body and gains, the\n"
    "                parametric model otherwise, where every method is available)\n"
    "  --method      stepper (default: the scene's first dynamics method)\n"
    "  --dt DT       step size, a decimal or a fraction such as 1/64 (default: the scene's)\n"
    "  --t-end T     final time, a multiple of DT (default: the scene's)\n"
    "  --every N     output every N steps (default 1)\n"
    "  --newton-tol  Newton tolerance relative to dt |S^-1 pi| (default 1e-14)\n"
    "  --max-iter M  Newton iteration limit per step (default 50)\n"
    "  --attitude A  also reconstruct the attitude from the scene's initial quaternion with\n"
    "                mrp_heun, akw_cayley, akw_exp, buss, hairer, buss_paper, hairer_paper or\n"
    "                rk4: appends q1,q2,q3,q4 (scalar last), and s1,s2,s3 (MRP) for mrp_heun\n"
    "                and rk4\n"
    "Exit status: 0 success, 2 usage error, 1 a failed step (stderr says at which t and why).\n";

/* A decimal or a fraction p/q, finite. */
static int parse_real(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || errno) return 0;
    if (*end == '/') {
        const char *q = end + 1;
        double d = strtod(q, &end);
        if (end == q || errno || d == 0) return 0;
        v /= d;
    }
    if (*end != '\0' || !isfinite(v)) return 0;
    *out = v;
    return 1;
}

static int parse_long(const char *s, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno) return 0;
    *out = v;
    return 1;
}

/* Whether SCENE (not a compiled-in scene) is to be read as a scene file: it can be opened, or
 * it looks like a path (then the reader says why it cannot be read). */
static int is_scene_file(const char *scene)
{
    FILE *f = fopen(scene, "rb");
    if (f) {
        fclose(f);
        return 1;
    }
    size_t n = strlen(scene);
    return errno != ENOENT || strchr(scene, '/') != NULL || (n >= 5 && strcmp(scene + n - 5, ".toml") == 0);
}

static int run_error(const char *what, const char *value, const char *why)
{
    fprintf(stderr, "sok3 run: %s %s: %s\n", what, value, why);
    return 2;
}

static int run(int argc, char **argv)
{
    const char *scene = NULL, *method = NULL, *attitude = NULL;
    double dt = NAN, t_end = NAN, tol = 1e-14;
    long every = 1, max_iter = 50;
    for (int i = 2; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0) {
            fputs(run_usage, stdout);
            return 0;
        }
        if (a[0] == '-' && a[1] == '-') {
            if (i + 1 >= argc) return run_error("option", a, "missing value");
            const char *v = argv[++i];
            if (strcmp(a, "--method") == 0) {
                method = v;
            } else if (strcmp(a, "--attitude") == 0) {
                attitude = v;
            } else if (strcmp(a, "--dt") == 0) {
                if (!parse_real(v, &dt) || !(dt > 0)) return run_error("--dt", v, "expected a positive decimal or fraction");
            } else if (strcmp(a, "--t-end") == 0) {
                if (!parse_real(v, &t_end) || !(t_end >= 0))
                    return run_error("--t-end", v, "expected a non-negative decimal or fraction");
            } else if (strcmp(a, "--every") == 0) {
                if (!parse_long(v, &every) || every < 1) return run_error("--every", v, "expected a positive integer");
            } else if (strcmp(a, "--newton-tol") == 0) {
                if (!parse_real(v, &tol) || !(tol > 0)) return run_error("--newton-tol", v, "expected a positive number");
            } else if (strcmp(a, "--max-iter") == 0) {
                if (!parse_long(v, &max_iter) || max_iter < 1 || max_iter > 100000)
                    return run_error("--max-iter", v, "expected an integer in 1..100000");
            } else {
                return run_error("option", a, "unknown (see sok3 run --help)");
            }
        } else if (!scene) {
            scene = a;
        } else {
            return run_error("argument", a, "more than one SCENE");
        }
    }
    if (!scene) {
        fputs(run_usage, stderr);
        return 2;
    }
    /* A scene file runs on the bound parametric model or on a copy of the specialised one,
     * with the file's initial state and run settings. */
    const sok3_model *m = sok3_scene_find(scene);
    sok3_scene_file file;
    if (!m) {
        if (!is_scene_file(scene)) return run_error("scene", scene, "not a compiled-in scene (see sok3 list)");
        char message[1024];
        if (sok3_scene_file_read(scene, &file, message, sizeof message) != SOK3_OK) {
            fprintf(stderr, "%s\n", message);
            return 2;
        }
    }
    const sok3_stepper *st = NULL;
    if (method) {
        st = sok3_stepper_find(method);
        if (!st) return run_error("--method", method, "unknown method (lewis_simo, munthe_kaas)");
    }
    const sok3_attitude_method *am = NULL;
    if (attitude) {
        am = sok3_attitude_find(attitude);
        if (!am)
            return run_error("--attitude", attitude,
                             "unknown method (mrp_heun, akw_cayley, akw_exp, buss, hairer, buss_paper, hairer_paper, rk4)");
    }
    sok3_model local;
    double par[SOK3_PARAMETRIC_NPAR];
    unsigned available; /* the methods whose kernels the model has */
    if (m) {
        available = m->methods;
        if (!st) st = (m->methods & SOK3_METHOD_LEWIS_SIMO) ? &sok3_lewis_simo : &sok3_munthe_kaas;
    } else {
        if (!st) st = file.first_dynamics == SOK3_METHOD_MUNTHE_KAAS ? &sok3_munthe_kaas : &sok3_lewis_simo;
        const sok3_model *spec = sok3_scene_find(file.name);
        int same = spec != NULL && (spec->methods & st->method) && (!am || (spec->methods & am->method));
        for (int i = 0; same && i < 3; ++i)
            same = spec->inertia[i] == file.inertia[i] && spec->gains[i] == file.gains[i];
        if (same) {
            local = *spec;
            available = spec->methods;
        } else {
            int rc = sok3_model_bind(&local, file.inertia, file.gains, par, SOK3_PARAMETRIC_NPAR);
            if (rc != SOK3_OK) {
                fprintf(stderr,
                        "%s: body.inertia, control.gains: outside the parametric model once rounded to double: %s\n",
                        scene, sok3_strerror(rc));
                return 2;
            }
            local.methods = file.methods;
            available = sok3_parametric.methods;
        }
        local.name = file.name;
        local.description = file.description;
        for (int i = 0; i < 3; ++i) local.pi0[i] = file.pi0[i];
        for (int i = 0; i < 4; ++i) local.attitude0[i] = file.attitude0[i];
        local.dt = file.dt;
        local.t_end = file.t_end;
        m = &local;
    }
    if (!(available & st->method)) return run_error("--method", st->name, "the scene was not generated for this method");
    if (am && !(available & am->method))
        return run_error("--attitude", am->name, "the scene was not generated for this method");
    if (isnan(dt)) dt = m->dt;
    if (isnan(t_end)) t_end = m->t_end;
    const double steps = t_end / dt;
    const double nearest = floor(steps + 0.5);
    /* t_end must be a whole number of steps (up to the rounding of decimal inputs) */
    if (!(fabs(steps - nearest) <= 1e-9 * (nearest > 1 ? nearest : 1)) || nearest > 1e12) {
        char v[64];
        snprintf(v, sizeof v, "%.17g", t_end);
        return run_error("--t-end", v, "not a whole number of steps of size dt");
    }
    sok3_workspace w;
    sok3_workspace_init(&w);
    w.tol = tol;
    w.max_iter = (int)max_iter;
    double pi[3] = {m->pi0[0], m->pi0[1], m->pi0[2]};
    sok3_csv_sink csv;
    sok3_sink sink = sok3_csv_sink_make(&csv, stdout);
    long done = 0;
    int rc;
    if (am) {
        sok3_attitude_workspace aw;
        sok3_attitude_workspace_init(&aw);
        sok3_attitude_state att;
        rc = sok3_attitude_init(&att, m->attitude0);
        if (rc) {
            fprintf(stderr, "sok3 run: %s: initial attitude: %s\n", m->name, sok3_strerror(rc));
            return 2;
        }
        rc = sok3_trajectory_attitude(m, st, &w, am, &aw, dt, (long)nearest, every, pi, &att, &sink, &done);
    } else {
        rc = sok3_trajectory(m, st, &w, dt, (long)nearest, every, pi, NULL, &sink, &done);
    }
    if (fflush(stdout) != 0 && rc == SOK3_OK) rc = SOK3_ESINK;
    if (rc) {
        fprintf(stderr, "sok3 run: %s%s%s: step %ld failed at t = %.17g: %s\n", st->name, am ? " + " : "",
                am ? am->name : "", done + 1, (double)done * dt, sok3_strerror(rc));
        return 1;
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
    if (strcmp(cmd, "run") == 0) return run(argc, argv);
    if (strcmp(cmd, "paper") == 0) return sok3_paper_main(argc, argv);
    fprintf(stderr, "sok3: %s: unknown command (expected list, info or run)\n", cmd);
    return 2;
}
