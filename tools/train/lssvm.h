/* SPDX-License-Identifier: MIT */
/*
 * lssvm.h - multi-output least-squares SVM with an RBF kernel (paper eq.
 * 4-8), in double, on scaled (z-score) data, with one length scale per input
 * (ARD) shared by the three outputs.
 *
 * Kernel: K(z, z') = exp(-sum_i (z_i - z'_i)^2 / (2 sigma_i^2)), sigma_i in
 * z-score units of input i. With all sigma_i equal this is the paper's kernel
 * (LS-SVMlab sig2 = 2 sigma^2; scikit-learn gamma = 1 / (2 sigma^2)).
 *
 * Two model forms:
 *   dense       one support vector per training row (the paper's LSSVM);
 *               H = K + I/gamma, one Cholesky, bias by the eta/nu trick;
 *               exact K-fold CV from H^-1 (An, Liu & Venkatesh 2007).
 *   fixed-size  M prototypes c_j, f = sum_j beta_j K(x, c_j) + b, the LSSVM
 *               objective restricted to their span with the penalty
 *               beta^T (K_cc + nu I) beta / gamma:
 *                 min |Y - K_xc beta - 1 b^T|^2 + beta^T (K_cc + nu I) beta / gamma.
 *               Solved in the basis the penalty makes orthonormal:
 *               K_cc + nu I = L L^T, features phi(x) = L^-1 k_c(x), w = L^T beta,
 *               so the problem is a plain ridge |Y - Phi w - 1 b^T|^2 + |w|^2 / gamma
 *               on well-scaled features (docs/training.md "Fitting").
 *               With h->linear the features also hold the z-scored inputs
 *               (centred likewise, under the same ridge): f = sum_j beta_j
 *               K(x, c_j) + l^T z + b, a partially linear LS-SVM (Espinoza,
 *               Suykens & De Moor, IEEE Trans. Automatic Control 50, 2005):
 *               the kernels only model what a linear map cannot.
 *               Fixed-size coefficients are (m + LSSVM_IN) x 3: the m
 *               prototype weights, then the linear weights l (zero without
 *               h->linear), per z-scored input.
 *               Exact K-fold CV: per-fold Gram matrices of [Phi 1] once, each
 *               fold's system the sum of the others'; LOO by the hat diagonal.
 * Folds are contiguous row blocks: shuffle the rows once (seeded) beforehand.
 */
#ifndef LSSVM_H
#define LSSVM_H

#include <stdbool.h>
#include <stddef.h>

#include "rng.h"

#define LSSVM_IN 7U
#define LSSVM_OUT 3U

typedef struct {
    size_t n;        /* rows */
    const double *x; /* n x LSSVM_IN, scaled */
    const double *y; /* n x LSSVM_OUT, scaled */
} lssvm_data_t;

/* folds == n means leave-one-out. */
typedef struct {
    size_t folds;
    bool naive;      /* retrain per fold instead of the exact shortcut */
} lssvm_cv_t;

typedef struct {
    double gamma[LSSVM_OUT]; /* penalty on the residuals (the paper's gamma), per output; dense: gamma[0] for all */
    double sigma[LSSVM_IN]; /* length scale per input, z-score units */
    double nu;              /* fixed-size only: the weights' ridge, relative to K_cc's unit diagonal */
    bool linear;            /* fixed-size only: with the linear term l^T z */
} lssvm_hyper_t;

/* Rows of a fixed-size model's coefficients (prototype weights, then linear). */
#define LSSVM_COEF_ROWS(m) ((m) + LSSVM_IN)

/* Per output, the sum and the largest of |beta_j| of the model fitted on all
 * rows (scaled outputs): what its fixed-point tables will have to carry. */
typedef struct {
    double l1[LSSVM_OUT];
    double max[LSSVM_OUT];
    double lin[LSSVM_OUT][LSSVM_IN]; /* the linear weights (zero without them) */
} lssvm_weights_t;

/* Mean over folds of the per-fold validation MSE on scaled outputs (paper eq.
 * 9), or INFINITY when a factorisation fails. centers == NULL: dense model.
 * weights (may be NULL) receives the full fit's weight magnitudes; exact
 * fixed-size K-fold CV only (from the sum of the fold Grams, at the cost of
 * one more small solve), otherwise it is set to INFINITY.
 * Thread-safe; allocates its work space (O(n M) fixed-size, O(n^2) dense). */
double lssvm_cv_mse(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h,
                    const lssvm_cv_t *cv, lssvm_weights_t *weights);

/* How far a fit's weights (of one output) break a limit: <= 1 keeps it. */
typedef double (*lssvm_violation_fn)(void *context, const lssvm_hyper_t *h, size_t output, const lssvm_weights_t *w);

/* Fixed-size only: the kernel of h (sigma, nu) with gamma chosen per output,
 * on the factorised Grams of one basis: a grid of whole decades over
 * [10^log_lo, 10^log_hi], then steps of 1/2 and 1/4 decade around each
 * output's best. Best: among the gammas whose full fit keeps violation <= 1
 * (viol NULL: all), the smallest within 0.1 % of their lowest CV MSE; else
 * the least violation. Sets
 * h->gamma, *violation (the worst over the outputs) and returns the mean CV
 * MSE over the outputs (INFINITY when a factorisation fails). beta
 * (LSSVM_COEF_ROWS(m) x 3, may be NULL) receives the coefficients of the full
 * fit at the chosen gammas. */
double lssvm_cv_tune(const lssvm_data_t *d, const double *centers, size_t m, lssvm_hyper_t *h, const lssvm_cv_t *cv,
                     double log_lo, double log_hi, lssvm_violation_fn viol, void *vctx, double *violation, double *beta);

/* The gradient d f_o / d x_i of the fixed-size model sum_j beta_jo K(x, c_j)
 * + l^T x at x (scaled units; beta LSSVM_COEF_ROWS(m) x 3), for the
 * passivity checks of the search. */
void lssvm_gradient(const double *centers, size_t m, const double sigma[LSSVM_IN], const double *beta,
                    const double x[LSSVM_IN], double grad[LSSVM_OUT][LSSVM_IN]);

/* Fits the model on all rows: coef is n x 3 (dense) or LSSVM_COEF_ROWS(m) x 3
 * (fixed-size), bias 3. Returns false when a factorisation fails. */
bool lssvm_fit(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h, double *coef,
               double bias[LSSVM_OUT]);

/* m prototypes in z-space: k-means++ seeding and Lloyd iterations on the
 * inputs divided by sigma (the space the kernel measures distances in), so
 * that the prototypes spread where the model resolves detail. Deterministic
 * for the generator state. Returns false when out of memory. */
bool lssvm_kmeans(const lssvm_data_t *d, const double sigma[LSSVM_IN], size_t m, rng_t *r, double *centers);

/* m prototypes chosen among `candidates` rows (a seeded random subset) by
 * forward orthogonal least squares (Chen, Cowan & Grant, IEEE Trans. Neural
 * Networks 2, 1991) with the kernel of these length scales: one at a time,
 * the row whose kernel column, orthogonalised against the columns chosen so
 * far, explains most of the remaining variance of the outputs (summed over
 * them), after the bias (and with linear, the linear term in the inputs)
 * took what it explains. Unlike k-means it places prototypes where the outputs need them,
 * the sparse transients included. threads > 1 splits the candidates (same
 * result). Returns false when out of memory. */
bool lssvm_ols_prototypes(const lssvm_data_t *d, const double sigma[LSSVM_IN], bool linear, size_t m,
                          size_t candidates, unsigned threads, rng_t *r, double *centers);

#endif
