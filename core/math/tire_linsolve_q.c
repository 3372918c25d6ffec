/* SPDX-License-Identifier: MIT */
/*
 * tire_linsolve_q.c - tire_linsolve.c's LU factorisation with partial
 * pivoting and its solve, in Q10.21 integers for the integer tick.
 */
#include "math/tire_linsolve_q.h"

#include "math/tire_math_q.h"

#define LU_FRAC 21U
#define LU_ONE 0x200000     /* 1 in Q21 */
#define LU_PIVOT_MIN 2048U  /* 2^-10 in Q21: 1 / pivot below 2^10 */

bool tire_lu_factor_q(int32_t a[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT], uint8_t perm[TIRE_VELOCITY_COUNT], bool *sat)
{
    bool ok = true;
    const uint32_t n = TIRE_VELOCITY_COUNT;
    for (uint32_t i = 0U; i < n; i++) {
        perm[i] = (uint8_t)i;
    }
    for (uint32_t col = 0U; (col < n) && ok; col++) {
        uint32_t pivot = col;
        for (uint32_t row = col + 1U; row < n; row++) {
            if (tire_abs_q(a[row][col]) > tire_abs_q(a[pivot][col])) {
                pivot = row;
            }
        }
        if (tire_abs_q(a[pivot][col]) < LU_PIVOT_MIN) {
            ok = false;
        } else {
            if (pivot != col) {
                for (uint32_t k = 0U; k < n; k++) { /* L's columns move with their rows */
                    const int32_t t = a[col][k];
                    a[col][k] = a[pivot][k];
                    a[pivot][k] = t;
                }
                const uint8_t p = perm[col];
                perm[col] = perm[pivot];
                perm[pivot] = p;
            }
            const int32_t inv = tire_div_q(LU_ONE, a[col][col], LU_FRAC, sat);
            a[col][col] = inv;
            for (uint32_t row = col + 1U; row < n; row++) {
                const int32_t factor = tire_mul_q(a[row][col], inv, LU_FRAC, sat);
                a[row][col] = factor;
                for (uint32_t k = col + 1U; k < n; k++) {
                    a[row][k] = tire_sub_q(a[row][k], tire_mul_q(factor, a[col][k], LU_FRAC, sat), sat);
                }
            }
        }
    }
    return ok;
}

void tire_lu_solve_q(const int32_t lu[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT], const uint8_t perm[TIRE_VELOCITY_COUNT],
                     const int32_t b[TIRE_VELOCITY_COUNT], int32_t x[TIRE_VELOCITY_COUNT], bool *sat)
{
    const uint32_t n = TIRE_VELOCITY_COUNT;
    int32_t y[TIRE_VELOCITY_COUNT];
    for (uint32_t i = 0U; i < n; i++) { /* L y = P b */
        int32_t v = b[perm[i]];
        for (uint32_t k = 0U; k < i; k++) {
            if (lu[i][k] != 0) { /* the prescribed rim spin's row and column are empty but for the diagonal */
                v = tire_sub_q(v, tire_mul_q(lu[i][k], y[k], LU_FRAC, sat), sat);
            }
        }
        y[i] = v;
    }
    for (uint32_t j = n; j > 0U; j--) { /* U x = y */
        const uint32_t i = j - 1U;
        int32_t v = y[i];
        for (uint32_t k = i + 1U; k < n; k++) {
            if (lu[i][k] != 0) {
                v = tire_sub_q(v, tire_mul_q(lu[i][k], x[k], LU_FRAC, sat), sat);
            }
        }
        x[i] = tire_mul_q(v, lu[i][i], LU_FRAC, sat);
    }
}
