/* wt_ctl_seam.c — seam tracking in the controller (wt_ctl_int.h): the seam
 * sensor's stage of the cycle (pose history, features, the sensor's
 * watchdog), the correction of the seam reference, and the seam search at
 * the start. The correction path itself is firmware/wt_corr.h. */
#include <math.h>
#include <string.h>

#include "wt_ctl_int.h"
#include "wt_kin.h"

#define SEAM_MSGS_PER_CYCLE 4

static int tracking(const wt_ctl *c) { return c->job.seamtrack.enabled && !c->job.force_mode; }

/* Seconds of the control clock since START (the history's and the features' time base). */
static float since_start_s(const wt_ctl *c, uint64_t t_ns)
{
    return t_ns >= c->tstart_ns ? (float)(t_ns - c->tstart_ns) * 1e-9f : -(float)(c->tstart_ns - t_ns) * 1e-9f;
}

wt_status wt_ctl_seam_start(wt_ctl *c)
{
    c->st.seam_msgs = c->st.seam_features = c->st.seam_rejected = c->st.seam_dropped = 0;
    c->st.seam_corr_m = c->st.seam_corr_max_m = 0.0f;
    c->seek_leg = 0;
    c->seam_s_m = 0.0f;
    if (!tracking(c)) return WT_OK;
    const wt_corr_cfg *k = &c->job.seamtrack;
    if (wt_corr_start(&c->trk, k, c->job.seam) != WT_OK) return WT_E_ARG;
    c->seam_last_ns = c->now_ns;
    /* the history spans the latency, two profile intervals and 20 ms */
    const float span = k->latency_s + 2.0f / k->rate_hz + 0.02f;
    float every = ceilf(span / ((float)WT_CORR_HIST * c->cfg.period_s));
    if (every < 1.0f) every = 1.0f;
    c->seam_hist_every = (uint32_t)every;
    c->seam_hist_count = 0;
    if (k->seek) {
        c->seek_leg = 1;
        c->seek_len_m = k->lookahead_m + 0.5f * k->window_m + 2.0f * k->bin_m;
        c->seek_T_s = 1.875f * c->seek_len_m / k->seek_speed_m_s;
    }
    return WT_OK;
}

/* Phases in which features are matched: from the start pose on. */
static int matching_phase(const wt_ctl *c)
{
    return c->phase == WT_PH_ARC_START || c->phase == WT_PH_WELD || c->phase == WT_PH_ARC_END ||
           (c->phase == WT_PH_STOP && c->stop_on_seam);
}

void wt_ctl_stage_seam(wt_ctl *c, const hal_t *hal)
{
    if (!wt_ctl_moving(c) || !tracking(c)) return;
    /* 1. the pose history: the torch from the joint estimate at the sample's time */
    if (c->seam_hist_count++ % c->seam_hist_every == 0) {
        float T[16];
        if (wt_fk_f32(c->robot, c->q, T) == WT_OK)
            wt_corr_record(&c->trk, since_start_s(c, c->last.t_ns), c->seam_s_m, T);
    }
    /* 2. the sensor's features */
    for (int k = 0; k < SEAM_MSGS_PER_CYCLE; ++k) {
        hal_seam_feature hf;
        const int rc = hal_read_seam_feature(hal, &hf);
        if (rc != 0) break;
        ++c->st.seam_msgs;
        c->seam_last_ns = c->now_ns;
        if (!matching_phase(c)) continue;
        const wt_corr_feat f = { since_start_s(c, hf.acq_ns), hf.found, { hf.root_m[0], hf.root_m[1] }, hf.quality };
        (void)wt_corr_feature(&c->trk, &f, NULL);
    }
    c->st.seam_features = c->trk.n_features;
    c->st.seam_rejected = c->trk.n_rejected;
    c->st.seam_dropped = c->trk.n_dropped;
    /* 3. the sensor's watchdog (while welding or on the way to it) */
    const float silent_s = (float)(c->now_ns - c->seam_last_ns) * 1e-9f;
    if (c->state == WT_CTL_TRACKING && c->now_ns > c->seam_last_ns && silent_s > c->job.seamtrack.watchdog_s)
        wt_ctl_fault(c, WT_R_SEAM_SENSOR_TIMEOUT, -1, silent_s, 1);
}

int wt_ctl_seam_correct(wt_ctl *c, const wt_seam_point_f32 *pt, float sd, wt_torch_target_f32 *tg)
{
    if (!tracking(c)) return 1;
    wt_corr_out o;
    wt_corr_offset(&c->trk, pt, sd, c->cfg.period_s, &o);
    c->seam_s_m = pt->s_m;
    for (int k = 0; k < 3; ++k) {
        tg->T[4 * k + 3] += o.off_m[k];
        tg->v[k] += o.v_m_s[k];
    }
    c->st.seam_corr_m = sqrtf(c->trk.e_app[0] * c->trk.e_app[0] + c->trk.e_app[1] * c->trk.e_app[1]);
    c->st.seam_corr_max_m = c->trk.corr_max_m;
    if (c->state == WT_CTL_TRACKING && c->phase == WT_PH_WELD) {
        const float blind = wt_corr_blind_m(&c->trk, pt->s_m);
        if (o.target_norm_m > c->job.seamtrack.max_corr_m) wt_ctl_abort(c, WT_R_SEAM_LOST, -1, o.target_norm_m);
        else if (blind > 0.0f) wt_ctl_abort(c, WT_R_SEAM_LOST, -1, blind);
    }
    const float dy = o.target_m[0] - c->trk.e_app[0], dz = o.target_m[1] - c->trk.e_app[1];
    return dy * dy + dz * dz < 1e-10f; /* the applied offset has reached the table's */
}

/* The quintic rest-to-rest step 0 -> 1 over [0, 1]: σ, σ', σ''. */
static void quintic(float u, float *x, float *xd, float *xdd)
{
    if (u < 0.0f) u = 0.0f;
    if (u > 1.0f) u = 1.0f;
    const float u2 = u * u, u3 = u2 * u;
    *x = u3 * (10.0f - 15.0f * u + 6.0f * u2);
    *xd = u2 * (30.0f - 60.0f * u + 30.0f * u2);
    *xdd = u * (60.0f - 180.0f * u + 120.0f * u2);
}

int wt_ctl_seam_seek(wt_ctl *c, wt_ctl_sp *sp)
{
    if (!tracking(c) || c->seek_leg == 0) return 0;
    if (c->seek_leg == 1) { /* begins at the start pose */
        c->seek_leg = 2;
        c->seek_t0_s = c->t_s;
    }
    float u = (c->t_s - c->seek_t0_s) / c->seek_T_s;
    if (u >= 1.0f && c->seek_leg == 2) {
        c->seek_leg = 3;
        c->seek_t0_s += c->seek_T_s;
        u -= 1.0f;
    }
    if (u >= 1.0f && c->seek_leg == 3) {
        c->seek_leg = 0;
        c->t_phase_s = c->t_s; /* the settle's timeout counts from here */
        if (!c->trk.have_valid) {
            wt_ctl_abort(c, WT_R_SEAM_NOT_FOUND, -1, 0.0f);
            wt_ctl_cart_ref_from(&c->start_tg, &sp->ref);
            sp->law = WT_SP_CART;
            return 1;
        }
        return 0;
    }
    float sg, sgd, sgdd;
    quintic(u, &sg, &sgd, &sgdd);
    const float L = c->seek_len_m, T = c->seek_T_s;
    /* back: x = −L σ; forward: x = −L (1 − σ) */
    const float x = c->seek_leg == 2 ? -L * sg : -L * (1.0f - sg);
    const float xd = (c->seek_leg == 2 ? -L : L) * sgd / T, xdd = (c->seek_leg == 2 ? -L : L) * sgdd / (T * T);
    wt_torch_target_f32 tg = c->start_tg;
    for (int k = 0; k < 3; ++k) {
        tg.T[4 * k + 3] += x * c->start_pt.t[k];
        tg.v[k] = xd * c->start_pt.t[k];
        tg.a[k] = xdd * c->start_pt.t[k];
        tg.w[k] = tg.dw[k] = 0.0f;
    }
    c->seam_s_m = x;
    wt_ctl_cart_ref_from(&tg, &sp->ref);
    sp->law = WT_SP_CART;
    sp->speed_set_m_s = fabsf(xd);
    return 1;
}
