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
 * Use: tire_terrain_q_setup() once per wheel and soil (it validates the
 * soil's ranges and precomputes every per-soil constant, tan phi included),
 * then tire_terrain_q_forces() per evaluation (constant time: 8 + 8 nodes).
 */
#ifndef TIRE_TERRAIN_Q_H
#define TIRE_TERRAIN_Q_H

#include "tire.h"
#include "tire_fixed.h"

/* A wheel's geometry in fixed point. */
typedef struct {
    int32_t radius_q27; /* R, m, [0.05, 5) */
    int32_t width_q27;  /* b, m, [0.01, 5) */
} tire_wheel_q_t;

/* A soil in fixed point: the fields of tire_soil_t, with tan phi in place of
 * phi. Ranges (checked by tire_terrain_q_setup) in brackets. */
typedef struct {
    int32_t exponent_n_q30;    /* n, (0, 2) */
    int32_t k_c;               /* N/m^(n+1), integer */
    int32_t k_phi;             /* N/m^(n+2), integer */
    int32_t cohesion_q8;       /* c, Pa, [0, 1e6] */
    int32_t tan_phi_q30;       /* tan phi, [0, tan 60 deg] */
    int32_t shear_modulus_q30; /* K, m, [1e-4, 1] */
    int32_t c1_q30;            /* theta_m = (c1 + c2 s) theta_1, c1 in [0, 1] */
    int32_t c2_q30;            /* [-1, 1] */
    int32_t rebound_q30;       /* lambda, [0, 1] */
    int32_t damping_q8;        /* normal damping of the ring, N s/m, [0, 1e6] (the model's, not read here) */
} tire_soil_q_t;

/* The preset soils of tire_soil_preset() in fixed point (each field the
 * preset's value rounded to its format), or NULL for an unknown id. */
const tire_soil_q_t *tire_soil_q_preset(tire_soil_id_t id);

/* Per-wheel-and-soil constants of the quadrature (tire_terrain_q_setup). */
typedef struct {
    int32_t radius_q27;
    tire_q_gain_t inv_radius;  /* sinkage (Q27) to h / R (Q30) */
    uint32_t exponent_n_q30;
    uint32_t tan_phi_q31;
    uint32_t cohesion_rel_q28; /* c / (k R^n), at most 4 */
    int32_t c1_q30;
    int32_t c2_q30;
    uint32_t rebound_q30;
    tire_q_gain_t shear_rate;  /* |j| / R (Q28) to |j| log2(e) / K (Q24) */
    tire_q_gain_t force;       /* force sums (Q27) to N (Q15): R b k R^n */
    tire_q_gain_t moment;      /* moment sum (Q27) to N m (Q15): R^2 b k R^n */
    tire_q_gain_t dforce;      /* slip-partial sums (Q27) to N (Q11): R b k R^n R / K */
    tire_q_gain_t dmoment;     /* R^2 b k R^n R / K, to N m (Q11) */
} tire_terrain_q_t;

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
int8_t tire_terrain_q_setup(const tire_wheel_q_t *wheel, const tire_soil_q_t *soil, tire_terrain_q_t *terrain);

/* Forces for sinkage h (Q27, m) and slip s (Q30, clamped into [-1, 1]);
 * zero for h <= 0 (lift-off), h clamped to R. The arguments are trusted
 * (no NULL check): terrain must come from tire_terrain_q_setup(). */
void tire_terrain_q_forces(const tire_terrain_q_t *terrain, int32_t sinkage_q27, int32_t slip_q30,
                           tire_terrain_q_forces_t *forces);

#endif /* TIRE_TERRAIN_Q_H */
