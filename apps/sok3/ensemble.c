/* `sok3 ensemble` (ensemble.h): read the resolved ensemble, draw and integrate the samples, write the
 * statistics.
 *
 * Samples. Draw j of sample k is a uniform number from a counter-based generator: the 64-bit
 * finaliser of SplitMix64 (Steele, Lea, Flood, OOPSLA 2014) applied to (seed, k, j), so any sample
 * is recomputed alone from its index and the result does not depend on the order, the threads or
 * the machines the samples ran on. Component c (I1..I3, eps1..eps3, Pi0, q0) uses the draws
 * 256 c + t. A normal is drawn by Box-Muller from two uniforms, truncated to [lo, hi] by rejection
 * (at most 128 pairs; then the sample is counted as failed). A sample's quaternion is normalised.
 *
 * Integration: the parametric model bound to the sample's body and gains (sok3_system_bind), the
 * ensemble's stepper and attitude method, eight samples a group on the vector lanes (run_group:
 * the exact flow's and Lewis-Simo's batches; each lane the bits of sok3_trajectory_attitude, or
 * sok3_trajectory, on its sample), the quantities at t = 0 and every `every` steps. A sample whose body lies outside the domain, or
 * whose dH or dK asked for is undefined (H(0) = 0, K(0) = 0: qsink_defined), or whose step fails, is
 * counted by its reason and left out of the statistics.
 *
 * Statistics, per output time and quantity, over the samples that succeeded (the same bits for any
 * number of threads, ranks or chunks): n, the mean and the standard deviation (from exact sums,
 * ensemble_sums.h: each rounded once), min, the percentiles (linear between the order statistics
 * in IEEE 754's total order: the value at h = (n - 1) p / 100) and max. Each process keeps the
 * values of the chunks it computed (samples x outputs x quantities doubles; without MPI every
 * value), refused above 3/4 of the machine's memory; the statistics are reduced over the ranks
 * (compute_statistics). */
#define _POSIX_C_SOURCE 200809L
#include "ensemble.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "cnumber.h"
#include "ensemble_file.h"
#include "ensemble_g17.h"
#include "ensemble_hash.h"
#include "ensemble_mem.h"
#include "ensemble_sums.h"
#include "paper_impl.h" /* paper_run_program (apps/paper/main.c) */
#include "resolved.h"
#include "sok3/sok3.h"
#include "sok3/trajectory.h"
#include "sok3_parametric.h"

/* The reasons a sample fails before it is integrated (the steps' own codes follow: sok3_strerror). */
enum { WHY_OK, WHY_ORDER, WHY_TRIANGLE, WHY_UNIT_GAIN, WHY_DRAW, WHY_QUATERNION, WHY_DH0, WHY_DK0, WHY_STEP0 };
static const char *const why_text[WHY_STEP0] = {
    "", "body: not I1 > I2 > I3 > 0", "body: triangle inequality I2 + I3 >= I1 violated",
    "gains: some eps_i = 1 (H undefined)", "draw: no truncated normal in [lo, hi] after 128 pairs",
    "attitude: the quaternion drawn is zero", "quantity: dH undefined, H(0) = 0", "quantity: dK undefined, K(0) = 0"};


/* ---- the samples ---- */

/* SIGINT or SIGTERM, once received (on_signal): the integration stops after its chunk, the output
 * phase before its next block of rows, figure or file, and nothing of the output is left. */
static volatile sig_atomic_t stop_signal = 0;

static void on_signal(int sig) { stop_signal = sig; }

static uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

/* Draw j of sample k: uniform in [0, 1), 53 random bits. */
static double draw(const ensemble *e, uint64_t k, uint64_t j)
{
    const uint64_t z = mix64(mix64(mix64((uint64_t)e->seed) ^ k) + j);
    return (double)(z >> 11) * 0x1p-53;
}

/* The offset x of component c of sample k, by its distribution; 0 if it could not be drawn. */
static int offset(const ensemble *e, int c, uint64_t k, double *x)
{
    const dist *d = &e->comp[c];
    const uint64_t j = (uint64_t)c * 256;
    switch (d->kind) {
    case 1: *x = d->lo + (d->hi - d->lo) * draw(e, k, j); return 1;
    case 2:
        for (uint64_t t = 0; t < MAXDRAW; ++t) {
            const double u1 = 1 - draw(e, k, j + 2 * t), u2 = draw(e, k, j + 2 * t + 1); /* u1 in (0, 1] */
            const double z = d->sd * sqrt(-2 * log(u1)) * cos(2 * 3.14159265358979323846 * u2);
            if (z >= d->lo && z <= d->hi) {
                *x = z;
                return 1;
            }
        }
        return 0;
    case 3: {
        long i = (long)(draw(e, k, j) * d->n);
        *x = d->values[i < d->n ? i : d->n - 1];
        return 1;
    }
    default: *x = 0; return 1;
    }
}

typedef struct sample {
    double inertia[3], gains[3], pi0[3], q0[4];
} sample;

/* Sample k's parameters; WHY_OK or why it cannot run. */
static int draw_sample(const ensemble *e, uint64_t k, sample *s)
{
    double *dst[NCOMP], base[NCOMP];
    for (int i = 0; i < 3; ++i) {
        dst[i] = &s->inertia[i], base[i] = e->base.inertia[i];
        dst[3 + i] = &s->gains[i], base[3 + i] = e->base.gains[i];
        dst[6 + i] = &s->pi0[i], base[6 + i] = e->base.pi0[i];
    }
    for (int i = 0; i < 4; ++i) dst[9 + i] = &s->q0[i], base[9 + i] = e->base.attitude0[i];
    for (int c = 0; c < NCOMP; ++c) {
        double x;
        if (!offset(e, c, k, &x)) return WHY_DRAW;
        *dst[c] = e->comp[c].relative ? base[c] * (1 + x) : base[c] + x;
    }
    const double n = sqrt(s->q0[0] * s->q0[0] + s->q0[1] * s->q0[1] + s->q0[2] * s->q0[2] + s->q0[3] * s->q0[3]);
    if (!(n > 0)) return WHY_QUATERNION;
    for (int i = 0; i < 4; ++i) s->q0[i] /= n;
    /* the domain the base scene was read with (resolved.c) */
    const int body = resolved_body(s->inertia);
    if (body) return body == RESOLVED_ORDER ? WHY_ORDER : WHY_TRIANGLE;
    return resolved_unit_gain(s->gains) ? WHY_UNIT_GAIN : WHY_OK;
}

/* The chunks: samples, per chunk, values per sample. */
typedef struct par_geom {
    long long samples, chunk;
    size_t stride;
} par_geom;

static long long geom_n(const par_geom *g, long long c)
{
    const long long k0 = c * g->chunk;
    return g->samples - k0 < g->chunk ? g->samples - k0 : g->chunk;
}

/* The values are kept chunk by chunk (the checkpoint's chunks, in order), and in a chunk of n
 * samples column by column: the value at offset o = j nq + i (output j, quantity i) of its sample m
 * at o n + m. The statistics read whole columns, in runs of n contiguous values, instead of one
 * value of each sample's row of stride values (a TLB and cache miss a value at 10^6 samples); a
 * chunk stays one block (one MPI message, one checkpoint file). Sample k's value at offset o: */
static size_t geom_at(const par_geom *g, long long k, size_t o)
{
    const long long c = k / g->chunk, k0 = c * g->chunk;
    return (size_t)k0 * g->stride + o * (size_t)geom_n(g, c) + (size_t)(k - k0);
}

/* The sink of one sample: its quantities at each output into vals[(j nq + i) ld] (ld: the samples
 * of its chunk, geom_at). */
typedef struct qsink {
    const ensemble *e;
    double *vals, h0, k0;
    size_t ld;
    long j;
} qsink;

static qsink qsink_make(const ensemble *e, double *vals, size_t ld, double h0, double k0)
{
    const qsink q = {e, vals, h0, k0, ld, 0};
    return q;
}

/* WHY_OK, or why a drift asked for has no value: with H(0) = 0 (K(0) = 0) dH = H/H(0) - 1 (dK) is
 * 0/0 at t = 0 and +-inf or NaN after, which would make the statistics NaN; such a sample is
 * counted by the first of them asked for, not integrated. */
static int qsink_defined(const qsink *s)
{
    for (int i = 0; i < s->e->nq; ++i) {
        if (s->e->q[i] == Q_DH && s->h0 == 0) return WHY_DH0;
        if (s->e->q[i] == Q_DK && s->k0 == 0) return WHY_DK0;
    }
    return WHY_OK;
}

/* The quantities of one row into v (e->nq of them): Pi, the attitude error angle to the target
 * (given: sok3_quat_angle, or its batch over the lanes), and the drifts of H and K. */
static void qsink_values(const qsink *s, const double pi[3], double angle, double energy, double casimir, double *v)
{
    const ensemble *e = s->e;
    for (int i = 0; i < e->nq; ++i) {
        switch (e->q[i]) {
        case Q_PI1:
        case Q_PI2:
        case Q_PI3: v[i] = pi[e->q[i] - Q_PI1]; break;
        case Q_ANGLE: v[i] = angle; break;
        case Q_DH: v[i] = energy / s->h0 - 1; break;
        default: v[i] = casimir / s->k0 - 1; break;
        }
    }
}

/* A row's values into vals, ld apart: computed first, then stored (stored as they were computed,
 * each store could alias the row and e, which were reloaded after it: perf at 10^5 samples,
 * sok3_quat_mul's and qsink_write's samples x3 and x2) */
static void qsink_store(qsink *s, const double *v)
{
    double *to = s->vals + (size_t)s->j * (size_t)s->e->nq * s->ld;
    for (int i = 0; i < s->e->nq; ++i) to[(size_t)i * s->ld] = v[i];
    s->j += 1;
}

static int qsink_write(void *ctx, const sok3_row *r)
{
    qsink *s = ctx;
    double v[NQ];
    qsink_values(s, r->pi, s->e->am ? sok3_quat_angle(s->e->target, r->q) : 0, r->energy, r->casimir, v);
    qsink_store(s, v);
    return SOK3_OK;
}

/* Integrate sample k into vals (nout nq values, ld apart: qsink) by the single-trajectory API (Lewis-Simo or
 * Munthe-Kaas; the exact flow's samples go by lanes, run_group); WHY_OK, a WHY_* or WHY_STEP0 +
 * the step's code. */
static int run_sample(const ensemble *e, uint64_t k, sample *s, double *vals, size_t ld)
{
    int why = draw_sample(e, k, s);
    if (why) return why;
    double par[SOK3_PARAMETRIC_NPAR];
    sok3_system sys;
    if (sok3_system_bind(&sys, &sok3_parametric, s->inertia, s->gains, par, SOK3_PARAMETRIC_NPAR) != SOK3_OK)
        return WHY_ORDER; /* not reached: draw_sample checked the domain */
    qsink q = qsink_make(e, vals, ld, sys.model->energy(sys.par, s->pi0), sys.model->casimir(sys.par, s->pi0));
    if ((why = qsink_defined(&q))) return why;
    const sok3_sink sink = {qsink_write, &q};
    sok3_workspace w;
    sok3_workspace_init(&w);
    double pi[3] = {s->pi0[0], s->pi0[1], s->pi0[2]};
    int rc;
    if (e->am) {
        sok3_attitude_workspace aw;
        sok3_attitude_workspace_init(&aw);
        sok3_attitude_state st;
        rc = sok3_attitude_init(&st, s->q0);
        if (!rc) rc = sok3_trajectory_attitude(&sys, e->dyn, &w, e->am, &aw, e->base.dt, e->steps, e->every, pi, &st, &sink, NULL);
    } else {
        rc = sok3_trajectory(&sys, e->dyn, &w, e->base.dt, e->steps, e->every, pi, NULL, &sink, NULL);
    }
    return rc ? WHY_STEP0 + rc : WHY_OK;
}

/* Lewis-Simo samples on the lanes of sok3_lewis_simo_batch_walk (each lane the bits of sok3_lewis_simo
 * on its sample), the attitude steps per lane after each block, and the outputs every `every` steps:
 * the rows of sok3_trajectory_attitude (sok3_trajectory without an attitude method) on each sample.
 * rc[l]: 0 or the code of lane l's first failure. */
static void run_lewis_simo_lanes(const ensemble *e, const sok3_system *const *ptr, const double (*pi0)[3],
                                 const double (*q0)[4], qsink *q, int lanes, int *rc)
{
    enum { L = SOK3_BATCH_LANES };
    sok3_lewis_simo_batch b;
    sok3_attitude_workspace aw[L];
    sok3_attitude_state st[L];
    double pi[3][L];
    sok3_row row;
    memset(&row, 0, sizeof row);
    const int brc = sok3_lewis_simo_batch_init(&b, ptr, lanes);
    for (int l = 0; l < L; ++l) {
        for (int i = 0; i < 3; ++i) pi[i][l] = l < lanes ? pi0[l][i] : 0;
        rc[l] = l >= lanes ? SOK3_EINVAL : brc ? brc : SOK3_OK;
        if (l < lanes && e->am) { /* as run alone: the attitude first */
            sok3_attitude_workspace_init(&aw[l]);
            if (!rc[l]) rc[l] = sok3_attitude_init(&st[l], q0[l]);
        }
        if (!rc[l]) rc[l] = b.status[l];
        if (rc[l] && !brc) b.status[l] = rc[l]; /* not stepped */
    }
    if (brc) return;
    /* blocks of steps by sok3_lewis_simo_batch_walk (its rows: Pi after each step), each ending at
     * an output or the end; then each lane's attitude steps over the rows, up to the lane's first
     * failure (its momentum's, when its workspace counted fewer steps than the block's, or its
     * attitude's): the steps and codes of step after step, momentum before attitude */
    enum { W = 64 };
    double rows[W][3][L];
    for (long long n = 0, m = 0;; n += m) {
        if (n % e->every == 0)
            for (int l = 0; l < lanes; ++l) {
                if (rc[l]) continue;
                row.t = (double)n * e->base.dt;
                for (int i = 0; i < 3; ++i) row.pi[i] = pi[i][l];
                row.energy = ptr[l]->model->energy(ptr[l]->par, row.pi);
                row.casimir = ptr[l]->model->casimir(ptr[l]->par, row.pi);
                if (e->am) memcpy(row.q, st[l].q, sizeof row.q);
                qsink_write(&q[l], &row);
            }
        if (n >= e->steps) break;
        m = e->every - n % e->every;
        if (m > W) m = W;
        if (m > e->steps - n) m = e->steps - n;
        double before[3][L];
        unsigned long done0[L];
        memcpy(before, pi, sizeof before);
        for (int l = 0; l < L; ++l) done0[l] = b.w[l].steps;
        sok3_lewis_simo_batch_walk(&b, e->base.dt, (long)m, pi, rows);
        for (int l = 0; l < lanes; ++l) {
            if (rc[l]) continue;
            const long ok = (long)(b.w[l].steps - done0[l]); /* its steps that succeeded */
            for (long k = 0; e->am && k < ok && !rc[l]; ++k) {
                const double *a = k ? &rows[k - 1][0][l] : &before[0][l], *c = &rows[k][0][l];
                const double p0[3] = {a[0], a[L], a[2 * L]}, p1[3] = {c[0], c[L], c[2 * L]};
                rc[l] = e->am->step(ptr[l], &aw[l], e->base.dt, p0, p1, &st[l]);
            }
            if (!rc[l] && ok < m) rc[l] = b.status[l];
            if (rc[l]) b.status[l] = rc[l]; /* not stepped again */
        }
    }
}

/* Samples k0 .. k0 + n - 1 (n <= SOK3_BATCH_LANES) into st[] and vals (sample j's at vals + j sj, its
 * values ld apart: qsink). The
 * exact flow's samples go together, one per lane, through sok3_exact_batch and
 * sok3_attitude_batch, whose lanes give the bits of each sample's own cursor and attitude walks
 * (sok3/exact.h, sok3/attitude.h), which are those of sok3_trajectory_attitude with
 * sok3_exact_flow (tests/test_ensemble.c compares the statistics); Lewis-Simo samples on the
 * lanes of sok3_lewis_simo_batch_step (run_lewis_simo_lanes); Munthe-Kaas samples one by one
 * (run_sample). */
static void run_group(const ensemble *e, uint64_t k0, int n, int *st, double *vals, size_t sj, size_t ld)
{
    enum { L = SOK3_BATCH_LANES, W = 512 };
    sample s[L];
    double par[L][SOK3_PARAMETRIC_NPAR];
    sok3_system sys[L];
    const sok3_system *ptr[L];
    double pi0[L][3], q0[L][4];
    qsink q[L];
    int lane[L], lanes = 0, rc_of_lanes[L]; /* the samples that run on the lanes, by lane */
    for (int j = 0; j < n; ++j) {
        if (e->dyn != &sok3_exact_flow && e->dyn != &sok3_lewis_simo) {
            st[j] = run_sample(e, k0 + (uint64_t)j, &s[0], vals + (size_t)j * sj, ld);
            continue;
        }
        st[j] = draw_sample(e, k0 + (uint64_t)j, &s[lanes]);
        if (st[j]) continue;
        const int l = lanes++;
        if (sok3_system_bind(&sys[l], &sok3_parametric, s[l].inertia, s[l].gains, par[l], SOK3_PARAMETRIC_NPAR) != SOK3_OK) {
            st[j] = WHY_ORDER; /* not reached: draw_sample checked the domain */
            --lanes;
            continue;
        }
        ptr[l] = &sys[l];
        memcpy(pi0[l], s[l].pi0, sizeof pi0[l]);
        memcpy(q0[l], s[l].q0, sizeof q0[l]);
        q[l] = qsink_make(e, vals + (size_t)j * sj, ld, sys[l].model->energy(sys[l].par, s[l].pi0),
                          sys[l].model->casimir(sys[l].par, s[l].pi0));
        if ((st[j] = qsink_defined(&q[l]))) {
            --lanes;
            continue;
        }
        lane[l] = j;
    }
    if (!lanes) return;
    if (e->dyn == &sok3_lewis_simo) {
        run_lewis_simo_lanes(e, ptr, (const double(*)[3])pi0, (const double(*)[4])q0, q, lanes, rc_of_lanes);
        for (int l = 0; l < lanes; ++l) st[lane[l]] = rc_of_lanes[l] ? WHY_STEP0 + rc_of_lanes[l] : WHY_OK;
        return;
    }
    static _Thread_local double pi[W + 1][3][L], qr[W][4][L]; /* 230 kB: off the threads' stacks */
    sok3_exact_batch eb;
    sok3_attitude_batch ab;
    int rc[L];
    const int erc = sok3_exact_batch_init(&eb, ptr, (const double(*)[3])pi0, lanes, e->base.dt, SOK3_EXACT_RESYNC);
    const int arc = e->am ? sok3_attitude_batch_init(&ab, e->am, ptr, (const double(*)[4])q0, lanes) : SOK3_OK;
    for (int l = 0; l < L; ++l) {
        /* as run alone: the attitude set up first, then the orbit (at the first step) */
        rc[l] = l >= lanes ? SOK3_EINVAL : erc ? erc : arc ? arc : e->am && ab.status[l] ? ab.status[l] : eb.status[l];
        for (int i = 0; i < 3; ++i) pi[0][i][l] = l < lanes ? pi0[l][i] : 0;
    }
    /* the outputs' H, K and angle lane by lane on the vectors (the kernels' and sok3_quat_angle's
     * bits): the lanes' parameters side by side (a lane not in use: the first's) */
    double lpar[SOK3_BATCH_NPAR][L];
    for (int l = 0; l < L; ++l) sok3_batch_par_set(&sok3_parametric, &lpar[0][0], l, sys[l < lanes ? l : 0].par);
    /* n0 points stepped so far, the last m of them in pi[1 .. m] (qr[0 .. m-1]): point n0 - m + k */
    for (long long n0 = 0, m = 0;; n0 += m) {
        /* the outputs (t = 0 before the first block): the points that are multiples of every */
        const long long k1 = n0 ? 1 : 0, first = k1 + (e->every - (n0 - m + k1) % e->every) % e->every;
        for (long long k = first; k <= m; k += e->every) {
            double h[L], c[L], a[L] = {0}, qk[4][L], v[NQ];
            sok3_parametric.energy_batch(&lpar[0][0], &pi[k][0][0], h);
            sok3_parametric.casimir_batch(&lpar[0][0], &pi[k][0][0], c);
            if (e->am) { /* t = 0: q0 as sok3_attitude_init normalised it */
                for (int i = 0; i < 4; ++i)
                    for (int l = 0; l < L; ++l) qk[i][l] = k ? qr[k - 1][i][l] : ab.st[l].q[i];
                sok3_quat_angle_batch(e->target, (const double(*)[L])qk, a);
            }
            for (int l = 0; l < lanes; ++l) {
                if (rc[l]) continue;
                const double pl[3] = {pi[k][0][l], pi[k][1][l], pi[k][2][l]};
                qsink_values(&q[l], pl, a[l], h[l], c[l], v);
                qsink_store(&q[l], v);
            }
        }
        if (n0 >= e->steps) break;
        if (m) memcpy(pi[0], pi[m], sizeof pi[0]);
        m = e->steps - n0 < W ? e->steps - n0 : W;
        sok3_exact_batch_walk(&eb, m, pi + 1);
        if (e->am) sok3_attitude_batch_walk(&ab, e->base.dt, m, (const double(*)[3][L])pi, qr);
        /* a lane's first failure, as the driver meets it: the earlier step's, and in one step the
         * momentum's before the attitude's (the batches' rows are NaN from a lane's failure on) */
        for (int l = 0; l < lanes; ++l) {
            if (rc[l]) continue;
            const int ea = eb.status[l], aa = e->am ? ab.status[l] : SOK3_OK;
            if (ea && aa) {
                long long pe = 1, pa = 1; /* the steps that failed: Pi at pe, q at pa not finite */
                while (pe < m && pi[pe][0][l] == pi[pe][0][l]) ++pe;
                while (pa < m && qr[pa - 1][0][l] == qr[pa - 1][0][l]) ++pa;
                rc[l] = pe <= pa ? ea : aa;
            } else {
                rc[l] = ea ? ea : aa;
            }
        }
    }
    for (int l = 0; l < lanes; ++l) st[lane[l]] = rc[l] ? WHY_STEP0 + rc[l] : WHY_OK;
}

/* ---- statistics and output ---- */

/* The order statistics by radix selection on the doubles' bits (a key whose unsigned order is the
 * numbers' total order of IEEE 754: -NaN < -inf < ... < -0 < +0 < ... < +inf < +NaN), in rounds that
 * every MPI rank runs alike on the keys it holds: a part of a column's keys (at first all of them)
 * has its least and largest key (reduced over the ranks); the bits above the highest bit in which
 * they differ are common, and the next SEL_BITS bits are counted in a histogram (summed over the
 * ranks); the buckets that hold a wanted rank become the next round's parts, their keys gathered (in
 * one pass without a branch: every key stored, its bucket's part moved on). A part whose least and
 * largest keys agree is that key. Counts are integers, so any grouping of the samples over ranks,
 * threads and chunks finds the same keys, and at most 64 / SEL_BITS + 1 rounds are needed. */
enum { SEL_BITS = 12, SEL_N = 1 << SEL_BITS, SEL_PARTS = 2 * MAXPCT, SEL_MAXG = 64 };

static uint64_t dkey(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u >> 63 ? ~u : u | (uint64_t)1 << 63;
}

static double dval(uint64_t k)
{
    const uint64_t u = k >> 63 ? k & ~((uint64_t)1 << 63) : ~k;
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* The reductions over the MPI ranks, in place, the same on every rank (without MPI: nothing). */
static int par_size(void);
static void par_max(int *v, int n);
static void par_sum_ll(long long *v, int n);
static void par_sum_u64(uint64_t *v, size_t n);
static void par_minmax_u64(uint64_t *lo, uint64_t *hi, int n);
static void par_sum_sums(exact_sums *s, int n);

/* The chunks a rank holds for the statistics: chunk c's statuses and values (column by column:
 * geom_at) at cs[c] and cv[c]; NULL for a chunk another rank holds. With the values on disk (cp,
 * not NULL) cv is NULL and the values are read from the chunk's checkpoint file (chunk_values). */
typedef struct held {
    int **cs;
    double **cv;
    const char *cp;
} held;

static int chunk_values(const char *cp, long long c, long long n, size_t o0, size_t ncols, double *to);

/* A part of a column's keys: its local keys at key[off .. off + cnt), `below` keys (over all
 * ranks) less than its keys, the wanted ranks rank[i0 .. i1) (wanted_ranks); lo, hi its least and
 * largest (reduced), shift the lowest bit its histogram counts. */
typedef struct sel_part {
    long long below;
    long off, cnt;
    int i0, i1, shift;
    uint64_t lo, hi;
} sel_part;

typedef struct sel_col {
    uint64_t *key[2]; /* the parts' keys, this round's in key[cur] */
    int cur, nparts;
    sel_part part[SEL_PARTS];
    uint64_t got[SEL_PARTS]; /* the keys of the wanted ranks (wanted_ranks) */
} sel_col;

/* The order statistics the percentiles need among n values: percentile p lies between ranks
 * floor((n - 1) p / 100) and the next (the same at n - 1). Two percentiles may share ranks, and one's
 * upper rank be the next one's lower (n = 2: every percentile wants ranks 0 and 1), while the bucket
 * walk of stats_group takes the ranks of a part in increasing order: so each rank once, increasing,
 * in rank[0 .. count) (returned), and percentile p's two at rank[at[2 p]] and rank[at[2 p + 1]]. */
static int wanted_ranks(const ensemble *e, long long n, long long *rank, int *at)
{
    long long want[2 * MAXPCT];
    for (int p = 0; p < e->np; ++p) {
        const long long k = (long long)floor((double)(n - 1) * e->pct[p] / 100);
        want[2 * p] = k, want[2 * p + 1] = k + 1 < n ? k + 1 : k;
    }
    int m = 0;
    for (int j = 0; j < 2 * e->np; ++j) { /* by insertion (at most 2 MAXPCT ranks) */
        int i = 0;
        while (i < m && rank[i] < want[j]) ++i;
        if (i < m && rank[i] == want[j]) continue;
        memmove(rank + i + 1, rank + i, (size_t)(m - i) * sizeof *rank);
        rank[i] = want[j], ++m;
    }
    for (int j = 0; j < 2 * e->np; ++j)
        for (at[j] = 0; rank[at[j]] != want[j];) ++at[j];
    return m;
}

/* Where the row of statistics of offset o (output j, quantity i at o = j nq + i) starts: row
 * i nout + j, quantity by quantity as statistics.csv has them. */
static size_t stat_row(const ensemble *e, long nout, size_t o)
{
    return (o % (size_t)e->nq * (size_t)nout + o / (size_t)e->nq) * (size_t)(4 + e->np);
}

/* The values src[j] of the samples that succeeded (sc[j] == WHY_OK, j < nc) into to, added to s
 * (the calling thread's scratch) and then turned into their keys in place, *lo and *hi their least
 * and largest so far: the count. */
static long take_run(const double *src, const int *sc, size_t nc, double *to, exact_sums *s, exact_sums_scratch **scratch,
                     uint64_t *lo, uint64_t *hi)
{
    long m = 0;
    for (size_t j = 0; j < nc; ++j)
        if (sc[j] == WHY_OK) to[m++] = src[j];
#ifdef _OPENMP
    exact_sums_add(s, to, (size_t)m, scratch[omp_get_thread_num()]);
#else
    exact_sums_add(s, to, (size_t)m, scratch[0]);
#endif
    uint64_t *key = (uint64_t *)(void *)to, l = *lo, u = *hi;
    for (long j = 0; j < m; ++j) {
        const uint64_t k = dkey(to[j]);
        key[j] = k;
        l = k < l ? k : l;
        u = k > u ? k : u;
    }
    *lo = l, *hi = u;
    return m;
}

/* The parts numbered one after another over the columns: first[b], column b's first; the count */
static int part_offsets(const sel_col *col, int ng, int *first)
{
    int m = 0;
    for (int b = 0; b < ng; m += col[b++].nparts) first[b] = m;
    return m;
}

/* Statistics of the columns o0 .. o0 + ng - 1 over the samples that succeeded (n of them over all
 * ranks, nloc here): st's rows (mean, sd, min, percentiles, max), on every rank. x: ng nloc doubles,
 * buf ng nloc keys, hist 4 ng np SEL_N counts, tmp (values on disk) ng chunk doubles. Collective; 0
 * on every rank when one could not read its values (after a message). */
static int stats_group(const ensemble *e, const par_geom *g, const held *h, size_t o0, int ng, long long n, long nloc,
                       long nout, double *x, uint64_t *buf, uint64_t *hist, double *tmp, exact_sums *sums,
                       exact_sums_scratch **scratch, double *st)
{
    const int nw = 2 * e->np;
    const long long nchunks = (e->samples + g->chunk - 1) / g->chunk;
    sel_col col[SEL_MAXG];
    long long rank[SEL_PARTS]; /* the ranks wanted, in every column */
    int at[SEL_PARTS];
    const int nr = wanted_ranks(e, n, rank, at);
    uint64_t lo[SEL_MAXG * SEL_PARTS], hi[SEL_MAXG * SEL_PARTS];
    /* the held chunks' values of each column, in chunk order, into x (one stream read and one
     * written a column: the columns of a chunk are a power of two of bytes apart, side by side they
     * would share a cache set; from the disk, the group's columns of a chunk in one read), each
     * chunk's run taken into the column's exact sums and turned into keys while it is in cache */
    for (int b = 0; b < ng; ++b) exact_sums_init(&sums[b]), lo[b] = UINT64_MAX, hi[b] = 0;
    int fail = 0;
    if (!h->cp) {
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1)
#endif
        for (int b = 0; b < ng; ++b) {
            double *to = x + (size_t)b * (size_t)nloc;
            long m = 0;
            for (long long c = 0; c < nchunks; ++c)
                if (h->cs[c]) {
                    const size_t nc = (size_t)geom_n(g, c);
                    m += take_run(h->cv[c] + (o0 + (size_t)b) * nc, h->cs[c], nc, to + m, &sums[b], scratch, &lo[b], &hi[b]);
                }
        }
    } else {
        long m = 0;
        for (long long c = 0; !fail && c < nchunks; ++c) {
            if (!h->cs[c]) continue;
            const size_t nc = (size_t)geom_n(g, c);
            fail = !chunk_values(h->cp, c, (long long)nc, o0, (size_t)ng, tmp);
            long add = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(static) reduction(max : add)
#endif
            for (int b = 0; b < ng; ++b)
                if (!fail) {
                    const long got = take_run(tmp + (size_t)b * nc, h->cs[c], nc, x + (size_t)b * (size_t)nloc + m, &sums[b],
                                              scratch, &lo[b], &hi[b]);
                    add = got > add ? got : add; /* (the same for every column) */
                }
            m += add;
        }
    }
    const int mine = fail;
    par_max(&fail, 1);
    if (fail && !mine) fprintf(stderr, "sok3 ensemble: another MPI rank could not read the values it kept on disk\n");
    if (fail) return 0;
    for (int b = 0; b < ng; ++b) {
        exact_sums_settle(&sums[b]);
        uint64_t *key = (uint64_t *)(void *)(x + (size_t)b * (size_t)nloc); /* (the doubles' memory, now keys) */
        sel_col *sc = &col[b];
        sc->key[0] = key, sc->key[1] = buf + (size_t)b * (size_t)nloc, sc->cur = 0;
        sc->nparts = nr ? 1 : 0;
        sc->part[0] = (sel_part){0, 0, nloc, 0, nr, 0, 0, 0};
    }
    par_sum_sums(sums, ng);
    par_minmax_u64(lo, hi, ng);
    for (int b = 0; b < ng; ++b) {
        col[b].part[0].lo = lo[b], col[b].part[0].hi = hi[b];
        double *row = st + stat_row(e, nout, o0 + (size_t)b);
        exact_sums_result(&sums[b], &row[0], &row[1]);
        row[2] = dval(lo[b]), row[3 + e->np] = dval(hi[b]);
    }
    for (int round = 0;; ++round) {
        /* the parts' least and largest keys (the first round's: the columns'), the parts resolved */
        if (round) { /* (a part may hold most of a column: values of one binade) */
            int at[SEL_MAXG];
            const int m = part_offsets(col, ng, at);
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1)
#endif
            for (int b = 0; b < ng; ++b)
                for (int q = 0; q < col[b].nparts; ++q) {
                    const sel_part *pt = &col[b].part[q];
                    const uint64_t *k = col[b].key[col[b].cur] + pt->off;
                    uint64_t l = UINT64_MAX, u = 0;
                    for (long j = 0; j < pt->cnt; ++j) l = k[j] < l ? k[j] : l, u = k[j] > u ? k[j] : u;
                    lo[at[b] + q] = l, hi[at[b] + q] = u;
                }
            par_minmax_u64(lo, hi, m);
            for (int b = 0; b < ng; ++b)
                for (int q = 0; q < col[b].nparts; ++q) col[b].part[q].lo = lo[at[b] + q], col[b].part[q].hi = hi[at[b] + q];
        }
        int live = 0;
        for (int b = 0; b < ng; ++b) {
            sel_col *sc = &col[b];
            int kept = 0;
            for (int q = 0; q < sc->nparts; ++q) {
                sel_part pt = sc->part[q];
                if (pt.lo == pt.hi) { /* one key: the order statistics wanted here */
                    for (int i = pt.i0; i < pt.i1; ++i) sc->got[i] = pt.lo;
                    continue;
                }
                int top = 63;
                while (!((pt.lo ^ pt.hi) >> top)) --top;
                pt.shift = top >= SEL_BITS - 1 ? top - (SEL_BITS - 1) : 0;
                sc->part[kept++] = pt;
            }
            sc->nparts = kept;
            live += kept;
        }
        if (!live) break;
        /* each part's histogram (counted here, summed over the ranks; hist's second half keeps the
         * counts here), the parts numbered one after another over the columns (first[b]: column b's first) */
        uint64_t *glob = hist, *mine = hist + (size_t)ng * (size_t)nw * SEL_N; /* (a part holds a wanted rank) */
        int first[SEL_MAXG];
        part_offsets(col, ng, first);
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1)
#endif
        for (int b = 0; b < ng; ++b)
            for (int q = 0; q < col[b].nparts; ++q) {
                const sel_part *pt = &col[b].part[q];
                uint64_t *hh = mine + (size_t)(first[b] + q) * SEL_N;
                memset(hh, 0, SEL_N * sizeof *hh);
                const uint64_t *k = col[b].key[col[b].cur] + pt->off;
                for (long j = 0; j < pt->cnt; ++j) ++hh[(k[j] >> pt->shift) & (SEL_N - 1)];
            }
        if (par_size() > 1) { /* (one rank: the counts here are the sums) */
            memcpy(glob, mine, (size_t)live * SEL_N * sizeof *glob);
            par_sum_u64(glob, (size_t)live * SEL_N);
        } else {
            glob = mine;
        }
        /* the buckets that hold wanted ranks: the next parts, their keys gathered into the other buffer */
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1)
#endif
        for (int b = 0; b < ng; ++b) {
            sel_col *sc = &col[b];
            sel_part next[SEL_PARTS];
            int nn = 0;
            long off = 0;
            uint64_t *dst = sc->key[1 - sc->cur];
            for (int q = 0; q < sc->nparts; ++q) {
                const sel_part *pt = &sc->part[q];
                const uint64_t *gh = glob + (size_t)(first[b] + q) * SEL_N;
                const uint64_t *mh = mine + (size_t)(first[b] + q) * SEL_N;
                unsigned char slot[SEL_N];
                memset(slot, 0, sizeof slot);
                const int base = nn;
                long long below = pt->below;
                for (int bkt = 0, i = pt->i0; bkt < SEL_N && i < pt->i1; below += (long long)gh[bkt++]) {
                    if (rank[i] >= below + (long long)gh[bkt]) continue;
                    sel_part np = {below, off, 0, i, i, 0, 0, 0};
                    while (i < pt->i1 && rank[i] < below + (long long)gh[bkt]) ++i;
                    np.i1 = i;
                    off += (long)mh[bkt];
                    next[nn] = np;
                    slot[bkt] = (unsigned char)(++nn - base);
                }
                /* every key stored, the pointer of its bucket's part moved on (slot 0: the others,
                 * into one word left behind): no branch to mispredict however many are kept */
                uint64_t trash, *at[SEL_PARTS + 1];
                at[0] = &trash;
                for (int i = base; i < nn; ++i) at[i - base + 1] = dst + next[i].off;
                const uint64_t *k = sc->key[sc->cur] + pt->off;
                for (long j = 0; j < pt->cnt; ++j) {
                    const unsigned sl = slot[(k[j] >> pt->shift) & (SEL_N - 1)];
                    *at[sl] = k[j];
                    at[sl] += sl != 0;
                }
                for (int i = base; i < nn; ++i) next[i].cnt = (long)(at[i - base + 1] - (dst + next[i].off));
            }
            memcpy(sc->part, next, (size_t)nn * sizeof *next);
            sc->nparts = nn;
            sc->cur = 1 - sc->cur;
        }
    }
    for (int b = 0; b < ng; ++b) {
        double *row = st + stat_row(e, nout, o0 + (size_t)b);
        for (int p = 0; p < e->np; ++p) {
            const double hh = (double)(n - 1) * e->pct[p] / 100;
            const double a = dval(col[b].got[at[2 * p]]), c = dval(col[b].got[at[2 * p + 1]]);
            row[3 + p] = a + (hh - floor(hh)) * (c - a);
        }
    }
    return 1;
}

/* One CSV file in dir; 0 after a message. */
static FILE *open_out(const char *dir, const char *name, char *path, size_t size)
{
    const int n = snprintf(path, size, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= size) {
        fprintf(stderr, "sok3 ensemble: %s: path too long\n", dir);
        return NULL;
    }
    FILE *f = fopen(path, "w");
    if (!f) fprintf(stderr, "sok3 ensemble: %s: cannot write: %s\n", path, strerror(errno));
    return f;
}

static int close_out(FILE *f, const char *path)
{
    const int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        fprintf(stderr, "sok3 ensemble: %s: cannot write output: %s\n", path, strerror(errno ? errno : EIO));
        return 0;
    }
    return 1;
}

/* A column's values and keys (nloc of each) and its histograms (2 np parts, counted and reduced). */
static double stat_column_bytes(long long nloc, int np)
{
    return 2 * sizeof(double) * (double)nloc + 2 * 2 * np * SEL_N * sizeof(uint64_t);
}

/* The columns are taken a group at a time: per group at most SEL_MAXG columns, and about
 * STAT_GROUP_BYTES of their values and keys, less under a --memory below 4 STAT_GROUP_BYTES (at
 * least one column a thread). */
#define STAT_GROUP_BYTES (256.0 * 1024 * 1024)
static int stat_group_size(long long nloc, size_t stride, int threads, int np, double limit)
{
    const double bytes = limit / 4 < STAT_GROUP_BYTES ? limit / 4 : STAT_GROUP_BYTES;
    const double fit = bytes / stat_column_bytes(nloc, np);
    long gsz = fit >= SEL_MAXG ? SEL_MAXG : (long)fit;
    if (gsz < threads) gsz = threads < SEL_MAXG ? threads : SEL_MAXG;
    if (gsz < 1) gsz = 1;
    return (int)((size_t)gsz < stride ? (size_t)gsz : stride);
}

/* Every row of statistics (row r = quantity i, output j at r = i nout + j; ncol values each) over
 * the held chunks of every rank, and the count of samples that succeeded; limit: the process's
 * memory (stat_group_size). Collective; 0 on every rank if one lacks the memory (after a message). */
static int compute_statistics(const ensemble *e, const par_geom *g, const held *h, long nout, int threads, double limit,
                              double *st, long long *nok)
{
    const long long nchunks = (e->samples + g->chunk - 1) / g->chunk;
    long long n = 0;
    for (long long c = 0; c < nchunks; ++c)
        if (h->cs[c])
            for (long long j = 0; j < geom_n(g, c); ++j) n += h->cs[c][j] == WHY_OK;
    const long nloc = (long)n;
    par_sum_ll(&n, 1);
    *nok = n;
    const size_t stride = (size_t)nout * (size_t)e->nq;
    const int gsz = stat_group_size(nloc, stride, threads, e->np, limit);
    double *x = ensemble_alloc((size_t)gsz * (size_t)nloc * sizeof *x + 1);
    uint64_t *buf = ensemble_alloc((size_t)gsz * (size_t)nloc * sizeof *buf + 1);
    uint64_t *hist = e->np ? malloc(2 * (size_t)gsz * 2 * (size_t)e->np * SEL_N * sizeof *hist) : NULL;
    exact_sums *sums = malloc((size_t)gsz * sizeof *sums);
    exact_sums_scratch **scratch = calloc((size_t)threads, sizeof *scratch);
    double *tmp = h->cp ? malloc((size_t)gsz * (size_t)g->chunk * sizeof *tmp) : NULL;
    int fail = !x || !buf || (e->np && !hist) || !sums || !scratch || (h->cp && !tmp);
    for (int t = 0; !fail && t < threads; ++t) fail = !(scratch[t] = exact_sums_scratch_new());
    int any = fail;
    par_max(&any, 1);
    if (fail) fprintf(stderr, "sok3 ensemble: out of memory for the statistics\n");
    else if (any) fprintf(stderr, "sok3 ensemble: another MPI rank is out of memory for the statistics\n");
    for (size_t o0 = 0; !any && n && o0 < stride; o0 += (size_t)gsz) {
        const int ng = (int)(stride - o0 < (size_t)gsz ? stride - o0 : (size_t)gsz);
        if (!stats_group(e, g, h, o0, ng, n, nloc, nout, x, buf, hist, tmp, sums, scratch, st)) any = 1;
    }
    for (int t = 0; scratch && t < threads; ++t) free(scratch[t]);
    free(x), free(buf), free(hist), free(sums), free(scratch), free(tmp);
    return !any;
}

static int write_statistics(const ensemble *e, const double *st, long long nok, long nout, const char *dir)
{
    char path[4096];
    const int ncol = 4 + e->np;
    const long nrows = (long)e->nq * nout;
    FILE *f = open_out(dir, "statistics.csv", path, sizeof path);
    if (!f) return 0;
    fprintf(f, "t,quantity,n,mean,sd,min");
    for (int p = 0; p < e->np; ++p) fprintf(f, ",p%g", e->pct[p]);
    fprintf(f, ",max\n");
    for (long r = 0; r < nrows; ++r) { /* quantity by quantity, each over time */
        const int i = (int)(r / nout);
        const long j = r % nout;
        fprintf(f, "%.17g,%s,%lld", (double)(j * e->every) * e->base.dt, quantity_names[e->q[i]], nok);
        for (int c = 0; c < ncol; ++c) /* none of a statistic of no sample, nor the sd of one (0/0) */
            if (nok > (c == 1)) fprintf(f, ",%.17g", st[(size_t)r * (size_t)ncol + (size_t)c]);
            else fputc(',', f);
        fputc('\n', f);
    }
    return close_out(f, path);
}

/* The samples left out, by reason (count[0]: those that succeeded), over the chunks every rank holds,
 * added (collective). A reason past NWHY is counted as failed, not by name. */
enum { NWHY = WHY_STEP0 + 16 };
static void count_failures(const ensemble *e, const par_geom *g, const held *h, long long *count)
{
    const long long nchunks = (e->samples + g->chunk - 1) / g->chunk;
    memset(count, 0, (NWHY + 1) * sizeof *count);
    for (long long c = 0; c < nchunks; ++c)
        for (long long j = 0; h->cs[c] && j < geom_n(g, c); ++j) {
            const int w = h->cs[c][j];
            ++count[w >= 0 && w < NWHY ? w : NWHY];
        }
    par_sum_ll(count, NWHY + 1);
}

static int write_failures(const long long *count, const char *dir)
{
    char path[4096];
    FILE *f = open_out(dir, "failures.csv", path, sizeof path);
    if (!f) return 0;
    fprintf(f, "reason,count\n");
    for (int w = 1; w < NWHY; ++w)
        if (count[w]) fprintf(f, "\"%s\",%lld\n", w < WHY_STEP0 ? why_text[w] : sok3_strerror(w - WHY_STEP0), count[w]);
    return close_out(f, path);
}

/* A per-sample table's rows 0 .. n-1, formatted by the threads a block each and written in row
 * order: the bytes of printing them one by one (%.17g is most of the output phase's time for 10^6
 * samples). row(ctx, k, buf) writes row k into buf (at most maxrow bytes, NUL included) and returns
 * its length; 0 for no row. 1, or 0 on a write error (the caller's close_out reports it) or a stop
 * signal (the caller's transaction reports it). */
typedef size_t (*row_fn)(const void *ctx, long long k, char *buf);
static int write_rows(FILE *f, long long n, size_t maxrow, row_fn row, const void *ctx)
{
    enum { ROWS = 2048, TASKS = 64 }; /* rows a task; tasks a round */
    char *buf = malloc((size_t)TASKS * ROWS * maxrow);
    size_t len[TASKS];
    int ok = 1;
    if (!buf) { /* no memory for the blocks: one row at a time */
        char one[256];
        if (maxrow > sizeof one) return 0;
        for (long long k = 0; k < n && ok && !stop_signal; ++k) {
            const size_t m = row(ctx, k, one);
            ok = fwrite(one, 1, m, f) == m;
        }
        return ok && !stop_signal;
    }
    for (long long r0 = 0; r0 < n && ok && !stop_signal; r0 += (long long)TASKS * ROWS) {
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1)
#endif
        for (int t = 0; t < TASKS; ++t) {
            char *b = buf + (size_t)t * ROWS * maxrow;
            size_t m = 0;
            for (long long k = r0 + (long long)t * ROWS; k < n && k < r0 + (long long)(t + 1) * ROWS; ++k)
                m += row(ctx, k, b + m);
            len[t] = m;
        }
        for (int t = 0; t < TASKS && ok; ++t) ok = fwrite(buf + (size_t)t * ROWS * maxrow, 1, len[t], f) == len[t];
    }
    free(buf);
    return ok && !stop_signal;
}

/* final.csv's row of sample k: its index and its values at the last output (none if it failed);
 * the text of "%lld" and ",%.17g" (g17: ensemble_g17.h) */
typedef struct final_rows {
    const ensemble *e;
    const par_geom *g;
    const int *status;
    const double *vals;
    long nout;
    const g17_table *t;
} final_rows;

static size_t final_row(const void *ctx, long long k, char *buf)
{
    const final_rows *c = ctx;
    const ensemble *e = c->e;
    if (c->status[k] != WHY_OK) return 0;
    const double *v = c->vals + geom_at(c->g, k, (size_t)(c->nout - 1) * (size_t)e->nq);
    const size_t ld = (size_t)geom_n(c->g, k / c->g->chunk);
    char digits[24];
    int nd = 0;
    for (unsigned long long u = (unsigned long long)k; nd == 0 || u; u /= 10) digits[nd++] = (char)('0' + u % 10);
    size_t m = 0;
    while (nd) buf[m++] = digits[--nd];
    for (int i = 0; i < e->nq; ++i) {
        buf[m++] = ',';
        m += g17(c->t, v[(size_t)i * ld], buf + m);
    }
    buf[m++] = '\n';
    return m;
}

/* Every sample's parameters (hexadecimal: exact) and status; its states at the outputs. */
static int write_samples(const ensemble *e, const par_geom *g, const int *status, const double *vals, long nout,
                         const char *dir)
{
    char path[4096];
    FILE *f = open_out(dir, "samples.csv", path, sizeof path);
    if (!f) return 0;
    fprintf(f, "sample,status,I1,I2,I3,eps1,eps2,eps3,pi1,pi2,pi3,q1,q2,q3,q4\n");
    for (long long k = 0; k < e->samples && !stop_signal; ++k) {
        sample s;
        draw_sample(e, (uint64_t)k, &s);
        fprintf(f, "%lld,%d", k, status[k]);
        const double *v[4] = {s.inertia, s.gains, s.pi0, s.q0};
        for (int a = 0; a < 4; ++a)
            for (int i = 0; i < (a == 3 ? 4 : 3); ++i) fprintf(f, ",%a", v[a][i]);
        fputc('\n', f);
    }
    if (!close_out(f, path)) return 0;
    f = open_out(dir, "states.csv", path, sizeof path);
    if (!f) return 0;
    fprintf(f, "sample,t");
    for (int i = 0; i < e->nq; ++i) fprintf(f, ",%s", quantity_names[e->q[i]]);
    fputc('\n', f);
    for (long long k = 0; k < e->samples && !stop_signal; ++k)
        if (status[k] == WHY_OK)
            for (long j = 0; j < nout; ++j) {
                fprintf(f, "%lld,%.17g", k, (double)(j * e->every) * e->base.dt);
                for (int i = 0; i < e->nq; ++i) fprintf(f, ",%.17g", vals[geom_at(g, k, (size_t)j * (size_t)e->nq + (size_t)i)]);
                fputc('\n', f);
            }
    return close_out(f, path);
}

#ifdef SOK3_HAVE_HDF5
#include <hdf5.h>
/* samples.h5 (HDF5): /parameters [samples][13] (I1..I3, eps1..eps3, pi1..pi3, q1..q4), /status
 * [samples] (0, or the reason's code of failures.csv's order: docs/scene-format.md), /t [outputs],
 * /values [samples][outputs][quantities] (NaN for a sample that failed); attributes `quantities`
 * (their names, comma separated) and `seed` on the root. */
static int write_hdf5(const ensemble *e, const par_geom *g, const int *status, const double *vals, long nout,
                      const char *dir)
{
    char path[8192];
    if ((size_t)snprintf(path, sizeof path, "%s/samples.h5", dir) >= sizeof path) return 0;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* errors are return values here, one line below */
    /* no times in the objects' headers (HDF5 records them by default): the same run, the same bytes */
    const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (fcpl >= 0) H5Pset_obj_track_times(fcpl, 0);
    if (dcpl >= 0) H5Pset_obj_track_times(dcpl, 0);
    const hid_t f = fcpl < 0 || dcpl < 0 ? -1 : H5Fcreate(path, H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
    if (fcpl >= 0) H5Pclose(fcpl);
    if (f < 0) {
        if (dcpl >= 0) H5Pclose(dcpl);
        fprintf(stderr, "sok3 ensemble: %s: cannot create\n", path);
        return 0;
    }
    const size_t ns = (size_t)e->samples;
    double *par = malloc(ns * 13 * sizeof *par), *t = malloc((size_t)nout * sizeof *t);
    double *v = ensemble_alloc(ns * (size_t)nout * (size_t)e->nq * sizeof *v);
    int ok = par && t && v;
    for (size_t k = 0; ok && k < ns; ++k) {
        if (!(k & 4095) && stop_signal) ok = 0;
        sample smp;
        draw_sample(e, k, &smp);
        const double *src[4] = {smp.inertia, smp.gains, smp.pi0, smp.q0};
        for (int a = 0, c = 0; a < 4; ++a)
            for (int i = 0; i < (a == 3 ? 4 : 3); ++i) par[k * 13 + (size_t)c++] = src[a][i];
        const size_t stride = (size_t)nout * (size_t)e->nq;
        for (size_t i = 0; i < stride; ++i)
            v[k * stride + i] = status[k] == WHY_OK ? vals[geom_at(g, (long long)k, i)] : (double)NAN;
    }
    for (long j = 0; ok && j < nout; ++j) t[j] = (double)(j * e->every) * e->base.dt;
    struct {
        const char *name;
        int rank;
        hsize_t dims[3];
        hid_t type;
        const void *data;
    } sets[] = {{"parameters", 2, {ns, 13, 0}, H5T_NATIVE_DOUBLE, par},
                {"status", 1, {ns, 0, 0}, H5T_NATIVE_INT, status},
                {"t", 1, {(hsize_t)nout, 0, 0}, H5T_NATIVE_DOUBLE, t},
                {"values", 3, {ns, (hsize_t)nout, (hsize_t)e->nq}, H5T_NATIVE_DOUBLE, v}};
    for (size_t i = 0; ok && !stop_signal && i < sizeof sets / sizeof sets[0]; ++i) {
        const hid_t sp = H5Screate_simple(sets[i].rank, sets[i].dims, NULL);
        const hid_t ds = sp < 0 ? -1 : H5Dcreate2(f, sets[i].name, sets[i].type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        ok = ds >= 0 && H5Dwrite(ds, sets[i].type, H5S_ALL, H5S_ALL, H5P_DEFAULT, sets[i].data) >= 0;
        if (ds >= 0) H5Dclose(ds);
        if (sp >= 0) H5Sclose(sp);
    }
    char names[128] = "";
    for (int i = 0; i < e->nq; ++i) snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? "," : "", quantity_names[e->q[i]]);
    if (ok) {
        const hid_t st = H5Tcopy(H5T_C_S1), sp = H5Screate(H5S_SCALAR);
        H5Tset_size(st, strlen(names) + 1);
        const hid_t a = H5Acreate2(f, "quantities", st, sp, H5P_DEFAULT, H5P_DEFAULT);
        ok = a >= 0 && H5Awrite(a, st, names) >= 0;
        if (a >= 0) H5Aclose(a);
        const long long seed = e->seed;
        const hid_t b = H5Acreate2(f, "seed", H5T_NATIVE_LLONG, sp, H5P_DEFAULT, H5P_DEFAULT);
        ok = ok && b >= 0 && H5Awrite(b, H5T_NATIVE_LLONG, &seed) >= 0;
        if (b >= 0) H5Aclose(b);
        H5Sclose(sp), H5Tclose(st);
    }
    if (H5Fclose(f) < 0) ok = 0;
    H5Pclose(dcpl);
    free(par), free(t), free(v);
    if (!ok && !stop_signal) fprintf(stderr, "sok3 ensemble: %s: cannot write output (HDF5)\n", path);
    return ok && !stop_signal;
}
#else
/* Not reached: the file was refused when it was read (ensemble.samples_format). */
static int write_hdf5(const ensemble *e, const par_geom *g, const int *status, const double *vals, long nout,
                      const char *dir)
{
    (void)e, (void)g, (void)status, (void)vals, (void)nout, (void)dir;
    return 0;
}
#endif

/* The final time's values of every sample that succeeded (for the histograms). */
static int write_final(const ensemble *e, const par_geom *g, const int *status, const double *vals, long nout,
                       const char *dir)
{
    char path[4096];
    FILE *f = open_out(dir, "final.csv", path, sizeof path);
    if (!f) return 0;
    fprintf(f, "sample");
    for (int i = 0; i < e->nq; ++i) fprintf(f, ",%s", quantity_names[e->q[i]]);
    fputc('\n', f);
    /* a row: 20 digits of the index, then per value a comma and at most 24 characters (g17's
     * buffer: 32, the NUL included), a newline */
    static g17_table t;
    g17_init(&t);
    const final_rows c = {e, g, status, vals, nout, &t};
    write_rows(f, e->samples, 24 + 25 * (size_t)e->nq + 8, final_row, &c);
    return close_out(f, path);
}

/* The histograms of the final values (hist.csv: quantity, bin, lo, hi, count; HIST_BINS equal bins
 * from the least to the largest value, statistics.csv's min and max of the final time), which the
 * figures draw: every rank counts the final values of the chunks it holds (from the disk when they
 * are kept there), and the counts are added. Collective; 0 on every rank when one could not read
 * its values. */
enum { HIST_BINS = 40 };
static void hist_range(const ensemble *e, const double *st, long nout, int i, double *lo, double *w)
{
    const double *row = st + stat_row(e, nout, (size_t)(nout - 1) * (size_t)e->nq + (size_t)i);
    const double hi = row[3 + e->np];
    *lo = row[2];
    *w = hi > *lo ? (hi - *lo) / HIST_BINS : 1;
}

static int count_hist(const ensemble *e, const par_geom *g, const held *h, long nout, const double *st, long long nok,
                      long long (*count)[HIST_BINS])
{
    const long long nchunks = (e->samples + g->chunk - 1) / g->chunk;
    const size_t last = (size_t)(nout - 1) * (size_t)e->nq;
    double lo[NQ], w[NQ];
    for (int i = 0; i < e->nq; ++i) hist_range(e, st, nout, i, &lo[i], &w[i]);
    memset(count, 0, NQ * sizeof *count);
    double *tmp = h->cp ? malloc((size_t)g->chunk * (size_t)e->nq * sizeof *tmp) : NULL;
    int fail = h->cp && !tmp;
    for (long long c = 0; nok && !fail && c < nchunks; ++c) {
        if (!h->cs[c]) continue;
        const size_t nc = (size_t)geom_n(g, c);
        const double *v = h->cv[c] ? h->cv[c] + last * nc : tmp;
        if (!h->cv[c]) fail = !chunk_values(h->cp, c, (long long)nc, last, (size_t)e->nq, tmp);
        for (int i = 0; !fail && i < e->nq; ++i)
            for (size_t j = 0; j < nc; ++j)
                if (h->cs[c][j] == WHY_OK) {
                    const long b = (long)((v[(size_t)i * nc + j] - lo[i]) / w[i]);
                    ++count[i][b < 0 ? 0 : b >= HIST_BINS ? HIST_BINS - 1 : b];
                }
    }
    free(tmp);
    const int mine = fail;
    par_max(&fail, 1);
    if (fail && !mine) fprintf(stderr, "sok3 ensemble: another MPI rank could not read the values it kept on disk\n");
    par_sum_ll(&count[0][0], NQ * HIST_BINS);
    return !fail;
}

static int write_hist(const ensemble *e, const double *st, long long nok, long nout, long long (*count)[HIST_BINS],
                      const char *dir)
{
    char path[4096];
    FILE *f = open_out(dir, "hist.csv", path, sizeof path);
    if (!f) return 0;
    fprintf(f, "quantity,bin,lo,hi,count\n");
    for (int i = 0; nok && i < e->nq; ++i) {
        double lo, w;
        hist_range(e, st, nout, i, &lo, &w);
        if (!(lo + HIST_BINS * w >= lo)) continue; /* (a NaN among the values) */
        for (int b = 0; b < HIST_BINS; ++b)
            fprintf(f, "%s,%d,%.17g,%.17g,%lld\n", quantity_names[e->q[i]], b, lo + b * w, lo + (b + 1) * w, count[i][b]);
    }
    return close_out(f, path);
}

/* The gnuplot script (plot.gp) and its run in dir: per quantity fig_<q>.png, the percentile band
 * (lowest to highest), the median (or the mean) and the mean over time, and the histogram of the
 * final values (40 bins). The figures are drawn by up to `procs` gnuplot processes at once (each
 * runs the preamble and every procs-th figure's part of plot.gp, from plot-<p>.gp, removed after),
 * started by plot_start and waited for by plot_wait, so that they draw while the other files are
 * written. Each figure's part sets all it draws with: the figures are those of `gnuplot plot.gp`. */
enum { PLOT_MAXP = NQ };
typedef struct plot_run {
    int n;
    pid_t pid[PLOT_MAXP];
    char script[PLOT_MAXP][4096 + 64]; /* DIR/.tmp-XXXXXX (4096 + 16) and a name */
} plot_run;

/* Quantity i's figure: its band, median and mean over time, and its histogram at the final time;
 * with no sample that succeeded (nok = 0: statistics.csv's cells and hist.csv's rows are empty,
 * which gnuplot refuses to plot), the two panels framed and saying so. */
static void plot_figure(FILE *f, const ensemble *e, int i, long long nok)
{
    if (!nok) {
        const char *q = quantity_names[e->q[i]];
        fprintf(f, "set output 'fig_%s.png'\nset multiplot layout 1,2 title '%s: %s (%lld samples, none succeeded: "
                   "failures.csv)' noenhanced\nset xrange [0:%.17g]\nset yrange [0:1]\nset xlabel 't'\nset ylabel '%s'\n"
                   "set label 1 'no sample succeeded' at graph 0.5, 0.5 center\nplot 2 notitle\n"
                   "set xrange [*:*]\nset xlabel '%s at t = %g'\nset ylabel 'samples'\nplot [0:1] 2 notitle\n"
                   "unset label 1\nset yrange [*:*]\nunset multiplot\n",
                q, e->name, q, e->samples, (double)e->steps * e->base.dt, q, q, (double)e->steps * e->base.dt);
        return;
    }
    int med = -1;
    for (int p = 0; p < e->np; ++p)
        if (e->pct[p] == 50) med = p;
    const char *q = quantity_names[e->q[i]];
    const int lo = 7, hi = 6 + e->np, mcol = med >= 0 ? 7 + med : 4;
    fprintf(f, "set output 'fig_%s.png'\nset multiplot layout 1,2 title '%s: %s (%lld samples)' noenhanced\n", q, e->name,
            q, e->samples);
    fprintf(f, "set xlabel 't'\nset ylabel '%s'\n", q);
    if (e->np >= 2)
        fprintf(f, "plot 'statistics.csv' every ::1 using 1:(strcol(2) eq '%s' ? column(%d) : NaN):(strcol(2) eq '%s' ? "
                   "column(%d) : NaN) with filledcurves fs transparent solid 0.3 title 'p%g .. p%g', \\\n"
                   "     '' every ::1 using 1:(strcol(2) eq '%s' ? column(%d) : NaN) with lines lw 2 title '%s', \\\n"
                   "     '' every ::1 using 1:(strcol(2) eq '%s' ? column(4) : NaN) with lines dt 2 title 'mean'\n",
                q, lo, q, hi, e->pct[0], e->pct[e->np - 1], q, mcol, med >= 0 ? "median" : "mean", q);
    else
        fprintf(f, "plot 'statistics.csv' every ::1 using 1:(strcol(2) eq '%s' ? column(4) : NaN) with lines lw 2 "
                   "title 'mean'\n", q);
    fprintf(f, "set xlabel '%s at t = %g'\nset ylabel 'samples'\nset boxwidth 0.9 relative\n"
               "plot 'hist.csv' every ::1 using (strcol(1) eq '%s' ? ($3 + $4) / 2 : NaN):5 with boxes fs solid 0.5 "
               "title 'histogram'\nunset multiplot\n",
            q, (double)e->steps * e->base.dt, q);
}

static void plot_preamble(FILE *f)
{
    fprintf(f, "# written by sok3 ensemble: gnuplot plot.gp (in this folder)\n"
               "set terminal pngcairo size 1200,500 enhanced font 'Sans,10'\n"
               "set datafile separator ','\nset key top left\nset grid\nunset colorbox\n");
}

/* gnuplot on script (a name in dir), not waited for: its pid, or -1. */
static pid_t spawn_gnuplot(const char *dir, const char *script)
{
    fflush(NULL);
    const pid_t pid = fork();
    if (pid == 0) {
        const int null = open("/dev/null", O_RDWR);
        if (null >= 0) dup2(null, 0), dup2(null, 1), dup2(null, 2);
        if (chdir(dir) != 0) _exit(127);
        execlp("gnuplot", "gnuplot", script, (char *)NULL);
        _exit(127);
    }
    return pid;
}

/* Write plot.gp and start the figures; 0 after a message (then nothing runs). */
static int plot_start(const ensemble *e, long long nok, const char *dir, int procs, plot_run *run)
{
    char path[4096];
    run->n = 0;
    FILE *f = open_out(dir, "plot.gp", path, sizeof path);
    if (!f) return 0;
    plot_preamble(f);
    for (int i = 0; i < e->nq; ++i) plot_figure(f, e, i, nok);
    if (!close_out(f, path)) return 0;
    const int np = procs < 1 ? 1 : procs > e->nq ? e->nq : procs > PLOT_MAXP ? PLOT_MAXP : procs;
    for (int p = 0; p < np; ++p) {
        char name[32];
        snprintf(name, sizeof name, np == 1 ? "plot.gp" : "plot-%d.gp", p);
        snprintf(run->script[p], sizeof run->script[p], "%s/%s", dir, name);
        if (np > 1) {
            FILE *g = open_out(dir, name, path, sizeof path);
            int ok = g != NULL;
            if (g) {
                plot_preamble(g);
                for (int i = p; i < e->nq; i += np) plot_figure(g, e, i, nok);
                ok = close_out(g, path);
            }
            if (!ok) {
                unlink(run->script[p]);
                run->n = p;
                return 0; /* plot_wait waits for those started and removes the scripts */
            }
        }
        run->pid[p] = spawn_gnuplot(dir, name);
        run->n = p + 1;
    }
    return 1;
}

/* Wait for the figures: 0 after a message when one failed, or without one when ok is 0 or a stop
 * signal came (the figures then killed). */
static int plot_wait(plot_run *run, int ok)
{
    for (int p = 0; p < run->n; ++p) {
        int st = 0;
        if (stop_signal) /* the figures are not wanted now: every one still running */
            for (int r = p; r < run->n; ++r)
                if (run->pid[r] > 0) kill(run->pid[r], SIGTERM);
        if (run->pid[p] < 0) st = -1;
        else
            while (waitpid(run->pid[p], &st, 0) < 0) {
                if (errno != EINTR) {
                    st = -1;
                    break;
                }
                if (stop_signal)
                    for (int r = p; r < run->n; ++r)
                        if (run->pid[r] > 0) kill(run->pid[r], SIGTERM);
            }
        if (stop_signal) ok = 0; /* (the transaction says why) */
        if (ok && (st != 0)) {
            fprintf(stderr, "sok3 ensemble: gnuplot failed on %s\n", run->script[p]);
            ok = 0;
        }
        if (run->n > 1) unlink(run->script[p]);
    }
    run->n = 0;
    return ok;
}

/* ---- MPI (when built with it and launched by mpirun): ranks split the chunks ---- */

/* Rank r computes the chunks c with c mod size == r that were not done before, in chunk order, keeps
 * their values and writes them into the checkpoint. A worker (r > 0) runs ahead of rank 0: it sends
 * each chunk's part that rank 0 writes out (the statuses and the final time's values; every value
 * with output.samples) without waiting for it to be received (MPI_Isend of a head {c, 0, 0} and the
 * two arrays, at most PAR_RING chunks in flight) and ends with the head {-1, its signal, 1 if its
 * checkpoint could not be written}. Rank 0 computes its own chunks meanwhile; after each it takes
 * what has come (MPI_Irecv straight into its arrays, MPI_Testany: it never waits while it has chunks
 * of its own), and when it has none left waits for the rest. Each worker gets exactly one control
 * message from rank 0: early, to stop after the chunk it is in (a signal, a checkpoint that cannot
 * be written, another worker's signal), or after its end. The statistics are then computed by all
 * ranks together, each over the chunks it holds (compute_statistics: exact sums and integer
 * histograms, reduced): the same bits for any number of ranks. */
enum { PAR_RING = 3, TAG_HEAD = 1, TAG_ST = 2, TAG_V = 3, TAG_CTRL = 4 };
/* Chunks in memory when the values stay on disk: the one computing, the one being written while it
 * computes, and those a worker may still be sending (PAR_RING in flight, par_worker_send). */
enum { DISK_RING = PAR_RING + 1 };

#ifdef SOK3_HAVE_MPI
#include <mpi.h>
static int par_on = 0; /* MPI_Init was called */

/* MPI is used when the process was started by an MPI launcher (mpirun, srun set these). */
static void par_init(int *argc, char ***argv)
{
    if (getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK")) {
        MPI_Init(argc, argv);
        par_on = 1;
    }
}
static void par_finish(void)
{
    if (par_on) MPI_Finalize();
}
static int par_rank(void)
{
    int r = 0;
    if (par_on) MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}
static int par_size(void)
{
    int n = 1;
    if (par_on) MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}
static void par_bcast(int *v, int n)
{
    if (par_on) MPI_Bcast(v, n, MPI_INT, 0, MPI_COMM_WORLD);
}
static void par_max(int *v, int n)
{
    if (par_on) MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
}
static void par_sum_ll(long long *v, int n)
{
    if (par_on) MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
}
static void par_sum_u64(uint64_t *v, size_t n)
{
    for (size_t i = 0; par_on && i < n; i += 1 << 28) /* (counts of an int) */
        MPI_Allreduce(MPI_IN_PLACE, v + i, (int)(n - i < 1 << 28 ? n - i : 1 << 28), MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
}
static void par_minmax_u64(uint64_t *lo, uint64_t *hi, int n)
{
    if (!par_on) return;
    MPI_Allreduce(MPI_IN_PLACE, lo, n, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, hi, n, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
}
static void par_sum_sums(exact_sums *s, int n) /* (settled: ensemble_sums.h) */
{
    if (par_on)
        MPI_Allreduce(MPI_IN_PLACE, s, (int)((size_t)n * sizeof *s / sizeof(int64_t)), MPI_INT64_T, MPI_SUM, MPI_COMM_WORLD);
}

/* Rank 0's side. req[w] (1 <= w < size) is worker w's next head, req[size + 2 s + 0/1] the statuses
 * and values of the chunk in slot s (slot_c[s], or -1 when the slot is free). */
typedef struct par_root {
    int size, nslot, sig, fail;
    long long (*head)[3];
    MPI_Request *req, *ctrl_req;
    long long *slot_c;
    int *left, *ctrl_sent, ctrl_msg;
} par_root;

/* 0 after a message (out of memory). */
static int par_root_begin(par_root *p)
{
    memset(p, 0, sizeof *p);
    p->size = par_size();
    if (p->size < 2) return 1;
    p->nslot = PAR_RING * (p->size - 1);
    p->head = calloc((size_t)p->size, sizeof *p->head);
    p->req = malloc(((size_t)p->size + 2 * (size_t)p->nslot) * sizeof *p->req);
    p->ctrl_req = malloc((size_t)p->size * sizeof *p->ctrl_req);
    p->slot_c = malloc((size_t)p->nslot * sizeof *p->slot_c);
    p->left = calloc((size_t)p->nslot, sizeof *p->left);
    p->ctrl_sent = calloc((size_t)p->size, sizeof *p->ctrl_sent);
    if (!p->head || !p->req || !p->ctrl_req || !p->slot_c || !p->left || !p->ctrl_sent) {
        fprintf(stderr, "sok3 ensemble: out of memory\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    for (int i = 0; i < p->size + 2 * p->nslot; ++i) p->req[i] = MPI_REQUEST_NULL;
    for (int w = 0; w < p->size; ++w) p->ctrl_req[w] = MPI_REQUEST_NULL;
    for (int s = 0; s < p->nslot; ++s) p->slot_c[s] = -1;
    for (int w = 1; w < p->size; ++w) MPI_Irecv(p->head[w], 3, MPI_LONG_LONG, w, TAG_HEAD, MPI_COMM_WORLD, &p->req[w]);
    return 1;
}

/* Worker w's control message, once. */
static void par_root_ctrl(par_root *p, int w)
{
    if (p->ctrl_sent[w]) return;
    p->ctrl_sent[w] = 1;
    MPI_Isend(&p->ctrl_msg, 1, MPI_INT, w, TAG_CTRL, MPI_COMM_WORLD, &p->ctrl_req[w]);
}

/* Tell every worker to stop after its chunk. */
static void par_root_stop(par_root *p)
{
    for (int w = 1; w < p->size; ++w) par_root_ctrl(p, w);
}

/* A worker's signal, once it has ended with one (0 before). */
static int par_root_signal(const par_root *p) { return p->sig; }

/* A worker's checkpoint could not be written (once it has ended). */
static int par_root_failed(const par_root *p) { return p->fail; }

/* The next chunk received in full into status (NULL: no statuses are sent) and into (per doubles
 * a sample: chunk c's at c chunk per): its index; -1 none yet (block = 0), -2 none to come (every worker has ended and
 * every chunk has come). */
static long long par_root_poll(par_root *p, const par_geom *g, int *status, double *into, size_t per, int block)
{
    if (p->size < 2) return -2;
    for (;;) {
        const int nreq = p->size + 2 * p->nslot;
        int idx = MPI_UNDEFINED, flag = 1;
        if (block) MPI_Waitany(nreq, p->req, &idx, MPI_STATUS_IGNORE);
        else MPI_Testany(nreq, p->req, &idx, &flag, MPI_STATUS_IGNORE);
        if (!flag) return -1;
        if (idx == MPI_UNDEFINED) return -2; /* nothing outstanding */
        if (idx >= p->size) { /* a chunk's part */
            const int s = (idx - p->size) / 2;
            if (--p->left[s]) continue;
            const long long c = p->slot_c[s];
            p->slot_c[s] = -1;
            return c;
        }
        const int w = idx;
        const long long c = p->head[w][0];
        if (c < 0) { /* worker w has ended */
            if (p->head[w][1] && !p->sig) p->sig = (int)p->head[w][1];
            if (p->head[w][2]) p->fail = 1;
            par_root_ctrl(p, w);
            continue;
        }
        int s = 0;
        while (s < p->nslot && p->slot_c[s] >= 0) ++s;
        if (s == p->nslot) { /* more chunks in flight than slots (small eager chunks): twice the slots */
            const int n = 2 * p->nslot;
            MPI_Request *r = realloc(p->req, ((size_t)p->size + 2 * (size_t)n) * sizeof *r);
            if (r) p->req = r;
            long long *sc = r ? realloc(p->slot_c, (size_t)n * sizeof *sc) : NULL;
            if (sc) p->slot_c = sc;
            int *l = sc ? realloc(p->left, (size_t)n * sizeof *l) : NULL;
            if (l) p->left = l;
            if (!l) {
                fprintf(stderr, "sok3 ensemble: out of memory\n");
                MPI_Abort(MPI_COMM_WORLD, 1);
            }
            for (int i = p->nslot; i < n; ++i) {
                p->slot_c[i] = -1, p->left[i] = 0;
                p->req[p->size + 2 * i] = p->req[p->size + 2 * i + 1] = MPI_REQUEST_NULL;
            }
            p->nslot = n;
        }
        const long long k0 = c * g->chunk, n = geom_n(g, c);
        p->slot_c[s] = c, p->left[s] = 2;
        MPI_Irecv(status ? status + k0 : NULL, status ? (int)n : 0, MPI_INT, w, TAG_ST, MPI_COMM_WORLD, &p->req[p->size + 2 * s]);
        MPI_Irecv(per ? into + (size_t)k0 * per : NULL, (int)((size_t)n * per), MPI_DOUBLE, w, TAG_V, MPI_COMM_WORLD,
                  &p->req[p->size + 2 * s + 1]);
        MPI_Irecv(p->head[w], 3, MPI_LONG_LONG, w, TAG_HEAD, MPI_COMM_WORLD, &p->req[w]);
    }
}

/* After the last chunk: the control messages delivered; the workers' signal (0 none). */
static int par_root_end(par_root *p)
{
    if (p->size < 2) return 0;
    par_root_stop(p); /* every worker has ended: its control message, if it has not had it */
    MPI_Waitall(p->size, p->ctrl_req, MPI_STATUSES_IGNORE);
    free(p->head), free(p->req), free(p->ctrl_req), free(p->slot_c), free(p->left), free(p->ctrl_sent);
    return p->sig;
}

/* A worker's side: the requests of the last PAR_RING chunks sent, slot `next` the one to use. */
typedef struct par_worker {
    int got_ctrl, ctrl_msg, next;
    long long head[PAR_RING][3];
    MPI_Request req[PAR_RING][3];
} par_worker;

static void par_worker_begin(par_worker *p)
{
    memset(p, 0, sizeof *p);
    for (int s = 0; s < PAR_RING; ++s)
        for (int i = 0; i < 3; ++i) p->req[s][i] = MPI_REQUEST_NULL;
}

/* Whether rank 0 has told this worker to stop. */
static int par_worker_stopped(par_worker *p)
{
    int flag = 0;
    if (!p->got_ctrl) MPI_Iprobe(0, TAG_CTRL, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
    if (flag) {
        MPI_Recv(&p->ctrl_msg, 1, MPI_INT, 0, TAG_CTRL, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        p->got_ctrl = 1;
    }
    return p->got_ctrl;
}

/* Send chunk c's statuses st (NULL: none) and its values v (count doubles; they stay as they are
 * until the end) without waiting, once the chunk sent PAR_RING chunks ago has left. */
static void par_worker_send(par_worker *p, const par_geom *g, long long c, const int *st, const double *v, size_t count)
{
    const int s = p->next;
    MPI_Waitall(3, p->req[s], MPI_STATUSES_IGNORE);
    p->head[s][0] = c, p->head[s][1] = 0, p->head[s][2] = 0;
    MPI_Isend(p->head[s], 3, MPI_LONG_LONG, 0, TAG_HEAD, MPI_COMM_WORLD, &p->req[s][0]);
    MPI_Isend(st, st ? (int)geom_n(g, c) : 0, MPI_INT, 0, TAG_ST, MPI_COMM_WORLD, &p->req[s][1]);
    MPI_Isend(v, (int)count, MPI_DOUBLE, 0, TAG_V, MPI_COMM_WORLD, &p->req[s][2]);
    p->next = (s + 1) % PAR_RING;
    for (int r = 0; r < PAR_RING; ++r) { /* progress on the sends in flight */
        int flag;
        MPI_Testall(3, p->req[r], &flag, MPI_STATUSES_IGNORE);
    }
}

/* The end: the head {-1, sig, fail}, every send delivered, rank 0's control message received. */
static void par_worker_end(par_worker *p, int sig, int fail)
{
    long long head[3] = {-1, sig, fail};
    MPI_Send(head, 3, MPI_LONG_LONG, 0, TAG_HEAD, MPI_COMM_WORLD);
    for (int s = 0; s < PAR_RING; ++s) MPI_Waitall(3, p->req[s], MPI_STATUSES_IGNORE);
    if (!p->got_ctrl) MPI_Recv(&p->ctrl_msg, 1, MPI_INT, 0, TAG_CTRL, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}
#else
static void par_init(int *argc, char ***argv) { (void)argc, (void)argv; }
static void par_finish(void) {}
static int par_rank(void) { return 0; }
static int par_size(void) { return 1; }
static void par_bcast(int *v, int n) { (void)v, (void)n; }
static void par_max(int *v, int n) { (void)v, (void)n; }
static void par_sum_ll(long long *v, int n) { (void)v, (void)n; }
static void par_sum_u64(uint64_t *v, size_t n) { (void)v, (void)n; }
static void par_minmax_u64(uint64_t *lo, uint64_t *hi, int n) { (void)lo, (void)hi, (void)n; }
static void par_sum_sums(exact_sums *s, int n) { (void)s, (void)n; }
typedef struct par_root {
    int unused;
} par_root;
static int par_root_begin(par_root *p) { return p != NULL; }
static void par_root_stop(par_root *p) { (void)p; }
static int par_root_signal(const par_root *p) { return (void)p, 0; }
static int par_root_failed(const par_root *p) { return (void)p, 0; }
static long long par_root_poll(par_root *p, const par_geom *g, int *status, double *into, size_t per, int block)
{
    (void)p, (void)g, (void)status, (void)into, (void)per, (void)block;
    return -2;
}
static int par_root_end(par_root *p) { return (void)p, 0; }
typedef struct par_worker {
    int unused;
} par_worker;
static void par_worker_begin(par_worker *p) { (void)p; }
static int par_worker_stopped(par_worker *p) { return (void)p, 1; }
static void par_worker_send(par_worker *p, const par_geom *g, long long c, const int *st, const double *v, size_t count)
{
    (void)p, (void)g, (void)c, (void)st, (void)v, (void)count;
}
static void par_worker_end(par_worker *p, int sig, int fail) { (void)p, (void)sig, (void)fail; }
#endif

/* ---- the folder, the checkpoint and the signals ---- */

/* ---- the output folder: one run at a time, and its files replaced as a whole ---- */

/* Rank 0 holds DIR/.lock (a POSIX record lock: fcntl, also across machines on NFS with its lock
 * manager) from before the checkpoint is opened to the run's end (dir_unlock, from
 * sok3_ensemble_main), so a second run into DIR is refused instead of racing the first for the
 * checkpoint and the files, and what a killed run left in DIR (its .tmp- folder) is known to
 * be nobody's (dir_clean). The lock goes with the process, however it ends; the file is
 * removed by a run that ends. */
static int lock_fd = -1;
static char lock_path[4096 + 16];

/* 0 after a message. */
static int dir_lock(const char *dir)
{
    snprintf(lock_path, sizeof lock_path, "%s/.lock", dir);
    for (int tries = 0; tries < 16; ++tries) {
        const int fd = open(lock_path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (fd < 0) {
            fprintf(stderr, "sok3 ensemble: %s: cannot create: %s\n", lock_path, strerror(errno));
            return 0;
        }
        struct flock l;
        memset(&l, 0, sizeof l);
        l.l_type = F_WRLCK;
        l.l_whence = SEEK_SET;
        if (fcntl(fd, F_SETLK, &l) != 0) {
            const int err = errno;
            close(fd);
            if (err == EACCES || err == EAGAIN)
                fprintf(stderr, "sok3 ensemble: %s: another sok3 ensemble is writing into this folder (it holds %s): "
                                "let it end, or write into another --out DIR\n", dir, lock_path);
            else
                fprintf(stderr, "sok3 ensemble: %s: cannot lock: %s\n", lock_path, strerror(err));
            return 0;
        }
        /* the file locked must still be the folder's: a run that ends removes its own */
        struct stat a, b;
        if (fstat(fd, &a) == 0 && stat(lock_path, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
            lock_fd = fd;
            return 1;
        }
        close(fd);
    }
    fprintf(stderr, "sok3 ensemble: %s: cannot lock: other runs keep replacing it\n", lock_path);
    return 0;
}

static void dir_unlock(void)
{
    if (lock_fd < 0) return;
    unlink(lock_path); /* before the lock is let go: a run waiting on this file then takes a new one */
    close(lock_fd);
    lock_fd = -1;
}

/* The files a run of e writes into DIR, or with e NULL every name a run may write there
 * (output_transaction removes an earlier run's that this run does not write, whatever its
 * quantities and options were); into names (at most NOUTPUTS), their count. */
enum { NOUTPUTS = 5 + NQ + 3 };
static int every_output(const ensemble *e, char (*names)[64])
{
    static const char *const fixed[5] = {"statistics.csv", "failures.csv", "final.csv", "hist.csv", "plot.gp"};
    static const char *const samples[3] = {"samples.h5", "samples.csv", "states.csv"};
    int n = 0, fig[NQ] = {0};
    for (int i = 0; i < 5; ++i)
        if (!e || i != 2 || e->write_final) snprintf(names[n++], 64, "%s", fixed[i]);
    for (int i = 0; e && i < e->nq; ++i) fig[e->q[i]] = 1;
    for (int i = 0; i < NQ; ++i)
        if (!e || fig[i]) snprintf(names[n++], 64, "fig_%s.png", quantity_names[i]);
    for (int i = 0; i < 3; ++i)
        if (!e || (e->write_samples && (i == 0) == (e->hdf5 != 0))) snprintf(names[n++], 64, "%s", samples[i]);
    return n;
}

/* Remove tmp, a transaction's folder, and what the run wrote there (names, and plot-N.gp); 0 if it
 * stays (paper_commit left the earlier files it could not put back there). */
static int remove_tmp(const char *tmp, char (*names)[64], int nfiles)
{
    char p[8192];
    for (int i = 0; i < nfiles; ++i) {
        snprintf(p, sizeof p, "%s/%s", tmp, names[i]);
        unlink(p);
    }
    for (int i = 0; i < PLOT_MAXP; ++i) {
        snprintf(p, sizeof p, "%s/plot-%d.gp", tmp, i);
        unlink(p);
    }
    return rmdir(tmp) == 0;
}

/* Under the lock: what a run killed in its output phase left in dir, its temporary folder .tmp-*
 * (remove_tmp's files, and the earlier files paper_commit keeps there as .old-NAME, which are put
 * back: the run was killed before its last rename or in its undo). Its checkpoint was still
 * complete (it is removed after the commit), so this run writes the whole output again. */
static void dir_clean(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    char left[16][64];
    int n = 0;
    for (struct dirent *en; n < 16 && (en = readdir(d));)
        if (strncmp(en->d_name, ".tmp-", 5) == 0 && strlen(en->d_name) < sizeof left[0])
            memcpy(left[n++], en->d_name, strlen(en->d_name) + 1);
    closedir(d);
    char names[NOUTPUTS][64];
    const int nall = every_output(NULL, names);
    for (int i = 0; i < n; ++i) {
        char tmp[4096 + 72], from[4096 + 160], to[4096 + 72];
        snprintf(tmp, sizeof tmp, "%s/%s", dir, left[i]);
        for (int j = 0; j < nall; ++j) {
            paper_old_path(from, sizeof from, tmp, names[j]);
            if (snprintf(to, sizeof to, "%s/%s", dir, names[j]) >= (int)sizeof to) continue;
            struct stat a, b; /* a second link of DIR's file (the commit was killed before its rename) */
            if (lstat(from, &a) != 0) continue;
            if (lstat(to, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) unlink(from);
            else if (rename(from, to) != 0) fprintf(stderr, "sok3 ensemble: %s: cannot put it back: %s\n", to, strerror(errno));
        }
        if (!remove_tmp(tmp, names, nall)) fprintf(stderr, "sok3 ensemble: %s: a killed run's folder, left as it was\n", tmp);
    }
}

/* The run's files, written into tmp (a folder in dir), replace the output of an earlier run in dir:
 * paper_commit's all or none, then the earlier run's files that this run does not write (other
 * quantities or options) removed, so dir never mixes two runs. tmp is removed (unless the commit
 * could not put the earlier files back: they are there). paper_commit's PAPER_COMMIT_*, after a
 * message when it failed. */
static int output_transaction(const char *dir, const char *tmp, char (*names)[64], int nfiles)
{
    const int rc = paper_commit("sok3 ensemble", tmp, dir, (const char(*)[64])names, nfiles, rename, link);
    if (rc == PAPER_COMMIT_OK) {
        char all[NOUTPUTS][64], p[8192];
        const int nall = every_output(NULL, all);
        for (int i = 0; i < nall; ++i) {
            int mine = 0;
            for (int j = 0; j < nfiles; ++j) mine |= strcmp(names[j], all[i]) == 0;
            struct stat st;
            snprintf(p, sizeof p, "%s/%s", dir, all[i]);
            if (!mine && lstat(p, &st) == 0 && !S_ISDIR(st.st_mode)) unlink(p);
        }
    }
    if (!remove_tmp(tmp, names, nfiles) && rc == PAPER_COMMIT_BROKEN)
        fprintf(stderr, "sok3 ensemble: %s: the earlier files not put back are in %s (as .old-NAME)\n", dir, tmp);
    return rc;
}

/* mkdir -p dir (paper_make_dirs, the folders it made into made[0 .. *nmade - 1]). 0 after a
 * message, the folders it made removed again. */
static int make_dirs(const char *dir, size_t *made, int *nmade)
{
    if (paper_make_dirs(dir, made, nmade)) return 1;
    fprintf(stderr, "sok3 ensemble: %s: cannot create: %s\n", dir, strerror(errno));
    paper_remove_made_dirs(dir, made, *nmade);
    *nmade = 0;
    return 0;
}

/* Write size bytes to path through path.tmp and a rename, so that a kill leaves the old file or
 * the new one, never a part. */
static int write_atomic(const char *path, const void *data, size_t size)
{
    char tmp[8192 + 8];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "wb");
    if (!f) return 0;
    const int ok = fwrite(data, 1, size, f) == size;
    if (fclose(f) != 0 || !ok || rename(tmp, path) != 0) {
        unlink(tmp);
        return 0;
    }
    return 1;
}

/* The next line of *p that is not a comment or blank (the resolved format's: '#' lines and blank
 * lines say nothing of the ensemble), its length in *n; NULL after the last. */
static const char *content_line(const char **p, size_t *n)
{
    while (**p) {
        const char *line = *p;
        *n = strcspn(line, "\n");
        *p = line + *n + (line[*n] == '\n');
        if (*n && line[0] != '#') return line;
    }
    return NULL;
}

/* Whether two resolved texts are of one ensemble: the same KEY = VALUE lines in the same order.
 * Not their comments: the first line names the file sok3gen read ("written by sok3gen --resolve
 * slow.toml"), and a copy of the file under another name, or the resolved text itself, is the
 * same ensemble. */
static int same_ensemble(const char *a, const char *b)
{
    for (;;) {
        size_t na = 0, nb = 0;
        const char *la = content_line(&a, &na), *lb = content_line(&b, &nb);
        if (!la || !lb) return !la && !lb;
        if (na != nb || memcmp(la, lb, na) != 0) return 0;
    }
}

/* The checkpoint folder cp for the resolved ensemble text: created with it (*created), or, when it
 * exists, checked to be of the same ensemble (same_ensemble). 0, or the exit status after a message
 * (then nothing is left of what it made). */
static int checkpoint_open(const char *cp, const char *text, int *created)
{
    char path[8192];
    snprintf(path, sizeof path, "%s/ensemble.resolved", cp);
    *created = mkdir(cp, 0777) == 0;
    if (!*created) {
        if (errno != EEXIST) {
            fprintf(stderr, "sok3 ensemble: %s: cannot create: %s\n", cp, strerror(errno));
            return 1;
        }
        FILE *f = fopen(path, "rb");
        static char old[1 << 20];
        size_t n = f ? fread(old, 1, sizeof old - 1, f) : 0;
        if (f) fclose(f);
        old[n] = '\0';
        if (f && same_ensemble(old, text)) return 0; /* resume */
        if (f || n) {
            fprintf(stderr, "sok3 ensemble: %s: a checkpoint of another ensemble (or of another version of this one): "
                            "remove it, or write into another --out DIR\n", cp);
            return 2;
        }
    }
    if (!write_atomic(path, text, strlen(text))) {
        fprintf(stderr, "sok3 ensemble: %s: cannot write: %s\n", path, strerror(errno));
        if (*created) rmdir(cp), *created = 0;
        return 1;
    }
    return 0;
}

/* A chunk file: CHUNK_MAGIC, its index, samples, outputs, quantities and the hash of the rest, then
 * the statuses and the values in the machine's binary form and their order in memory (geom_at;
 * "sok3 chunk 1" had them sample by sample; "sok3 chunk 2" had no hash, and no WHY_DH0 and WHY_DK0:
 * its step failures' codes were 2 less, and its samples of H(0) = 0 or K(0) = 0 succeeded, with NaN
 * drifts), so a checkpoint resumes on the machine (and the version of sok3) that wrote it. */
#define CHUNK_MAGIC "sok3 chunk 3"

typedef struct chunk_head {
    char magic[16];
    long long index, n, nout, nq;
    uint64_t hash; /* chunk_hash of the statuses and values: what the header's checks cannot see */
} chunk_head;

/* A chunk's hash: its n statuses, then its nv values (the statuses' hash the values' seed). */
static uint64_t chunk_hash(const int *st, long long n, const double *v, size_t nv)
{
    return ensemble_xxh64(v, nv * sizeof *v, ensemble_xxh64(st, (size_t)n * sizeof *st, 0));
}

static void chunk_path(char *path, size_t size, const char *cp, long long c)
{
    snprintf(path, size, "%s/chunk-%08lld.bin", cp, c);
}

/* Chunk c's statuses into st and its values into v (NULL: left on disk, the file's size checked;
 * the hash was checked by rank 0, which reads every chunk whole). 1 read; 0 no such chunk;
 * CHUNK_AGAIN a damaged chunk (its hash, size or header not this run's chunk c's: a disk's fault
 * or an edit), to be computed again, the run being deterministic (after a message); -2 a chunk of
 * another version of sok3 or another --chunk, which the user must settle (after a message: exit
 * status 2); -1 a chunk that changed since rank 0 read it (v NULL, or a worker's read; after a
 * message). */
enum { CHUNK_AGAIN = 2 };
static int chunk_read(const char *cp, long long c, long long n, long nout, int nq, int *st, double *v)
{
    char path[8192];
    chunk_path(path, sizeof path, cp, c);
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    chunk_head h, want;
    memset(&want, 0, sizeof want);
    snprintf(want.magic, sizeof want.magic, CHUNK_MAGIC);
    want.index = c, want.n = n, want.nout = nout, want.nq = nq;
    const size_t nv = (size_t)n * (size_t)nout * (size_t)nq, bytes = sizeof h + (size_t)n * sizeof *st + nv * sizeof *v;
    struct stat sb;
    memset(&h, 0, sizeof h);
    const int head = fread(&h, sizeof h, 1, f) == 1, sized = fstat(fileno(f), &sb) == 0 && (size_t)sb.st_size == bytes;
    want.hash = h.hash;
    const int same = head && memcmp(&h, &want, sizeof h) == 0;
    const int got = same && sized && fread(st, sizeof *st, (size_t)n, f) == (size_t)n && (!v || fread(v, sizeof *v, nv, f) == nv);
    fclose(f);
    if (got && (!v || chunk_hash(st, n, v, nv) == h.hash)) return 1;
    /* another version's chunk (an older layout of the values) is not damaged: say which */
    const int other = head && memcmp(h.magic, want.magic, sizeof h.magic) != 0 && memcmp(h.magic, "sok3 chunk ", 11) == 0 &&
                      memchr(h.magic, 0, sizeof h.magic);
    /* a chunk of another --chunk: say which */
    const int resized = head && !other && memcmp(h.magic, want.magic, sizeof h.magic) == 0 && h.index == c &&
                        h.nout == nout && h.nq == nq && h.n != n;
    if (other) {
        fprintf(stderr,
                "sok3 ensemble: %s: a checkpoint chunk of another version of sok3 (\"%s\", this one writes \"%s\"): "
                "remove the checkpoint folder to start again\n",
                path, h.magic, CHUNK_MAGIC);
        return -2;
    }
    if (resized) {
        fprintf(stderr, "sok3 ensemble: %s: a checkpoint chunk of %lld samples, where this run's chunks have %lld: "
                        "the --chunk of the interrupted run resumes it\n", path, (long long)h.n, n);
        return -2;
    }
    if (!v || par_rank() != 0) { /* (a worker reads only chunks rank 0 found whole) */
        fprintf(stderr, "sok3 ensemble: %s: the checkpoint chunk is not as rank 0 read it\n", path);
        return -1;
    }
    fprintf(stderr, "sok3 ensemble: %s: a damaged checkpoint chunk (%s): it is computed again\n", path,
            !sized ? "its size is not this chunk's" : !same ? "its header is not this chunk's"
            : !got ? "it cannot be read whole" : "its statuses and values do not match their hash");
    return CHUNK_AGAIN;
}

/* Columns o0 .. o0 + ncols - 1 of chunk c (n samples) from its checkpoint file into to, in one read
 * (a chunk's columns follow each other: geom_at): 1, or 0 after a message. */
static int chunk_values(const char *cp, long long c, long long n, size_t o0, size_t ncols, double *to)
{
    char path[8192];
    chunk_path(path, sizeof path, cp, c);
    const int fd = open(path, O_RDONLY);
    const size_t want = ncols * (size_t)n * sizeof *to;
    const off_t at = (off_t)(sizeof(chunk_head) + (size_t)n * sizeof(int) + o0 * (size_t)n * sizeof *to);
    size_t got = 0;
    while (fd >= 0 && got < want) {
        const ssize_t r = pread(fd, (char *)to + got, want - got, at + (off_t)got);
        if (r <= 0) break;
        got += (size_t)r;
    }
    if (fd >= 0) close(fd);
    if (got < want) fprintf(stderr, "sok3 ensemble: %s: cannot read the values kept there: %s\n", path, got ? "short file" : strerror(errno));
    return got == want;
}

static int chunk_write(const char *cp, long long c, long long n, long nout, int nq, const int *st, const double *v)
{
    char path[8192], tmp[8192 + 8];
    chunk_path(path, sizeof path, cp, c);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    chunk_head h;
    memset(&h, 0, sizeof h);
    snprintf(h.magic, sizeof h.magic, CHUNK_MAGIC);
    h.index = c, h.n = n, h.nout = nout, h.nq = nq;
    const size_t nv = (size_t)n * (size_t)nout * (size_t)nq;
    h.hash = chunk_hash(st, n, v, nv);
    /* the parts straight from the arrays (no copy), through path.tmp and a rename (write_atomic) */
    FILE *f = fopen(tmp, "wb");
    int ok = f && fwrite(&h, sizeof h, 1, f) == 1 && fwrite(st, sizeof *st, (size_t)n, f) == (size_t)n &&
             fwrite(v, sizeof *v, nv, f) == nv;
    if (f && fclose(f) != 0) ok = 0;
    if (!ok || rename(tmp, path) != 0) {
        unlink(tmp);
        fprintf(stderr, "sok3 ensemble: %s: cannot write: %s\n", path, strerror(errno));
        return 0;
    }
    return 1;
}

static void checkpoint_remove(const char *cp, long long nchunks)
{
    char path[8192];
    for (long long c = 0; c < nchunks; ++c) {
        chunk_path(path, sizeof path, cp, c);
        unlink(path);
    }
    snprintf(path, sizeof path, "%s/ensemble.resolved", cp);
    unlink(path);
    rmdir(cp);
}

/* A chunk computed before, to be kept in the checkpoint (chunk_write's arguments) while the next one
 * computes; ok: what chunk_write returned. */
typedef struct chunk_job {
    const char *cp;
    long long c, n;
    long nout;
    int nq, ok;
    const int *st;
    const double *v;
} chunk_job;

/* The samples a thread computes at a time: STAGE_GROUPS lane groups. Their values, computed into
 * stage sample by sample (sample j's value at offset o at stage[j stride + o]), go into the chunk's
 * columns (ld samples: geom_at) by group_store: a run of STAGE_GROUPS cache lines of each column
 * written at once, the runs one after another, instead of a sample's output row stored into nq
 * lines ld apart (a power of two of bytes: one cache set) between the computations (perf at 10^6
 * samples: group_store 1.45 CPU-s with one group a stage). */
enum { STAGE_GROUPS = 8, STAGE_SAMPLES = STAGE_GROUPS * SOK3_BATCH_LANES };
static void group_store(const double *stage, size_t stride, int n, double *vals, size_t ld)
{
    for (size_t o = 0; o < stride; ++o)
        for (int j = 0; j < n; ++j) vals[o * ld + (size_t)j] = stage[(size_t)j * stride + o];
}

/* The per-chunk compute: samples k0 .. k0 + n - 1 into st[0 .. n-1] and v (column by column: geom_at). The
 * one place the samples are integrated (the MPI ranks and the checkpoint logic around it). One
 * thread first writes job's chunk (unless NULL) and then joins the others on the groups: the
 * checkpoint's write overlaps the integration. */
static void compute_chunk(const ensemble *e, long long k0, long long n, int *st, double *v, chunk_job *job)
{
    const size_t stride = (size_t)(e->steps / e->every + 1) * (size_t)e->nq;
#ifdef _OPENMP
#pragma omp parallel
#endif
    {
#ifdef _OPENMP
#pragma omp single nowait
#endif
        if (job) job->ok = chunk_write(job->cp, job->c, job->n, job->nout, job->nq, job->st, job->v);
        /* a thread's stage (group_store; without the memory, the groups straight into v) */
        double *stage = malloc(stride * STAGE_SAMPLES * sizeof *stage);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
        for (long long k1 = 0; k1 < n; k1 += STAGE_SAMPLES) {
            const int ms = n - k1 < STAGE_SAMPLES ? (int)(n - k1) : STAGE_SAMPLES;
            for (int k = 0; k < ms; k += SOK3_BATCH_LANES) { /* a group of samples per lane batch */
                const int m = ms - k < SOK3_BATCH_LANES ? ms - k : SOK3_BATCH_LANES;
                if (stage) run_group(e, (uint64_t)(k0 + k1 + k), m, st + k1 + k, stage + (size_t)k * stride, stride, 1);
                else run_group(e, (uint64_t)(k0 + k1 + k), m, st + k1 + k, v + k1 + k, 1, (size_t)n);
            }
            if (stage) group_store(stage, stride, ms, v + k1, (size_t)n);
        }
        free(stage);
    }
}

/* A rank's arrays of the run (ensemble_run): every sample's statuses (rank 0; mystatus is the same
 * array there, a worker's own chunks' otherwise), the values, rank 0's final values, and where each
 * chunk's statuses and values are. */
typedef struct store {
    int *status, *mystatus;
    double *vals, *fin;
    int **cs;
    double **cv;
} store;

static void store_free(const store *s)
{
    if (s->mystatus != s->status) free(s->mystatus);
    free(s->status), free(s->vals), free(s->fin), free(s->cs), free(s->cv);
}

static const char ensemble_usage[] =
    "usage: sok3 ensemble FILE [--out DIR] [--threads N] [--chunk N] [--memory SIZE]\n"
    "Draws the samples of the ensemble file FILE (docs/scene-format.md, \"The ensemble file\"; read by\n"
    "sok3gen --resolve, or a resolved ensemble it wrote), integrates each on the parametric model with\n"
    "the ensemble's stepper and attitude method, and writes into DIR (default out/ensemble/NAME/):\n"
    "  statistics.csv  per output time and quantity: n, mean, sd, min, the percentiles, max\n"
    "  failures.csv    the samples left out, counted by reason\n"
    "  final.csv       the quantities at the final time of every sample that succeeded (not with\n"
    "                  output.final = false);\n"
    "  hist.csv        their histograms\n"
    "  fig_Q.png       per quantity: the percentile band, median and mean over time, and the histogram\n"
    "                  at the final time (gnuplot's pngcairo terminal; plot.gp is its script)\n"
    "  samples.csv, states.csv   every sample's parameters and states (output.samples = true)\n"
    "The files are written into DIR/.tmp-XXXXXX and moved into DIR together at the end, replacing an\n"
    "earlier run's (all or none; one run into DIR at a time: DIR/.lock). The samples run in chunks;\n"
    "each chunk done is kept in DIR/.checkpoint, so that the same command after an interruption (SIGINT,\n"
    "SIGTERM: it stops after the chunk it is in, or before the next file it writes; or a kill) resumes\n"
    "the run with the same result.\n"
    "A progress line goes to stderr when it is a terminal.\n"
    "  --out DIR     output directory (created if missing)\n"
    "  --chunk N     samples per checkpoint chunk (default 4096; the results do not depend on it)\n"
    "  --threads N   at most N threads (OpenMP; default: as many as OpenMP gives). The results do not\n"
    "                depend on N.\n"
    "  --memory SIZE the memory a process may use (bytes, or with K, M, G or T; default 3/4 of the\n"
    "                machine's). A run whose values do not fit keeps them in DIR/.checkpoint on disk\n"
    "                and reads them back for the statistics (the same results; not with output.samples).\n"
    "Exit status: 0 success (failed samples are counted, not an error), 2 bad input, 1 a failure\n"
    "(no gnuplot, output that cannot be written).\n";

static int ensemble_run(int argc, char **argv)
{
    if (par_rank() != 0) { /* every rank reads the same file: one rank reports */
        int null = open("/dev/null", O_WRONLY);
        if (null >= 0) dup2(null, 2), close(null);
    }
    const char *file = NULL, *out = NULL;
    long threads = 0;
    long long chunk = 4096;
    double memory = 0; /* --memory: the bytes a process may use (0: 3/4 of the machine's) */
    for (int i = 2; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0) {
            fputs(ensemble_usage, stdout);
            return 0;
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            out = argv[++i];
        } else if (strcmp(argv[i], "--threads") == 0 && i + 1 < argc) {
            char *end;
            threads = strtol(argv[++i], &end, 10);
            if (*end || end == argv[i] || threads < 1 || threads > 4096) {
                fprintf(stderr, "sok3 ensemble: --threads %s: expected an integer in 1 .. 4096\n", argv[i]);
                return 2;
            }
        } else if (strcmp(argv[i], "--memory") == 0 && i + 1 < argc) {
            char *end;
            memory = strtod(argv[++i], &end);
            const char *const units = "KMGT", *u = *end && end != argv[i] ? strchr(units, *end) : NULL;
            if (u) memory = ldexp(memory, 10 * (int)(u - units + 1)), ++end; /* K = 2^10 .. T = 2^40 */
            const char *why = *end || end == argv[i] || !isfinite(memory)
                                  ? "expected a number of bytes, with an optional suffix K, M, G or T (powers of 1024)"
                              : !(memory >= 1048576.0) ? "less than 1M, the least a run is given"
                              : !(memory < 1e18)       ? "more than 10^18 bytes"
                                                       : NULL;
            if (why) {
                fprintf(stderr, "sok3 ensemble: --memory %s: %s\n", sok3_cli_shown(argv[i]), why);
                return 2;
            }
        } else if (strcmp(argv[i], "--chunk") == 0 && i + 1 < argc) {
            char *end;
            chunk = strtoll(argv[++i], &end, 10);
            if (*end || end == argv[i] || chunk < 1 || chunk > 1000000) {
                fprintf(stderr, "sok3 ensemble: --chunk %s: expected an integer in 1 .. 1000000\n", argv[i]);
                return 2;
            }
        } else if (argv[i][0] == '-' || file) {
            fprintf(stderr, "sok3 ensemble: %s: unexpected argument (see sok3 ensemble --help)\n", argv[i]);
            return 2;
        } else {
            file = argv[i];
        }
    }
    if (!file) {
        fprintf(stderr, "sok3 ensemble: expected an ensemble FILE (see sok3 ensemble --help)\n");
        return 2;
    }
    static char text[1 << 20], resolved[1 << 20];
    int rc = sok3_cli_resolved_text("sok3 ensemble", file, "an ensemble file", text, sizeof text);
    if (rc) return rc;
    memcpy(resolved, text, strlen(text) + 1); /* the checkpoint's identity (parsing cuts text up) */
    static ensemble e;
    char message[1024];
    if (ensemble_parse(text, file, &e, message, sizeof message)) {
        fprintf(stderr, "%s\n", sok3_cli_shown(message)); /* (a key or path of the user's) */
        return 2;
    }
    const long nout = (long)(e.steps / e.every) + 1;
    char dir[4096], tmp[4096 + 16];
    if (out && strlen(out) > sizeof dir - 64) { /* room for its .checkpoint's and .tmp-'s names */
        fprintf(stderr, "sok3 ensemble: --out: a path of %zu bytes, longer than %zu\n", strlen(out), sizeof dir - 64);
        return 2;
    }
    snprintf(dir, sizeof dir, "%s", out ? out : "out/ensemble");
    if (!out) snprintf(dir + strlen(dir), sizeof dir - strlen(dir), "/%s", e.name);
    /* each rank keeps the values of its own chunks (c mod size == rank); rank 0 also every sample's
     * status and final values (the per-sample files), and with output.samples every value */
    const int rank = par_rank(), size = par_size();
    const long long nchunks = (e.samples + chunk - 1) / chunk;
    const size_t stride = (size_t)nout * (size_t)e.nq, nq = (size_t)e.nq;
    long long own = 0; /* the samples of this rank's chunks */
    for (long long c = rank; c < nchunks; c += size) own += e.samples - c * chunk < chunk ? e.samples - c * chunk : chunk;
    int global = rank == 0 && (size == 1 || e.write_samples); /* rank 0 keeps every value (not with them on disk) */
    const int per_sample = e.write_samples || e.write_final; /* rank 0 keeps every status (the per-sample files) */
    if (size > 1 && (double)(chunk < e.samples ? chunk : e.samples) * (double)stride > 2147483647.0) {
        if (rank == 0)
            fprintf(stderr, "sok3 ensemble: --chunk %lld: a chunk of %lld values is more than one MPI message holds (2^31 - 1): "
                            "a smaller --chunk\n", chunk, chunk * (long long)stride);
        return 2;
    }
#ifdef _OPENMP
    if (threads) omp_set_num_threads((int)threads);
    const int nthreads = omp_get_max_threads();
#else
    const int nthreads = 1;
#endif
    /* a rank's memory: its values (samples x outputs x quantities doubles: rank 0 every sample's with
     * output.samples or without MPI), per thread a stage's values (group_store), the statistics'
     * group of columns (values and keys) and histograms; rank 0 every sample's status and final
     * values, and samples.h5 a copy of the values; at most 3/4 of the machine's memory (or
     * --memory). Beyond it, without output.samples, the values stay on disk (in the checkpoint,
     * DISK_RING chunks in memory) and the statistics read them from there. */
    int setup = 0, disk = 0;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    const double limit = memory ? memory : pages > 0 && page > 0 ? 0.75 * (double)pages * (double)page : 2147483648.0;
    {
        const double n = (double)e.samples, mine = global ? n : (double)own;
        const double v = mine * (double)stride * sizeof(double);
        const double stats = stat_group_size(own, stride, nthreads, e.np, limit) * stat_column_bytes(own, e.np);
        const double stage = (double)STAGE_SAMPLES * (double)stride * sizeof(double);
        const double root = rank == 0 && per_sample ? n * (sizeof(int) + (e.write_final ? (double)nq * sizeof(double) : 0)) : 0;
        const double one = (double)(chunk < e.samples ? chunk : e.samples) * (double)stride * sizeof(double);
        const double rest = (rank || !per_sample ? (double)own * sizeof(int) : 0) + root + stats + nthreads * stage;
        const double need_memory = v + rest + (rank == 0 && e.write_samples && e.hdf5 ? v + n * 13 * sizeof(double) : 0);
        const double need_disk = rest + DISK_RING * one + stat_group_size(own, stride, nthreads, e.np, limit) * one / (double)stride;
        disk = need_memory > limit && !e.write_samples && need_disk <= limit;
        if (disk) global = 0;
        if (need_memory > limit && !disk) {
            char why[128];
            snprintf(why, sizeof why, " (with the values on disk still %.3g GB)", need_disk / 1e9);
            fprintf(stderr, "%s: samples: %s keeps %.3g GB of values (samples x outputs x quantities; %.3g GB in "
                            "all), more than %s (%.3g GB)%s: fewer samples, outputs (run.every) or quantities%s\n",
                    file, size > 1 ? "a rank" : "the run", v / 1e9, need_memory / 1e9,
                    memory ? "--memory" : "3/4 of this machine's memory", limit / 1e9,
                    e.write_samples ? " with output.samples (without it the values can stay on disk)" : why,
                    size > 1 || e.write_samples ? "" : ", or more machines (mpirun: each rank keeps its own chunks)");
            setup = 2;
        }
    }
    int *status = NULL, *mystatus = NULL;
    double *vals = NULL, *fin = NULL;
    int **cs = NULL;
    double **cv = NULL;
    if (!setup) {
        status = rank == 0 && per_sample ? malloc((size_t)e.samples * sizeof *status) : NULL;
        mystatus = status ? status : malloc((size_t)own * sizeof *mystatus + 1);
        const long long one = chunk < e.samples ? chunk : e.samples;
        vals = ensemble_alloc((size_t)(disk ? DISK_RING * one : global ? e.samples : own) * stride * sizeof *vals + 1);
        fin = rank == 0 && e.write_final ? ensemble_alloc((size_t)e.samples * nq * sizeof *fin) : NULL;
        cs = calloc((size_t)nchunks, sizeof *cs);
        cv = calloc((size_t)nchunks, sizeof *cv);
        if (!mystatus || !vals || (rank == 0 && per_sample && (!status || (e.write_final && !fin))) || !cs || !cv) {
            fprintf(stderr, "sok3 ensemble: out of memory for %lld samples\n", e.samples);
            setup = 1;
        }
    }
    /* where this rank's chunks are: rank 0's statuses in place; values in place when it keeps every
     * value, else (and a worker's) one after another */
    for (long long c = rank, k = 0; !setup && c < nchunks; c += size) {
        const long long k0 = c * chunk, at = global ? k0 : k;
        cs[c] = status ? status + k0 : mystatus + k;
        cv[c] = disk ? NULL : vals + (size_t)at * stride; /* (on disk: a ring slot while it is computed) */
        k += e.samples - k0 < chunk ? e.samples - k0 : chunk;
    }
    /* rank 0 owns the folder, the checkpoint (every rank writes its own chunks there: on a shared file
     * system for more than one machine) and the output */
    static size_t made[PAPER_MAXDEPTH]; /* the folders of DIR this run made (removed if it writes nothing) */
    int nmade = 0, cp_made = 0; /* cp_made: the checkpoint folder made by this run */
    char cp[4096 + 32];
    snprintf(cp, sizeof cp, "%s/.checkpoint", dir);
    par_max(&setup, 1); /* a rank without its memory: none starts */
    if (rank == 0 && !setup) {
        char *check[] = {(char *)"gnuplot", (char *)"-e", (char *)"set terminal pngcairo", NULL};
        if (paper_run_program(NULL, check, 1) != 0) {
            fprintf(stderr, "sok3 ensemble: gnuplot with the pngcairo terminal is required to draw the figures (not "
                            "found on PATH, or it lacks pngcairo); nothing was written\n");
            setup = 1;
        } else {
            setup = !make_dirs(dir, made, &nmade) ? 1 : !dir_lock(dir) ? 1 : checkpoint_open(cp, resolved, &cp_made);
            if (!setup) dir_clean(dir);
            if (setup) dir_unlock();
            if (setup) paper_remove_made_dirs(dir, made, nmade);
        }
    }
    par_bcast(&setup, 1);
    if (setup) {
        store_free(&(store){status, mystatus, vals, fin, cs, cv});
        return setup;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const par_geom g = {e.samples, chunk, stride}, gf = {e.samples, chunk, nq}; /* gf: the final values' */
    /* the chunks done before: rank 0 reads every one (statuses and final values; every value when it
     * keeps them, and its own chunks' into place), known then to every rank, which reads its own */
    int *done = calloc((size_t)nchunks, sizeof *done);
    const long long one_n = chunk < e.samples ? chunk : e.samples;
    double *one = rank == 0 && !global ? malloc((size_t)one_n * stride * sizeof *one) : NULL;
    int *onest = rank == 0 && !status ? malloc((size_t)one_n * sizeof *onest) : NULL;
    int bad = !done || (rank == 0 && ((!global && !one) || (!status && !onest)));
    for (long long c = 0; rank == 0 && !bad && c < nchunks; ++c) {
        const long long k0 = c * chunk, n = geom_n(&g, c);
        double *to = global ? vals + (size_t)k0 * stride : cv[c] ? cv[c] : one;
        const int got = chunk_read(cp, c, n, nout, e.nq, status ? status + k0 : cs[c] ? cs[c] : onest, to);
        if (got < 0) bad = -got; /* (2: a chunk of another version or --chunk) */
        else if ((done[c] = got == 1) && fin) /* (CHUNK_AGAIN: computed below, as a chunk not done) */
            memcpy(fin + (size_t)k0 * nq, to + (stride - nq) * (size_t)n, (size_t)n * nq * sizeof *fin);
    }
    free(one), free(onest);
    par_bcast(&bad, 1);
    for (long long c = 0; !bad && c < nchunks; c += 1 << 20) {
        const long long m = nchunks - c < (1 << 20) ? nchunks - c : 1 << 20;
        par_bcast(done + c, (int)m);
    }
    for (long long c = rank; rank && !bad && c < nchunks; c += size)
        if (done[c] && chunk_read(cp, c, geom_n(&g, c), nout, e.nq, cs[c], cv[c]) != 1) bad = 1;
    const int bad0 = bad;
    par_max(&bad, 1);
    if (bad && !bad0 && rank == 0)
        fprintf(stderr, "sok3 ensemble: %s: another MPI rank could not read its checkpoint chunks there\n", cp);
    if (bad) { /* 2: the checkpoint is another run's to settle (as bad input); 1: it failed */
        free(done), store_free(&(store){status, mystatus, vals, fin, cs, cv});
        return bad;
    }
    long long resumed = 0, computed = 0;
    for (long long c = 0; c < nchunks; ++c) resumed += done[c];
    /* the checkpoint's room: the chunks still to come (every rank's, on one file system) */
    if (rank == 0) {
        struct statvfs fs;
        double left = 0;
        for (long long c = 0; c < nchunks; ++c)
            if (!done[c]) left += (double)geom_n(&g, c) * ((double)stride * sizeof(double) + sizeof(int)) + sizeof(chunk_head);
        if (statvfs(cp, &fs) == 0 && left > (double)fs.f_bavail * (double)fs.f_frsize) {
            fprintf(stderr, "sok3 ensemble: %s: the checkpoint needs %.3g GB for the chunks still to run%s, and %.3g GB are "
                            "free there: fewer samples, outputs (run.every) or quantities, or another --out\n",
                    cp, left / 1e9, disk ? " (the values are kept there)" : "", (double)fs.f_bavail * (double)fs.f_frsize / 1e9);
            bad = 2;
            if (cp_made) { /* nothing written: the checkpoint just made (and DIR if made) removed again */
                checkpoint_remove(cp, 0);
                dir_unlock();
                paper_remove_made_dirs(dir, made, nmade);
            }
        }
    }
    par_max(&bad, 1);
    if (bad) {
        free(done), store_free(&(store){status, mystatus, vals, fin, cs, cv});
        return bad;
    }
    const int progress = rank == 0 && isatty(2);
    int ok = 1, stop = 0;
    /* a rank's own chunks in order, each kept in the checkpoint while the next one computes; a
     * worker sends rank 0 per doubles a sample: every value (output.samples), the final ones
     * (final.csv), or none */
    const size_t per = e.write_samples ? stride : e.write_final ? nq : 0;
    par_root pr;
    par_worker pw;
    if (rank == 0) par_root_begin(&pr);
    else par_worker_begin(&pw);
    long long c = rank, pend = -1; /* pend: a chunk computed, kept while the next one computes */
    long long ring = 0;            /* the own chunks computed (on disk: the ring slot of the next) */
    while (c < nchunks && done[c]) c += size;
    for (long long cq = -1;;) {
        /* (a worker told by rank 0 to stop: after the chunk it is in) */
#define MORE (c < nchunks && ok && !stop && !(rank && par_worker_stopped(&pw)))
        const int mine = MORE;
        if (mine) {
            const long long k0 = c * chunk, n = geom_n(&g, c);
            if (disk) cv[c] = vals + (size_t)(ring++ % DISK_RING) * (size_t)(chunk < e.samples ? chunk : e.samples) * stride;
            chunk_job job = {cp, pend, pend >= 0 ? geom_n(&g, pend) : 0, nout, e.nq, 1, pend >= 0 ? cs[pend] : NULL,
                             pend >= 0 ? cv[pend] : NULL};
            compute_chunk(&e, k0, n, cs[c], cv[c], pend >= 0 ? &job : NULL);
            if (!job.ok) ok = 0;
            if (disk && pend >= 0) cv[pend] = NULL; /* kept on disk now */
            const double *tail = cv[c] + (stride - nq) * (size_t)n; /* the final values: the last nq columns */
            if (rank == 0 && fin) memcpy(fin + (size_t)k0 * nq, tail, (size_t)n * nq * sizeof *fin);
            else if (rank) par_worker_send(&pw, &g, c, per_sample ? cs[c] : NULL, e.write_samples ? cv[c] : tail, (size_t)n * per);
            pend = c;
            ++computed;
            do c += size;
            while (c < nchunks && done[c]);
        }
        if (!stop && stop_signal) stop = stop_signal;
        if (pend >= 0 && !MORE) { /* no chunk of its own to overlap it with */
            if (ok && !chunk_write(cp, pend, geom_n(&g, pend), nout, e.nq, cs[pend], cv[pend])) ok = 0;
            if (disk) cv[pend] = NULL;
            pend = -1;
        }
        if (rank) {
            if (!mine) break;
            continue;
        }
        /* rank 0: what the workers have sent (all of it between own chunks; without them, the next one as it comes) */
        while ((cq = par_root_poll(&pr, &g, status, e.write_samples ? vals : fin, per, !mine)) >= 0) {
            if (e.write_samples && fin) {
                const long long k0 = cq * chunk, n = geom_n(&g, cq);
                memcpy(fin + (size_t)k0 * nq, vals + (size_t)k0 * stride + (stride - nq) * (size_t)n, (size_t)n * nq * sizeof *fin);
            }
            ++computed;
            if (!mine) break;
        }
        if (!stop && par_root_signal(&pr)) stop = par_root_signal(&pr);
        if (par_root_failed(&pr)) ok = 0;
        if (!ok || stop) par_root_stop(&pr); /* the workers stop after their chunk */
        if (progress) {
            clock_gettime(CLOCK_MONOTONIC, &t1);
            const double el = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
            const long long k = (resumed + computed) * chunk < e.samples ? (resumed + computed) * chunk : e.samples;
            const double rate = (double)(computed * chunk) / (el > 0 ? el : 1e-9);
            fprintf(stderr, "\rsok3 ensemble: %lld of %lld samples, %.0f samples/s, ETA %.0f s   ", k, e.samples, rate,
                    rate > 0 ? (double)(e.samples - k) / rate : 0.0);
        }
        if (!mine && cq == -2) break; /* no own chunk left and none to come */
    }
#undef MORE
    if (rank == 0) {
        const int sig = par_root_end(&pr);
        if (!stop && sig) stop = sig;
        if (par_root_failed(&pr)) {
            fprintf(stderr, "sok3 ensemble: %s: another MPI rank could not write its checkpoint chunks there\n", cp);
            ok = 0;
        }
    } else {
        par_worker_end(&pw, stop_signal, !ok);
    }
    int flags[2] = {stop, !ok}; /* rank 0's word: every rank ends alike */
    par_bcast(flags, 2);
    stop = flags[0], ok = !flags[1];
    if (progress) fputc('\n', stderr);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    free(done);
    /* the statistics, by every rank over the chunks it holds */
    const int ncol = 4 + e.np;
    double *st = ok && !stop ? malloc((size_t)e.nq * (size_t)nout * (size_t)ncol * sizeof *st) : NULL;
    int nomem = ok && !stop && !st;
    par_max(&nomem, 1);
    if (nomem) {
        fprintf(stderr, "sok3 ensemble: out of memory for the statistics\n");
        ok = 0;
    }
    long long nok = 0, hist[NQ][HIST_BINS], why[NWHY + 1];
    const held here = {cs, cv, disk ? cp : NULL};
    if (ok && !stop && !(compute_statistics(&e, &g, &here, nout, nthreads, limit, st, &nok) &&
                         count_hist(&e, &g, &here, nout, st, nok, hist)))
        ok = 0;
    if (ok && !stop) count_failures(&e, &g, &here, why);
    if (!ok || stop || rank) {
        free(st), store_free(&(store){status, mystatus, vals, fin, cs, cv});
        if (stop && rank == 0)
            fprintf(stderr, "sok3 ensemble: interrupted (%s) after %lld of %lld chunks; the same command resumes it from %s\n",
                    stop == SIGINT ? "SIGINT" : "SIGTERM", resumed + computed, nchunks, cp);
        return stop ? 128 + stop : ok ? 0 : 1;
    }
    long long failed = 0;
    for (int w = 1; w <= NWHY; ++w) failed += why[w];
    /* the output transaction: a temporary folder in DIR, its files renamed into DIR
     * (output_transaction) */
    snprintf(tmp, sizeof tmp, "%s/.tmp-XXXXXX", dir);
    ok = mkdtemp(tmp) != NULL;
    if (!ok) fprintf(stderr, "sok3 ensemble: %s: cannot create a temporary folder: %s\n", dir, strerror(errno));
    /* the files renamed into DIR: the fixed ones, the figures, and with output.samples the samples */
    char names[NOUTPUTS][64];
    const int nfiles = every_output(&e, names);
    /* the figures draw (gnuplot, as many at once as threads) while final.csv and the samples are written */
    plot_run figs = {0};
    ok = ok && write_statistics(&e, st, nok, nout, tmp) && write_hist(&e, st, nok, nout, hist, tmp) &&
         plot_start(&e, nok, tmp, nthreads, &figs);
    ok = ok && write_failures(why, tmp) && (!e.write_final || write_final(&e, &gf, status, fin, 1, tmp)) &&
         (!e.write_samples || (e.hdf5 ? write_hdf5(&e, &g, status, vals, nout, tmp)
                                      : write_samples(&e, &g, status, vals, nout, tmp)));
    ok = plot_wait(&figs, ok);
    const int sig = stop_signal; /* a signal in the output phase: none of its files */
    int commit = PAPER_COMMIT_UNDONE;
    if (ok && !sig) ok = (commit = output_transaction(dir, tmp, names, nfiles)) == PAPER_COMMIT_OK;
    else remove_tmp(tmp, names, nfiles);
    free(st), store_free(&(store){status, mystatus, vals, fin, cs, cv});
    if (sig) {
        fprintf(stderr, "sok3 ensemble: interrupted (%s) while writing the output: no file written; the checkpoint is "
                        "complete in %s, and the same command writes the files from it\n",
                sig == SIGINT ? "SIGINT" : "SIGTERM", cp);
        return 128 + sig;
    }
    if (!ok) { /* the checkpoint stays: the same command writes the files again */
        fprintf(stderr, "sok3 ensemble: %s: %s; the checkpoint is kept in %s, and the same command writes the files from it\n",
                dir, commit == PAPER_COMMIT_BROKEN ? "failed, and it could not be put back as it was (see above)" : "no file written",
                cp);
        return 1;
    }
    checkpoint_remove(cp, nchunks);
    const double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    fprintf(stderr, "sok3 ensemble: %s: %lld samples (%lld failed) of %lld steps, %s%s%s, in %.3f s on %d thread%s%s "
                    "(%.0f ns per sample-step%s%s) -> %s\n",
            e.name, e.samples, failed, e.steps, e.dyn->name, e.am ? " + " : "", e.am ? e.am->name : "", secs, nthreads * size,
            nthreads * size == 1 ? "" : "s", size > 1 ? " (MPI ranks x threads)" : "",
            secs / (double)e.samples / (double)e.steps * 1e9 * nthreads * size, resumed ? ", some chunks resumed" : "", disk ? ", the values kept on disk" : "", dir);
    return 0;
}

int sok3_ensemble_main(int argc, char **argv)
{
    par_init(&argc, &argv);
    const int rc = ensemble_run(argc, argv);
    dir_unlock();
    par_finish();
    return rc;
}
