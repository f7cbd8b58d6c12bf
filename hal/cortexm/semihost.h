/*
 * semihost.h — ARM semihosting, the bare-metal target's only console.
 * Output reaches the debugger, or QEMU's stderr with
 * `-semihosting-config enable=on,target=native`. Without a debugger attached
 * on real hardware a BKPT would halt, so production builds must not call
 * these (the self-test and benchmark images do).
 */
#ifndef WT_SEMIHOST_H
#define WT_SEMIHOST_H

void semihost_write0(const char *s);
/* Print a float with 6 significant digits, no libc. */
void semihost_write_float(float v);
void semihost_write_int(long v);
__attribute__((noreturn)) void semihost_exit(int code);

#endif
