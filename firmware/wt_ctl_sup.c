/* wt_ctl_sup.c — supervision in every motion phase: the following-error
 * limits and the encoder plausibility check (wt_ctl.h, "Supervision"). */
#include <math.h>

#include "wt_ctl_int.h"

/* The longest possible distance from revolute joint j's axis to the TCP: the
 * DH lengths and offsets of the links after it (prismatic ones at their
 * longest), its own link length and the tool's offset. An upper bound, so
 * err_abort_m / lever_j never allows more than err_abort_m at the TCP. */
static float lever(const wt_robot *r, int j)
{
    float L = fabsf(r->j[j].a_m);
    for (int i = j + 1; i < r->n; ++i) {
        const wt_joint *ji = &r->j[i];
        float d = fabsf(ji->d_m);
        if (ji->type == WT_JOINT_PRISMATIC) {
            const float d0 = fabsf(ji->q_min + ji->d_m), d1 = fabsf(ji->q_max + ji->d_m);
            d = d0 > d1 ? d0 : d1;
        }
        L += fabsf(ji->a_m) + d;
    }
    const float *t = r->tool;
    L += sqrtf(t[3] * t[3] + t[7] * t[7] + t[11] * t[11]);
    return L > 1e-3f ? L : 1e-3f;
}

void wt_ctl_sup_init(wt_ctl *c)
{
    const wt_robot *r = c->robot;
    const float T = c->cfg.period_s;
    wt_ctl_enc_cfg *e = &c->enc_cfg;
    for (int j = 0; j < r->n; ++j) {
        const wt_motor *m = &r->j[j].motor;
        const float lim = c->cfg.err_abort_m;
        c->follow_lim[j] = r->j[j].type == WT_JOINT_REVOLUTE ? lim / lever(r, j) : lim;
        e->k_u[j] = T / (m->kw_V_s_per_rad * m->gear);
        e->a[j] = m->L_H > 0.0f ? expf(-m->R_ohm * T / m->L_H) : 0.0f;
        e->k_i[j] = e->k_u[j] * m->R_ohm / (1.0f - e->a[j]);
        e->tol_q[j] = c->cfg.enc_tol_counts * 6.28318530717958647692f / (m->encoder_cpr * fabsf(m->gear)) +
                      fabsf(e->k_i[j]) * c->cfg.enc_res_i_A;
        e->w_res[j] = 0.5f * fabsf(e->k_u[j]) * (c->cfg.enc_res_u_V + m->R_ohm * c->cfg.enc_res_i_A);
    }
    e->leak = 1.0f - T / c->cfg.enc_window_s;
}

void wt_ctl_enc_reset(wt_ctl *c)
{
    for (int j = 0; j < WT_MAX_JOINTS; ++j) {
        c->enc.S[j] = 0.0f;
        c->enc.W[j] = 0.0f;
    }
    c->st.enc_ratio_max = 0.0f;
    c->st.follow_ratio_max = 0.0f;
}

/* The motor's electrical equation over the last period, L di/dt = u − R i −
 * kw·gear·q̇, solved exactly for a rate constant over the period:
 *     kw·gear·q̇ = u − R (i_k − a i_{k−1}) / (1 − a),   a = e^(−RT/L),
 * with u the voltage written in the previous cycle (it acted from the last
 * sample to this one). Its displacement against the encoder's, summed with a
 * leak of enc_window_s: a frozen count leaves the true motion in the sum, a
 * jump puts itself there at once. */
void wt_ctl_enc_check(wt_ctl *c, const hal_sensors *s, const float qm[])
{
    const int n = c->robot->n;
    const wt_ctl_enc_cfg *e = &c->enc_cfg;
    wt_ctl_enc_state *st = &c->enc;
    const int have_i = (s->flags & HAL_SENS_CURRENT) != 0;
    /* a pair: consecutive cycles, consecutive samples (seq + 1), currents */
    const int pair = have_i && st->have_prev && st->cycle_prev + 1u == c->st.cycles && st->seq_prev + 1u == s->seq;
    const int judge = pair && c->state != WT_CTL_DISABLED && c->state != WT_CTL_FAULT;
    int bad = -1;
    float bad_S = 0.0f, worst = c->st.enc_ratio_max;
    const float leak = e->leak, rel = c->cfg.enc_tol_rel, del = c->cfg.enc_tol_delay;
    for (int j = 0; j < n; ++j) {
        const float u = c->out.u_V[j];
        if (judge) {
            const float di = s->current_A[j] - e->a[j] * st->i_prev[j];
            const float r = (qm[j] - st->q_prev[j]) - (e->k_u[j] * u - e->k_i[j] * di);
            const float S = leak * st->S[j] + r;
            const float W = leak * st->W[j] + rel * fabsf(e->k_i[j] * di) + del * fabsf(e->k_u[j] * (u - st->u_prev[j])) +
                            e->w_res[j];
            st->S[j] = S;
            st->W[j] = W;
            const float tol = e->tol_q[j] + W, aS = fabsf(S);
            if (aS > worst * tol) worst = aS / tol; /* (a division only for a new maximum) */
            if (aS > tol && bad < 0) {
                bad = j;
                bad_S = S;
            }
        }
        st->q_prev[j] = qm[j];
        st->i_prev[j] = have_i ? s->current_A[j] : 0.0f;
        st->u_prev[j] = u;
    }
    st->have_prev = (uint8_t)have_i;
    st->cycle_prev = c->st.cycles;
    st->seq_prev = s->seq;
    c->st.enc_ratio_max = worst;
    /* the encoder cannot be trusted: nothing to control with, 0 V and brakes */
    if (bad >= 0) wt_ctl_fault(c, WT_R_ENCODER, bad, bad_S, 0);
}

/* The following error of this cycle's motion against its limit: in
 * TRACKING the weld is aborted (STOPPING); a stop that does not follow its
 * reference (twice the limits: a stop begins where the arm was) escalates:
 * STOPPING -> QUICK_STOP, QUICK_STOP -> FAULT (0 V, brakes). */
void wt_ctl_follow_check(wt_ctl *c, wt_ctl_sp_law law, const float e_joint[])
{
    const wt_robot *r = c->robot;
    const float k = c->state == WT_CTL_TRACKING ? 1.0f : 2.0f;
    int joint = -1;
    float value = 0.0f, worst = 0.0f;
    if (law == WT_SP_JOINT) {
        float lim = 1.0f;
        for (int j = 0; j < r->n; ++j)
            if (fabsf(e_joint[j]) * lim > fabsf(value) * c->follow_lim[j]) { /* the largest |e|/limit */
                joint = j;
                value = e_joint[j];
                lim = c->follow_lim[j];
            }
        worst = joint < 0 ? 0.0f : fabsf(value) / (k * lim);
    } else {
        /* the Cartesian error; in the force-controlled weld the tool's
         * distance from the programmed edge, which the job allows to be off
         * by its standoff */
        const float lim_m = law == WT_SP_OWN ? c->job.standoff_m + c->cfg.err_abort_m : c->cfg.err_abort_m;
        worst = c->st.err_pos_m / (k * lim_m);
        value = c->st.err_pos_m;
        if (law == WT_SP_CART && r->task_dim == 6 && c->st.err_rot_rad / (k * c->cfg.err_abort_rad) > worst) {
            worst = c->st.err_rot_rad / (k * c->cfg.err_abort_rad);
            value = c->st.err_rot_rad;
        }
    }
    if (worst > c->st.follow_ratio_max) c->st.follow_ratio_max = worst;
    if (!(worst > 1.0f)) return;
    switch (c->state) {
    case WT_CTL_TRACKING: wt_ctl_abort(c, WT_R_TRACKING_ERROR, joint, value); break;
    case WT_CTL_STOPPING: wt_ctl_fault(c, WT_R_FOLLOWING_ERROR, joint, value, 1); break;
    default: wt_ctl_fault(c, WT_R_FOLLOWING_ERROR, joint, value, 0); break;
    }
}
