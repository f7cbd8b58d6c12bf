/*
 * wt_corr.h — seam tracking's correction path: joint features from a seam
 * sensor (a laser line scanner: the root point in the sensor's plane, its
 * acquisition time) turned into a correction of the programmed seam,
 * indexed by arc length, that the controller adds to its setpoint.
 * docs/seam-tracking.md §4. Pure: no HAL, no controller; the controller
 * (wt_ctl_seam.c) feeds it and asks it.
 *
 * ---------------------------------------------------------------- data path
 *  1. Pose history. Every hist_every-th cycle the controller records its
 *     estimate of the torch pose (world <- TCP from the joint estimate q̂)
 *     with the arc length s the torch is at, stamped with the sample's time:
 *     a ring of WT_CORR_HIST entries (wt_corr_record).
 *  2. A feature (wt_corr_feature): the root (x, z) in the sensor frame (the
 *     laser plane y = 0), acquired at t_acq. The pose at t_acq is
 *     interpolated from the history (position linear, rotation of the
 *     nearer entry; a feature older than the history is `dropped`: its pose
 *     is unknown), the root goes to the world:
 *         p_w = T_tcp(t_acq) · mount · (x, 0, z),
 *     and is matched to the NOMINAL seam at the arc length it looks at: the
 *     foot point s_f of p_w on the seam, Newton from s(t_acq) + lookahead
 *     (the forerun problem: the sensor sees the seam ahead of the torch), at
 *     most 4 steps; open seams continue straight past their ends. The
 *     offset d = p_w − p(s_f) ⊥ t is kept as (e_y, e_z) = (d·us, d·ns) in
 *     the seam's torch frame at s_f, quality-weighted, in a table of
 *     WT_CORR_BINS bins of bin_m along s (a ring over s: it spans
 *     WT_CORR_BINS·bin_m, far more than the look-ahead).
 *  3. The offset at the torch (wt_corr_offset): a weighted local linear fit
 *     of the bins within ±window_m/2 of s (exact on ramps: a rotated part
 *     is tracked without lag), or the nearest data ahead within 2·lookahead
 *     (the start without a seam search), or, with no data at all, the
 *     last value held. Then clamped to max_corr_m and rate-limited
 *     (|Δ| <= max_rate_m_s·dt) into the
 *     applied offset δ = e_y·us(s) + e_z·ns(s), with its velocity
 *     (dδ/ds·ṡ from the fit's slope, or the rate-limited step) for the
 *     setpoint's feed-forward.
 *
 * Features are rejected (counted, never stored) when not found by the
 * extractor, below min_quality, non-finite, when the foot point does not
 * converge, or when |d| > max_dev_m (a joint seen where no plausible part
 * can be). The controller judges the applied offset: |target| > max_corr_m
 * or no valid feature over lost_after_m of seam = the seam is lost.
 *
 * Cost: record ≈ 30 flops; a feature ≈ 4 seam evaluations + 100 flops; the
 * offset ≈ window_m/bin_m bins + one seam evaluation. Memory:
 * sizeof(wt_corr) ≈ 11 KiB (history 7 KiB, table 4 KiB). No heap, every
 * loop bounded by a constant.
 */
#ifndef WT_CORR_H
#define WT_CORR_H

#include <stdint.h>

#include "wt_seam.h"
#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_CORR_HIST 128
#define WT_CORR_BINS 256

/* The job's seam-sensor section (wt_job.seamtrack). */
typedef struct {
    uint8_t enabled;        /* 0: no seam tracking (the rest is ignored) */
    uint8_t seek;           /* 1: scan the start region before the arc (seam finding) */
    float mount[16];        /* TCP <- sensor, rigid, row-major (the robot file's calibration) */
    float lookahead_m;      /* where the sensor looks ahead of the TCP, (0, 0.2] */
    float latency_s;        /* the sensor's latency, [0, 0.2] (the history's span) */
    float rate_hz;          /* its profile rate, [1, 2000] (the watchdog's default) */
    float bin_m;            /* the table's resolution along s, [1e-4, 1e-2] (1 mm); the ring of
                               WT_CORR_BINS bins must span 1.25 (look-ahead + window) + 10 mm */
    float window_m;         /* the local fit's width, [bin_m, min(0.05, 64 bin_m)] (6 mm) */
    float max_corr_m;       /* |correction| above this: the seam is lost, (0, 0.05] (10 mm) */
    float max_dev_m;        /* a feature farther from the nominal seam is rejected, >= max_corr_m (15 mm) */
    float max_rate_m_s;     /* the applied correction changes at most this fast, > 0 (0.02) */
    float lost_after_m;     /* no valid feature over this much seam: lost, > 0 (0.01) */
    float watchdog_s;       /* no message from the sensor this long: fault, > 0 (latency + 3/rate + 10 ms) */
    float min_quality;      /* features below are rejected, [0, 1) (0.2) */
    float seek_speed_m_s;   /* seam finding's peak speed, > 0 (0.02) */
} wt_corr_cfg;

/* The defaults above for a sensor at look-ahead L, latency and rate; mount
 * identity (set it), enabled 1, seek 1. */
void wt_corr_cfg_default(wt_corr_cfg *c, float lookahead_m, float latency_s, float rate_hz);
/* WT_OK or WT_E_ARG (a value out of its range, a non-rigid mount). */
wt_status wt_corr_cfg_check(const wt_corr_cfg *c);

/* One feature as the sensor reports it (hal.h's hal_seam_feature carries
 * the same). */
typedef struct {
    float t_acq_s;          /* acquisition time, the controller's motion clock */
    uint8_t found;          /* the extractor found a joint */
    float root_m[2];        /* (x, z), sensor frame */
    float quality;          /* [0, 1] */
} wt_corr_feat;

typedef struct {
    float t_s, s_m;
    float p[3], R[9];       /* world <- TCP (row-major rotation) */
} wt_corr_pose;

typedef struct {
    int32_t key;            /* the bin's index along s (round(s/bin)); INT32_MIN empty */
    float w, ey, ez;        /* Σq, Σq·e_y, Σq·e_z */
} wt_corr_bin;

typedef enum {
    WT_CORR_USED = 0,      /* stored */
    WT_CORR_NOT_FOUND,     /* no joint, low quality, non-finite */
    WT_CORR_NO_MATCH,      /* the foot point did not converge, or |d| > max_dev_m */
    WT_CORR_LATE           /* older than the pose history */
} wt_corr_verdict;

typedef struct {
    wt_corr_cfg cfg;
    const wt_seam_f32 *seam;
    float length_m;
    uint8_t closed;
    wt_corr_pose hist[WT_CORR_HIST];
    uint32_t hist_n, hist_head;           /* entries, the next slot */
    wt_corr_bin bin[WT_CORR_BINS];
    float e_app[2];                       /* applied (e_y, e_z) */
    float s_valid_max;                    /* the largest s_f of a stored feature (-1e30: none) */
    uint8_t have_valid, have_target;
    /* counters since start */
    uint32_t n_features, n_rejected, n_dropped;
    float corr_max_m;                     /* the largest |applied correction| */
} wt_corr;

/* Start tracking a seam (initialised, not owned): clear the history and the
 * table. WT_E_ARG (cfg invalid, seam NULL). */
wt_status wt_corr_start(wt_corr *t, const wt_corr_cfg *cfg, const wt_seam_f32 *seam);

/* Record the torch pose T (world <- TCP, row-major 4×4) at time t_s, the
 * torch at arc length s_m (the seam search: s < 0 on the straight
 * continuation before the start). */
void wt_corr_record(wt_corr *t, float t_s, float s_m, const float T[16]);

/* One feature: match and store it (see the top). s_f (may be NULL) gets the
 * matched arc length when stored. */
wt_corr_verdict wt_corr_feature(wt_corr *t, const wt_corr_feat *f, float *s_f);

/* The nominal seam's point at any arc length: clamped and continued
 * straight past the ends of an open seam, wrapped on a closed one. */
wt_status wt_corr_seam_at(const wt_corr *t, float s_m, wt_seam_point_f32 *pt);

typedef struct {
    float target_m[2];      /* the table's (e_y, e_z) at s, clamped to max_corr_m (before the rate limit) */
    float slope[2];         /* its d/ds */
    float off_m[3];         /* the applied offset, world */
    float v_m_s[3];         /* its velocity, world */
    float target_norm_m;    /* |the table's value| before the clamp (> max_corr_m: the seam is lost) */
    uint8_t have_data;      /* the target came from the table (else held) */
} wt_corr_out;

/* The correction at arc length s for the torch moving at ṡ = sd (m/s),
 * advancing the rate limiter by dt (s): out. The frame (us, ns) is the
 * seam's at s (pt, evaluated by the caller). */
void wt_corr_offset(wt_corr *t, const wt_seam_point_f32 *pt, float sd, float dt, wt_corr_out *out);

/* No valid feature over lost_after_m ahead of the torch at s: the distance
 * the sensor has looked without one (> lost_after_m: lost), 0 otherwise. */
float wt_corr_blind_m(const wt_corr *t, float s_m);

#ifdef __cplusplus
}
#endif
#endif
