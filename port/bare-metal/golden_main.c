/* SPDX-License-Identifier: MIT */
/*
 * golden_main.c - the golden scenario through the firmware's CAN path, on
 * the emulated Cortex-M4 and on the host alike: the scripted peer feeds
 * wheel-state frames for 0.6 s, the firmware claims its address, steps and
 * transmits, every frame is printed. 900 ms of ticks: the 250 ms claim wait,
 * the scenario, and 0.3 s of stale outputs after it. Fixed-point link first,
 * then the float link; built as the integer node (TIRE_NODE_Q=1), the
 * LSSVM link first, then the Table 1 link, both on the integer tick.
 */
#include <stdio.h>

#include "firmware.h"
#include "mock_can.h"
#include "tire_port.h"

#define GOLDEN_MS 900U

static fw_state_t fw;

static unsigned long value(tire_node_value_t v)
{
    uint32_t x = 0U;
    (void)tire_node_value(&fw.node, v, &x);
    return (unsigned long)x;
}

int main(void)
{
#if TIRE_NODE_Q
    static const fw_link_t links[2] = {FW_LINK_LSSVM, FW_LINK_BASELINE};
    static const char *const tags[2] = {"int-lssvm", "int-baseline"};
#else
    static const fw_link_t links[2] = {FW_LINK_LSSVM_Q, FW_LINK_LSSVM};
    static const char *const tags[2] = {"fixed", "float"};
#endif
    for (unsigned l = 0; l < 2U; l++) {
        mock_can_reset(tags[l], fw_tick_ms());
        if (fw_init(&fw, links[l]) != TIRE_OK) {
            printf("fw_init failed\n");
            return 1;
        }
        for (uint32_t k = 0U; k < (GOLDEN_MS / fw_tick_ms()); k++) {
            tire_port_wait_tick();
            fw_tick(&fw);
        }
        const unsigned long rejected = value(TIRE_NODE_RX_BAD_CRC) + value(TIRE_NODE_RX_BAD_COUNTER) +
                                       value(TIRE_NODE_RX_BAD_LENGTH) + value(TIRE_NODE_RX_UNKNOWN_ID) +
                                       value(TIRE_NODE_RX_FOREIGN_SA);
        printf("%s done: %lu ticks, %lu frames accepted, %lu rejected, %lu stale events, source address 0x%02lX\n",
               tags[l], (unsigned long)tire_node_ticks(&fw.node), value(TIRE_NODE_RX_ACCEPTED), rejected,
               value(TIRE_NODE_STALE_EVENTS), value(TIRE_NODE_SOURCE_ADDRESS));
    }
    return 0;
}
