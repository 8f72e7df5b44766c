/* libsok3 (private): the exact flow of the momentum (sok3/exact.h; docs/MATH.md 2b) and its
 * stepper, included by steppers.c once per type after real_math.h, before steppers_impl.h (whose
 * descriptor table names exact_flow_step_). */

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
    if (r.D > 0) {
        r.kind = SOK3_ORBIT_ELLIPTIC;
        r.period = 4 * SOK3_F(sok3_ellipk)(r.mc) / r.lambda;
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
        SOK3_F(sok3_jacobi)(o->lambda * t + o->u0, o->mc, &s, &c, &d);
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

/* ---- the stepper ----
 *
 * Elliptic orbits step u by lh = lambda dt with the addition theorems (DLMF 22.8.1-3) from sn, cn,
 * dn(lh) computed once per orbit and dt: about 25 operations, one division and one square root.
 * The raw recurrence is unstable transverse to sn^2 + cn^2 = 1 and dn^2 + m sn^2 = 1, so every
 * step renormalises: sn, cn <- (sn, cn) (3 - (sn^2 + cn^2))/2 (a Newton step to the circle) and
 * dn <- sqrt(mc + m cn^2) (dn > 0 for real u; mc + m cn^2 = 1 - m sn^2 without cancellation; a
 * Newton step on dn would fail near the separatrix, where dn ~ sqrt(mc) is small). Every
 * w->exact_resync steps (default 64) the state is evaluated directly at u0 + n lh, which keeps the
 * stepped phase equal to the evaluated one. A step continues the orbit when sys, dt and pi (bitwise) are
 * those the last step of this workspace returned; otherwise it sets the orbit up from pi. */
/* Step n of the orbit: the stepped (or, if direct, evaluated) sn, cn, dn in state and Pi in out;
 * the other kinds are evaluated at n dt. */
static inline void SOK3_F(exact_advance_)(const SOK3_F(sok3_exact_orbit) *orb, const SOK3_R step[3], SOK3_R state[3],
                                          long n, int direct, SOK3_R dt, SOK3_R out[3])
{
    if (orb->kind != SOK3_ORBIT_ELLIPTIC && orb->kind != SOK3_ORBIT_SEPARATRIX) {
        SOK3_F(sok3_exact_orbit_at)(orb, (SOK3_R)n * dt, out);
        return;
    }
    SOK3_R s, c, d;
    if (direct) {
        SOK3_F(sok3_jacobi)(orb->u0 + (SOK3_R)n * (orb->lambda * dt), orb->mc, &s, &c, &d);
    } else {
        const SOK3_R s0 = state[0], c0 = state[1], d0 = state[2], S = step[0], C = step[1], E = step[2];
        const SOK3_R r = 1 / (1 - orb->m * s0 * s0 * S * S); /* one division for both */
        s = (s0 * C * E + S * c0 * d0) * r;
        c = (c0 * C - s0 * S * d0 * E) * r;
        const SOK3_R g = (3 - (s * s + c * c)) / 2;
        s *= g;
        c *= g;
        d = SOK3_SQRT(orb->mc + orb->m * c * c);
    }
    state[0] = s;
    state[1] = c;
    state[2] = d;
    out[orb->o] = orb->alpha * s;
    out[orb->q] = orb->gamma * c;
    out[orb->p] = orb->delta * d;
}

static int SOK3_F(exact_flow_step_)(const SOK3_SYSTEM *sys, SOK3_WS *w, SOK3_R dt, SOK3_R pi[3], SOK3_R a[9])
{
    if (!w) return SOK3_EINVAL;
    int rc = SOK3_OK;
    if (!sys || !pi || a || w->exact_resync < 0) rc = SOK3_EINVAL; /* a: no SO_K(3) configuration here */
    else if (!(dt - dt == 0) || !(pi[0] - pi[0] == 0) || !(pi[1] - pi[1] == 0) || !(pi[2] - pi[2] == 0))
        rc = SOK3_ENONFINITE;
    if (rc) {
        w->failures += 1;
        return rc;
    }
    SOK3_R state[3], out[3];
    const long n = w->exact_n + 1;
    if (w->exact_system == (const void *)sys && w->exact_dt == dt && w->exact_pi[0] == pi[0] &&
        w->exact_pi[1] == pi[1] && w->exact_pi[2] == pi[2]) {
        /* the orbit continues: read in place, write the state and Pi */
        memcpy(state, w->exact_state, sizeof state);
        const int left = w->exact_left - 1; /* a countdown: no division per step */
        SOK3_F(exact_advance_)(&w->exact_orbit, w->exact_step, state, n, left == 0, dt, out);
        if (!(out[0] - out[0] == 0) || !(out[1] - out[1] == 0) || !(out[2] - out[2] == 0)) {
            w->failures += 1;
            return SOK3_ENONFINITE;
        }
        memcpy(w->exact_state, state, sizeof state);
        w->exact_n = n;
        w->exact_left = left > 0 ? left : w->exact_resync;
    } else {
        /* a new orbit, set up aside and committed with the step */
        SOK3_F(sok3_exact_orbit) orb;
        SOK3_R step[3] = {0, 0, 0};
        rc = SOK3_F(sok3_exact_orbit_init)(&orb, sys, pi);
        if (rc) {
            w->failures += 1;
            return rc;
        }
        state[0] = state[1] = state[2] = 0;
        if (orb.kind == SOK3_ORBIT_ELLIPTIC || orb.kind == SOK3_ORBIT_SEPARATRIX) {
            SOK3_F(sok3_jacobi)(orb.lambda * dt, orb.mc, &step[0], &step[1], &step[2]);
            state[0] = pi[orb.o] / orb.alpha;
            state[1] = pi[orb.q] / orb.gamma;
            state[2] = pi[orb.p] / orb.delta;
        }
        SOK3_F(exact_advance_)(&orb, step, state, 1, w->exact_resync == 1, dt, out);
        if (!(out[0] - out[0] == 0) || !(out[1] - out[1] == 0) || !(out[2] - out[2] == 0)) {
            w->failures += 1;
            return SOK3_ENONFINITE;
        }
        w->exact_orbit = orb;
        memcpy(w->exact_step, step, sizeof step);
        memcpy(w->exact_state, state, sizeof state);
        w->exact_system = (const void *)sys;
        w->exact_dt = dt;
        w->exact_n = 1;
        w->exact_left = w->exact_resync > 1 ? w->exact_resync - 1 : w->exact_resync;
    }
    for (int i = 0; i < 3; ++i) pi[i] = w->exact_pi[i] = out[i];
    w->steps += 1;
    w->last_iterations = 0;
    return SOK3_OK;
}
