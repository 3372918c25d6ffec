/* tire_linsolve.h - the dense solve of the integrator's step matrix. */
#ifndef TIRE_LINSOLVE_H
#define TIRE_LINSOLVE_H

#include "tire.h"

/* Solves S X = B in place by Gaussian elimination with partial pivoting: S is
 * the 5 x 5 velocity block of the step (destroyed), B its 5 x 9 right-hand
 * sides, which become X. Returns false for a (numerically) singular S, B then
 * undefined. About 100 multiply-adds and 5 divisions. */
bool tire_solve_step(tire_real_t s[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT],
                     tire_real_t b[TIRE_VELOCITY_COUNT][TIRE_STATE_COUNT]);

#endif /* TIRE_LINSOLVE_H */
