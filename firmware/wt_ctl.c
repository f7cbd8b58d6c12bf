/* wt_ctl.c — the control cycle and its state machine (wt_ctl.h). */
#include "wt_ctl.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "wt_kin.h"
#include "wt_linalg.h"

#define WT_CTL_MAGIC 0x7743746Cu /* "wCtl" */

/* ------------------------------------------------------------------ names */

const char *wt_ctl_state_str(wt_ctl_state_id s)
{
    switch (s) {
    case WT_CTL_DISABLED: return "disabled";
    case WT_CTL_READY: return "ready";
    case WT_CTL_TRACKING: return "tracking";
    case WT_CTL_STOPPING: return "stopping";
    case WT_CTL_QUICK_STOP: return "quick-stop";
    case WT_CTL_FAULT: return "fault";
    case WT_CTL_STATE_COUNT: break;
    }
    return "unknown";
}

const char *wt_ctl_phase_str(wt_ctl_phase p)
{
    switch (p) {
    case WT_PH_IDLE: return "idle";
    case WT_PH_APPROACH: return "approach";
    case WT_PH_CONTACT: return "contact";
    case WT_PH_ARC_START: return "arc-start";
    case WT_PH_WELD: return "weld";
    case WT_PH_ARC_END: return "arc-end";
    case WT_PH_STOP: return "stop";
    case WT_PH_COUNT: break;
    }
    return "unknown";
}

const char *wt_ctl_reason_str(wt_ctl_reason r)
{
    switch (r) {
    case WT_R_NONE: return "none";
    case WT_R_SENSOR_TIMEOUT: return "sensor watchdog: no valid sensor sample within the timeout";
    case WT_R_HEARTBEAT_TIMEOUT: return "heartbeat watchdog: no supervisor heartbeat within the timeout";
    case WT_R_SENSOR_NONFINITE: return "sensor value is NaN or Inf";
    case WT_R_SENSOR_RANGE: return "sensor value out of range";
    case WT_R_DEADLINE: return "control cycle overran its deadline too many times in a row";
    case WT_R_JOINT_LIMIT: return "joint beyond its position limit";
    case WT_R_VELOCITY_LIMIT: return "joint faster than its velocity limit";
    case WT_R_LAW: return "control law failed";
    case WT_R_HAL: return "HAL operation failed";
    case WT_R_TRACKING_ERROR: return "tracking error above the abort threshold";
    case WT_R_LIMIT_AHEAD: return "the seam needs a joint beyond its limit";
    case WT_R_IK: return "inverse kinematics failed along the seam";
    case WT_R_CONTACT_LOST: return "contact with the workpiece lost";
    case WT_R_NOT_SETTLED: return "the torch did not settle at the seam's start pose";
    case WT_R_STOP_CMD: return "stop commanded";
    case WT_R_QUICK_STOP_CMD: return "quick stop commanded";
    case WT_R_BAD_JOB: return "start refused: invalid job";
    case WT_R_UNREACHABLE: return "start refused: the seam's start pose is unreachable";
    case WT_R_REJECTED: return "command not allowed in this state";
    case WT_R_COUNT: break;
    }
    return "unknown";
}

int wt_ctl_reason_is_fault(wt_ctl_reason r)
{
    return r >= WT_R_SENSOR_TIMEOUT && r <= WT_R_HAL;
}

/* ------------------------------------------------------------------ config */

void wt_ctl_default_cfg(wt_ctl_cfg *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->period_s = 1e-3f;
    wt_law_params_default(&cfg->law);
    cfg->law.coulomb_ref = 1; /* friction feed-forward from the reference rate (wt_law.h) */
    cfg->law.band_ref_frac = 1e-4f;
    cfg->obs_bw_hz = 60.0f;
    cfg->ik_iter = 4;
    cfg->ik_every = 1;
    cfg->err_abort_m = 2e-3f;
    cfg->err_abort_rad = 0.05f;
    cfg->sensor_timeout_s = 0.02f;
    cfg->heartbeat_timeout_s = 0.0f;
    cfg->deadline_s = 1e-3f;
    cfg->deadline_n = 10;
    cfg->status_every = 20;
    cfg->approach_vel_frac = 0.3f;
    cfg->approach_acc_per_s = 2.0f;
    cfg->arc_start_s = 0.2f;
    cfg->arc_end_s = 0.2f;
    cfg->start_tol_m = 2.5e-4f;
    cfg->start_tol_rad = 1e-3f;
    cfg->settle_timeout_s = 3.0f;
    cfg->quick_stop_per_s = 6.0f; /* from vel_max to rest in 1.5/6 = 0.25 s */
    cfg->settle_s = 0.5f;
    cfg->limit_margin_rad = 0.02f;
    cfg->limit_margin_m = 2e-3f;
    cfg->current_max_A = 50.0f;
    cfg->force_max_N = 2000.0f;
    cfg->contact_N = 2.0f;
    cfg->contact_lost_s = 0.25f;
}

static int finite(float x) { return isfinite(x); }

static int cfg_ok(const wt_ctl_cfg *c)
{
    return finite(c->period_s) && c->period_s > 0.0f && c->period_s <= 0.01f && c->obs_bw_hz > 0.0f &&
           c->obs_bw_hz * c->period_s < 0.5f && c->ik_iter >= 1 && c->ik_iter <= 20 && c->ik_every >= 1 && c->err_abort_m > 0.0f &&
           c->err_abort_rad > 0.0f && c->sensor_timeout_s > 0.0f && c->heartbeat_timeout_s >= 0.0f &&
           c->deadline_s > 0.0f && c->deadline_n >= 1 && c->status_every >= 1 && c->approach_vel_frac > 0.0f &&
           c->approach_vel_frac <= 1.0f && c->approach_acc_per_s > 0.0f && c->arc_start_s >= 0.0f &&
           c->arc_end_s >= 0.0f && c->start_tol_m > 0.0f && c->start_tol_rad > 0.0f && c->settle_timeout_s > 0.0f &&
           c->quick_stop_per_s > 0.0f && c->settle_s > 0.0f && c->limit_margin_rad >= 0.0f &&
           c->limit_margin_m >= 0.0f && c->current_max_A > 0.0f && c->force_max_N > 0.0f && c->contact_N > 0.0f &&
           c->contact_lost_s > 0.0f;
}

wt_status wt_ctl_init(wt_ctl *c, const wt_robot *r, const wt_ctl_cfg *cfg)
{
    if (!c || !r || !cfg) return WT_E_ARG;
    memset(c, 0, sizeof *c);
    if (!cfg_ok(cfg)) return WT_E_ARG;
    if (wt_robot_validate(r, NULL) != WT_OK) return WT_E_ARG;
    for (int i = 0; i < r->n; ++i)
        if (!(fabsf(r->j[i].motor.gear) > 0.0f) || !(r->j[i].motor.encoder_cpr > 0.0f)) return WT_E_ARG;
    c->cfg = *cfg;
    c->robot = r;
    wt_law_params p = cfg->law;
    p.mode = WT_LAW_CARTESIAN;
    if (wt_law_cfg_init(&c->law_cart, r, &p) != WT_OK) return WT_E_ARG;
    p.mode = WT_LAW_JOINT;
    if (wt_law_cfg_init(&c->law_joint, r, &p) != WT_OK) return WT_E_ARG;
    wt_ik_tracking_config(&c->ik_track, cfg->ik_iter);
    wt_ik_default_config(&c->ik_start);
    wt_ik_tracking_config(&c->ik_verify, 50); /* START from the host's start solution */
    wt_law_state_init(&c->law_state);
    c->obs_cfg.bandwidth_hz = cfg->obs_bw_hz;
    wt_obs_reset(&c->obs);
    wt_p2_init(&c->p99, 0.99f);
    c->state = WT_CTL_DISABLED;
    c->phase = WT_PH_IDLE;
    c->st.n = r->n;
    c->st.reason_joint = -1;
    c->out.n = r->n;
    c->out.brake = (uint8_t)((1u << r->n) - 1u);
    c->magic = WT_CTL_MAGIC;
    return WT_OK;
}

const wt_ctl_status *wt_ctl_get_status(const wt_ctl *c) { return &c->st; }
const wt_ctl_telemetry *wt_ctl_get_telemetry(const wt_ctl *c) { return &c->tm; }

wt_status wt_ctl_check_job(const wt_ctl *c, const wt_job *job)
{
    if (!c || c->magic != WT_CTL_MAGIC || !job || !job->seam) return WT_E_ARG;
    if (!job->seam->ready) return WT_E_ARG;
    const wt_travel_limits_f32 *l = &job->travel;
    if (!(finite(l->v_m_s) && l->v_m_s > 0.0f && finite(l->a_m_s2) && l->a_m_s2 > 0.0f && finite(l->j_m_s3) &&
          l->j_m_s3 > 0.0f))
        return WT_E_ARG;
    if (!(finite(job->overlap_m) && job->overlap_m >= 0.0f)) return WT_E_ARG;
    if (job->overlap_m > 0.0f && !wt_seam_is_closed_f32(job->seam)) return WT_E_ARG;
    if (wt_torch_check_f32(&job->torch) != WT_OK) return WT_E_ARG;
    if (job->has_q_start) {
        for (int j = 0; j < c->robot->n; ++j)
            if (!finite(job->q_start[j])) return WT_E_ARG;
        if (!wt_robot_within_limits(c->robot, job->q_start)) return WT_E_ARG;
    }
    if (wt_weave_check_f32(&job->weave) != WT_OK) return WT_E_ARG;
    if (job->force_mode) {
        const wt_robot *r = c->robot;
        if (r->n != 2 || r->j[0].type != WT_JOINT_PRISMATIC || r->j[1].type != WT_JOINT_PRISMATIC) return WT_E_ARG;
        if (job->seam->def.kind != WT_SEAM_CURVE) return WT_E_ARG;
        /* the edge is evaluated in the world x–y plane: the workpiece may be
         * turned about z only */
        if (!(fabsf(job->seam->Rw[8] - 1.0f) < 1e-5f)) return WT_E_ARG;
        if (!(finite(job->standoff_m) && job->standoff_m > 0.0f)) return WT_E_ARG;
        if (!(finite(job->clearance_m) && job->clearance_m >= job->standoff_m)) return WT_E_ARG;
        wt_contact_cfg tmp;
        if (wt_contact_cfg_init(&tmp, r, &job->contact) != WT_OK) return WT_E_ARG;
    }
    return WT_OK;
}

/* ------------------------------------------------------------- joint moves */

/* Quintic from (q0, v0, a0) at t0 to (q1, 0, 0) at t0 + T, per joint. */
static void jmove_plan(wt_ctl_jmove *m, int n, float t0, float T, const float q0[], const float v0[],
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

static void jmove_eval(const wt_ctl_jmove *m, int n, float t, float q[], float qd[], float qdd[])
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
static float approach_time(const wt_ctl *c, const float q0[], const float q1[])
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
    jmove_plan(&c->jmove, n, t0, T, q, qd, qdd, q1);
}

/* ------------------------------------------------------------- transitions */

static void set_reason(wt_ctl *c, wt_ctl_reason r, int joint, float value)
{
    c->st.reason = r;
    c->st.reason_joint = (int8_t)joint;
    c->st.reason_value = value;
}

static void set_phase(wt_ctl *c, wt_ctl_phase p)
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

/* End of a motion: hold the final reference until the arm is at rest (or
 * for at most settle_s), then the rest state with brakes. Returns 1 when the
 * motion has ended. */
static int end_motion(wt_ctl *c, float t_done_s, wt_ctl_state_id rest)
{
    if (!at_rest(c) && c->t_s - t_done_s < c->cfg.settle_s) return 0;
    c->state = rest;
    set_phase(c, WT_PH_IDLE);
    c->sd_m_s = 0.0f;
    c->sdd_m_s2 = 0.0f;
    c->fault_after_stop = 0;
    return 1;
}

static void go_rest_state(wt_ctl *c, wt_ctl_state_id s)
{
    c->state = s;
    set_phase(c, WT_PH_IDLE);
    c->sd_m_s = 0.0f;
    c->sdd_m_s2 = 0.0f;
}

/* The current joint-space desired state (for bumpless stops). */
static void desired_joint_state(const wt_ctl *c, float q[], float qd[], float qdd[])
{
    const int n = c->robot->n;
    if (c->phase == WT_PH_APPROACH || (c->phase == WT_PH_STOP && !c->stop_on_seam)) {
        jmove_eval(&c->jmove, n, c->t_s, q, qd, qdd);
        return;
    }
    for (int j = 0; j < n; ++j) {
        q[j] = c->q[j];
        qd[j] = c->qd[j];
        qdd[j] = c->qdd_cmd[j];
    }
}

/* QUICK_STOP: the fastest safe stop in joint space from where the arm is. */
static void enter_quick_stop(wt_ctl *c, int for_fault)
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
    set_phase(c, WT_PH_STOP);
    jmove_to_rest(c, c->t_s, c->cfg.quick_stop_per_s, q, qd, qdd);
}

static int moving(const wt_ctl *c)
{
    return c->state == WT_CTL_TRACKING || c->state == WT_CTL_STOPPING || c->state == WT_CTL_QUICK_STOP;
}

/* A fault: latches FAULT; if the arm moves and its sensors are still to be
 * trusted, it is first brought to rest (QUICK_STOP). */
static void fault(wt_ctl *c, wt_ctl_reason r, int joint, float value, int sensors_ok)
{
    if (c->state == WT_CTL_FAULT) return;
    /* the first fault's cause is the one reported (a later one, e.g. from
     * the stop it triggered, does not overwrite it) */
    if (!(c->state == WT_CTL_QUICK_STOP && c->fault_after_stop)) set_reason(c, r, joint, value);
    if (moving(c) && sensors_ok) {
        if (c->state != WT_CTL_QUICK_STOP) enter_quick_stop(c, 1);
        c->fault_after_stop = 1;
        return;
    }
    go_rest_state(c, WT_CTL_FAULT);
}

/* A joint-space stop from the current desired state (bumpless), at the
 * approach's deceleration. */
static void stop_in_joint_space(wt_ctl *c)
{
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], qdd[WT_MAX_JOINTS];
    desired_joint_state(c, q, qd, qdd);
    c->stop_on_seam = 0;
    jmove_to_rest(c, c->t_s, c->cfg.approach_acc_per_s, q, qd, qdd);
    set_phase(c, WT_PH_STOP);
}

/* STOPPING: a controlled stop — along the seam during the weld (the arc
 * goes off at once), in joint space otherwise or if the seam stop cannot be
 * planned. */
static void abort_weld(wt_ctl *c, wt_ctl_reason r, int joint, float value)
{
    if (c->state != WT_CTL_TRACKING) return;
    set_reason(c, r, joint, value);
    c->state = WT_CTL_STOPPING;
    if ((c->phase == WT_PH_WELD || c->phase == WT_PH_ARC_START || c->phase == WT_PH_ARC_END) && !c->job.force_mode) {
        const float t_w = c->t_s - c->t_weld_s;
        const int welding = c->phase == WT_PH_WELD;
        const float v = welding && c->sd_m_s > 0.0f ? c->sd_m_s : 0.0f;
        if (wt_travel_stop_plan_f32(&c->stop, &c->job.travel, t_w, c->s_m, v, welding ? c->sdd_m_s2 : 0.0f) == WT_OK) {
            c->stop_on_seam = 1;
            set_phase(c, WT_PH_STOP);
            return;
        }
    }
    stop_in_joint_space(c);
}

/* ------------------------------------------------------------------ START */

/* The torch pose at arc length s at rest. */
static wt_status seam_pose(const wt_job *job, float s, wt_torch_target_f32 *tg, wt_seam_point_f32 *pt_out)
{
    wt_seam_point_f32 pt;
    wt_status st = wt_seam_eval_f32(job->seam, s, &pt);
    if (st != WT_OK) return st;
    if (pt_out) *pt_out = pt;
    return wt_torch_target_at_f32(&pt, &job->torch, 0.0f, 0.0f, NULL, tg);
}

/* Force mode: the edge's outward normal at a world point (x, y) of the
 * workpiece plane, from the curve surface of the seam. */
static wt_status edge_eval(const wt_seam_f32 *sm, float x_m, float y_m, float *f, float g[2], float H[3])
{
    /* world -> workpiece: x_w = Rw x_p + pw, so x_p = Rwᵀ (x_w − pw). The
     * plate is the workpiece z = 0 plane; its world z is pw[2] for the
     * identity-tilt placements force mode accepts. */
    const float *R = sm->Rw, *p = sm->pw;
    const float d[3] = { x_m - p[0], y_m - p[1], 0.0f };
    const float xp[3] = { R[0] * d[0] + R[3] * d[1] + R[6] * d[2], R[1] * d[0] + R[4] * d[1] + R[7] * d[2],
                          0.0f };
    float fv, gp[3], Hp[9];
    const wt_status st = wt_surface_eval_f32(&sm->def.u.curve.shape, xp, &fv, gp, Hp);
    if (st != WT_OK) return st;
    /* rotate back (rotation about z only: the 2×2 block) */
    const float gx = R[0] * gp[0] + R[1] * gp[1], gy = R[3] * gp[0] + R[4] * gp[1];
    /* H_w = R2 H_p R2ᵀ */
    const float a = R[0], b = R[1], cc = R[3], dd = R[4];
    const float h00 = Hp[0], h01 = Hp[1], h11 = Hp[4];
    const float t00 = a * h00 + b * h01, t01 = a * h01 + b * h11;
    const float t10 = cc * h00 + dd * h01, t11 = cc * h01 + dd * h11;
    *f = fv;
    g[0] = gx;
    g[1] = gy;
    H[0] = t00 * a + t01 * b;
    H[1] = t00 * cc + t01 * dd;
    H[2] = t10 * cc + t11 * dd;
    return WT_OK;
}

static wt_status curve_cb(void *ctx, float x_m, float y_m, float *f, float grad[2], float hess[3])
{
    return edge_eval((const wt_seam_f32 *)ctx, x_m, y_m, f, grad, hess);
}

static void start_job(wt_ctl *c, const wt_job *job)
{
    const wt_robot *r = c->robot;
    const int n = r->n;
    /* the motion's clock starts at 0 here: float seconds keep 0.1 ms
     * resolution for a 30 min weld however long the controller has been up */
    c->tstart_ns = c->now_ns;
    c->t_s = 0.0f;
    if (wt_ctl_check_job(c, job) != WT_OK) {
        set_reason(c, WT_R_BAD_JOB, -1, 0.0f);
        ++c->st.cmd_rejected;
        return;
    }
    wt_travel_f32 tr;
    if (!job->force_mode && (wt_travel_plan_seam_f32(&tr, &job->travel, job->seam, job->overlap_m) != WT_OK ||
                             wt_travel_set_scale_f32(&tr, &job->scale) != WT_OK)) {
        set_reason(c, WT_R_BAD_JOB, -1, 0.0f);
        ++c->st.cmd_rejected;
        return;
    }
    /* the start pose: the torch at s = 0, or (force mode) the standoff point */
    wt_torch_target_f32 tg;
    wt_seam_point_f32 pt;
    if (seam_pose(job, 0.0f, &tg, &pt) != WT_OK) {
        set_reason(c, WT_R_BAD_JOB, -1, 0.0f);
        ++c->st.cmd_rejected;
        return;
    }
    float Tstart[16];
    memcpy(Tstart, tg.T, sizeof Tstart);
    if (job->force_mode) {
        float f, g[2], H[3];
        if (edge_eval(job->seam, pt.p_m[0], pt.p_m[1], &f, g, H) != WT_OK) {
            set_reason(c, WT_R_BAD_JOB, -1, 0.0f);
            ++c->st.cmd_rejected;
            return;
        }
        const float gn = sqrtf(g[0] * g[0] + g[1] * g[1]);
        if (!(gn > 0.0f)) {
            set_reason(c, WT_R_BAD_JOB, -1, 0.0f);
            ++c->st.cmd_rejected;
            return;
        }
        Tstart[3] = pt.p_m[0] + job->standoff_m * g[0] / gn;
        Tstart[7] = pt.p_m[1] + job->standoff_m * g[1] / gn;
    }
    wt_ik_result res;
    /* from the host's solution at the seam start, a few warm iterations;
     * otherwise a cold solve (bounded, but long: ~500 iterations) */
    const wt_ik_config *ikc = job->has_q_start ? &c->ik_verify : &c->ik_start;
    const float *seed = job->has_q_start ? job->q_start : c->q;
    const wt_status ist = wt_ik_solve_f32(r, ikc, Tstart, seed, &res, NULL, 0);
    if (ist != WT_OK) {
        set_reason(c, WT_R_UNREACHABLE, -1, res.err_pos_m);
        ++c->st.cmd_rejected;
        return;
    }
    /* force mode: two legs, to the clearance point out along the normal,
     * then in to the standoff (the tool meets the edge head-on) */
    float q_goal[WT_MAX_JOINTS];
    memcpy(q_goal, res.q, sizeof q_goal);
    c->approach_legs = 1;
    if (job->force_mode) {
        float Tc[16];
        memcpy(Tc, Tstart, sizeof Tc);
        const float k = job->clearance_m / job->standoff_m;
        Tc[3] = pt.p_m[0] + k * (Tstart[3] - pt.p_m[0]);
        Tc[7] = pt.p_m[1] + k * (Tstart[7] - pt.p_m[1]);
        wt_ik_result rc;
        if (wt_ik_solve_f32(r, ikc, Tc, res.q, &rc, NULL, 0) != WT_OK) {
            set_reason(c, WT_R_UNREACHABLE, -1, rc.err_pos_m);
            ++c->st.cmd_rejected;
            return;
        }
        memcpy(c->q_next, res.q, sizeof c->q_next);
        memcpy(q_goal, rc.q, sizeof q_goal);
        c->approach_legs = 2;
    }
    if (job->force_mode) {
        if (!(c->last.flags & HAL_SENS_FORCE) || wt_contact_cfg_init(&c->contact, r, &job->contact) != WT_OK) {
            /* force mode without a force sensor would press blindly */
            set_reason(c, WT_R_BAD_JOB, -1, 0.0f);
            ++c->st.cmd_rejected;
            return;
        }
        wt_contact_state_init(&c->contact_state);
        c->contact_dist_m = 0.0f;
        c->contact_lost_s = 0.0f;
    } else {
        c->travel = tr;
    }
    c->job = *job;
    c->start_tg = tg; /* held during ARC_START, the line in to the edge in CONTACT */
    c->start_pt = pt;
    memcpy(c->q_ik, res.q, sizeof c->q_ik);
    wt_ik_path_start(&c->ikp, n, res.q);
    /* bumpless: the move starts at the measured pose, at rest */
    jmove_plan(&c->jmove, n, c->t_s, approach_time(c, c->q, q_goal), c->q, NULL, NULL, q_goal);
    c->s_m = 0.0f;
    c->sd_m_s = 0.0f;
    c->sdd_m_s2 = 0.0f;
    c->st.length_m = job->force_mode ? wt_seam_length_f32(job->seam) : tr.length_m;
    c->state = WT_CTL_TRACKING;
    wt_law_dob_reset(&c->law_state); /* the disturbance observer learns from this motion on */
    set_reason(c, WT_R_NONE, -1, 0.0f);
    set_phase(c, WT_PH_APPROACH);
}

/* ---------------------------------------------------------------- commands */

static void handle_command(wt_ctl *c, const hal_command *cmd)
{
    switch (cmd->kind) {
    case HAL_CMD_HEARTBEAT: return;
    case HAL_CMD_ENABLE:
        if (c->state == WT_CTL_DISABLED && c->have_sensor) {
            go_rest_state(c, WT_CTL_READY);
            /* cycle-time statistics since enable */
            wt_p2_init(&c->p99, 0.99f);
            c->st.exec_max_us = 0.0f;
            return;
        }
        if (c->state == WT_CTL_READY) return;
        break;
    case HAL_CMD_DISABLE:
        if (c->state == WT_CTL_READY || c->state == WT_CTL_DISABLED) {
            go_rest_state(c, WT_CTL_DISABLED);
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
            abort_weld(c, WT_R_STOP_CMD, -1, 0.0f);
            return;
        }
        if (c->state == WT_CTL_STOPPING || c->state == WT_CTL_QUICK_STOP) return;
        break;
    case HAL_CMD_QUICK_STOP:
        if (c->state == WT_CTL_TRACKING || c->state == WT_CTL_STOPPING) {
            set_reason(c, WT_R_QUICK_STOP_CMD, -1, 0.0f);
            enter_quick_stop(c, 0);
            return;
        }
        if (c->state == WT_CTL_QUICK_STOP) return;
        break;
    case HAL_CMD_CLEAR_FAULT:
        if (c->state == WT_CTL_FAULT) {
            go_rest_state(c, WT_CTL_DISABLED);
            set_reason(c, WT_R_NONE, -1, 0.0f);
            c->st.overruns_in_row = 0;
            return;
        }
        if (c->state == WT_CTL_DISABLED) return;
        break;
    case HAL_CMD_NONE: return;
    }
    ++c->st.cmd_rejected;
    /* a refusal is reported, but never in place of a fault's cause */
    if (!wt_ctl_reason_is_fault(c->st.reason)) set_reason(c, WT_R_REJECTED, -1, (float)cmd->kind);
}

/* ------------------------------------------------------------------ sensors */

/* 0: sample valid; else the reason (and *joint). */
static wt_ctl_reason check_sample(const wt_ctl *c, const hal_sensors *s, float q[], int *joint, float *value)
{
    const wt_robot *r = c->robot;
    *joint = -1;
    *value = 0.0f;
    if (s->n != r->n) return WT_R_SENSOR_RANGE;
    for (int j = 0; j < r->n; ++j) {
        if (wt_enc_to_q_f32(r, j, s->enc_counts[j], &q[j]) != WT_OK || !finite(q[j])) {
            *joint = j;
            return WT_R_SENSOR_NONFINITE;
        }
        const float span = r->j[j].q_max - r->j[j].q_min;
        /* far outside the range: the encoder, not the arm, is wrong */
        if (q[j] < r->j[j].q_min - span || q[j] > r->j[j].q_max + span) {
            *joint = j;
            *value = q[j];
            return WT_R_SENSOR_RANGE;
        }
        if (s->flags & HAL_SENS_CURRENT) {
            if (!finite(s->current_A[j])) {
                *joint = j;
                return WT_R_SENSOR_NONFINITE;
            }
            if (fabsf(s->current_A[j]) > c->cfg.current_max_A) {
                *joint = j;
                *value = s->current_A[j];
                return WT_R_SENSOR_RANGE;
            }
        }
    }
    if (s->flags & HAL_SENS_FORCE) {
        for (int k = 0; k < 3; ++k)
            if (!finite(s->force_N[k])) return WT_R_SENSOR_NONFINITE;
        const float fn = wt_norm3_f32(s->force_N);
        if (fn > c->cfg.force_max_N) {
            *value = fn;
            return WT_R_SENSOR_RANGE;
        }
    }
    return WT_R_NONE;
}

/* ------------------------------------------------------------ the setpoint */

/* Cartesian reference from a torch target. */
static void cart_ref_from(const wt_torch_target_f32 *tg, wt_law_ref *ref)
{
    for (int k = 0; k < 3; ++k) {
        ref->cart.p_m[k] = tg->T[4 * k + 3];
        ref->cart.v_m_s[k] = tg->v[k];
        ref->cart.a_m_s2[k] = tg->a[k];
        ref->cart.w_rad_s[k] = tg->w[k];
        ref->cart.wd_rad_s2[k] = tg->dw[k];
        for (int l = 0; l < 3; ++l) ref->cart.R[3 * k + l] = tg->T[4 * k + l];
    }
}

/* The seam target at travel state (s, ṡ, s̈), weld time t_w. */
static wt_status seam_target(wt_ctl *c, float t_w, float s, float sd, float sdd, wt_torch_target_f32 *tg)
{
    wt_seam_point_f32 pt;
    wt_status st = wt_seam_eval_f32(c->job.seam, s, &pt);
    if (st != WT_OK) return st;
    wt_weave_offset_f32 off;
    const wt_weave_offset_f32 *w = NULL;
    if (c->job.weave.shape != WT_WEAVE_NONE) {
        st = wt_weave_eval_f32(&c->job.weave, t_w, s, sd, sdd, c->travel.length_m, &off);
        if (st != WT_OK) return st;
        w = &off;
    }
    return wt_torch_target_at_f32(&pt, &c->job.torch, sd, sdd, w, tg);
}

/* IK along the seam: the paper's predictor (corrected eq. 19) then a bounded
 * solve; limit and failure checks. The path is restarted from the last
 * solution when a point fails (the predictor needs two good points). */
static void track_ik(wt_ctl *c, const float T[16])
{
    wt_ik_result res;
    float q_pred[WT_MAX_JOINTS];
    if (c->st.cycles % c->cfg.ik_every != 0) {
        c->st.ik_iter_last = 0;
        return;
    }
    const float dt = c->cfg.period_s * (float)c->cfg.ik_every;
    wt_status st = wt_ik_path_step(&c->ikp, c->robot, &c->ik_track, dt, T, q_pred, &res, NULL, 0);
    if (st == WT_E_ARG || st == WT_E_NONFINITE || st == WT_E_RANGE) { /* res not written */
        ++c->st.ik_fail;
        c->st.ik_iter_last = 0;
        abort_weld(c, WT_R_IK, -1, (float)st);
        return;
    }
    c->st.ik_iter_last = res.iterations;
    if (res.iterations > c->st.ik_iter_max) c->st.ik_iter_max = res.iterations;
    memcpy(c->q_ik, res.q, sizeof c->q_ik);
    if (st == WT_OK) return;
    /* not converged within the cycle's cap: keep the best point as the new
     * path start, so the predictor does not extrapolate from stale points */
    wt_ik_path_start(&c->ikp, c->robot->n, res.q);
    if (st == WT_E_MAXITER) return;
    ++c->st.ik_fail;
    if (res.err_pos_m < 0.25f * c->cfg.err_abort_m) return; /* a stall well inside the tolerance */
    if (st == WT_E_LIMIT) {
        int jl = -1;
        for (int j = 0; j < c->robot->n; ++j)
            if (res.at_limit & (1u << j)) jl = j;
        abort_weld(c, WT_R_LIMIT_AHEAD, jl, res.err_pos_m);
    } else {
        abort_weld(c, WT_R_IK, -1, (float)st);
    }
}

/* End of the seam: the arc goes off, the end pose is held (computed once,
 * here): the last seam pose at rest, or in force mode (or if the seam
 * cannot be evaluated) the joints where they are. */
static void enter_arc_end(wt_ctl *c)
{
    c->end_hold_joint = (uint8_t)c->job.force_mode;
    if (!c->job.force_mode && seam_target(c, c->t_s - c->t_weld_s, c->s_m, 0.0f, 0.0f, &c->end_tg) != WT_OK)
        c->end_hold_joint = 1;
    if (c->end_hold_joint) memcpy(c->q_hold, c->q, sizeof c->q_hold);
    set_phase(c, WT_PH_ARC_END);
}

/* --------------------------------------------------------------- the cycle */

static void zero_outputs(wt_ctl *c)
{
    for (int j = 0; j < WT_MAX_JOINTS; ++j) c->out.u_V[j] = 0.0f;
    c->out.brake = (uint8_t)((1u << c->robot->n) - 1u);
    c->out.arc_on = 0;
}

/* ns -> s in float, without double arithmetic (soft-float double costs
 * ~100 instructions an operation on the M4F): float has 24 bits, which for
 * the differences taken here (since init or START, a watchdog age) is
 * 0.1 ms at 30 min. */
static float ns_to_s(uint64_t dns) { return (float)dns * 1e-9f; }

/* Run the law for the current state and phase; fills out.u_V and the
 * telemetry's setpoint fields. */
static void run_motion(wt_ctl *c)
{
    const wt_robot *r = c->robot;
    const int n = r->n;
    const float T = c->cfg.period_s;
    wt_law_ref ref;
    memset(&ref, 0, sizeof ref);
    wt_law_out lo;
    const wt_law_cfg *law = &c->law_cart;
    uint8_t arc = 0;
    int have_cart = 0;
    float speed_set = 0.0f;
    c->st.ik_iter_last = 0;

    switch (c->phase) {
    case WT_PH_APPROACH: {
        law = &c->law_joint;
        jmove_eval(&c->jmove, n, c->t_s, ref.q, ref.qd, ref.qdd);
        if (c->t_s - c->jmove.t0_s >= c->jmove.T_s && c->approach_legs > 1) {
            --c->approach_legs;
            jmove_plan(&c->jmove, n, c->t_s, approach_time(c, ref.q, c->q_next), ref.q, NULL, NULL, c->q_next);
        } else if (c->t_s - c->jmove.t0_s >= c->jmove.T_s) {
            memcpy(c->q_hold, ref.q, sizeof c->q_hold);
            if (c->job.force_mode) {
                set_phase(c, WT_PH_CONTACT);
            } else {
                set_phase(c, WT_PH_ARC_START);
                c->t_settled_s = -1.0f;
                c->t_weld_s = c->t_s; /* a stop from here plans on this clock */
            }
        }
        break;
    }
    case WT_PH_CONTACT: {
        /* close in on the edge along its normal at v_pr/2 until contact */
        wt_torch_target_f32 tg = c->start_tg;
        const wt_seam_point_f32 pt = c->start_pt;
        float f, g[2], H[3];
        (void)edge_eval(c->job.seam, pt.p_m[0], pt.p_m[1], &f, g, H);
        const float gn = sqrtf(g[0] * g[0] + g[1] * g[1]);
        const float nx = g[0] / gn, ny = g[1] / gn;
        const float vin = 0.5f * c->job.contact.v_pr_m_s > 1e-3f ? 0.5f * c->job.contact.v_pr_m_s : 1e-3f;
        const float t = c->t_s - c->t_phase_s;
        float d = c->job.standoff_m - vin * t; /* distance of the target from the edge */
        if (d < -c->job.standoff_m) d = -c->job.standoff_m;
        tg.T[3] = pt.p_m[0] + d * nx;
        tg.T[7] = pt.p_m[1] + d * ny;
        tg.v[0] = d > -c->job.standoff_m ? -vin * nx : 0.0f;
        tg.v[1] = d > -c->job.standoff_m ? -vin * ny : 0.0f;
        tg.v[2] = 0.0f;
        for (int k = 0; k < 3; ++k) { tg.a[k] = 0.0f; tg.w[k] = 0.0f; tg.dw[k] = 0.0f; }
        cart_ref_from(&tg, &ref);
        have_cart = 1;
        if (c->st.force_N > c->cfg.contact_N) {
            set_phase(c, WT_PH_WELD);
            c->t_weld_s = c->t_s;
            wt_contact_state_init(&c->contact_state);
        } else if (d <= -c->job.standoff_m && c->t_s - c->t_phase_s > 4.0f * c->job.standoff_m / vin) {
            abort_weld(c, WT_R_CONTACT_LOST, -1, c->st.force_N);
        }
        break;
    }
    case WT_PH_ARC_START: {
        /* hold the start pose; arc on once the torch has settled there,
         * then the dwell (the errors are those of the previous cycle) */
        if (c->job.force_mode) break;
        cart_ref_from(&c->start_tg, &ref);
        have_cart = 1;
        if (c->t_settled_s < 0.0f) {
            /* the errors are those of the previous cycle: it must have been
             * a Cartesian cycle of this phase (the first one ran the
             * approach's joint law, which reports no orientation error) */
            const int ok = c->phase_cycles >= 2 && c->st.err_pos_m <= c->cfg.start_tol_m &&
                           (r->task_dim != 6 || c->st.err_rot_rad <= c->cfg.start_tol_rad);
            if (ok) c->t_settled_s = c->t_s;
            else if (c->t_s - c->t_phase_s > c->cfg.settle_timeout_s)
                abort_weld(c, WT_R_NOT_SETTLED, -1, c->st.err_pos_m);
        }
        if (c->t_settled_s >= 0.0f) {
            arc = 1;
            if (c->t_s - c->t_settled_s >= c->cfg.arc_start_s) {
                set_phase(c, WT_PH_WELD);
                c->t_weld_s = c->t_s;
            }
        }
        break;
    }
    case WT_PH_WELD: {
        arc = 1;
        if (c->job.force_mode) break; /* the contact law below */
        wt_travel_state_f32 ts;
        const float tw = c->t_s - c->t_weld_s;
        wt_travel_eval_f32(&c->travel, tw, &ts);
        c->s_m = ts.s_m;
        c->sd_m_s = ts.sd_m_s;
        c->sdd_m_s2 = ts.sdd_m_s2;
        speed_set = ts.sd_m_s;
        wt_torch_target_f32 tg;
        const wt_status st = seam_target(c, tw, ts.s_m, ts.sd_m_s, ts.sdd_m_s2, &tg);
        if (st != WT_OK) {
            /* no seam reference: stop in joint space from here */
            set_reason(c, WT_R_IK, -1, (float)st);
            c->state = WT_CTL_STOPPING;
            stop_in_joint_space(c);
            law = &c->law_joint;
            jmove_eval(&c->jmove, n, c->t_s, ref.q, ref.qd, ref.qdd);
            break;
        }
        cart_ref_from(&tg, &ref);
        have_cart = 1;
        track_ik(c, tg.T);
        if (ts.done && c->state == WT_CTL_TRACKING) enter_arc_end(c);
        break;
    }
    case WT_PH_ARC_END: {
        /* hold the end: the last seam pose (computed once, on entry), or in
         * force mode the joint pose where the weld ended */
        if (c->end_hold_joint) {
            law = &c->law_joint;
            for (int j = 0; j < n; ++j) ref.q[j] = c->q_hold[j];
        } else {
            cart_ref_from(&c->end_tg, &ref);
            have_cart = 1;
        }
        if (c->t_s - c->t_phase_s >= c->cfg.arc_end_s && end_motion(c, c->t_phase_s + c->cfg.arc_end_s, WT_CTL_READY))
            return;
        break;
    }
    case WT_PH_STOP: {
        if (c->stop_on_seam) {
            wt_travel_state_f32 ts;
            const float tw = c->t_s - c->t_weld_s;
            wt_travel_stop_eval_f32(&c->stop, tw, &ts);
            c->s_m = ts.s_m;
            c->sd_m_s = ts.sd_m_s;
            c->sdd_m_s2 = ts.sdd_m_s2;
            speed_set = ts.sd_m_s;
            wt_torch_target_f32 tg;
            if (seam_target(c, tw, ts.s_m, ts.sd_m_s, ts.sdd_m_s2, &tg) != WT_OK) {
                /* cannot follow the seam any more: stop in joint space */
                stop_in_joint_space(c);
                law = &c->law_joint;
                jmove_eval(&c->jmove, n, c->t_s, ref.q, ref.qd, ref.qdd);
                break;
            }
            cart_ref_from(&tg, &ref);
            have_cart = 1;
            const float t_end = c->t_weld_s + c->stop.t0_s + c->stop.duration_s;
            if ((ts.done || c->t_s >= t_end) && end_motion(c, t_end, WT_CTL_READY)) return;
        } else {
            law = &c->law_joint;
            jmove_eval(&c->jmove, n, c->t_s, ref.q, ref.qd, ref.qdd);
            const float t_end = c->jmove.t0_s + c->jmove.T_s;
            const wt_ctl_state_id rest = c->fault_after_stop && c->state == WT_CTL_QUICK_STOP ? WT_CTL_FAULT : WT_CTL_READY;
            if (c->t_s >= t_end && end_motion(c, t_end, rest)) return;
        }
        break;
    }
    case WT_PH_IDLE:
    case WT_PH_COUNT:
        return;
    }
    if (!moving(c)) return; /* a transition above ended the motion */

    wt_status ls;
    if (c->job.force_mode && c->phase == WT_PH_WELD) {
        /* the edge at the tool, once: the normal for the measured force's
         * component along it (the law's N), and the residual for the status */
        float f = 0.0f, g[2] = { 0.0f, 0.0f }, H[3], Tq[16];
        float gn = 0.0f, N_meas = 0.0f;
        if (wt_fk_f32(r, c->q, Tq) == WT_OK && edge_eval(c->job.seam, Tq[3], Tq[7], &f, g, H) == WT_OK) {
            gn = sqrtf(g[0] * g[0] + g[1] * g[1]);
            if (gn > 0.0f) N_meas = (c->last.force_N[0] * g[0] + c->last.force_N[1] * g[1]) / gn;
        }
        if (N_meas < 0.0f) N_meas = 0.0f; /* a pull is no contact force */
        wt_contact_out co;
        ls = wt_contact_step_f32(&c->contact, &c->contact_state, curve_cb, (void *)c->job.seam, c->q, c->qd,
                                 N_meas, T, &co);
        if (ls == WT_OK) {
            for (int j = 0; j < n; ++j) {
                c->out.u_V[j] = co.u_V[j];
                c->st.sat_now |= (uint8_t)(co.saturated[j] ? 1u << j : 0u);
                c->qdd_cmd[j] = c->contact_state.qdd_prev[j];
            }
            c->contact_dist_m += co.v_m_s * T;
            c->s_m = c->contact_dist_m;
            speed_set = c->job.contact.v_pr_m_s;
            c->st.force_set_N = c->job.contact.N_pr_N;
            if (c->contact_dist_m >= c->st.length_m + c->job.overlap_m) {
                enter_arc_end(c);
            } else if (c->t_s - c->t_phase_s > 0.2f && c->st.force_N < 0.25f * c->cfg.contact_N) {
                /* the force law pushes back toward the edge; only a loss that
                 * lasts contact_lost_s aborts */
                c->contact_lost_s += T;
                if (c->contact_lost_s > c->cfg.contact_lost_s) abort_weld(c, WT_R_CONTACT_LOST, -1, c->st.force_N);
            } else {
                c->contact_lost_s = 0.0f;
            }
        }
        if (ls == WT_OK && gn > 0.0f) {
            /* on the edge the "desired" point is where the tool is pressed:
             * report the curve residual |f|/|∇f| as the position error */
            c->st.err_pos_m = fabsf(f) / gn;
            for (int k = 0; k < 3; ++k) c->tm.p_m[k] = c->tm.p_des_m[k] = Tq[4 * k + 3];
            c->tm.p_des_m[0] -= f / gn * g[0] / gn;
            c->tm.p_des_m[1] -= f / gn * g[1] / gn;
        }
        if (ls == WT_OK) c->st.speed_m_s = co.v_m_s;
    } else {
        ls = wt_law_step_f32(law, &c->law_state, c->q, c->qd, &ref, T, &lo);
        if (ls == WT_OK) {
            for (int j = 0; j < n; ++j) {
                c->out.u_V[j] = lo.u_V[j];
                c->st.sat_now |= (uint8_t)(lo.saturated[j] ? 1u << j : 0u);
                c->qdd_cmd[j] = lo.qdd_cmd[j];
            }
            if (have_cart) {
                float ep = 0.0f, er = 0.0f, v2 = 0.0f;
                for (int k = 0; k < 3; ++k) {
                    const float e = lo.info.e[k], erk = lo.info.e[k + 3];
                    c->st.err_pos_vec_m[k] = -e;
                    c->st.err_rot_vec_rad[k] = -erk;
                    c->tm.p_des_m[k] = ref.cart.p_m[k];
                    for (int l = 0; l < 3; ++l) c->tm.R_des[3 * k + l] = ref.cart.R[3 * k + l];
                    c->tm.p_m[k] = ref.cart.p_m[k] - e;
                    c->tm.v_des_m_s[k] = ref.cart.v_m_s[k];
                    c->tm.v_m_s[k] = ref.cart.v_m_s[k] - lo.info.ed[k];
                    v2 += c->tm.v_m_s[k] * c->tm.v_m_s[k];
                }
                /* only the tracked rows count as error */
                for (int k = 0; k < r->task_dim; ++k) {
                    const int row = r->task_rows[k];
                    if (row < 3) ep += lo.info.e[row] * lo.info.e[row];
                    else er += lo.info.e[row] * lo.info.e[row];
                }
                c->st.err_pos_m = sqrtf(ep);
                c->st.err_rot_rad = sqrtf(er);
                c->st.speed_m_s = sqrtf(v2);
            } else {
                /* joint-space phases: the TCP from FK of the estimate */
                float Tq[16], Td[16];
                if (wt_fk_f32(r, c->q, Tq) == WT_OK && wt_fk_f32(r, ref.q, Td) == WT_OK) {
                    float ep = 0.0f;
                    for (int k = 0; k < 3; ++k) {
                        c->tm.p_m[k] = Tq[4 * k + 3];
                        c->tm.p_des_m[k] = Td[4 * k + 3];
                        c->tm.v_des_m_s[k] = 0.0f; /* (the TCP's speed is not tracked in joint phases) */
                        for (int l = 0; l < 3; ++l) c->tm.R_des[3 * k + l] = Td[4 * k + l];
                        const float e = Tq[4 * k + 3] - Td[4 * k + 3];
                        c->st.err_pos_vec_m[k] = e;
                        ep += e * e;
                    }
                    c->st.err_pos_m = sqrtf(ep);
                }
                c->st.err_rot_rad = 0.0f;
                c->st.speed_m_s = 0.0f;
            }
        }
    }
    if (ls != WT_OK) {
        fault(c, WT_R_LAW, -1, (float)ls, 0);
        zero_outputs(c);
        return;
    }
    c->st.speed_set_m_s = speed_set;
    ++c->phase_cycles;
    c->out.brake = 0;
    c->out.arc_on = (uint8_t)((c->state == WT_CTL_TRACKING) ? arc : 0);
    /* abort on tracking error: only on the seam, after the approach */
    if (c->state == WT_CTL_TRACKING && (c->phase == WT_PH_WELD || (c->phase == WT_PH_ARC_START && c->t_settled_s >= 0.0f)) &&
        !c->job.force_mode) {
        if (c->st.err_pos_m > c->cfg.err_abort_m)
            abort_weld(c, WT_R_TRACKING_ERROR, -1, c->st.err_pos_m);
        else if (r->task_dim == 6 && c->st.err_rot_rad > c->cfg.err_abort_rad)
            abort_weld(c, WT_R_TRACKING_ERROR, -1, c->st.err_rot_rad);
    }
}

static void publish(wt_ctl *c, const hal_t *hal, int state_changed)
{
    if (hal->ops->publish_telemetry) {
        const int rc = hal->ops->publish_telemetry(hal->ctx, &c->tm);
        if (rc < 0) ++c->st.hal_errors;
    }
    if (hal->ops->publish_status && (state_changed || c->st.cycles % c->cfg.status_every == 0)) {
        const int rc = hal->ops->publish_status(hal->ctx, &c->st);
        if (rc < 0) ++c->st.hal_errors;
        c->st.sat_mask = 0;
    }
}

wt_status wt_ctl_step(wt_ctl *c, const hal_t *hal)
{
    if (!c || c->magic != WT_CTL_MAGIC || !hal || !hal->ops || !hal->ops->now_ns || !hal->ops->read_sensors ||
        !hal->ops->write_outputs || !hal->ops->poll_command)
        return WT_E_ARG;
    const wt_robot *r = c->robot;
    const int n = r->n;
    const float T = c->cfg.period_s;
    const wt_ctl_state_id state0 = c->state;
    const wt_ctl_phase phase0 = c->phase;
    uint64_t perf0 = 0, now = 0;
    const int have_perf = hal->ops->perf_ns && hal->ops->perf_ns(hal->ctx, &perf0) == 0;
    if (hal->ops->now_ns(hal->ctx, &now) < 0) {
        ++c->st.hal_errors;
        now = c->t0_ns + (uint64_t)((double)c->t_s * 1e9) + (uint64_t)((double)T * 1e9);
    }
    uint64_t hb_now = now;
    if (hal->ops->wall_ns && hal->ops->wall_ns(hal->ctx, &hb_now) < 0) hb_now = now;
    if (!c->have_t0) {
        c->t0_ns = now;
        c->have_t0 = 1;
        c->last_heartbeat_ns = hb_now;
    }
    c->now_ns = now;
    if (!c->tstart_ns) c->tstart_ns = c->t0_ns;
    c->t_s = ns_to_s(now - c->tstart_ns);   /* the motion clock (since the last START) */
    const float t_up_s = ns_to_s(now - c->t0_ns); /* for status and telemetry: since init */
    ++c->st.cycles;
    c->st.sat_now = 0;

    /* 1–2: sensors and the joint state */
    hal_sensors s;
    const int rc = hal->ops->read_sensors(hal->ctx, &s);
    int fresh = 0;
    if (rc == 0 && c->have_sensor && s.seq == c->last.seq) {
        ++c->st.sensor_missing; /* the same sample again: not new (a stuck driver must not feed the watchdog) */
    } else if (rc == 0) {
        float qm[WT_MAX_JOINTS];
        int jbad;
        float vbad;
        const wt_ctl_reason bad = check_sample(c, &s, qm, &jbad, &vbad);
        if (bad == WT_R_NONE) {
            fresh = 1;
            c->last = s;
            c->last_sensor_ns = now;
            c->have_sensor = 1;
            if (wt_obs_step_f32(&c->obs_cfg, &c->obs, n, qm, moving(c) ? c->qdd_cmd : NULL, T) != WT_OK)
                ++c->st.sensor_bad;
            c->st.force_N = 0.0f;
            if (s.flags & HAL_SENS_FORCE) c->st.force_N = wt_norm3_f32(s.force_N);
        } else {
            ++c->st.sensor_bad;
            if (c->state != WT_CTL_DISABLED) fault(c, bad, jbad, vbad, 1);
        }
    } else if (rc == -EAGAIN) {
        ++c->st.sensor_missing;
    } else {
        ++c->st.hal_errors;
        ++c->st.sensor_missing;
    }
    if (!fresh && c->obs.init) {
        /* dead reckoning on the model: predict with the commanded acceleration */
        for (int j = 0; j < n; ++j) {
            const float a = moving(c) ? c->qdd_cmd[j] : 0.0f;
            c->obs.q[j] += T * c->obs.qd[j] + 0.5f * T * T * a;
            c->obs.qd[j] += T * a;
            if (!moving(c)) c->obs.qd[j] = 0.0f;
        }
    }
    for (int j = 0; j < n; ++j) {
        c->q[j] = c->obs.q[j];
        c->qd[j] = c->obs.qd[j];
    }
    /* watchdogs (not in DISABLED: nothing is powered) */
    if (c->state != WT_CTL_DISABLED && c->state != WT_CTL_FAULT) {
        const uint64_t ref_ns = c->have_sensor ? c->last_sensor_ns : c->t0_ns;
        if (ns_to_s(now - ref_ns) > c->cfg.sensor_timeout_s) fault(c, WT_R_SENSOR_TIMEOUT, -1, ns_to_s(now - ref_ns), 0);
    }

    /* 3: commands */
    for (int k = 0; k < WT_CTL_CMD_PER_CYCLE; ++k) {
        hal_command cmd;
        const int cr = hal->ops->poll_command(hal->ctx, &cmd);
        if (cr == -EAGAIN) break;
        if (cr < 0) {
            ++c->st.hal_errors;
            break;
        }
        if (cmd.kind == HAL_CMD_HEARTBEAT || c->cfg.heartbeat_timeout_s > 0.0f) {
            c->last_heartbeat_ns = hb_now;
            c->have_heartbeat = 1;
        }
        handle_command(c, &cmd);
    }
    if (c->cfg.heartbeat_timeout_s > 0.0f && c->state != WT_CTL_DISABLED && c->state != WT_CTL_FAULT &&
        ns_to_s(hb_now - c->last_heartbeat_ns) > c->cfg.heartbeat_timeout_s)
        fault(c, WT_R_HEARTBEAT_TIMEOUT, -1, ns_to_s(hb_now - c->last_heartbeat_ns), 1);

    /* 4–7: limits, setpoint, law */
    if (moving(c)) {
        for (int j = 0; j < n; ++j) {
            const wt_joint *jt = &r->j[j];
            const float margin = jt->type == WT_JOINT_REVOLUTE ? c->cfg.limit_margin_rad : c->cfg.limit_margin_m;
            if (c->q[j] < jt->q_min - margin || c->q[j] > jt->q_max + margin) {
                fault(c, WT_R_JOINT_LIMIT, j, c->q[j], 1);
                break;
            }
            if (fabsf(c->qd[j]) > 1.2f * jt->qd_max) {
                fault(c, WT_R_VELOCITY_LIMIT, j, c->qd[j], 1);
                break;
            }
        }
    }
    if (moving(c)) {
        run_motion(c);
    } else {
        zero_outputs(c);
        c->st.speed_m_s = 0.0f;
        c->st.speed_set_m_s = 0.0f;
        for (int j = 0; j < n; ++j) c->qdd_cmd[j] = 0.0f;
    }
    if (!moving(c)) zero_outputs(c);
    /* the arc is on only while welding */
    if (!(c->state == WT_CTL_TRACKING && ((c->phase == WT_PH_ARC_START && c->t_settled_s >= 0.0f) || c->phase == WT_PH_WELD)))
        c->out.arc_on = 0;

    /* 8: outputs */
    c->out.seq = c->st.cycles;
    c->out.n = (uint8_t)n;
    for (int j = 0; j < n; ++j) {
        /* last line of defence: never beyond the supply; a non-finite
         * voltage (cannot come from the laws, which check their inputs) is a
         * fault: 0 V and brakes at once */
        const float lim = r->j[j].motor.supply_V;
        if (!finite(c->out.u_V[j])) {
            fault(c, WT_R_LAW, j, 0.0f, 0);
            zero_outputs(c);
            break;
        }
        if (c->out.u_V[j] > lim) c->out.u_V[j] = lim;
        if (c->out.u_V[j] < -lim) c->out.u_V[j] = -lim;
    }
    const int wr = hal->ops->write_outputs(hal->ctx, &c->out);
    if (wr < 0) {
        ++c->st.hal_errors;
        fault(c, WT_R_HAL, -1, (float)wr, 0);
    }

    /* status */
    c->st.t_s = t_up_s;
    c->st.state = c->state;
    c->st.phase = c->phase;
    c->st.s_m = c->s_m;
    c->st.sat_mask |= c->st.sat_now;
    c->st.arc_on = c->out.arc_on;
    c->st.brake = c->out.brake;
    if (!moving(c)) {
        c->st.err_pos_m = 0.0f;
        c->st.err_rot_rad = 0.0f;
    }
    wt_ctl_telemetry *tm = &c->tm;
    tm->cycle = c->st.cycles;
    tm->t_s = t_up_s;
    tm->state = c->state;
    tm->phase = c->phase;
    tm->arc_on = c->out.arc_on;
    tm->s_m = c->s_m;
    tm->err_pos_m = c->st.err_pos_m;
    tm->err_rot_rad = c->st.err_rot_rad;
    tm->speed_m_s = c->st.speed_m_s;
    tm->speed_set_m_s = c->st.speed_set_m_s;
    for (int j = 0; j < WT_MAX_JOINTS; ++j) {
        tm->q[j] = j < n ? c->q[j] : 0.0f;
        tm->qd[j] = j < n ? c->qd[j] : 0.0f;
        tm->q_ik[j] = j < n ? c->q_ik[j] : 0.0f;
        tm->u_V[j] = c->out.u_V[j];
    }
    tm->sat_now = c->st.sat_now;
    tm->ik_iter = c->st.ik_iter_last;
    tm->force_N = c->st.force_N;
    tm->force_set_N = c->st.force_set_N;

    /* deadline: this cycle's own execution time */
    uint64_t perf1 = 0;
    if (have_perf && hal->ops->perf_ns(hal->ctx, &perf1) == 0 && perf1 >= perf0) {
        const float us = (float)((double)(perf1 - perf0) * 1e-3);
        c->st.exec_last_us = us;
        if (us > c->st.exec_max_us) c->st.exec_max_us = us;
        wt_p2_add(&c->p99, us);
        c->st.exec_p99_us = wt_p2_get(&c->p99);
        tm->exec_us = us;
        if (us * 1e-6f > c->cfg.deadline_s) {
            ++c->st.overruns;
            ++c->st.overruns_in_row;
            if (c->st.overruns_in_row >= c->cfg.deadline_n) fault(c, WT_R_DEADLINE, -1, us, 1);
        } else {
            c->st.overruns_in_row = 0;
        }
    }
    c->st.state = c->state;
    c->st.phase = c->phase;
    publish(c, hal, c->state != state0 || c->phase != phase0);
    return WT_OK;
}
