/* wt_feat.c — joint-feature extraction from a laser-line profile (wt_feat.h). */
#include "wt_feat.h"

#include <math.h>
#include <stddef.h>

#define LAB_INVALID 0xFFu
#define LAB_FREE 0u
#define MAX_FACES 4u
#define ROUNDS 1

typedef struct {
    const float *x, *z;
    uint32_t n;
    const wt_feat_cfg *c;
    wt_feat_work *w;
    uint32_t stride;       /* faces are found on every stride-th point (<= WT_FEAT_DETECT of them) */
    uint32_t min_sub;      /* min_points on that subsample */
} ctx;

static float sq(float a) { return a * a; }
static float cr2(const float a[2], const float b[2]) { return a[0] * b[1] - a[1] * b[0]; }
static float dot2(const float a[2], const float b[2]) { return a[0] * b[0] + a[1] * b[1]; }
static float clampf(float v, float lo, float hi) { return v < lo ? lo : v > hi ? hi : v; }
static int unit2(float v[2])
{
    const float n = sqrtf(v[0] * v[0] + v[1] * v[1]);
    if (!(n > 1e-12f)) return 0;
    v[0] /= n;
    v[1] /= n;
    return 1;
}

const char *wt_feat_joint_str(wt_feat_joint j)
{
    switch (j) {
    case WT_FEAT_CORNER: return "corner";
    case WT_FEAT_LAP: return "lap";
    case WT_FEAT_VGROOVE: return "vgroove";
    case WT_FEAT_BUTT: return "butt";
    case WT_FEAT_JOINT_COUNT: break;
    }
    return "unknown";
}

const char *wt_feat_why_str(wt_feat_why w)
{
    switch (w) {
    case WT_FEAT_FOUND: return "found";
    case WT_FEAT_TOO_FEW_POINTS: return "too few points";
    case WT_FEAT_NO_FACE: return "no face";
    case WT_FEAT_ONE_FACE: return "one face only";
    case WT_FEAT_ANGLE: return "faces at the wrong angle";
    case WT_FEAT_CONVEX: return "convex corner";
    case WT_FEAT_FAR: return "root far from the data";
    case WT_FEAT_NO_STEP: return "no step";
    case WT_FEAT_NO_GAP: return "no gap";
    case WT_FEAT_WHY_COUNT: break;
    }
    return "unknown";
}

void wt_feat_cfg_default(wt_feat_cfg *c, wt_feat_joint j)
{
    if (!c) return;
    c->joint = j;
    c->tol_m = 2e-4f;
    c->min_angle_rad = 0.17453293f; /* 10° */
    c->max_extrap_m = j == WT_FEAT_VGROOVE ? 6e-3f : 2e-3f;
    c->min_step_m = 3e-4f;
    c->min_gap_m = j == WT_FEAT_VGROOVE ? 3e-4f : 2e-4f;
    c->min_points = 15;
    c->curved_faces = j == WT_FEAT_CORNER ? 1u : 0u;
    c->hypotheses = 16;
}

wt_status wt_feat_cfg_check(const wt_feat_cfg *c)
{
    if (!c || (unsigned)c->joint >= (unsigned)WT_FEAT_JOINT_COUNT) return WT_E_ARG;
    if (!(c->tol_m > 0.0f && c->tol_m <= 0.01f)) return WT_E_ARG;
    if (!(c->min_angle_rad > 0.0f && c->min_angle_rad <= 0.7853982f)) return WT_E_ARG;
    if (!(c->max_extrap_m >= 0.0f && c->max_extrap_m <= 0.1f)) return WT_E_ARG;
    if (!(c->min_step_m >= 0.0f && c->min_step_m <= 0.1f) || !(c->min_gap_m >= 0.0f && c->min_gap_m <= 0.1f))
        return WT_E_ARG;
    if (c->min_points < 3 || c->hypotheses < 1 || c->hypotheses > WT_FEAT_MAX_HYP) return WT_E_ARG;
    if (c->curved_faces > 1u) return WT_E_ARG;
    return WT_OK;
}

/* ------------------------------------------------------------ faces
 * A face is a frame — a point c on it and the unit tangent u there, n =
 * (−u_z, u_x) across — and its shape across the frame, w(t) = k·t²
 * (t = (p − c)·u, w = (p − c)·n; k = 0 for a plate). A fit accumulates the
 * points' (t, w) in the current frame and fits w = a + b·t (+ c·t² when
 * curves are allowed and the curvature is significant) by least squares,
 * then re-frames at the data's middle on the curve: a, b go to 0 again. In
 * a frame that follows the data the slopes stay small, so the fit is total
 * least squares to second order in the slope. */

#define TS 100.0f          /* t is accumulated in units of 1/TS m (conditioning) */

typedef struct {
    float S[5], W[3], ww;   /* Σ ts^i, Σ w·ts^i, Σ w² (ts = TS·t) */
    float lo, hi;           /* extent of t */
    uint32_t m;
} acc;

static void acc_init(acc *A)
{
    for (int i = 0; i < 5; ++i) A->S[i] = 0;
    A->W[0] = A->W[1] = A->W[2] = A->ww = 0;
    A->lo = INFINITY;
    A->hi = -INFINITY;
    A->m = 0;
}

static void acc_add(acc *A, float t, float w)
{
    const float ts = TS * t, t2 = ts * ts;
    A->S[0] += 1.0f; A->S[1] += ts; A->S[2] += t2; A->S[3] += t2 * ts; A->S[4] += t2 * t2;
    A->W[0] += w; A->W[1] += w * ts; A->W[2] += w * t2;
    A->ww += w * w;
    if (t < A->lo) A->lo = t;
    if (t > A->hi) A->hi = t;
    ++A->m;
}

/* (t, w) of point i in face L's frame, and its distance across from the face's curve */
static float face_res(const ctx *q, uint32_t i, const wt_feat_line *L, float *t)
{
    const float dx = q->x[i] - L->c[0], dz = q->z[i] - L->c[1];
    const float tt = dx * L->u[0] + dz * L->u[1], w = -L->u[1] * dx + L->u[0] * dz;
    *t = tt;
    return w - L->k * tt * tt;
}

/* Fit the accumulated points (in frame L) and re-frame L at their middle.
 * curves: a parabola is allowed; it is kept when its sagitta over the data
 * exceeds tol/5 and its curvature term is significant (> 4 σ). Returns the
 * count. */
static uint32_t acc_fit(const ctx *q, const acc *A, int curves, wt_feat_line *L)
{
    L->n = (uint16_t)A->m;
    if (A->m < 3) return A->m;
    const float *S = A->S, *W = A->W;
    /* the line: [S0 S1; S1 S2] (a b) = (W0 W1) */
    const float d2 = S[0] * S[2] - S[1] * S[1];
    if (!(d2 > 0.0f)) return 0;
    float a = (W[0] * S[2] - W[1] * S[1]) / d2, b = (S[0] * W[1] - S[1] * W[0]) / d2, c = 0.0f;
    float rss = A->ww - a * W[0] - b * W[1];
    if (curves && A->m >= 8) {
        const float m00 = S[2] * S[4] - S[3] * S[3], m01 = S[1] * S[4] - S[2] * S[3], m02 = S[1] * S[3] - S[2] * S[2];
        const float det = S[0] * m00 - S[1] * m01 + S[2] * m02;
        if (fabsf(det) > 1e-9f * S[0] * S[2] * S[4]) {
            const float a2 = (W[0] * m00 - W[1] * m01 + W[2] * m02) / det;
            const float b2 = (S[0] * (W[1] * S[4] - S[3] * W[2]) - S[1] * (W[0] * S[4] - S[2] * W[2]) +
                              S[2] * (W[0] * S[3] - S[2] * W[1])) / det;
            const float c2 = (S[0] * (S[2] * W[2] - S[3] * W[1]) - S[1] * (S[1] * W[2] - S[3] * W[0]) +
                              S[2] * (S[1] * W[1] - S[2] * W[0])) / det;
            const float rss2 = A->ww - a2 * W[0] - b2 * W[1] - c2 * W[2];
            const float sig = sqrtf((rss2 > 0.0f ? rss2 : 0.0f) / ((float)A->m - 3.0f) * (d2 / det));
            const float h = 0.5f * TS * (A->hi - A->lo);
            /* a curve: a sagitta that would move the corner (tol/40) and significant (> 4 σ) */
            if (fabsf(c2) * h * h > q->c->tol_m / 40.0f && fabsf(c2) > 4.0f * sig) {
                a = a2; b = b2; c = c2; rss = rss2;
            }
        }
    }
    /* re-frame at the middle of the data, on the curve, along its tangent there */
    const float tm = 0.5f * (A->lo + A->hi), tms = TS * tm;
    const float wm = a + b * tms + c * tms * tms + L->k * tm * tm;
    const float s = (b + 2.0f * c * tms) * TS + 2.0f * L->k * tm; /* dw/dt at tm */
    const float n0[2] = { -L->u[1], L->u[0] };
    float u[2] = { L->u[0] + s * n0[0], L->u[1] + s * n0[1] };
    unit2(u);
    const float sec = sqrtf(1.0f + s * s);
    L->c[0] += tm * L->u[0] + wm * n0[0];
    L->c[1] += tm * L->u[1] + wm * n0[1];
    L->u[0] = u[0];
    L->u[1] = u[1];
    L->k = (c * TS * TS + L->k) / (sec * sec * sec);
    L->lo = (A->lo - tm) * sec;
    L->hi = (A->hi - tm) * sec;
    L->rms_m = sqrtf((rss > 0.0f ? rss : 0.0f) / (float)A->m);
    return A->m;
}

/* The band a fitted face keeps its points in: 4 × its residual RMS (the
 * noise, as measured), between tol/4 and tol — in-band outliers beyond
 * 4 σ are left out of the fit. */
static float band_of(const ctx *q, const wt_feat_line *L)
{
    return clampf(4.0f * L->rms_m, 0.25f * q->c->tol_m, q->c->tol_m);
}

/* One pass over idx[0..m): the points within `tol` of face L become face k
 * (the others free), L is refitted. With hist, also their histogram along
 * L over [L->lo, L->hi] (256 bins, for trim). */
static uint32_t relabel(const ctx *q, const uint16_t *idx, uint32_t m, uint8_t k, wt_feat_line *L, int curves,
                        uint8_t *hist, float tol)
{
    uint8_t *lab = q->w->lab;
    const float span = L->hi - L->lo;
    const float ib = span > 0.0f ? 256.0f / span : 0.0f;
    if (hist)
        for (uint32_t b = 0; b < 256u; ++b) hist[b] = 0;
    acc A;
    acc_init(&A);
    for (uint32_t j = 0; j < m; ++j) {
        const uint16_t i = idx[j];
        float t;
        const float r = face_res(q, i, L, &t);
        if (fabsf(r) < tol) {
            lab[i] = k;
            acc_add(&A, t, r);
            if (hist) {
                const int b = (int)clampf((t - L->lo) * ib, 0.0f, 255.0f);
                if (hist[b] < 255u) ++hist[b];
            }
        } else {
            lab[i] = LAB_FREE;
        }
    }
    return acc_fit(q, &A, curves, L);
}

/* Keep the face's main run of points: of the stretches along it separated
 * by more than `gap` without points (hist: their histogram taken over t in
 * [lo0, hi0] of the frame L0), the one holding the most; the points
 * elsewhere (another plate in line with this one, outliers that happen to
 * lie in the band) are freed and the face refitted. */
static uint32_t trim_face(const ctx *q, uint8_t k, wt_feat_line *L, const wt_feat_line *L0, float gap, int curves,
                          const uint8_t *hist)
{
    const float span = L0->hi - L0->lo;
    if (!(span > gap)) return L->n;
    const float bw = span / 256.0f;
    const int g = (int)(gap / bw) + 1;
    int best_lo = 0, best_hi = 255, lo = -1, last = -1, first = -1;
    uint32_t best = 0, cnt = 0;
    for (int b = 0; b <= 256; ++b) {
        const int occ = b < 256 && hist[b] > 0;
        if (occ && first < 0) first = b;
        if (occ && lo >= 0 && b - last > g) { /* a stretch ended at `last` */
            if (cnt > best) { best = cnt; best_lo = lo; best_hi = last; }
            lo = -1;
            cnt = 0;
        }
        if (occ) {
            if (lo < 0) lo = b;
            last = b;
            cnt += hist[b];
        }
        if (b == 256 && lo >= 0 && cnt > best) { best = cnt; best_lo = lo; best_hi = last; }
    }
    if (best_lo == first && best_hi == last) return L->n; /* one stretch: nothing to trim */
    const float tlo = L0->lo + (float)best_lo * bw, thi = L0->lo + (float)(best_hi + 1) * bw;
    uint8_t *lab = q->w->lab;
    acc A;
    acc_init(&A);
    *L = *L0;
    for (uint32_t i = 0; i < q->n; ++i) {
        if (lab[i] != k) continue;
        float t;
        const float r = face_res(q, i, L0, &t);
        if (t < tlo || t > thi) lab[i] = LAB_FREE;
        else acc_add(&A, t, r);
    }
    return acc_fit(q, &A, curves, L);
}

/* The next face: RANSAC over the free points (on the detection subsample
 * unless full), refined by least squares (two passes; parabolas when the
 * joint allows curved faces), its main stretch kept (not for butts: their
 * face spans the gap); its points labelled k. Returns its points (0: no
 * face of min_points). */
static uint32_t next_face(const ctx *q, uint8_t k, wt_feat_line *L, int full)
{
    uint16_t *idx = q->w->idx;
    uint8_t *lab = q->w->lab;
    const uint32_t stride = full ? 1u : q->stride, min_sub = full ? q->c->min_points : q->min_sub;
    uint32_t m = 0;
    for (uint32_t i = 0; i < q->n; i += stride)
        if (lab[i] == LAB_FREE) idx[m++] = (uint16_t)i;
    if (m < min_sub) return 0;
    const float tol = q->c->tol_m, minlen = 2.0f * tol;
    const uint32_t sstride = m > WT_FEAT_SCORED ? (m + WT_FEAT_SCORED - 1u) / WT_FEAT_SCORED : 1u;
    uint32_t best = 0;
    float bn[2] = { 0, 0 }, ba[2] = { 0, 0 };
    for (uint32_t h = 0; h < q->c->hypotheses; ++h) {
        /* the golden-ratio sequence frac(h·φ)·m: spread over the list whatever m divides */
        const uint32_t i = (uint32_t)(((uint64_t)(h * 2654435769u + 0x9E3779B9u) * m) >> 32);
        uint32_t span = (m / 16u) * (1u + 2u * (h & 3u));
        if (span == 0) span = 1;
        uint32_t j = i + span;
        if (j >= m) {
            if (i < span) continue;
            j = i - span;
        }
        const uint16_t a = idx[i], b = idx[j];
        float nv[2] = { -(q->z[b] - q->z[a]), q->x[b] - q->x[a] };
        if (!(sqrtf(nv[0] * nv[0] + nv[1] * nv[1]) >= minlen) || !unit2(nv)) continue;
        const float d = nv[0] * q->x[a] + nv[1] * q->z[a];
        uint32_t score = 0;
        for (uint32_t t = 0; t < m; t += sstride) {
            const uint16_t p = idx[t];
            if (fabsf(nv[0] * q->x[p] + nv[1] * q->z[p] - d) < tol) ++score;
        }
        if (score > best) {
            best = score;
            bn[0] = nv[0];
            bn[1] = nv[1];
            ba[0] = q->x[a];
            ba[1] = q->z[a];
        }
    }
    if (best * sstride < min_sub) return 0;
    /* the hypothesis as a straight face, then two passes (the second with the histogram for the trim) */
    const int curves = q->c->curved_faces;
    L->c[0] = ba[0];
    L->c[1] = ba[1];
    L->u[0] = bn[1];
    L->u[1] = -bn[0];
    L->k = 0;
    L->lo = -1.0f;
    L->hi = 1.0f;
    if (relabel(q, idx, m, k, L, curves, NULL, tol) < 3) return 0;
    const int trim = q->c->joint != WT_FEAT_BUTT;
    const wt_feat_line L0 = *L;
    uint32_t n = relabel(q, idx, m, k, L, curves, trim ? q->w->hist : NULL, band_of(q, L));
    if (trim && n >= 3) n = trim_face(q, k, L, &L0, 1e-3f, curves, q->w->hist);
    return n >= min_sub ? n : 0;
}

/* The point where two faces meet: the intersection of their tangents,
 * refined on the curves (Newton, 4 rounds). 0 if they are within
 * min_angle of parallel there. */
static int intersect(const wt_feat_line *A, const wt_feat_line *B, float min_sin, float p[2])
{
    float pa[2] = { A->c[0], A->c[1] }, ua[2] = { A->u[0], A->u[1] };
    float pb[2] = { B->c[0], B->c[1] }, ub[2] = { B->u[0], B->u[1] };
    const int rounds = (fabsf(A->k) > 0.0f || fabsf(B->k) > 0.0f) ? 4 : 0; /* curved: Newton on the curves */
    for (int r = 0;; ++r) {
        const float s = cr2(ua, ub);
        if (!(fabsf(s) >= min_sin)) return 0;
        const float d[2] = { pb[0] - pa[0], pb[1] - pa[1] };
        const float a = cr2(d, ub) / s;
        p[0] = pa[0] + a * ua[0];
        p[1] = pa[1] + a * ua[1];
        if (r >= rounds) return 1;
        /* the tangents at the curves' points nearest p */
        const wt_feat_line *F[2] = { A, B };
        float *P[2] = { pa, pb }, *U[2] = { ua, ub };
        for (int f = 0; f < 2; ++f) {
            const wt_feat_line *L = F[f];
            const float n0[2] = { -L->u[1], L->u[0] };
            const float t = (p[0] - L->c[0]) * L->u[0] + (p[1] - L->c[1]) * L->u[1];
            const float w = L->k * t * t, sl = 2.0f * L->k * t;
            P[f][0] = L->c[0] + t * L->u[0] + w * n0[0];
            P[f][1] = L->c[1] + t * L->u[1] + w * n0[1];
            U[f][0] = L->u[0] + sl * n0[0];
            U[f][1] = L->u[1] + sl * n0[1];
            unit2(U[f]);
        }
    }
}

/* A face seen from the corner p: the unit tangent there into its data, and
 * the data's extent from p along the face (from the frame: no pass). */
typedef struct {
    float d[2];
    float t0, t1;
    float tp;              /* p's t in the face's frame */
    float sg;              /* +1: the data lie at t > tp */
} ray;

static void face_ray(const wt_feat_line *L, const float p[2], ray *r)
{
    const float tp = (p[0] - L->c[0]) * L->u[0] + (p[1] - L->c[1]) * L->u[1];
    const float sg = tp <= 0.0f ? 1.0f : -1.0f; /* the frame's origin is the data's middle */
    const float sl = 2.0f * L->k * tp, n0[2] = { -L->u[1], L->u[0] };
    r->d[0] = sg * (L->u[0] + sl * n0[0]);
    r->d[1] = sg * (L->u[1] + sl * n0[1]);
    unit2(r->d);
    r->tp = tp;
    r->sg = sg;
    r->t0 = sg > 0.0f ? L->lo - tp : tp - L->hi;
    r->t1 = sg > 0.0f ? L->hi - tp : tp - L->lo;
}

/* Two faces a, b (labels ka, kb) refined as two pieces from their corner:
 * each point labelled free, ka or kb goes to the nearer face whose band
 * (tol) and stretch (from tol before the corner to 3 tol past its data) hold
 * it; both refitted; ROUNDS rounds, one pass each. 0 if the corner is lost
 * (parallel faces, a face below min_points). */
static int refine_corner(const ctx *q, uint8_t ka, uint8_t kb, wt_feat_line *A, wt_feat_line *B, float p[2])
{
    const float min_sin = sinf(q->c->min_angle_rad), tol = q->c->tol_m;
    const int ca = q->c->curved_faces;
    uint8_t *lab = q->w->lab;
    for (int r = 0; r < ROUNDS; ++r) {
        if (!intersect(A, B, min_sin, p)) return 0;
        const float ba = band_of(q, A), bb = band_of(q, B);
        ray ra, rb;
        face_ray(A, p, &ra);
        face_ray(B, p, &rb);
        const float ea = ra.t1 + 3.0f * tol, eb = rb.t1 + 3.0f * tol;
        acc Ma, Mb;
        acc_init(&Ma);
        acc_init(&Mb);
        for (uint32_t i = 0; i < q->n; ++i) {
            const uint8_t l = lab[i];
            if (l != LAB_FREE && l != ka && l != kb) continue;
            float ta, tb;
            const float oa = face_res(q, i, A, &ta), ob = face_res(q, i, B, &tb);
            const float sa = (ta - ra.tp) * ra.sg, sb = (tb - rb.tp) * rb.sg;
            const int ina = fabsf(oa) < ba && sa > -tol && sa < ea, inb = fabsf(ob) < bb && sb > -tol && sb < eb;
            if (ina && (!inb || fabsf(oa) <= fabsf(ob))) { lab[i] = ka; acc_add(&Ma, ta, oa); }
            else if (inb) { lab[i] = kb; acc_add(&Mb, tb, ob); }
            else lab[i] = LAB_FREE;
        }
        if (acc_fit(q, &Ma, ca, A) < q->c->min_points || acc_fit(q, &Mb, ca, B) < q->c->min_points) return 0;
    }
    return intersect(A, B, min_sin, p);
}

/* Corner checks and result from two refined faces meeting at p. */
static int corner_result(const ctx *q, const wt_feat_line *A, const wt_feat_line *B, const float p[2],
                         wt_feat_result *o)
{
    ray ra, rb;
    face_ray(A, p, &ra);
    face_ray(B, p, &rb);
    const float c = clampf(dot2(ra.d, rb.d), -1.0f, 1.0f), th = acosf(c);
    const float ma = q->c->min_angle_rad;
    if (!(th >= ma && th <= 3.14159265f - ma)) return WT_FEAT_ANGLE;
    float v[2] = { -p[0], -p[1] }; /* toward the sensor */
    if (!unit2(v)) return WT_FEAT_CONVEX;
    const float cab = cr2(ra.d, rb.d);
    if (!(cr2(ra.d, v) * cab > 0.0f && cr2(v, rb.d) * cab > 0.0f)) return WT_FEAT_CONVEX;
    if (ra.t0 > q->c->max_extrap_m || rb.t0 > q->c->max_extrap_m) return WT_FEAT_FAR;
    float nb[2] = { ra.d[0] + rb.d[0], ra.d[1] + rb.d[1] };
    unit2(nb);
    o->root_m[0] = p[0];
    o->root_m[1] = p[1];
    o->normal[0] = nb[0];
    o->normal[1] = nb[1];
    o->angle_rad = th;
    o->face[0] = *A;
    o->face[1] = *B;
    return WT_FEAT_FOUND;
}

static void finish(wt_feat_result *o, float tol)
{
    const wt_feat_line *A = &o->face[0], *B = &o->face[1];
    const uint32_t n = (uint32_t)A->n + B->n;
    o->inliers = (uint16_t)n;
    o->rms_m = n ? sqrtf(((float)A->n * sq(A->rms_m) + (float)B->n * sq(B->rms_m)) / (float)n) : 0.0f;
    const float frac = o->points ? (float)n / (float)o->points : 0.0f;
    o->quality = clampf(frac, 0.0f, 1.0f) * clampf(1.0f - o->rms_m / tol, 0.0f, 1.0f);
}

/* ------------------------------------------------------------ joints */

static int do_corner(const ctx *q, wt_feat_result *o)
{
    wt_feat_line A, B;
    if (!next_face(q, 1, &A, 0)) return WT_FEAT_NO_FACE;
    const float min_sin = sinf(q->c->min_angle_rad);
    float p[2];
    for (int attempt = 0;; ++attempt) {
        if (!next_face(q, 2, &B, 0)) return WT_FEAT_ONE_FACE;
        if (intersect(&A, &B, min_sin, p)) break;
        if (attempt == 2) return WT_FEAT_ANGLE;
        /* B continues A (a curved face found in two pieces): merge them and let A grow over both */
        uint16_t *idx = q->w->idx;
        uint8_t *lab = q->w->lab;
        uint32_t m = 0;
        for (uint32_t i = 0; i < q->n; i += q->stride)
            if (lab[i] == LAB_FREE || lab[i] == 1u || lab[i] == 2u) idx[m++] = (uint16_t)i;
        for (int r = 0; r < 2; ++r)
            if (relabel(q, idx, m, 1, &A, q->c->curved_faces, NULL, r ? band_of(q, &A) : q->c->tol_m) < q->min_sub)
                return WT_FEAT_NO_FACE;
    }
    if (!refine_corner(q, 1, 2, &A, &B, p)) return WT_FEAT_ANGLE;
    return corner_result(q, &A, &B, p, o);
}

/* the second smallest projection (p_i − p)·d over face k's points */
static float second_min(const ctx *q, uint8_t k, const float p[2], const float d[2])
{
    float m1 = INFINITY, m2 = INFINITY;
    for (uint32_t i = 0; i < q->n; ++i) {
        if (q->w->lab[i] != k) continue;
        const float t = (q->x[i] - p[0]) * d[0] + (q->z[i] - p[1]) * d[1];
        if (t < m1) { m2 = m1; m1 = t; }
        else if (t < m2) m2 = t;
    }
    return isfinite(m2) ? m2 : m1;
}

static int do_vgroove(const ctx *q, wt_feat_result *o)
{
    wt_feat_line F[MAX_FACES];
    uint32_t nf = 0;
    while (nf < MAX_FACES && next_face(q, (uint8_t)(nf + 1u), &F[nf], 0)) ++nf;
    if (nf == 0) return WT_FEAT_NO_FACE;
    if (nf == 1) return WT_FEAT_ONE_FACE;
    const float min_sin = sinf(q->c->min_angle_rad);
    int best = WT_FEAT_CONVEX;
    float depth = -1.0f;
    uint32_t bi = 0, bj = 0;
    wt_feat_result tmp;
    for (uint32_t i = 0; i < nf; ++i)
        for (uint32_t j = i + 1; j < nf; ++j) {
            float p[2];
            if (!intersect(&F[i], &F[j], min_sin, p)) continue;
            const int r = corner_result(q, &F[i], &F[j], p, &tmp);
            if (r != WT_FEAT_FOUND) {
                if (best != WT_FEAT_FOUND && r == WT_FEAT_FAR) best = r;
                continue;
            }
            const float dd = p[0] * p[0] + p[1] * p[1];
            if (dd > depth) { depth = dd; bi = i; bj = j; best = WT_FEAT_FOUND; }
        }
    if (best != WT_FEAT_FOUND) return best;
    const uint8_t ka = (uint8_t)(bi + 1u), kb = (uint8_t)(bj + 1u);
    wt_feat_line A = F[bi], B = F[bj];
    float p[2];
    if (!refine_corner(q, ka, kb, &A, &B, p)) return WT_FEAT_ANGLE;
    const int r = corner_result(q, &A, &B, p, o);
    if (r != WT_FEAT_FOUND) return r;
    /* the root gap between the bevels' inner ends */
    ray ra, rb;
    face_ray(&A, p, &ra);
    face_ray(&B, p, &rb);
    const float *da = ra.d, *db = rb.d, a0 = ra.t0, a1 = ra.t1, b0 = rb.t0, b1 = rb.t1;
    /* The last point seen on a bevel lies short of its edge by up to one point spacing (more when that
     * point dropped out), never beyond it — but an outlier can land in the bevel's band past its edge.
     * So per bevel the SECOND point from the apex (one outlier skipped: 1 to 2 spacings short), the
     * bevel nearer the apex (the edges are at one depth), moved 4/3 of its spacing outward (the mean
     * shortfall of the nearer of two). */
    const float t2a = second_min(q, ka, p, da), t2b = second_min(q, kb, p, db);
    const float ea[2] = { p[0] + t2a * da[0], p[1] + t2a * da[1] }, eb[2] = { p[0] + t2b * db[0], p[1] + t2b * db[1] };
    const float g = sqrtf(sq(ea[0] - eb[0]) + sq(ea[1] - eb[1]));
    o->gap_m = 0;
    if (g >= q->c->min_gap_m && a0 > 0.0f && b0 > 0.0f) {
        const float nb[2] = { o->normal[0], o->normal[1] };
        const float sa = A.n > 1 ? (a1 - a0) / (float)(A.n - 1) : 0.0f, sb = B.n > 1 ? (b1 - b0) / (float)(B.n - 1) : 0.0f;
        const float ta = t2a - 4.0f / 3.0f * sa, tb = t2b - 4.0f / 3.0f * sb;
        const float dpa = ta * dot2(da, nb), dpb = tb * dot2(db, nb);
        const float t = dpa <= dpb ? dpa : dpb;
        o->root_m[0] = p[0] + t * nb[0];
        o->root_m[1] = p[1] + t * nb[1];
        o->gap_m = 2.0f * t * tanf(0.5f * o->angle_rad); /* the bevels' distance at the root's depth */
    }
    return WT_FEAT_FOUND;
}

static int do_lap(const ctx *q, wt_feat_result *o)
{
    /* up to three faces; the plates are the most nearly parallel pair (the edge, when seen, is across) */
    wt_feat_line F[3];
    uint32_t nf = 0;
    while (nf < 3 && next_face(q, (uint8_t)(nf + 1u), &F[nf], 0)) ++nf;
    if (nf == 0) return WT_FEAT_NO_FACE;
    if (nf == 1) return WT_FEAT_ONE_FACE;
    uint32_t pi = 0, pj = 1;
    float pc0 = 2.0f;
    for (uint32_t i = 0; i < nf; ++i)
        for (uint32_t j = i + 1; j < nf; ++j) {
            const float c = fabsf(cr2(F[i].u, F[j].u));
            if (c < pc0) { pc0 = c; pi = i; pj = j; }
        }
    const float tol = q->c->tol_m;
    uint8_t *lab = q->w->lab, *ha = q->w->hist, *hb = q->w->hist2;
    wt_feat_line A = F[pi], B = F[pj];
    /* every point to the nearer plate (this relabels the third face's points too), one pass, with
     * both plates' histograms along them for the trim */
    const wt_feat_line A0 = A, B0 = B;
    const float sa = A.hi - A.lo, sb = B.hi - B.lo;
    const float ia = sa > 0.0f ? 256.0f / sa : 0.0f, ib = sb > 0.0f ? 256.0f / sb : 0.0f;
    for (uint32_t b = 0; b < 256u; ++b) ha[b] = hb[b] = 0;
    acc Ma, Mb;
    acc_init(&Ma);
    acc_init(&Mb);
    for (uint32_t i = 0; i < q->n; ++i) {
        if (lab[i] == LAB_INVALID) continue;
        float ta, tb;
        const float ra = face_res(q, i, &A, &ta), rb = face_res(q, i, &B, &tb);
        if (fabsf(ra) <= fabsf(rb) && fabsf(ra) < tol) {
            lab[i] = 1u;
            acc_add(&Ma, ta, ra);
            const int k = (int)clampf((ta - A.lo) * ia, 0.0f, 255.0f);
            if (ha[k] < 255u) ++ha[k];
        } else if (fabsf(rb) < fabsf(ra) && fabsf(rb) < tol) {
            lab[i] = 2u;
            acc_add(&Mb, tb, rb);
            const int k = (int)clampf((tb - B.lo) * ib, 0.0f, 255.0f);
            if (hb[k] < 255u) ++hb[k];
        } else {
            lab[i] = LAB_FREE;
        }
    }
    if (acc_fit(q, &Ma, 0, &A) < q->c->min_points || acc_fit(q, &Mb, 0, &B) < q->c->min_points)
        return WT_FEAT_ONE_FACE;
    /* the whole plates' bands took in outliers in line with them: keep each plate's main stretch */
    if (trim_face(q, 1, &A, &A0, 1e-3f, 0, ha) < q->c->min_points ||
        trim_face(q, 2, &B, &B0, 1e-3f, 0, hb) < q->c->min_points)
        return WT_FEAT_ONE_FACE;
    if (!(fabsf(cr2(A.u, B.u)) <= sinf(q->c->min_angle_rad))) return WT_FEAT_ANGLE;
    float na[2] = { -A.u[1], A.u[0] };
    if (na[0] * A.c[0] + na[1] * A.c[1] > 0.0f) { na[0] = -na[0]; na[1] = -na[1]; } /* toward the sensor */
    const float dc[2] = { B.c[0] - A.c[0], B.c[1] - A.c[1] }, h = dot2(na, dc);
    if (!(fabsf(h) >= q->c->min_step_m)) return WT_FEAT_NO_STEP;
    const wt_feat_line *U = h > 0.0f ? &B : &A, *Lo = h > 0.0f ? &A : &B;
    const uint8_t kl = h > 0.0f ? 1u : 2u;
    float nl[2] = { -Lo->u[1], Lo->u[0] };
    if (nl[0] * Lo->c[0] + nl[1] * Lo->c[1] > 0.0f) { nl[0] = -nl[0]; nl[1] = -nl[1]; }
    const float ul[2] = { Lo->c[0] - U->c[0], Lo->c[1] - U->c[1] };
    const float sg = dot2(ul, Lo->u) >= 0.0f ? 1.0f : -1.0f;
    const float e[2] = { sg * Lo->u[0], sg * Lo->u[1] };
    /* the upper plate's edge: its extreme point toward the lower plate, on its line */
    const float eu = dot2(U->u, e) >= 0.0f ? 1.0f : -1.0f;
    const float tE = eu > 0.0f ? U->hi : -U->lo;
    const float E[2] = { U->c[0] + eu * tE * U->u[0], U->c[1] + eu * tE * U->u[1] };
    const float off = nl[0] * (E[0] - Lo->c[0]) + nl[1] * (E[1] - Lo->c[1]);
    const float root[2] = { E[0] - off * nl[0], E[1] - off * nl[1] };
    /* the lower plate's data must begin within max_extrap of the root */
    const float ce = (Lo->c[0] - root[0]) * e[0] + (Lo->c[1] - root[1]) * e[1], ue = dot2(Lo->u, e);
    const float t0 = ce + (ue >= 0.0f ? Lo->lo * ue : Lo->hi * ue);
    if (t0 > q->c->max_extrap_m) return WT_FEAT_FAR;
    /* the edge face, when the sensor sees it: the corner it makes with the lower plate is the root */
    wt_feat_line C, Lw = *Lo;
    float pc[2];
    if (next_face(q, 3, &C, 1) && fabsf(cr2(C.u, Lo->u)) >= 0.70710678f && refine_corner(q, kl, 3, &Lw, &C, pc)) {
        wt_feat_result t;
        /* the edge joins the plates: its corner lies on the lower plate, |h| from the upper one */
        const float du = fabsf(-U->u[1] * (pc[0] - U->c[0]) + U->u[0] * (pc[1] - U->c[1]));
        if (corner_result(q, &Lw, &C, pc, &t) == WT_FEAT_FOUND && fabsf(du - fabsf(h)) < 4.0f * tol) {
            o->root_m[0] = pc[0];
            o->root_m[1] = pc[1];
            o->normal[0] = t.normal[0];
            o->normal[1] = t.normal[1];
            o->gap_m = fabsf(h);
            o->face[0] = Lw;
            o->face[1] = *U;
            return WT_FEAT_FOUND;
        }
    }
    float nb[2] = { nl[0] + e[0], nl[1] + e[1] };
    unit2(nb);
    o->root_m[0] = root[0];
    o->root_m[1] = root[1];
    o->normal[0] = nb[0];
    o->normal[1] = nb[1];
    o->gap_m = fabsf(h);
    o->face[0] = *Lo;
    o->face[1] = *U;
    return WT_FEAT_FOUND;
}

static int do_butt(const ctx *q, wt_feat_result *o)
{
    wt_feat_line A;
    if (!next_face(q, 1, &A, 0)) return WT_FEAT_NO_FACE;
    { /* the face found on the subsample: now every point */
        uint16_t *idx = q->w->idx;
        uint32_t m = 0;
        for (uint32_t i = 0; i < q->n; ++i)
            if (q->w->lab[i] != LAB_INVALID) idx[m++] = (uint16_t)i;
        if (relabel(q, idx, m, 1, &A, 0, NULL, band_of(q, &A)) < q->c->min_points) return WT_FEAT_NO_FACE;
    }
    const uint8_t *lab = q->w->lab;
    uint8_t *hist = q->w->hist;
    const float span = A.hi - A.lo;
    if (!(span > 0.0f)) return WT_FEAT_NO_GAP;
    const float bw = span / 256.0f;
    for (uint32_t b = 0; b < 256u; ++b) hist[b] = 0;
    for (uint32_t i = 0; i < q->n; ++i) {
        if (lab[i] != 1u) continue;
        const float t = (q->x[i] - A.c[0]) * A.u[0] + (q->z[i] - A.c[1]) * A.u[1];
        int b = (int)((t - A.lo) / bw);
        b = b < 0 ? 0 : b > 255 ? 255 : b;
        if (hist[b] < 255u) ++hist[b];
    }
    /* the widest interior run of empty bins */
    int r0 = -1, r1 = -1, cur = -1;
    for (int b = 0; b < 256; ++b) {
        if (hist[b] == 0) {
            if (cur < 0) cur = b;
            if (b - cur > r1 - r0) { r0 = cur; r1 = b; }
        } else {
            cur = -1;
        }
    }
    if (r0 <= 0 || r1 >= 255) return WT_FEAT_NO_GAP;
    const float cut_l = A.lo + (float)r0 * bw, cut_r = A.lo + (float)(r1 + 1) * bw;
    float tl = A.lo, tr = A.hi;
    uint32_t nl = 0, nr = 0;
    for (uint32_t i = 0; i < q->n; ++i) {
        if (lab[i] != 1u) continue;
        const float t = (q->x[i] - A.c[0]) * A.u[0] + (q->z[i] - A.c[1]) * A.u[1];
        if (t < cut_l) { if (t > tl || nl == 0) tl = t; ++nl; }
        else if (t >= cut_r) { if (t < tr || nr == 0) tr = t; ++nr; }
    }
    if (nl < q->c->min_points || nr < q->c->min_points) return WT_FEAT_NO_GAP;
    const float g = tr - tl;
    if (!(g >= q->c->min_gap_m)) return WT_FEAT_NO_GAP;
    const float tm = 0.5f * (tl + tr);
    float nv[2] = { -A.u[1], A.u[0] };
    const float rp[2] = { A.c[0] + tm * A.u[0], A.c[1] + tm * A.u[1] };
    if (nv[0] * rp[0] + nv[1] * rp[1] > 0.0f) { nv[0] = -nv[0]; nv[1] = -nv[1]; }
    o->root_m[0] = rp[0];
    o->root_m[1] = rp[1];
    o->normal[0] = nv[0];
    o->normal[1] = nv[1];
    o->gap_m = g;
    o->face[0] = A;
    o->face[1].n = 0;
    o->face[1].rms_m = 0;
    return WT_FEAT_FOUND;
}

wt_status wt_feat_extract(const wt_feat_cfg *cfg, const float *x_m, const float *z_m, uint32_t n, wt_feat_work *work,
                          wt_feat_result *out)
{
    if (!cfg || !x_m || !z_m || !work || !out || n > WT_FEAT_MAX_POINTS) return WT_E_ARG;
    if (wt_feat_cfg_check(cfg) != WT_OK) return WT_E_ARG;
    ctx q = { x_m, z_m, n, cfg, work, 1, cfg->min_points };
    wt_feat_result o;
    unsigned char *ob = (unsigned char *)&o;
    for (size_t i = 0; i < sizeof o; ++i) ob[i] = 0;
    uint32_t valid = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const int ok = isfinite(x_m[i]) && isfinite(z_m[i]);
        work->lab[i] = ok ? LAB_FREE : LAB_INVALID;
        valid += ok ? 1u : 0u;
    }
    o.points = (uint16_t)valid;
    q.stride = valid > WT_FEAT_DETECT ? (valid + WT_FEAT_DETECT - 1u) / WT_FEAT_DETECT : 1u;
    q.min_sub = cfg->min_points / q.stride > 4u ? cfg->min_points / q.stride : 4u;
    int why;
    if (valid < 2u * cfg->min_points) {
        why = WT_FEAT_TOO_FEW_POINTS;
    } else {
        switch (cfg->joint) {
        case WT_FEAT_CORNER: why = do_corner(&q, &o); break;
        case WT_FEAT_LAP: why = do_lap(&q, &o); break;
        case WT_FEAT_VGROOVE: why = do_vgroove(&q, &o); break;
        case WT_FEAT_BUTT: why = do_butt(&q, &o); break;
        case WT_FEAT_JOINT_COUNT:
        default: return WT_E_ARG;
        }
    }
    if (why == WT_FEAT_FOUND) {
        o.found = 1;
        finish(&o, cfg->tol_m);
    } else { /* no point, no normal: only the reason and the count */
        const uint16_t pts = o.points;
        for (size_t i = 0; i < sizeof o; ++i) ob[i] = 0;
        o.points = pts;
        o.why = (uint8_t)why;
    }
    *out = o;
    return WT_OK;
}
