/* libsok3 (private): the one precision mechanism of the runtime. A source file instantiates a
 * template header (steppers_impl.h, attitude_impl.h, trajectory_impl.h) once per real type, GSL
 * templates_on style:
 *
 *     #define SOK3_REAL SOK3_REAL_DOUBLE      (or SOK3_REAL_LONG, SOK3_REAL_QUAD)
 *     #include "real.h"
 *     #include "xxx_impl.h"
 *
 * real.h first undefines everything it defines (so that it can be included again for the next
 * type), then for the chosen type defines
 *   SOK3_THIS_REAL      SOK3_REAL's value, for the few per-type constants of a template (#if)
 *   SOK3_R              the type: double, long double, sok3_float128
 *   SOK3_F(name)        name with the type's suffix: name, name##_l, name##_q (functions, types,
 *                       descriptors: SOK3_F(sok3_model) is the type's model descriptor)
 *   SOK3_MODEL, SOK3_WS the model descriptor and the stepper workspace of the type
 *   SOK3_EPS            the type's machine epsilon (DBL_EPSILON, LDBL_EPSILON, 2^-112)
 *   SOK3_DIGITS         significant decimal digits that round-trip the type (17, 21, 36)
 *   SOK3_SQRT, SOK3_SIN, SOK3_COS, SOK3_ATAN2, SOK3_FABS
 *                       libm in the type: sqrt / sqrtl / libquadmath's sqrtq, ...
 * and undefines SOK3_REAL. Constants are written as integers or integer ratios in the type,
 * ((SOK3_R)1 / 24), which are exact or correctly rounded in every type (a decimal literal would
 * be a double). binary128 exists only under SOK3_HAVE_FLOAT128 (sok3/model.h) and needs
 * libquadmath, which libsok3 then links. */

#include <float.h>
#include <math.h>

#include "sok3/model.h"

#ifdef SOK3_HAVE_FLOAT128
#include <quadmath.h>
#endif

#define SOK3_REAL_DOUBLE 1
#define SOK3_REAL_LONG 2
#define SOK3_REAL_QUAD 3

#undef SOK3_THIS_REAL
#undef SOK3_R
#undef SOK3_F
#undef SOK3_MODEL
#undef SOK3_WS
#undef SOK3_EPS
#undef SOK3_DIGITS
#undef SOK3_SQRT
#undef SOK3_SIN
#undef SOK3_COS
#undef SOK3_ATAN2
#undef SOK3_FABS

#if !defined(SOK3_REAL)
#error "real.h: define SOK3_REAL (SOK3_REAL_DOUBLE, SOK3_REAL_LONG or SOK3_REAL_QUAD) first"
#elif SOK3_REAL == SOK3_REAL_DOUBLE
#define SOK3_THIS_REAL SOK3_REAL_DOUBLE
#define SOK3_R double
#define SOK3_F(name) name
#define SOK3_EPS DBL_EPSILON
#define SOK3_DIGITS 17
#define SOK3_SQRT sqrt
#define SOK3_SIN sin
#define SOK3_COS cos
#define SOK3_ATAN2 atan2
#define SOK3_FABS fabs
#elif SOK3_REAL == SOK3_REAL_LONG
#define SOK3_THIS_REAL SOK3_REAL_LONG
#define SOK3_R long double
#define SOK3_F(name) name##_l
#define SOK3_EPS LDBL_EPSILON
#define SOK3_DIGITS 21
#define SOK3_SQRT sqrtl
#define SOK3_SIN sinl
#define SOK3_COS cosl
#define SOK3_ATAN2 atan2l
#define SOK3_FABS fabsl
#elif SOK3_REAL == SOK3_REAL_QUAD && defined(SOK3_HAVE_FLOAT128)
#define SOK3_THIS_REAL SOK3_REAL_QUAD
#define SOK3_R sok3_float128
#define SOK3_F(name) name##_q
#define SOK3_EPS 0x1p-112 /* binary128: 2^-112, exact in every type */
#define SOK3_DIGITS 36
#define SOK3_SQRT sqrtq
#define SOK3_SIN sinq
#define SOK3_COS cosq
#define SOK3_ATAN2 atan2q
#define SOK3_FABS fabsq
#else
#error "real.h: SOK3_REAL is not a real type of this build"
#endif

#define SOK3_MODEL SOK3_F(sok3_model)
#define SOK3_WS SOK3_F(sok3_workspace)

#undef SOK3_REAL
