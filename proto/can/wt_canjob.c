/* wt_canjob.c — the job transfer over CAN (wt_canjob.h). */
#include "wt_canjob.h"

#include <errno.h>
#include <stddef.h>
#include <string.h>

/* ---------------------------------------------------------------- sender */

int wt_canjob_tx_start(wt_canjob_tx *t, const uint8_t *msg, size_t len, uint8_t job_id, unsigned payload, uint64_t now_ns)
{
    if (!t || !msg || len == 0 || len > (size_t)WT_JOBMSG_MAX || job_id > 15 || payload == 0 ||
        payload > WT_CANMSG_JOB_SEG_MAX)
        return -EINVAL;
    memset(t, 0, sizeof *t);
    t->msg = msg;
    t->len = len;
    t->job_id = job_id;
    t->payload = payload;
    t->nseg = (uint16_t)((len + payload - 1) / payload);
    t->last_progress_ns = now_ns;
    t->started = 1;
    return 0;
}

int wt_canjob_tx_poll(wt_canjob_tx *t, uint64_t now_ns, wt_canmsg_jobdata *out)
{
    if (!t->started || t->done) return 0;
    if (t->sent && now_ns - t->last_send_ns < WT_CANJOB_GAP_NS) return 0;
    if (t->acked < t->nseg && now_ns - t->last_progress_ns >= WT_CANJOB_RESEND_NS) {
        t->next = t->acked; /* silence: a segment or the acknowledgement was lost */
        t->last_progress_ns = now_ns;
    } else if (t->acked >= t->nseg && now_ns - t->last_progress_ns >= WT_CANJOB_VERDICT_WAIT_NS) {
        t->next = (uint16_t)(t->nseg - 1); /* all in, no verdict yet: the last segment again asks for it */
        t->last_progress_ns = now_ns;
    }
    if (t->next >= t->nseg || t->next >= t->acked + WT_CANJOB_WINDOW) return 0;
    memset(out, 0, sizeof *out);
    out->job_id = t->job_id;
    out->segment = t->next;
    const size_t at = (size_t)t->next * t->payload;
    const size_t n = t->len - at < t->payload ? t->len - at : t->payload;
    memcpy(out->data, t->msg + at, n);
    ++t->sent;
    if (t->next < t->high) ++t->resent;
    ++t->next;
    if (t->next > t->high) t->high = t->next;
    t->last_send_ns = now_ns;
    return 1;
}

void wt_canjob_tx_ack(wt_canjob_tx *t, const wt_canmsg_joback *a, uint64_t now_ns)
{
    if (!t->started || t->done || a->job_id != t->job_id) return;
    if (a->status != WT_CANJOB_RECEIVING) {
        t->done = 1;
        t->status = a->status;
        t->acked = a->next_segment;
        return;
    }
    if (a->next_segment > t->nseg) return; /* not ours to believe */
    if (a->next_segment > t->acked) {
        t->acked = a->next_segment;
        t->last_progress_ns = now_ns;
    }
    if (a->next_segment < t->next) t->next = a->next_segment; /* a gap: resume at the first missing */
}

/* ---------------------------------------------------------------- receiver */

void wt_canjob_rx_init(wt_canjob_rx *r, unsigned payload)
{
    memset(r, 0, offsetof(wt_canjob_rx, buf)); /* the buffer needs no clearing */
    r->payload = payload;
    r->status = WT_CANJOB_RECEIVING;
}

static void refuse(wt_canjob_rx *r, uint8_t status)
{
    r->status = status;
    r->complete = 0;
    r->ack_due = 1;
}

int wt_canjob_rx_segment(wt_canjob_rx *r, const wt_canmsg_jobdata *s, uint64_t now_ns)
{
    (void)now_ns;
    ++r->segments;
    if (s->segment == 0) { /* a new transfer into s->job_id; one under way ends here */
        r->active = 1;
        r->complete = 0;
        r->job_id = s->job_id;
        r->have = r->total = 0;
        r->expected = 0;
        r->status = WT_CANJOB_RECEIVING;
        r->since_ack = 0;
    }
    if (!r->active || s->job_id != r->job_id) return 0;
    if (r->status != WT_CANJOB_RECEIVING) { /* judged: the verdict again (its JobAck may have been lost) */
        r->ack_due = !r->complete;
        return 0;
    }
    if (s->segment < r->expected) { /* a repeat: acknowledge where we are */
        ++r->duplicates;
        r->ack_due = 1;
        return 0;
    }
    if (s->segment > r->expected) { /* a gap: the sender resumes at the first missing */
        ++r->gaps;
        r->ack_due = 1;
        return 0;
    }
    const size_t room = sizeof r->buf - r->have;
    const size_t n = r->payload < room ? r->payload : room;
    if (r->payload > room) {
        refuse(r, WT_CANJOB_TOO_LONG);
        return 0;
    }
    memcpy(r->buf + r->have, s->data, n);
    r->have += n;
    ++r->expected;
    if (++r->since_ack >= WT_CANJOB_ACK_EVERY) r->ack_due = 1;
    if (!r->total && r->have >= 8) {
        r->total = wt_jobmsg_peek_length(r->buf, r->have);
        if (r->total < 12) { /* not a job message: let its check say so */
            r->total = r->have;
        } else if (r->total > sizeof r->buf) {
            refuse(r, WT_CANJOB_TOO_LONG);
            return 0;
        }
    }
    if (r->total && r->have >= r->total) {
        r->complete = 1;
        r->ack_due = 1; /* "all in" (RECEIVING, next = every segment) while it is judged: no resend */
        return 1;
    }
    return 0;
}

void wt_canjob_rx_verdict(wt_canjob_rx *r, uint8_t status)
{
    r->complete = 0;
    r->status = status;
    r->ack_due = 1;
}

int wt_canjob_rx_ack(wt_canjob_rx *r, uint64_t now_ns, wt_canmsg_joback *out)
{
    if (!r->active || (r->complete && !r->ack_due)) return 0; /* a complete job is being judged */
    const int idle = r->status == WT_CANJOB_RECEIVING && !r->complete && now_ns - r->last_ack_ns >= WT_CANJOB_ACK_IDLE_NS;
    if (!r->ack_due && !idle) return 0;
    if (r->last_ack_ns && now_ns - r->last_ack_ns < WT_CANJOB_ACK_GAP_NS) return 0;
    memset(out, 0, sizeof *out);
    out->job_id = r->job_id;
    out->next_segment = r->expected;
    out->status = r->status;
    if (r->status == WT_CANJOB_READY && r->total >= 4)
        out->job_crc24 = ((uint32_t)r->buf[r->total - 4] | (uint32_t)r->buf[r->total - 3] << 8 |
                          (uint32_t)r->buf[r->total - 2] << 16) & 0xFFFFFFu;
    r->ack_due = 0;
    r->since_ack = 0;
    r->last_ack_ns = now_ns;
    return 1;
}

static const char *const status_names[] = { "RECEIVING", "READY", "CORRUPTED", "INVALID", "UNREACHABLE",
                                            "TOO_LONG",  "BUSY",  "NO_JOBS",   "ABORTED" };

const char *wt_canjob_status_str(int status)
{
    const char *const *names = status_names;
    return status >= 0 && status <= WT_CANJOB_ABORTED ? names[status] : "?";
}
