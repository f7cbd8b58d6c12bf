/*
 * wt_contact.h — contact tracking of a plane curve with a regulated normal
 * force and travel speed on a two-axis Cartesian (PP) robot (paper §4.5,
 * Fig. 7, corrected per ERRATA §4.5; derivation in docs/dynamics.md §5).
 *
 * The tool presses on the edge f(x, y) = 0 of a workpiece that occupies
 * f < 0; n = ∇f/|∇f| points out of the workpiece, the contact force on the
 * tool is N·n with N ≥ 0, and the tool travels along t = dir·(−n_y, n_x).
 * The task dynamics (prismatic joints: constant J, M, G) are
 *     M_x ẍ + G_x = F + N n,    M_x = J⁻ᵀ M J⁻¹,  G_x = J⁻ᵀ G,  Q = Jᵀ F
 * (M includes the torch, payload and rotors unless model_ee = 0). The law:
 *   force:  Ṅ_c = λ (N − N_pr),  λ < 0     (measured N; N_c is integrated)
 *   speed:  v̇   = γ (v − v_pr),  γ < 0     (v = t·ẋ, the speed along the curve)
 *   path:   n·ẍ = −ẋᵀ H ẋ / |∇f|          (stay on the curve: d²f/dt² = 0)
 *   ẍ_d = a_t t + a_n n with a_t = γ(v − v_pr) − ṫ·ẋ, a_n = −ẋᵀHẋ/|∇f|
 *   F = M_x ẍ_d + G_x − N_c n,   Q = Jᵀ F
 * On a rigid edge this gives N = N_c and ẍ = ẍ_d exactly, so the force error
 * decays as e^(λt) and the speed error as e^(γt); on a compliant edge N_c is
 * an integral force controller (zero steady-state error).
 * Motor law (eq. 33 corrected): with L di/dt = u − R i − k k_ω q̇ and
 * Q = k k_M i,   u = k1 Q̇ + k2 Q + k k_ω q̇ (+ friction compensation),
 *     k1 = L/(k k_M)  [V·s/N | V·s/(N·m)],   k2 = R/(k k_M)  [V/N | V/(N·m)].
 * Q̇ is computed from the rate laws (Ṅ_c, v̇ = γ(v − v_pr), ẍ_d, ṅ from the
 * Hessian), never by differentiating a measured signal; the one integrated
 * state is N_c (the paper's u̇ is integrated through it). ∂H/∂x (third
 * derivatives of f) is neglected in Q̇: exact for lines and conics, and the
 * k1 term is small anyway (L/R ≈ 1.5 ms).
 * Delay: the speed law acts on the speed predicted for the time the command
 * acts (from the last ẍ_d), the force law on N_p = N + N_c − N_c((d+½) periods
 * ago) (a Smith predictor: on a rigid edge N_p is the force the present N_c
 * will produce; any model error stays in N_p, so the integral action is kept).
 * Anti-windup: while any joint's voltage is saturated N_c is not integrated.
 * The voltage goes through wt_drive_voltage_f32 with τ = Q + (L/R) Q̇ (same
 * thing as k1 Q̇ + k2 Q), the back-EMF/friction rate predicted as in
 * wt_law.h (delay_periods).
 *
 * Coordinates: x, y are the TCP's world coordinates on the robot's two task
 * rows (pp_gantry: world x and y, gravity along −y); the curve callback
 * receives them. Units SI: m, N, V, s.
 *
 * Cost per step: one curve evaluation + ≈ 150 multiplies, 2 divisions,
 * 2 square roots; O(1), no loops beyond the two joints. Stack < 200 bytes.
 * Errors (no voltage is then commanded: u = 0, flagged saturated):
 *   WT_E_ARG        NULL, dt ≤ 0 or |λ|·dt ≥ 0.5 or |γ|·dt ≥ 0.5, config not built
 *   WT_E_NONFINITE  q, q̇, N or a curve value not finite
 *   WT_E_SINGULAR   |∇f| ≈ 0 at the tool (no normal)
 *   other           whatever the curve callback returned
 */
#ifndef WT_CONTACT_H
#define WT_CONTACT_H

#include <stdint.h>
#include "wt_drive.h"
#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A plane curve f(x, y) = 0: value, gradient (f_x, f_y) and Hessian
 * (f_xx, f_xy, f_yy) at (x, y). Returns WT_OK or an error the step passes on. */
typedef wt_status (*wt_curve2_fn)(void *ctx, float x_m, float y_m, float *f, float grad[2],
                                  float hess[3]);

typedef struct {
    float lambda_per_s;  /* force-error rate λ < 0 */
    float gamma_per_s;   /* speed-error rate γ < 0 */
    float N_pr_N;        /* programmed normal force, > 0 */
    float v_pr_m_s;      /* programmed travel speed, >= 0 */
    int8_t dir;          /* +1: along (−n_y, n_x); −1: the other way */
    float N_max_N;       /* N_c is clamped to [0, N_max], N_max > N_pr */
    float qd_band;       /* Coulomb-compensation ramp (wt_drive.h), >= 0 */
    float delay_periods; /* actuation delay in periods, 0..10 (wt_law.h) */
    uint8_t model_ee;    /* 1: torch + payload in M and G (default) */
    uint8_t coulomb_ref; /* 1: Coulomb compensation from the reference joint rate
                            q̇* = J⁻¹(v_pr·t) (as in wt_law.h); 0: the predicted measured rate */
    float band_ref_m_s;  /* coulomb_ref ramp half-width, m/s, > 0 */
} wt_contact_params;

/* λ = −20/s, γ = −10/s, N_pr = 40 N, v_pr = 0.01 m/s, dir = +1,
 * N_max = 200 N, qd_band = 0.001, delay 1, model_ee = 1, coulomb_ref = 0,
 * band_ref 1e-4 m/s. Where the edge's normal turns through a joint axis
 * (the vertices of an ellipse) that joint's rate passes through zero while
 * it carries the normal force: the measured-rate Coulomb compensation then
 * lags the friction reversal and the force error shows it (±4 N bursts on
 * pp_gantry at 40 N); coulomb_ref removes that. */
void wt_contact_params_default(wt_contact_params *p);

typedef struct {
    wt_contact_params p;
    float J[4];          /* (x, y) <- (q1, q2), constant */
    float Ji[4];         /* J⁻¹ */
    float p0[2];         /* (x, y) at q = 0 */
    float Mx[4];         /* task mass matrix, kg */
    float Gx[2];         /* task gravity force, N */
    float k1[2], k2[2];  /* motor law coefficients per joint (see above) */
    wt_drive_cfg drive[2];
    wt_drive_cfg drive_nc[2]; /* without Coulomb (coulomb_ref) */
    uint32_t magic;
} wt_contact_cfg;

#define WT_CONTACT_HIST 12 /* > delay_periods + 1 */

typedef struct {
    float N_c_N;         /* the force integrator */
    float N_hist[WT_CONTACT_HIST]; /* N_c of the previous steps, newest first (Smith predictor) */
    float qdd_prev[2];   /* last commanded joint acceleration (delay compensation) */
    float xdd_prev[2];   /* last ẍ_d */
    uint8_t started;     /* N_c starts at the first measured N (bumpless) */
    uint32_t steps, faults, frozen_steps;
    uint32_t sat_steps[2];
    wt_status last;
} wt_contact_state;

typedef struct {
    float Q_N[2];        /* actuator forces, joint side (before friction compensation) */
    float Qd_N_s[2];     /* their rate */
    float u_V[2];
    uint8_t saturated[2];
    float N_c_N;         /* the integrator used this step */
    float v_m_s;         /* speed along the curve */
    float f;             /* curve value at the tool (≈ 0 in contact) */
    float xdd_des[2];    /* ẍ_d */
} wt_contact_out;

/* Build from a validated robot: 2 prismatic joints with motors, 2 task
 * rows, J invertible; params in range (λ, γ < 0, N_pr > 0 ...). */
wt_status wt_contact_cfg_init(wt_contact_cfg *c, const wt_robot *r, const wt_contact_params *p);

void wt_contact_state_init(wt_contact_state *s);

/* One period: joint state (q, q̇), measured contact force N ≥ 0 (the
 * magnitude along n), the curve, the period dt. */
wt_status wt_contact_step_f32(const wt_contact_cfg *c, wt_contact_state *s, wt_curve2_fn curve,
                              void *ctx, const float q[2], const float qd[2], float N_meas_N,
                              float dt_s, wt_contact_out *o);

#ifdef __cplusplus
}
#endif
#endif
