/* The actual workpiece (sim/wt_workpiece.h) against analytic cases: the
 * joints' cross-sections (fillet at 90° and 60°, lap with the laser's
 * shadow, V-groove with a gap and a gap change, square butt), the rigid
 * fit-up against an independent Rodrigues transform of the nominal part, the
 * bows against the circle through the seam's ends and middle, the lateral
 * wave, the arc's wall as a cylinder, the helix's base as the pipe, the
 * saddle's pipes, the nearest-point and plane queries, run-time moves, and
 * the rejections. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "wt_linalg.h"
#include "wt_test.h"
#include "wpspec.h"
#include "wt_workpiece.h"

#define DEG (M_PI / 180.0)

static wt_seam_def_f64 line_def(double L)
{
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    d.u.line.A_m[0] = d.u.line.A_m[1] = d.u.line.A_m[2] = 0;
    d.u.line.B_m[0] = L;
    d.u.line.B_m[1] = d.u.line.B_m[2] = 0;
    d.u.line.normal[0] = d.u.line.normal[1] = 0;
    d.u.line.normal[2] = 1;
    return d;
}

static wt_joint_def joint(wt_seam_kind seam, wt_joint_kind k, double angle_deg, double gap, double thick)
{
    wt_joint_given g;
    memset(&g, 0, sizeof g);
    g.kind_set = seam == WT_SEAM_LINE || seam == WT_SEAM_ARC || seam == WT_SEAM_HELIX;
    g.kind = k;
    if (angle_deg > 0) { g.angle_set = 1; g.angle_rad = angle_deg * DEG; }
    if (gap >= 0) { g.gap_set = 1; g.gap_m = gap; }
    if (thick > 0) { g.thickness_set = 1; g.thickness_m = thick; }
    wt_joint_def j;
    const char *key;
    char why[200];
    if (wt_joint_resolve(seam, &g, &j, &key, why, sizeof why)) fail_msg("joint: %s: %s", key, why);
    return j;
}

static wt_wp *make(const wt_seam_def_f64 *d, const wt_joint_def *j, const wt_wp_def *w)
{
    wt_wp *wp = NULL;
    char err[300];
    const int rc = wt_wp_create(d, j, w, &wp, err, sizeof err);
    if (rc) fail_msg("wt_wp_create: %d %s", rc, err);
    return wp;
}

static double ray(const wt_wp *wp, double ox, double oy, double oz, double dx, double dy, double dz, double pt[3])
{
    const double o[3] = { ox, oy, oz };
    double d[3] = { dx, dy, dz };
    const double n = sqrt(dx * dx + dy * dy + dz * dz);
    for (int i = 0; i < 3; ++i) d[i] /= n;
    double s = NAN;
    wt_wp_hit h;
    const int rc = wt_wp_raycast(wp, o, d, 0.3, &s, &h);
    if (rc < 0) fail_msg("raycast: %d", rc);
    if (rc == 0) return -1;
    if (pt) memcpy(pt, h.point_m, sizeof h.point_m);
    return h.dist_m;
}

static void near(double a, double b, double tol, const char *what)
{
    if (!(fabs(a - b) <= tol)) fail_msg("%s: %.12g vs %.12g (|diff| %.3g > %.3g)", what, a, b, fabs(a - b), tol);
}

static void test_fillet_nominal(void **state)
{
    (void)state;
    const wt_seam_def_f64 d = line_def(0.3);
    wt_joint_def j = joint(WT_SEAM_LINE, WT_JOINT_FILLET, 0, -1, 0);
    assert_true(fabs(j.angle_rad - M_PI / 2) < 1e-15); /* the default */
    wt_wp *wp = make(&d, &j, NULL);
    /* the open wedge is y > 0, z > 0 (us = z × x = y; the wall on −us) */
    double s = NAN, dist;
    const double x1[3] = { 0.1, 0.003, 0.004 };
    assert_int_equal(wt_wp_distance(wp, x1, &s, &dist, NULL), 0);
    near(dist, 0.003, 1e-12, "distance to the wall");
    near(s, 0.1, 1e-12, "foot point");
    const double x2[3] = { 0.1, -0.002, -0.001 }; /* inside both plates */
    assert_int_equal(wt_wp_distance(wp, x2, &s, &dist, NULL), 0);
    assert_true(dist < 0);
    double p[3];
    near(ray(wp, 0.1, 0.01, 0.08, 0, 0, -1, p), 0.08, 1e-9, "down onto the base");
    near(p[2], 0, 1e-9, "base z");
    /* toward the wall: hits y = 0 at z = 0.0125 after 0.75 of the way */
    near(ray(wp, 0.1, 0.03, 0.05, 0, -0.04, -0.05, p), 0.75 * sqrt(0.04 * 0.04 + 0.05 * 0.05), 1e-9, "onto the wall");
    near(p[1], 0, 1e-9, "wall y");
    near(p[2], 0.0125, 1e-9, "wall z");
    double n[3];
    assert_int_equal(wt_wp_normal(wp, p, &s, n), 0);
    near(n[1], 1, 1e-6, "wall normal +us");
    /* from a start before the hit: the same hit; from inside the material: a hit at the start */
    {
        const double o[3] = { 0.1, 0.01, 0.08 }, dn[3] = { 0, 0, -1 };
        wt_wp_hit h1, h2;
        double s1 = NAN, s2 = NAN;
        assert_int_equal(wt_wp_raycast(wp, o, dn, 0.3, &s1, &h1), 1);
        assert_int_equal(wt_wp_raycast_from(wp, o, dn, 0.079, 0.3, &s2, &h2), 1);
        near(h2.dist_m, h1.dist_m, 1e-10, "raycast_from: the same hit");
        assert_true(h2.evals < h1.evals);
        assert_int_equal(wt_wp_raycast_from(wp, o, dn, 0.081, 0.3, &s2, &h2), 1);
        near(h2.dist_m, 0.081, 0, "raycast_from inside: at the start");
        assert_int_equal(wt_wp_raycast_from(wp, o, dn, 0.4, 0.3, &s2, &h2), -EINVAL);
    }
    wt_wp_seam_pt sp;
    assert_int_equal(wt_wp_seam_at(wp, 0.1, &sp), 0);
    near(sp.p_m[0], 0.1, 1e-12, "seam x");
    near(fabs(sp.p_m[1]) + fabs(sp.p_m[2]), 0, 1e-12, "seam on the line");
    near(sp.bisector[1], sqrt(0.5), 1e-12, "bisector y");
    near(sp.bisector[2], sqrt(0.5), 1e-12, "bisector z");
    wt_wp_destroy(wp);
    /* 60°: the wall rises along (cos 60°, sin 60°) from the root and overhangs the base */
    j = joint(WT_SEAM_LINE, WT_JOINT_FILLET, 60, -1, 0);
    wp = make(&d, &j, NULL);
    near(ray(wp, 0.2, 0.05, 0.001, 0, -1, 0, p), 0.05 - 0.001 / tan(60 * DEG), 1e-9, "across onto the 60° wall");
    near(ray(wp, 0.2, 0.05, 0.02, 0, 0, -1, p), 0.02, 1e-9, "under the wall's overhang: onto the base");
    const double above[3] = { 0.2, 0.002, 0.08 }; /* above the wall's line: in the wall */
    assert_int_equal(wt_wp_distance(wp, above, &s, &dist, NULL), 0);
    assert_true(dist < 0);
    wt_wp_destroy(wp);
}

/* Rodrigues, written here independently of the firmware */
static void rodrigues(const double r[3], double R[9])
{
    const double th = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const double k[3] = { r[0] / th, r[1] / th, r[2] / th };
    const double c = cos(th), s = sin(th), v = 1 - c;
    const double M[9] = { c + k[0] * k[0] * v,        k[0] * k[1] * v - k[2] * s, k[0] * k[2] * v + k[1] * s,
                          k[1] * k[0] * v + k[2] * s, c + k[1] * k[1] * v,        k[1] * k[2] * v - k[0] * s,
                          k[2] * k[0] * v - k[1] * s, k[2] * k[1] * v + k[0] * s, c + k[2] * k[2] * v };
    memcpy(R, M, sizeof M);
}

static void test_fitup(void **state)
{
    (void)state;
    wt_seam_def_f64 d = line_def(0.3);
    /* a placed line: not through the origin, so "about the start point" matters */
    const double org[3] = { 0.4, -0.1, 0.2 }, rv[3] = { 0, 0, 0.3 };
    wt_tf_from_pose_f64(org, rv, d.place);
    const wt_joint_def j = joint(WT_SEAM_LINE, WT_JOINT_FILLET, 0, -1, 0);
    wt_wp_def w;
    wt_wp_def_default(&w);
    const double off[3] = { 0.001, 0.002, -0.0005 }, rot[3] = { 1 * DEG, -0.5 * DEG, 2 * DEG };
    memcpy(w.offset_m, off, sizeof off);
    memcpy(w.rot_rad, rot, sizeof rot);
    wt_wp *act = make(&d, &j, &w), *nom = make(&d, &j, NULL);
    double R[9];
    rodrigues(rot, R);
    wt_wp_seam_pt p0;
    wt_wp_seam_at(nom, 0, &p0);
    for (int k = 0; k <= 6; ++k) {
        const double s = 0.05 * k;
        wt_wp_seam_pt a, n;
        wt_wp_seam_at(act, s, &a);
        wt_wp_seam_at(nom, s, &n);
        for (int i = 0; i < 3; ++i) {
            double y = p0.p_m[i] + off[i];
            for (int c = 0; c < 3; ++c) y += R[3 * i + c] * (n.p_m[c] - p0.p_m[c]);
            near(a.p_m[i], y, 1e-12, "fitted seam point");
            double t = 0;
            for (int c = 0; c < 3; ++c) t += R[3 * i + c] * n.t[c];
            near(a.t[i], t, 1e-12, "fitted tangent");
        }
    }
    /* a ray on the actual part = the un-fitted ray on the nominal part, fitted */
    wt_rng g;
    wt_rng_seed(&g, 7);
    for (int k = 0; k < 50; ++k) {
        wt_wp_seam_pt n;
        wt_wp_seam_at(nom, wt_rng_uniform(&g, 0.02, 0.28), &n);
        double o[3], dir[3];
        const double ly = wt_rng_uniform(&g, -0.01, 0.012), up = 0.08;
        for (int i = 0; i < 3; ++i) {
            o[i] = n.p_m[i] + ly * n.us[i] + up * n.ns[i] + 0.01 * n.us[i];
            dir[i] = -n.ns[i] - wt_rng_uniform(&g, 0.0, 0.2) * n.us[i];
        }
        double o1[3], d1[3];
        for (int i = 0; i < 3; ++i) {
            o1[i] = 0;
            d1[i] = 0;
            for (int c = 0; c < 3; ++c) { /* A⁻¹: Rᵀ(y − p0 − off) + p0 */
                o1[i] += R[3 * c + i] * (o[c] - p0.p_m[c] - off[c]);
                d1[i] += R[3 * c + i] * dir[c];
            }
            o1[i] += p0.p_m[i];
        }
        wt_wp_hit ha, hn;
        double sa = NAN, sn = NAN;
        const int ra = wt_wp_raycast(act, o, dir, 0.3, &sa, &ha), rn = wt_wp_raycast(nom, o1, d1, 0.3, &sn, &hn);
        assert_int_equal(ra, rn);
        if (ra != 1) continue;
        near(ha.dist_m, hn.dist_m, 1e-9, "fitted ray distance");
        assert_int_equal(ha.solid, hn.solid);
    }
    /* moved at run time: back to nominal */
    const double z[3] = { 0, 0, 0 };
    assert_int_equal(wt_wp_set_fitup(act, z, z), 0);
    wt_wp_seam_pt a, n;
    wt_wp_seam_at(act, 0.2, &a);
    wt_wp_seam_at(nom, 0.2, &n);
    near(a.p_m[0] - n.p_m[0] + a.p_m[1] - n.p_m[1] + a.p_m[2] - n.p_m[2], 0, 1e-15, "fit-up removed");
    const double bad[3] = { NAN, 0, 0 };
    assert_int_equal(wt_wp_set_fitup(act, bad, z), -EDOM);
    wt_wp_destroy(act);
    wt_wp_destroy(nom);
}

/* The circle through (0,0), (L/2, A), (L, 0) in (x, offset): centre (L/2, A − ρ). */
static void check_bow(int lateral)
{
    const double L = 0.3, A = 0.002;
    const wt_seam_def_f64 d = line_def(L);
    const wt_joint_def j = joint(WT_SEAM_LINE, WT_JOINT_FILLET, 0, -1, 0);
    wt_wp_def w;
    wt_wp_def_default(&w);
    if (lateral) w.bow_lat_m = A;
    else w.bow_m = A;
    wt_wp *wp = make(&d, &j, &w);
    /* the centre from the three points, by the perpendicular bisectors (independent of ρ's formula) */
    const double P1[2] = { 0, 0 }, P2[2] = { L / 2, A };
    const double mx = 0.5 * (P1[0] + P2[0]), my = 0.5 * (P1[1] + P2[1]);
    const double ux = P2[0] - P1[0], uy = P2[1] - P1[1];
    /* centre on x = L/2: (L/2 − mx)·ux + (cy − my)·uy = 0 */
    const double cy = my - (L / 2 - mx) * ux / uy, rho = A - cy;
    const int ax = lateral ? 1 : 2;
    for (int k = 0; k <= 12; ++k) {
        const double s = L * k / 12.0;
        wt_wp_seam_pt p;
        wt_wp_seam_at(wp, s, &p);
        near(p.p_m[0], s, 1e-12, "bow keeps x");
        near(p.p_m[3 - ax], 0, 1e-15, "bow in its own direction only");
        const double r = sqrt((p.p_m[0] - L / 2) * (p.p_m[0] - L / 2) + (p.p_m[ax] - cy) * (p.p_m[ax] - cy));
        near(r, rho, 1e-10, "on the circle");
    }
    wt_wp_seam_pt mid;
    wt_wp_seam_at(wp, L / 2, &mid);
    near(mid.p_m[ax], A, 1e-12, "sagitta");
    /* the surfaces move with the seam: the base (vertical bow) or the wall (lateral) */
    for (int k = 1; k < 12; ++k) {
        const double s = L * k / 12.0, off = sqrt(rho * rho - (s - L / 2) * (s - L / 2)) - (rho - A);
        double pt[3];
        if (lateral) near(ray(wp, s, 0.03, 0.003, 0, -1, 0, pt), 0.03 - off, 1e-9, "onto the bowed wall");
        else near(ray(wp, s, 0.005, 0.08, 0, 0, -1, pt), 0.08 - off, 1e-9, "onto the bowed base");
    }
    wt_wp_destroy(wp);
}

static void test_bows(void **state)
{
    (void)state;
    check_bow(0);
    check_bow(1);
}

static void test_wave_nearest_plane(void **state)
{
    (void)state;
    const double L = 0.3, A = 0.001, lam = 0.1;
    const wt_seam_def_f64 d = line_def(L);
    const wt_joint_def j = joint(WT_SEAM_LINE, WT_JOINT_FILLET, 0, -1, 0);
    wt_wp_def w;
    wt_wp_def_default(&w);
    w.wave_m = A;
    w.wave_len_m = lam;
    w.bow_m = 0.002;
    w.offset_m[1] = 0.0015;
    w.rot_rad[2] = 0.7 * DEG;
    wt_wp *wp = make(&d, &j, &w);
    w.offset_m[1] = 0;
    w.rot_rad[2] = 0;
    w.bow_m = 0;
    wt_wp *wv = make(&d, &j, &w);
    for (int k = 1; k < 20; ++k) {
        const double s = L * k / 20.0;
        wt_wp_seam_pt p;
        wt_wp_seam_at(wv, s, &p);
        near(p.p_m[1], A * sin(2 * M_PI * s / lam), 1e-15, "wave");
        double pt[3];
        near(ray(wv, s, 0.02, 0.003, 0, -1, 0, pt), 0.02 - A * sin(2 * M_PI * s / lam), 1e-9, "onto the waving wall");
    }
    /* nearest point: c(s0) + 0.7 mm us + 0.4 mm ns → s0, (0, 7e-4, 4e-4) */
    for (int k = 1; k < 10; ++k) {
        const double s0 = L * k / 10.0;
        wt_wp_seam_pt p, q;
        wt_wp_seam_at(wp, s0, &p);
        double x[3], e[3];
        for (int i = 0; i < 3; ++i) x[i] = p.p_m[i] + 7e-4 * p.us[i] + 4e-4 * p.ns[i];
        assert_int_equal(wt_wp_seam_nearest(wp, x, s0 + 0.003, &q, e), 0);
        near(q.s_m, s0, 1e-10, "nearest s");
        near(e[0], 0, 1e-12, "along");
        near(e[1], 7e-4, 1e-9, "lateral");
        near(e[2], 4e-4, 1e-9, "vertical");
        /* without a hint */
        assert_int_equal(wt_wp_seam_nearest(wp, x, NAN, &q, e), 0);
        near(q.s_m, s0, 1e-10, "nearest s, no hint");
        /* the plane through c(s0), tilted 20° from the seam's normal plane */
        double n[3];
        for (int i = 0; i < 3; ++i) n[i] = cos(20 * DEG) * p.t[i] + sin(20 * DEG) * p.us[i];
        assert_int_equal(wt_wp_seam_plane(wp, p.p_m, n, s0 - 0.01, &q), 0);
        near(q.s_m, s0, 1e-10, "plane crossing");
    }
    wt_wp_destroy(wp);
    wt_wp_destroy(wv);
}

static void test_vgroove_butt_lap(void **state)
{
    (void)state;
    const double L = 0.2;
    const wt_seam_def_f64 d = line_def(L);
    double pt[3];
    /* V-groove 60°, depth 10 mm, gap 2 mm, opening by 2 mm along the seam */
    wt_joint_def j = joint(WT_SEAM_LINE, WT_JOINT_VGROOVE, 0, 0.002, 0);
    assert_true(fabs(j.angle_rad - 60 * DEG) < 1e-15 && j.thickness_m == 0.01);
    wt_wp_def w;
    wt_wp_def_default(&w);
    w.gap_m = 0.002;
    wt_wp *wp = make(&d, &j, &w);
    const double t30 = tan(30 * DEG);
    near(ray(wp, 0.0, 0.0, 0.08, 0, 0, -1, pt), -1, 0, "through the gap: nothing");
    near(ray(wp, 0.0, 0.003, 0.08, 0, 0, -1, pt), 0.08 - (0.003 - 0.001) / t30, 1e-9, "right bevel");
    near(ray(wp, 0.0, -0.004, 0.08, 0, 0, -1, pt), 0.08 - (0.004 - 0.001) / t30, 1e-9, "left bevel");
    near(ray(wp, 0.0, 0.008, 0.08, 0, 0, -1, pt), 0.07, 1e-9, "top");
    /* at s = L/2 the gap is 3 mm */
    near(ray(wp, L / 2, 0.0014, 0.08, 0, 0, -1, pt), -1, 0, "the opened gap");
    near(ray(wp, L / 2, 0.003, 0.08, 0, 0, -1, pt), 0.08 - (0.003 - 0.0015) / t30, 1e-9, "bevel of the opened gap");
    wt_wp_seam_pt sp;
    wt_wp_seam_at(wp, L / 2, &sp);
    near(sp.gap_m, 0.003, 1e-15, "gap at L/2");
    near(sp.bisector[2], 1, 1e-15, "V bisector up");
    wt_wp_destroy(wp);
    /* square butt: gap 1 mm by default, plates 10 mm */
    j = joint(WT_SEAM_LINE, WT_JOINT_BUTT, 0, -1, 0);
    wp = make(&d, &j, NULL);
    near(ray(wp, 0.1, 0.0, 0.08, 0, 0, -1, pt), -1, 0, "through the butt gap");
    near(ray(wp, 0.1, 0.0006, 0.08, 0, 0, -1, pt), 0.08, 1e-9, "butt plate top");
    near(ray(wp, 0.1, 0.0, -0.005, 0, 1, 0, pt), 0.0005, 1e-9, "butt edge face");
    wt_wp_destroy(wp);
    /* lap, upper plate 3 mm on the −us side; the laser's shadow at its edge */
    j = joint(WT_SEAM_LINE, WT_JOINT_LAP, 0, -1, 0);
    wp = make(&d, &j, NULL);
    near(ray(wp, 0.1, 0.002, 0.08, 0, 0, -1, pt), 0.08, 1e-9, "lower plate");
    near(ray(wp, 0.1, -0.002, 0.08, 0, 0, -1, pt), 0.077, 1e-9, "upper plate");
    /* from over the upper plate toward y = 1 mm: clears the edge (z 3.8 mm at y = 0) */
    near(ray(wp, 0.1, -0.02, 0.08, 0, 0.021, -0.08, pt), sqrt(0.021 * 0.021 + 0.08 * 0.08), 1e-9, "past the edge");
    near(pt[1], 0.001, 1e-9, "lit lower plate");
    /* toward y = 0.5 mm: in the upper plate's shadow (the ray meets its top at z = 3 mm, y < 0) */
    ray(wp, 0.1, -0.02, 0.08, 0, 0.0205, -0.08, pt);
    near(pt[2], 0.003, 1e-9, "shadow: the upper plate's top");
    near(pt[1], -0.02 + 0.0205 * (1 - 0.003 / 0.08), 1e-9, "shadow: at its edge");
    /* from the lower plate's side the edge face is lit: y = 0 at z = 0.08 − 0.079·0.02/0.0205 */
    ray(wp, 0.1, 0.02, 0.08, 0, -0.0205, -0.079, pt);
    near(pt[1], 0, 1e-9, "edge face");
    near(pt[2], 0.08 - 0.079 * 0.02 / 0.0205, 1e-9, "edge face z");
    wt_wp_destroy(wp);
}

static void test_arc_helix_saddle(void **state)
{
    (void)state;
    /* arc: ccw in z = 0, R 0.05: us points at the centre, the wall outside is the cylinder ρ = R */
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_ARC);
    d.u.arc.three_points = 0;
    d.u.arc.radius_m = 0.05;
    d.u.arc.sweep_rad = M_PI;
    memset(d.u.arc.centre_m, 0, sizeof d.u.arc.centre_m);
    wt_joint_def j = joint(WT_SEAM_ARC, WT_JOINT_FILLET, 0, -1, 0);
    wt_wp *wp = make(&d, &j, NULL);
    double s = NAN, dist;
    for (int k = 1; k < 8; ++k) {
        const double ph = M_PI * k / 8, rho = 0.047;
        const double x[3] = { rho * cos(ph), rho * sin(ph), 0.01 };
        assert_int_equal(wt_wp_distance(wp, x, &s, &dist, NULL), 0);
        near(dist, 0.003, 1e-9, "distance to the arc's wall (cylinder)");
        double pt[3];
        near(ray(wp, 0.04 * cos(ph), 0.04 * sin(ph), 0.004, cos(ph), sin(ph), 0, pt), 0.01, 1e-9, "onto the arc's wall");
    }
    wt_wp_destroy(wp);
    /* helix R 0.05, pitch 0.01: the swept base is the pipe within a µm across ±8 mm */
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    j = joint(WT_SEAM_HELIX, WT_JOINT_FILLET, 0, -1, 0);
    wp = make(&d, &j, NULL);
    double worst = 0;
    for (int k = 1; k < 10; ++k) {
        wt_wp_seam_pt p;
        wt_wp_seam_at(wp, wt_wp_length(wp) * k / 10, &p);
        for (double y = 0.0005; y < 0.008; y += 0.0015) {
            const double o[3] = { p.p_m[0] + 0.04 * p.ns[0] + y * p.us[0], p.p_m[1] + 0.04 * p.ns[1] + y * p.us[1],
                                  p.p_m[2] + 0.04 * p.ns[2] + y * p.us[2] };
            const double dd[3] = { -p.ns[0], -p.ns[1], -p.ns[2] };
            double sh = p.s_m;
            wt_wp_hit h;
            assert_int_equal(wt_wp_raycast(wp, o, dd, 0.2, &sh, &h), 1);
            const double rho = sqrt(h.point_m[0] * h.point_m[0] + h.point_m[2] * h.point_m[2]);
            worst = fmax(worst, fabs(rho - 0.05));
        }
    }
    print_message("helix: the swept base is the pipe to %.2g m over 8 mm\n", worst);
    assert_true(worst < 2e-6);
    wt_wp_destroy(wp);
    /* saddle R 0.1, r 0.05, 90°, offset 1 mm: points on both moved pipes; rays onto each */
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    j = joint(WT_SEAM_SADDLE, WT_JOINT_FILLET, 0, -1, 0);
    assert_int_equal(j.kind, WT_JOINT_SURFACES);
    wt_wp_def w;
    wt_wp_def_default(&w);
    w.offset_m[0] = 0.001;
    w.bow_m = 0.001;
    wp = make(&d, &j, &w);
    assert_int_equal(wt_wp_solids(wp), 2);
    double pt[3];
    near(ray(wp, 0.08 + 0.001, 0.0, 0.3, 0, 0, -1, pt), 0.2, 1e-9, "down onto the main pipe");
    near(ray(wp, 0.2 + 0.001, 0.0, 0.15, -1, 0, 0, pt), 0.15, 1e-9, "onto the branch");
    /* with the bow the seam point at L/2 is 1 mm off the nominal pipes along ns, on the moved ones */
    const double L = wt_wp_length(wp);
    wt_wp_seam_pt p;
    wt_wp_seam_at(wp, L / 2, &p);
    s = L / 2;
    assert_int_equal(wt_wp_distance(wp, p.p_m, &s, &dist, NULL), 0);
    near(dist, 0, 1e-9, "the actual seam is on the actual surfaces");
    const double main_r = sqrt(p.p_m[1] * p.p_m[1] + p.p_m[2] * p.p_m[2]);
    near(main_r, 0.1 + 0.001, 1e-6, "bowed 1 mm out of the main pipe at L/2");
    wt_wp_destroy(wp);
    /* closed seam with a wave: the wavelength fits a whole number of times */
    wt_wp_def_default(&w);
    w.wave_m = 0.0005;
    w.wave_len_m = 0.07;
    wp = make(&d, &j, &w);
    wt_wp_seam_pt a, b;
    wt_wp_seam_at(wp, 1e-9, &a);
    wt_wp_seam_at(wp, wt_wp_length(wp) - 1e-9, &b);
    for (int i = 0; i < 3; ++i) near(a.p_m[i], b.p_m[i], 1e-8, "closed wave closes");
    wt_wp_destroy(wp);
}

static void test_rejections(void **state)
{
    (void)state;
    wt_seam_def_f64 d = line_def(0.1);
    const wt_joint_def jf = joint(WT_SEAM_LINE, WT_JOINT_FILLET, 0, -1, 0);
    wt_wp_def w;
    wt_wp *wp = NULL;
    char err[300];
    wt_wp_def_default(&w);
    w.bow_m = 0.02; /* > L/8 */
    assert_int_equal(wt_wp_create(&d, &jf, &w, &wp, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "bow"));
    wt_wp_def_default(&w);
    w.gap_m = 0.001;
    assert_int_equal(wt_wp_create(&d, &jf, &w, &wp, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "butt or vgroove"));
    const wt_joint_def jv = joint(WT_SEAM_LINE, WT_JOINT_VGROOVE, 0, 0.001, 0);
    w.gap_m = -0.002; /* closes beyond 0 */
    assert_int_equal(wt_wp_create(&d, &jv, &w, &wp, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "root gap at the end"));
    wt_seam_def_default_f64(&d, WT_SEAM_SADDLE);
    assert_int_equal(wt_wp_create(&d, &jf, NULL, &wp, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "cannot have a fillet"));
    assert_null(wp);
    /* the joint resolver */
    wt_joint_given g;
    memset(&g, 0, sizeof g);
    wt_joint_def j;
    const char *key;
    char why[200];
    g.kind_set = 1;
    assert_int_equal(wt_joint_resolve(WT_SEAM_SADDLE, &g, &j, &key, why, sizeof why), -1);
    assert_string_equal(key, "joint");
    g.kind = WT_JOINT_FILLET;
    g.gap_set = 1;
    assert_int_equal(wt_joint_resolve(WT_SEAM_LINE, &g, &j, &key, why, sizeof why), -1);
    assert_string_equal(key, "gap");
    g.gap_set = 0;
    g.angle_set = 1;
    g.angle_rad = 170 * DEG;
    assert_int_equal(wt_joint_resolve(WT_SEAM_LINE, &g, &j, &key, why, sizeof why), -1);
    assert_string_equal(key, "joint_angle");
    /* queries */
    d = line_def(0.1);
    wp = make(&d, &jf, NULL);
    const double x[3] = { NAN, 0, 0 }, o[3] = { 0, 0, 0.1 }, dz[3] = { 0, 0, 0 };
    double v;
    wt_wp_hit h;
    assert_int_equal(wt_wp_distance(wp, x, NULL, &v, NULL), -EDOM);
    assert_int_equal(wt_wp_raycast(wp, o, dz, 1, NULL, &h), -EINVAL);
    assert_int_equal(wt_wp_distance(NULL, o, NULL, &v, NULL), -EINVAL);
    wt_wp_destroy(wp);
}

static void test_ray_cost(void **state)
{
    (void)state;
    /* a 640-ray fan 80 mm above a 45°-tilted view of a fillet, as the laser casts it */
    const wt_seam_def_f64 d = line_def(0.3);
    const wt_joint_def j = joint(WT_SEAM_LINE, WT_JOINT_FILLET, 0, -1, 0);
    wt_wp_def w;
    wt_wp_def_default(&w);
    w.bow_m = 0.002;
    w.offset_m[1] = 0.002;
    wt_wp *wp = make(&d, &j, &w);
    const double o[3] = { 0.15, 0.08 * sin(45 * DEG), 0.08 * cos(45 * DEG) };
    long evals = 0, hits = 0;
    double s = NAN;
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (int rep = 0; rep < 20; ++rep)
        for (int i = 0; i < 640; ++i) {
            const double al = atan((i - 319.5) / 319.5 * 0.01 / 0.08);
            /* sensor z = toward the root (−45° tilt), x across (in the y-z plane) */
            const double zc[3] = { 0, -sin(45 * DEG), -cos(45 * DEG) }, xc[3] = { 0, cos(45 * DEG), -sin(45 * DEG) };
            double dir[3];
            for (int k = 0; k < 3; ++k) dir[k] = cos(al) * zc[k] + sin(al) * xc[k];
            wt_wp_hit h;
            const int rc = wt_wp_raycast(wp, o, dir, 0.2, &s, &h);
            assert_true(rc >= 0);
            hits += rc;
            evals += h.evals;
        }
    clock_gettime(CLOCK_MONOTONIC, &b);
    const double us = ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / 1e3 / (20 * 640);
    print_message("workpiece: %.2f distance evaluations and %.2f us per ray (fillet, bowed, 640-ray fan)\n",
                  (double)evals / (20 * 640), us);
    assert_int_equal(hits, 20 * 640);
    assert_true((double)evals / (20 * 640) < 25);
    wt_wp_destroy(wp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fillet_nominal),   cmocka_unit_test(test_fitup),
        cmocka_unit_test(test_bows),             cmocka_unit_test(test_wave_nearest_plane),
        cmocka_unit_test(test_vgroove_butt_lap), cmocka_unit_test(test_arc_helix_saddle),
        cmocka_unit_test(test_rejections),       cmocka_unit_test(test_ray_cost),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
