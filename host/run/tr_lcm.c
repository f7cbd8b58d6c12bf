/* tr_lcm.c — the LCM transport (transport.h): the controller
 * (`weldtrack ctrl --hal lcm`) and the simulator (`weldtrack sim --io lcm`)
 * as two child processes over LCM, this process the supervisor on the same
 * bus (docs/lcm.md, "The two-process system").
 *
 *  - network: a private network namespace when one can be made (netns.h),
 *    else (or with --lcm-url) this machine's network with TTL 0, said on stderr;
 *  - children: this binary, in their own process groups, torn down in order
 *    (the controller first, so it writes 0 V with brakes) — host/child.h;
 *  - commands on WELDTRACK_CTRL_CMD, heartbeats at 10 Hz; every status, in
 *    order, to the supervisor; acknowledged by ctrl_status_t.last_cmd_seq;
 *  - recording: every setpoint_t (the controller's cycle) with the true
 *    state from the joint_state_t it names; --log / --out DIR/run.lcmlog:
 *    every message on the bus as this process receives or sends it
 *    (lcm-logger's format and semantics). */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "child.h"
#include "netns.h"
#include "seamtrack.h"
#include "transport.h"
#include "wt_clock.h"
#include "wt_reason.h"
#include "wt_lcm_conv.h"
#include "wt_lcm_link.h"
#include "wt_lcm_log.h"

#define HEARTBEAT_US 100000       /* 10 Hz */
#define HEARTBEAT_TIMEOUT_S 2.0   /* the controller's heartbeat watchdog (wall time) */
#define DRAIN_S 2.0               /* after the end: wait this long for the last cycles' messages */
#define TEARDOWN_S 3.0            /* SIGTERM, then SIGKILL after this */
#define STQ 256                   /* statuses received, not yet handed to the supervisor */

typedef struct {
    double q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], fN;
    uint8_t have;
} truth_t;

typedef struct {
    wt_ctl_telemetry tm;
    int64_t js_seq;
} sp_rec;

typedef struct {
    wt_sup *sup;
    int n;
    char url[256];
    wt_lcm_link *l;
    wt_lcm_log *log;
    char logpath[4096];
    wt_child ch[2];                          /* [0] the controller, [1] the simulator: teardown order */
    int64_t next_hb;
    wt_lcm_ctrl_cmd start;                   /* START's parameters */
    wt_seqmap sent;                          /* link seq <-> the supervisor's */
    uint32_t ack;
    /* received */
    sp_rec *sp;
    size_t nsp, capsp;
    truth_t *js;                             /* by seq - 1 */
    size_t capjs;
    int64_t js_max_seq;
    int seen_js;
    wt_lcm_ctrl_status stq[STQ];
    unsigned st_head, st_len;
    uint64_t st_dropped;
    int64_t max_cycle;                       /* newest setpoint's cycle */
    wt_lcm_ctrl_status last;                 /* the last status handed out */
    int have_last;
    int oom;
    double wall0;                            /* open, wall s */
    wt_seamtrack_sim *stk;                   /* the actual part, to measure against (the sensor is the sim's) */
} lcm_t;

/* what the supervisor receives (and records, and logs) */
static const wt_lcm_kind rec_kinds[] = { WT_LCM_SETPOINT, WT_LCM_JOINT_STATE, WT_LCM_CTRL_STATUS, WT_LCM_MOTOR_CMD };
/* wt_sup_cmd -> ctrl_cmd_t.cmd */
static const int8_t cmd_code[] = { WT_LCM_CMD_ENABLE, WT_LCM_CMD_START, WT_LCM_CMD_STOP, WT_LCM_CMD_QUICK_STOP };

/* ------------------------------------------------------------------ rx */

static void rx_setpoint(lcm_t *t, const wt_lcm_setpoint *sp)
{
    if (t->nsp == t->capsp) {
        const size_t cap = t->capsp ? 2 * t->capsp : 65536;
        sp_rec *v = realloc(t->sp, cap * sizeof *v);
        if (!v) { t->oom = 1; return; }
        t->sp = v;
        t->capsp = cap;
    }
    sp_rec *r = &t->sp[t->nsp++];
    wt_lcm_to_telemetry(sp, &r->tm);
    r->js_seq = sp->joint_state_seq;
    if (sp->cycle > t->max_cycle) t->max_cycle = sp->cycle;
}

static void rx_joint_state(lcm_t *t, const wt_lcm_joint_state *js)
{
    t->seen_js = 1;
    if (js->seq < 1 || js->seq > (int64_t)1 << 40) return;
    const size_t i = (size_t)(js->seq - 1);
    if (i >= t->capjs) {
        size_t cap = t->capjs ? t->capjs : 65536;
        while (cap <= i) cap *= 2;
        truth_t *v = realloc(t->js, cap * sizeof *v);
        if (!v) { t->oom = 1; return; }
        memset(v + t->capjs, 0, (cap - t->capjs) * sizeof *v);
        t->js = v;
        t->capjs = cap;
    }
    truth_t *tr = &t->js[i];
    for (int j = 0; j < t->n && j < js->n_joints; ++j) {
        tr->q[j] = js->q[j];
        tr->qd[j] = js->qd[j];
    }
    tr->fN = js->normal_force_N;
    tr->have = js->n_joints == t->n;
    if (js->seq > t->js_max_seq) t->js_max_seq = js->seq;
}

static void on_rx(void *user, wt_lcm_kind kind, const void *msg)
{
    lcm_t *t = user;
    if (kind == WT_LCM_SETPOINT) {
        rx_setpoint(t, msg);
    } else if (kind == WT_LCM_JOINT_STATE) {
        rx_joint_state(t, msg);
    } else if (kind == WT_LCM_CTRL_STATUS) {
        if (t->st_len == STQ) { ++t->st_dropped; return; }
        t->stq[(t->st_head + t->st_len) % STQ] = *(const wt_lcm_ctrl_status *)msg;
        ++t->st_len;
    }
}

/* ------------------------------------------------------------------ open */

/* START carries the job message: everything the in-process run would give
 * the controller, seam file, torch, weave and force mode included. */
static int make_start(lcm_t *t)
{
    memset(&t->start, 0, sizeof t->start);
    char err[256];
    const int n = wt_host_job_encode(wt_sup_job(t->sup), t->start.job, sizeof t->start.job, err, sizeof err);
    if (n < 0) {
        wt_sup_error(t->sup, "--transport lcm: %s", err);
        return -1;
    }
    t->start.job_size = n;
    return 0;
}

static int open_link(lcm_t *t, const wt_run_opts *o)
{
    if (o->lcm_url) {
        snprintf(t->url, sizeof t->url, "%s", o->lcm_url);
    } else {
        char why[256];
        snprintf(t->url, sizeof t->url, "%s", WT_LCM_DEFAULT_URL);
        if (wt_private_netns(why, sizeof why) != 0)
            wt_sup_say(t->sup, "no private network namespace (%s): using %s on this machine's network", why, t->url);
    }
    /* the log: --log FILE, else --out DIR/run.lcmlog (both checked before) */
    if (o->log_path) snprintf(t->logpath, sizeof t->logpath, "%s", o->log_path);
    else if (o->out_dir) snprintf(t->logpath, sizeof t->logpath, "%s/run.lcmlog", o->out_dir);
    int rc;
    if (t->logpath[0] && (rc = wt_lcm_log_open(&t->log, t->logpath)) < 0) {
        wt_sup_error(t->sup, "%s: %s", t->logpath, strerror(-rc));
        return -1;
    }
    unsigned mask = 0;
    for (size_t i = 0; i < sizeof rec_kinds / sizeof rec_kinds[0]; ++i) mask |= WT_LCM_BIT(rec_kinds[i]);
    if ((rc = wt_lcm_link_open(&t->l, t->url, mask)) < 0) {
        wt_sup_error(t->sup, "cannot open LCM on %s: %s", t->url, strerror(-rc));
        return -1;
    }
    wt_lcm_link_set_rx_hook(t->l, on_rx, t);
    /* every cycle must be recorded: let LCM queue ~10 s of each stream while
     * this process is descheduled (the default, 30, is 3 ms) */
    for (size_t i = 0; i < sizeof rec_kinds / sizeof rec_kinds[0]; ++i) wt_lcm_link_set_queue(t->l, rec_kinds[i], 100000);
    if (t->log) wt_lcm_link_set_log(t->l, t->log);
    return 0;
}

/* The two command lines. Their numbers live in bufs (8 x 32 bytes). */
static void child_argv(lcm_t *t, const wt_run_opts *o, const char **sim_argv, const char **ctl_argv, char bufs[][32])
{
    const double T = 1.0 / o->rate_hz;
    snprintf(bufs[0], 32, "%.17g", o->rate_hz);
    snprintf(bufs[1], 32, "%.17g", T);
    snprintf(bufs[2], 32, "%.17g", T >= 1e-3 ? 1e-4 : T / 2.0); /* as in process */
    snprintf(bufs[3], 32, "%.17g", o->abort_err_m);
    snprintf(bufs[4], 32, "%.17g", o->start_tol_m);
    snprintf(bufs[5], 32, "%.17g", o->start_tol_rad);
    snprintf(bufs[6], 32, "%g", HEARTBEAT_TIMEOUT_S);
    const char *robot_flag = o->robot_is_file ? "--robot-file" : "--robot";
    int k = 0;
    const char *sv[] = { "weldtrack", "sim", robot_flag, o->robot_arg, "--io", "lcm", "--lockstep", "--lcm-url", t->url,
                         "--period", bufs[1], "--dt", bufs[2] };
    for (size_t i = 0; i < sizeof sv / sizeof sv[0]; ++i) sim_argv[k++] = sv[i];
    if (o->job.force_mode) {
        sim_argv[k++] = "--workpiece";
        sim_argv[k++] = wt_sup_job(t->sup)->spec_text;
    }
    if (o->sensor_spec) { /* the seam sensor lives with the plant (host/seamtrack.h) */
        sim_argv[k++] = "--track-seam";
        sim_argv[k++] = wt_sup_job(t->sup)->spec_text;
        sim_argv[k++] = "--track-sensor";
        sim_argv[k++] = o->sensor_spec;
        if (o->workpiece_spec) {
            sim_argv[k++] = "--track-part";
            sim_argv[k++] = o->workpiece_spec;
        }
    }
    sim_argv[k] = NULL;
    k = 0;
    const char *cv[] = { "weldtrack", "ctrl", "--hal", "lcm", robot_flag, o->robot_arg, "--lockstep", "--lcm-url", t->url,
                         "--rate", bufs[0], "--model-ee-mass", o->model_ee ? "on" : "off", "--heartbeat-timeout",
                         bufs[6] };
    for (size_t i = 0; i < sizeof cv / sizeof cv[0]; ++i) ctl_argv[k++] = cv[i];
    if (o->abort_err_m > 0) { ctl_argv[k++] = "--abort-error"; ctl_argv[k++] = bufs[3]; }
    if (o->start_tol_m > 0) { ctl_argv[k++] = "--start-tol"; ctl_argv[k++] = bufs[4]; }
    if (o->start_tol_rad > 0) { ctl_argv[k++] = "--start-tol-rad"; ctl_argv[k++] = bufs[5]; }
    if (o->dob_per_s >= 0) { /* --dob: the law's observer, as in process */
        snprintf(bufs[7], 32, "%.9g", o->dob_per_s);
        ctl_argv[k++] = "--dob";
        ctl_argv[k++] = o->dob_per_s > 0 ? bufs[7] : "off";
    }
    ctl_argv[k] = NULL;
}

static int lcm_open(wt_sup *s, void **out)
{
    lcm_t *t = calloc(1, sizeof *t);
    if (!t) { wt_sup_error(s, "out of memory"); return -1; }
    *out = t;
    t->sup = s;
    t->n = wt_sup_robot(s)->robot.n;
    t->wall0 = wt_mono_s();
    const wt_run_opts *o = wt_sup_opts(s);
    if (make_start(t) || open_link(t, o)) return -1;
    { /* the actual part, for seam_err_* from the plant's truth */
        wt_seamtrack_spec sp;
        char err[1024];
        if (wt_seamtrack_setup(wt_sup_robot(s), wt_sup_job(s), o->sensor_spec, o->workpiece_spec, &sp, err, sizeof err) ||
            (sp.has_sensor = 0, wt_seamtrack_sim_open(&sp, wt_sup_job(s), NULL, &t->stk, err, sizeof err))) {
            wt_sup_error(s, "seam tracking: %s", err);
            return -1;
        }
    }
    if (o->lcm_remote) {
        wt_sup_say(s, "lcm %s: supervising a controller and a simulator elsewhere on the network", t->url);
        return 0;
    }
    const char *sim_argv[24], *ctl_argv[32];
    char bufs[8][32];
    child_argv(t, o, sim_argv, ctl_argv, bufs);
    int rc = wt_child_spawn(&t->ch[1], "weldtrack sim", NULL, (char *const *)sim_argv, -1, -1);
    if (rc == 0) rc = wt_child_spawn(&t->ch[0], "weldtrack ctrl", NULL, (char *const *)ctl_argv, -1, -1);
    if (rc < 0) {
        wt_sup_error(s, "cannot start the %s: %s", t->ch[1].pid ? "controller" : "simulator", strerror(-rc));
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ poll, send */

static void to_status(lcm_t *t, const wt_lcm_ctrl_status *m, wt_sup_status *st)
{
    memset(st, 0, sizeof *st);
    st->state = m->state >= 0 && m->state < WT_CTL_STATE_COUNT ? (wt_ctl_state_id)m->state : WT_CTL_FAULT;
    st->phase = m->phase >= 0 && m->phase < WT_PH_COUNT ? (wt_ctl_phase)m->phase : WT_PH_IDLE;
    st->reason = m->reason >= 0 && m->reason < WT_R_COUNT ? (wt_ctl_reason)m->reason : WT_R_NONE;
    char bare[sizeof st->reason_text];
    wt_reason_text(st->reason, m->reason_joint, m->reason_value, bare, sizeof bare);
    if (st->reason != WT_R_NONE && !strcmp(bare, m->reason_text)) {
        /* the controller's bare text (not a verdict of its own): with units */
        const double *ep = m->track_err_pos_m, *er = m->track_err_rot_rad;
        wt_sup_reason_text(t->sup, st->reason, m->reason_joint, m->reason_value, sqrt(ep[0] * ep[0] + ep[1] * ep[1] + ep[2] * ep[2]),
                           m->has_orientation ? sqrt(er[0] * er[0] + er[1] * er[1] + er[2] * er[2]) : NAN, st->reason_text,
                           sizeof st->reason_text);
    } else {
        snprintf(st->reason_text, sizeof st->reason_text, "%s", m->reason_text);
    }
    st->t_s = 1e-6 * (double)m->utime;
    st->s_m = m->seam_s_m;
    st->length_m = m->seam_length_m;
    st->overruns = m->deadline_misses > 0 ? (uint64_t)m->deadline_misses : 0;
    st->ack = t->ack = wt_seqmap_ours(&t->sent, m->last_cmd_seq, t->ack);
    st->can_enable = (uint8_t)t->seen_js;
}

static int pop_status(lcm_t *t, wt_sup_status *st)
{
    if (!t->st_len) return 0;
    t->last = t->stq[t->st_head];
    t->have_last = 1;
    t->st_head = (t->st_head + 1) % STQ;
    --t->st_len;
    to_status(t, &t->last, st);
    return 1;
}

static void heartbeat(lcm_t *t)
{
    const int64_t now = wt_mono_us();
    if (now < t->next_hb) return;
    wt_lcm_heartbeat hb;
    memset(&hb, 0, sizeof hb);
    hb.utime = wt_wall_us();
    snprintf(hb.sender, sizeof hb.sender, "weldtrack run");
    hb.period_us = HEARTBEAT_US;
    hb.timeout_us = (int32_t)(HEARTBEAT_TIMEOUT_S * 1e6);
    wt_lcm_publish(t->l, WT_LCM_HEARTBEAT, &hb, NULL);
    t->next_hb = now + HEARTBEAT_US;
}

static void reap(lcm_t *t)
{
    for (int i = 0; i < 2; ++i)
        if (wt_child_reap(&t->ch[i])) {
            char buf[300];
            wt_child_describe(&t->ch[i], buf, sizeof buf);
            wt_sup_lost(t->sup, i == 0 ? WT_SUP_CONTROLLER : WT_SUP_PLANT, buf);
        }
}

static int lcm_poll(void *vt, wt_sup_status *st)
{
    lcm_t *t = vt;
    if (pop_status(t, st)) return 1;
    const int rc = wt_lcm_link_poll(t->l, 5000);
    if (rc < 0) {
        wt_sup_error(t->sup, "LCM receive failed: %s", strerror(-rc));
        return -1;
    }
    if (t->oom) {
        wt_sup_error(t->sup, "out of memory recording the run");
        return -1;
    }
    heartbeat(t);
    reap(t);
    return pop_status(t, st);
}

static int lcm_send(void *vt, wt_sup_cmd cmd, uint32_t seq)
{
    lcm_t *t = vt;
    wt_lcm_ctrl_cmd c;
    if (cmd == WT_SUP_START) {
        c = t->start;
    } else {
        memset(&c, 0, offsetof(wt_lcm_ctrl_cmd, job)); /* no job: the header only */
    }
    c.cmd = cmd_code[cmd];
    c.utime = wt_wall_us();
    int64_t lseq = 0;
    if (wt_lcm_publish(t->l, WT_LCM_CTRL_CMD, &c, &lseq) < 0) return -1;
    wt_seqmap_add(&t->sent, lseq, seq);
    return 0;
}

/* ------------------------------------------------------------------ finish */

/* The last cycles' messages: up to the last status's cycle and the state it read. */
static void drain(lcm_t *t)
{
    if (!t->have_last || t->last.cycles <= 0) return;
    const int64_t end_cycle = t->last.cycles;
    const double t0 = wt_mono_s();
    while (wt_mono_s() - t0 < DRAIN_S && (t->ch[0].alive || wt_sup_opts(t->sup)->lcm_remote)) {
        if (t->max_cycle >= end_cycle) {
            const sp_rec *lastrec = NULL;
            for (size_t i = t->nsp; i-- > 0;)
                if ((int64_t)t->sp[i].tm.cycle == end_cycle) {
                    lastrec = &t->sp[i];
                    break;
                }
            if (!lastrec || lastrec->js_seq <= t->js_max_seq) break;
        }
        if (wt_lcm_link_poll(t->l, 5000) < 0) break;
    }
}

/* Every cycle up to the end with the state it read. Cycles before the
 * plant's first answer have no sample (the controller cycles DISABLED while
 * the simulator starts): not recorded; later ones without a true state
 * follow a lockstep timeout. */
static int records(lcm_t *t, size_t *before_plant, size_t *no_truth, size_t *n)
{
    const wt_robot *r = &wt_sup_robot(t->sup)->robot;
    const int64_t end_cycle = t->have_last ? t->last.cycles : -1;
    for (size_t i = 0; i < t->nsp; ++i) {
        const sp_rec *p = &t->sp[i];
        if (end_cycle > 0 && (int64_t)p->tm.cycle > end_cycle) continue;
        const truth_t *tr = p->js_seq >= 1 && (size_t)(p->js_seq - 1) < t->capjs ? &t->js[p->js_seq - 1] : NULL;
        if (!tr || !tr->have) {
            if (*n == 0) ++*before_plant;
            else ++*no_truth;
            continue;
        }
        wt_run_rec rec;
        wt_run_rec_make(r, &p->tm, tr->q, tr->qd, tr->fN, &rec);
        wt_seamtrack_sim_measure(t->stk, &rec);
        if (wt_sup_record(t->sup, &rec) < 0) return -1;
        ++*n;
    }
    return 0;
}

static void link_stats(lcm_t *t, size_t n, size_t before_plant, size_t no_truth)
{
    wt_lcm_rx_stats sp, js, st;
    wt_lcm_rx_stats_get(t->l, WT_LCM_SETPOINT, &sp);
    wt_lcm_rx_stats_get(t->l, WT_LCM_JOINT_STATE, &js);
    wt_lcm_rx_stats_get(t->l, WT_LCM_CTRL_STATUS, &st);
    const wt_lcm_ctrl_status *m = &t->last;
    const double wall = wt_mono_s() - t->wall0;
    wt_sup_say(t->sup,
               "lcm %s: %zu cycles recorded (%zu before the plant's first answer, %zu without a true state after it); "
               "controller: %lld lockstep timeouts, %lld joint states lost, %lld stale; supervisor rx: setpoint lost %llu "
               "/ out of order %llu, joint_state lost %llu / %llu, status lost %llu / %llu, %llu statuses dropped; %.0f "
               "exchanges/s",
               t->url, n, before_plant, no_truth, (long long)m->lockstep_timeouts, (long long)m->joint_state_lost,
               (long long)m->joint_state_stale, (unsigned long long)sp.lost, (unsigned long long)sp.out_of_order,
               (unsigned long long)js.lost, (unsigned long long)js.out_of_order, (unsigned long long)st.lost,
               (unsigned long long)st.out_of_order, (unsigned long long)t->st_dropped,
               wall > 0 ? (double)m->cycles / wall : 0.0);
}

static int copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb");
    if (!a) return -errno;
    FILE *b = fopen(to, "wb");
    if (!b) {
        const int e = errno;
        fclose(a);
        return -e;
    }
    char buf[65536];
    size_t k;
    int rc = 0;
    while ((k = fread(buf, 1, sizeof buf, a)) > 0)
        if (fwrite(buf, 1, k, b) != k) rc = -EIO;
    fclose(a);
    if (fclose(b) != 0) rc = -EIO;
    return rc;
}

static int close_log(lcm_t *t)
{
    const wt_run_opts *o = wt_sup_opts(t->sup);
    int rc = wt_lcm_log_close(t->log);
    t->log = NULL;
    if (rc < 0) {
        wt_sup_error(t->sup, "%s: %s", t->logpath, strerror(-rc));
        return -1;
    }
    if (o->log_path && o->out_dir) {
        char path[4200];
        snprintf(path, sizeof path, "%s/run.lcmlog", o->out_dir);
        if ((rc = copy_file(o->log_path, path)) < 0) {
            wt_sup_error(t->sup, "%s: %s", path, strerror(-rc));
            return -1;
        }
    }
    return 0;
}

static int lcm_finish(void *vt)
{
    lcm_t *t = vt;
    drain(t);
    wt_child_teardown(t->ch, 2, TEARDOWN_S); /* never-started children are skipped */
    size_t before = 0, no_truth = 0, n = 0;
    const int rc = records(t, &before, &no_truth, &n);
    link_stats(t, n, before, no_truth);
    wt_seamtrack_sim_summary(t->stk, NULL, wt_sup_summary(t->sup)); /* seam_err_* from the plant's truth */
    if (t->have_last && wt_sup_opts(t->sup)->sensor_spec) { /* the controller's counts, from its last status */
        wt_run_summary *m = wt_sup_summary(t->sup);
        m->correction_max_m = t->last.seam_corr_max_m;
        m->sensor_profiles = (double)t->last.seam_msgs;
        m->sensor_features = (double)t->last.seam_features;
        m->sensor_rejected = (double)t->last.seam_rejected;
        m->sensor_dropped = (double)t->last.seam_dropped; /* late; the sensor's own losses are the sim's */
    }
    wt_lcm_link_set_log(t->l, NULL);
    const int lrc = close_log(t);
    return rc < 0 || lrc < 0 ? -1 : 0;
}

static void lcm_close(void *vt)
{
    lcm_t *t = vt;
    if (!t) return;
    wt_child_teardown(t->ch, 2, TEARDOWN_S);
    wt_lcm_link_close(t->l);
    wt_lcm_log_close(t->log);
    wt_seamtrack_sim_close(t->stk);
    free(t->sp);
    free(t->js);
    free(t);
}

const wt_transport wt_transport_lcm = {
    .name = "lcm",
    .summary = "`weldtrack ctrl --hal lcm` and `weldtrack sim --io lcm` as two processes over LCM",
    .first_status_s = 20.0, /* the controller must speak within this ... */
    .silence_s = 15.0,      /* ... and never be silent longer (a dead plant: 20 cycles x 0.2 s) */
    .reach_by_controller = 1,
    .log_live = 1,
    .out_lcmlog_live = 1,
    .seam_sensor = 1,
    .open = lcm_open,
    .poll = lcm_poll,
    .send = lcm_send,
    .finish = lcm_finish,
    .close = lcm_close,
};
