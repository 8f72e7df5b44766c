/* sok3: the attitude of the body in physical SO(3), driven by Omega(t) = I^-1 Pi(t) of the
 * dynamics (MATH.md 1c; the paper's section 5, Methods I-IV).
 *
 * Conventions: quaternions scalar last, q = (q1, q2, q3, q4); the product is
 *   (u, u4) (x) (v, v4) = (u4 v + v4 u + u x v, u4 v4 - u.v),
 * the kinematics q_dot = 1/2 q (x) (Omega, 0), i.e. A_dot = A hat(Omega) with A = R(q) of (55).
 * The modified Rodrigues parameters are the paper's s = q/(1 - q4) (56): the identity is s = 0 for
 * q = (0,0,0,-1), the singularity is at q4 = +1, and s and -s/|s|^2 (the MRP of -q, the "shadow
 * set") are the same attitude. |s| <= 1 iff q4 <= 0.
 *
 * A step advances the attitude over [t_n, t_n + dt] given the momenta Pi_n and Pi_{n+1} of the
 * dynamics step (for example sok3_lewis_simo.step with the same dt); a method takes what it
 * needs from them through the model's kernels;
 * the methods and what each computes are listed in sok3/methods.def. The MRP methods (column mrp)
 * integrate s and switch to the shadow set s -> -s/|s|^2 after any step that leaves |s| > 1; the
 * others integrate q.
 *
 * The state holds both q and s; after every successful step of any method they describe the same
 * attitude: s is the MRP of q or of -q, with |s| <= 1, and q is continuous in time (a shadow switch
 * does not flip it). Set it with sok3_attitude_init.
 *
 * Contract of every step function (as the steppers'):
 *   - no allocation, no printing, no exit;
 *   - SOK3_EINVAL: a NULL argument, a model without a kernel the method needs (the kernels
 *     column of sok3/methods.def), a parametric model without par, bad workspace settings, a
 *     quaternion that is not a unit quaternion to within w->unit_tol (zero, NaN, Inf included), for
 *     the MRP methods an s that is not finite, not in |s| <= 1 + unit_tol or not the attitude of q;
 *   - SOK3_ENONFINITE: a non-finite dt, Pi_n or Pi_{n+1}, Omega (or Omega_dot) or result;
 *   - SOK3_ENOCONV: hairer's Newton iteration did not converge within w->max_iter;
 *   - on any failure the state and the workspace counts other than `failures` are exactly as
 *     before the call. */
#ifndef SOK3_ATTITUDE_H
#define SOK3_ATTITUDE_H

#include <stddef.h>

#include "sok3/exact.h"
#include "sok3/model.h"
#include "sok3/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The API, for a real type R with the name suffix S (none: double, _l: long double, _q:
 * binary128), stamped for each type below by SOK3_ATTITUDE_API(R, S); the names here are the
 * double ones (sok3_attitude_state, sok3_attitude_hairer; sok3_attitude_state_l, ...). A method
 * descriptor of one type steps that type's state with that type's model.
 *
 * sok3_attitude_state: the attitude, q (scalar last, unit) and its MRP s (|s| <= 1).
 * sok3_attitude_workspace: settings and counts.
 *
 * sok3_attitude_workspace_init(w): *w = default settings (tol 1e-15 for double, 4 epsilon of the
 * type for long double and binary128; max_iter 50, unit_tol 1e-8; exact_tol 4096 epsilon
 * of the type), zero counts, no orbit; w not NULL.
 *
 * sok3_attitude_init(st, q0): the state of the attitude q0 (finite, nonzero; normalised here):
 * st->q = q0 / |q0|, st->s its MRP in the shadow set |s| <= 1. Errors: SOK3_EINVAL (NULL, zero or
 * non-finite q0); *st is then unchanged.
 *
 * sok3_attitude_step_fn: one attitude step of size dt (any finite dt, negative included) from t_n
 * to t_n + dt, given the momenta pi_n at t_n and pi_np1 at t_n + dt. In/out: *st.
 *
 * sok3_attitude_method: the method descriptors (GSL style), a method's one public name; step with
 * am->step(...) or sok3_attitude_step(am, ...): sok3_attitude_<name>, one per attitude line of
 * sok3/methods.def; all of them, in that order, in sok3_attitude_methods[sok3_nattitude_methods].
 * sok3_attitude_find(name): the method called name (as in a scene's run.attitude), or NULL (also
 * for a NULL name).
 * sok3_attitude_step(am, sys, w, dt, pi_n, pi_np1, st): am->step(sys, w, dt, pi_n, pi_np1, st);
 * SOK3_EINVAL (and nothing else happens) if am is NULL.
 * sok3_attitude_walk(am, sys, w, dt, nsteps, pi, st, q): nsteps steps over the momenta pi[0 ..
 * nsteps] (pi[k] at t_k, for example from sok3_exact_cursor_walk), q[k] = the attitude after step
 * k + 1 unless q is NULL: the same bits as nsteps calls of am->step, without the per-step checks a
 * Magnus method passed when it set its orbit up. Stops at the first failure and returns its code
 * (*st and w as that step's contract leaves them; q[0 .. k-1] written).
 *
 * sok3_attitude_batch: SOK3_BATCH_LANES attitudes (one trajectory each: its own system, workspace
 *   w[l] and state st[l]) walked together by one method. Lane l gives the bits of
 *   sok3_attitude_walk(am, sys[l], &w[l], ...) on its own momenta: the Magnus steps that continue a
 *   lane's orbit run in the vector registers, lane by lane (the Magnus constants side by side),
 *   every other step by am->step. status[l] is SOK3_OK or why lane l stopped (its first failure,
 *   with st[l] and w[l] as that step left them); a stopped lane changes nothing in the others.
 * sok3_attitude_batch_init(b, am, sys, q0, lanes): lanes 1..SOK3_BATCH_LANES; lane l the system
 *   sys[l] from q0[l] (sok3_attitude_init's code in status[l]; SOK3_EINVAL for a NULL sys[l]),
 *   default workspaces. The systems must outlive b. SOK3_EINVAL for bad arguments (*b then
 *   unspecified), else SOK3_OK.
 * sok3_attitude_batch_walk(b, dt, nsteps, pi, q): nsteps steps of every lane over the momenta
 *   pi[0 .. nsteps], lane-minor (sok3/model.h: pi[k][i][l], as sok3_exact_batch_walk writes them
 *   after the starting row), q[k][i][l] = lane l's attitude after step k + 1 (NaN once the lane has
 *   stopped) unless q is NULL. Consecutive walks continue as sok3_attitude_walk's do. Returns
 *   SOK3_OK (a lane's failure is in its status) or SOK3_EINVAL.
 *
 * Quaternion and MRP algebra (no checks; outputs may alias inputs):
 *   sok3_quat_mul(p, q, out)      out = p (x) q
 *   sok3_quat_to_matrix(q, r)     r = R(q) of (55), row-major; a rotation matrix for unit q
 *   sok3_quat_distance(p, q)      the attitude distance d(p, q) = min(|p - q|, |p + q|) (q and -q
 *                                 are the same attitude)
 *   sok3_quat_angle(p, q)         the attitude error angle of q to p in [0, pi]: the rotation angle
 *                                 2 atan2(|v|, |w|) of conj(p) (x) q = (v, w) (q and -q the same
 *                                 attitude), by the kit's own arctangent: within 4 ulps of that of
 *                                 the computed product (docs/MATH.md 1e); NaN if it is not finite
 *   sok3_quat_angle_batch(p, q, out)  out[l] = sok3_quat_angle(p, q of lane l), q lane-minor
 *                                 (q[i][l]): the same bits, on the vector registers (out must not
 *                                 overlap q: the one exception to the aliasing rule above)
 *   sok3_quat_from_rotvec(x, r)   r = the quaternion of exp(hat(x)): (sin(|x|/2) x/|x|,
 *                                 cos(|x|/2)), by a Taylor series for small |x| (its range chosen
 *                                 for the type's round-off) and sin/cos otherwise
 *   sok3_quat_from_cayley(w, r)   r = the quaternion of the AKW Cayley rotation
 *                                 (1 + hat(w))(1 - hat(w))^-1 (angle 2 atan |w| about w):
 *                                 (w, 1) / sqrt(1 + |w|^2)
 *   sok3_quat_from_mrp(s, q)      q = the quaternion with MRP s = q/(1 - q4):
 *                                 (2 s, |s|^2 - 1) / (1 + |s|^2); q4 <= 0 iff |s| <= 1
 *   sok3_mrp_from_quat(q, s)      s = the MRP of unit q in the shadow set |s| <= 1: q/(1 - q4) if
 *                                 q4 <= 0, else the MRP of -q, -q/(1 + q4). Returns +1 if
 *                                 q = quat_from_mrp(s), -1 if q = -quat_from_mrp(s)
 *   sok3_mrp_shadow(s, out)       out = -s / |s|^2, the other MRP of the same attitude (s != 0)
 *   sok3_mrp_angle(s)             the rotation angle phi = 4 arccot |s| in [0, 2 pi] (the paper's
 *                                 section 5.1) */
#define SOK3_ATTITUDE_API(R, S)                                                                        \
    typedef struct sok3_attitude_state##S {                                                            \
        R q[4];                                                                                        \
        R s[3];                                                                                        \
    } sok3_attitude_state##S;                                                                          \
    typedef struct sok3_attitude_workspace##S {                                                        \
        R tol;      /* hairer: Newton tolerance on |dq|_inf and |dmu| (default 1e-15 for double) */    \
        int max_iter; /* hairer: iteration limit per step (default 50) */                              \
        R unit_tol; /* accepted | |q|^2 - 1 | / 2 and, for the MRP methods, distance between q and     \
                       the quaternion of s (default 1e-8) */                                           \
        unsigned long steps;      /* successful steps */                                               \
        unsigned long switches;   /* shadow-set switches (MRP methods) */                              \
        unsigned long iterations; /* Newton iterations of the successful steps (hairer) */             \
        unsigned long failures;   /* failed calls */                                                   \
        int last_iterations;      /* Newton iterations of the last successful step */                  \
        R exact_tol;      /* Magnus: Pi_n continues the orbit if its A, B are within exact_tol A    */ \
                          /* (default 4096 eps)                                                    */ \
        unsigned long exact_setups; /* Magnus: orbits set up (the other steps continued one)        */ \
        /* the Magnus methods' state (read-only): the exact orbit, sn/cn/dn of the nodes' offsets   */ \
        /* c_i lambda dt, and the system (NULL: none), method (SOK3_METHOD_* bit) and dt they serve */ \
        sok3_exact_orbit##S exact_orbit;                                                               \
        R exact_node[3][3];                                                                            \
        const void *exact_system;                                                                      \
        unsigned exact_method;                                                                         \
        R exact_dt;                                                                                    \
    } sok3_attitude_workspace##S;                                                                      \
    void sok3_attitude_workspace_init##S(sok3_attitude_workspace##S *w);                               \
    int sok3_attitude_init##S(sok3_attitude_state##S *st, const R q0[4]);                              \
    typedef int (*sok3_attitude_step_fn##S)(const sok3_system##S *sys, sok3_attitude_workspace##S *w,     \
                                            R dt, const R pi_n[3], const R pi_np1[3],                  \
                                            sok3_attitude_state##S *st);                               \
    typedef struct sok3_attitude_method##S {                                                           \
        const char *name; /* as in sok3/methods.def and a scene's run.attitude */                     \
        int order;        /* the order of accuracy (sok3/methods.def) */                               \
        unsigned method;  /* the SOK3_METHOD_* bit of the scene's run.attitude */                      \
        int mrp;          /* 1: integrates s (shadow switching), 0: integrates q */                    \
        sok3_attitude_step_fn##S step;                                                                 \
        unsigned kernels; /* SOK3_NEEDS_* of the kernels it calls: a model runs it iff             */ \
                          /* (sok3_model_kernels(m) & kernels) == kernels (sok3/sok3.h)            */ \
        int symmetric;    /* 1: the step for -dt with the momenta swapped undoes it */                 \
    } sok3_attitude_method##S;                                                                         \
    extern const sok3_attitude_method##S *const sok3_attitude_methods##S[];                            \
    extern const size_t sok3_nattitude_methods##S;                                                     \
    const sok3_attitude_method##S *sok3_attitude_find##S(const char *name);                            \
    int sok3_attitude_step##S(const sok3_attitude_method##S *am, const sok3_system##S *sys,               \
                              sok3_attitude_workspace##S *w, R dt, const R pi_n[3],                    \
                              const R pi_np1[3], sok3_attitude_state##S *st);                          \
    int sok3_attitude_walk##S(const sok3_attitude_method##S *am, const sok3_system##S *sys,               \
                              sok3_attitude_workspace##S *w, R dt, long nsteps, const R (*pi)[3],      \
                              sok3_attitude_state##S *st, R (*q)[4]);                                  \
    typedef struct sok3_attitude_batch##S {                                                            \
        const sok3_attitude_method##S *am;                                                             \
        int lanes;                                 /* in use, 1..SOK3_BATCH_LANES */                   \
        int status[SOK3_BATCH_LANES];              /* SOK3_OK or why the lane stopped */               \
        const sok3_system##S *sys[SOK3_BATCH_LANES];                                                   \
        sok3_attitude_workspace##S w[SOK3_BATCH_LANES];                                                \
        sok3_attitude_state##S st[SOK3_BATCH_LANES];                                                   \
        /* read-only: the lanes' one model when it has omega_batch (else NULL: per-lane calls) and */   \
        /* their parameter blocks, lane-minor (sok3_batch_par_set) */                                  \
        const sok3_model##S *model;                                                                    \
        R par[SOK3_BATCH_NPAR][SOK3_BATCH_LANES];                                                      \
    } sok3_attitude_batch##S;                                                                          \
    int sok3_attitude_batch_init##S(sok3_attitude_batch##S *b, const sok3_attitude_method##S *am,         \
                                    const sok3_system##S *const sys[], const R (*q0)[4], int lanes);   \
    int sok3_attitude_batch_walk##S(sok3_attitude_batch##S *b, R dt, long nsteps,                        \
                                    const R (*pi)[3][SOK3_BATCH_LANES], R (*q)[4][SOK3_BATCH_LANES]);  \
    void sok3_quat_mul##S(const R p[4], const R q[4], R out[4]);                                       \
    void sok3_quat_to_matrix##S(const R q[4], R r[9]);                                                 \
    R sok3_quat_distance##S(const R p[4], const R q[4]);                                               \
    R sok3_quat_angle##S(const R p[4], const R q[4]);                                                  \
    void sok3_quat_angle_batch##S(const R p[4], const R (*q)[SOK3_BATCH_LANES], R *out);              \
    void sok3_quat_from_rotvec##S(const R x[3], R r[4]);                                               \
    void sok3_quat_from_cayley##S(const R w[3], R r[4]);                                               \
    void sok3_quat_from_mrp##S(const R s[3], R q[4]);                                                  \
    int sok3_mrp_from_quat##S(const R q[4], R s[3]);                                                   \
    void sok3_mrp_shadow##S(const R s[3], R out[3]);                                                   \
    R sok3_mrp_angle##S(const R s[3])

SOK3_ATTITUDE_API(double, );
SOK3_ATTITUDE_API(long double, _l);
#ifdef SOK3_HAVE_FLOAT128
SOK3_ATTITUDE_API(sok3_float128, _q);
#define SOK3_ATTITUDE_EXTERN_Q_(name) extern const sok3_attitude_method_q sok3_attitude_##name##_q;
#else
#define SOK3_ATTITUDE_EXTERN_Q_(name)
#endif

/* The descriptors, one per line of sok3/methods.def: sok3_attitude_<name>[_l|_q]. */
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper)             \
    extern const sok3_attitude_method sok3_attitude_##name;                                              \
    extern const sok3_attitude_method_l sok3_attitude_##name##_l;                                        \
    SOK3_ATTITUDE_EXTERN_Q_(name)
#include "sok3/methods.def"
#undef SOK3_ATTITUDE_METHOD
#undef SOK3_ATTITUDE_EXTERN_Q_

#ifdef __cplusplus
}
#endif

#endif /* SOK3_ATTITUDE_H */
