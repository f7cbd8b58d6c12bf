/* The SocketCAN socket layer (hal/socketcan) on a live virtual bus. Runs under
 * scripts/vcan-run.sh (natively in a network namespace, or in a VM), which
 * provides WT_CAN_IF (classic vcan, MTU 16) and WT_CANFD_IF (FD vcan, MTU 72).
 *
 *   every frame type of the rtt bus (classic) and of the ur5 bus (FD + BRS),
 *   valid E2E, sent on one socket and received on another; modes and
 *   refusals; kernel filters drop foreign IDs, extended and remote frames;
 *   frames injected with `cansend` (can-utils): a flipped bit, a repeat, a
 *   counter jump, a short frame, a replay — each classified and not applied
 *   (the first frame only teaches the sequence); K bad in a row trip the
 *   watchdog and the receiver learns the sequence again; error frames (bus-off, error-passive, warning
 *   with counters, restart) latch the fault; a full device queue (tbf qdisc)
 *   gives bounded retries and -ENOBUFS; the receive timeout holds.
 *
 *   test_socketcan --emit   sends one known frame of each type on both buses
 *                           (for the candump | cantools decode check) and exits.
 * Random payloads: wt_rng, seed 20240613. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "codec_probe.h"
#include "can/wt_socketcan.h"
#include "wt_test.h"

#define SEED 20240613u

static const char *can_if, *canfd_if;

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec / 1e6;
}

/* The frame types on the bus of a robot with `joints` joints. */
static int bus_cfg(int joints, wt_socketcan_rx_cfg *cfg, int *db_index)
{
    int n = 0;
    for (int i = 0; i < WT_CAN_DB_N_MSGS; ++i) {
        const wt_can_db_msg *m = &wt_can_db_msgs[i];
        if (m->min_joints <= joints && joints <= m->max_joints) {
            cfg[n] = (wt_socketcan_rx_cfg){ m->id, m->e2e };
            db_index[n++] = i;
        }
    }
    return n;
}

static const probe_msg *probe_of(int db_index)
{
    for (const probe_msg *p = probe_msgs; p->name; ++p)
        if (p->db_index == db_index) return p;
    fail_msg("no probe entry for message %d", db_index);
    return NULL;
}

/* A frame of message db_index with random raw values and valid E2E. */
static void random_frame(int db_index, wt_rng *g, wt_e2e_tx *tx, uint8_t flags, wt_can_frame *f)
{
    const wt_can_db_msg *m = &wt_can_db_msgs[db_index];
    const probe_msg *p = probe_of(db_index);
    int64_t v[PROBE_MAX_SIGNALS];
    for (int i = 0; i < p->n; ++i)
        v[i] = p->raw_lo[i] + (int64_t)(wt_rng_u64(g) % (uint64_t)(p->raw_hi[i] - p->raw_lo[i] + 1));
    memset(f, 0, sizeof *f);
    f->id = m->id;
    f->len = m->length;
    f->flags = flags;
    assert_int_equal(p->pack(v, f->data, m->length), m->length);
    assert_int_equal(wt_e2e_protect(&m->e2e, tx, f->data, m->length), WT_OK);
}

/* cansend IF ID#HEX (classic) or ID##1HEX (FD with BRS). */
static void cansend(const char *ifn, uint16_t id, const uint8_t *d, int len, int fd)
{
    char cmd[256];
    int k = snprintf(cmd, sizeof cmd, "cansend %s %03X#%s", ifn, id, fd ? "#1" : "");
    for (int i = 0; i < len; ++i) k += snprintf(cmd + k, sizeof cmd - (size_t)k, "%02X", d[i]);
    if (system(cmd) != 0) fail_msg("failed: %s", cmd);
}

static void cansend_raw(const char *ifn, const char *frame)
{
    char cmd[256];
    snprintf(cmd, sizeof cmd, "cansend %s %s", ifn, frame);
    if (system(cmd) != 0) fail_msg("failed: %s", cmd);
}

static int recv_one(wt_socketcan *s, wt_can_frame *f, wt_e2e_result *r, int timeout_ms)
{
    return wt_socketcan_recv(s, f, r, timeout_ms);
}

static void all_frames(const char *ifn, int fd_mode, int joints)
{
    wt_socketcan_rx_cfg cfg[WT_SOCKETCAN_MAX_RX];
    int idx[WT_SOCKETCAN_MAX_RX];
    const int n = bus_cfg(joints, cfg, idx);
    wt_socketcan tx, rx;
    assert_int_equal(wt_socketcan_open(&tx, ifn, fd_mode, NULL, 0), 0);
    assert_int_equal(wt_socketcan_open(&rx, ifn, fd_mode, cfg, n), 0);
    wt_rng g;
    wt_rng_seed(&g, SEED + (unsigned)joints);
    wt_e2e_tx ctr[WT_SOCKETCAN_MAX_RX] = { { 0 } };
    const uint8_t flags = fd_mode ? (uint8_t)(WT_CAN_FLAG_FD | WT_CAN_FLAG_BRS) : 0;
    for (int round = 0; round < 3; ++round)
        for (int c = 0; c < n; ++c) {
            wt_can_frame f, got;
            wt_e2e_result r;
            random_frame(idx[c], &g, &ctr[c], flags, &f);
            assert_int_equal(wt_socketcan_send(&tx, &f), 0);
            const int i = recv_one(&rx, &got, &r, 2000);
            if (i != c) fail_msg("%s: sent %s, recv gave %d", ifn, wt_can_db_msgs[idx[c]].name, i);
            assert_int_equal(r, round == 0 ? WT_E2E_INITIAL : WT_E2E_OK);
            assert_int_equal(got.id, f.id);
            assert_int_equal(got.len, f.len);
            assert_int_equal(got.flags, flags);
            assert_memory_equal(got.data, f.data, f.len);
        }
    for (int c = 0; c < n; ++c) {
        const wt_e2e_rx *st = wt_socketcan_rx_state(&rx, c);
        assert_non_null(st);
        assert_int_equal(st->count[WT_E2E_OK], 2);
        assert_int_equal(st->tripped, 0);
    }
    assert_int_equal(rx.foreign, 0);
    /* refusals */
    wt_can_frame f = { .id = 0x800, .len = 8 };
    assert_int_equal(wt_socketcan_send(&tx, &f), -EINVAL);
    f = (wt_can_frame){ .id = 0x0C1, .len = 16, .flags = 0 };
    assert_int_equal(wt_socketcan_send(&tx, &f), -EINVAL); /* 16 bytes need FD */
    f = (wt_can_frame){ .id = 0x101, .len = 8, .flags = WT_CAN_FLAG_BRS };
    assert_int_equal(wt_socketcan_send(&tx, &f), -EINVAL); /* BRS without FD */
    f = (wt_can_frame){ .id = 0x7FE, .len = 16, .flags = WT_CAN_FLAG_FD }; /* ID outside the filter */
    assert_int_equal(wt_socketcan_send(&tx, &f), fd_mode ? 0 : -EOPNOTSUPP);
    f = (wt_can_frame){ .id = 0x7FE, .len = 13, .flags = WT_CAN_FLAG_FD };
    assert_int_equal(wt_socketcan_send(&tx, &f), fd_mode ? -EINVAL : -EOPNOTSUPP);
    /* send -> receive latency on this bus (information for the HIL budget) */
    double lat[200];
    for (int k = 0; k < 200; ++k) {
        wt_can_frame a, b;
        wt_e2e_result r;
        random_frame(idx[0], &g, &ctr[0], flags, &a);
        const double t0 = now_ms();
        assert_int_equal(wt_socketcan_send(&tx, &a), 0);
        assert_int_equal(recv_one(&rx, &b, &r, 2000), 0);
        lat[k] = (now_ms() - t0) * 1e3;
    }
    for (int a = 1; a < 200; ++a)
        for (int b = a; b > 0 && lat[b - 1] > lat[b]; --b) { double t = lat[b]; lat[b] = lat[b - 1]; lat[b - 1] = t; }
    print_message("%s (%s): send->recv latency median %.0f us, p99 %.0f us, max %.0f us\n", ifn,
                  fd_mode ? "FD" : "classic", lat[100], lat[197], lat[199]);
    wt_socketcan_close(&tx);
    wt_socketcan_close(&rx);
}

static void test_classic_bus_all_frames(void **state)
{
    (void)state;
    all_frames(can_if, 0, 3); /* the rtt bus */
    wt_socketcan s;
    assert_int_equal(wt_socketcan_open(&s, can_if, 1, NULL, 0), -EOPNOTSUPP); /* MTU 16 */
    assert_int_equal(s.fd, -1);
    assert_int_equal(wt_socketcan_open(&s, "wtnosuch0", 0, NULL, 0), -ENODEV);
}

static void test_fd_bus_all_frames(void **state)
{
    (void)state;
    all_frames(canfd_if, 1, 6); /* the ur5 bus */
    /* a classic-mode socket on the FD bus: classic frames reach it, FD ones do not */
    wt_socketcan_rx_cfg cfg[WT_SOCKETCAN_MAX_RX];
    int idx[WT_SOCKETCAN_MAX_RX];
    bus_cfg(3, cfg, idx);
    wt_socketcan tx, crx, frx;
    assert_int_equal(wt_socketcan_open(&tx, canfd_if, 1, NULL, 0), 0);
    assert_int_equal(wt_socketcan_open(&crx, canfd_if, 0, cfg, 7), 0);
    assert_int_equal(wt_socketcan_open(&frx, canfd_if, 1, cfg, 7), 0);
    wt_rng g;
    wt_rng_seed(&g, SEED);
    wt_e2e_tx t0 = { 0 }, t1 = { 0 };
    wt_can_frame a, b, got;
    wt_e2e_result r;
    random_frame(WT_CAN_DB_JOINT_STATE0, &g, &t0, WT_CAN_FLAG_FD | WT_CAN_FLAG_BRS, &a);
    random_frame(WT_CAN_DB_JOINT_STATE1, &g, &t1, 0, &b);
    assert_int_equal(wt_socketcan_send(&tx, &a), 0);
    assert_int_equal(wt_socketcan_send(&tx, &b), 0);
    assert_int_equal(recv_one(&crx, &got, &r, 1000), 4); /* JointState1: entry 4 of the rtt table */
    assert_int_equal(got.flags, 0);
    assert_int_equal(recv_one(&crx, &got, &r, 100), -EAGAIN); /* the FD frame never came */
    assert_int_equal(recv_one(&frx, &got, &r, 1000), 3);
    assert_int_equal(got.flags, WT_CAN_FLAG_FD | WT_CAN_FLAG_BRS);
    assert_int_equal(recv_one(&frx, &got, &r, 1000), 4);
    assert_int_equal(got.flags, 0);
    assert_int_equal(r, WT_E2E_INITIAL);
    wt_socketcan_close(&tx);
    wt_socketcan_close(&crx);
    wt_socketcan_close(&frx);
}

static void test_filters_drop_foreign(void **state)
{
    (void)state;
    wt_socketcan_rx_cfg cfg[WT_SOCKETCAN_MAX_RX];
    int idx[WT_SOCKETCAN_MAX_RX];
    const int n = bus_cfg(3, cfg, idx);
    wt_socketcan tx, rx;
    assert_int_equal(wt_socketcan_open(&tx, can_if, 0, NULL, 0), 0);
    assert_int_equal(wt_socketcan_open(&rx, can_if, 0, cfg, n), 0);
    const uint16_t foreign[] = { 0x100, 0x7FF, 0x000, 0x0C1 /* ur5 only */, 0x104 /* JointState3 */, 0x111 };
    for (size_t k = 0; k < sizeof foreign / sizeof foreign[0]; ++k) {
        wt_can_frame f = { .id = foreign[k], .len = 8 };
        assert_int_equal(wt_socketcan_send(&tx, &f), 0);
    }
    cansend_raw(can_if, "00000101#0011223344556677"); /* extended frame, same number as JointState0 */
    cansend_raw(can_if, "101#R");                     /* remote frame of JointState0 */
    cansend_raw(can_if, "00000010#R");
    wt_can_frame got;
    wt_e2e_result r;
    assert_int_equal(recv_one(&rx, &got, &r, 300), -EAGAIN);
    assert_int_equal(rx.foreign, 0); /* dropped in the kernel, never reached us */
    for (int c = 0; c < n; ++c) assert_int_equal(wt_socketcan_rx_state(&rx, c)->count[WT_E2E_WRONG_CRC], 0);
    /* and the filter still passes ours */
    wt_rng g;
    wt_rng_seed(&g, SEED);
    wt_e2e_tx t = { 0 };
    wt_can_frame f;
    random_frame(WT_CAN_DB_JOINT_STATE0, &g, &t, 0, &f);
    assert_int_equal(wt_socketcan_send(&tx, &f), 0);
    assert_int_equal(recv_one(&rx, &got, &r, 1000), 3);
    assert_int_equal(r, WT_E2E_INITIAL);
    /* a socket without rx entries receives no data frames at all */
    wt_socketcan none;
    assert_int_equal(wt_socketcan_open(&none, can_if, 0, NULL, 0), 0);
    assert_int_equal(wt_socketcan_send(&tx, &f), 0);
    assert_int_equal(recv_one(&none, &got, &r, 200), -EAGAIN);
    wt_socketcan_close(&none);
    wt_socketcan_close(&tx);
    wt_socketcan_close(&rx);
}

/* JointState0 with counter ctr and position pos, valid E2E. */
static void joint_frame(uint8_t ctr, int32_t pos, uint8_t d[8])
{
    const wt_can_db_msg *m = &wt_can_db_msgs[WT_CAN_DB_JOINT_STATE0];
    struct wt_can_joint_state0_t s;
    wt_can_joint_state0_init(&s);
    s.position = pos;
    s.velocity = -1234;
    s.current = 321;
    assert_int_equal(wt_can_joint_state0_pack(d, &s, 8), 8);
    wt_e2e_tx tx = { ctr };
    assert_int_equal(wt_e2e_protect(&m->e2e, &tx, d, 8), WT_OK);
}

/* What a HAL does: apply a frame only if usable. Returns the classification. */
static wt_e2e_result deliver(wt_socketcan *rx, int32_t *applied)
{
    wt_can_frame got;
    wt_e2e_result r;
    assert_int_equal(recv_one(rx, &got, &r, 2000), 3);
    if (wt_e2e_usable(r)) {
        struct wt_can_joint_state0_t s;
        assert_int_equal(wt_can_joint_state0_unpack(&s, got.data, got.len), 0);
        *applied = s.position;
    }
    return r;
}

static void test_injected_bad_frames(void **state)
{
    (void)state;
    wt_socketcan_rx_cfg cfg[WT_SOCKETCAN_MAX_RX];
    int idx[WT_SOCKETCAN_MAX_RX];
    const int n = bus_cfg(3, cfg, idx);
    assert_int_equal(cfg[3].id, 0x101);
    const int K = cfg[3].e2e.trip_after, MAXD = cfg[3].e2e.max_delta;
    wt_socketcan rx;
    assert_int_equal(wt_socketcan_open(&rx, can_if, 0, cfg, n), 0);
    uint8_t d[8], bad[8];
    int32_t applied = 0;

    joint_frame(0, 500, d);
    cansend(can_if, 0x101, d, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_INITIAL); /* the sequence learned, not used */
    assert_int_equal(applied, 0);
    joint_frame(1, 1000, d);
    cansend(can_if, 0x101, d, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_OK);
    assert_int_equal(applied, 1000);

    joint_frame(2, 2000, d);
    memcpy(bad, d, 8);
    bad[3] ^= 0x10; /* one flipped bit in the position */
    cansend(can_if, 0x101, bad, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_WRONG_CRC);
    assert_int_equal(applied, 1000); /* not applied */

    cansend(can_if, 0x101, d, 8, 0); /* the genuine frame 2 */
    assert_int_equal(deliver(&rx, &applied), WT_E2E_OK);
    assert_int_equal(applied, 2000);

    joint_frame(2, 2500, bad); /* a repeat of sequence 2 (new content, same sequence) */
    cansend(can_if, 0x101, bad, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_REPEATED);
    assert_int_equal(applied, 2000);

    joint_frame((uint8_t)(2 + MAXD + 1), 3000, d); /* jumped past max_delta */
    cansend(can_if, 0x101, d, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_WRONG_SEQUENCE);
    assert_int_equal(applied, 2000);

    joint_frame((uint8_t)(2 + MAXD + 2), 4000, d);
    cansend(can_if, 0x101, d, 7, 0); /* a short frame */
    assert_int_equal(deliver(&rx, &applied), WT_E2E_WRONG_LENGTH);
    assert_int_equal(applied, 2000);

    cansend(can_if, 0x101, d, 8, 0); /* resynced on the jump: the next one is good */
    assert_int_equal(deliver(&rx, &applied), WT_E2E_OK);
    assert_int_equal(applied, 4000);

    /* a replay of the frame 15 transmissions before that one (its 4-bit
     * counter says "the next"): WRONG_CRC, and the genuine next is OK */
    joint_frame((uint8_t)(2 + MAXD + 2 - 15), 4100, bad);
    cansend(can_if, 0x101, bad, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_WRONG_CRC);
    assert_int_equal(applied, 4000);
    joint_frame((uint8_t)(2 + MAXD + 3), 4500, d);
    cansend(can_if, 0x101, d, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_OK);
    assert_int_equal(applied, 4500);

    /* K bad in a row trip the watchdog; the caller reads it */
    for (int k = 0; k < K; ++k) {
        assert_int_equal(wt_socketcan_rx_state(&rx, 3)->tripped, 0);
        cansend(can_if, 0x101, d, 8, 0); /* the same frame again */
        assert_int_equal(deliver(&rx, &applied), WT_E2E_REPEATED);
    }
    const wt_e2e_rx *st = wt_socketcan_rx_state(&rx, 3);
    assert_int_equal(st->tripped, 1);
    assert_int_equal(st->bad_in_row, K);
    joint_frame((uint8_t)(2 + MAXD + 4), 5000, d); /* the trip dropped the reference: learned again */
    cansend(can_if, 0x101, d, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_INITIAL);
    joint_frame((uint8_t)(2 + MAXD + 5), 5000, d);
    cansend(can_if, 0x101, d, 8, 0);
    assert_int_equal(deliver(&rx, &applied), WT_E2E_OK);
    assert_int_equal(applied, 5000);
    assert_int_equal(wt_socketcan_rx_state(&rx, 3)->tripped, 1); /* latched */
    assert_int_equal(wt_socketcan_rx_reset(&rx, 3), 0);
    assert_int_equal(wt_socketcan_rx_state(&rx, 3)->tripped, 0);
    assert_int_equal(st->count[WT_E2E_WRONG_CRC], 2);
    assert_int_equal(st->count[WT_E2E_WRONG_SEQUENCE], 1);
    assert_int_equal(st->count[WT_E2E_WRONG_LENGTH], 1);
    assert_int_equal(st->count[WT_E2E_INITIAL], 2);
    assert_int_equal(st->count[WT_E2E_REPEATED], 1 + K);
    wt_socketcan_close(&rx);
}

static void test_error_frames_latch(void **state)
{
    (void)state;
    wt_socketcan_rx_cfg cfg[WT_SOCKETCAN_MAX_RX];
    int idx[WT_SOCKETCAN_MAX_RX];
    const int n = bus_cfg(3, cfg, idx);
    wt_socketcan rx;
    assert_int_equal(wt_socketcan_open(&rx, can_if, 0, cfg, n), 0);
    wt_can_fault ft;
    wt_can_frame got;
    wt_e2e_result r;
    /* error frames as a controller's driver reports them (IDs with
     * CAN_ERR_FLAG 0x20000000; cansend marks 8-digit IDs extended, which the
     * decoding ignores) */
    cansend_raw(can_if, "20000040#0000000000000000"); /* CAN_ERR_BUSOFF */
    assert_int_equal(recv_one(&rx, &got, &r, 300), -EAGAIN);
    assert_int_equal(wt_socketcan_fault(&rx, &ft), 0);
    assert_int_equal(ft.latched, WT_CAN_FAULT_BUS_OFF);
    assert_int_equal(ft.active, WT_CAN_FAULT_BUS_OFF);
    assert_int_equal(ft.error_frames, 1);
    cansend_raw(can_if, "20000100#0000000000000000"); /* CAN_ERR_RESTARTED */
    cansend_raw(can_if, "20000004#0020000000000000"); /* CAN_ERR_CRTL, TX passive */
    cansend_raw(can_if, "20000204#0008000000008811"); /* CRTL TX warning + CAN_ERR_CNT tx 0x88 rx 0x11 */
    assert_int_equal(recv_one(&rx, &got, &r, 300), -EAGAIN);
    assert_int_equal(wt_socketcan_fault(&rx, &ft), 0);
    assert_int_equal(ft.latched, WT_CAN_FAULT_BUS_OFF | WT_CAN_FAULT_RESTARTED | WT_CAN_FAULT_ERROR_PASSIVE |
                                     WT_CAN_FAULT_ERROR_WARNING);
    assert_int_equal(ft.active, WT_CAN_FAULT_ERROR_PASSIVE | WT_CAN_FAULT_ERROR_WARNING);
    assert_true(ft.latched & WT_CAN_FAULT_SEVERE);
    assert_int_equal(ft.tx_errors, 0x88);
    assert_int_equal(ft.rx_errors, 0x11);
    cansend_raw(can_if, "20000004#0040000000000000"); /* back to error-active */
    cansend_raw(can_if, "20000002#0000000000000000"); /* lost arbitration only: not subscribed, never seen */
    cansend_raw(can_if, "20000006#0001000000000000"); /* lost arbitration + CRTL RX overflow */
    cansend_raw(can_if, "20000018#0000000000000000"); /* protocol violation + transceiver */
    cansend_raw(can_if, "20000021#0000000000000000"); /* no ACK + TX timeout */
    cansend_raw(can_if, "20000080#0000000000000000"); /* bus error */
    /* error frames do not hold up data frames */
    uint8_t d[8];
    joint_frame(0, 77, d);
    cansend(can_if, 0x101, d, 8, 0);
    assert_int_equal(recv_one(&rx, &got, &r, 1000), 3);
    assert_int_equal(r, WT_E2E_INITIAL);
    assert_int_equal(wt_socketcan_fault(&rx, &ft), 0);
    assert_int_equal(ft.active, 0);
    assert_int_equal(ft.latched & (WT_CAN_FAULT_RX_OVERFLOW | WT_CAN_FAULT_PROTOCOL | WT_CAN_FAULT_TRANSCEIVER |
                                   WT_CAN_FAULT_NO_ACK | WT_CAN_FAULT_TX_TIMEOUT | WT_CAN_FAULT_BUS_ERROR),
                     WT_CAN_FAULT_RX_OVERFLOW | WT_CAN_FAULT_PROTOCOL | WT_CAN_FAULT_TRANSCEIVER |
                         WT_CAN_FAULT_NO_ACK | WT_CAN_FAULT_TX_TIMEOUT | WT_CAN_FAULT_BUS_ERROR);
    assert_true(ft.latched & WT_CAN_FAULT_SEVERE); /* still latched */
    assert_int_equal(ft.error_frames, 9);
    assert_int_equal(wt_socketcan_clear_fault(&rx), 0);
    assert_int_equal(wt_socketcan_fault(&rx, &ft), 0);
    assert_int_equal(ft.latched, 0);
    assert_int_equal(ft.error_frames, 0);
    wt_socketcan_close(&rx);
}

static void test_full_queue_bounded_retry(void **state)
{
    (void)state;
    char cmd[200];
    /* a device queue that holds ~6 frames and drains at 100 kbit/s (~780 frames/s) */
    snprintf(cmd, sizeof cmd, "tc qdisc add dev %s root tbf rate 100kbit burst 200 limit 100", can_if);
    if (system(cmd) != 0) fail_msg("cannot add the tbf qdisc: %s", cmd);
    wt_socketcan tx;
    assert_int_equal(wt_socketcan_open(&tx, can_if, 0, NULL, 0), 0);
    wt_can_frame f = { .id = 0x123, .len = 8 };
    int ok[2] = { 0, 0 }, refused[2] = { 0, 0 }, other = 0, most_retries_exceeded = 0;
    uint32_t retries[2];
    double worst = 0;
    /* phase 0 without retries: the burst overruns the queue; phase 1 with
     * the default retries */
    for (int phase = 0; phase < 2; ++phase) {
        tx.send_retries = phase ? 4 : 0;
        const uint32_t r0 = tx.tx_retries;
        for (int k = 0; k < 150; ++k) {
            const uint32_t before = tx.tx_retries;
            const double t0 = now_ms();
            const int r = wt_socketcan_send(&tx, &f);
            const double dt = now_ms() - t0;
            if (phase && dt > worst) worst = dt;
            if (tx.tx_retries - before > (uint32_t)tx.send_retries) most_retries_exceeded++;
            if (r == 0) ok[phase]++;
            else if (r == -ENOBUFS || r == -EAGAIN) refused[phase]++;
            else other++;
        }
        retries[phase] = tx.tx_retries - r0;
        struct timespec drain = { 0, 100000000 };
        nanosleep(&drain, NULL);
    }
    print_message("full queue: no retries: %d sent, %d refused; 4 retries: %d sent, %d refused, %u retries, "
                  "longest send %.2f ms\n", ok[0], refused[0], ok[1], refused[1], retries[1], worst);
    snprintf(cmd, sizeof cmd, "tc qdisc del dev %s root", can_if);
    if (system(cmd) != 0) fail_msg("cannot remove the qdisc: %s", cmd);
    assert_int_equal(other, 0);
    assert_true(refused[0] > 0); /* the queue did fill: -ENOBUFS reaches the caller */
    assert_int_equal(retries[0], 0);
    assert_true(retries[1] > 0); /* with retries the full queue is retried, */
    assert_true(ok[1] > 6);      /* and frames beyond the queue's ~6 get through */
    /* bounded: never more than send_retries retries in one call (exact), so
     * at most 5 writes and 4 x 100 us sleeps; the wall-clock guard only
     * catches a send that blocks (a TCG guest on a shared host took up to
     * 18 ms here). */
    assert_int_equal(most_retries_exceeded, 0);
    assert_true(worst < 1000.0);
    wt_socketcan_close(&tx);
}

static void test_recv_timeout(void **state)
{
    (void)state;
    wt_socketcan rx;
    wt_socketcan_rx_cfg one = { 0x101, wt_can_db_msgs[WT_CAN_DB_JOINT_STATE0].e2e };
    assert_int_equal(wt_socketcan_open(&rx, can_if, 0, &one, 1), 0);
    wt_can_frame got;
    wt_e2e_result r;
    double t0 = now_ms();
    assert_int_equal(recv_one(&rx, &got, &r, 0), -EAGAIN);
    const double t_zero = now_ms() - t0;
    t0 = now_ms();
    assert_int_equal(recv_one(&rx, &got, &r, 80), -EAGAIN);
    const double t_80 = now_ms() - t0;
    print_message("recv timeout 0 ms took %.2f ms, 80 ms took %.2f ms\n", t_zero, t_80);
    assert_true(t_80 >= 80.0);
    assert_true(t_80 < 80.0 + 2000.0); /* catches a wait past the deadline; generous for a loaded TCG guest */
    assert_true(t_zero < 50.0);
    assert_int_equal(recv_one(&rx, &got, &r, -1), -EINVAL);
    wt_socketcan_close(&rx);
}

/* One known frame of every type on both buses, for the candump check. */
static int emit(void)
{
    wt_socketcan c, f;
    int e;
    if ((e = wt_socketcan_open(&c, can_if, 0, NULL, 0)) || (e = wt_socketcan_open(&f, canfd_if, 1, NULL, 0))) {
        fprintf(stderr, "emit: open: %s\n", strerror(-e));
        return 1;
    }
    wt_rng g;
    wt_rng_seed(&g, SEED);
    for (int i = 0; i < WT_CAN_DB_N_MSGS; ++i) {
        const wt_can_db_msg *m = &wt_can_db_msgs[i];
        wt_e2e_tx t = { 0 };
        wt_can_frame fr;
        random_frame(i, &g, &t, 0, &fr);
        /* a few signals with known physical values, through wt_cansig */
        int32_t raw;
        if (i == WT_CAN_DB_VOLTAGE_CMD3) {
            struct wt_can_voltage_cmd3_t s;
            wt_can_voltage_cmd3_unpack(&s, fr.data, fr.len);
            wt_cansig_encode_f32(&wt_cansig_voltage_cmd3_u0, 12.345f, &raw);
            s.u0 = (int16_t)raw;
            wt_can_voltage_cmd3_pack(fr.data, &s, fr.len);
        } else if (i == WT_CAN_DB_VOLTAGE_CMD6) {
            struct wt_can_voltage_cmd6_t s;
            wt_can_voltage_cmd6_unpack(&s, fr.data, fr.len);
            wt_cansig_encode_f32(&wt_cansig_voltage_cmd6_u5, -47.5f, &raw);
            s.u5 = (int16_t)raw;
            wt_can_voltage_cmd6_pack(fr.data, &s, fr.len);
        } else if (i == WT_CAN_DB_JOINT_STATE0) {
            struct wt_can_joint_state0_t s;
            wt_can_joint_state0_unpack(&s, fr.data, fr.len);
            s.position = 123456;
            wt_can_joint_state0_pack(fr.data, &s, fr.len);
        } else if (i == WT_CAN_DB_HEARTBEAT) {
            struct wt_can_heartbeat_t s;
            wt_can_heartbeat_unpack(&s, fr.data, fr.len);
            s.state = WT_CAN_HEARTBEAT_STATE_RUNNING_CHOICE;
            wt_can_heartbeat_pack(fr.data, &s, fr.len);
        }
        t.counter = 0;
        wt_e2e_protect(&m->e2e, &t, fr.data, fr.len);
        if (m->max_joints >= 3 && m->min_joints <= 3 && (e = wt_socketcan_send(&c, &fr))) break;
        fr.flags = WT_CAN_FLAG_FD | WT_CAN_FLAG_BRS;
        if (m->min_joints <= 6 && m->max_joints >= 6 && (e = wt_socketcan_send(&f, &fr))) break;
        printf("emitted %s\n", m->name);
    }
    wt_socketcan_close(&c);
    wt_socketcan_close(&f);
    if (e) fprintf(stderr, "emit: send: %s\n", strerror(-e));
    return e ? 1 : 0;
}

int main(int argc, char **argv)
{
    can_if = getenv("WT_CAN_IF");
    canfd_if = getenv("WT_CANFD_IF");
    if (!can_if || !canfd_if) {
        fprintf(stderr, "test_socketcan: WT_CAN_IF / WT_CANFD_IF unset: run under scripts/vcan-run.sh\n");
        return 1;
    }
    if (argc > 1 && !strcmp(argv[1], "--emit")) return emit();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classic_bus_all_frames),
        cmocka_unit_test(test_fd_bus_all_frames),
        cmocka_unit_test(test_filters_drop_foreign),
        cmocka_unit_test(test_injected_bad_frames),
        cmocka_unit_test(test_error_frames_latch),
        cmocka_unit_test(test_full_queue_bounded_retry),
        cmocka_unit_test(test_recv_timeout),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
