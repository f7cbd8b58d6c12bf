/* Seams from points (host/seam_points.h, firmware/wt_spline.h): points
 * sampled from the helix kind against the helix itself (position, trihedral,
 * κ, τ, ω — and convergence as the points get denser), every derivative
 * against differences of the fitted seam and continuity across span joins,
 * f32 against f64, corners split and blended, taught angles (columns and
 * rotation vectors) through the torch rates, the planar frame, and the
 * refusals (a fit worse than fit_tol, an unmarked corner, a blend too large,
 * bad CSV rows). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "seam_checks.h"
#include "seam_points.h"
#include "seamspec.h"
#include "wt_linalg.h"
#include "wt_travel.h"

#define DEG (M_PI / 180)

static wt_seam_f64 sm, ref;
static wt_seam_f32 sm32;

/* a fit of arrays, initialised as a seam (identity placement) */
static wt_points_fit *fit(const double (*P)[3], const double (*ang)[2], const double (*rv)[3], int n,
                          const wt_points_opts *o)
{
    wt_points_fit *f = NULL;
    char err[600];
    if (wt_points_fit_arrays(P, ang, rv, NULL, n, o, "test", &f, err, sizeof err)) fail_msg("fit: %s", err);
    wt_seam_def_f64 d;
    wt_seam_def_f32 d32;
    wt_seam_def_default_f64(&d, WT_SEAM_POINTS);
    wt_seam_def_default_f32(&d32, WT_SEAM_POINTS);
    for (int i = 0; i < 16; i += 5) { d.place[i] = 1; d32.place[i] = 1; }
    wt_points_def(f, &d, &d32);
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_OK);
    assert_int_equal(wt_seam_init_f32(&sm32, &d32, NULL, 0), WT_OK);
    return f;
}

static int fit_fails(const double (*P)[3], int n, const wt_points_opts *o, const char *want)
{
    wt_points_fit *f = NULL;
    char err[600] = "";
    const int rc = wt_points_fit_arrays(P, NULL, NULL, NULL, n, o, "test", &f, err, sizeof err);
    wt_points_free(f);
    if (rc == 0) fail_msg("expected a refusal containing '%s'", want);
    if (!strstr(err, want)) fail_msg("message '%s' lacks '%s'", err, want);
    return 1;
}

/* the helix kind's points: p(φ) = (R cos φ, cφ, R sin φ), φ ∈ [0, 4π] */
static double (*helix_points(int n))[3]
{
    double (*P)[3] = malloc((size_t)(n + 1) * sizeof *P);
    const double R = 0.05, c = 0.01 / (2 * M_PI);
    for (int i = 0; i <= n; ++i) {
        const double ph = 4 * M_PI * i / n;
        P[i][0] = R * cos(ph); P[i][1] = c * ph; P[i][2] = R * sin(ph);
    }
    return P;
}

typedef struct { double p, frame, kappa, tau, dW, s_kappa; } errs;

static errs against_helix(int interior)
{
    errs e = { 0, 0, 0, 0, 0, 0 };
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    assert_int_equal(wt_seam_init_f64(&ref, &d, NULL, 0), WT_OK);
    const double L = wt_seam_length_f64(&ref);
    assert_true(fabs(wt_seam_length_f64(&sm) - L) < 1e-6 * L);
    for (int k = 0; k <= 2000; ++k) {
        const double s = interior ? 0.005 + (L - 0.01) * k / 2000 : L * k / 2000;
        const wt_seam_point_f64 a = pt_at(&sm, s), b = pt_at(&ref, s);
        e.p = fmax(e.p, dist3(a.p_m, b.p_m));
        e.frame = fmax(e.frame, fmax(fmax(dist3(a.t, b.t), dist3(a.n, b.n)), fmax(dist3(a.b, b.b), dist3(a.ns, b.ns))));
        if (fabs(a.kappa_per_m - b.kappa_per_m) > e.kappa) e.s_kappa = s;
        e.kappa = fmax(e.kappa, fabs(a.kappa_per_m - b.kappa_per_m));
        e.tau = fmax(e.tau, fabs(a.tau_per_m - b.tau_per_m));
        e.dW = fmax(e.dW, dist3(a.dW, b.dW));
    }
    return e;
}

/* 401 points on two turns: the fit (32 spans at the default fit_tol) against
 * the helix kind (measured: κ 1.3e-3 /m of 19.98 — at the very ends; 7.2e-4
 * inside —, τ 3.7e-4 /m of 0.636, frames 3.3e-6, dW 1.4e-3 rad/m, position
 * 6.9e-9 m; the bounds are ≈ 2× those), and a tolerance that takes 64 spans
 * must be at least 8× closer inside (measured 10× in κ, 8× in τ, 14× in the
 * frames: a quintic converges as h⁴ in κ). */
static void test_helix_points(void **state)
{
    (void)state;
    wt_points_opts o;
    wt_points_opts_default(&o);
    o.outward = 1; /* ns = −e_N, the pipe's outward normal, as the helix kind */
    double (*P)[3] = helix_points(400);
    wt_points_fit *f = fit((const double (*)[3])P, NULL, NULL, 401, &o);
    assert_true(f->dev_max_m < 1e-7);
    assert_false(f->planar);
    const errs e = against_helix(0), ei = against_helix(1);
    print_message("helix, 401 points, %u spans: |Δp| %.3g m, frames %.3g, κ %.3g /m (at s %.4f m), τ %.3g /m, dW %.3g rad/m\n",
                  f->nspans, e.p, e.frame, e.kappa, e.s_kappa, e.tau, e.dW);
    assert_true(e.p < 1.5e-8);
    assert_true(e.frame < 7e-6);
    assert_true(e.kappa < 3e-3);
    assert_true(e.tau < 8e-4);
    assert_true(e.dW < 3e-3);
    wt_points_free(f);
    free(P);
    /* a tighter tolerance: more spans, and κ, τ, the frames converge */
    o.fit_tol_m = 5e-9;
    P = helix_points(400);
    f = fit((const double (*)[3])P, NULL, NULL, 401, &o);
    const errs e4 = against_helix(1);
    print_message("helix, 401 points, fit_tol 5e-9 m, %u spans: |Δp| %.3g m, frames %.3g, κ %.3g /m, τ %.3g /m\n",
                  f->nspans, e4.p, e4.frame, e4.kappa, e4.tau);
    assert_true(f->nspans >= 64);
    print_message("  interior (5 mm from the ends): 32 spans κ %.3g τ %.3g frames %.3g; %u spans κ %.3g τ %.3g frames %.3g\n",
                  ei.kappa, ei.tau, ei.frame, f->nspans, e4.kappa, e4.tau, e4.frame);
    assert_true(e4.kappa < ei.kappa / 8 && e4.tau < ei.tau / 8 && e4.frame < ei.frame / 8);
    wt_points_free(f);
    free(P);
}

/* derivatives against differences (the seam's own consistency), continuity
 * at every span join, f32 against f64 */
static void test_derivatives_and_joins(void **state)
{
    (void)state;
    wt_points_opts o;
    wt_points_opts_default(&o);
    /* a non-planar curve with varying curvature and torsion */
    const int n = 300;
    double (*P)[3] = malloc((size_t)n * sizeof *P);
    for (int i = 0; i < n; ++i) {
        const double u = (double)i / (n - 1);
        P[i][0] = 0.3 * u;
        P[i][1] = 0.04 * sin(2 * M_PI * 1.5 * u);
        P[i][2] = 0.02 * cos(2 * M_PI * u) + 0.01 * u * u;
    }
    wt_points_fit *f = fit((const double (*)[3])P, NULL, NULL, n, &o);
    const double L = wt_seam_length_f64(&sm);
    /* inside the spans (a stencil across a join sees the jump of p^(6)
     * there: the joins are checked below) */
    for (unsigned j = 0; j < f->nspans; ++j)
        if (f->spans64[j].len_m > 8e-4) check_point_fd(&sm, f->spans64[j].s0_m + f->spans64[j].len_m / 2, 1e-4, 2e-6);
    (void)L;
    double jump = 0;
    for (unsigned j = 1; j < f->nspans; ++j) {
        const double s = f->spans64[j].s0_m, h = 1e-12; /* the slopes move f by < 1e-7 */
        const wt_seam_point_f64 a = pt_at(&sm, s - h), b = pt_at(&sm, s + h);
        const double jj = dist3(a.t, b.t) + dist3(a.n, b.n) + dist3(a.dW, b.dW) + dist3(a.ddW, b.ddW) * 1e-3 +
                          fabs(a.kappa_per_m - b.kappa_per_m) + fabs(a.tau_per_m - b.tau_per_m) +
                          fabs(a.dkappa_per_m2 - b.dkappa_per_m2) * 1e-2;
        if (jj > jump)
            print_message("join %u s %.5f: t %.2g n %.2g dW %.2g ddW %.2g k %.2g tau %.2g dk %.2g (k %.3g tau %.3g)\n", j, s,
                          dist3(a.t, b.t), dist3(a.n, b.n), dist3(a.dW, b.dW), dist3(a.ddW, b.ddW),
                          fabs(a.kappa_per_m - b.kappa_per_m), fabs(a.tau_per_m - b.tau_per_m),
                          fabs(a.dkappa_per_m2 - b.dkappa_per_m2), a.kappa_per_m, a.tau_per_m);
        jump = fmax(jump, jj);
        assert_true(a.segment == b.segment);
    }
    print_message("%u spans, largest jump across a join %.3g\n", f->nspans, jump);
    assert_true(jump < 1e-5);
    double ep = 0, et = 0;
    for (int k = 0; k <= 500; ++k) {
        const double s = L * k / 500;
        wt_seam_point_f32 q;
        assert_int_equal(wt_seam_eval_f32(&sm32, (float)s, &q), WT_OK);
        const wt_seam_point_f64 p = pt_at(&sm, (double)(float)s);
        check_frames_f32(&q, 1e-5, "f32");
        double qp[3] = { q.p_m[0], q.p_m[1], q.p_m[2] }, qt[3] = { q.t[0], q.t[1], q.t[2] };
        ep = fmax(ep, dist3(qp, p.p_m));
        et = fmax(et, dist3(qt, p.t));
    }
    print_message("f32 vs f64: position %.3g m, tangent %.3g\n", ep, et);
    assert_true(ep < 1e-6 && et < 1e-4);
    wt_points_free(f);
    free(P);
}

/* an L on the plate: split stops at the corner; blend rounds it */
static void test_corners(void **state)
{
    (void)state;
    double P[41][3];
    for (int i = 0; i <= 20; ++i) { P[i][0] = 0.005 * i; P[i][1] = 0; P[i][2] = 0; }
    for (int i = 1; i <= 20; ++i) { P[20 + i][0] = 0.1; P[20 + i][1] = 0.005 * i; P[20 + i][2] = 0; }
    wt_points_opts o;
    wt_points_opts_default(&o);
    fit_fails((const double (*)[3])P, 41, &o, "row 21: a corner (the path turns by 90.0");
    o.corner = WT_CORNER_SPLIT;
    wt_points_fit *f = fit((const double (*)[3])P, NULL, NULL, 41, &o);
    assert_int_equal(wt_seam_segments_f64(&sm), 2);
    double s0, len;
    int link;
    assert_int_equal(wt_seam_segment_f64(&sm, 1, &s0, &len, &link), WT_OK);
    assert_true(fabs(s0 - 0.1) < 1e-9 && fabs(len - 0.1) < 1e-9);
    print_message("split L: planar %d, deviation %.3g m, %u spans\n", f->planar, f->dev_max_m, f->nspans);
    assert_true(f->planar && f->dev_max_m < 1e-9);
    const wt_seam_point_f64 a = pt_at(&sm, 0.05), b = pt_at(&sm, 0.15), c = pt_at(&sm, 0.1);
    assert_true(fabs(a.t[0] - 1) < 1e-9 && fabs(b.t[1] - 1) < 1e-9 && fabs(a.kappa_per_m) < 1e-6);
    assert_true(fabs(c.p_m[0] - 0.1) < 1e-12 && fabs(c.p_m[1]) < 1e-12 && c.segment == 1);
    /* the time law stops at the corner */
    wt_travel_f64 tr;
    const wt_travel_limits_f64 lim = { 0.01, 0.1, 1 };
    assert_int_equal(wt_travel_plan_seam_f64(&tr, &lim, &sm, 0), WT_OK);
    assert_int_equal(tr.nseg, 2);
    wt_points_free(f);
    /* blend R = 10 mm: the corner is cut by R(√2 − 1), κ peaks near 1/R, continuous */
    o.corner = WT_CORNER_BLEND;
    o.blend_radius_m = 0.01;
    f = fit((const double (*)[3])P, NULL, NULL, 41, &o);
    assert_int_equal(wt_seam_segments_f64(&sm), 1);
    assert_true(fabs(f->blend_cut_max_m - 0.01 * (sqrt(2) - 1)) < 1e-12);
    const double L = wt_seam_length_f64(&sm);
    double dmin = 1, kmax = 0, kjump = 0, prevk = 0;
    const double corner[3] = { 0.1, 0, 0 };
    for (int k = 0; k <= 4000; ++k) {
        const wt_seam_point_f64 p = pt_at(&sm, L * k / 4000);
        dmin = fmin(dmin, dist3(p.p_m, corner));
        kmax = fmax(kmax, fabs(p.kappa_per_m));
        if (k) kjump = fmax(kjump, fabs(p.kappa_per_m - prevk));
        prevk = p.kappa_per_m;
    }
    print_message("blend R 10 mm: closest to the corner %.4f mm (arc: %.4f mm), κ max %.1f /m, largest κ step "
                  "between samples %.3g /m, deviation %.3g mm, %u spans\n",
                  dmin * 1e3, f->blend_cut_max_m * 1e3, kmax, kjump, f->dev_max_m * 1e3, f->nspans);
    assert_true(fabs(dmin - f->blend_cut_max_m) < o.fit_tol_m);
    assert_true(kmax > 80 && kmax < 140);
    assert_true(kjump < 5); /* 0.2 mm sampling across a 0→100 /m ramp: continuous */
    assert_true(f->dev_max_m <= o.fit_tol_m);
    wt_points_free(f);
    /* a radius the legs cannot hold */
    o.blend_radius_m = 0.2;
    fit_fails((const double (*)[3])P, 41, &o, "corner=blend:0.2 needs");
}

/* taught angles: a line with work/travel columns; the torch follows them */
static void test_taught_angles(void **state)
{
    (void)state;
    const int n = 101;
    double (*P)[3] = malloc((size_t)n * sizeof *P), (*A)[2] = malloc((size_t)n * sizeof *A);
    for (int i = 0; i < n; ++i) {
        const double u = (double)i / (n - 1);
        P[i][0] = 0.2 * u; P[i][1] = 0.02 * sin(M_PI * u); P[i][2] = 0;
        A[i][0] = (10 + 15 * sin(M_PI * u)) * DEG; /* work */
        A[i][1] = (5 - 10 * u) * DEG;              /* travel */
    }
    wt_points_opts o;
    wt_points_opts_default(&o);
    wt_points_fit *f = fit((const double (*)[3])P, (const double (*)[2])A, NULL, n, &o);
    assert_true(f->has_angles && f->ang_dev_max_rad < 0.01 * DEG);
    const double L = wt_seam_length_f64(&sm);
    const wt_torch_cfg_f64 plain = { 0, 0, 0 }, extra = { 3 * DEG, -2 * DEG, 0 };
    for (int k = 1; k < 10; ++k) {
        check_tool_rates(&sm, L * k / 10, 0.02, 0.1, &plain, NULL);
        check_tool_rates(&sm, L * k / 10, 0.02, -0.1, &extra, NULL);
    }
    /* the torch's work angle at the middle is the taught one */
    const wt_seam_point_f64 mid = pt_at(&sm, L / 2);
    wt_torch_target_f64 tg;
    assert_int_equal(wt_torch_target_at_f64(&mid, &plain, 0.01, 0, NULL, &tg), WT_OK);
    assert_true(fabs(tg.work_rad - 25 * DEG) < 0.05 * DEG);
    /* rotation vectors: the torch of that seam at its taught angles, re-read */
    double (*Rv)[3] = malloc((size_t)n * sizeof *Rv);
    wt_points_fit *g = NULL;
    for (int i = 0; i < n; ++i) {
        const double s = L * i / (n - 1);
        const wt_seam_point_f64 p = pt_at(&sm, s);
        assert_int_equal(wt_torch_target_at_f64(&p, &plain, 0.01, 0, NULL, &tg), WT_OK);
        wt_rotvec_from_tf_f64(tg.T, Rv[i]);
        memcpy(P[i], p.p_m, sizeof P[i]);
        A[i][0] = p.taught_rad[0];
        A[i][1] = p.taught_rad[1];
    }
    char err[600];
    assert_int_equal(wt_points_fit_arrays((const double (*)[3])P, NULL, (const double (*)[3])Rv, NULL, n, &o, "rv", &g,
                                          err, sizeof err), 0);
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_POINTS);
    for (int i = 0; i < 16; i += 5) d.place[i] = 1;
    wt_points_def(g, &d, NULL);
    static wt_seam_f64 sm2;
    assert_int_equal(wt_seam_init_f64(&sm2, &d, NULL, 0), WT_OK);
    double ew = 0;
    for (int i = 0; i < n; ++i) {
        wt_seam_point_f64 p;
        assert_int_equal(wt_seam_eval_f64(&sm2, L * i / (n - 1), &p), WT_OK);
        ew = fmax(ew, fmax(fabs(p.taught_rad[0] - A[i][0]), fabs(p.taught_rad[1] - A[i][1])));
    }
    print_message("rx,ry,rz → taught angles: within %.3g deg of the angles they came from\n", ew / DEG);
    assert_true(ew < 0.02 * DEG);
    wt_points_free(g);
    wt_points_free(f);
    free(P); free(A); free(Rv);
}

/* a circle in a tilted plane with 10 µm noise: planar frame (τ = 0, κ
 * signed), deviation reported honestly, refused with a tolerance below the
 * noise */
static void test_planar_noise_and_refusals(void **state)
{
    (void)state;
    const int n = 200;
    double (*P)[3] = malloc((size_t)n * sizeof *P);
    srand(7);
    const double R = 0.06, tilt = 20 * DEG;
    for (int i = 0; i < n; ++i) {
        const double ph = 1.5 * M_PI * i / (n - 1);
        const double x = R * cos(ph), y = R * sin(ph);
        const double nz = 1e-5 * (2.0 * rand() / RAND_MAX - 1);
        const double nx = 1e-5 * (2.0 * rand() / RAND_MAX - 1);
        P[i][0] = x + nx; P[i][1] = y * cos(tilt); P[i][2] = y * sin(tilt) + nz * 0.1;
    }
    wt_points_opts o;
    wt_points_opts_default(&o);
    wt_points_fit *f = fit((const double (*)[3])P, NULL, NULL, n, &o);
    print_message("noisy arc: deviation max %.4f mm rms %.4f mm, %u spans, planar %d (%.2g mm off)\n",
                  f->dev_max_m * 1e3, f->dev_rms_m * 1e3, f->nspans, f->planar, f->plane_dev_m * 1e3);
    assert_true(f->planar && f->dev_max_m <= o.fit_tol_m && f->dev_max_m > 2e-6);
    const double L = wt_seam_length_f64(&sm);
    for (int k = 1; k < 20; ++k) {
        const wt_seam_point_f64 p = pt_at(&sm, L * k / 20);
        assert_true(p.tau_per_m == 0);
        assert_true(fabs(fabs(p.kappa_per_m) - 1 / R) < 0.05 / R);
    }
    wt_points_free(f);
    o.fit_tol_m = 2e-6;
    fit_fails((const double (*)[3])P, n, &o, "exceeds fit_tol=0.002 mm");
    /* a line along the reference normal has no torch frame */
    double V[5][3];
    for (int i = 0; i < 5; ++i) { V[i][0] = 0; V[i][1] = 0; V[i][2] = 0.01 * i; }
    wt_points_opts_default(&o);
    o.has_normal = 1;
    o.normal[2] = 1;
    fit_fails((const double (*)[3])V, 5, &o, "no torch frame");
    fit_fails((const double (*)[3])V, 1, &o, "at least 2");
    free(P);
}

/* the spec and the CSV reader: columns, rows, messages with file:line */
static void test_spec_and_csv(void **state)
{
    (void)state;
    const char *path = "build/tests/points_spec.csv";
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fprintf(fp, "# taught\nx,y,z,work,travel\n");
    for (int i = 0; i <= 50; ++i) fprintf(fp, "%.6f, %.6f, 0.1, 20, -5\n", 0.002 * i, 0.001 * sin(i * 0.1));
    fclose(fp);
    wt_seamspec sp;
    char err[800];
    char spec[256];
    snprintf(spec, sizeof spec, "points file=%s fit_tol=0.00005 origin=0.4,0,0", path);
    assert_int_equal(wt_seamspec_parse(spec, NULL, &sp, err, sizeof err), 0);
    assert_non_null(sp.points);
    assert_int_equal(sp.points->n_rows, 51);
    assert_true(sp.has_placement);
    static wt_seam_f32 s32;
    assert_int_equal(wt_seamspec_init_f32(&sp, &s32, NULL, 0, err, sizeof err), 0);
    wt_seam_point_f32 q;
    assert_int_equal(wt_seam_eval_f32(&s32, 0.0f, &q), WT_OK);
    assert_true(fabs(q.p_m[0] - 0.4) < 1e-6 && fabs(q.p_m[2] - 0.1) < 1e-6);
    assert_true(fabs(q.taught_rad[0] - 20 * DEG) < 1e-4 && fabs(q.taught_rad[1] + 5 * DEG) < 1e-4);
    wt_seamspec_free(&sp);
    static const struct { const char *text, *want; } bad[] = {
        { "x,y,q\n0,0,0\n", ":1: unknown column 'q'" },
        { "x,y,z\n0,0,0\n1,2\n", ":3: 2 values, expected 3" },
        { "0,0,0\n0.1,0,nan\n", ":2: z = 'nan' is not a" },
        { "x,y,z,work\n0,0,0,1\n", "both work and travel" },
        { "0,0,0,100,0\n0.1,0,0,0,0\n", ":1: work=100 travel=0: must be within" },
        { "0,0,0,1\n", "4 columns without a header" },
        { "# nothing\n", "no points" },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        fp = fopen(path, "w");
        fputs(bad[k].text, fp);
        fclose(fp);
        assert_int_not_equal(wt_seamspec_parse(spec, NULL, &sp, err, sizeof err), 0);
        if (!strstr(err, bad[k].want)) fail_msg("'%s': message '%s' lacks '%s'", bad[k].text, err, bad[k].want);
        assert_null(sp.points);
    }
    assert_int_not_equal(wt_seamspec_parse("points fit_tol=1", NULL, &sp, err, sizeof err), 0);
    assert_non_null(strstr(err, "missing key file="));
    assert_int_not_equal(wt_seamspec_parse("points file=x.csv corner=round", NULL, &sp, err, sizeof err), 0);
    assert_non_null(strstr(err, "corner=round: must be split or blend:R"));
    assert_int_not_equal(wt_seamspec_parse("points file=/nonexistent.csv", NULL, &sp, err, sizeof err), 0);
    assert_non_null(strstr(err, "cannot open"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_helix_points),
        cmocka_unit_test(test_derivatives_and_joins),
        cmocka_unit_test(test_corners),
        cmocka_unit_test(test_taught_angles),
        cmocka_unit_test(test_planar_noise_and_refusals),
        cmocka_unit_test(test_spec_and_csv),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
