/* SPDX-License-Identifier: MIT */
/*
 * tire_lssvm.c - the float evaluation of the LSSVM spring-damper map, and
 * the map as the float tick's link.
 */
#include "tire_lssvm.h"

#include <stddef.h>

#include "link/tire_link_lssvm.h"
#include "math/tire_math.h"

/* Smoothstep weight of the kernel map: 1 up to far, 0 from 2 far. */
static tire_real_t blend_weight(tire_real_t t, tire_real_t far)
{
    const tire_real_t s = tire_clamp(((TIRE_R(2.0) * far) - t) / far, TIRE_R(0.0), TIRE_R(1.0));
    return s * s * (TIRE_R(3.0) - (TIRE_R(2.0) * s));
}

/* Support vectors per block of the full Jacobian's sums: their weighted
 * kernels on the stack. */
#define KERNEL_BLOCK 8U

/* One support vector: t = |u - sv|^2 in index order, d0^2 then each further
 * d_i^2 added by a fused multiply-add, and its kernel *k = exp(-t); returns
 * t. Every pass over the support vectors goes through this and adds alpha_jo
 * k_j to its value sums by one fused multiply-add, so that they agree to the
 * bit. */
static inline tire_real_t kernel_of(const tire_real_t *sv, const tire_real_t u[TIRE_LSSVM_IN], tire_real_t *k)
{
    const tire_real_t d0 = u[0] - sv[0];
    const tire_real_t d1 = u[1] - sv[1];
    const tire_real_t d2 = u[2] - sv[2];
    const tire_real_t d3 = u[3] - sv[3];
    const tire_real_t d4 = u[4] - sv[4];
    const tire_real_t d5 = u[5] - sv[5];
    const tire_real_t d6 = u[6] - sv[6];
    tire_real_t t = d0 * d0;
    t = tire_fma(d1, d1, t);
    t = tire_fma(d2, d2, t);
    t = tire_fma(d3, d3, t);
    t = tire_fma(d4, d4, t);
    t = tire_fma(d5, d5, t);
    t = tire_fma(d6, d6, t);
    *k = tire_exp_neg_nonneg(t);
    return t;
}

/* External for tests/test_lssvm.c, which checks the unrolled loop against it. */
tire_real_t tire_lssvm_kernel_sum_ref(const tire_lssvm_t *model, const tire_real_t u[TIRE_LSSVM_IN],
                                      tire_real_t sum[TIRE_LSSVM_OUT])
{
    tire_real_t t_min = TIRE_R(1.0e30);
    for (uint32_t j = 0U; j < model->sv_count; j++) {
        tire_real_t k = TIRE_R(0.0);
        const tire_real_t t = kernel_of(&model->sv[(size_t)j * TIRE_LSSVM_IN], u, &k);
        t_min = (t < t_min) ? t : t_min;
        for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
            sum[o] = tire_fma(k, model->alpha[((size_t)j * TIRE_LSSVM_OUT) + o], sum[o]);
        }
    }
    return t_min;
}

tire_real_t tire_lssvm_kernel_sum(const tire_lssvm_t *model, const tire_real_t u[TIRE_LSSVM_IN],
                                  tire_real_t sum[TIRE_LSSVM_OUT])
{
    /* The sums in locals (registers); the minimum of t only until some t <=
     * far_t is seen (then the blend weight is 1 whatever the minimum), and
     * four support vectors per iteration after that, written out: GCC -O2
     * keeps a loop over the four rolled, and the rolled loop is dearer per
     * evaluation on the M4F (make bench). Each sum adds its terms in the
     * order j = 0, 1, ..., as the plain loop does. */
    const tire_real_t far = model->far_t;
    const tire_real_t *sv = model->sv;
    const tire_real_t *alpha = model->alpha;
    const uint32_t n = model->sv_count;
    tire_real_t s0 = sum[0];
    tire_real_t s1 = sum[1];
    tire_real_t s2 = sum[2];
    tire_real_t t_min = TIRE_R(1.0e30);
    tire_real_t k = TIRE_R(0.0);
    uint32_t j = 0U;
    bool near = false;
    while ((j < n) && !near) {
        const tire_real_t t = kernel_of(&sv[(size_t)j * TIRE_LSSVM_IN], u, &k);
        const tire_real_t *a = &alpha[(size_t)j * TIRE_LSSVM_OUT];
        t_min = (t < t_min) ? t : t_min;
        near = t_min <= far;
        s0 = tire_fma(k, a[0], s0);
        s1 = tire_fma(k, a[1], s1);
        s2 = tire_fma(k, a[2], s2);
        j++;
    }
    for (; (j + 3U) < n; j += 4U) {
        const tire_real_t *row = &sv[(size_t)j * TIRE_LSSVM_IN]; /* four rows from one address */
        const tire_real_t *a = &alpha[(size_t)j * TIRE_LSSVM_OUT];
        tire_real_t k1 = TIRE_R(0.0);
        tire_real_t k2 = TIRE_R(0.0);
        tire_real_t k3 = TIRE_R(0.0);
        (void)kernel_of(row, u, &k);
        (void)kernel_of(&row[TIRE_LSSVM_IN], u, &k1);
        (void)kernel_of(&row[(size_t)2U * TIRE_LSSVM_IN], u, &k2);
        (void)kernel_of(&row[(size_t)3U * TIRE_LSSVM_IN], u, &k3);
        s0 = tire_fma(k, a[0], s0);
        s1 = tire_fma(k, a[1], s1);
        s2 = tire_fma(k, a[2], s2);
        s0 = tire_fma(k1, a[3], s0);
        s1 = tire_fma(k1, a[4], s1);
        s2 = tire_fma(k1, a[5], s2);
        s0 = tire_fma(k2, a[6], s0);
        s1 = tire_fma(k2, a[7], s1);
        s2 = tire_fma(k2, a[8], s2);
        s0 = tire_fma(k3, a[9], s0);
        s1 = tire_fma(k3, a[10], s1);
        s2 = tire_fma(k3, a[11], s2);
    }
    for (; j < n; j++) {
        (void)kernel_of(&sv[(size_t)j * TIRE_LSSVM_IN], u, &k);
        const tire_real_t *a = &alpha[(size_t)j * TIRE_LSSVM_OUT];
        s0 = tire_fma(k, a[0], s0);
        s1 = tire_fma(k, a[1], s1);
        s2 = tire_fma(k, a[2], s2);
    }
    sum[0] = s0;
    sum[1] = s1;
    sum[2] = s2;
    return t_min;
}

/* The value pass with the six sums of the step's Jacobian entries,
 * diag[k] += w_jo sv_ji over (o, i) = (0, 0), (0, 3), (1, 1), (1, 4), (2, 2),
 * (2, 5); returns min_j t_j. The same sums of w_jo as the value pass. */
static tire_real_t kernel_sum_diagonal(const tire_lssvm_t *model, const tire_real_t u[TIRE_LSSVM_IN],
                                       tire_real_t sum[TIRE_LSSVM_OUT], tire_real_t diag[DIAG_COUNT])
{
    tire_real_t t_min = TIRE_R(1.0e30);
    tire_real_t s0 = sum[0];
    tire_real_t s1 = sum[1];
    tire_real_t s2 = sum[2];
    tire_real_t m0 = TIRE_R(0.0);
    tire_real_t m1 = TIRE_R(0.0);
    tire_real_t m2 = TIRE_R(0.0);
    tire_real_t m3 = TIRE_R(0.0);
    tire_real_t m4 = TIRE_R(0.0);
    tire_real_t m5 = TIRE_R(0.0);
    for (uint32_t j = 0U; j < model->sv_count; j++) {
        const tire_real_t *sv = &model->sv[(size_t)j * TIRE_LSSVM_IN];
        const tire_real_t *a = &model->alpha[(size_t)j * TIRE_LSSVM_OUT];
        tire_real_t k = TIRE_R(0.0);
        const tire_real_t t = kernel_of(sv, u, &k);
        t_min = (t < t_min) ? t : t_min;
        s0 = tire_fma(k, a[0], s0);
        s1 = tire_fma(k, a[1], s1);
        s2 = tire_fma(k, a[2], s2);
        const tire_real_t w0 = k * a[0];
        const tire_real_t w1 = k * a[1];
        const tire_real_t w2 = k * a[2];
        m0 = tire_fma(w0, sv[0], m0);
        m1 = tire_fma(w0, sv[3], m1);
        m2 = tire_fma(w1, sv[1], m2);
        m3 = tire_fma(w1, sv[4], m3);
        m4 = tire_fma(w2, sv[2], m4);
        m5 = tire_fma(w2, sv[5], m5);
    }
    sum[0] = s0;
    sum[1] = s1;
    sum[2] = s2;
    diag[0] = m0;
    diag[1] = m1;
    diag[2] = m2;
    diag[3] = m3;
    diag[4] = m4;
    diag[5] = m5;
    return t_min;
}

/* Adds a block's w_jo sv_ji to the full Jacobian's sums acc[o][i], j in
 * order: inputs 0-3 of all outputs first (12 sums), then inputs 4-6 (9 sums),
 * so that each group's sums stay in registers. Written out on purpose: one
 * helper looping over a 3 x 4 group with constant bounds is far dearer per
 * evaluation on the M4F (GCC -O2 keeps its sums in memory). */
static void jacobian_block(const tire_real_t w[KERNEL_BLOCK * TIRE_LSSVM_OUT], const tire_real_t *sv, uint32_t n,
                           tire_real_t acc[TIRE_LSSVM_OUT][TIRE_LSSVM_IN])
{
    tire_real_t a00 = acc[0][0];
    tire_real_t a01 = acc[0][1];
    tire_real_t a02 = acc[0][2];
    tire_real_t a03 = acc[0][3];
    tire_real_t a10 = acc[1][0];
    tire_real_t a11 = acc[1][1];
    tire_real_t a12 = acc[1][2];
    tire_real_t a13 = acc[1][3];
    tire_real_t a20 = acc[2][0];
    tire_real_t a21 = acc[2][1];
    tire_real_t a22 = acc[2][2];
    tire_real_t a23 = acc[2][3];
    for (uint32_t j = 0U; j < n; j++) {
        const tire_real_t *wj = &w[(size_t)j * TIRE_LSSVM_OUT];
        const tire_real_t *sj = &sv[(size_t)j * TIRE_LSSVM_IN];
        const tire_real_t w0 = wj[0];
        const tire_real_t w1 = wj[1];
        const tire_real_t w2 = wj[2];
        const tire_real_t d0 = sj[0];
        const tire_real_t d1 = sj[1];
        const tire_real_t d2 = sj[2];
        const tire_real_t d3 = sj[3];
        a00 = tire_fma(w0, d0, a00);
        a01 = tire_fma(w0, d1, a01);
        a02 = tire_fma(w0, d2, a02);
        a03 = tire_fma(w0, d3, a03);
        a10 = tire_fma(w1, d0, a10);
        a11 = tire_fma(w1, d1, a11);
        a12 = tire_fma(w1, d2, a12);
        a13 = tire_fma(w1, d3, a13);
        a20 = tire_fma(w2, d0, a20);
        a21 = tire_fma(w2, d1, a21);
        a22 = tire_fma(w2, d2, a22);
        a23 = tire_fma(w2, d3, a23);
    }
    acc[0][0] = a00;
    acc[0][1] = a01;
    acc[0][2] = a02;
    acc[0][3] = a03;
    acc[1][0] = a10;
    acc[1][1] = a11;
    acc[1][2] = a12;
    acc[1][3] = a13;
    acc[2][0] = a20;
    acc[2][1] = a21;
    acc[2][2] = a22;
    acc[2][3] = a23;
    tire_real_t a04 = acc[0][4];
    tire_real_t a05 = acc[0][5];
    tire_real_t a06 = acc[0][6];
    tire_real_t a14 = acc[1][4];
    tire_real_t a15 = acc[1][5];
    tire_real_t a16 = acc[1][6];
    tire_real_t a24 = acc[2][4];
    tire_real_t a25 = acc[2][5];
    tire_real_t a26 = acc[2][6];
    for (uint32_t j = 0U; j < n; j++) {
        const tire_real_t *wj = &w[(size_t)j * TIRE_LSSVM_OUT];
        const tire_real_t *sj = &sv[(size_t)j * TIRE_LSSVM_IN];
        const tire_real_t w0 = wj[0];
        const tire_real_t w1 = wj[1];
        const tire_real_t w2 = wj[2];
        const tire_real_t d4 = sj[4];
        const tire_real_t d5 = sj[5];
        const tire_real_t d6 = sj[6];
        a04 = tire_fma(w0, d4, a04);
        a05 = tire_fma(w0, d5, a05);
        a06 = tire_fma(w0, d6, a06);
        a14 = tire_fma(w1, d4, a14);
        a15 = tire_fma(w1, d5, a15);
        a16 = tire_fma(w1, d6, a16);
        a24 = tire_fma(w2, d4, a24);
        a25 = tire_fma(w2, d5, a25);
        a26 = tire_fma(w2, d6, a26);
    }
    acc[0][4] = a04;
    acc[0][5] = a05;
    acc[0][6] = a06;
    acc[1][4] = a14;
    acc[1][5] = a15;
    acc[1][6] = a16;
    acc[2][4] = a24;
    acc[2][5] = a25;
    acc[2][6] = a26;
}

/* The value pass with the full Jacobian's sums acc[o][i] += w_jo sv_ji, block
 * by block; returns min_j t_j. */
static tire_real_t kernel_sum_full(const tire_lssvm_t *model, const tire_real_t u[TIRE_LSSVM_IN],
                                   tire_real_t sum[TIRE_LSSVM_OUT], tire_real_t acc[TIRE_LSSVM_OUT][TIRE_LSSVM_IN])
{
    tire_real_t t_min = TIRE_R(1.0e30);
    tire_real_t wb[KERNEL_BLOCK * TIRE_LSSVM_OUT];
    for (uint32_t j0 = 0U; j0 < model->sv_count; j0 += KERNEL_BLOCK) {
        const uint32_t end = ((model->sv_count - j0) < KERNEL_BLOCK) ? model->sv_count : (j0 + KERNEL_BLOCK);
        for (uint32_t j = j0; j < end; j++) {
            tire_real_t *w = &wb[((size_t)j - (size_t)j0) * TIRE_LSSVM_OUT];
            tire_real_t k = TIRE_R(0.0);
            const tire_real_t t = kernel_of(&model->sv[(size_t)j * TIRE_LSSVM_IN], u, &k);
            t_min = (t < t_min) ? t : t_min;
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                const tire_real_t a = model->alpha[((size_t)j * TIRE_LSSVM_OUT) + o];
                sum[o] = tire_fma(k, a, sum[o]);
                w[o] = k * a;
            }
        }
        jacobian_block(wb, &model->sv[(size_t)j0 * TIRE_LSSVM_IN], end - j0, acc);
    }
    return t_min;
}

/* The input side of an evaluation: clamped to the box, in kernel units. */
typedef struct {
    tire_real_t u[TIRE_LSSVM_IN];
    tire_real_t du_dx[TIRE_LSSVM_IN]; /* the input map's slope */
    tire_real_t xc[TIRE_LSSVM_IN];
    bool inside[TIRE_LSSVM_IN];
    uint32_t status;
} map_input_t;

/* slopes: also the warped inputs' slopes (du_dx, a division each), for a
 * Jacobian; without, du_dx holds the gain. */
static void prepare(const tire_lssvm_t *model, const tire_real_t x[TIRE_LSSVM_IN], bool slopes, map_input_t *in)
{
    in->status = 0U;
    for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
        in->xc[i] = tire_clamp(x[i], model->env_lo[i], model->env_hi[i]);
        in->inside[i] = tire_isfinite(x[i]) && (x[i] >= model->env_lo[i]) && (x[i] <= model->env_hi[i]);
        if (!in->inside[i]) {
            in->status |= TIRE_STATUS_LINK_ENVELOPE;
        }
        const tire_real_t d = in->xc[i] - model->in_offset[i];
        const tire_real_t c = model->in_warp[i];
        if (c > TIRE_R(0.0)) {
            /* asinh(s) = ln(|s| + sqrt(1 + s^2)), odd; its slope 1 / sqrt(1 + s^2) */
            const tire_real_t s = c * d;
            const tire_real_t r = tire_sqrt(TIRE_R(1.0) + (s * s));
            const tire_real_t a = tire_log_normal(tire_fabs(s) + r); /* >= 1: positive, normal, finite */
            in->u[i] = model->in_gain[i] * ((s < TIRE_R(0.0)) ? -a : a);
            in->du_dx[i] = slopes ? ((model->in_gain[i] * c) / r) : model->in_gain[i];
        } else {
            in->u[i] = d * model->in_gain[i];
            in->du_dx[i] = model->in_gain[i];
        }
    }
}

/* The linear term sum_i l_oi u_i, in index order by fused multiply-adds. */
static tire_real_t linear_term(const tire_lssvm_t *model, const tire_real_t u[TIRE_LSSVM_IN], uint32_t o)
{
    const tire_real_t *l = model->lin[o];
    tire_real_t s = l[0] * u[0];
    for (uint32_t i = 1U; i < TIRE_LSSVM_IN; i++) {
        s = tire_fma(l[i], u[i], s);
    }
    return s;
}

/* The blended map from the kernel sums sum[o] = sum_j w_jo: y, and the blend
 * weight (1 for t_min <= far_t; the value pass stops tracking t_min there). */
static tire_real_t finish(const tire_lssvm_t *model, const tire_real_t x[TIRE_LSSVM_IN], map_input_t *in,
                          const tire_real_t sum[TIRE_LSSVM_OUT], tire_real_t t_min, tire_real_t y[TIRE_LSSVM_OUT])
{
    const tire_real_t w = blend_weight(t_min, model->far_t);
    if (w < TIRE_R(1.0)) {
        in->status |= TIRE_STATUS_LINK_ENVELOPE;
    }
    for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
        const tire_real_t lin = (model->fallback[o][0] * in->xc[o]) + (model->fallback[o][1] * in->xc[3U + o]);
        const tire_real_t map = (model->bias[o] + sum[o]) + linear_term(model, in->u, o);
        y[o] = (w * map) + ((TIRE_R(1.0) - w) * lin);
        /* Beyond the box the link keeps the Table 1 stiffness and damping: a
         * map that held its boundary force would lose its damping there and
         * let the ring ring (limit cycles after kN load jumps, measured). */
        for (uint32_t k = 0U; k < 2U; k++) {
            const uint32_t i = o + (3U * k);
            if (tire_isfinite(x[i]) && !in->inside[i]) {
                y[o] += model->fallback[o][k] * (x[i] - in->xc[i]);
            }
        }
    }
    return w;
}

/* J_oi = d y_o / d x_i from sum_o = sum_j w_jo and m = sum_j w_jo sv_ji:
 * d/du_i exp(-|u - u_j|^2) = -2 (u_i - u_ji) K_j, so J_oi = du_i/dx_i (l_oi
 * - 2 (u_i sum_o - m)), times the blend weight w; zero where x_i is
 * clamped. */
static tire_real_t map_slope(const tire_lssvm_t *model, const map_input_t *in, tire_real_t w, tire_real_t sum_o,
                             tire_real_t m, uint32_t o, uint32_t i)
{
    tire_real_t j = TIRE_R(0.0);
    if (in->inside[i]) {
        j = w * (in->du_dx[i] * (model->lin[o][i] - (TIRE_R(2.0) * ((in->u[i] * sum_o) - m))));
    }
    return j;
}

/* The Table 1 fallback's slope on output o's own deflection (k = 0) or rate
 * (k = 1): (1 - w) k_o or c_o in the box, all of it beyond. */
static tire_real_t fallback_slope(const tire_lssvm_t *model, const tire_real_t x[TIRE_LSSVM_IN], const map_input_t *in,
                                  tire_real_t w, uint32_t o, uint32_t k)
{
    const uint32_t i = o + (3U * k);
    const tire_real_t lin = model->fallback[o][k];
    const bool out = tire_isfinite(x[i]) && !in->inside[i];
    return out ? lin : ((TIRE_R(1.0) - w) * lin);
}

/* Outputs beyond the integer map's range (Q16.15) saturate there, so that
 * both evaluations answer a far input alike. */
#define Y_LIMIT TIRE_R(65536.0)

/* What the float map divides by and reads: a positive blend distance, and
 * tables wherever there are support vectors. */
static bool model_is_usable(const tire_lssvm_t *model)
{
    return tire_isfinite(model->far_t) && (model->far_t > TIRE_R(0.0)) &&
           ((model->sv_count == 0U) || ((model->sv != NULL) && (model->alpha != NULL)));
}

int8_t tire_lssvm_eval(const tire_lssvm_t *model, const tire_real_t x[TIRE_LSSVM_IN], tire_real_t y[TIRE_LSSVM_OUT],
                       tire_real_t jac[TIRE_LSSVM_OUT][TIRE_LSSVM_IN], uint32_t *status)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((model != NULL) && (x != NULL) && (y != NULL) && (status != NULL)) {
        rc = TIRE_ERR_CONFIG;
    }
    if ((rc == TIRE_ERR_CONFIG) && model_is_usable(model)) {
        map_input_t in;
        prepare(model, x, jac != NULL, &in);
        tire_real_t sum[TIRE_LSSVM_OUT] = {TIRE_R(0.0), TIRE_R(0.0), TIRE_R(0.0)};
        if (jac == NULL) {
            (void)finish(model, x, &in, sum, tire_lssvm_kernel_sum(model, in.u, sum), y);
        } else {
            tire_real_t acc[TIRE_LSSVM_OUT][TIRE_LSSVM_IN];
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
                    acc[o][i] = TIRE_R(0.0);
                }
            }
            const tire_real_t t_min = kernel_sum_full(model, in.u, sum, acc);
            const tire_real_t w = finish(model, x, &in, sum, t_min, y);
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
                    jac[o][i] = map_slope(model, &in, w, sum[o], acc[o][i], o, i);
                }
                jac[o][o] += fallback_slope(model, x, &in, w, o, 0U);
                jac[o][3U + o] += fallback_slope(model, x, &in, w, o, 1U);
            }
        }
        for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
            if (!(tire_fabs(y[o]) <= Y_LIMIT)) { /* also an overflow to inf */
                y[o] = (y[o] < TIRE_R(0.0)) ? -Y_LIMIT : Y_LIMIT;
                in.status |= TIRE_STATUS_SATURATED;
            }
        }
        *status = in.status;
        rc = TIRE_OK;
    }
    return rc;
}

/* ----------------------------------------------------------- the link --- */

static int8_t link_lssvm_eval(const void *context, const tire_link_state_t *state, bool with_jacobian,
                              tire_link_result_t *result)
{
    /* cppcheck-suppress misra-c2012-11.5 ; deviation D3: context is the model tire_link_lssvm() stored */
    const tire_lssvm_t *model = (const tire_lssvm_t *)context;
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((model != NULL) && (state != NULL) && (result != NULL)) {
        tire_real_t x[TIRE_LSSVM_IN];
        map_input_t in;
        tire_link_lssvm_input(state, x);
        prepare(model, x, with_jacobian, &in);
        tire_real_t sum[TIRE_LSSVM_OUT] = {TIRE_R(0.0), TIRE_R(0.0), TIRE_R(0.0)};
        if (with_jacobian) {
            tire_real_t diag[DIAG_COUNT];
            const tire_real_t t_min = kernel_sum_diagonal(model, in.u, sum, diag);
            const tire_real_t w = finish(model, x, &in, sum, t_min, result->force);
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                const size_t k = (size_t)2U * o;
                const tire_real_t stiffness = map_slope(model, &in, w, sum[o], diag[k], o, o) +
                                              fallback_slope(model, x, &in, w, o, 0U);
                const tire_real_t damping = map_slope(model, &in, w, sum[o], diag[k + 1U], o, 3U + o) +
                                            fallback_slope(model, x, &in, w, o, 1U);
                tire_link_lssvm_slopes(model, stiffness, damping, o, result);
            }
        } else {
            (void)finish(model, x, &in, sum, tire_lssvm_kernel_sum(model, in.u, sum), result->force);
        }
        result->status = in.status;
        rc = TIRE_OK;
    }
    return rc;
}

tire_link_t tire_link_lssvm(const tire_lssvm_t *model)
{
    const tire_link_t link = {link_lssvm_eval, model};
    return link;
}

