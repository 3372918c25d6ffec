/* SPDX-License-Identifier: MIT */
/*
 * train-emit.h - the tables tire-train emits for core/tire_lssvm.h (float
 * and fixed point, with the stated fixed-point bound), the core's view of
 * them, and the files: tire_lssvm_model.c and tire_lssvm_vectors.h, written
 * as temporaries and renamed into place only when everything succeeded.
 */
#ifndef TRAIN_EMIT_H
#define TRAIN_EMIT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "dataset.h"
#include "lssvm.h"
#include "outfile.h"
#include "tire_lssvm.h"
#include "train-options.h"

#define TRAINER_VERSION "tire-train 2.0"

/* The z-score scaling of the ten columns, their ranges, and the inputs'
 * warp: input i enters the model as a_i asinh(z_i / a_i) when warp[i] = a_i
 * > 0 (z-score units), as z_i when 0 (docs/training.md "Input warp"). */
typedef struct {
    double mean[DATASET_COLUMNS];
    double sd[DATASET_COLUMNS];
    double lo[DATASET_COLUMNS];
    double hi[DATASET_COLUMNS];
    double warp[LSSVM_IN];
} scaling_t;

/* Input c of a row as the model sees it: z-scored, then warped. */
double train_scaled_input(const scaling_t *s, size_t c, double x);

typedef struct {
    /* float tables, physical/kernel units */
    size_t m;
    double *sv_u;    /* m x 7 */
    double *alpha;   /* m x 3 */
    double bias[LSSVM_OUT];
    double offset[LSSVM_IN];
    double gain[LSSVM_IN];
    double warp[LSSVM_IN];  /* per input unit; 0: no warp */
    double sigma[LSSVM_IN]; /* the length scales they came from */
    double kernel_eps;      /* train_kernel_eps */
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
    int32_t warp_q[LSSVM_IN];
    int warp_shift[LSSVM_IN]; /* 0: no warp */
    int32_t lo_q[LSSVM_IN];
    int32_t hi_q[LSSVM_IN];
    int32_t jac_mul[LSSVM_OUT][LSSVM_IN];
    int jac_shift[LSSVM_OUT][LSSVM_IN];
    double fallback[LSSVM_OUT][2];
    double lin[LSSVM_OUT][LSSVM_IN];        /* linear term, output units per kernel unit */
    int32_t lin_q[LSSVM_OUT][LSSVM_IN];     /* 2^-lin_frac units */
    int lin_frac[LSSVM_OUT];
    int32_t lin_jac_q[LSSVM_OUT][LSSVM_IN]; /* its Jacobian in Q20.11 */
    int32_t fallback_mul[LSSVM_OUT][2];
    int fallback_shift[LSSVM_OUT][2];
    int32_t fallback_jac_q[LSSVM_OUT][2];
    double far_t;
    unsigned long long far_t_q;
    double bound[LSSVM_OUT];
    bool fixed_ok;          /* false: no Q representation (fixed_error says why); the float tables stand */
    char fixed_error[256];
} tables_t;

typedef struct {
    const train_options_t *opt;
    const dataset_t *ds;
    lssvm_hyper_t hyper;
    double cv_mse;
    size_t folds;
    size_t evaluations;
    double alpha_ratio[LSSVM_OUT]; /* max |alpha| / max |y| per output */
} provenance_t;

/* far_t of core/tire_lssvm.h for these support vectors (z-space) and scales. */
double train_far_threshold(const lssvm_data_t *d, const double *sv_z, size_t m, bool dense,
                           const double sigma[LSSVM_IN]);
/* The tables for support vectors sv_z (z-space) with weights coef (z-scored
 * outputs, m x 3) and the linear weights lin (per z-scored input, 7 x 3; NULL:
 * none); false with a reason in err when out of memory. When a value has
 * no Q representation the float tables still stand and fixed_ok is false. */
bool train_build_tables(const scaling_t *s, const double *sv_z, size_t m, const double *coef, const double *lin,
                        const double bias[LSSVM_OUT], const double sigma[LSSVM_IN], double far_t, tables_t *t,
                        char *err, size_t err_size);
void train_free_tables(tables_t *t);
/* The fixed-point format of an output's weights when they reach |alpha| amax:
 * the fractional bits (alpha_frac, below -16 means no representation). */
int train_alpha_frac(double amax);
/* The stated bound of |fixed - double| of an output (its units) for m
 * support vectors whose weights sum to asum in magnitude, the largest amax,
 * with a kernel error of kernel_eps per unit weight, without the linear
 * term's share (train_linear_bound). */
double train_fixed_bound(double asum, double amax, size_t m, double kernel_eps);
/* Input i's map for these length scales: u = gain d, or gain asinh(warp d)
 * (warp > 0), d the input less its mean. */
void train_input_map(const scaling_t *s, const double sigma[LSSVM_IN], size_t i, double *gain, double *warp);
/* The integer path's kernel error per unit weight for these length scales:
 * the table's, and that of its inputs in kernel units (docs/training.md). */
double train_kernel_eps(const scaling_t *s, const double sigma[LSSVM_IN]);
/* The linear term's share of an output's stated bound for its weights lin_u
 * (output units per kernel unit), and its fixed-point format *lin_frac. */
double train_linear_bound(const scaling_t *s, const double sigma[LSSVM_IN], const double lin_u[LSSVM_IN], int *lin_frac);
/* A core model over the tables (the trainer links the double core). */
void train_core_view(const tables_t *t, const provenance_t *p, tire_lssvm_t *c);
/* The geometric mean of v[0..n): tire_lssvm_t's gamma and sigma, one number
 * for the per-output penalties and the per-input length scales. */
double train_geo_mean(const double *v, size_t n);

/* Every file one run writes (--json, --plot's figures, --emit's pair), in
 * the order they are renamed into place: the model last. */
#define TRAIN_OUTPUTS_MAX 8U
typedef struct {
    outfile_t file[TRAIN_OUTPUTS_MAX];
    size_t count;
} train_outputs_t;

/* One more output of the set, opened as PATH.tmp; NULL after a message. */
FILE *train_output(train_outputs_t *set, const char *path);
/* Syncs every file of the set, then renames each into place (commit and all
 * synced), or removes every temporary; true when all are in place. */
bool train_outputs_finish(train_outputs_t *set, bool commit);

/* The emitted file i of --emit DIR into out, in the order they are renamed:
 * 0 the vectors, 1 a named map's header, 2 the model (the map last). false
 * for an index the map has not (the default map has no header; past 2). */
bool train_emitted(size_t i, const char *name, char *out, size_t size);
/* Writes DIR/tire_lssvm_vectors.h (test vectors drawn from vectors_from)
 * and DIR/tire_lssvm_model.c into the set. */
bool train_emit_write(train_outputs_t *set, const char *dir, const tables_t *t, const dataset_t *vectors_from,
                      const provenance_t *p);
/* Whether every file of --emit DIR can be written (checked before the search). */
bool train_emit_writable(const char *dir, const char *name);

#endif
