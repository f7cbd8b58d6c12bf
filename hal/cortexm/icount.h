/*
 * icount.h — instruction counts on the bare-metal images under QEMU with
 * `-icount shift=0` (one instruction per virtual nanosecond): SysTick on the
 * processor clock, 24-bit, counting down; a calibration loop of known length
 * (2 instructions per round) converts ticks to instructions. Header only, for
 * benchmark images (tests/feat/m4f_feat.c; the older benches carry their own
 * copy of the same few lines). Measures spans below 2^24 ticks.
 */
#ifndef WT_ICOUNT_H
#define WT_ICOUNT_H

#include <stdint.h>

#define WT_SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define WT_SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define WT_SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static inline uint32_t icount_ticks(void) { return WT_SYST_CVR; }
static inline uint32_t icount_since(uint32_t t0) { return (t0 - WT_SYST_CVR) & 0xFFFFFFu; }

/* Start SysTick and return instructions per tick (0: SysTick does not run). */
static inline float icount_start(void)
{
    WT_SYST_RVR = 0xFFFFFFu;
    WT_SYST_CVR = 0;
    WT_SYST_CSR = 5u; /* enable, processor clock, no interrupt */
    uint32_t n = 200000u;
    const uint32_t t0 = icount_ticks();
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n));
    const uint32_t dt = icount_since(t0);
    return dt ? 400000.0f / (float)dt : 0.0f;
}

#endif
