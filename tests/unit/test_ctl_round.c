/* The encoder check on a drive path that rounds (firmware/wt_ctl.h,
 * "Supervision": enc_res_u_V, enc_res_i_A), in closed loop with the
 * simulated arm (tests/support/wt_loop.h).
 *
 * A CAN bus carries the voltage command in 5 mV steps and the measured
 * current in 20 mA steps (can/weldtrack.dbc). A slowly varying voltage or
 * current rounds the same way for many periods, so the rounding adds up in
 * the check's leaky sum: the ur5 saddle with its torch at 45 degrees tripped
 * "encoder implausible" on joint 5 (a wrist joint) over CAN FD in the HIL
 * suite. Here the same rounding is applied between the controller and
 * the simulated arm (a HAL wrapper), and:
 *  - exact path, no allowance: the nominal margin (reference);
 *  - rounded path, no allowance: the rounding shows in the residual (the
 *    margin used grows: measured 1.08, a FAULT, as over CAN; asserted > 1.5x
 *    the exact path's 0.17);
 *  - rounded path, the bus's resolution given (hal_can_resolution, as
 *    `weldtrack ctrl --hal can` does): no fault, the margin used stays
 *    below 0.6 of the threshold;
 *  - and the check still catches a 19-count jump in the cycle that reads it;
 *  - the resolutions are the DBC's, a negative one is an invalid config. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal_can.h"
#include "wt_loop.h"

#define WELD_CYCLES 6000 /* of the weld (6 s), then STOP */

typedef struct {
    hal_t inner;
    float res_u_V, res_i_A; /* 0: no rounding */
} round_ctx;

static float round_to(float x, float step) { return step > 0.0f ? step * roundf(x / step) : x; }

static int r_now(void *ctx, uint64_t *t) { const round_ctx *r = ctx; return r->inner.ops->now_ns(r->inner.ctx, t); }
static int r_perf(void *ctx, uint64_t *t) { const round_ctx *r = ctx; return r->inner.ops->perf_ns(r->inner.ctx, t); }
static int r_read(void *ctx, hal_sensors *out)
{
    const round_ctx *r = ctx;
    const int rc = r->inner.ops->read_sensors(r->inner.ctx, out);
    if (rc == 0)
        for (int j = 0; j < out->n; ++j) out->current_A[j] = round_to(out->current_A[j], r->res_i_A);
    return rc;
}
static int r_write(void *ctx, const hal_outputs *o)
{
    const round_ctx *r = ctx;
    hal_outputs q = *o;
    for (int j = 0; j < q.n; ++j) q.u_V[j] = round_to(q.u_V[j], r->res_u_V);
    return r->inner.ops->write_outputs(r->inner.ctx, &q);
}
static int r_poll(void *ctx, hal_command *c) { const round_ctx *r = ctx; return r->inner.ops->poll_command(r->inner.ctx, c); }
static int r_status(void *ctx, const struct wt_ctl_status *s)
{
    const round_ctx *r = ctx;
    return r->inner.ops->publish_status ? r->inner.ops->publish_status(r->inner.ctx, s) : 0;
}
static int r_telem(void *ctx, const struct wt_ctl_telemetry *t)
{
    const round_ctx *r = ctx;
    return r->inner.ops->publish_telemetry ? r->inner.ops->publish_telemetry(r->inner.ctx, t) : 0;
}
static int r_wait(void *ctx) { const round_ctx *r = ctx; return r->inner.ops->wait_period(r->inner.ctx); }
static int r_wall(void *ctx, uint64_t *t)
{
    const round_ctx *r = ctx;
    return r->inner.ops->wall_ns ? r->inner.ops->wall_ns(r->inner.ctx, t) : r->inner.ops->now_ns(r->inner.ctx, t);
}
static const hal_ops round_ops = { .now_ns = r_now,           .perf_ns = r_perf,          .read_sensors = r_read,
                                   .write_outputs = r_write,  .poll_command = r_poll,     .publish_status = r_status,
                                   .publish_telemetry = r_telem, .wait_period = r_wait,   .wall_ns = r_wall };

typedef struct {
    wt_ctl_reason reason;
    int reason_joint;
    float enc_ratio_max;
    int weld_cycles;
    int fault_after_jump; /* cycles from the jump to FAULT, -1 none */
} outcome;

/* The ur5 saddle, torch at 45 degrees; rounding res_*, allowance allow_*;
 * a jump of jump_counts on joint 5 at weld cycle 3000 if jump_counts != 0. */
static outcome run(float res_u, float res_i, float allow_u, float allow_i, int jump_counts)
{
    static wt_loop L;
    static round_ctx R;
    char err[512];
    const wt_loop_job job = { "ur5", "saddle R=0.1 r=0.05 angle=90", "work=45", 0.01, 0 };
    if (wt_loop_init(&L, &job, err, sizeof err) != 0) fail_msg("%s", err);
    L.cfg.enc_res_u_V = allow_u;
    L.cfg.enc_res_i_A = allow_i;
    assert_int_equal(wt_ctl_init(&L.c, &L.d.robot, &L.cfg), WT_OK);
    R.inner = L.hal;
    R.res_u_V = res_u;
    R.res_i_A = res_i;
    L.hal.ops = &round_ops;
    L.hal.ctx = &R;
    outcome o = { WT_R_NONE, -1, 0.0f, 0, -1 };
    int started = 0, jumped_at = -1;
    for (int i = 0; i < 200000; ++i) {
        if (L.c.state == WT_CTL_DISABLED && L.c.have_sensor && !started) wt_loop_push(&L, HAL_CMD_ENABLE);
        if (L.c.state == WT_CTL_READY && !started) {
            wt_loop_push(&L, HAL_CMD_START);
            started = 1;
        } else if (started && L.c.state != WT_CTL_TRACKING && L.c.state != WT_CTL_STOPPING) {
            break;
        }
        assert_int_equal(wt_loop_cycle(&L), 0);
        if (L.c.phase == WT_PH_WELD && L.c.state == WT_CTL_TRACKING) {
            ++o.weld_cycles;
            if (jump_counts && o.weld_cycles == 3000) {
                assert_int_equal(wt_sim_set_encoder_jump(L.sim, 5, jump_counts), 0);
                jumped_at = i;
            }
            if (o.weld_cycles == WELD_CYCLES) wt_loop_push(&L, HAL_CMD_STOP);
        }
        if (jumped_at >= 0 && o.fault_after_jump < 0 && L.c.state == WT_CTL_FAULT) o.fault_after_jump = i - jumped_at;
    }
    o.reason = L.c.st.reason;
    o.reason_joint = L.c.st.reason_joint;
    o.enc_ratio_max = L.c.st.enc_ratio_max;
    wt_loop_free(&L);
    return o;
}

static void test_resolution_is_the_dbc(void **state)
{
    (void)state;
    float u = 0.0f, i = 0.0f;
    assert_int_equal(hal_can_resolution(6, &u, &i), 0);
    assert_float_equal(u, 0.005f, 1e-9f);
    assert_float_equal(i, 0.02f, 1e-9f);
    assert_int_equal(hal_can_resolution(3, &u, &i), 0);
    assert_float_equal(u, 0.005f, 1e-9f);
    assert_int_equal(hal_can_resolution(7, &u, &i), -EINVAL);
    assert_int_equal(hal_can_resolution(0, &u, &i), -EINVAL);
    /* a negative resolution is an invalid configuration */
    static wt_loop L;
    char err[256];
    const wt_loop_job job = { "rtt", "line A=-0.02,0,0 B=0.02,0,0", NULL, 0.01, 0 };
    if (wt_loop_init(&L, &job, err, sizeof err) != 0) fail_msg("%s", err);
    L.cfg.enc_res_u_V = -0.005f;
    assert_int_not_equal(wt_ctl_init(&L.c, &L.d.robot, &L.cfg), WT_OK);
    L.cfg.enc_res_u_V = 0.0f;
    L.cfg.enc_res_i_A = NAN;
    assert_int_not_equal(wt_ctl_init(&L.c, &L.d.robot, &L.cfg), WT_OK);
    wt_loop_free(&L);
}

static void test_rounding_path(void **state)
{
    (void)state;
    float bu = 0.0f, bi = 0.0f;
    assert_int_equal(hal_can_resolution(6, &bu, &bi), 0);
    const outcome exact = run(0.0f, 0.0f, 0.0f, 0.0f, 0);
    const outcome blind = run(bu, bi, 0.0f, 0.0f, 0);
    const outcome aware = run(bu, bi, bu, bi, 0);
    printf("ur5 saddle, torch 45 deg, %d weld cycles: encoder check at %.2f of its threshold (exact path), "
           "%.2f (rounded %.3f V / %.3f A, no allowance: %s), %.2f (rounded, the bus's resolution allowed for)\n",
           WELD_CYCLES, (double)exact.enc_ratio_max, (double)blind.enc_ratio_max, (double)bu, (double)bi,
           wt_ctl_reason_str(blind.reason), (double)aware.enc_ratio_max);
    assert_int_equal(exact.reason, WT_R_STOP_CMD);
    assert_int_equal(exact.weld_cycles, WELD_CYCLES);
    assert_true(exact.enc_ratio_max < 0.5f);
    /* the rounding enters the residual */
    assert_true(blind.enc_ratio_max > 1.5f * exact.enc_ratio_max);
    /* allowed for: the weld goes on with margin */
    assert_int_equal(aware.reason, WT_R_STOP_CMD);
    assert_int_equal(aware.weld_cycles, WELD_CYCLES);
    assert_true(aware.enc_ratio_max < 0.6f);
}

static void test_jump_still_caught(void **state)
{
    (void)state;
    float bu = 0.0f, bi = 0.0f;
    assert_int_equal(hal_can_resolution(6, &bu, &bi), 0);
    const outcome ref = run(0.0f, 0.0f, 0.0f, 0.0f, 19);
    const outcome o = run(bu, bi, bu, bi, 19);
    printf("a 19-count jump on joint 5 in the weld: exact path -> %s (joint %d) %d cycles after it is set; "
           "rounded path with the allowance -> %s (joint %d) %d cycles\n",
           wt_ctl_reason_str(ref.reason), ref.reason_joint, ref.fault_after_jump, wt_ctl_reason_str(o.reason),
           o.reason_joint, o.fault_after_jump);
    /* set after a cycle: the next cycle reads the sample taken before it, the one after reads the jump */
    assert_int_equal(ref.reason, WT_R_ENCODER);
    assert_int_equal(ref.fault_after_jump, 2);
    assert_int_equal(o.reason, WT_R_ENCODER);
    assert_int_equal(o.reason_joint, 5);
    assert_int_equal(o.fault_after_jump, ref.fault_after_jump); /* in the cycle that reads it, as on the exact path */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resolution_is_the_dbc),
        cmocka_unit_test(test_rounding_path),
        cmocka_unit_test(test_jump_still_caught),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
