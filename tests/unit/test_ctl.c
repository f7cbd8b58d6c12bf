/* The controller's contract through the HAL (firmware/wt_ctl.h), against a
 * CMocka-backed fake back end: every state-machine transition, the
 * watchdogs, the limits, deadline overruns, bad sensor values, no output
 * jump on enable/start/clear, and outputs that never leave the supply range.
 *
 * The fake plant is ideal (tests/support/wt_fakehal.h): after each cycle it
 * integrates exactly the joint acceleration the controller commanded
 * (c->qdd_cmd), and reports encoder counts the way the drives do
 * (floor(gear·q·cpr/2π)) and the currents of the motors' circuits. That
 * isolates the state machine and the setpoint logic from the dynamics,
 * which the closed-loop tests (test_ctl_sup.c, tests/cli/test_run.sh) cover
 * on the ODE arm. Every write is checked by the fake (finite, within the
 * supply, 0 V + brakes + arc off at rest). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal.h"
#include "seamspec.h"
#include "wt_ctl.h"
#include "wt_kin.h"
#include "wt_fakehal.h"
#include "wt_obs.h"
#include "wt_test.h"

/* ------------------------------------------------------------- fixture */

typedef wt_fake_fx fx_t;
static fx_t FX;

static void push(fx_t *x, hal_cmd_kind k, const wt_job *job) { wt_fake_push(&x->f, k, job); }

/* One cycle and the ideal plant. */
static void cycle(fx_t *x)
{
    assert_int_equal(wt_ctl_step(&x->c, &x->hal), WT_OK);
    wt_fake_plant(&x->f);
}

static void cycles(fx_t *x, int k)
{
    for (int i = 0; i < k; ++i) cycle(x);
}

static void setup_robot(fx_t *x, const char *robot, const char *seam) { wt_fake_fx_setup(x, robot, seam, 0, NULL); }

static void setup_rtt(fx_t *x) { setup_robot(x, "rtt", "line A=-0.02,0,0 B=0.02,0,0"); }

static void to_ready(fx_t *x)
{
    cycle(x);
    push(x, HAL_CMD_ENABLE, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
}

static void to_weld(fx_t *x)
{
    to_ready(x);
    push(x, HAL_CMD_START, &x->job);
    for (int i = 0; i < 20000 && x->c.phase != WT_PH_WELD; ++i) cycle(x);
    assert_int_equal(x->c.state, WT_CTL_TRACKING);
    assert_int_equal(x->c.phase, WT_PH_WELD);
}

/* The rtt on its line, started, n cycles into the approach. */
static void start_rtt(fx_t *x, int n)
{
    setup_rtt(x);
    to_ready(x);
    push(x, HAL_CMD_START, &x->job);
    cycles(x, n);
}

static int all_braked(const fx_t *x) { return x->f.out.brake == (1u << x->d.robot.n) - 1u; }
static int zero_volts(const fx_t *x)
{
    for (int j = 0; j < x->d.robot.n; ++j)
        if (!(x->f.out.u_V[j] == 0.0f)) return 0;
    return 1;
}
static int safe(const fx_t *x) { return wt_fake_outputs_safe(&x->f); }

/* ------------------------------------------------------------- tests */

static void test_disabled_ready_disabled(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    /* before any sensor sample, ENABLE is refused */
    push(x, HAL_CMD_ENABLE, NULL);
    x->f.drop = 1;
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_DISABLED);
    assert_int_equal(x->c.st.reason, WT_R_REJECTED);
    assert_true(safe(x));
    x->f.drop = 0;
    to_ready(x);
    assert_true(safe(x));
    /* START in DISABLED, STOP in READY are rejected */
    push(x, HAL_CMD_DISABLE, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_DISABLED);
    const uint32_t rej = x->c.st.cmd_rejected;
    push(x, HAL_CMD_START, &x->job);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_DISABLED);
    assert_int_equal(x->c.st.cmd_rejected, rej + 1);
    to_ready(x);
    push(x, HAL_CMD_STOP, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.cmd_rejected, rej + 2);
    /* the status is published on state changes and every status_every cycles */
    const int before = x->f.statuses;
    cycles(x, 2 * x->cfg.status_every);
    assert_true(x->f.statuses >= before + 2);
}

/* Outputs in the rest states, checked on every write with CMocka. */
static void test_rest_outputs_checked(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    x->f.check_outputs = 1;
    for (int i = 0; i < 5; ++i) {
        expect_value(f_write, o->brake, 7);
        expect_value(f_write, o->arc_on, 0);
    }
    cycle(x);
    push(x, HAL_CMD_ENABLE, NULL);
    cycles(x, 4);
    assert_int_equal(x->c.state, WT_CTL_READY);
    x->f.check_outputs = 0;
}

static void test_start_refusals(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_ready(x);
    wt_job bad = x->job;
    bad.travel.v_m_s = -1.0f;
    push(x, HAL_CMD_START, &bad);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.reason, WT_R_BAD_JOB);
    /* NaN speed */
    bad.travel.v_m_s = NAN;
    push(x, HAL_CMD_START, &bad);
    cycle(x);
    assert_int_equal(x->c.st.reason, WT_R_BAD_JOB);
    /* a seam out of reach: refused before anything moves */
    wt_seamspec sp;
    char err[256];
    static wt_seam_f32 far;
    assert_int_equal(wt_seamspec_parse("line A=3,0,0 B=3.1,0,0 origin=0,0,0", NULL, &sp, err, sizeof err), 0);
    assert_int_equal(wt_seamspec_init_f32(&sp, &far, NULL, 0, err, sizeof err), 0);
    wt_job j = x->job;
    j.seam = &far;
    push(x, HAL_CMD_START, &j);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.reason, WT_R_UNREACHABLE);
    assert_true(all_braked(x) && zero_volts(x));
    /* START without a job */
    push(x, HAL_CMD_START, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.reason, WT_R_REJECTED);
}

/* The whole weld: approach, settle, arc on, seam, arc off, READY. The first
 * setpoint after START is the measured pose (no jump), and the arc is on
 * only in ARC_START (after settling) and WELD. */
static void test_full_weld_and_no_jump(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_ready(x);
    push(x, HAL_CMD_START, &x->job);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_TRACKING);
    assert_int_equal(x->c.phase, WT_PH_APPROACH);
    /* first cycle of motion: desired == measured (to quantisation), brakes off */
    for (int k = 0; k < 3; ++k) assert_true(fabsf(x->c.tm.p_des_m[k] - x->c.tm.p_m[k]) < 1e-5f);
    assert_int_equal(x->f.out.brake, 0);
    assert_int_equal(x->f.out.arc_on, 0);
    int saw_arc_start = 0, saw_weld = 0, arc_outside = 0;
    for (int i = 0; i < 30000 && x->c.state == WT_CTL_TRACKING; ++i) {
        cycle(x);
        if (x->c.phase == WT_PH_ARC_START) saw_arc_start = 1;
        if (x->c.phase == WT_PH_WELD) {
            saw_weld = 1;
            assert_int_equal(x->f.out.arc_on, 1);
        }
        if (x->f.out.arc_on && x->c.phase != WT_PH_WELD && x->c.phase != WT_PH_ARC_START) arc_outside = 1;
    }
    assert_true(saw_arc_start && saw_weld && !arc_outside);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.reason, WT_R_NONE);
    assert_true(safe(x));
    /* the ideal plant ends where the seam ends */
    float T[16], q[3];
    for (int j = 0; j < 3; ++j) q[j] = (float)x->f.q[j];
    wt_fk_f32(&x->d.robot, q, T);
    wt_seam_point_f32 end;
    wt_seam_eval_f32(&x->seam, wt_seam_length_f32(&x->seam), &end);
    for (int k = 0; k < 3; ++k) assert_true(fabsf(T[4 * k + 3] - end.p_m[k]) < 2e-4f);
}

static void test_stop_along_seam(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_weld(x);
    cycles(x, 800); /* cruising */
    const float s_at_stop = x->c.s_m;
    push(x, HAL_CMD_STOP, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_STOPPING);
    assert_int_equal(x->c.st.reason, WT_R_STOP_CMD);
    assert_int_equal(x->f.out.arc_on, 0); /* arc off at once */
    int i = 0;
    float s_prev = x->c.s_m;
    for (; i < 5000 && x->c.state == WT_CTL_STOPPING; ++i) {
        cycle(x);
        if (x->c.state == WT_CTL_STOPPING) {
            assert_true(x->c.s_m >= s_prev - 1e-7f); /* never backwards */
            s_prev = x->c.s_m;
        }
    }
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_true(i < 1000); /* bounded: 10 mm/s with 0.1 m/s², 1 m/s³ stops in < 0.3 s */
    assert_true(s_prev > s_at_stop && s_prev < s_at_stop + 2e-3f);
}

static void test_quick_stop_command(void **state)
{
    (void)state;
    fx_t *x = &FX;
    start_rtt(x, 100); /* in the approach, moving */
    assert_int_equal(x->c.phase, WT_PH_APPROACH);
    push(x, HAL_CMD_QUICK_STOP, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_QUICK_STOP);
    int i = 0;
    for (; i < 2000 && x->c.state == WT_CTL_QUICK_STOP; ++i) cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY); /* commanded: not a fault */
    assert_true(i < 500);
    for (int j = 0; j < 3; ++j) assert_true(fabs(x->f.qd[j]) < 1e-9);
}

static void test_sensor_watchdog(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_ready(x);
    x->f.drop = 1;
    const int n = (int)(x->cfg.sensor_timeout_s / x->cfg.period_s);
    cycles(x, n - 1);
    assert_int_equal(x->c.state, WT_CTL_READY); /* not yet */
    cycles(x, 3);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_SENSOR_TIMEOUT);
    assert_true(all_braked(x) && zero_volts(x));
    /* FAULT latches: sensors back, ENABLE refused; CLEAR -> DISABLED */
    x->f.drop = 0;
    push(x, HAL_CMD_ENABLE, NULL);
    cycles(x, 3);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    push(x, HAL_CMD_CLEAR_FAULT, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_DISABLED);
    assert_true(all_braked(x) && zero_volts(x)); /* clear moves nothing */
    push(x, HAL_CMD_ENABLE, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
}

/* Watchdog while welding: no samples -> straight to FAULT (nothing to
 * control with), 0 V and brakes, arc off. */
static void test_sensor_watchdog_in_motion(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_weld(x);
    x->f.drop = 1;
    cycles(x, 30);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_SENSOR_TIMEOUT);
    assert_true(safe(x));
}

static void test_heartbeat_watchdog(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    x->cfg.heartbeat_timeout_s = 0.1f;
    assert_int_equal(wt_ctl_init(&x->c, &x->d.robot, &x->cfg), WT_OK);
    to_ready(x);
    for (int k = 0; k < 5; ++k) { /* heartbeats keep it alive */
        push(x, HAL_CMD_HEARTBEAT, NULL);
        cycles(x, 50);
        assert_int_equal(x->c.state, WT_CTL_READY);
    }
    cycles(x, 120);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_HEARTBEAT_TIMEOUT);
}

/* NaN current while welding -> quick stop (controlled, on the model), then
 * FAULT; an out-of-range count likewise. */
static void test_bad_sensor_values(void **state)
{
    (void)state;
    fx_t *x = &FX;
    for (int kind = 0; kind < 2; ++kind) {
        setup_rtt(x);
        to_weld(x);
        if (kind == 0) {
            x->f.nan_current = 1;
            x->f.nan_joint = 1;
        } else {
            x->f.count_offset[2] = 1 << 30;
        }
        cycle(x);
        assert_int_equal(x->c.state, WT_CTL_QUICK_STOP);
        assert_int_equal(x->c.st.reason, kind == 0 ? WT_R_SENSOR_NONFINITE : WT_R_SENSOR_RANGE);
        assert_int_equal(x->f.out.arc_on, 0);
        int i = 0;
        for (; i < 2000 && x->c.state == WT_CTL_QUICK_STOP; ++i) cycle(x);
        assert_int_equal(x->c.state, WT_CTL_FAULT);
        assert_true(all_braked(x) && zero_volts(x));
    }
}

static void test_deadline(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_ready(x);
    /* occasional overruns are counted, not a fault */
    x->f.exec_ns = 2000000;
    cycles(x, x->cfg.deadline_n - 1);
    x->f.exec_ns = 20000;
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.overruns, x->cfg.deadline_n - 1);
    assert_int_equal(x->c.st.overruns_in_row, 0);
    /* deadline_n in a row latch FAULT */
    x->f.exec_ns = 2000000;
    cycles(x, x->cfg.deadline_n);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_DEADLINE);
    assert_true(x->c.st.exec_max_us >= 1999.0f);
    /* in motion: quick stop first, then FAULT */
    setup_rtt(x);
    to_weld(x);
    x->f.exec_ns = 2000000;
    cycles(x, x->cfg.deadline_n);
    assert_int_equal(x->c.state, WT_CTL_QUICK_STOP);
    x->f.exec_ns = 20000;
    for (int i = 0; i < 2000 && x->c.state == WT_CTL_QUICK_STOP; ++i) cycle(x);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_DEADLINE);
}

/* The arm beyond a joint limit -> quick stop -> FAULT. The limit is moved
 * under the arm (the robot struct is the caller's) so that the position
 * check, not the IK (which never plans beyond a limit) or the speed check,
 * is what trips. */
static void test_joint_limit(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_weld(x);
    wt_joint *j = &x->d.robot.j[1];
    j->q_max = (float)x->f.q[1] - 2.0f * x->cfg.limit_margin_m;
    cycle(x);
    assert_int_equal(x->c.st.reason, WT_R_JOINT_LIMIT);
    assert_int_equal(x->c.st.reason_joint, 1);
    assert_int_equal(x->c.state, WT_CTL_QUICK_STOP);
    assert_int_equal(x->f.out.arc_on, 0);
    for (int i = 0; i < 3000 && x->c.state != WT_CTL_FAULT; ++i) cycle(x);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
}

static void test_velocity_limit(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    /* the following-error limits out of the way: the speed check is what trips
     * (and the current range: the disturbance observer answers the runaway
     * with −25 V within 3 cycles, which against its back-EMF draws 55 A) */
    x->cfg.err_abort_m = 1.0f;
    x->cfg.current_max_A = 1e3f;
    assert_int_equal(wt_ctl_init(&x->c, &x->d.robot, &x->cfg), WT_OK);
    to_weld(x);
    /* the plant suddenly moves joint 1 at twice its limit (a runaway) */
    for (int i = 0; i < 40 && x->c.st.reason != WT_R_VELOCITY_LIMIT; ++i) {
        x->f.q[0] += 2.0 * x->d.robot.j[0].qd_max * x->cfg.period_s;
        cycle(x);
    }
    assert_int_equal(x->c.st.reason, WT_R_VELOCITY_LIMIT);
    assert_int_equal(x->c.st.reason_joint, 0);
}

/* A workpiece that is not where the program says: the tracking error grows
 * beyond the threshold and the weld is aborted (STOPPING, not a fault). */
static void test_tracking_error_abort(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_weld(x);
    /* the radial axis creeps away at 20 mm/s (a slipping coupling: the
     * controller's commands no longer move it as modelled) */
    x->f.scripted = 1u << 2;
    for (int i = 0; i < 2000 && x->c.state == WT_CTL_TRACKING; ++i) {
        x->f.q[2] += 0.02 * x->cfg.period_s;
        cycle(x);
    }
    assert_int_equal(x->c.state, WT_CTL_STOPPING);
    assert_int_equal(x->c.st.reason, WT_R_TRACKING_ERROR);
    assert_true(x->c.st.reason_value > x->cfg.err_abort_m);
    assert_int_equal(x->f.out.arc_on, 0);
    x->f.scripted = 0;
    for (int i = 0; i < 3000 && x->c.state == WT_CTL_STOPPING; ++i) cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
}

static void test_hal_write_failure(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_ready(x);
    x->f.fail[FH_WRITE] = -1;
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_HAL);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    assert_int_equal(wt_ctl_step(NULL, &x->hal), WT_E_ARG);
    assert_int_equal(wt_ctl_step(&x->c, NULL), WT_E_ARG);
    hal_ops broken = wt_fake_ops;
    broken.read_sensors = NULL;
    hal_t h = { &broken, &x->f };
    assert_int_equal(wt_ctl_step(&x->c, &h), WT_E_ARG);
    wt_ctl_cfg cfg = x->cfg;
    cfg.period_s = 0.0f;
    wt_ctl c2;
    assert_int_equal(wt_ctl_init(&c2, &x->d.robot, &cfg), WT_E_ARG);
    cfg = x->cfg;
    cfg.obs_bw_hz = 600.0f; /* above Nyquist */
    assert_int_equal(wt_ctl_init(&c2, &x->d.robot, &cfg), WT_E_ARG);
    cfg = x->cfg;
    cfg.period_s = NAN;
    assert_int_equal(wt_ctl_init(&c2, &x->d.robot, &cfg), WT_E_ARG);
    wt_robot nomotor = x->d.robot;
    nomotor.j[0].motor.gear = 0.0f;
    assert_int_equal(wt_ctl_init(&c2, &nomotor, &x->cfg), WT_E_ARG);
    /* every reason and state has a name */
    for (int r = 0; r < WT_R_COUNT; ++r) assert_string_not_equal(wt_ctl_reason_str((wt_ctl_reason)r), "unknown");
    for (int s = 0; s < WT_CTL_STATE_COUNT; ++s) assert_string_not_equal(wt_ctl_state_str((wt_ctl_state_id)s), "unknown");
}

/* START with the host's start solution: a right one starts the weld after a
 * few warm iterations; a seed that does not lead to the start pose within
 * them is refused (never a cold solve hidden in the cycle). */
static void test_start_with_host_solution(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_ready(x);
    wt_seam_point_f32 pt;
    wt_torch_target_f32 tg;
    assert_int_equal(wt_seam_eval_f32(&x->seam, 0.0f, &pt), WT_OK);
    assert_int_equal(wt_torch_target_at_f32(&pt, &x->job.torch, 0.0f, 0.0f, NULL, &tg), WT_OK);
    /* rtt closed form: q1 = atan2(-x, y), q2 = z, q3 = sqrt(x² + y²) */
    wt_job j = x->job;
    j.q_start[0] = atan2f(-tg.T[3], tg.T[7]);
    j.q_start[1] = tg.T[11];
    j.q_start[2] = sqrtf(tg.T[3] * tg.T[3] + tg.T[7] * tg.T[7]);
    j.has_q_start = 1;
    push(x, HAL_CMD_START, &j);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_TRACKING);
    for (int k = 0; k < 3; ++k) assert_true(fabsf(x->c.q_ik[k] - j.q_start[k]) < 1e-4f);
    push(x, HAL_CMD_QUICK_STOP, NULL);
    for (int i = 0; i < 3000 && x->c.state != WT_CTL_READY; ++i) cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    /* a poor seed on the far side of the column still converges to the one
     * rtt solution with q3 > 0 */
    j.q_start[0] += 2.5f;
    j.q_start[2] = 0.2f;
    push(x, HAL_CMD_START, &j);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_TRACKING);
    assert_true(fabsf(x->c.q_ik[0] - atan2f(-tg.T[3], tg.T[7])) < 1e-4f);
    push(x, HAL_CMD_QUICK_STOP, NULL);
    for (int i = 0; i < 3000 && x->c.state != WT_CTL_READY; ++i) cycle(x);
    /* a NaN or out-of-limits host solution is a bad job */
    j.q_start[1] = NAN;
    push(x, HAL_CMD_START, &j);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.reason, WT_R_BAD_JOB);
    j.q_start[1] = 5.0f; /* the vertical axis ends at 1 m */
    push(x, HAL_CMD_START, &j);
    cycle(x);
    assert_int_equal(x->c.st.reason, WT_R_BAD_JOB);
}

/* The 6-axis path: ur5 on the saddle through the same machinery. */
static void test_ur5_saddle_ideal(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_robot(x, "ur5", "saddle R=0.1 r=0.05 angle=90 step=0.004");
    x->job.torch = x->sp.torch32;
    to_weld(x);
    cycles(x, 2000);
    assert_int_equal(x->c.state, WT_CTL_TRACKING);
    assert_true(x->c.st.err_pos_m < 1e-4f);
    assert_true(x->c.st.err_rot_rad < 1e-3f);
    assert_true(x->c.st.ik_iter_last >= 0 && x->c.st.ik_iter_last <= x->cfg.ik_iter);
}


/* ------------------------------------------------------------- clocks (15.4) */

static fx_t REF;

/* A copy of the fixture that runs the same cycles without the failure. */
static void fork_ref(fx_t *x) { wt_fake_fx_copy(&REF, x); }

static void same_outputs(const fx_t *a, const fx_t *b)
{
    for (int j = 0; j < a->d.robot.n; ++j) assert_true(a->f.out.u_V[j] == b->f.out.u_V[j]);
    assert_int_equal(a->f.out.brake, b->f.out.brake);
    assert_int_equal(a->f.out.arc_on, b->f.out.arc_on);
    assert_int_equal(a->c.state, b->c.state);
    assert_int_equal(a->c.phase, b->c.phase);
}

/* The control clock fails right after START (the motion clock restarted
 * there): the fallback is the last good time + T, so nothing jumps, no
 * watchdog trips and the outputs are those of a clock that works. */
static void test_clock_failure_after_start(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_ready(x);
    cycles(x, 500); /* the controller has been up a while: t since init != t since START */
    push(x, HAL_CMD_START, &x->job);
    cycles(x, 5);
    fork_ref(x);
    const uint32_t err0 = x->c.st.hal_errors;
    const float t0 = x->c.t_s;
    x->f.fail[FH_NOW] = 300;
    for (int i = 0; i < 400; ++i) {
        cycle(x);
        cycle(&REF);
        same_outputs(x, &REF);
        assert_int_equal(x->c.state, WT_CTL_TRACKING);
    }
    assert_int_equal(x->c.st.hal_errors, err0 + 300);
    assert_true(fabsf(x->c.t_s - (t0 + 400.0f * x->cfg.period_s)) < 1e-5f);
    /* a clock that goes backwards is a failed clock too */
    x->f.t_ns -= 1000000000ull;
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_TRACKING);
    assert_int_equal(x->c.st.hal_errors, err0 + 301);
    assert_true(fabsf(x->c.t_s - (t0 + 401.0f * x->cfg.period_s)) < 1e-5f);
}

/* No clock at all from the first cycle: the controller counts periods. */
static void test_clock_never_works(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    x->f.fail[FH_NOW] = -1;
    to_ready(x);
    cycles(x, 100);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_true(fabsf(x->c.st.t_s - 101.0f * x->cfg.period_s) < 1e-6f);
}

/* The heartbeat's wall clock fails or goes backwards: the last good wall
 * time + T stands in, heartbeats keep the controller alive; without them the
 * watchdog trips on time. */
static void test_wall_clock_failure(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    x->cfg.heartbeat_timeout_s = 0.1f;
    assert_int_equal(wt_ctl_init(&x->c, &x->d.robot, &x->cfg), WT_OK);
    to_ready(x);
    x->f.fail[FH_WALL] = -1;
    for (int k = 0; k < 20; ++k) {
        push(x, HAL_CMD_HEARTBEAT, NULL);
        cycles(x, 50);
        assert_int_equal(x->c.state, WT_CTL_READY);
    }
    x->f.fail[FH_WALL] = 0;
    x->f.wall_ns -= 3000000000ull; /* backwards */
    push(x, HAL_CMD_HEARTBEAT, NULL);
    cycles(x, 50);
    assert_int_equal(x->c.state, WT_CTL_READY);
    x->f.fail[FH_WALL] = -1;
    push(x, HAL_CMD_HEARTBEAT, NULL);
    cycles(x, 99);
    assert_int_equal(x->c.state, WT_CTL_READY);
    cycles(x, 3);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_HEARTBEAT_TIMEOUT);
}

/* The execution clock fails: an unmeasured cycle counts as an overrun. */
static void test_perf_clock_failure(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_ready(x);
    x->f.fail[FH_PERF] = x->cfg.deadline_n - 1;
    cycles(x, x->cfg.deadline_n + 5);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.overruns, x->cfg.deadline_n - 1);
    x->f.fail[FH_PERF] = -1;
    cycles(x, x->cfg.deadline_n);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_DEADLINE);
    /* a HAL without an execution clock: the deadline is not supervised */
    setup_rtt(x);
    x->hal.ops = &wt_fake_ops_min;
    to_ready(x);
    cycles(x, 100);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.overruns, 0);
}

/* ------------------------------------------------------------- supervision */

/* A jump of the count (the ideal plant's currents say the motor did not
 * move): FAULT in the cycle that reads it, 0 V, brakes, arc off. A jump
 * below the tolerance is not a fault. */
static void test_encoder_jump(void **state)
{
    (void)state;
    fx_t *x = &FX;
    for (int j = 0; j < 3; ++j) {
        setup_rtt(x);
        to_weld(x);
        cycles(x, 100);
        x->f.count_offset[j] = 3;
        cycles(x, 50);
        assert_int_equal(x->c.state, WT_CTL_TRACKING);
        assert_true(x->c.st.enc_ratio_max < 1.0f);
        x->f.count_offset[j] = 3 + 2 * (int32_t)x->cfg.enc_tol_counts;
        cycle(x);
        assert_int_equal(x->c.state, WT_CTL_FAULT);
        assert_int_equal(x->c.st.reason, WT_R_ENCODER);
        assert_int_equal(x->c.st.reason_joint, j);
        assert_true(safe(x));
    }
    /* at rest too (READY): the counts move, the motors did not */
    setup_rtt(x);
    to_ready(x);
    cycles(x, 10);
    x->f.count_offset[1] = -100;
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_ENCODER);
    /* but not in DISABLED (nothing is powered; ENABLE starts afresh) */
    setup_rtt(x);
    cycles(x, 10);
    x->f.count_offset[1] = -100;
    cycles(x, 3);
    assert_int_equal(x->c.state, WT_CTL_DISABLED);
    push(x, HAL_CMD_ENABLE, NULL);
    cycles(x, 10);
    assert_int_equal(x->c.state, WT_CTL_READY);
}

/* A frozen count while the joint moves: caught once the motion since the
 * freeze exceeds the tolerance. */
static void test_encoder_freeze(void **state)
{
    (void)state;
    fx_t *x = &FX;
    start_rtt(x, 100); /* in the approach, moving */
    assert_int_equal(x->c.phase, WT_PH_APPROACH);
    x->f.freeze_mask = 1u << 0;
    const double q0 = x->f.q[0];
    int i = 0;
    for (; i < 100 && x->c.state != WT_CTL_FAULT; ++i) cycle(x);
    assert_int_equal(x->c.st.reason, WT_R_ENCODER);
    const wt_motor *m = &x->d.robot.j[0].motor;
    const double count = 6.283185307179586 / ((double)m->encoder_cpr * (double)m->gear);
    /* within one cycle of the true motion passing the threshold (6 counts
     * and the small relative term) */
    assert_true(fabs(x->f.q[0] - q0) < 3.0 * (double)x->cfg.enc_tol_counts * count);
    assert_true(i <= 10);
}

/* Without current measurements the check cannot run: a jump is then not
 * inferred (only the following error and the limits supervise). */
static void test_encoder_no_currents(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    x->f.no_current = 1;
    to_ready(x);
    cycles(x, 5);
    x->f.count_offset[0] = 500;
    cycles(x, 5);
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_true(x->c.st.enc_ratio_max == 0.0f);
    /* currents back: the first sample starts a pair, the next one judges */
    x->f.no_current = 0;
    cycles(x, 5);
    assert_int_equal(x->c.state, WT_CTL_READY);
    x->f.count_offset[0] = 0;
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_ENCODER);
}

/* A plant that applies the outputs a period later than the cycle assumes
 * (paced by its own clock, weldtrack ctrl --realtime): enc_tol_delay = 1
 * allows for it, the weld runs without a false encoder fault; the margin
 * used without it is reported. */
static void test_encoder_late_outputs(void **state)
{
    (void)state;
    fx_t *x = &FX;
    float ratio[2] = { 0, 0 };
    for (int k = 0; k < 2; ++k) {
        setup_rtt(x);
        x->cfg.enc_tol_delay = (float)k;
        x->cfg.enc_tol_counts = 1e6f; /* k = 0: measure, never trip */
        if (k == 1) x->cfg.enc_tol_counts = 6.0f;
        assert_int_equal(wt_ctl_init(&x->c, &x->d.robot, &x->cfg), WT_OK);
        x->f.late_outputs = 1;
        to_weld(x);
        cycles(x, 500);
        assert_int_equal(x->c.state, WT_CTL_TRACKING);
        ratio[k] = x->c.st.enc_ratio_max;
    }
    /* without the allowance the residual of the late voltage is
     * 1e6 / 6 times smaller in the ratio; scale it back to counts */
    const float counts0 = ratio[0] * 1e6f;
    printf("late outputs: without the allowance the late voltage's residual reaches %.1f counts (threshold 6 + "
           "0.5 %%); with enc_tol_delay 1 the check stays at %.2f of its threshold\n",
           (double)counts0, (double)ratio[1]);
    assert_true(ratio[1] < 1.0f);
}

/* A stop that does not follow its reference escalates: STOPPING ->
 * QUICK_STOP -> FAULT (0 V, brakes). */
static void test_stop_escalates(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    to_weld(x);
    cycles(x, 300);
    push(x, HAL_CMD_STOP, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_STOPPING);
    /* the radial axis slips away at 20 mm/s (its motor turns: the encoder
     * and the currents agree, the arm does not obey) */
    x->f.scripted = 1u << 2;
    int saw_qs = 0, i = 0;
    for (; i < 2000 && x->c.state != WT_CTL_FAULT; ++i) {
        x->f.q[2] += 0.02 * x->cfg.period_s;
        cycle(x);
        if (x->c.state == WT_CTL_QUICK_STOP) {
            saw_qs = 1;
            assert_int_equal(x->c.st.reason, WT_R_FOLLOWING_ERROR);
        }
    }
    assert_true(saw_qs);
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_FOLLOWING_ERROR);
    assert_true(safe(x));
    /* the stop's limits are twice the weld's: at most 2 × 2 mm each, and a
     * cycle of 20 µm per step between the trips */
    assert_true(i < 2 * (int)(2.0f * 2.0f * x->cfg.err_abort_m / (0.02f * x->cfg.period_s)));
    /* a commanded quick stop with the same slip: FAULT directly */
    setup_rtt(x);
    to_weld(x);
    cycles(x, 300);
    push(x, HAL_CMD_QUICK_STOP, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_QUICK_STOP);
    x->f.scripted = 1u << 2;
    for (i = 0; i < 2000 && x->c.state == WT_CTL_QUICK_STOP; ++i) {
        x->f.q[2] += 0.05 * x->cfg.period_s;
        cycle(x);
    }
    assert_int_equal(x->c.state, WT_CTL_FAULT);
    assert_int_equal(x->c.st.reason, WT_R_FOLLOWING_ERROR);
}

/* The approach (joint space) has its following-error limit: a blocked
 * joint aborts the job (the joint named), the stop brings it to rest. */
static void test_approach_following_error(void **state)
{
    (void)state;
    fx_t *x = &FX;
    start_rtt(x, 50);
    assert_int_equal(x->c.phase, WT_PH_APPROACH);
    x->f.scripted = 1u << 0; /* joint 1 blocked (its motor stalls: the currents agree) */
    x->f.qd[0] = 0.0;
    int i = 0;
    for (; i < 1000 && x->c.state == WT_CTL_TRACKING; ++i) cycle(x);
    assert_int_equal(x->c.st.reason, WT_R_TRACKING_ERROR);
    assert_int_equal(x->c.st.reason_joint, 0);
    assert_true(fabsf(x->c.st.reason_value) > x->c.follow_lim[0]);
    for (i = 0; i < 3000 && (x->c.state == WT_CTL_STOPPING || x->c.state == WT_CTL_QUICK_STOP); ++i) cycle(x);
    assert_true(x->c.state == WT_CTL_READY || x->c.state == WT_CTL_FAULT);
    assert_true(all_braked(x) && zero_volts(x));
}

/* The new reasons: faults, with names; the config's new fields checked. */
static void test_supervision_config(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    assert_true(wt_ctl_reason_is_fault(WT_R_FOLLOWING_ERROR));
    assert_true(wt_ctl_reason_is_fault(WT_R_ENCODER));
    assert_false(wt_ctl_reason_is_fault(WT_R_TRACKING_ERROR));
    assert_false(wt_ctl_reason_is_fault(WT_R_REJECTED));
    wt_ctl c2;
    const float bad[][4] = { { 0, 6, 0.005f, 0.1f }, { 2e-3f, 0, 0.005f, 0.1f }, { 2e-3f, 6, -1, 0.1f },
                             { 2e-3f, 6, 1, 0.1f }, { 2e-3f, 6, 0.005f, 1e-4f }, { 2e-3f, 6, 0.005f, NAN },
                             { NAN, 6, 0.005f, 0.1f }, { 2e-3f, NAN, 0.005f, 0.1f } };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        wt_ctl_cfg cfg = x->cfg;
        cfg.err_abort_m = bad[k][0];
        cfg.enc_tol_counts = bad[k][1];
        cfg.enc_tol_rel = bad[k][2];
        cfg.enc_window_s = bad[k][3];
        assert_int_equal(wt_ctl_init(&c2, &x->d.robot, &cfg), WT_E_ARG);
    }
    const float bad_delay[] = { -1.0f, 4.5f, NAN };
    for (size_t k = 0; k < 3; ++k) {
        wt_ctl_cfg cfg = x->cfg;
        cfg.enc_tol_delay = bad_delay[k];
        assert_int_equal(wt_ctl_init(&c2, &x->d.robot, &cfg), WT_E_ARG);
    }
    /* the joint-space limits: err_abort_m at the TCP through the longest lever */
    for (int j = 0; j < x->d.robot.n; ++j) {
        assert_true(x->c.follow_lim[j] > 0.0f);
        assert_true(x->c.follow_lim[j] <= x->cfg.err_abort_m / 0.1f);
    }
}

/* A seam that leaves the workspace (the controller was given it without the
 * host's reach check): the IK along the seam hits the radial axis's limit,
 * the weld is aborted (the joint named) and the arm stops in joint space
 * inside the limit's margin (a stop along the seam would follow it out). */
static void test_limit_ahead(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_robot(x, "rtt", "line A=0,0.35,0 B=0,0.45,0"); /* the radius from 0.95 m to 1.05 m; its limit is 1 m */
    to_weld(x);
    int i = 0;
    for (; i < 20000 && x->c.state == WT_CTL_TRACKING; ++i) cycle(x);
    assert_int_equal(x->c.st.reason, WT_R_LIMIT_AHEAD);
    assert_int_equal(x->c.st.reason_joint, 2);
    for (i = 0; i < 3000 && x->c.state != WT_CTL_READY && x->c.state != WT_CTL_FAULT; ++i) cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    for (int j = 0; j < 3; ++j) assert_true(x->f.q[j] <= x->d.robot.j[j].q_max + x->cfg.limit_margin_m);
}

/* A weaving weld on the ideal plant: the weave is part of the reference
 * (the error stays that of the plain weld), the job completes. */
static void test_weave_weld(void **state)
{
    (void)state;
    fx_t *x = &FX;
    setup_rtt(x);
    x->job.weave.shape = WT_WEAVE_SINE;
    x->job.weave.amplitude_m = 1e-3f;
    x->job.weave.freq_hz = 2.0f;
    to_weld(x);
    float err_max = 0.0f, lateral_max = 0.0f;
    wt_seam_point_f32 p0;
    assert_int_equal(wt_seam_eval_f32(&x->seam, 0.0f, &p0), WT_OK);
    for (int i = 0; i < 20000 && x->c.state == WT_CTL_TRACKING; ++i) {
        cycle(x);
        if (x->c.phase != WT_PH_WELD) continue;
        if (x->c.st.err_pos_m > err_max) err_max = x->c.st.err_pos_m;
        /* the reference's distance from the straight seam (along the line's tangent) */
        float d[3], along = 0.0f, lat2 = 0.0f;
        for (int k = 0; k < 3; ++k) {
            d[k] = x->c.tm.p_des_m[k] - p0.p_m[k];
            along += d[k] * p0.t[k];
        }
        for (int k = 0; k < 3; ++k) lat2 += (d[k] - along * p0.t[k]) * (d[k] - along * p0.t[k]);
        if (sqrtf(lat2) > lateral_max) lateral_max = sqrtf(lat2);
    }
    assert_int_equal(x->c.state, WT_CTL_READY);
    assert_int_equal(x->c.st.reason, WT_R_NONE);
    /* the reference weaved by its amplitude; the arm followed it within a quarter of it */
    assert_true(fabsf(lateral_max - 1e-3f) < 0.05e-3f);
    assert_true(err_max < 0.25e-3f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_disabled_ready_disabled),
        cmocka_unit_test(test_rest_outputs_checked),
        cmocka_unit_test(test_start_refusals),
        cmocka_unit_test(test_full_weld_and_no_jump),
        cmocka_unit_test(test_stop_along_seam),
        cmocka_unit_test(test_quick_stop_command),
        cmocka_unit_test(test_sensor_watchdog),
        cmocka_unit_test(test_sensor_watchdog_in_motion),
        cmocka_unit_test(test_heartbeat_watchdog),
        cmocka_unit_test(test_bad_sensor_values),
        cmocka_unit_test(test_deadline),
        cmocka_unit_test(test_joint_limit),
        cmocka_unit_test(test_velocity_limit),
        cmocka_unit_test(test_tracking_error_abort),
        cmocka_unit_test(test_hal_write_failure),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_start_with_host_solution),
        cmocka_unit_test(test_ur5_saddle_ideal),
        cmocka_unit_test(test_clock_failure_after_start),
        cmocka_unit_test(test_clock_never_works),
        cmocka_unit_test(test_wall_clock_failure),
        cmocka_unit_test(test_perf_clock_failure),
        cmocka_unit_test(test_encoder_jump),
        cmocka_unit_test(test_encoder_freeze),
        cmocka_unit_test(test_encoder_no_currents),
        cmocka_unit_test(test_encoder_late_outputs),
        cmocka_unit_test(test_stop_escalates),
        cmocka_unit_test(test_approach_following_error),
        cmocka_unit_test(test_supervision_config),
        cmocka_unit_test(test_limit_ahead),
        cmocka_unit_test(test_weave_weld),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
