/* Traced seams — planar implicit curves, intersections of implicit surfaces,
 * the pipe saddle — against references written here: closed forms (circle,
 * ellipse curvature, the saddle's parameterisation), perimeters by periodic
 * trapezoid quadrature (exponentially convergent for smooth periodic
 * integrands), the surfaces' equations re-implemented in this file for the
 * on-surface residuals and for eq. 25, and finite differences (seam_checks.h). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "seam_checks.h"
#include "wt_seam.h"
#include "wt_test.h"

#define CAP 20000
static wt_seam_node_f64 tab64[CAP];
static wt_seam_node_f32 tab32[CAP];
static wt_seam_f64 sm64;
static wt_seam_f32 sm32;

static void init64(const wt_seam_def_f64 *d)
{
    const wt_status st = wt_seam_init_f64(&sm64, d, tab64, CAP);
    if (st != WT_OK) fail_msg("init f64: %s", wt_status_str(st));
}

/* periodic trapezoid rule of f over [0, 2π) */
static double trap_periodic(double (*f)(double, const void *), const void *ctx, int n)
{
    double s = 0;
    for (int i = 0; i < n; ++i) s += f(2 * M_PI * i / n, ctx);
    return s * 2 * M_PI / n;
}

/* the f64 seam's samples: FD checks away from the closure point, continuity */
static void check_traced(const wt_seam_f64 *sm, int nfd, double tol)
{
    const double L = wt_seam_length_f64(sm);
    for (int k = 1; k < nfd; ++k) {
        const double s = L * (k + 0.37) / nfd; /* not on table nodes */
        if (s < 1e-3 || s > L - 1e-3) continue;
        check_point_fd(sm, s, 1e-4, tol);
        const wt_seam_point_f64 p = pt_at(sm, s);
        check_frames_f64(&p, 1e-13, "traced");
    }
    check_continuity(sm, 2000, 1e-12);
}

/* ------------------------------------------------------------ planar curves */

static void test_curve_circle(void **state)
{
    (void)state;
    for (int dir = -1; dir <= 1; dir += 2) {
        wt_seam_def_f64 d;
        wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
        const double R = 0.05, cx = 0.02, cy = -0.01;
        d.u.curve.shape.semi_m[0] = d.u.curve.shape.semi_m[1] = R;
        d.u.curve.shape.p_m[0] = cx;
        d.u.curve.shape.p_m[1] = cy;
        d.u.curve.start_m[0] = cx + 0.9 * R; /* off the curve: projected */
        d.u.curve.start_m[1] = cy + 0.3 * R;
        d.u.curve.dir = dir;
        init64(&d);
        assert_true(wt_seam_is_closed_f64(&sm64));
        /* 2πR: 4 RK4 sub-steps per 2 mm node on κ = 20 /m: (hκ/4)⁴/120 ≈ 1e-10 relative */
        const double L = wt_seam_length_f64(&sm64);
        if (fabs(L - 2 * M_PI * R) > 1e-9 * L) fail_msg("circle length %.15g vs %.15g", L, 2 * M_PI * R);
        for (int k = 0; k <= 100; ++k) {
            const wt_seam_point_f64 p = pt_at(&sm64, L * k / 100);
            assert_true(fabs(hypot(p.p_m[0] - cx, p.p_m[1] - cy) - R) < 1e-12);
            assert_true(fabs(p.p_m[2]) < 1e-15);
            /* signed curvature with e_B = +z: +1/R counter-clockwise */
            assert_true(fabs(p.kappa_per_m - dir / R) < 1e-9 / R);
            assert_true(fabs(p.b[2] - 1) < 1e-15 && fabs(p.ns[2] - 1) < 1e-15);
            /* counter-clockwise: (p − c) × t points along +z for dir = +1 */
            const double cr = (p.p_m[0] - cx) * p.t[1] - (p.p_m[1] - cy) * p.t[0];
            assert_true(cr * dir > 0.999 * R);
            /* the tube wall meets the plate at 90°, on the +us·side side, outward */
            assert_true(fabs(p.corner_rad - M_PI / 2) < 1e-12);
            const double out[3] = { (p.p_m[0] - cx) / R, (p.p_m[1] - cy) / R, 0 };
            assert_true(fabs(d3(p.us, out) * p.side - 1) < 1e-12);
        }
        /* closure and wrap-around */
        const wt_seam_point_f64 a = pt_at(&sm64, 0), b = pt_at(&sm64, L), c = pt_at(&sm64, 0.01),
                                e = pt_at(&sm64, L + 0.01), f = pt_at(&sm64, 0.01 - 3 * L);
        assert_true(dist3(a.p_m, b.p_m) < 1e-12 && dist3(a.t, b.t) < 1e-9);
        assert_true(dist3(c.p_m, e.p_m) < 1e-12 && dist3(c.p_m, f.p_m) < 1e-12);
        /* the start point was projected onto the circle along the radius */
        assert_true(fabs(atan2(a.p_m[1] - cy, a.p_m[0] - cx) - atan2(0.3, 0.9)) < 1e-9);
        check_traced(&sm64, 12, TOL_FD_TRACED);
    }
}

typedef struct { double a, b; } ell_t;
static double ell_speed(double t, const void *c)
{
    const ell_t *e = c;
    return hypot(e->a * sin(t), e->b * cos(t));
}

static void test_curve_ellipse(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    const double a = 0.06, b = 0.03, rot = 30 * M_PI / 180, cx = 0.1, cy = 0.05;
    d.u.curve.shape.semi_m[0] = a;
    d.u.curve.shape.semi_m[1] = b;
    d.u.curve.shape.rot_rad = rot;
    d.u.curve.shape.p_m[0] = cx;
    d.u.curve.shape.p_m[1] = cy;
    d.u.curve.start_m[0] = cx;
    d.u.curve.start_m[1] = cy + 0.05;
    d.step_m = 0.001;
    init64(&d);
    const ell_t e = { a, b };
    const double Lref = trap_periodic(ell_speed, &e, 4000);
    const double L = wt_seam_length_f64(&sm64);
    print_message("  ellipse perimeter %.15g, quadrature %.15g\n", L, Lref);
    assert_true(fabs(L - Lref) < 1e-9 * Lref);
    for (int k = 0; k <= 300; ++k) {
        const wt_seam_point_f64 p = pt_at(&sm64, L * k / 300);
        const double dx = p.p_m[0] - cx, dy = p.p_m[1] - cy;
        const double X = cos(rot) * dx + sin(rot) * dy, Y = -sin(rot) * dx + cos(rot) * dy;
        assert_true(fabs(X * X / (a * a) + Y * Y / (b * b) - 1) < 1e-12);
        /* κ = ab/(a² sin²θ + b² cos²θ)^{3/2} at the parameter θ of the point */
        const double th = atan2(Y / b, X / a);
        const double kap = a * b / pow(a * a * sin(th) * sin(th) + b * b * cos(th) * cos(th), 1.5);
        assert_true(fabs(p.kappa_per_m - kap) < 1e-8 * kap);
    }
    check_traced(&sm64, 20, TOL_FD_TRACED);
}

typedef struct { double a, b, n; } sup_t;
/* polar form r(θ) = S^{-1/n}, S = (cos/a)^n + (sin/b)^n, n even: analytic */
static double sup_speed(double t, const void *c)
{
    const sup_t *q = c;
    const double C = cos(t) / q->a, Sn = sin(t) / q->b, n = q->n;
    const double S = pow(C, n) + pow(Sn, n);
    const double dS = n * pow(C, n - 1) * (-sin(t) / q->a) + n * pow(Sn, n - 1) * (cos(t) / q->b);
    const double r = pow(S, -1 / n), dr = -1 / n * pow(S, -1 / n - 1) * dS;
    return hypot(r, dr);
}

static void test_curve_superellipse(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    const double a = 0.05, b = 0.03, n = 6;
    d.u.curve.shape.kind = WT_SURF_SUPERELLIPSE;
    d.u.curve.shape.semi_m[0] = a;
    d.u.curve.shape.semi_m[1] = b;
    d.u.curve.shape.exponent = n;
    d.u.curve.start_m[0] = a;
    d.step_m = 0.001;
    init64(&d);
    const sup_t q = { a, b, n };
    const double Lref = trap_periodic(sup_speed, &q, 20000);
    const double L = wt_seam_length_f64(&sm64);
    print_message("  superellipse n=6 perimeter %.15g, quadrature %.15g\n", L, Lref);
    assert_true(fabs(L - Lref) < 1e-8 * Lref);
    double kmax = 0;
    for (int k = 0; k <= 400; ++k) {
        const wt_seam_point_f64 p = pt_at(&sm64, L * k / 400);
        assert_true(fabs(pow(fabs(p.p_m[0] / a), n) + pow(fabs(p.p_m[1] / b), n) - 1) < 1e-11);
        assert_true(p.kappa_per_m >= -1e-9); /* convex, counter-clockwise */
        kmax = fmax(kmax, p.kappa_per_m);
    }
    /* flat at the vertices (κ = 0 for n > 2): the frame is still defined */
    const wt_seam_point_f64 v = pt_at(&sm64, 0);
    assert_true(fabs(v.kappa_per_m) < 1e-9);
    check_frames_f64(&v, 1e-14, "superellipse vertex");
    print_message("  superellipse max curvature %.4g /m\n", kmax);
    check_traced(&sm64, 30, TOL_FD_TRACED);
}

/* callbacks: a circle and the same superellipse written here (the seam then
 * differences the Hessian for the third derivatives) */
static wt_status cb_circle(const void *ctx, const double x[3], double *f, double g[3], double H[9])
{
    const double R = *(const double *)ctx;
    *f = x[0] * x[0] + x[1] * x[1] - R * R;
    g[0] = 2 * x[0]; g[1] = 2 * x[1]; g[2] = 0;
    memset(H, 0, 9 * sizeof *H);
    H[0] = 2; H[4] = 2;
    return WT_OK;
}

static wt_status cb_super(const void *ctx, const double x[3], double *f, double g[3], double H[9])
{
    const sup_t *q = ctx;
    const double u = x[0] / q->a, v = x[1] / q->b, n = q->n;
    *f = pow(fabs(u), n) + pow(fabs(v), n) - 1;
    g[0] = n * pow(fabs(u), n - 1) * (u < 0 ? -1 : 1) / q->a;
    g[1] = n * pow(fabs(v), n - 1) * (v < 0 ? -1 : 1) / q->b;
    g[2] = 0;
    memset(H, 0, 9 * sizeof *H);
    H[0] = n * (n - 1) * pow(fabs(u), n - 2) / (q->a * q->a);
    H[4] = n * (n - 1) * pow(fabs(v), n - 2) / (q->b * q->b);
    return WT_OK;
}

static int cb_calls;
static wt_status cb_fail(const void *ctx, const double x[3], double *f, double g[3], double H[9])
{
    if (++cb_calls > 50) return WT_E_RANGE; /* fails after a while */
    return cb_circle(ctx, x, f, g, H);
}
static wt_status cb_nan(const void *ctx, const double x[3], double *f, double g[3], double H[9])
{
    cb_circle(ctx, x, f, g, H);
    *f = NAN;
    return WT_OK;
}

static void test_curve_callback(void **state)
{
    (void)state;
    static wt_seam_node_f64 tb2[CAP];
    static wt_seam_f64 ref;
    wt_seam_def_f64 d;
    const double R = 0.04;
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    d.u.curve.shape.kind = WT_SURF_CALLBACK;
    d.u.curve.shape.fn = cb_circle;
    d.u.curve.shape.ctx = &R;
    d.u.curve.start_m[0] = R;
    init64(&d);
    assert_true(fabs(wt_seam_length_f64(&sm64) - 2 * M_PI * R) < 1e-9);
    check_traced(&sm64, 8, TOL_FD_TRACED);
    /* superellipse: callback (differenced third derivatives) vs built-in (analytic) */
    const sup_t q = { 0.05, 0.03, 6 };
    d.u.curve.shape.fn = cb_super;
    d.u.curve.shape.ctx = &q;
    d.u.curve.start_m[0] = q.a;
    d.step_m = 0.001;
    init64(&d);
    wt_seam_def_f64 e;
    wt_seam_def_default_f64(&e, WT_SEAM_CURVE);
    e.u.curve.shape.kind = WT_SURF_SUPERELLIPSE;
    e.u.curve.shape.semi_m[0] = q.a;
    e.u.curve.shape.semi_m[1] = q.b;
    e.u.curve.shape.exponent = q.n;
    e.u.curve.start_m[0] = q.a;
    e.step_m = 0.001;
    assert_int_equal(wt_seam_init_f64(&ref, &e, tb2, CAP), WT_OK);
    assert_true(fabs(wt_seam_length_f64(&sm64) - wt_seam_length_f64(&ref)) < 1e-12);
    /* dκ/ds of the callback uses central differences of its Hessian: truncation
     * h²φ⁽⁵⁾/6. Check the size at the default h = 1e-4 m against the curve's
     * largest dκ/ds, and the order: halving h divides the error by ≈ 4. */
    double edk[2] = { 0, 0 }, dkmax = 0;
    for (int pass = 0; pass < 2; ++pass) {
        d.u.curve.shape.fd_step_m = pass ? 5e-5 : 0;
        init64(&d);
        for (int k = 0; k < 200; ++k) {
            const double s = wt_seam_length_f64(&ref) * (k + 0.5) / 200;
            const wt_seam_point_f64 a = pt_at(&sm64, s), b = pt_at(&ref, s);
            assert_true(dist3(a.p_m, b.p_m) < 1e-12);
            assert_true(fabs(a.kappa_per_m - b.kappa_per_m) < 1e-9 * (1 + fabs(b.kappa_per_m)));
            edk[pass] = fmax(edk[pass], fabs(a.dkappa_per_m2 - b.dkappa_per_m2));
            dkmax = fmax(dkmax, fabs(b.dkappa_per_m2));
        }
    }
    print_message("  callback vs analytic superellipse: dκ/ds difference %.3g (h = 1e-4 m), %.3g (h/2) of max %.4g /m²\n",
                  edk[0], edk[1], dkmax);
    assert_true(edk[0] < 3e-5 * dkmax);
    assert_true(edk[0] / edk[1] > 3.5 && edk[0] / edk[1] < 4.5);
    /* a callback that fails is reported, NaN is caught */
    cb_calls = 0;
    d.u.curve.shape.fn = cb_fail;
    d.u.curve.shape.ctx = &R;
    d.u.curve.start_m[0] = R;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_RANGE);
    d.u.curve.shape.fn = cb_nan;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_NONFINITE);
    d.u.curve.shape.fn = NULL;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
}

/* ------------------------------------------------------------ intersections */

static void set_plane(wt_surface_f64 *s, double px, double py, double pz, double nx, double ny, double nz)
{
    memset(s, 0, sizeof *s);
    s->kind = WT_SURF_PLANE;
    s->p_m[0] = px; s->p_m[1] = py; s->p_m[2] = pz;
    s->dir[0] = nx; s->dir[1] = ny; s->dir[2] = nz;
}
static void set_sphere(wt_surface_f64 *s, double cx, double cy, double cz, double R)
{
    memset(s, 0, sizeof *s);
    s->kind = WT_SURF_SPHERE;
    s->p_m[0] = cx; s->p_m[1] = cy; s->p_m[2] = cz;
    s->radius_m = R;
}
static void set_cyl(wt_surface_f64 *s, const double p[3], const double a[3], double R)
{
    memset(s, 0, sizeof *s);
    s->kind = WT_SURF_CYLINDER;
    memcpy(s->p_m, p, 3 * sizeof *p);
    memcpy(s->dir, a, 3 * sizeof *a);
    s->radius_m = R;
}
static void set_cone(wt_surface_f64 *s, const double apex[3], const double a[3], double half)
{
    memset(s, 0, sizeof *s);
    s->kind = WT_SURF_CONE;
    memcpy(s->p_m, apex, 3 * sizeof *apex);
    memcpy(s->dir, a, 3 * sizeof *a);
    s->half_angle_rad = half;
}

static void isect_def(wt_seam_def_f64 *d, const double start[3])
{
    wt_seam_def_default_f64(d, WT_SEAM_ISECT);
    memcpy(d->u.isect.start_m, start, 3 * sizeof *start);
}

/* independent surface functions for residuals and eq. 25 (raw, unnormalised) */
typedef struct {
    int kind; /* 0 plane 1 sphere 2 cylinder 3 cone 4 torus */
    double p[3], a[3], R, r;
} ref_surf;

static void ref_eval(const ref_surf *S, const double x[3], double *f, double g[3], double H[9])
{
    double d[3] = { x[0] - S->p[0], x[1] - S->p[1], x[2] - S->p[2] };
    const double an = n3(S->a), a[3] = { S->a[0] / an, S->a[1] / an, S->a[2] / an };
    memset(H, 0, 9 * sizeof *H);
    switch (S->kind) {
    case 0:
        *f = d3(a, d);
        memcpy(g, a, 3 * sizeof *g);
        break;
    case 1:
        *f = d3(d, d) - S->R * S->R;
        for (int i = 0; i < 3; ++i) { g[i] = 2 * d[i]; H[4 * i] = 2; }
        break;
    case 2: {
        const double da = d3(d, a);
        *f = d3(d, d) - da * da - S->R * S->R;
        for (int i = 0; i < 3; ++i) {
            g[i] = 2 * (d[i] - da * a[i]);
            for (int k = 0; k < 3; ++k) H[3 * i + k] = 2 * ((i == k) - a[i] * a[k]);
        }
        break;
    }
    case 3: { /* (d·a)² = |d|² cos²α, α = R (rad) */
        const double da = d3(d, a), c2 = cos(S->R) * cos(S->R);
        *f = d3(d, d) * c2 - da * da;
        for (int i = 0; i < 3; ++i) {
            g[i] = 2 * c2 * d[i] - 2 * da * a[i];
            for (int k = 0; k < 3; ++k) H[3 * i + k] = 2 * c2 * (i == k) - 2 * a[i] * a[k];
        }
        break;
    }
    case 4: { /* torus about z: (|d|² + R² − r²)² − 4R²(dx² + dy²) */
        const double q = d3(d, d) + S->R * S->R - S->r * S->r;
        *f = q * q - 4 * S->R * S->R * (d[0] * d[0] + d[1] * d[1]);
        for (int i = 0; i < 3; ++i) g[i] = 4 * q * d[i] - (i < 2 ? 8 * S->R * S->R * d[i] : 0);
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k)
                H[3 * i + k] = 8 * d[i] * d[k] + (i == k) * (4 * q - (i < 2 ? 8 * S->R * S->R : 0));
        break;
    }
    }
}

static wt_status cb_torus(const void *ctx, const double x[3], double *f, double g[3], double H[9])
{
    ref_eval(ctx, x, f, g, H);
    return WT_OK;
}

/* eq. 25 and the residuals along the seam, with (ṡ, s̈) drawn from seed 2517:
 * ∇φi·ẋ* = 0 and ∇φi·ẍ* + ẋ*ᵀ Hφi ẋ* = 0, both divided by |∇φi| (m/s, m/s²) */
static void check_eq25(const wt_seam_f64 *sm, const ref_surf *S1, const ref_surf *S2, int nsamp, double *worst_res,
                       double *worst_e25)
{
    wt_rng g;
    wt_rng_seed(&g, 2517);
    const double L = wt_seam_length_f64(sm);
    double wr = 0, we = 0;
    for (int k = 0; k < nsamp; ++k) {
        const double s = L * (k + wt_rng_uniform(&g, 0, 1)) / nsamp;
        const wt_seam_point_f64 p = pt_at(sm, s);
        const double sd = wt_rng_uniform(&g, 0.001, 0.05), sdd = wt_rng_uniform(&g, -0.5, 0.5);
        wt_seam_motion_f64 m;
        assert_int_equal(wt_seam_motion_at_f64(&p, sd, sdd, &m), WT_OK);
        const ref_surf *Ss[2] = { S1, S2 };
        for (int i = 0; i < 2; ++i) {
            double f, gr[3], H[9], Hv[3];
            ref_eval(Ss[i], p.p_m, &f, gr, H);
            const double gn = n3(gr);
            wr = fmax(wr, fabs(f) / gn);
            for (int r = 0; r < 3; ++r) Hv[r] = H[3 * r] * m.v[0] + H[3 * r + 1] * m.v[1] + H[3 * r + 2] * m.v[2];
            const double e1 = d3(gr, m.v) / gn, e2 = (d3(gr, m.a) + d3(m.v, Hv)) / gn;
            we = fmax(we, fmax(fabs(e1) / sd, fabs(e2) / (sd * sd + fabs(sdd))));
        }
        /* |ẋ*| = ṡ and ẋ* is tangent */
        assert_true(fabs(n3(m.v) - sd) < 1e-12 * sd);
    }
    *worst_res = wr;
    *worst_e25 = we;
}

static void test_isect_quadrics(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    double res, e25;
    /* sphere ∩ plane: a circle of radius sqrt(R² − h²) */
    {
        const double st[3] = { 0.1, 0.02, 0.04 };
        isect_def(&d, st);
        set_sphere(&d.u.isect.s1, 0, 0, 0, 0.1);
        set_plane(&d.u.isect.s2, 0, 0, 0.04, 0.3, 0.1, 1);
        init64(&d);
        const double h = 0.04 * 1 / sqrt(0.09 + 0.01 + 1), r = sqrt(0.01 - h * h);
        assert_true(fabs(wt_seam_length_f64(&sm64) - 2 * M_PI * r) < 1e-9);
        const ref_surf A = { 1, { 0, 0, 0 }, { 0, 0, 1 }, 0.1, 0 }, B = { 0, { 0, 0, 0.04 }, { 0.3, 0.1, 1 }, 0, 0 };
        check_eq25(&sm64, &A, &B, 200, &res, &e25);
        print_message("  sphere∩plane: residual %.2g m, eq. 25 %.2g\n", res, e25);
        assert_true(res < 1e-12 && e25 < 1e-9);
        for (int k = 0; k < 20; ++k) {
            const wt_seam_point_f64 p = pt_at(&sm64, wt_seam_length_f64(&sm64) * k / 20);
            assert_true(fabs(p.kappa_per_m - 1 / r) < 1e-8 / r && p.tau_per_m == 0);
        }
        check_traced(&sm64, 10, TOL_FD_TRACED);
    }
    /* cylinder ∩ oblique plane: an ellipse with semi-axes R and R/cos θ */
    {
        const double st[3] = { 0.05, 0, 0.01 }, p0[3] = { 0, 0, 0 }, ax[3] = { 0, 0, 1 };
        isect_def(&d, st);
        set_cyl(&d.u.isect.s1, p0, ax, 0.05);
        const double th = 40 * M_PI / 180;
        set_plane(&d.u.isect.s2, 0, 0, 0.01, sin(th), 0, cos(th));
        init64(&d);
        const ell_t e = { 0.05 / cos(th), 0.05 };
        const double Lref = trap_periodic(ell_speed, &e, 4000);
        assert_true(fabs(wt_seam_length_f64(&sm64) - Lref) < 1e-9 * Lref);
        const ref_surf A = { 2, { 0, 0, 0 }, { 0, 0, 1 }, 0.05, 0 }, B = { 0, { 0, 0, 0.01 }, { sin(th), 0, cos(th) }, 0, 0 };
        check_eq25(&sm64, &A, &B, 200, &res, &e25);
        print_message("  cylinder∩plane: residual %.2g m, eq. 25 %.2g\n", res, e25);
        assert_true(res < 1e-12 && e25 < 1e-9);
        check_traced(&sm64, 10, TOL_FD_TRACED);
    }
    /* cone ∩ plane ⊥ axis: a circle of radius h·tan α, at any axis */
    {
        const double apex[3] = { 0.1, -0.2, 0.05 }, ax[3] = { 1, 2, 2 }; /* |ax| = 3 */
        const double al = 25 * M_PI / 180, hgt = 0.08;
        const double c[3] = { apex[0] + hgt / 3, apex[1] + 2 * hgt / 3, apex[2] + 2 * hgt / 3 };
        double st[3] = { c[0] + 0.01, c[1] + 0.03, c[2] - 0.02 };
        isect_def(&d, st);
        set_cone(&d.u.isect.s1, apex, ax, al);
        set_plane(&d.u.isect.s2, c[0], c[1], c[2], 1, 2, 2);
        init64(&d);
        const double r = hgt * tan(al);
        assert_true(fabs(wt_seam_length_f64(&sm64) - 2 * M_PI * r) < 1e-9);
        const ref_surf A = { 3, { apex[0], apex[1], apex[2] }, { 1, 2, 2 }, al, 0 },
                       B = { 0, { c[0], c[1], c[2] }, { 1, 2, 2 }, 0, 0 };
        check_eq25(&sm64, &A, &B, 200, &res, &e25);
        print_message("  cone∩plane: residual %.2g m, eq. 25 %.2g\n", res, e25);
        assert_true(res < 1e-12 && e25 < 1e-9);
        check_traced(&sm64, 10, TOL_FD_TRACED);
    }
    /* sphere ∩ cylinder (a Viviani-like space curve, τ ≠ 0): eq. 25, FD */
    {
        const double st[3] = { 0.09, 0, 0.03 }, p0[3] = { 0.05, 0, 0 }, ax[3] = { 0, 0, 1 };
        isect_def(&d, st);
        set_sphere(&d.u.isect.s1, 0, 0, 0, 0.1);
        set_cyl(&d.u.isect.s2, p0, ax, 0.04);
        init64(&d);
        assert_true(wt_seam_is_closed_f64(&sm64));
        const ref_surf A = { 1, { 0, 0, 0 }, { 0, 0, 1 }, 0.1, 0 }, B = { 2, { 0.05, 0, 0 }, { 0, 0, 1 }, 0.04, 0 };
        check_eq25(&sm64, &A, &B, 300, &res, &e25);
        print_message("  sphere∩cylinder: residual %.2g m, eq. 25 %.2g\n", res, e25);
        assert_true(res < 1e-12 && e25 < 1e-9);
        double tmax = 0;
        for (int k = 0; k < 100; ++k) tmax = fmax(tmax, fabs(pt_at(&sm64, wt_seam_length_f64(&sm64) * k / 100).tau_per_m));
        assert_true(tmax > 1); /* a genuine space curve */
        check_traced(&sm64, 16, TOL_FD_TRACED);
        check_motion_fd(&sm64, 0.1, 0.01, 0.05, 1e-6);
    }
    /* an open intersection of given length: cylinder ∩ plane containing its axis direction → a line */
    {
        const double st[3] = { 0.05, 0.001, 0 }, p0[3] = { 0, 0, 0 }, ax[3] = { 0, 0, 1 };
        isect_def(&d, st);
        set_cyl(&d.u.isect.s1, p0, ax, 0.05);
        set_plane(&d.u.isect.s2, 0, 0, 0, 0, 1, 0);
        d.u.isect.length_m = 0.123;
        init64(&d);
        assert_false(wt_seam_is_closed_f64(&sm64));
        assert_true(fabs(wt_seam_length_f64(&sm64) - 0.123) < 1e-15);
        const wt_seam_point_f64 p = pt_at(&sm64, 0.1);
        assert_true(fabs(fabs(p.p_m[2]) - 0.1) < 1e-12 && fabs(p.p_m[0] - 0.05) < 1e-15);
        check_frames_f64(&p, 1e-14, "line from planes");
        assert_true(p.kappa_per_m == 0); /* straight: planar frame, defined */
    }
}

/* a callback surface (a torus) cut by a plane through its axis: the tube circle */
static void test_isect_callback_torus(void **state)
{
    (void)state;
    const ref_surf T = { 4, { 0, 0, 0 }, { 0, 0, 1 }, 0.1, 0.03 };
    wt_seam_def_f64 d;
    const double st[3] = { 0.135, 0, 0.004 };
    isect_def(&d, st);
    memset(&d.u.isect.s1, 0, sizeof d.u.isect.s1);
    d.u.isect.s1.kind = WT_SURF_CALLBACK;
    d.u.isect.s1.fn = cb_torus;
    d.u.isect.s1.ctx = &T;
    set_plane(&d.u.isect.s2, 0, 0, 0, 0, 1, 0);
    init64(&d);
    assert_true(fabs(wt_seam_length_f64(&sm64) - 2 * M_PI * 0.03) < 1e-9);
    for (int k = 0; k < 50; ++k) {
        const wt_seam_point_f64 p = pt_at(&sm64, wt_seam_length_f64(&sm64) * k / 50);
        assert_true(fabs(hypot(p.p_m[0] - 0.1, p.p_m[2]) - 0.03) < 1e-12);
        assert_true(fabs(p.kappa_per_m) - 1 / 0.03 < 1e-8 / 0.03);
        /* ns = the torus' outward normal: away from the tube centre */
        const double out[3] = { (p.p_m[0] - 0.1) / 0.03, 0, p.p_m[2] / 0.03 };
        assert_true(dist3(p.ns, out) < 1e-10);
    }
    const ref_surf B = { 0, { 0, 0, 0 }, { 0, 1, 0 }, 0, 0 };
    double res, e25;
    check_eq25(&sm64, &T, &B, 200, &res, &e25);
    print_message("  torus(callback)∩plane: residual %.2g m, eq. 25 %.2g\n", res, e25);
    assert_true(res < 1e-12 && e25 < 1e-9);
    check_traced(&sm64, 10, TOL_FD_TRACED);
}

/* ------------------------------------------------------------ saddle */

typedef struct { double R, r, be, e; } sad_t;
static void saddle_P(const sad_t *q, double th, double P[3], double dP[3])
{
    const double sb = sin(q->be), cb = cos(q->be);
    const double y = q->e + q->r * sin(th), w = sqrt(q->R * q->R - y * y);
    const double h = (w + q->r * cos(th) * cb) / sb;
    const double dh = (-y * q->r * cos(th) / w - q->r * sin(th) * cb) / sb;
    const double e1[3] = { sb, 0, -cb }, a[3] = { cb, 0, sb };
    for (int i = 0; i < 3; ++i) {
        P[i] = q->r * cos(th) * e1[i] + h * a[i] + (i == 1 ? q->e + q->r * sin(th) : 0);
        dP[i] = -q->r * sin(th) * e1[i] + dh * a[i] + (i == 1 ? q->r * cos(th) : 0);
    }
}
static double saddle_speed(double th, const void *c)
{
    double P[3], dP[3];
    saddle_P(c, th, P, dP);
    return n3(dP);
}

static void test_saddle(void **state)
{
    (void)state;
    const sad_t cases[] = { { 0.1, 0.05, M_PI / 2, 0 }, { 0.1, 0.05, 60 * M_PI / 180, 0 },
                            { 0.15, 0.06, 75 * M_PI / 180, 0.03 }, { 0.1, 0.09, M_PI / 2, 0 } };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        const sad_t *q = &cases[c];
        wt_seam_def_f64 d;
        wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
        d.u.saddle.R_main_m = q->R;
        d.u.saddle.r_branch_m = q->r;
        d.u.saddle.angle_rad = q->be;
        d.u.saddle.offset_m = q->e;
        if (c == 3) d.step_m = 0.001; /* r/R = 0.9: κ up to ≈ 60 /m at the crotch */
        init64(&d);
        assert_true(wt_seam_is_closed_f64(&sm64));
        const double Lref = trap_periodic(saddle_speed, q, 20000);
        const double L = wt_seam_length_f64(&sm64);
        print_message("  saddle R=%g r=%g angle=%g offset=%g: length %.15g, quadrature %.15g, %u nodes\n", q->R, q->r,
                      q->be * 180 / M_PI, q->e, L, Lref, wt_seam_nodes_used_f64(&sm64));
        assert_true(fabs(L - Lref) < 1e-9 * Lref);
        /* starts at θ = 0 of the analytic parameterisation */
        double P0[3], dP0[3];
        saddle_P(q, 0, P0, dP0);
        assert_true(dist3(pt_at(&sm64, 0).p_m, P0) < 1e-12);
        const ref_surf M = { 2, { 0, 0, 0 }, { 1, 0, 0 }, q->R, 0 },
                       B = { 2, { 0, q->e, 0 }, { cos(q->be), 0, sin(q->be) }, q->r, 0 };
        double res, e25;
        check_eq25(&sm64, &M, &B, 400, &res, &e25);
        print_message("    residual %.2g m, eq. 25 %.2g\n", res, e25);
        assert_true(res < 1e-12 && e25 < 1e-9);
        for (int k = 0; k < 60; ++k) {
            const wt_seam_point_f64 p = pt_at(&sm64, L * k / 60);
            assert_true(p.p_m[2] > 0); /* the outer (upper) weld */
            /* ns = main-pipe outward normal; corner = angle to the branch normal */
            const double n1[3] = { 0, p.p_m[1] / q->R, p.p_m[2] / q->R };
            assert_true(dist3(p.ns, n1) < 1e-12);
            double f, gb[3], H[9];
            ref_eval(&B, p.p_m, &f, gb, H);
            const double gbn = n3(gb), n2[3] = { gb[0] / gbn, gb[1] / gbn, gb[2] / gbn };
            assert_true(fabs(p.corner_rad - acos(d3(n1, n2))) < 1e-9);
            /* the branch is on the +us side (default direction), so the torch tilts toward it */
            assert_true(p.side * d3(p.us, n2) > 0);
        }
        check_traced(&sm64, 20, TOL_FD_TRACED);
        if (c == 0) {
            /* the demo saddle meets at 90° on the flanks (θ = 0, π) */
            assert_true(fabs(pt_at(&sm64, 0).corner_rad - M_PI / 2) < 1e-12);
            check_motion_fd(&sm64, 0.05, 0.01, 0.02, 1e-6);
        }
    }
    /* reversed direction: same curve, opposite tangent, branch still found */
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    d.u.saddle.dir = -1;
    init64(&d);
    const wt_seam_point_f64 p = pt_at(&sm64, 0.01);
    assert_true(p.t[1] > 0.9); /* default runs −y at the start */
}

/* f32 tracing: on both surfaces to < 1e-6 m everywhere (the brief), frames
 * orthonormal to 1e-5 (float), and close to the f64 seam. */
static void test_traced_f32(void **state)
{
    (void)state;
    const wt_seam_kind kinds[] = { WT_SEAM_CURVE, WT_SEAM_ISECT, WT_SEAM_SADDLE, WT_SEAM_PASSES };
    for (size_t c = 0; c < 5; ++c) {
        wt_seam_def_f64 d;
        wt_seam_def_f32 f;
        const wt_seam_kind k = c < 4 ? kinds[c] : WT_SEAM_CURVE;
        wt_seam_def_default_f64(&d, k);
        wt_seam_def_default_f32(&f, k);
        if (c == 4) { /* superellipse, placed away from the origin */
            d.u.curve.shape.kind = f.u.curve.shape.kind = WT_SURF_SUPERELLIPSE;
            d.u.curve.shape.semi_m[1] = f.u.curve.shape.semi_m[1] = 0.03f;
            d.u.curve.shape.exponent = f.u.curve.shape.exponent = 8;
            d.step_m = f.step_m = 0.001f;
            d.place[3] = f.place[3] = 0.45f;
            d.place[7] = f.place[7] = 0.1f;
            d.place[11] = f.place[11] = 0.1f;
        }
        init64(&d);
        const wt_status st = wt_seam_init_f32(&sm32, &f, tab32, CAP);
        if (st != WT_OK) fail_msg("f32 init %s: %s", wt_seam_kind_str(k), wt_status_str(st));
        const double L = wt_seam_length_f64(&sm64);
        assert_true(fabs(wt_seam_length_f32(&sm32) - L) < 1e-5 * L);
        double res = 0, dp = 0;
        for (int j = 0; j <= 2000; ++j) {
            const double s = L * j / 2000;
            wt_seam_point_f32 p;
            if (wt_seam_eval_f32(&sm32, (float)s, &p) != WT_OK) fail_msg("f32 eval at %g", s);
            check_frames_f32(&p, 1e-5, "f32 traced");
            float r[2];
            int n;
            assert_int_equal(wt_seam_residual_f32(&sm32, p.segment, p.p_m, r, &n), WT_OK);
            res = fmax(res, fmax(fabs(r[0]), fabs(r[1])));
            const wt_seam_point_f64 q = pt_at(&sm64, s);
            for (int i = 0; i < 3; ++i) dp = fmax(dp, fabs(p.p_m[i] - q.p_m[i]));
        }
        print_message("  f32 %s: residual %.2g m, |p32 − p64| %.2g m\n", wt_seam_kind_str(k), res, dp);
        assert_true(res < 1e-6);
        assert_true(dp < 1e-5); /* float arc length accumulates over ≈ 200 steps */
    }
}

static void test_bad_traced(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    /* surfaces that do not meet */
    const double st[3] = { 0, 0, 0.3 };
    isect_def(&d, st);
    set_sphere(&d.u.isect.s1, 0, 0, 0, 0.1);
    set_plane(&d.u.isect.s2, 0, 0, 0.3, 0, 0, 1);
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_NO_INTERSECTION);
    /* two disjoint spheres */
    set_sphere(&d.u.isect.s2, 0.5, 0, 0, 0.1);
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_NO_INTERSECTION);
    /* tangent: a plane touching the sphere */
    const double st2[3] = { 0.01, 0, 0.1 };
    isect_def(&d, st2);
    set_sphere(&d.u.isect.s1, 0, 0, 0, 0.1);
    set_plane(&d.u.isect.s2, 0, 0, 0.1, 0, 0, 1);
    const wt_status ts = wt_seam_init_f64(&sm64, &d, tab64, CAP);
    assert_true(ts == WT_E_SINGULAR || ts == WT_E_NO_INTERSECTION);
    /* table too small */
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, 50), WT_E_MAXITER); /* did not close within 50 nodes */
    wt_seam_def_default_f64(&d, WT_SEAM_ISECT);
    d.u.isect.length_m = 1.0; /* open, 500 nodes at 2 mm */
    d.u.isect.s2.dir[0] = 1;  /* any plane through the sphere: an open arc would wrap… length beyond the table */
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, 100), WT_E_CAPACITY);
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    assert_int_equal(wt_seam_init_f64(&sm64, &d, NULL, 0), WT_E_CAPACITY);
    /* a closed seam is expected but the curve is a line: never closes */
    const double st3[3] = { 0.05, 0.001, 0 }, p0[3] = { 0, 0, 0 }, ax[3] = { 0, 0, 1 };
    isect_def(&d, st3);
    set_cyl(&d.u.isect.s1, p0, ax, 0.05);
    set_plane(&d.u.isect.s2, 0, 0, 0, 0, 1, 0);
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, 300), WT_E_MAXITER);
    /* step too coarse for the curvature (κ·step > 0.25) */
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    d.u.curve.shape.semi_m[0] = d.u.curve.shape.semi_m[1] = 0.005;
    d.u.curve.start_m[0] = 0.005;
    d.step_m = 0.002;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    /* bad shapes and values */
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    d.u.curve.shape.kind = WT_SURF_SUPERELLIPSE;
    d.u.curve.shape.exponent = 3;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    d.u.curve.shape.semi_m[1] = -1;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    d.u.curve.shape.semi_m[1] = NAN;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_NONFINITE);
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    d.u.curve.shape.kind = WT_SURF_PLANE; /* not a planar curve shape */
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_CURVE);
    d.u.curve.start_m[0] = 0; /* the centre: the gradient vanishes there */
    assert_int_not_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_OK);
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    d.u.saddle.r_branch_m = 0.1; /* r = R: the equal tee has corners */
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    d.u.saddle.r_branch_m = 0.05;
    d.u.saddle.offset_m = 0.06; /* |e| + r > R */
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    d.u.saddle.offset_m = 0;
    d.u.saddle.angle_rad = 0.01;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_ISECT);
    d.u.isect.s1.kind = WT_SURF_CONE;
    d.u.isect.s1.half_angle_rad = 2;
    d.u.isect.s1.dir[2] = 1;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_ISECT);
    d.u.isect.s2.dir[2] = 0; /* zero plane normal */
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_ISECT);
    d.u.isect.dir = 0;
    assert_int_equal(wt_seam_init_f64(&sm64, &d, tab64, CAP), WT_E_ARG);
    /* residual helper on an analytic seam reports 0 values */
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    init64(&d);
    double r[2];
    int n = 7;
    assert_int_equal(wt_seam_residual_f64(&sm64, 0, d.u.line.A_m, r, &n), WT_OK);
    assert_int_equal(n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_curve_circle),      cmocka_unit_test(test_curve_ellipse),
        cmocka_unit_test(test_curve_superellipse), cmocka_unit_test(test_curve_callback),
        cmocka_unit_test(test_isect_quadrics),    cmocka_unit_test(test_isect_callback_torus),
        cmocka_unit_test(test_saddle),            cmocka_unit_test(test_traced_f32),
        cmocka_unit_test(test_bad_traced),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
