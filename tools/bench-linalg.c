/* SPDX-License-Identifier: MIT */
/*
 * bench-linalg - GFLOP/s of the trainer's blocked Cholesky (tools/linalg.c)
 * on random SPD matrices, best of 3, for the sizes given.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "linalg.h"
#include "rng.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (1e-9 * (double)t.tv_nsec);
}

int main(int argc, char **argv)
{
    printf("n,seconds,gflops\n");
    for (int a = 1; a < argc; a++) {
        const size_t n = (size_t)strtoul(argv[a], NULL, 10);
        double *g = malloc(n * n * sizeof *g);
        double *h = malloc(n * n * sizeof *h);
        if (g == NULL || h == NULL || n < 2) {
            fprintf(stderr, "bench-linalg: bad size %s\n", argv[a]);
            return 1;
        }
        /* A kernel-like SPD matrix: exp(-|i - j| / n) + I. */
        rng_t r;
        rng_seed(&r, 1);
        for (size_t i = 0; i < n; i++) {
            for (size_t j = 0; j <= i; j++) {
                g[(i * n) + j] = (0.5 * rng_uniform(&r) / (double)n) + ((i == j) ? 2.0 : 0.0);
            }
        }
        double best = 1e30;
        for (int rep = 0; rep < 3; rep++) {
            for (size_t i = 0; i < n * n; i++) {
                h[i] = g[i];
            }
            const double t0 = now_s();
            if (la_cholesky(h, n, n) != 0) {
                fprintf(stderr, "bench-linalg: not SPD\n");
                return 1;
            }
            const double dt = now_s() - t0;
            best = (dt < best) ? dt : best;
        }
        printf("%zu,%.4f,%.2f\n", n, best, la_cholesky_flops(n) / best * 1e-9);
        free(g);
        free(h);
    }
    return 0;
}
