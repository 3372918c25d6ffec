/* SPDX-License-Identifier: MIT */
/*
 * bench_fw.h - whole firmware ticks on the golden scenario, in SysTick
 * counts (bench_clock.h): the measurement bench_main.c (the float node) and
 * bench_node_q.c (the integer node) share. From the first output tick (tick
 * 250, when the J1939 address claim stands) for 300 ticks (30 output
 * cycles, 3 status cycles), within the scenario's 600 ticks of input.
 */
#ifndef BENCH_FW_H
#define BENCH_FW_H

#include <stdint.h>

#include "firmware.h"

/* Ticks by the node's tick number mod 10: where the 10 ms CAN frames land
 * (outputs at 0, input frames at 1). */
#define BENCH_FW_PHASES 10U
#define BENCH_FW_MEASURED_TICKS 300U

typedef struct {
    uint64_t total; /* over BENCH_FW_MEASURED_TICKS ticks */
    uint64_t worst; /* of one tick */
    uint64_t by_phase[BENCH_FW_PHASES]; /* each over BENCH_FW_MEASURED_TICKS / BENCH_FW_PHASES ticks */
} bench_fw_counts_t;

/* Restarts the scripted peer and fw on `link`, runs the ticks before the
 * window, then counts each tick of it. */
void bench_fw_ticks(fw_state_t *fw, fw_link_t link, bench_fw_counts_t *counts);

#endif /* BENCH_FW_H */
