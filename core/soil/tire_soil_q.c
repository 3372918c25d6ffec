/* SPDX-License-Identifier: MIT */
/*
 * tire_soil_q.c - the preset soils and the Table 1 wheel in fixed point
 * (tire_terrain_q.h): each value the float preset's number
 * (tire_soil_presets.h, tire.h) rounded to its Q format by a constant
 * expression, tan phi from the preset's phi. tests/test_terrain_q.c checks
 * every field against the float presets.
 */
#include "soil/tire_soil_presets.h"
#include "soil/tire_terrain_q.h"

#include <stddef.h>

/* One preset in its Q formats (tire_soil_q_t), from the float preset's numbers. */
#define SOIL_Q(n, k_c, k_phi, c, phi_deg, K, c1, c2)                                                            \
    {(int32_t)TIRE_Q_CONST(n, 30), (int32_t)TIRE_Q_CONST(k_c, 0), (int32_t)TIRE_Q_CONST(k_phi, 0),            \
     (int32_t)TIRE_Q_CONST(c, 8), (int32_t)TIRE_Q_CONST(TIRE_TAN_CONST((phi_deg) * TIRE_SOIL_PRESET_RAD_PER_DEG), 30), \
     (int32_t)TIRE_Q_CONST(K, 30), (int32_t)TIRE_Q_CONST(c1, 30), (int32_t)TIRE_Q_CONST(c2, 30),               \
     (int32_t)TIRE_Q_CONST(TIRE_SOIL_PRESET_REBOUND, 30), (int32_t)TIRE_Q_CONST(TIRE_SOIL_PRESET_DAMPING_NS_PER_M, 8)},

const tire_soil_q_t *tire_soil_q_preset(tire_soil_id_t id)
{
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    static const tire_soil_q_t soil_q_presets[TIRE_SOIL_COUNT] = {TIRE_SOIL_PRESETS(SOIL_Q)};
    return ((uint32_t)id < (uint32_t)TIRE_SOIL_COUNT) ? &soil_q_presets[id] : NULL;
}

/* Paper Table 1 (tire_config_default's wheel). */
const tire_wheel_q_t tire_wheel_table1_q = {
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(TIRE_TABLE1_RADIUS_M, 27), (int32_t)TIRE_Q_CONST(TIRE_TABLE1_WIDTH_M, 27),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(TIRE_TABLE1_RIM_MASS_KG, 15), (int32_t)TIRE_Q_CONST(TIRE_TABLE1_RIM_INERTIA_KGM2, 15),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(TIRE_TABLE1_RING_MASS_KG, 15), (int32_t)TIRE_Q_CONST(TIRE_TABLE1_RING_INERTIA_KGM2, 15),
};
