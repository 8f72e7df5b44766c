/* libsok3: the Lewis-Simo, Munthe-Kaas and exact-flow steppers and their descriptors, and the
 * batched Lewis-Simo step (batch_impl.h, sok3/batch.h; in this file because it calls the single
 * step's static rules), instantiated for each real type from steppers_impl.h by real_math.h (the
 * same code for double, long double and binary128). */
#include <limits.h>
#include <stdint.h> /* batch_impl.h's pick_, exact_add_impl.h */
#include <string.h>

#include "sok3/batch.h"
#include "sok3/elliptic.h" /* the exact flow's sn, cn, dn */
#include "sok3/stepper.h"
#include "sok3_parametric.h"

/* A batch's parameter block holds the parametric model's (sok3/model.h) */
_Static_assert(SOK3_PARAMETRIC_NPAR <= SOK3_BATCH_NPAR, "SOK3_BATCH_NPAR below the parametric model's npar");

#define SOK3_REAL SOK3_REAL_DOUBLE
#include "real_math.h"
#include "exact_add_impl.h"
#include "exact_impl.h"
#include "steppers_impl.h"
#include "batch_impl.h"

#define SOK3_REAL SOK3_REAL_LONG
#include "real_math.h"
#include "exact_add_impl.h"
#include "exact_impl.h"
#include "steppers_impl.h"
#include "batch_impl.h"

#ifdef SOK3_HAVE_FLOAT128
#define SOK3_REAL SOK3_REAL_QUAD
#include "real_math.h"
#include "exact_add_impl.h"
#include "exact_impl.h"
#include "steppers_impl.h"
#include "batch_impl.h"
#endif
