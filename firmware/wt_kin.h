/*
 * wt_kin.h — forward kinematics, the geometric Jacobian and dT/dq of a
 * wt_robot chain (standard DH, see wt_robot.h).
 *
 * _f32 is the firmware path; _f64 is the same template in double for host
 * references (the robot's float parameters are widened exactly).
 *
 * Conventions
 *  - q[] has r->n entries, rad | m.
 *  - T is world <- TCP (base · A_1 … A_n · tool), row-major 4×4.
 *  - J is 6×n row-major, J[row*n + col]; rows (vx vy vz wx wy wz): the TCP's
 *    linear velocity and the tool's angular velocity in world axes, so
 *    [v; ω] = J(q) q̇. Column j: revolute  (z_{j-1} × (p − o_{j-1}); z_{j-1}),
 *    prismatic (z_{j-1}; 0), with z, o the axis and origin of DH frame j-1 in world.
 *  - dT/dq_j (the paper's method linearises T_n with it, eq. 10–11):
 *    dT/dq_j = P_{j-1} · Q_j · P_{j-1}⁻¹ · T, with P_{j-1} world <- frame j-1
 *    and Q_j the generator of the joint (revolute: d/dθ of Rot_z; prismatic:
 *    d/dd of Trans_z). Equivalently [ [ω_j]× R , v_j ; 0 0 0 0 ] with
 *    (v_j, ω_j) column j of J (tested both ways).
 *
 * Cost: O(n) 4×4 products for each call (n <= 6): FK ≈ 64·(n+2) multiply-adds.
 * Errors: WT_E_ARG (NULL, n out of range, j out of range), WT_E_NONFINITE
 * (q contains NaN/Inf). Outputs are not written on error.
 */
#ifndef WT_KIN_H
#define WT_KIN_H

#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One DH link transform A_i(q_i) (frame i-1 <- frame i). i is 0-based. */
wt_status wt_dh_link_f32(const wt_robot *r, int i, float qi, float A[16]);
wt_status wt_dh_link_f64(const wt_robot *r, int i, double qi, double A[16]);

/* World poses of every frame: F[k] = world <- DH frame k for k = 0..n
 * (F[0] = base), and F[n+1] = world <- TCP. F needs n+2 slots. */
wt_status wt_fk_frames_f32(const wt_robot *r, const float q[], float F[][16]);
wt_status wt_fk_frames_f64(const wt_robot *r, const double q[], double F[][16]);

/* world <- TCP. */
wt_status wt_fk_f32(const wt_robot *r, const float q[], float T[16]);
wt_status wt_fk_f64(const wt_robot *r, const double q[], double T[16]);

/* Geometric Jacobian at the TCP (6×n) and, if T != NULL, the TCP pose. */
wt_status wt_jacobian_f32(const wt_robot *r, const float q[], float J[], float T[16]);
wt_status wt_jacobian_f64(const wt_robot *r, const double q[], double J[], double T[16]);

/* dT/dq_j for every j at once: dT[j] (n entries), and T if non-NULL. */
wt_status wt_fk_dq_f32(const wt_robot *r, const float q[], float dT[][16], float T[16]);
wt_status wt_fk_dq_f64(const wt_robot *r, const double q[], double dT[][16], double T[16]);

#ifdef __cplusplus
}
#endif
#endif
