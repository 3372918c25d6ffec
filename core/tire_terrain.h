/*
 * tire_terrain.h - soil forces on a rigid ring (DESIGN.md section 2).
 *
 * Bekker pressure-sinkage, Wong-Reece normal stress distribution and
 * Janosi-Hanamoto shear, integrated over the contact arc [theta_2, theta_1].
 * Internal to the core; tests use the per-angle stress for a reference sum.
 */
#ifndef TIRE_TERRAIN_H
#define TIRE_TERRAIN_H

#include "tire.h"

/* Contact geometry and soil constants for one sinkage and slip. */
typedef struct {
    tire_real_t radius_m;
    tire_real_t width_m;
    tire_real_t theta1_rad;   /* entry angle */
    tire_real_t theta2_rad;   /* exit angle, <= 0 */
    tire_real_t thetam_rad;   /* angle of maximum normal stress */
    tire_real_t cos_theta1;
    tire_real_t sin_theta1;
    tire_real_t stress_scale; /* (k_c / b + k_phi) R^n, Pa */
    tire_real_t exponent_n;
    tire_real_t cohesion_pa;
    tire_real_t tan_phi;
    tire_real_t inv_shear_modulus; /* 1 / K, 1/m */
    tire_real_t slip;
} tire_contact_t;

/* Soil stresses at one angle of the contact arc. */
typedef struct {
    tire_real_t sigma_pa;      /* normal */
    tire_real_t tau_pa;        /* shear */
    tire_real_t dtau_dslip_pa; /* d tau / d s at fixed theta_m */
} tire_stress_t;

/* Integrated soil forces on the ring and their slip sensitivity. */
typedef struct {
    tire_real_t fx_n;         /* F_gx, drawbar pull */
    tire_real_t fz_n;         /* F_gz, vertical (static part, no damping) */
    tire_real_t moment_nm;    /* M_g */
    tire_real_t resistance_n; /* R_c, motion resistance */
    tire_real_t dfx_dslip_n;  /* partials at fixed theta_m, for the integrator's Jacobian */
    tire_real_t dfz_dslip_n;
    tire_real_t dmoment_dslip_nm;
} tire_terrain_forces_t;

/* Sets up the contact for sinkage h in (0, R] and slip s in [-1, 1]. */
void tire_contact_setup(const tire_wheel_t *wheel, const tire_soil_t *soil, tire_real_t sinkage_m,
                        tire_real_t slip, tire_contact_t *contact);

/* Stresses at angle theta in [theta_2, theta_1]. */
void tire_contact_stress(const tire_contact_t *contact, tire_real_t theta_rad, tire_stress_t *stress);

/* Forces for sinkage h and slip s; zero for h <= 0 (lift-off). */
void tire_terrain_forces(const tire_wheel_t *wheel, const tire_soil_t *soil, tire_real_t sinkage_m,
                         tire_real_t slip, tire_terrain_forces_t *forces);

#endif /* TIRE_TERRAIN_H */
