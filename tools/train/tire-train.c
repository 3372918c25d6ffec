/* SPDX-License-Identifier: MIT */
/*
 * tire-train - offline HPSO-LSSVM trainer for the spring-damper map.
 *
 * Reads the training CSV (tire-datagen or a user's rig data), scales it,
 * searches one length scale per input and gamma by K-fold cross-validation
 * with the paper's hybrid particle swarm (or plain PSO, random search or a
 * coordinate grid, on the same evaluation budget), fits the final model,
 * reports held-out accuracy through the core's own map against the best
 * linear map, and emits the C tables for core/ into gen/. Nothing is written
 * unless the whole run succeeds (temporary files + rename).
 * docs/training.md describes the method and the measurements behind the defaults.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "dataset.h"
#include "lssvm.h"
#include "rng.h"
#include "swarm.h"
#include "tire.h"
#include "tire_lssvm.h"
#include "train-emit.h"
#include "train-options.h"
#include "train-report.h"

/* An optimum closer than this fraction of its log range to a wall of the box
 * is reported as on the edge. */
#define EDGE_FRACTION 0.02

typedef struct {
    lssvm_data_t data; /* outputs scaled by the square roots of the output weights */
    const double *centers;
    size_t m;
    lssvm_cv_t cv;
    double nu;
    bool linear;                /* fixed-size: with the linear term */
    bool tune;                  /* fixed-size, exact K-fold: gamma tuned per output inside the fitness */
    size_t dim;                 /* search dimensions: the 7 log10 sigma, and log10 gamma unless tuned */
    double log_gamma_lo;        /* the gamma box */
    double log_gamma_hi;
    bool limited;               /* fixed-size with a bound limit */
    const size_t *probe;        /* rows where the passivity is checked (NULL: not checked) */
    size_t probes;
    double in_sd[LSSVM_IN];     /* input units per unit of the fitness data's input (at z = 0) */
    double warp[LSSVM_IN];      /* the inputs' warp scales (scaling_t) */
    const scaling_t *scaling;   /* the data's, for the stated bound */
    double limit[LSSVM_OUT];    /* the stated fixed-point bound allowed per output, output units; 0: none */
    double out_scale[LSSVM_OUT]; /* output units per unit of the fitness data's output */
} fitness_ctx_t;

/* Candidates whose tables would break the bound limit rank behind every one
 * that keeps it, by how far they break it (Deb's feasibility rule as one
 * number: a CV MSE on z-scored outputs is far below this). */
#define INFEASIBLE_BASE 1e3
/* Passivity: on the probe rows (the training rows beyond PROBE_Z standard
 * deviations in a link coordinate, where the data thin out), each output's
 * slope in its own displacement and rate may fall below zero by at most this
 * fraction of the Table 1 stiffness and damping. A map with negative damping
 * there (17 training rows down to -0.67 of c_z) fed a limit cycle of the ring
 * after a 4 kN load jump in 5 of the 30 cases of the core's test. Measured on
 * gen/'s data: a limit of 0.05 costs 80 % of CV MSE, 0.5 costs 4 %, and
 * both models settle in all 30 cases. */
#define PASSIVE_TOL 0.5
#define PROBE_Z 2.0

/* Inputs whose training rows reach beyond WARP_TAIL standard deviations are
 * heavy-tailed (the link rates: transients spread them over +-15 z while
 * most rows sit within 1) and enter the kernel warped, a asinh(z / a) with
 * a = WARP_SCALE: linear within +-a, logarithmic beyond, so that one length
 * scale can resolve the damping's saturation near zero rate and still reach
 * the transients. Measured on three fresh generator seeds, held-out F_Az
 * NRMSE 2.3-5.7 % without, 1.3-2.1 % with (docs/training.md, the model). */
#define WARP_TAIL 6.0
#define WARP_SCALE 1.0

static void compute_scaling(const dataset_t *ds, bool warp, scaling_t *s)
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
    for (size_t c = 0; c < LSSVM_IN; c++) {
        const double tail = fmax(s->hi[c] - s->mean[c], s->mean[c] - s->lo[c]) / s->sd[c];
        s->warp[c] = (warp && tail > WARP_TAIL) ? WARP_SCALE : 0.0;
    }
}

/* Scaled inputs and outputs in the shuffled order `perm`. */
static void scale_rows(const dataset_t *ds, const scaling_t *s, const size_t *perm, double *x, double *y)
{
    for (size_t i = 0; i < ds->n; i++) {
        const double *row = &ds->rows[perm[i] * DATASET_COLUMNS];
        for (size_t c = 0; c < LSSVM_IN; c++) {
            x[(i * LSSVM_IN) + c] = train_scaled_input(s, c, row[c]);
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            y[(i * LSSVM_OUT) + o] = (row[LSSVM_IN + o] - s->mean[LSSVM_IN + o]) / s->sd[LSSVM_IN + o];
        }
    }
}

/* The hyperparameters at a search position; gamma from the position unless
 * it is tuned (then left to lssvm_cv_tune). */
static void hyper_of(const fitness_ctx_t *c, const double *pos, lssvm_hyper_t *h)
{
    for (size_t i = 0; i < LSSVM_IN; i++) {
        h->sigma[i] = pow(10.0, pos[i]);
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        h->gamma[o] = (c->dim > TRAIN_DIM_GAMMA) ? pow(10.0, pos[TRAIN_DIM_GAMMA]) : 1.0;
    }
    h->nu = c->nu;
    h->linear = c->linear;
}

static void position_of(const lssvm_hyper_t *h, double *pos)
{
    for (size_t i = 0; i < LSSVM_IN; i++) {
        pos[i] = log10(h->sigma[i]);
    }
    pos[TRAIN_DIM_GAMMA] = log10(h->gamma[0]);
}

/* The ratio of an output's stated fixed-point bound to its limit for the
 * weight magnitudes of the fitness data (<= 1: kept; 0 without a limit). */
static double bound_violation(void *context, const lssvm_hyper_t *h, size_t o, const lssvm_weights_t *w)
{
    const fitness_ctx_t *c = context;
    if (!(c->limit[o] > 0.0 && c->out_scale[o] > 0.0)) {
        return 0.0;
    }
    double lin_u[LSSVM_IN]; /* output units per kernel unit, as the tables will hold them */
    for (size_t i = 0; i < LSSVM_IN; i++) {
        lin_u[i] = c->out_scale[o] * w->lin[o][i] * h->sigma[i] * sqrt(2.0);
    }
    int lin_frac = 0;
    const double bound = train_fixed_bound(c->out_scale[o] * w->l1[o], c->out_scale[o] * w->max[o], c->m,
                                           train_kernel_eps(c->scaling, h->sigma)) +
                         train_linear_bound(c->scaling, h->sigma, lin_u, &lin_frac);
    return bound / c->limit[o];
}

/* How far the fitted map's own stiffness and damping fall below zero on the
 * probe rows, as a fraction of Table 1's (0: nowhere). */
static double passivity_deficit(const fitness_ctx_t *c, const lssvm_hyper_t *h, const double *beta)
{
    double worst = 0.0;
    for (size_t k = 0; k < c->probes; k++) {
        double g[LSSVM_OUT][LSSVM_IN];
        const double *x = &c->data.x[c->probe[k] * LSSVM_IN];
        lssvm_gradient(c->centers, c->m, h->sigma, beta, x, g);
        double dw[LSSVM_IN]; /* d(warped z) / dz = 1 / cosh(z_w / a) */
        for (size_t i = 0; i < LSSVM_IN; i++) {
            dw[i] = (c->warp[i] > 0.0) ? (1.0 / cosh(x[i] / c->warp[i])) : 1.0;
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            const double stiffness = c->out_scale[o] * g[o][o] * dw[o] / c->in_sd[o];
            const double damping = c->out_scale[o] * g[o][3 + o] * dw[3 + o] / c->in_sd[3 + o];
            worst = fmax(worst, -stiffness / (double)tire_link_table1.stiffness[o]);
            worst = fmax(worst, -damping / (double)tire_link_table1.damping[o]);
        }
    }
    return worst;
}

/* The CV MSE at a position (gamma tuned per output when it is), and the
 * worst violation of the bound limit and the passivity; h receives the
 * hyperparameters used. */
static double evaluate(fitness_ctx_t *c, const double *pos, lssvm_hyper_t *h, double *violation)
{
    hyper_of(c, pos, h);
    if (c->tune) {
        double *beta = (c->probe != NULL) ? malloc(LSSVM_COEF_ROWS(c->m) * LSSVM_OUT * sizeof *beta) : NULL;
        const double mse = lssvm_cv_tune(&c->data, c->centers, c->m, h, &c->cv, c->log_gamma_lo, c->log_gamma_hi,
                                         c->limited ? bound_violation : NULL, c, violation, beta);
        if (beta != NULL && isfinite(mse)) {
            *violation = fmax(*violation, passivity_deficit(c, h, beta) / PASSIVE_TOL);
        }
        free(beta);
        return mse;
    }
    lssvm_weights_t w;
    const double mse = lssvm_cv_mse(&c->data, c->centers, c->m, h, &c->cv, c->limited ? &w : NULL);
    *violation = 0.0;
    for (size_t o = 0; c->limited && o < LSSVM_OUT; o++) {
        *violation = fmax(*violation, bound_violation(c, h, o, &w));
    }
    return mse;
}

static double fitness(void *context, const double *pos)
{
    fitness_ctx_t *c = context;
    lssvm_hyper_t h;
    double violation = 0.0;
    const double mse = evaluate(c, pos, &h, &violation);
    if (!isfinite(mse)) {
        return mse;
    }
    return (violation <= 1.0) ? mse : (INFEASIBLE_BASE * violation);
}

static void describe(void *context, const double *pos, char *buf, size_t size)
{
    const fitness_ctx_t *c = context;
    int w = (c->dim > TRAIN_DIM_GAMMA) ? snprintf(buf, size, "gamma %.3g  sigma", pow(10.0, pos[TRAIN_DIM_GAMMA]))
                                       : snprintf(buf, size, "sigma");
    size_t len = (w > 0) ? (size_t)w : 0;
    for (size_t i = 0; i < LSSVM_IN && len < size; i++) {
        w = snprintf(buf + len, size - len, " %.3g", pow(10.0, pos[i]));
        len += (w > 0) ? (size_t)w : 0;
    }
}

static double seconds_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (double)(t1.tv_sec - t0->tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0->tv_nsec);
}

/* One optimizer over the box [lo, hi] (from start when not NULL), its trace
 * (best CV MSE after each evaluation) into trace[budget]. */
static void run_optimizer(const train_options_t *opt, swarm_kind_t kind, size_t budget, size_t done, const double *lo,
                          const double *hi, const double *start, fitness_ctx_t *ctx, double *trace, swarm_result_t *r)
{
    swarm_options_t so;
    memset(&so, 0, sizeof so);
    so.kind = kind;
    so.dim = ctx->dim;
    so.particles = opt->particles;
    so.iterations = opt->iterations;
    so.budget = budget;
    so.target = opt->target;
    so.seed = opt->seed;
    so.threads = opt->threads;
    memcpy(so.lo, lo, ctx->dim * sizeof *lo);
    memcpy(so.hi, hi, ctx->dim * sizeof *hi);
    so.start = start;
    so.progress = !opt->quiet;
    so.progress_done = done;
    so.progress_total = (opt->kind_count * opt->budget) + ((ctx->m > 0) ? opt->refine : 0U);
    so.describe = describe;
    so.trace = trace;
    swarm_optimize(&so, fitness, ctx, r);
}

/* Every optimizer of the list on the same budget and seed; the best result
 * in res, each one's trace in the report. */
static bool search(const train_options_t *opt, fitness_ctx_t *ctx, report_t *rep, swarm_result_t *res)
{
    res->fitness = (double)INFINITY;
    for (size_t k = 0; k < opt->kind_count; k++) {
        rep->trace[k] = calloc(opt->budget, sizeof *rep->trace[k]);
        if (rep->trace[k] == NULL) {
            fprintf(stderr, "tire-train: out of memory for the trace of %zu evaluations\n", opt->budget);
            return false;
        }
        if (!opt->quiet) {
            fprintf(stderr, "tire-train: %s, %zu evaluations\n", swarm_kind_name(opt->kinds[k]), opt->budget);
        }
        swarm_result_t r;
        run_optimizer(opt, opt->kinds[k], opt->budget, k * opt->budget, opt->lo, opt->hi, NULL, ctx, rep->trace[k], &r);
        rep->kind_result[k] = r;
        rep->trace_len[k] = r.evaluations;
        if (r.fitness < res->fitness) {
            *res = r;
            rep->best_kind = k;
        }
    }
    return true;
}

/* Half-width, in decades, of the box the refinement searches around the optimum. */
#define REFINE_SPAN 0.5
/* Rows the orthogonal least squares chooses prototypes among: measured on
 * 3000 rows, 1000 candidates took 0.4 s on 2 threads. */
#define OLS_CANDIDATES 1000U

/* Stage 2 of the fixed-size search: k-means again in the scaled space of the
 * optimum (the space the kernel measures distances in), then the best
 * optimizer once more from the optimum, in a box of +-REFINE_SPAN decades
 * around it (inside the search box). The new prototypes and optimum are kept
 * when their CV is lower; centers holds the prototypes in use. */
static bool refine(const train_options_t *opt, fitness_ctx_t *ctx, rng_t *rng, double *centers, report_t *rep,
                   swarm_result_t *res)
{
    const size_t m = ctx->m;
    double *moved = malloc(m * LSSVM_IN * sizeof *moved);
    rep->refine_trace = calloc(opt->refine, sizeof *rep->refine_trace);
    if (moved == NULL || rep->refine_trace == NULL) {
        free(moved);
        fprintf(stderr, "tire-train: out of memory for the refinement\n");
        return false;
    }
    lssvm_hyper_t h;
    hyper_of(ctx, res->position, &h);
    const bool placed = (opt->prototypes == TRAIN_PROTOTYPES_OLS)
                            ? lssvm_ols_prototypes(&ctx->data, h.sigma, ctx->linear, m, OLS_CANDIDATES, opt->threads, rng, moved)
                            : lssvm_kmeans(&ctx->data, h.sigma, m, rng, moved);
    if (!placed) {
        free(moved);
        fprintf(stderr, "tire-train: out of memory for the prototypes\n");
        return false;
    }
    double lo[TRAIN_DIM];
    double hi[TRAIN_DIM];
    for (size_t d = 0; d < ctx->dim; d++) {
        lo[d] = fmax(opt->lo[d], res->position[d] - REFINE_SPAN);
        hi[d] = fmin(opt->hi[d], res->position[d] + REFINE_SPAN);
    }
    if (!opt->quiet) {
        fprintf(stderr, "tire-train: prototypes again (%s) in the optimum's scaled space; %s, %zu evaluations around it\n",
                (opt->prototypes == TRAIN_PROTOTYPES_OLS) ? "orthogonal least squares" : "k-means",
                swarm_kind_name(opt->kinds[rep->best_kind]), opt->refine);
    }
    const double *kept = ctx->centers;
    ctx->centers = moved;
    swarm_result_t r;
    run_optimizer(opt, opt->kinds[rep->best_kind], opt->refine, opt->kind_count * opt->budget, lo, hi, res->position, ctx,
                  rep->refine_trace, &r);
    rep->refine_len = r.evaluations;
    rep->refine_result = r;
    rep->refined = r.fitness < res->fitness;
    if (rep->refined) {
        memcpy(centers, moved, m * LSSVM_IN * sizeof *centers);
        r.evaluations += res->evaluations;
        r.evaluations_to_best += res->evaluations;
        *res = r;
    } else {
        res->evaluations += r.evaluations;
    }
    ctx->centers = kept;
    free(moved);
    return true;
}

/* Warns (stderr, and in the report) for each coordinate of the optimum on a
 * wall of the search box. */
static void check_edges(const train_options_t *opt, const lssvm_hyper_t *h, report_t *rep)
{
    for (size_t d = 0; d < LSSVM_IN + LSSVM_OUT; d++) {
        const bool is_gamma = d >= LSSVM_IN;
        const size_t box = is_gamma ? TRAIN_DIM_GAMMA : d;
        const double v = log10(is_gamma ? h->gamma[d - LSSVM_IN] : h->sigma[d]);
        const double margin = EDGE_FRACTION * (opt->hi[box] - opt->lo[box]);
        const bool low = v <= opt->lo[box] + margin;
        const bool high = v >= opt->hi[box] - margin;
        if (low || high) {
            static const char *const gamma_names[LSSVM_OUT] = {"gamma of Fx_N", "gamma of Fz_N", "gamma of M_Nm"};
            fprintf(stderr, "tire-train: warning: the optimum's %s%s (%.4g) is on the %s edge of the search box;"
                            " widen it with --%s-range\n",
                    is_gamma ? "" : "length scale of ", is_gamma ? gamma_names[d - LSSVM_IN] : dataset_column_names[d],
                    pow(10.0, v), low ? "lower" : "upper", is_gamma ? "gamma" : "sigma");
            rep->edges[rep->edge_count++] = d;
        }
    }
}

/* The relative difference between the exact and the naive CV at one point. */
static double cv_difference(const fitness_ctx_t *ctx, const lssvm_hyper_t *h, double *exact, double *naive)
{
    const lssvm_cv_t e = {ctx->cv.folds, false};
    const lssvm_cv_t n = {ctx->cv.folds, true};
    *exact = lssvm_cv_mse(&ctx->data, ctx->centers, ctx->m, h, &e, NULL);
    *naive = lssvm_cv_mse(&ctx->data, ctx->centers, ctx->m, h, &n, NULL);
    return fabs(*exact - *naive) / *naive;
}

/* The largest exact-vs-naive difference over the 2^8 corners of the box. */
static double corner_check(const train_options_t *opt, const fitness_ctx_t *ctx, double *at)
{
    double worst = 0.0;
    for (unsigned mask = 0; mask < (1U << TRAIN_DIM); mask++) {
        double pos[TRAIN_DIM];
        for (size_t d = 0; d < TRAIN_DIM; d++) {
            pos[d] = ((mask >> d) & 1U) ? opt->hi[d] : opt->lo[d];
        }
        lssvm_hyper_t h;
        for (size_t i = 0; i < LSSVM_IN; i++) {
            h.sigma[i] = pow(10.0, pos[i]);
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            h.gamma[o] = pow(10.0, pos[TRAIN_DIM_GAMMA]);
        }
        h.nu = ctx->nu;
        h.linear = ctx->linear;
        double e = 0.0;
        double n = 0.0;
        const double diff = cv_difference(ctx, &h, &e, &n);
        if (!(diff <= worst)) { /* NaN (a failed factorisation) is the worst */
            worst = diff;
            memcpy(at, pos, sizeof pos);
        }
    }
    return worst;
}

static void shuffle(size_t *perm, size_t n, rng_t *rng)
{
    for (size_t i = 0; i < n; i++) {
        perm[i] = i;
    }
    for (size_t i = n - 1; i > 0; i--) {
        const size_t j = (size_t)rng_below(rng, i + 1);
        const size_t t = perm[i];
        perm[i] = perm[j];
        perm[j] = t;
    }
}

/* Size checks of the data against the folds and the support-vector budget. */
static bool sizes_fit(const train_options_t *opt, const dataset_t *ds, size_t folds)
{
    if (opt->folds != 0 && ds->n < 2 * folds) {
        fprintf(stderr, "tire-train: %s: %zu rows are too few for %zu folds\n", opt->data, ds->n, folds);
        return false;
    }
    if (opt->max_sv > ds->n) {
        fprintf(stderr, "tire-train: --max-sv %zu is above the %zu rows of %s: a support vector needs a row\n",
                opt->max_sv, ds->n, opt->data);
        return false;
    }
    if (opt->max_sv > 0 && opt->folds != 0 && ds->n < opt->max_sv * folds) {
        fprintf(stderr,
                "tire-train: %s: %zu rows are fewer than --max-sv %zu x %zu folds = %zu: each fold must have more"
                " training rows than support vectors\n",
                opt->data, ds->n, opt->max_sv, folds, opt->max_sv * folds);
        return false;
    }
    return true;
}

/* Everything one run holds, from the data to the report; run_free releases it. */
typedef struct {
    dataset_t ds;
    dataset_t test;
    size_t folds; /* the number of folds (the rows, for leave-one-out) */
    scaling_t sc;
    rng_t rng;
    size_t *perm;
    double *x;  /* scaled inputs, shuffled */
    double *y;  /* scaled outputs */
    double *yw; /* the same, weighted for the fitness */
    lssvm_data_t unweighted;
    size_t *probe;
    double *centers;
    fitness_ctx_t ctx;
    swarm_result_t sr;
    lssvm_hyper_t hyper;
    double violation;
    double *coef;
    double bias[LSSVM_OUT];
    tables_t tb;
    provenance_t prov;
    tire_lssvm_t core_model;
    report_t rep;
} run_t;

static void run_free(run_t *r)
{
    report_free(&r->rep);
    train_free_tables(&r->tb);
    free(r->coef);
    free(r->perm);
    free(r->x);
    free(r->y);
    free(r->yw);
    free(r->probe);
    free(r->centers);
    dataset_free(&r->ds);
    dataset_free(&r->test);
}

/* The training (and --test) CSVs, checked against the folds and --max-sv. */
static bool load(const train_options_t *opt, run_t *r)
{
    char err[512];
    if (!dataset_load(opt->data, &r->ds, err, sizeof err) ||
        (opt->test != NULL && !dataset_load_rows(opt->test, &r->test, err, sizeof err))) {
        fprintf(stderr, "tire-train: %s\n", err);
        return false;
    }
    r->folds = (opt->folds == 0) ? r->ds.n : opt->folds;
    return sizes_fit(opt, &r->ds, r->folds);
}

/* The z-scored rows in one seeded shuffle (it fixes the folds for every
 * candidate), and their outputs weighted for the fitness. */
static bool scale_data(const train_options_t *opt, run_t *r)
{
    const size_t n = r->ds.n;
    compute_scaling(&r->ds, opt->max_sv > 0 && opt->warp, &r->sc);
    rng_seed(&r->rng, opt->seed);
    r->perm = malloc(n * sizeof *r->perm);
    r->x = malloc(n * LSSVM_IN * sizeof *r->x);
    r->y = malloc(n * LSSVM_OUT * sizeof *r->y);
    r->yw = malloc(n * LSSVM_OUT * sizeof *r->yw);
    r->centers = (opt->max_sv > 0) ? malloc(opt->max_sv * LSSVM_IN * sizeof *r->centers) : NULL;
    if (r->perm == NULL || r->x == NULL || r->y == NULL || r->yw == NULL || (opt->max_sv > 0 && r->centers == NULL)) {
        fprintf(stderr, "tire-train: out of memory for %zu rows\n", n);
        return false;
    }
    shuffle(r->perm, n, &r->rng);
    scale_rows(&r->ds, &r->sc, r->perm, r->x, r->y);
    /* The fitness weighs the outputs: the ridge fits each output on its own, so
     * output o scaled by sqrt(w_o) scales its validation MSE by w_o. */
    for (size_t i = 0; i < n; i++) {
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            r->yw[(i * LSSVM_OUT) + o] = r->y[(i * LSSVM_OUT) + o] * sqrt(opt->output_weight[o]);
        }
    }
    r->unweighted = (lssvm_data_t){n, r->x, r->y};
    return true;
}

/* The fitness context: CV, gamma tuning, bound limit, passivity probes and
 * the first prototypes (k-means on the z-scores). */
static bool setup_fitness(const train_options_t *opt, run_t *r)
{
    fitness_ctx_t *ctx = &r->ctx;
    const size_t n = r->ds.n;
    ctx->data = (lssvm_data_t){n, r->x, r->yw};
    ctx->cv = (lssvm_cv_t){r->folds, opt->naive};
    ctx->nu = opt->nu;
    ctx->linear = (opt->max_sv > 0) && opt->linear;
    /* gamma per output inside the fitness where its Grams allow (docs/training.md "Search") */
    ctx->tune = (opt->max_sv > 0) && (opt->folds != 0) && !opt->naive;
    ctx->dim = ctx->tune ? LSSVM_IN : TRAIN_DIM;
    ctx->log_gamma_lo = opt->lo[TRAIN_DIM_GAMMA];
    ctx->log_gamma_hi = opt->hi[TRAIN_DIM_GAMMA];
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        ctx->limit[o] = opt->bound_limit[o];
        ctx->limited = ctx->limited || (opt->max_sv > 0 && opt->bound_limit[o] > 0.0);
        ctx->out_scale[o] = (opt->output_weight[o] > 0.0) ? r->sc.sd[LSSVM_IN + o] / sqrt(opt->output_weight[o]) : 0.0;
    }
    for (size_t i = 0; i < LSSVM_IN; i++) {
        ctx->in_sd[i] = r->sc.sd[i];
        ctx->warp[i] = r->sc.warp[i];
    }
    ctx->scaling = &r->sc;
    if (ctx->tune) {
        r->probe = malloc(n * sizeof *r->probe);
        if (r->probe == NULL) {
            fprintf(stderr, "tire-train: out of memory for %zu rows\n", n);
            return false;
        }
        for (size_t i = 0; i < n; i++) {
            bool sparse = false;
            for (size_t k = 0; k < 6; k++) {
                sparse = sparse || (fabs(r->x[(i * LSSVM_IN) + k]) > PROBE_Z);
            }
            if (sparse) {
                r->probe[ctx->probes++] = i;
            }
        }
        ctx->probe = r->probe;
    }
    const double unit[LSSVM_IN] = {1, 1, 1, 1, 1, 1, 1};
    if (opt->max_sv > 0) {
        if (!lssvm_kmeans(&ctx->data, unit, opt->max_sv, &r->rng, r->centers)) {
            fprintf(stderr, "tire-train: out of memory for the prototypes\n");
            return false;
        }
        ctx->centers = r->centers;
        ctx->m = opt->max_sv;
    }
    return true;
}

/* The hyperparameters: --fixed, or the search (and the fixed-size
 * refinement), with their CV MSE and the checks the options ask for. */
static bool optimise(const train_options_t *opt, run_t *r)
{
    fitness_ctx_t *ctx = &r->ctx;
    report_t *rep = &r->rep;
    struct timespec t0; /* the search alone: no loading, scaling or prototypes */
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (!opt->quiet) {
        fprintf(stderr, "tire-train: %zu rows from %s, %s model, %s CV %s, %u threads\n", r->ds.n, opt->data,
                opt->max_sv ? "fixed-size" : "dense", opt->naive ? "naive" : "exact",
                opt->folds ? "k-fold" : "leave-one-out", opt->threads);
    }
    if (opt->fixed) {
        r->hyper = opt->fixed_hyper;
        position_of(&r->hyper, r->sr.position);
        lssvm_weights_t w;
        r->sr.fitness = lssvm_cv_mse(&ctx->data, ctx->centers, ctx->m, &r->hyper, &ctx->cv, ctx->limited ? &w : NULL);
        for (size_t o = 0; ctx->limited && o < LSSVM_OUT; o++) {
            r->violation = fmax(r->violation, bound_violation(ctx, &r->hyper, o, &w));
        }
        r->sr.evaluations = 1;
        r->sr.evaluations_to_best = 1;
    } else {
        if (!search(opt, ctx, rep, &r->sr) ||
            (opt->max_sv > 0 && opt->refine > 0 && !refine(opt, ctx, &r->rng, r->centers, rep, &r->sr))) {
            return false;
        }
        /* the optimum once more: its CV MSE itself (the fitness ranks by the
         * bound limit too) and the gammas tuned there */
        r->sr.fitness = evaluate(ctx, r->sr.position, &r->hyper, &r->violation);
        check_edges(opt, &r->hyper, rep);
    }
    rep->search_seconds = seconds_since(&t0);
    if (!isfinite(r->sr.fitness)) {
        fprintf(stderr, "tire-train: no candidate could be factorised: the data are degenerate\n");
        return false;
    }
    rep->bound_kept = r->violation <= 1.0;
    if (ctx->limited && !rep->bound_kept) {
        fprintf(stderr, "tire-train: warning: %s --bound-limit %g,%g,%g (fixed_bound below)\n",
                opt->fixed ? "these hyperparameters break" : "no candidate kept; the model is the one that breaks least",
                opt->bound_limit[0], opt->bound_limit[1], opt->bound_limit[2]);
    }
    rep->result = r->sr;
    rep->hyper = r->hyper;
    rep->folds = r->folds;
    if (opt->check) {
        rep->check_diff = cv_difference(ctx, &r->hyper, &rep->check_exact, &rep->check_naive);
    }
    if (opt->check_corners) {
        rep->corner_diff = corner_check(opt, ctx, rep->corner_at);
    }
    return true;
}

/* The final fit on the unweighted outputs, and its passivity on the probes. */
static bool fit(const train_options_t *opt, run_t *r)
{
    const size_t rows = opt->max_sv ? LSSVM_COEF_ROWS(opt->max_sv) : r->ds.n;
    r->coef = malloc(rows * LSSVM_OUT * sizeof *r->coef);
    if (r->coef == NULL || !lssvm_fit(&r->unweighted, r->ctx.centers, r->ctx.m, &r->hyper, r->coef, r->bias)) {
        fprintf(stderr, "tire-train: the final fit failed (gamma %g, %g, %g)\n", r->hyper.gamma[0], r->hyper.gamma[1],
                r->hyper.gamma[2]);
        return false;
    }
    if (opt->max_sv > 0 && r->ctx.probe != NULL) {
        fitness_ctx_t plain = r->ctx; /* the fitted weights are of the unweighted outputs */
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            plain.out_scale[o] = r->sc.sd[LSSVM_IN + o];
        }
        r->rep.passivity = passivity_deficit(&plain, &r->hyper, r->coef);
        r->rep.probes = r->ctx.probes;
    }
    return true;
}

/* The core's tables of the fit and their provenance; the fixed-point ones must
 * be possible when they are emitted. */
static bool build_tables(const train_options_t *opt, run_t *r)
{
    const size_t m = opt->max_sv ? opt->max_sv : r->ds.n;
    const double *sv_z = opt->max_sv ? r->centers : r->x;
    char err[512];
    r->prov = (provenance_t){opt, &r->ds, r->hyper, r->sr.fitness, r->folds, r->sr.evaluations, {0, 0, 0}};
    const double far_t = train_far_threshold(&r->ctx.data, sv_z, m, opt->max_sv == 0, r->hyper.sigma);
    const double *lin = opt->max_sv ? &r->coef[m * LSSVM_OUT] : NULL; /* the dense model has no linear term */
    if (!train_build_tables(&r->sc, sv_z, m, r->coef, lin, r->bias, r->hyper.sigma, far_t, &r->tb, err,
                            sizeof err)) {
        fprintf(stderr, "tire-train: cannot build the tables: %s\n", err);
        return false;
    }
    if (!r->tb.fixed_ok) {
        fprintf(stderr, "tire-train: %s: the fixed-point tables are impossible: %s\n", opt->emit ? "error" : "warning",
                r->tb.fixed_error);
        if (opt->emit != NULL) {
            return false;
        }
    }
    /* a map for a controller keeps its integer path within the limit, dense or fixed-size */
    bool over = false;
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        over = over || (opt->bound_limit[o] > 0.0 && r->tb.bound[o] > opt->bound_limit[o]);
    }
    if (over && opt->emit != NULL) {
        fprintf(stderr, "tire-train: error: the fixed-point bound %.4g N, %.4g N, %.4g N m (%zu support vectors) is "
                        "above --bound-limit %g,%g,%g: not emitted (--max-sv 64 is the product's size; "
                        "--bound-limit 0,0,0 emits it anyway)\n",
                r->tb.bound[0], r->tb.bound[1], r->tb.bound[2], m, opt->bound_limit[0], opt->bound_limit[1],
                opt->bound_limit[2]);
        return false;
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        double amax = 0.0;
        for (size_t j = 0; j < m; j++) {
            amax = fmax(amax, fabs(r->tb.alpha[(j * LSSVM_OUT) + o]));
        }
        const double ymax = fmax(fabs(r->sc.lo[LSSVM_IN + o]), fabs(r->sc.hi[LSSVM_IN + o]));
        r->prov.alpha_ratio[o] = amax / ymax;
    }
    train_core_view(&r->tb, &r->prov, &r->core_model);
    return true;
}

/* The report through the core's own map, then every output as a synced
 * temporary first, renamed into place only when all are written (the
 * emitted model last: docs/cli.md "Output files"). */
static bool report_and_emit(const train_options_t *opt, run_t *r, const struct timespec *t_run)
{
    report_t *rep = &r->rep;
    const dataset_t *vectors_from = (r->test.n > 0) ? &r->test : &r->ds;
    rep->tables = &r->tb;
    rep->prov = &r->prov;
    rep->core = &r->core_model;
    rep->scaling = &r->sc;
    rep->train = &r->ds;
    rep->test = (r->test.n > 0) ? &r->test : NULL;
    rep->data = &r->unweighted;
    if (!report_evaluate(rep)) {
        return false;
    }
    rep->run_seconds = seconds_since(t_run);
    report_print(opt, rep, stdout);
    train_outputs_t set;
    set.count = 0;
    bool ok = (opt->json == NULL || report_json(&set, opt, rep)) && (opt->plot == NULL || report_plot(&set, opt, rep));
    ok = ok && (opt->emit == NULL || train_emit_write(&set, opt->emit, &r->tb, vectors_from, &r->prov));
    ok = train_outputs_finish(&set, ok);
    if (ok && opt->emit != NULL) {
        char model[96];
        char vectors[96];
        (void)train_emitted(2, opt->name, model, sizeof model);
        (void)train_emitted(0, opt->name, vectors, sizeof vectors);
        printf("emitted          %s/%s, %s/%s\n", opt->emit, model, opt->emit, vectors);
    }
    return ok;
}

/* Every file the options name for writing: --json, --plot's figures, --emit's pair. */
static size_t output_paths(const train_options_t *opt, char paths[][OUTFILE_PATH_MAX], const char **opts)
{
    size_t n = 0;
    if (opt->json != NULL) {
        opts[n] = "--json";
        snprintf(paths[n++], OUTFILE_PATH_MAX, "%s", opt->json);
    }
    for (size_t i = 0; opt->plot != NULL && report_figure(i) != NULL; i++) {
        opts[n] = "--plot";
        snprintf(paths[n++], OUTFILE_PATH_MAX, "%s/%s", opt->plot, report_figure(i));
    }
    char file[96];
    for (size_t i = 0; opt->emit != NULL && i < 3; i++) {
        if (train_emitted(i, opt->name, file, sizeof file)) {
            opts[n] = "--emit";
            snprintf(paths[n++], OUTFILE_PATH_MAX, "%s/%s", opt->emit, file);
        }
    }
    return n;
}

/* The outputs are distinct files and none is an input: otherwise a usage
 * error, found before anything is created. */
static bool outputs_distinct(const train_options_t *opt)
{
    static char paths[TRAIN_OUTPUTS_MAX][OUTFILE_PATH_MAX];
    const char *opts[TRAIN_OUTPUTS_MAX];
    const size_t n = output_paths(opt, paths, opts);
    for (size_t i = 0; i < n; i++) {
        if (outfile_is_input("tire-train", opts[i], paths[i], "--data", opt->data) ||
            outfile_is_input("tire-train", opts[i], paths[i], "--test", opt->test)) {
            return false;
        }
        if ((opt->emit != NULL && outfile_same(paths[i], opt->emit)) ||
            (opt->plot != NULL && outfile_same(paths[i], opt->plot))) {
            fprintf(stderr, "tire-train: %s '%s' is the folder of another output\n", opts[i], paths[i]);
            return false;
        }
        for (size_t j = i + 1; j < n; j++) {
            if (outfile_same(paths[i], paths[j])) {
                fprintf(stderr, "tire-train: %s and %s name one file, '%s': every output must be its own file\n",
                        opts[i], opts[j], paths[i]);
                return false;
            }
        }
    }
    return true;
}

int main(int argc, char **argv)
{
    struct timespec t_run;
    clock_gettime(CLOCK_MONOTONIC, &t_run);
    train_options_t opt;
    train_parse(argc, argv, &opt);
    if (!outputs_distinct(&opt)) {
        return 2;
    }
    /* the folders made here are removed again unless the run succeeds */
    size_t made_emit = 0;
    size_t made_plot = 0;
    /* every output checked before the data are read and the search starts */
    bool ok = (opt.emit == NULL || outfile_mkdirs("tire-train", "--emit", opt.emit, &made_emit)) &&
              (opt.plot == NULL || outfile_mkdirs("tire-train", "--plot", opt.plot, &made_plot)) &&
              (opt.emit == NULL || train_emit_writable(opt.emit, opt.name)) && report_outputs_writable(&opt);
    run_t run;
    memset(&run, 0, sizeof run);
    ok = ok && load(&opt, &run) && scale_data(&opt, &run) && setup_fitness(&opt, &run) && optimise(&opt, &run) &&
         fit(&opt, &run) && build_tables(&opt, &run) && report_and_emit(&opt, &run, &t_run);
    run_free(&run);
    if (!ok) {
        outfile_rmdirs(opt.plot, made_plot);
        outfile_rmdirs(opt.emit, made_emit);
    }
    return cli_close_stdout("tire-train", ok ? 0 : 1);
}
