/* Encoder decoding and the velocity observer against exact kinematics. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>

#include "wt_obs.h"
#include "wt_test.h"

/* Decoding is the inverse of the simulator's floor() to within ½ count. */
static void test_decode(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 3);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot *r = &d.robot;
        for (int j = 0; j < r->n; ++j) {
            const double lsb = 2 * M_PI / (r->j[j].motor.encoder_cpr * fabs(r->j[j].motor.gear));
            for (int k = 0; k < 1000; ++k) {
                const double q = wt_rng_uniform(&g, r->j[j].q_min, r->j[j].q_max);
                const int32_t c = wt_q_to_enc(r, j, q);
                float qd = 0.0f; /* (the inline decoder writes it only on success) */
                assert_int_equal(wt_enc_to_q_f32(r, j, c, &qd), WT_OK);
                /* ½ count of quantisation plus float rounding of |q| */
                const double tol = 0.5 * lsb + 2.0 * fabs(q) * 1.2e-7;
                if (fabs(qd - q) > tol) fail_msg("%s j%d q=%g decoded %g (lsb %g)", d.name, j, q, qd, lsb);
            }
        }
    }
}

/* A quantised constant-acceleration motion (0.5 rad/s² for 2 s on rtt's
 * axis 1, 40 Hz observer). With the true acceleration fed forward the model
 * is exact and only quantisation remains: after 5 time constants the
 * velocity error must be below 2 % of the peak speed and the position error
 * below 1 count. Without feed-forward the α-β filter (a constant-velocity
 * model) lags a constant acceleration by a fixed amount: in the continuous
 * limit the position lag is a/ω² and the velocity lag 2a/ω; we require
 * the measured lags to stay within 3a/ω² (+1 count) and 3a/ω. */
static void test_observer_tracks(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    const wt_robot *r = &d.robot;
    const double T = 1e-3, a = 0.5; /* rad/s² on joint 1 */
    const double lsb = 2 * M_PI / (r->j[0].motor.encoder_cpr * r->j[0].motor.gear);
    for (int ff = 0; ff < 2; ++ff) {
        wt_obs_cfg cfg = { 40.0f };
        wt_obs_state s;
        wt_obs_reset(&s);
        double worst_v = 0, worst_q = 0;
        for (int k = 0; k <= 2000; ++k) {
            const double t = k * T, q = 0.1 + 0.5 * a * t * t, v = a * t;
            float qm;
            wt_enc_to_q_f32(r, 0, wt_q_to_enc(r, 0, q), &qm);
            const float af = (float)a;
            assert_int_equal(wt_obs_step_f32(&cfg, &s, 1, &qm, ff ? &af : NULL, (float)T), WT_OK);
            if (t > 5.0 / (2 * M_PI * 40.0)) {
                if (fabs(s.qd[0] - v) > worst_v) worst_v = fabs(s.qd[0] - v);
                if (fabs(s.q[0] - q) > worst_q) worst_q = fabs(s.q[0] - q);
            }
        }
        const double vpeak = a * 2.0, w = 2 * M_PI * 40.0;
        if (ff) {
            if (worst_v > 0.02 * vpeak) fail_msg("ff: velocity error %g", worst_v);
            if (worst_q > lsb) fail_msg("ff: position error %g > 1 count %g", worst_q, lsb);
        } else {
            if (worst_q > 3 * a / (w * w) + lsb) fail_msg("no ff: position lag %g", worst_q);
            if (worst_v > 3 * a / w) fail_msg("no ff: velocity lag %g", worst_v);
        }
    }
}

static void test_bad(void **state)
{
    (void)state;
    wt_obs_cfg cfg = { 40.0f };
    wt_obs_state s;
    wt_obs_reset(&s);
    float q[2] = { 0, NAN };
    assert_int_equal(wt_obs_step_f32(&cfg, &s, 2, q, NULL, 1e-3f), WT_E_NONFINITE);
    q[1] = 0;
    assert_int_equal(wt_obs_step_f32(&cfg, &s, 2, q, NULL, 0.0f), WT_E_ARG);
    cfg.bandwidth_hz = 600.0f; /* above Nyquist at 1 kHz */
    assert_int_equal(wt_obs_step_f32(&cfg, &s, 2, q, NULL, 1e-3f), WT_E_ARG);
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    d.robot.j[0].motor.encoder_cpr = 0;
    float out;
    assert_int_equal(wt_enc_to_q_f32(&d.robot, 0, 5, &out), WT_E_ARG);
    assert_int_equal(wt_enc_to_q_f32(&d.robot, 3, 5, &out), WT_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_decode),
        cmocka_unit_test(test_observer_tracks),
        cmocka_unit_test(test_bad),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
