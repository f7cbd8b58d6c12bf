/*
 * seamtrack.h — seam tracking on the host side of `weldtrack run`: the
 * command line's `--sensor "laser …"` and `--workpiece "…"` turned into the
 * job's seam-sensor section (wt_job.seamtrack, firmware/wt_corr.h), the
 * simulator's actual part and laser scanner (sim/wt_workpiece.h,
 * sim/wt_laser.h) for the in-process transport, and the summary's
 * measurements against the ACTUAL seam. docs/seam-tracking.md §4–§5.
 *
 * The actual part: the seam file's `workpiece …` lines or --workpiece (not
 * both: which one is meant would be a guess); the joint from the seam
 * spec's joint= keys. Without either the part is the nominal one.
 *
 * Measured (wt_seamtrack_sim_measure, every cycle of the weld phase, the
 * arc on, against the simulator's true TCP):
 *   seam_err = |TCP − the actual seam's nearest point| (its us and ns
 *   components: the along-seam component is 0 at the nearest point);
 *   RMS and max "after the start": from the end of the start ramp on, as
 *   pos_err_* (run.h); seam_err_converge_s = the time from the weld's first
 *   cycle after which it stays within WT_SEAMTRACK_CONVERGED_M (null if the
 *   weld ends outside it; the start's own settling counts here).
 * The sensor's counts are the controller's (wt_ctl_status.seam_*).
 *
 * Host only. Errors: -1 with one line naming the option and the key.
 */
#ifndef WT_HOST_SEAMTRACK_H
#define WT_HOST_SEAMTRACK_H

#include <stddef.h>

#include "job.h"
#include "run.h"
#include "sensorspec.h"
#include "sim.h"
#include "wpspec.h"
#include "wt_feat.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_SEAMTRACK_CONVERGED_M 2e-4 /* the industrial ±0.2 mm of a tracked seam */

typedef struct {
    int has_sensor;          /* --sensor given */
    int has_part;            /* an actual part (workpiece lines, --workpiece, or the sensor's need) */
    wt_laser_cfg laser;      /* the scanner (mount set) */
    wt_feat_cfg feat;        /* the extractor for the seam's joint */
    wt_wp_def part;          /* the actual part's deviation from the nominal */
    wt_joint_def joint;
} wt_seamtrack_spec;

/* Resolve the options for a prepared job (the seam placed): fills *sp and,
 * with a sensor, hj->job.seamtrack (enabled, mount, look-ahead, latency,
 * rate; the other settings at the defaults of firmware/wt_corr.h). sensor
 * and workpiece may be NULL. -1 with err ("--sensor: rate=5: …",
 * "--workpiece: … and the seam file's workpiece lines: give one"). */
int wt_seamtrack_setup(const wt_robot_desc *d, wt_host_job *hj, const char *sensor, const char *workpiece,
                       wt_seamtrack_spec *sp, char *err, size_t errlen);

/* The in-process simulator's side: the actual part, the scanner attached
 * to sim (with a sensor), the measurements. */
typedef struct wt_seamtrack_sim wt_seamtrack_sim;
int wt_seamtrack_sim_open(const wt_seamtrack_spec *sp, const wt_host_job *hj, wt_sim *sim, wt_seamtrack_sim **out,
                          char *err, size_t errlen);
/* The scanner (NULL without a sensor). */
struct wt_laser *wt_seamtrack_sim_laser(wt_seamtrack_sim *st);
/* One recorded cycle (its telemetry says whether it welds): measured, and
 * in the weld rec->seam_act (the actual seam's nearest point) set. */
void wt_seamtrack_sim_measure(wt_seamtrack_sim *st, wt_run_rec *rec);
/* Into the summary: the seam_err_* statistics, and from the controller's
 * last status the correction and the sensor's counts. */
void wt_seamtrack_sim_summary(const wt_seamtrack_sim *st, const wt_ctl_status *cs, wt_run_summary *sum);
void wt_seamtrack_sim_close(wt_seamtrack_sim *st);

#ifdef __cplusplus
}
#endif
#endif
