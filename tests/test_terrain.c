/* SPDX-License-Identifier: MIT */
/* Terrain forces: quadrature against a 2000-panel reference sum, the
 * rigid-wheel scale check, edge cases of the contact arc, slip partials. */
#include "harness.h"
#include "suites.h"
#include "math/tire_math.h"
#include "soil/tire_terrain.h"

#include <math.h>
#include <stdio.h>

enum { REF_PANELS = 2000 };

/* The core's quadrature with its slip partials, for a wheel and soil. */
static void terrain_forces(const tire_wheel_t *wheel, const tire_soil_t *soil, tire_real_t h, tire_real_t slip,
                           tire_terrain_forces_t *f)
{
    tire_soil_consts_t k;
    tire_soil_consts(wheel, soil, &k);
    tire_terrain_forces(&k, h, slip, true, f);
}

typedef struct {
    double fx, fz, moment, resistance;
    double gross; /* the integral of |tau|: the moment without cancellation */
} sums_t;

/* Composite Simpson with REF_PANELS panels on [a, b] of the four integrands. */
static void simpson(const tire_contact_t *c, double a, double b, sums_t *s)
{
    const double h = (b - a) / REF_PANELS;
    for (int i = 0; i <= REF_PANELS; i++) {
        const double w = ((i == 0) || (i == REF_PANELS)) ? 1.0 : ((i % 2) ? 4.0 : 2.0);
        const double theta = a + (h * i);
        tire_stress_t st;
        tire_contact_stress(c, (tire_real_t)theta, &st);
        const double sg = (double)st.sigma_pa;
        const double tu = (double)st.tau_pa;
        s->fx += w * h / 3.0 * ((tu * cos(theta)) - (sg * sin(theta)));
        s->fz += w * h / 3.0 * ((sg * cos(theta)) + (tu * sin(theta)));
        s->moment += w * h / 3.0 * tu;
        s->resistance += w * h / 3.0 * (sg * sin(theta));
        s->gross += w * h / 3.0 * fabs(tu);
    }
}

/* Shear displacement j / R at theta (tire_terrain.c, shear). */
static double shear_j(const tire_contact_t *c, double theta)
{
    const double t1 = (double)c->theta1_rad;
    return (t1 - theta) - ((1.0 - (double)c->slip) * (sin(t1) - sin(theta)));
}

/* Whether j changes sign inside (theta_2, theta_1), and where (*kink):
 * braking (s < 0) on a deep arc, where j grows from 0 at theta_1
 * and turns negative. The shear stress |tau| has a kink there, which the
 * reference sum must not straddle (found by a scan and bisection). */
static bool shear_kink(const tire_contact_t *c, double *kink)
{
    const double t1 = (double)c->theta1_rad;
    const double t2 = (double)c->theta2_rad;
    bool found = false;
    double hi = t1 - (1e-9 * (t1 - t2));
    const bool positive = shear_j(c, hi) > 0.0;
    *kink = t2;
    for (int i = 1; (i <= 400) && !found; i++) {
        const double lo = t1 - ((t1 - t2) * i / 400.0);
        if ((shear_j(c, lo) > 0.0) != positive) {
            double a = lo;
            double b = hi;
            for (int k = 0; k < 60; k++) {
                const double mid = 0.5 * (a + b);
                if ((shear_j(c, mid) > 0.0) == positive) {
                    b = mid;
                } else {
                    a = mid;
                }
            }
            *kink = 0.5 * (a + b);
            found = true;
        }
        hi = lo;
    }
    return found;
}

static void reference_forces(const tire_wheel_t *wheel, const tire_soil_t *soil, tire_real_t h,
                             tire_real_t slip, sums_t *out)
{
    tire_soil_consts_t k;
    tire_soil_consts(wheel, soil, &k);
    tire_contact_t c;
    tire_contact_setup(&k, h, slip, &c);
    sums_t s = {0.0, 0.0, 0.0, 0.0, 0.0};
    /* split at theta_m (the stress's kink) and where j changes sign (the shear's) */
    const double t2 = (double)c.theta2_rad;
    const double tm = (double)c.thetam_rad;
    const double t1 = (double)c.theta1_rad;
    double kink = t2;
    (void)shear_kink(&c, &kink);
    const double cuts[4] = {t2, (kink < tm) ? fmax(kink, t2) : tm, (kink > tm) ? kink : tm, t1};
    for (int i = 0; i < 3; i++) {
        if (cuts[i + 1] > cuts[i]) {
            simpson(&c, cuts[i], cuts[i + 1], &s);
        }
    }
    const double rb = (double)wheel->radius_m * (double)wheel->width_m;
    out->fx = s.fx * rb;
    out->fz = s.fz * rb;
    out->moment = s.moment * rb * (double)wheel->radius_m;
    out->resistance = s.resistance * rb;
    out->gross = s.gross * rb * (double)wheel->radius_m;
}

/* 0.1 % of |ref|; drawbar pull and torque can cross zero, so their floor is
 * 0.1 % of the gross thrust M_g / R and of M_g. */
static void test_quadrature(void)
{
    static const double loads_n[] = {2000.0, 4420.0, 8000.0};
    static const double slips[] = {-0.2, 0.2, 0.5};
    tire_config_t cfg;
    tire_config_default(&cfg);
    double worst = 0.0;
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        const tire_soil_t *soil = tire_soil_preset((tire_soil_id_t)id);
        for (unsigned i = 0; i < 3; i++) {
            for (unsigned j = 0; j < 3; j++) {
                tire_output_t eq;
                TH_CHECK(tire_rigid_equilibrium(&cfg.wheel, soil, (tire_real_t)loads_n[i],
                                                (tire_real_t)slips[j], &eq) == TIRE_OK);
                TH_CHECK(eq.status == 0U);
                tire_terrain_forces_t f;
                terrain_forces(&cfg.wheel, soil, eq.sinkage_m, (tire_real_t)slips[j], &f);
                sums_t ref;
                reference_forces(&cfg.wheel, soil, eq.sinkage_m, (tire_real_t)slips[j], &ref);
                const double thrust = fabs(ref.moment) / (double)cfg.wheel.radius_m;
                const double e[4] = {
                    fabs((double)f.fz_n - ref.fz) / fabs(ref.fz),
                    fabs((double)f.fx_n - ref.fx) / fmax(fabs(ref.fx), thrust),
                    fabs((double)f.moment_nm - ref.moment) / fabs(ref.moment),
                    fabs((double)f.resistance_n - ref.resistance) / fabs(ref.resistance),
                };
                for (unsigned k = 0; k < 4; k++) {
                    if (!(e[k] <= 1e-3)) {
                        printf("  %s %g N slip %g: integral %u error %.3g\n", tire_soil_name((tire_soil_id_t)id),
                               loads_n[i], slips[j], k, e[k]);
                    }
                    TH_CHECK(e[k] <= 1e-3);
                    worst = fmax(worst, e[k]);
                }
            }
        }
    }
    printf("     quadrature: worst relative error %.2e vs %d-panel Simpson (5 soils x 3 loads x 3 slips)\n",
           worst, REF_PANELS);
}

/* Beyond the 45 points above: 5 soils x 3 loads x slips -0.3 .. 0.6 in
 * steps of 0.1. Pull and torque relative to the gross shear moment (the
 * integral of |tau| R^2 b, and over R), which does not cancel where the
 * shear changes sign. The braking points with a deep arc put the shear's
 * kink inside the front arc, where the 8 Gauss nodes lose their order: the
 * worst error there is the bound's reason (docs/design.md "Budgets"). */
static void test_quadrature_grid(void)
{
    static const double loads_n[] = {2000.0, 5000.0, 8000.0};
    tire_config_t cfg;
    tire_config_default(&cfg);
    double worst = 0.0;
    double worst_smooth = 0.0; /* points without a kink inside the arc */
    unsigned points = 0;
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        const tire_soil_t *soil = tire_soil_preset((tire_soil_id_t)id);
        for (unsigned i = 0; i < 3; i++) {
            for (int j = -3; j <= 6; j++) {
                const double slip = 0.1 * j;
                tire_output_t eq;
                if ((tire_rigid_equilibrium(&cfg.wheel, soil, (tire_real_t)loads_n[i], (tire_real_t)slip, &eq) != TIRE_OK) ||
                    (eq.status != 0U)) {
                    continue; /* no equilibrium there (the test above covers the presets' range) */
                }
                tire_terrain_forces_t f;
                terrain_forces(&cfg.wheel, soil, eq.sinkage_m, (tire_real_t)slip, &f);
                sums_t ref;
                reference_forces(&cfg.wheel, soil, eq.sinkage_m, (tire_real_t)slip, &ref);
                const double torque = fmax(fabs(ref.moment), ref.gross);
                const double e = fmax(fmax(fabs((double)f.fz_n - ref.fz) / fabs(ref.fz),
                                           fabs((double)f.resistance_n - ref.resistance) / fabs(ref.resistance)),
                                      fmax(fabs((double)f.fx_n - ref.fx) / fmax(fabs(ref.fx), torque / (double)cfg.wheel.radius_m),
                                           fabs((double)f.moment_nm - ref.moment) / torque));
                tire_soil_consts_t k;
                tire_soil_consts(&cfg.wheel, soil, &k);
                tire_contact_t c;
                tire_contact_setup(&k, eq.sinkage_m, (tire_real_t)slip, &c);
                double kink = 0.0;
                if (!shear_kink(&c, &kink)) {
                    worst_smooth = fmax(worst_smooth, e);
                }
                worst = fmax(worst, e);
                points++;
            }
        }
    }
    printf("     quadrature grid: %u points, worst relative error %.2e, %.2e without a shear kink in the arc\n", points,
           worst, worst_smooth);
    TH_CHECK(points >= 120U);
    TH_CHECK(worst <= 5e-3);
    TH_CHECK(worst_smooth <= 1e-4);
}

/* Rigid-wheel scale check (R and b of Table 1, theta_2 = 0, computed by hand):
 * LETE, 4420 N, s = 0.2: ~23 mm, ~0.94 kN, ~0.62 kN m. */
static void test_scale_check(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    tire_output_t eq;
    TH_CHECK(tire_rigid_equilibrium(&cfg.wheel, tire_soil_preset(TIRE_SOIL_LETE), TIRE_R(4420.0),
                                    TIRE_R(0.2), &eq) == TIRE_OK);
    TH_REL(eq.sinkage_m, 0.023, 0.03);
    TH_REL(eq.drawbar_pull_n, 940.0, 0.03);
    TH_REL(eq.wheel_torque_nm, 620.0, 0.03);
    TH_REL(eq.vertical_force_n, 4420.0, 1e-5);
    TH_REL(eq.rolling_resistance_torque_nm, (double)eq.motion_resistance_n * 0.35785, 1e-6);
}

static void test_contact_edges(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    tire_soil_t soil = *tire_soil_preset(TIRE_SOIL_LETE);
    tire_terrain_forces_t f;
    /* Lift-off: zero forces. */
    terrain_forces(&cfg.wheel, &soil, TIRE_R(-0.01), TIRE_R(0.2), &f);
    TH_NEAR(f.fz_n, 0.0, 0.0);
    TH_NEAR(f.fx_n, 0.0, 0.0);
    TH_NEAR(f.moment_nm, 0.0, 0.0);
    /* Sinkage beyond the radius is clamped to theta_1 = pi/2: finite. */
    terrain_forces(&cfg.wheel, &soil, TIRE_R(1.0), TIRE_R(0.2), &f);
    TH_CHECK(tire_isfinite(f.fz_n) && (f.fz_n > TIRE_R(1e4)));
    /* theta_m on theta_2: rear arc vanishes, no division by zero. */
    soil.c1 = TIRE_R(0.0);
    soil.c2 = TIRE_R(0.0);
    terrain_forces(&cfg.wheel, &soil, TIRE_R(0.02), TIRE_R(0.2), &f);
    TH_CHECK(tire_isfinite(f.fz_n) && tire_isfinite(f.fx_n) && (f.fz_n > TIRE_R(0.0)));
    /* Rebound widens the arc behind the bottom: more vertical force. */
    soil = *tire_soil_preset(TIRE_SOIL_LETE);
    tire_terrain_forces_t no_rebound;
    terrain_forces(&cfg.wheel, &soil, TIRE_R(0.02), TIRE_R(0.2), &no_rebound);
    soil.rebound_ratio = TIRE_R(0.3);
    terrain_forces(&cfg.wheel, &soil, TIRE_R(0.02), TIRE_R(0.2), &f);
    TH_CHECK(f.fz_n > no_rebound.fz_n);
    /* Full slip range: finite everywhere. */
    soil = *tire_soil_preset(TIRE_SOIL_CLAYEY_SOIL);
    for (int i = -10; i <= 10; i++) {
        terrain_forces(&cfg.wheel, &soil, TIRE_R(0.03), (tire_real_t)i / TIRE_R(10.0), &f);
        TH_CHECK(tire_isfinite(f.fx_n) && tire_isfinite(f.moment_nm) && tire_isfinite(f.dfx_dslip_n));
    }
}

/* The slip partials feed the integrator's Jacobian: check them by central
 * differences with c2 = 0 (theta_m then does not move with slip). */
static void test_slip_partials(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        tire_soil_t soil = *tire_soil_preset((tire_soil_id_t)id);
        soil.c2 = TIRE_R(0.0);
        const tire_real_t ds = TIRE_R(1e-3);
        for (int i = -2; i <= 5; i++) {
            const tire_real_t s = (tire_real_t)i / TIRE_R(10.0);
            tire_terrain_forces_t f;
            tire_terrain_forces_t lo;
            tire_terrain_forces_t hi;
            terrain_forces(&cfg.wheel, &soil, TIRE_R(0.03), s, &f);
            terrain_forces(&cfg.wheel, &soil, TIRE_R(0.03), s - ds, &lo);
            terrain_forces(&cfg.wheel, &soil, TIRE_R(0.03), s + ds, &hi);
            const double scale = fabs((double)f.dmoment_dslip_nm) + 1.0;
            TH_NEAR(f.dmoment_dslip_nm, (double)(hi.moment_nm - lo.moment_nm) / (2.0 * (double)ds), 0.02 * scale);
            TH_NEAR(f.dfx_dslip_n * cfg.wheel.radius_m, (double)(hi.fx_n - lo.fx_n) * (double)cfg.wheel.radius_m / (2.0 * (double)ds),
                    0.02 * scale);
            TH_NEAR(f.dfz_dslip_n * cfg.wheel.radius_m, (double)(hi.fz_n - lo.fz_n) * (double)cfg.wheel.radius_m / (2.0 * (double)ds),
                    0.02 * scale);
        }
    }
}

static void test_soil_presets(void)
{
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        TH_CHECK(tire_soil_check(tire_soil_preset((tire_soil_id_t)id)) == TIRE_OK);
        TH_CHECK(tire_soil_name((tire_soil_id_t)id) != NULL);
    }
    TH_CHECK(tire_soil_preset(TIRE_SOIL_COUNT) == NULL);
    TH_CHECK(tire_soil_name(TIRE_SOIL_COUNT) == NULL);
    TH_CHECK(tire_soil_check(NULL) == TIRE_ERR_ARGUMENT);
    tire_soil_t bad = *tire_soil_preset(TIRE_SOIL_LETE);
    bad.shear_modulus_m = TIRE_R(0.0);
    TH_CHECK(tire_soil_check(&bad) == TIRE_ERR_CONFIG);
    bad = *tire_soil_preset(TIRE_SOIL_LETE);
    bad.exponent_n = tire_nan();
    TH_CHECK(tire_soil_check(&bad) == TIRE_ERR_CONFIG);
    /* LETE n and phi as in Wong, Theory of Ground Vehicles, Table 2.3 */
    TH_REL(tire_soil_preset(TIRE_SOIL_LETE)->exponent_n, 0.793, 1e-6);
    TH_REL(tire_soil_preset(TIRE_SOIL_LETE)->friction_rad, 31.1 * 3.14159265358979 / 180.0, 1e-6);
}

void suite_terrain(void)
{
    th_run("terrain: 8+8 Gauss nodes within 0.1 % of the reference", test_quadrature);
    th_run("terrain: 8+8 Gauss nodes on a grid of slips -0.3 .. 0.6: 5e-3, 1e-4 without a shear kink", test_quadrature_grid);
    th_run("terrain: rigid-wheel scale check (LETE, 4420 N, s = 0.2)", test_scale_check);
    th_run("terrain: lift-off, deep sinkage, theta_m = theta_2, rebound", test_contact_edges);
    th_run("terrain: slip partials match central differences", test_slip_partials);
    th_run("terrain: soil presets and custom-soil check", test_soil_presets);
}
