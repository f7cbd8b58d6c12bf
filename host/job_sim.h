/*
 * job_sim.h — a prepared job's workpiece in the simulator: for force mode,
 * the seam's planar curve extruded into the edge the tool presses on
 * (wt_sim_set_workpiece). Used by the in-process run and by
 * `weldtrack sim --io lcm --workpiece SPEC`. Host only.
 */
#ifndef WT_HOST_JOB_SIM_H
#define WT_HOST_JOB_SIM_H

#include "job.h"
#include "sim.h"

/* Install hj's seam (a `curve ...` seam, world frame) as the workpiece edge.
 * hj must outlive the simulator's use of it (the sim calls back into it).
 * 0, or the simulator's negative error. */
int wt_host_job_sim_edge(wt_sim *sim, const wt_host_job *hj);

/* The edge function itself (a wt_sim_curve_fn, user = the job): f and ∇f
 * at world (x, y). 0, or -1 outside its domain. */
int wt_host_job_edge(double x, double y, void *user, double *f, double grad[2]);

#endif
