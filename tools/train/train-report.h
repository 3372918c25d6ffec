/* SPDX-License-Identifier: MIT */
/*
 * train-report.h - what tire-train reports about a run: the search, the
 * exact-vs-naive CV checks, held-out accuracy through the core's own map
 * (clamp and blend included) against the best affine map, as key/value lines
 * on stdout, as JSON (--json FILE) and as gnuplot figures (--plot DIR).
 */
#ifndef TRAIN_REPORT_H
#define TRAIN_REPORT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "dataset.h"
#include "lssvm.h"
#include "swarm.h"
#include "tire_lssvm.h"
#include "train-emit.h"
#include "train-options.h"

typedef struct {
    double nrmse[LSSVM_OUT]; /* RMSE / standard deviation of the true outputs */
    double r2[LSSVM_OUT];
    size_t rows;
} accuracy_t;

typedef struct {
    /* the search (tire-train.c) */
    double *trace[TRAIN_OPTIMIZERS_MAX]; /* best CV MSE after each evaluation, per optimizer */
    size_t trace_len[TRAIN_OPTIMIZERS_MAX];
    swarm_result_t kind_result[TRAIN_OPTIMIZERS_MAX];
    size_t best_kind;
    double *refine_trace;    /* the refinement's trace (stage 2), NULL without one */
    size_t refine_len;
    swarm_result_t refine_result;
    bool refined;            /* the refinement found a lower CV MSE: its prototypes and optimum are used */
    bool bound_kept;         /* the optimum keeps --bound-limit (when one applies) */
    double passivity;        /* the final map's worst own stiffness or damping below zero on the probe rows,
                                as a fraction of Table 1's (0: none below) */
    size_t probes;           /* 0: not checked */
    swarm_result_t result;
    lssvm_hyper_t hyper;
    size_t folds;
    size_t edges[LSSVM_IN + LSSVM_OUT]; /* on a wall of the box: sigma_i (i < 7), gamma of output i - 7 */
    size_t edge_count;
    double search_seconds;
    double run_seconds;
    double check_exact;
    double check_naive;
    double check_diff;
    double corner_diff;
    double corner_at[TRAIN_DIM];
    /* the model */
    const tables_t *tables;
    const provenance_t *prov;
    const tire_lssvm_t *core;
    const scaling_t *scaling;
    const dataset_t *train;
    const dataset_t *test;   /* NULL without --test */
    const lssvm_data_t *data;
    /* report_evaluate */
    size_t test_flagged;     /* test rows the core flags (outside the box or in the blend) */
    accuracy_t lssvm_all;
    accuracy_t lssvm_inside;
    accuracy_t linear_all;
    accuracy_t linear_inside;
    double *pred;            /* the core's prediction for each row of the plotted set */
} report_t;

/* The figures of --plot DIR, by index; NULL past the last. */
const char *report_figure(size_t i);
/* --json FILE and --plot DIR can be written (gnuplot found), checked before
 * the data are read; false with a message otherwise. */
bool report_outputs_writable(const train_options_t *opt);
/* Accuracy on the test rows (when there are any), and the predictions the
 * figures show. False (with a message) when out of memory or the affine
 * reference cannot be fitted. */
bool report_evaluate(report_t *rep);
void report_print(const train_options_t *opt, const report_t *rep, FILE *out);
/* The JSON report and the figures into the run's set of outputs
 * (train_outputs_finish puts them in place). */
bool report_json(train_outputs_t *set, const train_options_t *opt, const report_t *rep);
bool report_plot(train_outputs_t *set, const train_options_t *opt, const report_t *rep);
void report_free(report_t *rep);

#endif
