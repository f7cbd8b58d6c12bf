/*
 * plan.h — the job planner: everything about a weld checked before anything
 * moves (issue 11 §1; docs/run.md, "The planner").
 *
 * Along the whole seam (every step_m and both ends), with the torch angles,
 * from the start configuration (the robot's home, or --q0 / --config):
 *
 *  - corners (6 axes, a seam in pieces: seam_points.h): the torch must not
 *    turn at a piece boundary (kind "corner");
 *  - reach: the torch pose (6 axes) or the position (2–3 axes) solved by the
 *    IK along the seam with the path predictor (no branch jumps); and in
 *    EVERY task dimension: a coordinate the robot does not track (z on a
 *    planar robot) must lie where the robot's task space holds it, within
 *    plane_tol_m, else the point and the dimension are named; on a robot that
 *    does not track orientation (task_dim < 6) the torch is carried as mounted,
 *    so torch angles other than the seam's own (hj->torch_seam: --torch, a job
 *    file) must turn the torch axis by at most orient_tol_rad, else refused
 *    (reason "orientation");
 *  - joint positions inside the limits (the joint named by its robot-file
 *    name);
 *  - joint velocities q̇ = q'(s)·v(s) (q' = J_task⁺ · d(pose)/ds, exact) plus
 *    the weave's, against vel_frac·vel_max; v(s) is the cruise speed v, or
 *    less within the ramps from and to rest at the seam's segment bounds
 *    (wt_plan_ramp_speed: an upper bound of the S-curve's speed there), so a
 *    seam whose frame turns fast right at its start (a fitted points seam)
 *    is judged at the speed the arm really has there;
 *  - motor voltages at the planned speed: u = R/(k k_M)(τ + τ_f) + k k_ω q̇ with
 *    τ = M q̈ + c + G of the controller's model (the torch included),
 *    q̈ = q''·v² + q'·a_ramp (q'' by central differences of q'), plus the
 *    weave's acceleration and back-EMF, against volt_frac·supply;
 *  - manipulability: σ_min of the task Jacobian (the quantity the control
 *    law damps below its σ_damp), its minimum over the seam and where.
 *
 * Where the programmed speed v is infeasible the result names the first
 * point (s), the joint and the highest feasible speed for the whole seam
 * (velocities are linear in v, voltages quadratic: solved exactly per
 * point); with speed_auto the infeasible stretches are slowed instead
 * (windows, see wt_plan_result) and the time law is time-scaled there.
 * Below manip_min the job is refused (or, with singular_warn, reported).
 *
 * Cost: one warm IK, one Jacobian, one σ_min and one RNEA pass (double) per
 * sample: ~10^4 samples a second. Host only. Errors: -1 with the reason in
 * res->reason (and the structured fields set where they apply).
 *
 * Using it from another planner (a spin planner, issue 18):
 *  - wt_plan_check reads hj->seam, hj->length_m, hj->job (travel, torch,
 *    spin, weave, overlap_m), hj->torch_seam; it writes hj->job.q_start /
 *    has_q_start (the start solution it found) and nothing else of hj. The
 *    caller puts res->scale into hj->job.scale if it wants the slowing.
 *  - The spin planner (host/spinplan.h, issue 18) plans hj->job.spin first;
 *    this planner then checks the turned torch, seeded with the spin
 *    planner's start branch (hj->job.q_start).
 *  - opts.target replaces the torch pose checked at every sample (the job's
 *    torch by default): a candidate spin profile is verified with the same
 *    reach, limits, speeds, voltages and manipulability — and the highest
 *    feasible speed and the windows come for it. opts.q_start seeds the start
 *    solution; opts.step_m sets the sampling (the checks' 5 mm).
 *  - Reentrant (no static state; wt_host_job_check_reach, a wrapper for the
 *    controller process, is not). The start configuration of a named
 *    configuration (wt_plan_config_seed) uses the job's torch.
 *  - Per sample the quantities a cost needs are computed here but not
 *    returned one by one; a caller that needs them (limit distance, σ_min per
 *    sample) should add an optional per-sample callback to wt_plan_opts
 *    rather than re-deriving the rates (q' = J⁺ d(pose)/ds, q'' by central
 *    differences, voltages by RNEA of the true model).
 */
#ifndef WT_HOST_PLAN_H
#define WT_HOST_PLAN_H

#include <stddef.h>

#include "job.h"
#include "robotfile.h"
#include "wt_travel.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_PLAN_MAX_WIN 16

/* The torch pose the planner checks at arc length s_m (seam point pt), as
 * wt_torch_target_at_f32 gives it at ṡ = 1, s̈ = 0: T, and v, w as d/ds (the
 * rates are derived from them, so they must be the pose's exact
 * derivatives). 0, or nonzero: the pose cannot be evaluated there (refused,
 * kind "seam"). */
typedef int (*wt_plan_target_fn)(void *user, const wt_host_job *hj, double s_m, const wt_seam_point_f32 *pt,
                                 wt_torch_target_f32 *out);

typedef struct {
    double step_m;            /* sampling along the seam, > 0 (default 0.005, at most length/100) */
    double plane_tol_m;       /* untracked coordinates: allowed deviation (default 5e-4 m) */
    double vel_frac;          /* joint speed budget, fraction of vel_max (default 0.9) */
    double volt_frac;         /* voltage budget, fraction of the supply (default 0.8) */
    double manip_min;         /* refuse below this σ_min(J_task) (default 0.02: the law's σ_damp) */
    int singular_warn;        /* 1: below manip_min report and go on */
    int speed_auto;           /* 1: slow the infeasible stretches instead of refusing */
    const float *q_start;     /* seed of the start configuration (NULL: home) */
    int reach_only;           /* 1: reach and joint limits only (no rates, voltages, singularity) */
    double orient_tol_rad;    /* torch angles a position-only robot cannot hold: default 5° */
    wt_plan_target_fn target; /* NULL: the job's torch (hj->job.torch) turned by its spin profile
                                 (hj->job.spin, six axes: wt_torch_spin.h); else this pose */
    void *target_user;
} wt_plan_opts;

void wt_plan_opts_default(wt_plan_opts *o);

/* A stretch the time law must slow down (speed_auto). */
typedef struct {
    double s0_m, s1_m;        /* where the speed must be at most v_m_s */
    double v_m_s;
} wt_plan_window;

typedef struct {
    int ok;                   /* 1: feasible (possibly with windows) */
    char reason[400];         /* why not (or the singularity warning), units included */
    const char *kind;         /* "reach", "corner", "dimension", "orientation", "joint-limit", "velocity", "voltage",
                                 "weave" (infeasible at any travel speed),
                                 "singular", "seam", or NULL */
    int joint;                /* 0-based joint concerned, -1 none */
    double s_m;               /* arc length of the first offending point, NAN if none */
    double max_feasible_speed_m_s; /* the highest speed the whole seam allows (NAN: not a speed problem) */
    double min_manip;         /* min σ_min(J_task) over the seam (NAN: not computed) */
    double min_manip_s_m;     /* where */
    double qd_peak_frac;      /* max |q̇_j| / vel_max_j at the programmed speed (before windows) */
    double u_peak_frac;       /* max |u_j| / supply_j */
    int samples;
    int nwin;                 /* speed_auto: the slowed stretches */
    wt_plan_window win[WT_PLAN_MAX_WIN];
    double v_min_m_s;         /* the lowest speed they need (NAN: none) */
    wt_travel_scale_f32 scale; /* the time law's scaling for the windows (firmware wt_travel.h): it
                                 goes into the job (wt_job.scale) */
    double scaled_s;          /* planned time below the programmed speed (ramps included) */
} wt_plan_result;

/* A named arm configuration for six axes (--config): elbow=up|down (the
 * elbow above or below the line from the shoulder to the wrist centre, in
 * world z), wrist=noflip|flip (joint 5 with the sign it has at the robot
 * file's home, or the other), either may be omitted. Parsed by
 * wt_plan_config_parse (-1 with a message naming the word). */
typedef struct {
    int elbow;                /* +1 up, -1 down, 0 any */
    int wrist;                /* +1 noflip, -1 flip, 0 any */
} wt_plan_config;

int wt_plan_config_parse(const char *spec, wt_plan_config *c, char *err, size_t errlen);

/* Which configuration q is in (the same definitions). */
void wt_plan_config_of(const wt_robot *r, const float q[], wt_plan_config *c);

/* A joint solution at the seam's start pose in configuration c, the one
 * nearest home among the IK solutions from a spread of seeds; -1 with a
 * message if the robot has no six axes or no solution there is in it. */
int wt_plan_config_seed(wt_host_job *hj, const wt_robot_desc *d, const wt_plan_config *c, float q[], char *err,
                        size_t errlen);

/* Check hj's seam for robot d. On success hj->job.q_start holds the start
 * configuration (has_q_start = 1). Returns 0 (feasible), -1 (refused: res
 * says why). */
int wt_plan_check(wt_host_job *hj, const wt_robot_desc *d, const wt_plan_opts *o, wt_plan_result *res);

/* The highest speed an S-curve from rest (wt_travel.h: jerk j, then
 * acceleration a, m/s³ and m/s²) can reach within distance d_m: exact while
 * it accelerates, an upper bound once it levels off at any cruise speed.
 * 0 for d_m <= 0; INFINITY for bounds <= 0. */
double wt_plan_ramp_speed(double a_m_s2, double j_m_s3, double d_m);

#ifdef __cplusplus
}
#endif
#endif
