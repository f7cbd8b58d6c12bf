/*
 * wt_laser_cfg.h — the simulated laser line scanner's settings as plain
 * data (sim/wt_laser.h uses them). The text form `--sensor "laser …"`, its
 * defaults, ranges and the mount's construction are host/sensorspec.h's.
 */
#ifndef WT_SIM_LASER_CFG_H
#define WT_SIM_LASER_CFG_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define WT_LASER_MAX_POINTS 2048

typedef struct {
    double lookahead_m, standoff_m, rate_hz, latency_s, noise_m, outliers, dropout, fov_m, range_m;
    double max_incidence_rad;
    int points;
    uint64_t seed;
    int lookahead_given;     /* lookahead= was in the spec */
    int has_mount;           /* mount[] set (wt_sensorspec_mount) */
    double mount[16];        /* TCP <- sensor, rigid */
    /* the controller's tracking settings carried with the sensor's spec (firmware/wt_corr.h;
       the scanner model ignores them) */
    double max_corr_m;       /* max_corr=: the largest correction before the seam counts as lost */
    double lost_after_m;     /* lost_after=: no valid feature over this much seam: lost */
    int seek;                /* seek=0|1: search the seam's start before the arc */
} wt_laser_cfg;

#ifdef __cplusplus
}
#endif
#endif
