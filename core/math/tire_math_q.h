/* SPDX-License-Identifier: MIT */
/*
 * tire_fixed.h - integer fixed-point arithmetic for the FPU-less path of the
 * core (docs/fixed-point.md): the Q format of each quantity, saturating
 * helpers, and the elementary functions the soil model needs.
 *
 * A value in Qf is the integer times 2^-f. Products go through 16 x 16 ->
 * 32-bit multiplies, so an ARMv6-M core without a long multiply needs no
 * library routine for them, and a 64 by 32-bit division takes two 32-bit
 * ones (on ARMv6-M from the compiler's integer library): nothing here
 * calls a floating-point routine, nothing wraps, and the bits are the same
 * on every C99 target. Functions that can leave their output
 * range saturate and set *sat (never clear it), so that one flag per tick
 * can become a status bit.
 *
 * Errors below are the largest measured against the host's double libm by
 * tests/test_fixed.c on the grids of docs/fixed-point.md. No loop depends
 * on the argument: every function takes a bounded number of steps.
 */
#ifndef TIRE_FIXED_H
#define TIRE_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "tire_q.h"

/* ------------------------------------------------------- Q formats --- */

/* Fractional bits per quantity (docs/fixed-point.md, "Q formats"). */
#define TIRE_Q_LENGTH_FRAC 27U  /* lengths (sinkage, radius, width), m: Q4.27, +-16 m */
#define TIRE_Q_ANGLE_FRAC 29U   /* angles, rad: Q2.29, +-4 rad */
#define TIRE_Q_UNIT_FRAC 30U    /* sin, cos, slip, ratios, soil exponent: Q1.30, +-2 */
#define TIRE_Q_EXP_ARG_FRAC 24U /* argument y of 2^-y and t of e^-t: UQ8.24, < 256 */
#define TIRE_Q_LOG_FRAC 26U     /* log2 results: Q5.26, +-32 */
#define TIRE_Q_FORCE_FRAC 15U   /* forces N, moments N m: Q16.15, +-65536 (the LSSVM map's output) */
#define TIRE_Q_DSLIP_FRAC 11U   /* slip partials N, N m per unit slip: Q20.11 (the map's Jacobian) */

#define TIRE_Q_ONE 0x40000000U /* 1.0 in Q30 */

/* The constant factors (tire_gain_q_t) are declared in tire_q.h. */

/* ------------------------------------------ products and saturation --- */

/* a b 2^-32 for unsigned a, b, from three 16 x 16 -> 32 products (the low
 * halves' product left out): at most 2 below the exact floor, never above. */
static inline uint32_t tire_umulhi_q(uint32_t a, uint32_t b)
{
    const uint32_t ah = a >> 16U;
    const uint32_t al = a & 0xFFFFU;
    const uint32_t bh = b >> 16U;
    const uint32_t bl = b & 0xFFFFU;
    return (ah * bh) + ((ah * bl) >> 16U) + ((al * bh) >> 16U);
}

/* a b 2^-32 rounded to nearest (halves up), exactly, from four 16 x 16
 * products: for the terms of sums, where a floor's bias would add up. */
static inline uint32_t tire_umulhi_round_q(uint32_t a, uint32_t b)
{
    const uint32_t ah = a >> 16U;
    const uint32_t al = a & 0xFFFFU;
    const uint32_t bh = b >> 16U;
    const uint32_t bl = b & 0xFFFFU;
    const uint32_t m1 = ah * bl;
    const uint32_t m2 = al * bh;
    const uint32_t low = ((al * bl) >> 16U) + (m1 & 0xFFFFU) + (m2 & 0xFFFFU) + 0x8000U; /* < 2^18 */
    return (ah * bh) + (m1 >> 16U) + (m2 >> 16U) + (low >> 16U);
}

/* a c 2^-16 rounded to nearest, exactly, for c in [0, 2^16]: two products.
 * The sums multiply by sin and cos as Q16 factors this way. */
static inline uint32_t tire_umul16_round_q(uint32_t a, uint32_t c16)
{
    return ((a >> 16U) * c16) + ((((a & 0xFFFFU) * c16) + 0x8000U) >> 16U);
}

/* Magnitude of a signed value, as unsigned (|INT32_MIN| = 2^31 fits). */
static inline uint32_t tire_abs_q(int32_t x)
{
    return (x < 0) ? (0U - (uint32_t)x) : (uint32_t)x;
}

/* x 2^frac rounded to nearest (halves away from zero), as an integer
 * constant expression of a named float or double constant x: the integer
 * tick's limits and presets are derived from the float ones this way and
 * folded by the compiler, with no floating point at run time. */
#define TIRE_Q_CONST(x, frac) \
    ((int64_t)(((double)(x) * (double)(1ULL << (frac))) + (((double)(x) < 0.0) ? -0.5 : 0.5)))

/* floor(v 2^-s) for s in 0 .. 63 (a right shift of a negative value is
 * implementation-defined in C: the magnitude is shifted instead, and
 * -(v + 1) cannot overflow). */
static inline int64_t tire_shift_floor_q(int64_t v, uint32_t s)
{
    int64_t r;
    if (v >= 0) {
        const uint64_t q = (uint64_t)v >> s;
        r = (int64_t)q;
    } else {
        const uint64_t q = ((uint64_t)(-(v + 1)) >> s) + 1U;
        r = -(int64_t)q;
    }
    return r;
}

/* The signed value of magnitude m and the sign of `negative`, saturated to
 * int32 (m > 2^31 - 1 sets *sat; -2^31 is reached only by saturation). */
static inline int32_t tire_signed_q(uint32_t m, bool negative, bool *sat)
{
    const uint32_t low = m & 0x7FFFFFFFU;
    int32_t r = (int32_t)low;
    if (m > 0x7FFFFFFFU) {
        *sat = true;
        r = INT32_MAX;
    }
    return negative ? -r : r;
}

/* int64 to int32, saturating. */
static inline int32_t tire_sat32_q(int64_t v, bool *sat)
{
    int32_t r = (int32_t)v;
    if (v > (int64_t)INT32_MAX) {
        r = INT32_MAX;
        *sat = true;
    } else if (v < -(int64_t)INT32_MAX) {
        r = -INT32_MAX; /* symmetric range: negation never overflows */
        *sat = true;
    } else {
        /* in range */
    }
    return r;
}

/* v 2^-s rounded to nearest (halves away from zero), saturated to
 * +-(2^31 - 1): the magnitude is shifted, never a negative value. */
int32_t tire_shift64_q(int64_t v, uint32_t s, bool *sat);

/* x 2^-s for s in 1 .. 31, rounded to nearest (halves away from zero), on
 * 32-bit words: tire_shift64_q of an int32. */
static inline int32_t tire_shift32_q(int32_t x, uint32_t s)
{
    const uint32_t m = tire_abs_q(x);
    const uint32_t r = (m >> s) + ((m >> (s - 1U)) & 1U); /* no overflow: m <= 2^31 */
    return (x < 0) ? -(int32_t)r : (int32_t)r;
}

/* a b 2^-s for s in 1 .. 31, rounded to nearest (halves away from zero),
 * saturated: the bits of tire_shift64_q((int64_t)a * b, s), from four
 * 16 x 16 products and 32-bit words (no 64-bit library routine on ARMv6-M,
 * where the long product and shift would be two calls). */
int32_t tire_mul_q(int32_t a, int32_t b, uint32_t s, bool *sat);

/* a + b and a - b, saturated. */
static inline int32_t tire_add_q(int32_t a, int32_t b, bool *sat)
{
    return tire_sat32_q((int64_t)a + b, sat);
}

static inline int32_t tire_sub_q(int32_t a, int32_t b, bool *sat)
{
    return tire_sat32_q((int64_t)a - b, sat);
}

/* The shift that brings the highest set bit of x to bit 31 (32 for x = 0),
 * in five halving steps: ARMv6-M has no count-leading-zeros instruction. */
uint32_t tire_leading_zeros_q(uint32_t x);

/* x * g for a signed x, saturated: the magnitude is rounded down (the
 * product's floor, then the shift's). */
int32_t tire_gain_apply_q(int32_t x, tire_gain_q_t g, bool *sat);

/* x times g with its shift moved by `more`: the same factor between another
 * pair of Q formats (or scaled by 2^more). */
static inline int32_t tire_gain_apply_shifted_q(int32_t x, tire_gain_q_t g, int32_t more, bool *sat)
{
    const tire_gain_q_t moved = {g.mant, g.shift + more};
    return tire_gain_apply_q(x, moved, sat);
}

/* lo <= v <= hi: the setups' range checks. */
static inline bool tire_within_q(int32_t v, int32_t lo, int32_t hi)
{
    return (v >= lo) && (v <= hi);
}

/* floor(num / den) for den > 0 and a quotient below 2^32 (the caller's
 * guarantee), exactly: two 16-bit quotient digits, each from one 32-bit
 * division and at most two corrections (the M3/M4's UDIV; on ARMv6-M,
 * which has none, the compiler's library routine). */
uint32_t tire_udiv_q(uint64_t num, uint32_t den);

/* num / den in Q(frac) for num, den in one Q format and frac <= 32:
 * rounded to nearest, saturated (den = 0 saturates towards the sign of
 * num; 0 / 0 is 0 and sets *sat). */
int32_t tire_div_q(int32_t num, int32_t den, uint32_t frac, bool *sat);

/* ------------------------------------------ setup-time magnitudes --- */

/* A positive real m 2^e with m in [2^31, 2^32), or m = 0 for zero, for the
 * constants a setup derives (2^-40 .. 2^60): truncating arithmetic, relative
 * error below 2^-31 per operation. Not constant time: the normalisation
 * loops; not for the tick. */
typedef struct {
    uint32_t m;
    int32_t e;
} tire_pf_q_t;

/* v 2^e, normalised. */
tire_pf_q_t tire_pf_make_q(uint64_t v, int32_t e);

/* a b. */
tire_pf_q_t tire_pf_mul_q(tire_pf_q_t a, tire_pf_q_t b);

/* a / b for b != 0. */
tire_pf_q_t tire_pf_div_q(tire_pf_q_t a, tire_pf_q_t b);

/* The gain that multiplies a Q(in_frac) value by p into Q(out_frac). */
tire_gain_q_t tire_pf_gain_q(tire_pf_q_t p, int32_t in_frac, int32_t out_frac);

/* ------------------------------------------- elementary functions --- */

/* y = 31.5 in Q24: from here on 2^-y is below half a Q30 LSB (0.35), and
 * both forms below give 0. */
#define TIRE_Q_EXP2_ZERO_Y 0x1F800000U

/* 2^-y in Q30 for y in UQ8.24: a 258-entry table of 2^(-i/256) with linear
 * interpolation, then a rounded shift by the integer part; 0 from
 * TIRE_Q_EXP2_ZERO_Y on. Relative error 9.25e-7 (the chord's; 973 LSB at
 * y = 0). The LSSVM map's kernels took it until they moved to
 * tire_exp_neg_q20. */
uint32_t tire_exp2_neg_q(uint32_t y_q24);

/* The same with quadratic interpolation (the table's second difference):
 * within 3.5 LSB (1.1e-8 relative for y <= 4), for the soil, where
 * 1 - 2^-y must keep its relative precision at small y. */
uint32_t tire_exp2_neg_fine_q(uint32_t y_q24);

/* e^-t in Q30 for t in UQ8.24: 2^-(t log2 e) by the quadratic form,
 * 0 from t = 22 on. Within 23 LSB (2.9e-8 relative for t <= 2.8). */
uint32_t tire_exp_neg_q(uint32_t t_q24);

/* t = 14.6 in Q24: from here on e^-t is below half a Q20 LSB (e^-14.6 2^20 =
 * 0.48) and tire_exp_neg_q20 gives 0. */
#define TIRE_Q_EXP_NEG_Q20_ZERO_T 0xE99999AU

/* e^-t in Q20 for t in UQ8.24: y = t log2 e (the product's floor, at most 3
 * Q24 LSB below), the quadratic form of tire_exp2_neg_fine_q and a single
 * rounded shift; 0 from TIRE_Q_EXP_NEG_Q20_ZERO_T on. Within half a Q20 LSB
 * and 1.3e-7 relative: the LSSVM map's kernels, where 20 bits are what two
 * 32-bit products with a 24-bit weight can hold. */
uint32_t tire_exp_neg_q20(uint32_t t_q24);

/* log2 of x 2^-frac for x > 0 and frac <= 31, in Q26: the leading bit's
 * position and a 258-entry table of log2(1 + i/256) with quadratic
 * interpolation. Within 2.6e-8 for x from 2^-30 to 2, and beyond (the
 * exponent is exact, the error is the mantissa's); 0 gives INT32_MIN. */
int32_t tire_log2_q(uint32_t x, uint32_t frac);

/* x^n in Q30 for x in [0, 1] (Q30, larger x taken as 1) and n in (0, 2)
 * (Q30): 2^-(n (-log2 x)); 0^n = 0. For n = 0.3 .. 1.3 and x from 1e-8:
 * within 34 LSB, 4.2e-8 relative where x^n >= 1/16. */
uint32_t tire_pow_unit_q(uint32_t x_q30, uint32_t n_q30);

/* sin and cos in Q30 of theta in Q29 (any int32, |theta| <= 4 rad): the
 * nearest step of a 129-entry quarter-wave table of sin(i pi/256) and the
 * angle-addition formulas with the remainder's Taylor terms. Within 3.2e-9
 * (3.4 LSB). */
void tire_sincos_q(int32_t theta_q29, int32_t *sin_q30, int32_t *cos_q30);

/* sqrt(x) in Q30 for x in UQ2.30 (x < 4): normalised to [0.5, 2) by even
 * shifts, seeded from a 24-entry table of 1/sqrt and refined by three Newton
 * steps. Within 5.5 LSB, 3.3e-9 relative for x >= 1/4. */
uint32_t tire_sqrt_q(uint32_t x_q30);

/* acos(x) in Q29, in [0, pi], for x in Q30 clamped into [-1, 1]. 1 - x is
 * formed exactly: below 1/8 the arcsine series of sqrt((1 - x)/2) keeps the
 * relative accuracy of the small angles a small sinkage gives (4.5e-9 plus
 * the output's half LSB); above it, 16 CORDIC rotations of (sqrt(1 + x),
 * sqrt(1 - x)) and the remainder's first-order term. Within 1.05e-8. */
int32_t tire_acos_q(int32_t x_q30);

#endif /* TIRE_FIXED_H */
