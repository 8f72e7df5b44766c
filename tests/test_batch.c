/* The batched kernels, the batched Lewis-Simo step (sok3/batch.h, issue 14) and the attitude
 * batch (sok3/attitude.h): every lane gives the bits of the single-trajectory code, on random
 * parametric bodies (definite and indefinite K), and a lane that fails is reported and changes
 * nothing in the others; what a caller may do between steps (settings, Pi, dt, restarts) takes
 * every path of the single step on some lane. Bitwise comparisons only; nothing here depends on
 * time. */
#include <criterion/criterion.h>

#include <math.h>
#include <string.h>

#include "rng.h"
#include "scenes.h"
#include "sok3/batch.h"
#include "sok3/sok3.h"
#include "sok3_parametric.h"

enum { L = SOK3_BATCH_LANES };

TestSuite(batch_kernels, .timeout = 60);
TestSuite(batch_lewis_simo, .timeout = 120);

/* A random body of the parametric model's domain (I1 > I2 > I3 > 0, I2 + I3 >= I1) and gains:
 * |eps_i| < 1/2 (definite K), or one eps_i in (6/5, 2) (1 - eps_i < 0: indefinite K). */
static void random_body(uint64_t *g, int indefinite, double inertia[3], double gains[3])
{
    inertia[0] = 1;
    inertia[1] = sok3_rng_uniform(g, 0.6, 0.95);
    inertia[2] = sok3_rng_uniform(g, 1.02 - inertia[1], inertia[1] - 0.02);
    for (int i = 0; i < 3; ++i) gains[i] = sok3_rng_uniform(g, -0.5, 0.5);
    if (indefinite) gains[sok3_rng_next(g) % 3] = sok3_rng_uniform(g, 1.2, 2);
}

/* Equality of n values bit for bit: memcmp for double; for long double and binary128, whose
 * storage has padding (x87: 10 of 16 bytes), the same value with the same sign of zero, or NaN in
 * both. */
#define DEFINE_SAME(R, S)                                                                                       \
    static int same##S(const R *a, const R *b, size_t n)                                                        \
    {                                                                                                            \
        for (size_t i = 0; i < n; ++i)                                                                           \
            if (!(a[i] == b[i] ? a[i] != 0 || 1 / a[i] == 1 / b[i] : a[i] != a[i] && b[i] != b[i])) return 0;   \
        return 1;                                                                                                \
    }
static int same(const double *a, const double *b, size_t n) { return memcmp(a, b, n * sizeof *a) == 0; }
DEFINE_SAME(long double, _l)
#ifdef SOK3_HAVE_FLOAT128
DEFINE_SAME(sok3_float128, _q)
#define SAME(a, b, n) _Generic(*(a), double: same, long double: same_l, sok3_float128: same_q)((a), (b), (n))
#else
#define SAME(a, b, n) _Generic(*(a), double: same, long double: same_l)((a), (b), (n))
#endif

/* The batch's types and the test bodies for one real type R, suffix S. */
#define DEFINE_TYPE(R, S)                                                                                        \
    static sok3_system##S sys##S[L];                                                                             \
    static R par##S[L][SOK3_PARAMETRIC_NPAR];                                                                    \
    static void bind_lanes##S(uint64_t *g, const int *indefinite)                                                \
    {                                                                                                            \
        for (int l = 0; l < L; ++l) {                                                                            \
            double in[3], ga[3];                                                                                 \
            random_body(g, indefinite[l], in, ga);                                                               \
            const R inr[3] = {(R)in[0], (R)in[1], (R)in[2]}, gar[3] = {(R)ga[0], (R)ga[1], (R)ga[2]};            \
            cr_assert_eq(sok3_system_bind##S(&sys##S[l], &sok3_parametric##S, inr, gar, par##S[l],               \
                                             SOK3_PARAMETRIC_NPAR),                                              \
                         SOK3_OK, "bind lane %d", l);                                                            \
        }                                                                                                        \
    }                                                                                                            \
    /* new bodies on the lanes (lanes 6 and 7 on lane 1's system if `shared`), the batch set up on   */        \
    /* them and random Pi                                                                             */        \
    static void start_lanes##S(sok3_lewis_simo_batch##S *b, R (*pi)[L], uint64_t *g, const int *indefinite,      \
                               int shared)                                                                       \
    {                                                                                                            \
        bind_lanes##S(g, indefinite);                                                                            \
        const sok3_system##S *ss[L];                                                                             \
        for (int l = 0; l < L; ++l) ss[l] = &sys##S[shared && l >= 6 ? 1 : l];                                   \
        cr_assert_eq(sok3_lewis_simo_batch_init##S(b, ss, L), SOK3_OK);                                          \
        for (int l = 0; l < L; ++l)                                                                              \
            for (int i = 0; i < 3; ++i) pi[i][l] = (R)sok3_rng_uniform(g, -1, 1);                                \
    }                                                                                                            \
    /* each batched kernel against the kernel, lane by lane, at random x and pi */                               \
    static void kernels_agree##S(uint64_t *g, int trials)                                                        \
    {                                                                                                            \
        const sok3_model##S *m = &sok3_parametric##S;                                                            \
        cr_assert(m->rhs_batch && m->energy_batch && m->casimir_batch && m->omega_batch && m->cayley_batch &&    \
                  m->coadjoint_cayley_batch && m->ls_newton_batch);                                              \
        for (int t = 0; t < trials; ++t) {                                                                       \
            const int indefinite[L] = {t & 1, 0, 1, 0, 1, 1, 0, t & 2};                                          \
            bind_lanes##S(g, indefinite);                                                                        \
            R pb[SOK3_PARAMETRIC_NPAR * L], x[3 * L], p[3 * L], dt = (R)sok3_rng_uniform(g, -0.2, 0.2);          \
            for (int l = 0; l < L; ++l) {                                                                        \
                cr_assert_eq(sok3_batch_par_set##S(m, pb, l, par##S[l]), SOK3_OK);                               \
                for (int i = 0; i < 3; ++i) {                                                                    \
                    x[i * L + l] = (R)sok3_rng_uniform(g, -0.5, 0.5);                                            \
                    p[i * L + l] = (R)sok3_rng_uniform(g, -2, 2);                                                \
                }                                                                                                \
            }                                                                                                    \
            R o3[3 * L], o9[9 * L], y[4 * L], nx[4 * L], v[L];                                                   \
            for (int k = 0; k < 7; ++k) {                                                                        \
                switch (k) {                                                                                     \
                case 0: m->rhs_batch(pb, p, o3); break;                                                          \
                case 1: m->energy_batch(pb, p, v); break;                                                        \
                case 2: m->casimir_batch(pb, p, v); break;                                                       \
                case 3: m->omega_batch(pb, p, o3); break;                                                        \
                case 4: m->cayley_batch(pb, x, o9, v); break;                                                    \
                case 5: m->coadjoint_cayley_batch(pb, x, p, o3, v); break;                                       \
                default: m->ls_newton_batch(pb, x, p, dt, y, nx, v);                                             \
                }                                                                                                \
                for (int l = 0; l < L; ++l) {                                                                    \
                    const R *pr = par##S[l], xl[3] = {x[l], x[L + l], x[2 * L + l]},                             \
                            pl[3] = {p[l], p[L + l], p[2 * L + l]};                                              \
                    R s3[3] = {0}, s9[9] = {0}, sy[4] = {0}, snx[4] = {0}, sv = 0;                                \
                    R b3[3] = {0}, b9[9] = {0}, by[4] = {0}, bnx[4] = {0};                                       \
                    int n3 = 0, n9 = 0, nn = 0, hv = 1;                                                          \
                    switch (k) {                                                                                 \
                    case 0: m->rhs(pr, pl, s3), n3 = 3, hv = 0; break;                                           \
                    case 1: sv = m->energy(pr, pl); break;                                                       \
                    case 2: sv = m->casimir(pr, pl); break;                                                      \
                    case 3: m->omega(pr, pl, s3), n3 = 3, hv = 0; break;                                         \
                    case 4: sv = m->cayley(pr, xl, s9), n9 = 9; break;                                           \
                    case 5: sv = m->coadjoint_cayley(pr, xl, pl, s3), n3 = 3; break;                             \
                    default: sv = m->ls_newton(pr, xl, pl, dt, sy, snx), nn = 4;                                 \
                    }                                                                                            \
                    for (int i = 0; i < n3; ++i) b3[i] = o3[i * L + l];                                          \
                    for (int i = 0; i < n9; ++i) b9[i] = o9[i * L + l];                                          \
                    for (int i = 0; i < nn; ++i) by[i] = y[i * L + l], bnx[i] = nx[i * L + l];                   \
                    cr_assert(SAME(s3, b3, (size_t)n3) && SAME(s9, b9, (size_t)n9) && SAME(sy, by, (size_t)nn) && \
                                  SAME(snx, bnx, (size_t)nn) && (!hv || SAME(&sv, &v[l], 1)),                    \
                              "trial %d kernel %d lane %d (" #R "): the batched kernel differs", t, k, l);        \
                }                                                                                                \
            }                                                                                                    \
        }                                                                                                        \
    }                                                                                                            \
    /* the workspace fields a step writes (counts and history), bitwise */                                     \
    static int same_ws##S(const sok3_workspace##S *a, const sok3_workspace##S *c)                                \
    {                                                                                                            \
        return a->steps == c->steps && a->iterations == c->iterations && a->failures == c->failures &&           \
               a->last_iterations == c->last_iterations && SAME(&a->history[0][0], &c->history[0][0], 18) &&     \
               a->history_len == c->history_len && a->history_head == c->history_head &&                         \
               SAME(a->history_pi, c->history_pi, 3) && SAME(&a->history_dt, &c->history_dt, 1) &&               \
               a->history_system == c->history_system;                                                           \
    }                                                                                                            \
    /* nsteps batched steps against sok3_lewis_simo lane by lane: Pi, status and workspace, bitwise;   */        \
    /* returns the lanes that stopped (the scalar run failed there too, with the same code)            */        \
    static int steps_agree##S(sok3_lewis_simo_batch##S *b, R (*pi)[L], R dt, long nsteps, sok3_workspace##S *ws)            \
    {                                                                                                            \
        R ps[L][3];                                                                                              \
        int rs[L];                                                                                               \
        for (int l = 0; l < L; ++l) {                                                                            \
            ws[l] = b->w[l];                                                                                     \
            rs[l] = b->status[l];                                                                                \
            for (int i = 0; i < 3; ++i) ps[l][i] = pi[i][l];                                                     \
        }                                                                                                        \
        for (long n = 0; n < nsteps; ++n) {                                                                      \
            cr_assert_eq(sok3_lewis_simo_batch_step##S(b, dt, pi), SOK3_OK);                                          \
            for (int l = 0; l < L; ++l) {                                                                        \
                if (b->sys[l] && rs[l] == SOK3_OK)                                                               \
                    rs[l] = sok3_lewis_simo##S.step(b->sys[l], &ws[l], dt, ps[l], NULL);                         \
                const R pl[3] = {pi[0][l], pi[1][l], pi[2][l]};                                                  \
                cr_assert_eq(b->status[l], rs[l], "step %ld lane %d (" #R "): status %d, the single step %d", n, \
                             l, b->status[l], rs[l]);                                                            \
                cr_assert(SAME(pl, ps[l], 3), "step %ld lane %d (" #R "): Pi differs from the single step", n, l); \
                cr_assert(same_ws##S(&b->w[l], &ws[l]),                                                          \
                          "step %ld lane %d (" #R "): the workspace differs from the single step's", n, l);      \
            }                                                                                                    \
        }                                                                                                        \
        int stopped = 0;                                                                                         \
        for (int l = 0; l < L; ++l) stopped += b->sys[l] && rs[l] != SOK3_OK;                                   \
        return stopped;                                                                                          \
    }                                                                                                            \
    /* rounds of 40 steps, between them what a caller may do to a lane (its settings, its Pi, dt,  */           \
    /* a setting out of range, a NaN or Inf, a stopped lane restarted), so that every path of the  */           \
    /* single step is taken by some lane while the others go on; returns the lanes' stops        */             \
    static int rounds_agree##S(sok3_lewis_simo_batch##S *b, R (*pi)[L], uint64_t *g, int rounds,                 \
                               sok3_workspace##S *ws, int *codes)                                               \
    {                                                                                                            \
        static const double tols[4] = {1e-14, 1e-10, 1e-6, 1e-3};                                                \
        static const int iters[5] = {1, 2, 3, 6, 50};                                                            \
        static const double dts[5] = {1.0 / 16, 1.0 / 8, -1.0 / 8, 1.0 / 4, 0.5};                               \
        int stops = 0;                                                                                           \
        R dt = (R)dts[0];                                                                                        \
        for (int round = 0; round < rounds; ++round) {                                                           \
            for (int l = 0; l < L; ++l) {                                                                        \
                sok3_workspace##S *w = &b->w[l];                                                                 \
                const unsigned u = (unsigned)(sok3_rng_next(g) % 24);                                            \
                if (b->status[l] != SOK3_OK && b->sys[l]) { /* restarted: valid settings, a new Pi */          \
                    codes[b->status[l]] += 1;                                                                    \
                    w->tol = (R)1e-14, w->max_iter = 50;                                                         \
                    w->extrapolation = (int)(sok3_rng_next(g) % 7);                                              \
                    for (int i = 0; i < 3; ++i) pi[i][l] = (R)sok3_rng_uniform(g, -1, 1);                        \
                    b->status[l] = SOK3_OK;                                                                      \
                    continue;                                                                                    \
                }                                                                                                \
                switch (u) {                                                                                     \
                case 0: w->tol = (R)tols[sok3_rng_next(g) % 4]; break;                                          \
                case 1: w->max_iter = iters[sok3_rng_next(g) % 5]; break;                                       \
                case 2: w->predictor = (int)(sok3_rng_next(g) % 4); break;                                       \
                case 3: w->extrapolation = (int)(sok3_rng_next(g) % 7); break;                                   \
                case 4: pi[sok3_rng_next(g) % 3][l] *= (R)(1 + 1e-9); break; /* history not continued */       \
                case 5: pi[sok3_rng_next(g) % 3][l] *= 40; break;            /* the pole, or no convergence */  \
                case 6: w->tol = 0; break;                                   /* SOK3_EINVAL */                   \
                case 7: w->extrapolation = 7; break;                         /* SOK3_EINVAL */                   \
                case 8: pi[sok3_rng_next(g) % 3][l] = (R)NAN; break;         /* SOK3_ENONFINITE */               \
                case 9: pi[0][l] = (R)INFINITY; break;                       /* SOK3_ENONFINITE */               \
                default: break;                                                                                  \
                }                                                                                                \
            }                                                                                                    \
            if (round % 3 == 2) dt = (R)dts[sok3_rng_next(g) % 5];                                               \
            stops += steps_agree##S(b, pi, dt, 40, ws);                                                          \
        }                                                                                                        \
        return stops;                                                                                            \
    }

DEFINE_TYPE(double, )
DEFINE_TYPE(long double, _l)
#ifdef SOK3_HAVE_FLOAT128
DEFINE_TYPE(sok3_float128, _q)
#endif

Test(batch_kernels, equal_the_kernels_bitwise_in_every_lane)
{
    uint64_t g = 0x5eed0014;
    kernels_agree(&g, 200);
    kernels_agree_l(&g, 50);
#ifdef SOK3_HAVE_FLOAT128
    kernels_agree_q(&g, 10);
#endif
}

Test(batch_kernels, scene_models_have_none_and_par_set_checks_its_arguments)
{
    const sok3_scene *sc = sok3_scene_find("paper_s4");
    cr_assert_not_null(sc);
    cr_expect_null(sc->system->model->ls_newton_batch, "a scene model has no batched kernels");
    double par[SOK3_PARAMETRIC_NPAR * L], one[SOK3_PARAMETRIC_NPAR] = {0};
    cr_expect_eq(sok3_batch_par_set(&sok3_parametric, par, L, one), SOK3_EINVAL);
    cr_expect_eq(sok3_batch_par_set(&sok3_parametric, par, -1, one), SOK3_EINVAL);
    cr_expect_eq(sok3_batch_par_set(NULL, par, 0, one), SOK3_EINVAL);
    sok3_lewis_simo_batch b;
    const sok3_system *ss[1] = {sc->system};
    cr_expect_eq(sok3_lewis_simo_batch_init(&b, ss, 1), SOK3_EINVAL, "a model without ls_newton_batch is refused");
    cr_expect_eq(sok3_lewis_simo_batch_init(&b, ss, 0), SOK3_EINVAL);
    cr_expect_eq(sok3_lewis_simo_batch_step(NULL, 0.1, NULL), SOK3_EINVAL);
}

/* Random bodies and Pi, half of them indefinite K, each lane with its own Newton settings (so the
 * lanes stop at different iterations and some start from the sweeps), over many steps. */
static void set_lanes(sok3_lewis_simo_batch *b, double (*pi)[L], uint64_t *g, const int *indefinite)
{
    start_lanes(b, pi, g, indefinite, 0);
    b->w[1].extrapolation = 0;
    b->w[2].predictor = 3;
    b->w[3].extrapolation = 4;
    b->w[4].tol = 1e-10;
    b->w[5].max_iter = 3;
}

Test(batch_lewis_simo, equals_the_single_step_bitwise_lane_by_lane)
{
    uint64_t g = 0xba7c4;
    static sok3_lewis_simo_batch b;
    static sok3_workspace ws[L];
    double pi[3][L];
    int stopped = 0;
    for (int trial = 0; trial < 6; ++trial) {
        const int indefinite[L] = {0, 1, 0, 1, trial & 1, 1, 0, 1};
        set_lanes(&b, pi, &g, indefinite);
        stopped += steps_agree(&b, pi, trial < 3 ? 1.0 / 16 : -1.0 / 8, 600, ws);
    }
    cr_log_info("6 x 8 lanes x 600 steps bitwise equal; %d lanes stopped (as their single step did)", stopped);
}

Test(batch_lewis_simo, long_double_and_binary128_equal_the_single_step_bitwise)
{
    uint64_t g = 0x10d;
    static sok3_lewis_simo_batch_l b;
    static sok3_workspace_l ws[L];
    long double pi[3][L];
    const int indefinite[L] = {0, 1, 0, 1, 0, 1, 0, 1};
    start_lanes_l(&b, pi, &g, indefinite, 0);
    b.w[2].extrapolation = 0;
    steps_agree_l(&b, pi, 1.0L / 16, 200, ws);
#ifdef SOK3_HAVE_FLOAT128
    static sok3_lewis_simo_batch_q bq;
    static sok3_workspace_q wq[L];
    sok3_float128 piq[3][L];
    start_lanes_q(&bq, piq, &g, indefinite, 0);
    steps_agree_q(&bq, piq, (sok3_float128)1 / 16, 30, wq);
#endif
}

/* What a caller may do between steps (rounds_agree): every failure code the single step returns
 * comes up on some lane (out-of-range settings, NaN and Inf, the pole, no convergence with few
 * iterations), with the history's retry from the sweeps (max_iter 1..6 from the extrapolation),
 * lanes that share one system beside lanes of their own, and every lane stays bitwise its single
 * run. */
Test(batch_lewis_simo, every_path_of_the_single_step_lane_by_lane)
{
    uint64_t g = 0x9a7e5;
    static sok3_lewis_simo_batch b;
    static sok3_workspace ws[L];
    const int indefinite[L] = {0, 1, 0, 1, 1, 0, 1, 0};
    double pi[3][L];
    start_lanes(&b, pi, &g, indefinite, 1); /* lanes 6 and 7 share lane 1's system */
    int codes[8] = {0};
    const int stops = rounds_agree(&b, pi, &g, 150, ws, codes);
    cr_log_info("150 rounds: %d stops (EINVAL %d, ESINGULAR %d, ENOCONV %d, ENONFINITE %d)", stops, codes[SOK3_EINVAL],
                codes[SOK3_ESINGULAR], codes[SOK3_ENOCONV], codes[SOK3_ENONFINITE]);
    cr_expect(codes[SOK3_EINVAL] > 0 && codes[SOK3_ESINGULAR] > 0 && codes[SOK3_ENOCONV] > 0 && codes[SOK3_ENONFINITE] > 0,
              "every failure came up: EINVAL %d, ESINGULAR %d, ENOCONV %d, ENONFINITE %d", codes[SOK3_EINVAL],
              codes[SOK3_ESINGULAR], codes[SOK3_ENOCONV], codes[SOK3_ENONFINITE]);
    static sok3_lewis_simo_batch_l bl;
    static sok3_workspace_l wl[L];
    long double pil[3][L];
    start_lanes_l(&bl, pil, &g, indefinite, 1);
    rounds_agree_l(&bl, pil, &g, 20, wl, codes);
#ifdef SOK3_HAVE_FLOAT128
    static sok3_lewis_simo_batch_q bq;
    static sok3_workspace_q wq[L];
    sok3_float128 piq[3][L];
    start_lanes_q(&bq, piq, &g, indefinite, 1);
    rounds_agree_q(&bq, piq, &g, 4, wq, codes);
#endif
}

/* A long run: 8 lanes of default settings, 20000 steps, every lane bitwise its single run. */
Test(batch_lewis_simo, a_long_run_stays_bitwise)
{
    uint64_t g = 0x10c;
    static sok3_lewis_simo_batch b;
    static sok3_workspace ws[L];
    const int indefinite[L] = {0, 0, 1, 0, 1, 0, 0, 1};
    double pi[3][L];
    start_lanes(&b, pi, &g, indefinite, 0);
    const int stopped = steps_agree(&b, pi, 0.125, 20000, ws);
    cr_log_info("20000 steps, %d lanes stopped", stopped);
    for (int l = 0; l < L; ++l)
        if (b.status[l] == SOK3_OK) cr_expect_eq(b.w[l].steps, 20000ul, "lane %d", l);
}

/* Lane 2 starts at a NaN Pi, lane 5 on an indefinite body with a Pi so large that the step crosses
 * the Cayley pole, lane 6 is inactive: each is reported (the first two by the codes their single
 * steps return), keeps its Pi and workspace, and the other lanes are bitwise their single runs. */
Test(batch_lewis_simo, a_failing_lane_is_reported_and_poisons_nothing)
{
    uint64_t g = 0xfa11;
    static sok3_lewis_simo_batch b;
    static sok3_workspace ws[L];
    const int indefinite[L] = {0, 1, 0, 0, 1, 1, 0, 1};
    bind_lanes(&g, indefinite);
    const sok3_system *ss[L];
    for (int l = 0; l < L; ++l) ss[l] = l == 6 ? NULL : &sys[l];
    cr_assert_eq(sok3_lewis_simo_batch_init(&b, ss, L), SOK3_OK);
    double pi[3][L];
    for (int l = 0; l < L; ++l)
        for (int i = 0; i < 3; ++i) pi[i][l] = sok3_rng_uniform(&g, -1, 1);
    pi[1][2] = NAN;
    for (int i = 0; i < 3; ++i) pi[i][5] *= 1e3;
    pi[0][6] = 12345; /* inactive: never touched */
    double before[3][L];
    memcpy(before, pi, sizeof pi);
    const int stopped = steps_agree(&b, pi, 0.0625, 200, ws);
    cr_expect_eq(b.status[2], SOK3_ENONFINITE, "NaN lane: %s", sok3_strerror(b.status[2]));
    cr_expect(sok3_status_recoverable(b.status[5]), "pole lane: %s", sok3_strerror(b.status[5]));
    cr_expect_eq(b.status[6], SOK3_EINVAL, "an inactive lane's status");
    for (int j = 0; j < 3; ++j) {
        const int l = (int[]){2, 5, 6}[j];
        for (int i = 0; i < 3; ++i)
            cr_expect(memcmp(&pi[i][l], &before[i][l], sizeof(double)) == 0, "lane %d: Pi changed", l);
        cr_expect_eq(b.w[l].steps, 0ul, "lane %d stepped", l);
    }
    cr_expect_eq(b.w[2].failures, 1ul, "a stopped lane fails once, then is left out");
    cr_expect_eq(stopped, 2, "%d lanes stopped", stopped);
    for (int l = 0; l < L; ++l)
        if (l != 2 && l != 5 && l != 6) cr_expect_eq(b.w[l].steps, 200ul, "lane %d: %lu steps", l, b.w[l].steps);
    /* the caller clears a lane's status to step it again: lane 5 from a smaller Pi */
    for (int i = 0; i < 3; ++i) pi[i][5] = before[i][5] * 1e-3;
    b.status[5] = SOK3_OK;
    steps_agree(&b, pi, 0.0625, 50, ws);
    cr_expect_eq(b.status[5], SOK3_OK, "lane 5 again: %s", sok3_strerror(b.status[5]));
}

/* ---- the walk (sok3_lewis_simo_batch_walk) ---- */

/* From one batch and Pi (copied), the walk of nsteps against nsteps calls of
 * sok3_lewis_simo_batch_step: its rows, Pi, statuses and workspaces bit for bit. */
#define DEFINE_WALK(R, S)                                                                                        \
    static void walk_agrees##S(const sok3_lewis_simo_batch##S *b0, R (*pi0)[L], R dt, long nsteps)               \
    {                                                                                                            \
        static sok3_lewis_simo_batch##S a, w;                                                                    \
        static R rows[64][3][L];                                                                                 \
        R pa[3][L], pw[3][L];                                                                                    \
        cr_assert(nsteps <= 64);                                                                                 \
        a = *b0, w = *b0;                                                                                        \
        memcpy(pa, pi0, sizeof pa);                                                                              \
        memcpy(pw, pi0, sizeof pw);                                                                              \
        cr_assert_eq(sok3_lewis_simo_batch_walk##S(&w, dt, nsteps, pw, rows), SOK3_OK);                          \
        for (long k = 0; k < nsteps; ++k) {                                                                      \
            cr_assert_eq(sok3_lewis_simo_batch_step##S(&a, dt, pa), SOK3_OK);                                    \
            cr_assert(memcmp(rows[k], pa, sizeof pa) == 0, "(" #R ") step %ld of %ld: the walk's row differs", k, \
                      nsteps);                                                                                   \
        }                                                                                                        \
        cr_assert(memcmp(pa, pw, sizeof pa) == 0 && memcmp(a.status, w.status, sizeof a.status) == 0,            \
                  "(" #R ") %ld steps: Pi or a status differs", nsteps);                                         \
        for (int l = 0; l < L; ++l)                                                                              \
            cr_assert(same_ws##S(&a.w[l], &w.w[l]), "(" #R ") %ld steps, lane %d: the workspace differs", nsteps, \
                      l);                                                                                        \
    }                                                                                                            \
    /* what a caller may do to a lane between walks: a new Pi (the history not continued), another   */          \
    /* predictor, too few iterations, the pole, NaN; a stopped lane restarted */                              \
    static void walk_perturb##S(sok3_lewis_simo_batch##S *b, R (*pi)[L], uint64_t *g)                           \
    {                                                                                                            \
        for (int l = 0; l < L; ++l) {                                                                            \
            sok3_workspace##S *w = &b->w[l];                                                                     \
            if (b->status[l] != SOK3_OK && b->sys[l]) {                                                          \
                w->max_iter = 50, w->extrapolation = 6;                                                          \
                for (int i = 0; i < 3; ++i) pi[i][l] = (R)sok3_rng_uniform(g, -1, 1);                            \
                b->status[l] = SOK3_OK;                                                                          \
                continue;                                                                                        \
            }                                                                                                    \
            switch (sok3_rng_next(g) % 16) {                                                                     \
            case 0: pi[sok3_rng_next(g) % 3][l] *= (R)(1 + 1e-9); break;                                         \
            case 1: w->extrapolation = (int)(sok3_rng_next(g) % 7); break;                                       \
            case 2: w->max_iter = 1 + (int)(sok3_rng_next(g) % 3); break;                                        \
            case 3: pi[sok3_rng_next(g) % 3][l] *= 40; break;                                                    \
            case 4: pi[1][l] = (R)NAN; break;                                                                    \
            case 5: w->extrapolation = 6, w->max_iter = 50; break;                                               \
            default: break;                                                                                      \
            }                                                                                                    \
        }                                                                                                        \
    }

DEFINE_WALK(double, )
DEFINE_WALK(long double, _l)

/* The walk equals the steps one by one from every state the perturbations reach (fresh and full
 * histories, other predictors, failures in the middle of a walk, stopped and restarted lanes, an
 * inactive lane), walks of 1, 7 and 40 steps; and it goes on the vectors (the counts of a long walk
 * of default lanes match). */
Test(batch_lewis_simo, the_walk_equals_the_steps_bitwise)
{
    uint64_t g = 0x3a1c;
    static sok3_lewis_simo_batch b;
    static sok3_lewis_simo_batch_l bl;
    const int indefinite[L] = {0, 1, 0, 1, 1, 0, 1, 0};
    double pi[3][L];
    long double pil[3][L];
    start_lanes(&b, pi, &g, indefinite, 1);
    start_lanes_l(&bl, pil, &g, indefinite, 0);
    b.sys[4] = NULL, b.status[4] = SOK3_EINVAL; /* inactive */
    static const long lens[3] = {1, 7, 40};
    for (int round = 0; round < 120; ++round) {
        const double dt = round % 5 == 4 ? 0.25 : 1.0 / 16;
        walk_agrees(&b, pi, dt, lens[round % 3]);
        for (long k = 0; k < lens[round % 3]; ++k) sok3_lewis_simo_batch_step(&b, dt, pi);
        if (round % 4 == 3) walk_perturb(&b, pi, &g);
        if (round < 30) {
            walk_agrees_l(&bl, pil, 1.0L / 16, lens[round % 3]);
            for (long k = 0; k < lens[round % 3]; ++k) sok3_lewis_simo_batch_step_l(&bl, 1.0L / 16, pil);
            if (round % 4 == 3) walk_perturb_l(&bl, pil, &g);
        }
    }
    cr_assert_eq(sok3_lewis_simo_batch_walk(NULL, 0.1, 1, pi, NULL), SOK3_EINVAL);
    cr_assert_eq(sok3_lewis_simo_batch_walk(&b, 0.1, -1, pi, NULL), SOK3_EINVAL);
}

/* ---- the attitude batch (sok3/attitude.h) ---- */

TestSuite(batch_attitude, .timeout = 120);

enum { WALK0 = 1, WALK1 = 200, WALK2 = 333, NWALK = WALK0 + WALK1 + WALK2 };

/* Eight attitudes walked together give each lane's own sok3_attitude_walk bit for bit, state and
 * counts included: parametric bodies on the exact flow (sok3_exact_batch), three walks of uneven
 * lengths, for magnus4, magnus6 and a method off the vectors (akw_exp); lanes of one model (Omega by
 * omega_batch) or one lane of another (Omega lane by lane); random bodies (orbits about different
 * axes: the per-lane selects) or bodies near one (the same axes: an ensemble's case, Pi's rows
 * moved whole); lane 2's momenta pushed off its orbit now and then (a new set-up), lane 5 a
 * blow-up (NaN momenta: SOK3_ENONFINITE at its first step), lane 7 unused. Here rather than in
 * test_attitude so that the sanitizer tier runs it. */
Test(batch_attitude, lanes_equal_their_own_walks_bit_for_bit)
{
    static sok3_model alt; /* a copy of the parametric model: a lane of another model */
    alt = sok3_parametric;
    static double pi[NWALK + 1][3][L], qb[NWALK][4][L], own[NWALK + 1][3], qown[NWALK][4];
    static double par[L][SOK3_PARAMETRIC_NPAR];
    const sok3_attitude_method *const methods[3] = {&sok3_attitude_magnus4, &sok3_attitude_magnus6,
                                                    &sok3_attitude_akw_exp};
    const long walks[3] = {WALK0, WALK1, WALK2};
    const double dt = 0.125;
    const int blowup = 5;
    for (int near = 0; near < 2; ++near)
        for (int shared = 1; shared >= 0; --shared)
        for (int mi = 0; mi < 3; ++mi) {
            const sok3_attitude_method *am = methods[mi];
            uint64_t g = 0x9e3779b97f4a7c15u;
            sok3_system sys[L];
            const sok3_system *ptr[L];
            double pi0[L][3], q0[L][4];
            int axes[L][2], differ = 0; /* the orbits' o and q */
            for (int l = 0; l < L; ++l) {
                for (;;) { /* an elliptic orbit for every lane but the blow-up */
                    const double i3 = 0.5 + sok3_rng_uniform(&g, 0, 1), i2 = i3 + 0.2 + sok3_rng_uniform(&g, 0, 1);
                    double I[3] = {i2 + sok3_rng_uniform(&g, 0.1, i3), i2, i3};
                    double eps[3] = {sok3_rng_uniform(&g, -2, 2), sok3_rng_uniform(&g, -2, 2),
                                     sok3_rng_uniform(&g, -2, 2)};
                    double p0[3] = {sok3_rng_uniform(&g, -1.5, 1.5), sok3_rng_uniform(&g, -1.5, 1.5),
                                    sok3_rng_uniform(&g, -1.5, 1.5)};
                    if (near && l != blowup) { /* paper_s4's body and momentum, each within 1e-3 */
                        const double I0[3] = {1, 0.7, 0.4}, e0[3] = {0, 0, 5}, p00[3] = {0, 1.91, 0.59};
                        for (int i = 0; i < 3; ++i) {
                            I[i] = I0[i] * (1 + 1e-3 * sok3_rng_uniform(&g, -1, 1));
                            eps[i] = e0[i] + 1e-3 * sok3_rng_uniform(&g, -1, 1);
                            p0[i] = p00[i] + 1e-3 * sok3_rng_uniform(&g, -1, 1);
                        }
                    }
                    if (sok3_system_bind(&sys[l], !shared && l == 3 ? &alt : &sok3_parametric, I, eps, par[l],
                                         SOK3_PARAMETRIC_NPAR) != SOK3_OK)
                        continue;
                    memcpy(pi0[l], p0, sizeof p0);
                    sok3_exact_orbit o;
                    const int rc = sok3_exact_orbit_init(&o, &sys[l], pi0[l]);
                    axes[l][0] = o.o, axes[l][1] = o.q;
                    if (l == blowup ? rc == SOK3_EBLOWUP : rc == SOK3_OK && o.kind == SOK3_ORBIT_ELLIPTIC) break;
                }
                for (int i = 0; i < 4; ++i) q0[l][i] = sok3_rng_uniform(&g, -1, 1);
                ptr[l] = &sys[l];
                if (l != blowup && l < L - 1 && (axes[l][0] != axes[0][0] || axes[l][1] != axes[0][1])) differ = 1;
            }
            cr_assert_eq(differ, !near, "the lanes' orbits %s about the same axes", near ? "are" : "are not all");
            /* the momenta: the exact flow's batch, lane-minor, the starting row first */
            sok3_exact_batch eb;
            cr_assert_eq(sok3_exact_batch_init(&eb, ptr, (const double(*)[3])pi0, L, dt, SOK3_EXACT_RESYNC), SOK3_OK);
            cr_assert_eq(eb.status[blowup], SOK3_EBLOWUP);
            for (int l = 0; l < L; ++l)
                for (int i = 0; i < 3; ++i) pi[0][i][l] = pi0[l][i];
            cr_assert_eq(sok3_exact_batch_walk(&eb, NWALK, pi + 1), SOK3_OK);
            for (long k = 50; k <= NWALK; k += 97) pi[k][0][2] *= 1 + 1e-9; /* lane 2 off its orbit */
            sok3_attitude_batch b;
            cr_assert_eq(sok3_attitude_batch_init(&b, am, ptr, (const double(*)[4])q0, L - 1), SOK3_OK);
            cr_assert_eq(b.status[L - 1], SOK3_EINVAL, "the unused lane");
            cr_assert_eq(b.model, shared ? &sok3_parametric : NULL, "Omega by omega_batch iff the lanes share the model");
            for (long k0 = 0, i = 0; i < 3; k0 += walks[i++])
                cr_assert_eq(sok3_attitude_batch_walk(&b, dt, walks[i], (const double(*)[3][L])(pi + k0), qb + k0), SOK3_OK);
            for (int l = 0; l < L - 1; ++l) {
                sok3_attitude_workspace w;
                sok3_attitude_workspace_init(&w);
                sok3_attitude_state st;
                cr_assert_eq(sok3_attitude_init(&st, q0[l]), SOK3_OK);
                for (long k = 0; k <= NWALK; ++k)
                    for (int c = 0; c < 3; ++c) own[k][c] = pi[k][c][l];
                int rc = SOK3_OK;
                for (long k0 = 0, i = 0; i < 3 && rc == SOK3_OK; k0 += walks[i++])
                    rc = sok3_attitude_walk(am, ptr[l], &w, dt, walks[i], (const double(*)[3])(own + k0), &st, qown + k0);
                cr_assert_eq(b.status[l], rc, "%s lane %d: status %d against the walk's %d", am->name, l, b.status[l], rc);
                if (l == blowup) {
                    cr_assert_eq(rc, SOK3_ENONFINITE, "%s: the blow-up lane", am->name);
                    for (long k = 0; k < NWALK; ++k) cr_assert(isnan(qb[k][0][l]));
                    continue;
                }
                for (long k = 0; k < NWALK; ++k) {
                    const double got[4] = {qb[k][0][l], qb[k][1][l], qb[k][2][l], qb[k][3][l]};
                    cr_assert(same(got, qown[k], 4), "%s lane %d step %ld: %.17g %.17g %.17g %.17g against %.17g %.17g %.17g %.17g",
                              am->name, l, k + 1, got[0], got[1], got[2], got[3], qown[k][0], qown[k][1], qown[k][2],
                              qown[k][3]);
                }
                cr_assert(memcmp(&b.st[l], &st, sizeof st) == 0, "%s lane %d: state", am->name, l);
                cr_assert_eq(b.w[l].steps, w.steps, "%s lane %d: steps", am->name, l);
                cr_assert_eq(b.w[l].failures, w.failures);
                cr_assert_eq(b.w[l].exact_setups, w.exact_setups, "%s lane %d: set-ups %lu against %lu", am->name, l,
                             b.w[l].exact_setups, w.exact_setups);
            }
            cr_expect(!strcmp(am->name, "akw_exp") || b.w[2].exact_setups > 1, "%s: lane 2 set up again", am->name);
        }
}
