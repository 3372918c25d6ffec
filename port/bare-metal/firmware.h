/* SPDX-License-Identifier: MIT */
/*
 * firmware.h - the reference main loop: the portable node (core/tire_node.h)
 * between the tire_port.h boundary and the model. Every tick: hand the
 * received frames to the node, tick it, offer its frames to the controller.
 */
#ifndef FIRMWARE_H
#define FIRMWARE_H

#include <stdint.h>

#include "tire.h"
#include "tire_node.h"

#ifndef FW_WHEELS
#define FW_WHEELS 4U /* compile-time: wheels on this controller */
#endif

/* The TireCommand LinkModel ids of the links the firmware carries; built
 * with TIRE_NODE_Q=1 (the integer node, tire_node.h), both LSSVM ids run
 * the map's integer evaluation. */
typedef enum { FW_LINK_BASELINE = 0, FW_LINK_LSSVM, FW_LINK_LSSVM_Q } fw_link_t;

typedef struct {
    tire_node_t node;
} fw_state_t;

/* The node's tick of fw_init, ms: tire_node_config_default's. */
uint32_t fw_tick_ms(void);

/* The node's defaults (fw_tick_ms, outputs every 10 ms, J1939 at 0x8A with
 * the default NAME, inputs from any source address), FW_WHEELS wheels,
 * starting on `link`; hands the Address Claimed to the controller at once,
 * so the 250 ms wait runs from before the first tick. TIRE_OK or the node's
 * negative code. */
int8_t fw_init(fw_state_t *fw, fw_link_t link);
/* One tick: drain received frames, tick the node, transmit what is due. */
void fw_tick(fw_state_t *fw);

#endif
