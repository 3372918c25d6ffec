/* SPDX-License-Identifier: MIT */
/*
 * tire_terrain_q.c - contact arc, stresses and their quadrature in integer
 * fixed point (tire_terrain_q.h, docs/fixed-point.md).
 *
 * The algorithm is tire_terrain.c's: theta = end + (theta_m - end) u^2 on
 * each sub-arc with the 8 Gauss-Legendre nodes in u, and the rear node of
 * parameter u taking the normal stress of the front node of the same u (its
 * Wong-Reece equivalent angle).
 *
 * Stresses are carried in a unit of k R^n 2^-e chosen per evaluation (e in
 * [-5, 30]): the largest normal stress, (1 - cos theta_1)^n k R^n, is then
 * between 1/2 and 1 unit and the cohesion at most 1/4, so the stresses use
 * the full width of their formats at any sinkage; e comes back in the
 * final gains. Formats of the intermediate values:
 *   angles, spans, offsets       Q29
 *   node weights w               Q29 (the weights of an arc add up to its span <= pi)
 *   sigma                        Q30 in [0, 1] units
 *   tau_max = c + sigma tan phi  Q30, below 2 units (c <= 1/4, tan phi <= tan 60 deg)
 *   j / R                        Q28 in [-4, pi]
 *   D = tau_max e^(-|j|/K) arc   Q29, below 4 units (d tau / d s = (R / K) D)
 *   sums of w tau, w sigma, w D (times cos, sin or 1): Q27, |sum| <= pi 4 < 16
 * so no sum can overflow; only the final gains (to N and N m) saturate.
 */
#include "soil/tire_terrain_q.h"

#include <stddef.h>

/* Gauss-Legendre with 8 nodes (the float quadrature's): the tables are in
 * tire_terrain_forces_q. */
#define Q_NODES 8U

/* The sums' format (file comment). */
#define Q_SUM_FRAC 27

/* The largest stress scale exponent: 2^30 times finer than k R^n. */
#define Q_SCALE_EXP_MAX 30

/* Below this width a sub-arc is skipped, as in the float quadrature: 1e-6
 * rad in Q29. */
#define Q_ARC_MIN 537U

#define Q_LOG2E_Q31 3098164009U /* log2(e) 2^31 */

/* Setup ranges (tire_terrain_q.h) in their Q formats. */
#define Q_RADIUS_MIN 6710886   /* 0.05 m in Q27 */
#define Q_LENGTH_MAX 671088640 /* 5 m */
#define Q_WIDTH_MIN 1342177    /* 0.01 m */
#define Q_1E6_Q8 256000000   /* 1e6 in Q8: cohesion (Pa) and damping (N s/m) at most */
#define Q_TAN_PHI_MAX 1859775393 /* tan 60 deg in Q30 */
#define Q_SHEAR_MODULUS_MIN 107374 /* 1e-4 m in Q30 */
#define Q_COHESION_REL_MAX 0x40000000U /* 4 in Q28 */

/* ------------------------------------------------------------ setup --- */

/* p 2^frac truncated, for p 2^frac < 2^63. */
static uint64_t pf_to_u64(tire_pf_q_t p, int32_t frac)
{
    const int32_t up = p.e + frac;
    uint64_t v = p.m;
    if (up >= 0) {
        v <<= (uint32_t)up;
    } else {
        v = (up <= -32) ? 0U : (v >> (uint32_t)(-up));
    }
    return v;
}

/* p in Q(frac) rounded, if at most limit (< 2^31); false otherwise. */
static bool pf_to_q(tire_pf_q_t p, int32_t frac, uint32_t limit, uint32_t *q)
{
    const int32_t down = -(p.e + frac); /* value 2^frac = m 2^-down */
    uint32_t v = 0U;
    bool ok = true;
    if ((p.m == 0U) || (down >= 33)) {
        v = 0U;
    } else if (down <= 0) {
        ok = false; /* at least m >= 2^31 */
    } else {
        const uint32_t sh = (uint32_t)down;
        const uint32_t below = sh - 1U;
        const uint64_t half = (uint64_t)1U << below;
        const uint64_t rounded = ((uint64_t)p.m + half) >> sh;
        v = (uint32_t)rounded;
    }
    if (v > limit) {
        ok = false;
    }
    *q = v;
    return ok;
}

/* 2^y for y in Q24 (signed, |y| < 64): y = k + f with f in [0, 1),
 * 2^y = 2^(k + 1) 2^-(1 - f). */
static tire_pf_q_t pf_exp2(int32_t y_q24)
{
    const uint32_t biased = (uint32_t)y_q24 + 0x40000000U; /* y + 64 > 0 */
    const uint32_t k_biased = biased >> 24U;
    const int32_t k = (int32_t)k_biased - 64;
    const uint32_t f = biased & 0xFFFFFFU;
    const uint32_t v = tire_exp2_neg_q(0x1000000U - f); /* 2^-(1 - f) in Q30, (0.5, 1] */
    return tire_pf_make_q(v, (k + 1) - 30);
}

int8_t tire_terrain_setup_q(const tire_wheel_q_t *wheel, const tire_soil_q_t *soil, tire_terrain_q_t *terrain)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((wheel != NULL) && (soil != NULL) && (terrain != NULL)) {
        rc = TIRE_ERR_CONFIG;
        const bool ranges = tire_within_q(wheel->radius_q27, Q_RADIUS_MIN, Q_LENGTH_MAX - 1) &&
                            tire_within_q(wheel->width_q27, Q_WIDTH_MIN, Q_LENGTH_MAX - 1) &&
                            tire_within_q(soil->exponent_n_q30, 1, INT32_MAX) &&
                            tire_within_q(soil->cohesion_q8, 0, Q_1E6_Q8) &&
                            tire_within_q(soil->tan_phi_q30, 0, Q_TAN_PHI_MAX) &&
                            tire_within_q(soil->shear_modulus_q30, Q_SHEAR_MODULUS_MIN, (int32_t)TIRE_Q_ONE) &&
                            tire_within_q(soil->c1_q30, 0, (int32_t)TIRE_Q_ONE) &&
                            tire_within_q(soil->c2_q30, -(int32_t)TIRE_Q_ONE, (int32_t)TIRE_Q_ONE) &&
                            tire_within_q(soil->rebound_q30, 0, (int32_t)TIRE_Q_ONE) &&
                            tire_within_q(soil->damping_q8, 0, Q_1E6_Q8);
        /* k = k_c / b + k_phi in Q4 (N/m^(n+2)): |k_c / b| < 2^31 / 0.01 < 2^38 */
        int64_t k_q4 = 0;
        const tire_pf_q_t r = tire_pf_make_q((uint64_t)(uint32_t)wheel->radius_q27, -27);
        const tire_pf_q_t b = tire_pf_make_q((uint64_t)(uint32_t)wheel->width_q27, -27);
        if (ranges) {
            const uint64_t kc_b = pf_to_u64(tire_pf_div_q(tire_pf_make_q(tire_abs_q(soil->k_c), 0), b), 4);
            k_q4 = ((soil->k_c < 0) ? -(int64_t)kc_b : (int64_t)kc_b) + ((int64_t)soil->k_phi * 16);
        }
        if (k_q4 > 0) {
            const tire_pf_q_t shear_k = tire_pf_make_q((uint64_t)(uint32_t)soil->shear_modulus_q30, -30);
            /* R^n = 2^(n log2 R) */
            const int32_t log2_r = tire_log2_q((uint32_t)wheel->radius_q27, TIRE_Q_LENGTH_FRAC); /* Q26, [-4.4, 2.4] */
            const uint32_t n_log_mag = tire_umulhi_q(tire_abs_q(log2_r), (uint32_t)soil->exponent_n_q30); /* Q24 */
            const int32_t n_log = (log2_r < 0) ? -(int32_t)n_log_mag : (int32_t)n_log_mag;
            const tire_pf_q_t stress_ref = tire_pf_mul_q(tire_pf_make_q((uint64_t)k_q4, -4), pf_exp2(n_log)); /* k R^n, Pa */
            uint32_t cohesion_rel = 0U;
            const bool cohesion_ok = pf_to_q(tire_pf_div_q(tire_pf_make_q((uint64_t)(uint32_t)soil->cohesion_q8, -8), stress_ref),
                                             28, Q_COHESION_REL_MAX, &cohesion_rel);
            if (cohesion_ok) {
                const tire_pf_q_t one = tire_pf_make_q(1U, 0);
                const tire_pf_q_t r_over_k = tire_pf_div_q(r, shear_k);
                const tire_pf_q_t rb_stress = tire_pf_mul_q(tire_pf_mul_q(r, b), stress_ref);
                const tire_pf_q_t r2b_stress = tire_pf_mul_q(rb_stress, r);
                terrain->radius_q27 = wheel->radius_q27;
                terrain->inv_radius = tire_pf_gain_q(tire_pf_div_q(one, r), 27, 30);
                terrain->exponent_n_q30 = (uint32_t)soil->exponent_n_q30;
                terrain->tan_phi_q31 = (uint32_t)soil->tan_phi_q30 << 1U;
                terrain->cohesion_rel_q28 = cohesion_rel;
                terrain->c1_q30 = soil->c1_q30;
                terrain->c2_q30 = soil->c2_q30;
                terrain->rebound_q30 = (uint32_t)soil->rebound_q30;
                terrain->shear_rate = tire_pf_gain_q(tire_pf_mul_q(r_over_k, tire_pf_make_q(Q_LOG2E_Q31, -31)), 28, 24);
                terrain->force = tire_pf_gain_q(rb_stress, Q_SUM_FRAC, (int32_t)TIRE_Q_FORCE_FRAC);
                terrain->moment = tire_pf_gain_q(r2b_stress, Q_SUM_FRAC, (int32_t)TIRE_Q_FORCE_FRAC);
                terrain->dforce = tire_pf_gain_q(tire_pf_mul_q(rb_stress, r_over_k), Q_SUM_FRAC, (int32_t)TIRE_Q_DSLIP_FRAC);
                terrain->dmoment = tire_pf_gain_q(tire_pf_mul_q(r2b_stress, r_over_k), Q_SUM_FRAC, (int32_t)TIRE_Q_DSLIP_FRAC);
                rc = TIRE_OK;
            }
        }
    }
    return rc;
}

/* ------------------------------------------------------- quadrature --- */

/* The contact arc of one evaluation, and its stress scale: stresses are
 * carried in units of k R^n 2^-e, with e chosen per evaluation so that the
 * largest normal stress, (1 - cos theta_1)^n k R^n, is in [1/2, 1] of the
 * unit (at most 2^30 times finer than k R^n) and cohesion at most 1/4 of it. */
typedef struct {
    int32_t theta1_q29;
    int32_t theta2_q29;
    int32_t thetam_q29;
    uint32_t sin_theta1_q30;
    uint32_t cos_theta1_q30;
    uint32_t one_minus_slip_q30; /* [0, 2] */
    int32_t scale_exp;           /* e, in [-5, 30] */
    uint32_t cohesion_q30;       /* c / (k R^n 2^-e), at most 1/4 */
} contact_q_t;

/* Running sums, Q27 (formats in the file comment). */
typedef struct {
    int32_t fx;
    int32_t fz;
    int32_t moment;
    int32_t resistance;
    int32_t dfx;
    int32_t dfz;
    int32_t dmoment;
} sums_q_t;

/* x g for a magnitude x, at most limit (the gains of the exponent: beyond
 * limit the result is exactly what the limit gives). */
static uint32_t gain_clamped(uint32_t x, tire_gain_q_t g, uint32_t limit)
{
    uint32_t p = tire_umulhi_q(x, g.mant);
    if (g.shift >= 0) {
        const uint32_t s = (uint32_t)g.shift;
        if ((s >= 32U) || (p > (limit >> s))) {
            p = limit;
        } else {
            p <<= s;
        }
    } else {
        const uint32_t s = (uint32_t)(-g.shift);
        p = (s >= 32U) ? 0U : (p >> s);
    }
    return (p > limit) ? limit : p;
}


/* x 2^e for a magnitude x and e in [-31, 31], where the result fits. */
static uint32_t scale_by(uint32_t x, int32_t e)
{
    uint32_t r = 0U;
    if (e >= 0) {
        r = x << (uint32_t)e;
    } else if (e > -32) {
        r = x >> (uint32_t)(-e);
    } else {
        /* below the last bit */
    }
    return r;
}

/* sin or cos (Q30, |v| <= 1) as a Q16 factor magnitude in [0, 2^16]. */
static uint32_t factor_q16(int32_t v_q30)
{
    return (tire_abs_q(v_q30) + 0x2000U) >> 14U;
}

static int32_t with_sign(uint32_t magnitude, bool negative)
{
    const int32_t v = (int32_t)magnitude; /* below 2^31 where used (the bounds above) */
    return negative ? -v : v;
}

/* One node: sin and cos of its angle theta, its weight w (Q29), the normal
 * stress sigma (Q30, in the evaluation's unit) and theta_1 - theta (Q29). */
static void add_node_q(const tire_terrain_q_t *t, const contact_q_t *c, int32_t sin_q30, int32_t cos_q30,
                     uint32_t w_q29, uint32_t sigma_q30, uint32_t back_q29, bool partials, sums_q_t *sum)
{
    /* arc = sin theta_1 - sin theta >= 0 (theta <= theta_1 <= pi/2), Q30 in [0, 2] */
    const uint32_t s1 = c->sin_theta1_q30;
    const uint32_t sv = (uint32_t)sin_q30;
    uint32_t arc_q30 = 0U;
    if ((int32_t)s1 > sin_q30) {
        arc_q30 = s1 - sv;
    }
    /* j / R = (theta_1 - theta) - (1 - s) arc, Q28 */
    const uint32_t slip_arc_q28 = tire_umulhi_q(c->one_minus_slip_q30, arc_q30);
    const uint32_t back_q28 = (back_q29 + 1U) >> 1U;
    const bool j_negative = slip_arc_q28 > back_q28;
    uint32_t j_mag_q28 = back_q28 - slip_arc_q28;
    if (j_negative) {
        j_mag_q28 = slip_arc_q28 - back_q28;
    }
    /* e^(-|j| / K) = 2^-(|j|/R R log2(e) / K) */
    const uint32_t decay_q30 = tire_exp2_neg_fine_q(gain_clamped(j_mag_q28, t->shear_rate, TIRE_Q_EXP2_ZERO_Y));
    /* tau_max = c + sigma tan phi < 2, tau = tau_max (1 - decay) sign(j), and
     * D = tau_max decay arc < 4 for d tau / d s = (R / K) D (either sign of j) */
    const uint32_t tau_max_q30 = c->cohesion_q30 + tire_umulhi_q(sigma_q30 << 1U, t->tan_phi_q31);
    /* 1 - decay is exact, so tau keeps its relative precision where j is small */
    const uint32_t tau_q30 = tire_umulhi_q(tau_max_q30 << 1U, (TIRE_Q_ONE - decay_q30) << 1U);
    /* the terms in Q27, rounded: truncation's bias, added over 16 nodes,
     * would dominate the error in M_g */
    const uint32_t w_sigma = tire_umulhi_round_q(w_q29, sigma_q30);
    const uint32_t w_tau = tire_umulhi_round_q(w_q29, tau_q30);
    const uint32_t cf = factor_q16(cos_q30); /* cos >= 0 on the arc */
    const uint32_t sf = factor_q16(sin_q30);
    const bool s_negative = sin_q30 < 0;
    const int32_t w_sigma_sin = with_sign(tire_umul16_round_q(w_sigma, sf), s_negative);
    /* fx += w (tau cos - sigma sin), fz += w (sigma cos + tau sin) */
    sum->fx += with_sign(tire_umul16_round_q(w_tau, cf), j_negative) - w_sigma_sin;
    sum->fz += (int32_t)tire_umul16_round_q(w_sigma, cf) +
               with_sign(tire_umul16_round_q(w_tau, sf), j_negative != s_negative);
    sum->moment += with_sign(w_tau, j_negative);
    sum->resistance += w_sigma_sin;
    if (partials) { /* the step matrix's refresh only: a third of the node's products */
        const uint32_t tau_decay_q30 = tire_umulhi_q(tau_max_q30 << 1U, decay_q30 << 1U);
        const uint32_t d_q29 = tire_umulhi_q(tau_decay_q30 << 1U, arc_q30);
        const uint32_t w_d = tire_umulhi_round_q(w_q29 << 1U, d_q29);
        sum->dfx += (int32_t)tire_umul16_round_q(w_d, cf);
        sum->dfz += with_sign(tire_umul16_round_q(w_d, sf), s_negative);
        sum->dmoment += (int32_t)w_d;
    }
}

static void setup_contact(const tire_terrain_q_t *t, int32_t sinkage_q27, int32_t slip_q30, contact_q_t *c)
{
    const int32_t h = (sinkage_q27 < t->radius_q27) ? sinkage_q27 : t->radius_q27;
    bool unused = false; /* h / R <= 1: the gain cannot saturate */
    int32_t rho = tire_gain_apply_q(h, t->inv_radius, &unused);
    rho = (rho > (int32_t)TIRE_Q_ONE) ? (int32_t)TIRE_Q_ONE : rho;
    c->theta1_q29 = tire_acos_q((int32_t)TIRE_Q_ONE - rho);
    c->theta2_q29 = 0;
    if (t->rebound_q30 > 0U) {
        const uint32_t lambda_rho = tire_umulhi_q(t->rebound_q30 << 1U, (uint32_t)rho << 1U); /* Q30 */
        c->theta2_q29 = -tire_acos_q((int32_t)TIRE_Q_ONE - (int32_t)lambda_rho);
    }
    int32_t s = slip_q30;
    s = (s > (int32_t)TIRE_Q_ONE) ? (int32_t)TIRE_Q_ONE : s;
    s = (s < -(int32_t)TIRE_Q_ONE) ? -(int32_t)TIRE_Q_ONE : s;
    c->one_minus_slip_q30 = TIRE_Q_ONE - (uint32_t)s;
    /* theta_m = (c1 + c2 s) theta_1, clamped into [theta_2, theta_1] */
    const uint32_t c2s_q29 = tire_umulhi_q(tire_abs_q(t->c2_q30) << 1U, tire_abs_q(s) << 1U) >> 1U;
    const int32_t c2s = (int32_t)with_sign(c2s_q29, (t->c2_q30 < 0) != (s < 0));
    const int32_t a_q29 = (t->c1_q30 / 2) + c2s; /* c1 + c2 s in [-1, 2] */
    /* Q29 a times theta_1 in Q31 gives Q28 */
    const uint32_t tm_q28 = tire_umulhi_q(tire_abs_q(a_q29), (uint32_t)c->theta1_q29 << 2U);
    int32_t tm = (int32_t)with_sign(tm_q28 << 1U, a_q29 < 0);
    tm = (tm > c->theta1_q29) ? c->theta1_q29 : tm;
    tm = (tm < c->theta2_q29) ? c->theta2_q29 : tm;
    c->thetam_q29 = tm;
    int32_t s1 = 0;
    int32_t c1 = 0;
    tire_sincos_q(c->theta1_q29, &s1, &c1);
    c->sin_theta1_q30 = (uint32_t)s1;
    c->cos_theta1_q30 = (uint32_t)c1;
    /* the stress unit: e from the largest normal stress and the cohesion */
    const uint32_t sigma_max = tire_pow_unit_q(TIRE_Q_ONE - c->cos_theta1_q30, t->exponent_n_q30);
    int32_t e = Q_SCALE_EXP_MAX;
    if (sigma_max > 0U) {
        e = (int32_t)tire_leading_zeros_q(sigma_max) - 2; /* sigma_max 2^e in [2^29, 2^30] */
    }
    if (t->cohesion_rel_q28 > 0U) {
        const int32_t e_c = (int32_t)tire_leading_zeros_q(t->cohesion_rel_q28) - 6; /* c 2^e <= 1/4 */
        e = (e_c < e) ? e_c : e;
    }
    e = (e > Q_SCALE_EXP_MAX) ? Q_SCALE_EXP_MAX : e;
    c->scale_exp = e;
    c->cohesion_q30 = scale_by(t->cohesion_rel_q28, e + 2);
}

void tire_terrain_forces_q(const tire_terrain_q_t *terrain, int32_t sinkage_q27, int32_t slip_q30, bool partials,
                           tire_terrain_q_forces_t *forces)
{
    /* Gauss-Legendre with 8 nodes x_i on [-1, 1] (the float quadrature's),
     * in tire_terrain.c's node order 2i + side (x = +x_i, then -x_i):
     * u = (1 + x) / 2, u^2 in Q32, and w_i u in Q32 (d theta = 2 span u du,
     * du = dx / 2; the w_i u add up to 1). */
    static const uint32_t node_u2_q32[Q_NODES] = {1503794272U, 715948481U, 2498864730U, 241720216U,
                                                  3466049808U, 44393342U,  4126106707U, 1693179U};
    static const uint32_t node_wu_q32[Q_NODES] = {921726940U, 635988048U, 1027720510U, 319639275U,
                                                  858015387U, 97103883U,  426140799U,  8632454U};
    sums_q_t sum = {0, 0, 0, 0, 0, 0, 0};
    int32_t e = 0;
    if (sinkage_q27 > 0) {
        contact_q_t c;
        setup_contact(terrain, sinkage_q27, slip_q30, &c);
        e = c.scale_exp;
        /* front arc [theta_m, theta_1]: theta = theta_1 - span u^2; rear arc
         * [theta_2, theta_m]: theta = theta_2 + span u^2, with the normal
         * stress of the front node of the same u. One loop over both, so that
         * add_node_q is inlined once. */
        const int32_t front_q29 = c.theta1_q29 - c.thetam_q29;
        const int32_t rear_q29 = c.thetam_q29 - c.theta2_q29;
        const int32_t total_q29 = c.theta1_q29 - c.theta2_q29;
        const uint32_t span_f = (uint32_t)front_q29; /* Q29, >= 0 */
        const uint32_t span_r = (uint32_t)rear_q29;
        const uint32_t total = (uint32_t)total_q29;
        const bool front_wide = span_f > Q_ARC_MIN;
        const bool rear_wide = span_r > Q_ARC_MIN;
        uint32_t sigma[Q_NODES];
        for (uint32_t k = 0U; k < (2U * Q_NODES); k++) {
            const bool on_front = k < Q_NODES;
            const uint32_t i = on_front ? k : (k - Q_NODES);
            const uint32_t span = on_front ? span_f : span_r;
            if (on_front || rear_wide) {
                const uint32_t offset = (tire_umulhi_q(span << 1U, node_u2_q32[i]) + 1U) >> 1U; /* Q29 */
                const int32_t theta = on_front ? (c.theta1_q29 - (int32_t)offset) : (c.theta2_q29 + (int32_t)offset);
                int32_t s = 0;
                int32_t co = 0;
                tire_sincos_q(theta, &s, &co);
                if (on_front) {
                    /* sigma = (cos theta - cos theta_1)^n (k R^n), the base clamped at 0 */
                    const uint32_t base = (co > (int32_t)c.cos_theta1_q30) ? ((uint32_t)co - c.cos_theta1_q30) : 0U;
                    const uint32_t sigma_unit = scale_by(tire_pow_unit_q(base, terrain->exponent_n_q30), e);
                    sigma[i] = (sigma_unit > TIRE_Q_ONE) ? TIRE_Q_ONE : sigma_unit;
                }
                if (!on_front || front_wide) {
                    const uint32_t back = on_front ? offset : (total - offset); /* theta_1 - theta */
                    add_node_q(terrain, &c, s, co, tire_umulhi_q(span, node_wu_q32[i]), sigma[i], back, partials, &sum);
                }
            }
        }
    }
    bool sat = false;
    forces->fx_q15 = tire_gain_apply_shifted_q(sum.fx, terrain->force, -e, &sat);
    forces->fz_q15 = tire_gain_apply_shifted_q(sum.fz, terrain->force, -e, &sat);
    forces->resistance_q15 = tire_gain_apply_shifted_q(sum.resistance, terrain->force, -e, &sat);
    forces->moment_q15 = tire_gain_apply_shifted_q(sum.moment, terrain->moment, -e, &sat);
    forces->dfx_dslip_q11 = tire_gain_apply_shifted_q(sum.dfx, terrain->dforce, -e, &sat);
    forces->dfz_dslip_q11 = tire_gain_apply_shifted_q(sum.dfz, terrain->dforce, -e, &sat);
    forces->dmoment_dslip_q11 = tire_gain_apply_shifted_q(sum.dmoment, terrain->dmoment, -e, &sat);
    forces->saturated = sat;
}
