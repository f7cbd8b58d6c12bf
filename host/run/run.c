/* run.c — `weldtrack run` from a parsed command line to its exit code
 * (run.h): the checks before anything moves, the supervisor, the summary and
 * the files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "outputs.h"
#include "plan.h"
#include "run_report.h"
#include "seamtrack.h"
#include "sup.h"
#include "wt_linalg.h"

void wt_run_opts_default(wt_run_opts *o)
{
    memset(o, 0, sizeof *o);
    o->job.speed_m_s = 0.01;
    o->rate_hz = 1000.0;
    o->model_ee = 1;
    o->dob_per_s = -1.0;
    o->transport = wt_transports[0];
    wt_plantspec_default(&o->plant);
}

static int parse_dropout(const char *s, const char *val, wt_inject *o, int n_joints, char *err, size_t errlen)
{
    (void)s;
    if (!strcmp(val, "all")) {
        o->kind = WT_INJ_FREEZE;
        return 0;
    }
    long j;
    if (cli_parse_int(val, 1, n_joints, &j)) {
        snprintf(err, errlen, "--inject dropout=J: '%s' is not a joint 1..%d or 'all'", val, n_joints);
        return -1;
    }
    o->kind = WT_INJ_DROPOUT;
    o->v[0] = (double)(1u << (j - 1));
    return 0;
}

int wt_inject_parse(const char *s, wt_inject *o, int n_joints, char *err, size_t errlen)
{
    memset(o, 0, sizeof *o);
    const char *at = strrchr(s, '@');
    if (!at || cli_parse_num(at + 1, &o->t_s) || !(o->t_s >= 0)) {
        snprintf(err, errlen, "--inject '%s': expected KIND[=VALUE]@T with T >= 0 s", s);
        return -1;
    }
    char kind[64], val[128] = "";
    const size_t len = (size_t)(at - s);
    if (len >= sizeof kind) { snprintf(err, errlen, "--inject '%s': too long", s); return -1; }
    memcpy(kind, s, len);
    kind[len] = '\0';
    char *eq = strchr(kind, '=');
    if (eq) {
        snprintf(val, sizeof val, "%s", eq + 1);
        *eq = '\0';
    }
    char why[200];
    if (!strcmp(kind, "payload")) {
        o->kind = WT_INJ_PAYLOAD;
        if (cli_parse_num(val, &o->v[0]) || !(o->v[0] >= 0 && o->v[0] < 100)) {
            snprintf(err, errlen, "--inject payload=KG: '%s' must be in [0, 100) kg", val);
            return -1;
        }
    } else if (!strcmp(kind, "offset")) {
        o->kind = WT_INJ_OFFSET;
        if (cli_parse_vec(val, o->v, 3, 3, NULL, why, sizeof why)) {
            snprintf(err, errlen, "--inject offset=dx,dy,dz: %s", why);
            return -1;
        }
    } else if (!strcmp(kind, "rot")) {
        o->kind = WT_INJ_ROT;
        if (cli_parse_vec(val, o->v, 3, 3, NULL, why, sizeof why)) {
            snprintf(err, errlen, "--inject rot=rx,ry,rz (degrees): %s", why);
            return -1;
        }
        if (!(wt_norm3_f64(o->v) <= 90.0)) {
            snprintf(err, errlen, "--inject rot=%s: at most 90 degrees", val);
            return -1;
        }
        for (int k = 0; k < 3; ++k) o->v[k] *= M_PI / 180.0;
    } else if (!strcmp(kind, "dropout")) {
        return parse_dropout(s, val, o, n_joints, err, errlen);
    } else if (!strcmp(kind, "jump")) {
        double jc[2];
        if (cli_parse_vec(val, jc, 2, 2, NULL, why, sizeof why) || !(jc[0] == floor(jc[0]) && jc[0] >= 1 && jc[0] <= n_joints) ||
            !(jc[1] == floor(jc[1]) && fabs(jc[1]) >= 1 && fabs(jc[1]) <= 1e9)) {
            snprintf(err, errlen, "--inject jump=J,COUNTS: '%s': J a joint 1..%d, COUNTS a whole number of counts, 1 <= |COUNTS| <= 1e9",
                     val, n_joints);
            return -1;
        }
        o->kind = WT_INJ_JUMP;
        o->v[0] = jc[0] - 1;
        o->v[1] = jc[1];
    } else if (!strcmp(kind, "sensor_dropout") && !val[0]) {
        o->kind = WT_INJ_SENSOR_DROPOUT; /* the seam sensor falls silent (needs --sensor) */
    } else if (!strcmp(kind, "stop") && !val[0]) {
        o->kind = WT_INJ_STOP;
    } else if (!strcmp(kind, "quickstop") && !val[0]) {
        o->kind = WT_INJ_QUICK_STOP;
    } else {
        snprintf(err, errlen, "--inject '%s': unknown kind '%s' (payload=KG, offset=dx,dy,dz, rot=rx,ry,rz, dropout=J|all, jump=J,COUNTS, sensor_dropout, stop, quickstop)",
                 s, kind);
        return -1;
    }
    return 0;
}

/* A refusal before anything moved: said on stderr, the JSON object on
 * stdout, the exit code given. */
static int refuse(const wt_robot_desc *d, const wt_run_opts *o, int code, const char *reason, const wt_host_job *hj)
{
    cli_err("run", "%s", reason);
    wt_run_print_refusal(d, o, "refused", reason, hj ? hj->length_m : NAN);
    return code;
}

/* The controller must accept this robot (every joint with a motor and an
 * encoder) before any transport is opened: a failed setup is a refusal,
 * never a run. */
static int check_controller(const wt_robot_desc *d, const wt_run_opts *o, char *err, size_t errlen)
{
    wt_ctl *ctl = malloc(sizeof *ctl);
    if (!ctl) { snprintf(err, errlen, "out of memory"); return -1; }
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    cfg.period_s = (float)(1.0 / o->rate_hz);
    cfg.deadline_s = cfg.period_s;
    const int ok = wt_ctl_init(ctl, &d->robot, &cfg) == WT_OK;
    free(ctl);
    if (!ok)
        snprintf(err, errlen, "controller: invalid configuration for robot %s (every joint needs a motor and an encoder)",
                 d->name);
    return ok ? 0 : -1;
}

/* The planner's findings into a summary (every transport's). */
static void plan_into(const wt_robot_desc *d, const wt_plan_result *pr, wt_run_summary *s)
{
    s->joint[0] = '\0';
    if (pr->joint >= 0 && pr->joint < d->robot.n) snprintf(s->joint, sizeof s->joint, "%s", d->joint_name[pr->joint]);
    s->s_m = pr->s_m;
    s->max_feasible_speed_m_s = pr->max_feasible_speed_m_s;
    if (!(s->min_manipulability >= 0)) s->min_manipulability = pr->min_manip; /* measured in the weld wins */
}

/* The planner's options from the command line; the start configuration
 * from --q0 or --config. -1 with a usage message. */
static int plan_opts(const wt_robot_desc *d, const wt_run_opts *o, wt_host_job *hj, wt_plan_opts *po, float q0[],
                     char *err, size_t errlen)
{
    wt_plan_opts_default(po);
    po->speed_auto = o->speed_auto;
    po->singular_warn = o->singular_warn;
    const int n = d->robot.n;
    if (o->q0_spec) {
        double v[WT_MAX_JOINTS];
        char why[200];
        if (cli_parse_vec(o->q0_spec, v, n, n, NULL, why, sizeof why)) {
            snprintf(err, errlen, "--q0 '%s': %s (%d joint values, rad | m)", o->q0_spec, why, n);
            return -1;
        }
        for (int j = 0; j < n; ++j) {
            const wt_joint *jt = &d->robot.j[j];
            if (!(v[j] >= jt->q_min && v[j] <= jt->q_max)) {
                snprintf(err, errlen, "--q0: joint %s = %g is outside its limits [%g, %g] %s", d->joint_name[j], v[j],
                         (double)jt->q_min, (double)jt->q_max, jt->type == WT_JOINT_REVOLUTE ? "rad" : "m");
                return -1;
            }
            q0[j] = (float)v[j];
        }
        po->q_start = q0;
    } else if (o->config_spec) {
        wt_plan_config c;
        if (wt_plan_config_parse(o->config_spec, &c, err, errlen)) return -1;
        if (wt_plan_config_seed(hj, d, &c, q0, err, errlen)) return 1; /* not a usage error: the seam's start */
        po->q_start = q0;
    }
    return 0;
}

/* The planner on the job as the spin planner left it: a turned torch
 * starts from its arm branch (hj->job.q_start). 0 or -1 (wt_plan_check). */
static int plan_turned(wt_host_job *hj, const wt_robot_desc *d, wt_plan_opts *po, wt_plan_result *pr)
{
    if (wt_spin_active_f32(&hj->job.spin) && hj->job.has_q_start) po->q_start = hj->job.q_start;
    return wt_plan_check(hj, d, po, pr);
}

/* Never "completed" for a weld that was off the actual seam: beyond the
 * abort threshold (--abort-error, the controller's 2 mm by default) the
 * status says so. */
static void off_seam(const wt_run_opts *o, wt_run_summary *s)
{
    if (strcmp(s->status, "completed") != 0 && strcmp(s->status, "stopped") != 0) return;
    wt_ctl_cfg def;
    wt_ctl_default_cfg(&def);
    const double tol = o->abort_err_m > 0 ? o->abort_err_m : (double)def.err_abort_m;
    if (!(s->seam_err_max_m > tol)) return;
    s->status = "off-seam";
    snprintf(s->reason, sizeof s->reason,
             "the torch was up to %.2f mm (RMS %.2f mm) off the actual seam, beyond %.2f mm (--abort-error): the "
             "workpiece moved and nothing told the controller",
             1e3 * s->seam_err_max_m, 1e3 * s->seam_err_rms_m, 1e3 * tol);
}

static int exit_code(const wt_run_summary *s)
{
    return strcmp(s->status, "completed") == 0 || strcmp(s->status, "stopped") == 0 ? WT_EXIT_OK : WT_EXIT_FAIL;
}

int wt_run(const wt_robot_desc *d, const wt_run_opts *o)
{
    char err[1024], msg[1200];
    if (wt_run_check_outputs(o, err, sizeof err)) return refuse(d, o, WT_EXIT_USAGE, err, NULL);
    if (check_controller(d, o, err, sizeof err)) return refuse(d, o, WT_EXIT_USAGE, err, NULL);
    wt_host_job *hj = calloc(1, sizeof *hj);
    if (!hj) return refuse(d, o, WT_EXIT_FAIL, "out of memory", NULL);
    if (wt_host_job_prepare(hj, d, &o->job, err, sizeof err)) {
        free(hj);
        return refuse(d, o, WT_EXIT_USAGE, err, NULL);
    }
    const wt_robot *r = &d->robot;
    int rc = -1;
    wt_seamtrack_spec stk;
    if (wt_seamtrack_setup(d, hj, o->sensor_spec, o->workpiece_spec, &stk, err, sizeof err)) {
        rc = refuse(d, o, WT_EXIT_USAGE, err, hj);
    } else if ((stk.has_part || stk.has_sensor) && !o->transport->seam_sensor) {
        snprintf(msg, sizeof msg, "--sensor, --workpiece and a seam file's workpiece lines: not over --transport %s "
                                  "(no seam sensor on it yet; inproc and lcm have one)", o->transport->name);
        rc = refuse(d, o, WT_EXIT_USAGE, msg, hj);
    }
    for (int k = 0; rc < 0 && k < o->ninject; ++k)
        if (o->inject[k].kind == WT_INJ_SENSOR_DROPOUT && !stk.has_sensor)
            rc = refuse(d, o, WT_EXIT_USAGE, "--inject sensor_dropout@T needs --sensor", hj);
    if (rc >= 0) {
        wt_host_job_free(hj);
        free(hj);
        return rc;
    }
    wt_plan_result pr;
    memset(&pr, 0, sizeof pr);
    if (hj->job.force_mode && (r->n != 2 || r->j[0].type != WT_JOINT_PRISMATIC || r->j[1].type != WT_JOINT_PRISMATIC)) {
        snprintf(msg, sizeof msg, "--force: force mode needs a two-axis Cartesian robot (pp_gantry), not %s", d->name);
        rc = refuse(d, o, WT_EXIT_USAGE, msg, hj);
    } else {
        /* the planner: everything checked before anything moves (host/plan.h) */
        wt_plan_opts po;
        float q0[WT_MAX_JOINTS];
        const int prc = plan_opts(d, o, hj, &po, q0, err, sizeof err);
        if (prc < 0) rc = refuse(d, o, WT_EXIT_USAGE, err, hj);
        else if (prc > 0) {
            snprintf(msg, sizeof msg, "refused before anything moved: %s", err);
            rc = refuse(d, o, WT_EXIT_FAIL, msg, hj);
        } else if (wt_host_job_plan_spin(hj, r, po.q_start, err, sizeof err)) { /* spin=free | DEG (host/spinplan.h) */
            snprintf(msg, sizeof msg, "refused before anything moved: %s cannot weld this seam: %s", d->name, err);
            rc = refuse(d, o, WT_EXIT_FAIL, msg, hj);
        } else if (plan_turned(hj, d, &po, &pr) != 0 &&
                   !(o->transport->reach_by_controller && (!strcmp(pr.kind, "reach") || !strcmp(pr.kind, "joint-limit") ||
                                                          !strcmp(pr.kind, "corner")))) {
            /* (a transport whose controller checks the reach itself refuses an
             * unreachable seam over its own status: the rest is the host's) */
            snprintf(msg, sizeof msg, "refused before anything moved: %s cannot weld this seam: %s", d->name, pr.reason);
            cli_err("run", "%s", msg);
            if (o->json) {
                wt_run_summary rs;
                wt_run_summary_init(&rs);
                rs.status = "refused";
                snprintf(rs.reason, sizeof rs.reason, "%.*s", (int)sizeof rs.reason - 1, msg);
                rs.length_m = hj->length_m;
                rs.has_ori = r->task_dim == 6;
                rs.force_mode = hj->job.force_mode;
                plan_into(d, &pr, &rs);
                wt_run_print(&rs, d, o, stdout);
            }
            rc = WT_EXIT_FAIL;
        } else {
            hj->job.scale = pr.scale; /* every transport: the job message's SCALE section */
        }
    }
    if (rc >= 0) {
        wt_host_job_free(hj);
        free(hj);
        return rc;
    }
    wt_sup *s = malloc(sizeof *s);
    if (!s) {
        wt_host_job_free(hj);
        free(hj);
        return refuse(d, o, WT_EXIT_FAIL, "out of memory", NULL);
    }
    wt_sup_init(s, d, o, hj);
    wt_sup_run(s);
    wt_run_summarise(r, hj, &s->log, 1.0 / o->rate_hz, &s->sum);
    wt_run_seam_errors(hj, o->inject, o->ninject, &s->log, &s->sum);
    plan_into(d, &pr, &s->sum);
    if (pr.ok && pr.reason[0] && !s->sum.reason[0]) snprintf(s->sum.reason, sizeof s->sum.reason, "%s", pr.reason);
    off_seam(o, &s->sum);
    wt_run_print(&s->sum, d, o, stdout);
    int out_bad = wt_run_write_sidecar(&s->sum, d, o, hj); /* cad: run.json for the plots and report */
    out_bad |= wt_run_write_outputs(&s->log, d, o);
    rc = out_bad ? WT_EXIT_FAIL : exit_code(&s->sum);
    wt_sup_free(s);
    free(s);
    wt_host_job_free(hj);
    free(hj);
    return rc;
}
