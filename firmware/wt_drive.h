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

#ifdef __cplusplus
}
#endif
#endif
