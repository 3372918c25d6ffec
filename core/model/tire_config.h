/* SPDX-License-Identifier: MIT */
/*
 * tire_config.h - the configuration rules of tire_config.c that the model
 * (tire_model.c) applies again when a part of its configuration changes at
 * run time. Internal to the core.
 */
#ifndef TIRE_CONFIG_H
#define TIRE_CONFIG_H

#include "tire.h"

/* The soil passes tire_soil_check and its stress modulus k = k_c / b + k_phi
 * is positive for this wheel (whose width must be valid). */
bool tire_soil_fits_wheel(const tire_soil_t *soil, const tire_wheel_t *wheel);

#endif /* TIRE_CONFIG_H */
