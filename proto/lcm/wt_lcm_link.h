/*
 * wt_lcm_link.h — weldtrack's LCM transport: publish the message types,
 * receive them into latest-value mailboxes, count losses, and the lockstep
 * handshake between the controller and the simulator (host only).
 *
 * Users: the controller's back end (hal_lcm.h, `weldtrack ctrl --hal lcm`),
 * the simulator's `--io lcm` mode (host/sim_lcm.h) and the supervisor
 * (host/run/tr_lcm.c). None includes an LCM or OS header: the link is opaque,
 * messages are the plain structs of wt_lcm_msg.h.
 *
 * URL: any LCM provider URL — `udpm://239.255.76.67:7667?ttl=0` between
 * processes on this machine (ttl=0: never leaves it), `memq://` inside one
 * process (tests), NULL = LCM's default ($LCM_DEFAULT_URL or udpm ttl=0).
 *
 * Sending: wt_lcm_publish stamps `seq` (+1 per message per kind on this link,
 * the first is 1) and sends on the kind's channel; it never blocks beyond the
 * kernel's send call (UDP: microseconds; memq: a copy).
 *
 * Receiving: the link subscribes to the kinds in rx_mask. wt_lcm_link_poll
 * receives what is pending (waiting at most its timeout for the first
 * message); each message is decoded and validated (wt_lcm_decode) and, by
 * its seq against the previous one of its kind (the first one of a kind is
 * stored whatever its seq >= 1):
 *   seq == prev+1         stored                     (normal)
 *   seq >  prev+1         stored, lost += gap         (messages lost)
 *   seq == 1 <= prev      stored, restarts += 1       (the sender restarted)
 *   otherwise (<= prev)   dropped, out_of_order += 1  (duplicate or late)
 *   undecodable/invalid   dropped, invalid += 1     (also seq < 1)
 * The mailbox keeps only the newest stored message of each kind together with
 * its local receive time; wt_lcm_take reports whether it is new since the
 * previous take. Only one sender per channel is assumed (seq counting is
 * meaningless otherwise).
 *
 * Lockstep handshake (simulation slaved to the controller, one period per
 * command; see docs/lcm.md):
 *   controller:  wt_lcm_lockstep_exchange(cmd) publishes motor_cmd seq k and
 *                waits (bounded) for the joint_state with cmd_seq == k;
 *   simulator:   wt_lcm_lockstep_wait_cmd() takes the next motor_cmd,
 *                advances one period, wt_lcm_lockstep_reply(state) publishes
 *                the state with cmd_seq = that command's seq.
 * Replies to older commands (late, after a timeout) are dropped and counted.
 *
 * Logging: wt_lcm_link_set_log attaches a wt_lcm_log (wt_lcm_log.h): every
 * message this link publishes or stores is also written to the log, with the
 * wall-clock time of sending/receiving as the event time (lcm-logger's
 * semantics; the log replays with lcm-logplayer).
 *
 * Time bounds: every call returns within its timeout plus the decoding of at
 * most WT_LCM_POLL_MAX messages (< 1 ms); timeouts are in µs, at ~50 µs
 * scheduling resolution. Not thread-safe: one thread uses one link. The link
 * allocates once, at open (host process); no allocation per message except
 * inside lcm-gen's decoder for text fields (freed at once).
 *
 * Errors: negative errno — -EINVAL (bad argument or message), -ENOMEM,
 * -ECONNREFUSED (LCM could not open the URL: bad URL, or multicast not
 * routable — see scripts/netns-run.sh), -EIO (LCM failed to send or
 * receive), -ETIMEDOUT, -ENODATA (nothing received yet), -EAGAIN (no new
 * command).
 */
#ifndef WT_LCM_LINK_H
#define WT_LCM_LINK_H

#include <stdint.h>

#include "wt_clock.h" /* rx_mono_us is wt_mono_us(); log event times wt_wall_us() */
#include "wt_lcm_msg.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The default URL: UDP multicast, TTL 0 (this machine only). */
#define WT_LCM_DEFAULT_URL "udpm://239.255.76.67:7667?ttl=0"

/* Most messages one wt_lcm_link_poll handles (bounds its time). */
#define WT_LCM_POLL_MAX 64

typedef struct wt_lcm_link wt_lcm_link;
typedef struct wt_lcm_log wt_lcm_log;

/* Receive counters and the mailbox's metadata, per kind. */
typedef struct {
    int64_t seq;           /* seq of the message in the mailbox (0: none yet) */
    int64_t rx_mono_us;    /* local CLOCK_MONOTONIC time it arrived, µs */
    int64_t rx_wall_us;    /* wall-clock time it arrived (LCM's recv_utime), µs since the epoch */
    uint64_t received;     /* messages stored */
    uint64_t lost;         /* messages missing by seq */
    uint64_t out_of_order; /* dropped: seq not newer (duplicate or late) */
    uint64_t restarts;     /* the sender started again at seq 1 */
    uint64_t invalid;      /* dropped: did not decode or validate */
} wt_lcm_rx_stats;

/* Lockstep counters. */
typedef struct {
    uint64_t exchanges;    /* controller: replies received in time */
    uint64_t timeouts;     /* controller: exchanges that timed out */
    uint64_t stale;        /* controller: joint states that did not answer the pending command */
    uint64_t commands;     /* simulator: commands taken */
    uint64_t replies;      /* simulator: replies sent */
} wt_lcm_lockstep_stats;

/* Open a link on url (NULL: LCM's default), subscribed to the kinds in rx_mask
 * (WT_LCM_BIT(kind) | …; 0 = send only). *out is NULL on failure.
 * Returns 0, -EINVAL, -ENOMEM, -ECONNREFUSED. */
int wt_lcm_link_open(wt_lcm_link **out, const char *url, unsigned rx_mask);
/* Close and free (NULL is a no-op). Does not close an attached log. */
void wt_lcm_link_close(wt_lcm_link *l);

/* Publish msg (the kind's plain struct) on its channel with the next seq of
 * that kind; *seq_out (may be NULL) gets it. msg itself is not modified.
 * Returns 0, -EINVAL (bad kind or msg invalid: nothing sent), -EIO. */
int wt_lcm_publish(wt_lcm_link *l, wt_lcm_kind kind, const void *msg, int64_t *seq_out);
/* Publish bytes as they are on any channel (forwarding, tests). 0, -EINVAL, -EIO. */
int wt_lcm_publish_raw(wt_lcm_link *l, const char *channel, const void *data, size_t len);

/* Receive pending messages into the mailboxes: wait up to timeout_us for the
 * first (0: do not wait), then handle what is already pending, at most
 * WT_LCM_POLL_MAX in all. Returns the number handled (0 on timeout), -EINVAL,
 * -EIO. */
int wt_lcm_link_poll(wt_lcm_link *l, int64_t timeout_us);

/* Copy the newest stored message of kind into msg (the kind's plain struct)
 * and its metadata into *st (may be NULL), and mark it taken. Returns 1 if it
 * is new since the previous take, 0 if already taken (msg still filled),
 * -ENODATA if none was ever stored (msg untouched), -EINVAL (bad kind, NULL,
 * or a kind not in rx_mask). */
int wt_lcm_take(wt_lcm_link *l, wt_lcm_kind kind, void *msg, wt_lcm_rx_stats *st);
/* Counters of a kind (received or not). 0 or -EINVAL. */
int wt_lcm_rx_stats_get(const wt_lcm_link *l, wt_lcm_kind kind, wt_lcm_rx_stats *st);
/* Messages published per kind so far (= the last seq stamped). */
int64_t wt_lcm_tx_count(const wt_lcm_link *l, wt_lcm_kind kind);

/* Controller side: publish cmd (seq k, *seq_out = k if not NULL) and wait up
 * to timeout_us for the joint_state with cmd_seq == k; *reply gets it (also
 * stored in the joint_state mailbox, marked taken). Other messages arriving
 * meanwhile go to their mailboxes. The link must receive WT_LCM_JOINT_STATE.
 * Returns 0, -ETIMEDOUT (no reply in time; the caller decides: count a
 * deadline miss, resend, fault), -EINVAL, -EIO. */
int wt_lcm_lockstep_exchange(wt_lcm_link *l, const wt_lcm_motor_cmd *cmd, wt_lcm_joint_state *reply,
                             int64_t timeout_us, int64_t *seq_out);

/* Simulator side: wait up to timeout_us for a motor command not taken before
 * (receive WT_LCM_MOTOR_CMD); *cmd gets it. If several arrived since the
 * previous take, the newest is returned (the others are superseded, as in
 * every mailbox).
 * Returns 0, -ETIMEDOUT, -EINVAL, -EIO. */
int wt_lcm_lockstep_wait_cmd(wt_lcm_link *l, wt_lcm_motor_cmd *cmd, int64_t timeout_us);
/* Simulator side: publish state as the answer to the command last taken by
 * wt_lcm_lockstep_wait_cmd (cmd_seq is set to its seq; state is not
 * modified). Returns 0, -EAGAIN (no command taken yet), -EINVAL, -EIO. */
int wt_lcm_lockstep_reply(wt_lcm_link *l, const wt_lcm_joint_state *state, int64_t *seq_out);

int wt_lcm_lockstep_stats_get(const wt_lcm_link *l, wt_lcm_lockstep_stats *st);

/* Call hook(user, kind, msg) for every message stored in a mailbox, right
 * after storing it (msg: the kind's plain struct, valid during the call).
 * The hook may publish through the link (an event-driven responder); it must
 * not poll, take or close it. NULL removes the hook. */
typedef void (*wt_lcm_rx_hook)(void *user, wt_lcm_kind kind, const void *msg);
void wt_lcm_link_set_rx_hook(wt_lcm_link *l, wt_lcm_rx_hook hook, void *user);

/* How many received messages of a kind LCM may hold between two polls
 * before it drops new ones (LCM's per-subscription queue; default 30, which
 * a latest-value reader never reaches). A recorder that must see every
 * message of a fast stream raises it: at 9 kHz, 30 messages are 3 ms of
 * descheduling. 0 = no limit (memory grows while the reader stalls).
 * 0 or -EINVAL (a kind not in rx_mask, capacity < 0). */
int wt_lcm_link_set_queue(wt_lcm_link *l, wt_lcm_kind kind, int capacity);

/* Attach (log != NULL) or detach (NULL) a log writer; the link does not own it. */
void wt_lcm_link_set_log(wt_lcm_link *l, wt_lcm_log *log);

/* A file descriptor readable when messages are pending (for the caller's own
 * poll/select), or -1. */
int wt_lcm_link_fd(const wt_lcm_link *l);


#ifdef __cplusplus
}
#endif
#endif
