/* hal_lcm.c — the LCM HAL back end of the controller process (hal_lcm.h). */
#include "hal_lcm.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wt_clock.h"
#include "wt_kin.h"
#include "wt_lcm_conv.h"
#include "wt_lcm_link.h"

#define NSLOT 2 /* job slots used: the running job's and the next */

struct hal_lcm {
    hal_lcm_cfg cfg;
    wt_lcm_link *link;
    int n;
    uint64_t period_ns;
    /* clocks */
    uint64_t t_ns;                   /* lockstep controller clock */
    int64_t t0_mono_us;              /* real time: open time */
    int64_t next_deadline_us;        /* real time: next period boundary (monotonic) */
    int answered;                    /* lockstep: the plant has answered at least once */
    /* sensors */
    wt_lcm_joint_state js;
    int js_new;
    int64_t js_seq_read;             /* seq of the sample handed out this cycle, 0 none */
    /* outputs */
    hal_outputs out;
    int have_out;
    /* commands: raw from the rx hook, converted in wait_period */
    wt_lcm_ctrl_cmd raw[HAL_LCM_CMD_QUEUE];
    unsigned raw_head, raw_len;
    hal_command q[HAL_LCM_CMD_QUEUE];
    int64_t q_seq[HAL_LCM_CMD_QUEUE];  /* the ctrl_cmd seq of each queued command */
    int q_slot[HAL_LCM_CMD_QUEUE];     /* START: its job slot, else -1 */
    unsigned q_head, q_len;
    int heartbeat_pending;
    int64_t last_cmd_seq;
    /* a START refused before the firmware saw it */
    int refusal;
    wt_ctl_reason refusal_reason;
    char refusal_text[WT_LCM_REASON_MAX];
    wt_ctl_state_id refusal_state;
    hal_lcm_stats stats;
};


/* ------------------------------------------------------------------ rx */

static void on_rx(void *user, wt_lcm_kind kind, const void *msg)
{
    hal_lcm *h = user;
    if (kind == WT_LCM_HEARTBEAT) {
        h->heartbeat_pending = 1;
        ++h->stats.heartbeats;
    } else if (kind == WT_LCM_CTRL_CMD) {
        if (h->raw_len == HAL_LCM_CMD_QUEUE) {
            ++h->stats.cmd_dropped;
            if (h->cfg.verbose) fprintf(stderr, "weldtrack ctrl: lcm: command queue full, command dropped\n");
            return;
        }
        h->raw[(h->raw_head + h->raw_len) % HAL_LCM_CMD_QUEUE] = *(const wt_lcm_ctrl_cmd *)msg;
        ++h->raw_len;
    }
}

/* ------------------------------------------------------------------ jobs */

static int slot_busy(const hal_lcm *h, int s)
{
    const hal_job_source *src = &h->cfg.jobs;
    const struct wt_job *j = src->get ? src->get(src->user, s) : NULL;
    if (j && h->cfg.ctl->job.seam == j->seam) return 1; /* the controller's (last) job */
    for (unsigned i = 0; i < h->q_len; ++i)
        if (h->q_slot[(h->q_head + i) % HAL_LCM_CMD_QUEUE] == s) return 1;
    return 0;
}

static void refuse(hal_lcm *h, int64_t seq, wt_ctl_reason why, const char *text)
{
    h->refusal = 1;
    h->refusal_reason = why;
    snprintf(h->refusal_text, sizeof h->refusal_text, "start refused: %s", text);
    h->refusal_state = wt_ctl_get_status(h->cfg.ctl)->state;
    h->last_cmd_seq = seq;
    ++h->stats.refused;
    if (h->cfg.verbose) fprintf(stderr, "weldtrack ctrl: lcm: command %lld: %s\n", (long long)seq, h->refusal_text);
}

static int push(hal_lcm *h, hal_cmd_kind kind, int64_t seq, int slot, const struct wt_job *job)
{
    if (h->q_len == HAL_LCM_CMD_QUEUE) {
        ++h->stats.cmd_dropped;
        return -ENOSPC;
    }
    const unsigned k = (h->q_head + h->q_len) % HAL_LCM_CMD_QUEUE;
    h->q[k].kind = kind;
    h->q[k].seq = (uint32_t)seq;
    h->q[k].job = job;
    h->q_seq[k] = seq;
    h->q_slot[k] = slot;
    ++h->q_len;
    return 0;
}

/* A START: prepare the job outside the control cycle. */
static void prepare_start(hal_lcm *h, const wt_lcm_ctrl_cmd *c)
{
    /* the controller accepts START only in READY: do not spend the trace and
     * the reach check (hundreds of ms for a long seam) in the loop otherwise */
    if (h->cfg.ctl->state != WT_CTL_READY) {
        refuse(h, c->seq, WT_R_REJECTED, "START is accepted only in READY");
        return;
    }
    const hal_job_source *src = &h->cfg.jobs;
    if (!src->prepare) {
        refuse(h, c->seq, WT_R_BAD_JOB, "this controller takes no jobs over LCM");
        return;
    }
    if (c->job_size <= 0) {
        refuse(h, c->seq, WT_R_BAD_JOB, "START without a job");
        return;
    }
    int slot = -1;
    for (int s = 0; s < NSLOT && s < src->slots && slot < 0; ++s)
        if (!slot_busy(h, s)) slot = s;
    if (slot < 0) {
        refuse(h, c->seq, WT_R_BAD_JOB, "another START is still pending");
        return;
    }
    const struct wt_job *job = NULL;
    int reason = WT_R_BAD_JOB;
    char text[WT_LCM_REASON_MAX];
    if (src->prepare(src->user, slot, c->job, (size_t)c->job_size, &job, &reason, text, sizeof text) < 0) {
        refuse(h, c->seq, reason == WT_R_UNREACHABLE ? WT_R_UNREACHABLE : WT_R_BAD_JOB, text);
        return;
    }
    if (push(h, HAL_CMD_START, c->seq, slot, job) < 0) refuse(h, c->seq, WT_R_BAD_JOB, "command queue full");
}

/* Turn the commands received since the last cycle into controller commands. */
static void process_commands(hal_lcm *h)
{
    while (h->raw_len > 0) {
        const wt_lcm_ctrl_cmd *c = &h->raw[h->raw_head];
        /* a START is judged in the state its predecessors leave: with
         * commands still queued for the controller (an ENABLE sent just
         * before it), it waits for the next cycle, in arrival order */
        if (c->cmd == WT_LCM_CMD_START && h->q_len > 0) break;
        ++h->stats.commands;
        if (h->cfg.verbose)
            fprintf(stderr, "weldtrack ctrl: lcm: command %lld: %d (a job of %d bytes)\n", (long long)c->seq, c->cmd,
                    (int)c->job_size);
        hal_cmd_kind k = HAL_CMD_NONE;
        switch (c->cmd) {
        case WT_LCM_CMD_ENABLE: k = HAL_CMD_ENABLE; break;
        case WT_LCM_CMD_START: prepare_start(h, c); break;
        case WT_LCM_CMD_STOP: k = HAL_CMD_STOP; break;
        case WT_LCM_CMD_QUICK_STOP: k = HAL_CMD_QUICK_STOP; break;
        case WT_LCM_CMD_CLEAR_FAULT: k = HAL_CMD_CLEAR_FAULT; break;
        case WT_LCM_CMD_DISABLE: k = HAL_CMD_DISABLE; break;
        default: {
            char t[64];
            snprintf(t, sizeof t, "unknown command code %d", c->cmd);
            h->refusal = 1;
            h->refusal_reason = WT_R_REJECTED;
            snprintf(h->refusal_text, sizeof h->refusal_text, "%s", t);
            h->refusal_state = wt_ctl_get_status(h->cfg.ctl)->state;
            h->last_cmd_seq = c->seq;
            break;
        }
        }
        if (k != HAL_CMD_NONE) push(h, k, c->seq, -1, NULL);
        h->raw_head = (h->raw_head + 1) % HAL_LCM_CMD_QUEUE;
        --h->raw_len;
    }
}

/* ------------------------------------------------------------------ HAL ops */

static int op_now_ns(void *vctx, uint64_t *t)
{
    hal_lcm *h = vctx;
    if (h->cfg.lockstep) *t = h->t_ns;
    else *t = (uint64_t)(wt_mono_us() - h->t0_mono_us) * 1000u;
    return 0;
}

/* The cycle's execution time. Lockstep: this thread's CPU time (other
 * processes on a time-shared host, LCM's receive thread included, are not the
 * cycle's; the plant waits for the controller anyway). Real time: the wall
 * clock, because a cycle that was preempted is late, and late is what a
 * deadline is about. */
static int op_perf_ns(void *vctx, uint64_t *t)
{
    const hal_lcm *h = vctx;
    return wt_clock_read(h->cfg.lockstep ? WT_CLOCK_THREAD_CPU : WT_CLOCK_MONO, t);
}

/* The supervisor heartbeat watchdog's clock (in lockstep the control clock
 * runs faster than the supervisor's). */
static int op_wall_ns(void *vctx, uint64_t *t)
{
    (void)vctx;
    return wt_clock_read(WT_CLOCK_MONO, t);
}

static int op_read_sensors(void *vctx, hal_sensors *out)
{
    hal_lcm *h = vctx;
    h->js_seq_read = 0;
    if (!h->cfg.lockstep) {
        const int p = wt_lcm_link_poll(h->link, 0);
        if (p < 0) return p;
        wt_lcm_joint_state js;
        if (wt_lcm_take(h->link, WT_LCM_JOINT_STATE, &js, NULL) == 1) {
            h->js = js;
            h->js_new = 1;
        }
    }
    if (!h->js_new) return -EAGAIN;
    h->js_new = 0;
    const wt_lcm_joint_state *js = &h->js;
    uint64_t now = 0;
    op_now_ns(h, &now);
    memset(out, 0, sizeof *out);
    out->t_ns = now;
    out->seq = (uint32_t)js->seq;
    out->n = (uint8_t)js->n_joints;
    out->flags = HAL_SENS_CURRENT | (js->has_tool_force ? HAL_SENS_FORCE : 0u);
    for (int j = 0; j < js->n_joints && j < WT_MAX_JOINTS; ++j) {
        out->enc_counts[j] = js->enc_counts[j];
        out->current_A[j] = (float)js->current_A[j];
    }
    for (int k = 0; k < 3; ++k) out->force_N[k] = (float)js->tool_force_N[k];
    h->js_seq_read = js->seq;
    ++h->stats.samples;
    return 0;
}

static int op_write_outputs(void *vctx, const hal_outputs *o)
{
    hal_lcm *h = vctx;
    h->out = *o;
    h->have_out = 1;
    return 0;
}

static int op_poll_command(void *vctx, hal_command *out)
{
    hal_lcm *h = vctx;
    if (h->heartbeat_pending) {
        h->heartbeat_pending = 0;
        memset(out, 0, sizeof *out);
        out->kind = HAL_CMD_HEARTBEAT;
        return 0;
    }
    if (h->q_len == 0) return -EAGAIN;
    *out = h->q[h->q_head];
    h->last_cmd_seq = h->q_seq[h->q_head];
    h->q_slot[h->q_head] = -1;
    h->q_head = (h->q_head + 1) % HAL_LCM_CMD_QUEUE;
    --h->q_len;
    h->refusal = 0; /* the controller's own reason speaks again */
    return 0;
}

static int64_t utime_now(hal_lcm *h)
{
    uint64_t t = 0;
    op_now_ns(h, &t);
    return (int64_t)(t / 1000u);
}

static int op_publish_status(void *vctx, const struct wt_ctl_status *st)
{
    hal_lcm *h = vctx;
    if (h->refusal && st->state != h->refusal_state) h->refusal = 0;
    wt_lcm_ctrl_status m;
    wt_lcm_from_status(st, h->cfg.robot->robot.task_dim == 6, utime_now(h), &m);
    m.last_cmd_seq = h->last_cmd_seq;
    if (h->refusal) {
        m.reason = (int32_t)h->refusal_reason;
        m.reason_joint = -1;
        m.reason_value = 0;
        snprintf(m.reason_text, sizeof m.reason_text, "%s", h->refusal_text);
    }
    wt_lcm_lockstep_stats ls;
    wt_lcm_lockstep_stats_get(h->link, &ls);
    wt_lcm_rx_stats rs;
    wt_lcm_rx_stats_get(h->link, WT_LCM_JOINT_STATE, &rs);
    m.lockstep_timeouts = (int64_t)h->stats.timeouts; /* after the plant first answered */
    m.joint_state_lost = (int64_t)rs.lost;
    m.joint_state_stale = (int64_t)ls.stale;
    return wt_lcm_publish(h->link, WT_LCM_CTRL_STATUS, &m, NULL);
}

static int op_publish_telemetry(void *vctx, const struct wt_ctl_telemetry *tm)
{
    hal_lcm *h = vctx;
    const wt_robot *r = &h->cfg.robot->robot;
    /* the actual pose: forward kinematics of the controller's estimate */
    double q[WT_MAX_JOINTS], J[6 * WT_MAX_JOINTS], T[16], p[3], R[9], v[3];
    for (int j = 0; j < r->n; ++j) q[j] = tm->q[j];
    const int fk = wt_jacobian_f64(r, q, J, T) == WT_OK;
    for (int k = 0; k < 3 && fk; ++k) {
        p[k] = T[4 * k + 3];
        for (int l = 0; l < 3; ++l) R[3 * k + l] = T[4 * k + l];
        double s = 0;
        for (int j = 0; j < r->n; ++j) s += J[k * r->n + j] * (double)tm->qd[j];
        v[k] = s;
    }
    wt_lcm_setpoint sp;
    wt_lcm_from_telemetry(tm, r->n, r->task_dim == 6, fk ? p : NULL, fk ? R : NULL, fk ? v : NULL, utime_now(h),
                          &sp);
    sp.joint_state_seq = h->js_seq_read;
    return wt_lcm_publish(h->link, WT_LCM_SETPOINT, &sp, NULL);
}

static void motor_cmd(hal_lcm *h, wt_lcm_motor_cmd *mc)
{
    hal_outputs o = h->out;
    if (!h->have_out) {
        memset(&o, 0, sizeof o);
        o.n = (uint8_t)h->n;
        o.brake = (uint8_t)((1u << h->n) - 1u);
    }
    wt_lcm_from_outputs(&o, wt_ctl_get_status(h->cfg.ctl)->sat_now, utime_now(h), mc);
}

static int op_wait_period(void *vctx)
{
    hal_lcm *h = vctx;
    ++h->stats.cycles;
    process_commands(h);
    wt_lcm_motor_cmd mc;
    motor_cmd(h, &mc);
    int rc = 0;
    if (h->cfg.lockstep) {
        wt_lcm_joint_state js;
        const int64_t tmo = h->answered ? HAL_LCM_LOCKSTEP_TIMEOUT_US : HAL_LCM_STARTUP_TIMEOUT_US;
        rc = wt_lcm_lockstep_exchange(h->link, &mc, &js, tmo, NULL);
        if (rc == 0) {
            h->js = js;
            h->js_new = 1;
            h->answered = 1;
            ++h->stats.exchanges;
        } else if (rc == -ETIMEDOUT) {
            if (h->answered) ++h->stats.timeouts;
        }
        h->t_ns += h->period_ns;
    } else {
        rc = wt_lcm_publish(h->link, WT_LCM_MOTOR_CMD, &mc, NULL);
        const int64_t T_us = (int64_t)(h->period_ns / 1000u);
        if (h->next_deadline_us == 0) h->next_deadline_us = wt_mono_us() + T_us;
        for (;;) {
            const int64_t left = h->next_deadline_us - wt_mono_us();
            if (left <= 0) break;
            const int p = wt_lcm_link_poll(h->link, left);
            if (p < 0) {
                rc = p;
                break;
            }
        }
        const int64_t now = wt_mono_us();
        if (now > h->next_deadline_us + T_us) {
            ++h->stats.rt_overruns;
            h->next_deadline_us = now + T_us;
        } else {
            h->next_deadline_us += T_us;
        }
    }
    return rc;
}

static const hal_ops hal_lcm_ops = {
    .now_ns = op_now_ns,
    .perf_ns = op_perf_ns,
    .read_sensors = op_read_sensors,
    .write_outputs = op_write_outputs,
    .poll_command = op_poll_command,
    .publish_status = op_publish_status,
    .publish_telemetry = op_publish_telemetry,
    .wait_period = op_wait_period,
    .wall_ns = op_wall_ns,
};

/* ------------------------------------------------------------------ lifetime */

int hal_lcm_open(hal_lcm **out, const hal_lcm_cfg *cfg, char *err, size_t errlen)
{
    if (!out || !cfg || !cfg->robot || !cfg->ctl || !(cfg->period_s > 0.0)) {
        snprintf(err, errlen, "invalid configuration");
        return -EINVAL;
    }
    *out = NULL;
    hal_lcm *h = calloc(1, sizeof *h);
    if (!h) {
        snprintf(err, errlen, "out of memory");
        return -ENOMEM;
    }
    h->cfg = *cfg;
    h->n = cfg->robot->robot.n;
    h->period_ns = (uint64_t)llround(cfg->period_s * 1e9);
    h->t0_mono_us = wt_mono_us();
    for (unsigned i = 0; i < HAL_LCM_CMD_QUEUE; ++i) h->q_slot[i] = -1;
    const unsigned mask = WT_LCM_BIT(WT_LCM_JOINT_STATE) | WT_LCM_BIT(WT_LCM_CTRL_CMD) | WT_LCM_BIT(WT_LCM_HEARTBEAT);
    const int rc = wt_lcm_link_open(&h->link, cfg->url, mask);
    if (rc < 0) {
        snprintf(err, errlen, "cannot open LCM on %s: %s%s", cfg->url ? cfg->url : "the default URL", strerror(-rc),
                 rc == -ECONNREFUSED ? " (a bad URL, or no multicast route: see scripts/netns-run.sh)" : "");
        free(h);
        return rc;
    }
    wt_lcm_link_set_rx_hook(h->link, on_rx, h);
    *out = h;
    return 0;
}

hal_t hal_lcm_hal(hal_lcm *h)
{
    hal_t t = { &hal_lcm_ops, h };
    return t;
}

void hal_lcm_get_stats(const hal_lcm *h, hal_lcm_stats *st)
{
    *st = h->stats;
    wt_lcm_rx_stats rs;
    wt_lcm_rx_stats_get(h->link, WT_LCM_JOINT_STATE, &rs);
    st->js_lost = rs.lost;
    st->js_out_of_order = rs.out_of_order;
    st->js_invalid = rs.invalid;
    wt_lcm_rx_stats_get(h->link, WT_LCM_CTRL_CMD, &rs);
    st->cmd_lost = rs.lost;
    wt_lcm_lockstep_stats ls;
    wt_lcm_lockstep_stats_get(h->link, &ls);
    st->stale = ls.stale;
}

void hal_lcm_close(hal_lcm *h)
{
    if (!h) return;
    if (h->have_out) {
        wt_lcm_motor_cmd mc;
        motor_cmd(h, &mc);
        wt_lcm_publish(h->link, WT_LCM_MOTOR_CMD, &mc, NULL);
    }
    if (h->cfg.verbose) {
        hal_lcm_stats s;
        hal_lcm_get_stats(h, &s);
        fprintf(stderr,
                "weldtrack ctrl: lcm: %llu cycles, %llu exchanges, %llu timeouts, %llu stale; joint states lost %llu, "
                "out of order %llu, invalid %llu; %llu commands (%llu refused, %llu dropped), %llu heartbeats\n",
                (unsigned long long)s.cycles, (unsigned long long)s.exchanges, (unsigned long long)s.timeouts,
                (unsigned long long)s.stale, (unsigned long long)s.js_lost, (unsigned long long)s.js_out_of_order,
                (unsigned long long)s.js_invalid, (unsigned long long)s.commands, (unsigned long long)s.refused,
                (unsigned long long)s.cmd_dropped, (unsigned long long)s.heartbeats);
    }
    wt_lcm_link_close(h->link);
    free(h);
}
