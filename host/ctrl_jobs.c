/* ctrl_jobs.c — the controller process's jobs (ctrl_jobs.h). */
#include "ctrl_jobs.h"

#include <stdio.h>
#include <string.h>

void wt_ctrl_jobs_init(wt_ctrl_jobs *s, const wt_robot_desc *d, const wt_ctl *ctl, int verbose)
{
    memset(s, 0, sizeof *s);
    s->robot = d;
    s->ctl = ctl;
    s->verbose = verbose;
}

static int busy(const wt_ctrl_jobs *s, int slot)
{
    return s->used[slot] && s->ctl->job.seam == &s->job[slot].seam && s->ctl->state != WT_CTL_DISABLED &&
           s->ctl->state != WT_CTL_READY;
}

static void release(wt_ctrl_jobs *s, int slot)
{
    if (!s->used[slot]) return;
    wt_host_job_free(&s->job[slot]);
    s->used[slot] = 0;
}

/* The checks START would make, and the ones it cannot afford in a cycle. */
static int check(wt_ctrl_jobs *s, int slot, const float *q_seed, int *reason, char *text, size_t n)
{
    wt_host_job *hj = &s->job[slot];
    const wt_robot *r = &s->robot->robot;
    *reason = WT_R_BAD_JOB;
    if (hj->job.force_mode && (r->n != 2 || r->j[0].type != WT_JOINT_PRISMATIC || r->j[1].type != WT_JOINT_PRISMATIC)) {
        snprintf(text, n, "force mode needs a two-axis Cartesian robot (pp_gantry), not %s", s->robot->name);
        return -1;
    }
    if (wt_ctl_check_job(s->ctl, &hj->job) != WT_OK) {
        snprintf(text, n, "the controller refuses this job for %s (torch angles, weave or limits invalid)", s->robot->name);
        return -1;
    }
    /* a --job of this process with the spin free (tool_symmetric 1 or spin=free): plan it here
     * (a job message carries its sender's profile: nothing to plan) */
    if (wt_host_job_plan_spin(hj, r, q_seed, text, n) || wt_host_job_check_reach(hj, r, q_seed, text, n)) {
        *reason = WT_R_UNREACHABLE;
        return -1;
    }
    return 0;
}

static int prepare(void *user, int slot, const uint8_t *msg, size_t len, const struct wt_job **job, int *reason,
                   char *text, size_t n)
{
    wt_ctrl_jobs *s = user;
    *reason = WT_R_BAD_JOB;
    if (slot < 0 || slot >= WT_CTRL_JOB_SLOTS) {
        snprintf(text, n, "no job slot %d (0..%d)", slot, WT_CTRL_JOB_SLOTS - 1);
        return -1;
    }
    if (busy(s, slot)) {
        snprintf(text, n, "job slot %d holds the job being welded", slot);
        return -1;
    }
    release(s, slot);
    if (wt_host_job_from_msg(&s->job[slot], s->robot, msg, len, text, n)) return -1;
    s->used[slot] = 1;
    const wt_ctl *c = s->ctl;
    /* the sender's start solution (its planner's, e.g. run --config) seeds the
     * check, which keeps its branch; else where the arm is */
    const wt_job *sent = &s->job[slot].job;
    float seed[WT_MAX_JOINTS];
    memcpy(seed, sent->q_start, sizeof seed);
    if (check(s, slot, sent->has_q_start ? seed : c->have_sensor ? c->q : NULL, reason, text, n)) {
        release(s, slot);
        return -1;
    }
    if (s->verbose) { /* what arrived, in the units people read (the HIL tests grep it) */
        const wt_job *j = &s->job[slot].job;
        fprintf(stderr,
                "weldtrack ctrl: job slot %d: %zu bytes: %s, %.4f m at %.1f mm/s, torch work %.1f deg%s travel %.1f deg, "
                "weave %s %.2f mm %.2f Hz%s\n",
                slot, len, s->job[slot].spec.kind, s->job[slot].length_m, 1e3 * (double)j->travel.v_m_s,
                (double)j->torch.work_rad * 57.29577951308232, j->torch.bisect ? " (+ bisector)" : "",
                (double)j->torch.travel_rad * 57.29577951308232, wt_weave_shape_str(j->weave.shape),
                1e3 * (double)j->weave.amplitude_m, (double)j->weave.freq_hz, j->force_mode ? ", force mode" : "");
    }
    *job = &s->job[slot].job;
    return 0;
}

static const struct wt_job *get(void *user, int slot)
{
    wt_ctrl_jobs *s = user;
    return slot >= 0 && slot < WT_CTRL_JOB_SLOTS && s->used[slot] ? &s->job[slot].job : NULL;
}

hal_job_source wt_ctrl_jobs_source(wt_ctrl_jobs *s)
{
    hal_job_source src = { prepare, get, s, WT_CTRL_JOB_SLOTS };
    return src;
}

int wt_ctrl_jobs_preload(wt_ctrl_jobs *s, int slot, const char *spec, double speed_m_s, int *unreachable, char *err,
                         size_t errlen)
{
    *unreachable = 0;
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = spec;
    a.speed_m_s = speed_m_s;
    char e2[1024];
    int reason;
    release(s, slot);
    if (wt_host_job_prepare(&s->job[slot], s->robot, &a, e2, sizeof e2)) {
        snprintf(err, errlen, "--job %d '%s': %s", slot, spec, e2);
        return -1;
    }
    s->used[slot] = 1;
    if (check(s, slot, NULL, &reason, e2, sizeof e2)) {
        *unreachable = reason == WT_R_UNREACHABLE;
        if (reason == WT_R_UNREACHABLE)
            snprintf(err, errlen, "--job %d: refused before anything moved: %s cannot weld this seam: %s", slot,
                     s->robot->name, e2);
        else
            snprintf(err, errlen, "--job %d '%s': %s", slot, spec, e2);
        release(s, slot);
        return -1;
    }
    return 0;
}

void wt_ctrl_jobs_free(wt_ctrl_jobs *s)
{
    for (int i = 0; i < WT_CTRL_JOB_SLOTS; ++i) release(s, i);
}
