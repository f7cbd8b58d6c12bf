/*
 * sim.h — the simulated arm: the plant every hardware-in-the-loop test drives.
 *
 * C API over a C++17 implementation (ODE 0.16 in double precision, Eigen), so
 * C code — HAL back ends, tests, the command line — links it without C++.
 * The model is built from a robot file (docs/robot-file.md) and is independent
 * of the firmware's dynamics: ODE integrates rigid bodies and constraints; the
 * firmware's kinematics (wt_fk_frames_f64) is used only to place the bodies and
 * joint axes. docs/sim.md has the derivations and the validation numbers.
 *
 * What is simulated
 *  - Link i: an ODE body with the file's mass, COM and inertia about the COM
 *    (all in DH frame i). Joint i: a hinge (revolute) or slider (prismatic)
 *    about/along z of DH frame i-1. The base (frame 0) is fixed to the world.
 *  - Cylindrical base (cfg.cylindrical_base, default on): where joint 1 is
 *    revolute and joint 2 prismatic along the same axis (rtt's column and
 *    carriage, rp_helix), link 1 can only turn about that world-fixed axis,
 *    so its dynamics is its axial inertia J1 and its weight's moment about
 *    the axis. It then has no ODE body: J1 is added to link 2's body about
 *    the axis, the moment is applied as a joint torque, and joints 1 and 2
 *    are one ODE piston joint (rotation about and translation along one
 *    axis) between link 2 and the world. The same equations of motion
 *    (validated against KDL, and against the body-per-link model to 4e-10
 *    rad | m over 1 s of driven motion), one body and 6 rows fewer: rtt's
 *    step costs 22k instructions instead of 34k. The truth's energy counts
 *    link 1 through link 2's body and its potential energy separately.
 *  - Torch and payload: one rigid end effector with their exact combined mass
 *    properties (both are rigid on the flange, each keeps its own mass, COM
 *    and inertia). By default it is merged into link n's ODE body (parallel-
 *    axis theorem), which is the exact dynamics of the rigid assembly;
 *    cfg.merge_end_effector = 0 makes it an ODE body of its own on a fixed
 *    joint instead (the same to O(h), slower).
 *  - Zero masses: ODE needs m > 0 and a positive definite inertia. A body
 *    lighter than WT_SIM_MIN_MASS_KG gets that mass; an inertia whose smallest
 *    eigenvalue is below (2/5)·m·WT_SIM_MIN_RADIUS_M² (a solid sphere of that
 *    radius) gets the difference added isotropically. Presets need neither
 *    for links; the (point-mass) payload is merged with the torch.
 *  - Gravity: the file's vector, in world (cfg.gravity_on = 0: none).
 *  - Joint limits: one-sided rigid stops (ODE limit rows, cfg.stop_erp/cfm);
 *    revolute ranges may exceed ±π (the stop uses the unwrapped angle).
 *  - Per joint with a motor (gear != 0): armature circuit
 *        L di/dt = u − R i − kw·gear·q̇,   joint force gear·kM·i,
 *    integrated over each physics step exactly for a joint rate that ramps
 *    linearly across the step, with the end-of-step rate implicit (the
 *    motor force is affine in it and goes into the joint's implicit row):
 *    second order in the step, measured (docs/sim.md). L = 0: the
 *    instantaneous law, trapezoidal (implicit Euler if its damping is
 *    stiffer than the rotor inertia). |u| <= supply_V (clipped and counted).
 *    cfg.motors_on = 0: open circuit.
 *  - Reflected rotor inertia gear²·J_rotor on its own joint only (it adds to
 *    the diagonal of M(q), no gyroscopic coupling), implemented exactly as an
 *    implicit joint-space row (see docs/sim.md: the row's force is
 *    −gear²J_rotor·(q̇' − q̇)/h, which is what adding it to M does in ODE's
 *    semi-implicit step).
 *  - Friction at the joint: τ_f = −kv·q̇ − τc·sign(q̇), with true stiction:
 *    kv in the implicit row (trapezoidal in q̇, or implicit Euler if kv·h
 *    exceeds the rotor inertia), Coulomb is a velocity-zero row with force
 *    bounded by ±τc (±stiction_ratio·τc while the joint sticks: breakaway
 *    above the Coulomb level), solved exactly by ODE's LCP (dWorldStep), so a joint
 *    whose net load is below τc stays at rest (no creep beyond
 *    cfg.coulomb_cfm·τc; a stick anchor stops geometric drift). A sliding
 *    joint gets −τc·sign(q̇) as a force instead of the row, and the step is
 *    redone with the row if the joint reverses: the same LCP solution.
 *  - Holding brakes (wt_sim_set_brakes): an engaged brake adds its rating
 *    cfg.brake_hold to the joint's stiction bound. Engaged at creation by
 *    default (cfg.brakes_engaged_at_start).
 *  - Workpiece contact at the tool tip (a sphere of cfg.tip_radius_m at the
 *    TCP) with a plane, a cylinder or an extruded curve f(x, y) = 0, through an
 *    ODE contact whose ERP/CFM come from the stiffness cfg.contact_k and
 *    damping cfg.contact_c. The force sensor reads that contact's force
 *    (dJointFeedback). Only the tip touches the workpiece.
 *
 * Time
 *  - A fixed physics step cfg.dt_s (default 1e-4 s); a control period
 *    cfg.period_s (default 1e-3 s) that must be a whole number of steps.
 *  - Sensor frames are produced at the end of every period (frame seq + 1),
 *    whichever stepping call advances the time.
 *  - Clocks: WT_SIM_LOCKSTEP (wt_sim_step_period advances exactly one period
 *    and returns: deterministic, as fast as the CPU allows) and
 *    WT_SIM_REALTIME (wt_sim_step_period then sleeps until the period's
 *    absolute CLOCK_MONOTONIC deadline; a period that finishes late counts as
 *    an overrun and the schedule restarts from now).
 *
 * Sensors (wt_sim_read)
 *  - Encoder counts: counts = floor(motor_angle · cpr / 2π) with
 *    motor_angle = gear·q (gear = 1 for a joint without a motor), evaluated in
 *    double exactly as written: floor((gear*q) * cpr / (2*M_PI)). With
 *    cfg.encoder_noise_counts = σ > 0, N(0, σ²) counts (seeded PRNG) are added
 *    before the floor. cpr = 0: no encoder, counts 0.
 *  - Motor currents (A), and the tool contact force.
 *  - Disturbance: encoder dropout (counts of the masked joints freeze at their
 *    last value, flagged; optionally the whole frame stops: seq freezes and
 *    `stale` is set); an encoder jump (a constant offset added to a joint's
 *    counts, wt_sim_set_encoder_jump).
 *
 * Errors: functions return 0 or a negative errno: -EINVAL (NULL, wrong joint
 * count, bad config), -EDOM (NaN/Inf where a number is required), -ERANGE
 * (a state outside the joint limits, a value outside its range), -ENOMEM,
 * -EIO (the integration diverged: the sim refuses to step until
 * wt_sim_set_state). Voltages are the exception, because they come from the
 * controller under test: NaN/Inf is treated as 0 V and |u| > supply is
 * clipped; both are counted (wt_sim_stats) and never rejected.
 *
 * Threads: a wt_sim is not thread-safe; use each from one thread at a time.
 * Separate sims are independent. Cost per physics step: one dWorldStep over
 * n bodies and 6n constraint rows (n + 1 and 6n + 6 with
 * merge_end_effector = 0; one body and 6 rows fewer with a cylindrical
 * base), plus one per sticking or braked joint, per joint on a stop and for
 * a contact (O(rows³) LCP): 21k instructions (≈ 1.8 µs) for two axes, 22k
 * for rtt, 11k for rp_helix, 95k (≈ 7.3 µs) for ur5 (docs/sim.md); rarely a
 * step is redone (a sliding joint reversing). Creation allocates; stepping
 * does not (beyond ODE's internal arena, reserved on the first step).
 */
#ifndef WT_SIM_H
#define WT_SIM_H

#include <stddef.h>
#include <stdint.h>

#include "wt_robot.h" /* wt_robot_desc */

#ifdef __cplusplus
extern "C" {
#endif

#define WT_SIM_MIN_MASS_KG 1e-4   /* mass given to a massless body (kg) */
#define WT_SIM_MIN_RADIUS_M 1e-3  /* inertia floor: solid sphere of this radius */

typedef struct wt_sim wt_sim; /* opaque */

typedef enum { WT_SIM_LOCKSTEP = 0, WT_SIM_REALTIME = 1 } wt_sim_clock;

typedef struct {
    double dt_s;                 /* physics step, (0, 0.01], default 1e-4 */
    double period_s;             /* control period, a whole multiple of dt_s, default 1e-3 */
    int clock;                   /* a wt_sim_clock, default WT_SIM_LOCKSTEP */
    int gravity_on;              /* 1 (default): the robot file's gravity; 0: none */
    int friction_on;             /* 1 (default): viscous + Coulomb from the file; 0: none */
    int motors_on;               /* 1 (default): motor circuits; 0: open circuit, i = 0 */
    int rotor_inertia_on;        /* 1 (default): gear²·J_rotor on each joint */
    int merge_end_effector;      /* 1 (default): torch + payload (their own mass properties) merged into
                                    link n's ODE body, the rigid assembly's exact Newton–Euler body;
                                    0: an ODE body of their own on a fixed joint (6 more constraint rows,
                                    30-40 % slower, same dynamics to O(h): docs/sim.md) */
    int cylindrical_base;        /* 1 (default): a revolute joint 1 followed by a prismatic joint 2 along
                                    the same axis (rtt, rp_helix) is one ODE piston joint, and link 1
                                    (which only turns about that fixed axis) has no body of its own: its
                                    axial inertia is added to link 2's body, its weight's moment about
                                    the axis applied as a joint torque: the exact dynamics with 1 body
                                    and 6 rows fewer; 0: hinge + slider, a body per link. docs/sim.md */
    double encoder_noise_counts; /* σ of the count noise, >= 0, default 0 */
    uint64_t seed;               /* PRNG seed for the noise, default 1 */
    double erp, cfm;             /* world joint error reduction / constraint mixing, default 0.2, 1e-10 */
    double stop_erp, stop_cfm;   /* joint stops, default 0.2, 1e-10 */
    double coulomb_cfm;          /* Coulomb row softness (velocity per force), default 1e-10 */
    int coulomb_rows_always;     /* 0 (default): a sliding joint gets −τc·sign(q̇) as a force (exact,
                                    see docs/sim.md); 1: the LCP row every step (validation, slower) */
    double contact_k_N_per_m;    /* contact stiffness, > 0, default 2e5 N/m */
    double contact_c_N_s_per_m;  /* contact damping, >= 0, default 2e3 N·s/m */
    double contact_mu;           /* tangential (Coulomb) friction coefficient at the tip, >= 0, default 0 */
    double tip_radius_m;         /* tool-tip sphere radius at the TCP, >= 0, default 1e-3 */
    int brakes_engaged_at_start; /* 1 (default): every joint's holding brake is engaged at creation (a
                                    real arm powers up braked); 0: all released */
    double brake_hold[WT_MAX_JOINTS]; /* per joint, the brake's holding torque | force, N·m | N, >= 0;
                                    0 (default): automatic, 2·(stall + G_max) — twice the largest static
                                    load the motor at its supply voltage and gravity can put on the
                                    joint (wt_sim_set_brakes; it is 0, i.e. no brake, only for a joint
                                    without a motor that carries no mass). wt_sim_get_config shows the
                                    values used. */
    double stiction_ratio;       /* static / Coulomb friction, [1, 10], default 1: a joint that stuck in
                                    the last physics step breaks away only above stiction_ratio·τc; once
                                    it slips it is resisted by τc (plant model errors, host/plant.h) */
} wt_sim_config;

/* The defaults above. */
void wt_sim_config_default(wt_sim_config *c);

/* ---------------------------------------------------------------- lifetime */

/* Build the arm from a parsed robot (copied; it must pass wt_robot_validate).
 * cfg may be NULL (defaults). State: every joint at q_home, at rest, i = 0.
 * -EINVAL (NULL, invalid robot, bad config: the reason is in err if err is
 * non-NULL), -ENOMEM. */
int wt_sim_create(const wt_robot_desc *d, const wt_sim_config *cfg, wt_sim **out, char *err,
                  size_t errlen);

/* (A robot file is read by the host, host/robotfile.h: the simulator
 * depends on the firmware's robot model only.) */

/* Free everything. NULL is allowed. */
void wt_sim_destroy(wt_sim *s);

/* The robot the sim was built from, and its configuration. */
const wt_robot_desc *wt_sim_robot(const wt_sim *s);
const wt_sim_config *wt_sim_get_config(const wt_sim *s);

/* ---------------------------------------------------------------- inputs */

/* Motor voltages u_V[0..n-1], n = number of joints, held until changed.
 * NaN/Inf → 0 V and stats.nan_inputs += 1; |u| > supply → clipped and
 * stats.clipped_inputs += 1. A joint without a motor ignores its entry.
 * -EINVAL (NULL, n wrong). */
int wt_sim_set_voltages(wt_sim *s, const double u_V[], int n);

/* An extra joint-side force (N·m | N) added to every joint, held until
 * changed; for tests (dynamics validation without the motor). Default 0.
 * -EINVAL, -EDOM (non-finite). */
int wt_sim_set_joint_force(wt_sim *s, const double tau[], int n);

/* Holding brakes: bit j of mask (j = 0 for joint 1) engaged, the others
 * released; held until changed (the state at creation is
 * cfg.brakes_engaged_at_start). An engaged brake is stiction at the joint: a
 * velocity-zero row whose force is bounded by cfg.brake_hold[j] (on top of
 * the joint's Coulomb friction: the two bounds add), solved exactly by the
 * LCP. So it holds the joint still against any load up to its rating (no
 * creep beyond cfg.coulomb_cfm times the load, and the stick anchor stops
 * drift), and beyond that the joint slips against the rated torque, as a
 * friction brake does. Engaging a moving joint decelerates it at the brake
 * torque. The motor circuit is unaffected (the controller commands 0 V).
 * -EINVAL (NULL, bits beyond the joint count). */
int wt_sim_set_brakes(wt_sim *s, uint32_t mask);

/* The engaged mask (0 for NULL). */
uint32_t wt_sim_brakes(const wt_sim *s);

/* ---------------------------------------------------------------- time */

/* Advance to the next control-period boundary: one whole period
 * (period_s/dt_s physics steps) unless wt_sim_step left the time between
 * boundaries, then the rest of that period. In WT_SIM_REALTIME mode, then
 * wait for the period's wall-clock deadline. -EIO if the integration
 * diverged. */
int wt_sim_step_period(wt_sim *s);

/* Advance n_steps >= 0 physics steps, never sleeping. -EINVAL (n < 0), -EIO. */
int wt_sim_step(wt_sim *s, long n_steps);

/* Restart the real-time schedule from now (the next deadline is now + period). */
void wt_sim_clock_restart(wt_sim *s);

/* ---------------------------------------------------------------- outputs */

typedef struct {
    uint64_t seq;                        /* frame number, 0 before the first period ends */
    double t_s;                          /* simulation time the frame was taken */
    int64_t counts[WT_MAX_JOINTS];       /* encoder counts (see the top) */
    double current_A[WT_MAX_JOINTS];     /* armature current, 0 without a motor */
    double force_N[3];                   /* contact force of the workpiece on the tool, world */
    double force_tcp_N[3];               /* the same in TCP axes */
    double normal_force_N;               /* force along the surface's outward normal, >= 0 */
    int in_contact;                      /* the tip touched the workpiece in the frame's last step */
    uint32_t dropout_mask;               /* joints whose counts are frozen */
    int stale;                           /* frames are stopped: this is the last one delivered */
} wt_sim_sensors;

/* The latest sensor frame. Before the first period ends it is frame 0,
 * sampled at creation (or at the last wt_sim_set_state). -EINVAL. */
int wt_sim_read(const wt_sim *s, wt_sim_sensors *out);

/* The true state, after the last physics step (for tests and logs). */
typedef struct {
    double t_s;
    uint64_t steps;                       /* physics steps since creation */
    double q[WT_MAX_JOINTS];              /* rad | m, revolute unwrapped */
    double qd[WT_MAX_JOINTS];             /* rad/s | m/s */
    double qdd[WT_MAX_JOINTS];            /* (q̇ after − q̇ before) / dt of the last step */
    double u_V[WT_MAX_JOINTS];            /* voltage applied (after NaN handling and clipping) */
    double i_A[WT_MAX_JOINTS];            /* current */
    double tau_motor[WT_MAX_JOINTS];      /* gear·kM·(mean current over the last step), N·m | N */
    double tcp[16];                       /* world <- TCP, row-major */
    double kinetic_J;                     /* ½ Σ bodies (m v² + ωᵀIω) + ½ Σ gear²J_rotor q̇² */
    double potential_J;                   /* −Σ bodies m g·p (gravity as configured) */
    double contact_depth_m;               /* tip penetration, 0 without contact */
    uint32_t brakes;                      /* engaged holding brakes (wt_sim_set_brakes) */
} wt_sim_truth;

int wt_sim_truth_get(const wt_sim *s, wt_sim_truth *out);

/* The simulated time alone (what wt_sim_truth_get's t_s says), without the
 * TCP pose and energies the truth computes: for a clock read every cycle.
 * -EINVAL for NULL. */
int wt_sim_time_get(const wt_sim *s, double *t_s);

typedef struct {
    uint64_t nan_inputs;      /* voltage entries that were NaN/Inf (treated as 0 V) */
    uint64_t clipped_inputs;  /* voltage entries beyond the supply (clipped) */
    uint64_t rt_overruns;     /* real-time periods that missed their deadline */
    uint64_t stop_steps;      /* physics steps with at least one joint on a stop */
    uint64_t contact_steps;   /* physics steps with the tip in contact */
    uint64_t curve_errors;    /* steps where the curve callback failed (no contact made) */
    uint64_t redone_steps;    /* steps redone because a sliding joint reversed (Coulomb row) */
    int diverged;             /* 1 after a non-finite state (then steps return -EIO) */
    int ode_bodies;           /* the ODE model's rigid bodies (links, end effector if its own body) */
    int cylindrical_base;     /* 1: joints 1-2 are one piston joint, link 1 folded (cfg.cylindrical_base) */
} wt_sim_stats;

int wt_sim_get_stats(const wt_sim *s, wt_sim_stats *out);

/* ---------------------------------------------------------------- state */

/* Put the arm at q (within the limits) with velocity qd (NULL: 0) and
 * armature currents i_A (NULL: 0). Clears the divergence flag, resets q̈ to
 * 0 and samples a new sensor frame (seq unchanged). -EINVAL, -EDOM, -ERANGE
 * (q outside [q_min, q_max]). */
int wt_sim_set_state(wt_sim *s, const double q[], const double qd[], const double i_A[], int n);

/* Serialise the complete dynamic state (time, every body's pose and
 * velocity, currents, unwrapped angles, encoder and PRNG state, sensor frame)
 * into buf. Two lockstep runs with the same inputs give identical bytes.
 * Returns the number of bytes needed; writes them only if len is enough. */
size_t wt_sim_state_bytes(const wt_sim *s, void *buf, size_t len);

/* ---------------------------------------------------------------- workpiece */

typedef enum {
    WT_SIM_WP_NONE = 0,
    WT_SIM_WP_PLANE,     /* the workpiece frame's z = 0 plane; material on z < 0 */
    WT_SIM_WP_CYLINDER,  /* axis = the workpiece frame's z axis, radius_m; material inside */
    WT_SIM_WP_CURVE      /* f(x, y) = 0 in the frame's x-y, extruded along z; material f < 0 */
} wt_sim_wp_kind;

/* A curve callback: f and its gradient at (x, y) in the workpiece frame.
 * Return 0, or non-zero if (x, y) is outside its domain. */
typedef int (*wt_sim_curve_fn)(double x_m, double y_m, void *user, double *f, double grad[2]);

typedef struct {
    int kind;               /* a wt_sim_wp_kind */
    double pose[16];        /* world <- workpiece frame, row-major, rigid */
    double radius_m;        /* cylinder radius, > 0 */
    wt_sim_curve_fn curve;  /* WT_SIM_WP_CURVE */
    void *user;             /* passed to curve */
} wt_sim_workpiece;

/* Install (or, with kind NONE or w == NULL, remove) the workpiece. The
 * struct is copied; `user` must outlive its use. -EINVAL (pose not rigid,
 * radius <= 0, no callback), -EDOM. */
int wt_sim_set_workpiece(wt_sim *s, const wt_sim_workpiece *w);

/* Signed distance of a world point p from the workpiece surface (positive
 * outside the material) with the outward unit normal n at the closest
 * surface point, and that point. For curves: Newton projection onto f = 0
 * (at most 8 iterations, |f|/|∇f| < 1e-12 m). -EINVAL (no workpiece),
 * -EDOM (the callback failed or ∇f = 0 there). */
int wt_sim_workpiece_distance(const wt_sim *s, const double p[3], double *dist_m, double n[3],
                              double closest[3]);

/* ---------------------------------------------------------------- disturbances */

/* Replace the payload (mass properties in the flange frame, as in the robot
 * file); the state (q, q̇, i) is kept. -EINVAL, -EDOM, -ERANGE (negative
 * mass, inertia not PSD). */
int wt_sim_set_payload(wt_sim *s, const wt_inertial *payload);

/* Move the workpiece by d_m (world), e.g. a part clamped off its nominal place. */
int wt_sim_offset_workpiece(wt_sim *s, const double d_m[3]);

/* Move it by the rigid motion M (world <- world, row-major): pose = M·pose.
 * -EINVAL (no workpiece, M not rigid), -EDOM. */
int wt_sim_move_workpiece(wt_sim *s, const double M[16]);

/* Encoder dropout: the counts of joints in joint_mask (bit i = joint i+1)
 * freeze at their current value; with frames_stop != 0 the whole sensor
 * frame stops (seq and every value freeze, `stale` = 1). mask 0 restores
 * fresh frames. -EINVAL (bits beyond the joint count). */
int wt_sim_set_encoder_dropout(wt_sim *s, uint32_t joint_mask, int frames_stop);

/* Encoder jump: from the next frame on, the counts of joint (0-based) are
 * offset by `counts` (lost or spurious counts, a slipped code disc); 0
 * restores true counts. Held until changed. -EINVAL (joint), -ERANGE
 * (|counts| > 2^40). */
int wt_sim_set_encoder_jump(wt_sim *s, int joint, int64_t counts);

/* ---------------------------------------------------------------- plant-side sensors */

/* Sensors that look at the plant from outside the arm — the laser line
 * scanner (sim/wt_laser.h), the welding power source — sample the truth at
 * the end of every control period through a hook: fn(user, s) runs right
 * after the period's sensor frame, whichever stepping call ended the
 * period, in registration order. The hook may read the sim
 * (wt_sim_truth_get, wt_sim_read) but must not step it. At most
 * WT_SIM_MAX_HOOKS. -EINVAL (NULL), -ENOSPC (full); removing one that is
 * not there is -ENOENT. */
#define WT_SIM_MAX_HOOKS 4
typedef void (*wt_sim_period_fn)(void *user, const wt_sim *s);
int wt_sim_add_period_hook(wt_sim *s, wt_sim_period_fn fn, void *user);
int wt_sim_remove_period_hook(wt_sim *s, wt_sim_period_fn fn, void *user);

/* A short description of a return code ("invalid argument", ...). */
const char *wt_sim_strerror(int rc);

#ifdef __cplusplus
}
#endif
#endif
