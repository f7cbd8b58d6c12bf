/* Validation of the inertial and drive data a dynamic model relies on, at
 * both layers: the robot-file reader (message at FILE:LINE) and
 * wt_robot_validate (for robots that do not come from a file, e.g. emitted
 * C initialisers). The physical conditions: masses >= 0; the inertia about
 * the COM positive semi-definite with the triangle inequality on its
 * PRINCIPAL moments; no inertia without mass; motors with R, kM, kw, supply
 * > 0, L, friction and rotor inertia >= 0, gear != 0. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "robotfile.h"
#include "wt_linalg.h"
#include "wt_test.h"

#define J1 "joint revolute\n dh 0 0 0 0\n limits -1 1\n"

static void expect_error(const char *text, const char *want)
{
    wt_robot_desc d;
    char err[512] = "";
    if (wt_robotfile_parse(text, "t.robot", &d, err, sizeof err) == 0)
        fail_msg("accepted a bad file; expected an error containing '%s'", want);
    if (!strstr(err, want)) fail_msg("error '%s' lacks '%s'", err, want);
}

static void expect_ok(const char *text)
{
    wt_robot_desc d;
    char err[512] = "";
    if (wt_robotfile_parse(text, "t.robot", &d, err, sizeof err) != 0) fail_msg("rejected a good file: %s", err);
}

static void test_file_inertia(void **state)
{
    (void)state;
    /* PSD but only the leading minors are >= 0: the yz block [[1, 2], [2, 1]]
     * has the eigenvalue −1 */
    expect_error("robot r\n" J1 " mass 1\n inertia 0 1 1 0 0 2\n", "t.robot:6: 'inertia' is not positive semi-definite");
    /* diagonal (1, 1, 0.2) satisfies the triangle inequality, the principal
     * moments (1.9, 0.1, 0.2) do not */
    expect_error("robot r\n" J1 " mass 1\n inertia 1 1 0.2 0.9 0 0\n", "t.robot:6: 'inertia' violates the triangle inequality");
    expect_error("robot r\n" J1 " inertia 0.01 0.01 0.01 0 0 0\n", "t.robot:5: joint 1 has an inertia but no mass");
    expect_error("robot r\ntorch_inertia 0.01 0.01 0.01 0 0 0\n" J1, "t.robot:2: 'torch_inertia' given but torch_mass is 0");
    expect_error("robot r\npayload_mass 1\npayload_inertia 1 1 3 0 0 0\n" J1, "t.robot:3: 'payload_inertia' violates the triangle");
    expect_error("robot r\ntorch_mass 1\ntorch_inertia -1 1 1 0 0 0\n" J1, "t.robot:3: 'torch_inertia' is not positive semi-definite");
    expect_error("robot r\npayload_mass -0.1\n" J1, "t.robot:2: 'payload_mass' is negative");
    expect_error("robot r\n" J1 " mass nan\n", "t.robot:5: 'mass' value 1 is not a finite number");
    /* drives */
    expect_error("robot r\n" J1 " motor 0 0.001 0.1 0.1 10\n supply 48\n", "t.robot:5: motor R_ohm must be positive");
    expect_error("robot r\n" J1 " motor 1 -0.001 0.1 0.1 10\n supply 48\n", "t.robot:5: motor L_H must not be negative");
    expect_error("robot r\n" J1 " motor 1 0.001 0 0.1 10\n supply 48\n", "t.robot:5: motor kM must be positive");
    expect_error("robot r\n" J1 " motor 1 0.001 0.1 -0.1 10\n supply 48\n", "t.robot:5: motor kw must be positive");
    expect_error("robot r\n" J1 " motor 1 0.001 0.1 0.1 0\n supply 48\n", "t.robot:5: motor gear ratio must not be zero");
    expect_error("robot r\n" J1 " rotor_inertia -1e-5\n", "t.robot:5: rotor_inertia must not be negative");
    expect_error("robot r\n" J1 " friction 0.1 -0.2\n", "t.robot:5: friction coefficients must not be negative");
    expect_error("robot r\n" J1 " supply 0\n", "t.robot:5: supply must be positive");
    /* physical ones pass: a point mass, a rod, a rotated box */
    expect_ok("robot r\n" J1 " mass 1\n inertia 0 0 0 0 0 0\n");
    expect_ok("robot r\n" J1 " mass 1\n inertia 0 0.1 0.1 0 0 0\n");
    expect_ok("robot r\n" J1 " mass 1\n inertia 0.55 0.55 1 0.45 0 0\n"); /* principal 0.1, 1, 1 */
}

/* Every rotated box is accepted by both layers; seed 8. */
static void test_rotated_boxes_accepted(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 8);
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    for (int k = 0; k < 500; ++k) {
        const double m = wt_rng_uniform(&g, 0.1, 10);
        const double a = wt_rng_uniform(&g, 0.001, 0.5), b = wt_rng_uniform(&g, 0.001, 0.5), c = wt_rng_uniform(&g, 0.001, 0.5);
        const double D[3] = { m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12 };
        double rv[3], p[3] = { 0, 0, 0 }, T[16], I[9];
        for (int i = 0; i < 3; ++i) rv[i] = wt_rng_uniform(&g, -3, 3);
        wt_tf_from_pose_f64(p, rv, T);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                double s = 0;
                for (int l = 0; l < 3; ++l) s += T[4 * i + l] * D[l] * T[4 * j + l];
                I[3 * i + j] = s;
            }
        char text[512];
        snprintf(text, sizeof text, "robot r\n" J1 " mass %.17g\n inertia %.17g %.17g %.17g %.17g %.17g %.17g\n", m,
                 I[0], I[4], I[8], I[1], I[2], I[5]);
        expect_ok(text);
        wt_robot r = d.robot;
        r.j[2].link.mass_kg = (float)m;
        const float I6[6] = { (float)I[0], (float)I[4], (float)I[8], (float)I[1], (float)I[2], (float)I[5] };
        memcpy(r.j[2].link.inertia_kg_m2, I6, sizeof I6);
        assert_int_equal(wt_robot_validate(&r, NULL), WT_OK);
    }
}

/* wt_robot_validate on structs built in code. */
static void test_validate_struct(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    int bad;
    assert_int_equal(wt_robot_validate(&d.robot, &bad), WT_OK);
    wt_robot r;
#define BAD(stmt, want_joint)                                                       \
    do {                                                                            \
        r = d.robot;                                                                \
        stmt;                                                                       \
        if (wt_robot_validate(&r, &bad) != WT_E_ARG) fail_msg("accepted: %s", #stmt); \
        assert_int_equal(bad, want_joint);                                          \
    } while (0)
    BAD(r.j[1].link.mass_kg = -1.0f, 1);
    BAD(r.torch.mass_kg = -0.5f, -1);
    BAD(r.payload.mass_kg = -0.5f, -1);
    BAD((r.j[0].link.inertia_kg_m2[0] = 0.0f, r.j[0].link.inertia_kg_m2[1] = 1.0f, r.j[0].link.inertia_kg_m2[2] = 1.0f,
         r.j[0].link.inertia_kg_m2[5] = 2.0f), 0);                                   /* indefinite yz block */
    BAD((r.j[2].link.inertia_kg_m2[0] = 1.0f, r.j[2].link.inertia_kg_m2[1] = 1.0f, r.j[2].link.inertia_kg_m2[2] = 0.2f,
         r.j[2].link.inertia_kg_m2[3] = 0.9f, r.j[2].link.inertia_kg_m2[4] = 0.0f, r.j[2].link.inertia_kg_m2[5] = 0.0f), 2);
    BAD((r.j[1].link.mass_kg = 0.0f), 1);                                             /* inertia left, no mass */
    BAD((r.torch.mass_kg = 0.0f), -1);
    BAD(r.j[0].motor.R_ohm = 0.0f, 0);
    BAD(r.j[1].motor.kM_Nm_per_A = 0.0f, 1);
    BAD(r.j[1].motor.kw_V_s_per_rad = -0.1f, 1);
    BAD(r.j[2].motor.supply_V = 0.0f, 2);
    BAD(r.j[2].motor.rotor_inertia_kg_m2 = -1e-6f, 2);
    BAD(r.j[2].motor.kv = -1.0f, 2);
    BAD(r.j[2].motor.L_H = -1e-3f, 2);
    BAD(r.j[0].link.com_m[1] = NAN, 0);
#undef BAD
    /* gear 0 means "no motor": allowed, the rest of the motor is then unused */
    r = d.robot;
    r.j[0].motor.gear = 0.0f;
    assert_int_equal(wt_robot_validate(&r, NULL), WT_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_file_inertia),
        cmocka_unit_test(test_rotated_boxes_accepted),
        cmocka_unit_test(test_validate_struct),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
