/* sok3: the one precision mechanism, shared by the runtime and the generated kernels. Code is
 * written once against the real type and instantiated once per type, GSL templates_on style:
 *
 *     #define SOK3_REAL SOK3_REAL_DOUBLE      (or SOK3_REAL_LONG, SOK3_REAL_QUAD)
 *     #include "sok3/real.h"
 *     #include "xxx_impl.h"                    (runtime/xxx_impl.h, generated/<m>/sok3_<m>_impl.h)
 *
 * real.h first undefines everything it defines (so that it can be included again for the next
 * type), then for the chosen type defines
 *   SOK3_THIS_REAL   SOK3_REAL's value, for the few per-type choices of a template (#if)
 *   SOK3_R           the type: double, long double, sok3_float128
 *   SOK3_F(name)     name with the type's suffix: name, name##_l, name##_q (functions, types,
 *                    descriptors: SOK3_F(sok3_model) is the type's model descriptor)
 *   SOK3_K(x)        the decimal literal x in the type: x, x##L, x##Q (FFTW's K(); the
 *                    generator prints constants with 40 significant digits, beyond binary128)
 *   SOK3_EPS         the type's machine epsilon (DBL_EPSILON, LDBL_EPSILON, 2^-112)
 *   SOK3_DIGITS      significant decimal digits that round-trip the type (17, 21, 36)
 *   SOK3_BATCH_CLONES  before a function over the lanes of a batch (sok3/batch.h): for double,
 *                    SOK3_CLONES; nothing otherwise.
 * Defined once, whatever SOK3_REAL:
 *   SOK3_CLONES      under optimising GCC on x86_64, one clone per vector width, chosen at run
 *                    time (GCC's target_clones): x86-64-v4 (AVX-512) and x86-64-v3 (AVX2), both
 *                    with FMA, so that fma() and floor() are instructions and not calls, and the
 *                    baseline; nothing otherwise. The loop vectoriser runs the lanes side by side,
 *                    each with its own operations (the build does not contract: fma() only where
 *                    written), so every clone gives the same bits.
 * and undefines SOK3_REAL. Included with SOK3_REAL undefined, it only undefines (the end of a
 * header's instantiations). Integers and integer ratios ((SOK3_R)1 / 24) need no macro: they are
 * exact or correctly rounded in every type. binary128 exists only under SOK3_HAVE_FLOAT128
 * (sok3/model.h). */

#include <float.h>

#define SOK3_REAL_DOUBLE 1
#define SOK3_REAL_LONG 2
#define SOK3_REAL_QUAD 3

#undef SOK3_THIS_REAL
#undef SOK3_R
#undef SOK3_F
#undef SOK3_K
#undef SOK3_EPS
#undef SOK3_DIGITS
#undef SOK3_BATCH_CLONES

#if !defined(SOK3_REAL)
/* the end: everything above is undefined */
#elif SOK3_REAL == SOK3_REAL_DOUBLE
#define SOK3_THIS_REAL SOK3_REAL_DOUBLE
#define SOK3_R double
#define SOK3_F(name) name
#define SOK3_K(x) x
#define SOK3_EPS DBL_EPSILON
#define SOK3_DIGITS 17
#elif SOK3_REAL == SOK3_REAL_LONG
#define SOK3_THIS_REAL SOK3_REAL_LONG
#define SOK3_R long double
#define SOK3_F(name) name##_l
#define SOK3_K(x) x##L
#define SOK3_EPS LDBL_EPSILON
#define SOK3_DIGITS 21
#elif SOK3_REAL == SOK3_REAL_QUAD && defined(SOK3_HAVE_FLOAT128)
#define SOK3_THIS_REAL SOK3_REAL_QUAD
#define SOK3_R sok3_float128
#define SOK3_F(name) name##_q
#define SOK3_K(x) (__extension__ x##Q)
#define SOK3_EPS 0x1p-112 /* binary128: 2^-112, exact in every type */
#define SOK3_DIGITS 36
#else
#error "sok3/real.h: SOK3_REAL is not a real type of this build"
#endif

#ifndef SOK3_CLONES
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__OPTIMIZE__)
#define SOK3_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SOK3_CLONES
#endif
#endif

#if defined(SOK3_THIS_REAL)
#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE
#define SOK3_BATCH_CLONES SOK3_CLONES
#else
#define SOK3_BATCH_CLONES
#endif
#endif

#undef SOK3_REAL
