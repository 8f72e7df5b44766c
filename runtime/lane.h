/* libsok3 (private): SOK3_LANE_INLINE, before a per-lane helper that a batch's lane loop calls
 * (sok3/batch.h, sok3/attitude.h, sok3/exact.h): inlined always, or the loop does not vectorise
 * (GCC does not vectorise a loop with a call in it). The single-trajectory code calls the same
 * helpers, so each rule is written once for both. */
#ifndef SOK3_LANE_H
#define SOK3_LANE_H

#ifndef SOK3_LANE_INLINE
#if defined(__GNUC__)
#define SOK3_LANE_INLINE static inline __attribute__((always_inline))
#else
#define SOK3_LANE_INLINE static inline
#endif
#endif

/* SOK3_LANES: before a lane loop nested in a loop over steps (a batch kernel over a block of
 * steps): GCC unrolls such a short inner loop completely before it would vectorise it, and the
 * unrolled lanes are then left scalar; not unrolled, the loop vectorises. */
/* SOK3_UNROLL_ALL: before a short loop of constant count inside a lane loop (a series' terms),
 * unrolled whole so that the lane loop has no branch and vectorises. */
#if defined(__GNUC__) && !defined(__clang__)
#define SOK3_LANES _Pragma("GCC unroll 1")
#define SOK3_UNROLL_ALL _Pragma("GCC unroll 16")
#else
#define SOK3_LANES
#define SOK3_UNROLL_ALL
#endif

#endif /* SOK3_LANE_H */
