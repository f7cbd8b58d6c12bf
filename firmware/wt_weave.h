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
 * WT_E_ARG (NULL, freq and length both or neither > 0, dwells leaving no time
 * to move), WT_E_RANGE (a field outside the range table below),
 * WT_E_NONFINITE. wt_weave_apply adds the offset to a seam point:
 * position, velocity and acceleration including the rotation of W
 * (ω = ṡ·dW, ω̇ = s̈·dW + ṡ²·ddW): v = ṡ t + Rċ + ω×Rc,
 * a = ẍ* + Rc̈ + 2ω×Rċ + ω̇×Rc + ω×(ω×Rc).
 */
#ifndef WT_WEAVE_H
#define WT_WEAVE_H

#include <stdint.h>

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

/*
 * THE RANGE TABLE: the magnitude bounds of every configuration field, one
 * row per field in wt_weave_cfg order. wt_weave_check (both precisions)
 * refuses a value outside its row (WT_E_RANGE), and the host's spec parser
 * (host/seamspec.h) checks the same rows to name the key — so a weave the
 * host accepts, the firmware accepts (the host runs wt_weave_check_f32 on
 * what it will send; tests/unit/test_seam_weave.c checks it on random specs).
 * A value v is in range if min <= v <= max, or v == 0 where zero_ok (0 there
 * means "off" or "the default"). Bounds in SI, as float (exact in both
 * precisions). Why these:
 *   amplitude  0.1 mm .. 50 mm   half the weave width: a groove is mm to cm
 *                                wide (amp=2 means 2 m: refused)
 *   freq       0.01 .. 20 Hz     welders weave at 0.5-5 Hz
 *   length     1 mm .. 1 m       a distance-based period
 *   height     ±50 mm, bias ±50 mm
 *   dwells     0 .. 10 (s, or m for a distance-based weave)
 *   round      0 (= 0.2) or 0.01 .. 0.5   of a move; below 0.01 the velocity
 *                                ramps in a vanishing time (unbounded acceleration)
 *   ramp       0 (no fade) or 1 mm .. 10 m   the envelope fade: below 1 mm its
 *                                derivatives blow up (ramp=1e-30 made the
 *                                control law fail at the weld's start)
 */
typedef enum {
    WT_WEAVE_F_AMPLITUDE = 0,
    WT_WEAVE_F_FREQ,
    WT_WEAVE_F_LENGTH,
    WT_WEAVE_F_HEIGHT,
    WT_WEAVE_F_BIAS,
    WT_WEAVE_F_DWELL_LEFT,
    WT_WEAVE_F_DWELL_CENTRE,
    WT_WEAVE_F_DWELL_RIGHT,
    WT_WEAVE_F_ROUND,
    WT_WEAVE_F_RAMP,
    WT_WEAVE_F_COUNT
} wt_weave_field;

typedef struct {
    const char *key;  /* the spec key ("amp", "freq", …) */
    float min, max;   /* accepted range, SI */
    uint8_t zero_ok;  /* 1: 0 is accepted too */
} wt_weave_range;

extern const wt_weave_range wt_weave_ranges[WT_WEAVE_F_COUNT];

/* 1 if v is within row f of the table. */
int wt_weave_in_range(wt_weave_field f, double v);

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
