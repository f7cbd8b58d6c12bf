/*
 * spinplan.h — the spin planner (issue 18): chooses the rotation ψ(s) of an
 * axisymmetric torch about its own axis along the whole seam, before
 * anything moves, and hands the controller a spin profile
 * (firmware/wt_torch_spin.h: a uniform cubic B-spline, C², so the torch's ω
 * and ω̇ are continuous).
 *
 * Method
 *   Check points every ds (≈ 5 mm, the reach check's spacing) over the
 *   travelled length (the seam plus a closed seam's overlap). At each, the
 *   torch pose of wt_torch.h (ψ = 0: tool x along the travel) and the
 *   "untwisted" reference ψ_ref(s) = −∫ (ω_torch/ṡ)·z ds: the spin that
 *   keeps the tool frame from turning about its axis in the world (parallel
 *   transport of tool x along the torch axis). A closed seam's fixed spin
 *   winds the wrist a whole turn; ψ_ref unwinds it. The states are the
 *   offsets δ = ψ − ψ_ref on a grid over [−180°, 180°) (step_rad); dynamic
 *   programming over (check point, δ) minimises
 *       Σ_k  w_limit·P(margin_k) + w_manip·(1 − μ_k/μ_max,k)² + w_rate·(Δδ/step)²
 *          + w_motion·|Δq|² + w_sing·S(σ_min(J))
 *   with margin = the smallest distance of a revolute joint to its limit
 *   (P(m) = (max(0, m_safe − m)/m_safe)², m_safe = 0.5 rad), μ = |det J|
 *   (the 6×6 Jacobian, m³) relative to the best state at that check point.
 *   The DP runs once per arm branch of the start pose (the IK from q_seed and
 *   from 48 fixed Halton seeds over the joint ranges, up to 8 distinct
 *   solutions), the cheapest complete path kept.
 *   A state is the IK solution warm-started from its predecessor's (the
 *   same arm branch), so the path is continuous; a transition is allowed
 *   only between neighbouring δ (|Δδ| <= max_ddelta steps) whose joints
 *   move no faster than vel_frac·vel_max at the programmed speed (Δq_j <=
 *   vel_frac·vel_max_j·ds/v) and no more than jump_rad per check point (a
 *   larger step is a branch jump, not a motion).
 *   The chosen δ_k is smoothed (a binomial filter over ~smooth_m), and
 *   ψ_k = ψ_ref,k + δ_k are the B-spline's control points (the curve is the
 *   smoothed path itself, not an interpolant). A last pass solves the IK
 *   along the final profile (as the controller will) and measures what is
 *   reported: the spin range, the smallest limit margin and manipulability,
 *   the largest joint speed / vel_max.
 *
 * Interface: narrow on purpose (a robot, a traced seam, the torch angles,
 * the length and speed), so the job planner (host/plan.h) can call it.
 * Cost: branches × stages × states × (one warm IK, ≤ ik_iter iterations):
 * measured 0.1–0.6 s for the 0.3–0.6 m seams of the tests (8 branches). Memory: stages ×
 * states × 36 bytes. Host only (malloc).
 *
 * WT_SPINPLAN_DEBUG=1 in the environment: per branch and check point the
 * number of reachable states, and the result, on stderr.
 *
 * Errors: -1 with one line in err: no 6-axis pose task, a check point
 * where no spin is reachable ("no spin reaches the seam at s = ... m"), no
 * continuous path within the joint speeds ("... from s = A to s = B").
 */
#ifndef WT_HOST_SPINPLAN_H
#define WT_HOST_SPINPLAN_H

#include <stddef.h>

#include "wt_ik.h"
#include "wt_robot.h"
#include "wt_seam.h"
#include "wt_torch.h"
#include "wt_torch_spin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double ds_m;         /* check-point spacing, default 0.005 */
    double step_rad;     /* spin grid step, default 7.5° (48 states) */
    int max_ddelta;      /* neighbouring states per check point, default 1 */
    double w_limit, w_manip, w_rate, w_motion; /* cost weights, defaults 10, 1, 0.2, 1 */
    double w_sing;       /* weight of w_sing·(max(0, 0.06 − σ_min(J))/0.06)², default 50: away from
                            where the control law damps (σ_min < 0.02, wt_law.h) */
    double vel_frac;     /* joint speed bound / vel_max, default 0.8 */
    double jump_rad;     /* largest joint step between check points, default 0.3 rad */
    double smooth_m;     /* smoothing length of the chosen path, default 0.03 m */
    int ik_iter;         /* IK iterations per state, default 40 */
} wt_spinplan_cfg;

void wt_spinplan_default_cfg(wt_spinplan_cfg *c);

typedef struct {
    float *ctrl_rad;     /* the profile's control points (malloc: the caller frees), n of them */
    unsigned n;
    double ds_m;         /* knot spacing */
    double spin_min_rad, spin_max_rad;   /* range of ψ(s) along the profile */
    double min_limit_margin_rad;         /* smallest revolute joint distance to a limit */
    double min_manipulability;           /* smallest |det J| (m³) */
    double min_sigma;                    /* smallest σ_min(J) (mixed units: m/rad and 1) */
    double max_speed_frac;               /* largest |q̇_j|/vel_max_j at the programmed speed */
    int stages, states;                  /* the DP's size */
    float q_start[WT_MAX_JOINTS];        /* the joints at s = 0 on the chosen path (its arm branch) */
} wt_spinplan_result;

/* Plan the spin for a robot (task_dim 6) along a traced seam with the torch
 * angles, over [0, length_m] at travel speed v_m_s, from q_seed (NULL:
 * home) for the first check point. 0, or -1 with err. */
int wt_spinplan_run(const wt_robot *r, const wt_seam_f32 *seam, const wt_torch_cfg_f32 *torch, double length_m,
                    double v_m_s, const float *q_seed, const wt_spinplan_cfg *cfg, wt_spinplan_result *res,
                    char *err, size_t errlen);

/* A given profile sp (spin=DEG: a constant turn): the arm branch of the
 * start pose (as wt_spinplan_run finds them) from which the IK follows the
 * whole seam with the largest smallest limit margin; res gets the measured
 * numbers and q_start (no control points: ctrl_rad NULL). 0, or -1 with
 * the reason of the last branch tried. */
int wt_spinplan_given(const wt_robot *r, const wt_seam_f32 *seam, const wt_torch_cfg_f32 *torch,
                      const wt_spin_profile_f32 *sp, double length_m, double v_m_s, const float *q_seed,
                      wt_spinplan_result *res, char *err, size_t errlen);

/* Joint-limit margin (rad, revolute joints; +inf with none) and |det J| of
 * the 6×6 Jacobian at q (0 for other task sizes). */
double wt_spinplan_margin(const wt_robot *r, const double q[]);
double wt_spinplan_manip(const wt_robot *r, const double q[]);
double wt_spinplan_sigma_min(const wt_robot *r, const double q[]);

void wt_spinplan_free(wt_spinplan_result *res);

/* One pose with the spin free (`weldtrack ik --pose … --spin free`): the
 * target T turned about its own z by ψ ∈ {0°, 5°, …, 355°}, each solved
 * with cfg from q0; the reachable ψ with the lowest stage cost (the limit
 * and manipulability terms above, relative to the best |det J| found).
 * *psi_rad and T_out get the choice. 0, or -1 when no ψ is reachable. Cost:
 * 72 solves. */
int wt_spinplan_pose(const wt_robot *r, const wt_ik_config *cfg, const float T[16], const float q0[],
                     double *psi_rad, float T_out[16]);

#ifdef __cplusplus
}
#endif
#endif
