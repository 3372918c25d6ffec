/* SPDX-License-Identifier: MIT */
/* tire_model_place.h - the float model placed at equilibrium (tire_model_place.c). Internal to the core. */
#ifndef TIRE_MODEL_PLACE_H
#define TIRE_MODEL_PLACE_H

#include "model/tire_state.h"

/* Places the wheel at the static equilibrium of the drive: the ring at the
 * quasi-static sinkage, the link deflected to carry load, pull and torque;
 * the step matrix marked for a refresh. TIRE_OK or the link's code. */
int8_t tire_place_at_equilibrium(tire_model_t *model, const tire_drive_t *d);

#endif /* TIRE_MODEL_PLACE_H */
