/* sensorspec.c — `--sensor "laser key=value …"` (sensorspec.h). */
#include "sensorspec.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "kvlist.h"

#define DEG (M_PI / 180.0)

void wt_laser_cfg_default(wt_laser_cfg *c)
{
    memset(c, 0, sizeof *c);
    c->lookahead_m = 0.03;
    c->standoff_m = 0.08;
    c->rate_hz = 200;
    c->latency_s = 0.01;
    c->noise_m = 3e-5;
    c->outliers = 0;
    c->dropout = 0.01;
    c->fov_m = 0.02;
    c->points = 640;
    c->range_m = 0.04;
    c->max_incidence_rad = 80 * DEG;
    c->seed = 1;
    c->max_corr_m = 0.01;
    c->lost_after_m = 0.01;
    c->seek = 1;
}

static int sfail(char *err, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int sfail(char *err, size_t n, const char *fmt, ...)
{
    char msg[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(err, n, "--sensor: %s", msg);
    return -1;
}

enum { K_LOOK, K_STAND, K_RATE, K_LAT, K_NOISE, K_OUT, K_DROP, K_FOV, K_POINTS, K_RANGE, K_INC, K_SEED, K_MAXC,
       K_LOST, K_SEEK, K_N };
static const char *const keys[K_N + 1] = { "lookahead", "standoff", "rate",     "latency",    "noise",
                                           "outliers",  "dropout",  "fov",      "points",     "range",
                                           "incidence", "seed",     "max_corr", "lost_after", "seek", NULL };
static const struct { double lo, hi; const char *unit; } bounds[K_N] = {
    { 0.005, 0.1, "m" }, { 0.02, 0.3, "m" }, { 10, 1000, "Hz" }, { 0, 0.2, "s" }, { 0, 1e-3, "m" }, { 0, 0.5, "" },
    { 0, 0.9, "" },     { 0.002, 0.2, "m" }, { 16, WT_LASER_MAX_POINTS, "" }, { 0, 0.6, "m" }, { 0, 90, "degrees" },
    { 0, 9007199254740992.0, "" }, { 1e-4, 0.05, "m" }, { 1e-3, 0.1, "m" }, { 0, 1, "" },
};

int wt_sensorspec_parse(const char *text, wt_laser_cfg *c, char *err, size_t errlen)
{
    wt_laser_cfg_default(c);
    if (!text) return sfail(err, errlen, "no spec");
    const char *s = text;
    char word[256], known[160];
    wt_kv_names(keys, known, sizeof known);
    int r = wt_kv_word(&s, word, sizeof word);
    if (r == 0) return sfail(err, errlen, "empty (expected 'laser key=value …')");
    if (r < 0 || strcmp(word, "laser"))
        return sfail(err, errlen, "unknown sensor kind '%s' (known: laser)", word);
    unsigned seen = 0;
    while ((r = wt_kv_word(&s, word, sizeof word)) != 0) {
        if (r < 0) return sfail(err, errlen, "a word longer than %zu characters", sizeof word - 1);
        char tok[256], *key, *val;
        memcpy(tok, word, sizeof tok);
        if (wt_kv_split(tok, &key, &val)) return sfail(err, errlen, "'%s': expected key=value", word);
        const int k = wt_kv_find(key, keys);
        if (k < 0) return sfail(err, errlen, "unknown key '%s' (known: %s)", key, known);
        if (seen & (1u << k)) return sfail(err, errlen, "%s= given twice", key);
        seen |= 1u << k;
        double v;
        if (cli_parse_num(val, &v)) return sfail(err, errlen, "%s=%s: not a finite number", key, val);
        const int open_lo = k == K_RANGE || k == K_INC;
        if (!((open_lo ? v > bounds[k].lo : v >= bounds[k].lo) && v <= bounds[k].hi))
            return sfail(err, errlen, "%s=%s: must be in %s%g, %g] %s", key, val, open_lo ? "(" : "[", bounds[k].lo,
                         bounds[k].hi, bounds[k].unit);
        if ((k == K_POINTS || k == K_SEED || k == K_SEEK) && v != floor(v))
            return sfail(err, errlen, "%s=%s: must be an integer", key, val);
        switch (k) {
        case K_LOOK: c->lookahead_m = v; c->lookahead_given = 1; break;
        case K_STAND: c->standoff_m = v; break;
        case K_RATE: c->rate_hz = v; break;
        case K_LAT: c->latency_s = v; break;
        case K_NOISE: c->noise_m = v; break;
        case K_OUT: c->outliers = v; break;
        case K_DROP: c->dropout = v; break;
        case K_FOV: c->fov_m = v; break;
        case K_POINTS: c->points = (int)v; break;
        case K_RANGE: c->range_m = v; break;
        case K_INC: c->max_incidence_rad = v * DEG; break;
        case K_SEED: c->seed = (uint64_t)v; break;
        case K_MAXC: c->max_corr_m = v; break;
        case K_LOST: c->lost_after_m = v; break;
        case K_SEEK: c->seek = (int)v; break;
        default: break;
        }
    }
    if (!(c->range_m < 2 * c->standoff_m))
        return sfail(err, errlen, "range=%g: must be below twice the standoff (%g m)", c->range_m, c->standoff_m);
    if (!(c->fov_m < 2 * c->standoff_m))
        return sfail(err, errlen, "fov=%g: must be below twice the standoff (%g m)", c->fov_m, c->standoff_m);
    return 0;
}

double wt_laser_mount_lookahead(const double M[16])
{
    /* origin o = M[3], M[7], M[11]; axis z_s = column 2 */
    const double oz = M[11], zz = M[10];
    if (!(fabs(zz) > 1e-9)) return NAN;
    const double lam = -oz / zz;
    return M[3] + lam * M[2];
}

int wt_sensorspec_mount(wt_laser_cfg *c, const wt_robot_desc *d, char *err, size_t errlen)
{
    if (d && d->has_sensor_mount) {
        const double la = wt_laser_mount_lookahead(d->sensor_mount);
        if (c->lookahead_given && !(fabs(la - c->lookahead_m) <= 1e-3))
            return sfail(err, errlen,
                         "lookahead=%g disagrees with the robot file's calibrated sensor_mount (its look-ahead is %g m): "
                         "drop lookahead= or fix the mount",
                         c->lookahead_m, la);
        memcpy(c->mount, d->sensor_mount, sizeof c->mount);
        if (isfinite(la)) c->lookahead_m = la;
    } else {
        /* sensor x = tool y, y = −tool x, z = tool z; origin (lookahead, 0, −standoff) */
        const double M[16] = { 0, -1, 0, c->lookahead_m, 1, 0, 0, 0, 0, 0, 1, -c->standoff_m, 0, 0, 0, 1 };
        memcpy(c->mount, M, sizeof M);
    }
    c->has_mount = 1;
    return 0;
}
