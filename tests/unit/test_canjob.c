/* The job transfer over CAN (proto/can/wt_canjob.h), both ends over a
 * simulated bus with a 1 ms clock: the frames themselves go through the
 * protocol codec (wt_canmsg: JobData / JobDataFD / JobAck with their E2E
 * protection and check), and the channel loses, duplicates or corrupts what
 * a case says. Every transfer must end with the receiver holding exactly
 * the sender's bytes and the sender told READY — or, for a corrupted job, a
 * CORRUPTED verdict and no job. Also: the pacing (>= 10 ms between
 * segments), the window, a restart by segment 0, a message too long. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <string.h>

#include "wt_can_db.h"
#include "wt_canjob.h"
#include "wt_test.h"

#define MS 1000000ull

typedef struct {
    int drop_seg[8];      /* segment indices to lose once */
    int ndrop;
    unsigned lose_every;  /* lose every k-th segment frame (0: none) */
    double p_seg, p_ack;  /* random loss */
    uint64_t acks_dead_until_ns; /* every JobAck lost before this */
    int dup_every;        /* send every k-th segment twice */
    int corrupt_byte;     /* flip a bit of this message byte before sending (the job CRC must catch it) */
    uint64_t judge_ns;    /* the controller takes this long to judge a complete message (0: at once) */
    int lose_verdict;     /* lose the first verdict JobAck */
    int fresh;            /* both E2E receivers just started (not in step with their senders) */
} channel;

typedef struct {
    wt_canjob_tx tx;
    wt_canjob_rx rx;
    wt_canbus bus;
    wt_e2e_tx e_seg, e_ack;
    wt_e2e_rx r_seg, r_ack;
    uint64_t now;
    uint32_t seg_frames, ack_frames, judged, verdicts_lost;
    uint64_t complete_ns;
    uint64_t first_ns, last_gap_ns;
} link_t;

static int lost(wt_rng *g, double p) { return p > 0 && wt_rng_uniform(g, 0, 1) < p; }

/* The verdict the controller gives a complete message: its CRC and framing. */
static uint8_t verdict(const wt_canjob_rx *rx)
{
    wt_jobmsg m;
    const int rc = wt_jobmsg_decode(rx->buf, rx->total, &m, NULL);
    return rc == 0 ? WT_CANJOB_READY : rc == -EILSEQ ? WT_CANJOB_CORRUPTED : WT_CANJOB_INVALID;
}

/* One segment frame across the channel: encoded, E2E-checked, decoded. */
static void deliver_segment(link_t *L, const wt_canmsg_jobdata *seg)
{
    wt_can_frame f;
    assert_int_equal(wt_canmsg_jobdata_encode(&L->bus, seg, &L->e_seg, &f), 0);
    const wt_can_db_msg *dm = &wt_can_db_msgs[wt_canmsg_jobdata_msg(&L->bus)];
    wt_e2e_result r;
    assert_int_equal(wt_e2e_check(&dm->e2e, &L->r_seg, f.data, f.len, &r), WT_OK);
    if (!wt_e2e_usable(r)) return;
    wt_canmsg_jobdata got;
    assert_int_equal(wt_canmsg_jobdata_decode(&L->bus, &f, &got), 0);
    if (wt_canjob_rx_segment(&L->rx, &got, L->now)) {
        ++L->judged;
        L->complete_ns = L->now;
    }
}

static void deliver_ack(link_t *L, const wt_canmsg_joback *a)
{
    wt_can_frame f;
    assert_int_equal(wt_canmsg_joback_encode(&L->bus, a, &L->e_ack, &f), 0);
    wt_e2e_result r;
    assert_int_equal(wt_e2e_check(&wt_can_db_msgs[WT_CAN_DB_JOB_ACK].e2e, &L->r_ack, f.data, f.len, &r), WT_OK);
    if (!wt_e2e_usable(r)) return;
    wt_canmsg_joback got;
    assert_int_equal(wt_canmsg_joback_decode(&f, &got), 0);
    wt_canjob_tx_ack(&L->tx, &got, L->now);
}

/* Run a transfer of msg over bus (fd or not) and channel ch, at most max_s seconds. */
static void run(link_t *L, const uint8_t *msg, size_t len, int fd, const channel *ch, uint64_t seed, double max_s)
{
    memset(L, 0, sizeof *L);
    assert_int_equal(wt_canbus_for(fd ? 6 : 3, &L->bus), 0);
    const unsigned payload = (unsigned)wt_canmsg_jobdata_payload(&L->bus);
    wt_canjob_rx_init(&L->rx, payload);
    /* both receivers in step with their senders, as after the first frame of
     * each type (which only teaches the E2E sequence: firmware/wt_e2e.h) —
     * or, for a fresh link, just started */
    if (!ch->fresh) {
        L->r_seg = (wt_e2e_rx){ .synced = 2, .last_counter = (uint8_t)(L->e_seg.counter - 1u) };
        L->r_ack = (wt_e2e_rx){ .synced = 2, .last_counter = (uint8_t)(L->e_ack.counter - 1u) };
    }
    L->now = 1000 * MS;
    assert_int_equal(wt_canjob_tx_start(&L->tx, msg, len, 3, payload, L->now), 0);
    wt_rng g;
    wt_rng_seed(&g, seed);
    uint8_t dropped[8] = { 0 };
    uint64_t last_seg_ns = 0;
    for (; !L->tx.done && L->now < 1000 * MS + (uint64_t)(max_s * 1e9); L->now += MS) {
        wt_canmsg_jobdata seg;
        if (wt_canjob_tx_poll(&L->tx, L->now, &seg)) {
            if (last_seg_ns) assert_true(L->now - last_seg_ns >= WT_CANJOB_GAP_NS); /* the pacing */
            last_seg_ns = L->now;
            assert_true(seg.segment < L->tx.acked + WT_CANJOB_WINDOW);        /* the window */
            ++L->seg_frames;
            if (ch->corrupt_byte >= 0 && (size_t)ch->corrupt_byte / payload == seg.segment)
                seg.data[(size_t)ch->corrupt_byte % payload] ^= 0x20;          /* E2E-valid, wrong content */
            int lose = lost(&g, ch->p_seg) || (ch->lose_every && L->seg_frames % ch->lose_every == 0);
            for (int i = 0; i < ch->ndrop; ++i)
                if (ch->drop_seg[i] == seg.segment && !dropped[i]) lose = dropped[i] = 1;
            if (!lose) deliver_segment(L, &seg);
            if (!lose && ch->dup_every && L->seg_frames % (unsigned)ch->dup_every == 0) deliver_segment(L, &seg);
        }
        wt_canmsg_joback a;
        if (wt_canjob_rx_ack(&L->rx, L->now, &a)) {
            ++L->ack_frames;
            const int verdict_lost = a.status != WT_CANJOB_RECEIVING && ch->lose_verdict && !L->verdicts_lost++;
            if (L->now >= ch->acks_dead_until_ns && !lost(&g, ch->p_ack) && !verdict_lost) deliver_ack(L, &a);
        }
        /* the controller judges a complete message outside its cycle, after its "all in" JobAck */
        if (L->rx.complete && !L->rx.ack_due && L->now >= L->complete_ns + ch->judge_ns)
            wt_canjob_rx_verdict(&L->rx, verdict(&L->rx));
    }
}

/* A job message of about n bytes (a seam text of that length). */
static int make_msg(uint8_t *buf, size_t n)
{
    static char text[WT_JOBMSG_SEAM_MAX];
    memset(text, ' ', n);
    memcpy(text, "helix R=0.05 b=0.01 turns=2", 27);
    wt_jobmsg m;
    memset(&m, 0, sizeof m);
    m.seam_text = text;
    m.seam_len = n;
    m.job.travel.v_m_s = 0.01f;
    m.job.travel.a_m_s2 = 0.1f;
    m.job.travel.j_m_s3 = 1.0f;
    const int len = wt_jobmsg_encode(&m, buf, WT_JOBMSG_MAX);
    assert_true(len > (int)n);
    return len;
}

static const channel CLEAN = { { 0 }, 0, 0, 0, 0, 0, 0, -1, 0, 0, 0 };

static void expect_ready(const link_t *L, const uint8_t *msg, int len)
{
    assert_true(L->tx.done);
    assert_int_equal(L->tx.status, WT_CANJOB_READY);
    assert_true(L->rx.total == (size_t)len);
    assert_memory_equal(L->rx.buf, msg, (size_t)len);
}

static void test_lossless(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    for (int fd = 0; fd <= 1; ++fd) {
        const int len = make_msg(msg, 1500);
        run(&L, msg, (size_t)len, fd, &CLEAN, 1, 60);
        expect_ready(&L, msg, len);
        assert_int_equal(L.seg_frames, L.tx.nseg); /* nothing sent twice */
        assert_int_equal(L.tx.resent, 0);
        assert_int_equal(L.judged, 1);
        /* one segment per 10 ms: the time is the pacing's, plus the last acknowledgement */
        const double t = (double)(L.now - 1000 * MS) * 1e-9;
        assert_true(t < (double)L.tx.nseg * 0.010 + 0.05);
        print_message("lossless %s: %d bytes, %u segments, %.2f s\n", fd ? "FD" : "classic", len, L.tx.nseg, t);
    }
}

/* The first transfer after both ends start: the first JobData frame and the
 * first JobAck only teach the receivers their E2E sequence (INITIAL is not
 * used), so the sender goes back to segment 0 once (at most a window of
 * frames resent) and nothing else is lost. */
static void test_first_transfer(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    for (int fd = 0; fd <= 1; ++fd) {
        const int len = make_msg(msg, 250);
        channel ch = CLEAN;
        ch.fresh = 1;
        run(&L, msg, (size_t)len, fd, &ch, 9, 60);
        expect_ready(&L, msg, len);
        assert_int_equal(L.judged, 1);
        assert_int_equal(L.r_seg.count[WT_E2E_INITIAL], 1);
        assert_int_equal(L.r_ack.count[WT_E2E_INITIAL], 1);
        assert_true(L.seg_frames > L.tx.nseg);                            /* segment 0 again ... */
        assert_true(L.seg_frames <= L.tx.nseg + WT_CANJOB_WINDOW);        /* ... by at most a window */
        const double t = (double)(L.now - 1000 * MS) * 1e-9;
        print_message("first transfer (%s): %d bytes, %u segments, %u frames sent, READY after %.2f s\n", fd ? "FD" : "classic", len,
                      L.tx.nseg, L.seg_frames, t);
        assert_true(t < (double)L.seg_frames * 0.010 + 0.5);
    }
}

static void test_lost_segment_resumes(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    const int len = make_msg(msg, 300);
    channel ch = CLEAN;
    ch.drop_seg[0] = 5;
    ch.drop_seg[1] = 40;
    ch.ndrop = 2;
    run(&L, msg, (size_t)len, 0, &ch, 2, 60);
    expect_ready(&L, msg, len);
    assert_true(L.tx.resent > 0);                        /* went back ... */
    assert_true(L.tx.resent <= 2 * WT_CANJOB_WINDOW);    /* ... by at most a window each time */
    assert_true(L.rx.gaps > 0);
}

static void test_lost_acks(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    const int len = make_msg(msg, 200);
    channel ch = CLEAN;
    ch.acks_dead_until_ns = 1000 * MS + 2000 * MS; /* no acknowledgement gets through for 2 s */
    run(&L, msg, (size_t)len, 0, &ch, 3, 60);
    expect_ready(&L, msg, len);
}

static void test_periodic_and_random_loss(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    const int len = make_msg(msg, 800);
    channel ch = CLEAN;
    ch.lose_every = 7;
    run(&L, msg, (size_t)len, 0, &ch, 4, 120);
    expect_ready(&L, msg, len);
    for (uint64_t seed = 10; seed < 20; ++seed) {
        ch = CLEAN;
        ch.p_seg = 0.2;
        ch.p_ack = 0.2;
        run(&L, msg, (size_t)len, (int)(seed & 1), &ch, seed, 300);
        expect_ready(&L, msg, len);
    }
}

/* Preparing a job takes long (tracing, the reach check: seconds in an
 * emulated guest): the sender, told "all in", resends nothing meanwhile —
 * no segment 0 that would restart the transfer and a second preparation;
 * a lost verdict is asked for again and repeated. */
static void test_slow_verdict(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    const int len = make_msg(msg, 250);
    for (int fd = 0; fd <= 1; ++fd) {
        channel ch = CLEAN;
        ch.judge_ns = 1500 * MS; /* five resend timeouts */
        run(&L, msg, (size_t)len, fd, &ch, 7, 60);
        expect_ready(&L, msg, len);
        assert_int_equal(L.judged, 1);       /* prepared once */
        assert_int_equal(L.tx.resent, 0);    /* nothing sent twice */
        assert_int_equal(L.seg_frames, L.tx.nseg);
        ch.judge_ns = 3000 * MS;             /* longer than the sender's patience: it asks once */
        ch.lose_verdict = 1;                 /* and the first verdict is lost */
        run(&L, msg, (size_t)len, fd, &ch, 8, 60);
        expect_ready(&L, msg, len);
        assert_int_equal(L.judged, 1);
        assert_true(L.tx.resent >= 1 && L.tx.resent <= 3);
        const double t = (double)(L.now - 1000 * MS) * 1e-9;
        print_message("slow verdict (%s): %u segments, a lost verdict asked for again, READY after %.2f s\n",
                      fd ? "FD" : "classic", L.tx.nseg, t);
        assert_true(t < 3.0 + 2 * (double)WT_CANJOB_VERDICT_WAIT_NS * 1e-9 + (double)L.tx.nseg * 0.010);
    }
}

static void test_duplicates(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    const int len = make_msg(msg, 400);
    channel ch = CLEAN;
    ch.dup_every = 3;
    run(&L, msg, (size_t)len, 0, &ch, 5, 60);
    expect_ready(&L, msg, len);
    assert_true(L.rx.duplicates > 0);
}

static void test_corrupted_refused(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    const int len = make_msg(msg, 100);
    for (int at = 0; at < len; at += 7) {
        channel ch = CLEAN;
        ch.corrupt_byte = at;
        run(&L, msg, (size_t)len, 0, &ch, 6, 60);
        assert_true(L.tx.done);
        assert_int_not_equal(L.tx.status, WT_CANJOB_READY); /* never a job */
        /* past the header the job's CRC is what catches it */
        if (at >= 8) assert_int_equal(L.tx.status, WT_CANJOB_CORRUPTED);
    }
}

static void test_restart_and_too_long(void **state)
{
    (void)state;
    static uint8_t msg[WT_JOBMSG_MAX];
    static link_t L;
    const int len = make_msg(msg, 100);
    /* a transfer interrupted: segment 0 of a new one restarts the receiver */
    wt_canjob_rx rx;
    wt_canjob_rx_init(&rx, 4);
    wt_canmsg_jobdata s;
    memset(&s, 0, sizeof s);
    s.job_id = 2;
    memcpy(s.data, msg, 4);
    assert_int_equal(wt_canjob_rx_segment(&rx, &s, 0), 0);
    s.segment = 1;
    memcpy(s.data, msg + 4, 4);
    assert_int_equal(wt_canjob_rx_segment(&rx, &s, 0), 0);
    assert_int_equal(rx.expected, 2);
    s.segment = 0;
    s.job_id = 4;
    memcpy(s.data, msg, 4);
    wt_canjob_rx_segment(&rx, &s, 0);
    assert_int_equal(rx.job_id, 4);
    assert_int_equal(rx.expected, 1);
    /* a declared length beyond any job message: refused at once */
    wt_canjob_rx_init(&rx, WT_CANMSG_JOB_SEG_MAX);
    memset(&s, 0, sizeof s);
    memcpy(s.data, msg, WT_CANMSG_JOB_SEG_MAX);
    const uint32_t huge = WT_JOBMSG_MAX + 100;
    memcpy(s.data + 4, &huge, 4);
    assert_int_equal(wt_canjob_rx_segment(&rx, &s, 0), 0);
    assert_int_equal(rx.status, WT_CANJOB_TOO_LONG);
    wt_canmsg_joback a;
    assert_int_equal(wt_canjob_rx_ack(&rx, 50 * MS, &a), 1);
    assert_int_equal(a.status, WT_CANJOB_TOO_LONG);
    /* the sender: arguments */
    wt_canjob_tx tx;
    assert_int_equal(wt_canjob_tx_start(&tx, msg, 0, 0, 4, 0), -EINVAL);
    assert_int_equal(wt_canjob_tx_start(&tx, msg, (size_t)len, 16, 4, 0), -EINVAL);
    assert_int_equal(wt_canjob_tx_start(&tx, msg, (size_t)len, 0, WT_CANMSG_JOB_SEG_MAX + 1, 0), -EINVAL);
    (void)L;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lossless),         cmocka_unit_test(test_first_transfer),
        cmocka_unit_test(test_lost_segment_resumes),
        cmocka_unit_test(test_lost_acks),        cmocka_unit_test(test_periodic_and_random_loss),
        cmocka_unit_test(test_duplicates), cmocka_unit_test(test_slow_verdict),       cmocka_unit_test(test_corrupted_refused),
        cmocka_unit_test(test_restart_and_too_long),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
