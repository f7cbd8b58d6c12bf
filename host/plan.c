/* plan.c — the job planner (plan.h). */
#include "plan.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "seam_points.h"
#include "wt_dyn.h"
#include "wt_ik.h"
#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_torch_spin.h"

void wt_plan_opts_default(wt_plan_opts *o)
{
    memset(o, 0, sizeof *o);
    o->step_m = 0.005;
    o->plane_tol_m = 5e-4;
    o->vel_frac = 0.9;
    o->volt_frac = 0.8;
    o->manip_min = 0.02;
    o->orient_tol_rad = 5.0 * M_PI / 180.0;
}

static void res_init(wt_plan_result *res)
{
    memset(res, 0, sizeof *res);
    res->ok = 1;
    res->joint = -1;
    res->s_m = NAN;
    res->max_feasible_speed_m_s = NAN;
    res->min_manip = NAN;
    res->min_manip_s_m = NAN;
    res->v_min_m_s = NAN;
}

static int refuse(wt_plan_result *res, const char *kind, int joint, double s, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static int refuse(wt_plan_result *res, const char *kind, int joint, double s, const char *fmt, ...)
{
    res->ok = 0;
    /* the minimum manipulability only where the whole seam was judged (a
     * refusal after the scan: speeds, voltages, the weave, a singularity) */
    if (!(res->min_manip < INFINITY) || (strcmp(kind, "velocity") && strcmp(kind, "voltage") && strcmp(kind, "weave") &&
                                         strcmp(kind, "singular")))
        res->min_manip = NAN;
    res->kind = kind;
    res->joint = joint;
    res->s_m = s;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(res->reason, sizeof res->reason, fmt, ap);
    va_end(ap);
    return -1;
}

static const char *jname(const wt_robot_desc *d, int j) { return d->joint_name[j]; }
static const char *unit_v(const wt_robot *r, int j) { return r->j[j].type == WT_JOINT_REVOLUTE ? "rad/s" : "m/s"; }

/* One sample of the seam: the joint solution and its derivative along s. */
typedef struct {
    double s;
    float q[WT_MAX_JOINTS];
    double qd[WT_MAX_JOINTS];  /* q' = dq/ds */
    double J[6 * WT_MAX_JOINTS];
    double Jt_pinv_us[WT_MAX_JOINTS], Jt_pinv_ns[WT_MAX_JOINTS], Jt_pinv_t[WT_MAX_JOINTS]; /* J⁺ of the weave axes */
    double sigma;
    double p[3];               /* the target point */
} plan_sample;

/* The weave's peak offset rates in W = (along t, across us, up ns): max |ċ|,
 * max |c̈| per axis over two periods at the programmed speed. */
static void weave_peaks(const wt_host_job *hj, double vel[3], double acc[3])
{
    for (int k = 0; k < 3; ++k) vel[k] = acc[k] = 0.0;
    const wt_weave_cfg_f32 *w = &hj->job.weave;
    if (w->shape == WT_WEAVE_NONE) return;
    const double v = hj->job.travel.v_m_s;
    const double period = w->freq_hz > 0.0f ? 1.0 / w->freq_hz : w->length_m / v;
    const int N = 400;
    for (int i = 0; i <= 2 * N; ++i) {
        const double t = period * i / N;
        const double s = t * v + 10.0 * w->ramp_m + 1e-3; /* past the fade-in: the full pattern */
        wt_weave_offset_f32 off;
        if (wt_weave_eval_f32(w, (float)t, (float)s, (float)v, 0.0f, 0.0f, &off) != WT_OK) continue;
        for (int k = 0; k < 3; ++k) {
            vel[k] = fmax(vel[k], fabs((double)off.dc[k]));
            acc[k] = fmax(acc[k], fabs((double)off.ddc[k]));
        }
    }
}

/* σ_min, q' and the weave axes' joint rates at a solved sample. */
static int sample_rates(const wt_robot *r, const wt_torch_target_f32 *tg, const wt_seam_point_f32 *pt, plan_sample *S)
{
    const int n = r->n, m = r->task_dim;
    double q[WT_MAX_JOINTS], T[16];
    for (int j = 0; j < n; ++j) q[j] = S->q[j];
    if (wt_jacobian_f64(r, q, S->J, T) != WT_OK) return -1;
    double Jt[6 * WT_MAX_JOINTS], b[6], bu[6], bn[6], bt[6];
    /* the torch target at ṡ = 1: its velocity and angular velocity are d/ds */
    const double d6[6] = { tg->v[0], tg->v[1], tg->v[2], tg->w[0], tg->w[1], tg->w[2] };
    for (int k = 0; k < m; ++k) {
        const int row = r->task_rows[k];
        b[k] = d6[row];
        bu[k] = row < 3 ? (double)pt->us[row] : 0.0;
        bn[k] = row < 3 ? (double)pt->ns[row] : 0.0;
        bt[k] = row < 3 ? (double)pt->t[row] : 0.0;
        for (int j = 0; j < n; ++j) Jt[k * n + j] = S->J[row * n + j];
    }
    S->sigma = wt_sigma_min_f64(Jt, m, n);
    const double lam = S->sigma < 1e-6 ? 1e-6 : 0.0; /* exactly singular: a bounded answer */
    if (wt_dls_solve_f64(Jt, m, n, b, lam, S->qd) != WT_OK || wt_dls_solve_f64(Jt, m, n, bu, lam, S->Jt_pinv_us) != WT_OK ||
        wt_dls_solve_f64(Jt, m, n, bn, lam, S->Jt_pinv_ns) != WT_OK || wt_dls_solve_f64(Jt, m, n, bt, lam, S->Jt_pinv_t) != WT_OK)
        return -1;
    return 0;
}

/* Joint velocity and voltage at speed v for one sample (q'' given). Fills
 * the per-joint fractions of the budgets; returns the worst fraction. */
typedef struct {
    double vel_frac[WT_MAX_JOINTS], volt_frac[WT_MAX_JOINTS];
} plan_load;

static void sample_load(const wt_robot *r, const wt_dyn_model_f64 *dm, const plan_sample *S, const double qdd_s[],
                        double v, double a_ramp, const double wv[3], const double wa[3], plan_load *L)
{
    const int n = r->n;
    double q[WT_MAX_JOINTS] = { 0 }, qd[WT_MAX_JOINTS] = { 0 }, qdd[WT_MAX_JOINTS] = { 0 };
    double qw_v[WT_MAX_JOINTS] = { 0 }, qw_a[WT_MAX_JOINTS] = { 0 };
    for (int j = 0; j < n; ++j) {
        q[j] = S->q[j];
        qd[j] = S->qd[j] * v;
        qdd[j] = qdd_s[j] * v * v;
        /* the weave's joint rates, worst case of its three axes */
        qw_v[j] = fabs(S->Jt_pinv_t[j]) * wv[0] + fabs(S->Jt_pinv_us[j]) * wv[1] + fabs(S->Jt_pinv_ns[j]) * wv[2];
        qw_a[j] = fabs(S->Jt_pinv_t[j]) * wa[0] + fabs(S->Jt_pinv_us[j]) * wa[1] + fabs(S->Jt_pinv_ns[j]) * wa[2];
    }
    double tau[WT_MAX_JOINTS], Mqd[WT_MAX_JOINTS], Mw[WT_MAX_JOINTS];
    wt_dyn_ws_f64 ws;
    if (wt_dyn_prepare_f64(dm, q, qd, &ws) != WT_OK || wt_dyn_inverse_f64(dm, &ws, qdd, WT_DYN_VELOCITY | WT_DYN_GRAVITY, tau) != WT_OK ||
        wt_dyn_inverse_f64(dm, &ws, S->qd, 0u, Mqd) != WT_OK || wt_dyn_inverse_f64(dm, &ws, qw_a, 0u, Mw) != WT_OK) {
        for (int j = 0; j < n; ++j) L->vel_frac[j] = L->volt_frac[j] = INFINITY;
        return;
    }
    for (int j = 0; j < n; ++j) {
        const wt_motor *m = &r->j[j].motor;
        const double qd_max = r->j[j].qd_max;
        L->vel_frac[j] = (fabs(qd[j]) + qw_v[j]) / qd_max;
        if (!(fabs((double)m->gear) > 0.0)) {
            L->volt_frac[j] = 0.0;
            continue;
        }
        const double kk = (double)m->gear * m->kM_Nm_per_A, A = m->R_ohm / kk, E = (double)m->gear * m->kw_V_s_per_rad;
        const double sgn = qd[j] > 0 ? 1.0 : qd[j] < 0 ? -1.0 : 0.0;
        const double u = A * (tau[j] + m->kv * qd[j] + m->coulomb * sgn) + E * qd[j];
        /* what the ramps and the weave can add on top, whatever their phase */
        const double extra = A * (fabs(Mqd[j]) * a_ramp + fabs(Mw[j]) + (sgn == 0.0 ? m->coulomb : 0.0) +
                                  m->kv * qw_v[j]) + fabs(E) * qw_v[j];
        L->volt_frac[j] = (fabs(u) + extra) / m->supply_V;
    }
}

/* The highest speed <= v at which the sample stays within both budgets: the
 * load grows with v (velocities linearly, voltages up to quadratically), so
 * scan, then bisect the first crossing. 0 if even v -> 0 does not fit. */
double wt_plan_ramp_speed(double a, double j, double d)
{
    if (!(d > 0.0)) return 0.0;
    if (!(a > 0.0) || !(j > 0.0)) return INFINITY;
    const double s1 = a * a * a / (6.0 * j * j), v1 = a * a / (2.0 * j);
    if (d <= s1) {
        const double t = cbrt(6.0 * d / j);
        return 0.5 * j * t * t;
    }
    return sqrt(v1 * v1 + 2.0 * a * (d - s1));
}

/* The speed the time law can have at s: the cruise speed v, less in the
 * ramps from and to rest at the seam's segment bounds (the travel stops at
 * each, wt_travel_plan_seam; the last bound moves with an overlap). */
static double speed_at(const wt_host_job *hj, double v, double s)
{
    const wt_seam_f32 *sm = &hj->seam;
    const uint32_t nseg = wt_seam_segments_f32(sm);
    const double a = hj->job.travel.a_m_s2, j = hj->job.travel.j_m_s3, ov = hj->job.overlap_m;
    for (uint32_t k = 0; k < nseg; ++k) {
        float s0, len;
        int link;
        if (wt_seam_segment_f32(sm, k, &s0, &len, &link) != WT_OK) return v;
        const double e = (double)s0 + len + (k + 1 == nseg ? ov : 0.0);
        if (s <= e || k + 1 == nseg) return fmin(v, fmin(wt_plan_ramp_speed(a, j, s - s0), wt_plan_ramp_speed(a, j, e - s)));
    }
    return v;
}

static double sample_vmax(const wt_robot *r, const wt_dyn_model_f64 *dm, const plan_sample *S, const double qdd_s[], double v,
                          double a_ramp, const double wv[3], const double wa[3], const wt_plan_opts *o)
{
    const int n = r->n;
    plan_load L;
    double lo = 0.0, hi = -1.0;
    for (int i = 0; i <= 32; ++i) {
        const double vv = v * i / 32.0;
        sample_load(r, dm, S, qdd_s, vv, a_ramp, wv, wa, &L);
        int ok = 1;
        for (int j = 0; j < n; ++j)
            if (L.vel_frac[j] > o->vel_frac || L.volt_frac[j] > o->volt_frac) ok = 0;
        if (!ok) { hi = vv; break; }
        lo = vv;
    }
    if (hi < 0.0) return v;
    if (hi == 0.0) return 0.0;
    for (int it = 0; it < 30; ++it) {
        const double mid = 0.5 * (lo + hi);
        sample_load(r, dm, S, qdd_s, mid, a_ramp, wv, wa, &L);
        int ok = 1;
        for (int j = 0; j < n; ++j)
            if (L.vel_frac[j] > o->vel_frac || L.volt_frac[j] > o->volt_frac) ok = 0;
        if (ok) lo = mid;
        else hi = mid;
    }
    return lo;
}

/* Reach in every task dimension: a position coordinate the robot does not
 * track must still be where the seam needs it. Returns the axis (0..2) of
 * the worst deviation beyond tol, or -1. */
static int untracked_dev(const wt_robot *r, const float q[], const float Tt[16], double tol, double *dev)
{
    int tracked[3] = { 0, 0, 0 };
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] < 3) tracked[r->task_rows[k]] = 1;
    float T[16];
    if (wt_fk_f32(r, q, T) != WT_OK) return -1;
    int worst = -1;
    *dev = 0.0;
    for (int a = 0; a < 3; ++a) {
        if (tracked[a]) continue;
        const double e = fabs((double)T[4 * a + 3] - (double)Tt[4 * a + 3]);
        if (e > tol && e > *dev) { *dev = e; worst = a; }
    }
    return worst;
}

/* The joint that blocked the IK at a limit (at_limit bits), or the joint
 * nearest its limit. */
static int limit_joint(const wt_robot *r, const wt_ik_result *res)
{
    for (int j = 0; j < r->n; ++j)
        if (res->at_limit >> j & 1u) return j;
    int best = 0;
    double dmin = INFINITY;
    for (int j = 0; j < r->n; ++j) {
        const double d = fmin(res->q[j] - r->j[j].q_min, r->j[j].q_max - res->q[j]);
        if (d < dmin) { dmin = d; best = j; }
    }
    return best;
}

/* Windows for speed_auto: merge the infeasible samples into stretches. */
static int add_window(wt_plan_result *res, double s0, double s1, double v)
{
    if (res->nwin > 0 && s0 <= res->win[res->nwin - 1].s1_m) {
        wt_plan_window *w = &res->win[res->nwin - 1];
        w->s1_m = fmax(w->s1_m, s1);
        w->v_m_s = fmin(w->v_m_s, v);
        return 0;
    }
    if (res->nwin == WT_PLAN_MAX_WIN) return -1;
    res->win[res->nwin++] = (wt_plan_window){ s0, s1, v };
    return 0;
}


/* The plan time τ at which the unscaled plan reaches s (bisection). */
static double plan_time_at(const wt_travel_f32 *tr, double s)
{
    double lo = 0.0, hi = tr->plan_total_s;
    for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        wt_travel_state_f32 st;
        if (wt_travel_eval_f32(tr, (float)mid, &st) != WT_OK) break;
        if ((double)st.s_m < s) lo = mid;
        else hi = mid;
    }
    return hi;
}

/* The planner's stretches (in s) as time-scaling windows (in real time): in
 * each the rate falls to r = v_w/v (2 % below, for the tracking's own
 * corrections) before the stretch starts, holds across it and rises after
 * it, over T = max(π v(1−r)/(2a), π sqrt(v(1−r)/(2j)), 50 ms) — so the
 * scaling adds at most the ramps' own a and j (wt_travel.h). Stretches whose
 * windows would overlap are merged (the lower speed). */
static int make_scale(const wt_host_job *hj, wt_plan_result *res)
{
    wt_travel_f32 tr;
    if (wt_travel_plan_seam_f32(&tr, &hj->job.travel, &hj->seam, hj->job.overlap_m) != WT_OK) return -1;
    const double v = hj->job.travel.v_m_s, a = hj->job.travel.a_m_s2, j = hj->job.travel.j_m_s3;
    wt_plan_window win[WT_PLAN_MAX_WIN];
    int nw = res->nwin;
    memcpy(win, res->win, sizeof win);
    double fall0[WT_PLAN_MAX_WIN], T[WT_PLAN_MAX_WIN], hold[WT_PLAN_MAX_WIN], rate[WT_PLAN_MAX_WIN];
    for (int merged = 1; merged;) {
        merged = 0;
        for (int k = 0; k < nw; ++k) {
            rate[k] = fmin(1.0, 0.98 * win[k].v_m_s / v);
            const double d = 1.0 - rate[k];
            T[k] = fmax(fmax(M_PI * v * d / (2 * a), M_PI * sqrt(v * d / (2 * j))), 0.05);
            const double ta = plan_time_at(&tr, win[k].s0_m), tb = plan_time_at(&tr, win[k].s1_m);
            fall0[k] = fmax(0.0, ta - T[k] * (1 + rate[k]) / 2); /* plan time the fall begins */
            hold[k] = (tb - ta) / rate[k];
            /* the rise covers T (1 + r)/2 of plan time after tb */
            if (k > 0 && fall0[k] < plan_time_at(&tr, win[k - 1].s1_m) + T[k - 1] * (1 + rate[k - 1]) / 2) {
                win[k - 1].s1_m = win[k].s1_m;
                win[k - 1].v_m_s = fmin(win[k - 1].v_m_s, win[k].v_m_s);
                memmove(&win[k], &win[k + 1], (size_t)(nw - k - 1) * sizeof win[0]);
                --nw;
                merged = 1;
                break;
            }
        }
    }
    memset(&res->scale, 0, sizeof res->scale);
    double lost = 0.0;
    res->scaled_s = 0.0;
    for (int k = 0; k < nw; ++k) {
        wt_travel_window_f32 *w = &res->scale.w[k];
        w->t0_s = (float)(fall0[k] + lost);
        w->ramp_s = (float)T[k];
        w->hold_s = (float)hold[k];
        w->rate = (float)rate[k];
        lost += (1.0 - rate[k]) * (T[k] + hold[k]);
        res->scaled_s += 2 * T[k] + hold[k];
    }
    res->scale.n = (uint32_t)nw;
    res->nwin = nw;
    memcpy(res->win, win, sizeof win);
    return wt_travel_set_scale_f32(&tr, &res->scale) == WT_OK ? 0 : -1;
}

int wt_plan_check(wt_host_job *hj, const wt_robot_desc *d, const wt_plan_opts *o, wt_plan_result *res)
{
    res_init(res);
    const wt_robot *r = &d->robot;
    const int n = r->n;
    const double L = hj->length_m, v = hj->job.travel.v_m_s, a_ramp = hj->job.travel.a_m_s2;
    double h = o->step_m > 0 ? o->step_m : 0.005;
    if (L / 100.0 < h) h = L / 100.0;
    if (h < 1e-4) h = 1e-4;
    const long npts = (long)ceil(L / h) + 1; /* bounded by the 10 h cap of wt_host_job_prepare */
    const wt_torch_cfg_f32 *t0 = &hj->torch_seam, *t1 = &hj->job.torch;
    const int torch_turned = t0->work_rad != t1->work_rad || t0->travel_rad != t1->travel_rad || t0->bisect != t1->bisect;
    char cerr[sizeof res->reason];
    if (r->task_dim == 6 && wt_seam_check_stops(&hj->seam, &hj->job.torch, cerr, sizeof cerr)) /* cad: corners */
        return refuse(res, "corner", -1, NAN, "%s", cerr);
    wt_dyn_model_f64 dm;
    if (wt_dyn_model_init_f64(&dm, r, WT_DYN_TRUE) != WT_OK)
        return refuse(res, "reach", -1, NAN, "the robot's dynamic model cannot be built");
    double wv[3], wa[3];
    weave_peaks(hj, wv, wa);
    wt_ik_config cold, warm, deep;
    wt_ik_default_config(&cold);
    wt_ik_tracking_config(&warm, 50);
    /* along the seam the arm cannot jump to another branch of its IK */
    wt_ik_tracking_config(&deep, 500);
    float q[WT_MAX_JOINTS];
    for (int j = 0; j < n; ++j) q[j] = o->q_start ? o->q_start[j] : r->j[j].q_home;
    wt_ik_path path;
    plan_sample ring[3];
    res->min_manip = INFINITY; /* NAN again if no sample was judged */
    double vmax_all = INFINITY, first_bad_s = NAN;
    int first_bad_joint = -1, bad_open = 0;
    const char *first_bad_kind = NULL;
    double win_s0 = 0, win_v = INFINITY, u_at_first = 0, need_at_first = 0, lim_at_first = 0, v_at_first = v;
    for (long k = 0; k <= npts; ++k) {
        /* solve sample k (if any), then judge sample k − 1 with its neighbours */
        if (k < npts) {
            double s = k == npts - 1 ? L : k * h;
            if (s > L) s = L;
            plan_sample *S = &ring[k % 3];
            S->s = s;
            wt_seam_point_f32 pt;
            wt_torch_target_f32 tg;
            if (wt_seam_eval_f32(&hj->seam, (float)s, &pt) != WT_OK ||
                (o->target ? o->target(o->target_user, hj, s, &pt, &tg) != 0
                           : (wt_torch_target_at_f32(&pt, &hj->job.torch, 1.0f, 0.0f, NULL, &tg) != WT_OK ||
                              (r->task_dim == 6 && wt_torch_spin_apply_f32(&hj->job.spin, (float)s, 1.0f, 0.0f, &tg, NULL) != WT_OK))))
                return refuse(res, "seam", -1, s, "the seam cannot be evaluated at s = %.4f m", s);
            for (int a = 0; a < 3; ++a) S->p[a] = tg.T[4 * a + 3];
            wt_ik_result ir;
            wt_status st;
            float qpred[WT_MAX_JOINTS];
            if (k == 0) {
                st = wt_ik_solve_f32(r, &cold, tg.T, q, &ir, NULL, 0);
                if (st == WT_OK) {
                    wt_ik_path_start(&path, n, ir.q);
                    memcpy(hj->job.q_start, ir.q, sizeof hj->job.q_start);
                }
            } else {
                st = wt_ik_path_step(&path, r, &warm, 1.0f, tg.T, qpred, &ir, NULL, 0);
                if (st != WT_OK) {
                    st = wt_ik_solve_f32(r, &deep, tg.T, qpred, &ir, NULL, 0);
                    if (st == WT_OK) wt_ik_path_push(&path, 1.0f, ir.q);
                }
            }
            if (st != WT_OK && (ir.at_limit || st == WT_E_RANGE)) {
                const int j = limit_joint(r, &ir);
                return refuse(res, "joint-limit", j, s,
                              "unreachable: seam point s = %.4f m of %.4f m at (%.4f, %.4f, %.4f) m: %s, joint %s at its "
                              "limit [%.4g, %.4g] %s, best distance %.3g m%s",
                              s, L, S->p[0], S->p[1], S->p[2], wt_status_str(st), jname(d, j), (double)r->j[j].q_min,
                              (double)r->j[j].q_max, r->j[j].type == WT_JOINT_REVOLUTE ? "rad" : "m", (double)ir.err_pos_m,
                              r->task_dim == 6 ? " (torch pose)" : "");
            }
            if (st != WT_OK)
                return refuse(res, "reach", -1, s,
                              "unreachable: seam point s = %.4f m of %.4f m at (%.4f, %.4f, %.4f) m: %s, best distance %.3g m%s",
                              s, L, S->p[0], S->p[1], S->p[2], wt_status_str(st), (double)ir.err_pos_m,
                              r->task_dim == 6 ? " (torch pose)" : "");
            memcpy(S->q, ir.q, sizeof S->q);
            double dev;
            const int ax = untracked_dev(r, S->q, tg.T, o->plane_tol_m, &dev);
            if (ax >= 0)
                return refuse(res, "dimension", -1, s,
                              "seam point s = %.4f m at (%.4f, %.4f, %.4f) m is %.4f m off in %c, a dimension %s does "
                              "not track (task rows: %d): the seam must lie in its reach within %.4g m",
                              s, S->p[0], S->p[1], S->p[2], dev, "xyz"[ax], d->name, r->task_dim, o->plane_tol_m);
            if (r->task_dim < 6 && torch_turned) {
                /* the torch is carried as mounted: the axis asked for against the seam's own */
                wt_torch_target_f32 tg0;
                if (wt_torch_target_at_f32(&pt, &hj->torch_seam, 1.0f, 0.0f, NULL, &tg0) != WT_OK)
                    return refuse(res, "seam", -1, s, "the seam cannot be evaluated at s = %.4f m", s);
                const double c = (double)tg0.T[2] * tg.T[2] + (double)tg0.T[6] * tg.T[6] + (double)tg0.T[10] * tg.T[10];
                const double ang = acos(c > 1 ? 1 : c < -1 ? -1 : c);
                if (ang > o->orient_tol_rad)
                    return refuse(res, "orientation", -1, s,
                                  "seam point s = %.4f m at (%.4f, %.4f, %.4f) m: the torch angles asked for turn the torch "
                                  "axis %.1f deg from the seam's own, but %s does not track orientation (task rows: %d): it "
                                  "carries the torch as mounted (tolerance %.1f deg); leave --torch out",
                                  s, S->p[0], S->p[1], S->p[2], ang * 180 / M_PI, d->name, r->task_dim,
                                  o->orient_tol_rad * 180 / M_PI);
            }
            if (sample_rates(r, &tg, &pt, S) != 0)
                return refuse(res, "reach", -1, s, "the Jacobian cannot be evaluated at s = %.4f m", s);
            if (S->sigma < res->min_manip) {
                res->min_manip = S->sigma;
                res->min_manip_s_m = s;
            }
        }
        if (k == 0 || o->reach_only) continue;
        /* judge sample k − 1: q'' from its neighbours (one-sided at the ends) */
        const long c = k - 1;
        const plan_sample *S = &ring[c % 3];
        const plan_sample *Sp = c > 0 ? &ring[(c - 1) % 3] : S;
        const plan_sample *Sn = k < npts ? &ring[k % 3] : S;
        double qdd_s[WT_MAX_JOINTS];
        const double ds = Sn->s - Sp->s;
        for (int j = 0; j < n; ++j) qdd_s[j] = ds > 0 ? (Sn->qd[j] - Sp->qd[j]) / ds : 0.0;
        /* the speed the time law can have here: the cruise speed, or less in
         * the ramps from and to rest */
        const double v_s = speed_at(hj, v, S->s);
        plan_load Ld;
        sample_load(r, &dm, S, qdd_s, v_s, a_ramp, wv, wa, &Ld);
        int bad = -1;
        double worst = 0;
        const char *why = NULL;
        for (int j = 0; j < n; ++j) {
            const double fv = Ld.vel_frac[j] / o->vel_frac, fu = Ld.volt_frac[j] / o->volt_frac;
            res->qd_peak_frac = fmax(res->qd_peak_frac, Ld.vel_frac[j]);
            res->u_peak_frac = fmax(res->u_peak_frac, Ld.volt_frac[j]);
            if (fv > 1.0 && fv > worst) { worst = fv; bad = j; why = "velocity"; }
            if (fu > 1.0 && fu > worst) { worst = fu; bad = j; why = "voltage"; }
        }
        if (bad >= 0) {
            const double vf = sample_vmax(r, &dm, S, qdd_s, v_s, a_ramp, wv, wa, o); /* < v_s <= v */
            vmax_all = fmin(vmax_all, vf);
            if (isnan(first_bad_s)) {
                first_bad_s = S->s;
                first_bad_joint = bad;
                first_bad_kind = why;
                v_at_first = v_s;
                need_at_first = !strcmp(why, "velocity") ? Ld.vel_frac[bad] * r->j[bad].qd_max : Ld.volt_frac[bad] * r->j[bad].motor.supply_V;
                lim_at_first = !strcmp(why, "velocity") ? o->vel_frac * r->j[bad].qd_max : o->volt_frac * r->j[bad].motor.supply_V;
                u_at_first = vf;
            }
            if (!bad_open) { bad_open = 1; win_s0 = Sp->s; win_v = vf; }
            else win_v = fmin(win_v, vf);
        } else if (bad_open) {
            bad_open = 0;
            if (add_window(res, win_s0, S->s, win_v) != 0)
                return refuse(res, "velocity", first_bad_joint, first_bad_s,
                              "more than %d stretches of the seam would have to be slowed", WT_PLAN_MAX_WIN);
        }
    }
    if (bad_open && add_window(res, win_s0, L, win_v) != 0)
        return refuse(res, "velocity", first_bad_joint, first_bad_s, "more than %d stretches of the seam would have to be slowed",
                      WT_PLAN_MAX_WIN);
    (void)u_at_first;
    if (!(res->min_manip < INFINITY)) res->min_manip = NAN;
    /* the singularity first: near it the joint rates are only its symptom */
    if (!o->reach_only && res->min_manip < o->manip_min) {
        char msg[sizeof res->reason - 16];
        snprintf(msg, sizeof msg,
                 "the seam passes near a singularity: manipulability (σ_min of the task Jacobian) %.4g at s = %.4f m, "
                 "below %.4g (the law damps there and loses exactness)",
                 res->min_manip, res->min_manip_s_m, o->manip_min);
        if (!o->singular_warn) return refuse(res, "singular", -1, res->min_manip_s_m, "%s", msg);
        snprintf(res->reason, sizeof res->reason, "warning: %s", msg);
    }
    if (!isnan(first_bad_s)) {
        res->max_feasible_speed_m_s = vmax_all;
        const int j = first_bad_joint;
        const int vel = !strcmp(first_bad_kind, "velocity");
        const wt_weave_cfg_f32 *wv_cfg = &hj->job.weave;
        if (!(vmax_all > 0.0) && wv_cfg->shape != WT_WEAVE_NONE) {
            /* infeasible at any travel speed: the weave itself */
            const double f_hz = wv_cfg->freq_hz > 0.0f ? (double)wv_cfg->freq_hz : v / (double)wv_cfg->length_m;
            res->nwin = 0;
            res->max_feasible_speed_m_s = NAN;
            return refuse(res, "weave", j, first_bad_s,
                          "the weave (%s, amplitude %.4g m, %.3g Hz) alone would need %.4g %s on joint %s at s = %.4f m "
                          "(budget %.4g %s = %.0f %% of its %s) at any travel speed: reduce amp= or freq=",
                          wt_weave_shape_str(wv_cfg->shape), (double)wv_cfg->amplitude_m, f_hz, need_at_first,
                          vel ? unit_v(r, j) : "V", jname(d, j), first_bad_s, lim_at_first, vel ? unit_v(r, j) : "V",
                          100 * (vel ? o->vel_frac : o->volt_frac), vel ? "vel_max" : "supply");
        }
        if (!o->speed_auto || !(vmax_all > 0.0)) {
            res->nwin = 0;
            return refuse(res, first_bad_kind, j, first_bad_s,
                          "at %.4g m/s%s joint %s would need %.4g %s at s = %.4f m (budget %.4g %s = %.0f %% of its %s); the "
                          "highest feasible speed for this seam is %.4g m/s (%.2f mm/s)%s",
                          v, v_at_first < v ? " (less there: a ramp)" : "", jname(d, j), need_at_first, vel ? unit_v(r, j) : "V", first_bad_s, lim_at_first,
                          vel ? unit_v(r, j) : "V", 100 * (vel ? o->vel_frac : o->volt_frac), vel ? "vel_max" : "supply",
                          vmax_all, 1e3 * vmax_all, vmax_all > 0.0 ? " (or --speed-limit auto)" : "");
        }
        if (make_scale(hj, res) != 0)
            return refuse(res, first_bad_kind, j, first_bad_s, "the time law cannot be slowed at s = %.4f m", first_bad_s);
        res->v_min_m_s = INFINITY;
        for (int w = 0; w < res->nwin; ++w) res->v_min_m_s = fmin(res->v_min_m_s, res->win[w].v_m_s);
        res->joint = j;
        res->s_m = first_bad_s;
        res->kind = first_bad_kind;
        /* where and by how much, for the summary */
        char msg[sizeof res->reason];
        int len = snprintf(msg, sizeof msg, "slowed in %d stretch%s (%s of joint %s first at s = %.4f m):", res->nwin,
                           res->nwin == 1 ? "" : "es", vel ? "the velocity limit" : "the supply voltage", jname(d, j),
                           first_bad_s);
        for (int w = 0; w < res->nwin && len > 0 && len < (int)sizeof msg - 64; ++w)
            len += snprintf(msg + len, sizeof msg - (size_t)len, "%s s = %.4f..%.4f m to %.2f mm/s", w ? ";" : "",
                            res->win[w].s0_m, res->win[w].s1_m, 1e3 * 0.98 * res->win[w].v_m_s);
        if (res->reason[0]) {
            const size_t l0 = strlen(res->reason);
            snprintf(res->reason + l0, sizeof res->reason - l0, "; %s", msg);
        } else {
            snprintf(res->reason, sizeof res->reason, "%s", msg);
        }
    }
    hj->job.has_q_start = 1;
    return 0;
}

/* ---------------------------------------------------------------- configurations */

int wt_plan_config_parse(const char *spec, wt_plan_config *c, char *err, size_t errlen)
{
    c->elbow = c->wrist = 0;
    char buf[128];
    if (!spec || !spec[0] || strlen(spec) >= sizeof buf) {
        snprintf(err, errlen, "--config: expected elbow=up|down,wrist=noflip|flip");
        return -1;
    }
    snprintf(buf, sizeof buf, "%s", spec);
    for (char *save = NULL, *w = strtok_r(buf, ", ", &save); w; w = strtok_r(NULL, ", ", &save)) {
        char *eq = strchr(w, '=');
        const char *val = eq ? eq + 1 : "";
        if (eq) *eq = '\0';
        int *dst = !strcmp(w, "elbow") ? &c->elbow : !strcmp(w, "wrist") ? &c->wrist : NULL;
        int v = 0;
        if (dst == &c->elbow) v = !strcmp(val, "up") ? 1 : !strcmp(val, "down") ? -1 : 0;
        if (dst == &c->wrist) v = !strcmp(val, "noflip") ? 1 : !strcmp(val, "flip") ? -1 : 0;
        if (!dst || !v) {
            snprintf(err, errlen, "--config: '%s%s%s': expected elbow=up|down or wrist=noflip|flip", w, eq ? "=" : "", val);
            return -1;
        }
        if (*dst) {
            snprintf(err, errlen, "--config: %s given twice", w);
            return -1;
        }
        *dst = v;
    }
    return 0;
}

void wt_plan_config_of(const wt_robot *r, const float q[], wt_plan_config *c)
{
    c->elbow = c->wrist = 0;
    if (r->n != 6) return;
    float F[WT_MAX_JOINTS + 2][16];
    if (wt_fk_frames_f32(r, q, F) != WT_OK) return;
    /* shoulder: frame 1's origin (on joint 2's axis), elbow: frame 2's (on
     * joint 3's), wrist centre: frame 4's (on joint 5's) */
    const float *sh = F[1], *el = F[2], *wc = F[4];
    const double ax = wc[3] - sh[3], ay = wc[7] - sh[7], az = wc[11] - sh[11];
    const double ex = el[3] - sh[3], ey = el[7] - sh[7], ez = el[11] - sh[11];
    const double L2 = ax * ax + ay * ay + az * az;
    const double u = L2 > 0 ? (ex * ax + ey * ay + ez * az) / L2 : 0.0;
    c->elbow = ez - u * az >= 0.0 ? 1 : -1;
    const double h5 = r->j[4].q_home;
    c->wrist = (q[4] >= 0.0f) == (h5 >= 0.0) ? 1 : -1;
}

int wt_plan_config_seed(wt_host_job *hj, const wt_robot_desc *d, const wt_plan_config *c, float q[], char *err,
                        size_t errlen)
{
    const wt_robot *r = &d->robot;
    if (r->n != 6) {
        snprintf(err, errlen, "--config: %s has %d axes; named configurations are for six", d->name, r->n);
        return -1;
    }
    wt_seam_point_f32 pt;
    wt_torch_target_f32 tg;
    if (wt_seam_eval_f32(&hj->seam, 0.0f, &pt) != WT_OK || wt_torch_target_at_f32(&pt, &hj->job.torch, 0.0f, 0.0f, NULL, &tg) != WT_OK) {
        snprintf(err, errlen, "--config: the seam's start cannot be evaluated");
        return -1;
    }
    wt_ik_config ik;
    wt_ik_default_config(&ik);
    ik.dls.restarts = 0; /* each seed gives its own branch */
    double best = INFINITY;
    /* seeds: home with joints 1, 2, 3 and 5 spread over their ranges */
    for (int i = 0; i < 81; ++i) {
        float seed[WT_MAX_JOINTS];
        for (int j = 0; j < 6; ++j) seed[j] = r->j[j].q_home;
        const int idx[4] = { 0, 1, 2, 4 };
        int code = i;
        for (int k = 0; k < 4; ++k) {
            const int jj = idx[k], step = code % 3;
            code /= 3;
            const double lo = fmax(r->j[jj].q_min, -M_PI), hi = fmin(r->j[jj].q_max, M_PI);
            seed[jj] = (float)(lo + (hi - lo) * (0.2 + 0.3 * step));
        }
        wt_ik_result res;
        if (wt_ik_solve_f32(r, &ik, tg.T, seed, &res, NULL, 0) != WT_OK) continue;
        wt_plan_config got;
        wt_plan_config_of(r, res.q, &got);
        if ((c->elbow && got.elbow != c->elbow) || (c->wrist && got.wrist != c->wrist)) continue;
        double dist = 0;
        for (int j = 0; j < 6; ++j) dist += fabs((double)res.q[j] - r->j[j].q_home);
        if (dist < best) {
            best = dist;
            memcpy(q, res.q, sizeof(float) * 6);
        }
    }
    if (best < INFINITY) return 0;
    snprintf(err, errlen, "--config: no joint solution at the seam's start (%.4f, %.4f, %.4f) m has elbow=%s%s%s", (double)tg.T[3],
             (double)tg.T[7], (double)tg.T[11], c->elbow > 0 ? "up" : c->elbow < 0 ? "down" : "any",
             c->wrist ? ", wrist=" : "", c->wrist > 0 ? "noflip" : c->wrist < 0 ? "flip" : "");
    return -1;
}
