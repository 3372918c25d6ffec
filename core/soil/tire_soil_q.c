/* SPDX-License-Identifier: MIT */
/*
 * tire_soil_q.c - the preset soils of tire_soil.c in fixed point
 * (tire_terrain_q.h): each value rounded to its Q format, tan phi from the
 * preset's phi. tests/test_terrain_q.c checks every field against the float
 * presets.
 */
#include "soil/tire_terrain_q.h"

#include <stddef.h>

const tire_soil_q_t *tire_soil_q_preset(tire_soil_id_t id)
{
    static const tire_soil_q_t soil_q_presets[TIRE_SOIL_COUNT] = {
        /* n       k_c     k_phi     c (Q8)    tan phi     K          c1         c2    lambda damping (Q8) */
        {851477266, 102000, 5301000, 332800, 647722479, 12884902, 461708984, 343597384, 0, 768000},
        {1181116006, 990, 1528430, 266240, 570918655, 26843546, 193273528, 343597384, 0, 768000},
        {751619277, 5270, 1515040, 440320, 595184812, 26843546, 461708984, 343597384, 0, 768000},
        {536870912, 13190, 692150, 1059840, 247892833, 6442451, 461708984, 343597384, 0, 768000},
        {783831532, 41600, 2471000, 1561600, 537689852, 26843546, 461708984, 343597384, 0, 768000},
    };
    return ((uint32_t)id < (uint32_t)TIRE_SOIL_COUNT) ? &soil_q_presets[id] : NULL;
}

/* Paper Table 1 (tire_config_default): 0.35785 m, 0.235 m; 3.2 kg, 0.461
 * kg m^2, 9.6 kg, 0.809 kg m^2. */
const tire_wheel_q_t tire_wheel_table1_q = {48029814, 31541166, 104858, 15106, 314573, 26509};
