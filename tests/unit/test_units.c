/* The shared input parsers of the host (host/units.h, host/textfile.h,
 * host/json.h, host/cliopts.h): numbers and their range, unit suffixes per
 * quantity against hand-computed SI values, robot files with units and float
 * overflow blamed on the key, files that are not regular files refused at
 * once, JSON strings always valid UTF-8, and the command-line conventions
 * (--opt=value, repeats, units, flags with values). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cliopts.h"
#include "json.h"
#include "robotfile.h"
#include "textfile.h"
#include "units.h"

static double num(const char *s)
{
    double v = -12345;
    if (wt_parse_number(s, &v) != WT_NUM_OK) fail_msg("'%s' refused", s);
    return v;
}

static void test_numbers(void **state)
{
    (void)state;
    double v;
    assert_true(num("1") == 1 && num("-2.5") == -2.5 && num(".5") == 0.5 && num("5.") == 5 && num("+3") == 3);
    assert_true(num("1e-3") == 1e-3 && num("2E+2") == 200);
    assert_true(fabs(num("pi") - M_PI) < 1e-15 && fabs(num("-pi/2") + M_PI / 2) < 1e-15);
    assert_true(fabs(num("3*pi/4") - 3 * M_PI / 4) < 1e-15 && fabs(num("-2*pi") + 2 * M_PI) < 1e-15);
    /* subnormals (and what underflows to 0) are numbers, not "not a number" */
    assert_true(num("1e-310") > 0 && num("1e-310") < DBL_MIN);
    assert_true(num("1e-400") == 0);
    static const char *const junk[] = { "", "x", "1e", "1.2.3", "0x10", "pix", "2pi", "pi/0", "pi/", "1 ", " 1",
                                        "--1", "pi/-2", "*pi", "1*", "1,2", NULL };
    for (int i = 0; junk[i]; ++i)
        if (wt_parse_number(junk[i], &v) != WT_NUM_JUNK) fail_msg("'%s' not junk", junk[i]);
    /* the inf: k*pi, pi/m and literals beyond the range are range errors */
    static const char *const range[] = { "1e309", "-1e400", "1e308*pi", "-1e308*pi", "pi/1e-320", "nan", "-inf",
                                         "Infinity", "NaN", NULL };
    for (int i = 0; range[i]; ++i)
        if (wt_parse_number(range[i], &v) != WT_NUM_RANGE) fail_msg("'%s' not a range error", range[i]);
    assert_int_equal(wt_parse_number(NULL, &v), WT_NUM_JUNK);
}

static void test_quantities(void **state)
{
    (void)state;
    static const struct { const char *s; wt_qty q; double si; } ok[] = {
        { "10mm/s", WT_Q_SPEED, 0.01 },   { "60cm/min", WT_Q_SPEED, 0.01 }, { "0.01m/s", WT_Q_SPEED, 0.01 },
        { "600mm/min", WT_Q_SPEED, 0.01 }, { "1in/min", WT_Q_SPEED, 0.0254 / 60 }, { "0.6m/min", WT_Q_SPEED, 0.01 },
        { "2mm", WT_Q_LENGTH, 0.002 },    { "2cm", WT_Q_LENGTH, 0.02 },     { "1in", WT_Q_LENGTH, 0.0254 },
        { "5um", WT_Q_LENGTH, 5e-6 },     { "0.3m", WT_Q_LENGTH, 0.3 },     { "-1.5mm", WT_Q_LENGTH, -0.0015 },
        { "45deg", WT_Q_ANGLE, M_PI / 4 }, { "-90deg", WT_Q_ANGLE, -M_PI / 2 }, { "2mrad", WT_Q_ANGLE, 0.002 },
        { "pi/2rad", WT_Q_ANGLE, M_PI / 2 }, { "180deg/s", WT_Q_ANGULAR_SPEED, M_PI },
        { "2min", WT_Q_TIME, 120 },       { "50ms", WT_Q_TIME, 0.05 },      { "3Hz", WT_Q_FREQUENCY, 3 },
        { "2kHz", WT_Q_FREQUENCY, 2000 }, { "100mm/s^2", WT_Q_ACCEL, 0.1 }, { "2cm/s\xc2\xb2", WT_Q_ACCEL, 0.02 },
        { "1m/s^2", WT_Q_ACCEL, 1 },      { "5m/s\xc2\xb3", WT_Q_JERK, 5 },  { "500mm/s^3", WT_Q_JERK, 0.5 },
        { "7", WT_Q_LENGTH, 7 },          { "7", WT_Q_NONE, 7 },
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; ++i) {
        double v = 0;
        if (wt_parse_quantity(ok[i].s, ok[i].q, 1.0, &v) != WT_NUM_OK) fail_msg("'%s' refused", ok[i].s);
        if (fabs(v - ok[i].si) > 1e-15 * fabs(ok[i].si)) fail_msg("'%s' = %.17g, want %.17g", ok[i].s, v, ok[i].si);
    }
    double v;
    /* a bare number in a context in degrees */
    assert_int_equal(wt_parse_quantity("90", WT_Q_ANGLE, M_PI / 180, &v), WT_NUM_OK);
    assert_true(fabs(v - M_PI / 2) < 1e-15);
    assert_int_equal(wt_parse_quantity("1rad", WT_Q_ANGLE, M_PI / 180, &v), WT_NUM_OK);
    assert_true(v == 1);
    /* a unit of another kind, or none at all */
    assert_int_equal(wt_parse_quantity("10deg", WT_Q_SPEED, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("10mm", WT_Q_SPEED, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("10MM", WT_Q_LENGTH, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("10 mm", WT_Q_LENGTH, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("2mm", WT_Q_NONE, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("10mm/s", WT_Q_ACCEL, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("1m/s^2", WT_Q_JERK, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("1m/s2", WT_Q_ACCEL, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("1kHZ", WT_Q_FREQUENCY, 1, &v), WT_NUM_UNIT);
    assert_int_equal(wt_parse_quantity("mm", WT_Q_LENGTH, 1, &v), WT_NUM_JUNK);
    assert_int_equal(wt_parse_quantity("1e308in/min", WT_Q_SPEED, 1, &v), WT_NUM_OK);
    assert_int_equal(wt_parse_quantity("1e308min", WT_Q_TIME, 1, &v), WT_NUM_RANGE); /* the conversion overflows */
    char why[200];
    wt_qty_why(WT_NUM_UNIT, "10deg", WT_Q_SPEED, why, sizeof why);
    assert_non_null(strstr(why, "'deg' is not a unit of speed (m/s"));
    wt_qty_why(WT_NUM_RANGE, "1e999", WT_Q_SPEED, why, sizeof why);
    assert_non_null(strstr(why, "'1e999' is not a finite number"));
}

static void expect_robot_error(const char *text, const char *want)
{
    wt_robot_desc d;
    char err[512] = "";
    if (wt_robotfile_parse(text, "t.robot", &d, err, sizeof err) == 0) fail_msg("accepted; want '%s'", want);
    if (!strstr(err, want)) fail_msg("error '%s' lacks '%s'", err, want);
}

static void test_robot_file_units_and_range(void **state)
{
    (void)state;
    wt_robot_desc d;
    char err[512];
    const char *t = "robot r\n"
                    "tool 0 0 100mm 0 0 90deg\n"
                    "joint revolute a\n dh 0 90deg 0.1m 0\n limits -170deg 170deg\n vel_max 180deg/s\n home 10deg\n"
                    "joint prismatic b\n dh 0 0 0 0\n limits 50mm 1m\n vel_max 250mm/s\n home 0.2\n mass 1e-310\n";
    if (wt_robotfile_parse(t, "t.robot", &d, err, sizeof err)) fail_msg("%s", err);
    const wt_joint *a = &d.robot.j[0], *b = &d.robot.j[1];
    assert_true(fabsf(a->alpha_rad - (float)(M_PI / 2)) < 1e-7f && fabsf(a->d_m - 0.1f) < 1e-8f);
    assert_true(fabsf(a->q_min + (float)(170 * M_PI / 180)) < 1e-6f && fabsf(a->q_max - (float)(170 * M_PI / 180)) < 1e-6f);
    assert_true(fabsf(a->qd_max - (float)M_PI) < 1e-6f && fabsf(a->q_home - (float)(M_PI / 18)) < 1e-7f);
    assert_true(fabsf(b->q_min - 0.05f) < 1e-8f && fabsf(b->qd_max - 0.25f) < 1e-8f);
    assert_true(fabsf(d.robot.tool[11] - 0.1f) < 1e-8f); /* the tool's z: 100 mm */
    /* the unit must fit the joint */
    expect_robot_error("robot r\njoint revolute\n dh 0 0 0 0\n limits -1mm 1\n",
                       "t.robot:4: 'limits' value 1: '-1mm' is not in a unit of angle (rad, mrad, deg)");
    expect_robot_error("robot r\njoint prismatic\n dh 0 0 0 0\n limits 0 1deg\n",
                       "t.robot:4: 'limits' value 2: '1deg' is not in a unit of length");
    expect_robot_error("robot r\njoint revolute\n dh 0 0 0 0\n limits -1 1\n mass 2kg\n",
                       "t.robot:5: 'mass' value 1: '2kg' takes no unit (kg)");
    /* float overflow is blamed on its key and line, not on the joint later */
    expect_robot_error("robot r\njoint revolute\n dh 0 0 0 0\n limits -1 1\n mass 1e39\n",
                       "t.robot:5: 'mass' value 1 is out of range: '1e39' does not fit a float");
    expect_robot_error("robot r\njoint revolute\n dh 0 0 0 0\n limits -1 1\n inertia 1 1 1 0 0 1e300\n",
                       "t.robot:5: 'inertia' value 6 is out of range");
    expect_robot_error("robot r\njoint revolute\n dh 0 0 0 1e308*pi\n", "t.robot:3: 'dh' value 4 is not a finite number: '1e308*pi'");
}

/* A regular file with `text`; returns its path (static). */
static const char *tmpfile_with(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/wt_units_%d.txt", (int)getpid());
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static void test_text_files(void **state)
{
    (void)state;
    char err[300], *buf;
    size_t n;
    const char *p = tmpfile_with("robot r\n");
    assert_int_equal(wt_read_text_file(p, 1024, &buf, &n, err, sizeof err), 0);
    assert_string_equal(buf, "robot r\n");
    assert_int_equal(n, 8);
    free(buf);
    assert_int_equal(wt_read_text_file(p, 4, &buf, &n, err, sizeof err), -1); /* too large */
    assert_non_null(strstr(err, "larger than"));
    assert_null(buf);
    /* a directory is a directory, not "larger than" */
    assert_int_equal(wt_read_text_file("/tmp", 1 << 16, &buf, &n, err, sizeof err), -1);
    assert_string_equal(err, "/tmp: is a directory, not a file");
    /* a FIFO without a writer: refused at once, no hang */
    char fifo[64];
    snprintf(fifo, sizeof fifo, "/tmp/wt_units_%d.fifo", (int)getpid());
    unlink(fifo);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(wt_read_text_file(fifo, 1 << 16, &buf, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "is not a regular file (a FIFO)"));
    char rerr[300];
    wt_robot_desc d;
    assert_int_equal(wt_robotfile_load(fifo, &d, rerr, sizeof rerr), -1);
    assert_non_null(strstr(rerr, "is not a regular file (a FIFO)"));
    unlink(fifo);
    assert_int_equal(wt_read_text_file("/dev/null", 1 << 16, &buf, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "is not a regular file (a device)"));
    assert_int_equal(wt_read_text_file("/no/such/file", 1 << 16, &buf, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "/no/such/file: cannot open: No such file"));
    /* a NUL byte */
    FILE *f = fopen(p, "wb");
    fwrite("ab\0cd", 1, 5, f);
    fclose(f);
    assert_int_equal(wt_read_text_file(p, 1024, &buf, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "contains a NUL byte"));
    /* a file of many reads, sized to the byte (the buffer is the file's size, not the limit),
     * and exactly at the limit */
    enum { BIG = 300001 };
    static char big[BIG];
    for (int i = 0; i < BIG; ++i) big[i] = (char)('a' + i % 26);
    f = fopen(p, "wb");
    assert_int_equal(fwrite(big, 1, BIG, f), BIG);
    fclose(f);
    assert_int_equal(wt_read_text_file(p, 64u << 20, &buf, &n, err, sizeof err), 0);
    assert_int_equal(n, BIG);
    assert_memory_equal(buf, big, BIG);
    assert_int_equal(buf[BIG], '\0');
    free(buf);
    assert_int_equal(wt_read_text_file(p, BIG, &buf, &n, err, sizeof err), 0);
    assert_int_equal(n, BIG);
    free(buf);
    assert_int_equal(wt_read_text_file(p, BIG - 1, &buf, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "larger than"));
    /* the check alone (for files a library reads) */
    assert_int_equal(wt_check_user_file(p, BIG, err, sizeof err), 0);
    assert_int_equal(wt_check_user_file(p, BIG - 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "larger than"));
    assert_int_equal(wt_check_user_file("/tmp", 1 << 16, err, sizeof err), -1);
    assert_string_equal(err, "/tmp: is a directory, not a file");
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(wt_check_user_file(fifo, 1 << 16, err, sizeof err), -1);
    assert_non_null(strstr(err, "is not a regular file (a FIFO)"));
    unlink(fifo);
    unlink(p);
}

/* jw_str's output for s. */
static const char *json_of(const char *s)
{
    static char out[512];
    FILE *f = fmemopen(out, sizeof out, "w");
    jw_t w;
    jw_init(&w, f);
    jw_str(&w, s);
    fclose(f);
    return out;
}

/* A strict UTF-8 check of the whole output: what a JSON parser requires. */
static int valid_utf8(const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        int n = *p < 0x80 ? 1 : (*p >> 5) == 6 ? 2 : (*p >> 4) == 14 ? 3 : (*p >> 3) == 30 ? 4 : 0;
        if (!n || (n == 2 && *p < 0xC2)) return 0;
        unsigned cp = n == 1 ? *p : (unsigned)(*p & (0x7F >> n));
        for (int i = 1; i < n; ++i) {
            if ((p[i] & 0xC0) != 0x80) return 0;
            cp = (cp << 6) | (p[i] & 0x3Fu);
        }
        if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF))
            return 0;
        p += n;
    }
    return 1;
}

static void test_json_utf8(void **state)
{
    (void)state;
    assert_string_equal(json_of("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
    assert_string_equal(json_of("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"), "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\""); /* é € 😀 */
    assert_string_equal(json_of("caf\xe9"), "\"caf\\u00e9\"");               /* Latin-1 é */
    assert_string_equal(json_of("\xc3"), "\"\\u00c3\"");                       /* truncated */
    assert_string_equal(json_of("\xc0\xaf"), "\"\\u00c0\\u00af\"");            /* overlong '/' */
    assert_string_equal(json_of("\xed\xa0\x80"), "\"\\u00ed\\u00a0\\u0080\""); /* a surrogate */
    assert_string_equal(json_of("\xf4\x90\x80\x80"), "\"\\u00f4\\u0090\\u0080\\u0080\""); /* > U+10FFFF */
    assert_string_equal(json_of("\x7f\x01"), "\"\\u007f\\u0001\"");
    /* every byte string of length 1..3 over a mix of bytes: the output is valid UTF-8 */
    static const unsigned char bytes[] = { 'a', 0x01, 0x7F, 0x80, 0xBF, 0xC0, 0xC2, 0xDF, 0xE0, 0xED, 0xEF, 0xF0, 0xF4, 0xF5, 0xFF, 0xA0 };
    const int nb = (int)sizeof bytes;
    for (int i = 0; i < nb; ++i)
        for (int j = 0; j < nb; ++j)
            for (int k = 0; k < nb; ++k) {
                const char s[4] = { (char)bytes[i], (char)bytes[j], (char)bytes[k], 0 };
                if (!valid_utf8(json_of(s))) fail_msg("invalid UTF-8 out of %02x %02x %02x", bytes[i], bytes[j], bytes[k]);
            }
}

static char why[512]; /* the last refusal's reason */

static char **last_out; /* the previous norm()'s vector: freed by the next call */

static int norm(const char *cmd, int argc, const char **argv, char ***out)
{
    int n;
    free(last_out);
    last_out = NULL;
    why[0] = '\0';
    const int rc = cli_normalize(cmd, argc, (char **)argv, &n, out, why, sizeof why);
    if (rc) assert_true(why[0] != '\0'); /* a refusal says why */
    if (!rc) last_out = *out;
    return rc ? -1 : n;
}

static void test_conventions(void **state)
{
    (void)state;
    char **o;
    const char *a1[] = { "seam", "--speed=10mm/s", "--dt", "50ms", "--seam=line A=0,0,0 B=1,0,0", "--json", "--weave", "sine amp=2mm", NULL };
    assert_int_equal(norm("seam", 8, a1, &o), 10);
    assert_string_equal(o[1], "--speed");
    assert_string_equal(o[2], "0.01");
    assert_string_equal(o[3], "--dt");
    assert_string_equal(o[4], "0.050000000000000003");
    assert_string_equal(o[6], "line A=0,0,0 B=1,0,0"); /* K_NONE: as given */
    assert_string_equal(o[7], "--json");
    assert_string_equal(o[9], "sine amp=2mm");      /* spec values: their own parser */
    assert_null(o[10]);
    /* a bare number is passed as written (pi forms too) */
    const char *a2[] = { "run", "--start-tol-rad", "pi/180", "--abort-error", "2mm", "--inject", "stop@1", "--inject", "quickstop@2", NULL };
    assert_int_equal(norm("run", 9, a2, &o), 9);
    assert_string_equal(o[2], "pi/180");
    assert_string_equal(o[4], "0.002");
    /* lists: every element; a pose: lengths then angles */
    const char *a3[] = { "ik", "--target", "300mm,0.1,-5cm", NULL };
    assert_int_equal(norm("ik", 3, a3, &o), 3);
    assert_string_equal(o[2], "0.29999999999999999,0.1,-0.050000000000000003");
    const char *a4[] = { "ik", "--pose=0.3,0,400mm,0,90deg,0", NULL };
    assert_int_equal(norm("ik", 2, a4, &o), 3);
    assert_string_equal(o[2], "0.3,0,0.40000000000000002,0,1.5707963267948966,0");
    const char *a5[] = { "path", "--line", "0,0,10mm:1,2,3", NULL };
    assert_int_equal(norm("path", 3, a5, &o), 3);
    assert_string_equal(o[2], "0,0,0.01:1,2,3");
    /* --volts takes the values up to the next option, and may repeat */
    const char *a6[] = { "sim", "--volts=1=2", "2=3", "--volts", "3=1", "--duration", "2min", NULL };
    assert_int_equal(norm("sim", 7, a6, &o), 8);
    assert_string_equal(o[2], "1=2");
    assert_string_equal(o[3], "2=3");
    assert_string_equal(o[7], "120");
    /* unknown options pass through for the command to name */
    const char *a7[] = { "seam", "--bogus=1", NULL };
    assert_int_equal(norm("seam", 2, a7, &o), 2);
    assert_string_equal(o[1], "--bogus=1");
    /* refusals (usage, exit 2) */
    const char *b1[] = { "seam", "--speed", "1", "--speed=2", NULL };
    assert_int_equal(norm("seam", 4, b1, &o), -1); /* repeated */
    assert_string_equal(why, "--speed given twice: give it once (see weldtrack seam --help)");
    const char *b2[] = { "seam", "--json=yes", NULL };
    assert_int_equal(norm("seam", 2, b2, &o), -1); /* a flag with a value */
    const char *b3[] = { "seam", "--speed", "10deg", NULL };
    assert_int_equal(norm("seam", 3, b3, &o), -1); /* not a speed */
    assert_non_null(strstr(why, "--speed: '10deg': 'deg' is not a unit of speed"));
    const char *b4[] = { "run", "--torch", "work=1", "--torch", "travel=2", NULL };
    assert_int_equal(norm("run", 5, b4, &o), -1);
    /* every option row belongs to a command of the table, once */
    for (int i = 0; i < cli_n_opts; ++i) {
        int cmd = 0;
        for (int k = 0; k < cli_n_commands; ++k) cmd |= !strcmp(cli_commands[k].name, cli_opts[i].cmd);
        assert_true(cmd);
        assert_ptr_equal(cli_opt_find(cli_opts[i].cmd, cli_opts[i].name), &cli_opts[i]);
        assert_int_equal(strncmp(cli_opts[i].name, "--", 2), 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_quantities),
        cmocka_unit_test(test_robot_file_units_and_range),
        cmocka_unit_test(test_text_files),
        cmocka_unit_test(test_json_utf8),
        cmocka_unit_test(test_conventions),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
