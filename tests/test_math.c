/* SPDX-License-Identifier: MIT */
/* Error of the core's elementary functions against the host libm over the
 * ranges the model uses (docs/design.md "Math functions" lists the bounds). */
#include "harness.h"
#include "suites.h"
#include "math/tire_math.h"

#include <math.h>
#include <stdio.h>

#if TIRE_REAL_DOUBLE
#define BOUND(f32, f64) (f64)
#else
#define BOUND(f32, f64) (f32)
#endif

enum { SAMPLES = 20001 };

typedef tire_real_t (*unary_fn)(tire_real_t);
typedef double (*libm_fn)(double);

/* Max error of f against ref on [lo, hi]: relative when rel, else absolute
 * where |ref| <= 1 and relative beyond (the rounding of large results). */
static double max_error(unary_fn f, libm_fn ref, double lo, double hi, bool rel)
{
    double worst = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const tire_real_t x = (tire_real_t)(lo + ((hi - lo) * i) / (SAMPLES - 1));
        const double want = ref((double)x); /* reference at the rounded argument */
        const double got = (double)f(x);
        double err = fabs(got - want);
        if (rel || (fabs(want) > 1.0)) {
            err /= fabs(want);
        }
        if (!(err <= worst)) { /* also catches NaN */
            worst = err;
        }
    }
    return worst;
}

static void report(const char *name, double err, const char *kind, double lo, double hi, double bound)
{
    printf("     %-5s max %s error %.2e on [%g, %g] (bound %.1e)\n", name, kind, err, lo, hi, bound);
    TH_CHECK(err <= bound);
}

static void test_exp(void)
{
    report("exp", max_error(tire_exp, exp, -80.0, 80.0, true), "rel", -80.0, 80.0,
           BOUND(3e-7, 5e-15));
    TH_NEAR(tire_exp(TIRE_R(-1e6)), 0.0, 0.0);
    TH_CHECK(tire_isfinite(tire_exp(TIRE_R(1e6))));
    TH_NEAR(tire_exp(TIRE_R(0.0)), 1.0, 0.0);
}

static tire_real_t exp_neg_core(tire_real_t t)
{
    return tire_exp_neg(t);
}

static double exp_neg_libm(double t)
{
    return exp(-t);
}

/* e^-t of the kernels and stresses. Float: relative error near the kernels'
 * range [0, 1], and relative to 1 + t on the whole range where the result is
 * normal: the reduction rounds y = 64 t log2 e, which costs t 6e-8 relative
 * (docs/design.md "Math functions"). */
static double exp_neg_scaled_error(void)
{
    double worst = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const tire_real_t t = (tire_real_t)((87.0 * i) / (SAMPLES - 1));
        const double want = exp(-(double)t);
        const double err = fabs((double)tire_exp_neg(t) - want) / (want * (1.0 + (double)t));
        worst = (err <= worst) ? worst : err; /* NaN counts */
    }
    return worst;
}

static void test_exp_neg(void)
{
    report("exp-", max_error(exp_neg_core, exp_neg_libm, 0.0, 1.0, true), "rel", 0.0, 1.0,
           BOUND(2e-7, 5e-15));
    printf("     exp-  max relative error / (1 + t) %.2e on [0, 87] (bound %.1e)\n", exp_neg_scaled_error(),
           BOUND(1.2e-7, 5e-15));
    TH_CHECK(exp_neg_scaled_error() <= BOUND(1.2e-7, 5e-15));
    TH_NEAR(tire_exp_neg(TIRE_R(0.0)), 1.0, 0.0);
    TH_NEAR(tire_exp_neg(TIRE_R(-3.0)), 1.0, 0.0); /* t <= 0 gives 1 */
    TH_NEAR(tire_exp_neg(TIRE_R(1e6)), 0.0, 0.0);
    /* normal up to the smallest normal float, e^-87.34 = 2^-126, flushed beyond */
    TH_REL(tire_exp_neg(TIRE_R(87.3)), exp(-(double)TIRE_R(87.3)), BOUND(88.3 * 1.2e-7, 5e-15));
    TH_NEAR(tire_exp_neg(TIRE_R(88.0)), BOUND(0.0, exp(-88.0)), BOUND(0.0, 1e-52));
#if !TIRE_REAL_DOUBLE
    /* the table of the float form: the bits of the float nearest 2^(-i/64), plus i << 17 */
    unsigned wrong = 0U;
    for (unsigned i = 0U; i < 64U; i++) {
        tire_real_bits_t b; /* the union of tire_math.h */
        b.real = (tire_real_t)exp2(-(double)i / 64.0);
        wrong += (tire_exp2_neg64[i] == b.bits + (i << 17U)) ? 0U : 1U;
    }
    TH_CHECK(wrong == 0U);
#endif
}

static void test_log(void)
{
    report("log", max_error(tire_log, log, 1e-6, 1.0, false), "abs", 1e-6, 1.0, BOUND(1.5e-7, 5e-16));
    report("log", max_error(tire_log, log, 1.0, 1e4, false), "abs", 1.0, 1e4, BOUND(1.5e-7, 5e-16));
    TH_CHECK(tire_isfinite(tire_log(TIRE_R(0.0))));
    TH_CHECK(tire_log(TIRE_R(-1.0)) < TIRE_R(-1e30));
    TH_NEAR(tire_log(TIRE_R(1.0)), 0.0, 0.0);
}

/* The soil exponents of the preset soils (core/tire_soil.c) on the base range (cos t - cos t1) in [0, 1]. */
static void test_pow(void)
{
    static const double exponents[] = {0.5, 0.7, 0.73, 0.793, 1.1};
    double worst = 0.0;
    for (unsigned e = 0; e < sizeof exponents / sizeof exponents[0]; e++) {
        for (int i = 1; i < SAMPLES; i++) {
            const double base = pow(10.0, -8.0 + (8.0 * i) / (SAMPLES - 1));
            const tire_real_t b = (tire_real_t)base;
            const tire_real_t n = (tire_real_t)exponents[e];
            const double want = pow((double)b, (double)n);
            const double err = fabs((double)tire_pow(b, n) - want) / want;
            worst = (err > worst) ? err : worst;
        }
    }
    report("pow", worst, "rel", 1e-8, 1.0, BOUND(4e-6, 1e-14));
    TH_NEAR(tire_pow(TIRE_R(0.0), TIRE_R(0.5)), 0.0, 0.0);
    TH_NEAR(tire_pow(TIRE_R(-1.0), TIRE_R(0.5)), 0.0, 0.0);
}

static void test_sqrt(void)
{
    report("sqrt", max_error(tire_sqrt, sqrt, 1e-10, 1.0, true), "rel", 1e-10, 1.0, BOUND(1.2e-7, 3e-16));
    report("sqrt", max_error(tire_sqrt, sqrt, 1.0, 1e6, true), "rel", 1.0, 1e6, BOUND(1.2e-7, 3e-16));
    TH_NEAR(tire_sqrt(TIRE_R(-4.0)), 0.0, 0.0);
    TH_NEAR(tire_sqrt(TIRE_R(0.0)), 0.0, 0.0);
    const tire_real_t tiny = TIRE_R(1e-40); /* subnormal in float */
    TH_REL(tire_sqrt(tiny), sqrt((double)tiny), 3e-7);
}

static void test_trig(void)
{
    report("sin", max_error(tire_sin, sin, -7.0, 7.0, false), "abs", -7.0, 7.0, BOUND(1.5e-7, 5e-16));
    report("cos", max_error(tire_cos, cos, -7.0, 7.0, false), "abs", -7.0, 7.0, BOUND(1.5e-7, 5e-16));
    report("acos", max_error(tire_acos, acos, -1.0, 1.0, false), "abs", -1.0, 1.0, BOUND(5e-7, 1e-15));
    /* Small sinkage: theta_1 = acos(1 - h / R) for h down to 1 um. */
    report("acos", max_error(tire_acos, acos, 0.99999, 0.9999999, true), "rel", 0.99999, 0.9999999,
           BOUND(3e-7, 1e-15));
    TH_NEAR(tire_acos(TIRE_R(2.0)), 0.0, 0.0);
    TH_NEAR(tire_acos(TIRE_R(-2.0)), 3.14159265358979, 1e-6);
}

/* The contact arc's angle acos(1 - u) and its sine sqrt(u (2 - u)) for a
 * sinkage u = h / R from 1e-7 to 1 (h <= R): absolute error of the angle,
 * relative of the sine (it starts at 4.5e-4 for u = 1e-7). */
static void test_acos_one_minus(void)
{
    double worst_angle = 0.0;
    double worst_sine = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const tire_real_t u = (tire_real_t)pow(10.0, -7.0 + (7.0 * i) / (SAMPLES - 1));
        tire_real_t sn = TIRE_R(-1.0);
        const double angle = (double)tire_acos_one_minus(u, &sn);
        const double ud = (double)u;
        worst_angle = fmax(worst_angle, fabs(angle - (2.0 * asin(sqrt(0.5 * ud))))); /* = acos(1 - u), exactly */
        const double want = sqrt(ud * (2.0 - ud));
        if (want > 0.0) {
            worst_sine = fmax(worst_sine, fabs((double)sn - want) / want);
        }
    }
    report("acos1", worst_angle, "abs", 1e-7, 1.0, BOUND(5e-7, 1e-15));
    report("sin1", worst_sine, "rel", 1e-7, 1.0, BOUND(2e-7, 5e-16));
    tire_real_t sn = TIRE_R(-1.0);
    TH_NEAR(tire_acos_one_minus(TIRE_R(0.0), &sn), 0.0, 0.0);
    TH_NEAR(sn, 0.0, 0.0);
    TH_NEAR(tire_acos_one_minus(TIRE_R(3.0), &sn), 3.14159265358979, 1e-6); /* clamped to 2 */
}

/* One range reduction for both: each agrees with libm as tire_sin and tire_cos do. */
static void test_sincos(void)
{
    double worst_sin = 0.0;
    double worst_cos = 0.0;
    for (int i = 0; i < SAMPLES; i++) {
        const tire_real_t x = (tire_real_t)(-7.0 + (14.0 * i) / (SAMPLES - 1));
        tire_real_t s = TIRE_R(2.0);
        tire_real_t c = TIRE_R(2.0);
        tire_sincos(x, &s, &c);
        worst_sin = fmax(worst_sin, fabs((double)s - sin((double)x)));
        worst_cos = fmax(worst_cos, fabs((double)c - cos((double)x)));
    }
    report("sin*", worst_sin, "abs", -7.0, 7.0, BOUND(1.5e-7, 5e-16));
    report("cos*", worst_cos, "abs", -7.0, 7.0, BOUND(1.5e-7, 5e-16));
}

/* tire_fma rounds once where the build fuses (TIRE_FMA_FUSED): the cases
 * where the double sum of the software path lands on a float tie (1 + 2^-11
 * + 2^-24 and a 2^-60 either side: a double rounding would give the even
 * neighbour both times), and products of 12-bit mantissas (exact in 24 bits)
 * with addends whose exact sum fits a double, where the correctly rounded
 * result is the double sum rounded once. Unfused builds (double, no FPU,
 * x87): a b + c, on values exact in any precision. */
static void test_fma(void)
{
#if TIRE_FMA_FUSED
    const tire_real_t a = TIRE_R(1.0) + TIRE_R(2.44140625e-4); /* 1 + 2^-12 */
    const tire_real_t tiny = TIRE_R(8.673617379884035e-19);   /* 2^-60 */
    const double up = 1.0 + ldexp(1.0, -11) + ldexp(1.0, -23);
    const double down = 1.0 + ldexp(1.0, -11);
    TH_NEAR(tire_fma(a, a, tiny), up, 0.0);
    TH_NEAR(tire_fma(a, a, -tiny), down, 0.0);
    TH_NEAR(tire_fma(-a, a, -tiny), -up, 0.0);
    TH_NEAR(tire_fma(-a, a, tiny), -down, 0.0);
    unsigned wrong = 0U;
    uint32_t seed = 12345U;
    for (int i = 0; i < SAMPLES; i++) {
        seed = (seed * 1103515245U) + 12345U;
        const double ma = (double)(2048U + ((seed >> 8) & 2047U)) * ldexp(1.0, (int)((seed >> 4) & 7U) - 14);
        seed = (seed * 1103515245U) + 12345U;
        const double mb = (double)(2048U + ((seed >> 8) & 2047U)) * ldexp(1.0, -(int)((seed >> 4) & 7U) - 11);
        seed = (seed * 1103515245U) + 12345U;
        const double mc = ((double)(seed >> 8) - 8388608.0) * ldexp(1.0, -(int)((seed >> 2) & 15U) - 24);
        const tire_real_t fa = (tire_real_t)ma;
        const tire_real_t fb = (tire_real_t)((seed & 1U) ? -mb : mb);
        const tire_real_t fc = (tire_real_t)mc;
        const float want = (float)(((double)fa * (double)fb) + (double)fc); /* exact in double: one rounding */
        const float got = tire_fma(fa, fb, fc);
        wrong += ((got < want) || (got > want)) ? 1U : 0U;
    }
    TH_CHECK(wrong == 0U);
#else
    TH_NEAR(tire_fma(TIRE_R(3.0), TIRE_R(5.0), TIRE_R(-2.0)), 13.0, 0.0);
    TH_NEAR(tire_fma(TIRE_R(0.5), TIRE_R(-0.25), TIRE_R(1.0)), 0.875, 0.0);
#endif
}

static void test_nonfinite(void)
{
    const tire_real_t inf = TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30) * TIRE_R(1e30);
    const tire_real_t nan = inf - inf;
    TH_CHECK(!tire_isfinite(inf));
    TH_CHECK(!tire_isfinite(nan));
    TH_CHECK(tire_isfinite(TIRE_R(1e-30)));
    TH_CHECK(tire_isfinite(tire_exp(nan)));
    TH_NEAR(tire_exp_neg(nan), 0.0, 0.0);
    TH_NEAR(tire_exp_neg(inf), 0.0, 0.0);
    tire_real_t s = TIRE_R(0.0);
    tire_real_t c = TIRE_R(0.0);
    tire_sincos(nan, &s, &c);
    TH_CHECK(tire_isfinite(s) && tire_isfinite(c));
    TH_CHECK(tire_isfinite(tire_log(nan)));
    TH_CHECK(tire_isfinite(tire_sin(nan)));
    TH_CHECK(tire_isfinite(tire_cos(inf)));
    TH_CHECK(tire_isfinite(tire_acos(nan)));
    TH_CHECK(tire_isfinite(tire_sqrt(nan)));
    TH_NEAR(tire_clamp(nan, TIRE_R(1.0), TIRE_R(2.0)), 1.0, 0.0);
}

void suite_math(void)
{
    th_run("math: exp", test_exp);
    th_run("math: e^-t of the kernels and stresses", test_exp_neg);
    th_run("math: log", test_log);
    th_run("math: pow on the soil exponents", test_pow);
    th_run("math: sqrt", test_sqrt);
    th_run("math: sin, cos, acos", test_trig);
    th_run("math: sin and cos from one reduction", test_sincos);
    th_run("math: acos(1 - u) and its sine for the contact arc", test_acos_one_minus);
    th_run("math: fused multiply-add rounds once", test_fma);
    th_run("math: non-finite arguments give finite results", test_nonfinite);
}
