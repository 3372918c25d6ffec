/*
 * tire_fixed.h - integer fixed-point arithmetic for the FPU-less path of the
 * core (docs/fixed-point.md): the Q format of each quantity, saturating
 * helpers, and the elementary functions the soil model needs.
 *
 * A value in Qf is the integer times 2^-f. Every function here works on
 * int32_t/uint32_t alone (products through 16 x 16 -> 32-bit multiplies,
 * so an ARMv6-M core without a long multiply needs no library call), never
 * wraps, and gives the same bits on every C99 target. Functions that can
 * leave their output range saturate and set *sat (never clear it), so one
 * flag per tick can become a status bit.
 *
 * Errors below are the largest measured against the host's double libm by
 * tests/test_fixed.c over the stated range (docs/fixed-point.md lists them
 * with the argument grids). Constant time: no loop depends on the argument
 * except where stated.
 */
#ifndef TIRE_FIXED_H
#define TIRE_FIXED_H

#include <stdbool.h>
#include <stdint.h>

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

/* A positive constant factor for one product: x * value = umulhi(x, mant)
 * shifted left by shift (right when negative). mant in [2^31, 2^32) carries
 * 32 significant bits; the shift folds the factor's magnitude and the Q
 * formats of the factor's input and output. Zero is mant = 0. */
typedef struct {
    uint32_t mant;
    int32_t shift;
} tire_q_gain_t;

/* ------------------------------------------ products and saturation --- */

/* a b 2^-32 for unsigned a, b, from three 16 x 16 -> 32 products (the low
 * halves' product left out): at most 2 below the exact floor, never above. */
static inline uint32_t tire_q_umulhi(uint32_t a, uint32_t b)
{
    const uint32_t ah = a >> 16U;
    const uint32_t al = a & 0xFFFFU;
    const uint32_t bh = b >> 16U;
    const uint32_t bl = b & 0xFFFFU;
    return (ah * bh) + ((ah * bl) >> 16U) + ((al * bh) >> 16U);
}

/* a b 2^-32 rounded to nearest (halves up), exactly, from four 16 x 16
 * products: for the terms of sums, where a floor's bias would add up. */
static inline uint32_t tire_q_umulhi_round(uint32_t a, uint32_t b)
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
static inline uint32_t tire_q_umul16_round(uint32_t a, uint32_t c16)
{
    return ((a >> 16U) * c16) + ((((a & 0xFFFFU) * c16) + 0x8000U) >> 16U);
}

/* Magnitude of a signed value, as unsigned (|INT32_MIN| = 2^31 fits). */
static inline uint32_t tire_q_abs(int32_t x)
{
    return (x < 0) ? (0U - (uint32_t)x) : (uint32_t)x;
}

/* The signed value of magnitude m and the sign of `negative`, saturated to
 * int32 (m > 2^31 - 1 sets *sat; -2^31 is reached only by saturation). */
static inline int32_t tire_q_signed(uint32_t m, bool negative, bool *sat)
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
static inline int32_t tire_q_sat32(int64_t v, bool *sat)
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

/* The shift that brings the highest set bit of x to bit 31 (32 for x = 0),
 * in five halving steps: ARMv6-M has no count-leading-zeros instruction. */
uint32_t tire_q_leading_zeros(uint32_t x);

/* x * g for a signed x (rounded towards zero after the product's floor). */
int32_t tire_q_gain_apply(int32_t x, tire_q_gain_t g, bool *sat);

/* floor(num / den) for den > 0 and a quotient below 2^32 (the caller's
 * guarantee), by 32 shift-and-subtract steps: ARMv6-M has no divide
 * instruction, and the core links without a library division. */
uint32_t tire_q_udiv(uint64_t num, uint32_t den);

/* num / den in Q(frac) for num, den in one Q format and frac <= 32:
 * rounded to nearest, saturated (den = 0 saturates towards the sign of
 * num; 0 / 0 is 0 and sets *sat). */
int32_t tire_q_div(int32_t num, int32_t den, uint32_t frac, bool *sat);

/* ------------------------------------------- elementary functions --- */

/* 2^-y in Q30 for y in UQ8.24: a table of 2^(-i/256) with linear
 * interpolation, shifted by the integer part. 0 for y >= 31.5 (below half
 * an LSB). Relative error 9.2e-7 before the shift's rounding: the LSSVM
 * map's kernels. */
uint32_t tire_q_exp2_neg(uint32_t y_q24);

/* The same with quadratic interpolation (the table's second difference):
 * relative error 1.4e-9, for the soil, where 1 - 2^-y must keep its
 * relative precision at small y. */
uint32_t tire_q_exp2_neg_fine(uint32_t y_q24);

/* e^-t in Q30 for t in UQ8.24 (t >= 0): 2^-(t log2 e). */
uint32_t tire_q_exp_neg(uint32_t t_q24);

/* log2 of x 2^-frac for x > 0 (frac <= 31), in Q26: the leading bit's
 * position and a 257-entry table of log2(1 + i/256) with linear
 * interpolation. x = 0 gives INT32_MIN. */
int32_t tire_q_log2(uint32_t x, uint32_t frac);

/* x^n in Q30 for x in [0, 1] (Q30, larger x taken as 1) and n in (0, 2)
 * (Q30): 2^-(n (-log2 x)). x = 0 gives 0. */
uint32_t tire_q_pow_unit(uint32_t x_q30, uint32_t n_q30);

/* sin and cos in Q30 of theta in Q29 (any int32, |theta| < 4 rad): a
 * 129-entry quarter-wave table of sin(i pi/256) and the angle-addition
 * formulas with the remainder's Taylor terms. */
void tire_q_sincos(int32_t theta_q29, int32_t *sin_q30, int32_t *cos_q30);

/* sqrt(x) in Q30 for x in UQ2.30 (x < 4): normalised to [0.5, 2), seeded
 * from a 24-entry table of 1/sqrt and refined by three Newton steps. */
uint32_t tire_q_sqrt(uint32_t x_q30);

/* acos(x) in Q29, in [0, pi], for x in Q30 clamped into [-1, 1]: the
 * angle of (x, sqrt((1 - x)(1 + x))) by 16 CORDIC rotations and the
 * remainder's first-order term. 1 - x is formed exactly, so the entry
 * angle of a small sinkage keeps its relative accuracy. */
int32_t tire_q_acos(int32_t x_q30);

#endif /* TIRE_FIXED_H */
