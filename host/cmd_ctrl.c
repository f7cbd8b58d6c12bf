/* weldtrack ctrl — the controller firmware as a Linux process over a
 * network HAL back end (ctrl_backend.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "ctlcfg.h"
#include "ctrl_backend.h"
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
            "                      [--start-tol-rad R]\n"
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
               "  --deadline-n N     overruns of the cycle's 1-period budget in a row that latch FAULT\n"
               "                     (default 10; the overruns are counted either way)\n"
               "  --record FILE      write every cycle's telemetry (binary, host/runrec.h) to FILE\n"
               "  --stats FILE       the back end's link statistics at exit (key value lines; can)\n"
               "robots: %s\n", cli_robot_list());
}

int cmd_ctrl(int argc, char **argv)
{
    const char *name = NULL, *file = NULL, *hal_name = NULL;
    wt_ctrl_opts o;
    memset(&o, 0, sizeof o);
    o.rate_hz = 1000;
    o.lockstep = 1;
    o.speed_m_s = 0.01;
    int model_ee = 1;
    double hb = 0, abort_err = 0, start_tol = 0, start_tol_rad = 0;
    long deadline_n = 0;
    const char *record = NULL;
    static const char *jobs[16];
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { help(stdout); return WT_EXIT_OK; }
        if (!strcmp(a, "--lockstep")) { o.lockstep = 1; continue; }
        if (!strcmp(a, "--realtime")) { o.lockstep = 0; continue; }
        if (!strcmp(a, "--verbose")) { o.verbose = 1; continue; }
        static const char *const with_value[] = { "--hal", "--robot", "--robot-file", "--rate", "--lcm-url",
                                                  "--can-if", "--job", "--speed", "--model-ee-mass",
                                                  "--heartbeat-timeout", "--abort-error", "--start-tol", "--start-tol-rad",
                                                  "--deadline-n", "--record", "--stats", NULL };
        int known = 0;
        for (int k = 0; with_value[k]; ++k)
            if (!strcmp(a, with_value[k])) known = 1;
        if (!known) { cli_err("ctrl", "unknown argument '%s' (see weldtrack ctrl --help)", a); return WT_EXIT_USAGE; }
        if (!v) { cli_err("ctrl", "%s needs a value", a); return WT_EXIT_USAGE; }
        ++i;
        double x;
        if (!strcmp(a, "--hal")) hal_name = v;
        else if (!strcmp(a, "--robot")) name = v;
        else if (!strcmp(a, "--robot-file")) file = v;
        else if (!strcmp(a, "--lcm-url")) o.lcm_url = v;
        else if (!strcmp(a, "--can-if")) o.can_if = v;
        else if (!strcmp(a, "--record")) record = v;
        else if (!strcmp(a, "--stats")) o.stats_path = v;
        else if (!strcmp(a, "--deadline-n")) {
            if (cli_parse_int(v, 1, 65535, &deadline_n)) { cli_err("ctrl", "--deadline-n '%s': must be an integer in [1, 65535]", v); return WT_EXIT_USAGE; }
        }
        else if (!strcmp(a, "--job")) {
            if (o.njobs == 16) { cli_err("ctrl", "--job: at most 16 jobs"); return WT_EXIT_USAGE; }
            jobs[o.njobs++] = v;
        } else if (!strcmp(a, "--model-ee-mass")) {
            if (!strcmp(v, "on")) model_ee = 1;
            else if (!strcmp(v, "off")) model_ee = 0;
            else { cli_err("ctrl", "--model-ee-mass '%s': expected on or off", v); return WT_EXIT_USAGE; }
        } else {
            if (cli_parse_num(v, &x)) { cli_err("ctrl", "%s '%s' is not a finite number", a, v); return WT_EXIT_USAGE; }
            if (!strcmp(a, "--rate")) {
                if (!(x >= 100 && x <= 10000)) { cli_err("ctrl", "--rate %g: must be in [100, 10000] Hz", x); return WT_EXIT_USAGE; }
                o.rate_hz = x;
            } else if (!strcmp(a, "--speed")) {
                if (!(x > 0 && x <= 2)) { cli_err("ctrl", "--speed %g: must be in (0, 2] m/s", x); return WT_EXIT_USAGE; }
                o.speed_m_s = x;
            } else if (!strcmp(a, "--heartbeat-timeout")) {
                if (!(x >= 0 && x <= 60)) { cli_err("ctrl", "--heartbeat-timeout %g: must be in [0, 60] s", x); return WT_EXIT_USAGE; }
                hb = x;
            } else if (!strcmp(a, "--abort-error") || !strcmp(a, "--start-tol")) {
                if (!(x > 0 && x <= 1)) { cli_err("ctrl", "%s %g: must be in (0, 1] m", a, x); return WT_EXIT_USAGE; }
                if (a[2] == 'a') abort_err = x;
                else start_tol = x;
            } else if (!strcmp(a, "--start-tol-rad")) {
                if (!(x > 0 && x <= 1)) { cli_err("ctrl", "--start-tol-rad %g: must be in (0, 1] rad", x); return WT_EXIT_USAGE; }
                start_tol_rad = x;
            }
        }
    }
    o.jobs = jobs;
    const wt_ctrl_backend *be = NULL;
    for (int i = 0; hal_name && wt_ctrl_backends[i].name; ++i)
        if (!strcmp(hal_name, wt_ctrl_backends[i].name)) be = &wt_ctrl_backends[i];
    if (!be) {
        char known[128] = "";
        for (int i = 0; wt_ctrl_backends[i].name; ++i) {
            if (i) strncat(known, ", ", sizeof known - strlen(known) - 1);
            strncat(known, wt_ctrl_backends[i].name, sizeof known - strlen(known) - 1);
        }
        cli_err("ctrl", "--hal %s: give one of: %s", hal_name ? hal_name : "(missing)", known[0] ? known : "(none built in)");
        return WT_EXIT_USAGE;
    }
    static wt_robot_desc d;
    if (cli_load_robot("ctrl", name, file, &d)) return WT_EXIT_USAGE;
    o.robot = &d;
    static wt_ctl ctl;
    const wt_ctlcfg_args ca = { o.rate_hz, model_ee, hb, abort_err, start_tol, start_tol_rad, deadline_n, 0 /* the law's default */ };
    wt_ctl_cfg cfg;
    wt_ctlcfg_build(&ca, &cfg);
    if (wt_ctl_init(&ctl, &d.robot, &cfg) != WT_OK) {
        cli_err("ctrl", "controller: invalid configuration for robot %s (every joint needs a motor and an encoder)", d.name);
        return WT_EXIT_USAGE;
    }
    /* the host loop's record of every cycle (the firmware knows nothing of it) */
    FILE *rec = NULL;
    if (record) {
        const int rr = wt_ctlrec_create(&rec, record, d.robot.n, cfg.period_s);
        if (rr < 0) { cli_err("ctrl", "--record %s: %s", record, strerror(-rr)); return WT_EXIT_FAIL; }
    }
    hal_t hal;
    void *st = NULL;
    char err[512] = "";
    const int rc = be->open(&o, &ctl, &hal, &st, err, sizeof err);
    if (rc < 0) {
        cli_err("ctrl", "--hal %s: %s", be->name, err[0] ? err : strerror(-rc));
        if (rec) fclose(rec);
        return WT_EXIT_FAIL;
    }
    wt_stopsig_install(NULL);
    int exit_code = WT_EXIT_OK;
    while (!wt_stopsig()) {
        wt_ctlrec cr;
        if (rec) cr.mono_ns = wt_mono_ns();
        if (wt_ctl_step(&ctl, &hal) != WT_OK) {
            cli_err("ctrl", "the control cycle refused its arguments");
            exit_code = WT_EXIT_FAIL;
            break;
        }
        if (rec) {
            cr.tm = *wt_ctl_get_telemetry(&ctl);
            if (fwrite(&cr, sizeof cr, 1, rec) != 1) {
                cli_err("ctrl", "--record %s: write failed; recording stopped", record);
                fclose(rec);
                rec = NULL;
                exit_code = WT_EXIT_FAIL;
            }
        }
        const int w = hal.ops->wait_period(hal.ctx);
        if (w < 0 && w != -ETIMEDOUT && w != -EAGAIN) {
            cli_err("ctrl", "--hal %s: %s", be->name, strerror(-w));
            exit_code = WT_EXIT_FAIL;
            break;
        }
    }
    /* leave the arm safe: 0 V, brakes, arc off */
    hal_outputs off;
    memset(&off, 0, sizeof off);
    off.n = d.robot.n;
    off.brake = (uint8_t)((1u << d.robot.n) - 1u);
    hal.ops->write_outputs(hal.ctx, &off);
    be->close(st);
    if (rec && fclose(rec) != 0) {
        cli_err("ctrl", "--record %s: %s", record, strerror(errno));
        exit_code = WT_EXIT_FAIL;
    }
    return exit_code;
}
