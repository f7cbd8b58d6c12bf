/* wt_tast_corr.c — ARC-ADAPTER: TAST's temporary correction path (wt_tast_corr.h). */
#include "wt_tast_corr.h"

#include <math.h>

void wt_tast_corr_cfg_default(wt_tast_corr_cfg *c)
{
    c->gain_lat = 0.4f;
    c->gain_h = 0.4f;
    c->beta = 0.1f;
    c->max_slope = 0.05f;
    c->min_quality = 0.2f;
    c->max_corr_m = 0.01f;
    c->max_rate_m_s = 0.005f;
}

wt_status wt_tast_corr_start(wt_tast_corr *k, const wt_tast_corr_cfg *c)
{
    if (!k || !c) return WT_E_ARG;
    if (!isfinite(c->gain_lat) || !isfinite(c->gain_h) || !isfinite(c->min_quality) || !isfinite(c->max_corr_m) ||
        !isfinite(c->max_rate_m_s) || !isfinite(c->beta) || !isfinite(c->max_slope))
        return WT_E_NONFINITE;
    if (c->beta < 0.0f || c->beta > 1.0f || c->max_slope < 0.0f || c->max_slope > 0.2f) return WT_E_ARG;
    if (!(c->gain_lat > 0.0f) || c->gain_lat > 1.0f || !(c->gain_h > 0.0f) || c->gain_h > 1.0f ||
        c->min_quality < 0.0f || c->min_quality >= 1.0f ||
        !(c->max_corr_m > 0.0f) || c->max_corr_m > 0.05f || !(c->max_rate_m_s > 0.0f))
        return WT_E_ARG;
    k->cfg = *c;
    for (int i = 0; i < 2; i++) k->e_m[i] = k->slope[i] = k->target_m[i] = k->applied_m[i] = k->v_m_s[i] = 0.0f;
    k->s_last_m = 0.0f;
    k->s_ref_m = 0.0f;
    k->have = 0;
    k->lost = 0;
    k->n_used = k->n_ignored = 0;
    return WT_OK;
}

static float clampf(float x, float lim) { return x > lim ? lim : (x < -lim ? -lim : x); }

void wt_tast_corr_measure(wt_tast_corr *k, const wt_tast_meas *m)
{
    if (!m->valid || !(m->quality >= k->cfg.min_quality) || !isfinite(m->e_m[0]) || !isfinite(m->e_m[1]) ||
        !isfinite(m->s_m)) {
        k->n_ignored++;
        return;
    }
    const float w[2] = {k->cfg.gain_lat * m->quality, k->cfg.gain_h * m->quality};
    if (!k->have) { /* the first: from zero (the torch started on the seam), no slope yet */
        k->s_last_m = m->s_m;
        k->have = 1;
    }
    const float ds = m->s_m - k->s_last_m;
    for (int i = 0; i < 2; i++) {
        const float pred = k->e_m[i] + k->slope[i] * ds;
        const float r = m->e_m[i] - pred;
        k->e_m[i] = pred + w[i] * r;
        if (ds > 1e-4f) k->slope[i] = clampf(k->slope[i] + k->cfg.beta * m->quality * r / ds, k->cfg.max_slope);
    }
    k->s_last_m = m->s_m;
    k->s_ref_m = isfinite(m->s_ref_m) ? m->s_ref_m : 0.0f;
    k->n_used++;
}

void wt_tast_corr_step(wt_tast_corr *k, float dt_s, float s_m)
{
    float t0 = k->target_m[0], t1 = k->target_m[1];
    if (k->have && isfinite(s_m)) {
        const float ds = s_m - k->s_last_m + k->s_ref_m;
        t0 = k->e_m[0] + k->slope[0] * ds;
        t1 = k->e_m[1] + k->slope[1] * ds;
        const float n = sqrtf(t0 * t0 + t1 * t1);
        if (n > k->cfg.max_corr_m) { /* held at the limit: beyond what may be corrected */
            t0 *= k->cfg.max_corr_m / n;
            t1 *= k->cfg.max_corr_m / n;
            k->lost = 1;
        }
    }
    k->target_m[0] = t0;
    k->target_m[1] = t1;
    float d0 = t0 - k->applied_m[0], d1 = t1 - k->applied_m[1];
    float n = sqrtf(d0 * d0 + d1 * d1), lim = k->cfg.max_rate_m_s * dt_s;
    if (n > lim) {
        d0 *= lim / n;
        d1 *= lim / n;
    }
    k->applied_m[0] += d0;
    k->applied_m[1] += d1;
    k->v_m_s[0] = dt_s > 0.0f ? d0 / dt_s : 0.0f;
    k->v_m_s[1] = dt_s > 0.0f ? d1 / dt_s : 0.0f;
}
