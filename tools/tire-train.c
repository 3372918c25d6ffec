/*
 * tire-train - offline HPSO-LSSVM trainer for the spring-damper map.
 *
 * Reads the training CSV (tire-datagen or a user's rig data), scales it,
 * searches (log10 gamma, log10 sigma) by K-fold cross-validation with the
 * paper's hybrid particle swarm (or plain PSO, or a grid, on the same
 * evaluation budget), fits the final model, reports held-out accuracy
 * against the best linear map, and emits the C tables for core/ into gen/.
 * Nothing is written unless the whole run succeeds (temporary file + rename).
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "dataset.h"
#include "linalg.h"
#include "lssvm.h"
#include "rng.h"
#include "swarm.h"
#include "tire.h"
#include "tire_lssvm.h"

#define TRAINER_VERSION "tire-train 1.0"
#define EXIT_USAGE 2
/* Search box (README "Training"): gamma 0.1 .. 1e4, sigma 0.05 .. 20 z-units. */
#define LOG_GAMMA_LO -1.0
#define LOG_GAMMA_HI 4.0
#define LOG_SIGMA_LO -1.3
#define LOG_SIGMA_HI 1.3
#define VECTOR_COUNT 48U
/* Kernel error bound of the integer path, in units of K (README "Fixed point"):
 * table interpolation 9.2e-7 + Q20 rounding of u and u_j 2.2e-6 (2 sqrt(7)
 * 2^-20 max(sqrt(t) e^-t)) + skipped kernels (< 2^-31) and shifts < 4e-7. */
#define FIXED_KERNEL_EPS 3.5e-6

static const char usage[] =
    "usage: tire-train --data FILE [options]\n"
    "\n"
    "  --data FILE          training CSV: dx_m,dz_m,dtheta_rad,dvx_mps,dvz_mps,domega_radps,p_kpa,Fx_N,Fz_N,M_Nm\n"
    "  --test FILE          held-out CSV (same columns): accuracy report vs the best linear map\n"
    "  --max-sv M           fixed-size LSSVM with M k-means prototypes (default 0: dense, one SV per row)\n"
    "  --cv kfold:K | loo   cross-validation (default kfold:5)\n"
    "  --naive-cv           retrain per fold instead of the exact shortcut (for checks and benchmarks)\n"
    "  --check-cv           also compute the naive CV at the optimum and print the relative difference\n"
    "  --optimizer NAME     hpso (default) | pso | grid\n"
    "  --particles S        swarm size (default 20: two groups of 10)\n"
    "  --iterations T       t_max (default 500, paper section 3.1)\n"
    "  --budget B           most fitness evaluations (default particles x (t_max + 1))\n"
    "  --target MSE         precision target: stop when the CV MSE reaches it (default 0: none)\n"
    "  --fixed G,S          skip the search: use gamma G and sigma S\n"
    "  --seed N             shuffle, prototypes and swarm (default 1)\n"
    "  --threads N          fitness evaluations in parallel (default: all cores; results identical)\n"
    "  --emit DIR           write DIR/tire_lssvm_model.c and DIR/tire_lssvm_vectors.h\n"
    "  --quiet              no per-iteration progress on stderr\n"
    "\n"
    "Kernel K = exp(-|z - z'|^2 / (2 sigma^2)), z the z-scored inputs (LS-SVMlab sig2 = 2 sigma^2).\n"
    "Fitness: mean over folds of the validation MSE of the z-scored outputs (paper eq. 9).\n";

typedef struct {
    const char *data;
    const char *test;
    size_t max_sv;
    size_t folds; /* 0: LOO */
    bool naive;
    bool check;
    swarm_kind_t kind;
    size_t particles;
    size_t iterations;
    size_t budget;
    double target;
    bool fixed;
    double fixed_gamma;
    double fixed_sigma;
    uint64_t seed;
    unsigned threads;
    const char *emit;
    bool quiet;
    char command[1024];
} train_options_t;

typedef struct {
    double mean[DATASET_COLUMNS];
    double sd[DATASET_COLUMNS];
    double lo[DATASET_COLUMNS];
    double hi[DATASET_COLUMNS];
} scaling_t;

typedef struct {
    lssvm_data_t data;
    const double *centers;
    size_t m;
    lssvm_cv_t cv;
} fitness_ctx_t;

static void fail_usage(const char *what, const char *arg)
{
    fprintf(stderr, "tire-train: ");
    fprintf(stderr, what, arg);
    fprintf(stderr, " (try --help)\n");
    exit(EXIT_USAGE);
}

static double number(const char *opt, const char *text, double lo, double hi)
{
    return cli_option_number("tire-train", opt, text, lo, hi);
}

static double whole(const char *opt, const char *text, double lo, double hi)
{
    return cli_option_whole("tire-train", opt, text, lo, hi);
}

static void parse(int argc, char **argv, train_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->folds = 5;
    o->kind = SWARM_HPSO;
    o->particles = 20;
    o->iterations = 500;
    o->seed = 1;
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    o->threads = (cores > 0) ? (unsigned)cores : 1U;
    for (int i = 1; i < argc; i++) {
        const char *opt = argv[i];
        if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
            fputs(usage, stdout);
            exit(0);
        }
        if (strcmp(opt, "--naive-cv") == 0) {
            o->naive = true;
            continue;
        }
        if (strcmp(opt, "--check-cv") == 0) {
            o->check = true;
            continue;
        }
        if (strcmp(opt, "--quiet") == 0) {
            o->quiet = true;
            continue;
        }
        if (i + 1 >= argc) {
            fail_usage("option '%s' needs a value", opt);
        }
        const char *val = argv[++i];
        if (strcmp(opt, "--data") == 0) {
            o->data = val;
        } else if (strcmp(opt, "--test") == 0) {
            o->test = val;
        } else if (strcmp(opt, "--max-sv") == 0) {
            o->max_sv = (size_t)whole(opt, val, 0, 4096);
        } else if (strcmp(opt, "--cv") == 0) {
            if (strcmp(val, "loo") == 0) {
                o->folds = 0;
            } else if (strncmp(val, "kfold:", 6) == 0) {
                o->folds = (size_t)whole(opt, val + 6, 2, 100);
            } else {
                fail_usage("--cv takes kfold:K or loo, not '%s'", val);
            }
        } else if (strcmp(opt, "--optimizer") == 0) {
            if (strcmp(val, "hpso") == 0) {
                o->kind = SWARM_HPSO;
            } else if (strcmp(val, "pso") == 0) {
                o->kind = SWARM_PSO;
            } else if (strcmp(val, "grid") == 0) {
                o->kind = SWARM_GRID;
            } else {
                fail_usage("unknown optimizer '%s' (hpso, pso, grid)", val);
            }
        } else if (strcmp(opt, "--particles") == 0) {
            o->particles = (size_t)whole(opt, val, 4, 1000);
        } else if (strcmp(opt, "--iterations") == 0) {
            o->iterations = (size_t)whole(opt, val, 1, 100000);
        } else if (strcmp(opt, "--budget") == 0) {
            o->budget = (size_t)whole(opt, val, 4, 1e7);
        } else if (strcmp(opt, "--target") == 0) {
            o->target = number(opt, val, 0, 1e9);
        } else if (strcmp(opt, "--fixed") == 0) {
            const char *comma = strchr(val, ',');
            if (comma == NULL) {
                fail_usage("--fixed takes GAMMA,SIGMA, not '%s'", val);
            }
            char g[64];
            snprintf(g, sizeof g, "%.*s", (int)(comma - val), val);
            o->fixed = true;
            o->fixed_gamma = number(opt, g, 1e-6, 1e12);
            o->fixed_sigma = number(opt, comma + 1, 1e-4, 1e4);
        } else if (strcmp(opt, "--seed") == 0) {
            o->seed = (uint64_t)whole(opt, val, 0, 9007199254740992.0);
        } else if (strcmp(opt, "--threads") == 0) {
            o->threads = (unsigned)whole(opt, val, 1, 64);
        } else if (strcmp(opt, "--emit") == 0) {
            o->emit = val;
        } else {
            fail_usage("unknown option '%s'", opt);
        }
    }
    if (o->data == NULL) {
        fail_usage("--data FILE is required%s", "");
    }
    /* The settings that shape the model, for the provenance comment: no paths
     * and no thread count, so regenerating elsewhere gives the same bytes. */
    const char *kind = (o->kind == SWARM_HPSO) ? "hpso" : (o->kind == SWARM_PSO) ? "pso" : "grid";
    char cv[32];
    if (o->folds) {
        snprintf(cv, sizeof cv, "kfold:%zu", o->folds);
    } else {
        snprintf(cv, sizeof cv, "loo");
    }
    int w = snprintf(o->command, sizeof o->command, "tire-train --max-sv %zu --cv %s%s --seed %llu", o->max_sv, cv,
                     o->naive ? " --naive-cv" : "", (unsigned long long)o->seed);
    size_t len = (w > 0) ? (size_t)w : 0;
    if (o->fixed) {
        snprintf(o->command + len, sizeof o->command - len, " --fixed %.17g,%.17g", o->fixed_gamma, o->fixed_sigma);
    } else {
        snprintf(o->command + len, sizeof o->command - len,
                 " --optimizer %s --particles %zu --iterations %zu --budget %zu --target %g", kind, o->particles,
                 o->iterations, o->budget, o->target);
    }
}

static void compute_scaling(const dataset_t *ds, scaling_t *s)
{
    for (size_t c = 0; c < DATASET_COLUMNS; c++) {
        double mean = 0.0;
        double sq = 0.0;
        s->lo[c] = (double)INFINITY;
        s->hi[c] = -(double)INFINITY;
        for (size_t i = 0; i < ds->n; i++) {
            const double v = ds->rows[(i * DATASET_COLUMNS) + c];
            mean += v;
            s->lo[c] = fmin(s->lo[c], v);
            s->hi[c] = fmax(s->hi[c], v);
        }
        mean /= (double)ds->n;
        for (size_t i = 0; i < ds->n; i++) {
            const double d = ds->rows[(i * DATASET_COLUMNS) + c] - mean;
            sq += d * d;
        }
        s->mean[c] = mean;
        s->sd[c] = sqrt(sq / (double)(ds->n - 1));
    }
}

/* Scaled inputs and outputs in the shuffled order `perm`. */
static void scale_rows(const dataset_t *ds, const scaling_t *s, const size_t *perm, double *x, double *y)
{
    for (size_t i = 0; i < ds->n; i++) {
        const double *row = &ds->rows[(perm ? perm[i] : i) * DATASET_COLUMNS];
        for (size_t c = 0; c < LSSVM_IN; c++) {
            x[(i * LSSVM_IN) + c] = (row[c] - s->mean[c]) / s->sd[c];
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            y[(i * LSSVM_OUT) + o] = (row[LSSVM_IN + o] - s->mean[LSSVM_IN + o]) / s->sd[LSSVM_IN + o];
        }
    }
}

static double fitness(void *context, const double pos[SWARM_DIM])
{
    const fitness_ctx_t *c = context;
    return lssvm_cv_mse(&c->data, c->centers, c->m, pow(10.0, pos[0]), pow(10.0, pos[1]), &c->cv);
}

static void describe(const double pos[SWARM_DIM], char *buf, size_t size)
{
    snprintf(buf, size, "gamma %.4g  sigma %.4g", pow(10.0, pos[0]), pow(10.0, pos[1]));
}

static double seconds_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

/* ------------------------------------------------------ accuracy --- */

typedef struct {
    double nrmse[LSSVM_OUT]; /* RMSE / std of the test outputs */
    double r2[LSSVM_OUT];
} accuracy_t;

/* Physical inputs to physical outputs. */
typedef void (*predict_fn)(const void *model, const double x[LSSVM_IN], double y[LSSVM_OUT]);

/* The core's envelope verdict on a row: outside the box or in the blend. */
static const tire_lssvm_t *envelope_model;
static bool row_flagged(const double *row)
{
    double y[LSSVM_OUT];
    uint32_t st = 0U;
    (void)tire_lssvm_eval(envelope_model, row, y, NULL, &st);
    return st != 0U;
}

/* Over the rows of test (all, or only those the core does not flag). */
static void accuracy(const dataset_t *test, predict_fn predict, const void *model, bool inside_only, accuracy_t *a)
{
    double sse[LSSVM_OUT] = {0, 0, 0};
    double mean[LSSVM_OUT] = {0, 0, 0};
    double sst[LSSVM_OUT] = {0, 0, 0};
    size_t used = 0;
    for (size_t i = 0; i < test->n; i++) {
        if (!inside_only || !row_flagged(&test->rows[i * DATASET_COLUMNS])) {
            used++;
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                mean[o] += test->rows[(i * DATASET_COLUMNS) + LSSVM_IN + o];
            }
        }
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        mean[o] /= (double)used;
    }
    for (size_t i = 0; i < test->n; i++) {
        const double *row = &test->rows[i * DATASET_COLUMNS];
        if (inside_only && row_flagged(row)) {
            continue;
        }
        double y[LSSVM_OUT];
        predict(model, row, y);
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            const double e = row[LSSVM_IN + o] - y[o];
            const double dm = row[LSSVM_IN + o] - mean[o];
            sse[o] += e * e;
            sst[o] += dm * dm;
        }
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        a->nrmse[o] = sqrt(sse[o] / sst[o]);
        a->r2[o] = 1.0 - (sse[o] / sst[o]);
    }
}

/* The map exactly as the firmware evaluates it: the core's float path on the
 * emitted tables (double build), envelope clamp and fallback blend included. */
static void predict_core(const void *model, const double x[LSSVM_IN], double y[LSSVM_OUT])
{
    uint32_t st = 0U;
    (void)tire_lssvm_eval(model, x, y, NULL, &st);
}

/* Best affine map on the scaled data: least squares through the normal equations. */
typedef struct {
    double w[LSSVM_IN + 1][LSSVM_OUT];
    const scaling_t *scaling;
} linear_model_t;

static bool fit_linear(const lssvm_data_t *d, linear_model_t *lin)
{
    enum { P = LSSVM_IN + 1 };
    double a[P * P] = {0};
    double b[P * LSSVM_OUT] = {0};
    for (size_t i = 0; i < d->n; i++) {
        double z[P];
        memcpy(z, &d->x[i * LSSVM_IN], LSSVM_IN * sizeof z[0]);
        z[LSSVM_IN] = 1.0;
        for (size_t r = 0; r < P; r++) {
            for (size_t c = 0; c <= r; c++) {
                a[(r * P) + c] += z[r] * z[c];
            }
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                b[(r * LSSVM_OUT) + o] += z[r] * d->y[(i * LSSVM_OUT) + o];
            }
        }
    }
    if (la_cholesky(a, P, P) != 0) {
        return false;
    }
    la_solve_lower(a, P, P, b, LSSVM_OUT, LSSVM_OUT);
    la_solve_lower_t(a, P, P, b, LSSVM_OUT, LSSVM_OUT);
    memcpy(lin->w, b, sizeof lin->w);
    return true;
}

static void predict_linear(const void *model, const double x[LSSVM_IN], double y[LSSVM_OUT])
{
    const linear_model_t *lin = model;
    const scaling_t *s = lin->scaling;
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        double v = lin->w[LSSVM_IN][o];
        for (size_t c = 0; c < LSSVM_IN; c++) {
            v += lin->w[c][o] * ((x[c] - s->mean[c]) / s->sd[c]);
        }
        y[o] = s->mean[LSSVM_IN + o] + (s->sd[LSSVM_IN + o] * v);
    }
}

/* ---------------------------------------------------------- emit --- */

/* Input Q fractional bits, as core/tire_lssvm.h. */
static const int input_frac[LSSVM_IN] = {24, 24, 24, 20, 20, 20, 8};
#define OUT_FRAC 15
#define JAC_FRAC 11
#define U_FRAC 20

/* Mantissa/shift with |m| in [2^22, 2^23) and m 2^-s = c. */
static bool mantissa_shift(double c, int32_t *m, int *s)
{
    if (!(fabs(c) > 0.0)) {
        *m = 0;
        *s = 0;
        return true;
    }
    const int e = (int)floor(log2(fabs(c)));
    *s = 22 - e;
    if (*s < 0 || *s > 62) {
        return false;
    }
    *m = (int32_t)llround(ldexp(c, *s));
    return true;
}

typedef struct {
    /* float tables, physical/kernel units */
    size_t m;
    double *sv_u;    /* m x 7 */
    double *alpha;   /* m x 3 */
    double bias[LSSVM_OUT];
    double offset[LSSVM_IN];
    double gain[LSSVM_IN];
    double lo[LSSVM_IN];
    double hi[LSSVM_IN];
    /* fixed */
    int32_t *sv_q;
    int32_t *alpha_q;
    int alpha_frac[LSSVM_OUT];
    int32_t bias_q[LSSVM_OUT];
    int32_t offset_q[LSSVM_IN];
    int32_t gain_q[LSSVM_IN];
    int shift[LSSVM_IN];
    int32_t lo_q[LSSVM_IN];
    int32_t hi_q[LSSVM_IN];
    int32_t jac_mul[LSSVM_OUT][LSSVM_IN];
    int jac_shift[LSSVM_OUT][LSSVM_IN];
    double fallback[LSSVM_OUT][2];
    int32_t fallback_mul[LSSVM_OUT][2];
    int fallback_shift[LSSVM_OUT][2];
    int32_t fallback_jac_q[LSSVM_OUT][2];
    double far_t;
    unsigned long long far_t_q;
    double bound[LSSVM_OUT];
} tables_t;

static bool fits_i32(double v)
{
    return v > -2147483648.0 && v < 2147483647.0;
}

/* Twice the largest distance (in kernel units, squared: 4x) from a training
 * row to its nearest support vector other than itself: beyond it an input is
 * farther from the data than any training row was. */
static double far_threshold(const lssvm_data_t *d, const double *sv_z, size_t m, bool dense, double sigma)
{
    double worst = 0.0;
    for (size_t i = 0; i < d->n; i++) {
        double best = (double)INFINITY;
        for (size_t j = 0; j < m; j++) {
            if (dense && j == i) {
                continue;
            }
            double s2 = 0.0;
            for (size_t k = 0; k < LSSVM_IN; k++) {
                const double dd = d->x[(i * LSSVM_IN) + k] - sv_z[(j * LSSVM_IN) + k];
                s2 += dd * dd;
            }
            best = fmin(best, s2);
        }
        worst = fmax(worst, best);
    }
    return 4.0 * worst / (2.0 * sigma * sigma);
}

static bool build_tables(const scaling_t *s, const double *sv_z, size_t m, const double *coef,
                         const double bias[LSSVM_OUT], double sigma, double far_t, tables_t *t, char *err,
                         size_t err_size)
{
    t->m = m;
    t->sv_u = malloc(m * LSSVM_IN * sizeof *t->sv_u);
    t->alpha = malloc(m * LSSVM_OUT * sizeof *t->alpha);
    t->sv_q = malloc(m * LSSVM_IN * sizeof *t->sv_q);
    t->alpha_q = malloc(m * LSSVM_OUT * sizeof *t->alpha_q);
    if (!t->sv_u || !t->alpha || !t->sv_q || !t->alpha_q) {
        snprintf(err, err_size, "out of memory");
        return false;
    }
    const double ks = sigma * sqrt(2.0); /* z / (sigma sqrt 2) = kernel units */
    for (size_t i = 0; i < LSSVM_IN; i++) {
        t->offset[i] = s->mean[i];
        t->gain[i] = 1.0 / (s->sd[i] * ks);
        t->lo[i] = s->lo[i];
        t->hi[i] = s->hi[i];
        const double q = ldexp(1.0, input_frac[i]);
        if (!fits_i32(s->lo[i] * q) || !fits_i32(s->hi[i] * q)) {
            snprintf(err, err_size, "input %zu envelope [%g, %g] does not fit its Q format", i, s->lo[i], s->hi[i]);
            return false;
        }
        t->offset_q[i] = (int32_t)llround(s->mean[i] * q);
        t->lo_q[i] = (int32_t)ceil(s->lo[i] * q);
        t->hi_q[i] = (int32_t)floor(s->hi[i] * q);
        /* u_q20 = (x_q - offset_q) gain 2^(20 - frac) */
        if (!mantissa_shift(t->gain[i] * ldexp(1.0, U_FRAC - input_frac[i]), &t->gain_q[i], &t->shift[i]) ||
            t->shift[i] < 1) {
            snprintf(err, err_size, "input %zu gain %g has no Q representation", i, t->gain[i]);
            return false;
        }
        const double umax = fmax(fabs(s->lo[i] - s->mean[i]), fabs(s->hi[i] - s->mean[i])) * t->gain[i];
        if (umax * ldexp(1.0, U_FRAC) > ldexp(1.0, 30)) {
            snprintf(err, err_size, "input %zu spans %g kernel units: beyond the Q11.20 range", i, umax);
            return false;
        }
    }
    for (size_t j = 0; j < m; j++) {
        for (size_t i = 0; i < LSSVM_IN; i++) {
            t->sv_u[(j * LSSVM_IN) + i] = sv_z[(j * LSSVM_IN) + i] / ks;
            t->sv_q[(j * LSSVM_IN) + i] = (int32_t)llround(ldexp(t->sv_u[(j * LSSVM_IN) + i], U_FRAC));
        }
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        const double osd = s->sd[LSSVM_IN + o];
        t->bias[o] = s->mean[LSSVM_IN + o] + (osd * bias[o]);
        double amax = 0.0;
        double asum = 0.0;
        for (size_t j = 0; j < m; j++) {
            const double a = osd * coef[(j * LSSVM_OUT) + o];
            t->alpha[(j * LSSVM_OUT) + o] = a;
            amax = fmax(amax, fabs(a));
            asum += fabs(a);
        }
        /* |alpha_q| < 2^23 keeps K alpha in int32 (core/tire_lssvm.c) */
        int af = (amax > 0.0) ? (int)floor(log2((ldexp(1.0, 23) - 1.0) / amax)) : 30;
        af = (af > 40) ? 40 : af;
        if (af < -16) {
            snprintf(err, err_size, "output %zu: |alpha| up to %g does not fit the fixed-point format", o, amax);
            return false;
        }
        t->alpha_frac[o] = af;
        for (size_t j = 0; j < m; j++) {
            t->alpha_q[(j * LSSVM_OUT) + o] = (int32_t)llround(ldexp(t->alpha[(j * LSSVM_OUT) + o], af));
        }
        if (!fits_i32(ldexp(t->bias[o], OUT_FRAC))) {
            snprintf(err, err_size, "output %zu bias %g beyond Q16.15", o, t->bias[o]);
            return false;
        }
        t->bias_q[o] = (int32_t)llround(ldexp(t->bias[o], OUT_FRAC));
        /* J_q11 = ((S >> 20) mul) >> shift, S = sum p d in 2^-(af + 20) units */
        for (size_t i = 0; i < LSSVM_IN; i++) {
            const double c = -2.0 * t->gain[i] * ldexp(1.0, 20 - af - U_FRAC + JAC_FRAC);
            if (!mantissa_shift(c, &t->jac_mul[o][i], &t->jac_shift[o][i])) {
                snprintf(err, err_size, "Jacobian scale %g of output %zu input %zu has no Q representation", c, o, i);
                return false;
            }
        }
        t->bound[o] = (asum * FIXED_KERNEL_EPS) + ((double)(m + 1) * ldexp(1.0, -af)) + ldexp(1.0, -OUT_FRAC);
        /* fallback link k_o q_o + c_o r_o (Table 1): q in Q24, r in Q20, F in Q15 */
        t->fallback[o][0] = (double)tire_link_table1.stiffness[o];
        t->fallback[o][1] = (double)tire_link_table1.damping[o];
        for (size_t k = 0; k < 2; k++) {
            const int frac = input_frac[o + (3 * k)];
            if (!mantissa_shift(t->fallback[o][k] * ldexp(1.0, OUT_FRAC - frac), &t->fallback_mul[o][k], &t->fallback_shift[o][k]) ||
                !fits_i32(ldexp(t->fallback[o][k], JAC_FRAC))) {
                snprintf(err, err_size, "fallback coefficient %g has no Q representation", t->fallback[o][k]);
                return false;
            }
            t->fallback_jac_q[o][k] = (int32_t)llround(ldexp(t->fallback[o][k], JAC_FRAC));
        }
    }
    t->far_t = far_t;
    t->far_t_q = (unsigned long long)llround(ldexp(far_t, 40));
    return true;
}

static void free_tables(tables_t *t)
{
    free(t->sv_u);
    free(t->alpha);
    free(t->sv_q);
    free(t->alpha_q);
}

/* Opens path.tmp for writing. */
static FILE *open_tmp(const char *path, char *tmp, size_t size)
{
    snprintf(tmp, size, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (f == NULL) {
        fprintf(stderr, "tire-train: cannot write '%s': %s\n", tmp, strerror(errno));
    }
    return f;
}

static void print_reals(FILE *f, const char *name, const double *v, size_t rows, size_t cols)
{
    fprintf(f, "static const tire_real_t %s[%zu] = {\n", name, rows * cols);
    for (size_t r = 0; r < rows; r++) {
        fprintf(f, "   ");
        for (size_t c = 0; c < cols; c++) {
            fprintf(f, " TIRE_R(%.17g),", v[(r * cols) + c]);
        }
        fprintf(f, "\n");
    }
    fprintf(f, "};\n\n");
}

static void print_ints(FILE *f, const char *name, const int32_t *v, size_t rows, size_t cols)
{
    fprintf(f, "static const int32_t %s[%zu] = {\n", name, rows * cols);
    for (size_t r = 0; r < rows; r++) {
        fprintf(f, "   ");
        for (size_t c = 0; c < cols; c++) {
            fprintf(f, " %ld,", (long)v[(r * cols) + c]);
        }
        fprintf(f, "\n");
    }
    fprintf(f, "};\n\n");
}

static void print_vec_r(FILE *f, const double *v, size_t n)
{
    fprintf(f, "{");
    for (size_t i = 0; i < n; i++) {
        fprintf(f, "%sTIRE_R(%.17g)", i ? ", " : "", v[i]);
    }
    fprintf(f, "}");
}

static void print_vec_i(FILE *f, const int32_t *v, size_t n)
{
    fprintf(f, "{");
    for (size_t i = 0; i < n; i++) {
        fprintf(f, "%s%ld", i ? ", " : "", (long)v[i]);
    }
    fprintf(f, "}");
}

typedef struct {
    const train_options_t *opt;
    const dataset_t *ds;
    double gamma;
    double sigma;
    double cv_mse;
    size_t folds;
    size_t evaluations;
} provenance_t;

static void print_provenance(FILE *f, const provenance_t *p)
{
    fprintf(f,
            " * Generated by %s: do not edit; regenerate with `make gen`.\n"
            " * Settings: %s\n"
            " * Training rows %zu, data FNV-1a-64 %016llx, seed %llu, %s CV (%zu folds),\n"
            " * CV MSE %.6e on z-scored outputs after %zu evaluations.\n"
            " * gamma %.9g, sigma %.9g in z-score units: K = exp(-|z - z'|^2 / (2 sigma^2))\n"
            " * (LS-SVMlab sig2 = %.9g; scikit-learn gamma = %.9g).\n",
            TRAINER_VERSION, p->opt->command, p->ds->n, (unsigned long long)p->ds->hash,
            (unsigned long long)p->opt->seed, p->opt->naive ? "naive" : "exact", p->folds, p->cv_mse, p->evaluations,
            p->gamma, p->sigma, 2.0 * p->sigma * p->sigma, 1.0 / (2.0 * p->sigma * p->sigma));
}

/* A core model over the tables (double build: tire_real_t is double). */
static void core_view(const tables_t *t, const provenance_t *p, tire_lssvm_t *c)
{
    memset(c, 0, sizeof *c);
    c->sv_count = (uint32_t)t->m;
    c->sv = t->sv_u;
    c->alpha = t->alpha;
    c->sv_q = t->sv_q;
    c->alpha_q = t->alpha_q;
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        c->bias[o] = t->bias[o];
        c->alpha_frac[o] = (int8_t)t->alpha_frac[o];
        c->bias_q[o] = t->bias_q[o];
        c->fixed_bound[o] = t->bound[o];
        for (size_t k = 0; k < 2; k++) {
            c->fallback[o][k] = t->fallback[o][k];
            c->fallback_mul[o][k] = t->fallback_mul[o][k];
            c->fallback_shift[o][k] = (uint8_t)t->fallback_shift[o][k];
            c->fallback_jac_q[o][k] = t->fallback_jac_q[o][k];
        }
        for (size_t i = 0; i < LSSVM_IN; i++) {
            c->jac_mul[o][i] = t->jac_mul[o][i];
            c->jac_shift[o][i] = (uint8_t)t->jac_shift[o][i];
        }
    }
    for (size_t i = 0; i < LSSVM_IN; i++) {
        c->in_offset[i] = t->offset[i];
        c->in_gain[i] = t->gain[i];
        c->env_lo[i] = t->lo[i];
        c->env_hi[i] = t->hi[i];
        c->in_offset_q[i] = t->offset_q[i];
        c->in_gain_q[i] = t->gain_q[i];
        c->in_shift[i] = (uint8_t)t->shift[i];
        c->env_lo_q[i] = t->lo_q[i];
        c->env_hi_q[i] = t->hi_q[i];
    }
    c->far_t = t->far_t;
    c->far_t_q = t->far_t_q;
    c->gamma = p->gamma;
    c->sigma = p->sigma;
    c->train_rows = (uint32_t)p->ds->n;
    c->cv_folds = (uint32_t)p->folds;
    c->cv_mse = p->cv_mse;
}

static bool emit_model(const char *dir, const tables_t *t, const provenance_t *p)
{
    char path[4096];
    char tmp[4200];
    snprintf(path, sizeof path, "%s/tire_lssvm_model.c", dir);
    FILE *f = open_tmp(path, tmp, sizeof tmp);
    if (f == NULL) {
        return false;
    }
    fprintf(f, "/*\n * tire_lssvm_model.c - the default LSSVM spring-damper map (%zu support vectors).\n *\n", t->m);
    print_provenance(f, p);
    fprintf(f, " * Fixed point: alpha in Q(%d, %d, %d) fractional bits; stated bound of |fixed - double|:\n"
               " * %.4g N, %.4g N, %.4g N m.\n */\n#include \"tire_lssvm.h\"\n\n",
            t->alpha_frac[0], t->alpha_frac[1], t->alpha_frac[2], t->bound[0], t->bound[1], t->bound[2]);
    print_reals(f, "sv", t->sv_u, t->m, LSSVM_IN);
    print_reals(f, "alpha", t->alpha, t->m, LSSVM_OUT);
    print_ints(f, "sv_q", t->sv_q, t->m, LSSVM_IN);
    print_ints(f, "alpha_q", t->alpha_q, t->m, LSSVM_OUT);
    fprintf(f, "const tire_lssvm_t tire_lssvm_default = {\n    %zuU,\n    sv,\n    alpha,\n    ", t->m);
    print_vec_r(f, t->bias, LSSVM_OUT);
    fprintf(f, ",\n    ");
    print_vec_r(f, t->offset, LSSVM_IN);
    fprintf(f, ",\n    ");
    print_vec_r(f, t->gain, LSSVM_IN);
    fprintf(f, ",\n    ");
    print_vec_r(f, t->lo, LSSVM_IN);
    fprintf(f, ",\n    ");
    print_vec_r(f, t->hi, LSSVM_IN);
    fprintf(f, ",\n    {");
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        fprintf(f, "%s", o ? ", " : "");
        print_vec_r(f, t->fallback[o], 2);
    }
    fprintf(f, "},\n    TIRE_R(%.17g),\n    sv_q,\n    alpha_q,\n    {%d, %d, %d},\n    ", t->far_t, t->alpha_frac[0],
            t->alpha_frac[1], t->alpha_frac[2]);
    print_vec_i(f, t->bias_q, LSSVM_OUT);
    fprintf(f, ",\n    ");
    print_vec_i(f, t->offset_q, LSSVM_IN);
    fprintf(f, ",\n    ");
    print_vec_i(f, t->gain_q, LSSVM_IN);
    fprintf(f, ",\n    {");
    for (size_t i = 0; i < LSSVM_IN; i++) {
        fprintf(f, "%s%dU", i ? ", " : "", t->shift[i]);
    }
    fprintf(f, "},\n    ");
    print_vec_i(f, t->lo_q, LSSVM_IN);
    fprintf(f, ",\n    ");
    print_vec_i(f, t->hi_q, LSSVM_IN);
    fprintf(f, ",\n    {");
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        fprintf(f, "%s", o ? ", " : "");
        print_vec_i(f, t->jac_mul[o], LSSVM_IN);
    }
    fprintf(f, "},\n    {");
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        fprintf(f, "%s{", o ? ", " : "");
        for (size_t i = 0; i < LSSVM_IN; i++) {
            fprintf(f, "%s%dU", i ? ", " : "", t->jac_shift[o][i]);
        }
        fprintf(f, "}");
    }
    fprintf(f, "},\n    {");
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        fprintf(f, "%s", o ? ", " : "");
        print_vec_i(f, t->fallback_mul[o], 2);
    }
    fprintf(f, "},\n    {");
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        fprintf(f, "%s{%dU, %dU}", o ? ", " : "", t->fallback_shift[o][0], t->fallback_shift[o][1]);
    }
    fprintf(f, "},\n    {");
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        fprintf(f, "%s", o ? ", " : "");
        print_vec_i(f, t->fallback_jac_q[o], 2);
    }
    fprintf(f, "},\n    %lluULL", t->far_t_q);
    fprintf(f, ",\n    TIRE_R(%.17g),\n    TIRE_R(%.17g),\n    %zuU,\n    %zuU,\n    TIRE_R(%.17g),\n    ", p->gamma,
            p->sigma, p->ds->n, p->folds, p->cv_mse);
    print_vec_r(f, t->bound, LSSVM_OUT);
    fprintf(f, ",\n};\n");
    if (fclose(f) != 0) {
        fprintf(stderr, "tire-train: cannot write '%s'\n", tmp);
        remove(tmp);
        return false;
    }
    return true;
}

/* Test vectors: inputs and the host double prediction from the emitted tables. */
static bool emit_vectors(const char *dir, const tables_t *t, const dataset_t *src, const provenance_t *p)
{
    char path[4096];
    char tmp[4200];
    snprintf(path, sizeof path, "%s/tire_lssvm_vectors.h", dir);
    FILE *f = open_tmp(path, tmp, sizeof tmp);
    if (f == NULL) {
        return false;
    }
    /* Rows inside the envelope and near the data, where the core's map is the
     * kernel sum alone (no fallback blend), in file order. */
    double (*y)[LSSVM_OUT] = malloc(VECTOR_COUNT * sizeof *y);
    const double **rows = malloc(VECTOR_COUNT * sizeof *rows);
    if (y == NULL || rows == NULL) {
        free(y);
        free(rows);
        fclose(f);
        remove(tmp);
        return false;
    }
    size_t n = 0;
    for (size_t r = 0; r < src->n && n < VECTOR_COUNT; r++) {
        const double *x = &src->rows[r * DATASET_COLUMNS];
        bool inside = true;
        double u[LSSVM_IN];
        for (size_t i = 0; i < LSSVM_IN; i++) {
            inside = inside && x[i] >= t->lo[i] && x[i] <= t->hi[i];
            u[i] = (x[i] - t->offset[i]) * t->gain[i];
        }
        /* y = b + sum alpha_j exp(-|u - u_j|^2), exactly the core's formula in double */
        double t_min = (double)INFINITY;
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            y[n][o] = t->bias[o];
        }
        for (size_t j = 0; j < t->m; j++) {
            double d2 = 0.0;
            for (size_t i = 0; i < LSSVM_IN; i++) {
                const double d = u[i] - t->sv_u[(j * LSSVM_IN) + i];
                d2 += d * d;
            }
            t_min = fmin(t_min, d2);
            const double k = exp(-d2);
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                y[n][o] += k * t->alpha[(j * LSSVM_OUT) + o];
            }
        }
        if (inside && t_min < 0.9 * t->far_t) { /* margin: float and fixed agree it is near */
            rows[n++] = x;
        }
    }
    fprintf(f, "/*\n * tire_lssvm_vectors.h - test vectors for core/tire_lssvm.c: %zu held-out inputs inside the\n"
               " * envelope and near the data, and the prediction of the emitted tables in double on the host.\n *\n", n);
    print_provenance(f, p);
    fprintf(f, " */\n#ifndef TIRE_LSSVM_VECTORS_H\n#define TIRE_LSSVM_VECTORS_H\n\n#define TIRE_LSSVM_VECTOR_COUNT %zuU\n\n"
               "static const double tire_lssvm_vector_x[%zu][7] = {\n", n, n);
    for (size_t v = 0; v < n; v++) {
        const double *x = rows[v];
        fprintf(f, "    {%.17g, %.17g, %.17g, %.17g, %.17g, %.17g, %.17g},\n", x[0], x[1], x[2], x[3], x[4], x[5], x[6]);
    }
    fprintf(f, "};\n\nstatic const double tire_lssvm_vector_y[%zu][3] = {\n", n);
    for (size_t v = 0; v < n; v++) {
        fprintf(f, "    {%.17g, %.17g, %.17g},\n", y[v][0], y[v][1], y[v][2]);
    }
    fprintf(f, "};\n\n#endif /* TIRE_LSSVM_VECTORS_H */\n");
    free(y);
    free(rows);
    if (fclose(f) != 0) {
        fprintf(stderr, "tire-train: cannot write '%s'\n", tmp);
        remove(tmp);
        return false;
    }
    return true;
}

static const char *const emitted[] = {"tire_lssvm_model.c", "tire_lssvm_vectors.h"};

/* Renames the temporary files into place (commit) or removes them. */
static bool finish_emit(const char *dir, bool commit)
{
    bool ok = true;
    for (size_t i = 0; i < sizeof emitted / sizeof emitted[0]; i++) {
        char path[4096];
        char tmp[4200];
        snprintf(path, sizeof path, "%s/%s", dir, emitted[i]);
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        if (!commit) {
            remove(tmp);
        } else if (ok && rename(tmp, path) != 0) {
            fprintf(stderr, "tire-train: cannot move '%s' into place: %s\n", tmp, strerror(errno));
            ok = false;
        }
    }
    return ok;
}

/* Before the search (which can take long): every temporary of --emit DIR can
 * be created and every target can be replaced. A temporary made here is
 * removed again; one left over from an earlier run is opened, not changed. */
static bool emit_writable(const char *dir)
{
    for (size_t i = 0; i < sizeof emitted / sizeof emitted[0]; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, emitted[i]);
        if (!cli_replaceable("tire-train", path, "--emit checked before the search")) {
            return false;
        }
    }
    return true;
}

/* ---------------------------------------------------------- main --- */

int main(int argc, char **argv)
{
    train_options_t opt;
    parse(argc, argv, &opt);
    if (opt.emit != NULL && !emit_writable(opt.emit)) {
        return 1;
    }
    char err[512];
    dataset_t ds = {0, NULL, 0};
    dataset_t test = {0, NULL, 0};
    size_t *perm = NULL;
    double *x = NULL;
    double *y = NULL;
    double *centers = NULL;
    double *coef = NULL;
    tables_t tb;
    memset(&tb, 0, sizeof tb);
    int rc = 1;
    if (!dataset_load(opt.data, &ds, err, sizeof err)) {
        fprintf(stderr, "tire-train: %s\n", err);
        goto done;
    }
    if (opt.test != NULL && !dataset_load(opt.test, &test, err, sizeof err)) {
        fprintf(stderr, "tire-train: %s\n", err);
        goto done;
    }
    const size_t folds = (opt.folds == 0) ? ds.n : opt.folds;
    if (ds.n < 2 * folds && opt.folds != 0) {
        fprintf(stderr, "tire-train: %s: %zu rows are too few for %zu folds\n", opt.data, ds.n, folds);
        goto done;
    }
    if (opt.max_sv > ds.n / 2) {
        fprintf(stderr, "tire-train: --max-sv %zu needs at least %zu rows, %s has %zu\n", opt.max_sv, 2 * opt.max_sv,
                opt.data, ds.n);
        goto done;
    }
    scaling_t sc;
    compute_scaling(&ds, &sc);
    /* One seeded shuffle fixes the folds for every candidate. */
    rng_t rng;
    rng_seed(&rng, opt.seed);
    perm = malloc(ds.n * sizeof *perm);
    x = malloc(ds.n * LSSVM_IN * sizeof *x);
    y = malloc(ds.n * LSSVM_OUT * sizeof *y);
    centers = (opt.max_sv > 0) ? malloc(opt.max_sv * LSSVM_IN * sizeof *centers) : NULL;
    if (perm == NULL || x == NULL || y == NULL || (opt.max_sv > 0 && centers == NULL)) {
        fprintf(stderr, "tire-train: out of memory for %zu rows\n", ds.n);
        goto done;
    }
    for (size_t i = 0; i < ds.n; i++) {
        perm[i] = i;
    }
    for (size_t i = ds.n - 1; i > 0; i--) {
        const size_t j = (size_t)rng_below(&rng, i + 1);
        const size_t t = perm[i];
        perm[i] = perm[j];
        perm[j] = t;
    }
    scale_rows(&ds, &sc, perm, x, y);
    fitness_ctx_t ctx = {{ds.n, x, y}, NULL, 0, {folds, opt.naive}};
    if (opt.max_sv > 0) {
        lssvm_kmeans(&ctx.data, opt.max_sv, &rng, centers);
        ctx.centers = centers;
        ctx.m = opt.max_sv;
    }
    struct timespec t0; /* the search alone: no loading, scaling or prototypes */
    clock_gettime(CLOCK_MONOTONIC, &t0);
    const char *kind = (opt.kind == SWARM_HPSO) ? "hpso" : (opt.kind == SWARM_PSO) ? "pso" : "grid";
    fprintf(stderr, "tire-train: %zu rows from %s, %s model, %s CV %s, %s, %u threads\n", ds.n, opt.data,
            opt.max_sv ? "fixed-size" : "dense", opt.naive ? "naive" : "exact",
            opt.folds ? "k-fold" : "leave-one-out", opt.fixed ? "fixed hyperparameters" : kind, opt.threads);
    swarm_result_t sr;
    if (opt.fixed) {
        memset(&sr, 0, sizeof sr);
        sr.position[0] = log10(opt.fixed_gamma);
        sr.position[1] = log10(opt.fixed_sigma);
        sr.fitness = fitness(&ctx, sr.position);
        sr.evaluations = 1;
        sr.evaluations_to_best = 1;
    } else {
        const swarm_options_t so = {opt.kind, opt.particles, opt.iterations, opt.budget, opt.target, opt.seed,
                                    opt.threads, {LOG_GAMMA_LO, LOG_SIGMA_LO}, {LOG_GAMMA_HI, LOG_SIGMA_HI},
                                    !opt.quiet, describe};
        swarm_optimize(&so, fitness, &ctx, &sr);
    }
    const double gamma = pow(10.0, sr.position[0]);
    const double sigma = pow(10.0, sr.position[1]);
    const double search_s = seconds_since(&t0);
    if (!isfinite(sr.fitness)) {
        fprintf(stderr, "tire-train: no candidate could be factorised: the data are degenerate\n");
        goto done;
    }
    printf("optimizer        %s\nevaluations      %zu (best after %zu)\niterations       %zu%s\n", opt.fixed ? "none" : kind,
           sr.evaluations, sr.evaluations_to_best, sr.iterations,
           (opt.kind == SWARM_HPSO && !opt.fixed) ? (sr.merged ? ", merged" : ", two groups") : "");
    printf("cv_mse           %.9e (%s, %zu folds)\ngamma            %.9g\nsigma            %.9g (z-units)\n", sr.fitness,
           opt.naive ? "naive" : "exact", folds, gamma, sigma);
    printf("search_seconds   %.4f\n", search_s);
    if (opt.check) {
        const lssvm_cv_t other = {folds, !opt.naive};
        const double alt = lssvm_cv_mse(&ctx.data, ctx.centers, ctx.m, gamma, sigma, &other);
        printf("cv_check         %.9e (%s), relative difference %.3e\n", alt, opt.naive ? "exact" : "naive",
               fabs(alt - sr.fitness) / sr.fitness);
    }
    const size_t m = opt.max_sv ? opt.max_sv : ds.n;
    coef = malloc(m * LSSVM_OUT * sizeof *coef);
    double bias[LSSVM_OUT];
    if (coef == NULL || !lssvm_fit(&ctx.data, ctx.centers, ctx.m, gamma, sigma, coef, bias)) {
        fprintf(stderr, "tire-train: the final fit failed (gamma %g, sigma %g)\n", gamma, sigma);
        goto done;
    }
    const double *sv_z = opt.max_sv ? centers : x;
    const provenance_t prov = {&opt, &ds, gamma, sigma, sr.fitness, folds, sr.evaluations};
    const double far_t = far_threshold(&ctx.data, sv_z, m, opt.max_sv == 0, sigma);
    if (!build_tables(&sc, sv_z, m, coef, bias, sigma, far_t, &tb, err, sizeof err)) {
        fprintf(stderr, "tire-train: cannot build the tables: %s\n", err);
        goto done;
    }
    tire_lssvm_t core_model;
    core_view(&tb, &prov, &core_model);
    if (test.n > 0) {
        linear_model_t lin;
        lin.scaling = &sc;
        accuracy_t a_k[2];
        accuracy_t a_l[2];
        if (!fit_linear(&ctx.data, &lin)) {
            fprintf(stderr, "tire-train: the linear reference fit failed\n");
            goto done;
        }
        envelope_model = &core_model;
        size_t flagged = 0;
        for (size_t i = 0; i < test.n; i++) {
            flagged += row_flagged(&test.rows[i * DATASET_COLUMNS]) ? 1U : 0U;
        }
        for (int inside = 0; inside < 2; inside++) {
            accuracy(&test, predict_core, &core_model, inside != 0, &a_k[inside]);
            accuracy(&test, predict_linear, &lin, inside != 0, &a_l[inside]);
        }
        static const char *const names[] = {"Fx", "Fz", "M"};
        printf("test_rows        %zu from %s; %zu outside the envelope or away from the data\n", test.n, opt.test, flagged);
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            printf("test_%-2s          lssvm nrmse %.4f r2 %.5f | linear nrmse %.4f r2 %.5f\n", names[o], a_k[0].nrmse[o],
                   a_k[0].r2[o], a_l[0].nrmse[o], a_l[0].r2[o]);
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            printf("inside_%-2s        lssvm nrmse %.4f r2 %.5f | linear nrmse %.4f r2 %.5f\n", names[o], a_k[1].nrmse[o],
                   a_k[1].r2[o], a_l[1].nrmse[o], a_l[1].r2[o]);
        }
    }
    printf("fixed_bound      %.4g N, %.4g N, %.4g N m\n", tb.bound[0], tb.bound[1], tb.bound[2]);
    if (opt.emit != NULL) {
        bool ok = emit_model(opt.emit, &tb, &prov) && emit_vectors(opt.emit, &tb, test.n ? &test : &ds, &prov);
        ok = ok && finish_emit(opt.emit, true);
        if (!ok) {
            (void)finish_emit(opt.emit, false);
            goto done;
        }
        printf("emitted          %s/tire_lssvm_model.c, %s/tire_lssvm_vectors.h\n", opt.emit, opt.emit);
    }
    rc = 0;
done:
    free_tables(&tb);
    free(coef);
    free(perm);
    free(x);
    free(y);
    free(centers);
    dataset_free(&ds);
    dataset_free(&test);
    return rc;
}
