/* %.17g without printf, for the per-sample tables of `sok3 ensemble` (final.csv: 6 x 10^6 numbers
 * for 10^6 samples, where glibc's printf was most of the output phase). The text is that of
 * snprintf(buf, size, "%.17g", x) in the "C" locale (the locale of a program that never calls
 * setlocale, as sok3 does not), byte for byte, for every double: 17 significant digits of the
 * exact value, correctly rounded, in printf's %g layout. tests/test_ensemble.c compares the two on
 * random bit patterns (every exponent, subnormals), near powers of ten, ties and the edges. */
#ifndef SOK3_APPS_ENSEMBLE_G17_H
#define SOK3_APPS_ENSEMBLE_G17_H

#include <stddef.h>
#include <stdint.h>

/* 10^s for s = 0 .. G17_MAXPOW, each truncated to a 128-bit mantissa (hi, lo; top bit set) and a
 * binary exponent: 10^s in [M 2^e, (M + 1) 2^e). The fast path covers 0 < |x| < 1e17 (s = 16 - the
 * decimal exponent, down to the least subnormal's -324, and one more for the estimate). */
enum { G17_MAXPOW = 342 };
typedef struct g17_table {
    uint64_t hi[G17_MAXPOW + 1], lo[G17_MAXPOW + 1];
    int e[G17_MAXPOW + 1];
} g17_table;

/* Fill t (exactly, by multiplying an integer by ten: no rounding before the truncation). */
void g17_init(g17_table *t);

/* Write %.17g of x into buf (at least 32 bytes; NUL-terminated) and return its length (without the
 * NUL). Thread-safe: t is only read. */
size_t g17(const g17_table *t, double x, char *buf);

#endif /* SOK3_APPS_ENSEMBLE_G17_H */
