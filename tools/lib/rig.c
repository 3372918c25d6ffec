/* SPDX-License-Identifier: MIT */
#include "rig.h"

#include <math.h>
#include <stdio.h>

#include "tire_lssvm.h"

/* |a - b| relative to the larger of |b| and 1 % of the vertical force, so a
 * force that crosses zero does not read as a large drift. */
static tire_real_t relative_change(tire_real_t a, tire_real_t b, tire_real_t scale)
{
    const tire_real_t diff = (a > b) ? (a - b) : (b - a);
    const tire_real_t mag = (b < TIRE_R(0.0)) ? -b : b;
    const tire_real_t floor = TIRE_R(0.01) * scale;
    return diff / ((mag > floor) ? mag : floor);
}

static tire_real_t max3(tire_real_t a, tire_real_t b, tire_real_t c)
{
    const tire_real_t ab = (a > b) ? a : b;
    return (ab > c) ? ab : c;
}

/* The step response; with lift_m > 0 the ring's bottom is put lift_m above
 * the soil surface after the placement. */
static int8_t respond(const wheel_config_t *config, const rig_point_t *from, const rig_point_t *to,
                      tire_real_t lift_m, tire_real_t duration_s, rig_result_t *result)
{
    wheel_t wheel;
    tire_input_t input;
    int8_t rc = wheel_init(&wheel, config);
    result->status_union = 0U;
    if (rc == TIRE_OK) {
        rc = wheel_input_from_slip(&wheel, from->ground_speed_mps, from->slip, from->load_n, from->pressure_kpa, &input);
    }
    if (rc == TIRE_OK) {
        rc = wheel_step(&wheel, &input, &result->final);
        if (lift_m > TIRE_R(0.0)) {
            wheel_set_ring_height(&wheel, config->config.wheel.radius_m + lift_m); /* above the surface */
        }
    }
    if (rc == TIRE_OK) {
        rc = wheel_input_from_slip(&wheel, to->ground_speed_mps, to->slip, to->load_n, to->pressure_kpa, &input);
    }
    const uint32_t ticks = (uint32_t)((duration_s / config->config.tick_s) + TIRE_R(0.5));
    const uint32_t tail = ticks - (ticks / 10U);
    tire_output_t mark = result->final;
    for (uint32_t k = 0U; (k < ticks) && (rc == TIRE_OK); k++) {
        if (k == tail) {
            mark = result->final;
        }
        rc = wheel_step(&wheel, &input, &result->final);
        result->status_union |= result->final.status;
    }
    const tire_output_t *o = &result->final;
    const tire_real_t scale = o->vertical_force_n;
    result->drift = max3(relative_change(o->drawbar_pull_n, mark.drawbar_pull_n, scale),
                         relative_change(o->wheel_torque_nm, mark.wheel_torque_nm, scale * config->config.wheel.radius_m),
                         relative_change(o->sinkage_m, mark.sinkage_m, config->config.wheel.radius_m));
    return rc;
}

int8_t rig_step_response(const wheel_config_t *config, const rig_point_t *from, const rig_point_t *to,
                         tire_real_t duration_s, rig_result_t *result)
{
    return respond(config, from, to, TIRE_R(0.0), duration_s, result);
}

int8_t rig_lift_off(const wheel_config_t *config, const rig_point_t *at, tire_real_t lift_m, tire_real_t duration_s,
                    rig_result_t *result)
{
    return respond(config, at, at, lift_m, duration_s, result);
}

static bool finite_output(const tire_output_t *o)
{
    return isfinite((double)o->drawbar_pull_n) && isfinite((double)o->vertical_force_n) &&
           isfinite((double)o->wheel_torque_nm) && isfinite((double)o->sinkage_m) && isfinite((double)o->slip);
}

bool rig_settles(const wheel_config_t *config, const rig_point_t *from, const rig_point_t *to, tire_real_t lift_m,
                 rig_result_t *result)
{
    const int8_t rc = (lift_m > TIRE_R(0.0)) ? rig_lift_off(config, to, lift_m, TIRE_R(4.0), result)
                                             : rig_step_response(config, from, to, TIRE_R(4.0), result);
    const tire_wheel_t *w = &config->config.wheel;
    const double weight_n = 9.80665 * ((double)w->rim_mass_kg + (double)w->ring_mass_kg);
    const double fz = (double)to->load_n + weight_n;
    const rig_result_t *r = result;
    return (rc == TIRE_OK) && finite_output(&r->final) && ((r->status_union & TIRE_STATUS_STATE_RESET) == 0U) &&
           (r->drift < TIRE_R(1e-3)) &&
           (fabs((double)r->final.slip - (double)to->slip) <= 2e-3 * fmax(1.0, fabs((double)to->slip))) &&
           (fabs((double)r->final.vertical_force_n - fz) <= 2e-3 * fz);
}

const char *const rig_link_names[RIG_LINKS] = {"baseline", "lssvm", "lssvm_q", "int_baseline", "int_lssvm"};

tire_link_t rig_link(unsigned index)
{
    return ((index % RIG_LINKS_FLOAT) == 0U) ? tire_link_linear(&tire_link_table1)
           : (index == 1U)                  ? tire_link_lssvm(&tire_lssvm_default)
                                            : tire_link_lssvm_fixed(&tire_lssvm_default);
}

wheel_config_t rig_wheel(const tire_config_t *base, unsigned index)
{
    tire_config_t c = *base;
    c.link = rig_link(index);
    return (index < RIG_LINKS_FLOAT) ? wheel_config_float(&c)
           : wheel_config_integer(&c, (index == RIG_LINKS_FLOAT) ? tire_link_linear_q(&tire_link_table1_q)
                                                                 : tire_link_lssvm_q(&tire_lssvm_default));
}

unsigned rig_stability_matrix(const tire_config_t *base, unsigned n_links, const rig_point_t (*steps)[2], unsigned n_steps,
                              const rig_point_t *rest, unsigned *cases, unsigned *flagged)
{
    static const double ticks[] = {0.001, 0.002, 0.005, 0.01};
    unsigned failed = 0;
    *cases = 0;
    *flagged = 0;
    for (unsigned l = 0; l < n_links; l++) {
        for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
            for (unsigned t = 0; t < 4U; t++) {
                tire_config_t cfg = *base;
                cfg.tick_s = (tire_real_t)ticks[t];
                cfg.soil = *tire_soil_preset((tire_soil_id_t)id);
                cfg.refresh_s = TIRE_REFRESH_NODE_S;
                const wheel_config_t wc = rig_wheel(&cfg, l);
                for (unsigned k = 0; k <= n_steps; k++) {
                    const bool lift = k == n_steps; /* the last case: a lift-off at rest */
                    rig_result_t r;
                    const bool ok = rig_settles(&wc, lift ? rest : &steps[k][0], lift ? rest : &steps[k][1],
                                                lift ? TIRE_R(0.02) : TIRE_R(0.0), &r) &&
                                    (!lift || ((r.status_union & TIRE_STATUS_LIFTOFF) != 0U));
                    (*cases)++;
                    *flagged += ((r.status_union & TIRE_STATUS_LINK_ENVELOPE) != 0U) ? 1U : 0U;
                    if (!ok) {
                        failed++;
                        printf("  %s link, soil %d, %g ms, case %u: status 0x%x, drift %.3g, slip %g, F_z %g\n",
                               rig_link_names[l], id, ticks[t] * 1e3, k, (unsigned)r.status_union, (double)r.drift,
                               (double)r.final.slip, (double)r.final.vertical_force_n);
                    }
                }
            }
        }
    }
    return failed;
}
