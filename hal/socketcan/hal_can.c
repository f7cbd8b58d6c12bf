/* hal_can.c — the SocketCAN HAL back end (hal_can.h). */
#include "hal_can.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "wt_clock.h"
#include "wt_hist.h"
#include "wt_jobmsg.h"
#include "wt_can_db.h"
#include "wt_canjob.h"
#include "wt_canmsg.h"
#include "wt_ctl.h"
#include "wt_socketcan.h"

#define HC_QUEUE 16
#define HC_EMCY_Q 8
#define HC_HB_NS 10000000ull    /* Heartbeat cycle, 10 ms (the DBC) */
#define HC_HB_WALL_NS 100000000ull /* ... and at least every 100 ms of wall time */
#define HC_EMCY_GAP_NS 10000000ull /* Fault frames at least 10 ms apart (GenMsgDelayTime) */
#define HC_SUP_BIT 0x80u        /* trip_reported: the SupCmd watchdog */

typedef struct {
    wt_socketcan sock;
    wt_canbus bus;
    char ifname[32];
    int n, lockstep, verbose;
    uint64_t period_ns;
    const char *stats_path;
    /* clocks */
    uint64_t t_ns;            /* lockstep: the control clock */
    uint64_t next_ns;         /* real time: the next period boundary (0: not anchored) */
    /* joints (socket rx entries 1..n; entry 0 is SupCmd) */
    wt_canmsg_joint js[WT_CANMSG_MAX_JOINTS];
    uint8_t fresh[WT_CANMSG_MAX_JOINTS];
    uint64_t rx_mono[WT_CANMSG_MAX_JOINTS];   /* last usable frame, CLOCK_MONOTONIC */
    uint32_t overdue[WT_CANMSG_MAX_JOINTS];   /* NO_DATA counted since then */
    uint64_t ans[WT_CANMSG_MAX_JOINTS];       /* frames received (any result) */
    uint64_t need;                            /* voltage commands sent */
    uint64_t sent_ns;                         /* lockstep: when the last one went out (CLOCK_MONOTONIC) */
    uint64_t slow_ns;                         /* lockstep: the plant's slowest recent answer (decaying max) */
    uint32_t sample_seq;
    int have_sample;
    /* commands */
    hal_command q[HC_QUEUE];
    unsigned qh, ql;
    int have_seq;
    uint8_t last_seq;         /* CommandSeq of the last new SupCmd received */
    uint8_t polled_seq;       /* ... of the last one the controller has taken (queue drained) */
    uint8_t ack, job_id;      /* Heartbeat.CommandAck: polled_seq as of the last status */
    hal_job_source jobs;      /* START's JobId names a slot of it */
    wt_job start;             /* the START command's job (a copy with the commanded speed) */
    /* transmit */
    wt_e2e_tx tx_volt, tx_hb, tx_fault;
    /* status */
    wt_ctl_status st;
    int have_st;
    wt_ctl_reason rep_reason; /* the (reason, state) last reported with a Fault frame */
    wt_ctl_state_id rep_state;
    uint64_t last_hb_ns, last_hb_wall_ns;
    int have_hb, hb_due;
    /* Fault frames */
    wt_canmsg_fault emcy[HC_EMCY_Q];
    unsigned eh, el;
    uint64_t last_emcy_ns;
    int have_emcy_t;
    uint16_t latched_code;    /* the first fault code since the last recovery */
    uint32_t bus_reported;    /* WT_CAN_FAULT_SEVERE bits reported */
    uint8_t trip_reported;    /* bit j: joint j's watchdog trip reported; HC_SUP_BIT: SupCmd's */
    /* statistics */
    uint64_t cycles, samples, gaps, timeouts, rt_missed, emcy_sent, emcy_dropped, tx_errors, hb_sent, cmds;
    uint64_t range_errors;    /* usable frames with a raw value outside the DBC range (not applied) */
    int64_t trip_cycle;       /* cycle of the first E2E watchdog trip, -1 none */
    double fault_t_s;         /* controller time when FAULT was first entered, -1 none */
    uint32_t fault_cycle;
    wt_hist late;             /* real time: wake-up lateness */
    /* the job transfer (socket rx entry 1 + n) */
    int job_rx;               /* its rx index */
    int job_pending;          /* a complete job message waits for its verdict (in wait_period) */
    uint32_t jobs_ready, jobs_refused;
    wt_e2e_tx tx_ack;
    wt_canjob_rx jobrx;       /* last: large (the message buffer) */
} hal_can_ctx;

static uint64_t ctl_now(const hal_can_ctx *c) { return c->lockstep ? c->t_ns : wt_mono_ns(); }

static void push_cmd(hal_can_ctx *c, hal_cmd_kind k, const struct wt_job *job)
{
    if (k == HAL_CMD_HEARTBEAT) /* coalesce: one pending heartbeat is enough */
        for (unsigned i = 0; i < c->ql; ++i)
            if (c->q[(c->qh + i) % HC_QUEUE].kind == HAL_CMD_HEARTBEAT) return;
    if (c->ql == HC_QUEUE) { /* full: drop the oldest heartbeat, else the new command */
        if (k == HAL_CMD_HEARTBEAT) return;
        for (unsigned i = 0; i < c->ql; ++i) {
            const unsigned at = (c->qh + i) % HC_QUEUE;
            if (c->q[at].kind == HAL_CMD_HEARTBEAT) {
                for (unsigned m = i; m + 1 < c->ql; ++m) c->q[(c->qh + m) % HC_QUEUE] = c->q[(c->qh + m + 1) % HC_QUEUE];
                --c->ql;
                break;
            }
        }
        if (c->ql == HC_QUEUE) return;
    }
    hal_command *h = &c->q[(c->qh + c->ql) % HC_QUEUE];
    h->kind = k;
    h->seq = (uint32_t)++c->cmds;
    h->job = job;
    ++c->ql;
}

static void queue_emcy(hal_can_ctx *c, uint16_t code, uint8_t errreg, int joint, uint32_t detail)
{
    if (code != WT_CANFAULT_NONE && c->latched_code == 0) c->latched_code = code;
    if (c->el == HC_EMCY_Q) {
        ++c->emcy_dropped;
        return;
    }
    wt_canmsg_fault *f = &c->emcy[(c->eh + c->el) % HC_EMCY_Q];
    f->joint = (uint8_t)(joint >= 0 && joint < 15 ? joint : 15);
    f->code = code;
    f->error_register = code == WT_CANFAULT_NONE ? 0u : (uint8_t)(errreg | WT_CANERR_GENERIC);
    f->detail = detail & 0xFFFFFFu;
    ++c->el;
}

/* ---------------------------------------------------------------- frames in */

static void e2e_trip_check(hal_can_ctx *c, int rx_idx, int joint)
{
    const wt_e2e_rx *rx = wt_socketcan_rx_state(&c->sock, rx_idx);
    const uint8_t bit = (uint8_t)(joint < 0 ? HC_SUP_BIT : 1u << joint);
    if (!rx || !rx->tripped || (c->trip_reported & bit)) return;
    c->trip_reported |= bit;
    if (c->trip_cycle < 0) c->trip_cycle = (int64_t)c->cycles;
    const uint32_t id = rx_idx == 0 ? wt_can_db_msgs[WT_CAN_DB_SUP_CMD].id : WT_CAN_DB_JOINT_STATE_ID(rx_idx - 1);
    queue_emcy(c, WT_CANFAULT_PROTOCOL, WT_CANERR_COMM, joint, (uint32_t)rx->last | (id << 8));
    if (c->verbose)
        fprintf(stderr, "ctrl --hal can: E2E watchdog of 0x%03X tripped at cycle %llu (last: %s)\n", (unsigned)id,
                (unsigned long long)c->cycles, wt_e2e_result_str(rx->last));
    if (joint < 0) {
        /* the supervisor's commands are lost: quick stop, and re-arm so a CLEAR can get through */
        push_cmd(c, HAL_CMD_QUICK_STOP, NULL);
        wt_socketcan_rx_reset(&c->sock, rx_idx);
        c->trip_reported &= (uint8_t)~HC_SUP_BIT;
    }
}

static void bus_check(hal_can_ctx *c)
{
    wt_can_fault ft;
    if (wt_socketcan_fault(&c->sock, &ft) < 0) return;
    const uint32_t sev = (ft.latched | ft.active) & WT_CAN_FAULT_SEVERE;
    const uint32_t fresh = sev & ~c->bus_reported;
    if (!fresh) return;
    c->bus_reported |= fresh;
    /* Detail: reason NONE (bits 0-7: a link fault, not the controller's), TEC and REC */
    const uint32_t det = ((uint32_t)ft.tx_errors << 16) | ((uint32_t)ft.rx_errors << 8);
    if (fresh & WT_CAN_FAULT_BUS_OFF) queue_emcy(c, WT_CANFAULT_CAN_BUS_OFF, WT_CANERR_COMM, -1, det);
    if (fresh & WT_CAN_FAULT_ERROR_PASSIVE) queue_emcy(c, WT_CANFAULT_CAN_ERROR_PASSIVE, WT_CANERR_COMM, -1, det);
    if (c->verbose)
        fprintf(stderr, "ctrl --hal can: bus fault latched at cycle %llu:%s%s\n", (unsigned long long)c->cycles,
                (fresh & WT_CAN_FAULT_BUS_OFF) ? " bus-off" : "", (fresh & WT_CAN_FAULT_ERROR_PASSIVE) ? " error-passive" : "");
}

static void clear_latches(hal_can_ctx *c)
{
    wt_socketcan_clear_fault(&c->sock);
    for (int i = 0; i <= c->n; ++i) wt_socketcan_rx_reset(&c->sock, i);
    c->bus_reported = 0;
    c->trip_reported = 0;
    for (int j = 0; j < c->n; ++j) {
        c->overdue[j] = 0;
        c->rx_mono[j] = 0;
    }
}

static void on_supcmd(hal_can_ctx *c, const wt_canmsg_supcmd *m)
{
    push_cmd(c, HAL_CMD_HEARTBEAT, NULL);
    if (c->have_seq && m->seq == c->last_seq) return; /* a repeat of the held command */
    c->have_seq = 1;
    c->last_seq = m->seq; /* acknowledged once executed: op_poll, op_status */
    switch (m->command) {
    case WT_CANCMD_NONE: return;
    case WT_CANCMD_ENABLE: push_cmd(c, HAL_CMD_ENABLE, NULL); return;
    case WT_CANCMD_DISABLE: push_cmd(c, HAL_CMD_DISABLE, NULL); return;
    case WT_CANCMD_STOP: push_cmd(c, HAL_CMD_STOP, NULL); return;
    case WT_CANCMD_QUICK_STOP: push_cmd(c, HAL_CMD_QUICK_STOP, NULL); return;
    case WT_CANCMD_CLEAR:
        clear_latches(c);
        push_cmd(c, HAL_CMD_CLEAR_FAULT, NULL);
        return;
    case WT_CANCMD_START:
        c->job_id = m->job_id;
    {
        const struct wt_job *job = c->jobs.get && m->job_id < c->jobs.slots ? c->jobs.get(c->jobs.user, m->job_id) : NULL;
        if (!job || !(m->speed_m_s >= 0.0f) || m->speed_m_s > 2.0f) {
            if (c->verbose)
                fprintf(stderr, "ctrl --hal can: START job %u at %g m/s: %s\n", m->job_id, (double)m->speed_m_s,
                        !job ? "no such job (--job, or a job transfer)" : "speed out of range");
            push_cmd(c, HAL_CMD_START, NULL); /* the controller refuses a START without a job */
            return;
        }
        c->start = *job;
    }
        if (m->speed_m_s > 0.0f) {
            c->start.travel.v_m_s = m->speed_m_s;
            if (c->start.force_mode) c->start.contact.v_pr_m_s = m->speed_m_s;
        }
        push_cmd(c, HAL_CMD_START, &c->start);
        return;
    default: return; /* out of range: decode flagged it, not reached */
    }
}

/* Handle one received frame (rx index i, E2E result r). 1 if it was a joint frame. */
static int on_frame(hal_can_ctx *c, int i, const wt_can_frame *f, wt_e2e_result r)
{
    if (i == c->job_rx) {
        wt_canmsg_jobdata m;
        if (wt_e2e_usable(r) && wt_canmsg_jobdata_decode(&c->bus, f, &m) == 0 &&
            wt_canjob_rx_segment(&c->jobrx, &m, wt_mono_ns()))
            c->job_pending = 1;
        return 0;
    }
    if (i == 0) {
        wt_canmsg_supcmd m;
        if (wt_e2e_usable(r) && wt_canmsg_supcmd_decode(f, &m) == 0) on_supcmd(c, &m);
        else if (wt_e2e_usable(r)) ++c->range_errors;
        e2e_trip_check(c, 0, -1);
        return 0;
    }
    const int j = i - 1;
    ++c->ans[j];
    if (wt_e2e_usable(r)) {
        int jj;
        wt_canmsg_joint m;
        if (wt_canmsg_joint_decode(f, &jj, &m) == 0 && jj == j) {
            c->js[j] = m;
            c->fresh[j] = 1;
            c->rx_mono[j] = wt_mono_ns();
            c->overdue[j] = 0;
        } else {
            ++c->range_errors;
        }
    }
    e2e_trip_check(c, i, j);
    return 1;
}

/* Receive what is there (timeout_ms 0) or wait up to timeout_ms for one
 * frame. Returns the number of joint frames handled, or -errno. */
static int drain(hal_can_ctx *c, int timeout_ms)
{
    int joints = 0;
    for (int k = 0; k < 256; ++k) { /* bounded: at most 256 frames per call */
        wt_can_frame f;
        wt_e2e_result r;
        const int i = wt_socketcan_recv(&c->sock, &f, &r, k == 0 ? timeout_ms : 0);
        if (i == -EAGAIN) break;
        if (i < 0) {
            bus_check(c);
            return i;
        }
        joints += on_frame(c, i, &f, r);
    }
    bus_check(c);
    return joints;
}

static int any_tripped(const hal_can_ctx *c)
{
    for (int j = 0; j < c->n; ++j) {
        const wt_e2e_rx *rx = wt_socketcan_rx_state(&c->sock, j + 1);
        if (rx && rx->tripped) return 1;
    }
    return 0;
}

/* ---------------------------------------------------------------- frames out */

static void send_heartbeat(hal_can_ctx *c, uint64_t now)
{
    wt_canmsg_heartbeat h;
    memset(&h, 0, sizeof h);
    h.state = WT_CANSTATE_BOOT;
    if (c->have_st) {
        h.state = (uint8_t)(c->st.state + 1); /* DISABLED..FAULT = 1..6 */
        h.arc_on = c->st.arc_on;
        h.saturated = c->st.sat_now || c->st.sat_mask;
        if (c->st.length_m > 0.0f) h.progress_pct = 100.0f * c->st.s_m / c->st.length_m;
        if (c->st.state == WT_CTL_FAULT) h.fault_code = c->latched_code;
    }
    h.ack = c->ack;
    h.job_id = c->job_id;
    const wt_e2e_rx *sup = wt_socketcan_rx_state(&c->sock, 0);
    h.comm_lost = any_tripped(c) || (sup && sup->tripped);
    wt_can_frame f;
    if (wt_canmsg_heartbeat_encode(&c->bus, &h, &c->tx_hb, &f) >= 0 && wt_socketcan_send(&c->sock, &f) == 0) ++c->hb_sent;
    else ++c->tx_errors;
    c->last_hb_ns = now;
    c->last_hb_wall_ns = wt_mono_ns();
    c->have_hb = 1;
    c->hb_due = 0;
}

static void tick(hal_can_ctx *c)
{
    const uint64_t now = ctl_now(c);
    const uint64_t wall = wt_mono_ns();
    /* every 10 ms of the control clock, and in lockstep at least every 100 ms
     * of wall time (a slow plant must not make the controller look lost) */
    if (c->hb_due || !c->have_hb || now - c->last_hb_ns >= HC_HB_NS || wall - c->last_hb_wall_ns >= HC_HB_WALL_NS)
        send_heartbeat(c, now);
    wt_canmsg_joback ack;
    if (wt_canjob_rx_ack(&c->jobrx, wall, &ack)) {
        wt_can_frame f;
        if (wt_canmsg_joback_encode(&c->bus, &ack, &c->tx_ack, &f) < 0 || wt_socketcan_send(&c->sock, &f) < 0) ++c->tx_errors;
    }
    /* the Fault frames' minimum gap is a bus-load bound: wall time */
    if (c->el && (!c->have_emcy_t || wall - c->last_emcy_ns >= HC_EMCY_GAP_NS)) {
        wt_can_frame f;
        if (wt_canmsg_fault_encode(&c->bus, &c->emcy[c->eh], &c->tx_fault, &f) >= 0 && wt_socketcan_send(&c->sock, &f) == 0)
            ++c->emcy_sent;
        else
            ++c->tx_errors;
        c->eh = (c->eh + 1) % HC_EMCY_Q;
        --c->el;
        c->last_emcy_ns = wall;
        c->have_emcy_t = 1;
    }
}

/* The 16-bit reason value of Fault.Detail (bits 8..23), saturated. */
static uint32_t detail_value(const wt_ctl_status *st)
{
    double v = st->reason_value, k = 1;
    switch (st->reason) {
    case WT_R_TRACKING_ERROR: case WT_R_NOT_SETTLED: case WT_R_UNREACHABLE: k = 1e6; break; /* µm */
    case WT_R_FOLLOWING_ERROR: case WT_R_ENCODER: k = 1e6; break;                           /* µm | µrad */
    case WT_R_SENSOR_TIMEOUT: case WT_R_HEARTBEAT_TIMEOUT: k = 1e3; break;                /* ms */
    case WT_R_JOINT_LIMIT: case WT_R_VELOCITY_LIMIT: k = 1e3; break;                      /* mrad | mm (/s) */
    case WT_R_HAL: v = -v; break;                                                          /* errno */
    default: break;                                                                        /* µs, status, as is */
    }
    double x = v * k;
    if (!(x == x)) x = 0;
    if (x > 32767) x = 32767;
    if (x < -32768) x = -32768;
    return (uint32_t)(uint16_t)(int16_t)lrint(x);
}

static void report_reason(hal_can_ctx *c, const wt_ctl_status *st)
{
    uint16_t code = WT_CANFAULT_DEVICE_SPECIFIC;
    uint8_t reg = WT_CANERR_MANUFACTURER;
    int joint = st->reason_joint;
    switch (st->reason) {
    case WT_R_SENSOR_TIMEOUT:
        code = WT_CANFAULT_ENCODER;
        reg = WT_CANERR_COMM | WT_CANERR_PROFILE;
        for (int j = 0; j < c->n && joint < 0; ++j)
            if (!c->fresh[j]) joint = j; /* the first joint whose frame is missing */
        break;
    case WT_R_SENSOR_NONFINITE: case WT_R_SENSOR_RANGE: case WT_R_ENCODER:
        code = WT_CANFAULT_ENCODER;
        reg = WT_CANERR_PROFILE;
        break;
    case WT_R_FOLLOWING_ERROR: code = WT_CANFAULT_FOLLOWING_ERROR; reg = WT_CANERR_PROFILE; break;
    case WT_R_HEARTBEAT_TIMEOUT: code = WT_CANFAULT_HEARTBEAT_LOST; reg = WT_CANERR_COMM; break;
    case WT_R_DEADLINE: case WT_R_LAW: code = WT_CANFAULT_SOFTWARE; reg = WT_CANERR_MANUFACTURER; break;
    case WT_R_HAL:
        code = WT_CANFAULT_GENERIC;
        reg = WT_CANERR_COMM;
        if (c->bus_reported & WT_CAN_FAULT_BUS_OFF) code = WT_CANFAULT_CAN_BUS_OFF;
        else if (c->bus_reported & WT_CAN_FAULT_ERROR_PASSIVE) code = WT_CANFAULT_CAN_ERROR_PASSIVE;
        break;
    case WT_R_TRACKING_ERROR: case WT_R_NOT_SETTLED: code = WT_CANFAULT_FOLLOWING_ERROR; reg = WT_CANERR_PROFILE; break;
    case WT_R_BAD_JOB: case WT_R_UNREACHABLE: code = WT_CANFAULT_PARAMETER; reg = WT_CANERR_PROFILE; break;
    default: break; /* limits, IK, contact, rejected: device specific */
    }
    queue_emcy(c, code, reg, joint, (uint32_t)st->reason | (detail_value(st) << 8));
}

/* ---------------------------------------------------------------- HAL ops */

static int op_now(void *vc, uint64_t *t)
{
    *t = ctl_now(vc);
    return 0;
}

/* The cycle's execution time: in lockstep this thread's CPU time (a
 * time-shared host must not count other processes' time as the
 * controller's); in real time the wall clock (a preempted cycle is late,
 * which is what the deadline is about). */
static int op_perf(void *vc, uint64_t *t)
{
    const hal_can_ctx *c = vc;
    return wt_clock_read(c->lockstep ? WT_CLOCK_THREAD_CPU : WT_CLOCK_MONO, t);
}

/* the supervisor heartbeat watchdog's clock */
static int op_wall(void *vc, uint64_t *t)
{
    (void)vc;
    *t = wt_mono_ns();
    return 0;
}

static int op_read(void *vc, hal_sensors *out)
{
    hal_can_ctx *c = vc;
    /* lockstep: wait_period has just received everything there is (a
     * system call saved per cycle: they are dear in an emulated guest) */
    const int dr = c->lockstep ? 0 : drain(c, 0);
    ++c->cycles;
    if (!c->lockstep) {
        const uint64_t now = wt_mono_ns();
        for (int j = 0; j < c->n; ++j) {
            if (!c->rx_mono[j]) continue; /* never heard from: the sensor watchdog's business */
            const uint64_t due = c->rx_mono[j] + (uint64_t)(c->overdue[j] + 2) * c->period_ns;
            if (now > due) {
                ++c->overdue[j];
                wt_socketcan_rx_missed(&c->sock, j + 1);
                e2e_trip_check(c, j + 1, j);
            }
        }
    }
    if (any_tripped(c)) {
        if (c->have_sample) ++c->gaps;
        return -EIO;
    }
    int all = 1;
    for (int j = 0; j < c->n; ++j) all &= c->fresh[j];
    if (!all) {
        if (c->have_sample) ++c->gaps;
        return dr < 0 ? dr : -EAGAIN;
    }
    memset(out, 0, sizeof *out);
    out->t_ns = ctl_now(c);
    out->seq = ++c->sample_seq;
    out->n = (uint8_t)c->n;
    out->flags = HAL_SENS_CURRENT;
    for (int j = 0; j < c->n; ++j) {
        out->enc_counts[j] = c->js[j].counts;
        out->current_A[j] = c->js[j].current_A;
        c->fresh[j] = 0;
    }
    ++c->samples;
    c->have_sample = 1;
    return 0;
}

static int op_write(void *vc, const hal_outputs *o)
{
    hal_can_ctx *c = vc;
    const uint8_t all = (uint8_t)((1u << c->n) - 1u);
    wt_canmsg_volt v;
    memset(&v, 0, sizeof v);
    v.n = c->n;
    for (int j = 0; j < c->n && j < o->n; ++j) v.u_V[j] = o->u_V[j];
    v.brake = (uint8_t)(o->brake & all);
    v.arc_on = o->arc_on ? 1u : 0u;
    v.drive_enable = v.brake != all;
    wt_can_frame f;
    int rc = wt_canmsg_volt_encode(&c->bus, &v, &c->tx_volt, &f);
    if (rc >= 0) rc = wt_socketcan_send(&c->sock, &f);
    if (rc < 0) {
        ++c->tx_errors;
        return rc;
    }
    ++c->need;
    c->sent_ns = wt_mono_ns();
    tick(c);
    if (c->bus_reported & WT_CAN_FAULT_SEVERE) return -ENETDOWN;
    return 0;
}

static int op_poll(void *vc, hal_command *out)
{
    hal_can_ctx *c = vc;
    if (c->ql == 0) { /* frames were received by read_sensors / wait_period */
        c->polled_seq = c->last_seq; /* every command received so far is in the controller's hands */
        return -EAGAIN;
    }
    *out = c->q[c->qh];
    c->qh = (c->qh + 1) % HC_QUEUE;
    --c->ql;
    return 0;
}

static int notable(wt_ctl_reason r) { return r != WT_R_NONE && r != WT_R_STOP_CMD && r != WT_R_QUICK_STOP_CMD; }

static int op_status(void *vc, const struct wt_ctl_status *st)
{
    hal_can_ctx *c = vc;
    const int had = c->have_st;
    const wt_ctl_state_id prev = c->st.state;
    c->st = *st;
    c->have_st = 1;
    c->ack = c->polled_seq; /* the state it reports is after those commands: the DBC's CommandAck */
    if (!had || prev != st->state) c->hb_due = 1;
    if (had && prev == WT_CTL_FAULT && st->state != WT_CTL_FAULT) {
        queue_emcy(c, WT_CANFAULT_NONE, 0, -1, 0); /* error reset */
        c->latched_code = 0;
    } else if (had && prev != st->state && (st->state == WT_CTL_READY || st->state == WT_CTL_DISABLED)) {
        c->latched_code = 0;
    }
    if (st->state == WT_CTL_FAULT && c->fault_t_s < 0) {
        c->fault_t_s = st->t_s;
        c->fault_cycle = st->cycles;
    }
    const int interesting = st->state == WT_CTL_FAULT || st->state == WT_CTL_STOPPING || st->state == WT_CTL_QUICK_STOP ||
                            st->reason == WT_R_BAD_JOB || st->reason == WT_R_UNREACHABLE || st->reason == WT_R_REJECTED;
    if (notable(st->reason) && interesting && (st->reason != c->rep_reason || st->state != c->rep_state)) {
        report_reason(c, st);
        c->rep_reason = st->reason;
        c->rep_state = st->state;
    }
    if (st->state == WT_CTL_DISABLED || st->state == WT_CTL_TRACKING) c->rep_reason = WT_R_NONE; /* a new episode */
    tick(c);
    return 0;
}

/* Lockstep: how long to wait for the plant's answer. A plant slower than
 * the fixed minimum (an emulated guest on a loaded host answers in up to
 * ~0.6 s) must not look silent: a late answer after a timeout would
 * otherwise be taken for the next command's, one period behind for good. */
static uint64_t lockstep_timeout_ns(const hal_can_ctx *c)
{
    const uint64_t lo = (uint64_t)HAL_CAN_LOCKSTEP_TIMEOUT_MS * 1000000ull;
    const uint64_t hi = (uint64_t)HAL_CAN_LOCKSTEP_TIMEOUT_MAX_MS * 1000000ull;
    const uint64_t t = 8u * c->slow_ns;
    return t < lo ? lo : t > hi ? hi : t;
}

/* A complete job message: its verdict, outside the control cycle (tracing
 * and the reach check take long), and the JobAck that says it. */
static void judge_job(hal_can_ctx *c)
{
    c->job_pending = 0;
    wt_canjob_rx *r = &c->jobrx;
    wt_jobmsg m;
    const int rc = wt_jobmsg_decode(r->buf, r->total, &m, NULL);
    uint8_t v = rc == -EILSEQ ? WT_CANJOB_CORRUPTED : rc < 0 ? WT_CANJOB_INVALID : WT_CANJOB_READY;
    const wt_ctl_state_id st = c->st.state;
    char text[256] = "";
    if (v == WT_CANJOB_READY && !c->jobs.prepare) v = WT_CANJOB_NO_JOBS;
    else if (v == WT_CANJOB_READY && c->have_st && st != WT_CTL_DISABLED && st != WT_CTL_READY && st != WT_CTL_FAULT)
        v = WT_CANJOB_BUSY; /* moving: a job is not traced and reach-checked in a control loop's pauses */
    if (v == WT_CANJOB_READY) {
        const struct wt_job *job = NULL;
        int reason = 0;
        if (c->jobs.prepare(c->jobs.user, r->job_id, r->buf, r->total, &job, &reason, text, sizeof text) < 0)
            v = reason == WT_R_UNREACHABLE ? WT_CANJOB_UNREACHABLE : WT_CANJOB_INVALID;
    }
    wt_canjob_rx_verdict(r, v);
    if (v == WT_CANJOB_READY) ++c->jobs_ready;
    else ++c->jobs_refused;
    if (c->verbose)
        fprintf(stderr, "ctrl --hal can: job %u: %zu bytes in %u segments: %s%s%s\n", r->job_id, r->total, r->expected,
                wt_canjob_status_str(v), text[0] ? ": " : "", text);
}

static int op_wait(void *vc)
{
    hal_can_ctx *c = vc;
    if (c->job_pending && !c->jobrx.ack_due) judge_job(c); /* after its "all in" JobAck: no resend meanwhile */
    if (c->lockstep) {
        c->t_ns += c->period_ns;
        const uint64_t deadline = c->sent_ns + lockstep_timeout_ns(c);
        int got = 0;
        for (;;) {
            int done = 1;
            for (int j = 0; j < c->n; ++j) done &= c->ans[j] >= c->need;
            if (done) {
                const uint64_t dt = wt_mono_ns() - c->sent_ns;
                c->slow_ns -= c->slow_ns / 64u; /* forgets a slow spell within a few hundred exchanges */
                if (dt > c->slow_ns) c->slow_ns = dt;
                return 0;
            }
            const uint64_t now = wt_mono_ns();
            if (now >= deadline) break;
            const int ms = (int)((deadline - now + 999999ull) / 1000000ull);
            const int r = drain(c, ms);
            if (r > 0) got = 1;
            if (r < 0 && r != -EAGAIN) return r;
        }
        ++c->timeouts;
        for (int j = 0; j < c->n; ++j) {
            if (c->ans[j] >= c->need) continue;
            wt_socketcan_rx_missed(&c->sock, j + 1);
            e2e_trip_check(c, j + 1, j);
            if (got) c->ans[j] = c->need; /* the plant is alive: a command was lost, resync */
        }
        return -ETIMEDOUT;
    }
    const uint64_t now = wt_mono_ns();
    if (!c->next_ns) c->next_ns = now + c->period_ns;
    else c->next_ns += c->period_ns;
    if (now >= c->next_ns + c->period_ns) { /* a whole period already past: skip it */
        const uint64_t k = (now - c->next_ns) / c->period_ns;
        c->rt_missed += k;
        c->next_ns += k * c->period_ns;
    }
    const struct timespec ts = { (time_t)(c->next_ns / 1000000000ull), (long)(c->next_ns % 1000000000ull) };
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {}
    const uint64_t woke = wt_mono_ns();
    wt_hist_add(&c->late, woke > c->next_ns ? (double)(woke - c->next_ns) * 1e-3 : 0.0);
    return 0;
}

static const hal_ops hal_can_ops = {
    .now_ns = op_now,
    .perf_ns = op_perf,
    .read_sensors = op_read,
    .write_outputs = op_write,
    .poll_command = op_poll,
    .publish_status = op_status,
    .publish_telemetry = NULL,
    .wait_period = op_wait,
    .wall_ns = op_wall,
};

/* ---------------------------------------------------------------- open/close */

static void free_ctx(hal_can_ctx *c)
{
    if (!c) return;
    wt_socketcan_close(&c->sock);
    free(c);
}

int hal_can_open(const hal_can_cfg *o, hal_t *hal, void **state, char *err, size_t errlen)
{
    const wt_robot_desc *d = o->robot;
    const int n = d->robot.n;
    if (!o->can_if || !o->can_if[0]) {
        snprintf(err, errlen, "needs --can-if IF (e.g. vcan0; scripts/vcan-run.sh makes one)");
        return -EINVAL;
    }
    if (strlen(o->can_if) >= sizeof ((hal_can_ctx *)0)->ifname) {
        snprintf(err, errlen, "--can-if %s: name too long", o->can_if);
        return -EINVAL;
    }
    hal_can_ctx *c = calloc(1, sizeof *c);
    if (!c) return -ENOMEM;
    c->sock.fd = -1;
    c->n = n;
    c->lockstep = o->lockstep;
    c->verbose = o->verbose;
    c->stats_path = o->stats_path;
    c->period_ns = (uint64_t)llround(1e9 / o->rate_hz);
    c->trip_cycle = -1;
    c->fault_t_s = -1;
    c->rep_reason = WT_R_NONE;
    c->jobs = o->jobs;
    strcpy(c->ifname, o->can_if);
    if (wt_canbus_for(n, &c->bus) < 0) {
        snprintf(err, errlen, "robot %s has %d joints: the CAN protocol carries 1..%d", d->name, n, WT_CANMSG_MAX_JOINTS);
        free_ctx(c);
        return -EINVAL;
    }
    wt_socketcan_rx_cfg rx[2 + WT_CANMSG_MAX_JOINTS];
    rx[0] = wt_canmsg_rx(WT_CAN_DB_SUP_CMD);
    for (int j = 0; j < n; ++j) rx[1 + j] = wt_canmsg_rx(WT_CAN_DB_JOINT_STATE0 + j);
    c->job_rx = 1 + n;
    rx[c->job_rx] = wt_canmsg_rx(wt_canmsg_jobdata_msg(&c->bus));
    wt_canjob_rx_init(&c->jobrx, (unsigned)wt_canmsg_jobdata_payload(&c->bus));
    const int rc = wt_socketcan_open(&c->sock, o->can_if, c->bus.fd, rx, 2 + n);
    if (rc < 0) {
        if (rc == -ENODEV) snprintf(err, errlen, "--can-if %s: no such interface", o->can_if);
        else if (rc == -EAFNOSUPPORT)
            snprintf(err, errlen, "--can-if %s: this kernel has no CAN sockets (run under scripts/vcan-run.sh)", o->can_if);
        else if (rc == -EOPNOTSUPP)
            snprintf(err, errlen, "--can-if %s: %s needs CAN FD (%d joints) but the interface is not FD (MTU 72)", o->can_if,
                     d->name, n);
        else snprintf(err, errlen, "--can-if %s: %s", o->can_if, strerror(-rc));
        free_ctx(c);
        return rc;
    }
    /* a Fault frame with code 0 at start: receivers learn its E2E sequence from it
     * (the first frame of a type only teaches it, firmware/wt_e2e.h), so the
     * first real fault report is usable */
    queue_emcy(c, WT_CANFAULT_NONE, 0, -1, 0);
    hal->ops = &hal_can_ops;
    hal->ctx = c;
    *state = c;
    if (c->verbose)
        fprintf(stderr, "ctrl --hal can: %s, %s, %d joints, %s\n", o->can_if, c->bus.fd ? "CAN FD" : "classic CAN", n,
                c->lockstep ? "lockstep" : "real time");
    return 0;
}

static void write_stats(const hal_can_ctx *c, FILE *f)
{
    fprintf(f, "backend can\ninterface %s\nfd %d\nmode %s\n", c->ifname, c->bus.fd, c->lockstep ? "lockstep" : "realtime");
    fprintf(f, "cycles %llu\nsamples %llu\nsample_gaps %llu\n", (unsigned long long)c->cycles,
            (unsigned long long)c->samples, (unsigned long long)c->gaps);
    fprintf(f, "lockstep_timeouts %llu\nrt_missed_periods %llu\n", (unsigned long long)c->timeouts,
            (unsigned long long)c->rt_missed);
    fprintf(f, "rt_late_us_p50 %.1f\nrt_late_us_p99 %.1f\nrt_late_us_max %.1f\n", wt_hist_pct(&c->late, 0.5),
            wt_hist_pct(&c->late, 0.99), c->late.max_us);
    uint64_t frame_err = 0, no_data = 0, lost = 0, ok = 0;
    uint32_t tripped = 0;
    for (int i = 0; i <= c->n; ++i) {
        const wt_e2e_rx *rx = wt_socketcan_rx_state(&c->sock, i);
        const char *nm = i == 0 ? "supcmd" : NULL;
        char buf[16];
        if (!nm) { snprintf(buf, sizeof buf, "js%d", i - 1); nm = buf; }
        for (int k = 0; k < WT_E2E_RESULT_COUNT; ++k)
            fprintf(f, "e2e_%s_%s %u\n", nm, wt_e2e_result_str((wt_e2e_result)k), rx->count[k]);
        fprintf(f, "e2e_%s_lost %u\n", nm, rx->lost);
        frame_err += (uint64_t)rx->count[WT_E2E_REPEATED] + rx->count[WT_E2E_WRONG_SEQUENCE] + rx->count[WT_E2E_WRONG_CRC] +
                     rx->count[WT_E2E_WRONG_LENGTH];
        no_data += rx->count[WT_E2E_NO_DATA];
        lost += rx->lost;
        ok += (uint64_t)rx->count[WT_E2E_OK];
        if (rx->tripped) tripped |= 1u << i;
    }
    fprintf(f, "e2e_usable %llu\ne2e_frame_errors %llu\ne2e_no_data %llu\ne2e_lost %llu\ne2e_tripped_mask %u\n",
            (unsigned long long)ok, (unsigned long long)frame_err, (unsigned long long)no_data, (unsigned long long)lost,
            tripped);
    fprintf(f, "e2e_trip_cycle %lld\nrange_errors %llu\n", (long long)c->trip_cycle, (unsigned long long)c->range_errors);
    wt_can_fault ft;
    wt_socketcan_fault(&c->sock, &ft);
    fprintf(f, "bus_fault_latched %u\nbus_fault_reported %u\nerror_frames %u\nrx_dropped %u\nforeign %u\ntx_retries %u\n",
            ft.latched, c->bus_reported, ft.error_frames, ft.rx_dropped, c->sock.foreign, c->sock.tx_retries);
    fprintf(f, "tx_errors %llu\nheartbeats_sent %llu\nfaults_sent %llu\nfaults_dropped %llu\n",
            (unsigned long long)c->tx_errors, (unsigned long long)c->hb_sent, (unsigned long long)c->emcy_sent,
            (unsigned long long)c->emcy_dropped);
    fprintf(f, "fault_t_s %.6f\nfault_cycle %u\n", c->fault_t_s, c->fault_cycle);
    fprintf(f, "job_segments %u\njob_gaps %u\njob_duplicates %u\njobs_ready %u\njobs_refused %u\njob_status %s\n",
            c->jobrx.segments, c->jobrx.gaps, c->jobrx.duplicates, c->jobs_ready, c->jobs_refused,
            wt_canjob_status_str(c->jobrx.status));
    if (c->have_st) {
        const wt_ctl_status *st = &c->st;
        fprintf(f, "state %s\nreason %d\noverruns %u\nsensor_missing %u\nsensor_bad %u\nhal_errors %u\ncmd_rejected %u\n",
                wt_ctl_state_str(st->state), (int)st->reason, st->overruns, st->sensor_missing, st->sensor_bad,
                st->hal_errors, st->cmd_rejected);
        fprintf(f, "exec_us_max %.1f\nexec_us_p99 %.1f\n", (double)st->exec_max_us, (double)st->exec_p99_us);
    }
}

void hal_can_close(void *state)
{
    hal_can_ctx *c = state;
    if (!c) return;
    /* the last frames queued (a final Fault frame, the heartbeat of the safe state) */
    for (int k = 0; k < HC_EMCY_Q && c->el; ++k) {
        c->have_emcy_t = 0;
        tick(c);
    }
    if (c->stats_path) {
        FILE *f = fopen(c->stats_path, "w");
        if (f) {
            write_stats(c, f);
            fclose(f);
        } else {
            fprintf(stderr, "weldtrack ctrl: --stats %s: %s\n", c->stats_path, strerror(errno));
        }
    }
    free_ctx(c);
}

int hal_can_resolution(int n_joints, float *u_V, float *i_A)
{
    wt_canbus b;
    if (!u_V || !i_A || wt_canbus_for(n_joints, &b) < 0) return -EINVAL;
    *u_V = b.volt_msg == WT_CAN_DB_VOLTAGE_CMD3 ? wt_cansig_voltage_cmd3_u0.factor : wt_cansig_voltage_cmd6_u0.factor;
    *i_A = wt_cansig_joint_state0_current.factor;
    return 0;
}
