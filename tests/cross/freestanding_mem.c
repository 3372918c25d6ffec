/* SPDX-License-Identifier: MIT */
/* memcpy/memset for the -nostdlib link check of core/: the compiler emits
 * calls to them for struct copies, and every firmware C runtime has them. */
#include <stddef.h>

void *memcpy(void *dst, const void *src, size_t n);
void *memset(void *dst, int c, size_t n);

void *memcpy(void *dst, const void *src, size_t n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    while (n-- > 0U) {
        *d++ = *s++;
    }
    return dst;
}

void *memset(void *dst, int c, size_t n)
{
    unsigned char *d = dst;
    while (n-- > 0U) {
        *d++ = (unsigned char)c;
    }
    return dst;
}
