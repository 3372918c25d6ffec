/* SPDX-License-Identifier: MIT */
/*
 * bench_clock.c - SysTick as an instruction counter (bench_clock.h).
 */
#include "bench_clock.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010UL)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014UL)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018UL)

static volatile uint32_t wraps;
void SysTick_Handler(void);
void SysTick_Handler(void)
{
    wraps++;
}

uint64_t bench_clock_counts(void)
{
    uint32_t w;
    uint32_t v;
    do { /* a wrap between the two reads would pair the new count with the old wraps */
        w = wraps;
        v = SYST_CVR;
    } while (w != wraps);
    return ((uint64_t)w * 0x1000000ULL) + (0xFFFFFFUL - v);
}

/* 2 instructions a turn: subs, bne (low registers, so that it assembles for
 * ARMv6-M as well). */
static void spin(uint32_t n)
{
    __asm volatile(".syntax unified\n1: subs %0, %0, #1\n bne 1b" : "+l"(n) : : "cc");
}

uint64_t bench_clock_start(void)
{
    SYST_RVR = 0xFFFFFFUL;
    SYST_CVR = 0U;
    SYST_CSR = 0x7U;
    while (SYST_CVR == 0U) { /* the first reload happens on the first SysTick clock */
    }
    const uint64_t t0 = bench_clock_counts();
    spin(BENCH_CLOCK_CALIBRATION_INSTRUCTIONS / 2U);
    return bench_clock_counts() - t0;
}
