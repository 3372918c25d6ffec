/* SPDX-License-Identifier: MIT */
/*
 * swarm.h - hyperparameter search over a box, on one evaluation budget: the
 * paper's hybrid particle swarm (section 2.3-2.4), plain PSO, random search
 * and a coordinate grid.
 *
 * HPSO: two sub-swarms; group 1 moves by eq. 11 with the inertia weight of
 * eq. 12 and the per-particle acceleration coefficients of eq. 13-14, group 2
 * by Clerc's constriction (phi = 4.1, chi = 0.7298). When both groups' best
 * has not improved for 10 iterations they are crossed pairwise with
 * probability P = 0.5 and merged; the merged swarm moves by constriction and,
 * on 10 stagnant iterations, keeps its better half and re-initialises the
 * worse half. Stops at the precision target, t_max iterations or the budget.
 * PSO: global-best with inertia 0.7298 and c1 = c2 = 1.496 (the inertia form
 * of the same constriction). Random: uniform points in the box. Coordinate
 * grid: from the box centre, one coordinate at a time, 4 points on a line
 * through the incumbent (at +-1/2 and +-1 of the current half-width), moving
 * to the best; a sweep over all coordinates without improvement halves the
 * half-width.
 *
 * Deterministic for a seed: the fitness of one batch of points is evaluated
 * in parallel, but every random number is drawn serially and the bookkeeping
 * runs in index order, so the result does not depend on the thread count.
 */
#ifndef SWARM_H
#define SWARM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define SWARM_DIM_MAX 16U

typedef enum { SWARM_HPSO, SWARM_PSO, SWARM_RANDOM, SWARM_COORD } swarm_kind_t;

/* Fitness to minimise; must be safe to call from several threads at once. */
typedef double (*swarm_fitness_fn)(void *context, const double *position);
/* Formats a position for progress lines (context: the fitness's). */
typedef void (*swarm_describe_fn)(void *context, const double *position, char *buf, size_t size);

typedef struct {
    swarm_kind_t kind;
    size_t dim;         /* 1 .. SWARM_DIM_MAX */
    size_t particles;   /* swarm size (two groups of half each for HPSO); random: batch size */
    size_t iterations;  /* t_max; 0: as many as the budget allows */
    size_t budget;      /* most fitness evaluations (> 0) */
    double target;      /* precision target: stop when the best fitness <= target */
    uint64_t seed;
    unsigned threads;
    double lo[SWARM_DIM_MAX];
    double hi[SWARM_DIM_MAX];
    const double *start;        /* may be NULL: a point the first particle (or the grid) starts from */
    bool progress;              /* a line per iteration on stderr: done / total, best, ETA */
    size_t progress_done;       /* evaluations before this run, and of the whole job (0: this run's budget), */
    size_t progress_total;      /* so that the lines count through several runs */
    swarm_describe_fn describe; /* may be NULL */
    double *trace;              /* may be NULL: best fitness after each evaluation, budget entries */
} swarm_options_t;

typedef struct {
    double position[SWARM_DIM_MAX];
    double fitness;
    size_t evaluations;
    size_t evaluations_to_best; /* how many evaluations had been made when the best was found */
    size_t iterations;
    bool merged;                /* HPSO reached the merged phase */
    size_t reinitialisations;   /* HPSO merged-swarm mutations */
} swarm_result_t;

/* The kind's command-line name ("hpso", "pso", "random", "grid") and back;
 * swarm_kind_parse returns false for an unknown name. */
const char *swarm_kind_name(swarm_kind_t kind);
bool swarm_kind_parse(const char *name, swarm_kind_t *kind);

void swarm_optimize(const swarm_options_t *opt, swarm_fitness_fn fitness, void *context, swarm_result_t *result);

#endif
