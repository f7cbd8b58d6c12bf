/*
 * wt_tast.h — through-arc seam tracking (TAST): the welding current,
 * sampled at the control rate and synchronised to the weave phase, turned
 * once per weave cycle into a measurement of where the ACTUAL seam is
 * relative to the programmed one, in the seam's frame (us, ns)
 * (wt_seam.h, wt_weave.h). Issue 13 §2. Pure: no HAL, no controller; the
 * controller feeds one sample per cycle and applies the result through the
 * correction path (firmware/wt_tast_corr.h until laser's wt_corr is in int).
 *
 * ---------------------------------------------------------------- principle
 * A constant-voltage source's current rises as the contact tip comes closer
 * to the plate: I ≈ I0 + S·(CTWD − c0), S < 0 (sim/wt_arc.h). While the
 * torch weaves across the joint, the samples near the LEFT extreme (weave
 * y >= +window·A, +us) see one face of the joint and those near the RIGHT
 * extreme (y <= −window·A) the other. If the seam is displaced by
 * e = (e_y, e_z) (along us, ns) relative to the torch's weave centre, a
 * planar face with outward normal n (in the (us, ns) plane) moves the CTWD
 * measured along the torch axis d (unit, pointing at the work) by
 *     ΔCTWD = a·e,   a = n / (n·d)           (n·d < 0)
 * — wt_tast_sens_face computes a. The cycle's side means give
 *     ΔCTWD_L = (Ī_L − I_ref,L)/S = a_L·e,   ΔCTWD_R = (Ī_R − I_ref,R)/S = a_R·e,
 * a 2×2 system solved for e. For a symmetric joint with the torch on its
 * bisector (a_L = (−k, −h), a_R = (k, −h)) this is the classic rule: the
 * lateral error from the left−right difference, the height from their mean
 * against the reference; the general form also serves a fillet whose torch
 * leans into the wall (laser's fillet: the floor on one side, the wall on
 * the other, the weave parallel to the floor).
 *
 * References I_ref,L/R: learned as the side means over the first
 * learn_cycles valid cycles (the torch starts on the seam: after touch
 * sensing or by construction), or set (learn_cycles = 0). A seam that
 * already drifts while they are learned puts its offset at the learning
 * cycles into the references: s_ref_m (the learning samples' mean arc
 * length from the first sample's) lets the correction path add back
 * slope·s_ref_m once it knows the drift's slope (wt_tast_corr.h).
 *
 * Synchronisation: the current lags the weave by the power source's time
 * constant and the filters; each current sample is paired with the weave
 * state delay_s earlier (a ring of WT_TAST_DELAY_MAX control cycles). A
 * cycle ends where the (delayed) weave phase wraps (1 → 0).
 *
 * The measurement is ABSOLUTE: e_abs = mean applied correction over the
 * side samples (the caller passes the correction it applied with each
 * sample) + e, so it can be filtered, limited and tabled like a laser
 * feature (the seam's offset at arc length s_m).
 *
 * Quality: 0 (and valid = 0) if a window has fewer than min_samples, or a
 * sample of the cycle was below i_min_A (arc out / short); otherwise
 * 1 − se/max_se_m clipped to [0, 1], se = the standard error of e from the
 * windows' sample spread (‖M⁻¹‖_F · max(se_L, se_R)/|S|).
 *
 * Cost: per sample ≈ 15 flops, no loop; per cycle one 2×2 solve and a
 * square root. Memory: sizeof(wt_tast) ≈ 0.6 KiB. No heap.
 */
#ifndef WT_TAST_H
#define WT_TAST_H

#include <stdint.h>

#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_TAST_DELAY_MAX 64   /* control cycles of weave history (64 ms at 1 kHz) */

typedef struct {
    float slope_A_m;        /* the source's static dI/dCTWD, [-20000, -1000] A/m (the job's) */
    float a_left[2];        /* dCTWD/de at the left (+us) extreme, (us, ns) (wt_tast_sens_face) */
    float a_right[2];       /* ... at the right (−us) extreme; det [a_L; a_R] must be >= 0.05 in size */
    float window;           /* a side sample: |y|/A >= window, [0.3, 0.98] (0.6) */
    float amp_m;            /* the weave amplitude A (> 0) */
    float delay_s;          /* the current's lag behind the weave, [0, WT_TAST_DELAY_MAX·dt) (0.015) */
    float dt_s;             /* the control period, (0, 0.01] */
    uint8_t learn_cycles;   /* 0: references set below; else learned over this many cycles (2) */
    float ref_left_A, ref_right_A; /* set references (learn_cycles = 0) */
    uint16_t min_samples;   /* per side window and cycle (10) */
    float i_min_A;          /* a sample below: the arc was out, the cycle is invalid (15) */
    float max_se_m;         /* quality 0 at this standard error of e, > 0 (0.002) */
} wt_tast_cfg;

/* The defaults above for a source slope S, weave amplitude A, control period dt
 * and the joint's sensitivities; learn over 2 cycles. */
void wt_tast_cfg_default(wt_tast_cfg *c, float slope_A_m, float amp_m, float dt_s, const float a_left[2],
                         const float a_right[2]);
/* WT_OK, WT_E_ARG (a field out of range, a singular pair of faces), WT_E_NONFINITE. */
wt_status wt_tast_cfg_check(const wt_tast_cfg *c);

/* The sensitivity a = n/(n·d) of a planar face with outward normal n seen
 * along the torch axis d (both in (us, ns), any length; the face must face
 * the torch: n·d < 0). WT_E_ARG if it does not (|n̂·d̂| < 0.1: grazing). */
wt_status wt_tast_sens_face(const float n[2], const float d[2], float a[2]);

/* The sensitivities of the two standard joints, the torch on the seam's
 * side σ = +1 (wt_torch.h: the torch body tilted by the work angle w from
 * ns toward +us, so the axis d = (−sin w, −cos w) in (us, ns)):
 *   fillet   the floor (normal ns) on the +us side, the wall through the
 *            root at the included angle θ from the floor on the −us side
 *            (outward normal (sin θ, −cos θ)): laser's fillet (sim/wt_wpdef.h);
 *            left window = floor, right = wall. θ in [30°, 150°].
 *   vgroove  two faces rising from the root at (π − θ)/2 each side (θ the
 *            V's included angle), left window = the +us face. θ in [20°, 160°].
 * WT_E_ARG (angle out of range, a face seen at grazing incidence from this
 * torch: |n̂·d̂| < 0.1), WT_E_NONFINITE. */
wt_status wt_tast_sens_fillet(float angle_rad, float work_rad, float a_left[2], float a_right[2]);
wt_status wt_tast_sens_vgroove(float angle_rad, float work_rad, float a_left[2], float a_right[2]);

/* One control sample. */
typedef struct {
    float current_A;        /* measured welding current */
    float y_m;              /* the weave's lateral offset now (wt_weave_offset c[1], envelope included) */
    float phase;            /* the weave phase now, [0, 1) */
    float s_m;              /* the torch's arc length now */
    float corr_m[2];        /* the correction applied now (us, ns) */
} wt_tast_in;

/* One weave cycle's result. */
typedef struct {
    uint8_t valid;          /* a measurement (learning cycles and invalid cycles: 0) */
    uint8_t learning;       /* this cycle was used to learn the references */
    float e_m[2];           /* the actual seam's offset from the programmed seam (us, ns), absolute */
    float e_rel_m[2];       /* ... relative to the torch's weave centre in this cycle */
    float quality;          /* [0, 1] */
    float s_m;              /* the arc length it applies at: the mean of the side samples' */
    float s_ref_m;          /* the learning cycles' mean arc length from the start (0: set references) */
    float i_left_A, i_right_A, i_mean_A; /* the side means and the whole cycle's mean */
    uint16_t n_left, n_right;
} wt_tast_meas;

typedef struct {
    float y, phase, s, corr[2];
} wt_tast_hist;

typedef struct {
    uint32_t n;
    float sum, sum2, s, corr[2];
} wt_tast_win;

typedef struct {
    wt_tast_cfg cfg;
    float minv[4];          /* [a_L; a_R]⁻¹, row-major */
    uint32_t delay_n;       /* delay_s / dt, rounded */
    wt_tast_hist hist[WT_TAST_DELAY_MAX];
    uint32_t hist_n, hist_head;
    float last_phase;
    uint8_t started;        /* a phase wrap was seen: the windows hold a whole cycle */
    uint8_t bad_sample;
    wt_tast_win left, right;
    float cyc_sum;
    uint32_t cyc_n;
    uint8_t learned;        /* cycles learned so far */
    float ref_acc[2];
    float ref[2];           /* I_ref,L, I_ref,R */
    float s_first, s_learn_acc, s_ref; /* the first sample's s, Σ of the learning cycles' s_m, s_ref_m */
    /* counters */
    uint32_t n_cycles, n_valid, n_invalid;
} wt_tast;

/* Start (clears everything). WT_E_ARG / WT_E_NONFINITE as wt_tast_cfg_check. */
wt_status wt_tast_start(wt_tast *t, const wt_tast_cfg *cfg);

/* Feed one control sample. Returns 1 when a weave cycle ended with this
 * sample (out filled: valid or not), 0 otherwise (out untouched). A
 * non-finite sample is counted as a bad sample (the cycle turns invalid). */
int wt_tast_sample(wt_tast *t, const wt_tast_in *in, wt_tast_meas *out);

#ifdef __cplusplus
}
#endif
#endif
