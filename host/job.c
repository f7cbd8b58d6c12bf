/* job.c — weld jobs prepared on the host (job.h). */
#include "job.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plan.h"
#include "wt_ik.h"

/* "work=DEG travel=DEG" */
static int parse_torch(const char *s, wt_seamspec *sp, char *err, size_t errlen)
{
    char buf[256];
    if (strlen(s) >= sizeof buf) { snprintf(err, errlen, "--torch: too long"); return -1; }
    strcpy(buf, s);
    char *save = NULL;
    for (char *t = strtok_r(buf, " \t", &save); t; t = strtok_r(NULL, " \t", &save)) {
        char *eq = strchr(t, '=');
        double v;
        if (!eq || cli_parse_num(eq + 1, &v)) {
            snprintf(err, errlen, "--torch: '%s' is not key=DEG (keys: work, travel)", t);
            return -1;
        }
        *eq = '\0';
        if (!(fabs(v) < 85.0)) {
            snprintf(err, errlen, "--torch: %s=%g: must be within ±85 degrees", t, v);
            return -1;
        }
        const double rad = v * M_PI / 180.0;
        if (!strcmp(t, "work")) {
            sp->torch.work_rad = rad;
            sp->torch.bisect = 0;
        } else if (!strcmp(t, "travel")) {
            sp->torch.travel_rad = rad;
        } else {
            snprintf(err, errlen, "--torch: unknown key '%s' (keys: work, travel)", t);
            return -1;
        }
    }
    sp->torch32.work_rad = (float)sp->torch.work_rad;
    sp->torch32.travel_rad = (float)sp->torch.travel_rad;
    sp->torch32.bisect = sp->torch.bisect;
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
    char e2[600];
    const int rc = a->seam_spec ? wt_seamspec_parse(a->seam_spec, NULL, &hj->spec, e2, sizeof e2)
                                : wt_seamspec_load(a->seam_file, &hj->spec, e2, sizeof e2);
    if (rc) {
        snprintf(err, errlen, "%s%s", a->seam_spec ? "--seam: " : "", e2);
        return -1;
    }
    hj->torch_seam = hj->spec.torch32;
    if (a->torch_spec && parse_torch(a->torch_spec, &hj->spec, err, errlen)) return -1;
    wt_seamspec_place_default(&hj->spec, rd->robot.work_origin);
    hj->cap = 1u << 16;
    hj->table = malloc(hj->cap * sizeof *hj->table);
    if (!hj->table) { snprintf(err, errlen, "out of memory"); return -1; }
    if (wt_seamspec_init_f32(&hj->spec, &hj->seam, hj->table, hj->cap, e2, sizeof e2)) {
        snprintf(err, errlen, "seam: %s", e2);
        wt_host_job_free(hj);
        return -1;
    }
    wt_job *j = &hj->job;
    memset(j, 0, sizeof *j);
    j->seam = &hj->seam;
    j->travel.v_m_s = (float)a->speed_m_s;
    j->travel.a_m_s2 = (float)(a->accel_m_s2 > 0 ? a->accel_m_s2 : 0.1);
    j->travel.j_m_s3 = (float)(a->jerk_m_s3 > 0 ? a->jerk_m_s3 : 1.0);
    j->overlap_m = (float)(a->overlap_m > 0 ? a->overlap_m : 0.0);
    if (j->overlap_m > 0.0f && !wt_seam_is_closed_f32(&hj->seam)) {
        snprintf(err, errlen, "--overlap %g: only a closed seam can be welded past its start", a->overlap_m);
        wt_host_job_free(hj);
        return -1;
    }
    j->torch = hj->spec.torch32;
    j->weave.shape = WT_WEAVE_NONE;
    if (a->weave_spec) {
        wt_weave_cfg_f64 w64;
        if (wt_weavespec_parse(a->weave_spec, a->speed_m_s, &w64, &j->weave, e2, sizeof e2)) {
            snprintf(err, errlen, "--weave: %s", e2);
            wt_host_job_free(hj);
            return -1;
        }
    }
    hj->length_m = wt_seam_length_f32(&hj->seam);
    /* a job is a weld, not a lifetime: 10 h at the programmed speed at most
     * (this also bounds the reach check's sampling and the run's records) */
    if (!(hj->length_m / a->speed_m_s <= 36000.0)) {
        snprintf(err, errlen, "seam: %.6g m at %g m/s would take %.3g h: more than 10 h (check turns=, length=)",
                 hj->length_m, a->speed_m_s, hj->length_m / a->speed_m_s / 3600.0);
        wt_host_job_free(hj);
        return -1;
    }
    if (a->force_mode) {
        if (!(a->force_N > 0.0) || !(a->force_N < 1000.0)) {
            snprintf(err, errlen, "--force %g: must be in (0, 1000) N", a->force_N);
            wt_host_job_free(hj);
            return -1;
        }
        if (hj->spec.def.kind != WT_SEAM_CURVE) {
            snprintf(err, errlen, "--force: force mode tracks a workpiece edge given as a planar curve "
                                  "(--seam 'curve shape=...'), not a %s", hj->spec.kind);
            wt_host_job_free(hj);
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
    } else {
        wt_travel_f32 tr;
        if (wt_travel_plan_seam_f32(&tr, &j->travel, &hj->seam, j->overlap_m) != WT_OK) {
            snprintf(err, errlen, "cannot plan the travel along the seam (speed %g m/s)", a->speed_m_s);
            wt_host_job_free(hj);
            return -1;
        }
        hj->duration_s = tr.total_s;
    }
    return 0;
}

int wt_host_job_check_reach(wt_host_job *hj, const wt_robot *r, const float *q_seed, char *err,
                            size_t errlen)
{
    /* the planner's reach part (host/plan.h): one path solver for every check */
    static wt_robot_desc d; /* large; the controller processes check one job at a time */
    memset(&d, 0, sizeof d);
    d.robot = *r;
    snprintf(d.name, sizeof d.name, "robot");
    for (int j = 0; j < r->n; ++j) snprintf(d.joint_name[j], sizeof d.joint_name[j], "q%d", j + 1);
    wt_plan_opts o;
    wt_plan_opts_default(&o);
    o.reach_only = 1;
    o.q_start = q_seed;
    wt_plan_result res;
    if (wt_plan_check(hj, &d, &o, &res) == 0) return 0;
    snprintf(err, errlen, "%s", res.reason);
    return -1;
}

void wt_host_job_free(wt_host_job *hj)
{
    free(hj->table);
    hj->table = NULL;
}
