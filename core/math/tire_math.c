/* SPDX-License-Identifier: MIT */
/*
 * tire_math.c - elementary functions for the core, float or double.
 *
 * Each function reduces its argument to a small interval and evaluates a
 * truncated series there. The series length is chosen per type so that the
 * truncation error is below the type's rounding error (docs/design.md "Math functions").
 */
#include "math/tire_math.h"

#include <float.h>
#include <stddef.h>

#if TIRE_REAL_DOUBLE
#define TIRE_EXP_MIN_ARG TIRE_R(-708.39641853226410622) /* -1022 ln 2: ln of the smallest normal */
#define TIRE_EXP_MAX_ARG TIRE_R(709.08956571282405153)  /* 1023 ln 2: below ln of the largest finite */
#define TIRE_REAL_MAX DBL_MAX
#define TIRE_EXP_TERMS 13U  /* r^13/13! < 2^-53 for |r| <= ln2/2 */
#define TIRE_ATAN_TERMS 13U /* t^26/27 < 2^-53 for |t| <= tan(pi/12) */
#define TIRE_SQRT_NEWTON 4U
#else
#define TIRE_EXP_MIN_ARG TIRE_R(-87.336544750553108987) /* -126 ln 2: ln of the smallest normal */
#define TIRE_EXP_MAX_ARG TIRE_R(88.029691931113054295)  /* 127 ln 2: below ln of the largest finite */
#define TIRE_REAL_MAX FLT_MAX
#define TIRE_EXP_TERMS 8U
#define TIRE_SQRT_NEWTON 3U
#endif

/* Cody-Waite split of ln 2 and pi/2: the high parts have trailing zero bits,
 * so k * hi is exact for the k the model reaches. */
#define TIRE_LN2_HI TIRE_R(0.693145751953125)
#define TIRE_LN2_LO TIRE_R(1.4286068202862268e-06)
#define TIRE_PIO2_HI TIRE_R(1.5707963705062866211)
#define TIRE_PIO2_LO TIRE_R(-4.371139006309477e-08)
#define TIRE_TAN_PI12 TIRE_R(0.26794919243112270647)
#define TIRE_SQRT3 TIRE_R(1.7320508075688772935)

/* cppcheck-suppress misra-c2012-2.3 ; deviation D5: a C99 static assert is an unused type */
typedef char tire_assert_bits_size[(sizeof(tire_real_t) == sizeof(tire_bits_t)) ? 1 : -1];

/* 1/i for the series coefficients (no division in the loops); index 0 unused.
 * The longest use is the double build's atan: 1 / (2 * 13 + 1). */
const tire_real_t tire_inv_int[28] = {
    TIRE_R(0.0), TIRE_R(1), TIRE_R(0.5), TIRE_R(0.33333333333333331), TIRE_R(0.25), TIRE_R(0.20000000000000001), TIRE_R(0.16666666666666666), TIRE_R(0.14285714285714285), TIRE_R(0.125), TIRE_R(0.1111111111111111), TIRE_R(0.10000000000000001), TIRE_R(0.090909090909090912), TIRE_R(0.083333333333333329), TIRE_R(0.076923076923076927), TIRE_R(0.071428571428571425), TIRE_R(0.066666666666666666), TIRE_R(0.0625), TIRE_R(0.058823529411764705), TIRE_R(0.055555555555555552), TIRE_R(0.052631578947368418), TIRE_R(0.050000000000000003), TIRE_R(0.047619047619047616), TIRE_R(0.045454545454545456), TIRE_R(0.043478260869565216), TIRE_R(0.041666666666666664), TIRE_R(0.040000000000000001), TIRE_R(0.038461538461538464), TIRE_R(0.037037037037037035)};

static tire_bits_t bits_of(tire_real_t x)
{
    tire_real_bits_t u; /* cppcheck-suppress misra-c2012-19.2 ; deviation D4 */
    u.real = x;
    return u.bits;
}

static tire_real_t real_of(tire_bits_t b)
{
    tire_real_bits_t u; /* cppcheck-suppress misra-c2012-19.2 ; deviation D4 */
    u.bits = b;
    return u.real;
}

static int32_t exponent_field(tire_real_t x)
{
    const tire_bits_t field = (bits_of(x) >> TIRE_MANT_BITS) & (tire_bits_t)TIRE_EXP_MASK;
    return (int32_t)field;
}

/* 2^k for k in the normal range; the caller guarantees the range. */
static tire_real_t pow2i(int32_t k)
{
    const int32_t biased = k + TIRE_EXP_BIAS;
    const tire_bits_t field = (tire_bits_t)(uint32_t)biased;
    return real_of(field << TIRE_MANT_BITS);
}

/* Round to nearest integer for |x| < 2^30, ties away from zero. */
static int32_t round_to_i32(tire_real_t x)
{
    return (x >= TIRE_R(0.0)) ? (int32_t)(x + TIRE_R(0.5)) : -(int32_t)(TIRE_R(0.5) - x);
}

tire_real_t tire_inf(void)
{
    return real_of((tire_bits_t)TIRE_EXP_MASK << TIRE_MANT_BITS);
}

tire_real_t tire_nan(void)
{
    /* exponent all ones, top mantissa bit set: quiet NaN */
    return real_of(((tire_bits_t)TIRE_EXP_MASK << TIRE_MANT_BITS) | ((tire_bits_t)1U << (TIRE_MANT_BITS - 1U)));
}

/* cppcheck-suppress misra-c2012-8.7 ; deviation D1: public API, called from outside core/ */
tire_real_t tire_exp(tire_real_t x)
{
    tire_real_t result;
    if (!tire_isfinite(x)) {
        result = (x > TIRE_R(0.0)) ? TIRE_REAL_MAX : TIRE_R(0.0);
    } else if (x < TIRE_EXP_MIN_ARG) {
        result = TIRE_R(0.0); /* below the smallest normal: flushed, like FTZ hardware */
    } else if (x > TIRE_EXP_MAX_ARG) {
        result = TIRE_REAL_MAX;
    } else {
        const int32_t k = round_to_i32(x / TIRE_LN2);
        const tire_real_t kr = (tire_real_t)k;
        const tire_real_t r = (x - (kr * TIRE_LN2_HI)) - (kr * TIRE_LN2_LO);
        /* Horner form of sum r^i / i! for i = 0 .. TIRE_EXP_TERMS. */
        tire_real_t p = TIRE_R(1.0);
        for (uint32_t i = TIRE_EXP_TERMS; i > 0U; i--) {
            p = TIRE_R(1.0) + (r * p * tire_inv_int[i]);
        }
        /* 2^k may leave the normal range at the limits: scale in two halves. */
        const int32_t k_half = k / 2;
        result = (p * pow2i(k_half)) * pow2i(k - k_half);
    }
    return result;
}

#if !TIRE_REAL_DOUBLE
/* Entry i: the bits of the float nearest 2^(-i/64), plus i << 17; the shift
 * of round(y) in tire_exp_neg_inline takes i << 17 off again and (n div 64)
 * << 23 off the exponent. tests/test_math.c recomputes every entry. */
const uint32_t tire_exp2_neg64[64] = {
    0x3F800000U, 0x3F7F3E0CU, 0x3F7E83B3U, 0x3F7DD0DFU, 0x3F7D257DU, 0x3F7C8177U, 0x3F7BE4BAU, 0x3F7B4F30U,
    0x3F7AC0C7U, 0x3F7A396AU, 0x3F79B907U, 0x3F793F89U, 0x3F78CCDFU, 0x3F7860F5U, 0x3F77FBB8U, 0x3F779D16U,
    0x3F7744FDU, 0x3F76F35BU, 0x3F76A81EU, 0x3F766334U, 0x3F76248CU, 0x3F75EC15U, 0x3F75B9BEU, 0x3F758D75U,
    0x3F75672AU, 0x3F7546CDU, 0x3F752C4DU, 0x3F75179AU, 0x3F7508A4U, 0x3F74FF5BU, 0x3F74FBAFU, 0x3F74FD92U,
    0x3F7504F3U, 0x3F7511C4U, 0x3F7523F6U, 0x3F753B79U, 0x3F75583FU, 0x3F757A3AU, 0x3F75A15BU, 0x3F75CD94U,
    0x3F75FED7U, 0x3F763516U, 0x3F767043U, 0x3F76B051U, 0x3F76F532U, 0x3F773EDAU, 0x3F778D3AU, 0x3F77E046U,
    0x3F7837F0U, 0x3F78942DU, 0x3F78F4F0U, 0x3F795A2BU, 0x3F79C3D3U, 0x3F7A31DCU, 0x3F7AA43AU, 0x3F7B1ADFU,
    0x3F7B95C2U, 0x3F7C14D5U, 0x3F7C980FU, 0x3F7D1F62U, 0x3F7DAAC3U, 0x3F7E3A29U, 0x3F7ECD87U, 0x3F7F64D2U,
};
#endif

tire_real_t tire_exp_neg(tire_real_t t)
{
    return tire_exp_neg_inline(t);
}

/* cppcheck-suppress misra-c2012-8.7 ; deviation D1: public API, called from outside core/ */
tire_real_t tire_log(tire_real_t x)
{
    tire_real_t result;
    if (!(x > TIRE_R(0.0))) {
        result = -TIRE_REAL_MAX;
    } else if (!tire_isfinite(x)) {
        result = TIRE_REAL_MAX;
    } else if (exponent_field(x) == 0) { /* subnormal: scale into the normal range */
        result = tire_log_normal(x * pow2i((int32_t)TIRE_MANT_BITS)) - ((tire_real_t)TIRE_MANT_BITS * TIRE_LN2);
    } else {
        result = tire_log_normal(x);
    }
    return result;
}

tire_real_t tire_pow(tire_real_t x, tire_real_t y)
{
    return (x > TIRE_R(0.0)) ? tire_exp(y * tire_log(x)) : TIRE_R(0.0);
}

tire_real_t tire_sqrt(tire_real_t x)
{
    tire_real_t result = TIRE_R(0.0);
    if (!tire_isfinite(x)) {
        result = (x > TIRE_R(0.0)) ? x : TIRE_R(0.0);
    } else if (x > TIRE_R(0.0)) {
        int32_t e_adjust = 0;
        tire_real_t xn = x;
        if (exponent_field(xn) == 0) {
            xn *= pow2i((int32_t)TIRE_MANT_BITS);
            e_adjust = -(int32_t)TIRE_MANT_BITS; /* even: halves exactly */
        }
        int32_t e = (exponent_field(xn) - TIRE_EXP_BIAS) + e_adjust;
        tire_bits_t b = bits_of(xn);
        b &= ~((tire_bits_t)TIRE_EXP_MASK << TIRE_MANT_BITS);
        b |= (tire_bits_t)(uint32_t)TIRE_EXP_BIAS << TIRE_MANT_BITS;
        tire_real_t m = real_of(b); /* [1, 2) */
        if ((e % 2) != 0) {
            m *= TIRE_R(2.0); /* x = m 2^e with e even and m in [1, 4) */
            e -= 1;
        }
        /* Chord of sqrt on [1, 4] lifted by 0.04: within 4 % there; each Newton
         * step squares the relative error (4e-2, 8e-4, 3e-7, 5e-14, ...). */
        tire_real_t r = TIRE_R(0.7066666666666667) + (m / TIRE_R(3.0));
        for (uint32_t i = 0U; i < TIRE_SQRT_NEWTON; i++) {
            r = TIRE_R(0.5) * (r + (m / r));
        }
        result = r * pow2i(e / 2);
    } else {
        /* zero, negative: 0 */
    }
    return result;
}

/* Reduces x to r in [-pi/4, pi/4] with x = r + quadrant * pi/2. */
static tire_real_t reduce_quadrant(tire_real_t x, uint32_t *quadrant)
{
    const int32_t k = round_to_i32(x * (TIRE_R(2.0) / TIRE_PI));
    const tire_real_t kr = (tire_real_t)k;
    *quadrant = (uint32_t)k & 3U;
    return (x - (kr * TIRE_PIO2_HI)) - (kr * TIRE_PIO2_LO);
}

/* The series of sin and 1 - cos on [-pi/4, pi/4] are tire_sin_series and
 * tire_vers_series (tire_math.h); cos r = 1 - (1 - cos r) in float, and its own
 * Horner loop in double. */
#if TIRE_REAL_DOUBLE
static tire_real_t cos_reduced(tire_real_t r)
{
    const tire_real_t r2 = r * r;
    tire_real_t p = TIRE_R(1.0);
    for (uint32_t i = TIRE_TRIG_TERMS; i > 0U; i--) {
        const size_t k = (size_t)2U * i;
        p = TIRE_R(1.0) - (r2 * p * tire_inv_int[k - 1U] * tire_inv_int[k]);
    }
    return p;
}
#else
static tire_real_t cos_reduced(tire_real_t r)
{
    return TIRE_R(1.0) - tire_vers_series(r);
}
#endif

/* Both functions share the quadrant table: sin(x + q pi/2) and cos = sin(x + pi/2). */
static tire_real_t sin_quadrant(tire_real_t r, uint32_t quadrant)
{
    tire_real_t result;
    switch (quadrant & 3U) {
    case 0U:
        result = tire_sin_series(r);
        break;
    case 1U:
        result = cos_reduced(r);
        break;
    case 2U:
        result = -tire_sin_series(r);
        break;
    default:
        result = -cos_reduced(r);
        break;
    }
    return result;
}

/* Beyond this |x| the reduction loses all digits; the model never goes near it. */
#define TIRE_TRIG_MAX_ARG TIRE_R(1.0e5)

tire_real_t tire_sin(tire_real_t x)
{
    uint32_t quadrant = 0U;
    const tire_real_t xs = tire_clamp(x, -TIRE_TRIG_MAX_ARG, TIRE_TRIG_MAX_ARG);
    const tire_real_t r = reduce_quadrant(xs, &quadrant);
    return sin_quadrant(r, quadrant);
}

tire_real_t tire_cos(tire_real_t x)
{
    uint32_t quadrant = 0U;
    const tire_real_t xs = tire_clamp(x, -TIRE_TRIG_MAX_ARG, TIRE_TRIG_MAX_ARG);
    const tire_real_t r = reduce_quadrant(xs, &quadrant);
    return sin_quadrant(r, quadrant + 1U);
}

/* sin and cos of one angle with one range reduction: the same values as
 * tire_sin(x) and tire_cos(x). */
void tire_sincos(tire_real_t x, tire_real_t *sin_x, tire_real_t *cos_x)
{
    uint32_t quadrant = 0U;
    const tire_real_t xs = tire_clamp(x, -TIRE_TRIG_MAX_ARG, TIRE_TRIG_MAX_ARG);
    const tire_real_t r = reduce_quadrant(xs, &quadrant);
    *sin_x = sin_quadrant(r, quadrant);
    *cos_x = sin_quadrant(r, quadrant + 1U);
}

/* atan a / a = sum (-a^2)^i / (2i + 1), i = 0 .. TIRE_ATAN_TERMS, in a2 = a^2. */
#if TIRE_REAL_DOUBLE
static tire_real_t atan_series(tire_real_t a2)
{
    tire_real_t p = TIRE_R(0.0);
    for (uint32_t i = TIRE_ATAN_TERMS; i > 0U; i--) {
        p = tire_inv_int[(2U * i) + 1U] - (a2 * p);
    }
    return TIRE_R(1.0) - (a2 * p);
}
#else
/* Float: the seven terms written out (the same operations, the same value). */
static tire_real_t atan_series(tire_real_t a2)
{
    tire_real_t p = tire_inv_int[15];
    p = tire_inv_int[13] - (a2 * p);
    p = tire_inv_int[11] - (a2 * p);
    p = tire_inv_int[9] - (a2 * p);
    p = tire_inv_int[7] - (a2 * p);
    p = tire_inv_int[5] - (a2 * p);
    p = tire_inv_int[3] - (a2 * p);
    return TIRE_R(1.0) - (a2 * p);
}
#endif

/* atan for t >= 0: reflect at 1, shift by pi/6 past tan(pi/12), then series. */
static tire_real_t atan_nonneg(tire_real_t t)
{
    tire_real_t offset = TIRE_R(0.0);
    tire_real_t sign = TIRE_R(1.0);
    tire_real_t a = t;
    if (a > TIRE_R(1.0)) {
        a = TIRE_R(1.0) / a;
        offset = TIRE_PI / TIRE_R(2.0);
        sign = TIRE_R(-1.0);
    }
    tire_real_t shift = TIRE_R(0.0);
    if (a > TIRE_TAN_PI12) {
        a = ((a * TIRE_SQRT3) - TIRE_R(1.0)) / (a + TIRE_SQRT3);
        shift = TIRE_PI / TIRE_R(6.0);
    }
    const tire_real_t atan_a = a * atan_series(a * a);
    return offset + (sign * (shift + atan_a));
}

tire_real_t tire_acos_one_minus(tire_real_t u, tire_real_t *sin_theta)
{
    const tire_real_t uc = tire_clamp(u, TIRE_R(0.0), TIRE_R(2.0));
    const tire_real_t s = tire_sqrt(uc * (TIRE_R(2.0) - uc));
    *sin_theta = s;
    tire_real_t theta = TIRE_PI;
    if (uc < TIRE_R(2.0)) {
        /* tan(theta / 2) = sin theta / (1 + cos theta) = s / (2 - u) */
        theta = TIRE_R(2.0) * atan_nonneg(s / (TIRE_R(2.0) - uc));
    }
    return theta;
}

tire_real_t tire_acos(tire_real_t x)
{
    const tire_real_t c = tire_clamp(x, TIRE_R(-1.0), TIRE_R(1.0));
    tire_real_t result = TIRE_PI;
    if (c > TIRE_R(-1.0)) {
        /* acos c = 2 atan sqrt((1 - c) / (1 + c)): accurate near c = 1 (small sinkage) */
        result = TIRE_R(2.0) * atan_nonneg(tire_sqrt((TIRE_R(1.0) - c) / (TIRE_R(1.0) + c)));
    }
    return result;
}
