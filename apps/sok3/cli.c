/* sok3: the command-line tool.
 *
 *   sok3 list          the compiled-in scenes, one per line
 *   sok3 info SCENE    derived constants and the generation-time certificates of a scene
 *   sok3 run SCENE [--method M] [--dt DT] [--t-end T] [--every N] [--newton-tol TOL] [--max-iter M]
 *                      CSV t,pi1,pi2,pi3,H,K on stdout
 *   sok3 paper ...     the paper's experiments (apps/paper)
 *
 * SCENE is a compiled-in scene, or else a scene file. The command does not parse scene files:
 * the generator does (`sok3gen --resolve FILE` prints the validated scene as numbers only,
 * apps/sok3/resolved.h), so there is one reader and one set of messages. A resolved scene may
 * also be given directly. A file whose name is a compiled-in scene with exactly the same inertia
 * and gains (as doubles) runs on that scene's specialised kernels, provided they include the
 * chosen method; any other file runs on the parametric model bound to its inertia and gains
 * (every method is available there). Either way the file's initial momentum, attitude, dt and
 * t_end are used.
 *
 * Exit status: 0 success, 2 usage error, 1 a failed run or output that cannot be written
 * ("cannot write output: REASON"), always with one line on stderr.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cnumber.h"
#include "ensemble.h"
#include "resolved.h"
#include "stdfds.h"
#include "sok3/sok3.h"
#include "scenes.h"
#include "sok3/stepper.h"
#include "sok3/attitude.h"
#include "sok3/trajectory.h"
#include "sok3_parametric.h"
#include "paper.h"

/* Text from a scene file or the command line, made safe for a terminal and one line: control
 * bytes (C0, DEL, UTF-8 C1) and backslash escaped as in C, everything else kept. Four rotating
 * buffers, so one message may show up to four texts; a longer text is cut with "...". */
static const char *shown(const char *s)
{
    static char bufs[4][2048];
    static unsigned next;
    char *b = bufs[next++ % 4];
    const size_t room = sizeof bufs[0] - 8; /* an escape and the "..." always fit */
    size_t k = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; ++p) {
        if (k >= room) {
            memcpy(b + k, "...", 4);
            return b;
        }
        if (*p == '\\') {
            b[k++] = '\\';
            b[k++] = '\\';
        } else if (*p == '\n' || *p == '\t' || *p == '\r') {
            b[k++] = '\\';
            b[k++] = *p == '\n' ? 'n' : *p == '\t' ? 't' : 'r';
        } else if (*p < 0x20 || *p == 0x7f) {
            k += (size_t)snprintf(b + k, 5, "\\x%02x", *p);
        } else if (*p == 0xc2 && p[1] >= 0x80 && p[1] <= 0x9f) {
            k += (size_t)snprintf(b + k, 7, "\\u00%02x", p[1]);
            ++p;
        } else {
            b[k++] = (char)*p;
        }
    }
    b[k] = '\0';
    return b;
}

const char *sok3_cli_shown(const char *s) { return shown(s); }

static int usage(FILE *to)
{
    fputs("usage: sok3 list\n"
          "       sok3 info SCENE            (a compiled-in scene or a scene file)\n"
          "       sok3 run SCENE [options]   (sok3 run --help)\n"
          "       sok3 paper [--out DIR] [--quick]   (sok3 paper --help)\n"
          "       sok3 ensemble FILE [--out DIR] [--threads N]   (sok3 ensemble --help)\n"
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

static int info(const sok3_scene *sc)
{
    const sok3_system *sys = sc->system;
    const sok3_model *m = sys->model;
    printf("scene    %s\n", shown(sc->name));
    if (sc->description[0]) printf("         %s\n", shown(sc->description));
    printf("model    %s\n", shown(m->name));
    printf("I        (%.17g, %.17g, %.17g)\n", sys->inertia[0], sys->inertia[1], sys->inertia[2]);
    printf("eps      (%.17g, %.17g, %.17g)\n", sys->gains[0], sys->gains[1], sys->gains[2]);
    print_diag("Kmat", sys->kdiag);
    print_diag("S", sys->sdiag);
    print_diag("g", sys->gdiag);
    /* C^k_ij = eps_ijk k_k (MATH.md 1, (14)); the generator certified this form. */
    printf("C^k_ij   C^3_12 = -C^3_21 = %.17g, C^1_23 = -C^1_32 = %.17g, C^2_31 = -C^2_13 = %.17g\n", sys->kdiag[2],
           sys->kdiag[0], sys->kdiag[1]);
    printf("pi0      (%.17g, %.17g, %.17g)\n", sc->pi0[0], sc->pi0[1], sc->pi0[2]);
    printf("H(pi0)   %.17g\n", m->energy(sys->par, sc->pi0));
    printf("K(pi0)   %.17g\n", m->casimir(sys->par, sc->pi0));
    printf("q0       (%.17g, %.17g, %.17g, %.17g)\n", sc->attitude0[0], sc->attitude0[1], sc->attitude0[2],
           sc->attitude0[3]);
    printf("dt       %.17g\nt_end    %.17g\n", sc->dt, sc->t_end);
    /* the exact flow through pi0 (sok3/exact.h) */
    static const char *const kinds[] = {"equilibrium", "elliptic", "separatrix", "degenerate (some b_i = 0)",
                                        "blow-up in finite time"};
    sok3_exact_orbit orbit;
    const int orc = sok3_exact_orbit_init(&orbit, sys, sc->pi0);
    if (orc == SOK3_OK || orc == SOK3_EBLOWUP) {
        printf("orbit    %s", kinds[orbit.kind]);
        if (orbit.kind == SOK3_ORBIT_ELLIPTIC)
            printf(" about axis %d (odd axis %d), m = %.17g, mc = %.17g, period %.17g, condition A/D = %.3g", orbit.p + 1,
                   orbit.o + 1, orbit.m, orbit.mc, orbit.period, orbit.condition);
        if (orbit.kind == SOK3_ORBIT_BLOWUP)
            printf(" at t = %.17g (backward: -%.17g)", orbit.t_blowup, orbit.t_blowup_back);
        printf("\n");
    }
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

/* The method names, from sok3/methods.def: " lewis_simo munthe_kaas", ... */
#define SOK3_DYNAMICS_METHOD(name, NAME, bit, order, kernels) " " #name
static const char dynamics_names[] =
#include "sok3/methods.def"
    ;
#undef SOK3_DYNAMICS_METHOD
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) " " #name
static const char attitude_names[] =
#include "sok3/methods.def"
    ;
#undef SOK3_ATTITUDE_METHOD
#define MRP_0(name) ""
#define MRP_1(name) " " name
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) MRP_##mrp(#name)
static const char mrp_names[] =
#include "sok3/methods.def"
    ;
#undef SOK3_ATTITUDE_METHOD
#undef MRP_0
#undef MRP_1

static int run_usage(FILE *to)
{
    fprintf(to,
            "usage: sok3 run SCENE [--method M] [--dt DT] [--t-end T] [--every N]\n"
            "                      [--newton-tol TOL] [--max-iter M] [--attitude A]\n"
            "Integrates the scene's dynamics with a fixed step and writes CSV on stdout: the header\n"
            "t,pi1,pi2,pi3,H,K, then one row per output step from t = 0 (17 significant digits).\n"
            "  SCENE         a compiled-in scene (sok3 list), or a scene file (scenes/*.toml format,\n"
            "                read by sok3gen --resolve; or a resolved scene it wrote): its own kernels\n"
            "                if it is a compiled-in scene's body and gains, the parametric model\n"
            "                otherwise, where every method is available\n"
            "  --method M    stepper, one of:%s\n"
            "                (default: the scene's first dynamics method)\n"
            "  --dt DT       step size, a decimal or a fraction such as 1/64 (default: the scene's)\n"
            "  --t-end T     final time, a multiple of DT (default: the scene's)\n"
            "  --every N     output every N steps (default 1)\n"
            "  --newton-tol  Newton tolerance relative to dt |S^-1 pi| (default 1e-14)\n"
            "  --max-iter M  Newton iteration limit per step (default 50)\n"
            "  --attitude A  also reconstruct the attitude from the scene's initial quaternion with one\n"
            "                of:%s\n"
            "                appends q1,q2,q3,q4 (scalar last), and s1,s2,s3 (MRP) for%s\n"
            "Exit status: 0 success, 2 usage error, 1 a failed step (stderr says at which t and why)\n"
            "or output that cannot be written (\"cannot write output: REASON\").\n",
            dynamics_names, attitude_names, mrp_names);
    return to == stdout ? 0 : 2;
}

/* A decimal or a fraction p/q, finite; in any locale. */
static int parse_real(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = sok3_c_strtod(s, &end);
    if (end == s || errno) return 0;
    if (*end == '/') {
        const char *q = end + 1;
        double d = sok3_c_strtod(q, &end);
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
 * it looks like a path (then the generator says why it cannot be read). */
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

extern char **environ;

/* Runs `sok3gen --resolve path` (sok3gen: $SOK3GEN, else next to this program, else on PATH) and
 * reads what it prints into text (size bytes, NUL-terminated). Its stderr is ours: a bad scene
 * gets the generator's own one-line message. Returns 0, or the exit status to give. */
static int run_sok3gen(const char *who, const char *path, char *text, size_t size)
{
    char self[PATH_MAX], exe[PATH_MAX + 16];
    const char *gen = getenv("SOK3GEN");
    int search = 0;
    if (!gen || !*gen) {
        ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
        char *slash = n > 0 ? (self[n] = '\0', strrchr(self, '/')) : NULL;
        if (slash) {
            *slash = '\0';
            snprintf(exe, sizeof exe, "%s/sok3gen", self);
        }
        gen = slash && access(exe, X_OK) == 0 ? exe : "sok3gen";
        search = gen != exe;
    }
    int fd[2];
    if (pipe(fd) != 0) {
        fprintf(stderr, "%s: %s: cannot run sok3gen: pipe: %s\n", who, shown(path), strerror(errno));
        return 1;
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
    posix_spawn_file_actions_addclose(&fa, fd[0]);
    posix_spawn_file_actions_addclose(&fa, fd[1]);
    char *const argv[] = {(char *)gen, (char *)"--resolve", (char *)path, NULL};
    pid_t pid;
    int rc = search ? posix_spawnp(&pid, gen, &fa, NULL, argv, environ) : posix_spawn(&pid, gen, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fd[1]);
    if (rc != 0) {
        close(fd[0]);
        if (search && rc == ENOENT)
            fprintf(stderr,
                    "%s: %s: reading a scene file needs the generator sok3gen, and none was found (not next to "
                    "sok3, not on PATH, SOK3GEN unset): build the kit with -DSOK3_REGENERATE=ON, or give a "
                    "resolved scene written by `sok3gen --resolve FILE` on a machine that has it\n",
                    who, shown(path));
        else
            fprintf(stderr, "%s: %s: cannot run %s: %s\n", who, shown(path), shown(gen), strerror(rc));
        return 2;
    }
    size_t len = 0;
    ssize_t got;
    int overflow = 0;
    while ((got = read(fd[0], text + len, size - 1 - len)) != 0) {
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) break;
        len += (size_t)got;
        if (len == size - 1) {
            char sink[256];
            while ((got = read(fd[0], sink, sizeof sink)) > 0) overflow = 1;
            break;
        }
    }
    text[len] = '\0';
    close(fd[0]);
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return 1;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 2) return 2; /* sok3gen said why */
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || overflow) {
        fprintf(stderr, "%s: %s: %s --resolve failed (%s %d)\n", who, shown(path), shown(gen),
                WIFEXITED(status) ? "exit status" : "signal", WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
        return 1;
    }
    return 0;
}

int sok3_cli_resolved_text(const char *who, const char *path, const char *what, char *text, size_t size)
{
    FILE *f = fopen(path, "rb");
    size_t n = 0;
    struct stat sb;
    if (f && fstat(fileno(f), &sb) == 0 && S_ISDIR(sb.st_mode)) { /* (it opens, and reads as EISDIR) */
        fclose(f);
        fprintf(stderr, "%s: a directory, not %s\n", shown(path), what);
        return 2;
    }
    if (f) {
        n = fread(text, 1, size - 1, f);
        int bad = ferror(f) || !feof(f);
        fclose(f);
        if (bad) n = 0;
    }
    text[n] = '\0';
    if (n < strlen(SOK3_RESOLVED_MAGIC) || strncmp(text, SOK3_RESOLVED_MAGIC, strlen(SOK3_RESOLVED_MAGIC)) != 0)
        return run_sok3gen(who, path, text, size);
    return 0;
}

/* The scene file at path, resolved: read as it is if it is a resolved scene, else through
 * sok3gen. Returns 0, or the exit status to give (the message is printed). */
static int read_scene_file(const char *who, const char *path, resolved_scene *rs)
{
    static char text[1 << 16];
    int rc = sok3_cli_resolved_text(who, path, "a scene file", text, sizeof text);
    if (rc) return rc;
    char message[1024];
    if (resolved_scene_parse(text, path, rs, message, sizeof message) != 0) {
        fprintf(stderr, "%s\n", shown(message));
        return 2;
    }
    return 0;
}

/* The stepper of a SOK3_METHOD_* bit (sok3/methods.def), or NULL. */
static const sok3_stepper *stepper_of_bit(unsigned bit)
{
#define SOK3_DYNAMICS_METHOD(name, NAME, bit_, order, kernels) \
    if (bit == SOK3_METHOD_##NAME) return &sok3_##name;
#include "sok3/methods.def"
#undef SOK3_DYNAMICS_METHOD
    return NULL;
}

/* A scene file as a scene: on the compiled-in scene's own system when the file names one with
 * the same inertia and gains whose model has the kernels asked for (want: SOK3_NEEDS_* of the
 * methods; with no stepper asked for, also those of the file's first dynamics method), else on
 * the parametric model bound to the file's body and gains (*sys, par). */
static int scene_of_file(const char *who, const char *path, unsigned want, int stepper_given, sok3_scene *local,
                         sok3_system *sys, double *par, unsigned *first_dynamics, long long *steps)
{
    resolved_scene file;
    int rc = read_scene_file(who, path, &file);
    if (rc) return rc;
    const sok3_scene *spec = sok3_scene_find(file.name);
    const sok3_stepper *first = stepper_of_bit(file.first_dynamics);
    if (!stepper_given && first) want |= first->kernels;
    int same = spec != NULL && (sok3_model_kernels(spec->system->model) & want) == want;
    for (int i = 0; same && i < 3; ++i)
        same = spec->system->inertia[i] == file.inertia[i] && spec->system->gains[i] == file.gains[i];
    if (same) {
        local->system = spec->system;
    } else {
        rc = sok3_system_bind(sys, &sok3_parametric, file.inertia, file.gains, par, SOK3_PARAMETRIC_NPAR);
        if (rc != SOK3_OK) {
            fprintf(stderr, "%s: body.inertia, control.gains: outside the parametric model once rounded to double: %s\n",
                    shown(path), sok3_strerror(rc));
            return 2;
        }
        local->system = sys;
    }
    static char name[sizeof file.name], description[sizeof file.description];
    memcpy(name, file.name, sizeof name);
    memcpy(description, file.description, sizeof description);
    local->name = name;
    local->description = description;
    for (int i = 0; i < 3; ++i) local->pi0[i] = file.pi0[i];
    for (int i = 0; i < 4; ++i) local->attitude0[i] = file.attitude0[i];
    local->dt = file.dt;
    local->t_end = file.t_end;
    *first_dynamics = file.first_dynamics;
    *steps = file.steps;
    return 0;
}

/* The most steps a run takes: 1e12 (hours of work; `long` counts them). */
static const long long max_steps = 1000000000000LL;

/* A number for a message, %.17g (static storage: one at a time). */
static const char *shown_number(double x)
{
    static char v[64];
    snprintf(v, sizeof v, "%.17g", x);
    return v;
}

static int run_error(const char *what, const char *value, const char *why)
{
    fprintf(stderr, "sok3 run: %s %s: %s\n", what, shown(value), why);
    return 2;
}

/* "unknown method (one of: a b ...)" for a list of names (static storage: one message at a time). */
static const char *unknown_method(const char *names)
{
    static char why[512];
    snprintf(why, sizeof why, "unknown method (one of:%s)", names);
    return why;
}

static int run(int argc, char **argv)
{
    const char *scene = NULL, *method = NULL, *attitude = NULL, *dt_arg = NULL, *t_end_arg = NULL;
    double dt = NAN, t_end = NAN, tol = 1e-14;
    long every = 1, max_iter = 50;
    for (int i = 2; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0) {
            return run_usage(stdout);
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
                dt_arg = v;
            } else if (strcmp(a, "--t-end") == 0) {
                if (!parse_real(v, &t_end) || !(t_end >= 0))
                    return run_error("--t-end", v, "expected a non-negative decimal or fraction");
                t_end_arg = v;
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
        /* one line, as every usage error (the usage itself is --help's) */
        fprintf(stderr, "sok3 run: expected a SCENE: a compiled-in scene (see sok3 list) or a scene file (see sok3 run --help)\n");
        return 2;
    }
    const sok3_scene *m = sok3_scene_find(scene);
    if (!m && !is_scene_file(scene)) return run_error("scene", scene, "not a compiled-in scene (see sok3 list)");
    const sok3_stepper *st = NULL;
    if (method) {
        st = sok3_stepper_find(method);
        if (!st) return run_error("--method", method, unknown_method(dynamics_names));
    }
    const sok3_attitude_method *am = NULL;
    if (attitude) {
        am = sok3_attitude_find(attitude);
        if (!am) return run_error("--attitude", attitude, unknown_method(attitude_names));
    }
    /* A scene file runs on the bound parametric model or on the specialised system, with the
     * file's initial state and run settings. */
    sok3_scene local;
    sok3_system bound;
    double par[SOK3_PARAMETRIC_NPAR];
    long long file_steps = 0;
    if (m) {
        const unsigned k = sok3_model_kernels(m->system->model);
        if (!st) st = (k & sok3_lewis_simo.kernels) == sok3_lewis_simo.kernels ? &sok3_lewis_simo : &sok3_munthe_kaas;
    } else {
        unsigned first = 0;
        int rc = scene_of_file("sok3 run", scene, (st ? st->kernels : 0) | (am ? am->kernels : 0), st != NULL, &local,
                               &bound, par, &first, &file_steps);
        if (rc) return rc;
        if (!st) st = stepper_of_bit(first) ? stepper_of_bit(first) : &sok3_lewis_simo;
        m = &local;
    }
    const unsigned available = sok3_model_kernels(m->system->model); /* SOK3_NEEDS_* of its kernels */
    if ((available & st->kernels) != st->kernels)
        return run_error("--method", st->name, "the scene's model lacks this method's kernels");
    if (am && (available & am->kernels) != am->kernels)
        return run_error("--attitude", am->name, "the scene's model lacks this method's kernels");
    long long nsteps;
    const int dt_given = !isnan(dt), t_end_given = !isnan(t_end);
    if (file_steps && file_steps <= max_steps && !dt_given && !t_end_given) {
        nsteps = file_steps; /* t_end / dt, exactly (sok3gen --resolve) */
        dt = m->dt;
    } else {
        if (!dt_given) dt = m->dt;
        if (!t_end_given) t_end = m->t_end;
        const double steps = t_end / dt;
        const double nearest = floor(steps + 0.5);
        /* Blame what was given: --t-end if it was, else --dt, else the scene (a scene file's
         * t_end). */
        const int blame_t_end = t_end_given || !dt_given;
        const char *t_end_text = t_end_arg ? t_end_arg : shown_number(t_end);
        char why[160];
        if (!(steps <= (double)max_steps)) {
            snprintf(why, sizeof why, "%.3g steps of size dt = %.17g, more than 1e12", steps, dt);
            return run_error(blame_t_end ? "--t-end" : "--dt", blame_t_end ? t_end_text : dt_arg, why);
        }
        /* a step longer than the run would take no step at all (t_end = 0 asks for none) */
        if (t_end > 0 && !(steps >= 1 - 1e-9)) {
            if (dt_given) {
                snprintf(why, sizeof why, "a step longer than t_end = %.17g", t_end);
                return run_error("--dt", dt_arg, why);
            }
            snprintf(why, sizeof why, "shorter than one step of size dt = %.17g", dt);
            return run_error("--t-end", t_end_text, why);
        }
        /* t_end must be a whole number of steps (up to the rounding of decimal inputs) */
        if (!(fabs(steps - nearest) <= 1e-9 * (nearest > 1 ? nearest : 1)))
            return run_error("--t-end", shown_number(t_end), "not a whole number of steps of size dt");
        nsteps = (long long)nearest;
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
        rc = sok3_trajectory_attitude(m->system, st, &w, am, &aw, dt, (long)nsteps, every, pi, &att, &sink, &done);
    } else {
        rc = sok3_trajectory(m->system, st, &w, dt, (long)nsteps, every, pi, NULL, &sink, &done);
    }
    /* A row stdout refused is a write error, not a failed step. The sink returns right after the
     * failed write, so errno is still its reason. */
    int e = errno;
    if (rc == SOK3_ESINK && ferror(stdout)) return sok3_stdout_error("sok3 run", e);
    errno = 0;
    if (rc == SOK3_OK && fflush(stdout) != 0) return sok3_stdout_error("sok3 run", errno);
    if (rc) {
        /* The closed form says whether the solution itself ends: then no dt helps. */
        sok3_exact_orbit orbit;
        char blowup[96] = "";
        if (sok3_exact_orbit_init(&orbit, m->system, m->pi0) == SOK3_EBLOWUP)
            snprintf(blowup, sizeof blowup, "%s at t = %.17g (sok3/exact.h)",
                     rc == SOK3_EBLOWUP ? "" : "; the solution blows up", dt > 0 ? orbit.t_blowup : -orbit.t_blowup_back);
        fprintf(stderr, "sok3 run: %s%s%s: step %ld failed at t = %.17g: %s%s\n", st->name, am ? " + " : "",
                am ? am->name : "", done + 1, (double)done * dt, sok3_strerror(rc),
                blowup[0] ? blowup : sok3_status_recoverable(rc) ? " (a smaller --dt may succeed)" : "");
        return 1;
    }
    return 0;
}

static int command(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "sok3: expected a command: list, info, run, paper or ensemble (see sok3 --help)\n");
        return 2;
    }
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0) return usage(stdout);
    if (strcmp(cmd, "list") == 0) {
        if (argc == 3 && strcmp(argv[2], "--help") == 0) return usage(stdout);
        if (argc != 2) {
            fprintf(stderr, "sok3 list: takes no arguments\n");
            return 2;
        }
        for (size_t i = 0; i < sok3_nscenes; ++i) printf("%s\n", shown(sok3_scenes[i]->name));
        return 0;
    }
    if (strcmp(cmd, "info") == 0) {
        if (argc == 3 && strcmp(argv[2], "--help") == 0) return usage(stdout);
        if (argc != 3) {
            fprintf(stderr, "sok3 info: expected one SCENE argument: a compiled-in scene (see sok3 list) or a scene file\n");
            return 2;
        }
        const sok3_scene *m = sok3_scene_find(argv[2]);
        sok3_scene local;
        sok3_system bound;
        double par[SOK3_PARAMETRIC_NPAR];
        if (!m) {
            if (!is_scene_file(argv[2])) {
                fprintf(stderr, "sok3 info: %s: not a compiled-in scene (see sok3 list) nor a scene file\n", shown(argv[2]));
                return 2;
            }
            unsigned first;
            long long steps;
            int rc = scene_of_file("sok3 info", argv[2], 0, 0, &local, &bound, par, &first, &steps);
            if (rc) return rc;
            m = &local;
        }
        return info(m);
    }
    if (strcmp(cmd, "run") == 0) return run(argc, argv);
    if (strcmp(cmd, "paper") == 0) return sok3_paper_main(argc, argv);
    if (strcmp(cmd, "ensemble") == 0) return sok3_ensemble_main(argc, argv);
    fprintf(stderr, "sok3: %s: unknown command (expected list, info, run, paper or ensemble)\n", shown(cmd));
    return 2;
}

int main(int argc, char **argv)
{
    sok3_stdfds_open();
    const int status = command(argc, argv);
    const char *cmd = argc >= 2 ? argv[1] : "";
    const char *prog = strcmp(cmd, "list") == 0   ? "sok3 list"
                       : strcmp(cmd, "info") == 0 ? "sok3 info"
                       : strcmp(cmd, "run") == 0  ? "sok3 run"
                       : strcmp(cmd, "paper") == 0 ? "sok3 paper"
                       : strcmp(cmd, "ensemble") == 0 ? "sok3 ensemble"
                                                   : "sok3";
    return sok3_stdout_close(prog, status);
}
