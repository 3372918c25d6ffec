/* SPDX-License-Identifier: MIT */
/*
 * tire_lssvm_q.c - integer evaluation of the LSSVM spring-damper map, and the map as
 * the float tick's link over it.
 */
#include "tire_lssvm.h"

#include <stddef.h>

#include "link/tire_link_lssvm.h"
#include "math/tire_math_q.h"
#include "math/tire_math.h"

/* Kernels with |u - u_j|^2 >= 14.6 are below half a Q20 LSB (e^-14.6 2^20 =
 * 0.48, TIRE_Q_EXP_NEG_Q20_ZERO_T): the integer path skips them. It treats a
 * support vector as far (beyond every blend zone) as soon as one difference
 * alone exceeds sqrt(21.5). */
#define Q_T_FAR UINT32_MAX        /* t of a far support vector */
#define Q_D_MAX 4862046U          /* sqrt(21.5) * 2^20 */
#define Q_D_FAST 0x400000U        /* 2^22: below it every difference is near */
#define Q_T_ROUND 7U              /* the middle of the parts left out, Q24 */
#define Q_ALPHA_BIAS 0x800000U    /* 2^23: alpha_q + 2^23 is positive */
/* The kernel weights are in 2^-(alpha_frac + 2) output units. */
#define Q_WEIGHT_FRAC 2
/* Support vectors per block of 32-bit weight sums: 64 terms below 2^26 */
#define Q_SUM_BLOCK 64U
/* The step's Jacobian sums p d in three parts (diag_block_q), by blocks of
 * 16 support vectors: p split at bit 13 after a bias of 2^26 (|p| < 2^26), d
 * after one of 2^23 (|d| <= Q_D_MAX); the parts' weights 2^26, 2^13 and 1. */
#define Q_PART_BLOCK 16U
#define Q_LO_BITS 13U
#define Q_LO_MASK 0x1FFFU
#define Q_P_BIAS 0x4000000U
#define Q_P_BIAS_TOP 0x2000  /* Q_P_BIAS >> 13 */
#define Q_D_BIAS 0x800000U
#define Q_D_BIAS_TOP 0x400   /* Q_D_BIAS >> 13 */
#define Q_PART0_SCALE ((int64_t)67108864) /* 2^26 */
#define Q_PART1_SCALE ((int64_t)8192)     /* 2^13 */
#define SMOOTH_THREE_Q15 ((uint64_t)98304U) /* 3 in Q15: smoothstep s^2 (3 - 2 s) */
/* u_q (Q20) times lin_q (2^-lin_frac) to Q15: a shift of lin_frac + 5. */
#define Q_LIN_SHIFT 5
#define Q_LIN_FRAC_MIN (-4)
#define Q_LIN_FRAC_MAX 40
/* |v| of an output before the blend, Q15: 2^40 (3.4e7 N) is beyond any force */
#define Q_V_LIMIT ((int64_t)1099511627776LL) /* 2^40 */
/* |J| before the warp's slope (Q30) multiplies it: 2^33 keeps the product in int64 */
#define Q_JV_LIMIT ((int64_t)8589934591LL) /* 2^33 - 1 */
/* Warp mantissas below 2^23 (the generator's) and |s| <= 2000 over the box */
#define Q_S_LIMIT ((int64_t)2097152000LL) /* 2000 2^20 */


/* Fixed point: the weights and differences of 4 support vectors per block
 * of the full Jacobian's sums, in int32. */
#define Q_KERNEL_BLOCK 4U

/* Input Q fractional bits by index. */
static uint32_t input_frac(uint32_t i)
{
    uint32_t frac = TIRE_LSSVM_Q_P_FRAC;
    if (i < 3U) {
        frac = TIRE_LSSVM_Q_POS_FRAC;
    } else if (i < 6U) {
        frac = TIRE_LSSVM_Q_RATE_FRAC;
    } else {
        /* pressure */
    }
    return frac;
}

/* Round-to-nearest shift, s >= 1. */
static int64_t shift_right_round(int64_t v, uint32_t s)
{
    const uint32_t below = s - 1U;
    const uint64_t half = ((uint64_t)1U) << below;
    return tire_shift_floor_q(v + (int64_t)half, s);
}

static int32_t saturate_i32(int64_t v)
{
    int32_t r = (int32_t)v;
    if (v > (int64_t)INT32_MAX) {
        r = INT32_MAX;
    } else if (v < (int64_t)INT32_MIN) {
        r = (int32_t)INT32_MIN;
    } else {
        /* in range */
    }
    return r;
}

/* One difference's share of |d|^2 2^-16 (Q40 to Q24), added to *t: for a =
 * |d| < 2^22, h = a >> 8 and l = a & 255, a^2 2^-16 = h^2 + h l 2^-7 + l^2
 * 2^-16, from two 32-bit products; the middle term's fraction (< 1) and the
 * last term (< 1) are left out. a goes into *any, for the range check. */
static inline void add_square(int32_t d, uint32_t *t, uint32_t *any)
{
    const uint32_t a = tire_abs_q(d);
    const uint32_t h = a >> 8U;
    *any |= a;
    *t += (h * h) + ((h * (a & 0xFFU)) >> 7U);
}

/* t = |u - sv|^2 in Q24 from the sum t of the seven differences' shares,
 * Q_T_FAR if some |u_i - sv_i| > sqrt(21.5). Below 2^22 (any) every
 * difference is near; else each is checked. With every difference <=
 * sqrt(21.5) the shares add up to less than 7 (2^22.22 / 2^8)^2 + 2^18 <
 * 2^31.3: no sum wraps. The fourteen parts left out add up to [0, 14) Q24
 * LSB; with Q_T_ROUND added back the result is within 7 LSB (4.2e-7) of the
 * exact |u - sv|^2. */
static inline uint32_t distance_q24(uint32_t t, uint32_t any, const int32_t *sv, const int32_t u[TIRE_LSSVM_IN])
{
    uint32_t r = t + Q_T_ROUND;
    if (any >= Q_D_FAST) {
        for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
            if (tire_abs_q(u[i] - sv[i]) > Q_D_MAX) {
                r = Q_T_FAR;
            }
        }
    }
    return r;
}

/* k alpha (k in Q20, |alpha| < 2^23) plus k 2^23, in 2^-(alpha_frac + 2) units:
 * the biased weight a = alpha + 2^23 in [1, 2^24) split in 12-bit halves, two
 * 32-bit products (k (a >> 12) <= 2^20 (2^12 - 1) leaves room for the low
 * half's), then the shift by 20 - 2 - 12; the floors lose less than 1.02 of
 * those units. Below 2^26. The weight is this less k 2^5. */
static inline uint32_t weight_biased(uint32_t k_q20, int32_t alpha)
{
    const uint32_t a = (uint32_t)alpha + Q_ALPHA_BIAS;
    return ((k_q20 * (a >> 12U)) + ((k_q20 * (a & 0xFFFU)) >> 12U)) >> 6U;
}

/* Smoothstep weight in Q15 for t, far in Q40. One 32-bit division (the
 * hardware UDIV of Cortex-M3/M4), only inside the blend zone. */
static int64_t blend_weight_q15(uint64_t t, uint64_t far)
{
    int64_t w = 32768;
    if (t >= (2U * far)) {
        w = 0;
    } else if (t > far) {
        uint64_t num = (2U * far) - t; /* < far */
        uint64_t den = far;
        while (den >= (1ULL << 16U)) { /* keeps num << 15 inside 32 bits */
            den >>= 1U;
            num >>= 1U;
        }
        const uint32_t num15 = (uint32_t)num << 15U;
        const uint32_t s15 = (den > 0U) ? (num15 / (uint32_t)den) : 0U; /* Q15, <= 2^15 */
        const uint64_t s = s15;
        const uint64_t smooth = (s * s * (SMOOTH_THREE_Q15 - (2U * s))) >> 30U;
        w = (int64_t)smooth;
    } else {
        /* near the data: the kernel map alone */
    }
    return w;
}

/* Adds sum[o][i] += p[j][o] d[j][i] over the n kernels of a block: per output,
 * inputs 0-3 and then 4-6, so that each group's 64-bit sums stay in
 * registers. */
static void jacobian_block_q(const int32_t p[Q_KERNEL_BLOCK * TIRE_LSSVM_OUT], const int32_t d[Q_KERNEL_BLOCK * TIRE_LSSVM_IN],
                             uint32_t n, int64_t sum[TIRE_LSSVM_OUT][TIRE_LSSVM_IN])
{
    for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
        int64_t s0 = sum[o][0];
        int64_t s1 = sum[o][1];
        int64_t s2 = sum[o][2];
        int64_t s3 = sum[o][3];
        for (uint32_t j = 0U; j < n; j++) {
            const int64_t pj = p[(j * TIRE_LSSVM_OUT) + o];
            const int32_t *dj = &d[(size_t)j * TIRE_LSSVM_IN];
            s0 += pj * (int64_t)dj[0];
            s1 += pj * (int64_t)dj[1];
            s2 += pj * (int64_t)dj[2];
            s3 += pj * (int64_t)dj[3];
        }
        sum[o][0] = s0;
        sum[o][1] = s1;
        sum[o][2] = s2;
        sum[o][3] = s3;
        int64_t s4 = sum[o][4];
        int64_t s5 = sum[o][5];
        int64_t s6 = sum[o][6];
        for (uint32_t j = 0U; j < n; j++) {
            const int64_t pj = p[(j * TIRE_LSSVM_OUT) + o];
            const int32_t *dj = &d[(size_t)j * TIRE_LSSVM_IN];
            s4 += pj * (int64_t)dj[4];
            s5 += pj * (int64_t)dj[5];
            s6 += pj * (int64_t)dj[6];
        }
        sum[o][4] = s4;
        sum[o][5] = s5;
        sum[o][6] = s6;
    }
}

/* The input side of an integer evaluation: clamped to the box, in kernel units (Q11.20). */
typedef struct {
    int32_t u[TIRE_LSSVM_IN];
    uint32_t inv_r[TIRE_LSSVM_IN]; /* warped inputs: 1 / sqrt(1 + s^2), Q30 (the warp's slope) */
    int32_t xc[TIRE_LSSVM_IN];
    bool inside[TIRE_LSSVM_IN];
    uint32_t status;
} map_input_q_t;

/* asinh(s) in Q20 for s in Q20, |s| <= 2000 (tire_lssvm_check_q), and,
 * inv_r_q30 not NULL, 1 / sqrt(1 + s^2) in Q30: ln(|s| + r), r = sqrt(1 +
 * s^2), from the square root and log2 of tire_fixed.h. Below |s| = 1, r in
 * Q30 directly; above, |s| = M 2^E with M in [1, 2), r = 2^(E + 1) sqrt((M^2
 * + 4^-E) / 4) and |s| + r = 2^(E + 1) (M / 2 + sqrt(...)). Within 0.52 Q20
 * LSB over |s| <= 2000, the slope within 3.1e-9, against libm over that
 * range. No 64-bit product and no loop over bits: on the M0 far cheaper
 * than a bit-by-bit square root and a series with its division. */
#define Q_LN2_Q32 2977044472U /* ln 2 * 2^32 */
#define Q_ONE_Q20 0x100000U
static int32_t asinh_q20(int32_t s, uint32_t *inv_r_q30)
{
    const uint32_t a = tire_abs_q(s); /* < 2^31 */
    uint32_t x = 0U;                  /* (|s| + r) 2^-e in Q30 */
    uint32_t e = 0U;
    if (a < Q_ONE_Q20) {
        const uint32_t a31 = a << 11U; /* |s| in Q31 */
        const uint32_t r = tire_sqrt_q(TIRE_Q_ONE + tire_umulhi_round_q(a31, a31)); /* Q30, [1, sqrt 2) */
        x = (a31 >> 1U) + r;
        if (inv_r_q30 != NULL) {
            *inv_r_q30 = tire_udiv_q(((uint64_t)1U) << 60U, r);
        }
    } else {
        const uint32_t z = tire_leading_zeros_q(a); /* 1 .. 11 */
        const uint32_t m = a << z;                  /* M in Q31 */
        const uint32_t exponent = 11U - z;          /* E, 0 .. 10 */
        const uint32_t quarter = (tire_umulhi_round_q(m, m) >> 2U) + (((uint32_t)1U) << (28U - (2U * exponent)));
        const uint32_t root = tire_sqrt_q(quarter); /* Q30, [1/2, 1.12) */
        x = (m >> 2U) + root;                       /* Q30, [1, 2.12) */
        e = exponent + 1U;
        if (inv_r_q30 != NULL) { /* 2^30 / (2^(E + 1) root 2^-30) <= 2^30 */
            const uint32_t up = 59U - exponent;
            *inv_r_q30 = tire_udiv_q(((uint64_t)1U) << up, root);
        }
    }
    /* log2 in Q26 (>= 0: x >= 1), plus e, times ln 2: Q28, rounded to Q20 */
    const uint32_t log2_q26 = (uint32_t)tire_log2_q(x, TIRE_Q_UNIT_FRAC) + (e << TIRE_Q_LOG_FRAC);
    const uint32_t ln_q28 = tire_umulhi_round_q(log2_q26 << 2U, Q_LN2_Q32);
    const uint32_t ln_q20 = (ln_q28 + 128U) >> 8U;
    const int32_t v = (int32_t)ln_q20;
    return (s < 0) ? -v : v;
}

/* slopes: also the warp's slope (inv_r), for a Jacobian. */
static void prepare_q(const tire_lssvm_t *model, const int32_t x_q[TIRE_LSSVM_IN], bool slopes, map_input_q_t *in)
{
    in->status = 0U;
    for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
        int32_t xc = x_q[i];
        in->inside[i] = (xc >= model->env_lo_q[i]) && (xc <= model->env_hi_q[i]);
        if (!in->inside[i]) {
            in->status |= TIRE_STATUS_LINK_ENVELOPE;
            xc = (xc < model->env_lo_q[i]) ? model->env_lo_q[i] : model->env_hi_q[i];
        }
        in->xc[i] = xc;
        /* The generator sized gain and shift so the envelope maps inside +-2^30. */
        int64_t d = (int64_t)xc - (int64_t)model->in_offset_q[i];
        in->inv_r[i] = ((uint32_t)1U) << 30U;
        if (model->in_warp_shift[i] > 0U) {
            const int64_t s = shift_right_round(d * (int64_t)model->in_warp_q[i], model->in_warp_shift[i]);
            d = (int64_t)asinh_q20((int32_t)s, slopes ? &in->inv_r[i] : NULL);
        }
        in->u[i] = (int32_t)shift_right_round(d * (int64_t)model->in_gain_q[i], model->in_shift[i]);
    }
}

/* One support vector in integers, for the Jacobian's sums: the differences d
 * (Q20), t = |d|^2 in Q24 (Q_T_FAR when far) and, where the kernel is not
 * zero, the weights p[o] = K alpha_jo in 2^-(alpha_frac + 2) units (|p| <
 * 2^26). The same arithmetic as tire_lssvm_kernel_sum_q. Returns whether
 * the kernel is not zero. */
static inline bool kernel_weights_q(const tire_lssvm_t *model, uint32_t j, const int32_t u[TIRE_LSSVM_IN],
                                    int32_t d[TIRE_LSSVM_IN], int32_t p[TIRE_LSSVM_OUT], uint32_t *t)
{
    const int32_t *sv = &model->sv_q[(size_t)j * TIRE_LSSVM_IN];
    uint32_t sq = 0U;
    uint32_t any = 0U;
    for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
        d[i] = u[i] - sv[i];
        add_square(d[i], &sq, &any);
    }
    *t = distance_q24(sq, any, sv, u);
    const bool live = *t < TIRE_Q_EXP_NEG_Q20_ZERO_T;
    if (live) {
        const uint32_t k = tire_exp_neg_q20(*t);
        const uint32_t k_bias_u = k << 5U; /* k 2^23 in the weights' units, <= 2^25 */
        const int32_t k_bias = (int32_t)k_bias_u;
        for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
            p[o] = (int32_t)weight_biased(k, model->alpha_q[((size_t)j * TIRE_LSSVM_OUT) + o]) - k_bias;
        }
    }
    return live;
}

/* The block's sums of biased weights to the 64-bit sums: sum[o] += s[o] - 2^5
 * ks (the bias k 2^23 of each weight, in its units). */
static void add_block_q(const uint32_t s[TIRE_LSSVM_OUT], uint32_t ks, int64_t sum[TIRE_LSSVM_OUT])
{
    const uint64_t bias_u = ((uint64_t)ks) << 5U;
    const int64_t bias = (int64_t)bias_u;
    for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
        sum[o] += (int64_t)s[o] - bias;
    }
}

/* External for tests/test_lssvm.c, which checks the unrolled loop against it. */
uint32_t tire_lssvm_kernel_sum_ref_q(const tire_lssvm_t *model, const int32_t u[TIRE_LSSVM_IN],
                                     int64_t sum[TIRE_LSSVM_OUT])
{
    uint32_t t_min = Q_T_FAR;
    for (uint32_t j0 = 0U; j0 < model->sv_count; j0 += Q_SUM_BLOCK) {
        const uint32_t end = ((model->sv_count - j0) < Q_SUM_BLOCK) ? model->sv_count : (j0 + Q_SUM_BLOCK);
        uint32_t s[TIRE_LSSVM_OUT] = {0U, 0U, 0U};
        uint32_t ks = 0U;
        for (uint32_t j = j0; j < end; j++) {
            const int32_t *sv = &model->sv_q[(size_t)j * TIRE_LSSVM_IN];
            uint32_t sq = 0U;
            uint32_t any = 0U;
            for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
                add_square(u[i] - sv[i], &sq, &any);
            }
            const uint32_t t = distance_q24(sq, any, sv, u);
            t_min = (t < t_min) ? t : t_min;
            if (t < TIRE_Q_EXP_NEG_Q20_ZERO_T) {
                const uint32_t k = tire_exp_neg_q20(t);
                ks += k;
                for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                    s[o] += weight_biased(k, model->alpha_q[((size_t)j * TIRE_LSSVM_OUT) + o]);
                }
            }
        }
        add_block_q(s, ks, sum);
    }
    return t_min;
}

/* One support vector of the integer value pass: its kernel k (0 when far),
 * added to the block's kernel sum ks and biased weight sums s; t_min
 * follows its distance. Shared by the value pass and the refresh's pass,
 * inlined into both loops. */
static inline uint32_t value_term_q(const int32_t u[TIRE_LSSVM_IN], const int32_t *sj, const int32_t *aj,
                                    uint32_t s[TIRE_LSSVM_OUT], uint32_t *ks, uint32_t *t_min)
{
    uint32_t sq = 0U;
    uint32_t any = 0U;
    for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
        add_square(u[i] - sj[i], &sq, &any);
    }
    const uint32_t t = distance_q24(sq, any, sj, u);
    uint32_t k = 0U;
    *t_min = (t < *t_min) ? t : *t_min;
    if (t < TIRE_Q_EXP_NEG_Q20_ZERO_T) {
        k = tire_exp_neg_q20(t);
        *ks += k;
        s[0] += weight_biased(k, aj[0]);
        s[1] += weight_biased(k, aj[1]);
        s[2] += weight_biased(k, aj[2]);
    }
    return k;
}

uint32_t tire_lssvm_kernel_sum_q(const tire_lssvm_t *model, const int32_t u[TIRE_LSSVM_IN], int64_t sum[TIRE_LSSVM_OUT])
{
    /* The reference loop walking the tables by pointer, with the three
     * weights written out (GCC -O2 keeps the differences' loop rolled, and
     * written out it spills registers on the M0). Blocks of 64 support
     * vectors keep the biased sums in 32 bits. */
    const int32_t *sj = model->sv_q;
    const int32_t *aj = model->alpha_q;
    uint32_t left = model->sv_count;
    uint32_t t_min = Q_T_FAR;
    while (left > 0U) {
        const uint32_t count = (left < Q_SUM_BLOCK) ? left : Q_SUM_BLOCK;
        const int32_t *const block_end = &sj[(size_t)count * TIRE_LSSVM_IN];
        uint32_t s[TIRE_LSSVM_OUT] = {0U, 0U, 0U};
        uint32_t ks = 0U;
        left -= count;
        while (sj != block_end) {
            (void)value_term_q(u, sj, aj, s, &ks, &t_min);
            sj = &sj[TIRE_LSSVM_IN];
            aj = &aj[TIRE_LSSVM_OUT];
        }
        add_block_q(s, ks, sum);
    }
    return t_min;
}

/* The value pass in integers with the step's six Jacobian sums diag over (o,
 * i) = (0, 0), (0, 3), (1, 1), (1, 4), (2, 2), (2, 5) in diag[2 o] and
 * diag[2 o + 1]: the same sums as tire_lssvm_kernel_sum_q, support vector by
 * support vector, with 64-bit products: the plain form of kernel_sum_diag_q
 * (the same sums to the bit, tests/test_lssvm.c through the two links), for
 * the float-boundary link of the cores with a long multiply, in a smaller
 * frame (the firmware's tick path, tests/target/size.sh). Integer sums:
 * exact in any order. Returns min_j t_j over the near kernels (Q24). */
static uint32_t kernel_sum_diag_wide_q(const tire_lssvm_t *model, const int32_t u[TIRE_LSSVM_IN], int64_t acc[TIRE_LSSVM_OUT],
                                  int64_t diag[DIAG_COUNT])
{
    uint32_t t_min = Q_T_FAR;
    for (uint32_t j = 0U; j < model->sv_count; j++) {
        int32_t d[TIRE_LSSVM_IN];
        int32_t p[TIRE_LSSVM_OUT];
        uint32_t t = 0U;
        const bool live = kernel_weights_q(model, j, u, d, p, &t);
        t_min = (t < t_min) ? t : t_min;
        if (live) {
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                const size_t k = (size_t)2U * o;
                acc[o] += (int64_t)p[o];
                diag[k] += (int64_t)p[o] * (int64_t)d[o];
                diag[k + 1U] += (int64_t)p[o] * (int64_t)d[3U + o];
            }
        }
    }
    return t_min;
}

/* Output o's two sums of the step's Jacobian over a block of n support
 * vectors, sum_j p_jo d_ji for i = o and 3 + o, with p_jo = K_j alpha_jo
 * (the value pass's weight; 0 where K_j is 0) and d_ji = u_i - u_ji, each
 * product from four 32-bit products: p = p_hi 2^13 + p_lo (|p| < 2^26,
 * p_lo in [0, 2^13)) and d = d_hi 2^13 + d_lo (|d| <= Q_D_MAX where K_j is
 * not 0, d_lo in [0, 2^13)) give p_hi d_hi < 2^22.3, p_hi d_lo + p_lo d_hi <
 * 2^26.1 and p_lo d_lo < 2^26, three int32 parts for 16 terms, weighted 2^26,
 * 2^13 and 1. The M0 has no long multiply: a 64-bit product is a library
 * call. */
/* One term p d of diag_block_q into its three parts (hh weighted 2^26, mid
 * 2^13, ll 1), d split as p is: d = d_hi 2^13 + d_lo. */
static inline void part_add(int32_t p_hi, uint32_t p_lo, int32_t d, int32_t *hh, int32_t *mid, int32_t *ll)
{
    const uint32_t d_top = ((uint32_t)d + Q_D_BIAS) >> Q_LO_BITS; /* the bias keeps it positive */
    const int32_t d_hi = (int32_t)d_top - Q_D_BIAS_TOP;
    const uint32_t d_lo = (uint32_t)d & Q_LO_MASK;
    const uint32_t low = p_lo * d_lo;
    *hh += p_hi * d_hi;
    *mid += (p_hi * (int32_t)d_lo) + ((int32_t)p_lo * d_hi);
    *ll += (int32_t)low;
}

static void diag_block_q(const uint32_t *k, const int32_t *sv, const int32_t *alpha, uint32_t n, int32_t u_d, int32_t u_r,
                         int64_t sum[2])
{
    int32_t d_hh = 0;
    int32_t d_mid = 0;
    int32_t d_ll = 0;
    int32_t r_hh = 0;
    int32_t r_mid = 0;
    int32_t r_ll = 0;
    for (uint32_t j = 0U; j < n; j++) {
        const uint32_t kj = k[j];
        const uint32_t k_bias = kj << 5U; /* k 2^23 in the weights' units */
        const int32_t p = (int32_t)weight_biased(kj, alpha[(size_t)j * TIRE_LSSVM_OUT]) - (int32_t)k_bias;
        const uint32_t p_top = ((uint32_t)p + Q_P_BIAS) >> Q_LO_BITS; /* the bias keeps it positive */
        const int32_t p_hi = (int32_t)p_top - Q_P_BIAS_TOP;
        const uint32_t p_lo = (uint32_t)p & Q_LO_MASK;
        const int32_t *sj = &sv[(size_t)j * TIRE_LSSVM_IN];
        part_add(p_hi, p_lo, u_d - sj[0], &d_hh, &d_mid, &d_ll);
        part_add(p_hi, p_lo, u_r - sj[3], &r_hh, &r_mid, &r_ll);
    }
    sum[0] += ((int64_t)d_hh * Q_PART0_SCALE) + ((int64_t)d_mid * Q_PART1_SCALE) + (int64_t)d_ll;
    sum[1] += ((int64_t)r_hh * Q_PART0_SCALE) + ((int64_t)r_mid * Q_PART1_SCALE) + (int64_t)r_ll;
}

/* The value pass in integers with the step's six Jacobian sums diag over (o,
 * i) = (0, 0), (0, 3), (1, 1), (1, 4), (2, 2), (2, 5) in diag[2 o] and
 * diag[2 o + 1]: the kernels and weights of tire_lssvm_kernel_sum_q, by
 * blocks of 16 support vectors, whose kernels are kept for diag_block_q.
 * Integer sums: exact in any order, the full Jacobian's (kernel_sum_full_q)
 * to the bit (tests/test_lssvm.c). Returns min_j t_j over the near kernels
 * (Q24). */
static uint32_t kernel_sum_diag_q(const tire_lssvm_t *model, const int32_t u[TIRE_LSSVM_IN], int64_t acc[TIRE_LSSVM_OUT],
                                  int64_t diag[DIAG_COUNT])
{
    const int32_t *sj = model->sv_q;
    const int32_t *aj = model->alpha_q;
    uint32_t left = model->sv_count;
    uint32_t t_min = Q_T_FAR;
    while (left > 0U) {
        const uint32_t count = (left < Q_PART_BLOCK) ? left : Q_PART_BLOCK;
        const int32_t *const block_sv = sj;
        const int32_t *const block_alpha = aj;
        const int32_t *const block_end = &sj[(size_t)count * TIRE_LSSVM_IN];
        uint32_t s[TIRE_LSSVM_OUT] = {0U, 0U, 0U};
        uint32_t ks = 0U;
        /* a zero kernel: a zero weight in diag_block_q */
        uint32_t kb[Q_PART_BLOCK] = {0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U, 0U};
        uint32_t n = 0U;
        left -= count;
        while (sj != block_end) {
            kb[n] = value_term_q(u, sj, aj, s, &ks, &t_min);
            sj = &sj[TIRE_LSSVM_IN];
            aj = &aj[TIRE_LSSVM_OUT];
            n++;
        }
        add_block_q(s, ks, acc);
        for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
            diag_block_q(kb, &block_sv[o], &block_alpha[o], count, u[o], u[3U + o], &diag[(size_t)2U * o]);
        }
    }
    return t_min;
}

/* The value pass with the full Jacobian's sums sum[o][i] += p_jo d_ji: the
 * kernels that are not zero are collected by blocks of 4 (weights and
 * differences), and each block's terms added with the sums in registers
 * (jacobian_block_q). */
static uint32_t kernel_sum_full_q(const tire_lssvm_t *model, const int32_t u[TIRE_LSSVM_IN], int64_t acc[TIRE_LSSVM_OUT],
                                  int64_t sum[TIRE_LSSVM_OUT][TIRE_LSSVM_IN])
{
    uint32_t t_min = Q_T_FAR;
    int32_t pb[Q_KERNEL_BLOCK * TIRE_LSSVM_OUT];
    int32_t db[Q_KERNEL_BLOCK * TIRE_LSSVM_IN];
    uint32_t nb = 0U;
    for (uint32_t j = 0U; j < model->sv_count; j++) {
        uint32_t t = 0U;
        const bool live =
            kernel_weights_q(model, j, u, &db[(size_t)nb * TIRE_LSSVM_IN], &pb[(size_t)nb * TIRE_LSSVM_OUT], &t);
        t_min = (t < t_min) ? t : t_min;
        if (live) {
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                acc[o] += (int64_t)pb[(nb * TIRE_LSSVM_OUT) + o];
            }
            nb++;
            if (nb == Q_KERNEL_BLOCK) {
                jacobian_block_q(pb, db, nb, sum);
                nb = 0U;
            }
        }
    }
    if (nb > 0U) {
        jacobian_block_q(pb, db, nb, sum);
    }
    return t_min;
}

/* The linear term in Q15: (sum_i u_q lin_q) >> (20 + lin_frac - 15), rounded,
 * and saturated to +-2^40 (beyond any output: the blend's products stay in
 * int64); |u_q| < 2^30 and |lin_q| < 2^23 keep the sum within 2^56. */
static int64_t linear_term_q(const tire_lssvm_t *model, const int32_t u[TIRE_LSSVM_IN], uint32_t o)
{
    int64_t s = 0;
    for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
        s += (int64_t)u[i] * (int64_t)model->lin_q[o][i];
    }
    const int32_t shift = (int32_t)model->lin_frac[o] + (int32_t)Q_LIN_SHIFT;
    const int64_t v = shift_right_round(s, (uint32_t)shift);
    return (v > Q_V_LIMIT) ? Q_V_LIMIT : ((v < -Q_V_LIMIT) ? -Q_V_LIMIT : v);
}

/* y_q from the integer sums acc (2^-alpha_frac units); returns the blend
 * weight in Q15. */
static int64_t finish_q(const tire_lssvm_t *model, const int32_t x_q[TIRE_LSSVM_IN], map_input_q_t *in,
                        const int64_t acc[TIRE_LSSVM_OUT], uint32_t t_min, int32_t y_q[TIRE_LSSVM_OUT])
{
    uint64_t t_q40 = UINT64_MAX / 4U; /* no near support vector: beyond every blend zone */
    if (t_min != Q_T_FAR) {
        t_q40 = ((uint64_t)t_min) << 16U;
    }
    const int64_t w = blend_weight_q15(t_q40, model->far_t_q);
    if (w < 32768) {
        in->status |= TIRE_STATUS_LINK_ENVELOPE;
    }
    for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
        /* acc is in 2^-(alpha_frac + 2) units, alpha_frac in [-16, 40] (generator) */
        const int32_t af = (int32_t)model->alpha_frac[o] + Q_WEIGHT_FRAC;
        int64_t v = acc[o];
        const int32_t excess = af - (int32_t)TIRE_LSSVM_Q_OUT_FRAC;
        if (excess > 0) {
            v = shift_right_round(v, (uint32_t)excess);
        } else {
            const uint32_t up = (uint32_t)(-excess);
            const uint64_t mul = ((uint64_t)1U) << up;
            v *= (int64_t)mul;
        }
        v += (int64_t)model->bias_q[o];
        v += linear_term_q(model, in->u, o);
        int64_t blended = v;
        if (w < 32768) { /* in the blend zone: the fallback's share, which is 0 near the data */
            /* fallback link on the clamped input: |x_q mul| < 2^54, result within +-2^40 */
            int64_t lin = 0;
            for (uint32_t k = 0U; k < 2U; k++) {
                lin += tire_shift_floor_q((int64_t)in->xc[o + (3U * k)] * (int64_t)model->fallback_mul[o][k],
                                         model->fallback_shift[o][k]);
            }
            /* y = w v + (1 - w) lin; |v| <= 2^41 and |lin| < 2^41 keep the products in int64 */
            blended = tire_shift_floor_q((w * v) + ((32768 - w) * lin), 15U);
        }
        for (uint32_t k = 0U; k < 2U; k++) { /* beyond the box: Table 1 slopes, as the float path */
            const uint32_t i = o + (3U * k);
            if (!in->inside[i]) {
                blended += tire_shift_floor_q(((int64_t)x_q[i] - (int64_t)in->xc[i]) * (int64_t)model->fallback_mul[o][k],
                                             model->fallback_shift[o][k]);
            }
        }
        y_q[o] = saturate_i32(blended);
    }
    return w;
}

/* J_q[o][i] (Q20.11) from the sum s = sum_j p_jo d_ji, the linear slope and
 * the blend weight w (Q15); zero where x_i is clamped. */
static int64_t map_slope_q(const tire_lssvm_t *model, const map_input_q_t *in, int64_t w, int64_t s, uint32_t o,
                           uint32_t i)
{
    /* s in 2^-(alpha_frac + 2 + 20) units: jac_mul holds 2^-(alpha_frac + 20) */
    const int64_t s20 = tire_shift_floor_q(s, 20U + (uint32_t)Q_WEIGHT_FRAC);
    int64_t jv = tire_shift_floor_q(s20 * (int64_t)model->jac_mul[o][i], model->jac_shift[o][i]) +
                 (int64_t)model->lin_jac_q[o][i];
    if (model->in_warp_shift[i] > 0U) { /* the warp's slope: jac_mul and lin_jac_q hold it at s = 0 */
        jv = (jv > Q_JV_LIMIT) ? Q_JV_LIMIT : ((jv < -Q_JV_LIMIT) ? -Q_JV_LIMIT : jv);
        jv = tire_shift_floor_q(jv * (int64_t)in->inv_r[i], 30U);
    }
    return in->inside[i] ? (int64_t)saturate_i32(tire_shift_floor_q(w * jv, 15U)) : 0;
}

/* The fallback's slope on output o's own deflection (k = 0) or rate (k = 1), Q20.11. */
static int64_t fallback_slope_q(const tire_lssvm_t *model, const map_input_q_t *in, int64_t w, uint32_t o, uint32_t k)
{
    const int64_t lin = (int64_t)model->fallback_jac_q[o][k];
    return in->inside[o + (3U * k)] ? tire_shift_floor_q((32768 - w) * lin, 15U) : lin;
}

int8_t tire_lssvm_eval_q(const tire_lssvm_t *model, const int32_t x_q[TIRE_LSSVM_IN], int32_t y_q[TIRE_LSSVM_OUT],
                         int32_t jac_q[TIRE_LSSVM_OUT][TIRE_LSSVM_IN], uint32_t *status)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((model != NULL) && (x_q != NULL) && (y_q != NULL) && (status != NULL) && (model->sv_q != NULL)) {
        map_input_q_t in;
        prepare_q(model, x_q, jac_q != NULL, &in);
        int64_t acc[TIRE_LSSVM_OUT] = {0, 0, 0};
        if (jac_q == NULL) {
            (void)finish_q(model, x_q, &in, acc, tire_lssvm_kernel_sum_q(model, in.u, acc), y_q);
        } else {
            int64_t sum[TIRE_LSSVM_OUT][TIRE_LSSVM_IN];
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
                    sum[o][i] = 0;
                }
            }
            const uint32_t t_min = kernel_sum_full_q(model, in.u, acc, sum);
            const int64_t w = finish_q(model, x_q, &in, acc, t_min, y_q);
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
                    jac_q[o][i] = saturate_i32(map_slope_q(model, &in, w, sum[o][i], o, i));
                }
                jac_q[o][o] = saturate_i32((int64_t)jac_q[o][o] + fallback_slope_q(model, &in, w, o, 0U));
                jac_q[o][3U + o] = saturate_i32((int64_t)jac_q[o][3U + o] + fallback_slope_q(model, &in, w, o, 1U));
            }
        }
        *status = in.status;
        rc = TIRE_OK;
    }
    return rc;
}

int8_t tire_lssvm_eval_diag_q(const tire_lssvm_t *model, const int32_t x_q[TIRE_LSSVM_IN], int32_t y_q[TIRE_LSSVM_OUT],
                              int32_t diag_q[TIRE_LSSVM_OUT][2], uint32_t *status)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((model != NULL) && (x_q != NULL) && (y_q != NULL) && (diag_q != NULL) && (status != NULL) &&
        (model->sv_q != NULL)) {
        map_input_q_t in;
        prepare_q(model, x_q, true, &in);
        int64_t acc[TIRE_LSSVM_OUT] = {0, 0, 0};
        int64_t diag[DIAG_COUNT] = {0, 0, 0, 0, 0, 0};
        const uint32_t t_min = kernel_sum_diag_q(model, in.u, acc, diag);
        const int64_t w = finish_q(model, x_q, &in, acc, t_min, y_q);
        for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
            const size_t k = (size_t)2U * o;
            diag_q[o][0] = saturate_i32(map_slope_q(model, &in, w, diag[k], o, o) + fallback_slope_q(model, &in, w, o, 0U));
            diag_q[o][1] =
                saturate_i32(map_slope_q(model, &in, w, diag[k + 1U], o, 3U + o) + fallback_slope_q(model, &in, w, o, 1U));
        }
        *status = in.status;
        rc = TIRE_OK;
    }
    return rc;
}

/* ----------------------------------------------------------- the link --- */

/* 2^frac for frac < 32, exact in float. */
static tire_real_t pow2_real(uint32_t frac)
{
    const uint32_t p = ((uint32_t)1U) << frac;
    return (tire_real_t)p;
}

/* Rounds x 2^frac to int32, saturating (NaN gives 0). */
static int32_t to_q(tire_real_t x, uint32_t frac)
{
    const tire_real_t scaled = x * pow2_real(frac);
    int32_t q = 0;
    if (scaled >= TIRE_R(2147483520.0)) {
        q = INT32_MAX;
    } else if (scaled <= TIRE_R(-2147483520.0)) {
        q = (int32_t)INT32_MIN;
    } else if (tire_isfinite(scaled)) {
        q = (int32_t)((scaled >= TIRE_R(0.0)) ? (scaled + TIRE_R(0.5)) : (scaled - TIRE_R(0.5)));
    } else {
        /* NaN: 0, and the envelope check below flags it */
    }
    return q;
}

static int8_t link_lssvm_q_eval(const void *context, const tire_link_state_t *state, bool with_jacobian,
                                tire_link_result_t *result)
{
    /* cppcheck-suppress misra-c2012-11.5 ; deviation D3: context is the model tire_link_lssvm_fixed() stored */
    const tire_lssvm_t *model = (const tire_lssvm_t *)context;
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((model != NULL) && (model->sv_q != NULL) && (state != NULL) && (result != NULL)) {
        int32_t x_q[TIRE_LSSVM_IN];
        bool finite = true;
        for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
            const tire_real_t x = tire_link_lssvm_input_at(state, i);
            finite = finite && tire_isfinite(x);
            x_q[i] = to_q(x, input_frac(i));
        }
        map_input_q_t in;
        prepare_q(model, x_q, with_jacobian, &in);
        if (!finite) {
            in.status |= TIRE_STATUS_LINK_ENVELOPE;
        }
        int64_t acc[TIRE_LSSVM_OUT] = {0, 0, 0};
        int64_t diag[DIAG_COUNT] = {0, 0, 0, 0, 0, 0};
        int32_t y_q[TIRE_LSSVM_OUT];
        const uint32_t t_min =
            with_jacobian ? kernel_sum_diag_wide_q(model, in.u, acc, diag) : tire_lssvm_kernel_sum_q(model, in.u, acc);
        const int64_t w = finish_q(model, x_q, &in, acc, t_min, y_q);
        /* straight into the result: no float copies on the stack */
        const tire_real_t out_lsb = TIRE_R(1.0) / pow2_real(TIRE_LSSVM_Q_OUT_FRAC);
        const tire_real_t jac_lsb = TIRE_R(1.0) / pow2_real(TIRE_LSSVM_Q_JAC_FRAC);
        for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
            result->force[o] = (tire_real_t)y_q[o] * out_lsb;
            if (with_jacobian) {
                const size_t k = (size_t)2U * o;
                const int32_t stiffness =
                    saturate_i32(map_slope_q(model, &in, w, diag[k], o, o) + fallback_slope_q(model, &in, w, o, 0U));
                const int32_t damping = saturate_i32(map_slope_q(model, &in, w, diag[k + 1U], o, 3U + o) +
                                                     fallback_slope_q(model, &in, w, o, 1U));
                tire_link_lssvm_slopes(model, (tire_real_t)stiffness * jac_lsb, (tire_real_t)damping * jac_lsb, o, result);
            }
        }
        result->status = in.status;
        rc = TIRE_OK;
    }
    return rc;
}

/* Ranges of tire-train's fixed-point tables (tools/train/tire-train.c: mantissas
 * below 2^23, alpha_frac from the alpha magnitudes) that eval_q relies on:
 * with k <= 2^30, |k alpha_q| < 2^53, so the weight fits int32 after the Q30
 * shift; shifts stay within int64. */
#define Q_ALPHA_LIMIT 8388608L /* 2^23 */
#define Q_ALPHA_FRAC_MIN (-16)
#define Q_ALPHA_FRAC_MAX 40
#define Q_SHIFT_MAX 62U

static bool shift_ok(uint32_t s)
{
    return (s >= 1U) && (s <= Q_SHIFT_MAX);
}

int8_t tire_lssvm_check_q(const tire_lssvm_t *model)
{
    bool ok = (model != NULL) && (model->sv_q != NULL) && (model->alpha_q != NULL) && (model->sv_count > 0U);
    for (uint32_t k = 0U; ok && (k < (model->sv_count * TIRE_LSSVM_OUT)); k++) {
        const int32_t a = model->alpha_q[k];
        ok = (a < Q_ALPHA_LIMIT) && (a > -Q_ALPHA_LIMIT);
    }
    for (uint32_t o = 0U; ok && (o < TIRE_LSSVM_OUT); o++) {
        ok = ((int32_t)model->alpha_frac[o] >= Q_ALPHA_FRAC_MIN) && ((int32_t)model->alpha_frac[o] <= Q_ALPHA_FRAC_MAX) &&
             ((int32_t)model->lin_frac[o] >= Q_LIN_FRAC_MIN) && ((int32_t)model->lin_frac[o] <= Q_LIN_FRAC_MAX) &&
             shift_ok(model->fallback_shift[o][0]) && shift_ok(model->fallback_shift[o][1]);
        for (uint32_t i = 0U; ok && (i < TIRE_LSSVM_IN); i++) {
            ok = shift_ok(model->jac_shift[o][i]) && (model->lin_q[o][i] < Q_ALPHA_LIMIT) &&
                 (model->lin_q[o][i] > -Q_ALPHA_LIMIT);
        }
    }
    for (uint32_t i = 0U; ok && (i < TIRE_LSSVM_IN); i++) {
        ok = shift_ok(model->in_shift[i]) && (model->in_warp_shift[i] <= Q_SHIFT_MAX);
        if (ok && (model->in_warp_shift[i] > 0U)) { /* |s| <= 2000 over the box, asinh_q20's range */
            const int64_t m = model->in_warp_q[i];
            const int64_t lo = ((int64_t)model->env_lo_q[i] - (int64_t)model->in_offset_q[i]) * m;
            const int64_t hi = ((int64_t)model->env_hi_q[i] - (int64_t)model->in_offset_q[i]) * m;
            ok = (m > 0) && (m < Q_ALPHA_LIMIT) &&
                 (tire_shift_floor_q(hi, model->in_warp_shift[i]) <= Q_S_LIMIT) &&
                 (tire_shift_floor_q(lo, model->in_warp_shift[i]) >= -Q_S_LIMIT);
        }
    }
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model != NULL) {
        rc = ok ? TIRE_OK : TIRE_ERR_CONFIG;
    }
    return rc;
}

tire_link_t tire_link_lssvm_fixed(const tire_lssvm_t *model)
{
    const tire_link_t link = {link_lssvm_q_eval, model};
    return link;
}

