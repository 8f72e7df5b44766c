/* libsok3 (private): the pieces of sn, cn, dn(u | m) by the series of sc and its duplication
 * (MATH 2a), written once for the scalar evaluation (elliptic_impl.h: sok3_jacobi,
 * sok3_jacobi_at) and the exact-flow batch's re-synchronisation (exact_impl.h: every lane's
 * points at once, the same bits). Included per type after real_math.h; its macros (SC_TERMS,
 * SC_RANGE, HALVINGS_MAX, JACOBI_PI) are defined afresh at each inclusion, for the type. */

#include "lane.h" /* SOK3_LANE_INLINE */

/* The series of sc(z|m) is summed at z <= SC_RANGE with the terms j = 1..SC_TERMS (elliptic_impl.h's
 * table has P_1..P_10): the first term left out is below u/4 (MATH 2a). */
#undef SC_TERMS
#undef SC_RANGE
#undef HALVINGS_MAX
#undef JACOBI_PI
#define JACOBI_PI SOK3_K(3.141592653589793238462643383279502884197)
#if SOK3_THIS_REAL == SOK3_REAL_DOUBLE
#define SC_TERMS 7
#define SC_RANGE ((SOK3_R)1 / 8)
#elif SOK3_THIS_REAL == SOK3_REAL_LONG
#define SC_TERMS 8
#define SC_RANGE ((SOK3_R)1 / 8)
#else
#define SC_TERMS 10
#define SC_RANGE ((SOK3_R)1 / 32)
#endif
#define HALVINGS_MAX 64 /* far above what any argument of the type needs (MATH 2a) */

/* sc(z|m) for 0 <= z <= SC_RANGE by its Maclaurin series sum P_j(mc) z^(2j+1) / (2j+1)!, p[j] =
 * P_j(mc) (sok3_jacobi_par_init), by Horner's rule in z^2: sum = P_SC_TERMS, then
 * sum = sc_term_(sum, P_(j-1), z^2, j) for j = SC_TERMS .. 2, and sc = sc_last_(sum, z, z^2); in
 * these pieces so that the batch runs the rule over lanes. 1/((2j)(2j+1)) = (2j-1)! / (2j+1)!. */
static const SOK3_R SOK3_F(sc_ratio_)[] = {(SOK3_R)1 / 6,   (SOK3_R)1 / 20,  (SOK3_R)1 / 42,  (SOK3_R)1 / 72,
                                          (SOK3_R)1 / 110, (SOK3_R)1 / 156, (SOK3_R)1 / 210, (SOK3_R)1 / 272,
                                          (SOK3_R)1 / 342, (SOK3_R)1 / 420};

SOK3_LANE_INLINE SOK3_R SOK3_F(sc_term_)(SOK3_R sum, SOK3_R pj1, SOK3_R z2, int j)
{
    return pj1 + z2 * SOK3_F(sc_ratio_)[j - 1] * sum;
}

SOK3_LANE_INLINE SOK3_R SOK3_F(sc_last_)(SOK3_R sum, SOK3_R z, SOK3_R z2)
{
    return z * (1 + z2 * SOK3_F(sc_ratio_)[0] * sum);
}

/* x / 2^n <= SC_RANGE for the least n (at most HALVINGS_MAX): sc_'s start, also the batch's. */
static inline SOK3_R SOK3_F(sc_halve_)(SOK3_R x, int *n)
{
    *n = 0;
    while (x > SC_RANGE && *n < HALVINGS_MAX) {
        x /= 2;
        ++*n;
    }
    return x;
}

/* One round of sc_halve_ for a lane loop: x halved and *n counted where x > SC_RANGE; returns
 * whether it was (round h < HALVINGS_MAX then halves exactly where sc_halve_'s loop would). */
SOK3_LANE_INLINE int SOK3_F(sc_halve_round_)(SOK3_R *x, SOK3_R *n)
{
    const int more = *x > SC_RANGE;
    *x = more ? *x / 2 : *x;
    *n += more;
    return more;
}

/* sc(2z) from T = sc(z): 2 T sqrt((1 + T^2)(1 + mc T^2)) / (1 - mc T^4) (DLMF 22.6.4-5 divided):
 * sums of positive terms but 1 - mc T^4, and mc T^4 <= 0.03 for z <= K/4 (MATH 2a). */
SOK3_LANE_INLINE SOK3_R SOK3_F(sc_double_)(SOK3_R t, SOK3_R mc)
{
    const SOK3_R t2 = t * t;
    return 2 * t * SOK3_SQRT((1 + t2) * (1 + mc * t2)) / (1 - mc * t2 * t2);
}

/* x mod y for finite x >= 0 and y > 0: the exact remainder, so fmod's bits. With q =
 * floor(x / y) the rounded quotient is the true integer part n or n + 1 (rounding is monotone), and
 * x - q y, a multiple of y's last place below 2y in magnitude, is exact in one fma; for n + 1 it
 * is in [-y, 0), and adding y is exact too. Quotients beyond the type's integers (*huge = 1) go to
 * fmod, which is slow there (glibc's takes ~50 ns at x / y ~ 1e4); lanes = 1 (a lane loop, which
 * vectorises only without the call) leaves that to the caller. */
SOK3_LANE_INLINE SOK3_R SOK3_F(reduce_mod_)(SOK3_R x, SOK3_R y, int *huge, const int lanes)
{
    const SOK3_R q = SOK3_FLOOR(x / y);
    *huge = !(q < 1 / SOK3_EPS);
    if (!lanes && *huge) return SOK3_FMOD(x, y);
    const SOK3_R r = SOK3_FMA(-q, y, x);
    return r < 0 ? r + y : r;
}

/* u to the argument z of sc: x = |u| reduced to [0, K] by exact operations for the computed K
 * (reduce_mod_, Sterbenz; MATH 2a), below pi/4 <= K/2 not at all (and K unused, k = 0); then z = x
 * (far = 0) or K - x (far = 1, x > K/2). neg, flip: sn and cn change sign. For 0 < mc < 1 and
 * finite u. Branch-free, selects only, so that a lane loop runs it (lanes = 1: the exact_flow
 * batch's re-synchronisation, which returns a point whose quotient is huge, or whose u is not
 * finite, to its cursor: the return value); the scalar evaluation (lanes = 0) takes fmod there. */
SOK3_LANE_INLINE int SOK3_F(jacobi_reduce_)(SOK3_R u, SOK3_R K, SOK3_R *z, int *far, int *neg, int *flip,
                                            const int lanes)
{
    SOK3_R x = SOK3_FABS(u);
    const int big = !(x <= JACOBI_PI / 4);
    const SOK3_R k = big ? K : 0;
    int huge = 0;
    SOK3_R r = x;
    if (lanes || big) r = SOK3_F(reduce_mod_)(x, 4 * K, &huge, lanes); /* a lane loop: every lane */
    x = big ? r : x;
    const int wrap = big && x > 2 * k; /* sn(4K - x) = -sn x */
    x = wrap ? 4 * k - x : x;
    *neg = (u < 0) != wrap;
    *flip = big && x > k; /* cn(2K - x) = -cn x */
    x = *flip ? 2 * k - x : x;
    *far = !(k == 0 || x <= k / 2);
    *z = *far ? k - x : x;
    return big && huge;
}

/* sn, cn, dn from t = sc(z): z = x (near, far = 0) or z = K - x (far = 1: sn(K - v) = cd v,
 * cn(K - v) = k' sd v, dn(K - v) = k' nd v, DLMF Table 22.4.3); kc = k'. With A = 1 + t^2, B = 1 +
 * mc t^2: near, cn = 1 / sqrt(A), sn = t cn, dn = sqrt(B / A); far, sn = 1 / sqrt(B), cn = k' t sn,
 * dn = k' sqrt(A / B). The operands are selected before the square roots and divisions, so that a
 * lane loop does two of each, not four (the re-synchronisation's cost is theirs). */
SOK3_LANE_INLINE void SOK3_F(jacobi_from_sc_)(SOK3_R t, SOK3_R mc, SOK3_R kc, int far, SOK3_R *s, SOK3_R *c, SOK3_R *d)
{
    const SOK3_R t2 = t * t, A = 1 + t2, B = 1 + mc * t2;
    const SOK3_R w = 1 / SOK3_SQRT(far ? B : A), r = SOK3_SQRT((far ? A : B) / (far ? B : A));
    *s = far ? w : t * w;
    *c = far ? kc * t * w : w;
    *d = far ? kc * r : r;
}
