/* libsok3: the attitude methods of sok3/attitude.h (MATH.md 1c; the paper's section 5) and the
 * quaternion / MRP algebra they share. All in one file so that the small algebra routines inline
 * into the steps. */
#include <math.h>
#include <string.h>

#include "sok3/attitude.h"

/* Finite: x - x is 0 for finite x and NaN for Inf and NaN (the kit never uses -ffast-math). */
#define FINITE(x) ((x) - (x) == 0)

static int finite_n(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!FINITE(v[i])) return 0;
    return 1;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void cross3(const double a[3], const double b[3], double c[3])
{
    const double c0 = a[1] * b[2] - a[2] * b[1], c1 = a[2] * b[0] - a[0] * b[2], c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0;
    c[1] = c1;
    c[2] = c2;
}

/* ---- quaternion and MRP algebra ---- */

void sok3_quat_mul(const double p[4], const double q[4], double out[4])
{
    const double o0 = p[3] * q[0] + q[3] * p[0] + (p[1] * q[2] - p[2] * q[1]);
    const double o1 = p[3] * q[1] + q[3] * p[1] + (p[2] * q[0] - p[0] * q[2]);
    const double o2 = p[3] * q[2] + q[3] * p[2] + (p[0] * q[1] - p[1] * q[0]);
    const double o3 = p[3] * q[3] - (p[0] * q[0] + p[1] * q[1] + p[2] * q[2]);
    out[0] = o0;
    out[1] = o1;
    out[2] = o2;
    out[3] = o3;
}

void sok3_quat_to_matrix(const double q[4], double r[9])
{
    const double a = q[0], b = q[1], c = q[2], d = q[3];
    r[0] = d * d + a * a - b * b - c * c;
    r[1] = 2 * (a * b - c * d);
    r[2] = 2 * (a * c + d * b);
    r[3] = 2 * (a * b + c * d);
    r[4] = d * d - a * a + b * b - c * c;
    r[5] = 2 * (b * c - d * a);
    r[6] = 2 * (a * c - d * b);
    r[7] = 2 * (b * c + d * a);
    r[8] = d * d - a * a - b * b + c * c;
}

double sok3_quat_distance(const double p[4], const double q[4])
{
    double m = 0, s = 0;
    for (int i = 0; i < 4; ++i) {
        m += (p[i] - q[i]) * (p[i] - q[i]);
        s += (p[i] + q[i]) * (p[i] + q[i]);
    }
    return sqrt(m < s ? m : s);
}

/* The Taylor branch of sok3_quat_from_rotvec: cos h and sin(h)/h for h = |x|/2 through h^12.
 * The first omitted terms, h^14/14! and h^14/15!, stay below 2^-53 (half an ulp of cos h >= 0.9)
 * while h^2 <= (14! 2^-53)^(1/7) = 0.19217...; the branch is taken for h^2 <= 3/16. */
#define ROTVEC_TAYLOR_H2 0.1875

void sok3_quat_from_rotvec(const double x[3], double r[4])
{
    const double h2 = dot3(x, x) / 4;
    double c, sinc;
    if (h2 <= ROTVEC_TAYLOR_H2) {
        c = 1 + h2 * (-1.0 / 2 + h2 * (1.0 / 24 + h2 * (-1.0 / 720 + h2 * (1.0 / 40320 + h2 * (-1.0 / 3628800 +
                                                                                           h2 / 479001600)))));
        sinc = 1 + h2 * (-1.0 / 6 + h2 * (1.0 / 120 + h2 * (-1.0 / 5040 + h2 * (1.0 / 362880 + h2 * (-1.0 / 39916800 +
                                                                                              h2 / 6227020800.0)))));
    } else {
        const double h = sqrt(h2);
        c = cos(h);
        sinc = sin(h) / h;
    }
    const double f = sinc / 2, x0 = x[0], x1 = x[1], x2 = x[2];
    r[0] = f * x0;
    r[1] = f * x1;
    r[2] = f * x2;
    r[3] = c;
}

void sok3_quat_from_cayley(const double w[3], double r[4])
{
    const double f = 1 / sqrt(1 + dot3(w, w)), w0 = w[0], w1 = w[1], w2 = w[2];
    r[0] = f * w0;
    r[1] = f * w1;
    r[2] = f * w2;
    r[3] = f;
}

void sok3_quat_from_mrp(const double s[3], double q[4])
{
    const double s2 = dot3(s, s), f = 1 / (1 + s2), s0 = s[0], s1 = s[1], sz = s[2];
    q[0] = 2 * s0 * f;
    q[1] = 2 * s1 * f;
    q[2] = 2 * sz * f;
    q[3] = (s2 - 1) * f;
}

int sok3_mrp_from_quat(const double q[4], double s[3])
{
    /* Both branches divide by 1 + |q4| >= 1: no cancellation. */
    const int sign = q[3] <= 0 ? 1 : -1;
    const double f = sign / (1 + fabs(q[3]));
    s[0] = f * q[0];
    s[1] = f * q[1];
    s[2] = f * q[2];
    return sign;
}

void sok3_mrp_shadow(const double s[3], double out[3])
{
    const double f = -1 / dot3(s, s), s0 = s[0], s1 = s[1], s2 = s[2];
    out[0] = f * s0;
    out[1] = f * s1;
    out[2] = f * s2;
}

double sok3_mrp_angle(const double s[3]) { return 4 * atan2(1.0, sqrt(dot3(s, s))); }

/* ---- the common part of every step ---- */

enum needs { NEED_MRP_RATE = 1, NEED_OMEGA_DOT = 2, NEED_RHS = 4, NEED_S = 8 };

void sok3_attitude_workspace_init(sok3_attitude_workspace *w)
{
    if (!w) return;
    w->tol = 1e-15;
    w->max_iter = 50;
    w->unit_tol = 1e-8;
    w->steps = 0;
    w->switches = 0;
    w->iterations = 0;
    w->failures = 0;
    w->last_iterations = 0;
}

int sok3_attitude_init(sok3_attitude_state *st, const double q0[4])
{
    if (!st || !q0 || !finite_n(q0, 4)) return SOK3_EINVAL;
    const double n = sqrt(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
    if (!(n > 0) || !FINITE(n)) return SOK3_EINVAL;
    sok3_attitude_state t;
    for (int i = 0; i < 4; ++i) t.q[i] = q0[i] / n;
    sok3_mrp_from_quat(t.q, t.s);
    for (int i = 0; i < 3; ++i) t.s[i] += 0.0; /* -0 (the shadow of the identity) prints as 0 */
    *st = t;
    return SOK3_OK;
}

/* Arguments, kernels and settings; the unit quaternion; for the MRP methods the s of the state
 * (finite, |s| <= 1 + unit_tol, the attitude of q) and *sign with q = sign quat_from_mrp(s);
 * finally dt and the momenta. */
static int check_(const sok3_model *m, const sok3_attitude_workspace *w, double dt, const double pi_n[3],
                  const double pi_np1[3], const sok3_attitude_state *st, unsigned needs, int *sign)
{
    if (!m || !w || !pi_n || !pi_np1 || !st) return SOK3_EINVAL;
    if (!m->omega || ((needs & NEED_MRP_RATE) && !m->mrp_rate) || ((needs & NEED_OMEGA_DOT) && !m->omega_dot) ||
        ((needs & NEED_RHS) && !m->rhs))
        return SOK3_EINVAL;
    if (m->parametric && !m->par) return SOK3_EINVAL;
    if (!(w->tol > 0) || w->max_iter < 1 || !(w->unit_tol > 0 && w->unit_tol < 1)) return SOK3_EINVAL;
    const double *q = st->q;
    const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (!(fabs(n2 - 1) <= 2 * w->unit_tol)) return SOK3_EINVAL; /* | |q| - 1 | <~ unit_tol; NaN fails */
    if (needs & NEED_S) {
        double qs[4];
        if (!finite_n(st->s, 3) || !(dot3(st->s, st->s) <= 1 + 2 * w->unit_tol)) return SOK3_EINVAL;
        sok3_quat_from_mrp(st->s, qs);
        if (!(sok3_quat_distance(q, qs) <= w->unit_tol)) return SOK3_EINVAL;
        *sign = q[0] * qs[0] + q[1] * qs[1] + q[2] * qs[2] + q[3] * qs[3] >= 0 ? 1 : -1;
    }
    if (!FINITE(dt) || !finite_n(pi_n, 3) || !finite_n(pi_np1, 3)) return SOK3_ENONFINITE;
    return SOK3_OK;
}

static int omega_(const sok3_model *m, const double pi[3], double om[3])
{
    m->omega(m->par, pi, om);
    return finite_n(om, 3) ? SOK3_OK : SOK3_ENONFINITE;
}

static int fail_(sok3_attitude_workspace *w, int rc)
{
    if (w) w->failures += 1;
    return rc;
}

/* Commit a new quaternion (quaternion methods): s follows. */
static int commit_q_(sok3_attitude_workspace *w, sok3_attitude_state *st, const double q[4], int iterations)
{
    if (!finite_n(q, 4)) return fail_(w, SOK3_ENONFINITE);
    memcpy(st->q, q, sizeof st->q);
    sok3_mrp_from_quat(st->q, st->s);
    w->steps += 1;
    w->iterations += (unsigned long)iterations;
    w->last_iterations = iterations;
    return SOK3_OK;
}

/* Commit a new s (MRP methods): switch to the shadow set if |s| > 1; q = sign quat_from_mrp(s)
 * with the sign flipped at a switch, so that q stays continuous (quat_from_mrp of the shadow is
 * -quat_from_mrp(s)). */
static int commit_s_(sok3_attitude_workspace *w, sok3_attitude_state *st, const double snew[3], int sign)
{
    double s[3] = {snew[0], snew[1], snew[2]}, q[4];
    int switched = 0;
    if (!finite_n(s, 3)) return fail_(w, SOK3_ENONFINITE);
    if (dot3(s, s) > 1) {
        sok3_mrp_shadow(s, s);
        sign = -sign;
        switched = 1;
    }
    sok3_quat_from_mrp(s, q);
    for (int i = 0; i < 4; ++i) q[i] *= sign;
    if (!finite_n(s, 3) || !finite_n(q, 4)) return fail_(w, SOK3_ENONFINITE);
    memcpy(st->s, s, sizeof st->s);
    memcpy(st->q, q, sizeof st->q);
    w->steps += 1;
    w->switches += (unsigned long)switched;
    w->last_iterations = 0;
    return SOK3_OK;
}

/* ---- Method I: MRP ---- */

static int mrp_rate_(const sok3_model *m, const double s[3], const double om[3], double sdot[3])
{
    m->mrp_rate(m->par, s, om, sdot);
    return finite_n(sdot, 3);
}

static int mrp_heun_step(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                       const double pi_np1[3], sok3_attitude_state *st)
{
    int sign = 1, rc = check_(m, w, dt, pi_n, pi_np1, st, NEED_MRP_RATE | NEED_S, &sign);
    double om0[3], om1[3], k1[3], k2[3], sp[3], s1[3];
    if (rc) return fail_(w, rc);
    if ((rc = omega_(m, pi_n, om0)) || (rc = omega_(m, pi_np1, om1))) return fail_(w, rc);
    if (!mrp_rate_(m, st->s, om0, k1)) return fail_(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) sp[i] = st->s[i] + dt * k1[i];
    if (!mrp_rate_(m, sp, om1, k2)) return fail_(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) s1[i] = st->s[i] + dt / 2 * (k1[i] + k2[i]);
    return commit_s_(w, st, s1, sign);
}

/* RK4 on s_dot = B(s) Omega(t). Omega(t_n + dt/2) = I^-1 Pi_m with Pi_m the cubic Hermite
 * interpolant at the midpoint, (Pi_n + Pi_{n+1})/2 + dt/8 (Pi_dot_n - Pi_dot_{n+1}): its error
 * is O(dt^4), so the stages keep the method's order 4 (the linear interpolant would cut it to 2). */
static int rk4_step(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                  const double pi_np1[3], sok3_attitude_state *st)
{
    int sign = 1, rc = check_(m, w, dt, pi_n, pi_np1, st, NEED_MRP_RATE | NEED_RHS | NEED_S, &sign);
    double om0[3], om1[3], omm[3], d0[3], d1[3], pim[3], k1[3], k2[3], k3[3], k4[3], y[3], s1[3];
    const double *s = st->s;
    if (rc) return fail_(w, rc);
    m->rhs(m->par, pi_n, d0);
    m->rhs(m->par, pi_np1, d1);
    for (int i = 0; i < 3; ++i) pim[i] = (pi_n[i] + pi_np1[i]) / 2 + dt / 8 * (d0[i] - d1[i]);
    if (!finite_n(pim, 3)) return fail_(w, SOK3_ENONFINITE);
    if ((rc = omega_(m, pi_n, om0)) || (rc = omega_(m, pi_np1, om1)) || (rc = omega_(m, pim, omm)))
        return fail_(w, rc);
    if (!mrp_rate_(m, s, om0, k1)) return fail_(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) y[i] = s[i] + dt / 2 * k1[i];
    if (!mrp_rate_(m, y, omm, k2)) return fail_(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) y[i] = s[i] + dt / 2 * k2[i];
    if (!mrp_rate_(m, y, omm, k3)) return fail_(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) y[i] = s[i] + dt * k3[i];
    if (!mrp_rate_(m, y, om1, k4)) return fail_(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) s1[i] = s[i] + dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return commit_s_(w, st, s1, sign);
}

/* ---- Method II: Austin-Krishnaprasad-Wang ---- */

static int omega_mid_(const sok3_model *m, const double pi_n[3], const double pi_np1[3], double om[3])
{
    double om0[3], om1[3];
    int rc;
    if ((rc = omega_(m, pi_n, om0)) || (rc = omega_(m, pi_np1, om1))) return rc;
    for (int i = 0; i < 3; ++i) om[i] = (om0[i] + om1[i]) / 2;
    return SOK3_OK;
}

static int akw_cayley_step(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                         const double pi_np1[3], sok3_attitude_state *st)
{
    int rc = check_(m, w, dt, pi_n, pi_np1, st, 0, NULL);
    double om[3], x[3], r[4], q[4];
    if (rc || (rc = omega_mid_(m, pi_n, pi_np1, om))) return fail_(w, rc);
    for (int i = 0; i < 3; ++i) x[i] = dt / 2 * om[i];
    sok3_quat_from_cayley(x, r);
    sok3_quat_mul(st->q, r, q);
    return commit_q_(w, st, q, 0);
}

static int akw_exp_step(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                      const double pi_np1[3], sok3_attitude_state *st)
{
    int rc = check_(m, w, dt, pi_n, pi_np1, st, 0, NULL);
    double om[3], x[3], r[4], q[4];
    if (rc || (rc = omega_mid_(m, pi_n, pi_np1, om))) return fail_(w, rc);
    for (int i = 0; i < 3; ++i) x[i] = dt * om[i];
    sok3_quat_from_rotvec(x, r);
    sok3_quat_mul(st->q, r, q);
    return commit_q_(w, st, q, 0);
}

/* ---- Method III: Buss (Algorithm 3) ----
 *
 * X = dt (Omega_n + dt/2 Omega_dot_n + dt^2/12 Omega_dot_n x Omega_n), q_{n+1} = q_n (x) quat(exp(hat X)),
 * is exactly Buss's space-frame step exp(hat X_s) A_n, X_s = dt (w + dt/2 w_dot + dt^2/12 w_dot x w),
 * pulled back to the body (A_n^T X_s = X, since w = A Omega and w_dot = A Omega_dot). It drops the
 * space-frame w_ddot = A (Omega_ddot + Omega x Omega_dot): the local error is O(dt^3), order 2.
 * (In the body-frame Magnus series the commutator term is +dt^3/12 Omega x Omega_dot, with
 * dt^3/6 Omega_ddot beside it; the two truncations differ at third order only, and Buss's is the
 * more accurate on the paper's scene: error 6.4e-3 against 6.3e-2 without the term at dt = 2^-3.) */

static int buss_(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                 const double pi_np1[3], sok3_attitude_state *st, int paper)
{
    int rc = check_(m, w, dt, pi_n, pi_np1, st, paper ? 0 : NEED_OMEGA_DOT, NULL);
    double om[3], omd[3], c[3], x[3], r[4], q[4];
    if (rc || (rc = omega_(m, pi_n, om))) return fail_(w, rc);
    if (paper) { /* line 4 as printed: I^-1 (Pi x I^-1 Pi), the torque left out */
        cross3(pi_n, om, c);
        m->omega(m->par, c, omd);
    } else {
        m->omega_dot(m->par, pi_n, omd);
    }
    if (!finite_n(omd, 3)) return fail_(w, SOK3_ENONFINITE);
    cross3(omd, om, c);
    for (int i = 0; i < 3; ++i) x[i] = dt * (om[i] + dt / 2 * omd[i] + dt * dt / 12 * c[i]);
    sok3_quat_from_rotvec(x, r);
    sok3_quat_mul(st->q, r, q);
    return commit_q_(w, st, q, 0);
}

static int buss_step(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                   const double pi_np1[3], sok3_attitude_state *st)
{
    return buss_(m, w, dt, pi_n, pi_np1, st, 0);
}

static int buss_paper_step(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                         const double pi_np1[3], sok3_attitude_state *st)
{
    return buss_(m, w, dt, pi_n, pi_np1, st, 1);
}

/* ---- Method IV: Hairer's symmetric projection (Algorithm 4) ----
 *
 * The trapezoidal rule for the linear q_dot = L(t) q, L(t) q = 1/2 q (x) (Omega(t), 0):
 *   (1 - dt/2 L_{n+1}) y = (1 + dt/2 L_n) p,  i.e.  y = Phi(p) = p (x) a (x) b  with
 *   a = (dt/4 Omega_n, 1),  b = (dt/4 Omega_{n+1}, 1) / (1 + dt^2/16 |Omega_{n+1}|^2),
 * since (1 + dt/2 L) p = p (x) (dt/4 Omega, 1) and (v, 1)^-1 = (-v, 1)/(1 + |v|^2): the implicit
 * stage solved exactly. Phi scales the norm by sqrt((1 + dt^2|Omega_n|^2/16) / (1 + dt^2|Omega_{n+1}|^2/16)).
 * The projection (g(q) = |q|^2 - 1, G(q) = 2 q^T):
 *   q~_n = q_n + G(q_n)^T mu,  q~_{n+1} = Phi(q~_n),  q_{n+1} = q~_{n+1} + G(q_{n+1})^T mu,  g(q_{n+1}) = 0,
 * i.e. with phi = Phi(q_n) (Phi is linear) the 5 equations in (y = q_{n+1}, mu)
 *   F1 = y - (1 + 2 mu) phi - 2 mu y = 0,   F2 = y.y - 1 = 0,
 * solved by simplified Newton with the Jacobian (68) [[1, -2 G(q_n)^T], [G(q_n), 0]] from
 * (y, mu) = (phi, 0): J (dy, dmu) = -(F1, F2) gives
 *   dmu = (2 q_n.F1 - F2) / (8 |q_n|^2),   dy = -F1 + 4 q_n dmu.
 * (Its solution is phi/|phi|.)
 * The paper's (67) evaluates f at t_n at both ends: Omega_{n+1} replaced by Omega_n. */
static int hairer_(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                   const double pi_np1[3], sok3_attitude_state *st, int paper)
{
    int rc = check_(m, w, dt, pi_n, pi_np1, st, 0, NULL);
    double om0[3], om1[3], a[4], b[4], phi[4], y[4], mu = 0;
    const double *q = st->q;
    if (rc || (rc = omega_(m, pi_n, om0)) || (!paper && (rc = omega_(m, pi_np1, om1)))) return fail_(w, rc);
    if (paper) memcpy(om1, om0, sizeof om1);
    const double fb = 1 / (1 + dt * dt / 16 * dot3(om1, om1));
    for (int i = 0; i < 3; ++i) {
        a[i] = dt / 4 * om0[i];
        b[i] = dt / 4 * om1[i] * fb;
    }
    a[3] = 1;
    b[3] = fb;
    sok3_quat_mul(q, a, phi);
    sok3_quat_mul(phi, b, phi);
    memcpy(y, phi, sizeof y);
    const double qq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    int it;
    rc = SOK3_ENOCONV;
    for (it = 1; it <= w->max_iter; ++it) {
        double f1[4], f2 = -1, qf = 0, n;
        for (int i = 0; i < 4; ++i) {
            f1[i] = y[i] - (1 + 2 * mu) * phi[i] - 2 * mu * y[i];
            f2 += y[i] * y[i];
            qf += q[i] * f1[i];
        }
        const double dmu = (2 * qf - f2) / (8 * qq);
        n = fabs(dmu);
        for (int i = 0; i < 4; ++i) {
            const double dy = -f1[i] + 4 * q[i] * dmu;
            y[i] += dy;
            if (!(fabs(dy) <= n)) n = fabs(dy); /* NaN propagates */
        }
        mu += dmu;
        /* The iteration contracts linearly at a rate of about dt |Omega| (the Jacobian (68) is
         * frozen at q_n): the error left after an update n <= tol is about dt |Omega| n. (Stopping
         * on an a posteriori estimate of that error instead saves one iteration but leaves
         * |q| - 1 at up to 1e-15, four times the round-off.) */
        if (n <= w->tol) {
            rc = SOK3_OK;
            break;
        }
        if (!(n == n)) {
            rc = SOK3_ENONFINITE;
            break;
        }
    }
    if (rc) return fail_(w, rc);
    return commit_q_(w, st, y, it);
}

static int hairer_step(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                     const double pi_np1[3], sok3_attitude_state *st)
{
    return hairer_(m, w, dt, pi_n, pi_np1, st, 0);
}

static int hairer_paper_step(const sok3_model *m, sok3_attitude_workspace *w, double dt, const double pi_n[3],
                           const double pi_np1[3], sok3_attitude_state *st)
{
    return hairer_(m, w, dt, pi_n, pi_np1, st, 1);
}

/* ---- descriptors ---- */

const sok3_attitude_method sok3_attitude_mrp_heun = {"mrp_heun", 2, SOK3_METHOD_MRP_HEUN, 1, mrp_heun_step};
const sok3_attitude_method sok3_attitude_akw_cayley = {"akw_cayley", 2, SOK3_METHOD_AKW_CAYLEY, 0,
                                                       akw_cayley_step};
const sok3_attitude_method sok3_attitude_akw_exp = {"akw_exp", 2, SOK3_METHOD_AKW_EXP, 0, akw_exp_step};
const sok3_attitude_method sok3_attitude_buss = {"buss", 2, SOK3_METHOD_BUSS, 0, buss_step};
const sok3_attitude_method sok3_attitude_buss_paper = {"buss_paper", 1, SOK3_METHOD_BUSS_PAPER, 0,
                                                       buss_paper_step};
const sok3_attitude_method sok3_attitude_hairer = {"hairer", 2, SOK3_METHOD_HAIRER, 0, hairer_step};
const sok3_attitude_method sok3_attitude_hairer_paper = {"hairer_paper", 1, SOK3_METHOD_HAIRER_PAPER, 0,
                                                         hairer_paper_step};
const sok3_attitude_method sok3_attitude_rk4 = {"rk4", 4, SOK3_METHOD_RK4, 1, rk4_step};

const sok3_attitude_method *const sok3_attitude_methods[] = {
    &sok3_attitude_mrp_heun, &sok3_attitude_akw_cayley,   &sok3_attitude_akw_exp,      &sok3_attitude_buss,
    &sok3_attitude_buss_paper, &sok3_attitude_hairer, &sok3_attitude_hairer_paper, &sok3_attitude_rk4};
const size_t sok3_nattitude_methods = sizeof sok3_attitude_methods / sizeof sok3_attitude_methods[0];

const sok3_attitude_method *sok3_attitude_find(const char *name)
{
    if (!name) return NULL;
    for (size_t i = 0; i < sok3_nattitude_methods; ++i)
        if (strcmp(sok3_attitude_methods[i]->name, name) == 0) return sok3_attitude_methods[i];
    return NULL;
}

int sok3_attitude_step(const sok3_attitude_method *am, const sok3_model *m, sok3_attitude_workspace *w, double dt,
                       const double pi_n[3], const double pi_np1[3], sok3_attitude_state *st)
{
    if (!am || !am->step) return fail_(w, SOK3_EINVAL);
    return am->step(m, w, dt, pi_n, pi_np1, st);
}
