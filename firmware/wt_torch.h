/*
 * wt_torch.h — the desired tool pose along a seam (ERRATA §4.2):
 *     [s n a p] = [e_T e_N e_B p]·E⁻¹,
 * generalised to the seam's torch reference frame W = [t us ns] (wt_seam.h):
 * R_tool = R_W·E⁻¹, E⁻¹ = Rx(−σ·w)·Ry(−γ)·Rx(π) (rotations about W's own
 * axes), with w the work angle, γ the travel angle, σ = the seam's `side`.
 *
 * Tool (torch) frame convention — chosen, documented, tested:
 *   tool z  = the torch axis, pointing FROM the torch INTO the work (the
 *             approach vector a). With w = γ = 0: z = −ns (straight down onto
 *             the surface).
 *   tool x  = along the travel direction (x = t for w = γ = 0).
 *   tool y  = z × x (= −us for w = γ = 0).
 *   TCP     = the wire tip at the seam point (the tool's origin).
 * Work angle w: tilt of the torch BODY (−z) from ns toward σ·us, i.e. toward
 *   the second surface of a two-surface seam (saddle: toward the branch pipe;
 *   planar curve on a plate: toward the tube wall's outside; ISECT: toward
 *   surface 2's outward side), in the plane normal to t. With `bisect` set the
 *   work angle is corner/2 + work_rad: the torch bisects the fillet between
 *   the two surfaces (45° where they meet at a right angle), varying along
 *   the seam (its rate enters ω and ω̇).
 * Travel angle γ: positive = PUSH (the torch axis z leans forward, z·t > 0,
 *   the body trails); negative = drag.
 * Which normal the work angle is measured from, per kind (ns):
 *   LINE, ARC: the plate normal (`normal`); HELIX: the pipe's outward normal
 *   (−e_N, not e_B); CURVE: the plate normal +z; ISECT: ∇φ1/|∇φ1|; SADDLE:
 *   the main pipe's outward normal; PASSES: the surface's outward normal.
 *   The Frenet frame alone would not give these (a space curve's e_B is not
 *   a surface normal), hence ns/us in every seam point.
 *
 * Taught angles (POINTS seams, wt_seam_point.taught_rad): w += taught work
 *   offset, γ += taught travel offset, both varying along s.
 * Angular velocity: ω = ṡ·dW − σ·ẇ·t − γ̇·y1,
 *   ω̇ = s̈·dW + ṡ²·ddW − σ·ẅ·t − σ·ẇ·(ṡ dW × t) − γ̈·y1 − γ̇·(ω1 × y1),
 * with y1 = W·Rx(−σw)·e_y (the travel-angle axis), ω1 = ṡ dW − σẇ t,
 * ẇ = ½ corner'·ṡ (bisecting) + taught'·ṡ, ẅ likewise with s̈; γ̇, γ̈ from
 * the taught travel offset (0 on the other kinds).
 * Position, velocity and acceleration come from wt_weave_apply (the seam point
 * itself when the weave is NULL). 2–3 axis robots use only the position
 * rows; the 6-axis controller the whole target.
 *
 * O(1), ≈ 200 flops, 4 sin/cos. Errors: WT_E_ARG (NULL, |w| or |γ| >= 85°,
 * bisected work angle beyond ±85°), WT_E_NONFINITE.
 */
#ifndef WT_TORCH_H
#define WT_TORCH_H

#include "wt_seam.h"
#include "wt_weave.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_SD_R float
#define WT_SD_N(n) n##_f32
#include "wt_torch_decl.inc"
#undef WT_SD_R
#undef WT_SD_N
#define WT_SD_R double
#define WT_SD_N(n) n##_f64
#include "wt_torch_decl.inc"
#undef WT_SD_R
#undef WT_SD_N

#ifdef __cplusplus
}
#endif
#endif
