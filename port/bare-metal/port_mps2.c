/* SPDX-License-Identifier: MIT */
/*
 * port_mps2.c - tire_port.h on QEMU's mps2-an386: SysTick at 1 kHz from the
 * 25 MHz system clock, a tick every mock_can_tick_ms() of them, the scripted
 * CAN peer, no watchdog. On a real part
 * replace the CAN functions by the controller driver and kick the watchdog.
 */
#include "mock_can.h"
#include "tire_port.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010UL)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014UL)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018UL)
#define SYSCLK_HZ 25000000UL /* MPS2 AN386 */
#define TICK_RELOAD ((SYSCLK_HZ / 1000UL) - 1UL)

static volatile uint32_t ms_ticks;
static uint32_t seen_ticks;
static int started;

void SysTick_Handler(void);
void SysTick_Handler(void)
{
    ms_ticks++;
}

static void systick_start(void)
{
    SYST_RVR = TICK_RELOAD;
    SYST_CVR = 0U;
    SYST_CSR = 0x7U; /* processor clock, interrupt, enable */
    started = 1;
}

void tire_port_wait_tick(void)
{
    if (!started) {
        systick_start();
    }
    while ((ms_ticks - seen_ticks) < mock_can_tick_ms()) {
        __asm volatile("wfi");
    }
    seen_ticks += mock_can_tick_ms();
    mock_can_tick();
}

void tire_port_watchdog_kick(void)
{
}

uint32_t tire_port_time_us(void)
{
    const uint32_t ms = ms_ticks;
    const uint32_t sub = (TICK_RELOAD - SYST_CVR) / (SYSCLK_HZ / 1000000UL);
    return (ms * 1000U) + sub;
}
