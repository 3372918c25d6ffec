/* SPDX-License-Identifier: MIT */
/*
 * sidewall.h - the reference sidewall model (docs/training.md "Training data"): the
 * deterministic nonlinear stand-in for rig measurements that the training
 * data come from. Reduces to its tyre's linear link (paper Table 1's by
 * default) at the nominal pressure and small motion.
 */
#ifndef SIDEWALL_H
#define SIDEWALL_H

#include "tire.h"

/* The tyre a sidewall stands for: its linear link at small motion and
 * nominal pressure, and its size relative to Table 1's (the lengths of the
 * nonlinearities grow with the radius). */
typedef struct {
    tire_link_linear_t link;
    double nominal_kpa;
    double length_scale;
} sidewall_tyre_t;

/* Table 1's tyre, the reference the default map is trained on: Table 1's
 * link at 110 kPa, the lengths as written. */
void sidewall_tyre_table1(sidewall_tyre_t *tyre);

/* The sidewall of a tyre with this linear link, nominal pressure and radius
 * (a tyre property file's, tirefile.h). */
void sidewall_tyre_of(const tire_link_linear_t *link, double nominal_kpa, double radius_m, sidewall_tyre_t *tyre);

/* Forces (F_Ax N, F_Az N, M_A N m) in double, from (dx, dz, dtheta, rates, p kPa). */
void sidewall_forces(const sidewall_tyre_t *tyre, const double x[7], double f[3]);

/* The same model as a tire_link_t (value and analytic Jacobian), so the ring
 * model can be stepped on it to record the states it visits. The link keeps
 * tyre, which must outlive it. */
tire_link_t sidewall_link(const sidewall_tyre_t *tyre);

#endif
