/* wt_law.c — see wt_law.h. The arithmetic is in wt_law_impl.inc. */
#include "wt_real_f32.h"
#include "wt_law_impl.inc"

#include <stddef.h>

#include "wt_law.h"

#define WT_LAW_MAGIC 0x57435431u /* "WCT1" */

static int finite_n(const float *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int track_ok(const wt_track_cfg *c)
{
    return c && isfinite(c->lambda1_per_s) && isfinite(c->lambda2_per_s) && isfinite(c->sigma_damp) &&
           isfinite(c->damp_max) && c->lambda1_per_s > 0.0f && c->lambda2_per_s > 0.0f &&
           c->sigma_damp > 0.0f && c->damp_max > 0.0f;
}

static int rows_ok(int n, int m, const uint8_t rows[])
{
    if (n < 1 || n > WT_MAX_JOINTS || m < 1 || m > 6 || !rows) return 0;
    for (int k = 0; k < m; ++k) {
        if (rows[k] > 5) return 0;
        for (int l = 0; l < k; ++l)
            if (rows[l] == rows[k]) return 0;
    }
    return 1;
}

wt_status wt_track_cart_f32(const wt_track_cfg *c, int n, int task_dim, const uint8_t task_rows[],
                            const float T[16], const float J[], const float jdqd[6], const float qd[],
                            const wt_cart_ref *ref, float qdd_cmd[], wt_track_info *info)
{
    if (!track_ok(c) || !rows_ok(n, task_dim, task_rows) || !T || !J || !jdqd || !qd || !ref || !qdd_cmd)
        return WT_E_ARG;
    if (!finite_n(T, 16) || !finite_n(J, 6 * n) || !finite_n(jdqd, 6) || !finite_n(qd, n) ||
        !finite_n(ref->p_m, 3) || !finite_n(ref->R, 9) || !finite_n(ref->v_m_s, 3) ||
        !finite_n(ref->w_rad_s, 3) || !finite_n(ref->a_m_s2, 3) || !finite_n(ref->wd_rad_s2, 3))
        return WT_E_NONFINITE;
    const float v6[6] = { ref->v_m_s[0], ref->v_m_s[1], ref->v_m_s[2],
                          ref->w_rad_s[0], ref->w_rad_s[1], ref->w_rad_s[2] };
    const float a6[6] = { ref->a_m_s2[0], ref->a_m_s2[1], ref->a_m_s2[2],
                          ref->wd_rad_s2[0], ref->wd_rad_s2[1], ref->wd_rad_s2[2] };
    float e[6], ed[6], sigma, damp, qdd[WT_MAX_JOINTS];
    const wt_status st = ctrl_track_cart_f32(c->lambda1_per_s, c->lambda2_per_s, c->sigma_damp, c->damp_max,
                                             n, task_dim, task_rows, T, J, jdqd, qd, ref->p_m, ref->R, v6,
                                             a6, qdd, e, ed, &sigma, &damp);
    if (st != WT_OK) return st;
    for (int i = 0; i < n; ++i) qdd_cmd[i] = qdd[i];
    if (info) {
        for (int r = 0; r < 6; ++r) {
            info->e[r] = e[r];
            info->ed[r] = ed[r];
        }
        info->sigma_min = sigma;
        info->damping = damp;
    }
    return WT_OK;
}

wt_status wt_track_joint_f32(const wt_track_cfg *c, int n, const float q[], const float qd[],
                             const float q_ref[], const float qd_ref[], const float qdd_ref[],
                             float qdd_cmd[])
{
    if (!track_ok(c) || n < 1 || n > WT_MAX_JOINTS || !q || !qd || !q_ref || !qd_ref || !qdd_ref || !qdd_cmd)
        return WT_E_ARG;
    if (!finite_n(q, n) || !finite_n(qd, n) || !finite_n(q_ref, n) || !finite_n(qd_ref, n) ||
        !finite_n(qdd_ref, n))
        return WT_E_NONFINITE;
    ctrl_track_joint_f32(c->lambda1_per_s, c->lambda2_per_s, n, q, qd, q_ref, qd_ref, qdd_ref, qdd_cmd);
    return WT_OK;
}

wt_status wt_computed_torque_f32(const wt_dyn_model_f32 *m, const wt_dyn_ws_f32 *ws,
                                 const float qdd_cmd[], float tau[])
{
    if (!qdd_cmd) return WT_E_ARG;
    return wt_dyn_inverse_f32(m, ws, qdd_cmd, WT_DYN_VELOCITY | WT_DYN_GRAVITY, tau);
}

void wt_law_params_default(wt_law_params *p)
{
    if (!p) return;
    p->mode = WT_LAW_CARTESIAN;
    p->track.lambda1_per_s = 15.0f;
    p->track.lambda2_per_s = 25.0f;
    p->track.sigma_damp = 0.02f;
    p->track.damp_max = 0.05f;
    p->model_ee = 1u;
    p->qd_band = 0.01f;
    p->delay_periods = 1.0f;
    p->coulomb_ref = 0u;
    p->band_ref_frac = 1e-3f;
    p->dob_per_s = 80.0f;
    p->dob_max_per_s = 100.0f;
    p->fric_learn = 0.5f;
    p->fric_window_s = 0.2f;
    p->fric_max_ratio = 3.0f;
    p->fric_min_rate_frac = 0.002f;
}

wt_status wt_law_cfg_init(wt_law_cfg *c, const wt_robot *r, const wt_law_params *p)
{
    if (!c || !r || !p) return WT_E_ARG;
    c->magic = 0u;
    if (p->mode != WT_LAW_CARTESIAN && p->mode != WT_LAW_JOINT) return WT_E_ARG;
    if (!track_ok(&p->track) || !(p->qd_band >= 0.0f) || !isfinite(p->qd_band)) return WT_E_ARG;
    if (!(p->delay_periods >= 0.0f) || !(p->delay_periods <= 10.0f)) return WT_E_ARG;
    if (p->coulomb_ref && !(p->band_ref_frac > 0.0f && p->band_ref_frac < 1.0f)) return WT_E_ARG;
    if (!(p->dob_per_s >= 0.0f) || !isfinite(p->dob_per_s)) return WT_E_ARG;
    if (p->dob_per_s > 0.0f && (!(p->dob_max_per_s > 0.0f) || !isfinite(p->dob_max_per_s))) return WT_E_ARG;
    if (!(p->fric_learn >= 0.0f && p->fric_learn <= 1.0f)) return WT_E_ARG;
    if (p->fric_learn > 0.0f && (!(p->fric_window_s > 0.0f && p->fric_window_s <= 10.0f) ||
                                 !(p->fric_max_ratio >= 0.0f && p->fric_max_ratio <= 100.0f) ||
                                 !(p->fric_min_rate_frac >= 0.0f && p->fric_min_rate_frac < 1.0f)))
        return WT_E_ARG;
    if (wt_robot_validate(r, NULL) != WT_OK) return WT_E_ARG;
    if (!rows_ok(r->n, r->task_dim, r->task_rows)) return WT_E_ARG;
    const unsigned flags = WT_DYN_ROTOR | (p->model_ee ? WT_DYN_EE : 0u);
    wt_status st = wt_dyn_model_init_f32(&c->model, r, flags);
    if (st != WT_OK) return st;
    for (int i = 0; i < r->n; ++i) {
        st = wt_drive_cfg_from_motor(&r->j[i].motor, p->qd_band, &c->drive[i]);
        if (st != WT_OK) return st;
        c->drive_nc[i] = c->drive[i];
        c->drive_nc[i].coulomb = 0.0f;
        c->band_ref[i] = p->band_ref_frac * r->j[i].qd_max;
        c->dob_max[i] = p->dob_max_per_s * r->j[i].qd_max;
        c->fric_max[i] = p->fric_max_ratio * r->j[i].motor.coulomb;
        c->fric_min_rate[i] = p->fric_min_rate_frac * r->j[i].qd_max;
    }
    c->p = *p;
    c->n = r->n;
    c->task_dim = r->task_dim;
    for (int k = 0; k < 6; ++k) c->task_rows[k] = r->task_rows[k];
    c->magic = WT_LAW_MAGIC;
    return WT_OK;
}

void wt_law_state_init(wt_law_state *s)
{
    if (!s) return;
    s->steps = s->faults = s->damped_steps = 0u;
    for (int i = 0; i < WT_MAX_JOINTS; ++i) {
        s->sat_steps[i] = 0u;
        s->sat_time_s[i] = 0.0f;
        s->qdd_prev[i] = 0.0f;
    }
    wt_law_dob_reset(s);
    s->dob_T = 0.0f;
    s->last = WT_OK;
}

void wt_law_dob_reset(wt_law_state *s)
{
    if (!s) return;
    for (int i = 0; i < WT_MAX_JOINTS; ++i) {
        s->dob_qd[i] = s->dob_d[i] = s->qff_prev[i] = 0.0f;
        s->sat_prev[i] = 0u;
        s->fric_f[i] = s->fric_t[i] = s->fric_tau0[i] = 0.0f;
        s->fric_dir[i] = 0;
        s->fric_pending[i] = s->fric_band[i] = 0u;
    }
    s->dob_live = 0u;
}

/* The disturbance estimate for this step (wt_law.h): δ̂ from the measured
 * rate and the acceleration the last torque was computed for. */
static void dob_step(const wt_law_cfg *c, wt_law_state *s, const float qd[], float dt_s)
{
    const int n = c->n;
    if (!s->dob_live) {
        for (int i = 0; i < n; ++i) {
            s->dob_qd[i] = qd[i];
            s->dob_d[i] = 0.0f;
        }
        s->dob_live = 1u;
        return;
    }
    if (!(fabsf(dt_s - s->dob_T) <= 1e-7f * dt_s)) {
        s->dob_g = 1.0f - expf(-c->p.dob_per_s * dt_s);
        s->dob_T = dt_s;
    }
    ctrl_dob_f32(n, s->dob_g, dt_s, qd, s->qff_prev, s->sat_prev, c->dob_max, s->dob_qd, s->dob_d);
}

/* On any failure: no voltage the law did not compute (every slot, so a
 * caller with a broken config still reads 0 V). */
static wt_status fault(wt_law_state *s, wt_law_out *o, wt_status st)
{
    if (o)
        for (int i = 0; i < WT_MAX_JOINTS; ++i) {
            o->qdd_cmd[i] = o->tau[i] = o->u_V[i] = 0.0f;
            o->saturated[i] = 1u;
        }
    if (s) {
        ++s->faults;
        s->last = st;
    }
    return st;
}

/* σ_j = sat(q̇*_j / band_j) from the reference joint rates: q̇* itself in
 * joint mode, q̇* = J_task⁺ ẋ* (one more damped solve, m×m) in Cartesian
 * mode (wt_law.h, "Friction feed-forward"). */
static wt_status ref_direction(const wt_law_cfg *c, const wt_law_ref *ref, const float J[], float damping,
                               float sg[])
{
    const int n = c->n;
    float qr[WT_MAX_JOINTS];
    if (c->p.mode == WT_LAW_CARTESIAN) {
        float Jt[6 * WT_MAX_JOINTS], vt[6];
        const int m = c->task_dim;
        for (int k = 0; k < m; ++k) {
            const int row = c->task_rows[k];
            vt[k] = row < 3 ? ref->cart.v_m_s[row] : ref->cart.w_rad_s[row - 3];
            for (int i = 0; i < n; ++i) Jt[k * n + i] = J[row * n + i];
        }
        const wt_status st = wt_dls_solve_f32(Jt, m, n, vt, damping, qr);
        if (st != WT_OK) return st;
    } else {
        for (int i = 0; i < n; ++i) qr[i] = ref->qd[i];
    }
    for (int i = 0; i < n; ++i) {
        const float x = qr[i] / c->band_ref[i];
        sg[i] = x > 1.0f ? 1.0f : (x < -1.0f ? -1.0f : x);
    }
    return WT_OK;
}

/* (M̂ δ̂)_j: the observer's estimate as a torque on joint j (one RNEA pass,
 * inertial terms only, on the step's workspace). */
static float dob_torque(const wt_law_cfg *c, const wt_dyn_ws_f32 *ws, const wt_law_state *s, int j, int *ok)
{
    float tau[WT_MAX_JOINTS];
    if (wt_dyn_inverse_f32(&c->model, ws, s->dob_d, 0u, tau) != WT_OK) {
        *ok = 0;
        return 0.0f;
    }
    return tau[j];
}

/* Reversal learning (wt_law.h, "Friction at reversals"), in joint torques:
 * as σ_j enters its band before a reversal, the observer's estimate as a
 * torque on joint j, (M̂ δ̂)_j, is recorded; fric_window_s after σ_j has
 * reached the other side, its change is
 * 2 (f̂_j − Δτc_j) σ_j: the residual Coulomb mismatch of joint j alone
 * (friction is diagonal in joint torques, not in accelerations). A fraction
 * fric_learn of it moves from the observer into f̂_j: δ̂ += M̂⁻¹ e_j Δf̂ σ_j,
 * so the torque commanded is unchanged at that instant. The mass matrix is
 * built (n RNEA passes and a Cholesky solve) only at such a moment. */
static void fric_learn_step(const wt_law_cfg *c, wt_law_state *s, const wt_dyn_ws_f32 *ws, const float qd[],
                            const float sg[], float dt_s)
{
    const int n = c->n;
    for (int i = 0; i < n; ++i) {
        const int8_t dir = sg[i] >= 1.0f ? 1 : (sg[i] <= -1.0f ? -1 : 0);
        int ok = 1;
        if (dir == 0 && s->fric_dir[i] != 0 && !s->fric_band[i] && c->fric_max[i] > 0.0f) {
            /* entering the band: the estimate before the friction turns over
             * (the stick at the reversal itself would show in it) */
            s->fric_tau0[i] = dob_torque(c, ws, s, i, &ok);
            s->fric_band[i] = (uint8_t)ok;
            s->fric_pending[i] = 0u;
        }
        if (dir != 0 && dir == s->fric_dir[i]) s->fric_band[i] = 0u; /* back out the same side */
        if (dir != 0 && dir != s->fric_dir[i]) {
            /* a reversal (or the first direction): start a window */
            const int learn = s->fric_dir[i] != 0 && c->fric_max[i] > 0.0f;
            if (learn && !s->fric_band[i]) s->fric_tau0[i] = dob_torque(c, ws, s, i, &ok); /* the band in one step */
            s->fric_dir[i] = dir;
            s->fric_t[i] = 0.0f;
            s->fric_band[i] = 0u;
            s->fric_pending[i] = (uint8_t)(learn && ok);
            continue;
        }
        if (!s->fric_pending[i]) continue;
        s->fric_t[i] += dt_s;
        if (s->fric_t[i] < c->p.fric_window_s) continue;
        s->fric_pending[i] = 0u;
        /* no clean measurement: back inside the band, or not sliding (a
         * creeping joint may still stick: its torque is no friction level) */
        if (dir == 0 || !(qd[i] * (float)dir >= c->fric_min_rate[i])) continue;
        const float jump = dob_torque(c, ws, s, i, &ok) - s->fric_tau0[i]; /* 2 (f̂ − Δτc) σ */
        if (!ok) continue;
        float f = s->fric_f[i] - c->p.fric_learn * 0.5f * jump * (float)dir;
        if (f > c->fric_max[i]) f = c->fric_max[i];
        if (f < -c->fric_max[i]) f = -c->fric_max[i];
        float M[WT_MAX_JOINTS * WT_MAX_JOINTS], e[WT_MAX_JOINTS], col[WT_MAX_JOINTS], x[WT_MAX_JOINTS];
        for (int k = 0; k < n; ++k) e[k] = 0.0f;
        for (int k = 0; k < n && ok; ++k) {
            e[k] = 1.0f;
            if (wt_dyn_inverse_f32(&c->model, ws, e, 0u, col) != WT_OK) ok = 0;
            e[k] = 0.0f;
            for (int r = 0; r < n; ++r) M[r * n + k] = col[r];
        }
        e[i] = (f - s->fric_f[i]) * (float)dir;
        if (!ok || wt_chol_solve_f32(M, n, e, x) != WT_OK) continue; /* keep f̂ as it was */
        s->fric_f[i] = f;
        for (int k = 0; k < n; ++k) s->dob_d[k] += x[k];
    }
}

/* The disturbance for this step, as a joint acceleration: δ̂ (0 with the
 * observer off); with a friction direction (sg, coulomb_ref) the reversal
 * learning runs too. */
static void disturbance_step(const wt_law_cfg *c, wt_law_state *s, const wt_dyn_ws_f32 *ws, const float qd[],
                             const float sg[], float dt_s, float D[])
{
    const int n = c->n;
    if (!(c->p.dob_per_s > 0.0f)) {
        for (int i = 0; i < n; ++i) D[i] = 0.0f;
        return;
    }
    dob_step(c, s, qd, dt_s);
    if (sg && c->p.fric_learn > 0.0f) fric_learn_step(c, s, ws, qd, sg, dt_s);
    for (int i = 0; i < n; ++i) D[i] = s->dob_d[i];
}

wt_status wt_law_step_f32(const wt_law_cfg *c, wt_law_state *s, const float q[], const float qd[],
                           const wt_law_ref *ref, float dt_s, wt_law_out *o)
{
    if (!c || c->magic != WT_LAW_MAGIC) return fault(s, o, WT_E_ARG);
    const int n = c->n;
    if (!s || !q || !qd || !ref || !o || !isfinite(dt_s) || !(dt_s > 0.0f)) return fault(s, o, WT_E_ARG);
    ++s->steps;
    wt_dyn_ws_f32 ws;
    wt_status st = wt_dyn_prepare_f32(&c->model, q, qd, &ws);
    if (st != WT_OK) return fault(s, o, st);
    float T[16], J[6 * WT_MAX_JOINTS]; /* Cartesian mode: also used by the friction feed-forward */
    if (c->p.mode == WT_LAW_CARTESIAN) {
        float jdqd[6];
        st = wt_dyn_tcp_f32(&c->model, &ws, T, J, jdqd);
        if (st == WT_OK)
            st = wt_track_cart_f32(&c->p.track, n, c->task_dim, c->task_rows, T, J, jdqd, qd, &ref->cart,
                                   o->qdd_cmd, &o->info);
        if (st != WT_OK) return fault(s, o, st);
        if (o->info.damping > 0.0f) ++s->damped_steps;
    } else {
        st = wt_track_joint_f32(&c->p.track, n, q, qd, ref->q, ref->qd, ref->qdd, o->qdd_cmd);
        if (st != WT_OK) return fault(s, o, st);
        for (int r = 0; r < 6; ++r) o->info.e[r] = o->info.ed[r] = 0.0f;
        for (int i = 0; i < n; ++i) {
            o->info.e[i] = ref->q[i] - q[i];
            o->info.ed[i] = ref->qd[i] - qd[i];
        }
        o->info.sigma_min = o->info.damping = 0.0f;
    }
    /* Friction direction: the Coulomb feed-forward's sign from the reference rate */
    float sg[WT_MAX_JOINTS];
    if (c->p.coulomb_ref) {
        st = ref_direction(c, ref, J, o->info.damping, sg);
        if (st != WT_OK) return fault(s, o, st);
    }
    /* Disturbance rejection: the torque is computed for q̈_cmd − D̂, so that
     * the arm, pushed by the disturbance, accelerates at q̈_cmd. */
    float qff[WT_MAX_JOINTS];
    disturbance_step(c, s, &ws, qd, c->p.coulomb_ref ? sg : NULL, dt_s, o->dob_qdd);
    for (int i = 0; i < n; ++i) qff[i] = o->qdd_cmd[i] - o->dob_qdd[i];
    st = wt_computed_torque_f32(&c->model, &ws, qff, o->tau);
    if (st != WT_OK) return fault(s, o, st);
    /* Back-EMF and friction at the joint rate predicted for the middle of the
     * period in which this voltage will act (wt_law.h, "delay"). */
    float qdp[WT_MAX_JOINTS];
    const float dly = c->p.delay_periods * dt_s, half = 0.5f * dt_s;
    for (int i = 0; i < n; ++i) qdp[i] = qd[i] + dly * s->qdd_prev[i] + half * o->qdd_cmd[i];
    const wt_drive_cfg *drive = c->drive;
    float tau_v[WT_MAX_JOINTS];
    const float *tau_for_u = o->tau;
    if (c->p.coulomb_ref) {
        /* Coulomb feed-forward at the reference rate (wt_law.h) */
        for (int i = 0; i < n; ++i) tau_v[i] = o->tau[i] + (c->drive[i].coulomb + s->fric_f[i]) * sg[i];
        drive = c->drive_nc;
        tau_for_u = tau_v;
    }
    st = wt_drive_voltage_f32(drive, n, tau_for_u, qdp, o->u_V, o->saturated);
    for (int i = 0; i < n; ++i) {
        s->qdd_prev[i] = o->qdd_cmd[i];
        s->qff_prev[i] = qff[i];
        s->sat_prev[i] = o->saturated[i];
    }
    if (st != WT_OK) return fault(s, o, st);
    for (int i = 0; i < n; ++i)
        if (o->saturated[i]) {
            ++s->sat_steps[i];
            s->sat_time_s[i] += dt_s;
        }
    s->last = WT_OK;
    return WT_OK;
}
