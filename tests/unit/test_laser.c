/* The simulated laser line scanner (sim/wt_laser.h) and its spec
 * (host/sensorspec.h, the robot file's sensor_mount): the profile lies on
 * the actual surfaces and the truth root on the actual seam (zero noise),
 * the noise, dropout and outlier statistics, the incidence cut-off, the lap's
 * shadow, the timing (rate, latency, silence, the simulator's period hook),
 * and — end to end — the firmware extractor (firmware/wt_feat.h) on
 * simulated profiles of displaced and distorted parts: the root within
 * 0.05 mm of the truth at 30 µm noise with 5 % outliers. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "sensorspec.h"
#include "sim.h"
#include "wt_feat.h"
#include "wt_laser.h"
#include "wt_linalg.h"
#include "wt_test.h"
#include "wpspec.h"
#include "wt_workpiece.h"

#define DEG (M_PI / 180.0)

static char err[400];
static wt_laser_profile prof;
static wt_feat_work fwork;

static wt_seam_def_f64 line_def(double L)
{
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_LINE);
    memset(d.u.line.A_m, 0, sizeof d.u.line.A_m);
    d.u.line.B_m[0] = L;
    d.u.line.B_m[1] = d.u.line.B_m[2] = 0;
    memset(d.u.line.normal, 0, sizeof d.u.line.normal);
    d.u.line.normal[2] = 1;
    return d;
}

static wt_joint_def joint_of(wt_seam_kind seam, wt_joint_kind k)
{
    wt_joint_given g;
    memset(&g, 0, sizeof g);
    g.kind_set = seam == WT_SEAM_LINE || seam == WT_SEAM_ARC || seam == WT_SEAM_HELIX;
    g.kind = k;
    wt_joint_def j;
    const char *key;
    char why[200];
    if (wt_joint_resolve(seam, &g, &j, &key, why, sizeof why)) fail_msg("joint: %s", why);
    return j;
}

static wt_wp *make_wp(const wt_seam_def_f64 *d, wt_joint_kind k, const wt_wp_def *w)
{
    const wt_joint_def j = joint_of(d->kind, k);
    wt_wp *wp;
    if (wt_wp_create(d, &j, w, &wp, err, sizeof err)) fail_msg("workpiece: %s", err);
    return wp;
}

static wt_laser *make_laser(const wt_wp *wp, const char *spec)
{
    wt_laser_cfg c;
    if (wt_sensorspec_parse(spec, &c, err, sizeof err)) fail_msg("'%s': %s", spec, err);
    if (wt_sensorspec_mount(&c, NULL, err, sizeof err)) fail_msg("mount: %s", err);
    wt_laser *L;
    if (wt_laser_create(&c, wp, &L, err, sizeof err)) fail_msg("laser: %s", err);
    return L;
}

/* A TCP on the seam point p (nominal part) with the torch axis along
 * −(the joint's bisector rotated by `tilt` about t): tool x = t, z into the work. */
static void tcp_on(const wt_wp *nominal, double s, double tilt, double T[16])
{
    wt_wp_seam_pt p;
    wt_wp_seam_at(nominal, s, &p);
    double b[3], z[3], y[3];
    /* rotate the bisector about t by tilt */
    double tb[3];
    wt_cross3_f64(p.t, p.bisector, tb);
    for (int i = 0; i < 3; ++i) b[i] = cos(tilt) * p.bisector[i] + sin(tilt) * tb[i];
    for (int i = 0; i < 3; ++i) z[i] = -b[i];
    wt_cross3_f64(z, p.t, y);
    for (int r = 0; r < 3; ++r) {
        T[4 * r + 0] = p.t[r];
        T[4 * r + 1] = y[r];
        T[4 * r + 2] = z[r];
        T[4 * r + 3] = p.p_m[r];
    }
    T[12] = T[13] = T[14] = 0;
    T[15] = 1;
}

static void sensor_pose(const wt_laser *L, const double Ttcp[16], double Ts[16])
{
    wt_tf_mul_f64(Ttcp, wt_laser_config(L)->mount, Ts);
}

static void to_world(const double T[16], double x, double z, double p[3])
{
    for (int r = 0; r < 3; ++r) p[r] = T[4 * r] * x + T[4 * r + 2] * z + T[4 * r + 3];
}

static void test_spec_and_mount(void **state)
{
    (void)state;
    wt_laser_cfg c;
    assert_int_equal(wt_sensorspec_parse("laser", &c, err, sizeof err), 0);
    assert_true(c.lookahead_m == 0.03 && c.rate_hz == 200 && c.latency_s == 0.01 && c.noise_m == 3e-5);
    assert_true(c.outliers == 0 && c.fov_m == 0.02 && c.points == 640 && !c.lookahead_given);
    assert_int_equal(wt_sensorspec_parse("laser lookahead=0.025 rate=100 latency=0.03 noise=1e-5 outliers=0.05 fov=0.03 "
                                         "points=320 standoff=0.1 range=0.05 dropout=0 incidence=75 seed=7",
                                         &c, err, sizeof err),
                     0);
    assert_true(c.lookahead_m == 0.025 && c.rate_hz == 100 && c.latency_s == 0.03 && c.noise_m == 1e-5);
    assert_true(c.outliers == 0.05 && c.fov_m == 0.03 && c.points == 320 && c.standoff_m == 0.1 && c.seed == 7);
    assert_true(fabs(c.max_incidence_rad - 75 * DEG) < 1e-15 && c.lookahead_given);
    const struct { const char *spec, *want; } bad[] = {
        { "", "empty" },
        { "camera", "unknown sensor kind 'camera'" },
        { "laser rat=200", "unknown key 'rat'" },
        { "laser rate=5", "rate=5: must be in [10, 1000] Hz" },
        { "laser rate=200 rate=100", "rate= given twice" },
        { "laser points=100.5", "points=100.5: must be an integer" },
        { "laser points=4", "points=4: must be in [16, 2048]" },
        { "laser noise=abc", "noise=abc: not a finite number" },
        { "laser latency=-0.01", "latency=-0.01: must be in [0, 0.2] s" },
        { "laser incidence=0", "incidence=0: must be in (0, 90]" },
        { "laser range=0.2", "must be below twice the standoff" },
        { "laser outliers", "expected key=value" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        err[0] = 0;
        assert_int_equal(wt_sensorspec_parse(bad[i].spec, &c, err, sizeof err), -1);
        if (!strstr(err, bad[i].want)) fail_msg("'%s': '%s' lacks '%s'", bad[i].spec, err, bad[i].want);
    }
    /* the default mount: the axis meets the TCP's plane `lookahead` ahead */
    wt_sensorspec_parse("laser lookahead=0.035 standoff=0.09", &c, err, sizeof err);
    assert_int_equal(wt_sensorspec_mount(&c, NULL, err, sizeof err), 0);
    assert_true(fabs(wt_laser_mount_lookahead(c.mount) - 0.035) < 1e-15);
    /* a robot file's calibrated mount wins; a disagreeing lookahead= is refused */
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    const char *text = wt_robot_preset_text("ur5");
    char buf[8192];
    snprintf(buf, sizeof buf, "%s\nsensor_mount 0.04 0 -0.1 0 0 1.5707963267948966\n", text);
    assert_int_equal(wt_robotfile_parse(buf, "ur5+sensor", &d, err, sizeof err), 0);
    assert_true(d.has_sensor_mount);
    assert_true(fabs(wt_laser_mount_lookahead(d.sensor_mount) - 0.04) < 1e-12);
    wt_sensorspec_parse("laser", &c, err, sizeof err);
    assert_int_equal(wt_sensorspec_mount(&c, &d, err, sizeof err), 0);
    assert_true(fabs(c.lookahead_m - 0.04) < 1e-12 && c.mount[11] == d.sensor_mount[11]);
    wt_sensorspec_parse("laser lookahead=0.03", &c, err, sizeof err);
    assert_int_equal(wt_sensorspec_mount(&c, &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "disagrees with the robot file's calibrated sensor_mount"));
    snprintf(buf, sizeof buf, "%s\nsensor_mount 0.04 0 -0.1\n", text);
    assert_int_equal(wt_robotfile_parse(buf, "bad", &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "'sensor_mount' expects 6 values"));
}

/* Zero noise: every point on the actual surfaces, the truth root on the actual seam. */
static void test_profile_geometry(void **state)
{
    (void)state;
    const wt_seam_def_f64 d = line_def(0.3);
    wt_wp_def w;
    wt_wp_def_default(&w);
    w.offset_m[1] = 0.002;
    w.rot_rad[2] = 1 * DEG;
    w.bow_m = 0.002;
    wt_wp *act = make_wp(&d, WT_JOINT_FILLET, &w), *nom = make_wp(&d, WT_JOINT_FILLET, NULL);
    wt_laser *L = make_laser(act, "laser noise=0 dropout=0 outliers=0");
    for (int k = 1; k <= 5; ++k) {
        double Tt[16], Ts[16];
        tcp_on(nom, 0.04 * k, 0, Tt);
        sensor_pose(L, Tt, Ts);
        assert_int_equal(wt_laser_scan(L, Ts, NAN, &prof), 0);
        assert_true(prof.n > 600 && prof.n + prof.dropped == 640);
        double worst = 0, s = NAN;
        for (int i = 0; i < prof.n; ++i) {
            double p[3], dist;
            to_world(Ts, prof.x_m[i], prof.z_m[i], p);
            assert_int_equal(wt_wp_distance(act, p, &s, &dist, NULL), 0);
            worst = fmax(worst, fabs(dist));
        }
        assert_true(worst < 2e-8); /* float storage of the points */
        assert_true(prof.truth_valid);
        double rw[3], e[3];
        to_world(Ts, prof.truth_root_m[0], prof.truth_root_m[2], rw);
        wt_wp_seam_pt q;
        assert_int_equal(wt_wp_seam_nearest(act, rw, prof.truth_s_m, &q, e), 0);
        assert_true(fabs(e[1]) + fabs(e[2]) < 1e-10 && fabs(prof.truth_root_m[1]) < 1e-10);
        /* the laser line meets the part `lookahead` ahead of the TCP */
        assert_true(fabs(prof.truth_s_m - (0.04 * k + 0.03)) < 2e-4);
    }
    wt_laser_destroy(L);
    wt_wp_destroy(act);
    wt_wp_destroy(nom);
}

static void test_noise_dropout_outliers_incidence(void **state)
{
    (void)state;
    const wt_seam_def_f64 d = line_def(0.3);
    wt_wp *wp = make_wp(&d, WT_JOINT_FILLET, NULL);
    /* the base plate head on, the wall out of view: range noise is depth noise */
    const double T[16] = { 0, 1, 0, 0.15, 1, 0, 0, 0.03, 0, 0, -1, 0.08, 0, 0, 0, 1 };
    wt_laser *L = make_laser(wp, "laser noise=3e-5 dropout=0.1 outliers=0");
    double s2 = 0;
    long n = 0, dropped = 0;
    for (int rep = 0; rep < 20; ++rep) {
        assert_int_equal(wt_laser_scan(L, T, NAN, &prof), 0);
        for (int i = 0; i < prof.n; ++i) {
            const double exact = 0.08; /* z of the plate along each ray scaled: depth = 0.08 */
            const double r = (double)prof.z_m[i] - exact;
            s2 += r * r;
        }
        n += prof.n;
        dropped += prof.dropped;
    }
    const double sd = sqrt(s2 / (double)n), frac = (double)dropped / (double)(n + dropped);
    print_message("laser: depth noise %.2f um (set 30 um along the ray), dropout %.3f (set 0.1)\n", sd * 1e6, frac);
    assert_true(fabs(sd - 3e-5) < 3e-6);
    assert_true(fabs(frac - 0.1) < 0.01);
    wt_laser_destroy(L);
    L = make_laser(wp, "laser noise=0 dropout=0 outliers=0.05");
    long out = 0;
    n = 0;
    for (int rep = 0; rep < 20; ++rep) {
        wt_laser_scan(L, T, NAN, &prof);
        for (int i = 0; i < prof.n; ++i) out += fabs((double)prof.z_m[i] - 0.08) > 1e-6;
        n += prof.n;
    }
    print_message("laser: outlier fraction %.3f (set 0.05)\n", (double)out / (double)n);
    assert_true(fabs((double)out / (double)n - 0.05) < 0.01);
    wt_laser_destroy(L);
    /* a plate seen 85° off its normal: beyond the 80° cut-off, no points */
    L = make_laser(wp, "laser noise=0 dropout=0");
    const double c = cos(85 * DEG), sn = sin(85 * DEG);
    /* x_s = world x, z_s = (0, sin 85°, −cos 85°), y_s = z_s × x_s; the axis meets the plate at y = 0.1 */
    const double G[16] = { 1, 0, 0, 0.15, 0, -c, sn, 0.1 - 0.08 * sn, 0, -sn, -c, 0.08 * c, 0, 0, 0, 1 };
    assert_int_equal(wt_laser_scan(L, G, 0.15, &prof), 0);
    assert_int_equal(prof.n, 0);
    wt_laser_destroy(L);
    L = make_laser(wp, "laser noise=0 dropout=0 incidence=89");
    assert_int_equal(wt_laser_scan(L, G, 0.15, &prof), 0);
    assert_true(prof.n > 0);
    wt_laser_destroy(L);
    wt_wp_destroy(wp);
}

static void test_lap_shadow(void **state)
{
    (void)state;
    /* lap, upper plate 3 mm on −us (= −y); the sensor over the upper plate leaning toward +y: the
     * lower plate next to the edge lies in the upper plate's shadow */
    const wt_seam_def_f64 d = line_def(0.3);
    wt_wp *wp = make_wp(&d, WT_JOINT_LAP, NULL);
    wt_laser *L = make_laser(wp, "laser noise=0 dropout=0 fov=0.03");
    const double a = 30 * DEG, ca = cos(a), sa = sin(a);
    /* z_s = (0, sin a, −cos a), x_s = (0, cos a, sin a), y_s = (1, 0, 0); the axis aims at (y 0, z 3 mm) */
    const double Tf[16] = { 0, 1, 0, 0.15, ca, 0, sa, -0.08 * sa, sa, 0, -ca, 0.003 + 0.08 * ca, 0, 0, 0, 1 };
    assert_int_equal(wt_laser_scan(L, Tf, 0.15, &prof), 0);
    /* the shadow on the lower plate: from the edge (y = 0) to where the ray past the upper plate's
     * corner (0, 3 mm) lands */
    const double oy = Tf[7], oz = Tf[11], y_end = -oy * 0.003 / (oz - 0.003);
    int in_shadow = 0, on_lower = 0;
    for (int i = 0; i < prof.n; ++i) {
        double p[3];
        to_world(Tf, prof.x_m[i], prof.z_m[i], p);
        if (fabs(p[2]) < 1e-7 && p[1] > 0) {
            ++on_lower;
            if (p[1] < y_end - 1e-6) ++in_shadow;
        }
    }
    print_message("laser: lap shadow %.2f mm wide, %d points on the lower plate, %d in the shadow\n", y_end * 1e3,
                  on_lower, in_shadow);
    assert_true(y_end > 0.001 && on_lower > 50);
    assert_int_equal(in_shadow, 0);
    wt_laser_destroy(L);
    wt_wp_destroy(wp);
}

static void test_timing(void **state)
{
    (void)state;
    const wt_seam_def_f64 d = line_def(0.3);
    wt_wp *wp = make_wp(&d, WT_JOINT_FILLET, NULL), *nom = make_wp(&d, WT_JOINT_FILLET, NULL);
    wt_laser *L = make_laser(wp, "laser rate=200 latency=0.0125");
    int got = 0;
    double last_acq = -1;
    for (int k = 0; k <= 1000; ++k) { /* 1 kHz for 1 s, the TCP moving at 10 mm/s */
        const double t = k * 1e-3;
        double T[16];
        tcp_on(nom, 0.05 + 0.01 * t, 0, T);
        assert_int_equal(wt_laser_update(L, t, T), 0);
        while (wt_laser_take(L, t, &prof) == 1) {
            ++got;
            assert_true(prof.t_deliver_s <= t + 1e-12 && fabs(prof.t_deliver_s - prof.t_acq_s - 0.0125) < 1e-12);
            assert_true(t - prof.t_deliver_s < 1e-3); /* taken within a period of becoming available */
            if (last_acq >= 0) assert_true(fabs(prof.t_acq_s - last_acq - 0.005) < 1e-9);
            last_acq = prof.t_acq_s;
            assert_int_equal((int)prof.seq, got);
        }
    }
    wt_laser_stats st;
    wt_laser_get_stats(L, &st);
    assert_int_equal((int)st.acquired, 201);
    assert_int_equal(got, 198); /* the last two are still in flight at t = 1 s, plus the one at 1 s */
    wt_laser_set_silent(L, 1);
    double T[16];
    tcp_on(nom, 0.1, 0, T);
    for (int k = 1001; k < 1100; ++k) wt_laser_update(L, k * 1e-3, T);
    wt_laser_get_stats(L, &st);
    assert_int_equal((int)st.acquired, 201);
    assert_true(st.silent);
    wt_laser_destroy(L);
    /* through the simulator's period hook: 0.5 s of rtt at 1 kHz, 100 Hz profiles */
    wt_robot_desc rd;
    wt_test_preset("rtt", &rd);
    wt_sim *sim;
    assert_int_equal(wt_sim_create(&rd, NULL, &sim, err, sizeof err), 0);
    L = make_laser(wp, "laser rate=100 latency=0");
    assert_int_equal(wt_laser_attach(L, sim), 0);
    got = 0;
    for (int k = 0; k < 500; ++k) {
        assert_int_equal(wt_sim_step_period(sim), 0);
        wt_sim_truth tr;
        wt_sim_truth_get(sim, &tr);
        while (wt_laser_take(L, tr.t_s, &prof) == 1) {
            if (got == 0) assert_true(fabs(prof.t_acq_s - 1e-3) < 1e-12); /* the first period's end */
            else assert_true(fabs(prof.t_acq_s - (1e-3 + 0.01 * got)) < 1e-9);
            ++got;
        }
    }
    wt_laser_get_stats(L, &st);
    assert_int_equal((int)st.acquired, 50);
    assert_int_equal(got, 50);
    assert_int_equal(wt_laser_detach(L, sim), 0);
    assert_int_equal(wt_laser_detach(L, sim), -ENOENT);
    wt_sim_destroy(sim);
    wt_laser_destroy(L);
    wt_wp_destroy(wp);
    wt_wp_destroy(nom);
}

/* End to end: simulated scans of actual parts, the firmware extractor, the truth. */
static void campaign(const char *name, const wt_seam_def_f64 *d, wt_joint_kind jk, wt_feat_joint fj,
                     const wt_wp_def *w, double tilt, const char *spec, int min_found, double max_m, double rms_m)
{
    wt_wp *act = make_wp(d, jk, w), *nom = make_wp(d, jk, NULL);
    wt_laser *L = make_laser(act, spec);
    wt_feat_cfg fc;
    wt_feat_cfg_default(&fc, fj);
    const double Ln = wt_wp_length(nom);
    double worst = 0, s2 = 0;
    int found = 0, n = 0;
    for (int k = 0; k < 60; ++k) {
        const double s = 0.05 * Ln + 0.8 * Ln * k / 60.0;
        double Tt[16], Ts[16];
        tcp_on(nom, s, tilt, Tt);
        sensor_pose(L, Tt, Ts);
        assert_int_equal(wt_laser_scan(L, Ts, s, &prof), 0);
        if (!prof.truth_valid) fail_msg("%s: no truth at s=%g", name, s);
        wt_feat_result r;
        assert_int_equal(wt_feat_extract(&fc, prof.x_m, prof.z_m, (uint32_t)prof.n, &fwork, &r), WT_OK);
        ++n;
        if (!r.found) continue;
        ++found;
        const double e = hypot(r.root_m[0] - prof.truth_root_m[0], r.root_m[1] - prof.truth_root_m[2]);
        worst = fmax(worst, e);
        s2 += e * e;
    }
    print_message("laser+feat %-38s found %2d/%2d  root err max %5.1f um rms %5.1f um\n", name, found, n, worst * 1e6,
                  found ? sqrt(s2 / found) * 1e6 : 0.0);
    assert_true(found >= min_found);
    assert_true(worst <= max_m && sqrt(s2 / found) <= rms_m);
    wt_laser_destroy(L);
    wt_wp_destroy(act);
    wt_wp_destroy(nom);
}

static void test_end_to_end(void **state)
{
    (void)state;
    const char *spec = "laser noise=3e-5 outliers=0.05";
    wt_wp_def w;
    wt_wp_def_default(&w);
    w.offset_m[1] = 0.002;
    w.rot_rad[2] = 1 * DEG;
    w.bow_m = 0.002;
    const wt_seam_def_f64 d = line_def(0.3);
    /* plates: every profile, the 0.05 mm */
    campaign("line fillet 90, 2 mm/1 deg off, 2 mm bow", &d, WT_JOINT_FILLET, WT_FEAT_CORNER, &w, 0, spec, 60, 5e-5, 2e-5);
    campaign("line fillet, sensor 10 deg off the bisector", &d, WT_JOINT_FILLET, WT_FEAT_CORNER, &w, 10 * DEG, spec, 60,
             5e-5, 2e-5);
    campaign("line lap 3 mm", &d, WT_JOINT_LAP, WT_FEAT_LAP, &w, 0, spec, 60, 5e-5, 2e-5);
    campaign("line vgroove 60", &d, WT_JOINT_VGROOVE, WT_FEAT_VGROOVE, &w, 0, spec, 60, 5e-5, 2e-5);
    campaign("line butt 1 mm gap", &d, WT_JOINT_BUTT, WT_FEAT_BUTT, &w, 0, spec, 60, 5e-5, 2e-5);
    wt_seam_def_f64 h;
    wt_seam_def_default_f64(&h, WT_SEAM_HELIX);
    wt_wp_def ws;
    wt_wp_def_default(&ws);
    ws.offset_m[0] = 0.001;
    ws.bow_m = 0.001;
    ws.wave_m = 0.0005;
    ws.wave_len_m = 0.1;
    campaign("helix fillet, distorted", &h, WT_JOINT_FILLET, WT_FEAT_CORNER, &ws, 0, spec, 60, 5e-5, 2e-5);
    /* the saddle: both faces are pipes (curved in the laser plane) meeting at up to 145°; the seam
     * curves away from a straight look-ahead by its sagitta (≈ 9 mm at 30 mm on the branch's radius,
     * the field's edge), so this sensor looks 20 mm ahead */
    wt_seam_def_f64 sd;
    wt_seam_def_default_f64(&sd, WT_SEAM_SADDLE);
    sd.u.saddle.angle_rad = 45 * DEG;
    campaign("saddle 45, displaced and distorted", &sd, WT_JOINT_SURFACES, WT_FEAT_CORNER, &ws, 0,
             "laser noise=3e-5 outliers=0.05 lookahead=0.02", 60, 5e-5, 2e-5);
}

static void test_cost(void **state)
{
    (void)state;
    const wt_seam_def_f64 d = line_def(0.3);
    wt_wp_def w;
    wt_wp_def_default(&w);
    w.bow_m = 0.002;
    wt_wp *act = make_wp(&d, WT_JOINT_FILLET, &w), *nom = make_wp(&d, WT_JOINT_FILLET, NULL);
    wt_laser *L = make_laser(act, "laser");
    double Tt[16], Ts[16];
    tcp_on(nom, 0.1, 0, Tt);
    sensor_pose(L, Tt, Ts);
    double best = 1e9;
    for (int rep = 0; rep < 5; ++rep) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        for (int k = 0; k < 10; ++k) wt_laser_scan(L, Ts, 0.13, &prof);
        clock_gettime(CLOCK_MONOTONIC, &b);
        best = fmin(best, ((double)(b.tv_sec - a.tv_sec) * 1e3 + (double)(b.tv_nsec - a.tv_nsec) / 1e6) / 10);
    }
    wt_laser_stats st;
    wt_laser_get_stats(L, &st);
    print_message("laser: %.2f ms per 640-point profile (host, best of 5 × 10), %.2f distance evaluations per column\n",
                  best, (double)st.ray_evals / (double)(st.points + st.dropped));
    assert_true(best < 100); /* a wide guard */
    wt_laser_destroy(L);
    wt_wp_destroy(act);
    wt_wp_destroy(nom);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spec_and_mount), cmocka_unit_test(test_profile_geometry),
        cmocka_unit_test(test_noise_dropout_outliers_incidence), cmocka_unit_test(test_lap_shadow),
        cmocka_unit_test(test_timing), cmocka_unit_test(test_end_to_end), cmocka_unit_test(test_cost),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
