/*
 * run.h — `weldtrack run`: prepare a job, run the controller against the
 * simulated arm over a transport (in process, LCM, CAN: host/run/transport.h),
 * record every cycle, and summarise (docs/run.md).
 *
 * The run's life cycle — enable, start, progress, stop at --duration, the
 * time limit, signals, the end state, the records and the summary — is
 * written once, in host/run/sup.c, whatever the transport.
 *
 * The summary's errors are measured against the simulator's TRUE state
 * (not the controller's encoder-based estimate), during the weld, after the
 * start ramp of the time law; the travel speed error only while cruising.
 * A statistic that was not measured is NaN here, `null` in the JSON and "—"
 * in the table: never 0.
 */
#ifndef WT_HOST_RUN_H
#define WT_HOST_RUN_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "job.h"
#include "plantspec.h"
#include "robotfile.h"
#include "wt_ctl.h"

#ifdef __cplusplus
extern "C" {
#endif

struct wt_transport; /* host/run/transport.h */

/* A disturbance injected at a simulated time. stop and quickstop are the
 * supervisor's commands (every transport); the others act in the simulator
 * (transports with an inject op: in process). */
typedef enum { WT_INJ_PAYLOAD = 0, WT_INJ_OFFSET, WT_INJ_DROPOUT, WT_INJ_FREEZE, WT_INJ_STOP, WT_INJ_QUICK_STOP,
               WT_INJ_ROT, WT_INJ_JUMP, WT_INJ_SENSOR_DROPOUT } wt_inject_kind;
typedef struct {
    wt_inject_kind kind;
    double t_s;
    double v[3];             /* payload kg; offset m (world); rot: rotation vector, rad (world axes,
                                about the seam's placement origin); dropout joint mask; jump joint
                                (0-based), counts */
} wt_inject;
#define WT_RUN_MAX_INJECT 8

/* Parse "KIND[=VALUE]@T": payload=KG, offset=dx,dy,dz (m), rot=rx,ry,rz
 * (degrees, a rotation vector), dropout=J (1-based joint, or all: the frames
 * stop), jump=J,COUNTS (joint J's counts jump by COUNTS and stay offset),
 * stop, quickstop. -1 with a message. */
int wt_inject_parse(const char *s, wt_inject *out, int n_joints, char *err, size_t errlen);

typedef struct {
    wt_job_args job;
    wt_inject inject[WT_RUN_MAX_INJECT];
    int ninject;
    const struct wt_transport *transport; /* NULL: in process */
    double duration_s;       /* 0: the whole seam */
    double rate_hz;
    int model_ee;
    double abort_err_m;      /* 0: the controller's default */
    double start_tol_m;      /* 0: the controller's default */
    double start_tol_rad;    /* 0: the controller's default */
    double dob_per_s;        /* --dob: the law's disturbance observer ω_d, 1/s (0: off); < 0: the default */
    const char *out_dir;
    const char *log_path;
    const char *robot_arg;   /* for messages */
    int robot_is_file;       /* robot_arg is a --robot-file path (else a preset name) */
    const char *lcm_url;     /* NULL: default */
    int lcm_remote;          /* LCM: the controller and the simulator run elsewhere (other machines):
                                supervise them over lcm_url, start nothing */
    const char *can_if;      /* CAN transport */
    int json, quiet;
    int realtime;            /* two-process transports: pace by the wall clock (default lockstep) */
    const char *can_dir;     /* CAN: keep the run's files (record, truth, stats) in this directory */
    const char *can_inject[6]; /* CAN: the simulator's --inject specs (tests) */
    int n_can_inject;
    const char *sensor_spec;    /* --sensor "laser …" (host/seamtrack.h), NULL: none */
    const char *workpiece_spec; /* --workpiece "…": the actual part, NULL: the seam file's or nominal */
    int speed_auto;          /* --speed-limit auto: slow the infeasible stretches (host/plan.h) */
    int singular_warn;       /* --singular warn: a near-singular seam is reported, not refused */
    const char *q0_spec;     /* --q0 q1,...: the start configuration's seed */
    const char *config_spec; /* --config elbow=...,wrist=...: a named start configuration (6 axes) */
    wt_plantspec plant;          /* --plant: the simulated arm's model errors (plantspec.h) */
    const wt_robot_desc *plant_desc; /* the perturbed robot the simulator is built from, NULL: the model */
} wt_run_opts;

void wt_run_opts_default(wt_run_opts *o);

/* One cycle as recorded (controller telemetry + simulator truth). */
typedef struct {
    wt_ctl_telemetry tm;
    double p_true[3];        /* TCP, world (simulator) */
    double R_true[9];
    double v_true[3];
    double force_true_N;     /* normal force (simulator) */
    double err_pos_m, err_rot_rad;
    double err_axis_rad;     /* 6 axes: angle between the desired and the true torch axis (tool z) */
    double limit_margin_rad; /* true joints: smallest revolute distance to a limit (+inf: none) */
    double manip;            /* true joints: |det J| (6×6 pose task, m³; else NaN) */
    double spin_rad;         /* the job's spin profile ψ at the setpoint's s (wt_run_summarise) */
    uint8_t weld;            /* in the weld phase, after the start ramp */
    uint8_t cruise;          /* at cruise speed */
    uint8_t has_seam_act;    /* seam_act is set (an actual part, in the weld: host/seamtrack.h) */
    double seam_act[3];      /* the ACTUAL seam's point nearest the true TCP, world */
} wt_run_rec;

typedef struct {
    wt_run_rec *v;
    size_t n, cap;
} wt_run_log;

#define WT_RUN_MAX_FAULTS 8

typedef struct {
    const char *status;      /* "completed", "stopped", "aborted", "fault", "refused", "timeout",
                                "interrupted", "error" */
    char reason[640];
    /* NaN: not measured */
    double pos_err_rms_m, pos_err_max_m, ori_err_rms_rad, ori_err_max_rad;
    double speed_err_rel, sat_time_s, ik_iter_mean, ik_iter_max;
    double cycle_us_p50, cycle_us_p99, cycle_us_max;
    double deadline_misses;
    double force_err_rms_N, force_err_max_N;
    double weld_time_s, sim_time_s, wall_s, length_m;
    /* the true TCP against the actual seam: the simulated part's (host/seamtrack.h) when a part or
     * sensor was given, else the programmed seam moved by the offset=/rot= injections
     * (wt_run_seam_errors); converge/correction/sensor_*: NaN unless seam tracking ran */
    double seam_err_rms_m, seam_err_max_m, seam_err_converge_s, correction_max_m;
    double sensor_profiles, sensor_features, sensor_rejected, sensor_dropped;
    /* issue 18: the spin range of the job's profile (deg; 0/0 spin=fixed), the torch-axis
     * error against the truth, the true joints' limit margin (weld) */
    double spin_min_deg, spin_max_deg, axis_err_rms_rad, axis_err_max_rad;
    double min_limit_margin_rad;
    uint64_t cycles;         /* records (0 when nothing ran) */
    char faults[WT_RUN_MAX_FAULTS][384];
    int nfaults;
    int has_ori, force_mode;
    /* the planner (host/plan.h) and the actual seam; NaN / "" where they do not apply */
    char joint[WT_NAME_MAX];     /* the joint a refusal names (robot-file name) */
    double s_m;                  /* the arc length it names */
    double max_feasible_speed_m_s; /* the highest speed the seam allows (a speed refusal or slowing) */
    double min_manipulability;   /* min σ_min(J_task): of the true joints in the weld (six axes), else
                                    along the planned seam (the planner's; a refusal's) */
    double speed_scaled_s;       /* time the travel ran below the programmed speed between the ramps */
    double speed_min_m_s;        /* the lowest travel speed between the ramps */
} wt_run_summary;

/* Every statistic NaN ("not measured"), no status, no faults. */
void wt_run_summary_init(wt_run_summary *s);

/* Run a job; prints the summary (table or JSON). Returns the exit code. */
int wt_run(const wt_robot_desc *d, const wt_run_opts *o);

/* With --json, the one object of a run that did not get as far as the
 * supervisor (a refusal before anything moved, bad usage): status, reason,
 * the seam's length when known (else NaN), every statistic null. d may be
 * NULL (no robot yet). Without --json nothing: the reason is on stderr. */
void wt_run_print_refusal(const wt_robot_desc *d, const wt_run_opts *o, const char *status, const char *reason,
                          double length_m);

/* The seam errors: the true TCP against the controller's reference point
 * carried along with the workpiece (offset= / rot= injections at their
 * times; equal to the position error when nothing moved), over the
 * measured cycles (after wt_run_summarise). */
void wt_run_seam_errors(const wt_host_job *hj, const wt_inject inj[], int ninj, const wt_run_log *L, wt_run_summary *s);
/* The workpiece's rigid motion (world <- world) after the offset= / rot=
 * injections at times <= t: an offset translates it, a rotation turns it
 * about its own (moved) placement origin, in time order. */
void wt_run_wp_motion(const wt_host_job *hj, const wt_inject inj[], int ninj, double t, double M[16]);

/* Pieces the transports share. */
int wt_run_log_push(wt_run_log *L, const wt_run_rec *r);
void wt_run_summarise(const wt_robot *r, const wt_host_job *hj, const wt_run_log *L, double period_s,
                      wt_run_summary *s);
void wt_run_print(const wt_run_summary *s, const wt_robot_desc *d, const wt_run_opts *o, FILE *f);
/* The range of the job's spin profile ψ(s) over the travelled length (deg). */
void wt_run_spin_range(const wt_host_job *hj, double *lo_deg, double *hi_deg);
/* A record of a cycle from its telemetry and the true joint state:
 * truth (forward kinematics of q, q̇) and the errors against the setpoint. */
void wt_run_rec_make(const wt_robot *r, const wt_ctl_telemetry *tm, const double q[], const double qd[],
                     double normal_force_N, wt_run_rec *rec);

#ifdef __cplusplus
}
#endif
#endif
