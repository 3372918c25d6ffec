/* SPDX-License-Identifier: MIT */
/*
 * bench_clock.h - instruction counting for the benchmark images: under
 * `qemu-system-arm -icount shift=0` virtual time advances one step per
 * instruction, so SysTick (24-bit, wraps counted in its interrupt) counts
 * instructions, up to a scale that a loop of known length calibrates.
 * Shared by bench_main.c (the float and firmware figures) and bench_fixed.c
 * (the integer path on the M0, M3 and M4F).
 */
#ifndef BENCH_CLOCK_H
#define BENCH_CLOCK_H

#include <stdint.h>

/* Instructions of the calibration loop: 2 a turn (subs, bne), 2 000 000 turns. */
#define BENCH_CLOCK_CALIBRATION_INSTRUCTIONS 4000000U

/* Starts SysTick free-running and returns the counts of the calibration loop
 * (BENCH_CLOCK_CALIBRATION_INSTRUCTIONS instructions). */
uint64_t bench_clock_start(void);

/* SysTick counts since bench_clock_start. */
uint64_t bench_clock_counts(void);

#endif /* BENCH_CLOCK_H */
