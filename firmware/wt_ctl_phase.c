/* wt_ctl_phase.c — the phases of a weld, one function each, the phase
 * table and the motion stage of the cycle (wt_ctl_int.h). */
#include <math.h>
#include <string.h>

#include "wt_ctl_int.h"
#include "wt_kin.h"

/* ------------------------------------------------------------ references */

wt_status wt_ctl_seam_pose(const wt_job *job, float s, wt_torch_target_f32 *tg, wt_seam_point_f32 *pt_out)
{
    wt_seam_point_f32 pt;
    wt_status st = wt_seam_eval_f32(job->seam, s, &pt);
    if (st != WT_OK) return st;
    if (pt_out) *pt_out = pt;
    st = wt_torch_target_at_f32(&pt, &job->torch, 0.0f, 0.0f, NULL, tg);
    return st != WT_OK ? st : wt_torch_spin_apply_f32(&job->spin, s, 0.0f, 0.0f, tg, NULL);
}

void wt_ctl_cart_ref_from(const wt_torch_target_f32 *tg, wt_law_ref *ref)
{
    wt_cart_ref_set(&ref->cart, tg->T, tg->v, tg->a, tg->w, tg->dw);
}

/* The seam target at travel state (s, ṡ, s̈), weld time t_w. */
static wt_status seam_target(wt_ctl *c, float t_w, float s, float sd, float sdd, wt_torch_target_f32 *tg)
{
    wt_seam_point_f32 pt;
    wt_status st = wt_seam_eval_f32(c->job.seam, s, &pt);
    if (st != WT_OK) return st;
    wt_weave_offset_f32 off;
    const wt_weave_offset_f32 *w = NULL;
    if (c->job.weave.shape != WT_WEAVE_NONE) {
        st = wt_weave_eval_f32(&c->job.weave, t_w, s, sd, sdd, c->travel.length_m, &off);
        if (st != WT_OK) return st;
        w = &off;
    }
    st = wt_torch_target_at_f32(&pt, &c->job.torch, sd, sdd, w, tg);
    return st != WT_OK ? st : wt_torch_spin_apply_f32(&c->job.spin, s, sd, sdd, tg, NULL); /* the planned spin */
}

/* The travel state (s, ṡ, s̈) at weld time t_w becomes the controller's,
 * and its torch target. */
static wt_status travel_target(wt_ctl *c, float t_w, const wt_travel_state_f32 *ts, wt_ctl_sp *sp,
                               wt_torch_target_f32 *tg)
{
    c->s_m = ts->s_m;
    c->sd_m_s = ts->sd_m_s;
    c->sdd_m_s2 = ts->sdd_m_s2;
    sp->speed_set_m_s = ts->sd_m_s;
    return seam_target(c, t_w, ts->s_m, ts->sd_m_s, ts->sdd_m_s2, tg);
}

/* The joint move of this cycle as the reference. */
static void jmove_ref(const wt_ctl *c, wt_ctl_sp *sp)
{
    wt_ctl_jmove_eval(&c->jmove, c->robot->n, c->t_s, sp->ref.q, sp->ref.qd, sp->ref.qdd);
    sp->law = WT_SP_JOINT;
}

/* IK along the seam: the paper's predictor (corrected eq. 19) then a bounded
 * solve; limit and failure checks. The path is restarted from the last
 * solution when a point fails (the predictor needs two good points). */
static void track_ik(wt_ctl *c, const float T[16])
{
    wt_ik_result res;
    float q_pred[WT_MAX_JOINTS];
    if (c->st.cycles % c->cfg.ik_every != 0) {
        c->st.ik_iter_last = 0;
        return;
    }
    const float dt = c->cfg.period_s * (float)c->cfg.ik_every;
    wt_status st = wt_ik_path_step(&c->ikp, c->robot, &c->ik_track, dt, T, q_pred, &res, NULL, 0);
    if (st == WT_E_ARG || st == WT_E_NONFINITE || st == WT_E_RANGE) { /* res not written */
        ++c->st.ik_fail;
        c->st.ik_iter_last = 0;
        wt_ctl_abort(c, WT_R_IK, -1, (float)st);
        return;
    }
    c->st.ik_iter_last = res.iterations;
    if (res.iterations > c->st.ik_iter_max) c->st.ik_iter_max = res.iterations;
    memcpy(c->q_ik, res.q, sizeof c->q_ik);
    if (st == WT_OK) return;
    /* not converged within the cycle's cap: keep the best point as the new
     * path start, so the predictor does not extrapolate from stale points */
    wt_ik_path_start(&c->ikp, c->robot->n, res.q);
    if (st == WT_E_MAXITER) return;
    ++c->st.ik_fail;
    if (res.err_pos_m < 0.25f * c->cfg.err_abort_m) return; /* a stall well inside the tolerance */
    if (st == WT_E_LIMIT) {
        int jl = -1;
        for (int j = 0; j < c->robot->n; ++j)
            if (res.at_limit & (1u << j)) jl = j;
        /* the seam goes on beyond the limit: a stop along it would follow it
         * there, so the stop is in joint space (at the approach's
         * deceleration, from where the arm is going) */
        wt_ctl_set_reason(c, WT_R_LIMIT_AHEAD, jl, res.err_pos_m);
        c->state = WT_CTL_STOPPING;
        wt_ctl_stop_in_joint_space(c);
    } else {
        wt_ctl_abort(c, WT_R_IK, -1, (float)st);
    }
}

/* End of the seam: the arc goes off, the end pose is held (computed once,
 * here): the last seam pose at rest, or in force mode (or if the seam
 * cannot be evaluated) the joints where they are. */
void wt_ctl_enter_arc_end(wt_ctl *c)
{
    c->end_hold_joint = (uint8_t)c->job.force_mode;
    if (!c->job.force_mode && seam_target(c, c->t_s - c->t_weld_s, c->s_m, 0.0f, 0.0f, &c->end_tg) != WT_OK)
        c->end_hold_joint = 1;
    if (c->end_hold_joint) memcpy(c->q_hold, c->q, sizeof c->q_hold);
    wt_ctl_set_phase(c, WT_PH_ARC_END);
}

/* ---------------------------------------------------------------- phases */

/* APPROACH: the joint-space quintic (legs) to the start pose; then the
 * start-pose settle (ARC_START) or, in force mode, CONTACT. */
void wt_ctl_ph_approach(wt_ctl *c, wt_ctl_sp *sp)
{
    const int n = c->robot->n;
    jmove_ref(c, sp);
    if (c->t_s - c->jmove.t0_s < c->jmove.T_s) return;
    if (c->approach_legs > 1) {
        --c->approach_legs;
        wt_ctl_jmove_plan(&c->jmove, n, c->t_s, wt_ctl_approach_time(c, sp->ref.q, c->q_next), sp->ref.q, NULL,
                          NULL, c->q_next);
        return;
    }
    memcpy(c->q_hold, sp->ref.q, sizeof c->q_hold);
    if (c->job.force_mode) {
        wt_ctl_set_phase(c, WT_PH_CONTACT);
    } else {
        wt_ctl_set_phase(c, WT_PH_ARC_START);
        c->t_settled_s = -1.0f;
        c->t_weld_s = c->t_s; /* a stop from here plans on this clock */
    }
}

/* ARC_START: hold the start pose; arc on once the torch has settled there,
 * then the dwell, then the weld. */
void wt_ctl_ph_arc_start(wt_ctl *c, wt_ctl_sp *sp)
{
    wt_ctl_cart_ref_from(&c->start_tg, &sp->ref);
    sp->law = WT_SP_CART;
    if (c->t_settled_s < 0.0f) {
        /* the errors are those of the previous cycle: it must have been
         * a Cartesian cycle of this phase (the first one ran the
         * approach's joint law, which reports no orientation error) */
        const int ok = c->phase_cycles >= 2 && c->st.err_pos_m <= c->cfg.start_tol_m &&
                       (c->robot->task_dim != 6 || c->st.err_rot_rad <= c->cfg.start_tol_rad);
        if (ok) c->t_settled_s = c->t_s;
        else if (c->t_s - c->t_phase_s > c->cfg.settle_timeout_s)
            wt_ctl_abort(c, WT_R_NOT_SETTLED, -1, c->st.err_pos_m);
    }
    if (c->t_settled_s >= 0.0f) {
        sp->arc = 1;
        if (c->t_s - c->t_settled_s >= c->cfg.arc_start_s) {
            wt_ctl_set_phase(c, WT_PH_WELD);
            c->t_weld_s = c->t_s;
        }
    }
}

/* WELD: along the seam — the time law, the seam point, the weave, the
 * torch; the IK for the limit-ahead check; the end of the seam. */
void wt_ctl_ph_weld(wt_ctl *c, wt_ctl_sp *sp)
{
    sp->arc = 1;
    wt_travel_state_f32 ts;
    const float tw = c->t_s - c->t_weld_s;
    wt_travel_eval_f32(&c->travel, tw, &ts);
    wt_torch_target_f32 tg;
    const wt_status st = travel_target(c, tw, &ts, sp, &tg);
    if (st != WT_OK) {
        /* no seam reference: stop in joint space from here */
        wt_ctl_set_reason(c, WT_R_IK, -1, (float)st);
        c->state = WT_CTL_STOPPING;
        wt_ctl_stop_in_joint_space(c);
        jmove_ref(c, sp);
        return;
    }
    wt_ctl_cart_ref_from(&tg, &sp->ref);
    sp->law = WT_SP_CART;
    track_ik(c, tg.T);
    if (ts.done && c->state == WT_CTL_TRACKING) wt_ctl_enter_arc_end(c);
}

/* ARC_END: hold the end — the last seam pose (computed once, on entry), or
 * in force mode the joint pose where the weld ended — for the dwell, then
 * READY once at rest. */
void wt_ctl_ph_arc_end(wt_ctl *c, wt_ctl_sp *sp)
{
    if (c->end_hold_joint) {
        sp->law = WT_SP_JOINT;
        for (int j = 0; j < c->robot->n; ++j) sp->ref.q[j] = c->q_hold[j];
    } else {
        wt_ctl_cart_ref_from(&c->end_tg, &sp->ref);
        sp->law = WT_SP_CART;
    }
    if (c->t_s - c->t_phase_s >= c->cfg.arc_end_s && wt_ctl_end_motion(c, c->t_phase_s + c->cfg.arc_end_s, WT_CTL_READY))
        sp->law = WT_SP_ENDED;
}

/* STOP (STOPPING, QUICK_STOP): along the seam (the travel's stop profile),
 * or the joint-space quintic to rest; then the rest state once at rest. */
void wt_ctl_ph_stop(wt_ctl *c, wt_ctl_sp *sp)
{
    if (c->stop_on_seam) {
        wt_travel_state_f32 ts;
        const float tw = c->t_s - c->t_weld_s;
        wt_travel_stop_eval_f32(&c->stop, tw, &ts);
        wt_torch_target_f32 tg;
        if (travel_target(c, tw, &ts, sp, &tg) != WT_OK) {
            /* cannot follow the seam any more: stop in joint space */
            wt_ctl_stop_in_joint_space(c);
            jmove_ref(c, sp);
            return;
        }
        wt_ctl_cart_ref_from(&tg, &sp->ref);
        sp->law = WT_SP_CART;
        const float t_end = c->t_weld_s + c->stop.t0_s + c->stop.duration_s;
        if ((ts.done || c->t_s >= t_end) && wt_ctl_end_motion(c, t_end, WT_CTL_READY)) sp->law = WT_SP_ENDED;
        return;
    }
    jmove_ref(c, sp);
    const float t_end = c->jmove.t0_s + c->jmove.T_s;
    const wt_ctl_state_id rest = c->fault_after_stop && c->state == WT_CTL_QUICK_STOP ? WT_CTL_FAULT : WT_CTL_READY;
    if (c->t_s >= t_end && wt_ctl_end_motion(c, t_end, rest)) sp->law = WT_SP_ENDED;
}

/* The phase table: one row per phase — the function of a position-
 * controlled job, and the one of a force-mode job (NULL: not entered). */
static const struct {
    wt_ctl_phase_fn run, run_force;
} PHASES[WT_PH_COUNT] = {
    [WT_PH_IDLE] = { NULL, NULL },
    [WT_PH_APPROACH] = { wt_ctl_ph_approach, wt_ctl_ph_approach },
    [WT_PH_CONTACT] = { NULL, wt_ctl_ph_contact },
    [WT_PH_ARC_START] = { wt_ctl_ph_arc_start, NULL },
    [WT_PH_WELD] = { wt_ctl_ph_weld, wt_ctl_ph_force_weld },
    [WT_PH_ARC_END] = { wt_ctl_ph_arc_end, wt_ctl_ph_arc_end },
    [WT_PH_STOP] = { wt_ctl_ph_stop, wt_ctl_ph_stop },
};

/* ------------------------------------------------------------ the motion stage */

/* The tracking law on the phase's reference; the status's errors and the
 * telemetry's setpoint. */
static wt_status track(wt_ctl *c, const wt_ctl_sp *sp, float e_joint[])
{
    const wt_robot *r = c->robot;
    const int n = r->n;
    const int cart = sp->law == WT_SP_CART;
    wt_law_out lo;
    const wt_status ls = wt_law_step_f32(cart ? &c->law_cart : &c->law_joint, &c->law_state, c->q, c->qd, &sp->ref,
                                         c->cfg.period_s, &lo);
    if (ls != WT_OK) return ls;
    for (int j = 0; j < n; ++j) {
        c->out.u_V[j] = lo.u_V[j];
        c->st.sat_now |= (uint8_t)(lo.saturated[j] ? 1u << j : 0u);
        c->qdd_cmd[j] = lo.qdd_cmd[j];
        e_joint[j] = lo.info.e[j]; /* joint mode: q* − q̂ */
    }
    if (cart) {
        const wt_law_ref *ref = &sp->ref;
        float ep = 0.0f, er = 0.0f, v2 = 0.0f;
        for (int k = 0; k < 3; ++k) {
            const float e = lo.info.e[k], erk = lo.info.e[k + 3];
            c->st.err_pos_vec_m[k] = -e;
            c->st.err_rot_vec_rad[k] = -erk;
            c->tm.p_des_m[k] = ref->cart.p_m[k];
            for (int l = 0; l < 3; ++l) c->tm.R_des[3 * k + l] = ref->cart.R[3 * k + l];
            c->tm.p_m[k] = ref->cart.p_m[k] - e;
            c->tm.v_des_m_s[k] = ref->cart.v_m_s[k];
            c->tm.v_m_s[k] = ref->cart.v_m_s[k] - lo.info.ed[k];
            v2 += c->tm.v_m_s[k] * c->tm.v_m_s[k];
        }
        /* only the tracked rows count as error */
        for (int k = 0; k < r->task_dim; ++k) {
            const int row = r->task_rows[k];
            if (row < 3) ep += lo.info.e[row] * lo.info.e[row];
            else er += lo.info.e[row] * lo.info.e[row];
        }
        c->st.err_pos_m = sqrtf(ep);
        c->st.err_rot_rad = sqrtf(er);
        c->st.speed_m_s = sqrtf(v2);
        c->st.err_axis_rad = c->st.err_spin_rad = 0.0f;
        if (r->task_dim == 6) /* the torch axis (what matters for the weld) and the spin apart */
            wt_torch_axis_spin_err_f32(ref->cart.R, c->st.err_rot_vec_rad, &c->st.err_axis_rad, &c->st.err_spin_rad);
        return WT_OK;
    }
    /* joint-space phases: the TCP from FK of the estimate */
    float Tq[16], Td[16];
    if (wt_fk_f32(r, c->q, Tq) == WT_OK && wt_fk_f32(r, sp->ref.q, Td) == WT_OK) {
        float ep = 0.0f;
        for (int k = 0; k < 3; ++k) {
            c->tm.p_m[k] = Tq[4 * k + 3];
            c->tm.p_des_m[k] = Td[4 * k + 3];
            c->tm.v_des_m_s[k] = 0.0f; /* (the TCP's speed is not tracked in joint phases) */
            for (int l = 0; l < 3; ++l) c->tm.R_des[3 * k + l] = Td[4 * k + l];
            const float e = Tq[4 * k + 3] - Td[4 * k + 3];
            c->st.err_pos_vec_m[k] = e;
            ep += e * e;
        }
        c->st.err_pos_m = sqrtf(ep);
    }
    c->st.err_rot_rad = 0.0f;
    c->st.err_axis_rad = c->st.err_spin_rad = 0.0f;
    c->st.speed_m_s = 0.0f;
    return WT_OK;
}

void wt_ctl_run_motion(wt_ctl *c)
{
    /* the joint reference and the header zeroed (a joint phase may fill only
     * ref.q); ref.cart is written whole by every Cartesian phase
     * (wt_ctl_cart_ref_from) and read by nobody else: not zeroed (a memset of
     * the whole setpoint was ~110 instructions of the M4F cycle) */
    wt_ctl_sp sp;
    for (int j = 0; j < WT_MAX_JOINTS; ++j) sp.ref.q[j] = sp.ref.qd[j] = sp.ref.qdd[j] = 0.0f;
    sp.law = WT_SP_JOINT;
    sp.arc = 0;
    sp.speed_set_m_s = 0.0f;
    sp.own_status = WT_OK;
    c->st.ik_iter_last = 0;
    const wt_ctl_phase_fn fn = c->phase < WT_PH_COUNT ? (c->job.force_mode ? PHASES[c->phase].run_force
                                                                           : PHASES[c->phase].run)
                                                      : NULL;
    if (!fn) return;
    fn(c, &sp);
    if (sp.law == WT_SP_ENDED || !wt_ctl_moving(c)) return; /* the motion ended */
    float e_joint[WT_MAX_JOINTS];
    const wt_status ls = sp.law == WT_SP_OWN ? sp.own_status : track(c, &sp, e_joint);
    if (ls != WT_OK) {
        wt_ctl_fault(c, WT_R_LAW, -1, (float)ls, 0);
        wt_ctl_zero_outputs(c);
        return;
    }
    c->st.speed_set_m_s = sp.speed_set_m_s;
    ++c->phase_cycles;
    c->out.brake = 0;
    c->out.arc_on = (uint8_t)((c->state == WT_CTL_TRACKING) ? sp.arc : 0);
    wt_ctl_follow_check(c, sp.law, e_joint);
}
