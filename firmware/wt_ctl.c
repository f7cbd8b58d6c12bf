/* wt_ctl.c — the control cycle and its state machine (wt_ctl.h). */
#include "wt_ctl.h"
#include "wt_ctl_int.h"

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
    case WT_R_FOLLOWING_ERROR: return "following error: a stop did not follow its reference";
    case WT_R_ENCODER: return "encoder implausible: its count disagrees with the motor's back-EMF";
    case WT_R_COUNT: break;
    }
    return "unknown";
}

int wt_ctl_reason_is_fault(wt_ctl_reason r)
{
    return (r >= WT_R_SENSOR_TIMEOUT && r <= WT_R_HAL) || r == WT_R_FOLLOWING_ERROR || r == WT_R_ENCODER;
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
    cfg->enc_tol_counts = 6.0f;
    cfg->enc_tol_rel = 0.005f;
    cfg->enc_window_s = 0.1f;
    cfg->enc_tol_delay = 0.0f;
    cfg->enc_res_u_V = 0.0f;
    cfg->enc_res_i_A = 0.0f;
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
           c->contact_lost_s > 0.0f && c->enc_tol_counts > 0.0f && c->enc_tol_rel >= 0.0f &&
           c->enc_tol_rel < 1.0f && c->enc_window_s > c->period_s && finite(c->enc_window_s) &&
           c->enc_tol_delay >= 0.0f && c->enc_tol_delay <= 4.0f && c->enc_res_u_V >= 0.0f &&
           c->enc_res_u_V <= 1.0f && c->enc_res_i_A >= 0.0f && c->enc_res_i_A <= 1.0f;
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
    if (wt_ik_config_bind(&c->ik_track, r) != WT_OK) return WT_E_ARG; /* the chain precomputed once */
    wt_ik_default_config(&c->ik_start);
    wt_ik_tracking_config(&c->ik_verify, 50); /* START from the host's start solution */
    wt_law_state_init(&c->law_state);
    wt_ctl_sup_init(c);
    c->period_ns = (uint64_t)(cfg->period_s * 1e9f + 0.5f);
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
    if (wt_spin_check_f32(&job->spin) != WT_OK) return WT_E_ARG;
    if (wt_spin_active_f32(&job->spin) && (c->robot->task_dim != 6 || job->force_mode)) return WT_E_ARG;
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

/* --------------------------------------------------------------- the cycle */

/* ns -> s in float, without double arithmetic (soft-float double costs
 * ~100 instructions an operation on the M4F): float has 24 bits, which for
 * the differences taken here (since init or START, a watchdog age) is
 * 0.1 ms at 30 min. */
static float ns_to_s(uint64_t dns) { return wt_u64_to_f32(dns) * 1e-9f; }

/* What one cycle remembers from its start to its end. */
typedef struct {
    wt_ctl_state_id state0;
    wt_ctl_phase phase0;
    uint64_t perf0;
    int have_perf;
    uint64_t hb_now;   /* the heartbeat's clock (wall clock, or the control clock) */
    float t_up_s;      /* since init */
} cycle_ctx;

/* Stage 0: the clocks. The motion clock t_s counts from the last START. */
static void stage_clock(wt_ctl *c, const hal_t *hal, cycle_ctx *cy)
{
    cy->state0 = c->state;
    cy->phase0 = c->phase;
    cy->perf0 = 0;
    cy->have_perf = hal->ops->perf_ns && hal->ops->perf_ns(hal->ctx, &cy->perf0) == 0;
    /* a clock that fails (or goes backwards) is replaced by the last good
     * time plus one period: the cycle is paced by the timer, and the
     * watchdogs keep counting in periods */
    uint64_t now = 0;
    if (hal->ops->now_ns(hal->ctx, &now) < 0 || (c->have_t0 && now < c->now_ns)) {
        ++c->st.hal_errors;
        now = c->now_ns + c->period_ns;
    }
    uint64_t hb_now = now;
    if (hal->ops->wall_ns) {
        if (hal->ops->wall_ns(hal->ctx, &hb_now) < 0 || (c->have_t0 && hb_now < c->wall_ns)) {
            ++c->st.hal_errors;
            hb_now = c->wall_ns + c->period_ns;
        }
        c->wall_ns = hb_now;
    }
    if (!c->have_t0) {
        c->t0_ns = now;
        c->have_t0 = 1;
        c->last_heartbeat_ns = hb_now;
    }
    c->now_ns = now;
    if (!c->tstart_ns) c->tstart_ns = c->t0_ns;
    c->t_s = ns_to_s(now - c->tstart_ns);   /* the motion clock (since the last START) */
    cy->t_up_s = ns_to_s(now - c->t0_ns);   /* for status and telemetry: since init */
    cy->hb_now = hb_now;
    ++c->st.cycles;
    c->st.sat_now = 0;
}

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

/* Stages 1–2: the sensor sample, checked, into the observer; without a
 * valid new sample, the observer's prediction (dead reckoning on the
 * commanded acceleration; at rest the joints are held). */
static void stage_sense(wt_ctl *c, const hal_t *hal)
{
    const int n = c->robot->n;
    const float T = c->cfg.period_s;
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
            wt_ctl_enc_check(c, &s, qm);
            fresh = 1;
            c->last = s;
            c->last_sensor_ns = c->now_ns;
            c->have_sensor = 1;
            if (wt_obs_step_f32(&c->obs_cfg, &c->obs, n, qm, wt_ctl_moving(c) ? c->qdd_cmd : NULL, T) != WT_OK)
                ++c->st.sensor_bad;
            c->st.force_N = 0.0f;
            if (s.flags & HAL_SENS_FORCE) c->st.force_N = wt_norm3_f32(s.force_N);
        } else {
            ++c->st.sensor_bad;
            if (c->state != WT_CTL_DISABLED) wt_ctl_fault(c, bad, jbad, vbad, 1);
        }
    } else if (rc == -EAGAIN) {
        ++c->st.sensor_missing;
    } else {
        ++c->st.hal_errors;
        ++c->st.sensor_missing;
    }
    if (!fresh) wt_obs_coast_f32(&c->obs, n, c->qdd_cmd, !wt_ctl_moving(c), T);
    for (int j = 0; j < n; ++j) {
        c->q[j] = c->obs.q[j];
        c->qd[j] = c->obs.qd[j];
    }
}

/* Watchdog on sensor samples (not in DISABLED: nothing is powered). */
static void stage_sensor_watchdog(wt_ctl *c)
{
    if (c->state == WT_CTL_DISABLED || c->state == WT_CTL_FAULT) return;
    const uint64_t ref_ns = c->have_sensor ? c->last_sensor_ns : c->t0_ns;
    const float age_s = ns_to_s(c->now_ns - ref_ns);
    if (age_s > c->cfg.sensor_timeout_s) wt_ctl_fault(c, WT_R_SENSOR_TIMEOUT, -1, age_s, 0);
}

/* Stage 3: supervisor commands, and the heartbeat watchdog. */
static void stage_commands(wt_ctl *c, const hal_t *hal, const cycle_ctx *cy)
{
    for (int k = 0; k < WT_CTL_CMD_PER_CYCLE; ++k) {
        hal_command cmd;
        const int cr = hal->ops->poll_command(hal->ctx, &cmd);
        if (cr == -EAGAIN) break;
        if (cr < 0) {
            ++c->st.hal_errors;
            break;
        }
        if (cmd.kind == HAL_CMD_HEARTBEAT || c->cfg.heartbeat_timeout_s > 0.0f) {
            c->last_heartbeat_ns = cy->hb_now;
            c->have_heartbeat = 1;
        }
        wt_ctl_handle_command(c, &cmd);
    }
    if (c->cfg.heartbeat_timeout_s > 0.0f && c->state != WT_CTL_DISABLED && c->state != WT_CTL_FAULT &&
        ns_to_s(cy->hb_now - c->last_heartbeat_ns) > c->cfg.heartbeat_timeout_s)
        wt_ctl_fault(c, WT_R_HEARTBEAT_TIMEOUT, -1, ns_to_s(cy->hb_now - c->last_heartbeat_ns), 1);
}

/* Stage 4: joint position and velocity limits in motion. */
static void stage_limits(wt_ctl *c)
{
    if (!wt_ctl_moving(c)) return;
    const wt_robot *r = c->robot;
    for (int j = 0; j < r->n; ++j) {
        const wt_joint *jt = &r->j[j];
        const float margin = jt->type == WT_JOINT_REVOLUTE ? c->cfg.limit_margin_rad : c->cfg.limit_margin_m;
        /* a limit in a quick stop (the arm does not stop as planned)
         * escalates: 0 V and brakes */
        const int stop_first = c->state != WT_CTL_QUICK_STOP;
        if (c->q[j] < jt->q_min - margin || c->q[j] > jt->q_max + margin) {
            wt_ctl_fault(c, WT_R_JOINT_LIMIT, j, c->q[j], stop_first);
            return;
        }
        if (fabsf(c->qd[j]) > 1.2f * jt->qd_max) {
            wt_ctl_fault(c, WT_R_VELOCITY_LIMIT, j, c->qd[j], stop_first);
            return;
        }
    }
}

/* Stages 5–7: the phase's setpoint and the law in motion; 0 V, brakes and
 * arc off at rest. */
static void stage_motion(wt_ctl *c)
{
    if (wt_ctl_moving(c)) {
        wt_ctl_run_motion(c);
    } else {
        wt_ctl_zero_outputs(c);
        c->st.speed_m_s = 0.0f;
        c->st.speed_set_m_s = 0.0f;
        for (int j = 0; j < c->robot->n; ++j) c->qdd_cmd[j] = 0.0f;
    }
    if (!wt_ctl_moving(c)) wt_ctl_zero_outputs(c);
    /* the arc is on only while welding */
    if (!(c->state == WT_CTL_TRACKING &&
          ((c->phase == WT_PH_ARC_START && c->t_settled_s >= 0.0f) || c->phase == WT_PH_WELD)))
        c->out.arc_on = 0;
}

/* Stage 8: the outputs, last clamped to the supply, to the HAL. */
static void stage_output(wt_ctl *c, const hal_t *hal)
{
    const wt_robot *r = c->robot;
    const int n = r->n;
    c->out.seq = c->st.cycles;
    c->out.n = (uint8_t)n;
    for (int j = 0; j < n; ++j) {
        /* last line of defence: never beyond the supply; a non-finite
         * voltage (cannot come from the laws, which check their inputs) is a
         * fault: 0 V and brakes at once */
        const float lim = r->j[j].motor.supply_V;
        if (!finite(c->out.u_V[j])) {
            wt_ctl_fault(c, WT_R_LAW, j, 0.0f, 0);
            wt_ctl_zero_outputs(c);
            break;
        }
        if (c->out.u_V[j] > lim) c->out.u_V[j] = lim;
        if (c->out.u_V[j] < -lim) c->out.u_V[j] = -lim;
    }
    const int wr = hal->ops->write_outputs(hal->ctx, &c->out);
    if (wr < 0) {
        /* the drives' state is unknown: FAULT, and from now on the demand
         * is 0 V, brakes, arc off (written again every cycle) */
        ++c->st.hal_errors;
        wt_ctl_fault(c, WT_R_HAL, -1, (float)wr, 0);
        wt_ctl_zero_outputs(c);
    }
}

/* The status and the telemetry record of this cycle. */
static void stage_report(wt_ctl *c, const cycle_ctx *cy)
{
    const int n = c->robot->n;
    c->st.t_s = cy->t_up_s;
    c->st.state = c->state;
    c->st.phase = c->phase;
    c->st.s_m = c->s_m;
    c->st.sat_mask |= c->st.sat_now;
    c->st.arc_on = c->out.arc_on;
    c->st.brake = c->out.brake;
    if (!wt_ctl_moving(c)) {
        c->st.err_pos_m = 0.0f;
        c->st.err_rot_rad = 0.0f;
        c->st.err_axis_rad = c->st.err_spin_rad = 0.0f;
    }
    wt_ctl_telemetry *tm = &c->tm;
    tm->cycle = c->st.cycles;
    tm->t_s = cy->t_up_s;
    tm->state = c->state;
    tm->phase = c->phase;
    tm->arc_on = c->out.arc_on;
    tm->s_m = c->s_m;
    tm->err_pos_m = c->st.err_pos_m;
    tm->err_rot_rad = c->st.err_rot_rad;
    tm->err_axis_rad = c->st.err_axis_rad;
    tm->err_spin_rad = c->st.err_spin_rad;
    tm->speed_m_s = c->st.speed_m_s;
    tm->speed_set_m_s = c->st.speed_set_m_s;
    /* the joints beyond n stay 0 from init (wt_ctl_init zeroes c; nothing
     * writes them): only the robot's n are copied */
    for (int j = 0; j < n; ++j) {
        tm->q[j] = c->q[j];
        tm->qd[j] = c->qd[j];
        tm->q_ik[j] = c->q_ik[j];
        tm->u_V[j] = c->out.u_V[j];
    }
    tm->sat_now = c->st.sat_now;
    tm->ik_iter = c->st.ik_iter_last;
    tm->force_N = c->st.force_N;
    tm->force_set_N = c->st.force_set_N;
}

/* The deadline: this cycle's own execution time on the perf clock. */
static void stage_deadline(wt_ctl *c, const hal_t *hal, const cycle_ctx *cy)
{
    if (!hal->ops->perf_ns) return; /* no execution clock: the deadline is not supervised */
    uint64_t perf1 = 0;
    if (!(cy->have_perf && hal->ops->perf_ns(hal->ctx, &perf1) == 0 && perf1 >= cy->perf0)) {
        /* the execution time is unknown: it counts as an overrun */
        ++c->st.hal_errors;
        ++c->st.overruns;
        ++c->st.overruns_in_row;
        if (c->st.overruns_in_row >= c->cfg.deadline_n) wt_ctl_fault(c, WT_R_DEADLINE, -1, -1.0f, 1);
        return;
    }
    const float us = wt_u64_to_f32(perf1 - cy->perf0) * 1e-3f; /* no soft-float double or int64 conversion */
    c->st.exec_last_us = us;
    if (us > c->st.exec_max_us) c->st.exec_max_us = us;
    wt_p2_add(&c->p99, us);
    c->st.exec_p99_us = wt_p2_get(&c->p99);
    c->tm.exec_us = us;
    if (us * 1e-6f > c->cfg.deadline_s) {
        ++c->st.overruns;
        ++c->st.overruns_in_row;
        if (c->st.overruns_in_row >= c->cfg.deadline_n) wt_ctl_fault(c, WT_R_DEADLINE, -1, us, 1);
    } else {
        c->st.overruns_in_row = 0;
    }
}

static void stage_publish(wt_ctl *c, const hal_t *hal, const cycle_ctx *cy)
{
    c->st.state = c->state;
    c->st.phase = c->phase;
    if (hal->ops->publish_telemetry) {
        const int rc = hal->ops->publish_telemetry(hal->ctx, &c->tm);
        if (rc < 0) ++c->st.hal_errors;
    }
    const int changed = c->state != cy->state0 || c->phase != cy->phase0;
    if (hal->ops->publish_status && (changed || c->st.cycles % c->cfg.status_every == 0)) {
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
    cycle_ctx cy;
    stage_clock(c, hal, &cy);
    stage_sense(c, hal);
    stage_sensor_watchdog(c);
    stage_commands(c, hal, &cy);
    stage_limits(c);
    stage_motion(c);
    stage_output(c, hal);
    stage_report(c, &cy);
    stage_deadline(c, hal, &cy);
    stage_publish(c, hal, &cy);
    return WT_OK;
}
