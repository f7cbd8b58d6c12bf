/*
 * job.h — a weld job prepared on the host for the controller: the seam spec
 * parsed, placed (at the robot's work_origin when the spec has no placement
 * keys), traced into a table, the travel limits, torch angles, weave and
 * (force mode) the contact parameters; and the reachability check that
 * refuses a job before anything moves, naming the first unreachable point.
 *
 * Used by `weldtrack run` (in-process), by the controller process
 * (`weldtrack ctrl`, on a START command over LCM/CAN) and by tests.
 * Host only. Errors: -1 with one line in err.
 */
#ifndef WT_HOST_JOB_H
#define WT_HOST_JOB_H

#include <stddef.h>
#include <stdint.h>

#include "robotfile.h"
#include "seamspec.h"
#include "spinplan.h"
#include "wt_ctl.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const char *seam_spec;   /* exactly one of seam_spec / seam_file */
    const char *seam_file;
    const char *weave_spec;  /* NULL: none */
    const char *torch_spec;  /* "work=DEG travel=DEG spin=free|fixed|DEG" (any may be omitted); NULL: the
                                seam's defaults, and the spin of the robot file (tool_symmetric) */
    double speed_m_s;        /* > 0 */
    double accel_m_s2;       /* ramps; 0: default 0.1 */
    double jerk_m_s3;        /* 0: default 1 */
    double overlap_m;        /* closed seams; < 0: default (0) */
    int force_mode;          /* contact tracking with regulated force */
    double force_N;          /* force mode: N_pr */
} wt_job_args;

typedef struct {
    wt_seamspec spec;
    char *spec_text;         /* the seam spec as given (--seam, or the seam file's text): what a job
                                message carries */
    wt_seam_f32 seam;
    wt_seam_node_f32 *table;
    unsigned cap;
    wt_job job;
    wt_torch_cfg_f32 torch_seam; /* the seam's own torch angles (job.torch before --torch) */
    double length_m;
    double duration_s;       /* the time law's total (0 in force mode: unknown) */
    /* the torch's spin about its axis (issue 18, firmware/wt_torch_spin.h) */
    int spin_mode;           /* WT_SPIN_FIXED, WT_SPIN_FREE (planned), WT_SPIN_ANGLE (job.spin.spin_rad) */
    float *spin_ctrl;        /* the profile's control points (job.spin.ctrl_rad points here) */
    wt_spinplan_result plan; /* spin=free: what the planner measured (plan.stages > 0 once planned) */
} wt_host_job;

enum { WT_SPIN_FIXED = 0, WT_SPIN_FREE = 1, WT_SPIN_ANGLE = 2 };

/* spin=free: plan the spin along the seam (host/spinplan.h) from q_seed
 * (NULL: home) and put the profile into hj->job.spin; spin=DEG: choose the
 * arm branch of the start pose that follows the turned torch (job.q_start);
 * spin=fixed: nothing (today's behaviour).
 * -1 with the planner's reason. Call before wt_host_job_check_reach, which
 * then checks the torch as the controller will turn it. */
int wt_host_job_plan_spin(wt_host_job *hj, const wt_robot *r, const float *q_seed, char *err, size_t errlen);

/* Parse, place and initialise. */
int wt_host_job_prepare(wt_host_job *hj, const wt_robot_desc *rd, const wt_job_args *a, char *err, size_t errlen);

/* The prepared job as a job message (proto/common/wt_jobmsg.h: every field
 * of hj->job, the seam text, the placement in double). The number of bytes
 * (<= cap; WT_JOBMSG_MAX always suffices), or -1 with err. */
int wt_host_job_encode(const wt_host_job *hj, uint8_t *buf, size_t cap, char *err, size_t errlen);

/* The receiving side: prepare a job from a job message — check it (CRC,
 * framing, every value's range), parse its seam text, place the seam as the
 * message says (whatever this robot's work_origin; a message without a
 * placement: as the spec says, else at rd's work_origin), trace it, and take
 * every other field from the message. -1 with a one-line reason in err:
 * "job message: CRC mismatch (corrupted)", "job message: TRAVEL v_m_s = 0:
 * out of range", "--seam: helix: R=-1: must be > 0", ... */
int wt_host_job_from_msg(wt_host_job *hj, const wt_robot_desc *rd, const uint8_t *msg, size_t len, char *err,
                         size_t errlen);

/* On success the solution at the seam's start goes into hj->job.q_start
 * (has_q_start = 1): START then only verifies it in a few warm iterations
 * instead of a cold solve inside the control cycle.
 *
 * Check every point of the seam (every 5 mm and the ends) with the torch pose
 * (6 axes) or the position (2–3 axes) is reachable inside the joint limits,
 * solving along the seam with the path predictor from q_seed (NULL: home).
 * -1 naming the first unreachable point (s, position, the solver's status and
 * best distance). */
int wt_host_job_check_reach(wt_host_job *hj, const wt_robot *r, const float *q_seed, char *err,
                            size_t errlen);

void wt_host_job_free(wt_host_job *hj);

#ifdef __cplusplus
}
#endif
#endif
