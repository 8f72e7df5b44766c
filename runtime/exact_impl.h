/* libsok3 (private): the exact flow of the momentum (sok3/exact.h; docs/MATH.md 2b) and its
 * stepper, included by steppers.c once per type after real_math.h, before steppers_impl.h (whose
 * descriptor table names exact_flow_step_). */

#include "jacobi_impl.h" /* the batch's re-synchronisation: sok3_jacobi_at's pieces */

/* b_i of the system, read off the model's own rhs at Pi = (1, 1, 1): Pi_dot_i = b_i. The
 * generated constants are the exact b_i rounded once (specialised) or the bound slots
 * (parametric), better than b_i formed again from I and eps. */
static void SOK3_F(exact_b_)(const SOK3_SYSTEM *sys, SOK3_R b[3])
{
    const SOK3_R one[3] = {1, 1, 1};
    sys->model->rhs(sys->par, one, b);
}

int SOK3_F(sok3_exact_orbit_init)(SOK3_F(sok3_exact_orbit) *o, const SOK3_SYSTEM *sys, const SOK3_R pi0[3])
{
    if (!o || !sys || !sys->model || !sys->model->rhs || !pi0 || (sys->model->npar && !sys->par)) return SOK3_EINVAL;
    for (int i = 0; i < 3; ++i)
        if (!(pi0[i] - pi0[i] == 0)) return SOK3_ENONFINITE;
    SOK3_F(sok3_exact_orbit) r;
    memset(&r, 0, sizeof r);
    SOK3_F(exact_b_)(sys, r.b);
    const SOK3_R inf = (SOK3_R)INFINITY;
    for (int i = 0; i < 3; ++i) r.pi0[i] = pi0[i];
    r.period = inf;
    r.condition = 1;
    r.t_blowup = r.t_blowup_back = inf;
    int zeros = 0, nzero_pi = 0, npos = 0;
    for (int i = 0; i < 3; ++i) {
        zeros += r.b[i] == 0;
        npos += r.b[i] > 0;
        nzero_pi += pi0[i] == 0;
    }
    if (nzero_pi >= 2) { /* every Pi_i' has a zero factor */
        r.kind = SOK3_ORBIT_EQUILIBRIUM;
        *o = r;
        return SOK3_OK;
    }
    if (zeros > 0) {
        int i = r.b[0] == 0 ? 0 : r.b[1] == 0 ? 1 : 2;
        r.kind = SOK3_ORBIT_DEGENERATE;
        r.o = i;
        r.p = (i + 1) % 3;
        r.q = (i + 2) % 3;
        r.mu = r.b[r.p] * r.b[r.q] * pi0[i] * pi0[i];
        if (r.mu < 0) r.period = 2 * SOK3_K(3.141592653589793238462643383279502884197e+0) / SOK3_SQRT(-r.mu);
        *o = r;
        return SOK3_OK;
    }
    SOK3_R wv[3];
    for (int i = 0; i < 3; ++i) wv[i] = pi0[i] * pi0[i] / SOK3_FABS(r.b[i]);
    const SOK3_R sb = SOK3_SQRT(SOK3_FABS(r.b[0] * r.b[1] * r.b[2]));
    if (npos == 0 || npos == 3) {
        /* W = w_i - w_i(0) obeys W' = 2 sgn(b) Pi1 Pi2 Pi3 = +-2 sqrt(|b1 b2 b3| prod (W + w_i)): it
         * reaches infinity at R_F(w) / sqrt|b| when it grows (DLMF 19.16.1), after first falling to
         * its minimum (a Pi_i through zero) otherwise. */
        const SOK3_R wmin = wv[0] < wv[1] ? (wv[0] < wv[2] ? wv[0] : wv[2]) : (wv[1] < wv[2] ? wv[1] : wv[2]);
        const SOK3_R rf = SOK3_F(sok3_carlson_rf)(wv[0], wv[1], wv[2]);
        const SOK3_R rf0 = SOK3_F(sok3_carlson_rf)(wv[0] - wmin, wv[1] - wmin, wv[2] - wmin);
        const SOK3_R grow = rf / sb, fall = (2 * rf0 - rf) / sb;
        const SOK3_R dir = (npos ? 1 : -1) * pi0[0] * pi0[1] * pi0[2];
        r.kind = SOK3_ORBIT_BLOWUP;
        r.t_blowup = dir < 0 ? fall : grow;
        r.t_blowup_back = dir > 0 ? fall : grow;
        *o = r;
        return SOK3_EBLOWUP;
    }
    /* mixed signs: o the axis whose sign is alone, p the larger of w_p, w_q (the orbit's axis) */
    const int odd = npos == 1 ? (r.b[0] > 0 ? 0 : r.b[1] > 0 ? 1 : 2) : (r.b[0] < 0 ? 0 : r.b[1] < 0 ? 1 : 2);
    const int j = (odd + 1) % 3, k = (odd + 2) % 3;
    r.o = odd;
    r.p = wv[j] >= wv[k] ? j : k;
    r.q = r.p == j ? k : j;
    r.A = wv[r.o] + wv[r.p];
    r.B = wv[r.o] + wv[r.q];
    r.D = wv[r.p] - wv[r.q]; /* the one difference, >= 0 */
    r.m = r.B / r.A;
    r.mc = r.D / r.A;
    r.lambda = sb * SOK3_SQRT(r.A);
    r.delta = SOK3_SQRT(SOK3_FABS(r.b[r.p]) * r.A);
    if (pi0[r.p] < 0) r.delta = -r.delta;
    r.gamma = SOK3_SQRT(SOK3_FABS(r.b[r.q]) * r.B);
    r.alpha = r.b[r.o] * r.delta * r.gamma / r.lambda;
    r.u0 = SOK3_F(sok3_ellipf)(SOK3_ATAN2(pi0[r.o] / r.alpha, pi0[r.q] / r.gamma), r.mc);
    SOK3_F(sok3_jacobi_par_init)(&r.jp, r.mc);
    if (r.D > 0) {
        r.kind = SOK3_ORBIT_ELLIPTIC;
        r.period = 4 * r.jp.k / r.lambda;
        r.condition = r.A / r.D;
    } else {
        r.kind = SOK3_ORBIT_SEPARATRIX;
        r.condition = inf;
    }
    *o = r;
    return SOK3_OK;
}

void SOK3_F(sok3_exact_orbit_at)(const SOK3_F(sok3_exact_orbit) *o, SOK3_R t, SOK3_R pi[3])
{
    switch (o->kind) {
    case SOK3_ORBIT_ELLIPTIC:
    case SOK3_ORBIT_SEPARATRIX: {
        SOK3_R s, c, d;
        SOK3_F(sok3_jacobi_at)(o->lambda * t + o->u0, &o->jp, &s, &c, &d);
        pi[o->o] = o->alpha * s;
        pi[o->q] = o->gamma * c;
        pi[o->p] = o->delta * d;
        return;
    }
    case SOK3_ORBIT_DEGENERATE: {
        SOK3_R c, s;
        if (o->mu < 0) {
            const SOK3_R w = SOK3_SQRT(-o->mu);
            c = SOK3_COS(w * t);
            s = SOK3_SIN(w * t) / w;
        } else if (o->mu > 0) {
            const SOK3_R w = SOK3_SQRT(o->mu);
            c = SOK3_COSH(w * t);
            s = SOK3_SINH(w * t) / w;
        } else {
            c = 1;
            s = t;
        }
        const SOK3_R P = o->pi0[o->o], pp = o->pi0[o->p], pq = o->pi0[o->q];
        pi[o->o] = P;
        pi[o->p] = c * pp + s * o->b[o->p] * P * pq;
        pi[o->q] = c * pq + s * o->b[o->q] * P * pp;
        return;
    }
    default: /* equilibrium (a blow-up orbit is never set up) */
        for (int i = 0; i < 3; ++i) pi[i] = o->pi0[i];
        return;
    }
}

/* ---- the cursor (sok3/exact.h) and the stepper ---- */

/* The lane of point k: (k - 1) mod SOK3_EXACT_CHAINS, so that the points 4i+1 .. 4i+4 fill the
 * lanes in order. */
#define LANE_(k) ((int)(((k) + (SOK3_EXACT_CHAINS - 1)) & (SOK3_EXACT_CHAINS - 1)))

int SOK3_F(sok3_exact_cursor_init)(SOK3_F(sok3_exact_cursor) * c, const SOK3_SYSTEM *sys, const SOK3_R pi0[3],
                                   SOK3_R dt, int resync)
{
    if (!c || resync < 0 || resync > INT_MAX / SOK3_EXACT_CHAINS) return SOK3_EINVAL;
    SOK3_F(sok3_exact_cursor) r;
    memset(&r, 0, sizeof r);
    const int rc = SOK3_F(sok3_exact_orbit_init)(&r.orbit, sys, pi0);
    if (rc) return rc;
    if (!(dt - dt == 0)) return SOK3_ENONFINITE;
    const SOK3_F(sok3_exact_orbit) *orb = &r.orbit;
    r.dt = dt;
    if (orb->kind == SOK3_ORBIT_ELLIPTIC || orb->kind == SOK3_ORBIT_SEPARATRIX) {
        SOK3_F(sok3_jacobi_at)(orb->lambda * dt, &orb->jp, &r.step[0], &r.step[1], &r.step[2]);
        SOK3_F(sok3_jacobi_at)(SOK3_EXACT_CHAINS * (orb->lambda * dt), &orb->jp, &r.stride[0], &r.stride[1], &r.stride[2]);
        /* point 0 from pi0 itself (not from u0): the first point is pi0 exactly; points -1, -2, ...
         * (the other chains' starts) by the addition theorem with -lambda dt (sn odd, cn, dn even) */
        SOK3_R v[3] = {pi0[orb->o] / orb->alpha, pi0[orb->q] / orb->gamma, pi0[orb->p] / orb->delta};
        const SOK3_R back[3] = {-r.step[0], r.step[1], r.step[2]};
        for (int k = 0; k > -SOK3_EXACT_CHAINS; --k) {
            if (k < 0) SOK3_F(exact_add_)(orb, v, back, v);
            for (int i = 0; i < 3; ++i) r.chain[i][LANE_(k)] = v[i];
        }
    }
    memcpy(r.pi, pi0, sizeof r.pi);
    r.resync = resync;
    r.left = SOK3_EXACT_CHAINS * resync;
    *c = r;
    return SOK3_OK;
}

/* Pi from sn, cn, dn on an elliptic or separatrix orbit. */
static inline void SOK3_F(orbit_pi_)(const SOK3_F(sok3_exact_orbit) * orb, const SOK3_R state[3], SOK3_R out[3])
{
    out[orb->o] = orb->alpha * state[0];
    out[orb->q] = orb->gamma * state[1];
    out[orb->p] = orb->delta * state[2];
}

/* How the cursor makes its next point, from the countdown left (sok3_exact_cursor_next): from the
 * point SOK3_EXACT_CHAINS before by the stride (ADVANCE_STRIDE_); evaluated directly, the first
 * point of a re-synchronising block (ADVANCE_DIRECT_, left = SOK3_EXACT_CHAINS: the block starts at
 * a block boundary, where the countdown is a multiple of SOK3_EXACT_CHAINS); or from the point
 * before by the step, the block's other points (ADVANCE_STEP_), as the chains' starts are made by
 * sok3_exact_cursor_init. */
#ifndef EXACT_ADVANCE_ENUM_ /* once, for every type */
#define EXACT_ADVANCE_ENUM_
enum { ADVANCE_STRIDE_, ADVANCE_DIRECT_, ADVANCE_STEP_ };
#endif
static inline int SOK3_F(advance_how_)(int left)
{
    return left == SOK3_EXACT_CHAINS ? ADVANCE_DIRECT_ : left > 0 && left < SOK3_EXACT_CHAINS ? ADVANCE_STEP_ : ADVANCE_STRIDE_;
}

/* Point n into state and out, made as `how` (advance_how_): by the stride (exact_add_) from point
 * n - SOK3_EXACT_CHAINS, evaluated directly at u0 + n lambda dt, or by the step from point n - 1;
 * the other kinds are evaluated at n dt. */
static inline void SOK3_F(exact_advance_)(const SOK3_F(sok3_exact_cursor) *c, SOK3_R state[3], long n, int how,
                                          SOK3_R out[3])
{
    const SOK3_F(sok3_exact_orbit) *orb = &c->orbit;
    if (orb->kind != SOK3_ORBIT_ELLIPTIC && orb->kind != SOK3_ORBIT_SEPARATRIX) {
        SOK3_F(sok3_exact_orbit_at)(orb, (SOK3_R)n * c->dt, out);
        return;
    }
    if (how == ADVANCE_DIRECT_) {
        SOK3_F(sok3_jacobi_at)(orb->u0 + (SOK3_R)n * (orb->lambda * c->dt), &orb->jp, &state[0], &state[1], &state[2]);
    } else {
        const int l = how == ADVANCE_STEP_ ? LANE_(n - 1) : LANE_(n);
        const SOK3_R at[3] = {c->chain[0][l], c->chain[1][l], c->chain[2][l]};
        SOK3_F(exact_add_)(orb, at, how == ADVANCE_STEP_ ? c->step : c->stride, state);
    }
    SOK3_F(orbit_pi_)(orb, state, out);
}

/* The re-synchronisation's countdown after a point is taken (sok3_exact_cursor_next). */
static inline int SOK3_F(countdown_)(int left, int resync)
{
    return left > 1 ? left - 1 : SOK3_EXACT_CHAINS * resync;
}

/* Point n (state, out) taken by the cursor, and Pi into pi; SOK3_ENONFINITE, nothing taken, if
 * Pi is not finite (one test for the three: a NaN or an infinity in any makes the sum's
 * difference NaN). */
static inline int SOK3_F(cursor_take_)(SOK3_F(sok3_exact_cursor) * c, const SOK3_R state[3], const SOK3_R out[3],
                                       long n, SOK3_R pi[3])
{
    const SOK3_R sum = out[0] + out[1] + out[2];
    if (!(sum - sum == 0)) return SOK3_ENONFINITE;
    if (c->orbit.kind == SOK3_ORBIT_ELLIPTIC || c->orbit.kind == SOK3_ORBIT_SEPARATRIX)
        for (int i = 0; i < 3; ++i) c->chain[i][LANE_(n)] = state[i];
    memcpy(c->pi, out, 3 * sizeof *out);
    memcpy(pi, out, 3 * sizeof *out);
    c->n = n;
    c->left = SOK3_F(countdown_)(c->left, c->resync);
    return SOK3_OK;
}

/* Re-synchronisation: the countdown runs over SOK3_EXACT_CHAINS resync points; its last
 * SOK3_EXACT_CHAINS points (one of each chain) are the re-synchronising block: the first evaluated
 * directly, the others from it by the step (advance_how_), so every chain starts again from a
 * direct evaluation, within SOK3_EXACT_CHAINS - 1 steps, once every resync of its own steps: one
 * direct evaluation per SOK3_EXACT_CHAINS resync points. Since the countdown starts at point 1,
 * the blocks are points 4i+1 .. 4i+4: whole blocks of lanes. */
int SOK3_F(sok3_exact_cursor_next)(SOK3_F(sok3_exact_cursor) * c, SOK3_R pi[3])
{
    SOK3_R state[3], out[3];
    const long n = c->n + 1;
    SOK3_F(exact_advance_)(c, state, n, SOK3_F(advance_how_)(c->left), out);
    return SOK3_F(cursor_take_)(c, state, out, n, pi);
}

/* sok3_exact_cursor_walk's blocks: up to `blocks` blocks of the chains s, cc, d moved by the stride
 * (exact_add_chains_) with Pi into rows pi, while every point is finite (sn, cn, dn stay within
 * [-1.5, 1.5] after the renormalisation, so Pi is finite when they are: one test per block); the
 * chains after the last block done. Returns the blocks done (less: the next was not finite, and
 * is not taken). One clone per vector width, chosen at run time: the step is some 45 operations
 * on the four chains side by side. A stride of the product (exact_series_) first runs all blocks
 * untested and tests the chains after them (a non-finite point stays in its chain to the end:
 * batch_blocks_pass_), then, only if that fails, again from the start with the test per block. */
/* cursor_blocks_'s pass, as batch_blocks_pass_'s: checked = 1 tests every block; checked = 0
 * only the chains after the last, and returns -1 if they are not finite (s, cc, d then as they
 * were). */
SOK3_LANE_INLINE long SOK3_F(cursor_pass_)(const SOK3_F(sok3_exact_orbit) * orb, const SOK3_R stride[3],
                                           SOK3_R s[SOK3_EXACT_CHAINS], SOK3_R cc[SOK3_EXACT_CHAINS],
                                           SOK3_R d[SOK3_EXACT_CHAINS], SOK3_R (*pi)[3], long blocks, const int checked)
{
    const int o = orb->o, p = orb->p, q = orb->q;
    const SOK3_R alpha = orb->alpha, gamma = orb->gamma, delta = orb->delta;
    SOK3_R s1[SOK3_EXACT_CHAINS], c1[SOK3_EXACT_CHAINS], d1[SOK3_EXACT_CHAINS], sum = 0;
    memcpy(s1, s, sizeof s1);
    memcpy(c1, cc, sizeof c1);
    memcpy(d1, d, sizeof d1);
    for (long b = 0; b < blocks; ++b, pi += SOK3_EXACT_CHAINS) {
        SOK3_F(exact_add_chains_)(orb, s1, c1, d1, stride);
        if (checked) {
            sum = 0;
            for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) sum += s1[j] + c1[j] + d1[j];
            if (!(sum - sum == 0)) return b;
        }
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) {
            pi[j][o] = alpha * s1[j];
            pi[j][q] = gamma * c1[j];
            pi[j][p] = delta * d1[j];
        }
        if (checked) { /* the chains follow, so that a failure leaves them at its block's start */
            memcpy(s, s1, sizeof s1);
            memcpy(cc, c1, sizeof c1);
            memcpy(d, d1, sizeof d1);
        }
    }
    if (!checked) {
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) sum += s1[j] + c1[j] + d1[j];
        if (!(sum - sum == 0)) return -1;
        memcpy(s, s1, sizeof s1);
        memcpy(cc, c1, sizeof c1);
        memcpy(d, d1, sizeof d1);
    }
    return blocks;
}

SOK3_BATCH_CLONES static long SOK3_F(cursor_blocks_)(const SOK3_F(sok3_exact_orbit) * orb, const SOK3_R stride[3],
                                                     SOK3_R s[SOK3_EXACT_CHAINS], SOK3_R cc[SOK3_EXACT_CHAINS],
                                                     SOK3_R d[SOK3_EXACT_CHAINS], SOK3_R (*pi)[3], long blocks)
{
    if (SOK3_F(exact_series_)(orb->m, stride[0])) {
        const long done = SOK3_F(cursor_pass_)(orb, stride, s, cc, d, pi, blocks, 0);
        if (done >= 0) return done;
    }
    return SOK3_F(cursor_pass_)(orb, stride, s, cc, d, pi, blocks, 1);
}

/* sok3_exact_cursor_next over the points, a whole block of SOK3_EXACT_CHAINS points (one per
 * lane) at a time where the points are aligned: the lanes step together (exact_add_chains_,
 * vectorised) and Pi goes straight into the caller's rows. The same points, bit for bit, as
 * calling sok3_exact_cursor_next. sn, cn, dn stay within [-1.5, 1.5] after the renormalisation, so
 * Pi is finite when they are: one test per block, or per run of blocks (cursor_blocks_). */
int SOK3_F(sok3_exact_cursor_walk)(SOK3_F(sok3_exact_cursor) * c, long nsteps, SOK3_R (*pi)[3])
{
    const SOK3_F(sok3_exact_orbit) *orb = &c->orbit;
    const int jacobi = orb->kind == SOK3_ORBIT_ELLIPTIC || orb->kind == SOK3_ORBIT_SEPARATRIX;
    long k = 0;
    for (;;) {
        /* one point at a time up to a block boundary (or for the kinds without lanes) */
        for (; k < nsteps && (!jacobi || LANE_(c->n + 1) != 0 || nsteps - k < SOK3_EXACT_CHAINS); ++k) {
            const int rc = SOK3_F(sok3_exact_cursor_next)(c, pi[k]);
            if (rc) return rc;
        }
        if (k >= nsteps) return SOK3_OK;
        if (c->left > 0 && c->left <= SOK3_EXACT_CHAINS) { /* a re-synchronising block: point by point */
            for (int j = 0; j < SOK3_EXACT_CHAINS; ++j, ++k) {
                const int rc = SOK3_F(sok3_exact_cursor_next)(c, pi[k]);
                if (rc) return rc;
            }
            continue;
        }
        SOK3_R s[SOK3_EXACT_CHAINS], cc[SOK3_EXACT_CHAINS], d[SOK3_EXACT_CHAINS];
        memcpy(s, c->chain[0], sizeof s);
        memcpy(cc, c->chain[1], sizeof cc);
        memcpy(d, c->chain[2], sizeof d);
        long n = c->n;
        int left = c->left;
        /* the blocks before the next re-synchronising one (or the end) */
        long run = (nsteps - k) / SOK3_EXACT_CHAINS;
        if (left > 0 && (left - 1) / SOK3_EXACT_CHAINS < run) run = (left - 1) / SOK3_EXACT_CHAINS;
        const long done = SOK3_F(cursor_blocks_)(orb, c->stride, s, cc, d, pi + k, run);
        const int rc = done < run ? SOK3_ENONFINITE : SOK3_OK;
        k += done * SOK3_EXACT_CHAINS;
        n += done * SOK3_EXACT_CHAINS;
        /* the countdown: from left > SOK3_EXACT_CHAINS it cannot pass 1 (the re-synchronising
         * points are whole blocks); 0 (never) stays 0 */
        if (left > 0) left -= (int)done * SOK3_EXACT_CHAINS;
        if (n > c->n) {
            memcpy(c->chain[0], s, sizeof s);
            memcpy(c->chain[1], cc, sizeof cc);
            memcpy(c->chain[2], d, sizeof d);
            memcpy(c->pi, pi[k - 1], sizeof c->pi);
            c->n = n;
            c->left = left;
        }
        if (rc) return rc;
    }
}

/* ---- the batch ---- */

int SOK3_F(sok3_exact_batch_init)(SOK3_F(sok3_exact_batch) * b, const SOK3_SYSTEM *const sys[], const SOK3_R (*pi0)[3],
                                  int lanes, SOK3_R dt, int resync)
{
    if (!b || !sys || !pi0 || lanes < 1 || lanes > SOK3_BATCH_LANES || resync < 0 ||
        resync > INT_MAX / SOK3_EXACT_CHAINS || !(dt - dt == 0))
        return SOK3_EINVAL;
    memset(b, 0, sizeof *b);
    b->lanes = lanes;
    for (int l = 0; l < SOK3_BATCH_LANES; ++l)
        b->status[l] = l < lanes ? SOK3_F(sok3_exact_cursor_init)(&b->lane[l], sys[l], pi0[l], dt, resync) : SOK3_EINVAL;
    return SOK3_OK;
}

/* The lanes' constants of batch_blocks_: the orbit's m, mc, the stride's S, C, E, and alpha,
 * gamma, delta; and which of them each component of Pi takes (ax[i][l]: 0 alpha s, 1 gamma c,
 * 2 delta d, as i is the lane's o, q or p), a real so that the select is one vector blend. When
 * every lane on the vectors has the same axes (an ensemble's usual case), uniform = 1 and o, q, p
 * are theirs: the components are stored without a select, which costs about as much as the step. */
typedef struct {
    SOK3_R k[8][SOK3_BATCH_LANES];
    SOK3_R ax[3][SOK3_BATCH_LANES];
    int uniform, o, q, p;
    int series; /* every lane's stride takes exact_add_lane_'s series */
} SOK3_F(batch_consts_);

/* Component i of Pi of lane l from its alpha sn, gamma cn, delta dn (kc->ax's select). */
SOK3_LANE_INLINE SOK3_R SOK3_F(pi_component_)(const SOK3_F(batch_consts_) * kc, int i, int l, SOK3_R po, SOK3_R pq,
                                           SOK3_R pp)
{
    return kc->ax[i][l] == 0 ? po : kc->ax[i][l] == 1 ? pq : pp;
}

/* batch_blocks_'s loop, for one way of writing Pi (uniform) and of the denominator (series: see
 * exact_add_lane_), constants, so that each way is its own loop. */
SOK3_LANE_INLINE long SOK3_F(batch_blocks_loop_)(SOK3_R (*restrict sc)[SOK3_EXACT_CHAINS][SOK3_BATCH_LANES],
                                                 const SOK3_F(batch_consts_) *restrict kc,
                                                 SOK3_R (*restrict pi)[3][SOK3_BATCH_LANES], long blocks,
                                                 int *restrict fine, const int uniform, const int series)
{
    SOK3_R nx[3][SOK3_EXACT_CHAINS][SOK3_BATCH_LANES];
    const int o = kc->o, q = kc->q, p = kc->p;
    for (long b = 0; b < blocks; ++b, pi += SOK3_EXACT_CHAINS) {
        SOK3_R sum[SOK3_BATCH_LANES];
        for (int l = 0; l < SOK3_BATCH_LANES; ++l) sum[l] = 0;
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j)
            for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
                SOK3_R s = sc[0][j][l], c = sc[1][j][l], d = sc[2][j][l];
                SOK3_F(exact_add_lane_)(kc->k[0][l], kc->k[1][l], kc->k[2][l], kc->k[3][l], kc->k[4][l], &s, &c, &d,
                                        series);
                nx[0][j][l] = s;
                nx[1][j][l] = c;
                nx[2][j][l] = d;
                sum[l] += s + c + d;
                const SOK3_R po = kc->k[5][l] * s, pq = kc->k[6][l] * c, pp = kc->k[7][l] * d;
                if (uniform) {
                    pi[j][o][l] = po;
                    pi[j][q][l] = pq;
                    pi[j][p][l] = pp;
                } else {
                    for (int i = 0; i < 3; ++i) pi[j][i][l] = SOK3_F(pi_component_)(kc, i, l, po, pq, pp);
                }
            }
        int all = 1;
        for (int l = 0; l < SOK3_BATCH_LANES; ++l) all &= sum[l] - sum[l] == 0;
        if (!all) { /* the finite lanes move on; the others keep the block's start */
            for (int l = 0; l < SOK3_BATCH_LANES; ++l) fine[l] = sum[l] - sum[l] == 0;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < SOK3_EXACT_CHAINS; ++j)
                    for (int l = 0; l < SOK3_BATCH_LANES; ++l)
                        if (fine[l]) sc[i][j][l] = nx[i][j][l];
            return b;
        }
        memcpy(sc, nx, sizeof nx);
    }
    return blocks;
}

#undef EXACT_VEC_ /* the vector path: double only, per instantiation */
#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE && defined(__GNUC__) && SOK3_BATCH_LANES == 8
#define EXACT_VEC_ 1
typedef double exact_v8_ __attribute__((vector_size(64)));
typedef uint64_t exact_u8_ __attribute__((vector_size(64)));
#define EXACT_DENOM_V_(product, x) (product)
/* every lane of z is 0 (z = sum - sum: every lane's sum finite) */
#define EXACT_ALL_ZERO_(z) ((z)[0] == 0 && (z)[1] == 0 && (z)[2] == 0 && (z)[3] == 0 && (z)[4] == 0 && (z)[5] == 0 && \
                            (z)[6] == 0 && (z)[7] == 0)
#define EXACT_GUESS_V_(y, t) ((y) = (exact_v8_)EXACT_GUESS_BITS_((exact_u8_)(t)))

/* batch_blocks_loop_ for uniform axes and the series (an ensemble's usual case), on GCC's vector
 * types: the chains stay in registers from block to block, where the lane loops keep them in
 * memory, whose stores and loads lengthen every block's chain of dependences (bench_steppers' exact
 * batch rows). The same operations on every lane in the same order (EXACT_ADD_STEP_, the sum, the
 * products): the same bits. Vectors move to and from the arrays by memcpy (no alignment assumed).
 * checked = 0: no test per block, only of the chains after the last: a NaN or an infinity in a
 * point stays in its chain to the end (every component of the next point is a product with all
 * three of the last, and the step has only additions, subtractions and multiplications, in which
 * a non-finite operand gives a non-finite result, and the slope's bits: d's step multiplies it by
 * t - d^2, t from the same chain). If they are finite the chains go into sc, else nothing does and
 * -1 is returned, for the checked pass (checked = 1, batch_blocks_loop_'s test per block) to redo
 * the blocks from sc. A per-block test is a sum, eight scalar comparisons and the per-block stores
 * of sc its failure needs: a fifth of the instructions of a block. */
SOK3_LANE_INLINE long SOK3_F(batch_blocks_pass_)(double (*restrict sc)[SOK3_EXACT_CHAINS][8],
                                                 const SOK3_F(batch_consts_) *restrict kc, double (*restrict pi)[3][8],
                                                 long blocks, int *restrict fine, const int checked)
{
    exact_v8_ k[8], s[SOK3_EXACT_CHAINS], c[SOK3_EXACT_CHAINS], d[SOK3_EXACT_CHAINS];
    for (int i = 0; i < 8; ++i) memcpy(&k[i], kc->k[i], sizeof k[i]);
    const exact_v8_ m = k[0], mc = k[1], S = k[2], C = k[3], E = k[4];
    const exact_v8_ mss = m * (S * S), ce = C * E, se = S * E, msc = m * (S * C);
    SOK3_UNROLL_ALL
    for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) {
        memcpy(&s[j], sc[0][j], sizeof s[j]);
        memcpy(&c[j], sc[1][j], sizeof c[j]);
        memcpy(&d[j], sc[2][j], sizeof d[j]);
    }
    const int o = kc->o, q = kc->q, p = kc->p;
    for (long b = 0; b < blocks; ++b, pi += SOK3_EXACT_CHAINS) {
        exact_v8_ sum = {0};
        EXACT_ADD_STEP_(exact_v8_, SOK3_EXACT_CHAINS, m, mc, S, C, E, mss, ce, se, msc, s, c, d, EXACT_DENOM_V_,
                        EXACT_GUESS_V_);
        SOK3_UNROLL_ALL
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) {
            if (checked) sum += s[j] + c[j] + d[j];
            const exact_v8_ po = k[5] * s[j], pq = k[6] * c[j], pp = k[7] * d[j];
            memcpy(pi[j][o], &po, sizeof po);
            memcpy(pi[j][q], &pq, sizeof pq);
            memcpy(pi[j][p], &pp, sizeof pp);
        }
        if (!checked) continue;
        const exact_v8_ z = sum - sum;
        if (!EXACT_ALL_ZERO_(z)) { /* the finite lanes move on; the others keep the block's start (in sc) */
            for (int l = 0; l < 8; ++l) fine[l] = z[l] == 0;
            for (int j = 0; j < SOK3_EXACT_CHAINS; ++j)
                for (int l = 0; l < 8; ++l)
                    if (fine[l]) {
                        sc[0][j][l] = s[j][l];
                        sc[1][j][l] = c[j][l];
                        sc[2][j][l] = d[j][l];
                    }
            return b;
        }
        /* sc follows, so that a failure finds the block's start there */
        SOK3_UNROLL_ALL
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) {
            memcpy(sc[0][j], &s[j], sizeof s[j]);
            memcpy(sc[1][j], &c[j], sizeof c[j]);
            memcpy(sc[2][j], &d[j], sizeof d[j]);
        }
    }
    if (!checked) {
        exact_v8_ sum = {0};
        SOK3_UNROLL_ALL
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) sum += s[j] + c[j] + d[j];
        const exact_v8_ z = sum - sum;
        if (!EXACT_ALL_ZERO_(z)) return -1;
        SOK3_UNROLL_ALL
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) {
            memcpy(sc[0][j], &s[j], sizeof s[j]);
            memcpy(sc[1][j], &c[j], sizeof c[j]);
            memcpy(sc[2][j], &d[j], sizeof d[j]);
        }
    }
    return blocks;
}

SOK3_LANE_INLINE long SOK3_F(batch_blocks_vec_)(double (*restrict sc)[SOK3_EXACT_CHAINS][8],
                                                const SOK3_F(batch_consts_) *restrict kc, double (*restrict pi)[3][8],
                                                long blocks, int *restrict fine)
{
    const long done = SOK3_F(batch_blocks_pass_)(sc, kc, pi, blocks, fine, 0);
    return done >= 0 ? done : SOK3_F(batch_blocks_pass_)(sc, kc, pi, blocks, fine, 1);
}
#endif

/* Up to `blocks` blocks of SOK3_EXACT_CHAINS points of every lane: chain j of lane l moved by
 * lane l's stride (exact_add_lane_, so the same bits as the lane's cursor) and Pi written
 * lane-minor, block after block while every lane's points are finite. sn, cn, dn stay within
 * [-1.5, 1.5] after the renormalisation, so Pi is finite when they are. Returns the number of
 * blocks done; when it is less than `blocks`, the next block had a lane with a non-finite point:
 * its rows are written, fine[l] says which lanes' were finite, and sc holds those lanes' chains
 * after the block and the others' at its start. restrict: the arrays do not overlap, which lets
 * GCC vectorise; one clone per vector width, chosen at run time. */
SOK3_BATCH_CLONES static long SOK3_F(batch_blocks_)(SOK3_R (*restrict sc)[SOK3_EXACT_CHAINS][SOK3_BATCH_LANES],
                                                    const SOK3_F(batch_consts_) *restrict kc,
                                                    SOK3_R (*restrict pi)[3][SOK3_BATCH_LANES], long blocks,
                                                    int *restrict fine)
{
#ifdef EXACT_VEC_
    if (kc->series && kc->uniform) return SOK3_F(batch_blocks_vec_)(sc, kc, pi, blocks, fine);
#endif
    if (kc->series)
        return kc->uniform ? SOK3_F(batch_blocks_loop_)(sc, kc, pi, blocks, fine, 1, 1)
                           : SOK3_F(batch_blocks_loop_)(sc, kc, pi, blocks, fine, 0, 1);
    return kc->uniform ? SOK3_F(batch_blocks_loop_)(sc, kc, pi, blocks, fine, 1, 0)
                       : SOK3_F(batch_blocks_loop_)(sc, kc, pi, blocks, fine, 0, 0);
}

/* sn, cn, dn of a point of every lane at once, from their arguments u: sok3_jacobi_at's pieces
 * in its order (jacobi_reduce_, sc_halve_'s rounds, the series, the duplications, near or far, the
 * signs), a lane's halvings and duplications counted lane by lane and the branches selected, so
 * that every point has its scalar bits. bad[l] != 0: lane l's quotient is beyond the type's
 * integers or its u is not finite (jacobi_reduce_), and its numbers are not sok3_jacobi_at's (the
 * caller takes it by its cursor). Every array is of reals, one vector wide (the lane's K, mc, k'
 * and P_j(mc), poly[j][l]; n, far, neg, flip: small integers, exact). */
#define JL_ SOK3_BATCH_LANES
SOK3_BATCH_CLONES static void SOK3_F(jacobi_lanes_)(const SOK3_R *restrict u, const SOK3_R *restrict K,
                                                    const SOK3_R *restrict mc, const SOK3_R *restrict kc,
                                                    const SOK3_R (*restrict poly)[JL_], SOK3_R (*restrict out)[JL_],
                                                    SOK3_R *restrict bad)
{
    SOK3_R x[JL_], x2[JL_], sum[JL_], n[JL_], far[JL_], neg[JL_], flip[JL_], nmax = 0;
    for (int i = 0; i < JL_; ++i) {
        int f, g, h;
        bad[i] = (SOK3_R)SOK3_F(jacobi_reduce_)(u[i], K[i], &x[i], &f, &g, &h, 1);
        far[i] = (SOK3_R)f;
        neg[i] = (SOK3_R)g;
        flip[i] = (SOK3_R)h;
        n[i] = 0;
    }
    for (int h = 0; h < HALVINGS_MAX; ++h) { /* sc_halve_ */
        int more = 0;
        for (int i = 0; i < JL_; ++i) more |= SOK3_F(sc_halve_round_)(&x[i], &n[i]);
        if (!more) break;
    }
    for (int i = 0; i < JL_; ++i) {
        nmax = n[i] > nmax ? n[i] : nmax;
        x2[i] = x[i] * x[i];
        sum[i] = poly[SC_TERMS][i];
    }
    for (int t = SC_TERMS; t >= 2; --t) /* its series */
        for (int i = 0; i < JL_; ++i) sum[i] = SOK3_F(sc_term_)(sum[i], poly[t - 1][i], x2[i], t);
    for (int i = 0; i < JL_; ++i) x[i] = SOK3_F(sc_last_)(sum[i], x[i], x2[i]);
    for (int h = 0; h < nmax; ++h) /* its duplications */
        for (int i = 0; i < JL_; ++i) x[i] = h < n[i] ? SOK3_F(sc_double_)(x[i], mc[i]) : x[i];
    for (int i = 0; i < JL_; ++i) {
        SOK3_R s, c;
        SOK3_F(jacobi_from_sc_)(x[i], mc[i], kc[i], far[i] != 0, &s, &c, &out[2][i]);
        out[0][i] = neg[i] != 0 ? -s : s;
        out[1][i] = flip[i] != 0 ? -c : c;
    }
}

/* The first point (b->n + 1) of the re-synchronising block of the lanes lane[l] != 0 (elliptic,
 * 0 < mc < 1) evaluated directly, all at once by jacobi_lanes_: sn, cn, dn of lane l in
 * out[.][l], and bad (jacobi_lanes_'s). */
static void SOK3_F(resync_eval_)(const SOK3_F(sok3_exact_batch) * b, const int lane[SOK3_BATCH_LANES],
                                 SOK3_R (*out)[JL_], SOK3_R bad[JL_])
{
    SOK3_R u[JL_], K[JL_], mc[JL_], kc[JL_], poly[SC_TERMS + 1][JL_];
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        const SOK3_F(sok3_exact_cursor) *cu = &b->lane[l];
        const SOK3_F(sok3_exact_orbit) *o = &cu->orbit;
        /* exact_advance_'s argument and the lane's numbers; a left-out lane: harmless numbers,
         * dropped */
        u[l] = lane[l] ? o->u0 + (SOK3_R)(b->n + 1) * (o->lambda * cu->dt) : 0;
        K[l] = lane[l] ? o->jp.k : 1;
        mc[l] = lane[l] ? o->jp.mc : (SOK3_R)1 / 2;
        kc[l] = lane[l] ? o->jp.kc : 1;
        for (int i = 0; i <= SC_TERMS; ++i) poly[i][l] = lane[l] ? o->jp.poly[i] : 1;
    }
    SOK3_F(jacobi_lanes_)(u, K, mc, kc, (const SOK3_R(*)[JL_])poly, out, bad);
}

/* Whether the lanes on the vectors (vec) evaluate the re-synchronising block together
 * (resync_eval_): an elliptic orbit, 0 < mc < 1 (a separatrix's closed form is its cursor's). */
static inline int SOK3_F(resync_lane_)(const SOK3_F(sok3_exact_cursor) * cu, int vec)
{
    const SOK3_F(sok3_exact_orbit) *o = &cu->orbit;
    return vec && o->kind == SOK3_ORBIT_ELLIPTIC && o->mc > 0 && o->mc < 1;
}

/* The re-synchronising block of every lane, into rows, taken by the cursors: the first point of
 * the lanes of resync_lane_ (at the lead's point and countdown) evaluated together and taken by
 * its cursor as sok3_exact_cursor_next takes it, the others by the cursor itself; every other lane
 * (and one whose point jacobi_lanes_ leaves) point by point by its cursor (or NaN). */
static void SOK3_F(batch_resync_)(SOK3_F(sok3_exact_batch) * b, const int vec[SOK3_BATCH_LANES], int left,
                                  SOK3_R (*rows)[3][SOK3_BATCH_LANES])
{
    const SOK3_R nan = (SOK3_R)NAN;
    SOK3_R out[3][JL_], bad[JL_];
    int lane[SOK3_BATCH_LANES];
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        const SOK3_F(sok3_exact_cursor) *cu = &b->lane[l];
        lane[l] = SOK3_F(resync_lane_)(cu, vec[l]) && cu->n == b->n && cu->left == left;
    }
    SOK3_F(resync_eval_)(b, lane, out, bad);
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        SOK3_F(sok3_exact_cursor) *cu = &b->lane[l];
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) {
            SOK3_R p[3] = {nan, nan, nan};
            if (b->status[l] == SOK3_OK) {
                if (j == 0 && lane[l] && bad[l] == 0) {
                    const SOK3_R state[3] = {out[0][l], out[1][l], out[2][l]};
                    SOK3_R o3[3];
                    SOK3_F(orbit_pi_)(&cu->orbit, state, o3);
                    b->status[l] = SOK3_F(cursor_take_)(cu, state, o3, cu->n + 1, p);
                } else {
                    b->status[l] = SOK3_F(sok3_exact_cursor_next)(cu, p);
                }
            }
            if (b->status[l] != SOK3_OK) p[0] = p[1] = p[2] = nan;
            for (int i = 0; i < 3; ++i) rows[j][i][l] = p[i];
        }
    }
}

/* The re-synchronising block on the vectors, within the walk's run: when every lane on them (vec)
 * is a resync_lane_ and its points are all good and finite, their sn, cn, dn go into the chains sc
 * and their Pi into rows (kc's constants; the points, as the cursor makes and takes them: the
 * first evaluated directly, the others by the step, exact_add_lane_ selecting the product or the
 * division as exact_add_ does), and it returns 1; otherwise nothing is written and it returns 0
 * (the cursors then take the block: batch_resync_). The lanes off the vectors are the walk's. */
static int SOK3_F(resync_vec_)(const SOK3_F(sok3_exact_batch) * b, const int vec[SOK3_BATCH_LANES],
                               const SOK3_F(batch_consts_) * kc, SOK3_R (*sc)[SOK3_EXACT_CHAINS][SOK3_BATCH_LANES],
                               SOK3_R (*rows)[3][SOK3_BATCH_LANES])
{
    SOK3_R out[3][JL_], bad[JL_], step[3][SOK3_BATCH_LANES];
    SOK3_R st[3][SOK3_EXACT_CHAINS][SOK3_BATCH_LANES], p[SOK3_EXACT_CHAINS][3][SOK3_BATCH_LANES];
    int lane[SOK3_BATCH_LANES], any = 0;
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        lane[l] = SOK3_F(resync_lane_)(&b->lane[l], vec[l]);
        if (vec[l] && !lane[l]) return 0;
        any |= lane[l];
        step[0][l] = lane[l] ? b->lane[l].step[0] : 0; /* a left-out lane: harmless */
        step[1][l] = lane[l] ? b->lane[l].step[1] : 1;
        step[2][l] = lane[l] ? b->lane[l].step[2] : 1;
    }
    if (!any) return 0;
    SOK3_F(resync_eval_)(b, lane, out, bad);
    int fail = 0;
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        for (int i = 0; i < 3; ++i) st[i][0][l] = out[i][l];
        fail |= lane[l] & (bad[l] != 0);
    }
    if (fail) return 0;
    for (int j = 1; j < SOK3_EXACT_CHAINS; ++j)
        SOK3_LANES for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
            SOK3_R s = st[0][j - 1][l], c = st[1][j - 1][l], d = st[2][j - 1][l];
            SOK3_F(exact_add_lane_)(kc->k[0][l], kc->k[1][l], step[0][l], step[1][l], step[2][l], &s, &c, &d, 0);
            st[0][j][l] = s;
            st[1][j][l] = c;
            st[2][j][l] = d;
        }
    for (int j = 0; j < SOK3_EXACT_CHAINS; ++j)
        SOK3_LANES for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
            const SOK3_R po = kc->k[5][l] * st[0][j][l], pq = kc->k[6][l] * st[1][j][l], pp = kc->k[7][l] * st[2][j][l];
            for (int i = 0; i < 3; ++i) p[j][i][l] = SOK3_F(pi_component_)(kc, i, l, po, pq, pp);
            const SOK3_R sum = p[j][0][l] + p[j][1][l] + p[j][2][l]; /* cursor_take_'s test */
            fail |= lane[l] & !(sum - sum == 0);
        }
    if (fail) return 0;
    /* every lane: the others' chains are harmless numbers, and their rows the walk's */
    memcpy(sc, st, sizeof st);
    memcpy(rows, p, sizeof p);
    return 1;
}

#undef JL_

int SOK3_F(sok3_exact_batch_walk)(SOK3_F(sok3_exact_batch) * b, long nsteps, SOK3_R (*pi)[3][SOK3_BATCH_LANES])
{
    if (!b || nsteps < 0 || (nsteps && !pi)) return SOK3_EINVAL;
    const SOK3_R nan = (SOK3_R)NAN;
    long k = 0;
    /* the lanes the vectors step (an elliptic or separatrix orbit, still going) and the others */
    int vec[SOK3_BATCH_LANES], lead = -1, by_cursors = 0;
    while (k < nsteps) {
        for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
            const SOK3_F(sok3_exact_orbit) *o = &b->lane[l].orbit;
            vec[l] = b->status[l] == SOK3_OK && (o->kind == SOK3_ORBIT_ELLIPTIC || o->kind == SOK3_ORBIT_SEPARATRIX);
            if (vec[l] && lead < 0) lead = l;
        }
        const SOK3_F(sok3_exact_cursor) *L = lead >= 0 ? &b->lane[lead] : NULL;
        const int whole = L && LANE_(b->n + 1) == 0 && nsteps - k >= SOK3_EXACT_CHAINS;
        if (whole && L->left > 0 && L->left <= SOK3_EXACT_CHAINS && by_cursors) {
            /* a re-synchronising block that resync_vec_ leaves to the cursors */
            SOK3_F(batch_resync_)(b, vec, L->left, pi + k);
            k += SOK3_EXACT_CHAINS;
            b->n += SOK3_EXACT_CHAINS;
            lead = -1;
            by_cursors = 0;
            continue;
        }
        const int aligned = whole;
        if (!aligned) { /* one point of every lane by its cursor */
            for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
                SOK3_R p[3] = {nan, nan, nan};
                if (b->status[l] == SOK3_OK) b->status[l] = SOK3_F(sok3_exact_cursor_next)(&b->lane[l], p);
                if (b->status[l] != SOK3_OK) p[0] = p[1] = p[2] = nan;
                for (int i = 0; i < 3; ++i) pi[k][i][l] = p[i];
            }
            ++k;
            ++b->n;
            continue;
        }
        /* the vectors: the lanes' constants and chains side by side (a left-out lane gets harmless
         * ones and its results are dropped) */
        SOK3_F(batch_consts_) kc = {.uniform = -1, .o = 0, .q = 1, .p = 2, .series = 1};
        SOK3_R sc[3][SOK3_EXACT_CHAINS][SOK3_BATCH_LANES];
        for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
            const SOK3_F(sok3_exact_cursor) *cu = &b->lane[l];
            const SOK3_F(sok3_exact_orbit) *o = &cu->orbit;
            kc.k[0][l] = vec[l] ? o->m : 0;
            kc.k[1][l] = vec[l] ? o->mc : 1;
            kc.k[2][l] = vec[l] ? cu->stride[0] : 0;
            kc.k[3][l] = vec[l] ? cu->stride[1] : 1;
            kc.k[4][l] = vec[l] ? cu->stride[2] : 1;
            kc.k[5][l] = vec[l] ? o->alpha : 1;
            kc.k[6][l] = vec[l] ? o->gamma : 1;
            kc.k[7][l] = vec[l] ? o->delta : 1;
            kc.series &= SOK3_F(exact_series_)(kc.k[0][l], kc.k[2][l]);
            for (int i = 0; i < 3; ++i) kc.ax[i][l] = !vec[l] || i == o->o ? 0 : i == o->q ? 1 : 2;
            if (vec[l] && kc.uniform < 0) { /* the first lane on the vectors sets the axes */
                kc.uniform = 1;
                kc.o = o->o;
                kc.q = o->q;
                kc.p = o->p;
            } else if (vec[l] && (o->o != kc.o || o->q != kc.q)) {
                kc.uniform = 0;
            }
            for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) {
                sc[0][j][l] = vec[l] ? cu->chain[0][j] : 0;
                sc[1][j][l] = vec[l] ? cu->chain[1][j] : 1;
                sc[2][j][l] = vec[l] ? cu->chain[2][j] : 1;
            }
        }
        int left = L->left;
        long blocks = 0;
        while (nsteps - k >= SOK3_EXACT_CHAINS) {
            int fine[SOK3_BATCH_LANES], from[SOK3_BATCH_LANES], failed = 0;
            const long k0 = k;
            long done = 1;
            if (left > 0 && left <= SOK3_EXACT_CHAINS) { /* a re-synchronising block */
                if (!SOK3_F(resync_vec_)(b, vec, &kc, sc, pi + k)) {
                    by_cursors = 1;
                    break;
                }
                for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) left = SOK3_F(countdown_)(left, L->resync);
            } else { /* the blocks before the next re-synchronising one (or the end) */
                long run = (nsteps - k) / SOK3_EXACT_CHAINS;
                if (left > 0 && (left - 1) / SOK3_EXACT_CHAINS < run) run = (left - 1) / SOK3_EXACT_CHAINS;
                done = SOK3_F(batch_blocks_)(sc, &kc, pi + k, run, fine);
                failed = done < run; /* then block `done` had a lane with a non-finite point */
                if (left > 0) left -= (int)done * SOK3_EXACT_CHAINS;
            }
            k += done * SOK3_EXACT_CHAINS;
            b->n += done * SOK3_EXACT_CHAINS;
            blocks += done;
            for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
                from[l] = vec[l] ? (int)(k - k0) : 0; /* where its rows are not the vectors' */
                if (!failed || !vec[l] || fine[l]) continue;
                /* the lane's cursor back at the failing block's start, off the vectors: it steps the
                 * block's points itself below, the good ones before the failing point too, and
                 * stops there */
                SOK3_F(sok3_exact_cursor) *cu = &b->lane[l];
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) cu->chain[i][j] = sc[i][j][l];
                if (blocks)
                    for (int i = 0; i < 3; ++i) cu->pi[i] = pi[k - 1][i][l];
                cu->n = b->n;
                cu->left = left;
                vec[l] = 0;
            }
            if (failed) {
                k += SOK3_EXACT_CHAINS;
                b->n += SOK3_EXACT_CHAINS;
                ++blocks;
                if (left > SOK3_EXACT_CHAINS) left -= SOK3_EXACT_CHAINS;
            }
            for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
                if (vec[l]) continue;
                /* not on the vectors: its own cursor (a degenerate orbit, a lane that failed in the
                 * last block), or rows of NaN */
                for (long r = k0 + from[l]; r < k; ++r) {
                    SOK3_R p[3] = {nan, nan, nan};
                    if (b->status[l] == SOK3_OK) /* a degenerate orbit */
                        b->status[l] = SOK3_F(sok3_exact_cursor_next)(&b->lane[l], p);
                    if (b->status[l] != SOK3_OK) p[0] = p[1] = p[2] = nan;
                    for (int i = 0; i < 3; ++i) pi[r][i][l] = p[i];
                }
            }
        }
        /* the cursors follow the lanes still on the vectors */
        for (int l = 0; l < SOK3_BATCH_LANES; ++l)
            if (vec[l] && blocks) {
                SOK3_F(sok3_exact_cursor) *cu = &b->lane[l];
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) cu->chain[i][j] = sc[i][j][l];
                for (int i = 0; i < 3; ++i) cu->pi[i] = pi[k - 1][i][l];
                cu->n = b->n;
                cu->left = left;
            }
        lead = -1;
    }
    return SOK3_OK;
}

#undef LANE_

/* The stepper sok3_exact_flow: a cursor in the workspace. A step continues it when sys, dt,
 * w->exact_resync and pi (bitwise) are those the last step of this workspace left; otherwise
 * it sets a new cursor up from pi, committed with the step. */
static int SOK3_F(exact_flow_step_)(const SOK3_SYSTEM *sys, SOK3_WS *w, SOK3_R dt, SOK3_R pi[3], SOK3_R a[9])
{
    if (!w) return SOK3_EINVAL;
    int rc = SOK3_OK;
    if (!sys || !pi || a || w->exact_resync < 0) rc = SOK3_EINVAL; /* a: no SO_K(3) configuration here */
    else if (!(dt - dt == 0) || !(pi[0] - pi[0] == 0) || !(pi[1] - pi[1] == 0) || !(pi[2] - pi[2] == 0))
        rc = SOK3_ENONFINITE;
    if (!rc) {
        SOK3_F(sok3_exact_cursor) *c = &w->exact;
        if (w->exact_system == (const void *)sys && c->dt == dt && c->resync == w->exact_resync &&
            c->pi[0] == pi[0] && c->pi[1] == pi[1] && c->pi[2] == pi[2]) {
            rc = SOK3_F(sok3_exact_cursor_next)(c, pi);
        } else {
            SOK3_F(sok3_exact_cursor) fresh;
            SOK3_R out[3];
            rc = SOK3_F(sok3_exact_cursor_init)(&fresh, sys, pi, dt, w->exact_resync);
            if (!rc) rc = SOK3_F(sok3_exact_cursor_next)(&fresh, out);
            if (!rc) {
                *c = fresh;
                w->exact_system = (const void *)sys;
                memcpy(pi, out, sizeof out);
            }
        }
    }
    if (rc) {
        w->failures += 1;
        return rc;
    }
    w->steps += 1;
    w->last_iterations = 0;
    return SOK3_OK;
}
