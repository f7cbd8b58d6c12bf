/* Robot files: every preset parses and validates; every kind of bad file is
 * rejected with FILE:LINE and a message naming what is wrong. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <string.h>
#include <math.h>

#include "robotfile.h"
#include "wt_test.h"

static void test_presets_parse(void **state)
{
    (void)state;
    int count = 0;
    for (int i = 0; wt_robot_preset_names[i]; ++i, ++count) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[i], &d);
        assert_string_equal(d.name, wt_robot_preset_names[i]);
        assert_int_equal(wt_robot_validate(&d.robot, NULL), WT_OK);
        /* the file on disk is the same robot as the embedded preset */
        char path[128], err[512];
        snprintf(path, sizeof path, "robots/%s.robot", wt_robot_preset_names[i]);
        wt_robot_desc f;
        assert_int_equal(wt_robotfile_load(path, &f, err, sizeof err), 0);
        assert_memory_equal(&f.robot, &d.robot, sizeof d.robot);
    }
    assert_int_equal(count, 6); /* rtt rr_planar pp_gantry rp_helix ur5 ir16 */
}

static void test_preset_shapes(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    assert_int_equal(d.robot.n, 6);
    const double a[6] = { 0, -0.425, -0.39225, 0, 0, 0 };
    const double dd[6] = { 0.089159, 0, 0, 0.10915, 0.09465, 0.0823 };
    const double al[6] = { M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0 };
    for (int i = 0; i < 6; ++i) {
        assert_true(fabs(d.robot.j[i].a_m - a[i]) < 1e-7);
        assert_true(fabs(d.robot.j[i].d_m - dd[i]) < 1e-7);
        assert_true(fabs(d.robot.j[i].alpha_rad - al[i]) < 1e-6);
        assert_true(fabs(d.robot.j[i].q_min + 2 * M_PI) < 1e-6 && fabs(d.robot.j[i].q_max - 2 * M_PI) < 1e-6);
    }
    assert_int_equal(d.robot.task_dim, 6);
    assert_true(d.robot.torch.mass_kg > d.robot.payload.mass_kg);
    wt_test_preset("rtt", &d);
    assert_int_equal(d.robot.n, 3);
    assert_int_equal(d.robot.j[0].type, WT_JOINT_REVOLUTE);
    assert_int_equal(d.robot.j[1].type, WT_JOINT_PRISMATIC);
    assert_int_equal(d.robot.j[2].type, WT_JOINT_PRISMATIC);
}

/* Parse text, expect failure, and that the message contains `want`. */
static void expect_error(const char *text, const char *want)
{
    wt_robot_desc d;
    char err[512] = "";
    const int rc = wt_robotfile_parse(text, "t.robot", &d, err, sizeof err);
    if (rc == 0) fail_msg("accepted a bad file; expected an error containing '%s'", want);
    if (!strstr(err, want)) fail_msg("error '%s' does not contain '%s'", err, want);
}

#define J1 "joint revolute\n dh 0 0 0 0\n limits -1 1\n"

static void test_errors(void **state)
{
    (void)state;
    expect_error("robot r\n" J1 "bogus 1 2\n", "t.robot:5: unknown key 'bogus'");
    expect_error("robot r\njoint revolute\n dh 0 0 0\n limits -1 1\n", "t.robot:3: 'dh' expects 4 values");
    expect_error("robot r\njoint revolute\n dh 0 0 0 0 0\n limits -1 1\n", "t.robot:3: 'dh' expects 4 values");
    expect_error("robot r\njoint revolute\n dh 0 nan 0 0\n limits -1 1\n", "t.robot:3: 'dh' value 2 is not a finite number: 'nan'");
    expect_error("robot r\njoint revolute\n dh 0 inf 0 0\n limits -1 1\n", "not a finite number");
    expect_error("robot r\njoint revolute\n dh 0 x 0 0\n limits -1 1\n", "'dh' value 2 is not a number: 'x'");
    expect_error("robot r\njoint revolute\n dh 0 0 0 0\n limits 1 -1\n", "t.robot:4: limits min 1 is not below max -1");
    expect_error("robot r\n" J1 J1 J1 J1 J1 J1 J1, "t.robot:20: more than 6 joints");
    expect_error("robot r\n", "t.robot:0: no joints");
    expect_error("", "empty file");
    expect_error("joint revolute\n", "t.robot:1: the file must start with 'robot NAME'");
    expect_error("robot r\njoint revolute\n limits -1 1\n", "t.robot:2: joint 1 lacks 'dh'");
    expect_error("robot r\njoint revolute\n dh 0 0 0 0\n", "t.robot:2: joint 1 lacks 'limits'");
    expect_error("robot r\njoint spherical\n", "t.robot:2: joint type 'spherical'");
    expect_error("robot r\n dh 0 0 0 0\n", "t.robot:2: 'dh' belongs to a joint");
    expect_error("robot r\n" J1 " mass -1\n", "t.robot:5: mass is negative");
    expect_error("robot r\n" J1 " inertia 1 1 5 0 0 0\n", "t.robot:5: 'inertia' violates the triangle inequality");
    expect_error("robot r\n" J1 " inertia 1 1 1 2 0 0\n", "t.robot:5: 'inertia' is not positive semi-definite");
    expect_error("robot r\n" J1 " motor 1 0 0.1 0.1 0\n", "t.robot:5: motor gear ratio must not be zero");
    expect_error("robot r\n" J1 " motor 1 0 0.1 0.1 10\n", "t.robot:2: joint 1 has a motor but no 'supply'");
    expect_error("robot r\n" J1 " home 2\n", "t.robot:2: joint 1 home 2 is outside its limits");
    expect_error("robot r\n" J1 " dh 0 0 0 0\n", "t.robot:5: 'dh' given twice for joint 1");
    expect_error("robot r\ntask x q\n" J1, "t.robot:2: 'task' value 'q'");
    expect_error("robot r\ntorch_mass -2\n" J1, "t.robot:2: 'torch_mass' is negative");
    expect_error("robot r\ngravity 0 0\n" J1, "t.robot:2: 'gravity' expects 3 values");
    expect_error("robot r\n" J1 " encoder 10.5\n", "encoder counts must be a non-negative integer");
    expect_error("robot r\n" J1 " vel_max 0\n", "vel_max must be positive");
}

static void test_numbers_and_comments(void **state)
{
    (void)state;
    wt_robot_desc d;
    char err[512];
    const char *t = "# comment\nrobot r   # trailing\n\njoint revolute j\n dh 0 -pi/2 0 3*pi/4\n limits -2*pi pi\n";
    assert_int_equal(wt_robotfile_parse(t, "t.robot", &d, err, sizeof err), 0);
    assert_true(fabsf(d.robot.j[0].alpha_rad + (float)(M_PI / 2)) < 1e-7f);
    assert_true(fabsf(d.robot.j[0].theta_offset_rad - (float)(3 * M_PI / 4)) < 1e-6f);
    assert_true(fabsf(d.robot.j[0].q_min + (float)(2 * M_PI)) < 1e-6f);
    assert_string_equal(d.joint_name[0], "j");
    assert_int_equal(d.robot.task_dim, 3); /* default for < 6 joints */
    double v;
    assert_int_equal(wt_parse_number("pi", &v), 0);
    assert_true(fabs(v - M_PI) < 1e-15);
    assert_int_equal(wt_parse_number("-pi/4", &v), 0);
    assert_true(fabs(v + M_PI / 4) < 1e-15);
    assert_int_equal(wt_parse_number("pix", &v), -1);
    assert_int_equal(wt_parse_number("2pi", &v), -1);
    assert_int_equal(wt_parse_number("pi/0", &v), -1);
    assert_int_equal(wt_parse_number("1e", &v), -1);
    assert_int_equal(wt_parse_number("NaN", &v), -2);
}

static void test_missing_file(void **state)
{
    (void)state;
    wt_robot_desc d;
    char err[512];
    assert_int_equal(wt_robotfile_load("no/such/file.robot", &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "no/such/file.robot: cannot open"));
    assert_int_equal(wt_robot_preset("nope", &d, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown robot 'nope'"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_presets_parse),
        cmocka_unit_test(test_preset_shapes),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_numbers_and_comments),
        cmocka_unit_test(test_missing_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
