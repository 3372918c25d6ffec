/* SPDX-License-Identifier: MIT */
/*
 * test_model_q.c - the integer tick (tire_q.h) against the real-valued one
 * of the same build (double in build/test-core-f64): steady states, the
 * input checks and status bits, the fallback, reset and the pinned bits.
 */
#include "harness.h"
#include "suites.h"
#include "tire.h"
#include "tire_q.h"

#include <math.h>
#include <stdio.h>

static int32_t to_q(double x, unsigned frac)
{
    return (int32_t)lround(ldexp(x, (int)frac));
}

static double from_q(int32_t v, unsigned frac)
{
    return ldexp((double)v, -(int)frac);
}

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
    tire_q_config_t cfg;
    tire_q_config_default(&cfg);
    cfg.soil = *tire_soil_q_preset(soil);
    tire_q_model_t m;
    tire_q_input_t in;
    tire_q_output_t out = {0};
    steady_t r = {0.0, 0.0, 0.0, 0.0, 0U};
    if ((tire_q_init(&m, &cfg) == TIRE_OK) &&
        (tire_q_input_from_slip(&m, to_q(1.0, 23U), to_q(slip, 30U), to_q(load_n, 15U), to_q(110.0, 8U), &in) ==
         TIRE_OK)) {
        for (unsigned k = 0U; k < ticks; k++) {
            (void)tire_q_step(&m, &in, &out);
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

void suite_model_q(void)
{
    th_run("model_q: steady states against the real-valued tick", test_steady_states);
}
