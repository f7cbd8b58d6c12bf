/* Signal scaling (firmware/wt_cansig.h) against a double-precision
 * reference, and the database generated from can/weldtrack.dbc
 * ($(BUILD)/gen/wt_can_db.[ch]): consistent with cantools' own generated
 * macros, every descriptor valid and loss-free, and wide enough for every
 * preset robot. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "wt_can_db.h"
#include "wt_test.h"

/* Reference: round half away from zero in double, then clamp. */
static int32_t ref_encode(const wt_cansig *s, double phys, int *clamped)
{
    const double q = (phys - s->offset) / s->factor;
    double r = q >= 0 ? floor(q + 0.5) : ceil(q - 0.5);
    *clamped = r > s->raw_max || r < s->raw_min;
    if (r > s->raw_max) r = s->raw_max;
    if (r < s->raw_min) r = s->raw_min;
    return (int32_t)r;
}

static void test_encode_against_double(void **state)
{
    (void)state;
    const wt_cansig sig[] = {
        { 0.005f, 0.0f, -32768, 32767 },       /* a voltage */
        { 16.0f, 0.0f, -32768, 32767 },        /* a velocity */
        { 1.0f, 0.0f, -2097152, 2097151 },     /* a position */
        { 0.02f, -40.0f, 0, 8191 },            /* with an offset */
        { 0.0001f, 0.0f, 0, 65535 },           /* a speed */
    };
    wt_rng g;
    wt_rng_seed(&g, 7001);
    for (size_t k = 0; k < sizeof sig / sizeof sig[0]; ++k) {
        const wt_cansig *s = &sig[k];
        const double lo = s->raw_min * (double)s->factor + s->offset, hi = s->raw_max * (double)s->factor + s->offset;
        const double span = hi - lo;
        int ties = 0;
        for (int i = 0; i < 20000; ++i) {
            const float phys = (float)wt_rng_uniform(&g, lo - 0.2 * span, hi + 0.2 * span);
            int32_t raw = 0;
            const wt_status st = wt_cansig_encode_f32(s, phys, &raw);
            int clamped;
            const int32_t want = ref_encode(s, phys, &clamped);
            const double q = ((double)phys - s->offset) / s->factor;
            /* C evaluates q in float: qf = (phys - offset) / factor, off the
             * exact q by delta (two roundings of relative size 2^-24 at most).
             * Only when q lies within delta of a .5 tie may qf round the
             * other way; everything else (exact ties included, delta = 0)
             * must match the reference exactly. */
            const float qf = (phys - s->offset) / s->factor;
            const double delta = fabs((double)qf - q);
            assert_true(delta <= 2.0 * ldexp(1.0, -24) * (fabs(q) + fabs(s->offset / s->factor)) + 1e-30);
            if (delta > 0 && fabs(fabs(q - trunc(q)) - 0.5) <= delta) {
                ties++;
                assert_true(llabs((long long)raw - want) <= 1);
                continue;
            }
            if (raw != want) fail_msg("sig %zu phys %.9g: raw %d, want %d", k, (double)phys, raw, want);
            assert_int_equal(st, clamped ? WT_E_RANGE : WT_OK);
        }
        /* delta <= 2^-23·|q| <= 0.004 for these ranges (|q| <= 2^15, or exact):
         * at most ~2·0.004 of the draws are ambiguous; the rest were exact. */
        assert_true(ties < 20000 / 100);
    }
}

static void test_encode_edges(void **state)
{
    (void)state;
    const wt_cansig v = { 0.005f, 0.0f, -32768, 32767 };
    int32_t raw = 99;
    /* saturation, never wrap */
    assert_int_equal(wt_cansig_encode_f32(&v, 1000.0f, &raw), WT_E_RANGE);
    assert_int_equal(raw, 32767);
    assert_int_equal(wt_cansig_encode_f32(&v, -1000.0f, &raw), WT_E_RANGE);
    assert_int_equal(raw, -32768);
    assert_int_equal(wt_cansig_encode_f32(&v, 3e38f, &raw), WT_E_RANGE);
    assert_int_equal(raw, 32767);
    /* non-finite: the raw value of physical 0 */
    raw = 99;
    assert_int_equal(wt_cansig_encode_f32(&v, NAN, &raw), WT_E_NONFINITE);
    assert_int_equal(raw, 0);
    assert_int_equal(wt_cansig_encode_f32(&v, -INFINITY, &raw), WT_E_NONFINITE);
    assert_int_equal(raw, 0);
    const wt_cansig off = { 0.5f, 10.0f, 0, 255 }; /* physical 0 is below range: clamps */
    assert_int_equal(wt_cansig_encode_f32(&off, NAN, &raw), WT_E_NONFINITE);
    assert_int_equal(raw, 0);
    /* ties away from zero, and exact above 2^23 where q + 0.5f would not be */
    const wt_cansig one = { 1.0f, 0.0f, -16777216, 16777216 };
    const struct { float p; int32_t r; } c[] = {
        { 2.5f, 3 }, { -2.5f, -3 }, { 2.4999f, 2 }, { -0.5f, -1 }, { 0.49999997f, 0 },
        { 8388609.0f, 8388609 }, { -8388609.0f, -8388609 }, { 16777215.0f, 16777215 }, { 8388607.5f, 8388608 },
    };
    for (size_t i = 0; i < sizeof c / sizeof c[0]; ++i) {
        assert_int_equal(wt_cansig_encode_f32(&one, c[i].p, &raw), WT_OK);
        if (raw != c[i].r) fail_msg("%.9g -> %d, want %d", (double)c[i].p, raw, c[i].r);
    }
    /* just inside the top of the range rounds to the end, not past it */
    assert_int_equal(wt_cansig_encode_f32(&v, 163.837f, &raw), WT_OK);
    assert_int_equal(raw, 32767);
    assert_int_equal(wt_cansig_encode_f32(&v, 163.8376f, &raw), WT_E_RANGE);
    assert_int_equal(raw, 32767);
}

static void test_decode_and_bad_descriptors(void **state)
{
    (void)state;
    const wt_cansig s = { 0.02f, -40.0f, 0, 8191 };
    float p = 0;
    assert_int_equal(wt_cansig_decode_f32(&s, 1000, &p), WT_OK);
    assert_true(fabs(p - (1000 * 0.02 - 40.0)) < 1e-5); /* 20 - 40 = -20; float rounding ~1e-6 */
    assert_int_equal(wt_cansig_decode_f32(&s, 9000, &p), WT_E_RANGE);
    assert_true(fabs(p - (9000 * 0.02 - 40.0)) < 1e-4);
    assert_int_equal(wt_cansig_decode_f32(&s, -1, &p), WT_E_RANGE);
    const wt_cansig bad[] = {
        { 0.0f, 0.0f, 0, 1 }, { -1.0f, 0.0f, 0, 1 }, { NAN, 0.0f, 0, 1 }, { INFINITY, 0.0f, 0, 1 },
        { 1.0f, NAN, 0, 1 }, { 1.0f, 0.0f, 2, 1 }, { 1.0f, 0.0f, 0, 16777217 }, { 1.0f, 0.0f, -16777217, 0 },
    };
    int32_t raw = 5;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        assert_int_equal(wt_cansig_check(&bad[i]), WT_E_ARG);
        assert_int_equal(wt_cansig_encode_f32(&bad[i], 1.0f, &raw), WT_E_ARG);
        assert_int_equal(wt_cansig_decode_f32(&bad[i], 0, &p), WT_E_ARG);
    }
    assert_int_equal(raw, 5);
    assert_int_equal(wt_cansig_encode_f32(&s, 1.0f, NULL), WT_E_ARG);
    assert_int_equal(wt_cansig_decode_f32(&s, 0, NULL), WT_E_ARG);
    assert_int_equal(wt_cansig_check(NULL), WT_E_ARG);
}

/* Our generator and cantools' generator read the same DBC: they must agree. */
static void test_db_matches_cantools(void **state)
{
    (void)state;
    const struct { int idx; unsigned id, len, cycle; } m[] = {
        { WT_CAN_DB_SUP_CMD, WT_CAN_SUP_CMD_FRAME_ID, WT_CAN_SUP_CMD_LENGTH, WT_CAN_SUP_CMD_CYCLE_TIME_MS },
        { WT_CAN_DB_FAULT, WT_CAN_FAULT_FRAME_ID, WT_CAN_FAULT_LENGTH, 0 },
        { WT_CAN_DB_VOLTAGE_CMD3, WT_CAN_VOLTAGE_CMD3_FRAME_ID, WT_CAN_VOLTAGE_CMD3_LENGTH, WT_CAN_VOLTAGE_CMD3_CYCLE_TIME_MS },
        { WT_CAN_DB_VOLTAGE_CMD6, WT_CAN_VOLTAGE_CMD6_FRAME_ID, WT_CAN_VOLTAGE_CMD6_LENGTH, WT_CAN_VOLTAGE_CMD6_CYCLE_TIME_MS },
        { WT_CAN_DB_JOINT_STATE0, WT_CAN_JOINT_STATE0_FRAME_ID, WT_CAN_JOINT_STATE0_LENGTH, WT_CAN_JOINT_STATE0_CYCLE_TIME_MS },
        { WT_CAN_DB_JOINT_STATE5, WT_CAN_JOINT_STATE5_FRAME_ID, WT_CAN_JOINT_STATE5_LENGTH, WT_CAN_JOINT_STATE5_CYCLE_TIME_MS },
        { WT_CAN_DB_HEARTBEAT, WT_CAN_HEARTBEAT_FRAME_ID, WT_CAN_HEARTBEAT_LENGTH, WT_CAN_HEARTBEAT_CYCLE_TIME_MS },
    };
    for (size_t i = 0; i < sizeof m / sizeof m[0]; ++i) {
        const wt_can_db_msg *d = &wt_can_db_msgs[m[i].idx];
        assert_int_equal(d->id, m[i].id);
        assert_int_equal(d->length, m[i].len);
        assert_int_equal(d->cycle_ms, m[i].cycle);
    }
    assert_int_equal(WT_CAN_VOLTAGE_CMD6_IS_EXTENDED, 0);
    for (int i = 0; i < WT_CAN_DB_N_MSGS; ++i) {
        const wt_can_db_msg *d = &wt_can_db_msgs[i], *f = NULL;
        assert_int_equal(wt_e2e_cfg_check(&d->e2e), WT_OK);
        assert_true(d->e2e.data_id != 0); /* its own WtE2EDataId (distinct: tests/unit/test_e2e_db.c) */
        assert_int_equal(d->e2e.length, d->length);
        assert_int_equal(d->fd, d->length > 8);
        assert_true(d->cycle_ms > 0 || d->min_gap_ms > 0); /* every frame's rate is bounded */
        assert_int_equal(wt_can_db_find(d->id, &f), WT_OK);
        assert_ptr_equal(f, d);
        for (int k = 0; k < i; ++k) assert_int_not_equal(wt_can_db_msgs[k].id, d->id);
    }
    const wt_can_db_msg *f = NULL;
    assert_int_equal(wt_can_db_find(0x7FF, &f), WT_E_ARG);
    assert_int_equal(wt_can_db_find(0x101, NULL), WT_E_ARG);
    for (int j = 0; j < WT_CAN_DB_N_JOINT_STATES; ++j)
        assert_int_equal(wt_can_db_msgs[WT_CAN_DB_JOINT_STATE0 + j].id, WT_CAN_DB_JOINT_STATE_ID(j));
    assert_int_equal(WT_CAN_DB_N_JOINT_STATES, WT_MAX_JOINTS);
}

/* decode then encode gives the raw value back, for every raw value (16-bit
 * and narrower) or a dense sample (wider). */
static void test_db_descriptors_lossless(void **state)
{
    (void)state;
    const wt_cansig *all[] = {
        &wt_cansig_sup_cmd_command, &wt_cansig_sup_cmd_command_seq, &wt_cansig_sup_cmd_job_id,
        &wt_cansig_sup_cmd_travel_speed, &wt_cansig_fault_joint, &wt_cansig_fault_code,
        &wt_cansig_fault_error_register, &wt_cansig_fault_detail, &wt_cansig_voltage_cmd3_u0,
        &wt_cansig_voltage_cmd6_u5, &wt_cansig_joint_state0_position, &wt_cansig_joint_state0_velocity,
        &wt_cansig_joint_state0_current, &wt_cansig_joint_state5_current, &wt_cansig_heartbeat_progress,
        &wt_cansig_heartbeat_state,
    };
    for (size_t k = 0; k < sizeof all / sizeof all[0]; ++k) {
        const wt_cansig *s = all[k];
        assert_int_equal(wt_cansig_check(s), WT_OK);
        const int64_t span = (int64_t)s->raw_max - s->raw_min;
        const int64_t step = span > 70000 ? span / 70000 + 1 : 1;
        for (int64_t r = s->raw_min; r <= s->raw_max; r += step) {
            float p;
            int32_t back;
            assert_int_equal(wt_cansig_decode_f32(s, (int32_t)r, &p), WT_OK);
            assert_int_equal(wt_cansig_encode_f32(s, p, &back), WT_OK);
            if (back != r) fail_msg("descriptor %zu: raw %lld -> %.9g -> %d", k, (long long)r, (double)p, back);
        }
    }
    /* ranges from the DBC [min|max], not just the bit width */
    assert_int_equal(wt_cansig_heartbeat_progress.raw_max, 200); /* [0|100] % at 0.5 */
    assert_int_equal(wt_cansig_sup_cmd_command.raw_max, 6);
    assert_int_equal(wt_cansig_joint_state0_current.raw_min, -8192);
}

/* The joint-state and voltage signals cover every preset robot. */
static void test_db_covers_presets(void **state)
{
    (void)state;
    float pos_max, vel_max, cur_max, u_max;
    assert_int_equal(wt_cansig_decode_f32(&wt_cansig_joint_state0_position, wt_cansig_joint_state0_position.raw_max, &pos_max), WT_OK);
    assert_int_equal(wt_cansig_decode_f32(&wt_cansig_joint_state0_velocity, wt_cansig_joint_state0_velocity.raw_max, &vel_max), WT_OK);
    assert_int_equal(wt_cansig_decode_f32(&wt_cansig_joint_state0_current, wt_cansig_joint_state0_current.raw_max, &cur_max), WT_OK);
    assert_int_equal(wt_cansig_decode_f32(&wt_cansig_voltage_cmd3_u0, wt_cansig_voltage_cmd3_u0.raw_max, &u_max), WT_OK);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        assert_true(d.robot.n <= WT_CAN_DB_N_JOINT_STATES);
        for (int i = 0; i < d.robot.n; ++i) {
            const wt_joint *j = &d.robot.j[i];
            const wt_motor *m = &j->motor;
            if (m->gear == 0.0f) continue;
            /* counts = q · gear / 2π · cpr (gear: rad/rad or rad/m) */
            const double cpq = fabs((double)m->gear) / (2 * M_PI) * m->encoder_cpr;
            const double counts = fmax(fabs(j->q_min), fabs(j->q_max)) * cpq;
            const double cps = j->qd_max * cpq;
            const double stall_A = m->supply_V / m->R_ohm;
            if (counts > pos_max) fail_msg("%s j%d: %.0f counts > %g", d.name, i, counts, (double)pos_max);
            /* a 2x overspeed (a runaway the controller must see) still fits */
            if (2 * cps > vel_max) fail_msg("%s j%d: 2 x %.0f counts/s > %g", d.name, i, cps, (double)vel_max);
            if (stall_A > cur_max) fail_msg("%s j%d: stall %.1f A > %g", d.name, i, stall_A, (double)cur_max);
            if (m->supply_V > u_max) fail_msg("%s j%d: supply %.1f V > %g", d.name, i, (double)m->supply_V, (double)u_max);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_encode_against_double),
        cmocka_unit_test(test_encode_edges),
        cmocka_unit_test(test_decode_and_bad_descriptors),
        cmocka_unit_test(test_db_matches_cantools),
        cmocka_unit_test(test_db_descriptors_lossless),
        cmocka_unit_test(test_db_covers_presets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
