#include "lssvm.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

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
 * features [L^-1 k_c(x) - mu, 1] (p = m + 1 columns), mu their mean over all
 * rows. The shift is absorbed by the bias; without it a wide kernel makes the
 * first feature nearly constant, nearly parallel to the bias column, and the
 * ridge system loses the digits that the search ranks candidates by (measured:
 * 6.4e-9 instead of 3.7e-11 relative between exact and naive CV at gamma 1e7,
 * sigma 30). */
typedef struct {
    size_t m;
    size_t p;
    double *lt;  /* m x m, upper: lt[q][j] = L[j][q] (rows of L^T, unit stride in j) */
    double *phi; /* n x p */
    double *mu;  /* m */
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
    b->p = m + 1;
    b->lt = malloc(m * m * sizeof *b->lt);
    b->phi = malloc(d->n * b->p * sizeof *b->phi);
    b->mu = calloc(m, sizeof *b->mu);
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
                phi[r][m] = 1.0;
            }
            forward_solve(b, phi, rows);
            for (size_t r = 0; r < rows; r++) {
                for (size_t j = 0; j < m; j++) {
                    b->mu[j] += phi[r][j];
                }
            }
        }
        for (size_t j = 0; j < m; j++) {
            b->mu[j] /= (double)d->n;
        }
        for (size_t i = 0; i < d->n; i++) {
            double *phi = &b->phi[i * b->p];
            for (size_t j = 0; j < m; j++) {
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

/* theta = (a + diag(1/gamma, .., 1/gamma, 0))^-1 rhs, a factorised in place:
 * the ridge on the whitened weights, none on the bias. */
static bool solve_ridge(double *a, size_t p, double gamma, double *rhs)
{
    for (size_t r = 0; r + 1 < p; r++) {
        a[(r * p) + r] += 1.0 / gamma;
    }
    if (la_cholesky(a, p, p) != 0) {
        return false;
    }
    la_solve_lower(a, p, p, rhs, LSSVM_OUT, LSSVM_OUT);
    la_solve_lower_t(a, p, p, rhs, LSSVM_OUT, LSSVM_OUT);
    return true;
}

/* Sum of squared residuals of rows [v0, v1) under theta. */
static double fold_sse(const lssvm_data_t *d, const basis_t *b, size_t v0, size_t v1, const double *theta)
{
    const size_t p = b->p;
    double sse = 0.0;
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
            sse += r * r;
        }
    }
    return sse;
}

static double fixed_cv(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h,
                       const lssvm_cv_t *cv)
{
    const size_t n = d->n;
    const size_t p = m + 1;
    const size_t folds = cv->folds;
    const bool loo = (folds == n);
    const size_t grams = (loo || cv->naive) ? 1 : folds;
    basis_t b = {0, 0, NULL, NULL, NULL};
    if (!basis_build(d, centers, m, h, &b)) {
        return (double)INFINITY;
    }
    double *a_f = calloc(grams * p * p, sizeof *a_f); /* per-fold Grams */
    double *r_f = calloc(grams * p * LSSVM_OUT, sizeof *r_f);
    double *a = malloc(p * p * sizeof *a);
    double *theta = malloc(p * LSSVM_OUT * sizeof *theta);
    double *w = malloc(p * sizeof *w);
    double *part = malloc(((p * p) + (p * LSSVM_OUT)) * sizeof *part);
    double total = 0.0;
    bool ok = (a_f != NULL) && (r_f != NULL) && (a != NULL) && (theta != NULL) && (w != NULL) && (part != NULL);
    if (ok && cv->naive) {
        /* Retrain per fold from the rows of its complement. */
        for (size_t f = 0; ok && f < folds; f++) {
            const size_t v0 = fold_start(n, folds, f);
            const size_t v1 = fold_start(n, folds, f + 1);
            memset(a, 0, p * p * sizeof *a);
            memset(theta, 0, p * LSSVM_OUT * sizeof *theta);
            accumulate_gram(d, &b, 0, v0, a, theta, part);
            accumulate_gram(d, &b, v1, n, a, theta, part);
            ok = solve_ridge(a, p, h->gamma, theta);
            total += ok ? fold_sse(d, &b, v0, v1, theta) / (double)((v1 - v0) * LSSVM_OUT) : 0.0;
        }
    } else if (ok && loo) {
        /* Hat diagonal h_ii = z_i^T A^-1 z_i; r_i = e_i / (1 - h_ii). */
        accumulate_gram(d, &b, 0, n, a_f, r_f, part);
        memcpy(theta, r_f, p * LSSVM_OUT * sizeof *theta);
        ok = solve_ridge(a_f, p, h->gamma, theta);
        for (size_t i = 0; ok && i < n; i++) {
            memcpy(w, &b.phi[i * p], p * sizeof *w);
            la_solve_lower(a_f, p, p, w, 1, 1);
            double hii = 0.0;
            for (size_t j = 0; j < p; j++) {
                hii += w[j] * w[j];
            }
            const double e = fold_sse(d, &b, i, i + 1, theta) / LSSVM_OUT;
            total += e / ((1.0 - hii) * (1.0 - hii));
        }
    } else if (ok) {
        /* Fold Grams once; each fold's system sums the other folds' Grams. */
        for (size_t f = 0; f < folds; f++) {
            accumulate_gram(d, &b, fold_start(n, folds, f), fold_start(n, folds, f + 1), &a_f[f * p * p],
                            &r_f[f * p * LSSVM_OUT], part);
        }
        for (size_t f = 0; ok && f < folds; f++) {
            memset(a, 0, p * p * sizeof *a);
            memset(theta, 0, p * LSSVM_OUT * sizeof *theta);
            for (size_t g = 0; g < folds; g++) {
                if (g == f) {
                    continue;
                }
                for (size_t i = 0; i < p * p; i++) {
                    a[i] += a_f[(g * p * p) + i];
                }
                for (size_t i = 0; i < p * LSSVM_OUT; i++) {
                    theta[i] += r_f[(g * p * LSSVM_OUT) + i];
                }
            }
            ok = solve_ridge(a, p, h->gamma, theta);
            const size_t v0 = fold_start(n, folds, f);
            const size_t v1 = fold_start(n, folds, f + 1);
            total += ok ? fold_sse(d, &b, v0, v1, theta) / (double)((v1 - v0) * LSSVM_OUT) : 0.0;
        }
    }
    basis_free(&b);
    free(a_f);
    free(r_f);
    free(a);
    free(theta);
    free(w);
    free(part);
    return ok ? (total / (double)folds) : (double)INFINITY;
}

static bool fixed_fit(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h, double *coef,
                      double bias[LSSVM_OUT])
{
    const size_t p = m + 1;
    basis_t b = {0, 0, NULL, NULL, NULL};
    if (!basis_build(d, centers, m, h, &b)) {
        return false;
    }
    double *a = calloc(p * p, sizeof *a);
    double *theta = calloc(p * LSSVM_OUT, sizeof *theta);
    double *part = malloc(((p * p) + (p * LSSVM_OUT)) * sizeof *part);
    bool ok = (a != NULL) && (theta != NULL) && (part != NULL);
    if (ok) {
        accumulate_gram(d, &b, 0, d->n, a, theta, part);
        ok = solve_ridge(a, p, h->gamma, theta);
    }
    if (ok) {
        /* beta = L^-T w: back substitution over the rows of L^T. */
        for (size_t jj = m; jj > 0; jj--) {
            const size_t j = jj - 1;
            const double *ltj = &b.lt[j * m];
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                double s = theta[(j * LSSVM_OUT) + o];
                for (size_t q = j + 1; q < m; q++) {
                    s -= ltj[q] * coef[(q * LSSVM_OUT) + o];
                }
                coef[(j * LSSVM_OUT) + o] = s / ltj[j];
            }
        }
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            double shift = 0.0; /* the features' centring, back in the bias */
            for (size_t j = 0; j < m; j++) {
                shift += b.mu[j] * theta[(j * LSSVM_OUT) + o];
            }
            bias[o] = theta[(m * LSSVM_OUT) + o] - shift;
        }
    }
    basis_free(&b);
    free(a);
    free(theta);
    free(part);
    return ok;
}

/* ------------------------------------------------------------- API --- */

double lssvm_cv_mse(const lssvm_data_t *d, const double *centers, size_t m, const lssvm_hyper_t *h,
                    const lssvm_cv_t *cv)
{
    if (centers != NULL) {
        return fixed_cv(d, centers, m, h, cv);
    }
    double w[LSSVM_IN];
    kernel_weights(h, w);
    return cv->naive ? dense_cv_naive(d, h->gamma, w, cv->folds) : dense_cv_fast(d, h->gamma, w, cv->folds);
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
        dense_h(d, NULL, d->n, h->gamma, w, hm);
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
