/* SPDX-License-Identifier: MIT */
/* The fixed-point primitives of tire_fixed.h against the host's double libm
 * over their stated ranges (docs/fixed-point.md lists the bounds), the
 * products against exact 64-bit references, saturation, and checksums that
 * pin the integer results bit for bit on every target. */
#include "checksum.h"
#include "harness.h"
#include "suites.h"
#include "math/tire_math_q.h"
#include "tire_lssvm.h"

#include <math.h>
#include <stdio.h>

enum { SAMPLES = 20001, PRODUCTS = 200000 };

static double q_value(double v, unsigned frac)
{
    return v / ldexp(1.0, (int)frac);
}

static uint32_t q_from(double x, unsigned frac)
{
    return (uint32_t)floor((x * ldexp(1.0, (int)frac)) + 0.5);
}

/* xorshift32: the same sequence on every target */
static uint32_t rng = 0x9E3779B9U;
static uint32_t next_u32(void)
{
    rng ^= rng << 13U;
    rng ^= rng >> 17U;
    rng ^= rng << 5U;
    return rng;
}

/* A random operand: uniform bits, or a short one, or an edge value. */
static uint32_t operand(void)
{
    static const uint32_t edges[] = {0U, 1U, 0xFFFFU, 0x10000U, 0x7FFFFFFFU, 0x80000000U, 0xFFFFFFFFU};
    const uint32_t r = next_u32();
    uint32_t v = next_u32();
    if ((r & 7U) == 0U) {
        v = edges[(r >> 3U) % (sizeof edges / sizeof edges[0])];
    } else if ((r & 7U) == 1U) {
        v >>= (r >> 8U) & 31U;
    }
    return v;
}

static void report(const char *name, double err, const char *kind, double bound)
{
    printf("     %-9s max %s error %.3g (bound %.2g)\n", name, kind, err, bound);
    TH_CHECK(err <= bound);
}

/* The three product forms against the exact 64-bit product. */
static void test_products(void)
{
    uint32_t worst_hi = 0U;
    bool hi_above = false;
    bool round_exact = true;
    bool r16_exact = true;
    for (int i = 0; i < PRODUCTS; i++) {
        const uint32_t a = operand();
        const uint32_t b = operand();
        const uint64_t p = (uint64_t)a * b;
        const uint32_t floor_hi = (uint32_t)(p >> 32U);
        const uint32_t hi = tire_umulhi_q(a, b);
        hi_above = hi_above || (hi > floor_hi);
        worst_hi = (floor_hi - hi > worst_hi) ? floor_hi - hi : worst_hi;
        round_exact = round_exact && (tire_umulhi_round_q(a, b) == (uint32_t)((p + 0x80000000ULL) >> 32U));
        const uint32_t c = b >> 15U; /* [0, 2^17): clamp into [0, 2^16] */
        const uint32_t c16 = (c > 0x10000U) ? 0x10000U : c;
        r16_exact = r16_exact && (tire_umul16_round_q(a, c16) == (uint32_t)((((uint64_t)a * c16) + 0x8000U) >> 16U));
    }
    bool div_exact = true;
    for (int i = 0; i < SAMPLES; i++) {
        const uint32_t den = operand() | 1U;
        const uint64_t num = ((uint64_t)operand() * den) + (next_u32() % den); /* quotient below 2^32 */
        div_exact = div_exact && (tire_udiv_q(num, den) == (uint32_t)(num / den));
    }
    /* quotients of every width: one digit or two, every normalisation shift */
    for (int i = 0; i < SAMPLES; i++) {
        const uint32_t den = (next_u32() >> (next_u32() % 32U)) | 1U;
        const uint32_t q_bits = next_u32() % 33U;
        const uint64_t q = (q_bits == 0U) ? 0U : ((uint64_t)next_u32() >> (32U - q_bits));
        const uint64_t num = (q * den) + (next_u32() % den);
        div_exact = div_exact && (tire_udiv_q(num, den) == (uint32_t)(num / den));
    }
    TH_CHECK(div_exact);
    TH_CHECK(tire_udiv_q(0xFFFFFFFEFFFFFFFFULL, 0xFFFFFFFFU) == 0xFFFFFFFFU);
    TH_CHECK((tire_udiv_q(0U, 1U) == 0U) && (tire_udiv_q(0xFFFFFFFFU, 1U) == 0xFFFFFFFFU));
    TH_CHECK((tire_udiv_q(1U, 0xFFFFFFFFU) == 0U) && (tire_udiv_q(0xFFFFFFFFU, 0xFFFFFFFFU) == 1U));
    printf("     umulhi at most %u below the floor of a b 2^-32 on %d pairs\n", (unsigned)worst_hi, PRODUCTS);
    TH_CHECK(!hi_above && (worst_hi <= 2U));
    TH_CHECK(round_exact);
    TH_CHECK(r16_exact);
}

static void test_saturation(void)
{
    bool sat = false;
    TH_CHECK(tire_sat32_q(5, &sat) == 5 && !sat);
    TH_CHECK(tire_sat32_q(-((int64_t)1 << 40), &sat) == -INT32_MAX && sat);
    sat = false;
    TH_CHECK(tire_sat32_q((int64_t)1 << 31, &sat) == INT32_MAX && sat);
    sat = false;
    TH_CHECK(tire_signed_q(0x80000000U, true, &sat) == -INT32_MAX && sat);
    sat = false;
    TH_CHECK(tire_signed_q(12U, true, &sat) == -12 && !sat);
    TH_CHECK(tire_abs_q((int32_t)INT32_MIN) == 0x80000000U);
    TH_CHECK(tire_leading_zeros_q(0U) == 32U);
    TH_CHECK(tire_leading_zeros_q(1U) == 31U);
    TH_CHECK(tire_leading_zeros_q(0x00012345U) == 15U);
    TH_CHECK(tire_leading_zeros_q(0x80000000U) == 0U);
    /* gains: 3 = 0.75 2^2 (mant 0.75 2^32), applied to +-1000 */
    const tire_gain_q_t three = {0xC0000000U, 2};
    TH_CHECK(tire_gain_apply_q(1000, three, &sat) == 3000 && !sat);
    TH_CHECK(tire_gain_apply_q(-1000, three, &sat) == -3000 && !sat);
    const tire_gain_q_t huge = {0x80000000U, 40};
    TH_CHECK(tire_gain_apply_q(-7, huge, &sat) == -INT32_MAX && sat);
    sat = false;
    TH_CHECK(tire_gain_apply_q(0, huge, &sat) == 0 && !sat);
    const tire_gain_q_t tiny = {0x80000000U, -40};
    TH_CHECK(tire_gain_apply_q(INT32_MAX, tiny, &sat) == 0 && !sat);
    /* division */
    TH_CHECK(tire_div_q(1, 3, 30U, &sat) == 357913941 && !sat); /* 2^30 / 3, rounded */
    TH_CHECK(tire_div_q(-1, 3, 30U, &sat) == -357913941 && !sat);
    TH_CHECK(tire_div_q(7, 0, 8U, &sat) == INT32_MAX && sat);
    sat = false;
    TH_CHECK(tire_div_q(-7, 0, 8U, &sat) == -INT32_MAX && sat);
    sat = false;
    TH_CHECK(tire_div_q(0, 0, 8U, &sat) == 0 && sat);
    sat = false;
    TH_CHECK(tire_div_q(1 << 20, 1, 20U, &sat) == INT32_MAX && sat);
    sat = false;
    double worst = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const int32_t n = (int32_t)(next_u32() >> 1U) - (int32_t)(next_u32() >> 2U);
        const int32_t d = (int32_t)((next_u32() >> 1U) | 1U) * (((i & 1) == 0) ? 1 : -1);
        bool s = false;
        const int32_t q = tire_div_q(n, d, 28U, &s);
        const double want = ldexp((double)n / (double)d, 28);
        if (fabs(want) < 2147483647.0) {
            worst = fmax(worst, fabs((double)q - want));
            TH_CHECK(!s);
        } else {
            TH_CHECK(s);
        }
    }
    report("div", worst, "abs (LSB)", 0.5 + 1e-6);
}

/* The largest error of f against ref on n points of [0, hi] (Q24 in, Q30
 * out): absolute in Q30 LSB, and relative where ref >= 1/16. */
typedef uint32_t (*q24_fn)(uint32_t);
static void exp_errors(q24_fn f, double (*ref)(double), double hi, double *rel, double *abs_lsb)
{
    *rel = 0.0;
    *abs_lsb = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const uint32_t x = (uint32_t)floor(ldexp(hi, 24) * i / (SAMPLES - 1));
        const double want = ref(q_value((double)x, 24U));
        const double err = fabs(q_value((double)f(x), 30U) - want);
        *abs_lsb = fmax(*abs_lsb, err * 0x1p30);
        if (want >= 0x1p-4) {
            *rel = fmax(*rel, err / want);
        }
    }
}

static double ref_exp2_neg(double y)
{
    return exp2(-y);
}

static double ref_exp_neg(double t)
{
    return exp(-t);
}

static void test_exp(void)
{
    double rel = 0.0;
    double lsb = 0.0;
    exp_errors(tire_exp2_neg_q, ref_exp2_neg, 32.0, &rel, &lsb);
    report("2^-y", rel, "rel (y <= 4)", 9.5e-7);
    report("2^-y", lsb, "abs (LSB)", 1000.0);
    exp_errors(tire_exp2_neg_fine_q, ref_exp2_neg, 32.0, &rel, &lsb);
    report("2^-y fine", rel, "rel (y <= 4)", 1.5e-8);
    report("2^-y fine", lsb, "abs (LSB)", 4.0);
    exp_errors(tire_exp_neg_q, ref_exp_neg, 24.0, &rel, &lsb);
    report("e^-t", rel, "rel (t <= 2.8)", 4e-8);
    report("e^-t", lsb, "abs (LSB)", 32.0);
    TH_CHECK(tire_exp2_neg_fine_q(0U) == 0x40000000U);
    TH_CHECK(tire_exp2_neg_fine_q(0xFFFFFFFFU) == 0U);
    TH_CHECK(tire_exp2_neg_q(0U) == 0x40000000U);
    TH_CHECK(tire_exp2_neg_q(31U << 24U) == 1U);
    TH_CHECK(tire_exp2_neg_q(63U << 23U) == 0U);
    TH_CHECK(tire_exp2_neg_q(0xFFFFFFFFU) == 0U);
    TH_CHECK(tire_exp_neg_q(0xFFFFFFFFU) == 0U);
    TH_CHECK(tire_exp_neg_q(0U) == 0x40000000U);
    /* the map's Q20 kernels: t from 0 to the zero (14.6) in steps of 4093
     * Q24 LSB, 59 846 points (every Q24 step, measured once on the host: the
     * same 0.597 LSB) */
    double worst_lsb = 0.0;
    double worst_rel = 0.0; /* beyond the half LSB of the final rounding */
    for (uint32_t t = 0U; t < TIRE_Q_EXP_NEG_Q20_ZERO_T; t += 4093U) {
        const double want = ldexp(exp(-q_value((double)t, 24U)), 20);
        const double err = fabs((double)tire_exp_neg_q20(t) - want);
        worst_lsb = fmax(worst_lsb, err);
        worst_rel = fmax(worst_rel, fmax(err - 0.5, 0.0) / want);
    }
    report("e^-t Q20", worst_lsb, "abs (Q20 LSB)", 0.62);
    report("e^-t Q20", worst_rel, "rel beyond half an LSB", 1.3e-7);
    TH_CHECK(tire_exp_neg_q20(0U) == 0x100000U);
    TH_CHECK(tire_exp_neg_q20(TIRE_Q_EXP_NEG_Q20_ZERO_T - 1U) == 0U);
    TH_CHECK(tire_exp_neg_q20(TIRE_Q_EXP_NEG_Q20_ZERO_T) == 0U);
    TH_CHECK(tire_exp_neg_q20(0xFFFFFFFFU) == 0U);
    TH_CHECK(tire_exp_neg_q20(0x1000000U) == 385750U); /* e^-1 2^20 = 385749.55 */
}

static void test_log_pow(void)
{
    double worst = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        /* x from 2^-30 to 2^31 - 1 in Q30 (log2 from -30 to 1) */
        const double lx = -30.0 + ((31.0 * i) / (SAMPLES - 1));
        uint32_t x = q_from(exp2(lx), 30U);
        x = (x > 0x7FFFFFFFU) ? 0x7FFFFFFFU : ((x == 0U) ? 1U : x);
        const double want = log2(q_value((double)x, 30U));
        worst = fmax(worst, fabs(q_value((double)tire_log2_q(x, 30U), 26U) - want));
    }
    report("log2", worst, "abs", 4e-8);
    TH_CHECK(tire_log2_q(0U, 0U) == INT32_MIN);
    TH_CHECK(tire_log2_q(1U, 0U) == 0);
    TH_CHECK(tire_log2_q(1U, 31U) == -31 * (1 << 26));
    TH_CHECK(tire_log2_q(0xFFFFFFFFU, 0U) > 0);
    static const double exponents[] = {0.3, 0.5, 0.7, 0.73, 0.793, 1.1, 1.3};
    worst = 0.0;
    double worst_abs = 0.0;
    for (unsigned e = 0; e < sizeof exponents / sizeof exponents[0]; e++) {
        const uint32_t n = q_from(exponents[e], 30U);
        for (int i = 0; i < SAMPLES; i++) {
            const uint32_t x = q_from(pow(10.0, -8.0 + ((8.0 * i) / (SAMPLES - 1))), 30U);
            const double want = pow(q_value((double)x, 30U), q_value((double)n, 30U));
            const double got = q_value((double)tire_pow_unit_q(x, n), 30U);
            worst_abs = fmax(worst_abs, fabs(got - want) * 0x1p30);
            if (want >= 0x1p-4) {
                worst = fmax(worst, fabs(got - want) / want);
            }
        }
    }
    report("x^n", worst, "rel (x^n >= 1/16)", 6e-8);
    report("x^n", worst_abs, "abs (LSB)", 48.0);
    TH_CHECK(tire_pow_unit_q(0U, q_from(0.5, 30U)) == 0U);
    TH_CHECK(tire_pow_unit_q(0x40000000U, q_from(0.5, 30U)) == 0x40000000U);
    TH_CHECK(tire_pow_unit_q(0x7FFFFFFFU, q_from(1.3, 30U)) == 0x40000000U);
}

static void test_trig(void)
{
    double worst_abs = 0.0;
    double worst_s = 0.0;
    double worst_c = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const int32_t theta = (int32_t)floor((-4.0 + ((8.0 * i) / SAMPLES)) * 0x1p29 + 0.5);
        int32_t s = 0;
        int32_t c = 0;
        tire_sincos_q(theta, &s, &c);
        const double t = q_value((double)theta, 29U);
        worst_s = fmax(worst_s, fabs(q_value((double)s, 30U) - sin(t)));
        worst_c = fmax(worst_c, fabs(q_value((double)c, 30U) - cos(t)));
    }
    report("sin", worst_s, "abs", 4e-9);
    report("cos", worst_c, "abs", 4e-9);
    int32_t s = 1;
    int32_t c = 0;
    tire_sincos_q(0, &s, &c);
    TH_CHECK(s == 0 && c == 0x40000000);
    tire_sincos_q((int32_t)INT32_MIN, &s, &c);
    TH_NEAR(q_value((double)s, 30U), sin(-4.0), 1e-8);

    double worst = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const int32_t x = (int32_t)floor((-1.0 + ((2.0 * i) / (SAMPLES - 1))) * 0x1p30 + 0.5);
        worst = fmax(worst, fabs(q_value((double)tire_acos_q(x), 29U) - acos(q_value((double)x, 30U))));
    }
    report("acos", worst, "abs", 1.4e-8);
    /* the entry angle of small sinkage: theta_1 = acos(1 - h/R), h/R from 1e-7
     * to 1/8 (the series); the angle's own Q29 rounding (half an LSB) taken off */
    worst = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const int32_t rho = (int32_t)q_from(pow(10.0, -7.0 + ((6.09691 * i) / (SAMPLES - 1))), 30U);
        const double want = acos(1.0 - q_value((double)rho, 30U));
        const double err = fabs(q_value((double)tire_acos_q((int32_t)0x40000000 - rho), 29U) - want) - 0x1p-30;
        worst = fmax(worst, err / want);
    }
    report("acos", worst, "rel (x >= 7/8)", 6e-9);
    TH_CHECK(tire_acos_q(0x40000000) == 0);
    TH_CHECK(tire_acos_q(INT32_MAX) == 0);
    TH_NEAR(q_value((double)tire_acos_q(-INT32_MAX), 29U), acos(-1.0), 4e-8);

    worst = 0.0;
    worst_abs = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const uint32_t x = q_from(pow(2.0, -30.0 + ((32.0 * i) / (SAMPLES - 1))), 30U);
        const uint32_t xc = (x == 0U) ? 1U : x;
        const double want = sqrt(q_value((double)xc, 30U));
        const double got = q_value((double)tire_sqrt_q(xc), 30U);
        worst_abs = fmax(worst_abs, fabs(got - want) * 0x1p30);
        if (want >= 0.5) {
            worst = fmax(worst, fabs(got - want) / want);
        }
    }
    report("sqrt", worst, "rel (x >= 1/4)", 4.5e-9);
    report("sqrt", worst_abs, "abs (LSB)", 8.0);
    TH_CHECK(tire_sqrt_q(0U) == 0U);
    TH_CHECK(tire_sqrt_q(0x40000000U) == 0x40000000U);
}

/* FNV-1a over the integer map's outputs on pseudo-random inputs: pins the
 * fixed-point path's bits, the same on the host and every target. */
static void test_lssvm_q_bits(void)
{
    const tire_lssvm_t *m = &tire_lssvm_default;
    uint32_t h = CHECKSUM_START;
    rng = 0x2545F491U;
    for (int n = 0; n < 2000; n++) {
        int32_t x[TIRE_LSSVM_IN];
        for (unsigned i = 0; i < TIRE_LSSVM_IN; i++) {
            const int64_t lo = m->env_lo_q[i];
            const int64_t span = (int64_t)m->env_hi_q[i] - lo;
            x[i] = (int32_t)(lo - (span / 4) + (int64_t)(next_u32() % (uint32_t)(span + (span / 2) + 1)));
        }
        int32_t y[TIRE_LSSVM_OUT];
        int32_t jac[TIRE_LSSVM_OUT][TIRE_LSSVM_IN];
        uint32_t st = 0U;
        TH_CHECK(tire_lssvm_eval_q(m, x, y, jac, &st) == TIRE_OK);
        for (unsigned o = 0; o < TIRE_LSSVM_OUT; o++) {
            h = checksum_words(checksum_words(h, &y[o], 1U), jac[o], TIRE_LSSVM_IN);
        }
        const int32_t status = (int32_t)st;
        h = checksum_words(h, &status, 1U);
    }
    printf("     lssvm_eval_q checksum %08lx over 2000 inputs\n", (unsigned long)h);
    /* of gen/tire_lssvm_model.c: moves with `make gen`, and with the map's
     * arithmetic. With the kernels' 32-bit products (|u - u_j|^2 in Q24, K
     * in Q20, each weight in two 12-bit halves) the map is within 0.108 N,
     * 0.162 N, 0.012 N m of the double map on the 48 vectors of
     * gen/tire_lssvm_vectors.h, and within 0.119 N, 0.159 N, 0.017 N m on
     * 200 000 random inputs inside the envelope (1.6e-5, 1.0e-5, 7.4e-6 of
     * the largest output there); the 64-bit products were within 0.169 N,
     * 0.247 N, 0.020 N m and 0.207 N, 0.239 N, 0.026 N m. */
    TH_CHECK(h == 0x8FD1494EU);
}

void suite_fixed(void)
{
    th_run("fixed: the products and the division step against exact 64-bit ones", test_products);
    th_run("fixed: saturation, leading zeros, gains, division", test_saturation);
    th_run("fixed: 2^-y and e^-t", test_exp);
    th_run("fixed: log2 and x^n on the soil exponents", test_log_pow);
    th_run("fixed: sin, cos, acos, sqrt", test_trig);
    th_run("fixed: the LSSVM map's bits", test_lssvm_q_bits);
}
