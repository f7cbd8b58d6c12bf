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
 * The model. wt_kin_model_init builds the per-robot constants once — each
 * DH twist's cos/sin (none for α = 0), the base and tool as rotation +
 * translation (skipped when identity) — and the wt_kin_* functions take it;
 * the wt_fk/wt_jacobian/… functions that take the robot build it on the
 * stack per call (n sin/cos pairs more) and are otherwise the same code.
 * The frame recursion works on rotation + origin, not 4×4 products:
 *     R_i = R_{i-1}·Rot_z(θ_i)·Rot_x(α_i),  o_i = o_{i-1} + a_i·c0 + d_i·z,
 * c0 = R_{i-1}·(cos θ_i, sin θ_i, 0), z = R_{i-1}'s third column: 12
 * multiplies per joint (+12 when α_i ≠ 0) and one sin/cos pair
 * (wt_sincos_f32, no libm in the f32 path).
 *
 * Cost (Cortex-M4F, make bench): FK from the model ≈ 80 + 75·n instructions
 * (ur5 ≈ 500), the Jacobian ≈ 60·n more. Errors: WT_E_ARG (NULL, n out of
 * range, j out of range, a model not built by init), WT_E_NONFINITE (q
 * contains NaN/Inf). Outputs are not written on error.
 */
#ifndef WT_KIN_H
#define WT_KIN_H

#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The per-robot constants (see the top). Fields are read-only for callers. */
#define WT_KIN_DECLARE_TYPES(real, sfx)                                                          \
    typedef struct {                                                                             \
        uint8_t n;                                                                               \
        uint8_t prismatic[WT_MAX_JOINTS];                                                        \
        uint8_t twist[WT_MAX_JOINTS];     /* 1: α ≠ 0 */                                         \
        uint8_t base_id, tool_id;         /* 1: the base / tool is the identity */               \
        real a[WT_MAX_JOINTS], d0[WT_MAX_JOINTS], th0[WT_MAX_JOINTS];                            \
        real ca[WT_MAX_JOINTS], sa[WT_MAX_JOINTS]; /* cos α, sin α */                            \
        real Rb[9], pb[3];                /* world <- frame 0 */                                 \
        real Rt[9], pt[3];                /* flange <- TCP */                                    \
        uint32_t magic;                                                                          \
    } wt_kin_model##sfx;
WT_KIN_DECLARE_TYPES(float, _f32)
WT_KIN_DECLARE_TYPES(double, _f64)

/* Build the model of r (n in 1..WT_MAX_JOINTS; the robot is not otherwise
 * validated here). O(n), n sin/cos pairs. WT_E_ARG for NULL or a bad n. */
wt_status wt_kin_model_init_f32(wt_kin_model_f32 *m, const wt_robot *r);
wt_status wt_kin_model_init_f64(wt_kin_model_f64 *m, const wt_robot *r);

/* From the model: T = world <- TCP; J as wt_jacobian (6×n) and T if non-NULL;
 * the world frames of DH frames 0..n as rotation R[k] (row-major 3×3) and
 * origin o[k], k = 0..n (n+1 slots each), and the TCP pose T if non-NULL. */
wt_status wt_kin_fk_f32(const wt_kin_model_f32 *m, const float q[], float T[16]);
wt_status wt_kin_fk_f64(const wt_kin_model_f64 *m, const double q[], double T[16]);
wt_status wt_kin_jacobian_f32(const wt_kin_model_f32 *m, const float q[], float J[], float T[16]);
wt_status wt_kin_jacobian_f64(const wt_kin_model_f64 *m, const double q[], double J[], double T[16]);
wt_status wt_kin_frames_f32(const wt_kin_model_f32 *m, const float q[], float R[][9], float o[][3], float T[16]);
wt_status wt_kin_frames_f64(const wt_kin_model_f64 *m, const double q[], double R[][9], double o[][3],
                            double T[16]);
/* J (6×n) from frames of wt_kin_frames (R, o of frames 0..n-1) and the TCP
 * position p: O(n), no trigonometry. Cannot fail for a valid model. */
void wt_kin_jacobian_from_frames_f32(const wt_kin_model_f32 *m, const float R[][9], const float o[][3],
                                     const float p[3], float J[]);
void wt_kin_jacobian_from_frames_f64(const wt_kin_model_f64 *m, const double R[][9], const double o[][3],
                                     const double p[3], double J[]);

/* J̇q̇ (6 rows, as wt_dyn_tcp's: the TCP's linear and the tool's angular
 * acceleration at q̈ = 0, world axes) from the frames of wt_kin_frames, the
 * TCP position p and the joint rates qd: the time derivative of each column
 * of J from the frames' angular velocities and the origins' velocities,
 * O(n), ≈ 35 multiplies per joint, no trigonometry. */
void wt_kin_jdot_qdot_from_frames_f32(const wt_kin_model_f32 *m, const float R[][9], const float o[][3],
                                      const float p[3], const float qd[], float jdqd[6]);
void wt_kin_jdot_qdot_from_frames_f64(const wt_kin_model_f64 *m, const double R[][9], const double o[][3],
                                      const double p[3], const double qd[], double jdqd[6]);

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
