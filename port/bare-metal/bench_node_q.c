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

/* The stack the firmware uses below main's frame, measured: the words under
 * it are painted before a run, and the deepest one written by the end of
 * it marks the depth (interrupt frames included; an upper bound by up to
 * the 128 B left for main's frame). 3 KiB of the 4 KiB that nrf51.ld
 * reserves; a bare-metal bench may write below its own frame. */
#define PROBE_WORDS 768U
#define PAINT 0xA5A5A5A5UL

static uintptr_t probe_top;

static void __attribute__((noinline)) paint_stack(void)
{
    for (uintptr_t k = 1U; k <= PROBE_WORDS; k++) {
        *(volatile uint32_t *)(probe_top - (4U * k)) = PAINT;
    }
}

static unsigned long stack_used(void)
{
    uintptr_t k = PROBE_WORDS;
    while ((k > 0U) && (*(volatile uint32_t *)(probe_top - (4U * k)) == PAINT)) {
        k--;
    }
    return (unsigned long)(4U * k);
}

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
    volatile uint32_t frame_mark = 0U;
    probe_top = ((uintptr_t)&frame_mark & ~(uintptr_t)3U) - 128U; /* below main's frame (its counts are static) */
    for (unsigned l = 0; l < 2U; l++) {
        static bench_fw_counts_t fc;
        paint_stack();
        bench_fw_ticks(&fw, links[l], &fc);
        const unsigned long stack = stack_used();
        iprintf("bench-node: firmware tick %lu ms, %s link\n", (unsigned long)fc.tick_ms, names[l]);
        iprintf("bench-node: instructions per tick, %u wheels, %s link: %lu\n", (unsigned)FW_WHEELS, names[l],
                per_call(fc.total, fc.ticks));
        iprintf("bench-node: instructions per wheel per ms, %s link: %lu\n", names[l],
                per_call(fc.total, fc.ticks * FW_WHEELS * fc.tick_ms));
        iprintf("bench-node: worst tick, %u wheels, %s link: %lu\n", (unsigned)FW_WHEELS, names[l], per_call(fc.worst, 1U));
        iprintf("bench-node: tick by phase in the 10 ms frame cycle, %u wheels, %s link:", (unsigned)FW_WHEELS, names[l]);
        for (unsigned k = 0; k < fc.phases; k++) {
            iprintf(" %lu", per_call(fc.by_phase[k], fc.ticks / fc.phases));
        }
        iprintf("\n");
        iprintf("bench-node: stack below main, %s link: %lu B (of %u painted)\n", names[l], stack, 4U * PROBE_WORDS);
    }
    return 0;
}
