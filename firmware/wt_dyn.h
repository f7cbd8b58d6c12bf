/*
 * wt_dyn.h — rigid-body dynamics of a wt_robot chain: recursive Newton–Euler
 * (RNEA) inverse dynamics, the mass matrix, the Coriolis/centrifugal vector,
 * gravity, and the TCP's velocity-product acceleration J̇q̇.
 *
 *     τ = M(q) q̈ + c(q, q̇) + G(q),      c(q, q̇) = C(q, q̇) q̇
 *
 * Derivation and conventions: docs/dynamics.md. _f32 is the firmware path;
 * _f64 is the same template (wt_dyn_impl.inc) in double, for host references
 * (simulator validation, Orocos KDL comparisons, the plant in the tests).
 *
 * Physical conventions (shared with the simulator):
 *  - Link i's mass, COM and inertia (about its COM) are in DH frame i, the
 *    frame after joint i's transform (wt_robot.h, docs/robot-file.md).
 *  - The torch and the payload are rigid bodies fixed to frame n (the
 *    flange), COM and inertia in the flange frame (not the TCP frame). With
 *    WT_DYN_EE they are merged into link n (parallel-axis theorem) when the
 *    model is built; without it they are left out ("model_ee_mass off").
 *  - Rotor: each motor reflects gear²·J_rotor onto its own joint only,
 *    τ_i += gear²·J_rotor·q̈_i (no gyroscopic coupling). Flag WT_DYN_ROTOR.
 *    It is part of M.
 *  - Friction is NOT part of M, c, G: the voltage law compensates it
 *    (wt_drive.h); the simulator applies it at the joint.
 *  - Gravity is the robot's gravity_m_s2, in world; the model stores it in
 *    DH frame 0 (through `base`).
 *  - τ_i is N·m for a revolute joint, N for a prismatic one.
 *
 * Use
 *     wt_dyn_model_f32 m;                       // once, from the robot
 *     wt_dyn_model_init_f32(&m, robot, WT_DYN_TRUE);
 *     wt_dyn_ws_f32 ws;                         // per control step:
 *     wt_dyn_prepare_f32(&m, q, qd, &ws);       //   everything that depends on (q, q̇)
 *     wt_dyn_tcp_f32(&m, &ws, T, J, jdqd);      //   TCP pose, 6×n Jacobian, J̇q̇
 *     wt_dyn_inverse_f32(&m, &ws, qdd, WT_DYN_VELOCITY | WT_DYN_GRAVITY, tau);
 * The last line is the whole of computed torque, M q̈ + c + G, in ONE pass:
 * the control step never forms M. The convenience functions below
 * (wt_dyn_rnea, wt_dyn_mass, …) run prepare on a stack workspace.
 *
 * Storage: every object is caller-provided; nothing is static, nothing is
 * allocated. sizeof(wt_dyn_model_f32) = 504 B, sizeof(wt_dyn_ws_f32) = 820 B
 * (f64: 1000 B, 1640 B); the convenience functions put one ws on the stack
 * (≈ 0.85 KiB frame on the M4F, -fstack-usage).
 *
 * Cost in float multiplies (adds are ~80 % of that), n ≤ 6, measured by
 * tests/unit/test_dyn_count.cpp, which instantiates this template with a
 * counting scalar and fails if the numbers grow past what is written here:
 *   wt_dyn_model_init   O(n), ≈ 40 n and one sin/cos pair per joint (not per step)
 *   wt_dyn_prepare      O(n), ≤ 24 + 100 n (measured 100 n) and one sin/cos pair per revolute joint
 *   wt_dyn_inverse      O(n), ≤ 80 n (measured 70 n)
 *   wt_dyn_tcp          O(n), ≤ 90 + 6 n
 *   wt_dyn_mass         O(n²): the composite-rigid-body algorithm, ≈ 25 % of n RNEA passes
 * Errors: WT_E_ARG (NULL, n out of range, a robot that fails
 * wt_robot_validate), WT_E_NONFINITE (q, q̇ or q̈ contains NaN/Inf). On error
 * the outputs are not written.
 */
#ifndef WT_DYN_H
#define WT_DYN_H

#include <stdint.h>
#include "wt_kin.h"
#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Model flags (wt_dyn_model_init). */
#define WT_DYN_EE 1u      /* torch + payload rigidly on the flange */
#define WT_DYN_ROTOR 2u   /* reflected rotor inertia gear²·J_rotor */
#define WT_DYN_TRUE (WT_DYN_EE | WT_DYN_ROTOR) /* the physical robot */

/* Terms selected in wt_dyn_inverse (the q̈ term is there when qdd != NULL). */
#define WT_DYN_VELOCITY 1u /* c(q, q̇): Coriolis and centrifugal */
#define WT_DYN_GRAVITY 2u  /* G(q) */

/* The model and the workspace, for one scalar type. Fields are read-only for
 * callers: fill them with wt_dyn_model_init / wt_dyn_prepare. Per link i
 * (0-based; DH frame i+1 in the 1-based text of docs/dynamics.md):
 *   kin                 the chain's constants (wt_kin.h: DH, cos/sin of α,
 *                       base, tool), built once
 *   m, h, Io            mass, first moment m·c (frame i), inertia about the
 *                       frame origin (Ixx Iyy Izz Ixy Ixz Iyz, tensor elements)
 *   Jr                  gear²·J_rotor (0 without WT_DYN_ROTOR)
 * Workspace, per link: cos/sin θ, p* (origin i-1 → origin i in frame i), ω,
 * the velocity-product parts of α (= ω̇) and of the origin's acceleration, the
 * velocity-only force terms F = ω×(ω×h), N = ω×(Io ω) (the inverse pass adds
 * the acceleration terms once, with the total α and a), and the world frames
 * Rw/ow of frames 0..n. */
#define WT_DYN_DECLARE_TYPES(real, sfx)                                                           \
    typedef struct {                                                                              \
        uint8_t n;                                                                                \
        unsigned flags;                                                                           \
        wt_kin_model##sfx kin;      /* the chain's constants (DH, twists, base, tool) */          \
        real m[WT_MAX_JOINTS], h[WT_MAX_JOINTS][3], Io[WT_MAX_JOINTS][6];                         \
        real Jr[WT_MAX_JOINTS];                                                                   \
        real g0[3];                 /* gravity in DH frame 0, m/s² */                             \
    } wt_dyn_model##sfx;                                                                          \
    typedef struct {                                                                              \
        uint8_t n;                                                                                \
        uint8_t moving;             /* q̇ given (else ω and the velocity terms are 0) */           \
        uint8_t frames_ok;          /* the world frames were computed (wt_dyn_prepare) */         \
        real ct[WT_MAX_JOINTS], st[WT_MAX_JOINTS];                                                \
        real ps[WT_MAX_JOINTS][3];                                                                \
        real w[WT_MAX_JOINTS][3], wd[WT_MAX_JOINTS][3], acc[WT_MAX_JOINTS][3];                    \
        real F[WT_MAX_JOINTS][3], N[WT_MAX_JOINTS][3];                                            \
        real Rw[WT_MAX_JOINTS + 1][9], ow[WT_MAX_JOINTS + 1][3];                                  \
    } wt_dyn_ws##sfx;

WT_DYN_DECLARE_TYPES(float, _f32)
WT_DYN_DECLARE_TYPES(double, _f64)

/* Build the model of robot r (which must pass wt_robot_validate) with the
 * flags above. The robot's float parameters are widened exactly for _f64. */
wt_status wt_dyn_model_init_f32(wt_dyn_model_f32 *m, const wt_robot *r, unsigned flags);
wt_status wt_dyn_model_init_f64(wt_dyn_model_f64 *m, const wt_robot *r, unsigned flags);

/* Everything that depends on (q, q̇): link rotations, angular velocities,
 * velocity-product accelerations and forces, world frames. qd may be NULL
 * (q̇ = 0). */
wt_status wt_dyn_prepare_f32(const wt_dyn_model_f32 *m, const float q[], const float qd[],
                             wt_dyn_ws_f32 *ws);
wt_status wt_dyn_prepare_f64(const wt_dyn_model_f64 *m, const double q[], const double qd[],
                             wt_dyn_ws_f64 *ws);

/* τ = M q̈ [+ c if terms & WT_DYN_VELOCITY] [+ G if terms & WT_DYN_GRAVITY]
 * at the (q, q̇) of ws. qdd may be NULL (q̈ = 0). */
wt_status wt_dyn_inverse_f32(const wt_dyn_model_f32 *m, const wt_dyn_ws_f32 *ws, const float qdd[],
                             unsigned terms, float tau[]);
wt_status wt_dyn_inverse_f64(const wt_dyn_model_f64 *m, const wt_dyn_ws_f64 *ws, const double qdd[],
                             unsigned terms, double tau[]);

/* At the (q, q̇) of ws: T = world <- TCP (row-major 4×4), J = the 6×n
 * geometric Jacobian (same layout as wt_jacobian: rows vx vy vz wx wy wz,
 * world axes, J[row*n + col]) and jdqd = J̇q̇, the TCP's linear and the tool's
 * angular acceleration when q̈ = 0 (world axes, m/s² and rad/s²). Any of the
 * three outputs may be NULL. */
wt_status wt_dyn_tcp_f32(const wt_dyn_model_f32 *m, const wt_dyn_ws_f32 *ws, float T[16], float J[],
                         float jdqd[6]);
wt_status wt_dyn_tcp_f64(const wt_dyn_model_f64 *m, const wt_dyn_ws_f64 *ws, double T[16],
                         double J[], double jdqd[6]);

/* Convenience: each runs wt_dyn_prepare on a stack workspace. */
/* Full inverse dynamics τ = M q̈ + c + G (qd, qdd may be NULL). */
wt_status wt_dyn_rnea_f32(const wt_dyn_model_f32 *m, const float q[], const float qd[],
                          const float qdd[], float tau[]);
wt_status wt_dyn_rnea_f64(const wt_dyn_model_f64 *m, const double q[], const double qd[],
                          const double qdd[], double tau[]);
/* M(q), n×n row-major, symmetric (by n RNEA passes with q̇ = 0, g = 0). */
wt_status wt_dyn_mass_f32(const wt_dyn_model_f32 *m, const float q[], float M[]);
wt_status wt_dyn_mass_f64(const wt_dyn_model_f64 *m, const double q[], double M[]);
/* c(q, q̇) = C(q, q̇) q̇. */
wt_status wt_dyn_coriolis_f32(const wt_dyn_model_f32 *m, const float q[], const float qd[], float c[]);
wt_status wt_dyn_coriolis_f64(const wt_dyn_model_f64 *m, const double q[], const double qd[],
                              double c[]);
/* G(q). */
wt_status wt_dyn_gravity_f32(const wt_dyn_model_f32 *m, const float q[], float g[]);
wt_status wt_dyn_gravity_f64(const wt_dyn_model_f64 *m, const double q[], double g[]);
/* J̇q̇ (see wt_dyn_tcp). */
wt_status wt_dyn_jdot_qdot_f32(const wt_dyn_model_f32 *m, const float q[], const float qd[],
                               float jdqd[6]);
wt_status wt_dyn_jdot_qdot_f64(const wt_dyn_model_f64 *m, const double q[], const double qd[],
                               double jdqd[6]);

#ifdef __cplusplus
}
#endif
#endif
