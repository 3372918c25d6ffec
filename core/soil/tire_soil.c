/* SPDX-License-Identifier: MIT */
/*
 * tire_soil.c - the preset soil sets and the check of custom ones.
 *
 * The presets' numbers are in tire_soil_presets.h, shared with their
 * fixed-point twins (tire_soil_q.c).
 */
#include "tire.h"

#include <stddef.h>

#include "math/tire_math.h"
#include "soil/tire_soil_presets.h"

#define DEG TIRE_R(TIRE_SOIL_PRESET_RAD_PER_DEG)

/* One preset as a tire_soil_t. */
#define SOIL_F(n, k_c, k_phi, c, phi_deg, K, c1, c2)                                                               \
    {TIRE_R(n), TIRE_R(k_c), TIRE_R(k_phi), TIRE_R(c), TIRE_R(phi_deg) * DEG, TIRE_R(K), TIRE_R(c1), TIRE_R(c2), \
     TIRE_R(TIRE_SOIL_PRESET_REBOUND), TIRE_R(TIRE_SOIL_PRESET_DAMPING_NS_PER_M)},

const tire_soil_t *tire_soil_preset(tire_soil_id_t id)
{
    static const tire_soil_t soil_presets[TIRE_SOIL_COUNT] = {TIRE_SOIL_PRESETS(SOIL_F)};
    return ((uint32_t)id < (uint32_t)TIRE_SOIL_COUNT) ? &soil_presets[id] : NULL;
}

const char *tire_soil_name(tire_soil_id_t id)
{
    static const char *const soil_names[TIRE_SOIL_COUNT] = {
        "lete", "dry_sand", "sandy_loam", "clayey_soil", "clay_loam",
    };
    return ((uint32_t)id < (uint32_t)TIRE_SOIL_COUNT) ? soil_names[id] : NULL;
}

/* The fields tire_soil_check bounds. */
#define SOIL_FIELDS 10U

/* x is finite and inside [lo, hi]. */
static bool in_range(tire_real_t x, tire_real_t lo, tire_real_t hi)
{
    return tire_isfinite(x) && (x >= lo) && (x <= hi);
}

int8_t tire_soil_check(const tire_soil_t *soil)
{
    /* Ranges wide enough for any published Bekker set, narrow enough to keep
     * the stress formulas finite: n in (0, 2], friction below 60 deg. One
     * loop over a table of bounds (less flash than the checks written out). */
    static const tire_real_t bounds[SOIL_FIELDS][2] = {
        {TIRE_R(0.05), TIRE_R(2.0)},   /* exponent_n */
        {TIRE_R(-1e7), TIRE_R(1e9)},   /* k_c */
        {TIRE_R(-1e9), TIRE_R(1e11)},  /* k_phi */
        {TIRE_R(0.0), TIRE_R(1e6)},    /* cohesion_pa */
        {TIRE_R(0.0), TIRE_R(60.0) * DEG}, /* friction_rad */
        {TIRE_R(1e-4), TIRE_R(1.0)},   /* shear_modulus_m */
        {TIRE_R(0.0), TIRE_R(1.0)},    /* c1 */
        {TIRE_R(-1.0), TIRE_R(1.0)},   /* c2 */
        {TIRE_R(0.0), TIRE_R(1.0)},    /* rebound_ratio */
        {TIRE_R(0.0), TIRE_R(1e6)},    /* damping_ns_per_m */
    };
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (soil != NULL) {
        const tire_real_t v[SOIL_FIELDS] = {soil->exponent_n, soil->k_c, soil->k_phi, soil->cohesion_pa,
                                            soil->friction_rad, soil->shear_modulus_m, soil->c1, soil->c2,
                                            soil->rebound_ratio, soil->damping_ns_per_m};
        bool ok = true;
        for (uint32_t i = 0U; ok && (i < SOIL_FIELDS); i++) {
            ok = in_range(v[i], bounds[i][0], bounds[i][1]);
        }
        rc = ok ? TIRE_OK : TIRE_ERR_CONFIG;
    }
    return rc;
}
