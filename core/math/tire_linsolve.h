/* SPDX-License-Identifier: MIT */
/* tire_linsolve.h - the 5 x 5 solve of the integrator's velocity block. */
#ifndef TIRE_LINSOLVE_H
#define TIRE_LINSOLVE_H

#include "tire.h"

/* LU factorisation with partial pivoting, in place: afterwards the strict
 * lower triangle of a holds L (unit diagonal), the upper triangle U with
 * 1 / U_ii on the diagonal, and perm the row order (row i of P A is row
 * perm[i] of A). Returns false for a (numerically) singular matrix, a and
 * perm then undefined. About 30 multiply-adds and 5 divisions. */
bool tire_lu_factor(tire_real_t a[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT], uint8_t perm[TIRE_VELOCITY_COUNT]);

/* Solves A x = b with the factors of tire_lu_factor: 20 multiply-adds and 5
 * multiplications, no division. x and b may not overlap. */
void tire_lu_solve(const tire_real_t lu[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT],
                   const uint8_t perm[TIRE_VELOCITY_COUNT], const tire_real_t b[TIRE_VELOCITY_COUNT],
                   tire_real_t x[TIRE_VELOCITY_COUNT]);

#endif /* TIRE_LINSOLVE_H */
