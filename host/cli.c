#include "cli.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cli_err(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "weldtrack %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int cli_parse_num(const char *s, double *v)
{
    double x;
    if (!s || !*s || wt_parse_number(s, &x) != WT_NUM_OK || fabs(x) > FLT_MAX) return -1;
    *v = x;
    return 0;
}

/* Why s is not a number cli_parse_num takes. */
static void num_why(const char *s, char *why, size_t whylen)
{
    double x;
    const int r = wt_parse_number(s, &x);
    if (r == WT_NUM_OK) snprintf(why, whylen, "'%s' is out of range (|v| > %g does not fit the firmware's float)", s, (double)FLT_MAX);
    else wt_qty_why(r, s, WT_Q_NONE, why, whylen);
}

int cli_parse_int(const char *s, long lo, long hi, long *v)
{
    if (!s || !*s) return -1;
    char *end;
    errno = 0;
    const long x = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || x < lo || x > hi) return -1;
    *v = x;
    return 0;
}

int cli_parse_vec(const char *s, double *v, int want, int max, int *n, char *why, size_t whylen)
{
    if (!s) { snprintf(why, whylen, "missing value"); return -1; }
    char buf[1024];
    if (strlen(s) >= sizeof buf) { snprintf(why, whylen, "value too long"); return -1; }
    strcpy(buf, s);
    int cnt = 0;
    const int cap = want >= 0 ? want : max;
    char *save = NULL;
    if (buf[0] == '\0' || buf[0] == ',' || buf[strlen(buf) - 1] == ',' || strstr(buf, ",,")) {
        snprintf(why, whylen, "'%s' is not a comma-separated list of numbers", s);
        return -1;
    }
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (cnt >= cap) {
            snprintf(why, whylen, "'%s' has more than %d values", s, cap);
            return -1;
        }
        if (cli_parse_num(t, &v[cnt])) {
            num_why(t, why, whylen);
            return -1;
        }
        ++cnt;
    }
    if (want >= 0 && cnt != want) {
        snprintf(why, whylen, "'%s' has %d value%s, expected %d", s, cnt, cnt == 1 ? "" : "s", want);
        return -1;
    }
    if (n) *n = cnt;
    return 0;
}

int cli_load_robot_why(const char *name, const char *file, wt_robot_desc *out, char *why, size_t whylen)
{
    if ((name && file) || (!name && !file)) {
        snprintf(why, whylen, "give exactly one of --robot NAME (%s) or --robot-file F", cli_robot_list());
        return -1;
    }
    return name ? wt_robot_preset(name, out, why, whylen) : wt_robotfile_load(file, out, why, whylen);
}

int cli_load_robot(const char *cmd, const char *name, const char *file, wt_robot_desc *out)
{
    char err[512];
    if (cli_load_robot_why(name, file, out, err, sizeof err)) {
        cli_err(cmd, "%s", err);
        return -1;
    }
    return 0;
}

const char *cli_robot_list(void)
{
    static char list[256];
    if (!list[0]) {
        for (int i = 0; wt_robot_preset_names[i]; ++i) {
            if (i) strncat(list, ", ", sizeof list - strlen(list) - 1);
            strncat(list, wt_robot_preset_names[i], sizeof list - strlen(list) - 1);
        }
    }
    return list;
}
