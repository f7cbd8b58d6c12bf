/*
 * wt_canjob.h — the job over CAN: a job message (proto/common/wt_jobmsg.h,
 * with its own CRC-32) cut into JobData segments by the supervisor and put
 * together again by the controller, which answers with JobAck
 * (can/weldtrack.dbc; in the spirit of a CANopen segmented SDO transfer).
 *
 *   supervisor (wt_canjob_tx)                 controller (wt_canjob_rx)
 *   JobData seg 0, 1, 2, ... (>= 10 ms apart,
 *     at most WT_CANJOB_WINDOW ahead of the  ─▶  in order: stored; a gap: the
 *     last acknowledged)                           segment dropped, JobAck(next
 *                                            ◀─    expected) at once; every 8 and
 *   JobAck(next k < sent): resume at k             every 100 ms: JobAck(progress)
 *   no progress for WT_CANJOB_RESEND_NS:     ◀─    complete: JobAck(next = all) at once,
 *     resume at the last acknowledged              then the job's CRC-32 and content
 *   all acknowledged: nothing resent while         checked, the job prepared (this
 *     it is judged; no verdict for                 takes long)
 *     WT_CANJOB_VERDICT_WAIT_NS: the last    ◀─    JobAck(READY | refusal); a segment
 *     segment again (asks for the verdict)         after the verdict: the verdict again
 *   READY: START JobId runs it.
 *
 * Resumable: a lost, corrupted (E2E: dropped) or duplicated segment costs a
 * go-back to the first segment missing, never the transfer; a lost JobAck
 * costs a resend after WT_CANJOB_RESEND_NS. Segment 0 (re)starts a transfer
 * into its slot. A job whose CRC-32 is wrong is refused (CORRUPTED), never
 * started; so is one longer than WT_JOBMSG_MAX (TOO_LONG) or one the
 * controller's job source refuses (INVALID, UNREACHABLE, BUSY).
 *
 * Time: nanoseconds of the caller's monotonic clock; the pacing is wall
 * time (a bus-load bound), whatever the control clock does. Both sides are
 * pure state machines over frames (wt_canmsg.h), no OS, no heap: the unit
 * test drives them over a lossy channel; the HAL back end (hal_can) and the
 * supervisor (host/run/tr_can.c) over a socket.
 */
#ifndef WT_CANJOB_H
#define WT_CANJOB_H

#include <stddef.h>
#include <stdint.h>

#include "wt_canmsg.h"
#include "wt_jobmsg.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_CANJOB_GAP_NS 10000000ull        /* JobData at least this far apart (the DBC's GenMsgDelayTime) */
#define WT_CANJOB_ACK_GAP_NS 20000000ull    /* JobAck at least this far apart */
#define WT_CANJOB_ACK_EVERY 8u              /* the receiver acknowledges every this many segments ... */
#define WT_CANJOB_ACK_IDLE_NS 100000000ull  /* ... and every 100 ms while receiving */
#define WT_CANJOB_WINDOW 16u                /* segments the sender runs ahead of the last acknowledged */
#define WT_CANJOB_RESEND_NS 300000000ull    /* no progress for this long: resend from the last acknowledged */
#define WT_CANJOB_VERDICT_WAIT_NS 2000000000ull /* all acknowledged, no verdict for this long: ask again */

/* ---------------------------------------------------------------- sender */
typedef struct {
    const uint8_t *msg;        /* the job message (the caller's, valid until done) */
    size_t len;
    uint8_t job_id;
    unsigned payload;          /* bytes per segment: 4 (classic) or 20 (FD) */
    uint16_t nseg;
    uint16_t next;             /* the next segment to send */
    uint16_t acked;            /* the receiver's next expected, as last acknowledged */
    uint64_t last_send_ns, last_progress_ns;
    uint8_t started, done;     /* done: a verdict arrived (status) */
    uint8_t status;            /* WT_CANJOB_*: the receiver's verdict */
    uint16_t high;             /* 1 + the highest segment sent so far */
    uint32_t sent, resent;     /* segments sent, and of those resent */
} wt_canjob_tx;

/* Start sending msg (len bytes, at most WT_JOBMSG_MAX) into slot job_id (0..15)
 * with payload bytes per segment. 0, or -EINVAL. */
int wt_canjob_tx_start(wt_canjob_tx *t, const uint8_t *msg, size_t len, uint8_t job_id, unsigned payload, uint64_t now_ns);
/* The segment to send now, if one is due: 1 with *out filled (the caller
 * sends it), 0 nothing due (paced, window full, or done). */
int wt_canjob_tx_poll(wt_canjob_tx *t, uint64_t now_ns, wt_canmsg_jobdata *out);
/* A JobAck received (any slot: others are ignored). */
void wt_canjob_tx_ack(wt_canjob_tx *t, const wt_canmsg_joback *a, uint64_t now_ns);

/* ---------------------------------------------------------------- receiver */
typedef struct {
    size_t have;               /* bytes stored in order */
    size_t total;              /* the message's declared length, once segment 0 came (0: unknown) */
    uint8_t job_id;
    unsigned payload;
    uint16_t expected;
    uint8_t active;            /* a transfer is under way or ended with a verdict */
    uint8_t complete;          /* every byte is in: the caller judges it (wt_canjob_rx_verdict) */
    uint8_t status;            /* WT_CANJOB_* */
    uint8_t ack_due;           /* a JobAck should go out (paced) */
    uint16_t since_ack;        /* segments stored since the last JobAck */
    uint64_t last_ack_ns;
    uint32_t segments, gaps, duplicates;
    uint8_t buf[WT_JOBMSG_MAX];  /* the message (last: init clears only what precedes it) */
} wt_canjob_rx;

void wt_canjob_rx_init(wt_canjob_rx *r, unsigned payload);
/* A JobData segment received (after its E2E check passed). Returns 1 when
 * it completed the message (then judge it: r->buf, r->total), else 0. */
int wt_canjob_rx_segment(wt_canjob_rx *r, const wt_canmsg_jobdata *s, uint64_t now_ns);
/* The verdict on a complete message: WT_CANJOB_READY or a refusal; a JobAck
 * with it becomes due. */
void wt_canjob_rx_verdict(wt_canjob_rx *r, uint8_t status);
/* The JobAck to send now, if one is due and the pacing allows: 1 with *out. */
int wt_canjob_rx_ack(wt_canjob_rx *r, uint64_t now_ns, wt_canmsg_joback *out);

/* "RECEIVING", "READY", "CORRUPTED", ...; "?" otherwise. */
const char *wt_canjob_status_str(int status);

#ifdef __cplusplus
}
#endif
#endif
