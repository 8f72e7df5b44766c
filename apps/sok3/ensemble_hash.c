/* ensemble_hash.h: XXH64 written from its specification (Y. Collet, "xxHash fast digest algorithm",
 * doc/xxhash_spec.md of xxHash 0.8: the primes, the four lanes of 32-byte stripes, the
 * convergence, the 8-, 4- and 1-byte tails and the avalanche). tests/test_ensemble.c compares it
 * with Debian's libxxhash. */
#include "ensemble_hash.h"

#include <string.h>

static const uint64_t XXH_P1 = UINT64_C(0x9E3779B185EBCA87), XXH_P2 = UINT64_C(0xC2B2AE3D27D4EB4F),
                      XXH_P3 = UINT64_C(0x165667B19E3779F9), XXH_P4 = UINT64_C(0x85EBCA77C2B2AE63),
                      XXH_P5 = UINT64_C(0x27D4EB2F165667C5);
static uint64_t xxh_rotl(uint64_t x, int r) { return x << r | x >> (64 - r); }
static uint64_t xxh_round(uint64_t acc, uint64_t w) { return xxh_rotl(acc + w * XXH_P2, 31) * XXH_P1; }
static uint64_t xxh_word(const unsigned char *p)
{
    uint64_t w;
    memcpy(&w, p, sizeof w);
    return w;
}
uint64_t ensemble_xxh64(const void *data, size_t len, uint64_t seed)
{
    const unsigned char *p = data, *end = p + len;
    uint64_t h;
    if (len >= 32) {
        uint64_t v[4] = {seed + XXH_P1 + XXH_P2, seed + XXH_P2, seed, seed - XXH_P1};
        for (; end - p >= 32; p += 32)
            for (int i = 0; i < 4; ++i) v[i] = xxh_round(v[i], xxh_word(p + 8 * i));
        h = xxh_rotl(v[0], 1) + xxh_rotl(v[1], 7) + xxh_rotl(v[2], 12) + xxh_rotl(v[3], 18);
        for (int i = 0; i < 4; ++i) h = (h ^ xxh_round(0, v[i])) * XXH_P1 + XXH_P4;
    } else {
        h = seed + XXH_P5;
    }
    h += (uint64_t)len;
    for (; end - p >= 8; p += 8) h = xxh_rotl(h ^ xxh_round(0, xxh_word(p)), 27) * XXH_P1 + XXH_P4;
    if (end - p >= 4) {
        uint32_t w;
        memcpy(&w, p, sizeof w);
        h = xxh_rotl(h ^ (uint64_t)w * XXH_P1, 23) * XXH_P2 + XXH_P3;
        p += 4;
    }
    for (; p < end; ++p) h = xxh_rotl(h ^ *p * XXH_P5, 11) * XXH_P1;
    h ^= h >> 33;
    h *= XXH_P2;
    h ^= h >> 29;
    h *= XXH_P3;
    return h ^ h >> 32;
}
