#include "wt_obs.h"
#include "wt_linalg.h" /* wt_all_finite_f32 */

#include <math.h>
#include <stddef.h>

#define TWO_PI 6.28318530717958647692f

int32_t wt_q_to_enc(const wt_robot *r, int j, double q)
{
    const wt_motor *m = &r->j[j].motor;
    const double c = floor((double)m->gear * q * (double)m->encoder_cpr / 6.283185307179586476925);
    if (!(c > -2147483648.0)) return INT32_MIN;
    if (!(c < 2147483647.0)) return INT32_MAX;
    return (int32_t)c;
}

void wt_obs_predict_f32(int n, float q[], float qd[], const float qdd[], float T_s)
{
    for (int i = 0; i < n; ++i) {
        const float a = qdd ? qdd[i] : 0.0f;
        q[i] = q[i] + T_s * qd[i] + 0.5f * T_s * T_s * a;
        qd[i] = qd[i] + T_s * a;
    }
}

void wt_obs_coast_f32(wt_obs_state *s, int n, const float qdd_ff[], int held, float T_s)
{
    if (!s->init) return;
    wt_obs_predict_f32(n, s->q, s->qd, held ? NULL : qdd_ff, T_s);
    if (held)
        for (int i = 0; i < n; ++i) s->qd[i] = 0.0f;
}

void wt_obs_reset(wt_obs_state *s)
{
    s->init = 0;
    s->T_cached = 0.0f;
}

wt_status wt_obs_step_f32(const wt_obs_cfg *cfg, wt_obs_state *s, int n, const float q_meas[],
                          const float qdd_ff[], float T_s)
{
    if (!cfg || !s || !q_meas || n < 1 || n > WT_MAX_JOINTS || !(T_s > 0.0f) || !isfinite(T_s))
        return WT_E_ARG;
    if (!(cfg->bandwidth_hz > 0.0f) || !(cfg->bandwidth_hz * T_s < 0.5f)) return WT_E_ARG;
    /* (one compare per vector, wt_linalg.h: ~2 instructions a value on the M4F) */
    if (!wt_all_finite_f32(q_meas, n) || (qdd_ff && !wt_all_finite_f32(qdd_ff, n))) return WT_E_NONFINITE;
    if (!s->init) {
        for (int i = 0; i < n; ++i) {
            s->q[i] = q_meas[i];
            s->qd[i] = 0.0f;
        }
        s->init = 1;
        return WT_OK;
    }
    if (fabsf(T_s - s->T_cached) > 0.0f) {
        const float p = expf(-TWO_PI * cfg->bandwidth_hz * T_s);
        s->alpha = 1.0f - p * p;
        s->beta = (1.0f - p) * (1.0f - p);
        s->T_cached = T_s;
    }
    wt_obs_predict_f32(n, s->q, s->qd, qdd_ff, T_s);
    const float alpha = s->alpha, beta_T = s->beta / T_s; /* (loaded once: q_meas may alias s) */
    for (int i = 0; i < n; ++i) {
        const float res = q_meas[i] - s->q[i];
        s->q[i] += alpha * res;
        s->qd[i] += beta_T * res;
    }
    return WT_OK;
}
