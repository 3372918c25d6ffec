/* SPDX-License-Identifier: MIT */
/*
 * tire_port.h - the hardware boundary of the reference firmware: what an
 * integrator implements for their MCU (docs/porting.md "The hardware boundary"). No vendor HAL
 * behind it in this project; port_mps2.c runs it on QEMU's mps2-an386 with a
 * scripted CAN peer, port_free.c runs the same firmware free-running (host, benchmark).
 */
#ifndef TIRE_PORT_H
#define TIRE_PORT_H

#include <stdbool.h>
#include <stdint.h>

#include "tire_can.h"

/* Queues a frame for transmission without blocking: 0, or < 0 when the
 * controller's mailboxes are full (the node offers it again next tick,
 * unless a newer value of the same message replaces it). */
int tire_port_can_send(const tire_can_frame_t *frame);

/* Next received frame, false when none is waiting (call from the main loop;
 * an RX interrupt would fill the queue this reads). */
bool tire_port_can_receive(tire_can_frame_t *frame);

/* Blocks until the next tick of the fixed-rate timer (SysTick). */
void tire_port_wait_tick(void);

/* Called once after every complete tick. */
void tire_port_watchdog_kick(void);

/* Monotonic microseconds (wraps). */
uint32_t tire_port_time_us(void);

#endif
