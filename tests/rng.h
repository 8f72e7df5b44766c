/* The tests' one pseudo-random stream: splitmix64 (Steele, Lea, Flood, "Fast splittable
 * pseudorandom number generators", OOPSLA 2014), a fixed, portable sequence from a seed, for C
 * and C++. The state is a plain uint64_t the caller seeds:
 *
 *     uint64_t g = SEED;
 *     double a = sok3_rng_uniform(&g, -1, 1);
 */
#ifndef SOK3_TESTS_RNG_H
#define SOK3_TESTS_RNG_H

#include <stdint.h>

/* The next 64 bits of the stream. */
static inline uint64_t sok3_rng_next(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* lo + (hi - lo) t with t uniform in [0, 1) on the grid 2^-53 (the top 53 bits of the next
 * value). */
static inline double sok3_rng_uniform(uint64_t *state, double lo, double hi)
{
    const double t = (double)(sok3_rng_next(state) >> 11) * 0x1p-53;
    return lo + (hi - lo) * t;
}

#endif /* SOK3_TESTS_RNG_H */
