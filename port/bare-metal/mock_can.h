/* SPDX-License-Identifier: MIT */
/* mock_can.h - a scripted CAN peer for the emulated target and the host:
 * plays golden_scenario.h into the receive queue at its ticks (raw values packed by the
 * codec as a vehicle would, from source address 0x27) and prints every
 * transmitted frame; built with MOCK_CAN_LOG_RX it prints the frames it
 * plays as well ("rx TAG" and a candump -L line). */
#ifndef MOCK_CAN_H
#define MOCK_CAN_H

#include <stdint.h>

/* Restarts the script; tag prefixes the printed TX lines, and each tick
 * is tick_ms of its clock. */
void mock_can_reset(const char *tag, uint32_t tick_ms);
/* Advances the script's clock by one tick (the platform's wait_tick calls it). */
void mock_can_tick(void);
/* The script's clock in ms, and its tick. */
uint32_t mock_can_now(void);
uint32_t mock_can_tick_ms(void);

#endif
