/*
 * firmware.h - the reference main loop: decodes wheel-state frames, steps one
 * model per wheel at the tick, sends forces every output cycle. Portable:
 * everything outside the core goes through tire_port.h.
 */
#ifndef FIRMWARE_H
#define FIRMWARE_H

#include <stdint.h>

#include "tire.h"
#include "tire_can.h"

#ifndef FW_WHEELS
#define FW_WHEELS 4U /* compile-time: wheels on this controller */
#endif
#define FW_TICK_MS 1U
#define FW_OUT_TICKS 10U   /* outputs every 10 ms */
#define FW_STALE_TICKS 30U /* 3 input cycles of 10 ms */

typedef enum { FW_LINK_BASELINE = 0, FW_LINK_LSSVM, FW_LINK_LSSVM_Q } fw_link_t;

typedef struct {
    tire_model_t model[FW_WHEELS];
    tire_input_t input[FW_WHEELS];
    tire_output_t output[FW_WHEELS];
    tire_e2e_rx_t rx[FW_WHEELS][2];
    uint32_t last_state_tick[FW_WHEELS];
    bool have_state[FW_WHEELS];
    uint8_t tx_counter[FW_WHEELS][2];
    tire_can_ids_t ids;
    uint32_t ticks;
    uint32_t rx_accepted;
    uint32_t rx_rejected;
} fw_state_t;

int8_t fw_init(fw_state_t *fw, fw_link_t link);
/* One tick: drain received frames, step every fresh wheel, send outputs when due. */
void fw_tick(fw_state_t *fw);

#endif
