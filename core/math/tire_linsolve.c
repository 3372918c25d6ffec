/* SPDX-License-Identifier: MIT */
/*
 * tire_linsolve.c - LU factorisation with partial pivoting, sized for the
 * integrator's 5 x 5 velocity block: factorised on a refresh, solved every
 * tick.
 */
#include "math/tire_linsolve.h"

#include "math/tire_math.h"

/* Pivots below this are treated as singular: far under any diagonal of
 * I - hJ, which is >= 1 for the dissipative ring model. */
#define TIRE_PIVOT_MIN TIRE_R(1.0e-12)

bool tire_lu_factor(tire_real_t a[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT], uint8_t perm[TIRE_VELOCITY_COUNT])
{
    bool ok = true;
    const uint32_t n = TIRE_VELOCITY_COUNT;
    for (uint32_t i = 0U; i < n; i++) {
        perm[i] = (uint8_t)i;
    }
    for (uint32_t col = 0U; (col < n) && ok; col++) {
        uint32_t pivot = col;
        for (uint32_t row = col + 1U; row < n; row++) {
            if (tire_fabs(a[row][col]) > tire_fabs(a[pivot][col])) {
                pivot = row;
            }
        }
        if (!(tire_fabs(a[pivot][col]) > TIRE_PIVOT_MIN)) { /* also rejects NaN */
            ok = false;
        } else {
            if (pivot != col) {
                for (uint32_t k = 0U; k < n; k++) { /* L's columns move with their rows */
                    const tire_real_t t = a[col][k];
                    a[col][k] = a[pivot][k];
                    a[pivot][k] = t;
                }
                const uint8_t p = perm[col];
                perm[col] = perm[pivot];
                perm[pivot] = p;
            }
            const tire_real_t inv = TIRE_R(1.0) / a[col][col];
            a[col][col] = inv;
            for (uint32_t row = col + 1U; row < n; row++) {
                const tire_real_t factor = a[row][col] * inv;
                a[row][col] = factor;
                for (uint32_t k = col + 1U; k < n; k++) {
                    a[row][k] = tire_fma(-factor, a[col][k], a[row][k]);
                }
            }
        }
    }
    return ok;
}

void tire_lu_solve(const tire_real_t lu[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT],
                   const uint8_t perm[TIRE_VELOCITY_COUNT], const tire_real_t b[TIRE_VELOCITY_COUNT],
                   tire_real_t x[TIRE_VELOCITY_COUNT])
{
    /* Written out: it runs every tick (L y = P b, then U x = y). */
    const tire_real_t y0 = b[perm[0]];
    const tire_real_t y1 = tire_fma(-lu[1][0], y0, b[perm[1]]);
    const tire_real_t y2 = tire_fma(-lu[2][1], y1, tire_fma(-lu[2][0], y0, b[perm[2]]));
    const tire_real_t y3 = tire_fma(-lu[3][2], y2, tire_fma(-lu[3][1], y1, tire_fma(-lu[3][0], y0, b[perm[3]])));
    const tire_real_t y4 = tire_fma(-lu[4][3], y3,
                                    tire_fma(-lu[4][2], y2, tire_fma(-lu[4][1], y1, tire_fma(-lu[4][0], y0, b[perm[4]]))));
    const tire_real_t x4 = y4 * lu[4][4];
    const tire_real_t x3 = tire_fma(-lu[3][4], x4, y3) * lu[3][3];
    const tire_real_t x2 = tire_fma(-lu[2][4], x4, tire_fma(-lu[2][3], x3, y2)) * lu[2][2];
    const tire_real_t x1 = tire_fma(-lu[1][4], x4, tire_fma(-lu[1][3], x3, tire_fma(-lu[1][2], x2, y1))) * lu[1][1];
    const tire_real_t x0 =
        tire_fma(-lu[0][4], x4, tire_fma(-lu[0][3], x3, tire_fma(-lu[0][2], x2, tire_fma(-lu[0][1], x1, y0)))) * lu[0][0];
    x[0] = x0;
    x[1] = x1;
    x[2] = x2;
    x[3] = x3;
    x[4] = x4;
}
