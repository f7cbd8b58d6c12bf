/* The time law: S-curve ramps bounded in acceleration and jerk, cruise at v,
 * total time against the closed form; the controlled stop from any state.
 * Bounds are checked on dense samples AND on finite differences of the
 * sampled s̈ (an independent jerk estimate), in f64 and f32. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "wt_seam.h"
#include "wt_test.h"
#include "wt_travel.h"

/* sample a plan and check every bound; returns the max |s̈| and FD jerk */
typedef struct { double amax, jfd, vmax, send; } sweep_t;

static sweep_t sweep_scurve(const wt_scurve_f64 *c, const wt_travel_limits_f64 *lim, int n)
{
    sweep_t r = { 0, 0, 0, 0 };
    wt_travel_state_f64 prev, cur;
    const double T = c->dur_s, dt = T / n;
    assert_int_equal(wt_scurve_eval_f64(c, c->t0_s, &prev), WT_OK);
    assert_true(prev.s_m == c->s0_m && prev.sd_m_s == 0 && prev.sdd_m_s2 == 0);
    for (int k = 1; k <= n + 2; ++k) {
        assert_int_equal(wt_scurve_eval_f64(c, c->t0_s + k * dt, &cur), WT_OK);
        /* bounds with 1e-9 relative slack (rounding of the phase sums) */
        if (cur.sd_m_s > lim->v_m_s * (1 + 1e-12) || cur.sd_m_s < 0) fail_msg("speed %.17g at k=%d", cur.sd_m_s, k);
        if (fabs(cur.sdd_m_s2) > lim->a_m_s2 * (1 + 1e-9)) fail_msg("accel %.17g", cur.sdd_m_s2);
        if (fabs(cur.jerk_m_s3) > lim->j_m_s3 * (1 + 1e-12)) fail_msg("jerk %.17g", cur.jerk_m_s3);
        /* continuity: |Δs̈| <= j·dt, |Δṡ| <= a·dt, s non-decreasing */
        const double jfd = fabs(cur.sdd_m_s2 - prev.sdd_m_s2) / dt;
        if (jfd > lim->j_m_s3 * (1 + 1e-6)) fail_msg("s̈ jumps: %.17g /s³ > %g", jfd, lim->j_m_s3);
        if (fabs(cur.sd_m_s - prev.sd_m_s) > lim->a_m_s2 * dt * (1 + 1e-6)) fail_msg("ṡ jumps");
        if (cur.s_m < prev.s_m - 1e-15) fail_msg("s goes back");
        r.amax = fmax(r.amax, fabs(cur.sdd_m_s2));
        r.jfd = fmax(r.jfd, jfd);
        r.vmax = fmax(r.vmax, cur.sd_m_s);
        prev = cur;
    }
    /* at rest at the end, exactly the length */
    assert_true(cur.done && cur.sd_m_s == 0 && cur.sdd_m_s2 == 0);
    r.send = cur.s_m;
    return r;
}

static void test_scurve_bounds(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 31337);
    for (int trial = 0; trial < 300; ++trial) {
        const wt_travel_limits_f64 lim = { wt_rng_uniform(&g, 0.002, 0.1), wt_rng_uniform(&g, 0.01, 2),
                                           wt_rng_uniform(&g, 0.1, 50) };
        const double L = exp(wt_rng_uniform(&g, log(1e-4), log(2.0)));
        wt_scurve_f64 c;
        assert_int_equal(wt_scurve_plan_f64(&c, &lim, 0.3, L, 1.5), WT_OK);
        const sweep_t r = sweep_scurve(&c, &lim, 4000);
        assert_true(fabs(r.send - (0.3 + L)) < 1e-15 * (1 + L) + 1e-15);
        /* the phases integrate to the length (the clamp at the end hides nothing) */
        const double T = c.dur_s, tj = c.tj_s, ta = c.ta_s, tv = c.tv_s, J = c.j_m_s3;
        const double vp = J * tj * (tj + ta);
        assert_true(fabs(vp - c.v_peak_m_s) < 1e-12 * (1 + vp));
        assert_true(fabs(vp * (2 * tj + ta) + vp * tv - L) < 1e-12 * (1 + L));
        assert_true(fabs(T - (4 * tj + 2 * ta + tv)) < 1e-15 * (1 + T));
        /* long seams: T = L/v + v/a + a/j when both bounds are reached */
        if (lim.v_m_s * lim.j_m_s3 >= lim.a_m_s2 * lim.a_m_s2 && c.tv_s > 0) {
            const double Tref = L / lim.v_m_s + lim.v_m_s / lim.a_m_s2 + lim.a_m_s2 / lim.j_m_s3;
            assert_true(fabs(T - Tref) < 1e-12 * Tref);
            assert_true(fabs(c.v_peak_m_s - lim.v_m_s) < 1e-15);
        }
        if (c.tv_s == 0) assert_true(c.v_peak_m_s <= lim.v_m_s * (1 + 1e-12)); /* too short: peak below v */
    }
}

/* cruise: |ṡ| = v exactly (to 1e-6 relative in float, the brief) */
static void test_cruise_f32(void **state)
{
    (void)state;
    wt_travel_f32 tr;
    const wt_travel_limits_f32 lim = { 0.01f, 0.1f, 1.0f };
    const float b[2] = { 0.0f, 0.62863676f };
    assert_int_equal(wt_travel_plan_f32(&tr, &lim, b, 1), WT_OK);
    const float ramp = 2 * tr.seg[0].tj_s + tr.seg[0].ta_s;
    double worst = 0;
    for (float t = ramp + 1e-3f; t < tr.total_s - ramp - 1e-3f; t += 0.001f) {
        wt_travel_state_f32 st;
        assert_int_equal(wt_travel_eval_f32(&tr, t, &st), WT_OK);
        worst = fmax(worst, fabs(st.sd_m_s - 0.01) / 0.01);
        assert_true(st.sdd_m_s2 == 0);
    }
    print_message("  f32 cruise speed error %.2g relative\n", worst);
    assert_true(worst < 1e-6);
    /* the f32 ramps respect their bounds too (float slack 1e-5) */
    wt_travel_state_f32 prev, cur;
    wt_travel_eval_f32(&tr, 0, &prev);
    for (int k = 1; k <= 70000; ++k) {
        wt_travel_eval_f32(&tr, (float)k * 1e-3f, &cur);
        assert_true(fabsf(cur.sdd_m_s2) <= 0.1f * (1 + 1e-5f) && cur.sd_m_s <= 0.01f * (1 + 1e-5f) && cur.sd_m_s >= 0);
        /* |Δs̈| <= j·Δt, Δt the float times actually used, + float rounding of s̈ (1e-6·a) */
        assert_true(fabsf(cur.sdd_m_s2 - prev.sdd_m_s2) <= 1.0f * (cur.t_s - prev.t_s) * (1 + 1e-4f) + 1e-7f);
        prev = cur;
    }
    assert_true(cur.done && fabsf(cur.s_m - 0.62863676f) < 1e-6f);
}

/* several segments back to back (the corners of a PASSES seam) */
static void test_travel_segments(void **state)
{
    (void)state;
    wt_travel_f64 tr;
    const wt_travel_limits_f64 lim = { 0.02, 0.2, 2 };
    const double b[5] = { 0, 0.1, 0.105, 0.205, 0.21 };
    assert_int_equal(wt_travel_plan_f64(&tr, &lim, b, 4), WT_OK);
    double sum = 0;
    for (uint32_t k = 0; k < 4; ++k) {
        assert_true(fabs(tr.seg[k].t0_s - sum) < 1e-12);
        sum += tr.seg[k].dur_s;
        const sweep_t r = sweep_scurve(&tr.seg[k], &lim, 2000);
        assert_true(fabs(r.send - b[k + 1]) < 1e-15);
    }
    assert_true(fabs(tr.total_s - sum) < 1e-12);
    wt_travel_state_f64 st;
    assert_int_equal(wt_travel_eval_f64(&tr, tr.seg[2].t0_s + 0.01, &st), WT_OK);
    assert_int_equal(st.segment, 2);
    assert_int_equal(wt_travel_eval_f64(&tr, -1, &st), WT_OK);
    assert_true(st.s_m == 0 && st.sd_m_s == 0);
    assert_int_equal(wt_travel_eval_f64(&tr, 1e6, &st), WT_OK);
    assert_true(st.done && st.s_m == 0.21 && st.sd_m_s == 0);
    /* bad input */
    const double bad[3] = { 0, 0.1, 0.1 };
    assert_int_equal(wt_travel_plan_f64(&tr, &lim, bad, 2), WT_E_ARG);
    const wt_travel_limits_f64 l0 = { 0, 0.2, 2 }, ln = { NAN, 0.2, 2 };
    assert_int_equal(wt_travel_plan_f64(&tr, &l0, b, 4), WT_E_ARG);
    assert_int_equal(wt_travel_plan_f64(&tr, &ln, b, 4), WT_E_NONFINITE);
    assert_int_equal(wt_travel_plan_f64(&tr, &lim, b, 0), WT_E_ARG);
    assert_int_equal(wt_travel_plan_f64(&tr, &lim, b, WT_TRAVEL_MAX_SEG + 1), WT_E_ARG);
    wt_scurve_f64 c;
    assert_int_equal(wt_scurve_plan_f64(&c, &lim, 0, 0, 0), WT_E_ARG);
    assert_int_equal(wt_scurve_plan_f64(&c, &lim, 0, -1, 0), WT_E_ARG);
    assert_int_equal(wt_travel_eval_f64(&tr, NAN, &st), WT_E_NONFINITE);
}

/* overlap on a closed seam only */
static void test_travel_seam(void **state)
{
    (void)state;
    static wt_seam_node_f64 tab[1000];
    static wt_seam_f64 sm;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, 1000), WT_OK);
    wt_travel_f64 tr;
    const wt_travel_limits_f64 lim = { 0.01, 0.1, 1 };
    assert_int_equal(wt_travel_plan_seam_f64(&tr, &lim, &sm, 0.01), WT_OK);
    assert_true(fabs(tr.length_m - (wt_seam_length_f64(&sm) + 0.01)) < 1e-15);
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_OK);
    assert_int_equal(wt_travel_plan_seam_f64(&tr, &lim, &sm, 0.01), WT_E_ARG); /* open seam */
    assert_int_equal(wt_travel_plan_seam_f64(&tr, &lim, &sm, 0), WT_OK);
    /* the demo: 2 turns of R 0.05 b 0.01 at 10 mm/s */
    assert_true(fabs(tr.total_s - (wt_seam_length_f64(&sm) / 0.01 + 0.01 / 0.1 + 0.1 / 1)) < 1e-12);
}

/* the controlled stop from states along a plan: ends at rest, ṡ >= 0, bounds
 * kept, reported duration/distance match the sampled profile */
static void check_stop(const wt_travel_limits_f64 *lim, double s0, double v0, double a0, int expect_bound)
{
    wt_stop_f64 p;
    assert_int_equal(wt_travel_stop_plan_f64(&p, lim, 2.0, s0, v0, a0), WT_OK);
    if (expect_bound) assert_true(p.j_used_m_s3 <= lim->j_m_s3 * (1 + 1e-12));
    const int n = 4000;
    const double dt = p.duration_s / n;
    wt_travel_state_f64 prev, cur;
    assert_int_equal(wt_travel_stop_eval_f64(&p, 2.0, &prev), WT_OK);
    assert_true(fabs(prev.sd_m_s - v0) < 1e-15 && fabs(prev.sdd_m_s2 - a0) < 1e-15);
    for (int k = 1; k <= n; ++k) {
        assert_int_equal(wt_travel_stop_eval_f64(&p, 2.0 + k * dt, &cur), WT_OK);
        assert_true(cur.sd_m_s >= 0);
        if (expect_bound) {
            assert_true(fabs(cur.sdd_m_s2) <= fmax(lim->a_m_s2, fabs(a0)) * (1 + 1e-9));
            assert_true(fabs(cur.sdd_m_s2 - prev.sdd_m_s2) <= lim->j_m_s3 * dt * (1 + 1e-6));
        }
        prev = cur;
    }
    assert_int_equal(wt_travel_stop_eval_f64(&p, 2.0 + p.duration_s + 1e-9, &cur), WT_OK);
    assert_true(cur.done && cur.sd_m_s == 0 && cur.sdd_m_s2 == 0);
    assert_true(fabs(cur.s_m - (s0 + p.distance_m)) < 1e-15 * (1 + s0));
    assert_true(fabs(prev.s_m - cur.s_m) < 1e-12); /* the sampled profile ends where it says */
    /* just before the end the profile has (nearly) stopped: ṡ, s̈ continuous to 0 */
    wt_travel_stop_eval_f64(&p, 2.0 + p.duration_s * (1 - 1e-9), &cur);
    assert_true(cur.sd_m_s < 1e-9 * (1 + v0) && fabs(cur.sdd_m_s2) < 1e-6 * (1 + lim->a_m_s2));
}

static void test_stop(void **state)
{
    (void)state;
    const wt_travel_limits_f64 lim = { 0.01, 0.1, 1 };
    /* from cruise: the time-optimal stop mirrors the ramp: v/a + a/j, distance v(v/a + a/j)/2 */
    wt_stop_f64 p;
    assert_int_equal(wt_travel_stop_plan_f64(&p, &lim, 0, 0.1, 0.01, 0), WT_OK);
    assert_true(fabs(p.duration_s - (0.01 / 0.1 + 0.1 / 1)) < 1e-15);
    assert_true(fabs(p.distance_m - 0.01 * 0.2 / 2) < 1e-15);
    /* from every state of a plan, including the ramps */
    wt_scurve_f64 c;
    const wt_travel_limits_f64 lim2 = { 0.05, 0.2, 1 };
    assert_int_equal(wt_scurve_plan_f64(&c, &lim2, 0, 0.3, 0), WT_OK);
    for (int k = 0; k <= 200; ++k) {
        wt_travel_state_f64 st;
        wt_scurve_eval_f64(&c, c.dur_s * k / 200, &st);
        if (st.sd_m_s <= 0 && st.sdd_m_s2 <= 0) continue;
        check_stop(&lim2, st.s_m, st.sd_m_s, st.sdd_m_s2, 1);
        /* never longer than stopping from full speed and full acceleration */
        wt_stop_f64 q;
        wt_travel_stop_plan_f64(&q, &lim2, 0, st.s_m, st.sd_m_s, st.sdd_m_s2);
        assert_true(q.duration_s <= 0.05 / 0.2 + 0.2 / 1 + 2 * 0.2 / 1 + 1e-12);
    }
    /* arbitrary states */
    wt_rng g;
    wt_rng_seed(&g, 99);
    for (int k = 0; k < 300; ++k) {
        const double v0 = wt_rng_uniform(&g, 0, 0.05), a0 = wt_rng_uniform(&g, -0.2, 0.2);
        const int consistent = !(a0 < 0 && v0 * 2 * lim2.j_m_s3 < a0 * a0);
        if (v0 == 0 && a0 <= 0) continue;
        check_stop(&lim2, 0.1, v0, a0, consistent);
    }
    /* too late for the jerk bound: the smallest sufficient jerk, reported */
    assert_int_equal(wt_travel_stop_plan_f64(&p, &lim2, 0, 0, 1e-4, -0.1), WT_OK);
    assert_true(fabs(p.j_used_m_s3 - 0.01 / 2e-4) < 1e-9 && p.j_used_m_s3 > lim2.j_m_s3);
    check_stop(&lim2, 0, 1e-4, -0.1, 0);
    /* at rest: nothing to do */
    assert_int_equal(wt_travel_stop_plan_f64(&p, &lim2, 0, 0.2, 0, 0), WT_OK);
    assert_true(p.duration_s == 0 && p.distance_m == 0);
    /* bad input */
    assert_int_equal(wt_travel_stop_plan_f64(&p, &lim2, 0, 0, -0.01, 0), WT_E_ARG);
    assert_int_equal(wt_travel_stop_plan_f64(&p, &lim2, 0, 0, NAN, 0), WT_E_NONFINITE);
    assert_int_equal(wt_travel_stop_plan_f64(NULL, &lim2, 0, 0, 0, 0), WT_E_ARG);
    /* f32 stop from cruise */
    wt_stop_f32 pf;
    const wt_travel_limits_f32 lf = { 0.01f, 0.1f, 1.0f };
    assert_int_equal(wt_travel_stop_plan_f32(&pf, &lf, 0, 0.1f, 0.01f, 0), WT_OK);
    assert_true(fabsf(pf.duration_s - 0.2f) < 1e-6f && fabsf(pf.distance_m - 0.001f) < 1e-8f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scurve_bounds),   cmocka_unit_test(test_cruise_f32),
        cmocka_unit_test(test_travel_segments), cmocka_unit_test(test_travel_seam),
        cmocka_unit_test(test_stop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
