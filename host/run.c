/* run.c — `weldtrack run` (run.h, docs/run.md). */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "hal_sim.h"
#include "json.h"
#include "sim.h"
#include "wt_kin.h"
#include "wt_lcm_conv.h"
#include "wt_lcm_log.h"
#include "wt_linalg.h"

#ifndef WT_SRC_DIR
#define WT_SRC_DIR "."
#endif

void wt_run_opts_default(wt_run_opts *o)
{
    memset(o, 0, sizeof *o);
    o->job.speed_m_s = 0.01;
    o->rate_hz = 1000.0;
    o->model_ee = 1;
    o->dob_per_s = -1.0;
    o->transport = WT_RUN_INPROC;
    wt_plantspec_default(&o->plant);
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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

void wt_run_truth_from_q(const wt_robot *r, const double q[], const double qd[], wt_run_rec *rec)
{
    double J[36], T[16];
    if (wt_jacobian_f64(r, q, J, T) != WT_OK) return;
    const int n = r->n;
    for (int k = 0; k < 3; ++k) {
        rec->p_true[k] = T[4 * k + 3];
        for (int l = 0; l < 3; ++l) rec->R_true[3 * k + l] = T[4 * k + l];
        double v = 0;
        for (int j = 0; j < n; ++j) v += J[k * n + j] * qd[j];
        rec->v_true[k] = v;
    }
}

/* Errors of one record against its setpoint (the true TCP). */
void wt_run_rec_errors(const wt_robot *r, wt_run_rec *rec)
{
    double e2 = 0;
    for (int k = 0; k < r->task_dim; ++k) {
        const int row = r->task_rows[k];
        if (row < 3) {
            const double e = rec->p_true[row] - rec->tm.p_des_m[row];
            e2 += e * e;
        }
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
    }
}

static int cmp_d(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double pct(const double *v, size_t n, double p)
{
    if (!n) return 0;
    size_t k = (size_t)ceil(p * (double)n);
    if (k < 1) k = 1;
    if (k > n) k = n;
    return v[k - 1];
}

void wt_run_summarise(const wt_robot *r, const wt_host_job *hj, const wt_run_log *L, double period_s,
                      wt_run_summary *s)
{
    const double v_set = hj->job.travel.v_m_s;
    const int force = hj->job.force_mode;
    double se = 0, emax = 0, so = 0, omax = 0, sv = 0, sf = 0, fmax = 0, sat = 0, iters = 0;
    size_t nw = 0, nc = 0, nf = 0, ni = 0;
    int imax = 0;
    double *cyc = malloc((L->n ? L->n : 1) * sizeof *cyc);
    size_t ncyc = 0;
    /* the start ramp ends when the setpoint first reaches cruise speed */
    int past_ramp = 0;
    double t_weld0 = -1, t_weld1 = -1;
    for (size_t i = 0; i < L->n; ++i) {
        wt_run_rec *rec = &L->v[i];
        const wt_ctl_telemetry *tm = &rec->tm;
        if (cyc && tm->exec_us > 0) cyc[ncyc++] = tm->exec_us;
        const int welding = tm->phase == WT_PH_WELD && tm->state == WT_CTL_TRACKING;
        if (welding) {
            if (t_weld0 < 0) t_weld0 = tm->t_s;
            t_weld1 = tm->t_s;
        }
        if (welding && !force && tm->speed_set_m_s >= 0.999 * v_set) past_ramp = 1;
        if (welding && force && tm->t_s - t_weld0 > 0.5) past_ramp = 1; /* force settled: 10/|λ| */
        rec->weld = (uint8_t)(welding && past_ramp);
        rec->cruise = (uint8_t)(rec->weld && fabs(tm->speed_set_m_s - v_set) <= 1e-3 * v_set);
        if (tm->state == WT_CTL_TRACKING || tm->state == WT_CTL_STOPPING || tm->state == WT_CTL_QUICK_STOP)
            if (tm->sat_now) sat += 1;
        if (!rec->weld) continue;
        ++nw;
        se += rec->err_pos_m * rec->err_pos_m;
        if (rec->err_pos_m > emax) emax = rec->err_pos_m;
        so += rec->err_rot_rad * rec->err_rot_rad;
        if (rec->err_rot_rad > omax) omax = rec->err_rot_rad;
        iters += tm->ik_iter;
        ++ni;
        if (tm->ik_iter > imax) imax = tm->ik_iter;
        if (rec->cruise) {
            double vt = 0, vd = 0;
            for (int k = 0; k < 3; ++k) {
                vt += rec->v_true[k] * rec->v_true[k];
                vd += (double)tm->v_des_m_s[k] * tm->v_des_m_s[k];
            }
            if (force) vd = v_set * v_set;
            const double e = (sqrt(vt) - sqrt(vd)) / v_set;
            sv += e * e;
            ++nc;
        }
        if (force) {
            const double fe = rec->force_true_N - tm->force_set_N;
            sf += fe * fe;
            if (fabs(fe) > fmax) fmax = fabs(fe);
            ++nf;
        }
    }
    s->pos_err_rms_m = nw ? sqrt(se / (double)nw) : 0;
    s->pos_err_max_m = emax;
    s->ori_err_rms_rad = nw ? sqrt(so / (double)nw) : 0;
    s->ori_err_max_rad = omax;
    s->speed_err_rel = nc ? sqrt(sv / (double)nc) : 0;
    s->sat_time_s = sat * period_s;
    s->ik_iter_mean = ni ? iters / (double)ni : 0;
    s->ik_iter_max = imax;
    s->force_err_rms_N = nf ? sqrt(sf / (double)nf) : 0;
    s->force_err_max_N = fmax;
    s->weld_time_s = t_weld0 >= 0 ? t_weld1 - t_weld0 : 0;
    s->cycles = L->n;
    s->sim_time_s = L->n ? L->v[L->n - 1].tm.t_s : 0;
    s->length_m = hj->length_m;
    s->has_ori = r->task_dim == 6;
    s->force_mode = force;
    if (cyc) {
        qsort(cyc, ncyc, sizeof *cyc, cmp_d);
        s->cycle_us_p50 = pct(cyc, ncyc, 0.5);
        s->cycle_us_p99 = pct(cyc, ncyc, 0.99);
        s->cycle_us_max = ncyc ? cyc[ncyc - 1] : 0;
        free(cyc);
    }
}

void wt_run_print(const wt_run_summary *s, const wt_robot_desc *d, const wt_run_opts *o, FILE *f)
{
    static const char *const tnames[] = { "inproc", "lcm", "can" };
    if (o->json) {
        jw_t w;
        jw_init(&w, f);
        jw_obj(&w);
        jw_key(&w, "robot"); jw_str(&w, d->name);
        jw_key(&w, "transport"); jw_str(&w, tnames[o->transport]);
        jw_key(&w, "status"); jw_str(&w, s->status);
        jw_key(&w, "reason"); jw_str(&w, s->reason);
        jw_key(&w, "model_ee_mass"); jw_bool(&w, o->model_ee);
        jw_key(&w, "length_m"); jw_num(&w, s->length_m);
        jw_key(&w, "weld_time_s"); jw_num(&w, s->weld_time_s);
        jw_key(&w, "sim_time_s"); jw_num(&w, s->sim_time_s);
        jw_key(&w, "wall_time_s"); jw_num(&w, s->wall_s);
        jw_key(&w, "pos_err_rms_m"); jw_num(&w, s->pos_err_rms_m);
        jw_key(&w, "pos_err_max_m"); jw_num(&w, s->pos_err_max_m);
        if (s->has_ori) {
            jw_key(&w, "ori_err_rms_rad"); jw_num(&w, s->ori_err_rms_rad);
            jw_key(&w, "ori_err_max_rad"); jw_num(&w, s->ori_err_max_rad);
        }
        jw_key(&w, "speed_err_rel"); jw_num(&w, s->speed_err_rel);
        jw_key(&w, "sat_time_s"); jw_num(&w, s->sat_time_s);
        jw_key(&w, "ik_iter_mean"); jw_num(&w, s->ik_iter_mean);
        jw_key(&w, "ik_iter_max"); jw_int(&w, s->ik_iter_max);
        jw_key(&w, "cycle_us_p50"); jw_num(&w, s->cycle_us_p50);
        jw_key(&w, "cycle_us_p99"); jw_num(&w, s->cycle_us_p99);
        jw_key(&w, "cycle_us_max"); jw_num(&w, s->cycle_us_max);
        jw_key(&w, "deadline_misses"); jw_int(&w, (long long)s->deadline_misses);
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
        return;
    }
    fprintf(f, "\nweldtrack run: %s on %s (%s, torch mass %s the model): %s%s%s\n", d->name,
            o->job.seam_spec ? o->job.seam_spec : o->job.seam_file, tnames[o->transport],
            o->model_ee ? "in" : "NOT in", s->status, s->reason[0] ? " — " : "", s->reason);
    fprintf(f, "  %-34s %12s\n", "quantity (after the start ramp)", "value");
    fprintf(f, "  %-34s %12.4f m\n", "seam length", s->length_m);
    fprintf(f, "  %-34s %12.3f s\n", "weld time", s->weld_time_s);
    fprintf(f, "  %-34s %12.4f mm\n", "position error RMS", 1e3 * s->pos_err_rms_m);
    fprintf(f, "  %-34s %12.4f mm\n", "position error max", 1e3 * s->pos_err_max_m);
    if (s->has_ori) {
        fprintf(f, "  %-34s %12.4f mrad\n", "orientation error RMS", 1e3 * s->ori_err_rms_rad);
        fprintf(f, "  %-34s %12.4f mrad\n", "orientation error max", 1e3 * s->ori_err_max_rad);
    }
    fprintf(f, "  %-34s %12.4f %%\n", "travel speed error (RMS, cruise)", 100 * s->speed_err_rel);
    if (s->force_mode) {
        fprintf(f, "  %-34s %12.4f N\n", "normal force error RMS", s->force_err_rms_N);
        fprintf(f, "  %-34s %12.4f N\n", "normal force error max", s->force_err_max_N);
    }
    fprintf(f, "  %-34s %12.3f s\n", "voltage saturation time", s->sat_time_s);
    fprintf(f, "  %-34s %8.2f / %d\n", "IK iterations mean / max", s->ik_iter_mean, s->ik_iter_max);
    fprintf(f, "  %-34s %6.1f / %.1f / %.1f us\n", "cycle time p50 / p99 / max", s->cycle_us_p50, s->cycle_us_p99,
            s->cycle_us_max);
    fprintf(f, "  %-34s %12llu\n", "deadline misses", (unsigned long long)s->deadline_misses);
    fprintf(f, "  %-34s %12s\n", "faults", s->nfaults ? "" : "none");
    for (int i = 0; i < s->nfaults; ++i) fprintf(f, "    %s\n", s->faults[i]);
    fprintf(f, "  %-34s %9.2f s simulated in %.2f s (%.1fx real time)\n", "run", s->sim_time_s, s->wall_s,
            s->wall_s > 0 ? s->sim_time_s / s->wall_s : 0);
}

/* ------------------------------------------------------------------ outputs */

static int write_csv(const wt_run_log *L, const wt_robot *r, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f) return -errno;
    const int n = r->n;
    fprintf(f, "t,state,phase,weld,arc,s,xd,yd,zd,x,y,z,x_est,y_est,z_est,err_pos_m,err_ori_rad,speed_m_s,"
               "speed_set_m_s,ik_iter,cycle_us,force_N,force_set_N,supply_V");
    for (int j = 0; j < n; ++j) fprintf(f, ",q%d", j);
    for (int j = 0; j < n; ++j) fprintf(f, ",qd%d", j);
    for (int j = 0; j < n; ++j) fprintf(f, ",u%d", j);
    fprintf(f, ",sat\n");
    double supply = 0;
    for (int j = 0; j < n; ++j)
        if (r->j[j].motor.supply_V > supply) supply = r->j[j].motor.supply_V;
    for (size_t i = 0; i < L->n; ++i) {
        const wt_run_rec *rec = &L->v[i];
        const wt_ctl_telemetry *t = &rec->tm;
        double vt = 0;
        for (int k = 0; k < 3; ++k) vt += rec->v_true[k] * rec->v_true[k];
        fprintf(f, "%.4f,%s,%s,%d,%d,%.6f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.7f,%.4g,%.4g,%.6g,%.6g,%d,%.2f,%.4g,%.4g,%.3g",
                (double)t->t_s, wt_ctl_state_str(t->state), wt_ctl_phase_str(t->phase), rec->weld, t->arc_on,
                (double)t->s_m, (double)t->p_des_m[0], (double)t->p_des_m[1], (double)t->p_des_m[2], rec->p_true[0],
                rec->p_true[1], rec->p_true[2], (double)t->p_m[0], (double)t->p_m[1], (double)t->p_m[2],
                rec->err_pos_m, rec->err_rot_rad, sqrt(vt), (double)t->speed_set_m_s, t->ik_iter, (double)t->exec_us,
                rec->force_true_N, (double)t->force_set_N, supply);
        for (int j = 0; j < n; ++j) fprintf(f, ",%.7g", (double)t->q[j]);
        for (int j = 0; j < n; ++j) fprintf(f, ",%.6g", (double)t->qd[j]);
        for (int j = 0; j < n; ++j) fprintf(f, ",%.4f", (double)t->u_V[j]);
        fprintf(f, ",%u\n", t->sat_now);
    }
    if (fclose(f) != 0) return -EIO;
    return 0;
}

/* The LCM log of an in-process run: what the bus would carry. */
static int write_lcm_log(const wt_run_log *L, const wt_robot *r, const char *path)
{
    wt_lcm_log *log;
    int rc = wt_lcm_log_open(&log, path);
    if (rc < 0) return rc;
    const int64_t t0 = (int64_t)time(NULL) * 1000000;
    for (size_t i = 0; i < L->n && rc == 0; ++i) {
        const wt_run_rec *rec = &L->v[i];
        const int64_t ut = t0 + (int64_t)llround((double)rec->tm.t_s * 1e6);
        wt_lcm_setpoint sp;
        wt_lcm_from_telemetry(&rec->tm, r->n, r->task_dim == 6, rec->p_true, rec->R_true, rec->v_true, ut, &sp);
        sp.seq = (int64_t)i + 1;
        rc = wt_lcm_log_write(log, WT_LCM_SETPOINT, &sp, ut);
        if (rc == 0) {
            wt_lcm_motor_cmd mc;
            wt_lcm_from_telemetry_cmd(&rec->tm, r->n, ut, &mc);
            mc.seq = (int64_t)i + 1;
            rc = wt_lcm_log_write(log, WT_LCM_MOTOR_CMD, &mc, ut);
        }
    }
    const int rc2 = wt_lcm_log_close(log);
    return rc ? rc : rc2;
}

int wt_run_write_outputs(const wt_run_log *L, const wt_robot_desc *d, const wt_run_opts *o)
{
    int bad = 0;
    /* over LCM the supervisor recorded the bus itself (run_lcm.c) */
    const int live_log = o->transport == WT_RUN_LCM;
    if (o->log_path && !live_log) {
        const int rc = write_lcm_log(L, &d->robot, o->log_path);
        if (rc < 0) { cli_err("run", "--log %s: %s", o->log_path, strerror(-rc)); bad = 1; }
    }
    if (!o->out_dir) return bad;
    if (mkdir(o->out_dir, 0777) != 0 && errno != EEXIST) {
        cli_err("run", "--out %s: %s", o->out_dir, strerror(errno));
        return 1;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/run.csv", o->out_dir);
    int rc = write_csv(L, &d->robot, path);
    if (rc < 0) { cli_err("run", "%s: %s", path, strerror(-rc)); return 1; }
    snprintf(path, sizeof path, "%s/run.lcmlog", o->out_dir);
    rc = live_log ? 0 : write_lcm_log(L, &d->robot, path);
    if (rc < 0) { cli_err("run", "%s: %s", path, strerror(-rc)); bad = 1; }
    /* plots with matplotlib from the project's .venv */
    const char *py = getenv("WELDTRACK_PYTHON");
    char pybuf[4096];
    if (!py) {
        snprintf(pybuf, sizeof pybuf, "%s/.venv/bin/python", WT_SRC_DIR);
        py = pybuf;
    }
    if (access(py, X_OK) != 0) {
        cli_err("run", "plots not written: %s not found (run `make deps`, or set WELDTRACK_PYTHON)", py);
        return 1;
    }
    pid_t pid = fork();
    if (pid == 0) {
        char script[4096], csv[4096];
        snprintf(script, sizeof script, "%s/scripts/plot_run.py", WT_SRC_DIR);
        snprintf(csv, sizeof csv, "%s/run.csv", o->out_dir);
        execl(py, py, script, csv, o->out_dir, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        cli_err("run", "plots not written: plot_run.py failed (status %d)", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        return 1;
    }
    return bad;
}

/* ------------------------------------------------------------------ inproc */

void wt_run_progress(const wt_run_opts *o, const wt_ctl_status *st, double wall0, double total_est, int final)
{
    if (o->quiet || !isatty(STDERR_FILENO)) return;
    static double last;
    const double now = wall_now();
    if (!final && now - last < 0.2) return;
    last = now;
    const double pctv = st->length_m > 0 ? 100.0 * (double)st->s_m / (double)st->length_m : 0;
    const double el = now - wall0;
    const double rate = el > 0 ? (double)st->t_s / el : 0;
    const double eta = rate > 0 && total_est > st->t_s ? (total_est - (double)st->t_s) / rate : 0;
    fprintf(stderr, "\r  %-10s %-9s seam %5.1f%%  sim %7.2f s  elapsed %6.1f s  ETA %6.1f s ",
            wt_ctl_state_str(st->state), wt_ctl_phase_str(st->phase), pctv, (double)st->t_s, el, eta);
    if (final) fputc('\n', stderr);
}

static void note_reason(wt_run_summary *s, const wt_ctl_status *st)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s%s", wt_ctl_reason_str(st->reason), "");
    if (st->reason_joint >= 0) {
        char j[40];
        snprintf(j, sizeof j, " (joint %d, %.4g)", st->reason_joint + 1, (double)st->reason_value);
        strncat(buf, j, sizeof buf - strlen(buf) - 1);
    } else if (st->reason == WT_R_TRACKING_ERROR || st->reason == WT_R_UNREACHABLE) {
        char j[40];
        snprintf(j, sizeof j, " (%.4g)", (double)st->reason_value);
        strncat(buf, j, sizeof buf - strlen(buf) - 1);
    }
    for (int i = 0; i < s->nfaults; ++i)
        if (!strcmp(s->faults[i], buf)) return;
    if (s->nfaults < 8) snprintf(s->faults[s->nfaults++], sizeof s->faults[0], "%s", buf);
}

int wt_inject_parse(const char *s, wt_inject *o, int n_joints, char *err, size_t errlen)
{
    memset(o, 0, sizeof *o);
    const char *at = strrchr(s, '@');
    if (!at || cli_parse_num(at + 1, &o->t_s) || !(o->t_s >= 0)) {
        snprintf(err, errlen, "--inject '%s': expected KIND[=VALUE]@T with T >= 0 s", s);
        return -1;
    }
    char kind[64], val[128] = "";
    const size_t len = (size_t)(at - s);
    if (len >= sizeof kind) { snprintf(err, errlen, "--inject '%s': too long", s); return -1; }
    memcpy(kind, s, len);
    kind[len] = '\0';
    char *eq = strchr(kind, '=');
    if (eq) {
        snprintf(val, sizeof val, "%s", eq + 1);
        *eq = '\0';
    }
    char why[200];
    if (!strcmp(kind, "payload")) {
        o->kind = WT_INJ_PAYLOAD;
        if (cli_parse_num(val, &o->v[0]) || !(o->v[0] >= 0 && o->v[0] < 100)) {
            snprintf(err, errlen, "--inject payload=KG: '%s' must be in [0, 100) kg", val);
            return -1;
        }
    } else if (!strcmp(kind, "offset")) {
        o->kind = WT_INJ_OFFSET;
        if (cli_parse_vec(val, o->v, 3, 3, NULL, why, sizeof why)) {
            snprintf(err, errlen, "--inject offset=dx,dy,dz: %s", why);
            return -1;
        }
    } else if (!strcmp(kind, "dropout")) {
        if (!strcmp(val, "all")) {
            o->kind = WT_INJ_FREEZE;
        } else {
            long j;
            if (cli_parse_int(val, 1, n_joints, &j)) {
                snprintf(err, errlen, "--inject dropout=J: '%s' is not a joint 1..%d or 'all'", val, n_joints);
                return -1;
            }
            o->kind = WT_INJ_DROPOUT;
            o->v[0] = (double)(1u << (j - 1));
        }
    } else if (!strcmp(kind, "stop") && !val[0]) {
        o->kind = WT_INJ_STOP;
    } else if (!strcmp(kind, "quickstop") && !val[0]) {
        o->kind = WT_INJ_QUICK_STOP;
    } else {
        snprintf(err, errlen, "--inject '%s': unknown kind '%s' (payload=KG, offset=dx,dy,dz, dropout=J|all, stop, quickstop)",
                 s, kind);
        return -1;
    }
    return 0;
}

static volatile sig_atomic_t g_inproc_sig;
static void inproc_on_signal(int sig) { g_inproc_sig = sig; }

static int run_inproc(const wt_robot_desc *d, const wt_run_opts *o, wt_host_job *hj, wt_run_log *L,
                      wt_run_summary *sum)
{
    const wt_robot *r = &d->robot;
    wt_sim_config sc;
    wt_sim_config_default(&sc);
    sc.period_s = 1.0 / o->rate_hz;
    sc.dt_s = sc.period_s >= 1e-3 ? 1e-4 : sc.period_s / 2;
    wt_plantspec_apply_sim(&o->plant, &sc); /* --plant: stiction, encoder noise */
    char err[512];
    wt_sim *sim;
    if (wt_sim_create(o->plant_desc ? o->plant_desc : d, &sc, &sim, err, sizeof err) < 0) {
        cli_err("run", "simulator: %s", err);
        return WT_EXIT_FAIL;
    }
    if (hj->job.force_mode && wt_run_sim_workpiece(sim, hj) < 0) {
        cli_err("run", "simulator: cannot install the workpiece edge");
        wt_sim_destroy(sim);
        return WT_EXIT_FAIL;
    }
    static hal_sim_ctx hs;
    hal_sim_init(&hs, sim);
    hal_t hal = hal_sim_hal(&hs);
    static wt_ctl ctl;
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    cfg.period_s = (float)(1.0 / o->rate_hz);
    cfg.deadline_s = cfg.period_s;
    cfg.law.model_ee = (uint8_t)o->model_ee;
    if (o->abort_err_m > 0) cfg.err_abort_m = (float)o->abort_err_m;
    if (o->start_tol_m > 0) cfg.start_tol_m = (float)o->start_tol_m;
    if (o->start_tol_rad > 0) cfg.start_tol_rad = (float)o->start_tol_rad;
    if (o->dob_per_s >= 0) cfg.law.dob_per_s = (float)o->dob_per_s;
    if (o->rate_hz > 2000) cfg.obs_bw_hz = 60.0f;
    if (wt_ctl_init(&ctl, r, &cfg) != WT_OK) {
        cli_err("run", "controller: invalid configuration for robot %s", d->name);
        wt_sim_destroy(sim);
        return WT_EXIT_FAIL;
    }
    const hal_command en = { HAL_CMD_ENABLE, 1, NULL };
    hal_sim_push(&hs, &en);
    const double total_est = (hj->duration_s > 0 ? hj->duration_s : 4.0 * hj->length_m / o->job.speed_m_s) + 15.0;
    const double t_limit = o->duration_s > 0 ? o->duration_s + 20.0 : total_est + 60.0;
    int started = 0, stop_sent = 0;
    const double wall0 = wall_now();
    wt_ctl_reason last_reason = WT_R_NONE;
    int rc = 0;
    /* Ctrl-C: end the run with its summary (status "interrupted", exit 1) */
    g_inproc_sig = 0;
    struct sigaction sa, old_int;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = inproc_on_signal;
    sigaction(SIGINT, &sa, &old_int);
    for (;;) {
        if (g_inproc_sig) {
            sum->status = "interrupted";
            snprintf(sum->reason, sizeof sum->reason, "interrupted by signal %d", (int)g_inproc_sig);
            break;
        }
        wt_sim_truth tr;
        wt_sim_truth_get(sim, &tr);
        wt_sim_sensors ss;
        wt_sim_read(sim, &ss);
        if (wt_ctl_step(&ctl, &hal) != WT_OK) {
            rc = -1;
            break;
        }
        const wt_ctl_status *st = wt_ctl_get_status(&ctl);
        wt_run_rec rec;
        memset(&rec, 0, sizeof rec);
        rec.tm = *wt_ctl_get_telemetry(&ctl);
        wt_run_truth_from_q(r, tr.q, tr.qd, &rec);
        rec.force_true_N = ss.normal_force_N;
        wt_run_rec_errors(r, &rec);
        if (wt_run_log_push(L, &rec)) {
            cli_err("run", "out of memory recording the run");
            rc = -1;
            break;
        }
        if (st->reason != last_reason) {
            if (st->reason != WT_R_NONE && st->reason != WT_R_REJECTED && st->reason != WT_R_STOP_CMD)
                note_reason(sum, st);
            last_reason = st->reason;
        }
        if (!started && st->state == WT_CTL_READY) {
            const hal_command sc2 = { HAL_CMD_START, 2, &hj->job };
            hal_sim_push(&hs, &sc2);
            started = 1;
        } else if (started == 1 && st->state == WT_CTL_TRACKING) {
            started = 2;
        } else if (started == 1 && st->state == WT_CTL_READY && st->reason == WT_R_UNREACHABLE) {
            sum->status = "refused";
            break;
        } else if (started == 1 && st->reason == WT_R_BAD_JOB) {
            sum->status = "refused";
            break;
        }
        if (started == 2 && st->state == WT_CTL_READY) {
            const int asked = st->reason == WT_R_NONE || st->reason == WT_R_STOP_CMD || st->reason == WT_R_QUICK_STOP_CMD;
            sum->status = !asked ? "aborted" : stop_sent ? "stopped" : "completed";
            break;
        }
        if (st->state == WT_CTL_FAULT) {
            sum->status = "fault";
            break;
        }
        for (int k = 0; k < o->ninject; ++k) {
            wt_inject *in = (wt_inject *)&o->inject[k];
            if (in->done || tr.t_s < in->t_s) continue;
            in->done = 1;
            int irc = 0;
            if (in->kind == WT_INJ_PAYLOAD) {
                wt_inertial pl = r->payload;
                pl.mass_kg = (float)in->v[0];
                irc = wt_sim_set_payload(sim, &pl);
            } else if (in->kind == WT_INJ_OFFSET) {
                irc = wt_sim_offset_workpiece(sim, in->v);
            } else if (in->kind == WT_INJ_DROPOUT) {
                irc = wt_sim_set_encoder_dropout(sim, (uint32_t)in->v[0], 0);
            } else if (in->kind == WT_INJ_FREEZE) {
                irc = wt_sim_set_encoder_dropout(sim, (1u << r->n) - 1u, 1);
            } else {
                const hal_command cmd = { in->kind == WT_INJ_STOP ? HAL_CMD_STOP : HAL_CMD_QUICK_STOP, 4, NULL };
                hal_sim_push(&hs, &cmd);
                stop_sent = 1;
            }
            if (irc < 0) cli_err("run", "--inject at %.3f s: the simulator refused it: %s", in->t_s, wt_sim_strerror(irc));
        }
        if (o->duration_s > 0 && !stop_sent && st->t_s > o->duration_s && started == 2) {
            const hal_command sp = { HAL_CMD_STOP, 3, NULL };
            hal_sim_push(&hs, &sp);
            stop_sent = 1;
        }
        if (st->t_s > t_limit) {
            sum->status = "timeout";
            snprintf(sum->reason, sizeof sum->reason, "the job did not end within %.0f s of simulated time", t_limit);
            break;
        }
        wt_run_progress(o, st, wall0, o->duration_s > 0 ? o->duration_s : total_est - 15.0, 0);
        const int w = hal.ops->wait_period(hal.ctx);
        if (w < 0) {
            cli_err("run", "simulator step failed: %s", wt_sim_strerror(w));
            rc = -1;
            break;
        }
    }
    sigaction(SIGINT, &old_int, NULL);
    const wt_ctl_status *st = wt_ctl_get_status(&ctl);
    wt_run_progress(o, st, wall0, total_est, 1);
    sum->deadline_misses = st->overruns;
    sum->wall_s = wall_now() - wall0;
    if (!sum->reason[0] && st->reason != WT_R_NONE && st->reason != WT_R_STOP_CMD)
        snprintf(sum->reason, sizeof sum->reason, "%s", sum->nfaults ? sum->faults[sum->nfaults - 1] : wt_ctl_reason_str(st->reason));
    wt_sim_destroy(sim);
    return rc;
}

/* The workpiece edge for force mode: the seam's planar curve, extruded. */
static int edge_fn(double x, double y, void *user, double *f, double grad[2])
{
    const wt_host_job *hj = user;
    const wt_seam_f32 *sm = &hj->seam;
    const double dx = x - sm->pw[0], dy = y - sm->pw[1];
    const double xp[3] = { sm->Rw[0] * dx + sm->Rw[3] * dy, sm->Rw[1] * dx + sm->Rw[4] * dy, 0 };
    wt_surface_f64 sf;
    memset(&sf, 0, sizeof sf);
    const wt_surface_f32 *s32 = &sm->def.u.curve.shape;
    sf.kind = s32->kind;
    for (int k = 0; k < 3; ++k) { sf.p_m[k] = s32->p_m[k]; sf.dir[k] = s32->dir[k]; }
    sf.radius_m = s32->radius_m;
    sf.semi_m[0] = s32->semi_m[0];
    sf.semi_m[1] = s32->semi_m[1];
    sf.rot_rad = s32->rot_rad;
    sf.exponent = s32->exponent;
    sf.flip = s32->flip;
    double fv, g[3], H[9];
    if (wt_surface_eval_f64(&sf, xp, &fv, g, H) != WT_OK) return -1;
    *f = fv;
    grad[0] = sm->Rw[0] * g[0] + sm->Rw[1] * g[1];
    grad[1] = sm->Rw[3] * g[0] + sm->Rw[4] * g[1];
    return 0;
}

int wt_run_sim_workpiece(wt_sim *sim, const wt_host_job *hj)
{
    wt_sim_workpiece w;
    memset(&w, 0, sizeof w);
    w.kind = WT_SIM_WP_CURVE;
    for (int i = 0; i < 16; ++i) w.pose[i] = i % 5 == 0 ? 1.0 : 0.0;
    w.curve = edge_fn;
    w.user = (void *)hj;
    return wt_sim_set_workpiece(sim, &w);
}

int wt_run(const wt_robot_desc *d, const wt_run_opts *o)
{
    static wt_host_job hj;
    char err[1024];
    if (wt_host_job_prepare(&hj, d, &o->job, err, sizeof err)) {
        cli_err("run", "%s", err);
        return WT_EXIT_USAGE;
    }
    const wt_robot *r = &d->robot;
    if (hj.job.force_mode && (r->n != 2 || r->j[0].type != WT_JOINT_PRISMATIC || r->j[1].type != WT_JOINT_PRISMATIC)) {
        cli_err("run", "--force: force mode needs a two-axis Cartesian robot (pp_gantry), not %s", d->name);
        wt_host_job_free(&hj);
        return WT_EXIT_USAGE;
    }
    /* over LCM the controller process checks (and refuses over its status) */
    if (o->transport != WT_RUN_LCM && wt_host_job_check_reach(&hj, r, NULL, err, sizeof err)) {
        cli_err("run", "refused before anything moved: %s cannot weld this seam: %s", d->name, err);
        wt_host_job_free(&hj);
        return WT_EXIT_FAIL;
    }
    wt_run_log L = { 0 };
    wt_run_summary sum;
    memset(&sum, 0, sizeof sum);
    sum.status = "completed";
    int rc;
    switch (o->transport) {
    case WT_RUN_INPROC: rc = run_inproc(d, o, &hj, &L, &sum); break;
    case WT_RUN_LCM: rc = wt_run_lcm(d, o, &hj, &L, &sum); break;
    case WT_RUN_CAN: rc = wt_run_can(d, o, &hj, &L, &sum); break;
    default:
        cli_err("run", "unknown transport");
        wt_host_job_free(&hj);
        return WT_EXIT_USAGE;
    }
    if (rc < 0) {
        free(L.v);
        wt_host_job_free(&hj);
        return WT_EXIT_FAIL;
    }
    wt_run_summarise(r, &hj, &L, 1.0 / o->rate_hz, &sum);
    wt_run_print(&sum, d, o, stdout);
    const int out_bad = wt_run_write_outputs(&L, d, o);
    free(L.v);
    wt_host_job_free(&hj);
    if (out_bad) return WT_EXIT_FAIL;
    return strcmp(sum.status, "completed") == 0 || strcmp(sum.status, "stopped") == 0 ? WT_EXIT_OK : WT_EXIT_FAIL;
}
