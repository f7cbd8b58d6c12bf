/* wt_ctl_start.c — supervisor commands and START (wt_ctl_int.h). */
#include <string.h>

#include "wt_ctl_int.h"

static void refuse(wt_ctl *c, wt_ctl_reason r, float value)
{
    wt_ctl_set_reason(c, r, -1, value);
    ++c->st.cmd_rejected;
}

/* START: check the job, plan the travel, solve the start pose (from the
 * host's solution when given), plan the approach from the measured pose at
 * rest (bumpless). A refusal leaves the state READY. */
static void start_job(wt_ctl *c, const wt_job *job)
{
    const wt_robot *r = c->robot;
    const int n = r->n;
    /* the motion's clock starts at 0 here: float seconds keep 0.1 ms
     * resolution for a 30 min weld however long the controller has been up */
    c->tstart_ns = c->now_ns;
    c->t_s = 0.0f;
    if (wt_ctl_check_job(c, job) != WT_OK) {
        refuse(c, WT_R_BAD_JOB, 0.0f);
        return;
    }
    wt_travel_f32 tr;
    if (!job->force_mode && (wt_travel_plan_seam_f32(&tr, &job->travel, job->seam, job->overlap_m) != WT_OK ||
                             wt_travel_set_scale_f32(&tr, &job->scale) != WT_OK)) {
        refuse(c, WT_R_BAD_JOB, 0.0f);
        return;
    }
    /* the start pose: the torch at s = 0, or (force mode) the standoff point */
    wt_torch_target_f32 tg;
    wt_seam_point_f32 pt;
    if (wt_ctl_seam_pose(job, 0.0f, &tg, &pt) != WT_OK) {
        refuse(c, WT_R_BAD_JOB, 0.0f);
        return;
    }
    float Tstart[16], Tc[16];
    memcpy(Tstart, tg.T, sizeof Tstart);
    if (job->force_mode && wt_ctl_force_start_poses(job, &pt, Tstart, Tc) != WT_OK) {
        refuse(c, WT_R_BAD_JOB, 0.0f);
        return;
    }
    wt_ik_result res;
    /* from the host's solution at the seam start, a few warm iterations;
     * otherwise a cold solve (bounded, but long: ~500 iterations) */
    const wt_ik_config *ikc = job->has_q_start ? &c->ik_verify : &c->ik_start;
    const float *seed = job->has_q_start ? job->q_start : c->q;
    if (wt_ik_solve_f32(r, ikc, Tstart, seed, &res, NULL, 0) != WT_OK) {
        refuse(c, WT_R_UNREACHABLE, res.err_pos_m);
        return;
    }
    /* force mode: two legs, to the clearance point out along the normal,
     * then in to the standoff (the tool meets the edge head-on) */
    float q_goal[WT_MAX_JOINTS];
    memcpy(q_goal, res.q, sizeof q_goal);
    c->approach_legs = 1;
    if (job->force_mode) {
        wt_ik_result rc;
        if (wt_ik_solve_f32(r, ikc, Tc, res.q, &rc, NULL, 0) != WT_OK) {
            refuse(c, WT_R_UNREACHABLE, rc.err_pos_m);
            return;
        }
        memcpy(c->q_next, res.q, sizeof c->q_next);
        memcpy(q_goal, rc.q, sizeof q_goal);
        c->approach_legs = 2;
        /* force mode without a force sensor would press blindly */
        if (wt_ctl_force_start(c, job) != WT_OK) {
            refuse(c, WT_R_BAD_JOB, 0.0f);
            return;
        }
    } else {
        c->travel = tr;
    }
    c->job = *job;
    if (wt_ctl_seam_start(c) != WT_OK) {
        refuse(c, WT_R_BAD_JOB, 0.0f);
        return;
    }
    c->start_tg = tg; /* held during ARC_START, the line in to the edge in CONTACT */
    c->start_pt = pt;
    memcpy(c->q_ik, res.q, sizeof c->q_ik);
    wt_ik_path_start(&c->ikp, n, res.q);
    /* bumpless: the move starts at the measured pose, at rest */
    wt_ctl_jmove_plan(&c->jmove, n, c->t_s, wt_ctl_approach_time(c, c->q, q_goal), c->q, NULL, NULL, q_goal);
    c->s_m = 0.0f;
    c->sd_m_s = 0.0f;
    c->sdd_m_s2 = 0.0f;
    c->st.length_m = job->force_mode ? wt_seam_length_f32(job->seam) : tr.length_m;
    c->state = WT_CTL_TRACKING;
    wt_law_dob_reset(&c->law_state); /* the disturbance observer learns from this motion on */
    wt_ctl_set_reason(c, WT_R_NONE, -1, 0.0f);
    wt_ctl_set_phase(c, WT_PH_APPROACH);
}

void wt_ctl_handle_command(wt_ctl *c, const hal_command *cmd)
{
    switch (cmd->kind) {
    case HAL_CMD_HEARTBEAT: return;
    case HAL_CMD_ENABLE:
        if (c->state == WT_CTL_DISABLED && c->have_sensor) {
            wt_ctl_go_rest_state(c, WT_CTL_READY);
            wt_ctl_enc_reset(c);
            /* cycle-time statistics since enable */
            wt_p2_init(&c->p99, 0.99f);
            c->st.exec_max_us = 0.0f;
            return;
        }
        if (c->state == WT_CTL_READY) return;
        break;
    case HAL_CMD_DISABLE:
        if (c->state == WT_CTL_READY || c->state == WT_CTL_DISABLED) {
            wt_ctl_go_rest_state(c, WT_CTL_DISABLED);
            return;
        }
        break;
    case HAL_CMD_START:
        if (c->state == WT_CTL_READY && cmd->job) {
            start_job(c, cmd->job);
            return;
        }
        break;
    case HAL_CMD_STOP:
        if (c->state == WT_CTL_TRACKING) {
            wt_ctl_abort(c, WT_R_STOP_CMD, -1, 0.0f);
            return;
        }
        if (c->state == WT_CTL_STOPPING || c->state == WT_CTL_QUICK_STOP) return;
        break;
    case HAL_CMD_QUICK_STOP:
        if (c->state == WT_CTL_TRACKING || c->state == WT_CTL_STOPPING) {
            wt_ctl_set_reason(c, WT_R_QUICK_STOP_CMD, -1, 0.0f);
            wt_ctl_enter_quick_stop(c, 0);
            return;
        }
        if (c->state == WT_CTL_QUICK_STOP) return;
        break;
    case HAL_CMD_CLEAR_FAULT:
        if (c->state == WT_CTL_FAULT) {
            wt_ctl_go_rest_state(c, WT_CTL_DISABLED);
            wt_ctl_set_reason(c, WT_R_NONE, -1, 0.0f);
            c->st.overruns_in_row = 0;
            return;
        }
        if (c->state == WT_CTL_DISABLED) return;
        break;
    case HAL_CMD_NONE: return;
    }
    ++c->st.cmd_rejected;
    /* a refusal is reported, but never in place of a fault's cause */
    if (!wt_ctl_reason_is_fault(c->st.reason)) wt_ctl_set_reason(c, WT_R_REJECTED, -1, (float)cmd->kind);
}
