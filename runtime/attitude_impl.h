/* The attitude methods and the quaternion / MRP algebra of sok3/attitude.h for one real type;
 * included by attitude.c once per type after real_math.h (SOK3_R, SOK3_F(name), SOK3_MODEL, the libm
 * macros SOK3_SQRT, ...). All in one file so that the small algebra routines inline into the
 * steps. */

/* Finite: x - x is 0 for finite x and NaN for Inf and NaN (the kit never uses -ffast-math). */
#define FINITE(x) ((x) - (x) == 0)

/* All of v[0..n-1] finite: x * 0 is 0 for finite x and NaN for Inf and NaN, so the sum is 0 exactly
 * when every term is (one test, no overflow, whatever the magnitudes). */
static int SOK3_F(finite_n)(const SOK3_R *v, int n)
{
    SOK3_R z = 0;
    for (int i = 0; i < n; ++i) z += v[i] * 0;
    return z == 0;
}

SOK3_LANE_INLINE SOK3_R SOK3_F(dot3)(const SOK3_R a[3], const SOK3_R b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

SOK3_LANE_INLINE void SOK3_F(cross3)(const SOK3_R a[3], const SOK3_R b[3], SOK3_R c[3])
{
    const SOK3_R c0 = a[1] * b[2] - a[2] * b[1], c1 = a[2] * b[0] - a[0] * b[2], c2 = a[0] * b[1] - a[1] * b[0];
    c[0] = c0;
    c[1] = c1;
    c[2] = c2;
}

/* ---- quaternion and MRP algebra ---- */

/* p (x) q: inline for the batch's lanes, and sok3_quat_mul */
SOK3_LANE_INLINE void SOK3_F(quat_mul_)(const SOK3_R p[4], const SOK3_R q[4], SOK3_R out[4])
{
    const SOK3_R o0 = p[3] * q[0] + q[3] * p[0] + (p[1] * q[2] - p[2] * q[1]);
    const SOK3_R o1 = p[3] * q[1] + q[3] * p[1] + (p[2] * q[0] - p[0] * q[2]);
    const SOK3_R o2 = p[3] * q[2] + q[3] * p[2] + (p[0] * q[1] - p[1] * q[0]);
    const SOK3_R o3 = p[3] * q[3] - (p[0] * q[0] + p[1] * q[1] + p[2] * q[2]);
    out[0] = o0;
    out[1] = o1;
    out[2] = o2;
    out[3] = o3;
}

void SOK3_F(sok3_quat_mul)(const SOK3_R p[4], const SOK3_R q[4], SOK3_R out[4]) { SOK3_F(quat_mul_)(p, q, out); }

void SOK3_F(sok3_quat_to_matrix)(const SOK3_R q[4], SOK3_R r[9])
{
    const SOK3_R a = q[0], b = q[1], c = q[2], d = q[3];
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

SOK3_R SOK3_F(sok3_quat_distance)(const SOK3_R p[4], const SOK3_R q[4])
{
    SOK3_R m = 0, s = 0;
    for (int i = 0; i < 4; ++i) {
        m += (p[i] - q[i]) * (p[i] - q[i]);
        s += (p[i] + q[i]) * (p[i] + q[i]);
    }
    return SOK3_SQRT(m < s ? m : s);
}

/* The Taylor branch of sok3_quat_from_rotvec: cos h and sin(h)/h for h = |x|/2 through h^12.
 * The first omitted terms, h^14/14! and h^14/15!, stay below the unit round-off u = 2^-p (half an
 * ulp of cos h >= 0.9) while h^2 <= (14! 2^-p)^(1/7): 0.19217... for double (p = 53), the branch
 * taken for h^2 <= 3/16; 0.06466... for long double (p = 64), taken for h^2 <= 1/16; 5.0516e-4
 * for binary128 (p = 113), taken for h^2 <= 1/2048. */
#undef ROTVEC_TAYLOR_H2
#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE
#define ROTVEC_TAYLOR_H2 ((SOK3_R)3 / 16)
#elif SOK3_THIS_REAL == SOK3_REAL_LONG
#define ROTVEC_TAYLOR_H2 ((SOK3_R)1 / 16)
#else
#define ROTVEC_TAYLOR_H2 ((SOK3_R)1 / 2048)
#endif

/* The Taylor branch's cos h and sin(h)/h from h^2 (inline for the batch's lanes) */
SOK3_LANE_INLINE void SOK3_F(rotvec_taylor_)(SOK3_R h2, SOK3_R *c, SOK3_R *sinc)
{
    const SOK3_R one = 1; /* the coefficients 1/n! correctly rounded in the type */
    *c = 1 + h2 * (-one / 2 + h2 * (one / 24 + h2 * (-one / 720 +
                                                     h2 * (one / 40320 + h2 * (-one / 3628800 + h2 / 479001600)))));
    *sinc =
        1 + h2 * (-one / 6 +
                  h2 * (one / 120 + h2 * (-one / 5040 +
                                          h2 * (one / 362880 + h2 * (-one / 39916800 + h2 / (SOK3_R)6227020800)))));
}

void SOK3_F(sok3_quat_from_rotvec)(const SOK3_R x[3], SOK3_R r[4])
{
    const SOK3_R h2 = SOK3_F(dot3)(x, x) / 4;
    SOK3_R c, sinc;
    if (h2 <= ROTVEC_TAYLOR_H2) {
        SOK3_F(rotvec_taylor_)(h2, &c, &sinc);
    } else {
        const SOK3_R h = SOK3_SQRT(h2);
        c = SOK3_COS(h);
        sinc = SOK3_SIN(h) / h;
    }
    const SOK3_R f = sinc / 2, x0 = x[0], x1 = x[1], x2 = x[2];
    r[0] = f * x0;
    r[1] = f * x1;
    r[2] = f * x2;
    r[3] = c;
}

void SOK3_F(sok3_quat_from_cayley)(const SOK3_R w[3], SOK3_R r[4])
{
    const SOK3_R f = 1 / SOK3_SQRT(1 + SOK3_F(dot3)(w, w)), w0 = w[0], w1 = w[1], w2 = w[2];
    r[0] = f * w0;
    r[1] = f * w1;
    r[2] = f * w2;
    r[3] = f;
}

void SOK3_F(sok3_quat_from_mrp)(const SOK3_R s[3], SOK3_R q[4])
{
    const SOK3_R s2 = SOK3_F(dot3)(s, s), f = 1 / (1 + s2), s0 = s[0], s1 = s[1], sz = s[2];
    q[0] = 2 * s0 * f;
    q[1] = 2 * s1 * f;
    q[2] = 2 * sz * f;
    q[3] = (s2 - 1) * f;
}

SOK3_LANE_INLINE int SOK3_F(mrp_from_quat_)(const SOK3_R q[4], SOK3_R s[3])
{
    /* Both branches divide by 1 + |q4| >= 1: no cancellation. */
    const int sign = q[3] <= 0 ? 1 : -1;
    const SOK3_R f = (SOK3_R)sign / (1 + SOK3_FABS(q[3]));
    s[0] = f * q[0];
    s[1] = f * q[1];
    s[2] = f * q[2];
    return sign;
}

int SOK3_F(sok3_mrp_from_quat)(const SOK3_R q[4], SOK3_R s[3]) { return SOK3_F(mrp_from_quat_)(q, s); }

void SOK3_F(sok3_mrp_shadow)(const SOK3_R s[3], SOK3_R out[3])
{
    const SOK3_R f = -1 / SOK3_F(dot3)(s, s), s0 = s[0], s1 = s[1], s2 = s[2];
    out[0] = f * s0;
    out[1] = f * s1;
    out[2] = f * s2;
}

SOK3_R SOK3_F(sok3_mrp_angle)(const SOK3_R s[3]) { return 4 * SOK3_ATAN2(1, SOK3_SQRT(SOK3_F(dot3)(s, s))); }

/* ---- the attitude error angle (docs/MATH.md 1e) ----
 * 2 atan2(|v|, |w|) of d = conj(p) (x) q = (v, w), by the kit's own arctangent rather than libm's
 * (glibc's atan2 took 35-66 ns a call here, and a call does not vectorise): the quotient t =
 * min/max of |v|, |w| in [0, 1]; c = 0, 1/2 or 1 as t < 1/4, < 3/4 or not, u = (t - c)/(1 + t c)
 * (|u| <= 1/4); atan t = atan c + atan u (the addition formula, DLMF 4.24) with atan u by its
 * Maclaurin series (DLMF 4.24) through u^(2N+1); and pi/2 - atan t when |v| > |w|. The series is
 * cut where the first omitted term, |u|^(2N+3)/(2N+3) <= 2^-(4N+4) |u|/(2N+3), is below half an
 * ulp of u: N = 12 for double (2^-52/27 < 2^-54), 15 for long double (2^-64/33 < 2^-65), 27 for
 * binary128 (2^-112/57 < 2^-114). |v|'s squares are scaled by a power of two where they would
 * underflow or overflow. Error: within 4 ulps of the angle of the computed d
 * (tests/test_attitude.cpp, against CLN). A select of three constants, not a table: a table's
 * load by lane does not vectorise. */
#undef ATAN_N
#undef ANGLE_TINY
#undef ANGLE_HUGE
#undef ANGLE_UP
#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE
#define ATAN_N 12
#define ANGLE_TINY SOK3_K(0x1p-500) /* |v| below: its squares scaled up by ANGLE_UP; above ANGLE_HUGE down */
#define ANGLE_HUGE SOK3_K(0x1p+500)
#define ANGLE_UP SOK3_K(0x1p+600)
#else
#define ATAN_N (SOK3_THIS_REAL == SOK3_REAL_LONG ? 15 : 27)
#define ANGLE_TINY SOK3_K(0x1p-8000)
#define ANGLE_HUGE SOK3_K(0x1p+8000)
#define ANGLE_UP SOK3_K(0x1p+9000)
#endif

/* The angle of p to q (inline for the batch's lanes); NaN if a component of d is not finite. */
SOK3_LANE_INLINE SOK3_R SOK3_F(quat_angle_lane_)(const SOK3_R p[4], const SOK3_R q[4])
{
    const SOK3_R pc[4] = {-p[0], -p[1], -p[2], p[3]};
    SOK3_R d[4];
    SOK3_F(quat_mul_)(pc, q, d);
    /* |v| with its squares scaled by a power of two when they would underflow or overflow */
    const SOK3_R a0 = SOK3_FABS(d[0]), a1 = SOK3_FABS(d[1]), a2 = SOK3_FABS(d[2]);
    const SOK3_R m01 = a0 > a1 ? a0 : a1, m = m01 > a2 ? m01 : a2;
    const SOK3_R sc = m < ANGLE_TINY ? ANGLE_UP : m > ANGLE_HUGE ? 1 / ANGLE_UP : 1;
    const SOK3_R v0 = d[0] * sc, v1 = d[1] * sc, v2 = d[2] * sc;
    const SOK3_R y = SOK3_SQRT(v0 * v0 + v1 * v1 + v2 * v2) * (1 / sc), x = SOK3_FABS(d[3]);
    const SOK3_R bad = (y - y) + (x - x); /* 0, or NaN when y or x is not finite */
    const int big = y > x;
    const SOK3_R num = big ? x : y, den = big ? y : x, one = 1;
    const SOK3_R t = num / (den == 0 ? 1 : den); /* in [0, 1]; 0 when d = 0 */
    const SOK3_R c = t < one / 4 ? 0 : t < (SOK3_R)3 / 4 ? one / 2 : 1;
    const SOK3_R atan_c = t < one / 4 ? 0
                          : t < (SOK3_R)3 / 4 ? SOK3_K(0.4636476090008061162142562314612144020285370542861)
                                              : SOK3_K(0.7853981633974483096156608458198757210492923498438); /* pi/4 */
    const SOK3_R u = (t - c) / (1 + t * c), z = u * u;
    SOK3_R sum = (ATAN_N % 2 ? -one : one) / (2 * ATAN_N + 1);
    SOK3_UNROLL_ALL
    for (int n = ATAN_N - 1; n >= 0; --n) sum = (n % 2 ? -one : one) / (SOK3_R)(2 * n + 1) + z * sum;
    const SOK3_R a = atan_c + u * sum;
    const SOK3_R h = SOK3_K(1.5707963267948966192313216916397514420985846996876); /* pi/2 */
    return 2 * (big ? h - a : a) + bad;
}

SOK3_R SOK3_F(sok3_quat_angle)(const SOK3_R p[4], const SOK3_R q[4]) { return SOK3_F(quat_angle_lane_)(p, q); }

SOK3_BATCH_CLONES void SOK3_F(sok3_quat_angle_batch)(const SOK3_R p[4], const SOK3_R (*restrict q)[SOK3_BATCH_LANES],
                                                     SOK3_R *restrict out)
{
    const SOK3_R pl[4] = {p[0], p[1], p[2], p[3]};
    for (int l = 0; l < SOK3_BATCH_LANES; ++l) {
        const SOK3_R ql[4] = {q[0][l], q[1][l], q[2][l], q[3][l]};
        out[l] = SOK3_F(quat_angle_lane_)(pl, ql);
    }
}

/* ---- the common part of every step ---- */

/* The kernels each method calls: the last column of sok3/methods.def, as needs_<name>. */
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) static const unsigned SOK3_F(needs_##name) = (kernels);
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD

/* Whether m has every kernel of the SOK3_NEEDS_* bits in needs (sok3/kernels.def). */
static int SOK3_F(has_kernels_)(const SOK3_MODEL *m, unsigned needs)
{
    return !needs || (SOK3_F(sok3_model_kernels)(m) & needs) == needs;
}

void SOK3_F(sok3_attitude_workspace_init)(SOK3_F(sok3_attitude_workspace) *w)
{
    if (!w) return;
#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE
    w->tol = 1e-15;
#else
    w->tol = 4 * SOK3_EPS; /* as double's 1e-15 = 4.5 DBL_EPSILON: the type's round-off */
#endif
    w->max_iter = 50;
    w->unit_tol = (SOK3_R)1 / 100000000; /* 1e-8 */
    w->steps = 0;
    w->switches = 0;
    w->iterations = 0;
    w->failures = 0;
    w->last_iterations = 0;
    w->exact_tol = 4096 * SOK3_EPS;
    w->exact_system = NULL;
    w->exact_method = 0;
    w->exact_dt = 0;
    w->exact_setups = 0;
}

int SOK3_F(sok3_attitude_init)(SOK3_F(sok3_attitude_state) *st, const SOK3_R q0[4])
{
    if (!st || !q0 || !SOK3_F(finite_n)(q0, 4)) return SOK3_EINVAL;
    const SOK3_R n = SOK3_SQRT(q0[0] * q0[0] + q0[1] * q0[1] + q0[2] * q0[2] + q0[3] * q0[3]);
    if (!(n > 0) || !FINITE(n)) return SOK3_EINVAL;
    SOK3_F(sok3_attitude_state) t;
    for (int i = 0; i < 4; ++i) t.q[i] = q0[i] / n;
    SOK3_F(sok3_mrp_from_quat)(t.q, t.s);
    for (int i = 0; i < 3; ++i) t.s[i] += 0; /* -0 (the shadow of the identity) prints as 0 */
    *st = t;
    return SOK3_OK;
}

/* Arguments, the kernels `needs` (needs_<method>) and settings; the unit quaternion; for the MRP
 * methods (sign != NULL) the s of the state (finite, |s| <= 1 + unit_tol, the attitude of q) and
 * *sign with q = sign quat_from_mrp(s); finally dt and the momenta. */
static int SOK3_F(check_)(const SOK3_SYSTEM *sys, const SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                          const SOK3_R pi_n[3], const SOK3_R pi_np1[3], const SOK3_F(sok3_attitude_state) *st,
                          unsigned needs, int *sign)
{
    if (!sys || !w || !pi_n || !pi_np1 || !st) return SOK3_EINVAL;
    if (!SOK3_F(has_kernels_)(sys->model, needs)) return SOK3_EINVAL;
    if (sys->model->npar && !sys->par) return SOK3_EINVAL;
    if (!(w->tol > 0) || w->max_iter < 1 || !(w->unit_tol > 0 && w->unit_tol < 1)) return SOK3_EINVAL;
    const SOK3_R *q = st->q;
    const SOK3_R n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (!(SOK3_FABS(n2 - 1) <= 2 * w->unit_tol)) return SOK3_EINVAL; /* | |q| - 1 | <~ unit_tol; NaN fails */
    if (sign) {
        SOK3_R qs[4];
        if (!SOK3_F(finite_n)(st->s, 3) || !(SOK3_F(dot3)(st->s, st->s) <= 1 + 2 * w->unit_tol)) return SOK3_EINVAL;
        SOK3_F(sok3_quat_from_mrp)(st->s, qs);
        if (!(SOK3_F(sok3_quat_distance)(q, qs) <= w->unit_tol)) return SOK3_EINVAL;
        *sign = q[0] * qs[0] + q[1] * qs[1] + q[2] * qs[2] + q[3] * qs[3] >= 0 ? 1 : -1;
    }
    if (!FINITE(dt) || !SOK3_F(finite_n)(pi_n, 3) || !SOK3_F(finite_n)(pi_np1, 3)) return SOK3_ENONFINITE;
    return SOK3_OK;
}

static int SOK3_F(omega_)(const SOK3_SYSTEM *sys, const SOK3_R pi[3], SOK3_R om[3])
{
    sys->model->omega(sys->par, pi, om);
    return SOK3_F(finite_n)(om, 3) ? SOK3_OK : SOK3_ENONFINITE;
}

static int SOK3_F(fail_)(SOK3_F(sok3_attitude_workspace) *w, int rc)
{
    if (w) w->failures += 1;
    return rc;
}

/* Commit a new quaternion (quaternion methods): s follows. */
static int SOK3_F(commit_q_)(SOK3_F(sok3_attitude_workspace) *w, SOK3_F(sok3_attitude_state) *st, const SOK3_R q[4],
                             int iterations)
{
    if (!SOK3_F(finite_n)(q, 4)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    memcpy(st->q, q, sizeof st->q);
    SOK3_F(sok3_mrp_from_quat)(st->q, st->s);
    w->steps += 1;
    w->iterations += (unsigned long)iterations;
    w->last_iterations = iterations;
    return SOK3_OK;
}

/* Commit a new s (MRP methods): switch to the shadow set if |s| > 1; q = sign quat_from_mrp(s)
 * with the sign flipped at a switch, so that q stays continuous (quat_from_mrp of the shadow is
 * -quat_from_mrp(s)). */
static int SOK3_F(commit_s_)(SOK3_F(sok3_attitude_workspace) *w, SOK3_F(sok3_attitude_state) *st,
                             const SOK3_R snew[3], int sign)
{
    SOK3_R s[3] = {snew[0], snew[1], snew[2]}, q[4];
    int switched = 0;
    if (!SOK3_F(finite_n)(s, 3)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    if (SOK3_F(dot3)(s, s) > 1) {
        SOK3_F(sok3_mrp_shadow)(s, s);
        sign = -sign;
        switched = 1;
    }
    SOK3_F(sok3_quat_from_mrp)(s, q);
    for (int i = 0; i < 4; ++i) q[i] *= sign;
    if (!SOK3_F(finite_n)(s, 3) || !SOK3_F(finite_n)(q, 4)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    memcpy(st->s, s, sizeof st->s);
    memcpy(st->q, q, sizeof st->q);
    w->steps += 1;
    w->switches += (unsigned long)switched;
    w->last_iterations = 0;
    return SOK3_OK;
}

/* ---- Method I: MRP ---- */

static int SOK3_F(mrp_rate_)(const SOK3_SYSTEM *sys, const SOK3_R s[3], const SOK3_R om[3], SOK3_R sdot[3])
{
    sys->model->mrp_rate(sys->par, s, om, sdot);
    return SOK3_F(finite_n)(sdot, 3);
}

static int SOK3_F(mrp_heun_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                 const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    int sign = 1, rc = SOK3_F(check_)(sys, w, dt, pi_n, pi_np1, st, SOK3_F(needs_mrp_heun), &sign);
    SOK3_R om0[3], om1[3], k1[3], k2[3], sp[3], s1[3];
    if (rc) return SOK3_F(fail_)(w, rc);
    if ((rc = SOK3_F(omega_)(sys, pi_n, om0)) || (rc = SOK3_F(omega_)(sys, pi_np1, om1))) return SOK3_F(fail_)(w, rc);
    if (!SOK3_F(mrp_rate_)(sys, st->s, om0, k1)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) sp[i] = st->s[i] + dt * k1[i];
    if (!SOK3_F(mrp_rate_)(sys, sp, om1, k2)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) s1[i] = st->s[i] + dt / 2 * (k1[i] + k2[i]);
    return SOK3_F(commit_s_)(w, st, s1, sign);
}

/* RK4 on s_dot = B(s) Omega(t). Omega(t_n + dt/2) = I^-1 Pi_m with Pi_m the cubic Hermite
 * interpolant at the midpoint, (Pi_n + Pi_{n+1})/2 + dt/8 (Pi_dot_n - Pi_dot_{n+1}): its error
 * is O(dt^4), so the stages keep the method's order 4 (the linear interpolant would cut it to 2). */
static int SOK3_F(rk4_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt, const SOK3_R pi_n[3],
                            const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    int sign = 1, rc = SOK3_F(check_)(sys, w, dt, pi_n, pi_np1, st, SOK3_F(needs_rk4), &sign);
    SOK3_R om0[3], om1[3], omm[3], d0[3], d1[3], pim[3], k1[3], k2[3], k3[3], k4[3], y[3], s1[3];
    if (rc) return SOK3_F(fail_)(w, rc);
    const SOK3_R *s = st->s; /* after the check: st may be NULL before it */
    sys->model->rhs(sys->par, pi_n, d0);
    sys->model->rhs(sys->par, pi_np1, d1);
    for (int i = 0; i < 3; ++i) pim[i] = (pi_n[i] + pi_np1[i]) / 2 + dt / 8 * (d0[i] - d1[i]);
    if (!SOK3_F(finite_n)(pim, 3)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    if ((rc = SOK3_F(omega_)(sys, pi_n, om0)) || (rc = SOK3_F(omega_)(sys, pi_np1, om1)) ||
        (rc = SOK3_F(omega_)(sys, pim, omm)))
        return SOK3_F(fail_)(w, rc);
    if (!SOK3_F(mrp_rate_)(sys, s, om0, k1)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) y[i] = s[i] + dt / 2 * k1[i];
    if (!SOK3_F(mrp_rate_)(sys, y, omm, k2)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) y[i] = s[i] + dt / 2 * k2[i];
    if (!SOK3_F(mrp_rate_)(sys, y, omm, k3)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) y[i] = s[i] + dt * k3[i];
    if (!SOK3_F(mrp_rate_)(sys, y, om1, k4)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    for (int i = 0; i < 3; ++i) s1[i] = s[i] + dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return SOK3_F(commit_s_)(w, st, s1, sign);
}

/* ---- Method II: Austin-Krishnaprasad-Wang ---- */

static int SOK3_F(omega_mid_)(const SOK3_SYSTEM *sys, const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_R om[3])
{
    SOK3_R om0[3], om1[3];
    int rc;
    if ((rc = SOK3_F(omega_)(sys, pi_n, om0)) || (rc = SOK3_F(omega_)(sys, pi_np1, om1))) return rc;
    for (int i = 0; i < 3; ++i) om[i] = (om0[i] + om1[i]) / 2;
    return SOK3_OK;
}

static int SOK3_F(akw_cayley_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                   const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    int rc = SOK3_F(check_)(sys, w, dt, pi_n, pi_np1, st, SOK3_F(needs_akw_cayley), NULL);
    SOK3_R om[3], x[3], r[4], q[4];
    if (rc || (rc = SOK3_F(omega_mid_)(sys, pi_n, pi_np1, om))) return SOK3_F(fail_)(w, rc);
    for (int i = 0; i < 3; ++i) x[i] = dt / 2 * om[i];
    SOK3_F(sok3_quat_from_cayley)(x, r);
    SOK3_F(sok3_quat_mul)(st->q, r, q);
    return SOK3_F(commit_q_)(w, st, q, 0);
}

static int SOK3_F(akw_exp_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    int rc = SOK3_F(check_)(sys, w, dt, pi_n, pi_np1, st, SOK3_F(needs_akw_exp), NULL);
    SOK3_R om[3], x[3], r[4], q[4];
    if (rc || (rc = SOK3_F(omega_mid_)(sys, pi_n, pi_np1, om))) return SOK3_F(fail_)(w, rc);
    for (int i = 0; i < 3; ++i) x[i] = dt * om[i];
    SOK3_F(sok3_quat_from_rotvec)(x, r);
    SOK3_F(sok3_quat_mul)(st->q, r, q);
    return SOK3_F(commit_q_)(w, st, q, 0);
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

static int SOK3_F(buss_)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt, const SOK3_R pi_n[3],
                         const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st, int paper, unsigned needs)
{
    int rc = SOK3_F(check_)(sys, w, dt, pi_n, pi_np1, st, needs, NULL);
    SOK3_R om[3], omd[3], c[3], x[3], r[4], q[4];
    if (rc || (rc = SOK3_F(omega_)(sys, pi_n, om))) return SOK3_F(fail_)(w, rc);
    if (paper) { /* line 4 as printed: I^-1 (Pi x I^-1 Pi), the torque left out */
        SOK3_F(cross3)(pi_n, om, c);
        sys->model->omega(sys->par, c, omd);
    } else {
        sys->model->omega_dot(sys->par, pi_n, omd);
    }
    if (!SOK3_F(finite_n)(omd, 3)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    SOK3_F(cross3)(omd, om, c);
    for (int i = 0; i < 3; ++i) x[i] = dt * (om[i] + dt / 2 * omd[i] + dt * dt / 12 * c[i]);
    SOK3_F(sok3_quat_from_rotvec)(x, r);
    SOK3_F(sok3_quat_mul)(st->q, r, q);
    return SOK3_F(commit_q_)(w, st, q, 0);
}

static int SOK3_F(buss_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt, const SOK3_R pi_n[3],
                             const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    return SOK3_F(buss_)(sys, w, dt, pi_n, pi_np1, st, 0, SOK3_F(needs_buss));
}

static int SOK3_F(buss_paper_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                   const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    return SOK3_F(buss_)(sys, w, dt, pi_n, pi_np1, st, 1, SOK3_F(needs_buss_paper));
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
static int SOK3_F(hairer_)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt, const SOK3_R pi_n[3],
                           const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st, int paper, unsigned needs)
{
    int rc = SOK3_F(check_)(sys, w, dt, pi_n, pi_np1, st, needs, NULL);
    SOK3_R om0[3], om1[3], a[4], b[4], phi[4], y[4], mu = 0;
    if (rc || (rc = SOK3_F(omega_)(sys, pi_n, om0)) || (!paper && (rc = SOK3_F(omega_)(sys, pi_np1, om1))))
        return SOK3_F(fail_)(w, rc);
    const SOK3_R *q = st->q; /* after the check: st may be NULL before it */
    if (paper) memcpy(om1, om0, sizeof om1);
    const SOK3_R fb = 1 / (1 + dt * dt / 16 * SOK3_F(dot3)(om1, om1));
    for (int i = 0; i < 3; ++i) {
        a[i] = dt / 4 * om0[i];
        b[i] = dt / 4 * om1[i] * fb;
    }
    a[3] = 1;
    b[3] = fb;
    SOK3_F(sok3_quat_mul)(q, a, phi);
    SOK3_F(sok3_quat_mul)(phi, b, phi);
    memcpy(y, phi, sizeof y);
    const SOK3_R qq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    int it;
    rc = SOK3_ENOCONV;
    for (it = 1; it <= w->max_iter; ++it) {
        SOK3_R f1[4], f2 = -1, qf = 0, n;
        for (int i = 0; i < 4; ++i) {
            f1[i] = y[i] - (1 + 2 * mu) * phi[i] - 2 * mu * y[i];
            f2 += y[i] * y[i];
            qf += q[i] * f1[i];
        }
        const SOK3_R dmu = (2 * qf - f2) / (8 * qq);
        n = SOK3_FABS(dmu);
        for (int i = 0; i < 4; ++i) {
            const SOK3_R dy = -f1[i] + 4 * q[i] * dmu;
            y[i] += dy;
            if (!(SOK3_FABS(dy) <= n)) n = SOK3_FABS(dy); /* NaN propagates */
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
    if (rc) return SOK3_F(fail_)(w, rc);
    return SOK3_F(commit_q_)(w, st, y, it);
}

static int SOK3_F(hairer_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                               const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    return SOK3_F(hairer_)(sys, w, dt, pi_n, pi_np1, st, 0, SOK3_F(needs_hairer));
}

static int SOK3_F(hairer_paper_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                     const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    return SOK3_F(hairer_)(sys, w, dt, pi_n, pi_np1, st, 1, SOK3_F(needs_hairer_paper));
}

/* ---- Magnus-4 and Magnus-6 driven by the exact momentum (docs/MATH.md 2c; EXACT_FLOW.md 4) ----
 *
 * q' = 1/2 q (x) (Omega(t), 0) with Omega = I^-1 Pi(t) and Pi(t) the exact flow through Pi_n (the
 * step's Pi_{n+1} is not used: the method needs Pi inside the step), at the Gauss nodes
 * t_n + c_i dt; q_{n+1} = q_n (x) quat(exp(hat theta)) with theta the Magnus-4 or Magnus-6 sum
 * below. The orbit is kept in the workspace: the elliptic orbit through a momentum is fixed by its
 * level set (A, B of sok3/exact.h) and the sign of Pi_p, its point by sn, cn, dn = Pi_o / alpha,
 * Pi_q / gamma, Pi_p / delta. So a step whose system, dt and method are those of the set-up, and
 * whose Pi_n has A and B within exact_tol (relative to A) and Pi_p of the same sign, takes its
 * point from Pi_n and reaches each node by one addition step with sn, cn, dn(c_i lambda dt)
 * computed at set-up; any other step sets the orbit up from Pi_n (about 0.5 us; every step for
 * the orbits that are not elliptic). Driven by a method that keeps H and K (the exact flow,
 * Lewis-Simo) every step continues. An orbit that blows up fails with SOK3_EBLOWUP. */

/* The Gauss nodes c_i on [0, 1]: two (Magnus-4), three (Magnus-6). */
#define SQRT3_ SOK3_K(1.732050807568877293527446341505872366943e+0)
#define SQRT15_ SOK3_K(3.872983346207416885179265399782399610833e+0)

/* Magnus-4 (two nodes, w1, w2 = Omega there): theta = dt/2 (w1 + w2) + sqrt(3)/12 dt^2 (w1 x w2).
 * For this right-multiplied equation (A' = A hat(Omega)) the Magnus series is -Omega_left[-A] of
 * the textbook left-multiplied one: the terms with an even number of factors change sign. With
 * the textbook sign of the commutator the order drops to 2 (the tests check the order). */
SOK3_LANE_INLINE void SOK3_F(magnus4_theta_)(SOK3_R dt, const SOK3_R w[3][3], SOK3_R th[3])
{
    SOK3_R x[3];
    SOK3_F(cross3)(w[0], w[1], x);
    for (int i = 0; i < 3; ++i) th[i] = dt / 2 * (w[0][i] + w[1][i]) + SQRT3_ / 12 * dt * dt * x[i];
}

/* Magnus-6 in the form of Blanes, Casas and Ros (BIT 40 (2000) 434; Blanes, Casas, Oteo, Ros,
 * Phys. Rep. 470 (2009) 151, section 5.4) for Y' = A(t) Y with A_i = A(t_n + c_i dt):
 *   a1 = dt A2,  a2 = sqrt(15) dt/3 (A3 - A1),  a3 = 10 dt/3 (A3 - 2 A2 + A1),
 *   C1 = [a1, a2],  C2 = -1/60 [a1, 2 a3 + C1],
 *   Omega = a1 + a3/12 + 1/240 [-20 a1 - a3 + C1, a2 + C2],
 * evaluated in so(3) ([hat x, hat y] = hat(x cross y)) with A_i = hat(-w_i) and theta = -Omega (the
 * right-multiplied equation, as above). */
SOK3_LANE_INLINE void SOK3_F(magnus6_theta_)(SOK3_R dt, const SOK3_R w[3][3], SOK3_R th[3])
{
    SOK3_R a1[3], a2[3], a3[3], c1[3], c2[3], x[3], y[3], z[3];
    for (int i = 0; i < 3; ++i) {
        a1[i] = -dt * w[1][i];
        a2[i] = -SQRT15_ * dt / 3 * (w[2][i] - w[0][i]);
        a3[i] = -10 * dt / 3 * (w[2][i] - 2 * w[1][i] + w[0][i]);
    }
    SOK3_F(cross3)(a1, a2, c1);
    for (int i = 0; i < 3; ++i) x[i] = 2 * a3[i] + c1[i];
    SOK3_F(cross3)(a1, x, c2);
    for (int i = 0; i < 3; ++i) {
        c2[i] = -c2[i] / 60;
        x[i] = -20 * a1[i] - a3[i] + c1[i];
        y[i] = a2[i] + c2[i];
    }
    SOK3_F(cross3)(x, y, z);
    for (int i = 0; i < 3; ++i) th[i] = -(a1[i] + a3[i] / 12 + z[i] / 240);
}

/* Whether pi lies on the elliptic orbit orb (its A, B within tol A, Pi_p of delta's sign; NaN
 * fails), and then its sn, cn, dn there. */
/* ib: 1/|b| on the orbit's axes o, p, q; ia: 1/alpha, 1/gamma, 1/delta (products, not quotients:
 * the batch gathers the reciprocals once, and the scalar step forms the same ones); & not &&: no
 * branch in the batch's lanes. */
SOK3_LANE_INLINE int SOK3_F(on_orbit_lane_)(SOK3_R po, SOK3_R pp, SOK3_R pq, const SOK3_R ib[3], SOK3_R A, SOK3_R B,
                                            SOK3_R tol, const SOK3_R ia[3], SOK3_R v[3])
{
    const SOK3_R wo = po * po * ib[0], wp = pp * pp * ib[1], wq = pq * pq * ib[2];
    v[0] = po * ia[0];
    v[1] = pq * ia[1];
    v[2] = pp * ia[2];
    return (SOK3_FABS(wo + wp - A) <= tol * A) & (SOK3_FABS(wo + wq - B) <= tol * A) & ((pp < 0) == (ia[2] < 0));
}

static int SOK3_F(on_orbit_)(const SOK3_F(sok3_exact_orbit) *orb, const SOK3_R pi[3], SOK3_R tol, SOK3_R v[3])
{
    SOK3_R at[3];
    const SOK3_R ib[3] = {1 / SOK3_FABS(orb->b[orb->o]), 1 / SOK3_FABS(orb->b[orb->p]), 1 / SOK3_FABS(orb->b[orb->q])};
    const SOK3_R ia[3] = {1 / orb->alpha, 1 / orb->gamma, 1 / orb->delta};
    if (!SOK3_F(on_orbit_lane_)(pi[orb->o], pi[orb->p], pi[orb->q], ib, orb->A, orb->B, tol, ia, at))
        return 0;
    memcpy(v, at, sizeof at);
    return 1;
}

static int SOK3_F(magnus_core_)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                const SOK3_R pi_n[3], SOK3_F(sok3_attitude_state) *st, unsigned method, int reuse,
                                SOK3_R at[3]);

static int SOK3_F(magnus_)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt, const SOK3_R pi_n[3],
                           const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st, unsigned needs, unsigned method)
{
    const SOK3_F(sok3_exact_orbit) *orb = w ? &w->exact_orbit : NULL;
    SOK3_R at[3] = {0, 0, 0};
    /* the set-up checked the system's kernels: a step that continues it does not again */
    const int reuse = w && w->exact_system == (const void *)sys && sys && pi_n && w->exact_method == method &&
                      w->exact_dt == dt && SOK3_F(on_orbit_)(orb, pi_n, w->exact_tol, at);
    int rc = SOK3_F(check_)(sys, w, dt, pi_n, pi_np1, st, reuse ? 0 : needs, NULL);
    if (!rc && !(w->exact_tol >= 0)) rc = SOK3_EINVAL;
    if (rc) return SOK3_F(fail_)(w, rc);
    return SOK3_F(magnus_core_)(sys, w, dt, pi_n, st, method, reuse, at);
}

/* The step after its checks: reuse and at as magnus_ found them. */
static int SOK3_F(magnus_core_)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                const SOK3_R pi_n[3], SOK3_F(sok3_attitude_state) *st, unsigned method, int reuse,
                                SOK3_R at[3])
{
    const SOK3_F(sok3_exact_orbit) *orb = &w->exact_orbit;
    int rc;
    const int six = method == SOK3_METHOD_MAGNUS6, nodes = six ? 3 : 2;
    const SOK3_R c6[3] = {(5 - SQRT15_) / 10, (SOK3_R)1 / 2, (5 + SQRT15_) / 10};
    const SOK3_R c4[3] = {(3 - SQRT3_) / 6, (3 + SQRT3_) / 6, 0};
    const SOK3_R *c = six ? c6 : c4;
    SOK3_F(sok3_exact_orbit) fresh;
    SOK3_R fresh_node[3][3];
    const SOK3_R(*node)[3] = (const SOK3_R(*)[3])w->exact_node;
    if (!reuse) {
        if ((rc = SOK3_F(sok3_exact_orbit_init)(&fresh, sys, pi_n))) return SOK3_F(fail_)(w, rc);
        memset(fresh_node, 0, sizeof fresh_node);
        if (fresh.kind == SOK3_ORBIT_ELLIPTIC || fresh.kind == SOK3_ORBIT_SEPARATRIX) {
            for (int i = 0; i < nodes; ++i)
                SOK3_F(sok3_jacobi_at)(c[i] * fresh.lambda * dt, &fresh.jp, &fresh_node[i][0], &fresh_node[i][1],
                                       &fresh_node[i][2]);
            at[0] = pi_n[fresh.o] / fresh.alpha;
            at[1] = pi_n[fresh.q] / fresh.gamma;
            at[2] = pi_n[fresh.p] / fresh.delta;
        }
        orb = &fresh;
        node = (const SOK3_R(*)[3])fresh_node;
    }
    const int jacobi = orb->kind == SOK3_ORBIT_ELLIPTIC || orb->kind == SOK3_ORBIT_SEPARATRIX;
    SOK3_R om[3][3], th[3], r[4], q[4];
    for (int i = 0; i < nodes; ++i) {
        SOK3_R p[3];
        if (jacobi) {
            SOK3_R v[3];
            SOK3_F(exact_add_)(orb, at, node[i], v);
            p[orb->o] = orb->alpha * v[0];
            p[orb->q] = orb->gamma * v[1];
            p[orb->p] = orb->delta * v[2];
        } else {
            SOK3_F(sok3_exact_orbit_at)(orb, c[i] * dt, p); /* set up from pi_n at this step */
        }
        sys->model->omega(sys->par, p, om[i]); /* a non-finite Omega makes q non-finite: tested there */
    }
    if (six) SOK3_F(magnus6_theta_)(dt, (const SOK3_R(*)[3])om, th);
    else SOK3_F(magnus4_theta_)(dt, (const SOK3_R(*)[3])om, th);
    SOK3_F(sok3_quat_from_rotvec)(th, r);
    SOK3_F(sok3_quat_mul)(st->q, r, q);
    if (!SOK3_F(finite_n)(q, 4)) return SOK3_F(fail_)(w, SOK3_ENONFINITE);
    if (!reuse) { /* kept for the next steps: only an elliptic orbit is continued */
        w->exact_orbit = fresh;
        memcpy(w->exact_node, fresh_node, sizeof fresh_node);
        w->exact_system = jacobi ? (const void *)sys : NULL;
        w->exact_method = method;
        w->exact_dt = dt;
        w->exact_setups += 1;
    }
    return SOK3_F(commit_q_)(w, st, q, 0);
}

static int SOK3_F(magnus4_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    return SOK3_F(magnus_)(sys, w, dt, pi_n, pi_np1, st, SOK3_F(needs_magnus4), SOK3_METHOD_MAGNUS4);
}

static int SOK3_F(magnus6_step)(const SOK3_SYSTEM *sys, SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt,
                                const SOK3_R pi_n[3], const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    return SOK3_F(magnus_)(sys, w, dt, pi_n, pi_np1, st, SOK3_F(needs_magnus6), SOK3_METHOD_MAGNUS6);
}

#undef SQRT3_
#undef SQRT15_

/* ---- descriptors, from sok3/methods.def: each method's step is <name>_step ---- */

#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) \
    const SOK3_F(sok3_attitude_method) SOK3_F(sok3_attitude_##name) = {#name,      order, SOK3_METHOD_##NAME, mrp, \
                                                                       SOK3_F(name##_step), (kernels), symmetric};
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD

const SOK3_F(sok3_attitude_method) *const SOK3_F(sok3_attitude_methods)[] = {
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) &SOK3_F(sok3_attitude_##name),
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD
};
const size_t SOK3_F(sok3_nattitude_methods) = sizeof SOK3_F(sok3_attitude_methods) /
                                              sizeof SOK3_F(sok3_attitude_methods)[0];

const SOK3_F(sok3_attitude_method) *SOK3_F(sok3_attitude_find)(const char *name)
{
    if (!name) return NULL;
    for (size_t i = 0; i < SOK3_F(sok3_nattitude_methods); ++i)
        if (strcmp(SOK3_F(sok3_attitude_methods)[i]->name, name) == 0) return SOK3_F(sok3_attitude_methods)[i];
    return NULL;
}

int SOK3_F(sok3_attitude_step)(const SOK3_F(sok3_attitude_method) *am, const SOK3_SYSTEM *sys,
                               SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt, const SOK3_R pi_n[3],
                               const SOK3_R pi_np1[3], SOK3_F(sok3_attitude_state) *st)
{
    if (!am || !am->step) return SOK3_F(fail_)(w, SOK3_EINVAL);
    return am->step(sys, w, dt, pi_n, pi_np1, st);
}

int SOK3_F(sok3_attitude_walk)(const SOK3_F(sok3_attitude_method) *am, const SOK3_SYSTEM *sys,
                               SOK3_F(sok3_attitude_workspace) *w, SOK3_R dt, long nsteps, const SOK3_R (*pi)[3],
                               SOK3_F(sok3_attitude_state) *st, SOK3_R (*q)[4])
{
    if (!am || !am->step || nsteps < 0 || (nsteps && !pi)) return SOK3_F(fail_)(w, SOK3_EINVAL);
    const unsigned magnus = am->method & (SOK3_METHOD_MAGNUS4 | SOK3_METHOD_MAGNUS6);
    for (long k = 0; k < nsteps; ++k) {
        SOK3_R at[3];
        int rc;
        /* a Magnus step that continues its orbit skips the checks it passed at the set-up (its q is
         * the last step's, unit; an on-orbit Pi_n is finite): the same operations, the same bits */
        if (magnus && k > 0 && w->exact_system == (const void *)sys && w->exact_method == magnus && w->exact_dt == dt &&
            SOK3_F(on_orbit_)(&w->exact_orbit, pi[k], w->exact_tol, at))
            rc = SOK3_F(magnus_core_)(sys, w, dt, pi[k], st, magnus, 1, at);
        else
            rc = am->step(sys, w, dt, pi[k], pi[k + 1], st);
        if (rc) return rc;
        if (q) memcpy(q[k], st->q, sizeof st->q);
    }
    return SOK3_OK;
}


/* ---- the batch: SOK3_BATCH_LANES attitudes walked together (sok3/attitude.h) ---- */

#undef BL_
#define BL_ SOK3_BATCH_LANES

/* The Magnus orbits of the lanes side by side (lane-minor), gathered from each lane's workspace
 * when it continues one: m, mc, alpha, gamma, delta, |b| on the axes o, p, q, A, B, exact_tol, the
 * axes, and sn/cn/dn of the nodes' offsets. A lane not gathered holds harmless values (1, 0).
 * uniform: every gathered lane has the same axes (an ensemble's usual case), uo, uq, up: theirs;
 * then Pi's components are read and stored without a select (magnus_nodes_). */
typedef struct SOK3_F(magnus_lanes_) {
    SOK3_R m[BL_], mc[BL_], al[BL_], ga[BL_], de[BL_], ib[3][BL_], ia[3][BL_], A[BL_], B[BL_], tol[BL_];
    int o[BL_], p[BL_], q[BL_];
    SOK3_R node[3][3][BL_];
    int uniform, uo, uq, up;
} SOK3_F(magnus_lanes_);

static void SOK3_F(magnus_gather_)(SOK3_F(magnus_lanes_) * g, int l, const SOK3_F(sok3_attitude_workspace) * w)
{
    const SOK3_F(sok3_exact_orbit) *o = w ? &w->exact_orbit : NULL;
    g->m[l] = o ? o->m : 0;
    g->mc[l] = o ? o->mc : 1;
    g->al[l] = o ? o->alpha : 1;
    g->ga[l] = o ? o->gamma : 1;
    g->de[l] = o ? o->delta : 1;
    g->ib[0][l] = o ? 1 / SOK3_FABS(o->b[o->o]) : 1; /* as on_orbit_ forms them */
    g->ib[1][l] = o ? 1 / SOK3_FABS(o->b[o->p]) : 1;
    g->ib[2][l] = o ? 1 / SOK3_FABS(o->b[o->q]) : 1;
    g->ia[0][l] = o ? 1 / o->alpha : 1;
    g->ia[1][l] = o ? 1 / o->gamma : 1;
    g->ia[2][l] = o ? 1 / o->delta : 1;
    g->A[l] = o ? o->A : 1;
    g->B[l] = o ? o->B : 1;
    g->tol[l] = w ? w->exact_tol : 0;
    g->o[l] = o ? o->o : 0;
    g->p[l] = o ? o->p : 1;
    g->q[l] = o ? o->q : 2;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) g->node[i][j][l] = w ? w->exact_node[i][j] : (j == 0 ? 0 : 1);
}

/* g->uniform and its axes, over the lanes that continue an orbit (cont[l]) */
static void SOK3_F(magnus_axes_)(SOK3_F(magnus_lanes_) * g, const int *cont)
{
    g->uniform = 1, g->uo = 0, g->uq = 2, g->up = 1;
    int first = 1;
    for (int l = 0; l < BL_; ++l) {
        if (!cont[l]) continue;
        if (first) g->uo = g->o[l], g->uq = g->q[l], g->up = g->p[l], first = 0;
        else if (g->o[l] != g->uo || g->q[l] != g->uq) g->uniform = 0;
    }
}

/* The vector kernels of a batch walk (GCC vectorises the lane loops: selects, no branches; one
 * clone per vector width): the same expressions as magnus_core_'s, lane by lane, so the same bits.
 * They run over a block of up to MB_ steps at once: the nodes, Omega and theta of one step do not
 * depend on the attitude, so a block's steps are independent work for the processor (one step's
 * chain of divisions and square roots alone leaves it waiting); only q (x) r is a chain. */
#undef MB_
#define MB_ 16

/* Pi at the nodes 0 .. nodes-1 of lane l (p[i][j][l]) from its sn, cn, dn at Pi_n (at[][l]). */
SOK3_LANE_INLINE void SOK3_F(magnus_node_lane_)(const SOK3_F(magnus_lanes_) *restrict g, int nodes, int l,
                                                const SOK3_R (*restrict at)[BL_], SOK3_R (*restrict p)[3][BL_],
                                                const int uniform, const int series)
{
    for (int i = 0; i < nodes; ++i) {
        SOK3_R s = at[0][l], c = at[1][l], d = at[2][l];
        SOK3_F(exact_add_lane_)(g->m[l], g->mc[l], g->node[i][0][l], g->node[i][1][l], g->node[i][2][l], &s, &c, &d,
                                series);
        const SOK3_R po = g->al[l] * s, pq = g->ga[l] * c, pp = g->de[l] * d;
        if (uniform) { /* in the orbit's order o, q, p (magnus_nodes_loop_ moves the rows) */
            p[i][0][l] = po;
            p[i][1][l] = pq;
            p[i][2][l] = pp;
        } else {
            for (int j = 0; j < 3; ++j) p[i][j][l] = g->o[l] == j ? po : g->q[l] == j ? pq : pp;
        }
    }
}

/* magnus_nodes_'s loop, for one way of reading and writing Pi (uniform: a constant, so that each
 * way is its own loop) */
SOK3_LANE_INLINE void SOK3_F(magnus_nodes_loop_)(const SOK3_F(magnus_lanes_) *restrict g, int nodes, int kb,
                                                 const SOK3_R (*restrict pi)[3][BL_], SOK3_R (*restrict p)[3][3][BL_],
                                                 int (*restrict on)[BL_], const int uniform, const int series)
{
    for (int k = 0; k < kb; ++k) {
        SOK3_R at[3][BL_];
        SOK3_LANES
        for (int l = 0; l < BL_; ++l) {
            const int o = g->o[l], pa = g->p[l], qa = g->q[l];
            const SOK3_R x0 = pi[k][0][l], x1 = pi[k][1][l], x2 = pi[k][2][l]; /* loaded, then selected */
            const SOK3_R po = uniform ? pi[k][g->uo][l] : o == 0 ? x0 : o == 1 ? x1 : x2;
            const SOK3_R pp = uniform ? pi[k][g->up][l] : pa == 0 ? x0 : pa == 1 ? x1 : x2;
            const SOK3_R pq = uniform ? pi[k][g->uq][l] : qa == 0 ? x0 : qa == 1 ? x1 : x2;
            SOK3_R v[3];
            const SOK3_R ib[3] = {g->ib[0][l], g->ib[1][l], g->ib[2][l]}, ia[3] = {g->ia[0][l], g->ia[1][l], g->ia[2][l]};
            on[k][l] = SOK3_F(on_orbit_lane_)(po, pp, pq, ib, g->A[l], g->B[l], g->tol[l], ia, v);
            at[0][l] = v[0];
            at[1][l] = v[1];
            at[2][l] = v[2];
        }
        /* the nodes in one loop (their chains of operations overlap): 2 or 3. With
         * uniform axes, Pi's rows in the orbit's order, then moved whole to theirs: stores to rows
         * chosen at run time inside the lane loop keep GCC from vectorising it */
        SOK3_R cn[3][3][BL_];
        SOK3_R(*to)[3][BL_] = uniform ? cn : p[k];
        if (nodes == 2)
            SOK3_LANES
            for (int l = 0; l < BL_; ++l) SOK3_F(magnus_node_lane_)(g, 2, l, (const SOK3_R(*)[BL_])at, to, uniform, series);
        else
            SOK3_LANES
            for (int l = 0; l < BL_; ++l) SOK3_F(magnus_node_lane_)(g, 3, l, (const SOK3_R(*)[BL_])at, to, uniform, series);
        if (uniform)
            for (int i = 0; i < nodes; ++i) {
                memcpy(p[k][i][g->uo], cn[i][0], sizeof cn[i][0]);
                memcpy(p[k][i][g->uq], cn[i][1], sizeof cn[i][1]);
                memcpy(p[k][i][g->up], cn[i][2], sizeof cn[i][2]);
            }
    }
}

/* For steps k < kb: whether Pi_k (pi[k][i][l]) continues each lane's orbit (on[k][l]), and Pi at
 * the step's nodes (p[k][i][j][l]). */
SOK3_BATCH_CLONES static void SOK3_F(magnus_nodes_)(const SOK3_F(magnus_lanes_) *restrict g, int nodes, int kb,
                                                    const SOK3_R (*restrict pi)[3][BL_], SOK3_R (*restrict p)[3][3][BL_],
                                                    int (*restrict on)[BL_])
{
    int series = 1; /* every lane's nodes take exact_add_lane_'s series */
    for (int l = 0; l < BL_; ++l)
        for (int i = 0; i < nodes; ++i) series &= SOK3_F(exact_series_)(g->m[l], g->node[i][0][l]);
    if (series) {
        if (g->uniform) SOK3_F(magnus_nodes_loop_)(g, nodes, kb, pi, p, on, 1, 1);
        else SOK3_F(magnus_nodes_loop_)(g, nodes, kb, pi, p, on, 0, 1);
    } else {
        if (g->uniform) SOK3_F(magnus_nodes_loop_)(g, nodes, kb, pi, p, on, 1, 0);
        else SOK3_F(magnus_nodes_loop_)(g, nodes, kb, pi, p, on, 0, 0);
    }
}

/* For steps k < kb: theta from Omega at the nodes, and the quaternion r of exp(hat(theta)) by the
 * Taylor branch; big[k][l] says the lane's h^2 is past it (the caller then takes
 * sok3_quat_from_rotvec's other branch). */
SOK3_BATCH_CLONES static void SOK3_F(magnus_theta_lanes_)(int six, SOK3_R dt, int kb,
                                                          const SOK3_R (*restrict om)[3][3][BL_],
                                                          SOK3_R (*restrict th)[3][BL_], SOK3_R (*restrict r)[4][BL_],
                                                          int (*restrict big)[BL_])
{
    for (int k = 0; k < kb; ++k) {
        SOK3_R tt[3][BL_];
        if (six) /* two loops: no branch inside */
            SOK3_LANES
            for (int l = 0; l < BL_; ++l) {
                SOK3_R w[3][3], t[3];
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) w[i][j] = om[k][i][j][l];
                SOK3_F(magnus6_theta_)(dt, (const SOK3_R(*)[3])w, t);
                for (int j = 0; j < 3; ++j) tt[j][l] = t[j];
            }
        else
            SOK3_LANES
            for (int l = 0; l < BL_; ++l) {
                SOK3_R w[3][3], t[3];
                for (int i = 0; i < 2; ++i)
                    for (int j = 0; j < 3; ++j) w[i][j] = om[k][i][j][l];
                w[2][0] = w[2][1] = w[2][2] = 0; /* not read */
                SOK3_F(magnus4_theta_)(dt, (const SOK3_R(*)[3])w, t);
                for (int j = 0; j < 3; ++j) tt[j][l] = t[j];
            }
        SOK3_LANES
        for (int l = 0; l < BL_; ++l) {
            SOK3_R c, sinc;
            const SOK3_R t[3] = {tt[0][l], tt[1][l], tt[2][l]};
            const SOK3_R h2 = SOK3_F(dot3)(t, t) / 4;
            SOK3_F(rotvec_taylor_)(h2, &c, &sinc);
            const SOK3_R f = sinc / 2;
            for (int j = 0; j < 3; ++j) {
                th[k][j][l] = t[j];
                r[k][j][l] = f * t[j];
            }
            r[k][3][l] = c;
            big[k][l] = !(h2 <= ROTVEC_TAYLOR_H2);
        }
    }
}

/* Steps k = 0, 1, .. < kb of q <- q (x) r[k] on the lanes fast[k][l] (1, else 0: reals, so that
 * the selects are vector blends) while every lane is fast or stopped (stop[l]) and every fast
 * lane's product is finite; q[k] of the output rows (qo, unless NULL): the lane's q, NaN for a
 * stopped lane; n[l] counts the lane's steps. Returns the steps done: step k = the return value, if
 * < kb, is the caller's (a lane off the vectors, or a product not finite), untouched. q's MRP is not
 * formed here: it is a function of q alone (commit_q_), made when the lane leaves the vectors. */
SOK3_BATCH_CLONES static long SOK3_F(magnus_turns_)(const SOK3_R (*restrict r)[4][BL_], const SOK3_R (*restrict fast)[BL_],
                                                    const int *restrict stop, long kb, SOK3_R (*restrict q)[BL_],
                                                    SOK3_R (*restrict qo)[4][BL_], unsigned long *restrict n)
{
    const SOK3_R nan = (SOK3_R)NAN;
    for (long k = 0; k < kb; ++k) {
        SOK3_R nq[4][BL_], z[BL_];
        SOK3_LANES
        for (int l = 0; l < BL_; ++l) { /* the products, and x - x summed: 0 iff finite */
            const SOK3_R a[4] = {q[0][l], q[1][l], q[2][l], q[3][l]};
            const SOK3_R b[4] = {r[k][0][l], r[k][1][l], r[k][2][l], r[k][3][l]};
            SOK3_R x[4];
            SOK3_F(quat_mul_)(a, b, x);
            z[l] = (x[0] - x[0]) + (x[1] - x[1]) + (x[2] - x[2]) + (x[3] - x[3]);
            for (int i = 0; i < 4; ++i) nq[i][l] = x[i];
        }
        int go = 1;
        SOK3_LANES
        for (int l = 0; l < BL_; ++l) go &= fast[k][l] != 0 ? z[l] == 0 : stop[l];
        if (!go) return k;
        for (int i = 0; i < 4; ++i)
            SOK3_LANES
            for (int l = 0; l < BL_; ++l) q[i][l] = fast[k][l] != 0 ? nq[i][l] : q[i][l];
        if (qo)
            for (int i = 0; i < 4; ++i)
                SOK3_LANES
                for (int l = 0; l < BL_; ++l) qo[k][i][l] = fast[k][l] != 0 ? q[i][l] : nan;
        SOK3_LANES
        for (int l = 0; l < BL_; ++l) n[l] += fast[k][l] != 0;
    }
    return kb;
}

int SOK3_F(sok3_attitude_batch_init)(SOK3_F(sok3_attitude_batch) * b, const SOK3_F(sok3_attitude_method) * am,
                                     const SOK3_SYSTEM *const sys[], const SOK3_R (*q0)[4], int lanes)
{
    if (!b || !am || !am->step || !sys || !q0 || lanes < 1 || lanes > BL_) return SOK3_EINVAL;
    memset(b, 0, sizeof *b);
    b->am = am;
    b->lanes = lanes;
    for (int l = 0; l < BL_; ++l) {
        SOK3_F(sok3_attitude_workspace_init)(&b->w[l]);
        b->sys[l] = l < lanes ? sys[l] : NULL;
        b->status[l] = l < lanes ? (sys[l] ? SOK3_F(sok3_attitude_init)(&b->st[l], q0[l]) : SOK3_EINVAL) : SOK3_EINVAL;
    }
    /* Omega by the model's batched kernel when every lane has the same model with it */
    const SOK3_MODEL *m = sys[0] ? sys[0]->model : NULL;
    for (int l = 0; l < lanes && m; ++l)
        if (!sys[l] || sys[l]->model != m || !m->omega_batch || m->npar > SOK3_BATCH_NPAR || (m->npar && !sys[l]->par))
            m = NULL;
    for (int l = 0; l < lanes && m; ++l) SOK3_F(sok3_batch_par_set)(m, &b->par[0][0], l, sys[l]->par);
    b->model = m;
    return SOK3_OK;
}

/* Whether lane l's next step may continue its orbit on the vectors (as sok3_attitude_walk's test
 * before on_orbit_): its workspace serves this system, method and dt. */
static int SOK3_F(batch_continues_)(const SOK3_F(sok3_attitude_batch) * b, int l, unsigned magnus, SOK3_R dt)
{
    const SOK3_F(sok3_attitude_workspace) *w = &b->w[l];
    return magnus && b->status[l] == SOK3_OK && w->exact_system && w->exact_system == (const void *)b->sys[l] &&
           w->exact_method == magnus && w->exact_dt == dt;
}

/* Each lane as sok3_attitude_walk: the steps it would take by magnus_core_ (a Magnus method whose
 * Pi_n continues the lane's orbit, after the walk's first step) on the vectors, the others by
 * am->step; a lane that fails stops there (its status), as the walk would. Block by block of MB_
 * steps: the nodes, Omega and r of the lanes that continue an orbit (cont), then the products q (x)
 * r while every lane is on the vectors or stopped, and a step with a lane off them lane by lane.
 * A lane whose step by am->step sets up an orbit that it continues ends the block (its constants
 * change); one that fails leaves the vectors. */
int SOK3_F(sok3_attitude_batch_walk)(SOK3_F(sok3_attitude_batch) * b, SOK3_R dt, long nsteps,
                                     const SOK3_R (*pi)[3][BL_], SOK3_R (*q)[4][BL_])
{
    if (!b || !b->am || !b->am->step || nsteps < 0 || (nsteps && !pi)) return SOK3_EINVAL;
    const SOK3_F(sok3_attitude_method) *am = b->am;
    const unsigned magnus = am->method & (SOK3_METHOD_MAGNUS4 | SOK3_METHOD_MAGNUS6);
    const int six = magnus == SOK3_METHOD_MAGNUS6, nodes = six ? 3 : 2;
    const SOK3_R nan = (SOK3_R)NAN;
    SOK3_F(magnus_lanes_) g;
    SOK3_R qs[4][BL_], ss[3][BL_], p[MB_][3][3][BL_], om[MB_][3][3][BL_], th[MB_][3][BL_], r[MB_][4][BL_];
    SOK3_R fast[MB_][BL_];
    int cont[BL_], on[MB_][BL_], big[MB_][BL_], stop[BL_];
    unsigned long fast_steps[BL_], made[BL_];
    memset(om, 0, sizeof om); /* the lanes off the vectors compute on zeros, not on indeterminate values */
    memset(on, 0, sizeof on);
    memset(big, 0, sizeof big);
    if (b->model) /* the parameter blocks as the systems hold them now */
        for (int l = 0; l < b->lanes; ++l) SOK3_F(sok3_batch_par_set)(b->model, &b->par[0][0], l, b->sys[l]->par);
    for (int l = 0; l < BL_; ++l) {
        cont[l] = SOK3_F(batch_continues_)(b, l, magnus, dt);
        SOK3_F(magnus_gather_)(&g, l, cont[l] ? &b->w[l] : NULL);
        fast_steps[l] = 0;
        made[l] = 0; /* ss[][l] is the MRP of qs[][l] until a step on the vectors (then it is made
                      * from qs when needed) */
        for (int i = 0; i < 4; ++i) qs[i][l] = b->st[l].q[i];
        for (int i = 0; i < 3; ++i) ss[i][l] = b->st[l].s[i];
    }
    SOK3_F(magnus_axes_)(&g, cont);
    for (long k = 0; k < nsteps;) {
        const int kb = nsteps - k < MB_ ? (int)(nsteps - k) : MB_;
        int any = 0;
        for (int l = 0; l < BL_; ++l) any |= cont[l];
        if (any) {
            SOK3_F(magnus_nodes_)(&g, nodes, kb, pi + k, p, on);
            if (b->model) /* the same operations as omega, lane by lane */
                for (int j = 0; j < kb; ++j)
                    for (int i = 0; i < nodes; ++i) b->model->omega_batch(&b->par[0][0], &p[j][i][0][0], &om[j][i][0][0]);
            else
                for (int j = 0; j < kb; ++j)
                    for (int l = 0; l < BL_; ++l) {
                        if (!cont[l] || !on[j][l]) continue;
                        const SOK3_SYSTEM *sys = b->sys[l];
                        for (int i = 0; i < nodes; ++i) {
                            SOK3_R pl[3] = {p[j][i][0][l], p[j][i][1][l], p[j][i][2][l]}, o[3];
                            sys->model->omega(sys->par, pl, o);
                            for (int c = 0; c < 3; ++c) om[j][i][c][l] = o[c];
                        }
                    }
            SOK3_F(magnus_theta_lanes_)(six, dt, kb, (const SOK3_R(*)[3][3][BL_])om, th, r, big);
        }
        for (int j = 0; j < kb; ++j)
            for (int l = 0; l < BL_; ++l) {
                const int f = any & (k + j > 0) & cont[l] & on[j][l];
                fast[j][l] = (SOK3_R)f;
                if (f & big[j][l]) { /* past the Taylor branch: sin and cos */
                    const SOK3_R t[3] = {th[j][0][l], th[j][1][l], th[j][2][l]};
                    SOK3_R rl[4];
                    SOK3_F(sok3_quat_from_rotvec)(t, rl);
                    for (int i = 0; i < 4; ++i) r[j][i][l] = rl[i];
                }
            }
        for (int l = 0; l < BL_; ++l) stop[l] = b->status[l] != SOK3_OK;
        int j = 0, joined = 0;
        while (j < kb && !joined) {
            if (any) { /* the vectors' steps */
                j += (int)SOK3_F(magnus_turns_)((const SOK3_R(*)[4][BL_])(r + j), (const SOK3_R(*)[BL_])(fast + j), stop,
                                                kb - j, qs, q ? q + k + j : NULL, fast_steps);
                if (j == kb) break;
            }
            /* step k + j lane by lane: a product that is not finite fails (as magnus_core_: the
             * state unchanged) and the lane leaves the vectors; a lane off them steps by am->step */
            for (int l = 0; l < BL_; ++l) {
                if (fast[j][l] != 0) {
                    const SOK3_R a[4] = {qs[0][l], qs[1][l], qs[2][l], qs[3][l]};
                    const SOK3_R c[4] = {r[j][0][l], r[j][1][l], r[j][2][l], r[j][3][l]};
                    SOK3_R x[4];
                    SOK3_F(quat_mul_)(a, c, x);
                    if (SOK3_F(finite_n)(x, 4)) {
                        for (int i = 0; i < 4; ++i) qs[i][l] = x[i];
                        fast_steps[l] += 1;
                        continue;
                    }
                    b->status[l] = SOK3_ENONFINITE, b->w[l].failures += 1, cont[l] = 0, stop[l] = 1;
                    for (int i = j + 1; i < kb; ++i) fast[i][l] = 0;
                    continue;
                }
                if (stop[l]) continue;
                /* by the method's own step, on the lane's state */
                SOK3_F(sok3_attitude_state) *st = &b->st[l];
                for (int i = 0; i < 4; ++i) st->q[i] = qs[i][l];
                if (made[l] != fast_steps[l]) SOK3_F(mrp_from_quat_)(st->q, st->s);
                else
                    for (int i = 0; i < 3; ++i) st->s[i] = ss[i][l];
                const SOK3_R a[3] = {pi[k + j][0][l], pi[k + j][1][l], pi[k + j][2][l]};
                const SOK3_R c[3] = {pi[k + j + 1][0][l], pi[k + j + 1][1][l], pi[k + j + 1][2][l]};
                b->status[l] = am->step(b->sys[l], &b->w[l], dt, a, c, st);
                stop[l] = b->status[l] != SOK3_OK;
                for (int i = 0; i < 4; ++i) qs[i][l] = st->q[i];
                for (int i = 0; i < 3; ++i) ss[i][l] = st->s[i];
                made[l] = fast_steps[l];
                cont[l] = SOK3_F(batch_continues_)(b, l, magnus, dt); /* it may have set a new orbit up */
                SOK3_F(magnus_gather_)(&g, l, cont[l] ? &b->w[l] : NULL);
                joined |= cont[l];
            }
            if (q)
                for (int i = 0; i < 4; ++i)
                    for (int l = 0; l < BL_; ++l) q[k + j][i][l] = stop[l] ? nan : qs[i][l];
            ++j;
        }
        if (joined) SOK3_F(magnus_axes_)(&g, cont);
        k += j;
    }
    for (int l = 0; l < BL_; ++l) {
        for (int i = 0; i < 4; ++i) b->st[l].q[i] = qs[i][l];
        if (made[l] != fast_steps[l]) SOK3_F(mrp_from_quat_)(b->st[l].q, b->st[l].s); /* as commit_q_ formed it */
        else
            for (int i = 0; i < 3; ++i) b->st[l].s[i] = ss[i][l];
        if (fast_steps[l]) { /* commit_q_'s counts of the steps on the vectors */
            b->w[l].steps += fast_steps[l];
            b->w[l].last_iterations = 0;
        }
    }
    return SOK3_OK;
}

#undef BL_
#undef MB_
#undef ATAN_N
#undef ANGLE_TINY
#undef ANGLE_HUGE
#undef ANGLE_UP
#undef FINITE
#undef ROTVEC_TAYLOR_H2
