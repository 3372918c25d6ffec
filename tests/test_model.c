/* SPDX-License-Identifier: MIT */
/* The stepped model: steady state against the double tiny-step reference and
 * the rigid-wheel equilibrium, stability at 1/2/5 ms, the paper's trends,
 * and every bad-input case of docs/errors.md "What the core does with bad input". */
#include "harness.h"
#include "rig.h"
#include "suites.h"
#include "tire_lssvm.h"
#include "tire_q.h"
#include "math/tire_math.h"
#include "tire_reference.h"

#include <math.h>
#include <stdio.h>

static const double ticks_s[] = {0.001, 0.002, 0.005};

/* Relative error with a floor of 1 % of the vertical force (forces) or of
 * R times it (torques): drawbar pull and torque cross zero on some soils. */
static double rel_err(double got, double want, double floor)
{
    return fabs(got - want) / fmax(fabs(want), floor);
}

static void test_reference_steady_state(void)
{
    const size_t n = sizeof tire_ref_steady / sizeof tire_ref_steady[0];
    double worst = 0.0;
    for (unsigned t = 0; t < 3; t++) {
        tire_config_t cfg;
        tire_config_default(&cfg);
        cfg.tick_s = (tire_real_t)ticks_s[t];
        cfg.refresh_s = TIRE_REFRESH_NODE_S; /* the node's step: its fixed point is the exact steady state too */
        for (size_t i = 0; i < n; i++) {
            const tire_ref_steady_t *ref = &tire_ref_steady[i];
            cfg.soil = *tire_soil_preset((tire_soil_id_t)ref->soil);
            const rig_point_t from = {TIRE_R(TIRE_REF_SPEED_MPS), TIRE_R(0.0), TIRE_R(TIRE_REF_FROM_LOAD_N),
                                      TIRE_R(TIRE_REF_PRESSURE_KPA)};
            const rig_point_t to = {TIRE_R(TIRE_REF_SPEED_MPS), (tire_real_t)ref->slip, (tire_real_t)ref->load_n,
                                    TIRE_R(TIRE_REF_PRESSURE_KPA)};
            rig_result_t r;
            const wheel_config_t wc = wheel_config_float(&cfg);
            TH_CHECK(rig_step_response(&wc, &from, &to, TIRE_R(TIRE_REF_HOLD_S), &r) == TIRE_OK);
            const tire_output_t *o = &r.final;
            const double fz_floor = 0.01 * ref->vertical_force_n;
            const double e[5] = {
                rel_err((double)o->sinkage_m, ref->sinkage_m, 0.0),
                rel_err((double)o->drawbar_pull_n, ref->drawbar_pull_n, fz_floor),
                rel_err((double)o->wheel_torque_nm, ref->wheel_torque_nm, fz_floor * 0.35785),
                rel_err((double)o->motion_resistance_n, ref->motion_resistance_n, 0.0),
                rel_err((double)o->vertical_force_n, ref->vertical_force_n, 0.0),
            };
            for (unsigned k = 0; k < 5; k++) {
                if (!(e[k] <= 1e-4)) {
                    printf("  tick %g ms soil %d load %g slip %g: output %u off by %.3g\n", ticks_s[t] * 1e3,
                           ref->soil, ref->load_n, ref->slip, k, e[k]);
                }
                TH_CHECK(e[k] <= 1e-4);
                worst = fmax(worst, e[k]);
            }
        }
    }
    printf("     steady state vs double 0.05 ms reference: worst %.2e at 1/2/5 ms (%u points each)\n", worst,
           (unsigned)n);
}

/* At steady state the ring must sit where the rigid wheel carries the same
 * vertical force at the same slip. */
static void test_rigid_wheel_equilibrium(void)
{
    double worst = 0.0;
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        for (unsigned t = 0; t < 3; t++) {
            tire_config_t cfg;
            tire_config_default(&cfg);
            cfg.tick_s = (tire_real_t)ticks_s[t];
            cfg.refresh_s = TIRE_REFRESH_NODE_S;
            cfg.soil = *tire_soil_preset((tire_soil_id_t)id);
            const rig_point_t from = {TIRE_R(1.0), TIRE_R(0.0), TIRE_R(6000.0), TIRE_R(110.0)};
            const rig_point_t to = {TIRE_R(1.0), TIRE_R(0.3), TIRE_R(3000.0), TIRE_R(110.0)};
            rig_result_t r;
            const wheel_config_t wc = wheel_config_float(&cfg);
            TH_CHECK(rig_step_response(&wc, &from, &to, TIRE_R(4.0), &r) == TIRE_OK);
            tire_output_t eq;
            TH_CHECK(tire_rigid_equilibrium(&cfg.wheel, &cfg.soil, r.final.vertical_force_n, r.final.slip, &eq) ==
                     TIRE_OK);
            const double floor = 0.01 * (double)eq.vertical_force_n;
            const double e[3] = {rel_err((double)r.final.sinkage_m, (double)eq.sinkage_m, 0.0),
                                 rel_err((double)r.final.drawbar_pull_n, (double)eq.drawbar_pull_n, floor),
                                 rel_err((double)r.final.wheel_torque_nm, (double)eq.wheel_torque_nm, floor * 0.35785)};
            for (unsigned k = 0; k < 3; k++) {
                TH_CHECK(e[k] <= 0.01);
                worst = fmax(worst, e[k]);
            }
            /* Vertical force = axle load + wheel weight (12.8 kg). */
            TH_REL(r.final.vertical_force_n, 3000.0 + (12.8 * 9.80665), 1e-3);
        }
    }
    printf("     steady state vs quasi-static rigid wheel: worst %.2e\n", worst);
}

static bool output_finite(const tire_output_t *o)
{
    return tire_isfinite(o->drawbar_pull_n) && tire_isfinite(o->vertical_force_n) && tire_isfinite(o->wheel_torque_nm) &&
           tire_isfinite(o->motion_resistance_n) && tire_isfinite(o->rolling_resistance_torque_nm) &&
           tire_isfinite(o->sinkage_m) && tire_isfinite(o->slip);
}

/* Hard steps (inputs that jump in one tick) at 1, 2, 5 and 10 ms, on every
 * soil and every link, the float and the integer tick, with the step matrix refreshed every 8 ms: load 2 -> 8
 * kN with slip 0 -> 0.5, a slip step from 0.3 to -0.3 (braking), a load drop
 * 8 kN -> 0, crawling speed, a speed and load step at 5 -> 10 m/s, and a
 * lift-off (the ring's bottom put 2 cm above the surface at rest at 4 kN,
 * then let fall). Bounded, no state reset, settled (forces move by less than 1e-3 over
 * the last 10 % of 4 s), and at the slip and vertical force asked for. */
static void test_stability(void)
{
    static const rig_point_t steps[][2] = {
        {{TIRE_R(1.0), TIRE_R(0.0), TIRE_R(2000.0), TIRE_R(110.0)}, {TIRE_R(1.0), TIRE_R(0.5), TIRE_R(8000.0), TIRE_R(110.0)}},
        {{TIRE_R(1.0), TIRE_R(0.3), TIRE_R(8000.0), TIRE_R(110.0)}, {TIRE_R(1.0), TIRE_R(-0.3), TIRE_R(8000.0), TIRE_R(110.0)}},
        {{TIRE_R(1.0), TIRE_R(0.2), TIRE_R(8000.0), TIRE_R(110.0)}, {TIRE_R(1.0), TIRE_R(0.2), TIRE_R(0.0), TIRE_R(110.0)}},
        {{TIRE_R(0.05), TIRE_R(0.2), TIRE_R(4000.0), TIRE_R(110.0)}, {TIRE_R(0.1), TIRE_R(0.4), TIRE_R(4000.0), TIRE_R(110.0)}},
        {{TIRE_R(5.0), TIRE_R(0.1), TIRE_R(4000.0), TIRE_R(110.0)}, {TIRE_R(10.0), TIRE_R(0.6), TIRE_R(8000.0), TIRE_R(110.0)}},
    };
    const unsigned n_steps = sizeof steps / sizeof steps[0];
    static const rig_point_t rest = {TIRE_R(1.0), TIRE_R(0.2), TIRE_R(4000.0), TIRE_R(110.0)};
    unsigned cases = 0;
    unsigned flagged = 0; /* LSSVM cases out of the map's envelope during the transient */
    tire_config_t cfg;
    tire_config_default(&cfg);
    TH_CHECK(rig_stability_matrix(&cfg, RIG_LINKS, steps, n_steps, &rest, &cases, &flagged) == 0U);
    printf("     %u cases (3 float and 2 integer links x 5 soils x 4 ticks x %u steps), none reset; %u of the LSSVM cases left the "
           "map's envelope during the transient\n",
           cases, n_steps + 1U, flagged);
}

/* The refresh schedule: period = refresh_s / tick rounded (at least 1),
 * the wheels of a node at evenly spread phases, so that at most one of four
 * refreshes on a tick and each refreshes once a period (a scheduled refresh
 * is due when countdown is 0 before the tick). */
static void test_refresh_schedule(void)
{
    static const struct {
        double tick_s, refresh_s;
        unsigned period;
    } cases[] = {{0.001, 0.008, 8U}, {0.002, 0.008, 4U}, {0.005, 0.008, 2U}, {0.01, 0.008, 1U}, {0.001, 0.0, 1U}};
    for (unsigned c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        tire_model_t m[4];
        tire_input_t in;
        tire_config_t cfg;
        tire_config_default(&cfg);
        cfg.tick_s = (tire_real_t)cases[c].tick_s;
        cfg.refresh_s = (tire_real_t)cases[c].refresh_s;
        cfg.stagger_count = 4U;
        for (unsigned w = 0; w < 4U; w++) {
            cfg.stagger_index = (uint8_t)w;
            TH_CHECK(tire_init(&m[w], &cfg) == TIRE_OK);
            TH_CHECK(m[w].step.period == cases[c].period);
        }
        TH_CHECK(tire_input_from_slip(&m[0], TIRE_R(1.0), TIRE_R(0.2), TIRE_R(4000.0), TIRE_R(110.0), &in) == TIRE_OK);
        unsigned most = 0;
        unsigned each[4] = {0, 0, 0, 0};
        const unsigned ticks = 8U * cases[c].period;
        for (unsigned k = 0; k < ticks; k++) {
            unsigned due = 0;
            for (unsigned w = 0; w < 4U; w++) {
                if (m[w].step.countdown == 0U) {
                    due++;
                    each[w]++;
                }
                tire_output_t o;
                TH_CHECK(tire_step(&m[w], &in, &o) == TIRE_OK);
            }
            most = (due > most) ? due : most;
        }
        TH_CHECK(most == ((cases[c].period >= 4U) ? 1U : (4U / cases[c].period)));
        for (unsigned w = 0; w < 4U; w++) {
            TH_CHECK(each[w] == ticks / cases[c].period);
        }
    }
    /* the stagger outside its range is a configuration error */
    tire_config_t bad;
    tire_model_t m;
    tire_config_default(&bad);
    bad.stagger_index = 4U;
    bad.stagger_count = 4U;
    TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
    tire_config_default(&bad);
    bad.stagger_count = 0U;
    TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
    tire_config_default(&bad);
    bad.refresh_s = TIRE_R(-1.0);
    TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
}

/* The input hold: with input_hold_s = 10 ms at 1 ms a load step is the
 * linear ramp of the load over 10 ticks (tick i of the ramp uses the value
 * at its end, (i + 1) / 10 of the way), to the bit; a new step during a ramp
 * starts from where the ramp stood; input_hold_s = 0 uses each input as it
 * arrives. */
static void test_input_hold(void)
{
    tire_config_t held_cfg;
    tire_config_default(&held_cfg);
    held_cfg.input_hold_s = TIRE_R(0.01);
    tire_config_t plain_cfg;
    tire_config_default(&plain_cfg);
    tire_model_t held;
    tire_model_t plain;
    TH_CHECK(tire_init(&held, &held_cfg) == TIRE_OK);
    TH_CHECK(tire_init(&plain, &plain_cfg) == TIRE_OK);
    TH_CHECK(held.hold.ticks == 10U);
    TH_CHECK(plain.hold.ticks == 1U);
    tire_input_t in;
    TH_CHECK(tire_input_from_slip(&held, TIRE_R(1.0), TIRE_R(0.2), TIRE_R(2000.0), TIRE_R(110.0), &in) == TIRE_OK);
    unsigned differ = 0;
    tire_real_t from = TIRE_R(2000.0);
    for (unsigned k = 0; k < 60U; k++) {
        /* the frames: 2 kN, then 6 kN from tick 5, then 3 kN from tick 10 (mid-ramp) */
        const tire_real_t frame = (k < 5U) ? TIRE_R(2000.0) : ((k < 10U) ? TIRE_R(6000.0) : TIRE_R(3000.0));
        tire_real_t ramp = frame;
        if ((k >= 5U) && (k < 10U)) {
            ramp = from + ((frame - from) * ((tire_real_t)(k - 4U) / TIRE_R(10.0)));
        } else if (k >= 10U) {
            const tire_real_t stood = from + ((TIRE_R(6000.0) - from) * (TIRE_R(5.0) / TIRE_R(10.0)));
            const unsigned i = (k - 9U < 10U) ? (k - 9U) : 10U;
            ramp = stood + ((frame - stood) * ((tire_real_t)i / TIRE_R(10.0)));
        } else {
            /* before the first step */
        }
        tire_input_t a = in;
        tire_input_t b = in;
        a.load_n = frame;
        b.load_n = ramp;
        tire_output_t oa;
        tire_output_t ob;
        TH_CHECK(tire_step(&held, &a, &oa) == TIRE_OK);
        TH_CHECK(tire_step(&plain, &b, &ob) == TIRE_OK);
        differ += (oa.vertical_force_n < ob.vertical_force_n) || (oa.vertical_force_n > ob.vertical_force_n) ||
                  (oa.drawbar_pull_n < ob.drawbar_pull_n) || (oa.drawbar_pull_n > ob.drawbar_pull_n);
    }
    TH_CHECK(differ == 0U);
    /* no hold: the same inputs give the same outputs as the plain model fed the frames */
    TH_CHECK(tire_init(&plain, &plain_cfg) == TIRE_OK);
    tire_model_t twin;
    TH_CHECK(tire_init(&twin, &plain_cfg) == TIRE_OK);
    differ = 0;
    for (unsigned k = 0; k < 30U; k++) {
        tire_input_t a = in;
        a.load_n = (k < 5U) ? TIRE_R(2000.0) : TIRE_R(6000.0);
        tire_output_t oa;
        tire_output_t ob;
        TH_CHECK(tire_step(&plain, &a, &oa) == TIRE_OK);
        TH_CHECK(tire_step(&twin, &a, &ob) == TIRE_OK);
        differ += (oa.vertical_force_n < ob.vertical_force_n) || (oa.vertical_force_n > ob.vertical_force_n);
    }
    TH_CHECK(differ == 0U);
    tire_config_t bad = held_cfg;
    bad.input_hold_s = TIRE_R(2.0);
    TH_CHECK(tire_init(&held, &bad) == TIRE_ERR_CONFIG);
}

/* Peak transient of a load step stays physical: no overshoot beyond 50 %. */
static void test_transient_bounded(void)
{
    for (unsigned t = 0; t < 3; t++) {
        tire_config_t cfg;
        tire_config_default(&cfg);
        cfg.tick_s = (tire_real_t)ticks_s[t];
        tire_model_t m;
        tire_input_t in;
        tire_output_t o;
        TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
        TH_CHECK(tire_input_from_slip(&m, TIRE_R(1.0), TIRE_R(0.2), TIRE_R(2000.0), TIRE_R(110.0), &in) == TIRE_OK);
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
        in.load_n = TIRE_R(8000.0);
        double peak = 0.0;
        for (int k = 0; k < (int)(1.0 / ticks_s[t]); k++) {
            TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
            peak = fmax(peak, (double)o.vertical_force_n);
        }
        TH_CHECK(peak < 1.5 * 8125.5);
        TH_REL(o.vertical_force_n, 8125.5, 1e-3);
    }
}

typedef struct {
    double load_n, slip;
    tire_output_t out;
} sweep_point_t;

static void sweep(tire_soil_id_t soil, sweep_point_t *pts, unsigned n)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.soil = *tire_soil_preset(soil);
    for (unsigned i = 0; i < n; i++) {
        const rig_point_t p = {TIRE_R(1.0), (tire_real_t)pts[i].slip, (tire_real_t)pts[i].load_n, TIRE_R(110.0)};
        rig_result_t r;
        const wheel_config_t wc = wheel_config_float(&cfg);
        TH_CHECK(rig_step_response(&wc, &p, &p, TIRE_R(0.5), &r) == TIRE_OK);
        pts[i].out = r.final;
    }
}

/* Paper section 3.2: drawbar pull and torque rise with load; sinkage rises
 * with load with decreasing increments (Fig. 6-7); drawbar pull rises with
 * slip (Fig. 8). Torque, rolling resistance and sinkage rise with load on
 * every soil. Two soils depart from the rest for physical reasons (docs/design.md
 * "The paper's figures"): on dry sand the ring sinks 12+ cm at 8 kN and pull peaks near
 * s = 0.4; on clayey soil (n = 0.5, phi = 13 deg) sinkage grows almost
 * linearly with load and pull falls with load and beyond s = 0.3. */
static bool follows_paper_trends(int id)
{
    return (id != (int)TIRE_SOIL_DRY_SAND) && (id != (int)TIRE_SOIL_CLAYEY_SOIL);
}

static void test_paper_trends(void)
{
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        sweep_point_t by_load[7];
        for (unsigned i = 0; i < 7; i++) {
            by_load[i].load_n = 2000.0 + (1000.0 * i);
            by_load[i].slip = 0.2;
        }
        sweep((tire_soil_id_t)id, by_load, 7);
        for (unsigned i = 1; i < 7; i++) {
            if (follows_paper_trends(id)) {
                if (!TH_CHECK(by_load[i].out.drawbar_pull_n > by_load[i - 1].out.drawbar_pull_n)) {
                    printf("  soil %d load %g: pull %g\n", id, by_load[i].load_n, (double)by_load[i].out.drawbar_pull_n);
                }
            }
            TH_CHECK(by_load[i].out.wheel_torque_nm > by_load[i - 1].out.wheel_torque_nm);
            TH_CHECK(by_load[i].out.rolling_resistance_torque_nm > by_load[i - 1].out.rolling_resistance_torque_nm);
            TH_CHECK(by_load[i].out.sinkage_m > by_load[i - 1].out.sinkage_m);
            if ((i >= 2) && follows_paper_trends(id)) {
                const tire_real_t d1 = by_load[i - 1].out.sinkage_m - by_load[i - 2].out.sinkage_m;
                const tire_real_t d2 = by_load[i].out.sinkage_m - by_load[i - 1].out.sinkage_m;
                if (!TH_CHECK(d2 < d1)) {
                    printf("  soil %d load %g: sinkage increments %g then %g\n", id, by_load[i].load_n, (double)d1, (double)d2);
                }
            }
        }
        sweep_point_t by_slip[9];
        for (unsigned i = 0; i < 9; i++) {
            by_slip[i].load_n = 4000.0;
            by_slip[i].slip = -0.2 + (0.1 * i);
        }
        sweep((tire_soil_id_t)id, by_slip, 9);
        for (unsigned i = 1; (i < 9) && follows_paper_trends(id); i++) {
            if (!TH_CHECK(by_slip[i].out.drawbar_pull_n > by_slip[i - 1].out.drawbar_pull_n)) {
                printf("  soil %d slip %g: pull %g after %g\n", id, by_slip[i].slip, (double)by_slip[i].out.drawbar_pull_n,
                       (double)by_slip[i - 1].out.drawbar_pull_n);
            }
        }
    }
}

/* ------------------------------------------------------ bad input --- */

static tire_real_t nan_value(void)
{
    return tire_nan();
}

static tire_real_t inf_value(void)
{
    return tire_inf();
}

/* A model at steady state (LETE, 4 kN, s = 0.2) and its output. */
static void settled(tire_model_t *m, tire_input_t *in, tire_output_t *o)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    TH_CHECK(tire_init(m, &cfg) == TIRE_OK);
    TH_CHECK(tire_input_from_slip(m, TIRE_R(1.0), TIRE_R(0.2), TIRE_R(4000.0), TIRE_R(110.0), in) == TIRE_OK);
    for (int k = 0; k < 100; k++) {
        TH_CHECK(tire_step(m, in, o) == TIRE_OK);
    }
    TH_CHECK(o->status == 0U);
}

/* Each non-finite field is flagged and its last valid value held. */
static void test_nonfinite_inputs(void)
{
    for (unsigned field = 0; field < 5; field++) {
        for (unsigned kind = 0; kind < 2; kind++) {
            tire_model_t m;
            tire_input_t in;
            tire_output_t before;
            tire_output_t o;
            settled(&m, &in, &before);
            tire_input_t bad = in;
            const tire_real_t v = (kind == 0U) ? nan_value() : -inf_value();
            switch (field) {
            case 0: bad.ground_speed_mps = v; break;
            case 1: bad.wheel_speed_radps = v; break;
            case 2: bad.load_n = v; break;
            case 3: bad.pressure_kpa = v; break;
            default: bad.drive_torque_valid = true; bad.drive_torque_nm = v; break;
            }
            for (int k = 0; k < 50; k++) {
                TH_CHECK(tire_step(&m, &bad, &o) == TIRE_OK);
                TH_CHECK(output_finite(&o));
                TH_CHECK((o.status & TIRE_STATUS_INPUT_NONFINITE) != 0U);
            }
            TH_REL(o.drawbar_pull_n, (double)before.drawbar_pull_n, 1e-3);
            TH_REL(o.sinkage_m, (double)before.sinkage_m, 1e-3);
            /* and recovers when the input is good again */
            TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
            TH_CHECK(o.status == 0U);
        }
    }
}

static void test_range_inputs(void)
{
    tire_model_t m;
    tire_input_t in;
    tire_output_t o;
    /* Negative load: clamped to 0, the wheel carries its own weight. */
    settled(&m, &in, &o);
    in.load_n = TIRE_R(-5000.0);
    for (int k = 0; k < 2000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    }
    TH_CHECK((o.status & TIRE_STATUS_INPUT_RANGE) != 0U);
    TH_REL(o.vertical_force_n, 12.8 * 9.80665, 1e-2);
    /* Absurd speeds: clamped to 30 m/s and 100 rad/s, outputs finite. */
    settled(&m, &in, &o);
    in.ground_speed_mps = TIRE_R(1e6);
    in.wheel_speed_radps = TIRE_R(1e9);
    for (int k = 0; k < 2000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
        TH_CHECK(output_finite(&o));
    }
    TH_CHECK((o.status & TIRE_STATUS_INPUT_RANGE) != 0U);
    TH_REL(o.slip, 1.0 - (30.0 / (100.0 * 0.35785)), 1e-2);
    /* Reverse: not modelled, clamped to standstill and flagged. */
    settled(&m, &in, &o);
    in.ground_speed_mps = TIRE_R(-2.0);
    in.wheel_speed_radps = TIRE_R(-5.0);
    for (int k = 0; k < 100; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    }
    TH_CHECK((o.status & (TIRE_STATUS_INPUT_RANGE | TIRE_STATUS_STANDSTILL)) ==
             (TIRE_STATUS_INPUT_RANGE | TIRE_STATUS_STANDSTILL));
    TH_CHECK(output_finite(&o));
    /* Huge load: clamped to 60 kN; the sinkage stays within the radius. */
    settled(&m, &in, &o);
    in.load_n = TIRE_R(1e12);
    for (int k = 0; k < 3000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
        TH_CHECK(output_finite(&o) && (o.sinkage_m <= TIRE_R(0.35785)));
    }
    TH_CHECK((o.status & TIRE_STATUS_INPUT_RANGE) != 0U);
}

static void test_locked_and_standstill(void)
{
    tire_model_t m;
    tire_input_t in;
    tire_output_t o;
    /* Locked wheel, moving: skid at slip -1, pull resists motion. */
    settled(&m, &in, &o);
    in.wheel_speed_radps = TIRE_R(0.0);
    for (int k = 0; k < 3000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
        TH_CHECK(output_finite(&o));
    }
    TH_CHECK((o.status & TIRE_STATUS_LOCKED_WHEEL) != 0U);
    TH_CHECK((o.status & TIRE_STATUS_SLIP_SATURATED) != 0U);
    TH_NEAR(o.slip, -1.0, 1e-3);
    TH_CHECK(o.drawbar_pull_n < TIRE_R(-1000.0));
    /* Standstill: slip regularised to 0, the wheel stands in its rut. */
    settled(&m, &in, &o);
    in.wheel_speed_radps = TIRE_R(0.0);
    in.ground_speed_mps = TIRE_R(0.0);
    for (int k = 0; k < 3000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
        TH_CHECK(output_finite(&o));
    }
    TH_CHECK((o.status & TIRE_STATUS_STANDSTILL) != 0U);
    /* The ring's residual spin creeps out against the regularised soil shear
     * (time constant ~1 s, docs/design.md "Conventions and units"): small after 3 s. */
    TH_NEAR(o.slip, 0.0, 0.02);
    TH_REL(o.vertical_force_n, 4000.0 + (12.8 * 9.80665), 1e-3);
    /* Starting from standstill with a spinning wheel: finite, recovers. */
    in.wheel_speed_radps = TIRE_R(3.0);
    for (int k = 0; k < 3000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
        TH_CHECK(output_finite(&o));
    }
    TH_NEAR(o.slip, 1.0, 1e-3);
}

/* Ring lifted off the soil: zero soil forces, the wheel falls back. */
static void test_liftoff(void)
{
    tire_model_t m;
    tire_input_t in;
    tire_output_t o;
    settled(&m, &in, &o);
    m.y[3] += TIRE_R(0.05); /* ring 5 cm higher: above the surface */
    TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    TH_CHECK((o.status & TIRE_STATUS_LIFTOFF) != 0U);
    TH_NEAR(o.vertical_force_n, 0.0, 0.0);
    TH_NEAR(o.drawbar_pull_n, 0.0, 0.0);
    TH_NEAR(o.wheel_torque_nm, 0.0, 0.0);
    TH_NEAR(o.sinkage_m, 0.0, 0.0);
    for (int k = 0; k < 3000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    }
    TH_CHECK((o.status & TIRE_STATUS_LIFTOFF) == 0U);
    TH_REL(o.vertical_force_n, 4125.5, 1e-3);
}

/* A corrupted state is detected, re-placed at equilibrium, and flagged. */
static void test_state_reset(void)
{
    tire_model_t m;
    tire_input_t in;
    tire_output_t before;
    tire_output_t o;
    settled(&m, &in, &before);
    m.y[1] = nan_value();
    TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    TH_CHECK((o.status & TIRE_STATUS_STATE_RESET) != 0U);
    TH_CHECK(output_finite(&o));
    TH_REL(o.drawbar_pull_n, (double)before.drawbar_pull_n, 1e-3);
    TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    TH_CHECK(o.status == 0U);
}

/* Wheel speed lost with drive torque present: the rim spin follows the torque. */
static void test_torque_fallback(void)
{
    tire_model_t m;
    tire_input_t in;
    tire_output_t o;
    settled(&m, &in, &o);
    in.drive_torque_valid = true;
    in.drive_torque_nm = o.wheel_torque_nm; /* the torque that holds s = 0.2 */
    in.wheel_speed_radps = nan_value();
    for (int k = 0; k < 1000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
        TH_CHECK(output_finite(&o));
    }
    TH_CHECK((o.status & TIRE_STATUS_FALLBACK) != 0U);
    TH_NEAR(o.slip, 0.2, 2e-3);
    in.drive_torque_nm = TIRE_R(100.0); /* less torque: less slip */
    for (int k = 0; k < 3000; k++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    }
    TH_CHECK(o.slip < TIRE_R(0.05));
    TH_REL(o.wheel_torque_nm, 100.0, 1e-2);
}

static int8_t failing_link(const void *context, const tire_link_state_t *state, bool with_jacobian,
                           tire_link_result_t *result)
{
    (void)context;
    (void)state;
    (void)with_jacobian;
    (void)result;
    return TIRE_ERR_LINK;
}

static int8_t nan_link(const void *context, const tire_link_state_t *state, bool with_jacobian,
                       tire_link_result_t *result)
{
    const int8_t rc = tire_link_linear(&tire_link_table1).eval(&tire_link_table1, state, with_jacobian, result);
    (void)context;
    result->force[0] = nan_value();
    return rc;
}

static void test_api_errors(void)
{
    tire_config_t cfg;
    tire_model_t m;
    tire_input_t in = {TIRE_R(1.0), TIRE_R(3.0), TIRE_R(4000.0), TIRE_R(110.0), TIRE_R(0.0), false};
    tire_output_t o;
    tire_config_default(&cfg);
    TH_CHECK(tire_init(NULL, &cfg) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_init(&m, NULL) == TIRE_ERR_ARGUMENT);
    m.magic = 0U;
    TH_CHECK(tire_step(&m, &in, &o) == TIRE_ERR_ARGUMENT); /* never initialised */
    TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
    TH_CHECK(tire_step(&m, NULL, &o) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_step(&m, &in, NULL) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_input_from_slip(&m, TIRE_R(1.0), TIRE_R(1.0), TIRE_R(4000.0), TIRE_R(110.0), &in) ==
             TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_input_from_slip(&m, nan_value(), TIRE_R(0.1), TIRE_R(4000.0), TIRE_R(110.0), &in) ==
             TIRE_ERR_ARGUMENT);
    tire_config_t bad = cfg;
    bad.tick_s = TIRE_R(0.1);
    TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
    TH_CHECK(tire_step(&m, &in, &o) == TIRE_ERR_ARGUMENT); /* a rejected init leaves it unusable */
    bad = cfg;
    bad.wheel.ring_mass_kg = TIRE_R(-1.0);
    TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
    bad = cfg;
    bad.link.eval = NULL;
    TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
    bad = cfg;
    bad.soil.k_phi = TIRE_R(-1e6); /* k = k_c / b + k_phi < 0 */
    bad.soil.k_c = TIRE_R(0.0);
    TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
    TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
    TH_CHECK(tire_set_soil(&m, &bad.soil) == TIRE_ERR_CONFIG);
    TH_CHECK(tire_set_soil(&m, tire_soil_preset(TIRE_SOIL_CLAY_LOAM)) == TIRE_OK);
    /* A failing link: error code, defined zero output, usable afterwards. */
    const tire_link_t failing = {failing_link, NULL};
    TH_CHECK(tire_set_link(&m, failing) == TIRE_OK);
    TH_CHECK(tire_step(&m, &in, &o) == TIRE_ERR_LINK);
    TH_CHECK(output_finite(&o) && (o.status & TIRE_STATUS_STATE_RESET) != 0U);
    const tire_link_t nan_forces = {nan_link, NULL};
    TH_CHECK(tire_set_link(&m, nan_forces) == TIRE_OK);
    TH_CHECK(tire_step(&m, &in, &o) != TIRE_OK);
    TH_CHECK(output_finite(&o));
    TH_CHECK(tire_set_link(&m, tire_link_linear(&tire_link_table1)) == TIRE_OK);
    TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    TH_CHECK(output_finite(&o) && (o.status == 0U));
}

/* One bad field of the default configuration, by its TIRE_CONFIG_* name;
 * variant picks one of the ways it can be bad. */
static void spoil_field(tire_config_t *cfg, int8_t field, unsigned variant)
{
    const bool second = (variant % 2U) == 1U;
    switch (field) {
    case TIRE_CONFIG_WHEEL:
        if (second) {
            cfg->wheel.width_m = nan_value();
        } else {
            cfg->wheel.radius_m = TIRE_R(5.0);
        }
        break;
    case TIRE_CONFIG_SOIL:
        if (second) {
            cfg->soil.k_c = TIRE_R(0.0);
            cfg->soil.k_phi = TIRE_R(-1e6); /* k = k_c / b + k_phi < 0 */
        } else {
            cfg->soil.exponent_n = nan_value();
        }
        break;
    case TIRE_CONFIG_LINK:
        cfg->link.eval = NULL;
        break;
    case TIRE_CONFIG_TICK:
        cfg->tick_s = second ? TIRE_R(0.1) : TIRE_R(1e-6);
        break;
    case TIRE_CONFIG_REFRESH:
        cfg->refresh_s = second ? TIRE_R(-0.001) : TIRE_R(61.0);
        break;
    case TIRE_CONFIG_STAGGER:
        if (second) {
            cfg->stagger_count = 0U;
            cfg->stagger_index = 0U;
        } else {
            cfg->stagger_count = 4U;
            cfg->stagger_index = 4U;
        }
        break;
    case TIRE_CONFIG_INPUT_HOLD:
        cfg->input_hold_s = second ? tire_inf() : TIRE_R(1.5);
        break;
    case TIRE_CONFIG_CONTACT:
        cfg->contact = (uint8_t)(TIRE_CONTACT_FLEXIBLE + 1);
        break;
    case TIRE_CONFIG_CARCASS_PRESSURE:
        cfg->carcass_pressure_kpa = second ? TIRE_R(501.0) : TIRE_R(-1.0);
        break;
    case TIRE_CONFIG_STEP_THETA:
        cfg->step_theta_num = second ? (uint8_t)((1U << TIRE_STEP_THETA_SHIFT) + 1U) : (uint8_t)(TIRE_STEP_THETA_MIN_NUM - 1U);
        break;
    default:
        break;
    }
}

/* tire_config_check (issue 28): each bad field named, the first of two bad
 * ones, TIRE_OK for good configurations, and tire_init agreeing with it. */
static void test_config_check(void)
{
    tire_config_t cfg;
    tire_model_t m;
    tire_input_t in;
    tire_config_default(&cfg);
    TH_CHECK(tire_config_check(NULL) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_config_check(&cfg) == TIRE_OK);
    TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
    /* Good configurations off the default: the node's, the flexible contact, limits. */
    tire_config_t good = cfg;
    good.tick_s = TIRE_R(0.001) * TIRE_R(10.0);
    good.refresh_s = TIRE_REFRESH_NODE_S;
    good.stagger_index = 3U;
    good.stagger_count = 4U;
    good.input_hold_s = TIRE_R(1.0);
    good.contact = (uint8_t)TIRE_CONTACT_FLEXIBLE;
    good.carcass_pressure_kpa = TIRE_R(500.0);
    good.step_theta_num = (uint8_t)TIRE_STEP_THETA_MIN_NUM;
    good.soil = *tire_soil_preset(TIRE_SOIL_CLAY_LOAM);
    TH_CHECK(tire_config_check(&good) == TIRE_OK);
    TH_CHECK(tire_init(&m, &good) == TIRE_OK);
    for (int8_t field = TIRE_CONFIG_WHEEL; field <= TIRE_CONFIG_STEP_THETA; field++) {
        for (unsigned variant = 0U; variant < 2U; variant++) {
            tire_config_t bad = cfg;
            spoil_field(&bad, field, variant);
            const int8_t got = tire_config_check(&bad);
            if (!TH_CHECK(got == field)) {
                printf("  field %d variant %u: tire_config_check gave %d\n", field, variant, got);
            }
            TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
            TH_CHECK(tire_input_from_slip(&m, TIRE_R(1.0), TIRE_R(0.1), TIRE_R(4000.0), TIRE_R(110.0), &in) ==
                     TIRE_ERR_ARGUMENT); /* rejected as by any TIRE_ERR_CONFIG */
            /* With every later field bad too, the first is still the one named. */
            for (int8_t later = (int8_t)(field + 1); later <= TIRE_CONFIG_STEP_THETA; later++) {
                spoil_field(&bad, later, variant);
            }
            TH_CHECK(tire_config_check(&bad) == field);
            TH_CHECK(tire_init(&m, &bad) == TIRE_ERR_CONFIG);
        }
    }
    /* A tick that rounds past its limit by an ulp is a good one for both. */
    good = cfg;
    good.tick_s = TIRE_R(0.01) * (TIRE_R(1.0) + TIRE_R(1e-7));
    TH_CHECK((tire_config_check(&good) == TIRE_OK) == (tire_init(&m, &good) == TIRE_OK));
    TH_CHECK(tire_config_check(&good) == TIRE_OK);
}

/* The step's vertical theta (tire.h TIRE_STEP_THETA_*): the default, the
 * accepted range on both ticks, theta = 1 above TIRE_STEP_THETA_TICK_MAX_US,
 * and the same steady state whatever theta is (the step's fixed point). */
static void test_step_theta(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    TH_CHECK(cfg.step_theta_num == TIRE_STEP_THETA_NUM);
    tire_config_q_t qc;
    tire_config_default_q(&qc);
    TH_CHECK(qc.step_theta_num == TIRE_STEP_THETA_NUM);
    static tire_model_q_t qm;
    tire_model_t m;
    static const struct {
        uint8_t num;
        int8_t rc;
    } cases[] = {{0U, TIRE_ERR_CONFIG}, {TIRE_STEP_THETA_MIN_NUM - 1U, TIRE_ERR_CONFIG}, {TIRE_STEP_THETA_MIN_NUM, TIRE_OK},
                 {16U, TIRE_OK}, {17U, TIRE_ERR_CONFIG}, {255U, TIRE_ERR_CONFIG}};
    for (unsigned k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        cfg.step_theta_num = cases[k].num;
        qc.step_theta_num = cases[k].num;
        TH_CHECK(tire_init(&m, &cfg) == cases[k].rc);
        TH_CHECK(tire_init_q(&qm, &qc) == cases[k].rc);
    }
    tire_config_default(&cfg);
    cfg.tick_s = TIRE_R(0.002);
    TH_CHECK(tire_init(&m, &cfg) == TIRE_OK && m.step.theta_num == TIRE_STEP_THETA_NUM);
    cfg.tick_s = TIRE_R(0.005);
    TH_CHECK(tire_init(&m, &cfg) == TIRE_OK && m.step.theta_num == 16U);
    tire_config_default_q(&qc);
    qc.tick_us = TIRE_STEP_THETA_TICK_MAX_US;
    TH_CHECK(tire_init_q(&qm, &qc) == TIRE_OK && qm.step.theta_num == TIRE_STEP_THETA_NUM);
    qc.tick_us = TIRE_STEP_THETA_TICK_MAX_US + 1U;
    TH_CHECK(tire_init_q(&qm, &qc) == TIRE_OK && qm.step.theta_num == 16U);
    tire_output_t out[2];
    for (unsigned k = 0; k < 2U; k++) {
        tire_config_default(&cfg);
        cfg.tick_s = TIRE_R(0.002);
        cfg.refresh_s = TIRE_REFRESH_NODE_S;
        cfg.step_theta_num = (k == 0U) ? (uint8_t)TIRE_STEP_THETA_NUM : 16U;
        TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
        tire_input_t in;
        TH_CHECK(tire_input_from_slip(&m, TIRE_R(1.5), TIRE_R(0.2), TIRE_R(2000.0), TIRE_R(110.0), &in) == TIRE_OK);
        (void)tire_step(&m, &in, &out[k]);
        TH_CHECK(tire_input_from_slip(&m, TIRE_R(1.5), TIRE_R(0.25), TIRE_R(5000.0), TIRE_R(110.0), &in) == TIRE_OK);
        for (unsigned t = 0; t < 2000U; t++) {
            TH_CHECK(tire_step(&m, &in, &out[k]) == TIRE_OK);
        }
    }
    TH_REL(out[0].vertical_force_n, out[1].vertical_force_n, 1e-4);
    TH_NEAR(out[0].drawbar_pull_n, out[1].drawbar_pull_n, 1e-4 * (double)out[1].vertical_force_n);
    TH_REL(out[0].wheel_torque_nm, out[1].wheel_torque_nm, 1e-4);
}

/* Random inputs, NaN/Inf/huge/denormal included, random tick: never a
 * non-finite output or a negative code. xorshift32: same on every target. */
static uint32_t rng_state = 0x12345678U;
static uint32_t rng(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}

static tire_real_t random_input(tire_real_t typical)
{
    const uint32_t pick = rng() % 16U;
    const tire_real_t u = (tire_real_t)(rng() % 100000U) / TIRE_R(100000.0);
    tire_real_t v = typical * u * TIRE_R(2.0);
    if (pick == 0U) {
        v = nan_value();
    } else if (pick == 1U) {
        v = inf_value();
    } else if (pick == 2U) {
        v = -inf_value();
    } else if (pick == 3U) {
        v = TIRE_R(-1e30) * u;
    } else if (pick == 4U) {
        v = TIRE_R(1e-40);
    } else if (pick == 5U) {
        v = TIRE_R(0.0);
    } else {
        /* typical value */
    }
    return v;
}

static void test_random_inputs(void)
{
    static const double ticks[] = {0.0001, 0.001, 0.002, 0.005, 0.01};
    unsigned bad_outputs = 0;
    for (unsigned t = 0; t < 5; t++) {
        tire_config_t cfg;
        tire_config_default(&cfg);
        cfg.tick_s = (tire_real_t)ticks[t];
        cfg.soil = *tire_soil_preset((tire_soil_id_t)(t % (unsigned)TIRE_SOIL_COUNT));
        tire_model_t m;
        TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
        for (int k = 0; k < 4000; k++) {
            tire_input_t in;
            in.ground_speed_mps = random_input(TIRE_R(3.0));
            in.wheel_speed_radps = random_input(TIRE_R(10.0));
            in.load_n = random_input(TIRE_R(5000.0));
            in.pressure_kpa = random_input(TIRE_R(110.0));
            in.drive_torque_nm = random_input(TIRE_R(1000.0));
            in.drive_torque_valid = (rng() % 2U) == 0U;
            tire_output_t o;
            const int8_t rc = tire_step(&m, &in, &o);
            if ((rc != TIRE_OK) || !output_finite(&o)) {
                bad_outputs++;
            }
        }
    }
    TH_CHECK(bad_outputs == 0U);
}

static void test_linear_link(void)
{
    const tire_link_t link = tire_link_linear(&tire_link_table1);
    const tire_link_state_t st = {{TIRE_R(0.001), TIRE_R(0.01), TIRE_R(-0.02)}, {TIRE_R(0.1), TIRE_R(-0.2), TIRE_R(0.3)}, TIRE_R(110.0)};
    tire_link_result_t r;
    TH_CHECK(link.eval(link.context, &st, true, &r) == TIRE_OK);
    TH_REL(r.force[0], 2.86e5 * 0.001 + 1.4e4 * 0.1, 1e-6);
    TH_REL(r.force[1], 2.51e5 * 0.01 - 1.26e4 * 0.2, 1e-5);
    TH_REL(r.force[2], -3.49e4 * 0.02 + 1.73e3 * 0.3, 1e-6);
    TH_REL(r.d_dq[1][1], 2.51e5, 1e-7);
    TH_NEAR(r.d_dq[0][1], 0.0, 0.0);
    TH_REL(r.d_du[2][2], 1.73e3, 1e-7);
    TH_CHECK(link.eval(NULL, &st, true, &r) == TIRE_ERR_ARGUMENT);
}

void suite_model(void)
{
    th_run("model: steady state within 1e-4 of the double tiny-step reference at 1/2/5 ms",
           test_reference_steady_state);
    th_run("model: steady state within 1 % of the rigid-wheel equilibrium", test_rigid_wheel_equilibrium);
    th_run("model: hard steps and lift-off stable and settling at 1/2/5/10 ms, every soil and link", test_stability);
    th_run("model: refresh schedule: period, staggered phases, one refresh per tick on 4 wheels", test_refresh_schedule);
    th_run("model: input hold ramps a step in over the input cycle", test_input_hold);
    th_run("model: load-step transient bounded", test_transient_bounded);
    th_run("model: paper trends vs load and slip", test_paper_trends);
    th_run("model: NaN/Inf inputs flagged, last valid value held", test_nonfinite_inputs);
    th_run("model: out-of-range inputs clamped and flagged", test_range_inputs);
    th_run("model: locked wheel and standstill", test_locked_and_standstill);
    th_run("model: lift-off gives zero soil force and recovers", test_liftoff);
    th_run("model: corrupted state is reset and flagged", test_state_reset);
    th_run("model: drive-torque fallback when wheel speed is lost", test_torque_fallback);
    th_run("model: API misuse returns negative codes, outputs stay finite", test_api_errors);
    th_run("model: tire_config_check names the first bad field, TIRE_OK when tire_init accepts", test_config_check);
    th_run("model: the step's vertical theta: checked on both ticks, 1 above 2 ms, the same steady state", test_step_theta);
    th_run("model: 20000 random ticks never give non-finite output", test_random_inputs);
    th_run("model: linear Table 1 link and its Jacobian", test_linear_link);
}
