/* The controller's contract through the HAL (firmware/wt_ctl.h), against a
 * CMocka-backed fake back end: every state-machine transition, the
 * watchdogs, the limits, deadline overruns, bad sensor values, no output
 * jump on enable/start/clear, and outputs that never leave the supply range.
 *
 * The fake plant is ideal: after each cycle it integrates exactly the joint
 * acceleration the controller commanded (c->qdd_cmd), and reports encoder
 * counts the way the drives do (floor(gear·q·cpr/2π)). That isolates the
 * state machine and the setpoint logic from the dynamics, which the
 * closed-loop tests (tests/cli/test_run.sh) cover on the ODE arm. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <string.h>

#include "hal.h"
#include "seamspec.h"
#include "wt_ctl.h"
#include "wt_kin.h"
#include "wt_obs.h"
#include "wt_test.h"

/* ------------------------------------------------------------- fake HAL */

typedef struct {
    const wt_robot *r;
    uint64_t t_ns;
    uint64_t exec_ns;           /* perf clock advance during a cycle */
    double q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS];
    uint32_t seq;
    int drop;                   /* read_sensors returns -EAGAIN */
    int nan_current, nan_joint;
    int32_t count_offset[WT_MAX_JOINTS];
    int write_fails;
    unsigned scripted;          /* joints moved by the test, not by the controller */
    hal_command queue[8];
    int qn;
    hal_outputs out;
    int outs;
    int perf_phase;
    int check_outputs;          /* CMocka: check_expected on every write */
    const wt_ctl_status *last_status;
    int statuses;
} fake_t;

static int f_now(void *ctx, uint64_t *t)
{
    *t = ((fake_t *)ctx)->t_ns;
    return 0;
}

static int f_perf(void *ctx, uint64_t *t)
{
    fake_t *f = ctx;
    /* wall time: the cycle starts with the control clock; the second call
     * of a cycle is its end, exec_ns later */
    if (f->perf_phase == 0) {
        *t = f->t_ns;
        f->perf_phase = 1;
    } else {
        *t = f->t_ns + f->exec_ns;
        f->perf_phase = 0;
    }
    return 0;
}

static int f_read(void *ctx, hal_sensors *s)
{
    fake_t *f = ctx;
    if (f->drop) return -EAGAIN;
    memset(s, 0, sizeof *s);
    s->t_ns = f->t_ns;
    s->seq = ++f->seq;
    s->n = f->r->n;
    s->flags = HAL_SENS_CURRENT | HAL_SENS_FORCE;
    for (int j = 0; j < f->r->n; ++j) {
        s->enc_counts[j] = wt_q_to_enc(f->r, j, f->q[j]) + f->count_offset[j];
        s->current_A[j] = 1.0f;
    }
    if (f->nan_current) s->current_A[f->nan_joint] = NAN;
    return 0;
}

static int f_write(void *ctx, const hal_outputs *o)
{
    fake_t *f = ctx;
    f->out = *o;
    ++f->outs;
    if (f->check_outputs) {
        check_expected(o->brake);
        check_expected(o->arc_on);
    }
    return f->write_fails ? -EIO : 0;
}

static int f_poll(void *ctx, hal_command *c)
{
    fake_t *f = ctx;
    if (f->qn == 0) return -EAGAIN;
    *c = f->queue[0];
    memmove(f->queue, f->queue + 1, (size_t)(f->qn - 1) * sizeof f->queue[0]);
    --f->qn;
    return 0;
}

static int f_status(void *ctx, const struct wt_ctl_status *st)
{
    fake_t *f = ctx;
    f->last_status = st;
    ++f->statuses;
    return 0;
}

static const hal_ops fake_ops = { .now_ns = f_now, .perf_ns = f_perf, .read_sensors = f_read, .write_outputs = f_write,
                                  .poll_command = f_poll, .publish_status = f_status };

/* ------------------------------------------------------------- fixture */

typedef struct {
    wt_robot_desc d;
    fake_t f;
    hal_t hal;
    wt_ctl c;
    wt_ctl_cfg cfg;
    wt_seamspec sp;
    wt_seam_f32 seam;
    wt_seam_node_f32 table[4096];
    wt_job job;
} fx_t;

static fx_t FX;

static void push(fx_t *x, hal_cmd_kind k, const wt_job *job)
{
    hal_command c = { k, 0, job };
    assert_true(x->f.qn < 8);
    x->f.queue[x->f.qn++] = c;
}

/* One cycle and the ideal plant. */
static void cycle(fx_t *x)
{
    assert_int_equal(wt_ctl_step(&x->c, &x->hal), WT_OK);
    const double T = x->cfg.period_s;
    const int moving = x->c.state == WT_CTL_TRACKING || x->c.state == WT_CTL_STOPPING ||
                       x->c.state == WT_CTL_QUICK_STOP;
    for (int j = 0; j < x->d.robot.n; ++j) {
        if (x->f.scripted & (1u << j)) continue;
        const double a = moving ? x->c.qdd_cmd[j] : 0.0;
        x->f.q[j] += T * x->f.qd[j] + 0.5 * T * T * a;
        x->f.qd[j] = moving ? x->f.qd[j] + T * a : 0.0;
        /* every output inside the supply, always */
        assert_true(fabsf(x->f.out.u_V[j]) <= x->d.robot.j[j].motor.supply_V);
        assert_true(isfinite(x->f.out.u_V[j]));
    }
    x->f.t_ns += (uint64_t)llround(T * 1e9);
}

static void cycles(fx_t *x, int k)
{
    for (int i = 0; i < k; ++i) cycle(x);
}

static void setup_robot(fx_t *x, const char *robot, const char *seam)
{
    memset(x, 0, sizeof *x);
    wt_test_preset(robot, &x->d);
    x->f.r = &x->d.robot;
    for (int j = 0; j < x->d.robot.n; ++j) x->f.q[j] = x->d.robot.j[j].q_home;
    x->f.exec_ns = 20000; /* 20 µs */
    x->hal.ops = &fake_ops;
    x->hal.ctx = &x->f;
    wt_ctl_default_cfg(&x->cfg);
    assert_int_equal(wt_ctl_init(&x->c, &x->d.robot, &x->cfg), WT_OK);
    char err[512];
    assert_int_equal(wt_seamspec_parse(seam, NULL, &x->sp, err, sizeof err), 0);
    wt_seamspec_place_default(&x->sp, x->d.robot.work_origin);
    assert_int_equal(wt_seamspec_init_f32(&x->sp, &x->seam, x->table, 4096, err, sizeof err), 0);
    memset(&x->job, 0, sizeof x->job);
    x->job.seam = &x->seam;
    x->job.travel.v_m_s = 0.01f;
    x->job.travel.a_m_s2 = 0.1f;
    x->job.travel.j_m_s3 = 1.0f;
    x->job.torch = x->sp.torch32;
    x->job.weave.shape = WT_WEAVE_NONE;
}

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

static int all_braked(const fx_t *x) { return x->f.out.brake == (1u << x->d.robot.n) - 1u; }
static int zero_volts(const fx_t *x)
{
    for (int j = 0; j < x->d.robot.n; ++j)
        if (!(x->f.out.u_V[j] == 0.0f)) return 0;
    return 1;
}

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
    assert_true(all_braked(x) && zero_volts(x) && !x->f.out.arc_on);
    x->f.drop = 0;
    to_ready(x);
    assert_true(all_braked(x) && zero_volts(x) && !x->f.out.arc_on);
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
    assert_true(all_braked(x) && zero_volts(x) && !x->f.out.arc_on);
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
    setup_rtt(x);
    to_ready(x);
    push(x, HAL_CMD_START, &x->job);
    cycles(x, 100); /* in the approach, moving */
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
    assert_true(all_braked(x) && zero_volts(x) && !x->f.out.arc_on);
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
    x->f.write_fails = 1;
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
    hal_ops broken = fake_ops;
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
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
