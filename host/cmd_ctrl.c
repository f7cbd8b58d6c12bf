/* weldtrack ctrl — the controller firmware as a Linux process over a
 * network HAL back end (ctrl_backend.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "ctlcfg.h"
#include "ctrl_backend.h"
#include "ctrl_jobs.h"
#include "runrec.h"
#include "stopsig.h"
#include "wt_clock.h"
#include "wt_ctl.h"

static void help(FILE *f)
{
    fprintf(f,
            "usage: weldtrack ctrl --hal NAME (--robot NAME | --robot-file F) [--rate HZ]\n"
            "                      [--lockstep | --realtime] [--lcm-url URL] [--can-if IF]\n"
            "                      [--job SPEC ...] [--speed V] [--model-ee-mass on|off]\n"
            "                      [--heartbeat-timeout S] [--abort-error M] [--start-tol M]\n"
            "                      [--start-tol-rad R] [--dob RATE|off]\n"
            "                      [--deadline-n N] [--record FILE] [--stats FILE] [--verbose]\n\n"
            "The controller (firmware/wt_ctl.h) as a process: what is flashed to the drive\n"
            "controller, built for the host, talking to the world through a HAL back end.\n"
            "It starts DISABLED and obeys the supervisor's commands (enable, start, stop,\n"
            "quick stop, clear fault) arriving over that back end. SIGINT/SIGTERM: 0 V,\n"
            "brakes, exit 0.\n\n"
            "  --hal NAME         the back end:");
    int any = 0;
    for (int i = 0; wt_ctrl_backends[i].name; ++i, any = 1)
        fprintf(f, "\n                       %-6s %s", wt_ctrl_backends[i].name, wt_ctrl_backends[i].summary);
    if (!any) fprintf(f, " (none built in)");
    fprintf(f, "\n"
               "  --rate HZ          control rate, default 1000\n"
               "  --lockstep         advance with the simulated plant, one period per exchange (default)\n"
               "  --realtime         pace by the wall clock\n"
               "  --job SPEC         a seam job preloaded for START commands that name a job by\n"
               "                     index (CAN); may be repeated\n"
               "  --speed V          travel speed of --job entries, m/s (default 0.01)\n"
               "  --heartbeat-timeout S  fault when the supervisor's heartbeat stops for S s of\n"
               "                     wall time (default 0: off)\n"
               "  --abort-error M    tracking error that aborts the weld, m (default 0.002)\n"
               "  --start-tol M      the torch has reached the start pose within M, m (default 0.00025)\n"
               "  --start-tol-rad R  ... and within R in orientation (6 axes), rad (default 0.001)\n"
               "  --dob RATE|off     the control law's disturbance observer, ω_d in 1/s (default 80;\n"
               "                     off: the paper's computed torque alone; docs/dynamics.md §4.1)\n"
               "  --deadline-n N     overruns of the cycle's 1-period budget in a row that latch FAULT\n"
               "                     (default 10; the overruns are counted either way)\n"
               "  --record FILE      write every cycle's telemetry (binary, host/runrec.h) to FILE\n"
               "  --stats FILE       the back end's link statistics at exit (key value lines; can)\n"
               "robots: %s\n", cli_robot_list());
}

/* The command line. */
typedef struct {
    const char *name, *file, *hal_name, *record;
    wt_ctrl_opts o;
    wt_ctlcfg_args ca;
    const char *jobs[WT_CTRL_JOB_SLOTS];
    int njobs;
    double speed_m_s;
    int clock_given;             /* --lockstep or --realtime seen: 1 lockstep, 2 real time, 3 both */
} ctrl_args;

/* One numeric option (the value parsed). WT_EXIT_OK or WT_EXIT_USAGE. */
static int num_opt(ctrl_args *c, const char *a, double x)
{
    if (!strcmp(a, "--rate")) {
        if (!(x >= 100 && x <= 10000)) { cli_err("ctrl", "--rate %g: must be in [100, 10000] Hz", x); return WT_EXIT_USAGE; }
        c->o.rate_hz = c->ca.rate_hz = x;
    } else if (!strcmp(a, "--speed")) {
        if (!(x > 0 && x <= 2)) { cli_err("ctrl", "--speed %g: must be in (0, 2] m/s", x); return WT_EXIT_USAGE; }
        c->speed_m_s = x;
    } else if (!strcmp(a, "--heartbeat-timeout")) {
        if (!(x >= 0 && x <= 60)) { cli_err("ctrl", "--heartbeat-timeout %g: must be in [0, 60] s", x); return WT_EXIT_USAGE; }
        c->ca.heartbeat_s = x;
    } else if (!strcmp(a, "--abort-error") || !strcmp(a, "--start-tol")) {
        if (!(x > 0 && x <= 1)) { cli_err("ctrl", "%s %g: must be in (0, 1] m", a, x); return WT_EXIT_USAGE; }
        if (a[2] == 'a') c->ca.abort_err_m = x;
        else c->ca.start_tol_m = x;
    } else if (!strcmp(a, "--start-tol-rad")) {
        if (!(x > 0 && x <= 1)) { cli_err("ctrl", "--start-tol-rad %g: must be in (0, 1] rad", x); return WT_EXIT_USAGE; }
        c->ca.start_tol_rad = x;
    }
    return WT_EXIT_OK;
}

/* One option with a value. WT_EXIT_OK or WT_EXIT_USAGE. */
static int value_opt(ctrl_args *c, const char *a, const char *v)
{
    if (!strcmp(a, "--hal")) c->hal_name = v;
    else if (!strcmp(a, "--robot")) c->name = v;
    else if (!strcmp(a, "--robot-file")) c->file = v;
    else if (!strcmp(a, "--lcm-url")) c->o.lcm_url = v;
    else if (!strcmp(a, "--can-if")) c->o.can_if = v;
    else if (!strcmp(a, "--record")) c->record = v;
    else if (!strcmp(a, "--stats")) c->o.stats_path = v;
    else if (!strcmp(a, "--deadline-n")) {
        if (cli_parse_int(v, 1, 65535, &c->ca.deadline_n)) {
            cli_err("ctrl", "--deadline-n '%s': must be an integer in [1, 65535]", v);
            return WT_EXIT_USAGE;
        }
    } else if (!strcmp(a, "--job")) {
        if (c->njobs == WT_CTRL_JOB_SLOTS) { cli_err("ctrl", "--job: at most %d jobs", WT_CTRL_JOB_SLOTS); return WT_EXIT_USAGE; }
        c->jobs[c->njobs++] = v;
    } else if (!strcmp(a, "--dob")) {
        double x;
        if (!strcmp(v, "off")) c->ca.dob_per_s = -1.0;
        else if (cli_parse_num(v, &x) || !(x >= 0 && x <= 500)) {
            cli_err("ctrl", "--dob '%s': expected off or a rate in [0, 500] 1/s", v);
            return WT_EXIT_USAGE;
        } else c->ca.dob_per_s = x > 0 ? x : -1.0; /* ctlcfg: 0 the default, < 0 off */
    } else if (!strcmp(a, "--model-ee-mass")) {
        if (strcmp(v, "on") && strcmp(v, "off")) { cli_err("ctrl", "--model-ee-mass '%s': expected on or off", v); return WT_EXIT_USAGE; }
        c->ca.model_ee = !strcmp(v, "on");
    } else {
        double x;
        if (cli_parse_num(v, &x)) { cli_err("ctrl", "%s '%s' is not a finite number", a, v); return WT_EXIT_USAGE; }
        return num_opt(c, a, x);
    }
    return WT_EXIT_OK;
}

/* -1: --help printed (exit 0); WT_EXIT_OK; WT_EXIT_USAGE. */
static int parse_args(ctrl_args *c, int argc, char **argv)
{
    static const char *const with_value[] = { "--hal", "--robot", "--robot-file", "--rate", "--lcm-url",
                                              "--can-if", "--job", "--speed", "--model-ee-mass",
                                              "--heartbeat-timeout", "--abort-error", "--start-tol", "--start-tol-rad",
                                              "--deadline-n", "--record", "--stats", "--dob", NULL };
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { help(stdout); return -1; }
        if (!strcmp(a, "--lockstep")) { c->clock_given |= 1; c->o.lockstep = 1; continue; }
        if (!strcmp(a, "--realtime")) { c->clock_given |= 2; c->o.lockstep = 0; continue; }
        if (!strcmp(a, "--verbose")) { c->o.verbose = 1; continue; }
        int known = 0;
        for (int k = 0; with_value[k]; ++k)
            if (!strcmp(a, with_value[k])) known = 1;
        if (!known) { cli_err("ctrl", "unknown argument '%s' (see weldtrack ctrl --help)", a); return WT_EXIT_USAGE; }
        if (!v) { cli_err("ctrl", "%s needs a value", a); return WT_EXIT_USAGE; }
        ++i;
        if (value_opt(c, a, v) != WT_EXIT_OK) return WT_EXIT_USAGE;
    }
    if (c->clock_given == 3) {
        cli_err("ctrl", "--lockstep and --realtime: give one of them (the controller's clock is one or the other)");
        return WT_EXIT_USAGE;
    }
    return WT_EXIT_OK;
}

static const wt_ctrl_backend *find_backend(const char *hal_name)
{
    for (int i = 0; hal_name && wt_ctrl_backends[i].name; ++i)
        if (!strcmp(hal_name, wt_ctrl_backends[i].name)) return &wt_ctrl_backends[i];
    char known[128] = "";
    for (int i = 0; wt_ctrl_backends[i].name; ++i) {
        if (i) strncat(known, ", ", sizeof known - strlen(known) - 1);
        strncat(known, wt_ctrl_backends[i].name, sizeof known - strlen(known) - 1);
    }
    cli_err("ctrl", "--hal %s: give one of: %s", hal_name ? hal_name : "(missing)", known[0] ? known : "(none built in)");
    return NULL;
}

/* The controller's loop until SIGINT/SIGTERM; then 0 V, brakes, arc off. */
static int control_loop(wt_ctl *ctl, const hal_t *hal, const wt_ctrl_backend *be, int n, FILE *rec, const char *record)
{
    wt_stopsig_install(NULL);
    int exit_code = WT_EXIT_OK;
    while (!wt_stopsig()) {
        wt_ctlrec cr;
        if (rec) cr.mono_ns = wt_mono_ns();
        if (wt_ctl_step(ctl, hal) != WT_OK) {
            cli_err("ctrl", "the control cycle refused its arguments");
            exit_code = WT_EXIT_FAIL;
            break;
        }
        if (rec) {
            cr.tm = *wt_ctl_get_telemetry(ctl);
            if (fwrite(&cr, sizeof cr, 1, rec) != 1) {
                cli_err("ctrl", "--record %s: write failed; recording stopped", record);
                fclose(rec);
                rec = NULL;
                exit_code = WT_EXIT_FAIL;
            }
        }
        const int w = hal->ops->wait_period(hal->ctx);
        if (w < 0 && w != -ETIMEDOUT && w != -EAGAIN) {
            cli_err("ctrl", "--hal %s: %s", be->name, strerror(-w));
            exit_code = WT_EXIT_FAIL;
            break;
        }
    }
    hal_outputs off;
    memset(&off, 0, sizeof off);
    off.n = (uint8_t)n;
    off.brake = (uint8_t)((1u << n) - 1u);
    hal->ops->write_outputs(hal->ctx, &off);
    if (rec && fclose(rec) != 0) {
        cli_err("ctrl", "--record %s: %s", record, strerror(errno));
        exit_code = WT_EXIT_FAIL;
    }
    return exit_code;
}

/* The --job specs into the store: a bad spec is usage (2), an unreachable one a refusal (1). */
static int preload(wt_ctrl_jobs *jobs, const ctrl_args *c)
{
    for (int i = 0; i < c->njobs; ++i) {
        char err[1200];
        int unreachable = 0;
        if (wt_ctrl_jobs_preload(jobs, i, c->jobs[i], c->speed_m_s, &unreachable, err, sizeof err)) {
            cli_err("ctrl", "%s", err);
            return unreachable ? WT_EXIT_FAIL : WT_EXIT_USAGE;
        }
    }
    return WT_EXIT_OK;
}

int cmd_ctrl(int argc, char **argv)
{
    ctrl_args c;
    memset(&c, 0, sizeof c);
    c.o.rate_hz = c.ca.rate_hz = 1000;
    c.o.lockstep = 1;
    c.ca.model_ee = 1;
    c.speed_m_s = 0.01;
    int rc = parse_args(&c, argc, argv);
    if (rc != WT_EXIT_OK) return rc < 0 ? WT_EXIT_OK : rc;
    const wt_ctrl_backend *be = find_backend(c.hal_name);
    if (!be) return WT_EXIT_USAGE;
    wt_robot_desc *d = malloc(sizeof *d);
    wt_ctl *ctl = malloc(sizeof *ctl);
    wt_ctrl_jobs *jobs = malloc(sizeof *jobs);
    if (!d || !ctl || !jobs) {
        free(d), free(ctl), free(jobs);
        return WT_EXIT_FAIL;
    }
    rc = WT_EXIT_USAGE;
    wt_ctl_cfg cfg;
    wt_ctlcfg_build(&c.ca, &cfg);
    /* paced by the wall clock, the plant applies the outputs up to a period
     * later than in lockstep: the encoder check allows for it (wt_ctl.h) */
    if (!c.o.lockstep) cfg.enc_tol_delay = 1.0f;
    if (cli_load_robot("ctrl", c.name, c.file, d)) goto out_nojobs;
    if (be->resolution && be->resolution(d->robot.n, &cfg.enc_res_u_V, &cfg.enc_res_i_A) < 0) {
        cli_err("ctrl", "--hal %s: robot %s has %d joints, the bus carries 1..6", be->name, d->name, d->robot.n);
        goto out_nojobs;
    }
    if (wt_ctl_init(ctl, &d->robot, &cfg) != WT_OK) {
        cli_err("ctrl", "controller: invalid configuration for robot %s (every joint needs a motor and an encoder)", d->name);
        goto out_nojobs;
    }
    wt_ctrl_jobs_init(jobs, d, ctl, c.o.verbose);
    if ((rc = preload(jobs, &c)) != WT_EXIT_OK) goto out;
    /* the host loop's record of every cycle (the firmware knows nothing of it) */
    FILE *rec = NULL;
    if (c.record && (rc = wt_ctlrec_create(&rec, c.record, d->robot.n, cfg.period_s)) < 0) {
        cli_err("ctrl", "--record %s: %s", c.record, strerror(-rc));
        rc = WT_EXIT_FAIL;
        goto out;
    }
    c.o.robot = d;
    c.o.jobs = wt_ctrl_jobs_source(jobs);
    hal_t hal;
    void *st = NULL;
    char err[512] = "";
    if ((rc = be->open(&c.o, ctl, &hal, &st, err, sizeof err)) < 0) {
        cli_err("ctrl", "--hal %s: %s", be->name, err[0] ? err : strerror(-rc));
        if (rec) fclose(rec);
        rc = WT_EXIT_FAIL;
        goto out;
    }
    rc = control_loop(ctl, &hal, be, d->robot.n, rec, c.record);
    be->close(st);
out:
    wt_ctrl_jobs_free(jobs);
out_nojobs:
    free(jobs);
    free(ctl);
    free(d);
    return rc;
}
