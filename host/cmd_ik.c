/* weldtrack ik — inverse kinematics of one target (firmware/wt_ik.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ik_cli.h"
#include "ikfixed.h"
#include "json.h"
#include "spinplan.h"
#include "wt_kin.h"
#include "wt_torch_spin.h"
#include "wt_linalg.h"

static void help(FILE *f)
{
    fprintf(f,
            "usage: weldtrack ik (--robot NAME | --robot-file F) (--target x,y,z | --pose x,y,z,rx,ry,rz)\n"
            "                    [--spin free|fixed|DEG] [--q0 q1,...] [--method paper|dls] [--tol T] [--max-iter N]\n"
            "                    [--trace] [--fixed] [--json]\n\n"
            "Solve the inverse kinematics for one target and print the joint values.\n\n"
            "  --target x,y,z   a TCP position (m). The robot's position task rows are matched: x,y for\n"
            "                   rr_planar and pp_gantry (z ignored; \"x,y\" alone also works), x,y,z for\n"
            "                   rtt and rp_helix (which has 2 joints: least squares), x,y,z only for ur5.\n"
            "  --pose x,y,z,rx,ry,rz  position and rotation vector (rad, axis*angle) of the TCP, for a\n"
            "                   robot that tracks orientation (ur5).\n"
            "  --spin free|fixed|DEG  with --pose, for an axisymmetric tool (a welding torch): the\n"
            "                   rotation about the tool's z axis is free (the pose is 5-D: the TCP and\n"
            "                   the tool axis). free: the spin in 5-degree steps with the largest joint-\n"
            "                   limit margin and manipulability (host/spinplan.h); DEG: the pose turned\n"
            "                   by DEG about its z; fixed (default): the pose as given.\n"
            "  --q0 q1,...      initial guess (rad | m); default: the robot's home configuration.\n"
            "  --method dls     (default) damped least squares / Levenberg-Marquardt: respects joint\n"
            "                   limits, tolerance 1e-5 m and 1e-5 rad, restarts from fixed seeds if stuck.\n"
            "  --method paper   the paper's successive approximation (Newton on T elements: x y z, or\n"
            "                   t12 t13 t23 t14 t24 t34 for 6 axes); stops when every |dq| <= T (default\n"
            "                   1e-3). It IGNORES JOINT LIMITS, so the paper's unit-free example runs on\n"
            "                   the rtt preset as printed (the answer lies outside its limits, noted):\n"
            "                     weldtrack ik --robot rtt --target 30,100,120 --q0 0,0,50 --method paper --trace\n"
            "                   From --q0 0,0,0 the system is singular and reported as such. The same\n"
            "                   target with --method dls reports joint-limit (the rtt reaches 1 m).\n"
            "  --tol T          paper: |dq| tolerance; dls: position (m) and rotation (rad) tolerance.\n"
            "  --max-iter N     iteration cap, 1..%d (default: paper 50, dls 500).\n"
            "  --trace          print every iterate q(1), q(2), ... (always in --json as \"trace\").\n"
            "  --json           one JSON object: {\"status\", \"q\", \"iterations\", \"error\", \"trace\", ...}.\n"
            "  --fixed          the paper's Newton step in Q31 fixed point (rtt, rr_planar, pp_gantry\n"
            "                   classes; positions only; docs/fixed-point.md), as the Cortex-M3 runs it.\n\n"
            "exit: 0 converged; 1 the solver failed (status printed: singular, max-iterations,\n"
            "unreachable, joint-limit; the best point is still printed); 2 bad usage.\n"
            "robots: %s\n",
            WT_IK_MAX_ITER, cli_robot_list());
}

/* --fixed: the Q31 successive-approximation kernels (host/ikfixed.h) for the
 * rtt, rr and pp classes, exactly as the integer-only target runs them. */
static int run_fixed(const char *C, const wt_robot_desc *d, const double p[3], const float q0f[], int json)
{
    wt_ikfixed fx;
    char err[256];
    if (wt_ikfixed_init(d, &fx, err, sizeof err)) {
        cli_err(C, "--fixed: %s", err);
        return WT_EXIT_USAGE;
    }
    double tgt[3], seed[WT_MAX_JOINTS], q[WT_MAX_JOINTS];
    for (int k = 0; k < fx.task_dim; ++k) tgt[k] = p[fx.rows[k]];
    for (int j = 0; j < fx.n; ++j) q[j] = seed[j] = q0f[j];
    int iters = 0;
    const wt_status st = wt_ikfixed_solve(&fx, tgt, seed, q, &iters);
    double T[16];
    double e2 = 0;
    wt_fk_f64(&d->robot, q, T);
    for (int k = 0; k < fx.task_dim; ++k) {
        const double e = T[4 * fx.rows[k] + 3] - tgt[k];
        e2 += e * e;
    }
    if (json) {
        jw_t w;
        jw_init(&w, stdout);
        jw_obj(&w);
        jw_key(&w, "robot"); jw_str(&w, d->name);
        jw_key(&w, "method"); jw_str(&w, "paper-q31");
        jw_key(&w, "class"); jw_str(&w, wt_ikfixed_kind_name(fx.kind));
        jw_key(&w, "status"); jw_str(&w, wt_status_str(st));
        jw_key(&w, "q0"); jw_num_arr(&w, seed, fx.n);
        jw_key(&w, "q"); jw_num_arr(&w, q, fx.n);
        jw_key(&w, "iterations"); jw_int(&w, iters);
        jw_key(&w, "error"); jw_num(&w, sqrt(e2));
        const double tcp[3] = { T[3], T[7], T[11] };
        jw_key(&w, "tcp"); jw_num_arr(&w, tcp, 3);
        jw_key(&w, "trace"); jw_arr(&w); jw_end(&w); /* the q31 kernels keep no trace */
        jw_end(&w);
        jw_finish(&w);
    } else {
        printf("ik %s, method paper in fixed point (Q31 kernels for the %s class, docs/fixed-point.md)\n", d->name,
               wt_ikfixed_kind_name(fx.kind));
        printf("  target  (");
        for (int k = 0; k < fx.task_dim; ++k) printf("%s%.9g", k ? ", " : "", tgt[k]);
        printf(")\n  status  %s after %d iterations\n  q       %s(", wt_status_str(st), iters,
               st == WT_OK ? "" : "(last iterate, not a solution) ");
        for (int j = 0; j < fx.n; ++j) printf("%s%.9g", j ? ", " : "", q[j]);
        printf(")\n  TCP     (%.9g, %.9g, %.9g), position error %.3g m (double FK)\n", T[3], T[7], T[11], sqrt(e2));
    }
    if (st != WT_OK) {
        cli_err(C, "--fixed: %s", wt_status_str(st));
        return WT_EXIT_FAIL;
    }
    return WT_EXIT_OK;
}

int cmd_ik(int argc, char **argv)
{
    static const char *C = "ik";
    ikcli_args a;
    memset(&a, 0, sizeof a);
    const char *target = NULL, *pose = NULL, *spin = NULL;
    int fixed = 0;
    for (int i = 1; i < argc; ++i) {
        const char *s = argv[i];
        if (!strcmp(s, "--help") || !strcmp(s, "-h")) { help(stdout); return WT_EXIT_OK; }
        if (!strcmp(s, "--fixed")) { fixed = 1; continue; }
        const int c = ikcli_common_arg(C, &a, argc, argv, &i);
        if (c < 0) return WT_EXIT_USAGE;
        if (c > 0) continue;
        if ((!strcmp(s, "--target") || !strcmp(s, "--pose") || !strcmp(s, "--spin")) && i + 1 >= argc) {
            cli_err(C, "%s needs a value", s);
            return WT_EXIT_USAGE;
        }
        if (!strcmp(s, "--target")) target = argv[++i];
        else if (!strcmp(s, "--pose")) pose = argv[++i];
        else if (!strcmp(s, "--spin")) {
            if (spin) { cli_err(C, "--spin given twice"); return WT_EXIT_USAGE; }
            spin = argv[++i];
        }
        else { cli_err(C, "unknown argument '%s' (see --help)", s); return WT_EXIT_USAGE; }
    }
    wt_robot_desc d;
    wt_ik_config cfg;
    float q0[WT_MAX_JOINTS];
    if (ikcli_setup(C, &a, &d, &cfg, q0)) return WT_EXIT_USAGE;
    if (!!target == !!pose) {
        cli_err(C, "give exactly one of --target x,y,z or --pose x,y,z,rx,ry,rz");
        return WT_EXIT_USAGE;
    }
    wt_robot r = d.robot;
    float T[16];
    if (target) {
        if (ikcli_position_task(&r) == 0) {
            cli_err(C, "--target: robot %s tracks no position rows (task %s)", d.name, ikcli_task_str(&d.robot));
            return WT_EXIT_USAGE;
        }
        double p[3];
        if (ikcli_parse_position(C, "--target", target, &r, p)) return WT_EXIT_USAGE;
        if (fixed) return run_fixed(C, &d, p, q0, a.json);
        wt_tf_identity_f32(T);
        T[3] = (float)p[0];
        T[7] = (float)p[1];
        T[11] = (float)p[2];
    } else {
        if (fixed) {
            cli_err(C, "--fixed: the fixed-point IK solves positions only: use --target");
            return WT_EXIT_USAGE;
        }
        if (!ikcli_has_rot_rows(&r)) {
            cli_err(C, "--pose: robot %s tracks only %s (no orientation); use --target", d.name, ikcli_task_str(&r));
            return WT_EXIT_USAGE;
        }
        double v[6];
        char why[256];
        if (cli_parse_vec(pose, v, 6, 6, NULL, why, sizeof why)) {
            cli_err(C, "--pose: %s", why);
            return WT_EXIT_USAGE;
        }
        const float p[3] = { (float)v[0], (float)v[1], (float)v[2] }, rv[3] = { (float)v[3], (float)v[4], (float)v[5] };
        wt_tf_from_pose_f32(p, rv, T);
    }
    double spin_rad = 0.0;
    int spin_free = 0;
    if (spin) {
        double deg;
        if (!pose || r.task_dim != 6) {
            cli_err(C, "--spin: only with --pose on a robot with a six-axis pose task (the spin turns the tool about its z)");
            return WT_EXIT_USAGE;
        }
        if (!strcmp(spin, "free")) spin_free = 1;
        else if (!strcmp(spin, "fixed")) spin_rad = 0.0;
        else if (!cli_parse_num(spin, &deg) && fabs(deg) <= 720.0) spin_rad = deg * M_PI / 180.0;
        else {
            cli_err(C, "--spin %s: must be free, fixed or an angle in degrees within ±720", spin);
            return WT_EXIT_USAGE;
        }
        float Ts[16];
        if (spin_free) {
            if (wt_spinplan_pose(&r, &cfg, T, q0, &spin_rad, Ts)) {
                cli_err(C, "--spin free: no spin about the tool axis reaches this pose inside the joint limits");
                return WT_EXIT_FAIL;
            }
        } else {
            wt_torch_target_f32 tg;
            memset(&tg, 0, sizeof tg);
            memcpy(tg.T, T, sizeof tg.T);
            wt_torch_turn_f32(&tg, (float)spin_rad, 0.0f, 0.0f);
            memcpy(Ts, tg.T, sizeof Ts);
        }
        memcpy(T, Ts, sizeof Ts);
    }

    const int cap = cfg.method == WT_IK_PAPER ? cfg.paper.max_iter : cfg.dls.max_iter;
    float (*trace)[WT_MAX_JOINTS] = calloc((size_t)cap, sizeof *trace);
    if (!trace) { cli_err(C, "out of memory"); return WT_EXIT_FAIL; }
    wt_ik_result res;
    const wt_status st = wt_ik_solve_f32(&r, &cfg, T, q0, &res, trace, cap);
    if (st == WT_E_ARG || st == WT_E_NONFINITE) { /* the inputs were checked: a value too large to compute with */
        cli_err(C, "%s: the inputs are finite but too large to compute with (check %s%s)", wt_status_str(st),
                target ? "--target" : "--pose", a.q0 ? " and --q0" : "");
        free(trace);
        return WT_EXIT_USAGE;
    }
    const int n = r.n;
    if (a.json) {
        jw_t w;
        jw_init(&w, stdout);
        jw_obj(&w);
        jw_key(&w, "robot"); jw_str(&w, d.name);
        jw_key(&w, "method"); jw_str(&w, ikcli_method_name(cfg.method));
        jw_key(&w, "task"); jw_str(&w, ikcli_task_str(&r));
        jw_key(&w, "status"); jw_str(&w, wt_status_str(st));
        jw_key(&w, "q0"); ikcli_json_floats(&w, q0, n);
        jw_key(&w, "q"); ikcli_json_floats(&w, res.q, n);
        jw_key(&w, "iterations"); jw_int(&w, res.iterations);
        jw_key(&w, "error"); jw_num(&w, (double)res.err_pos_m);
        jw_key(&w, "error_rot"); jw_num(&w, (double)res.err_rot_rad);
        jw_key(&w, "tcp"); ikcli_json_floats(&w, res.p_m, 3);
        jw_key(&w, "in_limits"); jw_bool(&w, res.in_limits);
        if (spin) {
            double qd[WT_MAX_JOINTS];
            for (int j = 0; j < n; ++j) qd[j] = res.q[j];
            jw_key(&w, "spin_deg"); jw_num(&w, spin_rad * 180.0 / M_PI);
            jw_key(&w, "limit_margin_rad"); jw_num(&w, wt_spinplan_margin(&r, qd));
            jw_key(&w, "manipulability"); jw_num(&w, wt_spinplan_manip(&r, qd));
        }
        jw_key(&w, "trace"); ikcli_json_trace(&w, trace, res.trace_len, n);
        jw_end(&w);
        jw_finish(&w);
    } else {
        printf("ik %s, method %s, task %s\n", d.name,
               cfg.method == WT_IK_PAPER ? "paper (successive approximation, joint limits ignored)"
                                         : "dls (damped least squares, joint limits respected)",
               ikcli_task_str(&r));
        printf("  target  (%.6g, %.6g, %.6g)", (double)T[3], (double)T[7], (double)T[11]);
        if (pose) {
            float rv[3];
            wt_rotvec_from_tf_f32(T, rv);
            printf(" rotvec (%.6g, %.6g, %.6g)", (double)rv[0], (double)rv[1], (double)rv[2]);
        }
        printf("\n  q(0)    ");
        ikcli_print_q(stdout, q0, n);
        printf("\n");
        if (a.trace)
            for (int k = 0; k < res.trace_len; ++k) {
                printf("  q(%d)%*s", k + 1, k + 1 < 10 ? 4 : k + 1 < 100 ? 3 : 2, "");
                ikcli_print_q(stdout, trace[k], n);
                printf("\n");
            }
        printf("  status  %s after %d iteration%s\n", wt_status_str(st), res.iterations,
               res.iterations == 1 ? "" : "s");
        printf("  q       ");
        ikcli_print_q(stdout, res.q, n);
        printf("\n  TCP     (%.6g, %.6g, %.6g), position error %.3g", (double)res.p_m[0], (double)res.p_m[1],
               (double)res.p_m[2], (double)res.err_pos_m);
        if (ikcli_has_rot_rows(&r)) printf(", rotation error %.3g rad", (double)res.err_rot_rad);
        printf("\n");
        if (spin) {
            double qd[WT_MAX_JOINTS];
            for (int j = 0; j < n; ++j) qd[j] = res.q[j];
            printf("  spin    %.1f deg about the tool axis (%s), joint-limit margin %.4f rad, |det J| %.4g\n",
                   spin_rad * 180.0 / M_PI, spin_free ? "chosen: spin free" : "given", wt_spinplan_margin(&r, qd),
                   wt_spinplan_manip(&r, qd));
        }
        if (!res.in_limits) printf("  note: q is outside the joint limits of %s (the paper's method ignores limits)\n", d.name);
    }
    free(trace);
    if (st != WT_OK) {
        fflush(stdout); /* the result block first, then the error line */
        cli_err(C, "%s: %s", wt_status_str(st), ikcli_status_hint(st, cfg.method));
        return WT_EXIT_FAIL;
    }
    return WT_EXIT_OK;
}
