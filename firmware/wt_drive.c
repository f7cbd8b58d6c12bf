#include "wt_drive.h"

#include <math.h>

static int cfg_ok(const wt_drive_cfg *c)
{
    return c->R_ohm > 0.0f && c->kM_Nm_per_A > 0.0f && c->kw_V_s_per_rad > 0.0f &&
           fabsf(c->gear) > 0.0f && c->kv >= 0.0f && c->coulomb >= 0.0f && c->qd_band >= 0.0f &&
           c->supply_V > 0.0f && isfinite(c->gear) && isfinite(c->R_ohm);
}

wt_status wt_drive_cfg_from_motor(const wt_motor *m, float qd_band, wt_drive_cfg *c)
{
    if (!m || !c || !(qd_band >= 0.0f) || !isfinite(qd_band)) return WT_E_ARG;
    c->R_ohm = m->R_ohm;
    c->kM_Nm_per_A = m->kM_Nm_per_A;
    c->kw_V_s_per_rad = m->kw_V_s_per_rad;
    c->gear = m->gear;
    c->kv = m->kv;
    c->coulomb = m->coulomb;
    c->qd_band = qd_band;
    c->supply_V = m->supply_V;
    return cfg_ok(c) ? WT_OK : WT_E_ARG;
}

wt_status wt_drive_voltage_f32(const wt_drive_cfg cfg[], int n, const float tau[], const float qd[],
                               float u_V[], uint8_t saturated[])
{
    if (!cfg || !tau || !qd || !u_V || n < 1 || n > WT_MAX_JOINTS) return WT_E_ARG;
    for (int i = 0; i < n; ++i)
        if (!cfg_ok(&cfg[i])) return WT_E_ARG;
    for (int i = 0; i < n; ++i)
        if (!isfinite(tau[i]) || !isfinite(qd[i])) {
            for (int k = 0; k < n; ++k) {
                u_V[k] = 0.0f;
                if (saturated) saturated[k] = 1u;
            }
            return WT_E_NONFINITE;
        }
    for (int i = 0; i < n; ++i) {
        const wt_drive_cfg *c = &cfg[i];
        float s;
        if (c->qd_band > 0.0f) {
            s = qd[i] / c->qd_band;
            s = s > 1.0f ? 1.0f : (s < -1.0f ? -1.0f : s);
        } else {
            s = qd[i] > 0.0f ? 1.0f : (qd[i] < 0.0f ? -1.0f : 0.0f);
        }
        const float tf = c->kv * qd[i] + c->coulomb * s;
        float u = c->R_ohm / (c->gear * c->kM_Nm_per_A) * (tau[i] + tf) +
                  c->gear * c->kw_V_s_per_rad * qd[i];
        uint8_t sat = 0u;
        if (u > c->supply_V) { u = c->supply_V; sat = 1u; }
        else if (u < -c->supply_V) { u = -c->supply_V; sat = 1u; }
        else if (!isfinite(u)) { u = 0.0f; sat = 1u; } /* overflow of a huge τ·R/(k·kM) */
        u_V[i] = u;
        if (saturated) saturated[i] = sat;
    }
    return WT_OK;
}
