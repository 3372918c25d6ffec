/* SPDX-License-Identifier: MIT */
#include "lssvm.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <pthread.h>

#include "linalg.h"

/* Lloyd iterations after the k-means++ seeding: measured on 3000 rows and 64
 * prototypes, the assignment stops changing after 15-25. */
#define KMEANS_ITERATIONS 25

/* w_i = 1 / (2 sigma_i^2): the kernel is exp(-sum_i w_i (a_i - b_i)^2). */
static void kernel_weights(const lssvm_hyper_t *h, double w[LSSVM_IN])
{
    for (size_t i = 0; i < LSSVM_IN; i++) {
        w[i] = 1.0 / (2.0 * h->sigma[i] * h->sigma[i]);
    }
}

/* e^-t in place for t >= 0 (4.7e-16 relative measured against glibc over
 * [0, 700]; t beyond 708 gives e^-708): t = k ln 2 - r, |r| <= ln 2 / 2, a
 * degree-12 Taylor polynomial of e^-r (truncation < 2e-16) and 2^-k from its
 * bits. Written here instead of libm's exp so that the trainer's bytes do not
 * depend on which exp the C library picks for the processor (glibc has an
 * FMA variant), and as a loop the compiler vectorises. */
static void exp_neg(double *t, size_t n)
{
    const double ln2_hi = 0.693147180369123816490;  /* 0x3FE62E42FEE00000 */
    const double ln2_lo = 1.90821492927058770002e-10; /* ln 2 - ln2_hi */
    for (size_t j = 0; j < n; j++) {
        const double x = (t[j] < 708.0) ? t[j] : 708.0; /* e^-708 = 3e-308: no kernel weight matters there */
        const int32_t k = (int32_t)((x * 1.4426950408889634) + 0.5);
        const double kd = (double)k;
        const double r = (x - (kd * ln2_hi)) - (kd * ln2_lo); /* e^-t = 2^-k e^-r */
        double e = 1.0 / 479001600.0;
        e = (e * r) - (1.0 / 39916800.0);
        e = (e * r) + (1.0 / 3628800.0);
        e = (e * r) - (1.0 / 362880.0);
        e = (e * r) + (1.0 / 40320.0);
        e = (e * r) - (1.0 / 5040.0);
        e = (e * r) + (1.0 / 720.0);
        e = (e * r) - (1.0 / 120.0);
        e = (e * r) + (1.0 / 24.0);
        e = (e * r) - (1.0 / 6.0);
        e = (e * r) + 0.5;
        e = (e * r) - 1.0;
        e = (e * r) + 1.0;
        const uint64_t bits = (uint64_t)(int64_t)(1023 - k) << 52;
        double scale;
        memcpy(&scale, &bits, sizeof scale);
        t[j] = e * scale;
    }
}

static double kernel(const double *a, const double *b, const double w[LSSVM_IN])
{
    double t = 0.0;
    for (size_t i = 0; i < LSSVM_IN; i++) {
        const double d = a[i] - b[i];
        t += w[i] * d * d;
    }
    exp_neg(&t, 1);
    return t;
}

/* k_j = K(x, c_j) for the m prototypes, ct the prototypes by input (ct[i][j]). */
static void kernel_row(const double *x, const double *ct, size_t m, const double w[LSSVM_IN], double *k)
{
    for (size_t j = 0; j < m; j++) {
        k[j] = 0.0;
    }
    for (size_t i = 0; i < LSSVM_IN; i++) {
        const double xi = x[i];
        const double wi = w[i];
        const double *cti = &ct[i * m];
        for (size_t j = 0; j < m; j++) {
            const double d = xi - cti[j];
            k[j] += wi * d * d;
        }
    }
    exp_neg(k, m);
}

static size_t fold_start(size_t n, size_t folds, size_t f)
{
    return (f * n) / folds;
}

/* ------------------------------------------------------------ dense --- */

/* Lower triangle of H = K + I/gamma over rows idx[0..k) (idx NULL: 0..k). */
static void dense_h(const lssvm_data_t *d, const size_t *idx, size_t k, double gamma, const double w[LSSVM_IN],
                    double *h)
{
    for (size_t i = 0; i < k; i++) {
        const double *xi = &d->x[(idx ? idx[i] : i) * LSSVM_IN];
        for (size_t j = 0; j < i; j++) {
            h[(i * k) + j] = kernel(xi, &d->x[(idx ? idx[j] : j) * LSSVM_IN], w);
        }
        h[(i * k) + i] = 1.0 + (1.0 / gamma);
    }
}

/* Factorises H and solves for alpha (k x 3), b and eta; h keeps L. */
static bool dense_solve(const lssvm_data_t *d, const size_t *idx, size_t k, double *h, double *alpha,
                        double bias[LSSVM_OUT], double *eta, double *eta_sum)
{
    if (la_cholesky(h, k, k) != 0) {
        return false;
    }
    /* rhs columns: 1, y0, y1, y2 */
    double *rhs = malloc(k * 4 * sizeof *rhs);
    if (rhs == NULL) {
        return false;
    }
    for (size_t i = 0; i < k; i++) {
        rhs[i * 4] = 1.0;
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            rhs[(i * 4) + 1 + o] = d->y[((idx ? idx[i] : i) * LSSVM_OUT) + o];
        }
    }
    la_solve_lower(h, k, k, rhs, 4, 4);
    la_solve_lower_t(h, k, k, rhs, 4, 4);
    double s = 0.0;
    double nu_sum[LSSVM_OUT] = {0.0, 0.0, 0.0};
    for (size_t i = 0; i < k; i++) {
        s += rhs[i * 4];
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            nu_sum[o] += rhs[(i * 4) + 1 + o];
        }
    }
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        bias[o] = nu_sum[o] / s; /* b = 1^T nu / 1^T eta */
    }
    for (size_t i = 0; i < k; i++) {
        if (eta != NULL) {
            eta[i] = rhs[i * 4];
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            alpha[(i * LSSVM_OUT) + o] = rhs[(i * 4) + 1 + o] - (rhs[i * 4] * bias[o]);
        }
    }
    *eta_sum = s;
    free(rhs);
    return true;
}

/* Exact CV (An et al.): C = H^-1 - eta eta^T / 1^T eta, r_V = C_VV^-1 alpha_V. */
static double dense_cv_fast(const lssvm_data_t *d, double gamma, const double w[LSSVM_IN], size_t folds)
{
    const size_t n = d->n;
    double *h = malloc(n * n * sizeof *h);
    double *alpha = malloc(n * LSSVM_OUT * sizeof *alpha);
    double *eta = malloc(n * sizeof *eta);
    double bias[LSSVM_OUT];
    double s = 0.0;
    double mse = (double)INFINITY;
    if (h == NULL || alpha == NULL || eta == NULL) {
        goto out;
    }
    dense_h(d, NULL, n, gamma, w, h);
    if (!dense_solve(d, NULL, n, h, alpha, bias, eta, &s)) {
        goto out;
    }
    la_invert_lower(h, n, n); /* X = L^-1, H^-1 = X^T X */
    double total = 0.0;
    if (folds == n) {
        /* LOO: (H^-1)_ii = sum_{k >= i} X_ki^2 */
        double *diag = calloc(n, sizeof *diag);
        if (diag == NULL) {
            goto out;
        }
        for (size_t k = 0; k < n; k++) {
            const double *xk = &h[k * n];
            for (size_t j = 0; j <= k; j++) {
                diag[j] += xk[j] * xk[j];
            }
        }
        for (size_t i = 0; i < n; i++) {
            const double c = diag[i] - ((eta[i] * eta[i]) / s);
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                const double r = alpha[(i * LSSVM_OUT) + o] / c;
                total += r * r / LSSVM_OUT;
            }
        }
        free(diag);
        mse = total / (double)n;
    } else {
        const size_t vmax = n / folds + 1;
        double *g = malloc(vmax * vmax * sizeof *g);
        double *r = malloc(vmax * LSSVM_OUT * sizeof *r);
        if (g == NULL || r == NULL) {
            free(g);
            free(r);
            goto out;
        }
        bool ok = true;
        for (size_t f = 0; f < folds && ok; f++) {
            const size_t v0 = fold_start(n, folds, f);
            const size_t v = fold_start(n, folds, f + 1) - v0;
            memset(g, 0, v * v * sizeof *g);
            /* (H^-1)_VV = sum_k X_kV^T X_kV, lower triangle; X_ka = 0 for a > k. */
            for (size_t k = v0; k < n; k++) {
                const double *xk = &h[(k * n) + v0];
                const size_t top = (k - v0 < v) ? (k - v0 + 1) : v;
                for (size_t a = 0; a < top; a++) {
                    const double xa = xk[a];
                    double *ga = &g[a * v];
                    for (size_t b = 0; b <= a; b++) {
                        ga[b] += xa * xk[b];
                    }
                }
            }
            for (size_t a = 0; a < v; a++) {
                for (size_t b = 0; b <= a; b++) {
                    g[(a * v) + b] -= (eta[v0 + a] * eta[v0 + b]) / s;
                }
                for (size_t o = 0; o < LSSVM_OUT; o++) {
                    r[(a * LSSVM_OUT) + o] = alpha[((v0 + a) * LSSVM_OUT) + o];
                }
            }
            if (la_cholesky(g, v, v) != 0) {
                ok = false;
                break;
            }
            la_solve_lower(g, v, v, r, LSSVM_OUT, LSSVM_OUT);
            la_solve_lower_t(g, v, v, r, LSSVM_OUT, LSSVM_OUT);
            double fold = 0.0;
            for (size_t i = 0; i < v * LSSVM_OUT; i++) {
                fold += r[i] * r[i];
            }
            total += fold / (double)(v * LSSVM_OUT);
        }
        free(g);
        free(r);
        if (ok) {
            mse = total / (double)folds;
        }
    }
out:
    free(h);
    free(alpha);
    free(eta);
    return mse;
}

/* Retrains on each fold's complement: the reference for the fast path. */
static double dense_cv_naive(const lssvm_data_t *d, double gamma, const double w[LSSVM_IN], size_t folds)
{
    const size_t n = d->n;
    size_t *idx = malloc(n * sizeof *idx);
    double *h = malloc(n * n * sizeof *h);
    double *alpha = malloc(n * LSSVM_OUT * sizeof *alpha);
    double total = 0.0;
    bool ok = (idx != NULL) && (h != NULL) && (alpha != NULL);
    for (size_t f = 0; f < folds && ok; f++) {
        const size_t v0 = fold_start(n, folds, f);
        const size_t v1 = fold_start(n, folds, f + 1);
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            if (i < v0 || i >= v1) {
                idx[k++] = i;
            }
        }
        double bias[LSSVM_OUT];
        double s = 0.0;
        dense_h(d, idx, k, gamma, w, h);
        if (!dense_solve(d, idx, k, h, alpha, bias, NULL, &s)) {
            ok = false;
            break;
        }
        double fold = 0.0;
        for (size_t i = v0; i < v1; i++) {
            const double *xi = &d->x[i * LSSVM_IN];
            double yhat[LSSVM_OUT] = {bias[0], bias[1], bias[2]};
            for (size_t j = 0; j < k; j++) {
                const double kv = kernel(xi, &d->x[idx[j] * LSSVM_IN], w);
                for (size_t o = 0; o < LSSVM_OUT; o++) {
                    yhat[o] += kv * alpha[(j * LSSVM_OUT) + o];
                }
            }
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                const double r = d->y[(i * LSSVM_OUT) + o] - yhat[o];
                fold += r * r;
            }
        }
        total += fold / (double)((v1 - v0) * LSSVM_OUT);
    }
    free(idx);
    free(h);
    free(alpha);
    return ok ? (total / (double)folds) : (double)INFINITY;
}

/* ------------------------------------------------------- fixed-size --- */

/* The fixed-size model's basis: K_cc + nu I = L L^T, and for every row the
 * features [L^-1 k_c(x), z (with h->linear)] - mu, then 1 (p = m + lin + 1
 * columns, lin = 7 or 0), mu their mean over all rows. The shift is absorbed by the bias; without it a wide kernel makes the
 * first feature nearly constant, nearly parallel to the bias column, and the
 * ridge system loses the digits that the search ranks candidates by (measured:
 * 6.4e-9 instead of 3.7e-11 relative between exact and naive CV at gamma 1e7,
 * sigma 30). */
typedef struct {
    size_t m;
    size_t lin;  /* linear columns after the m kernel ones: LSSVM_IN or 0 */
    size_t p;
    double *lt;  /* m x m, upper: lt[q][j] = L[j][q] (rows of L^T, unit stride in j) */
    double *phi; /* n x p */
    double *mu;  /* m + lin */
} basis_t;

static void basis_free(basis_t *b)
{
    free(b->lt);
    free(b->phi);
    free(b->mu);
    b->lt = NULL;
    b->phi = NULL;
    b->mu = NULL;
}

/* Rows the basis and the Gram matrices are built for at a time: the rank-ROWS
 * updates load each entry of the Gram once per ROWS rows (callgrind: 33 M ->
 * 18 M instructions a fitness evaluation for the Gram, 3000 rows, 64
 * prototypes). */
#define ROWS 4U

/* phi_r = L^-1 k_r for n <= ROWS rows at once (k in phi on entry), by
 * columns of L, four columns at a time: each update of phi_r[j] then takes
 * four products, so the rows are loaded and stored a quarter as often. */
static void forward_solve(const basis_t *b, double *const phi[ROWS], size_t n)
{
    const size_t m = b->m;
    size_t q = 0;
    for (; q + 4 <= m; q += 4) {
        const double *l0 = &b->lt[q * m];
        const double *l1 = &l0[m];
        const double *l2 = &l1[m];
        const double *l3 = &l2[m];
        for (size_t r = 0; r < n; r++) {
            double *restrict p = phi[r];
            /* the 4 x 4 diagonal block, in order */
            const double v0 = p[q] / l0[q];
            const double v1 = (p[q + 1] - (v0 * l0[q + 1])) / l1[q + 1];
            const double v2 = ((p[q + 2] - (v0 * l0[q + 2])) - (v1 * l1[q + 2])) / l2[q + 2];
            const double v3 = (((p[q + 3] - (v0 * l0[q + 3])) - (v1 * l1[q + 3])) - (v2 * l2[q + 3])) / l3[q + 3];
            p[q] = v0;
            p[q + 1] = v1;
            p[q + 2] = v2;
            p[q + 3] = v3;
            for (size_t j = q + 4; j < m; j++) {
                p[j] -= (((v0 * l0[j]) + (v1 * l1[j])) + (v2 * l2[j])) + (v3 * l3[j]);
            }
        }
    }
    for (; q < m; q++) { /* the last m mod 4 columns */
        const double *ltq = &b->lt[q * m];
        for (size_t r = 0; r < n; r++) {
            const double v = phi[r][q] / ltq[q];
            phi[r][q] = v;
            for (size_t j = q + 1; j < m; j++) {
                phi[r][j] -= v * ltq[j];
            }
        }
    }
}

static bool basis_build(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h, basis_t *b)
{
    double w[LSSVM_IN];
    kernel_weights(h, w);
    b->m = m;
    b->lin = h->linear ? LSSVM_IN : 0U;
    b->p = m + b->lin + 1;
    const size_t f = m + b->lin; /* centred feature columns */
    b->lt = malloc(m * m * sizeof *b->lt);
    b->phi = malloc(d->n * b->p * sizeof *b->phi);
    b->mu = calloc(f, sizeof *b->mu);
    double *l = malloc(m * m * sizeof *l);
    double *ct = malloc(m * LSSVM_IN * sizeof *ct);
    bool ok = (b->lt != NULL) && (b->phi != NULL) && (b->mu != NULL) && (l != NULL) && (ct != NULL);
    if (ok) {
        for (size_t r = 0; r < m; r++) {
            for (size_t c = 0; c < r; c++) {
                l[(r * m) + c] = kernel(&centers[r * LSSVM_IN], &centers[c * LSSVM_IN], w);
            }
            l[(r * m) + r] = 1.0 + h->nu;
        }
        ok = la_cholesky(l, m, m) == 0;
    }
    if (ok) {
        for (size_t r = 0; r < m; r++) {
            for (size_t c = 0; c <= r; c++) {
                b->lt[(c * m) + r] = l[(r * m) + c];
            }
        }
        for (size_t j = 0; j < m; j++) {
            for (size_t i = 0; i < LSSVM_IN; i++) {
                ct[(i * m) + j] = centers[(j * LSSVM_IN) + i];
            }
        }
        for (size_t i0 = 0; i0 < d->n; i0 += ROWS) {
            const size_t rows = (d->n - i0 < ROWS) ? (d->n - i0) : ROWS;
            double *phi[ROWS];
            for (size_t r = 0; r < rows; r++) {
                phi[r] = &b->phi[(i0 + r) * b->p];
                kernel_row(&d->x[(i0 + r) * LSSVM_IN], ct, m, w, phi[r]);
                for (size_t i = 0; i < b->lin; i++) {
                    phi[r][m + i] = d->x[((i0 + r) * LSSVM_IN) + i];
                }
                phi[r][f] = 1.0;
            }
            forward_solve(b, phi, rows);
            for (size_t r = 0; r < rows; r++) {
                for (size_t j = 0; j < f; j++) {
                    b->mu[j] += phi[r][j];
                }
            }
        }
        for (size_t j = 0; j < f; j++) {
            b->mu[j] /= (double)d->n;
        }
        for (size_t i = 0; i < d->n; i++) {
            double *phi = &b->phi[i * b->p];
            for (size_t j = 0; j < f; j++) {
                phi[j] -= b->mu[j];
            }
        }
    }
    free(l);
    free(ct);
    if (!ok) {
        basis_free(b);
    }
    return ok;
}

/* Rows per partial Gram matrix: sums of 64 rows are added to the total, so
 * that a Gram entry collects the rounding of about 64 + rows / 64 additions
 * instead of one per row (measured: the exact and the naive CV then agree
 * to 2e-10 instead of 2e-9 at the widest kernel and the largest gamma). */
#define GRAM_BLOCK 64U

/* a (lower, p x p) += z z^T and rhs (p x 3) += z y^T over rows [r0, r1);
 * part (p x p + p x 3) is work space. */
static void accumulate_gram(const lssvm_data_t *d, const basis_t *b, size_t r0, size_t r1, double *a, double *rhs,
                            double *part)
{
    const size_t p = b->p;
    double *pa = part;
    double *pr = &part[p * p];
    for (size_t i0 = r0; i0 < r1; i0 += GRAM_BLOCK) {
        const size_t i1 = (r1 - i0 > GRAM_BLOCK) ? (i0 + GRAM_BLOCK) : r1;
        memset(part, 0, ((p * p) + (p * LSSVM_OUT)) * sizeof *part);
        size_t i = i0;
        for (; i + ROWS <= i1; i += ROWS) { /* rank-4 updates */
            const double *z0 = &b->phi[i * p];
            const double *z1 = &z0[p];
            const double *z2 = &z1[p];
            const double *z3 = &z2[p];
            const double *y = &d->y[i * LSSVM_OUT];
            for (size_t r = 0; r < p; r++) {
                const double a0 = z0[r];
                const double a1 = z1[r];
                const double a2 = z2[r];
                const double a3 = z3[r];
                double *ar = &pa[r * p];
                for (size_t c = 0; c <= r; c++) {
                    ar[c] += (((a0 * z0[c]) + (a1 * z1[c])) + (a2 * z2[c])) + (a3 * z3[c]);
                }
                for (size_t o = 0; o < LSSVM_OUT; o++) {
                    pr[(r * LSSVM_OUT) + o] += (((a0 * y[o]) + (a1 * y[LSSVM_OUT + o])) + (a2 * y[(2 * LSSVM_OUT) + o])) +
                                               (a3 * y[(3 * LSSVM_OUT) + o]);
                }
            }
        }
        for (; i < i1; i++) {
            const double *z = &b->phi[i * p];
            const double *y = &d->y[i * LSSVM_OUT];
            for (size_t r = 0; r < p; r++) {
                const double zr = z[r];
                double *ar = &pa[r * p];
                for (size_t c = 0; c <= r; c++) {
                    ar[c] += zr * z[c];
                }
                for (size_t o = 0; o < LSSVM_OUT; o++) {
                    pr[(r * LSSVM_OUT) + o] += zr * y[o];
                }
            }
        }
        for (size_t r = 0; r < p; r++) {
            for (size_t c = 0; c <= r; c++) {
                a[(r * p) + c] += pa[(r * p) + c];
            }
        }
        for (size_t k = 0; k < p * LSSVM_OUT; k++) {
            rhs[k] += pr[k];
        }
    }
}

/* theta[:, o] = (a + diag(1/gamma_o, .., 1/gamma_o, 0))^-1 rhs[:, o] for the
 * three outputs: the ridge on the whitened weights, none on the bias. a (lower
 * triangle, p x p) is kept; work holds the factor (one factorisation per
 * distinct gamma). */
static bool solve_ridge(const double *a, size_t p, const double gamma[LSSVM_OUT], const double *rhs, double *theta,
                        double *work)
{
    memcpy(theta, rhs, p * LSSVM_OUT * sizeof *theta);
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        /* outputs sharing gamma share the factor and are solved together */
        if (o > 0 && memcmp(&gamma[o], &gamma[o - 1], sizeof gamma[o]) == 0) {
            continue;
        }
        size_t span = 1;
        while (o + span < LSSVM_OUT && memcmp(&gamma[o + span], &gamma[o], sizeof gamma[o]) == 0) {
            span++;
        }
        memcpy(work, a, p * p * sizeof *work);
        for (size_t r = 0; r + 1 < p; r++) {
            work[(r * p) + r] += 1.0 / gamma[o];
        }
        if (la_cholesky(work, p, p) != 0) {
            return false;
        }
        la_solve_lower(work, p, p, &theta[o], span, LSSVM_OUT);
        la_solve_lower_t(work, p, p, &theta[o], span, LSSVM_OUT);
    }
    return true;
}

/* Per output, the sum of squared residuals of rows [v0, v1) under theta. */
static void fold_sse(const lssvm_data_t *d, const basis_t *b, size_t v0, size_t v1, const double *theta,
                     double sse[LSSVM_OUT])
{
    const size_t p = b->p;
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        sse[o] = 0.0;
    }
    for (size_t i = v0; i < v1; i++) {
        const double *z = &b->phi[i * p];
        double yhat[LSSVM_OUT] = {0.0, 0.0, 0.0};
        for (size_t j = 0; j < p; j++) {
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                yhat[o] += z[j] * theta[(j * LSSVM_OUT) + o];
            }
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            const double r = d->y[(i * LSSVM_OUT) + o] - yhat[o];
            sse[o] += r * r;
        }
    }
}

/* beta = L^-T w (the prototype weights from the whitened ones, m x 3) by
 * back substitution over the rows of L^T, w in theta's first m rows; then
 * the linear weights as they are (zero without a linear term). */
static void prototype_weights(const basis_t *b, const double *theta, double *beta)
{
    const size_t m = b->m;
    for (size_t i = 0; i < LSSVM_IN; i++) {
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            beta[((m + i) * LSSVM_OUT) + o] = (i < b->lin) ? theta[((m + i) * LSSVM_OUT) + o] : 0.0;
        }
    }
    for (size_t jj = m; jj > 0; jj--) {
        const size_t j = jj - 1;
        const double *ltj = &b->lt[j * m];
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            double s = theta[(j * LSSVM_OUT) + o];
            for (size_t q = j + 1; q < m; q++) {
                s -= ltj[q] * beta[(q * LSSVM_OUT) + o];
            }
            beta[(j * LSSVM_OUT) + o] = s / ltj[j];
        }
    }
}

/* The fixed-size CV's gamma-independent part: the basis, the Gram matrix of
 * every fold's complement and of all rows. Exact K-fold: the complements are
 * sums of the other folds' Grams; naive: accumulated from the complement's
 * rows (retraining); leave-one-out: only the full Gram (hat diagonal). */
typedef struct {
    const lssvm_data_t *d;
    const lssvm_hyper_t *h;
    basis_t b;
    size_t folds;
    bool loo;
    double *comp;   /* folds x p x p */
    double *comp_r; /* folds x p x 3 */
    double *all;    /* p x p */
    double *all_r;  /* p x 3 */
    double *work;   /* p x p */
    double *theta;  /* p x 3 */
    double *beta;   /* LSSVM_COEF_ROWS(m) x 3 */
    double *w;      /* p */
} fixed_cv_t;

static void fixed_cv_free(fixed_cv_t *c)
{
    basis_free(&c->b);
    free(c->comp);
    free(c->comp_r);
    free(c->all);
    free(c->all_r);
    free(c->work);
    free(c->theta);
    free(c->beta);
    free(c->w);
}

static bool fixed_cv_setup(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h,
                           const lssvm_cv_t *cv, fixed_cv_t *c)
{
    memset(c, 0, sizeof *c);
    c->d = d;
    c->h = h;
    c->folds = cv->folds;
    c->loo = (cv->folds == d->n);
    if (!basis_build(d, centers, m, h, &c->b)) {
        return false;
    }
    const size_t n = d->n;
    const size_t p = c->b.p;
    const size_t grams = c->loo ? 0 : c->folds;
    c->comp = calloc((grams * p * p) + 1, sizeof *c->comp);
    c->comp_r = calloc((grams * p * LSSVM_OUT) + 1, sizeof *c->comp_r);
    c->all = calloc(p * p, sizeof *c->all);
    c->all_r = calloc(p * LSSVM_OUT, sizeof *c->all_r);
    c->work = malloc(((p * p) + (p * LSSVM_OUT)) * sizeof *c->work);
    c->theta = malloc(p * LSSVM_OUT * sizeof *c->theta);
    c->beta = malloc(LSSVM_COEF_ROWS(m) * LSSVM_OUT * sizeof *c->beta);
    c->w = malloc(p * sizeof *c->w);
    double *fold_a = (!c->loo && !cv->naive) ? calloc(grams * p * p, sizeof *fold_a) : NULL;
    double *fold_r = (!c->loo && !cv->naive) ? calloc(grams * p * LSSVM_OUT, sizeof *fold_r) : NULL;
    bool ok = (c->comp != NULL) && (c->comp_r != NULL) && (c->all != NULL) && (c->all_r != NULL) &&
              (c->work != NULL) && (c->theta != NULL) && (c->beta != NULL) && (c->w != NULL) &&
              (c->loo || cv->naive || ((fold_a != NULL) && (fold_r != NULL)));
    if (ok && (c->loo || cv->naive)) {
        accumulate_gram(d, &c->b, 0, n, c->all, c->all_r, c->work);
        for (size_t f = 0; !c->loo && f < c->folds; f++) {
            /* retraining: the complement's rows themselves */
            double *a = &c->comp[f * p * p];
            double *r = &c->comp_r[f * p * LSSVM_OUT];
            accumulate_gram(d, &c->b, 0, fold_start(n, c->folds, f), a, r, c->work);
            accumulate_gram(d, &c->b, fold_start(n, c->folds, f + 1), n, a, r, c->work);
        }
    } else if (ok) {
        /* per-fold Grams once; each complement the sum of the other folds' */
        for (size_t f = 0; f < c->folds; f++) {
            accumulate_gram(d, &c->b, fold_start(n, c->folds, f), fold_start(n, c->folds, f + 1), &fold_a[f * p * p],
                            &fold_r[f * p * LSSVM_OUT], c->work);
        }
        for (size_t f = 0; f < c->folds; f++) {
            for (size_t g = 0; g < c->folds; g++) {
                for (size_t i = 0; g != f && i < p * p; i++) {
                    c->comp[(f * p * p) + i] += fold_a[(g * p * p) + i];
                }
                for (size_t i = 0; g != f && i < p * LSSVM_OUT; i++) {
                    c->comp_r[(f * p * LSSVM_OUT) + i] += fold_r[(g * p * LSSVM_OUT) + i];
                }
            }
        }
        for (size_t g = 0; g < c->folds; g++) {
            for (size_t i = 0; i < p * p; i++) {
                c->all[i] += fold_a[(g * p * p) + i];
            }
            for (size_t i = 0; i < p * LSSVM_OUT; i++) {
                c->all_r[i] += fold_r[(g * p * LSSVM_OUT) + i];
            }
        }
    }
    free(fold_a);
    free(fold_r);
    if (!ok) {
        fixed_cv_free(c);
    }
    return ok;
}

/* Per output, the CV MSE at these gammas, and (weights not NULL) the full
 * fit's weight magnitudes. */
static bool fixed_cv_at(fixed_cv_t *c, const double gamma[LSSVM_OUT], double mse[LSSVM_OUT], lssvm_weights_t *weights)
{
    const size_t n = c->d->n;
    const size_t p = c->b.p;
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        mse[o] = 0.0;
    }
    if (c->loo) {
        /* hat diagonal h_ii = z_i^T A_o^-1 z_i per output; r_i = e_i / (1 - h_ii) */
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            const double g[LSSVM_OUT] = {gamma[o], gamma[o], gamma[o]};
            if (!solve_ridge(c->all, p, g, c->all_r, c->theta, c->work)) {
                return false;
            }
            for (size_t i = 0; i < n; i++) {
                memcpy(c->w, &c->b.phi[i * p], p * sizeof *c->w);
                la_solve_lower(c->work, p, p, c->w, 1, 1);
                double hii = 0.0;
                for (size_t j = 0; j < p; j++) {
                    hii += c->w[j] * c->w[j];
                }
                double sse[LSSVM_OUT];
                fold_sse(c->d, &c->b, i, i + 1, c->theta, sse);
                mse[o] += sse[o] / ((1.0 - hii) * (1.0 - hii));
            }
            mse[o] /= (double)n;
        }
    } else {
        for (size_t f = 0; f < c->folds; f++) {
            if (!solve_ridge(&c->comp[f * p * p], p, gamma, &c->comp_r[f * p * LSSVM_OUT], c->theta, c->work)) {
                return false;
            }
            const size_t v0 = fold_start(n, c->folds, f);
            const size_t v1 = fold_start(n, c->folds, f + 1);
            double sse[LSSVM_OUT];
            fold_sse(c->d, &c->b, v0, v1, c->theta, sse);
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                mse[o] += sse[o] / (double)(v1 - v0);
            }
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            mse[o] /= (double)c->folds;
        }
    }
    if (weights != NULL) {
        if (!solve_ridge(c->all, p, gamma, c->all_r, c->theta, c->work)) {
            return false;
        }
        prototype_weights(&c->b, c->theta, c->beta);
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            weights->l1[o] = 0.0;
            weights->max[o] = 0.0;
            for (size_t j = 0; j < c->b.m; j++) {
                const double v = fabs(c->beta[(j * LSSVM_OUT) + o]);
                weights->l1[o] += v;
                weights->max[o] = fmax(weights->max[o], v);
            }
            for (size_t i = 0; i < LSSVM_IN; i++) {
                weights->lin[o][i] = c->beta[((c->b.m + i) * LSSVM_OUT) + o];
            }
        }
    }
    return true;
}

static double fixed_cv(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h,
                       const lssvm_cv_t *cv, lssvm_weights_t *weights)
{
    fixed_cv_t c;
    if (!fixed_cv_setup(d, centers, m, h, cv, &c)) {
        return (double)INFINITY;
    }
    double mse[LSSVM_OUT];
    const bool ok = fixed_cv_at(&c, h->gamma, mse, weights);
    fixed_cv_free(&c);
    return ok ? ((mse[0] + mse[1] + mse[2]) / LSSVM_OUT) : (double)INFINITY;
}

/* One gamma of the per-output tuning: its CV MSE and violation per output. */
typedef struct {
    double log_gamma;
    double mse[LSSVM_OUT];
    double violation[LSSVM_OUT];
} tune_point_t;

#define TUNE_POINTS_MAX 64U

/* CV MSEs within this fraction of the lowest count as equal, and the
 * smallest gamma among them (the most regularised fit) is taken: where the
 * CV curve is flat, as for an output the data pin down at any penalty, the
 * lowest value is rounding noise, and taking it ran gamma into the top of
 * the box (1e7 on F_Ax of the default data) with larger weights. */
#define TUNE_FLAT 1e-3

/* The point of pts[0..n) best for output o: among those that keep the
 * limit, the smallest gamma whose CV MSE is within TUNE_FLAT of their
 * lowest; or the least violation when none keeps it. */
static size_t tune_best(const tune_point_t *pts, size_t n, size_t o)
{
    size_t best = 0;
    for (size_t k = 1; k < n; k++) {
        const bool ok_k = pts[k].violation[o] <= 1.0;
        const bool ok_b = pts[best].violation[o] <= 1.0;
        const bool better = (ok_k && !ok_b) || (ok_k && ok_b && pts[k].mse[o] < pts[best].mse[o]) ||
                            (!ok_k && !ok_b && pts[k].violation[o] < pts[best].violation[o]);
        best = better ? k : best;
    }
    if (pts[best].violation[o] <= 1.0) {
        const double level = pts[best].mse[o] * (1.0 + TUNE_FLAT);
        for (size_t k = 0; k < n; k++) {
            if (pts[k].violation[o] <= 1.0 && pts[k].mse[o] <= level && pts[k].log_gamma < pts[best].log_gamma) {
                best = k;
            }
        }
    }
    return best;
}

/* Evaluates log10 gamma = lg (all outputs) unless it was; false on a failed factorisation. */
static bool tune_eval(fixed_cv_t *c, double lg, lssvm_violation_fn viol, void *vctx, tune_point_t *pts, size_t *n)
{
    for (size_t k = 0; k < *n; k++) {
        if (fabs(pts[k].log_gamma - lg) < 1e-12) {
            return true;
        }
    }
    if (*n == TUNE_POINTS_MAX) {
        return true;
    }
    tune_point_t *t = &pts[*n];
    const double g = pow(10.0, lg);
    const double gamma[LSSVM_OUT] = {g, g, g};
    lssvm_weights_t w;
    if (!fixed_cv_at(c, gamma, t->mse, (viol != NULL) ? &w : NULL)) {
        return false;
    }
    t->log_gamma = lg;
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        t->violation[o] = (viol != NULL) ? viol(vctx, c->h, o, &w) : 0.0;
    }
    (*n)++;
    return true;
}

double lssvm_cv_tune(const lssvm_data_t *d, const double *centers, size_t m, lssvm_hyper_t *h, const lssvm_cv_t *cv,
                     double log_lo, double log_hi, lssvm_violation_fn viol, void *vctx, double *violation, double *beta)
{
    fixed_cv_t c;
    *violation = (double)INFINITY;
    if (!fixed_cv_setup(d, centers, m, h, cv, &c)) {
        return (double)INFINITY;
    }
    tune_point_t pts[TUNE_POINTS_MAX];
    size_t n = 0;
    bool ok = true;
    /* a grid of whole decades, then halving steps around each output's best */
    const size_t steps = (size_t)ceil(log_hi - log_lo - 1e-9);
    for (size_t k = 0; ok && k <= steps; k++) {
        ok = tune_eval(&c, fmin(log_hi, log_lo + (double)k), viol, vctx, pts, &n);
    }
    for (double step = 0.5; ok && step > 0.2; step *= 0.5) {
        for (size_t o = 0; ok && o < LSSVM_OUT; o++) {
            const double at = pts[tune_best(pts, n, o)].log_gamma;
            ok = tune_eval(&c, fmax(log_lo, at - step), viol, vctx, pts, &n) &&
                 tune_eval(&c, fmin(log_hi, at + step), viol, vctx, pts, &n);
        }
    }
    double total = 0.0;
    double worst = 0.0;
    for (size_t o = 0; ok && o < LSSVM_OUT; o++) {
        const tune_point_t *b = &pts[tune_best(pts, n, o)];
        h->gamma[o] = pow(10.0, b->log_gamma);
        total += b->mse[o];
        worst = fmax(worst, b->violation[o]);
    }
    if (ok && beta != NULL) {
        /* the full fit at the chosen gammas */
        ok = solve_ridge(c.all, c.b.p, h->gamma, c.all_r, c.theta, c.work);
        if (ok) {
            prototype_weights(&c.b, c.theta, beta);
        }
    }
    fixed_cv_free(&c);
    *violation = ok ? worst : (double)INFINITY;
    return ok ? (total / LSSVM_OUT) : (double)INFINITY;
}

static bool fixed_fit(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h, double *coef,
                      double bias[LSSVM_OUT])
{
    basis_t b = {0, 0, 0, NULL, NULL, NULL};
    if (!basis_build(d, centers, m, h, &b)) {
        return false;
    }
    const size_t p = b.p;
    double *a = calloc(p * p, sizeof *a);
    double *rhs = calloc(p * LSSVM_OUT, sizeof *rhs);
    double *theta = malloc(p * LSSVM_OUT * sizeof *theta);
    double *work = malloc(((p * p) + (p * LSSVM_OUT)) * sizeof *work);
    bool ok = (a != NULL) && (rhs != NULL) && (theta != NULL) && (work != NULL);
    if (ok) {
        accumulate_gram(d, &b, 0, d->n, a, rhs, work);
        ok = solve_ridge(a, p, h->gamma, rhs, theta, work);
    }
    if (ok) {
        prototype_weights(&b, theta, coef);
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            double shift = 0.0; /* the features' centring, back in the bias */
            for (size_t j = 0; j + 1 < p; j++) {
                shift += b.mu[j] * theta[(j * LSSVM_OUT) + o];
            }
            bias[o] = theta[((p - 1) * LSSVM_OUT) + o] - shift;
        }
    }
    basis_free(&b);
    free(a);
    free(rhs);
    free(theta);
    free(work);
    return ok;
}

/* ------------------------------------------------------------- API --- */

double lssvm_cv_mse(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h,
                    const lssvm_cv_t *cv, lssvm_weights_t *weights)
{
    if (centers != NULL) {
        return fixed_cv(d, centers, m, h, cv, weights);
    }
    for (size_t o = 0; weights != NULL && o < LSSVM_OUT; o++) {
        weights->l1[o] = (double)INFINITY;
        weights->max[o] = (double)INFINITY;
        for (size_t i = 0; i < LSSVM_IN; i++) {
            weights->lin[o][i] = 0.0; /* the dense model has no linear term */
        }
    }
    double w[LSSVM_IN];
    kernel_weights(h, w);
    return cv->naive ? dense_cv_naive(d, h->gamma[0], w, cv->folds) : dense_cv_fast(d, h->gamma[0], w, cv->folds);
}

bool lssvm_fit(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h, double *coef,
               double bias[LSSVM_OUT])
{
    if (centers != NULL) {
        return fixed_fit(d, centers, m, h, coef, bias);
    }
    double w[LSSVM_IN];
    kernel_weights(h, w);
    double *hm = malloc(d->n * d->n * sizeof *hm);
    double s = 0.0;
    bool ok = false;
    if (hm != NULL) {
        dense_h(d, NULL, d->n, h->gamma[0], w, hm);
        ok = dense_solve(d, NULL, d->n, hm, coef, bias, NULL, &s);
    }
    free(hm);
    return ok;
}

/* Squared distance in the kernel's metric. */
static double scaled_sqdist(const double *a, const double *b, const double w[LSSVM_IN])
{
    double s = 0.0;
    for (size_t i = 0; i < LSSVM_IN; i++) {
        const double d = a[i] - b[i];
        s += w[i] * d * d;
    }
    return s;
}

bool lssvm_kmeans(const lssvm_data_t *d, const double sigma[LSSVM_IN], size_t m, rng_t *r, double *centers)
{
    const size_t n = d->n;
    double w[LSSVM_IN];
    for (size_t i = 0; i < LSSVM_IN; i++) {
        w[i] = 1.0 / (sigma[i] * sigma[i]);
    }
    double *dist = malloc(n * sizeof *dist);
    size_t *assign = malloc(n * sizeof *assign);
    double *sum = malloc(m * LSSVM_IN * sizeof *sum);
    size_t *count = malloc(m * sizeof *count);
    const bool ok = (dist != NULL) && (assign != NULL) && (sum != NULL) && (count != NULL);
    if (ok) {
        /* k-means++: each next centre drawn with probability ~ squared distance. */
        memcpy(centers, &d->x[rng_below(r, n) * LSSVM_IN], LSSVM_IN * sizeof *centers);
        for (size_t i = 0; i < n; i++) {
            dist[i] = scaled_sqdist(&d->x[i * LSSVM_IN], centers, w);
        }
        for (size_t c = 1; c < m; c++) {
            double total = 0.0;
            for (size_t i = 0; i < n; i++) {
                total += dist[i];
            }
            double pick = rng_uniform(r) * total;
            size_t chosen = n - 1;
            for (size_t i = 0; i < n; i++) {
                pick -= dist[i];
                if (pick < 0.0) {
                    chosen = i;
                    break;
                }
            }
            memcpy(&centers[c * LSSVM_IN], &d->x[chosen * LSSVM_IN], LSSVM_IN * sizeof *centers);
            for (size_t i = 0; i < n; i++) {
                dist[i] = fmin(dist[i], scaled_sqdist(&d->x[i * LSSVM_IN], &centers[c * LSSVM_IN], w));
            }
        }
        for (int it = 0; it < KMEANS_ITERATIONS; it++) {
            for (size_t i = 0; i < n; i++) {
                double best = (double)INFINITY;
                for (size_t c = 0; c < m; c++) {
                    const double dd = scaled_sqdist(&d->x[i * LSSVM_IN], &centers[c * LSSVM_IN], w);
                    if (dd < best) {
                        best = dd;
                        assign[i] = c;
                    }
                }
            }
            memset(sum, 0, m * LSSVM_IN * sizeof *sum);
            memset(count, 0, m * sizeof *count);
            for (size_t i = 0; i < n; i++) {
                count[assign[i]]++;
                for (size_t k = 0; k < LSSVM_IN; k++) {
                    sum[(assign[i] * LSSVM_IN) + k] += d->x[(i * LSSVM_IN) + k];
                }
            }
            for (size_t c = 0; c < m; c++) {
                if (count[c] > 0) { /* an empty cluster keeps its centre */
                    for (size_t k = 0; k < LSSVM_IN; k++) {
                        centers[(c * LSSVM_IN) + k] = sum[(c * LSSVM_IN) + k] / (double)count[c];
                    }
                }
            }
        }
    }
    free(dist);
    free(assign);
    free(sum);
    free(count);
    return ok;
}

/* ------------------------------------------------- OLS prototypes --- */

typedef struct {
    size_t n;         /* rows */
    size_t nc;        /* candidates */
    double *w;        /* nc x n: the candidates' kernel columns, orthogonalised in place */
    double *norm2;    /* |w_c|^2 */
    double *start2;   /* |w_c|^2 before any orthogonalisation */
    double *err;      /* the variance w_c explains */
    const double *y;  /* n x 3, centred */
    const double *q;  /* the unit column chosen last (NULL: none yet) */
    size_t first;
    size_t stride;
} ols_t;

/* Columns below this fraction of their first norm are already spanned. */
#define OLS_SPANNED 1e-10

/* For the candidates first, first + stride, ...: orthogonalise against q,
 * then the variance each explains, sum_o (w_c . y_o)^2 / |w_c|^2. */
static void *ols_worker(void *arg)
{
    const ols_t *o = arg;
    for (size_t c = o->first; c < o->nc; c += o->stride) {
        double *w = &o->w[c * o->n];
        if (o->q != NULL) {
            double dot = 0.0;
            for (size_t i = 0; i < o->n; i++) {
                dot += w[i] * o->q[i];
            }
            double n2 = 0.0;
            for (size_t i = 0; i < o->n; i++) {
                w[i] -= dot * o->q[i];
                n2 += w[i] * w[i];
            }
            o->norm2[c] = n2;
        }
        double e = 0.0;
        if (o->norm2[c] > OLS_SPANNED * o->start2[c]) {
            double wy[LSSVM_OUT] = {0.0, 0.0, 0.0};
            for (size_t i = 0; i < o->n; i++) {
                for (size_t k = 0; k < LSSVM_OUT; k++) {
                    wy[k] += w[i] * o->y[(i * LSSVM_OUT) + k];
                }
            }
            e = ((wy[0] * wy[0]) + (wy[1] * wy[1]) + (wy[2] * wy[2])) / o->norm2[c];
        }
        o->err[c] = e;
    }
    return NULL;
}

/* One pass of ols_worker over all candidates on `threads` threads. */
static void ols_pass(ols_t *o, unsigned threads)
{
    enum { MAX_THREADS = 64 };
    ols_t part[MAX_THREADS];
    pthread_t tid[MAX_THREADS];
    bool started[MAX_THREADS] = {false};
    const unsigned t = (threads < 1U) ? 1U : ((threads > MAX_THREADS) ? MAX_THREADS : threads);
    for (unsigned k = 0; k < t; k++) {
        part[k] = *o;
        part[k].first = k;
        part[k].stride = t;
    }
    for (unsigned k = 1; k < t; k++) {
        started[k] = pthread_create(&tid[k], NULL, ols_worker, &part[k]) == 0;
        if (!started[k]) {
            ols_worker(&part[k]);
        }
    }
    ols_worker(&part[0]);
    for (unsigned k = 1; k < t; k++) {
        if (started[k]) {
            pthread_join(tid[k], NULL);
        }
    }
}

/* The unit columns q_0.. of [1, z_1..z_7 (with linear)] by Gram-Schmidt,
 * twice per column (the z-scores are far from orthogonal); returns how many. */
static size_t ols_fixed_columns(const lssvm_data_t *d, bool linear, double *q0)
{
    const size_t n = d->n;
    const size_t count = linear ? (LSSVM_IN + 1U) : 1U;
    size_t kept = 0;
    for (size_t c = 0; c < count; c++) {
        double *v = &q0[kept * n];
        for (size_t i = 0; i < n; i++) {
            v[i] = (c == 0) ? 1.0 : d->x[(i * LSSVM_IN) + (c - 1)];
        }
        double n2 = 0.0;
        for (size_t pass = 0; pass < 2; pass++) {
            for (size_t k = 0; k < kept; k++) {
                const double *u = &q0[k * n];
                double dot = 0.0;
                for (size_t i = 0; i < n; i++) {
                    dot += v[i] * u[i];
                }
                for (size_t i = 0; i < n; i++) {
                    v[i] -= dot * u[i];
                }
            }
        }
        for (size_t i = 0; i < n; i++) {
            n2 += v[i] * v[i];
        }
        if (n2 > OLS_SPANNED * (double)n) {
            const double inv = 1.0 / sqrt(n2);
            for (size_t i = 0; i < n; i++) {
                v[i] *= inv;
            }
            kept++;
        }
    }
    return kept;
}

bool lssvm_ols_prototypes(const lssvm_data_t *d, const double sigma[LSSVM_IN], bool linear, size_t m,
                          size_t candidates, unsigned threads, rng_t *r, double *centers)
{
    const size_t n = d->n;
    const size_t nc = (candidates < n) ? candidates : n;
    lssvm_hyper_t h;
    memset(&h, 0, sizeof h);
    memcpy(h.sigma, sigma, sizeof h.sigma);
    double w[LSSVM_IN];
    kernel_weights(&h, w);
    size_t *rows = malloc(n * sizeof *rows);
    double *y = malloc(n * LSSVM_OUT * sizeof *y);
    double *q = malloc(n * sizeof *q);
    double *q0 = malloc((LSSVM_IN + 1U) * n * sizeof *q0);
    bool *taken = calloc(nc, sizeof *taken);
    ols_t o = {n, nc, malloc(nc * n * sizeof(double)), malloc(nc * sizeof(double)), malloc(nc * sizeof(double)),
               malloc(nc * sizeof(double)), y, NULL, 0, 1};
    bool ok = (rows != NULL) && (y != NULL) && (q != NULL) && (q0 != NULL) && (taken != NULL) && (o.w != NULL) &&
              (o.norm2 != NULL) &&
              (o.start2 != NULL) && (o.err != NULL) && (m <= nc);
    if (ok) {
        /* the candidates: a seeded partial shuffle of the rows */
        for (size_t i = 0; i < n; i++) {
            rows[i] = i;
        }
        for (size_t i = 0; i < nc; i++) {
            const size_t j = i + (size_t)rng_below(r, n - i);
            const size_t t = rows[i];
            rows[i] = rows[j];
            rows[j] = t;
        }
        /* the outputs less what the bias (and the linear term) explain */
        const size_t fixed = ols_fixed_columns(d, linear, q0);
        memcpy(y, d->y, n * LSSVM_OUT * sizeof *y);
        for (size_t k = 0; k < fixed; k++) {
            const double *u = &q0[k * n];
            double dot[LSSVM_OUT] = {0.0, 0.0, 0.0};
            for (size_t i = 0; i < n * LSSVM_OUT; i++) {
                dot[i % LSSVM_OUT] += y[i] * u[i / LSSVM_OUT];
            }
            for (size_t i = 0; i < n * LSSVM_OUT; i++) {
                y[i] -= dot[i % LSSVM_OUT] * u[i / LSSVM_OUT];
            }
        }
        for (size_t c = 0; c < nc; c++) {
            double *col = &o.w[c * n];
            const double *xc = &d->x[rows[c] * LSSVM_IN];
            double n2 = 0.0;
            for (size_t i = 0; i < n; i++) {
                col[i] = kernel(&d->x[i * LSSVM_IN], xc, w);
                n2 += col[i] * col[i];
            }
            o.norm2[c] = n2;
            o.start2[c] = n2;
        }
        /* the candidates orthogonalised against those columns too */
        for (size_t k = 0; k < fixed; k++) {
            o.q = &q0[k * n];
            ols_pass(&o, threads);
        }
        o.q = NULL;
    }
    for (size_t k = 0; ok && k < m; k++) {
        ols_pass(&o, threads);
        size_t best = nc;
        for (size_t c = 0; c < nc; c++) {
            if (!taken[c] && (best == nc || o.err[c] > o.err[best])) {
                best = c;
            }
        }
        if (best == nc) {
            ok = false;
            break;
        }
        taken[best] = true;
        memcpy(&centers[k * LSSVM_IN], &d->x[rows[best] * LSSVM_IN], LSSVM_IN * sizeof *centers);
        const double inv = 1.0 / sqrt(fmax(o.norm2[best], 1e-300));
        for (size_t i = 0; i < n; i++) {
            q[i] = o.w[(best * n) + i] * inv;
        }
        o.q = q;
    }
    free(rows);
    free(y);
    free(q);
    free(q0);
    free(taken);
    free(o.w);
    free(o.norm2);
    free(o.start2);
    free(o.err);
    return ok;
}

void lssvm_gradient(const double *centers, size_t m, const double sigma[LSSVM_IN], const double *beta,
                    const double x[LSSVM_IN], double grad[LSSVM_OUT][LSSVM_IN])
{
    lssvm_hyper_t h;
    memset(&h, 0, sizeof h);
    memcpy(h.sigma, sigma, sizeof h.sigma);
    double w[LSSVM_IN];
    kernel_weights(&h, w);
    for (size_t o = 0; o < LSSVM_OUT; o++) {
        for (size_t i = 0; i < LSSVM_IN; i++) {
            grad[o][i] = 0.0;
        }
    }
    for (size_t j = 0; j < m; j++) {
        const double *c = &centers[j * LSSVM_IN];
        const double k = kernel(x, c, w);
        for (size_t i = 0; i < LSSVM_IN; i++) {
            /* d/dx_i exp(-sum w (x - c)^2) = -2 w_i (x_i - c_i) K */
            const double dk = -2.0 * w[i] * (x[i] - c[i]) * k;
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                grad[o][i] += beta[(j * LSSVM_OUT) + o] * dk;
            }
        }
    }
    for (size_t i = 0; i < LSSVM_IN; i++) {
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            grad[o][i] += beta[((m + i) * LSSVM_OUT) + o];
        }
    }
}
