/* Jacobi elliptic functions and elliptic integrals of the first kind for one real type (MATH 2a);
 * included by elliptic.c once per type after real_math.h. See sok3/elliptic.h for the contract. */

/* Finite: x - x is 0 for finite x and NaN for Inf and NaN (as in steppers_impl.h). */
#define FINITE(x) ((x) - (x) == 0)
#define NAN_ ((SOK3_R)NAN)
#define INF_ ((SOK3_R)INFINITY)

/* Iteration bounds, far above what any argument of the type needs (MATH 2a). */
#define AGM_MAX 64
#define DUPLICATIONS_MAX 100

#include "jacobi_impl.h" /* SC_TERMS, sc's pieces, the reduction */

/* K for 0 < mc <= 1 by the AGM (DLMF 19.8.5), and *kc = sqrt(mc). With d = a - b, s = a + b,
 * K = pi/s (1 + (d/s)^2/4 + 9 (d/s)^4/64 + ...) (one more AGM step and the series of K at small
 * parameter), so (d/s)^4 <= u ends the iteration (MATH 2a). */
static SOK3_R SOK3_F(agm_k_)(SOK3_R mc, SOK3_R *kc)
{
    SOK3_R a = 1, b = SOK3_SQRT(mc);
    *kc = b;
    for (int i = 0; i < AGM_MAX; ++i) {
        const SOK3_R d = a - b, s = a + b, d2 = d * d, s2 = s * s;
        if (!(d2 * d2 > SOK3_EPS / 2 * s2 * s2)) return JACOBI_PI * (s2 + d2 / 4) / (s2 * s);
        b = SOK3_SQRT(a * b);
        a = s / 2;
    }
    return JACOBI_PI / (a + b);
}

/* The values P_j(mc), j = 1..SC_TERMS, of the integer polynomials P_j of T'' = (1 + mc) T +
 * 2 mc T^3 (MATH 2a) into p[1..SC_TERMS]: the part of the series of sc(z|m) that depends on mc
 * alone. Row j of the table holds the coefficients of mc^0..mc^j (palindromic). */
static void SOK3_F(sc_polys_)(SOK3_R mc, SOK3_R p[SC_TERMS + 1])
{
    static const SOK3_R p_coef[] = {
        1, 1,                                                                   /* P_1 */
        1, 14, 1,                                                               /* P_2 */
        1, 135, 135, 1,                                                         /* P_3 */
        1, 1228, 5478, 1228, 1,                                                 /* P_4 */
        1, 11069, 165826, 165826, 11069, 1,                                     /* P_5 */
        1, 99642, 4494351, 13180268, 4494351, 99642, 1,                         /* P_6 */
        1, 896803, 116294673, 834687179, 834687179, 116294673, 896803, 1,       /* P_7 */
        1, 8071256, 2949965020, 47152124264, 109645021894, 47152124264, 2949965020, 8071256, 1,
        1, 72641337, 74197080276, 2504055894564, 11966116940238, 11966116940238, 2504055894564,
        74197080276, 72641337, 1,
        1, 653772070, 1859539731885, 128453495887560, 1171517154238290, 2347836365864484,
        1171517154238290, 128453495887560, 1859539731885, 653772070, 1,
    };
    const SOK3_R *row = p_coef;
    p[0] = 0; /* unused */
    for (int j = 1; j <= SC_TERMS; ++j) {
        SOK3_R v = row[j];
        for (int i = j - 1; i >= 0; --i) v = v * mc + row[i];
        p[j] = v;
        row += j + 1;
    }
}

/* sc(x|m) for 0 <= x <= K/2 (the pole is at K): the series at x / 2^n <= SC_RANGE, then n
 * duplications (sc_double_). */
static SOK3_R SOK3_F(sc_)(SOK3_R x, SOK3_R mc, const SOK3_R p[SC_TERMS + 1])
{
    int n;
    x = SOK3_F(sc_halve_)(x, &n);
    const SOK3_R x2 = x * x;
    SOK3_R sum = p[SC_TERMS];
    for (int j = SC_TERMS; j >= 2; --j) sum = SOK3_F(sc_term_)(sum, p[j - 1], x2, j);
    x = SOK3_F(sc_last_)(sum, x, x2);
    for (int i = 0; i < n; ++i) x = SOK3_F(sc_double_)(x, mc);
    return x;
}

/* sn, cn, dn(u | jp->mc), jp from sok3_jacobi_par_init. */
static void SOK3_F(jacobi_)(SOK3_R u, const SOK3_F(sok3_jacobi_par) *jp, SOK3_R *sn, SOK3_R *cn, SOK3_R *dn)
{
    const SOK3_R mc = jp->mc;
    if (!(mc >= 0 && mc <= 1) || !FINITE(u)) {
        *sn = *cn = *dn = NAN_;
        return;
    }
    if (mc == 0) {
        *sn = SOK3_TANH(u);
        *cn = *dn = 1 / SOK3_COSH(u);
        return;
    }
    if (mc == 1) {
        *sn = SOK3_SIN(u);
        *cn = SOK3_COS(u);
        *dn = 1;
        return;
    }
    SOK3_R z, s, c, d;
    int far, neg, flip;
    SOK3_F(jacobi_reduce_)(u, jp->k, &z, &far, &neg, &flip, 0);
    const SOK3_R t = SOK3_F(sc_)(z, mc, jp->poly);
    SOK3_F(jacobi_from_sc_)(t, mc, jp->kc, far, &s, &c, &d);
    *sn = neg ? -s : s;
    *cn = flip ? -c : c;
    *dn = d;
}

void SOK3_F(sok3_jacobi_par_init)(SOK3_F(sok3_jacobi_par) * jp, SOK3_R mc)
{
    memset(jp, 0, sizeof *jp);
    jp->mc = mc;
    jp->k = SOK3_F(sok3_ellipk)(mc);
    if (!(mc > 0 && mc < 1)) return; /* the closed forms (mc = 0, 1) or NaN: nothing more */
    jp->kc = SOK3_SQRT(mc);          /* agm_k_'s k' */
    SOK3_F(sc_polys_)(mc, jp->poly);
}

void SOK3_F(sok3_jacobi_at)(SOK3_R u, const SOK3_F(sok3_jacobi_par) * jp, SOK3_R *sn, SOK3_R *cn, SOK3_R *dn)
{
    SOK3_F(jacobi_)(u, jp, sn, cn, dn);
}

void SOK3_F(sok3_jacobi)(SOK3_R u, SOK3_R mc, SOK3_R *sn, SOK3_R *cn, SOK3_R *dn)
{
    SOK3_F(sok3_jacobi_par) jp;
    SOK3_F(sok3_jacobi_par_init)(&jp, mc);
    SOK3_F(jacobi_)(u, &jp, sn, cn, dn);
}

SOK3_R SOK3_F(sok3_ellipk)(SOK3_R mc)
{
    if (!(mc >= 0 && mc <= 1)) return NAN_;
    if (mc == 0) return INF_;
    SOK3_R kc;
    return SOK3_F(agm_k_)(mc, &kc);
}

/* Carlson's duplication (DLMF 19.36.1; Carlson 1995). After n steps X, Y, Z = (A_0 - x_0, ...) /
 * (4^n A_n) are at most e = Q / (4^n A_n), and the series to 7th order leaves less than
 * 0.2 e^8 / (1 - e) (MATH 2a): stop at e^8 <= u. */
SOK3_R SOK3_F(sok3_carlson_rf)(SOK3_R x, SOK3_R y, SOK3_R z)
{
    if (!(x >= 0 && y >= 0 && z >= 0) || !FINITE(x) || !FINITE(y) || !FINITE(z)) return NAN_;
    if ((x == 0) + (y == 0) + (z == 0) >= 2) return INF_;
    const SOK3_R a0 = (x + y + z) / 3, dx = a0 - x, dy = a0 - y, dz = a0 - z;
    SOK3_R q = SOK3_FABS(dx), a = a0, f = 1;
    if (SOK3_FABS(dy) > q) q = SOK3_FABS(dy);
    if (SOK3_FABS(dz) > q) q = SOK3_FABS(dz);
    for (int n = 0; n < DUPLICATIONS_MAX; ++n) {
        const SOK3_R e = q * f / a, e2 = e * e, e4 = e2 * e2;
        if (!(e4 * e4 > SOK3_EPS / 2)) break;
        const SOK3_R sx = SOK3_SQRT(x), sy = SOK3_SQRT(y), sz = SOK3_SQRT(z);
        const SOK3_R lam = sx * (sy + sz) + sy * sz;
        a = (a + lam) / 4;
        x = (x + lam) / 4;
        y = (y + lam) / 4;
        z = (z + lam) / 4;
        f /= 4;
    }
    const SOK3_R X = dx * f / a, Y = dy * f / a, Z = -(X + Y);
    const SOK3_R e2 = X * Y - Z * Z, e3 = X * Y * Z;
    const SOK3_R p = e2 * (-(SOK3_R)1 / 10 + e2 * ((SOK3_R)1 / 24 - (SOK3_R)5 / 208 * e2)) +
                     e3 * ((SOK3_R)1 / 14 + e2 * (-(SOK3_R)3 / 44 + e2 / 16) + (SOK3_R)3 / 104 * e3);
    return (1 + p) / SOK3_SQRT(a);
}

SOK3_R SOK3_F(sok3_ellipf)(SOK3_R phi, SOK3_R mc)
{
    if (!(mc >= 0 && mc <= 1) || !FINITE(phi)) return NAN_;
    if (mc == 1) return phi;
    const SOK3_R s = SOK3_SIN(phi), c = SOK3_COS(phi);
    /* phi = n pi + phi_r: n nearest phi / pi, with the parity that makes cos(phi_r) = (-1)^n c >= 0
     * (at a half-integer phi / pi rounding may pick the wrong neighbour) */
    const SOK3_R q = phi / JACOBI_PI;
    SOK3_R n = SOK3_FLOOR(q + (SOK3_R)1 / 2);
    if ((SOK3_FMOD(n, 2) != 0) != (c < 0)) n += q > n ? 1 : -1;
    const SOK3_R sr = SOK3_FMOD(n, 2) != 0 ? -s : s, c2 = c * c;
    const SOK3_R fr = sr * SOK3_F(sok3_carlson_rf)(c2, c2 + mc * s * s, 1); /* DLMF 19.25.5 */
    return n == 0 ? fr : 2 * n * SOK3_F(sok3_ellipk)(mc) + fr; /* +-Inf for mc = 0 */
}

#undef FINITE
#undef JACOBI_PI
#undef NAN_
#undef INF_
#undef AGM_MAX
#undef HALVINGS_MAX
#undef DUPLICATIONS_MAX
#undef SC_TERMS
#undef SC_RANGE
