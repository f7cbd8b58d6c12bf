/* The time law's time-scaling (firmware/wt_travel.h, wt_travel_set_scale):
 * the plan's clock τ(t) against a numerical integral of the rate, the rate's
 * derivatives against finite differences, s(t) and its derivatives against
 * finite differences of s, the speed held at rate·v across a window, the
 * added acceleration and jerk within the bounds the planner's ramp time
 * gives, the duration, and bad windows refused. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "wt_travel.h"

static wt_travel_f64 g_tr;

static void plan_line(double L, double v, double a, double j)
{
    const wt_travel_limits_f64 lim = { v, a, j };
    const double b[2] = { 0.0, L };
    assert_int_equal(wt_travel_plan_f64(&g_tr, &lim, b, 1), WT_OK);
}

/* the planner's ramp time for a rate r (host/plan.c) */
static double ramp_for(double v, double a, double j, double r)
{
    const double d = 1.0 - r;
    return fmax(fmax(M_PI * v * d / (2 * a), M_PI * sqrt(v * d / (2 * j))), 0.05);
}

static void test_clock(void **state)
{
    (void)state;
    wt_travel_scale_f64 sc;
    memset(&sc, 0, sizeof sc);
    sc.n = 2;
    sc.w[0] = (wt_travel_window_f64){ 3.0, 0.4, 2.0, 0.3 };
    sc.w[1] = (wt_travel_window_f64){ 7.0, 0.25, 0.5, 0.6 };
    /* τ(t) = ∫ r dt, trapezoid with 1e-5 s steps; r, ṙ, r̈ by differences */
    double tau_num = 0.0, r_prev = 1.0, worst_tau = 0, worst_r1 = 0, worst_r2 = 0;
    const double h = 1e-5;
    for (int i = 1; i <= 1000000; ++i) {
        const double t = i * h;
        double tau, r[3], tp, rp[3], tm, rm[3];
        wt_travel_scale_at_f64(&sc, t, &tau, r);
        tau_num += 0.5 * (r_prev + r[0]) * h;
        r_prev = r[0];
        worst_tau = fmax(worst_tau, fabs(tau - tau_num));
        if (i % 97 == 0) {
            wt_travel_scale_at_f64(&sc, t + 1e-6, &tp, rp);
            wt_travel_scale_at_f64(&sc, t - 1e-6, &tm, rm);
            worst_r1 = fmax(worst_r1, fabs((rp[0] - rm[0]) / 2e-6 - r[1]));
            worst_r2 = fmax(worst_r2, fabs((rp[1] - rm[1]) / 2e-6 - r[2]));
        }
    }
    print_message("time-scaling clock: |τ − ∫r| <= %.2g s, ṙ to %.2g /s, r̈ to %.2g /s² of finite differences\n",
                  worst_tau, worst_r1, worst_r2);
    assert_true(worst_tau < 1e-9);
    /* ṙ peaks at (1 − r)π/(2T) = 2.7/s and r̈ at 21/s² (r̈ jumps at the ends
     * of a ramp; the sampled instants miss them): measured 5e-10 and 4e-9 */
    assert_true(worst_r1 < 1e-6 && worst_r2 < 1e-3);
    /* lost time: Σ (1 − r)(T + hold) */
    double tau, r[3];
    wt_travel_scale_at_f64(&sc, 20.0, &tau, r);
    assert_float_equal(20.0 - tau, 0.7 * 2.4 + 0.4 * 0.75, 1e-12);
    assert_true(r[0] == 1.0 && r[1] == 0.0);
}

static void test_travel(void **state)
{
    (void)state;
    const double v = 0.05, a = 0.1, j = 1.0, L = 0.4, rate = 0.4;
    plan_line(L, v, a, j);
    const double T0 = g_tr.total_s;
    wt_travel_scale_f64 sc;
    memset(&sc, 0, sizeof sc);
    sc.n = 1;
    const double T = ramp_for(v, a, j, rate);
    sc.w[0] = (wt_travel_window_f64){ 3.0, T, 1.5, rate };
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, &sc), WT_OK);
    assert_float_equal(g_tr.total_s, T0 + (1 - rate) * (T + 1.5), 1e-12);
    double worst_v = 0, worst_a = 0, vmax_hold = 0, acc_add = 0, jerk_add = 0;
    const double h = 1e-4;
    wt_travel_state_f64 p, c, nx;
    assert_int_equal(wt_travel_eval_f64(&g_tr, 0.0, &p), WT_OK);
    for (double t = h; t < g_tr.total_s - h; t += h) {
        assert_int_equal(wt_travel_eval_f64(&g_tr, t, &c), WT_OK);
        assert_int_equal(wt_travel_eval_f64(&g_tr, t + h, &nx), WT_OK);
        worst_v = fmax(worst_v, fabs((nx.s_m - p.s_m) / (2 * h) - c.sd_m_s));
        worst_a = fmax(worst_a, fabs((nx.sd_m_s - p.sd_m_s) / (2 * h) - c.sdd_m_s2));
        if (t > 3.0 + T && t < 3.0 + T + 1.5) vmax_hold = fmax(vmax_hold, c.sd_m_s);
        if (t > 3.0 && t < 3.0 + 2 * T + 1.5) { /* the window, in the cruise: all of it is the scaling's */
            acc_add = fmax(acc_add, fabs(c.sdd_m_s2));
            jerk_add = fmax(jerk_add, fabs(c.jerk_m_s3));
        }
        p = c;
    }
    assert_int_equal(wt_travel_eval_f64(&g_tr, g_tr.total_s + 1e-9, &c), WT_OK);
    print_message("scaled plan: ṡ, s̈ to %.2g, %.2g of finite differences; held %.5f m/s (rate·v %.5f); added "
                  "|s̈| %.4f m/s² (bound %.2f), |s⃛| %.4f m/s³ (bound %.2f); ends at %.5f of %.5f m, done %d\n",
                  worst_v, worst_a, vmax_hold, rate * v, acc_add, a, jerk_add, j, c.s_m, L, c.done);
    assert_true(worst_v < 1e-6 && worst_a < 1e-4);
    assert_float_equal(vmax_hold, rate * v, 1e-12);
    assert_true(acc_add <= a * (1 + 1e-9) && jerk_add <= j * (1 + 1e-9));
    assert_int_equal(c.done, 1);
    assert_float_equal(c.s_m, L, 1e-12);
}

static void test_bad(void **state)
{
    (void)state;
    plan_line(0.4, 0.05, 0.1, 1.0);
    wt_travel_scale_f64 sc;
    memset(&sc, 0, sizeof sc);
    sc.n = 2;
    sc.w[0] = (wt_travel_window_f64){ 3.0, 0.4, 2.0, 0.3 };
    sc.w[1] = (wt_travel_window_f64){ 5.0, 0.4, 1.0, 0.5 }; /* starts before the first ends (5.8) */
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, &sc), WT_E_ARG);
    sc.n = 1;
    sc.w[0].rate = 0.0;
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, &sc), WT_E_ARG);
    sc.w[0].rate = 1.5;
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, &sc), WT_E_ARG);
    sc.w[0].rate = 0.5;
    sc.w[0].ramp_s = 0.0;
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, &sc), WT_E_ARG);
    sc.w[0].ramp_s = NAN;
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, &sc), WT_E_NONFINITE);
    sc.w[0] = (wt_travel_window_f64){ 100.0, 0.4, 1.0, 0.5 }; /* after the end */
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, &sc), WT_E_ARG);
    sc.n = WT_TRAVEL_MAX_WIN + 1;
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, &sc), WT_E_ARG);
    /* none: the plan as it was */
    const double T0 = g_tr.total_s;
    assert_int_equal(wt_travel_set_scale_f64(&g_tr, NULL), WT_OK);
    assert_float_equal(g_tr.total_s, T0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clock),
        cmocka_unit_test(test_travel),
        cmocka_unit_test(test_bad),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
