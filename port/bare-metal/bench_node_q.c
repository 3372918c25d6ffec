/* SPDX-License-Identifier: MIT */
/*
 * bench_node_q.c - the integer node's whole firmware tick (TIRE_NODE_Q=1:
 * receive, the integer tick of 4 wheels, packing, transmit) on the golden
 * scenario, counted in instructions under `qemu-system-arm -icount shift=0`
 * (bench_clock.h, bench_fw.h). Built for the Cortex-M0 (bench-node-m0.elf)
 * and the M3 (bench-node-m3.elf); integer arithmetic and newlib's iprintf
 * only, so that the M0 image links no floating-point routine either.
 */
#include <stdio.h>

#include "bench_clock.h"
#include "bench_fw.h"

/* newlib's printf without floating-point conversions (its stdio.h declares
 * it only outside strict C99) */
int iprintf(const char *format, ...);

static fw_state_t fw;
static uint64_t calibration;

/* Instructions for c counts over `calls` calls, rounded. */
static unsigned long per_call(uint64_t c, uint32_t calls)
{
    const uint64_t instructions = (c * (uint64_t)BENCH_CLOCK_CALIBRATION_INSTRUCTIONS) + (calibration / 2U);
    return (unsigned long)((instructions / calibration + (calls / 2U)) / calls);
}

int main(void)
{
    calibration = bench_clock_start();
    iprintf("bench-node: calibration: %lu instructions = %lu SysTick counts\n",
            (unsigned long)BENCH_CLOCK_CALIBRATION_INSTRUCTIONS, (unsigned long)calibration);
    static const fw_link_t links[2] = {FW_LINK_BASELINE, FW_LINK_LSSVM};
    static const char *const names[2] = {"int-baseline", "int-lssvm"};
    for (unsigned l = 0; l < 2U; l++) {
        bench_fw_counts_t fc;
        bench_fw_ticks(&fw, links[l], &fc);
        iprintf("bench-node: instructions per tick, %u wheels, %s link: %lu\n", (unsigned)FW_WHEELS, names[l],
                per_call(fc.total, BENCH_FW_MEASURED_TICKS));
        iprintf("bench-node: worst tick, %u wheels, %s link: %lu\n", (unsigned)FW_WHEELS, names[l], per_call(fc.worst, 1U));
        iprintf("bench-node: tick by phase in the 10 ms frame cycle, %u wheels, %s link:", (unsigned)FW_WHEELS, names[l]);
        for (unsigned k = 0; k < BENCH_FW_PHASES; k++) {
            iprintf(" %lu", per_call(fc.by_phase[k], BENCH_FW_MEASURED_TICKS / BENCH_FW_PHASES));
        }
        iprintf("\n");
    }
    return 0;
}
