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
#define SOK3_DYNAMICS_METHOD(name, NAME, bit, order, kernels) SOK3_METHOD_##NAME = 1u << (bit),
#define SOK3_ATTITUDE_METHOD(name, NAME, bit, order, mrp, kernels, symmetric, table1, paper) SOK3_METHOD_##NAME = 1u << (bit),
#include "sok3/methods.def"
#undef SOK3_DYNAMICS_METHOD
#undef SOK3_ATTITUDE_METHOD
    SOK3_METHOD_NONE = 0
};

#include "sok3/kernels.def"

/* SOK3_KERNEL_<NAME>: a kernel's index in sok3/kernels.def; SOK3_NEEDS_<NAME>: its bit, in the
 * kernels column of sok3/methods.def. */
#define SOK3_KERNEL_INDEX_(name, NAME, kind, ret, params, args, doc) SOK3_KERNEL_##NAME,
enum sok3_kernel { SOK3_KERNELS(SOK3_KERNEL_INDEX_, double) SOK3_KERNEL_COUNT };
#undef SOK3_KERNEL_INDEX_
#define SOK3_KERNEL_BIT_(name, NAME, kind, ret, params, args, doc) SOK3_NEEDS_##NAME = 1u << SOK3_KERNEL_##NAME,
enum sok3_needs_bit { SOK3_KERNELS(SOK3_KERNEL_BIT_, double) SOK3_NEEDS_NONE = 0 };
#undef SOK3_KERNEL_BIT_

/* The descriptor, for a real type R. Fields:
 *   name, description     the scene's ("parametric" for the parametric model)
 *   certificates          the identities checked at generation time, "name: pass" per line
 *   parametric, npar, par  parametric models need par (npar slots) filled by bind
 *   methods               SOK3_METHOD_* bits
 *   inertia, gains        I and eps of the scene; kdiag, sdiag, gdiag: diagonals of Kmat, S, g
 *   pi0, attitude0, dt, t_end  the scene's initial state and run settings
 *   (parametric models: all zero; a bound copy gets them from bind/diagonals and the caller)
 * then one pointer per kernel of sok3/kernels.def (NULL: a kernel the model was not generated
 * with). */
#define SOK3_KERNEL_POINTER_(name, NAME, kind, ret, params, args, doc) ret(*name) params;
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
        SOK3_KERNELS(SOK3_KERNEL_POINTER_, R)                                       \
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
