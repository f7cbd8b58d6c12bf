/*
 * wt_law.h — trajectory tracking with computed torque and the DC-motor
 * voltage law (paper §4.3–4.4, corrected per ERRATA; derivations in
 * docs/dynamics.md §3–4).
 *
 * Three laws, each a pure function, and one step that chains them:
 *
 * 1. Cartesian tracking (eq. 23–26 corrected). With e = x* − x,
 *        ẍ_cmd = ẍ* + (λ1+λ2)(ẋ* − ẋ) + λ1λ2 (x* − x),       λ1, λ2 > 0
 *        q̈_cmd = J⁺(ẍ_cmd − J̇q̇)
 *    so that, where the model is exact, ë + (λ1+λ2)ė + λ1λ2 e = 0 and
 *    e(t) = C1 e^(−λ1 t) + C2 e^(−λ2 t). Only the robot's task rows
 *    (wt_robot.task_rows: x y for a planar arm, x y z for RTT, the full pose
 *    for six axes) are tracked. Orientation rows use the rotation-vector
 *    error e_R = log(R* Rᵀ)^∨ (world axes), ė_R ≈ ω* − ω and ë_R ≈ ω̇* − ω̇:
 *    exact to first order in |e_R| (docs/dynamics.md §3.2 gives the exact
 *    relation and why it is enough). J⁺ is the damped least-squares inverse
 *    (wt_dls_solve_f32): no damping while σ_min(J_task) ≥ sigma_damp,
 *    damping damp_max·sqrt(1 − (σ_min/sigma_damp)²) below, least squares /
 *    minimum norm when J_task is not square.
 *    Joint-space variant (for comparison, q* from IK):
 *        q̈_cmd = q̈* + (λ1+λ2)(q̇* − q̇) + λ1λ2 (q* − q).
 * 2. Computed torque: τ = M̂(q) q̈_cmd + ĉ(q, q̇) + Ĝ(q), ONE RNEA pass of the
 *    controller's model (wt_dyn_inverse). `model_ee = 0` builds that model
 *    without the torch and payload (the paper's point is that they matter).
 * 3. Voltage (eq. 21/27 corrected, wt_drive.h): u = R_a/(k k_M)(τ + τ_f(q̇_p)) +
 *    k k_ω q̇_p, saturated at ± supply, flagged per joint; the state counts
 *    saturated steps and time per joint.
 *
 * Disturbance rejection (docs/dynamics.md §4.1). A real arm is not its model
 * (masses, payload, friction, k_M). With dob_per_s = ω_d > 0 the torque of
 * law 2 is computed for q̈_cmd − δ̂ instead of q̈_cmd, where δ̂ estimates the
 * joint acceleration the model does not explain:
 *     r = (q̇ − q̇_prev)/dt − a_prev,   δ̂ ← δ̂ + (1 − e^(−ω_d dt)) (r − δ̂)
 * (a_prev: the acceleration the last torque was computed for), i.e. the
 * nominal-model disturbance observer δ̂ = ω_d/(s + ω_d) δ. The plant
 * q̈ = a + δ then accelerates at q̈_cmd − (δ̂ − δ), so per task row
 *     ë + (λ1+λ2) ė + λ1λ2 e = −s/(s + ω_d) · δ_task
 * — closed-loop poles −λ1, −λ2, −ω_d; a constant disturbance leaves no
 * steady error (without the observer it leaves δ/(λ1λ2)). On a perfect model
 * δ = 0, so δ̂ stays 0 and the error is C1 e^(−λ1 t) + C2 e^(−λ2 t) as
 * before: the observer's input is the model's residual, not the tracking
 * error (an integral of e would add a third mode to every transient).
 * Anti-windup: a joint whose voltage saturated in the last step keeps its δ̂
 * (conditional integration), and |δ̂_j| <= dob_max_per_s·vel_max_j. Default
 * ω_d = 80/s: the loop (delay d <= 1, L/R ~ 1.5 ms, the 60 Hz velocity
 * observer) stays stable for a true/modelled inertia ratio 0.4..9
 * (scripts/dob_stability.py).
 * Friction at reversals (fric_learn > 0, with coulomb_ref): the Coulomb
 * term is τc_j + f̂_j at sign σ_j of the reference rate; f̂_j, the plant's
 * Coulomb friction beyond the model's, is learned from the jump of the
 * observer's torque (M̂ δ̂)_j across each reversal of σ_j (δ̂ low-passed
 * once more at ω_d/2 against the encoder noise it carries; measured from
 * σ_j's entry into its band to fric_window_s after it left on the other
 * side, the joint sliding at >= fric_min_rate_frac·vel_max), a fraction
 * fric_learn per reversal, moved out of δ̂ so the torque does not jump
 * (δ̂ += M̂⁻¹ e_j Δf̂ σ_j). Then the next reversal flips the whole friction at
 * once instead of waiting 1/ω_d for the observer. σ is the smooth reference
 * rate, so nothing switches on measurement noise: no chatter.
 *
 * Delay. The voltage computed from the state sampled at t acts from
 * t + d·dt to t + (d+1)·dt (d = delay_periods, 1 for a sample–compute–write
 * cycle). The back-EMF it must cancel is k k_ω q̇ at THAT time; using the
 * sampled q̇ leaves k k_ω (q̇(t') − q̇(t)) ≈ k k_ω (d + ½) dt q̈ uncancelled,
 * which acts like an extra inertia (d + ½) dt · k² k_M k_ω / R_a — about
 * 10 kg on the RTT's lead-screw axes, 0.15 kg·m² on the UR5 wrists, as much
 * as the modelled inertia — and the error rates miss λ by 10–60 %. So the
 * back-EMF and friction terms use the rate predicted from the commanded
 * accelerations (no measured signal is differentiated):
 *     q̇_p = q̇ + d·dt·q̈_cmd(previous step) + ½·dt·q̈_cmd(this step).
 * With it the closed-loop error follows C1 e^(−λ1 t) + C2 e^(−λ2 t) to < 1 %
 * of the initial error (tests/unit/test_law.c).
 *
 * Config/State split (moteus style): wt_law_cfg is built once and never
 * written by the step; wt_law_state is the only thing the step mutates;
 * the period is an argument.
 *
 * Cost of wt_law_step_f32 in float operations, measured by
 * tests/unit/test_dyn_count.cpp (the templates instantiated with a counting
 * scalar; worst of 100 random states; the test fails past these bounds):
 *                      multiplies  adds   divides  sqrt  sin/cos
 *   n = 3 (rtt)  Cart.     ≤ 900    660     12      1      6
 *   n = 6 (ur5)  Cart.   ≤ 6 500  4 000    260    153     13
 *   joint mode           ≤ 230 n  170 n    2 n      0     2 n
 * Of the n = 6 Cartesian step, σ_min (Jacobi sweeps on the 6×6 Gram matrix,
 * wt_sigma_min_f32) is ≈ 4 300 multiplies — spent only where a Cholesky
 * test of G − σ_damp²I (≈ 300 multiplies) shows J_task near-singular, so a
 * well-conditioned step costs ≈ 2 100 (the counts above are the worst of
 * random states, some of them near-singular); the dynamics (prepare + one
 * RNEA pass) 1 250; the Jacobian and J̇q̇ 110; the damped solve ≈ 350. With
 * Jacobi's 12-sweep cap the worst case is ≈ 12 000 multiplies.
 * On the Cortex-M4F instruction set (`make bench`: the step compiled for the
 * M4F and run under QEMU with -icount) a step is ≈ 7 500 instructions for
 * rtt and ≈ 35 000 for ur5 — ≈ 0.05 ms and ≈ 0.25 ms at 168 MHz (most
 * instructions take one cycle; VDIV/VSQRT 14), within a quarter of a 1 kHz
 * period. The bench fails above 10 000 / 42 000.
 * Stack: ≈ 2.0 KiB deepest (the step's 1.1 KiB frame — a wt_dyn_ws_f32 and
 * the 6×6 Jacobian — plus the law, σ_min and the eigen-solver; -fstack-usage
 * on the M4F). sizeof(wt_law_cfg) = 1 060 B, sizeof(wt_law_state) = 268 B (the
 * disturbance observer and the reversal learning: 180 B).
 *
 * The observer costs O(n) per step (≈ 5 flops a joint, one expf when the
 * period changes). Reversal learning costs one inertial RNEA pass (≈ 70 n
 * multiplies) when σ_j enters its band and, a window after the reversal,
 * n passes and an n×n Cholesky solve (≈ 2 600 multiplies for n = 6): only
 * in the cycles where a joint reverses, never more than once per joint.
 *
 * Errors (the step never returns a voltage it did not compute: on any error
 * every u is 0 V and flagged saturated, and the fault is counted):
 *   WT_E_ARG        NULL, dt not finite and > 0, a config not built by init
 *   WT_E_NONFINITE  q, q̇ or the reference contains NaN/Inf
 *   WT_E_SINGULAR   the damped solve failed (cannot happen with damp_max > 0
 *                   unless J has non-finite entries)
 */
#ifndef WT_LAW_H
#define WT_LAW_H

#include <stdint.h>
#include "wt_drive.h"
#include "wt_dyn.h"
#include "wt_dyn_closed.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { WT_LAW_CARTESIAN = 0, WT_LAW_JOINT = 1 } wt_law_mode;

/* The tracking law's gains. */
typedef struct {
    float lambda1_per_s; /* > 0 */
    float lambda2_per_s; /* > 0 */
    float sigma_damp;    /* σ_min(J_task) below which the solve is damped, > 0 (m/rad | 1) */
    float damp_max;      /* damping at σ_min = 0, > 0 */
} wt_track_cfg;

/* Cartesian reference at the current instant: TCP pose and its first two
 * derivatives, world axes. R and the angular parts are read only when a task
 * row is an orientation row (3..5). */
typedef struct {
    float p_m[3];
    float R[9];          /* world <- tool, row-major */
    float v_m_s[3];
    float w_rad_s[3];
    float a_m_s2[3];
    float wd_rad_s2[3];
} wt_cart_ref;

/* Fill a Cartesian reference from a pose T (world <- tool, row-major 4×4)
 * and its rates: v, a (m/s, m/s²), w, dw (rad/s, rad/s²), world axes (e.g. a
 * torch target of wt_torch.h). O(1). */
void wt_cart_ref_set(wt_cart_ref *ref, const float T[16], const float v[3], const float a[3], const float w[3],
                     const float dw[3]);

/* What the Cartesian law reports besides q̈_cmd. */
typedef struct {
    float e[6];       /* x* − x: position (m), rotation vector (rad); all 6 rows */
    float ed[6];      /* ẋ* − ẋ */
    float sigma_min;  /* of J_task where it is below sigma_damp (it sets the damping there);
                         sigma_damp itself when σ_min(J_task) >= sigma_damp (not computed) */
    float damping;    /* the DLS damping used */
} wt_track_info;

/* Law 1, Cartesian. T, J (6×n), jdqd = J̇q̇ at the current state (e.g. from
 * wt_dyn_tcp_f32), qd the joint rates. task_rows[0..task_dim-1] ⊂ 0..5.
 * Writes qdd_cmd[0..n-1]; info may be NULL. O(n·m + m³), m = task_dim. */
wt_status wt_track_cart_f32(const wt_track_cfg *c, int n, int task_dim, const uint8_t task_rows[],
                            const float T[16], const float J[], const float jdqd[6], const float qd[],
                            const wt_cart_ref *ref, float qdd_cmd[], wt_track_info *info);

/* Law 1, joint space. O(n). */
wt_status wt_track_joint_f32(const wt_track_cfg *c, int n, const float q[], const float qd[],
                             const float q_ref[], const float qd_ref[], const float qdd_ref[],
                             float qdd_cmd[]);

/* Law 2: τ = M̂ q̈_cmd + ĉ + Ĝ at the (q, q̇) of ws. One RNEA pass, O(n). */
wt_status wt_computed_torque_f32(const wt_dyn_model_f32 *m, const wt_dyn_ws_f32 *ws,
                                 const float qdd_cmd[], float tau[]);

/* ---------------------------------------------------------------- the step */

typedef struct {
    wt_law_mode mode;
    wt_track_cfg track;
    uint8_t model_ee;  /* 1: the controller's model includes torch + payload; 0: leaves them out */
    float qd_band;     /* Coulomb-compensation ramp of the voltage law (wt_drive.h), >= 0 */
    float delay_periods; /* actuation delay d in periods, 0..10 (see "Delay" above) */
    uint8_t coulomb_ref; /* 1: the Coulomb compensation follows the REFERENCE joint rate
                            (see "Friction feed-forward" below); 0: the predicted measured rate */
    float band_ref_frac; /* coulomb_ref: ramp half-width as a fraction of each joint's vel_max, > 0 */
    float dob_per_s;     /* disturbance observer: ω_d of its double pole, 1/s, >= 0 (0: off;
                            see "Disturbance rejection" below), < 0.5/dt at run time */
    float dob_max_per_s; /* bound of |δ̂_j| as a multiple of joint j's vel_max, 1/s, > 0 */
    float fric_learn;    /* reversal learning gain κ in [0, 1] (0: off); needs coulomb_ref and the
                            observer ("Friction at reversals" below) */
    float fric_window_s; /* its measurement window after a reversal, (0, 10] s */
    float fric_max_ratio; /* bound of the learned |f̂_j| as a multiple of the model's Coulomb τc_j,
                            [0, 100] (a joint without modelled Coulomb friction learns none) */
    float fric_min_rate_frac; /* a window counts only if the joint then slides at >= this fraction of
                            its vel_max, [0, 1) (a creeping joint may still stick) */
} wt_law_params;

/* Friction feed-forward (coulomb_ref = 1). Near a velocity reversal, or on
 * a joint that barely moves (rtt's radial axis on a helix creeps at
 * 0.3 mm/s), the measured rate is dominated by encoder noise, and a ramp
 * wide enough to hide that noise (qd_band) compensates only a fraction of
 * τ_c: the uncompensated friction then stands against the loop stiffness
 * λ1λ2·M as a tracking error. With coulomb_ref the Coulomb term uses the
 * reference joint rate instead — q̇* itself in joint mode, q̇* = J_task⁺ ẋ*
 * (one more damped solve, m×m) in Cartesian mode — which is smooth and
 * noise-free, with a narrow ramp band_ref_frac·vel_max; the viscous and
 * back-EMF terms keep the predicted measured rate.
 *
 * λ1 = 15/s, λ2 = 25/s, σ_damp = 0.02, damp_max = 0.05, model_ee = 1,
 * qd_band = 0.01, delay_periods = 1, Cartesian, coulomb_ref = 0,
 * band_ref_frac = 1e-3; dob_per_s = 80, dob_max_per_s = 100, fric_learn =
 * 0.5, fric_window_s = 0.2, fric_max_ratio = 3, fric_min_rate_frac = 0.002
 * (the observer on: dob_per_s = 0 gives the paper's law alone). */
void wt_law_params_default(wt_law_params *p);

typedef struct {
    wt_law_params p;
    uint8_t n, task_dim, task_rows[6];
    wt_dyn_model_f32 model;                 /* the controller's model */
    wt_dyn_closed_model_f32 closed;         /* the paper's small robots (rr, rtt, pp, recognised by
                                               structure): closed-form M, c, G and the TCP from the
                                               chain's frames instead of the RNEA; kind 0: the RNEA */
    wt_drive_cfg drive[WT_MAX_JOINTS];
    wt_drive_cfg drive_nc[WT_MAX_JOINTS];   /* the same without Coulomb (coulomb_ref) */
    float band_ref[WT_MAX_JOINTS];          /* coulomb_ref ramp per joint, rad/s | m/s */
    float dob_max[WT_MAX_JOINTS];           /* bound of |δ̂| per joint, rad/s² | m/s² */
    float fric_max[WT_MAX_JOINTS];          /* bound of |f̂| per joint, N·m | N */
    float fric_min_rate[WT_MAX_JOINTS];     /* sliding rate a learning window needs, rad/s | m/s */
    float inv_band_ref[WT_MAX_JOINTS];      /* 1/band_ref */
    wt_drive_prep dprep[WT_MAX_JOINTS];     /* drive[] folded once (wt_drive_prep_init) */
    wt_drive_prep dprep_nc[WT_MAX_JOINTS];  /* drive_nc[] folded */
    uint32_t magic;                         /* set by init */
} wt_law_cfg;

typedef struct {
    uint32_t steps;
    uint32_t faults;                        /* steps that returned an error */
    uint32_t damped_steps;                  /* steps with DLS damping > 0 */
    uint32_t sat_steps[WT_MAX_JOINTS];      /* steps with joint j's voltage clamped */
    float sat_time_s[WT_MAX_JOINTS];        /* time joint j spent saturated */
    float qdd_prev[WT_MAX_JOINTS];          /* last q̈_cmd (delay compensation) */
    /* disturbance observer (dob_per_s > 0) */
    float dob_qd[WT_MAX_JOINTS];            /* the joint rate of the last step */
    float dob_d[WT_MAX_JOINTS];             /* δ̂: the disturbance as a joint acceleration */
    float qff_prev[WT_MAX_JOINTS];          /* last acceleration the torque was computed for */
    uint8_t sat_prev[WT_MAX_JOINTS];        /* last step's saturation flags (anti-windup) */
    uint8_t dob_live;                       /* 0: the next step (re)starts the observer */
    /* reversal learning (fric_learn > 0) */
    float fric_f[WT_MAX_JOINTS];            /* f̂: learned Coulomb mismatch, N·m | N (added to τc) */
    float fric_tau0[WT_MAX_JOINTS];         /* (M̂ δ̂)_j as σ_j entered its band, N·m | N */
    float fric_t[WT_MAX_JOINTS];            /* time since it */
    int8_t fric_dir[WT_MAX_JOINTS];         /* the last direction σ = ±1 reached (0: none yet) */
    uint8_t fric_pending[WT_MAX_JOINTS];    /* a window is open */
    uint8_t fric_band[WT_MAX_JOINTS];       /* σ_j is inside its band, fric_tau0 taken on entry */
    float dob_avg[WT_MAX_JOINTS];           /* δ̂ low-passed at ω_d/2: what the reversal learning reads */
    float dob_T, dob_g, dob_avg_g, dob_inv_T; /* the filter gains for the last period seen */
    float fric_acc_s;                       /* time since the learning's last bookkeeping (every 4 ms) */
    float dob_aint[WT_MAX_JOINTS];          /* ∫ q̈_ff dt since the observer's last update (at most 1 kHz) */
    uint8_t dob_sat[WT_MAX_JOINTS];         /* a joint saturated since then */
    float dob_acc_s;                        /* time since then */
    wt_status last;
} wt_law_state;

/* Reference for either mode. */
typedef struct {
    wt_cart_ref cart;                       /* WT_LAW_CARTESIAN */
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], qdd[WT_MAX_JOINTS]; /* WT_LAW_JOINT */
} wt_law_ref;

typedef struct {
    float qdd_cmd[WT_MAX_JOINTS];
    float tau[WT_MAX_JOINTS];               /* N·m | N */
    float u_V[WT_MAX_JOINTS];
    uint8_t saturated[WT_MAX_JOINTS];
    float dob_qdd[WT_MAX_JOINTS];           /* δ̂ used this step (0 with the observer off), rad/s² | m/s² */
    wt_track_info info;                     /* Cartesian mode; joint mode: e = q* − q */
} wt_law_out;

/* Build the config from a validated robot: every joint must have a motor
 * (gear != 0), gains positive and finite. WT_E_ARG otherwise. */
wt_status wt_law_cfg_init(wt_law_cfg *c, const wt_robot *r, const wt_law_params *p);

/* Zero the counters (and restart the disturbance observer). */
void wt_law_state_init(wt_law_state *s);

/* Restart the disturbance observer: δ̂ = 0, its rate estimate taken from the
 * next step's q̇. Call it when a motion begins (brakes released), since the
 * observer learns nothing while the law is not stepped. */
void wt_law_dob_reset(wt_law_state *s);

/* One control period: state (q, q̇) measured now, reference for now, dt the
 * period (s, > 0). Laws 1–3 with one wt_dyn_prepare and one RNEA pass. */
wt_status wt_law_step_f32(const wt_law_cfg *c, wt_law_state *s, const float q[], const float qd[],
                           const wt_law_ref *ref, float dt_s, wt_law_out *o);

#ifdef __cplusplus
}
#endif
#endif
