/* wt_clock.c — the host's clocks (wt_clock.h). */
#include "wt_clock.h"

#include <errno.h>
#include <time.h>

int wt_clock_read(wt_clock_id which, uint64_t *t_ns)
{
    struct timespec ts;
    if (clock_gettime(which == WT_CLOCK_THREAD_CPU ? CLOCK_THREAD_CPUTIME_ID : CLOCK_MONOTONIC, &ts) != 0) return -errno;
    *t_ns = (uint64_t)ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec;
    return 0;
}

uint64_t wt_mono_ns(void)
{
    uint64_t t = 0;
    wt_clock_read(WT_CLOCK_MONO, &t);
    return t;
}

int64_t wt_mono_us(void) { return (int64_t)(wt_mono_ns() / 1000u); }

double wt_mono_s(void) { return 1e-9 * (double)wt_mono_ns(); }

int64_t wt_wall_us(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_REALTIME, &ts) != 0) return 0;
    return (int64_t)ts.tv_sec * 1000000 + (int64_t)(ts.tv_nsec / 1000);
}
