/* tr_can.c — the CAN transport (transport.h): the controller
 * (`weldtrack ctrl --hal can`) and the simulated drives (`weldtrack sim
 * --io can`) as two processes on a (virtual) CAN bus, this process the
 * supervisor on the same bus (docs/can.md, "The HIL run").
 *
 * The supervisor's frames: SupCmd every 10 ms of wall time (level-held: the
 * heartbeat the controller's watchdog expects; a new CommandSeq is a new
 * command). It reads the controller's Heartbeat (state, CommandAck,
 * progress: a status for the supervisor every 10 ms) and Fault frames (the
 * reasons, in the in-process run's words), and counts its VoltageCmd frames
 * (one per control cycle: the controller's clock, as the bus shows it).
 *
 * The summary needs what the bus does not carry: the controller's per-cycle
 * telemetry (its --record file) and the simulator's true state (its
 * --truth-out file), merged by wall time at the end: each control cycle gets
 * the last truth record sent before the cycle started (in lockstep exactly
 * the sample the cycle used). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "child.h"
#include "cli.h"
#include "runrec.h"
#include "stopsig.h"
#include "transport.h"
#include "wt_can_db.h"
#include "wt_canjob.h"
#include "wt_canmsg.h"
#include "wt_clock.h"
#include "wt_reason.h"
#include "wt_socketcan.h"

#define SUP_PERIOD_S 0.010     /* SupCmd cycle (the DBC) */
#define HB_TIMEOUT_S "2.0"     /* the controller's heartbeat watchdog on our SupCmd, wall time */
#define STARTUP_S 120.0        /* the simulator must be up within this (a TCG VM is slow) */
#define KILL_WAIT_S 3.0
#define FAULT_DRAIN_S 0.1      /* after the end: the last Fault frames (at least 10 ms apart) */

enum { RX_HEARTBEAT = 0, RX_FAULT, RX_VOLT, RX_JOBACK, RX_COUNT };
static const char *const rx_names[RX_COUNT] = { "heartbeat", "fault", "voltage", "joback" }; /* bus.txt keys */
#define JOB_SLOT 0             /* the controller's job slot the run's job goes to */
#define JOB_STALL_S 30.0       /* a job transfer without progress for this long: the run fails */

/* The run's files, in dir. */
enum { F_REC = 0, F_CSTATS, F_CLOG, F_TRUTH, F_SSTATS, F_SLOG, F_BUS, F_COUNT };
static const char *const file_names[F_COUNT] = { "ctrl.rec", "ctrl.stats", "ctrl.log", "sim.truth",
                                                 "sim.stats", "sim.log",    "bus.txt" };

/* wt_sup_cmd -> SupCmd.Command */
static const uint8_t cmd_code[] = { WT_CANCMD_ENABLE, WT_CANCMD_START, WT_CANCMD_STOP, WT_CANCMD_QUICK_STOP };

typedef struct {
    wt_sup *sup;
    const wt_robot *r;
    double T;
    wt_canbus bus;
    char ifname[64];
    wt_socketcan sock;
    int sock_open;
    char dir[4096];
    int keep;
    char path[F_COUNT][4200];
    wt_child ch[2];             /* [0] the controller, [1] the simulator: teardown order */
    int trouble;                /* a child died or the start failed: show their logs */
    /* the supervisor's frames */
    wt_e2e_tx tx;
    wt_canmsg_supcmd cmd;       /* held */
    double next_sup;
    wt_seqmap sent;             /* CommandSeq <-> the supervisor's */
    /* what the controller said */
    uint64_t volt;              /* VoltageCmd frames: control cycles */
    wt_sup_status st;
    int have_hb;
    double wall0;               /* open, wall s */
    /* the job, sent over the bus before START (wt_canjob.h) */
    wt_canjob_tx job;
    wt_e2e_tx tx_job;
    int job_taught;             /* the controller's JobData receiver has seen a frame (E2E) */
    size_t job_len;
    uint16_t job_acked;         /* progress seen, for the stall timeout */
    double job_progress_wall;
    /* --log FILE: every frame on the bus, candump -L lines */
    wt_socketcan mon;
    FILE *log;
    uint64_t log_frames;
    /* tests: --can-inject job-drop=K (segment K lost once), job-flip=B (a bit of message byte B
     * flipped before the frame is protected: E2E-valid, the job's CRC-32 must catch it) */
    int drop_seg, flip_byte;
    uint8_t jobmsg[WT_JOBMSG_MAX];
} can_t;

/* ------------------------------------------------------------------ Fault frames */

static int link_fault(const wt_canmsg_fault *m)
{
    const unsigned reason = m->detail & 0xFFu;
    return m->code == WT_CANFAULT_PROTOCOL || reason == 0 || reason >= WT_R_COUNT;
}

/* A Fault frame in the in-process run's words. */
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
    if (link_fault(m)) { /* a link fault of the back end (bus-off, ...): TEC, REC */
        snprintf(buf, len, "CAN %s (TEC %u, REC %u)", wt_canmsg_fault_code_str(m->code, cb), (m->detail >> 16) & 0xFFu,
                 (m->detail >> 8) & 0xFFu);
        return;
    }
    const wt_ctl_reason reason = (wt_ctl_reason)(m->detail & 0xFFu);
    const int16_t raw = (int16_t)(uint16_t)((m->detail >> 8) & 0xFFFFu);
    double v = raw;
    switch (reason) {
    case WT_R_TRACKING_ERROR: case WT_R_NOT_SETTLED: case WT_R_UNREACHABLE: v = raw * 1e-6; break;
    case WT_R_SENSOR_TIMEOUT: case WT_R_HEARTBEAT_TIMEOUT: case WT_R_JOINT_LIMIT: case WT_R_VELOCITY_LIMIT: v = raw * 1e-3; break;
    case WT_R_HAL: v = -raw; break;
    default: break;
    }
    wt_reason_text(reason, m->joint < 15 ? m->joint : -1, v, buf, len);
}

/* 1 if the frame changed the controller's reason. */
static int on_fault(can_t *t, const wt_can_frame *f)
{
    wt_canmsg_fault m;
    if (wt_canmsg_fault_decode(f, &m) != 0 || m.code == WT_CANFAULT_NONE) return 0;
    char txt[200];
    fault_text(&m, txt, sizeof txt);
    if (link_fault(&m)) {
        wt_sup_note_fault(t->sup, txt);
        return 0;
    }
    t->st.reason = (wt_ctl_reason)(m.detail & 0xFFu);
    snprintf(t->st.reason_text, sizeof t->st.reason_text, "%s", txt);
    return 1;
}

/* ------------------------------------------------------------------ open */

static int open_bus(can_t *t, const wt_run_opts *o)
{
    const int n = t->r->n;
    if (wt_canbus_for(n, &t->bus) < 0) {
        wt_sup_error(t->sup, "--transport can: %s has %d joints; the CAN protocol carries 1..6", wt_sup_robot(t->sup)->name, n);
        return -1;
    }
    const char *ifname = o->can_if ? o->can_if : getenv(t->bus.fd ? "WT_CANFD_IF" : "WT_CAN_IF");
    snprintf(t->ifname, sizeof t->ifname, "%s", ifname ? ifname : t->bus.fd ? "vcan1" : "vcan0");
    const wt_socketcan_rx_cfg rx[RX_COUNT] = { wt_canmsg_rx(WT_CAN_DB_HEARTBEAT), wt_canmsg_rx(WT_CAN_DB_FAULT),
                                               wt_canmsg_rx(t->bus.volt_msg), wt_canmsg_rx(WT_CAN_DB_JOB_ACK) };
    const int rc = wt_socketcan_open(&t->sock, t->ifname, t->bus.fd, rx, RX_COUNT);
    if (rc < 0) {
        wt_sup_error(t->sup, "--transport can: %s: %s%s", t->ifname,
                     rc == -ENODEV ? "no such interface" : rc == -EAFNOSUPPORT ? "this kernel has no CAN sockets" :
                     rc == -EOPNOTSUPP ? "not a CAN FD interface (MTU 72), which this robot needs" : strerror(-rc),
                     rc == -ENODEV || rc == -EAFNOSUPPORT ? " (the bus must exist: run under scripts/vcan-run.sh, or "
                                                            "`ip link add dev vcan0 type vcan` where the kernel has vcan)" : "");
        return -1;
    }
    t->sock_open = 1;
    return 0;
}

/* The supervisor's own injections: job-drop=K, job-flip=B. */
static int job_injections(can_t *t, const wt_run_opts *o)
{
    t->drop_seg = t->flip_byte = -1;
    for (int i = 0; i < o->n_can_inject; ++i) {
        const char *v = o->can_inject[i];
        long x;
        int *dst = !strncmp(v, "job-drop=", 9) ? &t->drop_seg : !strncmp(v, "job-flip=", 9) ? &t->flip_byte : NULL;
        if (!strncmp(v, "job-", 4) && (!dst || cli_parse_int(v + 9, 0, 65535, &x))) {
            wt_sup_error(t->sup, "--can-inject %s: expected job-drop=SEGMENT or job-flip=BYTE", v);
            return -1;
        }
        if (dst) *dst = (int)x;
    }
    if (t->flip_byte >= (int)t->job_len) {
        wt_sup_error(t->sup, "--can-inject job-flip=%d: the job has %zu bytes", t->flip_byte, t->job_len);
        return -1;
    }
    return 0;
}

/* --log FILE: a monitor socket and the file (checked writable before). */
static int open_log(can_t *t, const wt_run_opts *o)
{
    if (!o->log_path) return 0;
    const int rc = wt_socketcan_open_monitor(&t->mon, t->ifname, t->bus.fd);
    if (rc < 0) {
        wt_sup_error(t->sup, "--log: cannot listen on %s: %s", t->ifname, strerror(-rc));
        return -1;
    }
    if (!(t->log = fopen(o->log_path, "w"))) {
        wt_sup_error(t->sup, "--log %s: %s", o->log_path, strerror(errno));
        return -1;
    }
    return 0;
}

/* Every frame the monitor has seen, as candump -L lines: "(s.us) IF ID#DATA",
 * CAN FD "(s.us) IF ID##FDATA" (F: the flags nibble, 1 = bit-rate switch). */
static void log_frames(can_t *t)
{
    if (!t->log) return;
    wt_can_frame f;
    for (int k = 0; k < 100000 && wt_socketcan_recv_raw(&t->mon, &f, 0) == 0; ++k) { /* all there is */
        const int64_t us = wt_wall_us();
        fprintf(t->log, "(%lld.%06lld) %s %03X#", (long long)(us / 1000000), (long long)(us % 1000000), t->ifname,
                (unsigned)f.id);
        if (f.flags & WT_CAN_FLAG_FD) fprintf(t->log, "#%X", (f.flags & WT_CAN_FLAG_BRS) ? 1u : 0u);
        for (int i = 0; i < f.len; ++i) fprintf(t->log, "%02X", f.data[i]);
        fputc('\n', t->log);
        ++t->log_frames;
    }
}

static int open_dir(can_t *t, const wt_run_opts *o)
{
    t->keep = o->can_dir != NULL;
    if (t->keep) {
        snprintf(t->dir, sizeof t->dir, "%s", o->can_dir);
        if (mkdir(t->dir, 0777) != 0 && errno != EEXIST) {
            wt_sup_error(t->sup, "--can-dir %s: %s", t->dir, strerror(errno));
            return -1;
        }
    } else {
        const char *tmp = getenv("TMPDIR");
        snprintf(t->dir, sizeof t->dir, "%s/weldtrack-can.XXXXXX", tmp && tmp[0] ? tmp : "/tmp");
        if (!mkdtemp(t->dir)) {
            wt_sup_error(t->sup, "--transport can: mkdtemp %s: %s", t->dir, strerror(errno));
            t->dir[0] = '\0';
            return -1;
        }
    }
    for (int i = 0; i < F_COUNT; ++i) snprintf(t->path[i], sizeof t->path[i], "%s/%s", t->dir, file_names[i]);
    unlink(t->path[F_CSTATS]);
    unlink(t->path[F_SSTATS]);
    return 0;
}

/* The two command lines; their numbers live in bufs (8 x 32 bytes). */
static void child_argv(can_t *t, const wt_run_opts *o, const char *exe, const char **sv, const char **cv, char bufs[][32])
{
    const char *robot_opt = o->robot_is_file ? "--robot-file" : "--robot";
    const char *robot_val = o->robot_arg ? o->robot_arg : wt_sup_robot(t->sup)->name;
    const char *clock_opt = o->realtime ? "--realtime" : "--lockstep";
    snprintf(bufs[0], 32, "%.9g", t->T);
    snprintf(bufs[1], 32, "%.9g", t->T >= 1e-3 ? 1e-4 : t->T / 2);
    snprintf(bufs[2], 32, "%.9g", o->rate_hz);
    snprintf(bufs[3], 32, "%.9g", o->job.speed_m_s);
    snprintf(bufs[4], 32, "%.9g", o->abort_err_m);
    snprintf(bufs[5], 32, "%.9g", o->start_tol_m);
    snprintf(bufs[6], 32, "%.9g", o->start_tol_rad);
    int k = 0;
    const char *s0[] = { exe, "sim", robot_opt, robot_val, "--io", "can", "--can-if", t->ifname, clock_opt,
                         "--period", bufs[0], "--dt", bufs[1], "--truth-out", t->path[F_TRUTH], "--stats", t->path[F_SSTATS] };
    for (size_t i = 0; i < sizeof s0 / sizeof s0[0]; ++i) sv[k++] = s0[i];
    for (int i = 0; i < o->n_can_inject; ++i) /* the supervisor's own (job-...) stay here */
        if (strncmp(o->can_inject[i], "job-", 4)) { sv[k++] = "--inject"; sv[k++] = o->can_inject[i]; }
    if (o->job.force_mode) { sv[k++] = "--workpiece"; sv[k++] = wt_sup_job(t->sup)->spec_text; } /* the edge */
    sv[k] = NULL;
    k = 0;
    const char *c0[] = { exe, "ctrl", "--hal", "can", robot_opt, robot_val, "--can-if", t->ifname, clock_opt,
                         "--rate", bufs[2], "--heartbeat-timeout", HB_TIMEOUT_S, "--record", t->path[F_REC], "--stats", t->path[F_CSTATS], "--verbose" };
    for (size_t i = 0; i < sizeof c0 / sizeof c0[0]; ++i) cv[k++] = c0[i];
    if (!o->model_ee) { cv[k++] = "--model-ee-mass"; cv[k++] = "off"; }
    /* lockstep: the plant waits for the controller, so an overrun costs no
     * control quality; overruns are counted (deadline_misses) but latch
     * FAULT only in real time */
    if (!o->realtime) { cv[k++] = "--deadline-n"; cv[k++] = "65535"; }
    if (o->abort_err_m > 0) { cv[k++] = "--abort-error"; cv[k++] = bufs[4]; }
    if (o->start_tol_m > 0) { cv[k++] = "--start-tol"; cv[k++] = bufs[5]; }
    if (o->start_tol_rad > 0) { cv[k++] = "--start-tol-rad"; cv[k++] = bufs[6]; }
    cv[k] = NULL;
}

/* Wait for the simulator's "ready" line on fd. 0, or -1 (the reason said). */
static int wait_ready(can_t *t, int fd)
{
    char line[512];
    size_t got = 0;
    const double t0 = wt_mono_s();
    while (!wt_stopsig() && wt_mono_s() - t0 < STARTUP_S) {
        struct pollfd pp = { fd, POLLIN, 0 };
        if (poll(&pp, 1, 100) > 0) {
            const ssize_t m = read(fd, line + got, sizeof line - 1 - got);
            if (m <= 0) break; /* EOF: the simulator died */
            got += (size_t)m;
            line[got] = '\0';
            if (strstr(line, "ready")) return 0;
            if (got >= sizeof line - 1) got = 0;
        }
        if (wt_child_reap(&t->ch[1])) break;
    }
    t->trouble = 1;
    if (!t->ch[1].alive && t->ch[1].pid > 0) {
        char why[300];
        wt_child_describe(&t->ch[1], why, sizeof why);
        wt_sup_error(t->sup, "--transport can: %s", why);
    } else {
        wt_sup_error(t->sup, "--transport can: %s", wt_stopsig() ? "interrupted" : "the simulator did not come up within 120 s");
    }
    return -1;
}

static int spawn(can_t *t, const wt_run_opts *o)
{
    char exe[4096];
    const ssize_t el = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (el <= 0) {
        wt_sup_error(t->sup, "--transport can: cannot find this program (/proc/self/exe): %s", strerror(errno));
        return -1;
    }
    exe[el] = '\0';
    const char *sv[32], *cv[48];
    char bufs[8][32];
    child_argv(t, o, exe, sv, cv, bufs);
    int pfd[2] = { -1, -1 }, rc = -1;
    const int slog = open(t->path[F_SLOG], O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    const int clog = open(t->path[F_CLOG], O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (slog < 0 || clog < 0 || pipe(pfd) != 0) {
        wt_sup_error(t->sup, "--transport can: cannot create the run's files in %.400s: %s", t->dir, strerror(errno));
    } else if ((rc = wt_child_spawn(&t->ch[1], "weldtrack sim", sv[0], (char *const *)sv, pfd[1], slog)) < 0) {
        wt_sup_error(t->sup, "--transport can: cannot start the simulator: %s", strerror(-rc));
    } else {
        close(pfd[1]);
        pfd[1] = -1;
        rc = wait_ready(t, pfd[0]);
        if (rc == 0 && (rc = wt_child_spawn(&t->ch[0], "weldtrack ctrl", cv[0], (char *const *)cv, clog, clog)) < 0)
            wt_sup_error(t->sup, "--transport can: cannot start the controller: %s", strerror(-rc));
    }
    for (int i = 0; i < 2; ++i)
        if (pfd[i] >= 0) close(pfd[i]);
    if (slog >= 0) close(slog);
    if (clog >= 0) close(clog);
    return rc < 0 ? -1 : 0;
}

static int can_open(wt_sup *s, void **out)
{
    can_t *t = calloc(1, sizeof *t);
    if (!t) { wt_sup_error(s, "out of memory"); return -1; }
    *out = t;
    t->sup = s;
    t->wall0 = wt_mono_s();
    t->sock.fd = -1;
    t->r = &wt_sup_robot(s)->robot;
    const wt_run_opts *o = wt_sup_opts(s);
    t->T = 1.0 / o->rate_hz;
    t->cmd.speed_m_s = (float)o->job.speed_m_s;
    wt_e2e_tx_init(&t->tx);
    char err[256];
    const int n = wt_host_job_encode(wt_sup_job(s), t->jobmsg, sizeof t->jobmsg, err, sizeof err);
    if (n < 0) {
        wt_sup_error(s, "--transport can: %s", err);
        return -1;
    }
    t->job_len = (size_t)n;
    t->mon.fd = -1;
    if (job_injections(t, o) || open_bus(t, o) || open_log(t, o) || open_dir(t, o) || spawn(t, o)) return -1;
    t->next_sup = wt_mono_s();
    return 0;
}

/* ------------------------------------------------------------------ poll, send */

static wt_ctl_state_id ctl_state(uint8_t s)
{
    switch (s) {
    case WT_CANSTATE_READY: return WT_CTL_READY;
    case WT_CANSTATE_RUNNING: return WT_CTL_TRACKING;
    case WT_CANSTATE_STOPPING: return WT_CTL_STOPPING;
    case WT_CANSTATE_QUICK_STOP: return WT_CTL_QUICK_STOP;
    case WT_CANSTATE_FAULT: return WT_CTL_FAULT;
    default: return WT_CTL_DISABLED; /* BOOT, DISABLED */
    }
}

static void on_heartbeat(can_t *t, const wt_canmsg_heartbeat *hb)
{
    wt_sup_status *st = &t->st;
    st->state = ctl_state(hb->state);
    st->phase = st->state == WT_CTL_TRACKING ? WT_PH_WELD : WT_PH_IDLE; /* the bus does not carry the phase */
    st->length_m = wt_sup_job(t->sup)->length_m;
    st->s_m = 0.01 * hb->progress_pct * st->length_m;
    st->can_enable = 1;
    st->ack = wt_seqmap_ours(&t->sent, hb->ack, st->ack);
    t->have_hb = 1;
}

static void send_supcmd(can_t *t)
{
    const double now = wt_mono_s();
    if (now < t->next_sup) return;
    wt_can_frame f;
    if (wt_canmsg_supcmd_encode(&t->bus, &t->cmd, &t->tx, &f) >= 0) wt_socketcan_send(&t->sock, &f);
    t->next_sup += SUP_PERIOD_S;
    if (t->next_sup < now) t->next_sup = now + SUP_PERIOD_S;
}

static void reap(can_t *t)
{
    for (int i = 0; i < 2; ++i)
        if (wt_child_reap(&t->ch[i])) {
            char buf[300];
            wt_child_describe(&t->ch[i], buf, sizeof buf);
            t->trouble = 1;
            wt_sup_lost(t->sup, i == 0 ? WT_SUP_CONTROLLER : WT_SUP_PLANT, buf);
        }
}

/* The job: started once the controller speaks, a segment when one is due;
 * a refusal ends the run, a stall fails it. */
static void job_transfer(can_t *t)
{
    const uint64_t now = wt_mono_ns();
    if (!t->job.started) {
        if (!t->have_hb) return;
        wt_canjob_tx_start(&t->job, t->jobmsg, t->job_len, JOB_SLOT, (unsigned)wt_canmsg_jobdata_payload(&t->bus), now);
        t->job_progress_wall = wt_mono_s();
    }
    if (t->job.done) return;
    wt_canmsg_jobdata seg;
    wt_can_frame f;
    if (wt_canjob_tx_poll(&t->job, now, &seg)) {
        const unsigned pl = t->job.payload;
        if (t->flip_byte >= 0 && (unsigned)t->flip_byte / pl == seg.segment) seg.data[(unsigned)t->flip_byte % pl] ^= 0x10;
        if (t->drop_seg == seg.segment) {
            t->drop_seg = -1; /* lost once: the transfer must resume */
            wt_sup_say(t->sup, "can: --can-inject: segment %u of the job not sent", seg.segment);
        } else if (wt_canmsg_jobdata_encode(&t->bus, &seg, &t->tx_job, &f) == 0) {
            /* the receiver's first JobData frame only teaches it the E2E sequence
             * (firmware/wt_e2e.h: INITIAL is not used): segment 0 goes out twice
             * the first time, so the first pass is not lost to a go-back */
            if (!t->job_taught) {
                wt_socketcan_send(&t->sock, &f);
                t->job_taught = wt_canmsg_jobdata_encode(&t->bus, &seg, &t->tx_job, &f) == 0;
            }
            wt_socketcan_send(&t->sock, &f);
        }
    }
    if (t->job.acked != t->job_acked) {
        t->job_acked = t->job.acked;
        t->job_progress_wall = wt_mono_s();
    } else if (wt_mono_s() - t->job_progress_wall > JOB_STALL_S) {
        wt_sup_error(t->sup, "--transport can: the job transfer made no progress for %.0f s (segment %u of %u)",
                     JOB_STALL_S, t->job.acked, t->job.nseg);
    }
}

static void on_joback(can_t *t, const wt_can_frame *f)
{
    wt_canmsg_joback a;
    if (wt_canmsg_joback_decode(f, &a) != 0) return;
    const int was = t->job.done;
    wt_canjob_tx_ack(&t->job, &a, wt_mono_ns());
    if (was || !t->job.done) return;
    if (t->job.status == WT_CANJOB_READY) {
        wt_sup_say(t->sup, "can: the job (%zu bytes) is in the controller's slot %d: %u segments, %u resent", t->job_len,
                   JOB_SLOT, t->job.sent, t->job.resent);
        return;
    }
    wt_sup_refused(t->sup, "the controller refused the job sent over the bus: %s (see its log: --can-dir)",
                   wt_canjob_status_str(t->job.status));
}

static int can_poll(void *vt, wt_sup_status *st)
{
    can_t *t = vt;
    send_supcmd(t);
    job_transfer(t);
    log_frames(t);
    const int ms = (int)ceil((t->next_sup - wt_mono_s()) * 1e3);
    wt_can_frame f;
    wt_e2e_result res;
    const int i = wt_socketcan_recv(&t->sock, &f, &res, ms < 0 ? 0 : ms);
    int fresh = 0;
    if (i == RX_VOLT) {
        ++t->volt;
    } else if (i == RX_HEARTBEAT && wt_e2e_usable(res)) {
        wt_canmsg_heartbeat hb;
        if (wt_canmsg_heartbeat_decode(&f, &hb) == 0) {
            on_heartbeat(t, &hb);
            fresh = 1;
        }
    } else if (i == RX_FAULT && wt_e2e_usable(res)) {
        fresh = on_fault(t, &f) && t->have_hb;
    } else if (i == RX_JOBACK && wt_e2e_usable(res)) {
        on_joback(t, &f);
    } else if (i < 0 && i != -EAGAIN) {
        wt_sup_error(t->sup, "the supervisor's socket failed: %s", strerror(-i));
        return -1;
    }
    reap(t);
    t->st.t_s = (double)t->volt * t->T; /* one VoltageCmd per control cycle */
    *st = t->st;
    return fresh;
}

static int can_send(void *vt, wt_sup_cmd cmd, uint32_t seq)
{
    can_t *t = vt;
    if (cmd == WT_SUP_START && !(t->job.done && t->job.status == WT_CANJOB_READY)) return -1; /* not yet there */
    t->cmd.command = cmd_code[cmd];
    t->cmd.job_id = JOB_SLOT;
    ++t->cmd.seq;
    wt_seqmap_add(&t->sent, t->cmd.seq, seq);
    if (cmd == WT_SUP_START) { /* the reason the controller gives START is fresh */
        t->st.reason = WT_R_NONE;
        t->st.reason_text[0] = '\0';
    }
    t->next_sup = wt_mono_s(); /* at once */
    return 0;
}

/* ------------------------------------------------------------------ finish */

static void drain_faults(can_t *t)
{
    for (const double t1 = wt_mono_s(); wt_mono_s() - t1 < FAULT_DRAIN_S;) {
        wt_can_frame f;
        wt_e2e_result res;
        if (wt_socketcan_recv(&t->sock, &f, &res, 10) == RX_FAULT && wt_e2e_usable(res) && on_fault(t, &f) &&
            wt_reason_notable(t->st.reason))
            wt_sup_note_fault(t->sup, t->st.reason_text);
    }
}

static void show_log(const char *path, const char *who)
{
    FILE *f = fopen(path, "r");
    if (!f) return;
    char line[512];
    for (int k = 0; k < 40 && fgets(line, sizeof line, f); ++k) fprintf(stderr, "  %s: %s", who, line);
    fclose(f);
}

typedef struct {
    size_t ncr, ntr, mismatched;
    double fault_t;
} merge_t;

/* The record and the truth, merged into the run's log. */
static int merge(can_t *t, merge_t *m)
{
    wt_ctlrec_hdr chh;
    wt_truth_hdr th;
    wt_ctlrec *cr = NULL;
    wt_truth_rec *tr = NULL;
    const int e1 = wt_ctlrec_load(t->path[F_REC], &chh, &cr, &m->ncr), e2 = wt_truth_load(t->path[F_TRUTH], &th, &tr, &m->ntr);
    int rc = 0;
    if (e1 < 0 || e2 < 0 || m->ntr == 0) {
        cli_err("run", "--transport can: cannot read %s: %s", e1 < 0 ? t->path[F_REC] : t->path[F_TRUTH],
                e1 < 0 ? strerror(-e1) : e2 < 0 ? strerror(-e2) : "empty");
        rc = -1;
    }
    m->fault_t = -1;
    for (size_t a = 0, b = 0; rc == 0 && a < m->ncr; ++a) {
        while (b + 1 < m->ntr && tr[b + 1].mono_ns < cr[a].mono_ns) ++b;
        wt_run_rec rec;
        wt_run_rec_make(t->r, &cr[a].tm, tr[b].q, tr[b].qd, tr[b].normal_force_N, &rec);
        if (fabs(tr[b].t_s - (double)rec.tm.t_s) > 0.5 * t->T) ++m->mismatched;
        if (m->fault_t < 0 && rec.tm.state == WT_CTL_FAULT) m->fault_t = rec.tm.t_s;
        if (wt_sup_record(t->sup, &rec) < 0) rc = -1;
    }
    free(cr);
    free(tr);
    return rc;
}

/* bus.txt: the bus as the supervisor saw it, and the numbers the HIL test checks. */
static void bus_report(can_t *t, const merge_t *m, const wt_kv *cs, const wt_kv *ss)
{
    FILE *f = fopen(t->path[F_BUS], "w");
    if (!f) return;
    const wt_run_opts *o = wt_sup_opts(t->sup);
    uint64_t sup_err = 0;
    for (int i = 0; i < RX_COUNT; ++i) {
        const wt_e2e_rx *x = wt_socketcan_rx_state(&t->sock, i);
        for (int q = 0; q < WT_E2E_RESULT_COUNT; ++q)
            fprintf(f, "sup_e2e_%s_%s %u\n", rx_names[i], wt_e2e_result_str((wt_e2e_result)q), x->count[q]);
        sup_err += (uint64_t)x->count[WT_E2E_REPEATED] + x->count[WT_E2E_WRONG_SEQUENCE] + x->count[WT_E2E_WRONG_CRC] +
                   x->count[WT_E2E_WRONG_LENGTH];
    }
    const double ce = wt_kv_num(cs, "e2e_frame_errors", 0), se = wt_kv_num(ss, "e2e_frame_errors", 0);
    fprintf(f, "sup_e2e_frame_errors %llu\nctrl_e2e_frame_errors %.0f\nsim_e2e_frame_errors %.0f\n",
            (unsigned long long)sup_err, ce, se);
    fprintf(f, "e2e_frame_errors_total %.0f\n", (double)sup_err + ce + se);
    fprintf(f, "mode %s\ninterface %s\nfd %d\ncycles %zu\ntruth_records %zu\npairing_mismatches %zu\n",
            o->realtime ? "realtime" : "lockstep", t->ifname, t->bus.fd, m->ncr, m->ntr, m->mismatched);
    fprintf(f, "ctrl_overruns %.0f\nctrl_rt_missed_periods %.0f\nsim_rt_missed_periods %.0f\n", wt_kv_num(cs, "overruns", 0),
            wt_kv_num(cs, "rt_missed_periods", 0), wt_kv_num(ss, "rt_missed_periods", 0));
    fprintf(f, "sim_step_us_p50 %s\nsim_step_us_p99 %s\nsim_step_us_max %s\n", wt_kv_str(ss, "step_us_p50"),
            wt_kv_str(ss, "step_us_p99"), wt_kv_str(ss, "step_us_max"));
    fprintf(f, "job_bytes %zu\njob_segments %u\njob_sent %u\njob_resent %u\njob_status %s\n", t->job_len, t->job.nseg,
            t->job.sent, t->job.resent, t->job.done ? wt_canjob_status_str(t->job.status) : "none");
    fprintf(f, "fault_t_s %.6f\n", m->fault_t);
    const double t_inj = wt_kv_num(ss, "inject0_t_s", -1);
    fprintf(f, "inject0_t_s %.6f\n", t_inj);
    if (m->fault_t >= 0 && t_inj >= 0) fprintf(f, "reaction_cycles %.0f\n", floor((m->fault_t - t_inj) / t->T + 0.5));
    const double wall_s = wt_mono_s() - t->wall0;
    fprintf(f, "wall_s %.3f\nlockstep_rate_x %.3f\n", wall_s, m->ncr && wall_s > 0 ? (double)m->ncr * t->T / wall_s : 0.0);
    fclose(f);
}

static int can_finish(void *vt)
{
    can_t *t = vt;
    drain_faults(t);
    log_frames(t);
    wt_child_teardown(t->ch, 2, KILL_WAIT_S); /* the controller first: 0 V with brakes, its record and stats */
    if (t->trouble) {
        show_log(t->path[F_CLOG], "ctrl");
        show_log(t->path[F_SLOG], "sim");
    }
    wt_run_summary *sum = wt_sup_summary(t->sup);
    sum->deadline_misses = NAN; /* the bus does not carry it: the processes' statistics below */
    merge_t m;
    memset(&m, 0, sizeof m);
    int rc = merge(t, &m);
    wt_kv cs, ss;
    const int have_cs = wt_kv_load(t->path[F_CSTATS], &cs) == 0, have_ss = wt_kv_load(t->path[F_SSTATS], &ss) == 0;
    if (!have_cs) cli_err("run", "--transport can: the controller wrote no statistics (%s)", t->path[F_CSTATS]);
    if (!have_ss) cli_err("run", "--transport can: the simulator wrote no statistics (%s)", t->path[F_SSTATS]);
    if (have_cs && have_ss) {
        sum->deadline_misses = wt_kv_num(&cs, "overruns", 0) + wt_kv_num(&cs, "rt_missed_periods", 0) +
                               wt_kv_num(&ss, "rt_missed_periods", 0);
        bus_report(t, &m, &cs, &ss);
    } else {
        rc = -1;
    }
    /* a run that already failed keeps its own status; the records are then best effort */
    return t->trouble ? 0 : rc;
}

static void can_close(void *vt)
{
    can_t *t = vt;
    if (!t) return;
    wt_child_teardown(t->ch, 2, KILL_WAIT_S);
    if (t->sock_open) wt_socketcan_close(&t->sock);
    wt_socketcan_close(&t->mon);
    if (t->log) {
        log_frames(t);
        if (fclose(t->log) != 0) cli_err("run", "--log: %s", strerror(errno));
        else wt_sup_say(t->sup, "can: %llu frames logged", (unsigned long long)t->log_frames);
    }
    if (t->dir[0] && !t->keep) {
        for (int i = 0; i < F_COUNT; ++i) unlink(t->path[i]);
        rmdir(t->dir);
    } else if (t->dir[0]) {
        wt_sup_say(t->sup, "the CAN run's files are in %s", t->dir);
    }
    free(t);
}

const wt_transport wt_transport_can = {
    .name = "can",
    .summary = "`weldtrack ctrl --hal can` and `weldtrack sim --io can` on a CAN bus that must exist",
    .first_status_s = STARTUP_S, /* the controller's first Heartbeat after its start ... */
    .silence_s = 5.0,            /* ... and never 5 s without one: the controller is lost */
    .log_live = 1,               /* --log FILE: every frame on the bus, candump -L */
    .open = can_open,
    .poll = can_poll,
    .send = can_send,
    .finish = can_finish,
    .close = can_close,
};
