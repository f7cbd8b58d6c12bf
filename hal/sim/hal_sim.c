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
    return wt_sim_step_period(ctx->sim);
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
};
