/* tire_linsolve.h - dense solve of the integrator's small linear system. */
#ifndef TIRE_LINSOLVE_H
#define TIRE_LINSOLVE_H

#include "tire.h"

/* Solves A x = b in place (b becomes x) by Gaussian elimination with partial
 * pivoting; A is destroyed. Returns false for a (numerically) singular A. */
bool tire_solve_dense(tire_real_t a[TIRE_STATE_COUNT][TIRE_STATE_COUNT], tire_real_t b[TIRE_STATE_COUNT]);

#endif /* TIRE_LINSOLVE_H */
