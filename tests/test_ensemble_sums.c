/* The exact sums behind the ensemble's mean and standard deviation (apps/sok3/ensemble_sums.h),
 * against GMP's rationals: the mean and variance computed exactly and rounded here by comparing
 * with the midpoints between neighbouring doubles, not by the code under test. */
#include <criterion/criterion.h>
#include <float.h>
#include <gmp.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ensemble_sums.h"
#include "exact_moments.h"

/* the scratch words of exact_sums_add, zero between its calls (so one serves every call here) */
static exact_sums_scratch *scratch(void)
{
    static exact_sums_scratch *w;
    if (!w) w = exact_sums_scratch_new();
    cr_assert(w);
    return w;
}


static void check(const double *x, size_t n, const char *what)
{
    exact_sums s;
    exact_sums_init(&s);
    exact_sums_add(&s, x, n, scratch());
    double m, sd, want_m, want_sd;
    exact_sums_result(&s, &m, &sd);
    exact_moments(x, n, &want_m, &want_sd);
    cr_assert_eq(exact_bits_of(m), exact_bits_of(want_m), "%s: mean %a, exactly rounded %a", what, m, want_m);
    if (isnan(want_sd)) cr_assert(isnan(sd), "%s: sd %a of one value, not NaN", what, sd);
    else cr_assert_eq(exact_bits_of(sd), exact_bits_of(want_sd), "%s: sd %a, the exact root rounded %a", what, sd, want_sd);
}

static uint64_t state = 0x9e3779b97f4a7c15u;
static uint64_t next(void)
{
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return state;
}
static double uniform(void) { return (double)(next() >> 11) * 0x1p-53; }

Test(exact_sums, mean_and_sd_are_the_exact_values_rounded_once)
{
    enum { N = 4000 };
    static double x[N];
    /* a large common part: the two-pass sums in floating point lose digits of sd here */
    for (int k = 0; k < N; ++k) x[k] = 1e8 + uniform();
    check(x, N, "1e8 + U(0, 1)");
    for (int k = 0; k < N; ++k) x[k] = 0.5 + 1e-9 * uniform();
    check(x, N, "0.5 + 1e-9 U(0, 1)");
    /* random bit patterns, both signs, exponents over +-2^200 */
    for (int round = 0; round < 20; ++round) {
        const size_t n = 2 + next() % N;
        for (size_t k = 0; k < n; ++k) {
            const uint64_t e = 1023 - 200 + next() % 401;
            const uint64_t u = (next() & (UINT64_C(1) << 63 | ((UINT64_C(1) << 52) - 1))) | e << 52;
            memcpy(&x[k], &u, sizeof u);
        }
        check(x, n, "random bits");
    }
    /* values that cancel but for one: the mean of that one over n */
    for (int k = 0; k < N; k += 2) x[k] = ldexp(uniform(), (int)(next() % 600) - 300), x[k + 1] = -x[k];
    x[N - 1] = 3.0;
    check(x, N, "pairs +-x and 3");
    check(x, 1, "one value");
    const double two[2] = {1.0, 1.0 + DBL_EPSILON};
    check(two, 2, "1 and its neighbour");
    const double cancel[5] = {1.0, -1.0, 0.0, -0.0, 2.0}; /* mantissas that cancel, squares that do not */
    check(cancel, 5, "1, -1, 0, -0, 2");
}

/* The root of the variance rounded to 53 bits and then rounded again, as sd was, is an ulp off the
 * exact root rounded once in about one set in eight of these small sets of a random number of bits;
 * and at the ends of the range: subnormal sd, and sd about DBL_MAX (a pair +-a: sqrt(2) a), where
 * the root rounds to DBL_MAX or overflows. */
Test(exact_sums, sd_is_the_exact_root_rounded_once)
{
    double x[8];
    for (int round = 0; round < 20000; ++round) {
        const size_t n = 2 + next() % 7;
        const int bits = 1 + (int)(next() % 53);
        for (size_t k = 0; k < n; ++k) x[k] = ldexp((double)(next() >> (64 - bits)), (int)(next() % 64) - 32 - bits);
        check(x, n, "small sets");
    }
    for (int round = 0; round < 2000; ++round) {
        const size_t n = 2 + next() % 7;
        for (size_t k = 0; k < n; ++k) x[k] = ldexp((double)(next() >> 52), -1074);
        check(x, n, "subnormal sd");
    }
    double a = nextafter(DBL_MAX / sqrt(2), 0);
    for (int i = 0; i < 8; ++i, a = nextafter(a, INFINITY)) {
        const double pair[2] = {a, -a};
        check(pair, 2, "sd about DBL_MAX");
    }
    const double most[2] = {DBL_MAX, -DBL_MAX};
    check(most, 2, "sd beyond DBL_MAX");
}

Test(exact_sums, beyond_the_range_of_the_sums_in_floating_point)
{
    /* a sum above DBL_MAX still has its mean, and a variance above it its sd */
    const double big[4] = {1.5e308, 1.5e308, 1.5e308, 1.7e308};
    exact_sums s;
    exact_sums_init(&s);
    exact_sums_add(&s, big, 4, scratch());
    double m, sd;
    exact_sums_result(&s, &m, &sd);
    cr_assert_eq(m, (double)(((long double)big[0] + big[1] + big[2] + big[3]) / 4)); /* (exact in long double) */
    cr_assert(fabs(sd / 1e307 - 1) < 1e-15, "sd of 1.5, 1.5, 1.5, 1.7 e308: %a", sd);
    check(big, 4, "near DBL_MAX");
    const double tiny[3] = {0x1p-1000, 0x1.8p-1000, 0x1p-999}; /* its variance is below 2^-1074 */
    check(tiny, 3, "near 2^-1000");
    /* subnormals: the mean of (1, 3, 5, 7, 9) 2^-1074 is 5 2^-1074 */
    double sub[5];
    for (int k = 0; k < 5; ++k) sub[k] = ldexp(1 + 2 * k, -1074);
    exact_sums_init(&s);
    exact_sums_add(&s, sub, 5, scratch());
    exact_sums_result(&s, &m, &sd);
    cr_assert_eq(m, ldexp(5, -1074), "%a", m);
    const double odd[2] = {0x1p-1074, 0x1p-1073}; /* 1.5 units: ties to even, 2 */
    exact_sums_init(&s);
    exact_sums_add(&s, odd, 2, scratch());
    exact_sums_result(&s, &m, &sd);
    cr_assert_eq(m, 0x1p-1073);
}

Test(exact_sums, not_finite_values_give_what_floating_point_would)
{
    double m, sd;
    exact_sums s;
    const double a[3] = {1, INFINITY, 2}, b[3] = {1, INFINITY, -INFINITY}, c[3] = {1, NAN, 2};
    exact_sums_init(&s), exact_sums_add(&s, a, 3, scratch()), exact_sums_result(&s, &m, &sd);
    cr_assert(m == INFINITY && isnan(sd));
    exact_sums_init(&s), exact_sums_add(&s, b, 3, scratch()), exact_sums_result(&s, &m, &sd);
    cr_assert(isnan(m) && isnan(sd));
    exact_sums_init(&s), exact_sums_add(&s, c, 3, scratch()), exact_sums_result(&s, &m, &sd);
    cr_assert(isnan(m) && isnan(sd));
}

Test(exact_sums, any_grouping_merges_into_the_same_bits)
{
    enum { N = 3000 };
    static double x[N];
    for (int k = 0; k < N; ++k) x[k] = ldexp(uniform() - 0.3, (int)(next() % 80) - 40);
    exact_sums whole, part[3], merged, reversed;
    exact_sums_init(&whole), exact_sums_add(&whole, x, N, scratch());
    const size_t cut[4] = {0, 17, 2000, N};
    for (int p = 0; p < 3; ++p) exact_sums_init(&part[p]), exact_sums_add(&part[p], x + cut[p], cut[p + 1] - cut[p], scratch());
    /* settled parts added member by member, as MPI_SUM over MPI_INT64_T adds them (sok3 ensemble's
     * reduction over the ranks), in two orders */
    exact_sums_init(&merged), exact_sums_init(&reversed);
    int64_t *mw = (int64_t *)(void *)&merged, *rw = (int64_t *)(void *)&reversed;
    for (int p = 0; p < 3; ++p) exact_sums_settle(&part[p]);
    for (int p = 0; p < 3; ++p)
        for (size_t i = 0; i < sizeof merged / sizeof(int64_t); ++i)
            mw[i] += ((const int64_t *)(const void *)&part[p])[i], rw[i] += ((const int64_t *)(const void *)&part[2 - p])[i];
    double m[3], sd[3];
    exact_sums_result(&whole, &m[0], &sd[0]);
    exact_sums_result(&merged, &m[1], &sd[1]);
    exact_sums_result(&reversed, &m[2], &sd[2]);
    for (int i = 1; i < 3; ++i) cr_assert(exact_bits_of(m[i]) == exact_bits_of(m[0]) && exact_bits_of(sd[i]) == exact_bits_of(sd[0]));
    check(x, N, "the whole");
}

Test(exact_sums, the_carries_survive_2_to_the_30_values)
{
    /* the scratch words and digits the widest value reaches take their largest parts, 2^30 times (the
     * digits' carries are propagated every 2^29 values): the mean is still the value and sd 0 */
    enum { BLOCK = 4096 };
    static double x[BLOCK];
    const double v = -ldexp((double)((UINT64_C(1) << 53) - 1), 31 - 52);
    for (int k = 0; k < BLOCK; ++k) x[k] = v;
    exact_sums s;
    exact_sums_init(&s);
    for (long b = 0; b < (1L << 30) / BLOCK + 3; ++b) exact_sums_add(&s, x, BLOCK, scratch());
    double m, sd;
    exact_sums_result(&s, &m, &sd);
    cr_assert_eq(m, v, "%a", m);
    cr_assert_eq(sd, 0.0, "%a", sd);
}
