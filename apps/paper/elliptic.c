/* sok3: the Jacobi-elliptic closed form (elliptic.h, MATH.md 2). */
#include <float.h>
#include <math.h>
#include <stddef.h>

#include "elliptic.h"
#include "sok3/status.h"

enum { AGM_MAX = 40 };

/* 0 <= m < 1: A&S 16.4.3, the descending Landen (AGM) scheme. Sets *agm = a_N (K = pi/(2 a_N)). */
static void sncndn_unit(long double u, long double m, long double *sn, long double *cn, long double *dn,
                        long double *agm)
{
    long double a[AGM_MAX + 1], c[AGM_MAX + 1];
    long double an = 1, bn = sqrtl(1 - m);
    a[0] = 1;
    c[0] = sqrtl(m);
    int n = 0;
    while (n < AGM_MAX && fabsl(c[n]) > LDBL_EPSILON * an / 4) {
        const long double an1 = (an + bn) / 2, bn1 = sqrtl(an * bn), cn1 = (an - bn) / 2;
        an = an1;
        bn = bn1;
        ++n;
        a[n] = an;
        c[n] = cn1;
    }
    if (agm) *agm = an;
    long double phi = ldexpl(a[n] * u, n);
    for (int k = n; k > 0; --k) phi = (phi + asinl(c[k] / a[k] * sinl(phi))) / 2;
    const long double s = sinl(phi);
    *sn = s;
    *cn = cosl(phi);
    *dn = sqrtl(1 - m * s * s);
}

int sok3_jacobi_sncndn(long double u, long double m, long double *sn, long double *cn, long double *dn)
{
    if (!(m < 1) || !isfinite(m) || !isfinite(u) || !sn || !cn || !dn) return SOK3_EDOMAIN;
    if (m >= 0) {
        sncndn_unit(u, m, sn, cn, dn, NULL);
        return SOK3_OK;
    }
    /* A&S 16.10: m < 0, mu = -m/(1 - m) in (0, 1), v = u sqrt(1 - m). */
    const long double r = sqrtl(1 - m), mu = -m / (1 - m);
    long double s, c, d;
    sncndn_unit(u * r, mu, &s, &c, &d, NULL);
    *sn = s / (r * d);
    *cn = c / d;
    *dn = 1 / d;
    return SOK3_OK;
}

int sok3_elliptic_orbit_init(sok3_elliptic_orbit *o, const long double inertia[3], const long double gains[3],
                             const long double pi0[3])
{
    if (!o || !inertia || !gains || !pi0 || pi0[0] != 0 || pi0[1] == 0) return SOK3_EINVAL;
    const long double a[3] = {1 / inertia[2] - 1 / inertia[1], 1 / inertia[0] - 1 / inertia[2],
                              1 / inertia[1] - 1 / inertia[0]};
    sok3_elliptic_orbit r;
    for (int i = 0; i < 3; ++i) r.b[i] = (1 - gains[i]) * a[i];
    r.d = pi0[1];
    r.g = pi0[2];
    const long double q = -r.b[0] * r.b[2];
    if (!(q > 0) || r.b[2] == 0) return SOK3_EDOMAIN;
    r.lam = fabsl(r.d) * sqrtl(q);
    /* lam carries the sign of d so that Pi1_dot(0) = b1 d g = al lam holds for either sign */
    if (r.d < 0) r.lam = -r.lam;
    r.al = r.b[0] * r.d * r.g / r.lam;
    r.m = r.b[1] * r.g * r.g / (r.b[2] * r.d * r.d);
    if (!(r.m < 1) || !isfinite(r.m)) return SOK3_EDOMAIN;
    /* K(m) = pi / (2 AGM(1, sqrt(1 - m))); m < 0 through K(m) = K(mu) / sqrt(1 - m). */
    long double s, c, dn, agm;
    if (r.m >= 0) {
        sncndn_unit(0, r.m, &s, &c, &dn, &agm);
        r.period = 4 * (3.14159265358979323846264338327950288L / (2 * agm)) / fabsl(r.lam);
    } else {
        const long double mu = -r.m / (1 - r.m);
        sncndn_unit(0, mu, &s, &c, &dn, &agm);
        r.period = 4 * (3.14159265358979323846264338327950288L / (2 * agm)) / sqrtl(1 - r.m) / fabsl(r.lam);
    }
    *o = r;
    return SOK3_OK;
}

void sok3_elliptic_pi(const sok3_elliptic_orbit *o, long double t, long double pi[3])
{
    long double sn = NAN, cn = NAN, dn = NAN;
    sok3_jacobi_sncndn(o->lam * t, o->m, &sn, &cn, &dn);
    pi[0] = o->al * sn;
    pi[1] = o->d * dn;
    pi[2] = o->g * cn;
}
