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

wt_status wt_drive_prep_init(const wt_drive_cfg *c, wt_drive_prep *p)
{
    if (!c || !p || !cfg_ok(c)) return WT_E_ARG;
    p->A = c->R_ohm / (c->gear * c->kM_Nm_per_A);
    p->B = c->gear * c->kw_V_s_per_rad;
    p->kv = c->kv;
    p->coulomb = c->coulomb;
    p->pure_sign = (uint8_t)(c->qd_band > 0.0f ? 0u : 1u);
    p->inv_band = c->qd_band > 0.0f ? 1.0f / c->qd_band : 0.0f;
    p->supply_V = c->supply_V;
    return WT_OK;
}

/* One joint (inputs finite). */
static inline void drive_one(const wt_drive_prep *c, float tau, float qd, float *u_V, uint8_t *sat_out)
{
    float s;
    if (!c->pure_sign) {
        s = qd * c->inv_band;
        s = s > 1.0f ? 1.0f : (s < -1.0f ? -1.0f : s);
    } else {
        s = qd > 0.0f ? 1.0f : (qd < 0.0f ? -1.0f : 0.0f);
    }
    const float tf = c->kv * qd + c->coulomb * s;
    float u = c->A * (tau + tf) + c->B * qd;
    uint8_t sat = 0u;
    if (u > c->supply_V) { u = c->supply_V; sat = 1u; }
    else if (u < -c->supply_V) { u = -c->supply_V; sat = 1u; }
    else if (!isfinite(u)) { u = 0.0f; sat = 1u; } /* overflow of a huge τ·R/(k·kM) */
    *u_V = u;
    *sat_out = sat;
}

static wt_status nonfinite_inputs(int n, const float tau[], const float qd[], float u_V[], uint8_t saturated[])
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(tau[i]) || !isfinite(qd[i])) {
            for (int k = 0; k < n; ++k) {
                u_V[k] = 0.0f;
                if (saturated) saturated[k] = 1u;
            }
            return WT_E_NONFINITE;
        }
    return WT_OK;
}

wt_status wt_drive_voltage_prep_f32(const wt_drive_prep p[], int n, const float tau[], const float qd[],
                                    float u_V[], uint8_t saturated[])
{
    if (!p || !tau || !qd || !u_V || n < 1 || n > WT_MAX_JOINTS) return WT_E_ARG;
    const wt_status st = nonfinite_inputs(n, tau, qd, u_V, saturated);
    if (st != WT_OK) return st;
    for (int i = 0; i < n; ++i) {
        uint8_t sat;
        drive_one(&p[i], tau[i], qd[i], &u_V[i], &sat);
        if (saturated) saturated[i] = sat;
    }
    return WT_OK;
}

wt_status wt_drive_voltage_f32(const wt_drive_cfg cfg[], int n, const float tau[], const float qd[],
                               float u_V[], uint8_t saturated[])
{
    if (!cfg || !tau || !qd || !u_V || n < 1 || n > WT_MAX_JOINTS) return WT_E_ARG;
    wt_drive_prep p[WT_MAX_JOINTS];
    for (int i = 0; i < n; ++i)
        if (wt_drive_prep_init(&cfg[i], &p[i]) != WT_OK) return WT_E_ARG;
    return wt_drive_voltage_prep_f32(p, n, tau, qd, u_V, saturated);
}
