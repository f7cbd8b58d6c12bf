/* wt_ctl_force.c — force mode (contact tracking, wt_contact.h) in the
 * controller: the edge from the seam's curve, START's standoff poses, the
 * contact phase and the force-controlled weld (wt_ctl_int.h). */
#include <math.h>
#include <string.h>

#include "wt_ctl_int.h"
#include "wt_kin.h"

wt_status wt_ctl_edge_eval(const wt_seam_f32 *sm, float x_m, float y_m, float *f, float g[2], float H[3])
{
    /* world -> workpiece: x_w = Rw x_p + pw, so x_p = Rwᵀ (x_w − pw). The
     * plate is the workpiece z = 0 plane; its world z is pw[2] for the
     * identity-tilt placements force mode accepts. */
    const float *R = sm->Rw, *p = sm->pw;
    const float d[3] = { x_m - p[0], y_m - p[1], 0.0f };
    const float xp[3] = { R[0] * d[0] + R[3] * d[1] + R[6] * d[2], R[1] * d[0] + R[4] * d[1] + R[7] * d[2],
                          0.0f };
    float fv, gp[3], Hp[9];
    const wt_status st = wt_surface_eval_f32(&sm->def.u.curve.shape, xp, &fv, gp, Hp);
    if (st != WT_OK) return st;
    /* rotate back (rotation about z only: the 2×2 block) */
    const float gx = R[0] * gp[0] + R[1] * gp[1], gy = R[3] * gp[0] + R[4] * gp[1];
    /* H_w = R2 H_p R2ᵀ */
    const float a = R[0], b = R[1], cc = R[3], dd = R[4];
    const float h00 = Hp[0], h01 = Hp[1], h11 = Hp[4];
    const float t00 = a * h00 + b * h01, t01 = a * h01 + b * h11;
    const float t10 = cc * h00 + dd * h01, t11 = cc * h01 + dd * h11;
    *f = fv;
    g[0] = gx;
    g[1] = gy;
    H[0] = t00 * a + t01 * b;
    H[1] = t00 * cc + t01 * dd;
    H[2] = t10 * cc + t11 * dd;
    return WT_OK;
}

static wt_status curve_cb(void *ctx, float x_m, float y_m, float *f, float grad[2], float hess[3])
{
    return wt_ctl_edge_eval((const wt_seam_f32 *)ctx, x_m, y_m, f, grad, hess);
}

wt_status wt_ctl_force_start_poses(const wt_job *job, const wt_seam_point_f32 *pt, float Tstart[16], float Tc[16])
{
    float f, g[2], H[3];
    if (wt_ctl_edge_eval(job->seam, pt->p_m[0], pt->p_m[1], &f, g, H) != WT_OK) return WT_E_ARG;
    const float gn = sqrtf(g[0] * g[0] + g[1] * g[1]);
    if (!(gn > 0.0f)) return WT_E_ARG;
    Tstart[3] = pt->p_m[0] + job->standoff_m * g[0] / gn;
    Tstart[7] = pt->p_m[1] + job->standoff_m * g[1] / gn;
    memcpy(Tc, Tstart, 16 * sizeof Tc[0]);
    const float k = job->clearance_m / job->standoff_m;
    Tc[3] = pt->p_m[0] + k * (Tstart[3] - pt->p_m[0]);
    Tc[7] = pt->p_m[1] + k * (Tstart[7] - pt->p_m[1]);
    return WT_OK;
}

wt_status wt_ctl_force_start(wt_ctl *c, const wt_job *job)
{
    if (!(c->last.flags & HAL_SENS_FORCE) || wt_contact_cfg_init(&c->contact, c->robot, &job->contact) != WT_OK)
        return WT_E_ARG;
    wt_contact_state_init(&c->contact_state);
    c->contact_dist_m = 0.0f;
    c->contact_lost_s = 0.0f;
    return WT_OK;
}

/* The contact law along the edge: outputs, distance travelled, the end of
 * the edge, contact loss; the status's force and the edge residual. */
static void force_law(wt_ctl *c, wt_ctl_sp *sp)
{
    const wt_robot *r = c->robot;
    const int n = r->n;
    const float T = c->cfg.period_s;
    sp->law = WT_SP_OWN;
    /* the edge at the tool, once: the normal for the measured force's
     * component along it (the law's N), and the residual for the status */
    float f = 0.0f, g[2] = { 0.0f, 0.0f }, H[3], Tq[16];
    float gn = 0.0f, N_meas = 0.0f;
    if (wt_fk_f32(r, c->q, Tq) == WT_OK && wt_ctl_edge_eval(c->job.seam, Tq[3], Tq[7], &f, g, H) == WT_OK) {
        gn = sqrtf(g[0] * g[0] + g[1] * g[1]);
        if (gn > 0.0f) N_meas = (c->last.force_N[0] * g[0] + c->last.force_N[1] * g[1]) / gn;
    }
    if (N_meas < 0.0f) N_meas = 0.0f; /* a pull is no contact force */
    wt_contact_out co;
    const wt_status ls = wt_contact_step_f32(&c->contact, &c->contact_state, curve_cb, (void *)c->job.seam, c->q,
                                             c->qd, N_meas, T, &co);
    sp->own_status = ls;
    if (ls == WT_OK) {
        for (int j = 0; j < n; ++j) {
            c->out.u_V[j] = co.u_V[j];
            c->st.sat_now |= (uint8_t)(co.saturated[j] ? 1u << j : 0u);
            c->qdd_cmd[j] = c->contact_state.qdd_prev[j];
        }
        c->contact_dist_m += co.v_m_s * T;
        c->s_m = c->contact_dist_m;
        sp->speed_set_m_s = c->job.contact.v_pr_m_s;
        c->st.force_set_N = c->job.contact.N_pr_N;
        if (c->contact_dist_m >= c->st.length_m + c->job.overlap_m) {
            wt_ctl_enter_arc_end(c);
        } else if (c->t_s - c->t_phase_s > 0.2f && c->st.force_N < 0.25f * c->cfg.contact_N) {
            /* the force law pushes back toward the edge; only a loss that
             * lasts contact_lost_s aborts */
            c->contact_lost_s += T;
            if (c->contact_lost_s > c->cfg.contact_lost_s) wt_ctl_abort(c, WT_R_CONTACT_LOST, -1, c->st.force_N);
        } else {
            c->contact_lost_s = 0.0f;
        }
    }
    if (ls == WT_OK && gn > 0.0f) {
        /* on the edge the "desired" point is where the tool is pressed:
         * report the curve residual |f|/|∇f| as the position error */
        c->st.err_pos_m = fabsf(f) / gn;
        for (int k = 0; k < 3; ++k) c->tm.p_m[k] = c->tm.p_des_m[k] = Tq[4 * k + 3];
        c->tm.p_des_m[0] -= f / gn * g[0] / gn;
        c->tm.p_des_m[1] -= f / gn * g[1] / gn;
    }
    if (ls == WT_OK) c->st.speed_m_s = co.v_m_s;
}

/* CONTACT: close in on the edge along its normal at v_pr/2 until contact,
 * then the weld begins (the contact law from this cycle on). */
void wt_ctl_ph_contact(wt_ctl *c, wt_ctl_sp *sp)
{
    wt_torch_target_f32 tg = c->start_tg;
    const wt_seam_point_f32 pt = c->start_pt;
    float f, g[2], H[3];
    (void)wt_ctl_edge_eval(c->job.seam, pt.p_m[0], pt.p_m[1], &f, g, H);
    const float gn = sqrtf(g[0] * g[0] + g[1] * g[1]);
    const float nx = g[0] / gn, ny = g[1] / gn;
    const float vin = 0.5f * c->job.contact.v_pr_m_s > 1e-3f ? 0.5f * c->job.contact.v_pr_m_s : 1e-3f;
    const float t = c->t_s - c->t_phase_s;
    float d = c->job.standoff_m - vin * t; /* distance of the target from the edge */
    if (d < -c->job.standoff_m) d = -c->job.standoff_m;
    tg.T[3] = pt.p_m[0] + d * nx;
    tg.T[7] = pt.p_m[1] + d * ny;
    tg.v[0] = d > -c->job.standoff_m ? -vin * nx : 0.0f;
    tg.v[1] = d > -c->job.standoff_m ? -vin * ny : 0.0f;
    tg.v[2] = 0.0f;
    for (int k = 0; k < 3; ++k) {
        tg.a[k] = 0.0f;
        tg.w[k] = 0.0f;
        tg.dw[k] = 0.0f;
    }
    wt_ctl_cart_ref_from(&tg, &sp->ref);
    sp->law = WT_SP_CART;
    if (c->st.force_N > c->cfg.contact_N) {
        wt_ctl_set_phase(c, WT_PH_WELD);
        c->t_weld_s = c->t_s;
        wt_contact_state_init(&c->contact_state);
        force_law(c, sp); /* the arc goes on from the next cycle */
    } else if (d <= -c->job.standoff_m && c->t_s - c->t_phase_s > 4.0f * c->job.standoff_m / vin) {
        wt_ctl_abort(c, WT_R_CONTACT_LOST, -1, c->st.force_N);
    }
}

/* WELD in force mode: the contact law presses the tool on the edge at N_pr
 * and moves it along at v_pr. */
void wt_ctl_ph_force_weld(wt_ctl *c, wt_ctl_sp *sp)
{
    sp->arc = 1;
    force_law(c, sp);
}
