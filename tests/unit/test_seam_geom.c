/* Analytic seams (line, arc, helix): closed forms written here independently
 * (ERRATA §4.2 for the helix), frame invariants, derivatives against finite
 * differences, placement, f32 against f64, bad parameters. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "seam_checks.h"
#include "wt_linalg.h"
#include "wt_seam.h"
#include "wt_test.h"

static void init_ok(wt_seam_f64 *sm, const wt_seam_def_f64 *d)
{
    const wt_status st = wt_seam_init_f64(sm, d, NULL, 0);
    if (st != WT_OK) fail_msg("init: %s", wt_status_str(st));
}

/* helix, paper form: p(φ) = (R cos φ, bφ/2π, R sin φ); closed forms of the
 * trihedral and of κ = R/(R²+c²), |τ| = c/(R²+c²) (sign: see wt_seam.h) */
static void test_helix_closed_form(void **state)
{
    (void)state;
    const double Rs[] = { 0.05, 0.2, 0.01 }, bs[] = { 0.01, 0.1, -0.004 };
    for (int c = 0; c < 3; ++c)
        for (int hand = 0; hand < 2; ++hand) {
            wt_seam_def_f64 d;
            wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
            const double R = Rs[c], b = bs[c], cc = b / (2 * M_PI), w = sqrt(R * R + cc * cc), phi0 = 0.3;
            d.u.helix.radius_m = R;
            d.u.helix.pitch_m = b;
            d.u.helix.turns = 1.5;
            d.u.helix.start_rad = phi0;
            d.u.helix.right_handed = hand;
            d.u.helix.l_m[0] = 0.01; d.u.helix.l_m[1] = -0.02; d.u.helix.l_m[2] = 0.03;
            wt_seam_f64 sm;
            init_ok(&sm, &d);
            /* length: turns · sqrt(4π²R² + b²) */
            assert_true(fabs(wt_seam_length_f64(&sm) - 1.5 * sqrt(4 * M_PI * M_PI * R * R + b * b)) < 1e-12);
            const double h = hand ? -1 : 1;
            const double kap = R / (R * R + cc * cc), tau = -h * cc / (R * R + cc * cc);
            for (int k = 0; k <= 40; ++k) {
                const double s = wt_seam_length_f64(&sm) * k / 40;
                const wt_seam_point_f64 p = pt_at(&sm, s);
                const double ph = phi0 + 2 * M_PI * s / sqrt(4 * M_PI * M_PI * R * R + b * b); /* φ̇ = 2πv/√… */
                const double pos[3] = { R * cos(ph) - 0.01, b * ph / (2 * M_PI) + 0.02, h * R * sin(ph) - 0.03 };
                const double t[3] = { -R * sin(ph) / w, cc / w, h * R * cos(ph) / w };
                const double n[3] = { -cos(ph), 0, -h * sin(ph) }; /* at the axis */
                double bb[3];
                x3(t, n, bb);
                /* 1e-12: double rounding of a few trig evaluations */
                assert_true(dist3(p.p_m, pos) < 1e-12);
                assert_true(dist3(p.t, t) < 1e-12);
                assert_true(dist3(p.n, n) < 1e-12);
                assert_true(dist3(p.b, bb) < 1e-12);
                assert_true(fabs(p.kappa_per_m - kap) < 1e-12 * kap);
                assert_true(fabs(p.tau_per_m - tau) < 1e-12 * kap);
                assert_true(fabs(fabs(p.tau_per_m) - fabs(cc) / (R * R + cc * cc)) < 1e-12 * kap);
                /* ns = the pipe's outward normal = −e_N */
                const double out[3] = { -n[0], -n[1], -n[2] };
                assert_true(dist3(p.ns, out) < 1e-12);
                check_frames_f64(&p, 1e-14, "helix");
                if (s > 1e-3 && s < wt_seam_length_f64(&sm) - 1e-3) check_point_fd(&sm, s, 1e-4, TOL_FD_ANALYTIC);
            }
            /* the Darboux vector: ω = ṡ(τ t + κ b), checked in time */
            check_motion_fd(&sm, 0.3 * wt_seam_length_f64(&sm), 0.01, 0.02, 1e-7);
            check_motion_fd(&sm, 0.6 * wt_seam_length_f64(&sm), 0.05, -0.3, 1e-7);
        }
}

/* The ERRATA relation φ̇ = 2πv/sqrt(4π²R² + b²) through the motion: |ẋ*| = v */
static void test_helix_speed(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX); /* the demo: R 0.05, b 0.01, 2 turns */
    wt_seam_f64 sm;
    init_ok(&sm, &d);
    const double v = 0.01, R = 0.05, b = 0.01;
    const wt_seam_point_f64 p = pt_at(&sm, 0.2);
    wt_seam_motion_f64 m;
    assert_int_equal(wt_seam_motion_at_f64(&p, v, 0, &m), WT_OK);
    assert_true(fabs(n3(m.v) - v) < 1e-15);
    /* φ̇ from the velocity: the (x, z) components turn at rate φ̇ on radius R */
    const double phidot = sqrt(m.v[0] * m.v[0] + m.v[2] * m.v[2]) / R;
    assert_true(fabs(phidot - 2 * M_PI * v / sqrt(4 * M_PI * M_PI * R * R + b * b)) < 1e-12);
    /* ẍ* = v² κ e_N points at the axis */
    const double kap = R / (R * R + pow(b / (2 * M_PI), 2));
    assert_true(fabs(n3(m.a) - v * v * kap) < 1e-15);
    assert_true(fabs(d3(m.a, p.p_m) + n3(m.a) * R) < 1e-15); /* a ∥ −(x, 0, z) */
}

static void test_line(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    const double A[3] = { 0.3, 0, 0.2 }, B[3] = { 0.4, 0.1, 0.2 };
    memcpy(d.u.line.A_m, A, sizeof A);
    memcpy(d.u.line.B_m, B, sizeof B);
    wt_seam_f64 sm;
    init_ok(&sm, &d);
    const double L = sqrt(0.02);
    assert_true(fabs(wt_seam_length_f64(&sm) - L) < 1e-15);
    for (int k = 0; k <= 10; ++k) {
        const double s = L * k / 10;
        const wt_seam_point_f64 p = pt_at(&sm, s);
        const double want[3] = { 0.3 + 0.1 * s / L, 0.1 * s / L, 0.2 };
        assert_true(dist3(p.p_m, want) < 1e-15);
        check_frames_f64(&p, 1e-15, "line");
        /* κ = 0: the frame is fixed (e_B = the reference normal, default z) — no NaN */
        assert_true(p.kappa_per_m == 0 && p.tau_per_m == 0);
        const double z[3] = { 0, 0, 1 };
        assert_true(dist3(p.b, z) < 1e-15 && dist3(p.ns, z) < 1e-15);
        wt_seam_motion_f64 m;
        wt_seam_motion_at_f64(&p, 0.01, 0.05, &m);
        assert_true(n3(m.w) == 0 && n3(m.dw) == 0);
        assert_true(fabs(d3(m.a, p.t) - 0.05) < 1e-15);
    }
    /* a vertical line: default normal falls back to x, still orthonormal */
    const double A2[3] = { 0, 0, 0 }, B2[3] = { 0, 0, 0.2 };
    memcpy(d.u.line.A_m, A2, sizeof A2);
    memcpy(d.u.line.B_m, B2, sizeof B2);
    init_ok(&sm, &d);
    wt_seam_point_f64 p = pt_at(&sm, 0.1);
    check_frames_f64(&p, 1e-15, "vertical line");
    /* explicit reference normal (projected ⊥ the line) */
    const double nr[3] = { 0, 1, 1 };
    memcpy(d.u.line.normal, nr, sizeof nr);
    init_ok(&sm, &d);
    p = pt_at(&sm, 0.1);
    const double y[3] = { 0, 1, 0 };
    assert_true(dist3(p.ns, y) < 1e-15);
}

static void test_arc(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 424242);
    for (int trial = 0; trial < 20; ++trial) {
        wt_seam_def_f64 d;
        wt_seam_def_default_f64(&d, WT_SEAM_ARC);
        wt_seam_arc_def_f64 *a = &d.u.arc;
        for (int i = 0; i < 3; ++i) { a->centre_m[i] = wt_rng_uniform(&g, -0.5, 0.5); a->normal[i] = wt_rng_uniform(&g, -1, 1); }
        a->radius_m = wt_rng_uniform(&g, 0.01, 0.3);
        a->start_rad = wt_rng_uniform(&g, -3, 3);
        a->sweep_rad = wt_rng_uniform(&g, 1, 6) * (wt_rng_uniform(&g, 0, 1) < 0.5 ? -1 : 1);
        wt_seam_f64 sm;
        init_ok(&sm, &d);
        const double R = a->radius_m, sg = a->sweep_rad > 0 ? 1 : -1;
        assert_true(fabs(wt_seam_length_f64(&sm) - R * fabs(a->sweep_rad)) < 1e-14);
        double k[3];
        memcpy(k, a->normal, sizeof k);
        const double kn = n3(k);
        for (int i = 0; i < 3; ++i) k[i] /= kn;
        for (int j = 0; j <= 16; ++j) {
            const double s = wt_seam_length_f64(&sm) * j / 16;
            const wt_seam_point_f64 p = pt_at(&sm, s);
            double r[3] = { p.p_m[0] - a->centre_m[0], p.p_m[1] - a->centre_m[1], p.p_m[2] - a->centre_m[2] };
            assert_true(fabs(n3(r) - R) < 1e-14);  /* on the circle */
            assert_true(fabs(d3(r, k)) < 1e-14);   /* in the plane */
            /* counter-clockwise about the normal for sweep > 0: t = sg · k × r̂ */
            double kr[3];
            x3(k, r, kr);
            for (int i = 0; i < 3; ++i) kr[i] *= sg / R;
            assert_true(dist3(kr, p.t) < 1e-13);
            /* signed curvature: κ = sg/R with e_B = the normal */
            assert_true(fabs(p.kappa_per_m - sg / R) < 1e-12 / R);
            assert_true(dist3(p.b, k) < 1e-14);
            check_frames_f64(&p, 1e-14, "arc");
            if (s > 1e-3 && s < wt_seam_length_f64(&sm) - 1e-3) check_point_fd(&sm, s, 1e-4, TOL_FD_ANALYTIC);
        }
        check_motion_fd(&sm, wt_seam_length_f64(&sm) / 2, 0.02, 0.1, 1e-7);
    }
}

static void test_arc_three_points(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_ARC);
    /* three points of the circle centre (0.1, 0.2, 0.3), radius 0.05, in the x–y plane: 30°, 100°, 250° */
    const double c[3] = { 0.1, 0.2, 0.3 }, R = 0.05, ang[3] = { 30, 100, 250 };
    double *P[3] = { d.u.arc.P1_m, d.u.arc.P2_m, d.u.arc.P3_m };
    for (int i = 0; i < 3; ++i) {
        P[i][0] = c[0] + R * cos(ang[i] * M_PI / 180);
        P[i][1] = c[1] + R * sin(ang[i] * M_PI / 180);
        P[i][2] = c[2];
    }
    d.u.arc.three_points = 1;
    wt_seam_f64 sm;
    init_ok(&sm, &d);
    assert_true(fabs(wt_seam_length_f64(&sm) - R * 220 * M_PI / 180) < 1e-14);
    wt_seam_point_f64 p = pt_at(&sm, 0);
    assert_true(dist3(p.p_m, P[0]) < 1e-14);
    p = pt_at(&sm, wt_seam_length_f64(&sm));
    assert_true(dist3(p.p_m, P[2]) < 1e-14);
    p = pt_at(&sm, R * 70 * M_PI / 180);
    assert_true(dist3(p.p_m, P[1]) < 1e-14); /* passes through P2 */
    /* reversed order: clockwise about +z, or ccw about −z */
    memcpy(d.u.arc.P1_m, P[2], sizeof(double) * 3);
    const double P1[3] = { c[0] + R * cos(ang[0] * M_PI / 180), c[1] + R * sin(ang[0] * M_PI / 180), c[2] };
    memcpy(d.u.arc.P3_m, P1, sizeof P1);
    init_ok(&sm, &d);
    assert_true(fabs(wt_seam_length_f64(&sm) - R * 220 * M_PI / 180) < 1e-14);
    /* collinear points */
    d.u.arc.P2_m[0] = (d.u.arc.P1_m[0] + d.u.arc.P3_m[0]) / 2;
    d.u.arc.P2_m[1] = (d.u.arc.P1_m[1] + d.u.arc.P3_m[1]) / 2;
    d.u.arc.P2_m[2] = (d.u.arc.P1_m[2] + d.u.arc.P3_m[2]) / 2;
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_ARG);
}

/* Placement: the world seam is place · (workpiece seam), vectors rotated. */
static void test_placement(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    wt_seam_f64 a, b;
    init_ok(&a, &d);
    const double pos[3] = { 0.4, -0.1, 0.25 }, rv[3] = { 0.3, -1.2, 0.7 };
    wt_tf_from_pose_f64(pos, rv, d.place);
    init_ok(&b, &d);
    for (int k = 0; k <= 10; ++k) {
        const double s = 0.06 * k;
        const wt_seam_point_f64 p = pt_at(&a, s), q = pt_at(&b, s);
        double want[3];
        for (int i = 0; i < 3; ++i)
            want[i] = d.place[4 * i] * p.p_m[0] + d.place[4 * i + 1] * p.p_m[1] + d.place[4 * i + 2] * p.p_m[2] + d.place[4 * i + 3];
        assert_true(dist3(q.p_m, want) < 1e-15);
        const double *vp[4] = { p.t, p.n, p.ns, p.dW }, *vq[4] = { q.t, q.n, q.ns, q.dW };
        for (int j = 0; j < 4; ++j) {
            for (int i = 0; i < 3; ++i)
                want[i] = d.place[4 * i] * vp[j][0] + d.place[4 * i + 1] * vp[j][1] + d.place[4 * i + 2] * vp[j][2];
            assert_true(dist3(vq[j], want) < 1e-14);
        }
        assert_true(q.kappa_per_m == p.kappa_per_m && q.tau_per_m == p.tau_per_m); /* invariants */
    }
    /* not rigid */
    d.place[0] = 2;
    assert_int_equal(wt_seam_init_f64(&b, &d, NULL, 0), WT_E_ARG);
}

/* f32 against f64 and the invariants in float. Tolerances: positions 2e-7 m
 * (coordinates < 0.5 m, float ulp 6e-8); unit vectors 4e-6: the helix angle
 * φ = φ0 + s/w reaches 4π, whose float ulp is 9.5e-7 rad, so sin/cos of it are
 * off by a few 1e-7 … 1e-6; κ, τ 1e-5 relative (a few float operations). */
static void test_f32_matches_f64(void **state)
{
    (void)state;
    for (int kind = WT_SEAM_LINE; kind <= WT_SEAM_HELIX; ++kind) {
        wt_seam_def_f64 d;
        wt_seam_def_f32 f;
        wt_seam_def_default_f64(&d, (wt_seam_kind)kind);
        wt_seam_def_default_f32(&f, (wt_seam_kind)kind);
        wt_seam_f64 a;
        wt_seam_f32 b;
        init_ok(&a, &d);
        assert_int_equal(wt_seam_init_f32(&b, &f, NULL, 0), WT_OK);
        assert_true(fabs(wt_seam_length_f32(&b) - wt_seam_length_f64(&a)) < 1e-6 * wt_seam_length_f64(&a));
        double ep = 0, ev = 0, ek = 0;
        for (int k = 0; k <= 200; ++k) {
            const double s = wt_seam_length_f64(&a) * k / 200;
            const wt_seam_point_f64 p = pt_at(&a, s);
            wt_seam_point_f32 q;
            assert_int_equal(wt_seam_eval_f32(&b, (float)s, &q), WT_OK);
            check_frames_f32(&q, 1e-6, "f32");
            for (int i = 0; i < 3; ++i) {
                ep = fmax(ep, fabs(q.p_m[i] - p.p_m[i]));
                ev = fmax(ev, fmax(fabs(q.t[i] - p.t[i]), fabs(q.n[i] - p.n[i])));
            }
            ek = fmax(ek, fmax(fabs(q.kappa_per_m - p.kappa_per_m), fabs(q.tau_per_m - p.tau_per_m)) /
                              (1 + fabs(p.kappa_per_m)));
        }
        print_message("  %s f32 vs f64: position %.2g m, unit vectors %.2g, kappa/tau %.2g rel\n",
                      wt_seam_kind_str((wt_seam_kind)kind), ep, ev, ek);
        assert_true(ep < 2e-7 && ev < 4e-6 && ek < 1e-5);
    }
}

static void test_bad_parameters(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_f64 sm;
    wt_seam_point_f64 p;
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    d.u.helix.radius_m = 0;
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_ARG);
    d.u.helix.radius_m = -0.05;
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_ARG);
    d.u.helix.radius_m = NAN;
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_NONFINITE);
    assert_int_equal(wt_seam_eval_f64(&sm, 0, &p), WT_E_ARG); /* not initialised after a failure */
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    d.u.helix.turns = 0;
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    memcpy(d.u.line.B_m, d.u.line.A_m, sizeof d.u.line.A_m); /* zero length */
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    d.u.line.normal[0] = 1; /* along the line */
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_ARC);
    d.u.arc.sweep_rad = 0;
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_ARC);
    d.u.arc.normal[2] = 0;
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_E_ARG);
    /* evaluation range on an open seam, NaN s */
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    init_ok(&sm, &d);
    assert_int_equal(wt_seam_eval_f64(&sm, -0.01, &p), WT_E_RANGE);
    assert_int_equal(wt_seam_eval_f64(&sm, 0.2, &p), WT_E_RANGE);
    assert_int_equal(wt_seam_eval_f64(&sm, NAN, &p), WT_E_NONFINITE);
    assert_int_equal(wt_seam_eval_f64(&sm, 0.1 + 1e-9, &p), WT_OK); /* within the slack: clamped */
    assert_true(fabs(p.p_m[0] - 0.1) < 1e-15);
    assert_int_equal(wt_seam_init_f64(NULL, &d, NULL, 0), WT_E_ARG);
    assert_int_equal(wt_seam_def_default_f64(&d, WT_SEAM_KIND_COUNT), WT_E_ARG);
    wt_seam_motion_f64 m;
    assert_int_equal(wt_seam_motion_at_f64(&p, INFINITY, 0, &m), WT_E_NONFINITE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_helix_closed_form), cmocka_unit_test(test_helix_speed),
        cmocka_unit_test(test_line),              cmocka_unit_test(test_arc),
        cmocka_unit_test(test_arc_three_points),  cmocka_unit_test(test_placement),
        cmocka_unit_test(test_f32_matches_f64),   cmocka_unit_test(test_bad_parameters),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
