/* libsok3: binding the parametric model to a body and gains. */
#include <math.h>
#include <string.h>

#include "sok3/sok3.h"
#include "sok3_parametric.h"

/* sok3_model_bind for each real type (sok3.h): the same checks and binding, written once. */
#define SOK3_DEFINE_BIND(NAME, MODEL, R, PARAMETRIC)                                                    \
    int NAME(MODEL *m, const R inertia[3], const R gains[3], R *par, size_t npar)                       \
    {                                                                                                   \
        if (!m || !inertia || !gains || !par || npar < PARAMETRIC.npar) return SOK3_EINVAL;            \
        for (int i = 0; i < 3; ++i) /* finite: x - x is 0, NaN for Inf and NaN */                      \
            if (!(inertia[i] - inertia[i] == 0) || !(gains[i] - gains[i] == 0)) return SOK3_ENONFINITE; \
        /* The scene rules (scene.cpp): I1 > I2 > I3 > 0, triangle inequalities, eps_i != 1          \
         * (otherwise I_i (1 - eps_i) = 0 and H is undefined). */                                      \
        if (!(inertia[2] > 0 && inertia[1] > inertia[2] && inertia[0] > inertia[1])) return SOK3_EDOMAIN; \
        if (!(inertia[1] + inertia[2] >= inertia[0])) return SOK3_EDOMAIN;                             \
        for (int i = 0; i < 3; ++i)                                                                     \
            if (gains[i] == 1) return SOK3_EDOMAIN;                                                     \
        MODEL b = PARAMETRIC;                                                                           \
        PARAMETRIC.bind(inertia, gains, par);                                                           \
        b.par = par;                                                                                    \
        for (int i = 0; i < 3; ++i) {                                                                   \
            b.inertia[i] = inertia[i];                                                                  \
            b.gains[i] = gains[i];                                                                      \
        }                                                                                               \
        b.diagonals(par, b.kdiag, b.sdiag, b.gdiag);                                                    \
        *m = b;                                                                                         \
        return SOK3_OK;                                                                                 \
    }

SOK3_DEFINE_BIND(sok3_model_bind, sok3_model, double, sok3_parametric)
SOK3_DEFINE_BIND(sok3_model_bind_l, sok3_model_l, long double, sok3_parametric_l)
#ifdef SOK3_HAVE_FLOAT128
SOK3_DEFINE_BIND(sok3_model_bind_q, sok3_model_q, sok3_float128, sok3_parametric_q)
#endif
