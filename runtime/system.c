/* libsok3: systems, models bound to their parameters (sok3/sok3.h), instantiated for each real
 * type from system_impl.h by real_math.h. */
#include "sok3/sok3.h"

#define SOK3_REAL SOK3_REAL_DOUBLE
#include "real_math.h"
#include "system_impl.h"

#define SOK3_REAL SOK3_REAL_LONG
#include "real_math.h"
#include "system_impl.h"

#ifdef SOK3_HAVE_FLOAT128
#define SOK3_REAL SOK3_REAL_QUAD
#include "real_math.h"
#include "system_impl.h"
#endif
