/*
 * sensorspec.h — the seam sensor as text: `--sensor "laser key=value …"`
 * (docs/seam-tracking.md §2). Host only; plain data for the simulated
 * scanner (sim/wt_laser.h) and, later, the controller's sensor settings.
 *
 *   laser                     the only kind: a laser line (profile) scanner
 *     lookahead=M   0.03      where the laser line meets the work, ahead of
 *                             the TCP along the travel direction (tool x), m,
 *                             [0.005, 0.1]; builds the mount when the robot
 *                             file has no `sensor_mount` (see below)
 *     standoff=M    0.08      sensor origin to the work along its axis, m, [0.02, 0.3]
 *     rate=HZ       200       profiles per second, [10, 1000]
 *     latency=S     0.01      acquisition to delivery, s, [0, 0.2]
 *     noise=M       3e-5      Gaussian range noise σ, m, [0, 1e-3]
 *     outliers=FRAC 0         points replaced by spatter (nearer) or
 *                             reflections (up to 3 mm deeper), [0, 0.5]
 *     dropout=FRAC  0.01      points lost at random, [0, 0.9]
 *     fov=M         0.02      width of the laser line at the standoff, m, [0.002, 0.2]
 *     points=N      640       columns (points) per profile, [16, 2048]
 *     range=M       0.04      measuring depth, centred on the standoff, m, (0, 2·standoff)
 *     incidence=DEG 80        no point where the beam meets the surface more
 *                             obliquely than this from its normal, (0, 90]
 *     seed=N        1         the noise's random sequence
 *   the controller's tracking settings (firmware/wt_corr.h), carried here:
 *     max_corr=M    0.01      a larger correction: the seam is lost, [1e-4, 0.05]
 *     lost_after=M  0.01      no valid joint feature over this much seam: lost, [1e-3, 0.1]
 *     seek=0|1      1         search the seam's start region before the arc
 *
 * The mount (TCP <- sensor): the robot file's calibrated `sensor_mount` if
 * it has one, else sensor origin at (lookahead, 0, −standoff) in TCP
 * coordinates, viewing along the torch axis (sensor z = tool z), the laser
 * line across the seam (sensor x = tool y, sensor y = −tool x). With a
 * robot-file mount, lookahead= must agree with it (within 1 mm) or be left
 * out: a calibrated mount is not overridden silently.
 *
 * Errors: -1 with one line naming the key ("--sensor: rate=5: must be in
 * [10, 1000] Hz", "--sensor: unknown key 'rat' (known: …)").
 */
#ifndef WT_HOST_SENSORSPEC_H
#define WT_HOST_SENSORSPEC_H

#include <stddef.h>
#include <stdint.h>

#include "robotfile.h"
#include "wt_laser_cfg.h" /* wt_laser_cfg, the plain data (sim/) */

#ifdef __cplusplus
extern "C" {
#endif


/* The defaults above (no mount yet). */
void wt_laser_cfg_default(wt_laser_cfg *c);

/* Parse `laser key=value …` into c (defaults for every key not given). */
int wt_sensorspec_parse(const char *text, wt_laser_cfg *c, char *err, size_t errlen);

/* Set c->mount: the robot's calibrated mount, or the one built from
 * lookahead/standoff; -1 if both a mount and a disagreeing lookahead= are given. */
int wt_sensorspec_mount(wt_laser_cfg *c, const wt_robot_desc *d, char *err, size_t errlen);

/* The look-ahead of a mount: where the sensor's axis crosses the TCP's x–y
 * plane, along tool x (m); NaN if the axis is parallel to that plane. */
double wt_laser_mount_lookahead(const double mount[16]);

#ifdef __cplusplus
}
#endif
#endif
