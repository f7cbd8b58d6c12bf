/* summary.c — a run's records and its summary: the errors against the
 * simulator's truth, the statistics (NaN where nothing was measured), the
 * table and the JSON object (run.h, docs/run.md). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "job_sim.h"
#include "json.h"
#include "run.h"
#include "spinplan.h"
#include "transport.h"
#include "wt_kin.h"
#include "wt_linalg.h"

void wt_run_summary_init(wt_run_summary *s)
{
    memset(s, 0, sizeof *s);
    double *nan_fields[] = { &s->pos_err_rms_m, &s->pos_err_max_m, &s->ori_err_rms_rad, &s->ori_err_max_rad,
                             &s->speed_err_rel, &s->sat_time_s, &s->ik_iter_mean, &s->ik_iter_max,
                             &s->cycle_us_p50, &s->cycle_us_p99, &s->cycle_us_max, &s->deadline_misses,
                             &s->force_err_rms_N, &s->force_err_max_N, &s->weld_time_s, &s->sim_time_s,
                             &s->wall_s, &s->length_m, &s->s_m, &s->max_feasible_speed_m_s,
                             &s->min_manipulability, &s->speed_scaled_s, &s->speed_min_m_s, &s->seam_err_rms_m,
                             &s->seam_err_max_m, &s->seam_err_converge_s, &s->correction_max_m, &s->sensor_profiles,
                             &s->sensor_features, &s->sensor_rejected, &s->sensor_dropped, &s->spin_min_deg,
                             &s->spin_max_deg, &s->axis_err_rms_rad, &s->axis_err_max_rad, &s->min_limit_margin_rad };
    for (size_t i = 0; i < sizeof nan_fields / sizeof nan_fields[0]; ++i) *nan_fields[i] = NAN;
}

int wt_run_log_push(wt_run_log *L, const wt_run_rec *r)
{
    if (L->n == L->cap) {
        const size_t cap = L->cap ? 2 * L->cap : 65536;
        wt_run_rec *v = realloc(L->v, cap * sizeof *v);
        if (!v) return -ENOMEM;
        L->v = v;
        L->cap = cap;
    }
    L->v[L->n++] = *r;
    return 0;
}

/* Errors of one record against its setpoint (the true TCP), in every
 * position dimension, tracked or not: a planar robot's reference carries
 * the seam's z, so a torch out of its seam's plane shows here. */
static void rec_errors(const wt_robot *r, wt_run_rec *rec)
{
    double e2 = 0;
    for (int k = 0; k < 3; ++k) {
        const double e = rec->p_true[k] - rec->tm.p_des_m[k];
        e2 += e * e;
    }
    rec->err_pos_m = sqrt(e2);
    rec->err_rot_rad = 0;
    if (r->task_dim == 6) {
        /* angle of R_desᵀ R_true, from its log (well conditioned near 0,
         * unlike acos of the trace with a float R_des) */
        double E[16] = { 0 };
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                double v = 0;
                for (int k = 0; k < 3; ++k) v += (double)rec->tm.R_des[3 * k + a] * rec->R_true[3 * k + b];
                E[4 * a + b] = v;
            }
        E[15] = 1;
        double rv[3];
        wt_rotvec_from_tf_f64(E, rv);
        rec->err_rot_rad = wt_norm3_f64(rv);
        /* the torch axis: E's z column against z (angle from atan2, good near 0) */
        const double c = E[10], sn = sqrt(E[2] * E[2] + E[6] * E[6]);
        rec->err_axis_rad = atan2(sn, c);
    }
}

void wt_run_rec_make(const wt_robot *r, const wt_ctl_telemetry *tm, const double q[], const double qd[],
                     double normal_force_N, wt_run_rec *rec)
{
    memset(rec, 0, sizeof *rec);
    rec->tm = *tm;
    rec->force_true_N = normal_force_N;
    rec->limit_margin_rad = wt_spinplan_margin(r, q);
    /* σ_min of the task Jacobian at the true joints (what the law damps, and
     * the planner's measure, host/plan.h); other robots: the planner's */
    rec->manip = r->task_dim == 6 && r->n == 6 ? wt_spinplan_sigma_min(r, q) : NAN;
    double J[36], T[16];
    if (wt_jacobian_f64(r, q, J, T) == WT_OK) {
        const int n = r->n;
        for (int k = 0; k < 3; ++k) {
            rec->p_true[k] = T[4 * k + 3];
            for (int l = 0; l < 3; ++l) rec->R_true[3 * k + l] = T[4 * k + l];
            double v = 0;
            for (int j = 0; j < n; ++j) v += J[k * n + j] * qd[j];
            rec->v_true[k] = v;
        }
    }
    rec_errors(r, rec);
}

static int cmp_d(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double pct(const double *v, size_t n, double p)
{
    size_t k = (size_t)ceil(p * (double)n);
    if (k < 1) k = 1;
    if (k > n) k = n;
    return v[k - 1];
}

/* Sums over the measured cycles. */
typedef struct {
    double se, emax, so, omax, sv, sf, fmax, sat, iters, sa, amax, margin, manip;
    size_t nw, nc, nf, ni;
    int imax;
    double t_weld0, t_weld1;
} sums_t;

static void add_weld_cycle(sums_t *a, const wt_run_rec *rec, double v_set, int force)
{
    const wt_ctl_telemetry *tm = &rec->tm;
    ++a->nw;
    a->se += rec->err_pos_m * rec->err_pos_m;
    if (rec->err_pos_m > a->emax) a->emax = rec->err_pos_m;
    a->so += rec->err_rot_rad * rec->err_rot_rad;
    if (rec->err_rot_rad > a->omax) a->omax = rec->err_rot_rad;
    a->sa += rec->err_axis_rad * rec->err_axis_rad;
    if (rec->err_axis_rad > a->amax) a->amax = rec->err_axis_rad;
    if (rec->limit_margin_rad < a->margin) a->margin = rec->limit_margin_rad;
    if (rec->manip < a->manip) a->manip = rec->manip;
    a->iters += tm->ik_iter;
    ++a->ni;
    if (tm->ik_iter > a->imax) a->imax = tm->ik_iter;
    if (rec->cruise) {
        double vt = 0, vd = 0;
        for (int k = 0; k < 3; ++k) {
            vt += rec->v_true[k] * rec->v_true[k];
            vd += (double)tm->v_des_m_s[k] * tm->v_des_m_s[k];
        }
        if (force) vd = v_set * v_set;
        const double e = (sqrt(vt) - sqrt(vd)) / v_set;
        a->sv += e * e;
        ++a->nc;
    }
    if (force) {
        const double fe = rec->force_true_N - tm->force_set_N;
        a->sf += fe * fe;
        if (fabs(fe) > a->fmax) a->fmax = fabs(fe);
        ++a->nf;
    }
}

static double rms(double sum2, size_t n) { return n ? sqrt(sum2 / (double)n) : NAN; }

static void cycle_times(const wt_run_log *L, wt_run_summary *s)
{
    double *cyc = malloc((L->n ? L->n : 1) * sizeof *cyc);
    if (!cyc) return;
    size_t n = 0;
    for (size_t i = 0; i < L->n; ++i)
        if (L->v[i].tm.exec_us > 0) cyc[n++] = L->v[i].tm.exec_us;
    if (n) {
        qsort(cyc, n, sizeof *cyc, cmp_d);
        s->cycle_us_p50 = pct(cyc, n, 0.5);
        s->cycle_us_p99 = pct(cyc, n, 0.99);
        s->cycle_us_max = cyc[n - 1];
    }
    free(cyc);
}

/* The travel speed between the ramps: from the end of the start ramp (the
 * first weld cycle counted, see below) to the start of the stop ramp (the
 * last cycle at the programmed speed; a weld slowed until its end: where
 * the setpoint's final descent begins), the time below the programmed
 * speed (time-scaling: run --speed-limit auto) and the lowest speed. Not
 * measured (NaN) without weld cycles past the start ramp (or in force mode,
 * which has no time law). */
static void speed_stats(const wt_host_job *hj, const wt_run_log *L, double period_s, wt_run_summary *s)
{
    const double v = hj->job.travel.v_m_s;
    if (hj->job.force_mode) return;
    size_t first = L->n, last = 0, last_cruise = L->n, descent = L->n;
    double prev = -1.0;
    for (size_t i = 0; i < L->n; ++i) {
        const wt_ctl_telemetry *tm = &L->v[i].tm;
        if (!L->v[i].weld) continue;
        if (first == L->n) first = i;
        last = i;
        if (tm->speed_set_m_s >= 0.999 * v) last_cruise = i;
        if (descent == L->n || tm->speed_set_m_s > prev) descent = i; /* a rise ends any descent */
        prev = tm->speed_set_m_s;
    }
    if (first == L->n) return;
    last = last_cruise != L->n ? last_cruise : descent;
    double below = 0, vmin = INFINITY;
    for (size_t i = first; i <= last; ++i) {
        const double sp = L->v[i].tm.speed_set_m_s;
        if (sp < 0.999 * v) below += period_s;
        if (sp < vmin) vmin = sp;
    }
    s->speed_scaled_s = below;
    s->speed_min_m_s = vmin;
}

void wt_run_summarise(const wt_robot *r, const wt_host_job *hj, const wt_run_log *L, double period_s,
                      wt_run_summary *s)
{
    const double v_set = hj->job.travel.v_m_s;
    const int force = hj->job.force_mode;
    sums_t a;
    memset(&a, 0, sizeof a);
    a.t_weld0 = a.t_weld1 = -1;
    a.margin = a.manip = INFINITY;
    /* the start ramp ends when the setpoint first reaches cruise speed, or
     * where it first stops rising short of it (a time law slowed from
     * within its ramp: run --speed-limit auto) */
    int past_ramp = 0;
    double set_prev = -1.0;
    for (size_t i = 0; i < L->n; ++i) {
        wt_run_rec *rec = &L->v[i];
        const wt_ctl_telemetry *tm = &rec->tm;
        const int welding = tm->phase == WT_PH_WELD && tm->state == WT_CTL_TRACKING;
        if (welding) {
            if (a.t_weld0 < 0) a.t_weld0 = tm->t_s;
            a.t_weld1 = tm->t_s;
        }
        if (welding && !force && (tm->speed_set_m_s >= 0.999 * v_set || (set_prev > 0.0 && tm->speed_set_m_s < set_prev)))
            past_ramp = 1;
        if (welding) set_prev = tm->speed_set_m_s;
        if (welding && force && tm->t_s - a.t_weld0 > 0.5) past_ramp = 1; /* force settled: 10/|λ| */
        rec->weld = (uint8_t)(welding && past_ramp);
        float psi = 0.0f;
        rec->spin_rad = wt_spin_eval_f32(&hj->job.spin, tm->s_m, &psi, NULL, NULL) == WT_OK ? psi : NAN;
        rec->cruise = (uint8_t)(rec->weld && fabs(tm->speed_set_m_s - v_set) <= 1e-3 * v_set);
        if (tm->state == WT_CTL_TRACKING || tm->state == WT_CTL_STOPPING || tm->state == WT_CTL_QUICK_STOP)
            if (tm->sat_now) a.sat += 1;
        if (rec->weld) add_weld_cycle(&a, rec, v_set, force);
    }
    s->pos_err_rms_m = rms(a.se, a.nw);
    s->pos_err_max_m = a.nw ? a.emax : NAN;
    s->ori_err_rms_rad = rms(a.so, a.nw);
    s->ori_err_max_rad = a.nw ? a.omax : NAN;
    s->speed_err_rel = rms(a.sv, a.nc);
    s->ik_iter_mean = a.ni ? a.iters / (double)a.ni : NAN;
    s->ik_iter_max = a.ni ? a.imax : NAN;
    s->force_err_rms_N = rms(a.sf, a.nf);
    s->force_err_max_N = a.nf ? a.fmax : NAN;
    speed_stats(hj, L, period_s, s);
    s->cycles = L->n;
    if (L->n) {
        s->sat_time_s = a.sat * period_s;
        s->weld_time_s = a.t_weld0 >= 0 ? a.t_weld1 - a.t_weld0 : 0; /* observed: no weld */
        s->sim_time_s = L->v[L->n - 1].tm.t_s;
    }
    s->length_m = hj->length_m;
    s->has_ori = r->task_dim == 6;
    if (s->has_ori) {
        s->axis_err_rms_rad = rms(a.sa, a.nw);
        s->axis_err_max_rad = a.nw ? a.amax : NAN;
        s->min_manipulability = a.nw && isfinite(a.manip) ? a.manip : NAN;
        wt_run_spin_range(hj, &s->spin_min_deg, &s->spin_max_deg);
    }
    s->min_limit_margin_rad = a.nw && isfinite(a.margin) ? a.margin : NAN;
    s->force_mode = force;
    cycle_times(L, s);
}

/* The workpiece's rigid motion M (world <- world) after the offset= and rot=
 * injections up to time t: an offset translates it, a rotation turns it
 * about its own (moved) placement origin. */
void wt_run_wp_motion(const wt_host_job *hj, const wt_inject inj[], int ninj, double t, double M[16])
{
    wt_tf_identity_f64(M);
    int done[WT_RUN_MAX_INJECT] = { 0 };
    for (int step = 0; step < ninj; ++step) {
        /* the earliest not yet applied, in time order */
        int b = -1;
        for (int k = 0; k < ninj; ++k)
            if (!done[k] && (inj[k].kind == WT_INJ_OFFSET || inj[k].kind == WT_INJ_ROT) && inj[k].t_s <= t &&
                (b < 0 || inj[k].t_s < inj[b].t_s))
                b = k;
        if (b < 0) break;
        done[b] = 1;
        double D[16], z[3] = { 0, 0, 0 };
        if (inj[b].kind == WT_INJ_OFFSET) {
            wt_tf_from_pose_f64(inj[b].v, z, D);
        } else {
            /* about o = M·c, c the seam's placement origin: D = T(o) R T(−o) */
            double o[3];
            for (int a = 0; a < 3; ++a)
                o[a] = M[4 * a] * hj->seam.pw[0] + M[4 * a + 1] * hj->seam.pw[1] + M[4 * a + 2] * hj->seam.pw[2] + M[4 * a + 3];
            wt_tf_from_pose_f64(z, inj[b].v, D);
            for (int a = 0; a < 3; ++a) D[4 * a + 3] = o[a] - (D[4 * a] * o[0] + D[4 * a + 1] * o[1] + D[4 * a + 2] * o[2]);
        }
        double N[16];
        wt_tf_mul_f64(D, M, N);
        memcpy(M, N, sizeof N);
    }
}

void wt_run_seam_errors(const wt_host_job *hj, const wt_inject inj[], int ninj, const wt_run_log *L, wt_run_summary *s)
{
    if (isfinite(s->seam_err_rms_m)) return; /* measured against the simulated actual part (host/seamtrack.h) */
    double se = 0, emax = 0;
    size_t n = 0;
    double M[16];
    double t_last = -1;
    for (size_t i = 0; i < L->n; ++i) {
        const wt_run_rec *rec = &L->v[i];
        if (!rec->weld) continue;
        if (rec->tm.t_s != t_last) wt_run_wp_motion(hj, inj, ninj, rec->tm.t_s, M);
        t_last = rec->tm.t_s;
        double e2 = 0;
        if (hj->job.force_mode) {
            /* along a contact edge the reference is the edge itself: the
             * distance of the TCP from the moved edge, |f|/|∇f| at M⁻¹ p
             * (the tool-tip radius included, as in pos_err) */
            double Mi[16], pl[3], f, g[2];
            wt_tf_inv_f64(M, Mi);
            for (int a = 0; a < 3; ++a)
                pl[a] = Mi[4 * a] * rec->p_true[0] + Mi[4 * a + 1] * rec->p_true[1] + Mi[4 * a + 2] * rec->p_true[2] + Mi[4 * a + 3];
            if (wt_host_job_edge(pl[0], pl[1], (void *)hj, &f, g) != 0 || !(hypot(g[0], g[1]) > 0)) continue;
            e2 = f * f / (g[0] * g[0] + g[1] * g[1]);
        } else {
            /* the controller's reference point carried along with the part */
            for (int a = 0; a < 3; ++a) {
                const double pa = M[4 * a] * rec->tm.p_des_m[0] + M[4 * a + 1] * rec->tm.p_des_m[1] +
                                  M[4 * a + 2] * rec->tm.p_des_m[2] + M[4 * a + 3];
                const double e = rec->p_true[a] - pa;
                e2 += e * e;
            }
        }
        se += e2;
        if (e2 > emax * emax) emax = sqrt(e2);
        ++n;
    }
    s->seam_err_rms_m = rms(se, n);
    s->seam_err_max_m = n ? emax : NAN;
}

void wt_run_spin_range(const wt_host_job *hj, double *lo_deg, double *hi_deg)
{
    /* the job's profile over the travelled length, at 1 mm */
    const double L = hj->length_m + (wt_seam_is_closed_f32(&hj->seam) ? hj->job.overlap_m : 0.0);
    const long n = (long)ceil(L / 0.001);
    double lo = INFINITY, hi = -INFINITY;
    for (long k = 0; k <= n; ++k) {
        float psi = 0.0f;
        if (wt_spin_eval_f32(&hj->job.spin, (float)(k < n ? k * 0.001 : L), &psi, NULL, NULL) != WT_OK) {
            lo = hi = NAN;
            break;
        }
        lo = fmin(lo, psi);
        hi = fmax(hi, psi);
    }
    *lo_deg = lo * 180.0 / M_PI;
    *hi_deg = hi * 180.0 / M_PI;
}

/* ------------------------------------------------------------------ printing */

static const char *transport_name(const wt_run_opts *o) { return (o->transport ? o->transport : wt_transports[0])->name; }

static void json_summary(const wt_run_summary *s, const wt_robot_desc *d, const wt_run_opts *o, FILE *f)
{
    jw_t w;
    jw_init(&w, f);
    jw_obj(&w);
    jw_key(&w, "robot");
    if (d) jw_str(&w, d->name);
    else jw_null(&w);
    jw_key(&w, "transport"); jw_str(&w, transport_name(o));
    jw_key(&w, "status"); jw_str(&w, s->status ? s->status : "error");
    jw_key(&w, "reason"); jw_str(&w, s->reason);
    jw_key(&w, "model_ee_mass"); jw_bool(&w, o->model_ee);
    const struct { const char *k; double v; int when; } nums[] = {
        { "length_m", s->length_m, 1 },           { "weld_time_s", s->weld_time_s, 1 },
        { "sim_time_s", s->sim_time_s, 1 },       { "wall_time_s", s->wall_s, 1 },
        { "pos_err_rms_m", s->pos_err_rms_m, 1 }, { "pos_err_max_m", s->pos_err_max_m, 1 },
        { "ori_err_rms_rad", s->ori_err_rms_rad, s->has_ori },
        { "ori_err_max_rad", s->ori_err_max_rad, s->has_ori },
        { "speed_err_rel", s->speed_err_rel, 1 }, { "sat_time_s", s->sat_time_s, 1 },
        { "ik_iter_mean", s->ik_iter_mean, 1 },   { "ik_iter_max", s->ik_iter_max, 1 },
        { "cycle_us_p50", s->cycle_us_p50, 1 },   { "cycle_us_p99", s->cycle_us_p99, 1 },
        { "cycle_us_max", s->cycle_us_max, 1 },   { "deadline_misses", s->deadline_misses, 1 },
        { "seam_err_rms_m", s->seam_err_rms_m, 1 }, { "seam_err_max_m", s->seam_err_max_m, 1 },
        { "seam_err_converge_s", s->seam_err_converge_s, 1 }, { "correction_max_m", s->correction_max_m, 1 },
        { "sensor_profiles", s->sensor_profiles, 1 }, { "sensor_features", s->sensor_features, 1 },
        { "sensor_rejected", s->sensor_rejected, 1 }, { "sensor_dropped", s->sensor_dropped, 1 },
        { "s_m", s->s_m, 1 },                     { "max_feasible_speed_m_s", s->max_feasible_speed_m_s, 1 },
        { "min_manipulability", s->min_manipulability, 1 },
        { "speed_scaled_s", s->speed_scaled_s, 1 }, { "speed_min_m_s", s->speed_min_m_s, 1 },
        /* issue 18: always present, null when not measured (no pose task, no weld) */
        { "spin_min_deg", s->spin_min_deg, 1 },   { "spin_max_deg", s->spin_max_deg, 1 },
        { "axis_err_rms_rad", s->axis_err_rms_rad, 1 }, { "axis_err_max_rad", s->axis_err_max_rad, 1 },
        { "min_limit_margin_rad", s->min_limit_margin_rad, 1 },
    };
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; ++i) {
        if (!nums[i].when) continue;
        jw_key(&w, nums[i].k);
        jw_num(&w, nums[i].v); /* NaN: null */
    }
    jw_key(&w, "joint");
    if (s->joint[0]) jw_str(&w, s->joint);
    else jw_null(&w);
    jw_key(&w, "faults"); jw_arr(&w);
    for (int i = 0; i < s->nfaults; ++i) jw_str(&w, s->faults[i]);
    jw_end(&w);
    if (s->force_mode) {
        jw_key(&w, "force_err_rms_N"); jw_num(&w, s->force_err_rms_N);
        jw_key(&w, "force_err_max_N"); jw_num(&w, s->force_err_max_N);
    }
    jw_key(&w, "cycles"); jw_int(&w, (long long)s->cycles);
    jw_end(&w);
    jw_finish(&w);
}

/* v·scale with prec decimals in width, or "—" when not measured. */
static const char *val(char *buf, size_t n, double v, double scale, int width, int prec)
{
    if (isfinite(v)) snprintf(buf, n, "%*.*f", width, prec, v * scale);
    else snprintf(buf, n, "%*s", width + 2, "—"); /* the dash is 3 bytes, 1 column */
    return buf;
}

void wt_run_print(const wt_run_summary *s, const wt_robot_desc *d, const wt_run_opts *o, FILE *f)
{
    if (o->json) {
        json_summary(s, d, o, f);
        return;
    }
    char a[32], b[32], c[32], e4[32];
    const char *seam = o->job.seam_spec ? o->job.seam_spec : o->job.seam_file ? o->job.seam_file : "?";
    fprintf(f, "\nweldtrack run: %s on %s (%s, torch mass %s the model): %s%s%s\n", d ? d->name : "?", seam,
            transport_name(o), o->model_ee ? "in" : "NOT in", s->status ? s->status : "error",
            s->reason[0] ? " — " : "", s->reason);
    fprintf(f, "  %-34s %12s\n", "quantity (after the start ramp)", "value");
    fprintf(f, "  %-34s %s m\n", "seam length", val(a, sizeof a, s->length_m, 1, 12, 4));
    fprintf(f, "  %-34s %s s\n", "weld time", val(a, sizeof a, s->weld_time_s, 1, 12, 3));
    fprintf(f, "  %-34s %s mm\n", "position error RMS", val(a, sizeof a, s->pos_err_rms_m, 1e3, 12, 4));
    fprintf(f, "  %-34s %s mm\n", "position error max", val(a, sizeof a, s->pos_err_max_m, 1e3, 12, 4));
    if (s->has_ori) {
        fprintf(f, "  %-34s %s mrad\n", "orientation error RMS", val(a, sizeof a, s->ori_err_rms_rad, 1e3, 12, 4));
        fprintf(f, "  %-34s %s mrad\n", "orientation error max", val(a, sizeof a, s->ori_err_max_rad, 1e3, 12, 4));
        fprintf(f, "  %-34s %s mrad\n", "torch-axis error RMS", val(a, sizeof a, s->axis_err_rms_rad, 1e3, 12, 4));
        fprintf(f, "  %-34s %s mrad\n", "torch-axis error max", val(a, sizeof a, s->axis_err_max_rad, 1e3, 12, 4));
        fprintf(f, "  %-34s %s / %s deg\n", "spin min / max", val(a, sizeof a, s->spin_min_deg, 1, 8, 1),
                val(b, sizeof b, s->spin_max_deg, 1, 0, 1));
    }
    fprintf(f, "  %-34s %s mm\n", "seam error RMS (actual seam)", val(a, sizeof a, s->seam_err_rms_m, 1e3, 12, 4));
    fprintf(f, "  %-34s %s mm\n", "seam error max (actual seam)", val(a, sizeof a, s->seam_err_max_m, 1e3, 12, 4));
    fprintf(f, "  %-34s %s rad\n", "min joint-limit margin", val(a, sizeof a, s->min_limit_margin_rad, 1, 12, 4));
    fprintf(f, "  %-34s %s %%\n", "travel speed error (RMS, cruise)", val(a, sizeof a, s->speed_err_rel, 100, 12, 4));
    fprintf(f, "  %-34s %s s\n", "time below the programmed speed", val(a, sizeof a, s->speed_scaled_s, 1, 12, 3));
    fprintf(f, "  %-34s %s mm/s\n", "lowest travel speed", val(a, sizeof a, s->speed_min_m_s, 1e3, 12, 3));
    fprintf(f, "  %-34s %s\n", "min manipulability (σ_min of J)", val(a, sizeof a, s->min_manipulability, 1, 12, 4));
    if (s->force_mode) {
        fprintf(f, "  %-34s %s N\n", "normal force error RMS", val(a, sizeof a, s->force_err_rms_N, 1, 12, 4));
        fprintf(f, "  %-34s %s N\n", "normal force error max", val(a, sizeof a, s->force_err_max_N, 1, 12, 4));
    }
    if (isfinite(s->sensor_profiles) || isfinite(s->seam_err_converge_s)) { /* the seam errors are above */
        fprintf(f, "  %-34s %s s\n", "seam error within 0.2 mm after", val(a, sizeof a, s->seam_err_converge_s, 1, 12, 3));
        fprintf(f, "  %-34s %s mm\n", "seam correction max", val(a, sizeof a, s->correction_max_m, 1e3, 12, 4));
        fprintf(f, "  %-34s %s / %s / %s / %s\n", "sensor profiles/features/rej/drop",
                val(a, sizeof a, s->sensor_profiles, 1, 6, 0), val(b, sizeof b, s->sensor_features, 1, 0, 0),
                val(c, sizeof c, s->sensor_rejected, 1, 0, 0), val(e4, sizeof e4, s->sensor_dropped, 1, 0, 0));
    }
    fprintf(f, "  %-34s %s s\n", "voltage saturation time", val(a, sizeof a, s->sat_time_s, 1, 12, 3));
    fprintf(f, "  %-34s %s / %s\n", "IK iterations mean / max", val(a, sizeof a, s->ik_iter_mean, 1, 8, 2),
            val(b, sizeof b, s->ik_iter_max, 1, 0, 0));
    fprintf(f, "  %-34s %s / %s / %s us\n", "cycle time p50 / p99 / max", val(a, sizeof a, s->cycle_us_p50, 1, 6, 1),
            val(b, sizeof b, s->cycle_us_p99, 1, 0, 1), val(c, sizeof c, s->cycle_us_max, 1, 0, 1));
    fprintf(f, "  %-34s %s\n", "deadline misses", val(a, sizeof a, s->deadline_misses, 1, 12, 0));
    fprintf(f, "  %-34s %12s\n", "faults", s->nfaults ? "" : "none");
    for (int i = 0; i < s->nfaults; ++i) fprintf(f, "    %s\n", s->faults[i]);
    const double rt = s->wall_s > 0 && isfinite(s->sim_time_s) ? s->sim_time_s / s->wall_s : NAN;
    fprintf(f, "  %-34s %s s simulated in %.2f s (%sx real time)\n", "run", val(a, sizeof a, s->sim_time_s, 1, 9, 2),
            s->wall_s, val(b, sizeof b, rt, 1, 0, 1));
}

void wt_run_print_refusal(const wt_robot_desc *d, const wt_run_opts *o, const char *status, const char *reason,
                          double length_m)
{
    if (!o->json) return; /* the reason is on stderr already; a table of nothing says nothing more */
    wt_run_summary s;
    wt_run_summary_init(&s);
    s.status = status;
    snprintf(s.reason, sizeof s.reason, "%s", reason ? reason : "");
    s.wall_s = 0;
    s.length_m = length_m;
    s.has_ori = d && d->robot.task_dim == 6;
    s.force_mode = o->job.force_mode;
    wt_run_print(&s, d, o, stdout);
}
