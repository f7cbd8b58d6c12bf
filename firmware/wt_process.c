/* wt_process.c — the welding process per control cycle (wt_process.h). */
#include "wt_process.h"

#include <math.h>

void wt_job_process_default(wt_job_process *c, float wfs_m_s, float voltage_V)
{
    c->arc = 1;
    wt_arcseq_cfg_default(&c->seq, wfs_m_s, voltage_V);
    c->tast = 0;
    const float a_l[2] = {0.0f, -1.0f}, a_r[2] = {-1.0f, 0.0f};
    wt_tast_cfg_default(&c->tast_cfg, -7000.0f, 0.0015f, 0.001f, a_l, a_r);
    wt_tast_corr_cfg_default(&c->corr);
}

wt_status wt_proc_start(wt_proc *p, const wt_job_process *cfg)
{
    if (!p || !cfg) return WT_E_ARG;
    p->cfg = *cfg;
    wt_status st = wt_arcseq_init(&p->seq, &cfg->seq);
    if (st != WT_OK && cfg->arc) return st;
    if (cfg->tast) {
        st = wt_tast_start(&p->tast, &cfg->tast_cfg);
        if (st != WT_OK) return st;
        st = wt_tast_corr_start(&p->corr, &cfg->corr);
        if (st != WT_OK) return st;
    } else {
        wt_tast_corr_cfg d;
        wt_tast_corr_cfg_default(&d);
        (void)wt_tast_corr_start(&p->corr, &d); /* zero correction */
    }
    p->last.valid = 0;
    p->steps = 0;
    p->current_sum2 = 0.0f;
    p->current_n = 0;
    return WT_OK;
}

wt_status wt_proc_strike(wt_proc *p) { return p->cfg.arc ? wt_arcseq_strike(&p->seq) : WT_OK; }

wt_status wt_proc_end(wt_proc *p) { return p->cfg.arc ? wt_arcseq_end(&p->seq) : WT_OK; }

void wt_proc_abort(wt_proc *p) { wt_arcseq_abort(&p->seq); }

void wt_proc_step(wt_proc *p, float dt_s, const hal_process_meas *m, const wt_weave_offset_f32 *w, float s_m,
                  uint8_t arc_on, wt_proc_out *out)
{
    p->steps++;
    const float i = m ? m->current_A : NAN;
    out->cycle_done = 0;
    if (p->cfg.arc) {
        wt_arcseq_out so;
        wt_arcseq_step(&p->seq, dt_s, i, &so);
        out->cmd.mode = so.mode;
        out->cmd.wfs_m_s = so.wfs_m_s;
        out->cmd.voltage_V = so.voltage_V;
        out->travel = so.travel;
        out->step = p->seq.step;
        out->why = p->seq.why;
    } else {
        out->cmd.mode = arc_on ? (uint8_t)HAL_PROC_WELD : (uint8_t)HAL_PROC_OFF;
        out->cmd.wfs_m_s = p->cfg.seq.wfs_m_s;
        out->cmd.voltage_V = p->cfg.seq.voltage_V;
        out->travel = 1;
        out->step = arc_on ? WT_ARC_WELDING : WT_ARC_IDLE;
        out->why = WT_ARCSEQ_OK;
    }
    out->cmd.seq = p->steps;
    out->fault = out->why != WT_ARCSEQ_OK;
    const int welding = out->step == WT_ARC_WELDING && out->travel;
    if (welding && m && isfinite(i)) { /* a running mean of I²: exact enough in float over any weld */
        p->current_n++;
        p->current_sum2 += (i * i - p->current_sum2) / (float)p->current_n;
    }
    /* through-arc tracking: one sample per cycle with a measurement, while welding with a weave */
    if (p->cfg.tast && welding && m && w) {
        wt_tast_in in = {i, w->c[1], w->phase, s_m, {p->corr.applied_m[0], p->corr.applied_m[1]}};
        if (wt_tast_sample(&p->tast, &in, &p->last)) {
            wt_tast_corr_measure(&p->corr, &p->last);
            out->cycle_done = 1;
        }
    }
    if (p->cfg.tast) wt_tast_corr_step(&p->corr, dt_s, s_m);
    out->corr_m[0] = p->corr.applied_m[0];
    out->corr_m[1] = p->corr.applied_m[1];
    out->corr_v_m_s[0] = p->corr.v_m_s[0];
    out->corr_v_m_s[1] = p->corr.v_m_s[1];
    out->corr_lost = p->corr.lost;
}

float wt_proc_current_rms(const wt_proc *p)
{
    return p->current_n ? sqrtf(p->current_sum2) : 0.0f;
}
