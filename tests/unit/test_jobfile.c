/* Job files (host/jobfile.h): the TOML and INI readers, the translation into
 * `run` options (exactly), the command line's precedence (an option and its
 * alternatives), paths relative to the file, placement into the seam text,
 * and every refusal with FILE:LINE, the key and a "did you mean". */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "jobfile.h"

static const char *write_file(const char *name, const char *text)
{
    static char path[8][256];
    static int k;
    char *p = path[k++ & 7];
    snprintf(p, 256, "build/tests/%s", name);
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return p;
}

/* the merged argv as one string "a|b|c" */
static int merged(const char *job, const char *const *cli, int ncli, char *out, size_t len, char *err, size_t errlen)
{
    char *argv[16];
    int argc = 0;
    argv[argc++] = (char *)"run";
    argv[argc++] = (char *)"--job";
    argv[argc++] = (char *)job;
    for (int i = 0; i < ncli; ++i) argv[argc++] = (char *)cli[i];
    int n;
    char **v;
    if (wt_jobfile_argv(argc, argv, &n, &v, err, errlen)) return -1;
    out[0] = '\0';
    for (int i = 0; i < n; ++i) {
        if (i) strncat(out, "|", len - strlen(out) - 1);
        strncat(out, v[i], len - strlen(out) - 1);
    }
    wt_jobfile_argv_free(n, v);
    return 0;
}

static const char *TOML =
    "# a weld\n"
    "[robot]\n"
    "preset = \"ur5\"\n"
    "[seam]\n"
    "spec = \"line A=0,0,0 B=0.05,0,0\"\n"
    "[placement]\n"
    "origin = [0.45, 0.1, 0.1]\n"
    "[torch]\n"
    "work = 30\n"
    "travel = -5\n"
    "[weave]\n"
    "shape = \"zigzag\"\n"
    "amp = 0.002\n"
    "freq = 2\n"
    "[travel]\n"
    "speed = 0.01\n"
    "accel = 0.2\n"
    "[run]\n"
    "out = \"out\"\n"
    "quiet = true\n"
    "model_ee_mass = false\n";

static void test_toml_translation(void **state)
{
    (void)state;
    const char *p = write_file("job1.toml", TOML);
    char out[2048], err[600];
    assert_int_equal(merged(p, NULL, 0, out, sizeof out, err, sizeof err), 0);
    assert_string_equal(out, "run|--robot|ur5|--seam|line A=0,0,0 B=0.05,0,0  origin=0.45,0.1,0.1|--speed|0.01|"
                             "--accel|0.2|--out|build/tests/out|--model-ee-mass|off|--quiet|--torch|work=30 travel=-5|"
                             "--weave|zigzag amp=0.002 freq=2");
    /* the command line wins, with its alternatives */
    const char *cli[] = { "--speed=0.02", "--robot-file", "x.robot", "--seam", "arc", "--json" };
    assert_int_equal(merged(p, cli, 6, out, sizeof out, err, sizeof err), 0);
    assert_string_equal(out, "run|--accel|0.2|--out|build/tests/out|--model-ee-mass|off|--quiet|--torch|work=30 travel=-5|"
                             "--weave|zigzag amp=0.002 freq=2|--speed=0.02|--robot-file|x.robot|--seam|arc|--json");
    const char *cli2[] = { "--torch", "work=10", "--weave", "sine" };
    assert_int_equal(merged(p, cli2, 4, out, sizeof out, err, sizeof err), 0);
    assert_null(strstr(out, "work=30"));
    assert_null(strstr(out, "zigzag"));
}

/* The planner's and the law's keys (issue 11): [plan] and [run] rows; the
 * command line's --config replaces the file's q0 (one start). */
static void test_plan_keys(void **state)
{
    (void)state;
    const char *p = write_file("job_plan.toml", "[robot]\npreset = \"ur5\"\n[seam]\nspec = \"arc R=0.05\"\n"
                                                "[plan]\nspeed_limit = \"auto\"\nsingular = \"warn\"\nq0 = \"0,-1.57,1.57,-1.57,-1.57,0\"\n"
                                                "[run]\ndob = \"off\"\nplant = \"mass=1.3 kt=0.9\"\n");
    char out[2048], err[600];
    assert_int_equal(merged(p, NULL, 0, out, sizeof out, err, sizeof err), 0);
    assert_string_equal(out, "run|--robot|ur5|--seam|arc R=0.05|--speed-limit|auto|--singular|warn|--q0|0,-1.57,1.57,-1.57,-1.57,0|"
                             "--dob|off|--plant|mass=1.3 kt=0.9");
    const char *cli[] = { "--config", "wrist=flip" };
    assert_int_equal(merged(p, cli, 2, out, sizeof out, err, sizeof err), 0);
    assert_null(strstr(out, "--q0"));
    assert_non_null(strstr(out, "--config|wrist=flip"));
    p = write_file("job_plan2.toml", "[robot]\npreset = \"ur5\"\n[seam]\nspec = \"arc\"\n[plan]\nspeed_limit = \"sometimes\"\n");
    assert_int_equal(merged(p, NULL, 0, out, sizeof out, err, sizeof err), -1);
    assert_non_null(strstr(err, "speed_limit"));
    p = write_file("job_plan3.toml", "[robot]\npreset = \"ur5\"\n[seam]\nspec = \"arc\"\n[plan]\nq0 = \"0,0,0,0,0,0\"\n"
                                     "config = \"wrist=flip\"\n");
    assert_int_equal(merged(p, NULL, 0, out, sizeof out, err, sizeof err), -1);
}

static void test_ini_and_seam_file(void **state)
{
    (void)state;
    write_file("job.seam", "helix R=0.05\n  b=0.01 # pitch\n");
    const char *p = write_file("job2.ini",
                               "; the same in INI\n[robot]\nfile = cell.robot\n[seam]\nfile = job.seam\n"
                               "[placement]\norigin = 0.4, 0.2, 0.1\nrot = 0, 0, 1.5708\n[travel]\nspeed = 0.005\n"
                               "[run]\ntransport = \"inproc\"\nrealtime = false\n");
    char out[2048], err[600];
    assert_int_equal(merged(p, NULL, 0, out, sizeof out, err, sizeof err), 0);
    assert_string_equal(out, "run|--robot-file|build/tests/cell.robot|--seam|helix R=0.05\n  b=0.01 # pitch\n\n"
                             " origin=0.4,0.2,0.1 rot=0,0,1.5708|--speed|0.005|--transport|inproc");
}

static void expect_err(const char *name, const char *text, const char *want)
{
    const char *p = write_file(name, text);
    char out[2048], err[600] = "";
    if (merged(p, NULL, 0, out, sizeof out, err, sizeof err) == 0) fail_msg("%s: accepted: %s", name, out);
    if (!strstr(err, want)) fail_msg("%s: message '%s' lacks '%s'", name, err, want);
}

static void test_refusals(void **state)
{
    (void)state;
    expect_err("e1.toml", "[travel]\nsped = 0.01\n", "e1.toml:2: [travel] sped: unknown key (did you mean 'speed'?)");
    expect_err("e2.toml", "[travle]\nspeed = 0.01\n", "e2.toml:2: [travle]: unknown section (did you mean 'travel'?)");
    expect_err("e3.toml", "[seam]\nspec = 3\n", "e3.toml:2: [seam] spec: expected a string");
    expect_err("e4.toml", "[travel]\n\nspeed = 5\n", "e4.toml:3: [travel] speed: 5: must be in (0, 2] m/s");
    expect_err("e5.toml", "[travel]\nspeed = \n", "e5.toml:2:");
    expect_err("e6.toml", "speed = 0.01\n", "e6.toml:1: speed: a key outside any [section]");
    expect_err("e7.toml", "[torch]\nwork = 90\n", "[torch] work: 90: must be in (-85, 85)");
    expect_err("e8.toml", "[placement]\norigin = [1, 2]\n", "e8.toml:2: [placement] origin: expected [x, y, z]");
    expect_err("e9.toml", "[placement]\norigin = [1, 2, 3]\n", "[placement] places the job file's seam, but it has none");
    expect_err("e10.toml", "[weave]\namp = 0.002\n", "[weave] amp: needs shape");
    expect_err("e11.toml", "[run]\ntransport = \"udp\"\n", "e11.toml:2: [run] transport: 'udp': must be one of inproc|lcm|can");
    expect_err("e12.toml", "[run]\nquiet = 1\n", "[run] quiet: expected true or false");
    expect_err("e13.ini", "[travel]\nspeed = 0.01\n[travel]\nspeed = 0.02\n", "e13.ini:4: [travel] speed: given twice (first on line 2)");
    expect_err("e14.ini", "[travel]\nthis line is junk\n", "e14.ini:2: not a valid INI line");
    expect_err("e15.ini", "speed = 1\n", "e15.ini:1: speed: a key outside any [section]");
    expect_err("e16.toml", "[robot]\npreset = \"ur5\"\nfile = \"a.robot\"\n", "e16.toml:3: [robot] file: and preset (line 2)");
    expect_err("e17.json", "{}", "a job file ends in .toml or .ini");
    /* INI: an unquoted spec with commas is a string, not a list */
    const char *p = write_file("ok.ini", "[seam]\nspec = line A=0,0,0 B=0.05,0,0\n");
    char o2[512], e2[600];
    assert_int_equal(merged(p, NULL, 0, o2, sizeof o2, e2, sizeof e2), 0);
    assert_string_equal(o2, "run|--seam|line A=0,0,0 B=0.05,0,0");
    char out[100], err[600];
    assert_int_not_equal(merged("build/tests/none.toml", NULL, 0, out, sizeof out, err, sizeof err), 0);
    assert_non_null(strstr(err, "none.toml: cannot open"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_toml_translation),
        cmocka_unit_test(test_plan_keys),
        cmocka_unit_test(test_ini_and_seam_file),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
