/* SPDX-License-Identifier: MIT */
/* tire_linsolve_q.h - the 5 x 5 solve of the integer tick's velocity block (tire_linsolve_q.c). Internal to the core. */
#ifndef TIRE_LINSOLVE_Q_H
#define TIRE_LINSOLVE_Q_H

#include "tire.h"

/* LU factorisation with partial pivoting as tire_linsolve.h's, in integers: a in
 * Q10.21, the reciprocal pivots in Q10.21; false for a pivot below 2^-10
 * (its reciprocal would leave the format). Products rounded, sums
 * saturated (*sat set, never cleared). */
bool tire_lu_factor_q(int32_t a[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT], uint8_t perm[TIRE_VELOCITY_COUNT], bool *sat);

/* A x = b for b and x in one Q format (Q23 in the tick): 25 products. */
void tire_lu_solve_q(const int32_t lu[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT], const uint8_t perm[TIRE_VELOCITY_COUNT],
                     const int32_t b[TIRE_VELOCITY_COUNT], int32_t x[TIRE_VELOCITY_COUNT], bool *sat);

#endif /* TIRE_LINSOLVE_Q_H */
