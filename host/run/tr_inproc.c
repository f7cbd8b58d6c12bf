/* tr_inproc.c — the in-process transport (transport.h): the controller
 * (firmware/wt_ctl.h) and the simulated arm (sim/) in this process, joined
 * by the in-process HAL back end (hal/sim/hal_sim.h) in lockstep. One poll =
 * one control cycle: the plant advances one period with the last outputs,
 * the controller runs its cycle on the new sample, the cycle is recorded
 * with the simulator's true state of that sample. Deterministic. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctlcfg.h"
#include "hal_sim.h"
#include "job_sim.h"
#include "seamtrack.h"
#include "sim.h"
#include "transport.h"
#include "wt_linalg.h"
#include "wt_reason.h"

typedef struct {
    wt_sup *sup;
    const wt_robot *r;
    wt_sim *sim;
    hal_sim_ctx hs;
    hal_t hal;
    wt_ctl ctl;
    int stepped;           /* a cycle has run: the plant advances before the next */
    wt_seamtrack_sim *stk; /* the actual part and the seam sensor (--workpiece, --sensor), or NULL */
    hal_sim_seam seam;     /* the seam sensor's side of the HAL */
    uint32_t last_sent;    /* seq of the last command queued */
} inproc_t;

/* wt_sup_cmd -> the HAL's command */
static const hal_cmd_kind hal_kind[] = { HAL_CMD_ENABLE, HAL_CMD_START, HAL_CMD_STOP, HAL_CMD_QUICK_STOP };

static int ip_open(wt_sup *s, void **out)
{
    const wt_robot_desc *d = wt_sup_robot(s);
    const wt_run_opts *o = wt_sup_opts(s);
    inproc_t *t = calloc(1, sizeof *t);
    if (!t) { wt_sup_error(s, "out of memory"); return -1; }
    *out = t;
    t->sup = s;
    t->r = &d->robot;
    wt_sim_config sc;
    wt_sim_config_default(&sc);
    sc.period_s = 1.0 / o->rate_hz;
    sc.dt_s = sc.period_s >= 1e-3 ? 1e-4 : sc.period_s / 2;
    wt_plantspec_apply_sim(&o->plant, &sc); /* --plant: stiction, encoder noise */
    char err[512];
    /* --plant: the simulated arm is the perturbed copy of the robot */
    if (wt_sim_create(o->plant_desc ? o->plant_desc : d, &sc, &t->sim, err, sizeof err) < 0) {
        wt_sup_error(s, "simulator: %s", err);
        return -1;
    }
    const wt_host_job *hj = wt_sup_job(s);
    if (hj->job.force_mode && wt_host_job_sim_edge(t->sim, hj) < 0) {
        wt_sup_error(s, "simulator: cannot install the workpiece edge");
        return -1;
    }
    hal_sim_init(&t->hs, t->sim);
    t->hal = hal_sim_hal(&t->hs);
    wt_seamtrack_spec sp;
    if (wt_seamtrack_setup(d, wt_sup_job(s), o->sensor_spec, o->workpiece_spec, &sp, err, sizeof err) ||
        wt_seamtrack_sim_open(&sp, wt_sup_job(s), t->sim, &t->stk, err, sizeof err)) {
        wt_sup_error(s, "seam tracking: %s", err);
        return -1;
    }
    if (sp.has_sensor && hal_sim_attach_seam(&t->hs, &t->seam, wt_seamtrack_sim_laser(t->stk), &sp.feat) < 0) {
        wt_sup_error(s, "seam tracking: the extractor refused its configuration");
        return -1;
    }
    /* --dob: < 0 the default, 0 off, > 0 the rate (ctlcfg: 0 the default, < 0 off) */
    const double dob = o->dob_per_s < 0 ? 0.0 : o->dob_per_s == 0 ? -1.0 : o->dob_per_s;
    const wt_ctlcfg_args a = { o->rate_hz, o->model_ee, 0, o->abort_err_m, o->start_tol_m, o->start_tol_rad, 0, dob };
    wt_ctl_cfg cfg;
    wt_ctlcfg_build(&a, &cfg);
    if (wt_ctl_init(&t->ctl, t->r, &cfg) != WT_OK) {
        wt_sup_error(s, "controller: invalid configuration for robot %s", d->name);
        return -1;
    }
    return 0;
}

static int ip_poll(void *vt, wt_sup_status *st)
{
    inproc_t *t = vt;
    if (t->stepped) {
        const int w = t->hal.ops->wait_period(t->hal.ctx);
        if (w < 0) {
            wt_sup_error(t->sup, "simulator step failed: %s", wt_sim_strerror(w));
            return -1;
        }
    }
    wt_sim_truth tr;
    wt_sim_truth_get(t->sim, &tr);
    wt_sim_sensors ss;
    wt_sim_read(t->sim, &ss);
    if (wt_ctl_step(&t->ctl, &t->hal) != WT_OK) {
        wt_sup_error(t->sup, "the control cycle refused its arguments");
        return -1;
    }
    t->stepped = 1;
    wt_run_rec rec;
    wt_run_rec_make(t->r, wt_ctl_get_telemetry(&t->ctl), tr.q, tr.qd, ss.normal_force_N, &rec);
    wt_seamtrack_sim_measure(t->stk, &rec);
    if (wt_sup_record(t->sup, &rec) < 0) return -1;
    const wt_ctl_status *cs = wt_ctl_get_status(&t->ctl);
    memset(st, 0, sizeof *st);
    st->state = cs->state;
    st->phase = cs->phase;
    st->reason = cs->reason;
    {
        const wt_robot_desc *d = wt_sup_robot(t->sup);
        const int j = cs->reason_joint;
        wt_reason_text_units(cs, &t->ctl.cfg, t->r, j >= 0 && j < t->r->n ? d->joint_name[j] : NULL, st->reason_text,
                             sizeof st->reason_text);
    }
    st->t_s = cs->t_s;
    st->s_m = cs->s_m;
    st->length_m = cs->length_m;
    st->overruns = cs->overruns;
    st->ack = t->last_sent - t->hs.q_len; /* the commands are consecutive and consumed in order */
    st->can_enable = 1;
    return 1;
}

static int ip_send(void *vt, wt_sup_cmd cmd, uint32_t seq)
{
    inproc_t *t = vt;
    const hal_command c = { hal_kind[cmd], seq, cmd == WT_SUP_START ? &wt_sup_job(t->sup)->job : NULL };
    if (hal_sim_push(&t->hs, &c) < 0) return -1;
    t->last_sent = seq;
    return 0;
}

static int ip_inject(void *vt, const wt_inject *in)
{
    inproc_t *t = vt;
    int rc = 0;
    if (in->kind == WT_INJ_PAYLOAD) {
        wt_inertial pl = t->r->payload;
        pl.mass_kg = (float)in->v[0];
        rc = wt_sim_set_payload(t->sim, &pl);
    } else if (in->kind == WT_INJ_OFFSET || in->kind == WT_INJ_ROT) {
        /* the workpiece moves. In force mode the simulator's contact edge moves
         * with it; the other seams have no part in the simulator: the summary
         * carries the seam along (wt_run_seam_errors) */
        const wt_host_job *hj = wt_sup_job(t->sup);
        if (hj->job.force_mode) {
            const wt_run_opts *o = wt_sup_opts(t->sup);
            double M0[16], M1[16], Mi[16], D[16];
            wt_run_wp_motion(hj, o->inject, o->ninject, in->t_s - 1e-9, M0);
            wt_run_wp_motion(hj, o->inject, o->ninject, in->t_s, M1);
            wt_tf_inv_f64(M0, Mi);
            wt_tf_mul_f64(M1, Mi, D);
            rc = wt_sim_move_workpiece(t->sim, D);
        }
    } else if (in->kind == WT_INJ_DROPOUT) {
        rc = wt_sim_set_encoder_dropout(t->sim, (uint32_t)in->v[0], 0);
    } else if (in->kind == WT_INJ_FREEZE) {
        rc = wt_sim_set_encoder_dropout(t->sim, (1u << t->r->n) - 1u, 1);
    } else if (in->kind == WT_INJ_JUMP) {
        rc = wt_sim_set_encoder_jump(t->sim, (int)in->v[0], (int64_t)in->v[1]);
    } else if (in->kind == WT_INJ_SENSOR_DROPOUT) {
        if (wt_seamtrack_sim_laser(t->stk)) wt_laser_set_silent(wt_seamtrack_sim_laser(t->stk), 1);
        else rc = -EINVAL;
    }
    if (rc < 0) {
        char msg[200];
        snprintf(msg, sizeof msg, "--inject at %.3f s: the simulator refused it: %s", in->t_s, wt_sim_strerror(rc));
        wt_sup_note_fault(t->sup, msg);
        wt_sup_say(t->sup, "%s", msg);
    }
    return rc;
}

static int ip_finish(void *vt)
{
    inproc_t *t = vt; /* every cycle was recorded as it ran */
    wt_seamtrack_sim_summary(t->stk, wt_ctl_get_status(&t->ctl), wt_sup_summary(t->sup));
    return 0;
}

static void ip_close(void *vt)
{
    inproc_t *t = vt;
    if (!t) return;
    wt_seamtrack_sim_close(t->stk); /* detaches the scanner from the sim first */
    if (t->sim) wt_sim_destroy(t->sim);
    free(t);
}

const wt_transport wt_transport_inproc = {
    .name = "inproc",
    .summary = "controller and simulator in this process, lockstep (hal/sim)",
    .seam_sensor = 1,
    .open = ip_open,
    .poll = ip_poll,
    .send = ip_send,
    .inject = ip_inject,
    .finish = ip_finish,
    .close = ip_close,
};
