/* SPDX-License-Identifier: MIT */
/* The flexible contact (docs/design.md "Flexible contact"): its quadrature
 * against a fine reference sum, the rigid contact's bits where nothing
 * flattens, the steady-state trends with inflation pressure on both links,
 * continuity across the critical pressure, and stability under steps. */
#include "harness.h"
#include "suites.h"
#include "soil/tire_terrain.h"
#include "rig.h"
#include "tire_lssvm.h"
#include "checksum.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

enum { REF_PANELS = 4000 };

/* The flexible contact's integrands at theta, in double: the rigid
 * stresses with sigma capped at the flat's stress, tau recomputed from the
 * capped sigma, and on the flat the directions of a horizontal surface. */
typedef struct {
    double fx, fz, moment;
} flat_sums_t;

static void flat_integrand(const tire_contact_t *c, double theta, double theta_flat, double sigma_flat,
                           double cos_flat, double w, flat_sums_t *s)
{
    const tire_soil_consts_t *k = c->k;
    tire_stress_t st;
    tire_contact_stress(c, (tire_real_t)theta, &st);
    const double sigma = fmin((double)st.sigma_pa, sigma_flat);
    const double t1 = (double)c->theta1_rad;
    const double slip = (double)c->slip;
    const bool on_flat = fabs(theta) < theta_flat;
    /* on the flat the tread moves straight: j grows by s dx from the flat's front edge */
    const double j = (double)k->radius_m * (on_flat ? (((t1 - theta_flat) - (sin(t1) - sin(theta_flat))) + (slip * (sin(t1) - sin(theta))))
                                                    : ((t1 - theta) - ((1.0 - slip) * (sin(t1) - sin(theta)))));
    const double tau_max = (double)k->cohesion_pa + (sigma * (double)k->tan_phi);
    double tau = tau_max * (1.0 - exp(-fabs(j) * (double)k->inv_shear_modulus));
    tau = (j < 0.0) ? -tau : tau;
    if (on_flat) {
        s->fx += w * tau * cos(theta);
        s->fz += w * sigma * cos(theta);
        s->moment += w * tau * cos(theta) * cos_flat;
    } else {
        s->fx += w * ((tau * cos(theta)) - (sigma * sin(theta)));
        s->fz += w * ((sigma * cos(theta)) + (tau * sin(theta)));
        s->moment += w * tau;
    }
}

/* Composite Simpson on [a, b], which holds no cut of the contact. */
static void flat_simpson(const tire_contact_t *c, double a, double b, double theta_flat, double sigma_flat,
                         double cos_flat, flat_sums_t *s)
{
    if (b - a <= 0.0) {
        return;
    }
    const double h = (b - a) / REF_PANELS;
    for (int i = 0; i <= REF_PANELS; i++) {
        const double w = ((i == 0) || (i == REF_PANELS)) ? 1.0 : ((i % 2) ? 4.0 : 2.0);
        flat_integrand(c, a + (h * i), theta_flat, sigma_flat, cos_flat, w * h / 3.0, s);
    }
}

static void sort_cuts(double *cut, unsigned n)
{
    for (unsigned i = 1; i < n; i++) {
        const double v = cut[i];
        unsigned j = i;
        while ((j > 0) && (cut[j - 1] > v)) {
            cut[j] = cut[j - 1];
            j--;
        }
        cut[j] = v;
    }
}

/* The quadrature of the flexible contact within 1e-3 of the largest force
 * of a fine reference sum cut at theta_m, the flat's edges and the rear
 * cap, on five soils, three sinkages, two slips and three flattenings. */
static void test_flat_quadrature(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    static const double sinkages[] = {0.01, 0.03, 0.06};
    static const double slips[] = {0.05, 0.4};
    static const double flat_shares[] = {0.1, 0.5, 0.9};
    double worst = 0.0;
    unsigned cases = 0;
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        tire_soil_consts_t k;
        tire_soil_consts(&cfg.wheel, tire_soil_preset((tire_soil_id_t)id), &k);
        const double r = (double)k.radius_m;
        for (unsigned a = 0; a < 3U; a++) {
            for (unsigned b = 0; b < 2U; b++) {
                for (unsigned f = 0; f < 3U; f++) {
                    const double h = sinkages[a];
                    const double flat_m = flat_shares[f] * h;
                    tire_terrain_forces_t got;
                    tire_terrain_forces_flat(&k, (tire_real_t)h, (tire_real_t)flat_m, (tire_real_t)slips[b], false, &got);
                    tire_contact_t c;
                    tire_contact_setup(&k, (tire_real_t)h, (tire_real_t)slips[b], &c);
                    const double theta_flat = acos(1.0 - (flat_m / r));
                    const double sigma_flat = (double)k.stress_scale * pow((h - flat_m) / r, (double)k.exponent_n);
                    const double cos_flat = 1.0 - (flat_m / r);
                    const double t1 = (double)c.theta1_rad;
                    const double t2 = (double)c.theta2_rad;
                    const double tm = (double)c.thetam_rad;
                    double cut[6] = {t2, -theta_flat, t2 + ((tm - t2) * (t1 - theta_flat) / (t1 - tm)), tm, theta_flat, t1};
                    for (unsigned i = 1; i < 6U; i++) {
                        cut[i] = fmin(fmax(cut[i], t2), t1);
                    }
                    sort_cuts(cut, 6U);
                    flat_sums_t ref = {0.0, 0.0, 0.0};
                    for (unsigned i = 0; i < 5U; i++) {
                        flat_simpson(&c, cut[i], cut[i + 1], theta_flat, sigma_flat, cos_flat, &ref);
                    }
                    const double rb = r * (double)k.width_m;
                    const double scale = rb * fmax(fabs(ref.fz), fabs(ref.fx));
                    const double e = fmax(fmax(fabs((double)got.fx_n - (rb * ref.fx)), fabs((double)got.fz_n - (rb * ref.fz))),
                                          fabs((double)got.moment_nm - (rb * r * ref.moment)) / r) /
                                     scale;
                    worst = fmax(worst, e);
                    cases++;
                }
            }
        }
    }
    printf("     %u cases: worst %.2g of the largest force\n", cases, worst);
    TH_CHECK(worst < 1e-3);
}

/* No flattening: the rigid quadrature's bits. */
static void test_flat_zero_is_rigid(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    tire_soil_consts_t k;
    tire_soil_consts(&cfg.wheel, &cfg.soil, &k);
    unsigned same = 0;
    for (unsigned i = 0; i < 50U; i++) {
        const tire_real_t h = (tire_real_t)(0.002 + (0.002 * i));
        tire_terrain_forces_t rigid;
        tire_terrain_forces_t flat;
        tire_terrain_forces(&k, h, TIRE_R(0.2), true, &rigid);
        tire_terrain_forces_flat(&k, h, TIRE_R(0.0), TIRE_R(0.2), true, &flat);
        same += (memcmp(&rigid, &flat, sizeof rigid) == 0) ? 1U : 0U;
    }
    TH_CHECK(same == 50U);
}

/* Outputs equal to the bit (field by field: the struct's padding is not compared). */
static bool same_output(const tire_output_t *a, const tire_output_t *b)
{
    return (memcmp(&a->drawbar_pull_n, &b->drawbar_pull_n, sizeof a->drawbar_pull_n) == 0) &&
           (memcmp(&a->vertical_force_n, &b->vertical_force_n, sizeof a->vertical_force_n) == 0) &&
           (memcmp(&a->wheel_torque_nm, &b->wheel_torque_nm, sizeof a->wheel_torque_nm) == 0) &&
           (memcmp(&a->motion_resistance_n, &b->motion_resistance_n, sizeof a->motion_resistance_n) == 0) &&
           (memcmp(&a->sinkage_m, &b->sinkage_m, sizeof a->sinkage_m) == 0) &&
           (memcmp(&a->slip, &b->slip, sizeof a->slip) == 0) && (a->status == b->status);
}

/* Where the rigid wheel's ground pressure stays below inflation + carcass
 * pressure the flexible contact is the rigid one, tick by tick and bit by
 * bit: every soil, both float links, a load and slip step at 1 ms. */
static void test_flexible_above_critical_is_rigid(void)
{
    unsigned ticks_differing = 0;
    unsigned flattened = 0;
    for (unsigned l = 0; l < 2U; l++) {
        for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
            tire_config_t cfg;
            tire_config_default(&cfg);
            cfg.soil = *tire_soil_preset((tire_soil_id_t)id);
            cfg.link = rig_link(l);
            cfg.refresh_s = TIRE_REFRESH_NODE_S;
            tire_model_t rigid;
            tire_model_t flex;
            TH_CHECK(tire_init(&rigid, &cfg) == TIRE_OK);
            cfg.contact = (uint8_t)TIRE_CONTACT_FLEXIBLE;
            cfg.carcass_pressure_kpa = TIRE_R(500.0); /* 1.1 MPa with 600 kPa inflation: beyond every soil here */
            TH_CHECK(tire_init(&flex, &cfg) == TIRE_OK);
            for (unsigned t = 0; t < 3000U; t++) {
                tire_input_t in;
                const tire_real_t slip = (t < 1500U) ? TIRE_R(0.1) : TIRE_R(0.4);
                const tire_real_t load = (t < 1000U) ? TIRE_R(3000.0) : TIRE_R(7000.0);
                TH_CHECK(tire_input_from_slip(&rigid, TIRE_R(1.0), slip, load, TIRE_R(600.0), &in) == TIRE_OK);
                tire_output_t a;
                tire_output_t b;
                TH_CHECK(tire_step(&rigid, &in, &a) == TIRE_OK);
                TH_CHECK(tire_step(&flex, &in, &b) == TIRE_OK);
                ticks_differing += same_output(&a, &b) ? 0U : 1U;
                flattened += ((b.status & TIRE_STATUS_FLATTENED) != 0U) ? 1U : 0U;
            }
        }
    }
    TH_CHECK(ticks_differing == 0U);
    TH_CHECK(flattened == 0U);
}

/* Steady state of the rig at (v 1 m/s, slip, load, pressure), flexible. */
static bool flexible_steady(unsigned link, tire_soil_id_t soil, double load_n, double slip, double pressure_kpa,
                            tire_output_t *out)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.soil = *tire_soil_preset(soil);
    cfg.link = rig_link(link);
    cfg.contact = (uint8_t)TIRE_CONTACT_FLEXIBLE;
    const rig_point_t p = {TIRE_R(1.0), (tire_real_t)slip, (tire_real_t)load_n, (tire_real_t)pressure_kpa};
    rig_result_t r;
    const wheel_config_t wc = wheel_config_float(&cfg);
    const bool ok = (rig_step_response(&wc, &p, &p, TIRE_R(3.0), &r) == TIRE_OK) && (r.drift < TIRE_R(1e-4)) &&
                    ((r.status_union & TIRE_STATUS_STATE_RESET) == 0U);
    *out = r.final;
    return ok;
}

/* LETE, 4 kN, slip 0.2: from 240 to 60 kPa the sinkage falls and the pull
 * rises on both links, and the two links settle apart (their vertical
 * deflections differ); above the critical pressure (about 276 kPa here)
 * the rigid wheel's steady state. Values measured on this tree, pinned
 * with margins. */
static void test_pressure_trends(void)
{
    tire_output_t o[2][2];
    static const double pressures[2] = {240.0, 60.0};
    for (unsigned l = 0; l < 2U; l++) {
        for (unsigned p = 0; p < 2U; p++) {
            TH_CHECK(flexible_steady(l, TIRE_SOIL_LETE, 4000.0, 0.2, pressures[p], &o[l][p]));
            printf("     %s, %3.0f kPa: sinkage %.2f mm, drawbar pull %.1f N, motion resistance %.1f N, torque %.1f N m\n",
                   rig_link_names[l], pressures[p], 1e3 * (double)o[l][p].sinkage_m,
                   (double)o[l][p].drawbar_pull_n, (double)o[l][p].motion_resistance_n,
                   (double)o[l][p].wheel_torque_nm);
            TH_CHECK((o[l][p].status & TIRE_STATUS_FLATTENED) != 0U);
        }
        /* sinkage about 20 -> 11 mm, pull about 0.9 -> 1.4-1.45 kN */
        TH_CHECK((double)o[l][1].sinkage_m < (double)o[l][0].sinkage_m - 0.006);
        TH_CHECK((double)o[l][1].drawbar_pull_n > (double)o[l][0].drawbar_pull_n + 400.0);
        TH_CHECK((double)o[l][1].motion_resistance_n < (double)o[l][0].motion_resistance_n - 250.0);
    }
    /* 240 kPa: the map is stiffer than Table 1 there (8.7 against 16.1 mm
     * of vertical deflection at 4 kN): it flattens less, sinks deeper, pulls
     * less; 60 kPa: softer (17.7 mm), the other way round */
    TH_CHECK((double)o[1][0].sinkage_m > (double)o[0][0].sinkage_m + 0.0005);
    TH_CHECK((double)o[1][0].drawbar_pull_n < (double)o[0][0].drawbar_pull_n - 25.0);
    TH_CHECK((double)o[1][1].sinkage_m < (double)o[0][1].sinkage_m - 0.0002);
    TH_CHECK((double)o[1][1].drawbar_pull_n > (double)o[0][1].drawbar_pull_n + 15.0);
}

/* Across the critical pressure the steady state moves by less than 1 % of
 * the pull per 2 kPa, and from there on it is the rigid wheel's. */
static void test_continuity(void)
{
    tire_output_t prev;
    tire_output_t rigid;
    TH_CHECK(flexible_steady(0U, TIRE_SOIL_LETE, 4000.0, 0.2, 400.0, &rigid));
    double worst_step = 0.0;
    bool reached_rigid = false;
    for (unsigned i = 0; i <= 20U; i++) {
        const double p = 250.0 + (2.0 * i);
        tire_output_t o;
        TH_CHECK(flexible_steady(0U, TIRE_SOIL_LETE, 4000.0, 0.2, p, &o));
        if (i > 0U) {
            worst_step = fmax(worst_step, fabs((double)o.drawbar_pull_n - (double)prev.drawbar_pull_n) /
                                              fabs((double)rigid.drawbar_pull_n));
            worst_step = fmax(worst_step, fabs((double)o.sinkage_m - (double)prev.sinkage_m) / (double)rigid.sinkage_m);
        }
        if ((o.status & TIRE_STATUS_FLATTENED) == 0U) {
            reached_rigid = true;
            TH_CHECK(same_output(&o, &rigid));
        }
        prev = o;
    }
    printf("     250-290 kPa in 2 kPa steps: largest change %.2g of the rigid pull or sinkage per step\n", worst_step);
    TH_CHECK(reached_rigid);
    TH_CHECK(worst_step < 0.01);
}

/* Hard steps and lift-off with the flexible contact at 60 kPa (flattened)
 * and a pressure step across the critical pressure: stable and settled at
 * 1, 2, 5 and 10 ms, every soil, all three links, the node's refresh. */
static void test_flexible_stability(void)
{
    static const rig_point_t steps[][2] = {
        {{TIRE_R(1.0), TIRE_R(0.0), TIRE_R(2000.0), TIRE_R(60.0)}, {TIRE_R(1.0), TIRE_R(0.5), TIRE_R(8000.0), TIRE_R(60.0)}},
        {{TIRE_R(1.0), TIRE_R(0.3), TIRE_R(8000.0), TIRE_R(60.0)}, {TIRE_R(1.0), TIRE_R(-0.3), TIRE_R(8000.0), TIRE_R(60.0)}},
        {{TIRE_R(1.0), TIRE_R(0.2), TIRE_R(8000.0), TIRE_R(60.0)}, {TIRE_R(1.0), TIRE_R(0.2), TIRE_R(0.0), TIRE_R(60.0)}},
        {{TIRE_R(5.0), TIRE_R(0.1), TIRE_R(4000.0), TIRE_R(60.0)}, {TIRE_R(10.0), TIRE_R(0.6), TIRE_R(8000.0), TIRE_R(60.0)}},
        {{TIRE_R(1.0), TIRE_R(0.2), TIRE_R(4000.0), TIRE_R(60.0)}, {TIRE_R(1.0), TIRE_R(0.2), TIRE_R(4000.0), TIRE_R(400.0)}},
    };
    const unsigned n_steps = sizeof steps / sizeof steps[0];
    static const rig_point_t rest = {TIRE_R(1.0), TIRE_R(0.2), TIRE_R(4000.0), TIRE_R(60.0)}; /* flattened */
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.contact = (uint8_t)TIRE_CONTACT_FLEXIBLE;
    unsigned cases = 0;
    unsigned flagged = 0;
    TH_CHECK(rig_stability_matrix(&cfg, RIG_LINKS_FLOAT, steps, n_steps, &rest, &cases, &flagged) == 0U); /* the integer tick has no flexible contact */
    printf("     %u cases (3 links x 5 soils x 4 ticks x %u steps), none reset\n", cases, n_steps + 1U);
}

/* The config's contact fields are checked. */
static void test_contact_config(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    TH_CHECK(cfg.contact == (uint8_t)TIRE_CONTACT_RIGID);
    tire_model_t m;
    cfg.contact = 2U;
    TH_CHECK(tire_init(&m, &cfg) == TIRE_ERR_CONFIG);
    cfg.contact = (uint8_t)TIRE_CONTACT_FLEXIBLE;
    cfg.carcass_pressure_kpa = TIRE_R(-1.0);
    TH_CHECK(tire_init(&m, &cfg) == TIRE_ERR_CONFIG);
    cfg.carcass_pressure_kpa = TIRE_R(501.0);
    TH_CHECK(tire_init(&m, &cfg) == TIRE_ERR_CONFIG);
    cfg.carcass_pressure_kpa = tire_nan();
    TH_CHECK(tire_init(&m, &cfg) == TIRE_ERR_CONFIG);
    cfg.carcass_pressure_kpa = TIRE_R(30.0);
    TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
    TH_CHECK(tire_set_contact(NULL, (uint8_t)TIRE_CONTACT_RIGID) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_set_contact(&m, 2U) == TIRE_ERR_CONFIG);
    TH_CHECK(m.contact == (uint8_t)TIRE_CONTACT_FLEXIBLE); /* unchanged on failure */
    TH_CHECK(tire_set_contact(&m, (uint8_t)TIRE_CONTACT_RIGID) == TIRE_OK && m.contact == (uint8_t)TIRE_CONTACT_RIGID);
}

/* Switched at run time, the contact takes over from the next tick and the
 * wheel settles to that contact's steady state (60 kPa, LETE, 4 kN). */
static void test_contact_switch(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    cfg.refresh_s = TIRE_REFRESH_NODE_S;
    tire_model_t m;
    TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
    tire_input_t in;
    tire_output_t o;
    TH_CHECK(tire_input_from_slip(&m, TIRE_R(1.0), TIRE_R(0.2), TIRE_R(4000.0), TIRE_R(60.0), &in) == TIRE_OK);
    for (unsigned t = 0; t < 3000U; t++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
    }
    const double rigid_sinkage = (double)o.sinkage_m;
    TH_CHECK((o.status & TIRE_STATUS_FLATTENED) == 0U);
    TH_CHECK(tire_set_contact(&m, (uint8_t)TIRE_CONTACT_FLEXIBLE) == TIRE_OK);
    unsigned resets = 0;
    for (unsigned t = 0; t < 3000U; t++) {
        TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
        resets += ((o.status & TIRE_STATUS_STATE_RESET) != 0U) ? 1U : 0U;
    }
    tire_output_t flex;
    TH_CHECK(flexible_steady(0U, TIRE_SOIL_LETE, 4000.0, 0.2, 60.0, &flex));
    printf("     rigid %.2f mm, switched to flexible %.2f mm, flexible from the start %.2f mm\n", 1e3 * rigid_sinkage,
           1e3 * (double)o.sinkage_m, 1e3 * (double)flex.sinkage_m);
    TH_CHECK(resets == 0U && (o.status & TIRE_STATUS_FLATTENED) != 0U);
    TH_CHECK(fabs((double)o.sinkage_m - (double)flex.sinkage_m) < 1e-5 && fabs((double)o.drawbar_pull_n - (double)flex.drawbar_pull_n) < 0.5);
}

/* FNV-1a over the bits of every output of a tick (a real's bytes as words). */
static uint32_t output_checksum(uint32_t h, const tire_output_t *o)
{
    const tire_real_t v[7] = {o->drawbar_pull_n, o->vertical_force_n, o->wheel_torque_nm, o->motion_resistance_n,
                              o->rolling_resistance_torque_nm, o->sinkage_m, o->slip};
    enum { REAL_WORDS = (int)((7U * sizeof(tire_real_t)) / sizeof(int32_t)) }; /* the 7 reals of v */
    int32_t words[REAL_WORDS + 1];
    memcpy(words, v, sizeof v);
    words[REAL_WORDS] = (int32_t)o->status;
    return checksum_words(h, words, (unsigned)(REAL_WORDS + 1));
}

/* The rigid contact's outputs, every tick of a load and slip step on LETE and
 * clay loam, both float links and the fixed-point one, pinned to the bit:
 * the flexible contact left them as they were (and the host and the M4F
 * agree, tire_fma). Bits are promised without excess precision only
 * (FLT_EVAL_METHOD 0); elsewhere tests/matrix.sh holds the printed last
 * outputs to those of an SSE2 build. */
static void test_rigid_pinned(void)
{
    uint32_t h = CHECKSUM_START;
    for (unsigned l = 0; l < 3U; l++) {
        for (unsigned soil = 0; soil < 2U; soil++) {
            tire_config_t cfg;
            tire_config_default(&cfg);
            cfg.soil = *tire_soil_preset((soil == 0U) ? TIRE_SOIL_LETE : TIRE_SOIL_CLAY_LOAM);
            cfg.link = rig_link(l);
            cfg.refresh_s = TIRE_REFRESH_NODE_S;
            tire_model_t m;
            TH_CHECK(tire_init(&m, &cfg) == TIRE_OK);
            tire_output_t o;
            for (unsigned t = 0; t < 1000U; t++) {
                tire_input_t in;
                const tire_real_t slip = (t < 500U) ? TIRE_R(0.1) : TIRE_R(0.3);
                const tire_real_t load = (t < 250U) ? TIRE_R(3000.0) : TIRE_R(6000.0);
                TH_CHECK(tire_input_from_slip(&m, TIRE_R(1.5), slip, load, TIRE_R(110.0), &in) == TIRE_OK);
                TH_CHECK(tire_step(&m, &in, &o) == TIRE_OK);
                h = output_checksum(h, &o);
            }
            printf("     rigid final l%u s%u: pull %.9g fz %.9g torque %.9g sinkage %.9g\n", l, soil, (double)o.drawbar_pull_n,
                   (double)o.vertical_force_n, (double)o.wheel_torque_nm, (double)o.sinkage_m);
        }
    }
    /* the bits of the step with the default vertical theta (tire.h
     * TIRE_STEP_THETA_NUM); a change of the step or of the contact moves them */
    const uint32_t want = TIRE_REAL_DOUBLE ? 0x91928ca0U : 0xce19b240U;
    printf("     checksum %08x\n", (unsigned)h);
    if (FLT_EVAL_METHOD == 0) {
        TH_CHECK(h == want);
    } else {
        printf("     not pinned: excess precision (FLT_EVAL_METHOD %d)\n", (int)FLT_EVAL_METHOD);
    }
}

void suite_contact(void)
{
    th_run("contact: the rigid contact's outputs pinned to the bit, 3 links, 2 soils", test_rigid_pinned);
    th_run("contact: flexible quadrature within 1e-3 of a fine reference sum, 5 soils", test_flat_quadrature);
    th_run("contact: no flattening gives the rigid quadrature's bits", test_flat_zero_is_rigid);
    th_run("contact: flexible above the critical pressure is the rigid contact, tick by tick", test_flexible_above_critical_is_rigid);
    th_run("contact: LETE 4 kN slip 0.2, 240 -> 60 kPa: less sinkage, more pull, both links; the links differ", test_pressure_trends);
    th_run("contact: continuous across the critical pressure, rigid above it", test_continuity);
    th_run("contact: flexible steps, pressure step and lift-off stable at 1/2/5/10 ms, every soil and link", test_flexible_stability);
    th_run("contact: contact mode and carcass pressure checked by tire_init and tire_set_contact", test_contact_config);
    th_run("contact: switched at run time, the wheel settles to the flexible steady state", test_contact_switch);
}
