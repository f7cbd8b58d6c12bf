/* run_lcm.c — `weldtrack run --transport lcm`: the controller
 * (`weldtrack ctrl --hal lcm`) and the simulator (`weldtrack sim --io lcm`)
 * as two child processes over LCM, this process the supervisor
 * (docs/lcm.md, "The two-process system").
 *
 *  - network: a private network namespace when one can be made (root:
 *    unshare(CLONE_NEWNET); otherwise an unprivileged user namespace with
 *    it), with loopback up and multicast routed to it, so the run can never
 *    reach or disturb another machine or another run; else (or with
 *    --lcm-url) this machine's network with TTL 0, said on stderr;
 *  - children: this binary (/proc/self/exe), in their own process group (a Ctrl-C reaches
 *    only the supervisor, which tears down in order), with PR_SET_PDEATHSIG
 *    so they never outlive it, stdout to our stderr (our stdout carries the
 *    summary only);
 *  - supervision: ENABLE when DISABLED (once a joint state is on the bus,
 *    repeated every 0.5 s), START with the job when READY, heartbeats at
 *    10 Hz, STOP at --duration; the end as in process (READY after the weld,
 *    FAULT, refusal, the time limit) plus a dead child, silence, Ctrl-C;
 *  - recording: every setpoint_t (the controller's cycle) with the true
 *    state from the joint_state_t it names, into the same wt_run_log;
 *    --log / --out DIR/run.lcmlog: every message on the bus as this process
 *    receives or sends it (lcm-logger's format and semantics);
 *  - teardown on every path: SIGTERM, up to 3 s, then SIGKILL; a child that
 *    died on its own is reported with its exit status.
 */
#define _GNU_SOURCE
#include "run.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "child.h"
#include "cli.h"
#include "wt_lcm_conv.h"
#include "wt_lcm_link.h"
#include "wt_lcm_log.h"

#define HEARTBEAT_US 100000       /* 10 Hz */
#define HEARTBEAT_TIMEOUT_S 2.0   /* the controller's heartbeat watchdog (wall time) */
#define FIRST_STATUS_S 20.0       /* the controller must speak within this */
#define SILENCE_S 15.0            /* ... and never be silent longer (a dead plant: 20 cycles x 0.2 s) */
#define DEAD_SIM_WAIT_S 15.0      /* after the simulator died: wait this long for the controller's fault */
#define DRAIN_S 2.0               /* after the end: wait this long for the last cycles' messages */
#define TEARDOWN_S 3.0            /* SIGTERM, then SIGKILL after this */

/* ------------------------------------------------------------------ state */

typedef struct {
    double q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], fN;
    uint8_t have;
} truth_t;

typedef struct {
    wt_ctl_telemetry tm;
    int64_t js_seq;
} sp_rec;


#define STQ 256
typedef struct {
    int n;                                   /* joints */
    sp_rec *sp;
    size_t nsp, capsp;
    truth_t *js;                             /* by seq - 1 */
    size_t capjs;
    int64_t js_max_seq;
    int seen_js;
    wt_lcm_ctrl_status stq[STQ];             /* statuses not yet handled */
    unsigned st_head, st_len;
    uint64_t st_dropped;
    int64_t max_cycle;                       /* newest setpoint's cycle */
    int oom;
} sup_t;

static volatile sig_atomic_t g_interrupt;
static void on_signal(int sig) { g_interrupt = sig; }

static double wall_s(void) { return wt_mono_s(); }

/* ------------------------------------------------------------------ rx */

static void on_rx(void *user, wt_lcm_kind kind, const void *msg)
{
    sup_t *S = user;
    if (kind == WT_LCM_SETPOINT) {
        const wt_lcm_setpoint *sp = msg;
        if (S->nsp == S->capsp) {
            const size_t cap = S->capsp ? 2 * S->capsp : 65536;
            sp_rec *v = realloc(S->sp, cap * sizeof *v);
            if (!v) {
                S->oom = 1;
                return;
            }
            S->sp = v;
            S->capsp = cap;
        }
        sp_rec *r = &S->sp[S->nsp++];
        wt_lcm_to_telemetry(sp, &r->tm);
        r->js_seq = sp->joint_state_seq;
        if (sp->cycle > S->max_cycle) S->max_cycle = sp->cycle;
    } else if (kind == WT_LCM_JOINT_STATE) {
        const wt_lcm_joint_state *js = msg;
        S->seen_js = 1;
        if (js->seq < 1 || js->seq > (int64_t)1 << 40) return;
        const size_t i = (size_t)(js->seq - 1);
        if (i >= S->capjs) {
            size_t cap = S->capjs ? S->capjs : 65536;
            while (cap <= i) cap *= 2;
            truth_t *v = realloc(S->js, cap * sizeof *v);
            if (!v) {
                S->oom = 1;
                return;
            }
            memset(v + S->capjs, 0, (cap - S->capjs) * sizeof *v);
            S->js = v;
            S->capjs = cap;
        }
        truth_t *t = &S->js[i];
        for (int j = 0; j < S->n && j < js->n_joints; ++j) {
            t->q[j] = js->q[j];
            t->qd[j] = js->qd[j];
        }
        t->fN = js->normal_force_N;
        t->have = js->n_joints == S->n;
        if (js->seq > S->js_max_seq) S->js_max_seq = js->seq;
    } else if (kind == WT_LCM_CTRL_STATUS) {
        if (S->st_len == STQ) {
            ++S->st_dropped;
            return;
        }
        S->stq[(S->st_head + S->st_len) % STQ] = *(const wt_lcm_ctrl_status *)msg;
        ++S->st_len;
    }
}

/* ------------------------------------------------------------------ network namespace */

static int write_file(const char *path, const char *text)
{
    const int fd = open(path, O_WRONLY);
    if (fd < 0) return -1;
    const ssize_t n = write(fd, text, strlen(text));
    close(fd);
    return n == (ssize_t)strlen(text) ? 0 : -1;
}

/* Loopback up with multicast, 224.0.0.0/4 routed to it (ip link set lo up
 * multicast on; ip route add 224.0.0.0/4 dev lo). */
static int setup_loopback(char *why, size_t n)
{
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) {
        snprintf(why, n, "socket: %s", strerror(errno));
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "lo");
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) < 0) {
        snprintf(why, n, "lo: %s", strerror(errno));
        close(fd);
        return -1;
    }
    ifr.ifr_flags = (short)(ifr.ifr_flags | IFF_UP | IFF_MULTICAST);
    if (ioctl(fd, SIOCSIFFLAGS, &ifr) < 0) {
        snprintf(why, n, "lo up: %s", strerror(errno));
        close(fd);
        return -1;
    }
    struct rtentry rt;
    memset(&rt, 0, sizeof rt);
    struct sockaddr_in *dst = (struct sockaddr_in *)&rt.rt_dst, *mask = (struct sockaddr_in *)&rt.rt_genmask;
    dst->sin_family = AF_INET;
    dst->sin_addr.s_addr = htonl(0xE0000000u); /* 224.0.0.0 */
    mask->sin_family = AF_INET;
    mask->sin_addr.s_addr = htonl(0xF0000000u); /* /4 */
    rt.rt_flags = RTF_UP;
    rt.rt_dev = ifr.ifr_name;
    if (ioctl(fd, SIOCADDRT, &rt) < 0 && errno != EEXIST) {
        snprintf(why, n, "multicast route: %s", strerror(errno));
        close(fd);
        return -1;
    }
    close(fd);
    return 0;
}

/* 0: this process (and its future children) is in a new network namespace. */
static int private_netns(char *why, size_t n)
{
    if (unshare(CLONE_NEWNET) == 0) return setup_loopback(why, n);
    const int e1 = errno;
    const uid_t uid = getuid();
    const gid_t gid = getgid();
    if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) {
        snprintf(why, n, "unshare(CLONE_NEWNET): %s; with a user namespace: %s", strerror(e1), strerror(errno));
        return -1;
    }
    char map[64];
    write_file("/proc/self/setgroups", "deny");
    snprintf(map, sizeof map, "0 %u 1", (unsigned)uid);
    if (write_file("/proc/self/uid_map", map) != 0) {
        snprintf(why, n, "user namespace: uid_map: %s", strerror(errno));
        return -1;
    }
    snprintf(map, sizeof map, "0 %u 1", (unsigned)gid);
    if (write_file("/proc/self/gid_map", map) != 0) {
        snprintf(why, n, "user namespace: gid_map: %s", strerror(errno));
        return -1;
    }
    return setup_loopback(why, n);
}

/* ------------------------------------------------------------------ helpers */

/* A seam file's words on one line (comments dropped), as START carries them. */
static int seam_text(const wt_run_opts *o, char *out, size_t cap)
{
    if (o->job.seam_spec) {
        if (strlen(o->job.seam_spec) >= cap) {
            cli_err("run", "--transport lcm: the seam spec is %zu bytes; START carries at most %zu",
                    strlen(o->job.seam_spec), cap - 1);
            return -1;
        }
        snprintf(out, cap, "%s", o->job.seam_spec);
        return 0;
    }
    FILE *f = fopen(o->job.seam_file, "r");
    if (!f) {
        cli_err("run", "%s: cannot open: %s", o->job.seam_file, strerror(errno));
        return -1;
    }
    size_t n = 0;
    int c, comment = 0, space = 1;
    while ((c = fgetc(f)) != EOF) {
        if (c == '#') comment = 1;
        if (c == '\n') comment = 0;
        if (comment) continue;
        if (c == '\n' || c == '\r' || c == '\t') c = ' ';
        if (c == ' ' && space) continue;
        space = c == ' ';
        if (n + 1 >= cap) {
            fclose(f);
            cli_err("run", "--transport lcm: %s holds more than the %zu bytes START carries", o->job.seam_file,
                    cap - 1);
            return -1;
        }
        out[n++] = (char)c;
    }
    fclose(f);
    while (n > 0 && out[n - 1] == ' ') --n;
    out[n] = '\0';
    return 0;
}

static int copy_file(const char *from, const char *to)
{
    FILE *a = fopen(from, "rb");
    if (!a) return -errno;
    FILE *b = fopen(to, "wb");
    if (!b) {
        const int e = errno;
        fclose(a);
        return -e;
    }
    char buf[65536];
    size_t k;
    int rc = 0;
    while ((k = fread(buf, 1, sizeof buf, a)) > 0)
        if (fwrite(buf, 1, k, b) != k) rc = -EIO;
    fclose(a);
    if (fclose(b) != 0) rc = -EIO;
    return rc;
}

static void add_fault(wt_run_summary *s, const char *text)
{
    for (int i = 0; i < s->nfaults; ++i)
        if (!strcmp(s->faults[i], text)) return;
    if (s->nfaults == 8) return;
    char *f = s->faults[s->nfaults++];
    const size_t cap = sizeof s->faults[0];
    if (strlen(text) < cap) snprintf(f, cap, "%s", text);
    else snprintf(f, cap, "%.*s...", (int)(cap - 4), text); /* the whole text is in "reason" and the log */
}

/* The parts of the controller status the progress line and the end logic read. */
static void status_from_lcm(const wt_lcm_ctrl_status *m, wt_ctl_status *st)
{
    memset(st, 0, sizeof *st);
    st->state = m->state >= 0 && m->state < WT_CTL_STATE_COUNT ? (wt_ctl_state_id)m->state : WT_CTL_FAULT;
    st->phase = m->phase >= 0 && m->phase < WT_PH_COUNT ? (wt_ctl_phase)m->phase : WT_PH_IDLE;
    st->reason = m->reason >= 0 && m->reason < WT_R_COUNT ? (wt_ctl_reason)m->reason : WT_R_NONE;
    st->t_s = (float)(1e-6 * (double)m->utime);
    st->s_m = (float)m->seam_s_m;
    st->length_m = (float)m->seam_length_m;
    st->cycles = (uint32_t)m->cycles;
    st->overruns = (uint32_t)m->deadline_misses;
}

static int send_cmd(wt_lcm_link *l, int cmd, const wt_lcm_ctrl_cmd *tmpl, int64_t *seq)
{
    wt_lcm_ctrl_cmd c;
    if (tmpl) c = *tmpl;
    else memset(&c, 0, sizeof c);
    c.cmd = cmd;
    c.utime = wt_lcm_wall_us();
    return wt_lcm_publish(l, WT_LCM_CTRL_CMD, &c, seq);
}

/* ------------------------------------------------------------------ the run */

int wt_run_lcm(const wt_robot_desc *d, const wt_run_opts *o, wt_host_job *hj, wt_run_log *L, wt_run_summary *sum)
{
    const wt_robot *r = &d->robot;
    /* the START command */
    static wt_lcm_ctrl_cmd start;
    memset(&start, 0, sizeof start);
    if (seam_text(o, start.seam, sizeof start.seam)) return -1;
    if ((o->job.torch_spec && strlen(o->job.torch_spec) >= sizeof start.torch) ||
        (o->job.weave_spec && strlen(o->job.weave_spec) >= sizeof start.weave)) {
        cli_err("run", "--transport lcm: --torch is at most %zu and --weave at most %zu bytes over LCM",
                sizeof start.torch - 1, sizeof start.weave - 1);
        return -1;
    }
    snprintf(start.torch, sizeof start.torch, "%s", o->job.torch_spec ? o->job.torch_spec : "");
    snprintf(start.weave, sizeof start.weave, "%s", o->job.weave_spec ? o->job.weave_spec : "");
    start.travel_speed_mps = o->job.speed_m_s;
    start.force_control = o->job.force_mode != 0;
    start.force_setpoint_N = o->job.force_mode ? o->job.force_N : 0.0;

    /* the network */
    const char *url = o->lcm_url;
    if (!url) {
        char why[256];
        url = WT_LCM_DEFAULT_URL;
        if (private_netns(why, sizeof why) != 0)
            cli_err("run", "no private network namespace (%s): using %s on this machine's network", why, url);
    }

    /* the log: --log FILE, else --out DIR/run.lcmlog */
    char logpath[4096] = "";
    if (o->log_path) snprintf(logpath, sizeof logpath, "%s", o->log_path);
    else if (o->out_dir) {
        if (mkdir(o->out_dir, 0777) != 0 && errno != EEXIST) {
            cli_err("run", "--out %s: %s", o->out_dir, strerror(errno));
            return -1;
        }
        snprintf(logpath, sizeof logpath, "%s/run.lcmlog", o->out_dir);
    }
    wt_lcm_log *log = NULL;
    if (logpath[0]) {
        const int rc = wt_lcm_log_open(&log, logpath);
        if (rc < 0) {
            cli_err("run", "%s: %s", logpath, strerror(-rc));
            return -1;
        }
    }

    static sup_t S;
    memset(&S, 0, sizeof S);
    S.n = r->n;
    wt_lcm_link *l = NULL;
    int rc = wt_lcm_link_open(&l, url,
                              WT_LCM_BIT(WT_LCM_SETPOINT) | WT_LCM_BIT(WT_LCM_JOINT_STATE) |
                                  WT_LCM_BIT(WT_LCM_CTRL_STATUS) | WT_LCM_BIT(WT_LCM_MOTOR_CMD));
    if (rc < 0) {
        cli_err("run", "cannot open LCM on %s: %s", url, strerror(-rc));
        wt_lcm_log_close(log);
        return -1;
    }
    wt_lcm_link_set_rx_hook(l, on_rx, &S);
    /* every cycle must be recorded: let LCM queue ~10 s of each stream
     * while this process is descheduled (the default, 30, is 3 ms) */
    static const wt_lcm_kind rec_kinds[] = { WT_LCM_SETPOINT, WT_LCM_JOINT_STATE, WT_LCM_CTRL_STATUS,
                                             WT_LCM_MOTOR_CMD };
    for (size_t i = 0; i < sizeof rec_kinds / sizeof rec_kinds[0]; ++i) wt_lcm_link_set_queue(l, rec_kinds[i], 100000);
    if (log) wt_lcm_link_set_log(l, log);

    /* the children */
    char rate[32], period[32], dt[32], hbs[32], abort_s[32], tol_s[32], tolr_s[32];
    snprintf(rate, sizeof rate, "%.17g", o->rate_hz);
    const double T = 1.0 / o->rate_hz;
    snprintf(period, sizeof period, "%.17g", T);
    snprintf(dt, sizeof dt, "%.17g", T >= 1e-3 ? 1e-4 : T / 2.0); /* as in process */
    snprintf(hbs, sizeof hbs, "%g", HEARTBEAT_TIMEOUT_S);
    snprintf(abort_s, sizeof abort_s, "%.17g", o->abort_err_m);
    snprintf(tol_s, sizeof tol_s, "%.17g", o->start_tol_m);
    snprintf(tolr_s, sizeof tolr_s, "%.17g", o->start_tol_rad);
    const char *robot_flag = o->robot_is_file ? "--robot-file" : "--robot";
    const char *sim_argv[24], *ctl_argv[32];
    int k = 0;
    sim_argv[k++] = "weldtrack";
    sim_argv[k++] = "sim";
    sim_argv[k++] = robot_flag;
    sim_argv[k++] = o->robot_arg;
    sim_argv[k++] = "--io";
    sim_argv[k++] = "lcm";
    sim_argv[k++] = "--lockstep";
    sim_argv[k++] = "--lcm-url";
    sim_argv[k++] = url;
    sim_argv[k++] = "--period";
    sim_argv[k++] = period;
    sim_argv[k++] = "--dt";
    sim_argv[k++] = dt;
    if (o->job.force_mode) {
        sim_argv[k++] = "--workpiece";
        sim_argv[k++] = start.seam;
    }
    sim_argv[k] = NULL;
    k = 0;
    ctl_argv[k++] = "weldtrack";
    ctl_argv[k++] = "ctrl";
    ctl_argv[k++] = "--hal";
    ctl_argv[k++] = "lcm";
    ctl_argv[k++] = robot_flag;
    ctl_argv[k++] = o->robot_arg;
    ctl_argv[k++] = "--lockstep";
    ctl_argv[k++] = "--lcm-url";
    ctl_argv[k++] = url;
    ctl_argv[k++] = "--rate";
    ctl_argv[k++] = rate;
    ctl_argv[k++] = "--model-ee-mass";
    ctl_argv[k++] = o->model_ee ? "on" : "off";
    ctl_argv[k++] = "--heartbeat-timeout";
    ctl_argv[k++] = hbs;
    if (o->abort_err_m > 0) {
        ctl_argv[k++] = "--abort-error";
        ctl_argv[k++] = abort_s;
    }
    if (o->start_tol_m > 0) {
        ctl_argv[k++] = "--start-tol";
        ctl_argv[k++] = tol_s;
    }
    if (o->start_tol_rad > 0) {
        ctl_argv[k++] = "--start-tol-rad";
        ctl_argv[k++] = tolr_s;
    }
    ctl_argv[k] = NULL;

    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    g_interrupt = 0;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);

    wt_child ch[2];
    memset(ch, 0, sizeof ch);
    wt_child *ctl = &ch[0], *sim = &ch[1]; /* torn down in this order: the controller first */
    int nch = 0;
    int fail = 0;
    if ((rc = wt_child_spawn(sim, "weldtrack sim", NULL, (char *const *)sim_argv, -1, -1)) < 0 ||
        (++nch, rc = wt_child_spawn(ctl, "weldtrack ctrl", NULL, (char *const *)ctl_argv, -1, -1)) < 0) {
        cli_err("run", "cannot start the %s: %s", nch ? "controller" : "simulator", strerror(-rc));
        fail = 1;
    } else {
        nch = 2;
    }

    /* supervise */
    const double total_est = (hj->duration_s > 0 ? hj->duration_s : 4.0 * hj->length_m / o->job.speed_m_s) + 15.0;
    const double t_limit = o->duration_s > 0 ? o->duration_s + 20.0 : total_est + 60.0;
    const double wall0 = wall_s();
    double last_status = wall0, last_enable = -1e9, sim_dead_at = -1;
    int64_t next_hb = 0, start_seq = 0, end_cycle = -1, status_count = 0;
    int started = 0, stop_sent = 0, ended = fail;
    wt_lcm_ctrl_status last;
    memset(&last, 0, sizeof last);
    int last_reason = WT_R_NONE;
    char buf[300];
    while (!ended) {
        if (g_interrupt) {
            sum->status = "interrupted";
            snprintf(sum->reason, sizeof sum->reason, "interrupted by %s", strsignal(g_interrupt));
            cli_err("run", "%s: stopping the controller and the simulator", sum->reason);
            break;
        }
        rc = wt_lcm_link_poll(l, 5000);
        if (rc < 0) {
            cli_err("run", "LCM receive failed: %s", strerror(-rc));
            fail = 1;
            break;
        }
        if (S.oom) {
            cli_err("run", "out of memory recording the run");
            fail = 1;
            break;
        }
        const int64_t now_us = wt_lcm_mono_us();
        const double now = 1e-6 * (double)now_us;
        if (now_us >= next_hb) {
            wt_lcm_heartbeat hb;
            memset(&hb, 0, sizeof hb);
            hb.utime = wt_lcm_wall_us();
            snprintf(hb.sender, sizeof hb.sender, "weldtrack run");
            hb.period_us = HEARTBEAT_US;
            hb.timeout_us = (int32_t)(HEARTBEAT_TIMEOUT_S * 1e6);
            wt_lcm_publish(l, WT_LCM_HEARTBEAT, &hb, NULL);
            next_hb = now_us + HEARTBEAT_US;
        }
        /* children */
        for (int i = 0; i < nch; ++i)
            if (wt_child_reap(&ch[i])) {
                wt_child_describe(&ch[i], buf, sizeof buf);
                cli_err("run", "%s", buf);
                add_fault(sum, buf);
                if (&ch[i] == sim) sim_dead_at = now;
            }
        if (!ctl->alive) {
            sum->status = "fault";
            if (!sum->reason[0]) snprintf(sum->reason, sizeof sum->reason, "%s", sum->faults[sum->nfaults - 1]);
            break;
        }
        if (sim_dead_at >= 0 && now - sim_dead_at > DEAD_SIM_WAIT_S) {
            sum->status = "fault";
            snprintf(sum->reason, sizeof sum->reason, "the simulator died and the controller did not fault within %.0f s",
                     DEAD_SIM_WAIT_S);
            break;
        }
        /* statuses, in order */
        while (S.st_len > 0 && !ended) {
            const wt_lcm_ctrl_status *m = &S.stq[S.st_head];
            S.st_head = (S.st_head + 1) % STQ;
            --S.st_len;
            last = *m;
            ++status_count;
            last_status = now;
            wt_ctl_status st;
            status_from_lcm(m, &st);
            if (m->reason != last_reason) {
                if (m->reason != WT_R_NONE && m->reason != WT_R_REJECTED && m->reason != WT_R_STOP_CMD)
                    add_fault(sum, m->reason_text);
                last_reason = m->reason;
            }
            if (!started && st.state == WT_CTL_DISABLED && S.seen_js && now - last_enable > 0.5) {
                send_cmd(l, WT_LCM_CMD_ENABLE, NULL, NULL);
                last_enable = now;
            } else if (!started && st.state == WT_CTL_READY) {
                if (send_cmd(l, WT_LCM_CMD_START, &start, &start_seq) == 0) started = 1;
            } else if (started == 1 && m->last_cmd_seq >= start_seq) {
                if (st.state == WT_CTL_TRACKING) {
                    started = 2;
                } else if (st.state == WT_CTL_READY &&
                           (st.reason == WT_R_UNREACHABLE || st.reason == WT_R_BAD_JOB || st.reason == WT_R_REJECTED)) {
                    sum->status = "refused";
                    snprintf(sum->reason, sizeof sum->reason, "%s", m->reason_text);
                    cli_err("run", "the controller refused the job: %s", m->reason_text);
                    end_cycle = m->cycles;
                    ended = 1;
                }
            }
            if (ended) break;
            if (started == 2 && st.state == WT_CTL_READY) {
                const int asked = st.reason == WT_R_NONE || st.reason == WT_R_STOP_CMD || st.reason == WT_R_QUICK_STOP_CMD;
                sum->status = !asked ? "aborted" : stop_sent ? "stopped" : "completed";
                end_cycle = m->cycles;
                ended = 1;
            } else if (st.state == WT_CTL_FAULT) {
                sum->status = "fault";
                end_cycle = m->cycles;
                ended = 1;
            } else if (o->duration_s > 0 && !stop_sent && st.t_s > o->duration_s && started == 2) {
                send_cmd(l, WT_LCM_CMD_STOP, NULL, NULL);
                stop_sent = 1;
            } else if (st.t_s > t_limit) {
                sum->status = "timeout";
                snprintf(sum->reason, sizeof sum->reason, "the job did not end within %.0f s of simulated time",
                         t_limit);
                end_cycle = m->cycles;
                ended = 1;
            }
            wt_run_progress(o, &st, wall0, o->duration_s > 0 ? o->duration_s : total_est - 15.0, 0);
        }
        if (ended) break;
        if (status_count == 0 && now - wall0 > FIRST_STATUS_S) {
            sum->status = "fault";
            snprintf(sum->reason, sizeof sum->reason, "no status from the controller within %.0f s", FIRST_STATUS_S);
            cli_err("run", "%s", sum->reason);
            break;
        }
        if (status_count > 0 && now - last_status > SILENCE_S) {
            sum->status = "fault";
            snprintf(sum->reason, sizeof sum->reason, "the controller has been silent for %.0f s", SILENCE_S);
            cli_err("run", "%s", sum->reason);
            break;
        }
    }
    /* the last cycles' messages: up to end_cycle and the state it read */
    if (end_cycle > 0 && !fail) {
        const double t0 = wall_s();
        while (wall_s() - t0 < DRAIN_S && ctl->alive) {
            if (S.max_cycle >= end_cycle) {
                const sp_rec *lastrec = NULL;
                for (size_t i = S.nsp; i-- > 0;)
                    if ((int64_t)S.sp[i].tm.cycle == end_cycle) {
                        lastrec = &S.sp[i];
                        break;
                    }
                if (!lastrec || lastrec->js_seq <= S.js_max_seq) break;
            }
            if (wt_lcm_link_poll(l, 5000) < 0) break;
        }
    }
    wt_ctl_status fin;
    status_from_lcm(&last, &fin);
    wt_run_progress(o, &fin, wall0, total_est, 1);
    sum->wall_s = wall_s() - wall0;
    sum->deadline_misses = (uint64_t)last.deadline_misses;
    if (!sum->reason[0] && last.reason != WT_R_NONE && last.reason != WT_R_STOP_CMD)
        snprintf(sum->reason, sizeof sum->reason, "%s", sum->nfaults ? sum->faults[sum->nfaults - 1] : last.reason_text);

    wt_child_teardown(ch, 2, TEARDOWN_S); /* never-started children are skipped */
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);

    /* the records: every cycle up to the end, with the state it read */
    /* cycles before the plant's first answer have no sample (the
     * controller cycles DISABLED while the simulator starts): not recorded;
     * later ones without a true state follow a lockstep timeout */
    size_t no_truth = 0, before_plant = 0;
    for (size_t i = 0; i < S.nsp && !fail; ++i) {
        const sp_rec *p = &S.sp[i];
        if (end_cycle > 0 && (int64_t)p->tm.cycle > end_cycle) continue;
        const truth_t *t =
            p->js_seq >= 1 && (size_t)(p->js_seq - 1) < S.capjs ? &S.js[p->js_seq - 1] : NULL;
        if (!t || !t->have) {
            if (L->n == 0) ++before_plant;
            else ++no_truth;
            continue;
        }
        wt_run_rec rec;
        memset(&rec, 0, sizeof rec);
        rec.tm = p->tm;
        wt_run_truth_from_q(r, t->q, t->qd, &rec);
        rec.force_true_N = t->fN;
        wt_run_rec_errors(r, &rec);
        if (wt_run_log_push(L, &rec)) {
            cli_err("run", "out of memory recording the run");
            fail = 1;
        }
    }
    /* the transport's own numbers */
    wt_lcm_rx_stats rs_sp, rs_js, rs_st;
    wt_lcm_rx_stats_get(l, WT_LCM_SETPOINT, &rs_sp);
    wt_lcm_rx_stats_get(l, WT_LCM_JOINT_STATE, &rs_js);
    wt_lcm_rx_stats_get(l, WT_LCM_CTRL_STATUS, &rs_st);
    if (!o->quiet)
        fprintf(stderr,
                "weldtrack run: lcm %s: %zu cycles recorded (%zu before the plant's first answer, %zu without a true "
                "state after it); controller: %lld lockstep "
                "timeouts, %lld joint states lost, %lld stale; supervisor rx: setpoint lost %llu / out of order "
                "%llu, joint_state lost %llu / %llu, status lost %llu / %llu, %llu statuses dropped; %.0f exchanges/s\n",
                url, L->n, before_plant, no_truth, (long long)last.lockstep_timeouts, (long long)last.joint_state_lost,
                (long long)last.joint_state_stale, (unsigned long long)rs_sp.lost,
                (unsigned long long)rs_sp.out_of_order, (unsigned long long)rs_js.lost,
                (unsigned long long)rs_js.out_of_order, (unsigned long long)rs_st.lost,
                (unsigned long long)rs_st.out_of_order, (unsigned long long)S.st_dropped,
                sum->wall_s > 0 ? (double)last.cycles / sum->wall_s : 0.0);
    wt_lcm_link_close(l);
    int lrc = wt_lcm_log_close(log);
    if (lrc < 0) cli_err("run", "%s: %s", logpath, strerror(-lrc));
    if (lrc == 0 && log && o->log_path && o->out_dir) {
        char path[4096];
        if (mkdir(o->out_dir, 0777) != 0 && errno != EEXIST) lrc = -errno;
        snprintf(path, sizeof path, "%s/run.lcmlog", o->out_dir);
        if (lrc == 0) lrc = copy_file(o->log_path, path);
        if (lrc < 0) cli_err("run", "%s: %s", path, strerror(-lrc));
    }
    free(S.sp);
    free(S.js);
    S.sp = NULL;
    S.js = NULL;
    if (fail) return -1;
    if (!sum->status) sum->status = "fault";
    return lrc < 0 ? -1 : 0;
}
