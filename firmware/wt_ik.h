/*
 * wt_ik.h — inverse kinematics of a wt_robot chain: the paper's successive
 * approximation method, a robust damped-least-squares solver, and the path
 * predictor of the corrected eq. 19. Single precision (firmware path).
 * Derivations and the paper's errors: docs/kinematics.md.
 *
 * The task
 *   A solver matches the robot's task rows (wt_robot.task_dim/task_rows) of
 *   the target pose T* (world <- TCP, row-major 4×4, a rigid transform):
 *   rows 0..2 are the TCP position x y z (m), rows 3..5 the orientation
 *   (rx ry rz, rad). Rows outside the task are ignored (e.g. z for rr_planar;
 *   the whole rotation part for rtt). To solve a position-only problem on a
 *   6-axis arm, pass a copy of the robot with task_dim = 3, rows {0, 1, 2}.
 *
 * 1. The paper's method, wt_ik_paper_f32 (§3, ERRATA §3)
 *   Newton–Raphson on m chosen elements t_k of T_n:
 *     t_k(q⁽ᵏ⁻¹⁾) + Σ_j (dT/dq_j)_k (q_j⁽ᵏ⁾ − q_j⁽ᵏ⁻¹⁾) = t_k*     (eq. 10–11)
 *   with dT/dq from wt_fk_dq_f32. Elements:
 *     - task_dim = 6: t12 t13 t23 t14 t24 t34 (T[1] T[2] T[6] T[3] T[7] T[11]);
 *     - otherwise the task's position rows t14 t24 t34 (x y z) — every task
 *       row must then be a position row, else WT_E_ARG.
 *   m = n: the m×m system is solved by LU with partial pivoting; a pivot below
 *   pivot_rel_tol·max|A| is WT_E_SINGULAR (e.g. the rtt at q3 = 0, where
 *   turning joint 1 does not move the point). m < n: minimum-norm step;
 *   m > n (rp_helix tracks x y z with 2 joints): least-squares (Gauss–Newton)
 *   step; both through the normal equations, WT_E_SINGULAR when rank-deficient.
 *   Stops when max_j |Δq_j| <= tol_dq (the step that satisfied it is applied
 *   and counted), then requires max_k |t_k* − t_k| <= tol_task (only a
 *   least-squares problem can fail this: WT_E_UNREACHABLE, q the
 *   least-squares point). JOINT LIMITS ARE IGNORED (the paper's unit-free
 *   example lies far outside any real limits); res->in_limits says whether the
 *   answer is inside them. No damping, no line search: it is the paper's
 *   method, kept to reproduce its numbers and as a reference.
 *
 * 2. The robust solver, wt_ik_dls_f32 (production)
 *   Levenberg–Marquardt on the weighted task error
 *     e = [p* − p ; w·log(R* Rᵀ)]  (task rows only; w = rot_weight_m, m/rad;
 *     log = rotation vector, world axes, matching the Jacobian's ω rows)
 *   cost c = |e|², step (JᵀJ + μI) d = Jᵀe over the free joints (Cholesky),
 *   μ₀ = lambda0·max diag(JᵀJ). Gain ratio ρ = (c − c_new)/(2gᵀs − sᵀJᵀJs),
 *   the decrease summed per row as (e − e')(e + e') (a small gain beside a
 *   large residual held by a limit is not lost to rounding): accept if it is
 *   positive and μ ← μ·max(1/3, 1 − (2ρ − 1)³), ν ← 2; else reject and
 *   μ ← μ·ν, ν ← 2ν (Nielsen's schedule).
 *   Step scaling: the whole step is scaled by one α <= 1 (direction kept, no
 *   blind per-joint clamping, which bends the step and makes joints flip) so
 *   that no revolute joint moves more than max_step_rad, no prismatic joint
 *   more than max_step_m, and no joint leaves its limits. A joint sitting at a
 *   limit that the step would push outward is frozen for that step (its
 *   column removed, the step re-solved, <= n + 1 solves). The seed is
 *   projected into the limits. (respect_limits = 0 drops the limits — only
 *   for the paper's unit-free example.)
 *   Converged (WT_OK) when |p* − p| <= tol_pos_m and |log(R* Rᵀ)| <=
 *   tol_rot_rad over the task rows.
 *   Stationary point above tolerance (no step of float resolution lowers the
 *   cost): (a) one retry with μ = 1e-7·max diag (near a singular
 *   configuration the damping itself stops the weak direction); (b) a saddle
 *   probe, at most 2 per attempt: ± each joint by min(probe, range/4)
 *   (probe_rad | probe_m) and ± the weakest direction of JᵀJ (a stretched
 *   elbow needs the shoulder to turn back with it), taken if it lowers the
 *   cost by > 0.1 %; (c) held by a limit: up to 2 times per call, the held
 *   joints are stepped back inside by their probe size and the attempt is
 *   repeated; (d) up to `restarts` further attempts from fixed
 *   low-discrepancy seeds in the joint ranges (deterministic; 0 in a control
 *   loop, where a restart could jump to another arm branch). All attempts
 *   share max_iter; the best (lowest cost) point is returned. Statuses:
 *     WT_E_LIMIT       a joint is held at its limit (the unconstrained
 *                      solution lies outside the limits),
 *     WT_E_SINGULAR    no joint moves the task at all (JᵀJ numerically 0),
 *     WT_E_UNREACHABLE otherwise — a local minimum of the distance: a target
 *                      outside the workspace, or (rarely, after all restarts)
 *                      a reachable one that was not found;
 *     WT_E_MAXITER     the cap was hit while still improving (the normal
 *                      outcome of a small per-cycle cap);
 *   res->q is the best point found (inside the limits), res->p_m its TCP
 *   position, res->err_pos_m / err_rot_rad its distance to the target.
 *   UR-family arms (wt_ik_ur.h, recognised from the DH table; the ur5
 *   preset), full-pose task, newton = 0 (a cold solve): before any LM
 *   attempt, the closed form's answers, each joint moved by whole turns to
 *   the value nearest the seed's inside the limits, nearest first, each
 *   polished by the Newton steps of "Tracking" below (the answer is a trace
 *   row; iterations count the Newton steps only, usually 0); the first that
 *   converges is returned. None (unreachable, all outside the limits, a
 *   shoulder singularity): LM from the seed as above.
 *   Measured on 1000 random reachable ur5 poses (tests/unit/test_ik.c):
 *   100 % from a seed within 0.1 rad (tracking config, ~5 iterations),
 *   100 % from the mid-limit seed with and without restarts (the closed
 *   form; by LM alone: >= 99.9 % with restarts, ~20 iterations, 88 %
 *   without).
 *
 * Tracking (newton = 1, wt_ik_tracking_config)
 *   A warm start from the path predictor is already within a few µm at
 *   1 kHz. The solve then first evaluates the FK at the seed only (WT_OK with
 *   0 iterations, no Jacobian, when it is within tolerance), then takes plain
 *   Newton steps: the task Jacobian from the same frames, one square solve
 *   (LU; least squares or minimum norm when the task has fewer or more rows
 *   than joints, e.g. a 5-row pose with a free spin), no damping. For a robot
 *   bound with wt_ik_config_bind that is one of wt_ikx.h's closed-form
 *   classes (rtt, rr, pp) the Newton step is that class's closed-form one
 *   instead (a few multiplies and one sin/cos pair per iteration). The first
 *   step that meets a singular Jacobian, would move a joint more than 0.1
 *   of max_step, would leave the limits, or lowers |e|² by less than 4× hands
 *   over to the Levenberg–Marquardt solver below (from the best point; the
 *   steps tried count). Measured on the Cortex-M4F (make bench, the
 *   controller's cycle): ur5 ≈ 2 600 instructions for a converged seed,
 *   ≈ 6 000 with one step; rtt ≈ 700 / 900.
 *
 * 3. Along a path (§4.1, corrected eq. 19)
 *   q⁽⁰⁾(t_l) = q(t_{l−1}) + (q(t_{l−1}) − q(t_{l−2}))·(t_l − t_{l−1})/(t_{l−1} − t_{l−2}).
 *   wt_ik_path holds the last two solved points; the times enter only as the
 *   intervals dt_l = t_l − t_{l−1} (so long runs in float keep their
 *   resolution). Point l = 1 is seeded with q(t₀) (two points are needed to
 *   extrapolate). Feed any sequence of targets: wt_ik_path_step() predicts,
 *   solves from the prediction and records the point on success; a failed
 *   point leaves the state unchanged. wt_ik_path_solve_f32() runs a whole
 *   array of targets with times.
 *
 * Iterations, traces
 *   res->iterations: for the paper method the number of iterates (a
 *   singular first system gives 0); for DLS the steps tried, accepted or
 *   rejected, over all attempts (a probe counts as one). The optional trace
 *   (trace != NULL, trace_cap rows of WT_MAX_JOINTS floats, first r->n used,
 *   the rest zero) receives the accepted iterates q⁽¹⁾, q⁽²⁾, … in order
 *   (DLS: of every attempt in turn, probes included), at most trace_cap of
 *   them; res->trace_len says how many were written.
 *
 * Bounded work (n <= 6, m <= 6)
 *   paper: <= max_iter × (one wt_fk_dq_f32 ≈ 64(n+2) + 64n multiply-adds, one
 *   m×m or n×n LU ≈ n³/3).
 *   dls: <= max_iter × (one wt_jacobian_f32 ≈ 64(n+2) + 20n, JᵀJ ≈ m·n²,
 *   <= n+1 Cholesky solves ≈ n³/6 each) + per attempt <= 2 probes × (2n + 2)
 *   wt_fk_f32 and one 6×6 Jacobi eigenvector (<= 12 sweeps), attempts <=
 *   restarts + 3. With the defaults (max_iter 500, restarts 16) the worst case
 *   is ~2·10⁶ flops (a far, unreachable target); a warm start per control
 *   cycle (wt_ik_tracking_config, e.g. max_iter 3) is ~10⁴.
 *   No allocation, no recursion, no wall clock: the same input gives the same
 *   output and the same iteration count. Stack < 3.5 KiB (Cortex-M4F,
 *   gcc -O2 -fstack-usage: ≈ 3.0 KiB from wt_ik_path_solve_f32 down to
 *   wt_fk_frames_f32, ≈ 2.7 KiB from wt_ik_dls_f32).
 *   max_iter must be in 1..WT_IK_MAX_ITER.
 *
 * Errors (all functions): WT_E_ARG (NULL, robot invalid n, bad config, task
 * rows unsupported by the method, trace_cap < 0), WT_E_NONFINITE (NaN/Inf in
 * the target or seed). On these res is not written. On the solver statuses
 * above res is fully written (q the last / best iterate, never NaN).
 */
#ifndef WT_IK_H
#define WT_IK_H

#include <stdint.h>
#include "wt_ik_ur.h"
#include "wt_ikx.h"
#include "wt_kin.h"
#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_IK_MAX_ITER 1000

typedef enum {
    WT_IK_PAPER = 0, /* successive approximation (Newton) on T elements, limits ignored */
    WT_IK_DLS = 1    /* damped least squares / Levenberg–Marquardt, limits respected */
} wt_ik_method;

typedef struct {
    float tol_dq;        /* stop when max |Δq_j| <= tol_dq (rad | m; the paper uses 1e-3), > 0 */
    float tol_task;      /* required max |t_k* − t_k| at the stop (units of T elements), > 0 */
    float pivot_rel_tol; /* LU pivot threshold relative to max|A|; <= 0: 16·eps·n */
    int max_iter;        /* 1..WT_IK_MAX_ITER */
} wt_ik_paper_config;

typedef struct {
    float tol_pos_m;     /* converged when |p* − p| <= tol_pos_m, > 0 */
    float tol_rot_rad;   /* and |rotation error| <= tol_rot_rad (task rotation rows), > 0 */
    float rot_weight_m;  /* weight of the rotation rows in the cost, m/rad, > 0 */
    float lambda0;       /* initial damping relative to max diag(JᵀJ), > 0 */
    float probe_rad;     /* saddle probe for revolute joints, rad, >= 0 (0: no probes) */
    float probe_m;       /* saddle probe for prismatic joints, m, >= 0 */
    float max_step_rad;  /* largest revolute joint move per step, rad, > 0 */
    float max_step_m;    /* largest prismatic joint move per step, m, > 0 */
    int max_iter;        /* 1..WT_IK_MAX_ITER, shared by all attempts */
    int restarts;        /* further attempts from fixed seeds after a stall, >= 0 (0 in a control loop) */
    int respect_limits;  /* 1: stay inside [q_min, q_max] (always, in production); 0: ignore */
    int newton;          /* 1: plain Newton steps first (a warm start; see "Tracking" above), 0: LM only */
    int wrap_turns;      /* 1: a revolute joint whose range spans a full turn is never held at a limit:
                            a step past it lands a turn away inside (the same pose) — for a cold solve,
                            where any solution inside the limits will do; 0: continuity (paths, tracking:
                            the arm cannot jump a turn) */
    const wt_robot *bound;  /* wt_ik_config_bind: the robot kin was built for (NULL: none) */
    wt_kin_model_f32 kin;   /* its precomputed chain; used only when solving for that robot */
    uint8_t ikx_kind;       /* the bound robot's closed-form class (wt_ikx.h): 0 none, 1 rtt, 2 rr, 3 pp */
    union {
        wt_ikx_rtt_cfg rtt;
        wt_ikx_rr_cfg rr;
        wt_ikx_pp_cfg pp;
    } ikx;                  /* its fitted model (newton: the closed-form Newton step, see "Tracking") */
    float at_lo[WT_MAX_JOINTS], at_hi[WT_MAX_JOINTS]; /* the bound robot's at-limit thresholds of a result
                               (q_min + 4ε(1 + |q_min|), q_max − 4ε(1 + |q_max|)), computed once */
    wt_ik_ur ur;            /* the bound robot's UR-family closed form (wt_ik_ur.h; ur.ok 0: none): a cold
                               solve (newton 0) of a full-pose task starts from its answer nearest the
                               seed inside the limits, polished by Newton steps; LM from the seed if none
                               converges */
} wt_ik_dls_config;

typedef struct {
    wt_ik_method method;
    wt_ik_paper_config paper;
    wt_ik_dls_config dls;
} wt_ik_config;

typedef struct {
    float q[WT_MAX_JOINTS]; /* the solution, or the last/best iterate on failure (first n used) */
    int iterations;         /* see "Iterations" above */
    int trace_len;          /* rows written to the trace */
    float err_pos_m;        /* |p* − p| over the task position rows at q */
    float err_rot_rad;      /* |log(R* Rᵀ)| over the task rotation rows at q (0 if none) */
    float err_task;         /* paper: max |t_k* − t_k| over its elements; dls: |e| (weighted) */
    float p_m[3];           /* TCP position at q: the best reachable point on failure */
    uint8_t in_limits;      /* 1 if q_min <= q <= q_max for every joint */
    uint8_t at_limit;       /* bit j: joint j sits at a limit (dls) */
} wt_ik_result;

/* Defaults (method WT_IK_DLS). paper: tol_dq 1e-3 (the paper's), tol_task
 * 1e-3, pivot 0 (16·eps·n), max_iter 50. dls: tol_pos 1e-5 m and tol_rot
 * 1e-5 rad (5× the float FK error of a 1 m arm, ~2e-6, and 10–50× finer than
 * a weld needs; docs/kinematics.md), rot_weight 0.2 m/rad, lambda0 1e-2,
 * max_step 1 rad / 0.1 m, probe 0.1 rad / 0.01 m, max_iter 500, restarts 16,
 * respect_limits 1, newton 0, wrap_turns 1 — a cold solve from anywhere (CLI,
 * path start). */
void wt_ik_default_config(wt_ik_config *cfg);

/* The defaults for a warm-started solve once per control cycle: restarts 0
 * (a restart could jump to another branch of the arm), newton 1, wrap_turns
 * 0, max_iter clamped to 1..WT_IK_MAX_ITER. */
void wt_ik_tracking_config(wt_ik_config *cfg, int max_iter);

/* Precompute the robot's chain (wt_kin_model_init) into cfg once, so that a
 * solve for that robot (the same pointer) skips it: n sin/cos pairs and the
 * model's fill per call. A solve for any other robot ignores the binding.
 * WT_E_ARG for NULL or an invalid n. */
wt_status wt_ik_config_bind(wt_ik_config *cfg, const wt_robot *r);

/* The paper's successive-approximation method (section 1 above). */
wt_status wt_ik_paper_f32(const wt_robot *r, const wt_ik_paper_config *cfg, const float T_target[16],
                          const float q0[], wt_ik_result *res, float trace[][WT_MAX_JOINTS],
                          int trace_cap);

/* The robust damped-least-squares solver (section 2 above). */
wt_status wt_ik_dls_f32(const wt_robot *r, const wt_ik_dls_config *cfg, const float T_target[16],
                        const float q0[], wt_ik_result *res, float trace[][WT_MAX_JOINTS],
                        int trace_cap);

/* Either of the above, by cfg->method. */
wt_status wt_ik_solve_f32(const wt_robot *r, const wt_ik_config *cfg, const float T_target[16],
                          const float q0[], wt_ik_result *res, float trace[][WT_MAX_JOINTS],
                          int trace_cap);

/* Task error at q, as the solvers measure it (DLS definition): position
 * distance over the task position rows and rotation angle over the task
 * rotation rows; p_m (may be NULL) gets the TCP position. O(FK). */
wt_status wt_ik_task_error_f32(const wt_robot *r, const float T_target[16], const float q[],
                               float *err_pos_m, float *err_rot_rad, float p_m[3]);

/* ---- along a path ------------------------------------------------------- */

typedef struct {
    int n;                      /* joints */
    int count;                  /* points recorded: 1 after start, +1 per solved point */
    float dt_last_s;            /* t_{l−1} − t_{l−2} (valid when count >= 2) */
    float q1[WT_MAX_JOINTS];    /* q(t_{l−1}) */
    float q2[WT_MAX_JOINTS];    /* q(t_{l−2}) (valid when count >= 2) */
} wt_ik_path;

/* Start a path at a known configuration q(t₀) (the solution at the first
 * point). n in 1..WT_MAX_JOINTS. */
wt_status wt_ik_path_start(wt_ik_path *p, int n, const float q_t0[]);

/* The predictor for the next point, dt_s = t_l − t_{l−1} > 0: the corrected
 * eq. 19 when two points are known, q(t₀) after the first. O(n). */
wt_status wt_ik_path_predict(const wt_ik_path *p, float dt_s, float q_pred[]);

/* Record a solved point q(t_l), dt_s = t_l − t_{l−1} > 0. O(n). */
wt_status wt_ik_path_push(wt_ik_path *p, float dt_s, const float q[]);

/* Predict, solve from the prediction, and on WT_OK push the point.
 * q_pred (may be NULL) gets the prediction. Returns the solver's status.
 * Work: one solve (bounded as above). */
wt_status wt_ik_path_step(wt_ik_path *p, const wt_robot *r, const wt_ik_config *cfg, float dt_s,
                          const float T_target[16], float q_pred[], wt_ik_result *res,
                          float trace[][WT_MAX_JOINTS], int trace_cap);

/* One target of a path: the pose and its time (s; strictly increasing). */
typedef struct {
    float t_s;
    float T[16];
} wt_ik_target;

/* One solved point. */
typedef struct {
    float q_pred[WT_MAX_JOINTS]; /* the initial guess q⁽⁰⁾ (point 0: the caller's seed) */
    wt_ik_result res;
    wt_status status;
} wt_ik_point;

/* Solve targets[0..count-1]: point 0 from q_seed (a plain solve with cfg),
 * point 1 from q(t₀), points l >= 2 from the corrected eq. 19 — these with
 * cfg but no restarts (a restart mid-path could jump to another arm branch;
 * callers of wt_ik_path_step should likewise pass wt_ik_tracking_config). out[] gets count
 * entries; traces (may be NULL) is count × trace_cap rows (point l's rows
 * start at traces[l·trace_cap]). Stops at the first failed point: returns
 * its status, *done (may be NULL) = points solved (the failed point's entry
 * is written too). count in 1..65535. Work: count solves. */
wt_status wt_ik_path_solve_f32(const wt_robot *r, const wt_ik_config *cfg, const wt_ik_target targets[],
                               int count, const float q_seed[], wt_ik_point out[],
                               float traces[][WT_MAX_JOINTS], int trace_cap, int *done);

#ifdef __cplusplus
}
#endif
#endif
