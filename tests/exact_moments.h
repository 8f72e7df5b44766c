/* The reference of the ensemble's mean and standard deviation for the tests: computed exactly with
 * GMP's rationals and rounded here (by comparison with the midpoints between neighbouring doubles),
 * not by the code under test (apps/sok3/ensemble_sums.c). */
#ifndef SOK3_TESTS_EXACT_MOMENTS_H
#define SOK3_TESTS_EXACT_MOMENTS_H

#include <gmp.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

static uint64_t exact_bits_of(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

/* q rounded to the nearest double, ties to even (q normal or zero: the tests keep it so). */
static double exact_nearest(const mpq_t q)
{
    const double t = mpq_get_d(q); /* truncated towards zero */
    if (mpq_sgn(q) == 0) return 0.0;
    const double u = nextafter(t, mpq_sgn(q) > 0 ? INFINITY : -INFINITY);
    mpq_t a, b, mid;
    mpq_inits(a, b, mid, NULL);
    mpq_set_d(a, t), mpq_set_d(b, u);
    mpq_add(mid, a, b);
    mpq_div_2exp(mid, mid, 1);
    int c = mpq_cmp(q, mid);
    if (mpq_sgn(q) < 0) c = -c; /* towards u: farther from zero */
    mpq_clears(a, b, mid, NULL);
    if (c > 0) return u;
    if (c < 0) return t;
    return exact_bits_of(t) & 1 ? u : t;
}

/* The mean and sd of x[0 .. n-1] as sok3 ensemble defines them (apps/sok3/ensemble_sums.h): the exact
 * mean rounded once; the square root of the exact variance rounded once to 53 bits. */
static void exact_moments(const double *x, size_t n, double *mean, double *sd)
{
    mpq_t s1, s2, v, t;
    mpq_inits(s1, s2, v, t, NULL);
    for (size_t k = 0; k < n; ++k) {
        mpq_set_d(v, x[k]);
        mpq_add(s1, s1, v);
        mpq_mul(v, v, v);
        mpq_add(s2, s2, v);
    }
    mpq_set_ui(t, (unsigned long)n, 1);
    mpq_div(v, s1, t);
    *mean = exact_nearest(v);
    /* (n S2 - S1^2) / (n (n - 1)) */
    mpq_mul(s2, s2, t);
    mpq_mul(v, s1, s1);
    mpq_sub(s2, s2, v);
    mpq_set_ui(t, (unsigned long)(n > 1 ? n * (n - 1) : 1), 1);
    mpq_div(v, s2, t);
    /* rounded to 53 bits at any exponent: scaled by an even power of two into [1, 8) first */
    *sd = 0.0;
    if (n > 1 && mpq_sgn(v) > 0) {
        long e = (long)mpz_sizeinbase(mpq_numref(v), 2) - (long)mpz_sizeinbase(mpq_denref(v), 2) - 1;
        e -= e & 1;
        if (e > 0) mpq_div_2exp(v, v, (unsigned long)e);
        else mpq_mul_2exp(v, v, (unsigned long)-e);
        *sd = ldexp(sqrt(exact_nearest(v)), (int)(e / 2));
    }
    mpq_clears(s1, s2, v, t, NULL);
}

#endif /* SOK3_TESTS_EXACT_MOMENTS_H */
