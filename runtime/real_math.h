/* libsok3 (private): the runtime's per-type template instantiation, sok3/real.h (SOK3_R,
 * SOK3_F, SOK3_K, SOK3_EPS, SOK3_DIGITS, SOK3_THIS_REAL) plus what only the runtime needs:
 *
 *     #define SOK3_REAL SOK3_REAL_DOUBLE      (or SOK3_REAL_LONG, SOK3_REAL_QUAD)
 *     #include "real_math.h"
 *     #include "xxx_impl.h"
 *
 *   SOK3_MODEL, SOK3_SYSTEM, SOK3_WS   the model, the system and the stepper workspace of the type
 *   SOK3_SQRT, SOK3_SIN, SOK3_COS, SOK3_ATAN2, SOK3_FABS, SOK3_TANH, SOK3_COSH, SOK3_SINH, SOK3_FMOD,
 *   SOK3_FLOOR, SOK3_FMA
 *                         libm in the type: sqrt / sqrtl / libquadmath's sqrtq, ... (SUNDIALS'
 *                         SUNRsqrt), so libsok3 links libquadmath when binary128 exists. */
#include <math.h>

#include "sok3/model.h"

#ifdef SOK3_HAVE_FLOAT128
#include <quadmath.h>
#endif

#undef SOK3_MODEL
#undef SOK3_SYSTEM
#undef SOK3_WS
#undef SOK3_SQRT
#undef SOK3_SIN
#undef SOK3_COS
#undef SOK3_ATAN2
#undef SOK3_FABS
#undef SOK3_TANH
#undef SOK3_COSH
#undef SOK3_SINH
#undef SOK3_FMOD
#undef SOK3_FLOOR
#undef SOK3_FMA

#include "sok3/real.h"

#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE
#define SOK3_SQRT sqrt
#define SOK3_SIN sin
#define SOK3_COS cos
#define SOK3_ATAN2 atan2
#define SOK3_FABS fabs
#define SOK3_TANH tanh
#define SOK3_COSH cosh
#define SOK3_SINH sinh
#define SOK3_FMOD fmod
#define SOK3_FLOOR floor
#define SOK3_FMA fma
#elif SOK3_THIS_REAL == SOK3_REAL_LONG
#define SOK3_SQRT sqrtl
#define SOK3_SIN sinl
#define SOK3_COS cosl
#define SOK3_ATAN2 atan2l
#define SOK3_FABS fabsl
#define SOK3_TANH tanhl
#define SOK3_COSH coshl
#define SOK3_SINH sinhl
#define SOK3_FMOD fmodl
#define SOK3_FLOOR floorl
#define SOK3_FMA fmal
#else
#define SOK3_SQRT sqrtq
#define SOK3_SIN sinq
#define SOK3_COS cosq
#define SOK3_ATAN2 atan2q
#define SOK3_FABS fabsq
#define SOK3_TANH tanhq
#define SOK3_COSH coshq
#define SOK3_SINH sinhq
#define SOK3_FMOD fmodq
#define SOK3_FLOOR floorq
#define SOK3_FMA fmaq
#endif

#define SOK3_MODEL SOK3_F(sok3_model)
#define SOK3_SYSTEM SOK3_F(sok3_system)
#define SOK3_WS SOK3_F(sok3_workspace)
