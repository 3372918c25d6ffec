/*
 * tire_math.h - the core's own elementary functions (no libm in firmware).
 *
 * Accuracy, measured by tests/test_math.c against the host libm over the
 * ranges the model uses, is listed in README "Math functions". Arguments
 * outside a function's domain give a finite, documented value, never NaN.
 */
#ifndef TIRE_MATH_H
#define TIRE_MATH_H

#include "tire.h"

#define TIRE_PI TIRE_R(3.14159265358979323846)

/* True unless x is NaN or +-Inf (bit test: safe under -ffast-math too). */
bool tire_isfinite(tire_real_t x);

tire_real_t tire_fabs(tire_real_t x);
tire_real_t tire_fmin(tire_real_t a, tire_real_t b);
tire_real_t tire_fmax(tire_real_t a, tire_real_t b);
/* lo <= hi assumed; NaN maps to lo. */
tire_real_t tire_clamp(tire_real_t x, tire_real_t lo, tire_real_t hi);

/* e^x; 0 below the underflow limit, the largest finite value above overflow. */
tire_real_t tire_exp(tire_real_t x);
/* e^-t for t >= 0, the same as tire_exp(-t) in double; in float a shorter
 * form for the kernel sums and soil stresses (t <= 0 gives 1, NaN 0). */
tire_real_t tire_exp_neg(tire_real_t t);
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
/* Arc cosine in [0, pi]; the argument is clamped into [-1, 1]. */
tire_real_t tire_acos(tire_real_t x);

#endif /* TIRE_MATH_H */
