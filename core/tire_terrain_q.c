/*
 * tire_terrain_q.c - contact arc, stresses and their quadrature in integer
 * fixed point (tire_terrain_q.h, docs/fixed-point.md).
 *
 * The algorithm is tire_terrain.c's: theta = end + (theta_m - end) u^2 on
 * each sub-arc with the 8 Gauss-Legendre nodes in u, and the rear node of
 * parameter u taking the normal stress of the front node of the same u (its
 * Wong-Reece equivalent angle). Formats of the intermediate values:
 *   angles, spans, offsets     Q29 (Q30 where an operand needs the bit)
 *   node weights w             Q30 (sum over an arc = its span <= pi)
 *   sigma / (k R^n)            Q30 in [0, 1]; Q28 in the sums
 *   tau / (k R^n), tau_max     Q28, below 5.8 (c / kR^n <= 4, tan phi <= 1.74)
 *   j / R                      Q28 in [-4, pi]
 *   D = tau_max e^(-|j|/K) arc Q27, below 11.6 (d tau / d s = k R^n R / K D)
 *   sums of w (tau, sigma) (cos, sin, 1)   Q26: |sum| <= pi (5.8 + 1) < 32
 *   sums of w D (cos, sin, 1)              Q25: |sum| <= pi 11.6 < 64
 * so no sum can overflow; only the final gains (to N and N m) saturate.
 */
#include "tire_terrain_q.h"

#include <stddef.h>

/* Gauss-Legendre with 8 nodes (the float quadrature's): the tables are in
 * tire_terrain_q_forces. */
#define Q_NODES 8U

/* Below this width a sub-arc is skipped, as in the float quadrature: 1e-6
 * rad in Q29. */
#define Q_ARC_MIN 537U

#define Q_LOG2E_Q31 3098164009U /* log2(e) 2^31 */
/* y beyond which 2^-y is 0 in Q30 (tire_q_exp2_neg): 31.5 in Q24 */
#define Q_EXP_ZERO_Y 0x1F800000U

/* Setup ranges (tire_terrain_q.h) in their Q formats. */
#define Q_RADIUS_MIN 6710886   /* 0.05 m in Q27 */
#define Q_LENGTH_MAX 671088640 /* 5 m */
#define Q_WIDTH_MIN 1342177    /* 0.01 m */
#define Q_COHESION_MAX 256000000 /* 1e6 Pa in Q8 */
#define Q_TAN_PHI_MAX 1859775393 /* tan 60 deg in Q30 */
#define Q_SHEAR_MODULUS_MIN 107374 /* 1e-4 m in Q30 */
#define Q_COHESION_REL_MAX 0x40000000U /* 4 in Q28 */

/* ------------------------------------------------------------ setup --- */

/* A positive real m 2^e with m in [2^31, 2^32), or m = 0 for zero: the
 * setup's intermediate values span 2^-40 .. 2^60. Truncating arithmetic,
 * relative error below 2^-31 per operation. */
typedef struct {
    uint32_t m;
    int32_t e;
} pf_t;

static pf_t pf_make(uint64_t v, int32_t e)
{
    pf_t r = {0U, 0};
    if (v != 0U) {
        uint64_t x = v;
        int32_t ex = e;
        while (x > 0xFFFFFFFFU) {
            x >>= 1U;
            ex++;
        }
        while (x < 0x80000000U) {
            x <<= 1U;
            ex--;
        }
        r.m = (uint32_t)x;
        r.e = ex;
    }
    return r;
}

static pf_t pf_mul(pf_t a, pf_t b)
{
    return pf_make(tire_q_umulhi_round(a.m, b.m), (a.e + b.e) + 32);
}

/* a / b for b != 0: (a.m 2^31) / b.m is below 2^32. */
static pf_t pf_div(pf_t a, pf_t b)
{
    return pf_make(tire_q_udiv((uint64_t)a.m << 31U, b.m), (a.e - b.e) - 31);
}

/* p 2^frac truncated, for p 2^frac < 2^63. */
static uint64_t pf_to_u64(pf_t p, int32_t frac)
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

/* The gain that multiplies a Q(in) value by p into Q(out). */
static tire_q_gain_t pf_gain(pf_t p, int32_t in_frac, int32_t out_frac)
{
    const tire_q_gain_t g = {p.m, ((32 + p.e) + out_frac) - in_frac};
    return g;
}

/* p in Q(frac) rounded, if at most limit (< 2^31); false otherwise. */
static bool pf_to_q(pf_t p, int32_t frac, uint32_t limit, uint32_t *q)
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
static pf_t pf_exp2(int32_t y_q24)
{
    const uint32_t biased = (uint32_t)y_q24 + 0x40000000U; /* y + 64 > 0 */
    const uint32_t k_biased = biased >> 24U;
    const int32_t k = (int32_t)k_biased - 64;
    const uint32_t f = biased & 0xFFFFFFU;
    const uint32_t v = tire_q_exp2_neg(0x1000000U - f); /* 2^-(1 - f) in Q30, (0.5, 1] */
    return pf_make(v, (k + 1) - 30);
}

static bool within(int32_t v, int32_t lo, int32_t hi)
{
    return (v >= lo) && (v <= hi);
}

int8_t tire_terrain_q_setup(const tire_wheel_q_t *wheel, const tire_soil_q_t *soil, tire_terrain_q_t *terrain)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((wheel != NULL) && (soil != NULL) && (terrain != NULL)) {
        rc = TIRE_ERR_CONFIG;
        const bool ranges = within(wheel->radius_q27, Q_RADIUS_MIN, Q_LENGTH_MAX - 1) &&
                            within(wheel->width_q27, Q_WIDTH_MIN, Q_LENGTH_MAX - 1) &&
                            within(soil->exponent_n_q30, 1, INT32_MAX) &&
                            within(soil->cohesion_q8, 0, Q_COHESION_MAX) &&
                            within(soil->tan_phi_q30, 0, Q_TAN_PHI_MAX) &&
                            within(soil->shear_modulus_q30, Q_SHEAR_MODULUS_MIN, (int32_t)TIRE_Q_ONE) &&
                            within(soil->c1_q30, 0, (int32_t)TIRE_Q_ONE) &&
                            within(soil->c2_q30, -(int32_t)TIRE_Q_ONE, (int32_t)TIRE_Q_ONE) &&
                            within(soil->rebound_q30, 0, (int32_t)TIRE_Q_ONE) &&
                            within(soil->damping_q8, 0, Q_COHESION_MAX);
        /* k = k_c / b + k_phi in Q4 (N/m^(n+2)): |k_c / b| < 2^31 / 0.01 < 2^38 */
        int64_t k_q4 = 0;
        const pf_t r = pf_make((uint64_t)(uint32_t)wheel->radius_q27, -27);
        const pf_t b = pf_make((uint64_t)(uint32_t)wheel->width_q27, -27);
        if (ranges) {
            const uint64_t kc_b = pf_to_u64(pf_div(pf_make(tire_q_abs(soil->k_c), 0), b), 4);
            k_q4 = ((soil->k_c < 0) ? -(int64_t)kc_b : (int64_t)kc_b) + ((int64_t)soil->k_phi * 16);
        }
        if (k_q4 > 0) {
            const pf_t shear_k = pf_make((uint64_t)(uint32_t)soil->shear_modulus_q30, -30);
            /* R^n = 2^(n log2 R) */
            const int32_t log2_r = tire_q_log2((uint32_t)wheel->radius_q27, TIRE_Q_LENGTH_FRAC); /* Q26, [-4.4, 2.4] */
            const uint32_t n_log_mag = tire_q_umulhi(tire_q_abs(log2_r), (uint32_t)soil->exponent_n_q30); /* Q24 */
            const int32_t n_log = (log2_r < 0) ? -(int32_t)n_log_mag : (int32_t)n_log_mag;
            const pf_t stress_ref = pf_mul(pf_make((uint64_t)k_q4, -4), pf_exp2(n_log)); /* k R^n, Pa */
            uint32_t cohesion_rel = 0U;
            const bool cohesion_ok = pf_to_q(pf_div(pf_make((uint64_t)(uint32_t)soil->cohesion_q8, -8), stress_ref),
                                             28, Q_COHESION_REL_MAX, &cohesion_rel);
            if (cohesion_ok) {
                const pf_t one = pf_make(1U, 0);
                const pf_t r_over_k = pf_div(r, shear_k);
                const pf_t rb_stress = pf_mul(pf_mul(r, b), stress_ref);
                const pf_t r2b_stress = pf_mul(rb_stress, r);
                terrain->radius_q27 = wheel->radius_q27;
                terrain->inv_radius = pf_gain(pf_div(one, r), 27, 30);
                terrain->exponent_n_q30 = (uint32_t)soil->exponent_n_q30;
                terrain->tan_phi_q30 = (uint32_t)soil->tan_phi_q30;
                terrain->cohesion_rel_q28 = cohesion_rel;
                terrain->c1_q30 = soil->c1_q30;
                terrain->c2_q30 = soil->c2_q30;
                terrain->rebound_q30 = (uint32_t)soil->rebound_q30;
                terrain->shear_rate = pf_gain(pf_mul(r_over_k, pf_make(Q_LOG2E_Q31, -31)), 28, 24);
                terrain->force = pf_gain(rb_stress, 26, (int32_t)TIRE_Q_FORCE_FRAC);
                terrain->moment = pf_gain(r2b_stress, 26, (int32_t)TIRE_Q_FORCE_FRAC);
                terrain->dforce = pf_gain(pf_mul(rb_stress, r_over_k), 25, (int32_t)TIRE_Q_DSLIP_FRAC);
                terrain->dmoment = pf_gain(pf_mul(r2b_stress, r_over_k), 25, (int32_t)TIRE_Q_DSLIP_FRAC);
                rc = TIRE_OK;
            }
        }
    }
    return rc;
}

/* ------------------------------------------------------- quadrature --- */

/* The contact arc of one evaluation. */
typedef struct {
    int32_t theta1_q29;
    int32_t theta2_q29;
    int32_t thetam_q29;
    uint32_t sin_theta1_q30;
    uint32_t cos_theta1_q30;
    uint32_t one_minus_slip_q30; /* [0, 2] */
} contact_q_t;

/* Running sums (formats in the file comment). */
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
static uint32_t gain_clamped(uint32_t x, tire_q_gain_t g, uint32_t limit)
{
    uint32_t p = tire_q_umulhi(x, g.mant);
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

/* sin or cos (Q30, |v| <= 1) as a Q16 factor magnitude in [0, 2^16]. */
static uint32_t factor_q16(int32_t v_q30)
{
    return (tire_q_abs(v_q30) + 0x2000U) >> 14U;
}

static int32_t with_sign(uint32_t magnitude, bool negative)
{
    const int32_t v = (int32_t)magnitude; /* below 2^31 where used (the bounds above) */
    return negative ? -v : v;
}

/* One node: sin and cos of its angle theta, its weight w (Q30), the normal stress
 * sigma / (k R^n) (Q30) and theta_1 - theta (Q29, >= 0). */
static void add_node(const tire_terrain_q_t *t, const contact_q_t *c, int32_t sin_q30, int32_t cos_q30,
                     uint32_t w_q30, uint32_t sigma_q30, uint32_t back_q29, sums_q_t *sum)
{
    /* arc = sin theta_1 - sin theta >= 0 (theta <= theta_1 <= pi/2), Q30 in [0, 2] */
    const uint32_t s1 = c->sin_theta1_q30;
    const uint32_t sv = (uint32_t)sin_q30;
    uint32_t arc_q30 = 0U;
    if ((int32_t)s1 > sin_q30) {
        arc_q30 = s1 - sv;
    }
    /* j / R = (theta_1 - theta) - (1 - s) arc, Q28 */
    const uint32_t slip_arc_q28 = tire_q_umulhi(c->one_minus_slip_q30, arc_q30);
    const uint32_t back_q28 = (back_q29 + 1U) >> 1U;
    const bool j_negative = slip_arc_q28 > back_q28;
    uint32_t j_mag_q28 = back_q28 - slip_arc_q28;
    if (j_negative) {
        j_mag_q28 = slip_arc_q28 - back_q28;
    }
    /* e^(-|j| / K) = 2^-(|j|/R R log2(e) / K) */
    const uint32_t decay_q30 = tire_q_exp2_neg(gain_clamped(j_mag_q28, t->shear_rate, Q_EXP_ZERO_Y));
    /* tau_max = c + sigma tan phi; tau = tau_max (1 - decay) sign(j) */
    const uint32_t tau_max_q28 = t->cohesion_rel_q28 + tire_q_umulhi(sigma_q30, t->tan_phi_q30);
    const uint32_t tau_q28 = tire_q_umulhi(tau_max_q28 << 1U, (TIRE_Q_ONE - decay_q30) << 1U);
    /* D = tau_max decay arc: d tau / d s = (k R^n) (R / K) D for either sign of j */
    const uint32_t d_q27 = tire_q_umulhi(tire_q_umulhi(tau_max_q28 << 1U, decay_q30 << 1U) << 1U, arc_q30);
    const uint32_t w_sigma = tire_q_umulhi_round(w_q30, sigma_q30 >> 2U); /* Q26 */
    const uint32_t w_tau = tire_q_umulhi_round(w_q30, tau_q28);          /* Q26 */
    const uint32_t w_d = tire_q_umulhi_round(w_q30, d_q27);              /* Q25 */
    const uint32_t cf = factor_q16(cos_q30); /* cos >= 0 on the arc */
    const uint32_t sf = factor_q16(sin_q30);
    const bool s_negative = sin_q30 < 0;
    /* fx += w (tau cos - sigma sin), fz += w (sigma cos + tau sin) */
    sum->fx += with_sign(tire_q_umul16_round(w_tau, cf), j_negative) -
               with_sign(tire_q_umul16_round(w_sigma, sf), s_negative);
    sum->fz += (int32_t)tire_q_umul16_round(w_sigma, cf) +
               with_sign(tire_q_umul16_round(w_tau, sf), j_negative != s_negative);
    sum->moment += with_sign(w_tau, j_negative);
    sum->resistance += with_sign(tire_q_umul16_round(w_sigma, sf), s_negative);
    sum->dfx += (int32_t)tire_q_umul16_round(w_d, cf);
    sum->dfz += with_sign(tire_q_umul16_round(w_d, sf), s_negative);
    sum->dmoment += (int32_t)w_d;
}

static void setup_contact(const tire_terrain_q_t *t, int32_t sinkage_q27, int32_t slip_q30, contact_q_t *c)
{
    const int32_t h = (sinkage_q27 < t->radius_q27) ? sinkage_q27 : t->radius_q27;
    bool unused = false; /* h / R <= 1: the gain cannot saturate */
    int32_t rho = tire_q_gain_apply(h, t->inv_radius, &unused);
    rho = (rho > (int32_t)TIRE_Q_ONE) ? (int32_t)TIRE_Q_ONE : rho;
    c->theta1_q29 = tire_q_acos((int32_t)TIRE_Q_ONE - rho);
    c->theta2_q29 = 0;
    if (t->rebound_q30 > 0U) {
        const uint32_t lambda_rho = tire_q_umulhi(t->rebound_q30 << 1U, (uint32_t)rho << 1U); /* Q30 */
        c->theta2_q29 = -tire_q_acos((int32_t)TIRE_Q_ONE - (int32_t)lambda_rho);
    }
    int32_t s = slip_q30;
    s = (s > (int32_t)TIRE_Q_ONE) ? (int32_t)TIRE_Q_ONE : s;
    s = (s < -(int32_t)TIRE_Q_ONE) ? -(int32_t)TIRE_Q_ONE : s;
    c->one_minus_slip_q30 = TIRE_Q_ONE - (uint32_t)s;
    /* theta_m = (c1 + c2 s) theta_1, clamped into [theta_2, theta_1] */
    const uint32_t c2s_q29 = tire_q_umulhi(tire_q_abs(t->c2_q30) << 1U, tire_q_abs(s) << 1U) >> 1U;
    const int32_t c2s = with_sign(c2s_q29, (t->c2_q30 < 0) != (s < 0));
    const int32_t a_q29 = (t->c1_q30 / 2) + c2s; /* c1 + c2 s in [-1, 2] */
    /* Q29 a times theta_1 in Q31 gives Q28 */
    const uint32_t tm_q28 = tire_q_umulhi(tire_q_abs(a_q29), (uint32_t)c->theta1_q29 << 2U);
    int32_t tm = with_sign(tm_q28 << 1U, a_q29 < 0);
    tm = (tm > c->theta1_q29) ? c->theta1_q29 : tm;
    tm = (tm < c->theta2_q29) ? c->theta2_q29 : tm;
    c->thetam_q29 = tm;
    int32_t s1 = 0;
    int32_t c1 = 0;
    tire_q_sincos(c->theta1_q29, &s1, &c1);
    c->sin_theta1_q30 = (uint32_t)s1;
    c->cos_theta1_q30 = (uint32_t)c1;
}

void tire_terrain_q_forces(const tire_terrain_q_t *terrain, int32_t sinkage_q27, int32_t slip_q30,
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
    if (sinkage_q27 > 0) {
        contact_q_t c;
        setup_contact(terrain, sinkage_q27, slip_q30, &c);
        /* front arc [theta_m, theta_1]: theta = theta_1 - span u^2 */
        const int32_t front_q29 = c.theta1_q29 - c.thetam_q29;
        const uint32_t span_f = (uint32_t)front_q29; /* Q29, >= 0 */
        const bool front = span_f > Q_ARC_MIN;
        uint32_t sigma[Q_NODES];
        for (uint32_t i = 0U; i < Q_NODES; i++) {
            const uint32_t back = (tire_q_umulhi(span_f << 1U, node_u2_q32[i]) + 1U) >> 1U; /* Q29 */
            const int32_t theta = c.theta1_q29 - (int32_t)back;
            int32_t s = 0;
            int32_t co = 0;
            tire_q_sincos(theta, &s, &co);
            /* sigma / (k R^n) = (cos theta - cos theta_1)^n, the base clamped at 0 */
            const uint32_t base = (co > (int32_t)c.cos_theta1_q30) ? ((uint32_t)co - c.cos_theta1_q30) : 0U;
            sigma[i] = tire_q_pow_unit(base, terrain->exponent_n_q30);
            if (front) {
                add_node(terrain, &c, s, co, tire_q_umulhi(span_f << 1U, node_wu_q32[i]), sigma[i], back, &sum);
            }
        }
        /* rear arc [theta_2, theta_m]: theta = theta_2 + span u^2, the
         * normal stress of the front node of the same u */
        const int32_t rear_q29 = c.thetam_q29 - c.theta2_q29;
        const uint32_t span_r = (uint32_t)rear_q29;
        if (span_r > Q_ARC_MIN) {
            const int32_t total_q29 = c.theta1_q29 - c.theta2_q29;
            const uint32_t total = (uint32_t)total_q29;
            for (uint32_t i = 0U; i < Q_NODES; i++) {
                const uint32_t fwd = (tire_q_umulhi(span_r << 1U, node_u2_q32[i]) + 1U) >> 1U;
                const int32_t theta = c.theta2_q29 + (int32_t)fwd;
                int32_t s = 0;
                int32_t co = 0;
                tire_q_sincos(theta, &s, &co);
                add_node(terrain, &c, s, co, tire_q_umulhi(span_r << 1U, node_wu_q32[i]), sigma[i], total - fwd,
                         &sum);
            }
        }
    }
    bool sat = false;
    forces->fx_q15 = tire_q_gain_apply(sum.fx, terrain->force, &sat);
    forces->fz_q15 = tire_q_gain_apply(sum.fz, terrain->force, &sat);
    forces->resistance_q15 = tire_q_gain_apply(sum.resistance, terrain->force, &sat);
    forces->moment_q15 = tire_q_gain_apply(sum.moment, terrain->moment, &sat);
    forces->dfx_dslip_q11 = tire_q_gain_apply(sum.dfx, terrain->dforce, &sat);
    forces->dfz_dslip_q11 = tire_q_gain_apply(sum.dfz, terrain->dforce, &sat);
    forces->dmoment_dslip_q11 = tire_q_gain_apply(sum.dmoment, terrain->dmoment, &sat);
    forces->saturated = sat;
}
