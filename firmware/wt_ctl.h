/*
 * wt_ctl.h — the controller: the fixed-rate control cycle and its state
 * machine, limits, watchdog, deadline and status. This is what runs on the
 * drive controller; it talks to the world only through hal/hal.h.
 *
 * One cycle, wt_ctl_step(), once per period T (default 1 kHz; 10 kHz is
 * possible, the cost is a few thousand flops, see "Cost"):
 *
 *   1. read sensors (HAL) and check them: finite, the joint count, decoded
 *      positions inside the limits plus a margin, currents and force inside
 *      their ranges. A bad sample is never used.
 *   2. the encoder plausibility check (see "Supervision"), then the joint
 *      state from encoder counts: decoding + α-β observer (wt_obs.h), fed
 *      forward with the acceleration commanded in the previous cycle.
 *   3. supervisor commands (HAL poll, at most WT_CTL_CMD_PER_CYCLE a cycle).
 *   4. the setpoint at the current time: in TRACKING the approach move
 *      (joint space), the arc-start dwell, then the seam: s(t) from the S-curve
 *      time law (wt_travel.h), the seam point (wt_seam.h), the weave
 *      (wt_weave.h) and the torch pose (wt_torch.h);
 *   5. IK warm-started by the paper's predictor (corrected eq. 19: linear
 *      extrapolation of the last two solutions, wt_ik_path) with a bounded
 *      iteration count (wt_ik.h, tracking config): the joint setpoint q* for
 *      the limit check and the status — with the predictor the warm start
 *      is already within tolerance on smooth seams (0–1 iterations);
 *   6. the tracking law, computed torque and voltages (wt_law.h — Cartesian
 *      for the seam, joint space for the approach and the stops; or the
 *      contact force/speed law, wt_contact.h, in force mode);
 *   7. limits: joint position and velocity (fault), the following error of
 *      every motion (see "Supervision"), voltage (saturated by the law,
 *      flagged);
 *   8. HAL outputs; status (decimated) and telemetry (every cycle).
 *   The cycle measures its own execution time with the HAL's perf clock; an
 *   overrun of the deadline is counted, cfg.deadline_n in a row latch FAULT.
 *
 * State machine (CiA 402 / ros2_control in spirit):
 *
 *   DISABLED --enable--> READY --start(job)--> TRACKING --(seam done)--> READY
 *      ^                   |  ^                 |  |
 *      |                disable |                stop  \--(tracking error, limit
 *      |                   v  |                 v        ahead, IK failure)--> STOPPING
 *      +----------------- DISABLED             STOPPING --(at rest)--> READY
 *   any motion --quick stop--> QUICK_STOP --(at rest)--> READY
 *   any state --fault--> (QUICK_STOP if the sensors can still be trusted) --> FAULT
 *   STOPPING --fault or following error--> QUICK_STOP --fault the stop cannot
 *      ride out (following error, joint or velocity limit)--> FAULT
 *   FAULT --clear--> DISABLED     (FAULT latches; only an explicit clear leaves)
 *
 *   Outputs: DISABLED, READY, FAULT: 0 V, brakes engaged, arc off.
 *   TRACKING, STOPPING, QUICK_STOP: brakes released, voltages from the law.
 *   The arc goes on only after the torch has reached the start pose: in
 *   phase ARC_START the start pose is held until the tracking error is
 *   within start_tol_m (and start_tol_rad for 6 axes), then the arc goes on
 *   for the arc_start_s dwell, then the weld begins; it goes off at the end
 *   of the seam and at entry to STOPPING, QUICK_STOP and FAULT.
 *   The first setpoint after start (brake release) is the measured pose at
 *   rest: no jump. Enable and clear do not move anything (brakes stay on).
 *
 * Faults (latched, FAULT) and aborts (STOPPING, then READY): see
 * wt_ctl_reason. A fault that leaves the arm controllable first brings it to
 * rest in QUICK_STOP, then latches FAULT: deadline, heartbeat, joint or
 * velocity limit, and a bad sample (NaN, out of range — the sample is not
 * used; the quick stop runs on the model's prediction). With no samples at
 * all (the sensor watchdog), an implausible encoder, or a HAL or law failure
 * nothing can be controlled: straight to FAULT, 0 V and brakes. A fault
 * during a stop escalates: in STOPPING to QUICK_STOP, in QUICK_STOP a
 * following error or a joint/velocity limit (the arm does not stop as
 * planned) to FAULT at once. The first fault's cause is the one kept. After
 * every stop the final reference is held until the arm is at rest (or
 * settle_s) before the brakes close.
 *
 * Supervision (wt_ctl_sup.c), in every phase of every motion:
 *  - Following error. Every cycle, against the reference the phase tracks:
 *    joint space (the approach, the joint-space stops and holds) per joint,
 *    |q*_j − q̂_j| <= follow_lim_j = err_abort_m / lever_j for a revolute joint
 *    (lever_j: the longest possible reach from its axis to the TCP, so the
 *    TCP lags by at most err_abort_m; prismatic: err_abort_m); Cartesian (arc
 *    start, weld, arc end, the stop along the seam, force mode's contact
 *    phase) |p* − p̂| <= err_abort_m and, for 6 axes, the rotation <=
 *    err_abort_rad; the force-controlled weld: the tool's distance from the
 *    programmed edge <= standoff_m + err_abort_m (the job allows the edge to
 *    be off by its standoff). Beyond the limit: in TRACKING the weld is
 *    aborted (WT_R_TRACKING_ERROR, joint = the joint in joint space, -1 on
 *    the seam; STOPPING); in STOPPING and QUICK_STOP, where the stop starts
 *    where the arm was, beyond twice the limits: WT_R_FOLLOWING_ERROR,
 *    STOPPING -> QUICK_STOP -> FAULT. status.follow_ratio_max is the largest
 *    error / limit since enable.
 *  - Encoder plausibility. The motor's electrical equation over the last
 *    period, L di/dt = u − R i − kw·gear·q̇, solved exactly for a rate
 *    constant over the period, gives the motor's displacement from the
 *    voltage written in the previous cycle and the two last measured
 *    currents:  Δq_emf = T·(u − R (i_k − a i_{k−1})/(1 − a)) / (kw·gear),
 *    a = e^(−RT/L). The encoder's Δq must agree: the residual r = Δq_enc −
 *    Δq_emf is summed with a leak (window enc_window_s: S ← (1 − T/τ)S + r),
 *    and |S| > enc_tol_counts·(one count) + enc_tol_rel·M (M the same leaky
 *    sum of the resistive drop's share, |T R (i_k − a i_{k−1})/((1 − a) kw
 *    gear)|: R's and the current sensor's errors scale with it) latches
 *    WT_R_ENCODER: FAULT, 0 V and brakes (the joint's position is unknown).
 *    The voltage is taken to act one period after it is written, as in a
 *    synchronous drive and in lockstep; where that is uncertain (a plant
 *    paced by its own clock) enc_tol_delay periods of it are allowed for:
 *    enc_tol_delay × |T (u_k − u_{k−1}) / (kw·gear)| joins the allowance
 *    that is summed with the leak. A drive path that rounds (a CAN bus:
 *    enc_res_u_V, enc_res_i_A) adds its worst rounding per period,
 *    T (res_u + R res_i) / (2 kw gear), to the same sum, and one current
 *    step's share k_i res_i to the threshold: a slowly varying voltage or
 *    current rounds the same way for many periods, so its error adds up
 *    (the ur5 saddle at 45° tripped "encoder implausible" on joint 5 over CAN
 *    FD in the HIL suite without it; test_ctl_round, rounding in process as
 *    the bus does: 1.08 of the threshold without, 0.50 with, 0.17 exact).
 *    Cost: ~15 flops per joint, no dynamics (measured on the M4F: +160
 *    instructions a cycle for rtt, +320 for the ur5; the whole supervision
 *    +320 / +560 on the p50 of 18 800 / 46 800). It needs currents (HAL_SENS_CURRENT) and two
 *    consecutive samples (consecutive cycles and seq + 1: a missing or
 *    skipped sample suspends it for that pair); it runs in every state but
 *    DISABLED and FAULT (in READY it catches a count that moves while the
 *    brakes hold). What it detects, and when:
 *      - a jump of the count by more than the threshold (6–10 counts with
 *        the defaults: 6 counts + the relative term): in the cycle that
 *        reads it;
 *      - a frozen count: once the joint's true motion since the freeze
 *        exceeds the threshold, i.e. in the cycle after that (the motion
 *        since the freeze is in S to one count). A joint that does not move
 *        is not detected, and then its count is right to within the
 *        threshold. Measured in closed loop on the ODE arm
 *        (tests/unit/test_ctl_sup.c, every joint of the rtt and the ur5 in
 *        every phase): 1–5 cycles on a joint that moves during the approach
 *        or the weld, 23–245 on the slowest joints, at the start of the
 *        motion in the holds; a jump in 1 cycle everywhere; the true TCP
 *        never farther than 1.0 mm from its reference. On the simulated arm the model is exact and the nominal
 *        residual stays within 0.17 of the threshold (one count); on a
 *        drive set enc_tol_rel from the identification (R over temperature:
 *        +0.4 %/K for copper, the current sensor's gain) and enc_tol_counts
 *        from the timing jitter of sample and output.
 *
 * HAL failures (tests/unit/test_ctl_hal.c asserts each in each state:
 * DISABLED, READY, every TRACKING phase, STOPPING, QUICK_STOP, FAULT). Every
 * failure is counted in status.hal_errors.
 *   now_ns       the last good time + T (also when it goes backwards): the
 *                cycle is paced by the timer, the motion and the watchdogs
 *                keep counting periods; no other effect.
 *   perf_ns      the cycle's execution time is unknown: it counts as an
 *                overrun; deadline_n in a row latch WT_R_DEADLINE (moving:
 *                QUICK_STOP, then FAULT at rest). No perf_ns in the table:
 *                the deadline is not supervised.
 *   read_sensors no sample (as -EAGAIN): the observer coasts on the model;
 *                the sensor watchdog latches FAULT (0 V, brakes) after
 *                sensor_timeout_s, in every state but DISABLED and FAULT.
 *   write_outputs FAULT at once (WT_R_HAL, every state): the demand becomes
 *                0 V, brakes, arc off, written again every cycle.
 *   poll_command no command this cycle; for good: the heartbeat watchdog
 *                (if configured) latches FAULT (moving: QUICK_STOP first).
 *   publish_status, publish_telemetry  counted, nothing else.
 *   wall_ns      the last good wall time + T (also when it goes backwards)
 *                for the heartbeat watchdog; no other effect.
 *
 * Code: wt_ctl_step is a short sequence of stages (wt_ctl.c: clock, sense,
 * sensor watchdog, commands, limits, motion, output, report, deadline,
 * publish); each phase of a motion is one function (wt_ctl_phase.c; force
 * mode in wt_ctl_force.c) found through one phase table; transitions in
 * wt_ctl_trans.c, commands and START in wt_ctl_start.c. wt_ctl_int.h is the
 * private interface between them and says how to add a phase.
 *
 * Config/State split: wt_ctl_cfg is built once by wt_ctl_init and not
 * written by the cycle; wt_ctl is the cycle's state. No allocation, no
 * recursion, no OS; every loop is bounded by n <= 6 or a constant.
 *
 * Cost per TRACKING cycle (n = 3 / 6): seam eval + torch ≈ 0.5 kflop, IK
 * (≤ ik_iter iterations) ≈ 1–3 kflop per iteration, law ≈ 1.5 / 10 kflop
 * (wt_law.h), the rest < 0.5 kflop. Measured in `make bench`.
 * Memory: sizeof(wt_ctl) ≈ 6.3 KiB (two law models, the travel plan). Stack
 * ≈ 4 KiB (the law's and the IK's scratch).
 */
#ifndef WT_CTL_H
#define WT_CTL_H

#include <stdint.h>

#include "hal.h"
#include "wt_contact.h"
#include "wt_ik.h"
#include "wt_law.h"
#include "wt_obs.h"
#include "wt_p2.h"
#include "wt_seam.h"
#include "wt_torch.h"
#include "wt_corr.h"
#include "wt_torch_spin.h"
#include "wt_travel.h"
#include "wt_weave.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_CTL_CMD_PER_CYCLE 4

typedef enum {
    WT_CTL_DISABLED = 0,
    WT_CTL_READY,
    WT_CTL_TRACKING,
    WT_CTL_STOPPING,
    WT_CTL_QUICK_STOP,
    WT_CTL_FAULT,
    WT_CTL_STATE_COUNT
} wt_ctl_state_id;

typedef enum {
    WT_PH_IDLE = 0,   /* not moving */
    WT_PH_APPROACH,   /* joint-space move to the seam's start pose */
    WT_PH_CONTACT,    /* force mode: closing in on the edge until contact */
    WT_PH_ARC_START,  /* at the start pose, arc on, dwell */
    WT_PH_WELD,       /* on the seam */
    WT_PH_ARC_END,    /* at the end, arc off, dwell */
    WT_PH_STOP,       /* decelerating (STOPPING, QUICK_STOP) */
    WT_PH_COUNT
} wt_ctl_phase;

/* Why the controller left normal operation (status.reason). Faults latch
 * FAULT; aborts end in READY; refusals leave the state unchanged. */
typedef enum {
    WT_R_NONE = 0,
    /* faults */
    WT_R_SENSOR_TIMEOUT,     /* watchdog: no valid sensor sample for sensor_timeout_s */
    WT_R_HEARTBEAT_TIMEOUT,  /* watchdog: no supervisor heartbeat for heartbeat_timeout_s */
    WT_R_SENSOR_NONFINITE,   /* a sensor value is NaN/Inf */
    WT_R_SENSOR_RANGE,       /* a sensor value is outside its range (joint = which) */
    WT_R_DEADLINE,           /* deadline_n overruns in a row */
    WT_R_JOINT_LIMIT,        /* a joint beyond its limit (joint, value) */
    WT_R_VELOCITY_LIMIT,     /* a joint faster than vel_max (joint, value) */
    WT_R_LAW,                /* the control law failed (value = its wt_status) */
    WT_R_HAL,                /* a HAL operation failed (value = -errno) */
    /* aborts (STOPPING) */
    WT_R_TRACKING_ERROR,     /* tracking error above the threshold (value, m or rad) */
    WT_R_LIMIT_AHEAD,        /* the seam needs a joint beyond its limit (joint) */
    WT_R_IK,                 /* IK failed along the seam (value = its wt_status) */
    WT_R_CONTACT_LOST,       /* force mode: the force fell to zero during the weld */
    WT_R_NOT_SETTLED,        /* the torch did not settle at the start pose in time (value: error) */
    WT_R_STOP_CMD,           /* the supervisor asked for a stop */
    WT_R_QUICK_STOP_CMD,     /* the supervisor asked for a quick stop */
    /* refusals */
    WT_R_BAD_JOB,            /* start: the job is invalid */
    WT_R_UNREACHABLE,        /* start: the seam's start pose cannot be reached */
    WT_R_REJECTED,           /* a command not allowed in this state */
    /* faults (appended: the numbers above are on the wire) */
    WT_R_FOLLOWING_ERROR,    /* a stop does not follow its reference (joint, value: m | rad) */
    WT_R_ENCODER,            /* an encoder count disagrees with the motor's back-EMF (joint,
                                value: the residual, rad | m) */
    /* seam tracking (appended; docs/seam-tracking.md §4) */
    WT_R_SEAM_LOST,          /* abort: no valid joint feature over lost_after_m of seam (value: m), or
                                the correction beyond max_corr_m (value: m) */
    WT_R_SEAM_NOT_FOUND,     /* abort: the seam search before the arc found no joint near the start */
    WT_R_SEAM_SENSOR_TIMEOUT,/* fault: the seam sensor sent nothing for watchdog_s (value: s) */
    WT_R_COUNT
} wt_ctl_reason;

/* The weld to run: everything START needs, prepared by the host side (the
 * seam parsed, placed and initialised; its table owned by the caller and
 * valid while the job runs). */
typedef struct wt_job {
    const wt_seam_f32 *seam;      /* initialised, world frame */
    wt_travel_limits_f32 travel;  /* v (m/s), a, j bounds of the time law */
    float overlap_m;              /* closed seams: weld past the start by this much */
    wt_torch_cfg_f32 torch;       /* work/travel angles */
    wt_weave_cfg_f32 weave;       /* shape NONE: no weaving */
    uint8_t force_mode;           /* 1: contact tracking (pp_gantry), wt_contact.h */
    wt_contact_params contact;    /* force mode: N_pr, v_pr, λ, γ, ... */
    float standoff_m;             /* force mode: start this far off the edge, then close in */
    float clearance_m;            /* force mode: first approach a point this far out along the
                                     edge normal (>= standoff), then move in to the standoff */
    float q_start[WT_MAX_JOINTS]; /* a joint solution at the seam's start (the host's reach check) */
    uint8_t has_q_start;          /* 1: START verifies q_start in a few warm iterations; 0: a cold
                                     solve (up to ~500 DLS iterations inside one cycle) */
    wt_corr_cfg seamtrack;       /* seam tracking with a seam sensor (seamtrack.enabled; wt_ctl_seam.c):
                                     the HAL's read_seam_feature must exist. Position-controlled jobs. */
    wt_travel_scale_f32 scale;    /* speed scaling: where the planner slowed the time law (host/plan.h,
                                     wt_travel.h); n = 0: none */
    wt_spin_profile_f32 spin;     /* the torch's spin ψ(s) about its axis (wt_torch_spin.h; the host's
                                     spin planner); all zero: none (tool x along the travel) */
} wt_job;

typedef struct {
    float period_s;               /* control period T, (0, 0.01] */
    wt_law_params law;            /* λ1, λ2, model_ee, delay (mode is set per use) */
    float obs_bw_hz;              /* velocity observer bandwidth, < 1/(2T) */
    int ik_iter;                  /* IK iterations per cycle, 1..20 */
    uint16_t ik_every;            /* run the IK every this many cycles, >= 1 (1: every cycle;
                                     e.g. 10 at 10 kHz keeps it at 1 kHz on a Cortex-M4F) */
    float err_abort_m;            /* position tracking error that aborts the weld; also the joint-space
                                     motions' following-error limit, at the TCP ("Supervision") */
    float err_abort_rad;          /* orientation tracking error that aborts (6 axes) */
    float sensor_timeout_s;       /* watchdog on sensor samples, > 0 */
    float heartbeat_timeout_s;    /* watchdog on supervisor commands (HAL_CMD_HEARTBEAT or any
                                     other), on the HAL's wall clock when it has one (in
                                     lockstep the control clock runs faster), 0 = off */
    float deadline_s;             /* execution-time budget per cycle, > 0 */
    uint16_t deadline_n;          /* overruns in a row that latch FAULT, >= 1 */
    uint16_t status_every;        /* publish status every this many cycles, >= 1 */
    float approach_vel_frac;      /* approach peak speed / vel_max, (0, 1] */
    float approach_acc_per_s;     /* approach peak acceleration / vel_max, 1/s, > 0 */
    float arc_start_s, arc_end_s; /* dwells at the seam's start and end, >= 0 */
    float start_tol_m;            /* the torch has "reached the start pose" within this, > 0 */
    float start_tol_rad;          /* ... and this (6 axes), > 0 */
    float settle_timeout_s;       /* ... or the weld is aborted after this long, > 0 */
    float quick_stop_per_s;       /* quick-stop deceleration / vel_max, 1/s, > 0 */
    float settle_s;               /* after a stop, hold until at rest (|q̇| < 1 % vel_max) or this
                                     long before the brakes close, > 0 */
    float limit_margin_rad;       /* tolerance beyond a revolute limit before a fault */
    float limit_margin_m;         /* the same, prismatic */
    float current_max_A;          /* |i| above this is a sensor range fault */
    float force_max_N;            /* |F| above this is a sensor range fault */
    float contact_N;              /* force mode: contact detected above this force */
    float contact_lost_s;         /* force mode: the weld is aborted when the force stays below
                                     contact_N/4 this long (the law pushes back meanwhile) */
    /* supervision (see "Supervision" above) */
    float enc_tol_counts;         /* encoder plausibility: tolerance, encoder counts, > 0 */
    float enc_tol_rel;            /* ... plus this fraction of the voltage terms (model error), [0, 1) */
    float enc_window_s;           /* ... residuals summed over a window of about this length, > T */
    float enc_tol_delay;          /* ... plus the effect of this many periods of uncertainty in when
                                     the outputs act (the voltage's change times it), [0, 4]: 0 where
                                     sample and output are synchronous (a drive, lockstep), 1 paced by
                                     the wall clock over a network (weldtrack ctrl --realtime) */
    float enc_res_u_V;            /* ... plus the rounding of the voltage command on its way to the
                                     drive (its resolution, V, >= 0; 0: exact, as in process) */
    float enc_res_i_A;            /* ... and of the measured current (its resolution, A, >= 0): a CAN
                                     bus carries 5 mV and 20 mA steps (can/weldtrack.dbc; set by
                                     weldtrack ctrl --hal can) */
} wt_ctl_cfg;

/* Defaults for a robot: 1 kHz, λ = (15, 25)/s, observer 60 Hz, 4 IK
 * iterations, abort at 2 mm / 0.05 rad, sensor watchdog 20 ms, no heartbeat,
 * deadline = period with 10 in a row, status every 20 cycles (50 Hz),
 * approach at 30 % of vel_max, dwells 0.2 s, quick stop from vel_max in
 * 0.25 s (deceleration up to 6·vel_max per s), settle 0.5 s, margins
 * 0.02 rad / 2 mm, 50 A, 2 kN, contact at 2 N, contact lost after 0.25 s;
 * the encoder check at 6
 * counts + 0.5 % of the resistive drop over a 0.1 s window, no delay
 * uncertainty. */
void wt_ctl_default_cfg(wt_ctl_cfg *cfg);

/* Status, kept every cycle, published every status_every cycles. */
typedef struct wt_ctl_status {
    uint32_t cycles;
    wt_ctl_state_id state;
    wt_ctl_phase phase;
    wt_ctl_reason reason;         /* the last fault/abort/refusal (kept until the next) */
    int8_t reason_joint;          /* joint concerned, -1 none */
    float reason_value;           /* the offending value (units per reason) */
    float t_s;                    /* controller time since init */
    /* cycle timing, µs of the HAL perf clock */
    float exec_last_us, exec_max_us, exec_p99_us;
    uint32_t overruns, overruns_in_row;
    /* IK */
    int ik_iter_last, ik_iter_max;
    uint32_t ik_fail;
    /* tracking */
    float err_pos_m;              /* |p* − p| (controller's estimate) */
    float err_rot_rad;            /* |log(R* Rᵀ)|, 6 axes */
    float err_pos_vec_m[3];       /* p − p*, world */
    float err_rot_vec_rad[3];
    float err_axis_rad;           /* 6 axes: the torch-axis part of err_rot (angle between the desired
                                     and the estimated tool z, wt_torch_axis_spin_err_f32) */
    float err_spin_rad;           /* ... and the spin part (twist about the desired axis, signed) */
    float speed_m_s, speed_set_m_s;
    float s_m, length_m;
    uint8_t sat_mask;             /* joints saturated since the last published status */
    uint8_t sat_now;              /* joints saturated this cycle */
    uint8_t arc_on, brake;
    float force_N, force_set_N;   /* force mode */
    float enc_ratio_max;          /* the encoder check's largest |residual| / threshold since enable
                                     (> 1 trips WT_R_ENCODER; the margin a robot runs with) */
    float follow_ratio_max;       /* the largest following error / its limit since enable (> 1 aborts
                                     or escalates) */
    /* counters */
    uint32_t sensor_missing, sensor_bad, hal_errors, cmd_rejected;
    uint8_t n;
    /* seam tracking since START (job.seamtrack.enabled; wt_corr.h) */
    uint32_t seam_msgs;           /* features the sensor sent (found or not) */
    uint32_t seam_features;       /* ... matched and stored in the correction table */
    uint32_t seam_rejected;       /* ... no joint, low quality, no match */
    uint32_t seam_dropped;        /* ... older than the pose history */
    float seam_corr_m;            /* |applied correction| now */
    float seam_corr_max_m;        /* its largest */
} wt_ctl_status;

/* One cycle's record (what `weldtrack run --out` writes to its CSV and the
 * LCM setpoint channel carries). */
typedef struct wt_ctl_telemetry {
    uint32_t cycle;
    float t_s;
    wt_ctl_state_id state;
    wt_ctl_phase phase;
    uint8_t arc_on;
    float s_m;
    float p_des_m[3], p_m[3];     /* TCP desired / estimated (from q̂) */
    float R_des[9];               /* desired tool orientation, world <- tool, row-major */
    float v_des_m_s[3], v_m_s[3];
    float err_pos_m, err_rot_rad;
    float speed_m_s, speed_set_m_s;
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], q_ik[WT_MAX_JOINTS];
    float u_V[WT_MAX_JOINTS];
    uint8_t sat_now;
    int ik_iter;
    float exec_us;
    float force_N, force_set_N;
    float err_axis_rad, err_spin_rad; /* the status's (6 axes, Cartesian phases; else 0) */
} wt_ctl_telemetry;

/* A quintic rest-to-rest or state-to-rest move per joint. */
typedef struct {
    float t0_s, T_s;
    float c[WT_MAX_JOINTS][6];   /* q(τ) = Σ c_k τ^k, τ = t − t0 in [0, T] */
} wt_ctl_jmove;

/* Encoder plausibility (see "Supervision"): per joint the constants of the
 * motor's electrical equation over one period, and the running sums. */
typedef struct {
    float k_u[WT_MAX_JOINTS];     /* T / (kw·gear): volts over a period -> joint displacement */
    float k_i[WT_MAX_JOINTS];     /* k_u·R / (1 − a): the resistive drop's share */
    float a[WT_MAX_JOINTS];       /* e^(−R T / L): the current's decay over a period (0 for L = 0) */
    float tol_q[WT_MAX_JOINTS];   /* enc_tol_counts in joint units (+ one current step's k_i share) */
    float w_res[WT_MAX_JOINTS];   /* the roundings' worst displacement per period: k_u (res_u + R res_i) / 2 */
    float leak;                   /* 1 − T / enc_window_s */
} wt_ctl_enc_cfg;

typedef struct {
    float S[WT_MAX_JOINTS];       /* leaky sum of (Δq_encoder − Δq_back-EMF) */
    float W[WT_MAX_JOINTS];       /* the model's allowance: leaky sum of enc_tol_rel × the resistive drop's
                                     share + enc_tol_delay × the last change of the voltage (joint units) */
    float q_prev[WT_MAX_JOINTS], i_prev[WT_MAX_JOINTS], u_prev[WT_MAX_JOINTS];
    uint32_t cycle_prev, seq_prev; /* the cycle and the seq of the previous valid sample */
    uint8_t have_prev;
} wt_ctl_enc_state;

typedef struct {
    /* configuration (not written by the cycle) */
    wt_ctl_cfg cfg;
    const wt_robot *robot;
    wt_law_cfg law_cart, law_joint;
    wt_ik_config ik_track, ik_start, ik_verify;
    wt_contact_cfg contact;        /* valid when job.force_mode (built at start) */
    wt_ctl_enc_cfg enc_cfg;
    float follow_lim[WT_MAX_JOINTS]; /* joint-space following-error limit per joint, rad | m */
    /* state */
    wt_ctl_state_id state;
    wt_ctl_phase phase;
    wt_job job;                    /* copy of the running job */
    wt_travel_f32 travel;
    wt_stop_f32 stop;
    wt_ctl_jmove jmove;
    wt_torch_target_f32 start_tg;  /* the torch pose at s = 0 (computed at START) */
    wt_seam_point_f32 start_pt;
    uint8_t stop_on_seam;          /* STOPPING along the seam (else joint space) */
    uint8_t fault_after_stop;      /* QUICK_STOP was entered for a fault */
    float t_s;                     /* the motion clock, s since the last START (float keeps 0.1 ms
                                      resolution for 30 min however long the controller is up) */
    uint64_t t0_ns, tstart_ns, now_ns, last_sensor_ns, last_heartbeat_ns; /* init; the last START; now */
    uint64_t wall_ns;              /* the last wall-clock reading (heartbeat) */
    uint64_t period_ns;            /* T in ns (the clocks' fallback step) */
    uint8_t have_t0, have_sensor, have_heartbeat;
    float t_phase_s;               /* when the current phase began */
    float t_weld_s;                /* when the weld (travel) began */
    float t_settled_s;             /* ARC_START: when the torch settled at the start pose (< 0: not yet) */
    uint32_t phase_cycles;         /* cycles completed in the current phase */
    wt_torch_target_f32 end_tg;    /* ARC_END: the pose held at the end of the seam */
    uint8_t end_hold_joint;        /* ARC_END: hold in joint space (force mode, or no seam pose) */
    float s_m, sd_m_s, sdd_m_s2;   /* the travel state */
    wt_obs_state obs;
    wt_obs_cfg obs_cfg;
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS];       /* estimated */
    float q_ik[WT_MAX_JOINTS];                       /* last IK solution */
    float qdd_cmd[WT_MAX_JOINTS];                    /* last commanded acceleration */
    float q_hold[WT_MAX_JOINTS];                     /* pose held at dwells */
    float q_next[WT_MAX_JOINTS];                     /* second approach leg's goal */
    uint8_t approach_legs;                           /* legs left in APPROACH, incl. the current */
    wt_ik_path ikp;                /* the path predictor (eq. 19) along the seam */
    wt_law_state law_state;
    wt_contact_state contact_state;
    wt_ctl_enc_state enc;
    float contact_dist_m;          /* force mode: distance travelled on the edge */
    float contact_lost_s;          /* force mode: how long the force has been lost */
    hal_sensors last;              /* last valid sample */
    hal_outputs out;
    wt_p2 p99;
    /* seam tracking (wt_ctl_seam.c) */
    wt_corr trk;
    uint64_t seam_last_ns;         /* the last message from the seam sensor */
    uint32_t seam_hist_every, seam_hist_count; /* the pose history's decimation */
    float seam_s_m;                /* where the torch is along the seam (the search: < 0) */
    float seek_len_m, seek_T_s, seek_t0_s; /* the seam search: back by len, then forward, T each */
    uint8_t seek_leg;              /* 0 done, 1 back, 2 forward */
    wt_ctl_status st;
    wt_ctl_telemetry tm;
    uint32_t magic;
} wt_ctl;

/* Build the configuration for robot r (validated; every joint with a motor
 * and an encoder). The controller starts DISABLED. WT_E_ARG on a bad cfg. */
wt_status wt_ctl_init(wt_ctl *c, const wt_robot *r, const wt_ctl_cfg *cfg);

/* One control cycle (see the top of this file). Returns WT_OK, or WT_E_ARG
 * for a NULL/uninitialised controller or HAL; every runtime failure is a
 * state (FAULT/STOPPING) with a reason, never a return value. */
wt_status wt_ctl_step(wt_ctl *c, const hal_t *hal);

/* Current status (valid after every step). */
const wt_ctl_status *wt_ctl_get_status(const wt_ctl *c);
const wt_ctl_telemetry *wt_ctl_get_telemetry(const wt_ctl *c);

/* Check a job for START (the same check START performs): seam initialised,
 * limits positive, torch angles valid, weave valid, force mode only on a
 * two-prismatic-joint robot. WT_OK or WT_E_ARG. */
wt_status wt_ctl_check_job(const wt_ctl *c, const wt_job *job);

/* Names: "disabled", "ready", ...; "idle", "approach", ...; reason texts
 * ("sensor watchdog: no valid sample", ...). Static strings. */
const char *wt_ctl_state_str(wt_ctl_state_id s);
const char *wt_ctl_phase_str(wt_ctl_phase p);
const char *wt_ctl_reason_str(wt_ctl_reason r);
/* 1 for reasons that latch FAULT. */
int wt_ctl_reason_is_fault(wt_ctl_reason r);

#ifdef __cplusplus
}
#endif
#endif
