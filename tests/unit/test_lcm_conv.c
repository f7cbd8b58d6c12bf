/* Controller records <-> LCM messages (proto/lcm/wt_lcm_conv): the state,
 * phase and reason codes travel unchanged; the reason text is the one
 * `weldtrack run` prints; a cycle's telemetry survives setpoint_t and back
 * (what the supervisor records over LCM); the orientation error is the
 * rotation vector of R_desᵀ·R_act, checked against rotations built with a
 * known axis and angle (an independent construction, not the log map);
 * brakes and saturation bits. Seeds are stated per test. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "lcm/wt_lcm_conv.h"
#include "wt_test.h"

/* Rotation matrix (row-major) of angle th about the unit axis a: Rodrigues
 * written out by hand. */
static void axis_angle(const double a[3], double th, double R[9])
{
    const double c = cos(th), s = sin(th), v = 1 - c;
    const double x = a[0], y = a[1], z = a[2];
    const double M[9] = { c + x * x * v,     x * y * v - z * s, x * z * v + y * s,
                          y * x * v + z * s, c + y * y * v,     y * z * v - x * s,
                          z * x * v - y * s, z * y * v + x * s, c + z * z * v };
    memcpy(R, M, sizeof M);
}

static void matmul(const double A[9], const double B[9], double C[9])
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += A[3 * i + k] * B[3 * k + j];
            C[3 * i + j] = s;
        }
}

static void rnd_axis(wt_rng *g, double a[3])
{
    double n;
    do {
        for (int k = 0; k < 3; ++k) a[k] = wt_rng_uniform(g, -1, 1);
        n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    } while (n < 0.1);
    for (int k = 0; k < 3; ++k) a[k] /= n;
}

static void rnd_telemetry(wt_rng *g, wt_ctl_telemetry *tm, int n)
{
    memset(tm, 0, sizeof *tm);
    tm->cycle = (uint32_t)(wt_rng_u64(g) % 100000000u);
    tm->t_s = (float)tm->cycle * 1e-3f;
    tm->state = (wt_ctl_state_id)(wt_rng_u64(g) % WT_CTL_STATE_COUNT);
    tm->phase = (wt_ctl_phase)(wt_rng_u64(g) % WT_PH_COUNT);
    tm->arc_on = (uint8_t)(wt_rng_u64(g) & 1);
    tm->s_m = (float)wt_rng_uniform(g, 0, 2);
    double a[3], R[9];
    rnd_axis(g, a);
    axis_angle(a, wt_rng_uniform(g, 0.1, 3.0), R);
    for (int i = 0; i < 9; ++i) tm->R_des[i] = (float)R[i];
    for (int k = 0; k < 3; ++k) {
        tm->p_des_m[k] = (float)wt_rng_uniform(g, -1, 1);
        tm->p_m[k] = (float)wt_rng_uniform(g, -1, 1);
        tm->v_des_m_s[k] = (float)wt_rng_uniform(g, -0.1, 0.1);
        tm->v_m_s[k] = (float)wt_rng_uniform(g, -0.1, 0.1);
    }
    tm->speed_m_s = (float)wt_rng_uniform(g, 0, 0.1);
    tm->speed_set_m_s = (float)wt_rng_uniform(g, 0, 0.1);
    for (int j = 0; j < n; ++j) {
        tm->q[j] = (float)wt_rng_uniform(g, -3, 3);
        tm->qd[j] = (float)wt_rng_uniform(g, -1, 1);
        tm->u_V[j] = (float)wt_rng_uniform(g, -48, 48);
        if (wt_rng_u64(g) & 1) tm->sat_now = (uint8_t)(tm->sat_now | (1u << j));
    }
    tm->ik_iter = (int)(wt_rng_u64(g) % 20);
    tm->exec_us = (float)wt_rng_uniform(g, 0, 500);
    tm->force_N = (float)wt_rng_uniform(g, 0, 100);
    tm->force_set_N = (float)wt_rng_uniform(g, 0, 100);
}

/* Every state, phase and reason goes out as the controller's own code, and
 * the text is exactly what `weldtrack run` prints in process. */
static void test_status_codes(void **state)
{
    (void)state;
    wt_ctl_status st;
    memset(&st, 0, sizeof st);
    st.n = 3;
    for (int s = 0; s < WT_CTL_STATE_COUNT; ++s)
        for (int p = 0; p < WT_PH_COUNT; ++p)
            for (int r = 0; r < WT_R_COUNT; ++r) {
                st.state = (wt_ctl_state_id)s;
                st.phase = (wt_ctl_phase)p;
                st.reason = (wt_ctl_reason)r;
                st.reason_joint = (int8_t)(r % 3 == 0 ? 1 : -1);
                st.reason_value = 0.125f;
                wt_lcm_ctrl_status m;
                wt_lcm_from_status(&st, 0, 42, &m);
                assert_int_equal(m.state, s);
                assert_int_equal(m.phase, p);
                assert_int_equal(m.reason, r);
                assert_int_equal(m.reason_joint, st.reason_joint);
                assert_true(m.reason_value == 0.125);
                assert_int_equal(m.utime, 42);
                unsigned char buf[WT_LCM_MSG_MAX];
                assert_true(wt_lcm_encode(WT_LCM_CTRL_STATUS, &m, buf, sizeof buf) > 0);
                char want[256] = "";
                if (r != WT_R_NONE) {
                    if (st.reason_joint >= 0)
                        snprintf(want, sizeof want, "%s (joint 2, 0.125)", wt_ctl_reason_str((wt_ctl_reason)r));
                    else if (r == WT_R_TRACKING_ERROR || r == WT_R_UNREACHABLE)
                        snprintf(want, sizeof want, "%s (0.125)", wt_ctl_reason_str((wt_ctl_reason)r));
                    else
                        snprintf(want, sizeof want, "%s", wt_ctl_reason_str((wt_ctl_reason)r));
                }
                assert_string_equal(m.reason_text, want);
            }
}

/* Counters, timing, bits; the orientation error only for 6-axis arms. */
static void test_status_fields(void **state)
{
    (void)state;
    wt_ctl_status st;
    memset(&st, 0, sizeof st);
    st.n = 4;
    st.cycles = 123456;
    st.overruns = 7;
    st.exec_last_us = 3.5f;
    st.exec_max_us = 250.25f;
    st.exec_p99_us = 12.75f;
    st.ik_iter_last = 3;
    st.err_pos_vec_m[0] = 1e-4f;
    st.err_rot_vec_rad[2] = 2e-3f;
    st.speed_m_s = 0.0099f;
    st.speed_set_m_s = 0.01f;
    st.sat_mask = 0x5;  /* joints 0, 2 */
    st.brake = 0xa;     /* joints 1, 3 */
    st.arc_on = 1;
    st.s_m = 0.25f;
    st.length_m = 0.5f;
    st.force_N = 39.5f;
    st.force_set_N = 40.0f;
    st.sensor_missing = 11;
    st.sensor_bad = 2;
    st.cmd_rejected = 5;
    st.reason_joint = -1;
    wt_lcm_ctrl_status m;
    wt_lcm_from_status(&st, 1, 0, &m);
    assert_int_equal(m.cycles, 123456);
    assert_int_equal(m.deadline_misses, 7);
    assert_true(m.cycle_last_us == 3.5 && m.cycle_max_us == 250.25 && m.cycle_p99_us == 12.75);
    assert_int_equal(m.ik_iterations, 3);
    assert_true(m.track_err_pos_m[0] == (double)1e-4f);
    assert_true(m.has_orientation);
    assert_true(m.track_err_rot_rad[2] == (double)2e-3f);
    assert_true(m.travel_speed_mps == (double)0.0099f && m.travel_speed_set_mps == (double)0.01f);
    assert_int_equal(m.n_joints, 4);
    const bool sat[6] = { 1, 0, 1, 0, 0, 0 }, brk[6] = { 0, 1, 0, 1, 0, 0 };
    for (int j = 0; j < 6; ++j) {
        assert_int_equal(m.saturated[j], sat[j]);
        assert_int_equal(m.brake[j], brk[j]);
    }
    assert_true(m.arc_on);
    assert_true(m.seam_s_m == 0.25 && m.seam_length_m == 0.5);
    assert_true(m.force_N == 39.5 && m.force_set_N == 40.0);
    assert_int_equal(m.sensor_missing, 11);
    assert_int_equal(m.sensor_bad, 2);
    assert_int_equal(m.cmd_rejected, 5);
    /* 3-axis arm: no orientation error on the wire */
    wt_lcm_from_status(&st, 0, 0, &m);
    assert_false(m.has_orientation);
    assert_true(m.track_err_rot_rad[2] == 0.0);
    /* a NaN (never expected) goes out as 0: the message still encodes */
    st.exec_last_us = NAN;
    wt_lcm_from_status(&st, 0, 0, &m);
    assert_true(m.cycle_last_us == 0.0);
}

/* 2000 random cycles (seed 6101): telemetry -> setpoint_t -> bytes ->
 * setpoint_t -> telemetry keeps every carried field exactly (float ->
 * double -> float is exact), R_des within 1e-6 per entry, the error norms,
 * and nothing for joints beyond n. R_des: the float matrix is orthonormal
 * only to ~1e-7 (each entry rounded by <= 6e-8); log then exp in double
 * returns the nearby exact rotation, moving entries by a few 1e-7 (3.5e-7
 * the largest seen with this seed), so 1e-6 (an orientation change of
 * ~1e-6 rad, 100x below the errors `weldtrack run` reports). */
static void test_telemetry_round_trip(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 6101);
    for (int it = 0; it < 2000; ++it) {
        const int n = 1 + (int)(wt_rng_u64(&g) % 6);
        wt_ctl_telemetry a, b;
        rnd_telemetry(&g, &a, n);
        wt_lcm_setpoint sp, sp2;
        wt_lcm_from_telemetry(&a, n, 1, NULL, NULL, NULL, (int64_t)a.cycle * 1000, &sp);
        sp.seq = 1;
        sp.joint_state_seq = 17;
        unsigned char buf[WT_LCM_MSG_MAX];
        const int len = wt_lcm_encode(WT_LCM_SETPOINT, &sp, buf, sizeof buf);
        assert_true(len > 0);
        assert_int_equal(wt_lcm_decode(WT_LCM_SETPOINT, buf, (size_t)len, &sp2), 0);
        assert_int_equal(sp2.joint_state_seq, 17);
        assert_int_equal(sp2.n_joints, n);
        wt_lcm_to_telemetry(&sp2, &b);
        assert_int_equal(b.cycle, a.cycle);
        assert_int_equal(b.state, a.state);
        assert_int_equal(b.phase, a.phase);
        assert_int_equal(b.arc_on, a.arc_on);
        assert_true(b.s_m == a.s_m);
        assert_true(fabsf(b.t_s - a.t_s) <= 1e-6f * a.t_s + 1e-6f); /* via integer µs */
        for (int k = 0; k < 3; ++k) {
            assert_true(b.p_des_m[k] == a.p_des_m[k]);
            assert_true(b.p_m[k] == a.p_m[k]);
            assert_true(b.v_des_m_s[k] == a.v_des_m_s[k]);
            assert_true(b.v_m_s[k] == a.v_m_s[k]);
        }
        for (int i = 0; i < 9; ++i) assert_true(fabsf(b.R_des[i] - a.R_des[i]) <= 1e-6f);
        assert_true(b.speed_m_s == a.speed_m_s && b.speed_set_m_s == a.speed_set_m_s);
        assert_int_equal(b.ik_iter, a.ik_iter);
        assert_true(b.exec_us == a.exec_us);
        assert_true(b.force_N == a.force_N && b.force_set_N == a.force_set_N);
        assert_int_equal(b.sat_now, a.sat_now);
        for (int j = 0; j < WT_MAX_JOINTS; ++j) {
            assert_true(b.q[j] == (j < n ? a.q[j] : 0.0f));
            assert_true(b.qd[j] == (j < n ? a.qd[j] : 0.0f));
            assert_true(b.u_V[j] == (j < n ? a.u_V[j] : 0.0f));
        }
        /* err_pos = p_act − p_des with the estimate as the actual pose */
        double e2 = 0;
        for (int k = 0; k < 3; ++k) {
            const double e = (double)a.p_m[k] - (double)a.p_des_m[k];
            assert_true(sp.err_pos_m[k] == e);
            e2 += e * e;
        }
        assert_true(fabsf(b.err_pos_m - (float)sqrt(e2)) <= 1e-6f * (float)sqrt(e2));
    }
}

/* The actual pose when given: R_act = R_des·Rot(a, θ) gives err_rot_rad =
 * a·θ (the rotation vector of R_desᵀ·R_act), for θ up to 3 rad. Tolerance
 * 1e-6 rad: R_des holds float entries (each rounded by <= 6e-8), so
 * R_desᵀ·R_des = I + δ with |δ| ~ 1e-7, and the log map carries that; 10x
 * margin. seed 6102. */
static void test_orientation_error(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 6102);
    for (int it = 0; it < 500; ++it) {
        wt_ctl_telemetry tm;
        rnd_telemetry(&g, &tm, 6);
        double Rd[9], E[9], Ra[9], a[3];
        for (int i = 0; i < 9; ++i) Rd[i] = tm.R_des[i];
        rnd_axis(&g, a);
        const double th = wt_rng_uniform(&g, 1e-4, 3.0);
        axis_angle(a, th, E);
        matmul(Rd, E, Ra);
        const double p[3] = { 0.1, 0.2, 0.3 }, v[3] = { 1e-3, 0, -1e-3 };
        wt_lcm_setpoint sp;
        wt_lcm_from_telemetry(&tm, 6, 1, p, Ra, v, 0, &sp);
        for (int k = 0; k < 3; ++k) assert_true(fabs(sp.err_rot_rad[k] - th * a[k]) < 1e-6);
        for (int k = 0; k < 3; ++k) {
            assert_true(sp.pos_act_m[k] == p[k]);
            assert_true(sp.vel_act_mps[k] == v[k]);
            assert_true(sp.err_pos_m[k] == p[k] - (double)tm.p_des_m[k]);
        }
        /* a 3-axis arm: no orientation error */
        wt_lcm_from_telemetry(&tm, 6, 0, p, Ra, v, 0, &sp);
        for (int k = 0; k < 3; ++k) assert_true(sp.err_rot_rad[k] == 0.0);
    }
}

/* Brakes: from the outputs as they are; from telemetry (the in-process log)
 * engaged exactly in DISABLED, READY and FAULT. */
static void test_motor_cmd(void **state)
{
    (void)state;
    hal_outputs o;
    memset(&o, 0, sizeof o);
    o.n = 3;
    o.u_V[0] = 1.5f;
    o.u_V[1] = -2.5f;
    o.u_V[2] = NAN; /* never expected: goes out as 0 */
    o.brake = 0x6;
    o.arc_on = 1;
    wt_lcm_motor_cmd m;
    wt_lcm_from_outputs(&o, 0x1, 9, &m);
    assert_int_equal(m.n_joints, 3);
    assert_true(m.voltage_V[0] == 1.5 && m.voltage_V[1] == -2.5 && m.voltage_V[2] == 0.0);
    assert_true(m.saturated[0] && !m.saturated[1] && !m.saturated[2]);
    assert_true(!m.brake[0] && m.brake[1] && m.brake[2]);
    assert_true(m.arc_on);
    unsigned char buf[WT_LCM_MSG_MAX];
    assert_true(wt_lcm_encode(WT_LCM_MOTOR_CMD, &m, buf, sizeof buf) > 0);
    wt_ctl_telemetry tm;
    memset(&tm, 0, sizeof tm);
    for (int s = 0; s < WT_CTL_STATE_COUNT; ++s) {
        tm.state = (wt_ctl_state_id)s;
        wt_lcm_from_telemetry_cmd(&tm, 2, 0, &m);
        const bool braked = s == WT_CTL_DISABLED || s == WT_CTL_READY || s == WT_CTL_FAULT;
        assert_int_equal(m.brake[0], braked);
        assert_int_equal(m.brake[1], braked);
        assert_false(m.brake[2]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_status_codes),
        cmocka_unit_test(test_status_fields),
        cmocka_unit_test(test_telemetry_round_trip),
        cmocka_unit_test(test_orientation_error),
        cmocka_unit_test(test_motor_cmd),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
