/* SPDX-License-Identifier: MIT */
#include "sidewall.h"

#include <math.h>
#include <stddef.h>

/* rho = (p + p_c) / (p_nom + p_c), p_c = 85 kPa carcass equivalent: the vertical
 * stiffness of a membrane tyre grows with p + p_c (docs/training.md). */
#define P_CARCASS_KPA 85.0

void sidewall_tyre_of(const tire_link_linear_t *link, double nominal_kpa, double radius_m, sidewall_tyre_t *tyre)
{
    tyre->link = *link;
    tyre->nominal_kpa = nominal_kpa;
    tyre->length_scale = radius_m / TIRE_TABLE1_RADIUS_M; /* the lengths below are Table 1's */
}

void sidewall_tyre_table1(sidewall_tyre_t *tyre)
{
    sidewall_tyre_of(&tire_link_table1, 110.0, TIRE_TABLE1_RADIUS_M, tyre); /* the paper's link at 110 kPa */
}

typedef struct {
    double f[3];
    double d_dq[3][3];
    double d_du[3][3];
} sidewall_eval_t;

/* a * tanh(x / a) and its slope sech^2(x / a). */
static double sat(double x, double a, double *slope)
{
    const double t = tanh(x / a);
    *slope = 1.0 - (t * t);
    return a * t;
}

static void evaluate(const sidewall_tyre_t *tyre, const double q[3], const double u[3], double p_kpa, sidewall_eval_t *e)
{
    const tire_link_linear_t *t1 = &tyre->link;
    const double l = tyre->length_scale;
    const double kx = (double)t1->stiffness[0], kz = (double)t1->stiffness[1], kt = (double)t1->stiffness[2];
    const double cx = (double)t1->damping[0], cz = (double)t1->damping[1], ct = (double)t1->damping[2];
    const double rho = (p_kpa + P_CARCASS_KPA) / (tyre->nominal_kpa + P_CARCASS_KPA);
    const double srho = sqrt(rho);
    const double irho = 1.0 / srho;
    const double dz = q[1];
    const double e_contact = 1.0 + ((10.0 / l) * fmax(dz, 0.0));   /* contact grows with deflection */
    const double de_ddz = (dz > 0.0) ? (10.0 / l) : 0.0;
    double sx, st, svx, svz, svt;
    const double tx = sat(q[0], 0.03 * l, &sx);
    const double tt = sat(q[2], 0.08, &st);
    const double vx = sat(u[0], 0.05, &svx);
    const double vz = sat(u[1], 0.05, &svz);
    const double vt = sat(u[2], 0.15, &svt);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            e->d_dq[i][j] = 0.0;
            e->d_du[i][j] = 0.0;
        }
    }
    e->f[0] = (kx * srho * e_contact * tx) + (cx * irho * vx);
    e->f[1] = (kz * rho * (dz + ((12.5 / l) * dz * fabs(dz)))) + (cz * irho * vz);
    e->f[2] = (kt * srho * e_contact * tt) + (ct * irho * vt);
    e->d_dq[0][0] = kx * srho * e_contact * sx;
    e->d_dq[0][1] = kx * srho * de_ddz * tx;
    e->d_dq[1][1] = kz * rho * (1.0 + ((25.0 / l) * fabs(dz)));
    e->d_dq[2][1] = kt * srho * de_ddz * tt;
    e->d_dq[2][2] = kt * srho * e_contact * st;
    e->d_du[0][0] = cx * irho * svx;
    e->d_du[1][1] = cz * irho * svz;
    e->d_du[2][2] = ct * irho * svt;
}

void sidewall_forces(const sidewall_tyre_t *tyre, const double x[7], double f[3])
{
    sidewall_eval_t e;
    evaluate(tyre, &x[0], &x[3], x[6], &e);
    f[0] = e.f[0];
    f[1] = e.f[1];
    f[2] = e.f[2];
}

static int8_t sidewall_link_eval(const void *context, const tire_link_state_t *state, bool with_jacobian,
                                 tire_link_result_t *result)
{
    const sidewall_tyre_t *tyre = (const sidewall_tyre_t *)context;
    (void)with_jacobian; /* computed anyway: the data generator is not timed */
    const double q[3] = {(double)state->q[0], (double)state->q[1], (double)state->q[2]};
    const double u[3] = {(double)state->u[0], (double)state->u[1], (double)state->u[2]};
    sidewall_eval_t e;
    evaluate(tyre, q, u, (double)state->pressure_kpa, &e);
    for (int i = 0; i < 3; i++) {
        result->force[i] = (tire_real_t)e.f[i];
        for (int j = 0; j < 3; j++) {
            result->d_dq[i][j] = (tire_real_t)e.d_dq[i][j];
            result->d_du[i][j] = (tire_real_t)e.d_du[i][j];
        }
    }
    result->status = 0U;
    return TIRE_OK;
}

tire_link_t sidewall_link(const sidewall_tyre_t *tyre)
{
    const tire_link_t link = {sidewall_link_eval, tyre};
    return link;
}
