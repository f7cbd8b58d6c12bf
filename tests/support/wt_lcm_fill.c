/* wt_lcm_fill.c — random weldtrack LCM messages. See wt_lcm_fill.h. */
#include "wt_lcm_fill.h"

#include <math.h>
#include <string.h>

static double rnd_d(wt_rng *g)
{
    /* sign · mantissa · 10^e, e in -6..6: µm to Mm, covers what fields hold */
    const double m = wt_rng_uniform(g, -1.0, 1.0);
    const int e = (int)(wt_rng_u64(g) % 13) - 6;
    return m * pow(10.0, e);
}
static int64_t rnd_i64(wt_rng *g) { return (int64_t)(wt_rng_u64(g) >> 2); }
static int32_t rnd_i32(wt_rng *g) { return (int32_t)(uint32_t)wt_rng_u64(g); }
static bool rnd_b(wt_rng *g) { return (wt_rng_u64(g) & 1) != 0; }
static void rnd_text(wt_rng *g, char *s, size_t cap)
{
    const size_t n = (size_t)(wt_rng_u64(g) % cap); /* 0..cap-1 chars */
    for (size_t i = 0; i < n; ++i) s[i] = (char)(32 + wt_rng_u64(g) % 95);
    s[n] = '\0';
}
static int rnd_nj(wt_rng *g) { return 1 + (int)(wt_rng_u64(g) % WT_LCM_MAX_JOINTS); }
static void rnd_dv(wt_rng *g, double *v, int n, int used)
{
    for (int i = 0; i < n; ++i) v[i] = i < used ? rnd_d(g) : 0.0;
}

void wt_lcm_fill_random(wt_rng *g, wt_lcm_kind kind, void *msg)
{
    memset(msg, 0, wt_lcm_msg_size(kind));
    switch (kind) {
    case WT_LCM_JOINT_STATE: {
        wt_lcm_joint_state *m = msg;
        m->utime = rnd_i64(g);
        m->seq = 1 + rnd_i64(g) % 1000000;
        m->cmd_seq = rnd_i64(g);
        m->n_joints = rnd_nj(g);
        for (int i = 0; i < m->n_joints; ++i) m->enc_counts[i] = rnd_i32(g);
        rnd_dv(g, m->q, WT_LCM_MAX_JOINTS, m->n_joints);
        rnd_dv(g, m->qd, WT_LCM_MAX_JOINTS, m->n_joints);
        rnd_dv(g, m->current_A, WT_LCM_MAX_JOINTS, m->n_joints);
        m->has_tool_force = rnd_b(g);
        rnd_dv(g, m->tool_force_N, 3, 3);
        m->normal_force_N = rnd_d(g);
        break;
    }
    case WT_LCM_MOTOR_CMD: {
        wt_lcm_motor_cmd *m = msg;
        m->utime = rnd_i64(g);
        m->seq = 1 + rnd_i64(g) % 1000000;
        m->n_joints = rnd_nj(g);
        rnd_dv(g, m->voltage_V, WT_LCM_MAX_JOINTS, m->n_joints);
        for (int i = 0; i < m->n_joints; ++i) {
            m->saturated[i] = rnd_b(g);
            m->brake[i] = rnd_b(g);
        }
        m->arc_on = rnd_b(g);
        break;
    }
    case WT_LCM_CTRL_CMD: {
        wt_lcm_ctrl_cmd *m = msg;
        m->utime = rnd_i64(g);
        m->seq = 1 + rnd_i64(g) % 1000000;
        m->cmd = 1 + (int)(wt_rng_u64(g) % 6);
        m->job_size = (int32_t)(wt_rng_u64(g) % 300); /* the bytes are opaque here: the job codec's */
        for (int i = 0; i < m->job_size; ++i) m->job[i] = (uint8_t)wt_rng_u64(g);
        break;
    }
    case WT_LCM_CTRL_STATUS: {
        wt_lcm_ctrl_status *m = msg;
        m->utime = rnd_i64(g);
        m->seq = 1 + rnd_i64(g) % 1000000;
        m->state = (int)(wt_rng_u64(g) % 6);
        m->phase = (int)(wt_rng_u64(g) % 7);
        m->reason = (int32_t)(wt_rng_u64(g) % WT_LCM_REASON_COUNT);
        m->reason_joint = (int)(wt_rng_u64(g) % 7) - 1;
        m->reason_value = rnd_d(g);
        rnd_text(g, m->reason_text, sizeof m->reason_text);
        m->last_cmd_seq = rnd_i64(g);
        m->cycle_last_us = rnd_d(g);
        m->cycle_max_us = rnd_d(g);
        m->cycle_p99_us = rnd_d(g);
        m->deadline_misses = rnd_i64(g);
        m->cycles = rnd_i64(g);
        m->ik_iterations = rnd_i32(g);
        rnd_dv(g, m->track_err_pos_m, 3, 3);
        m->has_orientation = rnd_b(g);
        rnd_dv(g, m->track_err_rot_rad, 3, 3);
        m->travel_speed_mps = rnd_d(g);
        m->travel_speed_set_mps = rnd_d(g);
        m->n_joints = rnd_nj(g);
        for (int i = 0; i < m->n_joints; ++i) {
            m->saturated[i] = rnd_b(g);
            m->brake[i] = rnd_b(g);
        }
        m->arc_on = rnd_b(g);
        m->seam_s_m = rnd_d(g);
        m->seam_length_m = rnd_d(g);
        m->force_N = rnd_d(g);
        m->force_set_N = rnd_d(g);
        m->sensor_missing = rnd_i64(g);
        m->sensor_bad = rnd_i64(g);
        m->cmd_rejected = rnd_i64(g);
        m->lockstep_timeouts = rnd_i64(g);
        m->joint_state_lost = rnd_i64(g);
        m->joint_state_stale = rnd_i64(g);
        break;
    }
    case WT_LCM_SETPOINT: {
        wt_lcm_setpoint *m = msg;
        m->utime = rnd_i64(g);
        m->seq = 1 + rnd_i64(g) % 1000000;
        m->cycle = rnd_i64(g);
        m->joint_state_seq = rnd_i64(g);
        m->state = (int)(wt_rng_u64(g) % 6);
        m->phase = (int)(wt_rng_u64(g) % 7);
        m->arc_on = rnd_b(g);
        m->s_m = rnd_d(g);
        double *v[] = {m->pos_des_m, m->rot_des_rad, m->vel_des_mps, m->omega_des_radps,
                       m->pos_act_m, m->rot_act_rad, m->vel_act_mps, m->omega_act_radps,
                       m->err_pos_m, m->err_rot_rad};
        for (size_t k = 0; k < sizeof v / sizeof v[0]; ++k) rnd_dv(g, v[k], 3, 3);
        m->travel_speed_mps = rnd_d(g);
        m->travel_speed_set_mps = rnd_d(g);
        m->ik_iterations = rnd_i32(g);
        m->exec_us = rnd_d(g);
        m->force_N = rnd_d(g);
        m->force_set_N = rnd_d(g);
        m->n_joints = rnd_nj(g);
        rnd_dv(g, m->q_est, WT_LCM_MAX_JOINTS, m->n_joints);
        rnd_dv(g, m->qd_est, WT_LCM_MAX_JOINTS, m->n_joints);
        rnd_dv(g, m->voltage_V, WT_LCM_MAX_JOINTS, m->n_joints);
        for (int i = 0; i < m->n_joints; ++i) m->saturated[i] = rnd_b(g);
        break;
    }
    case WT_LCM_HEARTBEAT: {
        wt_lcm_heartbeat *m = msg;
        m->utime = rnd_i64(g);
        m->seq = 1 + rnd_i64(g) % 1000000;
        rnd_text(g, m->sender, sizeof m->sender);
        m->period_us = rnd_i32(g);
        m->timeout_us = rnd_i32(g);
        break;
    }
    default: break;
    }
}
