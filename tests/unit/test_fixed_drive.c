/* The fixed-point voltage law (wt_drive_voltage_q31) against a double
 * evaluation of u = R/(k·kM)·(τ + kv·q̇ + τc·sat(q̇/band)) + k·kω·q̇ written
 * here, at the dequantised inputs: error <= 1 mV over the whole Q31 input
 * range of every motor of every preset, saturation flags as the float law
 * sets them, INT32_MIN/INT32_MAX inputs, bad configs, and the host wiring. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>

#include "ikfixed.h"
#include "wt_drive.h"
#include "wt_test.h"

/* 1 mV: the brief's bound. Expected: ~1e-7 relative from the constants
 * computed in float (< 10 µV at 48 V) plus 2 LSB (6e-8 V) of rounding. */
#define U_TOL_V 1e-3

/* unclamped law in double */
static double ref_u_raw(const wt_drive_cfg *c, double tau, double qd)
{
    double s = c->qd_band > 0 ? qd / c->qd_band : (qd > 0 ? 1 : qd < 0 ? -1 : 0);
    if (s > 1) s = 1;
    if (s < -1) s = -1;
    const double a = (double)c->R_ohm / ((double)c->gear * c->kM_Nm_per_A);
    return a * (tau + (double)c->kv * qd + (double)c->coulomb * s) + (double)c->gear * c->kw_V_s_per_rad * qd;
}

typedef struct {
    double worst, worst_inside;
    long n, n_sat, n_inside;
} stats;

static void check_one(const wt_drive_cfg *c, const wt_drive_cfg_q31 *cq, q31_t tq, q31_t vq, stats *s)
{
    q31_t u;
    uint8_t sat = 7;
    assert_int_equal(wt_drive_voltage_q31(cq, 1, &tq, &vq, &u, &sat), WT_OK);
    const double tau = ldexp((double)tq, cq->tau_exp - 31), qd = ldexp((double)vq, cq->qd_exp - 31);
    const double raw = ref_u_raw(c, tau, qd), supply = c->supply_V;
    const double want = fmax(-supply, fmin(supply, raw));
    const double got = ldexp((double)u, cq->u_exp - 31);
    const double e = fabs(got - want);
    if (!(e <= U_TOL_V)) fail_msg("τ %.9g q̇ %.9g: u %.9g V, want %.9g V", tau, qd, got, want);
    assert_true(fabs(got) <= supply);
    /* the flag: set exactly when the law exceeds the supply; within 1 µV of
     * the supply either answer is a correct rounding */
    if (fabs(fabs(raw) - supply) > 1e-6) assert_int_equal(sat, fabs(raw) > supply ? 1 : 0);
    if (e > s->worst) s->worst = e;
    ++s->n;
    if (sat) ++s->n_sat;
    else {
        ++s->n_inside;
        if (e > s->worst_inside) s->worst_inside = e;
    }
}

static void test_against_double(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 4711); /* seed stated: 4711 */
    stats s = { 0 };
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        for (int i = 0; i < d.robot.n; ++i) {
            const wt_motor *m = &d.robot.j[i].motor;
            for (int band = 0; band < 2; ++band) {
                wt_drive_cfg c;
                assert_int_equal(wt_drive_cfg_from_motor(m, band ? 0.01f : 0.0f, &c), WT_OK);
                wt_drive_cfg_q31 cq;
                assert_int_equal(wt_drive_cfg_q31_init(&c, &cq), WT_OK);
                const double tstall = c.supply_V * fabs(c.gear) * c.kM_Nm_per_A / c.R_ohm;
                const double qd0 = c.supply_V / (fabs(c.gear) * c.kw_V_s_per_rad);
                /* the formats hold twice the stall torque and the no-load speed */
                assert_true(ldexp(1.0, cq.tau_exp) >= 2 * tstall && ldexp(1.0, cq.tau_exp - 1) < 2 * tstall);
                assert_true(ldexp(1.0, cq.qd_exp) >= 2 * qd0 && ldexp(1.0, cq.u_exp) > c.supply_V);
                for (int k = 0; k < 4000; ++k) {
                    q31_t tq, vq;
                    if (k % 2) { /* the whole Q31 range */
                        tq = (q31_t)(uint32_t)wt_rng_u64(&g);
                        vq = (q31_t)(uint32_t)wt_rng_u64(&g);
                    } else { /* where the law does not saturate, and through the Coulomb ramp */
                        assert_int_equal(wt_ikfixed_to_q31(wt_rng_uniform(&g, -1.2 * tstall, 1.2 * tstall), cq.tau_exp, &tq), WT_OK);
                        const double v = k % 4 ? wt_rng_uniform(&g, -0.05, 0.05) : wt_rng_uniform(&g, -d.robot.j[i].qd_max, d.robot.j[i].qd_max);
                        assert_int_equal(wt_ikfixed_to_q31(v, cq.qd_exp, &vq), WT_OK);
                    }
                    check_one(&c, &cq, tq, vq, &s);
                }
                const q31_t ext[] = { INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX };
                for (unsigned a = 0; a < 7; ++a)
                    for (unsigned b = 0; b < 7; ++b) check_one(&c, &cq, ext[a], ext[b], &s);
            }
        }
    }
    print_message("voltage q31: %ld evaluations (%ld saturated): worst error %.3g V (%.3g V where not saturated)\n",
                  s.n, s.n_sat, s.worst, s.worst_inside);
    assert_true(s.n_inside > 10000); /* the unsaturated region was exercised */
}

/* the q31 and f32 kernels agree, joint vectors of the rtt preset */
static void test_against_f32(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_drive_cfg c[3];
    wt_drive_cfg_q31 cq[3];
    for (int i = 0; i < 3; ++i) {
        assert_int_equal(wt_drive_cfg_from_motor(&d.robot.j[i].motor, 0.02f, &c[i]), WT_OK);
        assert_int_equal(wt_drive_cfg_q31_init(&c[i], &cq[i]), WT_OK);
    }
    wt_rng g;
    wt_rng_seed(&g, 77); /* seed stated: 77 */
    double worst = 0;
    for (int k = 0; k < 5000; ++k) {
        float tau[3], qd[3], uf[3];
        q31_t tq[3], vq[3], uq[3];
        uint8_t sf[3], sq[3];
        for (int i = 0; i < 3; ++i) {
            const double ts = c[i].supply_V * c[i].gear * c[i].kM_Nm_per_A / c[i].R_ohm;
            tau[i] = (float)wt_rng_uniform(&g, -1.1 * ts, 1.1 * ts);
            qd[i] = (float)wt_rng_uniform(&g, -d.robot.j[i].qd_max, d.robot.j[i].qd_max);
            assert_int_equal(wt_q31_from_f32(tau[i], cq[i].tau_exp, &tq[i]), WT_OK);
            assert_int_equal(wt_q31_from_f32(qd[i], cq[i].qd_exp, &vq[i]), WT_OK);
        }
        assert_int_equal(wt_drive_voltage_f32(c, 3, tau, qd, uf, sf), WT_OK);
        assert_int_equal(wt_drive_voltage_q31(cq, 3, tq, vq, uq, sq), WT_OK);
        for (int i = 0; i < 3; ++i) {
            const double e = fabs(wt_q31_to_f32(uq[i], cq[i].u_exp) - (double)uf[i]);
            if (e > worst) worst = e;
            assert_true(e <= U_TOL_V);
            if (fabsf(fabsf(uf[i]) - c[i].supply_V) > 1e-4f) assert_int_equal(sf[i], sq[i]);
        }
    }
    print_message("voltage q31 vs f32 kernel: worst %.3g V\n", worst);
}

static void test_bad_input(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_drive_cfg c;
    wt_drive_cfg_q31 cq;
    assert_int_equal(wt_drive_cfg_from_motor(&d.robot.j[0].motor, 0.02f, &c), WT_OK);
    assert_int_equal(wt_drive_cfg_q31_init(&c, &cq), WT_OK);
    q31_t t = 0, v = 0, u;
    assert_int_equal(wt_drive_voltage_q31(NULL, 1, &t, &v, &u, NULL), WT_E_ARG);
    assert_int_equal(wt_drive_voltage_q31(&cq, 0, &t, &v, &u, NULL), WT_E_ARG);
    assert_int_equal(wt_drive_voltage_q31(&cq, 7, &t, &v, &u, NULL), WT_E_ARG);
    assert_int_equal(wt_drive_voltage_q31(&cq, 1, &t, &v, NULL, NULL), WT_E_ARG);
    wt_drive_cfg_q31 bad = cq;
    bad.supply = 0;
    assert_int_equal(wt_drive_voltage_q31(&bad, 1, &t, &v, &u, NULL), WT_E_ARG);
    wt_drive_cfg cb = c;
    cb.R_ohm = 0;
    assert_int_equal(wt_drive_cfg_q31_init(&cb, &cq), WT_E_ARG);
    cb = c;
    cb.gear = NAN;
    assert_int_equal(wt_drive_cfg_q31_init(&cb, &cq), WT_E_ARG);
    assert_int_equal(wt_drive_cfg_q31_init_exp(&c, 41, 0, &cq), WT_E_ARG);
    assert_int_equal(wt_drive_cfg_q31_init_exp(&c, 0, -31, &cq), WT_E_ARG);
    /* explicit formats work and still meet the bound (here τ full scale 8 N·m) */
    assert_int_equal(wt_drive_cfg_q31_init_exp(&c, 3, 2, &cq), WT_OK);
    stats s = { 0 };
    const q31_t tv[] = { INT32_MIN, -1000000, 0, 1000000, INT32_MAX };
    for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 5; ++b) check_one(&c, &cq, tv[a], tv[b], &s);
    /* continuous through zero speed (the Coulomb ramp): 1 LSB of q̇ changes u by ~nothing */
    assert_int_equal(wt_drive_cfg_q31_init(&c, &cq), WT_OK);
    q31_t t1 = 1 << 20, v1 = -1, v2 = 1, u1, u2;
    assert_int_equal(wt_drive_voltage_q31(&cq, 1, &t1, &v1, &u1, NULL), WT_OK);
    assert_int_equal(wt_drive_voltage_q31(&cq, 1, &t1, &v2, &u2, NULL), WT_OK);
    assert_true(fabs(ldexp((double)u2 - u1, cq.u_exp - 31)) < 1e-6);
}

/* host wiring: NaN -> 0 V and flagged (like the float law); agrees with the
 * float law; a joint without motor is refused */
static void test_host_voltage(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rr_planar", &d);
    double tau[2] = { 1.0, NAN }, qd[2] = { 0.1, 0.2 }, u[2] = { 9, 9 };
    uint8_t sat[2] = { 0, 0 };
    assert_int_equal(wt_ikfixed_voltage(&d.robot, 0.01, tau, qd, u, sat), WT_E_NONFINITE);
    assert_true(u[0] == 0.0 && u[1] == 0.0 && sat[0] == 1 && sat[1] == 1);
    tau[1] = -2.0;
    qd[0] = INFINITY;
    assert_int_equal(wt_ikfixed_voltage(&d.robot, 0.01, tau, qd, u, sat), WT_E_NONFINITE);
    qd[0] = 0.1;
    assert_int_equal(wt_ikfixed_voltage(&d.robot, 0.01, tau, qd, u, sat), WT_OK);
    wt_drive_cfg c[2];
    float tf[2] = { 1.0f, -2.0f }, qf[2] = { 0.1f, 0.2f }, uf[2];
    for (int i = 0; i < 2; ++i) assert_int_equal(wt_drive_cfg_from_motor(&d.robot.j[i].motor, 0.01f, &c[i]), WT_OK);
    assert_int_equal(wt_drive_voltage_f32(c, 2, tf, qf, uf, NULL), WT_OK);
    for (int i = 0; i < 2; ++i) assert_true(fabs(u[i] - uf[i]) <= U_TOL_V);
    /* huge τ: clamped to the format, saturates, flagged */
    tau[0] = 1e9;
    assert_int_equal(wt_ikfixed_voltage(&d.robot, 0.01, tau, qd, u, sat), WT_OK);
    assert_true(u[0] == d.robot.j[0].motor.supply_V && sat[0] == 1);
    d.robot.j[1].motor.gear = 0; /* no motor */
    assert_int_equal(wt_ikfixed_voltage(&d.robot, 0.01, tau, qd, u, sat), WT_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_double),
        cmocka_unit_test(test_against_f32),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_host_voltage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
