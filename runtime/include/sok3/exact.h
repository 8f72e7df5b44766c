/* sok3: the exact flow of the momentum (docs/MATH.md 2b): Pi(t) in closed form, evaluated at any
 * t or stepped by the addition theorems of sn, cn, dn (the stepper sok3_exact_flow, sok3/stepper.h).
 *
 * The dynamics Pi_i' = b_i Pi_j Pi_k (b_i = eb_i a_i) keeps w_i - w_j, w_i = Pi_i^2 / |b_i| up to
 * the signs of b. By the signs of b (read from the system's I and eps, so the parametric model
 * classifies at run time):
 *   - mixed signs, b_o of the sign the other two lack: with p the axis of the larger of w_p, w_q
 *     (the orbit's axis) and q the other, A = w_o + w_p, B = w_o + w_q, D = w_p - w_q >= 0 (the one
 *     difference; D = 0 is the separatrix), m = B/A, mc = D/A (formed directly, never 1 - m),
 *     lambda = sqrt(|b1 b2 b3| A):
 *       Pi_o = alpha sn(u|m), Pi_q = gamma cn(u|m), Pi_p = delta dn(u|m), u = lambda t + u0,
 *       delta = sgn(Pi_p) sqrt(|b_p| A), gamma = sqrt(|b_q| B), alpha = b_o delta gamma / lambda,
 *       u0 = F(atan2(Pi_o/alpha, Pi_q/gamma) | m); period 4 K(m) / lambda (infinite on D = 0);
 *   - some b_i = 0: Pi_i = P is constant and (Pi_j, Pi_k) rotates (mu = b_j b_k P^2 < 0), grows
 *     hyperbolically (mu > 0) or linearly (mu = 0): (Pi_j, Pi_k)(t) = c(t) (Pi_j, Pi_k)(0) +
 *     s(t) P (b_j Pi_k, b_k Pi_j)(0) with c = cos(sqrt(-mu) t), s = sin(sqrt(-mu) t)/sqrt(-mu), ...;
 *   - all b of one sign: every orbit off the coordinate axes blows up in finite time,
 *     t* = R_F(w1, w2, w3) / sqrt(|b1 b2 b3|) when W = w_i - w_i(0) grows (Pi1 Pi2 Pi3 of the sign of
 *     b), (2 R_F(w - w_min) - R_F(w)) / sqrt(|b1 b2 b3|) when it first falls to its minimum;
 *   - two or three components zero: an equilibrium.
 *
 * The API, for a real type R with the name suffix S (none: double, _l, _q), stamped below:
 *
 * sok3_exact_orbit: the orbit through a momentum, set by sok3_exact_orbit_init; fields read-only.
 *
 * sok3_exact_orbit_init(o, sys, pi0): classify and set up the orbit of sys through pi0.
 *   Errors: SOK3_EINVAL (NULL), SOK3_ENONFINITE (pi0 not finite), SOK3_EBLOWUP: the orbit blows up
 *   in finite time (o->kind SOK3_ORBIT_BLOWUP and o->t_blowup, o->t_blowup_back are set; the
 *   rest of *o is unspecified); *o is otherwise set on SOK3_OK only.
 * sok3_exact_orbit_at(o, t, pi): pi = Pi(t), by one evaluation of sn, cn, dn (any t).
 *
 * sok3_exact_cursor: a point n dt of an orbit and what steps it by dt: elliptic and separatrix
 * orbits step u with the addition theorems (DLMF 22.8.1-3), about 45 multiplications and
 * additions per point and, for strides with m sn^2 <= 1/4 (double; 1/8 long double, 1/16
 * binary128), neither a division nor a square root (one division beyond). Point n comes from point
 * n - SOK3_EXACT_CHAINS by sn, cn, dn(SOK3_EXACT_CHAINS lambda dt), computed once:
 * SOK3_EXACT_CHAINS independent chains, whose steps overlap in the processor. The raw recurrence
 * is unstable transverse to sn^2 + cn^2 = 1 and dn^2 + m sn^2 = 1, so every step renormalises:
 * sn, cn <- (sn, cn) (3 - (sn^2 + cn^2))/2 (a Newton step to the circle, which also removes the
 * common factor by which the denominator's product differs from 1 / (1 - m S^2 sn^2)), and dn, from
 * its own addition theorem, moves one fixed-slope step towards sqrt(mc + m cn^2) (dn > 0 for real
 * u; mc + m cn^2 = 1 - m sn^2 without cancellation; the slope 1 / (2 sqrt) to 3.5 % from the
 * exponent's bits): docs/MATH.md 2c. Every chain starts again from a direct evaluation once every
 * `resync` of its own steps: the block of points 4i+1 .. 4i+4 that ends every 4 resync points is
 * re-synchronised, its first point evaluated at u0 + n lambda dt (on the orbit's sok3_jacobi_par)
 * and the other three from it by the step, sn, cn, dn(lambda dt), as the chains' starts are made
 * (one direct evaluation per 4 resync points), which keeps the stepped phase the evaluated one
 * (docs/MATH.md 2c). The other kinds are evaluated at n dt. Fields read-only.
 * The stepper sok3_exact_flow (sok3/stepper.h) and the Magnus attitude methods step one; a
 * caller that steps a whole trajectory steps its own, without the per-call checks of a step.
 * sok3_exact_cursor_init(c, sys, pi0, dt, resync): the orbit of sys through pi0 at n = 0, stepped
 *   by dt, re-synchronised every resync steps of a chain (0: never). Errors: those of
 *   sok3_exact_orbit_init, SOK3_ENONFINITE (dt not finite), SOK3_EINVAL (resync < 0); *c is set
 *   on SOK3_OK only.
 * sok3_exact_cursor_next(c, pi): n += 1 and pi = c->pi = Pi(n dt). SOK3_OK, or SOK3_ENONFINITE
 *   (Pi overflowed) with *c unchanged. c must have been set by sok3_exact_cursor_init (no other
 *   checks: this is the inner loop).
 * sok3_exact_batch: SOK3_BATCH_LANES cursors (one trajectory each: its own system and Pi0) stepped
 *   together (the Lewis-Simo batch is sok3/batch.h), lane by lane in the vector registers: the
 *   addition steps block after block, and the re-synchronising points' direct evaluations, all
 *   lanes at once; lane l's points are those of its own cursor, bit for bit. bench_steppers prints
 *   its cost by parts (set-up, a T = 30 run, the walk alone). status[l] is SOK3_OK or why lane l does not step: its set-up's code (a blow-up:
 *   SOK3_EBLOWUP) or SOK3_ENONFINITE from a step; such a lane is left out from then on and its rows
 *   are NaN, and it changes nothing in the other lanes.
 * sok3_exact_batch_init(b, sys, pi0, lanes, dt, resync): lanes 1..SOK3_BATCH_LANES, lane l the
 *   orbit of sys[l] through pi0[l] (as sok3_exact_cursor_init); SOK3_EINVAL for bad arguments, else
 *   SOK3_OK with each lane's own code in b->status.
 * sok3_exact_batch_walk(b, nsteps, pi): nsteps points of every lane, lane-minor (sok3/model.h):
 *   pi[k][i][l] = component i of Pi of lane l at the batch's point n + k + 1. Returns SOK3_OK (a
 *   lane's failure is in its status).
 * sok3_exact_cursor_walk(c, nsteps, pi): nsteps >= 0 calls of sok3_exact_cursor_next writing
 *   Pi((n + k) dt) to pi[k - 1], k = 1..nsteps; stops at the first failure and returns its code
 *   (*c is then at the last point written).
 *
 * Accuracy: the closed form is exact; its evaluation is accurate to a few ulps of each component
 * times the problem's own conditioning: o->condition = A / D (1 far from the separatrix; the
 * factor by which a relative perturbation of Pi0 is amplified in mc), infinite on it. */
#ifndef SOK3_EXACT_H
#define SOK3_EXACT_H

#include "sok3/elliptic.h"
#include "sok3/model.h"
#include "sok3/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The default of the cursor's resync (sok3_workspace_init, sok3_trajectory_periodic). */
#define SOK3_EXACT_RESYNC 64

/* The cursor's independent addition chains (a power of two). */
#define SOK3_EXACT_CHAINS 4


/* sok3_exact_orbit.kind */
enum sok3_orbit_kind {
    SOK3_ORBIT_EQUILIBRIUM = 0, /* Pi(t) = Pi0 */
    SOK3_ORBIT_ELLIPTIC = 1,    /* mixed signs of b, D > 0: periodic */
    SOK3_ORBIT_SEPARATRIX = 2,  /* mixed signs, D = 0: tends to the equilibrium on axis o */
    SOK3_ORBIT_DEGENERATE = 3,  /* some b_i = 0: trigonometric, hyperbolic or linear */
    SOK3_ORBIT_BLOWUP = 4       /* all b of one sign: blows up at t_blowup (and at -t_blowup_back) */
};

#define SOK3_EXACT_API(R, S)                                                                          \
    typedef struct sok3_exact_orbit##S {                                                              \
        int kind;               /* enum sok3_orbit_kind */                                            \
        int o, p, q;            /* axes 0..2: elliptic/separatrix as above; degenerate: o = i, the  */ \
                                /* b_i = 0 axis, p, q = j, k                                         */ \
        R b[3];                 /* b_i = eb_i a_i of the system */                                    \
        R A, B, D, m, mc;       /* elliptic / separatrix */                                           \
        R lambda, u0;           /* u = lambda t + u0 */                                               \
        R alpha, gamma, delta;  /* Pi_o = alpha sn, Pi_q = gamma cn, Pi_p = delta dn */               \
        R period;               /* of Pi(t); infinite if not periodic */                              \
        R condition;            /* A / D (elliptic), infinite on the separatrix, 1 otherwise */       \
        R t_blowup, t_blowup_back; /* blow-up times forward and backward; infinite if none */         \
        R pi0[3], mu;           /* degenerate and equilibrium: the start and mu = b_p b_q Pi_o^2 */   \
        sok3_jacobi_par##S jp;  /* elliptic / separatrix: of mc (sok3_jacobi_par_init) */          \
    } sok3_exact_orbit##S;                                                                            \
    int sok3_exact_orbit_init##S(sok3_exact_orbit##S *o, const sok3_system##S *sys, const R pi0[3]);  \
    void sok3_exact_orbit_at##S(const sok3_exact_orbit##S *o, R t, R pi[3]);                          \
    typedef struct sok3_exact_cursor##S {                                                             \
        sok3_exact_orbit##S orbit;                                                                    \
        R dt;                   /* the step */                                                        \
        R step[3];              /* sn, cn, dn(lambda dt) (elliptic, separatrix) */                    \
        R stride[3];            /* sn, cn, dn(SOK3_EXACT_CHAINS lambda dt) */                         \
        R chain[3][SOK3_EXACT_CHAINS]; /* sn, cn, dn (chain[0], [1], [2]) of the points k =     */  \
                                /* n - SOK3_EXACT_CHAINS + 1 .. n, as stepped, point k in lane    */  \
                                /* (k - 1) mod SOK3_EXACT_CHAINS                                   */  \
        R pi[3];                /* Pi(n dt) */                                                        \
        long n;                 /* steps since set-up */                                              \
        int resync;             /* each chain re-synchronised every resync of its steps (0: never) */   \
        int left;               /* the re-synchronisation countdown */                                \
    } sok3_exact_cursor##S;                                                                           \
    int sok3_exact_cursor_init##S(sok3_exact_cursor##S *c, const sok3_system##S *sys, const R pi0[3], \
                                  R dt, int resync);                                                  \
    int sok3_exact_cursor_next##S(sok3_exact_cursor##S *c, R pi[3]);                                  \
    int sok3_exact_cursor_walk##S(sok3_exact_cursor##S *c, long nsteps, R (*pi)[3]);                   \
    typedef struct sok3_exact_batch##S {                                                              \
        int lanes;                              /* in use, 1..SOK3_BATCH_LANES */                     \
        int status[SOK3_BATCH_LANES];           /* SOK3_OK or why the lane stopped */                 \
        long n;                                 /* points stepped by the batch */                     \
        sok3_exact_cursor##S lane[SOK3_BATCH_LANES];                                                  \
    } sok3_exact_batch##S;                                                                            \
    int sok3_exact_batch_init##S(sok3_exact_batch##S *b, const sok3_system##S *const sys[],           \
                                 const R (*pi0)[3], int lanes, R dt, int resync);                     \
    int sok3_exact_batch_walk##S(sok3_exact_batch##S *b, long nsteps, R (*pi)[3][SOK3_BATCH_LANES])

SOK3_EXACT_API(double, );
SOK3_EXACT_API(long double, _l);
#ifdef SOK3_HAVE_FLOAT128
SOK3_EXACT_API(sok3_float128, _q);
#endif

#ifdef __cplusplus
}
#endif

#endif /* SOK3_EXACT_H */
