/* The plant's model errors (host/plantspec.h): spec parsing, the perturbed
 * robot the simulator is built from, and the simulator's stiction
 * (sim.h stiction_ratio) against the rigid-body answer. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plantspec.h"
#include "sim.h"
#include "wt_test.h"

static void parse_ok(const char *spec, wt_plantspec *p)
{
    char err[320];
    if (wt_plantspec_parse(spec, p, err, sizeof err)) fail_msg("'%s': %s", spec, err);
}

static void parse_bad(const char *spec, const char *want)
{
    wt_plantspec p;
    char err[320] = "";
    assert_int_equal(wt_plantspec_parse(spec, &p, err, sizeof err), -1);
    if (!strstr(err, want)) fail_msg("'%s': message '%s' lacks '%s'", spec, err, want);
}

static void test_parse(void **state)
{
    (void)state;
    wt_plantspec p;
    parse_ok("mass=1.3 inertia=0.7 friction=2 stiction=1.5 kt=0.9 payload=3 noise=0.5", &p);
    assert_true(p.any);
    for (int j = 0; j < WT_MAX_JOINTS; ++j) {
        assert_true(p.mass[j] == 1.3 && p.inertia[j] == 0.7 && p.kt[j] == 0.9);
        assert_true(p.coulomb[j] == 2.0 && p.viscous[j] == 2.0);
    }
    assert_true(p.stiction == 1.5 && p.payload_kg == 3.0 && p.noise_counts == 0.5);
    /* friction= then the per-kind factors multiply; per-link lists */
    parse_ok("friction=2 coulomb=1.5,1,1 viscous=0.5 mass=1.3,0.7,1", &p);
    assert_true(p.coulomb[0] == 3.0 && p.coulomb[1] == 2.0 && p.viscous[2] == 1.0);
    assert_true(p.mass[0] == 1.3 && p.mass[1] == 0.7 && p.mass[2] == 1.0);
    assert_int_equal(p.n_per_joint, 3);
    /* the identity is no model error */
    parse_ok("mass=1 kt=1", &p);
    assert_false(p.any);
    parse_bad("mass=1.3 mass=1.2", "given twice");
    parse_bad("weight=2", "unknown key 'weight'");
    parse_bad("mass", "expected KEY=VALUE");
    parse_bad("mass=", "expected KEY=VALUE");
    parse_bad("mass=nan", "mass=nan");
    parse_bad("mass=20", "outside [0.1, 10]");
    parse_bad("stiction=0.5", "outside [1, 10]");
    parse_bad("payload=-1", "kg");
    parse_bad("noise=1e9", "counts");
    parse_bad("kt=0.9,x", "kt=0.9,x");
    parse_bad("", "empty spec");
}

static void test_apply(void **state)
{
    (void)state;
    wt_robot_desc d, out;
    wt_test_preset("ur5", &d);
    wt_plantspec p;
    parse_ok("mass=1.3 inertia=0.7 friction=2 kt=0.9 payload=3", &p);
    char err[320];
    assert_int_equal(wt_plantspec_apply_robot(&p, &d, &out, err, sizeof err), 0);
    for (int j = 0; j < d.robot.n; ++j) {
        const wt_joint *a = &d.robot.j[j], *b = &out.robot.j[j];
        assert_float_equal(b->link.mass_kg, 1.3f * a->link.mass_kg, 1e-6);
        for (int k = 0; k < 6; ++k) assert_float_equal(b->link.inertia_kg_m2[k], 0.7f * a->link.inertia_kg_m2[k], 1e-9);
        assert_float_equal(b->motor.coulomb, 2.0f * a->motor.coulomb, 1e-6);
        assert_float_equal(b->motor.kv, 2.0f * a->motor.kv, 1e-6);
        assert_float_equal(b->motor.kM_Nm_per_A, 0.9f * a->motor.kM_Nm_per_A, 1e-7);
        /* what the issue does not ask to change stays */
        assert_true(b->motor.kw_V_s_per_rad == a->motor.kw_V_s_per_rad && b->motor.R_ohm == a->motor.R_ohm);
        assert_memory_equal(b->link.com_m, a->link.com_m, sizeof a->link.com_m);
    }
    assert_float_equal(out.robot.payload.mass_kg, 3.0f, 0);
    assert_memory_equal(&out.robot.torch, &d.robot.torch, sizeof d.robot.torch);
    /* a per-link list must match the robot */
    parse_ok("mass=1.3,0.7,1", &p);
    assert_int_equal(wt_plantspec_apply_robot(&p, &d, &out, err, sizeof err), -1);
    assert_non_null(strstr(err, "3 values"));
    wt_sim_config c;
    wt_sim_config_default(&c);
    assert_true(c.stiction_ratio == 1.0);
    parse_ok("stiction=2 noise=0.3", &p);
    wt_plantspec_apply_sim(&p, &c);
    assert_true(c.stiction_ratio == 2.0 && c.encoder_noise_counts == 0.3);
}

/* One revolute joint about the vertical (gravity has no moment), J = 0.5
 * kg·m² about the axis, Coulomb τc = 2 N·m, no viscous friction, no motor
 * circuit: a constant joint torque τ. The rigid-body answer: at rest while
 * |τ| <= R·τc (stiction), else q̈ = (τ − τc)/J once it slides. */
static const char *k_one =
    "robot one\ngravity 0 0 -9.81\ntask x y z\n"
    "joint revolute j1\n  dh 0.5 0 0 0\n  limits -100 100\n  vel_max 100\n  mass 2\n  com -0.25 0 0\n"
    "  inertia 0.2 0.2 0.375 0 0 0\n  motor 1 0 0.1 0.1 1\n  friction 0 2\n  supply 48\n  encoder 4096\n";

static double slide_accel(double ratio, double tau, double *q_after)
{
    wt_robot_desc d;
    char err[512];
    if (wt_robotfile_parse(k_one, "one", &d, err, sizeof err)) fail_msg("%s", err);
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.motors_on = 0;
    c.brakes_engaged_at_start = 0;
    c.stiction_ratio = ratio;
    wt_sim *s = NULL;
    if (wt_sim_create(&d, &c, &s, err, sizeof err)) fail_msg("%s", err);
    const double q0[1] = { 0 };
    assert_int_equal(wt_sim_set_state(s, q0, NULL, NULL, 1), 0);
    const double t[1] = { tau };
    assert_int_equal(wt_sim_set_joint_force(s, t, 1), 0);
    assert_int_equal(wt_sim_step(s, 2000), 0); /* 0.2 s */
    wt_sim_truth tr;
    assert_int_equal(wt_sim_truth_get(s, &tr), 0);
    *q_after = tr.q[0];
    const double a = tr.qd[0] / tr.t_s;
    wt_sim_destroy(s);
    return a;
}

static void test_sim_stiction(void **state)
{
    (void)state;
    const double J = 0.375 + 2 * 0.25 * 0.25; /* Izz + m r² = 0.5 kg·m² */
    double q;
    /* Coulomb only (ratio 1): 2.5 N·m slides at (2.5 − 2)/J */
    double a = slide_accel(1.0, 2.5, &q);
    assert_float_equal(a, 0.5 / J, 2e-3 * 0.5 / J);
    /* stiction 1.5: 2.5 N·m (< 3 N·m) holds it */
    a = slide_accel(1.5, 2.5, &q);
    assert_true(fabs(q) < 1e-9 && fabs(a) < 1e-6);
    /* 3.5 N·m breaks it away; then only Coulomb resists: (3.5 − 2)/J, not (3.5 − 3)/J */
    a = slide_accel(1.5, 3.5, &q);
    assert_float_equal(a, 1.5 / J, 2e-3 * 1.5 / J);
    print_message("stiction 1.5 x 2 N·m: 2.5 N·m holds, 3.5 N·m slides at %.4f rad/s² (rigid body %.4f)\n", a, 1.5 / J);
    /* a bad ratio is a configuration error */
    wt_robot_desc d;
    char err[512];
    assert_int_equal(wt_robotfile_parse(k_one, "one", &d, err, sizeof err), 0);
    wt_sim_config c;
    wt_sim_config_default(&c);
    c.stiction_ratio = 0.5;
    wt_sim *s = NULL;
    assert_true(wt_sim_create(&d, &c, &s, err, sizeof err) < 0);
    assert_non_null(strstr(err, "stiction_ratio"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_apply),
        cmocka_unit_test(test_sim_stiction),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
