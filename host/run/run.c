/* run.c — `weldtrack run` from a parsed command line to its exit code
 * (run.h): the checks before anything moves, the supervisor, the summary and
 * the files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "outputs.h"
#include "sup.h"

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
    } else if (!strcmp(kind, "dropout")) {
        return parse_dropout(s, val, o, n_joints, err, errlen);
    } else if (!strcmp(kind, "stop") && !val[0]) {
        o->kind = WT_INJ_STOP;
    } else if (!strcmp(kind, "quickstop") && !val[0]) {
        o->kind = WT_INJ_QUICK_STOP;
    } else {
        snprintf(err, errlen, "--inject '%s': unknown kind '%s' (payload=KG, offset=dx,dy,dz, dropout=J|all, stop, quickstop)",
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
    if (hj->job.force_mode && (r->n != 2 || r->j[0].type != WT_JOINT_PRISMATIC || r->j[1].type != WT_JOINT_PRISMATIC)) {
        snprintf(msg, sizeof msg, "--force: force mode needs a two-axis Cartesian robot (pp_gantry), not %s", d->name);
        rc = refuse(d, o, WT_EXIT_USAGE, msg, hj);
    } else if (!o->transport->reach_by_controller && wt_host_job_check_reach(hj, r, NULL, err, sizeof err)) {
        snprintf(msg, sizeof msg, "refused before anything moved: %s cannot weld this seam: %s", d->name, err);
        rc = refuse(d, o, WT_EXIT_FAIL, msg, hj);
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
    wt_run_print(&s->sum, d, o, stdout);
    const int out_bad = wt_run_write_outputs(&s->log, d, o);
    rc = out_bad ? WT_EXIT_FAIL : exit_code(&s->sum);
    wt_sup_free(s);
    free(s);
    wt_host_job_free(hj);
    free(hj);
    return rc;
}
