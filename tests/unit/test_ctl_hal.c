/* The HAL fault matrix (firmware/wt_ctl.h, "HAL failures"; docs/controller.md):
 * each operation of hal/hal.h failing — now_ns, perf_ns, read_sensors,
 * write_outputs, poll_command, publish_status, publish_telemetry, wall_ns —
 * once and for good, in each state — DISABLED, READY, each TRACKING phase
 * (approach, contact, arc start, weld, arc end), STOPPING, QUICK_STOP,
 * FAULT — against the documented reaction. Each case starts from a snapshot
 * of the fixture in that state (the ideal plant of tests/support/wt_fakehal.h
 * is plain data) and runs side by side with a reference copy in which
 * nothing fails: "no effect" means the same outputs, state and phase as the
 * reference, cycle by cycle. Every write is checked by the fake: finite,
 * within the supply, 0 V + brakes + arc off at rest. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal.h"
#include "wt_ctl.h"
#include "wt_fakehal.h"
#include "wt_test.h"

typedef wt_fake_fx fx_t;
#define HB_EVERY 10 /* the supervisor's heartbeat period, cycles */

typedef enum { S_DISABLED = 0, S_READY, S_APPROACH, S_CONTACT, S_ARC_START, S_WELD, S_ARC_END, S_STOPPING,
               S_QUICK_STOP, S_FAULT, S_COUNT } state_case;
static const char *const S_NAME[] = { "disabled", "ready", "approach", "contact", "arc-start", "weld",
                                      "arc-end", "stopping", "quick-stop", "fault" };
static const char *const OP_NAME[] = { "now_ns", "perf_ns", "read_sensors", "write_outputs", "poll_command",
                                       "publish_status", "publish_telemetry", "wall_ns" };

static fx_t SNAP[S_COUNT], RUN, REF;

/* One cycle: the supervisor's heartbeat, the controller, the plant. */
static void cycle(fx_t *x)
{
    if (x->c.st.cycles % HB_EVERY == 0 && x->f.qn < WT_FAKE_QUEUE) wt_fake_push(&x->f, HAL_CMD_HEARTBEAT, NULL);
    assert_int_equal(wt_ctl_step(&x->c, &x->hal), WT_OK);
    wt_fake_plant(&x->f);
}

static void setup(fx_t *x, const char *robot, const char *seam, int force)
{
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    cfg.heartbeat_timeout_s = 0.05f; /* the supervisor's watchdog on: the poll failure's reaction */
    wt_fake_fx_setup(x, robot, seam, force, &cfg);
    cycle(x);
}

static void run_until(fx_t *x, wt_ctl_state_id s, wt_ctl_phase ph, int extra)
{
    int i = 0;
    for (; i < 40000 && !(x->c.state == s && x->c.phase == ph); ++i) cycle(x);
    if (!(x->c.state == s && x->c.phase == ph))
        fail_msg("wanted %s/%s, at %s/%s (%s)", wt_ctl_state_str(s), wt_ctl_phase_str(ph), wt_ctl_state_str(x->c.state),
                 wt_ctl_phase_str(x->c.phase), wt_ctl_reason_str(x->c.st.reason));
    for (i = 0; i < extra; ++i) cycle(x);
    assert_true(x->c.state == s && x->c.phase == ph);
}

static void enable_start(fx_t *x)
{
    wt_fake_push(&x->f, HAL_CMD_ENABLE, NULL);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    wt_fake_push(&x->f, HAL_CMD_START, &x->job);
    cycle(x);
    assert_int_equal(x->c.state, WT_CTL_TRACKING);
}

static void from_snapshot(fx_t *dst, const fx_t *src) { wt_fake_fx_copy(dst, src); }

/* The snapshots: the fixture in each state. */
static void build_snapshots(void)
{
    fx_t *x = &SNAP[S_DISABLED];
    setup(x, "rtt", "line A=-0.02,0,0 B=0.02,0,0", 0);
    for (int i = 0; i < 20; ++i) cycle(x);
    x = &SNAP[S_READY];
    setup(x, "rtt", "line A=-0.02,0,0 B=0.02,0,0", 0);
    wt_fake_push(&x->f, HAL_CMD_ENABLE, NULL);
    for (int i = 0; i < 20; ++i) cycle(x);
    assert_int_equal(x->c.state, WT_CTL_READY);
    /* the phases of one weld, each from the previous snapshot */
    x = &SNAP[S_APPROACH];
    setup(x, "rtt", "line A=-0.02,0,0 B=0.02,0,0", 0);
    enable_start(x);
    for (int i = 0; i < 100; ++i) cycle(x);
    assert_int_equal(x->c.phase, WT_PH_APPROACH);
    from_snapshot(&SNAP[S_ARC_START], &SNAP[S_APPROACH]);
    run_until(&SNAP[S_ARC_START], WT_CTL_TRACKING, WT_PH_ARC_START, 20);
    from_snapshot(&SNAP[S_WELD], &SNAP[S_ARC_START]);
    run_until(&SNAP[S_WELD], WT_CTL_TRACKING, WT_PH_WELD, 300);
    from_snapshot(&SNAP[S_ARC_END], &SNAP[S_WELD]);
    run_until(&SNAP[S_ARC_END], WT_CTL_TRACKING, WT_PH_ARC_END, 20);
    from_snapshot(&SNAP[S_STOPPING], &SNAP[S_WELD]);
    wt_fake_push(&SNAP[S_STOPPING].f, HAL_CMD_STOP, NULL);
    run_until(&SNAP[S_STOPPING], WT_CTL_STOPPING, WT_PH_STOP, 5);
    from_snapshot(&SNAP[S_QUICK_STOP], &SNAP[S_APPROACH]); /* from the approach's speed: the longest quick stop */
    wt_fake_push(&SNAP[S_QUICK_STOP].f, HAL_CMD_QUICK_STOP, NULL);
    run_until(&SNAP[S_QUICK_STOP], WT_CTL_QUICK_STOP, WT_PH_STOP, 3);
    from_snapshot(&SNAP[S_FAULT], &SNAP[S_READY]);
    SNAP[S_FAULT].f.fail[FH_WRITE] = 1;
    cycle(&SNAP[S_FAULT]);
    assert_int_equal(SNAP[S_FAULT].c.state, WT_CTL_FAULT);
    /* force mode: the contact phase (pp_gantry) */
    x = &SNAP[S_CONTACT];
    setup(x, "pp_gantry", "curve shape=ellipse a=0.1 b=0.07", 1);
    enable_start(x);
    run_until(x, WT_CTL_TRACKING, WT_PH_CONTACT, 50);
}

static int same(const fx_t *a, const fx_t *b)
{
    for (int j = 0; j < a->d.robot.n; ++j)
        if (!(a->f.out.u_V[j] == b->f.out.u_V[j])) return 0;
    return a->f.out.brake == b->f.out.brake && a->f.out.arc_on == b->f.out.arc_on && a->c.state == b->c.state &&
           a->c.phase == b->c.phase;
}

static int safe(const fx_t *x) { return wt_fake_outputs_safe(&x->f); }

static int moving(wt_ctl_state_id s)
{
    return s == WT_CTL_TRACKING || s == WT_CTL_STOPPING || s == WT_CTL_QUICK_STOP;
}

#define CASE_FAIL(...)                                                                                       \
    do {                                                                                                     \
        char m_[256];                                                                                        \
        snprintf(m_, sizeof m_, __VA_ARGS__);                                                                \
        fail_msg("%s failing %s in %s: %s", persistent ? "always" : "once", OP_NAME[op], S_NAME[s], m_);    \
    } while (0)

/* The documented reactions (wt_ctl.h "HAL failures"). */
static void check_case(state_case s, wt_fake_op op, int persistent)
{
    from_snapshot(&RUN, &SNAP[s]);
    from_snapshot(&REF, &SNAP[s]);
    const wt_ctl_state_id st0 = RUN.c.state;
    const uint32_t err0 = RUN.c.st.hal_errors;
    const int N = 400; /* cycles watched */
    RUN.f.fail[op] = persistent ? -1 : 1;
    int diverged_at = -1, fault_at = -1, safe_from = -1, reason_at = -1;
    for (int i = 0; i < N; ++i) {
        cycle(&RUN);
        cycle(&REF);
        if (diverged_at < 0 && !same(&RUN, &REF)) diverged_at = i;
        if (reason_at < 0 && RUN.c.st.reason != SNAP[s].c.st.reason) reason_at = i;
        if (fault_at < 0 && RUN.c.state == WT_CTL_FAULT && st0 != WT_CTL_FAULT) fault_at = i;
        if (safe_from < 0 && RUN.c.state == WT_CTL_FAULT && safe(&RUN)) safe_from = i;
        if (RUN.c.state == WT_CTL_FAULT) assert_true(RUN.c.out.arc_on == 0); /* (what it asks the drives for) */
    }
    const int calls = RUN.f.calls[op] - REF.f.calls[op]; /* (the same calls) */
    (void)calls;
    const uint32_t errs = RUN.c.st.hal_errors - err0;
    const int T_watchdog = (int)(RUN.cfg.sensor_timeout_s / RUN.cfg.period_s + 0.5f);
    const int T_heartbeat = (int)(RUN.cfg.heartbeat_timeout_s / RUN.cfg.period_s + 0.5f);
    const int n_deadline = RUN.cfg.deadline_n;
    switch (op) {
    case FH_NOW:
    case FH_WALL:
    case FH_STATUS:
    case FH_TELEMETRY:
        /* no effect on the control: the clocks' fallback (last good + T)
         * is the time the failed clock would have given */
        if (diverged_at >= 0) CASE_FAIL("diverged from the reference at cycle %d", diverged_at);
        if (op == FH_STATUS) {
            if (errs < 1u) CASE_FAIL("not counted");
        } else if (errs != (persistent ? (uint32_t)N : 1u)) {
            CASE_FAIL("hal_errors +%u", errs);
        }
        break;
    case FH_PERF:
        /* an unmeasured cycle counts as an overrun: deadline_n in a row
         * latch DEADLINE (a moving arm first stops) */
        if (!persistent) {
            if (diverged_at >= 0) CASE_FAIL("one failure changed the control at cycle %d", diverged_at);
            if (RUN.c.st.overruns - REF.c.st.overruns != 1) CASE_FAIL("not counted as an overrun");
        } else if (st0 == WT_CTL_FAULT) {
            if (RUN.c.state != WT_CTL_FAULT) CASE_FAIL("left FAULT");
        } else {
            if (RUN.c.st.reason != WT_R_DEADLINE) CASE_FAIL("reason %s", wt_ctl_reason_str(RUN.c.st.reason));
            if (fault_at < 0) CASE_FAIL("never FAULT");
            if (!moving(st0) && fault_at != n_deadline - 1) CASE_FAIL("FAULT at %d", fault_at);
            if (reason_at != n_deadline - 1) CASE_FAIL("reacted at cycle %d, not %d", reason_at, n_deadline - 1);
            if (st0 != WT_CTL_QUICK_STOP && diverged_at != n_deadline - 1) CASE_FAIL("outputs changed at %d", diverged_at);
        }
        break;
    case FH_READ:
        /* a missing sample: the observer coasts on the model; the sensor
         * watchdog (not in DISABLED) latches FAULT after sensor_timeout_s */
        if (errs != (persistent ? (uint32_t)N : 1u)) CASE_FAIL("hal_errors +%u", errs);
        if (!persistent) {
            if (RUN.c.state == WT_CTL_FAULT && st0 != WT_CTL_FAULT) CASE_FAIL("one missing sample latched FAULT");
            if (RUN.c.state != REF.c.state) CASE_FAIL("state %s, reference %s", wt_ctl_state_str(RUN.c.state),
                                                      wt_ctl_state_str(REF.c.state));
        } else if (st0 == WT_CTL_DISABLED) {
            if (RUN.c.state != WT_CTL_DISABLED) CASE_FAIL("left DISABLED");
        } else if (st0 == WT_CTL_FAULT) {
            if (RUN.c.state != WT_CTL_FAULT) CASE_FAIL("left FAULT");
        } else {
            if (RUN.c.st.reason != WT_R_SENSOR_TIMEOUT) CASE_FAIL("reason %s", wt_ctl_reason_str(RUN.c.st.reason));
            if (!(fault_at >= T_watchdog - 1 && fault_at <= T_watchdog + 1)) CASE_FAIL("FAULT at %d", fault_at);
            if (safe_from != fault_at) CASE_FAIL("safe at %d", safe_from);
        }
        break;
    case FH_WRITE:
        /* the outputs cannot be trusted: FAULT at once (0 V and brakes
         * asked for in every following write) */
        if (st0 == WT_CTL_FAULT) {
            if (RUN.c.state != WT_CTL_FAULT || RUN.c.st.reason != SNAP[s].c.st.reason)
                CASE_FAIL("FAULT's reason overwritten");
        } else {
            if (fault_at != 0) CASE_FAIL("FAULT at %d", fault_at);
            if (RUN.c.st.reason != WT_R_HAL) CASE_FAIL("reason %s", wt_ctl_reason_str(RUN.c.st.reason));
            /* once: the next write succeeds and is safe */
            if (!persistent && !safe(&RUN)) CASE_FAIL("outputs not safe");
        }
        break;
    case FH_POLL:
        /* no command this cycle; for good: the heartbeat watchdog (on here,
         * 50 ms; not in DISABLED and FAULT) */
        if (errs != (persistent ? (uint32_t)N : 1u)) CASE_FAIL("hal_errors +%u", errs);
        if (!persistent) {
            if (RUN.c.state != REF.c.state) CASE_FAIL("state changed");
        } else if (st0 == WT_CTL_DISABLED || st0 == WT_CTL_FAULT) {
            if (RUN.c.state != st0) CASE_FAIL("state changed to %s", wt_ctl_state_str(RUN.c.state));
        } else {
            if (RUN.c.st.reason != WT_R_HEARTBEAT_TIMEOUT) CASE_FAIL("reason %s", wt_ctl_reason_str(RUN.c.st.reason));
            /* the last heartbeat came at most HB_EVERY cycles before */
            if (!(fault_at >= T_heartbeat - HB_EVERY - 1)) CASE_FAIL("FAULT at %d", fault_at);
            if (!moving(st0) && !(fault_at <= T_heartbeat + 1)) CASE_FAIL("FAULT at %d", fault_at);
        }
        break;
    case FH_OP_COUNT: break;
    }
    /* whatever happened: a FAULT is safe from its first cycle on */
    if (fault_at >= 0 && op != FH_WRITE && safe_from != fault_at)
        CASE_FAIL("FAULT at %d, safe outputs from %d", fault_at, safe_from);
    if (fault_at >= 0 && op == FH_WRITE && !persistent && !(safe_from >= 0 && safe_from <= fault_at + 1))
        CASE_FAIL("FAULT at %d (the failed write), safe outputs from %d", fault_at, safe_from);
    if (op == FH_WRITE && persistent) {
        /* nothing reaches the drives; what the controller asks for is safe */
        if (!(RUN.c.out.brake == (1u << RUN.d.robot.n) - 1u && !RUN.c.out.arc_on)) CASE_FAIL("asks for unsafe outputs");
    }
}

static void test_hal_fault_matrix(void **state)
{
    (void)state;
    build_snapshots();
    int cases = 0;
    for (int s = 0; s < S_COUNT; ++s)
        for (int op = 0; op < FH_OP_COUNT; ++op)
            for (int p = 0; p < 2; ++p) {
                check_case((state_case)s, (wt_fake_op)op, p);
                ++cases;
            }
    printf("HAL fault matrix: %d cases (%d states x %d operations x once/always) as documented\n", cases, S_COUNT,
           FH_OP_COUNT);
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_hal_fault_matrix) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
