/* The seam/weave spec parser (host/seamspec.h): the demo specs, every kind,
 * placement keys and the placement flag, files with comments and line
 * numbers, and error messages that name the offending key. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "seamspec.h"
#include "wt_linalg.h"
#include "wt_test.h"

static wt_seamspec sp;
static char err[600];
static wt_seam_node_f64 tab[40000];
static wt_seam_f64 sm;

static void ok(const char *spec)
{
    if (wt_seamspec_parse(spec, NULL, &sp, err, sizeof err)) fail_msg("'%s': %s", spec, err);
    if (wt_seamspec_init_f64(&sp, &sm, tab, 40000, err, sizeof err)) fail_msg("'%s' init: %s", spec, err);
}

static void bad(const char *spec, const char *want)
{
    err[0] = 0;
    if (!wt_seamspec_parse(spec, NULL, &sp, err, sizeof err)) fail_msg("'%s' was accepted", spec);
    if (!strstr(err, want)) fail_msg("'%s': message '%s' lacks '%s'", spec, err, want);
}

static void test_demo_specs(void **state)
{
    (void)state;
    ok("helix R=0.05 b=0.01 turns=2");
    assert_int_equal(sp.def.kind, WT_SEAM_HELIX);
    assert_true(sp.def.u.helix.radius_m == 0.05 && sp.def.u.helix.pitch_m == 0.01 && sp.def.u.helix.turns == 2);
    assert_false(sp.has_placement);
    assert_true(fabs(wt_seam_length_f64(&sm) - 2 * sqrt(4 * M_PI * M_PI * 0.0025 + 1e-4)) < 1e-12);
    ok("saddle R=0.1 r=0.05 angle=90");
    assert_int_equal(sp.def.kind, WT_SEAM_SADDLE);
    assert_true(fabs(sp.def.u.saddle.angle_rad - M_PI / 2) < 1e-15);
    assert_true(fabs(sp.torch.work_rad - M_PI / 4) < 1e-15); /* the demo: 45° work angle by default */
    assert_true(fabs(sp.torch32.work_rad - (float)(M_PI / 4)) < 1e-7);
    assert_false(sp.has_placement);
    ok("line A=0.3,0,0.2 B=0.4,0.1,0.2");
    assert_true(sp.def.u.line.B_m[1] == 0.1 && sp.def32.u.line.B_m[1] == 0.1f);
    /* the bare kinds use their defaults */
    const char *kinds[] = { "line", "arc", "helix", "curve", "intersect", "isect", "saddle", "passes" };
    for (int i = 0; i < 8; ++i) ok(kinds[i]);
}

static void test_every_kind(void **state)
{
    (void)state;
    ok("arc C=0,0,0 normal=0,0,1 R=0.05 start=0 sweep=-270");
    assert_true(fabs(wt_seam_length_f64(&sm) - 0.05 * 1.5 * M_PI) < 1e-15);
    ok("arc P1=0.05,0,0 P2=0,0.05,0 P3=-0.05,0,0");
    assert_true(fabs(wt_seam_length_f64(&sm) - 0.05 * M_PI) < 1e-15);
    ok("arc R=0.05 sweep_rad=pi/2");
    assert_true(fabs(wt_seam_length_f64(&sm) - 0.05 * M_PI / 2) < 1e-15);
    ok("helix R=0.1 b=-0.02 start=90 length=0.5 l=0.1,0.2,0.3 hand=right");
    assert_true(wt_seam_length_f64(&sm) == 0.5 && sp.def.u.helix.right_handed == 1);
    assert_true(fabs(sp.def.u.helix.start_rad - M_PI / 2) < 1e-15);
    ok("curve shape=ellipse a=0.06 b=0.03 phi=30 c=0.1,0.05 dir=cw step=0.001");
    assert_true(sp.def.u.curve.dir == -1 && sp.def.step_m == 0.001);
    ok("curve shape=superellipse a=0.05 b=0.03 n=6");
    ok("curve R=0.04 length=0.1");
    assert_true(fabs(wt_seam_length_f64(&sm) - 0.1) < 1e-15);
    ok("intersect s1=cylinder s1.axis=1,0,0 s1.R=0.1 s2=plane s2.p=0,0,0.05 s2.n=0.2,0,1 start=0,0,0.1");
    ok("intersect s1=sphere s1.c=0,0,0 s1.R=0.1 s2=cylinder s2.p=0.05,0,0 s2.axis=0,0,1 s2.R=0.04 start=0.09,0,0.03 reverse=1");
    assert_int_equal(sp.def.u.isect.dir, -1);
    ok("intersect s1=cone s1.apex=0,0,0 s1.axis=0,0,1 s1.angle=30 s2=plane s2.p=0,0,0.1 start=0.05,0,0.1");
    ok("intersect s1=plane s1.n=0,0,1 s2=ellipse s2.a=0.05 s2.b=0.03 start=0.05,0,0");
    ok("intersect s1=plane s2=superellipse s2.a=0.05 s2.b=0.03 s2.exp=8 s2.flip=1 start=0.05,0,0 step=0.0005");
    ok("saddle R=0.15 r=0.06 angle=75 offset=0.03 reverse=yes step=0.001");
    ok("passes surf=cylinder s.axis=0,0,1 s.R=0.08 normal=0,0,1 first=0 spacing=0.005 count=5 along=1,0,0 from=-0.04 to=0.04 seed=-0.04,0.07,0");
    assert_int_equal(wt_seam_segments_f64(&sm), 9);
    ok("passes surf=sphere s.R=0.1 normal=0,0,1 first=0.01 spacing=0.01 count=3 along=1,0,0 from=-0.03 to=0.03 seed=-0.03,0.09,0.01");
    /* torch keys */
    ok("line work_angle=30 travel_angle=-10");
    assert_true(fabs(sp.torch.work_rad - M_PI / 6) < 1e-15 && fabs(sp.torch.travel_rad + M_PI / 18) < 1e-15);
    ok("saddle bisect=1");
    assert_true(sp.torch.bisect == 1 && sp.torch.work_rad == 0); /* offset from the bisector */
    ok("saddle bisect=1 work_angle_rad=0.1");
    assert_true(sp.torch.work_rad == 0.1);
}

static void test_placement(void **state)
{
    (void)state;
    ok("helix origin=0.4,0.1,0.2 rot=0,0,pi/2");
    assert_true(sp.has_placement);
    double T[16];
    const double p[3] = { 0.4, 0.1, 0.2 }, r[3] = { 0, 0, M_PI / 2 };
    wt_tf_from_pose_f64(p, r, T);
    for (int i = 0; i < 16; ++i) assert_true(fabs(sp.def.place[i] - T[i]) < 1e-15);
    /* the seam point is placed */
    wt_seam_point_f64 q;
    assert_int_equal(wt_seam_eval_f64(&sm, 0, &q), WT_OK);
    assert_true(fabs(q.p_m[0] - 0.4) < 1e-15 && fabs(q.p_m[1] - 0.15) < 1e-15 && fabs(q.p_m[2] - 0.2) < 1e-15);
    ok("helix rot=0.1,0,0");
    assert_true(sp.has_placement);
    ok("helix frame=world");
    assert_true(sp.has_placement);
    ok("helix frame=work");
    assert_false(sp.has_placement);
    /* no placement keys: put at the robot's work origin */
    ok("helix");
    float wo[16];
    for (int i = 0; i < 16; ++i) wo[i] = (i % 5 == 0) ? 1.0f : 0.0f;
    wo[3] = 0.45f; wo[7] = 0.1f; wo[11] = 0.1f;
    wt_seamspec_place_default(&sp, wo);
    assert_true(sp.def.place[3] == (double)0.45f && sp.def32.place[11] == 0.1f);
    ok("helix origin=1,2,3");
    wt_seamspec_place_default(&sp, wo);
    assert_true(sp.def.place[3] == 1 && sp.def32.place[7] == 2.0f); /* unchanged */
    bad("helix frame=world origin=0,0,1", "frame=world cannot be combined");
}

static void test_errors(void **state)
{
    (void)state;
    bad("helix R=-1", "helix: R=-1: must be > 0");
    bad("helix R=0", "R=0: must be > 0");
    bad("helix R=abc", "R=abc: not a number");
    bad("helix R=nan", "R=nan: not a finite number");
    bad("helix Q=1", "unknown key 'Q'");
    bad("helix R=0.1 R=0.2", "R= given twice");
    bad("helix R", "'R': expected key=value");
    bad("helix turns=1 length=0.2", "turns= and length= given");
    bad("helix hand=up", "hand=up: must be one of left, right");
    bad("helix start=10 start_rad=0.1", "start and start_rad given");
    bad("spiral R=1", "unknown seam kind 'spiral'");
    bad("", "empty spec");
    bad("R=0.05 helix", "must start with the seam kind");
    bad("line A=0,0,0 B=0,0,0", "B: equals A (a zero-length line)");
    bad("line A=0,0", "A=0,0: has 2 values, expected 3");
    bad("line A=0,0,0,1", "A=0,0,0,1: has more than 3 values");
    bad("line B=1,,2", "not a comma-separated list");
    bad("line normal=1,0,0", "normal: parallel to the line");
    bad("line normal=0,0,0", "normal=0,0,0: must be a non-zero vector");
    bad("arc sweep=0", "sweep: must be non-zero");
    bad("arc P1=0,0,0 P2=1,0,0 P3=2,0,0", "collinear");
    bad("arc P1=0,0,0 P2=1,0,0", "missing key P3=");
    bad("arc P1=0,0,0 P2=1,0,0 P3=0,1,0 R=1", "R= cannot be combined");
    bad("saddle R=0.1 r=0.2", "r=0.2: the branch radius must be smaller than the main pipe's R=0.1");
    bad("saddle r=0.1", "r=0.1: the branch radius must be smaller");
    bad("saddle offset=0.06", "offset=0.06: |offset| + r must be smaller than R");
    bad("saddle angle=120", "angle: must be in [5, 90] degrees");
    bad("curve shape=square", "shape=square: must be one of circle, ellipse, superellipse");
    bad("curve shape=ellipse a=0.05", "missing key b=");
    bad("curve shape=superellipse a=0.05 b=0.03 n=2", "n: the superellipse exponent must be in [4, 32]");
    bad("curve dir=up", "dir=up: must be one of ccw, cw");
    bad("intersect s1=sphere start=0,0,0", "missing key s1.R=");
    bad("intersect s1=torus", "s1=torus: must be one of plane, sphere");
    bad("intersect s1.R=0.1", "s1.R= given without s1=KIND");
    bad("intersect s1=sphere s1.R=0.1 s2=plane", "missing key start=");
    bad("intersect s1=cone s1.angle=95 s2=plane start=0,0,1", "s1.angle: the half angle must be in (0, 90)");
    bad("intersect s1=sphere s1.R=0.1 s1.c=0,0,0 s1.p=0,0,0 s2=plane start=0,0,0", "s1.p= and s1.c= given: use one");
    bad("passes spacing=0", "spacing=0: must not be 0");
    bad("passes count=0", "count=0: must be in 1 … 32");
    bad("passes count=2.5", "count=2.5: not an integer");
    bad("passes from=0.1 to=0.1", "to=: must differ from from=");
    bad("passes along=0,1,0", "along: parallel to the cutting-plane normal");
    bad("line step=0.001", "unknown key 'step'"); /* only traced kinds have a step */
    bad("saddle work_angle=90", "work_angle: must be within ±85 degrees");
    bad("line bisect=2", "bisect=2: must be one of");
    /* geometry the firmware rejects: a message naming the status and the key */
    assert_int_equal(wt_seamspec_parse("intersect s1=sphere s1.R=0.1 s2=plane s2.p=0,0,0.5 start=0,0,0.5", NULL, &sp, err,
                                       sizeof err), 0);
    assert_int_equal(wt_seamspec_init_f64(&sp, &sm, tab, 40000, err, sizeof err), -1);
    assert_non_null(strstr(err, "start=: the surfaces do not meet"));
    assert_non_null(strstr(err, "no-intersection"));
    assert_int_equal(wt_seamspec_parse("curve R=0.004", NULL, &sp, err, sizeof err), 0);
    assert_int_equal(wt_seamspec_init_f64(&sp, &sm, tab, 40000, err, sizeof err), -1);
    assert_non_null(strstr(err, "step="));
    assert_int_equal(wt_seamspec_parse("saddle", NULL, &sp, err, sizeof err), 0);
    assert_int_equal(wt_seamspec_init_f64(&sp, &sm, tab, 20, err, sizeof err), -1);
    assert_non_null(strstr(err, "within 20 nodes"));
}

static void test_file(void **state)
{
    (void)state;
    char path[] = "/tmp/wt_seamspec_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char *text = "# the demo saddle\nsaddle   # kind first\n  R=0.1\n  r=0.05   # branch\n\n  angle=90\n"
                       "  work_angle=45\n";
    assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
    close(fd);
    assert_int_equal(wt_seamspec_load(path, &sp, err, sizeof err), 0);
    assert_int_equal(sp.def.kind, WT_SEAM_SADDLE);
    assert_true(sp.def.u.saddle.r_branch_m == 0.05);
    /* an error names FILE:LINE and the key */
    FILE *f = fopen(path, "w");
    fputs("helix\n R=0.05\n\n b=zzz\n", f);
    fclose(f);
    assert_int_equal(wt_seamspec_load(path, &sp, err, sizeof err), -1);
    char want[200];
    snprintf(want, sizeof want, "%s:4: helix: b=zzz: not a number", path);
    if (!strstr(err, want)) fail_msg("'%s' lacks '%s'", err, want);
    f = fopen(path, "w");
    fputs("helix\n Q=1\n", f);
    fclose(f);
    assert_int_equal(wt_seamspec_load(path, &sp, err, sizeof err), -1);
    snprintf(want, sizeof want, "%s:2: helix: unknown key 'Q'", path);
    assert_non_null(strstr(err, want));
    unlink(path);
    assert_int_equal(wt_seamspec_load("/nonexistent/x.seam", &sp, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
}

static void test_weave_spec(void **state)
{
    (void)state;
    wt_weave_cfg_f64 w;
    wt_weave_cfg_f32 w32;
    assert_int_equal(wt_weavespec_parse("zigzag width=0.004 freq=2", 0.01, &w, &w32, err, sizeof err), 0);
    assert_true(w.shape == WT_WEAVE_ZIGZAG && w.amplitude_m == 0.002 && w.freq_hz == 2);
    assert_true(fabs(w.ramp_m - 0.005) < 1e-15); /* one period of travel at 10 mm/s */
    assert_true(w32.amplitude_m == 0.002f);
    assert_int_equal(wt_weavespec_parse("trapezoid amp=0.003 length=0.006 dwell=0.001 height=0.001 bias=-0.0005", 0.01,
                                        &w, &w32, err, sizeof err), 0);
    assert_true(w.dwell_left == 0.001 && w.dwell_centre == 0.001 && w.dwell_right == 0.001 && w.ramp_m == 0.006);
    assert_int_equal(wt_weavespec_parse("sine dwell_left=0.05 dwell_right=0.05 ramp=0", 0.01, &w, &w32, err, sizeof err), 0);
    assert_true(w.freq_hz == 2 && w.ramp_m == 0); /* defaults */
    assert_int_equal(wt_weavespec_parse("wiggle amp=1", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown weave shape 'wiggle'"));
    assert_int_equal(wt_weavespec_parse("sine amp=0.001 width=0.002", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "amp= and width= given"));
    assert_int_equal(wt_weavespec_parse("sine freq=2 length=0.01", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "freq= and length= given"));
    assert_int_equal(wt_weavespec_parse("sine freq=2 dwell=0.2", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "dwells leave no time"));
    assert_int_equal(wt_weavespec_parse("sine amp=-1", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "amp=-1: must be within [0.0001, 0.05] m"));
    assert_int_equal(wt_weavespec_parse("circle round=0.9", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "round=0.9: must be 0 or within [0.01, 0.5]"));
    /* the issue's cases: magnitudes from the range table, units on the values */
    assert_int_equal(wt_weavespec_parse("sine ramp=1e-300", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "ramp=1e-300: must be 0 or within [0.001, 10] m"));
    assert_int_equal(wt_weavespec_parse("sine amp=2", 0.01, &w, &w32, err, sizeof err), -1); /* metres meant as mm */
    assert_non_null(strstr(err, "amp=2: must be within [0.0001, 0.05] m"));
    assert_int_equal(wt_weavespec_parse("sine amp=2mm freq=3Hz ramp=1cm", 0.01, &w, &w32, err, sizeof err), 0);
    assert_true(fabs(w.amplitude_m - 0.002) < 1e-15 && w.freq_hz == 3 && fabs(w.ramp_m - 0.01) < 1e-15);
    assert_int_equal(wt_weavespec_parse("sine dwell=50ms", 0.01, &w, &w32, err, sizeof err), 0);
    assert_true(fabs(w.dwell_left - 0.05) < 1e-15);
    assert_int_equal(wt_weavespec_parse("sine length=5mm dwell=1mm", 0.01, &w, &w32, err, sizeof err), 0);
    assert_true(fabs(w.dwell_right - 0.001) < 1e-15); /* distance-based: dwells in length */
    assert_int_equal(wt_weavespec_parse("sine length=5mm dwell=1s", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "dwell=1s: not in a unit of length"));
    assert_int_equal(wt_weavespec_parse("sine amp=2deg", 0.01, &w, &w32, err, sizeof err), -1);
    assert_non_null(strstr(err, "amp=2deg: not in a unit of length (m, cm, mm, um, in)"));
}

/* random specs from a vocabulary (seed 8080): parse never crashes; accepted
 * specs either fail init with a status or evaluate to finite values */
static void test_fuzz(void **state)
{
    (void)state;
    static const char *const kinds[] = { "line", "arc", "helix", "curve", "intersect", "saddle", "passes", "spiral" };
    static const char *const keys[] = { "A", "B", "R", "r", "b", "turns", "angle", "offset", "normal", "C", "sweep",
                                        "start", "shape", "a", "n", "s1", "s2", "s1.R", "s2.p", "s.R", "surf",
                                        "count", "spacing", "from", "to", "origin", "rot", "step", "length", "dir",
                                        "P1", "P2", "P3", "work_angle", "bisect", "reverse", "hand", "c" };
    static const char *const vals[] = { "0", "1", "-1", "0.05", "0.1", "1e-9", "1e9", "nan", "inf", "pi/2", "0,0,1",
                                        "1,0,0", "0.05,0", "0,0", "1,2", "sphere", "plane", "cylinder", "cone",
                                        "superellipse", "ellipse", "circle", "ccw", "right", "x", "", ",", "0.2,0.1,0" };
    wt_rng g;
    wt_rng_seed(&g, 8080);
    static wt_seam_node_f64 small[2000];
    int accepted = 0, built = 0;
    for (int it = 0; it < 1500; ++it) {
        char spec[512];
        int len = snprintf(spec, sizeof spec, "%s", kinds[wt_rng_u64(&g) % 8]);
        const int nk = (int)(wt_rng_u64(&g) % 6);
        for (int k = 0; k < nk; ++k)
            len += snprintf(spec + len, sizeof spec - (size_t)len, " %s=%s", keys[wt_rng_u64(&g) % 38],
                            vals[wt_rng_u64(&g) % 28]);
        if (wt_seamspec_parse(spec, NULL, &sp, err, sizeof err)) {
            assert_true(strlen(err) > 0);
            continue;
        }
        ++accepted;
        if (wt_seamspec_init_f64(&sp, &sm, small, 2000, err, sizeof err)) continue;
        ++built;
        const double L = wt_seam_length_f64(&sm);
        assert_true(L > 0 && isfinite(L));
        for (int k = 0; k <= 8; ++k) {
            wt_seam_point_f64 p;
            assert_int_equal(wt_seam_eval_f64(&sm, L * k / 8, &p), WT_OK);
            for (int i = 0; i < 3; ++i) assert_true(isfinite(p.p_m[i]) && isfinite(p.t[i]) && isfinite(p.dW[i]));
            assert_true(isfinite(p.kappa_per_m) && isfinite(p.tau_per_m));
        }
    }
    print_message("  fuzz: %d of 1500 specs accepted, %d built\n", accepted, built);
    assert_true(accepted > 100 && built > 50); /* the vocabulary reaches the builders */
}

/* Lengths, points and angles take units (host/units.h): the same seam as in SI. */
static void test_units(void **state)
{
    (void)state;
    static const char *const pairs[][2] = {
        { "helix R=50mm b=1cm turns=2", "helix R=0.05 b=0.01 turns=2" },
        { "line A=300mm,0,200mm B=0.4,100mm,0.2", "line A=0.3,0,0.2 B=0.4,0.1,0.2" },
        { "saddle R=100mm r=5cm angle=1.5707963267948966rad", "saddle R=0.1 r=0.05 angle=90" },
        { "line A=0,0,0 B=1,0,0 origin=10mm,0,0 rot=0,0,90deg", "line A=0,0,0 B=1,0,0 origin=0.01,0,0 rot=0,0,pi/2" },
        { "passes first=2mm spacing=4mm count=3", "passes first=0.002 spacing=0.004 count=3" },
    };
    static wt_seamspec a, b;
    char e[600];
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; ++i) {
        if (wt_seamspec_parse(pairs[i][0], NULL, &a, e, sizeof e)) fail_msg("'%s': %s", pairs[i][0], e);
        if (wt_seamspec_parse(pairs[i][1], NULL, &b, e, sizeof e)) fail_msg("'%s': %s", pairs[i][1], e);
        const double *x = (const double *)&a.def, *y = (const double *)&b.def;
        for (size_t k = 0; k < sizeof a.def / sizeof(double); ++k)
            if (fabs(x[k] - y[k]) > 1e-12 * (1 + fabs(y[k]))) fail_msg("'%s' differs from '%s' at %zu", pairs[i][0], pairs[i][1], k);
    }
    bad("helix R=50deg", "R=50deg: not in a unit of length (m, cm, mm, um, in)");
    bad("helix R=0.05 turns=2mm", "turns=2mm: not a number");
    bad("line A=0,0,1deg B=1,0,0", "A=0,0,1deg: '1deg' is not in a unit of length");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_demo_specs), cmocka_unit_test(test_every_kind), cmocka_unit_test(test_placement),
        cmocka_unit_test(test_errors),     cmocka_unit_test(test_file),       cmocka_unit_test(test_weave_spec),
        cmocka_unit_test(test_fuzz),
        cmocka_unit_test(test_units),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
