/* SPDX-License-Identifier: MIT */
#include "rng.h"

#include <math.h>

void rng_seed(rng_t *r, uint64_t seed)
{
    r->state = seed;
}

uint64_t rng_next(rng_t *r)
{
    /* splitmix64 (Steele, Lea, Flood 2014) */
    uint64_t z = (r->state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double rng_uniform(rng_t *r)
{
    return (double)(rng_next(r) >> 11) * 0x1.0p-53;
}

double rng_normal(rng_t *r)
{
    const double u1 = 1.0 - rng_uniform(r); /* (0, 1]: log is finite */
    const double u2 = rng_uniform(r);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

uint64_t rng_below(rng_t *r, uint64_t n)
{
    const uint64_t limit = UINT64_MAX - (UINT64_MAX % n);
    uint64_t x = rng_next(r);
    while (x >= limit) {
        x = rng_next(r);
    }
    return x % n;
}
