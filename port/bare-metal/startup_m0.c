/* SPDX-License-Identifier: MIT */
/*
 * startup_m0.c - Cortex-M0 (ARMv6-M) reset and vector table: copies .data
 * from flash, clears .bss, then hands over to newlib's crt0 (_start:
 * semihosting handles, constructors, main, exit). The M4F's startup.c does
 * the same plus the FPU enable, whose register (CPACR) ARMv6-M does not have.
 * QEMU's microbit (nRF51) loads the image; a real part boots the same way.
 */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void _start(void); /* newlib crt0 */
void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

void Reset_Handler(void)
{
    /* Newlib's crt0 does not copy .data: do it before anything reads it. */
    const uint32_t *src = &_sidata;
    for (uint32_t *dst = &_sdata; dst < &_edata; dst++) {
        *dst = *src++;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss; dst++) {
        *dst = 0U;
    }
    _start();
    for (;;) {
    }
}

void Default_Handler(void)
{
    for (;;) {
    }
}

/* The ARMv6-M exception table: initial stack pointer, reset, NMI, HardFault,
 * reserved entries, SVCall, PendSV, SysTick (ARMv6-M ARM, B1.5.2). */
__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Default_Handler, Default_Handler, 0, 0, 0, 0,
    0, 0, 0, Default_Handler, 0, 0, Default_Handler, SysTick_Handler,
};
