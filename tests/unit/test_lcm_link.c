/* The LCM link and log writer (proto/lcm/wt_lcm_link, wt_lcm_log) over memq://
 * (in-process; the multicast and two-process cases are in tests/lcm/, inside
 * a private network namespace): mailboxes, seq stamping, loss / reordering /
 * restart accounting, rejection of bad messages, bounded waits, the lockstep
 * handshake (with an in-process responder on the receive hook), and the log
 * written by the link read back event by event. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "lcm/wt_lcm_link.h"
#include "lcm/wt_lcm_log.h"
#include "wt_lcm_fill.h"
#include "wt_test.h"

static wt_lcm_link *open_memq(unsigned mask)
{
    wt_lcm_link *l = NULL;
    assert_int_equal(wt_lcm_link_open(&l, "memq://", mask), 0);
    assert_non_null(l);
    return l;
}

/* Publish a message with a given seq as raw bytes (the link would stamp its own). */
static void publish_seq(wt_lcm_link *l, wt_lcm_kind k, void *msg, int64_t seq)
{
    wt_lcm_msg_set_seq(k, msg, seq);
    unsigned char buf[WT_LCM_MSG_MAX];
    const int n = wt_lcm_encode(k, msg, buf, sizeof buf);
    assert_true(n > 0);
    assert_int_equal(wt_lcm_publish_raw(l, wt_lcm_channel(k), buf, (size_t)n), 0);
}

/* Every kind: publish (seq stamped 1, 2), poll, take = what was sent. */
static void test_publish_take(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 7001);
    wt_lcm_link *l = open_memq(WT_LCM_ALL_KINDS);
    for (int rep = 1; rep <= 2; ++rep) {
        wt_lcm_any sent[WT_LCM_KIND_COUNT];
        for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
            wt_lcm_fill_random(&g, (wt_lcm_kind)k, &sent[k]);
            const wt_lcm_any copy = sent[k];
            int64_t seq = -1;
            assert_int_equal(wt_lcm_publish(l, (wt_lcm_kind)k, &sent[k], &seq), 0);
            assert_int_equal(seq, rep);
            assert_memory_equal(&copy, &sent[k], sizeof copy); /* not modified */
            wt_lcm_msg_set_seq((wt_lcm_kind)k, &sent[k], seq);
            assert_int_equal(wt_lcm_tx_count(l, (wt_lcm_kind)k), rep);
        }
        assert_int_equal(wt_lcm_link_poll(l, 0), WT_LCM_KIND_COUNT);
        assert_int_equal(wt_lcm_link_poll(l, 0), 0);
        for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
            wt_lcm_any got;
            wt_lcm_rx_stats st;
            const int64_t t0 = wt_mono_us();
            assert_int_equal(wt_lcm_take(l, (wt_lcm_kind)k, &got, &st), 1);
            if (memcmp(&got, &sent[k], wt_lcm_msg_size((wt_lcm_kind)k)) != 0)
                fail_msg("%s differs after the trip", wt_lcm_kind_name((wt_lcm_kind)k));
            assert_int_equal(st.seq, rep);
            assert_int_equal(st.received, (uint64_t)rep);
            assert_int_equal(st.lost + st.out_of_order + st.restarts + st.invalid, 0);
            assert_true(st.rx_mono_us <= t0 && st.rx_mono_us > t0 - 5000000);
            assert_true(st.rx_wall_us > 1600000000LL * 1000000LL); /* after 2020: a wall clock */
            assert_int_equal(wt_lcm_take(l, (wt_lcm_kind)k, &got, NULL), 0); /* already taken */
        }
    }
    wt_lcm_link_close(l);
}

static void test_take_errors(void **state)
{
    (void)state;
    wt_lcm_link *l = open_memq(WT_LCM_BIT(WT_LCM_JOINT_STATE));
    wt_lcm_any m;
    memset(&m, 0x77, sizeof m);
    const wt_lcm_any keep = m;
    wt_lcm_rx_stats st;
    assert_int_equal(wt_lcm_take(l, WT_LCM_JOINT_STATE, &m, &st), -ENODATA);
    assert_memory_equal(&m, &keep, sizeof m);
    assert_int_equal(st.seq, 0);
    assert_int_equal(wt_lcm_take(l, WT_LCM_MOTOR_CMD, &m, NULL), -EINVAL); /* not subscribed */
    assert_int_equal(wt_lcm_take(l, WT_LCM_KIND_COUNT, &m, NULL), -EINVAL);
    assert_int_equal(wt_lcm_take(l, WT_LCM_JOINT_STATE, NULL, NULL), -EINVAL);
    assert_int_equal(wt_lcm_take(NULL, WT_LCM_JOINT_STATE, &m, NULL), -EINVAL);
    assert_int_equal(wt_lcm_link_poll(l, -1), -EINVAL);
    /* a message of a kind not subscribed is not received */
    wt_lcm_motor_cmd mc;
    memset(&mc, 0, sizeof mc);
    mc.n_joints = 1;
    assert_int_equal(wt_lcm_publish(l, WT_LCM_MOTOR_CMD, &mc, NULL), 0);
    assert_int_equal(wt_lcm_link_poll(l, 0), 0);
    /* an invalid message is not sent */
    mc.voltage_V[0] = NAN;
    assert_int_equal(wt_lcm_publish(l, WT_LCM_MOTOR_CMD, &mc, NULL), -EINVAL);
    assert_int_equal(wt_lcm_tx_count(l, WT_LCM_MOTOR_CMD), 1);
    wt_lcm_link_close(l);

    wt_lcm_link *bad = (wt_lcm_link *)&m;
    assert_int_equal(wt_lcm_link_open(&bad, "nosuchprovider://x", 0), -ECONNREFUSED);
    assert_null(bad);
    assert_int_equal(wt_lcm_link_open(&bad, "memq://", 1u << WT_LCM_KIND_COUNT), -EINVAL);
    assert_int_equal(wt_lcm_link_open(NULL, "memq://", 0), -EINVAL);
    wt_lcm_link_close(NULL);
}

/* The sequence rules of the header, one case each, counters exact. */
static void test_seq_accounting(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 7002);
    wt_lcm_link *l = open_memq(WT_LCM_BIT(WT_LCM_CTRL_STATUS));
    wt_lcm_ctrl_status m, got;
    wt_lcm_fill_random(&g, WT_LCM_CTRL_STATUS, &m);
    wt_lcm_rx_stats st;
    /* seq, then expected (mailbox seq, lost, out_of_order, restarts, fresh) */
    const struct { int64_t seq, box, lost, ooo, restarts; int fresh; } steps[] = {
        {5, 5, 0, 0, 0, 1},    /* first message: any seq is accepted */
        {6, 6, 0, 0, 0, 1},
        {9, 9, 2, 0, 0, 1},    /* 7, 8 lost */
        {8, 9, 2, 1, 0, 0},    /* late: dropped */
        {9, 9, 2, 2, 0, 0},    /* duplicate: dropped */
        {1, 1, 2, 2, 1, 1},    /* sender restarted */
        {2, 2, 2, 2, 1, 1},
        {1000, 1000, 999, 2, 1, 1},
    };
    for (size_t i = 0; i < sizeof steps / sizeof steps[0]; ++i) {
        m.cycles = (int64_t)i; /* marks which message is in the mailbox */
        publish_seq(l, WT_LCM_CTRL_STATUS, &m, steps[i].seq);
        assert_int_equal(wt_lcm_link_poll(l, 0), 1);
        const int r = wt_lcm_take(l, WT_LCM_CTRL_STATUS, &got, &st);
        assert_int_equal(r, steps[i].fresh);
        assert_int_equal(st.seq, steps[i].box);
        assert_int_equal(got.seq, steps[i].box);
        assert_int_equal(st.lost, (uint64_t)steps[i].lost);
        assert_int_equal(st.out_of_order, (uint64_t)steps[i].ooo);
        assert_int_equal(st.restarts, (uint64_t)steps[i].restarts);
        if (steps[i].fresh) assert_int_equal(got.cycles, (int64_t)i);
    }
    assert_int_equal(st.received, 6);
    assert_int_equal(st.invalid, 0);
    wt_lcm_link_close(l);
}

/* Undecodable and invalid messages are counted and never reach the mailbox. */
static void test_invalid_dropped(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 7003);
    wt_lcm_link *l = open_memq(WT_LCM_BIT(WT_LCM_MOTOR_CMD));
    wt_lcm_motor_cmd m, got;
    wt_lcm_fill_random(&g, WT_LCM_MOTOR_CMD, &m);
    m.n_joints = 6;
    publish_seq(l, WT_LCM_MOTOR_CMD, &m, 1);
    assert_int_equal(wt_lcm_link_poll(l, 0), 1);
    /* garbage, an empty message, a heartbeat's bytes on the motor channel,
     * NaN forged into voltage_V[0], seq 0, seq negative */
    const unsigned char junk[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    assert_int_equal(wt_lcm_publish_raw(l, WT_LCM_CH_MOTOR_CMD, junk, sizeof junk), 0);
    assert_int_equal(wt_lcm_publish_raw(l, WT_LCM_CH_MOTOR_CMD, junk, 0), 0);
    wt_lcm_heartbeat hb;
    wt_lcm_fill_random(&g, WT_LCM_HEARTBEAT, &hb);
    unsigned char buf[WT_LCM_MSG_MAX];
    int n = wt_lcm_encode(WT_LCM_HEARTBEAT, &hb, buf, sizeof buf);
    assert_int_equal(wt_lcm_publish_raw(l, WT_LCM_CH_MOTOR_CMD, buf, (size_t)n), 0);
    m.seq = 2;
    n = wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf);
    buf[8 + 16 + 1] = 0x7f;
    buf[8 + 16 + 2] = 0xf0; /* +Inf or NaN depending on the rest */
    assert_int_equal(wt_lcm_publish_raw(l, WT_LCM_CH_MOTOR_CMD, buf, (size_t)n), 0);
    m.seq = 0;
    n = wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf);
    assert_int_equal(wt_lcm_publish_raw(l, WT_LCM_CH_MOTOR_CMD, buf, (size_t)n), 0);
    m.seq = -5;
    n = wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf);
    assert_int_equal(wt_lcm_publish_raw(l, WT_LCM_CH_MOTOR_CMD, buf, (size_t)n), 0);
    assert_int_equal(wt_lcm_link_poll(l, 0), 6);
    wt_lcm_rx_stats st;
    assert_int_equal(wt_lcm_take(l, WT_LCM_MOTOR_CMD, &got, &st), 1);
    assert_int_equal(st.invalid, 6);
    assert_int_equal(st.received, 1);
    assert_int_equal(got.seq, 1);
    m.seq = 1;
    assert_memory_equal(&got, &m, sizeof m);
    wt_lcm_link_close(l);
}

/* A wait returns after its timeout, not much later; a pending message ends it early.
 * Bounds: >= the timeout (ppoll never returns early), < timeout + 500 ms (a loaded
 * 2-core CI machine; the point is "bounded", not the latency). */
static void test_poll_timeout(void **state)
{
    (void)state;
    wt_lcm_link *l = open_memq(WT_LCM_ALL_KINDS);
    int64_t t0 = wt_mono_us();
    assert_int_equal(wt_lcm_link_poll(l, 30000), 0);
    int64_t dt = wt_mono_us() - t0;
    assert_true(dt >= 30000 && dt < 530000);
    t0 = wt_mono_us();
    assert_int_equal(wt_lcm_link_poll(l, 0), 0);
    assert_true(wt_mono_us() - t0 < 500000);
    wt_lcm_heartbeat hb;
    memset(&hb, 0, sizeof hb);
    assert_int_equal(wt_lcm_publish(l, WT_LCM_HEARTBEAT, &hb, NULL), 0);
    t0 = wt_mono_us();
    assert_int_equal(wt_lcm_link_poll(l, 10000000), 1);
    dt = wt_mono_us() - t0;
    assert_true(dt < 500000);
    assert_true(wt_lcm_link_fd(l) >= 0);
    wt_lcm_link_close(l);
}

/* One poll handles at most WT_LCM_POLL_MAX messages; the rest wait for the
 * next poll; the mailbox ends with the newest. */
static void test_poll_bound(void **state)
{
    (void)state;
    wt_lcm_link *l = open_memq(WT_LCM_ALL_KINDS);
    const int per_kind = 15, total = per_kind * WT_LCM_KIND_COUNT; /* 90 > 64 */
    for (int i = 0; i < per_kind; ++i)
        for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
            wt_lcm_any m;
            memset(&m, 0, sizeof m);
            assert_int_equal(wt_lcm_publish(l, (wt_lcm_kind)k, &m, NULL), 0);
        }
    assert_int_equal(wt_lcm_link_poll(l, 0), WT_LCM_POLL_MAX);
    assert_int_equal(wt_lcm_link_poll(l, 0), total - WT_LCM_POLL_MAX);
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
        wt_lcm_any m;
        wt_lcm_rx_stats st;
        assert_int_equal(wt_lcm_take(l, (wt_lcm_kind)k, &m, &st), 1);
        assert_int_equal(st.seq, per_kind);
        assert_int_equal(st.received, (uint64_t)per_kind);
        assert_int_equal(st.lost, 0);
    }
    wt_lcm_link_close(l);
}

/* ---- lockstep with an in-process simulator on the receive hook ---- */
typedef struct {
    wt_lcm_link *l;
    int mode;          /* 0 answer, 1 stale then answer, 2 never answer, 3 free-running state */
    int answered;
    double gain;
} responder;

static void respond(void *user, wt_lcm_kind kind, const void *msg)
{
    responder *r = user;
    if (kind != WT_LCM_MOTOR_CMD || r->mode == 2) return;
    const wt_lcm_motor_cmd *c = msg;
    wt_lcm_joint_state js;
    memset(&js, 0, sizeof js);
    js.n_joints = c->n_joints;
    for (int i = 0; i < c->n_joints; ++i) js.q[i] = r->gain * c->voltage_V[i];
    if (r->mode == 1) {
        js.cmd_seq = c->seq - 1; /* a late answer to the previous command */
        assert_int_equal(wt_lcm_publish(r->l, WT_LCM_JOINT_STATE, &js, NULL), 0);
    }
    if (r->mode == 3) {
        js.cmd_seq = 0;
        assert_int_equal(wt_lcm_publish(r->l, WT_LCM_JOINT_STATE, &js, NULL), 0);
    }
    js.cmd_seq = c->seq;
    assert_int_equal(wt_lcm_publish(r->l, WT_LCM_JOINT_STATE, &js, NULL), 0);
    r->answered++;
}

static void test_lockstep_exchange(void **state)
{
    (void)state;
    wt_lcm_link *l = open_memq(WT_LCM_BIT(WT_LCM_JOINT_STATE) | WT_LCM_BIT(WT_LCM_MOTOR_CMD));
    responder r = {.l = l, .mode = 0, .answered = 0, .gain = 0.5};
    wt_lcm_link_set_rx_hook(l, respond, &r);
    wt_lcm_motor_cmd c;
    memset(&c, 0, sizeof c);
    c.n_joints = 3;
    for (int step = 1; step <= 50; ++step) {
        r.mode = step % 10 == 3 ? 1 : step % 10 == 7 ? 3 : 0;
        for (int i = 0; i < 3; ++i) c.voltage_V[i] = step + 0.25 * i;
        wt_lcm_joint_state js;
        int64_t k = 0;
        assert_int_equal(wt_lcm_lockstep_exchange(l, &c, &js, 1000000, &k), 0);
        assert_int_equal(k, step);
        assert_int_equal(js.cmd_seq, step);
        for (int i = 0; i < 3; ++i) assert_true(js.q[i] == 0.5 * c.voltage_V[i]);
    }
    wt_lcm_lockstep_stats ls;
    assert_int_equal(wt_lcm_lockstep_stats_get(l, &ls), 0);
    assert_int_equal(ls.exchanges, 50);
    assert_int_equal(ls.timeouts, 0);
    assert_int_equal(ls.stale, 10); /* 5 late answers + 5 free-running states */
    /* the reply is in the mailbox, already taken */
    wt_lcm_joint_state js;
    assert_int_equal(wt_lcm_take(l, WT_LCM_JOINT_STATE, &js, NULL), 0);
    assert_int_equal(js.cmd_seq, 50);

    /* no answer: -ETIMEDOUT after the timeout (bounds as in test_poll_timeout) */
    r.mode = 2;
    const int64_t t0 = wt_mono_us();
    assert_int_equal(wt_lcm_lockstep_exchange(l, &c, &js, 20000, NULL), -ETIMEDOUT);
    const int64_t dt = wt_mono_us() - t0;
    assert_true(dt >= 20000 && dt < 520000);
    assert_int_equal(wt_lcm_lockstep_stats_get(l, &ls), 0);
    assert_int_equal(ls.timeouts, 1);
    /* the next exchange is not fooled by nothing arriving for the old one */
    r.mode = 0;
    assert_int_equal(wt_lcm_lockstep_exchange(l, &c, &js, 1000000, NULL), 0);
    assert_int_equal(js.cmd_seq, 52);
    /* bad arguments; a link that does not receive joint states */
    assert_int_equal(wt_lcm_lockstep_exchange(l, NULL, &js, 1000, NULL), -EINVAL);
    assert_int_equal(wt_lcm_lockstep_exchange(l, &c, &js, -1, NULL), -EINVAL);
    c.voltage_V[0] = NAN;
    assert_int_equal(wt_lcm_lockstep_exchange(l, &c, &js, 1000, NULL), -EINVAL);
    wt_lcm_link_close(l);
    wt_lcm_link *tx = open_memq(0);
    c.voltage_V[0] = 0;
    assert_int_equal(wt_lcm_lockstep_exchange(tx, &c, &js, 1000, NULL), -EINVAL);
    wt_lcm_link_close(tx);
}

/* An answer that arrives before the command was sent (queued earlier) is not
 * taken for the answer. */
static void test_lockstep_early_reply_ignored(void **state)
{
    (void)state;
    wt_lcm_link *l = open_memq(WT_LCM_BIT(WT_LCM_JOINT_STATE));
    wt_lcm_joint_state js;
    memset(&js, 0, sizeof js);
    js.n_joints = 1;
    js.cmd_seq = 1; /* pretends to answer the command about to be sent */
    assert_int_equal(wt_lcm_publish(l, WT_LCM_JOINT_STATE, &js, NULL), 0);
    wt_lcm_motor_cmd c;
    memset(&c, 0, sizeof c);
    c.n_joints = 1;
    assert_int_equal(wt_lcm_lockstep_exchange(l, &c, &js, 20000, NULL), -ETIMEDOUT);
    wt_lcm_lockstep_stats ls;
    wt_lcm_lockstep_stats_get(l, &ls);
    assert_int_equal(ls.stale, 1);
    wt_lcm_link_close(l);
}

/* A stream of messages that never answers (here: every joint state handled
 * makes the hook send another, so the queue is never empty) does not extend
 * the bounded wait. */
static void flood(void *user, wt_lcm_kind kind, const void *msg)
{
    wt_lcm_link *l = user;
    if (kind != WT_LCM_JOINT_STATE) return;
    wt_lcm_joint_state js = *(const wt_lcm_joint_state *)msg;
    js.cmd_seq = 0;
    assert_int_equal(wt_lcm_publish(l, WT_LCM_JOINT_STATE, &js, NULL), 0);
}

static void test_lockstep_flood_bounded(void **state)
{
    (void)state;
    wt_lcm_link *l = open_memq(WT_LCM_BIT(WT_LCM_JOINT_STATE));
    wt_lcm_joint_state js;
    memset(&js, 0, sizeof js);
    js.n_joints = 1;
    assert_int_equal(wt_lcm_publish(l, WT_LCM_JOINT_STATE, &js, NULL), 0);
    wt_lcm_link_set_rx_hook(l, flood, l);
    wt_lcm_motor_cmd c;
    memset(&c, 0, sizeof c);
    c.n_joints = 1;
    const int64_t t0 = wt_mono_us();
    assert_int_equal(wt_lcm_lockstep_exchange(l, &c, &js, 30000, NULL), -ETIMEDOUT);
    const int64_t dt = wt_mono_us() - t0;
    assert_true(dt >= 30000 && dt < 530000); /* bounds as in test_poll_timeout */
    wt_lcm_lockstep_stats ls;
    wt_lcm_lockstep_stats_get(l, &ls);
    assert_true(ls.stale > 10); /* the stream did flow meanwhile */
    wt_lcm_link_close(l);
}

/* The simulator's side: take each command once, answer with its seq. */
static void test_lockstep_sim_side(void **state)
{
    (void)state;
    wt_lcm_link *l = open_memq(WT_LCM_BIT(WT_LCM_JOINT_STATE) | WT_LCM_BIT(WT_LCM_MOTOR_CMD));
    wt_lcm_joint_state js;
    memset(&js, 0, sizeof js);
    js.n_joints = 2;
    assert_int_equal(wt_lcm_lockstep_reply(l, &js, NULL), -EAGAIN); /* nothing to answer */
    wt_lcm_motor_cmd c, got;
    memset(&c, 0, sizeof c);
    c.n_joints = 2;
    assert_int_equal(wt_lcm_lockstep_wait_cmd(l, &got, 10000), -ETIMEDOUT);
    for (int i = 1; i <= 5; ++i) {
        c.voltage_V[1] = i;
        assert_int_equal(wt_lcm_publish(l, WT_LCM_MOTOR_CMD, &c, NULL), 0);
        assert_int_equal(wt_lcm_lockstep_wait_cmd(l, &got, 1000000), 0);
        assert_int_equal(got.seq, i);
        assert_true(got.voltage_V[1] == i);
        js.cmd_seq = 777; /* overwritten by the link */
        int64_t s = 0;
        assert_int_equal(wt_lcm_lockstep_reply(l, &js, &s), 0);
        assert_int_equal(s, i);
        assert_int_equal(js.cmd_seq, 777); /* not modified */
        assert_int_equal(wt_lcm_link_poll(l, 1000000), 1);
        wt_lcm_joint_state back;
        assert_int_equal(wt_lcm_take(l, WT_LCM_JOINT_STATE, &back, NULL), 1);
        assert_int_equal(back.cmd_seq, i);
        /* the same command is not taken twice */
        assert_int_equal(wt_lcm_lockstep_wait_cmd(l, &got, 0), -ETIMEDOUT);
    }
    wt_lcm_lockstep_stats ls;
    wt_lcm_lockstep_stats_get(l, &ls);
    assert_int_equal(ls.commands, 5);
    assert_int_equal(ls.replies, 5);
    wt_lcm_link_close(l);
}

/* ---- logging ---- */
static void tmp_path(char *p, size_t cap, const char *tag)
{
    snprintf(p, cap, "%s/wt_lcm_%s_%ld.lcmlog", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", tag,
             (long)getpid());
}

/* The link's tap: everything published or stored, once each, in order,
 * decodable, equal to what was sent; event numbers 0.., times non-decreasing
 * and on the wall clock. */
static void test_link_log_tap(void **state)
{
    (void)state;
    char path[256];
    tmp_path(path, sizeof path, "tap");
    wt_lcm_log *log = NULL;
    assert_int_equal(wt_lcm_log_open(&log, path), 0);
    /* receives joint states and commands, publishes motor commands and status */
    wt_lcm_link *l = open_memq(WT_LCM_BIT(WT_LCM_JOINT_STATE) | WT_LCM_BIT(WT_LCM_CTRL_CMD) |
                               WT_LCM_BIT(WT_LCM_MOTOR_CMD));
    wt_lcm_link_set_log(l, log);
    wt_rng g;
    wt_rng_seed(&g, 7004);
    enum { N = 40 };
    wt_lcm_kind kinds[N];
    wt_lcm_any sent[N];
    const int64_t t_start = wt_wall_us();
    const wt_lcm_kind order[] = {WT_LCM_MOTOR_CMD, WT_LCM_JOINT_STATE, WT_LCM_CTRL_STATUS,
                                 WT_LCM_CTRL_CMD, WT_LCM_SETPOINT};
    int64_t seqs[WT_LCM_KIND_COUNT] = {0};
    for (int i = 0; i < N; ++i) {
        const wt_lcm_kind k = order[i % 5];
        kinds[i] = k;
        wt_lcm_fill_random(&g, k, &sent[i]);
        wt_lcm_msg_set_seq(k, &sent[i], ++seqs[k]);
        if (k == WT_LCM_JOINT_STATE || k == WT_LCM_CTRL_CMD)
            publish_seq(l, k, &sent[i], seqs[k]); /* as if from the peer: received, logged at receipt */
        else
            assert_int_equal(wt_lcm_publish(l, k, &sent[i], NULL), 0);
        assert_true(wt_lcm_link_poll(l, 0) >= 0);
    }
    wt_lcm_link_close(l);
    assert_int_equal(wt_lcm_log_events(log), N);
    assert_int_equal(wt_lcm_log_close(log), 0);

    wt_lcm_logr *r = NULL;
    assert_int_equal(wt_lcm_logr_open(&r, path), 0);
    wt_lcm_log_event ev;
    int64_t last_t = t_start;
    for (int i = 0; i < N; ++i) {
        assert_int_equal(wt_lcm_logr_next(r, &ev), 1);
        assert_int_equal(ev.eventnum, i);
        assert_string_equal(ev.channel, wt_lcm_channel(kinds[i]));
        assert_int_equal(ev.kind, (int)kinds[i]);
        assert_int_equal(ev.decode_status, 0);
        if (memcmp(&ev.msg, &sent[i], wt_lcm_msg_size(kinds[i])) != 0)
            fail_msg("event %d (%s) differs from what was sent", i, ev.channel);
        assert_true(ev.utime >= last_t);
        last_t = ev.utime;
    }
    assert_true(last_t <= wt_wall_us());
    assert_int_equal(wt_lcm_logr_next(r, &ev), 0);
    wt_lcm_logr_close(r);
    unlink(path);
}

/* The writer by itself: typed and raw events, foreign channels, the time
 * order kept, errors. */
static void test_log_writer(void **state)
{
    (void)state;
    char path[256];
    tmp_path(path, sizeof path, "writer");
    wt_lcm_log *log = NULL;
    assert_int_equal(wt_lcm_log_open(&log, path), 0);
    wt_rng g;
    wt_rng_seed(&g, 7005);
    wt_lcm_any m[WT_LCM_KIND_COUNT];
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
        wt_lcm_fill_random(&g, (wt_lcm_kind)k, &m[k]);
        assert_int_equal(wt_lcm_log_write(log, (wt_lcm_kind)k, &m[k], 1000 + 10 * k), 0);
    }
    assert_int_equal(wt_lcm_log_write_raw(log, "OTHER_CHANNEL", "xyz", 3, 900), 0); /* earlier: raised */
    assert_int_equal(wt_lcm_log_reordered(log), 1);
    assert_int_equal(wt_lcm_log_write_raw(log, "", "x", 1, 2000), -EINVAL);
    assert_int_equal(wt_lcm_log_write_raw(log, NULL, "x", 1, 2000), -EINVAL);
    m[0].joint_state.n_joints = 9;
    assert_int_equal(wt_lcm_log_write(log, WT_LCM_JOINT_STATE, &m[0], 2000), -EINVAL);
    m[0].joint_state.n_joints = 1;
    assert_int_equal(wt_lcm_log_events(log), WT_LCM_KIND_COUNT + 1);
    assert_int_equal(wt_lcm_log_close(log), 0);

    wt_lcm_logr *r = NULL;
    assert_int_equal(wt_lcm_logr_open(&r, path), 0);
    wt_lcm_log_event ev;
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
        assert_int_equal(wt_lcm_logr_next(r, &ev), 1);
        assert_int_equal(ev.kind, k);
        assert_int_equal(ev.utime, 1000 + 10 * k);
        assert_int_equal(ev.decode_status, 0);
    }
    assert_int_equal(wt_lcm_logr_next(r, &ev), 1);
    assert_int_equal(ev.kind, -1);
    assert_string_equal(ev.channel, "OTHER_CHANNEL");
    assert_int_equal(ev.utime, 1050);
    assert_int_equal(ev.len, 3);
    assert_int_equal(wt_lcm_logr_next(r, &ev), 0);
    wt_lcm_logr_close(r);
    unlink(path);

    assert_true(wt_lcm_log_open(&log, "/nonexistent-dir/x.lcmlog") < 0);
    assert_null(log);
    assert_int_equal(wt_lcm_log_open(&log, ""), -EINVAL);
    wt_lcm_logr *rr = NULL;
    assert_true(wt_lcm_logr_open(&rr, "/nonexistent-dir/x.lcmlog") < 0);
    assert_int_equal(wt_lcm_log_close(NULL), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_publish_take),
        cmocka_unit_test(test_take_errors),
        cmocka_unit_test(test_seq_accounting),
        cmocka_unit_test(test_invalid_dropped),
        cmocka_unit_test(test_poll_timeout),
        cmocka_unit_test(test_poll_bound),
        cmocka_unit_test(test_lockstep_exchange),
        cmocka_unit_test(test_lockstep_early_reply_ignored),
        cmocka_unit_test(test_lockstep_flood_bounded),
        cmocka_unit_test(test_lockstep_sim_side),
        cmocka_unit_test(test_link_log_tap),
        cmocka_unit_test(test_log_writer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
