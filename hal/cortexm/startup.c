/* startup.c — reset handler and vector table for the Cortex-M4F/M3 targets.
 * Copies .data, zeroes .bss, enables the FPU (M4F), calls main(), and on
 * return reports main's value through semihosting (when a debugger or QEMU
 * listens) or parks the core. */
#include <stdint.h>

#include "semihost.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);

void Reset_Handler(void);
void Default_Handler(void);
void SysTick_Handler(void) __attribute__((weak, alias("Default_Handler")));

__attribute__((noreturn)) void Reset_Handler(void)
{
    const uint32_t *src = &_sidata;
    /* the linker script's section bounds: one object to the linker, two symbols to C */
    /* cppcheck-suppress comparePointers */
    for (uint32_t *dst = &_sdata; dst < &_edata;) *dst++ = *src++;
    /* cppcheck-suppress comparePointers */
    for (uint32_t *dst = &_sbss; dst < &_ebss;) *dst++ = 0u;
#if defined(__ARM_FP)
    /* CPACR: full access to CP10 and CP11 (the FPU). */
    *(volatile uint32_t *)0xE000ED88u |= (0xFu << 20);
    __asm volatile("dsb\n\tisb");
#endif
    const int rc = main();
    semihost_exit(rc);
    for (;;) __asm volatile("wfi");
}

void Default_Handler(void)
{
    semihost_write0("unexpected exception\n");
    semihost_exit(99);
    for (;;) {}
}

__attribute__((section(".isr_vector"), used)) static const void *const vectors[16] = {
    &_estack,
    (const void *)Reset_Handler,
    (const void *)Default_Handler, /* NMI */
    (const void *)Default_Handler, /* HardFault */
    (const void *)Default_Handler, /* MemManage */
    (const void *)Default_Handler, /* BusFault */
    (const void *)Default_Handler, /* UsageFault */
    0, 0, 0, 0,
    (const void *)Default_Handler, /* SVCall */
    (const void *)Default_Handler, /* DebugMon */
    0,
    (const void *)Default_Handler, /* PendSV */
    (const void *)SysTick_Handler,
};
