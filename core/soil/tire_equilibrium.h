/* SPDX-License-Identifier: MIT */
/* tire_equilibrium.h - the rigid wheel's quasi-static equilibrium on the soil (tire_equilibrium.c). Internal to the core. */
#ifndef TIRE_EQUILIBRIUM_H
#define TIRE_EQUILIBRIUM_H

#include "soil/tire_terrain.h"

/* tire_rigid_equilibrium on the per-configuration constants. */
void tire_rigid_equilibrium_consts(const tire_soil_consts_t *consts, tire_real_t vertical_force_n, tire_real_t slip,
                                   tire_output_t *output);

#endif /* TIRE_EQUILIBRIUM_H */
