/* units.c — numbers and quantities as people type them (units.h). */
#include "units.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

typedef struct {
    const char *name;
    double factor; /* SI per unit */
} unit_t;

static const unit_t u_length[] = { { "m", 1.0 }, { "cm", 1e-2 }, { "mm", 1e-3 }, { "um", 1e-6 }, { "in", 0.0254 }, { NULL, 0 } };
static const unit_t u_speed[] = { { "m/s", 1.0 },           { "cm/s", 1e-2 },          { "mm/s", 1e-3 },
                                  { "m/min", 1.0 / 60 },    { "cm/min", 1e-2 / 60 },   { "mm/min", 1e-3 / 60 },
                                  { "in/min", 0.0254 / 60 }, { NULL, 0 } };
static const unit_t u_angle[] = { { "rad", 1.0 }, { "mrad", 1e-3 }, { "deg", PI / 180 }, { NULL, 0 } };
static const unit_t u_angular_speed[] = { { "rad/s", 1.0 }, { "deg/s", PI / 180 }, { NULL, 0 } };
static const unit_t u_time[] = { { "s", 1.0 }, { "ms", 1e-3 }, { "min", 60.0 }, { NULL, 0 } };
static const unit_t u_frequency[] = { { "Hz", 1.0 }, { "kHz", 1e3 }, { NULL, 0 } };
/* "\xc2\xb2", "\xc2\xb3": UTF-8 superscript two and three, as people paste them */
static const unit_t u_accel[] = { { "m/s^2", 1.0 }, { "cm/s^2", 1e-2 },  { "mm/s^2", 1e-3 }, { "m/s\xc2\xb2", 1.0 },
                                  { "cm/s\xc2\xb2", 1e-2 }, { "mm/s\xc2\xb2", 1e-3 }, { NULL, 0 } };
static const unit_t u_jerk[] = { { "m/s^3", 1.0 }, { "cm/s^3", 1e-2 },  { "mm/s^3", 1e-3 }, { "m/s\xc2\xb3", 1.0 },
                                 { "cm/s\xc2\xb3", 1e-2 }, { "mm/s\xc2\xb3", 1e-3 }, { NULL, 0 } };
static const unit_t u_none[] = { { NULL, 0 } };

static const struct {
    const unit_t *units;
    const char *name, *list;
} kinds[WT_Q_KIND_COUNT] = {
    [WT_Q_NONE] = { u_none, "number", "" },
    [WT_Q_LENGTH] = { u_length, "length", "m, cm, mm, um, in" },
    [WT_Q_SPEED] = { u_speed, "speed", "m/s, cm/s, mm/s, m/min, cm/min, mm/min, in/min" },
    [WT_Q_ANGLE] = { u_angle, "angle", "rad, mrad, deg" },
    [WT_Q_ANGULAR_SPEED] = { u_angular_speed, "angular speed", "rad/s, deg/s" },
    [WT_Q_TIME] = { u_time, "time", "s, ms, min" },
    [WT_Q_FREQUENCY] = { u_frequency, "frequency", "Hz, kHz" },
    [WT_Q_ACCEL] = { u_accel, "acceleration", "m/s^2, cm/s^2, mm/s^2" },
    [WT_Q_JERK] = { u_jerk, "jerk", "m/s^3, cm/s^3, mm/s^3" },
};

static int digit(char c) { return c >= '0' && c <= '9'; }

/* End of the longest decimal literal at p ([+-] digits [. digits] [e [+-] digits],
 * or .digits), or p if there is none. */
static const char *scan_decimal(const char *p)
{
    const char *q = p;
    if (*q == '+' || *q == '-') ++q;
    const char *m = q;
    while (digit(*q)) ++q;
    int nd = (int)(q - m);
    if (*q == '.') {
        ++q;
        const char *f = q;
        while (digit(*q)) ++q;
        nd += (int)(q - f);
    }
    if (nd == 0) return p;
    if (*q == 'e' || *q == 'E') {
        const char *e = q + 1;
        if (*e == '+' || *e == '-') ++e;
        if (digit(*e)) {
            while (digit(*e)) ++e;
            q = e;
        }
    }
    return q;
}

/* The decimal literal [p, end): WT_NUM_OK or WT_NUM_RANGE (overflow). */
static int decimal_value(const char *p, const char *end, double *v)
{
    char buf[128];
    const size_t n = (size_t)(end - p);
    if (n >= sizeof buf) return WT_NUM_JUNK;
    memcpy(buf, p, n);
    buf[n] = '\0';
    errno = 0;
    const double x = strtod(buf, NULL);
    if (errno == ERANGE && fabs(x) > 1.0) return WT_NUM_RANGE; /* overflow; underflow is a number */
    if (!isfinite(x)) return WT_NUM_RANGE;
    *v = x;
    return WT_NUM_OK;
}

/* "inf", "infinity", "nan" with an optional sign, any case: numbers, but not finite ones. */
static int nonfinite_word(const char *s)
{
    if (*s == '+' || *s == '-') ++s;
    static const char *const w[] = { "inf", "infinity", "nan" };
    for (int i = 0; i < 3; ++i) {
        size_t k = 0;
        while (w[i][k] && (s[k] | 0x20) == w[i][k]) ++k;
        if (!w[i][k] && !s[k]) return 1;
    }
    return 0;
}

/* A number at s; *end after it. */
static int scan_number(const char *s, const char **end, double *out)
{
    const char *p = s;
    if (nonfinite_word(s)) return WT_NUM_RANGE;
    double sign = 1.0;
    const char *lit = scan_decimal(p);
    /* "k*pi…" or a plain literal */
    if (lit != p && strncmp(lit, "*pi", 3) != 0) {
        *end = lit;
        return decimal_value(p, lit, out);
    }
    double k = 1.0;
    if (lit != p) {
        const int r = decimal_value(p, lit, &k);
        if (r) return r;
        p = lit + 1; /* at "pi" */
    } else if (*p == '+' || *p == '-') {
        if (*p == '-') sign = -1.0;
        ++p;
    }
    if (strncmp(p, "pi", 2) != 0) return WT_NUM_JUNK;
    p += 2;
    double m = 1.0;
    if (*p == '/') {
        const char *d = scan_decimal(p + 1);
        if (d == p + 1 || p[1] == '+' || p[1] == '-') return WT_NUM_JUNK;
        const int r = decimal_value(p + 1, d, &m);
        if (r) return r;
        if (!(fabs(m) > 0.0)) return WT_NUM_JUNK;
        p = d;
    }
    const double v = sign * k * PI / m;
    if (!isfinite(v)) return WT_NUM_RANGE;
    *out = v;
    *end = p;
    return WT_NUM_OK;
}

int wt_parse_number(const char *s, double *out)
{
    if (!s || !out) return WT_NUM_JUNK;
    const char *end = s;
    double v;
    const int r = scan_number(s, &end, &v);
    if (r) return r;
    if (*end != '\0') return WT_NUM_JUNK;
    *out = v;
    return WT_NUM_OK;
}

int wt_parse_quantity(const char *s, wt_qty q, double bare_factor, double *si)
{
    if (!s || !si || (unsigned)q >= WT_Q_KIND_COUNT) return WT_NUM_JUNK;
    const char *end = s;
    double v;
    const int r = scan_number(s, &end, &v);
    if (r) return r;
    double f = bare_factor;
    if (*end) {
        f = 0;
        for (const unit_t *u = kinds[q].units; u->name; ++u)
            if (!strcmp(end, u->name)) f = u->factor;
        if (!(f > 0)) return WT_NUM_UNIT;
    }
    const double x = v * f;
    if (!isfinite(x)) return WT_NUM_RANGE;
    *si = x;
    return WT_NUM_OK;
}

const char *wt_qty_units(wt_qty q) { return (unsigned)q < WT_Q_KIND_COUNT ? kinds[q].list : ""; }

const char *wt_qty_name(wt_qty q) { return (unsigned)q < WT_Q_KIND_COUNT ? kinds[q].name : "?"; }

void wt_qty_why(int rc, const char *s, wt_qty q, char *why, size_t whylen)
{
    if (rc == WT_NUM_RANGE) {
        snprintf(why, whylen, "'%s' is not a finite number (out of range)", s);
    } else if (rc == WT_NUM_UNIT) {
        const char *end = s;
        double v;
        scan_number(s, &end, &v);
        if (q == WT_Q_NONE) snprintf(why, whylen, "'%s': a plain number, without a unit, is expected here", s);
        else snprintf(why, whylen, "'%s': '%s' is not a unit of %s (%s)", s, end, wt_qty_name(q), wt_qty_units(q));
    } else {
        snprintf(why, whylen, "'%s' is not a number", s);
    }
}
