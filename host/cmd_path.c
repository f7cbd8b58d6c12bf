/* weldtrack path — inverse kinematics along a straight line (§4.1), with the
 * predictor of the corrected eq. 19 (firmware/wt_ik.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ik_cli.h"
#include "job.h"
#include "wt_kin.h"
#include "wt_linalg.h"

#define PATH_MAX_STEPS 10000
#define TRACE_PER_POINT 64 /* iterates kept per point (a path point needs a handful) */

static void help(FILE *f)
{
    fprintf(f,
            "usage: weldtrack path (--robot NAME | --robot-file F) --line x,y,z:x,y,z --steps N\n"
            "                      [--rot rx,ry,rz] [--q0 q1,...] [--method paper|dls] [--tol T]\n"
            "                      [--max-iter N] [--trace] [--json]\n"
            "       weldtrack path (--robot NAME | --robot-file F) (--seam SPEC | --seam-file F) --steps N\n"
            "                      [--torch \"work=DEG travel=DEG spin=free|fixed|DEG\"] [...the same options]\n\n"
            "Solve the inverse kinematics at the N+1 points l = 0..N of the straight line A -> B\n"
            "(point l = A + l (B - A)/N, equal time intervals), the job of the paper's section 4.1.\n"
            "Point 0 is solved from --q0 (default: home), point 1 from q(t0), every later point from\n"
            "the linear prediction (the corrected eq. 19)\n"
            "    q0(t_l) = q(t_l-1) + (q(t_l-1) - q(t_l-2)) (t_l - t_l-1)/(t_l-1 - t_l-2).\n"
            "Printed per point: the target, the prediction q(0), the solution and its iterations\n"
            "(--trace: every iterate q(1), q(2), ...).\n\n"
            "  --seam SPEC      any seam instead of a line (docs/seams.md; placed at the robot's\n"
            "                   work_origin without placement keys): N equal arc-length intervals, the\n"
            "                   target at each point the torch pose (6 axes) or the position (2-3 axes)\n"
            "  --rot rx,ry,rz   constant TCP orientation (rotation vector, rad) along the line, for a\n"
            "                   robot that tracks orientation (ur5); without it only x,y,z are matched.\n"
            "  other options as for `weldtrack ik` (see weldtrack ik --help). The paper's Table 1\n"
            "  (unit-free, the paper method ignores joint limits):\n"
            "    weldtrack path --robot rtt --line 30,100,120:-50,-50,60 --steps 10 --q0 0,0,50 --method paper\n"
            "  --json   one object {\"status\", \"points\": [{\"l\", \"target\", \"q_pred\", \"q\", \"iterations\",\n"
            "           \"status\", \"trace\"}, ...]}.\n\n"
            "exit: 0 every point converged; 1 a point failed (its status printed, the path stops\n"
            "there); 2 bad usage.\n"
            "robots: %s\n",
            cli_robot_list());
}

static int parse_line(const char *s, double A[3], double B[3])
{
    const char *colon = strchr(s, ':');
    if (!colon || strchr(colon + 1, ':')) {
        cli_err("path", "--line: '%s' is not x,y,z:x,y,z", s);
        return -1;
    }
    char a[512], why[256];
    const size_t la = (size_t)(colon - s);
    if (la >= sizeof a) { cli_err("path", "--line: value too long"); return -1; }
    memcpy(a, s, la);
    a[la] = '\0';
    if (cli_parse_vec(a, A, 3, 3, NULL, why, sizeof why)) { cli_err("path", "--line start: %s", why); return -1; }
    if (cli_parse_vec(colon + 1, B, 3, 3, NULL, why, sizeof why)) { cli_err("path", "--line end: %s", why); return -1; }
    return 0;
}

int cmd_path(int argc, char **argv)
{
    static const char *C = "path";
    ikcli_args a;
    memset(&a, 0, sizeof a);
    const char *line = NULL, *steps = NULL, *rot = NULL, *seam = NULL, *seam_file = NULL, *torch = NULL;
    for (int i = 1; i < argc; ++i) {
        const char *s = argv[i];
        if (!strcmp(s, "--help") || !strcmp(s, "-h")) { help(stdout); return WT_EXIT_OK; }
        const int c = ikcli_common_arg(C, &a, argc, argv, &i);
        if (c < 0) return WT_EXIT_USAGE;
        if (c > 0) continue;
        if ((!strcmp(s, "--line") || !strcmp(s, "--steps") || !strcmp(s, "--rot") || !strcmp(s, "--seam") ||
             !strcmp(s, "--seam-file") || !strcmp(s, "--torch")) && i + 1 >= argc) {
            cli_err(C, "%s needs a value", s);
            return WT_EXIT_USAGE;
        }
        if (!strcmp(s, "--line")) line = argv[++i];
        else if (!strcmp(s, "--steps")) steps = argv[++i];
        else if (!strcmp(s, "--rot")) rot = argv[++i];
        else if (!strcmp(s, "--seam")) seam = argv[++i];
        else if (!strcmp(s, "--seam-file")) seam_file = argv[++i];
        else if (!strcmp(s, "--torch")) torch = argv[++i];
        else { cli_err(C, "unknown argument '%s' (see --help)", s); return WT_EXIT_USAGE; }
    }
    wt_robot_desc d;
    wt_ik_config cfg;
    float q0[WT_MAX_JOINTS];
    if (ikcli_setup(C, &a, &d, &cfg, q0)) return WT_EXIT_USAGE;
    if (!!line + !!seam + !!seam_file != 1) {
        cli_err(C, "give exactly one of --line x,y,z:x,y,z, --seam SPEC or --seam-file F");
        return WT_EXIT_USAGE;
    }
    if (!steps) { cli_err(C, "--steps N is required"); return WT_EXIT_USAGE; }
    if ((seam || seam_file) && rot) { cli_err(C, "--rot: a seam gives the torch orientation (use --torch)"); return WT_EXIT_USAGE; }
    if (line && torch) { cli_err(C, "--torch: only with --seam (a line has no torch frame)"); return WT_EXIT_USAGE; }
    double A[3] = { 0, 0, 0 }, B[3] = { 0, 0, 0 };
    if (line && parse_line(line, A, B)) return WT_EXIT_USAGE;
    static wt_host_job hj;
    int have_seam = 0;
    if (seam || seam_file) {
        wt_job_args ja;
        memset(&ja, 0, sizeof ja);
        ja.seam_spec = seam;
        ja.seam_file = seam_file;
        ja.torch_spec = torch;
        ja.speed_m_s = 0.01;
        char err[1024];
        if (wt_host_job_prepare(&hj, &d, &ja, err, sizeof err)) {
            cli_err(C, "%s", err);
            return WT_EXIT_USAGE;
        }
        have_seam = 1;
        /* spin=free (or the robot file's tool_symmetric 1): the spin planner
         * chooses the torch's spin along the seam; point 0 starts on its arm branch */
        if (wt_host_job_plan_spin(&hj, &d.robot, q0, err, sizeof err)) {
            cli_err(C, "%s", err);
            wt_host_job_free(&hj);
            return WT_EXIT_FAIL;
        }
        if (hj.job.spin.n) memcpy(q0, hj.job.q_start, sizeof q0);
    }
    long N;
    if (cli_parse_int(steps, 1, PATH_MAX_STEPS, &N)) {
        cli_err(C, "--steps: '%s' is not an integer in 1..%d", steps, PATH_MAX_STEPS);
        return WT_EXIT_USAGE;
    }
    wt_robot r = d.robot;
    float R[16];
    wt_tf_identity_f32(R);
    if (rot) {
        if (!ikcli_has_rot_rows(&r)) {
            cli_err(C, "--rot: robot %s tracks only %s (no orientation)", d.name, ikcli_task_str(&r));
            return WT_EXIT_USAGE;
        }
        double v[3];
        char why[256];
        if (cli_parse_vec(rot, v, 3, 3, NULL, why, sizeof why)) { cli_err(C, "--rot: %s", why); return WT_EXIT_USAGE; }
        const float p0[3] = { 0, 0, 0 }, rv[3] = { (float)v[0], (float)v[1], (float)v[2] };
        wt_tf_from_pose_f32(p0, rv, R);
    } else if (!(have_seam && ikcli_has_rot_rows(&r)) && ikcli_position_task(&r) == 0) {
        cli_err(C, "robot %s tracks no position rows (task %s)", d.name, ikcli_task_str(&d.robot));
        return WT_EXIT_USAGE;
    }

    const int count = (int)N + 1, n = r.n;
    const int iter_cap = cfg.method == WT_IK_PAPER ? cfg.paper.max_iter : cfg.dls.max_iter;
    const int cap = iter_cap < TRACE_PER_POINT ? iter_cap : TRACE_PER_POINT;
    wt_ik_target *tg = calloc((size_t)count, sizeof *tg);
    wt_ik_point *pt = calloc((size_t)count, sizeof *pt);
    float (*tr)[WT_MAX_JOINTS] = calloc((size_t)count * (size_t)cap, sizeof *tr);
    if (!tg || !pt || !tr) {
        cli_err(C, "out of memory");
        free(tg); free(pt); free(tr);
        return WT_EXIT_FAIL;
    }
    for (int l = 0; l < count && have_seam; ++l) {
        /* the torch pose at s_l = l·L/N (the position rows for 2–3 axes) */
        tg[l].t_s = (float)l;
        const double sl = l == count - 1 ? hj.length_m : hj.length_m * (double)l / (double)N;
        wt_seam_point_f32 sp;
        wt_torch_target_f32 tt;
        if (wt_seam_eval_f32(&hj.seam, (float)sl, &sp) != WT_OK ||
            wt_torch_target_at_f32(&sp, &hj.job.torch, 0.0f, 0.0f, NULL, &tt) != WT_OK ||
            wt_torch_spin_apply_f32(&hj.job.spin, (float)sl, 0.0f, 0.0f, &tt, NULL) != WT_OK) {
            cli_err(C, "the seam cannot be evaluated at s = %.6g m", sl);
            free(tg); free(pt); free(tr); wt_host_job_free(&hj);
            return WT_EXIT_FAIL;
        }
        memcpy(tg[l].T, tt.T, sizeof tt.T);
    }
    for (int l = 0; l < count && !have_seam; ++l) {
        tg[l].t_s = (float)l; /* equal intervals: the predictor uses only their ratio */
        memcpy(tg[l].T, R, sizeof R);
        const double u = (double)l / (double)N;
        for (int k = 0; k < 3; ++k) {
            double v = (1.0 - u) * A[k] + u * B[k];
            if (fabs(v) < 1e-12 * (fabs(A[k]) + fabs(B[k]))) v = 0.0; /* print 0, not 1e-17 */
            tg[l].T[4 * k + 3] = (float)v;
        }
    }
    int done = 0;
    const wt_status st = wt_ik_path_solve_f32(&r, &cfg, tg, count, q0, pt, tr, cap, &done);
    if (st == WT_E_ARG || st == WT_E_NONFINITE) { /* the inputs were checked: cannot happen */
        cli_err(C, "%s", wt_status_str(st));
        free(tg); free(pt); free(tr);
        return WT_EXIT_USAGE;
    }
    const int shown = st == WT_OK ? count : done + 1; /* the failed point too */

    if (a.json) {
        jw_t w;
        jw_init(&w, stdout);
        jw_obj(&w);
        jw_key(&w, "robot"); jw_str(&w, d.name);
        jw_key(&w, "method"); jw_str(&w, ikcli_method_name(cfg.method));
        jw_key(&w, "task"); jw_str(&w, ikcli_task_str(&r));
        jw_key(&w, "status"); jw_str(&w, wt_status_str(st));
        jw_key(&w, "steps"); jw_int(&w, N);
        jw_key(&w, "points"); jw_arr(&w);
        for (int l = 0; l < shown && l < count; ++l) {
            const float p[3] = { tg[l].T[3], tg[l].T[7], tg[l].T[11] };
            jw_obj(&w);
            jw_key(&w, "l"); jw_int(&w, l);
            jw_key(&w, "t"); jw_num(&w, (double)tg[l].t_s);
            jw_key(&w, "target"); ikcli_json_floats(&w, p, 3);
            jw_key(&w, "status"); jw_str(&w, wt_status_str(pt[l].status));
            jw_key(&w, "q_pred"); ikcli_json_floats(&w, pt[l].q_pred, n);
            jw_key(&w, "q"); ikcli_json_floats(&w, pt[l].res.q, n);
            jw_key(&w, "iterations"); jw_int(&w, pt[l].res.iterations);
            if (have_seam) { jw_key(&w, "s"); jw_num(&w, l == count - 1 ? hj.length_m : hj.length_m * l / (double)N); }
            jw_key(&w, "error"); jw_num(&w, (double)pt[l].res.err_pos_m);
            jw_key(&w, "in_limits"); jw_bool(&w, pt[l].res.in_limits);
            jw_key(&w, "trace"); ikcli_json_trace(&w, tr + (size_t)l * (size_t)cap, pt[l].res.trace_len, n);
            jw_end(&w);
        }
        jw_end(&w);
        jw_end(&w);
        jw_finish(&w);
    } else {
        if (have_seam)
            printf("path %s, method %s, task %s: seam %s (%s), length %.6g m, %ld intervals of %.4g m\n", d.name,
                   ikcli_method_name(cfg.method), ikcli_task_str(&r), hj.spec.kind, wt_seam_kind_str(hj.spec.def.kind),
                   hj.length_m, N, hj.length_m / (double)N);
        else
            printf("path %s, method %s, task %s: line (%.6g, %.6g, %.6g) -> (%.6g, %.6g, %.6g), %ld intervals\n",
                   d.name, ikcli_method_name(cfg.method), ikcli_task_str(&r), A[0], A[1], A[2], B[0], B[1], B[2], N);
        int outside = 0;
        for (int l = 0; l < shown && l < count; ++l) {
            const wt_ik_point *p = &pt[l];
            printf("  l=%-3d target (%.6g, %.6g, %.6g)\n", l, (double)tg[l].T[3], (double)tg[l].T[7],
                   (double)tg[l].T[11]);
            printf("        q(0)  ");
            ikcli_print_q(stdout, p->q_pred, n);
            printf("%s\n", l == 0 ? "  (--q0)" : l == 1 ? "  (q(t0))" : "  (eq. 19)");
            if (a.trace)
                for (int k = 0; k < p->res.trace_len; ++k) {
                    printf("        q(%d)%*s", k + 1, k + 1 < 10 ? 2 : 1, "");
                    ikcli_print_q(stdout, tr[(size_t)l * (size_t)cap + (size_t)k], n);
                    printf("\n");
                }
            printf("        q     ");
            ikcli_print_q(stdout, p->res.q, n);
            printf("  %s, %d iteration%s, error %.3g\n", wt_status_str(p->status), p->res.iterations,
                   p->res.iterations == 1 ? "" : "s", (double)p->res.err_pos_m);
            if (!p->res.in_limits) outside = 1;
        }
        if (outside) printf("  note: some q are outside the joint limits of %s (the paper's method ignores limits)\n", d.name);
    }
    free(tg); free(pt); free(tr);
    if (have_seam) wt_host_job_free(&hj);
    if (st != WT_OK) {
        fflush(stdout); /* the result block first, then the error line */
        cli_err(C, "point l=%d: %s: %s", done, wt_status_str(st), ikcli_status_hint(st, cfg.method));
        return WT_EXIT_FAIL;
    }
    return WT_EXIT_OK;
}
