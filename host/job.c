/* job.c — weld jobs prepared on the host (job.h). */
#include "job.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plan.h"
#include "seam_points.h"
#include "wt_ik.h"
#include "wt_jobmsg.h"

/* spin=free|fixed|DEG (relative to the travel direction, |DEG| <= 720) */
static int parse_spin(const char *v, int *mode, double *spin_rad, char *err, size_t errlen)
{
    double rad;
    if (!strcmp(v, "free")) *mode = WT_SPIN_FREE;
    else if (!strcmp(v, "fixed")) *mode = WT_SPIN_FIXED;
    else if (wt_parse_quantity(v, WT_Q_ANGLE, M_PI / 180.0, &rad) == WT_NUM_OK && fabs(rad) <= 4 * M_PI) { /* 30, 30deg */
        *mode = rad == 0.0 ? WT_SPIN_FIXED : WT_SPIN_ANGLE;
        *spin_rad = rad;
    } else {
        snprintf(err, errlen, "--torch: spin=%s: must be free, fixed or an angle in degrees within ±720", v);
        return -1;
    }
    return 0;
}

/* "work=DEG travel=DEG spin=free|fixed|DEG" */
static int parse_torch(const char *s, wt_seamspec *sp, int *spin_mode, double *spin_rad, char *err, size_t errlen)
{
    char buf[256];
    if (strlen(s) >= sizeof buf) { snprintf(err, errlen, "--torch: too long"); return -1; }
    strcpy(buf, s);
    char *save = NULL;
    int seen = 0; /* bit 0 work, bit 1 travel, bit 2 spin */
    for (char *t = strtok_r(buf, " \t", &save); t; t = strtok_r(NULL, " \t", &save)) {
        char *eq = strchr(t, '=');
        double rad;
        if (eq && !strncmp(t, "spin=", 5)) {
            if (seen & 4) {
                snprintf(err, errlen, "--torch: spin= given twice");
                return -1;
            }
            seen |= 4;
            if (parse_spin(eq + 1, spin_mode, spin_rad, err, errlen)) return -1;
            continue;
        }
        if (!eq || wt_parse_quantity(eq + 1, WT_Q_ANGLE, M_PI / 180.0, &rad) != WT_NUM_OK) { /* degrees, or 0.5rad */
            snprintf(err, errlen, "--torch: '%s' is not key=DEG (keys: work, travel, spin; e.g. work=45 or work=45deg)", t);
            return -1;
        }
        *eq = '\0';
        if (!(fabs(rad) < 85.0 * M_PI / 180.0)) {
            snprintf(err, errlen, "--torch: %s=%s: must be within ±85 degrees", t, eq + 1);
            return -1;
        }
        const int bit = !strcmp(t, "work") ? 1 : !strcmp(t, "travel") ? 2 : 0;
        if (bit & seen) {
            snprintf(err, errlen, "--torch: %s= given twice", t);
            return -1;
        }
        seen |= bit;
        if (!strcmp(t, "work")) {
            sp->torch.work_rad = rad;
            sp->torch.bisect = 0;
        } else if (!strcmp(t, "travel")) {
            sp->torch.travel_rad = rad;
        } else {
            snprintf(err, errlen, "--torch: unknown key '%s' (keys: work, travel, spin)", t);
            return -1;
        }
    }
    if (!seen) {
        snprintf(err, errlen, "--torch '%s': give work=DEG, travel=DEG and/or spin=free|fixed|DEG", s);
        return -1;
    }
    sp->torch32.work_rad = (float)sp->torch.work_rad;
    sp->torch32.travel_rad = (float)sp->torch.travel_rad;
    sp->torch32.bisect = sp->torch.bisect;
    return 0;
}

/* The seam text the job came with: --seam SPEC, or the seam file's text. */
static int set_text(wt_host_job *hj, const wt_job_args *a, char *err, size_t errlen)
{
    if (a->seam_spec) {
        hj->spec_text = strdup(a->seam_spec);
        if (!hj->spec_text) { snprintf(err, errlen, "out of memory"); return -1; }
        return 0;
    }
    hj->spec_text = wt_seamspec_read(a->seam_file, err, errlen);
    return hj->spec_text ? 0 : -1;
}

/* The seam traced into a table of its own. */
static int trace(wt_host_job *hj, char *err, size_t errlen)
{
    char e2[600];
    hj->cap = 1u << 16;
    hj->table = malloc(hj->cap * sizeof *hj->table);
    if (!hj->table) { snprintf(err, errlen, "out of memory"); return -1; }
    if (wt_seamspec_init_f32(&hj->spec, &hj->seam, hj->table, hj->cap, e2, sizeof e2)) {
        snprintf(err, errlen, "seam: %s", e2);
        return -1;
    }
    return 0;
}

/* The job's length, the 10 h bound, force mode's edge, the time law. */
static int finish_job(wt_host_job *hj, char *err, size_t errlen)
{
    wt_job *j = &hj->job;
    const double v = j->travel.v_m_s;
    if (j->overlap_m > 0.0f && !wt_seam_is_closed_f32(&hj->seam)) {
        snprintf(err, errlen, "--overlap %g: only a closed seam can be welded past its start", (double)j->overlap_m);
        return -1;
    }
    hj->length_m = wt_seam_length_f32(&hj->seam);
    /* a job is a weld, not a lifetime: 10 h at the programmed speed at most
     * (this also bounds the reach check's sampling and the run's records) */
    if (!(hj->length_m / v <= 36000.0)) {
        snprintf(err, errlen, "seam: %.6g m at %g m/s would take %.3g h: more than 10 h (check turns=, length=)",
                 hj->length_m, v, hj->length_m / v / 3600.0);
        return -1;
    }
    if (j->force_mode) {
        if (hj->spec.def.kind != WT_SEAM_CURVE) {
            snprintf(err, errlen, "--force: force mode tracks a workpiece edge given as a planar curve "
                                  "(--seam 'curve shape=...'), not a %s", hj->spec.kind);
            return -1;
        }
        return 0;
    }
    wt_travel_f32 tr;
    if (wt_travel_plan_seam_f32(&tr, &j->travel, &hj->seam, j->overlap_m) != WT_OK) {
        snprintf(err, errlen, "cannot plan the travel along the seam (speed %g m/s)", v);
        return -1;
    }
    hj->duration_s = tr.total_s;
    return 0;
}

/* Both ways in (arguments, a message): placed at rd's work_origin unless
 * placed already, traced, finished; freed on failure. */
static int place_trace_finish(wt_host_job *hj, const wt_robot_desc *rd, char *err, size_t errlen)
{
    wt_seamspec_place_default(&hj->spec, rd->robot.work_origin);
    if (trace(hj, err, errlen)) {
        wt_host_job_free(hj);
        return -1;
    }
    hj->job.seam = &hj->seam;
    if (finish_job(hj, err, errlen)) {
        wt_host_job_free(hj);
        return -1;
    }
    return 0;
}

/* The firmware job's fields from the command line's arguments. */
static int job_fields(wt_host_job *hj, const wt_job_args *a, char *err, size_t errlen)
{
    wt_job *j = &hj->job;
    memset(j, 0, sizeof *j);
    j->travel.v_m_s = (float)a->speed_m_s;
    j->travel.a_m_s2 = (float)(a->accel_m_s2 > 0 ? a->accel_m_s2 : 0.1);
    j->travel.j_m_s3 = (float)(a->jerk_m_s3 > 0 ? a->jerk_m_s3 : 1.0);
    j->overlap_m = (float)(a->overlap_m > 0 ? a->overlap_m : 0.0);
    j->torch = hj->spec.torch32;
    j->weave.shape = WT_WEAVE_NONE;
    if (a->weave_spec) {
        char e2[600];
        wt_weave_cfg_f64 w64;
        if (wt_weavespec_parse(a->weave_spec, a->speed_m_s, &w64, &j->weave, e2, sizeof e2)) {
            snprintf(err, errlen, "--weave: %s", e2);
            return -1;
        }
    }
    if (!a->force_mode) return 0;
    if (!(a->force_N > 0.0) || !(a->force_N < 1000.0)) {
        snprintf(err, errlen, "--force %g: must be in (0, 1000) N", a->force_N);
        return -1;
    }
    j->force_mode = 1;
    wt_contact_params_default(&j->contact);
    j->contact.N_pr_N = (float)a->force_N;
    j->contact.v_pr_m_s = (float)a->speed_m_s;
    j->contact.N_max_N = (float)(4.0 * a->force_N + 20.0);
    j->contact.coulomb_ref = 1; /* friction feed-forward from the reference rate */
    j->standoff_m = 0.005f;
    j->clearance_m = 0.03f;
    return 0;
}

int wt_host_job_prepare(wt_host_job *hj, const wt_robot_desc *rd, const wt_job_args *a, char *err, size_t errlen)
{
    memset(hj, 0, sizeof *hj);
    if (!a || (!a->seam_spec == !a->seam_file)) {
        snprintf(err, errlen, "give exactly one of --seam SPEC or --seam-file F");
        return -1;
    }
    if (!(a->speed_m_s > 0.0) || !isfinite(a->speed_m_s) || a->speed_m_s > 2.0) {
        snprintf(err, errlen, "--speed %g: must be in (0, 2] m/s", a->speed_m_s);
        return -1;
    }
    if (set_text(hj, a, err, errlen)) return -1;
    char e2[600];
    if (wt_seamspec_parse(hj->spec_text, a->seam_file, &hj->spec, e2, sizeof e2)) {
        snprintf(err, errlen, "%s%s", a->seam_spec ? "--seam: " : "", e2);
        wt_host_job_free(hj);
        return -1;
    }
    hj->torch_seam = hj->spec.torch32;
    /* the spin: the robot file's default (tool_symmetric 1: free), or --torch spin= */
    double spin_rad = 0.0;
    hj->spin_mode = rd->tool_symmetric ? WT_SPIN_FREE : WT_SPIN_FIXED;
    if ((a->torch_spec && parse_torch(a->torch_spec, &hj->spec, &hj->spin_mode, &spin_rad, err, errlen)) ||
        job_fields(hj, a, err, errlen)) {
        wt_host_job_free(hj);
        return -1;
    }
    if (hj->spin_mode != WT_SPIN_FIXED && (rd->robot.task_dim != 6 || a->force_mode)) {
        if (a->torch_spec && strstr(a->torch_spec, "spin=")) {
            snprintf(err, errlen, "--torch: spin=: only a six-axis robot with a pose task turns the torch about its axis "
                                  "(%s tracks %d task rows%s)", rd->name, rd->robot.task_dim, a->force_mode ? ", force mode" : "");
            wt_host_job_free(hj);
            return -1;
        }
        hj->spin_mode = WT_SPIN_FIXED; /* the robot's default on a robot that has no spin to choose */
    }
    if (hj->spin_mode == WT_SPIN_ANGLE) hj->job.spin.spin_rad = (float)spin_rad;
    return place_trace_finish(hj, rd, err, errlen);
}

int wt_host_job_encode(const wt_host_job *hj, uint8_t *buf, size_t cap, char *err, size_t errlen)
{
    wt_jobmsg m;
    memset(&m, 0, sizeof m);
    m.seam_text = hj->spec_text;
    m.seam_len = hj->spec_text ? strlen(hj->spec_text) : 0;
    memcpy(m.place, hj->spec.def.place, sizeof m.place);
    m.has_place = 1;
    m.job = hj->job;
    m.job.seam = NULL;
    const wt_points_fit *f = hj->spec.points;
    if (f) { /* sampled: the fitted table, not the file's name */
        if (f->nspans > WT_JOBMSG_POINTS_MAX_SPANS) {
            snprintf(err, errlen, "the points seam has %u spans: a job message carries at most %d (a larger fit_tol= "
                                  "needs fewer)", f->nspans, WT_JOBMSG_POINTS_MAX_SPANS);
            return -1;
        }
        wt_jobmsg_points *q = &m.points;
        m.has_points = 1;
        q->nspans = f->nspans;
        q->nseg = f->nseg;
        memcpy(q->seg_span0, f->seg_span0, sizeof q->seg_span0);
        q->outward = (uint8_t)f->outward;
        q->planar = (uint8_t)f->planar;
        for (int i = 0; i < 3; ++i) {
            q->normal[i] = (float)f->normal[i];
            q->plane_n[i] = (float)f->plane_n[i];
        }
        q->spans = f->spans32;
    }
    const int n = wt_jobmsg_encode(&m, buf, cap);
    if (n < 0)
        snprintf(err, errlen, "the job does not fit a job message (%s)",
                 n == -ENOSPC ? "too long" : m.seam_len > (size_t)WT_JOBMSG_SEAM_MAX ? "the seam text is over 64 KiB" : "invalid");
    return n < 0 ? -1 : n;
}

/* A `points` seam as the message carries it: the fitted table (owned by the
 * spec, as a parsed one's), the torch of the TORCH section. */
static int spec_from_points(wt_seamspec *sp, const wt_jobmsg *m, char *err, size_t errlen)
{
    memset(sp, 0, sizeof *sp);
    const wt_jobmsg_points *q = &m->points;
    wt_points_fit *f = calloc(1, sizeof *f);
    if (f) {
        f->spans32 = malloc(q->nspans * sizeof *f->spans32);
        f->spans64 = malloc(q->nspans * sizeof *f->spans64);
    }
    if (!f || !f->spans32 || !f->spans64) {
        wt_points_free(f);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    sp->points = f;
    f->nspans = q->nspans;
    f->nseg = q->nseg;
    for (uint32_t k = 0; k < q->nseg; ++k) f->seg_span0[k] = q->seg_span0[k];
    f->outward = q->outward;
    f->planar = q->planar;
    for (int i = 0; i < 3; ++i) {
        f->normal[i] = q->normal[i];
        f->plane_n[i] = q->plane_n[i];
    }
    for (uint32_t i = 0; i < q->nspans; ++i) {
        wt_spline_span_f32 *a = &f->spans32[i];
        wt_spline_span_f64 *b = &f->spans64[i];
        wt_jobmsg_points_span(m, i, a);
        for (int k = 0; k < 6; ++k) {
            for (int d = 0; d < 3; ++d) b->c[k][d] = a->c[k][d];
            for (int d = 0; d < 2; ++d) {
                b->ang[k][d] = a->ang[k][d];
                f->has_angles |= a->ang[k][d] != 0.0f;
            }
        }
        b->s0_m = a->s0_m;
        b->len_m = a->len_m;
    }
    f->length_m = (double)f->spans32[q->nspans - 1].s0_m + (double)f->spans32[q->nspans - 1].len_m;
    f->n_rows = f->n_used = -1; /* not known here: the sender fitted it */
    snprintf(f->source, sizeof f->source, "the job message (%u spans)", q->nspans);
    if (wt_seam_def_default_f64(&sp->def, WT_SEAM_POINTS) != WT_OK) {
        snprintf(err, errlen, "points: no default definition");
        return -1;
    }
    wt_points_def(f, &sp->def, &sp->def32);
    sp->def32.step_m = 0;
    sp->torch32 = m->job.torch;
    sp->torch.work_rad = m->job.torch.work_rad;
    sp->torch.travel_rad = m->job.torch.travel_rad;
    sp->torch.bisect = m->job.torch.bisect;
    snprintf(sp->kind, sizeof sp->kind, "points");
    return 0;
}

/* A refused job message's reason, one line. */
static void msg_error(int rc, const wt_jobmsg_err *e, char *err, size_t errlen)
{
    const char *kind = rc == -EILSEQ ? " (corrupted)" : "";
    if (e->field)
        snprintf(err, errlen, "job message: %s %s = %g: %s", e->section, e->field, e->value, e->what);
    else if (e->section)
        snprintf(err, errlen, "job message: %s: %s", e->section, e->what);
    else
        snprintf(err, errlen, "job message: %s%s", e->what ? e->what : "invalid", kind);
}

int wt_host_job_from_msg(wt_host_job *hj, const wt_robot_desc *rd, const uint8_t *msg, size_t len, char *err,
                         size_t errlen)
{
    memset(hj, 0, sizeof *hj);
    wt_jobmsg m;
    wt_jobmsg_err e;
    memset(&e, 0, sizeof e);
    const int rc = wt_jobmsg_decode(msg, len, &m, &e);
    if (rc < 0) {
        msg_error(rc, &e, err, errlen);
        return -1;
    }
    hj->spec_text = strndup(m.seam_text, m.seam_len);
    if (!hj->spec_text) { snprintf(err, errlen, "out of memory"); return -1; }
    char e2[600];
    if (m.has_points ? spec_from_points(&hj->spec, &m, e2, sizeof e2)
                     : wt_seamspec_parse(hj->spec_text, NULL, &hj->spec, e2, sizeof e2)) {
        snprintf(err, errlen, "--seam: %s", e2);
        wt_host_job_free(hj);
        return -1;
    }
    if (m.has_place) {
        for (int i = 0; i < 16; ++i) { /* the sender's placement, whatever this robot's work_origin */
            hj->spec.def.place[i] = m.place[i];
            hj->spec.def32.place[i] = (float)m.place[i];
        }
        hj->spec.has_placement = 1;
    }
    hj->job = m.job;
    hj->torch_seam = m.job.torch; /* what the sender asked for was judged there */
    hj->spin_mode = m.job.spin.n ? WT_SPIN_FREE : wt_spin_active_f32(&m.job.spin) ? WT_SPIN_ANGLE : WT_SPIN_FIXED;
    if (m.job.spin.n) { /* the sender's planned spin profile */
        hj->spin_ctrl = malloc(m.job.spin.n * sizeof *hj->spin_ctrl);
        if (!hj->spin_ctrl) {
            snprintf(err, errlen, "out of memory");
            wt_host_job_free(hj);
            return -1;
        }
        wt_jobmsg_spin_ctrl(&m, hj->spin_ctrl);
        hj->job.spin.ctrl_rad = hj->spin_ctrl;
    }
    return place_trace_finish(hj, rd, err, errlen);
}

int wt_host_job_plan_spin(wt_host_job *hj, const wt_robot *r, const float *q_seed, char *err, size_t errlen)
{
    if (hj->spin_mode == WT_SPIN_FIXED || hj->job.spin.n || hj->plan.stages) return 0; /* fixed, or planned already */
    wt_spinplan_free(&hj->plan);
    const double L = hj->length_m + (wt_seam_is_closed_f32(&hj->seam) ? hj->job.overlap_m : 0.0);
    if (hj->spin_mode == WT_SPIN_ANGLE) { /* a given turn: the arm branch that can follow it */
        if (wt_spinplan_given(r, &hj->seam, &hj->job.torch, &hj->job.spin, L, hj->job.travel.v_m_s, q_seed, &hj->plan,
                              err, errlen))
            return -1;
        memcpy(hj->job.q_start, hj->plan.q_start, sizeof hj->job.q_start);
        hj->job.has_q_start = 1;
        return 0;
    }
    if (wt_spinplan_run(r, &hj->seam, &hj->job.torch, L, hj->job.travel.v_m_s, q_seed, NULL, &hj->plan, err, errlen))
        return -1;
    free(hj->spin_ctrl);
    hj->spin_ctrl = hj->plan.ctrl_rad;
    hj->plan.ctrl_rad = NULL; /* the job owns it now */
    hj->job.spin.spin_rad = 0.0f;
    hj->job.spin.ctrl_rad = hj->spin_ctrl;
    hj->job.spin.n = hj->plan.n;
    hj->job.spin.ds_m = (float)hj->plan.ds_m;
    memcpy(hj->job.q_start, hj->plan.q_start, sizeof hj->job.q_start); /* the planned arm branch */
    hj->job.has_q_start = 1;
    return 0;
}

int wt_host_job_check_reach(wt_host_job *hj, const wt_robot *r, const float *q_seed, char *err,
                            size_t errlen)
{
    /* the planner's reach part (host/plan.h: the corners of a pieced seam,
     * then the path): one path solver for every check */
    static wt_robot_desc d; /* large; the controller processes check one job at a time */
    memset(&d, 0, sizeof d);
    d.robot = *r;
    snprintf(d.name, sizeof d.name, "robot");
    for (int j = 0; j < r->n; ++j) snprintf(d.joint_name[j], sizeof d.joint_name[j], "q%d", j + 1);
    wt_plan_opts o;
    wt_plan_opts_default(&o);
    o.reach_only = 1;
    o.q_start = q_seed;
    /* a turned torch: from the spin planner's arm branch */
    if (hj->job.has_q_start && wt_spin_active_f32(&hj->job.spin)) o.q_start = hj->job.q_start;
    wt_plan_result res;
    if (wt_plan_check(hj, &d, &o, &res) == 0) return 0;
    snprintf(err, errlen, "%s", res.reason);
    return -1;
}

void wt_host_job_free(wt_host_job *hj)
{
    free(hj->table);
    hj->table = NULL;
    free(hj->spec_text);
    hj->spec_text = NULL;
    free(hj->spin_ctrl);
    hj->spin_ctrl = NULL;
    hj->job.spin.ctrl_rad = NULL;
    hj->job.spin.n = 0;
    wt_spinplan_free(&hj->plan);
    wt_seamspec_free(&hj->spec); /* cad: a points seam's table */
}
