/*
 * wt_ikx.h — closed-form-Jacobian Newton IK for three kinematic classes, in
 * float (_f32) and in fixed point (_q31) with identical argument lists: the
 * integer path for a drive controller without FPU (Cortex-M3).
 *
 * This is the paper's successive-approximation step (ERRATA §3: Newton–Raphson
 * on the tracked position rows), specialised so each iteration is a few
 * multiplies and at most two divisions. The general-purpose solver for any
 * chain is wt_ik.h (wt_ik_*); these are wt_ikx_* ("IK, explicit").
 *
 * The classes, recognised from the wt_robot by their kinematic STRUCTURE (the
 * cfg builders fit the canonical model below to wt_fk_f32 and verify it at
 * sample configurations; names are not looked at):
 *
 *   rtt  3 joints R,P,P, task x y z. In a local frame (world = o + R·local,
 *        R orthogonal, fitted):  p = (−ρ sin q1, ρ cos q1, q2), ρ = q3 + ρ0.
 *        J = [−ρ c1, 0, −s1; −ρ s1, 0, c1; 0, 1, 0], det J = −ρ, so
 *        Δq3 = −s1·ex + c1·ey (radial), Δq1 = −(c1·ex + s1·ey)/ρ, Δq2 = ez.
 *        Singular when |ρ| < sing_m (q3 = −ρ0: the paper's q3 = 0).
 *   rr   2 joints R,R, task = 2 position rows. In the task plane
 *        (task = o + M·local, M 2×2 orthogonal): p = l1·e(q1) + l2·e(q1+q2+a2),
 *        e(θ) = (cos θ, sin θ). det J = l1·l2·sin(q2+a2), so with
 *        u1 = e(q1)·e, u12 = e(q1+q2+a2)·e:
 *        Δq1 = u12/(l1·sn), Δq2 = −u1/(l2·sn) − Δq1, sn = sin(q2 + a2).
 *        Singular when |sn| < sing (q2 + a2 = 0 or π: arm stretched/folded).
 *   pp   2 joints P,P, task = 2 position rows: task = o + A·q (A constant,
 *        columns = the joint axes in the task plane), Δq = A⁻¹·e. Never
 *        singular at run time (a singular A is rejected by the cfg builder);
 *        converges in one step (two in fixed point when rounding leaves a
 *        residual above tol).
 *
 * Iteration (all kernels): r = target − p(q); if |r| <= tol: done (WT_OK, or
 * WT_E_LIMIT if the converged q violates a joint limit); else if max_iter
 * updates were made: WT_E_MAXITER; else if singular: WT_E_SINGULAR; else
 * q += Δq, damped far from the solution: rtt clamps Δq1 to ±max_step_rad
 * and keeps the sign of ρ (a step that would take ρ through the axis halves
 * ρ instead, so a target behind the arm is reached by turning, not by
 * landing on the negative-radius branch); rr shortens (Δq1, Δq2) to
 * max_step_rad keeping its direction. Near the solution these never act and
 * the step is plain Newton (the paper's iterates are reproduced exactly).
 * At most max_iter+1 residual evaluations. *iters (may be NULL) gets the
 * number of updates made.
 *
 * Reachability, checked before iterating (WT_E_UNREACHABLE, q untouched):
 * rtt: z outside [q2_min, q2_max], or the distance from the axis outside the
 * range of |q3 + ρ0| over [q3_min, q3_max]; rr: distance from joint 1 outside
 * [|l1 − l2|, l1 + l2]; pp: the unique solution is outside the limits
 * (then q holds it). In fixed point also: the target does not fit the
 * local frame (T − o or its rotation saturates).
 *
 * Outputs: on WT_OK q is the solution. On WT_E_LIMIT, WT_E_MAXITER,
 * WT_E_SINGULAR it is the last iterate (bounded: never NaN, never wrapped) —
 * do not command it. On WT_E_ARG, WT_E_NONFINITE, WT_E_UNREACHABLE (rtt, rr)
 * it is unchanged.
 *
 * Errors: WT_E_ARG for NULL, an invalid cfg (max_iter outside
 * 1..WT_IKX_MAX_ITER, non-positive tolerances), and in the f32 kernels a
 * target or prismatic seed beyond 1e6 m (keeps every square finite);
 * WT_E_NONFINITE for NaN/Inf inputs (f32; Q31 has none).
 *
 * Angles are wrapped to [−π, π) (float) / Q31 of π (fixed); revolute limits
 * must lie in [−π, π] (a joint whose range is >= 2π is not limit-checked).
 *
 * ---------------------------------------------------------------- fixed point
 * Formats (wt_q.h): positions, prismatic joints and link lengths are Q31 with
 * exponent cfg->pos_exp, i.e. x·2^(pos_exp−31) m, full scale 2^pos_exp m; the
 * builder picks the smallest pos_exp whose full scale is at least twice the
 * workspace extent (|o| + reach, and every prismatic limit), so LSB =
 * 0.93 nm for a 2 m full scale, 1.9 nm for 4 m. Revolute joints are Q31 of π.
 * Constant matrices (R, M, A, A⁻¹) are Q29 (±1 exact, |entry| < 4).
 *
 * Overflow: every sum, difference and product saturates (wt_q.h); FK
 * products of a length with sin/cos cannot exceed the length; residual norms
 * are uint64 sums of squares (no overflow for any input); a quotient that
 * saturates (|Δ| >= 2 rad) is beyond max_step (<= 1.5 rad) anyway. So a
 * target at INT32_MIN/INT32_MAX, or a seed anywhere in the full scale,
 * gives a bounded iterate and a status, never a wrapped value. Angles are
 * modular by design (the circle).
 *
 * Cost per Newton iteration (residual + step), measured in instructions on
 * the Cortex-M3 image (make bench): rtt 512, rr 767 (one/two sincos, one/two
 * divisions); pp 329 per converged call. The f32 twins on the M3 (soft
 * float): 2790 and 5664; on the M4F (FPU): 213 and 512. A tracking call
 * (2 updates) is ~1600 (rtt) / ~2000 (rr) instructions. Time per call is
 * bounded by max_iter+1 iterations. No 64-bit division, no float, no tables.
 *
 * Accuracy: the fixed-point FK residual is within a few LSB of the exact
 * one, so a converged answer is within tol + ~10 nm of the target (measured
 * against double FK of the wt_robot in tests/unit/test_fixed_ik.c); the cfg
 * fit, done in float, adds < 0.5 µm.
 */
#ifndef WT_IKX_H
#define WT_IKX_H

#include <stdint.h>
#include "wt_q.h"
#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_IKX_MAX_ITER 64

/* Defaults set by the cfg builders (change the fields afterwards if needed). */
#define WT_IKX_DEFAULT_TOL_M 1e-6f        /* convergence: |residual| <= 1 µm */
#define WT_IKX_DEFAULT_MAX_ITER 16
#define WT_IKX_DEFAULT_MAX_STEP_RAD 0.785398f /* π/4 per iteration */
#define WT_IKX_DEFAULT_SING_M 1e-6f       /* rtt: |ρ| below 1 µm is singular */
#define WT_IKX_DEFAULT_SING 1e-6f         /* rr: |sin(q2 + a2)| below this */

/* ---------------------------------------------------------------- float cfgs */

typedef struct {
    float o_m[3];          /* world position of the local origin (on the q1 axis, at q2 = 0) */
    float R[9];            /* world <- local, orthogonal (det ±1), row-major */
    float rho0_m;          /* ρ = q3 + rho0_m */
    float q_min[3], q_max[3]; /* rad, m, m */
    float tol_m;           /* > 0 */
    float max_step_rad;    /* (0, 1.5] */
    float sing_m;          /* > 0 */
    int max_iter;          /* 1..WT_IKX_MAX_ITER */
} wt_ikx_rtt_cfg;

typedef struct {
    uint8_t rows[2];       /* the task rows (0 x, 1 y, 2 z) the target gives */
    float o_m[2];          /* joint 1's axis in the task plane */
    float M[4];            /* task <- local, 2×2 orthogonal, row-major */
    float l1_m, l2_m;      /* > 0 */
    float a2_rad;          /* link 2 points along q1 + q2 + a2 */
    float q_min[2], q_max[2]; /* rad */
    float tol_m, max_step_rad, sing;
    int max_iter;
} wt_ikx_rr_cfg;

typedef struct {
    uint8_t rows[2];
    float o_m[2];          /* task position at q = 0 */
    float A[4];            /* task = o + A·q, row-major */
    float Ainv[4];
    float q_min[2], q_max[2]; /* m */
    float tol_m;
    int max_iter;
} wt_ikx_pp_cfg;

/* Build from a robot (init time, float; O(1) FK evaluations). WT_E_ARG if
 * the robot is not of the class (joint count/types, task rows, or the fitted
 * model disagrees with the chain's FK by more than 1e-5 m + 1e-6·extent at the
 * sample configurations), or from wt_robot_validate. pp: WT_E_SINGULAR if
 * the two axes are parallel in the task plane. */
wt_status wt_ikx_rtt_cfg_init(const wt_robot *r, wt_ikx_rtt_cfg *cfg);
wt_status wt_ikx_rr_cfg_init(const wt_robot *r, wt_ikx_rr_cfg *cfg);
wt_status wt_ikx_pp_cfg_init(const wt_robot *r, wt_ikx_pp_cfg *cfg);

/* The fitted models themselves (float): the TCP position (rtt, world) or
 * the two task rows (rr, pp) at q. O(1): one or two sin/cos pairs
 * (wt_sincos_f32), a few multiplies. */
void wt_ikx_rtt_fk_f32(const wt_ikx_rtt_cfg *cfg, const float q[3], float p[3]);
void wt_ikx_rr_fk_f32(const wt_ikx_rr_cfg *cfg, const float q[2], float f[2]);
void wt_ikx_pp_fk_f32(const wt_ikx_pp_cfg *cfg, const float q[2], float f[2]);

/* ---------------------------------------------------------------- q31 cfgs */

typedef struct {
    int pos_exp;           /* positions: x·2^(pos_exp−31) m */
    q31_t o[3];            /* pos */
    q31_t R[9];            /* Q29 */
    q31_t rho0;            /* pos */
    q31_t q_min[3], q_max[3]; /* Q31 of π, pos, pos */
    uint8_t q1_full_turn;  /* 1: q1 range >= 2π, not checked */
    uint64_t tol2;         /* tol² in pos LSB² */
    uint64_t r2_lo, r2_hi; /* reachable distance from the axis, squared (pos LSB²) */
    q31_t max_step;        /* Q31 of π */
    q31_t sing;            /* pos */
    int max_iter;
} wt_ikx_rtt_cfg_q31;

typedef struct {
    int pos_exp;
    uint8_t rows[2];       /* the task rows, as in the float cfg */
    q31_t o[2];            /* pos */
    q31_t M[4];            /* Q29 */
    q31_t l1, l2;          /* pos */
    q31_t a2;              /* Q31 of π */
    q31_t q_min[2], q_max[2]; /* Q31 of π */
    uint8_t full_turn[2];
    uint64_t tol2;
    uint64_t r2_lo, r2_hi; /* (l1 − l2)², (l1 + l2)² */
    q31_t max_step;        /* Q31 of π */
    q31_t sing;            /* Q31 */
    int max_iter;
} wt_ikx_rr_cfg_q31;

typedef struct {
    int pos_exp;
    uint8_t rows[2];
    q31_t o[2];            /* pos */
    q31_t A[4], Ainv[4];   /* Q29 */
    q31_t q_min[2], q_max[2]; /* pos */
    uint64_t tol2;
    int max_iter;
} wt_ikx_pp_cfg_q31;

/* Convert a float cfg (init time). WT_E_RANGE if something does not fit:
 * an extent beyond 2^30 m, a tolerance below one LSB, |A⁻¹| >= 4, revolute
 * limits outside [−π, π]; WT_E_ARG for an invalid float cfg. */
wt_status wt_ikx_rtt_cfg_q31_init(const wt_ikx_rtt_cfg *f, wt_ikx_rtt_cfg_q31 *q);
wt_status wt_ikx_rr_cfg_q31_init(const wt_ikx_rr_cfg *f, wt_ikx_rr_cfg_q31 *q);
wt_status wt_ikx_pp_cfg_q31_init(const wt_ikx_pp_cfg *f, wt_ikx_pp_cfg_q31 *q);

/* ---------------------------------------------------------------- kernels */

/* target: world (x, y, z) m | pos. q: in = seed, out = see above. */
wt_status wt_ikx_rtt_f32(const wt_ikx_rtt_cfg *cfg, const float target[3], float q[3], int *iters);
wt_status wt_ikx_rtt_q31(const wt_ikx_rtt_cfg_q31 *cfg, const q31_t target[3], q31_t q[3], int *iters);

/* target: the two task rows cfg->rows (f32) / the same rows in pos (q31). */
wt_status wt_ikx_rr_f32(const wt_ikx_rr_cfg *cfg, const float target[2], float q[2], int *iters);
wt_status wt_ikx_rr_q31(const wt_ikx_rr_cfg_q31 *cfg, const q31_t target[2], q31_t q[2], int *iters);

wt_status wt_ikx_pp_f32(const wt_ikx_pp_cfg *cfg, const float target[2], float q[2], int *iters);

wt_status wt_ikx_pp_q31(const wt_ikx_pp_cfg_q31 *cfg, const q31_t target[2], q31_t q[2], int *iters);

/* The same kernels with the residual target − p(q) at the returned q (the
 * last evaluation: valid on WT_OK, WT_E_LIMIT, WT_E_MAXITER; rtt: world x y
 * z, rr/pp: the two task rows), so a caller needs no FK of its own
 * afterwards. err may be NULL (then these are the functions above). */
wt_status wt_ikx_rtt_solve_f32(const wt_ikx_rtt_cfg *cfg, const float target[3], float q[3], int *iters, float err[3]);
wt_status wt_ikx_rr_solve_f32(const wt_ikx_rr_cfg *cfg, const float target[2], float q[2], int *iters, float err[2]);
wt_status wt_ikx_pp_solve_f32(const wt_ikx_pp_cfg *cfg, const float target[2], float q[2], int *iters, float err[2]);

#ifdef __cplusplus
}
#endif
#endif
