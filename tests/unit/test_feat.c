/* Joint-feature extraction (firmware/wt_feat.h) on synthetic profiles with
 * known truth (tests/feat/feat_synth.h: an independent 2-D ray caster):
 * root error and normal error against noise and outliers for corners
 * (60/90/120°, views ±15° off the bisector), lap, V-groove with and without
 * a root gap, square butt; profiles without a joint reported as such (flat,
 * ridge, noise, too few points, no gap, no step); determinism, invalid
 * points and bad arguments; and the host cost per profile. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "../feat/feat_synth.h"
#include "wt_feat.h"

#define DEGF 0.017453293f
#define NPTS 640

static float X[WT_FEAT_MAX_POINTS], Z[WT_FEAT_MAX_POINTS];
static wt_feat_work work;

static const fs_scan scan_std = { 0.08f, 0.02f, NPTS, 3e-5f, 0.0f, 0.02f };

typedef struct {
    double max_err, sum2, max_nerr;
    int n, found;
} stats;

static void acc(stats *s, const fs_joint *j, const wt_feat_result *r)
{
    if (!r->found) return;
    const double e = hypot((double)(r->root_m[0] - j->root[0]), (double)(r->root_m[1] - j->root[1]));
    const double ne = atan2(fabs((double)(r->normal[0] * j->normal[1] - r->normal[1] * j->normal[0])),
                            (double)(r->normal[0] * j->normal[0] + r->normal[1] * j->normal[1]));
    s->max_err = fmax(s->max_err, e);
    s->max_nerr = fmax(s->max_nerr, ne);
    s->sum2 += e * e;
    s->found++;
}

/* 200 random corners (root within ±3 mm lateral and ±5 mm depth of the
 * standoff, the view ±15° off the bisector) for one joint kind and scan. */
static stats campaign(int kind, float angle_deg, float gap, const fs_scan *sc, uint64_t seed)
{
    fs_rng g = { seed };
    stats s = { 0, 0, 0, 0, 0 };
    wt_feat_cfg c;
    wt_feat_cfg_default(&c, kind == 0 ? WT_FEAT_CORNER : kind == 1 ? WT_FEAT_LAP : kind == 2 ? WT_FEAT_VGROOVE
                                                                                              : WT_FEAT_BUTT);
    for (int k = 0; k < 200; ++k) {
        const float r[2] = { 0.006f * (fs_unif(&g) - 0.5f), sc->standoff_m + 0.01f * (fs_unif(&g) - 0.5f) };
        const float dev = 15.0f * DEGF * (2.0f * fs_unif(&g) - 1.0f);
        fs_joint j;
        const float th = angle_deg * DEGF;
        if (kind == 0) fs_corner(&j, r, th, -90.0f * DEGF + 0.5f * th + dev);
        else if (kind == 1) fs_lap(&j, r, 0.003f, -45.0f * DEGF + dev);
        else if (kind == 2) fs_vgroove(&j, r, th, 0.01f, gap, dev);
        else fs_butt(&j, r, gap, dev);
        fs_profile(&j, sc, &g, X, Z);
        wt_feat_result res;
        assert_int_equal(wt_feat_extract(&c, X, Z, (uint32_t)sc->points, &work, &res), WT_OK);
        s.n++;
        acc(&s, &j, &res);
    }
    return s;
}

static void report(const char *what, const stats *s)
{
    print_message("feat %-34s found %3d/%3d  root err max %6.1f um rms %6.1f um  normal err max %5.2f deg\n", what,
                  s->found, s->n, s->max_err * 1e6, s->found ? sqrt(s->sum2 / s->found) * 1e6 : 0.0,
                  s->max_nerr * 180 / M_PI);
}

static void test_corner_accuracy(void **state)
{
    (void)state;
    const float noises[] = { 0.0f, 1e-5f, 3e-5f, 5e-5f };
    for (int a = 0; a < 3; ++a) {
        const float ang = a == 0 ? 90.0f : a == 1 ? 60.0f : 120.0f;
        for (int in = 0; in < 4; ++in)
            for (int o = 0; o < 2; ++o) {
                fs_scan sc = scan_std;
                sc.noise_m = noises[in];
                sc.outliers = o ? 0.05f : 0.0f;
                const stats s = campaign(0, ang, 0, &sc, 100u + (uint64_t)(a * 10 + in * 2 + o));
                char what[80];
                snprintf(what, sizeof what, "corner %3.0f deg noise %2.0f um out %2.0f%%", (double)ang,
                         (double)noises[in] * 1e6, (double)sc.outliers * 100);
                report(what, &s);
                assert_int_equal(s.found, s.n);
                /* the bound at the stated noise (30 µm) and with 5 % outliers */
                if (noises[in] <= 3e-5f) assert_true(s.max_err <= 5e-5);
                if (noises[in] == 0.0f && !o) assert_true(s.max_err <= 2e-6);
                assert_true(s.max_nerr <= (noises[in] <= 3e-5f ? 0.5 : 1.0) * M_PI / 180);
            }
    }
}

static void test_other_joints(void **state)
{
    (void)state;
    for (int o = 0; o < 2; ++o) {
        fs_scan sc = scan_std;
        sc.outliers = o ? 0.05f : 0.0f;
        char what[80];
        stats s = campaign(1, 0, 0, &sc, 300u + (uint64_t)o);
        snprintf(what, sizeof what, "lap 3 mm noise 30 um out %2.0f%%", (double)sc.outliers * 100);
        report(what, &s);
        assert_int_equal(s.found, s.n);
        assert_true(s.max_err <= 5e-5);
        s = campaign(2, 60, 0, &sc, 310u + (uint64_t)o);
        snprintf(what, sizeof what, "vgroove 60 deg noise 30 um out %2.0f%%", (double)sc.outliers * 100);
        report(what, &s);
        assert_int_equal(s.found, s.n);
        assert_true(s.max_err <= 5e-5);
        /* with a root gap the root's depth is where a bevel's points end: sampled every column (31 µm
         * across, 54 µm along a 60° bevel), so one column of uncertainty per side remains */
        s = campaign(2, 60, 0.002f, &sc, 320u + (uint64_t)o);
        snprintf(what, sizeof what, "vgroove 60 deg gap 2 mm out %2.0f%%", (double)sc.outliers * 100);
        report(what, &s);
        assert_int_equal(s.found, s.n);
        assert_true(s.max_err <= 1e-4 && sqrt(s.sum2 / s.found) <= 3e-5);
        s = campaign(3, 0, 0.001f, &sc, 330u + (uint64_t)o);
        snprintf(what, sizeof what, "butt gap 1 mm out %2.0f%%", (double)sc.outliers * 100);
        report(what, &s);
        assert_int_equal(s.found, s.n);
        assert_true(s.max_err <= 5e-5);
    }
}

static wt_feat_result run(wt_feat_joint k, const fs_joint *j, const fs_scan *sc, uint64_t seed)
{
    fs_rng g = { seed };
    fs_profile(j, sc, &g, X, Z);
    wt_feat_cfg c;
    wt_feat_cfg_default(&c, k);
    wt_feat_result r;
    assert_int_equal(wt_feat_extract(&c, X, Z, (uint32_t)sc->points, &work, &r), WT_OK);
    return r;
}

static void test_no_joint(void **state)
{
    (void)state;
    fs_scan sc = scan_std;
    sc.outliers = 0.05f;
    fs_joint j;
    wt_feat_result r;
    /* a flat plate, tilted: no corner, no lap, no groove, no gap */
    for (int s = 0; s < 20; ++s) {
        fs_flat(&j, 0.08f, 0.02f * (float)(s - 10));
        r = run(WT_FEAT_CORNER, &j, &sc, 400u + (uint64_t)s);
        assert_int_equal(r.found, 0);
        assert_true(r.root_m[0] == 0.0f && r.root_m[1] == 0.0f && r.quality == 0.0f); /* never a point */
        assert_true(r.why == WT_FEAT_ONE_FACE || r.why == WT_FEAT_NO_FACE);
        assert_int_equal(run(WT_FEAT_LAP, &j, &sc, 410u + (uint64_t)s).found, 0);
        assert_int_equal(run(WT_FEAT_VGROOVE, &j, &sc, 420u + (uint64_t)s).found, 0);
        r = run(WT_FEAT_BUTT, &j, &sc, 430u + (uint64_t)s);
        assert_int_equal(r.found, 0);
        assert_int_equal(r.why, WT_FEAT_NO_GAP);
    }
    /* a ridge (the corner seen from outside) */
    const float root[2] = { 0.001f, 0.08f };
    fs_ridge(&j, root, 120.0f * DEGF);
    r = run(WT_FEAT_CORNER, &j, &sc, 440u);
    assert_int_equal(r.found, 0);
    assert_int_equal(r.why, WT_FEAT_CONVEX);
    /* pure spatter: points everywhere, no face */
    fs_rng g = { 450u };
    for (int i = 0; i < NPTS; ++i) {
        X[i] = 0.02f * (fs_unif(&g) - 0.5f);
        Z[i] = 0.06f + 0.04f * fs_unif(&g);
    }
    wt_feat_cfg c;
    wt_feat_cfg_default(&c, WT_FEAT_CORNER);
    assert_int_equal(wt_feat_extract(&c, X, Z, NPTS, &work, &r), WT_OK);
    assert_int_equal(r.found, 0);
    /* too few valid points: a mostly dropped profile */
    fs_corner(&j, root, 90.0f * DEGF, -45.0f * DEGF);
    sc.dropout = 0.97f;
    r = run(WT_FEAT_CORNER, &j, &sc, 460u);
    assert_int_equal(r.found, 0);
    assert_int_equal(r.why, WT_FEAT_TOO_FEW_POINTS);
    /* a lap whose plates are one plane */
    fs_lap(&j, root, 0.0f, -45.0f * DEGF);
    sc.dropout = 0.02f;
    r = run(WT_FEAT_LAP, &j, &sc, 470u);
    assert_int_equal(r.found, 0);
    /* a butt without gap */
    fs_butt(&j, root, 0.0f, 0.1f);
    r = run(WT_FEAT_BUTT, &j, &sc, 480u);
    assert_int_equal(r.found, 0);
    assert_int_equal(r.why, WT_FEAT_NO_GAP);
    assert_string_equal(wt_feat_why_str(WT_FEAT_CONVEX), "convex corner");
    assert_string_equal(wt_feat_joint_str(WT_FEAT_VGROOVE), "vgroove");
}

static void test_determinism_args(void **state)
{
    (void)state;
    fs_joint j;
    const float root[2] = { -0.002f, 0.083f };
    fs_corner(&j, root, 90.0f * DEGF, -40.0f * DEGF);
    fs_scan sc = scan_std;
    sc.outliers = 0.05f;
    fs_rng g = { 500u };
    fs_profile(&j, &sc, &g, X, Z);
    wt_feat_cfg c;
    wt_feat_cfg_default(&c, WT_FEAT_CORNER);
    wt_feat_result a, b;
    assert_int_equal(wt_feat_extract(&c, X, Z, NPTS, &work, &a), WT_OK);
    memset(&work, 0xA5, sizeof work);
    assert_int_equal(wt_feat_extract(&c, X, Z, NPTS, &work, &b), WT_OK);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(a.found, 1);
    assert_true(a.quality > 0.8f && a.quality <= 1.0f);
    assert_true(a.points > 600 && a.inliers <= a.points);
    /* non-finite points are skipped: Inf in some, the result still found */
    for (int i = 0; i < NPTS; i += 17) X[i] = INFINITY;
    assert_int_equal(wt_feat_extract(&c, X, Z, NPTS, &work, &b), WT_OK);
    assert_int_equal(b.found, 1);
    assert_true(b.points < a.points);
    /* bad arguments */
    assert_int_equal(wt_feat_extract(&c, X, Z, WT_FEAT_MAX_POINTS + 1, &work, &b), WT_E_ARG);
    assert_int_equal(wt_feat_extract(NULL, X, Z, 10, &work, &b), WT_E_ARG);
    assert_int_equal(wt_feat_extract(&c, X, NULL, 10, &work, &b), WT_E_ARG);
    wt_feat_cfg bad = c;
    bad.tol_m = 0;
    assert_int_equal(wt_feat_cfg_check(&bad), WT_E_ARG);
    bad = c;
    bad.hypotheses = 0;
    assert_int_equal(wt_feat_extract(&bad, X, Z, NPTS, &work, &b), WT_E_ARG);
    bad = c;
    bad.joint = WT_FEAT_JOINT_COUNT;
    assert_int_equal(wt_feat_cfg_check(&bad), WT_E_ARG);
    assert_int_equal(wt_feat_extract(&c, X, Z, 0, &work, &b), WT_OK);
    assert_int_equal(b.why, WT_FEAT_TOO_FEW_POINTS);
}

static void test_host_cost(void **state)
{
    (void)state;
    fs_joint j;
    const float root[2] = { 0.001f, 0.08f };
    fs_corner(&j, root, 90.0f * DEGF, -45.0f * DEGF);
    fs_scan sc = scan_std;
    sc.outliers = 0.05f;
    fs_rng g = { 600u };
    fs_profile(&j, &sc, &g, X, Z);
    wt_feat_cfg c;
    wt_feat_cfg_default(&c, WT_FEAT_CORNER);
    wt_feat_result r;
    double best = 1e9;
    for (int rep = 0; rep < 5; ++rep) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        for (int k = 0; k < 200; ++k) wt_feat_extract(&c, X, Z, NPTS, &work, &r);
        clock_gettime(CLOCK_MONOTONIC, &b);
        const double us = ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / 1e3 / 200;
        best = fmin(best, us);
    }
    print_message("feat: host %.1f us per 640-point corner profile (best of 5 × 200)\n", best);
    assert_int_equal(r.found, 1);
    assert_true(best < 5000); /* a wide guard: a loaded machine */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_corner_accuracy), cmocka_unit_test(test_other_joints),
        cmocka_unit_test(test_no_joint),        cmocka_unit_test(test_determinism_args),
        cmocka_unit_test(test_host_cost),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
