/* Linker script for a Cortex-M4F drive controller: 1 MiB flash at 0x0,
 * 128 KiB SRAM at 0x20000000. QEMU's mps2-an386 board maps memory there, so
 * the same ELF runs on the bench target and under emulation. */
ENTRY(Reset_Handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 1024K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

/* The control cycle runs on this stack (main loop or timer interrupt). Its
 * deepest path is a START (wt_ctl_step -> the start job -> a cold IK):
 * ~9 KiB for the ur5 at -O2/-O3, measured by the M4F bench's high-water
 * mark (make arm-ctl-check fails if the paint's last word is gone). */
_stack_size = 16K;

SECTIONS
{
    .text :
    {
        KEEP(*(.isr_vector))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

    _sidata = LOADADDR(.data);
    .data :
    {
        . = ALIGN(4);
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) :
    {
        . = ALIGN(4);
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    .stack (NOLOAD) :
    {
        . = ALIGN(8);
        _sstack = .;
        . = . + _stack_size;
        . = ALIGN(8);
        _estack = .;
    } > RAM

    /* No heap: the firmware allocates nothing. */
    /DISCARD/ : { *(.note.*) }
}
