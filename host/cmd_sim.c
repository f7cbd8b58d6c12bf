/* weldtrack sim — run the simulated arm (sim/sim.h).
 *
 * Structure: options are parsed into `sim_opts`, the sim is built, then one
 * I/O mode runs it. The only mode today is `none` (open loop: the --volts are
 * held for --duration and the trajectory is printed); a transport (LCM, CAN)
 * is one more entry in io_modes[] with its own run function. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "job.h"
#include "job_sim.h"
#include "sim.h"
#include "sim_can.h"
#include "sim_lcm.h"

#define MAX_VOLT_ARGS 64

typedef struct {
    const char *robot, *robot_file, *q0, *io, *brakes;
    const char *volt_args[MAX_VOLT_ARGS];
    int n_volt_args;
    double duration_s, period_s, dt_s;
    long every;
    int csv, no_gravity, per_link, torch_body;
    /* --io lcm (sim_lcm.h) */
    const char *lcm_url, *workpiece;
    int realtime, verbose;
    double idle_s;
    /* --io can (sim_can.h); --lockstep/--realtime shared */
    const char *can_if, *truth_out, *stats_out;
    const char *inject[WT_SIMCAN_MAX_INJECT];
    wt_simcan_inject inj[WT_SIMCAN_MAX_INJECT]; /* parsed, once the robot is known */
    int n_inject, duration_given;
} sim_opts;

typedef struct {
    const sim_opts *o;
    const wt_robot_desc *d;
    wt_sim *s;
    double u_V[WT_MAX_JOINTS];
    uint32_t brakes;
} sim_ctx;

typedef struct {
    const char *name;
    const char *summary;
    int (*run)(sim_ctx *c);
} io_mode;

static int run_open_loop(sim_ctx *c);
static int run_lcm(sim_ctx *c);
static int run_can(sim_ctx *c);

static const io_mode io_modes[] = {
    { "none", "open loop: hold the --volts for --duration, print the trajectory", run_open_loop },
    { "lcm", "the plant of `weldtrack ctrl --hal lcm` over LCM (docs/lcm.md)", run_lcm },
    { "can", "the drives of `weldtrack ctrl --hal can` on a CAN bus (docs/can.md)", run_can },
};
#define N_IO_MODES (sizeof io_modes / sizeof io_modes[0])

static void help(FILE *f)
{
    fprintf(f,
            "usage: weldtrack sim (--robot NAME | --robot-file F) [--volts J=V ...] [--duration T]\n"
            "                     [--csv] [--every N] [--period S] [--dt S] [--q0 q1,...] [--no-gravity]\n"
            "                     [--per-link] [--torch-body]\n"
            "                     [--brakes J,...|all|none] [--io MODE] [--lcm-url URL]\n"
            "                     [--lockstep | --realtime] [--workpiece SPEC] [--idle-timeout S] [--verbose]\n"
            "                     [--can-if IF] [--truth-out FILE] [--stats FILE] [--inject SPEC]\n\n"
            "Run the simulated arm (ODE rigid bodies, DC motors, friction, encoders) and print\n"
            "the joint trajectories: t, and per joint q, qd, motor current i and encoder counts.\n\n"
            "  --volts J=V ...  motor voltage per joint, held constant (J: 1-based index or\n"
            "                   joint name; several J=V after one --volts, or comma-separated);\n"
            "                   other joints get 0 V (the motor brakes by its back-EMF)\n"
            "  --duration T     simulated time in s, (0, 3600], default 1\n"
            "  --csv            CSV with a header row instead of the table\n"
            "  --every N        print every N control periods, default 10\n"
            "  --period S       control period in s, default 0.001\n"
            "  --dt S           physics step in s, default 0.0001 (period must be a multiple)\n"
            "  --q0 q1,...      initial joint positions (default: home), within the limits\n"
            "  --no-gravity     switch gravity off\n"
            "  --per-link       an ODE body per link, hinges and sliders (default: a revolute base\n"
            "                   joint and a coaxial prismatic joint 2 are one piston joint, link 1's\n"
            "                   inertia folded into link 2: the same dynamics, faster; docs/sim.md)\n"
            "  --torch-body     the torch and payload as an ODE body of their own on a fixed joint\n"
            "                   (default: merged into the last link, the same rigid assembly)\n"
            "  --brakes J,...   engage the holding brakes of these joints (1-based index or joint\n"
            "                   name; 'all' or 'none'), held for the run; default none (released)\n"
            "  --io MODE        how the sim is driven:");
    for (size_t i = 0; i < N_IO_MODES; ++i) fprintf(f, "\n                     %s: %s", io_modes[i].name, io_modes[i].summary);
    fprintf(f, "\n"
               "  --lcm-url URL    lcm: the LCM URL (default LCM's: udpm://239.255.76.67:7667?ttl=0)\n"
               "  --lockstep       lcm, can: advance one period per motor command, answer each (default)\n"
               "  --realtime       lcm, can: run on the wall clock, send the joint state every period\n"
               "  --workpiece SPEC lcm, can: the force-mode edge, a 'curve ...' seam spec placed like the job's\n"
               "  --idle-timeout S lcm, lockstep: exit after S s without a command (default 30)\n"
               "  --verbose        lcm: message counters on stderr at exit\n"
               "  --can-if IF      can: the interface (vcan0 classic for <= 3 joints, an FD one for more)\n"
               "  --truth-out FILE can: the TRUE state per period (t, q, qd, force; host/runrec.h)\n"
               "  --stats FILE     can: step times, E2E counters, injections at exit (key value lines)\n"
               "  --inject SPEC    can: KIND[,joint=J][,at=T][,count=N], KIND flip|repeat|jump|silent|\n"
               "                   busoff|passive (hal/socketcan/sim_can.h); up to 6. Runs until SIGTERM,\n"
               "                   or --duration if given\n"
               "\nrobots: %s\n", cli_robot_list());
}

/* Joint by 1-based number or name; -1 if none. */
static int find_joint(const wt_robot_desc *d, const char *s, size_t len)
{
    char buf[64];
    if (len == 0 || len >= sizeof buf) return -1;
    memcpy(buf, s, len);
    buf[len] = '\0';
    long k;
    if (cli_parse_int(buf, 1, d->robot.n, &k) == 0) return (int)k - 1;
    for (int i = 0; i < d->robot.n; ++i)
        if (!strcmp(d->joint_name[i], buf)) return i;
    return -1;
}

static int parse_volts(const sim_opts *o, const wt_robot_desc *d, double u[])
{
    for (int i = 0; i < d->robot.n; ++i) u[i] = 0;
    for (int a = 0; a < o->n_volt_args; ++a) {
        char buf[512];
        if (strlen(o->volt_args[a]) >= sizeof buf) {
            cli_err("sim", "--volts: '%s' is too long", o->volt_args[a]);
            return -1;
        }
        strcpy(buf, o->volt_args[a]);
        char *save = NULL;
        if (buf[0] == '\0') {
            cli_err("sim", "--volts: empty value (want J=V)");
            return -1;
        }
        for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
            const char *eq = strchr(t, '=');
            if (!eq) {
                cli_err("sim", "--volts: '%s' is not J=V", t);
                return -1;
            }
            const int j = find_joint(d, t, (size_t)(eq - t));
            if (j < 0) {
                cli_err("sim", "--volts: '%.*s' is not a joint of %s (1..%d or a joint name)", (int)(eq - t), t,
                        d->name, d->robot.n);
                return -1;
            }
            double v;
            if (cli_parse_num(eq + 1, &v)) {
                cli_err("sim", "--volts: '%s' is not a finite number", eq + 1);
                return -1;
            }
            const wt_motor *m = &d->robot.j[j].motor;
            if (m->gear == 0.0f) {
                cli_err("sim", "--volts: joint %s has no motor", d->joint_name[j]);
                return -1;
            }
            if (v > m->supply_V || v < -m->supply_V) {
                cli_err("sim", "--volts: %g V on joint %s exceeds its supply of %g V", v, d->joint_name[j],
                        (double)m->supply_V);
                return -1;
            }
            u[j] = v;
        }
    }
    return 0;
}

/* --brakes: 'all', 'none' or a comma-separated list of joints. */
static int parse_brakes(const char *arg, const wt_robot_desc *d, uint32_t *mask)
{
    *mask = 0;
    if (!strcmp(arg, "none")) return 0;
    if (!strcmp(arg, "all")) {
        *mask = (uint32_t)((1u << d->robot.n) - 1u);
        return 0;
    }
    const char *p = arg;
    for (;;) {
        const char *e = strchr(p, ',');
        const size_t len = e ? (size_t)(e - p) : strlen(p);
        const int j = find_joint(d, p, len);
        if (j < 0) {
            cli_err("sim", "--brakes: '%.*s' is not a joint of %s (1..%d, a joint name, 'all' or 'none')", (int)len, p,
                    d->name, d->robot.n);
            return -1;
        }
        *mask |= 1u << j;
        if (!e) return 0;
        p = e + 1;
    }
}

static void print_header(const sim_ctx *c)
{
    const wt_robot_desc *d = c->d;
    const int n = d->robot.n;
    if (c->o->csv) {
        printf("t_s");
        for (int i = 0; i < n; ++i) {
            const int rev = d->robot.j[i].type == WT_JOINT_REVOLUTE;
            const char *nm = d->joint_name[i];
            printf(",%s_q_%s,%s_qd_%s,%s_i_A,%s_counts", nm, rev ? "rad" : "m", nm, rev ? "rad_s" : "m_s", nm, nm);
        }
        printf("\n");
        return;
    }
    printf("# sim %s: %d joints, period %g s, step %g s, lockstep, io none; volts:", d->name, n, c->o->period_s,
           c->o->dt_s);
    for (int i = 0; i < n; ++i) printf(" %s=%g", d->joint_name[i], c->u_V[i]);
    printf("; brakes:");
    if (!c->brakes) printf(" none");
    for (int i = 0; i < n; ++i)
        if (c->brakes >> i & 1u) printf(" %s", d->joint_name[i]);
    printf("\n%9s", "t_s");
    for (int i = 0; i < n; ++i) printf(" | %-42s", d->joint_name[i]);
    printf("\n%9s", "");
    for (int i = 0; i < n; ++i) {
        const int rev = d->robot.j[i].type == WT_JOINT_REVOLUTE;
        printf(" | %10s %10s %9s %10s", rev ? "q_rad" : "q_m", rev ? "qd_rad_s" : "qd_m_s", "i_A", "counts");
    }
    printf("\n");
}

static void print_row(const sim_ctx *c)
{
    wt_sim_truth t;
    wt_sim_sensors se;
    wt_sim_truth_get(c->s, &t);
    wt_sim_read(c->s, &se);
    const int n = c->d->robot.n;
    if (c->o->csv) {
        printf("%.6f", t.t_s);
        for (int i = 0; i < n; ++i)
            printf(",%.9g,%.9g,%.9g,%lld", t.q[i], t.qd[i], t.i_A[i], (long long)se.counts[i]);
        printf("\n");
        return;
    }
    printf("%9.4f", t.t_s);
    for (int i = 0; i < n; ++i)
        printf(" | %10.5f %10.5f %9.4f %10lld", t.q[i], t.qd[i], t.i_A[i], (long long)se.counts[i]);
    printf("\n");
}

static int run_open_loop(sim_ctx *c)
{
    const sim_opts *o = c->o;
    const int n = c->d->robot.n;
    if (wt_sim_set_voltages(c->s, c->u_V, n)) return WT_EXIT_FAIL;
    const long periods = (long)(o->duration_s / o->period_s + 0.5);
    print_header(c);
    print_row(c);
    for (long k = 1; k <= periods; ++k) {
        const int rc = wt_sim_step_period(c->s);
        if (rc) {
            fflush(stdout);
            cli_err("sim", "simulation failed at period %ld: %s", k, wt_sim_strerror(rc));
            return WT_EXIT_FAIL;
        }
        if (k % o->every == 0 || k == periods) print_row(c);
    }
    return WT_EXIT_OK;
}

static int run_lcm(sim_ctx *c)
{
    /* the arm waits on its brakes for the controller's first command
     * (unless --brakes says otherwise), as a powered-down arm does */
    if (!c->o->brakes && wt_sim_set_brakes(c->s, (1u << c->d->robot.n) - 1u)) return WT_EXIT_FAIL;
    const wt_sim_lcm_opts lo = { c->o->lcm_url, c->o->realtime, c->o->idle_s, c->o->verbose };
    return wt_sim_lcm_run(c->s, c->d, &lo);
}

static int run_can(sim_ctx *c)
{
    const sim_opts *o = c->o;
    wt_simcan_opts so;
    memset(&so, 0, sizeof so);
    so.can_if = o->can_if;
    so.lockstep = !o->realtime;
    so.truth_path = o->truth_out;
    so.stats_path = o->stats_out;
    so.duration_s = o->duration_given ? o->duration_s : 0;
    memcpy(so.inj, o->inj, sizeof so.inj);
    so.ninj = o->n_inject;
    return wt_simcan_run(c->s, c->d, &so); /* the drives start safe: 0 V, brakes */
}

/* --workpiece SPEC: the force-mode edge, prepared like the job's, installed
 * in the sim (which calls back into *wp: freed after the sim). */
static int workpiece(wt_sim *s, const wt_robot_desc *d, const char *spec, wt_host_job **wp)
{
    *wp = calloc(1, sizeof **wp);
    if (!*wp) return WT_EXIT_FAIL;
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = spec;
    a.speed_m_s = 0.01;
    char err[1024];
    if (wt_host_job_prepare(*wp, d, &a, err, sizeof err)) {
        cli_err("sim", "--workpiece: %s", err);
        return WT_EXIT_USAGE;
    }
    if ((*wp)->spec.def.kind != WT_SEAM_CURVE) {
        cli_err("sim", "--workpiece: the edge is a planar curve ('curve shape=...'), not a %s", (*wp)->spec.kind);
        return WT_EXIT_USAGE;
    }
    if (wt_host_job_sim_edge(s, *wp) < 0) {
        cli_err("sim", "--workpiece: the simulator refused the edge");
        return WT_EXIT_FAIL;
    }
    return WT_EXIT_OK;
}

static int want_value(const char *a, int i, int argc)
{
    if (i + 1 >= argc) {
        cli_err("sim", "%s needs a value", a);
        return -1;
    }
    return 0;
}

int cmd_sim(int argc, char **argv)
{
    sim_opts o;
    memset(&o, 0, sizeof o);
    o.duration_s = 1.0;
    o.period_s = 1e-3;
    o.dt_s = 1e-4;
    o.every = 10;
    o.io = "none";
    o.idle_s = 30.0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { help(stdout); return WT_EXIT_OK; }
        if (!strcmp(a, "--csv")) { o.csv = 1; continue; }
        if (!strcmp(a, "--no-gravity")) { o.no_gravity = 1; continue; }
        if (!strcmp(a, "--per-link")) { o.per_link = 1; continue; }
        if (!strcmp(a, "--torch-body")) { o.torch_body = 1; continue; }
        if (!strcmp(a, "--lockstep")) { o.realtime = 0; continue; }
        if (!strcmp(a, "--realtime")) { o.realtime = 1; continue; }
        if (!strcmp(a, "--verbose")) { o.verbose = 1; continue; }
        if (!strcmp(a, "--volts")) {
            if (i + 1 >= argc || !strncmp(argv[i + 1], "--", 2)) {
                cli_err("sim", "--volts needs J=V values");
                return WT_EXIT_USAGE;
            }
            while (i + 1 < argc && strncmp(argv[i + 1], "--", 2)) {
                if (o.n_volt_args >= MAX_VOLT_ARGS) { cli_err("sim", "--volts: too many values"); return WT_EXIT_USAGE; }
                o.volt_args[o.n_volt_args++] = argv[++i];
            }
            continue;
        }
        const int valued = !strcmp(a, "--robot") || !strcmp(a, "--robot-file") || !strcmp(a, "--duration") ||
                           !strcmp(a, "--every") || !strcmp(a, "--period") || !strcmp(a, "--dt") ||
                           !strcmp(a, "--q0") || !strcmp(a, "--io") || !strcmp(a, "--brakes") ||
                           !strcmp(a, "--lcm-url") || !strcmp(a, "--workpiece") || !strcmp(a, "--idle-timeout") ||
                           !strcmp(a, "--can-if") || !strcmp(a, "--truth-out") || !strcmp(a, "--stats") ||
                           !strcmp(a, "--inject");
        if (!valued) { cli_err("sim", "unknown argument '%s' (see --help)", a); return WT_EXIT_USAGE; }
        if (want_value(a, i, argc)) return WT_EXIT_USAGE;
        const char *v = argv[++i];
        if (!strcmp(a, "--robot")) o.robot = v;
        else if (!strcmp(a, "--robot-file")) o.robot_file = v;
        else if (!strcmp(a, "--q0")) o.q0 = v;
        else if (!strcmp(a, "--io")) o.io = v;
        else if (!strcmp(a, "--lcm-url")) o.lcm_url = v;
        else if (!strcmp(a, "--workpiece")) o.workpiece = v;
        else if (!strcmp(a, "--brakes")) o.brakes = v;
        else if (!strcmp(a, "--can-if")) o.can_if = v;
        else if (!strcmp(a, "--truth-out")) o.truth_out = v;
        else if (!strcmp(a, "--stats")) o.stats_out = v;
        else if (!strcmp(a, "--inject")) {
            if (o.n_inject == WT_SIMCAN_MAX_INJECT) { cli_err("sim", "--inject: at most %d", WT_SIMCAN_MAX_INJECT); return WT_EXIT_USAGE; }
            o.inject[o.n_inject++] = v;
        }
        else if (!strcmp(a, "--every")) {
            if (cli_parse_int(v, 1, 1000000, &o.every)) {
                cli_err("sim", "--every: '%s' is not an integer in 1..1000000", v);
                return WT_EXIT_USAGE;
            }
        } else {
            double x;
            if (cli_parse_num(v, &x)) { cli_err("sim", "%s: '%s' is not a finite number", a, v); return WT_EXIT_USAGE; }
            if (!strcmp(a, "--duration")) {
                if (!(x > 0 && x <= 3600)) { cli_err("sim", "--duration: %g s is not in (0, 3600]", x); return WT_EXIT_USAGE; }
                o.duration_s = x;
                o.duration_given = 1;
            } else if (!strcmp(a, "--idle-timeout")) {
                if (!(x > 0 && x <= 86400)) { cli_err("sim", "--idle-timeout: %g s is not in (0, 86400]", x); return WT_EXIT_USAGE; }
                o.idle_s = x;
            } else if (!strcmp(a, "--period")) {
                if (!(x > 0 && x <= 1)) { cli_err("sim", "--period: %g s is not in (0, 1]", x); return WT_EXIT_USAGE; }
                o.period_s = x;
            } else {
                if (!(x > 0 && x <= 0.01)) { cli_err("sim", "--dt: %g s is not in (0, 0.01]", x); return WT_EXIT_USAGE; }
                o.dt_s = x;
            }
        }
    }
    {
        const double r = o.period_s / o.dt_s;
        if (r < 1 - 1e-9 || fabs(r - floor(r + 0.5)) > 1e-9 * r) {
            cli_err("sim", "--period: %g s is not a whole number of physics steps (--dt %g s)", o.period_s, o.dt_s);
            return WT_EXIT_USAGE;
        }
    }
    const io_mode *mode = NULL;
    for (size_t k = 0; k < N_IO_MODES; ++k)
        if (!strcmp(o.io, io_modes[k].name)) mode = &io_modes[k];
    if (!mode) {
        cli_err("sim", "--io: unknown mode '%s' (known: none, lcm, can)", o.io);
        return WT_EXIT_USAGE;
    }
    wt_robot_desc d;
    if (cli_load_robot("sim", o.robot, o.robot_file, &d)) return WT_EXIT_USAGE;
    const int n = d.robot.n;
    /* bus faults: only the CAN mode injects them; every spec checked before the sim is built */
    for (int i = 0; i < o.n_inject; ++i) {
        char err[256];
        if (strcmp(mode->name, "can")) {
            cli_err("sim", "--inject %s: only with --io can (a fault the simulated drives put on the bus)", o.inject[i]);
            return WT_EXIT_USAGE;
        }
        if (wt_simcan_parse_inject(o.inject[i], n, &o.inj[i], err, sizeof err)) {
            cli_err("sim", "%s", err);
            return WT_EXIT_USAGE;
        }
    }
    sim_ctx c;
    memset(&c, 0, sizeof c);
    c.o = &o;
    c.d = &d;
    if (parse_volts(&o, &d, c.u_V)) return WT_EXIT_USAGE;
    uint32_t brakes = 0;
    if (o.brakes && parse_brakes(o.brakes, &d, &brakes)) return WT_EXIT_USAGE;
    double q0[WT_MAX_JOINTS];
    if (o.q0) {
        char why[256];
        if (cli_parse_vec(o.q0, q0, n, n, NULL, why, sizeof why)) {
            cli_err("sim", "--q0: %s", why);
            return WT_EXIT_USAGE;
        }
        for (int i = 0; i < n; ++i)
            if (q0[i] < d.robot.j[i].q_min || q0[i] > d.robot.j[i].q_max) {
                cli_err("sim", "--q0: %g for joint %s is outside its limits [%g, %g]", q0[i], d.joint_name[i],
                        (double)d.robot.j[i].q_min, (double)d.robot.j[i].q_max);
                return WT_EXIT_USAGE;
            }
    }
    wt_sim_config cfg;
    wt_sim_config_default(&cfg);
    cfg.dt_s = o.dt_s;
    cfg.period_s = o.period_s;
    cfg.gravity_on = !o.no_gravity;
    if (o.per_link) cfg.cylindrical_base = 0;
    if (o.torch_body) cfg.merge_end_effector = 0;
    cfg.brakes_engaged_at_start = 0; /* open loop: released unless --brakes (the arm moves) */
    char err[512];
    const int rc = wt_sim_create(&d, &cfg, &c.s, err, sizeof err);
    if (rc) {
        /* A bad --dt/--period combination is the user's; anything else is a failure. */
        cli_err("sim", "%s", err);
        return rc == -EINVAL ? WT_EXIT_USAGE : WT_EXIT_FAIL;
    }
    if (o.q0 && wt_sim_set_state(c.s, q0, NULL, NULL, n)) {
        cli_err("sim", "--q0: cannot set the state");
        wt_sim_destroy(c.s);
        return WT_EXIT_USAGE;
    }
    c.brakes = brakes;
    if (wt_sim_set_brakes(c.s, brakes)) {
        cli_err("sim", "--brakes: cannot set them");
        wt_sim_destroy(c.s);
        return WT_EXIT_FAIL;
    }
    wt_host_job *wp = NULL;
    int ex = o.workpiece ? workpiece(c.s, &d, o.workpiece, &wp) : WT_EXIT_OK;
    if (ex == WT_EXIT_OK) ex = mode->run(&c);
    wt_sim_destroy(c.s);
    if (wp) { /* after the sim: its curve callback read it */
        wt_host_job_free(wp);
        free(wp);
    }
    return ex;
}
