/* wt_arcseq.c — arc start / crater fill sequencing (wt_arcseq.h). */
#include "wt_arcseq.h"

#include <math.h>

const char *wt_arcseq_step_str(wt_arcseq_step_id s)
{
    switch (s) {
    case WT_ARC_IDLE: return "idle";
    case WT_ARC_STRIKE: return "strike";
    case WT_ARC_RETRY_OFF: return "retry-off";
    case WT_ARC_WELDING: return "weld";
    case WT_ARC_CRATER: return "crater";
    case WT_ARC_BURNBACK: return "burnback";
    case WT_ARC_DONE: return "done";
    case WT_ARC_FAULT: return "fault";
    default: return "?";
    }
}

void wt_arcseq_cfg_default(wt_arcseq_cfg *c, float wfs_m_s, float voltage_V)
{
    c->runin_wfs_m_s = 0.6f * wfs_m_s;
    c->runin_voltage_V = voltage_V;
    c->wfs_m_s = wfs_m_s;
    c->voltage_V = voltage_V;
    c->crater_wfs_m_s = 0.7f * wfs_m_s;
    c->crater_voltage_V = 0.9f * voltage_V;
    c->crater_s = 0.3f;
    c->burnback_s = 0.05f;
    c->ignite_A = 30.0f;
    c->ignite_confirm_s = 0.01f;
    c->strike_timeout_s = 0.5f;
    c->retry_off_s = 0.2f;
    c->retries = 2;
    c->lost_A = 10.0f;
    c->lost_s = 0.05f;
}

static int in(float v, float lo, float hi) { return v >= lo && v <= hi; }

wt_status wt_arcseq_init(wt_arcseq *s, const wt_arcseq_cfg *c)
{
    if (!s || !c) return WT_E_ARG;
    const float *f = &c->runin_wfs_m_s;
    const float v[] = {c->runin_wfs_m_s, c->runin_voltage_V, c->wfs_m_s, c->voltage_V, c->crater_wfs_m_s,
                       c->crater_voltage_V, c->crater_s, c->burnback_s, c->ignite_A, c->ignite_confirm_s,
                       c->strike_timeout_s, c->retry_off_s, c->lost_A, c->lost_s};
    (void)f;
    for (unsigned i = 0; i < sizeof v / sizeof v[0]; i++)
        if (!isfinite(v[i])) return WT_E_NONFINITE;
    if (!in(c->runin_wfs_m_s, 1e-4f, 0.5f) || !in(c->wfs_m_s, 1e-4f, 0.5f) || !in(c->crater_wfs_m_s, 1e-4f, 0.5f) ||
        !in(c->runin_voltage_V, 10, 50) || !in(c->voltage_V, 10, 50) || !in(c->crater_voltage_V, 10, 50) ||
        !in(c->crater_s, 0, 10) || !in(c->burnback_s, 0, 1) || !in(c->ignite_A, 1e-3f, 500) ||
        !in(c->ignite_confirm_s, 0, 0.5f) || !in(c->strike_timeout_s, 1e-3f, 5) || !in(c->retry_off_s, 0, 5) ||
        c->retries > 10 || !in(c->lost_A, 1e-3f, 500) || !in(c->lost_s, 1e-4f, 1))
        return WT_E_ARG;
    s->cfg = *c;
    s->step = WT_ARC_IDLE;
    s->why = WT_ARCSEQ_OK;
    s->t_step_s = s->t_above_s = s->t_below_s = 0.0f;
    s->strikes = 0;
    for (int i = 0; i < WT_ARC_STEP_COUNT; i++) s->dur_s[i] = 0.0f;
    return WT_OK;
}

static void go(wt_arcseq *s, wt_arcseq_step_id n)
{
    s->step = n;
    s->t_step_s = 0.0f;
    s->t_above_s = 0.0f;
    s->t_below_s = 0.0f;
    if (n == WT_ARC_STRIKE) s->strikes++;
}

wt_status wt_arcseq_strike(wt_arcseq *s)
{
    if (s->step != WT_ARC_IDLE) return WT_E_STATE;
    go(s, WT_ARC_STRIKE);
    return WT_OK;
}

wt_status wt_arcseq_end(wt_arcseq *s)
{
    if (s->step != WT_ARC_WELDING) return WT_E_STATE;
    go(s, WT_ARC_CRATER);
    return WT_OK;
}

void wt_arcseq_abort(wt_arcseq *s)
{
    if (s->step != WT_ARC_FAULT) go(s, WT_ARC_DONE);
}

static void fault(wt_arcseq *s, wt_arcseq_why w)
{
    s->why = w;
    go(s, WT_ARC_FAULT);
}

void wt_arcseq_step(wt_arcseq *s, float dt_s, float current_A, wt_arcseq_out *out)
{
    const wt_arcseq_cfg *c = &s->cfg;
    const float i = isfinite(current_A) ? current_A : 0.0f;
    s->dur_s[s->step] += dt_s;
    s->t_step_s += dt_s;
    switch (s->step) {
    case WT_ARC_STRIKE:
        s->t_above_s = i > c->ignite_A ? s->t_above_s + dt_s : 0.0f;
        if (s->t_above_s >= c->ignite_confirm_s && s->t_above_s > 0.0f)
            go(s, WT_ARC_WELDING);
        else if (s->t_step_s >= c->strike_timeout_s) {
            if (s->strikes > c->retries)
                fault(s, WT_ARCSEQ_IGNITION_FAILED);
            else
                go(s, WT_ARC_RETRY_OFF);
        }
        break;
    case WT_ARC_RETRY_OFF:
        if (s->t_step_s >= c->retry_off_s) go(s, WT_ARC_STRIKE);
        break;
    case WT_ARC_WELDING:
        s->t_below_s = i < c->lost_A ? s->t_below_s + dt_s : 0.0f;
        if (s->t_below_s >= c->lost_s) fault(s, WT_ARCSEQ_ARC_LOST);
        break;
    case WT_ARC_CRATER:
        if (s->t_step_s >= c->crater_s) go(s, WT_ARC_BURNBACK);
        break;
    case WT_ARC_BURNBACK:
        if (s->t_step_s >= c->burnback_s) go(s, WT_ARC_DONE);
        break;
    default: break;
    }
    /* the setpoints for the step now in force */
    out->mode = 0;
    out->wfs_m_s = 0.0f;
    out->voltage_V = 0.0f;
    out->hold = 0;
    out->travel = 0;
    switch (s->step) {
    case WT_ARC_STRIKE:
        out->mode = 1, out->wfs_m_s = c->runin_wfs_m_s, out->voltage_V = c->runin_voltage_V, out->hold = 1;
        break;
    case WT_ARC_RETRY_OFF: out->hold = 1; break;
    case WT_ARC_WELDING:
        out->mode = 1, out->wfs_m_s = c->wfs_m_s, out->voltage_V = c->voltage_V, out->travel = 1;
        break;
    case WT_ARC_CRATER:
        out->mode = 1, out->wfs_m_s = c->crater_wfs_m_s, out->voltage_V = c->crater_voltage_V, out->hold = 1;
        break;
    case WT_ARC_BURNBACK: out->mode = 1, out->wfs_m_s = 0.0f, out->voltage_V = c->voltage_V, out->hold = 1; break;
    default: break;
    }
}
