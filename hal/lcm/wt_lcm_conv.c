/* wt_lcm_conv.c — controller records <-> LCM messages (wt_lcm_conv.h). */
#include "wt_lcm_conv.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wt_linalg.h"

static int lcm_state(wt_ctl_state_id s)
{
    switch (s) {
    case WT_CTL_DISABLED: return WT_LCM_STATE_DISABLED;
    case WT_CTL_READY: return WT_LCM_STATE_ENABLED;
    case WT_CTL_TRACKING: return WT_LCM_STATE_RUNNING;
    case WT_CTL_STOPPING:
    case WT_CTL_QUICK_STOP: return WT_LCM_STATE_STOPPING;
    case WT_CTL_FAULT: return WT_LCM_STATE_FAULT;
    case WT_CTL_STATE_COUNT: break;
    }
    return WT_LCM_STATE_FAULT;
}

static double fin(double x) { return isfinite(x) ? x : 0.0; }

void wt_lcm_from_status(const wt_ctl_status *st, int64_t utime, wt_lcm_ctrl_status *o)
{
    memset(o, 0, sizeof *o);
    o->utime = utime;
    o->state = lcm_state(st->state);
    o->fault_code = (int32_t)st->reason;
    if (st->reason != WT_R_NONE) {
        if (st->reason_joint >= 0)
            snprintf(o->fault_text, sizeof o->fault_text, "%s (joint %d, %.4g)", wt_ctl_reason_str(st->reason),
                     st->reason_joint + 1, (double)st->reason_value);
        else
            snprintf(o->fault_text, sizeof o->fault_text, "%s", wt_ctl_reason_str(st->reason));
    }
    o->cycle_last_us = (int32_t)lround(fin(st->exec_last_us));
    o->cycle_max_us = (int32_t)lround(fin(st->exec_max_us));
    o->cycle_p99_us = (int32_t)lround(fin(st->exec_p99_us));
    o->deadline_misses = st->overruns;
    o->cycles = st->cycles;
    o->ik_iterations = st->ik_iter_last;
    for (int k = 0; k < 3; ++k) {
        o->track_err_pos_m[k] = fin(st->err_pos_vec_m[k]);
        o->track_err_rot_rad[k] = fin(st->err_rot_vec_rad[k]);
    }
    o->has_orientation = st->err_rot_rad > 0.0f || st->err_rot_vec_rad[0] != 0.0f;
    o->travel_speed_mps = fin(st->speed_m_s);
    o->n_joints = st->n;
    for (int j = 0; j < st->n && j < WT_LCM_MAX_JOINTS; ++j) o->saturated[j] = (st->sat_mask >> j) & 1u;
    o->arc_on = st->arc_on != 0;
    o->seam_s_m = fin(st->s_m);
    o->seam_length_m = fin(st->length_m);
}

static void rotvec(const double R[9], double r[3])
{
    double T[16] = { 0 };
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) T[4 * a + b] = R[3 * a + b];
    T[15] = 1;
    wt_rotvec_from_tf_f64(T, r);
}

void wt_lcm_from_telemetry(const wt_ctl_telemetry *tm, const double p_act[3], const double R_act[9],
                           const double v_act[3], int64_t utime, wt_lcm_setpoint *o)
{
    memset(o, 0, sizeof *o);
    o->utime = utime;
    o->s_m = fin(tm->s_m);
    double Rd[9];
    for (int i = 0; i < 9; ++i) Rd[i] = tm->R_des[i];
    const int have_R = fabs(Rd[0]) + fabs(Rd[4]) + fabs(Rd[8]) > 0;
    double rd[3] = { 0, 0, 0 }, ra[3] = { 0, 0, 0 };
    if (have_R) rotvec(Rd, rd);
    if (R_act) rotvec(R_act, ra);
    for (int k = 0; k < 3; ++k) {
        o->pos_des_m[k] = fin(tm->p_des_m[k]);
        o->rot_des_rad[k] = fin(rd[k]);
        o->vel_des_mps[k] = fin(tm->v_des_m_s[k]);
        o->pos_act_m[k] = fin(p_act ? p_act[k] : tm->p_m[k]);
        o->rot_act_rad[k] = fin(ra[k]);
        o->vel_act_mps[k] = fin(v_act ? v_act[k] : tm->v_m_s[k]);
        o->err_pos_m[k] = o->pos_act_m[k] - o->pos_des_m[k];
        o->err_rot_rad[k] = have_R && R_act ? o->rot_act_rad[k] - o->rot_des_rad[k] : 0.0;
    }
}

void wt_lcm_from_telemetry_cmd(const wt_ctl_telemetry *tm, int n, int64_t utime, wt_lcm_motor_cmd *o)
{
    memset(o, 0, sizeof *o);
    o->utime = utime;
    o->n_joints = n;
    for (int j = 0; j < n && j < WT_LCM_MAX_JOINTS; ++j) {
        o->voltage_V[j] = fin(tm->u_V[j]);
        o->saturated[j] = (tm->sat_now >> j) & 1u;
    }
    o->arc_on = tm->arc_on != 0;
}

void wt_lcm_from_outputs(const hal_outputs *out, int64_t utime, wt_lcm_motor_cmd *o)
{
    memset(o, 0, sizeof *o);
    o->utime = utime;
    o->n_joints = out->n;
    for (int j = 0; j < out->n && j < WT_LCM_MAX_JOINTS; ++j) o->voltage_V[j] = fin(out->u_V[j]);
    o->arc_on = out->arc_on != 0;
}
