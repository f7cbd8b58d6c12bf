/*
 * wt_clock.h — the host's clocks, read in one place: every host program,
 * HAL back end and protocol module that needs the time asks here, so there
 * is one definition of "monotonic" and "the thread's CPU time".
 *
 *   monotonic   CLOCK_MONOTONIC: wall time that never jumps (timeouts, pacing,
 *               the supervisor's heartbeat watchdog, record time stamps)
 *   thread CPU  CLOCK_THREAD_CPUTIME_ID: the calling thread's own execution time
 *               (a lockstep cycle's cost on a time-shared host)
 *
 * Host only (POSIX clock_gettime behind the functions; the header includes no
 * OS header). Cost: one vDSO call. Errors: wt_clock_read returns -errno (the
 * clock could not be read; *t untouched); the plain readers cannot fail on
 * Linux (CLOCK_MONOTONIC always exists) and return 0 if they ever did.
 */
#ifndef WT_CLOCK_H
#define WT_CLOCK_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { WT_CLOCK_MONO = 0, WT_CLOCK_THREAD_CPU } wt_clock_id;

/* The clock, ns. 0, or -errno. */
int wt_clock_read(wt_clock_id which, uint64_t *t_ns);

/* CLOCK_MONOTONIC in ns, µs and s. */
uint64_t wt_mono_ns(void);
int64_t wt_mono_us(void);
double wt_mono_s(void);

/* The wall clock (CLOCK_REALTIME), µs since the epoch (log time stamps). */
int64_t wt_wall_us(void);

#ifdef __cplusplus
}
#endif
#endif
