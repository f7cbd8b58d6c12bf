/* wt_law.c — see wt_law.h. The arithmetic is in wt_law_impl.inc. */
#include "wt_real_f32.h"
#include "wt_law_impl.inc"

#include <stddef.h>

#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_law.h"

#define WT_LAW_MAGIC 0x57435431u /* "WCT1" */

static int finite_n(const float *v, int n) { return wt_all_finite_f32(v, n); }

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
                                             a6, NULL, NULL, qdd, e, ed, &sigma, &damp);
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

void wt_cart_ref_set(wt_cart_ref *ref, const float T[16], const float v[3], const float a[3], const float w[3],
                     const float dw[3])
{
    for (int k = 0; k < 3; ++k) {
        ref->p_m[k] = T[4 * k + 3];
        ref->v_m_s[k] = v[k];
        ref->a_m_s2[k] = a[k];
        ref->w_rad_s[k] = w[k];
        ref->wd_rad_s2[k] = dw[k];
        for (int l = 0; l < 3; ++l) ref->R[3 * k + l] = T[4 * k + l];
    }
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
    if (wt_dyn_closed_init_f32(&c->closed, r, flags) != WT_OK) c->closed.kind = 0; /* not one of them: the RNEA */
    for (int i = 0; i < r->n; ++i) {
        st = wt_drive_cfg_from_motor(&r->j[i].motor, p->qd_band, &c->drive[i]);
        if (st != WT_OK) return st;
        c->drive_nc[i] = c->drive[i];
        c->drive_nc[i].coulomb = 0.0f;
        c->band_ref[i] = p->band_ref_frac * r->j[i].qd_max;
        c->inv_band_ref[i] = 1.0f / c->band_ref[i];
        c->dob_max[i] = p->dob_max_per_s * r->j[i].qd_max;
        c->fric_max[i] = p->fric_max_ratio * r->j[i].motor.coulomb;
        c->fric_min_rate[i] = p->fric_min_rate_frac * r->j[i].qd_max;
        if (wt_drive_prep_init(&c->drive[i], &c->dprep[i]) != WT_OK ||
            wt_drive_prep_init(&c->drive_nc[i], &c->dprep_nc[i]) != WT_OK)
            return WT_E_ARG;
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
        s->dob_qd[i] = s->dob_d[i] = s->dob_avg[i] = s->dob_aint[i] = s->qff_prev[i] = 0.0f;
        s->sat_prev[i] = s->dob_sat[i] = 0u;
        s->fric_f[i] = s->fric_t[i] = s->fric_tau0[i] = 0.0f;
        s->fric_dir[i] = 0;
        s->fric_pending[i] = s->fric_band[i] = 0u;
    }
    s->dob_live = 0u;
    s->dob_acc_s = s->fric_acc_s = 0.0f;
}

/* The disturbance estimate (wt_law.h): δ̂ from the measured rate and the
 * accelerations the torques were computed for, updated at most every
 * millisecond (at 10 kHz one cycle in ten: ω_d·T stays 0.08 and the cycle
 * only integrates the acceleration meanwhile); between updates δ̂ holds. */
static void dob_step(const wt_law_cfg *c, wt_law_state *s, const float qd[], float dt_s)
{
    const int n = c->n;
    if (!s->dob_live) {
        for (int i = 0; i < n; ++i) {
            s->dob_qd[i] = qd[i];
            s->dob_d[i] = s->dob_avg[i] = s->dob_aint[i] = 0.0f;
            s->dob_sat[i] = 0u;
        }
        s->dob_acc_s = 0.0f;
        s->dob_live = 1u;
        return;
    }
    for (int i = 0; i < n; ++i) { /* the last period: its torque's acceleration, its saturation */
        s->dob_aint[i] += s->qff_prev[i] * dt_s;
        s->dob_sat[i] |= s->sat_prev[i];
    }
    s->dob_acc_s += dt_s;
    if (s->dob_acc_s < 0.999e-3f) return;
    const float T = s->dob_acc_s;
    if (!(fabsf(T - s->dob_T) <= 1e-6f * T)) {
        s->dob_g = 1.0f - expf(-c->p.dob_per_s * T);
        s->dob_avg_g = 1.0f - expf(-0.5f * c->p.dob_per_s * T);
        s->dob_inv_T = 1.0f / T;
        s->dob_T = T;
    }
    ctrl_dob_f32(n, s->dob_g, s->dob_avg_g, s->dob_inv_T, qd, s->dob_aint, s->dob_sat, c->dob_max, s->dob_qd,
                 s->dob_d, s->dob_avg);
    for (int i = 0; i < n; ++i) {
        s->dob_aint[i] = 0.0f;
        s->dob_sat[i] = 0u;
    }
    s->dob_acc_s = 0.0f;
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

static int ref_finite(const wt_law_cfg *c, const wt_law_ref *ref)
{
    if (c->p.mode == WT_LAW_CARTESIAN) {
        const wt_cart_ref *r = &ref->cart;
        return finite_n(r->p_m, 3) && finite_n(r->R, 9) && finite_n(r->v_m_s, 3) && finite_n(r->w_rad_s, 3) &&
               finite_n(r->a_m_s2, 3) && finite_n(r->wd_rad_s2, 3);
    }
    return finite_n(ref->q, c->n) && finite_n(ref->qd, c->n) && finite_n(ref->qdd, c->n);
}

/* The controller's inertia on the step's state: the closed forms' M (small
 * robots), or the RNEA's workspace (inertial terms only). */
typedef struct {
    const float *M;            /* n×n, row-major, or NULL: use ws */
    const wt_dyn_ws_f32 *ws;
} law_inertia;

/* M̂ x. 0, or -1 (the RNEA refused). */
static int inertia_mul(const wt_law_cfg *c, const law_inertia *in, const float x[], float out[])
{
    const int n = c->n;
    if (in->M) {
        for (int i = 0; i < n; ++i) {
            float t = 0.0f;
            for (int j = 0; j < n; ++j) t += in->M[i * n + j] * x[j];
            out[i] = t;
        }
        return 0;
    }
    return wt_dyn_inverse_f32(&c->model, in->ws, x, 0u, out) == WT_OK ? 0 : -1;
}

/* (M̂ δ̂)_j: the observer's estimate (low-passed) as a torque on joint j. */
static float dob_torque(const wt_law_cfg *c, const law_inertia *in, const wt_law_state *s, int j, int *ok)
{
    float tau[WT_MAX_JOINTS];
    if (inertia_mul(c, in, s->dob_avg, tau)) {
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
 * built (n RNEA passes, or the closed forms' M) and solved (Cholesky) only at
 * such a moment. */
static void fric_learn_step(const wt_law_cfg *c, wt_law_state *s, const law_inertia *in, const float qd[],
                            const float sg[], float dt_s)
{
    const int n = c->n;
    for (int i = 0; i < n; ++i) {
        const int8_t dir = sg[i] >= 1.0f ? 1 : (sg[i] <= -1.0f ? -1 : 0);
        if (dir != 0 && dir == s->fric_dir[i] && !s->fric_pending[i]) { /* sliding on: nothing to do */
            s->fric_band[i] = 0u; /* (back out the same side) */
            continue;
        }
        int ok = 1;
        if (dir == 0 && s->fric_dir[i] != 0 && !s->fric_band[i] && c->fric_max[i] > 0.0f) {
            /* entering the band: the estimate before the friction turns over
             * (the stick at the reversal itself would show in it) */
            s->fric_tau0[i] = dob_torque(c, in, s, i, &ok);
            s->fric_band[i] = (uint8_t)ok;
            s->fric_pending[i] = 0u;
        }
        if (dir != 0 && dir == s->fric_dir[i]) s->fric_band[i] = 0u; /* back out the same side */
        if (dir != 0 && dir != s->fric_dir[i]) {
            /* a reversal (or the first direction): start a window */
            const int learn = s->fric_dir[i] != 0 && c->fric_max[i] > 0.0f;
            if (learn && !s->fric_band[i]) s->fric_tau0[i] = dob_torque(c, in, s, i, &ok); /* the band in one step */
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
        const float jump = dob_torque(c, in, s, i, &ok) - s->fric_tau0[i]; /* 2 (f̂ − Δτc) σ */
        if (!ok) continue;
        float f = s->fric_f[i] - c->p.fric_learn * 0.5f * jump * (float)dir;
        if (f > c->fric_max[i]) f = c->fric_max[i];
        if (f < -c->fric_max[i]) f = -c->fric_max[i];
        float M[WT_MAX_JOINTS * WT_MAX_JOINTS], e[WT_MAX_JOINTS], col[WT_MAX_JOINTS], x[WT_MAX_JOINTS];
        for (int k = 0; k < n; ++k) e[k] = 0.0f;
        for (int k = 0; k < n && ok; ++k) {
            e[k] = 1.0f;
            if (inertia_mul(c, in, e, col)) ok = 0;
            e[k] = 0.0f;
            for (int r = 0; r < n; ++r) M[r * n + k] = col[r];
        }
        e[i] = (f - s->fric_f[i]) * (float)dir;
        if (!ok || wt_chol_solve_f32(M, n, e, x) != WT_OK) continue; /* keep f̂ as it was */
        s->fric_f[i] = f;
        for (int k = 0; k < n; ++k) {
            s->dob_d[k] += x[k];
            s->dob_avg[k] += x[k];
        }
    }
}

/* The disturbance for this step, as a joint acceleration: δ̂ (0 with the
 * observer off); with a friction direction (sg, coulomb_ref) the reversal
 * learning runs too. */
static void disturbance_step(const wt_law_cfg *c, wt_law_state *s, const law_inertia *in, const float qd[],
                             const float sg[], float dt_s, float D[])
{
    const int n = c->n;
    if (!(c->p.dob_per_s > 0.0f)) {
        for (int i = 0; i < n; ++i) D[i] = 0.0f;
        return;
    }
    dob_step(c, s, qd, dt_s);
    if (sg && c->p.fric_learn > 0.0f) {
        /* the learning's bookkeeping every 4 ms: its windows are 0.2 s,
         * δ̂'s average 25 ms */
        s->fric_acc_s += dt_s;
        if (s->fric_acc_s >= 3.999e-3f) {
            fric_learn_step(c, s, in, qd, sg, s->fric_acc_s);
            s->fric_acc_s = 0.0f;
        }
    }
    for (int i = 0; i < n; ++i) D[i] = s->dob_d[i];
}

wt_status wt_law_step_f32(const wt_law_cfg *c, wt_law_state *s, const float q[], const float qd[],
                           const wt_law_ref *ref, float dt_s, wt_law_out *o)
{
    if (!c || c->magic != WT_LAW_MAGIC) return fault(s, o, WT_E_ARG);
    const int n = c->n;
    if (!s || !q || !qd || !ref || !o || !isfinite(dt_s) || !(dt_s > 0.0f)) return fault(s, o, WT_E_ARG);
    ++s->steps;
    /* the configuration was validated by init; only the inputs are checked
     * here (q, q̇ by prepare, the reference below) */
    if (!ref_finite(c, ref)) return fault(s, o, WT_E_NONFINITE);
    /* The state-dependent part: the RNEA's forward recursion (frames, ω,
     * velocity products), or for the small robots the chain's frames (the
     * closed forms need no recursion). */
    const int closed = c->closed.kind != 0;
    wt_dyn_ws_f32 ws;
    float R[WT_MAX_JOINTS + 1][9], ow[WT_MAX_JOINTS + 1][3], T[16];
    wt_status st;
    if (closed) {
        if (!finite_n(qd, n)) return fault(s, o, WT_E_NONFINITE);
        st = wt_kin_frames_f32(&c->model.kin, q, R, ow, T); /* (checks q) */
    } else {
        st = wt_dyn_prepare_f32(&c->model, q, qd, &ws);
    }
    if (st != WT_OK) return fault(s, o, st);
    float qr[WT_MAX_JOINTS]; /* coulomb_ref: the reference joint rate */
    if (c->p.mode == WT_LAW_CARTESIAN) {
        float J[6 * WT_MAX_JOINTS], jdqd[6], vt[6];
        const wt_cart_ref *cr = &ref->cart;
        if (closed) {
            const float p[3] = { T[3], T[7], T[11] };
            wt_kin_jacobian_from_frames_f32(&c->model.kin, (const float(*)[9])R, (const float(*)[3])ow, p, J);
            wt_kin_jdot_qdot_from_frames_f32(&c->model.kin, (const float(*)[9])R, (const float(*)[3])ow, p, qd, jdqd);
        } else {
            st = wt_dyn_tcp_f32(&c->model, &ws, T, J, jdqd);
            if (st != WT_OK) return fault(s, o, st);
        }
        const float v6[6] = { cr->v_m_s[0], cr->v_m_s[1], cr->v_m_s[2], cr->w_rad_s[0], cr->w_rad_s[1], cr->w_rad_s[2] };
        const float a6[6] = { cr->a_m_s2[0], cr->a_m_s2[1], cr->a_m_s2[2],
                              cr->wd_rad_s2[0], cr->wd_rad_s2[1], cr->wd_rad_s2[2] };
        for (int k = 0; k < c->task_dim; ++k) vt[k] = v6[c->task_rows[k]];
        const wt_track_cfg *tc = &c->p.track;
        st = ctrl_track_cart_f32(tc->lambda1_per_s, tc->lambda2_per_s, tc->sigma_damp, tc->damp_max, n, c->task_dim,
                                 c->task_rows, T, J, jdqd, qd, cr->p_m, cr->R, v6, a6, c->p.coulomb_ref ? vt : NULL, qr,
                                 o->qdd_cmd, o->info.e, o->info.ed, &o->info.sigma_min, &o->info.damping);
        if (st != WT_OK) return fault(s, o, st);
        if (o->info.damping > 0.0f) ++s->damped_steps;
    } else {
        st = wt_track_joint_f32(&c->p.track, n, q, qd, ref->q, ref->qd, ref->qdd, o->qdd_cmd);
        if (st != WT_OK) return fault(s, o, st);
        for (int r = 0; r < 6; ++r) o->info.e[r] = o->info.ed[r] = 0.0f;
        for (int i = 0; i < n; ++i) {
            o->info.e[i] = ref->q[i] - q[i];
            o->info.ed[i] = ref->qd[i] - qd[i];
            qr[i] = ref->qd[i];
        }
        o->info.sigma_min = o->info.damping = 0.0f;
    }
    /* Friction direction: the Coulomb feed-forward's sign from the reference rate */
    float sg[WT_MAX_JOINTS] = { 0.0f };
    if (c->p.coulomb_ref)
        for (int i = 0; i < n; ++i) {
            const float x = qr[i] * c->inv_band_ref[i];
            sg[i] = x > 1.0f ? 1.0f : (x < -1.0f ? -1.0f : x);
        }
    /* The controller's inertia for the observer and τ: the closed forms, or the RNEA */
    float Mc[9], cv[3], G[3];
    law_inertia in = { NULL, &ws };
    if (closed) {
        (void)wt_dyn_closed_eval_f32(&c->closed, q, qd, Mc, cv, G);
        in.M = Mc;
    }
    /* Disturbance rejection: the torque is computed for q̈_cmd − D̂, so that
     * the arm, pushed by the disturbance, accelerates at q̈_cmd. */
    float qff[WT_MAX_JOINTS];
    disturbance_step(c, s, &in, qd, c->p.coulomb_ref ? sg : NULL, dt_s, o->dob_qdd);
    for (int i = 0; i < n; ++i) qff[i] = o->qdd_cmd[i] - o->dob_qdd[i];
    /* τ = M̂ q̈_ff + ĉ + Ĝ: one RNEA pass, or the closed forms */
    if (closed) {
        for (int i = 0; i < n; ++i) {
            float t = cv[i] + G[i];
            for (int j = 0; j < n; ++j) t += Mc[i * n + j] * qff[j];
            o->tau[i] = t;
        }
    } else {
        st = wt_computed_torque_f32(&c->model, &ws, qff, o->tau);
        if (st != WT_OK) return fault(s, o, st);
    }
    /* Back-EMF and friction at the joint rate predicted for the middle of the
     * period in which this voltage will act (wt_law.h, "delay"). */
    float qdp[WT_MAX_JOINTS];
    const float dly = c->p.delay_periods * dt_s, half = 0.5f * dt_s;
    for (int i = 0; i < n; ++i) qdp[i] = qd[i] + dly * s->qdd_prev[i] + half * o->qdd_cmd[i];
    const wt_drive_prep *drive = c->dprep;
    float tau_v[WT_MAX_JOINTS];
    const float *tau_for_u = o->tau;
    if (c->p.coulomb_ref) {
        /* Coulomb feed-forward at the reference rate (wt_law.h), the learned
         * mismatch f̂ included */
        for (int i = 0; i < n; ++i) tau_v[i] = o->tau[i] + (c->drive[i].coulomb + s->fric_f[i]) * sg[i];
        drive = c->dprep_nc;
        tau_for_u = tau_v;
    }
    st = wt_drive_voltage_prep_f32(drive, n, tau_for_u, qdp, o->u_V, o->saturated);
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
