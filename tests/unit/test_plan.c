/* The job planner (host/plan.h): refusals naming the point, the dimension or
 * the joint and the highest feasible speed; the manipulability; windows for
 * --speed-limit auto. Numbers checked against independent computations. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "job.h"
#include "plan.h"
#include "wt_dynref.h"
#include "wt_ik.h"
#include "wt_reason.h"
#include "wt_test.h"
#include "wt_travel.h"

static wt_host_job g_hj;

static int plan(const char *robot, const char *seam, const char *torch, double v, const wt_plan_opts *o, wt_plan_result *res)
{
    wt_robot_desc d;
    wt_test_preset(robot, &d);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = seam;
    a.torch_spec = torch;
    a.speed_m_s = v;
    char err[600];
    if (wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err)) fail_msg("prepare: %s", err);
    wt_plan_opts def;
    wt_plan_opts_default(&def);
    const int rc = wt_plan_check(&g_hj, &d, o ? o : &def, res);
    print_message("%s %s at %g m/s: rc %d kind %s joint %d s %.4f vmax %.5g manip %.4g @ %.4f qd %.2f u %.2f: %s\n", robot, seam, v, rc,
                  res->kind ? res->kind : "-", res->joint, res->s_m, res->max_feasible_speed_m_s, res->min_manip,
                  res->min_manip_s_m, res->qd_peak_frac, res->u_peak_frac, res->reason);
    wt_host_job_free(&g_hj);
    return rc;
}

/* Reach in every task dimension: a planar robot refuses a 3-D seam at the
 * first point out of its plane by more than the tolerance, naming z; a seam
 * in its plane (within the tolerance) is accepted. */
static void test_dimension(void **state)
{
    (void)state;
    wt_plan_result res;
    assert_int_equal(plan("rr_planar", "helix R=0.05 b=0.01 turns=2", NULL, 0.01, NULL, &res), -1);
    assert_string_equal(res.kind, "dimension");
    assert_non_null(strstr(res.reason, "off in z"));
    /* independently: the helix's first sample whose z leaves the arm's plane
     * (rr_planar's TCP is at z = 0 for every q) by more than 0.5 mm */
    wt_robot_desc d;
    wt_test_preset("rr_planar", &d);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = "helix R=0.05 b=0.01 turns=2";
    a.speed_m_s = 0.01;
    char err[600];
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    double T[16];
    const double qh[2] = { d.robot.j[0].q_home, d.robot.j[1].q_home };
    wt_ref_fk(&d.robot, qh, T);
    double first = NAN;
    for (int k = 0; k < 200 && isnan(first); ++k) {
        wt_seam_point_f32 pt;
        assert_int_equal(wt_seam_eval_f32(&g_hj.seam, (float)(k * 0.005), &pt), WT_OK);
        if (fabs((double)pt.p_m[2] - T[11]) > 5e-4) first = k * 0.005;
    }
    wt_host_job_free(&g_hj);
    assert_float_equal(res.s_m, first, 1e-9);
    /* in the plane: a line, and a line rising 0.4 mm (inside 0.5 mm); 0.6 mm is not */
    assert_int_equal(plan("rr_planar", "line A=0,0,0 B=0.1,0.05,0", NULL, 0.01, NULL, &res), 0);
    assert_int_equal(plan("rr_planar", "line A=0,0,0 B=0.1,0.05,0.0004", NULL, 0.01, NULL, &res), 0);
    assert_int_equal(plan("rr_planar", "line A=0,0,0 B=0.1,0.05,0.0006", NULL, 0.01, NULL, &res), -1);
    assert_string_equal(res.kind, "dimension");
    assert_true(res.s_m > 0.08); /* only the far end leaves the tolerance */
    /* the gantry (its plane is the base's x-y, turned onto world x-z... whatever
     * the file says): the saddle is 3-D */
    assert_int_equal(plan("pp_gantry", "saddle R=0.1 r=0.05 angle=90", NULL, 0.01, NULL, &res), -1);
    assert_string_equal(res.kind, "dimension");
    assert_true(isnan(res.max_feasible_speed_m_s));
}

/* Orientation on a position-only robot: rtt carries the torch as mounted, so
 * torch angles other than the seam's own are refused when they turn the torch
 * axis by more than 5 degrees (a work angle of W turns it by exactly W);
 * the seam's own angles, written out, and a 3-degree tilt are accepted. */
static void test_orientation(void **state)
{
    (void)state;
    wt_plan_result res;
    const char *line = "line A=0,0,0 B=0.05,0,0";
    assert_int_equal(plan("rtt", line, NULL, 0.01, NULL, &res), 0);
    assert_int_equal(plan("rtt", line, "work=0 travel=0", 0.01, NULL, &res), 0);
    assert_int_equal(plan("rtt", line, "travel=3", 0.01, NULL, &res), 0);
    assert_int_equal(plan("rtt", line, "work=10", 0.01, NULL, &res), -1);
    assert_string_equal(res.kind, "orientation");
    assert_float_equal(res.s_m, 0.0, 1e-12);
    assert_non_null(strstr(res.reason, "10.0 deg"));
    assert_non_null(strstr(res.reason, "does not track orientation"));
    assert_int_equal(plan("rtt", line, "work=-6", 0.01, NULL, &res), -1);
    assert_non_null(strstr(res.reason, "6.0 deg"));
    /* a saddle's own 45-degree work angle is the mounting, not a request */
    assert_int_equal(plan("rtt", "saddle R=0.1 r=0.05 angle=90", "work=45", 0.01, NULL, &res), 0);
    /* a six-axis arm holds them */
    assert_int_equal(plan("ur5", line, "work=10", 0.01, NULL, &res), 0);
}

/* q' along a seam by finite differences of independent IK solutions (the
 * planner uses the Jacobian); the speed at which max_j |q'_j| v reaches 90 %
 * of vel_max_j. */
static double vel_speed_fd(const char *robot, const char *seam, const char *torch, int *joint)
{
    wt_robot_desc d;
    wt_test_preset(robot, &d);
    const wt_robot *r = &d.robot;
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = seam;
    a.torch_spec = torch;
    a.speed_m_s = 0.01;
    char err[600];
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    wt_ik_config warm, cold;
    wt_ik_tracking_config(&warm, 200);
    wt_ik_default_config(&cold);
    const double h = 0.002, L = g_hj.length_m; /* IK to 1e-5: q' to 0.5 % of its peak */
    float q[WT_MAX_JOINTS], qprev[WT_MAX_JOINTS];
    for (int j = 0; j < r->n; ++j) q[j] = r->j[j].q_home;
    double vmin = INFINITY;
    for (int k = 0; k * h <= L; ++k) {
        wt_seam_point_f32 pt;
        wt_torch_target_f32 tg;
        assert_int_equal(wt_seam_eval_f32(&g_hj.seam, (float)(k * h), &pt), WT_OK);
        assert_int_equal(wt_torch_target_at_f32(&pt, &g_hj.job.torch, 0.0f, 0.0f, NULL, &tg), WT_OK);
        wt_ik_result ir;
        assert_int_equal(wt_ik_solve_f32(r, k ? &warm : &cold, tg.T, q, &ir, NULL, 0), WT_OK);
        memcpy(qprev, q, sizeof q);
        memcpy(q, ir.q, sizeof q);
        if (k == 0) continue;
        for (int j = 0; j < r->n; ++j) {
            const double qs = fabs((double)q[j] - qprev[j]) / h;
            if (qs > 0 && 0.9 * r->j[j].qd_max / qs < vmin) {
                vmin = 0.9 * r->j[j].qd_max / qs;
                *joint = j;
            }
        }
    }
    wt_host_job_free(&g_hj);
    return vmin;
}

/* A speed beyond the joint limits: refused at the first point, naming the
 * joint and the highest feasible speed — which holds when planned again. */
static void test_speed_limit(void **state)
{
    (void)state;
    wt_plan_result res;
    const char *seam = "saddle R=0.1 r=0.05 angle=90";
    assert_int_equal(plan("ur5", seam, "work=45", 0.1, NULL, &res), -1);
    assert_string_equal(res.kind, "velocity");
    assert_non_null(strstr(res.reason, "wrist_3"));
    assert_non_null(strstr(res.reason, "highest feasible speed"));
    assert_int_equal(res.joint, 5);
    int jfd = -1;
    const double vfd = vel_speed_fd("ur5", seam, "work=45", &jfd);
    print_message("ur5 saddle: the planner's highest feasible speed %.5f m/s (joint %d), by finite differences of "
                  "independent IK solutions %.5f m/s (joint %d)\n", res.max_feasible_speed_m_s, res.joint, vfd, jfd);
    assert_int_equal(jfd, 5);
    assert_float_equal(res.max_feasible_speed_m_s, vfd, 0.02 * vfd);
    const double vmax = res.max_feasible_speed_m_s;
    assert_int_equal(plan("ur5", seam, "work=45", 0.99 * vmax, NULL, &res), 0);
    assert_true(res.qd_peak_frac <= 0.9 && res.qd_peak_frac > 0.85);
    assert_int_equal(plan("ur5", seam, "work=45", 1.02 * vmax, NULL, &res), -1);
    const double s_first = res.s_m;
    /* the same seam at 0.5 m/s: the same feasible speed; the first point is
     * where the start ramp (0.1 m/s², never reaching 0.5 m/s on 0.32 m) is
     * too fast, no later than at 0.1 m/s, never at rest at s = 0 */
    assert_int_equal(plan("ur5", seam, "work=45", 0.5, NULL, &res), -1);
    assert_float_equal(res.max_feasible_speed_m_s, vmax, 1e-3 * vmax);
    assert_true(res.s_m > 0.0 && res.s_m <= s_first + 1e-9);
    assert_true(wt_plan_ramp_speed(0.1, 1.0, res.s_m) > vmax);
    assert_non_null(strstr(res.reason, "a ramp"));
}

/* The ramp bound against the firmware's own S-curve (wt_scurve, double):
 * equal while the curve accelerates at its bounds, never below it. */
static void test_ramp_speed(void **state)
{
    (void)state;
    const double a = 0.1, j = 1.0;
    for (int c = 0; c < 3; ++c) {
        const double v = c == 0 ? 0.5 : c == 1 ? 0.05 : 0.01, L = c == 0 ? 2.0 : 0.3;
        const wt_travel_limits_f64 lim = { v, a, j };
        wt_scurve_f64 sc;
        assert_int_equal(wt_scurve_plan_f64(&sc, &lim, 0.0, L, 0.0), WT_OK);
        double worst_eq = 0.0;
        for (int i = 0; i <= 4000; ++i) {
            wt_travel_state_f64 st;
            assert_int_equal(wt_scurve_eval_f64(&sc, sc.dur_s * i / 4000.0, &st), WT_OK);
            const double b = fmin(wt_plan_ramp_speed(a, j, st.s_m), wt_plan_ramp_speed(a, j, L - st.s_m));
            assert_true(st.sd_m_s <= b * (1 + 1e-9) + 1e-12);
            /* accelerating at the bounds: up to the jerk-down before the cruise */
            if (c == 0 && st.t_s < sc.tj_s + sc.ta_s) worst_eq = fmax(worst_eq, fabs(st.sd_m_s - b));
        }
        if (c == 0) assert_true(worst_eq < 1e-9);
    }
    assert_float_equal(wt_plan_ramp_speed(a, j, 0.0), 0.0, 0.0);
}

/* The voltage budget: the same UR5 on a 12 V supply cannot go as fast (back-EMF
 * and the torque its dynamics needs); on 2 V it cannot even hold itself. */
static void test_voltage_limit(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = "saddle R=0.1 r=0.05 angle=90";
    a.torch_spec = "work=45";
    a.speed_m_s = 0.03;
    char err[600];
    wt_plan_opts o;
    wt_plan_opts_default(&o);
    wt_plan_result res;
    for (int j = 0; j < 6; ++j) d.robot.j[j].motor.supply_V = 12.0f;
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(wt_plan_check(&g_hj, &d, &o, &res), -1);
    wt_host_job_free(&g_hj);
    print_message("ur5 on 12 V at 30 mm/s: %s\n", res.reason);
    assert_string_equal(res.kind, "voltage");
    assert_true(res.max_feasible_speed_m_s > 0.0 && res.max_feasible_speed_m_s < 0.03);
    a.speed_m_s = 0.98 * res.max_feasible_speed_m_s;
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(wt_plan_check(&g_hj, &d, &o, &res), 0);
    double qs[WT_MAX_JOINTS], G[WT_MAX_JOINTS], u_hold = 0.0;
    for (int j = 0; j < 6; ++j) qs[j] = g_hj.job.q_start[j];
    wt_host_job_free(&g_hj);
    assert_true(res.u_peak_frac <= 0.8);
    /* a supply that cannot even hold the arm at the seam's start: its
     * gravity torque (independently: finite differences of the potential,
     * the torch included) needs R·|G_j|/(k·k_M) volts; at 0.8·supply 10 %
     * below the largest of them no speed is feasible */
    wt_ref_gravity_fd(&d.robot, WT_DYN_EE, qs, 1e-6, G);
    for (int j = 0; j < 6; ++j) {
        const wt_motor *m = &d.robot.j[j].motor;
        u_hold = fmax(u_hold, m->R_ohm * fabs(G[j]) / (fabs(m->gear) * m->kM_Nm_per_A));
    }
    for (int j = 0; j < 6; ++j) d.robot.j[j].motor.supply_V = (float)(0.9 * u_hold / 0.8);
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(wt_plan_check(&g_hj, &d, &o, &res), -1);
    wt_host_job_free(&g_hj);
    print_message("ur5 holding at the start needs %.3f V; on %.3f V: %s\n", u_hold, 0.9 * u_hold / 0.8, res.reason);
    assert_string_equal(res.kind, "voltage");
    assert_float_equal(res.max_feasible_speed_m_s, 0.0, 0);
}

/* Near the UR5's wrist singularity (an arc whose torch axis lines up with
 * wrist 1's): refused with the minimum manipulability; with singular_warn
 * planned and reported. */
static void test_singular(void **state)
{
    (void)state;
    wt_plan_result res;
    assert_int_equal(plan("ur5", "arc R=0.05 normal=0,1,0", "work=-60", 0.008, NULL, &res), -1);
    assert_string_equal(res.kind, "singular");
    assert_true(res.min_manip > 0.0 && res.min_manip < 0.02);
    assert_true(res.min_manip_s_m > 0.1 && res.min_manip_s_m < 0.16);
    wt_plan_opts o;
    wt_plan_opts_default(&o);
    o.singular_warn = 1;
    assert_int_equal(plan("ur5", "arc R=0.05 normal=0,1,0", "work=-60", 0.008, &o, &res), 0);
    assert_non_null(strstr(res.reason, "warning"));
    /* the same arc with the torch upright is far from it */
    assert_int_equal(plan("ur5", "arc R=0.05 normal=0,1,0", NULL, 0.008, NULL, &res), 0);
    assert_true(res.min_manip > 0.1);
}

/* --speed-limit auto: the infeasible stretches become windows with the speed
 * each allows; every window's speed is feasible there. */
static void test_auto_windows(void **state)
{
    (void)state;
    wt_plan_opts o;
    wt_plan_opts_default(&o);
    o.speed_auto = 1;
    wt_plan_result res;
    assert_int_equal(plan("ur5", "saddle R=0.1 r=0.05 angle=90", "work=45", 0.1, &o, &res), 0);
    assert_true(res.nwin >= 1 && res.nwin <= WT_PLAN_MAX_WIN);
    double vmin = INFINITY;
    for (int w = 0; w < res.nwin; ++w) {
        print_message("window %d: s %.4f..%.4f m at %.5f m/s\n", w, res.win[w].s0_m, res.win[w].s1_m, res.win[w].v_m_s);
        assert_true(res.win[w].s1_m > res.win[w].s0_m && res.win[w].v_m_s < 0.1);
        vmin = fmin(vmin, res.win[w].v_m_s);
    }
    assert_float_equal(res.v_min_m_s, vmin, 0);
    assert_float_equal(res.v_min_m_s, res.max_feasible_speed_m_s, 1e-9);
    assert_int_equal(res.joint, 5);
}

/* Weaving is part of the check: a sine weave of 2 mm at 8 Hz on the rtt helix
 * is fine, 20 mm at 20 Hz would need more than the drives can. */
static void test_weave(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = "helix R=0.05 b=0.01 turns=1";
    a.speed_m_s = 0.01;
    char err[600];
    wt_plan_opts o;
    wt_plan_opts_default(&o);
    wt_plan_result res;
    a.weave_spec = "sine amp=0.002 freq=8";
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(wt_plan_check(&g_hj, &d, &o, &res), 0);
    wt_host_job_free(&g_hj);
    const double u_small = res.u_peak_frac;
    a.weave_spec = "sine amp=0.02 freq=20"; /* inside the weave range table (wt_weave.h) */
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    const int rc = wt_plan_check(&g_hj, &d, &o, &res);
    wt_host_job_free(&g_hj);
    print_message("rtt helix, sine 2 mm 8 Hz: peak voltage %.0f %% of the supply; 20 mm 20 Hz: %s\n", 100 * u_small,
                  res.reason);
    assert_int_equal(rc, -1);
    /* 2π·20 Hz·20 mm = 2.5 m/s sideways: no travel speed helps, the weave is named */
    assert_string_equal(res.kind, "weave");
    assert_non_null(strstr(res.reason, "amplitude 0.02 m, 20 Hz"));
    assert_true(isnan(res.max_feasible_speed_m_s));
    assert_true(res.joint >= 0);
}

/* opts.target (another planner's pose, e.g. a spin about the torch axis):
 * the job's own pose through the hook plans exactly as without it; the torch
 * spun by 90 deg about its axis starts the ur5 with the tool's x axis turned
 * by 90 deg (FK of the start solution, independently); a pose that cannot
 * be evaluated is refused as "seam". */
static int own_target(void *user, const wt_host_job *hj, double s_m, const wt_seam_point_f32 *pt, wt_torch_target_f32 *out)
{
    (void)user;
    (void)s_m;
    return wt_torch_target_at_f32(pt, &hj->job.torch, 1.0f, 0.0f, NULL, out) == WT_OK ? 0 : -1;
}
static int spun_target(void *user, const wt_host_job *hj, double s_m, const wt_seam_point_f32 *pt, wt_torch_target_f32 *out)
{
    if (own_target(user, hj, s_m, pt, out)) return -1;
    /* columns x, y -> y, -x: a constant spin of +90 deg about the tool z (the rates are unchanged) */
    for (int r = 0; r < 3; ++r) {
        const float x = out->T[4 * r + 0], y = out->T[4 * r + 1];
        out->T[4 * r + 0] = y;
        out->T[4 * r + 1] = -x;
    }
    return 0;
}
static int bad_target(void *user, const wt_host_job *hj, double s_m, const wt_seam_point_f32 *pt, wt_torch_target_f32 *out)
{
    return s_m > 0.02 ? -1 : own_target(user, hj, s_m, pt, out);
}

static void test_target_hook(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = "line A=0,0,0 B=0.05,0,0";
    a.speed_m_s = 0.01;
    char err[600];
    wt_plan_opts o;
    wt_plan_opts_default(&o);
    wt_plan_result r0, r1, r2;
    float q0[WT_MAX_JOINTS], q2[WT_MAX_JOINTS];
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(wt_plan_check(&g_hj, &d, &o, &r0), 0);
    memcpy(q0, g_hj.job.q_start, sizeof q0);
    o.target = own_target;
    assert_int_equal(wt_plan_check(&g_hj, &d, &o, &r1), 0);
    assert_true(r1.min_manip == r0.min_manip && r1.qd_peak_frac == r0.qd_peak_frac && r1.u_peak_frac == r0.u_peak_frac);
    assert_memory_equal(g_hj.job.q_start, q0, sizeof q0);
    o.target = spun_target;
    assert_int_equal(wt_plan_check(&g_hj, &d, &o, &r2), 0);
    memcpy(q2, g_hj.job.q_start, sizeof q2);
    double T0[16], T2[16], qa[WT_MAX_JOINTS], qb[WT_MAX_JOINTS];
    for (int j = 0; j < 6; ++j) { qa[j] = q0[j]; qb[j] = q2[j]; }
    wt_ref_fk(&d.robot, qa, T0);
    wt_ref_fk(&d.robot, qb, T2);
    /* same TCP and torch axis; x2 = y0 */
    for (int k = 0; k < 3; ++k) {
        assert_float_equal(T2[4 * k + 3], T0[4 * k + 3], 1e-4);
        assert_float_equal(T2[4 * k + 2], T0[4 * k + 2], 1e-3);
        assert_float_equal(T2[4 * k + 0], T0[4 * k + 1], 1e-3);
    }
    o.target = bad_target;
    assert_int_equal(wt_plan_check(&g_hj, &d, &o, &r2), -1);
    assert_string_equal(r2.kind, "seam");
    assert_true(r2.s_m > 0.02 && r2.s_m < 0.03);
    wt_host_job_free(&g_hj);
}

/* Named configurations: every combination the UR5 has at the saddle's start
 * is found, and is what it says; the planner then welds from it. */
static void test_config(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = "line A=0,0,0 B=0.05,0,0";
    a.speed_m_s = 0.01;
    char err[600];
    assert_int_equal(wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err), 0);
    wt_plan_config c, got;
    int found = 0;
    for (int e = -1; e <= 1; e += 2)
        for (int w = -1; w <= 1; w += 2) {
            c.elbow = e;
            c.wrist = w;
            float q[WT_MAX_JOINTS];
            if (wt_plan_config_seed(&g_hj, &d, &c, q, err, sizeof err) != 0) {
                print_message("elbow %d wrist %d: %s\n", e, w, err);
                continue;
            }
            ++found;
            wt_plan_config_of(&d.robot, q, &got);
            assert_int_equal(got.elbow, e);
            assert_int_equal(got.wrist, w);
            /* the planner keeps the branch along the seam */
            wt_plan_opts o;
            wt_plan_opts_default(&o);
            o.q_start = q;
            wt_plan_result res;
            assert_int_equal(wt_plan_check(&g_hj, &d, &o, &res), 0);
            wt_plan_config_of(&d.robot, g_hj.job.q_start, &got);
            assert_int_equal(got.elbow, e);
            assert_int_equal(got.wrist, w);
            print_message("ur5 line start, elbow %s wrist %s: q = (%.3f %.3f %.3f %.3f %.3f %.3f)\n", e > 0 ? "up" : "down",
                          w > 0 ? "noflip" : "flip", (double)q[0], (double)q[1], (double)q[2], (double)q[3], (double)q[4],
                          (double)q[5]);
        }
    wt_host_job_free(&g_hj);
    assert_int_equal(found, 4);
    assert_int_equal(wt_plan_config_parse("elbow=up,wrist=flip", &c, err, sizeof err), 0);
    assert_true(c.elbow == 1 && c.wrist == -1);
    assert_int_equal(wt_plan_config_parse("elbow=sideways", &c, err, sizeof err), -1);
    assert_non_null(strstr(err, "elbow=sideways"));
    assert_int_equal(wt_plan_config_parse("wrist=flip,wrist=noflip", &c, err, sizeof err), -1);
    assert_int_equal(wt_plan_config_parse("knee=up", &c, err, sizeof err), -1);
}

/* Reasons with units (wt_reason.h, wt_reason_text_units): the numbers of
 * the status with their units, the joint by name, the tolerance. */
static void test_reason_units(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    wt_ctl_status st;
    memset(&st, 0, sizeof st);
    char buf[400];
    st.reason = WT_R_VELOCITY_LIMIT;
    st.reason_joint = 3;
    st.reason_value = -3.775f;
    wt_reason_text_units(&st, &cfg, &d.robot, d.joint_name[3], buf, sizeof buf);
    assert_non_null(strstr(buf, "joint wrist_1 at 3.775 rad/s, limit 3.14 rad/s"));
    st.reason = WT_R_TRACKING_ERROR;
    st.reason_joint = -1;
    st.reason_value = 0.002134f;
    st.err_pos_m = 0.002134f;
    st.err_rot_rad = 0.001f;
    wt_reason_text_units(&st, &cfg, &d.robot, NULL, buf, sizeof buf);
    assert_non_null(strstr(buf, "position 2.134 mm > 2.000 mm"));
    st.err_rot_rad = 0.06f;
    st.err_pos_m = 0.0001f;
    wt_reason_text_units(&st, &cfg, &d.robot, NULL, buf, sizeof buf);
    assert_non_null(strstr(buf, "orientation 60.00 mrad > 50.00 mrad"));
    st.reason = WT_R_NOT_SETTLED;
    st.err_pos_m = 0.00037f;
    st.err_rot_rad = 0.0047f;
    st.reason_value = 0.00037f;
    wt_reason_text_units(&st, &cfg, &d.robot, NULL, buf, sizeof buf);
    assert_non_null(strstr(buf, "0.370 mm / 4.70 mrad off"));
    assert_non_null(strstr(buf, "tolerance 0.250 mm / 1.00 mrad: --start-tol, --start-tol-rad"));
    assert_non_null(strstr(buf, "friction"));
    st.reason = WT_R_JOINT_LIMIT;
    st.reason_joint = 1;
    st.reason_value = 6.4f;
    wt_reason_text_units(&st, &cfg, &d.robot, d.joint_name[1], buf, sizeof buf);
    assert_non_null(strstr(buf, "joint shoulder_lift at 6.4 rad, limits [-6.283, 6.283] rad"));
    st.reason = WT_R_NONE;
    wt_reason_text_units(&st, &cfg, &d.robot, NULL, buf, sizeof buf);
    assert_string_equal(buf, "");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dimension),
        cmocka_unit_test(test_orientation),
        cmocka_unit_test(test_speed_limit),
        cmocka_unit_test(test_ramp_speed),
        cmocka_unit_test(test_voltage_limit),
        cmocka_unit_test(test_singular),
        cmocka_unit_test(test_auto_windows),
        cmocka_unit_test(test_weave),
        cmocka_unit_test(test_target_hook),
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_reason_units),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
