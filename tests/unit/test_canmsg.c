/* The protocol messages in physical units (proto/can/wt_canmsg.h):
 * which bus a robot gets, every message encoded, E2E-checked and decoded
 * back within half a quantum, saturation counted, the brake bits and the
 * 15-bit voltages where the DBC puts them (read back bit by bit here, not
 * with the generated codec), bad frames refused. The bus itself is tested in
 * tests/hil (make hil-can). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <string.h>

#include "wt_can_db.h"
#include "wt_canmsg.h"
#include "wt_test.h"

/* Little-endian (Intel) DBC signal `start|len` read from the frame's bits:
 * bit k is bit k%8 of byte k/8. Independent of the generated codec. */
static int64_t bits(const uint8_t *d, int start, int len, int is_signed)
{
    uint64_t v = 0;
    for (int i = 0; i < len; ++i) {
        const int k = start + i;
        v |= (uint64_t)((d[k / 8] >> (k % 8)) & 1u) << i;
    }
    if (is_signed && (v >> (len - 1)) & 1u) return (int64_t)v - ((int64_t)1 << len);
    return (int64_t)v;
}

static void check_e2e(const wt_can_frame *f, int idx)
{
    const wt_can_db_msg *m = &wt_can_db_msgs[idx];
    wt_e2e_rx rx;
    wt_e2e_rx_init(&rx);
    wt_e2e_result r;
    assert_int_equal(f->id, m->id);
    assert_int_equal(f->len, m->length);
    assert_int_equal(wt_e2e_check(&m->e2e, &rx, f->data, f->len, &r), WT_OK);
    assert_int_equal(r, WT_E2E_INITIAL); /* a valid frame: a fresh receiver learns its sequence */
}

static void test_bus(void **state)
{
    (void)state;
    wt_canbus b;
    assert_int_equal(wt_canbus_for(0, &b), -EINVAL);
    assert_int_equal(wt_canbus_for(7, &b), -EINVAL);
    for (int n = 1; n <= 3; ++n) {
        assert_int_equal(wt_canbus_for(n, &b), 0);
        assert_int_equal(b.fd, 0);
        assert_int_equal(b.flags, 0);
        assert_int_equal(b.volt_msg, WT_CAN_DB_VOLTAGE_CMD3);
    }
    for (int n = 4; n <= 6; ++n) {
        assert_int_equal(wt_canbus_for(n, &b), 0);
        assert_int_equal(b.fd, 1);
        assert_int_equal(b.flags, WT_CAN_FLAG_FD | WT_CAN_FLAG_BRS);
        assert_int_equal(b.volt_msg, WT_CAN_DB_VOLTAGE_CMD6);
    }
}

/* Voltages, brakes, arc, enable: random values, seed 9107. */
static void test_volt_round_trip(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 9107);
    for (int n = 1; n <= 6; ++n) {
        wt_canbus b;
        assert_int_equal(wt_canbus_for(n, &b), 0);
        const double umax = b.volt_msg == WT_CAN_DB_VOLTAGE_CMD3 ? 81.915 : 163.835;
        wt_e2e_tx tx;
        wt_e2e_tx_init(&tx);
        for (int it = 0; it < 500; ++it) {
            wt_canmsg_volt v, w;
            memset(&v, 0, sizeof v);
            v.n = n;
            for (int j = 0; j < n; ++j) v.u_V[j] = (float)wt_rng_uniform(&g, -48.0, 48.0);
            v.brake = (uint8_t)(wt_rng_u64(&g) & ((1u << n) - 1u));
            v.arc_on = (uint8_t)(wt_rng_u64(&g) & 1u);
            v.drive_enable = (uint8_t)(wt_rng_u64(&g) & 1u);
            wt_can_frame f;
            assert_int_equal(wt_canmsg_volt_encode(&b, &v, &tx, &f), 0); /* within ±48 V: nothing clamped */
            assert_int_equal(f.flags, b.flags);
            check_e2e(&f, b.volt_msg);
            assert_int_equal(wt_canmsg_volt_decode(&b, &f, &w), 0);
            assert_int_equal(w.n, n);
            assert_int_equal(w.brake, v.brake);
            assert_int_equal(w.arc_on, v.arc_on);
            assert_int_equal(w.drive_enable, v.drive_enable);
            for (int j = 0; j < n; ++j)
                /* half the 5 mV step, plus float rounding of values up to 48 V */
                assert_true(fabs((double)w.u_V[j] - (double)v.u_V[j]) <= 0.0025 + 1e-5);
            /* the layout itself, bit by bit (the DBC: ArcOn 12|1, DriveEnable 13|1,
             * classic Brake 14|3 and U 17/32/47|15s; FD U 16+16j|16s, Brake 112|6) */
            assert_int_equal(bits(f.data, 12, 1, 0), v.arc_on);
            assert_int_equal(bits(f.data, 13, 1, 0), v.drive_enable);
            if (b.volt_msg == WT_CAN_DB_VOLTAGE_CMD3) {
                assert_int_equal(bits(f.data, 14, 3, 0), v.brake);
                static const int start[3] = { 17, 32, 47 };
                for (int j = 0; j < 3; ++j) {
                    const double want = j < n ? v.u_V[j] : 0.0;
                    assert_true(fabs((double)bits(f.data, start[j], 15, 1) * 0.005 - want) <= 0.0025 + 1e-5);
                }
            } else {
                assert_int_equal(bits(f.data, 112, 6, 0), v.brake);
                for (int j = 0; j < 6; ++j) {
                    const double want = j < n ? v.u_V[j] : 0.0;
                    assert_true(fabs((double)bits(f.data, 16 + 16 * j, 16, 1) * 0.005 - want) <= 0.0025 + 1e-5);
                }
            }
            (void)umax;
        }
        /* saturation: beyond the range -> the range's end, counted; NaN -> 0 V, counted */
        wt_canmsg_volt v, w;
        memset(&v, 0, sizeof v);
        v.n = n;
        v.u_V[0] = 1000.0f;
        if (n > 1) v.u_V[1] = NAN;
        wt_can_frame f;
        assert_int_equal(wt_canmsg_volt_encode(&b, &v, &tx, &f), n > 1 ? 2 : 1);
        assert_int_equal(wt_canmsg_volt_decode(&b, &f, &w), 0);
        assert_true(fabs((double)w.u_V[0] - umax) < 1e-3);
        if (n > 1) assert_true(w.u_V[1] == 0.0f);
        /* brake bits beyond the joints are not sent */
        v.brake = 0xFF;
        assert_true(wt_canmsg_volt_encode(&b, &v, &tx, &f) >= 0);
        assert_int_equal(wt_canmsg_volt_decode(&b, &f, &w), 0);
        assert_int_equal(w.brake, (1u << n) - 1u);
        /* a count mismatch is refused */
        v.n = n == 6 ? 5 : n + 1;
        assert_int_equal(wt_canmsg_volt_encode(&b, &v, &tx, &f), -EINVAL);
    }
}

/* Joint states, seed 9108: counts exact, velocity within 8 counts/s, current within 10 mA. */
static void test_joint_round_trip(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 9108);
    wt_canbus b;
    assert_int_equal(wt_canbus_for(6, &b), 0);
    wt_e2e_tx tx[6];
    for (int j = 0; j < 6; ++j) wt_e2e_tx_init(&tx[j]);
    for (int it = 0; it < 3000; ++it) {
        const int j = (int)(wt_rng_u64(&g) % 6u);
        wt_canmsg_joint m, w;
        m.counts = (int32_t)wt_rng_uniform(&g, -2097152.0, 2097151.0);
        m.vel_counts_s = (float)wt_rng_uniform(&g, -500000.0, 500000.0);
        m.current_A = (float)wt_rng_uniform(&g, -160.0, 160.0);
        wt_can_frame f;
        assert_int_equal(wt_canmsg_joint_encode(&b, j, &m, &tx[j], &f), 0);
        check_e2e(&f, WT_CAN_DB_JOINT_STATE0 + j);
        int jj = -1;
        assert_int_equal(wt_canmsg_joint_decode(&f, &jj, &w), 0);
        assert_int_equal(jj, j);
        assert_int_equal(w.counts, m.counts);
        assert_true(fabs((double)w.vel_counts_s - (double)m.vel_counts_s) <= 8.0 + 0.05);   /* half of 16 counts/s */
        assert_true(fabs((double)w.current_A - (double)m.current_A) <= 0.01 + 1e-4);        /* half of 20 mA */
        /* the layout: Position 12|22s, Velocity 34|16s x16, Current 50|14s x0.02 */
        assert_int_equal(bits(f.data, 12, 22, 1), m.counts);
    }
    /* out of range: clamped and counted */
    wt_canmsg_joint m = { 5000000, 1e7f, -500.0f }, w;
    wt_can_frame f;
    assert_int_equal(wt_canmsg_joint_encode(&b, 2, &m, &tx[2], &f), 3);
    int jj;
    assert_int_equal(wt_canmsg_joint_decode(&f, &jj, &w), 0);
    assert_int_equal(w.counts, 2097151);
    assert_true(w.vel_counts_s > 524000.0f && w.current_A < -163.0f);
    /* joint index beyond the robot, a frame of another type, a wrong length */
    wt_canbus b3;
    wt_canbus_for(3, &b3);
    assert_int_equal(wt_canmsg_joint_encode(&b3, 3, &m, &tx[3], &f), -EINVAL);
    wt_canmsg_volt v;
    memset(&v, 0, sizeof v);
    v.n = 3;
    wt_canmsg_volt_encode(&b3, &v, &tx[0], &f);
    assert_int_equal(wt_canmsg_joint_decode(&f, &jj, &w), -EINVAL);
    f.id = WT_CAN_DB_JOINT_STATE_ID(1);
    f.len = 7;
    assert_int_equal(wt_canmsg_joint_decode(&f, &jj, &w), -EINVAL);
}

static void test_sup_heartbeat_fault(void **state)
{
    (void)state;
    wt_canbus b;
    wt_canbus_for(3, &b);
    wt_e2e_tx tx;
    wt_e2e_tx_init(&tx);
    wt_can_frame f;
    /* SupCmd */
    const wt_canmsg_supcmd c = { WT_CANCMD_START, 201, 3, 0.0123f };
    wt_canmsg_supcmd c2;
    assert_int_equal(wt_canmsg_supcmd_encode(&b, &c, &tx, &f), 0);
    check_e2e(&f, WT_CAN_DB_SUP_CMD);
    assert_int_equal(wt_canmsg_supcmd_decode(&f, &c2), 0);
    assert_int_equal(c2.command, WT_CANCMD_START);
    assert_int_equal(c2.seq, 201);
    assert_int_equal(c2.job_id, 3);
    assert_true(fabs((double)c2.speed_m_s - 0.0123) <= 0.00005 + 1e-7); /* half of 0.1 mm/s */
    const wt_canmsg_supcmd bad = { 9, 1, 0, 0.01f };
    assert_int_equal(wt_canmsg_supcmd_encode(&b, &bad, &tx, &f), 1); /* clamped to DISABLE */
    /* a command value beyond the DBC's range, forged into a frame: -ERANGE */
    f.data[1] = (uint8_t)((f.data[1] & 0x0Fu) | 0xF0u);
    assert_int_equal(wt_canmsg_supcmd_decode(&f, &c2), -ERANGE);
    /* Heartbeat */
    const wt_canmsg_heartbeat h = { WT_CANSTATE_FAULT, 17, 2, WT_CANFAULT_PROTOCOL, 1, 0, 1, 37.5f };
    wt_canmsg_heartbeat h2;
    assert_int_equal(wt_canmsg_heartbeat_encode(&b, &h, &tx, &f), 0);
    check_e2e(&f, WT_CAN_DB_HEARTBEAT);
    assert_int_equal(wt_canmsg_heartbeat_decode(&f, &h2), 0);
    assert_int_equal(h2.state, WT_CANSTATE_FAULT);
    assert_int_equal(h2.ack, 17);
    assert_int_equal(h2.fault_code, WT_CANFAULT_PROTOCOL);
    assert_int_equal(h2.arc_on, 1);
    assert_int_equal(h2.saturated, 0);
    assert_int_equal(h2.comm_lost, 1);
    assert_true(fabs((double)h2.progress_pct - 37.5) < 1e-4);
    /* Fault: a 24-bit detail survives; beyond 24 bits it is clamped */
    const wt_canmsg_fault ft = { 2, WT_CANFAULT_ENCODER, 0x21, 0xABCDEF };
    wt_canmsg_fault ft2;
    assert_int_equal(wt_canmsg_fault_encode(&b, &ft, &tx, &f), 0);
    check_e2e(&f, WT_CAN_DB_FAULT);
    assert_int_equal(wt_canmsg_fault_decode(&f, &ft2), 0);
    assert_int_equal(ft2.joint, 2);
    assert_int_equal(ft2.code, WT_CANFAULT_ENCODER);
    assert_int_equal(ft2.error_register, 0x21);
    assert_int_equal(ft2.detail, 0xABCDEF);
    const wt_canmsg_fault big = { 15, 1, 0, 0x1000000 };
    assert_int_equal(wt_canmsg_fault_encode(&b, &big, &tx, &f), 1);
    char buf[8];
    assert_string_equal(wt_canmsg_fault_code_str(WT_CANFAULT_CAN_BUS_OFF, buf), "CAN_BUS_OFF");
    assert_string_equal(wt_canmsg_fault_code_str(0x1234, buf), "0x1234");
    /* decoders refuse frames of another ID */
    assert_int_equal(wt_canmsg_heartbeat_decode(&f, &h2), -EINVAL);
    assert_int_equal(wt_canmsg_supcmd_decode(&f, &c2), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bus),
        cmocka_unit_test(test_volt_round_trip),
        cmocka_unit_test(test_joint_round_trip),
        cmocka_unit_test(test_sup_heartbeat_fault),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
