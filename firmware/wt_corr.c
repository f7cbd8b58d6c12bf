/* wt_corr.c — seam tracking's correction path (wt_corr.h). */
#include "wt_corr.h"

#include <math.h>
#include <string.h>

#include "wt_linalg.h"

#define NO_KEY INT32_MIN

static int fin(float x) { return isfinite(x); }

void wt_corr_cfg_default(wt_corr_cfg *c, float lookahead_m, float latency_s, float rate_hz)
{
    memset(c, 0, sizeof *c);
    c->enabled = 1;
    c->seek = 1;
    wt_tf_identity_f32(c->mount);
    c->lookahead_m = lookahead_m;
    c->latency_s = latency_s;
    c->rate_hz = rate_hz;
    c->bin_m = 1e-3f;
    c->window_m = 6e-3f;
    c->max_corr_m = 1e-2f;
    c->max_dev_m = 1.5e-2f;
    c->max_rate_m_s = 0.02f;
    c->lost_after_m = 0.01f;
    c->watchdog_s = latency_s + (rate_hz > 0.0f ? 3.0f / rate_hz : 0.0f) + 0.01f;
    c->min_quality = 0.2f;
    c->seek_speed_m_s = 0.02f;
}

static int in(float x, float lo, float hi) { return fin(x) && x >= lo && x <= hi; }

wt_status wt_corr_cfg_check(const wt_corr_cfg *c)
{
    if (!c) return WT_E_ARG;
    if (!c->enabled) return WT_OK;
    for (int k = 0; k < 16; ++k)
        if (!fin(c->mount[k])) return WT_E_ARG;
    /* rigid: orthonormal rotation, last row 0 0 0 1 */
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            float d = 0.0f;
            for (int k = 0; k < 3; ++k) d += c->mount[4 * k + a] * c->mount[4 * k + b];
            if (fabsf(d - (a == b ? 1.0f : 0.0f)) > 1e-4f) return WT_E_ARG;
        }
    if (fabsf(c->mount[12]) > 0.0f || fabsf(c->mount[13]) > 0.0f || fabsf(c->mount[14]) > 0.0f ||
        fabsf(c->mount[15] - 1.0f) > 0.0f)
        return WT_E_ARG;
    if (!in(c->lookahead_m, 1e-4f, 0.2f) || !in(c->latency_s, 0.0f, 0.2f) || !in(c->rate_hz, 1.0f, 2000.0f) ||
        !in(c->bin_m, 1e-4f, 1e-2f) || !in(c->window_m, c->bin_m, 0.05f) || !in(c->max_corr_m, 1e-6f, 0.05f) ||
        !in(c->max_dev_m, c->max_corr_m, 0.1f) || !in(c->max_rate_m_s, 1e-6f, 1.0f) ||
        !in(c->lost_after_m, 1e-4f, 1.0f) || !in(c->watchdog_s, 1e-3f, 10.0f) || !in(c->min_quality, 0.0f, 0.999f) ||
        !in(c->seek_speed_m_s, 1e-4f, 1.0f))
        return WT_E_ARG;
    /* the ring of bins must hold the look-ahead, the window and the stop's
     * distance behind the torch; the fit reads at most 64 bins */
    if (!((float)WT_CORR_BINS * c->bin_m >= 1.25f * (c->lookahead_m + c->window_m) + 0.01f)) return WT_E_ARG;
    if (!(c->window_m <= 64.0f * c->bin_m)) return WT_E_ARG;
    return WT_OK;
}

wt_status wt_corr_start(wt_corr *t, const wt_corr_cfg *cfg, const wt_seam_f32 *seam)
{
    if (!t || !cfg || !seam || wt_corr_cfg_check(cfg) != WT_OK) return WT_E_ARG;
    memset(t, 0, sizeof *t);
    t->cfg = *cfg;
    t->seam = seam;
    t->length_m = wt_seam_length_f32(seam);
    t->closed = (uint8_t)wt_seam_is_closed_f32(seam);
    if (!(t->length_m > 0.0f)) return WT_E_ARG;
    for (int i = 0; i < WT_CORR_BINS; ++i) t->bin[i].key = NO_KEY;
    t->s_valid_max = -1e30f;
    return WT_OK;
}

void wt_corr_record(wt_corr *t, float t_s, float s_m, const float T[16])
{
    wt_corr_pose *h = &t->hist[t->hist_head];
    h->t_s = t_s;
    h->s_m = s_m;
    for (int r = 0; r < 3; ++r) {
        h->p[r] = T[4 * r + 3];
        for (int k = 0; k < 3; ++k) h->R[3 * r + k] = T[4 * r + k];
    }
    t->hist_head = (t->hist_head + 1u) % WT_CORR_HIST;
    if (t->hist_n < WT_CORR_HIST) ++t->hist_n;
}

/* The pose at time ts: 0, or -1 outside the history. */
static int pose_at(const wt_corr *t, float ts, wt_corr_pose *out)
{
    if (t->hist_n == 0) return -1;
    /* newest first */
    const wt_corr_pose *newer = NULL;
    for (uint32_t k = 0; k < t->hist_n; ++k) {
        const uint32_t i = (t->hist_head + WT_CORR_HIST - 1u - k) % WT_CORR_HIST;
        const wt_corr_pose *h = &t->hist[i];
        if (h->t_s <= ts) {
            if (!newer) {
                /* newer than the newest entry: at most a little (a clock's rounding) */
                if (ts - h->t_s > 2e-3f) return -1;
                *out = *h;
                return 0;
            }
            const float span = newer->t_s - h->t_s;
            const float a = span > 0.0f ? (ts - h->t_s) / span : 0.0f;
            *out = a < 0.5f ? *h : *newer;
            for (int r = 0; r < 3; ++r) out->p[r] = h->p[r] + a * (newer->p[r] - h->p[r]);
            out->s_m = h->s_m + a * (newer->s_m - h->s_m);
            out->t_s = ts;
            return 0;
        }
        newer = h;
    }
    return -1; /* older than the oldest */
}

wt_status wt_corr_seam_at(const wt_corr *t, float s_m, wt_seam_point_f32 *pt)
{
    const float L = t->length_m;
    if (t->closed) {
        float s = fmodf(s_m, L);
        if (s < 0.0f) s += L;
        return wt_seam_eval_f32(t->seam, s, pt);
    }
    const float sc = s_m < 0.0f ? 0.0f : s_m > L ? L : s_m;
    const wt_status st = wt_seam_eval_f32(t->seam, sc, pt);
    if (st != WT_OK) return st;
    const float ds = s_m - sc;
    if (fabsf(ds) > 0.0f) {
        for (int k = 0; k < 3; ++k) pt->p_m[k] += ds * pt->t[k];
        pt->s_m = s_m;
    }
    return WT_OK;
}

static int32_t key_of(const wt_corr *t, float s) { return (int32_t)floorf(s / t->cfg.bin_m + 0.5f); }

static wt_corr_bin *bin_of(wt_corr *t, int32_t key)
{
    const int32_t m = key % (int32_t)WT_CORR_BINS;
    return &t->bin[m < 0 ? m + (int32_t)WT_CORR_BINS : m];
}

static const wt_corr_bin *bin_get(const wt_corr *t, int32_t key)
{
    const int32_t m = key % (int32_t)WT_CORR_BINS;
    const wt_corr_bin *b = &t->bin[m < 0 ? m + (int32_t)WT_CORR_BINS : m];
    return b->key == key && b->w > 0.0f ? b : NULL;
}

wt_corr_verdict wt_corr_feature(wt_corr *t, const wt_corr_feat *f, float *s_f)
{
    if (!f->found || !fin(f->quality) || f->quality < t->cfg.min_quality || !fin(f->root_m[0]) ||
        !fin(f->root_m[1]) || !fin(f->t_acq_s)) {
        ++t->n_rejected;
        return WT_CORR_NOT_FOUND;
    }
    wt_corr_pose ps;
    if (pose_at(t, f->t_acq_s, &ps) < 0) {
        ++t->n_dropped;
        return WT_CORR_LATE;
    }
    /* the root in the world: T_tcp · mount · (x, 0, z) */
    const float *M = t->cfg.mount;
    float ps_tcp[3];
    for (int r = 0; r < 3; ++r) ps_tcp[r] = M[4 * r + 0] * f->root_m[0] + M[4 * r + 2] * f->root_m[1] + M[4 * r + 3];
    float pw[3];
    for (int r = 0; r < 3; ++r)
        pw[r] = ps.R[3 * r + 0] * ps_tcp[0] + ps.R[3 * r + 1] * ps_tcp[1] + ps.R[3 * r + 2] * ps_tcp[2] + ps.p[r];
    /* the foot point on the nominal seam, from where the sensor looks */
    float s = ps.s_m + t->cfg.lookahead_m;
    wt_seam_point_f32 pt;
    int ok = 0;
    for (int it = 0; it < 4; ++it) {
        if (wt_corr_seam_at(t, s, &pt) != WT_OK) break;
        float g = 0.0f;
        for (int k = 0; k < 3; ++k) g += (pw[k] - pt.p_m[k]) * pt.t[k];
        s += g;
        if (fabsf(g) < 1e-6f) {
            ok = wt_corr_seam_at(t, s, &pt) == WT_OK;
            break;
        }
    }
    float d[3], dn = 0.0f;
    if (ok)
        for (int k = 0; k < 3; ++k) {
            d[k] = pw[k] - pt.p_m[k];
            dn += d[k] * d[k];
        }
    if (!ok || !(sqrtf(dn) <= t->cfg.max_dev_m)) {
        ++t->n_rejected;
        return WT_CORR_NO_MATCH;
    }
    float ey = 0.0f, ez = 0.0f;
    for (int k = 0; k < 3; ++k) {
        ey += d[k] * pt.us[k];
        ez += d[k] * pt.ns[k];
    }
    const int32_t key = key_of(t, s);
    wt_corr_bin *b = bin_of(t, key);
    if (b->key != key) { /* a stale bin of the ring (a full span behind): reused */
        b->key = key;
        b->w = b->ey = b->ez = 0.0f;
    }
    const float q = f->quality > 1e-3f ? f->quality : 1e-3f;
    b->w += q;
    b->ey += q * ey;
    b->ez += q * ez;
    if (!t->have_valid || s > t->s_valid_max) t->s_valid_max = s;
    t->have_valid = 1;
    ++t->n_features;
    if (s_f) *s_f = s;
    return WT_CORR_USED;
}

/* Weighted linear fit of the bins within ±h of s0: 1 (e, slope), 0 no bin. */
static int fit_at(const wt_corr *t, float s0, float h, float e[2], float slope[2])
{
    const int32_t k0 = key_of(t, s0 - h), k1 = key_of(t, s0 + h);
    float W = 0, Sx = 0, Sxx = 0, Sy[2] = { 0, 0 }, Sxy[2] = { 0, 0 };
    int nb = 0;
    for (int32_t k = k0; k <= k1 && k - k0 < WT_CORR_BINS; ++k) {
        const wt_corr_bin *b = bin_get(t, k);
        if (!b) continue;
        const float x = (float)k * t->cfg.bin_m - s0;
        const float ey = b->ey / b->w, ez = b->ez / b->w;
        W += b->w;
        Sx += b->w * x;
        Sxx += b->w * x * x;
        Sy[0] += b->w * ey;
        Sy[1] += b->w * ez;
        Sxy[0] += b->w * x * ey;
        Sxy[1] += b->w * x * ez;
        ++nb;
    }
    if (nb == 0) return 0;
    const float det = W * Sxx - Sx * Sx;
    /* a slope needs bins on a span of at least a third of the window */
    if (nb >= 3 && det > 1e-6f * W * W * h * h) {
        for (int i = 0; i < 2; ++i) {
            slope[i] = (W * Sxy[i] - Sx * Sy[i]) / det;
            e[i] = (Sy[i] - slope[i] * Sx) / W;
        }
    } else {
        for (int i = 0; i < 2; ++i) {
            e[i] = Sy[i] / W;
            slope[i] = 0.0f;
        }
    }
    return 1;
}

void wt_corr_offset(wt_corr *t, const wt_seam_point_f32 *pt, float sd, float dt, wt_corr_out *out)
{
    memset(out, 0, sizeof *out);
    const float s = pt->s_m, h = 0.5f * t->cfg.window_m;
    float e[2] = { t->e_app[0], t->e_app[1] }, sl[2] = { 0, 0 };
    int have = fit_at(t, s, h, e, sl);
    if (!have) {
        /* no data here: the nearest ahead (a start without a seam search) */
        const int32_t k0 = key_of(t, s), k1 = key_of(t, s + 2.0f * t->cfg.lookahead_m + h);
        for (int32_t k = k0; k <= k1 && k - k0 < WT_CORR_BINS && !have; ++k)
            if (bin_get(t, k)) have = fit_at(t, (float)k * t->cfg.bin_m, h, e, sl);
        sl[0] = sl[1] = 0.0f;
    }
    out->have_data = (uint8_t)have;
    if (!have) { /* nothing seen yet: hold */
        e[0] = t->e_app[0];
        e[1] = t->e_app[1];
    }
    out->target_m[0] = e[0];
    out->target_m[1] = e[1];
    out->slope[0] = sl[0];
    out->slope[1] = sl[1];
    out->target_norm_m = sqrtf(e[0] * e[0] + e[1] * e[1]);
    /* magnitude limit (the controller stops the weld beyond it), then the rate limit */
    if (out->target_norm_m > t->cfg.max_corr_m) {
        const float a = t->cfg.max_corr_m / out->target_norm_m;
        e[0] *= a;
        e[1] *= a;
        sl[0] = sl[1] = 0.0f;
    }
    const float dy = e[0] - t->e_app[0], dz = e[1] - t->e_app[1];
    const float step = sqrtf(dy * dy + dz * dz), lim = t->cfg.max_rate_m_s * dt;
    float vy = sl[0] * sd, vz = sl[1] * sd;
    if (step > lim && step > 0.0f) {
        const float a = lim / step;
        t->e_app[0] += a * dy;
        t->e_app[1] += a * dz;
        vy = dt > 0.0f ? a * dy / dt : 0.0f;
        vz = dt > 0.0f ? a * dz / dt : 0.0f;
    } else {
        t->e_app[0] = e[0];
        t->e_app[1] = e[1];
    }
    for (int k = 0; k < 3; ++k) {
        out->off_m[k] = t->e_app[0] * pt->us[k] + t->e_app[1] * pt->ns[k];
        out->v_m_s[k] = vy * pt->us[k] + vz * pt->ns[k];
    }
    const float n = sqrtf(t->e_app[0] * t->e_app[0] + t->e_app[1] * t->e_app[1]);
    if (n > t->corr_max_m) t->corr_max_m = n;
}

float wt_corr_blind_m(const wt_corr *t, float s_m)
{
    float look = s_m + t->cfg.lookahead_m;
    if (!t->closed && look > t->length_m) look = t->length_m;
    const float from = t->have_valid ? t->s_valid_max : 0.0f;
    const float b = look - from;
    return b > t->cfg.lost_after_m ? b : 0.0f;
}
