/* SPDX-License-Identifier: MIT */
#include "swarm.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rng.h"

/* Paper section 3.1 (Table 1 row "HPSO") */
#define W_MAX 0.95
#define W_MIN 0.3
#define C1_START 1.35
#define C2_START 1.45
#define CHI 0.7298       /* Clerc constriction for phi = 4.1 */
#define C_CONSTRICT 2.05 /* c1 = c2 = phi / 2 */
#define STAGNATION 10U   /* iterations without gbest change (paper section 2.4) */
#define CROSS_P 0.5
#define VMAX_FRACTION 0.2 /* velocity clamp, fraction of the box per dimension */
/* Plain PSO: inertia form of the same constriction (w = chi, c = chi * 2.05). */
#define PSO_W 0.7298
#define PSO_C 1.49618
#define MAX_THREADS 64U
/* Coordinate grid: points per line, at these multiples of the half-width. */
#define COORD_POINTS 4U

typedef struct {
    double x[SWARM_DIM_MAX];
    double v[SWARM_DIM_MAX];
    double f;
    double p[SWARM_DIM_MAX]; /* personal best */
    double pf;
    double c1;
    double c2;
} particle_t;

typedef struct {
    swarm_fitness_fn fitness;
    void *context;
    particle_t *ps;
    size_t n;
    size_t stride;
    size_t first;
} batch_t;

static void *batch_worker(void *arg)
{
    batch_t *b = arg;
    for (size_t i = b->first; i < b->n; i += b->stride) {
        b->ps[i].f = b->fitness(b->context, b->ps[i].x);
        if (isnan(b->ps[i].f)) { /* NaN ranks last */
            b->ps[i].f = (double)INFINITY;
        }
    }
    return NULL;
}

typedef struct {
    const swarm_options_t *opt;
    swarm_fitness_fn fitness;
    void *context;
    swarm_result_t *res;
    struct timespec start;
} run_t;

/* Evaluates up to n particles (fewer when the budget ends); returns how many. */
static size_t evaluate(run_t *run, particle_t *ps, size_t n)
{
    const size_t left = run->opt->budget - run->res->evaluations;
    const size_t count = (n < left) ? n : left;
    unsigned threads = run->opt->threads ? run->opt->threads : 1U;
    threads = (threads > MAX_THREADS) ? MAX_THREADS : threads;
    if (threads > count) {
        threads = (unsigned)((count > 0) ? count : 1);
    }
    pthread_t tid[MAX_THREADS];
    bool started[MAX_THREADS] = {false};
    batch_t jobs[MAX_THREADS];
    for (unsigned t = 0; t < threads; t++) {
        jobs[t] = (batch_t){run->fitness, run->context, ps, count, threads, t};
    }
    for (unsigned t = 1; t < threads; t++) {
        started[t] = pthread_create(&tid[t], NULL, batch_worker, &jobs[t]) == 0;
        if (!started[t]) {
            batch_worker(&jobs[t]); /* no thread: do it here, same result */
        }
    }
    batch_worker(&jobs[0]);
    for (unsigned t = 1; t < threads; t++) {
        if (started[t]) {
            pthread_join(tid[t], NULL);
        }
    }
    /* Bookkeeping in index order: identical for every thread count. */
    const size_t dim = run->opt->dim;
    for (size_t i = 0; i < count; i++) {
        if (ps[i].f < ps[i].pf) {
            ps[i].pf = ps[i].f;
            memcpy(ps[i].p, ps[i].x, dim * sizeof ps[i].p[0]);
        }
        run->res->evaluations++;
        if (ps[i].f < run->res->fitness) {
            run->res->fitness = ps[i].f;
            memcpy(run->res->position, ps[i].x, dim * sizeof run->res->position[0]);
            run->res->evaluations_to_best = run->res->evaluations;
        }
        if (run->opt->trace != NULL) {
            run->opt->trace[run->res->evaluations - 1] = run->res->fitness;
        }
    }
    return count;
}

static bool exhausted(const run_t *run)
{
    return (run->res->evaluations >= run->opt->budget) || (run->res->fitness <= run->opt->target);
}

static void progress(const run_t *run, const char *phase)
{
    if (!run->opt->progress) {
        return;
    }
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double elapsed = (double)(now.tv_sec - run->start.tv_sec) + 1e-9 * (double)(now.tv_nsec - run->start.tv_nsec);
    const size_t done = run->res->evaluations;
    const size_t total = (run->opt->progress_total > 0) ? run->opt->progress_total : run->opt->budget;
    const size_t all_done = run->opt->progress_done + done;
    /* the rate of this run for the evaluations still to come in the job */
    const double eta = (done > 0) ? elapsed * (double)(total - all_done) / (double)done : 0.0;
    char where[256] = "";
    if (run->opt->describe != NULL) {
        run->opt->describe(run->context, run->res->position, where, sizeof where);
    }
    fprintf(stderr, "  it %4zu  evals %5zu/%zu  best %.6e  %s  %-9s %6.1f s, ETA %6.1f s\n", run->res->iterations, all_done,
            total, run->res->fitness, where, phase, elapsed, eta);
}

static void init_particle(const swarm_options_t *o, rng_t *r, particle_t *p)
{
    for (size_t d = 0; d < o->dim; d++) {
        const double span = o->hi[d] - o->lo[d];
        p->x[d] = o->lo[d] + (span * rng_uniform(r));
        p->v[d] = VMAX_FRACTION * span * ((2.0 * rng_uniform(r)) - 1.0);
    }
    p->pf = (double)INFINITY;
    p->c1 = C1_START;
    p->c2 = C2_START;
}

/* One velocity and position update; constriction when chi > 0, else inertia w. */
static void move(const swarm_options_t *o, rng_t *r, particle_t *p, const double *g, double w, double c1, double c2,
                 double chi)
{
    for (size_t d = 0; d < o->dim; d++) {
        const double r1 = rng_uniform(r);
        const double r2 = rng_uniform(r);
        const double pull = (c1 * r1 * (p->p[d] - p->x[d])) + (c2 * r2 * (g[d] - p->x[d]));
        double v = (chi > 0.0) ? (chi * (p->v[d] + pull)) : ((w * p->v[d]) + pull);
        const double vmax = VMAX_FRACTION * (o->hi[d] - o->lo[d]);
        v = fmax(-vmax, fmin(vmax, v));
        double x = p->x[d] + v;
        if (x < o->lo[d] || x > o->hi[d]) { /* stop at the wall */
            x = fmax(o->lo[d], fmin(o->hi[d], x));
            v = 0.0;
        }
        p->x[d] = x;
        p->v[d] = v;
    }
}

/* Best personal best of ps[0..n). */
static const particle_t *group_best(const particle_t *ps, size_t n)
{
    const particle_t *best = &ps[0];
    for (size_t i = 1; i < n; i++) {
        if (ps[i].pf < best->pf) {
            best = &ps[i];
        }
    }
    return best;
}

/* Eq. 13-14 per particle from its group's current fitnesses, minimisation:
 * c1 grows with the distance from the mean; c2 = 2 - c1; c1 clamped to [1, 2]
 * (eq. 14 divides by f - min f, zero for the best particle). */
static void adapt_coefficients(particle_t *ps, size_t n)
{
    double mean = 0.0;
    double fmax_ = -(double)INFINITY;
    double fmin_ = (double)INFINITY;
    size_t finite = 0;
    for (size_t i = 0; i < n; i++) {
        if (isfinite(ps[i].f)) {
            mean += ps[i].f;
            fmax_ = fmax(fmax_, ps[i].f);
            fmin_ = fmin(fmin_, ps[i].f);
            finite++;
        }
    }
    if (finite == 0) {
        return;
    }
    mean /= (double)finite;
    for (size_t i = 0; i < n; i++) {
        const double f = ps[i].f;
        double c1 = 2.0;
        if (!isfinite(f)) {
            c1 = 2.0;
        } else if (f >= mean) {
            c1 = 1.0 + ((f - mean) / fmax_);
        } else if (f > fmin_) {
            c1 = 1.0 + ((mean - f) / (f - fmin_));
        }
        c1 = fmax(1.0, fmin(2.0, c1));
        ps[i].c1 = c1;
        ps[i].c2 = 2.0 - c1;
    }
}

/* Iterations to run: t_max, or as many whole swarm moves as the budget pays for. */
static size_t iteration_limit(const swarm_options_t *o, size_t n)
{
    if (o->iterations > 0) {
        return o->iterations;
    }
    const size_t moves = o->budget / n;
    return (moves > 1) ? moves - 1 : 1;
}

static void run_hpso(run_t *run, rng_t *r, particle_t *ps, size_t n)
{
    const swarm_options_t *o = run->opt;
    const size_t t_max = iteration_limit(o, n);
    const size_t n1 = n / 2;
    particle_t *g1 = ps;
    particle_t *g2 = &ps[n1];
    const size_t n2 = n - n1;
    double best1 = (double)INFINITY;
    double best2 = (double)INFINITY;
    double best_all = (double)INFINITY;
    size_t stall1 = 0;
    size_t stall2 = 0;
    size_t stall = 0;
    evaluate(run, ps, n);
    progress(run, "start");
    for (size_t t = 1; t <= t_max && !exhausted(run); t++) {
        run->res->iterations = t;
        if (!run->res->merged) {
            const particle_t *b1 = group_best(g1, n1);
            const particle_t *b2 = group_best(g2, n2);
            stall1 = (b1->pf < best1) ? 0 : stall1 + 1;
            stall2 = (b2->pf < best2) ? 0 : stall2 + 1;
            best1 = fmin(best1, b1->pf);
            best2 = fmin(best2, b2->pf);
            if (stall1 >= STAGNATION && stall2 >= STAGNATION) {
                /* Both premature: cross pairwise with P = 0.5 and merge. */
                for (size_t i = 0; i < n1 && i < n2; i++) {
                    if (rng_uniform(r) < CROSS_P) {
                        const double a = rng_uniform(r);
                        for (size_t d = 0; d < o->dim; d++) {
                            const double x1 = g1[i].x[d];
                            const double x2 = g2[i].x[d];
                            const double v1 = g1[i].v[d];
                            const double v2 = g2[i].v[d];
                            g1[i].x[d] = (a * x1) + ((1.0 - a) * x2);
                            g2[i].x[d] = (a * x2) + ((1.0 - a) * x1);
                            g1[i].v[d] = (a * v1) + ((1.0 - a) * v2);
                            g2[i].v[d] = (a * v2) + ((1.0 - a) * v1);
                        }
                    }
                }
                run->res->merged = true;
                best_all = fmin(best1, best2);
                stall = 0;
            } else {
                /* Eq. 12 as printed: w rises from w_min at t = 0 to w_max at t_max. */
                const double w = W_MAX - ((W_MAX - W_MIN) * ((double)(t_max - t) / (double)t_max));
                adapt_coefficients(g1, n1);
                const particle_t gb1 = *group_best(g1, n1);
                const particle_t gb2 = *group_best(g2, n2);
                for (size_t i = 0; i < n1; i++) {
                    move(o, r, &g1[i], gb1.p, w, g1[i].c1, g1[i].c2, 0.0);
                }
                for (size_t i = 0; i < n2; i++) {
                    move(o, r, &g2[i], gb2.p, 0.0, C_CONSTRICT, C_CONSTRICT, CHI);
                }
            }
        }
        if (run->res->merged) {
            const particle_t *b = group_best(ps, n);
            stall = (b->pf < best_all) ? 0 : stall + 1;
            best_all = fmin(best_all, b->pf);
            if (stall >= STAGNATION) {
                /* Mutation: keep the better half (by personal best), re-seed the rest. */
                for (size_t i = 0; i < n; i++) {
                    for (size_t j = i + 1; j < n; j++) {
                        if (ps[j].pf < ps[i].pf) {
                            const particle_t tmp = ps[i];
                            ps[i] = ps[j];
                            ps[j] = tmp;
                        }
                    }
                }
                for (size_t i = n - (n / 2); i < n; i++) {
                    init_particle(o, r, &ps[i]);
                }
                run->res->reinitialisations++;
                stall = 0;
            } else {
                const particle_t gb = *group_best(ps, n);
                for (size_t i = 0; i < n; i++) {
                    move(o, r, &ps[i], gb.p, 0.0, C_CONSTRICT, C_CONSTRICT, CHI);
                }
            }
        }
        evaluate(run, ps, n);
        progress(run, run->res->merged ? "merged" : "two-group");
    }
}

static void run_pso(run_t *run, rng_t *r, particle_t *ps, size_t n)
{
    const size_t t_max = iteration_limit(run->opt, n);
    evaluate(run, ps, n);
    progress(run, "start");
    for (size_t t = 1; t <= t_max && !exhausted(run); t++) {
        run->res->iterations = t;
        const particle_t gb = *group_best(ps, n);
        for (size_t i = 0; i < n; i++) {
            move(run->opt, r, &ps[i], gb.p, PSO_W, PSO_C, PSO_C, 0.0);
        }
        evaluate(run, ps, n);
        progress(run, "pso");
    }
}

static void run_random(run_t *run, rng_t *r, particle_t *ps, size_t n)
{
    for (size_t t = 0; !exhausted(run); t++) {
        for (size_t i = 0; i < n; i++) {
            init_particle(run->opt, r, &ps[i]);
        }
        evaluate(run, ps, n);
        run->res->iterations = t + 1;
        progress(run, "random");
    }
}

static void run_coord(run_t *run)
{
    static const double offsets[COORD_POINTS] = {-1.0, -0.5, 0.5, 1.0};
    const swarm_options_t *o = run->opt;
    particle_t line[COORD_POINTS];
    particle_t centre;
    memset(&centre, 0, sizeof centre);
    double half[SWARM_DIM_MAX];
    for (size_t d = 0; d < o->dim; d++) {
        centre.x[d] = (o->start != NULL) ? o->start[d] : 0.5 * (o->lo[d] + o->hi[d]);
        half[d] = 0.5 * (o->hi[d] - o->lo[d]);
    }
    centre.pf = (double)INFINITY;
    evaluate(run, &centre, 1);
    bool improved = false;
    for (size_t t = 0; !exhausted(run); t++) {
        const size_t d = t % o->dim;
        for (size_t k = 0; k < COORD_POINTS; k++) {
            line[k] = centre;
            line[k].pf = (double)INFINITY;
            line[k].x[d] = fmax(o->lo[d], fmin(o->hi[d], centre.x[d] + (offsets[k] * half[d])));
        }
        const size_t done = evaluate(run, line, COORD_POINTS);
        for (size_t k = 0; k < done; k++) {
            if (line[k].f < centre.f) {
                centre = line[k];
                improved = true;
            }
        }
        run->res->iterations = t + 1;
        if (d + 1 == o->dim) {
            if (!improved) {
                for (size_t e = 0; e < o->dim; e++) {
                    half[e] *= 0.5;
                }
            }
            improved = false;
            progress(run, "grid");
        }
    }
}

const char *swarm_kind_name(swarm_kind_t kind)
{
    static const char *const names[] = {"hpso", "pso", "random", "grid"};
    return names[kind];
}

bool swarm_kind_parse(const char *name, swarm_kind_t *kind)
{
    for (int k = SWARM_HPSO; k <= SWARM_COORD; k++) {
        if (strcmp(name, swarm_kind_name((swarm_kind_t)k)) == 0) {
            *kind = (swarm_kind_t)k;
            return true;
        }
    }
    return false;
}

void swarm_optimize(const swarm_options_t *opt, swarm_fitness_fn fitness, void *context, swarm_result_t *result)
{
    memset(result, 0, sizeof *result);
    result->fitness = (double)INFINITY;
    run_t run = {opt, fitness, context, result, {0, 0}};
    clock_gettime(CLOCK_MONOTONIC, &run.start);
    if (opt->kind == SWARM_COORD) {
        run_coord(&run);
        return;
    }
    const size_t n = (opt->particles < 2) ? 2 : opt->particles;
    particle_t *ps = calloc(n, sizeof *ps);
    if (ps == NULL) {
        return;
    }
    rng_t r;
    rng_seed(&r, opt->seed);
    for (size_t i = 0; i < n; i++) {
        init_particle(opt, &r, &ps[i]);
    }
    if (opt->start != NULL) {
        memcpy(ps[0].x, opt->start, opt->dim * sizeof ps[0].x[0]);
    }
    if (opt->kind == SWARM_HPSO) {
        run_hpso(&run, &r, ps, n);
    } else if (opt->kind == SWARM_PSO) {
        run_pso(&run, &r, ps, n);
    } else {
        run_random(&run, &r, ps, n);
    }
    free(ps);
}
