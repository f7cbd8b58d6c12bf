/*
 * wt_spline.h — fitted seams: a table of quintic spline spans evaluated by
 * arc length, with exact arc-length derivatives (the `points` seam kind of
 * wt_seam.h; the host fits the table, host/seam_points.h).
 *
 * A span j is a quintic in its local parameter ξ ∈ [0, 1] (workpiece frame, m):
 *
 *     p(ξ) = Σ_{k=0..5} c[k] ξ^k,     a(ξ) = Σ_{k=0..5} ang[k] ξ^k
 *
 * (a = the taught torch work and travel angle offsets, rad; zero when the
 * points carry no orientation). Spans join C⁴ in space (the host's B-spline
 * fit); consecutive spans are consecutive in arc length: span j covers
 * s ∈ [s0_m, s0_m + len_m]. len_m is the 5-point Gauss–Legendre quadrature
 * of |dp/dξ| over [0, 1] — the same rule the evaluation uses on [0, ξ], so
 * s(ξ) is continuous across span ends by construction (the host checks that
 * one GL5 panel agrees with two to 1e-10 relative, and splits spans until it
 * does: s is arc length to that accuracy).
 *
 * wt_spline_eval(s): binary search of the span (⌈log₂ n⌉ rounds), then Newton
 * on GL5(0, ξ) = s − s0 from ξ = (s − s0)/len, at most WT_SPLINE_NEWTON_MAX
 * steps (quadratic; spans parameterised close to arc length by the host need
 * 2–3), then the arc-length jets from the ξ-derivatives P1…P4 by the chain
 * rule with u = ξ(s), v = |P1|, a = P1·P2:
 *
 *     u' = 1/v,  u'' = −a/v⁴,  u''' = B/v,  B = −(P2·P2 + P1·P3)/v⁴ + 4a²/v⁶
 *     u'''' = (B_u − B a/v²)/v², B_u = −(3P2·P3 + P1·P4)/v⁴ + 12 a(P2·P2 + P1·P3)/v⁶ − 24a³/v⁸
 *     p' = P1 u',  p'' = P2 u'² + P1 u'',  p''' = P3 u'³ + 3P2 u'u'' + P1 u''',
 *     p'''' = P4 u'⁴ + 6P3 u'²u'' + P2(3u''² + 4u'u''') + P1 u''''
 *
 * so |p'| = 1 exactly and κ, τ, κ', τ' are the curve's own (they do not
 * depend on the parameterisation). Continuous up to p'''' across spans: the
 * trihedral, κ, τ, their s-derivatives and the frame rates are continuous.
 *
 * Cost per eval (M4F, f32): log₂ n rounds + ≤ WT_SPLINE_NEWTON_MAX × (5 quartic
 * evaluations + 5 sqrt) + the jets (≈ 150 flops). No loop runs longer than a
 * compile-time constant or ⌈log₂ n⌉.
 *
 * Errors: WT_E_ARG (NULL, n = 0, a span of zero length, spans not contiguous
 * in s or in space), WT_E_NONFINITE (NaN/Inf coefficients or s),
 * WT_E_RANGE (s outside [s0 of the first span, end of the last] by more than
 * 1e-6 relative), WT_E_SINGULAR (|dp/dξ| = 0: a cusp). Outputs are written
 * only on WT_OK.
 *
 * Memory: 132 bytes per span in f32; the table is the caller's (const, may
 * live in flash). _f32 is the firmware path, _f64 the host's reference.
 */
#ifndef WT_SPLINE_H
#define WT_SPLINE_H

#include <stdint.h>
#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_SPLINE_NEWTON_MAX 6 /* arc-length inversion steps per eval */

#define WT_SD_R float
#define WT_SD_N(n) n##_f32
#include "wt_spline_decl.inc"
#undef WT_SD_R
#undef WT_SD_N
#define WT_SD_R double
#define WT_SD_N(n) n##_f64
#include "wt_spline_decl.inc"
#undef WT_SD_R
#undef WT_SD_N

#ifdef __cplusplus
}
#endif
#endif
