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

/* The same in integers (tire_linsolve_q.c), for the integer tick: a in
 * Q10.21, the reciprocal pivots in Q10.21; false for a pivot below 2^-10
 * (its reciprocal would leave the format). Products rounded, sums
 * saturated (*sat set, never cleared). */
bool tire_q_lu_factor(int32_t a[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT], uint8_t perm[TIRE_VELOCITY_COUNT], bool *sat);

/* A x = b for b and x in one Q format (Q23 in the tick): 25 products. */
void tire_q_lu_solve(const int32_t lu[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT], const uint8_t perm[TIRE_VELOCITY_COUNT],
                     const int32_t b[TIRE_VELOCITY_COUNT], int32_t x[TIRE_VELOCITY_COUNT], bool *sat);

#endif /* TIRE_LINSOLVE_H */
