/* libsok3: the fixed-step trajectory driver and sinks (sok3/trajectory.h), instantiated for each
 * real type from trajectory_impl.h by real_math.h. */
#include "sok3/trajectory.h"

#include <string.h>

#define SOK3_REAL SOK3_REAL_DOUBLE
#include "real_math.h"
#include "trajectory_impl.h"

#define SOK3_REAL SOK3_REAL_LONG
#include "real_math.h"
#include "trajectory_impl.h"

#ifdef SOK3_HAVE_FLOAT128
#define SOK3_REAL SOK3_REAL_QUAD
#include "real_math.h"
#include "trajectory_impl.h"
#endif
