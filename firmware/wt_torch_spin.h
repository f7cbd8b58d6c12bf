/*
 * wt_torch_spin.h — the spin of an axisymmetric torch about its own axis
 * (issue 18). A welding torch looks the same from every side: only the TCP
 * and the torch axis (tool z, wt_torch.h) matter; the rotation ψ about tool
 * z is free. The host's spin planner (host/spinplan.h) chooses ψ along the
 * seam and hands the controller a spin profile s ↦ ψ(s); the torch pose is
 * then
 *     R_tool(s) = R_torch(s)·Rz(ψ(s))      (wt_torch.h's R, turned about its own z)
 * with ψ = 0 today's convention (tool x along the travel direction).
 *
 * The profile: a constant offset spin_rad (`--torch "spin=DEG"`) plus,
 * optionally, a uniform cubic B-spline over arc length with n control points
 * c[0..n-1] at knot spacing ds_m, covering s ∈ [0, (n − 3)·ds_m]:
 *     u = s/ds, k = ⌊u⌋ (0..n−4), t = u − k,
 *     ψ(s) = spin_rad + Σ_{i=0..3} B_i(t)·c[k+i],
 *     B = ((1−t)³, 3t³ − 6t² + 4, −3t³ + 3t² + 3t + 1, t³)/6.
 * ψ, ψ' and ψ'' are continuous everywhere (C²): ω and ω̇ of the torch have
 * no jumps. Outside the covered range ψ is held at its end value (ψ' = ψ'' =
 * 0 there: only a stop past the end could ask). The table is the caller's
 * (const, valid while the job runs; may live in flash).
 *
 * Rates: ψ̇ = ψ'·ṡ, ψ̈ = ψ''·ṡ² + ψ'·s̈; the turned target's angular
 * velocity and acceleration (world):
 *     ω' = ω + ψ̇ z,   ω̇' = ω̇ + ψ̈ z + ψ̇ (ω × z)
 * (z = the torch axis, unchanged by the spin; ż = ω × z).
 *
 * spin_rad = 0 and n = 0 is "no spin" (spin=fixed): wt_torch_spin_apply
 * leaves the target bit for bit as it was.
 *
 * O(1): one segment index, ≈ 40 flops + 1 sin/cos pair. Errors: WT_E_ARG
 * (NULL, n in 1..3 or > WT_SPIN_MAX_CTRL, ds_m <= 0, ctrl NULL with n > 0),
 * WT_E_NONFINITE (NaN/Inf in spin_rad, ds_m, a control point or s). Outputs
 * are written only on WT_OK. Single precision (firmware path).
 */
#ifndef WT_TORCH_SPIN_H
#define WT_TORCH_SPIN_H

#include <stdint.h>

#include "wt_status.h"
#include "wt_torch.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_SPIN_MAX_CTRL 8192 /* control points: 40 m of seam at 5 mm (32 KiB on the wire) */

typedef struct {
    float spin_rad;        /* constant spin ψ0 (rad), |ψ0| <= 4π; added to the B-spline */
    const float *ctrl_rad; /* n control points (rad), the caller's table; NULL when n = 0 */
    uint32_t n;            /* 0 (no profile) or 4..WT_SPIN_MAX_CTRL */
    float ds_m;            /* knot spacing (m), > 0 when n > 0 */
} wt_spin_profile_f32;

/* 1 when the profile turns the torch at all (spin_rad != 0 or n > 0). */
int wt_spin_active_f32(const wt_spin_profile_f32 *sp);

/* Check a profile (every control point finite; the bounds above). O(n). */
wt_status wt_spin_check_f32(const wt_spin_profile_f32 *sp);

/* ψ(s), dψ/ds, d²ψ/ds² (any of the outputs may be NULL). O(1). */
wt_status wt_spin_eval_f32(const wt_spin_profile_f32 *sp, float s_m, float *psi_rad, float *dpsi_rad_m,
                           float *ddpsi_rad_m2);

/* Turn a torch target about its own axis by ψ with rates ψ̇, ψ̈ (rad/s, rad/s²):
 * R ← R·Rz(ψ), ω, ω̇ as above. Position, v, a unchanged. O(1). */
wt_status wt_torch_turn_f32(wt_torch_target_f32 *tg, float psi_rad, float psid_rad_s, float psidd_rad_s2);

/* The profile at s for the travel state (ṡ, s̈) applied to tg (nothing when
 * the profile is inactive); psi_rad (may be NULL) gets ψ(s) (0 inactive). O(1). */
wt_status wt_torch_spin_apply_f32(const wt_spin_profile_f32 *sp, float s_m, float sdot, float sddot,
                                  wt_torch_target_f32 *tg, float *psi_rad);

/* Axis and spin parts of a rotation error: for the desired tool orientation
 * R_des (row-major, world <- tool) and the rotation error vector e (world,
 * rad; either sign convention), the angle between the desired torch axis
 * and the axis turned by e (rad, >= 0: what matters for the weld), and the
 * twist about the desired axis, e·z (rad, signed). Either output may be NULL. */
void wt_torch_axis_spin_err_f32(const float R_des[9], const float e_rad[3], float *axis_rad, float *spin_rad);

#ifdef __cplusplus
}
#endif
#endif
