/* run_can.c — `weldtrack run --transport can`: the controller
 * (`weldtrack ctrl --hal can`) and the simulated drives (`weldtrack sim
 * --io can`) as two processes on a (virtual) CAN bus, this process the
 * supervisor on the same bus (docs/can.md, "The HIL run").
 *
 * The supervisor sends SupCmd every 10 ms of wall time (level-held, the
 * heartbeat the controller's watchdog expects), reads the controller's
 * Heartbeat and Fault frames, and counts its VoltageCmd frames (one per
 * control cycle: the controller's clock, as the bus shows it). It enables
 * (again, if the first ENABLE came before the controller had a sample),
 * starts job 0, stops after --duration, and ends the run on READY after the
 * weld, on FAULT, on a refused START, on a timeout, when a child dies, or on
 * SIGINT/SIGTERM. Both children are always torn down: SIGTERM, up to 3 s,
 * then SIGKILL (and PR_SET_PDEATHSIG, should this process die first).
 *
 * The summary needs what the bus does not carry: the controller's per-cycle
 * telemetry (its --record file) and the simulator's true state (its
 * --truth-out file), merged by wall time: each control cycle gets the last
 * truth record sent before the cycle started (in lockstep exactly the sample
 * the cycle used). */
#include "run.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "runrec.h"
#include "child.h"
#include "wt_can_db.h"
#include "wt_canmsg.h"
#include "wt_socketcan.h"

#define SUP_PERIOD_S 0.010     /* SupCmd cycle (the DBC) */
#define HB_TIMEOUT_S "2.0"     /* the controller's heartbeat watchdog on our SupCmd, wall time */
#define HB_LOST_S 5.0          /* no Heartbeat for this long: the controller is lost */
#define STARTUP_S 120.0        /* a child must be up within this (a TCG VM is slow) */
#define KILL_WAIT_S 3.0

static volatile sig_atomic_t g_sig;
static void on_signal(int sig) { g_sig = sig; }

static double wall_now(void) { return wt_mono_s(); }

/* Sticky: 1 once the child has died (wt_child_reap reports it once). */
static int poll_child(wt_child *c)
{
    wt_child_reap(c);
    return c->pid > 0 && !c->alive;
}

static void show_log(const char *path, const char *who)
{
    FILE *f = fopen(path, "r");
    if (!f) return;
    char line[512];
    int k = 0;
    while (fgets(line, sizeof line, f) && k < 40) {
        fprintf(stderr, "  %s: %s", who, line);
        ++k;
    }
    fclose(f);
}

/* Fault frame -> the text the in-process run would note. */
static void fault_text(const wt_canmsg_fault *m, char *buf, size_t len)
{
    char cb[8];
    if (m->code == WT_CANFAULT_PROTOCOL) {
        const unsigned id = (m->detail >> 8) & 0x7FFu;
        const wt_can_db_msg *dm = NULL;
        wt_can_db_find(id, &dm);
        snprintf(buf, len, "E2E watchdog tripped on %s (0x%03X): %s", dm ? dm->name : "?", id,
                 wt_e2e_result_str((wt_e2e_result)(m->detail & 0xFFu)));
        return;
    }
    const unsigned reason = m->detail & 0xFFu;
    if (reason == 0 || reason >= WT_R_COUNT) { /* a link fault of the back end (bus-off, ...): TEC, REC */
        snprintf(buf, len, "CAN %s (TEC %u, REC %u)", wt_canmsg_fault_code_str(m->code, cb), (m->detail >> 16) & 0xFFu,
                 (m->detail >> 8) & 0xFFu);
        return;
    }
    const int16_t raw = (int16_t)(uint16_t)((m->detail >> 8) & 0xFFFFu);
    double v = raw;
    switch ((wt_ctl_reason)reason) {
    case WT_R_TRACKING_ERROR: case WT_R_NOT_SETTLED: case WT_R_UNREACHABLE: v = raw * 1e-6; break;
    case WT_R_SENSOR_TIMEOUT: case WT_R_HEARTBEAT_TIMEOUT: case WT_R_JOINT_LIMIT: case WT_R_VELOCITY_LIMIT: v = raw * 1e-3; break;
    case WT_R_HAL: v = -raw; break;
    default: break;
    }
    snprintf(buf, len, "%s", wt_ctl_reason_str((wt_ctl_reason)reason));
    char j[64] = "";
    if (m->joint < 15) snprintf(j, sizeof j, " (joint %d, %.4g)", m->joint + 1, v);
    else if (reason == WT_R_TRACKING_ERROR || reason == WT_R_UNREACHABLE) snprintf(j, sizeof j, " (%.4g)", v);
    strncat(buf, j, len - strlen(buf) - 1);
}

static void note_fault(wt_run_summary *s, const char *txt)
{
    for (int i = 0; i < s->nfaults; ++i)
        if (!strcmp(s->faults[i], txt)) return;
    if (s->nfaults < 8) snprintf(s->faults[s->nfaults++], sizeof s->faults[0], "%s", txt);
}

static void rm_run_dir(const char *dir)
{
    static const char *const files[] = { "ctrl.rec", "ctrl.stats", "ctrl.log", "sim.truth", "sim.stats", "sim.log", "bus.txt", NULL };
    char p[4200];
    for (int i = 0; files[i]; ++i) {
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        unlink(p);
    }
    rmdir(dir);
}

int wt_run_can(const wt_robot_desc *d, const wt_run_opts *o, wt_host_job *hj, wt_run_log *L, wt_run_summary *s)
{
    const wt_robot *r = &d->robot;
    const double T = 1.0 / o->rate_hz;
    wt_canbus bus;
    if (wt_canbus_for(r->n, &bus) < 0) {
        cli_err("run", "--transport can: %s has %d joints; the CAN protocol carries 1..6", d->name, r->n);
        return -1;
    }
    const char *ifname = o->can_if ? o->can_if : getenv(bus.fd ? "WT_CANFD_IF" : "WT_CAN_IF");
    if (!ifname) ifname = bus.fd ? "vcan1" : "vcan0";
    /* the supervisor's socket first: no point starting anything without a bus */
    static wt_socketcan sock;
    const wt_socketcan_rx_cfg rx[3] = { wt_canmsg_rx(WT_CAN_DB_HEARTBEAT), wt_canmsg_rx(WT_CAN_DB_FAULT),
                                        wt_canmsg_rx(bus.volt_msg) };
    int rc = wt_socketcan_open(&sock, ifname, bus.fd, rx, 3);
    if (rc < 0) {
        cli_err("run", "--transport can: %s: %s%s", ifname,
                rc == -ENODEV ? "no such interface" : rc == -EAFNOSUPPORT ? "this kernel has no CAN sockets" :
                rc == -EOPNOTSUPP ? "not a CAN FD interface (MTU 72), which this robot needs" : strerror(-rc),
                rc == -ENODEV || rc == -EAFNOSUPPORT ? " (the bus must exist: run under scripts/vcan-run.sh, or "
                                                       "`ip link add dev vcan0 type vcan` where the kernel has vcan)" : "");
        return -1;
    }
    char exe[4096];
    const ssize_t el = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (el <= 0) {
        cli_err("run", "--transport can: cannot find this program (/proc/self/exe): %s", strerror(errno));
        wt_socketcan_close(&sock);
        return -1;
    }
    exe[el] = '\0';
    char dir[4096];
    const int keep = o->can_dir != NULL;
    if (keep) {
        snprintf(dir, sizeof dir, "%s", o->can_dir);
        if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
            cli_err("run", "--can-dir %s: %s", dir, strerror(errno));
            wt_socketcan_close(&sock);
            return -1;
        }
    } else {
        const char *tmp = getenv("TMPDIR");
        snprintf(dir, sizeof dir, "%s/weldtrack-can.XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
        if (!mkdtemp(dir)) {
            cli_err("run", "--transport can: mkdtemp %s: %s", dir, strerror(errno));
            wt_socketcan_close(&sock);
            return -1;
        }
    }
    char p_rec[4200], p_cst[4200], p_clog[4200], p_truth[4200], p_sst[4200], p_slog[4200], p_bus[4200];
    snprintf(p_rec, sizeof p_rec, "%s/ctrl.rec", dir);
    snprintf(p_cst, sizeof p_cst, "%s/ctrl.stats", dir);
    snprintf(p_clog, sizeof p_clog, "%s/ctrl.log", dir);
    snprintf(p_truth, sizeof p_truth, "%s/sim.truth", dir);
    snprintf(p_sst, sizeof p_sst, "%s/sim.stats", dir);
    snprintf(p_slog, sizeof p_slog, "%s/sim.log", dir);
    snprintf(p_bus, sizeof p_bus, "%s/bus.txt", dir);
    unlink(p_cst);
    unlink(p_sst);

    /* the argument vectors */
    const char *robot_opt = o->robot_is_file ? "--robot-file" : "--robot";
    const char *robot_val = o->robot_arg ? o->robot_arg : d->name;
    const char *clock_opt = o->realtime ? "--realtime" : "--lockstep";
    char period[32], dt[32], rate[32], speed[32], aerr[32], stol[32], stolr[32];
    snprintf(period, sizeof period, "%.9g", T);
    snprintf(dt, sizeof dt, "%.9g", T >= 1e-3 ? 1e-4 : T / 2);
    snprintf(rate, sizeof rate, "%.9g", o->rate_hz);
    snprintf(speed, sizeof speed, "%.9g", o->job.speed_m_s);
    snprintf(aerr, sizeof aerr, "%.9g", o->abort_err_m);
    snprintf(stol, sizeof stol, "%.9g", o->start_tol_m);
    snprintf(stolr, sizeof stolr, "%.9g", o->start_tol_rad);
    const char *sv[32];
    int k = 0;
    sv[k++] = exe; sv[k++] = "sim"; sv[k++] = robot_opt; sv[k++] = robot_val; sv[k++] = "--io"; sv[k++] = "can";
    sv[k++] = "--can-if"; sv[k++] = ifname; sv[k++] = clock_opt; sv[k++] = "--period"; sv[k++] = period;
    sv[k++] = "--dt"; sv[k++] = dt; sv[k++] = "--truth-out"; sv[k++] = p_truth; sv[k++] = "--stats"; sv[k++] = p_sst;
    for (int i = 0; i < o->n_can_inject; ++i) { sv[k++] = "--inject"; sv[k++] = o->can_inject[i]; }
    sv[k] = NULL;
    const char *cv[40];
    k = 0;
    cv[k++] = exe; cv[k++] = "ctrl"; cv[k++] = "--hal"; cv[k++] = "can"; cv[k++] = robot_opt; cv[k++] = robot_val;
    cv[k++] = "--can-if"; cv[k++] = ifname; cv[k++] = clock_opt; cv[k++] = "--rate"; cv[k++] = rate;
    cv[k++] = "--job"; cv[k++] = o->job.seam_spec; cv[k++] = "--speed"; cv[k++] = speed;
    cv[k++] = "--heartbeat-timeout"; cv[k++] = HB_TIMEOUT_S; cv[k++] = "--record"; cv[k++] = p_rec;
    cv[k++] = "--stats"; cv[k++] = p_cst; cv[k++] = "--verbose";
    if (!o->model_ee) { cv[k++] = "--model-ee-mass"; cv[k++] = "off"; }
    /* lockstep: the plant waits for the controller, so an overrun costs no
     * control quality; overruns are counted (deadline_misses) but latch
     * FAULT only in real time */
    if (!o->realtime) { cv[k++] = "--deadline-n"; cv[k++] = "65535"; }
    if (o->abort_err_m > 0) { cv[k++] = "--abort-error"; cv[k++] = aerr; }
    if (o->start_tol_m > 0) { cv[k++] = "--start-tol"; cv[k++] = stol; }
    if (o->start_tol_rad > 0) { cv[k++] = "--start-tol-rad"; cv[k++] = stolr; }
    cv[k] = NULL;

    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    g_sig = 0;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);

    wt_child sim = { .name = "weldtrack sim" }, ctl = { .name = "weldtrack ctrl" };
    int ret = 0;
    char why[512] = "";
    const double wall0 = wall_now();
    int pfd[2] = { -1, -1 };
    const int slog = open(p_slog, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    const int clog = open(p_clog, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (slog < 0 || clog < 0 || pipe(pfd) != 0) {
        snprintf(why, sizeof why, "cannot create the run's files in %.400s: %s", dir, strerror(errno));
        ret = -1;
        goto out;
    }
    if ((rc = wt_child_spawn(&sim, "weldtrack sim", sv[0], (char *const *)sv, pfd[1], slog)) < 0) {
        snprintf(why, sizeof why, "cannot start the simulator: %s", strerror(-rc));
        ret = -1;
        goto out;
    }
    close(pfd[1]);
    pfd[1] = -1;
    {   /* wait for the simulator's "ready" line */
        char line[512];
        size_t got = 0;
        int ready = 0;
        while (!ready && !g_sig && wall_now() - wall0 < STARTUP_S) {
            struct pollfd pp = { pfd[0], POLLIN, 0 };
            if (poll(&pp, 1, 100) > 0) {
                const ssize_t m = read(pfd[0], line + got, sizeof line - 1 - got);
                if (m <= 0) break; /* EOF: the simulator died */
                got += (size_t)m;
                line[got] = '\0';
                if (strstr(line, "ready")) ready = 1;
                if (got >= sizeof line - 1) got = 0;
            }
            if (poll_child(&sim)) break;
        }
        if (!ready) {
            if (poll_child(&sim)) wt_child_describe(&sim, why, sizeof why);
            else snprintf(why, sizeof why, g_sig ? "interrupted" : "the simulator did not come up within %.0f s", STARTUP_S);
            ret = -1;
            goto out;
        }
    }
    if ((rc = wt_child_spawn(&ctl, "weldtrack ctrl", cv[0], (char *const *)cv, clog, clog)) < 0) {
        snprintf(why, sizeof why, "cannot start the controller: %s", strerror(-rc));
        ret = -1;
        goto out;
    }

    {   /* the supervisor */
        wt_e2e_tx tx;
        wt_e2e_tx_init(&tx);
        wt_canmsg_supcmd cmd = { WT_CANCMD_NONE, 0, 0, (float)o->job.speed_m_s };
        double next_sup = wall_now(), cmd_wall = 0, hb_wall = 0, ack_wall = 0;
        wt_canmsg_heartbeat hb;
        memset(&hb, 0, sizeof hb);
        int have_hb = 0, started = 0, stop_sent = 0, abort_seen = 0, refusal = 0;
        uint64_t volt = 0;
        const double total_est = (hj->duration_s > 0 ? hj->duration_s : 4.0 * hj->length_m / o->job.speed_m_s) + 15.0;
        const double t_limit = o->duration_s > 0 ? o->duration_s + 20.0 : total_est + 60.0;
        s->status = NULL;
        while (!s->status) {
            double now = wall_now();
            if (g_sig) {
                s->status = "interrupted";
                snprintf(s->reason, sizeof s->reason, "interrupted by signal %d", (int)g_sig);
                break;
            }
            if (now >= next_sup) {
                wt_can_frame f;
                if (wt_canmsg_supcmd_encode(&bus, &cmd, &tx, &f) >= 0) wt_socketcan_send(&sock, &f);
                next_sup += SUP_PERIOD_S;
                if (next_sup < now) next_sup = now + SUP_PERIOD_S;
            }
            const int ms = (int)ceil((next_sup - wall_now()) * 1e3);
            wt_can_frame f;
            wt_e2e_result res;
            const int i = wt_socketcan_recv(&sock, &f, &res, ms < 0 ? 0 : ms);
            now = wall_now();
            if (i == 2) {
                ++volt;
            } else if (i == 0 && wt_e2e_usable(res)) {
                if (wt_canmsg_heartbeat_decode(&f, &hb) == 0) {
                    have_hb = 1;
                    hb_wall = now;
                }
            } else if (i == 1 && wt_e2e_usable(res)) {
                wt_canmsg_fault m;
                if (wt_canmsg_fault_decode(&f, &m) == 0 && m.code != WT_CANFAULT_NONE) {
                    char txt[160];
                    fault_text(&m, txt, sizeof txt);
                    if ((m.detail & 0xFFu) != WT_R_REJECTED || m.code == WT_CANFAULT_PROTOCOL) note_fault(s, txt);
                    snprintf(s->reason, sizeof s->reason, "%s", txt);
                    const unsigned reason = m.detail & 0xFFu;
                    if (started == 2 && m.code != WT_CANFAULT_PROTOCOL && reason != WT_R_STOP_CMD && reason != WT_R_QUICK_STOP_CMD) abort_seen = 1;
                    if (started == 1 && (reason == WT_R_BAD_JOB || reason == WT_R_UNREACHABLE || reason == WT_R_REJECTED))
                        refusal = 1;
                }
            } else if (i < 0 && i != -EAGAIN) {
                snprintf(why, sizeof why, "the supervisor's socket failed: %s", strerror(-i));
                ret = -1;
                break;
            }
            const double t_ctl = (double)volt * T; /* one VoltageCmd per control cycle */
            /* the run's course */
            if (have_hb) {
                if (hb.state == WT_CANSTATE_DISABLED && !started &&
                    (cmd.command != WT_CANCMD_ENABLE || (hb.ack == cmd.seq && now - cmd_wall > 0.05))) {
                    cmd.command = WT_CANCMD_ENABLE; /* again if the first came before the controller had a sample */
                    ++cmd.seq;
                    cmd_wall = now;
                    next_sup = now;
                } else if (hb.state == WT_CANSTATE_READY && !started) {
                    cmd.command = WT_CANCMD_START;
                    cmd.job_id = 0;
                    ++cmd.seq;
                    cmd_wall = now;
                    next_sup = now;
                    started = 1;
                } else if (started == 1 && hb.ack == cmd.seq) {
                    if (!ack_wall) ack_wall = now;
                    if (hb.state == WT_CANSTATE_RUNNING || hb.state == WT_CANSTATE_STOPPING) started = 2;
                    else if (refusal || (hb.state == WT_CANSTATE_READY && now - ack_wall > 0.5)) {
                        s->status = "refused";
                        if (!s->reason[0]) snprintf(s->reason, sizeof s->reason, "the controller refused START");
                    }
                }
                if (started == 2 && hb.state == WT_CANSTATE_READY)
                    s->status = abort_seen ? "aborted" : stop_sent ? "stopped" : "completed";
                if (hb.state == WT_CANSTATE_FAULT) s->status = "fault";
                if (started == 2 && o->duration_s > 0 && !stop_sent && t_ctl > o->duration_s && hb.state == WT_CANSTATE_RUNNING) {
                    cmd.command = WT_CANCMD_STOP;
                    ++cmd.seq;
                    next_sup = now;
                    stop_sent = 1;
                }
            }
            if (s->status) break;
            if (t_ctl > t_limit) {
                s->status = "timeout";
                snprintf(s->reason, sizeof s->reason, "the job did not end within %.0f s of simulated time", t_limit);
            } else if (poll_child(&ctl) || poll_child(&sim)) {
                wt_child_describe(!ctl.alive ? &ctl : &sim, why, sizeof why);
                ret = -1;
                break;
            } else if (have_hb && now - hb_wall > HB_LOST_S) {
                snprintf(why, sizeof why, "no Heartbeat from the controller for %.0f s: controller lost", HB_LOST_S);
                ret = -1;
                break;
            } else if (!have_hb && now - wall0 > STARTUP_S) {
                snprintf(why, sizeof why, "no Heartbeat from the controller within %.0f s of its start", STARTUP_S);
                ret = -1;
                break;
            }
        }
        if (!s->status) s->status = "error";
        /* let the last Fault frames arrive before the teardown (at least 10 ms apart) */
        for (double t1 = wall_now(); wall_now() - t1 < 0.1;) {
            wt_can_frame f;
            wt_e2e_result res;
            const int i = wt_socketcan_recv(&sock, &f, &res, 10);
            if (i == 1 && wt_e2e_usable(res)) {
                wt_canmsg_fault m;
                if (wt_canmsg_fault_decode(&f, &m) == 0 && m.code != WT_CANFAULT_NONE) {
                    char txt[160];
                    fault_text(&m, txt, sizeof txt);
                    if ((m.detail & 0xFFu) != WT_R_REJECTED || m.code == WT_CANFAULT_PROTOCOL) note_fault(s, txt);
                }
            }
        }
    }

out:
    {
        wt_child order[2] = { ctl, sim }; /* the controller first: it writes 0 V with brakes and its record */
        wt_child_teardown(order, 2, KILL_WAIT_S);
        ctl = order[0];
        sim = order[1];
    }
    s->wall_s = wall_now() - wall0;
    if (pfd[0] >= 0) close(pfd[0]);
    if (pfd[1] >= 0) close(pfd[1]);
    if (slog >= 0) close(slog);
    if (clog >= 0) close(clog);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    if (g_sig && !s->status) s->status = "interrupted";
    /* as in process: the reason is the last fault noted */
    if (s->nfaults && s->status && (!strcmp(s->status, "fault") || !strcmp(s->status, "aborted")))
        snprintf(s->reason, sizeof s->reason, "%s", s->faults[s->nfaults - 1]);
    if (ret < 0) {
        cli_err("run", "--transport can: %s", why);
        show_log(p_clog, "ctrl");
        show_log(p_slog, "sim");
    }

    /* the record and the truth, merged */
    wt_ctlrec_hdr ch;
    wt_truth_hdr th;
    wt_ctlrec *cr = NULL;
    wt_truth_rec *tr = NULL;
    size_t ncr = 0, ntr = 0;
    if (ret == 0) {
        int e1 = wt_ctlrec_load(p_rec, &ch, &cr, &ncr), e2 = wt_truth_load(p_truth, &th, &tr, &ntr);
        if (e1 < 0 || e2 < 0 || ntr == 0) {
            cli_err("run", "--transport can: cannot read %s: %s", e1 < 0 ? p_rec : p_truth,
                    e1 < 0 ? strerror(-e1) : e2 < 0 ? strerror(-e2) : "empty");
            ret = -1;
        }
    }
    size_t mismatched = 0;
    double fault_t = -1;
    for (size_t a = 0, b = 0; ret == 0 && a < ncr; ++a) {
        while (b + 1 < ntr && tr[b + 1].mono_ns < cr[a].mono_ns) ++b;
        wt_run_rec rec;
        memset(&rec, 0, sizeof rec);
        rec.tm = cr[a].tm;
        wt_run_truth_from_q(r, tr[b].q, tr[b].qd, &rec);
        rec.force_true_N = tr[b].normal_force_N;
        wt_run_rec_errors(r, &rec);
        if (fabs(tr[b].t_s - (double)rec.tm.t_s) > 0.5 * T) ++mismatched;
        if (fault_t < 0 && rec.tm.state == WT_CTL_FAULT) fault_t = rec.tm.t_s;
        if (wt_run_log_push(L, &rec)) {
            cli_err("run", "out of memory recording the run");
            ret = -1;
        }
    }
    wt_kv cs, ss;
    const int have_cs = wt_kv_load(p_cst, &cs) == 0, have_ss = wt_kv_load(p_sst, &ss) == 0;
    if (ret == 0 && !have_cs) cli_err("run", "--transport can: the controller wrote no statistics (%s)", p_cst);
    if (ret == 0 && !have_ss) cli_err("run", "--transport can: the simulator wrote no statistics (%s)", p_sst);
    if (ret == 0 && (!have_cs || !have_ss)) ret = -1;
    if (ret == 0) {
        const double ctl_missed = wt_kv_num(&cs, "rt_missed_periods", 0), sim_missed = wt_kv_num(&ss, "rt_missed_periods", 0);
        s->deadline_misses = (uint64_t)(wt_kv_num(&cs, "overruns", 0) + ctl_missed + sim_missed);
        /* the bus as the supervisor saw it, and the numbers the HIL test checks */
        FILE *f = fopen(p_bus, "w");
        if (f) {
            uint64_t sup_err = 0;
            static const char *const nm[3] = { "heartbeat", "fault", "voltage" };
            for (int i = 0; i < 3; ++i) {
                const wt_e2e_rx *x = wt_socketcan_rx_state(&sock, i);
                for (int q = 0; q < WT_E2E_RESULT_COUNT; ++q)
                    fprintf(f, "sup_e2e_%s_%s %u\n", nm[i], wt_e2e_result_str((wt_e2e_result)q), x->count[q]);
                sup_err += (uint64_t)x->count[WT_E2E_REPEATED] + x->count[WT_E2E_WRONG_SEQUENCE] + x->count[WT_E2E_WRONG_CRC] +
                           x->count[WT_E2E_WRONG_LENGTH];
            }
            const double ce = wt_kv_num(&cs, "e2e_frame_errors", 0), se = wt_kv_num(&ss, "e2e_frame_errors", 0);
            fprintf(f, "sup_e2e_frame_errors %llu\nctrl_e2e_frame_errors %.0f\nsim_e2e_frame_errors %.0f\n",
                    (unsigned long long)sup_err, ce, se);
            fprintf(f, "e2e_frame_errors_total %.0f\n", (double)sup_err + ce + se);
            fprintf(f, "mode %s\ninterface %s\nfd %d\ncycles %zu\ntruth_records %zu\npairing_mismatches %zu\n",
                    o->realtime ? "realtime" : "lockstep", ifname, bus.fd, ncr, ntr, mismatched);
            fprintf(f, "ctrl_overruns %.0f\nctrl_rt_missed_periods %.0f\nsim_rt_missed_periods %.0f\n",
                    wt_kv_num(&cs, "overruns", 0), ctl_missed, sim_missed);
            fprintf(f, "sim_step_us_p50 %s\nsim_step_us_p99 %s\nsim_step_us_max %s\n", wt_kv_str(&ss, "step_us_p50"),
                    wt_kv_str(&ss, "step_us_p99"), wt_kv_str(&ss, "step_us_max"));
            fprintf(f, "fault_t_s %.6f\n", fault_t);
            const double t_inj = wt_kv_num(&ss, "inject0_t_s", -1);
            fprintf(f, "inject0_t_s %.6f\n", t_inj);
            if (fault_t >= 0 && t_inj >= 0) fprintf(f, "reaction_cycles %.0f\n", floor((fault_t - t_inj) / T + 0.5));
            fprintf(f, "wall_s %.3f\nlockstep_rate_x %.3f\n", s->wall_s, ncr ? (double)ncr * T / s->wall_s : 0.0);
            fclose(f);
        }
    }
    free(cr);
    free(tr);
    wt_socketcan_close(&sock);
    if (!keep) rm_run_dir(dir);
    else if (!o->quiet) fprintf(stderr, "weldtrack run: the CAN run's files are in %s\n", dir);
    return ret;
}
