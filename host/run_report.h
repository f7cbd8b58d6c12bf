/*
 * run_report.h — `weldtrack run --out DIR` writes DIR/run.json beside
 * run.csv: the robot (name, joints by their robot-file names and types, task
 * dimension), the seam (kind, spec or file, length, placement, the workpiece
 * surfaces around it in the workpiece frame — pipes, plates, the two surfaces
 * of an intersection —, the points fit), the programmed torch every 5 mm
 * (s, TCP, torch axis), torch angles, weave, speed, and the run's summary
 * (the same object as --json). scripts/plot_run.py draws the plots and
 * report.html from the pair (docs/run.md, "Plots and report").
 * Host only. Returns 0, or 1 after printing the reason.
 */
#ifndef WT_HOST_RUN_REPORT_H
#define WT_HOST_RUN_REPORT_H

#include "run.h"

int wt_run_write_sidecar(const wt_run_summary *s, const wt_robot_desc *d, const wt_run_opts *o, const wt_host_job *hj);

#endif
