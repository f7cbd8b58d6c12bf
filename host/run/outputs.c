/* outputs.c — what `weldtrack run` leaves behind: --out DIR (run.csv,
 * run.lcmlog, the plots) and --log FILE; and the check, before anything
 * moves, that both can be written (outputs.h). */
#include "outputs.h"
#include "paths.h"

#include <errno.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "transport.h"
#include "wt_lcm_conv.h"
#include "wt_lcm_log.h"

#ifndef WT_SRC_DIR
#define WT_SRC_DIR "."
#endif

/* A file we may create or overwrite: an existing regular file we can write,
 * or a new name in a directory we can write. */
static int check_file(const char *path, char *why, size_t n)
{
    struct stat st;
    if (stat(path, &st) == 0) {
        if (!S_ISREG(st.st_mode)) { snprintf(why, n, "not a regular file"); return -1; }
        if (access(path, W_OK) != 0) { snprintf(why, n, "%s", strerror(errno)); return -1; }
        return 0;
    }
    if (errno != ENOENT) { snprintf(why, n, "%s", strerror(errno)); return -1; }
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s", path);
    const char *dir = dirname(tmp);
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) { snprintf(why, n, "%s: no such directory", dir); return -1; }
    if (access(dir, W_OK | X_OK) != 0) { snprintf(why, n, "%s: %s", dir, strerror(errno)); return -1; }
    return 0;
}

int wt_run_check_outputs(const wt_run_opts *o, char *err, size_t errlen)
{
    char why[512];
    if (o->log_path && check_file(o->log_path, why, sizeof why) < 0) {
        snprintf(err, errlen, "--log %s: %s", o->log_path, why);
        return -1;
    }
    if (!o->out_dir) return 0;
    struct stat st;
    if (stat(o->out_dir, &st) != 0) {
        if (errno != ENOENT || mkdir(o->out_dir, 0777) != 0) {
            snprintf(err, errlen, "--out %s: %s", o->out_dir, strerror(errno));
            return -1;
        }
    } else if (!S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "--out %s: not a directory", o->out_dir);
        return -1;
    }
    if (access(o->out_dir, W_OK | X_OK) != 0) {
        snprintf(err, errlen, "--out %s: %s", o->out_dir, strerror(errno));
        return -1;
    }
    return 0;
}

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
    fprintf(f, ",sat,spin_rad,err_axis_rad\n");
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
        fprintf(f, ",%u,%.9g,%.4g\n", t->sat_now, rec->spin_rad, rec->err_axis_rad);
    }
    if (fclose(f) != 0) return -EIO;
    return 0;
}

/* The LCM log of a run's records: what the bus would carry. */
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

/* scripts/plot_run.py with matplotlib from the project's .venv. */
static int plots(const char *out_dir)
{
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
    fflush(NULL);
    const pid_t pid = fork();
    if (pid == 0) {
        char script[4096], csv[4096];
        wt_data_path("scripts/plot_run.py", script, sizeof script); /* cad: installed or the source tree */
        snprintf(csv, sizeof csv, "%s/run.csv", out_dir);
        execl(py, py, script, csv, out_dir, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        cli_err("run", "plots not written: plot_run.py failed (status %d)", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        return 1;
    }
    return 0;
}

int wt_run_write_outputs(const wt_run_log *L, const wt_robot_desc *d, const wt_run_opts *o)
{
    const wt_transport *t = o->transport ? o->transport : wt_transports[0];
    int bad = 0;
    if (o->log_path && !t->log_live) {
        const int rc = write_lcm_log(L, &d->robot, o->log_path);
        if (rc < 0) { cli_err("run", "--log %s: %s", o->log_path, strerror(-rc)); bad = 1; }
    }
    if (!o->out_dir) return bad;
    char path[4200];
    snprintf(path, sizeof path, "%s/run.csv", o->out_dir);
    int rc = write_csv(L, &d->robot, path);
    if (rc < 0) { cli_err("run", "%s: %s", path, strerror(-rc)); return 1; }
    if (!t->out_lcmlog_live) {
        snprintf(path, sizeof path, "%s/run.lcmlog", o->out_dir);
        rc = write_lcm_log(L, &d->robot, path);
        if (rc < 0) { cli_err("run", "%s: %s", path, strerror(-rc)); bad = 1; }
    }
    return plots(o->out_dir) ? 1 : bad;
}
