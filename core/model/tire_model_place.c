/* SPDX-License-Identifier: MIT */
/*
 * tire_model_place.c - the wheel placed at the static equilibrium of its
 * drive (model/tire_model_place.h). A file of its own, so that its frames
 * stay off the tick's deepest path.
 */
#include "model/tire_model_place.h"

#include "math/tire_math.h"
#include "soil/tire_equilibrium.h"

/* Newton on one link axis: the deflection q at which force[axis] = target. */
static int8_t link_deflection(const tire_model_t *model, const tire_drive_t *d, tire_real_t y[TIRE_STATE_COUNT],
                              uint32_t axis, uint32_t state_index, tire_real_t target)
{
    int8_t rc = TIRE_OK;
    for (uint32_t it = 0U; (it < 8U) && (rc == TIRE_OK); it++) {
        tire_link_state_t ls;
        tire_link_result_t lr;
        tire_link_state_of(y, d, &ls);
        rc = model->link.eval(model->link.context, &ls, true, &lr);
        const tire_real_t slope = lr.d_dq[axis][axis];
        if ((rc == TIRE_OK) && (slope > TIRE_R(0.0))) {
            const tire_real_t step = (lr.force[axis] - target) / slope;
            y[state_index] = tire_clamp(y[state_index] - step, -LINK_DEFLECTION_MAX, LINK_DEFLECTION_MAX);
        }
    }
    return rc;
}

/* Places the wheel at the static equilibrium of the current inputs: ring at
 * the quasi-static sinkage, link deflected to carry load, pull and torque.
 * The step matrix is refreshed on the next evaluation. */
int8_t tire_place_at_equilibrium(tire_model_t *model, const tire_drive_t *d)
{
    const tire_wheel_t *w = &model->wheel;
    const tire_real_t r = w->radius_m;
    tire_real_t *y = model->y;
    uint32_t unused = 0U;
    tire_real_t ds_dv = TIRE_R(0.0);
    tire_real_t ds_dw = TIRE_R(0.0);
    const tire_real_t slip = tire_ring_slip(d->v_mps, d->omega_radps, r, &ds_dv, &ds_dw, &unused);
    const tire_real_t weight = (w->rim_mass_kg + w->ring_mass_kg) * GRAVITY_MPS2;
    tire_output_t eq;
    /* load and slip are finite here (check_inputs, ring_slip) */
    tire_rigid_equilibrium_consts(&model->soil_consts, d->load_n + weight, slip, &eq);
    for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
        y[i] = TIRE_R(0.0);
    }
    y[Y_ZB] = r - eq.sinkage_m;
    y[Y_VBX] = d->v_mps;
    y[Y_WB] = d->omega_radps;
    y[Y_WA] = d->omega_radps;
    int8_t rc = link_deflection(model, d, y, 1U, Y_DZ, d->load_n + (w->rim_mass_kg * GRAVITY_MPS2));
    if (rc == TIRE_OK) {
        rc = link_deflection(model, d, y, 0U, Y_DX, eq.drawbar_pull_n);
    }
    if (rc == TIRE_OK) {
        rc = link_deflection(model, d, y, 2U, Y_DTH, -eq.wheel_torque_nm);
    }
    model->step.valid = false;
    return rc;
}
