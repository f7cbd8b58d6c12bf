/*
 * wt_ctl_int.h — the controller's private interface between its files
 * (not for users of the controller: they use wt_ctl.h).
 *
 *   wt_ctl.c        the public API, the cycle's stages (wt_ctl_step)
 *   wt_ctl_trans.c  state transitions (fault, abort, quick stop, end of a
 *                   motion) and the joint-space moves
 *   wt_ctl_start.c  commands and START (the job's start pose, the approach)
 *   wt_ctl_phase.c  the phases of the seam weld and the motion stage (the
 *                   phase table, the tracking law, the telemetry's setpoint)
 *   wt_ctl_force.c  force mode (contact tracking): the edge, the contact
 *                   phase, the force-controlled weld
 *   wt_ctl_sup.c    supervision: following-error limits, encoder plausibility
 *
 * Adding a phase (touch sensing, arc sequencing, ...):
 *   1. a value in wt_ctl_phase (wt_ctl.h), before WT_PH_COUNT, and its name
 *      in wt_ctl_phase_str;
 *   2. a phase function `void wt_ctl_ph_NAME(wt_ctl *c, wt_ctl_sp *sp)` in a
 *      file of its own (or next to its relatives), declared below: it fills
 *      sp with the reference of this cycle and says which law tracks it
 *      (sp->law), whether the arc may be on (sp->arc) and the set speed; it
 *      makes the phase's transitions with the functions below (set_phase,
 *      abort, end_motion, ...). A phase that runs a law of its own (force
 *      mode) writes c->out.u_V and c->qdd_cmd itself and sets
 *      sp->law = WT_SP_OWN;
 *   3. one row in the phase table (wt_ctl_phase.c): the function for the
 *      position-controlled job and, if it differs, for force mode.
 * The supervision (limits, following error, watchdogs, encoder check), the
 * outputs and the status are the cycle's business, not the phase's: the
 * following error is checked on whatever reference the phase returned
 * (joint-space limits for WT_SP_JOINT, Cartesian for WT_SP_CART).
 */
#ifndef WT_CTL_INT_H
#define WT_CTL_INT_H

#include "wt_ctl.h"

/* Which law tracks a phase's reference this cycle. */
typedef enum {
    WT_SP_JOINT = 0, /* sp->ref.q/qd/qdd, the joint-space law */
    WT_SP_CART,      /* sp->ref.cart, the Cartesian law */
    WT_SP_OWN,       /* the phase computed the outputs itself (force mode) */
    WT_SP_ENDED      /* the phase ended the motion (a rest state): no law */
} wt_ctl_sp_law;

/* What a phase hands to the motion stage. */
typedef struct {
    wt_law_ref ref;
    wt_ctl_sp_law law;
    uint8_t arc;           /* the arc may be on (only in TRACKING) */
    float speed_set_m_s;
    wt_status own_status;  /* WT_SP_OWN: the phase's law status */
} wt_ctl_sp;

typedef void (*wt_ctl_phase_fn)(wt_ctl *c, wt_ctl_sp *sp);

/* ---------------------------------------------------------------- transitions (wt_ctl_trans.c) */
void wt_ctl_set_reason(wt_ctl *c, wt_ctl_reason r, int joint, float value);
void wt_ctl_set_phase(wt_ctl *c, wt_ctl_phase p);
/* The arm is under control (brakes released): TRACKING, STOPPING, QUICK_STOP. */
static inline int wt_ctl_moving(const wt_ctl *c)
{
    return c->state == WT_CTL_TRACKING || c->state == WT_CTL_STOPPING || c->state == WT_CTL_QUICK_STOP;
}
/* A fault: latches FAULT; a moving arm whose sensors can be trusted is first
 * brought to rest in QUICK_STOP. */
void wt_ctl_fault(wt_ctl *c, wt_ctl_reason r, int joint, float value, int sensors_ok);
/* TRACKING -> STOPPING: along the seam while on it, else in joint space. */
void wt_ctl_abort(wt_ctl *c, wt_ctl_reason r, int joint, float value);
void wt_ctl_enter_quick_stop(wt_ctl *c, int for_fault);
/* A joint-space stop from the current desired state (bumpless). */
void wt_ctl_stop_in_joint_space(wt_ctl *c);
/* Hold the final reference until at rest (or settle_s), then `rest`.
 * Returns 1 when the motion has ended. */
int wt_ctl_end_motion(wt_ctl *c, float t_done_s, wt_ctl_state_id rest);
void wt_ctl_go_rest_state(wt_ctl *c, wt_ctl_state_id s);
void wt_ctl_zero_outputs(wt_ctl *c);

/* Joint moves: a quintic from (q0, v0, a0) to (q1, 0, 0) per joint. */
void wt_ctl_jmove_plan(wt_ctl_jmove *m, int n, float t0, float T, const float q0[], const float v0[],
                       const float a0[], const float q1[]);
void wt_ctl_jmove_eval(const wt_ctl_jmove *m, int n, float t, float q[], float qd[], float qdd[]);
/* A rest-to-rest move's duration within the approach's speed and
 * acceleration fractions. */
float wt_ctl_approach_time(const wt_ctl *c, const float q0[], const float q1[]);

/* ---------------------------------------------------------------- commands (wt_ctl_start.c) */
void wt_ctl_handle_command(wt_ctl *c, const hal_command *cmd);

/* ---------------------------------------------------------------- phases (wt_ctl_phase.c) */
/* The motion stage: the current phase's setpoint, the law, the telemetry's
 * setpoint fields, the tracking-error abort. Only in a moving state. */
void wt_ctl_run_motion(wt_ctl *c);
/* The torch pose at arc length s at rest (and the seam point). */
wt_status wt_ctl_seam_pose(const wt_job *job, float s, wt_torch_target_f32 *tg, wt_seam_point_f32 *pt);
/* Cartesian reference from a torch target. */
void wt_ctl_cart_ref_from(const wt_torch_target_f32 *tg, wt_law_ref *ref);
/* End of the seam: arc off, hold the end pose (ARC_END). */
void wt_ctl_enter_arc_end(wt_ctl *c);

void wt_ctl_ph_approach(wt_ctl *c, wt_ctl_sp *sp);
void wt_ctl_ph_arc_start(wt_ctl *c, wt_ctl_sp *sp);
void wt_ctl_ph_weld(wt_ctl *c, wt_ctl_sp *sp);
void wt_ctl_ph_arc_end(wt_ctl *c, wt_ctl_sp *sp);
void wt_ctl_ph_stop(wt_ctl *c, wt_ctl_sp *sp);

/* ---------------------------------------------------------------- supervision (wt_ctl_sup.c) */
/* The per-joint limits and the encoder check's constants (at init). */
void wt_ctl_sup_init(wt_ctl *c);
/* Clear the encoder check's sums (at enable). */
void wt_ctl_enc_reset(wt_ctl *c);
/* A valid new sample (qm decoded): its motion against the motors' back-EMF. */
void wt_ctl_enc_check(wt_ctl *c, const hal_sensors *s, const float qm[]);
/* This cycle's following error (e_joint = q* − q̂ for a joint-space law) against
 * the limits: abort in TRACKING, escalate in the stops. */
void wt_ctl_follow_check(wt_ctl *c, wt_ctl_sp_law law, const float e_joint[]);

/* ---------------------------------------------------------------- force mode (wt_ctl_force.c) */
/* The edge's implicit curve at a world point (x, y): f, ∇f, and the Hessian
 * (xx, xy, yy), world axes. */
wt_status wt_ctl_edge_eval(const wt_seam_f32 *sm, float x_m, float y_m, float *f, float g[2], float H[3]);
/* START in force mode: the standoff pose Tstart (from the seam's start
 * pose, moved out along the edge normal) and the clearance pose Tc. */
wt_status wt_ctl_force_start_poses(const wt_job *job, const wt_seam_point_f32 *pt, float Tstart[16],
                                   float Tc[16]);
/* START in force mode: the contact law's config and state (needs a force
 * sensor). WT_E_ARG when force mode cannot run. */
wt_status wt_ctl_force_start(wt_ctl *c, const wt_job *job);
void wt_ctl_ph_contact(wt_ctl *c, wt_ctl_sp *sp);
void wt_ctl_ph_force_weld(wt_ctl *c, wt_ctl_sp *sp);

#endif
