/* SPDX-License-Identifier: MIT */
/* rng.h - a seeded generator with the same stream on every platform
 * (splitmix64), for data generation, folds and swarms. */
#ifndef RNG_H
#define RNG_H

#include <stdint.h>

typedef struct {
    uint64_t state;
} rng_t;

void rng_seed(rng_t *r, uint64_t seed);
uint64_t rng_next(rng_t *r);
/* Uniform in [0, 1) with 53 random bits. */
double rng_uniform(rng_t *r);
/* Standard normal (Box-Muller, one value per call). */
double rng_normal(rng_t *r);
/* Uniform integer in [0, n), n > 0 (rejection: no modulo bias). */
uint64_t rng_below(rng_t *r, uint64_t n);

#endif
