#include "semihost.h"

#include <stdint.h>

static int call(int op, const void *arg)
{
    register int r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write0(const char *s) { (void)call(0x04, s); }

void semihost_write_int(long v)
{
    char buf[24];
    int i = 23;
    buf[i] = '\0';
    const int neg = v < 0;
    unsigned long u = neg ? (unsigned long)(-(v + 1)) + 1u : (unsigned long)v;
    do { buf[--i] = (char)('0' + (int)(u % 10u)); u /= 10u; } while (u && i > 1);
    if (neg) buf[--i] = '-';
    semihost_write0(&buf[i]);
}

void semihost_write_float(float v)
{
    if (__builtin_isnan(v)) { semihost_write0("nan"); return; }
    if (v < 0.0f) { semihost_write0("-"); v = -v; }
    if (v > 1e9f) { semihost_write0("big"); return; }
    const long ip = (long)v;
    long frac = (long)((v - (float)ip) * 1000000.0f + 0.5f);
    long ipart = ip;
    if (frac >= 1000000) { frac -= 1000000; ++ipart; }
    semihost_write_int(ipart);
    char buf[8] = ".000000";
    for (int i = 6; i >= 1; --i) { buf[i] = (char)('0' + (int)(frac % 10)); frac /= 10; }
    semihost_write0(buf);
}

void semihost_exit(int code)
{
    /* SYS_EXIT_EXTENDED-free form: ADP_Stopped_ApplicationExit with a code
     * needs the 2-word block on AArch32. */
    static uint32_t block[2];
    block[0] = 0x20026u; /* ADP_Stopped_ApplicationExit */
    block[1] = (uint32_t)code;
    (void)call(0x20, block); /* SYS_EXIT_EXTENDED */
    (void)call(0x18, (const void *)0x20026u);
    for (;;) {}
}
