/* libsok3: the Lewis-Simo and Munthe-Kaas steppers, instantiated for each real type from
 * steppers_impl.h (the same code for double, long double and binary128). */
#include <string.h>

#include "sok3/stepper.h"

#include <float.h>

#define SOK3_R double
#define SOK3_EPS DBL_EPSILON
#define SOK3_F(name) name
#define SOK3_MODEL sok3_model
#define SOK3_WS sok3_workspace
#include "steppers_impl.h"
#undef SOK3_R
#undef SOK3_EPS
#undef SOK3_F
#undef SOK3_MODEL
#undef SOK3_WS

#define SOK3_R long double
#define SOK3_EPS LDBL_EPSILON
#define SOK3_F(name) name##_l
#define SOK3_MODEL sok3_model_l
#define SOK3_WS sok3_workspace_l
#include "steppers_impl.h"
#undef SOK3_R
#undef SOK3_EPS
#undef SOK3_F
#undef SOK3_MODEL
#undef SOK3_WS

#ifdef SOK3_HAVE_FLOAT128
#define SOK3_R sok3_float128
#define SOK3_EPS 0x1p-112 /* binary128: 2^-112 */
#define SOK3_F(name) name##_q
#define SOK3_MODEL sok3_model_q
#define SOK3_WS sok3_workspace_q
#include "steppers_impl.h"
#undef SOK3_R
#undef SOK3_EPS
#undef SOK3_F
#undef SOK3_MODEL
#undef SOK3_WS
#endif

const sok3_stepper sok3_lewis_simo = {"lewis_simo", 2, SOK3_METHOD_LEWIS_SIMO, sok3_ls_step};
const sok3_stepper sok3_munthe_kaas = {"munthe_kaas", 2, SOK3_METHOD_MUNTHE_KAAS, sok3_mk_step};

const sok3_stepper *sok3_stepper_find(const char *name)
{
    if (!name) return NULL;
    if (strcmp(name, sok3_lewis_simo.name) == 0) return &sok3_lewis_simo;
    if (strcmp(name, sok3_munthe_kaas.name) == 0) return &sok3_munthe_kaas;
    return NULL;
}
