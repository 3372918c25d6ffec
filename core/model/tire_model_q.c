/* SPDX-License-Identifier: MIT */
/*
 * tire_model_q.c - the integer tick (tire_q.h): tire_model.c's input checks,
 * slip, rigid-contact soil forces, paper eq. 1-2 and the frozen linearly
 * implicit step, in the Q formats of docs/fixed-point.md ("The integer
 * tick"). The structure follows tire_model.c function by function, so that
 * the two read side by side; the float file says why each step is there.
 *
 * Formats of the tick's intermediate values:
 *   soil forces, moments          Q16.15 (N, N m), the outputs' format
 *   link forces, force balances   Q20.11 (N, N m)
 *   slopes of forces              Q23.8 (N/m, N s/m, N m/rad, ...)
 *   velocity changes, h f_v        Q12.19 (m/s, rad/s): the explicit part of a
 *                                 hard step exceeds the velocities' +-256
 *   h W, S, G (dimensionless)     Q10.21
 */
#include "tire_q.h"

#include <stddef.h>

#include "math/tire_math_q.h"
#include "math/tire_linsolve_q.h"
#include "model/tire_state.h"
#include "soil/tire_equilibrium_q.h"
#include "soil/tire_terrain_q.h"

#define Q_MODEL_MAGIC 0x54495251UL /* "TIRQ" */

/* The integer tick's limits, each a named constant of the float core (or a
 * range of tire_q.h) in its Q format, folded by the compiler (TIRE_Q_CONST):
 * the input ranges of tire.h; the pressure held until the first valid one;
 * the slip regularisation and gravity; the sane state of tire_model.c
 * (state_is_sane), with the same bound on the vertical speeds so that no
 * rate saturates; the configuration ranges of tire_q.h (R within 2.5 m for
 * omega R within the Q8.23 speeds, masses within 3 000 kg for the weight in
 * Q16.15 newtons). */
typedef struct {
    int32_t speed_max;
    int32_t wheel_speed_max;
    int32_t load_max;
    int32_t pressure_min;
    int32_t pressure_max;
    int32_t torque_max;
    int32_t pressure_nominal;
    int32_t slip_speed_reg;
    int32_t gravity_q23;
    int32_t deflection_max;
    int32_t rotation_max;
    int32_t ring_speed_max;
    int32_t spin_max;
    int32_t radius_min;
    int32_t radius_max;
    int32_t mass_min;
    int32_t inertia_min;
    int32_t mass_max;
    int32_t inertia_max;
} q_limits_t;
static const q_limits_t q_limits = {
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(TIRE_SPEED_MAX_MPS, 23), (int32_t)TIRE_Q_CONST(TIRE_WHEEL_SPEED_MAX_RADPS, 23),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(TIRE_LOAD_MAX_N, 15), (int32_t)TIRE_Q_CONST(TIRE_PRESSURE_MIN_KPA, 8),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(TIRE_PRESSURE_MAX_KPA, 8), (int32_t)TIRE_Q_CONST(TIRE_TORQUE_MAX_NM, 15),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(PRESSURE_NOMINAL_VALUE, 8), (int32_t)TIRE_Q_CONST(TIRE_SLIP_SPEED_REG_MPS, 23),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(GRAVITY_VALUE, 23), (int32_t)TIRE_Q_CONST(LINK_DEFLECTION_MAX, 27),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(LINK_DEFLECTION_MAX, 29), (int32_t)TIRE_Q_CONST(2.0 * (double)TIRE_SPEED_MAX_MPS, 23),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(2.0 * (double)TIRE_WHEEL_SPEED_MAX_RADPS, 23), (int32_t)TIRE_Q_CONST(0.05, 27),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(2.5, 27), (int32_t)TIRE_Q_CONST(0.1, 15),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(0.01, 15), (int32_t)TIRE_Q_CONST(3000.0, 15),
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    (int32_t)TIRE_Q_CONST(10000.0, 15),
};
#define Q_SPEED_MAX (q_limits.speed_max)
#define Q_WHEEL_SPEED_MAX (q_limits.wheel_speed_max)
#define Q_LOAD_MAX (q_limits.load_max)
#define Q_PRESSURE_MIN (q_limits.pressure_min)
#define Q_PRESSURE_MAX (q_limits.pressure_max)
#define Q_TORQUE_MAX (q_limits.torque_max)
#define Q_PRESSURE_NOMINAL (q_limits.pressure_nominal)
#define Q_SLIP_SPEED_REG (q_limits.slip_speed_reg)
#define Q_GRAVITY_Q23 ((uint32_t)q_limits.gravity_q23)
#define Q_DEFLECTION_MAX (q_limits.deflection_max)
#define Q_ROTATION_MAX (q_limits.rotation_max)
#define Q_RING_SPEED_MAX (q_limits.ring_speed_max)
#define Q_SPIN_MAX (q_limits.spin_max)
#define Q_RADIUS_MIN (q_limits.radius_min)
#define Q_RADIUS_MAX (q_limits.radius_max)
#define Q_MASS_MIN (q_limits.mass_min)
#define Q_INERTIA_MIN (q_limits.inertia_min)
#define Q_MASS_MAX (q_limits.mass_max)
#define Q_INERTIA_MAX (q_limits.inertia_max)
#define Q_HALF_Q30 0x20000000    /* 1/2 in Q30: the Bekker scaling's n + 1/2 */
#define Q_ONE_Q30 0x40000000

/* The step matrix's format (its smallest pivot: tire_linsolve_q.c). */
#define Q_W_FRAC 21U
#define Q_DV_FRAC 19U /* h f_v and the velocity changes (file comment) */
#define Q_ONE_Q21 0x200000

#define Q_TICK_MIN_US 10U
#define Q_TICK_MAX_US 10000U
#define Q_SCHEDULE_MAX_US 60000000U /* refresh: a minute, as tire_init */
#define Q_HOLD_MAX_US 1000000U      /* input hold: a second */

/* Soil side of one evaluation (soil_eval_t of tire_model.c). */
typedef struct {
    tire_terrain_q_forces_t f;
    int32_t fz_total_q15;
    int32_t sinkage_q27;
    int32_t slip_q30;
    int32_t slip_den_q23;   /* max(|omega_B R|, the regularisation speed) */
    bool slip_saturated;
    bool fz_clamped;
    uint32_t status;
} soil_eval_q_t;

static int32_t clamp(int32_t v, int32_t lo, int32_t hi)
{
    return (v < lo) ? lo : ((v > hi) ? hi : v);
}

/* round(time / tick) within 1 .. max (whole_ticks of tire_model.c). */
static uint32_t whole_ticks_q(uint32_t time_us, uint32_t tick_us, uint32_t max)
{
    const uint32_t half = tick_us / 2U;
    const uint32_t n = tire_udiv_q((uint64_t)time_us + (uint64_t)half, tick_us);
    return (n < 1U) ? 1U : ((n > max) ? max : n);
}

static bool model_is_ready_q(const tire_model_q_t *model)
{
    return (model != NULL) && (model->magic == Q_MODEL_MAGIC);
}

static bool wheel_is_valid_q(const tire_wheel_q_t *w)
{
    return tire_within_q(w->radius_q27, Q_RADIUS_MIN, Q_RADIUS_MAX) && tire_within_q(w->rim_mass_q15, Q_MASS_MIN, Q_MASS_MAX) &&
           tire_within_q(w->ring_mass_q15, Q_MASS_MIN, Q_MASS_MAX) && tire_within_q(w->rim_inertia_q15, Q_INERTIA_MIN, Q_INERTIA_MAX) &&
           tire_within_q(w->ring_inertia_q15, Q_INERTIA_MIN, Q_INERTIA_MAX);
}

static bool schedule_is_valid_q(const tire_config_q_t *c)
{
    return (c->tick_us >= Q_TICK_MIN_US) && (c->tick_us <= Q_TICK_MAX_US) && (c->refresh_us <= Q_SCHEDULE_MAX_US) &&
           (c->stagger_count > 0U) && (c->stagger_index < c->stagger_count) && (c->input_hold_us <= Q_HOLD_MAX_US) &&
           tire_step_theta_is_valid(c->step_theta_num);
}

void tire_config_default_q(tire_config_q_t *config)
{
    if (config != NULL) {
        config->wheel = tire_wheel_table1_q;
        config->soil = *tire_soil_q_preset(TIRE_SOIL_LETE);
        config->link = tire_link_linear_q(&tire_link_table1_q);
        config->tick_us = 1000U; /* docs/design.md "Numbers" */
        config->refresh_us = 0U;
        config->stagger_index = 0U;
        config->stagger_count = 1U;
        config->input_hold_us = 0U;
        config->step_theta_num = (uint8_t)TIRE_STEP_THETA_NUM;
    }
}

/* h / m as gains: N (Q11) to m/s (Q19), and h^2 / m: N/m (Q8) to Q21. */
static void mass_gains(tire_model_q_t *model, uint32_t k, int32_t mass_q15, tire_pf_q_t h)
{
    const tire_pf_q_t h_per_m = tire_pf_div_q(h, tire_pf_make_q((uint64_t)(uint32_t)mass_q15, -15));
    model->h_per_mass[k] = tire_pf_gain_q(h_per_m, 11, (int32_t)Q_DV_FRAC);
    model->h2_per_mass[k] = tire_pf_gain_q(tire_pf_mul_q(h_per_m, h), 8, (int32_t)Q_W_FRAC);
}

int8_t tire_init_q(tire_model_q_t *model, const tire_config_q_t *config)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((model != NULL) && (config != NULL)) {
        rc = TIRE_ERR_CONFIG;
        model->magic = 0U;
        if (wheel_is_valid_q(&config->wheel) && (config->link.eval != NULL) && schedule_is_valid_q(config) &&
            (tire_terrain_setup_q(&config->wheel, &config->soil, &model->terrain) == TIRE_OK)) {
            const tire_wheel_q_t *w = &config->wheel;
            bool sat = false;
            model->link = config->link;
            model->wheel = *w;
            model->soil_damping_q8 = config->soil.damping_q8;
            /* 1 us = 2^-20 s times 2^20 / 10^6 */
            const tire_pf_q_t h = tire_pf_div_q(tire_pf_make_q(config->tick_us, 0), tire_pf_make_q(1000000U, 0));
            mass_gains(model, 0U, w->ring_mass_q15, h);
            mass_gains(model, 1U, w->ring_inertia_q15, h);
            mass_gains(model, 2U, w->rim_mass_q15, h);
            mass_gains(model, 3U, w->rim_inertia_q15, h);
            model->tick = tire_pf_gain_q(h, 23, 27);
            model->gravity_impulse_q19 =
                (int32_t)tire_udiv_q(((uint64_t)Q_GRAVITY_Q23 * config->tick_us) + 8000000U, 16000000U);
            /* m g in Q15 N: Q15 kg times Q23 m/s^2, 23 bits down */
            const int32_t g_q23 = (int32_t)Q_GRAVITY_Q23;
            model->weight_q15[0] = tire_mul_q(w->rim_mass_q15, g_q23, 23U, &sat);
            model->weight_q15[1] = tire_add_q(model->weight_q15[0], tire_mul_q(w->ring_mass_q15, g_q23, 23U, &sat), &sat);
            const uint32_t period = (config->refresh_us == 0U) ? 1U : whole_ticks_q(config->refresh_us, config->tick_us, 65535U);
            model->hold_ticks =
                (uint8_t)((config->input_hold_us == 0U) ? 1U : whole_ticks_q(config->input_hold_us, config->tick_us, 255U));
            model->hold_inv_q24 = tire_udiv_q(0x1000000U, model->hold_ticks);
            model->step.period = (uint16_t)period;
            model->step.theta_num = tire_step_theta_for_tick(config->step_theta_num, config->tick_us);
            model->step.countdown =
                (uint16_t)tire_udiv_q((uint64_t)config->stagger_index * period, config->stagger_count);
            model->step.regime = 0U;
            model->step.valid = false;
            for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
                model->y[i] = 0;
            }
            for (uint32_t i = 0U; i < TIRE_HOLD_INPUTS; i++) {
                model->held[i] = 0;
                model->from[i] = 0;
                model->elapsed[i] = 0U;
            }
            model->held[3] = Q_PRESSURE_NOMINAL;
            model->started = false;
            model->magic = sat ? 0U : Q_MODEL_MAGIC;
            rc = sat ? TIRE_ERR_CONFIG : TIRE_OK;
        }
    }
    return rc;
}

int8_t tire_set_soil_q(tire_model_q_t *model, const tire_soil_q_t *soil)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready_q(model) && (soil != NULL)) {
        tire_terrain_q_t terrain;
        rc = TIRE_ERR_CONFIG;
        if (tire_terrain_setup_q(&model->wheel, soil, &terrain) == TIRE_OK) {
            model->terrain = terrain;
            model->soil_damping_q8 = soil->damping_q8;
            model->step.valid = false;
            rc = TIRE_OK;
        }
    }
    return rc;
}

int8_t tire_set_link_q(tire_model_q_t *model, tire_link_q_t link)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready_q(model)) {
        rc = TIRE_ERR_CONFIG;
        if (link.eval != NULL) {
            model->link = link;
            model->step.valid = false; /* the step matrix holds the old link's slopes */
            rc = TIRE_OK;
        }
    }
    return rc;
}

int8_t tire_input_from_slip_q(const tire_model_q_t *model, int32_t ground_speed_q23, int32_t slip_q30,
                              int32_t load_q15, int32_t pressure_q8, tire_input_q_t *input)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready_q(model) && (input != NULL) && (ground_speed_q23 >= 0) && (slip_q30 < Q_ONE_Q30) &&
        (slip_q30 > -Q_ONE_Q30)) {
        bool sat = false;
        /* s = 1 - v / (omega R)  =>  omega = v / ((1 - s) R) */
        const int32_t rolling_radius_q27 = tire_mul_q(model->wheel.radius_q27, Q_ONE_Q30 - slip_q30, 30U, &sat);
        input->ground_speed_q23 = ground_speed_q23;
        input->wheel_speed_q23 = tire_div_q(ground_speed_q23, rolling_radius_q27, 27U, &sat);
        input->wheel_speed_valid = true;
        input->load_q15 = load_q15;
        input->pressure_q8 = pressure_q8;
        input->drive_torque_q15 = 0;
        input->drive_torque_valid = false;
        rc = TIRE_OK;
    }
    return rc;
}

/* ------------------------------------------------------------ inputs --- */

/* One input: not valid -> held value; outside [lo, hi] -> clamped. */
static int32_t checked_input_q(int32_t raw, bool valid, int32_t *held, int32_t lo, int32_t hi, uint32_t *status)
{
    int32_t value = *held;
    if (!valid) {
        *status |= TIRE_STATUS_INPUT_NONFINITE;
    } else {
        value = clamp(raw, lo, hi);
        if ((raw < lo) || (raw > hi)) {
            *status |= TIRE_STATUS_INPUT_RANGE;
        }
        *held = value;
    }
    return value;
}

/* from + (to - from) * part of a ramp of hold_ticks ticks done after tick
 * elapsed, exactly `to` at its end (saturating: the rim's spin in the
 * fallback may start a ramp from outside the input's range). */
static int32_t ramp_at(const tire_model_q_t *model, int32_t from, int32_t to, uint32_t elapsed)
{
    int32_t v = to;
    if ((elapsed + 1U) < model->hold_ticks) {
        bool sat = false;
        const uint32_t part = (elapsed + 1U) * model->hold_inv_q24; /* < 2^24 */
        const int32_t part_q24 = (int32_t)part;
        v = tire_add_q(from, tire_mul_q(tire_sub_q(to, from, &sat), part_q24, 24U, &sat), &sat);
    }
    return v;
}

/* The input hold of input k (held_input of tire_model.c). */
static int32_t held_input_q(tire_model_q_t *model, uint32_t k, int32_t previous, int32_t value)
{
    int32_t held = value;
    const uint32_t ticks = model->hold_ticks;
    if (ticks > 1U) {
        if (!model->started) {
            model->from[k] = value;
            model->elapsed[k] = (uint8_t)ticks;
        } else if (value != previous) {
            model->from[k] = ramp_at(model, model->from[k], previous, model->elapsed[k]);
            model->elapsed[k] = 0U;
        } else if (model->elapsed[k] < ticks) {
            model->elapsed[k]++;
        } else {
            /* ramp done */
        }
        held = ramp_at(model, model->from[k], value, model->elapsed[k]);
    }
    return held;
}

/* Prescribed rim motion and loads of one tick, in the inputs' formats. */
typedef struct {
    int32_t v_q23;
    int32_t omega_q23;
    int32_t load_q15;
    int32_t pressure_q8;
    int32_t torque_q15;
    bool rim_spin_free;
} drive_q_t;

static drive_q_t check_inputs_q(tire_model_q_t *model, const tire_input_q_t *in, uint32_t *status)
{
    int32_t *held = model->held;
    int32_t previous[TIRE_HOLD_INPUTS];
    for (uint32_t i = 0U; i < TIRE_HOLD_INPUTS; i++) {
        previous[i] = held[i];
    }
    drive_q_t d;
    d.v_q23 = checked_input_q(in->ground_speed_q23, true, &held[0], 0, Q_SPEED_MAX, status);
    d.load_q15 = checked_input_q(in->load_q15, true, &held[2], 0, Q_LOAD_MAX, status);
    d.pressure_q8 = checked_input_q(in->pressure_q8, true, &held[3], Q_PRESSURE_MIN, Q_PRESSURE_MAX, status);
    d.torque_q15 = 0;
    if (in->drive_torque_valid) {
        d.torque_q15 = checked_input_q(in->drive_torque_q15, true, &held[4], -Q_TORQUE_MAX, Q_TORQUE_MAX, status);
    }
    d.rim_spin_free = (!in->wheel_speed_valid) && in->drive_torque_valid && model->started;
    if (d.rim_spin_free) {
        *status |= TIRE_STATUS_INPUT_NONFINITE | TIRE_STATUS_FALLBACK;
        d.omega_q23 = model->y[Y_WA];
        held[1] = d.omega_q23;
        model->from[1] = d.omega_q23;
        model->elapsed[1] = model->hold_ticks;
    } else {
        d.omega_q23 = held_input_q(model, 1U, previous[1],
                                 checked_input_q(in->wheel_speed_q23, in->wheel_speed_valid, &held[1], 0,
                                               Q_WHEEL_SPEED_MAX, status));
    }
    d.v_q23 = held_input_q(model, 0U, previous[0], d.v_q23);
    d.load_q15 = held_input_q(model, 2U, previous[2], d.load_q15);
    d.pressure_q8 = held_input_q(model, 3U, previous[3], d.pressure_q8);
    if (in->drive_torque_valid) {
        d.torque_q15 = held_input_q(model, 4U, previous[4], d.torque_q15);
    }
    bool sat = false;
    const int32_t rim_speed = tire_mul_q(d.omega_q23, model->wheel.radius_q27, 27U, &sat);
    if (rim_speed < Q_SLIP_SPEED_REG) {
        if (d.v_q23 < Q_SLIP_SPEED_REG) {
            *status |= TIRE_STATUS_STANDSTILL;
        } else {
            *status |= TIRE_STATUS_LOCKED_WHEEL;
        }
    }
    return d;
}

/* -------------------------------------------------------------- soil --- */

/* Regularised slip of the ring (tire_ring_slip): (omega R - v) / max(|omega
 * R|, v_reg), clamped to +-1 (TIRE_STATUS_SLIP_SATURATED). */
static int32_t ring_slip(int32_t v_q23, int32_t omega_q23, int32_t radius_q27, int32_t *den_q23, bool *saturated,
                         uint32_t *status)
{
    bool sat = false;
    const int32_t rim = tire_mul_q(omega_q23, radius_q27, 27U, &sat);
    const uint32_t rim_abs = tire_abs_q(rim);
    const uint32_t d = (rim_abs > (uint32_t)Q_SLIP_SPEED_REG) ? rim_abs : (uint32_t)Q_SLIP_SPEED_REG;
    const int64_t num = (int64_t)rim - v_q23;
    int32_t s = 0;
    *saturated = false;
    if ((num >= (int64_t)d) || (num <= -(int64_t)d)) {
        s = (num > 0) ? Q_ONE_Q30 : -Q_ONE_Q30;
        *saturated = (num > (int64_t)d) || (num < -(int64_t)d);
    } else {
        s = tire_div_q((int32_t)num, (int32_t)d, 30U, &sat);
    }
    if (*saturated) {
        *status |= TIRE_STATUS_SLIP_SATURATED;
    }
    if (sat) {
        *status |= TIRE_STATUS_SATURATED;
    }
    *den_q23 = (int32_t)d;
    return s;
}

/* The soil forces at the state (soil_evaluate of tire_model.c, rigid
 * contact), with the slip partials on a refresh. */
static void soil_evaluate_q(const tire_model_q_t *model, bool partials, soil_eval_q_t *se)
{
    const int32_t *y = model->y;
    const int32_t r = model->wheel.radius_q27;
    bool sat = false;
    se->status = 0U;
    se->slip_q30 = ring_slip(y[Y_VBX], y[Y_WB], r, &se->slip_den_q23, &se->slip_saturated, &se->status);
    int32_t h = tire_sub_q(r, y[Y_ZB], &sat);
    if (h > r) {
        h = r;
        se->status |= TIRE_STATUS_SINKAGE_LIMIT;
    }
    if (h <= 0) {
        h = 0;
        se->status |= TIRE_STATUS_LIFTOFF;
    }
    se->sinkage_q27 = h;
    tire_terrain_forces_q(&model->terrain, h, se->slip_q30, partials, &se->f);
    int32_t fz = se->f.fz_q15;
    if (h > 0) { /* normal damping: N s/m (Q8) times m/s (Q23) */
        fz = tire_sub_q(fz, tire_mul_q(model->soil_damping_q8, y[Y_VBZ], 16U, &sat), &sat);
    }
    se->fz_clamped = fz < 0; /* the soil only pushes */
    se->fz_total_q15 = se->fz_clamped ? 0 : fz;
    if (sat || se->f.saturated) {
        se->status |= TIRE_STATUS_SATURATED;
    }
}

/* ----------------------------------------------------------- the step --- */

static void link_state_of(const int32_t y[TIRE_STATE_COUNT], const drive_q_t *d, tire_link_state_q_t *ls, bool *sat)
{
    ls->dx_q27 = y[Y_DX];
    ls->dz_q27 = y[Y_DZ];
    ls->dtheta_q29 = y[Y_DTH];
    ls->u_q23[0] = tire_sub_q(y[Y_VBX], d->v_q23, sat);
    ls->u_q23[1] = tire_sub_q(y[Y_VBZ], y[Y_VAZ], sat);
    ls->u_q23[2] = tire_sub_q(y[Y_WB], y[Y_WA], sat);
    ls->pressure_q8 = d->pressure_q8;
}

/* f(y) as the step needs it: the position rates (Q23) and the velocity
 * changes h f_v (Q19), paper eq. 1-2 with the rim's x and spin prescribed. */
static void derivatives_q(const tire_model_q_t *model, const drive_q_t *d, const tire_link_state_q_t *ls,
                        const tire_link_result_q_t *lr, const soil_eval_q_t *se, int32_t rate[TIRE_POSITION_COUNT],
                        int32_t dv[TIRE_VELOCITY_COUNT], bool *sat)
{
    const int32_t *y = model->y;
    const int32_t gh = model->gravity_impulse_q19;
    rate[0] = ls->u_q23[0];
    rate[1] = ls->u_q23[1];
    rate[2] = ls->u_q23[2];
    rate[3] = y[Y_VBZ];
    /* force balances in Q11: the soil's Q15 forces and the inputs 4 bits down */
    const int32_t fx = tire_shift32_q(se->f.fx_q15, 4U);
    const int32_t fz = tire_shift32_q(se->fz_total_q15, 4U);
    const int32_t mg = tire_shift32_q(se->f.moment_q15, 4U);
    const int32_t load = tire_shift32_q(d->load_q15, 4U);
    const int32_t *fl = lr->force_q11;
    dv[0] = tire_gain_apply_q(tire_sub_q(fx, fl[0], sat), model->h_per_mass[0], sat);
    dv[1] = tire_sub_q(tire_gain_apply_q(tire_sub_q(fz, fl[1], sat), model->h_per_mass[0], sat), gh, sat);
    dv[2] = tire_gain_apply_q(tire_sub_q(tire_sub_q(0, fl[2], sat), mg, sat), model->h_per_mass[1], sat);
    dv[3] = tire_sub_q(tire_gain_apply_q(tire_sub_q(fl[1], load, sat), model->h_per_mass[2], sat), gh, sat);
    dv[4] = d->rim_spin_free ? tire_gain_apply_q(tire_add_q(fl[2], tire_shift32_q(d->torque_q15, 4U), sat),
                                                 model->h_per_mass[3], sat)
                             : 0;
}

/* The slip's partials for the step matrix, from one division: 1 / d (d =
 * max(|omega_B R|, v_reg) >= 0.05 m/s: at most 20 s/m, Q26) and, above the
 * regularisation speed, v_Bx / d = 1 - s (Q30). */
typedef struct {
    int32_t inv_den_q26;
    int32_t speed_ratio_q30;
    bool fast;
} slip_partials_t;

static slip_partials_t slip_partials(const tire_model_q_t *model, const soil_eval_q_t *se, bool *sat)
{
    const int32_t *y = model->y;
    slip_partials_t p;
    p.inv_den_q26 = tire_div_q(0x800000, se->slip_den_q23, 26U, sat); /* 1 in Q23 over Q23 */
    p.fast = se->slip_den_q23 > Q_SLIP_SPEED_REG; /* |omega_B R| above the regularisation speed */
    p.speed_ratio_q30 = tire_mul_q(y[Y_VBX], p.inv_den_q26, 19U, sat);
    return p;
}

/* d F / d v_Bx and d F / d omega_B (N s/m, N s: Q8) of a force of slip
 * partial dfds (Q11 per unit slip): d s / d v = -1 / d; d s / d omega =
 * v R / (omega R)^2 above the regularisation speed, R / d below. */
static void slip_slopes(const tire_model_q_t *model, const soil_eval_q_t *se, const slip_partials_t *p,
                        int32_t dfds_q11, int32_t *dfdv_q8, int32_t *dfdw_q8, bool *sat)
{
    *dfdv_q8 = 0;
    *dfdw_q8 = 0;
    if (!se->slip_saturated) {
        *dfdv_q8 = -tire_mul_q(dfds_q11, p->inv_den_q26, 29U, sat);
        int32_t per_rad = tire_mul_q(dfds_q11, model->wheel.radius_q27, 27U, sat); /* Q11 N m */
        if (p->fast) {
            per_rad = tire_mul_q(per_rad, p->speed_ratio_q30, 30U, sat);
        }
        *dfdw_q8 = tire_mul_q(per_rad, p->inv_den_q26, 29U, sat);
    }
}

/* theta_z x, rounded: the vertical rows' theta (tire_step_theta_now). */
static int32_t theta_times(const tire_model_q_t *model, int32_t x, bool *sat)
{
    const uint32_t num = tire_step_theta_now(model->step.theta_num, model->step.regime);
    return tire_mul_q(x, (int32_t)num, TIRE_STEP_THETA_SHIFT, sat);
}

/* A refresh: S = I - h Theta_v W_vv - h^2 Theta_v W_vq Theta_q K and G =
 * h^2 Theta_v W_vq, Theta theta_z on the vertical rows and positions and 1
 * elsewhere (refresh_step of tire_model.c, where the derivation is), then S
 * factorised. */
static bool refresh_step_q(tire_model_q_t *model, const drive_q_t *d, const tire_link_result_q_t *lr,
                         const soil_eval_q_t *se, bool *sat)
{
    tire_step_matrix_q_t *st = &model->step;
    int32_t (*hw)[TIRE_VELOCITY_COUNT] = st->lu_q21; /* h W_vv, then S */
    int32_t (*g)[TIRE_POSITION_COUNT] = st->g_q21;
    /* link rows: the link output of each velocity row, its sign, its mass */
    static const uint8_t link_output[TIRE_VELOCITY_COUNT] = {0U, 1U, 2U, 1U, 2U};
    static const uint8_t mass_of[TIRE_VELOCITY_COUNT] = {0U, 0U, 1U, 2U, 3U};
    for (uint32_t r = 0U; r < TIRE_VELOCITY_COUNT; r++) {
        for (uint32_t c = 0U; c < TIRE_VELOCITY_COUNT; c++) {
            hw[r][c] = 0;
        }
        for (uint32_t c = 0U; c < TIRE_POSITION_COUNT; c++) {
            g[r][c] = 0;
        }
        const uint32_t i = link_output[r];
        const uint32_t m = mass_of[r];
        if ((r < 4U) || d->rim_spin_free) {
            /* h / m times a slope in Q8 is Q21: the gain's Q11 -> Q19 shift moved by 5 */
            int32_t damp = tire_gain_apply_shifted_q(lr->damping_q8[i], model->h_per_mass[m], 5, sat);
            int32_t spring = tire_gain_apply_q(lr->stiffness_q8[i], model->h2_per_mass[m], sat);
            if (r < 3U) { /* the ring gets the link's force with the opposite sign */
                damp = -damp;
                spring = -spring;
            }
            hw[r][i] = damp;
            g[r][i] = spring;
            if (i > 0U) { /* u_1 = vBz - vAz, u_2 = wB - wA */
                hw[r][i + 2U] = -damp;
            }
        }
    }
    /* soil rows: h = R - zB, s = s(vBx, wB); none while F_gz is clamped */
    const tire_terrain_q_forces_t *tf = &se->f;
    if (se->sinkage_q27 > 0) {
        /* d F / d h ~ (n + 1/2) F / h, the Bekker scaling: N/m in Q8 */
        const int32_t n_half = tire_add_q((int32_t)model->terrain.exponent_n_q30, Q_HALF_Q30, sat);
        const int32_t h = se->sinkage_q27;
        const int32_t dfx_dh = tire_div_q(tire_mul_q(tf->fx_q15, n_half, 30U, sat), h, 20U, sat);
        const int32_t dfz_dh = se->fz_clamped ? 0 : tire_div_q(tire_mul_q(tf->fz_q15, n_half, 30U, sat), h, 20U, sat);
        const int32_t dm_dh = tire_div_q(tire_mul_q(tf->moment_q15, n_half, 30U, sat), h, 20U, sat);
        g[0][3] = tire_sub_q(g[0][3], tire_gain_apply_q(dfx_dh, model->h2_per_mass[0], sat), sat);
        g[1][3] = tire_sub_q(g[1][3], tire_gain_apply_q(dfz_dh, model->h2_per_mass[0], sat), sat);
        g[2][3] = tire_add_q(g[2][3], tire_gain_apply_q(dm_dh, model->h2_per_mass[1], sat), sat);
        if (!se->fz_clamped) {
            hw[1][1] = tire_sub_q(hw[1][1], tire_gain_apply_shifted_q(model->soil_damping_q8, model->h_per_mass[0], 5, sat), sat);
        }
    }
    int32_t dv_q8 = 0;
    int32_t dw_q8 = 0;
    const slip_partials_t sp = slip_partials(model, se, sat);
    slip_slopes(model, se, &sp, tf->dfx_dslip_q11, &dv_q8, &dw_q8, sat);
    hw[0][0] = tire_add_q(hw[0][0], tire_gain_apply_shifted_q(dv_q8, model->h_per_mass[0], 5, sat), sat);
    hw[0][2] = tire_add_q(hw[0][2], tire_gain_apply_shifted_q(dw_q8, model->h_per_mass[0], 5, sat), sat);
    if (!se->fz_clamped) {
        slip_slopes(model, se, &sp, tf->dfz_dslip_q11, &dv_q8, &dw_q8, sat);
        hw[1][0] = tire_add_q(hw[1][0], tire_gain_apply_shifted_q(dv_q8, model->h_per_mass[0], 5, sat), sat);
        hw[1][2] = tire_add_q(hw[1][2], tire_gain_apply_shifted_q(dw_q8, model->h_per_mass[0], 5, sat), sat);
    }
    slip_slopes(model, se, &sp, tf->dmoment_dslip_q11, &dv_q8, &dw_q8, sat);
    hw[2][0] = tire_sub_q(hw[2][0], tire_gain_apply_shifted_q(dv_q8, model->h_per_mass[1], 5, sat), sat);
    hw[2][2] = tire_sub_q(hw[2][2], tire_gain_apply_shifted_q(dw_q8, model->h_per_mass[1], 5, sat), sat);
    /* S and G in place; K maps velocities to the position rates */
    for (uint32_t r = 0U; r < TIRE_VELOCITY_COUNT; r++) {
        int32_t *q = g[r];
        const bool vertical = (r == 1U) || (r == 3U); /* vBz, vAz */
        const int32_t dz = theta_times(model, q[1], sat);
        const int32_t gk[TIRE_VELOCITY_COUNT] = {q[0], theta_times(model, tire_add_q(q[1], q[3], sat), sat), q[2], -dz,
                                                 -q[2]};
        for (uint32_t c = 0U; c < TIRE_VELOCITY_COUNT; c++) {
            const int32_t w = tire_add_q(hw[r][c], gk[c], sat);
            hw[r][c] = vertical ? -theta_times(model, w, sat) : -w;
        }
        for (uint32_t k = 0U; vertical && (k < TIRE_POSITION_COUNT); k++) {
            q[k] = theta_times(model, q[k], sat);
        }
        hw[r][r] = tire_add_q(hw[r][r], Q_ONE_Q21, sat);
    }
    return tire_lu_factor_q(st->lu_q21, st->perm, sat);
}

/* y += (I - h Theta W)^-1 h f(y) from the factorised step (apply_step of
 * tire_model.c): the velocities, then the positions by the kinematics. */
static void apply_step_q(tire_model_q_t *model, const int32_t rate[TIRE_POSITION_COUNT],
                       const int32_t hf[TIRE_VELOCITY_COUNT], bool *sat)
{
    const tire_step_matrix_q_t *st = &model->step;
    int32_t rhs[TIRE_VELOCITY_COUNT];
    for (uint32_t r = 0U; r < TIRE_VELOCITY_COUNT; r++) {
        const int32_t *g = st->g_q21[r];
        int32_t sum = hf[r];
        for (uint32_t k = 0U; k < TIRE_POSITION_COUNT; k++) {
            if (g[k] != 0) { /* G has 8 entries of 20 at most: the link's diagonal and the soil's z_B column */
                sum = tire_add_q(sum, tire_mul_q(g[k], rate[k], (Q_W_FRAC + 23U) - Q_DV_FRAC, sat), sat);
            }
        }
        rhs[r] = sum;
    }
    int32_t dv[TIRE_VELOCITY_COUNT];
    tire_lu_solve_q(st->lu_q21, st->perm, rhs, dv, sat);
    int32_t *y = model->y;
    int32_t dv23[TIRE_VELOCITY_COUNT];
    for (uint32_t r = 0U; r < TIRE_VELOCITY_COUNT; r++) {
        dv23[r] = tire_sat32_q((int64_t)dv[r] * 16, sat); /* Q19 to the velocities' Q23 */
    }
    /* positions: h (rate + Theta_q K dv) from Q23 to Q27 (Q29 for the rotation) */
    const int32_t tdz = theta_times(model, tire_sub_q(dv23[1], dv23[3], sat), sat);
    const int32_t tzb = theta_times(model, dv23[1], sat);
    y[Y_DX] = tire_add_q(y[Y_DX], tire_gain_apply_q(tire_add_q(rate[0], dv23[0], sat), model->tick, sat), sat);
    y[Y_DZ] = tire_add_q(y[Y_DZ], tire_gain_apply_q(tire_add_q(rate[1], tdz, sat), model->tick, sat), sat);
    y[Y_DTH] = tire_add_q(
        y[Y_DTH], tire_gain_apply_shifted_q(tire_sub_q(tire_add_q(rate[2], dv23[2], sat), dv23[4], sat), model->tick, 2, sat), sat);
    y[Y_ZB] = tire_add_q(y[Y_ZB], tire_gain_apply_q(tire_add_q(rate[3], tzb, sat), model->tick, sat), sat);
    for (uint32_t r = 0U; r < TIRE_VELOCITY_COUNT; r++) {
        y[(uint32_t)Y_VBX + r] = tire_add_q(y[(uint32_t)Y_VBX + r], dv23[r], sat);
    }
}

static void write_output_q(const tire_model_q_t *model, const soil_eval_q_t *se, uint32_t status, tire_output_q_t *out)
{
    bool sat = false;
    out->drawbar_pull_q15 = se->f.fx_q15;
    out->vertical_force_q15 = se->fz_total_q15;
    out->wheel_torque_q15 = se->f.moment_q15;
    out->motion_resistance_q15 = se->f.resistance_q15;
    out->rolling_resistance_torque_q15 = tire_mul_q(model->wheel.radius_q27, se->f.resistance_q15, 27U, &sat);
    out->sinkage_q27 = se->sinkage_q27;
    out->slip_q30 = se->slip_q30;
    out->status = status | se->status;
    if (sat) {
        out->status |= TIRE_STATUS_SATURATED;
    }
}

/* f(y) and the tick's outputs, and on a refresh the step matrix from W(y)
 * (evaluate of tire_model.c). */
static int8_t evaluate_q(tire_model_q_t *model, const drive_q_t *d, bool refresh, uint32_t status,
                       int32_t rate[TIRE_POSITION_COUNT], int32_t hf[TIRE_VELOCITY_COUNT], tire_output_q_t *output)
{
    bool sat = false;
    tire_link_state_q_t ls;
    tire_link_result_q_t lr;
    link_state_of(model->y, d, &ls, &sat);
    int8_t rc = model->link.eval(model->link.context, &ls, refresh, &lr);
    if (rc == TIRE_OK) {
        soil_eval_q_t se;
        soil_evaluate_q(model, refresh, &se);
        derivatives_q(model, d, &ls, &lr, &se, rate, hf, &sat);
        if (refresh) {
            model->step.valid = refresh_step_q(model, d, &lr, &se, &sat);
            rc = model->step.valid ? TIRE_OK : TIRE_ERR_LINK;
        }
        uint32_t st = status | lr.status;
        if (sat) {
            st |= TIRE_STATUS_SATURATED;
        }
        write_output_q(model, &se, st, output);
    } else {
        rc = TIRE_ERR_LINK;
    }
    return rc;
}

/* ------------------------------------------------ placement, sanity --- */

/* Newton on one link axis: the deflection at which force[axis] = target. */
static int8_t link_deflection_q(tire_model_q_t *model, const drive_q_t *d, uint32_t axis, uint32_t state_index,
                              int32_t target_q15)
{
    int8_t rc = TIRE_OK;
    const int32_t limit = (axis == 2U) ? (int32_t)Q_ROTATION_MAX : (int32_t)Q_DEFLECTION_MAX;
    uint32_t to_state = 24U; /* N (Q11) over N/m (Q8) to Q27, Q29 for the rotation */
    if (axis == 2U) {
        to_state = 26U;
    }
    bool target_sat = false;
    const int32_t target_q11 = tire_shift64_q(target_q15, 4U, &target_sat);
    for (uint32_t it = 0U; (it < 8U) && (rc == TIRE_OK); it++) {
        bool sat = false;
        tire_link_state_q_t ls;
        tire_link_result_q_t lr;
        link_state_of(model->y, d, &ls, &sat);
        rc = model->link.eval(model->link.context, &ls, true, &lr);
        const int32_t slope = lr.stiffness_q8[axis];
        if ((rc == TIRE_OK) && (slope > 0)) {
            const int32_t step = tire_div_q(tire_sub_q(lr.force_q11[axis], target_q11, &sat), slope, to_state, &sat);
            model->y[state_index] = clamp(tire_sub_q(model->y[state_index], step, &sat), -limit, limit);
        }
    }
    return rc;
}

/* The wheel at the static equilibrium of the drive (tire_place_at_equilibrium). */
static int8_t place_at_equilibrium(tire_model_q_t *model, const drive_q_t *d)
{
    bool sat = false;
    bool saturated = false;
    uint32_t unused = 0U;
    int32_t den = 0;
    int32_t *y = model->y;
    const int32_t r = model->wheel.radius_q27;
    const int32_t slip = ring_slip(d->v_q23, d->omega_q23, r, &den, &saturated, &unused);
    tire_terrain_q_forces_t eq;
    const int32_t h =
        tire_rigid_equilibrium_q(&model->terrain, r, slip, tire_add_q(d->load_q15, model->weight_q15[1], &sat), &eq);
    for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
        y[i] = 0;
    }
    y[Y_ZB] = r - h;
    y[Y_VBX] = d->v_q23;
    y[Y_WB] = d->omega_q23;
    y[Y_WA] = d->omega_q23;
    int8_t rc = link_deflection_q(model, d, 1U, Y_DZ, tire_add_q(d->load_q15, model->weight_q15[0], &sat));
    if (rc == TIRE_OK) {
        rc = link_deflection_q(model, d, 0U, Y_DX, eq.fx_q15);
    }
    if (rc == TIRE_OK) {
        rc = link_deflection_q(model, d, 2U, Y_DTH, -eq.moment_q15);
    }
    model->step.valid = false;
    return rc;
}

static bool magnitude_below(int32_t v, int32_t max)
{
    return tire_abs_q(v) < (uint32_t)max;
}

static bool state_is_sane_q(const tire_model_q_t *model)
{
    const int32_t *y = model->y;
    const int32_t r = model->wheel.radius_q27;
    return magnitude_below(y[Y_DX], Q_DEFLECTION_MAX) && magnitude_below(y[Y_DZ], Q_DEFLECTION_MAX) &&
           magnitude_below(y[Y_DTH], Q_ROTATION_MAX) && (y[Y_ZB] > 0) && (y[Y_ZB] < (4 * r)) &&
           magnitude_below(y[Y_VBX], Q_RING_SPEED_MAX) && magnitude_below(y[Y_VBZ], Q_RING_SPEED_MAX) &&
           magnitude_below(y[Y_VAZ], Q_RING_SPEED_MAX) && magnitude_below(y[Y_WB], Q_SPIN_MAX) &&
           magnitude_below(y[Y_WA], Q_SPIN_MAX);
}

/* Whether this tick refreshes the step matrix (refresh_due of tire_model.c):
 * the slip's saturation without its division, |omega R - v| > max(|omega R|,
 * v_reg). */
static bool refresh_due_q(tire_model_q_t *model, const drive_q_t *d)
{
    const int32_t *y = model->y;
    const int32_t r = model->wheel.radius_q27;
    bool sat = false;
    const int32_t rim = tire_mul_q(y[Y_WB], r, 27U, &sat);
    const uint32_t rim_abs = tire_abs_q(rim);
    const bool slow = rim_abs <= (uint32_t)Q_SLIP_SPEED_REG;
    const int64_t num = (int64_t)rim - y[Y_VBX];
    const int64_t den = slow ? (int64_t)Q_SLIP_SPEED_REG : (int64_t)rim_abs;
    uint8_t regime = (y[Y_ZB] < r) ? REGIME_CONTACT : 0U;
    regime |= ((num > den) || (num < -den)) ? REGIME_SATURATED : 0U;
    regime |= slow ? REGIME_SLOW : 0U;
    regime |= d->rim_spin_free ? REGIME_RIM_FREE : 0U;
    tire_step_matrix_q_t *s = &model->step;
    bool due = !s->valid || (regime != s->regime);
    if (s->countdown == 0U) {
        due = true;
        s->countdown = (uint16_t)(s->period - 1U);
    } else {
        s->countdown = (uint16_t)(s->countdown - 1U);
    }
    s->regime = regime;
    return due;
}

static void zero_output(tire_output_q_t *output, uint32_t status)
{
    output->drawbar_pull_q15 = 0;
    output->vertical_force_q15 = 0;
    output->wheel_torque_q15 = 0;
    output->motion_resistance_q15 = 0;
    output->rolling_resistance_torque_q15 = 0;
    output->sinkage_q27 = 0;
    output->slip_q30 = 0;
    output->status = status | TIRE_STATUS_STATE_RESET;
}

static int8_t step_checked_q(tire_model_q_t *model, const tire_input_q_t *input, tire_output_q_t *output)
{
    uint32_t status = 0U;
    const drive_q_t d = check_inputs_q(model, input, &status);
    int8_t rc = TIRE_OK;
    if (model->started && !state_is_sane_q(model)) {
        status |= TIRE_STATUS_STATE_RESET; /* corrupted since the last tick */
        model->started = false;
    }
    if (!model->started) {
        rc = place_at_equilibrium(model, &d);
        model->started = true;
    }
    if (!d.rim_spin_free) {
        model->y[Y_WA] = d.omega_q23;
    }
    int32_t rate[TIRE_POSITION_COUNT];
    int32_t hf[TIRE_VELOCITY_COUNT];
    if (rc == TIRE_OK) {
        rc = evaluate_q(model, &d, refresh_due_q(model, &d), status, rate, hf, output);
    }
    if (rc == TIRE_OK) {
        bool sat = false;
        apply_step_q(model, rate, hf, &sat);
        if (sat) {
            output->status |= TIRE_STATUS_SATURATED;
        }
        if (!state_is_sane_q(model)) { /* diverged: this tick's outputs come from the re-placed state */
            status |= TIRE_STATUS_STATE_RESET;
            rc = place_at_equilibrium(model, &d);
            if (rc == TIRE_OK) {
                rc = evaluate_q(model, &d, true, status, rate, hf, output);
            }
        }
    }
    if (rc != TIRE_OK) {
        zero_output(output, status); /* state re-placed next tick */
        model->started = false;
    }
    return rc;
}

int8_t tire_step_q(tire_model_q_t *model, const tire_input_q_t *input, tire_output_q_t *output)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready_q(model) && (input != NULL) && (output != NULL)) {
        rc = step_checked_q(model, input, output);
    }
    return rc;
}
