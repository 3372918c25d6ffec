/* SPDX-License-Identifier: MIT */
/*
 * tire_link_q.c - the spring-damper links of the integer tick (tire_q.h):
 * the linear Table 1 link and the LSSVM map's integer evaluation.
 */
#include "tire_q.h"

#include <stddef.h>

#include "math/tire_math_q.h"

/* Paper Table 1, as tire_link_table1 (whole numbers there). */
const tire_link_linear_q_t tire_link_table1_q = {
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    {(int32_t)TIRE_Q_CONST(TIRE_TABLE1_STIFFNESS_X_N_PER_M, 0), (int32_t)TIRE_Q_CONST(TIRE_TABLE1_STIFFNESS_Z_N_PER_M, 0),
     /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
     (int32_t)TIRE_Q_CONST(TIRE_TABLE1_STIFFNESS_THETA_NM_PER_RAD, 0)},
    /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
    {(int32_t)TIRE_Q_CONST(TIRE_TABLE1_DAMPING_X_NS_PER_M, 0), (int32_t)TIRE_Q_CONST(TIRE_TABLE1_DAMPING_Z_NS_PER_M, 0),
     /* cppcheck-suppress misra-c2012-10.8 ; deviation D8: a named constant in its Q format, folded by the compiler */
     (int32_t)TIRE_Q_CONST(TIRE_TABLE1_DAMPING_THETA_NMS_PER_RAD, 0)},
};

static int8_t q_link_linear_eval(const void *context, const tire_link_state_q_t *state, bool with_jacobian,
                                 tire_link_result_q_t *result)
{
    /* cppcheck-suppress misra-c2012-11.5 ; deviation D3: context is the struct tire_link_linear_q() stored */
    const tire_link_linear_q_t *lin = (const tire_link_linear_q_t *)context;
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((lin != NULL) && (state != NULL) && (result != NULL)) {
        static const uint8_t q_frac[3] = {27U, 27U, 29U}; /* dx, dz, dtheta; the rates are Q23 */
        const int32_t q[3] = {state->dx_q27, state->dz_q27, state->dtheta_q29};
        bool sat = false;
        for (uint32_t i = 0U; i < 3U; i++) {
            /* k q + c u in the deflection's format, exact in 64 bits (< 2^58), one rounding */
            const int64_t spring = (int64_t)lin->stiffness[i] * (int64_t)q[i];
            int64_t damper = (int64_t)lin->damping[i] * (int64_t)state->u_q23[i];
            damper *= (i < 2U) ? 16 : 64;
            const int64_t sum = spring + damper;
            result->force_q11[i] = tire_shift64_q(sum, (uint32_t)q_frac[i] - 11U, &sat);
            if (with_jacobian) {
                result->stiffness_q8[i] = tire_shift64_q((int64_t)lin->stiffness[i] * 256, 0U, &sat);
                result->damping_q8[i] = tire_shift64_q((int64_t)lin->damping[i] * 256, 0U, &sat);
            }
        }
        result->status = 0U;
        if (sat) {
            result->status = TIRE_STATUS_SATURATED;
        }
        rc = TIRE_OK;
    }
    return rc;
}

tire_link_q_t tire_link_linear_q(const tire_link_linear_q_t *coefficients)
{
    tire_link_q_t link;
    link.eval = q_link_linear_eval;
    link.context = coefficients;
    return link;
}

/* The floor of the step matrix's slopes: half the fallback link's, as the
 * float LSSVM link (tire_lssvm.c, W_FLOOR, where the measurements are). */
static int32_t slope_q8(int32_t jac_q11, int32_t floor_q11)
{
    const uint32_t floor_half = tire_abs_q(floor_q11) >> 1U;
    const uint32_t s = (jac_q11 > (int32_t)floor_half) ? (uint32_t)jac_q11 : floor_half;
    const uint32_t q8 = s >> 3U; /* Q11 to Q8 */
    return (int32_t)q8;
}

static int8_t q_link_lssvm_eval(const void *context, const tire_link_state_q_t *state, bool with_jacobian,
                                tire_link_result_q_t *result)
{
    /* cppcheck-suppress misra-c2012-11.5 ; deviation D3: context is the model tire_link_lssvm_q() stored */
    const tire_lssvm_t *model = (const tire_lssvm_t *)context;
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((model != NULL) && (state != NULL) && (result != NULL)) {
        /* the map's input formats (tire_lssvm.h): positions Q24, rates Q20,
         * pressure Q8; right shifts of int32 words, which cannot saturate
         * (tire_shift32_q, the bits of tire_shift64_q, cheaper each on the
         * M0) */
        const int32_t x_q[TIRE_LSSVM_IN] = {
            tire_shift32_q(state->dx_q27, 3U),    tire_shift32_q(state->dz_q27, 3U),
            tire_shift32_q(state->dtheta_q29, 5U), tire_shift32_q(state->u_q23[0], 3U),
            tire_shift32_q(state->u_q23[1], 3U),  tire_shift32_q(state->u_q23[2], 3U),
            state->pressure_q8};
        int32_t diag_q[TIRE_LSSVM_OUT][2];
        uint32_t status = 0U;
        int32_t y_q15[TIRE_LSSVM_OUT];
        if (with_jacobian) {
            rc = tire_lssvm_eval_diag_q(model, x_q, y_q15, diag_q, &status);
        } else {
            rc = tire_lssvm_eval_q(model, x_q, y_q15, NULL, &status);
        }
        for (uint32_t o = 0U; (o < TIRE_LSSVM_OUT) && (rc == TIRE_OK); o++) {
            result->force_q11[o] = tire_shift32_q(y_q15[o], 4U);
        }
        if ((rc == TIRE_OK) && with_jacobian) {
            for (uint32_t o = 0U; o < TIRE_LSSVM_OUT; o++) {
                result->stiffness_q8[o] = slope_q8(diag_q[o][0], model->fallback_jac_q[o][0]);
                result->damping_q8[o] = slope_q8(diag_q[o][1], model->fallback_jac_q[o][1]);
            }
        }
        result->status = status;
    }
    return rc;
}

tire_link_q_t tire_link_lssvm_q(const tire_lssvm_t *model)
{
    tire_link_q_t link;
    link.eval = q_link_lssvm_eval;
    link.context = model;
    return link;
}
