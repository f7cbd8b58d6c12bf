/* sim_can.c — the simulator's CAN mode (sim_can.h). */
#include "sim_can.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "runrec.h"
#include "stopsig.h"
#include "wt_can_db.h"
#include "wt_canmsg.h"
#include "wt_clock.h"
#include "wt_hist.h"
#include "wt_socketcan.h"

static const char *const kind_names[WT_SIMCAN_KIND_COUNT] = { "flip", "repeat", "jump", "silent", "busoff", "passive" };

int wt_simcan_parse_inject(const char *spec, int n, wt_simcan_inject *out, char *err, size_t errlen)
{
    char buf[256];
    if (!spec || strlen(spec) >= sizeof buf) {
        snprintf(err, errlen, "--inject: missing or too long");
        return -1;
    }
    strcpy(buf, spec);
    memset(out, 0, sizeof *out);
    out->count = 1;
    char *save = NULL;
    char *t = strtok_r(buf, ",", &save);
    int k = 0;
    while (k < WT_SIMCAN_KIND_COUNT && (!t || strcmp(t, kind_names[k]))) ++k;
    if (k == WT_SIMCAN_KIND_COUNT) {
        snprintf(err, errlen, "--inject '%s': kind must be flip, repeat, jump, silent, busoff or passive", spec);
        return -1;
    }
    out->kind = (wt_simcan_kind)k;
    int count_given = 0;
    for (t = strtok_r(NULL, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(t, '=');
        if (!eq) {
            snprintf(err, errlen, "--inject '%s': '%s' is not key=value (joint, at, count)", spec, t);
            return -1;
        }
        *eq = '\0';
        const char *v = eq + 1;
        if (!strcmp(t, "joint")) {
            long j;
            if (cli_parse_int(v, 1, n, &j)) {
                snprintf(err, errlen, "--inject '%s': joint=%s is not a joint 1..%d", spec, v, n);
                return -1;
            }
            out->joint = (int)j - 1;
        } else if (!strcmp(t, "at")) {
            double x;
            if (cli_parse_num(v, &x) || !(x >= 0 && x < 36000)) {
                snprintf(err, errlen, "--inject '%s': at=%s is not a time in [0, 36000) s", spec, v);
                return -1;
            }
            out->at_s = x;
        } else if (!strcmp(t, "count")) {
            long c;
            if (cli_parse_int(v, 0, 1000000, &c) || (c == 0 && out->kind != WT_SIMCAN_SILENT)) {
                snprintf(err, errlen, "--inject '%s': count=%s is not a number of samples (>= 1; 0 only for silent)",
                         spec, v);
                return -1;
            }
            out->count = (int)c;
            count_given = 1;
        } else {
            snprintf(err, errlen, "--inject '%s': unknown key '%s' (joint, at, count)", spec, t);
            return -1;
        }
    }
    if (out->kind == WT_SIMCAN_SILENT && !count_given) out->count = 0;
    return 0;
}

typedef struct {
    wt_sim *s;
    const wt_robot_desc *d;
    const wt_simcan_opts *o;
    int n;
    double period_s;
    wt_socketcan sock;
    wt_canbus bus;
    wt_e2e_tx tx[WT_CANMSG_MAX_JOINTS];
    wt_can_frame prev[WT_CANMSG_MAX_JOINTS]; /* last frame sent per joint (repeat injection) */
    int have_prev[WT_CANMSG_MAX_JOINTS];
    double cps[WT_CANMSG_MAX_JOINTS];        /* counts per rad | m at the motor */
    FILE *truth;
    /* the command applied */
    double u[WT_CANMSG_MAX_JOINTS];
    uint8_t enable, arc, brake, cmd_ok, have_cmd, safe;
    /* injection state */
    int inj_left[WT_SIMCAN_MAX_INJECT];
    int inj_started[WT_SIMCAN_MAX_INJECT];
    double inj_t[WT_SIMCAN_MAX_INJECT];
    uint64_t inj_done[WT_SIMCAN_MAX_INJECT];
    /* stats */
    uint64_t periods, cmds_rx, cmds_used, rearms, safe_periods, tx_errors, rt_missed, no_data, range_errors;
    wt_hist step, late;
} simcan;

static void go_safe(simcan *c)
{
    const uint8_t all = (uint8_t)((1u << c->n) - 1u);
    for (int j = 0; j < c->n; ++j) c->u[j] = 0;
    c->enable = 0;
    c->arc = 0;
    c->brake = all;
    c->safe = 1;
    wt_sim_set_voltages(c->s, c->u, c->n);
    wt_sim_set_brakes(c->s, all);
}

/* One received command frame. */
static void on_command(simcan *c, const wt_can_frame *f, wt_e2e_result r)
{
    ++c->cmds_rx;
    const wt_e2e_rx *rx = wt_socketcan_rx_state(&c->sock, 0);
    wt_canmsg_volt v;
    if (wt_e2e_usable(r) && wt_canmsg_volt_decode(&c->bus, f, &v) == 0) {
        if (rx->tripped) { /* re-armed by a usable command */
            wt_socketcan_rx_reset(&c->sock, 0);
            ++c->rearms;
        }
        for (int j = 0; j < c->n; ++j) c->u[j] = v.drive_enable ? (double)v.u_V[j] : 0.0;
        c->enable = v.drive_enable;
        c->arc = v.arc_on;
        c->brake = v.brake;
        c->cmd_ok = 1;
        c->have_cmd = 1;
        c->safe = 0;
        ++c->cmds_used;
        wt_sim_set_voltages(c->s, c->u, c->n);
        wt_sim_set_brakes(c->s, c->brake);
        return;
    }
    if (wt_e2e_usable(r)) ++c->range_errors;
    if (rx->tripped && !c->safe) go_safe(c);
}

static void write_truth(simcan *c, uint64_t mono, float step_us)
{
    if (!c->truth) return;
    wt_sim_truth tr;
    wt_sim_sensors se;
    wt_sim_truth_get(c->s, &tr);
    wt_sim_read(c->s, &se);
    wt_truth_rec r;
    memset(&r, 0, sizeof r);
    r.mono_ns = mono;
    r.period = c->periods;
    r.t_s = se.t_s;
    for (int j = 0; j < c->n; ++j) {
        r.q[j] = tr.q[j];
        r.qd[j] = tr.qd[j];
    }
    for (int k = 0; k < 3; ++k) r.force_N[k] = se.force_N[k];
    r.normal_force_N = se.normal_force_N;
    r.step_us = step_us;
    r.drive_enable = c->enable;
    r.arc_on = c->arc;
    r.brake = c->brake;
    r.cmd_ok = c->cmd_ok;
    if (fwrite(&r, sizeof r, 1, c->truth) != 1) {
        cli_err("sim", "--truth-out: write failed; truth recording stopped");
        fclose(c->truth);
        c->truth = NULL;
    }
}

/* Which injections act on this sample (time t): bit i. */
static unsigned active_injections(simcan *c, double t)
{
    unsigned m = 0;
    for (int i = 0; i < c->o->ninj; ++i) {
        const wt_simcan_inject *in = &c->o->inj[i];
        if (!c->inj_started[i]) {
            if (t < in->at_s - 0.5 * c->period_s) continue;
            c->inj_started[i] = 1;
            c->inj_left[i] = in->count;
            c->inj_t[i] = t;
        }
        if (in->count == 0 || c->inj_left[i] > 0) {
            m |= 1u << i;
            if (c->inj_left[i] > 0) --c->inj_left[i];
            ++c->inj_done[i];
        }
    }
    return m;
}

/* The joint frames of the current sample (with any injection), sent. */
static int send_states(simcan *c, uint64_t *mono_sent)
{
    wt_sim_sensors se;
    wt_sim_truth tr;
    wt_sim_read(c->s, &se);
    wt_sim_truth_get(c->s, &tr);
    const unsigned act = active_injections(c, se.t_s);
    int silent = 0, rc = 0;
    for (int i = 0; i < c->o->ninj; ++i) {
        if (!(act & (1u << i))) continue;
        const wt_simcan_kind k = c->o->inj[i].kind;
        if (k == WT_SIMCAN_SILENT) silent = 1;
        if (k == WT_SIMCAN_BUSOFF || k == WT_SIMCAN_PASSIVE) {
            const int e = wt_socketcan_send_error(&c->sock, k == WT_SIMCAN_BUSOFF ? WT_CAN_FAULT_BUS_OFF : WT_CAN_FAULT_ERROR_PASSIVE);
            if (e < 0) cli_err("sim", "--inject %s: sending the error frame failed: %s", kind_names[k], strerror(-e));
        }
    }
    *mono_sent = wt_mono_ns();
    if (silent) return 0;
    for (int j = 0; j < c->n; ++j) {
        wt_canmsg_joint m;
        const int64_t cnt = se.counts[j];
        m.counts = cnt > INT32_MAX ? INT32_MAX : cnt < INT32_MIN ? INT32_MIN : (int32_t)cnt;
        m.vel_counts_s = (float)(tr.qd[j] * c->cps[j]);
        m.current_A = (float)se.current_A[j];
        int flip = 0, repeat = 0;
        for (int i = 0; i < c->o->ninj; ++i) {
            if (!(act & (1u << i)) || c->o->inj[i].joint != j) continue;
            if (c->o->inj[i].kind == WT_SIMCAN_FLIP) flip = 1;
            if (c->o->inj[i].kind == WT_SIMCAN_REPEAT) repeat = 1;
            if (c->o->inj[i].kind == WT_SIMCAN_JUMP) c->tx[j].counter = (uint8_t)(c->tx[j].counter + 5u);
        }
        wt_can_frame f;
        if (wt_canmsg_joint_encode(&c->bus, j, &m, &c->tx[j], &f) < 0) return -EINVAL;
        wt_can_frame out = f;
        if (repeat && c->have_prev[j]) out = c->prev[j];
        if (flip) out.data[2] ^= 0x04u; /* a signal bit, after the CRC was computed */
        if (!repeat) {
            c->prev[j] = f;
            c->have_prev[j] = 1;
        }
        const int e = wt_socketcan_send(&c->sock, &out);
        if (e < 0) {
            ++c->tx_errors;
            rc = e;
        }
    }
    return rc;
}

static int period(simcan *c, uint64_t t_start)
{
    const int rc = wt_sim_step_period(c->s);
    if (rc < 0) {
        cli_err("sim", "simulation failed at period %llu: %s", (unsigned long long)c->periods + 1, wt_sim_strerror(rc));
        return -1;
    }
    ++c->periods;
    if (c->safe) ++c->safe_periods;
    uint64_t sent;
    const int sr = send_states(c, &sent);
    const uint64_t t1 = wt_mono_ns();
    const float us = (float)((double)(t1 - t_start) * 1e-3);
    wt_hist_add(&c->step, us);
    write_truth(c, sent, us);
    if (sr < 0 && sr != -EAGAIN && sr != -ENOBUFS) {
        cli_err("sim", "--io can: sending the joint states failed: %s", strerror(-sr));
        return -1;
    }
    return 0;
}

static void write_stats(const simcan *c, FILE *f)
{
    const wt_e2e_rx *rx = wt_socketcan_rx_state(&c->sock, 0);
    fprintf(f, "mode %s\ninterface %s\nfd %d\nperiods %llu\n", c->o->lockstep ? "lockstep" : "realtime", c->o->can_if,
            c->bus.fd, (unsigned long long)c->periods);
    fprintf(f, "step_us_p50 %.1f\nstep_us_p99 %.1f\nstep_us_max %.1f\n", wt_hist_pct(&c->step, 0.5),
            wt_hist_pct(&c->step, 0.99), c->step.max_us);
    fprintf(f, "rt_missed_periods %llu\nrt_late_us_p50 %.1f\nrt_late_us_p99 %.1f\nrt_late_us_max %.1f\n",
            (unsigned long long)c->rt_missed, wt_hist_pct(&c->late, 0.5), wt_hist_pct(&c->late, 0.99), c->late.max_us);
    fprintf(f, "cmds_rx %llu\ncmds_used %llu\nrearms %llu\nsafe_periods %llu\ntx_errors %llu\nrange_errors %llu\n",
            (unsigned long long)c->cmds_rx, (unsigned long long)c->cmds_used, (unsigned long long)c->rearms,
            (unsigned long long)c->safe_periods, (unsigned long long)c->tx_errors, (unsigned long long)c->range_errors);
    uint64_t frame_err = 0;
    for (int k = 0; k < WT_E2E_RESULT_COUNT; ++k) fprintf(f, "e2e_cmd_%s %u\n", wt_e2e_result_str((wt_e2e_result)k), rx->count[k]);
    frame_err = (uint64_t)rx->count[WT_E2E_REPEATED] + rx->count[WT_E2E_WRONG_SEQUENCE] + rx->count[WT_E2E_WRONG_CRC] +
                rx->count[WT_E2E_WRONG_LENGTH];
    fprintf(f, "e2e_cmd_lost %u\ne2e_frame_errors %llu\ne2e_no_data %u\ne2e_tripped %d\n", rx->lost,
            (unsigned long long)frame_err, rx->count[WT_E2E_NO_DATA], rx->tripped);
    for (int i = 0; i < c->o->ninj; ++i)
        fprintf(f, "inject%d %s\ninject%d_joint %d\ninject%d_t_s %.6f\ninject%d_samples %llu\n", i, kind_names[c->o->inj[i].kind],
                i, c->o->inj[i].joint + 1, i, c->inj_started[i] ? c->inj_t[i] : -1.0, i, (unsigned long long)c->inj_done[i]);
    wt_sim_stats ss;
    if (wt_sim_get_stats(c->s, &ss) == 0)
        fprintf(f, "sim_clipped_inputs %llu\nsim_nan_inputs %llu\nsim_stop_steps %llu\n", (unsigned long long)ss.clipped_inputs,
                (unsigned long long)ss.nan_inputs, (unsigned long long)ss.stop_steps);
}

/* Lockstep: one period per command received, answered at once. */
static int run_lockstep(simcan *c)
{
    const uint64_t max_periods = c->o->duration_s > 0 ? (uint64_t)llround(c->o->duration_s / c->period_s) : UINT64_MAX;
    while (!wt_stopsig() && c->periods < max_periods) {
        wt_can_frame f;
        wt_e2e_result r;
        const int i = wt_socketcan_recv(&c->sock, &f, &r, 200);
        if (i == -EAGAIN) continue;
        if (i < 0) {
            cli_err("sim", "--io can: receive failed: %s", strerror(-i));
            return WT_EXIT_FAIL;
        }
        const uint64_t t0 = wt_mono_ns();
        on_command(c, &f, r);
        if (period(c, t0) < 0) return WT_EXIT_FAIL;
    }
    return WT_EXIT_OK;
}

/* Real time: the commands that came in, then the period, on absolute deadlines. */
static int run_realtime(simcan *c)
{
    const uint64_t T = (uint64_t)llround(c->period_s * 1e9);
    const uint64_t max_periods = c->o->duration_s > 0 ? (uint64_t)llround(c->o->duration_s / c->period_s) : UINT64_MAX;
    uint64_t next = wt_mono_ns() + T;
    while (!wt_stopsig() && c->periods < max_periods) {
        const uint64_t t0 = wt_mono_ns();
        int got = 0;
        for (int k = 0; k < 64; ++k) {
            wt_can_frame f;
            wt_e2e_result r;
            if (wt_socketcan_recv(&c->sock, &f, &r, 0) < 0) break;
            on_command(c, &f, r);
            got += wt_e2e_usable(r);
        }
        c->cmd_ok = got > 0;
        if (!got && c->have_cmd) {
            ++c->no_data;
            wt_socketcan_rx_missed(&c->sock, 0);
            if (wt_socketcan_rx_state(&c->sock, 0)->tripped && !c->safe) go_safe(c);
        }
        if (period(c, t0) < 0) return WT_EXIT_FAIL;
        uint64_t now = wt_mono_ns();
        if (now >= next + T) { /* could not even start within the slot: skip */
            const uint64_t k = (now - next) / T;
            c->rt_missed += k;
            next += k * T;
        }
        const struct timespec ts = { (time_t)(next / 1000000000ull), (long)(next % 1000000000ull) };
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !wt_stopsig()) {}
        now = wt_mono_ns();
        wt_hist_add(&c->late, now > next ? (double)(now - next) * 1e-3 : 0.0);
        next += T;
    }
    return WT_EXIT_OK;
}

/* The socket, the truth file, the drives at rest. 0, or the exit code. */
static int simcan_open(simcan *c)
{
    const wt_simcan_opts *o = c->o;
    if (!o->can_if) {
        cli_err("sim", "--io can needs --can-if IF (e.g. vcan0)");
        return WT_EXIT_USAGE;
    }
    if (wt_canbus_for(c->n, &c->bus) < 0) {
        cli_err("sim", "--io can: robot %s has %d joints; the CAN protocol carries 1..%d", c->d->name, c->n, WT_CANMSG_MAX_JOINTS);
        return WT_EXIT_USAGE;
    }
    for (int j = 0; j < c->n; ++j) {
        const wt_motor *m = &c->d->robot.j[j].motor;
        const double gear = m->gear != 0.0f ? (double)m->gear : 1.0;
        c->cps[j] = gear * (double)m->encoder_cpr / (2.0 * M_PI);
    }
    const wt_socketcan_rx_cfg rx = wt_canmsg_rx(c->bus.volt_msg);
    int rc = wt_socketcan_open(&c->sock, o->can_if, c->bus.fd, &rx, 1);
    if (rc < 0) {
        cli_err("sim", "--can-if %s: %s%s", o->can_if,
                rc == -ENODEV ? "no such interface" : rc == -EAFNOSUPPORT ? "this kernel has no CAN sockets" :
                rc == -EOPNOTSUPP ? "not a CAN FD interface (MTU 72), which this robot needs" : strerror(-rc),
                rc == -EAFNOSUPPORT || rc == -ENODEV ? " (run under scripts/vcan-run.sh)" : "");
        return WT_EXIT_FAIL;
    }
    if (o->truth_path && (rc = wt_truth_create(&c->truth, o->truth_path, c->n, c->period_s)) < 0) {
        cli_err("sim", "--truth-out %s: %s", o->truth_path, strerror(-rc));
        wt_socketcan_close(&c->sock);
        return WT_EXIT_FAIL;
    }
    go_safe(c);
    c->safe = 0; /* the initial state is the drives' rest, not a trip */
    write_truth(c, wt_mono_ns(), 0.0f);
    return 0;
}

int wt_simcan_run(wt_sim *s, const wt_robot_desc *d, const wt_simcan_opts *o)
{
    simcan *c = calloc(1, sizeof *c); /* large (histograms): not on the stack */
    if (!c) return WT_EXIT_FAIL;
    c->s = s;
    c->d = d;
    c->o = o;
    c->n = d->robot.n;
    c->period_s = wt_sim_get_config(s)->period_s;
    c->sock.fd = -1;
    int ex = simcan_open(c);
    if (ex) {
        free(c);
        return ex;
    }
    wt_stopsig_install(NULL);
    printf("weldtrack sim --io can: ready on %s (%s, %s, %d joints, period %g s)\n", o->can_if,
           c->bus.fd ? "CAN FD" : "classic CAN", o->lockstep ? "lockstep" : "real time", c->n, c->period_s);
    fflush(stdout);
    ex = o->lockstep ? run_lockstep(c) : run_realtime(c);
    if (c->truth && fclose(c->truth) != 0) {
        cli_err("sim", "--truth-out %s: %s", o->truth_path, strerror(errno));
        ex = WT_EXIT_FAIL;
    }
    if (o->stats_path) {
        FILE *f = fopen(o->stats_path, "w");
        if (f) {
            write_stats(c, f);
            fclose(f);
        } else {
            cli_err("sim", "--stats %s: %s", o->stats_path, strerror(errno));
        }
    }
    wt_socketcan_close(&c->sock);
    free(c);
    return ex;
}
