/* SPDX-License-Identifier: MIT */
/*
 * wheel.h - one wheel on either tick of the core, behind the float types:
 * the float tick of tire.h, or the integer tick of tire_q.h with its
 * configuration, inputs and outputs converted (each value rounded to its Q
 * format, docs/fixed-point.md). For the host tools and the tests: the rig,
 * the simulator, the differential fuzz target.
 */
#ifndef WHEEL_H
#define WHEEL_H

#include "tire.h"
#include "tire_q.h"

typedef struct {
    tire_config_t config; /* the float configuration; for the integer tick its wheel, soil and schedule */
    bool integer;         /* run the integer tick */
    tire_link_q_t link_q; /* the integer tick's link (config.link is then unused) */
} wheel_config_t;

typedef struct {
    bool integer;
    tire_model_t f;   /* the float tick (for the integer one: its input helper only) */
    tire_model_q_t q; /* the integer tick */
} wheel_t;

/* The float tick with config. */
wheel_config_t wheel_config_float(const tire_config_t *config);

/* The integer tick with link, over the wheel, soil, tick, refresh, stagger
 * and input hold of config. */
wheel_config_t wheel_config_integer(const tire_config_t *config, tire_link_q_t link);

/* The integer configuration of a float one, each field rounded to its
 * format: TIRE_OK; TIRE_ERR_CONFIG for what the integer tick does not have
 * (the flexible contact) or a value outside its format. */
int8_t wheel_config_q(const tire_config_t *config, tire_link_q_t link, tire_config_q_t *out);

/* tire_init or tire_init_q: TIRE_OK or the core's code. */
int8_t wheel_init(wheel_t *w, const wheel_config_t *c);

/* tire_step or tire_step_q with the inputs rounded to their formats (a
 * non-finite input becomes one that is not valid) and the outputs converted
 * back. */
int8_t wheel_step(wheel_t *w, const tire_input_t *in, tire_output_t *out);

/* tire_input_from_slip of the wheel's configuration. */
int8_t wheel_input_from_slip(const wheel_t *w, tire_real_t ground_speed_mps, tire_real_t slip, tire_real_t load_n,
                             tire_real_t pressure_kpa, tire_input_t *input);

/* Puts the ring centre z_m above the soil surface (a lift-off test). */
void wheel_set_ring_height(wheel_t *w, tire_real_t z_m);

/* tire_link_state_now: the ring's deflection from the rim. */
int8_t wheel_link_state(const wheel_t *w, tire_link_state_t *state);

#endif /* WHEEL_H */
