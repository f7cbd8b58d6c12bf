#include "ik_cli.h"

#include <string.h>

static const char *const row_names[] = { "x", "y", "z", "rx", "ry", "rz" };

int ikcli_common_arg(const char *cmd, ikcli_args *a, int argc, char **argv, int *i)
{
    const char *s = argv[*i];
    if (!strcmp(s, "--json")) { a->json = 1; return 1; }
    if (!strcmp(s, "--trace")) { a->trace = 1; return 1; }
    const char **slot = NULL;
    if (!strcmp(s, "--robot")) slot = &a->robot;
    else if (!strcmp(s, "--robot-file")) slot = &a->robot_file;
    else if (!strcmp(s, "--q0")) slot = &a->q0;
    else if (!strcmp(s, "--method")) slot = &a->method;
    else if (!strcmp(s, "--tol")) slot = &a->tol;
    else if (!strcmp(s, "--max-iter")) slot = &a->max_iter;
    if (!slot) return 0;
    if (*i + 1 >= argc) {
        cli_err(cmd, "%s needs a value", s);
        return -1;
    }
    *slot = argv[++*i];
    return 1;
}

int ikcli_setup(const char *cmd, const ikcli_args *a, wt_robot_desc *d, wt_ik_config *cfg, float q0[WT_MAX_JOINTS])
{
    if (cli_load_robot(cmd, a->robot, a->robot_file, d)) return -1;
    const wt_robot *r = &d->robot;
    wt_ik_default_config(cfg);
    if (a->method) {
        if (!strcmp(a->method, "paper")) cfg->method = WT_IK_PAPER;
        else if (!strcmp(a->method, "dls")) cfg->method = WT_IK_DLS;
        else {
            cli_err(cmd, "--method: '%s' is not one of paper, dls", a->method);
            return -1;
        }
    }
    for (int i = 0; i < WT_MAX_JOINTS; ++i) q0[i] = i < r->n ? r->j[i].q_home : 0.0f;
    if (a->q0) {
        double v[WT_MAX_JOINTS];
        char why[256];
        if (cli_parse_vec(a->q0, v, r->n, r->n, NULL, why, sizeof why)) {
            cli_err(cmd, "--q0: %s (robot %s has %d joints)", why, d->name, r->n);
            return -1;
        }
        for (int i = 0; i < r->n; ++i) q0[i] = (float)v[i];
    }
    if (a->tol) {
        double t;
        if (cli_parse_num(a->tol, &t) || !(t >= 1e-12) || t > 1e6) {
            cli_err(cmd, "--tol: '%s' is not a positive number in [1e-12, 1e6]", a->tol);
            return -1;
        }
        cfg->paper.tol_dq = cfg->paper.tol_task = (float)t;
        cfg->dls.tol_pos_m = cfg->dls.tol_rot_rad = (float)t;
    }
    if (a->max_iter) {
        long n;
        if (cli_parse_int(a->max_iter, 1, WT_IK_MAX_ITER, &n)) {
            cli_err(cmd, "--max-iter: '%s' is not an integer in 1..%d", a->max_iter, WT_IK_MAX_ITER);
            return -1;
        }
        cfg->paper.max_iter = cfg->dls.max_iter = (int)n;
    }
    return 0;
}

int ikcli_has_rot_rows(const wt_robot *r)
{
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] >= 3) return 1;
    return 0;
}

int ikcli_position_task(wt_robot *r)
{
    int m = 0;
    uint8_t rows[6] = { 0 };
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] < 3) rows[m++] = r->task_rows[k];
    for (int k = 0; k < 6; ++k) r->task_rows[k] = rows[k];
    r->task_dim = (uint8_t)m;
    return m;
}

const char *ikcli_task_str(const wt_robot *r)
{
    static char buf[32];
    buf[0] = '\0';
    for (int k = 0; k < r->task_dim; ++k) {
        if (k) strcat(buf, " ");
        strcat(buf, row_names[r->task_rows[k] % 6]);
    }
    return buf;
}

int ikcli_parse_position(const char *cmd, const char *opt, const char *s, const wt_robot *r, double p[3])
{
    double v[3];
    int n = 0;
    char why[256];
    int npos = 0, rows[3] = { 0 };
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] < 3 && npos < 3) rows[npos++] = r->task_rows[k];
    if (cli_parse_vec(s, v, -1, 3, &n, why, sizeof why)) {
        cli_err(cmd, "%s: %s", opt, why);
        return -1;
    }
    p[0] = p[1] = p[2] = 0.0;
    if (n == 3) {
        p[0] = v[0]; p[1] = v[1]; p[2] = v[2];
        return 0;
    }
    if (n == 2 && npos == 2) {
        p[rows[0]] = v[0];
        p[rows[1]] = v[1];
        return 0;
    }
    cli_err(cmd, "%s: '%s' has %d value%s, expected x,y,z%s", opt, s, n, n == 1 ? "" : "s",
            npos == 2 ? " (or the 2 task rows)" : "");
    return -1;
}

const char *ikcli_status_hint(wt_status st, wt_ik_method m)
{
    switch (st) {
    case WT_OK: return "converged";
    case WT_E_SINGULAR:
        return m == WT_IK_PAPER ? "the linear system is singular at this configuration (try another --q0)"
                                : "no joint moves the task at this configuration";
    case WT_E_MAXITER: return "the iteration cap was reached before convergence (raise --max-iter)";
    case WT_E_UNREACHABLE: return "the target is not reachable; the best point found is reported";
    case WT_E_LIMIT: return "the target needs a joint beyond its limits; the best point within them is reported";
    case WT_E_RANGE: return "an iterate overflowed (the method diverged)";
    default: return wt_status_str(st);
    }
}

const char *ikcli_method_name(wt_ik_method m) { return m == WT_IK_PAPER ? "paper" : "dls"; }

void ikcli_json_floats(jw_t *w, const float *v, int n)
{
    jw_arr(w);
    for (int i = 0; i < n; ++i) jw_num(w, (double)v[i]);
    jw_end(w);
}

void ikcli_json_trace(jw_t *w, float trace[][WT_MAX_JOINTS], int len, int n)
{
    jw_arr(w);
    for (int k = 0; k < len; ++k) ikcli_json_floats(w, trace[k], n);
    jw_end(w);
}

void ikcli_print_q(FILE *f, const float *q, int n)
{
    fputc('(', f);
    for (int i = 0; i < n; ++i) fprintf(f, "%s%.6g", i ? ", " : "", (double)q[i]);
    fputc(')', f);
}
