/* Small NaN-aware comparison helpers for the Criterion tests (Criterion's float assertions
 * are absolute only). */
#ifndef SOK3_TESTS_CHECK_H
#define SOK3_TESTS_CHECK_H

#include <math.h>

/* 1 iff |a - b| <= atol + rtol * max(|a|, |b|); equal infinities are close; NaN is never close. */
static inline int sok3_close(double a, double b, double rtol, double atol)
{
    if (isnan(a) || isnan(b)) return 0;
    if (a == b) return 1;
    double d = fabs(a - b);
    return d <= atol + rtol * fmax(fabs(a), fabs(b));
}

/* cr_expect that a and b are close; the message names both values. Needs criterion.h. */
#define sok3_expect_close(a, b, rtol, atol, what)                                              \
    cr_expect(sok3_close((a), (b), (rtol), (atol)), "%s: %.17g vs %.17g (rtol %.3g, atol %.3g)", \
              (what), (double)(a), (double)(b), (double)(rtol), (double)(atol))

#endif /* SOK3_TESTS_CHECK_H */
