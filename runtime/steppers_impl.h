/* The Lewis-Simo and Munthe-Kaas steps and their descriptors for one real type; included by
 * steppers.c once per type after real_math.h (SOK3_R, SOK3_F(name), SOK3_EPS, SOK3_MODEL, SOK3_WS).
 * See sok3/stepper.h for the contract. The rules that the batched step (batch_impl.h) runs in its
 * lane loops are SOK3_LANE_INLINE and branch-free, written once for both. */
#include "lane.h"

/* Finite: x - x is 0 for finite x and NaN for Inf and NaN (valid without -ffast-math, which the
 * kit never uses); works for every real type, including binary128, without libm. */
#define FINITE(x) ((x) - (x) == 0)

/* The 3-trip loops of the per-step path, unrolled also at -O2 (which otherwise keeps them rolled,
 * with their arrays in memory). */
#if defined(__GNUC__)
#define UNROLL3 _Pragma("GCC unroll 3")
#else
#define UNROLL3
#endif

SOK3_LANE_INLINE SOK3_R SOK3_F(abs_)(SOK3_R v) { return v < 0 ? -v : v; }

SOK3_LANE_INLINE int SOK3_F(finite3_)(const SOK3_R v[3]) { return FINITE(v[0]) & FINITE(v[1]) & FINITE(v[2]); }

/* Solve J d = f for 3x3 row-major J by the adjugate: d = adj(J) f / det(J), straight-line with
 * one division. The Newton matrices here are S + O(dt) (Lewis-Simo) or 1 + O(dt) (Munthe-Kaas),
 * well conditioned for any step Newton can take, where this is as accurate as pivoted
 * elimination and much faster. Returns 0 if J is singular or the result not finite. */
static int SOK3_F(solve3_)(const SOK3_R j[9], const SOK3_R f[3], SOK3_R d[3])
{
    const SOK3_R c00 = j[4] * j[8] - j[5] * j[7], c01 = j[5] * j[6] - j[3] * j[8], c02 = j[3] * j[7] - j[4] * j[6];
    const SOK3_R det = j[0] * c00 + j[1] * c01 + j[2] * c02;
    if (!(det != 0)) return 0;
    const SOK3_R inv = 1 / det;
    const SOK3_R c10 = j[2] * j[7] - j[1] * j[8], c11 = j[0] * j[8] - j[2] * j[6], c12 = j[1] * j[6] - j[0] * j[7];
    const SOK3_R c20 = j[1] * j[5] - j[2] * j[4], c21 = j[2] * j[3] - j[0] * j[5], c22 = j[0] * j[4] - j[1] * j[3];
    d[0] = (c00 * f[0] + c10 * f[1] + c20 * f[2]) * inv;
    d[1] = (c01 * f[0] + c11 * f[1] + c21 * f[2]) * inv;
    d[2] = (c02 * f[0] + c12 * f[1] + c22 * f[2]) * inv;
    return SOK3_F(finite3_)(d);
}

/* The inverse of 3x3 row-major J by the adjugate (as solve3_), for simplified Newton, whose matrix
 * is the same in every iteration of a step: inverted once, each iteration is a product. Returns 0
 * if J is singular or the inverse not finite. */
static int SOK3_F(inverse3_)(const SOK3_R j[9], SOK3_R v[9])
{
    const SOK3_R c00 = j[4] * j[8] - j[5] * j[7], c01 = j[5] * j[6] - j[3] * j[8], c02 = j[3] * j[7] - j[4] * j[6];
    const SOK3_R det = j[0] * c00 + j[1] * c01 + j[2] * c02;
    if (!(det != 0)) return 0;
    const SOK3_R inv = 1 / det;
    v[0] = c00 * inv, v[1] = (j[2] * j[7] - j[1] * j[8]) * inv, v[2] = (j[1] * j[5] - j[2] * j[4]) * inv;
    v[3] = c01 * inv, v[4] = (j[0] * j[8] - j[2] * j[6]) * inv, v[5] = (j[2] * j[3] - j[0] * j[5]) * inv;
    v[6] = c02 * inv, v[7] = (j[1] * j[6] - j[0] * j[7]) * inv, v[8] = (j[0] * j[4] - j[1] * j[3]) * inv;
    for (int i = 0; i < 9; ++i)
        if (!FINITE(v[i])) return 0;
    return 1;
}

/* Does this step continue the workspace's history (sok3/stepper.h)? Exact comparisons: a
 * trajectory fed back its own output continues; anything else starts afresh. */
static int SOK3_F(continues_)(const SOK3_SYSTEM *sys, const SOK3_WS *w, SOK3_R dt, const SOK3_R pi[3])
{
    return w->history_len > 0 && w->history_system == (const void *)sys && w->history_dt == dt &&
           w->history_pi[0] == pi[0] && w->history_pi[1] == pi[1] && w->history_pi[2] == pi[2];
}

/* Does the predictor start from the history (given that the step continues)? */
static int SOK3_F(uses_history_)(const SOK3_WS *w, int continues)
{
    return continues && w->extrapolation > 0 && w->history_len >= w->extrapolation;
}

/* The start of the iteration (sok3/stepper.h): with a history of at least `extrapolation` = p
 * accepted x's, their order-p polynomial extrapolation; otherwise `predictor` fixed-point sweeps
 * of the midpoint equation pb = pi_n + dt/2 rhs(pb) from pb = pi_n, then x = dt S^-1 pb (no
 * sweep is dt S^-1 pi_n; the paper's "B = 0" start of (32) is half that, docs/MATH.md 5). */
static inline void SOK3_F(predict_)(const SOK3_SYSTEM *sys, const SOK3_WS *w, SOK3_R dt, const SOK3_R pi[3], int continues, SOK3_R x[3])
{
    const int p = w->extrapolation;
    if (SOK3_F(uses_history_)(w, continues)) {
        /* (-1)^(j+1) binom(p, j), j = 1..p: exact for polynomials of degree p - 1 */
        static const SOK3_R weight[5][5] = {{1, 0, 0, 0, 0},
                                            {2, -1, 0, 0, 0},
                                            {3, -3, 1, 0, 0},
                                            {4, -6, 4, -1, 0},
                                            {5, -10, 10, -5, 1}};
        if (p == 6) { /* the default, paired: 6 (x0 + x4) - 15 (x1 + x3) + 20 x2 - x5 */
            const int h = w->history_head;
            const SOK3_R *x0 = w->history[h], *x1 = w->history[h >= 1 ? h - 1 : h + 5],
                         *x2 = w->history[h >= 2 ? h - 2 : h + 4], *x3 = w->history[h >= 3 ? h - 3 : h + 3],
                         *x4 = w->history[h >= 4 ? h - 4 : h + 2], *x5 = w->history[h >= 5 ? h - 5 : h + 1];
            UNROLL3 for (int i = 0; i < 3; ++i) {
                x[i] = 6 * (x0[i] + x4[i]) - 15 * (x1[i] + x3[i]) + 20 * x2[i] - x5[i];
            }
            return;
        }
        const SOK3_R *c = weight[p - 1];
        SOK3_R acc[3] = {0, 0, 0};
        int slot = w->history_head;
        for (int j = 0; j < p; ++j) {
            for (int i = 0; i < 3; ++i) acc[i] += c[j] * w->history[slot][i];
            slot = slot == 0 ? 5 : slot - 1;
        }
        for (int i = 0; i < 3; ++i) x[i] = acc[i];
        return;
    }
    SOK3_R mid[3] = {pi[0], pi[1], pi[2]};
    for (int k = 0; k < w->predictor; ++k) {
        SOK3_R r[3];
        sys->model->rhs(sys->par, mid, r);
        for (int i = 0; i < 3; ++i) mid[i] = pi[i] + dt / 2 * r[i];
    }
    for (int i = 0; i < 3; ++i) x[i] = dt * mid[i] / sys->sdiag[i];
}

/* The step's tolerances and the constants of the Newton bound (sok3/stepper.h), computed once
 * per step from pi_n, dt and the model's diagonals (finite: check_args_ ran):
 *   xscale = |dt S^-1 pi_n|, xtol = tol xscale (the plain test), target = min(tol, u) xscale
 *   (the bound's, held to the unit round-off of x so that H stays conserved to round-off);
 *   k = |Kmat|, gamma = |g| / 4, k1 = |dt| sigma k |pi_n| with sigma = |S^-1|, k2 = k1 k.
 * The system's part (si = 1/|S_ii|, sigma, k, gamma: system_scales_of_) and the step's
 * (step_scales_lane_) are apart so that the batch computes the first once per lane. */
typedef struct {
    SOK3_R xscale, xtol, target, k, gamma, k1, k2;
} SOK3_F(step_scales_);

typedef struct {
    SOK3_R si[3], sigma, k, gamma;
} SOK3_F(system_scales_);

static inline SOK3_F(system_scales_) SOK3_F(system_scales_of_)(const SOK3_SYSTEM *sys)
{
    SOK3_F(system_scales_) c = {{0, 0, 0}, 0, 0, 0};
    UNROLL3 for (int i = 0; i < 3; ++i) {
        const SOK3_R si = 1 / SOK3_F(abs_)(sys->sdiag[i]);
        const SOK3_R ak = SOK3_F(abs_)(sys->kdiag[i]);
        const SOK3_R ag = SOK3_F(abs_)(sys->gdiag[i]) / 4;
        c.si[i] = si;
        c.sigma = si > c.sigma ? si : c.sigma;
        c.k = ak > c.k ? ak : c.k;
        c.gamma = ag > c.gamma ? ag : c.gamma;
    }
    return c;
}

SOK3_LANE_INLINE SOK3_F(step_scales_) SOK3_F(step_scales_lane_)(const SOK3_F(system_scales_) *sc, SOK3_R tol, SOK3_R dt,
                                                                const SOK3_R pi[3])
{
    SOK3_F(step_scales_) c;
    SOK3_R xscale = 0, pin = 0;
    UNROLL3 for (int i = 0; i < 3; ++i) {
        const SOK3_R v = SOK3_F(abs_)(dt * pi[i]) * sc->si[i];
        const SOK3_R ap = SOK3_F(abs_)(pi[i]);
        xscale = v > xscale ? v : xscale;
        pin = ap > pin ? ap : pin;
    }
    c.xscale = xscale;
    c.xtol = tol * xscale;
    c.target = SOK3_EPS / 2 * xscale < c.xtol ? SOK3_EPS / 2 * xscale : c.xtol;
    c.k = sc->k;
    c.gamma = sc->gamma;
    c.k1 = SOK3_F(abs_)(dt) * sc->sigma * sc->k * pin;
    c.k2 = c.k1 * sc->k;
    return c;
}

static inline SOK3_F(step_scales_) SOK3_F(step_scales_of_)(const SOK3_SYSTEM *sys, const SOK3_WS *w, SOK3_R dt, const SOK3_R pi[3])
{
    const SOK3_F(system_scales_) sc = SOK3_F(system_scales_of_)(sys);
    return SOK3_F(step_scales_lane_)(&sc, w->tol, dt, pi);
}

/* The Newton-Kantorovich acceptance of sok3/stepper.h for full Newton, from an iterate x0 with
 * |x0| = xn, det(1 - X0^K/2) = det, to x1 = x0 - dx with |dx| = n. With e = D_lo m (so
 * m = e / D_lo) the conditions h <= 1/2, 4 c n <= 1 and 4 c n^2 <= target are multiplied through
 * by powers of D_lo > 0 (no division). True only when the bound proves |x1 - x*| <= target;
 * false when its constants do not apply (k1 = 0: pi = 0, where the plain test decides) or
 * anything is not finite. */
SOK3_LANE_INLINE int SOK3_F(newton_bound_accepts_)(const SOK3_F(step_scales_) *c, SOK3_R xn, SOK3_R n, SOK3_R det)
{
    const SOK3_R rho = 2 * n, a = 2 * c->k * (xn + rho);
    const SOK3_R dlo = det - 3 * c->gamma * (2 * xn * rho + rho * rho);
    const SOK3_R e = dlo + (a / 2 + a * a / 4), e2 = e * e;
    const SOK3_R p = dlo * dlo - c->k1 * e2;                /* (1 - h) D_lo^2 */
    const SOK3_R lhs = 4 * c->k2 * e2 * e * n, rhs = p * dlo; /* 4 c n <= 1, times (1 - h) D_lo^3 */
    return (c->k2 > 0) & (dlo > 0) & (2 * p >= dlo * dlo) & (lhs <= rhs) & (lhs * n <= c->target * rhs);
}

/* The acceptance of simplified Newton (MATH.md 4c) after its k-th update x -> x - dx, of size
 * n = |dx| from |x| = xn (n_prev the update before). It converges linearly with a contraction
 * theta, so the plain test would leave theta / (1 - theta) n, always on the same side of the root
 * along a trajectory: a bias that H accumulates linearly. It iterates to round-off instead: an
 * update below it, or one whose rest, 16 theta / (1 - theta) n with theta < 1/2, is below it (the
 * target of step_scales_); theta is the measured n / n_prev, and for the first update, which has
 * none, the bound 2 c rho of the constants of MATH 4b at x = 0. An update that no longer contracts
 * has reached the round-off floor (or converges slowly) and is accepted by the plain test. */
static inline int SOK3_F(simplified_accepts_)(const SOK3_F(step_scales_) *c, int k, SOK3_R xn, SOK3_R n, SOK3_R n_prev)
{
    if (16 * n <= c->target) return 1;
    SOK3_R theta = 1;
    if (k >= 2) {
        if (n < n_prev / 2) theta = n / n_prev;
    } else {
        const SOK3_R rho = xn + 3 * n, a = 2 * c->k * rho, dlo = 1 - 3 * c->gamma * rho * rho;
        const SOK3_R m = 1 + (a / 2 + a * a / 4) / dlo, h = c->k1 * m * m;
        const SOK3_R bound = 2 * rho * c->k2 * m * m * m / (1 - h);
        if (dlo > 0 && h < 1 && bound < (SOK3_R)1 / 2) theta = bound; /* NaN fails */
    }
    if (theta < 1) return 16 * (theta / (1 - theta) * n) <= c->target;
    return k >= 2 && n <= c->xtol;
}

/* A step's arguments: SOK3_EINVAL for a missing pointer or kernel or a setting out of range,
 * else SOK3_ENONFINITE for a non-finite number (check_numbers_: dt, pi and A), else SOK3_OK.
 * check_setup_ is the first part, which the batch runs lane by lane; the finiteness it tests on
 * all the lanes at once (batch_impl.h), and checks_ composes the two as here. */
static inline int SOK3_F(check_setup_)(const SOK3_SYSTEM *sys, const SOK3_WS *w, const SOK3_R pi[3], const SOK3_R *a)
{
    if (!sys || !w || !pi) return SOK3_EINVAL;
    if (!sys->model->rhs || !sys->model->coadjoint_cayley || (a && !sys->model->cayley)) return SOK3_EINVAL;
    if (sys->model->npar && !sys->par) return SOK3_EINVAL;
    if (!(w->tol > 0) || w->max_iter < 1 || w->predictor < 0 || w->predictor > 64) return SOK3_EINVAL;
    if (w->extrapolation < 0 || w->extrapolation > 6 || w->history_len < 0 || w->history_len > 6 || w->history_head < 0 ||
        w->history_head > 5)
        return SOK3_EINVAL;
    return SOK3_OK;
}

SOK3_LANE_INLINE int SOK3_F(check_numbers_)(SOK3_R dt, const SOK3_R pi[3], const SOK3_R *a)
{
    int finite = FINITE(dt) & SOK3_F(finite3_)(pi);
    if (a)
        for (int i = 0; i < 9; ++i) finite &= FINITE(a[i]);
    return finite;
}

SOK3_LANE_INLINE int SOK3_F(checks_)(int setup, int finite) { return setup ? setup : finite ? SOK3_OK : SOK3_ENONFINITE; }

static inline int SOK3_F(check_args_)(const SOK3_SYSTEM *sys, const SOK3_WS *w, SOK3_R dt, const SOK3_R pi[3], const SOK3_R *a)
{
    const int setup = SOK3_F(check_setup_)(sys, w, pi, a);
    return SOK3_F(checks_)(setup, !setup && SOK3_F(check_numbers_)(dt, pi, a));
}

/* A Cayley determinant of an iterate: positive, else the pole was reached or crossed. */
SOK3_LANE_INLINE int SOK3_F(check_det_)(SOK3_R det) { return det != det ? SOK3_ENONFINITE : det > 0 ? SOK3_OK : SOK3_ESINGULAR; }

#ifndef SOK3_LS_ITERATE
/* ls_fused_outcome_: the update is taken and the iteration goes on (no status code) */
#define SOK3_LS_ITERATE (-1)
#endif

/* One iteration of Lewis-Simo's Newton on the fused ls_newton kernel, from the iterate x with the
 * kernel's det = det(1 - X^K/2) at x and y (x_new = y[0..2] / y[3]; written to xnew in every
 * case): the pole or NaN at x (check_det_), else a non-finite update (SOK3_ENOCONV if y is
 * finite: a singular Jacobian; else SOK3_ENONFINITE), else SOK3_OK if x_new is accepted (the plain
 * test or the Newton bound, with the norms |x| and |dx| in that order), else SOK3_LS_ITERATE.
 * Branch-free, every condition evaluated: newton_step_ calls it, and the batch's lane loop
 * (batch_impl.h), which it lets vectorise. */
SOK3_LANE_INLINE int SOK3_F(ls_fused_outcome_)(const SOK3_F(step_scales_) *c, SOK3_R det, const SOK3_R y[4], const SOK3_R x[3],
                                               SOK3_R xnew[3])
{
    const int dcode = SOK3_F(check_det_)(det);
    const SOK3_R inv = 1 / y[3];
    SOK3_R dx[3], xn = 0, n = 0;
    UNROLL3 for (int i = 0; i < 3; ++i) {
        xnew[i] = y[i] * inv;
        dx[i] = x[i] - xnew[i];
    }
    /* Inf or NaN in any: the sum is not finite; then no norm below is used */
    const int finite = FINITE(dx[0] + dx[1] + dx[2]);
    const int yfinite = FINITE(y[0]) & FINITE(y[1]) & FINITE(y[2]) & FINITE(y[3]);
    UNROLL3 for (int i = 0; i < 3; ++i) {
        const SOK3_R ax = SOK3_F(abs_)(x[i]);
        const SOK3_R ad = SOK3_F(abs_)(dx[i]);
        xn = ax > xn ? ax : xn;
        n = ad > n ? ad : n;
    }
    const int accepts = (n <= c->xtol) | SOK3_F(newton_bound_accepts_)(c, xn, n, det);
    return dcode != SOK3_OK ? dcode
           : !finite        ? (yfinite ? SOK3_ENOCONV /* singular Jacobian */ : SOK3_ENONFINITE)
           : accepts        ? SOK3_OK
                            : SOK3_LS_ITERATE;
}

/* commit_'s test of ls_newton's next = (C(X) pi_n, pole monitor): its pole, else its finiteness */
SOK3_LANE_INLINE int SOK3_F(next_ok_)(const SOK3_R next[4])
{
    const int d = SOK3_F(check_det_)(next[3]);
    return d != SOK3_OK ? d : SOK3_F(finite3_)(next) ? SOK3_OK : SOK3_ENONFINITE;
}

/* The workspace's end of a step that succeeded with pi_{n+1} = out: the predictor history (x is
 * the accepted Cayley argument of this step; a step that does not continue the last one starts it
 * afresh) and the counts. */
static inline void SOK3_F(commit_state_)(const SOK3_SYSTEM *sys, SOK3_WS *w, SOK3_R dt, const SOK3_R x[3], const SOK3_R out[3],
                                         int iterations, int continues)
{
    if (!continues) w->history_len = 0;
    const int head = w->history_head == 5 ? 0 : w->history_head + 1;
    UNROLL3 for (int i = 0; i < 3; ++i) {
        w->history[head][i] = x[i];
        w->history_pi[i] = out[i];
    }
    w->history_head = head;
    if (w->history_len < 6) w->history_len += 1;
    w->history_dt = dt;
    w->history_system = (const void *)sys;
    w->steps += 1;
    w->iterations += (unsigned long)iterations;
    w->last_iterations = iterations;
}

/* Given the converged x and next = C(X) pi_n with its pole monitor (from ls_newton; NULL: computed
 * here by coadjoint_cayley): pi_{n+1} = C(X) pi_n and A_{n+1} = A_n cay(X^K); writes the caller's
 * state and the predictor history only when everything is finite. */
static inline int SOK3_F(commit_)(const SOK3_SYSTEM *sys, SOK3_WS *w, SOK3_R dt, const SOK3_R x[3], const SOK3_R *next, SOK3_R pi[3],
                                  SOK3_R *a, int iterations, int continues)
{
    SOK3_R out[3], anew[9];
    int rc;
    if (next) {
        rc = SOK3_F(next_ok_)(next);
        UNROLL3 for (int i = 0; i < 3; ++i) {
            out[i] = next[i];
        }
    } else {
        rc = SOK3_F(check_det_)(sys->model->coadjoint_cayley(sys->par, x, pi, out));
        if (rc == SOK3_OK && !SOK3_F(finite3_)(out)) rc = SOK3_ENONFINITE;
    }
    if (rc) return rc;
    if (a) {
        SOK3_R c[9];
        rc = SOK3_F(check_det_)(sys->model->cayley(sys->par, x, c));
        if (rc) return rc;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                SOK3_R s = a[3 * i] * c[j] + a[3 * i + 1] * c[3 + j] + a[3 * i + 2] * c[6 + j];
                if (!FINITE(s)) return SOK3_ENONFINITE; /* A overflowed (indefinite K) */
                anew[3 * i + j] = s;
            }
        for (int i = 0; i < 9; ++i) a[i] = anew[i];
    }
    UNROLL3 for (int i = 0; i < 3; ++i) {
        pi[i] = out[i];
    }
    SOK3_F(commit_state_)(sys, w, dt, x, out, iterations, continues);
    return SOK3_OK;
}

#ifndef SOK3_NEWTON_KIND_DEFINED
#define SOK3_NEWTON_KIND_DEFINED
/* Which Newton iteration a step runs. */
enum newton_kind {
    NEWTON_LS,             /* Lewis-Simo: full Newton on F */
    NEWTON_MK_SIMPLIFIED,  /* Munthe-Kaas: simplified Newton, DF_MK(0) throughout */
    NEWTON_MK_FULL         /* Munthe-Kaas: full Newton */
};
#endif

/* The Newton iteration shared by both methods. Lewis-Simo runs on
 * the fused ls_newton kernel when the model has it (one call per iteration: the new iterate and
 * the momentum it commits; its tests ls_fused_outcome_), else on ls_residual with the 3x3 solve:
 * the same iteration. */
static int SOK3_F(newton_step_)(const SOK3_SYSTEM *sys, SOK3_WS *w, SOK3_R dt, SOK3_R pi[3], SOK3_R *a, enum newton_kind kind)
{
    int rc = SOK3_F(check_args_)(sys, w, dt, pi, a);
    if (rc == SOK3_OK && kind == NEWTON_LS && !sys->model->ls_newton && !sys->model->ls_residual) rc = SOK3_EINVAL;
    if (rc == SOK3_OK && kind == NEWTON_MK_SIMPLIFIED && (!sys->model->mk_residual || !sys->model->mk_jacobian0)) rc = SOK3_EINVAL;
    if (rc == SOK3_OK && kind == NEWTON_MK_FULL && (!sys->model->mk_residual || !sys->model->mk_jacobian)) rc = SOK3_EINVAL;
    if (rc) {
        if (w) w->failures += 1;
        return rc;
    }
    const int fused = kind == NEWTON_LS && sys->model->ls_newton;
    SOK3_R x[3], f[3], jac[9], jinv[9], dx[3], y[4], next[4];
    const int continues = SOK3_F(continues_)(sys, w, dt, pi);
    const SOK3_F(step_scales_) c = SOK3_F(step_scales_of_)(sys, w, dt, pi);
    int jinv_ok = 0; /* simplified Newton: DF_MK(0)^-1 */
    if (kind == NEWTON_MK_SIMPLIFIED) {
        sys->model->mk_jacobian0(sys->par, pi, dt, jac);
        jinv_ok = SOK3_F(inverse3_)(jac, jinv);
    }
    int it = 0;
    /* From the history when the step continues; if that start fails (it crossed the Cayley pole,
     * or Newton did not converge from it), once more from the sweeps: the history only speeds
     * the step up and never makes it fail. */
    for (int from_history = continues; from_history >= 0; --from_history) {
        SOK3_F(predict_)(sys, w, dt, pi, from_history, x);
        rc = SOK3_ENOCONV;
        SOK3_R n_prev = 0;
        for (int k = 1; k <= w->max_iter; ++k) {
            ++it;
            SOK3_R det, xnew[3];
            if (fused) {
                det = sys->model->ls_newton(sys->par, x, pi, dt, y, next);
                const int r = SOK3_F(ls_fused_outcome_)(&c, det, y, x, xnew);
                if (r == SOK3_OK || r == SOK3_LS_ITERATE) {
                    UNROLL3 for (int i = 0; i < 3; ++i) {
                        x[i] = xnew[i];
                    }
                }
                if (r != SOK3_LS_ITERATE) {
                    rc = r;
                    break;
                }
                continue;
            }
            if (kind == NEWTON_LS) {
                det = sys->model->ls_residual(sys->par, x, pi, dt, f, jac);
            } else {
                det = sys->model->mk_residual(sys->par, x, pi, dt, f);
                if (kind == NEWTON_MK_FULL && SOK3_F(check_det_)(det) == SOK3_OK) sys->model->mk_jacobian(sys->par, x, pi, dt, jac);
            }
            int d = SOK3_F(check_det_)(det);
            if (d) {
                rc = d;
                break;
            }
            if (!SOK3_F(finite3_)(f)) {
                rc = SOK3_ENONFINITE;
                break;
            }
            if (kind == NEWTON_MK_SIMPLIFIED) {
                UNROLL3 for (int i = 0; i < 3; ++i) {
                    dx[i] = jinv[3 * i] * f[0] + jinv[3 * i + 1] * f[1] + jinv[3 * i + 2] * f[2];
                }
            }
            if (kind == NEWTON_MK_SIMPLIFIED ? !(jinv_ok && SOK3_F(finite3_)(dx)) : !SOK3_F(solve3_)(jac, f, dx)) {
                rc = SOK3_ENOCONV; /* singular Jacobian */
                break;
            }
            UNROLL3 for (int i = 0; i < 3; ++i) {
                xnew[i] = x[i] - dx[i];
            }
            SOK3_R xn = 0, n = 0; /* finite here */
            UNROLL3 for (int i = 0; i < 3; ++i) {
                const SOK3_R ax = SOK3_F(abs_)(x[i]);
                const SOK3_R ad = SOK3_F(abs_)(dx[i]);
                xn = ax > xn ? ax : xn;
                n = ad > n ? ad : n;
                x[i] = xnew[i];
            }
            if (kind != NEWTON_MK_SIMPLIFIED ? n <= c.xtol || SOK3_F(newton_bound_accepts_)(&c, xn, n, det)
                                             : SOK3_F(simplified_accepts_)(&c, k, xn, n, n_prev)) {
                rc = SOK3_OK;
                break;
            }
            n_prev = n;
        }
        if (rc != SOK3_ESINGULAR && rc != SOK3_ENOCONV) break;
        if (!from_history || !SOK3_F(uses_history_)(w, from_history)) break;
    }
    if (rc == SOK3_OK) rc = SOK3_F(commit_)(sys, w, dt, x, fused ? next : NULL, pi, a, it, continues);
    if (rc) w->failures += 1;
    return rc;
}

void SOK3_F(sok3_workspace_init)(SOK3_WS *w)
{
    if (!w) return;
    w->tol = (SOK3_R)1e-14;
    w->max_iter = 50;
    w->full_newton = 0;
    w->predictor = 1;
    w->extrapolation = 6;
    w->steps = 0;
    w->iterations = 0;
    w->failures = 0;
    w->last_iterations = 0;
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 3; ++i) w->history[j][i] = 0;
    for (int i = 0; i < 3; ++i) w->history_pi[i] = 0;
    w->history_len = 0;
    w->history_head = 0;
    w->history_dt = 0;
    w->history_system = NULL;
    w->exact_resync = SOK3_EXACT_RESYNC;
    w->exact_system = NULL;
}

static int SOK3_F(lewis_simo_step_)(const SOK3_SYSTEM *sys, SOK3_WS *w, SOK3_R dt, SOK3_R pi[3], SOK3_R a[9])
{
    return SOK3_F(newton_step_)(sys, w, dt, pi, a, NEWTON_LS);
}

static int SOK3_F(munthe_kaas_step_)(const SOK3_SYSTEM *sys, SOK3_WS *w, SOK3_R dt, SOK3_R pi[3], SOK3_R a[9])
{
    return SOK3_F(newton_step_)(sys, w, dt, pi, a, w && w->full_newton ? NEWTON_MK_FULL : NEWTON_MK_SIMPLIFIED);
}

/* The descriptors, from sok3/methods.def: each dynamics method's step is <name>_step_. */
#define SOK3_DYNAMICS_METHOD(name, NAME, bit, order, kernels) \
    const SOK3_F(sok3_stepper) SOK3_F(sok3_##name) = {#name, order, SOK3_METHOD_##NAME, SOK3_F(name##_step_), (kernels)};
#include "sok3/methods.def"
#undef SOK3_DYNAMICS_METHOD

const SOK3_F(sok3_stepper) *SOK3_F(sok3_stepper_find)(const char *name)
{
    if (!name) return NULL;
#define SOK3_DYNAMICS_METHOD(name_, NAME, bit, order, kernels) \
    if (strcmp(name, #name_) == 0) return &SOK3_F(sok3_##name_);
#include "sok3/methods.def"
#undef SOK3_DYNAMICS_METHOD
    return NULL;
}

#undef FINITE
#undef UNROLL3
