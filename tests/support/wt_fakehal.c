/* wt_fakehal.c — a fake HAL with an ideal plant (wt_fakehal.h). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <string.h>

#include "wt_fakehal.h"
#include "wt_obs.h"

/* 1 when operation op fails this call (and counts the call). */
static int failing(wt_fake *f, wt_fake_op op)
{
    ++f->calls[op];
    if (f->fail[op] < 0) return 1;
    if (f->fail[op] > 0) {
        --f->fail[op];
        return 1;
    }
    return 0;
}

static int rc_of(const wt_fake *f) { return f->fail_rc ? f->fail_rc : -EIO; }

static int f_now(void *ctx, uint64_t *t)
{
    wt_fake *f = ctx;
    if (failing(f, FH_NOW)) return rc_of(f);
    *t = f->t_ns;
    return 0;
}

static int f_wall(void *ctx, uint64_t *t)
{
    wt_fake *f = ctx;
    if (failing(f, FH_WALL)) return rc_of(f);
    *t = f->wall_ns;
    return 0;
}

static int f_perf(void *ctx, uint64_t *t)
{
    wt_fake *f = ctx;
    /* the cycle starts with the control clock; a second call in the same
     * period is its end, exec_ns later */
    const int end = f->perf_begun && f->perf_t == f->t_ns;
    f->perf_begun = 1;
    f->perf_t = f->t_ns;
    if (failing(f, FH_PERF)) return rc_of(f);
    *t = end ? f->t_ns + f->exec_ns : f->t_ns;
    return 0;
}

/* Soak: a random sample — valid, or with garbage in one field. */
static void garbage_sample(wt_fake *f, hal_sensors *s)
{
    if (!(wt_rng_uniform(&f->rng, 0, 1000) < (double)f->garbage)) return;
    const double p = wt_rng_uniform(&f->rng, 0, 0.12);
    const int j = (int)(wt_rng_u64(&f->rng) % (uint64_t)f->r->n);
    static const float odd[] = { NAN, INFINITY, -INFINITY, 1e30f, -1e30f, 1e-40f, 0.0f, 60.0f, -3000.0f };
    const float v = odd[wt_rng_u64(&f->rng) % (sizeof odd / sizeof odd[0])];
    if (p < 0.03) s->enc_counts[j] = (int32_t)(uint32_t)wt_rng_u64(&f->rng);
    else if (p < 0.05) s->enc_counts[j] += (int32_t)(wt_rng_u64(&f->rng) % 200) - 100;
    else if (p < 0.07) s->current_A[j] = v;
    else if (p < 0.09) s->force_N[wt_rng_u64(&f->rng) % 3] = v;
    else if (p < 0.10) s->n = (uint8_t)wt_rng_u64(&f->rng);
    else if (p < 0.11) s->flags = (uint32_t)wt_rng_u64(&f->rng);
    else if (p < 0.12) s->seq = f->seq - 1; /* a repeated sample */
}

/* The armature currents now: the circuit driven by the last outputs over
 * the motion since the last sample (whatever moved the joint: the plant, or
 * the test), exact for that interval's mean rate. */
static void electrical(wt_fake *f)
{
    const double T = f->T_s;
    for (int j = 0; j < f->r->n; ++j) {
        const wt_motor *m = &f->r->j[j].motor;
        const double ad = m->L_H > 0.0f ? exp(-(double)m->R_ohm * T / (double)m->L_H) : 0.0;
        const double emf = (double)m->kw_V_s_per_rad * (double)m->gear * (f->q[j] - f->q_read[j]) / T;
        const double u = f->late_outputs ? (double)f->out_prev.u_V[j] : (double)f->out.u_V[j];
        f->i_A[j] = ad * f->i_A[j] + (1.0 - ad) * (u - emf) / (double)m->R_ohm;
        f->q_read[j] = f->q[j];
    }
}

static int f_read(void *ctx, hal_sensors *s)
{
    wt_fake *f = ctx;
    if (failing(f, FH_READ)) return rc_of(f);
    if (f->drop) return -EAGAIN;
    memset(s, 0, sizeof *s);
    s->t_ns = f->t_ns;
    s->seq = ++f->seq;
    s->n = f->r->n;
    s->flags = f->no_current ? HAL_SENS_FORCE : HAL_SENS_CURRENT | HAL_SENS_FORCE;
    electrical(f);
    for (int j = 0; j < f->r->n; ++j) {
        if (!(f->freeze_mask & (1u << j))) f->frozen[j] = wt_q_to_enc(f->r, j, f->q[j]) + f->count_offset[j];
        s->enc_counts[j] = f->frozen[j];
        s->current_A[j] = (float)f->i_A[j];
    }
    for (int k = 0; k < 3; ++k) s->force_N[k] = (float)f->force_N[k];
    if (f->nan_current) s->current_A[f->nan_joint] = NAN;
    if (f->garbage) garbage_sample(f, s);
    return 0;
}

static int at_rest_state(wt_ctl_state_id s)
{
    return s == WT_CTL_DISABLED || s == WT_CTL_READY || s == WT_CTL_FAULT;
}

static int f_write(void *ctx, const hal_outputs *o)
{
    wt_fake *f = ctx;
    const int n = f->r->n;
    for (int j = 0; j < n; ++j) {
        assert_true(isfinite(o->u_V[j]));
        assert_true(fabsf(o->u_V[j]) <= f->r->j[j].motor.supply_V);
    }
    if (f->ctl) {
        const wt_ctl_state_id st = f->ctl->state;
        if (at_rest_state(st)) {
            for (int j = 0; j < n; ++j) assert_true(o->u_V[j] == 0.0f);
            assert_int_equal(o->brake, (1u << n) - 1u);
            assert_int_equal(o->arc_on, 0);
        }
        if (o->arc_on)
            assert_true(st == WT_CTL_TRACKING &&
                        (f->ctl->phase == WT_PH_WELD || (f->ctl->phase == WT_PH_ARC_START && f->ctl->t_settled_s >= 0.0f)));
    }
    if (f->check_outputs) {
        check_expected(o->brake);
        check_expected(o->arc_on);
    }
    if (failing(f, FH_WRITE)) return rc_of(f);
    f->out_prev = f->out;
    f->out = *o;
    ++f->outs;
    return 0;
}

static int f_poll(void *ctx, hal_command *c)
{
    wt_fake *f = ctx;
    if (failing(f, FH_POLL)) return rc_of(f);
    if (f->qn == 0) return -EAGAIN;
    *c = f->queue[0];
    memmove(f->queue, f->queue + 1, (size_t)(f->qn - 1) * sizeof f->queue[0]);
    --f->qn;
    return 0;
}

static int f_status(void *ctx, const struct wt_ctl_status *st)
{
    wt_fake *f = ctx;
    if (failing(f, FH_STATUS)) return rc_of(f);
    f->last_status = st;
    ++f->statuses;
    return 0;
}

static int f_telemetry(void *ctx, const struct wt_ctl_telemetry *tm)
{
    wt_fake *f = ctx;
    (void)tm;
    if (failing(f, FH_TELEMETRY)) return rc_of(f);
    ++f->telemetries;
    return 0;
}

const hal_ops wt_fake_ops = { .now_ns = f_now,
                              .perf_ns = f_perf,
                              .read_sensors = f_read,
                              .write_outputs = f_write,
                              .poll_command = f_poll,
                              .publish_status = f_status,
                              .publish_telemetry = f_telemetry,
                              .wall_ns = f_wall };

const hal_ops wt_fake_ops_min = { .now_ns = f_now, .read_sensors = f_read, .write_outputs = f_write, .poll_command = f_poll };

void wt_fake_init(wt_fake *f, const wt_robot *r, const wt_ctl *ctl, double T_s)
{
    memset(f, 0, sizeof *f);
    f->r = r;
    f->ctl = ctl;
    f->T_s = T_s;
    f->exec_ns = 20000; /* 20 µs */
    f->t_ns = 1000000000ull;
    f->wall_ns = 5000000000ull;
    f->out.brake = (uint8_t)((1u << r->n) - 1u);
    for (int j = 0; j < r->n; ++j) f->q[j] = f->q_read[j] = r->j[j].q_home;
    wt_rng_seed(&f->rng, 1);
}

void wt_fake_push(wt_fake *f, hal_cmd_kind k, const wt_job *job)
{
    const hal_command c = { k, 0, job };
    assert_true(f->qn < WT_FAKE_QUEUE);
    f->queue[f->qn++] = c;
}

void wt_fake_plant(wt_fake *f)
{
    const double T = f->T_s;
    const int moving = !f->out.brake && f->ctl;
    for (int j = 0; j < f->r->n; ++j) {
        if (f->scripted & (1u << j)) continue;
        const double a = moving ? (double)f->ctl->qdd_cmd[j] : 0.0;
        f->q[j] += T * f->qd[j] + 0.5 * T * T * a;
        f->qd[j] = moving ? f->qd[j] + T * a : 0.0;
    }
    const uint64_t dt = (uint64_t)llround(T * 1e9);
    f->t_ns += dt;
    f->wall_ns += dt;
}

void wt_fake_set_q(wt_fake *f, const float q[])
{
    for (int j = 0; j < f->r->n; ++j) {
        f->q[j] = f->q_read[j] = q[j];
        f->qd[j] = 0.0;
        f->i_A[j] = 0.0;
    }
}

int wt_fake_outputs_safe(const wt_fake *f)
{
    if (f->out.brake != (1u << f->r->n) - 1u || f->out.arc_on) return 0;
    for (int j = 0; j < f->r->n; ++j)
        if (!(f->out.u_V[j] == 0.0f)) return 0;
    return 1;
}

void wt_fake_fx_setup(wt_fake_fx *x, const char *robot, const char *seam, int force, const wt_ctl_cfg *cfg)
{
    memset(x, 0, sizeof *x);
    wt_test_preset(robot, &x->d);
    if (cfg) x->cfg = *cfg;
    else wt_ctl_default_cfg(&x->cfg);
    wt_fake_init(&x->f, &x->d.robot, &x->c, x->cfg.period_s);
    x->hal.ops = &wt_fake_ops;
    x->hal.ctx = &x->f;
    assert_int_equal(wt_ctl_init(&x->c, &x->d.robot, &x->cfg), WT_OK);
    char err[512];
    if (wt_seamspec_parse(seam, NULL, &x->sp, err, sizeof err) != 0) fail_msg("%s: %s", seam, err);
    wt_seamspec_place_default(&x->sp, x->d.robot.work_origin);
    if (wt_seamspec_init_f32(&x->sp, &x->seam, x->table, WT_FAKE_FX_NODES, err, sizeof err) != 0)
        fail_msg("%s: %s", seam, err);
    x->job.seam = &x->seam;
    x->job.travel.v_m_s = 0.01f;
    x->job.travel.a_m_s2 = 0.1f;
    x->job.travel.j_m_s3 = 1.0f;
    x->job.torch = x->sp.torch32;
    x->job.weave.shape = WT_WEAVE_NONE;
    if (force) {
        x->job.force_mode = 1;
        wt_contact_params_default(&x->job.contact);
        x->job.contact.N_pr_N = 40.0f;
        x->job.contact.v_pr_m_s = 0.01f;
        x->job.contact.N_max_N = 180.0f;
        x->job.contact.coulomb_ref = 1;
        x->job.standoff_m = 0.005f;
        x->job.clearance_m = 0.03f;
    }
}

void wt_fake_fx_copy(wt_fake_fx *dst, const wt_fake_fx *src)
{
    memcpy(dst, src, sizeof *dst);
    dst->hal.ctx = &dst->f;
    dst->f.ctl = &dst->c;
    dst->f.r = dst->c.robot = &dst->d.robot;
    dst->job.seam = &dst->seam;
    dst->c.job.seam = &dst->seam;
    dst->seam.table = dst->table;
    for (int k = 0; k < dst->f.qn; ++k)
        if (dst->f.queue[k].job) dst->f.queue[k].job = &dst->job;
}
