/* SPDX-License-Identifier: MIT */
/* FNV-1a over 32-bit words: a checksum that pins integer results bit for
 * bit, the same on the host and every target (tests/test_fixed.c,
 * tests/test_terrain_q.c). */
#ifndef TESTS_CHECKSUM_H
#define TESTS_CHECKSUM_H

#include <stdint.h>

#define CHECKSUM_START 2166136261U /* the FNV offset basis */

static inline uint32_t checksum_words(uint32_t h, const int32_t *words, unsigned n)
{
    uint32_t r = h;
    for (unsigned k = 0; k < n; k++) {
        r = (r ^ (uint32_t)words[k]) * 16777619U; /* the FNV prime */
    }
    return r;
}

#endif
