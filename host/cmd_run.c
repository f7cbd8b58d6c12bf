/* weldtrack run — the main job: the controller tracks a seam on the
 * simulated arm and reports how well (docs/run.md). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cad_cli.h"
#include "cli.h"
#include "jobfile.h"
#include "run.h"
#include "run/transport.h"

static int cmd_run_args(int argc, char **argv);

static void help(FILE *f)
{
    fprintf(f,
            "usage: weldtrack run (--robot NAME | --robot-file F) (--seam SPEC | --seam-file F)\n"
            "                     [--job F.toml|F.ini] [--accel A] [--jerk J] [--overlap M]\n"
            "                     [--weave SPEC] [--torch \"work=DEG travel=DEG spin=free|fixed|DEG\"]\n"
            "                     [--speed V]\n"
            "                     [--transport inproc|lcm|can] [--duration T] [--out DIR] [--log FILE]\n"
            "                     [--model-ee-mass on|off] [--force N] [--rate HZ] [--abort-error M]\n"
            "                     [--start-tol M] [--start-tol-rad R] [--inject KIND[=V]@T ...] [--lcm-url URL [--remote]]\n"
            "                     [--sensor \"laser key=value ...\"] [--workpiece \"key=value ...\"] [--json] [--quiet]\n"
            "                     [--plant SPEC] [--dob RATE|off] [--speed-limit auto|off]\n"
            "                     [--singular refuse|warn] [--q0 Q | --config SPEC]\n"
            "                     [--can-if IF] [--realtime] [--can-dir DIR] [--can-inject SPEC ...]\n\n"
            "The main job: the controller (firmware/wt_ctl.h) welds the seam on the simulated\n"
            "arm (sim/), in lockstep, and reports the tracking quality.\n\n"
            "  --seam SPEC        KIND key=value ... (weldtrack seam --help); without placement keys\n"
            "                     the seam is placed at the robot file's work_origin\n"
            "  --speed V          travel speed, m/s (default 0.01)\n"
            "  --accel A, --jerk J  the ramps' bounds, m/s² (default 0.1) and m/s³ (default 1)\n"
            "  --overlap M        weld a closed seam past its start by M m\n"
            "  --job F            the job from a file (TOML or INI: robot, seam, placement, torch, weave,\n"
            "                     travel, run); options given here override it (docs/run.md, \"Job files\")\n"
            "  --torch ...        work and travel angles in degrees (default: the seam kind's); spin= the\n"
            "                     turn about the torch axis: free (planned along the seam, the default\n"
            "                     for a robot file with tool_symmetric 1), fixed (tool x along the\n"
            "                     travel), or DEG (docs/seams.md 5.1)\n"
            "  --weave SPEC       weaving across the seam (zigzag|sine|circle|trapezoid ...)\n"
            "  --transport T      how the controller and the simulator are joined (below); lcm runs\n"
            "                     in a private network namespace when possible; can needs a bus that\n"
            "                     exists (vcan: scripts/vcan-run.sh; docs/can.md)\n"
            "  --lcm-url URL      lcm: use this URL on this machine's network instead of a private\n"
            "                     network namespace (to watch the run with `make spy LCM_URL=...`)\n"
            "  --remote           lcm: the controller and the simulator already run on that network\n"
            "                     (other machines: docs/lcm.md, \"Across machines\"): start nothing, supervise\n"
            "  --can-if IF        can: the interface (default $WT_CAN_IF or vcan0; FD robots $WT_CANFD_IF or vcan1)\n"
            "  --realtime         can: both processes paced by the wall clock (default: lockstep)\n"
            "  --can-dir DIR      can: keep the controller's record, the simulator's truth, both\n"
            "                     processes' statistics and the supervisor's bus.txt in DIR\n"
            "  --can-inject SPEC  can: a bus fault the simulator injects (weldtrack sim --help: --inject)\n"
            "  --duration T       stop the weld after T s of simulated time (default: the whole seam)\n"
            "  --out DIR          write DIR/run.csv (every cycle), run.json, run.lcmlog, PNG plots and\n"
            "                     report.html (docs/run.md, \"Plots and report\")\n"
            "  --log FILE         write an LCM log (lcm-logplayer replays it); over LCM: every\n"
            "                     message on the bus, as lcm-logger records it; over CAN: every\n"
            "                     frame on the bus, as `candump -L` writes it (canplayer replays it)\n"
            "  --model-ee-mass X  off: leave the torch mass out of the controller's model (the\n"
            "                     simulator keeps it), to measure the paper's point (default on)\n"
            "  --force N          force mode (two-axis Cartesian robot, e.g. pp_gantry): press the\n"
            "                     tool on the edge given by a 'curve ...' seam with N newtons\n"
            "  --rate HZ          control rate (default 1000)\n"
            "  --abort-error M    tracking error that aborts the weld, m (default 0.002; in joint-space\n"
            "                     motions the following-error limit at the TCP)\n"
            "  --start-tol M      the torch has reached the start pose within M, m (default 0.00025)\n"
            "  --start-tol-rad R  ... and within R in orientation (6 axes), rad (default 0.001)\n"
            "  --inject KIND@T    a disturbance at simulated time T s (repeatable, in process):\n"
            "                     payload=KG (the carried mass changes), offset=dx,dy,dz (m) and\n"
            "                     rot=rx,ry,rz (degrees, about the seam's origin): the workpiece moves (every\n"
            "                     seam; the summary's seam_err_* measure against the moved seam),\n"
            "                     dropout=J|all (joint J's encoder freezes, or every sensor frame stops),\n"
            "                     jump=J,COUNTS (joint J's count jumps by COUNTS), sensor_dropout (the seam\n"
            "                     sensor falls silent), stop, quickstop (supervisor commands)\n"
            "  --sensor SPEC      seam tracking with a laser line sensor on the torch (in process):\n"
            "                     \"laser lookahead=M rate=HZ latency=S noise=M outliers=FRAC fov=M points=N\"\n"
            "                     (docs/seam-tracking.md); the summary adds the error to the ACTUAL seam\n"
            "  --workpiece SPEC   the actual part: \"offset=dx,dy,dz rot=rx,ry,rz bow=A bow_lat=A wave=A,LAMBDA\"\n"
            "                     (m; rot in degrees), or the seam file's workpiece lines\n"
            "  --speed-limit M    off (default): a speed the arm cannot do along the seam is refused, naming\n"
            "                     the first point, the joint and the highest feasible speed; auto: the time\n"
            "                     law slows down there instead (the summary: speed_scaled_s, speed_min_m_s)\n"
            "  --singular M       refuse (default) or warn: a seam nearer a singularity than the law's\n"
            "                     damping threshold (manipulability, σ_min of the task Jacobian, < 0.02)\n"
            "  --q0 q1,...,qn     start from the joint solution nearest this configuration (rad | m)\n"
            "  --config SPEC      six axes: start in elbow=up|down,wrist=noflip|flip (docs/run.md)\n"
            "  --dob RATE|off     the control law's disturbance observer, ω_d in 1/s (default 80;\n"
            "                     off: the paper's computed torque alone; docs/dynamics.md §4.1)\n"
            "  --plant SPEC       the simulated arm differs from the controller's model (in process):\n"
            "                     \"mass=F inertia=F friction=F coulomb=F viscous=F stiction=R kt=F\n"
            "                     payload=KG noise=COUNTS\" (factors; per-link lists F1,...,Fn; docs/run.md)\n"
            "  --json             print the summary as one JSON object (on every outcome, refusals\n"
            "                     included; statistics that were not measured are null)\n"
            "  --quiet            no progress line\n\n"
            "robots: %s\n"
            "Exit 0: weld completed; 1: refused, aborted or faulted (the reason printed); 2: bad usage.\n",
            cli_robot_list());
    fprintf(f, "transports:");
    for (int i = 0; wt_transports[i]; ++i) fprintf(f, "\n  %-8s %s", wt_transports[i]->name, wt_transports[i]->summary);
    fprintf(f, "\n");
}

/* A usage error: said on stderr and, with --json, as the run's one JSON
 * object (status "refused"). Returns WT_EXIT_USAGE. */
static int usage(const wt_robot_desc *d, const wt_run_opts *o, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int usage(const wt_robot_desc *d, const wt_run_opts *o, const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    cli_err("run", "%s", buf);
    wt_run_print_refusal(d, o, "refused", buf, NAN);
    return WT_EXIT_USAGE;
}

/* --json anywhere: refusals found while parsing print the object too. */
static int wants_json(int argc, char **argv)
{
    for (int i = 1; i < argc; ++i)
        if (!strcmp(argv[i], "--json")) return 1;
    return 0;
}

/* A usage error found before run parses its arguments (host/main.c: the
 * commands table's conventions): on stderr, and with --json the refusal object. */
int cmd_run_refuse(int argc, char **argv, const char *why)
{
    wt_run_opts o;
    wt_run_opts_default(&o);
    o.json = wants_json(argc, argv);
    return usage(NULL, &o, "%s", why);
}

int cmd_run(int argc, char **argv)
{
    if (!cad_has_opt(argc, argv, "--job")) return cmd_run_args(argc, argv);
    /* cad: host/jobfile.c merges the file with the command line (the command line wins) */
    int n;
    char **v;
    char err[1200];
    if (wt_jobfile_argv(argc, argv, &n, &v, err, sizeof err)) {
        wt_run_opts o;
        wt_run_opts_default(&o);
        o.json = wants_json(argc, argv);
        return usage(NULL, &o, "%s", err); /* a bad job file is a refusal too: the JSON object with --json */
    }
    const int rc = cmd_run_args(n, v);
    wt_jobfile_argv_free(n, v);
    return rc;
}

static int cmd_run_args(int argc, char **argv)
{
    wt_run_opts o;
    wt_run_opts_default(&o);
    o.json = wants_json(argc, argv);
    const char *injects[WT_RUN_MAX_INJECT];
    const char *name = NULL, *file = NULL;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { help(stdout); return WT_EXIT_OK; }
        if (!strcmp(a, "--json")) { o.json = 1; continue; }
        if (!strcmp(a, "--quiet")) { o.quiet = 1; continue; }
        if (!strcmp(a, "--realtime")) { o.realtime = 1; continue; }
        if (!strcmp(a, "--remote")) { o.lcm_remote = 1; continue; }
        static const char *const with_value[] = { "--robot", "--robot-file", "--seam", "--seam-file", "--weave",
                                                  "--torch", "--speed", "--transport", "--duration", "--out",
                                                  "--log", "--model-ee-mass", "--force", "--rate", "--abort-error",
                                                  "--start-tol", "--start-tol-rad", "--inject", "--lcm-url", "--can-if", "--can-dir",
                                                  "--can-inject", "--accel", "--jerk", "--overlap", "--sensor", "--workpiece",
                                                  "--plant", "--dob", "--speed-limit", "--singular", "--q0", "--config", NULL };
        int known = 0;
        for (int k = 0; with_value[k]; ++k)
            if (!strcmp(a, with_value[k])) known = 1;
        if (!known) return usage(NULL, &o, "unknown argument '%s' (see weldtrack run --help)", a);
        if (!v) return usage(NULL, &o, "%s needs a value", a);
        ++i;
        double x;
        if (!strcmp(a, "--robot")) name = v;
        else if (!strcmp(a, "--robot-file")) file = v;
        else if (!strcmp(a, "--seam")) o.job.seam_spec = v;
        else if (!strcmp(a, "--seam-file")) o.job.seam_file = v;
        else if (!strcmp(a, "--weave")) o.job.weave_spec = v;
        else if (!strcmp(a, "--torch")) o.job.torch_spec = v;
        else if (!strcmp(a, "--out")) o.out_dir = v;
        else if (!strcmp(a, "--log")) o.log_path = v;
        else if (!strcmp(a, "--lcm-url")) o.lcm_url = v;
        else if (!strcmp(a, "--can-if")) o.can_if = v;
        else if (!strcmp(a, "--can-dir")) o.can_dir = v;
        else if (!strcmp(a, "--sensor")) o.sensor_spec = v;
        else if (!strcmp(a, "--workpiece")) o.workpiece_spec = v;
        else if (!strcmp(a, "--speed-limit")) {
            if (!strcmp(v, "auto")) o.speed_auto = 1;
            else if (!strcmp(v, "off")) o.speed_auto = 0;
            else return usage(NULL, &o, "--speed-limit '%s': expected auto (slow where the arm cannot) or off (refuse)", v);
        }
        else if (!strcmp(a, "--singular")) {
            if (!strcmp(v, "warn")) o.singular_warn = 1;
            else if (!strcmp(v, "refuse")) o.singular_warn = 0;
            else return usage(NULL, &o, "--singular '%s': expected refuse or warn", v);
        }
        else if (!strcmp(a, "--q0")) o.q0_spec = v;
        else if (!strcmp(a, "--config")) o.config_spec = v;
        else if (!strcmp(a, "--dob")) {
            if (!strcmp(v, "off")) o.dob_per_s = 0;
            else if (cli_parse_num(v, &x) || !(x >= 0 && x <= 500))
                return usage(NULL, &o, "--dob '%s': expected off or a rate in [0, 500] 1/s", v);
            else o.dob_per_s = x;
        }
        else if (!strcmp(a, "--plant")) {
            char err[320];
            if (wt_plantspec_parse(v, &o.plant, err, sizeof err)) return usage(NULL, &o, "%s", err);
        }
        else if (!strcmp(a, "--can-inject")) {
            if (o.n_can_inject == 6) return usage(NULL, &o, "--can-inject: at most 6");
            o.can_inject[o.n_can_inject++] = v;
        }
        else if (!strcmp(a, "--inject")) {
            if (o.ninject == WT_RUN_MAX_INJECT) return usage(NULL, &o, "--inject: at most %d", WT_RUN_MAX_INJECT);
            /* the joint count is checked once the robot is known */
            injects[o.ninject++] = v;
        }
        else if (!strcmp(a, "--transport")) {
            if (!(o.transport = wt_transport_find(v))) {
                char known_tr[128] = "";
                for (int k = 0; wt_transports[k]; ++k)
                    snprintf(known_tr + strlen(known_tr), sizeof known_tr - strlen(known_tr), "%s%s", k ? ", " : "",
                             wt_transports[k]->name);
                o.transport = wt_transports[0];
                return usage(NULL, &o, "--transport '%s': expected one of %s", v, known_tr);
            }
        } else if (!strcmp(a, "--model-ee-mass")) {
            if (!strcmp(v, "on")) o.model_ee = 1;
            else if (!strcmp(v, "off")) o.model_ee = 0;
            else return usage(NULL, &o, "--model-ee-mass '%s': expected on or off", v);
        } else {
            if (cli_parse_num(v, &x)) return usage(NULL, &o, "%s '%s' is not a finite number", a, v);
            if (!strcmp(a, "--speed")) {
                if (!(x > 0 && x <= 2)) return usage(NULL, &o, "--speed %g: must be in (0, 2] m/s", x);
                o.job.speed_m_s = x;
            } else if (!strcmp(a, "--duration")) {
                if (!(x > 0 && x < 36000)) return usage(NULL, &o, "--duration %g: must be in (0, 36000) s", x);
                o.duration_s = x;
            } else if (!strcmp(a, "--force")) {
                if (!(x > 0 && x < 1000)) return usage(NULL, &o, "--force %g: must be in (0, 1000) N", x);
                o.job.force_mode = 1;
                o.job.force_N = x;
            } else if (!strcmp(a, "--abort-error") || !strcmp(a, "--start-tol")) {
                if (!(x > 0 && x <= 1)) return usage(NULL, &o, "%s %g: must be in (0, 1] m", a, x);
                if (a[2] == 'a') o.abort_err_m = x;
                else o.start_tol_m = x;
            } else if (!strcmp(a, "--start-tol-rad")) {
                if (!(x > 0 && x <= 1)) return usage(NULL, &o, "--start-tol-rad %g: must be in (0, 1] rad", x);
                o.start_tol_rad = x;
            } else if (!strcmp(a, "--accel") || !strcmp(a, "--jerk") || !strcmp(a, "--overlap")) { /* cad: the ramps */
                const int ov = a[2] == 'o';
                if (!(ov ? (x >= 0 && x <= 1) : (x > 0 && x <= (a[2] == 'a' ? 100 : 10000))))
                    return usage(NULL, &o, "%s %g: must be in %s", a, x, ov ? "[0, 1] m" : a[2] == 'a' ? "(0, 100] m/s²" : "(0, 10000] m/s³");
                if (a[2] == 'a') o.job.accel_m_s2 = x;
                else if (a[2] == 'j') o.job.jerk_m_s3 = x;
                else o.job.overlap_m = x;
            } else if (!strcmp(a, "--rate")) {
                if (!(x >= 100 && x <= 10000)) return usage(NULL, &o, "--rate %g: must be in [100, 10000] Hz", x);
                o.rate_hz = x;
            }
        }
    }
    if (!o.job.seam_spec == !o.job.seam_file) return usage(NULL, &o, "give exactly one of --seam SPEC or --seam-file F");
    const int can = !strcmp(o.transport->name, "can");
    if (!can && (o.can_if || o.can_dir || o.n_can_inject || o.realtime))
        return usage(NULL, &o, "--can-if, --can-dir, --can-inject and --realtime need --transport can");
    if (o.lcm_remote && (strcmp(o.transport->name, "lcm") || !o.lcm_url))
        return usage(NULL, &o, "--remote needs --transport lcm and --lcm-url URL (the network the controller is on)");
    wt_robot_desc d;
    char why[512];
    if (cli_load_robot_why(name, file, &d, why, sizeof why)) { /* the summary's reason names the file and key */
        cli_err("run", "%s", why);
        wt_run_print_refusal(NULL, &o, "refused", why, NAN);
        return WT_EXIT_USAGE;
    }
    o.robot_arg = name ? name : file;
    o.robot_is_file = file != NULL;
    for (int k = 0; k < o.ninject; ++k) {
        char err[256];
        if (wt_inject_parse(injects[k], &o.inject[k], d.robot.n, err, sizeof err)) return usage(&d, &o, "%s", err);
        const int supervisor_cmd = o.inject[k].kind == WT_INJ_STOP || o.inject[k].kind == WT_INJ_QUICK_STOP;
        if (!supervisor_cmd && !o.transport->inject)
            return usage(&d, &o, "--inject %s: only with --transport inproc (the simulator is in this process)", injects[k]);
    }
    static wt_robot_desc plant_d; /* the simulated arm with --plant's model errors */
    if (o.plant.spec[0]) {
        char err[320];
        if (!o.transport->inject) return usage(&d, &o, "--plant: only with --transport inproc (the simulator is in this process)");
        if (wt_plantspec_apply_robot(&o.plant, &d, &plant_d, err, sizeof err)) return usage(&d, &o, "%s", err);
        if (o.plant.any) o.plant_desc = &plant_d;
    }
    if (o.q0_spec && o.config_spec) return usage(&d, &o, "give one of --q0 and --config");
    return wt_run(&d, &o);
}
