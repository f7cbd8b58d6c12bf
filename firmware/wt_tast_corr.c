/* wt_tast_corr.c — ARC-ADAPTER: TAST's temporary correction path (wt_tast_corr.h). */
#include "wt_tast_corr.h"

#include <math.h>

void wt_tast_corr_cfg_default(wt_tast_corr_cfg *c)
{
    c->gain = 0.6f;
    c->min_quality = 0.2f;
    c->max_corr_m = 0.01f;
    c->max_rate_m_s = 0.005f;
}

wt_status wt_tast_corr_start(wt_tast_corr *k, const wt_tast_corr_cfg *c)
{
    if (!k || !c) return WT_E_ARG;
    if (!isfinite(c->gain) || !isfinite(c->min_quality) || !isfinite(c->max_corr_m) || !isfinite(c->max_rate_m_s))
        return WT_E_NONFINITE;
    if (!(c->gain > 0.0f) || c->gain > 1.0f || c->min_quality < 0.0f || c->min_quality >= 1.0f ||
        !(c->max_corr_m > 0.0f) || c->max_corr_m > 0.05f || !(c->max_rate_m_s > 0.0f))
        return WT_E_ARG;
    k->cfg = *c;
    for (int i = 0; i < 2; i++) k->target_m[i] = k->applied_m[i] = k->v_m_s[i] = 0.0f;
    k->lost = 0;
    k->n_used = k->n_ignored = 0;
    return WT_OK;
}

void wt_tast_corr_measure(wt_tast_corr *k, const wt_tast_meas *m)
{
    if (!m->valid || !(m->quality >= k->cfg.min_quality) || !isfinite(m->e_m[0]) || !isfinite(m->e_m[1])) {
        k->n_ignored++;
        return;
    }
    float w = k->cfg.gain * m->quality;
    float t0 = k->target_m[0] + w * (m->e_m[0] - k->target_m[0]);
    float t1 = k->target_m[1] + w * (m->e_m[1] - k->target_m[1]);
    float n = sqrtf(t0 * t0 + t1 * t1);
    if (n > k->cfg.max_corr_m) { /* held at the limit: the seam is beyond what may be corrected */
        t0 *= k->cfg.max_corr_m / n;
        t1 *= k->cfg.max_corr_m / n;
        k->lost = 1;
    }
    k->target_m[0] = t0;
    k->target_m[1] = t1;
    k->n_used++;
}

void wt_tast_corr_step(wt_tast_corr *k, float dt_s)
{
    float d0 = k->target_m[0] - k->applied_m[0], d1 = k->target_m[1] - k->applied_m[1];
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
