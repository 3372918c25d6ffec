/* SPDX-License-Identifier: MIT */
/*
 * tire_lssvm.h - the pretrained LSSVM spring-damper map (paper eq. 7-8):
 * evaluation in floating point and in integer fixed point, with the analytic
 * Jacobian the ring integrator needs, and as a tire_link_t.
 *
 *   y_o(x) = b_o + sum_j alpha_jo exp(-|u(x) - u_j|^2) + sum_i l_oi u_i(x),
 *   u_i(x) = gain_i d_i, or gain_i asinh(warp_i d_i) where warp_i > 0,
 *   d_i = clamp(x_i) - offset_i
 *
 * The warp (zero for none) is for heavy-tailed inputs, the link rates:
 * linear near the data's centre, logarithmic in the transients' tails, so
 * that one length scale resolves both (docs/training.md "Input warp").
 *
 * The linear term l (zero in a model without one) makes it a partially
 * linear LS-SVM (Espinoza, Suykens & De Moor, IEEE Trans. Automatic Control
 * 50, 2005): the kernels model only what a linear map of the inputs cannot,
 * which the spring-damper's mostly linear forces leave them (docs/training.md).
 *
 * Inputs are clamped to the training envelope box. Inside it, away from the
 * data, an RBF map decays to its bias and loses its stiffness, which lets the
 * ring model run away; so the map is blended into the paper's linear Table 1
 * link (k q + c u) by the distance to the nearest support vector, t = min_j
 * |u - u_j|^2: weight 1 for t <= far_t, smoothstep to 0 at 2 far_t. Beyond
 * the box the map is continued with the Table 1 stiffness and damping.
 * TIRE_STATUS_LINK_ENVELOPE: an input outside the box or a blend weight < 1.
 * u is the input in kernel units: z-score / (length_scale sqrt 2) per input,
 * so the kernel is exp(-sum_i (z_i - z_ji)^2 / (2 length_scale_i^2)) with one
 * length scale per input in z-score units (the paper's exp(-|z - z_j|^2 /
 * (2 sigma^2)) when they are equal): the map's work does not depend on them.
 * Inputs x = (dx m, dz m, dtheta rad, d(dx)/dt m/s, d(dz)/dt m/s,
 * d(dtheta)/dt rad/s, p kPa); outputs (F_Ax N, F_Az N, M_A N m) on the rim.
 * The tables come from tire-train (tools/train/, into gen/). Return codes,
 * costs and stack as tire.h states ("The return codes of the core"). Costs
 * grow linearly with sv_count (the committed model's: docs/benchmarks.md).
 * The stack does not depend on sv_count.
 *
 * Threads, reentrancy and interrupts: no global mutable state; every
 * function only reads its model and writes its caller's outputs, so all are
 * reentrant, and one tire_lssvm_t (tire_lssvm_default, a generated table)
 * may be read by any number of models and contexts at once: it is never
 * written. May run in an ISR: tire_link_lssvm and tire_link_lssvm_fixed (O(1)).
 * Should not: the evaluations and kernel sums loop over every support vector
 * (O(sv_count), the dearest part of a tick with an LSSVM link) and
 * tire_lssvm_check_q over every alpha; they run inside tire_step, from its
 * task, or once at start-up.
 */
#ifndef TIRE_LSSVM_H
#define TIRE_LSSVM_H

#include "tire.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TIRE_LSSVM_IN 7U
#define TIRE_LSSVM_OUT 3U

/* Q formats of the fixed-point API (value = integer * 2^-frac). */
#define TIRE_LSSVM_Q_POS_FRAC 24U  /* dx, dz (m), dtheta (rad): Q7.24, +-128 */
#define TIRE_LSSVM_Q_RATE_FRAC 20U /* rates (m/s, rad/s): Q11.20, +-2048 */
#define TIRE_LSSVM_Q_P_FRAC 8U     /* pressure (kPa): Q23.8 */
#define TIRE_LSSVM_Q_OUT_FRAC 15U  /* F_Ax, F_Az (N), M_A (N m): Q16.15, +-65536 */
#define TIRE_LSSVM_Q_JAC_FRAC 11U  /* Jacobian (N/m, N s/m, ...): Q20.11, +-1048576 */
/* Internally, inputs in kernel units and the prototypes (sv_q) are Q11.20. */

typedef struct {
    /* floating point (tire_real_t) */
    uint32_t sv_count;
    const tire_real_t *sv;    /* sv_count x 7, kernel units */
    const tire_real_t *alpha; /* sv_count x 3, output units */
    tire_real_t bias[TIRE_LSSVM_OUT];
    tire_real_t in_offset[TIRE_LSSVM_IN];
    tire_real_t in_gain[TIRE_LSSVM_IN];
    tire_real_t in_warp[TIRE_LSSVM_IN]; /* warp_i, per input unit; 0: no warp */
    tire_real_t env_lo[TIRE_LSSVM_IN]; /* training envelope, physical units */
    tire_real_t env_hi[TIRE_LSSVM_IN];
    tire_real_t fallback[TIRE_LSSVM_OUT][2]; /* k_o, c_o of the linear fallback link */
    tire_real_t far_t;                     /* distance^2 (kernel units) where the blend starts */
    tire_real_t lin[TIRE_LSSVM_OUT][TIRE_LSSVM_IN]; /* l_oi, output units per kernel unit of input i */
    /* fixed point */
    const int32_t *sv_q;       /* sv_count x 7, Q11.20 */
    const int32_t *alpha_q;    /* sv_count x 3, alpha_frac[o] fractional bits (may be < 0); |alpha_q| < 2^23 */
    int8_t alpha_frac[TIRE_LSSVM_OUT]; /* -16 .. 40 */
    int32_t bias_q[TIRE_LSSVM_OUT];          /* Q16.15 */
    int32_t in_offset_q[TIRE_LSSVM_IN];      /* input Q format */
    int32_t in_gain_q[TIRE_LSSVM_IN];        /* u_q = ((x_q - offset_q) gain_q) >> in_shift */
    uint8_t in_shift[TIRE_LSSVM_IN];   /* warped: u_q = (asinh_q gain_q) >> in_shift, asinh_q in Q20 */
    int32_t in_warp_q[TIRE_LSSVM_IN];  /* warp_i: s_q = ((x_q - offset_q) in_warp_q) >> in_warp_shift, Q11.20 */
    uint8_t in_warp_shift[TIRE_LSSVM_IN]; /* 0: no warp */
    int32_t env_lo_q[TIRE_LSSVM_IN];
    int32_t env_hi_q[TIRE_LSSVM_IN];
    int32_t jac_mul[TIRE_LSSVM_OUT][TIRE_LSSVM_IN]; /* J_q = ((S >> 20) jac_mul) >> jac_shift */
    uint8_t jac_shift[TIRE_LSSVM_OUT][TIRE_LSSVM_IN];
    int32_t fallback_mul[TIRE_LSSVM_OUT][2]; /* fallback in Q16.15: (x_q mul) >> shift */
    uint8_t fallback_shift[TIRE_LSSVM_OUT][2];
    int32_t fallback_jac_q[TIRE_LSSVM_OUT][2]; /* k_o, c_o in Q20.11 */
    uint64_t far_t_q;                        /* far_t in Q40 */
    int32_t lin_q[TIRE_LSSVM_OUT][TIRE_LSSVM_IN]; /* l_oi in 2^-lin_frac[o] units, |lin_q| < 2^23 */
    int8_t lin_frac[TIRE_LSSVM_OUT];              /* -4 .. 40: y_q += (sum_i u_q lin_q) >> (5 + lin_frac) */
    int32_t lin_jac_q[TIRE_LSSVM_OUT][TIRE_LSSVM_IN]; /* l_oi du_i/dx_i at the centre (gain_i, times warp_i if warped), Q20.11 */
    /* provenance */
    tire_real_t gamma;          /* geometric mean of the per-output penalties (tire-train's provenance comment lists them) */
    tire_real_t sigma;          /* geometric mean of length_scale (the one width of an isotropic model) */
    uint32_t train_rows;
    uint32_t cv_folds;          /* train_rows: leave-one-out */
    tire_real_t cv_mse;         /* on z-scored outputs */
    tire_real_t fixed_bound[TIRE_LSSVM_OUT]; /* stated |fixed - double| bound, output units */
    /* z-score units per input: K = exp(-sum_i (z_i - z_ji)^2 / (2 length_scale_i^2)),
     * already folded into in_gain and sv (provenance only) */
    tire_real_t length_scale[TIRE_LSSVM_IN];
} tire_lssvm_t;

/* The kernel sums of the float map, sum[o] += sum_j alpha_jo exp(-|u -
 * u_j|^2) for u in kernel units, j in order, each term added by a fused
 * multiply-add (tire_fma): the loop the map uses, which stops tracking the
 * nearest support vector once one is near, and the plain reference loop
 * beside it (the same result to the bit, tests/test_lssvm.c). Both return a
 * t_min: the reference min_j |u - u_j|^2; the map's loop the same, unless
 * some |u - u_j|^2 <= far_t, where it stops looking and returns a value <=
 * far_t. Internal, for the tests and
 * the benchmark: no argument checks, model, u and sum must be valid. Cost
 * O(sv_count), part of tire_lssvm_eval's; stack at most 80 B (either
 * loop). */
tire_real_t tire_lssvm_kernel_sum(const tire_lssvm_t *model, const tire_real_t u[TIRE_LSSVM_IN],
                                  tire_real_t sum[TIRE_LSSVM_OUT]);
tire_real_t tire_lssvm_kernel_sum_ref(const tire_lssvm_t *model, const tire_real_t u[TIRE_LSSVM_IN],
                                      tire_real_t sum[TIRE_LSSVM_OUT]);

/* The kernel sums of the integer map, sum[o] += sum_j K_j alpha_jo in
 * 2^-(alpha_frac[o] + 2) units for u in kernel units (Q11.20, as
 * tire_lssvm_eval_q forms it), with t_j = |u - u_j|^2 in Q24 from 32-bit
 * products and K_j = e^-t_j in Q20: the loop the map uses, written out, and
 * the plain reference loop beside it (the same sums and the same return to
 * the bit, tests/test_lssvm.c). Both return min_j t_j over the support
 * vectors whose every |u_i - u_ji| <= sqrt(21.5) (UINT32_MAX if none).
 * Internal, for the tests and the benchmark: no argument checks, model, u
 * and sum must be valid and the tables pass tire_lssvm_check_q. Cost
 * O(sv_count), part of tire_lssvm_eval_q's; stack at most 128 B (either
 * loop). */
uint32_t tire_lssvm_kernel_sum_q(const tire_lssvm_t *model, const int32_t u[TIRE_LSSVM_IN], int64_t sum[TIRE_LSSVM_OUT]);
uint32_t tire_lssvm_kernel_sum_ref_q(const tire_lssvm_t *model, const int32_t u[TIRE_LSSVM_IN],
                                     int64_t sum[TIRE_LSSVM_OUT]);

/* Float evaluation, blended as above; jac (d y_o / d x_i, without the blend
 * weight's own slope) may be NULL. An output beyond +-65536 (the integer
 * map's range, TIRE_LSSVM_Q_OUT_FRAC) saturates there and sets
 * TIRE_STATUS_SATURATED. Returns TIRE_OK with y, *status and jac written;
 * TIRE_ERR_ARGUMENT for NULL model, x, y or status; TIRE_ERR_CONFIG for a
 * model without a positive, finite far_t or with support vectors but no sv
 * or alpha table (a zeroed model; nothing written). Keeps no pointer.
 * O(sv_count), more with the Jacobian than without (docs/benchmarks.md "Cost
 * per call"); stack at most 624 B. */
int8_t tire_lssvm_eval(const tire_lssvm_t *model, const tire_real_t x[TIRE_LSSVM_IN], tire_real_t y[TIRE_LSSVM_OUT],
                       tire_real_t jac[TIRE_LSSVM_OUT][TIRE_LSSVM_IN], uint32_t *status);

/* Integer-only evaluation of the same blended map: x_q in the input Q formats
 * above, y_q in Q16.15, jac_q (may be NULL) in Q20.11. Saturates, never
 * wraps. Returns TIRE_OK with y_q, *status and jac_q written;
 * TIRE_ERR_ARGUMENT for NULL model, x_q, y_q or status, or a model without
 * fixed-point tables (nothing written). Its tables must pass
 * tire_lssvm_check_q. Keeps no pointer. O(sv_count), more with the
 * Jacobian than without, the more so on the Cortex-M0, which has no long
 * multiply (make bench; costs: docs/benchmarks.md, docs/fixed-point.md);
 * stack at most 800 B. */
int8_t tire_lssvm_eval_q(const tire_lssvm_t *model, const int32_t x_q[TIRE_LSSVM_IN], int32_t y_q[TIRE_LSSVM_OUT],
                         int32_t jac_q[TIRE_LSSVM_OUT][TIRE_LSSVM_IN], uint32_t *status);

/* The same evaluation with only the Jacobian entries the ring model's step
 * uses, each output's slope in its own deflection and rate: diag_q[o][0] =
 * jac_q[o][o] and diag_q[o][1] = jac_q[o][3 + o] of tire_lssvm_eval_q, to
 * the bit (tests/test_lssvm.c), from 6 sums per support vector instead of
 * 21. The same returns, y_q and *status; diag_q NULL is TIRE_ERR_ARGUMENT.
 * Keeps no pointer. O(sv_count), cheaper than tire_lssvm_eval_q with its
 * Jacobian (the integer tick's profile, docs/fixed-point.md "The integer
 * tick"); stack at most 640 B. */
int8_t tire_lssvm_eval_diag_q(const tire_lssvm_t *model, const int32_t x_q[TIRE_LSSVM_IN], int32_t y_q[TIRE_LSSVM_OUT],
                              int32_t diag_q[TIRE_LSSVM_OUT][2], uint32_t *status);
/* Whether the fixed-point tables keep the ranges tire_lssvm_eval_q relies on
 * (|alpha_q| and |lin_q| < 2^23, alpha_frac in -16 .. 40, lin_frac in -4 ..
 * 40, shifts 1 .. 62, a warped input's |s| <= 2000 over the box): TIRE_OK when
 * they do, TIRE_ERR_CONFIG when one does not (or the tables are missing),
 * TIRE_ERR_ARGUMENT for NULL. tire-train's tables pass; check a model built
 * elsewhere once, before tire_link_lssvm_fixed(). Keeps no pointer. Cost
 * O(sv_count): it reads every alpha_q; stack at most 48 B. */
int8_t tire_lssvm_check_q(const tire_lssvm_t *model);

/* The map as the ring model's link, on the float path or on the fixed-point
 * path (converted at the boundary). The Jacobian the link reports for the
 * integrator is the map's slope of each output in its own deflection and
 * rate, at least half the Table 1 stiffness and damping, without the cross
 * terms (tire_lssvm.c, docs/design.md "Integrator"). Cannot fail: the link
 * keeps model, which must outlive every model using the link
 * (tire_lssvm_default is static); a NULL model gives a link whose
 * evaluation returns TIRE_ERR_ARGUMENT, so tire_step fails with
 * TIRE_ERR_LINK. O(1); stack at most 16 B. The link's cost in a tick is in
 * tire_step's. */
tire_link_t tire_link_lssvm(const tire_lssvm_t *model);
tire_link_t tire_link_lssvm_fixed(const tire_lssvm_t *model);

/* The committed model in gen/ (tire-train --emit gen, tools/train/). */
extern const tire_lssvm_t tire_lssvm_default;

#ifdef __cplusplus
}
#endif

#endif /* TIRE_LSSVM_H */
