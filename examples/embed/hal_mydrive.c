/* hal_mydrive.c — the example drive's HAL back end (hal_mydrive.h). */
#include "hal_mydrive.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include <wt_dyn.h>
#include <wt_linalg.h>
#include <wt_obs.h>

static int now_ns(void *ctx, uint64_t *t)
{
    const mydrive *d = ctx;
    *t = (uint64_t)llround((double)d->cycle * (double)d->period_s * 1e9);
    return 0;
}

static int perf_ns(void *ctx, uint64_t *t)
{
    (void)ctx;
    struct timespec ts; /* a drive would read its cycle counter (DWT->CYCCNT) */
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    *t = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
    return 0;
}

static int read_sensors(void *ctx, hal_sensors *out)
{
    mydrive *d = ctx;
    memset(out, 0, sizeof *out);
    now_ns(ctx, &out->t_ns);
    out->seq = ++d->seq;
    out->n = d->r->n;
    out->flags = HAL_SENS_CURRENT;
    for (int j = 0; j < d->r->n; ++j) {
        out->enc_counts[j] = wt_q_to_enc(d->r, j, (double)d->q[j]); /* what the encoder counter holds */
        out->current_A[j] = d->i_A[j];
    }
    return 0;
}

static int write_outputs(void *ctx, const hal_outputs *o)
{
    mydrive *d = ctx;
    for (int j = 0; j < d->r->n; ++j) d->u_V[j] = o->u_V[j]; /* the PWM duty: u / supply */
    d->brake = o->brake;
    return 0;
}

static int poll_command(void *ctx, hal_command *out)
{
    mydrive *d = ctx;
    if (d->head == d->tail) return -EAGAIN;
    *out = d->queue[d->tail % MYDRIVE_QUEUE];
    d->tail++;
    return 0;
}

static int publish_status(void *ctx, const wt_ctl_status *st)
{
    mydrive *d = ctx;
    d->status = *st;
    d->n_status++;
    return 0;
}

const hal_ops mydrive_ops = {
    .now_ns = now_ns,
    .perf_ns = perf_ns,
    .read_sensors = read_sensors,
    .write_outputs = write_outputs,
    .poll_command = poll_command,
    .publish_status = publish_status,
    .publish_telemetry = NULL, /* nowhere to send it */
    .wait_period = NULL,       /* the timer interrupt paces the cycle */
    .wall_ns = NULL,
};

int mydrive_init(mydrive *d, const wt_robot *r, float period_s)
{
    memset(d, 0, sizeof *d);
    d->r = r;
    d->period_s = period_s;
    d->brake = 0xff;
    for (int j = 0; j < r->n; ++j) d->q[j] = r->j[j].q_home;
    return wt_dyn_model_init_f32(&d->dyn, r, WT_DYN_TRUE) == WT_OK ? 0 : -1;
}

int mydrive_push(mydrive *d, hal_cmd_kind kind, const wt_job *job)
{
    if (d->head - d->tail >= MYDRIVE_QUEUE) return -1;
    hal_command *c = &d->queue[d->head % MYDRIVE_QUEUE];
    c->kind = kind;
    c->seq = d->head;
    c->job = job;
    d->head++;
    return 0;
}

void mydrive_advance(mydrive *d)
{
    const wt_robot *r = d->r;
    const int n = r->n, sub = 10;
    const float h = d->period_s / (float)sub;
    for (int k = 0; k < sub; ++k) {
        float tau[WT_MAX_JOINTS], c[WT_MAX_JOINTS], g[WT_MAX_JOINTS], M[WT_MAX_JOINTS * WT_MAX_JOINTS], qdd[WT_MAX_JOINTS];
        for (int j = 0; j < n; ++j) {
            const wt_motor *m = &r->j[j].motor;
            /* armature: L di/dt = u − R i − kw·gear·q̇ */
            d->i_A[j] += h * (d->u_V[j] - m->R_ohm * d->i_A[j] - m->kw_V_s_per_rad * m->gear * d->qd[j]) / m->L_H;
            const float fr = m->kv * d->qd[j] + (d->qd[j] > 0 ? m->coulomb : d->qd[j] < 0 ? -m->coulomb : 0.0f);
            tau[j] = m->gear * m->kM_Nm_per_A * d->i_A[j] - fr;
        }
        wt_dyn_mass_f32(&d->dyn, d->q, M);
        wt_dyn_coriolis_f32(&d->dyn, d->q, d->qd, c);
        wt_dyn_gravity_f32(&d->dyn, d->q, g);
        for (int j = 0; j < n; ++j) tau[j] -= c[j] + g[j];
        if (wt_lu_solve_f32(M, n, tau, qdd, 0.0f) != WT_OK) return;
        for (int j = 0; j < n; ++j) {
            if (d->brake & (1u << j)) { d->qd[j] = 0.0f; continue; } /* a closed brake holds */
            d->qd[j] += h * qdd[j];
            d->q[j] += h * d->qd[j];
        }
    }
    d->cycle++;
}
