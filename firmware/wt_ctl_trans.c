/* wt_ctl_trans.c — the controller's state transitions and joint-space moves
 * (wt_ctl_int.h). */
#include <math.h>
#include <string.h>

#include "wt_ctl_int.h"

/* ------------------------------------------------------------- joint moves */

void wt_ctl_jmove_plan(wt_ctl_jmove *m, int n, float t0, float T, const float q0[], const float v0[],
                       const float a0[], const float q1[])
{
    m->t0_s = t0;
    m->T_s = T;
    const float T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
    for (int j = 0; j < n; ++j) {
        const float h = q1[j] - q0[j];
        const float v = v0 ? v0[j] : 0.0f, a = a0 ? a0[j] : 0.0f;
        float *c = m->c[j];
        c[0] = q0[j];
        c[1] = v;
        c[2] = 0.5f * a;
        c[3] = (20.0f * h - 12.0f * v * T - 3.0f * a * T2) / (2.0f * T3);
        c[4] = (-30.0f * h + 16.0f * v * T + 3.0f * a * T2) / (2.0f * T4);
        c[5] = (12.0f * h - 6.0f * v * T - a * T2) / (2.0f * T5);
    }
}

void wt_ctl_jmove_eval(const wt_ctl_jmove *m, int n, float t, float q[], float qd[], float qdd[])
{
    float tau = t - m->t0_s;
    if (tau < 0.0f) tau = 0.0f;
    if (tau > m->T_s) tau = m->T_s;
    for (int j = 0; j < n; ++j) {
        const float *c = m->c[j];
        q[j] = c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
        qd[j] = c[1] + tau * (2.0f * c[2] + tau * (3.0f * c[3] + tau * (4.0f * c[4] + tau * 5.0f * c[5])));
        qdd[j] = 2.0f * c[2] + tau * (6.0f * c[3] + tau * (12.0f * c[4] + tau * 20.0f * c[5]));
    }
}

/* Duration of a rest-to-rest quintic: peak speed 1.875·h/T, peak
 * acceleration 5.7735·h/T² within the fractions of each joint's vel_max. */
float wt_ctl_approach_time(const wt_ctl *c, const float q0[], const float q1[])
{
    float T = 0.3f;
    for (int j = 0; j < c->robot->n; ++j) {
        const float h = fabsf(q1[j] - q0[j]);
        const float vmax = c->cfg.approach_vel_frac * c->robot->j[j].qd_max;
        const float amax = c->cfg.approach_acc_per_s * c->robot->j[j].qd_max;
        const float tv = 1.875f * h / vmax, ta = sqrtf(5.7735f * h / amax);
        if (tv > T) T = tv;
        if (ta > T) T = ta;
    }
    return T;
}

/* From the joint state (q, q̇, q̈) to rest: T from the deceleration budget
 * (quick stop or approach), the end point where constant deceleration would
 * stop (q + q̇T/2). */
static void jmove_to_rest(wt_ctl *c, float t0, float decel_per_s, const float q[], const float qd[],
                          const float qdd[])
{
    const int n = c->robot->n;
    float T = 0.05f, q1[WT_MAX_JOINTS];
    for (int j = 0; j < n; ++j) {
        const float a = decel_per_s * c->robot->j[j].qd_max;
        const float t = 1.5f * fabsf(qd[j]) / a; /* this quintic's peak deceleration is 1.5·v0/T */
        if (t > T) T = t;
    }
    for (int j = 0; j < n; ++j) q1[j] = q[j] + 0.5f * qd[j] * T + qdd[j] * T * T / 12.0f;
    wt_ctl_jmove_plan(&c->jmove, n, t0, T, q, qd, qdd, q1);
}

/* ------------------------------------------------------------- transitions */

void wt_ctl_set_reason(wt_ctl *c, wt_ctl_reason r, int joint, float value)
{
    c->st.reason = r;
    c->st.reason_joint = (int8_t)joint;
    c->st.reason_value = value;
}

void wt_ctl_set_phase(wt_ctl *c, wt_ctl_phase p)
{
    c->phase = p;
    c->t_phase_s = c->t_s;
    c->phase_cycles = 0;
}

/* All joints at rest (|q̇| below 1 % of vel_max): the brakes may close. */
static int at_rest(const wt_ctl *c)
{
    for (int j = 0; j < c->robot->n; ++j)
        if (fabsf(c->qd[j]) > 0.01f * c->robot->j[j].qd_max) return 0;
    return 1;
}

int wt_ctl_end_motion(wt_ctl *c, float t_done_s, wt_ctl_state_id rest)
{
    if (!at_rest(c) && c->t_s - t_done_s < c->cfg.settle_s) return 0;
    c->state = rest;
    wt_ctl_set_phase(c, WT_PH_IDLE);
    c->sd_m_s = 0.0f;
    c->sdd_m_s2 = 0.0f;
    c->fault_after_stop = 0;
    return 1;
}

void wt_ctl_go_rest_state(wt_ctl *c, wt_ctl_state_id s)
{
    c->state = s;
    wt_ctl_set_phase(c, WT_PH_IDLE);
    c->sd_m_s = 0.0f;
    c->sdd_m_s2 = 0.0f;
}

void wt_ctl_zero_outputs(wt_ctl *c)
{
    for (int j = 0; j < WT_MAX_JOINTS; ++j) c->out.u_V[j] = 0.0f;
    c->out.brake = (uint8_t)((1u << c->robot->n) - 1u);
    c->out.arc_on = 0;
}

/* The current joint-space desired state (for bumpless stops). */
static void desired_joint_state(const wt_ctl *c, float q[], float qd[], float qdd[])
{
    const int n = c->robot->n;
    if (c->phase == WT_PH_APPROACH || (c->phase == WT_PH_STOP && !c->stop_on_seam)) {
        wt_ctl_jmove_eval(&c->jmove, n, c->t_s, q, qd, qdd);
        return;
    }
    for (int j = 0; j < n; ++j) {
        q[j] = c->q[j];
        qd[j] = c->qd[j];
        qdd[j] = c->qdd_cmd[j];
    }
}

void wt_ctl_enter_quick_stop(wt_ctl *c, int for_fault)
{
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], qdd[WT_MAX_JOINTS];
    for (int j = 0; j < c->robot->n; ++j) {
        q[j] = c->q[j];
        qd[j] = c->qd[j];
        qdd[j] = 0.0f;
    }
    c->state = WT_CTL_QUICK_STOP;
    c->fault_after_stop = (uint8_t)(for_fault ? 1 : 0);
    c->stop_on_seam = 0;
    wt_ctl_set_phase(c, WT_PH_STOP);
    jmove_to_rest(c, c->t_s, c->cfg.quick_stop_per_s, q, qd, qdd);
}

void wt_ctl_fault(wt_ctl *c, wt_ctl_reason r, int joint, float value, int sensors_ok)
{
    if (c->state == WT_CTL_FAULT) return;
    /* the first fault's cause is the one reported (a later one, e.g. from
     * the stop it triggered, does not overwrite it) */
    if (!(c->state == WT_CTL_QUICK_STOP && c->fault_after_stop)) wt_ctl_set_reason(c, r, joint, value);
    if (wt_ctl_moving(c) && sensors_ok) {
        if (c->state != WT_CTL_QUICK_STOP) wt_ctl_enter_quick_stop(c, 1);
        c->fault_after_stop = 1;
        return;
    }
    wt_ctl_go_rest_state(c, WT_CTL_FAULT);
}

void wt_ctl_stop_in_joint_space(wt_ctl *c)
{
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], qdd[WT_MAX_JOINTS];
    desired_joint_state(c, q, qd, qdd);
    c->stop_on_seam = 0;
    jmove_to_rest(c, c->t_s, c->cfg.approach_acc_per_s, q, qd, qdd);
    wt_ctl_set_phase(c, WT_PH_STOP);
}

/* STOPPING: a controlled stop — along the seam during the weld (the arc
 * goes off at once), in joint space otherwise or if the seam stop cannot be
 * planned. */
void wt_ctl_abort(wt_ctl *c, wt_ctl_reason r, int joint, float value)
{
    if (c->state != WT_CTL_TRACKING) return;
    wt_ctl_set_reason(c, r, joint, value);
    c->state = WT_CTL_STOPPING;
    if ((c->phase == WT_PH_WELD || c->phase == WT_PH_ARC_START || c->phase == WT_PH_ARC_END) && !c->job.force_mode) {
        const float t_w = c->t_s - c->t_weld_s;
        const int welding = c->phase == WT_PH_WELD;
        const float v = welding && c->sd_m_s > 0.0f ? c->sd_m_s : 0.0f;
        if (wt_travel_stop_plan_f32(&c->stop, &c->job.travel, t_w, c->s_m, v, welding ? c->sdd_m_s2 : 0.0f) == WT_OK) {
            c->stop_on_seam = 1;
            wt_ctl_set_phase(c, WT_PH_STOP);
            return;
        }
    }
    wt_ctl_stop_in_joint_space(c);
}
