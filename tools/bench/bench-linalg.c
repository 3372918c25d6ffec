/* SPDX-License-Identifier: MIT */
/*
 * bench-linalg - GFLOP/s of the trainer's blocked Cholesky (tools/lib/linalg.c)
 * on random SPD matrices, best of 3 (--repeats), for the sizes given.
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "cli.h"
#include "linalg.h"
#include "rng.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (1e-9 * (double)t.tv_nsec);
}

static const char help[] =
    "usage: bench-linalg [--repeats R] N...\n"
    "  N                 matrix sizes, 2 .. 20000 (an N x N double matrix each)\n"
    "  --repeats R       factorisations per size, the best one counts, 1 .. 100 (default 3)\n"
    "  -h, --help        this text; --version: the program's version\n"
    "Output: CSV n,seconds,gflops on stdout. Exit status: 0 done, 1 out of memory or a\n"
    "factorisation failed, 2 a usage error.\n";

enum { OPT_REPEATS, OPT_COUNT };
static const cli_option_t options[OPT_COUNT] = {[OPT_REPEATS] = {"repeats", true}};
static const cli_program_t program = {"bench-linalg", help, options, OPT_COUNT, NULL, false};

int main(int argc, char **argv)
{
    unsigned repeats = 3;
    const char *val = NULL;
    int first = 0;
    while (cli_next_option(&program, argc, argv, &val, &first) != CLI_END) {
        repeats = (unsigned)cli_option_whole(program.prog, "--repeats", val, 1, 100); /* the one option */
    }
    if (first == argc) {
        cli_usage_error(&program, "give one matrix size or more");
    }
    size_t sizes[64];
    const int count = argc - first;
    if (count > (int)(sizeof sizes / sizeof sizes[0])) {
        cli_usage_error(&program, "more than %zu sizes", sizeof sizes / sizeof sizes[0]);
    }
    for (int a = 0; a < count; a++) {
        sizes[a] = (size_t)cli_option_whole(program.prog, "N", argv[first + a], 2, 20000);
    }
    printf("n,seconds,gflops\n");
    for (int a = 0; a < count; a++) {
        const size_t n = sizes[a];
        double *g = malloc(n * n * sizeof *g);
        double *h = malloc(n * n * sizeof *h);
        if (g == NULL || h == NULL) {
            fprintf(stderr, "bench-linalg: out of memory for n = %zu\n", n);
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
        for (unsigned rep = 0; rep < repeats; rep++) {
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
