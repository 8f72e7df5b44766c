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

#endif /* SOK3_LANE_H */
