/* SPDX-License-Identifier: MIT */
/*
 * rig.h - the soil-bin procedure: hold a rig point (ground speed, slip, load,
 * pressure) and step the model until it settles. Pure C99 over the core, so
 * the simulator, the reference generator and the target tests share it.
 */
#ifndef RIG_H
#define RIG_H

#include "tire.h"
#include "wheel.h"

typedef struct {
    tire_real_t ground_speed_mps;
    tire_real_t slip;
    tire_real_t load_n;
    tire_real_t pressure_kpa;
} rig_point_t;

typedef struct {
    tire_output_t final;      /* outputs of the last tick */
    tire_real_t drift;        /* largest relative change of the forces over the last 10 % */
    uint32_t status_union;    /* OR of every tick's status */
} rig_result_t;

/* Places the wheel at the equilibrium of `from`, then holds `to` for
 * duration_s at the config's tick. Returns TIRE_OK or the core's code. */
int8_t rig_step_response(const wheel_config_t *config, const rig_point_t *from, const rig_point_t *to,
                         tire_real_t duration_s, rig_result_t *result);

/* Places the wheel at the equilibrium of `at`, puts the ring's bottom lift_m
 * above the soil surface, then holds `at` for duration_s: the wheel falls
 * back and settles. */
int8_t rig_lift_off(const wheel_config_t *config, const rig_point_t *at, tire_real_t lift_m, tire_real_t duration_s,
                    rig_result_t *result);

/* The stability check of a step (lift_m 0: rig_step_response from `from`
 * to `to`) or a lift-off by lift_m at `to` (rig_lift_off), 4 s at the
 * config's tick: true when the run succeeds, its outputs are finite, nothing
 * was reset, the forces drift by less than 1e-3 over the last 10 %, the slip
 * is within 2e-3 of the target's and the vertical force within 0.2 % of the
 * load plus the wheel's weight. *result is the run's. */
bool rig_settles(const wheel_config_t *config, const rig_point_t *from, const rig_point_t *to, tire_real_t lift_m,
                 rig_result_t *result);

/* The links the test matrices run: 0 the paper's Table 1 baseline, 1 the
 * LSSVM map of gen/ in float, 2 the same map in fixed point, all on the
 * float tick (the first RIG_LINKS_FLOAT); then the integer tick with 3 the
 * Table 1 link and 4 the map. */
#define RIG_LINKS_FLOAT 3U
#define RIG_LINKS 5U
tire_link_t rig_link(unsigned index);
extern const char *const rig_link_names[RIG_LINKS];

/* base with link index (rig_link; 3 and 4: the integer tick). */
wheel_config_t rig_wheel(const tire_config_t *base, unsigned index);

/* rig_settles on the first n_links links (rig_wheel), every preset soil and
 * the ticks 1, 2, 5 and 10 ms, the step matrix refreshed every 8 ms, from
 * base (its contact and carcass pressure): each step steps[k][0] ->
 * steps[k][1], then a 2 cm lift-off at rest that must raise the lift-off
 * status. Prints each case that fails; returns how many did. *cases counts
 * the cases run, *flagged those that left the map's envelope on the way. */
unsigned rig_stability_matrix(const tire_config_t *base, unsigned n_links, const rig_point_t (*steps)[2], unsigned n_steps,
                              const rig_point_t *rest, unsigned *cases, unsigned *flagged);

#endif /* RIG_H */
