/* The simulated arm (sim/sim.h): motor against the closed-form solution of
 * the armature + joint equations, energy conservation, encoder quantisation,
 * contact force, determinism, disturbances, clocks and bad input.
 * (Forward dynamics against KDL: test_sim_dyn.cpp.) */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim.h"
#include "wt_dyn.h"
#include "wt_test.h"

/* A sim of the free plant: brakes released at creation (they are tested on
 * their own in test_brakes_*, which create the sim with the default
 * brakes_engaged_at_start = 1). */
/* A sim exactly as configured (cfg NULL: the defaults, brakes engaged), or
 * fail the test with the simulator's message. */
static wt_sim *create_sim(const wt_robot_desc *d, const wt_sim_config *cfg)
{
    wt_sim *s = NULL;
    char err[512];
    const int rc = wt_sim_create(d, cfg, &s, err, sizeof err);
    if (rc) fail_msg("wt_sim_create(%s): %d %s", d->name, rc, err);
    return s;
}

/* The same with the brakes released at the start (most tests move the arm). */
static wt_sim *make_sim(const wt_robot_desc *d, const wt_sim_config *cfg)
{
    wt_sim_config c;
    if (cfg)
        c = *cfg;
    else
        wt_sim_config_default(&c);
    c.brakes_engaged_at_start = 0;
    return create_sim(d, &c);
}

static void parse_robot(const char *text, wt_robot_desc *d)
{
    char err[512];
    if (wt_robotfile_parse(text, "test", d, err, sizeof err)) fail_msg("robot text: %s", err);
}

static wt_sim_truth truth(const wt_sim *s)
{
    wt_sim_truth t;
    assert_int_equal(wt_sim_truth_get(s, &t), 0);
    return t;
}

/* ------------------------------------------------------------------ motor */

/* x(t) = x_ss + e^{At}(x0 − x_ss) for a 2×2 A, in closed form:
 * e^{At} = e^{mt}[c(t) I + s(t) (A − mI)], m = tr/2, Δ² = m² − det,
 * c = cosh Δt, s = sinh(Δt)/Δ (cos/sin for Δ² < 0, t for Δ = 0). */
static void expm2_apply(const double A[4], double t, const double v[2], double out[2])
{
    const double m = 0.5 * (A[0] + A[3]);
    const double det = A[0] * A[3] - A[1] * A[2];
    const double d2 = m * m - det;
    double c, sf;
    if (d2 > 1e-12 * m * m) {
        const double dd = sqrt(d2);
        c = cosh(dd * t);
        sf = sinh(dd * t) / dd;
    } else if (d2 < -1e-12 * m * m) {
        const double dd = sqrt(-d2);
        c = cos(dd * t);
        sf = sin(dd * t) / dd;
    } else {
        c = 1;
        sf = t;
    }
    const double e = exp(m * t);
    const double B[4] = { A[0] - m, A[1], A[2], A[3] - m };
    out[0] = e * (c * v[0] + sf * (B[0] * v[0] + B[1] * v[1]));
    out[1] = e * (c * v[1] + sf * (B[2] * v[0] + B[3] * v[1]));
}

/* The armature + joint model of one free joint with effective inertia J
 * (link + reflected rotor), state (i, ω):
 *   L di/dt = u − R i − K ω,   J dω/dt = K i − b ω − τc + F      (ω > 0)
 * with K = gear·kM = gear·kw here and F a constant joint force (0 unless
 * set). From rest the joint sticks until K i + F = τc
 * (i(t) = u/R (1 − e^{−tR/L}), t0 = −(L/R) ln(1 − (τc − F) R/(K u)); t0 = 0
 * if F ≥ τc), then the linear system runs from (i(t0), 0). */
typedef struct {
    double R, L, K, J, b, tc, u, F, t0, i0;
    double A[4], xss[2];
} motor_model;

static void motor_model_init(motor_model *m)
{
    m->A[0] = -m->R / m->L;
    m->A[1] = -m->K / m->L;
    m->A[2] = m->K / m->J;
    m->A[3] = -m->b / m->J;
    /* steady state: R i + K ω = u, K i − b ω = τc − F */
    const double det = m->R * m->b + m->K * m->K, tn = m->tc - m->F;
    m->xss[0] = (m->u * m->b + m->K * tn) / det;
    m->xss[1] = (m->K * m->u - m->R * tn) / det;
    if (tn > 0) {
        m->t0 = -(m->L / m->R) * log(1 - tn * m->R / (m->K * m->u));
        m->i0 = tn / m->K;
    } else {
        m->t0 = 0;
        m->i0 = 0;
    }
}

static void motor_model_at(const motor_model *m, double t, double *i, double *w)
{
    if (t <= m->t0) {
        *i = m->u / m->R * (1 - exp(-t * m->R / m->L));
        *w = 0;
        return;
    }
    const double d[2] = { m->i0 - m->xss[0], -m->xss[1] };
    double e[2];
    expm2_apply(m->A, t - m->t0, d, e);
    *i = m->xss[0] + e[0];
    *w = m->xss[1] + e[1];
}

/* Time at which the model's speed first reaches frac·ω_ss (bisection). */
static double motor_model_rise(const motor_model *m, double frac, double tmax)
{
    double lo = 0, hi = tmax;
    for (int k = 0; k < 100; ++k) {
        const double mid = 0.5 * (lo + hi);
        double i, w;
        motor_model_at(m, mid, &i, &w);
        if (w < frac * m->xss[1]) lo = mid; else hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* One revolute joint about the vertical z axis (gravity along the axis does
 * no work on it), a link with its COM off the axis, every motor term on. */
static const char *k_motor_robot =
    "robot motor1\n"
    "gravity 0 0 -9.81\n"
    "joint revolute\n"
    "  dh 0 0 0 0\n"
    "  limits -100 100\n"
    "  home 0\n"
    "  mass 2.0\n"
    "  com 0.1 0 0\n"
    "  inertia 0.004 0.012 0.010 0 0 0\n"
    "  motor 1.0 0.001 0.05 0.05 20\n"
    "  friction 0.01 0.05\n"
    "  rotor_inertia 1e-5\n"
    "  supply 24\n"
    "  encoder 1000\n";

/* Constant voltage on a free joint: the speed and current follow the closed
 * form; the no-load speed and the 63.2 % rise time are within 2 % (issue 5).
 * The trajectory is also checked, to 0.1 % of the final values (tighter than
 * the 1 %, so that a first-order motor/mechanics coupling would
 * fail: the earlier scheme, q̇ frozen over the step in the armature
 * equation, was off by 0.055 % here but 1.25 % on pp_gantry below). The
 * armature integration is exact for a linearly ramping speed and second
 * order overall (test_motor_integration_order); measured 1e-6 of the final
 * speed (docs/sim.md). */
static void test_motor_free_revolute(void **state)
{
    (void)state;
    wt_robot_desc d;
    parse_robot(k_motor_robot, &d);
    const wt_joint *j = &d.robot.j[0];
    wt_sim *s = make_sim(&d, NULL);
    motor_model m;
    memset(&m, 0, sizeof m);
    m.R = j->motor.R_ohm;
    m.L = j->motor.L_H;
    m.K = (double)j->motor.gear * j->motor.kM_Nm_per_A;
    assert_true(fabs((double)j->motor.gear * j->motor.kw_V_s_per_rad - m.K) < 1e-12);
    const double D = (double)j->motor.gear * j->motor.gear * j->motor.rotor_inertia_kg_m2;
    const double cx = j->link.com_m[0], cy = j->link.com_m[1];
    m.J = j->link.inertia_kg_m2[2] + j->link.mass_kg * (cx * cx + cy * cy) + D;
    m.b = j->motor.kv;
    m.tc = j->motor.coulomb;
    m.u = 12.0;
    motor_model_init(&m);
    const double u = m.u;
    assert_int_equal(wt_sim_set_voltages(s, &u, 1), 0);
    const double T = 0.3; /* ~9 mechanical time constants */
    const long steps = (long)(T / 1e-4 + 0.5);
    double worst_i = 0, worst_w = 0, t63 = -1, wprev = 0, tprev = 0;
    for (long k = 1; k <= steps; ++k) {
        assert_int_equal(wt_sim_step(s, 1), 0);
        const wt_sim_truth t = truth(s);
        double ia, wa;
        motor_model_at(&m, t.t_s, &ia, &wa);
        worst_i = fmax(worst_i, fabs(t.i_A[0] - ia));
        worst_w = fmax(worst_w, fabs(t.qd[0] - wa));
        const double w63 = 0.632 * m.xss[1];
        if (t63 < 0 && t.qd[0] >= w63) t63 = tprev + (w63 - wprev) / (t.qd[0] - wprev) * (t.t_s - tprev);
        wprev = t.qd[0];
        tprev = t.t_s;
    }
    const wt_sim_truth t = truth(s);
    const double w_rel = fabs(t.qd[0] - m.xss[1]) / m.xss[1];
    const double t63a = motor_model_rise(&m, 0.632, T);
    print_message("motor revolute: no-load %.6f vs %.6f rad/s (%.2e rel), rise %.6f vs %.6f s, "
                  "max |Δi| %.3g A, max |Δω| %.3g rad/s\n",
                  t.qd[0], m.xss[1], w_rel, t63, t63a, worst_i, worst_w);
    assert_true(w_rel < 0.02);
    assert_true(t63 > 0 && fabs(t63 - t63a) / t63a < 0.02);
    assert_true(worst_w < 1e-3 * m.xss[1]);
    assert_true(worst_i < 1e-3 * (m.u / m.R));
    wt_sim_destroy(s);
}

/* Locked rotor (the joint held on its stop): the current rises with the
 * armature time constant L/R to u/R; the 63.2 % point is found by
 * interpolating ln(1 − i/i_∞), which is linear in t for this response. */
static void test_motor_current_time_constant(void **state)
{
    (void)state;
    wt_robot_desc d;
    parse_robot(k_motor_robot, &d);
    d.robot.j[0].q_max = 0.5f; /* a stop to push against */
    const wt_joint *j = &d.robot.j[0];
    wt_sim *s = make_sim(&d, NULL);
    const double q = j->q_max;
    assert_int_equal(wt_sim_set_state(s, &q, NULL, NULL, 1), 0);
    const double u = 6.0, R = j->motor.R_ohm, tau_e = (double)j->motor.L_H / R;
    assert_int_equal(wt_sim_set_voltages(s, &u, 1), 0);
    double yprev = 0, tprev = 0, t1 = -1;
    for (int k = 0; k < 100; ++k) { /* 10 τ_e */
        assert_int_equal(wt_sim_step(s, 1), 0);
        const wt_sim_truth t = truth(s);
        const double y = log(1 - t.i_A[0] / (u / R));
        if (t1 < 0 && y <= -1) t1 = tprev + (-1 - yprev) / (y - yprev) * (t.t_s - tprev);
        yprev = y;
        tprev = t.t_s;
        assert_true(fabs(t.qd[0]) < 1e-6); /* held by the stop */
    }
    const wt_sim_truth t = truth(s);
    print_message("locked rotor: τ_e %.9g s vs L/R %.9g s, i %.6f vs u/R %.6f A\n", t1, tau_e, t.i_A[0], u / R);
    assert_true(t1 > 0 && fabs(t1 - tau_e) / tau_e < 0.02);
    assert_true(fabs(t.i_A[0] - u / R) < 0.02 * u / R);
    wt_sim_destroy(s);
}

/* The prismatic branch: pp_gantry's x axis (gravity off, so nothing but the
 * motor acts along x; the Cartesian robot's mass matrix is diagonal). Its
 * armature/mechanical poles are complex (τ_m = J R/K² = 1.9 ms, L/R =
 * 1.5 ms), so there is no single time constant: the whole trajectory is
 * compared with the closed form over 0.2 s (~100 τ_m, to steady state), at
 * physics step h; max |Δv| and |Δi| are returned. */
static void prismatic_motor_run(double h, int friction, double *dv_rel, double *di_rel, double *ss_rel)
{
    wt_robot_desc d;
    wt_test_preset("pp_gantry", &d);
    const wt_robot *r = &d.robot;
    const wt_joint *j = &r->j[1];
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.gravity_on = 0;
    c.friction_on = friction;
    c.dt_s = h;
    wt_sim *s = make_sim(&d, &c);
    motor_model m;
    memset(&m, 0, sizeof m);
    m.R = j->motor.R_ohm;
    m.L = j->motor.L_H;
    m.K = (double)j->motor.gear * j->motor.kM_Nm_per_A;
    m.J = (double)j->link.mass_kg + r->torch.mass_kg + r->payload.mass_kg +
          (double)j->motor.gear * j->motor.gear * j->motor.rotor_inertia_kg_m2;
    m.b = friction ? j->motor.kv : 0;
    m.tc = friction ? j->motor.coulomb : 0;
    m.u = 10.0;
    motor_model_init(&m);
    const double u[2] = { 0, m.u };
    assert_int_equal(wt_sim_set_voltages(s, u, 2), 0);
    double worst_w = 0, worst_i = 0, other = 0;
    const long steps = lround(0.2 / h);
    for (long k = 1; k <= steps; ++k) {
        assert_int_equal(wt_sim_step(s, 1), 0);
        const wt_sim_truth t = truth(s);
        double ia, wa;
        motor_model_at(&m, t.t_s, &ia, &wa);
        worst_w = fmax(worst_w, fabs(t.qd[1] - wa));
        worst_i = fmax(worst_i, fabs(t.i_A[1] - ia));
        other = fmax(other, fabs(t.qd[0]));
    }
    /* The other axis is not disturbed: with friction its stiction holds it
     * (1e-9 m/s); without, nothing does, and ODE's velocity-level
     * constraint projection of the two slides couples them at the 1e-8
     * level of the x speed (measured 1.1e-9 m/s, 8e-9 of v_ss): limit 1e-7 of v_ss. */
    print_message("  (y axis: max |q̇| %.3g m/s)\n", other);
    assert_true(other < (friction ? 1e-9 : 1e-7 * m.xss[1]));
    const wt_sim_truth t = truth(s);
    *ss_rel = fabs(t.qd[1] - m.xss[1]) / m.xss[1];
    *dv_rel = worst_w / m.xss[1];
    *di_rel = worst_i / (m.u / m.R);
    wt_sim_destroy(s);
}

/* At the default step, with friction: the no-load speed within 2 % (issue 5)
 * and the trajectory within 0.1 % of the final speed and of the stall
 * current u/R (tighter than the 1 %, so a first-order coupling
 * fails: the earlier scheme was off by 1.25 % here once the rotor inertia
 * became 2e-5 kg·m²; measured now 7.7e-5 and 8.7e-5). */
static void test_motor_free_prismatic(void **state)
{
    (void)state;
    double dv, di, ss;
    prismatic_motor_run(1e-4, 1, &dv, &di, &ss);
    print_message("motor prismatic: no-load speed %.2e rel, max |Δv| %.3g of v_ss, max |Δi| %.3g of u/R\n", ss, dv,
                  di);
    assert_true(ss < 0.02);
    assert_true(dv < 1e-3);
    assert_true(di < 1e-3);
}

/* The order of the motor/mechanics integration: halving the step divides
 * the trajectory error by 4 (second order; a first-order scheme gives 2).
 * Without friction, so that the only error is the time stepping: with
 * Coulomb friction, the breakaway instant t0 = 6.4 µs lies inside the first
 * step and the friction impulse of that step is τc·h instead of
 * τc·(h − t0) + ∫0^t0 K i dt, an h-independent offset of ≈ τc·t0/(2J) =
 * 9e-7 m/s (7e-6 of v_ss) that floors the error below h ≈ 2.5e-5 s.
 * Measured ratios 3.99–4.0 (h = 200, 100, 50, 25 µs); bounds [3.6, 4.4]. */
static void test_motor_integration_order(void **state)
{
    (void)state;
    const double hs[4] = { 2e-4, 1e-4, 5e-5, 2.5e-5 };
    double ev[4], ei[4], ss;
    for (int k = 0; k < 4; ++k) {
        prismatic_motor_run(hs[k], 0, &ev[k], &ei[k], &ss);
        print_message("motor order: h %.3g s: max |Δv| %.4g of v_ss, max |Δi| %.4g of u/R%s", hs[k], ev[k], ei[k],
                      k ? "" : "\n");
        if (k) print_message(" (ratios %.3f, %.3f)\n", ev[k - 1] / ev[k], ei[k - 1] / ei[k]);
    }
    for (int k = 1; k < 4; ++k) {
        assert_true(ev[k - 1] / ev[k] > 3.6 && ev[k - 1] / ev[k] < 4.4);
        assert_true(ei[k - 1] / ei[k] > 3.6 && ei[k - 1] / ei[k] < 4.4);
    }
}

/* ------------------------------------------------------------------ brakes */

/* One encoder count of joint j, in rad | m (the drift unit of the tests). */
static double count_size(const wt_joint *j)
{
    return 2 * M_PI / ((double)j->motor.gear * j->motor.encoder_cpr);
}

/* Run `periods` with the voltages u, return the largest |q − q0| of each
 * joint in counts. */
static void drift_counts(wt_sim *s, const double u[], int periods, double out[])
{
    const wt_robot *r = &wt_sim_robot(s)->robot;
    const wt_sim_truth t0 = truth(s);
    for (int i = 0; i < r->n; ++i) out[i] = 0;
    wt_sim_set_voltages(s, u, r->n);
    for (int k = 0; k < periods; ++k) {
        assert_int_equal(wt_sim_step_period(s), 0);
        const wt_sim_truth t = truth(s);
        for (int i = 0; i < r->n; ++i) out[i] = fmax(out[i], fabs(t.q[i] - t0.q[i]) / count_size(&r->j[i]));
    }
}

/* Engaged brakes (the state at creation) hold the arm against gravity with
 * the motors at 0 V for 2 s with < 1 count of drift on every joint: rtt
 * (the vertical axis L2 carries 96 N), ur5 with the upper arm horizontal
 * (the shoulder carries its largest gravity torque, printed from the
 * firmware's G(q)), and rr_planar with the full supply on both motors (the
 * automatic rating is twice stall + gravity). Measured drifts are ~1e-6
 * count (the stick anchor holds to ~1e-12 rad | m). */
static void test_brakes_hold(void **state)
{
    (void)state;
    const char *names[3] = { "rtt", "ur5", "rr_planar" };
    for (int p = 0; p < 3; ++p) {
        wt_robot_desc d;
        wt_test_preset(names[p], &d);
        const wt_robot *r = &d.robot;
        const int n = r->n;
        wt_sim *s = create_sim(&d, NULL); /* defaults: braked */
        assert_int_equal(wt_sim_brakes(s), (1u << n) - 1u);
        assert_int_equal(truth(s).brakes, (1u << n) - 1u);
        double q[WT_MAX_JOINTS], u[WT_MAX_JOINTS] = { 0 };
        for (int i = 0; i < n; ++i) q[i] = r->j[i].q_home;
        if (p == 1) {
            q[1] = 0; /* upper arm horizontal */
            q[2] = 0;
        }
        if (p == 2)
            for (int i = 0; i < n; ++i) u[i] = r->j[i].motor.supply_V;
        assert_int_equal(wt_sim_set_state(s, q, NULL, NULL, n), 0);
        wt_dyn_model_f64 dm;
        double G[WT_MAX_JOINTS];
        assert_int_equal(wt_dyn_model_init_f64(&dm, r, WT_DYN_TRUE), WT_OK);
        assert_int_equal(wt_dyn_gravity_f64(&dm, q, G), WT_OK);
        double dr[WT_MAX_JOINTS];
        drift_counts(s, u, 2000, dr);
        const wt_sim_config *c = wt_sim_get_config(s);
        for (int i = 0; i < n; ++i) {
            print_message("%s joint %d braked 2 s: gravity %.4g, rating %.4g (N·m | N), drift %.3g count\n", d.name,
                          i + 1, G[i], c->brake_hold[i], dr[i]);
            assert_true(dr[i] < 1.0);
            assert_true(c->brake_hold[i] > fabs(G[i]));
        }
        if (p == 0) assert_true(fabs(G[1]) > 90);  /* the tests are not vacuous */
        if (p == 1) assert_true(fabs(G[1]) > 50);
        wt_sim_destroy(s);
    }
}

/* Released, rtt's vertical axis falls as physics says: column and radial arm
 * braked (the carriage's motion is then one degree of freedom, decoupled
 * from S3: L2 ⟂ S3), motor shorted (0 V) so the back-EMF brakes the fall.
 * Mirrored (ω̃ = −q̇, ĩ = −i) this is motor_model with u = 0 and F = m·g
 * (m = carriage + arm + torch + payload), J = m + gear²J_rotor. The speed
 * and current follow the closed form within 1e-3 of the terminal speed
 * and of its current (the motor tests' tolerance); the braked joints do
 * not move (< 1 count). */
static void test_brake_release_falls(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    const wt_robot *r = &d.robot;
    const wt_joint *j = &r->j[1];
    wt_sim *s = create_sim(&d, NULL);
    assert_int_equal(wt_sim_set_brakes(s, 5u), 0); /* release L2 only */
    assert_int_equal(wt_sim_brakes(s), 5u);
    motor_model m;
    memset(&m, 0, sizeof m);
    const double mass = (double)j->link.mass_kg + r->j[2].link.mass_kg + r->torch.mass_kg + r->payload.mass_kg;
    m.R = j->motor.R_ohm;
    m.L = j->motor.L_H;
    m.K = (double)j->motor.gear * j->motor.kM_Nm_per_A;
    m.J = mass + (double)j->motor.gear * j->motor.gear * j->motor.rotor_inertia_kg_m2;
    m.b = j->motor.kv;
    m.tc = j->motor.coulomb;
    m.u = 0;
    m.F = mass * -(double)r->gravity_m_s2[2];
    motor_model_init(&m);
    const wt_sim_truth t0 = truth(s);
    double worst_w = 0, worst_i = 0, other = 0;
    for (int k = 1; k <= 2000; ++k) {
        assert_int_equal(wt_sim_step(s, 1), 0);
        const wt_sim_truth t = truth(s);
        double ia, wa;
        motor_model_at(&m, t.t_s, &ia, &wa);
        worst_w = fmax(worst_w, fabs(-t.qd[1] - wa));
        worst_i = fmax(worst_i, fabs(-t.i_A[1] - ia));
        other = fmax(other, fmax(fabs(t.q[0] - t0.q[0]) / count_size(&r->j[0]),
                                 fabs(t.q[2] - t0.q[2]) / count_size(&r->j[2])));
    }
    const wt_sim_truth t = truth(s);
    print_message("rtt L2 released, shorted motor: fell %.4g m in 0.2 s at %.5f m/s (terminal %.5f), max |Δv| %.3g of "
                  "it, max |Δi| %.3g of %.4g A; braked joints moved %.3g count\n",
                  t0.q[1] - t.q[1], t.qd[1], -m.xss[1], worst_w / m.xss[1], worst_i / fabs(m.xss[0]), -m.xss[0], other);
    assert_true(t.q[1] < t0.q[1] - 1e-3); /* it fell */
    assert_true(worst_w < 1e-3 * m.xss[1]);
    assert_true(worst_i < 1e-3 * fabs(m.xss[0]));
    assert_true(other < 1.0);
    wt_sim_destroy(s);
}

/* The rating is a bound, sharply: rtt's L2 with the motor circuit open
 * (nothing but gravity, friction and the brake act; column and arm braked)
 * needs m·g − τc = 92.1 N of brake. Rated 3 % above that it holds (< 1 count
 * in 0.5 s); 3 % below it slips and falls against the brake's rated force,
 * J v̇ = −(m g − τc − hold) − kv v, v(t) = v_ss (1 − e^{−kv t/J}): within
 * 1e-3 of the final speed. And a revolute joint driven beyond its rating:
 * ur5's shoulder, every brake engaged (automatic ratings), motors open, a
 * joint force 20 N·m beyond G + rating + τc: the shoulder alone turns, and
 * its q̈ after 10 steps matches the firmware's one-joint equation
 * M22 q̈2 = τ2 − (c + G)2 − rating − τc − kv q̇2 to 1e-3 (the others stay). */
static void test_brake_rating_slips(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    const wt_robot *r = &d.robot;
    const wt_joint *j = &r->j[1];
    const double mass = (double)j->link.mass_kg + r->j[2].link.mass_kg + r->torch.mass_kg + r->payload.mass_kg;
    const double need = mass * -(double)r->gravity_m_s2[2] - j->motor.coulomb;
    const double Jm = mass + (double)j->motor.gear * j->motor.gear * j->motor.rotor_inertia_kg_m2;
    for (int above = 1; above >= 0; --above) {
        wt_sim_config c;
        wt_sim_config_default(&c);
        c.motors_on = 0;
        c.brake_hold[1] = (above ? 1.03 : 0.97) * need;
        wt_sim *s = create_sim(&d, &c);
        const wt_sim_truth t0 = truth(s);
        const double b = j->motor.kv, vss = -(need - c.brake_hold[1]) / b;
        double worst = 0;
        for (int k = 1; k <= 5000; ++k) {
            assert_int_equal(wt_sim_step(s, 1), 0);
            const wt_sim_truth t = truth(s);
            if (!above) worst = fmax(worst, fabs(t.qd[1] - vss * (1 - exp(-b * t.t_s / Jm))));
        }
        const wt_sim_truth t = truth(s);
        const double dq = (t.q[1] - t0.q[1]) / count_size(j);
        print_message("rtt L2, brake %.2f × (m g − τc): moved %.4g count in 0.5 s%s", above ? 1.03 : 0.97, dq,
                      above ? "\n" : "");
        if (above) {
            assert_true(fabs(dq) < 1.0);
        } else {
            print_message(", v %.5f m/s, max |Δv| %.3g of v(0.5 s)\n", t.qd[1], worst / fabs(t.qd[1]));
            assert_true(dq < -1000);
            assert_true(worst < 1e-3 * fabs(t.qd[1]));
        }
        wt_sim_destroy(s);
    }

    /* ur5's shoulder beyond its rating */
    wt_test_preset("ur5", &d);
    r = &d.robot;
    const int n = r->n;
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.motors_on = 0;
    wt_sim *s = create_sim(&d, &c);
    double q[WT_MAX_JOINTS];
    for (int i = 0; i < n; ++i) q[i] = r->j[i].q_home;
    q[1] = 0;
    q[2] = 0;
    assert_int_equal(wt_sim_set_state(s, q, NULL, NULL, n), 0);
    wt_dyn_model_f64 dm;
    double G[WT_MAX_JOINTS], tau[WT_MAX_JOINTS] = { 0 };
    assert_int_equal(wt_dyn_model_init_f64(&dm, r, WT_DYN_TRUE), WT_OK);
    assert_int_equal(wt_dyn_gravity_f64(&dm, q, G), WT_OK);
    const double hold = wt_sim_get_config(s)->brake_hold[1], tc = r->j[1].motor.coulomb, kv = r->j[1].motor.kv;
    tau[1] = G[1] + hold + tc + 20.0;
    assert_int_equal(wt_sim_set_joint_force(s, tau, n), 0);
    assert_int_equal(wt_sim_step(s, 10), 0);
    const wt_sim_truth t = truth(s);
    double M[WT_MAX_JOINTS * WT_MAX_JOINTS], cg[WT_MAX_JOINTS];
    assert_int_equal(wt_dyn_mass_f64(&dm, t.q, M), WT_OK);
    double qd1[WT_MAX_JOINTS] = { 0 };
    qd1[1] = t.qd[1];
    assert_int_equal(wt_dyn_rnea_f64(&dm, t.q, qd1, NULL, cg), WT_OK);
    const double want = (tau[1] - cg[1] - hold - tc - kv * t.qd[1]) / M[1 * n + 1];
    double others = 0;
    for (int i = 0; i < n; ++i)
        if (i != 1) others = fmax(others, fabs(t.q[i] - q[i]) / count_size(&r->j[i]));
    print_message("ur5 shoulder, 20 N·m beyond G + rating %.5g N·m: q̈ %.6g vs %.6g rad/s², others moved %.3g count\n",
                  hold, t.qdd[1], want, others);
    assert_true(want > 1.0);
    assert_true(fabs(t.qdd[1] - want) < 1e-3 * want);
    assert_true(others < 1.0);
    wt_sim_destroy(s);
}

/* Engaging a moving joint stops it at the brake's rate and holds it:
 * pp_gantry's x slide at 0.3 m/s (gravity off, motor open), brake rated
 * F0 = 100 N: J v̇ = −(F0 + τc) − kv v stops at
 * t_s = (J/kv) ln(1 + kv v0/(F0 + τc)): it comes to rest in the step that
 * contains t_s, then stays (< 1e-7 m/s, the row's creep bound; < 1e-9 m). The API: engaged at creation by default
 * (10 V on rr_planar moves nothing), released on request, bad masks. */
static void test_brake_engage_and_api(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("pp_gantry", &d);
    const wt_robot *r = &d.robot;
    const wt_joint *j = &r->j[1];
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.gravity_on = 0;
    c.motors_on = 0;
    c.brakes_engaged_at_start = 0;
    c.brake_hold[1] = 100;
    wt_sim *s = create_sim(&d, &c);
    assert_int_equal(wt_sim_brakes(s), 0u);
    const double q0[2] = { 0.4, 0 }, qd0[2] = { 0, 0.3 };
    assert_int_equal(wt_sim_set_state(s, q0, qd0, NULL, 2), 0);
    assert_int_equal(wt_sim_set_brakes(s, 2u), 0);
    const double Jm = (double)j->link.mass_kg + r->torch.mass_kg + r->payload.mass_kg +
                      (double)j->motor.gear * j->motor.gear * j->motor.rotor_inertia_kg_m2;
    const double F0 = 100 + j->motor.coulomb, kv = j->motor.kv;
    const double ts = Jm / kv * log(1 + kv * 0.3 / F0);
    double t_stop = -1, q_stop = 0;
    for (int k = 1; k <= 1000; ++k) {
        assert_int_equal(wt_sim_step(s, 1), 0);
        const wt_sim_truth t = truth(s);
        /* at rest: |q̇| within the stiction row's creep, coulomb_cfm·force = 1e-8 m/s */
        if (t_stop < 0 && fabs(t.qd[1]) < 1e-7) {
            t_stop = t.t_s;
            q_stop = t.q[1];
        }
        if (t_stop >= 0) assert_true(fabs(t.qd[1]) < 1e-7 && fabs(t.q[1] - q_stop) < 1e-9);
    }
    print_message("pp_gantry x braked at 0.3 m/s: stopped at t = %.5f s (closed form %.5f s)\n", t_stop, ts);
    assert_true(t_stop > ts - 1e-9 && t_stop <= ts + 1e-4 + 1e-9);
    assert_int_equal(wt_sim_set_brakes(s, 4u), -EINVAL);
    assert_int_equal(wt_sim_set_brakes(NULL, 0), -EINVAL);
    assert_int_equal(wt_sim_brakes(NULL), 0u);
    wt_sim_destroy(s);

    char err[256];
    wt_sim_config_default(&c);
    c.brake_hold[0] = -1;
    assert_int_equal(wt_sim_create(&d, &c, &s, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "brake_hold"));
    c.brake_hold[0] = NAN;
    assert_int_equal(wt_sim_create(&d, &c, &s, err, sizeof err), -EINVAL);
    wt_sim_config_default(&c);
    c.brakes_engaged_at_start = 2;
    assert_int_equal(wt_sim_create(&d, &c, &s, err, sizeof err), -EINVAL);

    /* braked at creation: 10 V moves nothing until released */
    wt_test_preset("rr_planar", &d);
    s = create_sim(&d, NULL);
    const double u[2] = { 10, 10 };
    double dr[2];
    drift_counts(s, u, 200, dr);
    assert_true(dr[0] < 1 && dr[1] < 1);
    assert_int_equal(wt_sim_set_brakes(s, 0), 0);
    drift_counts(s, u, 200, dr);
    print_message("rr_planar at 10 V: braked < 1 count, released %.0f and %.0f counts in 0.2 s\n", dr[0], dr[1]);
    assert_true(dr[0] > 1000 && dr[1] > 1000);
    wt_sim_destroy(s);
}

/* ------------------------------------------------------------------ energy */

/* Free swing of rr_planar with friction and motors off (rotor inertia on: it
 * is conservative): the total energy (kinetic incl. the rotors, potential)
 * stays within 0.5 % of the swing's peak kinetic energy over 10 s. The start
 * keeps the swing off the joint stops (asserted: a stop impact dissipates). */
static void test_energy_free_swing(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rr_planar", &d);
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.friction_on = 0;
    c.motors_on = 0;
    wt_sim *s = make_sim(&d, &c);
    const double q0[2] = { -0.97, 0.8 };
    assert_int_equal(wt_sim_set_state(s, q0, NULL, NULL, 2), 0);
    wt_sim_truth t = truth(s);
    const double E0 = t.kinetic_J + t.potential_J;
    double dev = 0, kmax = 0;
    for (int k = 0; k < 10000; ++k) {
        assert_int_equal(wt_sim_step_period(s), 0);
        t = truth(s);
        dev = fmax(dev, fabs(t.kinetic_J + t.potential_J - E0));
        kmax = fmax(kmax, t.kinetic_J);
    }
    wt_sim_stats st;
    wt_sim_get_stats(s, &st);
    print_message("energy: max |E − E0| %.4g J over 10 s, peak kinetic %.4g J (%.3g %%), t = %.3f s\n", dev, kmax,
                  100 * dev / kmax, t.t_s);
    assert_true(fabs(t.t_s - 10.0) < 1e-9);
    assert_true(st.stop_steps == 0);
    assert_true(kmax > 5.0); /* it really swung */
    assert_true(dev < 0.005 * kmax);
    wt_sim_destroy(s);
}

/* ------------------------------------------------------------------ encoder */

static int64_t expect_counts(const wt_joint *j, double q)
{
    const double g = j->motor.gear != 0.0f ? (double)j->motor.gear : 1.0;
    return (int64_t)floor((g * q) * (double)j->motor.encoder_cpr / (2.0 * M_PI));
}

/* counts = floor(gear·q·cpr/2π) exactly, for random states of every preset,
 * including negative angles (floor, not truncation) and both sides of a
 * count boundary. Seed 515. */
static void test_encoder_quantisation(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 515);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot *r = &d.robot;
        const int n = r->n;
        wt_sim *s = make_sim(&d, NULL);
        for (int k = 0; k < 300; ++k) {
            double q[WT_MAX_JOINTS];
            for (int i = 0; i < n; ++i) {
                q[i] = wt_rng_uniform(&g, r->j[i].q_min, r->j[i].q_max);
                if (k % 3 == 1) { /* just around a count boundary */
                    const double step = 2 * M_PI / ((double)r->j[i].motor.gear * r->j[i].motor.encoder_cpr);
                    const double b = floor(q[i] / step) * step;
                    q[i] = b + (k % 2 ? 1e-9 : -1e-9) * step;
                    if (q[i] < r->j[i].q_min || q[i] > r->j[i].q_max) q[i] = b;
                }
            }
            assert_int_equal(wt_sim_set_state(s, q, NULL, NULL, n), 0);
            wt_sim_sensors se;
            assert_int_equal(wt_sim_read(s, &se), 0);
            const wt_sim_truth t = truth(s);
            for (int i = 0; i < n; ++i) {
                assert_true(t.q[i] == q[i]);
                if (se.counts[i] != expect_counts(&r->j[i], q[i]))
                    fail_msg("%s joint %d q=%.17g: counts %lld, want %lld", d.name, i + 1, q[i],
                             (long long)se.counts[i], (long long)expect_counts(&r->j[i], q[i]));
            }
            /* and after moving: the counts follow the true q */
            if (k % 50 == 0) {
                assert_int_equal(wt_sim_step_period(s), 0);
                assert_int_equal(wt_sim_read(s, &se), 0);
                const wt_sim_truth t2 = truth(s);
                for (int i = 0; i < n; ++i) assert_true(se.counts[i] == expect_counts(&r->j[i], t2.q[i]));
            }
        }
        wt_sim_destroy(s);
    }
    /* negative angles floor downwards */
    wt_robot_desc d;
    wt_test_preset("rr_planar", &d);
    wt_sim *s = make_sim(&d, NULL);
    const double q[2] = { -1e-9, 0 };
    assert_int_equal(wt_sim_set_state(s, q, NULL, NULL, 2), 0);
    wt_sim_sensors se;
    wt_sim_read(s, &se);
    assert_int_equal(se.counts[0], -1);
    assert_int_equal(se.counts[1], 0);
    wt_sim_destroy(s);
}

/* With σ = 2 counts of noise: a joint at rest reads floor(x + N(0, σ²));
 * mean and spread match (5000 frames: the mean's standard error is 0.03
 * count, the spread's about 1 %; bounds at > 5 standard errors), and the
 * same seed gives the same sequence. */
static void test_encoder_noise(void **state)
{
    (void)state;
    wt_robot_desc d;
    parse_robot(k_motor_robot, &d);
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.encoder_noise_counts = 2.0;
    c.seed = 77;
    wt_sim *a = make_sim(&d, &c), *b = make_sim(&d, &c);
    const double q = 0.123;
    wt_sim_set_state(a, &q, NULL, NULL, 1);
    wt_sim_set_state(b, &q, NULL, NULL, 1);
    const double x = 20.0 * q * 1000 / (2 * M_PI);
    double sum = 0, sum2 = 0;
    const int N = 5000;
    for (int k = 0; k < N; ++k) {
        wt_sim_step_period(a);
        wt_sim_step_period(b);
        wt_sim_sensors sa, sb;
        wt_sim_read(a, &sa);
        wt_sim_read(b, &sb);
        assert_true(sa.counts[0] == sb.counts[0]);
        const double e = (double)sa.counts[0] - x;
        sum += e;
        sum2 += e * e;
    }
    const double mean = sum / N, sd = sqrt(sum2 / N - mean * mean);
    /* floor(x + n) − x has mean −0.5 + O(e^{-σ²}) and variance σ² + 1/12 */
    print_message("encoder noise: mean %.3f (want -0.5), sd %.3f (want %.3f)\n", mean, sd, sqrt(4 + 1.0 / 12));
    assert_true(fabs(mean + 0.5) < 0.15);
    assert_true(fabs(sd - sqrt(4 + 1.0 / 12)) < 0.1);
    wt_sim_destroy(a);
    wt_sim_destroy(b);
}

/* ------------------------------------------------------------------ contact */

static int parabola(double x, double y, void *user, double *f, double g[2])
{
    const double *p = user; /* y0, a: f = y − y0 − a x², material below */
    *f = y - p[0] - p[1] * x * x;
    g[0] = -2 * p[1] * x;
    g[1] = 1;
    return 0;
}

static void identity(double T[16])
{
    memset(T, 0, 16 * sizeof T[0]);
    T[0] = T[5] = T[10] = T[15] = 1;
}

/* Settle for `periods` and return the sensor frame. */
static wt_sim_sensors settle(wt_sim *s, int periods)
{
    for (int k = 0; k < periods; ++k) assert_int_equal(wt_sim_step_period(s), 0);
    wt_sim_sensors se;
    wt_sim_read(s, &se);
    return se;
}

/* A tool pressed with a known force reads it within 2 % at rest:
 *  (a) pp_gantry resting on a floor under its own weight (motors shorted at
 *      rest carry no current): F = (m1 + m2 + torch + payload)·g;
 *  (b) the same on the vertex of a parabolic valley (the curve code path);
 *  (c) the x axis pressed against a wall by its motor, gravity off: at rest
 *      i = u/R, F = gear·kM·u/R.
 * Friction is off: Coulomb stiction makes a static force indeterminate by up
 * to ±τc (4 N here), which is physics, not sensor error. The penetration is
 * F/k within 2 % (the ERP/CFM mapping of the stiffness). */
static void test_contact_force(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("pp_gantry", &d);
    const wt_robot *r = &d.robot;
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.friction_on = 0;
    const double g = fabs(r->gravity_m_s2[1]);
    const double m_tot = (double)r->j[0].link.mass_kg + r->j[1].link.mass_kg + r->torch.mass_kg + r->payload.mass_kg;
    const double y_floor = 0.3;
    for (int variant = 0; variant < 2; ++variant) {
        wt_sim *s = make_sim(&d, &c);
        wt_sim_workpiece w;
        memset(&w, 0, sizeof w);
        identity(w.pose);
        static double par[2];
        if (variant == 0) {
            /* plane z' = 0 with z' = world +y: rotate the frame about x by −90° */
            w.kind = WT_SIM_WP_PLANE;
            w.pose[5] = 0; w.pose[6] = 1; w.pose[9] = -1; w.pose[10] = 0;
            w.pose[7] = y_floor;
        } else {
            par[0] = y_floor;
            par[1] = 2.0;
            w.kind = WT_SIM_WP_CURVE;
            w.curve = parabola;
            w.user = par;
        }
        assert_int_equal(wt_sim_set_workpiece(s, &w), 0);
        const double q0[2] = { y_floor + c.tip_radius_m + 1e-4, 0 };
        assert_int_equal(wt_sim_set_state(s, q0, NULL, NULL, 2), 0);
        const wt_sim_sensors se = settle(s, 500);
        const wt_sim_truth t = truth(s);
        const double F = m_tot * g;
        print_message("contact %s: N %.4f N vs m·g %.4f N, depth %.4g vs F/k %.4g m\n", variant ? "curve" : "plane",
                      se.normal_force_N, F, t.contact_depth_m, F / c.contact_k_N_per_m);
        assert_true(se.in_contact);
        assert_true(fabs(se.normal_force_N - F) < 0.02 * F);
        assert_true(fabs(se.force_N[1] - F) < 0.02 * F); /* pushes the tool up */
        assert_true(fabs(t.contact_depth_m - F / c.contact_k_N_per_m) < 0.02 * F / c.contact_k_N_per_m);
        assert_true(fabs(t.qd[0]) < 1e-6);
        /* disturbance: a heavier payload weighs more */
        wt_inertial pl = r->payload;
        pl.mass_kg += 1.5f;
        assert_int_equal(wt_sim_set_payload(s, &pl), 0);
        const wt_sim_sensors se2 = settle(s, 500);
        const double F2 = (m_tot + 1.5) * g;
        assert_true(fabs(se2.normal_force_N - F2) < 0.02 * F2);
        /* disturbance: the workpiece moves 1 cm down — the tool follows it */
        const double before = truth(s).q[0];
        const double off[3] = { 0, -0.01, 0 };
        assert_int_equal(wt_sim_offset_workpiece(s, off), 0);
        const wt_sim_sensors se3 = settle(s, 1000);
        assert_true(fabs(truth(s).q[0] - (before - 0.01)) < 1e-4);
        assert_true(fabs(se3.normal_force_N - F2) < 0.02 * F2);
        wt_sim_destroy(s);
    }
    /* (c) the motor presses the x axis against a wall at x = 0.1 (material x > 0.1) */
    c.gravity_on = 0;
    wt_sim *s = make_sim(&d, &c);
    wt_sim_workpiece w;
    memset(&w, 0, sizeof w);
    identity(w.pose);
    w.kind = WT_SIM_WP_PLANE; /* frame z' = world −x: rotate about y by −90° */
    w.pose[0] = 0; w.pose[2] = -1; w.pose[8] = 1; w.pose[10] = 0;
    w.pose[3] = 0.1;
    assert_int_equal(wt_sim_set_workpiece(s, &w), 0);
    const double q0[2] = { 0.4, 0.1 - c.tip_radius_m - 1e-4 };
    assert_int_equal(wt_sim_set_state(s, q0, NULL, NULL, 2), 0);
    const wt_motor *m = &r->j[1].motor;
    const double u[2] = { 0, 0.5 };
    wt_sim_set_voltages(s, u, 2);
    const wt_sim_sensors se = settle(s, 1000);
    const double F = (double)m->gear * m->kM_Nm_per_A * u[1] / m->R_ohm;
    print_message("contact motor press: N %.4f N vs gear·kM·u/R %.4f N, i %.5f A\n", se.normal_force_N, F,
                  se.current_A[1]);
    assert_true(fabs(se.normal_force_N - F) < 0.02 * F);
    assert_true(fabs(se.force_N[0] + F) < 0.02 * F); /* the wall pushes back along −x */
    assert_true(fabs(se.force_tcp_N[0] * se.force_tcp_N[0] + se.force_tcp_N[1] * se.force_tcp_N[1] +
                     se.force_tcp_N[2] * se.force_tcp_N[2] - F * F) < 0.04 * F * F);
    wt_sim_destroy(s);
}

static int circle(double x, double y, void *user, double *f, double gr[2])
{
    const double R = *(const double *)user;
    *f = x * x + y * y - R * R;
    gr[0] = 2 * x;
    gr[1] = 2 * y;
    return 0;
}

/* Distances to each workpiece kind against the analytic values, with a
 * rotated, offset workpiece frame. Seed 31. */
static void test_workpiece_geometry(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_sim *s = make_sim(&d, NULL);
    double p[3] = { 0, 0, 0 }, dist, n[3], cl[3];
    assert_int_equal(wt_sim_workpiece_distance(s, p, &dist, n, cl), -EINVAL); /* none yet */
    /* frame: rotation about z by 30°, origin (0.1, 0.2, 0.3) */
    const double a = M_PI / 6, ca = cos(a), sa = sin(a);
    wt_sim_workpiece w;
    memset(&w, 0, sizeof w);
    const double T[16] = { ca, -sa, 0, 0.1, sa, ca, 0, 0.2, 0, 0, 1, 0.3, 0, 0, 0, 1 };
    memcpy(w.pose, T, sizeof T);
    wt_rng g;
    wt_rng_seed(&g, 31);
    static double circ_r = 0.25;
    for (int kind = 0; kind < 3; ++kind) {
        w.kind = kind == 0 ? WT_SIM_WP_PLANE : kind == 1 ? WT_SIM_WP_CYLINDER : WT_SIM_WP_CURVE;
        w.radius_m = 0.25;
        /* kind 2: a circle of radius 0.25 as f = x² + y² − R², the cylinder's surface */
        w.curve = kind == 2 ? circle : NULL;
        w.user = &circ_r;
        assert_int_equal(wt_sim_set_workpiece(s, &w), 0);
        for (int k = 0; k < 200; ++k) {
            const double lx = wt_rng_uniform(&g, -0.5, 0.5), ly = wt_rng_uniform(&g, -0.5, 0.5),
                         lz = wt_rng_uniform(&g, -0.5, 0.5);
            if (kind > 0 && hypot(lx, ly) < 0.05) continue;
            for (int i = 0; i < 3; ++i) p[i] = T[4 * i] * lx + T[4 * i + 1] * ly + T[4 * i + 2] * lz + T[4 * i + 3];
            assert_int_equal(wt_sim_workpiece_distance(s, p, &dist, n, cl), 0);
            double want, nl[3];
            if (kind == 0) {
                want = lz;
                nl[0] = 0; nl[1] = 0; nl[2] = 1;
            } else {
                const double rr = hypot(lx, ly);
                want = rr - 0.25;
                nl[0] = lx / rr; nl[1] = ly / rr; nl[2] = 0;
            }
            if (fabs(dist - want) > 1e-9) fail_msg("kind %d: distance %.12g, want %.12g", kind, dist, want);
            for (int i = 0; i < 3; ++i) {
                const double nw = T[4 * i] * nl[0] + T[4 * i + 1] * nl[1] + T[4 * i + 2] * nl[2];
                assert_true(fabs(n[i] - nw) < 1e-9);
                /* p = closest + dist·n */
                assert_true(fabs(cl[i] + dist * n[i] - p[i]) < 1e-9);
            }
        }
    }
    wt_sim_destroy(s);
}

static int failing_curve(double x, double y, void *user, double *f, double g[2])
{
    (void)x; (void)y; (void)user; (void)g;
    *f = NAN;
    return 0;
}

/* ------------------------------------------------------------------ determinism */

static void drive(wt_sim *s, int n, uint64_t seed, int periods, int tweak)
{
    wt_rng g;
    wt_rng_seed(&g, seed);
    for (int k = 0; k < periods; ++k) {
        double u[WT_MAX_JOINTS];
        for (int i = 0; i < n; ++i) u[i] = wt_rng_uniform(&g, -20, 20);
        if (tweak && k == periods / 2) u[0] += 1e-9;
        wt_sim_set_voltages(s, u, n);
        assert_int_equal(wt_sim_step_period(s), 0);
    }
}

/* Two lockstep runs with the same inputs (noise, contact and all) give
 * identical state bytes and sensor frames; a 1e-9 V change gives different
 * bytes (so the comparison can fail). Seed 4242. */
static void test_lockstep_repeatable(void **state)
{
    (void)state;
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        wt_sim_config c;
        wt_sim_config_default(&c);
        c.encoder_noise_counts = 0.7;
        wt_sim *s[3];
        for (int k = 0; k < 3; ++k) {
            s[k] = make_sim(&d, &c);
            drive(s[k], d.robot.n, 4242, 300, k == 2);
        }
        unsigned char b[3][4096];
        size_t len[3];
        for (int k = 0; k < 3; ++k) {
            len[k] = wt_sim_state_bytes(s[k], NULL, 0);
            assert_true(len[k] > 0 && len[k] <= sizeof b[k]);
            assert_int_equal(wt_sim_state_bytes(s[k], b[k], sizeof b[k]), len[k]);
        }
        assert_true(len[0] == len[1] && memcmp(b[0], b[1], len[0]) == 0);
        assert_true(memcmp(b[0], b[2], len[0]) != 0);
        wt_sim_sensors f0, f1;
        wt_sim_read(s[0], &f0);
        wt_sim_read(s[1], &f1);
        assert_true(memcmp(&f0, &f1, sizeof f0) == 0);
        for (int k = 0; k < 3; ++k) wt_sim_destroy(s[k]);
    }
}

/* ------------------------------------------------------------------ behaviour */

/* The end-effector body on a fixed joint (merge_end_effector = 0) moves
 * like the torch and payload merged into link n (the default): same
 * accelerations for the same random states and forces (after 5 ms, when the
 * fixed joint's stabilisation transient from the state reset has decayed:
 * ERP 0.2 per step → 0.8⁵⁰ ≈ 1e-5). Tolerance 1e-4 of the largest
 * acceleration: measured <= 1.7e-5 (rtt). The difference is the separate
 * body's O(h) discretisation error (ODE enforces the fixed joint at velocity
 * level on the step's starting geometry), not a model difference: for rtt
 * it halves with the step (1.66e-5, 8.3e-6 at h = 100, 50 µs; ratio within
 * [1.8, 2.2]), while the merged body is the rigid assembly's exact
 * Newton–Euler body at any step. Seed 808. */
static double ee_body_vs_merged(const char *name, double h)
{
    wt_rng g;
    wt_rng_seed(&g, 808);
    wt_robot_desc d;
    wt_test_preset(name, &d);
    const wt_robot *r = &d.robot;
    const int n = r->n;
    wt_sim_config c;
    wt_sim_config_default(&c);
    assert_int_equal(c.merge_end_effector, 1);
    c.friction_on = 0;
    c.motors_on = 0;
    c.dt_s = h;
    c.merge_end_effector = 0;
    wt_sim *a = make_sim(&d, &c);
    c.merge_end_effector = 1;
    wt_sim *b = make_sim(&d, &c);
    const long settle = lround(5e-3 / h);
    double worst = 0;
    for (int k = 0; k < 20; ++k) {
        double q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], tau[WT_MAX_JOINTS];
        for (int i = 0; i < n; ++i) {
            double lo = r->j[i].q_min, hi = r->j[i].q_max;
            if (hi - lo > 2 * M_PI) { lo = -M_PI; hi = M_PI; }
            const double mg = 0.1 * (hi - lo);
            q[i] = wt_rng_uniform(&g, lo + mg, hi - mg);
            qd[i] = wt_rng_uniform(&g, -0.3, 0.3) * r->j[i].qd_max;
            tau[i] = wt_rng_uniform(&g, -10, 10);
        }
        double qdd[2][WT_MAX_JOINTS], amax = 0;
        wt_sim *ss[2] = { a, b };
        for (int v = 0; v < 2; ++v) {
            assert_int_equal(wt_sim_set_state(ss[v], q, qd, NULL, n), 0);
            assert_int_equal(wt_sim_set_joint_force(ss[v], tau, n), 0);
            assert_int_equal(wt_sim_step(ss[v], settle + 1), 0);
            const wt_sim_truth t = truth(ss[v]);
            for (int i = 0; i < n; ++i) qdd[v][i] = t.qdd[i], amax = fmax(amax, fabs(t.qdd[i]));
        }
        for (int i = 0; i < n; ++i) worst = fmax(worst, fabs(qdd[0][i] - qdd[1][i]) / amax);
    }
    wt_sim_destroy(a);
    wt_sim_destroy(b);
    return worst;
}

static void test_end_effector_body_is_merged(void **state)
{
    (void)state;
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        const double worst = ee_body_vs_merged(wt_robot_preset_names[p], 1e-4);
        print_message("%s: end-effector body vs merged: max rel Δq̈ %.3g\n", wt_robot_preset_names[p], worst);
        assert_true(worst < 1e-4);
    }
    const double e1 = ee_body_vs_merged("rtt", 1e-4), e2 = ee_body_vs_merged("rtt", 5e-5);
    print_message("rtt: body vs merged %.3g at 100 µs, %.3g at 50 µs (ratio %.3f)\n", e1, e2, e1 / e2);
    assert_true(e1 / e2 > 1.8 && e1 / e2 < 2.2);
}

/* The cylindrical base (cfg.cylindrical_base, the default): rtt's and
 * rp_helix's revolute joint 1 and coaxial prismatic joint 2 are one ODE
 * piston and link 1 has no body of its own (its axial inertia is in link 2's
 * body, its weight's moment a joint torque). rtt-tilt (wt_test_tilted_rtt)
 * has the column axis horizontal and the column's COM 0.1 m off it, so that
 * moment is large.
 * With everything on (motors, friction, rotors) and the arm driven by
 * sinusoidal voltages for 1 s, the folded model and the one with a body per
 * link (hinge + slider) give the same joint trajectories: the difference is
 * the two discretisations' O(h) constraint error and roundoff, measured
 * <= 4.0e-10 rad | m (rtt-tilt; 5.7e-12 rtt). Tolerance 1e-7: 25× below
 * what the 4096-count encoders resolve at the joint (2.4e-6 m on the 10 mm
 * lead screws, 2.6e-5 rad on the 60:1 column), so no sensor could tell the
 * two apart. The test also sees the structure: one body fewer, the flag
 * set only where the axes are coaxial, and not for rr_planar/pp_gantry/ur5.
 * Seed-free: deterministic voltages. */
static void test_cylindrical_base_equivalent(void **state)
{
    (void)state;
    const char *names[] = { "rtt", "rp_helix", "rtt-tilt", "rr_planar", "pp_gantry", "ur5" };
    for (size_t p = 0; p < sizeof names / sizeof names[0]; ++p) {
        wt_robot_desc d;
        if (!strcmp(names[p], "rtt-tilt"))
            wt_test_tilted_rtt(&d);
        else
            wt_test_preset(names[p], &d);
        const int n = d.robot.n;
        const int coaxial = p < 3;
        wt_sim_config c;
        wt_sim_config_default(&c);
        assert_int_equal(c.cylindrical_base, 1);
        c.brakes_engaged_at_start = 0;
        wt_sim *s[2];
        wt_sim_stats st[2];
        for (int v = 0; v < 2; ++v) {
            c.cylindrical_base = 1 - v;
            s[v] = make_sim(&d, &c);
            wt_sim_get_stats(s[v], &st[v]);
        }
        assert_int_equal(st[0].cylindrical_base, coaxial);
        assert_int_equal(st[1].cylindrical_base, 0);
        assert_int_equal(st[1].ode_bodies, n);
        assert_int_equal(st[0].ode_bodies, n - coaxial);
        if (!coaxial) {
            wt_sim_destroy(s[0]);
            wt_sim_destroy(s[1]);
            continue;
        }
        double worst = 0, span = 0, q0[WT_MAX_JOINTS];
        wt_sim_truth t0 = truth(s[0]);
        for (int i = 0; i < n; ++i) q0[i] = t0.q[i];
        for (int k = 0; k < 1000; ++k) {
            double u[WT_MAX_JOINTS];
            for (int i = 0; i < n; ++i)
                u[i] = 0.08 * d.robot.j[i].motor.supply_V * sin(2 * M_PI * 1.5 * k * 1e-3 + 1.3 * i);
            wt_sim_truth t[2];
            for (int v = 0; v < 2; ++v) {
                assert_int_equal(wt_sim_set_voltages(s[v], u, n), 0);
                assert_int_equal(wt_sim_step_period(s[v]), 0);
                t[v] = truth(s[v]);
            }
            for (int i = 0; i < n; ++i) {
                worst = fmax(worst, fabs(t[0].q[i] - t[1].q[i]));
                span = fmax(span, fabs(t[0].q[i] - q0[i]));
            }
        }
        print_message("%s: cylindrical base vs a body per link: max |Δq| %.3g over 1 s (motion up to %.3g)\n",
                      names[p], worst, span);
        assert_true(span > 0.01); /* it really moved */
        assert_true(worst < 1e-7);
        wt_sim_destroy(s[0]);
        wt_sim_destroy(s[1]);
    }
}

/* Energy with the cylindrical base: rtt-tilt (column axis horizontal, its
 * COM off the axis) swinging freely under gravity about joint 1, motors and
 * friction off, the two slides held by their brakes (a sticking row does no
 * work; free, the radial arm would slide onto a stop). The truth's energy
 * counts link 1's kinetic energy through link 2's body and its potential
 * energy separately (sim.h): total drift < 0.5 % of the peak kinetic energy
 * over 5 s, as for rr_planar. */
static void test_cylindrical_base_energy(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_tilted_rtt(&d);
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.friction_on = 0;
    c.motors_on = 0;
    c.brakes_engaged_at_start = 0;
    wt_sim *s = make_sim(&d, &c);
    const double q0[3] = { 1.2, 0.5, 0.6 };
    assert_int_equal(wt_sim_set_state(s, q0, NULL, NULL, 3), 0);
    assert_int_equal(wt_sim_set_brakes(s, 6u), 0);
    wt_sim_truth t = truth(s);
    const double E0 = t.kinetic_J + t.potential_J;
    double dev = 0, kmax = 0;
    uint64_t stops = 0;
    for (int k = 0; k < 5000; ++k) {
        assert_int_equal(wt_sim_step_period(s), 0);
        t = truth(s);
        dev = fmax(dev, fabs(t.kinetic_J + t.potential_J - E0));
        kmax = fmax(kmax, t.kinetic_J);
        wt_sim_stats st;
        wt_sim_get_stats(s, &st);
        stops = st.stop_steps;
        if (stops) break;
    }
    print_message("rtt-tilt energy: max |E − E0| %.4g J over %.2f s, peak kinetic %.4g J (%.3g %%)\n", dev, t.t_s,
                  kmax, 100 * dev / kmax);
    assert_true(stops == 0);
    assert_true(kmax > 1.0);
    assert_true(dev < 0.005 * kmax);
    wt_sim_destroy(s);
}

/* Coulomb friction on one free joint (the motor robot, motor open):
 * a force below τc leaves it at rest (stiction, no creep); above τc it
 * accelerates at (τ − τc − kv·q̇)/J; coasting, it decelerates at
 * (τc + kv·q̇)/J, stops and stays stopped (friction never reverses it).
 * Tolerance 1e-3 relative on accelerations: forward difference over one
 * 0.1 ms step of a smooth motion. */
static void test_coulomb_friction(void **state)
{
    (void)state;
    wt_robot_desc d;
    parse_robot(k_motor_robot, &d);
    const wt_joint *j = &d.robot.j[0];
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.motors_on = 0;
    wt_sim *s = make_sim(&d, &c);
    const double tc = j->motor.coulomb, kv = j->motor.kv;
    const double cx = j->link.com_m[0];
    const double J = j->link.inertia_kg_m2[2] + j->link.mass_kg * cx * cx +
                     (double)j->motor.gear * j->motor.gear * j->motor.rotor_inertia_kg_m2;
    double tau = 0.9 * tc;
    wt_sim_set_joint_force(s, &tau, 1);
    for (int k = 0; k < 1000; ++k) assert_int_equal(wt_sim_step_period(s), 0);
    wt_sim_truth t = truth(s);
    assert_true(fabs(t.q[0]) < 1e-12 && fabs(t.qd[0]) < 1e-9);
    tau = 1.1 * tc;
    wt_sim_set_joint_force(s, &tau, 1);
    assert_int_equal(wt_sim_step(s, 200), 0);
    t = truth(s);
    const double a_want = (tau - tc - kv * t.qd[0]) / J;
    print_message("coulomb: breakaway q̈ %.6g vs %.6g rad/s²\n", t.qdd[0], a_want);
    assert_true(t.qd[0] > 0 && fabs(t.qdd[0] - a_want) < 1e-3 * a_want);
    tau = 0;
    wt_sim_set_joint_force(s, &tau, 1);
    const double v0 = t.qd[0];
    assert_int_equal(wt_sim_step(s, 1), 0);
    t = truth(s);
    const double d_want = -(tc + kv * t.qd[0]) / J;
    assert_true(fabs(t.qdd[0] - d_want) < 1e-3 * fabs(d_want));
    for (int k = 0; k < 100; ++k) assert_int_equal(wt_sim_step_period(s), 0); /* v0/|a| ≈ 8 ms to stop */
    t = truth(s);
    print_message("coulomb: coasting from %.4g rad/s stopped at q = %.6g, q̇ = %.3g\n", v0, t.q[0], t.qd[0]);
    assert_true(fabs(t.qd[0]) < 1e-9);
    const double q_stop = t.q[0];
    for (int k = 0; k < 500; ++k) assert_int_equal(wt_sim_step_period(s), 0);
    assert_true(fabs(truth(s).q[0] - q_stop) < 1e-12);
    wt_sim_destroy(s);
}

/* Sliding joints get their Coulomb friction as the force −τc·sign(q̇)
 * instead of the LCP row, with the step redone whenever a joint reverses
 * (sim.h). That is the same LCP solution, so trajectories agree with the
 * always-row solver to roundoff: 1e-9 rad | m after 2 s of reversing
 * voltages (measured <= 2.5e-14: damped systems keep roundoff small). This
 * test found a real bug: the slip test read the row's force along the
 * joint axis of the end of the step, which on a wrist had turned enough to
 * hide a saturated row.
 * Seed 99 for the voltage phases. */
static void test_sliding_friction_shortcut_exact(void **state)
{
    (void)state;
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const int n = d.robot.n;
        wt_sim_config c;
        wt_sim_config_default(&c);
        wt_sim *a = make_sim(&d, &c);
        c.coulomb_rows_always = 1;
        wt_sim *b = make_sim(&d, &c);
        wt_rng g;
        wt_rng_seed(&g, 99);
        double ph[WT_MAX_JOINTS];
        for (int i = 0; i < n; ++i) ph[i] = wt_rng_uniform(&g, 0, 2 * M_PI);
        double worst = 0;
        for (int k = 0; k < 2000; ++k) {
            double u[WT_MAX_JOINTS];
            for (int i = 0; i < n; ++i) u[i] = 0.08 * d.robot.j[i].motor.supply_V * sin(2 * M_PI * 1.5 * k * 1e-3 + ph[i]);
            wt_sim_set_voltages(a, u, n);
            wt_sim_set_voltages(b, u, n);
            assert_int_equal(wt_sim_step_period(a), 0);
            assert_int_equal(wt_sim_step_period(b), 0);
            const wt_sim_truth ta = truth(a), tb = truth(b);
            for (int i = 0; i < n; ++i) worst = fmax(worst, fabs(ta.q[i] - tb.q[i]));
        }
        wt_sim_stats st;
        wt_sim_get_stats(a, &st);
        print_message("%s: sliding-friction shortcut vs LCP row every step: max |Δq| %.3g, %llu steps redone\n", d.name,
                      worst, (unsigned long long)st.redone_steps);
        assert_true(worst < 1e-9);
        assert_true(st.redone_steps > 0); /* the reversal path was exercised */
        wt_sim_destroy(a);
        wt_sim_destroy(b);
    }
}

/* Stiction: rtt's radial arm S3 with its column spinning stays where it is
 * (the centrifugal pull, ~1.3 N, is below τc = 4 N) — the stick anchor keeps
 * ODE's O(h) geometric drift of a slider in a rotating parent from creeping.
 * Without friction it does move outwards. Stops: a joint driven into its
 * limit stays there. */
static void test_stiction_and_stops(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    for (int fr = 1; fr >= 0; --fr) {
        wt_sim_config c;
        wt_sim_config_default(&c);
        c.friction_on = fr;
        wt_sim *s = make_sim(&d, &c);
        const double q0[3] = { 0, 0.4, 0.6 };
        const double qd0[3] = { 0.7, 0, 0 };
        assert_int_equal(wt_sim_set_state(s, q0, qd0, NULL, 3), 0);
        const double u[3] = { 5.1, 0, 0 }; /* about the voltage that keeps 0.7 rad/s */
        wt_sim_set_voltages(s, u, 3);
        for (int k = 0; k < 500; ++k) assert_int_equal(wt_sim_step_period(s), 0);
        const wt_sim_truth t = truth(s);
        print_message("rtt S3 after 0.5 s spinning at %.3f rad/s, friction %d: Δq3 = %.3g m\n", t.qd[0], fr,
                      t.q[2] - q0[2]);
        if (fr)
            assert_true(fabs(t.q[2] - q0[2]) < 1e-7);
        else
            assert_true(t.q[2] - q0[2] > 1e-6);
        wt_sim_destroy(s);
    }
    /* stops */
    wt_robot_desc rr;
    wt_test_preset("rr_planar", &rr);
    wt_sim *s = make_sim(&rr, NULL);
    const double q0[2] = { 0, 2.7 };
    wt_sim_set_state(s, q0, NULL, NULL, 2);
    const double u[2] = { 0, 24 };
    wt_sim_set_voltages(s, u, 2);
    for (int k = 0; k < 1000; ++k) assert_int_equal(wt_sim_step_period(s), 0);
    wt_sim_stats st;
    wt_sim_get_stats(s, &st);
    const wt_sim_truth t = truth(s);
    print_message("rr_planar q2 driven into its 2.8 rad stop: q2 = %.6f, qd2 = %.3g\n", t.q[1], t.qd[1]);
    assert_true(st.stop_steps > 0);
    assert_true(t.q[1] < 2.8 + 1e-3 && t.q[1] > 2.79);
    assert_true(fabs(t.qd[1]) < 1e-3);
    /* a prismatic joint falling onto its stop with friction on (the stop and
     * the Coulomb row are both rigid rows on that axis): pp_gantry's y axis,
     * motors open, drops from 0.05 m onto q_min = 0 and rests there */
    wt_robot_desc pp;
    wt_test_preset("pp_gantry", &pp);
    wt_sim_config cp;
    wt_sim_config_default(&cp);
    cp.motors_on = 0;
    wt_sim *g = make_sim(&pp, &cp);
    const double qp[2] = { 0.05, 0 };
    wt_sim_set_state(g, qp, NULL, NULL, 2);
    for (int k = 0; k < 1000; ++k) assert_int_equal(wt_sim_step_period(g), 0);
    const wt_sim_truth tg = truth(g);
    print_message("pp_gantry y dropped onto its stop: q1 = %.3g m, qd1 = %.3g m/s\n", tg.q[0], tg.qd[0]);
    assert_true(tg.q[0] > -1e-3 && tg.q[0] <= 1e-9 && fabs(tg.qd[0]) < 1e-6);
    wt_sim_destroy(g);
    /* a prismatic joint driven into its stop by its motor (the slider's
     * limit row is the stop and the LMotor takes over the rotor/motor row
     * while it is there): pp_gantry's x at 5 V from 0.49 m onto q_max =
     * 0.5 m (0.066 m/s no-load) rests on it, and the current settles to
     * the locked-rotor u/R */
    wt_sim *x = make_sim(&pp, NULL);
    const double qx[2] = { 0.4, 0.49 }, ux[2] = { 1.2, 5 };
    wt_sim_set_state(x, qx, NULL, NULL, 2);
    wt_sim_set_voltages(x, ux, 2);
    for (int k = 0; k < 300; ++k) assert_int_equal(wt_sim_step_period(x), 0);
    const wt_sim_truth tx = truth(x);
    const double iu = 5 / (double)pp.robot.j[1].motor.R_ohm;
    print_message("pp_gantry x driven onto its 0.5 m stop at 5 V: q2 = %.6f m, qd2 = %.3g m/s, i %.5f A (u/R %.5f)\n",
                  tx.q[1], tx.qd[1], tx.i_A[1], iu);
    assert_true(tx.q[1] > 0.5 - 1e-4 && tx.q[1] < 0.5 + 1e-3 && fabs(tx.qd[1]) < 1e-6);
    assert_true(fabs(tx.i_A[1] - iu) < 1e-3 * iu);
    wt_sim_destroy(x);
    /* a wide-range revolute joint (rp_helix, ±4π) unwraps past ±π */
    wt_robot_desc rp;
    wt_test_preset("rp_helix", &rp);
    wt_sim *h = make_sim(&rp, NULL);
    const double uh[2] = { 10, 0 };
    wt_sim_set_voltages(h, uh, 2);
    for (int k = 0; k < 3000; ++k) assert_int_equal(wt_sim_step_period(h), 0);
    const wt_sim_truth th = truth(h);
    print_message("rp_helix after 3 s at 10 V: q1 = %.4f rad\n", th.q[0]);
    assert_true(th.q[0] > M_PI);
    wt_sim_sensors se;
    wt_sim_read(h, &se);
    assert_true(se.counts[0] == expect_counts(&rp.robot.j[0], th.q[0]));
    wt_sim_destroy(h);
    wt_sim_destroy(s);
}

/* Encoder dropout: masked counts freeze (flagged) while the joint moves;
 * with frames_stop the whole frame freezes (seq too) and is marked stale;
 * mask 0 restores live frames. */
static void test_encoder_dropout(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rr_planar", &d);
    wt_sim *s = make_sim(&d, NULL);
    const double u[2] = { 10, -10 };
    wt_sim_set_voltages(s, u, 2);
    wt_sim_sensors a, b;
    settle(s, 10);
    wt_sim_read(s, &a);
    assert_int_equal(a.seq, 10);
    assert_int_equal(wt_sim_set_encoder_dropout(s, 1u, 0), 0);
    b = settle(s, 50);
    assert_int_equal(b.seq, 60);
    assert_true(b.counts[0] == a.counts[0]);
    assert_true(b.counts[1] != a.counts[1]);
    assert_true(b.dropout_mask == 1u && !b.stale);
    assert_true(b.counts[0] != expect_counts(&d.robot.j[0], truth(s).q[0])); /* it did move */
    assert_int_equal(wt_sim_set_encoder_dropout(s, 3u, 1), 0);
    wt_sim_sensors c1 = settle(s, 20);
    assert_int_equal(c1.seq, 60);
    assert_true(c1.stale && c1.dropout_mask == 3u);
    assert_true(c1.counts[1] == b.counts[1]);
    assert_int_equal(wt_sim_set_encoder_dropout(s, 0, 0), 0);
    wt_sim_sensors c2 = settle(s, 1);
    assert_int_equal(c2.seq, 61);
    assert_true(!c2.stale && c2.dropout_mask == 0);
    assert_true(c2.counts[0] == expect_counts(&d.robot.j[0], truth(s).q[0]));
    assert_int_equal(wt_sim_set_encoder_dropout(s, 4u, 0), -EINVAL);
    wt_sim_destroy(s);
}

static double mono_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Real-time clock: 30 periods of 2 ms take at least 30·2 ms of wall time
 * (each period ends no earlier than its absolute deadline — a lower bound
 * that holds however loaded the machine is), and the results equal a
 * lockstep run's (the clock only paces). */
static void test_realtime_clock(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rr_planar", &d);
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.period_s = 2e-3;
    wt_sim *lock = make_sim(&d, &c);
    c.clock = WT_SIM_REALTIME;
    wt_sim *rt = make_sim(&d, &c);
    const double t0 = mono_s();
    for (int k = 0; k < 30; ++k) {
        assert_int_equal(wt_sim_step_period(rt), 0);
        assert_int_equal(wt_sim_step_period(lock), 0);
    }
    const double wall = mono_s() - t0;
    print_message("real time: 30 periods of 2 ms in %.4f s wall\n", wall);
    assert_true(wall >= 0.060 - 1e-4);
    unsigned char a[2048], b[2048];
    const size_t la = wt_sim_state_bytes(lock, a, sizeof a), lb = wt_sim_state_bytes(rt, b, sizeof b);
    assert_true(la == lb && memcmp(a, b, la) == 0);
    wt_sim_destroy(lock);
    wt_sim_destroy(rt);
}

/* ------------------------------------------------------------------ bad input */

static void test_bad_input(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_sim *s = NULL;
    char err[256];
    assert_int_equal(wt_sim_create(NULL, NULL, &s, err, sizeof err), -EINVAL);
    assert_int_equal(wt_sim_create(&d, NULL, NULL, err, sizeof err), -EINVAL);
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.dt_s = 0;
    assert_int_equal(wt_sim_create(&d, &c, &s, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "dt_s"));
    assert_null(s);
    wt_sim_config_default(&c);
    c.period_s = 1.05e-3;
    assert_int_equal(wt_sim_create(&d, &c, &s, err, sizeof err), -EINVAL);
    assert_non_null(strstr(err, "whole number"));
    wt_sim_config_default(&c);
    c.contact_k_N_per_m = NAN;
    assert_int_equal(wt_sim_create(&d, &c, &s, err, sizeof err), -EINVAL);
    wt_sim_config_default(&c);
    c.clock = 7;
    assert_int_equal(wt_sim_create(&d, &c, &s, err, sizeof err), -EINVAL);
    wt_robot_desc bad = d;
    bad.robot.n = 0;
    assert_int_equal(wt_sim_create(&bad, NULL, &s, err, sizeof err), -EINVAL);
    bad = d;
    bad.robot.j[1].link.mass_kg = NAN;
    assert_int_equal(wt_sim_create(&bad, NULL, &s, err, sizeof err), -EINVAL);

    s = make_sim(&d, NULL);
    /* voltages: NaN → 0 V and counted; beyond the supply → clipped and counted */
    const double u[3] = { NAN, 1e3, -INFINITY };
    assert_int_equal(wt_sim_set_voltages(s, u, 3), 0);
    assert_int_equal(wt_sim_step_period(s), 0);
    wt_sim_truth t = truth(s);
    assert_true(t.u_V[0] == 0 && t.u_V[1] == d.robot.j[1].motor.supply_V && t.u_V[2] == 0);
    wt_sim_stats st;
    wt_sim_get_stats(s, &st);
    assert_int_equal(st.nan_inputs, 2);
    assert_int_equal(st.clipped_inputs, 1);
    assert_int_equal(wt_sim_set_voltages(s, u, 2), -EINVAL);
    assert_int_equal(wt_sim_set_voltages(s, NULL, 3), -EINVAL);
    assert_int_equal(wt_sim_set_voltages(NULL, u, 3), -EINVAL);
    /* states */
    double q[3] = { 0, 0.4, 0.6 };
    q[1] = NAN;
    assert_int_equal(wt_sim_set_state(s, q, NULL, NULL, 3), -EDOM);
    q[1] = 5.0;
    assert_int_equal(wt_sim_set_state(s, q, NULL, NULL, 3), -ERANGE);
    q[1] = 0.4;
    assert_int_equal(wt_sim_set_state(s, q, NULL, NULL, 2), -EINVAL);
    const double qd_bad[3] = { 0, INFINITY, 0 };
    assert_int_equal(wt_sim_set_state(s, q, qd_bad, NULL, 3), -EDOM);
    assert_int_equal(wt_sim_set_joint_force(s, qd_bad, 3), -EDOM);
    assert_int_equal(wt_sim_step(s, -1), -EINVAL);
    assert_int_equal(wt_sim_step(NULL, 1), -EINVAL);
    assert_int_equal(wt_sim_step_period(NULL), -EINVAL);
    wt_sim_sensors se;
    assert_int_equal(wt_sim_read(NULL, &se), -EINVAL);
    assert_int_equal(wt_sim_read(s, NULL), -EINVAL);
    assert_int_equal(wt_sim_truth_get(s, NULL), -EINVAL);
    /* payload */
    wt_inertial pl = d.robot.payload;
    pl.mass_kg = -1;
    assert_int_equal(wt_sim_set_payload(s, &pl), -ERANGE);
    pl.mass_kg = NAN;
    assert_int_equal(wt_sim_set_payload(s, &pl), -EDOM);
    pl = d.robot.payload;
    pl.inertia_kg_m2[0] = -1;
    assert_int_equal(wt_sim_set_payload(s, &pl), -ERANGE);
    /* workpieces */
    wt_sim_workpiece w;
    memset(&w, 0, sizeof w);
    w.kind = WT_SIM_WP_PLANE;
    identity(w.pose);
    w.pose[0] = 2; /* not a rotation */
    assert_int_equal(wt_sim_set_workpiece(s, &w), -EINVAL);
    identity(w.pose);
    w.pose[3] = NAN;
    assert_int_equal(wt_sim_set_workpiece(s, &w), -EDOM);
    identity(w.pose);
    w.kind = WT_SIM_WP_CYLINDER;
    w.radius_m = 0;
    assert_int_equal(wt_sim_set_workpiece(s, &w), -EINVAL);
    w.kind = WT_SIM_WP_CURVE;
    assert_int_equal(wt_sim_set_workpiece(s, &w), -EINVAL); /* no callback */
    w.kind = 99;
    assert_int_equal(wt_sim_set_workpiece(s, &w), -EINVAL);
    const double off[3] = { 0, 0, 0.1 };
    assert_int_equal(wt_sim_offset_workpiece(s, off), -EINVAL); /* none installed */
    /* a callback that returns NaN: counted, no contact, no crash */
    w.kind = WT_SIM_WP_CURVE;
    w.curve = failing_curve;
    assert_int_equal(wt_sim_set_workpiece(s, &w), 0);
    assert_int_equal(wt_sim_step_period(s), 0);
    wt_sim_get_stats(s, &st);
    assert_true(st.curve_errors == 10);
    const double p[3] = { 0, 0, 0 };
    double dist;
    assert_int_equal(wt_sim_workpiece_distance(s, p, &dist, NULL, NULL), -EDOM);
    assert_int_equal(wt_sim_set_workpiece(s, NULL), 0);
    assert_int_equal(wt_sim_state_bytes(NULL, NULL, 0), 0);
    assert_string_equal(wt_sim_strerror(-EIO), "integration diverged");
    wt_sim_destroy(s);
    wt_sim_destroy(NULL);
}

/* A link with no mass gets WT_SIM_MIN_MASS_KG and still simulates; the
 * initial state is q_home, at rest, zero current. */
static void test_massless_link_and_initial_state(void **state)
{
    (void)state;
    wt_robot_desc d;
    parse_robot("robot light\n"
                "joint revolute\n  dh 0.3 0 0 0\n  limits -3 3\n  home 0.5\n"
                "  motor 1 0.001 0.05 0.05 10\n  supply 24\n  encoder 500\n"
                "joint revolute\n  dh 0.2 0 0 0\n  limits -3 3\n  home -0.2\n  mass 1\n  com -0.1 0 0\n",
                &d);
    wt_sim *s = make_sim(&d, NULL);
    wt_sim_truth t = truth(s);
    assert_true(t.q[0] == 0.5 && t.q[1] == -0.2f);
    assert_true(t.qd[0] == 0 && t.qd[1] == 0 && t.i_A[0] == 0 && t.i_A[1] == 0);
    const double u[2] = { 2, 0 };
    wt_sim_set_voltages(s, u, 2);
    for (int k = 0; k < 100; ++k) assert_int_equal(wt_sim_step_period(s), 0);
    t = truth(s);
    assert_true(isfinite(t.q[0]) && isfinite(t.q[1]) && t.q[0] > 0.5);
    assert_true(t.i_A[1] == 0); /* no motor on joint 2 */
    wt_sim_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_motor_free_revolute),
        cmocka_unit_test(test_motor_current_time_constant),
        cmocka_unit_test(test_motor_free_prismatic),
        cmocka_unit_test(test_motor_integration_order),
        cmocka_unit_test(test_brakes_hold),
        cmocka_unit_test(test_brake_release_falls),
        cmocka_unit_test(test_brake_rating_slips),
        cmocka_unit_test(test_brake_engage_and_api),
        cmocka_unit_test(test_energy_free_swing),
        cmocka_unit_test(test_encoder_quantisation),
        cmocka_unit_test(test_encoder_noise),
        cmocka_unit_test(test_contact_force),
        cmocka_unit_test(test_workpiece_geometry),
        cmocka_unit_test(test_lockstep_repeatable),
        cmocka_unit_test(test_end_effector_body_is_merged),
        cmocka_unit_test(test_cylindrical_base_equivalent),
        cmocka_unit_test(test_cylindrical_base_energy),
        cmocka_unit_test(test_coulomb_friction),
        cmocka_unit_test(test_sliding_friction_shortcut_exact),
        cmocka_unit_test(test_stiction_and_stops),
        cmocka_unit_test(test_encoder_dropout),
        cmocka_unit_test(test_realtime_clock),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_massless_link_and_initial_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
