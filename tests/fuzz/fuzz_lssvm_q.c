/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the integer LSSVM map on arbitrary Q inputs against the
 * float path: it must saturate, never wrap, and stay within its stated bound. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "tire_lssvm.h"
#include "math/tire_math.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    while (size >= sizeof(int32_t) * TIRE_LSSVM_IN) {
        int32_t x[TIRE_LSSVM_IN];
        memcpy(x, data, sizeof x);
        data += sizeof x;
        size -= sizeof x;
        int32_t y[TIRE_LSSVM_OUT];
        int32_t jac[TIRE_LSSVM_OUT][TIRE_LSSVM_IN];
        uint32_t st = 0U;
        if (tire_lssvm_eval_q(&tire_lssvm_default, x, y, jac, &st) != TIRE_OK) {
            abort();
        }
        /* differential: the float path on the same input, saturated like the Q16.15 output */
        static const unsigned frac[TIRE_LSSVM_IN] = {24U, 24U, 24U, 20U, 20U, 20U, 8U};
        tire_real_t xf[TIRE_LSSVM_IN];
        for (unsigned i = 0; i < TIRE_LSSVM_IN; i++) {
            xf[i] = (tire_real_t)x[i] / (tire_real_t)(1UL << frac[i]);
        }
        tire_real_t yf[TIRE_LSSVM_OUT];
        uint32_t stf = 0U;
        (void)tire_lssvm_eval(&tire_lssvm_default, xf, yf, NULL, &stf);
        for (unsigned o = 0; o < TIRE_LSSVM_OUT; o++) {
            double alpha_sum = 0.0;
            for (uint32_t j = 0; j < tire_lssvm_default.sv_count; j++) {
                alpha_sum += fabs((double)tire_lssvm_default.alpha[(j * 3U) + o]);
            }
            const double ref = fmax(-65536.0, fmin(65535.99997, (double)yf[o]));
            const double tol = (double)tire_lssvm_default.fixed_bound[o] + (alpha_sum * 0x1p-20) + 1.0 +
                               1e-4 * fabs(ref); /* float rounding of the far-outside linear part */
            if (fabs(((double)y[o] / 32768.0) - ref) > tol) {
                abort();
            }
        }
    }
    return 0;
}
