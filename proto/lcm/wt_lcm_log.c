/* wt_lcm_log.c — LCM event logs through liblcm's eventlog API. See wt_lcm_log.h. */
#include "wt_lcm_log.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

struct wt_lcm_log {
    lcm_eventlog_t *ev;
    int64_t last_utime;
    uint64_t events;
    uint64_t reordered;
    int err;                  /* first error, sticky */
};

int wt_lcm_log_open(wt_lcm_log **out, const char *path)
{
    if (!out) return -EINVAL;
    *out = NULL;
    if (!path || !*path) return -EINVAL;
    wt_lcm_log *log = calloc(1, sizeof *log);
    if (!log) return -ENOMEM;
    errno = 0;
    log->ev = lcm_eventlog_create(path, "w");
    if (!log->ev) {
        const int e = errno ? errno : EIO;
        free(log);
        return -e;
    }
    log->last_utime = INT64_MIN;
    *out = log;
    return 0;
}

int wt_lcm_log_write_raw(wt_lcm_log *log, const char *channel, const void *data, size_t len,
                         int64_t utime)
{
    if (!log || !channel || (!data && len) || len > INT32_MAX) return -EINVAL;
    const size_t chlen = strlen(channel);
    if (chlen == 0 || chlen > 255) return -EINVAL;  /* LCM's channel limit */
    if (log->err) return log->err;
    if (utime < log->last_utime) {
        utime = log->last_utime;
        log->reordered++;
    }
    lcm_eventlog_event_t e;
    memset(&e, 0, sizeof e);
    e.eventnum = (int64_t)log->events;
    e.timestamp = utime;
    e.channellen = (int32_t)chlen;
    e.datalen = (int32_t)len;
    e.channel = (char *)(uintptr_t)channel;      /* not modified by the writer */
    e.data = (void *)(uintptr_t)data;
    if (lcm_eventlog_write_event(log->ev, &e) != 0) {
        log->err = -EIO;
        return log->err;
    }
    log->last_utime = utime;
    log->events++;
    return 0;
}

int wt_lcm_log_write(wt_lcm_log *log, wt_lcm_kind kind, const void *msg, int64_t utime)
{
    if (!log) return -EINVAL;
    unsigned char buf[WT_LCM_MSG_MAX];
    const int n = wt_lcm_encode(kind, msg, buf, sizeof buf);
    if (n < 0) return n == -ENOSPC ? -EINVAL : n;
    return wt_lcm_log_write_raw(log, wt_lcm_channel(kind), buf, (size_t)n, utime);
}

uint64_t wt_lcm_log_events(const wt_lcm_log *log) { return log ? log->events : 0; }
uint64_t wt_lcm_log_reordered(const wt_lcm_log *log) { return log ? log->reordered : 0; }

int wt_lcm_log_close(wt_lcm_log *log)
{
    if (!log) return 0;
    int st = log->err;
    /* lcm_eventlog_destroy fcloses without reporting; flush first to see errors. */
    if (fflush(log->ev->f) != 0 && st == 0) st = -EIO;
    if (ferror(log->ev->f) && st == 0) st = -EIO;
    lcm_eventlog_destroy(log->ev);
    free(log);
    return st;
}

/* ------------------------------------------------------------ reading */
struct wt_lcm_logr {
    lcm_eventlog_t *ev;
};

int wt_lcm_logr_open(wt_lcm_logr **out, const char *path)
{
    if (!out) return -EINVAL;
    *out = NULL;
    if (!path) return -EINVAL;
    wt_lcm_logr *r = calloc(1, sizeof *r);
    if (!r) return -ENOMEM;
    errno = 0;
    r->ev = lcm_eventlog_create(path, "r");
    if (!r->ev) {
        const int e = errno ? errno : EIO;
        free(r);
        return -e;
    }
    *out = r;
    return 0;
}

int wt_lcm_logr_next(wt_lcm_logr *r, wt_lcm_log_event *ev)
{
    if (!r || !ev) return -EINVAL;
    lcm_eventlog_event_t *e = lcm_eventlog_read_next_event(r->ev);
    if (!e) return 0;
    memset(ev, 0, sizeof *ev);
    ev->eventnum = e->eventnum;
    ev->utime = e->timestamp;
    const size_t chlen = e->channellen > 0 ? (size_t)e->channellen : 0;
    const size_t n = chlen < sizeof ev->channel - 1 ? chlen : sizeof ev->channel - 1;
    memcpy(ev->channel, e->channel, n);
    ev->channel[n] = '\0';
    ev->len = e->datalen > 0 ? (size_t)e->datalen : 0;
    ev->kind = n == chlen ? wt_lcm_kind_of_channel(ev->channel) : -1;
    ev->decode_status = ev->kind >= 0 ? wt_lcm_decode((wt_lcm_kind)ev->kind, e->data, ev->len, &ev->msg)
                                      : 0;
    lcm_eventlog_free_event(e);
    return 1;
}

void wt_lcm_logr_close(wt_lcm_logr *r)
{
    if (!r) return;
    lcm_eventlog_destroy(r->ev);
    free(r);
}
