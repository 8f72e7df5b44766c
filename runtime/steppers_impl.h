/* The Lewis-Simo and Munthe-Kaas steps for one real type; included by steppers.c once per type
 * with SOK3_R (the type), SOK3_F(name) (the public name with the type's suffix), SOK3_MODEL and
 * SOK3_WS (descriptor and workspace types) defined. See sok3/stepper.h for the contract. */

/* Finite: x - x is 0 for finite x and NaN for Inf and NaN (valid without -ffast-math, which the
 * kit never uses); works for every real type, including binary128, without libm. */
#define FINITE(x) ((x) - (x) == 0)

static SOK3_R SOK3_F(abs_)(SOK3_R v) { return v < 0 ? -v : v; }

static int SOK3_F(finite3_)(const SOK3_R v[3]) { return FINITE(v[0]) && FINITE(v[1]) && FINITE(v[2]); }

static SOK3_R SOK3_F(norm_inf_)(const SOK3_R *v, int n)
{
    SOK3_R m = 0;
    for (int i = 0; i < n; ++i) {
        SOK3_R a = SOK3_F(abs_)(v[i]);
        if (!(a <= m)) m = a; /* NaN propagates */
    }
    return m;
}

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

/* The start of the iteration (sok3/stepper.h): `predictor` fixed-point sweeps of the midpoint
 * equation pb = pi_n + dt/2 rhs(pb) from pb = pi_n, then x = dt S^-1 pb. No sweep is the paper's
 * dt S^-1 pi_n (its "B = 0" start of (32)). */
static void SOK3_F(predict_)(const SOK3_MODEL *m, const SOK3_WS *w, SOK3_R dt, const SOK3_R pi[3], SOK3_R x[3])
{
    SOK3_R mid[3] = {pi[0], pi[1], pi[2]};
    for (int k = 0; k < w->predictor; ++k) {
        SOK3_R r[3];
        m->rhs(m->par, mid, r);
        for (int i = 0; i < 3; ++i) mid[i] = pi[i] + dt / 2 * r[i];
    }
    for (int i = 0; i < 3; ++i) x[i] = dt * mid[i] / m->sdiag[i];
}

static int SOK3_F(check_args_)(const SOK3_MODEL *m, const SOK3_WS *w, SOK3_R dt, const SOK3_R pi[3], const SOK3_R *a)
{
    if (!m || !w || !pi) return SOK3_EINVAL;
    if (!m->rhs || !m->coadjoint_cayley || (a && !m->cayley)) return SOK3_EINVAL;
    if (m->parametric && !m->par) return SOK3_EINVAL;
    if (!(w->tol > 0) || w->max_iter < 1 || w->predictor < 0 || w->predictor > 64) return SOK3_EINVAL;
    if (!FINITE(dt) || !SOK3_F(finite3_)(pi)) return SOK3_ENONFINITE;
    if (a)
        for (int i = 0; i < 9; ++i)
            if (!FINITE(a[i])) return SOK3_ENONFINITE;
    return SOK3_OK;
}

/* A Cayley determinant of an iterate: positive, else the pole was reached or crossed. */
static int SOK3_F(check_det_)(SOK3_R det)
{
    if (det != det) return SOK3_ENONFINITE;
    return det > 0 ? SOK3_OK : SOK3_ESINGULAR;
}

/* Given the converged x: pi_{n+1} = C(X) pi_n and A_{n+1} = A_n cay(X^K); writes the caller's
 * state only when everything is finite. */
static int SOK3_F(commit_)(const SOK3_MODEL *m, SOK3_WS *w, const SOK3_R x[3], SOK3_R pi[3], SOK3_R *a, int iterations)
{
    SOK3_R out[3], anew[9];
    int rc = SOK3_F(check_det_)(m->coadjoint_cayley(m->par, x, pi, out));
    if (rc) return rc;
    if (!SOK3_F(finite3_)(out)) return SOK3_ENONFINITE;
    if (a) {
        SOK3_R c[9];
        rc = SOK3_F(check_det_)(m->cayley(m->par, x, c));
        if (rc) return rc;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                SOK3_R s = a[3 * i] * c[j] + a[3 * i + 1] * c[3 + j] + a[3 * i + 2] * c[6 + j];
                if (!FINITE(s)) return SOK3_ENONFINITE; /* A overflowed (indefinite K) */
                anew[3 * i + j] = s;
            }
        for (int i = 0; i < 9; ++i) a[i] = anew[i];
    }
    for (int i = 0; i < 3; ++i) pi[i] = out[i];
    w->steps += 1;
    w->iterations += (unsigned long)iterations;
    w->last_iterations = iterations;
    return SOK3_OK;
}

/* The Newton iteration shared by both methods: `kind` 0 Lewis-Simo (full Newton on F), 1
 * Munthe-Kaas simplified (DF_MK(0) throughout), 2 Munthe-Kaas full Newton. */
static int SOK3_F(newton_step_)(const SOK3_MODEL *m, SOK3_WS *w, SOK3_R dt, SOK3_R pi[3], SOK3_R *a, int kind)
{
    int rc = SOK3_F(check_args_)(m, w, dt, pi, a);
    if (rc == SOK3_OK && kind == 0 && !m->ls_residual) rc = SOK3_EINVAL;
    if (rc == SOK3_OK && kind == 1 && (!m->mk_residual || !m->mk_jacobian0)) rc = SOK3_EINVAL;
    if (rc == SOK3_OK && kind == 2 && (!m->mk_residual || !m->mk_jacobian)) rc = SOK3_EINVAL;
    if (rc) {
        if (w) w->failures += 1;
        return rc;
    }
    SOK3_R x[3], f[3], jac[9], dx[3], scale[3];
    SOK3_F(predict_)(m, w, dt, pi, x);
    for (int i = 0; i < 3; ++i) scale[i] = dt * pi[i] / m->sdiag[i];
    const SOK3_R xscale = SOK3_F(norm_inf_)(scale, 3), xtol = w->tol * xscale;
    if (kind == 1) m->mk_jacobian0(m->par, pi, dt, jac);
    rc = SOK3_ENOCONV;
    SOK3_R n_prev = 0;
    int it;
    for (it = 1; it <= w->max_iter; ++it) {
        SOK3_R det;
        if (kind == 0) {
            det = m->ls_residual(m->par, x, pi, dt, f, jac);
        } else {
            det = m->mk_residual(m->par, x, pi, dt, f);
            if (kind == 2 && SOK3_F(check_det_)(det) == SOK3_OK) m->mk_jacobian(m->par, x, pi, dt, jac);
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
        if (!SOK3_F(solve3_)(jac, f, dx)) {
            rc = SOK3_ENOCONV; /* singular Jacobian */
            break;
        }
        for (int i = 0; i < 3; ++i) x[i] -= dx[i];
        const SOK3_R n = SOK3_F(norm_inf_)(dx, 3);
        if (n <= xtol) {
            rc = SOK3_OK;
            break;
        }
        /* A posteriori estimate of what the iteration would still change, from the last two
         * updates (theta = n / n_prev < 1/2: it contracts): Newton converges quadratically,
         * next ~ theta^2 n; simplified Newton linearly, the rest ~ theta / (1 - theta) n. When
         * 16 times that is below the unit round-off of x, x is converged to round-off and the
         * confirming evaluation is saved (the estimate is held to round-off, not to tol, so that
         * the accepted x is as accurate as with the confirming step: H stays conserved). */
        if (it >= 2 && n < n_prev / 2) {
            const SOK3_R theta = n / n_prev;
            const SOK3_R next = kind == 1 ? theta / (1 - theta) * n : theta * theta * n;
            if (16 * next <= SOK3_EPS / 2 * xscale) {
                rc = SOK3_OK;
                break;
            }
        }
        n_prev = n;
    }
    if (rc == SOK3_OK) rc = SOK3_F(commit_)(m, w, x, pi, a, it);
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
    w->steps = 0;
    w->iterations = 0;
    w->failures = 0;
    w->last_iterations = 0;
}

int SOK3_F(sok3_ls_step)(const SOK3_MODEL *m, SOK3_WS *w, SOK3_R dt, SOK3_R pi[3], SOK3_R a[9])
{
    return SOK3_F(newton_step_)(m, w, dt, pi, a, 0);
}

int SOK3_F(sok3_mk_step)(const SOK3_MODEL *m, SOK3_WS *w, SOK3_R dt, SOK3_R pi[3], SOK3_R a[9])
{
    return SOK3_F(newton_step_)(m, w, dt, pi, a, w && w->full_newton ? 2 : 1);
}

#undef FINITE
