/* tire_linsolve.h - dense solve of the integrator's small linear system. */
#ifndef TIRE_LINSOLVE_H
#define TIRE_LINSOLVE_H

#include "tire.h"

/* Solves A x = b in place (b becomes x) by Gaussian elimination with partial
 * pivoting, on the trailing block of rows and columns first .. 8 of a and b
 * (first = 0: the whole system); that block of A is destroyed, the rest is
 * not touched. Returns false for a (numerically) singular block. */
bool tire_solve_dense(uint32_t first, tire_real_t a[TIRE_STATE_COUNT][TIRE_STATE_COUNT], tire_real_t b[TIRE_STATE_COUNT]);

#endif /* TIRE_LINSOLVE_H */
