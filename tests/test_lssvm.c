/* SPDX-License-Identifier: MIT */
/* The LSSVM spring-damper map in core: float and fixed-point evaluation
 * against the host's double prediction (gen/tire_lssvm_vectors.h), the
 * fixed-point bound inside and outside the envelope, the Jacobians, and the
 * map driving the ring model. */
#include "harness.h"
#include "rig.h"
#include "suites.h"
#include "tire_lssvm.h"
#include "tire_lssvm_vectors.h"
#include "math/tire_math.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const tire_lssvm_t *const model = &tire_lssvm_default;
static const unsigned frac_in[7] = {TIRE_LSSVM_Q_POS_FRAC, TIRE_LSSVM_Q_POS_FRAC, TIRE_LSSVM_Q_POS_FRAC,
                                    TIRE_LSSVM_Q_RATE_FRAC, TIRE_LSSVM_Q_RATE_FRAC, TIRE_LSSVM_Q_RATE_FRAC,
                                    TIRE_LSSVM_Q_P_FRAC};

/* Rounding of the float path: sum |alpha_j| K_j carries the cancellation, so
 * the tolerance scales with sum |alpha| (float: 2^-22 of it; double: 2^-48). */
static double float_tolerance(unsigned o)
{
    double sum = 0.0;
    for (uint32_t j = 0; j < model->sv_count; j++) {
        sum += fabs((double)model->alpha[(j * 3U) + o]);
    }
    return sum * (TIRE_REAL_DOUBLE ? 0x1p-48 : 0x1p-22) + 1e-9;
}

static int32_t to_q(double x, unsigned frac)
{
    const double v = ldexp(x, (int)frac);
    return (v >= 2147483647.0) ? INT32_MAX : (v <= -2147483648.0) ? INT32_MIN : (int32_t)llround(v);
}

static void test_float_vectors(void)
{
    double worst[3] = {0, 0, 0};
    for (unsigned v = 0; v < TIRE_LSSVM_VECTOR_COUNT; v++) {
        tire_real_t x[7];
        tire_real_t y[3];
        uint32_t st = 0U;
        for (unsigned i = 0; i < 7; i++) {
            x[i] = (tire_real_t)tire_lssvm_vector_x[v][i];
        }
        TH_CHECK(tire_lssvm_eval(model, x, y, NULL, &st) == TIRE_OK);
        for (unsigned o = 0; o < 3; o++) {
            const double e = fabs((double)y[o] - tire_lssvm_vector_y[v][o]);
            TH_CHECK(e <= float_tolerance(o));
            worst[o] = fmax(worst[o], e);
        }
    }
    printf("     float path vs host double: max |error| %.3g N, %.3g N, %.3g N m (tolerance %.3g, %.3g, %.3g)\n",
           worst[0], worst[1], worst[2], float_tolerance(0), float_tolerance(1), float_tolerance(2));
    /* the default model's promise (docs/training.md): within 0.1 N (N m) of the double map */
    for (unsigned o = 0; o < 3; o++) {
        TH_CHECK(worst[o] <= 0.1);
    }
}

/* Fixed point vs the host double on the vectors, within the stated bound. */
static void test_fixed_vectors(void)
{
    double worst[3] = {0, 0, 0};
    for (unsigned v = 0; v < TIRE_LSSVM_VECTOR_COUNT; v++) {
        int32_t xq[7];
        int32_t yq[3];
        uint32_t st = 0U;
        for (unsigned i = 0; i < 7; i++) {
            xq[i] = to_q(tire_lssvm_vector_x[v][i], frac_in[i]);
        }
        TH_CHECK(tire_lssvm_eval_q(model, xq, yq, NULL, &st) == TIRE_OK);
        for (unsigned o = 0; o < 3; o++) {
            const double e = fabs(ldexp((double)yq[o], -15) - tire_lssvm_vector_y[v][o]);
            TH_CHECK(e <= (double)model->fixed_bound[o]);
            worst[o] = fmax(worst[o], e);
        }
    }
    /* the default model's stated bound (docs/training.md): at most 10 N, 10 N, 1 N m */
    TH_CHECK(model->fixed_bound[0] <= TIRE_R(10.0) && model->fixed_bound[1] <= TIRE_R(10.0) &&
             model->fixed_bound[2] <= TIRE_R(1.0));
    printf("     fixed path vs host double: max |error| %.3g N, %.3g N, %.3g N m (stated bound %.3g, %.3g, %.3g)\n",
           worst[0], worst[1], worst[2], (double)model->fixed_bound[0], (double)model->fixed_bound[1],
           (double)model->fixed_bound[2]);
}

static uint32_t rng_state = 0x2468ACE1U;
static double uniform(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return (double)rng_state / 4294967296.0;
}

/* Random inputs in and far outside the envelope: fixed agrees with float
 * within bound + float tolerance, flags what is outside, never wraps. */
static void test_fixed_random(void)
{
    double worst_in = 0.0;
    unsigned flagged = 0;
    unsigned outside = 0;
    unsigned diag_differ = 0;
    for (unsigned k = 0; k < 20000; k++) {
        const bool far = (k % 4U) == 3U;
        tire_real_t x[7];
        int32_t xq[7];
        bool beyond = false;
        for (unsigned i = 0; i < 7; i++) {
            const double lo = (double)model->env_lo[i];
            const double hi = (double)model->env_hi[i];
            const double span = hi - lo;
            double v = lo + (span * uniform());
            if (far && uniform() < 0.5) {
                v = lo + (span * ((uniform() * 2000.0) - 1000.0)); /* up to 1000 spans away */
            }
            xq[i] = to_q(v, frac_in[i]);
            x[i] = (tire_real_t)ldexp((double)xq[i], -(int)frac_in[i]); /* the same input on both paths */
            beyond = beyond || (xq[i] < model->env_lo_q[i]) || (xq[i] > model->env_hi_q[i]);
        }
        int32_t yq[3];
        tire_real_t y[3];
        uint32_t st_q = 0U;
        uint32_t st_f = 0U; /* may differ from st_q by rounding at the blend threshold */
        TH_CHECK(tire_lssvm_eval_q(model, xq, yq, NULL, &st_q) == TIRE_OK);
        TH_CHECK(tire_lssvm_eval(model, x, y, NULL, &st_f) == TIRE_OK);
        /* the step's Jacobian entries: the full Jacobian's to the bit, with the
         * same outputs, and the float-boundary link's */
        int32_t jq[3][7];
        int32_t dq[3][2];
        int32_t yj[3];
        int32_t yd[3];
        uint32_t st_j = 0U;
        uint32_t st_d = 0U;
        TH_CHECK(tire_lssvm_eval_q(model, xq, yj, jq, &st_j) == TIRE_OK);
        TH_CHECK(tire_lssvm_eval_diag_q(model, xq, yd, dq, &st_d) == TIRE_OK);
        bool same = (st_j == st_q) && (st_d == st_q);
        for (unsigned o = 0; o < 3; o++) {
            same = same && (yj[o] == yq[o]) && (yd[o] == yq[o]) && (dq[o][0] == jq[o][o]) && (dq[o][1] == jq[o][3U + o]);
        }
        if (TIRE_REAL_DOUBLE) { /* the float-boundary link's own pass: the same entries (exact in double) */
            const tire_link_t link = tire_link_lssvm_fixed(model);
            const tire_link_state_t ls = {{x[0], x[1], x[2]}, {x[3], x[4], x[5]}, x[6]};
            tire_link_result_t r;
            TH_CHECK(link.eval(link.context, &ls, true, &r) == TIRE_OK);
            same = same && (r.status == st_d);
            for (unsigned o = 0; o < 3; o++) {
                const double want[3] = {ldexp((double)yd[o], -15),
                                        fmax(ldexp((double)dq[o][0], -11), 0.5 * (double)model->fallback[o][0]),
                                        fmax(ldexp((double)dq[o][1], -11), 0.5 * (double)model->fallback[o][1])};
                const double got[3] = {(double)r.force[o], (double)r.d_dq[o][o], (double)r.d_du[o][o]};
                same = same && (memcmp(want, got, sizeof want) == 0);
            }
        }
        diag_differ += same ? 0U : 1U;
        outside += beyond ? 1U : 0U;
        flagged += ((st_q & TIRE_STATUS_LINK_ENVELOPE) != 0U) ? 1U : 0U;
        /* outside the box is always flagged; inside it, so is the blend zone */
        TH_CHECK(!beyond || ((st_q & TIRE_STATUS_LINK_ENVELOPE) != 0U));
        for (unsigned o = 0; o < 3; o++) {
            /* the fixed output saturates at the Q16.15 range: so does the reference */
            const double ref = fmax(-65536.0, fmin(65535.99997, (double)y[o]));
            const double e = fabs(ldexp((double)yq[o], -15) - ref);
            /* The float envelope is rounded into the Q grid: allow its slope over one LSB. */
            const double tol = (double)model->fixed_bound[o] + float_tolerance(o) + 1e-3;
            if (!(e <= tol)) {
                printf("  random %u output %u: fixed %g float %g\n", k, o, ldexp((double)yq[o], -15), (double)y[o]);
            }
            TH_CHECK(e <= tol);
            if (!beyond) {
                worst_in = fmax(worst_in, e / (double)model->fixed_bound[o]);
            }
        }
    }
    TH_CHECK(outside > 2000U);
    TH_CHECK(flagged >= outside);
    TH_CHECK(diag_differ == 0U);
    printf("     fixed vs float on 20000 random inputs (%u outside the envelope, %u flagged): worst %.2f of the bound; "
           "step's Jacobian entries vs the full Jacobian differ in %u\n",
           outside, flagged, worst_in, diag_differ);
    /* Extreme integers: the Table 1 link's sign, saturated, never wrapped.
     * q and rates of one axis share a sign here, so k q + c u cannot cancel. */
    static const int32_t ext[2][7] = {{INT32_MAX, INT32_MIN, INT32_MAX, INT32_MAX, INT32_MIN, INT32_MAX, INT32_MAX},
                                      {INT32_MIN, INT32_MAX, INT32_MIN, INT32_MIN, INT32_MAX, INT32_MIN, INT32_MIN}};
    for (unsigned k = 0; k < 2; k++) {
        int32_t yq[3];
        uint32_t st = 0U;
        TH_CHECK(tire_lssvm_eval_q(model, ext[k], yq, NULL, &st) == TIRE_OK);
        TH_CHECK((st & TIRE_STATUS_LINK_ENVELOPE) != 0U);
        for (unsigned o = 0; o < 3; o++) {
            TH_CHECK(yq[o] == ((ext[k][o] > 0) ? INT32_MAX : INT32_MIN));
        }
    }
}

/* Analytic Jacobian vs central differences (float path), and the fixed-point
 * Jacobian vs the float one. */
/* The unrolled value pass against its plain reference loop (CMSIS-DSP
 * style): the same sums to the bit from sums that do not start at 0, and the
 * same t_min unless a kernel lies within far_t (then the unrolled loop only
 * promises t_min <= far_t). Inputs around every support vector at spreads
 * from on it to far outside the data, in kernel units. */
static void test_kernel_sum_ref(void)
{
    static const double spread[6] = {0.0, 0.01, 0.3, 1.0, 3.0, 30.0};
    unsigned near = 0;
    unsigned differ = 0;
    for (unsigned k = 0; k < 6000U; k++) {
        const uint32_t j = k % model->sv_count;
        const double sd = spread[(k / model->sv_count) % 6U];
        tire_real_t u[7];
        for (unsigned i = 0; i < 7; i++) {
            u[i] = (tire_real_t)((double)model->sv[(j * 7U) + i] + (sd * ((2.0 * uniform()) - 1.0)));
        }
        tire_real_t sum[3] = {TIRE_R(1.5), TIRE_R(-2.25), TIRE_R(0.125)};
        tire_real_t sum_ref[3] = {TIRE_R(1.5), TIRE_R(-2.25), TIRE_R(0.125)};
        const tire_real_t t = tire_lssvm_kernel_sum(model, u, sum);
        const tire_real_t t_ref = tire_lssvm_kernel_sum_ref(model, u, sum_ref);
        differ += (memcmp(sum, sum_ref, sizeof sum) != 0) ? 1U : 0U;
        if (t_ref <= model->far_t) {
            near++;
            TH_CHECK(t <= model->far_t);
        } else {
            differ += (memcmp(&t, &t_ref, sizeof t) != 0) ? 1U : 0U;
        }
    }
    printf("     kernel sums: the map's loop vs the reference loop differ in %u of 6000 (%u near the data)\n", differ, near);
    TH_CHECK(differ == 0U);
    TH_CHECK(near > 1000U); /* both branches of the t_min contract exercised */
    TH_CHECK(near < 5000U);
}

/* The integer kernel sums: the map's loop against the plain reference loop
 * (the same sums and t_min to the bit, from sums that do not start at 0),
 * and both against the kernel sums in double of the same u (Q20) and the
 * same tables: per kernel t is within 7 Q24 LSB, e^-t within half a Q20 LSB
 * and 1e-7, each weight within 0.26 of an alpha LSB, so the error is below
 * 1.1e-6 sum_j |alpha_j| plus 0.26 sv_count alpha LSB. Inputs around every
 * support vector at spreads from on it to far outside the data (kernel
 * units), so that some differences reach the checked range (4 to 4.64) and
 * beyond (far). */
static void test_kernel_sum_q_ref(void)
{
    static const double spread[6] = {0.0, 0.01, 0.3, 1.0, 4.5, 30.0};
    static const int64_t start[3] = {3, -5, 7};
    unsigned differ = 0;
    unsigned far = 0;
    double worst[3] = {0.0, 0.0, 0.0};
    double asum[3] = {0.0, 0.0, 0.0};
    for (uint32_t j = 0; j < model->sv_count; j++) {
        for (unsigned o = 0; o < 3; o++) {
            asum[o] += fabs(ldexp((double)model->alpha_q[(j * 3U) + o], -model->alpha_frac[o]));
        }
    }
    for (unsigned k = 0; k < 6000U; k++) {
        const uint32_t j = k % model->sv_count;
        const double sd = spread[(k / model->sv_count) % 6U];
        int32_t u[7];
        for (unsigned i = 0; i < 7; i++) {
            u[i] = model->sv_q[(j * 7U) + i] + (int32_t)lround(ldexp(sd * ((2.0 * uniform()) - 1.0), 20));
        }
        int64_t sum[3] = {start[0], start[1], start[2]};
        int64_t sum_ref[3] = {start[0], start[1], start[2]};
        const uint32_t t = tire_lssvm_kernel_sum_q(model, u, sum);
        const uint32_t t_ref = tire_lssvm_kernel_sum_ref_q(model, u, sum_ref);
        differ += ((t != t_ref) || (memcmp(sum, sum_ref, sizeof sum) != 0)) ? 1U : 0U;
        far += (t == UINT32_MAX) ? 1U : 0U;
        double want[3] = {0.0, 0.0, 0.0};
        for (uint32_t m = 0; m < model->sv_count; m++) {
            double t2 = 0.0;
            for (unsigned i = 0; i < 7; i++) {
                const double d = ldexp((double)u[i] - (double)model->sv_q[(m * 7U) + i], -20);
                t2 += d * d;
            }
            for (unsigned o = 0; o < 3; o++) {
                want[o] += ldexp((double)model->alpha_q[(m * 3U) + o], -model->alpha_frac[o]) * exp(-t2);
            }
        }
        for (unsigned o = 0; o < 3; o++) {
            const double got = ldexp((double)(sum[o] - start[o]), -(model->alpha_frac[o] + 2));
            const double e = fabs(got - want[o]);
            TH_CHECK(e <= (1.1e-6 * asum[o]) + ldexp(0.26 * model->sv_count, -model->alpha_frac[o]));
            worst[o] = fmax(worst[o], e / asum[o]);
        }
    }
    printf("     integer kernel sums: the map's loop vs the reference loop differ in %u of 6000 (%u far); vs double: "
           "worst %.2g, %.2g, %.2g of sum |alpha|\n",
           differ, far, worst[0], worst[1], worst[2]);
    TH_CHECK(differ == 0U);
    TH_CHECK(far > 500U && far < 2000U);
}

static void test_jacobians(void)
{
    double worst_fd = 0.0;
    double worst_q = 0.0;
    for (unsigned v = 0; v < TIRE_LSSVM_VECTOR_COUNT; v += 3) {
        tire_real_t x[7];
        tire_real_t y[3];
        tire_real_t jac[3][7];
        uint32_t st = 0U;
        int32_t xq[7];
        for (unsigned i = 0; i < 7; i++) {
            x[i] = (tire_real_t)tire_lssvm_vector_x[v][i];
            xq[i] = to_q((double)x[i], frac_in[i]);
        }
        TH_CHECK(tire_lssvm_eval(model, x, y, jac, &st) == TIRE_OK);
        if (st != 0U) {
            continue; /* on the envelope boundary the one-sided slope is zero */
        }
        int32_t yq[3];
        int32_t jq[3][7];
        TH_CHECK(tire_lssvm_eval_q(model, xq, yq, jq, &st) == TIRE_OK);
        for (unsigned i = 0; i < 7; i++) {
            const double span = (double)(model->env_hi[i] - model->env_lo[i]);
            const double h = span * (TIRE_REAL_DOUBLE ? 1e-6 : 3e-3);
            tire_real_t xp[7];
            tire_real_t xm[7];
            tire_real_t yp[3];
            tire_real_t ym[3];
            for (unsigned k = 0; k < 7; k++) {
                xp[k] = x[k];
                xm[k] = x[k];
            }
            xp[i] = (tire_real_t)((double)x[i] + h);
            xm[i] = (tire_real_t)((double)x[i] - h);
            uint32_t sp = 0U;
            uint32_t sm = 0U;
            (void)tire_lssvm_eval(model, xp, yp, NULL, &sp);
            (void)tire_lssvm_eval(model, xm, ym, NULL, &sm);
            if ((sp | sm) != 0U) {
                continue; /* a step across the envelope or into the blend */
            }
            for (unsigned o = 0; o < 3; o++) {
                const double fd = ((double)yp[o] - (double)ym[o]) / ((double)xp[i] - (double)xm[i]);
                /* errors as output change over this input's span, relative to
                 * the output's total sensitivity sum_k |J_ok| span_k */
                double sens = 0.0;
                for (unsigned k = 0; k < 7; k++) {
                    sens += fabs((double)jac[o][k]) * (double)(model->env_hi[k] - model->env_lo[k]);
                }
                const double e_fd = fabs((double)jac[o][i] - fd) * span / sens;
                const double e_q = fabs(ldexp((double)jq[o][i], -11) - (double)jac[o][i]) * span / sens;
                /* float: differences of float sums limit the check; the fixed
                 * Jacobian feeds only the implicit step, where a few % suffice. */
                /* Differences of float sums are noise (the map's sum cancels to
                 * ~2 N): the double build checks the formula, both check fixed. */
                if (TIRE_REAL_DOUBLE && !TH_CHECK(e_fd <= 1e-6)) {
                    printf("  vector %u output %u input %u: analytic %g, differences %g\n", v, o, i, (double)jac[o][i], fd);
                }
                TH_CHECK(e_q <= 2e-2);
                worst_fd = TIRE_REAL_DOUBLE ? fmax(worst_fd, e_fd) : 0.0;
                worst_q = fmax(worst_q, e_q);
            }
        }
    }
    if (TIRE_REAL_DOUBLE) {
        printf("     Jacobian: analytic vs central differences worst %.2e, fixed vs float worst %.2e (relative)\n",
               worst_fd, worst_q);
    } else {
        printf("     Jacobian: fixed vs float worst %.2e (relative); analytic vs differences checked in the double build\n",
               worst_q);
    }
}

static void test_api(void)
{
    tire_real_t x[7] = {0};
    tire_real_t y[3];
    int32_t xq[7] = {0};
    int32_t yq[3];
    uint32_t st = 0U;
    TH_CHECK(tire_lssvm_eval(NULL, x, y, NULL, &st) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_lssvm_eval(model, NULL, y, NULL, &st) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_lssvm_eval_q(model, xq, NULL, NULL, &st) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_lssvm_eval_q(model, xq, yq, NULL, NULL) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_lssvm_eval_diag_q(model, xq, yq, NULL, &st) == TIRE_ERR_ARGUMENT);
    /* NaN inputs: clamped (NaN maps to the lower edge) and flagged, output finite. */
    for (unsigned i = 0; i < 7; i++) {
        x[i] = tire_nan();
    }
    TH_CHECK(tire_lssvm_eval(model, x, y, NULL, &st) == TIRE_OK);
    TH_CHECK((st & TIRE_STATUS_LINK_ENVELOPE) != 0U);
    TH_CHECK(tire_isfinite(y[0]) && tire_isfinite(y[1]) && tire_isfinite(y[2]));
    TH_CHECK(model->sv_count >= 1U && model->sv_count <= 256U); /* the default map 64, the M0's 14 */
    TH_CHECK(model->gamma > TIRE_R(0.0) && model->sigma > TIRE_R(0.0));
}

/* Far and non-finite inputs give finite outputs, saturated at the integer
 * map's range and flagged where the Table 1 continuation beyond the box
 * would overflow; a zeroed model is refused, not divided by. */
static void test_far_inputs(void)
{
    const tire_real_t far[] = {TIRE_R(1.0e30), TIRE_R(-1.0e30), (tire_real_t)HUGE_VAL, -(tire_real_t)HUGE_VAL, tire_nan()};
    tire_real_t jac[3][7];
    for (unsigned i = 0; i < 7U; i++) {
        for (unsigned k = 0; k < sizeof far / sizeof far[0]; k++) {
            tire_real_t x[7] = {0};
            x[i] = far[k];
            tire_real_t y[3];
            uint32_t st = 0U;
            TH_CHECK(tire_lssvm_eval(model, x, y, jac, &st) == TIRE_OK);
            TH_CHECK((st & TIRE_STATUS_LINK_ENVELOPE) != 0U);
            for (unsigned o = 0; o < 3U; o++) {
                TH_CHECK(tire_isfinite(y[o]) && fabs((double)y[o]) <= 65536.0);
            }
            /* a finite deflection or rate beyond the box (not the pressure, input 6): its force saturates */
            TH_CHECK(!tire_isfinite(far[k]) || (i == 6U) || (st & TIRE_STATUS_SATURATED) != 0U);
        }
    }
    tire_real_t x[7] = {0};
    tire_real_t y[3] = {TIRE_R(1.0), TIRE_R(2.0), TIRE_R(3.0)};
    uint32_t st = 7U;
    TH_CHECK(tire_lssvm_eval(model, x, y, NULL, &st) == TIRE_OK && (st & TIRE_STATUS_SATURATED) == 0U);
    tire_lssvm_t zero;
    memset(&zero, 0, sizeof zero);
    st = 7U;
    y[0] = TIRE_R(1.0);
    TH_CHECK(tire_lssvm_eval(&zero, x, y, jac, &st) == TIRE_ERR_CONFIG && st == 7U && y[0] > TIRE_R(0.5));
    tire_lssvm_t copy = *model;
    copy.sv = NULL;
    TH_CHECK(tire_lssvm_eval(&copy, x, y, NULL, &st) == TIRE_ERR_CONFIG);
    copy = *model;
    copy.far_t = tire_nan();
    TH_CHECK(tire_lssvm_eval(&copy, x, y, NULL, &st) == TIRE_ERR_CONFIG);
}

/* The fixed-point path's preconditions: the generated tables keep them, a
 * weight of 2^23 or a zero shift is refused. */
static void test_q_ranges(void)
{
    static int32_t alpha_q[256U * 3U];
    TH_CHECK(tire_lssvm_check_q(model) == TIRE_OK);
    TH_CHECK(tire_lssvm_check_q(NULL) == TIRE_ERR_ARGUMENT);
    tire_lssvm_t copy = *model;
    for (unsigned k = 0; k < model->sv_count * 3U; k++) {
        alpha_q[k] = model->alpha_q[k];
    }
    copy.alpha_q = alpha_q;
    TH_CHECK(tire_lssvm_check_q(&copy) == TIRE_OK);
    alpha_q[5] = 8388608; /* 2^23 */
    TH_CHECK(tire_lssvm_check_q(&copy) == TIRE_ERR_CONFIG);
    alpha_q[5] = -8388607;
    TH_CHECK(tire_lssvm_check_q(&copy) == TIRE_OK);
    copy.in_shift[2] = 0U;
    TH_CHECK(tire_lssvm_check_q(&copy) == TIRE_ERR_CONFIG);
    copy = *model;
    copy.alpha_frac[1] = 41;
    TH_CHECK(tire_lssvm_check_q(&copy) == TIRE_ERR_CONFIG);
}

/* Walk dz from the middle of the envelope to far outside it: the force is
 * continuous and continues with the Table 1 stiffness beyond the box. */
static void test_link_fallback(void)
{
    const tire_link_t links[2] = {tire_link_lssvm(model), tire_link_lssvm_fixed(model)};
    for (unsigned l = 0; l < 2; l++) {
        tire_link_state_t s = {{TIRE_R(0.0), TIRE_R(0.0), TIRE_R(0.0)}, {TIRE_R(0.0), TIRE_R(0.0), TIRE_R(0.0)},
                               TIRE_R(110.0)};
        for (unsigned i = 0; i < 3; i++) {
            s.q[i] = TIRE_R(0.5) * (model->env_lo[i] + model->env_hi[i]);
        }
        const double z0 = (double)s.q[1];
        /* past 2 far_t outside the box: the blend weight is zero there */
        const double z1 = (double)model->env_hi[1] + (sqrt(2.5 * (double)model->far_t) / (double)model->in_gain[1]);
        const unsigned steps = 400;
        double prev = 0.0;
        double worst_jump = 0.0;
        tire_link_result_t r;
        for (unsigned k = 0; k <= steps; k++) {
            s.q[1] = (tire_real_t)(z0 + ((z1 - z0) * k / steps));
            TH_CHECK(links[l].eval(links[l].context, &s, true, &r) == TIRE_OK);
            if (k > 0) {
                worst_jump = fmax(worst_jump, fabs((double)r.force[1] - prev));
            }
            prev = (double)r.force[1];
        }
        /* one step is 2.51e5 N/m x (z1 - z0) / steps at Table 1 stiffness */
        const double step_force = 2.51e5 * (z1 - z0) / steps;
        TH_CHECK(worst_jump < 10.0 * step_force);
        /* beyond the box: the boundary force plus the Table 1 stiffness */
        TH_CHECK((r.status & TIRE_STATUS_LINK_ENVELOPE) != 0U);
        tire_link_result_t edge;
        s.q[1] = model->env_hi[1];
        TH_CHECK(links[l].eval(links[l].context, &s, true, &edge) == TIRE_OK);
        TH_NEAR(r.force[1] - edge.force[1], 2.51e5 * (z1 - (double)model->env_hi[1]),
                1e-3 * 2.51e5 * z1 + 2.0 * (double)model->fixed_bound[1]);
        TH_REL(r.d_dq[1][1], 2.51e5, 1e-3);
    }
}

/* Steps the model from 2 kN / s 0 / 110 kPa to 6 kN / s 0.3 / 160 kPa over
 * ramp_s (0: a jump) and holds it; returns the last output and the OR of
 * all status words. */
static uint32_t ramp_to(tire_model_t *m, double ramp_s, double hold_s, tire_output_t *out, bool *finite)
{
    const double tick = (double)m->tick_s;
    uint32_t seen = 0U;
    *finite = true;
    for (unsigned k = 0; k <= (unsigned)((ramp_s + hold_s) / tick); k++) {
        const double t = k * tick;
        const double a = (k == 0) ? 0.0 : ((ramp_s > 0.0) ? fmin(1.0, t / ramp_s) : 1.0);
        tire_input_t in;
        TH_CHECK(tire_input_from_slip(m, TIRE_R(1.0), (tire_real_t)(0.3 * a), (tire_real_t)(2000.0 + 4000.0 * a),
                                      (tire_real_t)(110.0 + 50.0 * a), &in) == TIRE_OK);
        TH_CHECK(tire_step(m, &in, out) == TIRE_OK);
        *finite = *finite && tire_isfinite(out->vertical_force_n + out->drawbar_pull_n + out->wheel_torque_nm);
        seen |= (k * tick > ramp_s + 0.5 * hold_s) ? out->status : 0U;
    }
    return seen;
}

/* The ring model on the LSSVM link (float and fixed) at 1/2/5 ms, every soil.
 * Inputs ramped over 50 ms, as a vehicle's change and as the training data
 * were made: no reset, no envelope flag at rest, the rigid-wheel steady state.
 * Inputs that jump 4 kN in one tick leave the trained envelope: the transient
 * may be flagged (or reset), but the outputs stay finite and the model comes
 * back to the same steady state. */
static void test_model_on_lssvm(void)
{
    static const double ticks[] = {0.001, 0.002, 0.005};
    for (unsigned l = 0; l < 2; l++) {
        for (unsigned t = 0; t < 3; t++) {
            for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
                for (unsigned jump = 0; jump < 2; jump++) {
                    tire_config_t cfg;
                    tire_config_default(&cfg);
                    cfg.tick_s = (tire_real_t)ticks[t];
                    cfg.soil = *tire_soil_preset((tire_soil_id_t)id);
                    cfg.link = (l == 0U) ? tire_link_lssvm(model) : tire_link_lssvm_fixed(model);
                    tire_model_t m;
                    TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
                    tire_output_t o;
                    bool finite = false;
                    const uint32_t late = ramp_to(&m, jump ? 0.0 : 0.05, 4.0, &o, &finite);
                    TH_CHECK(finite);
                    if (!jump) {
                        if (!TH_CHECK(late == 0U)) {
                            printf("  %s link, %g ms, soil %d: status 0x%x in the second half of the hold\n",
                                   l ? "fixed" : "float", ticks[t] * 1e3, id, (unsigned)late);
                        }
                    }
                    tire_output_t eq;
                    TH_CHECK(tire_rigid_equilibrium(&cfg.wheel, &cfg.soil, o.vertical_force_n, o.slip, &eq) == TIRE_OK);
                    TH_REL(o.sinkage_m, (double)eq.sinkage_m, 1e-2);
                    TH_REL(o.vertical_force_n, 6000.0 + (12.8 * 9.80665), 2e-3);
                    TH_NEAR(o.slip, 0.3, 1e-3);
                }
            }
        }
    }
}

void suite_lssvm(void)
{
    th_run("lssvm: float path matches the host double on the generated vectors", test_float_vectors);
    th_run("lssvm: fixed path within the stated bound on the generated vectors", test_fixed_vectors);
    th_run("lssvm: fixed path on random inputs inside and far outside the envelope", test_fixed_random);
    th_run("lssvm: the map's kernel sums equal the reference loop to the bit", test_kernel_sum_ref);
    th_run("lssvm: the integer kernel sums: reference loop to the bit, double within the bound", test_kernel_sum_q_ref);
    th_run("lssvm: analytic and fixed-point Jacobians", test_jacobians);
    th_run("lssvm: API errors and NaN inputs", test_api);
    th_run("lssvm: far and non-finite inputs saturate and flag, a zeroed model refused", test_far_inputs);
    th_run("lssvm: fixed-point table ranges", test_q_ranges);
    th_run("lssvm: link continuous out of the envelope, Table 1 stiffness beyond", test_link_fallback);
    th_run("lssvm: ring model on the LSSVM link, float and fixed, 1/2/5 ms, ramped and jumped", test_model_on_lssvm);
}
