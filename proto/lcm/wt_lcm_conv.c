/* wt_lcm_conv.c — controller records <-> LCM messages (wt_lcm_conv.h). */
#include "wt_lcm_conv.h"

#include "wt_reason.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "lcmtypes/weldtrack_ctrl_status_t.h"
#include "wt_linalg.h"

/* The wire constants are the controller's enums, one for one. */
#define SAME(a, b) _Static_assert((int)(a) == (int)(b), #a " != " #b)
SAME(WT_LCM_STATE_DISABLED, WT_CTL_DISABLED);
SAME(WT_LCM_STATE_READY, WT_CTL_READY);
SAME(WT_LCM_STATE_TRACKING, WT_CTL_TRACKING);
SAME(WT_LCM_STATE_STOPPING, WT_CTL_STOPPING);
SAME(WT_LCM_STATE_QUICK_STOP, WT_CTL_QUICK_STOP);
SAME(WT_LCM_STATE_FAULT, WT_CTL_FAULT);
SAME(WT_LCM_STATE_FAULT + 1, WT_CTL_STATE_COUNT);
SAME(WELDTRACK_CTRL_STATUS_T_STATE_DISABLED, WT_CTL_DISABLED);
SAME(WELDTRACK_CTRL_STATUS_T_STATE_READY, WT_CTL_READY);
SAME(WELDTRACK_CTRL_STATUS_T_STATE_TRACKING, WT_CTL_TRACKING);
SAME(WELDTRACK_CTRL_STATUS_T_STATE_STOPPING, WT_CTL_STOPPING);
SAME(WELDTRACK_CTRL_STATUS_T_STATE_QUICK_STOP, WT_CTL_QUICK_STOP);
SAME(WELDTRACK_CTRL_STATUS_T_STATE_FAULT, WT_CTL_FAULT);
SAME(WT_LCM_PHASE_IDLE, WT_PH_IDLE);
SAME(WT_LCM_PHASE_APPROACH, WT_PH_APPROACH);
SAME(WT_LCM_PHASE_CONTACT, WT_PH_CONTACT);
SAME(WT_LCM_PHASE_ARC_START, WT_PH_ARC_START);
SAME(WT_LCM_PHASE_WELD, WT_PH_WELD);
SAME(WT_LCM_PHASE_ARC_END, WT_PH_ARC_END);
SAME(WT_LCM_PHASE_STOP, WT_PH_STOP);
SAME(WT_LCM_PHASE_STOP + 1, WT_PH_COUNT);
SAME(WELDTRACK_CTRL_STATUS_T_PHASE_IDLE, WT_PH_IDLE);
SAME(WELDTRACK_CTRL_STATUS_T_PHASE_APPROACH, WT_PH_APPROACH);
SAME(WELDTRACK_CTRL_STATUS_T_PHASE_CONTACT, WT_PH_CONTACT);
SAME(WELDTRACK_CTRL_STATUS_T_PHASE_ARC_START, WT_PH_ARC_START);
SAME(WELDTRACK_CTRL_STATUS_T_PHASE_WELD, WT_PH_WELD);
SAME(WELDTRACK_CTRL_STATUS_T_PHASE_ARC_END, WT_PH_ARC_END);
SAME(WELDTRACK_CTRL_STATUS_T_PHASE_STOP, WT_PH_STOP);
SAME(WT_LCM_REASON_COUNT, WT_R_COUNT);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_NONE, WT_R_NONE);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_SENSOR_TIMEOUT, WT_R_SENSOR_TIMEOUT);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_HEARTBEAT_TIMEOUT, WT_R_HEARTBEAT_TIMEOUT);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_SENSOR_NONFINITE, WT_R_SENSOR_NONFINITE);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_SENSOR_RANGE, WT_R_SENSOR_RANGE);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_DEADLINE, WT_R_DEADLINE);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_JOINT_LIMIT, WT_R_JOINT_LIMIT);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_VELOCITY_LIMIT, WT_R_VELOCITY_LIMIT);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_LAW, WT_R_LAW);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_HAL, WT_R_HAL);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_TRACKING_ERROR, WT_R_TRACKING_ERROR);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_LIMIT_AHEAD, WT_R_LIMIT_AHEAD);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_IK, WT_R_IK);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_CONTACT_LOST, WT_R_CONTACT_LOST);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_NOT_SETTLED, WT_R_NOT_SETTLED);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_STOP_CMD, WT_R_STOP_CMD);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_QUICK_STOP_CMD, WT_R_QUICK_STOP_CMD);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_BAD_JOB, WT_R_BAD_JOB);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_UNREACHABLE, WT_R_UNREACHABLE);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_REJECTED, WT_R_REJECTED);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_FOLLOWING_ERROR, WT_R_FOLLOWING_ERROR);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_ENCODER, WT_R_ENCODER);
SAME(WELDTRACK_CTRL_STATUS_T_REASON_ENCODER + 1, WT_R_COUNT);
#undef SAME

static double fin(double x) { return isfinite(x) ? x : 0.0; }

void wt_lcm_from_status(const wt_ctl_status *st, int has_orientation, int64_t utime, wt_lcm_ctrl_status *o)
{
    memset(o, 0, sizeof *o);
    o->utime = utime;
    o->state = (int)st->state;
    o->phase = (int)st->phase;
    o->reason = (int32_t)st->reason;
    o->reason_joint = st->reason_joint;
    o->reason_value = fin(st->reason_value);
    wt_reason_text(st->reason, st->reason_joint, o->reason_value, o->reason_text, sizeof o->reason_text);
    o->cycle_last_us = fin(st->exec_last_us);
    o->cycle_max_us = fin(st->exec_max_us);
    o->cycle_p99_us = fin(st->exec_p99_us);
    o->deadline_misses = st->overruns;
    o->cycles = st->cycles;
    o->ik_iterations = st->ik_iter_last;
    o->has_orientation = has_orientation != 0;
    for (int k = 0; k < 3; ++k) {
        o->track_err_pos_m[k] = fin(st->err_pos_vec_m[k]);
        o->track_err_rot_rad[k] = has_orientation ? fin(st->err_rot_vec_rad[k]) : 0.0;
    }
    o->travel_speed_mps = fin(st->speed_m_s);
    o->travel_speed_set_mps = fin(st->speed_set_m_s);
    o->n_joints = st->n <= WT_LCM_MAX_JOINTS ? st->n : WT_LCM_MAX_JOINTS;
    for (int j = 0; j < o->n_joints; ++j) {
        o->saturated[j] = (((unsigned)st->sat_mask >> (unsigned)j) & 1u) != 0;
        o->brake[j] = (((unsigned)st->brake >> (unsigned)j) & 1u) != 0;
    }
    o->arc_on = st->arc_on != 0;
    o->seam_s_m = fin(st->s_m);
    o->seam_length_m = fin(st->length_m);
    o->force_N = fin(st->force_N);
    o->force_set_N = fin(st->force_set_N);
    o->sensor_missing = st->sensor_missing;
    o->sensor_bad = st->sensor_bad;
    o->cmd_rejected = st->cmd_rejected;
}

static void rotvec_of_R(const double R[9], double r[3])
{
    double T[16] = { 0 };
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) T[4 * a + b] = R[3 * a + b];
    T[15] = 1;
    wt_rotvec_from_tf_f64(T, r);
}

void wt_lcm_from_telemetry(const wt_ctl_telemetry *tm, int n, int has_orientation, const double p_act[3],
                           const double R_act[9], const double v_act[3], int64_t utime, wt_lcm_setpoint *o)
{
    memset(o, 0, sizeof *o);
    if (n < 0) n = 0;
    if (n > WT_LCM_MAX_JOINTS) n = WT_LCM_MAX_JOINTS;
    o->utime = utime;
    o->cycle = tm->cycle;
    o->state = (int)tm->state;
    o->phase = (int)tm->phase;
    o->arc_on = tm->arc_on != 0;
    o->s_m = fin(tm->s_m);
    double Rd[9];
    for (int i = 0; i < 9; ++i) Rd[i] = tm->R_des[i];
    const int have_R = fabs(Rd[0]) + fabs(Rd[4]) + fabs(Rd[8]) + fabs(Rd[1]) + fabs(Rd[3]) > 0;
    double rd[3] = { 0, 0, 0 }, ra[3] = { 0, 0, 0 }, re[3] = { 0, 0, 0 };
    if (have_R) rotvec_of_R(Rd, rd);
    if (R_act) rotvec_of_R(R_act, ra);
    if (have_R && R_act && has_orientation) {
        /* rotation vector of R_desᵀ·R_act */
        double E[9];
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                double s = 0;
                for (int k = 0; k < 3; ++k) s += Rd[3 * k + a] * R_act[3 * k + b];
                E[3 * a + b] = s;
            }
        rotvec_of_R(E, re);
    }
    for (int k = 0; k < 3; ++k) {
        o->pos_des_m[k] = fin(tm->p_des_m[k]);
        o->rot_des_rad[k] = fin(rd[k]);
        o->vel_des_mps[k] = fin(tm->v_des_m_s[k]);
        o->pos_act_m[k] = fin(p_act ? p_act[k] : tm->p_m[k]);
        o->rot_act_rad[k] = fin(ra[k]);
        o->vel_act_mps[k] = fin(v_act ? v_act[k] : tm->v_m_s[k]);
        o->err_pos_m[k] = o->pos_act_m[k] - o->pos_des_m[k];
        o->err_rot_rad[k] = fin(re[k]);
    }
    o->travel_speed_mps = fin(tm->speed_m_s);
    o->travel_speed_set_mps = fin(tm->speed_set_m_s);
    o->ik_iterations = tm->ik_iter;
    o->exec_us = fin(tm->exec_us);
    o->force_N = fin(tm->force_N);
    o->force_set_N = fin(tm->force_set_N);
    o->n_joints = n;
    for (int j = 0; j < n; ++j) {
        o->q_est[j] = fin(tm->q[j]);
        o->qd_est[j] = fin(tm->qd[j]);
        o->voltage_V[j] = fin(tm->u_V[j]);
        o->saturated[j] = (((unsigned)tm->sat_now >> (unsigned)j) & 1u) != 0;
    }
}

void wt_lcm_to_telemetry(const wt_lcm_setpoint *sp, wt_ctl_telemetry *tm)
{
    memset(tm, 0, sizeof *tm);
    tm->cycle = (uint32_t)sp->cycle;
    tm->t_s = (float)((double)sp->utime * 1e-6);
    tm->state = sp->state >= 0 && sp->state < WT_CTL_STATE_COUNT ? (wt_ctl_state_id)sp->state : WT_CTL_FAULT;
    tm->phase = sp->phase >= 0 && sp->phase < WT_PH_COUNT ? (wt_ctl_phase)sp->phase : WT_PH_IDLE;
    tm->arc_on = sp->arc_on ? 1 : 0;
    tm->s_m = (float)sp->s_m;
    double T[16];
    const double zero[3] = { 0, 0, 0 };
    wt_tf_from_pose_f64(zero, sp->rot_des_rad, T);
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) tm->R_des[3 * a + b] = (float)T[4 * a + b];
    for (int k = 0; k < 3; ++k) {
        tm->p_des_m[k] = (float)sp->pos_des_m[k];
        tm->p_m[k] = (float)sp->pos_act_m[k];
        tm->v_des_m_s[k] = (float)sp->vel_des_mps[k];
        tm->v_m_s[k] = (float)sp->vel_act_mps[k];
    }
    tm->err_pos_m = (float)wt_norm3_f64(sp->err_pos_m);
    tm->err_rot_rad = (float)wt_norm3_f64(sp->err_rot_rad);
    tm->speed_m_s = (float)sp->travel_speed_mps;
    tm->speed_set_m_s = (float)sp->travel_speed_set_mps;
    const int n = sp->n_joints < WT_MAX_JOINTS ? sp->n_joints : WT_MAX_JOINTS;
    for (int j = 0; j < n; ++j) {
        tm->q[j] = (float)sp->q_est[j];
        tm->qd[j] = (float)sp->qd_est[j];
        tm->u_V[j] = (float)sp->voltage_V[j];
        if (sp->saturated[j]) tm->sat_now = (uint8_t)(tm->sat_now | (1u << j));
    }
    tm->ik_iter = sp->ik_iterations;
    tm->exec_us = (float)sp->exec_us;
    tm->force_N = (float)sp->force_N;
    tm->force_set_N = (float)sp->force_set_N;
}

void wt_lcm_from_telemetry_cmd(const wt_ctl_telemetry *tm, int n, int64_t utime, wt_lcm_motor_cmd *o)
{
    memset(o, 0, sizeof *o);
    if (n < 0) n = 0;
    if (n > WT_LCM_MAX_JOINTS) n = WT_LCM_MAX_JOINTS;
    o->utime = utime;
    o->n_joints = n;
    const int braked = tm->state == WT_CTL_DISABLED || tm->state == WT_CTL_READY || tm->state == WT_CTL_FAULT;
    for (int j = 0; j < n; ++j) {
        o->voltage_V[j] = fin(tm->u_V[j]);
        o->saturated[j] = (((unsigned)tm->sat_now >> (unsigned)j) & 1u) != 0;
        o->brake[j] = braked;
    }
    o->arc_on = tm->arc_on != 0;
}

void wt_lcm_from_outputs(const hal_outputs *out, uint8_t sat_mask, int64_t utime, wt_lcm_motor_cmd *o)
{
    memset(o, 0, sizeof *o);
    o->utime = utime;
    o->n_joints = out->n <= WT_LCM_MAX_JOINTS ? out->n : WT_LCM_MAX_JOINTS;
    for (int j = 0; j < o->n_joints; ++j) {
        o->voltage_V[j] = fin(out->u_V[j]);
        o->saturated[j] = (((unsigned)sat_mask >> (unsigned)j) & 1u) != 0;
        o->brake[j] = (((unsigned)out->brake >> (unsigned)j) & 1u) != 0;
    }
    o->arc_on = out->arc_on != 0;
}
