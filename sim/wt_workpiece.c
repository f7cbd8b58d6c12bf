/* wt_workpiece.c — the actual workpiece (wt_workpiece.h; the model is derived
 * in docs/seam-tracking.md §1). */
#include "wt_workpiece.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wt_linalg.h"

#define W_BOX 1.0          /* m: the "infinite" extent of the section polygons */
#define ST_STRIDE 12       /* doubles per station: p, dp (= t), ns, dns */
#define FOOT_ITER 16
#define RAY_ITER 160
#define RAY_TOL 1e-10      /* m, on the distance at the hit */
#define MAXV 8

enum { SOL_POLY = 0, SOL_SURF };

typedef struct {
    int kind;              /* SOL_POLY, SOL_SURF */
    int side;              /* POLY: −1 left half (moves −Δg/2), +1 right half, 0 fixed */
    int nv;
    double v[MAXV][2];     /* POLY: convex, counter-clockwise in (y, z) */
    wt_surface_f64 sf;     /* SURF: workpiece frame */
} solid;

struct wt_wp {
    wt_seam_f64 sm;
    wt_seam_node_f64 *table;
    wt_seam_def_f64 def;
    double L, h;
    int closed, nst;
    double *st;            /* nst stations × ST_STRIDE */
    double place_inv[16];  /* workpiece <- world */
    wt_joint_def joint;
    wt_wp_def dist;
    double wave_len, wave_v_len; /* after rounding on closed seams */
    double bow_rho, bow_lat_rho; /* circle radii of the bows (0: none) */
    double step_scale;     /* 1/(1 + the distortion's largest slope): safe sphere-tracing step */
    double p0[3];          /* nominal start point, world */
    double R[9], off[3], rot[3];
    solid sol[WT_WP_MAX_SOLIDS];
    int nsol;
    int surf_only;         /* every solid is SURF: no section coordinates needed */
    int distorted;         /* a bow, wave or gap change is set */
};

const char *wt_joint_kind_str(wt_joint_kind k)
{
    static const char *const words[WT_JOINT_KIND_COUNT] = { "fillet", "lap", "butt", "vgroove", "surfaces" };
    return (int)k >= 0 && k < WT_JOINT_KIND_COUNT ? words[k] : "unknown";
}

/* ------------------------------------------------------------ small vectors */
static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double a[3], const double b[3], double o[3])
{
    const double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x; o[1] = y; o[2] = z;
}
static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }
static void unit3(double a[3])
{
    const double n = norm3(a);
    if (n > 0) for (int i = 0; i < 3; ++i) a[i] /= n;
}
static void mv(const double M[9], const double a[3], double o[3])
{
    for (int r = 0; r < 3; ++r) o[r] = M[3 * r] * a[0] + M[3 * r + 1] * a[1] + M[3 * r + 2] * a[2];
}
static void mtv(const double M[9], const double a[3], double o[3])
{
    for (int r = 0; r < 3; ++r) o[r] = M[r] * a[0] + M[3 + r] * a[1] + M[6 + r] * a[2];
}
static int fin3(const double a[3]) { return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]); }

static int efail(char *err, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int efail(char *err, size_t n, const char *fmt, ...)
{
    if (err && n) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, n, fmt, ap);
        va_end(ap);
    }
    return -EINVAL;
}

/* ------------------------------------------------------------ the nominal seam, tabulated */

typedef struct {
    double p[3], dp[3], d2p[3];   /* position and its s-derivatives */
    double t[3], ns[3], us[3];    /* unit frame */
    double dns[3], dus[3];        /* s-derivatives of ns, us */
} frame;

static double wrap_s(const wt_wp *w, double s)
{
    if (!w->closed) return s;
    s = fmod(s, w->L);
    return s < 0 ? s + w->L : s;
}

/* full: also dns, dus (the seam's frame derivatives; the section coordinates need only p, t, us, ns) */
static void frame_at(const wt_wp *w, double s, frame *f, int full)
{
    s = wrap_s(w, s);
    const double *A, *B;
    if (!w->closed && (s < 0 || s > w->L)) { /* straight continuation */
        const int k = s < 0 ? 0 : w->nst - 1;
        A = w->st + (size_t)k * ST_STRIDE;
        const double ds = s < 0 ? s : s - w->L;
        for (int i = 0; i < 3; ++i) {
            f->p[i] = A[i] + ds * A[3 + i];
            f->dp[i] = A[3 + i];
            f->d2p[i] = 0;
            f->ns[i] = A[6 + i];
            f->dns[i] = 0;
        }
    } else {
        int k = (int)floor(s / w->h);
        if (k < 0) k = 0;
        if (k > w->nst - 2) k = w->nst - 2;
        A = w->st + (size_t)k * ST_STRIDE;
        B = A + ST_STRIDE;
        const double h = w->h, u = (s - k * h) / h, u2 = u * u, u3 = u2 * u;
        const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
        const double d00 = (6 * u2 - 6 * u) / h, d10 = 3 * u2 - 4 * u + 1, d01 = (-6 * u2 + 6 * u) / h, d11 = 3 * u2 - 2 * u;
        const double e00 = (12 * u - 6) / (h * h), e10 = (6 * u - 4) / h, e01 = (-12 * u + 6) / (h * h), e11 = (6 * u - 2) / h;
        for (int i = 0; i < 3; ++i) {
            f->p[i] = h00 * A[i] + h10 * h * A[3 + i] + h01 * B[i] + h11 * h * B[3 + i];
            f->dp[i] = d00 * A[i] + d10 * A[3 + i] + d01 * B[i] + d11 * B[3 + i];
            f->d2p[i] = e00 * A[i] + e10 * A[3 + i] + e01 * B[i] + e11 * B[3 + i];
            f->ns[i] = h00 * A[6 + i] + h10 * h * A[9 + i] + h01 * B[6 + i] + h11 * h * B[9 + i];
            f->dns[i] = d00 * A[6 + i] + d10 * A[9 + i] + d01 * B[6 + i] + d11 * B[9 + i];
        }
    }
    /* unit frame: t = p'/|p'|, ns ⊥ t, us = ns × t; derivatives to first order */
    memcpy(f->t, f->dp, sizeof f->t);
    const double sp = norm3(f->t);
    unit3(f->t);
    const double c = dot3(f->ns, f->t);
    for (int i = 0; i < 3; ++i) f->ns[i] -= c * f->t[i];
    const double nn = norm3(f->ns);
    unit3(f->ns);
    cross3(f->ns, f->t, f->us);
    if (!full) return;
    double dt[3];
    for (int i = 0; i < 3; ++i) dt[i] = f->d2p[i] / (sp > 0 ? sp * sp : 1);
    /* d(ns)/ds of the normalised, orthogonalised ns: project out t and ns */
    double dn[3];
    for (int i = 0; i < 3; ++i) dn[i] = f->dns[i] / (nn > 0 ? nn : 1);
    const double dnt = -dot3(f->ns, dt); /* ns·t = 0 ⇒ ns'·t = −ns·t' */
    const double dnn = dot3(dn, f->ns);
    for (int i = 0; i < 3; ++i) dn[i] = dn[i] - dnn * f->ns[i] - dot3(dn, f->t) * f->t[i] + dnt * f->t[i];
    memcpy(f->dns, dn, sizeof dn);
    double a[3], b[3];
    cross3(f->dns, f->t, a);
    cross3(f->ns, dt, b);
    for (int i = 0; i < 3; ++i) f->dus[i] = a[i] + b[i];
}

/* p, p', p'' only (the foot point's Newton iterations) */
static void pos_at(const wt_wp *w, double s, double p[3], double dp[3], double d2p[3])
{
    s = wrap_s(w, s);
    if (!w->closed && (s < 0 || s > w->L)) {
        const double *A = w->st + (size_t)(s < 0 ? 0 : w->nst - 1) * ST_STRIDE;
        const double ds = s < 0 ? s : s - w->L;
        for (int i = 0; i < 3; ++i) { p[i] = A[i] + ds * A[3 + i]; dp[i] = A[3 + i]; d2p[i] = 0; }
        return;
    }
    int k = (int)(s / w->h);
    if (k > w->nst - 2) k = w->nst - 2;
    const double *A = w->st + (size_t)k * ST_STRIDE, *B = A + ST_STRIDE;
    const double h = w->h, u = (s - k * h) / h, u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = (u3 - 2 * u2 + u) * h, h01 = -2 * u3 + 3 * u2, h11 = (u3 - u2) * h;
    const double d00 = (6 * u2 - 6 * u) / h, d10 = 3 * u2 - 4 * u + 1, d11 = 3 * u2 - 2 * u;
    const double e00 = (12 * u - 6) / (h * h), e10 = (6 * u - 4) / h, e11 = (6 * u - 2) / h;
    for (int i = 0; i < 3; ++i) {
        p[i] = h00 * A[i] + h10 * A[3 + i] + h01 * B[i] + h11 * B[3 + i];
        dp[i] = d00 * (A[i] - B[i]) + d10 * A[3 + i] + d11 * B[3 + i];
        d2p[i] = e00 * (A[i] - B[i]) + e10 * A[3 + i] + e11 * B[3 + i];
    }
}

/* Foot point of x on the nominal seam: (x − p(s))·p'(s) = 0, from s0
 * (NaN: the nearest station). Far points (> 20 mm) may settle anywhere
 * near: their cross-section coordinates are only used as a distance bound. */
static int foot(const wt_wp *w, const double x[3], double s0, double *s_out)
{
    double s = s0;
    if (!isfinite(s)) {
        double best = INFINITY;
        for (int k = 0; k < w->nst; ++k) {
            const double *P = w->st + (size_t)k * ST_STRIDE;
            const double d[3] = { x[0] - P[0], x[1] - P[1], x[2] - P[2] };
            const double q = dot3(d, d);
            if (q < best) { best = q; s = k * w->h; }
        }
        if (!w->closed) { /* beyond the ends: start on the continuation */
            const double *A = w->st, *B = w->st + (size_t)(w->nst - 1) * ST_STRIDE;
            const double da[3] = { x[0] - A[0], x[1] - A[1], x[2] - A[2] };
            const double db[3] = { x[0] - B[0], x[1] - B[1], x[2] - B[2] };
            if (s == 0 && dot3(da, A + 3) < 0) s = dot3(da, A + 3);
            if (s >= w->L - 0.5 * w->h && dot3(db, B + 3) > 0) s = w->L + dot3(db, B + 3);
        }
    }
    double p[3], dp[3], d2p[3];
    for (int it = 0; it < FOOT_ITER; ++it) {
        pos_at(w, s, p, dp, d2p);
        const double r[3] = { x[0] - p[0], x[1] - p[1], x[2] - p[2] };
        const double g = dot3(r, dp), q = dot3(dp, dp);
        double dg = -q + dot3(r, d2p);
        if (dg > -0.25 * q) dg = -0.25 * q; /* beyond the centre of curvature: a damped projection step */
        double ds = -g / dg;
        if (ds > 0.01) ds = 0.01;
        if (ds < -0.01) ds = -0.01;
        s += ds;
        /* quadratic convergence: after a step below 1e-8 m the next is below 1e-14 m */
        if (fabs(ds) < 1e-8 && fabs(dg + q) < 0.5 * q) {
            *s_out = wrap_s(w, s);
            return 0;
        }
    }
    pos_at(w, s, p, dp, d2p);
    const double r[3] = { x[0] - p[0], x[1] - p[1], x[2] - p[2] };
    *s_out = wrap_s(w, s);
    if (fabs(dot3(r, dp)) < 1e-9 || norm3(r) > 0.02) return 0;
    return -ERANGE;
}

/* ------------------------------------------------------------ distortion */

/* A circular bow of sagitta A over [0, L]: offset and slope at s. */
static double circ(double A, double rho, double L, double s, double *d)
{
    *d = 0;
    if (A == 0 || !(s > 0 && s < L)) return 0;
    const double u = s - 0.5 * L, q = sqrt(rho * rho - u * u), sg = A < 0 ? -1 : 1;
    *d = -sg * u / q;
    return sg * (q - (rho - fabs(A)));
}

static double wave(double A, double lam, double L, int closed, double s, double *d)
{
    *d = 0;
    if (A == 0) return 0;
    if (!closed && s < 0) return 0;
    if (!closed && s > L) s = L;
    else *d = A * 2 * M_PI / lam * cos(2 * M_PI * s / lam);
    return A * sin(2 * M_PI * s / lam);
}

/* δ(s) = a·us + b·ns with slopes; Δg(s) the gap change */
static void distortion(const wt_wp *w, double s, double *a, double *b, double *da, double *db, double *dg)
{
    s = wrap_s(w, s);
    double d1, d2;
    *a = circ(w->dist.bow_lat_m, w->bow_lat_rho, w->L, s, &d1) +
         wave(w->dist.wave_m, w->wave_len, w->L, w->closed, s, &d2);
    *da = d1 + d2;
    *b = circ(w->dist.bow_m, w->bow_rho, w->L, s, &d1) + wave(w->dist.wave_v_m, w->wave_v_len, w->L, w->closed, s, &d2);
    *db = d1 + d2;
    const double u = s < 0 ? 0 : s > w->L ? 1 : s / w->L;
    *dg = w->dist.gap_m * u;
}

/* ------------------------------------------------------------ solids */

static double poly_sd(const solid *so, double y, double z)
{
    int inside = 1;
    double dmin = INFINITY;
    for (int i = 0; i < so->nv; ++i) {
        const double *a = so->v[i], *b = so->v[(i + 1) % so->nv];
        const double ex = b[0] - a[0], ez = b[1] - a[1], qy = y - a[0], qz = z - a[1];
        if (ex * qz - ez * qy < 0) inside = 0;
        double t = (qy * ex + qz * ez) / (ex * ex + ez * ez);
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        const double dy = qy - t * ex, dz = qz - t * ez, d = dy * dy + dz * dz;
        if (d < dmin) dmin = d;
    }
    return inside ? -sqrt(dmin) : sqrt(dmin);
}

/* the box [y0, y1] × [z0, z1], counter-clockwise */
static void poly_box(solid *so, double y0, double y1, double z0, double z1, int side)
{
    memset(so, 0, sizeof *so);
    so->kind = SOL_POLY;
    so->side = side;
    so->nv = 4;
    const double v[4][2] = { { y0, z0 }, { y1, z0 }, { y1, z1 }, { y0, z1 } };
    memcpy(so->v, v, sizeof v);
}

/* keep n·(q − q0) <= 0 (Sutherland–Hodgman, one plane) */
static void poly_clip(solid *so, const double n[2], const double q0[2])
{
    double out[MAXV][2];
    int m = 0;
    for (int i = 0; i < so->nv; ++i) {
        const double *a = so->v[i], *b = so->v[(i + 1) % so->nv];
        const double fa = n[0] * (a[0] - q0[0]) + n[1] * (a[1] - q0[1]);
        const double fb = n[0] * (b[0] - q0[0]) + n[1] * (b[1] - q0[1]);
        if (fa <= 0 && m < MAXV) { out[m][0] = a[0]; out[m][1] = a[1]; ++m; }
        if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) {
            const double t = fa / (fa - fb);
            if (m < MAXV) { out[m][0] = a[0] + t * (b[0] - a[0]); out[m][1] = a[1] + t * (b[1] - a[1]); ++m; }
        }
    }
    so->nv = m;
    memcpy(so->v, out, sizeof out);
}

static int build_solids(wt_wp *w, char *err, size_t n)
{
    const wt_joint_def *j = &w->joint;
    const double Wb = W_BOX;
    w->nsol = 0;
    w->surf_only = 0;
    switch (j->kind) {
    case WT_JOINT_FILLET: {
        const double th = j->angle_rad, nw[2] = { sin(th), -cos(th) }, o[2] = { 0, 0 };
        poly_box(&w->sol[0], -Wb, Wb, -Wb, 0, 0);
        poly_box(&w->sol[1], -Wb, Wb, -Wb, Wb, 0);
        poly_clip(&w->sol[1], nw, o);
        w->nsol = 2;
        break;
    }
    case WT_JOINT_LAP:
        poly_box(&w->sol[0], -Wb, Wb, -Wb, 0, 0);
        poly_box(&w->sol[1], -Wb, 0, -Wb, j->thickness_m, 0);
        w->nsol = 2;
        break;
    case WT_JOINT_BUTT:
        poly_box(&w->sol[0], -Wb, -0.5 * j->gap_m, -j->thickness_m, 0, -1);
        poly_box(&w->sol[1], 0.5 * j->gap_m, Wb, -j->thickness_m, 0, +1);
        w->nsol = 2;
        break;
    case WT_JOINT_VGROOVE: {
        const double be = 0.5 * j->angle_rad, D = j->thickness_m, g = j->gap_m;
        const double nl[2] = { cos(be), sin(be) }, ql[2] = { -0.5 * g, 0 };
        const double nr[2] = { -cos(be), sin(be) }, qr[2] = { 0.5 * g, 0 };
        poly_box(&w->sol[0], -Wb, 0, 0, D, -1);
        poly_clip(&w->sol[0], nl, ql);
        poly_box(&w->sol[1], 0, Wb, 0, D, +1);
        poly_clip(&w->sol[1], nr, qr);
        w->nsol = 2;
        break;
    }
    case WT_JOINT_SURFACES: {
        const wt_seam_f64 *sm = &w->sm;
        memset(&w->sol[0], 0, sizeof w->sol[0]);
        memset(&w->sol[1], 0, sizeof w->sol[1]);
        w->sol[0].kind = w->sol[1].kind = SOL_SURF;
        if (w->def.kind == WT_SEAM_PASSES) {
            w->sol[0].sf = w->def.u.passes.surf;
            w->nsol = 1;
        } else if (sm->traced) {
            w->sol[0].sf = sm->s1;
            w->sol[1].sf = sm->s2;
            w->nsol = 2;
        } else {
            return efail(err, n, "workpiece: a %s seam has no surfaces of its own", wt_seam_kind_str(w->def.kind));
        }
        for (int i = 0; i < w->nsol; ++i)
            if (w->sol[i].sf.kind == WT_SURF_CALLBACK)
                return efail(err, n, "workpiece: callback surfaces are not supported");
        w->surf_only = 1;
        break;
    }
    default: return efail(err, n, "workpiece: unknown joint kind %d", (int)j->kind);
    }
    return 0;
}

/* ------------------------------------------------------------ the point -> the part */

typedef struct {
    double s;              /* foot point (nominal arc length) */
    double y, z;           /* section coordinates (distortion removed) */
    double xn[3];          /* the nominal point, world */
    double dg;             /* gap change at s */
    frame f;
} local;

static void unfit(const wt_wp *w, const double y[3], double x1[3])
{
    const double d[3] = { y[0] - w->p0[0] - w->off[0], y[1] - w->p0[1] - w->off[1], y[2] - w->p0[2] - w->off[2] };
    mtv(w->R, d, x1);
    for (int i = 0; i < 3; ++i) x1[i] += w->p0[i];
}

static int to_local(const wt_wp *w, const double y[3], double *s_hint, local *L)
{
    double x1[3];
    unfit(w, y, x1);
    const int nominal_surf = w->surf_only && !w->distorted;
    if (nominal_surf) { /* no distortion: no foot point needed */
        memcpy(L->xn, x1, sizeof L->xn);
        L->s = s_hint ? *s_hint : NAN;
        L->y = L->z = L->dg = 0;
        return 0;
    }
    double s;
    const int rc = foot(w, x1, s_hint && isfinite(*s_hint) ? *s_hint : NAN, &s);
    if (rc) return rc;
    if (s_hint) *s_hint = s;
    L->s = s;
    frame_at(w, s, &L->f, 0);
    double a = 0, b = 0, da, db;
    L->dg = 0;
    if (w->distorted) distortion(w, s, &a, &b, &da, &db, &L->dg);
    const double r[3] = { x1[0] - L->f.p[0], x1[1] - L->f.p[1], x1[2] - L->f.p[2] };
    L->y = dot3(r, L->f.us) - a;
    L->z = dot3(r, L->f.ns) - b;
    for (int i = 0; i < 3; ++i) L->xn[i] = x1[i] - a * L->f.us[i] - b * L->f.ns[i];
    return 0;
}

static double solid_sd(const wt_wp *w, const solid *so, const local *L)
{
    if (so->kind == SOL_POLY) return poly_sd(so, L->y - so->side * 0.5 * L->dg, L->z);
    double xw[3], f, g[3], H[9];
    for (int r = 0; r < 3; ++r)
        xw[r] = w->place_inv[4 * r] * L->xn[0] + w->place_inv[4 * r + 1] * L->xn[1] + w->place_inv[4 * r + 2] * L->xn[2] +
                w->place_inv[4 * r + 3];
    if (wt_surface_eval_f64(&so->sf, xw, &f, g, H) != WT_OK) return INFINITY;
    const double gn = norm3(g);
    return gn > 0 ? f / gn : INFINITY;
}

static int dist_eval(const wt_wp *w, const double x[3], double *s_hint, double *d, int *which)
{
    local L;
    const int rc = to_local(w, x, s_hint, &L);
    if (rc) return rc;
    double best = INFINITY;
    int bi = -1;
    for (int i = 0; i < w->nsol; ++i) {
        const double v = solid_sd(w, &w->sol[i], &L);
        if (v < best) { best = v; bi = i; }
    }
    if (!isfinite(best)) return -ERANGE;
    *d = best;
    if (which) *which = bi;
    return 0;
}

int wt_wp_distance(const wt_wp *wp, const double x[3], double *s_hint, double *dist_m, int *solid_out)
{
    if (!wp || !x || !dist_m) return -EINVAL;
    if (!fin3(x)) return -EDOM;
    return dist_eval(wp, x, s_hint, dist_m, solid_out);
}

int wt_wp_normal(const wt_wp *wp, const double x[3], double *s_hint, double n[3])
{
    if (!wp || !x || !n) return -EINVAL;
    if (!fin3(x)) return -EDOM;
    const double h = 1e-6;
    double s = s_hint ? *s_hint : NAN;
    for (int i = 0; i < 3; ++i) {
        double a[3] = { x[0], x[1], x[2] }, b[3] = { x[0], x[1], x[2] }, fa, fb;
        a[i] += h;
        b[i] -= h;
        int rc = dist_eval(wp, a, &s, &fa, NULL);
        if (!rc) rc = dist_eval(wp, b, &s, &fb, NULL);
        if (rc) return rc;
        n[i] = (fa - fb) / (2 * h);
    }
    if (!(norm3(n) > 0)) return -ERANGE;
    unit3(n);
    if (s_hint) *s_hint = s;
    return 0;
}

int wt_wp_raycast(const wt_wp *wp, const double o[3], const double d_in[3], double max_m, double *s_hint,
                  wt_wp_hit *hit)
{
    return wt_wp_raycast_from(wp, o, d_in, 0, max_m, s_hint, hit);
}

int wt_wp_raycast_from(const wt_wp *wp, const double o[3], const double d_in[3], double from_m, double max_m,
                       double *s_hint, wt_wp_hit *hit)
{
    if (!wp || !o || !d_in || !hit) return -EINVAL;
    if (!fin3(o) || !fin3(d_in) || !isfinite(max_m) || !isfinite(from_m)) return -EDOM;
    double d[3] = { d_in[0], d_in[1], d_in[2] };
    if (!(norm3(d) > 0) || !(max_m >= 0) || !(from_m >= 0 && from_m <= max_m)) return -EINVAL;
    unit3(d);
    double s = s_hint ? *s_hint : NAN;
    memset(hit, 0, sizeof *hit);
    double lam = from_m, phi;
    int which = -1, evals = 1, rc;
    const double x0[3] = { o[0] + lam * d[0], o[1] + lam * d[1], o[2] + lam * d[2] };
    if ((rc = dist_eval(wp, x0, &s, &phi, &which))) return rc;
    double lp = NAN, pp = NAN; /* previous sample (outside) */
    double la = NAN, pa = NAN, lb = NAN, pb = NAN; /* bracket: a outside, b inside */
    int bracket = phi <= 0;
    if (bracket) { /* the start is in the material */
        hit->dist_m = lam;
        memcpy(hit->point_m, x0, sizeof hit->point_m);
        hit->cos_incidence = 1;
        hit->solid = which;
        hit->evals = evals;
        if (s_hint) *s_hint = s;
        return 1;
    }
    for (int it = 0; it < RAY_ITER && !bracket; ++it) {
        if (phi < RAY_TOL) { la = lb = lam; pa = pb = phi; bracket = 2; break; }
        double step = phi * wp->step_scale;
        if (isfinite(lp) && pp > phi && phi < 5e-4) { /* near the surface: the secant toward it */
            const double sec = phi * (lam - lp) / (pp - phi);
            const double cap = step + 1e-3;
            if (sec > step) step = sec < cap ? sec : cap;
        }
        double ln = lam + step;
        if (ln > max_m) ln = max_m;
        double pn;
        const double x[3] = { o[0] + ln * d[0], o[1] + ln * d[1], o[2] + ln * d[2] };
        if ((rc = dist_eval(wp, x, &s, &pn, &which))) return rc;
        ++evals;
        if (pn <= 0) { la = lam; pa = phi; lb = ln; pb = pn; bracket = 1; break; }
        if (ln >= max_m) return 0; /* miss (hit untouched beyond the cleared struct) */
        lp = lam; pp = phi;
        lam = ln; phi = pn;
    }
    if (!bracket) return 0;
    /* Illinois on [la, lb] */
    int side = 0;
    for (int it = 0; bracket == 1 && it < 80; ++it) {
        if (lb - la < 1e-12 || pa < RAY_TOL) break;
        const double lm = (la * pb - lb * pa) / (pb - pa);
        const double x[3] = { o[0] + lm * d[0], o[1] + lm * d[1], o[2] + lm * d[2] };
        double pm;
        if ((rc = dist_eval(wp, x, &s, &pm, &which))) return rc;
        ++evals;
        if (pm > 0) {
            la = lm; pa = pm;
            if (side == -1) pb *= 0.5;
            side = -1;
        } else {
            lb = lm; pb = pm;
            if (side == 1) pa *= 0.5;
            side = 1;
        }
        if (fabs(pm) < RAY_TOL) { la = lb = lm; break; }
    }
    const double lh = pa < -pb ? la : lb;
    hit->dist_m = lh;
    for (int i = 0; i < 3; ++i) hit->point_m[i] = o[i] + lh * d[i];
    double slope = NAN;
    if (bracket == 1 && lb > la) slope = (pb - pa) / (lb - la);
    if (!isfinite(slope) && isfinite(lp) && lam > lp) slope = (phi - pp) / (lam - lp);
    const double ci = isfinite(slope) ? -slope : 1;
    hit->cos_incidence = ci < 0 ? 0 : ci > 1 ? 1 : ci;
    hit->solid = which;
    hit->evals = evals;
    if (s_hint) *s_hint = s;
    return 1;
}

/* ------------------------------------------------------------ the actual seam */

static void refit(const wt_wp *w, const double x[3], double y[3])
{
    double d[3] = { x[0] - w->p0[0], x[1] - w->p0[1], x[2] - w->p0[2] };
    mv(w->R, d, y);
    for (int i = 0; i < 3; ++i) y[i] += w->p0[i] + w->off[i];
}

/* c(s) = A(p + δ), c' = R(p' + δ'), and the frame */
static void seam_eval(const wt_wp *w, double s, wt_wp_seam_pt *o, double dc[3], double d2c[3])
{
    frame f;
    frame_at(w, s, &f, 1);
    double a, b, da, db, dg;
    distortion(w, s, &a, &b, &da, &db, &dg);
    double x[3], dx[3], t[3], ns[3];
    for (int i = 0; i < 3; ++i) {
        x[i] = f.p[i] + a * f.us[i] + b * f.ns[i];
        dx[i] = f.dp[i] + da * f.us[i] + a * f.dus[i] + db * f.ns[i] + b * f.dns[i];
    }
    o->s_m = s;
    refit(w, x, o->p_m);
    mv(w->R, dx, t);
    if (dc) memcpy(dc, t, sizeof t);
    if (d2c) mv(w->R, f.d2p, d2c);
    unit3(t);
    mv(w->R, f.ns, ns);
    const double c = dot3(ns, t);
    for (int i = 0; i < 3; ++i) ns[i] -= c * t[i];
    unit3(ns);
    memcpy(o->t, t, sizeof t);
    memcpy(o->ns, ns, sizeof ns);
    cross3(ns, t, o->us);
    const wt_joint_def *j = &w->joint;
    double by = 0, bz = 1;
    o->gap_m = 0;
    switch (j->kind) {
    case WT_JOINT_FILLET: by = cos(0.5 * j->angle_rad); bz = sin(0.5 * j->angle_rad); break;
    case WT_JOINT_LAP: by = bz = sqrt(0.5); break;
    case WT_JOINT_BUTT:
    case WT_JOINT_VGROOVE: o->gap_m = j->gap_m + dg; break;
    default: break;
    }
    if (j->kind != WT_JOINT_SURFACES) {
        for (int i = 0; i < 3; ++i) o->bisector[i] = by * o->us[i] + bz * o->ns[i];
        return;
    }
    /* the surfaces' outward normals at the nominal point, into the world, summed */
    double xw[3], xn[3], nsum[3] = { 0, 0, 0 };
    for (int i = 0; i < 3; ++i) xn[i] = f.p[i];
    for (int r = 0; r < 3; ++r)
        xw[r] = w->place_inv[4 * r] * xn[0] + w->place_inv[4 * r + 1] * xn[1] + w->place_inv[4 * r + 2] * xn[2] +
                w->place_inv[4 * r + 3];
    for (int k = 0; k < w->nsol; ++k) {
        double fv, g[3], H[9], gw[3], gr[3];
        if (wt_surface_eval_f64(&w->sol[k].sf, xw, &fv, g, H) != WT_OK) continue;
        const double P[9] = { w->def.place[0], w->def.place[1], w->def.place[2], w->def.place[4], w->def.place[5],
                              w->def.place[6], w->def.place[8], w->def.place[9], w->def.place[10] };
        mv(P, g, gw);
        unit3(gw);
        mv(w->R, gw, gr);
        for (int i = 0; i < 3; ++i) nsum[i] += gr[i];
    }
    if (!(norm3(nsum) > 1e-9)) memcpy(nsum, o->ns, sizeof nsum);
    unit3(nsum);
    memcpy(o->bisector, nsum, sizeof nsum);
}

int wt_wp_seam_at(const wt_wp *wp, double s_m, wt_wp_seam_pt *out)
{
    if (!wp || !out) return -EINVAL;
    if (!isfinite(s_m)) return -EDOM;
    seam_eval(wp, wrap_s(wp, s_m), out, NULL, NULL);
    return 0;
}

int wt_wp_seam_nearest(const wt_wp *wp, const double x[3], double s_hint, wt_wp_seam_pt *out, double err_tun[3])
{
    if (!wp || !x || !out) return -EINVAL;
    if (!fin3(x)) return -EDOM;
    double s = s_hint;
    if (!isfinite(s)) { /* start at the nominal foot of the un-fitted point */
        double x1[3];
        unfit(wp, x, x1);
        foot(wp, x1, NAN, &s);
    }
    double dc[3], d2c[3];
    int ok = 0;
    for (int it = 0; it < 40; ++it) {
        seam_eval(wp, s, out, dc, d2c);
        const double r[3] = { x[0] - out->p_m[0], x[1] - out->p_m[1], x[2] - out->p_m[2] };
        const double q = dot3(dc, dc), g = dot3(r, dc);
        double dg = -q + dot3(r, d2c);
        if (dg > -0.25 * q) dg = -0.25 * q;
        double ds = -g / dg;
        if (ds > 0.01) ds = 0.01;
        if (ds < -0.01) ds = -0.01;
        s = wrap_s(wp, s + ds);
        if (fabs(ds) < 1e-13 + 1e-12 * fabs(s)) { ok = 1; break; }
    }
    if (!ok) return -ERANGE;
    seam_eval(wp, s, out, NULL, NULL);
    if (err_tun) {
        const double r[3] = { x[0] - out->p_m[0], x[1] - out->p_m[1], x[2] - out->p_m[2] };
        err_tun[0] = dot3(r, out->t);
        err_tun[1] = dot3(r, out->us);
        err_tun[2] = dot3(r, out->ns);
    }
    return 0;
}

int wt_wp_seam_plane(const wt_wp *wp, const double o[3], const double n_in[3], double s_hint, wt_wp_seam_pt *out)
{
    if (!wp || !o || !n_in || !out) return -EINVAL;
    if (!fin3(o) || !fin3(n_in) || !isfinite(s_hint)) return -EDOM;
    double n[3] = { n_in[0], n_in[1], n_in[2] };
    if (!(norm3(n) > 0)) return -EINVAL;
    unit3(n);
    double s = s_hint, dc[3];
    for (int it = 0; it < 40; ++it) {
        seam_eval(wp, s, out, dc, NULL);
        const double h = (out->p_m[0] - o[0]) * n[0] + (out->p_m[1] - o[1]) * n[1] + (out->p_m[2] - o[2]) * n[2];
        const double dh = dot3(dc, n);
        if (!(fabs(dh) > 1e-3)) return -ERANGE; /* the seam runs (almost) in the plane */
        double ds = -h / dh;
        if (ds > 0.02) ds = 0.02;
        if (ds < -0.02) ds = -0.02;
        s = wrap_s(wp, s + ds);
        if (fabs(ds) < 1e-13 + 1e-12 * fabs(s)) {
            seam_eval(wp, s, out, NULL, NULL);
            return 0;
        }
    }
    return -ERANGE;
}

/* ------------------------------------------------------------ lifetime */

static void set_R(wt_wp *w)
{
    double T[16];
    const double z[3] = { 0, 0, 0 };
    wt_tf_from_pose_f64(z, w->rot, T);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) w->R[3 * r + c] = T[4 * r + c];
}

int wt_wp_set_fitup(wt_wp *wp, const double offset_m[3], const double rot_rad[3])
{
    if (!wp || !offset_m || !rot_rad) return -EINVAL;
    if (!fin3(offset_m) || !fin3(rot_rad)) return -EDOM;
    memcpy(wp->off, offset_m, sizeof wp->off);
    memcpy(wp->rot, rot_rad, sizeof wp->rot);
    set_R(wp);
    return 0;
}

void wt_wp_get_fitup(const wt_wp *wp, double offset_m[3], double rot_rad[3])
{
    if (!wp) return;
    if (offset_m) memcpy(offset_m, wp->off, sizeof wp->off);
    if (rot_rad) memcpy(rot_rad, wp->rot, sizeof wp->rot);
}

const wt_seam_f64 *wt_wp_nominal(const wt_wp *wp) { return wp ? &wp->sm : NULL; }
double wt_wp_length(const wt_wp *wp) { return wp ? wp->L : 0; }
const wt_joint_def *wt_wp_joint(const wt_wp *wp) { return wp ? &wp->joint : NULL; }
int wt_wp_solids(const wt_wp *wp) { return wp ? wp->nsol : 0; }

void wt_wp_destroy(wt_wp *wp)
{
    if (!wp) return;
    free(wp->table);
    free(wp->st);
    free(wp);
}

/* the distortion's largest slope |δ'| (a bound), for the safe step */
static double max_slope(const wt_wp *w)
{
    double lat = 0, ver = 0;
    if (w->bow_lat_rho > 0) lat += 0.5 * w->L / (w->bow_lat_rho - fabs(w->dist.bow_lat_m));
    if (w->bow_rho > 0) ver += 0.5 * w->L / (w->bow_rho - fabs(w->dist.bow_m));
    if (w->dist.wave_m != 0) lat += 2 * M_PI * fabs(w->dist.wave_m) / w->wave_len;
    if (w->dist.wave_v_m != 0) ver += 2 * M_PI * fabs(w->dist.wave_v_m) / w->wave_v_len;
    return sqrt(lat * lat + ver * ver) + 0.5 * fabs(w->dist.gap_m) / w->L;
}

int wt_wp_create(const wt_seam_def_f64 *seam, const wt_joint_def *joint, const wt_wp_def *dist, wt_wp **out,
                 char *err, size_t errlen)
{
    if (!seam || !joint || !out) return efail(err, errlen, "workpiece: NULL argument");
    *out = NULL;
    wt_wp *w = calloc(1, sizeof *w);
    if (!w) return -ENOMEM;
    w->def = *seam;
    w->joint = *joint;
    if (dist) w->dist = *dist;
    int rc = 0;
    /* the nominal seam */
    wt_status st = WT_OK;
    for (uint32_t cap = 4096; cap <= (1u << 21); cap *= 2) {
        free(w->table);
        w->table = malloc(cap * sizeof *w->table);
        if (!w->table) { rc = -ENOMEM; goto fail; }
        st = wt_seam_init_f64(&w->sm, seam, w->table, cap);
        if (st != WT_E_CAPACITY && st != WT_E_MAXITER) break;
    }
    if (st != WT_OK) { rc = efail(err, errlen, "workpiece: the seam cannot be built (%s)", wt_status_str(st)); goto fail; }
    w->L = wt_seam_length_f64(&w->sm);
    w->closed = wt_seam_is_closed_f64(&w->sm);
    {
        const int sectioned = seam->kind == WT_SEAM_LINE || seam->kind == WT_SEAM_ARC || seam->kind == WT_SEAM_HELIX;
        if (sectioned != (joint->kind != WT_JOINT_SURFACES)) {
            rc = efail(err, errlen, "workpiece: a %s seam cannot have a %s joint", wt_seam_kind_str(seam->kind),
                       wt_joint_kind_str(joint->kind));
            goto fail;
        }
    }
    /* stations */
    int N = (int)ceil(w->L / 1e-3);
    if (N < 32) N = 32;
    w->h = w->L / N;
    w->nst = N + 1;
    w->st = malloc((size_t)w->nst * ST_STRIDE * sizeof *w->st);
    if (!w->st) { rc = -ENOMEM; goto fail; }
    for (int k = 0; k < w->nst; ++k) {
        wt_seam_point_f64 p;
        double s = k * w->h;
        if (k == N) s = w->L;
        st = wt_seam_eval_f64(&w->sm, s, &p);
        if (st != WT_OK) { rc = efail(err, errlen, "workpiece: seam evaluation at s=%g failed (%s)", s, wt_status_str(st)); goto fail; }
        double *S = w->st + (size_t)k * ST_STRIDE;
        memcpy(S, p.p_m, 3 * sizeof(double));
        memcpy(S + 3, p.t, 3 * sizeof(double));
        memcpy(S + 6, p.ns, 3 * sizeof(double));
        cross3(p.dW, p.ns, S + 9);
    }
    memcpy(w->p0, w->st, sizeof w->p0);
    wt_tf_inv_f64(seam->place, w->place_inv);
    /* distortion */
    {
        const wt_wp_def *D = &w->dist;
        for (int i = 0; i < 2; ++i) {
            const double A = i ? D->bow_lat_m : D->bow_m;
            if (!(fabs(A) <= w->L / 8))
                { rc = efail(err, errlen, "workpiece: %s=%g: the bow must be at most 1/8 of the seam's length (%g m)", i ? "bow_lat" : "bow", A, w->L); goto fail; }
            const double rho = A != 0 ? (0.25 * w->L * w->L + A * A) / (2 * fabs(A)) : 0;
            if (i) w->bow_lat_rho = rho;
            else w->bow_rho = rho;
        }
        w->wave_len = D->wave_len_m;
        w->wave_v_len = D->wave_v_len_m;
        if (w->closed) {
            if (D->wave_m != 0) w->wave_len = w->L / fmax(1.0, round(w->L / D->wave_len_m));
            if (D->wave_v_m != 0) w->wave_v_len = w->L / fmax(1.0, round(w->L / D->wave_v_len_m));
        }
        if ((D->wave_m != 0 && !(w->wave_len > 0)) || (D->wave_v_m != 0 && !(w->wave_v_len > 0)))
            { rc = efail(err, errlen, "workpiece: a wave needs a wavelength > 0"); goto fail; }
        if (D->gap_m != 0) {
            if (joint->kind != WT_JOINT_BUTT && joint->kind != WT_JOINT_VGROOVE)
                { rc = efail(err, errlen, "workpiece: gap=%g: a gap change needs a butt or vgroove joint, not %s", D->gap_m, wt_joint_kind_str(joint->kind)); goto fail; }
            const double g1 = joint->gap_m + D->gap_m;
            if (!(g1 >= 0 && g1 <= 0.01))
                { rc = efail(err, errlen, "workpiece: gap=%g: the root gap at the end would be %g m (must stay in [0, 0.01])", D->gap_m, g1); goto fail; }
        }
        if (!fin3(D->offset_m) || !fin3(D->rot_rad))
            { rc = efail(err, errlen, "workpiece: non-finite fit-up"); goto fail; }
    }
    if ((rc = build_solids(w, err, errlen))) goto fail;
    w->step_scale = 1.0 / (1.0 + max_slope(w));
    w->distorted = w->dist.bow_m != 0 || w->dist.bow_lat_m != 0 || w->dist.wave_m != 0 || w->dist.wave_v_m != 0 ||
                   w->dist.gap_m != 0;
    memcpy(w->off, w->dist.offset_m, sizeof w->off);
    memcpy(w->rot, w->dist.rot_rad, sizeof w->rot);
    set_R(w);
    *out = w;
    return 0;
fail:
    wt_wp_destroy(w);
    return rc;
}
