/*
 * lssvm.h - multi-output least-squares SVM with an RBF kernel (paper eq.
 * 4-8, DESIGN.md section 4), in double, on scaled (z-score) data.
 *
 * Kernel convention: K(x, x') = exp(-|x - x'|^2 / (2 sigma^2)) with sigma in
 * z-score units of the inputs (LS-SVMlab sig2 = 2 sigma^2; scikit-learn
 * gamma = 1 / (2 sigma^2)).
 *
 * Two model forms:
 *   dense       one support vector per training row (the paper's LSSVM);
 *               H = K + I/gamma, one Cholesky, bias by the eta/nu trick;
 *               exact K-fold CV from H^-1 (An, Liu & Venkatesh 2007).
 *   fixed-size  M prototypes c_j (k-means centres), f = sum beta_j K(x, c_j) + b,
 *               the LSSVM objective restricted to that span and solved in the
 *               primal: (Z^T Z + K_cc / gamma) theta = Z^T Y, Z = [K(X, C), 1];
 *               exact K-fold CV by downdating Z^T Z per fold.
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

/* Mean over folds of the per-fold validation MSE on scaled outputs (paper eq.
 * 9), or INFINITY when a factorisation fails. centers == NULL: dense model. */
double lssvm_cv_mse(const lssvm_data_t *d, const double *centers, size_t m, double gamma, double sigma,
                    const lssvm_cv_t *cv);

/* Fits the model on all rows: coef is n x 3 (dense) or m x 3 (fixed-size),
 * bias 3. Returns false when the factorisation fails. */
bool lssvm_fit(const lssvm_data_t *d, const double *centers, size_t m, double gamma, double sigma,
               double *coef, double bias[LSSVM_OUT]);

/* m prototypes: k-means++ seeding and 25 Lloyd iterations in scaled input space. */
void lssvm_kmeans(const lssvm_data_t *d, size_t m, rng_t *r, double *centers);

#endif
