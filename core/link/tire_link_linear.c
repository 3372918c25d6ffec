/* SPDX-License-Identifier: MIT */
/*
 * tire_link_linear.c - the linear spring-damper link, the paper's "dynamic
 * tire model" baseline: F = k q + c u per axis, pressure-independent.
 */
#include "tire.h"

#include <stddef.h>

/* Paper Table 1: k_x, k_z, k_theta and c_x, c_z, c_theta. */
const tire_link_linear_t tire_link_table1 = {
    {TIRE_R(TIRE_TABLE1_STIFFNESS_X_N_PER_M), TIRE_R(TIRE_TABLE1_STIFFNESS_Z_N_PER_M),
     TIRE_R(TIRE_TABLE1_STIFFNESS_THETA_NM_PER_RAD)},
    {TIRE_R(TIRE_TABLE1_DAMPING_X_NS_PER_M), TIRE_R(TIRE_TABLE1_DAMPING_Z_NS_PER_M),
     TIRE_R(TIRE_TABLE1_DAMPING_THETA_NMS_PER_RAD)},
};

static int8_t link_linear_eval(const void *context, const tire_link_state_t *state, bool with_jacobian,
                               tire_link_result_t *result)
{
    /* cppcheck-suppress misra-c2012-11.5 ; deviation D3: context is the struct tire_link_linear() stored */
    const tire_link_linear_t *lin = (const tire_link_linear_t *)context;
    int8_t rc = TIRE_ERR_ARGUMENT;
    if ((lin != NULL) && (state != NULL) && (result != NULL)) {
        for (uint32_t i = 0U; i < 3U; i++) {
            result->force[i] = (lin->stiffness[i] * state->q[i]) + (lin->damping[i] * state->u[i]);
            for (uint32_t j = 0U; with_jacobian && (j < 3U); j++) {
                result->d_dq[i][j] = (i == j) ? lin->stiffness[i] : TIRE_R(0.0);
                result->d_du[i][j] = (i == j) ? lin->damping[i] : TIRE_R(0.0);
            }
        }
        result->status = 0U;
        rc = TIRE_OK;
    }
    return rc;
}

tire_link_t tire_link_linear(const tire_link_linear_t *coefficients)
{
    tire_link_t link;
    link.eval = link_linear_eval;
    link.context = coefficients;
    return link;
}
