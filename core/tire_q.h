/* SPDX-License-Identifier: MIT */
/*
 * tire_q.h - the integer-only tick: the rigid-ring model of tire.h in fixed
 * point, for controllers without a floating-point unit (Cortex-M0/M0+/M3).
 *
 * An API beside the float one rather than a build option (docs/fixed-point.md
 * "The integer tick"): an FPU-less image links only these functions and no
 * floating-point routine, while a host or an M4F build can run both side by
 * side, which is how the tests hold the integer tick against the double one.
 * Same physics, modes, status bits (TIRE_STATUS_*), return codes (TIRE_OK,
 * TIRE_ERR_*), fallback and reset as tire_step(); the rigid contact only.
 *
 * Every value is an int32 in a Q format named in its field (Qf: the integer
 * times 2^-f; docs/fixed-point.md "Q formats"). Nothing wraps: a value that
 * would leave its format saturates and sets TIRE_STATUS_SATURATED in the
 * tick's status. The bits are the same on every C99 target.
 *
 * Threads, reentrancy and interrupts, as tire.h states for the float API:
 * no global mutable state; every function is reentrant on distinct
 * instances; one tire_model_q_t must not be used from two contexts at once
 * without the caller's lock. May run in an ISR (O(1), no loop over data of
 * unbounded size): tire_config_default_q, tire_soil_q_preset,
 * tire_link_linear_q, tire_link_lssvm_q, tire_input_from_slip_q and
 * tire_set_link_q (on a model no other context uses meanwhile). Should not:
 * tire_init_q and tire_set_soil_q (the setup's divisions) belong at
 * start-up or in the stepping task; tire_step_q is bounded but costly,
 * more so with the LSSVM map (costs: docs/benchmarks.md): run it from a
 * timer-driven task or a low-priority ISR whose budget covers it. Shared
 * between instances, read-only: tire_wheel_table1_q, tire_link_table1_q,
 * the soil presets and every link's context (a tire_lssvm_t, coefficients).
 */
#ifndef TIRE_Q_H
#define TIRE_Q_H

#include <stdbool.h>
#include <stdint.h>

#include "tire.h"
#include "tire_lssvm.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A positive constant factor for one product: x * value = umulhi(x, mant)
 * shifted left by shift (right when negative). mant in [2^31, 2^32) carries
 * 32 significant bits; the shift folds the factor's magnitude and the Q
 * formats of the factor's input and output. Zero is mant = 0. Internal:
 * written and read by the core only. */
typedef struct {
    uint32_t mant;
    int32_t shift;
} tire_gain_q_t;

/* ---------------------------------------------------------- the wheel --- */

/* A wheel in fixed point (tire_wheel_t): geometry, then inertia. Ranges
 * (checked by tire_init_q) in brackets. */
typedef struct {
    int32_t radius_q27;       /* R, m, [0.05, 2.5]: omega R within the Q8.23 speeds */
    int32_t width_q27;        /* b, m, [0.01, 5) */
    int32_t rim_mass_q15;     /* m_A, kg, [0.1, 3 000]: the weight within Q16.15 N */
    int32_t rim_inertia_q15;  /* I_A, kg m^2, [0.01, 10 000] */
    int32_t ring_mass_q15;    /* m_B, kg, [0.1, 3 000] */
    int32_t ring_inertia_q15; /* I_B, kg m^2, [0.01, 10 000] */
} tire_wheel_q_t;

/* The wheel of paper Table 1 (tire_config_default's), each field rounded to
 * its format. */
extern const tire_wheel_q_t tire_wheel_table1_q;

/* ----------------------------------------------------------- the soil --- */

/* A soil in fixed point: the fields of tire_soil_t, with tan phi in place of
 * phi. Ranges (checked by tire_terrain_setup_q) in brackets. */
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
    int32_t damping_q8;        /* normal damping of the ring on the soil, N s/m, [0, 1e6] */
} tire_soil_q_t;

/* The preset soils of tire_soil_preset() in fixed point (each field the
 * preset's value rounded to its format), or NULL for an id not below
 * TIRE_SOIL_COUNT. Static data. O(1); stack at most 16 B. */
const tire_soil_q_t *tire_soil_q_preset(tire_soil_id_t id);

/* Per-wheel-and-soil constants of the soil quadrature. Internal: written by
 * tire_terrain_setup_q, read by the core only. */
typedef struct {
    int32_t radius_q27;
    tire_gain_q_t inv_radius;  /* sinkage (Q27) to h / R (Q30) */
    uint32_t exponent_n_q30;
    uint32_t tan_phi_q31;
    uint32_t cohesion_rel_q28; /* c / (k R^n), at most 4 */
    int32_t c1_q30;
    int32_t c2_q30;
    uint32_t rebound_q30;
    tire_gain_q_t shear_rate;  /* |j| / R (Q28) to |j| log2(e) / K (Q24) */
    tire_gain_q_t force;       /* force sums (Q27) to N (Q15): R b k R^n */
    tire_gain_q_t moment;      /* moment sum (Q27) to N m (Q15): R^2 b k R^n */
    tire_gain_q_t dforce;      /* slip-partial sums (Q27) to N (Q11): R b k R^n R / K */
    tire_gain_q_t dmoment;     /* R^2 b k R^n R / K, to N m (Q11) */
} tire_terrain_q_t;

/* ----------------------------------------------------------- the link --- */

/* Motion of the ring relative to the rim (tire_link_state_t). */
typedef struct {
    int32_t dx_q27;      /* m */
    int32_t dz_q27;      /* m */
    int32_t dtheta_q29;  /* rad */
    int32_t u_q23[3];    /* rates of dx, dz (m/s) and dtheta (rad/s) */
    int32_t pressure_q8; /* inflation pressure, kPa */
} tire_link_state_q_t;

/* Link forces on the rim and, for the step matrix, each force's slope in its
 * own deflection and rate (the cross terms are left out, as the float LSSVM
 * link does). */
typedef struct {
    int32_t force_q11[3];    /* F_Ax N, F_Az N, M_A N m: Q20.11, +-1 048 576 (a hard step drives the link far beyond the soil's forces) */
    int32_t stiffness_q8[3]; /* d force[i] / d q[i]: N/m, N/m, N m/rad, Q23.8 */
    int32_t damping_q8[3];   /* d force[i] / d u[i]: N s/m, N s/m, N m s/rad, Q23.8 */
    uint32_t status;         /* TIRE_STATUS_* bits the map raises */
} tire_link_result_q_t;

/* A spring-damper map in integers: returns TIRE_OK or a negative code; always
 * writes force_q11 and status, the slopes only with with_jacobian (positive:
 * they become the step matrix). */
typedef int8_t (*tire_link_eval_q_fn)(const void *context, const tire_link_state_q_t *state, bool with_jacobian,
                                      tire_link_result_q_t *result);
typedef struct {
    tire_link_eval_q_fn eval;
    const void *context; /* model data the map reads; never written */
} tire_link_q_t;

/* Coefficients of the linear link, whole units. */
typedef struct {
    int32_t stiffness[3]; /* k_x N/m, k_z N/m, k_theta N m/rad, [1, 8e6] (the slopes' Q23.8 saturates above) */
    int32_t damping[3];   /* c_x N s/m, c_z N s/m, c_theta N m s/rad, [0, 1e6] */
} tire_link_linear_q_t;

/* Table 1 of the paper (the float tire_link_table1, which is whole). */
extern const tire_link_linear_q_t tire_link_table1_q;

/* The linear link over caller-owned coefficients (kept: they must outlive
 * the model); NULL gives a link whose evaluation returns TIRE_ERR_ARGUMENT.
 * Cannot fail. O(1); stack at most 16 B. */
tire_link_q_t tire_link_linear_q(const tire_link_linear_q_t *coefficients);

/* The LSSVM map's integer evaluation (tire_lssvm_eval_q) as a link: the
 * state in the map's input formats, the slopes from its Jacobian's diagonal,
 * no less than half its fallback link's (tire_lssvm.h, W_FLOOR). The model
 * must pass tire_lssvm_check_q(); it is kept. Cannot fail. O(1);
 * stack at most 16 B. */
tire_link_q_t tire_link_lssvm_q(const tire_lssvm_t *model);

/* ---------------------------------------------------------- the model --- */

typedef struct {
    tire_wheel_q_t wheel;
    tire_soil_q_t soil;
    tire_link_q_t link;
    uint32_t tick_us;        /* fixed step, 10 .. 10 000 us */
    uint32_t refresh_us;     /* time between refreshes of the step matrix, rounded to whole ticks; 0: every tick */
    uint8_t stagger_index;   /* refresh of wheel index of count at tick index * period / count */
    uint8_t stagger_count;
    uint32_t input_hold_us;  /* first-order hold of stepped inputs over this time; 0: none; at most 255 ticks */
    uint8_t step_theta_num;  /* the step's vertical theta, as tire_config_t's */
} tire_config_q_t;

/* Inputs of one tick (tire_input_t). An input that is not valid is held at
 * its last valid value (TIRE_STATUS_INPUT_NONFINITE), as a non-finite float
 * input is. */
typedef struct {
    int32_t ground_speed_q23;  /* v, m/s */
    int32_t wheel_speed_q23;   /* omega of the rim, rad/s; read only when wheel_speed_valid */
    int32_t load_q15;          /* W, N */
    int32_t pressure_q8;       /* kPa, gauge */
    int32_t drive_torque_q15;  /* M on the rim, N m; read only when drive_torque_valid */
    bool wheel_speed_valid;
    bool drive_torque_valid;
} tire_input_q_t;

/* Outputs of one tick (tire_output_t). */
typedef struct {
    int32_t drawbar_pull_q15;               /* F_gx, N */
    int32_t vertical_force_q15;             /* F_gz, N */
    int32_t wheel_torque_q15;               /* M_g, N m */
    int32_t motion_resistance_q15;          /* R_c, N */
    int32_t rolling_resistance_torque_q15;  /* R R_c, N m */
    int32_t sinkage_q27;                    /* h, m */
    int32_t slip_q30;                       /* s, regularised */
    uint32_t status;                        /* TIRE_STATUS_* */
} tire_output_q_t;

/* The frozen step of the integer tick: the velocity block S of I - h Theta
 * W in Q10.21, factorised (the reciprocal pivots on the diagonal), and G =
 * h^2 Theta_v W_vq in Q10.21 (tire_model.c's refresh_step). Internal. */
typedef struct {
    int32_t lu_q21[TIRE_VELOCITY_COUNT][TIRE_VELOCITY_COUNT];
    int32_t g_q21[TIRE_VELOCITY_COUNT][TIRE_POSITION_COUNT];
    uint8_t perm[TIRE_VELOCITY_COUNT];
    uint16_t period;
    uint16_t countdown;
    uint8_t regime;
    uint8_t theta_num; /* theta in 2^-TIRE_STEP_THETA_SHIFT (tire.h) */
    bool valid;
} tire_step_matrix_q_t;

/* Model state: owned by the caller, written only by the integer tick's functions (the _q names).
 * Internal fields; the integrator state in the formats of docs/fixed-point.md
 * ("The integer tick"). */
typedef struct {
    tire_terrain_q_t terrain;
    tire_link_q_t link;
    tire_wheel_q_t wheel;
    int32_t soil_damping_q8;
    int32_t weight_q15[2];          /* m_A g, (m_A + m_B) g, N */
    int32_t gravity_impulse_q19;    /* g h, m/s */
    tire_gain_q_t h_per_mass[4];    /* h / m_B, h / I_B, h / m_A, h / I_A: N (Q11) to m/s or rad/s (Q19) */
    tire_gain_q_t h2_per_mass[4];   /* h^2 / (the same): N/m (Q8) to Q21 */
    tire_gain_q_t tick;             /* h: m/s (Q23) to m (Q27) */
    int32_t y[TIRE_STATE_COUNT];    /* Q27, Q27, Q29, Q27, then Q23 */
    tire_step_matrix_q_t step;
    int32_t held[TIRE_HOLD_INPUTS]; /* last valid v, omega, W, p, M */
    int32_t from[TIRE_HOLD_INPUTS]; /* where each ramp started */
    uint8_t elapsed[TIRE_HOLD_INPUTS];
    uint8_t hold_ticks;
    uint32_t hold_inv_q24;          /* 2^24 / hold_ticks */
    bool started;
    uint32_t magic;
} tire_model_q_t;

/* Table 1 wheel, LETE sand, the linear Table 1 link, 1 ms tick, the step
 * matrix every tick, one wheel, no input hold: tire_config_default() in
 * integers. Does nothing for NULL. O(1); stack at most 32 B. */
void tire_config_default_q(tire_config_q_t *config);

/* Validates config and resets the model. TIRE_OK; TIRE_ERR_ARGUMENT for a
 * NULL model or config; TIRE_ERR_CONFIG for a wheel, soil, link (eval
 * NULL), tick, refresh, stagger or hold out of range, and then the model is
 * marked uninitialised. Keeps config->link.context. Bounded but not
 * constant time (the setup's divisions; costs: docs/benchmarks.md);
 * stack at most 464 B. */
int8_t tire_init_q(tire_model_q_t *model, const tire_config_q_t *config);

/* Runtime soil switch: keeps the motion state. TIRE_OK; TIRE_ERR_ARGUMENT
 * for NULL or a model tire_init_q did not accept; TIRE_ERR_CONFIG for a soil
 * out of range (the model is then unchanged). Copies the soil, keeps no
 * pointer. Bounded but not constant time, as tire_init_q (the setup's
 * divisions); stack at most 464 B. */
int8_t tire_set_soil_q(tire_model_q_t *model, const tire_soil_q_t *soil);

/* Runtime link switch (tire_set_link): keeps the motion state; the step
 * matrix is rebuilt at the next tick. TIRE_OK; TIRE_ERR_ARGUMENT for NULL or
 * a model tire_init_q did not accept; TIRE_ERR_CONFIG for a link whose eval
 * is NULL (the model is then unchanged). Keeps link.context. O(1);
 * stack at most 16 B. */
int8_t tire_set_link_q(tire_model_q_t *model, tire_link_q_t link);
/* Rig-mode helper: the input for ground speed v and slip s (s < 1) at load
 * W and pressure p, wheel speed v / (R (1 - s)). TIRE_OK; TIRE_ERR_ARGUMENT
 * for NULL, an uninitialised model, a slip of 1 or more (or -1 or below)
 * or a negative speed; *input is not written on failure. Keeps no pointer.
 * O(1); stack at most 96 B. */
int8_t tire_input_from_slip_q(const tire_model_q_t *model, int32_t ground_speed_q23, int32_t slip_q30,
                              int32_t load_q15, int32_t pressure_q8, tire_input_q_t *input);

/* Advances one tick and writes the outputs (tire_step()). TIRE_OK;
 * TIRE_ERR_ARGUMENT for NULL or an uninitialised model; TIRE_ERR_LINK when
 * the link fails or the step matrix is singular, with zero outputs and
 * TIRE_STATUS_STATE_RESET (the state is re-placed at the next tick);
 * *output is not written for TIRE_ERR_ARGUMENT. Keeps no pointer of its
 * own. Constant time but for a refresh and a re-placement at equilibrium
 * (an Illinois search over the soil quadrature, then the link's
 * deflections; costs: docs/benchmarks.md "The integer tick");
 * stack at most 1552 B with either of the core's integer links (a link built
 * by hand adds what its evaluation needs beyond theirs). */
int8_t tire_step_q(tire_model_q_t *model, const tire_input_q_t *input, tire_output_q_t *output);

#ifdef __cplusplus
}
#endif

#endif /* TIRE_Q_H */
