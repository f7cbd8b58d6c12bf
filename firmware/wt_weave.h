/*
 * wt_weave.h — weaving: an oscillation superimposed across the seam in its
 * local frame W = [t us ns] (wt_seam.h), what industrial welders add to fill a
 * wide groove. The paper has none; without weaving (shape NONE) the torch
 * follows the programmed curve exactly.
 *
 * Offset of the torch point from p(s), in W:  c = (along t, across us, up ns)
 *
 *   across = e(s)·(y(θ) + bias)      y: the pattern, |y| <= A, +A = left (+us)
 *   up     = e(s)·height·(y/A)²      lifts the torch at the sides (V/U groove)
 *   along  = e(s)·A·cos(angle)       CIRCLE only (the torch circles, ccw seen from ns)
 *
 * One period (time 1/freq_hz, or distance length_m of travel) is, in order:
 *   move centre→left, dwell left, move left→centre, dwell centre,
 *   move centre→right, dwell right, move right→centre, dwell centre.
 * The four moves share what the dwells leave (it must be > 0). Move shapes:
 *   ZIGZAG     straight moves at constant speed; the velocity ramps linearly
 *              to 0 over `round` (fraction of a move, (0, 0.5]) where the move
 *              stops (always at the sides, at the centre when it dwells), so
 *              position and velocity are continuous (acceleration is bounded,
 *              piecewise constant).
 *   TRAPEZOID  ZIGZAG with plateaus: side dwells default to period/8 each when
 *              both are 0.
 *   SINE       y = A·sin(angle), the angle advancing uniformly through each
 *              quarter (ramped the same way at a centre dwell).
 *   CIRCLE     (along, across) = A·(cos, sin)(angle); the angle stops at every
 *              dwell, so the dwells are points on the circle.
 * The phase variable is time (freq_hz > 0) or arc length (length_m > 0):
 * exactly one. Distance-based weaving stops with the travel.
 *
 * Envelope e(s): quintic smootherstep from 0 to 1 over ramp_m at the start and
 * back to 0 over ramp_m before seam_length (if > 0), so the weave fades in and
 * out with zero offset, velocity and acceleration at the ends (ramp_m = 0: no
 * envelope — then the offset starts with the pattern's own value 0 but a
 * non-zero velocity; the host default is one weave period of travel).
 *
 * wt_weave_eval: O(1) (≤ 8 pattern pieces, no loop on the phase). Errors:
 * WT_E_ARG (NULL, amplitude <= 0 with a shape, freq and length both or neither
 * > 0, dwells < 0 or leaving no time to move, round outside (0, 0.5], ramp
 * < 0), WT_E_NONFINITE. wt_weave_apply adds the offset to a seam point:
 * position, velocity and acceleration including the rotation of W
 * (ω = ṡ·dW, ω̇ = s̈·dW + ṡ²·ddW): v = ṡ t + Rċ + ω×Rc,
 * a = ẍ* + Rc̈ + 2ω×Rċ + ω̇×Rc + ω×(ω×Rc).
 */
#ifndef WT_WEAVE_H
#define WT_WEAVE_H

#include "wt_seam.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    WT_WEAVE_NONE = 0,
    WT_WEAVE_ZIGZAG,
    WT_WEAVE_SINE,
    WT_WEAVE_CIRCLE,
    WT_WEAVE_TRAPEZOID,
    WT_WEAVE_SHAPE_COUNT
} wt_weave_shape;

/* "none", "zigzag", "sine", "circle", "trapezoid" */
const char *wt_weave_shape_str(wt_weave_shape s);

#define WT_SD_R float
#define WT_SD_N(n) n##_f32
#include "wt_weave_decl.inc"
#undef WT_SD_R
#undef WT_SD_N
#define WT_SD_R double
#define WT_SD_N(n) n##_f64
#include "wt_weave_decl.inc"
#undef WT_SD_R
#undef WT_SD_N

#ifdef __cplusplus
}
#endif
#endif
