/* sup.c — the supervisor of `weldtrack run`: the run's life cycle, written
 * once for every transport (transport.h, docs/run.md).
 *
 *   ENABLE   when the controller is DISABLED and can be enabled (again, 0.5 s
 *            after the last one was handled and left it DISABLED: the
 *            controller refuses without a sensor sample)
 *   START    with the job when READY; acknowledged -> TRACKING: running; or
 *            READY with a refusal reason (or 0.5 s without motion): refused
 *   STOP     once the controller time passes --duration
 *   the end  READY after the weld: completed / stopped (a stop was asked) /
 *            aborted (the controller's own reason); FAULT: fault; the
 *            controller time beyond the limit: timeout; SIGINT/SIGTERM:
 *            interrupted; a dead or silent controller: fault; the
 *            supervisor's own failure: error
 * The time limit: --duration + 20 s, or the job's duration (4·L/v when the
 * time law has none: force mode) + 75 s, of controller time. */
#include "sup.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "ctlcfg.h"
#include "stopsig.h"
#include "wt_clock.h"
#include "wt_reason.h"

#define ENABLE_EVERY_S 0.5   /* ENABLE again while the controller stays DISABLED */
#define START_WAIT_S 0.5     /* START acknowledged but no motion for this long: refused */
#define PLANT_LOST_S 15.0    /* the plant died: the controller must fault within this */
#define PROGRESS_TTY_S 0.2   /* the \r line on a terminal */
#define PROGRESS_LOG_S 5.0   /* a whole line otherwise (CI logs) */

/* ------------------------------------------------------------------ what transports ask */

const wt_robot_desc *wt_sup_robot(const wt_sup *s) { return s->d; }
const wt_run_opts *wt_sup_opts(const wt_sup *s) { return s->o; }
wt_host_job *wt_sup_job(const wt_sup *s) { return s->hj; }
wt_run_summary *wt_sup_summary(wt_sup *s) { return &s->sum; }

void wt_sup_reason_text(const wt_sup *s, wt_ctl_reason reason, int joint, double value, double err_pos_m,
                        double err_rot_rad, char *buf, size_t n)
{
    const wt_run_opts *o = s->o;
    const wt_robot_desc *d = s->d;
    /* the options the controller process is started with (its tolerances) */
    const wt_ctlcfg_args a = { o->rate_hz, o->model_ee, 0, o->abort_err_m, o->start_tol_m, o->start_tol_rad, 0, 0 };
    wt_ctl_cfg cfg;
    wt_ctlcfg_build(&a, &cfg);
    wt_ctl_status st;
    memset(&st, 0, sizeof st);
    st.reason = reason;
    st.reason_joint = (int8_t)(joint >= 0 && joint < d->robot.n ? joint : -1);
    st.reason_value = (float)value;
    st.err_pos_m = (float)err_pos_m;
    st.err_rot_rad = (float)err_rot_rad;
    wt_reason_text_units(&st, &cfg, &d->robot, st.reason_joint >= 0 ? d->joint_name[st.reason_joint] : NULL, buf, n);
}

void wt_sup_note_fault(wt_sup *s, const char *text)
{
    wt_run_summary *m = &s->sum;
    if (!text || !text[0]) return;
    const size_t cap = sizeof m->faults[0];
    for (int i = 0; i < m->nfaults; ++i)
        if (!strncmp(m->faults[i], text, cap - 4)) return;
    if (m->nfaults == WT_RUN_MAX_FAULTS) return;
    char *f = m->faults[m->nfaults++];
    if (strlen(text) < cap) snprintf(f, cap, "%s", text);
    else snprintf(f, cap, "%.*s...", (int)(cap - 4), text); /* the whole text is in "reason" and the log */
}

static void end(wt_sup *s, const char *status, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void end(wt_sup *s, const char *status, const char *fmt, ...)
{
    if (s->ended) return;
    s->ended = 1;
    s->sum.status = status;
    if (fmt) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(s->sum.reason, sizeof s->sum.reason, fmt, ap);
        va_end(ap);
    }
}

/* An end the transport reports, said on stderr too. */
static void end_said(wt_sup *s, const char *status, const char *fmt, va_list ap) __attribute__((format(printf, 3, 0)));
static void end_said(wt_sup *s, const char *status, const char *fmt, va_list ap)
{
    char buf[sizeof s->sum.reason];
    vsnprintf(buf, sizeof buf, fmt, ap);
    cli_err("run", "%s", buf);
    if (s->ended && !strcmp(status, "error")) {
        /* a failure after the end (records, teardown): the run's result is unknown */
        s->sum.status = "error";
        snprintf(s->sum.reason, sizeof s->sum.reason, "%s", buf);
        return;
    }
    end(s, status, "%s", buf); /* nothing once ended */
}

void wt_sup_error(wt_sup *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    end_said(s, "error", fmt, ap);
    va_end(ap);
}

void wt_sup_refused(wt_sup *s, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    end_said(s, "refused", fmt, ap);
    va_end(ap);
}

void wt_sup_lost(wt_sup *s, wt_sup_who who, const char *text)
{
    cli_err("run", "%s", text);
    wt_sup_note_fault(s, text);
    if (who == WT_SUP_CONTROLLER) end(s, "fault", "%s", text);
    else if (s->plant_lost_wall < 0) s->plant_lost_wall = wt_mono_s();
}

int wt_sup_record(wt_sup *s, const wt_run_rec *rec)
{
    if (wt_run_log_push(&s->log, rec) == 0) return 0;
    wt_sup_error(s, "out of memory recording the run");
    return -1;
}

void wt_sup_say(const wt_sup *s, const char *fmt, ...)
{
    if (s->o->quiet) return;
    fputs("weldtrack run: ", stderr);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

void wt_seqmap_add(wt_seqmap *m, int64_t theirs, uint32_t ours)
{
    m->theirs[m->n % WT_SEQMAP] = theirs;
    m->ours[m->n % WT_SEQMAP] = ours;
    ++m->n;
}

uint32_t wt_seqmap_ours(const wt_seqmap *m, int64_t theirs, uint32_t keep)
{
    const unsigned n = m->n < WT_SEQMAP ? m->n : WT_SEQMAP;
    for (unsigned i = 0; i < n; ++i) {
        const unsigned k = (m->n - 1 - i) % WT_SEQMAP;
        if (m->theirs[k] == theirs) return m->ours[k];
    }
    return keep;
}

/* ------------------------------------------------------------------ the life cycle */

static int send(wt_sup *s, wt_sup_cmd cmd)
{
    const uint32_t seq = s->seq + 1;
    if (s->tr_ops->send(s->tr, cmd, seq) < 0) return -1;
    s->seq = seq;
    return 0;
}

static int refusal(wt_ctl_reason r) { return r == WT_R_UNREACHABLE || r == WT_R_BAD_JOB || r == WT_R_REJECTED; }

static void start_phase(wt_sup *s, const wt_sup_status *st, double now)
{
    if (s->started == 0) {
        /* ENABLE again only once the last one was handled and left the
         * controller DISABLED (a command in flight is not repeated: it would
         * arrive in READY and be rejected) */
        const int enable_due = !s->enable_seq || (st->ack >= s->enable_seq && now - s->last_enable > ENABLE_EVERY_S);
        if (st->state == WT_CTL_DISABLED && st->can_enable && enable_due) {
            if (send(s, WT_SUP_ENABLE) == 0) {
                s->last_enable = now;
                s->enable_seq = s->seq;
            }
        } else if (st->state == WT_CTL_READY && send(s, WT_SUP_START) == 0) {
            s->started = 1;
            s->start_seq = s->seq;
        }
        return;
    }
    if (s->started != 1 || st->ack < s->start_seq) return;
    if (st->state == WT_CTL_TRACKING || st->state == WT_CTL_STOPPING || st->state == WT_CTL_QUICK_STOP) {
        s->started = 2;
    } else if (st->state == WT_CTL_READY && refusal(st->reason)) {
        end(s, "refused", "%s", st->reason_text);
        cli_err("run", "the controller refused the job: %s", st->reason_text);
    } else if (st->state == WT_CTL_READY) {
        if (s->start_ack_wall < 0) s->start_ack_wall = now;
        else if (now - s->start_ack_wall > START_WAIT_S) end(s, "refused", "the controller did not start the job");
    }
}

static void lifecycle(wt_sup *s, const wt_sup_status *st, double now)
{
    start_phase(s, st, now);
    if (s->ended) return;
    const double dur = s->o->duration_s;
    if (s->started == 2 && st->state == WT_CTL_READY) {
        const int asked = st->reason == WT_R_NONE || st->reason == WT_R_STOP_CMD || st->reason == WT_R_QUICK_STOP_CMD ||
                          st->reason == WT_R_REJECTED; /* a refused command changed nothing */
        end(s, !asked ? "aborted" : s->stop_sent ? "stopped" : "completed", NULL);
    } else if (st->state == WT_CTL_FAULT) {
        end(s, "fault", NULL);
    } else if (dur > 0 && !s->stop_sent && s->started == 2 && st->state == WT_CTL_TRACKING && st->t_s > dur) {
        if (send(s, WT_SUP_STOP) == 0) s->stop_sent = 1;
    } else if (st->t_s > s->t_limit) {
        end(s, "timeout", "the job did not end within %.0f s of simulated time", s->t_limit);
    }
}

/* The disturbances whose time has come: the supervisor's own commands here,
 * the simulator's through the transport. */
static void injections(wt_sup *s, const wt_sup_status *st)
{
    for (int k = 0; k < s->o->ninject; ++k) {
        const wt_inject *in = &s->o->inject[k];
        if ((s->inject_done >> k & 1u) || st->t_s < in->t_s) continue;
        s->inject_done |= 1u << k;
        if (in->kind == WT_INJ_STOP || in->kind == WT_INJ_QUICK_STOP) {
            if (send(s, in->kind == WT_INJ_STOP ? WT_SUP_STOP : WT_SUP_QUICK_STOP) == 0) s->stop_sent = 1;
        } else if (s->tr_ops->inject) {
            s->tr_ops->inject(s->tr, in);
        }
    }
}

static void note_reason(wt_sup *s, const wt_sup_status *st)
{
    if (st->reason == s->last_reason) return;
    if (wt_reason_notable(st->reason)) wt_sup_note_fault(s, st->reason_text);
    s->last_reason = st->reason;
}

static void liveness(wt_sup *s, double now)
{
    const wt_transport *t = s->tr_ops;
    if (t->first_status_s > 0 && s->nstatus == 0 && now - s->wall_open > t->first_status_s) {
        end(s, "fault", "no status from the controller within %g s", t->first_status_s);
        cli_err("run", "%s", s->sum.reason);
    } else if (t->silence_s > 0 && s->nstatus > 0 && now - s->last_status_wall > t->silence_s) {
        end(s, "fault", "the controller has been silent for %g s", t->silence_s);
        cli_err("run", "%s", s->sum.reason);
    } else if (s->plant_lost_wall >= 0 && now - s->plant_lost_wall > PLANT_LOST_S) {
        end(s, "fault", "the simulator died and the controller did not fault within %.0f s", PLANT_LOST_S);
    }
}

/* ------------------------------------------------------------------ progress */

static void progress(wt_sup *s, const wt_sup_status *st, int final)
{
    if (s->o->quiet || !s->nstatus) return;
    const double now = wt_mono_s();
    if (!final && now - s->progress_last < (s->tty ? PROGRESS_TTY_S : PROGRESS_LOG_S)) return;
    s->progress_last = now;
    const double total = s->o->duration_s > 0 ? s->o->duration_s : s->total_est;
    const double pctv = st->length_m > 0 ? 100.0 * st->s_m / st->length_m : 0;
    const double el = now - s->wall0;
    const double rate = el > 0 ? st->t_s / el : 0;
    const double eta = rate > 0 && total > st->t_s ? (total - st->t_s) / rate : 0;
    char line[160];
    snprintf(line, sizeof line, "%-10s %-9s seam %5.1f%%  sim %7.2f s  elapsed %6.1f s  ETA %6.1f s",
             wt_ctl_state_str(st->state), wt_ctl_phase_str(st->phase), pctv, st->t_s, el, eta);
    if (s->tty) fprintf(stderr, "\r  %s %s", line, final ? "\n" : "");
    else fprintf(stderr, "weldtrack run: %s\n", line);
}

/* ------------------------------------------------------------------ the run */

static void run_loop(wt_sup *s)
{
    wt_sup_status st;
    memset(&st, 0, sizeof st);
    while (!s->ended) {
        const int sig = wt_stopsig();
        if (sig) {
            end(s, "interrupted", "interrupted by signal %d (%s)", sig, strsignal(sig));
            cli_err("run", "%s: stopping the controller and the simulator", s->sum.reason);
            break;
        }
        const int r = s->tr_ops->poll(s->tr, &st);
        const double now = wt_mono_s();
        if (r < 0) {
            end(s, "error", "the transport failed");
            break;
        }
        if (r > 0 && !s->ended) {
            ++s->nstatus;
            s->last_status_wall = now;
            s->last = st;
            note_reason(s, &st);
            lifecycle(s, &st, now);
            if (!s->ended) injections(s, &st);
            progress(s, &st, 0);
        }
        liveness(s, now);
    }
}

void wt_sup_init(wt_sup *s, const wt_robot_desc *d, const wt_run_opts *o, wt_host_job *hj)
{
    memset(s, 0, sizeof *s);
    s->d = d;
    s->o = o;
    s->hj = hj;
    s->tr_ops = o->transport ? o->transport : wt_transports[0];
    wt_run_summary_init(&s->sum);
    s->last_enable = -1e9;
    s->start_ack_wall = -1;
    s->plant_lost_wall = -1;
    s->last_reason = WT_R_NONE;
    s->tty = isatty(STDERR_FILENO);
    const double job_s = hj->duration_s > 0 ? hj->duration_s : 4.0 * hj->length_m / o->job.speed_m_s;
    s->total_est = job_s;
    s->t_limit = o->duration_s > 0 ? o->duration_s + 20.0 : job_s + 75.0;
}

/* The reason of a run that ended without one: the last fault noted, or the
 * controller's last reason. */
static void final_reason(wt_sup *s)
{
    wt_run_summary *m = &s->sum;
    if (m->reason[0] || s->last.reason == WT_R_NONE || s->last.reason == WT_R_STOP_CMD) return;
    snprintf(m->reason, sizeof m->reason, "%s", m->nfaults ? m->faults[m->nfaults - 1] : s->last.reason_text);
}

int wt_sup_run(wt_sup *s)
{
    wt_stopsig_saved saved;
    wt_stopsig_install(&saved);
    s->wall0 = wt_mono_s();
    const int opened = s->tr_ops->open(s, &s->tr) == 0;
    if (!opened && !s->ended) end(s, "error", "the transport could not be opened");
    s->wall_open = wt_mono_s();
    if (opened) run_loop(s);
    progress(s, &s->last, 1);
    if (s->nstatus) s->sum.deadline_misses = (double)s->last.overruns;
    if (opened && s->tr_ops->finish(s->tr) < 0 && strcmp(s->sum.status, "error") != 0)
        wt_sup_error(s, "the run's records could not be collected");
    if (s->tr) s->tr_ops->close(s->tr);
    s->tr = NULL;
    wt_stopsig_restore(&saved);
    s->sum.wall_s = wt_mono_s() - s->wall0;
    final_reason(s);
    return 0;
}

void wt_sup_free(wt_sup *s)
{
    free(s->log.v);
    s->log.v = NULL;
}
