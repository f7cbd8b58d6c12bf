/* Surfaces in parallel passes (ERRATA §5: "tracking an area by decomposing it
 * to parallel curves"): serpentine order, linking moves on the surface, and
 * closed-form lengths for a plane, a cylinder and a sphere. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "seam_checks.h"
#include "wt_seam.h"
#include "wt_travel.h"

#define CAP 40000
static wt_seam_node_f64 tab[CAP];
static wt_seam_f64 sm;

static void init(const wt_seam_def_f64 *d)
{
    const wt_status st = wt_seam_init_f64(&sm, d, tab, CAP);
    if (st != WT_OK) fail_msg("init: %s", wt_status_str(st));
}

/* every point on the surface and on its segment's plane; the segments join */
static void check_segments(double (*surf_res)(const double *), int count)
{
    assert_int_equal(wt_seam_segments_f64(&sm), (uint32_t)(2 * count - 1));
    double prev_end[3] = { 0, 0, 0 };
    for (uint32_t k = 0; k < wt_seam_segments_f64(&sm); ++k) {
        double s0, len;
        int link;
        assert_int_equal(wt_seam_segment_f64(&sm, k, &s0, &len, &link), WT_OK);
        assert_int_equal(link, (int)(k % 2)); /* pass, link, pass, … */
        const wt_seam_point_f64 a = pt_at(&sm, s0);
        if (k > 0) assert_true(dist3(a.p_m, prev_end) < 1e-12); /* continuous position */
        for (int j = 0; j <= 50; ++j) { /* inside the segment, and its last point */
            const double s = j < 50 ? s0 + len * (j + 0.3) / 50 : s0 + len * (1 - 1e-12);
            const wt_seam_point_f64 p = pt_at(&sm, s);
            if (p.segment != k) fail_msg("segment lookup at s=%g: %u != %u", s, p.segment, k);
            assert_true(fabs(surf_res(p.p_m)) < 1e-12);
            double r[2];
            int n;
            assert_int_equal(wt_seam_residual_f64(&sm, k, p.p_m, r, &n), WT_OK);
            assert_true(n == 2 && fabs(r[0]) < 1e-12 && fabs(r[1]) < 1e-12);
            check_frames_f64(&p, 1e-13, "passes");
            assert_int_equal(p.is_link, link);
        }
        const wt_seam_point_f64 e = pt_at(&sm, s0 + len - 1e-12 * len);
        memcpy(prev_end, e.p_m, sizeof prev_end);
        if (len > 1e-3) check_point_fd(&sm, s0 + len / 2, 1e-4 * fmin(1, len / 0.01), TOL_FD_TRACED);
    }
}

static double res_plane(const double *x) { return x[2] - 0.01; }

static void test_passes_plane(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    wt_seam_passes_def_f64 *q = &d.u.passes;
    q->surf.p_m[2] = 0.01; /* plate z = 0.01 */
    q->count = 4;
    q->spacing_m = 0.006;
    q->first_m = 0.02;
    q->from_m = 0.01;
    q->to_m = 0.09;
    q->seed_m[0] = 0.01; q->seed_m[1] = 0.02; q->seed_m[2] = 0.05;
    init(&d);
    /* 4 passes of 80 mm along x at y = 0.02, 0.026, …, 3 links of 6 mm along y */
    assert_true(fabs(wt_seam_length_f64(&sm) - (4 * 0.08 + 3 * 0.006)) < 1e-12);
    check_segments(res_plane, 4);
    for (int k = 0; k < 4; ++k) {
        double s0, len;
        int link;
        wt_seam_segment_f64(&sm, 2 * k, &s0, &len, &link);
        const wt_seam_point_f64 a = pt_at(&sm, s0), b = pt_at(&sm, s0 + len / 2);
        const double y = 0.02 + 0.006 * k, x0 = (k % 2 == 0) ? 0.01 : 0.09;
        assert_true(fabs(a.p_m[0] - x0) < 1e-12 && fabs(a.p_m[1] - y) < 1e-12 && fabs(a.p_m[2] - 0.01) < 1e-12);
        /* serpentine: +x on even passes, −x on odd ones */
        assert_true(fabs(b.t[0] - ((k % 2 == 0) ? 1 : -1)) < 1e-12);
        assert_true(b.ns[2] > 0.999999); /* the plate's normal */
        assert_true(b.kappa_per_m == 0);
    }
    /* the time law stops at every corner: 7 S-curves */
    wt_travel_f64 tr;
    const wt_travel_limits_f64 lim = { 0.01, 0.1, 1.0 };
    assert_int_equal(wt_travel_plan_seam_f64(&tr, &lim, &sm, 0), WT_OK);
    assert_int_equal(tr.nseg, 7);
    for (uint32_t k = 1; k < tr.nseg; ++k) {
        wt_travel_state_f64 st;
        assert_int_equal(wt_travel_eval_f64(&tr, tr.seg[k].t0_s, &st), WT_OK);
        assert_true(st.sd_m_s == 0 && st.sdd_m_s2 == 0); /* at rest at the corner */
    }
}

static double res_cyl(const double *x) { return hypot(x[0], x[1]) - 0.08; }

/* cylinder (axis z, R 0.08) cut by planes z = c_k into arcs between the
 * planes x = −0.04 and x = 0.04 on the y > 0 side; links run along z */
static void test_passes_cylinder(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    wt_seam_passes_def_f64 *q = &d.u.passes;
    memset(&q->surf, 0, sizeof q->surf);
    q->surf.kind = WT_SURF_CYLINDER;
    q->surf.dir[2] = 1;
    q->surf.radius_m = 0.08;
    memset(q->normal, 0, sizeof q->normal);
    q->normal[2] = 1;
    q->first_m = 0.0;
    q->spacing_m = 0.005;
    q->count = 5;
    memset(q->travel, 0, sizeof q->travel);
    q->travel[0] = 1;
    q->from_m = -0.04;
    q->to_m = 0.04;
    q->seed_m[0] = -0.04; q->seed_m[1] = 0.07; q->seed_m[2] = 0.001;
    init(&d);
    const double R = 0.08, arc = R * (acos(-0.04 / R) - acos(0.04 / R));
    assert_true(fabs(wt_seam_length_f64(&sm) - (5 * arc + 4 * 0.005)) < 1e-9);
    check_segments(res_cyl, 5);
    const wt_seam_point_f64 p = pt_at(&sm, arc / 2);
    assert_true(fabs(p.p_m[1] - R) < 1e-9 && fabs(p.kappa_per_m) - 1 / R < 1e-8);
    assert_true(p.ns[1] > 0.999999); /* outward */
}

static double res_sph(const double *x) { return n3(x) - 0.1; }

/* sphere R 0.1 cut by planes z = c_k: arcs of radius sqrt(R² − c²) between
 * x = −a and x = a; links on the plane x = ±a along circles of radius sqrt(R² − a²) */
static void test_passes_sphere(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    wt_seam_passes_def_f64 *q = &d.u.passes;
    memset(&q->surf, 0, sizeof q->surf);
    q->surf.kind = WT_SURF_SPHERE;
    q->surf.radius_m = 0.1;
    memset(q->normal, 0, sizeof q->normal);
    q->normal[2] = 1;
    q->first_m = 0.01;
    q->spacing_m = 0.01;
    q->count = 4;
    memset(q->travel, 0, sizeof q->travel);
    q->travel[0] = 1;
    const double a = 0.03, R = 0.1;
    q->from_m = -a;
    q->to_m = a;
    q->seed_m[0] = -a; q->seed_m[1] = 0.09; q->seed_m[2] = 0.01;
    init(&d);
    double Lref = 0;
    for (int k = 0; k < 4; ++k) {
        const double c = 0.01 + 0.01 * k, r = sqrt(R * R - c * c);
        Lref += r * (acos(-a / r) - acos(a / r));
        if (k < 3) {
            const double rho = sqrt(R * R - a * a);
            Lref += rho * (asin((c + 0.01) / rho) - asin(c / rho));
        }
    }
    assert_true(fabs(wt_seam_length_f64(&sm) - Lref) < 1e-9);
    check_segments(res_sph, 4);
}

/* a callback surface (a sphere written here) gives the built-in sphere's passes */
static wt_status cb_sphere(const void *ctx, const double x[3], double *f, double g[3], double H[9])
{
    const double R = *(const double *)ctx;
    *f = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - R * R;
    memset(H, 0, 9 * sizeof *H);
    for (int i = 0; i < 3; ++i) { g[i] = 2 * x[i]; H[4 * i] = 2; }
    return WT_OK;
}

static void test_passes_callback(void **state)
{
    (void)state;
    static wt_seam_node_f64 tab2[CAP];
    static wt_seam_f64 ref;
    static const double R = 0.1;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    wt_seam_passes_def_f64 *q = &d.u.passes;
    memset(&q->surf, 0, sizeof q->surf);
    q->surf.kind = WT_SURF_SPHERE;
    q->surf.radius_m = R;
    memset(q->normal, 0, sizeof q->normal);
    q->normal[2] = 1;
    q->first_m = 0.01;
    q->spacing_m = 0.01;
    q->count = 3;
    memset(q->travel, 0, sizeof q->travel);
    q->travel[0] = 1;
    q->from_m = -0.03;
    q->to_m = 0.03;
    q->seed_m[0] = -0.03; q->seed_m[1] = 0.09; q->seed_m[2] = 0.01;
    assert_int_equal(wt_seam_init_f64(&ref, &d, tab2, CAP), WT_OK);
    memset(&q->surf, 0, sizeof q->surf);
    q->surf.kind = WT_SURF_CALLBACK;
    q->surf.fn = cb_sphere;
    q->surf.ctx = &R;
    init(&d);
    assert_int_equal(wt_seam_segments_f64(&sm), 5);
    assert_true(fabs(wt_seam_length_f64(&sm) - wt_seam_length_f64(&ref)) < 1e-12);
    for (int k = 0; k < 100; ++k) {
        const double s = wt_seam_length_f64(&ref) * (k + 0.5) / 100;
        const wt_seam_point_f64 a = pt_at(&sm, s), b = pt_at(&ref, s);
        assert_true(dist3(a.p_m, b.p_m) < 1e-12 && dist3(a.t, b.t) < 1e-9 && dist3(a.ns, b.ns) < 1e-12);
    }
}

static void test_passes_bad(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    d.u.passes.count = 0;
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, CAP), WT_E_ARG);
    d.u.passes.count = WT_SEAM_MAX_PASSES + 1;
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, CAP), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    d.u.passes.spacing_m = 0;
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, CAP), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    d.u.passes.to_m = d.u.passes.from_m;
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, CAP), WT_E_ARG);
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    memcpy(d.u.passes.travel, d.u.passes.normal, sizeof d.u.passes.travel); /* along the normal */
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, CAP), WT_E_ARG);
    /* planes that miss the surface: sphere R 0.1, first pass at z = 0.2 */
    wt_seam_def_default_f64(&d, WT_SEAM_PASSES);
    memset(&d.u.passes.surf, 0, sizeof d.u.passes.surf);
    d.u.passes.surf.kind = WT_SURF_SPHERE;
    d.u.passes.surf.radius_m = 0.1;
    d.u.passes.normal[1] = 0; d.u.passes.normal[2] = 1;
    d.u.passes.first_m = 0.2;
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, CAP), WT_E_NO_INTERSECTION);
    /* a bound the pass never reaches (beyond the sphere) */
    d.u.passes.first_m = 0.0;
    d.u.passes.from_m = -0.05;
    d.u.passes.to_m = 0.2;
    d.u.passes.seed_m[0] = -0.05; d.u.passes.seed_m[1] = 0.08;
    assert_int_equal(wt_seam_init_f64(&sm, &d, tab, 2000), WT_E_MAXITER);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_passes_plane), cmocka_unit_test(test_passes_cylinder),
        cmocka_unit_test(test_passes_sphere), cmocka_unit_test(test_passes_callback),
        cmocka_unit_test(test_passes_bad),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
