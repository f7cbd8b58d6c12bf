/* The DC-motor voltage law against a double-precision evaluation of the same
 * formula, its saturation, and bad input. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>

#include "wt_drive.h"
#include "wt_test.h"

static double ref_u(const wt_drive_cfg *c, double tau, double qd)
{
    double s = c->qd_band > 0 ? qd / c->qd_band : (qd > 0 ? 1 : qd < 0 ? -1 : 0);
    if (s > 1) s = 1;
    if (s < -1) s = -1;
    const double u = (double)c->R_ohm / ((double)c->gear * c->kM_Nm_per_A) * (tau + c->kv * qd + c->coulomb * s) +
                     (double)c->gear * c->kw_V_s_per_rad * qd;
    return fmax(-c->supply_V, fmin(c->supply_V, u));
}

static void test_against_double(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 42);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot *r = &d.robot;
        wt_drive_cfg cfg[6];
        for (int i = 0; i < r->n; ++i)
            assert_int_equal(wt_drive_cfg_from_motor(&r->j[i].motor, 0.01f, &cfg[i]), WT_OK);
        for (int k = 0; k < 2000; ++k) {
            float tau[6], qd[6], u[6];
            uint8_t sat[6];
            for (int i = 0; i < r->n; ++i) {
                const double tmax = cfg[i].supply_V * cfg[i].gear * cfg[i].kM_Nm_per_A / cfg[i].R_ohm;
                tau[i] = (float)wt_rng_uniform(&g, -1.3 * tmax, 1.3 * tmax);
                qd[i] = (float)wt_rng_uniform(&g, -r->j[i].qd_max, r->j[i].qd_max);
            }
            assert_int_equal(wt_drive_voltage_f32(cfg, r->n, tau, qd, u, sat), WT_OK);
            for (int i = 0; i < r->n; ++i) {
                const double want = ref_u(&cfg[i], tau[i], qd[i]);
                if (fabs(u[i] - want) > 1e-5 * cfg[i].supply_V) fail_msg("%s j%d: %g vs %g", d.name, i, u[i], want);
                assert_true(fabsf(u[i]) <= cfg[i].supply_V);
                assert_int_equal(sat[i], fabs(want) >= cfg[i].supply_V ? 1 : 0);
            }
        }
    }
}

static void test_continuity_and_bad_input(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_drive_cfg c;
    assert_int_equal(wt_drive_cfg_from_motor(&d.robot.j[0].motor, 0.02f, &c), WT_OK);
    /* continuous through zero speed: tiny speed change, tiny voltage change */
    float tau = 1.0f, u1, u2, qd1 = -1e-5f, qd2 = 1e-5f;
    assert_int_equal(wt_drive_voltage_f32(&c, 1, &tau, &qd1, &u1, NULL), WT_OK);
    assert_int_equal(wt_drive_voltage_f32(&c, 1, &tau, &qd2, &u2, NULL), WT_OK);
    assert_true(fabsf(u1 - u2) < 1e-3f);
    /* NaN: every output zeroed and flagged */
    float t3[3] = { 1, NAN, 1 }, q3[3] = { 0, 0, 0 }, u3[3] = { 9, 9, 9 };
    uint8_t s3[3];
    wt_drive_cfg c3[3] = { c, c, c };
    assert_int_equal(wt_drive_voltage_f32(c3, 3, t3, q3, u3, s3), WT_E_NONFINITE);
    for (int i = 0; i < 3; ++i) { assert_true(u3[i] == 0.0f); assert_int_equal(s3[i], 1); }
    /* a huge finite torque saturates, never overflows */
    float big = 3e38f, ub;
    uint8_t sb;
    assert_int_equal(wt_drive_voltage_f32(&c, 1, &big, &q3[0], &ub, &sb), WT_OK);
    assert_true(ub == c.supply_V && sb == 1);
    /* no motor */
    wt_motor none = { 0 };
    assert_int_equal(wt_drive_cfg_from_motor(&none, 0.0f, &c), WT_E_ARG);
    assert_int_equal(wt_drive_voltage_f32(&c, 1, &tau, &qd1, &u1, NULL), WT_E_ARG);
    assert_int_equal(wt_drive_voltage_f32(c3, 7, t3, q3, u3, s3), WT_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_double),
        cmocka_unit_test(test_continuity_and_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
