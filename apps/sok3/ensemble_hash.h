/* The 64-bit hash of `sok3 ensemble`'s checkpoint chunks (chunk_hash in ensemble.c): XXH64, a hash at
 * memory speed, so that the values of a chunk changed on disk are found before they are used. The
 * words are read in the machine's byte order, as the chunk is written (on a little-endian machine
 * the reference's values: tests/test_ensemble.c compares it with libxxhash's XXH64). */
#ifndef SOK3_APPS_ENSEMBLE_HASH_H
#define SOK3_APPS_ENSEMBLE_HASH_H

#include <stddef.h>
#include <stdint.h>

/* XXH64 of data[0 .. len) with seed. */
uint64_t ensemble_xxh64(const void *data, size_t len, uint64_t seed);

#endif /* SOK3_APPS_ENSEMBLE_HASH_H */
