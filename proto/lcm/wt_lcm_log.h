/*
 * wt_lcm_log.h — LCM log files of weldtrack messages: write (what
 * `weldtrack run --log FILE` records) and read back (host only).
 *
 * The file is LCM's event log format, written through liblcm's
 * lcm_eventlog API — the format lcm-logger writes and lcm-logplayer,
 * lcm-logplayer-gui, lcm-spy (via a log URL) and Python's lcm.EventLog read.
 * Each event: event number (0, 1, … in file order), timestamp (µs since the
 * epoch: lcm-logger records the receive time; we record the time given, see
 * wt_lcm_link_set_log for the link's choice), channel, the encoded message.
 * lcm-logplayer replays events at the pace of their timestamps, so they are
 * written in non-decreasing time order (an earlier time is raised to the
 * previous one and counted in `reordered`).
 *
 * Cost: a write is one buffered fwrite (O(message size)); events reach the
 * disk at the stdio buffer's pace and at close. A write error is sticky:
 * further writes fail with the first error, close reports it.
 * Not thread-safe. Errors: negative errno (-EINVAL, -ENOMEM, -EIO, open's errno).
 */
#ifndef WT_LCM_LOG_H
#define WT_LCM_LOG_H

#include <stddef.h>
#include <stdint.h>

#include "wt_lcm_msg.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wt_lcm_log wt_lcm_log;

/* Create (truncate) path for writing. 0 or -errno; *out NULL on failure. */
int wt_lcm_log_open(wt_lcm_log **out, const char *path);
/* Write one event of bytes as they are. 0, -EINVAL, -EIO. */
int wt_lcm_log_write_raw(wt_lcm_log *log, const char *channel, const void *data, size_t len,
                         int64_t utime);
/* Encode msg (the kind's plain struct, seq as it is) and write it on its
 * channel. 0, -EINVAL (bad kind or msg invalid), -EIO. */
int wt_lcm_log_write(wt_lcm_log *log, wt_lcm_kind kind, const void *msg, int64_t utime);
/* Events written so far, and events whose time was raised to keep order. */
uint64_t wt_lcm_log_events(const wt_lcm_log *log);
uint64_t wt_lcm_log_reordered(const wt_lcm_log *log);
/* Flush, close, free (NULL: 0). 0, or the first write/close error. */
int wt_lcm_log_close(wt_lcm_log *log);

/* ---- reading ---- */
typedef struct wt_lcm_logr wt_lcm_logr;

typedef struct {
    int64_t eventnum;
    int64_t utime;                 /* event time, µs */
    char channel[64];              /* truncated if longer */
    int kind;                      /* wt_lcm_kind, or -1 for a channel not weldtrack's */
    int decode_status;             /* 0, or wt_lcm_decode's error (msg then undefined) */
    size_t len;                    /* bytes of the encoded message */
    wt_lcm_any msg;                /* decoded when kind >= 0 and decode_status == 0 */
} wt_lcm_log_event;

int wt_lcm_logr_open(wt_lcm_logr **out, const char *path);
/* Next event: 1 (ev filled), 0 at the end of the file (liblcm's reader also
 * ends at a truncated or corrupt tail), -EINVAL. */
int wt_lcm_logr_next(wt_lcm_logr *r, wt_lcm_log_event *ev);
void wt_lcm_logr_close(wt_lcm_logr *r);

#ifdef __cplusplus
}
#endif
#endif
