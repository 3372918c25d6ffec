/* SPDX-License-Identifier: MIT */
/* tire_equilibrium_q.h - the rigid wheel's quasi-static equilibrium in integers (tire_equilibrium_q.c). Internal to the core. */
#ifndef TIRE_EQUILIBRIUM_Q_H
#define TIRE_EQUILIBRIUM_Q_H

#include "soil/tire_terrain_q.h"

/* The quasi-static sinkage (Q27) at which the soil carries target_q15 (N,
 * Q15) at the slip (Q30): Illinois regula falsi on h in [0, radius_q27], as
 * tire_rigid_equilibrium_consts does in floating point, to 1e-6 of the
 * force and at least 4 LSB, at most 40 soil quadratures. f holds the forces
 * at the returned sinkage. A target <= 0 gives 0 (the wheel on the
 * surface). Saturates, never fails. */
int32_t tire_rigid_equilibrium_q(const tire_terrain_q_t *terrain, int32_t radius_q27, int32_t slip_q30,
                                 int32_t target_q15, tire_terrain_q_forces_t *f);

#endif /* TIRE_EQUILIBRIUM_Q_H */
