/*
 * wt_tast_corr.h — ARC-ADAPTER (temporary, issue 13 §2): the minimal
 * correction path TAST's measurements go through until laser's shared
 * correction path (firmware/wt_corr.h, branch `laser`) is in int. The lead
 * switches it over: every wt_tast_meas (absolute seam offset e_m in
 * (us, ns) at arc length s_m, quality) becomes one measurement stored in
 * wt_corr's table at s_m (wt_corr needs an entry point taking an offset at
 * an arc length directly — the part of wt_corr_feature after the matching),
 * and the controller reads wt_corr_offset as for the laser. Nothing else
 * here is meant to survive the switch.
 *
 * What it does: per weave cycle an α-β tracker along the seam: the offset
 * e and its slope de/ds, predicted to the measurement's arc length s_m,
 * corrected by the residual r weighted by the quality q
 * (e += gain·q·r per axis — gain_lat along us, gain_h along ns, the
 * `--tast` keys — de/ds += beta·q·r/Δs, |de/ds| <= max_slope), so a seam
 * that drifts steadily is followed without lag (a first-order filter lags a
 * ramp by (1 − gain)/gain cycles). Per control cycle the target is the
 * tracker predicted to the torch's arc length, clamped to
 * |target| <= max_corr_m (the seam is lost if it needs more: `lost` is
 * set, the target held at the limit), and the applied correction moves
 * toward it at most max_rate_m_s·dt (its velocity for the setpoint's
 * feed-forward).
 * Pure, O(1), no heap.
 */
#ifndef WT_TAST_CORR_H
#define WT_TAST_CORR_H

#include <stdint.h>

#include "wt_status.h"
#include "wt_tast.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float gain_lat, gain_h; /* α per cycle, lateral (us) and height (ns), (0, 1] (0.4 each) */
    float beta;            /* β per cycle, [0, 1] (0.1; 0: a first-order filter) */
    float max_slope;       /* |de/ds| bound, [0, 0.2] (0.05 = 50 mm per m) */
    float min_quality;     /* measurements below are ignored, [0, 1) (0.2) */
    float max_corr_m;      /* (0, 0.05] (0.01) */
    float max_rate_m_s;    /* > 0 (0.005) */
} wt_tast_corr_cfg;

typedef struct {
    wt_tast_corr_cfg cfg;
    float e_m[2], slope[2];  /* the tracker: offset at s_last, de/ds (us, ns) */
    float s_last_m, s_ref_m;
    uint8_t have;            /* a measurement was used */
    float target_m[2], applied_m[2], v_m_s[2]; /* (us, ns) */
    uint8_t lost;
    uint32_t n_used, n_ignored;
} wt_tast_corr;

void wt_tast_corr_cfg_default(wt_tast_corr_cfg *c);
wt_status wt_tast_corr_start(wt_tast_corr *k, const wt_tast_corr_cfg *c);
/* One cycle's measurement (ignored if not valid or below min_quality). */
void wt_tast_corr_measure(wt_tast_corr *k, const wt_tast_meas *m);
/* The torch at arc length s_m: the target there, the rate limiter advanced
 * by dt_s (applied_m / v_m_s updated). */
void wt_tast_corr_step(wt_tast_corr *k, float dt_s, float s_m);

#ifdef __cplusplus
}
#endif
#endif
