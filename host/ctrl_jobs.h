/*
 * ctrl_jobs.h — the jobs of the controller process `weldtrack ctrl`: the
 * hal_job_source (hal/hal.h) its network back end prepares START's job
 * messages with, and the jobs preloaded from `--job SPEC`.
 *
 * A job message (proto/common/wt_jobmsg.h) is decoded and prepared with
 * host/job.h into a slot of this store, then checked as the controller will
 * check it at START (wt_ctl_check_job: a refusal here says why), for force
 * mode's robot, and for reach along the whole seam (seeded from the
 * controller's joint estimate once it has one) — outside the control
 * cycle: the back end calls it from wait_period. The slot of the job the
 * controller is running is never written (refused "busy").
 *
 * Host only. Not thread-safe (the controller's one thread).
 */
#ifndef WT_HOST_CTRL_JOBS_H
#define WT_HOST_CTRL_JOBS_H

#include "hal.h"
#include "job.h"
#include "robotfile.h"
#include "wt_ctl.h"

#define WT_CTRL_JOB_SLOTS 16

typedef struct {
    const wt_robot_desc *robot;
    const wt_ctl *ctl;
    wt_host_job job[WT_CTRL_JOB_SLOTS];
    uint8_t used[WT_CTRL_JOB_SLOTS];
    int verbose;
} wt_ctrl_jobs;

/* An empty store for robot d and controller ctl. */
void wt_ctrl_jobs_init(wt_ctrl_jobs *s, const wt_robot_desc *d, const wt_ctl *ctl, int verbose);
/* The hal_job_source over the store (slots: WT_CTRL_JOB_SLOTS). */
hal_job_source wt_ctrl_jobs_source(wt_ctrl_jobs *s);
/* Preload `--job SPEC` at speed into slot (checked as above, from home).
 * 0; or -1 with err ("--job 0 'SPEC': ...") and *unreachable 1 when the job
 * is valid but the robot cannot weld it (else the spec is bad: usage). */
int wt_ctrl_jobs_preload(wt_ctrl_jobs *s, int slot, const char *spec, double speed_m_s, int *unreachable, char *err,
                         size_t errlen);
void wt_ctrl_jobs_free(wt_ctrl_jobs *s);

#endif
