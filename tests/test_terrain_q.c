/* SPDX-License-Identifier: MIT */
/* The integer soil quadrature (tire_terrain_q.h) against the real-valued one
 * of the same build (double in test-core-f64: the reference), on all five
 * soils at the rigid-wheel sinkage of 2-8 kN and slips 0.05-0.6, its edge
 * cases, its saturation, and a checksum that pins its bits on every target. */
#include "checksum.h"
#include "harness.h"
#include "suites.h"
#include "math/tire_math.h"
#include "soil/tire_terrain.h"
#include "soil/tire_terrain_q.h"

#include <float.h>
#include <math.h>
#include <stdio.h>

#if TIRE_REAL_DOUBLE
#define REAL_EPS DBL_EPSILON
#else
#define REAL_EPS ((double)FLT_EPSILON)
#endif

static int32_t to_q(double x, unsigned frac)
{
    return (int32_t)floor((x * ldexp(1.0, (int)frac)) + 0.5);
}

static double from_q(int32_t v, unsigned frac)
{
    return ldexp((double)v, -(int)frac);
}

static tire_wheel_q_t wheel_q(const tire_wheel_t *w)
{
    const tire_wheel_q_t q = {to_q((double)w->radius_m, 27U),        to_q((double)w->width_m, 27U),
                              to_q((double)w->rim_mass_kg, 15U),     to_q((double)w->rim_inertia_kgm2, 15U),
                              to_q((double)w->ring_mass_kg, 15U),    to_q((double)w->ring_inertia_kgm2, 15U)};
    return q;
}

/* Each fixed-point preset field is the float preset's value rounded to its
 * format (to the real type's own rounding), tan phi from phi. */
static void test_presets(void)
{
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        const tire_soil_t *s = tire_soil_preset((tire_soil_id_t)id);
        const tire_soil_q_t *q = tire_soil_q_preset((tire_soil_id_t)id);
        const double want[10] = {ldexp((double)s->exponent_n, 30), (double)s->k_c, (double)s->k_phi,
                                 ldexp((double)s->cohesion_pa, 8), ldexp(tan((double)s->friction_rad), 30),
                                 ldexp((double)s->shear_modulus_m, 30), ldexp((double)s->c1, 30),
                                 ldexp((double)s->c2, 30), ldexp((double)s->rebound_ratio, 30),
                                 ldexp((double)s->damping_ns_per_m, 8)};
        const int32_t got[10] = {q->exponent_n_q30, q->k_c, q->k_phi, q->cohesion_q8, q->tan_phi_q30,
                                 q->shear_modulus_q30, q->c1_q30, q->c2_q30, q->rebound_q30, q->damping_q8};
        for (unsigned f = 0; f < 10U; f++) {
            TH_NEAR((double)got[f], want[f], 0.5 + (4.0 * REAL_EPS * fabs(want[f])));
        }
    }
    TH_CHECK(tire_soil_q_preset(TIRE_SOIL_COUNT) == NULL);
}

static void test_setup(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    const tire_wheel_q_t w = wheel_q(&cfg.wheel);
    const tire_soil_q_t *lete = tire_soil_q_preset(TIRE_SOIL_LETE);
    tire_terrain_q_t t;
    TH_CHECK(tire_terrain_setup_q(NULL, lete, &t) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_terrain_setup_q(&w, NULL, &t) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_terrain_setup_q(&w, lete, NULL) == TIRE_ERR_ARGUMENT);
    TH_CHECK(tire_terrain_setup_q(&w, lete, &t) == TIRE_OK);
    /* each range violated once */
    for (unsigned k = 0; k < 12U; k++) {
        tire_wheel_q_t bw = w;
        tire_soil_q_t bs = *lete;
        switch (k) {
        case 0: bw.radius_q27 = to_q(0.04, 27U); break;
        case 1: bw.width_q27 = to_q(6.0, 27U); break;
        case 2: bs.exponent_n_q30 = 0; break;
        case 3: bs.cohesion_q8 = -1; break;
        case 4: bs.tan_phi_q30 = to_q(tan(61.0 * 3.14159265358979 / 180.0), 30U); break;
        case 5: bs.shear_modulus_q30 = to_q(0.5e-4, 30U); break;
        case 6: bs.c1_q30 = -1; break;
        case 7: bs.c2_q30 = to_q(1.0, 30U) + 1; break;
        case 8: bs.rebound_q30 = -1; break;
        case 9: bs.k_c = -2000000; bs.k_phi = 1000; break; /* k = k_c / b + k_phi <= 0 */
        case 10: bs.cohesion_q8 = to_q(1e6, 8U); bs.k_c = 0; bs.k_phi = 1000; break; /* c / kR^n > 4 */
        default: bs.damping_q8 = -1; break;
        }
        tire_terrain_q_t u = t;
        TH_CHECK(tire_terrain_setup_q(&bw, &bs, &u) == TIRE_ERR_CONFIG);
        TH_CHECK(u.force.mant == t.force.mant); /* left unchanged */
    }
}

typedef struct {
    double worst[4];        /* |error| / max(0.5 % of |F|, 5 N), per force */
    double worst_rel[4];    /* |error| / |F| where |F| >= 1 kN (100 N m for M_g) */
    double worst_partial;   /* slip partials: |error| / max(max |d|, 500 N) */
    unsigned cases;
} accuracy_t;

static void compare(const tire_wheel_t *wheel, const tire_soil_t *soil, const tire_terrain_q_t *tq, double h,
                    double slip, accuracy_t *acc)
{
    const int32_t hq = to_q(h, 27U);
    const int32_t sq = to_q(slip, 30U);
    tire_soil_consts_t consts;
    tire_soil_consts(wheel, soil, &consts);
    tire_terrain_forces_t f;
    tire_terrain_forces(&consts, (tire_real_t)from_q(hq, 27U), (tire_real_t)from_q(sq, 30U), true, &f);
    tire_terrain_q_forces_t q;
    tire_terrain_forces_q(tq, hq, sq, true, &q);
    TH_CHECK(!q.saturated);
    const double ref[4] = {(double)f.fx_n, (double)f.fz_n, (double)f.moment_nm, (double)f.resistance_n};
    const double got[4] = {from_q(q.fx_q15, 15U), from_q(q.fz_q15, 15U), from_q(q.moment_q15, 15U),
                           from_q(q.resistance_q15, 15U)};
    const double floor_rel[4] = {1000.0, 1000.0, 100.0, 1000.0};
    for (unsigned k = 0; k < 4U; k++) {
        const double err = fabs(got[k] - ref[k]);
        acc->worst[k] = fmax(acc->worst[k], err / fmax(0.005 * fabs(ref[k]), 5.0));
        if (fabs(ref[k]) >= floor_rel[k]) {
            acc->worst_rel[k] = fmax(acc->worst_rel[k], err / fabs(ref[k]));
        }
    }
    const double dref[3] = {(double)f.dfx_dslip_n, (double)f.dfz_dslip_n, (double)f.dmoment_dslip_nm};
    const double dgot[3] = {from_q(q.dfx_dslip_q11, 11U), from_q(q.dfz_dslip_q11, 11U),
                            from_q(q.dmoment_dslip_q11, 11U)};
    /* the Jacobian's entries matter next to its largest one; 500 N per unit
     * slip keeps the Q25 sums' resolution (1 LSB times the gain, some 0.2 N
     * on these soils) out of the comparison at light contact */
    const double scale = fmax(fmax(fmax(fabs(dref[0]), fabs(dref[1])), fabs(dref[2])), 500.0);
    for (unsigned k = 0; k < 3U; k++) {
        acc->worst_partial = fmax(acc->worst_partial, fabs(dgot[k] - dref[k]) / scale);
    }
    acc->cases++;
}

/* The steady-state grid: five soils, 2-8 kN, slips 0.05-0.6, at the
 * rigid-wheel sinkage; braking slips too. */
static void test_accuracy(void)
{
    static const double loads_n[] = {2000.0, 3000.0, 4420.0, 6000.0, 8000.0};
    static const double slips[] = {0.05, 0.1, 0.2, 0.3, 0.45, 0.6, -0.1, -0.4};
    tire_config_t cfg;
    tire_config_default(&cfg);
    const tire_wheel_q_t w = wheel_q(&cfg.wheel);
    accuracy_t acc = {{0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, 0.0, 0U};
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        const tire_soil_t *soil = tire_soil_preset((tire_soil_id_t)id);
        tire_terrain_q_t tq;
        TH_CHECK(tire_terrain_setup_q(&w, tire_soil_q_preset((tire_soil_id_t)id), &tq) == TIRE_OK);
        for (unsigned i = 0; i < sizeof loads_n / sizeof loads_n[0]; i++) {
            for (unsigned j = 0; j < sizeof slips / sizeof slips[0]; j++) {
                tire_output_t eq;
                TH_CHECK(tire_rigid_equilibrium(&cfg.wheel, soil, (tire_real_t)loads_n[i], (tire_real_t)slips[j],
                                                &eq) == TIRE_OK);
                compare(&cfg.wheel, soil, &tq, (double)eq.sinkage_m, slips[j], &acc);
            }
        }
    }
    static const char *const names[4] = {"F_gx", "F_gz", "M_g", "R_c"};
    for (unsigned k = 0; k < 4U; k++) {
        printf("     %-4s worst %.4f of max(0.5 %%, 5 N); %.2e relative where |F| >= %s\n", names[k], acc.worst[k],
               acc.worst_rel[k], (k == 2U) ? "100 N m" : "1 kN");
        TH_CHECK(acc.worst[k] <= 1.0);
        TH_CHECK(acc.worst_rel[k] <= 1e-4);
    }
    printf("     slip partials worst %.2e of the largest partial, %u cases\n", acc.worst_partial, acc.cases);
    TH_CHECK(acc.worst_partial <= 1e-3);
}

/* Small and full sinkage, full slip both ways, lift-off, a rebound ratio. */
static void test_edges(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    const tire_wheel_q_t w = wheel_q(&cfg.wheel);
    tire_terrain_q_t tq;
    const tire_soil_t *soil = tire_soil_preset(TIRE_SOIL_CLAYEY_SOIL);
    TH_CHECK(tire_terrain_setup_q(&w, tire_soil_q_preset(TIRE_SOIL_CLAYEY_SOIL), &tq) == TIRE_OK);
    tire_terrain_q_forces_t q;
    tire_terrain_forces_q(&tq, 0, to_q(0.2, 30U), true, &q);
    TH_CHECK((q.fx_q15 | q.fz_q15 | q.moment_q15 | q.resistance_q15 | q.dfx_dslip_q11 | q.dfz_dslip_q11 |
              q.dmoment_dslip_q11) == 0 && !q.saturated);
    tire_terrain_forces_q(&tq, -1000, to_q(0.2, 30U), true, &q);
    TH_CHECK(q.fz_q15 == 0 && !q.saturated);
    accuracy_t acc = {{0.0, 0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, 0.0, 0U};
    static const double heights[] = {1e-5, 1e-4, 1e-3, 0.01, 0.05};
    static const double slips[] = {-1.0, -0.99, 0.0, 0.999, 1.0};
    for (unsigned i = 0; i < 5U; i++) {
        for (unsigned j = 0; j < 5U; j++) {
            compare(&cfg.wheel, soil, &tq, heights[i], slips[j], &acc);
        }
    }
    /* theta_2 < 0 (rebound) on a soil of its own */
    tire_soil_t rebound = *tire_soil_preset(TIRE_SOIL_LETE);
    rebound.rebound_ratio = TIRE_R(0.3);
    tire_soil_q_t rebound_q = *tire_soil_q_preset(TIRE_SOIL_LETE);
    rebound_q.rebound_q30 = to_q((double)rebound.rebound_ratio, 30U);
    tire_terrain_q_t tr;
    TH_CHECK(tire_terrain_setup_q(&w, &rebound_q, &tr) == TIRE_OK);
    for (unsigned j = 0; j < 5U; j++) {
        compare(&cfg.wheel, &rebound, &tr, 0.03, slips[j], &acc);
    }
    for (unsigned k = 0; k < 4U; k++) {
        TH_CHECK(acc.worst[k] <= 1.0);
    }
    TH_CHECK(acc.worst_partial <= 1e-3);
    printf("     edges: worst %.3f %.3f %.3f %.3f of max(0.5 %%, 5 N), partials %.2e, %u cases\n", acc.worst[0],
           acc.worst[1], acc.worst[2], acc.worst[3], acc.worst_partial, acc.cases);
    /* beyond the radius: clamped to h = R, the same as the float path */
    tire_terrain_q_forces_t full;
    tire_terrain_forces_q(&tq, w.radius_q27, 0, true, &full);
    tire_terrain_forces_q(&tq, w.radius_q27 + 1000000, 0, true, &q);
    TH_CHECK(q.fz_q15 == full.fz_q15);
}

/* Outputs beyond Q16.15 saturate, flagged, instead of wrapping. */
static void test_saturation(void)
{
    tire_config_t cfg;
    tire_config_default(&cfg);
    const tire_wheel_q_t w = wheel_q(&cfg.wheel);
    tire_terrain_q_t tq;
    TH_CHECK(tire_terrain_setup_q(&w, tire_soil_q_preset(TIRE_SOIL_LETE), &tq) == TIRE_OK);
    tire_terrain_q_forces_t q;
    tire_terrain_forces_q(&tq, w.radius_q27, to_q(0.3, 30U), true, &q); /* h = R: some 200 kN */
    TH_CHECK(q.saturated);
    TH_CHECK(q.fz_q15 == INT32_MAX);
    tire_soil_consts_t consts;
    tire_soil_consts(&cfg.wheel, &cfg.soil, &consts);
    tire_terrain_forces_t f;
    tire_terrain_forces(&consts, cfg.wheel.radius_m, TIRE_R(0.3), false, &f);
    TH_CHECK((double)f.fz_n > 65536.0);
}

/* FNV-1a over the outputs on a grid of sinkages and slips on every soil:
 * the same bits on the host (both builds) and every target. */
static void test_bits(void)
{
    const tire_wheel_q_t w = tire_wheel_table1_q; /* the same bits in both builds */
    uint32_t h = CHECKSUM_START;
    unsigned without_partials_differ = 0U;
    for (int id = 0; id < (int)TIRE_SOIL_COUNT; id++) {
        tire_terrain_q_t tq;
        TH_CHECK(tire_terrain_setup_q(&w, tire_soil_q_preset((tire_soil_id_t)id), &tq) == TIRE_OK);
        for (int32_t hi = 1; hi <= 40; hi++) {
            for (int32_t si = -10; si <= 10; si++) {
                tire_terrain_q_forces_t q;
                tire_terrain_forces_q(&tq, hi * 250000 + si, si * 100000000, true, &q);
                const int32_t v[7] = {q.fx_q15, q.fz_q15, q.moment_q15, q.resistance_q15, q.dfx_dslip_q11,
                                      q.dfz_dslip_q11, q.dmoment_dslip_q11};
                h = checksum_words(h, v, 7U);
                /* without the partials: the same forces, zero partials */
                tire_terrain_q_forces_t p;
                tire_terrain_forces_q(&tq, hi * 250000 + si, si * 100000000, false, &p);
                without_partials_differ += ((p.fx_q15 != q.fx_q15) || (p.fz_q15 != q.fz_q15) ||
                                            (p.moment_q15 != q.moment_q15) || (p.resistance_q15 != q.resistance_q15) ||
                                            (p.dfx_dslip_q11 != 0) || (p.dfz_dslip_q11 != 0) ||
                                            (p.dmoment_dslip_q11 != 0))
                                               ? 1U
                                               : 0U;
            }
        }
    }
    printf("     tire_terrain_forces_q checksum %08lx over 5 x 40 x 21 points\n", (unsigned long)h);
    TH_CHECK(h == 0x0E51A9BDU);
    TH_CHECK(without_partials_differ == 0U);
}

void suite_terrain_q(void)
{
    th_run("terrain_q: the fixed-point presets are the float presets", test_presets);
    th_run("terrain_q: setup arguments and ranges", test_setup);
    th_run("terrain_q: five soils, 2-8 kN, slips 0.05-0.6, against the real-valued quadrature", test_accuracy);
    th_run("terrain_q: lift-off, small and full sinkage, slip +-1, rebound", test_edges);
    th_run("terrain_q: saturation beyond Q16.15, flagged", test_saturation);
    th_run("terrain_q: the quadrature's bits", test_bits);
}
