/*
 * swarm.h - hyperparameter search over a box: the paper's hybrid particle
 * swarm (section 2.3-2.4), plain PSO and a grid, all on one evaluation budget.
 *
 * HPSO: two sub-swarms; group 1 moves by eq. 11 with the inertia weight of
 * eq. 12 and the per-particle acceleration coefficients of eq. 13-14, group 2
 * by Clerc's constriction (phi = 4.1, chi = 0.7298). When both groups' best
 * has not improved for 10 iterations they are crossed pairwise with
 * probability P = 0.5 and merged; the merged swarm moves by constriction and,
 * on 10 stagnant iterations, keeps its better half and re-initialises the
 * worse half. Stops at the precision target, t_max iterations or the budget.
 *
 * Deterministic for a seed: the fitness of one iteration's particles is
 * evaluated in parallel, but every random number is drawn serially.
 */
#ifndef SWARM_H
#define SWARM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define SWARM_DIM 2U

typedef enum { SWARM_HPSO, SWARM_PSO, SWARM_GRID } swarm_kind_t;

/* Fitness to minimise; must be safe to call from several threads at once. */
typedef double (*swarm_fitness_fn)(void *context, const double position[SWARM_DIM]);
/* Formats a position for progress lines (the trainer shows gamma and sigma). */
typedef void (*swarm_describe_fn)(const double position[SWARM_DIM], char *buf, size_t size);

typedef struct {
    swarm_kind_t kind;
    size_t particles;   /* swarm size (two groups of half each for HPSO) */
    size_t iterations;  /* t_max */
    size_t budget;      /* most fitness evaluations; 0: particles x (iterations + 1) */
    double target;      /* precision target: stop when the best fitness <= target */
    uint64_t seed;
    unsigned threads;
    double lo[SWARM_DIM];
    double hi[SWARM_DIM];
    bool progress;      /* one line per iteration on stderr */
    swarm_describe_fn describe; /* may be NULL */
} swarm_options_t;

typedef struct {
    double position[SWARM_DIM];
    double fitness;
    size_t evaluations;
    size_t evaluations_to_best; /* how many evaluations had been made when the best was found */
    size_t iterations;
    bool merged;                /* HPSO reached the merged phase */
    size_t reinitialisations;   /* HPSO merged-swarm mutations */
} swarm_result_t;

void swarm_optimize(const swarm_options_t *opt, swarm_fitness_fn fitness, void *context, swarm_result_t *result);

#endif
