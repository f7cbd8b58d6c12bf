/* The HAL's optional welding-process ops (hal/hal.h write_process /
 * read_process) and the in-process back end's power source (hal/sim:
 * sim/wt_arc.h fed the TRUE torch's CTWD on a part given by a ray cast):
 * -ENOTSUP where absent (a NULL op, hal_sim without a process), the CTWD
 * along the true TCP's axis to a plane placed δ beyond the TCP is c0 + δ,
 * the current settles on the static characteristic there, one measurement
 * per period (-EAGAIN in between), touch sensing in search mode, bad
 * setpoints refused. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <string.h>

#include "hal_sim.h"
#include "wt_fakehal.h"
#include "wt_test.h"

typedef struct {
    double q[3], n[3]; /* plane point, outward normal */
} plane_t;

static int ray_plane(void *user, const double o[3], const double d[3], double max_m, double *dist)
{
    const plane_t *p = user;
    double dn = d[0] * p->n[0] + d[1] * p->n[1] + d[2] * p->n[2];
    if (dn >= 0) return 0;
    double l = ((p->q[0] - o[0]) * p->n[0] + (p->q[1] - o[1]) * p->n[1] + (p->q[2] - o[2]) * p->n[2]) / dn;
    if (l < 0 || l > max_m) return 0;
    *dist = l;
    return 1;
}

typedef struct {
    wt_robot_desc d;
    wt_sim *sim;
    hal_sim_ctx hs;
    hal_t hal;
    wt_arc arc;
    hal_sim_proc proc;
    plane_t pl;
} rig_t;

/* A plane perpendicular to the true torch axis, delta beyond the TCP. */
static void rig_init(rig_t *r, double delta)
{
    wt_test_preset("ur5", &r->d);
    char err[256];
    assert_int_equal(wt_sim_create(&r->d, NULL, &r->sim, err, sizeof err), 0);
    assert_int_equal(hal_sim_init(&r->hs, r->sim), 0);
    r->hal = hal_sim_hal(&r->hs);
    wt_sim_truth tr;
    assert_int_equal(wt_sim_truth_get(r->sim, &tr), 0);
    for (int i = 0; i < 3; i++) {
        double z = tr.tcp[4 * i + 2];
        r->pl.q[i] = tr.tcp[4 * i + 3] + delta * z;
        r->pl.n[i] = -z;
    }
    wt_arc_cfg c;
    wt_arc_cfg_default(&c, 8.0 / 60.0, 22.0, 0.015);
    c.ripple_A = 0;
    c.ignite_s = 0;
    assert_int_equal(wt_arc_init(&r->arc, &c, NULL, 0), 0);
}

static void test_absent(void **st)
{
    (void)st;
    hal_t fake = { &wt_fake_ops_min, NULL };
    hal_process_cmd c = { 1, HAL_PROC_WELD, 0.1f, 22.0f };
    hal_process_meas m;
    assert_int_equal(hal_write_process(&fake, &c), -ENOTSUP);
    assert_int_equal(hal_read_process(&fake, &m), -ENOTSUP);
    rig_t r;
    rig_init(&r, 0.0);
    assert_int_equal(hal_write_process(&r.hal, &c), -ENOTSUP); /* no process attached */
    assert_int_equal(hal_read_process(&r.hal, &m), -ENOTSUP);
    assert_int_equal(hal_sim_attach_process(&r.hs, &r.proc, &r.arc, NULL, NULL), -EINVAL);
    wt_sim_destroy(r.sim);
}

static void test_weld_current(void **st)
{
    (void)st;
    const double deltas[2] = { 0.002, -0.003 };
    for (int k = 0; k < 2; k++) {
        rig_t r;
        rig_init(&r, deltas[k]);
        assert_int_equal(hal_sim_attach_process(&r.hs, &r.proc, &r.arc, ray_plane, &r.pl), 0);
        hal_process_meas m;
        assert_int_equal(hal_read_process(&r.hal, &m), -EAGAIN); /* nothing measured yet */
        hal_process_cmd c = { 1, HAL_PROC_WELD, 8.0f / 60.0f, 0.0f }; /* 8 m/min, the job's voltage */
        hal_process_cmd bad = c;
        bad.wfs_m_s = NAN;
        assert_int_equal(hal_write_process(&r.hal, &bad), -EINVAL);
        bad = c;
        bad.mode = 7;
        assert_int_equal(hal_write_process(&r.hal, &bad), -EINVAL);
        uint32_t last_seq = 0;
        for (int i = 0; i < 300; i++) {
            assert_int_equal(hal_write_process(&r.hal, &c), 0);
            assert_true(r.hal.ops->wait_period(r.hal.ctx) >= 0);
            assert_int_equal(hal_read_process(&r.hal, &m), 0);
            assert_int_equal(hal_read_process(&r.hal, &m) == -EAGAIN, 1); /* one per period */
            if (i > 0) assert_int_equal(r.proc.meas.seq, last_seq + 1);
            last_seq = r.proc.meas.seq;
        }
        /* the brakes hold the arm: the CTWD is c0 + δ to the plane (the TCP
         * sags by micrometres at most) */
        assert_true(fabs(r.proc.ctwd_m - (0.015 + deltas[k])) < 1e-5);
        assert_true(m.arc);
        double is = wt_arc_static_A(&r.arc.cfg, 8.0f / 60.0f, r.proc.ctwd_m);
        assert_true(fabs(m.current_A - is) < 1e-3); /* 300 ms = 20 τ: settled */
        assert_true(fabs(is - (248.0 - 7000.0 * deltas[k])) < 1e-3);
        /* arc off: no current in the next period */
        c.mode = HAL_PROC_OFF;
        assert_int_equal(hal_write_process(&r.hal, &c), 0);
        assert_true(r.hal.ops->wait_period(r.hal.ctx) >= 0);
        assert_int_equal(hal_read_process(&r.hal, &m), 0);
        assert_true(m.current_A == 0.0f && !m.arc);
        wt_sim_destroy(r.sim);
    }
}

static void test_touch(void **st)
{
    (void)st;
    const double deltas[2] = { 0.0005, -0.0005 }; /* the wire tip 0.5 mm short of / into the plane */
    for (int k = 0; k < 2; k++) {
        rig_t r;
        rig_init(&r, deltas[k]);
        assert_int_equal(hal_sim_attach_process(&r.hs, &r.proc, &r.arc, ray_plane, &r.pl), 0);
        hal_process_cmd c = { 1, HAL_PROC_SEARCH, 0.0f, 0.0f };
        hal_process_meas m;
        assert_int_equal(hal_write_process(&r.hal, &c), 0);
        assert_true(r.hal.ops->wait_period(r.hal.ctx) >= 0);
        assert_int_equal(hal_read_process(&r.hal, &m), 0);
        assert_int_equal(m.touch, k == 1);
        assert_false(m.arc);
        assert_true(k == 1 ? m.voltage_V == 0.0f : m.voltage_V == 48.0f);
        wt_sim_destroy(r.sim);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_absent),
        cmocka_unit_test(test_weld_current),
        cmocka_unit_test(test_touch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
