/* SPDX-License-Identifier: MIT */
/* port_free.c - tire_port.h with a free-running tick (as fast as the loop
 * runs): the host build of the firmware and the cost benchmark on the target. */
#include "mock_can.h"
#include "tire_port.h"

void tire_port_wait_tick(void)
{
    mock_can_tick();
}

void tire_port_watchdog_kick(void)
{
}

uint32_t tire_port_time_us(void)
{
    return mock_can_now() * 1000U;
}
