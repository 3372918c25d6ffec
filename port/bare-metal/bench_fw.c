/* SPDX-License-Identifier: MIT */
/*
 * bench_fw.c - whole firmware ticks on the golden scenario (bench_fw.h).
 */
#include "bench_fw.h"

#include "bench_clock.h"
#include "mock_can.h"

void bench_fw_ticks(fw_state_t *fw, fw_link_t link, bench_fw_counts_t *counts)
{
    const uint32_t tick_ms = fw_tick_ms();
    const uint32_t first = BENCH_FW_START_MS / tick_ms; /* the node's tick number of the first output */
    mock_can_reset("tx", tick_ms);
    (void)fw_init(fw, link);
    for (uint32_t k = 1U; k < first; k++) { /* wheels placed, inputs flowing, address claimed */
        mock_can_tick();
        fw_tick(fw);
    }
    counts->tick_ms = tick_ms;
    counts->ticks = BENCH_FW_WINDOW_MS / tick_ms;
    counts->phases = BENCH_FW_CYCLE_MS / tick_ms;
    counts->total = 0U;
    counts->worst = 0U;
    counts->worst_cycle = 0U;
    for (uint32_t p = 0U; p < BENCH_FW_CYCLE_MS; p++) {
        counts->by_phase[p] = 0U;
    }
    uint64_t cycle = 0U;
    for (uint32_t k = 0U; k < counts->ticks; k++) {
        mock_can_tick();
        const uint64_t t0 = bench_clock_counts();
        fw_tick(fw);
        const uint64_t c = bench_clock_counts() - t0;
        const uint32_t phase = (first + k) % counts->phases; /* by the node's tick number */
        counts->total += c;
        counts->worst = (c > counts->worst) ? c : counts->worst;
        counts->by_phase[phase] += c;
        cycle = (phase == 0U) ? c : (cycle + c);
        if (phase == (counts->phases - 1U)) {
            counts->worst_cycle = (cycle > counts->worst_cycle) ? cycle : counts->worst_cycle;
        }
    }
}
