/* The seam-tracking correction path (firmware/wt_corr.h) against an
 * analytic case: a straight nominal seam, an actual seam offset by a known
 * ramp (lateral, a rotated part) and a sine (vertical), a torch moving at
 * constant speed, features synthesised where the laser plane cuts the
 * actual seam, delivered late; the table's offset at the torch is compared
 * with the truth. Also: the pose history (interpolation, late features),
 * rejection, the blind distance, the rate limit, the configuration check. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "wt_corr.h"
#include "wt_linalg.h"

#define L_LOOK 0.03
#define STANDOFF 0.08
#define V 0.01

static wt_seam_f32 seam;
static wt_corr corr;

static void line_seam(void)
{
    wt_seam_def_f32 d;
    wt_seam_def_default_f32(&d, WT_SEAM_LINE);
    memset(d.u.line.A_m, 0, sizeof d.u.line.A_m);
    d.u.line.B_m[0] = 0.2f;
    d.u.line.B_m[1] = d.u.line.B_m[2] = 0.0f;
    memset(d.u.line.normal, 0, sizeof d.u.line.normal);
    d.u.line.normal[2] = 1.0f;
    assert_int_equal(wt_seam_init_f32(&seam, &d, NULL, 0), WT_OK);
}

/* the actual seam's offsets from the nominal one: lateral (us = +y) and vertical (ns = +z) */
static double lat(double s) { return 0.002 + 0.0174524 * s; }
static double ver(double s) { return 0.001 * sin(2 * M_PI * s / 0.1); }

/* world <- TCP on the nominal seam at s: x = t, z = −ns (into the work) */
static void tcp_at(double s, float T[16])
{
    const float M[16] = { 1, 0, 0, (float)s, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1 };
    memcpy(T, M, sizeof M);
}

/* TCP <- sensor: origin (L, 0, −standoff), x_s = tool y, y_s = −tool x, z_s = tool z */
static void mount(float M[16])
{
    const float A[16] = { 0, -1, 0, (float)L_LOOK, 1, 0, 0, 0, 0, 0, 1, (float)-STANDOFF, 0, 0, 0, 1 };
    memcpy(M, A, sizeof A);
}

/* The feature the sensor sees with the torch at s_t: the laser plane x = s_t + L. */
static wt_corr_feat feature_at(double t, double s_t)
{
    const double s = s_t + L_LOOK;
    const double c[3] = { s, lat(s), ver(s) };
    /* sensor origin and axes in the world: o = (s_t + L, 0, standoff); x_s = tool y = −y; z_s = tool z = −z */
    const double o[3] = { s_t + L_LOOK, 0, STANDOFF };
    wt_corr_feat f;
    f.t_acq_s = (float)t;
    f.found = 1;
    f.root_m[0] = (float)(-(c[1] - o[1]));
    f.root_m[1] = (float)(-(c[2] - o[2]));
    f.quality = 0.9f;
    return f;
}

static wt_corr_cfg cfg_std(void)
{
    wt_corr_cfg k;
    wt_corr_cfg_default(&k, (float)L_LOOK, 0.03f, 200.0f);
    mount(k.mount);
    k.max_rate_m_s = 1.0f;
    return k;
}

/* Drive the torch at V for t_end s: history every 1 ms, a feature every 5 ms
 * (0.5 ms off the history's grid) delivered 30 ms late. */
static void drive(double t_end)
{
    float T[16];
    int next = 0;
    for (int k = 0; k * 1e-3 <= t_end + 1e-9; ++k) {
        const double t = k * 1e-3;
        tcp_at(V * t, T);
        wt_corr_record(&corr, (float)t, (float)(V * t), T);
        for (;;) {
            const double ta = next * 5e-3 + 5e-4;
            if (ta + 0.03 > t) break;
            const wt_corr_feat f = feature_at(ta, V * ta);
            float sf;
            assert_int_equal(wt_corr_feature(&corr, &f, &sf), WT_CORR_USED);
            assert_true(fabs(sf - (V * ta + L_LOOK)) < 1e-5); /* the plane's crossing, s + look-ahead */
            ++next;
        }
    }
}

static void test_tracks_ramp_and_sine(void **state)
{
    (void)state;
    line_seam();
    const wt_corr_cfg k = cfg_std();
    assert_int_equal(wt_corr_cfg_check(&k), WT_OK);
    assert_int_equal(wt_corr_start(&corr, &k, &seam), WT_OK);
    drive(15.0); /* the torch to s = 0.15, the sensor saw up to 0.18 */
    double worst_lat = 0, worst_ver = 0, worst_slope = 0;
    for (double s = 0.035; s <= 0.15; s += 0.0037) { /* where the sensor has looked (from s = L on) */
        wt_seam_point_f32 pt;
        assert_int_equal(wt_corr_seam_at(&corr, (float)s, &pt), WT_OK);
        wt_corr_out o;
        wt_corr_offset(&corr, &pt, (float)V, 1.0f, &o);
        assert_true(o.have_data);
        worst_lat = fmax(worst_lat, fabs(o.target_m[0] - lat(s)));
        worst_ver = fmax(worst_ver, fabs(o.target_m[1] - ver(s)));
        worst_slope = fmax(worst_slope, fabs(o.slope[0] - 0.0174524));
        /* the applied offset in the world: us = +y, ns = +z */
        assert_true(fabs(o.off_m[1] - o.target_m[0]) < 1e-7 && fabs(o.off_m[2] - o.target_m[1]) < 1e-7);
        assert_true(fabs(o.v_m_s[1] - o.slope[0] * V) < 1e-9);
    }
    /* a linear fit over ±(h + bin) of a sine of amplitude A, wavenumber k is
     * biased by at most A k² (h + bin)² / 6 (the curvature times the mean x²) */
    const double k2 = pow(2 * M_PI / 0.1, 2), hb = 0.5 * k.window_m + k.bin_m;
    const double bias = 0.001 * k2 * hb * hb / 6;
    print_message("correction vs the actual seam: lateral ramp %.2f um, vertical sine %.2f um (bound %.2f), slope %.2e\n",
                  worst_lat * 1e6, worst_ver * 1e6, bias * 1e6, worst_slope);
    assert_true(worst_lat < 1.5e-6);  /* a ramp is fitted exactly (float) */
    assert_true(worst_ver < bias + 1e-6);
    assert_true(worst_slope < 2e-3);
    assert_int_equal(corr.n_rejected, 0);
    assert_int_equal(corr.n_dropped, 0);
    /* blind: the sensor has seen up to ≈ 0.18 + look-ahead margin; far ahead it is blind */
    assert_true(wt_corr_blind_m(&corr, 0.15f) == 0.0f);
    assert_true(wt_corr_blind_m(&corr, 0.17f) > 0.01f - 1e-6f);
}

static void test_history_and_rejections(void **state)
{
    (void)state;
    line_seam();
    const wt_corr_cfg k = cfg_std();
    assert_int_equal(wt_corr_start(&corr, &k, &seam), WT_OK);
    /* no history yet: late */
    wt_corr_feat f = feature_at(0.0, 0.0);
    assert_int_equal(wt_corr_feature(&corr, &f, NULL), WT_CORR_LATE);
    drive(1.0);
    const uint32_t used = corr.n_features;
    /* older than the history (128 entries of 1 ms) */
    f = feature_at(0.5, V * 0.5);
    assert_int_equal(wt_corr_feature(&corr, &f, NULL), WT_CORR_LATE);
    /* no joint, low quality, non-finite */
    f = feature_at(0.95, V * 0.95);
    f.found = 0;
    assert_int_equal(wt_corr_feature(&corr, &f, NULL), WT_CORR_NOT_FOUND);
    f.found = 1;
    f.quality = 0.1f;
    assert_int_equal(wt_corr_feature(&corr, &f, NULL), WT_CORR_NOT_FOUND);
    f.quality = 0.9f;
    f.root_m[0] = NAN;
    assert_int_equal(wt_corr_feature(&corr, &f, NULL), WT_CORR_NOT_FOUND);
    /* a joint 20 mm off the nominal seam: no plausible part */
    f = feature_at(0.95, V * 0.95);
    f.root_m[0] -= 0.02f;
    assert_int_equal(wt_corr_feature(&corr, &f, NULL), WT_CORR_NO_MATCH);
    assert_int_equal(corr.n_features, used);
    assert_int_equal(corr.n_rejected, 4);
    assert_int_equal(corr.n_dropped, 2);
}

static void test_rate_limit_and_hold(void **state)
{
    (void)state;
    line_seam();
    wt_corr_cfg k = cfg_std();
    k.max_rate_m_s = 0.02f;
    assert_int_equal(wt_corr_start(&corr, &k, &seam), WT_OK);
    wt_seam_point_f32 pt;
    wt_corr_seam_at(&corr, 0.0f, &pt);
    wt_corr_out o;
    /* nothing seen: held at 0 */
    wt_corr_offset(&corr, &pt, 0.0f, 1e-3f, &o);
    assert_false(o.have_data);
    assert_true(o.off_m[1] == 0.0f && o.target_norm_m == 0.0f);
    /* the torch at the start sees s = L: the start takes the nearest data ahead */
    drive(0.05);
    double prev[2] = { 0, 0 };
    for (int i = 0; i < 50; ++i) {
        wt_corr_offset(&corr, &pt, 0.0f, 1e-3f, &o);
        assert_true(o.have_data);
        const double step = hypot(o.off_m[1] - prev[0], o.off_m[2] - prev[1]);
        assert_true(step <= 0.02 * 1e-3 + 1e-9); /* 20 um per 1 ms cycle */
        prev[0] = o.off_m[1];
        prev[1] = o.off_m[2];
    }
    assert_true(fabs(hypot(prev[0], prev[1]) - 50 * 2e-5) < 1e-7);
    /* ... and reaches the target, then stays */
    for (int i = 0; i < 200; ++i) wt_corr_offset(&corr, &pt, 0.0f, 1e-3f, &o);
    assert_true(fabs(o.off_m[1] - o.target_m[0]) < 1e-7);
    assert_true(fabs(o.target_m[0] - lat(L_LOOK)) < 2e-5); /* the data ahead (constant extrapolation) */
    assert_true(fabs(corr.corr_max_m - sqrtf(o.target_m[0] * o.target_m[0] + o.target_m[1] * o.target_m[1])) < 1e-6);
}

static void test_cfg_check(void **state)
{
    (void)state;
    line_seam();
    wt_corr_cfg k = cfg_std();
    assert_int_equal(wt_corr_cfg_check(&k), WT_OK);
    wt_corr_cfg b = k;
    b.mount[0] = 2.0f; /* not a rotation */
    assert_int_equal(wt_corr_cfg_check(&b), WT_E_ARG);
    b = k;
    b.window_m = 0.5f * b.bin_m;
    assert_int_equal(wt_corr_cfg_check(&b), WT_E_ARG);
    b = k;
    b.lookahead_m = NAN;
    assert_int_equal(wt_corr_cfg_check(&b), WT_E_ARG);
    b = k;
    b.bin_m = 1e-4f; /* a ring of 25.6 mm: shorter than the look-ahead */
    assert_int_equal(wt_corr_cfg_check(&b), WT_E_ARG);
    b = k;
    b.window_m = 0.05f; /* 50 bins: fine */
    assert_int_equal(wt_corr_cfg_check(&b), WT_OK);
    b.bin_m = 5e-4f; /* 100 bins in the fit */
    assert_int_equal(wt_corr_cfg_check(&b), WT_E_ARG);
    b = k;
    b.max_dev_m = 0.5f * b.max_corr_m;
    assert_int_equal(wt_corr_cfg_check(&b), WT_E_ARG);
    b = k;
    b.enabled = 0;
    b.window_m = -1.0f;
    assert_int_equal(wt_corr_cfg_check(&b), WT_OK); /* not tracking: nothing to check */
    assert_int_equal(wt_corr_start(&corr, &k, NULL), WT_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tracks_ramp_and_sine),
        cmocka_unit_test(test_history_and_rejections),
        cmocka_unit_test(test_rate_limit_and_hold),
        cmocka_unit_test(test_cfg_check),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
