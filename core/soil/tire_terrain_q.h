/* SPDX-License-Identifier: MIT */
/*
 * tire_terrain_q.h - the soil forces on a rigid ring in integer fixed point:
 * the same Wong-Reece normal stress, Janosi-Hanamoto shear and quadrature as
 * tire_terrain.h (the same nodes, the u^2 substitution, rear nodes reusing
 * the front stresses), on int32 values in the Q formats of tire_fixed.h
 * (docs/fixed-point.md). No floating-point operation anywhere.
 *
 * Stresses are carried in units of the soil's reference stress k R^n
 * (k = k_c / b + k_phi), where sigma / (k R^n) = (cos theta - cos theta_1)^n
 * is in [0, 1] for every soil, refined per evaluation by a power of two that
 * brings the arc's largest stress near the unit; the magnitude comes back
 * once, in the gains that turn the sums into newtons.
 *
 * Use: tire_terrain_setup_q() once per wheel and soil (it validates the
 * soil's ranges and precomputes every per-soil constant, tan phi included),
 * then tire_terrain_forces_q() per evaluation (constant time: 8 + 8 nodes).
 */
#ifndef TIRE_TERRAIN_Q_H
#define TIRE_TERRAIN_Q_H

#include "tire.h"
#include "tire_q.h"
#include "math/tire_math_q.h"

/* The wheel (tire_wheel_q_t), the soil (tire_soil_q_t), its presets and the
 * quadrature's constants (tire_terrain_q_t) are declared in tire_q.h. */

/* Integrated soil forces on the ring (tire_terrain_forces_t in fixed point). */
typedef struct {
    int32_t fx_q15;            /* F_gx, N */
    int32_t fz_q15;            /* F_gz, N (static part) */
    int32_t moment_q15;        /* M_g, N m */
    int32_t resistance_q15;    /* R_c, N */
    int32_t dfx_dslip_q11;     /* partials at fixed theta_m, per unit slip */
    int32_t dfz_dslip_q11;
    int32_t dmoment_dslip_q11;
    bool saturated;            /* an output was clamped to its Q range */
} tire_terrain_q_forces_t;

/* Validates the wheel and soil ranges above (and k = k_c / b + k_phi > 0,
 * c / (k R^n) <= 4) and fills terrain: TIRE_OK, TIRE_ERR_ARGUMENT for a NULL
 * pointer, TIRE_ERR_CONFIG out of range (terrain is then left unchanged).
 * Not constant time: 64-bit divisions (a library routine on ARMv6-M). */
int8_t tire_terrain_setup_q(const tire_wheel_q_t *wheel, const tire_soil_q_t *soil, tire_terrain_q_t *terrain);

/* Forces for sinkage h (Q27, m) and slip s (Q30, clamped into [-1, 1]);
 * zero for h <= 0 (lift-off), h clamped to R; the slip partials only with
 * partials (zero otherwise: the step needs them on a refresh). The arguments are trusted
 * (no NULL check): terrain must come from tire_terrain_setup_q(). */
void tire_terrain_forces_q(const tire_terrain_q_t *terrain, int32_t sinkage_q27, int32_t slip_q30, bool partials,
                           tire_terrain_q_forces_t *forces);

#endif /* TIRE_TERRAIN_Q_H */
