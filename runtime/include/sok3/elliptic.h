/* sok3: Jacobi elliptic functions and elliptic integrals of the first kind (MATH.md 2a), the base
 * of the exact flow. Every function takes the complementary parameter mc = 1 - m itself, never
 * m: near the separatrix (m -> 1) the small quantities dn ~ sqrt(mc) and K ~ log(1/mc) depend on
 * mc, and 1 - m formed from a rounded m would lose them (at mc = 1e-12 in double, 1 - m keeps 4
 * digits of mc).
 *
 * Pure math functions: no allocation, no printing, no status; every loop has a fixed bound. An
 * argument outside the domain (mc outside [0, 1], NaN, a non-finite u or phi, a negative or
 * non-finite R_F argument) gives NaN results. Output pointers must be valid (they are not
 * checked). */
#ifndef SOK3_ELLIPTIC_H
#define SOK3_ELLIPTIC_H

#include "sok3/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The API, for a real type R with the name suffix S (none: double, _l: long double, _q:
 * binary128), stamped for each type below by SOK3_ELLIPTIC_API(R, S); the names here are the
 * double ones. m = 1 - mc, K = K(m), k' = sqrt(mc); e = the type's SOK3_EPS / 2.
 *
 * sok3_jacobi(u, mc, &sn, &cn, &dn): sn(u|m), cn(u|m), dn(u|m) for finite u and 0 <= mc <= 1
 * (mc = 0: tanh u, sech u, sech u; mc = 1: sin u, cos u, 1). Each value f is that at an argument
 * within a few e relative, |f - f(u)| <= C e (|f| + |u f'(u)|) with C < 10 measured (MATH.md
 * 2a), for every mc: dn keeps its relative accuracy where it is ~ k' (u near an odd multiple of
 * K), and so do cn and dn near K/2 (~ k'^(1/2)). u is reduced exactly modulo the computed 4K, so
 * beyond the first period the error is that of u (1 + d), |d| <= K's relative error (a few e):
 * an absolute phase error growing like |u|. |sn|, |cn| <= 1 for every finite u.
 *
 * sok3_jacobi_par_init(&jp, mc), sok3_jacobi_at(u, &jp, &sn, &cn, &dn): the same, bit for bit, as
 * sok3_jacobi(u, mc, ...), with what depends on mc alone (K, k', the series' polynomials in mc)
 * computed once by sok3_jacobi_par_init: for many arguments on one parameter (the exact flow's orbits).
 * The fields of sok3_jacobi_par are the evaluation's own; read only mc and k = sok3_ellipk(mc).
 *
 * sok3_ellipk(mc): K(m) = pi / (2 AGM(1, k')) for 0 < mc <= 1; +Inf for mc = 0.
 *
 * sok3_ellipf(phi, mc): F(phi|m) for finite phi and 0 <= mc <= 1: on phi = n pi + phi_r with
 * |phi_r| <= pi/2, sin(phi_r) R_F(cos^2 phi_r, cos^2 phi_r + mc sin^2 phi_r, 1) + 2 n K (the
 * type's sin and cos of phi do the reduction), so sn(F(phi|m)|m) = sin(phi), cn = cos(phi).
 * mc = 0: atanh(sin(phi)) for |phi| < pi/2, +-Inf beyond; mc = 1: phi.
 *
 * sok3_carlson_rf(x, y, z): Carlson's R_F(x, y, z) for finite x, y, z >= 0 with at most one of
 * them zero (+Inf for two or three zeros), by duplication. */
#define SOK3_ELLIPTIC_API(R, S)                                \
    typedef struct sok3_jacobi_par##S {                        \
        R mc, k, kc;                                           \
        R poly[11];                                            \
    } sok3_jacobi_par##S;                                      \
    void sok3_jacobi##S(R u, R mc, R *sn, R *cn, R *dn);       \
    void sok3_jacobi_par_init##S(sok3_jacobi_par##S *jp, R mc);\
    void sok3_jacobi_at##S(R u, const sok3_jacobi_par##S *jp, R *sn, R *cn, R *dn); \
    R sok3_ellipk##S(R mc);                                    \
    R sok3_ellipf##S(R phi, R mc);                             \
    R sok3_carlson_rf##S(R x, R y, R z)

SOK3_ELLIPTIC_API(double, );
SOK3_ELLIPTIC_API(long double, _l);
#ifdef SOK3_HAVE_FLOAT128
SOK3_ELLIPTIC_API(sok3_float128, _q);
#endif

#ifdef __cplusplus
}
#endif

#endif /* SOK3_ELLIPTIC_H */
