/*
 * wt_dyn_closed.h — closed-form (Lagrange) dynamics of the paper's small
 * robots, with the torch and payload included: the 2R planar arm (Fig. 5,
 * `rr_planar`), the RTT column robot (Fig. 1, `rtt`) and the PP gantry
 * (Fig. 7, `pp_gantry`). Derivations: docs/dynamics.md §2 (the printed a_ij
 * of §4.3 are garbled; these are derived, not copied).
 *
 * Each function takes the robot itself, checks that its structure is the one
 * the closed form assumes (joint types and the DH constants named below), and
 * returns M (n×n row-major), c = C(q, q̇)q̇ and G with the same conventions and
 * flags as wt_dyn.h (WT_DYN_EE: torch + payload on the flange; WT_DYN_ROTOR:
 * gear²·J_rotor). They are written from the lumped parameters (masses, first
 * and second moments), independently of the RNEA code, and the tests hold them
 * equal to wt_dyn_rnea_f64 to 1e-9. _f32 serves the small robots' controllers
 * on target (a few dozen multiplies, no recursion); _f64 the host references.
 *
 * Structure checked (else WT_E_ARG):
 *   rr  : 2 revolute joints, alpha_1 = alpha_2 = 0 (d_i, theta_i free; the
 *         joint axes are parallel, the arm moves in the x–y plane of frame 0).
 *   rtt : revolute, prismatic, prismatic; a_1 = a_2 = a_3 = 0,
 *         alpha_1 = alpha_3 = 0, theta_2 = theta_3 = 0 (alpha_2 free: nominally
 *         −π/2, kept general so the float value of −π/2 is modelled exactly).
 *   pp  : 2 prismatic joints (any DH constants: no link rotates).
 * Cost: O(1), ≤ 150 multiplies and 2 sin/cos pairs (rr, rtt), ≤ 30 (pp).
 * Errors: WT_E_ARG (NULL, wrong structure, invalid robot), WT_E_NONFINITE.
 * qd may be NULL (q̇ = 0); M, c, g may each be NULL (not computed).
 */
#ifndef WT_DYN_CLOSED_H
#define WT_DYN_CLOSED_H

#include "wt_dyn.h"

#ifdef __cplusplus
extern "C" {
#endif

wt_status wt_dyn_closed_rr_f32(const wt_robot *r, unsigned flags, const float q[2], const float qd[2],
                               float M[4], float c[2], float g[2]);
wt_status wt_dyn_closed_rr_f64(const wt_robot *r, unsigned flags, const double q[2],
                               const double qd[2], double M[4], double c[2], double g[2]);

wt_status wt_dyn_closed_rtt_f32(const wt_robot *r, unsigned flags, const float q[3],
                                const float qd[3], float M[9], float c[3], float g[3]);
wt_status wt_dyn_closed_rtt_f64(const wt_robot *r, unsigned flags, const double q[3],
                                const double qd[3], double M[9], double c[3], double g[3]);

wt_status wt_dyn_closed_pp_f32(const wt_robot *r, unsigned flags, const float q[2], const float qd[2],
                               float M[4], float c[2], float g[2]);
wt_status wt_dyn_closed_pp_f64(const wt_robot *r, unsigned flags, const double q[2],
                               const double qd[2], double M[4], double c[2], double g[2]);

#ifdef __cplusplus
}
#endif
#endif
