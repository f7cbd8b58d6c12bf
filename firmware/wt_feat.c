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
    return WT_OK;
}

/* ------------------------------------------------------------ lines */

/* Moments of a point set about a reference point, and its extent along a
 * direction: one pass gives the TLS line and (to first order in the change
 * of direction) the extent along the new line. */
typedef struct {
    float rx, rz, ux, uz;          /* reference point, extent direction */
    float sx, sz, sxx, sxz, szz;
    float lo, hi;                  /* extent along (ux, uz) from (rx, rz) */
    uint32_t m;
} mom;

static void mom_init(mom *M, const float r[2], const float u[2])
{
    M->rx = r[0]; M->rz = r[1]; M->ux = u[0]; M->uz = u[1];
    M->sx = M->sz = M->sxx = M->sxz = M->szz = 0;
    M->lo = INFINITY;
    M->hi = -INFINITY;
    M->m = 0;
}

static void mom_add(mom *M, float x, float z)
{
    const float dx = x - M->rx, dz = z - M->rz, t = dx * M->ux + dz * M->uz;
    M->sx += dx; M->sz += dz;
    M->sxx += dx * dx; M->sxz += dx * dz; M->szz += dz * dz;
    if (t < M->lo) M->lo = t;
    if (t > M->hi) M->hi = t;
    ++M->m;
}

/* The total-least-squares line of the moments; its extent from the pass's. */
static uint32_t mom_fit(const mom *M, wt_feat_line *L)
{
    L->n = (uint16_t)M->m;
    if (M->m < 2) return M->m;
    const float im = 1.0f / (float)M->m, mx = M->sx * im, mz = M->sz * im;
    const float cxx = M->sxx * im - mx * mx, cxz = M->sxz * im - mx * mz, czz = M->szz * im - mz * mz;
    const float th = 0.5f * atan2f(2.0f * cxz, cxx - czz);
    float ux = cosf(th), uz = sinf(th);
    if (ux * M->ux + uz * M->uz < 0.0f) { ux = -ux; uz = -uz; } /* keep the orientation of the pass */
    const float dd = cxx - czz, lmin = 0.5f * (cxx + czz - sqrtf(dd * dd + 4.0f * cxz * cxz));
    L->c[0] = M->rx + mx;
    L->c[1] = M->rz + mz;
    L->u[0] = ux;
    L->u[1] = uz;
    L->rms_m = lmin > 0.0f ? sqrtf(lmin) : 0.0f;
    const float sh = mx * M->ux + mz * M->uz; /* the extent, moved to the new centroid */
    L->lo = M->lo - sh;
    L->hi = M->hi - sh;
    return M->m;
}

/* signed distance of point i from the line (c, u) */
static float line_off(const ctx *q, uint32_t i, const wt_feat_line *L)
{
    return -L->u[1] * (q->x[i] - L->c[0]) + L->u[0] * (q->z[i] - L->c[1]);
}

/* One pass over idx[0..m): the points within tol of L become face k (the
 * others free), their line is fitted. With hist, also their histogram along
 * L over [L->lo, L->hi] (256 bins, for trim). */
static uint32_t relabel(const ctx *q, const uint16_t *idx, uint32_t m, uint8_t k, wt_feat_line *L, uint8_t *hist)
{
    uint8_t *lab = q->w->lab;
    const float tol = q->c->tol_m, span = L->hi - L->lo;
    const float ib = span > 0.0f ? 256.0f / span : 0.0f;
    if (hist)
        for (uint32_t b = 0; b < 256u; ++b) hist[b] = 0;
    mom M;
    mom_init(&M, L->c, L->u);
    for (uint32_t t = 0; t < m; ++t) {
        const uint16_t i = idx[t];
        if (fabsf(line_off(q, i, L)) < tol) {
            lab[i] = k;
            mom_add(&M, q->x[i], q->z[i]);
            if (hist) {
                const float tt = (q->x[i] - L->c[0]) * L->u[0] + (q->z[i] - L->c[1]) * L->u[1];
                const int b = (int)clampf((tt - L->lo) * ib, 0.0f, 255.0f);
                if (hist[b] < 255u) ++hist[b];
            }
        } else {
            lab[i] = LAB_FREE;
        }
    }
    return mom_fit(&M, L);
}

/* Keep the face's main run of points: of the stretches along the line
 * separated by more than `gap` without points (the histogram of relabel,
 * over the extent lo0..hi0 it was taken with), the one holding the most;
 * the points elsewhere (another plate in line with this one, outliers that
 * happen to lie in the band) are freed and the face refitted. */
static uint32_t trim_face(const ctx *q, uint8_t k, wt_feat_line *L, const float c0[2], const float u0[2], float lo0,
                          float hi0, float gap)
{
    const uint8_t *hist = q->w->hist;
    const float span = hi0 - lo0;
    if (!(span > gap)) return L->n;
    const float bw = span / 256.0f;
    const int g = (int)(gap / bw) + 1;
    int best_lo = 0, best_hi = 255, lo = -1, last = -1;
    uint32_t best = 0, cnt = 0;
    for (int b = 0; b <= 256; ++b) {
        const int occ = b < 256 && hist[b] > 0;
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
    /* one stretch (from the first to the last occupied bin): nothing to trim */
    int first = -1, lastocc = -1;
    for (int b = 0; b < 256; ++b)
        if (hist[b]) { if (first < 0) first = b; lastocc = b; }
    if (best_lo == first && best_hi == lastocc) return L->n;
    const float tlo = lo0 + (float)best_lo * bw, thi = lo0 + (float)(best_hi + 1) * bw;
    uint8_t *lab = q->w->lab;
    mom M;
    mom_init(&M, L->c, L->u);
    for (uint32_t i = 0; i < q->n; ++i) {
        if (lab[i] != k) continue;
        const float tt = (q->x[i] - c0[0]) * u0[0] + (q->z[i] - c0[1]) * u0[1];
        if (tt < tlo || tt > thi) lab[i] = LAB_FREE;
        else mom_add(&M, q->x[i], q->z[i]);
    }
    return mom_fit(&M, L);
}

/* trim_face for face k as it stands (its histogram first: one more pass) */
static uint32_t trim_label(const ctx *q, uint8_t k, wt_feat_line *L, float gap)
{
    uint8_t *hist = q->w->hist;
    const float span = L->hi - L->lo, ib = span > 0.0f ? 256.0f / span : 0.0f;
    for (uint32_t b = 0; b < 256u; ++b) hist[b] = 0;
    for (uint32_t i = 0; i < q->n; ++i) {
        if (q->w->lab[i] != k) continue;
        const float t = (q->x[i] - L->c[0]) * L->u[0] + (q->z[i] - L->c[1]) * L->u[1];
        const int b = (int)clampf((t - L->lo) * ib, 0.0f, 255.0f);
        if (hist[b] < 255u) ++hist[b];
    }
    const float c0[2] = { L->c[0], L->c[1] }, u0[2] = { L->u[0], L->u[1] };
    return trim_face(q, k, L, c0, u0, L->lo, L->hi, gap);
}

/* The next face: RANSAC over the free points, refined by TLS (two passes),
 * its main stretch kept (not for butts: their face spans the gap); its
 * points labelled k. Returns its points (0: no face of min_points). */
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
    /* the hypothesis as a line, then two TLS passes (the second with the histogram for the trim) */
    L->c[0] = ba[0];
    L->c[1] = ba[1];
    L->u[0] = bn[1];
    L->u[1] = -bn[0];
    L->lo = -1.0f;
    L->hi = 1.0f;
    if (relabel(q, idx, m, k, L, NULL) < 2) return 0;
    const int trim = q->c->joint != WT_FEAT_BUTT;
    const float c0[2] = { L->c[0], L->c[1] }, u0[2] = { L->u[0], L->u[1] }, lo0 = L->lo, hi0 = L->hi;
    uint32_t n = relabel(q, idx, m, k, L, trim ? q->w->hist : NULL);
    if (trim && n >= 2) n = trim_face(q, k, L, c0, u0, lo0, hi0, 1e-3f);
    return n >= min_sub ? n : 0;
}

/* Intersection of two lines; 0 if they are within min_angle of parallel. */
static int intersect(const wt_feat_line *A, const wt_feat_line *B, float min_sin, float p[2])
{
    const float s = cr2(A->u, B->u);
    if (!(fabsf(s) >= min_sin)) return 0;
    const float d[2] = { B->c[0] - A->c[0], B->c[1] - A->c[1] };
    const float a = cr2(d, B->u) / s;
    p[0] = A->c[0] + a * A->u[0];
    p[1] = A->c[1] + a * A->u[1];
    return 1;
}

/* A face seen from the corner p: the unit direction into its data and the
 * data's extent along it (from the line's extent: no pass). */
typedef struct {
    float d[2];
    float t0, t1;
} ray;

static void face_ray(const wt_feat_line *L, const float p[2], ray *r)
{
    const float to_c = (L->c[0] - p[0]) * L->u[0] + (L->c[1] - p[1]) * L->u[1];
    const float sg = to_c >= 0.0f ? 1.0f : -1.0f;
    r->d[0] = sg * L->u[0];
    r->d[1] = sg * L->u[1];
    r->t0 = sg > 0.0f ? to_c + L->lo : -(to_c + L->hi);
    r->t1 = sg > 0.0f ? to_c + L->hi : -(to_c + L->lo);
}

/* Two faces a, b (labels ka, kb) refined as two segments from their
 * corner: each point labelled free, ka or kb goes to the nearer segment
 * within tol, both refitted; ROUNDS rounds, one pass each. 0 if the corner
 * is lost (parallel faces, a face below min_points). */
static int refine_corner(const ctx *q, uint8_t ka, uint8_t kb, wt_feat_line *A, wt_feat_line *B, float p[2])
{
    const float min_sin = sinf(q->c->min_angle_rad), tol = q->c->tol_m;
    uint8_t *lab = q->w->lab;
    for (int r = 0; r < ROUNDS; ++r) {
        if (!intersect(A, B, min_sin, p)) return 0;
        ray ra, rb;
        face_ray(A, p, &ra);
        face_ray(B, p, &rb);
        const float ea = ra.t1 + 3.0f * tol, eb = rb.t1 + 3.0f * tol; /* the data found on the subsample, and a little */
        mom Ma, Mb;
        mom_init(&Ma, A->c, A->u);
        mom_init(&Mb, B->c, B->u);
        for (uint32_t i = 0; i < q->n; ++i) {
            const uint8_t l = lab[i];
            if (l != LAB_FREE && l != ka && l != kb) continue;
            const float rx = q->x[i] - p[0], rz = q->z[i] - p[1];
            /* within a face's band and along its segment (from tol before the corner to past its data) */
            const float oa = fabsf(-A->u[1] * (q->x[i] - A->c[0]) + A->u[0] * (q->z[i] - A->c[1]));
            const float ob = fabsf(-B->u[1] * (q->x[i] - B->c[0]) + B->u[0] * (q->z[i] - B->c[1]));
            const float ta = rx * ra.d[0] + rz * ra.d[1], tb = rx * rb.d[0] + rz * rb.d[1];
            const int ina = oa < tol && ta > -tol && ta < ea, inb = ob < tol && tb > -tol && tb < eb;
            if (ina && (!inb || oa <= ob)) { lab[i] = ka; mom_add(&Ma, q->x[i], q->z[i]); }
            else if (inb) { lab[i] = kb; mom_add(&Mb, q->x[i], q->z[i]); }
            else lab[i] = LAB_FREE;
        }
        if (mom_fit(&Ma, A) < q->c->min_points || mom_fit(&Mb, B) < q->c->min_points) return 0;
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
    if (!next_face(q, 2, &B, 0)) return WT_FEAT_ONE_FACE;
    float p[2];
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
    uint8_t *lab = q->w->lab;
    for (uint32_t i = 0; i < q->n; ++i) { /* the plates become faces 1 and 2, the rest is free */
        const uint8_t l = lab[i];
        if (l == LAB_INVALID) continue;
        lab[i] = l == pi + 1u ? 1u : l == pj + 1u ? 2u : LAB_FREE;
    }
    wt_feat_line A = F[pi], B = F[pj];
    for (int r = 0; r < ROUNDS; ++r) { /* each point to the nearer line, one pass */
        mom Ma, Mb;
        mom_init(&Ma, A.c, A.u);
        mom_init(&Mb, B.c, B.u);
        for (uint32_t i = 0; i < q->n; ++i) {
            if (lab[i] == LAB_INVALID) continue;
            const float ra = fabsf(line_off(q, i, &A)), rb = fabsf(line_off(q, i, &B));
            if (ra <= rb && ra < tol) { lab[i] = 1u; mom_add(&Ma, q->x[i], q->z[i]); }
            else if (rb < ra && rb < tol) { lab[i] = 2u; mom_add(&Mb, q->x[i], q->z[i]); }
            else lab[i] = LAB_FREE;
        }
        if (mom_fit(&Ma, &A) < q->c->min_points || mom_fit(&Mb, &B) < q->c->min_points) return WT_FEAT_ONE_FACE;
    }
    /* the whole lines' bands took in outliers in line with the plates: keep each plate's main stretch */
    if (trim_label(q, 1, &A, 1e-3f) < q->c->min_points || trim_label(q, 2, &B, 1e-3f) < q->c->min_points)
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
        if (relabel(q, idx, m, 1, &A, NULL) < q->c->min_points) return WT_FEAT_NO_FACE;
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
