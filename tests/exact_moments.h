/* The reference of the ensemble's mean and standard deviation for the tests: computed exactly with
 * GMP's rationals and rounded here (by comparison with the midpoints between neighbouring doubles),
 * not by the code under test (apps/sok3/ensemble_sums.c). */
#ifndef SOK3_TESTS_EXACT_MOMENTS_H
#define SOK3_TESTS_EXACT_MOMENTS_H

#include <float.h>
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

/* (a + b)^2 / 4 into m: the square of the midpoint of the doubles a and b (b = inf: 2^1024, where
 * the doubles would go on) */
static void exact_midpoint_squared(mpq_t m, double a, double b)
{
    mpq_t t;
    mpq_init(t);
    mpq_set_d(m, a);
    if (isinf(b)) mpq_set_ui(t, 1, 1), mpq_mul_2exp(t, t, 1024);
    else mpq_set_d(t, b);
    mpq_add(m, m, t);
    mpq_div_2exp(m, m, 1);
    mpq_mul(m, m, m);
    mpq_clear(t);
}

/* sqrt(q) rounded to the nearest double, ties to even (q > 0; subnormal, or beyond DBL_MAX: inf, as
 * IEEE 754 rounds): the root of q scaled by an even power of two into [1, 8) is within an ulp or
 * two, and is stepped to the double whose midpoints with its neighbours, squared, enclose q. */
static double exact_sqrt_nearest(const mpq_t q)
{
    mpq_t w, m;
    mpq_inits(w, m, NULL);
    long e = (long)mpz_sizeinbase(mpq_numref(q), 2) - (long)mpz_sizeinbase(mpq_denref(q), 2) - 1;
    e -= e & 1;
    if (e > 0) mpq_div_2exp(w, q, (unsigned long)e);
    else mpq_mul_2exp(w, q, (unsigned long)-e);
    double r = ldexp(sqrt(exact_nearest(w)), (int)(e / 2));
    if (r > DBL_MAX) r = DBL_MAX;
    for (int moved = 1; moved && r <= DBL_MAX;) {
        const double up = nextafter(r, INFINITY), down = nextafter(r, 0);
        const int odd = (int)(exact_bits_of(r) & 1);
        exact_midpoint_squared(m, r, up);
        int c = mpq_cmp(q, m);
        if ((moved = c > 0 || (c == 0 && odd))) {
            r = up;
            continue;
        }
        if (r == 0) break;
        exact_midpoint_squared(m, down, r);
        c = mpq_cmp(q, m);
        if ((moved = c < 0 || (c == 0 && odd))) r = down;
    }
    mpq_clears(w, m, NULL);
    return r;
}

/* The mean and sd of x[0 .. n-1] as sok3 ensemble defines them (apps/sok3/ensemble_sums.h): the exact
 * mean and the exact root of the exact variance, each rounded once; sd NaN for n = 1. */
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
    *sd = n < 2 ? (double)NAN : mpq_sgn(v) > 0 ? exact_sqrt_nearest(v) : 0.0;
    mpq_clears(s1, s2, v, t, NULL);
}

#endif /* SOK3_TESTS_EXACT_MOMENTS_H */
