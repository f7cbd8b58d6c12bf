/* wt_lcm_link.c — LCM transport for weldtrack. See wt_lcm_link.h. */
#define _GNU_SOURCE /* ppoll */
#include "wt_lcm_link.h"

#include <errno.h>
#include <poll.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "wt_lcm_log.h"

typedef struct {
    wt_lcm_any msg;
    bool have;
    bool fresh;          /* stored since the last take */
    wt_lcm_rx_stats st;
} mailbox;

struct wt_lcm_link {
    lcm_t *lcm;
    unsigned rx_mask;
    lcm_subscription_t *subs[WT_LCM_KIND_COUNT];
    mailbox mb[WT_LCM_KIND_COUNT];
    int64_t tx_seq[WT_LCM_KIND_COUNT];
    wt_lcm_log *log;
    wt_lcm_rx_hook hook;
    void *hook_user;
    /* lockstep */
    int64_t want_cmd_seq;        /* controller: the seq awaited, 0 = not waiting */
    bool got_reply;
    wt_lcm_joint_state reply;
    int64_t last_cmd_seq;        /* simulator: seq of the command last taken, 0 = none */
    wt_lcm_lockstep_stats ls;
};

static bool kind_ok(wt_lcm_kind k) { return (int)k >= 0 && k < WT_LCM_KIND_COUNT; }

/* One received message: decode, sequence bookkeeping, mailbox, log, lockstep. */
static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    wt_lcm_link *l = user;
    const int k = wt_lcm_kind_of_channel(channel);
    if (k < 0) return;
    mailbox *mb = &l->mb[k];
    wt_lcm_any m;
    if (rbuf->data_size == 0 || wt_lcm_decode((wt_lcm_kind)k, rbuf->data, rbuf->data_size, &m) != 0) {
        mb->st.invalid++;
        return;
    }
    const int64_t seq = wt_lcm_msg_seq((wt_lcm_kind)k, &m);
    if (seq < 1) {
        mb->st.invalid++;
        return;
    }
    if (mb->have) {
        const int64_t prev = mb->st.seq;
        if (seq == prev + 1) {
        } else if (seq > prev + 1) {
            mb->st.lost += (uint64_t)(seq - prev - 1);
        } else if (seq == 1) {
            mb->st.restarts++;
        } else {
            mb->st.out_of_order++;
            return;
        }
    }
    memcpy(&mb->msg, &m, wt_lcm_msg_size((wt_lcm_kind)k)); /* this kind's part only (ctrl_cmd is large) */
    mb->have = true;
    mb->fresh = true;
    mb->st.seq = seq;
    mb->st.rx_mono_us = wt_mono_us();
    mb->st.rx_wall_us = rbuf->recv_utime;
    mb->st.received++;
    /* a kind this link also publishes is logged once, when sent (memq and
     * multicast loopback deliver our own messages back) */
    if (l->log && l->tx_seq[k] == 0)
        wt_lcm_log_write_raw(l->log, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
    if (k == WT_LCM_JOINT_STATE && l->want_cmd_seq != 0) {
        if (m.joint_state.cmd_seq == l->want_cmd_seq) {
            l->reply = m.joint_state;
            l->got_reply = true;
            mb->fresh = false;
        } else {
            l->ls.stale++;
        }
    }
    if (l->hook) l->hook(l->hook_user, (wt_lcm_kind)k, &m);
}

int wt_lcm_link_open(wt_lcm_link **out, const char *url, unsigned rx_mask)
{
    if (!out) return -EINVAL;
    *out = NULL;
    if (rx_mask & ~WT_LCM_ALL_KINDS) return -EINVAL;
    wt_lcm_link *l = calloc(1, sizeof *l);
    if (!l) return -ENOMEM;
    l->lcm = lcm_create(url);
    if (!l->lcm) {
        free(l);
        return -ECONNREFUSED;
    }
    l->rx_mask = rx_mask;
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
        if (!(rx_mask & WT_LCM_BIT(k))) continue;
        /* The channel name is a regex to LCM: ours are plain [A-Z_]. */
        l->subs[k] = lcm_subscribe(l->lcm, wt_lcm_channel((wt_lcm_kind)k), on_message, l);
        if (!l->subs[k]) {
            wt_lcm_link_close(l);
            return -ENOMEM;
        }
        /* Latest-value semantics: LCM's per-subscription queue (default 30)
         * only matters between two polls; keep its default. */
    }
    *out = l;
    return 0;
}

void wt_lcm_link_close(wt_lcm_link *l)
{
    if (!l) return;
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k)
        if (l->subs[k]) lcm_unsubscribe(l->lcm, l->subs[k]);
    lcm_destroy(l->lcm);
    free(l);
}

int wt_lcm_link_set_queue(wt_lcm_link *l, wt_lcm_kind kind, int capacity)
{
    if (!l || !kind_ok(kind) || !l->subs[kind] || capacity < 0) return -EINVAL;
    return lcm_subscription_set_queue_capacity(l->subs[kind], capacity) == 0 ? 0 : -EINVAL;
}

void wt_lcm_link_set_log(wt_lcm_link *l, wt_lcm_log *log)
{
    if (l) l->log = log;
}

void wt_lcm_link_set_rx_hook(wt_lcm_link *l, wt_lcm_rx_hook hook, void *user)
{
    if (!l) return;
    l->hook = hook;
    l->hook_user = user;
}

int wt_lcm_link_fd(const wt_lcm_link *l) { return l ? lcm_get_fileno(l->lcm) : -1; }

int wt_lcm_publish_raw(wt_lcm_link *l, const char *channel, const void *data, size_t len)
{
    if (!l || !channel || !*channel || (!data && len) || len > (size_t)INT32_MAX) return -EINVAL;
    if (lcm_publish(l->lcm, channel, data, (unsigned int)len) != 0) return -EIO;
    return 0;
}

int wt_lcm_publish(wt_lcm_link *l, wt_lcm_kind kind, const void *msg, int64_t *seq_out)
{
    if (!l || !kind_ok(kind) || !msg) return -EINVAL;
    wt_lcm_any m;
    memcpy(&m, msg, wt_lcm_msg_size(kind));
    const int64_t seq = l->tx_seq[kind] + 1;
    wt_lcm_msg_set_seq(kind, &m, seq);
    unsigned char buf[WT_LCM_MSG_MAX];
    const int n = wt_lcm_encode(kind, &m, buf, sizeof buf);
    if (n < 0) return -EINVAL;
    const char *ch = wt_lcm_channel(kind);
    if (lcm_publish(l->lcm, ch, buf, (unsigned int)n) != 0) return -EIO;
    l->tx_seq[kind] = seq;
    if (seq_out) *seq_out = seq;
    if (l->log) wt_lcm_log_write_raw(l->log, ch, buf, (size_t)n, wt_wall_us());
    return 0;
}

int64_t wt_lcm_tx_count(const wt_lcm_link *l, wt_lcm_kind kind)
{
    return l && kind_ok(kind) ? l->tx_seq[kind] : 0;
}

/* Wait until the LCM fd is readable or the deadline (monotonic µs) passes.
 * 1 readable, 0 timeout, -EIO. */
static int wait_readable(wt_lcm_link *l, int64_t deadline_us)
{
    const int fd = lcm_get_fileno(l->lcm);
    if (fd < 0) return -EIO;
    for (;;) {
        int64_t left = deadline_us - wt_mono_us();
        if (left < 0) left = 0;
        struct pollfd p = {.fd = fd, .events = POLLIN, .revents = 0};
        const struct timespec ts = {.tv_sec = (time_t)(left / 1000000), .tv_nsec = (long)(left % 1000000) * 1000};
        const int r = ppoll(&p, 1, &ts, NULL);
        if (r > 0) return (p.revents & (POLLERR | POLLNVAL)) ? -EIO : 1;
        if (r == 0) return 0;
        if (errno != EINTR) return -EIO;
        if (left == 0) return 0;
    }
}

/* Handle one message if one is pending (never blocks). 1, 0 none, -EIO. */
static int handle_one(wt_lcm_link *l)
{
    const int r = lcm_handle_timeout(l->lcm, 0);
    return r > 0 ? 1 : r == 0 ? 0 : -EIO;
}

/* Drain up to max pending messages. Count or -EIO. */
static int drain(wt_lcm_link *l, int max)
{
    int n = 0;
    while (n < max) {
        const int r = handle_one(l);
        if (r < 0) return r;
        if (r == 0) break;
        ++n;
    }
    return n;
}

int wt_lcm_link_poll(wt_lcm_link *l, int64_t timeout_us)
{
    if (!l || timeout_us < 0) return -EINVAL;
    if (timeout_us > 0) {
        const int w = wait_readable(l, wt_mono_us() + timeout_us);
        if (w <= 0) return w;
    }
    return drain(l, WT_LCM_POLL_MAX);
}

int wt_lcm_take(wt_lcm_link *l, wt_lcm_kind kind, void *msg, wt_lcm_rx_stats *st)
{
    if (!l || !kind_ok(kind) || !msg || !(l->rx_mask & WT_LCM_BIT(kind))) return -EINVAL;
    mailbox *mb = &l->mb[kind];
    if (st) *st = mb->st;
    if (!mb->have) return -ENODATA;
    memcpy(msg, &mb->msg, wt_lcm_msg_size(kind));
    const int fresh = mb->fresh ? 1 : 0;
    mb->fresh = false;
    return fresh;
}

int wt_lcm_rx_stats_get(const wt_lcm_link *l, wt_lcm_kind kind, wt_lcm_rx_stats *st)
{
    if (!l || !kind_ok(kind) || !st) return -EINVAL;
    *st = l->mb[kind].st;
    return 0;
}

/* Handle messages until done() or the deadline. 0 done, -ETIMEDOUT, -EIO. */
static int wait_for(wt_lcm_link *l, int64_t deadline_us, bool (*done)(const wt_lcm_link *))
{
    for (;;) {
        /* one message at a time, so a reply is seen before anything overwrites it */
        for (int i = 0; i < WT_LCM_POLL_MAX && !done(l); ++i) {
            const int r = handle_one(l);
            if (r < 0) return r;
            if (r == 0) break;
        }
        if (done(l)) return 0;
        /* a steady stream of other messages must not extend the wait */
        if (wt_mono_us() >= deadline_us) return -ETIMEDOUT;
        const int w = wait_readable(l, deadline_us);
        if (w < 0) return w;
        if (w == 0) {
            /* a last look: the fd may have become readable at the deadline */
            const int r = handle_one(l);
            if (r < 0) return r;
            return done(l) ? 0 : -ETIMEDOUT;
        }
    }
}

static bool reply_arrived(const wt_lcm_link *l) { return l->got_reply; }
static bool cmd_arrived(const wt_lcm_link *l) { return l->mb[WT_LCM_MOTOR_CMD].fresh; }

int wt_lcm_lockstep_exchange(wt_lcm_link *l, const wt_lcm_motor_cmd *cmd, wt_lcm_joint_state *reply,
                             int64_t timeout_us, int64_t *seq_out)
{
    if (!l || !cmd || !reply || timeout_us < 0 || !(l->rx_mask & WT_LCM_BIT(WT_LCM_JOINT_STATE)))
        return -EINVAL;
    const int64_t deadline = wt_mono_us() + timeout_us;
    int64_t k = 0;
    /* Anything already queued answers an older command: handle it first so
     * it cannot be taken for the answer to this one. */
    l->want_cmd_seq = INT64_MAX;
    int st = drain(l, WT_LCM_POLL_MAX);
    l->want_cmd_seq = 0;
    if (st < 0) return st;
    st = wt_lcm_publish(l, WT_LCM_MOTOR_CMD, cmd, &k);
    if (st != 0) return st;
    if (seq_out) *seq_out = k;
    l->want_cmd_seq = k;
    l->got_reply = false;
    st = wait_for(l, deadline, reply_arrived);
    l->want_cmd_seq = 0;
    if (st == 0) {
        *reply = l->reply;
        l->ls.exchanges++;
    } else if (st == -ETIMEDOUT) {
        l->ls.timeouts++;
    }
    return st;
}

int wt_lcm_lockstep_wait_cmd(wt_lcm_link *l, wt_lcm_motor_cmd *cmd, int64_t timeout_us)
{
    if (!l || !cmd || timeout_us < 0 || !(l->rx_mask & WT_LCM_BIT(WT_LCM_MOTOR_CMD))) return -EINVAL;
    int st = wait_for(l, wt_mono_us() + timeout_us, cmd_arrived);
    if (st != 0) return st;
    /* take the newest of what is pending (latest value) */
    st = drain(l, WT_LCM_POLL_MAX);
    if (st < 0) return st;
    if (wt_lcm_take(l, WT_LCM_MOTOR_CMD, cmd, NULL) != 1) return -EIO;
    l->last_cmd_seq = cmd->seq;
    l->ls.commands++;
    return 0;
}

int wt_lcm_lockstep_reply(wt_lcm_link *l, const wt_lcm_joint_state *state, int64_t *seq_out)
{
    if (!l || !state) return -EINVAL;
    if (l->last_cmd_seq == 0) return -EAGAIN;
    wt_lcm_joint_state js = *state;
    js.cmd_seq = l->last_cmd_seq;
    const int st = wt_lcm_publish(l, WT_LCM_JOINT_STATE, &js, seq_out);
    if (st == 0) l->ls.replies++;
    return st;
}

int wt_lcm_lockstep_stats_get(const wt_lcm_link *l, wt_lcm_lockstep_stats *st)
{
    if (!l || !st) return -EINVAL;
    *st = l->ls;
    return 0;
}
