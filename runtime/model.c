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

int sok3_model_bind(sok3_model *m, const double inertia[3], const double gains[3], double *par, size_t npar)
{
    if (!m || !inertia || !gains || !par || npar < sok3_parametric.npar) return SOK3_EINVAL;
    for (int i = 0; i < 3; ++i)
        if (!isfinite(inertia[i]) || !isfinite(gains[i])) return SOK3_ENONFINITE;
    /* The scene rules (scene.cpp): I1 > I2 > I3 > 0, triangle inequalities, eps_i != 1
     * (otherwise I_i (1 - eps_i) = 0 and H is undefined). */
    if (!(inertia[2] > 0 && inertia[1] > inertia[2] && inertia[0] > inertia[1])) return SOK3_EDOMAIN;
    if (!(inertia[1] + inertia[2] >= inertia[0])) return SOK3_EDOMAIN;
    for (int i = 0; i < 3; ++i)
        if (gains[i] == 1.0) return SOK3_EDOMAIN;
    sok3_model b = sok3_parametric;
    sok3_parametric.bind(inertia, gains, par);
    b.par = par;
    for (int i = 0; i < 3; ++i) {
        b.inertia[i] = inertia[i];
        b.gains[i] = gains[i];
    }
    b.diagonals(par, b.kdiag, b.sdiag, b.gdiag);
    *m = b;
    return SOK3_OK;
}
