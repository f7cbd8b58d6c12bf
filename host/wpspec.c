/* wpspec.c — the actual workpiece and the joint geometry as text (wpspec.h). */
#include "wpspec.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cli.h" /* cli_parse_vec: the shared number parser (robotfile.h wt_parse_number) */
#include "kvlist.h"

#define DEG (M_PI / 180.0)

static const char *const joint_words[WT_JOINT_KIND_COUNT] = { "fillet", "lap", "butt", "vgroove", "surfaces" };

int wt_joint_kind_parse(const char *word, wt_joint_kind *k)
{
    for (int i = 0; i < WT_JOINT_KIND_COUNT; ++i)
        if (word && !strcmp(word, joint_words[i])) {
            *k = (wt_joint_kind)i;
            return 0;
        }
    return -1;
}

static int why_fail(char *why, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int why_fail(char *why, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, n, fmt, ap);
    va_end(ap);
    return -1;
}

int wt_joint_resolve(wt_seam_kind seam, const wt_joint_given *g, wt_joint_def *j, const char **key, char *why,
                     size_t whylen)
{
    const int sectioned = seam == WT_SEAM_LINE || seam == WT_SEAM_ARC || seam == WT_SEAM_HELIX;
    memset(j, 0, sizeof *j);
    *key = "joint";
    if (!sectioned) {
        j->kind = WT_JOINT_SURFACES;
        if (g->kind_set || g->angle_set || g->gap_set || g->thickness_set) {
            *key = g->kind_set ? "joint" : g->angle_set ? "joint_angle" : g->gap_set ? "gap" : "thickness";
            return why_fail(why, whylen, "a %s seam's joint is its own surfaces: drop %s=", wt_seam_kind_str(seam),
                            *key);
        }
        return 0;
    }
    j->kind = g->kind_set ? g->kind : WT_JOINT_FILLET;
    if (j->kind == WT_JOINT_SURFACES)
        return why_fail(why, whylen, "joint=surfaces is the joint of saddle, curve, intersect and passes seams; "
                                     "a %s takes fillet, lap, butt or vgroove", wt_seam_kind_str(seam));
    j->angle_rad = j->kind == WT_JOINT_VGROOVE ? 60 * DEG : j->kind == WT_JOINT_FILLET ? 90 * DEG : 0;
    j->gap_m = j->kind == WT_JOINT_BUTT ? 0.001 : 0;
    j->thickness_m = j->kind == WT_JOINT_LAP ? 0.003 : j->kind == WT_JOINT_FILLET ? 0 : 0.01;
    if (g->angle_set) {
        *key = "joint_angle";
        if (j->kind != WT_JOINT_FILLET && j->kind != WT_JOINT_VGROOVE)
            return why_fail(why, whylen, "joint_angle= applies to fillet and vgroove joints, not %s",
                            joint_words[j->kind]);
        const double lo = j->kind == WT_JOINT_FILLET ? 20 : 10, hi = j->kind == WT_JOINT_FILLET ? 160 : 150;
        if (!(g->angle_rad >= lo * DEG - 1e-12 && g->angle_rad <= hi * DEG + 1e-12))
            return why_fail(why, whylen, "must be in [%g, %g] degrees for a %s", lo, hi, joint_words[j->kind]);
        j->angle_rad = g->angle_rad;
    }
    if (g->gap_set) {
        *key = "gap";
        if (j->kind != WT_JOINT_BUTT && j->kind != WT_JOINT_VGROOVE)
            return why_fail(why, whylen, "gap= (the root gap) applies to butt and vgroove joints, not %s",
                            joint_words[j->kind]);
        if (!(g->gap_m >= 0 && g->gap_m <= 0.01)) return why_fail(why, whylen, "must be in [0, 0.01] m");
        if (j->kind == WT_JOINT_BUTT && !(g->gap_m > 0))
            return why_fail(why, whylen, "a square butt joint needs a gap > 0 (a closed butt has no profile to track)");
        j->gap_m = g->gap_m;
    }
    if (g->thickness_set) {
        *key = "thickness";
        if (j->kind == WT_JOINT_FILLET)
            return why_fail(why, whylen, "thickness= applies to lap, butt and vgroove joints, not fillet");
        if (!(g->thickness_m > 0 && g->thickness_m <= 0.1)) return why_fail(why, whylen, "must be in (0, 0.1] m");
        j->thickness_m = g->thickness_m;
    }
    return 0;
}

void wt_wp_def_default(wt_wp_def *w) { memset(w, 0, sizeof *w); }

int wt_wp_def_is_nominal(const wt_wp_def *w)
{
    const double *v = (const double *)w;
    for (size_t i = 0; i < sizeof *w / sizeof(double); ++i)
        if (v[i] != 0) return 0;
    return 1;
}

/* ------------------------------------------------------------ --workpiece */

enum { K_OFFSET, K_ROT, K_BOW, K_BOW_LAT, K_WAVE, K_WAVE_V, K_GAP, K_COUNT };
static const char *const wp_keys[K_COUNT + 1] = { "offset", "rot", "bow", "bow_lat", "wave", "wave_v", "gap", NULL };
static const int wp_nvals[K_COUNT] = { 3, 3, 1, 1, 2, 2, 1 };

typedef struct {
    const char *where;
    int line;
    char *err;
    size_t errlen;
} wctx;

static int wfail(const wctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int wfail(const wctx *c, const char *fmt, ...)
{
    char msg[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->where && c->line > 0) snprintf(c->err, c->errlen, "%s:%d: workpiece: %s", c->where, c->line, msg);
    else if (c->where) snprintf(c->err, c->errlen, "%s: workpiece: %s", c->where, msg);
    else snprintf(c->err, c->errlen, "workpiece: %s", msg);
    return -1;
}

static int apply(const wctx *c, int k, const char *key, const char *val, const double *v, wt_wp_def *w)
{
    switch (k) {
    case K_OFFSET:
        if (!(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) <= 0.1))
            return wfail(c, "%s=%s: |offset| must be <= 0.1 m (a larger one is a placement: use the seam's origin=)",
                         key, val);
        memcpy(w->offset_m, v, 3 * sizeof(double));
        return 0;
    case K_ROT:
        if (!(sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) <= 45.0 + 1e-12))
            return wfail(c, "%s=%s: |rot| must be <= 45 degrees (a rotation vector in degrees)", key, val);
        for (int i = 0; i < 3; ++i) w->rot_rad[i] = v[i] * DEG;
        return 0;
    case K_BOW:
    case K_BOW_LAT:
    case K_GAP:
        if (!(fabs(v[0]) <= 0.05)) return wfail(c, "%s=%s: must be within ±0.05 m", key, val);
        *(k == K_BOW ? &w->bow_m : k == K_BOW_LAT ? &w->bow_lat_m : &w->gap_m) = v[0];
        return 0;
    case K_WAVE:
    case K_WAVE_V:
        if (!(fabs(v[0]) <= 0.05)) return wfail(c, "%s=%s: the amplitude must be within ±0.05 m", key, val);
        if (!(v[1] > 0)) return wfail(c, "%s=%s: the wavelength must be > 0 m", key, val);
        if (!(fabs(v[0]) * 2 * M_PI / v[1] <= 0.5))
            return wfail(c, "%s=%s: too steep (2π·A/LAMBDA must be <= 0.5: a distortion, not a zigzag)", key, val);
        if (k == K_WAVE) { w->wave_m = v[0]; w->wave_len_m = v[1]; }
        else { w->wave_v_m = v[0]; w->wave_v_len_m = v[1]; }
        return 0;
    default: return wfail(c, "internal: key %d", k);
    }
}

int wt_wpspec_parse(const char *text, const char *where, int line, wt_wp_def *w, unsigned *seen, char *err,
                    size_t errlen)
{
    const wctx c = { where, line, err, errlen };
    if (!text) return wfail(&c, "no spec");
    const char *s = text;
    int ntok = 0, r;
    char tok[256], known[120];
    wt_kv_names(wp_keys, known, sizeof known);
    while ((r = wt_kv_word(&s, tok, sizeof tok)) != 0) {
        if (r < 0) return wfail(&c, "a word longer than %zu characters", sizeof tok - 1);
        ++ntok;
        char word[256], *key, *val;
        memcpy(word, tok, sizeof word);
        if (wt_kv_split(word, &key, &val)) return wfail(&c, "'%s': expected key=value", tok);
        const int k = wt_kv_find(key, wp_keys);
        if (k < 0) return wfail(&c, "unknown key '%s' (known: %s)", key, known);
        if (*seen & (1u << k)) return wfail(&c, "%s= given twice", key);
        *seen |= 1u << k;
        double v[3];
        char why[160];
        if (cli_parse_vec(val, v, wp_nvals[k], wp_nvals[k], NULL, why, sizeof why))
            return wfail(&c, "%s=%s: %s", key, val, why);
        if (apply(&c, k, key, val, v, w)) return -1;
    }
    if (ntok == 0) return wfail(&c, "empty (expected key=value …: %s)", known);
    return 0;
}
