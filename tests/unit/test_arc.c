/* The GMAW CV power-source model (sim/wt_arc.h) against its analytic
 * response: the static characteristic's slope (finite differences of
 * steady states), the first-order step response I(t) = I_a + (I_b − I_a)
 * (1 − e^(−t/τ)), the ripple's σ and bias, the strike / ignition / lost-arc
 * states, touch sensing in search mode, and bad parameters named. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "wt_arc.h"

#define DT 1e-3

static void cfg_quiet(wt_arc_cfg *c)
{
    wt_arc_cfg_default(c, 8.0 / 60.0, 22.0, 0.015);
    c->ripple_A = 0.0;
    c->ignite_s = 0.0;
}

/* Burn at CTWD c for t seconds; returns the last true current. */
static double burn(wt_arc *a, double c, double t, wt_arc_meas *m)
{
    wt_arc_cmd cmd = {WT_ARC_WELD, -1.0, 0.0};
    int n = (int)lround(t / DT);
    for (int i = 0; i < n; i++) wt_arc_step(a, DT, c, &cmd, m);
    return m->current_true_A;
}

static void test_static_slope(void **st)
{
    (void)st;
    wt_arc_cfg c;
    cfg_quiet(&c);
    wt_arc a;
    wt_arc_meas m;
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    double i0 = burn(&a, 0.015, 0.5, &m); /* 33 τ: settled */
    assert_true(m.burning);
    assert_true(fabs(i0 - 1860.0 * 8.0 / 60.0) < 1e-6);     /* 248 A */
    double ip = burn(&a, 0.016, 0.5, &m), im = burn(&a, 0.014, 0.5, &m);
    double slope = (ip - im) / 0.002;                        /* central difference, A/m */
    assert_true(fabs(slope - c.slope_A_m) < 1e-3);
    assert_true(slope <= -5000.0 && slope >= -10000.0);       /* -5 .. -10 A/mm */
    /* the job's parameters, not hard-coded: another slope, another wire feed */
    c.slope_A_m = -5000.0;
    c.wfs_m_s = 0.1;
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    double j0 = burn(&a, 0.015, 0.5, &m), j1 = burn(&a, 0.018, 0.5, &m);
    assert_true(fabs(j0 - 186.0) < 1e-6);
    assert_true(fabs((j1 - j0) / 0.003 + 5000.0) < 1e-3);
    /* the commanded wire feed (run-in, crater fill) overrides the job's */
    wt_arc_cmd cmd = {WT_ARC_WELD, 0.05, 18.0};
    for (int i = 0; i < 500; i++) wt_arc_step(&a, DT, 0.015, &cmd, &m);
    assert_true(fabs(m.current_true_A - 93.0) < 1e-6);
    assert_true(fabs(m.voltage_V - (18.0 - 0.01 * (93.0 - 93.0))) < 1e-9);
    /* the wire stopped (burnback): down to the floor i_min_A */
    wt_arc_cmd bb = {WT_ARC_WELD, 0.0, 18.0};
    for (int i = 0; i < 500; i++) wt_arc_step(&a, DT, 0.015, &bb, &m);
    assert_true(m.burning);
    assert_true(fabs(m.current_true_A - c.i_min_A) < 1e-6);
}

static void test_step_response(void **st)
{
    (void)st;
    wt_arc_cfg c;
    cfg_quiet(&c);
    c.tau_s = 0.012;
    wt_arc a;
    wt_arc_meas m;
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    double ia = burn(&a, 0.015, 0.5, &m);
    double ib = wt_arc_static_A(&c, -1.0, 0.018); /* 3 mm more stick-out: 21 A less */
    assert_true(fabs(ib - (ia - 21.0)) < 1e-9);
    wt_arc_cmd cmd = {WT_ARC_WELD, -1.0, 0.0};
    double worst = 0.0, t63 = -1.0;
    for (int k = 1; k <= 100; k++) {
        wt_arc_step(&a, DT, 0.018, &cmd, &m);
        double t = k * DT;
        double ref = ia + (ib - ia) * (1.0 - exp(-t / c.tau_s));
        worst = fmax(worst, fabs(m.current_true_A - ref));
        if (t63 < 0 && (ia - m.current_true_A) >= 0.632 * (ia - ib)) t63 = t;
    }
    assert_true(worst < 1e-9);
    assert_true(fabs(t63 - 0.012) <= DT + 1e-12);
    /* sampled at another period, the same continuous answer (exact discretisation) */
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    burn(&a, 0.015, 0.5, &m);
    for (int k = 0; k < 40; k++) wt_arc_step(&a, 0.25e-3, 0.018, &cmd, &m);
    assert_true(fabs(m.current_true_A - (ia + (ib - ia) * (1.0 - exp(-0.01 / c.tau_s)))) < 1e-9);
}

static void test_ripple(void **st)
{
    (void)st;
    wt_arc_cfg c;
    wt_arc_cfg_default(&c, 8.0 / 60.0, 22.0, 0.015);
    c.ripple_A = 15.0;
    wt_arc a;
    wt_arc_meas m;
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    burn(&a, 0.015, 0.5, &m);
    wt_arc_cmd cmd = {WT_ARC_WELD, -1.0, 0.0};
    double s = 0, s2 = 0;
    const int N = 40000;
    for (int i = 0; i < N; i++) {
        wt_arc_step(&a, DT, 0.015, &cmd, &m);
        double d = m.current_A - m.current_true_A;
        s += d;
        s2 += d * d;
    }
    double mean = s / N, sd = sqrt(s2 / N - mean * mean);
    assert_true(fabs(mean) < 4.0 * 15.0 / sqrt(N));            /* 0.3 A */
    assert_true(fabs(sd - 15.0) < 4.0 * 15.0 / sqrt(2.0 * N)); /* 0.21 A */
    /* reproducible from the seed, different with another */
    wt_arc b;
    wt_arc_meas mb, ma;
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    assert_int_equal(wt_arc_init(&b, &c, NULL, 0), 0);
    burn(&a, 0.015, 0.1, &ma);
    burn(&b, 0.015, 0.1, &mb);
    assert_true(ma.current_A == mb.current_A);
    c.seed = 7;
    assert_int_equal(wt_arc_init(&b, &c, NULL, 0), 0);
    burn(&b, 0.015, 0.1, &mb);
    assert_true(ma.current_A != mb.current_A);
}

static void test_strike_and_loss(void **st)
{
    (void)st;
    wt_arc_cfg c;
    cfg_quiet(&c);
    c.ignite_s = 0.02;
    wt_arc a;
    wt_arc_meas m;
    wt_arc_cmd on = {WT_ARC_WELD, -1.0, 0.0}, off = {WT_ARC_OFF, -1.0, 0.0};
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    /* too far from the work: never ignites */
    burn(&a, 0.05, 0.2, &m);
    assert_false(m.burning);
    assert_true(m.current_A == 0.0);
    assert_true(m.voltage_V > 0.0); /* open circuit */
    wt_arc_step(&a, DT, 0.015, &off, &m);
    /* at the work: ignites after ignite_s (19 steps: not yet, 20: burning) */
    for (int i = 0; i < 19; i++) wt_arc_step(&a, DT, 0.015, &on, &m);
    assert_false(m.burning);
    wt_arc_step(&a, DT, 0.015, &on, &m);
    assert_true(m.burning);
    assert_true(m.current_A > 0.0);
    assert_int_equal(m.strikes, 2);
    /* lost (no surface below the torch): current 0 at once, no restrike by itself */
    wt_arc_step(&a, DT, NAN, &on, &m);
    assert_false(m.burning);
    assert_true(m.current_A == 0.0);
    burn(&a, 0.015, 0.2, &m);
    assert_false(m.burning);
    /* lifted beyond lose_m: lost too */
    wt_arc_step(&a, DT, 0.015, &off, &m);
    burn(&a, 0.015, 0.1, &m);
    assert_true(m.burning);
    burn(&a, 0.044, 0.01, &m);
    assert_true(m.burning); /* 2.9·c0 still burns */
    burn(&a, 0.046, 0.001, &m);
    assert_false(m.burning);
    /* injected failed strikes: the first 2 never ignite, the 3rd does */
    c.fail_strikes = 2;
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    for (int k = 1; k <= 3; k++) {
        burn(&a, 0.015, 0.1, &m);
        assert_int_equal(m.strikes, k);
        assert_int_equal(m.burning, k == 3);
        wt_arc_step(&a, DT, 0.015, &off, &m);
    }
}

static void test_touch(void **st)
{
    (void)st;
    wt_arc_cfg c;
    cfg_quiet(&c);
    c.stickout_m = 0.012;
    wt_arc a;
    wt_arc_meas m;
    wt_arc_cmd se = {WT_ARC_SEARCH, -1.0, 0.0};
    assert_int_equal(wt_arc_init(&a, &c, NULL, 0), 0);
    wt_arc_step(&a, DT, 0.0125, &se, &m);
    assert_false(m.touch);
    assert_true(m.voltage_V == 48.0);
    assert_false(m.burning);
    wt_arc_step(&a, DT, 0.012, &se, &m);
    assert_true(m.touch);
    assert_true(m.voltage_V == 0.0);
    assert_true(m.current_A > 0.0 && m.current_A < 1.0);
    wt_arc_step(&a, DT, INFINITY, &se, &m);
    assert_false(m.touch);
}

static void test_check(void **st)
{
    (void)st;
    wt_arc_cfg c;
    char why[128];
    cfg_quiet(&c);
    assert_int_equal(wt_arc_check(&c, why, sizeof why), 0);
    c.slope_A_m = 7000.0;
    assert_int_equal(wt_arc_check(&c, why, sizeof why), -1);
    assert_non_null(strstr(why, "slope_A_m"));
    cfg_quiet(&c);
    c.tau_s = NAN;
    assert_int_equal(wt_arc_check(&c, why, sizeof why), -1);
    assert_non_null(strstr(why, "tau_s"));
    cfg_quiet(&c);
    c.ctwd_m = 15.0; /* mm typed as m */
    assert_int_equal(wt_arc_check(&c, why, sizeof why), -1);
    assert_non_null(strstr(why, "ctwd_m"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_static_slope), cmocka_unit_test(test_step_response), cmocka_unit_test(test_ripple),
        cmocka_unit_test(test_strike_and_loss), cmocka_unit_test(test_touch), cmocka_unit_test(test_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
