/* libsok3 (private): one step of sn, cn, dn by the addition theorems (DLMF 22.8.1-3) with the
 * renormalisation of sok3/exact.h's cursor; included per type after real_math.h by exact_impl.h
 * (the cursor and the batch) and attitude_impl.h (the Magnus nodes), so that it inlines into all.
 * The formula is written once, in exact_add_lane_; the others are loops over it, which GCC
 * vectorises (every operation is a correctly rounded one or exact integer arithmetic in every
 * lane: the same bits). Why it needs neither a division nor a square root: docs/MATH.md 2c. */

#include <stdint.h>
#include <string.h>

#include "lane.h" /* SOK3_LANE_INLINE */

/* The largest m S^2 (the stride's) for which 1 / (1 - x), 0 <= x <= m S^2, is taken as the product
 * (1 + x)(1 + x^2)(1 + x^4)(1 + x^8) = (1 - x^16) / (1 - x): its relative error x^16 is a common
 * factor of sn, cn and dn, which the renormalisation to the circle leaves as 1.5 x^32, below a
 * quarter of an ulp of the type (double 1/4: 2^-65; long double 1/8: 2^-97; binary128 1/16: 2^-129).
 * A larger stride divides. */
#undef EXACT_SERIES_MAX_
#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE
#define EXACT_SERIES_MAX_ ((SOK3_R)1 / 4)
#elif SOK3_THIS_REAL == SOK3_REAL_LONG
#define EXACT_SERIES_MAX_ ((SOK3_R)1 / 8)
#else
#define EXACT_SERIES_MAX_ ((SOK3_R)1 / 16)
#endif

/* Whether a stride (S = its sn) on an orbit of parameter m takes the product (exact_add_lane_'s
 * series): the one test, so that a batch knows when all its lanes do. */
SOK3_LANE_INLINE int SOK3_F(exact_series_)(SOK3_R m, SOK3_R S)
{
    return m * (S * S) <= EXACT_SERIES_MAX_;
}

/* 1 / (2 sqrt t) to within 3.5 % for t > 0 (double's normal range; less, never more, below it): the
 * exponent halved and negated by one integer subtraction on the bits of t as a double (Lomont,
 * "Fast inverse square root", 2003: 0x5FE6EB50C7B537A9, here less 2^52 for the factor 1/2). Exact
 * integer arithmetic: the same bits in every lane and at every optimisation level. */
#ifndef EXACT_GUESS_BITS_ /* the bits of the slope from the bits i of t: also the batch's vectors */
#define EXACT_GUESS_BITS_(i) ((UINT64_C(0x5FE6EB50C7B537A9) - (UINT64_C(1) << 52)) - ((i) >> 1))
#endif
SOK3_LANE_INLINE SOK3_R SOK3_F(half_rsqrt_guess_)(SOK3_R t)
{
    const double x = (double)t;
    uint64_t i;
    memcpy(&i, &x, sizeof i);
    i = EXACT_GUESS_BITS_(i);
    double y;
    memcpy(&y, &i, sizeof y);
    return (SOK3_R)y;
}

/* The step, written once for T a real (exact_add_lane_, n = 1) or a vector of lanes (exact_impl.h's
 * batch, n = SOK3_EXACT_CHAINS): the n points s[j], c[j], d[j] (sn, cn, dn at u) move to u + v,
 * (S, C, E) at v, on an orbit of parameter m, mc; mss, ce, se, msc = m S^2, C E, S E, m S C (a loop
 * over points with one stride computes them once). DENOM(product, x): r ~ 1 / (1 - x), the
 * denominator of all three, up to a common factor; GUESS(y, t): y = half_rsqrt_guess_(t). Each
 * operation is done on all n points before the next (independent work side by side: a processor
 * finds it there, not 50 instructions apart). */
#undef EXACT_EACH_
#define EXACT_EACH_(n) SOK3_UNROLL_ALL for (int j_ = 0; j_ < (n); ++j_)
#undef EXACT_ADD_STEP_
#define EXACT_ADD_STEP_(T, n, m, mc, S, C, E, mss, ce, se, msc, s, c, d, DENOM, GUESS)                       \
    do {                                                                                                      \
        T x_[n], x2_[n], x4_[n], x8_[n], r_[n], s1_[n], c1_[n], g_[n], dd_[n], t_[n], y_[n];                  \
        EXACT_EACH_(n) x_[j_] = (mss) * (s[j_] * s[j_]);                                                     \
        EXACT_EACH_(n) x2_[j_] = x_[j_] * x_[j_];                                                            \
        EXACT_EACH_(n) x4_[j_] = x2_[j_] * x2_[j_];                                                          \
        EXACT_EACH_(n) x8_[j_] = x4_[j_] * x4_[j_];                                                          \
        EXACT_EACH_(n) r_[j_] = DENOM(((1 + x_[j_]) * (1 + x2_[j_])) * ((1 + x4_[j_]) * (1 + x8_[j_])), x_[j_]); \
        EXACT_EACH_(n) s1_[j_] = (s[j_] * (ce) + (S) * (c[j_] * d[j_])) * r_[j_];                           \
        EXACT_EACH_(n) c1_[j_] = (c[j_] * (C) - (se) * (s[j_] * d[j_])) * r_[j_];                           \
        /* the Newton step to the circle */                                                                  \
        EXACT_EACH_(n) g_[j_] = (3 - (s1_[j_] * s1_[j_] + c1_[j_] * c1_[j_])) / 2;                           \
        EXACT_EACH_(n) s1_[j_] *= g_[j_];                                                                    \
        EXACT_EACH_(n) c1_[j_] *= g_[j_];                                                                    \
        /* dn by its own addition theorem, with the same factor r g, then one step towards                  \
         * sqrt(mc + m c1^2) (= sqrt(1 - m s1^2) without cancellation) with a fixed approximate slope */     \
        EXACT_EACH_(n) dd_[j_] = ((d[j_] * (E) - (msc) * (s[j_] * c[j_])) * r_[j_]) * g_[j_];               \
        EXACT_EACH_(n) t_[j_] = (mc) + (m) * (c1_[j_] * c1_[j_]);                                            \
        EXACT_EACH_(n) GUESS(y_[j_], t_[j_]);                                                                \
        EXACT_EACH_(n) {                                                                                      \
            s[j_] = s1_[j_];                                                                                  \
            c[j_] = c1_[j_];                                                                                  \
            d[j_] = dd_[j_] + (t_[j_] - dd_[j_] * dd_[j_]) * y_[j_];                                          \
        }                                                                                                     \
    } while (0)

/* (s, c, d) at u + v on one lane. series: 1 when the caller knows exact_series_(m, S) (then no
 * division is compiled in), 0 to test it here (a lane loop then computes both and selects, with
 * the same bits). */
SOK3_LANE_INLINE void SOK3_F(exact_add_lane_)(SOK3_R m, SOK3_R mc, SOK3_R S, SOK3_R C, SOK3_R E, SOK3_R *s, SOK3_R *c,
                                           SOK3_R *d, const int series)
{
    const SOK3_R mss = m * (S * S), ce = C * E, se = S * E, msc = m * (S * C);
#define EXACT_DENOM_(product, x) (series || mss <= EXACT_SERIES_MAX_ ? (product) : 1 / (1 - (x)))
#define EXACT_GUESS_(y, t) ((y) = SOK3_F(half_rsqrt_guess_)(t))
    EXACT_ADD_STEP_(SOK3_R, 1, m, mc, S, C, E, mss, ce, se, msc, s, c, d, EXACT_DENOM_, EXACT_GUESS_);
#undef EXACT_DENOM_
#undef EXACT_GUESS_
}

/* The same from at[] into out[] on orbit orb (m, mc). */
static inline void SOK3_F(exact_add_)(const SOK3_F(sok3_exact_orbit) *orb, const SOK3_R at[3], const SOK3_R by[3],
                                      SOK3_R out[3])
{
    SOK3_R s = at[0], c = at[1], d = at[2];
    if (SOK3_F(exact_series_)(orb->m, by[0])) /* the product alone; else the division */
        SOK3_F(exact_add_lane_)(orb->m, orb->mc, by[0], by[1], by[2], &s, &c, &d, 1);
    else
        SOK3_F(exact_add_lane_)(orb->m, orb->mc, by[0], by[1], by[2], &s, &c, &d, 0);
    out[0] = s;
    out[1] = c;
    out[2] = d;
}

/* The same for SOK3_EXACT_CHAINS independent points at once, each moved by `by`. In/out: s, c, d. */
static inline void SOK3_F(exact_add_chains_)(const SOK3_F(sok3_exact_orbit) *orb, SOK3_R s[SOK3_EXACT_CHAINS],
                                             SOK3_R c[SOK3_EXACT_CHAINS], SOK3_R d[SOK3_EXACT_CHAINS],
                                             const SOK3_R by[3])
{
    const SOK3_R m = orb->m, mc = orb->mc, S = by[0], C = by[1], E = by[2];
    if (SOK3_F(exact_series_)(m, S))
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) SOK3_F(exact_add_lane_)(m, mc, S, C, E, &s[j], &c[j], &d[j], 1);
    else
        for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) SOK3_F(exact_add_lane_)(m, mc, S, C, E, &s[j], &c[j], &d[j], 0);
}
