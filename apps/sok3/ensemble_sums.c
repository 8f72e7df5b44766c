/* Exact sums of doubles and their squares (ensemble_sums.h). */
#include "ensemble_sums.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sok3/real.h" /* SOK3_CLONES */

#define M32 UINT64_C(0xffffffff)

/* Values are added a block of at most BLOCK at a time: those within NEAR binades of the block's
 * largest in fixed point by a vector pass (near_pass), the others (a wide spread) first to the words
 * of their exponent in the scratch (one signed word of mantissas; three of the parts of its square;
 * a word takes less than 2^54 a value, so 512 of them stay below 2^63); then the block's sums go
 * into the digits (put). A block adds less than 2^41 to a digit (at most 96 exponents and the vector
 * pass's eight words reach it, each put less than 2^33), so the digits, below 2^62 in magnitude,
 * take 2^20 blocks before their carries are propagated. */
enum { BLOCK = 512, PENDING_MAX = 1 << 20 };

/* Big integers in the result: digits of 32 bits, least first, non-negative; n S2 and S1^2 have
 * 2 D1 <= D2 + 2 digits, and the quotients 4 guard digits more. */
enum { BIG = EXACT_SUMS_D2 + 8, GUARD = 4 };

void exact_sums_init(exact_sums *s) { memset(s, 0, sizeof *s); }

/* v 2^pos (v < 2^64) into the digits, negated when neg = -1 (0: as is). */
static inline void put(int64_t *d, uint64_t v, unsigned pos, int64_t neg)
{
    const unsigned i = pos >> 5, r = pos & 31;
    const uint64_t lo = (v & M32) << r, hi = (v >> 32) << r;
    const int64_t a = (int64_t)(lo & M32), b = (int64_t)((lo >> 32) + (hi & M32)), c = (int64_t)(hi >> 32);
    d[i] += (a ^ neg) - neg;
    d[i + 1] += (b ^ neg) - neg;
    d[i + 2] += (c ^ neg) - neg;
}

/* Propagate the carries: every digit but the last into [0, 2^32). (The division is exact, so no
 * shift of a negative number is relied on.) */
static void carry(int64_t *d, int nd)
{
    int64_t c = 0;
    for (int i = 0; i < nd - 1; ++i) {
        const int64_t v = d[i] + c, low = (int64_t)((uint64_t)v & M32);
        d[i] = low;
        c = (v - low) / ((int64_t)1 << 32);
    }
    d[nd - 1] += c;
}

void exact_sums_settle(exact_sums *s)
{
    carry(s->s1, EXACT_SUMS_D1);
    carry(s->s2, EXACT_SUMS_D2);
    s->pending = 0;
}

exact_sums_scratch *exact_sums_scratch_new(void) { return calloc(1, sizeof(exact_sums_scratch)); }

/* The vector pass of a block: the values within NEAR binades of the block's largest (ex >= base)
 * added in fixed point, each shifted by ex - base: its mantissa (53 bits, shifted at most 10: below
 * 2^63) in two halves of 32 bits, its square's parts a^2, 2ab, b^2 (below 2^54, shifted at most 20)
 * each in two halves; summed over the block in eight 64-bit words (below 2^41, 2^61 and 2^42 for
 * 512 values). No branch: GCC vectorises it (AVX2: 64-bit shifts by lane). The others (ex < base)
 * are counted, for the scalar pass. */
enum { NEAR = 10 };
/* The largest exponent field of the finite values (*top) and the count of the others. */
SOK3_CLONES
static size_t scan_pass(const uint64_t *u, size_t n, uint64_t *top)
{
    uint64_t t = 0, nf = 0;
    for (size_t k = 0; k < n; ++k) {
        const uint64_t e = (u[k] >> 52) & 0x7ff, fin = e != 0x7ff;
        const uint64_t ef = e & -fin;
        t = ef > t ? ef : t;
        nf += !fin;
    }
    *top = t;
    return (size_t)nf;
}

SOK3_CLONES
static size_t near_pass(const uint64_t *u, size_t n, uint64_t base, int64_t acc[8])
{
    int64_t s1l = 0, s1h = 0;
    uint64_t t[6] = {0, 0, 0, 0, 0, 0}, far = 0;
    for (size_t k = 0; k < n; ++k) {
        const uint64_t e = (u[k] >> 52) & 0x7ff, fin = e != 0x7ff, ex = e - (e != 0);
        const uint64_t near = fin & (ex >= base), keep = -near;
        far += fin & !near;
        const uint64_t m = ((u[k] & ((UINT64_C(1) << 52) - 1)) | (uint64_t)(e != 0) << 52) & keep;
        const uint64_t sh = (ex - base) & keep;
        const int64_t neg = -(int64_t)(u[k] >> 63);
        const uint64_t mv = m << sh;
        s1l += ((int64_t)(mv & M32) ^ neg) - neg;
        s1h += ((int64_t)(mv >> 32) ^ neg) - neg;
        const uint64_t a = m >> 27, b = m & ((UINT64_C(1) << 27) - 1), s2 = 2 * sh;
        const uint64_t aa = a * a, ab = 2 * a * b, bb = b * b;
        t[0] += (bb & M32) << s2, t[1] += (bb >> 32) << s2;
        t[2] += (ab & M32) << s2, t[3] += (ab >> 32) << s2;
        t[4] += (aa & M32) << s2, t[5] += (aa >> 32) << s2;
    }
    acc[0] = s1l, acc[1] = s1h;
    for (int i = 0; i < 6; ++i) acc[2 + i] = (int64_t)t[i];
    return (size_t)far;
}

void exact_sums_add(exact_sums *s, const double *x, size_t n, exact_sums_scratch *w)
{
    for (size_t k0 = 0; k0 < n; k0 += BLOCK) {
        const size_t k1 = n - k0 < BLOCK ? n : k0 + BLOCK, nb = k1 - k0;
        uint64_t u[BLOCK]; /* the values' bits */
        memcpy(u, x + k0, nb * sizeof *u);
        uint64_t top; /* the largest exponent field of a finite value; the not finite counted */
        for (size_t k = 0, nf = scan_pass(u, nb, &top); nf && k < nb; ++k) {
            if (((u[k] >> 52) & 0x7ff) != 0x7ff) continue;
            if (u[k] << 12) ++s->nan;
            else if (u[k] >> 63) ++s->inf_neg;
            else ++s->inf_pos;
        }
        const uint64_t extop = top - (top != 0), base = extop > NEAR ? extop - NEAR : 0;
        int64_t acc[8];
        const size_t far = near_pass(u, nb, base, acc);
        const int64_t neg[2] = {-(int64_t)(acc[0] < 0), -(int64_t)(acc[1] < 0)};
        put(s->s1, (uint64_t)((acc[0] ^ neg[0]) - neg[0]), (unsigned)base, neg[0]);
        put(s->s1, (uint64_t)((acc[1] ^ neg[1]) - neg[1]), (unsigned)base + 32, neg[1]);
        static const unsigned at[6] = {0, 32, 27, 59, 54, 86};
        for (int i = 0; i < 6; ++i) put(s->s2, (uint64_t)acc[2 + i], 2 * (unsigned)base + at[i], 0);
        if (far) { /* the values below 2^base (a wide spread): by exponent */
            unsigned lo = EXACT_SUMS_EXPONENTS, hi = 0; /* the exponents seen */
            /* a run of values of one exponent is summed in registers, and its sums added to the words
             * when the exponent changes */
            unsigned cur = 0;
            int64_t rm = 0;
            uint64_t raa = 0, rab = 0, rbb = 0;
            for (size_t k = 0; k < nb; ++k) {
                const unsigned e = (unsigned)(u[k] >> 52) & 0x7ff;
                const unsigned ex = e ? e - 1 : 0; /* E - 1: the weight 2^-1074 at 0 */
                if (e == 0x7ff || ex >= base || !(u[k] << 1)) continue; /* (near, not finite, +-0) */
                const int64_t neg1 = -(int64_t)(u[k] >> 63);
                /* x = M 2^(E - 1075), E >= 1; x^2 = (a 2^27 + b)^2 2^(2E - 2150), each part below 2^54 */
                const uint64_t m = (u[k] & ((UINT64_C(1) << 52) - 1)) | (uint64_t)(e != 0) << 52;
                if (ex != cur) {
                    w->m[cur] += rm, w->aa[cur] += raa, w->ab[cur] += rab, w->bb[cur] += rbb;
                    rm = 0, raa = rab = rbb = 0;
                    cur = ex;
                    lo = ex < lo ? ex : lo, hi = ex > hi ? ex : hi;
                }
                rm += ((int64_t)m ^ neg1) - neg1;
                const uint64_t a = m >> 27, b = m & ((UINT64_C(1) << 27) - 1);
                raa += a * a, rab += 2 * a * b, rbb += b * b;
            }
            w->m[cur] += rm, w->aa[cur] += raa, w->ab[cur] += rab, w->bb[cur] += rbb;
            lo = cur < lo ? cur : lo, hi = cur > hi ? cur : hi;
            for (unsigned ex = lo; ex <= hi; ++ex) {
                if (!(w->aa[ex] | w->bb[ex])) continue; /* not seen (a value's a or b is not 0) */
                const int64_t v = w->m[ex], ng = -(int64_t)(v < 0);
                put(s->s1, (uint64_t)((v ^ ng) - ng), ex, ng);
                put(s->s2, w->bb[ex], 2 * ex, 0);
                put(s->s2, w->ab[ex], 2 * ex + 27, 0);
                put(s->s2, w->aa[ex], 2 * ex + 54, 0);
                w->m[ex] = 0, w->aa[ex] = w->ab[ex] = w->bb[ex] = 0;
            }
        }
        if (++s->pending == PENDING_MAX) exact_sums_settle(s);
    }
    s->n += (int64_t)n;
}

/* |d| as a big integer (digits settled by carry first) into out[0 .. nd-1]; 1 if d < 0. */
static int magnitude(const int64_t *d, int nd, uint32_t *out)
{
    int64_t t[EXACT_SUMS_D2];
    memcpy(t, d, (size_t)nd * sizeof *t);
    carry(t, nd);
    const int neg = t[nd - 1] < 0;
    if (neg) {
        for (int i = 0; i < nd; ++i) t[i] = -t[i];
        carry(t, nd);
    }
    for (int i = 0; i < nd; ++i) out[i] = (uint32_t)t[i];
    return neg;
}

/* q = a / v (v < 2^32), a's nd digits; the remainder returned. */
static uint64_t divide(uint32_t *a, int nd, uint64_t v)
{
    uint64_t r = 0;
    for (int i = nd - 1; i >= 0; --i) {
        const uint64_t cur = r << 32 | a[i];
        a[i] = (uint32_t)(cur / v);
        r = cur % v;
    }
    return r;
}

/* a 2^x rounded to 53 significant bits, to nearest with ties to even, as m 2^e (returned, *e), and
 * no bit below 2^lowest kept (-1074: a double's subnormals). sticky: a is below the value by less than
 * one unit of its last digit. a is 0, or has enough bits above 2^lowest that the rounding bit and
 * the bits below it are bits of a (the callers' guard digits see to it). */
static uint64_t round_big(const uint32_t *a, int nd, long x, int sticky, long lowest, long *e)
{
    int top = nd - 1;
    while (top >= 0 && !a[top]) --top;
    *e = 0;
    if (top < 0) return 0;
    long t = 32L * top + 31; /* the highest bit set */
    while (!(a[top] >> (t & 31) & 1)) --t;
    long kp = t - 52; /* the lowest bit kept */
    if (kp + x < lowest) kp = lowest - x;
#define BIT(i) ((int)(a[(i) >> 5] >> ((i) & 31) & 1))
    uint64_t m = 0;
    for (long i = t; i >= kp; --i) m = m << 1 | (uint64_t)BIT(i);
    const int round = BIT(kp - 1);
    for (long i = kp - 2; !sticky && i >= 0; --i) sticky = BIT(i);
#undef BIT
    if (round && (sticky || (m & 1))) ++m;
    *e = kp + x;
    return m;
}

/* Whether sqrt(V), V = D 2^(-2148 - 32 GUARD) / (n (n - 1)) (D: nd digits), rounds up from a >= 0
 * to its successor a + 2^q, a = A 2^q (a's last bit; a may be DBL_MAX, the successor then the
 * overflow): whether V > m^2 for their midpoint m = (2 A + 1) 2^(q - 1), or V = m^2 and A is odd
 * (ties to even). That is D against P 2^sh, P = (2 A + 1)^2 n (n - 1) (below 2^170), sh = 2 q + 2274
 * (from 126 at q = -1074 to 4216 at DBL_MAX's 971: P 2^sh within BIG digits), compared exactly. */
static int sqrt_rounds_up(const uint32_t *d, int nd, double a, uint64_t n)
{
    uint64_t u;
    memcpy(&u, &a, sizeof u);
    const unsigned ex = (unsigned)(u >> 52); /* (a >= 0: no sign bit) */
    const uint64_t A = (u & ((UINT64_C(1) << 52) - 1)) | (uint64_t)(ex != 0) << 52;
    const long q = ex ? (long)ex - 1075 : -1074;
    /* P's digits: (2 A + 1), squared, times n and n - 1 (each below 2^32: at most 10^9 samples) */
    uint32_t p[8] = {0}, t[8];
    const uint64_t m = 2 * A + 1;
    const uint32_t md[2] = {(uint32_t)m, (uint32_t)(m >> 32)};
    for (int i = 0; i < 2; ++i) {
        uint64_t c = 0;
        for (int j = 0; j < 2; ++j) {
            const uint64_t cur = (uint64_t)p[i + j] + (uint64_t)md[i] * md[j] + c;
            p[i + j] = (uint32_t)cur, c = cur >> 32;
        }
        p[i + 2] = (uint32_t)c;
    }
    const uint64_t f[2] = {n, n - 1};
    for (int k = 0; k < 2; ++k) {
        uint64_t c = 0;
        for (int i = 0; i < 8; ++i) {
            const uint64_t cur = (uint64_t)p[i] * f[k] + c;
            t[i] = (uint32_t)cur, c = cur >> 32;
        }
        memcpy(p, t, sizeof p);
    }
    /* P 2^sh digit by digit from the top (its digits w .. w + 8 < nd), against D's */
    const long sh = 2 * q + 2274, w = sh / 32, r = sh % 32;
    for (long i = nd - 1; i >= 0; --i) {
        const long j = i - w; /* P's digit j shifted by r, and the top of its digit j - 1 */
        const uint64_t hi = j >= 0 && j < 8 ? (uint64_t)p[j] << r : 0;
        const uint64_t lo = j >= 1 && j <= 8 && r ? (uint64_t)p[j - 1] >> (32 - r) : 0;
        const uint32_t pd = (uint32_t)(hi | lo);
        if (d[i] != pd) return d[i] > pd;
    }
    return (int)(A & 1); /* V = m^2 */
}

void exact_sums_result(const exact_sums *s, double *mean, double *sd)
{
    const long long n = s->n;
    if (s->nan || (s->inf_pos && s->inf_neg)) {
        *mean = NAN, *sd = NAN;
        return;
    }
    if (s->inf_pos || s->inf_neg) {
        *mean = s->inf_pos ? INFINITY : -INFINITY, *sd = NAN;
        return;
    }
    uint32_t a[BIG] = {0}, q[BIG] = {0};
    /* the mean: |S1| 2^(32 GUARD) / n, the remainder sticky */
    const int neg = magnitude(s->s1, EXACT_SUMS_D1, a + GUARD);
    memcpy(q, a, sizeof q);
    const int r = divide(q, EXACT_SUMS_D1 + GUARD, (uint64_t)n) != 0;
    long e;
    const uint64_t mq = round_big(q, EXACT_SUMS_D1 + GUARD, -1074 - 32 * GUARD, r, -1074, &e);
    const double m = ldexp((double)mq, (int)e); /* (exact: at most 53 bits, none below 2^-1074) */
    *mean = neg ? -m : m;
    if (n < 2) { /* the sample formula's 0/0 */
        *sd = NAN;
        return;
    }
    /* D = n S2 - S1^2 >= 0 (both exact; weights of 2^-2148), then D 2^(32 GUARD) / n / (n - 1) */
    uint32_t s2[EXACT_SUMS_D2], d[BIG] = {0}, sq[BIG] = {0};
    magnitude(s->s2, EXACT_SUMS_D2, s2);
    const uint32_t *s1 = a + GUARD;
    for (int i = 0; i < EXACT_SUMS_D1; ++i) { /* sq = |S1|^2 */
        uint64_t c = 0;
        for (int j = 0; j < EXACT_SUMS_D1; ++j) {
            const uint64_t cur = (uint64_t)sq[i + j] + (uint64_t)s1[i] * s1[j] + c;
            sq[i + j] = (uint32_t)cur;
            c = cur >> 32;
        }
        for (int k = i + EXACT_SUMS_D1; c; ++k) {
            const uint64_t cur = (uint64_t)sq[k] + c;
            sq[k] = (uint32_t)cur;
            c = cur >> 32;
        }
    }
    uint64_t c = 0, borrow = 0;
    for (int i = 0; i < BIG - GUARD; ++i) { /* d = n s2 - sq, from digit GUARD on */
        const uint64_t ns = (i < EXACT_SUMS_D2 ? (uint64_t)s2[i] * (uint64_t)n : 0) + c;
        c = ns >> 32;
        const uint64_t lo = ns & M32, sub = (uint64_t)sq[i] + borrow;
        d[i + GUARD] = (uint32_t)(lo - sub);
        borrow = lo < sub;
    }
    uint32_t dn[BIG]; /* D, kept for the rounding of the root */
    memcpy(dn, d, sizeof dn);
    const int r1 = divide(d, BIG, (uint64_t)n) != 0;
    const int r2 = divide(d, BIG, (uint64_t)(n - 1)) != 0;
    /* the variance v = m 2^e to 53 bits whatever its size (in doubles it could overflow, or lose bits
     * as a subnormal, where sd is a normal number); sqrt(v), with e made even, is within an ulp of
     * the exact root (rounded twice, and once more as a subnormal), and the exact comparisons with
     * the midpoints between neighbours step it to the exact root rounded once */
    uint64_t mv = round_big(d, BIG, -2148 - 32 * GUARD, r1 || r2, LONG_MIN / 2, &e);
    if (e & 1) mv <<= 1, --e;
    double root = ldexp(sqrt((double)mv), (int)(e / 2));
    if (root > DBL_MAX) root = DBL_MAX; /* (the exact root may still round to it) */
    while (root > 0 && !sqrt_rounds_up(dn, BIG, nextafter(root, 0), (uint64_t)n)) root = nextafter(root, 0);
    while (root < DBL_MAX && sqrt_rounds_up(dn, BIG, root, (uint64_t)n)) root = nextafter(root, INFINITY);
    if (root == DBL_MAX && sqrt_rounds_up(dn, BIG, root, (uint64_t)n)) root = INFINITY;
    *sd = root;
}
