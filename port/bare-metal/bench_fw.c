/* SPDX-License-Identifier: MIT */
/*
 * bench_fw.c - whole firmware ticks on the golden scenario (bench_fw.h).
 */
#include "bench_fw.h"

#include "bench_clock.h"
#include "mock_can.h"

/* The firmware's window on the golden scenario (GOLDEN_ROWS: 600 ticks of
 * input): ticks 1 .. 249 before it (placement, the 250 ms address claim),
 * then ticks 250 .. 549. */
#define WARMUP_TICKS 249U

void bench_fw_ticks(fw_state_t *fw, fw_link_t link, bench_fw_counts_t *counts)
{
    mock_can_reset("tx");
    (void)fw_init(fw, link);
    for (unsigned k = 0; k < WARMUP_TICKS; k++) { /* wheels placed, inputs flowing, address claimed */
        mock_can_tick();
        fw_tick(fw);
    }
    counts->total = 0U;
    counts->worst = 0U;
    for (unsigned p = 0; p < BENCH_FW_PHASES; p++) {
        counts->by_phase[p] = 0U;
    }
    for (unsigned k = 0; k < BENCH_FW_MEASURED_TICKS; k++) {
        mock_can_tick();
        const uint64_t t0 = bench_clock_counts();
        fw_tick(fw);
        const uint64_t c = bench_clock_counts() - t0;
        counts->total += c;
        counts->worst = (c > counts->worst) ? c : counts->worst;
        counts->by_phase[(WARMUP_TICKS + 1U + k) % BENCH_FW_PHASES] += c; /* by the node's tick number */
    }
}
