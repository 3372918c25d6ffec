/* SPDX-License-Identifier: MIT */
/*
 * sidewall.h - the reference sidewall model (docs/training.md "Training data"): the
 * deterministic nonlinear stand-in for rig measurements that the training
 * data come from. Reduces to paper Table 1 at 110 kPa and small motion.
 */
#ifndef SIDEWALL_H
#define SIDEWALL_H

#include "tire.h"

/* Forces (F_Ax N, F_Az N, M_A N m) in double, from (dx, dz, dtheta, rates, p kPa). */
void sidewall_forces(const double x[7], double f[3]);

/* The same model as a tire_link_t (value and analytic Jacobian), so the ring
 * model can be stepped on it to record the states it visits. */
tire_link_t sidewall_link(void);

#endif
