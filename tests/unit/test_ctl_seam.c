/* Seam tracking in the controller (firmware/wt_ctl_seam.c, wt_corr.h) in
 * closed loop: wt_ctl + hal/sim + the ODE arm + the simulated laser scanner
 * on an actual part that is off the program (tests/support/wt_loop.h). The
 * error is measured against the ACTUAL seam (the simulator's truth):
 *   - tracked: the ur5 on a 2 mm / 1° displaced fillet within 0.1 mm RMS,
 *     0.3 mm max after the start ramp, the correction = the fit-up;
 *   - the seam sensor falls silent during the weld: its watchdog latches
 *     SEAM_SENSOR_TIMEOUT (a quick stop first, then FAULT);
 *   - no valid feature over lost_after of seam: SEAM_LOST (aborted);
 *   - no joint in view at the start: SEAM_NOT_FOUND, the arc never on;
 *   - a tracked job on a HAL without a seam sensor: the watchdog, never a
 *     blind weld. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "seamtrack.h"
#include "wt_laser.h"
#include "wt_loop.h"

#define LINE "line A=0,0,0 B=0.06,0,0"

typedef struct {
    wt_loop L;
    wt_seamtrack_spec sp;
    wt_seamtrack_sim *st;
    hal_sim_seam seam;
} rig;

static rig R; /* large (the loop, the sensor's scratch): static */

static void rig_open(const char *sensor, const char *part, int attach)
{
    memset(&R, 0, sizeof R);
    const wt_loop_job j = { "ur5", LINE, "work=45", 0.02, 0 };
    char err[1024];
    if (wt_loop_init(&R.L, &j, err, sizeof err)) fail_msg("loop: %s", err);
    if (wt_seamtrack_setup(&R.L.d, &R.L.hj, sensor, part, &R.sp, err, sizeof err)) fail_msg("setup: %s", err);
    R.L.hj.job.seamtrack.seek_speed_m_s = 0.05f; /* a quicker search: a shorter test */
    if (wt_seamtrack_sim_open(&R.sp, &R.L.hj, R.L.sim, &R.st, err, sizeof err)) fail_msg("sim: %s", err);
    if (attach) assert_int_equal(hal_sim_attach_seam(&R.L.hs, &R.seam, wt_seamtrack_sim_laser(R.st), &R.sp.feat), 0);
}

static void rig_close(void)
{
    wt_seamtrack_sim_close(R.st);
    wt_loop_free(&R.L);
}

/* One cycle, measured against the actual seam. */
static void cycle(void)
{
    assert_int_equal(wt_loop_cycle(&R.L), 0);
    wt_run_rec rec;
    memset(&rec, 0, sizeof rec);
    rec.tm = *wt_ctl_get_telemetry(&R.L.c);
    wt_loop_tcp_true(&R.L, rec.p_true);
    wt_seamtrack_sim_measure(R.st, &rec);
}

/* Enable, start, and run until the controller rests (READY, FAULT) or max cycles. */
static int run(int max_cycles, double silence_at_s)
{
    int started = 0, welded = 0;
    for (int i = 0; i < max_cycles; ++i) {
        if (R.L.c.state == WT_CTL_DISABLED && R.L.c.have_sensor && !started) wt_loop_push(&R.L, HAL_CMD_ENABLE);
        if (R.L.c.state == WT_CTL_READY && !started) {
            wt_loop_push(&R.L, HAL_CMD_START);
            started = 1;
        }
        cycle();
        if (R.L.c.phase == WT_PH_WELD) welded = 1;
        if (silence_at_s > 0 && welded && R.L.c.t_s - R.L.c.t_weld_s > silence_at_s)
            wt_laser_set_silent(wt_seamtrack_sim_laser(R.st), 1);
        if (started && i > 10 && (R.L.c.state == WT_CTL_READY || R.L.c.state == WT_CTL_FAULT)) break;
    }
    return welded;
}

static void test_tracked(void **state)
{
    (void)state;
    rig_open("laser lookahead=0.02", "offset=0,0.002,0 rot=0,0,1", 1);
    assert_true(run(20000, 0));
    const wt_ctl_status *cs = wt_ctl_get_status(&R.L.c);
    assert_int_equal(cs->state, WT_CTL_READY);
    assert_int_equal(cs->reason, WT_R_NONE);
    wt_run_summary sum;
    wt_run_summary_init(&sum);
    wt_seamtrack_sim_summary(R.st, cs, &sum);
    const double want = 0.002 + 0.06 * sin(1.0 * M_PI / 180); /* the fit-up at the end */
    print_message("tracked: seam error RMS %.4f mm, max %.4f mm; correction %.4f mm (fit-up at the end %.4f); "
                  "%g profiles, %g features\n",
                  sum.seam_err_rms_m * 1e3, sum.seam_err_max_m * 1e3, sum.correction_max_m * 1e3, want * 1e3,
                  sum.sensor_profiles, sum.sensor_features);
    assert_true(sum.seam_err_rms_m <= 1e-4 && sum.seam_err_max_m <= 3e-4);
    assert_true(fabs(sum.correction_max_m - want) < 2e-4);
    assert_true(sum.sensor_features > 100 && sum.sensor_dropped == 0);
    rig_close();
}

static void test_silent_sensor(void **state)
{
    (void)state;
    rig_open("laser lookahead=0.02", "offset=0,0.002,0", 1);
    assert_true(run(20000, 0.5));
    const wt_ctl_status *cs = wt_ctl_get_status(&R.L.c);
    assert_int_equal(cs->state, WT_CTL_FAULT);
    assert_int_equal(cs->reason, WT_R_SEAM_SENSOR_TIMEOUT);
    assert_true(wt_ctl_reason_is_fault(WT_R_SEAM_SENSOR_TIMEOUT));
    assert_true(cs->reason_value > R.L.hj.job.seamtrack.watchdog_s); /* the silence it saw */
    assert_int_equal(cs->arc_on, 0);
    rig_close();
}

static void test_lost_seam(void **state)
{
    (void)state;
    rig_open("laser lookahead=0.02 lost_after=0.005", "offset=0,0.002,0", 1);
    int welded = 0;
    for (int i = 0; i < 20000; ++i) {
        if (R.L.c.state == WT_CTL_DISABLED && R.L.c.have_sensor && i < 100) wt_loop_push(&R.L, HAL_CMD_ENABLE);
        if (R.L.c.state == WT_CTL_READY && !welded && i < 200) wt_loop_push(&R.L, HAL_CMD_START);
        cycle();
        if (R.L.c.phase == WT_PH_WELD && !welded) {
            welded = 1;
            R.L.c.trk.cfg.min_quality = 0.999f; /* from here no feature is good enough: the joint is "gone" */
        }
        if (welded && R.L.c.state == WT_CTL_READY) break;
    }
    const wt_ctl_status *cs = wt_ctl_get_status(&R.L.c);
    assert_true(welded);
    assert_int_equal(cs->reason, WT_R_SEAM_LOST);
    assert_true(cs->reason_value > 0.005f && cs->reason_value < 0.008f); /* just past lost_after */
    assert_true(cs->seam_rejected > 0);
    rig_close();
}

static void test_not_found(void **state)
{
    (void)state;
    rig_open("laser lookahead=0.02 fov=0.004", "offset=0,0.004,0", 1);
    assert_false(run(20000, 0)); /* never welds */
    const wt_ctl_status *cs = wt_ctl_get_status(&R.L.c);
    assert_int_equal(cs->state, WT_CTL_READY);
    assert_int_equal(cs->reason, WT_R_SEAM_NOT_FOUND);
    assert_int_equal(cs->seam_features, 0);
    assert_true(cs->seam_rejected > 0);
    rig_close();
}

static void test_no_sensor_op(void **state)
{
    (void)state;
    rig_open("laser lookahead=0.02", "offset=0,0.002,0", 0); /* the job tracks; the HAL has no sensor */
    assert_false(run(20000, 0));
    const wt_ctl_status *cs = wt_ctl_get_status(&R.L.c);
    assert_int_equal(cs->state, WT_CTL_FAULT);
    assert_int_equal(cs->reason, WT_R_SEAM_SENSOR_TIMEOUT);
    assert_int_equal(cs->seam_msgs, 0);
    rig_close();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tracked),   cmocka_unit_test(test_silent_sensor), cmocka_unit_test(test_lost_seam),
        cmocka_unit_test(test_not_found), cmocka_unit_test(test_no_sensor_op),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
