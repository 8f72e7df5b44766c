/* libsok3: scene lookup, binding of the parametric model, status strings. */
#include <math.h>
#include <string.h>

#include "sok3/sok3.h"
#include "sok3_parametric.h"

const char *sok3_strerror(int status)
{
    switch (status) {
    case SOK3_OK: return "success";
    case SOK3_EINVAL: return "invalid argument";
    case SOK3_EDOMAIN: return "argument outside the model's domain";
    case SOK3_ESINGULAR: return "Cayley pole: det(1 - X^K/2) vanished or changed sign";
    case SOK3_ENOCONV: return "Newton iteration did not converge";
    case SOK3_ENONFINITE: return "non-finite value";
    case SOK3_ESINK: return "the output sink refused a row";
    default: return "unknown status";
    }
}

const sok3_model *sok3_scene_find(const char *name)
{
    if (!name) return NULL;
    for (size_t i = 0; i < sok3_nscenes; ++i)
        if (strcmp(sok3_scenes[i]->name, name) == 0) return sok3_scenes[i];
    return NULL;
}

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
