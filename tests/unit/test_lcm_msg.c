/* The LCM codec (proto/lcm/wt_lcm_msg): round trips of random messages of every
 * kind, the wire layout checked byte by byte against the .lcm definitions
 * (sizes counted by hand here, big-endian header fields read independently),
 * validity rules on both sides, and hostile input (every truncation, string
 * lengths forged, random corruption) rejected without a crash or a leak
 * (the ASan run checks the latter). The decoded values are checked against an
 * independent decoder (Python lcm-gen types) in tests/lcm/. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <string.h>

#include "lcm/wt_lcm_msg.h"
#include "wt_lcm_fill.h"
#include "wt_test.h"

static int64_t be64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
    return (int64_t)v;
}

/* Encoded sizes counted from the .lcm files: 8 fingerprint bytes, then
 * int64 8, int32 4, int8/boolean 1, double 8, string 4 + len + 1. */
static size_t expected_size(wt_lcm_kind k, const void *msg)
{
    switch (k) {
    case WT_LCM_JOINT_STATE: return 8 + 3 * 8 + 1 + 6 * 4 + 3 * 6 * 8 + 1 + 3 * 8 + 8;
    case WT_LCM_MOTOR_CMD: return 8 + 2 * 8 + 1 + 6 * 8 + 6 + 6 + 1;
    case WT_LCM_CTRL_CMD: {
        const wt_lcm_ctrl_cmd *m = msg;
        return 8 + 2 * 8 + 1 + 4 + (size_t)m->job_size;
    }
    case WT_LCM_CTRL_STATUS: {
        /* utime seq | state phase | reason | reason_joint | reason_value | text |
         * last_cmd_seq | 3 cycle doubles | deadline_misses cycles | ik | err_pos[3] |
         * has_orientation | err_rot[3] | 2 speeds | n_joints | saturated[6] brake[6] |
         * arc_on | s length force force_set | 6 counters */
        const wt_lcm_ctrl_status *m = msg;
        return 8 + 2 * 8 + 2 * 1 + 4 + 1 + 8 + (4 + strlen(m->reason_text) + 1) + 8 + 3 * 8 + 2 * 8 + 4 +
               3 * 8 + 1 + 3 * 8 + 2 * 8 + 1 + 6 + 6 + 1 + 4 * 8 + 6 * 8;
    }
    /* utime seq cycle js_seq | state phase arc | s | 10 vectors | 2 speeds | ik |
     * exec force force_set | n_joints | q_est qd_est voltage [6] | saturated[6] */
    case WT_LCM_SETPOINT: return 8 + 4 * 8 + 3 * 1 + 8 + 10 * 3 * 8 + 2 * 8 + 4 + 3 * 8 + 1 + 3 * 6 * 8 + 6;
    case WT_LCM_HEARTBEAT: {
        const wt_lcm_heartbeat *m = msg;
        return 8 + 2 * 8 + (4 + strlen(m->sender) + 1) + 2 * 4;
    }
    default: return 0;
    }
}

/* 500 random messages per kind: encode -> decode is the identity (bit for
 * bit, memcmp), the size and the header bytes are as LCM specifies. */
static void test_round_trip(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 6001);
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
        for (int it = 0; it < 500; ++it) {
            wt_lcm_any a, b;
            wt_lcm_fill_random(&g, (wt_lcm_kind)k, &a);
            unsigned char buf[WT_LCM_MSG_MAX];
            const int n = wt_lcm_encode((wt_lcm_kind)k, &a, buf, sizeof buf);
            assert_true(n > 0);
            assert_int_equal((size_t)n, expected_size((wt_lcm_kind)k, &a));
            assert_true(be64(buf) == wt_lcm_fingerprint((wt_lcm_kind)k));
            assert_true(be64(buf + 8) == wt_lcm_msg_utime((wt_lcm_kind)k, &a));
            assert_true(be64(buf + 16) == wt_lcm_msg_seq((wt_lcm_kind)k, &a));
            memset(&b, 0x5a, sizeof b);
            assert_int_equal(wt_lcm_decode((wt_lcm_kind)k, buf, (size_t)n, &b), 0);
            if (memcmp(&a, &b, wt_lcm_msg_size((wt_lcm_kind)k)) != 0)
                fail_msg("%s: round trip differs (iteration %d)", wt_lcm_kind_name((wt_lcm_kind)k), it);
        }
    }
}

/* Fingerprints are distinct (spy and the decoders tell the types apart by
 * them), channels and names are one-to-one. */
static void test_tables(void **state)
{
    (void)state;
    for (int a = 0; a < WT_LCM_KIND_COUNT; ++a) {
        assert_int_equal(wt_lcm_kind_of_channel(wt_lcm_channel((wt_lcm_kind)a)), a);
        assert_true(strncmp(wt_lcm_channel((wt_lcm_kind)a), "WELDTRACK_", 10) == 0);
        assert_true(wt_lcm_msg_size((wt_lcm_kind)a) > 0);
        for (int b = a + 1; b < WT_LCM_KIND_COUNT; ++b) {
            assert_true(wt_lcm_fingerprint((wt_lcm_kind)a) != wt_lcm_fingerprint((wt_lcm_kind)b));
            assert_string_not_equal(wt_lcm_channel((wt_lcm_kind)a), wt_lcm_channel((wt_lcm_kind)b));
        }
    }
    assert_int_equal(wt_lcm_kind_of_channel("WELDTRACK_NOPE"), -1);
    assert_int_equal(wt_lcm_kind_of_channel(NULL), -1);
    assert_null(wt_lcm_channel(WT_LCM_KIND_COUNT));
    assert_int_equal(wt_lcm_msg_size((wt_lcm_kind)-1), 0);
    /* the named channels of the brief */
    assert_string_equal(wt_lcm_channel(WT_LCM_JOINT_STATE), "WELDTRACK_JOINT_STATE");
    assert_string_equal(wt_lcm_channel(WT_LCM_MOTOR_CMD), "WELDTRACK_MOTOR_CMD");
    assert_string_equal(wt_lcm_channel(WT_LCM_CTRL_CMD), "WELDTRACK_CTRL_CMD");
    assert_string_equal(wt_lcm_channel(WT_LCM_CTRL_STATUS), "WELDTRACK_CTRL_STATUS");
    assert_string_equal(wt_lcm_channel(WT_LCM_SETPOINT), "WELDTRACK_SETPOINT");
    assert_string_equal(wt_lcm_channel(WT_LCM_HEARTBEAT), "WELDTRACK_HEARTBEAT");
}

/* Unused joint entries go out as 0 whatever the struct holds. */
static void test_unused_entries_zero(void **state)
{
    (void)state;
    wt_lcm_motor_cmd m;
    memset(&m, 0, sizeof m);
    m.seq = 1;
    m.n_joints = 2;
    for (int i = 0; i < 6; ++i) {
        m.voltage_V[i] = 10.0 + i;
        m.saturated[i] = true;
        m.brake[i] = true;
    }
    unsigned char buf[WT_LCM_MSG_MAX];
    const int n = wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf);
    assert_true(n > 0);
    wt_lcm_motor_cmd d;
    assert_int_equal(wt_lcm_decode(WT_LCM_MOTOR_CMD, buf, (size_t)n, &d), 0);
    assert_int_equal(d.n_joints, 2);
    assert_true(d.voltage_V[0] == 10.0 && d.voltage_V[1] == 11.0);
    for (int i = 2; i < 6; ++i) {
        assert_true(d.voltage_V[i] == 0.0);
        assert_false(d.saturated[i]);
        assert_false(d.brake[i]);
    }
    assert_true(d.brake[0] && d.brake[1]);
    /* on the wire: the doubles of joints 2..5 are all-zero bytes
     * (offset: fingerprint 8, utime 8, seq 8, n_joints 1) */
    for (int b = 8 + 16 + 1 + 2 * 8; b < 8 + 16 + 1 + 6 * 8; ++b) assert_int_equal(buf[b], 0);
}

/* Non-finite values and bad counts never leave: encode refuses. */
static void test_encode_rejects_invalid(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 6002);
    unsigned char buf[WT_LCM_MSG_MAX];
    wt_lcm_motor_cmd m;
    wt_lcm_fill_random(&g, WT_LCM_MOTOR_CMD, &m);
    m.n_joints = 3;
    m.voltage_V[2] = NAN;
    assert_int_equal(wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf), -EINVAL);
    m.voltage_V[2] = INFINITY;
    assert_int_equal(wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf), -EINVAL);
    m.voltage_V[2] = 1.0;
    m.voltage_V[4] = NAN; /* unused entry: not sent, allowed */
    assert_true(wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf) > 0);
    m.n_joints = 7;
    assert_int_equal(wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf), -EINVAL);
    m.n_joints = -1;
    assert_int_equal(wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf), -EINVAL);

    wt_lcm_joint_state js;
    wt_lcm_fill_random(&g, WT_LCM_JOINT_STATE, &js);
    js.tool_force_N[1] = -INFINITY;
    assert_int_equal(wt_lcm_encode(WT_LCM_JOINT_STATE, &js, buf, sizeof buf), -EINVAL);

    wt_lcm_ctrl_cmd c;
    wt_lcm_fill_random(&g, WT_LCM_CTRL_CMD, &c);
    c.job_size = WT_LCM_JOB_MAX + 1; /* longer than a job message may be */
    assert_int_equal(wt_lcm_encode(WT_LCM_CTRL_CMD, &c, buf, sizeof buf), -EINVAL);
    c.job_size = -1;
    assert_int_equal(wt_lcm_encode(WT_LCM_CTRL_CMD, &c, buf, sizeof buf), -EINVAL);
    wt_lcm_fill_random(&g, WT_LCM_CTRL_CMD, &c);
    c.cmd = 300; /* does not fit int8 */
    assert_int_equal(wt_lcm_encode(WT_LCM_CTRL_CMD, &c, buf, sizeof buf), -EINVAL);
    /* the longest job fits and round-trips */
    c.cmd = WT_LCM_CMD_START;
    c.job_size = WT_LCM_JOB_MAX;
    memset(c.job, 0xA5, sizeof c.job);
    const int nb = wt_lcm_encode(WT_LCM_CTRL_CMD, &c, buf, sizeof buf);
    assert_int_equal(nb, 8 + 2 * 8 + 1 + 4 + WT_LCM_JOB_MAX);
    wt_lcm_ctrl_cmd c2;
    assert_int_equal(wt_lcm_decode(WT_LCM_CTRL_CMD, buf, (size_t)nb, &c2), 0);
    assert_int_equal(c2.job_size, WT_LCM_JOB_MAX);
    assert_memory_equal(c2.job, c.job, WT_LCM_JOB_MAX);

    wt_lcm_setpoint sp;
    wt_lcm_fill_random(&g, WT_LCM_SETPOINT, &sp);
    sp.err_rot_rad[2] = NAN;
    assert_int_equal(wt_lcm_encode(WT_LCM_SETPOINT, &sp, buf, sizeof buf), -EINVAL);
    wt_lcm_fill_random(&g, WT_LCM_SETPOINT, &sp);
    sp.q_est[sp.n_joints - 1] = INFINITY;
    assert_int_equal(wt_lcm_encode(WT_LCM_SETPOINT, &sp, buf, sizeof buf), -EINVAL);
    wt_lcm_fill_random(&g, WT_LCM_SETPOINT, &sp);
    sp.exec_us = NAN;
    assert_int_equal(wt_lcm_encode(WT_LCM_SETPOINT, &sp, buf, sizeof buf), -EINVAL);
    wt_lcm_fill_random(&g, WT_LCM_SETPOINT, &sp);
    sp.phase = 128; /* does not fit int8 */
    assert_int_equal(wt_lcm_encode(WT_LCM_SETPOINT, &sp, buf, sizeof buf), -EINVAL);

    wt_lcm_ctrl_status cs;
    wt_lcm_fill_random(&g, WT_LCM_CTRL_STATUS, &cs);
    cs.reason_value = NAN;
    assert_int_equal(wt_lcm_encode(WT_LCM_CTRL_STATUS, &cs, buf, sizeof buf), -EINVAL);
    wt_lcm_fill_random(&g, WT_LCM_CTRL_STATUS, &cs);
    cs.reason_joint = -200;
    assert_int_equal(wt_lcm_encode(WT_LCM_CTRL_STATUS, &cs, buf, sizeof buf), -EINVAL);
    wt_lcm_fill_random(&g, WT_LCM_CTRL_STATUS, &cs);
    memset(cs.reason_text, 'r', sizeof cs.reason_text); /* not terminated */
    assert_int_equal(wt_lcm_encode(WT_LCM_CTRL_STATUS, &cs, buf, sizeof buf), -EINVAL);

    wt_lcm_joint_state js2;
    wt_lcm_fill_random(&g, WT_LCM_JOINT_STATE, &js2);
    js2.normal_force_N = NAN;
    assert_int_equal(wt_lcm_encode(WT_LCM_JOINT_STATE, &js2, buf, sizeof buf), -EINVAL);

    /* buffer too small, bad kind, NULLs */
    wt_lcm_fill_random(&g, WT_LCM_SETPOINT, &sp);
    assert_int_equal(wt_lcm_encode(WT_LCM_SETPOINT, &sp, buf, 100), -ENOSPC);
    assert_int_equal(wt_lcm_encode(WT_LCM_KIND_COUNT, &sp, buf, sizeof buf), -EINVAL);
    assert_int_equal(wt_lcm_encode(WT_LCM_SETPOINT, NULL, buf, sizeof buf), -EINVAL);
    assert_int_equal(wt_lcm_encode(WT_LCM_SETPOINT, &sp, NULL, sizeof buf), -EINVAL);
}

/* Byte offset of a double in an encoded motor_cmd: voltage_V[i]. */
#define MC_VOLT_OFF(i) (8 + 16 + 1 + 8 * (i))

/* A peer that sends garbage is rejected whole, never half-applied. */
static void test_decode_rejects(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 6003);
    unsigned char buf[WT_LCM_MSG_MAX];
    wt_lcm_any a, out, keep;

    /* NaN on the wire (a double's bytes forged to 0x7ff8…) */
    wt_lcm_fill_random(&g, WT_LCM_MOTOR_CMD, &a);
    a.motor_cmd.n_joints = 6;
    int n = wt_lcm_encode(WT_LCM_MOTOR_CMD, &a, buf, sizeof buf);
    assert_true(n > 0);
    buf[MC_VOLT_OFF(3)] = 0x7f;
    buf[MC_VOLT_OFF(3) + 1] = 0xf8;
    memset(&out, 0x33, sizeof out);
    keep = out;
    assert_int_equal(wt_lcm_decode(WT_LCM_MOTOR_CMD, buf, (size_t)n, &out), -EINVAL);
    assert_memory_equal(&out, &keep, sizeof out); /* untouched */

    /* n_joints = 7 on the wire */
    n = wt_lcm_encode(WT_LCM_MOTOR_CMD, &a, buf, sizeof buf);
    buf[8 + 16] = 7;
    assert_int_equal(wt_lcm_decode(WT_LCM_MOTOR_CMD, buf, (size_t)n, &out), -EINVAL);

    /* another type's bytes (fingerprint mismatch) */
    wt_lcm_fill_random(&g, WT_LCM_JOINT_STATE, &a);
    n = wt_lcm_encode(WT_LCM_JOINT_STATE, &a, buf, sizeof buf);
    assert_int_equal(wt_lcm_decode(WT_LCM_MOTOR_CMD, buf, (size_t)n, &out), -EBADMSG);

    /* every truncation and one trailing byte, for every kind */
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
        wt_lcm_fill_random(&g, (wt_lcm_kind)k, &a);
        n = wt_lcm_encode((wt_lcm_kind)k, &a, buf, sizeof buf);
        assert_true(n > 0);
        for (int len = 0; len < n; ++len)
            if (wt_lcm_decode((wt_lcm_kind)k, buf, (size_t)len, &out) == 0)
                fail_msg("%s: decoded from %d of %d bytes", wt_lcm_kind_name((wt_lcm_kind)k), len, n);
        buf[n] = 0;
        assert_int_equal(wt_lcm_decode((wt_lcm_kind)k, buf, (size_t)n + 1, &out), -EBADMSG);
    }

    /* forged job sizes in a ctrl_cmd: job_size at offset 25 (fingerprint, utime, seq, cmd) */
    {
        wt_lcm_ctrl_cmd cc;
        memset(&cc, 0, sizeof cc);
        cc.seq = 1;
        cc.cmd = WT_LCM_CMD_START;
        cc.job_size = 3;
        memcpy(cc.job, "abc", 3);
        n = wt_lcm_encode(WT_LCM_CTRL_CMD, &cc, buf, sizeof buf);
        assert_int_equal(n, 8 + 16 + 1 + 4 + 3);
        const int32_t bad_size[] = {-1, -2147483647 - 1, 2147483647, 4, WT_LCM_JOB_MAX + 1};
        for (size_t f = 0; f < sizeof bad_size / sizeof bad_size[0]; ++f) {
            unsigned char b2[64];
            memcpy(b2, buf, (size_t)n);
            const uint32_t v = (uint32_t)bad_size[f];
            b2[25] = (unsigned char)(v >> 24);
            b2[26] = (unsigned char)(v >> 16);
            b2[27] = (unsigned char)(v >> 8);
            b2[28] = (unsigned char)v;
            assert_int_not_equal(wt_lcm_decode(WT_LCM_CTRL_CMD, b2, (size_t)n, &out), 0);
        }
    }

    /* forged string lengths in a heartbeat: sender's length at offset 24 */
    wt_lcm_heartbeat hb;
    memset(&hb, 0, sizeof hb);
    hb.seq = 1;
    strcpy(hb.sender, "abc");
    n = wt_lcm_encode(WT_LCM_HEARTBEAT, &hb, buf, sizeof buf);
    assert_int_equal(n, 8 + 16 + 4 + 4 + 8);
    const int32_t forged[] = {0, -1, -2147483647 - 1, 2147483647, 5, 3};
    for (size_t f = 0; f < sizeof forged / sizeof forged[0]; ++f) {
        unsigned char b2[WT_LCM_MSG_MAX];
        memcpy(b2, buf, (size_t)n);
        const uint32_t v = (uint32_t)forged[f];
        b2[24] = (unsigned char)(v >> 24);
        b2[25] = (unsigned char)(v >> 16);
        b2[26] = (unsigned char)(v >> 8);
        b2[27] = (unsigned char)v;
        assert_int_not_equal(wt_lcm_decode(WT_LCM_HEARTBEAT, b2, (size_t)n, &out), 0);
    }
    /* missing NUL, NUL inside */
    unsigned char b3[WT_LCM_MSG_MAX];
    memcpy(b3, buf, (size_t)n);
    b3[28 + 3] = 'd';
    assert_int_equal(wt_lcm_decode(WT_LCM_HEARTBEAT, b3, (size_t)n, &out), -EBADMSG);
    memcpy(b3, buf, (size_t)n);
    b3[28 + 1] = 0;
    assert_int_equal(wt_lcm_decode(WT_LCM_HEARTBEAT, b3, (size_t)n, &out), -EBADMSG);
    /* a text longer than the plain struct's buffer */
    {
        unsigned char big[WT_LCM_MSG_MAX];
        const int len = WT_LCM_SENDER_MAX + 1; /* 64 chars + NUL */
        memcpy(big, buf, 24);
        big[24] = 0; big[25] = 0; big[26] = 0; big[27] = (unsigned char)len;
        memset(big + 28, 'a', (size_t)len - 1);
        big[28 + len - 1] = 0;
        memset(big + 28 + len, 0, 8);
        assert_int_equal(wt_lcm_decode(WT_LCM_HEARTBEAT, big, (size_t)(28 + len + 8), &out), -EMSGSIZE);
    }
    assert_int_equal(wt_lcm_decode(WT_LCM_HEARTBEAT, NULL, 10, &out), -EINVAL);
    assert_int_equal(wt_lcm_decode(WT_LCM_KIND_COUNT, buf, (size_t)n, &out), -EINVAL);
}

/* 20000 random corruptions (1–8 bytes flipped, random length) per kind:
 * decode returns 0 or an error, never crashes (ASan), never leaks, and a 0
 * result is a valid message. */
static void test_decode_fuzz(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 6004);
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k) {
        for (int it = 0; it < 20000; ++it) {
            wt_lcm_any a, out;
            wt_lcm_fill_random(&g, (wt_lcm_kind)k, &a);
            unsigned char buf[WT_LCM_MSG_MAX];
            int n = wt_lcm_encode((wt_lcm_kind)k, &a, buf, sizeof buf);
            const int flips = 1 + (int)(wt_rng_u64(&g) % 8);
            for (int f = 0; f < flips; ++f) buf[wt_rng_u64(&g) % (uint64_t)n] ^= (unsigned char)(1 + wt_rng_u64(&g) % 255);
            if (wt_rng_u64(&g) % 4 == 0) n = (int)(wt_rng_u64(&g) % (uint64_t)(n + 1));
            const int r = wt_lcm_decode((wt_lcm_kind)k, buf, (size_t)n, &out);
            if (r == 0) assert_int_equal(wt_lcm_validate((wt_lcm_kind)k, &out), 0);
            else assert_true(r == -EBADMSG || r == -EINVAL || r == -EMSGSIZE);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_tables),
        cmocka_unit_test(test_unused_entries_zero),
        cmocka_unit_test(test_encode_rejects_invalid),
        cmocka_unit_test(test_decode_rejects),
        cmocka_unit_test(test_decode_fuzz),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
