/* libsok3 (private): one step of sn, cn, dn by the addition theorems (DLMF 22.8.1-3) with the
 * renormalisation of sok3/exact.h's cursor; included per type after real_math.h by exact_impl.h
 * (the cursor and the batch) and attitude_impl.h (the Magnus nodes), so that it inlines into all.
 * The formula is written once, in exact_add_lane_; the others are loops over it, which GCC
 * vectorises (division and square root are correctly rounded in every lane: the same bits). */

#include "lane.h" /* SOK3_LANE_INLINE */

/* (s, c, d) at u + v from (s, c, d) at u and (S, C, E) at v, on an orbit of parameter m, mc.
 * The products of the orbit's and the stride's constants (m S^2, C E, S E) come first, so that a
 * loop over points with one stride computes them once: 20 operations, one division and one
 * square root per point. */
SOK3_LANE_INLINE void SOK3_F(exact_add_lane_)(SOK3_R m, SOK3_R mc, SOK3_R S, SOK3_R C, SOK3_R E, SOK3_R *s, SOK3_R *c,
                                           SOK3_R *d)
{
    const SOK3_R s0 = *s, c0 = *c, d0 = *d;
    const SOK3_R mss = m * (S * S), ce = C * E, se = S * E;
    const SOK3_R r = 1 / (1 - mss * (s0 * s0)); /* one division for both */
    SOK3_R s1 = (s0 * ce + S * (c0 * d0)) * r, c1 = (c0 * C - se * (s0 * d0)) * r;
    const SOK3_R g = (3 - (s1 * s1 + c1 * c1)) / 2;
    s1 *= g;
    c1 *= g;
    *s = s1;
    *c = c1;
    *d = SOK3_SQRT(mc + m * (c1 * c1));
}

/* The same from at[] into out[] on orbit orb (m, mc). */
static inline void SOK3_F(exact_add_)(const SOK3_F(sok3_exact_orbit) *orb, const SOK3_R at[3], const SOK3_R by[3],
                                      SOK3_R out[3])
{
    SOK3_R s = at[0], c = at[1], d = at[2];
    SOK3_F(exact_add_lane_)(orb->m, orb->mc, by[0], by[1], by[2], &s, &c, &d);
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
    for (int j = 0; j < SOK3_EXACT_CHAINS; ++j) SOK3_F(exact_add_lane_)(m, mc, S, C, E, &s[j], &c[j], &d[j]);
}
