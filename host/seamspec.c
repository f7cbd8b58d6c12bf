/* seamspec.c — seam and weave specs as text (see seamspec.h, docs/seams.md). */
#include "seamspec.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "robotfile.h" /* wt_parse_number */
#include "seam_points.h"
#include "textfile.h"
#include "wt_linalg.h"

#define DEG (M_PI / 180.0)
#define MAXPAIRS 96
#define MAXKNOWN 64

typedef struct {
    char key[40];
    char val[256];
    int line;
    int used;
} pair_t;

typedef struct {
    const char *where;       /* file name or NULL */
    const char *kind;
    pair_t p[MAXPAIRS];
    int n;
    int kind_line;
    const char *known[MAXKNOWN];
    int nknown;
    char *err;
    size_t errlen;
} P;

static int perr(P *ps, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int perr(P *ps, int line, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (ps->where && line > 0) snprintf(ps->err, ps->errlen, "%s:%d: %s: %s", ps->where, line, ps->kind, msg);
    else if (ps->where) snprintf(ps->err, ps->errlen, "%s: %s: %s", ps->where, ps->kind, msg);
    else snprintf(ps->err, ps->errlen, "%s: %s", ps->kind, msg);
    return -1;
}

static void know(P *ps, const char *k)
{
    for (int i = 0; i < ps->nknown; ++i)
        if (!strcmp(ps->known[i], k)) return;
    if (ps->nknown < MAXKNOWN) ps->known[ps->nknown++] = k;
}

static pair_t *find(P *ps, const char *k)
{
    know(ps, k);
    for (int i = 0; i < ps->n; ++i)
        if (!strcmp(ps->p[i].key, k)) {
            ps->p[i].used = 1;
            return &ps->p[i];
        }
    return NULL;
}

enum { C_ANY = 0, C_POS, C_NONNEG, C_NONZERO };

static int check_cons(P *ps, const pair_t *q, double v, int cons)
{
    if (cons == C_POS && !(v > 0)) return perr(ps, q->line, "%s=%s: must be > 0", q->key, q->val);
    if (cons == C_NONNEG && !(v >= 0)) return perr(ps, q->line, "%s=%s: must be >= 0", q->key, q->val);
    if (cons == C_NONZERO && v == 0) return perr(ps, q->line, "%s=%s: must not be 0", q->key, q->val);
    return 0;
}

/* 1 present, 0 absent, -1 error */
static int g_num(P *ps, const char *k, double *v, int cons)
{
    pair_t *q = find(ps, k);
    if (!q) return 0;
    const int r = wt_parse_number(q->val, v);
    if (r == -2) return perr(ps, q->line, "%s=%s: not a finite number", q->key, q->val);
    if (r) return perr(ps, q->line, "%s=%s: not a number", q->key, q->val);
    if (check_cons(ps, q, *v, cons)) return -1;
    return 1;
}

/* A quantity of kind q (bare numbers times bare): 1 present, 0 absent, -1 error */
static int g_qty(P *ps, const char *k, wt_qty q, double bare, double *v, int cons)
{
    pair_t *p = find(ps, k);
    if (!p) return 0;
    const int r = wt_parse_quantity(p->val, q, bare, v);
    if (r == WT_NUM_RANGE) return perr(ps, p->line, "%s=%s: not a finite number (out of range)", p->key, p->val);
    if (r == WT_NUM_UNIT)
        return perr(ps, p->line, "%s=%s: not in a unit of %s (%s)", p->key, p->val, wt_qty_name(q), wt_qty_units(q));
    if (r) return perr(ps, p->line, "%s=%s: not a number", p->key, p->val);
    if (check_cons(ps, p, *v, cons)) return -1;
    return 1;
}

/* A comma list of quantities of kind q (WT_Q_NONE: plain numbers; bare numbers SI). */
static int g_vecq(P *ps, const char *k, wt_qty qk, double *v, int n_min, int n_max, int *n_got)
{
    pair_t *q = find(ps, k);
    if (!q) return 0;
    char buf[256];
    snprintf(buf, sizeof buf, "%s", q->val);
    if (!buf[0] || buf[0] == ',' || buf[strlen(buf) - 1] == ',' || strstr(buf, ",,"))
        return perr(ps, q->line, "%s=%s: not a comma-separated list of numbers", q->key, q->val);
    int cnt = 0;
    char *save = NULL;
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (cnt >= n_max)
            return perr(ps, q->line, "%s=%s: has more than %d values", q->key, q->val, n_max);
        const int r = wt_parse_quantity(t, qk, 1.0, &v[cnt]);
        if (r == WT_NUM_RANGE) return perr(ps, q->line, "%s=%s: '%s' is not a finite number", q->key, q->val, t);
        if (r == WT_NUM_UNIT)
            return perr(ps, q->line, "%s=%s: '%s' is not in a unit of %s (%s)", q->key, q->val, t, wt_qty_name(qk),
                        wt_qty_units(qk));
        if (r) return perr(ps, q->line, "%s=%s: '%s' is not a number", q->key, q->val, t);
        ++cnt;
    }
    if (cnt < n_min) {
        if (n_min == n_max)
            return perr(ps, q->line, "%s=%s: has %d value%s, expected %d", q->key, q->val, cnt, cnt == 1 ? "" : "s",
                        n_min);
        return perr(ps, q->line, "%s=%s: has %d values, expected %d to %d", q->key, q->val, cnt, n_min, n_max);
    }
    if (n_got) *n_got = cnt;
    return 1;
}

static int g_vec(P *ps, const char *k, double *v, int n_min, int n_max, int *n_got)
{
    return g_vecq(ps, k, WT_Q_NONE, v, n_min, n_max, n_got);
}

/* lengths (m, or with a unit: R=50mm) and points of them */
static int g_len(P *ps, const char *k, double *v, int cons) { return g_qty(ps, k, WT_Q_LENGTH, 1.0, v, cons); }
static int g_pt(P *ps, const char *k, double *v, int n_min, int n_max, int *n_got)
{
    return g_vecq(ps, k, WT_Q_LENGTH, v, n_min, n_max, n_got);
}
static int g_pt3(P *ps, const char *k, double v[3]) { return g_pt(ps, k, v, 3, 3, NULL); }

static int g_vec3(P *ps, const char *k, double v[3]) { return g_vec(ps, k, v, 3, 3, NULL); }

/* a unit-less direction: non-zero */
static int g_dir3(P *ps, const char *k, double v[3])
{
    double t[3];
    const int r = g_vec3(ps, k, t);
    if (r <= 0) return r;
    if (!(wt_norm3_f64(t) > 0)) {
        pair_t *q = find(ps, k);
        return perr(ps, q->line, "%s=%s: must be a non-zero vector", q->key, q->val);
    }
    memcpy(v, t, sizeof t);
    return 1;
}

/* angle: KEY in degrees or KEY_rad in radians (not both) */
static int g_ang(P *ps, const char *k, double *v)
{
    static char names[MAXKNOWN][48];
    static int nn;
    char kr[48];
    snprintf(kr, sizeof kr, "%s_rad", k);
    const char *kr_s = NULL;
    for (int i = 0; i < nn; ++i)
        if (!strcmp(names[i], kr)) kr_s = names[i];
    if (!kr_s && nn < MAXKNOWN) {
        snprintf(names[nn], sizeof names[nn], "%s", kr);
        kr_s = names[nn++];
    }
    if (!kr_s) kr_s = "?_rad";
    double d = 0, r = 0;
    const int a = g_qty(ps, k, WT_Q_ANGLE, DEG, &d, C_ANY); /* degrees, or a unit: angle=1.2rad */
    if (a < 0) return -1;
    const int b = g_num(ps, kr_s, &r, C_ANY);
    if (b < 0) return -1;
    if (a && b) {
        pair_t *q = find(ps, kr_s);
        return perr(ps, q->line, "%s and %s given: use one", k, kr_s);
    }
    if (a) *v = d;
    if (b) *v = r;
    return a || b;
}

static int g_int(P *ps, const char *k, long lo, long hi, int *v)
{
    pair_t *q = find(ps, k);
    if (!q) return 0;
    char *end;
    errno = 0;
    const long x = strtol(q->val, &end, 10);
    if (end == q->val || *end || errno == ERANGE) return perr(ps, q->line, "%s=%s: not an integer", q->key, q->val);
    if (x < lo || x > hi) return perr(ps, q->line, "%s=%s: must be in %ld … %ld", q->key, q->val, lo, hi);
    *v = (int)x;
    return 1;
}

static int g_word(P *ps, const char *k, const char *const *words, int *idx)
{
    pair_t *q = find(ps, k);
    if (!q) return 0;
    for (int i = 0; words[i]; ++i)
        if (!strcmp(q->val, words[i])) {
            *idx = i;
            return 1;
        }
    char list[200] = "";
    for (int i = 0; words[i]; ++i) {
        if (i) strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, words[i], sizeof list - strlen(list) - 1);
    }
    return perr(ps, q->line, "%s=%s: must be one of %s", q->key, q->val, list);
}

static int g_bool(P *ps, const char *k, int *v)
{
    static const char *const w[] = { "0", "1", "no", "yes", "false", "true", NULL };
    int i;
    const int r = g_word(ps, k, w, &i);
    if (r > 0) *v = i % 2;
    return r;
}

/* line of key k (or of k_rad), else of the kind word */
static int key_line(P *ps, const char *k)
{
    char kr[48];
    snprintf(kr, sizeof kr, "%s_rad", k);
    for (int i = 0; i < ps->n; ++i)
        if (!strcmp(ps->p[i].key, k) || !strcmp(ps->p[i].key, kr)) return ps->p[i].line;
    return ps->kind_line;
}

static int missing(P *ps, const char *k, const char *why)
{
    return perr(ps, ps->kind_line, "missing key %s= (%s)", k, why);
}

/* Aliased point keys (e.g. p / c / apex; lengths): at most one. */
static int g_vec_alias(P *ps, const char *const *names, double *v, int n_min, int n_max)
{
    int got = 0;
    const char *first = NULL;
    for (int i = 0; names[i]; ++i) {
        double t[3];
        int cnt = 0;
        const int r = g_pt(ps, names[i], t, n_min, n_max, &cnt);
        if (r < 0) return -1;
        if (r) {
            if (got) return perr(ps, key_line(ps, names[i]), "%s= and %s= given: use one", first, names[i]);
            got = 1;
            first = names[i];
            for (int k = 0; k < cnt; ++k) v[k] = t[k];
            for (int k = cnt; k < n_max; ++k) v[k] = 0;
        }
    }
    return got;
}

/* ------------------------------------------------------------ surfaces */

static const char *const surf_words[] = { "plane", "sphere", "cylinder", "cone", "ellipse", "superellipse", NULL };

/* A surface selected by key `sel` (e.g. "s1"), parameters "PREFIX.key".
 * Returns 1 if given, 0 if not (sf untouched), -1 on error. */
static int parse_surface(P *ps, const char *sel, const char *prefix, wt_surface_f64 *sf)
{
    /* prefixed key names, kept for the `known` list: 3 prefixes × 13 names */
    static char keybuf[64][40];
    static int nk;
    int kind;
    const int r = g_word(ps, sel, surf_words, &kind);
    if (r <= 0) {
        /* parameters without a kind? */
        const size_t pl = strlen(prefix);
        for (int i = 0; i < ps->n && r == 0; ++i)
            if (!strncmp(ps->p[i].key, prefix, pl) && ps->p[i].key[pl] == '.')
                return perr(ps, ps->p[i].line, "%s= given without %s=KIND (%s)", ps->p[i].key, sel,
                            "plane, sphere, cylinder, cone, ellipse, superellipse");
        return r;
    }
    /* build the prefixed key names (static storage: they are kept in `known`) */
    const char *base[] = { "p", "c", "apex", "dir", "n", "axis", "R", "angle", "a", "b", "exp", "phi", "flip" };
    const char *K[13];
    for (int i = 0; i < 13; ++i) {
        char want[40];
        snprintf(want, sizeof want, "%s.%s", prefix, base[i]);
        const char *found = NULL;
        for (int j = 0; j < nk; ++j)
            if (!strcmp(keybuf[j], want)) found = keybuf[j];
        if (!found && nk < 64) {
            snprintf(keybuf[nk], sizeof keybuf[nk], "%s", want);
            found = keybuf[nk++];
        }
        K[i] = found ? found : "?";
    }
    memset(sf, 0, sizeof *sf);
    sf->kind = (wt_surface_kind)kind;
    sf->dir[2] = 1;
    const char *pt_names[] = { K[0], K[1], K[2], NULL };
    const char *dir_names[] = { K[3], K[4], K[5], NULL };
    double pv[3] = { 0, 0, 0 };
    if (g_vec_alias(ps, pt_names, pv, kind >= 4 ? 2 : 3, 3) < 0) return -1;
    memcpy(sf->p_m, pv, sizeof pv);
    int rr;
    if (kind <= 3) {
        double d[3];
        int got = 0;
        for (int i = 0; dir_names[i]; ++i) {
            rr = g_dir3(ps, dir_names[i], d);
            if (rr < 0) return -1;
            if (rr) {
                if (got) return perr(ps, key_line(ps, dir_names[i]), "two of %s=, %s=, %s= given", K[3], K[4], K[5]);
                got = 1;
                memcpy(sf->dir, d, sizeof d);
            }
        }
    }
    if (kind == WT_SURF_SPHERE || kind == WT_SURF_CYLINDER) {
        if ((rr = g_len(ps, K[6], &sf->radius_m, C_POS)) < 0) return -1;
        if (!rr) return missing(ps, K[6], kind == WT_SURF_SPHERE ? "sphere radius, m" : "cylinder radius, m");
    }
    if (kind == WT_SURF_CONE) {
        if ((rr = g_ang(ps, K[7], &sf->half_angle_rad)) < 0) return -1;
        if (!rr) return missing(ps, K[7], "cone half angle, degrees");
        if (!(sf->half_angle_rad > 0 && sf->half_angle_rad < M_PI / 2))
            return perr(ps, key_line(ps, K[7]), "%s: the half angle must be in (0, 90) degrees", K[7]);
    }
    if (kind == WT_SURF_ELLIPSE || kind == WT_SURF_SUPERELLIPSE) {
        if ((rr = g_len(ps, K[8], &sf->semi_m[0], C_POS)) < 0) return -1;
        if (!rr) return missing(ps, K[8], "semi-axis along x, m");
        if ((rr = g_len(ps, K[9], &sf->semi_m[1], C_POS)) < 0) return -1;
        if (!rr) return missing(ps, K[9], "semi-axis along y, m");
        if (g_ang(ps, K[11], &sf->rot_rad) < 0) return -1;
        sf->exponent = 4;
        if (kind == WT_SURF_SUPERELLIPSE) {
            if ((rr = g_num(ps, K[10], &sf->exponent, C_ANY)) < 0) return -1;
            if (rr && !(sf->exponent >= 4 && sf->exponent <= 32))
                return perr(ps, key_line(ps, K[10]), "%s: the exponent must be in [4, 32]", K[10]);
        }
    }
    int fl = 0;
    if (g_bool(ps, K[12], &fl) < 0) return -1;
    sf->flip = fl;
    return 1;
}

/* ------------------------------------------------------------ tokens */

static int tokenize(P *ps, const char *text, char *kind, size_t kindlen)
{
    int line = 1, have_kind = 0;
    const char *s = text;
    while (*s) {
        if (*s == '\n') { ++line; ++s; continue; }
        if (isspace((unsigned char)*s)) { ++s; continue; }
        if (*s == '#') {
            while (*s && *s != '\n') ++s;
            continue;
        }
        const char *b = s;
        while (*s && !isspace((unsigned char)*s) && *s != '#') ++s;
        const size_t len = (size_t)(s - b);
        char tok[320];
        if (len >= sizeof tok) {
            ps->kind = have_kind ? ps->kind : "seam";
            return perr(ps, line, "a word longer than %zu characters", sizeof tok - 1);
        }
        memcpy(tok, b, len);
        tok[len] = '\0';
        if (!have_kind) {
            if (strchr(tok, '=')) {
                ps->kind = "seam";
                return perr(ps, line, "'%s': the spec must start with the seam kind (line, arc, helix, curve, "
                                      "intersect, saddle, passes, points)", tok);
            }
            snprintf(kind, kindlen, "%s", tok);
            ps->kind = kind;
            ps->kind_line = line;
            have_kind = 1;
            continue;
        }
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok || !eq[1]) return perr(ps, line, "'%s': expected key=value", tok);
        *eq = '\0';
        const size_t kl = strlen(tok), vl = strlen(eq + 1);
        if (kl >= sizeof ps->p[0].key || vl >= sizeof ps->p[0].val)
            return perr(ps, line, "'%s': key or value too long", tok);
        for (int i = 0; i < ps->n; ++i)
            if (!strcmp(ps->p[i].key, tok)) return perr(ps, line, "%s= given twice", tok);
        if (ps->n >= MAXPAIRS) return perr(ps, line, "too many keys");
        memcpy(ps->p[ps->n].key, tok, kl + 1);
        memcpy(ps->p[ps->n].val, eq + 1, vl + 1);
        ps->p[ps->n].line = line;
        ps->p[ps->n].used = 0;
        ps->n++;
    }
    if (!have_kind) {
        ps->kind = "seam";
        return perr(ps, 0, "empty spec (expected KIND key=value …)");
    }
    return 0;
}

static int unused(P *ps)
{
    for (int i = 0; i < ps->n; ++i)
        if (!ps->p[i].used) {
            char list[600] = "";
            for (int k = 0; k < ps->nknown; ++k) {
                if (k) strncat(list, " ", sizeof list - strlen(list) - 1);
                strncat(list, ps->known[k], sizeof list - strlen(list) - 1);
            }
            return perr(ps, ps->p[i].line, "unknown key '%s' (known: %s)", ps->p[i].key, list);
        }
    return 0;
}

/* ------------------------------------------------------------ kinds */

static int parse_line(P *ps, wt_seam_def_f64 *d)
{
    wt_seam_line_def_f64 *l = &d->u.line;
    int ra, rb;
    if ((ra = g_pt3(ps, "A", l->A_m)) < 0 || (rb = g_pt3(ps, "B", l->B_m)) < 0) return -1;
    if (g_dir3(ps, "normal", l->normal) < 0) return -1;
    double ab[3] = { l->B_m[0] - l->A_m[0], l->B_m[1] - l->A_m[1], l->B_m[2] - l->A_m[2] };
    if (!(wt_norm3_f64(ab) > 1e-9)) return perr(ps, key_line(ps, "B"), "B: equals A (a zero-length line)");
    if (wt_norm3_f64(l->normal) > 0) {
        const double c = fabs(wt_dot3_f64(ab, l->normal)) / (wt_norm3_f64(ab) * wt_norm3_f64(l->normal));
        if (c > 0.999) return perr(ps, key_line(ps, "normal"), "normal: parallel to the line A→B");
    }
    return 0;
}

static int parse_arc(P *ps, wt_seam_def_f64 *d)
{
    wt_seam_arc_def_f64 *a = &d->u.arc;
    int r1, r2, r3;
    if ((r1 = g_pt3(ps, "P1", a->P1_m)) < 0 || (r2 = g_pt3(ps, "P2", a->P2_m)) < 0 ||
        (r3 = g_pt3(ps, "P3", a->P3_m)) < 0)
        return -1;
    if (r1 || r2 || r3) {
        if (!(r1 && r2 && r3)) return missing(ps, !r1 ? "P1" : !r2 ? "P2" : "P3", "an arc through three points");
        const char *other[] = { "C", "normal", "R", "start", "start_rad", "sweep", "sweep_rad", "ref" };
        for (int i = 0; i < 8; ++i)
            for (int k = 0; k < ps->n; ++k)
                if (!strcmp(ps->p[k].key, other[i]))
                    return perr(ps, ps->p[k].line, "%s= cannot be combined with P1 P2 P3", other[i]);
        a->three_points = 1;
        double u[3], w[3], n[3];
        for (int i = 0; i < 3; ++i) { u[i] = a->P2_m[i] - a->P1_m[i]; w[i] = a->P3_m[i] - a->P1_m[i]; }
        wt_cross3_f64(u, w, n);
        if (!(wt_norm3_f64(n) > 1e-6 * wt_norm3_f64(u) * wt_norm3_f64(w)) || !(wt_norm3_f64(u) > 1e-9))
            return perr(ps, key_line(ps, "P3"), "P1 P2 P3: collinear or coincident points");
        return 0;
    }
    int r;
    if (g_pt3(ps, "C", a->centre_m) < 0 || g_dir3(ps, "normal", a->normal) < 0 || g_dir3(ps, "ref", a->ref) < 0)
        return -1;
    if ((r = g_len(ps, "R", &a->radius_m, C_POS)) < 0) return -1;
    if (g_ang(ps, "start", &a->start_rad) < 0) return -1;
    if ((r = g_ang(ps, "sweep", &a->sweep_rad)) < 0) return -1;
    if (r && (a->sweep_rad == 0 || fabs(a->sweep_rad) > 4 * M_PI + 1e-9))
        return perr(ps, key_line(ps, "sweep"), "sweep: must be non-zero, at most 720 degrees");
    if (wt_norm3_f64(a->ref) > 0) {
        const double c = fabs(wt_dot3_f64(a->ref, a->normal)) / (wt_norm3_f64(a->ref) * wt_norm3_f64(a->normal));
        if (c > 0.999) return perr(ps, key_line(ps, "ref"), "ref: parallel to the normal");
    }
    return 0;
}

static int parse_helix(P *ps, wt_seam_def_f64 *d)
{
    wt_seam_helix_def_f64 *h = &d->u.helix;
    int rt, rl;
    if (g_len(ps, "R", &h->radius_m, C_POS) < 0 || g_len(ps, "b", &h->pitch_m, C_ANY) < 0) return -1;
    if (g_ang(ps, "start", &h->start_rad) < 0) return -1;
    if ((rt = g_num(ps, "turns", &h->turns, C_POS)) < 0 || (rl = g_len(ps, "length", &h->length_m, C_POS)) < 0)
        return -1;
    if (rt && rl) return perr(ps, key_line(ps, "length"), "turns= and length= given: use one");
    if (rl) h->turns = 0;
    if (g_pt3(ps, "l", h->l_m) < 0) return -1;
    static const char *const hw[] = { "left", "right", NULL };
    int hand = 0;
    if (g_word(ps, "hand", hw, &hand) < 0) return -1;
    h->right_handed = hand;
    return 0;
}

static int parse_curve(P *ps, wt_seam_def_f64 *d)
{
    wt_seam_curve_def_f64 *c = &d->u.curve;
    static const char *const shapes[] = { "circle", "ellipse", "superellipse", NULL };
    int sh = 0, r;
    if (g_word(ps, "shape", shapes, &sh) < 0) return -1;
    wt_surface_f64 *sf = &c->shape;
    memset(sf, 0, sizeof *sf);
    sf->kind = sh == 2 ? WT_SURF_SUPERELLIPSE : WT_SURF_ELLIPSE;
    sf->exponent = 4;
    double cc[3] = { 0, 0, 0 };
    if (g_pt(ps, "c", cc, 2, 2, NULL) < 0) return -1;
    sf->p_m[0] = cc[0];
    sf->p_m[1] = cc[1];
    if (sh == 0) {
        double R = 0.05;
        if (g_len(ps, "R", &R, C_POS) < 0) return -1;
        sf->semi_m[0] = sf->semi_m[1] = R;
    } else {
        if ((r = g_len(ps, "a", &sf->semi_m[0], C_POS)) < 0) return -1;
        if (!r) return missing(ps, "a", "semi-axis along x, m");
        if ((r = g_len(ps, "b", &sf->semi_m[1], C_POS)) < 0) return -1;
        if (!r) return missing(ps, "b", "semi-axis along y, m");
        if (g_ang(ps, "phi", &sf->rot_rad) < 0) return -1;
        if (sh == 2) {
            if ((r = g_num(ps, "n", &sf->exponent, C_ANY)) < 0) return -1;
            if (r && !(sf->exponent >= 4 && sf->exponent <= 32))
                return perr(ps, key_line(ps, "n"), "n: the superellipse exponent must be in [4, 32]");
        }
    }
    /* default start: the +a vertex */
    c->start_m[0] = sf->p_m[0] + sf->semi_m[0] * cos(sf->rot_rad);
    c->start_m[1] = sf->p_m[1] + sf->semi_m[0] * sin(sf->rot_rad);
    double st[2];
    if ((r = g_pt(ps, "start", st, 2, 2, NULL)) < 0) return -1;
    if (r) { c->start_m[0] = st[0]; c->start_m[1] = st[1]; }
    static const char *const dirs[] = { "ccw", "cw", NULL };
    int dw = 0;
    if (g_word(ps, "dir", dirs, &dw) < 0) return -1;
    c->dir = dw ? -1 : 1;
    if (g_len(ps, "length", &c->length_m, C_POS) < 0) return -1;
    return 0;
}

static int parse_isect(P *ps, wt_seam_def_f64 *d)
{
    wt_seam_isect_def_f64 *x = &d->u.isect;
    int r1, r2, rs;
    if ((r1 = parse_surface(ps, "s1", "s1", &x->s1)) < 0) return -1;
    if ((r2 = parse_surface(ps, "s2", "s2", &x->s2)) < 0) return -1;
    if ((rs = g_pt3(ps, "start", x->start_m)) < 0) return -1;
    if ((r1 || r2) && !rs) return missing(ps, "start", "a point near the intersection curve, projected onto it");
    int rev = 0;
    if (g_bool(ps, "reverse", &rev) < 0) return -1;
    x->dir = rev ? -1 : 1;
    if (g_len(ps, "length", &x->length_m, C_POS) < 0) return -1;
    return 0;
}

static int parse_saddle(P *ps, wt_seam_def_f64 *d)
{
    wt_seam_saddle_def_f64 *s = &d->u.saddle;
    if (g_len(ps, "R", &s->R_main_m, C_POS) < 0 || g_len(ps, "r", &s->r_branch_m, C_POS) < 0) return -1;
    if (g_ang(ps, "angle", &s->angle_rad) < 0) return -1;
    if (g_len(ps, "offset", &s->offset_m, C_ANY) < 0) return -1;
    int rev = 0;
    if (g_bool(ps, "reverse", &rev) < 0) return -1;
    s->dir = rev ? -1 : 1;
    if (!(s->r_branch_m < s->R_main_m))
        return perr(ps, key_line(ps, "r"), "r=%g: the branch radius must be smaller than the main pipe's R=%g",
                    s->r_branch_m, s->R_main_m);
    if (!(fabs(s->offset_m) + s->r_branch_m < s->R_main_m))
        return perr(ps, key_line(ps, "offset"), "offset=%g: |offset| + r must be smaller than R", s->offset_m);
    if (!(s->angle_rad >= 5 * DEG - 1e-12 && s->angle_rad <= 90 * DEG + 1e-12))
        return perr(ps, key_line(ps, "angle"), "angle: must be in [5, 90] degrees");
    return 0;
}

static int parse_passes(P *ps, wt_seam_def_f64 *d)
{
    wt_seam_passes_def_f64 *q = &d->u.passes;
    if (parse_surface(ps, "surf", "s", &q->surf) < 0) return -1;
    if (g_dir3(ps, "normal", q->normal) < 0 || g_len(ps, "first", &q->first_m, C_ANY) < 0 ||
        g_len(ps, "spacing", &q->spacing_m, C_NONZERO) < 0 || g_int(ps, "count", 1, WT_SEAM_MAX_PASSES, &q->count) < 0 ||
        g_dir3(ps, "along", q->travel) < 0 || g_len(ps, "from", &q->from_m, C_ANY) < 0 ||
        g_len(ps, "to", &q->to_m, C_ANY) < 0 || g_pt3(ps, "seed", q->seed_m) < 0)
        return -1;
    if (q->from_m == q->to_m) return perr(ps, key_line(ps, "to"), "to=: must differ from from=");
    const double c = fabs(wt_dot3_f64(q->normal, q->travel)) / (wt_norm3_f64(q->normal) * wt_norm3_f64(q->travel));
    if (c > 0.999) return perr(ps, key_line(ps, "along"), "along: parallel to the cutting-plane normal");
    return 0;
}

/* `points`: read and fit (host/seam_points.h); out->points owns the table */
static int parse_points(P *ps, wt_seamspec *out)
{
    wt_points_opts o;
    wt_points_opts_default(&o);
    pair_t *fq = find(ps, "file");
    if (!fq) return missing(ps, "file", "a CSV of x,y,z[,work,travel | ,rx,ry,rz] rows, or a DXF file");
    if (g_num(ps, "fit_tol", &o.fit_tol_m, C_POS) < 0) return -1;
    int r;
    if ((r = g_ang(ps, "angle_tol", &o.angle_tol_rad)) < 0) return -1;
    if (r && !(o.angle_tol_rad > 0)) return perr(ps, key_line(ps, "angle_tol"), "angle_tol: must be > 0");
    if ((r = g_ang(ps, "corner_angle", &o.corner_angle_rad)) < 0) return -1;
    if (r && !(o.corner_angle_rad > 0 && o.corner_angle_rad < M_PI))
        return perr(ps, key_line(ps, "corner_angle"), "corner_angle: must be in (0, 180) degrees");
    pair_t *cq = find(ps, "corner");
    if (cq) {
        if (!strcmp(cq->val, "split")) o.corner = WT_CORNER_SPLIT;
        else if (!strncmp(cq->val, "blend:", 6)) {
            o.corner = WT_CORNER_BLEND;
            if (wt_parse_number(cq->val + 6, &o.blend_radius_m) || !(o.blend_radius_m > 0))
                return perr(ps, cq->line, "corner=%s: blend:R needs a radius R > 0 in m, e.g. blend:0.005", cq->val);
        } else {
            return perr(ps, cq->line, "corner=%s: must be split or blend:R (R the blend radius, m)", cq->val);
        }
    }
    pair_t *nq = find(ps, "normal");
    if (nq && !strcmp(nq->val, "outward")) {
        o.outward = 1;
    } else if (nq) {
        if (g_dir3(ps, "normal", o.normal) < 0) return -1;
        o.has_normal = 1;
    }
    pair_t *eq = find(ps, "entity");
    if (eq) o.entity = eq->val;
    /* a relative file in a seam file: relative to that file's folder */
    char path[1024];
    const char *slash = ps->where ? strrchr(ps->where, '/') : NULL;
    if (fq->val[0] != '/' && slash)
        snprintf(path, sizeof path, "%.*s/%s", (int)(slash - ps->where), ps->where, fq->val);
    else
        snprintf(path, sizeof path, "%s", fq->val);
    char e2[600];
    if (wt_points_build(path, &o, &out->points, e2, sizeof e2)) return perr(ps, fq->line, "file=%s: %s", fq->val, e2);
    wt_points_def(out->points, &out->def, NULL);
    return 0;
}

void wt_seamspec_free(wt_seamspec *sp)
{
    if (!sp) return;
    wt_points_free(sp->points);
    sp->points = NULL;
}

/* ------------------------------------------------------------ conversion */

static void surf_to_f32(const wt_surface_f64 *a, wt_surface_f32 *b)
{
    memset(b, 0, sizeof *b);
    b->kind = a->kind;
    for (int i = 0; i < 3; ++i) { b->p_m[i] = (float)a->p_m[i]; b->dir[i] = (float)a->dir[i]; }
    b->radius_m = (float)a->radius_m;
    b->half_angle_rad = (float)a->half_angle_rad;
    b->semi_m[0] = (float)a->semi_m[0];
    b->semi_m[1] = (float)a->semi_m[1];
    b->rot_rad = (float)a->rot_rad;
    b->exponent = (float)a->exponent;
    b->flip = a->flip;
    b->fd_step_m = (float)a->fd_step_m;
}

#define F3(dst, src) do { for (int i_ = 0; i_ < 3; ++i_) (dst)[i_] = (float)(src)[i_]; } while (0)

int wt_seam_def_to_f32(const wt_seam_def_f64 *d, wt_seam_def_f32 *f)
{
    memset(f, 0, sizeof *f);
    f->kind = d->kind;
    f->step_m = (float)d->step_m;
    for (int i = 0; i < 16; ++i) f->place[i] = (float)d->place[i];
    switch (d->kind) {
    case WT_SEAM_LINE:
        F3(f->u.line.A_m, d->u.line.A_m); F3(f->u.line.B_m, d->u.line.B_m); F3(f->u.line.normal, d->u.line.normal);
        break;
    case WT_SEAM_ARC: {
        const wt_seam_arc_def_f64 *a = &d->u.arc;
        wt_seam_arc_def_f32 *b = &f->u.arc;
        b->three_points = a->three_points;
        F3(b->P1_m, a->P1_m); F3(b->P2_m, a->P2_m); F3(b->P3_m, a->P3_m);
        F3(b->centre_m, a->centre_m); F3(b->normal, a->normal); F3(b->ref, a->ref);
        b->radius_m = (float)a->radius_m; b->start_rad = (float)a->start_rad; b->sweep_rad = (float)a->sweep_rad;
        break;
    }
    case WT_SEAM_HELIX: {
        const wt_seam_helix_def_f64 *a = &d->u.helix;
        wt_seam_helix_def_f32 *b = &f->u.helix;
        b->radius_m = (float)a->radius_m; b->pitch_m = (float)a->pitch_m; b->start_rad = (float)a->start_rad;
        b->turns = (float)a->turns; b->length_m = (float)a->length_m; F3(b->l_m, a->l_m);
        b->right_handed = a->right_handed;
        break;
    }
    case WT_SEAM_CURVE: {
        const wt_seam_curve_def_f64 *a = &d->u.curve;
        if (a->shape.kind == WT_SURF_CALLBACK) return -1;
        surf_to_f32(&a->shape, &f->u.curve.shape);
        f->u.curve.start_m[0] = (float)a->start_m[0];
        f->u.curve.start_m[1] = (float)a->start_m[1];
        f->u.curve.dir = a->dir;
        f->u.curve.length_m = (float)a->length_m;
        break;
    }
    case WT_SEAM_ISECT: {
        const wt_seam_isect_def_f64 *a = &d->u.isect;
        if (a->s1.kind == WT_SURF_CALLBACK || a->s2.kind == WT_SURF_CALLBACK) return -1;
        surf_to_f32(&a->s1, &f->u.isect.s1);
        surf_to_f32(&a->s2, &f->u.isect.s2);
        F3(f->u.isect.start_m, a->start_m);
        f->u.isect.dir = a->dir;
        f->u.isect.length_m = (float)a->length_m;
        break;
    }
    case WT_SEAM_SADDLE: {
        const wt_seam_saddle_def_f64 *a = &d->u.saddle;
        f->u.saddle.R_main_m = (float)a->R_main_m; f->u.saddle.r_branch_m = (float)a->r_branch_m;
        f->u.saddle.angle_rad = (float)a->angle_rad; f->u.saddle.offset_m = (float)a->offset_m;
        f->u.saddle.dir = a->dir;
        break;
    }
    case WT_SEAM_PASSES: {
        const wt_seam_passes_def_f64 *a = &d->u.passes;
        wt_seam_passes_def_f32 *b = &f->u.passes;
        if (a->surf.kind == WT_SURF_CALLBACK) return -1;
        surf_to_f32(&a->surf, &b->surf);
        F3(b->normal, a->normal); F3(b->travel, a->travel); F3(b->seed_m, a->seed_m);
        b->first_m = (float)a->first_m; b->spacing_m = (float)a->spacing_m; b->count = a->count;
        b->from_m = (float)a->from_m; b->to_m = (float)a->to_m;
        break;
    }
    case WT_SEAM_KIND_COUNT:
    default:
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------ entry points */

static const struct { const char *word; wt_seam_kind kind; } kinds[] = {
    { "line", WT_SEAM_LINE },     { "arc", WT_SEAM_ARC },     { "helix", WT_SEAM_HELIX },
    { "curve", WT_SEAM_CURVE },   { "intersect", WT_SEAM_ISECT }, { "isect", WT_SEAM_ISECT },
    { "saddle", WT_SEAM_SADDLE }, { "passes", WT_SEAM_PASSES }, { "points", WT_SEAM_POINTS },
};

static int parse_spec(const char *text, const char *where, wt_seamspec *out, char *err, size_t errlen);

int wt_seamspec_parse(const char *text, const char *where, wt_seamspec *out, char *err, size_t errlen)
{
    const int rc = parse_spec(text, where, out, err, errlen);
    if (rc) wt_seamspec_free(out);
    return rc;
}

static int parse_spec(const char *text, const char *where, wt_seamspec *out, char *err, size_t errlen)
{
    static P ps; /* large; not reentrant (host CLI) */
    memset(&ps, 0, sizeof ps);
    ps.where = where;
    ps.kind = "seam";
    ps.err = err;
    ps.errlen = errlen;
    memset(out, 0, sizeof *out);
    if (!text) return perr(&ps, 0, "no spec");
    if (tokenize(&ps, text, out->kind, sizeof out->kind)) return -1;
    int ki = -1;
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; ++i)
        if (!strcmp(out->kind, kinds[i].word)) ki = (int)i;
    if (ki < 0) {
        ps.kind = "seam";
        return perr(&ps, ps.kind_line, "unknown seam kind '%s' (known: line, arc, helix, curve, intersect, saddle, "
                                       "passes, points)", out->kind);
    }
    wt_seam_def_f64 *d = &out->def;
    wt_seam_def_default_f64(d, kinds[ki].kind);
    int rc = 0;
    switch (d->kind) {
    case WT_SEAM_LINE: rc = parse_line(&ps, d); break;
    case WT_SEAM_ARC: rc = parse_arc(&ps, d); break;
    case WT_SEAM_HELIX: rc = parse_helix(&ps, d); break;
    case WT_SEAM_CURVE: rc = parse_curve(&ps, d); break;
    case WT_SEAM_ISECT: rc = parse_isect(&ps, d); break;
    case WT_SEAM_SADDLE: rc = parse_saddle(&ps, d); break;
    case WT_SEAM_PASSES: rc = parse_passes(&ps, d); break;
    case WT_SEAM_POINTS: rc = parse_points(&ps, out); break;
    default: rc = perr(&ps, 0, "unsupported kind");
    }
    if (rc) return -1;
    /* common keys */
    if (d->kind >= WT_SEAM_CURVE && d->kind != WT_SEAM_POINTS && g_len(&ps, "step", &d->step_m, C_POS) < 0) return -1;
    double org[3] = { 0, 0, 0 }, rot[3] = { 0, 0, 0 };
    int ro, rr, rf;
    if ((ro = g_pt3(&ps, "origin", org)) < 0 || (rr = g_vecq(&ps, "rot", WT_Q_ANGLE, rot, 3, 3, NULL)) < 0) return -1;
    static const char *const frames[] = { "world", "work", NULL };
    int fr = 0;
    if ((rf = g_word(&ps, "frame", frames, &fr)) < 0) return -1;
    if (rf && fr == 0 && (ro || rr))
        return perr(&ps, key_line(&ps, "frame"), "frame=world cannot be combined with origin=/rot=");
    if (rf && fr == 1 && (ro || rr))
        return perr(&ps, key_line(&ps, "frame"), "frame=work means 'at the work origin': drop origin=/rot=");
    out->has_placement = ro || rr || (rf && fr == 0);
    wt_tf_from_pose_f64(org, rot, d->place);
    /* torch */
    out->torch.work_rad = (d->kind == WT_SEAM_SADDLE || d->kind == WT_SEAM_CURVE || d->kind == WT_SEAM_ISECT)
                              ? 45 * DEG : 0;
    int rw;
    if ((rw = g_ang(&ps, "work_angle", &out->torch.work_rad)) < 0) return -1;
    if (g_ang(&ps, "travel_angle", &out->torch.travel_rad) < 0) return -1;
    if (g_bool(&ps, "bisect", &out->torch.bisect) < 0) return -1;
    if (out->torch.bisect && !rw) out->torch.work_rad = 0; /* offset from the bisector */
    if (fabs(out->torch.work_rad) >= 85 * DEG)
        return perr(&ps, key_line(&ps, "work_angle"), "work_angle: must be within ±85 degrees");
    if (fabs(out->torch.travel_rad) >= 85 * DEG)
        return perr(&ps, key_line(&ps, "travel_angle"), "travel_angle: must be within ±85 degrees");
    if (unused(&ps)) return -1;
    if (d->kind == WT_SEAM_POINTS) {
        memset(&out->def32, 0, sizeof out->def32);
        wt_points_def(out->points, d, &out->def32);
        out->def32.step_m = 0;
        for (int i = 0; i < 16; ++i) out->def32.place[i] = (float)d->place[i];
    } else if (wt_seam_def_to_f32(d, &out->def32)) return perr(&ps, 0, "cannot convert to float");
    out->torch32.work_rad = (float)out->torch.work_rad;
    out->torch32.travel_rad = (float)out->torch.travel_rad;
    out->torch32.bisect = out->torch.bisect;
    return 0;
}

char *wt_seamspec_read(const char *path, char *err, size_t errlen)
{
    char *buf;
    if (wt_read_text_file(path, 1u << 16, &buf, NULL, err, errlen)) return NULL; /* 64 KiB */
    return buf;
}

int wt_seamspec_load(const char *path, wt_seamspec *out, char *err, size_t errlen)
{
    char *buf = wt_seamspec_read(path, err, errlen);
    if (!buf) return -1;
    const int rc = wt_seamspec_parse(buf, path, out, err, errlen);
    free(buf);
    return rc;
}

void wt_seamspec_place_default(wt_seamspec *sp, const float work_origin[16])
{
    if (sp->has_placement) return;
    for (int i = 0; i < 16; ++i) {
        sp->def.place[i] = work_origin[i];
        sp->def32.place[i] = work_origin[i];
    }
}

static int init_msg(wt_status st, const wt_seamspec *sp, unsigned cap, char *err, size_t errlen)
{
    const char *k = sp->kind;
    switch (st) {
    case WT_OK: return 0;
    case WT_E_NO_INTERSECTION:
        snprintf(err, errlen, "%s: start=: the surfaces do not meet near the start point (%s)", k, wt_status_str(st));
        break;
    case WT_E_NOT_CONVERGED:
        snprintf(err, errlen, "%s: the corrector did not converge (%s): try a smaller step= or a start= nearer the curve",
                 k, wt_status_str(st));
        break;
    case WT_E_SINGULAR:
        snprintf(err, errlen, "%s: the surfaces are tangent or a gradient vanishes on the curve (%s)", k,
                 wt_status_str(st));
        break;
    case WT_E_CAPACITY:
        snprintf(err, errlen, "%s: the seam needs more than %u nodes (%s): use a larger step=", k, cap,
                 wt_status_str(st));
        break;
    case WT_E_MAXITER:
        snprintf(err, errlen, "%s: the curve did not close or reach its bound within %u nodes (%s): check "
                              "length=, from=/to=, or the surfaces", k, cap, wt_status_str(st));
        break;
    case WT_E_ARG:
        snprintf(err, errlen, "%s: invalid geometry (%s): e.g. step= too coarse for the curvature "
                              "(curvature·step must stay below 0.25)", k, wt_status_str(st));
        break;
    default:
        snprintf(err, errlen, "%s: cannot build the seam (%s)", k, wt_status_str(st));
    }
    return -1;
}

int wt_seamspec_init_f64(const wt_seamspec *sp, wt_seam_f64 *sm, wt_seam_node_f64 *table, unsigned cap, char *err,
                         size_t errlen)
{
    return init_msg(wt_seam_init_f64(sm, &sp->def, table, cap), sp, cap, err, errlen);
}

int wt_seamspec_init_f32(const wt_seamspec *sp, wt_seam_f32 *sm, wt_seam_node_f32 *table, unsigned cap, char *err,
                         size_t errlen)
{
    return init_msg(wt_seam_init_f32(sm, &sp->def32, table, cap), sp, cap, err, errlen);
}

/* ------------------------------------------------------------ weave */

/* A weave key through the range table (firmware/wt_weave.h): its value
 * (bare numbers SI; units of kind q), checked against row f. */
static int w_key(P *ps, const char *key, wt_weave_field f, wt_qty q, double *v)
{
    const int r = g_qty(ps, key, q, 1.0, v, C_ANY);
    if (r <= 0) return r;
    if (!wt_weave_in_range(f, *v)) {
        const wt_weave_range *g = &wt_weave_ranges[f];
        pair_t *p = find(ps, key);
        return perr(ps, p->line, "%s=%s: must be %swithin [%g, %g] %s", p->key, p->val, g->zero_ok && g->min > 0 ? "0 or " : "",
                    (double)g->min, (double)g->max, q == WT_Q_LENGTH ? "m" : q == WT_Q_FREQUENCY ? "Hz" : q == WT_Q_TIME ? "s" : "");
    }
    return 1;
}

int wt_weavespec_parse(const char *text, double speed, wt_weave_cfg_f64 *w, wt_weave_cfg_f32 *w32, char *err,
                       size_t errlen)
{
    static P ps;
    char shape[16];
    memset(&ps, 0, sizeof ps);
    ps.where = NULL;
    ps.kind = "weave";
    ps.err = err;
    ps.errlen = errlen;
    memset(w, 0, sizeof *w);
    if (!text) return perr(&ps, 0, "no spec");
    if (tokenize(&ps, text, shape, sizeof shape)) return -1;
    static const char *const shapes[] = { "none", "zigzag", "sine", "circle", "trapezoid", NULL };
    int si = -1;
    for (int i = 0; shapes[i]; ++i)
        if (!strcmp(shape, shapes[i])) si = i;
    if (si < 0) return perr(&ps, 0, "unknown weave shape '%s' (known: none, zigzag, sine, circle, trapezoid)", shape);
    w->shape = (wt_weave_shape)si;
    double amp = 0.0025, width = 0;
    int ra, rw, rf, rl;
    if ((ra = w_key(&ps, "amp", WT_WEAVE_F_AMPLITUDE, WT_Q_LENGTH, &amp)) < 0 ||
        (rw = g_qty(&ps, "width", WT_Q_LENGTH, 1.0, &width, C_POS)) < 0)
        return -1;
    if (ra && rw) return perr(&ps, key_line(&ps, "width"), "amp= and width= given: use one (width = 2·amp)");
    if (rw) {
        amp = width / 2;
        if (!wt_weave_in_range(WT_WEAVE_F_AMPLITUDE, amp)) {
            const wt_weave_range *g = &wt_weave_ranges[WT_WEAVE_F_AMPLITUDE];
            return perr(&ps, key_line(&ps, "width"), "width=%s: must be within [%g, %g] m (twice the amplitude)",
                        find(&ps, "width")->val, 2 * (double)g->min, 2 * (double)g->max);
        }
    }
    w->amplitude_m = amp;
    if ((rf = w_key(&ps, "freq", WT_WEAVE_F_FREQ, WT_Q_FREQUENCY, &w->freq_hz)) < 0 ||
        (rl = w_key(&ps, "length", WT_WEAVE_F_LENGTH, WT_Q_LENGTH, &w->length_m)) < 0)
        return -1;
    if (rf && !(w->freq_hz > 0)) return perr(&ps, key_line(&ps, "freq"), "freq=%s: must be > 0", find(&ps, "freq")->val);
    if (rl && !(w->length_m > 0))
        return perr(&ps, key_line(&ps, "length"), "length=%s: must be > 0", find(&ps, "length")->val);
    if (rf && rl) return perr(&ps, key_line(&ps, "length"), "freq= and length= given: use one");
    if (!rf && !rl) w->freq_hz = 2.0;
    if (w_key(&ps, "height", WT_WEAVE_F_HEIGHT, WT_Q_LENGTH, &w->height_m) < 0 ||
        w_key(&ps, "bias", WT_WEAVE_F_BIAS, WT_Q_LENGTH, &w->bias_m) < 0)
        return -1;
    /* dwells: seconds of a time-based weave, metres of a distance-based one */
    const wt_qty dq = w->freq_hz > 0 ? WT_Q_TIME : WT_Q_LENGTH;
    double dw = 0;
    int rd;
    if ((rd = w_key(&ps, "dwell", WT_WEAVE_F_DWELL_LEFT, dq, &dw)) < 0) return -1;
    w->dwell_left = w->dwell_centre = w->dwell_right = dw;
    int r1, r2, r3;
    if ((r1 = w_key(&ps, "dwell_left", WT_WEAVE_F_DWELL_LEFT, dq, &w->dwell_left)) < 0 ||
        (r2 = w_key(&ps, "dwell_centre", WT_WEAVE_F_DWELL_CENTRE, dq, &w->dwell_centre)) < 0 ||
        (r3 = w_key(&ps, "dwell_right", WT_WEAVE_F_DWELL_RIGHT, dq, &w->dwell_right)) < 0)
        return -1;
    if (rd && (r1 || r2 || r3)) return perr(&ps, key_line(&ps, "dwell"), "dwell= sets all three: drop dwell_left/centre/right");
    int rr;
    if ((rr = w_key(&ps, "round", WT_WEAVE_F_ROUND, WT_Q_NONE, &w->round)) < 0) return -1;
    if (rr && !(w->round > 0)) return perr(&ps, key_line(&ps, "round"), "round=%s: must be within [0.01, 0.5]", find(&ps, "round")->val);
    if ((rr = w_key(&ps, "ramp", WT_WEAVE_F_RAMP, WT_Q_LENGTH, &w->ramp_m)) < 0) return -1;
    if (!rr) { /* the default: one weave period of travel, within the table */
        w->ramp_m = w->freq_hz > 0 ? (speed > 0 ? speed / w->freq_hz : 0) : w->length_m;
        const wt_weave_range *g = &wt_weave_ranges[WT_WEAVE_F_RAMP];
        if (w->ramp_m > 0 && w->ramp_m < (double)g->min) w->ramp_m = (double)g->min;
        if (w->ramp_m > (double)g->max) w->ramp_m = (double)g->max;
    }
    if (unused(&ps)) return -1;
    wt_status st = wt_weave_check_f64(w);
    if (st != WT_OK)
        return perr(&ps, 0, "the dwells leave no time to move (dwell_left + dwell_right + 2·dwell_centre must be "
                            "shorter than the period)");
    wt_weave_cfg_f32 f;
    f.shape = w->shape;
    f.amplitude_m = (float)w->amplitude_m; f.freq_hz = (float)w->freq_hz; f.length_m = (float)w->length_m;
    f.height_m = (float)w->height_m; f.bias_m = (float)w->bias_m;
    f.dwell_left = (float)w->dwell_left; f.dwell_centre = (float)w->dwell_centre;
    f.dwell_right = (float)w->dwell_right; f.round = (float)w->round; f.ramp_m = (float)w->ramp_m;
    /* what the firmware will check: accepted here only if accepted there */
    if ((st = wt_weave_check_f32(&f)) != WT_OK)
        return perr(&ps, 0, "the weave in single precision fails the firmware's check (%s)", wt_status_str(st));
    if (w32) *w32 = f;
    return 0;
}
