/*
 * tire_model.c - rim + tread ring dynamics (paper eq. 1-3) stepped at a fixed
 * tick with a linearly implicit (Rosenbrock-Euler) integrator.
 *
 * The rim-ring link is stiff (fast eigenvalue ~ -5.8e3 1/s, DESIGN.md 1) and
 * the soil's slip sensitivity becomes stiff at low speed, so each tick solves
 * (I - h J) dy = h f(y) with the analytic Jacobian J of link and soil.
 */
#include "tire.h"

#include <stddef.h>

#include "tire_linsolve.h"
#include "tire_math.h"
#include "tire_terrain.h"

#define TIRE_MODEL_MAGIC 0x54495245UL /* "TIRE" */
#define GRAVITY_MPS2 TIRE_R(9.80665)

/* Integrator state layout (README "Integrator"). */
/* cppcheck-suppress misra-c2012-2.4 ; deviation D6: the addon names an untagged enum and calls it unused */
enum {
    Y_DX = 0,   /* ring minus rim, longitudinal, m */
    Y_DZ = 1,   /* ring minus rim, vertical, m */
    Y_DTH = 2,  /* ring minus rim, rotation, rad */
    Y_ZB = 3,   /* ring centre height above the undisturbed soil surface, m */
    Y_VBX = 4,  /* ring forward speed, m/s */
    Y_VBZ = 5,  /* ring vertical speed, m/s */
    Y_WB = 6,   /* ring spin, rad/s */
    Y_VAZ = 7,  /* rim vertical speed, m/s */
    Y_WA = 8    /* rim spin, rad/s: prescribed, or free under drive torque (fallback) */
};

/* Beyond these the state is not a rolling wheel any more: re-initialise. */
#define LINK_DEFLECTION_MAX TIRE_R(0.5)   /* m or rad */
#define RING_HEIGHT_MAX_RADII TIRE_R(4.0)

/* Prescribed rim motion and loads for one tick, after input checks. */
typedef struct {
    tire_real_t v_mps;
    tire_real_t omega_radps;
    tire_real_t load_n;
    tire_real_t pressure_kpa;
    tire_real_t torque_nm;
    bool rim_spin_free; /* fallback: omega invalid, integrate the rim from the torque */
} drive_t;

/* Soil side of one evaluation. */
typedef struct {
    tire_terrain_forces_t f;
    tire_real_t fz_total_n; /* static + normal damping, clamped >= 0 */
    tire_real_t sinkage_m;
    tire_real_t slip;
    uint32_t status;
} soil_eval_t;

static bool wheel_is_valid(const tire_wheel_t *w)
{
    return tire_isfinite(w->rim_mass_kg) && (w->rim_mass_kg > TIRE_R(0.0)) &&
           tire_isfinite(w->rim_inertia_kgm2) && (w->rim_inertia_kgm2 > TIRE_R(0.0)) &&
           tire_isfinite(w->ring_mass_kg) && (w->ring_mass_kg > TIRE_R(0.0)) &&
           tire_isfinite(w->ring_inertia_kgm2) && (w->ring_inertia_kgm2 > TIRE_R(0.0)) &&
           tire_isfinite(w->radius_m) && (w->radius_m > TIRE_R(0.05)) && (w->radius_m < TIRE_R(5.0)) &&
           tire_isfinite(w->width_m) && (w->width_m > TIRE_R(0.01)) && (w->width_m < TIRE_R(5.0));
}

/* Soil valid and its stress modulus k = k_c / b + k_phi positive for this wheel. */
static bool soil_fits_wheel(const tire_soil_t *soil, const tire_wheel_t *wheel)
{
    return tire_soil_is_valid(soil) && (((soil->k_c / wheel->width_m) + soil->k_phi) > TIRE_R(0.0));
}

static bool tick_is_valid(tire_real_t tick_s)
{
    return tire_isfinite(tick_s) && (tick_s >= TIRE_R(1.0e-5)) && (tick_s <= TIRE_R(1.0e-2));
}

void tire_config_default(tire_config_t *config)
{
    if (config != NULL) {
        /* Paper Table 1 */
        config->wheel.rim_mass_kg = TIRE_R(3.2);
        config->wheel.rim_inertia_kgm2 = TIRE_R(0.461);
        config->wheel.ring_mass_kg = TIRE_R(9.6);
        config->wheel.ring_inertia_kgm2 = TIRE_R(0.809);
        config->wheel.radius_m = TIRE_R(0.35785);
        config->wheel.width_m = TIRE_R(0.235);
        config->soil = *tire_soil_preset(TIRE_SOIL_LETE);
        config->link = tire_link_linear(&tire_link_table1);
        config->tick_s = TIRE_R(0.001); /* DESIGN.md 5 */
    }
}

static bool model_is_ready(const tire_model_t *model)
{
    return (model != NULL) && (model->magic == TIRE_MODEL_MAGIC);
}

int8_t tire_init(tire_model_t *model, const tire_config_t *config)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((model != NULL) && (config != NULL)) {
        rc = TIRE_ERR_CONFIG;
        model->magic = 0U;
        if (wheel_is_valid(&config->wheel) && soil_fits_wheel(&config->soil, &config->wheel) &&
            (config->link.eval != NULL) && tick_is_valid(config->tick_s)) {
            model->config = *config;
            for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
                model->y[i] = TIRE_R(0.0);
            }
            /* Held until the first valid value of each input arrives. */
            model->last_valid.ground_speed_mps = TIRE_R(0.0);
            model->last_valid.wheel_speed_radps = TIRE_R(0.0);
            model->last_valid.load_n = TIRE_R(0.0);
            model->last_valid.pressure_kpa = TIRE_R(110.0); /* nominal, DESIGN.md 3 */
            model->last_valid.drive_torque_nm = TIRE_R(0.0);
            model->last_valid.drive_torque_valid = false;
            model->started = false;
            model->magic = TIRE_MODEL_MAGIC;
            rc = TIRE_OK;
        }
    }
    return rc;
}

int8_t tire_set_soil(tire_model_t *model, const tire_soil_t *soil)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready(model) && (soil != NULL)) {
        rc = TIRE_ERR_CONFIG;
        if (soil_fits_wheel(soil, &model->config.wheel)) {
            model->config.soil = *soil;
            rc = TIRE_OK;
        }
    }
    return rc;
}

int8_t tire_set_link(tire_model_t *model, tire_link_t link)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready(model)) {
        rc = TIRE_ERR_CONFIG;
        if (link.eval != NULL) {
            model->config.link = link;
            rc = TIRE_OK;
        }
    }
    return rc;
}

int8_t tire_input_from_slip(const tire_model_t *model, tire_real_t ground_speed_mps,
                            tire_real_t slip, tire_real_t load_n, tire_real_t pressure_kpa,
                            tire_input_t *input)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready(model) && (input != NULL) && tire_isfinite(ground_speed_mps) &&
        tire_isfinite(slip) && (slip < TIRE_R(1.0))) {
        /* s = 1 - v / (omega R)  =>  omega = v / ((1 - s) R) */
        input->ground_speed_mps = ground_speed_mps;
        input->wheel_speed_radps =
            ground_speed_mps / ((TIRE_R(1.0) - slip) * model->config.wheel.radius_m);
        input->load_n = load_n;
        input->pressure_kpa = pressure_kpa;
        input->drive_torque_nm = TIRE_R(0.0);
        input->drive_torque_valid = false;
        rc = TIRE_OK;
    }
    return rc;
}

/* One input field: non-finite -> held value; outside [lo, hi] -> clamped. */
static tire_real_t checked_input(tire_real_t raw, tire_real_t *held, tire_real_t lo, tire_real_t hi,
                                 uint32_t *status)
{
    tire_real_t value = *held;
    if (!tire_isfinite(raw)) {
        *status |= TIRE_STATUS_INPUT_NONFINITE;
    } else {
        value = tire_clamp(raw, lo, hi);
        if ((raw < lo) || (raw > hi)) {
            *status |= TIRE_STATUS_INPUT_RANGE;
        }
        *held = value;
    }
    return value;
}

static drive_t check_inputs(tire_model_t *model, const tire_input_t *in, uint32_t *status)
{
    tire_input_t *held = &model->last_valid;
    drive_t d;
    /* Reverse travel is not modelled: negative speeds clamp to 0 (README "Inputs"). */
    d.v_mps = checked_input(in->ground_speed_mps, &held->ground_speed_mps, TIRE_R(0.0),
                            TIRE_SPEED_MAX_MPS, status);
    d.load_n = checked_input(in->load_n, &held->load_n, TIRE_R(0.0), TIRE_LOAD_MAX_N, status);
    d.pressure_kpa = checked_input(in->pressure_kpa, &held->pressure_kpa, TIRE_PRESSURE_MIN_KPA,
                                   TIRE_PRESSURE_MAX_KPA, status);
    d.torque_nm = TIRE_R(0.0);
    const bool torque_usable = in->drive_torque_valid && tire_isfinite(in->drive_torque_nm);
    if (torque_usable) {
        d.torque_nm = checked_input(in->drive_torque_nm, &held->drive_torque_nm,
                                    -TIRE_TORQUE_MAX_NM, TIRE_TORQUE_MAX_NM, status);
    } else if (in->drive_torque_valid) {
        *status |= TIRE_STATUS_INPUT_NONFINITE;
    } else {
        /* not supplied: nothing to check */
    }
    d.rim_spin_free = (!tire_isfinite(in->wheel_speed_radps)) && torque_usable && model->started;
    if (d.rim_spin_free) {
        *status |= TIRE_STATUS_INPUT_NONFINITE | TIRE_STATUS_FALLBACK;
        d.omega_radps = model->y[Y_WA];
    } else {
        d.omega_radps = checked_input(in->wheel_speed_radps, &held->wheel_speed_radps, TIRE_R(0.0),
                                      TIRE_WHEEL_SPEED_MAX_RADPS, status);
    }
    const tire_real_t rim_speed = d.omega_radps * model->config.wheel.radius_m;
    if (rim_speed < TIRE_SLIP_SPEED_REG_MPS) {
        if (d.v_mps < TIRE_SLIP_SPEED_REG_MPS) {
            *status |= TIRE_STATUS_STANDSTILL;
        } else {
            *status |= TIRE_STATUS_LOCKED_WHEEL;
        }
    }
    return d;
}

/* Regularised slip of the ring (README "Slip") and its partials. */
static tire_real_t ring_slip(tire_real_t v, tire_real_t omega, tire_real_t radius, tire_real_t *ds_dv,
                             tire_real_t *ds_domega, uint32_t *status)
{
    const tire_real_t rim = omega * radius;
    const tire_real_t d = tire_fmax(tire_fabs(rim), TIRE_SLIP_SPEED_REG_MPS);
    const tire_real_t raw = (rim - v) / d;
    tire_real_t s = raw;
    *ds_dv = TIRE_R(-1.0) / d;
    /* d/d omega of (omega R - v) / (omega R) = v R / (omega R)^2 above the floor. */
    *ds_domega = (tire_fabs(rim) > TIRE_SLIP_SPEED_REG_MPS) ? ((v * radius) / (d * d)) : (radius / d);
    if ((raw > TIRE_R(1.0)) || (raw < TIRE_R(-1.0))) {
        s = tire_clamp(raw, TIRE_R(-1.0), TIRE_R(1.0));
        *ds_dv = TIRE_R(0.0);
        *ds_domega = TIRE_R(0.0);
        *status |= TIRE_STATUS_SLIP_SATURATED;
    }
    return s;
}

/* Link state from the integrator state and the prescribed rim speed. */
static void link_state(const tire_real_t y[TIRE_STATE_COUNT], const drive_t *d, tire_link_state_t *ls)
{
    ls->q[0] = y[Y_DX];
    ls->q[1] = y[Y_DZ];
    ls->q[2] = y[Y_DTH];
    ls->u[0] = y[Y_VBX] - d->v_mps;
    ls->u[1] = y[Y_VBZ] - y[Y_VAZ];
    ls->u[2] = y[Y_WB] - y[Y_WA];
    ls->pressure_kpa = d->pressure_kpa;
}

/*
 * f(y) and J = df/dy. Soil partials: slip exactly (at fixed theta_m); sinkage
 * by d F / d h ~ (n + 1/2) F / h, the Bekker rigid-wheel scaling F ~ h^(n+1/2).
 * An approximate J keeps Rosenbrock-Euler stable and leaves its fixed point
 * (the steady state) exact.
 */
/* The soil and ring part of f and J, given the link's forces at y. */
static void evaluate_soil_and_ring(const tire_model_t *model, const tire_real_t y[TIRE_STATE_COUNT], const drive_t *d,
                                   const tire_link_state_t *ls, const tire_link_result_t *lr,
                                   tire_real_t f[TIRE_STATE_COUNT],
                                   tire_real_t jac[TIRE_STATE_COUNT][TIRE_STATE_COUNT], soil_eval_t *soil_out)
{
    const tire_wheel_t *w = &model->config.wheel;
    const tire_soil_t *soil = &model->config.soil;
    const tire_real_t r = w->radius_m;

    soil_out->status = lr->status;

    /* Soil */
    tire_real_t ds_dv = TIRE_R(0.0);
    tire_real_t ds_dw = TIRE_R(0.0);
    soil_out->slip = ring_slip(y[Y_VBX], y[Y_WB], r, &ds_dv, &ds_dw, &soil_out->status);
    tire_real_t h = r - y[Y_ZB];
    if (h > r) {
        h = r;
        soil_out->status |= TIRE_STATUS_SINKAGE_LIMIT;
    }
    tire_real_t dscale_dh = TIRE_R(0.0); /* d ln F / d h */
    if (h > TIRE_R(0.0)) {
        dscale_dh = (soil->exponent_n + TIRE_R(0.5)) / h;
    } else {
        h = TIRE_R(0.0);
        soil_out->status |= TIRE_STATUS_LIFTOFF;
    }
    soil_out->sinkage_m = h;
    tire_terrain_forces(w, soil, h, soil_out->slip, &soil_out->f);
    const tire_terrain_forces_t *tf = &soil_out->f;
    tire_real_t fz = tf->fz_n;
    tire_real_t dfz_dvz = TIRE_R(0.0);
    if (h > TIRE_R(0.0)) {
        fz -= soil->damping_ns_per_m * y[Y_VBZ];
        dfz_dvz = -soil->damping_ns_per_m;
    }
    tire_real_t dfz_dh = dscale_dh * tf->fz_n;
    tire_real_t dfz_ds = tf->dfz_dslip_n;
    if (fz < TIRE_R(0.0)) { /* the soil only pushes */
        fz = TIRE_R(0.0);
        dfz_dvz = TIRE_R(0.0);
        dfz_dh = TIRE_R(0.0);
        dfz_ds = TIRE_R(0.0);
    }
    soil_out->fz_total_n = fz;

    /* f(y): paper eq. 1-2 with the rim's x and spin prescribed (or spin free). */
    const tire_real_t inv_mb = TIRE_R(1.0) / w->ring_mass_kg;
    const tire_real_t inv_ib = TIRE_R(1.0) / w->ring_inertia_kgm2;
    const tire_real_t inv_ma = TIRE_R(1.0) / w->rim_mass_kg;
    const tire_real_t inv_ia = TIRE_R(1.0) / w->rim_inertia_kgm2;
    f[Y_DX] = ls->u[0];
    f[Y_DZ] = ls->u[1];
    f[Y_DTH] = ls->u[2];
    f[Y_ZB] = y[Y_VBZ];
    f[Y_VBX] = (tf->fx_n - lr->force[0]) * inv_mb;
    f[Y_VBZ] = ((fz - lr->force[1]) * inv_mb) - GRAVITY_MPS2;
    f[Y_WB] = (-lr->force[2] - tf->moment_nm) * inv_ib;
    f[Y_VAZ] = ((lr->force[1] - d->load_n) * inv_ma) - GRAVITY_MPS2;
    f[Y_WA] = d->rim_spin_free ? ((lr->force[2] + d->torque_nm) * inv_ia) : TIRE_R(0.0);

    /* J: rows Y_DX .. Y_ZB are set here, rows Y_VBX .. Y_WA are written
     * whole by the loop over k below. The float step (solve_step) reads only
     * these six entries of rows Y_DX .. Y_ZB: a term added to those rows must
     * be added there too, or the float build drops it. */
    for (uint32_t i = 0U; i < (uint32_t)Y_VBX; i++) {
        for (uint32_t k = 0U; k < TIRE_STATE_COUNT; k++) {
            jac[i][k] = TIRE_R(0.0);
        }
    }
    jac[Y_DX][Y_VBX] = TIRE_R(1.0);
    jac[Y_DZ][Y_VBZ] = TIRE_R(1.0);
    jac[Y_DZ][Y_VAZ] = TIRE_R(-1.0);
    jac[Y_DTH][Y_WB] = TIRE_R(1.0);
    jac[Y_DTH][Y_WA] = TIRE_R(-1.0);
    jac[Y_ZB][Y_VBZ] = TIRE_R(1.0);
    /* Link partials dF_i/dy: q_j is state j; u_0 = vBx - v, u_1 = vBz - vAz, u_2 = wB - wA. */
    tire_real_t dlink[3][TIRE_STATE_COUNT];
    for (uint32_t i = 0U; i < 3U; i++) {
        dlink[i][Y_ZB] = TIRE_R(0.0); /* the only entry not set below */
        dlink[i][Y_DX] = lr->d_dq[i][0];
        dlink[i][Y_DZ] = lr->d_dq[i][1];
        dlink[i][Y_DTH] = lr->d_dq[i][2];
        dlink[i][Y_VBX] = lr->d_du[i][0];
        dlink[i][Y_VBZ] = lr->d_du[i][1];
        dlink[i][Y_VAZ] = -lr->d_du[i][1];
        dlink[i][Y_WB] = lr->d_du[i][2];
        dlink[i][Y_WA] = -lr->d_du[i][2];
    }
    for (uint32_t k = 0U; k < TIRE_STATE_COUNT; k++) {
        jac[Y_VBX][k] = -dlink[0][k] * inv_mb;
        jac[Y_VBZ][k] = -dlink[1][k] * inv_mb;
        jac[Y_WB][k] = -dlink[2][k] * inv_ib;
        jac[Y_VAZ][k] = dlink[1][k] * inv_ma;
        jac[Y_WA][k] = d->rim_spin_free ? (dlink[2][k] * inv_ia) : TIRE_R(0.0);
    }
    /* Soil partials: h = R - zB, s = s(vBx, wB). */
    jac[Y_VBX][Y_ZB] -= dscale_dh * tf->fx_n * inv_mb;
    jac[Y_VBX][Y_VBX] += tf->dfx_dslip_n * ds_dv * inv_mb;
    jac[Y_VBX][Y_WB] += tf->dfx_dslip_n * ds_dw * inv_mb;
    jac[Y_VBZ][Y_ZB] -= dfz_dh * inv_mb;
    jac[Y_VBZ][Y_VBZ] += dfz_dvz * inv_mb;
    jac[Y_VBZ][Y_VBX] += dfz_ds * ds_dv * inv_mb;
    jac[Y_VBZ][Y_WB] += dfz_ds * ds_dw * inv_mb;
    jac[Y_WB][Y_ZB] += dscale_dh * tf->moment_nm * inv_ib;
    jac[Y_WB][Y_VBX] -= tf->dmoment_dslip_nm * ds_dv * inv_ib;
    jac[Y_WB][Y_WB] -= tf->dmoment_dslip_nm * ds_dw * inv_ib;
}

static int8_t evaluate(const tire_model_t *model, const tire_real_t y[TIRE_STATE_COUNT], const drive_t *d,
                       tire_real_t f[TIRE_STATE_COUNT], tire_real_t jac[TIRE_STATE_COUNT][TIRE_STATE_COUNT],
                       soil_eval_t *soil_out)
{
    tire_link_state_t ls;
    tire_link_result_t lr;
    int8_t rc = TIRE_ERR_LINK;
    link_state(y, d, &ls);
    if ((model->config.link.eval(model->config.link.context, &ls, &lr) == TIRE_OK) &&
        tire_isfinite(lr.force[0] + lr.force[1] + lr.force[2])) {
        evaluate_soil_and_ring(model, y, d, &ls, &lr, f, jac, soil_out);
        rc = TIRE_OK;
    }
    return rc;
}

/* Newton on one link axis: the deflection q at which force[axis] = target. */
static int8_t link_deflection(const tire_model_t *model, const drive_t *d, tire_real_t y[TIRE_STATE_COUNT],
                              uint32_t axis, uint32_t state_index, tire_real_t target)
{
    int8_t rc = TIRE_OK;
    for (uint32_t it = 0U; (it < 8U) && (rc == TIRE_OK); it++) {
        tire_link_state_t ls;
        tire_link_result_t lr;
        link_state(y, d, &ls);
        rc = model->config.link.eval(model->config.link.context, &ls, &lr);
        const tire_real_t slope = lr.d_dq[axis][axis];
        if ((rc == TIRE_OK) && (slope > TIRE_R(0.0))) {
            const tire_real_t step = (lr.force[axis] - target) / slope;
            y[state_index] = tire_clamp(y[state_index] - step, -LINK_DEFLECTION_MAX, LINK_DEFLECTION_MAX);
        }
    }
    return rc;
}

/* Places the wheel at the static equilibrium of the current inputs: ring at
 * the quasi-static sinkage, link deflected to carry load, pull and torque. */
static int8_t place_at_equilibrium(tire_model_t *model, const drive_t *d)
{
    const tire_wheel_t *w = &model->config.wheel;
    const tire_real_t r = w->radius_m;
    tire_real_t *y = model->y;
    uint32_t unused = 0U;
    tire_real_t ds_dv = TIRE_R(0.0);
    tire_real_t ds_dw = TIRE_R(0.0);
    const tire_real_t slip = ring_slip(d->v_mps, d->omega_radps, r, &ds_dv, &ds_dw, &unused);
    const tire_real_t weight = (w->rim_mass_kg + w->ring_mass_kg) * GRAVITY_MPS2;
    tire_output_t eq;
    int8_t rc = tire_rigid_equilibrium(w, &model->config.soil, d->load_n + weight, slip, &eq);
    for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
        y[i] = TIRE_R(0.0);
    }
    y[Y_ZB] = r - eq.sinkage_m;
    y[Y_VBX] = d->v_mps;
    y[Y_WB] = d->omega_radps;
    y[Y_WA] = d->omega_radps;
    if (rc == TIRE_OK) {
        rc = link_deflection(model, d, y, 1U, Y_DZ, d->load_n + (w->rim_mass_kg * GRAVITY_MPS2));
    }
    if (rc == TIRE_OK) {
        rc = link_deflection(model, d, y, 0U, Y_DX, eq.drawbar_pull_n);
    }
    if (rc == TIRE_OK) {
        rc = link_deflection(model, d, y, 2U, Y_DTH, -eq.wheel_torque_nm);
    }
    return rc;
}

int8_t tire_link_state_now(const tire_model_t *model, tire_link_state_t *state)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready(model) && (state != NULL)) {
        drive_t d = {TIRE_R(0.0), TIRE_R(0.0), TIRE_R(0.0), TIRE_R(0.0), TIRE_R(0.0), false};
        d.v_mps = model->last_valid.ground_speed_mps; /* the speed the last tick used */
        d.pressure_kpa = model->last_valid.pressure_kpa;
        link_state(model->y, &d, state);
        rc = TIRE_OK;
    }
    return rc;
}

static bool state_is_sane(const tire_model_t *model)
{
    const tire_real_t *y = model->y;
    bool ok = true;
    for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
        ok = ok && tire_isfinite(y[i]);
    }
    const tire_real_t r = model->config.wheel.radius_m;
    return ok && (tire_fabs(y[Y_DX]) < LINK_DEFLECTION_MAX) && (tire_fabs(y[Y_DZ]) < LINK_DEFLECTION_MAX) &&
           (tire_fabs(y[Y_DTH]) < LINK_DEFLECTION_MAX) && (y[Y_ZB] > TIRE_R(0.0)) &&
           (y[Y_ZB] < (RING_HEIGHT_MAX_RADII * r)) && (tire_fabs(y[Y_VBX]) < (TIRE_R(2.0) * TIRE_SPEED_MAX_MPS)) &&
           (tire_fabs(y[Y_WB]) < (TIRE_R(2.0) * TIRE_WHEEL_SPEED_MAX_RADPS)) &&
           (tire_fabs(y[Y_WA]) < (TIRE_R(2.0) * TIRE_WHEEL_SPEED_MAX_RADPS));
}

static void write_output(const tire_model_t *model, const soil_eval_t *se, uint32_t status,
                         tire_output_t *out)
{
    out->drawbar_pull_n = se->f.fx_n;
    out->vertical_force_n = se->fz_total_n;
    out->wheel_torque_nm = se->f.moment_nm;
    out->motion_resistance_n = se->f.resistance_n;
    out->rolling_resistance_torque_nm = model->config.wheel.radius_m * se->f.resistance_n;
    out->sinkage_m = se->sinkage_m;
    out->slip = se->slip;
    out->status = status | se->status;
}

/* Solves (I - h J) dy = h f: a holds J and is destroyed, b holds f and
 * becomes dy. */
static bool solve_step(tire_real_t a[TIRE_STATE_COUNT][TIRE_STATE_COUNT], tire_real_t h, tire_real_t b[TIRE_STATE_COUNT])
{
#if TIRE_REAL_DOUBLE
    /* the reference build: the plain 9 x 9 elimination */
    for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
        for (uint32_t k = 0U; k < TIRE_STATE_COUNT; k++) {
            a[i][k] = -h * a[i][k];
        }
        a[i][i] += TIRE_R(1.0);
        b[i] *= h;
    }
    return tire_solve_dense(0U, a, b);
#else
    /* Rows Y_DX .. Y_ZB are the kinematics dq = h u, dz_B = h v_Bz
     * (evaluate_soil_and_ring): in I - h J a unit diagonal and, besides it,
     * nonzeros only in the six entries used below. Eliminating them first
     * (the pivot block is the identity, so no pivoting is needed for it)
     * leaves the 5 x 5 system of the velocities, I - h J_vv - h J_vq (h J_qv),
     * which is solved with partial pivoting; then dq = h f_q - A_qv dv. On
     * the M4F (QEMU -icount) this took 1.56 k instructions less per step
     * than the 9 x 9 elimination. The entries of I - h J are formed as in
     * the 9 x 9 form, only those that are used. */
    for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
        b[i] *= h;
    }
    a[Y_DX][Y_VBX] = -h * a[Y_DX][Y_VBX];
    a[Y_DZ][Y_VBZ] = -h * a[Y_DZ][Y_VBZ];
    a[Y_DZ][Y_VAZ] = -h * a[Y_DZ][Y_VAZ];
    a[Y_DTH][Y_WB] = -h * a[Y_DTH][Y_WB];
    a[Y_DTH][Y_WA] = -h * a[Y_DTH][Y_WA];
    a[Y_ZB][Y_VBZ] = -h * a[Y_ZB][Y_VBZ];
    for (uint32_t v = (uint32_t)Y_VBX; v < TIRE_STATE_COUNT; v++) {
        tire_real_t *row = a[v];
        for (uint32_t k = 0U; k < TIRE_STATE_COUNT; k++) {
            row[k] = -h * row[k];
        }
        row[v] += TIRE_R(1.0);
        row[Y_VBX] -= row[Y_DX] * a[Y_DX][Y_VBX];
        row[Y_VBZ] -= row[Y_DZ] * a[Y_DZ][Y_VBZ];
        row[Y_VAZ] -= row[Y_DZ] * a[Y_DZ][Y_VAZ];
        row[Y_WB] -= row[Y_DTH] * a[Y_DTH][Y_WB];
        row[Y_WA] -= row[Y_DTH] * a[Y_DTH][Y_WA];
        row[Y_VBZ] -= row[Y_ZB] * a[Y_ZB][Y_VBZ];
        b[v] -= (((row[Y_DX] * b[Y_DX]) + (row[Y_DZ] * b[Y_DZ])) + (row[Y_DTH] * b[Y_DTH])) + (row[Y_ZB] * b[Y_ZB]);
    }
    const bool ok = tire_solve_dense((uint32_t)Y_VBX, a, b);
    if (ok) {
        b[Y_DX] -= a[Y_DX][Y_VBX] * b[Y_VBX];
        b[Y_DZ] -= (a[Y_DZ][Y_VBZ] * b[Y_VBZ]) + (a[Y_DZ][Y_VAZ] * b[Y_VAZ]);
        b[Y_DTH] -= (a[Y_DTH][Y_WB] * b[Y_WB]) + (a[Y_DTH][Y_WA] * b[Y_WA]);
        b[Y_ZB] -= a[Y_ZB][Y_VBZ] * b[Y_VBZ];
    }
    return ok;
#endif
}

static int8_t step_checked(tire_model_t *model, const tire_input_t *input, tire_output_t *output)
{
    uint32_t status = 0U;
    const drive_t d = check_inputs(model, input, &status);
    int8_t rc = TIRE_OK;
    if (model->started && !state_is_sane(model)) {
        status |= TIRE_STATUS_STATE_RESET; /* corrupted since the last tick */
        model->started = false;
    }
    if (!model->started) {
        rc = place_at_equilibrium(model, &d);
        model->started = true;
    }
    if (!d.rim_spin_free) {
        model->y[Y_WA] = d.omega_radps;
    }
    tire_real_t f[TIRE_STATE_COUNT];
    tire_real_t a[TIRE_STATE_COUNT][TIRE_STATE_COUNT];
    soil_eval_t se;
    if (rc == TIRE_OK) {
        rc = evaluate(model, model->y, &d, f, a, &se);
    }
    if (rc == TIRE_OK) {
        /* (I - h J) dy = h f, J in a */
        const bool solved = solve_step(a, model->config.tick_s, f);
        if (solved) {
            for (uint32_t i = 0U; i < TIRE_STATE_COUNT; i++) {
                model->y[i] += f[i];
            }
        }
        if (!solved || !state_is_sane(model)) {
            status |= TIRE_STATUS_STATE_RESET;
            rc = place_at_equilibrium(model, &d);
            if (rc == TIRE_OK) {
                rc = evaluate(model, model->y, &d, f, a, &se);
            }
        }
    }
    if (rc == TIRE_OK) {
        write_output(model, &se, status, output);
        /* The outputs derive from a sane state, but a custom link could still
         * return non-finite forces: never let them out. */
        if (!tire_isfinite(output->drawbar_pull_n + output->vertical_force_n + output->wheel_torque_nm +
                           output->motion_resistance_n + output->sinkage_m + output->slip)) {
            rc = TIRE_ERR_LINK;
        }
    }
    if (rc != TIRE_OK) {
        /* Defined output on failure: zero forces, state re-placed next tick. */
        output->drawbar_pull_n = TIRE_R(0.0);
        output->vertical_force_n = TIRE_R(0.0);
        output->wheel_torque_nm = TIRE_R(0.0);
        output->motion_resistance_n = TIRE_R(0.0);
        output->rolling_resistance_torque_nm = TIRE_R(0.0);
        output->sinkage_m = TIRE_R(0.0);
        output->slip = TIRE_R(0.0);
        output->status = status | TIRE_STATUS_STATE_RESET;
        model->started = false;
    }
    return rc;
}

int8_t tire_step(tire_model_t *model, const tire_input_t *input, tire_output_t *output)
{
    int8_t rc = TIRE_ERR_ARGUMENT;
    if (model_is_ready(model) && (input != NULL) && (output != NULL)) {
        rc = step_checked(model, input, output);
    }
    return rc;
}
