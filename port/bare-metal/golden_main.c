/*
 * golden_main.c - the golden scenario through the firmware's CAN receive
 * path, on the emulated Cortex-M4 and on the host alike: the scripted peer
 * feeds wheel-state frames, the firmware steps and transmits, every frame is
 * printed. Fixed-point link first, then the float link.
 */
#include <stdio.h>

#include "firmware.h"
#include "mock_can.h"
#include "tire_port.h"

#define GOLDEN_TICKS 650U

static fw_state_t fw;

int main(void)
{
    static const fw_link_t links[2] = {FW_LINK_LSSVM_Q, FW_LINK_LSSVM};
    static const char *const tags[2] = {"fixed", "float"};
    for (unsigned l = 0; l < 2U; l++) {
        mock_can_reset(tags[l]);
        if (fw_init(&fw, links[l]) != TIRE_OK) {
            printf("fw_init failed\n");
            return 1;
        }
        for (unsigned k = 0; k < GOLDEN_TICKS; k++) {
            tire_port_wait_tick();
            fw_tick(&fw);
        }
        printf("%s done: %lu ticks, %lu frames accepted, %lu rejected\n", tags[l], (unsigned long)fw.ticks,
               (unsigned long)fw.rx_accepted, (unsigned long)fw.rx_rejected);
    }
    return 0;
}
