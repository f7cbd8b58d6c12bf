/* hal_cortexm.c — bare-metal back end with a loopback plant (hal_cortexm.h). */
#include "hal_cortexm.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "wt_obs.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_NS_PER_TICK 40u /* 25 MHz processor clock on mps2-an385/386 */

void hal_cm_init(hal_cm_ctx *c, const wt_robot *r, const wt_ctl *ctl, float period_s)
{
    memset(c, 0, sizeof *c);
    c->r = r;
    c->ctl = ctl;
    c->period_s = period_s;
    /* once, here: a float -> uint64 conversion is a libgcc call that goes
     * through soft-float double on the M4F, too costly for every cycle */
    c->period_ns = (uint64_t)(period_s * 1e9f + 0.5f);
    for (int j = 0; j < r->n; ++j) {
        c->q[j] = r->j[j].q_home;
        c->counts[j] = wt_q_to_enc(r, j, (double)c->q[j]);
    }
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 0x5u; /* enable, processor clock, no interrupt */
    c->systick_last = SYST_CVR;
    c->systick_on = 1;
}

/* Single producer (the application), single consumer (the control
 * interrupt): the producer writes only q_tail, the consumer only q_head;
 * each publishes its index after the data with a barrier, so no lock is
 * needed between the main loop and the interrupt. */
int hal_cm_push(hal_cm_ctx *c, hal_cmd_kind kind, const struct wt_job *job)
{
    const unsigned tail = c->q_tail, next = (tail + 1u) % HAL_CM_QUEUE;
    if (next == c->q_head) return -ENOSPC;
    c->queue[tail].kind = kind;
    c->queue[tail].seq = tail;
    c->queue[tail].job = job;
    __asm volatile("dmb" ::: "memory");
    c->q_tail = next;
    return 0;
}

static int now_ns(void *vctx, uint64_t *t)
{
    const hal_cm_ctx *c = vctx;
    *t = c->cycles * c->period_ns;
    return 0;
}

/* SysTick counts down; read often enough (< 2^24 ticks apart) it extends. */
static int perf_ns(void *vctx, uint64_t *t)
{
    hal_cm_ctx *c = vctx;
    const uint32_t now = SYST_CVR;
    c->systick_acc += (uint64_t)((c->systick_last - now) & 0xFFFFFFu);
    c->systick_last = now;
    *t = c->systick_acc * SYST_NS_PER_TICK;
    return 0;
}

static int read_sensors(void *vctx, hal_sensors *s)
{
    hal_cm_ctx *c = vctx;
    /* every field written (no memset of the whole sample: ~90 instructions
     * of the cycle on the Cortex-M4F) */
    s->t_ns = c->cycles * c->period_ns;
    s->seq = ++c->seq;
    s->n = c->r->n;
    s->flags = HAL_SENS_CURRENT;
    for (int j = 0; j < WT_MAX_JOINTS; ++j) {
        s->enc_counts[j] = j < c->r->n ? c->counts[j] : 0;
        s->current_A[j] = j < c->r->n ? c->i_A[j] : 0.0f;
    }
    s->force_N[0] = s->force_N[1] = s->force_N[2] = 0.0f;
    return 0;
}

static int write_outputs(void *vctx, const hal_outputs *o)
{
    hal_cm_ctx *c = vctx;
    c->out = *o;
    return 0;
}

static int poll_command(void *vctx, hal_command *out)
{
    hal_cm_ctx *c = vctx;
    const unsigned head = c->q_head;
    if (head == c->q_tail) return -EAGAIN;
    __asm volatile("dmb" ::: "memory");
    *out = c->queue[head];
    __asm volatile("dmb" ::: "memory");
    c->q_head = (head + 1u) % HAL_CM_QUEUE;
    return 0;
}

/* The loopback plant: one period of the commanded acceleration; the
 * armature currents the applied voltages drive through the motors' circuit
 * at that motion (L di/dt = u − R i − kw·gear·q̇, exact for the period's
 * mean rate), as the drives' current sensors would report them. */
static int wait_period(void *vctx)
{
    hal_cm_ctx *c = vctx;
    const float T = c->period_s;
    const int moving = !c->out.brake;
    float q0[WT_MAX_JOINTS];
    memcpy(q0, c->q, sizeof q0);
    wt_obs_predict_f32(c->r->n, c->q, c->qd, moving ? c->ctl->qdd_cmd : NULL, T);
    for (int j = 0; j < c->r->n; ++j) {
        if (!moving) c->qd[j] = 0.0f; /* braked */
        c->counts[j] = wt_q_to_enc(c->r, j, (double)c->q[j]); /* the drives' counts, plant side */
        const wt_motor *m = &c->r->j[j].motor;
        const float a = m->L_H > 0.0f ? expf(-m->R_ohm * T / m->L_H) : 0.0f;
        const float emf = m->kw_V_s_per_rad * m->gear * (c->q[j] - q0[j]) / T;
        c->i_A[j] = a * c->i_A[j] + (1.0f - a) * (c->out.u_V[j] - emf) / m->R_ohm;
    }
    ++c->cycles;
    return 0;
}

const hal_ops hal_cm_ops = {
    .now_ns = now_ns,
    .perf_ns = perf_ns,
    .read_sensors = read_sensors,
    .write_outputs = write_outputs,
    .poll_command = poll_command,
    .publish_status = NULL,
    .publish_telemetry = NULL,
    .wait_period = wait_period,
    .wall_ns = NULL,
};
