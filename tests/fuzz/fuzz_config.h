/* SPDX-License-Identifier: MIT */
/* The model fuzz targets' configuration from their first three bytes: the
 * tick (byte 0), the soil (byte 1) and, from byte 2's bits, the node's
 * refresh time (0x08) and a 10 ms input hold (0x20); the targets read the
 * link and the contact from the bits left. */
#ifndef FUZZ_CONFIG_H
#define FUZZ_CONFIG_H

#include <stdint.h>

#include "tire.h"

static inline void fuzz_config(const uint8_t data[3], tire_config_t *cfg)
{
    static const double ticks[] = {0.0001, 0.001, 0.002, 0.005, 0.01};
    tire_config_default(cfg);
    cfg->tick_s = (tire_real_t)ticks[data[0] % 5U];
    cfg->soil = *tire_soil_preset((tire_soil_id_t)(data[1] % (unsigned)TIRE_SOIL_COUNT));
    cfg->refresh_s = ((data[2] & 0x08U) != 0U) ? TIRE_REFRESH_NODE_S : TIRE_R(0.0);
    cfg->input_hold_s = ((data[2] & 0x20U) != 0U) ? TIRE_R(0.01) : TIRE_R(0.0);
}

#endif
