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
}

wt_status wt_law_cfg_init(wt_law_cfg *c, const wt_robot *r, const wt_law_params *p)
{
    if (!c || !r || !p) return WT_E_ARG;
    c->magic = 0u;
    if (p->mode != WT_LAW_CARTESIAN && p->mode != WT_LAW_JOINT) return WT_E_ARG;
    if (!track_ok(&p->track) || !(p->qd_band >= 0.0f) || !isfinite(p->qd_band)) return WT_E_ARG;
    if (!(p->delay_periods >= 0.0f) || !(p->delay_periods <= 10.0f)) return WT_E_ARG;
    if (p->coulomb_ref && !(p->band_ref_frac > 0.0f && p->band_ref_frac < 1.0f)) return WT_E_ARG;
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
    s->last = WT_OK;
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
    /* τ = M̂ q̈_cmd + ĉ + Ĝ: one RNEA pass, or the closed forms */
    if (closed) {
        float M[9], cv[3], G[3];
        (void)wt_dyn_closed_eval_f32(&c->closed, q, qd, M, cv, G);
        for (int i = 0; i < n; ++i) {
            float t = cv[i] + G[i];
            for (int j = 0; j < n; ++j) t += M[i * n + j] * o->qdd_cmd[j];
            o->tau[i] = t;
        }
    } else {
        st = wt_computed_torque_f32(&c->model, &ws, o->qdd_cmd, o->tau);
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
        /* Coulomb feed-forward at the reference rate (wt_law.h) */
        for (int i = 0; i < n; ++i) {
            float sg = qr[i] * c->inv_band_ref[i];
            sg = sg > 1.0f ? 1.0f : (sg < -1.0f ? -1.0f : sg);
            tau_v[i] = o->tau[i] + c->drive[i].coulomb * sg;
        }
        drive = c->dprep_nc;
        tau_for_u = tau_v;
    }
    st = wt_drive_voltage_prep_f32(drive, n, tau_for_u, qdp, o->u_V, o->saturated);
    for (int i = 0; i < n; ++i) s->qdd_prev[i] = o->qdd_cmd[i];
    if (st != WT_OK) return fault(s, o, st);
    for (int i = 0; i < n; ++i)
        if (o->saturated[i]) {
            ++s->sat_steps[i];
            s->sat_time_s[i] += dt_s;
        }
    s->last = WT_OK;
    return WT_OK;
}
