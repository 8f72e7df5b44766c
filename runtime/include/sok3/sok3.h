/* sok3: the umbrella header of libsok3 (the runtime), and binding the parametric model. */
#ifndef SOK3_SOK3_H
#define SOK3_SOK3_H

#include <stddef.h>

#include "sok3/attitude.h"
#include "sok3/model.h"
#include "sok3/status.h"
#include "sok3/stepper.h"
#include "sok3/trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Bind the parametric model to a body and gains.
 * In:  inertia (I1 > I2 > I3 > 0, I_i + I_j >= I_k), gains (eps_i != 1), par with npar slots
 *      (at least sok3_parametric.npar).
 * Out: *m, a copy of sok3_parametric with par, inertia, gains, kdiag, sdiag and gdiag set; the
 *      scene fields (pi0, attitude0, dt, t_end) are zero for the caller to set.
 * Errors: SOK3_EINVAL (NULL, npar too small), SOK3_ENONFINITE (non-finite input), SOK3_EDOMAIN
 *      (the body or gains are outside the model's domain). On error *m and par are unchanged. */
int sok3_model_bind(sok3_model *m, const double inertia[3], const double gains[3], double *par, size_t npar);
/* The same for the long double and binary128 parametric models. */
int sok3_model_bind_l(sok3_model_l *m, const long double inertia[3], const long double gains[3], long double *par,
                      size_t npar);
#ifdef SOK3_HAVE_FLOAT128
int sok3_model_bind_q(sok3_model_q *m, const sok3_float128 inertia[3], const sok3_float128 gains[3],
                      sok3_float128 *par, size_t npar);
#endif

#ifdef __cplusplus
}
#endif

#endif /* SOK3_SOK3_H */
