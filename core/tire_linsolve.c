/*
 * tire_linsolve.c - Gaussian elimination with partial pivoting, sized for the
 * integrator's 5 x 5 velocity block and its 9 right-hand sides.
 */
#include "tire_linsolve.h"

#include "tire_math.h"

/* Pivots below this are treated as singular: far under any diagonal of
 * I - hJ, which is >= 1 for the dissipative ring model. */
#define TIRE_PIVOT_MIN TIRE_R(1.0e-12)

bool tire_solve_step(tire_real_t s[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT],
                     tire_real_t b[TIRE_VELOCITY_COUNT][TIRE_STATE_COUNT])
{
    bool ok = true;
    const uint32_t n = TIRE_VELOCITY_COUNT;
    for (uint32_t col = 0U; (col < n) && ok; col++) {
        uint32_t pivot = col;
        for (uint32_t row = col + 1U; row < n; row++) {
            if (tire_fabs(s[row][col]) > tire_fabs(s[pivot][col])) {
                pivot = row;
            }
        }
        if (!(tire_fabs(s[pivot][col]) > TIRE_PIVOT_MIN)) { /* also rejects NaN */
            ok = false;
        } else {
            /* Entries left of col are never read again: the swap skips them. */
            if (pivot != col) {
                for (uint32_t k = col; k < n; k++) {
                    const tire_real_t t = s[col][k];
                    s[col][k] = s[pivot][k];
                    s[pivot][k] = t;
                }
                for (uint32_t k = 0U; k < TIRE_STATE_COUNT; k++) {
                    const tire_real_t t = b[col][k];
                    b[col][k] = b[pivot][k];
                    b[pivot][k] = t;
                }
            }
            const tire_real_t inv = TIRE_R(1.0) / s[col][col];
            for (uint32_t row = col + 1U; row < n; row++) {
                const tire_real_t factor = s[row][col] * inv;
                if (tire_fabs(factor) > TIRE_R(0.0)) { /* the Table 1 link leaves most of S zero */
                    for (uint32_t k = col + 1U; k < n; k++) {
                        s[row][k] -= factor * s[col][k];
                    }
                    for (uint32_t k = 0U; k < TIRE_STATE_COUNT; k++) {
                        b[row][k] -= factor * b[col][k];
                    }
                }
            }
        }
    }
    for (uint32_t i = n; ok && (i > 0U); i--) {
        const uint32_t row = i - 1U;
        const tire_real_t inv = TIRE_R(1.0) / s[row][row];
        for (uint32_t k = 0U; k < TIRE_STATE_COUNT; k++) {
            tire_real_t acc = b[row][k];
            for (uint32_t c = row + 1U; c < n; c++) {
                acc -= s[row][c] * b[c][k];
            }
            b[row][k] = acc * inv;
        }
    }
    return ok;
}
