/* libsok3: Jacobi elliptic functions and elliptic integrals of the first kind (sok3/elliptic.h,
 * MATH.md 2a), instantiated for each real type from elliptic_impl.h by real_math.h. */
#include "sok3/elliptic.h"

#include <string.h>

#define SOK3_REAL SOK3_REAL_DOUBLE
#include "real_math.h"
#include "elliptic_impl.h"

#define SOK3_REAL SOK3_REAL_LONG
#include "real_math.h"
#include "elliptic_impl.h"

#ifdef SOK3_HAVE_FLOAT128
#define SOK3_REAL SOK3_REAL_QUAD
#include "real_math.h"
#include "elliptic_impl.h"
#endif
