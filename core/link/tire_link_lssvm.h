/* SPDX-License-Identifier: MIT */
/*
 * tire_link_lssvm.h - what the LSSVM map's two links share (tire_lssvm.c on
 * the float map, tire_lssvm_q.c on the integer one): the order of the map's
 * inputs in a link state and the slopes the link reports. Header-only, so
 * that neither map file calls the other. Internal to the core.
 */
#ifndef TIRE_LINK_LSSVM_H
#define TIRE_LINK_LSSVM_H

#include "tire_lssvm.h"
#include "math/tire_math.h"

/* The Jacobian entries of the step's matrix: output o's slope in its own
 * deflection (input o) and in its own rate (input 3 + o), in this order. */
#define DIAG_COUNT 6U

/* Map input i of the link state: q, then u, then the pressure. */
static inline tire_real_t tire_link_lssvm_input_at(const tire_link_state_t *s, uint32_t i)
{
    tire_real_t x = s->pressure_kpa;
    if (i < 3U) {
        x = s->q[i];
    } else if (i < 6U) {
        x = s->u[i - 3U];
    } else {
        /* pressure */
    }
    return x;
}

static inline void tire_link_lssvm_input(const tire_link_state_t *s, tire_real_t x[TIRE_LSSVM_IN])
{
    for (uint32_t i = 0U; i < TIRE_LSSVM_IN; i++) {
        x[i] = tire_link_lssvm_input_at(s, i);
    }
}

/* The Jacobian the link reports for the integrator's step matrix: each
 * output's slope in its own deflection and rate, no less than half of the
 * Table 1 stiffness and damping, the cross terms left out. Away from its data
 * an RBF map's slopes vanish or turn negative (a negative damping on the dx
 * rate at 0.05 ms in a 20 ms load ramp), and a step matrix with
 * them let the 1 ms step diverge where the 0.05 ms one did not; with the
 * floor at 0.3 of Table 1 it still diverged, at 0.5 and 0.8 it did not
 * (tools/scenarios/load_ramps.csv, load_osc_15hz.csv). The cross terms of the
 * map are small (the sidewall model has none but through the contact growth;
 * with the linear term's cross slopes in the step matrix the transient errors
 * hardly moved, tools/scripts/transient.sh), and leaving them out costs
 * 6 sums instead of 21 per support vector. */
#ifndef TIRE_LSSVM_SLOPE_FLOOR /* a build may set it: the accuracy-cost front (docs/design.md "Accuracy at the bus") */
#define TIRE_LSSVM_SLOPE_FLOOR 0.5
#endif
#define W_FLOOR TIRE_R(TIRE_LSSVM_SLOPE_FLOOR)

static inline void tire_link_lssvm_slopes(const tire_lssvm_t *model, tire_real_t stiffness, tire_real_t damping, uint32_t o,
                        tire_link_result_t *r)
{
    for (uint32_t i = 0U; i < 3U; i++) {
        r->d_dq[o][i] = TIRE_R(0.0);
        r->d_du[o][i] = TIRE_R(0.0);
    }
    r->d_dq[o][o] = tire_fmax(stiffness, W_FLOOR * model->fallback[o][0]);
    r->d_du[o][o] = tire_fmax(damping, W_FLOOR * model->fallback[o][1]);
}


#endif /* TIRE_LINK_LSSVM_H */
