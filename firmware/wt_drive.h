/*
 * wt_drive.h — the DC-motor voltage law (ERRATA §4.3, eq. 21/27 corrected).
 *
 * For an armature-controlled DC motor behind a gear of ratio k (motor angle =
 * k·q), with armature resistance R_a, torque constant k_M and back-EMF
 * constant k_ω, the steady-state voltage that makes the joint deliver the
 * force τ while moving at q̇ is
 *
 *     u = R_a/(k·k_M) · (τ + τ_f(q̇)) + k·k_ω · q̇
 *
 * where τ_f is the friction the motor must also overcome (compensation):
 *
 *     τ_f(q̇) = k_v·q̇ + τ_c·sat(q̇ / q̇_band)        (sat: clamp to [−1, 1])
 *
 * The Coulomb term is ramped linearly inside |q̇| < q̇_band so the command is
 * continuous through zero speed (no chatter at rest); q̇_band = 0 gives the
 * pure sign. The armature inductance is neglected here (its time constant
 * L/R is ~1 ms, the control period's order; the simulator integrates it).
 *
 * The result is saturated to |u| <= supply_V; the flag says so, per joint, so
 * the caller can stop integrating (anti-windup) and report saturation time.
 *
 * Units: τ in N·m (revolute) or N (prismatic); q̇ in rad/s or m/s; u in V.
 * Cost: O(n), no branches beyond the clamps. Errors: WT_E_ARG (NULL, n out of
 * range, a config with gear = 0 or non-positive R/k_M/supply), WT_E_NONFINITE
 * (τ or q̇ not finite: then every u is set to 0 V and flagged saturated, so
 * a bad input can never command a voltage).
 */
#ifndef WT_DRIVE_H
#define WT_DRIVE_H

#include <stdint.h>
#include "wt_q.h"
#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float R_ohm;          /* armature resistance, > 0 */
    float kM_Nm_per_A;    /* torque constant, > 0 */
    float kw_V_s_per_rad; /* back-EMF constant, > 0 */
    float gear;           /* k, != 0 */
    float kv;             /* viscous friction compensated, >= 0 */
    float coulomb;        /* Coulomb friction compensated, >= 0 */
    float qd_band;        /* Coulomb ramp half-width, rad/s | m/s, >= 0 */
    float supply_V;       /* saturation, > 0 */
} wt_drive_cfg;

/* Fill one joint's config from the robot model (friction compensation on,
 * qd_band given). WT_E_ARG if the joint has no motor. */
wt_status wt_drive_cfg_from_motor(const wt_motor *m, float qd_band, wt_drive_cfg *c);

/* u[i] for joints 0..n-1 (n <= WT_MAX_JOINTS). saturated may be NULL. */
wt_status wt_drive_voltage_f32(const wt_drive_cfg cfg[], int n, const float tau[], const float qd[],
                               float u_V[], uint8_t saturated[]);

/* The same law with each joint's constants folded once, for a control cycle:
 *     u = A·(τ + k_v·q̇ + τ_c·s) + B·q̇,   A = R_a/(k·k_M), B = k·k_ω,
 *     s = clamp(q̇·inv_band, −1, 1)  (q̇_band = 0: the sign),
 * the same arithmetic as wt_drive_voltage_f32 (which folds per call), with
 * the configuration checked once by wt_drive_prep_init (WT_E_ARG as above).
 * wt_drive_voltage_prep_f32: errors WT_E_ARG (NULL, n out of range),
 * WT_E_NONFINITE (as above). About 25 instructions per joint on the
 * Cortex-M4F (the per-call form ≈ 120: checks and two divisions). */
typedef struct {
    float A, B, kv, coulomb, inv_band, supply_V;
    uint8_t pure_sign;    /* q̇_band = 0 */
} wt_drive_prep;
wt_status wt_drive_prep_init(const wt_drive_cfg *c, wt_drive_prep *p);
wt_status wt_drive_voltage_prep_f32(const wt_drive_prep p[], int n, const float tau[], const float qd[],
                                    float u_V[], uint8_t saturated[]);

/* ---------------------------------------------------------------- fixed point
 * wt_drive_voltage_q31 (firmware/wt_drive_q31.c): the same law, integer only
 * (Cortex-M3 without FPU), same argument list with Q types.
 *
 * Formats (wt_q.h), per joint, chosen by wt_drive_cfg_q31_init:
 *   τ  Q31, exp tau_exp: τ = tau·2^(tau_exp−31) N·m | N; 2^tau_exp is the
 *      smallest power of two >= 2·τ_stall, τ_stall = supply·|k|·k_M/R (the
 *      force that needs the full supply at rest): any τ that does not
 *      saturate u below twice the no-load speed fits.
 *   q̇  Q31, exp qd_exp: 2^qd_exp >= 2·q̇_0, q̇_0 = supply/(|k|·k_ω) (no-load).
 *   u  Q31, exp u_exp: the smallest power of two > supply_V (48 V -> 64 V,
 *      LSB 3.0e-8 V).
 * The constants are block floating point (mantissa in [2^30, 2^31), shift):
 *   u = A·τ + B·q̇ + C·s(q̇),  A = R/(k·k_M), B = A·k_v + k·k_ω, C = A·τ_c,
 *   s = clamp(q̇/q̇_band, −1, 1) (q̇_band = 0: the sign; s(0) = 0).
 * Each term is one 32×32→64 multiply and a rounding shift, clamped to
 * ±2^40 in the u format, summed in 64 bits, then clamped to ±supply:
 * saturated[i] = 1 exactly when the unclamped sum exceeds supply (as in the
 * float version). Nothing overflows or wraps for any input, INT32_MIN and
 * INT32_MAX included. Error against the exact law at the dequantised inputs:
 * <= 2 LSB of u plus the float rounding of the constants (~1e-7 relative),
 * i.e. < 10 µV at 48 V (tests/unit/test_fixed_drive.c).
 * There is no NaN in Q31: a float input is converted with wt_q31_from_f32,
 * whose WT_E_NONFINITE the caller must treat like the float law does (all
 * outputs 0 V and flagged; the host helper in host/ikfixed.h does).
 * Cost: O(n), 212 instructions per joint on the Cortex-M3 (make bench; the
 * float law there, soft-float, ~1400), no division, no float.
 * Errors: WT_E_ARG (NULL, n out of range, a cfg with supply <= 0). */
typedef struct {
    int tau_exp, qd_exp, u_exp;  /* formats, see above */
    q31_t a_m, b_m, c_m, f_m;    /* mantissas: A, B, C (u format per input LSB) and F (s per q̇ LSB, Q31) */
    int a_sh, b_sh, c_sh, f_sh;  /* value = mantissa · 2^−shift */
    uint8_t pure_sign;           /* q̇_band == 0 */
    q31_t supply;                /* supply_V in the u format, > 0 */
} wt_drive_cfg_q31;

/* Build from a float config (init time, float arithmetic): formats chosen as
 * above. WT_E_ARG for an invalid float config (the rules of wt_drive_cfg). */
wt_status wt_drive_cfg_q31_init(const wt_drive_cfg *c, wt_drive_cfg_q31 *q);

/* Same with explicit input formats (tau_exp, qd_exp in [−30, 40]). */
wt_status wt_drive_cfg_q31_init_exp(const wt_drive_cfg *c, int tau_exp, int qd_exp, wt_drive_cfg_q31 *q);

/* u[i] (u format of cfg[i]) for joints 0..n-1. saturated may be NULL. */
wt_status wt_drive_voltage_q31(const wt_drive_cfg_q31 cfg[], int n, const q31_t tau[], const q31_t qd[],
                               q31_t u[], uint8_t saturated[]);

#ifdef __cplusplus
}
#endif
#endif
