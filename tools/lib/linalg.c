/* SPDX-License-Identifier: MIT */
#include "linalg.h"

#include <math.h>
#include <stdlib.h>

/* Panel width and column tile: a 64 x 256 panel tile (128 KiB) stays in L2. */
#define LA_NB 64U
#define LA_TILE 256U

static size_t min_size(size_t a, size_t b)
{
    return (a < b) ? a : b;
}

/* Unblocked Cholesky of the kb x kb diagonal block at (k0, k0). */
static size_t factor_diagonal(double *a, size_t lda, size_t k0, size_t kb)
{
    for (size_t j = k0; j < k0 + kb; j++) {
        double *row_j = &a[j * lda];
        double d = row_j[j];
        for (size_t p = k0; p < j; p++) {
            d -= row_j[p] * row_j[p];
        }
        if (!(d > 0.0)) {
            return j + 1U;
        }
        d = sqrt(d);
        row_j[j] = d;
        for (size_t i = j + 1U; i < k0 + kb; i++) {
            double *row_i = &a[i * lda];
            double s = row_i[j];
            for (size_t p = k0; p < j; p++) {
                s -= row_i[p] * row_j[p];
            }
            row_i[j] = s / d;
        }
    }
    return 0U;
}

size_t la_cholesky(double *a, size_t n, size_t lda)
{
    double *panel_t = malloc(LA_NB * n * sizeof *panel_t);
    if (panel_t == NULL) {
        return n + 1U;
    }
    size_t failed = 0U;
    for (size_t k0 = 0U; (k0 < n) && (failed == 0U); k0 += LA_NB) {
        const size_t kb = min_size(LA_NB, n - k0);
        const size_t k1 = k0 + kb;
        failed = factor_diagonal(a, lda, k0, kb);
        if (failed != 0U) {
            break;
        }
        /* Panel rows below: X L_kk^T = A_ik, row by row. */
        for (size_t i = k1; i < n; i++) {
            double *row_i = &a[i * lda];
            for (size_t j = k0; j < k1; j++) {
                const double *row_j = &a[j * lda];
                double s = row_i[j];
                for (size_t p = k0; p < j; p++) {
                    s -= row_i[p] * row_j[p];
                }
                row_i[j] = s / row_j[j];
            }
        }
        /* Transposed panel: panel_t[p][j] = L[j][k0 + p], unit stride in j. */
        for (size_t p = 0U; p < kb; p++) {
            for (size_t j = k1; j < n; j++) {
                panel_t[(p * n) + j] = a[(j * lda) + k0 + p];
            }
        }
        /* Trailing update A_ij -= sum_p L_ip L_jp, lower triangle, tiled in j. */
        for (size_t j0 = k1; j0 < n; j0 += LA_TILE) {
            const size_t j1 = min_size(j0 + LA_TILE, n);
            for (size_t i = j0; i < n; i++) {
                double *row_i = &a[i * lda];
                const size_t jend = min_size(j1, i + 1U);
                for (size_t p = 0U; p < kb; p++) {
                    const double s = row_i[k0 + p];
                    const double *pt = &panel_t[p * n];
                    for (size_t j = j0; j < jend; j++) {
                        row_i[j] -= s * pt[j];
                    }
                }
            }
        }
    }
    free(panel_t);
    return failed;
}

void la_solve_lower(const double *l, size_t n, size_t lda, double *b, size_t nrhs, size_t ldb)
{
    for (size_t i = 0U; i < n; i++) {
        double *bi = &b[i * ldb];
        const double *li = &l[i * lda];
        for (size_t p = 0U; p < i; p++) {
            const double s = li[p];
            const double *bp = &b[p * ldb];
            for (size_t c = 0U; c < nrhs; c++) {
                bi[c] -= s * bp[c];
            }
        }
        for (size_t c = 0U; c < nrhs; c++) {
            bi[c] /= li[i];
        }
    }
}

void la_solve_lower_t(const double *l, size_t n, size_t lda, double *b, size_t nrhs, size_t ldb)
{
    for (size_t ii = n; ii > 0U; ii--) {
        const size_t i = ii - 1U;
        double *bi = &b[i * ldb];
        const double *li = &l[i * lda];
        for (size_t c = 0U; c < nrhs; c++) {
            bi[c] /= li[i];
        }
        for (size_t p = 0U; p < i; p++) {
            const double s = li[p];
            double *bp = &b[p * ldb];
            for (size_t c = 0U; c < nrhs; c++) {
                bp[c] -= s * bi[c];
            }
        }
    }
}

void la_invert_lower(double *l, size_t n, size_t lda)
{
    double *t = malloc((n + 1U) * sizeof *t);
    if (t == NULL) {
        return;
    }
    /* Row i of X = L^-1: X_ij = -(sum_{p=j}^{i-1} L_ip X_pj) / L_ii, accumulated
     * as axpys over the already inverted rows p < i. */
    for (size_t i = 0U; i < n; i++) {
        double *row_i = &l[i * lda];
        for (size_t j = 0U; j < i; j++) {
            t[j] = 0.0;
        }
        for (size_t p = 0U; p < i; p++) {
            const double s = row_i[p];
            const double *xp = &l[p * lda];
            for (size_t j = 0U; j <= p; j++) {
                t[j] += s * xp[j];
            }
        }
        const double inv = 1.0 / row_i[i];
        for (size_t j = 0U; j < i; j++) {
            row_i[j] = -t[j] * inv;
        }
        row_i[i] = inv;
    }
    free(t);
}

double la_cholesky_flops(size_t n)
{
    const double d = (double)n;
    return (d * d * d) / 3.0;
}
