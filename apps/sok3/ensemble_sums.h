/* Exact sums of doubles and of their squares, for the mean and standard deviation of `sok3 ensemble`
 * (docs/scene-format.md, "Statistics"). Each sum is a long fixed-point accumulator over every binary
 * weight a double (2^-1074 .. 2^1024) or a double's square (2^-2148 .. 2^2048) can carry (Kulisch's
 * exact accumulator; its 32-bit digits are kept in 64-bit words and their carries propagated
 * rarely). A block of 512 values is summed in fixed point first (those within 10 binades of its
 * largest, on the vector lanes; the others by exponent, in the scratch), so adding a value is a few
 * integer operations. Nothing is rounded until the result:
 * the sums of any grouping of the values (chunks, threads, MPI ranks, a resumed run) merge into the
 * same integers, and
 *   mean = S1 / n, rounded once (to nearest, ties to even),
 *   sd   = the square root of (n S2 - S1^2) / (n (n - 1)), rounded once (the same): the root of
 *          that quotient rounded to 53 significant bits (whatever its exponent: it may lie beyond
 *          a double's range where sd does not) is within an ulp, and exact comparisons of the
 *          quotient with the squares of the midpoints between neighbouring doubles settle it,
 * S1 = sum x, S2 = sum x^2, both exact, so no cancellation can lose the deviation of values with a
 * large common part. */
#ifndef SOK3_APPS_ENSEMBLE_SUMS_H
#define SOK3_APPS_ENSEMBLE_SUMS_H

#include <stddef.h>
#include <stdint.h>

/* Digits of 32 bits: S1's values reach bit 2098 above 2^-1074, S2's bit 4196 above 2^-2148, and a
 * sum of 2^31 of them 31 bits more; one more digit for the sign. */
enum { EXACT_SUMS_D1 = 68, EXACT_SUMS_D2 = 134 };

/* Every member a 64-bit integer: settled sums (exact_sums_settle) are added member by member
 * (MPI_SUM over MPI_INT64_T) into the sums of all their values, for fewer than 2^29 of them. */
typedef struct exact_sums {
    int64_t s1[EXACT_SUMS_D1], s2[EXACT_SUMS_D2]; /* digit i weighs 2^(32 i - 1074), 2^(32 i - 2148) */
    int64_t n;       /* the values added, finite or not */
    int64_t pending; /* blocks added since the carries were last propagated */
    int64_t inf_pos, inf_neg, nan;
} exact_sums;

/* The words of each exponent (E - 1 of a double's biased exponent field E, 0 for the subnormals),
 * zero between calls: one per thread (exact_sums_scratch_new, calloc; freed by free). */
enum { EXACT_SUMS_EXPONENTS = 2047 };
typedef struct exact_sums_scratch {
    int64_t m[EXACT_SUMS_EXPONENTS];                                             /* mantissas */
    uint64_t aa[EXACT_SUMS_EXPONENTS], ab[EXACT_SUMS_EXPONENTS], bb[EXACT_SUMS_EXPONENTS]; /* a^2, 2ab, b^2 */
} exact_sums_scratch;

exact_sums_scratch *exact_sums_scratch_new(void);

void exact_sums_init(exact_sums *s);

/* Add x[0 .. n-1]. */
void exact_sums_add(exact_sums *s, const double *x, size_t n, exact_sums_scratch *w);

/* The carries propagated: every digit but the last in [0, 2^32), pending 0. */
void exact_sums_settle(exact_sums *s);

/* The mean and standard deviation of the values added (n >= 1; sd NaN for n = 1: 0/0). A NaN among them,
 * or both infinities, makes the mean NaN; one infinity makes it that infinity; any non-finite value
 * makes sd NaN (what the sums in floating point would give). */
void exact_sums_result(const exact_sums *s, double *mean, double *sd);

#endif /* SOK3_APPS_ENSEMBLE_SUMS_H */
