/* The desired tool pose [s n a p] = [W]·E⁻¹: the documented axis convention
 * (tool z = torch axis into the work, x along travel), the work and travel
 * angles, the saddle demo at 45°, the bisecting torch, and the tool's angular
 * velocity/acceleration against differences of the pose along a path. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "seam_checks.h"
#include "wt_seam.h"
#include "wt_torch.h"
#include "wt_weave.h"

#define DEG (M_PI / 180)
static wt_seam_node_f64 tab[5000];
static wt_seam_f64 sm;

static void col(const double T[16], int c, double v[3]) { v[0] = T[c]; v[1] = T[4 + c]; v[2] = T[8 + c]; }

static wt_torch_target_f64 target(const wt_seam_point_f64 *p, double w, double g, int bis, double sd, double sdd)
{
    const wt_torch_cfg_f64 c = { w, g, bis };
    wt_torch_target_f64 o;
    const wt_status st = wt_torch_target_at_f64(p, &c, sd, sdd, NULL, &o);
    if (st != WT_OK) fail_msg("torch: %s", wt_status_str(st));
    return o;
}

static void check_rotation(const double T[16])
{
    double x[3], y[3], z[3], c[3];
    col(T, 0, x); col(T, 1, y); col(T, 2, z);
    assert_true(fabs(n3(x) - 1) < 1e-14 && fabs(n3(y) - 1) < 1e-14 && fabs(n3(z) - 1) < 1e-14);
    assert_true(fabs(d3(x, y)) < 1e-14 && fabs(d3(x, z)) < 1e-14 && fabs(d3(y, z)) < 1e-14);
    x3(x, y, c);
    assert_true(dist3(c, z) < 1e-14); /* right-handed */
    assert_true(T[12] == 0 && T[13] == 0 && T[14] == 0 && T[15] == 1);
}

/* a line along x on the plate z = 0 */
static void test_convention(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_OK);
    const wt_seam_point_f64 p = pt_at(&sm, 0.05);
    double x[3], y[3], z[3];
    /* w = γ = 0: z = −ns (down onto the plate), x = t, y = −us */
    wt_torch_target_f64 o = target(&p, 0, 0, 0, 0.01, 0);
    check_rotation(o.T);
    col(o.T, 0, x); col(o.T, 1, y); col(o.T, 2, z);
    const double ex[3] = { 1, 0, 0 }, my[3] = { 0, -1, 0 }, mz[3] = { 0, 0, -1 };
    assert_true(dist3(x, ex) < 1e-15 && dist3(y, my) < 1e-15 && dist3(z, mz) < 1e-15);
    assert_true(o.T[3] == p.p_m[0] && o.T[7] == p.p_m[1] && o.T[11] == p.p_m[2]); /* TCP on the seam */
    /* work angle 30°: the body (−z) tilts from ns toward +us (left, +y) in the plane ⊥ t */
    o = target(&p, 30 * DEG, 0, 0, 0.01, 0);
    check_rotation(o.T);
    col(o.T, 2, z);
    const double zw[3] = { 0, -sin(30 * DEG), -cos(30 * DEG) };
    assert_true(dist3(z, zw) < 1e-15);
    /* travel angle 20°, push: the torch axis leans forward, z·t = sin 20° */
    o = target(&p, 0, 20 * DEG, 0, 0.01, 0);
    check_rotation(o.T);
    col(o.T, 2, z);
    assert_true(fabs(d3(z, p.t) - sin(20 * DEG)) < 1e-15 && fabs(z[1]) < 1e-15);
    /* both: body direction (−sin γ, cos γ sin w, cos γ cos w) in W = [t us ns] */
    o = target(&p, 30 * DEG, 20 * DEG, 0, 0.01, 0);
    col(o.T, 2, z);
    const double zb[3] = { sin(20 * DEG), -cos(20 * DEG) * sin(30 * DEG), -cos(20 * DEG) * cos(30 * DEG) };
    assert_true(dist3(z, zb) < 1e-15);
    /* the helix: ns is the pipe's outward normal, so the torch points at the axis */
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_OK);
    const wt_seam_point_f64 q = pt_at(&sm, 0.1);
    o = target(&q, 0, 0, 0, 0.01, 0);
    col(o.T, 2, z);
    const double in[3] = { -q.p_m[0] / 0.05, 0, -q.p_m[2] / 0.05 };
    assert_true(dist3(z, in) < 1e-14);
    assert_true(dist3(z, q.n) < 1e-14); /* = e_N for the helix */
}

/* the demo: saddle R 0.1 r 0.05 at 90°, torch at 45° work angle */
static void test_saddle_torch(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, 5000), WT_OK);
    const double L = wt_seam_length_f64(&sm);
    double z[3];
    /* on the flanks the pipes meet at 90°: 45° bisects, pointing into the corner */
    const double flanks[2] = { 0, L / 2 };
    for (int k = 0; k < 2; ++k) {
        const wt_seam_point_f64 p = pt_at(&sm, flanks[k]);
        const wt_torch_target_f64 o = target(&p, 45 * DEG, 0, 0, 0.01, 0);
        col(o.T, 2, z);
        const double n1[3] = { 0, p.p_m[1] / 0.1, p.p_m[2] / 0.1 };
        const double n2[3] = { p.p_m[0] / 0.05, p.p_m[1] / 0.05, 0 }; /* branch axis z */
        double bis[3];
        for (int i = 0; i < 3; ++i) bis[i] = -(n1[i] + n2[i]) / sqrt(2);
        assert_true(dist3(z, bis) < 1e-12);
    }
    /* bisect mode: the torch bisects the fillet everywhere (corner 60° … 90°) */
    double cmin = 10, cmax = 0;
    for (int k = 0; k < 100; ++k) {
        const wt_seam_point_f64 p = pt_at(&sm, L * (k + 0.5) / 100);
        const wt_torch_target_f64 o = target(&p, 0, 0, 1, 0.01, 0);
        col(o.T, 2, z);
        const double n1[3] = { 0, p.p_m[1] / 0.1, p.p_m[2] / 0.1 }, n2[3] = { p.p_m[0] / 0.05, p.p_m[1] / 0.05, 0 };
        double bis[3];
        for (int i = 0; i < 3; ++i) bis[i] = -(n1[i] + n2[i]);
        const double bn = n3(bis);
        for (int i = 0; i < 3; ++i) bis[i] /= bn;
        assert_true(dist3(z, bis) < 1e-12);
        assert_true(fabs(o.work_rad - p.corner_rad / 2) < 1e-15);
        cmin = fmin(cmin, p.corner_rad);
        cmax = fmax(cmax, p.corner_rad);
        check_rotation(o.T);
    }
    /* the corner between the pipes, R/r = 2: 90° on the flanks, acos(r/R) = 60° at the crotch */
    assert_true(fabs(cmax - M_PI / 2) < 1e-3 && fabs(cmin - M_PI / 3) < 1e-3);
}

static void test_tool_rates(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    const wt_torch_cfg_f64 plain = { 0, 0, 0 }, tilted = { 25 * DEG, 15 * DEG, 0 }, bis = { 5 * DEG, -10 * DEG, 1 };
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_OK);
    check_tool_rates(&sm, 0.2, 0.05, 0.3, &plain, NULL);
    check_tool_rates(&sm, 0.2, 0.05, -0.3, &tilted, NULL);
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, 5000), WT_OK);
    for (int k = 1; k < 8; ++k) {
        check_tool_rates(&sm, 0.04 * k, 0.05, 0.2, &tilted, NULL);
        check_tool_rates(&sm, 0.04 * k, 0.05, -0.2, &bis, NULL); /* the work angle varies along the seam */
    }
    wt_weave_cfg_f64 wv;
    memset(&wv, 0, sizeof wv);
    wv.shape = WT_WEAVE_SINE;
    wv.amplitude_m = 0.003;
    wv.freq_hz = 1.5;
    check_tool_rates(&sm, 0.1, 0.02, 0.1, &bis, &wv);
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    d.u.curve.shape.kind = WT_SURF_SUPERELLIPSE;
    d.u.curve.shape.semi_m[1] = 0.03;
    d.step_m = 0.001;
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, 5000), WT_OK);
    for (int k = 1; k < 6; ++k) check_tool_rates(&sm, 0.04 * k, 0.01, 0.05, &tilted, NULL);
}

static void test_torch_bad_and_f32(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_OK);
    const wt_seam_point_f64 p = pt_at(&sm, 0.05);
    wt_torch_target_f64 o;
    const wt_torch_cfg_f64 b1 = { 86 * DEG, 0, 0 }, b2 = { 0, -90 * DEG, 0 }, b3 = { NAN, 0, 0 };
    assert_int_equal(wt_torch_target_at_f64(&p, &b1, 0.01, 0, NULL, &o), WT_E_ARG);
    assert_int_equal(wt_torch_target_at_f64(&p, &b2, 0.01, 0, NULL, &o), WT_E_ARG);
    assert_int_equal(wt_torch_target_at_f64(&p, &b3, 0.01, 0, NULL, &o), WT_E_NONFINITE);
    assert_int_equal(wt_torch_target_at_f64(&p, NULL, 0.01, 0, NULL, &o), WT_E_ARG);
    /* bisect + offset beyond 85° on a 90° corner */
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, 5000), WT_OK);
    const wt_seam_point_f64 q = pt_at(&sm, 0);
    const wt_torch_cfg_f64 b4 = { 45 * DEG, 0, 1 };
    assert_int_equal(wt_torch_target_at_f64(&q, &b4, 0.01, 0, NULL, &o), WT_E_ARG);
    /* f32 pose against f64 (float: 2e-6 on unit vectors) */
    static wt_seam_node_f32 t32[5000];
    static wt_seam_f32 s32;
    wt_seam_def_f32 f;
    wt_seam_def_default_f32(&f, WT_SEAM_SADDLE);
    assert_int_equal(wt_seam_init_f32(&s32, &f, t32, 5000), WT_OK);
    const wt_torch_cfg_f32 c32 = { 0.7853982f, 0.1f, 0 };
    const wt_torch_cfg_f64 c64 = { (double)0.7853982f, (double)0.1f, 0 };
    for (int k = 0; k < 50; ++k) {
        const double s = wt_seam_length_f64(&sm) * k / 50;
        wt_seam_point_f32 a;
        assert_int_equal(wt_seam_eval_f32(&s32, (float)s, &a), WT_OK);
        wt_torch_target_f32 oa;
        assert_int_equal(wt_torch_target_at_f32(&a, &c32, 0.01f, 0, NULL, &oa), WT_OK);
        const wt_seam_point_f64 b = pt_at(&sm, s);
        wt_torch_target_f64 ob;
        assert_int_equal(wt_torch_target_at_f64(&b, &c64, 0.01, 0, NULL, &ob), WT_OK);
        for (int i = 0; i < 12; ++i) assert_true(fabs(oa.T[i] - ob.T[i]) < 2e-6);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_convention), cmocka_unit_test(test_saddle_torch),
        cmocka_unit_test(test_tool_rates), cmocka_unit_test(test_torch_bad_and_f32),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
