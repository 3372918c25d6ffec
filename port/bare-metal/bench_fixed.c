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

#include "internal/tire_fixed.h"
#include "tire_lssvm.h"
#include "internal/tire_terrain_q.h"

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

int main(void)
{
    calibration = bench_clock_start();
    iprintf("bench-fixed: calibration: %lu instructions = %lu SysTick counts\n",
            (unsigned long)BENCH_CLOCK_CALIBRATION_INSTRUCTIONS, (unsigned long)calibration);
    uint64_t t0;

    /* Table 1 wheel, LETE sand; about the sinkage of 4.4 kN at slip 0.2 (23 mm) */
    const tire_wheel_q_t wheel = tire_q_wheel_table1;
    tire_terrain_q_t terrain;
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 20U; k++) {
        sink_i = tire_terrain_q_setup(&wheel, tire_soil_q_preset(TIRE_SOIL_LETE), &terrain);
    }
    const unsigned long setup = per_call(bench_clock_counts() - t0, 20U);
    tire_terrain_q_forces_t f;
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        tire_terrain_q_forces(&terrain, 3087008 + (int32_t)(k * 1000U), 214748365, &f); /* 23 mm in 7.5 um steps, s = 0.2 */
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
        tire_q_sincos(200000000 + (int32_t)(k * 1000U), &s, &c); /* about 0.37 rad */
        sink_i = s + c;
    }
    const unsigned long sincos = per_call(bench_clock_counts() - t0, 200U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        sink_u = tire_q_pow_unit(50000000U + (k * 1000U), 851477266U); /* 0.047^0.793 */
    }
    const unsigned long power = per_call(bench_clock_counts() - t0, 200U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        sink_u = tire_q_exp2_neg(20000000U + (k * 1000U));
    }
    const unsigned long exp2 = per_call(bench_clock_counts() - t0, 200U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        sink_i = tire_q_acos(1000000000 + (int32_t)(k * 1000U)); /* theta_1 of 23 mm: x = 0.93 */
    }
    const unsigned long arccos = per_call(bench_clock_counts() - t0, 200U);
    t0 = bench_clock_counts();
    for (uint32_t k = 0U; k < 200U; k++) {
        sink_u = tire_q_sqrt(700000000U + (k * 1000U));
    }
    const unsigned long root = per_call(bench_clock_counts() - t0, 200U);
    iprintf("bench-fixed: instructions per call: sincos %lu, pow_unit %lu, exp2_neg %lu, acos %lu, sqrt %lu\n", sincos,
            power, exp2, arccos, root);
    return 0;
}
