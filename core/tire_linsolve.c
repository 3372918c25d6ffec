/*
 * tire_linsolve.c - Gaussian elimination with partial pivoting, sized for the
 * 9-state integrator (about 270 multiply-adds a solve).
 */
#include "tire_linsolve.h"

#include "tire_math.h"

/* Pivots below this are treated as singular: far under any diagonal of
 * I - hJ, which is >= 1 for the dissipative ring model. */
#define TIRE_PIVOT_MIN TIRE_R(1.0e-12)

/* |x|, here so that the pivot search and the row test do not call out. */
static tire_real_t magnitude(tire_real_t x)
{
    return (x < TIRE_R(0.0)) ? -x : x;
}

bool tire_solve_dense(uint32_t first, tire_real_t a[TIRE_STATE_COUNT][TIRE_STATE_COUNT], tire_real_t b[TIRE_STATE_COUNT])
{
    bool ok = true;
    const uint32_t n = TIRE_STATE_COUNT;
    for (uint32_t col = first; (col < n) && ok; col++) {
        uint32_t pivot = col;
        for (uint32_t row = col + 1U; row < n; row++) {
            if (magnitude(a[row][col]) > magnitude(a[pivot][col])) {
                pivot = row;
            }
        }
        if (!(magnitude(a[pivot][col]) > TIRE_PIVOT_MIN)) { /* also rejects NaN */
            ok = false;
        } else {
            /* Entries left of col, and the column below the pivot after its
             * elimination, are never read again: the swap and the row
             * updates skip them. */
            if (pivot != col) {
                for (uint32_t k = col; k < n; k++) {
                    const tire_real_t t = a[col][k];
                    a[col][k] = a[pivot][k];
                    a[pivot][k] = t;
                }
                const tire_real_t t = b[col];
                b[col] = b[pivot];
                b[pivot] = t;
            }
            const tire_real_t inv = TIRE_R(1.0) / a[col][col];
            for (uint32_t row = col + 1U; row < n; row++) {
                const tire_real_t factor = a[row][col] * inv;
                if (magnitude(factor) > TIRE_R(0.0)) { /* most of J is zero: skip empty rows */
                    for (uint32_t k = col + 1U; k < n; k++) {
                        a[row][k] -= factor * a[col][k];
                    }
                    b[row] -= factor * b[col];
                }
            }
        }
    }
    for (uint32_t i = n; ok && (i > first); i--) {
        const uint32_t row = i - 1U;
        tire_real_t acc = b[row];
        for (uint32_t k = row + 1U; k < n; k++) {
            acc -= a[row][k] * b[k];
        }
        b[row] = acc / a[row][row];
    }
    return ok;
}
