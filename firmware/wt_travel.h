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
 * Time-scaling (wt_travel_set_scale): where the planner (host/plan.h, run
 * --speed-limit auto) finds the programmed speed infeasible, the plan's own
 * clock τ runs slower than real time t: s(t) = S(τ(t)), τ̇ = r(t) with r
 * falling from 1 to r_w and back in each window along
 * b(x) = (1 − cos πx)/2 over the window's ramp time T. Then
 *     ṡ = S'r,  s̈ = S''r² + S'ṙ,  s⃛ = S'''r³ + 3S''rṙ + S'r̈,
 * |ṙ| <= (1 − r_w)π/(2T), |r̈| <= (1 − r_w)π²/(2T²): with
 * T >= max(π v(1 − r_w)/(2a), π sqrt(v(1 − r_w)/(2j))) the scaling adds at
 * most a and j to a cruise at v (the planner chooses T so). τ(t) has a
 * closed form (the integral of b), so evaluation stays O(1) per window. A
 * window starting before the start ramp ends, or at the stop ramp, only
 * slows it further. The controlled stop plans from the state it is in.
 *
 * Costs: every function is O(1) except wt_travel_plan (O(segments)) and
 * wt_travel_eval (O(log segments) + ≤ 7 phases + O(windows)). Cycle-safe (no loops beyond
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
#define WT_TRAVEL_MAX_WIN 16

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
