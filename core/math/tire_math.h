/* SPDX-License-Identifier: MIT */
/*
 * tire_math.h - the core's own elementary functions (no libm in firmware).
 *
 * Accuracy, measured by tests/test_math.c against the host libm over the
 * ranges the model uses, is listed in docs/design.md "Math functions". Arguments
 * outside a function's domain give a finite, documented value, never NaN.
 */
#ifndef TIRE_MATH_H
#define TIRE_MATH_H

#include <float.h>

#include "tire.h"

#define TIRE_PI TIRE_R(3.14159265358979323846)

#if TIRE_REAL_DOUBLE
typedef uint64_t tire_bits_t;
#define TIRE_MANT_BITS 52U
#define TIRE_EXP_MASK 0x7FFU
#define TIRE_EXP_BIAS 1023
#define TIRE_LOG_TERMS 10U /* t^20/21 < 2^-53 for |t| <= 0.1716 */
#else
typedef uint32_t tire_bits_t;
#define TIRE_MANT_BITS 23U
#define TIRE_EXP_MASK 0xFFU
#define TIRE_EXP_BIAS 127
#endif
#define TIRE_LN2 TIRE_R(0.6931471805599453094)
#define TIRE_SQRT2 TIRE_R(1.4142135623730950488)
/* A union reads the IEEE-754 bits of a real without libc (memcpy); both
 * members have the same size (static assert in tire_math.c). */
/* cppcheck-suppress misra-c2012-19.2 ; deviation D4: bit access to a real */
typedef union {
    tire_real_t real;
    tire_bits_t bits;
} tire_real_bits_t;

/* 1/i for the series coefficients (no division in the loops); index 0 unused. */
extern const tire_real_t tire_inv_int[28];

/* The small helpers are inline: the tick calls them in its inner loops. */

/* True unless x is NaN or +-Inf (bit test: safe under -ffast-math too). */
static inline bool tire_isfinite(tire_real_t x)
{
    tire_real_bits_t u; /* cppcheck-suppress misra-c2012-19.2 ; deviation D4 */
    u.real = x;
    return ((u.bits >> TIRE_MANT_BITS) & (tire_bits_t)TIRE_EXP_MASK) != (tire_bits_t)TIRE_EXP_MASK;
}

static inline tire_real_t tire_fabs(tire_real_t x)
{
    return (x < TIRE_R(0.0)) ? -x : x;
}

static inline tire_real_t tire_fmax(tire_real_t a, tire_real_t b)
{
    return (b > a) ? b : a;
}

/* lo <= hi assumed; NaN maps to lo. */
static inline tire_real_t tire_clamp(tire_real_t x, tire_real_t lo, tire_real_t hi)
{
    tire_real_t r = lo; /* NaN fails both comparisons below and stays at lo */
    if (x > lo) {
        r = (x < hi) ? x : hi;
    }
    return r;
}

/* a b + c rounded once (IEEE-754 fusedMultiplyAdd), the same bits on the
 * Cortex-M4F and on a host, so that the firmware, a host build of the core
 * and the Linux node agree (the golden CAN frames, docs/design.md
 * "Numbers"). Float: the FPU's VFMA where the compiler has a hardware fma
 * (__FP_FAST_FMAF: the Cortex-M4F), else in double: a b is exact there (24 +
 * 24 bits), and the sum's rounding to double then to float is a double
 * rounding only when the double lands exactly on a float tie (mantissa bits
 * 28..0 = 1 0...0) while the exact sum is not there (two-sum error e != 0);
 * one double ulp towards e breaks the false tie. Exact for normal float
 * results (the sums of the core have no others). Needs double arithmetic
 * without excess precision (FLT_EVAL_METHOD 0: SSE2, AArch64). A target
 * without an FPU (__SOFTFP__: the Cortex-M3 and M0 builds) takes the
 * unfused a b + c (the fused form, emulated there in double, is dearer);
 * so does a host with excess precision (x87, -m32), whose float
 * arithmetic differs from the M4F's anyway. Their float results differ from
 * the M4F's in the last bits (no frame comparison depends on them: the M3
 * and M0 run the fixed-point link). Double build: the unfused a b + c as
 * well (the reference). TIRE_FMA_FUSED says which one a build has. */
#if TIRE_REAL_DOUBLE || defined(__SOFTFP__) || (defined(FLT_EVAL_METHOD) && (FLT_EVAL_METHOD != 0))
#define TIRE_FMA_FUSED 0
#else
#define TIRE_FMA_FUSED 1
#endif
#if !TIRE_FMA_FUSED
static inline tire_real_t tire_fma(tire_real_t a, tire_real_t b, tire_real_t c)
{
    return (a * b) + c;
}
#elif defined(__FP_FAST_FMAF)
static inline tire_real_t tire_fma(tire_real_t a, tire_real_t b, tire_real_t c)
{
    return __builtin_fmaf(a, b, c);
}
#else
/* cppcheck-suppress misra-c2012-19.2 ; deviation D4: bit access to a real */
typedef union {
    double real;
    uint64_t bits;
} tire_double_bits_t;

static inline tire_real_t tire_fma(tire_real_t a, tire_real_t b, tire_real_t c)
{
    const double p = (double)a * (double)b;
    const double cd = (double)c;
    tire_double_bits_t s; /* cppcheck-suppress misra-c2012-19.2 ; deviation D4 */
    s.real = p + cd;
    const double bv = s.real - p;
    const double e = (p - (s.real - bv)) + (cd - bv); /* s + e = p + c exactly (Knuth's two-sum) */
    if (((s.bits & 0x1FFFFFFFULL) == 0x10000000ULL) && ((e > 0.0) || (e < 0.0))) {
        const bool away = (e > 0.0) == (s.real > 0.0); /* the exact sum lies further from zero */
        s.bits = away ? (s.bits + 1U) : (s.bits - 1U);
    }
    return (tire_real_t)s.real;
}
#endif

/* e^x; 0 below the underflow limit, the largest finite value above overflow. */
tire_real_t tire_exp(tire_real_t x);

#if !TIRE_REAL_DOUBLE
/* 2^(-i/64) for i = 0 .. 63 as float bits, plus i << 17 (tire_exp_neg_inline). */
extern const uint32_t tire_exp2_neg64[64];
/* From here on e^-t is below the smallest normal float (e^-87.34 = 2^-126): 0. */
#define TIRE_EXP_NEG_MAX TIRE_R(87.336544750553108987)
#endif

/* e^-t for t >= 0 or NaN (NaN and t beyond 87.34 give 0; negative t is not
 * allowed: the kernel sums and the shear pass sums of squares and absolute
 * values). Inline for the kernel sums and the soil stresses, where it is
 * called most. Double: tire_exp(-t). Float: with n = round(64 t log2 e),
 * e^-t = 2^(-n/64) e^x, x = n ln2 / 64 - t in [-ln2/128, ln2/128]; 2^(-n/64)
 * is the table entry n mod 64 with (n div 64) taken off its exponent, e^x =
 * 1 + (x + x^2/2) (truncation x^3/6 <= 2.6e-8 relative), both sums fused
 * (tire_fma: the M4F's fused multiply-add). The argument is
 * reduced as y = 64 t log2 e, whose rounding costs t 6e-8 relative: the
 * absolute error stays below 2.2e-8 (at t = 1), no larger than that of the t
 * the callers compute (docs/design.md "Math functions" has the measured error). */
static inline tire_real_t tire_exp_neg_nonneg(tire_real_t t)
{
#if TIRE_REAL_DOUBLE
    return tire_exp(-t); /* NaN gives 0 */
#else
    tire_real_t result = TIRE_R(0.0);
    if (t < TIRE_EXP_NEG_MAX) { /* false for NaN */
        const tire_real_t y = t * TIRE_R(92.332482616893656); /* 64 log2 e */
        /* 1.5 * 2^23 + y puts round(y) (< 2^15 here) into the low mantissa bits */
        const tire_real_t m = y + TIRE_R(12582912.0);
        const tire_real_t n = m - TIRE_R(12582912.0); /* round(y), exactly */
        const tire_real_t x = (n - y) * TIRE_R(0.010830424696249146); /* -(t - n ln2 / 64) */
        tire_real_bits_t u; /* cppcheck-suppress misra-c2012-19.2 ; deviation D4 */
        u.real = m;
        /* (m's bits) << 17 is round(y) << 17: the bits of 1.5 * 2^23 shift out */
        const uint32_t n_bits = u.bits;
        u.bits = tire_exp2_neg64[n_bits & 63U] - (n_bits << 17U);
        const tire_real_t p = tire_fma(TIRE_R(0.5) * x, x, x); /* e^x - 1 to x^2 / 2 */
        result = tire_fma(u.real, p, u.real);
    }
    return result;
#endif
}

/* e^-t for any t: 1 for t <= 0, otherwise tire_exp_neg_nonneg. */
static inline tire_real_t tire_exp_neg_inline(tire_real_t t)
{
    const tire_real_t tc = (t <= TIRE_R(0.0)) ? TIRE_R(0.0) : t; /* NaN stays NaN: 0 */
    return tire_exp_neg_nonneg(tc);
}
/* The same as tire_exp_neg_inline, as a function. */
tire_real_t tire_exp_neg(tire_real_t t);
/* atanh t / t = sum t^2i / (2i + 1), i = 0 .. the terms the type needs, in
 * t2 = t^2 (|t| <= 0.1716 in tire_log_normal). */
#if TIRE_REAL_DOUBLE
static inline tire_real_t tire_atanh_series(tire_real_t t2)
{
    tire_real_t s = TIRE_R(0.0);
    for (uint32_t i = TIRE_LOG_TERMS; i > 0U; i--) {
        s = tire_inv_int[(2U * i) + 1U] + (t2 * s);
    }
    return TIRE_R(1.0) + (t2 * s);
}
#else
/* Float: five terms written out (the loop and its table loads cost more on
 * the M4F). */
static inline tire_real_t tire_atanh_series(tire_real_t t2)
{
    tire_real_t s = tire_inv_int[11];
    s = tire_fma(t2, s, tire_inv_int[9]);
    s = tire_fma(t2, s, tire_inv_int[7]);
    s = tire_fma(t2, s, tire_inv_int[5]);
    s = tire_fma(t2, s, tire_inv_int[3]);
    return tire_fma(t2, s, TIRE_R(1.0));
}
#endif

/* log x for a positive, normal, finite x (the caller guarantees it): x = m
 * 2^e with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh t, t = (m - 1) / (m +
 * 1), |t| <= 0.1716. Inline for the soil stresses; tire_log adds the checks. */
static inline tire_real_t tire_log_normal(tire_real_t x)
{
    tire_real_bits_t u; /* cppcheck-suppress misra-c2012-19.2 ; deviation D4 */
    u.real = x;
    const tire_bits_t field = (u.bits >> TIRE_MANT_BITS) & (tire_bits_t)TIRE_EXP_MASK;
    const int32_t e_field = (int32_t)field;
    u.bits &= ~((tire_bits_t)TIRE_EXP_MASK << TIRE_MANT_BITS);
    u.bits |= (tire_bits_t)(uint32_t)TIRE_EXP_BIAS << TIRE_MANT_BITS;
    tire_real_t m = u.real; /* [1, 2) */
    int32_t e = e_field - TIRE_EXP_BIAS;
    if (m > TIRE_SQRT2) {
        m *= TIRE_R(0.5);
        e += 1;
    }
    const tire_real_t t = (m - TIRE_R(1.0)) / (m + TIRE_R(1.0));
    return tire_fma((tire_real_t)e, TIRE_LN2, TIRE_R(2.0) * t * tire_atanh_series(t * t));
}

/* Natural logarithm; x <= 0 gives the most negative finite value. */
tire_real_t tire_log(tire_real_t x);
/* x^y for x > 0; 0 for x <= 0 (the soil formulas clamp the base at 0). */
tire_real_t tire_pow(tire_real_t x, tire_real_t y);
/* Square root; 0 for x <= 0. */
tire_real_t tire_sqrt(tire_real_t x);
tire_real_t tire_sin(tire_real_t x);
tire_real_t tire_cos(tire_real_t x);
/* Both at once, one range reduction: the values of tire_sin and tire_cos. */
void tire_sincos(tire_real_t x, tire_real_t *sin_x, tire_real_t *cos_x);

#define TIRE_PIO4 TIRE_R(0.78539816339744830962)

#if TIRE_REAL_DOUBLE
#define TIRE_TRIG_TERMS 9U /* (pi/4)^18/18! < 2^-53 */
/* Taylor series of sin on [-pi/4, pi/4]. */
static inline tire_real_t tire_sin_series(tire_real_t r)
{
    const tire_real_t r2 = r * r;
    tire_real_t p = TIRE_R(1.0);
    for (uint32_t i = TIRE_TRIG_TERMS; i > 0U; i--) {
        const uint32_t k = 2U * i;
        p = TIRE_R(1.0) - (r2 * p * tire_inv_int[k] * tire_inv_int[k + 1U]);
    }
    return r * p;
}

/* 1 - cos r on [-pi/4, pi/4] from the cos series without its leading 1. */
static inline tire_real_t tire_vers_series(tire_real_t r)
{
    const tire_real_t r2 = r * r;
    tire_real_t p = TIRE_R(1.0);
    for (uint32_t i = TIRE_TRIG_TERMS; i > 1U; i--) {
        const uint32_t k = 2U * i;
        p = TIRE_R(1.0) - (r2 * p * tire_inv_int[k - 1U] * tire_inv_int[k]);
    }
    return r2 * p * TIRE_R(0.5);
}
#else
/* Float: polynomials written out (no loop, no table loads), one term shorter
 * than the Taylor series of the same accuracy: near-minimax in relative
 * error on [0, pi/4] (iteratively reweighted least squares on Chebyshev
 * nodes; both functions are odd / even, so the fit holds on [-pi/4, pi/4]).
 * sin r = r - r^3 P(r^2), P of degree 2 (fit error 3e-9; the Taylor series
 * needs degree 3), 1 - cos r = r^2 V(r^2), V of degree 3 (fit error 9e-10;
 * Taylor: degree 4). In float the rounding dominates: 7.0e-8 and 1.4e-7
 * relative at most, as with the Taylor series (tests/test_math.c measures). */
static inline tire_real_t tire_sin_series(tire_real_t r)
{
    const tire_real_t r2 = r * r;
    tire_real_t p = TIRE_R(1.951522927691792e-4);
    p = TIRE_R(8.332160287257325e-3) - (r2 * p);
    p = TIRE_R(0.16666654600072692) - (r2 * p);
    return r - ((r * r2) * p);
}

static inline tire_real_t tire_vers_series(tire_real_t r)
{
    const tire_real_t r2 = r * r;
    tire_real_t p = TIRE_R(2.4488755328408787e-5);
    p = TIRE_R(1.3887854488995877e-3) - (r2 * p);
    p = TIRE_R(4.1666658576888206e-2) - (r2 * p);
    p = TIRE_R(0.500000000252911) - (r2 * p);
    return r2 * p;
}
#endif

/* sin x and 1 - cos x, the second without cancellation for small x (the
 * contact arc's angles measured from its ends, tire_terrain.c): on [-pi/4,
 * pi/4] straight from the series, beyond it through tire_sincos. */
static inline void tire_sin_vers(tire_real_t x, tire_real_t *sin_x, tire_real_t *vers_x)
{
    if (tire_fabs(x) <= TIRE_PIO4) {
        *sin_x = tire_sin_series(x);
        *vers_x = tire_vers_series(x);
    } else {
        tire_real_t c = TIRE_R(1.0);
        tire_sincos(x, sin_x, &c);
        *vers_x = TIRE_R(1.0) - c;
    }
}
/* Arc cosine in [0, pi]; the argument is clamped into [-1, 1]. */
tire_real_t tire_acos(tire_real_t x);
/* theta = acos(1 - u) for u in [0, 2] (clamped) and sin theta = sqrt(u (2 -
 * u)): the contact arc's angle of a sinkage u = h / R and its sine, with
 * neither 1 - u nor 1 - cos theta cancelling for small u. */
tire_real_t tire_acos_one_minus(tire_real_t u, tire_real_t *sin_theta);

#endif /* TIRE_MATH_H */
