/*
 * bench-core - per-call cost of the core on the host: the LSSVM map (float
 * and fixed point, value + Jacobian) and one model tick per wheel on the
 * baseline and LSSVM links.
 *
 *   bench-core time             ns per call, best of 7 repetitions
 *   bench-core count WHAT N     run WHAT N times (for instruction counts
 *                               under callgrind: the difference of two N)
 */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "tire.h"
#include "tire_lssvm.h"
#include "tire_lssvm_vectors.h"

typedef struct {
    tire_model_t model;
    tire_input_t input;
} wheel_t;

static volatile tire_real_t sink; /* keeps the results alive */

static void run_eval(unsigned n)
{
    tire_real_t y[3];
    tire_real_t jac[3][7];
    uint32_t st = 0U;
    for (unsigned k = 0; k < n; k++) {
        const double *v = tire_lssvm_vector_x[k % TIRE_LSSVM_VECTOR_COUNT];
        const tire_real_t x[7] = {(tire_real_t)v[0], (tire_real_t)v[1], (tire_real_t)v[2], (tire_real_t)v[3],
                                  (tire_real_t)v[4], (tire_real_t)v[5], (tire_real_t)v[6]};
        (void)tire_lssvm_eval(&tire_lssvm_default, x, y, jac, &st);
        sink = y[1] + jac[1][1];
    }
}

static int32_t q(double x, int frac)
{
    return (int32_t)(x * (double)(1L << frac));
}

static void run_eval_q(unsigned n)
{
    int32_t y[3];
    int32_t jac[3][7];
    uint32_t st = 0U;
    for (unsigned k = 0; k < n; k++) {
        const double *v = tire_lssvm_vector_x[k % TIRE_LSSVM_VECTOR_COUNT];
        const int32_t x[7] = {q(v[0], 24), q(v[1], 24), q(v[2], 24), q(v[3], 20), q(v[4], 20), q(v[5], 20), q(v[6], 8)};
        (void)tire_lssvm_eval_q(&tire_lssvm_default, x, y, jac, &st);
        sink = (tire_real_t)(y[1] + jac[1][1]);
    }
}

static void run_step(unsigned n, tire_link_t link)
{
    wheel_t w;
    tire_config_t cfg;
    tire_output_t out;
    tire_config_default(&cfg);
    cfg.link = link;
    (void)tire_init(&w.model, &cfg);
    (void)tire_input_from_slip(&w.model, TIRE_R(2.0), TIRE_R(0.15), TIRE_R(4000.0), TIRE_R(140.0), &w.input);
    (void)tire_step(&w.model, &w.input, &out); /* placement outside the timed loop */
    for (unsigned k = 0; k < n; k++) {
        /* a 2 Hz load wobble keeps the state moving */
        w.input.load_n = TIRE_R(4000.0) + (TIRE_R(300.0) * (tire_real_t)((k % 500U) < 250U ? 1 : -1));
        (void)tire_step(&w.model, &w.input, &out);
        sink = out.drawbar_pull_n;
    }
}

static void run_step_baseline(unsigned n)
{
    run_step(n, tire_link_linear(&tire_link_table1));
}

static void run_step_lssvm(unsigned n)
{
    run_step(n, tire_link_lssvm(&tire_lssvm_default));
}

static void run_step_lssvm_q(unsigned n)
{
    run_step(n, tire_link_lssvm_q(&tire_lssvm_default));
}

typedef struct {
    const char *name;
    const char *what;
    void (*run)(unsigned);
    unsigned n;
} case_t;

static const case_t cases[] = {
    {"eval", "LSSVM map float (value + Jacobian)", run_eval, 20000},
    {"eval_q", "LSSVM map fixed point (value + Jacobian)", run_eval_q, 20000},
    {"step_baseline", "model tick on the baseline link", run_step_baseline, 20000},
    {"step_lssvm", "model tick on the LSSVM link (float)", run_step_lssvm, 20000},
    {"step_lssvm_q", "model tick on the LSSVM link (fixed)", run_step_lssvm_q, 20000},
};

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (1e-9 * (double)t.tv_nsec);
}

int main(int argc, char **argv)
{
    const size_t n_cases = sizeof cases / sizeof cases[0];
    if (argc == 2 && strcmp(argv[1], "time") == 0) {
        printf("case,what,ns_per_call\n");
        for (size_t c = 0; c < n_cases; c++) {
            double best = 1e30;
            for (int rep = 0; rep < 7; rep++) {
                const double t0 = now_s();
                cases[c].run(cases[c].n);
                const double dt = (now_s() - t0) / cases[c].n;
                best = (dt < best) ? dt : best;
            }
            printf("%s,%s,%.1f\n", cases[c].name, cases[c].what, best * 1e9);
        }
        return 0;
    }
    if (argc == 4 && strcmp(argv[1], "count") == 0) {
        for (size_t c = 0; c < n_cases; c++) {
            if (strcmp(argv[2], cases[c].name) == 0) {
                cases[c].run((unsigned)strtoul(argv[3], NULL, 10));
                return 0;
            }
        }
    }
    fprintf(stderr, "usage: bench-core time | bench-core count CASE N\n  cases:");
    for (size_t c = 0; c < n_cases; c++) {
        fprintf(stderr, " %s", cases[c].name);
    }
    fprintf(stderr, "\n");
    return 2;
}
