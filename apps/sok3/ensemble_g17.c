/* %.17g without printf (ensemble_g17.h).
 *
 * x = m 2^e2 with m in [2^63, 2^64) (subnormals normalised). With k = floor(log10 |x|) and s = 16 - k,
 * V = |x| 10^s lies in [10^16, 10^17) and the 17 digits are V rounded to an integer. V is formed as
 * m M 2^(e2 + E) from the table's truncated 10^s = M 2^E (192-bit product) and cut to its integer N
 * and 64 fraction bits F; the true V lies in [N + F 2^-64, N + (F + 2) 2^-64) (the table's
 * truncation: < V 2^-127 <= 2^-67; the cut: < 2^-64). Wherever that interval leaves the answer open
 * (V within 2^-60 of a half-integer, exact ties included, or of 10^16 from below) and outside the
 * fast path's range (|x| >= 1e17, Inf, NaN), snprintf itself writes the text: the rare cases cost
 * its time, never a different byte. */
#include "ensemble_g17.h"

#include <stdio.h>
#include <string.h>

void g17_init(g17_table *t)
{
    enum { LIMBS = 40 }; /* 10^342 < 2^1137 < 2^(32 LIMBS) */
    uint32_t v[LIMBS] = {1};
    for (int s = 0; s <= G17_MAXPOW; ++s) {
        int top = 32 * LIMBS - 1;
        while (!((v[top / 32] >> (top % 32)) & 1)) --top;
        uint64_t w[2] = {0, 0};
        for (int i = 0; i < 128; ++i) { /* the 128 bits from the top down, zeros below bit 0 */
            const int pos = top - i;
            const uint64_t bit = pos >= 0 ? (v[pos / 32] >> (pos % 32)) & 1 : 0;
            w[i / 64] |= bit << (63 - i % 64);
        }
        t->hi[s] = w[0], t->lo[s] = w[1], t->e[s] = top + 1 - 128;
        uint64_t carry = 0; /* v *= 10 */
        for (int i = 0; i < LIMBS; ++i) {
            const uint64_t p = (uint64_t)v[i] * 10 + carry;
            v[i] = (uint32_t)p;
            carry = p >> 32;
        }
    }
}

/* a b = hi 2^64 + lo */
static void mul64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
    const uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    *lo = (mid << 32) | (p00 & 0xffffffffu);
    *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

/* N and F of m 10^s 2^e2 (above); 0 when the shift is out of reach (then the caller falls back). */
static int scaled(const g17_table *t, uint64_t m, int e2, int s, uint64_t *n, uint64_t *f)
{
    uint64_t h1, h0, l1, l0;
    mul64(m, t->hi[s], &h1, &h0);
    mul64(m, t->lo[s], &l1, &l0);
    (void)l0; /* below the 64 fraction bits kept */
    const uint64_t p1 = h0 + l1, p2 = h1 + (p1 < h0); /* the top two words of the 192-bit product */
    const int r = -(e2 + t->e[s]) - 128;              /* V = (p2 2^64 + p1 + ...) 2^-(128 + r) */
    if (r < 0 || r > 63) return 0;
    *n = p2 >> r;
    *f = r ? p2 << (64 - r) | p1 >> r : p1;
    return 1;
}

static size_t fallback(double x, char *buf)
{
    const int n = snprintf(buf, 32, "%.17g", x);
    return n > 0 ? (size_t)n : 0;
}

size_t g17(const g17_table *t, double x, char *buf)
{
    static const uint64_t P16 = 10000000000000000u, P17 = 100000000000000000u, HALF = (uint64_t)1 << 63;
    enum { MARGIN = 16 }; /* F within MARGIN of a boundary: undecided (2 would do; see above) */
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    const int neg = (int)(u >> 63), bexp = (int)(u >> 52) & 0x7ff;
    uint64_t m = u & (((uint64_t)1 << 52) - 1);
    if (bexp == 0x7ff) return fallback(x, buf);
    char *p = buf;
    if (neg) *p++ = '-';
    if (bexp == 0 && m == 0) {
        *p++ = '0';
        *p = '\0';
        return (size_t)(p - buf);
    }
    int e2 = bexp ? bexp - 1075 - 11 : -1074;
    if (bexp) m = (m | (uint64_t)1 << 52) << 11;
    else
        while (!(m >> 63)) m <<= 1, --e2;
    const int b = e2 + 63; /* |x| in [2^b, 2^(b + 1)) */
    /* k: floor(b log10 2) (78913 / 2^18 just below log10 2), then moved while V says it is off */
    int k = b >= 0 ? (int)(((long)b * 78913) >> 18) : -(int)(((long)-b * 78913 + (1 << 18) - 1) >> 18);
    uint64_t n = 0, f = 0;
    for (int tries = 0;; ++tries) {
        const int s = 16 - k;
        if (tries == 4 || s < 0 || s > G17_MAXPOW || !scaled(t, m, e2, s, &n, &f)) return fallback(x, buf);
        if (n >= P17) ++k; /* V >= 10^17 */
        else if (n >= P16) break;
        else if (n == P16 - 1 && f >= ~(uint64_t)0 - MARGIN) return fallback(x, buf); /* V may be 10^16 */
        else --k; /* V < 10^16 */
    }
    if (f >= HALF - MARGIN && f <= HALF + MARGIN) return fallback(x, buf);
    n += f > HALF; /* V's fraction above one half: up */
    int X = k;     /* the exponent of the rounded value */
    if (n == P17) n = P16, X = k + 1;
    char d[17];
    uint32_t hi = (uint32_t)(n / 100000000), lo = (uint32_t)(n % 100000000); /* 9 and 8 digits */
    for (int i = 16; i >= 9; --i) d[i] = (char)('0' + lo % 10), lo /= 10;
    for (int i = 8; i >= 0; --i) d[i] = (char)('0' + hi % 10), hi /= 10;
    int nd = 17; /* the digits without the trailing zeros */
    while (nd > 1 && d[nd - 1] == '0') --nd;
    if (X < -4 || X >= 17) { /* style e: d.ddd e+XX */
        *p++ = d[0];
        if (nd > 1) {
            *p++ = '.';
            memcpy(p, d + 1, (size_t)nd - 1);
            p += nd - 1;
        }
        *p++ = 'e';
        *p++ = X < 0 ? '-' : '+';
        const int a = X < 0 ? -X : X;
        if (a >= 100) *p++ = (char)('0' + a / 100);
        *p++ = (char)('0' + a / 10 % 10);
        *p++ = (char)('0' + a % 10);
    } else if (X >= 0) { /* style f: the X + 1 digits before the point, the rest after it */
        memcpy(p, d, (size_t)X + 1);
        p += X + 1;
        if (nd > X + 1) {
            *p++ = '.';
            memcpy(p, d + X + 1, (size_t)(nd - X - 1));
            p += nd - X - 1;
        }
    } else { /* style f below 1: 0.000ddd */
        *p++ = '0';
        *p++ = '.';
        for (int i = 0; i < -X - 1; ++i) *p++ = '0';
        memcpy(p, d, (size_t)nd);
        p += nd;
    }
    *p = '\0';
    return (size_t)(p - buf);
}
