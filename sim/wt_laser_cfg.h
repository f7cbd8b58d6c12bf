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
} wt_laser_cfg;

#ifdef __cplusplus
}
#endif
#endif
