/* SPDX-License-Identifier: MIT */
/*
 * test_model_q.c - the integer tick (tire_q.h) against the real-valued one
 * of the same build (double in build/test-core-f64): steady states, the
 * input checks and status bits, the fallback, reset and the pinned bits.
 */
#include "checksum.h"
#include "harness.h"
#include "suites.h"
#include "tire.h"
#include "tire_q.h"
#include "math/tire_math_q.h"

#include <math.h>
#include <stdio.h>

#ifndef TESTS_FIXED_ONLY
#define TESTS_FIXED_ONLY 0
#endif

static int32_t to_q(double x, unsigned frac)
{
    return (int32_t)lround(ldexp(x, (int)frac));
}

static double from_q(int32_t v, unsigned frac)
{
    return ldexp((double)v, -(int)frac);
}

#if !TESTS_FIXED_ONLY
/* The steady state after settle_ticks of constant rig input. */
typedef struct {
    double pull_n, fz_n, torque_nm, sinkage_m;
    uint32_t status;
} steady_t;

static steady_t steady_float(tire_soil_id_t soil, double load_n, double slip, unsigned ticks)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.soil = *tire_soil_preset(soil);
    tire_model_t m;
    tire_input_t in;
    tire_output_t out = {0};
    steady_t r = {0.0, 0.0, 0.0, 0.0, 0U};
    if ((tire_init(&m, &cfg) == TIRE_OK) &&
        (tire_input_from_slip(&m, TIRE_R(1.0), (tire_real_t)slip, (tire_real_t)load_n, TIRE_R(110.0), &in) == TIRE_OK)) {
        for (unsigned k = 0U; k < ticks; k++) {
            (void)tire_step(&m, &in, &out);
        }
        r.pull_n = (double)out.drawbar_pull_n;
        r.fz_n = (double)out.vertical_force_n;
        r.torque_nm = (double)out.wheel_torque_nm;
        r.sinkage_m = (double)out.sinkage_m;
        r.status = out.status;
    }
    return r;
}

static steady_t steady_q(tire_soil_id_t soil, double load_n, double slip, unsigned ticks)
{
    tire_config_q_t cfg;
    tire_config_default_q(&cfg);
    cfg.soil = *tire_soil_q_preset(soil);
    tire_model_q_t m;
    tire_input_q_t in;
    tire_output_q_t out = {0};
    steady_t r = {0.0, 0.0, 0.0, 0.0, 0U};
    if ((tire_init_q(&m, &cfg) == TIRE_OK) &&
        (tire_input_from_slip_q(&m, to_q(1.0, 23U), to_q(slip, 30U), to_q(load_n, 15U), to_q(110.0, 8U), &in) ==
         TIRE_OK)) {
        for (unsigned k = 0U; k < ticks; k++) {
            (void)tire_step_q(&m, &in, &out);
        }
        r.pull_n = from_q(out.drawbar_pull_q15, 15U);
        r.fz_n = from_q(out.vertical_force_q15, 15U);
        r.torque_nm = from_q(out.wheel_torque_q15, 15U);
        r.sinkage_m = from_q(out.sinkage_q27, 27U);
        r.status = out.status;
    }
    return r;
}

/* |error| / max(0.5 % of |want|, 5 N): at most 1 within the bound. */
static double force_score(double got, double want)
{
    const double bound = fmax(0.005 * fabs(want), 5.0);
    return fabs(got - want) / bound;
}

static void test_steady_states(void)
{
    static const double loads[] = {2000.0, 4000.0, 6000.0, 8000.0};
    static const double slips[] = {0.05, 0.1, 0.2, 0.4, 0.6};
    double worst[4] = {0.0, 0.0, 0.0, 0.0};
    unsigned cases = 0U;
    for (int s = 0; s < (int)TIRE_SOIL_COUNT; s++) {
        for (unsigned l = 0U; l < sizeof loads / sizeof loads[0]; l++) {
            for (unsigned k = 0U; k < sizeof slips / sizeof slips[0]; k++) {
                const steady_t f = steady_float((tire_soil_id_t)s, loads[l], slips[k], 1500U);
                const steady_t q = steady_q((tire_soil_id_t)s, loads[l], slips[k], 1500U);
                const double e[4] = {force_score(q.pull_n, f.pull_n), force_score(q.fz_n, f.fz_n),
                                     force_score(q.torque_nm, f.torque_nm),
                                     fabs(q.sinkage_m - f.sinkage_m) / (0.005 * f.sinkage_m)};
                for (unsigned i = 0U; i < 4U; i++) {
                    if (!(e[i] <= worst[i])) {
                        worst[i] = e[i];
                    }
                }
                if (!(e[0] <= 1.0) || !(e[1] <= 1.0) || !(e[2] <= 1.0) || !(e[3] <= 1.0)) {
                    printf("  soil %d load %.0f slip %.2f: pull %.2f/%.2f fz %.2f/%.2f M %.2f/%.2f h %.6f/%.6f st %x/%x\n", s,
                           loads[l], slips[k], q.pull_n, f.pull_n, q.fz_n, f.fz_n, q.torque_nm, f.torque_nm,
                           q.sinkage_m, f.sinkage_m, (unsigned)q.status, (unsigned)f.status);
                }
                cases++;
            }
        }
    }
    printf("  integer tick, %u steady states: worst error / bound: pull %.4f, F_z %.4f, torque %.4f, sinkage %.4f\n",
           cases, worst[0], worst[1], worst[2], worst[3]);
    TH_CHECK(worst[0] <= 1.0);
    TH_CHECK(worst[1] <= 1.0);
    TH_CHECK(worst[2] <= 1.0);
    TH_CHECK(worst[3] <= 1.0);
}

#endif

/* A rig point in the integer inputs' formats. */
typedef struct {
    double v_mps, slip, load_n;
} point_t;

static tire_input_q_t rig_input(const tire_model_q_t *m, point_t p)
{
    tire_input_q_t in = {0, 0, 0, 0, 0, false, false};
    (void)tire_input_from_slip_q(m, to_q(p.v_mps, 23U), to_q(p.slip, 30U), to_q(p.load_n, 15U), to_q(110.0, 8U), &in);
    return in;
}

static tire_link_q_t link_of(unsigned l)
{
    return (l == 0U) ? tire_link_linear_q(&tire_link_table1_q) : tire_link_lssvm_q(&tire_lssvm_default);
}

/* tire_mul_q against the exact 64-bit product and rounding shift. */
static void test_products(void)
{
    uint32_t x = 12345U;
    unsigned bad = 0U;
    for (unsigned k = 0U; k < 200000U; k++) {
        x = (x * 1103515245U) + 12345U;
        const int32_t a = (int32_t)(x ^ (x >> 7U));
        x = (x * 1103515245U) + 12345U;
        const int32_t b = (k % 7U == 0U) ? (int32_t)INT32_MIN + (int32_t)(k % 3U) : (int32_t)(x >> (k % 31U));
        const uint32_t s = 1U + (k % 31U);
        bool sat1 = false;
        bool sat2 = false;
        const int32_t p = tire_mul_q(a, b, s, &sat1);
        const int32_t r = tire_shift64_q((int64_t)a * b, s, &sat2);
        bad += ((p != r) || (sat1 != sat2)) ? 1U : 0U;
    }
    TH_CHECK(bad == 0U);
}

/* Configuration checks, input checks, the status bits and the fallback. */
static void test_checks(void)
{
    tire_config_q_t cfg;
    tire_config_default_q(&cfg);
    tire_model_q_t m;
    TH_CHECK(tire_init_q(NULL, &cfg) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_init_q(&m, NULL) == TIRE_ERR_ARGUMENT);
    for (unsigned k = 0U; k < 7U; k++) {
        tire_config_q_t bad = cfg;
        switch (k) {
        case 0: bad.tick_us = 5U; break;
        case 1: bad.tick_us = 20000U; break;
        case 2: bad.wheel.radius_q27 = to_q(3.0, 27U); break;
        case 3: bad.wheel.ring_mass_q15 = 0; break;
        case 4: bad.link.eval = NULL; break;
        case 5: bad.stagger_index = 1U; break;
        default: bad.soil.shear_modulus_q30 = 0; break;
        }
        TH_CHECK(tire_init_q(&m, &bad) == TIRE_ERR_CONFIG);
        tire_input_q_t in = {0, 0, 0, 0, 0, false, false};
        tire_output_q_t out;
        TH_CHECK(tire_step_q(&m, &in, &out) == TIRE_ERR_ARGUMENT); /* marked uninitialised */
    }
    TH_CHECK(tire_init_q(&m, &cfg) == TIRE_OK);
    tire_input_q_t in = rig_input(&m, (point_t){1.0, 0.2, 4000.0});
    tire_output_q_t out;
    TH_CHECK(tire_step_q(&m, NULL, &out) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_step_q(&m, &in, NULL) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_step_q(&m, &in, &out) == TIRE_OK);
    TH_CHECK(out.status == 0U);
    /* a load beyond 60 kN is clamped */
    tire_input_q_t big = in;
    big.load_q15 = INT32_MAX;
    TH_CHECK(tire_step_q(&m, &big, &out) == TIRE_OK);
    TH_CHECK((out.status & TIRE_STATUS_INPUT_RANGE) != 0U);
    /* an invalid wheel speed is held, with the torque it becomes the fallback */
    tire_input_q_t lost = in;
    lost.wheel_speed_valid = false;
    TH_CHECK(tire_step_q(&m, &lost, &out) == TIRE_OK);
    TH_CHECK((out.status & TIRE_STATUS_INPUT_NONFINITE) != 0U);
    TH_CHECK((out.status & TIRE_STATUS_FALLBACK) == 0U);
    lost.drive_torque_valid = true;
    lost.drive_torque_q15 = to_q(1500.0, 15U);
    for (unsigned k = 0U; k < 200U; k++) {
        TH_CHECK(tire_step_q(&m, &lost, &out) == TIRE_OK);
    }
    TH_CHECK((out.status & TIRE_STATUS_FALLBACK) != 0U);
    TH_CHECK(from_q(out.wheel_torque_q15, 15U) > 0.0);
    /* a locked wheel while moving: slip -1, saturated */
    tire_input_q_t locked = in;
    locked.wheel_speed_q23 = 0;
    for (unsigned k = 0U; k < 300U; k++) {
        (void)tire_step_q(&m, &locked, &out);
    }
    TH_CHECK((out.status & TIRE_STATUS_LOCKED_WHEEL) != 0U);
    TH_CHECK((out.status & TIRE_STATUS_SLIP_SATURATED) != 0U);
    TH_CHECK(out.slip_q30 == -0x40000000);
    /* a corrupted state is re-placed and flagged */
    m.y[3] = -5;
    TH_CHECK(tire_step_q(&m, &in, &out) == TIRE_OK);
    TH_CHECK((out.status & TIRE_STATUS_STATE_RESET) != 0U);
    TH_CHECK(tire_step_q(&m, &in, &out) == TIRE_OK);
    TH_CHECK((out.status & TIRE_STATUS_STATE_RESET) == 0U);
    /* a soil switch keeps the motion */
    TH_CHECK(tire_set_soil_q(&m, tire_soil_q_preset(TIRE_SOIL_CLAY_LOAM)) == TIRE_OK);
    TH_CHECK(tire_set_soil_q(&m, NULL) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_step_q(&m, &in, &out) == TIRE_OK);
    TH_CHECK((out.status & TIRE_STATUS_STATE_RESET) == 0U);
    /* so does a link switch; a link without eval leaves the model as it was */
    const tire_link_q_t none = {NULL, NULL};
    TH_CHECK(tire_set_link_q(&m, none) == TIRE_ERR_CONFIG);
    TH_CHECK(tire_set_link_q(NULL, m.link) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_set_link_q(&m, tire_link_lssvm_q(&tire_lssvm_default)) == TIRE_OK);
    TH_CHECK(tire_step_q(&m, &in, &out) == TIRE_OK);
    TH_CHECK((out.status & TIRE_STATUS_STATE_RESET) == 0U);
    TH_CHECK(out.vertical_force_q15 > 0);
}

/* The tick's bits: 2 links x 2 soils x 600 ticks of stepped inputs with
 * the node's refresh and input hold; the same on the host (float and double
 * builds, gcc and clang) and on the emulated targets. */
static void test_bits(void)
{
    uint32_t h = CHECKSUM_START;
    for (unsigned l = 0U; l < 2U; l++) {
        for (unsigned s = 0U; s < 2U; s++) {
            tire_config_q_t cfg;
            tire_config_default_q(&cfg);
            cfg.link = link_of(l);
            cfg.soil = *tire_soil_q_preset((s == 0U) ? TIRE_SOIL_LETE : TIRE_SOIL_CLAYEY_SOIL);
            cfg.refresh_us = 8000U;
            cfg.input_hold_us = 10000U;
            tire_model_q_t m;
            TH_CHECK(tire_init_q(&m, &cfg) == TIRE_OK);
            for (unsigned k = 0U; k < 600U; k++) {
                const double load = ((k / 10U) % 2U == 0U) ? 3000.0 : 5000.0;
                const double slip = (k < 300U) ? 0.15 : 0.35;
                tire_input_q_t in = rig_input(&m, (point_t){1.5, slip, load});
                tire_output_q_t out;
                (void)tire_step_q(&m, &in, &out);
                const int32_t words[8] = {out.drawbar_pull_q15, out.vertical_force_q15, out.wheel_torque_q15,
                                          out.motion_resistance_q15, out.rolling_resistance_torque_q15,
                                          out.sinkage_q27, out.slip_q30, (int32_t)out.status};
                h = checksum_words(h, words, 8U);
            }
        }
    }
    printf("     tire_step_q checksum %08x over 2 links x 2 soils x 600 ticks\n", (unsigned)h);
    TH_CHECK(h == 0xd45f2e1fU); /* the step with the default vertical theta (tire.h) and standard gravity (tire_state.h) */
}

/* The hard steps and lift-off of both integer links at 1-10 ms are in the
 * float tick's stability matrix (tests/test_model.c, tools/lib/rig.c).
 * TESTS_FIXED_ONLY (the Cortex-M0 image, tests/main.c): the case that runs
 * the real-valued tick (soft double there) is left to the host and the M4F;
 * the bits are pinned everywhere. */
void suite_model_q(void)
{
    th_run("model_q: tire_mul_q equals the 64-bit product", test_products);
    th_run("model_q: configuration and input checks, status bits, fallback, reset", test_checks);
#if !TESTS_FIXED_ONLY
    th_run("model_q: steady states against the real-valued tick", test_steady_states);
#endif
    th_run("model_q: the tick's bits", test_bits);
}
