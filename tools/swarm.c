#include "swarm.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rng.h"

/* Paper section 3.1 and DESIGN.md 4 */
#define W_MAX 0.95
#define W_MIN 0.3
#define C1_START 1.35
#define C2_START 1.45
#define CHI 0.7298       /* Clerc constriction for phi = 4.1 */
#define C_CONSTRICT 2.05 /* c1 = c2 = phi / 2 */
#define STAGNATION 10U   /* iterations without gbest change */
#define CROSS_P 0.5
#define VMAX_FRACTION 0.2 /* velocity clamp, fraction of the box per dimension */
/* Plain PSO: inertia form of the same constriction (w = chi, c = chi * 2.05). */
#define PSO_W 0.7298
#define PSO_C 1.49618

typedef struct {
    double x[SWARM_DIM];
    double v[SWARM_DIM];
    double f;
    double p[SWARM_DIM]; /* personal best */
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
    size_t budget;
    struct timespec start;
} run_t;

/* Evaluates up to n particles (fewer when the budget ends); returns how many. */
static size_t evaluate(run_t *run, particle_t *ps, size_t n)
{
    const size_t left = run->budget - run->res->evaluations;
    const size_t count = (n < left) ? n : left;
    unsigned threads = run->opt->threads ? run->opt->threads : 1U;
    if (threads > count) {
        threads = (unsigned)((count > 0) ? count : 1);
    }
    pthread_t tid[64];
    batch_t jobs[64];
    if (threads > 64U) {
        threads = 64U;
    }
    for (unsigned t = 0; t < threads; t++) {
        jobs[t] = (batch_t){run->fitness, run->context, ps, count, threads, t};
    }
    for (unsigned t = 1; t < threads; t++) {
        if (pthread_create(&tid[t], NULL, batch_worker, &jobs[t]) != 0) {
            batch_worker(&jobs[t]); /* no thread: do it here, same result */
            tid[t] = 0;
        }
    }
    batch_worker(&jobs[0]);
    for (unsigned t = 1; t < threads; t++) {
        if (tid[t] != 0) {
            pthread_join(tid[t], NULL);
        }
    }
    /* Bookkeeping in index order: identical for every thread count. */
    for (size_t i = 0; i < count; i++) {
        run->res->evaluations++;
        if (ps[i].f < ps[i].pf) {
            ps[i].pf = ps[i].f;
            memcpy(ps[i].p, ps[i].x, sizeof ps[i].p);
        }
        if (ps[i].f < run->res->fitness) {
            run->res->fitness = ps[i].f;
            memcpy(run->res->position, ps[i].x, sizeof run->res->position);
            run->res->evaluations_to_best = run->res->evaluations;
        }
    }
    return count;
}

static bool exhausted(const run_t *run)
{
    return (run->res->evaluations >= run->budget) || (run->res->fitness <= run->opt->target);
}

static void progress(const run_t *run, const char *phase)
{
    if (!run->opt->progress) {
        return;
    }
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double elapsed = (double)(now.tv_sec - run->start.tv_sec) + 1e-9 * (double)(now.tv_nsec - run->start.tv_nsec);
    char where[96] = "";
    if (run->opt->describe != NULL) {
        run->opt->describe(run->res->position, where, sizeof where);
    }
    fprintf(stderr, "  it %4zu  evals %5zu  best %.6e  %s  %-9s %7.1f s\n", run->res->iterations, run->res->evaluations,
            run->res->fitness, where, phase, elapsed);
}

static void init_particle(const swarm_options_t *o, rng_t *r, particle_t *p)
{
    for (size_t d = 0; d < SWARM_DIM; d++) {
        const double span = o->hi[d] - o->lo[d];
        p->x[d] = o->lo[d] + (span * rng_uniform(r));
        p->v[d] = VMAX_FRACTION * span * ((2.0 * rng_uniform(r)) - 1.0);
    }
    p->pf = (double)INFINITY;
    p->c1 = C1_START;
    p->c2 = C2_START;
}

/* One velocity and position update; constriction when chi > 0, else inertia w. */
static void move(const swarm_options_t *o, rng_t *r, particle_t *p, const double g[SWARM_DIM], double w, double c1,
                 double c2, double chi)
{
    for (size_t d = 0; d < SWARM_DIM; d++) {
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

static void run_hpso(run_t *run, rng_t *r, particle_t *ps, size_t n)
{
    const swarm_options_t *o = run->opt;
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
    for (size_t t = 1; t <= o->iterations && !exhausted(run); t++) {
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
                        for (size_t d = 0; d < SWARM_DIM; d++) {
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
                const double w = W_MAX - ((W_MAX - W_MIN) * ((double)(o->iterations - t) / (double)o->iterations));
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
    evaluate(run, ps, n);
    for (size_t t = 1; t <= run->opt->iterations && !exhausted(run); t++) {
        run->res->iterations = t;
        const particle_t gb = *group_best(ps, n);
        for (size_t i = 0; i < n; i++) {
            move(run->opt, r, &ps[i], gb.p, PSO_W, PSO_C, PSO_C, 0.0);
        }
        evaluate(run, ps, n);
        progress(run, "pso");
    }
}

static void run_grid(run_t *run)
{
    const swarm_options_t *o = run->opt;
    size_t side = (size_t)floor(sqrt((double)run->budget));
    side = (side < 2) ? 2 : side;
    particle_t *ps = calloc(side, sizeof *ps);
    if (ps == NULL) {
        return;
    }
    /* Row by row (one sigma per row), each row evaluated in parallel. */
    for (size_t row = 0; row < side && !exhausted(run); row++) {
        for (size_t c = 0; c < side; c++) {
            ps[c].x[0] = o->lo[0] + ((o->hi[0] - o->lo[0]) * (double)c / (double)(side - 1));
            ps[c].x[1] = o->lo[1] + ((o->hi[1] - o->lo[1]) * (double)row / (double)(side - 1));
            ps[c].pf = (double)INFINITY;
        }
        evaluate(run, ps, side);
        run->res->iterations = row + 1;
        progress(run, "grid");
    }
    free(ps);
}

void swarm_optimize(const swarm_options_t *opt, swarm_fitness_fn fitness, void *context, swarm_result_t *result)
{
    memset(result, 0, sizeof *result);
    result->fitness = (double)INFINITY;
    run_t run = {opt, fitness, context, result, opt->budget ? opt->budget : opt->particles * (opt->iterations + 1), {0, 0}};
    clock_gettime(CLOCK_MONOTONIC, &run.start);
    if (opt->kind == SWARM_GRID) {
        run_grid(&run);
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
    if (opt->kind == SWARM_HPSO) {
        run_hpso(&run, &r, ps, n);
    } else {
        run_pso(&run, &r, ps, n);
    }
    free(ps);
}
