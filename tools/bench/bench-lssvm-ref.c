/* SPDX-License-Identifier: MIT */
/*
 * bench-lssvm-ref.c - the LSSVM map in double with libm's exp (see the header).
 */
#include "bench-lssvm-ref.h"

#include <math.h>
#include <stddef.h>

void lssvm_ref_eval(const tire_lssvm_t *model, const double x[TIRE_LSSVM_IN], double y[TIRE_LSSVM_OUT],
                    double jac[TIRE_LSSVM_OUT][TIRE_LSSVM_IN])
{
    /* input normalisation: z-score / (sigma sqrt 2), one offset and gain per input */
    double u[TIRE_LSSVM_IN];
    double du[TIRE_LSSVM_IN]; /* du/dx */
    for (size_t i = 0; i < TIRE_LSSVM_IN; i++) {
        const double d = x[i] - (double)model->in_offset[i];
        const double c = (double)model->in_warp[i];
        const double g = (double)model->in_gain[i];
        u[i] = g * ((c > 0.0) ? asinh(c * d) : d); /* warped inputs: gain asinh(warp d) */
        du[i] = (c > 0.0) ? (g * c / sqrt(1.0 + (c * d * c * d))) : g;
    }
    /* alpha and bias are in output units: the output de-normalisation is in them */
    double sum[TIRE_LSSVM_OUT][TIRE_LSSVM_IN];
    for (size_t o = 0; o < TIRE_LSSVM_OUT; o++) {
        y[o] = (double)model->bias[o];
        for (size_t i = 0; i < TIRE_LSSVM_IN; i++) {
            y[o] += (double)model->lin[o][i] * u[i]; /* the linear term */
            sum[o][i] = 0.0;
        }
    }
    for (size_t j = 0; j < model->sv_count; j++) {
        double d[TIRE_LSSVM_IN];
        double t = 0.0;
        for (size_t i = 0; i < TIRE_LSSVM_IN; i++) {
            d[i] = u[i] - (double)model->sv[(j * TIRE_LSSVM_IN) + i];
            t += d[i] * d[i];
        }
        const double k = exp(-t);
        for (size_t o = 0; o < TIRE_LSSVM_OUT; o++) {
            const double w = (double)model->alpha[(j * TIRE_LSSVM_OUT) + o] * k;
            y[o] += w;
            for (size_t i = 0; i < TIRE_LSSVM_IN; i++) {
                sum[o][i] += w * d[i];
            }
        }
    }
    /* d/dx_i exp(-|u - u_j|^2) = -2 (u_i - u_ji) du_i/dx_i exp(-|u - u_j|^2), plus l_oi du_i/dx_i */
    for (size_t o = 0; o < TIRE_LSSVM_OUT; o++) {
        for (size_t i = 0; i < TIRE_LSSVM_IN; i++) {
            jac[o][i] = du[i] * ((double)model->lin[o][i] - (2.0 * sum[o][i]));
        }
    }
}
