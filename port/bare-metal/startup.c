/* SPDX-License-Identifier: MIT */
/*
 * startup.c - Cortex-M4F reset and vector table for the reference
 * integration: copies .data from flash, clears .bss, enables the FPU, then
 * hands over to the C library's start-up (newlib's crt0: semihosting
 * handles, constructors, main, exit). QEMU's mps2-an386 loads the image;
 * a real part boots the same way from flash.
 */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void _start(void); /* newlib crt0 */
void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88UL)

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
    /* CP10 and CP11 full access: the FPU, before the first float instruction. */
    SCB_CPACR |= (0xFUL << 20U);
    __asm volatile("dsb\n isb" ::: "memory");
    _start();
    for (;;) {
    }
}

void Default_Handler(void)
{
    for (;;) {
    }
}

/* MISRA C:2012 Rule 11.1 deviation: the vector table holds the initial stack
 * pointer and handler addresses as the hardware reads them. */
__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler,           Default_Handler, 0,              0,              0,
    0,                         Default_Handler, Default_Handler, 0,             Default_Handler,
    SysTick_Handler,
};
