/* SPDX-License-Identifier: MIT */
/*
 * bench_fw.h - whole firmware ticks on the golden scenario, in SysTick
 * counts (bench_clock.h): the measurement bench_main.c (the float node) and
 * bench_node_q.c (the integer node) share. At the node's tick (fw_tick_ms),
 * from the first output tick (250 ms, when the J1939 address claim stands)
 * for 300 ms (30 output cycles, 3 status cycles), within the scenario's
 * 600 ms of input.
 */
#ifndef BENCH_FW_H
#define BENCH_FW_H

#include <stdint.h>

#include "firmware.h"

#define BENCH_FW_START_MS 250U
#define BENCH_FW_WINDOW_MS 300U
/* The output and input frame cycle: ticks by the node's tick number within
 * it (outputs at 0, input frames at 1), and the 10 ms windows. */
#define BENCH_FW_CYCLE_MS 10U

typedef struct {
    uint32_t tick_ms;   /* the node's tick */
    uint32_t ticks;     /* measured: BENCH_FW_WINDOW_MS / tick_ms */
    uint32_t phases;    /* ticks per cycle: BENCH_FW_CYCLE_MS / tick_ms */
    uint64_t total;     /* over the measured ticks */
    uint64_t worst;     /* of one tick */
    uint64_t worst_cycle; /* of one 10 ms cycle, from its output tick */
    uint64_t by_phase[BENCH_FW_CYCLE_MS]; /* phases used, each over ticks / phases ticks */
} bench_fw_counts_t;

/* Restarts the scripted peer and fw on `link`, runs the ticks before the
 * window, then counts each tick of it. */
void bench_fw_ticks(fw_state_t *fw, fw_link_t link, bench_fw_counts_t *counts);

#endif /* BENCH_FW_H */
