/* SPDX-License-Identifier: MIT */
/*
 * nrf51.ld - memory map of the Nordic nRF51 (Cortex-M0) as QEMU's microbit
 * machine models it: 256 KiB flash at 0 (the vector table sits at its
 * start), 16 KiB RAM at 0x20000000. startup_m0.c copies .data and clears
 * .bss; newlib's crt0 (_start) and crti (_init, _fini) come from the C
 * library, which needs `end`/`__end__` for its heap.
 */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}

ENTRY(Reset_Handler)

/* Reserved for the main stack at the top of RAM; the heap (newlib's
 * printf buffers) grows from `end` towards it. */
_stack_size = 4K;

SECTIONS
{
    .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
    .text : {
        *(.text*)
        KEEP(*(.init))
        KEEP(*(.fini))
        *(.rodata*)
        . = ALIGN(4);
    } > FLASH
    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : {
        __exidx_start = .;
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
        __exidx_end = .;
    } > FLASH
    .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)); PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
    .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))); KEEP(*(.init_array*)); PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
    .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))); KEEP(*(.fini_array*)); PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

    _sidata = LOADADDR(.data);
    .data : {
        . = ALIGN(4);
        _sdata = .;
        *(.data*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) : {
        . = ALIGN(4);
        _sbss = .;
        __bss_start__ = .;
        *(.bss*)
        *(COMMON)
        . = ALIGN(4);
        _ebss = .;
        __bss_end__ = .;
    } > RAM

    . = ALIGN(8);
    end = .;
    _end = .;
    __end__ = .;
    _estack = ORIGIN(RAM) + LENGTH(RAM);
    _stack_limit = _estack - _stack_size;
    /* The static data and the stack reservation must leave room for the heap. */
    ASSERT(end + 1K <= _stack_limit, "nrf51.ld: .data + .bss leave less than 1 KiB of heap below the stack")
}
