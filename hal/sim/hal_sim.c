/* hal_sim.c — in-process HAL back end over sim/sim.h (hal_sim.h). */
#include "hal_sim.h"

#include "wt_clock.h"

#include <errno.h>
#include <math.h>
#include <string.h>

int hal_sim_init(hal_sim_ctx *ctx, wt_sim *sim)
{
    if (!ctx || !sim) return -EINVAL;
    memset(ctx, 0, sizeof *ctx);
    ctx->sim = sim;
    ctx->n = wt_sim_robot(sim)->robot.n;
    ctx->seq_last = UINT32_MAX;
    return 0;
}

int hal_sim_push(hal_sim_ctx *ctx, const hal_command *cmd)
{
    if (!ctx || !cmd) return -EINVAL;
    if (ctx->q_len == HAL_SIM_QUEUE) return -ENOSPC;
    ctx->queue[(ctx->q_head + ctx->q_len) % HAL_SIM_QUEUE] = *cmd;
    ++ctx->q_len;
    return 0;
}

void hal_sim_inject(hal_sim_ctx *ctx, hal_sim_fault f, int joint, uint32_t cycles)
{
    ctx->fault = f;
    ctx->fault_joint = joint;
    ctx->fault_cycles = cycles;
}

static int now_ns(void *vctx, uint64_t *t)
{
    hal_sim_ctx *ctx = vctx;
    double t_s;
    const int rc = wt_sim_time_get(ctx->sim, &t_s); /* the clock alone, not the whole truth */
    if (rc < 0) return rc;
    *t = (uint64_t)llround(t_s * 1e9);
    return 0;
}

/* The cycle's own cost: the thread's CPU time, so that a time-shared host
 * (other processes on the same cores) does not count as the controller's
 * execution time; on the target the cycle counter measures the same thing
 * because nothing preempts the control interrupt. */
static int perf_ns(void *vctx, uint64_t *t)
{
    (void)vctx;
    return wt_clock_read(WT_CLOCK_THREAD_CPU, t);
}

static int read_sensors(void *vctx, hal_sensors *out)
{
    hal_sim_ctx *ctx = vctx;
    wt_sim_sensors s;
    const int rc = wt_sim_read(ctx->sim, &s);
    if (rc < 0) return rc;
    const uint32_t seq = (uint32_t)s.seq;
    if (seq == ctx->seq_last || s.stale) return -EAGAIN;
    hal_sim_fault f = HAL_SIM_FAULT_NONE;
    if (ctx->fault_cycles > 0) {
        f = ctx->fault;
        --ctx->fault_cycles;
    }
    if (f == HAL_SIM_FAULT_DROP) return -EAGAIN;
    ctx->seq_last = seq;
    out->t_ns = (uint64_t)llround(s.t_s * 1e9);
    out->seq = seq;
    out->n = (uint8_t)ctx->n;
    out->flags = HAL_SENS_CURRENT | HAL_SENS_FORCE;
    for (int j = 0; j < ctx->n; ++j) {
        const int64_t c = s.counts[j];
        out->enc_counts[j] = c > INT32_MAX ? INT32_MAX : c < INT32_MIN ? INT32_MIN : (int32_t)c;
        out->current_A[j] = (float)s.current_A[j];
    }
    for (int k = 0; k < 3; ++k) out->force_N[k] = (float)s.force_N[k];
    const int j = ctx->fault_joint >= 0 && ctx->fault_joint < ctx->n ? ctx->fault_joint : 0;
    if (f == HAL_SIM_FAULT_NAN_CURRENT) out->current_A[j] = NAN;
    if (f == HAL_SIM_FAULT_BIG_COUNT) out->enc_counts[j] += (1 << 30);
    if (f == HAL_SIM_FAULT_NAN_FORCE) out->force_N[0] = NAN;
    return 0;
}

int hal_sim_attach_seam(hal_sim_ctx *ctx, hal_sim_seam *ss, wt_laser *laser, const wt_feat_cfg *cfg)
{
    if (!ctx || !ss || !laser || !cfg || wt_feat_cfg_check(cfg) != WT_OK) return -EINVAL;
    ss->laser = laser;
    ss->feat = *cfg;
    ctx->seam = ss;
    return 0;
}

/* The oldest profile delivered by now, through the extractor. */
static int read_seam_feature(void *vctx, hal_seam_feature *out)
{
    hal_sim_ctx *ctx = vctx;
    hal_sim_seam *ss = ctx->seam;
    if (!ss) return -ENOTSUP;
    wt_sim_truth tr;
    const int rc = wt_sim_truth_get(ctx->sim, &tr);
    if (rc < 0) return rc;
    wt_feat_result fr;
    if (wt_laser_take_feature(ss->laser, tr.t_s, &ss->feat, &ss->work, &ss->prof, &fr) != 1) return -EAGAIN;
    const wt_laser_profile *p = &ss->prof;
    memset(out, 0, sizeof *out);
    out->acq_ns = (uint64_t)llround(p->t_acq_s * 1e9);
    out->seq = (uint32_t)p->seq;
    out->points = (uint16_t)p->n;
    out->columns = (uint16_t)p->columns;
    out->found = fr.found;
    out->why = fr.why;
    out->root_m[0] = fr.root_m[0];
    out->root_m[1] = fr.root_m[1];
    out->normal[0] = fr.normal[0];
    out->normal[1] = fr.normal[1];
    out->quality = fr.quality;
    return 0;
}

static int write_outputs(void *vctx, const hal_outputs *o)
{
    hal_sim_ctx *ctx = vctx;
    double u[WT_MAX_JOINTS];
    for (int j = 0; j < ctx->n; ++j) u[j] = o->u_V[j];
    int rc = wt_sim_set_voltages(ctx->sim, u, ctx->n);
    if (rc < 0) return rc;
    rc = wt_sim_set_brakes(ctx->sim, o->brake);
    if (rc < 0) return rc;
    ctx->last_out = *o;
    return 0;
}

int hal_sim_attach_process(hal_sim_ctx *ctx, hal_sim_proc *p, wt_arc *arc, hal_sim_raycast_fn raycast, void *user)
{
    if (!ctx || !p || !arc || !raycast) return -EINVAL;
    memset(p, 0, sizeof *p);
    p->arc = arc;
    p->raycast = raycast;
    p->user = user;
    p->seq_read = UINT32_MAX;
    p->ctwd_m = INFINITY;
    p->meas.seq = UINT32_MAX;
    ctx->proc = p;
    return 0;
}

static int write_process(void *vctx, const hal_process_cmd *cmd)
{
    hal_sim_ctx *ctx = vctx;
    if (!ctx->proc) return -ENOTSUP;
    if (!cmd || cmd->mode > HAL_PROC_SEARCH || !(cmd->wfs_m_s >= 0.0f) || !(cmd->voltage_V >= 0.0f)) return -EINVAL;
    ctx->proc->cmd = *cmd;
    return 0;
}

static int read_process(void *vctx, hal_process_meas *out)
{
    hal_sim_ctx *ctx = vctx;
    hal_sim_proc *p = ctx->proc;
    if (!p) return -ENOTSUP;
    if (p->meas.seq == p->seq_read) return -EAGAIN;
    *out = p->meas;
    p->seq_read = p->meas.seq;
    return 0;
}

/* After a period: the true torch's CTWD into the power source, one period. */
static int process_period(hal_sim_ctx *ctx)
{
    hal_sim_proc *p = ctx->proc;
    wt_sim_truth tr;
    int rc = wt_sim_truth_get(ctx->sim, &tr);
    if (rc < 0) return rc;
    const double c0 = p->arc->cfg.ctwd_m;
    const double z[3] = { tr.tcp[2], tr.tcp[6], tr.tcp[10] };
    const double o[3] = { tr.tcp[3] - c0 * z[0], tr.tcp[7] - c0 * z[1], tr.tcp[11] - c0 * z[2] };
    double dist = INFINITY;
    rc = p->raycast(p->user, o, z, 0.2, &dist);
    if (rc < 0) return -EIO;
    p->ctwd_m = rc > 0 ? dist : INFINITY;
    const hal_process_cmd *c = &p->cmd;
    wt_arc_cmd ac = { c->mode == HAL_PROC_WELD ? WT_ARC_WELD : c->mode == HAL_PROC_SEARCH ? WT_ARC_SEARCH : WT_ARC_OFF,
                      c->wfs_m_s, c->voltage_V };
    wt_arc_meas m;
    wt_arc_step(p->arc, wt_sim_get_config(ctx->sim)->period_s, p->ctwd_m, &ac, &m);
    p->meas.t_ns = (uint64_t)llround(tr.t_s * 1e9);
    p->meas.seq = p->meas.seq + 1u == UINT32_MAX ? 0u : p->meas.seq + 1u;
    p->meas.current_A = (float)m.current_A;
    p->meas.voltage_V = (float)m.voltage_V;
    p->meas.touch = m.touch;
    p->meas.arc = m.burning;
    p->current_true_A = m.current_true_A;
    return 0;
}

static int poll_command(void *vctx, hal_command *out)
{
    hal_sim_ctx *ctx = vctx;
    if (ctx->q_len == 0) return -EAGAIN;
    *out = ctx->queue[ctx->q_head];
    ctx->q_head = (ctx->q_head + 1) % HAL_SIM_QUEUE;
    --ctx->q_len;
    return 0;
}

static int publish_status(void *vctx, const struct wt_ctl_status *st)
{
    hal_sim_ctx *ctx = vctx;
    if (ctx->on_status) ctx->on_status(ctx->user, st);
    return 0;
}

static int publish_telemetry(void *vctx, const struct wt_ctl_telemetry *tm)
{
    hal_sim_ctx *ctx = vctx;
    if (ctx->on_telemetry) ctx->on_telemetry(ctx->user, tm);
    return 0;
}

static int wait_period(void *vctx)
{
    hal_sim_ctx *ctx = vctx;
    ++ctx->periods;
    const int rc = wt_sim_step_period(ctx->sim);
    if (rc < 0 || !ctx->proc) return rc;
    const int rp = process_period(ctx);
    return rp < 0 ? rp : rc;
}

const hal_ops hal_sim_ops = {
    .now_ns = now_ns,
    .perf_ns = perf_ns,
    .read_sensors = read_sensors,
    .write_outputs = write_outputs,
    .poll_command = poll_command,
    .publish_status = publish_status,
    .publish_telemetry = publish_telemetry,
    .wait_period = wait_period,
    .read_seam_feature = read_seam_feature,
    .write_process = write_process,
    .read_process = read_process,
};
