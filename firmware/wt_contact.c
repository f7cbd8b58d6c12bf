/* wt_contact.c — see wt_contact.h; derivation in docs/dynamics.md §5. */
#include "wt_contact.h"

#include <math.h>
#include <stddef.h>

#include "wt_dyn.h"

#define WT_CONTACT_MAGIC 0x57434e31u /* "WCN1" */

void wt_contact_params_default(wt_contact_params *p)
{
    if (!p) return;
    p->lambda_per_s = -20.0f;
    p->gamma_per_s = -10.0f;
    p->N_pr_N = 40.0f;
    p->v_pr_m_s = 0.01f;
    p->dir = 1;
    p->N_max_N = 200.0f;
    p->qd_band = 0.001f;
    p->coulomb_ref = 0u;
    p->band_ref_m_s = 1e-4f;
    p->delay_periods = 1.0f;
    p->model_ee = 1u;
}

static int params_ok(const wt_contact_params *p)
{
    const float v[] = { p->lambda_per_s, p->gamma_per_s, p->N_pr_N, p->v_pr_m_s, p->N_max_N, p->qd_band,
                        p->delay_periods };
    for (unsigned i = 0; i < sizeof v / sizeof v[0]; ++i)
        if (!isfinite(v[i])) return 0;
    return p->lambda_per_s < 0.0f && p->gamma_per_s < 0.0f && p->N_pr_N > 0.0f && p->v_pr_m_s >= 0.0f &&
           (p->dir == 1 || p->dir == -1) && p->N_max_N > p->N_pr_N && p->qd_band >= 0.0f &&
           p->delay_periods >= 0.0f && p->delay_periods <= 10.0f &&
           (!p->coulomb_ref || (isfinite(p->band_ref_m_s) && p->band_ref_m_s > 0.0f));
}

wt_status wt_contact_cfg_init(wt_contact_cfg *c, const wt_robot *r, const wt_contact_params *p)
{
    if (!c || !r || !p) return WT_E_ARG;
    c->magic = 0u;
    if (!params_ok(p) || wt_robot_validate(r, NULL) != WT_OK) return WT_E_ARG;
    if (r->n != 2 || r->j[0].type != WT_JOINT_PRISMATIC || r->j[1].type != WT_JOINT_PRISMATIC ||
        r->task_dim != 2)
        return WT_E_ARG;
    for (int i = 0; i < 2; ++i) {
        const wt_status st = wt_drive_cfg_from_motor(&r->j[i].motor, p->qd_band, &c->drive[i]);
        if (st != WT_OK) return st;
        c->drive_nc[i] = c->drive[i];
        c->drive_nc[i].coulomb = 0.0f;
        const wt_motor *m = &r->j[i].motor;
        const float kk = m->gear * m->kM_Nm_per_A;
        c->k1[i] = m->L_H / kk;
        c->k2[i] = m->R_ohm / kk;
    }
    wt_dyn_model_f32 dm;
    wt_status st = wt_dyn_model_init_f32(&dm, r, WT_DYN_ROTOR | (p->model_ee ? WT_DYN_EE : 0u));
    if (st != WT_OK) return st;
    const float q0[2] = { 0.0f, 0.0f };
    wt_dyn_ws_f32 ws;
    float T[16], J6[12], M[4], G[2];
    if ((st = wt_dyn_prepare_f32(&dm, q0, NULL, &ws)) != WT_OK) return st;
    if ((st = wt_dyn_tcp_f32(&dm, &ws, T, J6, NULL)) != WT_OK) return st;
    if ((st = wt_dyn_mass_f32(&dm, q0, M)) != WT_OK) return st;
    if ((st = wt_dyn_gravity_f32(&dm, q0, G)) != WT_OK) return st;
    for (int k = 0; k < 2; ++k) {
        const int row = r->task_rows[k];
        if (row > 2) return WT_E_ARG; /* position rows only */
        c->p0[k] = T[4 * row + 3];
        c->J[2 * k] = J6[2 * row];
        c->J[2 * k + 1] = J6[2 * row + 1];
    }
    const float det = c->J[0] * c->J[3] - c->J[1] * c->J[2];
    if (!(fabsf(det) > 1e-6f)) return WT_E_SINGULAR;
    float *Ji = c->Ji;
    Ji[0] = c->J[3] / det;
    Ji[1] = -c->J[1] / det;
    Ji[2] = -c->J[2] / det;
    Ji[3] = c->J[0] / det;
    /* M_x = J⁻ᵀ M J⁻¹, G_x = J⁻ᵀ G */
    float MJi[4];
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) MJi[2 * a + b] = M[2 * a] * Ji[b] + M[2 * a + 1] * Ji[2 + b];
    for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) c->Mx[2 * a + b] = Ji[a] * MJi[b] + Ji[2 + a] * MJi[2 + b];
        c->Gx[a] = Ji[a] * G[0] + Ji[2 + a] * G[1];
    }
    c->p = *p;
    c->magic = WT_CONTACT_MAGIC;
    return WT_OK;
}

void wt_contact_state_init(wt_contact_state *s)
{
    if (!s) return;
    s->N_c_N = 0.0f;
    s->qdd_prev[0] = s->qdd_prev[1] = 0.0f;
    s->xdd_prev[0] = s->xdd_prev[1] = 0.0f;
    for (int k = 0; k < WT_CONTACT_HIST; ++k) s->N_hist[k] = 0.0f;
    s->started = 0u;
    s->steps = s->faults = s->frozen_steps = 0u;
    s->sat_steps[0] = s->sat_steps[1] = 0u;
    s->last = WT_OK;
}

static wt_status fault(wt_contact_state *s, wt_contact_out *o, wt_status st)
{
    if (o)
        for (int i = 0; i < 2; ++i) {
            o->Q_N[i] = o->Qd_N_s[i] = o->u_V[i] = 0.0f;
            o->saturated[i] = 1u;
        }
    if (s) {
        ++s->faults;
        s->last = st;
    }
    return st;
}

static float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

wt_status wt_contact_step_f32(const wt_contact_cfg *c, wt_contact_state *s, wt_curve2_fn curve,
                              void *ctx, const float q[2], const float qd[2], float N_meas_N,
                              float dt_s, wt_contact_out *o)
{
    if (!c || c->magic != WT_CONTACT_MAGIC || !s || !curve || !q || !qd || !o) return fault(s, o, WT_E_ARG);
    const wt_contact_params *p = &c->p;
    if (!isfinite(dt_s) || !(dt_s > 0.0f) || !(-p->lambda_per_s * dt_s < 0.5f) ||
        !(-p->gamma_per_s * dt_s < 0.5f))
        return fault(s, o, WT_E_ARG);
    if (!isfinite(q[0]) || !isfinite(q[1]) || !isfinite(qd[0]) || !isfinite(qd[1]) || !isfinite(N_meas_N))
        return fault(s, o, WT_E_NONFINITE);
    ++s->steps;
    const float *J = c->J;
    const float x = c->p0[0] + J[0] * q[0] + J[1] * q[1];
    const float y = c->p0[1] + J[2] * q[0] + J[3] * q[1];
    const float xd[2] = { J[0] * qd[0] + J[1] * qd[1], J[2] * qd[0] + J[3] * qd[1] };
    float f, g[2], H[3];
    wt_status st = curve(ctx, x, y, &f, g, H);
    if (st != WT_OK) return fault(s, o, st);
    if (!isfinite(f) || !isfinite(g[0]) || !isfinite(g[1]) || !isfinite(H[0]) || !isfinite(H[1]) ||
        !isfinite(H[2]))
        return fault(s, o, WT_E_NONFINITE);
    const float Gn = sqrtf(g[0] * g[0] + g[1] * g[1]);
    if (!(Gn > 1e-12f)) return fault(s, o, WT_E_SINGULAR);
    const float dir = (float)p->dir;
    const float n[2] = { g[0] / Gn, g[1] / Gn };
    const float t[2] = { -dir * n[1], dir * n[0] };
    /* H ẋ, ẋᵀHẋ, ṅ = (I − nnᵀ) H ẋ / |∇f|, ṫ = dir·R90 ṅ */
    const float Hxd[2] = { H[0] * xd[0] + H[1] * xd[1], H[1] * xd[0] + H[2] * xd[1] };
    const float xHx = xd[0] * Hxd[0] + xd[1] * Hxd[1];
    const float nHx = n[0] * Hxd[0] + n[1] * Hxd[1];
    const float nd[2] = { (Hxd[0] - n[0] * nHx) / Gn, (Hxd[1] - n[1] * nHx) / Gn };
    const float td[2] = { -dir * nd[1], dir * nd[0] };
    /* speed and path laws -> desired acceleration. The speed law acts on the
     * speed predicted for the middle of the period this command will act in,
     * v_p = t·(ẋ + (d + ½) dt ẍ_d(previous step)), so the loop's delay does
     * not slow it (wt_law.h, "Delay"). */
    const float dly = p->delay_periods * dt_s, half = 0.5f * dt_s;
    const float v = t[0] * xd[0] + t[1] * xd[1];
    const float v_p = v + (dly + half) * (t[0] * s->xdd_prev[0] + t[1] * s->xdd_prev[1]);
    const float vd = p->gamma_per_s * (v_p - p->v_pr_m_s);
    const float a_t = vd - (td[0] * xd[0] + td[1] * xd[1]);
    const float a_n = -xHx / Gn;
    const float xdd[2] = { a_t * t[0] + a_n * n[0], a_t * t[1] + a_n * n[1] };
    /* force law: N_c starts at the first measurement */
    if (!s->started) {
        s->N_c_N = clampf(N_meas_N, 0.0f, p->N_max_N);
        for (int k = 0; k < WT_CONTACT_HIST; ++k) s->N_hist[k] = s->N_c_N;
        s->started = 1u;
    }
    const float Nc = s->N_c_N;
    /* Smith predictor: on a rigid edge the force measured now is the N_c
     * commanded (d + ½) periods ago; add what N_c has done since, so
     * Ṅ_c = λ(N_p − N_pr) sees the force its present command will make.
     * The model error N − N_c(past) stays in N_p: the integral action (zero
     * steady-state error on any edge) is kept. */
    const float lag = p->delay_periods + 0.5f;
    const int i0 = (int)lag;
    const float fr = lag - (float)i0;
    const float N_then = (1.0f - fr) * (i0 == 0 ? Nc : s->N_hist[i0 - 1]) + fr * s->N_hist[i0];
    const float N_p = N_meas_N + Nc - N_then;
    const float Nd = p->lambda_per_s * (N_p - p->N_pr_N);
    /* F = M_x ẍ_d + G_x − N_c n;   Q = Jᵀ F */
    const float *Mx = c->Mx;
    const float F[2] = { Mx[0] * xdd[0] + Mx[1] * xdd[1] + c->Gx[0] - Nc * n[0],
                         Mx[2] * xdd[0] + Mx[3] * xdd[1] + c->Gx[1] - Nc * n[1] };
    /* rates: ȧ_t = γ v̇ (model), ȧ_n = −2ẋᵀHẍ_d/|∇f| + ẋᵀHẋ (n·Hẋ)/|∇f|² (H held),
     * x⃛_d = ȧ_t t + a_t ṫ + ȧ_n n + a_n ṅ,  Ḟ = M_x x⃛_d − Ṅ_c n − N_c ṅ */
    const float at_d = p->gamma_per_s * vd;
    const float xHxdd = xd[0] * (H[0] * xdd[0] + H[1] * xdd[1]) + xd[1] * (H[1] * xdd[0] + H[2] * xdd[1]);
    const float an_d = -2.0f * xHxdd / Gn + xHx * nHx / (Gn * Gn);
    const float j3[2] = { at_d * t[0] + a_t * td[0] + an_d * n[0] + a_n * nd[0],
                          at_d * t[1] + a_t * td[1] + an_d * n[1] + a_n * nd[1] };
    const float Fd[2] = { Mx[0] * j3[0] + Mx[1] * j3[1] - Nd * n[0] - Nc * nd[0],
                          Mx[2] * j3[0] + Mx[3] * j3[1] - Nd * n[1] - Nc * nd[1] };
    float tau[2], qdp[2];
    const float *Ji = c->Ji;
    for (int i = 0; i < 2; ++i) {
        o->Q_N[i] = J[i] * F[0] + J[2 + i] * F[1];
        o->Qd_N_s[i] = J[i] * Fd[0] + J[2 + i] * Fd[1];
        /* u = k1 Q̇ + k2 Q + … = wt_drive(τ = Q + (k1/k2) Q̇) */
        tau[i] = o->Q_N[i] + c->k1[i] / c->k2[i] * o->Qd_N_s[i];
        const float qdd_i = Ji[2 * i] * xdd[0] + Ji[2 * i + 1] * xdd[1];
        qdp[i] = qd[i] + dly * s->qdd_prev[i] + half * qdd_i;
        s->qdd_prev[i] = qdd_i;
    }
    const wt_drive_cfg *drive = c->drive;
    if (p->coulomb_ref) {
        /* Coulomb feed-forward at the reference joint rate J⁻¹(v_pr t) */
        for (int i = 0; i < 2; ++i) {
            const float qr = p->v_pr_m_s * (Ji[2 * i] * t[0] + Ji[2 * i + 1] * t[1]);
            float sg = qr / p->band_ref_m_s;
            sg = sg > 1.0f ? 1.0f : (sg < -1.0f ? -1.0f : sg);
            tau[i] += c->drive[i].coulomb * sg;
        }
        drive = c->drive_nc;
    }
    st = wt_drive_voltage_f32(drive, 2, tau, qdp, o->u_V, o->saturated);
    if (st != WT_OK) return fault(s, o, st);
    /* integrate the force law unless saturated (anti-windup) */
    int sat = 0;
    for (int i = 0; i < 2; ++i)
        if (o->saturated[i]) {
            ++s->sat_steps[i];
            sat = 1;
        }
    if (sat) ++s->frozen_steps;
    else s->N_c_N = clampf(Nc + dt_s * Nd, 0.0f, p->N_max_N);
    for (int k = WT_CONTACT_HIST - 1; k > 0; --k) s->N_hist[k] = s->N_hist[k - 1];
    s->N_hist[0] = Nc;
    s->xdd_prev[0] = xdd[0];
    s->xdd_prev[1] = xdd[1];
    o->N_c_N = Nc;
    o->v_m_s = v;
    o->f = f;
    o->xdd_des[0] = xdd[0];
    o->xdd_des[1] = xdd[1];
    s->last = WT_OK;
    return WT_OK;
}
