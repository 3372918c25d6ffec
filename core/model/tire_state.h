/* SPDX-License-Identifier: MIT */
/*
 * tire_state.h - the integrator's state layout and what the tick
 * (tire_model.c) and the placement at equilibrium (tire_equilibrium.c) share
 * of it (docs/design.md "Integrator"). Internal to the core.
 */
#ifndef TIRE_STATE_H
#define TIRE_STATE_H

#include "tire.h"
#include "math/tire_math.h"

#define GRAVITY_VALUE 9.80665 /* standard gravity, m/s^2: the integer tick converts this number */
#define GRAVITY_MPS2 TIRE_R(GRAVITY_VALUE)
/* The inflation pressure held until the first valid one (docs/design.md "Link"). */
#define PRESSURE_NOMINAL_VALUE 110.0
#define TIRE_PRESSURE_NOMINAL_KPA TIRE_R(PRESSURE_NOMINAL_VALUE)

/* Integrator state layout. */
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

/* Regime bits: the structure of the Jacobian changes with them, so a change
 * refreshes the step matrix at once. */
#define REGIME_CONTACT 1U     /* ring below the surface */
#define REGIME_SATURATED 2U   /* slip clamped to +-1 */
#define REGIME_SLOW 4U        /* ring circumference speed below the slip regularisation */
#define REGIME_RIM_FREE 8U    /* rim spin integrated from the drive torque */

/* The step's weight theta in 2^-TIRE_STEP_THETA_SHIFT (tire.h), for both
 * ticks: a configured weight lies within 1/2 .. 1; a model keeps it for a
 * tick up to TIRE_STEP_THETA_TICK_MAX_US and 1 beyond; the vertical rows use
 * it while the ring is in the soil (the last refresh's regime) and 1 off it,
 * where contact and lift-off alternating at the tick would otherwise settle
 * into a two-tick cycle. */
#define STEP_THETA_ONE (1UL << TIRE_STEP_THETA_SHIFT)

static inline bool tire_step_theta_is_valid(uint8_t num)
{
    return (num >= TIRE_STEP_THETA_MIN_NUM) && (num <= STEP_THETA_ONE);
}

static inline uint8_t tire_step_theta_for_tick(uint8_t num, uint32_t tick_us)
{
    return (tick_us <= TIRE_STEP_THETA_TICK_MAX_US) ? num : (uint8_t)STEP_THETA_ONE;
}

static inline uint32_t tire_step_theta_now(uint8_t num, uint8_t regime)
{
    return ((regime & REGIME_CONTACT) != 0U) ? (uint32_t)num : STEP_THETA_ONE;
}

/* Prescribed rim motion and loads for one tick, after input checks. */
typedef struct {
    tire_real_t v_mps;
    tire_real_t omega_radps;
    tire_real_t load_n;
    tire_real_t pressure_kpa;
    tire_real_t torque_nm;
    bool rim_spin_free; /* fallback: omega invalid, integrate the rim from the torque */
} tire_drive_t;

/* Regularised slip of the ring (docs/design.md "Conventions and units") and its partials. */
static inline tire_real_t tire_ring_slip(tire_real_t v, tire_real_t omega, tire_real_t radius, tire_real_t *ds_dv,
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
static inline void tire_link_state_of(const tire_real_t y[TIRE_STATE_COUNT], const tire_drive_t *d,
                                      tire_link_state_t *ls)
{
    ls->q[0] = y[Y_DX];
    ls->q[1] = y[Y_DZ];
    ls->q[2] = y[Y_DTH];
    ls->u[0] = y[Y_VBX] - d->v_mps;
    ls->u[1] = y[Y_VBZ] - y[Y_VAZ];
    ls->u[2] = y[Y_WB] - y[Y_WA];
    ls->pressure_kpa = d->pressure_kpa;
}

#endif /* TIRE_STATE_H */
