/* SPDX-License-Identifier: MIT */
/*
 * bench-core - per-call cost of the core on the host: the LSSVM map (float
 * and fixed point, value + Jacobian, and the plain double reference of
 * bench-lssvm-ref.c) and one model tick per wheel on the baseline and LSSVM
 * links.
 *
 *   bench-core time             ns per call, best of 7 rounds over all cases (--rounds)
 *   bench-core count WHAT N     run WHAT N times (for instruction counts
 *                               under callgrind: the difference of two N)
 *   bench-core accuracy         largest differences of the core's float and
 *                               fixed-point maps from the double reference
 *                               over the test vectors
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench-lssvm-ref.h"
#include "cli.h"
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

static void run_eval_ref(unsigned n)
{
    double y[3];
    double jac[3][7];
    for (unsigned k = 0; k < n; k++) {
        lssvm_ref_eval(&tire_lssvm_default, tire_lssvm_vector_x[k % TIRE_LSSVM_VECTOR_COUNT], y, jac);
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
    cfg.refresh_s = TIRE_REFRESH_NODE_S; /* the node's step, as the firmware runs it */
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
    run_step(n, tire_link_lssvm_fixed(&tire_lssvm_default));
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
    {"eval_ref", "LSSVM map in plain double with libm exp (value + Jacobian)", run_eval_ref, 20000},
    {"step_baseline", "model tick on the baseline link (Jacobian every 8 ms)", run_step_baseline, 20000},
    {"step_lssvm", "model tick on the float LSSVM link (Jacobian every 8 ms)", run_step_lssvm, 20000},
    {"step_lssvm_q", "model tick on the fixed-point LSSVM link (Jacobian every 8 ms)", run_step_lssvm_q, 20000},
};

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (1e-9 * (double)t.tv_nsec);
}

/* Largest |a - ref| per output over the vectors, and of the Jacobian relative
 * to each entry's largest |ref| over the vectors. */
typedef struct {
    double y[3];
    double jac;
} diff_t;

static void diff_update(diff_t *d, const double y[3], const double ref[3])
{
    for (int o = 0; o < 3; o++) {
        d->y[o] = fmax(d->y[o], fabs(y[o] - ref[o]));
    }
}

static void diff_print(const char *what, const diff_t *d)
{
    printf("%s,%.3g,%.3g,%.3g,", what, d->y[0], d->y[1], d->y[2]);
    if (isnan(d->jac)) {
        printf("-\n"); /* not compared */
    } else {
        printf("%.2g\n", d->jac);
    }
}

static int accuracy(void)
{
    static double ref_y[TIRE_LSSVM_VECTOR_COUNT][3];
    static double ref_j[TIRE_LSSVM_VECTOR_COUNT][3][7];
    double scale[3][7] = {{0.0}};
    for (unsigned v = 0; v < TIRE_LSSVM_VECTOR_COUNT; v++) {
        lssvm_ref_eval(&tire_lssvm_default, tire_lssvm_vector_x[v], ref_y[v], ref_j[v]);
        for (int o = 0; o < 3; o++) {
            for (int i = 0; i < 7; i++) {
                scale[o][i] = fmax(scale[o][i], fabs(ref_j[v][o][i]));
            }
        }
    }
    diff_t fl = {{0.0, 0.0, 0.0}, 0.0};
    diff_t fx = {{0.0, 0.0, 0.0}, 0.0};
    diff_t rt = {{0.0, 0.0, 0.0}, 0.0};
    diff_t ft = {{0.0, 0.0, 0.0}, 0.0};
    unsigned flagged = 0;
    for (unsigned v = 0; v < TIRE_LSSVM_VECTOR_COUNT; v++) {
        const double *xv = tire_lssvm_vector_x[v];
        tire_real_t x[7];
        int32_t x_q[7];
        for (int i = 0; i < 7; i++) {
            x[i] = (tire_real_t)xv[i];
            x_q[i] = q(xv[i], i < 3 ? 24 : (i < 6 ? 20 : 8));
        }
        tire_real_t y[3];
        tire_real_t jac[3][7];
        int32_t y_q[3];
        int32_t jac_q[3][7];
        uint32_t st = 0U;
        uint32_t st_q = 0U;
        if (tire_lssvm_eval(&tire_lssvm_default, x, y, jac, &st) != TIRE_OK ||
            tire_lssvm_eval_q(&tire_lssvm_default, x_q, y_q, jac_q, &st_q) != TIRE_OK) {
            fprintf(stderr, "bench-core: evaluation failed\n");
            return 1;
        }
        flagged += (st != 0U || st_q != 0U) ? 1U : 0U;
        double yf[3];
        double yx[3];
        for (int o = 0; o < 3; o++) {
            yf[o] = (double)y[o];
            yx[o] = ldexp((double)y_q[o], -(int)TIRE_LSSVM_Q_OUT_FRAC);
            for (int i = 0; i < 7; i++) {
                const double s = (scale[o][i] > 0.0) ? scale[o][i] : 1.0;
                fl.jac = fmax(fl.jac, fabs((double)jac[o][i] - ref_j[v][o][i]) / s);
                fx.jac = fmax(fx.jac, fabs(ldexp((double)jac_q[o][i], -(int)TIRE_LSSVM_Q_JAC_FRAC) - ref_j[v][o][i]) / s);
            }
        }
        diff_update(&fl, yf, ref_y[v]);
        diff_update(&fx, yx, ref_y[v]);
        diff_update(&rt, ref_y[v], tire_lssvm_vector_y[v]);
        diff_update(&ft, yf, tire_lssvm_vector_y[v]);
    }
    printf("what,F_Ax,F_Az,M_A,jacobian\n");
    diff_print("float_vs_ref", &fl);
    diff_print("fixed_vs_ref", &fx);
    /* the trainer's prediction from its double tables (values only): what
     * storing the tables in float costs, and the float core's total */
    rt.jac = NAN;
    ft.jac = NAN;
    diff_print("ref_vs_trained", &rt);
    diff_print("float_vs_trained", &ft);
    printf("vectors,%u\nenvelope_flagged,%u\n", (unsigned)TIRE_LSSVM_VECTOR_COUNT, flagged);
    return 0;
}

static const char help[] =
    "usage: bench-core [--rounds R] time   ns per call of each case, best of R rounds over all cases\n"
    "       bench-core count CASE N        run CASE N times (instruction counts under callgrind:\n"
    "                                      the difference of two N)\n"
    "       bench-core accuracy            largest differences of the core's float and fixed-point\n"
    "                                      maps from the double reference over the test vectors\n"
    "  --rounds R          rounds of 'time', 1 .. 1000 (default 7)\n"
    "  -h, --help          this text; --version: the program's version\n"
    "CASE: a name of the first column of 'time' (eval, eval_q, eval_ref, step_*). Output: CSV on stdout.\n"
    "Exit status: 0 done, 2 a usage error.\n";

enum { OPT_ROUNDS, OPT_COUNT };
static const cli_option_t options[OPT_COUNT] = {[OPT_ROUNDS] = {"rounds", true}};
static const cli_program_t program = {"bench-core", help, options, OPT_COUNT, NULL, false};

#define N_CASES (sizeof cases / sizeof cases[0])

/* ns per call of every case, best of `rounds`; the rounds go round all
 * cases, so a load on the shared machine falls on every case alike. */
static int time_cases(unsigned rounds)
{
    double best[N_CASES];
    for (size_t c = 0; c < N_CASES; c++) {
        best[c] = 1e30;
    }
    for (unsigned rep = 0; rep < rounds; rep++) {
        for (size_t c = 0; c < N_CASES; c++) {
            const double t0 = now_s();
            cases[c].run(cases[c].n);
            const double dt = (now_s() - t0) / cases[c].n;
            best[c] = (dt < best[c]) ? dt : best[c];
        }
    }
    printf("case,what,ns_per_call\n");
    for (size_t c = 0; c < N_CASES; c++) {
        printf("%s,%s,%.1f\n", cases[c].name, cases[c].what, best[c] * 1e9);
    }
    return 0;
}

/* count CASE N */
static int count_case(const char *name, const char *times)
{
    const unsigned n = (unsigned)cli_option_whole(program.prog, "count N", times, 0, 4e9);
    for (size_t c = 0; c < N_CASES; c++) {
        if (strcmp(name, cases[c].name) == 0) {
            cases[c].run(n);
            return 0;
        }
    }
    cli_usage_error(&program, "unknown case '%s'", name);
}

int main(int argc, char **argv)
{
    unsigned rounds = 7;
    const char *val = NULL;
    int first = 0;
    while (cli_next_option(&program, argc, argv, &val, &first) != CLI_END) {
        rounds = (unsigned)cli_option_whole(program.prog, "--rounds", val, 1, 1000); /* the one option */
    }
    const int operands = argc - first;
    const char *command = (operands > 0) ? argv[first] : "";
    if (operands == 1 && strcmp(command, "time") == 0) {
        return time_cases(rounds);
    }
    if (operands == 1 && strcmp(command, "accuracy") == 0) {
        return accuracy();
    }
    if (operands == 3 && strcmp(command, "count") == 0) {
        return count_case(argv[first + 1], argv[first + 2]);
    }
    if (operands == 0) {
        fputs(help, stderr);
        return 2;
    }
    cli_usage_error(&program, "unknown command or wrong operands: '%s' (time, count CASE N, accuracy)", command);
}
