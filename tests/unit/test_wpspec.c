/* The actual workpiece and joint specs (host/wpspec.h) and their hook in the
 * seam spec (host/seamspec.h): values and defaults, every rejection naming
 * its key, `workpiece` lines in seam files with FILE:LINE messages. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "seamspec.h"
#include "wpspec.h"

#define DEG (M_PI / 180.0)

static char err[600];
static wt_seamspec sp;

static wt_wp_def wp_ok(const char *text)
{
    wt_wp_def w;
    wt_wp_def_default(&w);
    unsigned seen = 0;
    if (wt_wpspec_parse(text, NULL, 0, &w, &seen, err, sizeof err)) fail_msg("'%s': %s", text, err);
    return w;
}

static void wp_bad(const char *text, const char *want)
{
    wt_wp_def w;
    wt_wp_def_default(&w);
    unsigned seen = 0;
    err[0] = 0;
    if (!wt_wpspec_parse(text, NULL, 0, &w, &seen, err, sizeof err)) fail_msg("'%s' was accepted", text);
    if (!strstr(err, want)) fail_msg("'%s': message '%s' lacks '%s'", text, err, want);
}

static void test_workpiece(void **state)
{
    (void)state;
    wt_wp_def w = wp_ok("offset=0,0.002,0 rot=0,0,1 bow=0.002");
    assert_true(w.offset_m[1] == 0.002 && w.offset_m[0] == 0 && w.offset_m[2] == 0);
    assert_true(fabs(w.rot_rad[2] - 1 * DEG) < 1e-15 && w.rot_rad[0] == 0);
    assert_true(w.bow_m == 0.002 && w.bow_lat_m == 0);
    assert_false(wt_wp_def_is_nominal(&w));
    w = wp_ok("bow_lat=-0.001 wave=0.0005,0.1 wave_v=0.0002,0.05 gap=0.001");
    assert_true(w.bow_lat_m == -0.001 && w.wave_m == 0.0005 && w.wave_len_m == 0.1);
    assert_true(w.wave_v_m == 0.0002 && w.wave_v_len_m == 0.05 && w.gap_m == 0.001);
    w = wp_ok("rot=pi/4,0,0"); /* the shared number parser: pi forms */
    assert_true(fabs(w.rot_rad[0] - M_PI / 4 * DEG) < 1e-15);
    wt_wp_def_default(&w);
    assert_true(wt_wp_def_is_nominal(&w));
    wp_bad("", "empty");
    wp_bad("bo=1", "unknown key 'bo'");
    wp_bad("bow", "expected key=value");
    wp_bad("bow=0.001 bow=0.002", "bow= given twice");
    wp_bad("offset=0,0", "has 2 values, expected 3");
    wp_bad("offset=0,0,nan", "not a finite number");
    wp_bad("offset=0.2,0,0", "|offset| must be <= 0.1 m");
    wp_bad("rot=0,0,50", "|rot| must be <= 45 degrees");
    wp_bad("wave=0.001", "has 1 value, expected 2");
    wp_bad("wave=0.001,0", "wavelength must be > 0");
    wp_bad("wave=0.01,0.02", "too steep");
    wp_bad("bow=0.1", "within ±0.05 m");
}

static void seam_ok(const char *text)
{
    if (wt_seamspec_parse(text, NULL, &sp, err, sizeof err)) fail_msg("'%s': %s", text, err);
}

static void seam_bad(const char *text, const char *want)
{
    err[0] = 0;
    if (!wt_seamspec_parse(text, NULL, &sp, err, sizeof err)) fail_msg("'%s' was accepted", text);
    if (!strstr(err, want)) fail_msg("'%s': message '%s' lacks '%s'", text, err, want);
}

static void test_joints(void **state)
{
    (void)state;
    seam_ok("line A=0,0,0 B=0.3,0,0");
    assert_int_equal(sp.joint.kind, WT_JOINT_FILLET);
    assert_true(fabs(sp.joint.angle_rad - M_PI / 2) < 1e-15);
    assert_false(sp.has_workpiece);
    assert_true(wt_wp_def_is_nominal(&sp.workpiece));
    seam_ok("arc R=0.05 joint=fillet joint_angle=60");
    assert_true(fabs(sp.joint.angle_rad - 60 * DEG) < 1e-15);
    seam_ok("line joint=vgroove joint_angle=70 gap=0.001 thickness=0.008");
    assert_int_equal(sp.joint.kind, WT_JOINT_VGROOVE);
    assert_true(fabs(sp.joint.angle_rad - 70 * DEG) < 1e-15 && sp.joint.gap_m == 0.001 && sp.joint.thickness_m == 0.008);
    seam_ok("line joint=vgroove");
    assert_true(fabs(sp.joint.angle_rad - 60 * DEG) < 1e-15 && sp.joint.gap_m == 0 && sp.joint.thickness_m == 0.01);
    seam_ok("line joint=butt");
    assert_true(sp.joint.gap_m == 0.001 && sp.joint.thickness_m == 0.01);
    seam_ok("line joint=lap thickness=0.005");
    assert_true(sp.joint.kind == WT_JOINT_LAP && sp.joint.thickness_m == 0.005);
    seam_ok("helix R=0.05 b=0.01 turns=2");
    assert_int_equal(sp.joint.kind, WT_JOINT_FILLET);
    seam_ok("saddle R=0.1 r=0.05 angle=90");
    assert_int_equal(sp.joint.kind, WT_JOINT_SURFACES);
    seam_ok("line joint_angle_rad=pi/3");
    assert_true(fabs(sp.joint.angle_rad - M_PI / 3) < 1e-15);
    seam_bad("saddle joint=fillet", "saddle: joint: a saddle seam's joint is its own surfaces");
    seam_bad("curve joint_angle=60", "joint_angle");
    seam_bad("line joint=groove", "joint=groove: must be one of fillet, lap, butt, vgroove, surfaces");
    seam_bad("line joint=surfaces", "joint=surfaces is the joint of saddle");
    seam_bad("line joint=fillet gap=0.001", "gap: gap= (the root gap) applies to butt and vgroove");
    seam_bad("line joint=butt gap=0", "needs a gap > 0");
    seam_bad("line joint=vgroove gap=0.02", "gap: must be in [0, 0.01] m");
    seam_bad("line joint=fillet joint_angle=170", "joint_angle: must be in [20, 160] degrees");
    seam_bad("line joint=lap joint_angle=90", "joint_angle= applies to fillet and vgroove");
    seam_bad("line thickness=0.003", "thickness= applies to lap, butt and vgroove joints, not fillet");
    seam_bad("line joint=lap thickness=-1", "thickness: must be in (0, 0.1] m");
    /* the unknown-key list names the joint keys */
    seam_bad("line joint_angel=60", "joint_angle");
}

static void test_seam_file_workpiece(void **state)
{
    (void)state;
    char path[] = "/tmp/wt_wpspec_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs("# a displaced fillet\nline A=0,0,0 B=0.3,0,0\n  joint=fillet\nworkpiece offset=0,0.002,0 rot=0,0,1 # fit-up\n"
          "workpiece bow=0.002\n",
          f);
    fclose(f);
    assert_int_equal(wt_seamspec_load(path, &sp, err, sizeof err), 0);
    assert_true(sp.has_workpiece);
    assert_true(sp.workpiece.offset_m[1] == 0.002 && sp.workpiece.bow_m == 0.002);
    assert_true(fabs(sp.workpiece.rot_rad[2] - DEG) < 1e-15);
    assert_true(sp.def.u.line.B_m[0] == 0.3); /* the seam's own keys are untouched */
    /* a key twice across lines, with the file and line named */
    f = fopen(path, "w");
    fputs("line\nworkpiece bow=0.001\nworkpiece bow=0.002\n", f);
    fclose(f);
    assert_int_equal(wt_seamspec_load(path, &sp, err, sizeof err), -1);
    char want[80];
    snprintf(want, sizeof want, "%s:3: workpiece: bow= given twice", path);
    if (!strstr(err, want)) fail_msg("'%s' lacks '%s'", err, want);
    f = fopen(path, "w");
    fputs("line\nworkpiece rot=0,0,90\n", f);
    fclose(f);
    assert_int_equal(wt_seamspec_load(path, &sp, err, sizeof err), -1);
    snprintf(want, sizeof want, "%s:2: workpiece: rot=0,0,90", path);
    if (!strstr(err, want)) fail_msg("'%s' lacks '%s'", err, want);
    unlink(path);
    /* on one line (a --seam spec): the rest of the line is the workpiece */
    seam_ok("line B=0.2,0,0 workpiece wave=0.0005,0.05");
    assert_true(sp.has_workpiece && sp.workpiece.wave_m == 0.0005 && sp.def.u.line.B_m[0] == 0.2);
    seam_bad("line workpiece wobble=1", "workpiece: unknown key 'wobble'");
    assert_string_equal(wt_joint_kind_str(WT_JOINT_VGROOVE), "vgroove");
    wt_joint_kind k;
    assert_int_equal(wt_joint_kind_parse("lap", &k), 0);
    assert_int_equal(k, WT_JOINT_LAP);
    assert_int_equal(wt_joint_kind_parse("nope", &k), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_workpiece),
        cmocka_unit_test(test_joints),
        cmocka_unit_test(test_seam_file_workpiece),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
