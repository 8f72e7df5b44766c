/* sok3: the Jacobi-elliptic closed form of the forced Euler equations (MATH.md 2), in long double.
 *
 * Pi_dot_i = b_i Pi_j Pi_k, b_i = (1 - eps_i) a_i, a = (1/I3 - 1/I2, 1/I1 - 1/I3, 1/I2 - 1/I1),
 * from Pi0 = (0, d, g) on the orbit about Pi2:
 *   Pi(t) = (al sn(lam t|m), d dn(lam t|m), g cn(lam t|m)),
 *   lam = d sqrt(-b1 b3), al = b1 d g / lam, m = b2 g^2 / (b3 d^2).
 * sn, cn, dn by the arithmetic-geometric mean (descending Landen transformation, A&S 16.4), with
 * the imaginary-modulus transformation for m < 0 (A&S 16.10). No allocation, no printing. */
#ifndef SOK3_PAPER_ELLIPTIC_H
#define SOK3_PAPER_ELLIPTIC_H

#ifdef __cplusplus
extern "C" {
#endif

/* sn, cn, dn of (u | m) for m < 1. Returns 0, or SOK3_EDOMAIN (m >= 1 or not finite: outputs
 * untouched). Accurate to a few long double ulps times |u|. */
int sok3_jacobi_sncndn(long double u, long double m, long double *sn, long double *cn, long double *dn);

/* The orbit about Pi2 through Pi0 = (0, d, g): its parameters. */
typedef struct sok3_elliptic_orbit {
    long double b[3];     /* b_i = (1 - eps_i) a_i */
    long double d, g;     /* Pi0 = (0, d, g) */
    long double lam, al, m;
    long double period;   /* 4 K(m) / lam */
} sok3_elliptic_orbit;

/* Set up the orbit. Errors: SOK3_EINVAL (NULL, pi0[0] != 0, d = 0), SOK3_EDOMAIN (-b1 b3 <= 0,
 * or m >= 1: not an orbit about Pi2). */
int sok3_elliptic_orbit_init(sok3_elliptic_orbit *o, const long double inertia[3], const long double gains[3],
                             const long double pi0[3]);

/* Pi(t) on the orbit. */
void sok3_elliptic_pi(const sok3_elliptic_orbit *o, long double t, long double pi[3]);

#ifdef __cplusplus
}
#endif

#endif /* SOK3_PAPER_ELLIPTIC_H */
