/*
 * wt_laser.h — the simulated laser line scanner: a laser plane from the
 * torch-mounted sensor across the joint, the profile it sees on the ACTUAL
 * workpiece (sim/wt_workpiece.h), sampled like a real scanner, delivered
 * late. docs/seam-tracking.md §2.
 *
 * ---------------------------------------------------------------- geometry
 * Sensor frame (world <- sensor = world <- TCP · cfg.mount): origin = the
 * laser's virtual point source, z = the viewing axis (toward the work),
 * x = along the laser line (across the joint), y = x × z's complement
 * (the laser plane's normal, y = 0 in the plane). Column i of N casts the
 * ray from the origin through (x_i, 0, standoff), x_i = fov·((i+½)/N − ½):
 * uniform across the line at the standoff depth. A column gives a point
 * (x, z) = λ·(ray) where the ray first meets the part (so faces shadow
 * each other: a wall hides the root from a badly placed sensor), unless
 *   - nothing is hit within the measuring range (standoff ± range/2), or
 *     the first hit is nearer than the range (it still blocks the beam);
 *   - the beam meets the surface more obliquely than cfg.max_incidence;
 *   - the point drops out (probability cfg.dropout).
 * Then range noise N(0, noise²) along the ray, and with probability
 * cfg.outliers the point is replaced by spatter (uniform between 0.6 and 1
 * of the range) or a reflection (up to 3 mm deeper). Only valid points
 * are delivered, in column order; `dropped` counts the others. The camera's
 * own line of sight is not modelled separately (it sits beside the laser in
 * this model): occlusion is the laser's shadowing.
 *
 * ---------------------------------------------------------------- timing
 * wt_laser_update(t, world <- TCP) is called at every control period with
 * the TRUE torch pose (wt_laser_attach does it from the simulator's period
 * hook): when an acquisition is due (every 1/rate s, on the first period
 * boundary at or after it) the profile is taken at that pose and stamped
 * t_acq = t, and becomes available at t_acq + latency (wt_laser_take).
 * Acquisitions therefore fall on period boundaries (±1 period of jitter in
 * the rate, exact timestamps). A silenced sensor (wt_laser_set_silent)
 * acquires nothing.
 *
 * Truth: each profile carries where the ACTUAL seam crosses the laser
 * plane, in sensor coordinates, and the joint's bisector there — for tests
 * and the summary, never for the controller.
 *
 * Cost: every 8th column is cast from the sensor, the others from 1 mm before
 * their neighbours' hits when those agree within 2 mm (an occluder narrower
 * than 8 columns that both neighbours miss would be missed): 4.2 distance
 * evaluations per column on a fillet (6.6 from the sensor), ≈ 1 ms per
 * 640-point profile on the host. Creation allocates the latency queue; update/take do
 * not. Errors: negative errno (-EINVAL with err, -EDOM, -ENOMEM).
 */
#ifndef WT_LASER_H
#define WT_LASER_H

#include <stddef.h>
#include <stdint.h>

#include "wt_feat.h"
#include "wt_laser_cfg.h"
#include "sim.h"
#include "wt_workpiece.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wt_laser wt_laser; /* opaque */

typedef struct {
    uint64_t seq;               /* 1, 2, … per acquisition */
    double t_acq_s;             /* when it was taken (the pose history is read at this time) */
    double t_deliver_s;         /* when it became available */
    int columns;                /* cfg.points */
    int n;                      /* valid points, in column order */
    int dropped;                /* columns without a point */
    float x_m[WT_LASER_MAX_POINTS], z_m[WT_LASER_MAX_POINTS]; /* sensor frame */
    /* the simulator's truth (not part of what a real sensor sends) */
    int truth_valid;            /* the actual seam crosses the plane near the nominal arc length */
    double truth_s_m;           /* its nominal arc length */
    double truth_root_m[3];     /* in the sensor frame (y ≈ 0) */
    double truth_normal[3];     /* the joint's bisector, sensor frame */
    double world_sensor[16];    /* the sensor's true pose at t_acq */
} wt_laser_profile;

typedef struct {
    uint64_t acquired, delivered;     /* profiles */
    uint64_t queue_overflows;         /* profiles lost because the latency queue was full */
    uint64_t points, dropped;         /* columns with and without a point */
    uint64_t outliers;                /* points replaced */
    uint64_t ray_errors;              /* columns the model could not cast (counted as dropped) */
    uint64_t ray_evals;               /* the workpiece's distance evaluations (cost) */
    int silent;
} wt_laser_stats;

/* A scanner looking at wp with cfg (its mount must be set:
 * wt_sensorspec_mount). wp must outlive it. -EINVAL (err), -ENOMEM. */
int wt_laser_create(const wt_laser_cfg *cfg, const wt_wp *wp, wt_laser **out, char *err, size_t errlen);
void wt_laser_destroy(wt_laser *L);
const wt_laser_cfg *wt_laser_config(const wt_laser *L);

/* One profile at the sensor pose world <- sensor (no timing; noise as
 * configured). s_hint: the nominal arc length the sensor looks at (NaN:
 * searched). 0, -EINVAL, -EDOM. */
int wt_laser_scan(wt_laser *L, const double world_sensor[16], double s_hint, wt_laser_profile *out);

/* The period hook's work: acquire if due at time t with the true TCP pose
 * world <- TCP. 0 or a negative errno. */
int wt_laser_update(wt_laser *L, double t_s, const double world_tcp[16]);

/* The oldest profile available at time t: 1 (copied to out), 0 none. */
int wt_laser_take(wt_laser *L, double t_s, wt_laser_profile *out);

/* A smart sensor's output: the oldest profile available at t through the
 * firmware's extractor (firmware/wt_feat.h; prof and work are the caller's
 * scratch). 1 (fr filled: found, or not with its why; an extraction the
 * extractor refuses is "too few points"), 0 none. */
int wt_laser_take_feature(wt_laser *L, double t_s, const wt_feat_cfg *cfg, wt_feat_work *work, wt_laser_profile *prof,
                          wt_feat_result *fr);

/* Silence the sensor (1) or let it talk again (0): --inject sensor_dropout@T. */
void wt_laser_set_silent(wt_laser *L, int silent);

void wt_laser_get_stats(const wt_laser *L, wt_laser_stats *out);

/* Drive the scanner from the simulator: at every period's end (sim.h's
 * period hook) it reads the true TCP and calls wt_laser_update. One sim
 * per scanner. -EINVAL, -ENOSPC (the sim's hooks are full). */
int wt_laser_attach(wt_laser *L, wt_sim *s);
int wt_laser_detach(wt_laser *L, wt_sim *s);

#ifdef __cplusplus
}
#endif
#endif
