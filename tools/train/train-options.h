/* SPDX-License-Identifier: MIT */
/*
 * train-options.h - tire-train's command line: the options, their defaults
 * and the search box. Usage errors print "tire-train: what (try --help)" and
 * exit with status 2.
 */
#ifndef TRAIN_OPTIONS_H
#define TRAIN_OPTIONS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "lssvm.h"
#include "swarm.h"

#define TRAIN_EXIT_USAGE 2
/* Search dimensions: log10 sigma_i of the 7 inputs, then log10 gamma. */
#define TRAIN_DIM (LSSVM_IN + 1U)
#define TRAIN_DIM_GAMMA LSSVM_IN
#define TRAIN_OPTIMIZERS_MAX 4U

typedef enum { TRAIN_PROTOTYPES_OLS, TRAIN_PROTOTYPES_KMEANS } train_prototypes_t;

typedef struct {
    const char *data;
    const char *test;
    size_t max_sv;
    size_t folds; /* 0: LOO */
    bool naive;
    bool check;
    bool check_corners;
    swarm_kind_t kinds[TRAIN_OPTIMIZERS_MAX]; /* compared in this order; the best one's optimum is used */
    size_t kind_count;
    size_t particles;
    size_t iterations; /* 0: as many as the budget allows */
    size_t budget;
    size_t refine;     /* fixed-size: evaluations after the prototypes are placed in the optimum's scaled space */
    train_prototypes_t prototypes; /* how they are placed there */
    double target;
    bool fixed;
    lssvm_hyper_t fixed_hyper;
    double nu;
    bool linear;                     /* fixed-size: with a linear term (lssvm.h) */
    bool warp;                       /* fixed-size: heavy-tailed inputs warped (train-emit.h) */
    double output_weight[LSSVM_OUT]; /* of each output's MSE in the fitness, summing to 3 */
    double bound_limit[LSSVM_OUT];   /* fixed-size: most stated fixed-point bound per output; 0: none */
    double lo[TRAIN_DIM]; /* search box, log10 */
    double hi[TRAIN_DIM];
    uint64_t seed;
    unsigned threads;
    const char *emit;
    const char *name;     /* --name: the map is tire_lssvm_NAME in tire_lssvm_NAME.c; NULL: tire_lssvm_default */
    const char *tire;     /* --tire: the tyre file the data were recorded on, named in the provenance */
    char tire_name[64];   /* its name */
    const char *json;
    const char *plot;
    bool quiet;
    char command[1024]; /* the settings that shape the model, for the provenance */
} train_options_t;

void train_parse(int argc, char **argv, train_options_t *o);

#endif
