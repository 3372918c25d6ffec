/* SPDX-License-Identifier: MIT */
/*
 * tire_equilibrium.c - quasi-static rigid-wheel solution: the sinkage at which
 * the soil carries a given vertical force at a given slip (docs/design.md "Soil").
 */
#include "tire.h"

#include <stddef.h>

#include "math/tire_math.h"
#include "soil/tire_equilibrium.h"

/* Illinois (modified regula falsi) on h in [0, R]: F_gz grows like
 * h^(n + 1/2), so it brackets safely and converges in ~10 evaluations. */
#define EQ_ITERATIONS_MAX 40U
#define EQ_FORCE_TOLERANCE TIRE_R(1.0e-6) /* relative */

/* F_gz(h) - target */
static tire_real_t residual(const tire_soil_consts_t *consts, tire_real_t h, tire_real_t slip, tire_real_t target,
                            tire_terrain_forces_t *forces)
{
    tire_terrain_forces(consts, h, slip, false, forces);
    return forces->fz_n - target;
}

void tire_rigid_equilibrium_consts(const tire_soil_consts_t *consts, tire_real_t vertical_force_n, tire_real_t slip,
                                   tire_output_t *output)
{
    const tire_real_t s = tire_clamp(slip, TIRE_R(-1.0), TIRE_R(1.0));
    const tire_real_t target = vertical_force_n;
    tire_terrain_forces_t forces;
    uint32_t status = 0U;
    tire_real_t h = TIRE_R(0.0);
    if (!(target > TIRE_R(0.0))) {
        status |= TIRE_STATUS_LIFTOFF;
        tire_terrain_forces(consts, h, s, false, &forces);
    } else {
        tire_real_t lo = TIRE_R(0.0);
        tire_real_t f_lo = -target;
        tire_real_t hi = consts->radius_m;
        tire_real_t f_hi = residual(consts, hi, s, target, &forces);
        if (f_hi < TIRE_R(0.0)) {
            status |= TIRE_STATUS_SINKAGE_LIMIT; /* the soil cannot carry it */
            h = hi;
        } else {
            int32_t side = 0;
            for (uint32_t it = 0U; it < EQ_ITERATIONS_MAX; it++) {
                h = ((lo * f_hi) - (hi * f_lo)) / (f_hi - f_lo);
                const tire_real_t f = residual(consts, h, s, target, &forces);
                if (tire_fabs(f) <= (EQ_FORCE_TOLERANCE * target)) {
                    break;
                }
                if (f > TIRE_R(0.0)) {
                    hi = h;
                    f_hi = f;
                    if (side == 1) {
                        f_lo *= TIRE_R(0.5); /* Illinois: stop the stale end from sticking */
                    }
                    side = 1;
                } else {
                    lo = h;
                    f_lo = f;
                    if (side == -1) {
                        f_hi *= TIRE_R(0.5);
                    }
                    side = -1;
                }
            }
        }
    }
    output->drawbar_pull_n = forces.fx_n;
    output->vertical_force_n = forces.fz_n;
    output->wheel_torque_nm = forces.moment_nm;
    output->motion_resistance_n = forces.resistance_n;
    output->rolling_resistance_torque_nm = consts->radius_m * forces.resistance_n;
    output->sinkage_m = h;
    output->slip = s;
    output->status = status;
}

int8_t tire_rigid_equilibrium(const tire_wheel_t *wheel, const tire_soil_t *soil,
                              tire_real_t vertical_force_n, tire_real_t slip,
                              tire_output_t *output)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((wheel != NULL) && (soil != NULL) && (output != NULL) && tire_isfinite(vertical_force_n) &&
        tire_isfinite(slip)) {
        tire_soil_consts_t consts;
        tire_soil_consts(wheel, soil, &consts);
        tire_rigid_equilibrium_consts(&consts, vertical_force_n, slip, output);
        rc = TIRE_OK;
    }
    return rc;
}
