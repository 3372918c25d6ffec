/* SPDX-License-Identifier: MIT */
/*
 * bench_fixed.c - cost of the integer soil path on an emulated Cortex-M,
 * counted in instructions: run under `qemu-system-arm -icount shift=0`,
 * where virtual time advances one step per instruction, and read SysTick,
 * calibrated against a loop of known length (as bench_main.c does). Built
 * for the Cortex-M0 (bench-m0.elf, QEMU microbit), the M3 and the M4F
 * (make bench-fixed). The image is integer-only by design: integer
 * arithmetic and iprintf, so that tests/target/run_m0.sh can check that the
 * M0 image links no floating-point routine. Prints instructions per call of
 * the soil quadrature, its setup, the fixed-point LSSVM map and the
 * primitives.
 */
#include <stdint.h>
#include <stdio.h>

#include "math/tire_math_q.h"
#include "tire_lssvm.h"
#include "soil/tire_terrain_q.h"
#include "tire_q.h"

#include "bench_clock.h"

/* newlib's printf without floating-point conversions (its stdio.h declares
 * it only outside strict C99) */
int iprintf(const char *format, ...);

static uint64_t calibration;

/* Instructions per call for c counts over `calls` calls, rounded. */
static unsigned long per_call(uint64_t c, uint32_t calls)
{
    const uint64_t instructions = (c * (uint64_t)BENCH_CLOCK_CALIBRATION_INSTRUCTIONS) + (calibration / 2U);
    return (unsigned long)((instructions / calibration + (calls / 2U)) / calls);
}

/* Results go to volatile sinks so that no call is optimised away. */
static volatile int32_t sink_i;
static volatile uint32_t sink_u;

/* The integer tick, 4 wheels at 1 ms with the refresh of a node
 * (TIRE_REFRESH_NODE_S, 8 ms, staggered), rig input at 1.5 m/s and slip
 * 0.2 on LETE sand, the load stepping between 3 and 5 kN in 10 ms frames
 * (a 50 Hz square wave, worse than any bus input): instructions per 4-wheel
 * tick on average and in the worst tick, after the first 50 ticks
 * (placement). */
static tire_model_q_t wheels_q[4];

static void integer_ticks(tire_link_q_t link, unsigned long *mean, unsigned long *worst_out)
{
    tire_config_q_t cfg;
    tire_config_default_q(&cfg);
    cfg.link = link;
    cfg.refresh_us = 8000U;
    cfg.stagger_count = 4U;
    tire_input_q_t in[4];
    for (unsigned w = 0U; w < 4U; w++) {
        cfg.stagger_index = (uint8_t)w;
        if (tire_init_q(&wheels_q[w], &cfg) != TIRE_OK) {
            iprintf("bench-fixed: tire_init_q rejected the configuration\n");
        }
        (void)tire_input_from_slip_q(&wheels_q[w], 12582912, 214748365, 131072000, 28160, &in[w]); /* 1.5 m/s, 0.2, 4 kN, 110 kPa */
    }
    uint64_t total = 0U;
    uint64_t worst = 0U;
    for (unsigned k = 0U; k < 450U; k++) {
        for (unsigned w = 0U; w < 4U; w++) {
            in[w].load_q15 = (((k / 10U) % 2U) == 0U) ? 98304000 : 163840000; /* 3 kN, 5 kN */
        }
        const uint64_t t0 = bench_clock_counts();
        for (unsigned w = 0U; w < 4U; w++) {
            tire_output_q_t o;
            (void)tire_step_q(&wheels_q[w], &in[w], &o);
            sink_i = o.vertical_force_q15;
        }
        const uint64_t c = bench_clock_counts() - t0;
        if (k >= 50U) {
            total += c;
            worst = (c > worst) ? c : worst;
        }
    }
    *mean = per_call(total, 400U);
    *worst_out = per_call(worst, 1U);
}

int main(void)
{
    calibration = bench_clock_start();
    iprintf("bench-fixed: calibration: %lu instructions = %lu SysTick counts\n",
            (unsigned long)BENCH_CLOCK_CALIBRATION_INSTRUCTIONS, (unsigned long)calibration);
    uint64_t t0;

    /* Table 1 wheel, LETE sand; about the sinkage of 4.4 kN at slip 0.2 (23 mm) */
    const tire_wheel_q_t wheel = tire_wheel_table1_q;
    tire_terrain_q_t terrain;
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 20U; k++) {
        sink_i = tire_terrain_setup_q(&wheel, tire_soil_q_preset(TIRE_SOIL_LETE), &terrain);
    }
    const unsigned long setup = per_call(bench_clock_counts() - t0, 20U);
    tire_terrain_q_forces_t f;
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        tire_terrain_forces_q(&terrain, 3087008 + (int32_t)(k * 1000U), 214748365, true, &f); /* 23 mm in 7.5 um steps, s = 0.2 */
        sink_i = f.fz_q15;
    }
    const unsigned long quadrature = per_call(bench_clock_counts() - t0, 200U);
    iprintf("bench-fixed: instructions per call: terrain_q %lu (16 nodes), terrain_q_setup %lu; F_gz %ld N\n", quadrature,
            setup, (long)(f.fz_q15 / 32768));

    int32_t xq[7] = {16777, 251658, -167772, 0, 0, 0, 35840};
    int32_t yq[3];
    int32_t jq[3][7];
    uint32_t st;
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 50U; k++) {
        xq[0] = 16777 + (int32_t)k;
        (void)tire_lssvm_eval_q(&tire_lssvm_default, xq, yq, jq, &st);
        sink_i = yq[0];
    }
    const unsigned long map = per_call(bench_clock_counts() - t0, 50U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 50U; k++) {
        xq[0] = 16777 + (int32_t)k;
        (void)tire_lssvm_eval_q(&tire_lssvm_default, xq, yq, NULL, &st);
        sink_i = yq[0];
    }
    const unsigned long map_value = per_call(bench_clock_counts() - t0, 50U);
    iprintf("bench-fixed: instructions per call: lssvm_eval_q %lu with the Jacobian, %lu without (%lu support vectors)\n",
            map, map_value, (unsigned long)tire_lssvm_default.sv_count);

    int32_t s = 0;
    int32_t c = 0;
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        tire_sincos_q(200000000 + (int32_t)(k * 1000U), &s, &c); /* about 0.37 rad */
        sink_i = s + c;
    }
    const unsigned long sincos = per_call(bench_clock_counts() - t0, 200U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        sink_u = tire_pow_unit_q(50000000U + (k * 1000U), 851477266U); /* 0.047^0.793 */
    }
    const unsigned long power = per_call(bench_clock_counts() - t0, 200U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        sink_u = tire_exp2_neg_q(20000000U + (k * 1000U));
    }
    const unsigned long exp2 = per_call(bench_clock_counts() - t0, 200U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        sink_i = tire_acos_q(1000000000 + (int32_t)(k * 1000U)); /* theta_1 of 23 mm: x = 0.93 */
    }
    const unsigned long arccos = per_call(bench_clock_counts() - t0, 200U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        sink_u = tire_sqrt_q(700000000U + (k * 1000U));
    }
    const unsigned long root = per_call(bench_clock_counts() - t0, 200U);
    iprintf("bench-fixed: instructions per call: sincos %lu, pow_unit %lu, exp2_neg %lu, acos %lu, sqrt %lu\n", sincos,
            power, exp2, arccos, root);

    static const char *const names[2] = {"fixed", "fixed baseline"};
    for (unsigned l = 0U; l < 2U; l++) {
        unsigned long mean = 0U;
        unsigned long worst = 0U;
        integer_ticks((l == 0U) ? tire_link_lssvm_q(&tire_lssvm_default) : tire_link_linear_q(&tire_link_table1_q), &mean,
                      &worst);
        iprintf("bench-fixed: instructions per tick, 4 wheels, %s link: %lu\n", names[l], mean);
        iprintf("bench-fixed: worst tick, 4 wheels, %s link: %lu\n", names[l], worst);
    }
    return 0;
}
