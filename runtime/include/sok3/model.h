/* sok3: the contract between generated kernels and the runtime.
 *
 * Every scene (and the parametric model) is one constant descriptor per real type, with pointers
 * to its generated kernels; a kernel the scene did not ask for is NULL. Kernels are straight-line
 * C: no allocation, no printing, no branches, no library calls. Their first argument `par` is
 * the bound parameter block: specialised kernels ignore it (the scene's numbers are compiled in),
 * parametric kernels read the `npar` slots filled by `bind` from I and eps.
 *
 * Conventions (MATH.md): pi is the body angular momentum, x the algebra coordinates of the
 * Cayley argument X = x^K = hat(x) Kmat, matrices are row-major 3x3, quaternions scalar last.
 * Kernels that involve the Cayley map return det(1 - X^K/2) = 1 + x^T g x / 4, which vanishes on
 * the Cayley pole (indefinite K only); their other outputs are then not finite, so the caller
 * tests the returned value first.
 */
#ifndef SOK3_MODEL_H
#define SOK3_MODEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__SIZEOF_FLOAT128__) && !defined(SOK3_NO_FLOAT128)
#define SOK3_HAVE_FLOAT128 1
__extension__ typedef __float128 sok3_float128; /* IEEE binary128 (GCC, libquadmath) */
#endif

/* Bits of sok3_model.methods: the methods a model was generated for (sok3/methods.def). */
enum sok3_method_bit {
#define SOK3_DYNAMICS_METHOD(name, NAME, bit, order) SOK3_METHOD_##NAME = 1u << (bit),
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) SOK3_METHOD_##NAME = 1u << (bit),
#include "sok3/methods.def"
#undef SOK3_DYNAMICS_METHOD
#undef SOK3_ATTITUDE_METHOD
    SOK3_METHOD_NONE = 0
};

/* The optional kernels a method needs (the last column of sok3/methods.def). */
enum sok3_needs_bit { SOK3_NEEDS_OMEGA_DOT = 1u << 0, SOK3_NEEDS_MRP_RATE = 1u << 1 };

/* The descriptor, for a real type R. Fields:
 *   name, description     the scene's ("parametric" for the parametric model)
 *   certificates          the identities checked at generation time, "name: pass" per line
 *   parametric, npar, par  parametric models need par (npar slots) filled by bind
 *   methods               SOK3_METHOD_* bits
 *   inertia, gains        I and eps of the scene; kdiag, sdiag, gdiag: diagonals of Kmat, S, g
 *   pi0, attitude0, dt, t_end  the scene's initial state and run settings
 *   (parametric models: all zero; a bound copy gets them from bind/diagonals and the caller)
 * Kernels (see each generated definition for the formula and its source):
 *   rhs(par, pi, dpi)                       dpi = (Kmat pi) x (S^-1 pi)
 *   energy(par, pi), casimir(par, pi)       H (8), K (7)
 *   omega(par, pi, omega)                   I^-1 pi
 *   cayley(par, x, a)                       a = cay(X^K); returns det
 *   coadjoint_cayley(par, x, pi, out)       out = cay(-X^K) pi; returns det
 *   ls_residual(par, x, pi, dt, f, dfdx)    Lewis-Simo F and DF; returns det
 *   ls_newton(par, x, pi, dt, y, next)      one Lewis-Simo Newton iteration: x_new = y[0..2]/y[3],
 *                                           next[0..2] = cay(-X_new^K) pi, next[3] = y[3]^2 det at
 *                                           x_new; returns det at x
 *   mk_residual(par, x, pi, dt, f)          Munthe-Kaas F_MK; returns det
 *   mk_jacobian(par, x, pi, dt, dfdx)       dF_MK/dx; returns det
 *   mk_jacobian0(par, pi, dt, dfdx)         DF_MK(0)
 *   omega_dot(par, pi, domega)              I^-1 rhs
 *   mrp_rate(par, s, omega, sdot)           rate of s = q/(1 - q4)
 */
#define SOK3_MODEL_STRUCT(R, TAG)                                                   \
    struct TAG {                                                                    \
        const char *name;                                                           \
        const char *description;                                                    \
        const char *certificates;                                                   \
        int parametric;                                                             \
        size_t npar;                                                                \
        const R *par;                                                               \
        unsigned methods;                                                           \
        R inertia[3], gains[3], kdiag[3], sdiag[3], gdiag[3];                       \
        R pi0[3], attitude0[4], dt, t_end;                                          \
        void (*bind)(const R inertia[3], const R gains[3], R par[]);                \
        void (*diagonals)(const R *par, R kdiag[3], R sdiag[3], R gdiag[3]);        \
        void (*rhs)(const R *par, const R pi[3], R dpi[3]);                         \
        R (*energy)(const R *par, const R pi[3]);                                   \
        R (*casimir)(const R *par, const R pi[3]);                                  \
        void (*omega)(const R *par, const R pi[3], R omega[3]);                     \
        R (*cayley)(const R *par, const R x[3], R a[9]);                            \
        R (*coadjoint_cayley)(const R *par, const R x[3], const R pi[3], R out[3]); \
        R (*ls_residual)(const R *par, const R x[3], const R pi[3], R dt, R f[3],   \
                         R dfdx[9]);                                                \
        R (*ls_newton)(const R *par, const R x[3], const R pi[3], R dt, R y[4],     \
                       R next[4]);                                                  \
        R (*mk_residual)(const R *par, const R x[3], const R pi[3], R dt, R f[3]);  \
        R (*mk_jacobian)(const R *par, const R x[3], const R pi[3], R dt,           \
                         R dfdx[9]);                                                \
        void (*mk_jacobian0)(const R *par, const R pi[3], R dt, R dfdx[9]);         \
        void (*omega_dot)(const R *par, const R pi[3], R domega[3]);                \
        void (*mrp_rate)(const R *par, const R s[3], const R omega[3], R sdot[3]);  \
    }

typedef SOK3_MODEL_STRUCT(double, sok3_model) sok3_model;
typedef SOK3_MODEL_STRUCT(long double, sok3_model_l) sok3_model_l;
#ifdef SOK3_HAVE_FLOAT128
typedef SOK3_MODEL_STRUCT(sok3_float128, sok3_model_q) sok3_model_q;
#endif

#ifdef __cplusplus
}
#endif

#endif /* SOK3_MODEL_H */
