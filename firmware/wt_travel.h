/*
 * wt_travel.h — the time law s(t) along a seam: constant travel speed with
 * jerk-limited (S-curve) start and stop ramps, and the controlled early stop.
 *
 * S-curve (wt_scurve_plan): rest to rest over a length L with |ṡ| <= v,
 * |s̈| <= a, |s⃛| <= j. Seven phases of constant jerk
 *     +J (Tj) | 0 (Ta) | −J (Tj) | 0 (Tv, cruise at v) | −J (Tj) | 0 (Ta) | +J (Tj)
 * with J = j. If v·j < a² the acceleration peaks at sqrt(v·j) < a (Ta = 0).
 * If L is too short to reach v, the peak speed v' < v solves
 * v'(v'/a + a/j) = L (a reached) or 2 v'^{3/2}/sqrt(j) = L (not reached) —
 * closed forms, no iteration. So s, ṡ, s̈ are continuous (motors never see a
 * step in velocity or acceleration) and jerk is bounded by j.
 *
 * Travel plan (wt_travel_plan): a sequence of segments between stop points
 * (the corners of a PASSES seam: wt_seam_segment()), one S-curve each, back
 * to back. wt_travel_plan_seam() takes the segments from an initialised seam
 * and can extend a closed seam by an overlap (the weld passes its start).
 *
 * Controlled stop (wt_travel_stop_plan): from any state (s, ṡ >= 0, s̈) —
 * the controller's STOPPING state — the time-optimal jerk-bounded stop along
 * the seam: jerk −j until s̈ = −a (or less deep), hold, jerk +j so that s̈ and
 * ṡ reach 0 together. Reports its duration and stopping distance. ṡ never
 * goes negative. Only a state that cannot be stopped without reversing at
 * jerk j (s̈ < 0 and ṡ < s̈²/2j — never produced by these plans) is brought to
 * rest with the smallest sufficient jerk s̈²/(2ṡ), reported in j_used.
 *
 * Costs: every function is O(1) except wt_travel_plan (O(segments)) and
 * wt_travel_eval (O(log segments) + ≤ 7 phases). Cycle-safe (no loops beyond
 * those bounds). No heap. Errors: WT_E_ARG (NULL, limits <= 0, length <= 0,
 * non-increasing bounds, too many segments), WT_E_NONFINITE (NaN/Inf).
 * Outputs are written only on WT_OK. Times in s from the plan's start;
 * evaluation before 0 gives the start at rest, after the end the end at rest.
 */
#ifndef WT_TRAVEL_H
#define WT_TRAVEL_H

#include <stdint.h>
#include "wt_seam.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_TRAVEL_MAX_SEG WT_SEAM_MAX_SEG

#define WT_SD_R float
#define WT_SD_N(n) n##_f32
#include "wt_travel_decl.inc"
#undef WT_SD_R
#undef WT_SD_N
#define WT_SD_R double
#define WT_SD_N(n) n##_f64
#include "wt_travel_decl.inc"
#undef WT_SD_R
#undef WT_SD_N

#ifdef __cplusplus
}
#endif
#endif
