#include "lssvm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"

/* Ridge on the prototype weights: the regulariser is beta^T (K_cc + ridge I)
 * beta / gamma. The RKHS norm beta^T K_cc beta alone leaves beta free along
 * K_cc's near-null directions, and at the wide sigma the CV prefers the
 * weights then grow and cancel; 1e-3 cut the fixed-point bound 4.6x for a
 * 1.6 % larger CV error (measured, README "Trainer"). */
#define FIXED_RIDGE 1e-3

static double sqdist(const double *a, const double *b)
{
    double s = 0.0;
    for (size_t i = 0; i < LSSVM_IN; i++) {
        const double d = a[i] - b[i];
        s += d * d;
    }
    return s;
}

static double kernel(const double *a, const double *b, double inv_2s2)
{
    return exp(-sqdist(a, b) * inv_2s2);
}

static size_t fold_start(size_t n, size_t folds, size_t f)
{
    return (f * n) / folds;
}

/* ------------------------------------------------------------ dense --- */

/* Lower triangle of H = K + I/gamma over rows idx[0..k) (idx NULL: 0..k). */
static void dense_h(const lssvm_data_t *d, const size_t *idx, size_t k, double gamma, double inv_2s2, double *h)
{
    for (size_t i = 0; i < k; i++) {
        const double *xi = &d->x[(idx ? idx[i] : i) * LSSVM_IN];
        for (size_t j = 0; j < i; j++) {
            h[(i * k) + j] = kernel(xi, &d->x[(idx ? idx[j] : j) * LSSVM_IN], inv_2s2);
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
static double dense_cv_fast(const lssvm_data_t *d, double gamma, double inv_2s2, size_t folds)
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
    dense_h(d, NULL, n, gamma, inv_2s2, h);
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
static double dense_cv_naive(const lssvm_data_t *d, double gamma, double inv_2s2, size_t folds)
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
        dense_h(d, idx, k, gamma, inv_2s2, h);
        if (!dense_solve(d, idx, k, h, alpha, bias, NULL, &s)) {
            ok = false;
            break;
        }
        double fold = 0.0;
        for (size_t i = v0; i < v1; i++) {
            const double *xi = &d->x[i * LSSVM_IN];
            double yhat[LSSVM_OUT] = {bias[0], bias[1], bias[2]};
            for (size_t j = 0; j < k; j++) {
                const double kv = kernel(xi, &d->x[idx[j] * LSSVM_IN], inv_2s2);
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

#define P(m) ((m) + 1U) /* parameters: m kernel weights and the bias */

/* z = [K(x, c_1..m), 1] */
static void design_row(const double *x, const double *centers, size_t m, double inv_2s2, double *z)
{
    for (size_t j = 0; j < m; j++) {
        z[j] = kernel(x, &centers[j * LSSVM_IN], inv_2s2);
    }
    z[m] = 1.0;
}

/* a (lower) += z z^T, b += z y^T over rows [r0, r1). */
static void accumulate_normal(const lssvm_data_t *d, const double *z_all, size_t m, size_t r0, size_t r1, double *a,
                              double *b)
{
    const size_t p = P(m);
    for (size_t i = r0; i < r1; i++) {
        const double *z = &z_all[i * p];
        const double *y = &d->y[i * LSSVM_OUT];
        for (size_t r = 0; r < p; r++) {
            const double zr = z[r];
            double *ar = &a[r * p];
            for (size_t c = 0; c <= r; c++) {
                ar[c] += zr * z[c];
            }
            for (size_t o = 0; o < LSSVM_OUT; o++) {
                b[(r * LSSVM_OUT) + o] += zr * y[o];
            }
        }
    }
}

/* Adds (K_cc + ridge I) / gamma to the kernel block of a (lower). */
static void add_regulariser(const double *centers, size_t m, double gamma, double inv_2s2, double *a)
{
    const size_t p = P(m);
    for (size_t r = 0; r < m; r++) {
        for (size_t c = 0; c < r; c++) {
            a[(r * p) + c] += kernel(&centers[r * LSSVM_IN], &centers[c * LSSVM_IN], inv_2s2) / gamma;
        }
        a[(r * p) + r] += (1.0 + FIXED_RIDGE) / gamma;
    }
}

/* theta = a^-1 b (a factorised in place); false when not SPD. */
static bool solve_normal(double *a, size_t p, double *b)
{
    if (la_cholesky(a, p, p) != 0) {
        return false;
    }
    la_solve_lower(a, p, p, b, LSSVM_OUT, LSSVM_OUT);
    la_solve_lower_t(a, p, p, b, LSSVM_OUT, LSSVM_OUT);
    return true;
}

static double fold_residual(const lssvm_data_t *d, const double *z_all, size_t m, size_t v0, size_t v1,
                            const double *theta)
{
    const size_t p = P(m);
    double fold = 0.0;
    for (size_t i = v0; i < v1; i++) {
        const double *z = &z_all[i * p];
        for (size_t o = 0; o < LSSVM_OUT; o++) {
            double yhat = 0.0;
            for (size_t j = 0; j < p; j++) {
                yhat += z[j] * theta[(j * LSSVM_OUT) + o];
            }
            const double r = d->y[(i * LSSVM_OUT) + o] - yhat;
            fold += r * r;
        }
    }
    return fold / (double)((v1 - v0) * LSSVM_OUT);
}

static double fixed_cv(const lssvm_data_t *d, const double *centers, size_t m, double gamma, double inv_2s2,
                       const lssvm_cv_t *cv)
{
    const size_t n = d->n;
    const size_t p = P(m);
    const size_t folds = cv->folds;
    const bool loo = (folds == n);
    const size_t grams = (loo || cv->naive) ? 1 : folds;
    double *z = malloc(n * p * sizeof *z);
    double *a_f = calloc(grams * p * p, sizeof *a_f); /* per-fold Z_V^T Z_V */
    double *b_f = calloc(grams * p * LSSVM_OUT, sizeof *b_f);
    double *a = malloc(p * p * sizeof *a);
    double *theta = malloc(p * LSSVM_OUT * sizeof *theta);
    double *w = malloc(p * sizeof *w);
    double total = 0.0;
    bool ok = (z != NULL) && (a_f != NULL) && (b_f != NULL) && (a != NULL) && (theta != NULL) && (w != NULL);
    for (size_t i = 0; ok && i < n; i++) {
        design_row(&d->x[i * LSSVM_IN], centers, m, inv_2s2, &z[i * p]);
    }
    if (ok && cv->naive) {
        /* Retrain per fold from the raw rows. */
        for (size_t f = 0; ok && f < folds; f++) {
            const size_t v0 = fold_start(n, folds, f);
            const size_t v1 = fold_start(n, folds, f + 1);
            memset(a, 0, p * p * sizeof *a);
            memset(theta, 0, p * LSSVM_OUT * sizeof *theta);
            accumulate_normal(d, z, m, 0, v0, a, theta);
            accumulate_normal(d, z, m, v1, n, a, theta);
            add_regulariser(centers, m, gamma, inv_2s2, a);
            ok = solve_normal(a, p, theta);
            total += ok ? fold_residual(d, z, m, v0, v1, theta) : 0.0;
        }
    } else if (ok && loo) {
        /* Hat diagonal h_ii = z_i^T A^-1 z_i; r_i = e_i / (1 - h_ii). */
        accumulate_normal(d, z, m, 0, n, a_f, b_f);
        add_regulariser(centers, m, gamma, inv_2s2, a_f);
        memcpy(theta, b_f, p * LSSVM_OUT * sizeof *theta);
        ok = solve_normal(a_f, p, theta);
        for (size_t i = 0; ok && i < n; i++) {
            memcpy(w, &z[i * p], p * sizeof *w);
            la_solve_lower(a_f, p, p, w, 1, 1);
            double hii = 0.0;
            for (size_t j = 0; j < p; j++) {
                hii += w[j] * w[j];
            }
            const double e = fold_residual(d, z, m, i, i + 1, theta);
            total += e / ((1.0 - hii) * (1.0 - hii));
        }
    } else if (ok) {
        /* Fold Grams once; each fold's system sums the other folds' Grams
         * (no total-minus-own subtraction: that cancels digits when the
         * kernel columns are nearly collinear at wide sigma). */
        for (size_t f = 0; f < folds; f++) {
            accumulate_normal(d, z, m, fold_start(n, folds, f), fold_start(n, folds, f + 1), &a_f[f * p * p],
                              &b_f[f * p * LSSVM_OUT]);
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
                    theta[i] += b_f[(g * p * LSSVM_OUT) + i];
                }
            }
            add_regulariser(centers, m, gamma, inv_2s2, a);
            ok = solve_normal(a, p, theta);
            total += ok ? fold_residual(d, z, m, fold_start(n, folds, f), fold_start(n, folds, f + 1), theta) : 0.0;
        }
    }
    free(z);
    free(a_f);
    free(b_f);
    free(a);
    free(theta);
    free(w);
    return ok ? (total / (double)folds) : (double)INFINITY;
}

/* ------------------------------------------------------------- API --- */

double lssvm_cv_mse(const lssvm_data_t *d, const double *centers, size_t m, double gamma, double sigma,
                    const lssvm_cv_t *cv)
{
    const double inv_2s2 = 1.0 / (2.0 * sigma * sigma);
    if (centers != NULL) {
        return fixed_cv(d, centers, m, gamma, inv_2s2, cv);
    }
    if (cv->naive) {
        return dense_cv_naive(d, gamma, inv_2s2, cv->folds);
    }
    return dense_cv_fast(d, gamma, inv_2s2, cv->folds);
}

bool lssvm_fit(const lssvm_data_t *d, const double *centers, size_t m, double gamma, double sigma, double *coef,
               double bias[LSSVM_OUT])
{
    const double inv_2s2 = 1.0 / (2.0 * sigma * sigma);
    bool ok = false;
    if (centers == NULL) {
        double *h = malloc(d->n * d->n * sizeof *h);
        double s = 0.0;
        if (h != NULL) {
            dense_h(d, NULL, d->n, gamma, inv_2s2, h);
            ok = dense_solve(d, NULL, d->n, h, coef, bias, NULL, &s);
        }
        free(h);
    } else {
        const size_t p = P(m);
        double *a = calloc(p * p, sizeof *a);
        double *theta = calloc(p * LSSVM_OUT, sizeof *theta);
        double *z = malloc(d->n * p * sizeof *z);
        if (a != NULL && theta != NULL && z != NULL) {
            for (size_t i = 0; i < d->n; i++) {
                design_row(&d->x[i * LSSVM_IN], centers, m, inv_2s2, &z[i * p]);
            }
            accumulate_normal(d, z, m, 0, d->n, a, theta);
            add_regulariser(centers, m, gamma, inv_2s2, a);
            ok = solve_normal(a, p, theta);
            if (ok) {
                memcpy(coef, theta, m * LSSVM_OUT * sizeof *coef);
                for (size_t o = 0; o < LSSVM_OUT; o++) {
                    bias[o] = theta[(m * LSSVM_OUT) + o];
                }
            }
        }
        free(a);
        free(theta);
        free(z);
    }
    return ok;
}

void lssvm_kmeans(const lssvm_data_t *d, size_t m, rng_t *r, double *centers)
{
    const size_t n = d->n;
    double *dist = malloc(n * sizeof *dist);
    size_t *assign = malloc(n * sizeof *assign);
    double *sum = malloc(m * LSSVM_IN * sizeof *sum);
    size_t *count = malloc(m * sizeof *count);
    if (dist == NULL || assign == NULL || sum == NULL || count == NULL) {
        free(dist);
        free(assign);
        free(sum);
        free(count);
        return;
    }
    /* k-means++: each next centre drawn with probability ~ squared distance. */
    memcpy(centers, &d->x[rng_below(r, n) * LSSVM_IN], LSSVM_IN * sizeof *centers);
    for (size_t i = 0; i < n; i++) {
        dist[i] = sqdist(&d->x[i * LSSVM_IN], centers);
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
            dist[i] = fmin(dist[i], sqdist(&d->x[i * LSSVM_IN], &centers[c * LSSVM_IN]));
        }
    }
    for (int it = 0; it < 25; it++) {
        for (size_t i = 0; i < n; i++) {
            double best = (double)INFINITY;
            for (size_t c = 0; c < m; c++) {
                const double dd = sqdist(&d->x[i * LSSVM_IN], &centers[c * LSSVM_IN]);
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
    free(dist);
    free(assign);
    free(sum);
    free(count);
}
