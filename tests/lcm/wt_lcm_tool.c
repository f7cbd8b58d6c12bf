/*
 * wt_lcm_tool — the C side of the LCM integration tests (tests/lcm/run.sh).
 *
 *   wt_lcm_tool write-log FILE EXPECT [N]      N random messages of each kind
 *                                              (seeded) into an LCM log through
 *                                              wt_lcm_log; EXPECT gets one JSON
 *                                              line per event (channel, type,
 *                                              fields by their .lcm names)
 *   wt_lcm_tool publish URL EXPECT [N]         the same messages published
 *                                              through wt_lcm_link (seq stamped),
 *                                              1 ms apart
 *   wt_lcm_tool read-log FILE EXPECT           read a log with wt_lcm_logr and
 *                                              compare with EXPECT (C reader)
 *   wt_lcm_tool sim URL [IDLE_MS]              lockstep simulator: answers each
 *                                              motor command with q += dt·u,
 *                                              exits after IDLE_MS without one
 *   wt_lcm_tool ctrl URL STEPS TIMEOUT_MS [STARTUP_MS]
 *                                              lockstep controller: STEPS
 *                                              exchanges, checks every reply,
 *                                              prints the round-trip times
 *
 * Exit 0 success, 1 failure (said on stderr), 2 usage.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lcm/wt_lcm_link.h"
#include "lcm/wt_lcm_log.h"
#include "wt_lcm_fill.h"
#include "wt_test.h"

#define SEED 424242u

/* ------------------------------------------------------------ JSON */
static void j_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; ++s) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}
/* %.17g round-trips a double; ".0" keeps integral values (and -0) floats in JSON */
static void j_d(FILE *f, double v)
{
    char b[40];
    snprintf(b, sizeof b, "%.17g", v);
    fputs(b, f);
    if (!strpbrk(b, ".en")) fputs(".0", f);
}
static void j_dv(FILE *f, const double *v, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; ++i) { if (i) fputc(',', f); j_d(f, v[i]); }
    fputc(']', f);
}
static void j_bv(FILE *f, const bool *v, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; ++i) fprintf(f, "%s%s", i ? "," : "", v[i] ? "true" : "false");
    fputc(']', f);
}
static void j_iv(FILE *f, const int32_t *v, int n)
{
    fputc('[', f);
    for (int i = 0; i < n; ++i) fprintf(f, "%s%" PRId32, i ? "," : "", v[i]);
    fputc(']', f);
}
#define KI(name, v) fprintf(f, "\"" name "\":%" PRId64 ",", (int64_t)(v))
#define KB(name, v) fprintf(f, "\"" name "\":%s,", (v) ? "true" : "false")
#define KD(name, v) (fprintf(f, "\"" name "\":"), j_d(f, v), fputc(',', f))
#define KDV(name, v, n) (fprintf(f, "\"" name "\":"), j_dv(f, v, n), fputc(',', f))
#define KBV(name, v, n) (fprintf(f, "\"" name "\":"), j_bv(f, v, n), fputc(',', f))
#define KIV(name, v, n) (fprintf(f, "\"" name "\":"), j_iv(f, v, n), fputc(',', f))
#define KS(name, v) (fprintf(f, "\"" name "\":"), j_str(f, v), fputc(',', f))

/* One JSON line: {"channel":…,"type":"weldtrack.X_t","fields":{…}} with every
 * field under its .lcm name, arrays in full (6 entries). */
static void json_msg(FILE *f, wt_lcm_kind k, const void *msg)
{
    fprintf(f, "{\"channel\":\"%s\",\"type\":\"weldtrack.%s_t\",\"fields\":{", wt_lcm_channel(k),
            wt_lcm_kind_name(k));
    switch (k) {
    case WT_LCM_JOINT_STATE: {
        const wt_lcm_joint_state *m = msg;
        KI("utime", m->utime); KI("seq", m->seq); KI("cmd_seq", m->cmd_seq); KI("n_joints", m->n_joints);
        KIV("enc_counts", m->enc_counts, 6); KDV("q", m->q, 6); KDV("qd", m->qd, 6);
        KDV("current_A", m->current_A, 6); KB("has_tool_force", m->has_tool_force);
        KDV("tool_force_N", m->tool_force_N, 3); KD("normal_force_N", m->normal_force_N);
        break;
    }
    case WT_LCM_MOTOR_CMD: {
        const wt_lcm_motor_cmd *m = msg;
        KI("utime", m->utime); KI("seq", m->seq); KI("n_joints", m->n_joints);
        KDV("voltage_V", m->voltage_V, 6); KBV("saturated", m->saturated, 6); KBV("brake", m->brake, 6);
        KB("arc_on", m->arc_on);
        break;
    }
    case WT_LCM_CTRL_CMD: {
        const wt_lcm_ctrl_cmd *m = msg;
        KI("utime", m->utime); KI("seq", m->seq); KI("cmd", m->cmd); KI("job_size", m->job_size);
        fprintf(f, "\"job\":[");
        for (int i = 0; i < m->job_size; ++i) fprintf(f, "%s%u", i ? "," : "", (unsigned)m->job[i]);
        fprintf(f, "],");
        break;
    }
    case WT_LCM_CTRL_STATUS: {
        const wt_lcm_ctrl_status *m = msg;
        KI("utime", m->utime); KI("seq", m->seq); KI("state", m->state); KI("phase", m->phase);
        KI("reason", m->reason); KI("reason_joint", m->reason_joint); KD("reason_value", m->reason_value);
        KS("reason_text", m->reason_text); KI("last_cmd_seq", m->last_cmd_seq);
        KD("cycle_last_us", m->cycle_last_us); KD("cycle_max_us", m->cycle_max_us);
        KD("cycle_p99_us", m->cycle_p99_us); KI("deadline_misses", m->deadline_misses); KI("cycles", m->cycles);
        KI("ik_iterations", m->ik_iterations); KDV("track_err_pos_m", m->track_err_pos_m, 3);
        KB("has_orientation", m->has_orientation); KDV("track_err_rot_rad", m->track_err_rot_rad, 3);
        KD("travel_speed_mps", m->travel_speed_mps); KD("travel_speed_set_mps", m->travel_speed_set_mps);
        KI("n_joints", m->n_joints); KBV("saturated", m->saturated, 6); KBV("brake", m->brake, 6);
        KB("arc_on", m->arc_on); KD("seam_s_m", m->seam_s_m); KD("seam_length_m", m->seam_length_m);
        KD("force_N", m->force_N); KD("force_set_N", m->force_set_N);
        KI("sensor_missing", m->sensor_missing); KI("sensor_bad", m->sensor_bad);
        KI("cmd_rejected", m->cmd_rejected); KI("lockstep_timeouts", m->lockstep_timeouts);
        KI("joint_state_lost", m->joint_state_lost); KI("joint_state_stale", m->joint_state_stale);
        break;
    }
    case WT_LCM_SETPOINT: {
        const wt_lcm_setpoint *m = msg;
        KI("utime", m->utime); KI("seq", m->seq); KI("cycle", m->cycle); KI("joint_state_seq", m->joint_state_seq);
        KI("state", m->state); KI("phase", m->phase); KB("arc_on", m->arc_on); KD("s_m", m->s_m);
        KDV("pos_des_m", m->pos_des_m, 3); KDV("rot_des_rad", m->rot_des_rad, 3);
        KDV("vel_des_mps", m->vel_des_mps, 3); KDV("omega_des_radps", m->omega_des_radps, 3);
        KDV("pos_act_m", m->pos_act_m, 3); KDV("rot_act_rad", m->rot_act_rad, 3);
        KDV("vel_act_mps", m->vel_act_mps, 3); KDV("omega_act_radps", m->omega_act_radps, 3);
        KDV("err_pos_m", m->err_pos_m, 3); KDV("err_rot_rad", m->err_rot_rad, 3);
        KD("travel_speed_mps", m->travel_speed_mps); KD("travel_speed_set_mps", m->travel_speed_set_mps);
        KI("ik_iterations", m->ik_iterations); KD("exec_us", m->exec_us); KD("force_N", m->force_N);
        KD("force_set_N", m->force_set_N); KI("n_joints", m->n_joints); KDV("q_est", m->q_est, 6);
        KDV("qd_est", m->qd_est, 6); KDV("voltage_V", m->voltage_V, 6); KBV("saturated", m->saturated, 6);
        break;
    }
    case WT_LCM_HEARTBEAT: {
        const wt_lcm_heartbeat *m = msg;
        KI("utime", m->utime); KI("seq", m->seq); KS("sender", m->sender);
        KI("period_us", m->period_us); KI("timeout_us", m->timeout_us);
        break;
    }
    default: break;
    }
    /* drop the trailing comma: rewrite as a dummy-free close */
    fseek(f, -1, SEEK_CUR);
    fputs("}}\n", f);
}

static int fail(const char *what, int st)
{
    fprintf(stderr, "wt_lcm_tool: %s: %s\n", what, strerror(-st));
    return 1;
}

/* The message sequence shared by write-log and publish: N of each kind,
 * interleaved, seq 1..N per kind. */
static void make_msg(wt_rng *g, int i, wt_lcm_kind *k, wt_lcm_any *m)
{
    *k = (wt_lcm_kind)(i % WT_LCM_KIND_COUNT);
    wt_lcm_fill_random(g, *k, m);
    wt_lcm_msg_set_seq(*k, m, 1 + i / WT_LCM_KIND_COUNT);
}

static int cmd_write_log(const char *path, const char *expect, int n)
{
    wt_lcm_log *log;
    int st = wt_lcm_log_open(&log, path);
    if (st) return fail(path, st);
    FILE *ex = fopen(expect, "w");
    if (!ex) return fail(expect, -errno);
    wt_rng g;
    wt_rng_seed(&g, SEED);
    const int64_t t0 = wt_wall_us();
    for (int i = 0; i < n * WT_LCM_KIND_COUNT; ++i) {
        wt_lcm_kind k;
        wt_lcm_any m;
        make_msg(&g, i, &k, &m);
        st = wt_lcm_log_write(log, k, &m, t0 + 1000 * i); /* 1 ms apart: logplayer's pace */
        if (st) return fail("write", st);
        json_msg(ex, k, &m);
    }
    fclose(ex);
    st = wt_lcm_log_close(log);
    if (st) return fail("close", st);
    return 0;
}

static int cmd_publish(const char *url, const char *expect, int n)
{
    wt_lcm_link *l;
    int st = wt_lcm_link_open(&l, url, 0);
    if (st) return fail(url, st);
    FILE *ex = fopen(expect, "w");
    if (!ex) return fail(expect, -errno);
    wt_rng g;
    wt_rng_seed(&g, SEED);
    for (int i = 0; i < n * WT_LCM_KIND_COUNT; ++i) {
        wt_lcm_kind k;
        wt_lcm_any m;
        make_msg(&g, i, &k, &m);
        int64_t seq;
        st = wt_lcm_publish(l, k, &m, &seq);
        if (st) return fail("publish", st);
        wt_lcm_msg_set_seq(k, &m, seq);
        json_msg(ex, k, &m);
        const struct timespec ts = {0, 1000000};
        nanosleep(&ts, NULL);
    }
    fclose(ex);
    wt_lcm_link_close(l);
    return 0;
}

/* The C reader against EXPECT: same events, same JSON text. */
static int cmd_read_log(const char *path, const char *expect)
{
    wt_lcm_logr *r;
    int st = wt_lcm_logr_open(&r, path);
    if (st) return fail(path, st);
    FILE *ex = fopen(expect, "r");
    if (!ex) return fail(expect, -errno);
    static char want[1 << 16], got[1 << 16];
    wt_lcm_log_event ev;
    int n = 0;
    while ((st = wt_lcm_logr_next(r, &ev)) == 1) {
        if (!strcmp(ev.channel, "WT_TEST_PROBE")) continue; /* run.sh's readiness probe */
        if (ev.kind < 0 || ev.decode_status != 0) {
            fprintf(stderr, "wt_lcm_tool: event %d on %s: kind %d, decode %d\n", n, ev.channel, ev.kind,
                    ev.decode_status);
            return 1;
        }
        FILE *mf = fmemopen(got, sizeof got, "w+");
        json_msg(mf, (wt_lcm_kind)ev.kind, &ev.msg);
        fputc('\0', mf);
        fclose(mf);
        if (!fgets(want, sizeof want, ex) || strcmp(want, got) != 0) {
            fprintf(stderr, "wt_lcm_tool: event %d differs:\n got  %s want %s", n, got, want);
            return 1;
        }
        ++n;
    }
    if (fgets(want, sizeof want, ex)) {
        fprintf(stderr, "wt_lcm_tool: the log ends after %d events, more expected\n", n);
        return 1;
    }
    wt_lcm_logr_close(r);
    fclose(ex);
    printf("read-log: %d events decode and match\n", n);
    return 0;
}

/* ------------------------------------------------------------ lockstep */
#define DT_S 0.001

static int cmd_sim(const char *url, int idle_ms)
{
    wt_lcm_link *l;
    int st = wt_lcm_link_open(&l, url, WT_LCM_BIT(WT_LCM_MOTOR_CMD));
    if (st) return fail(url, st);
    wt_lcm_joint_state js;
    memset(&js, 0, sizeof js);
    long answered = 0;
    for (;;) {
        wt_lcm_motor_cmd c;
        st = wt_lcm_lockstep_wait_cmd(l, &c, (int64_t)idle_ms * 1000);
        if (st == -ETIMEDOUT) break;
        if (st) return fail("wait_cmd", st);
        /* the plant: an integrator, q += dt·u (a stand-in for the simulator) */
        js.n_joints = c.n_joints;
        js.utime += (int64_t)(DT_S * 1e6);
        for (int i = 0; i < c.n_joints; ++i) {
            js.q[i] = js.q[i] + DT_S * c.voltage_V[i];
            js.qd[i] = c.voltage_V[i];
            js.enc_counts[i] = (int32_t)(js.q[i] * 1000.0);
        }
        st = wt_lcm_lockstep_reply(l, &js, NULL);
        if (st) return fail("reply", st);
        ++answered;
    }
    wt_lcm_rx_stats rs;
    wt_lcm_rx_stats_get(l, WT_LCM_MOTOR_CMD, &rs);
    printf("sim: answered %ld commands; rx lost %" PRIu64 " out_of_order %" PRIu64 " invalid %" PRIu64 "\n",
           answered, rs.lost, rs.out_of_order, rs.invalid);
    wt_lcm_link_close(l);
    return answered > 0 ? 0 : 1;
}

static int cmp_i64(const void *a, const void *b)
{
    const int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return x < y ? -1 : x > y;
}

static int cmd_ctrl(const char *url, int steps, int timeout_ms, int startup_ms)
{
    wt_lcm_link *l;
    int st = wt_lcm_link_open(&l, url, WT_LCM_BIT(WT_LCM_JOINT_STATE));
    if (st) return fail(url, st);
    wt_lcm_motor_cmd c;
    memset(&c, 0, sizeof c);
    c.n_joints = 6;
    wt_lcm_joint_state js, prev;
    /* start-up: the simulator may not listen yet; retry short exchanges */
    const int64_t t_start = wt_mono_us();
    for (;;) {
        st = wt_lcm_lockstep_exchange(l, &c, &prev, 50000, NULL);
        if (st == 0) break;
        if (st != -ETIMEDOUT) return fail("exchange", st);
        if (wt_mono_us() - t_start > (int64_t)startup_ms * 1000) {
            fprintf(stderr, "wt_lcm_tool: ctrl: no simulator answered within %d ms (%s)\n", startup_ms,
                    strerror(ETIMEDOUT));
            return 1;
        }
    }
    int64_t *rtt = calloc((size_t)steps, sizeof *rtt);
    if (!rtt) return fail("calloc", -ENOMEM);
    for (int s = 0; s < steps; ++s) {
        for (int i = 0; i < 6; ++i) c.voltage_V[i] = (double)((s * 7 + i * 3) % 23) - 11.0;
        int64_t k;
        const int64_t t0 = wt_mono_us();
        st = wt_lcm_lockstep_exchange(l, &c, &js, (int64_t)timeout_ms * 1000, &k);
        rtt[s] = wt_mono_us() - t0;
        if (st) {
            fprintf(stderr, "wt_lcm_tool: ctrl: step %d (cmd seq %" PRId64 "): %s\n", s, k, strerror(-st));
            return 1;
        }
        /* the reply is the plant after exactly this command */
        if (js.cmd_seq != k || js.n_joints != 6) {
            fprintf(stderr, "wt_lcm_tool: ctrl: reply cmd_seq %" PRId64 " for %" PRId64 "\n", js.cmd_seq, k);
            return 1;
        }
        for (int i = 0; i < 6; ++i) {
            const double want = prev.q[i] + DT_S * c.voltage_V[i];
            if (js.q[i] != want || js.qd[i] != c.voltage_V[i]) {
                fprintf(stderr, "wt_lcm_tool: ctrl: step %d joint %d: q %.17g, want %.17g\n", s, i, js.q[i], want);
                return 1;
            }
        }
        if (js.utime != prev.utime + 1000) {
            fprintf(stderr, "wt_lcm_tool: ctrl: step %d: sim time %" PRId64 " after %" PRId64 "\n", s, js.utime,
                    prev.utime);
            return 1;
        }
        prev = js;
    }
    wt_lcm_lockstep_stats ls;
    wt_lcm_lockstep_stats_get(l, &ls);
    wt_lcm_rx_stats rs;
    wt_lcm_rx_stats_get(l, WT_LCM_JOINT_STATE, &rs);
    qsort(rtt, (size_t)steps, sizeof *rtt, cmp_i64);
    printf("ctrl: %d lockstep exchanges ok; round trip us: min %" PRId64 " p50 %" PRId64 " p99 %" PRId64
           " max %" PRId64 "; rx lost %" PRIu64 " out_of_order %" PRIu64 " invalid %" PRIu64 "; timeouts %" PRIu64
           "\n",
           steps, rtt[0], rtt[steps / 2], rtt[(steps * 99) / 100], rtt[steps - 1], rs.lost, rs.out_of_order,
           rs.invalid, ls.timeouts);
    free(rtt);
    const int bad = rs.lost != 0 || rs.out_of_order != 0 || rs.invalid != 0;
    wt_lcm_link_close(l);
    return bad ? 1 : 0;
}

static int usage(void)
{
    fprintf(stderr, "usage: wt_lcm_tool write-log FILE EXPECT [N] | publish URL EXPECT [N] | read-log FILE EXPECT\n"
                    "       | sim URL [IDLE_MS] | ctrl URL STEPS TIMEOUT_MS [STARTUP_MS]\n");
    return 2;
}

int main(int argc, char **argv)
{
    if (argc < 3) return usage();
    const char *c = argv[1];
    if (!strcmp(c, "write-log") && argc >= 4) return cmd_write_log(argv[2], argv[3], argc > 4 ? atoi(argv[4]) : 20);
    if (!strcmp(c, "publish") && argc >= 4) return cmd_publish(argv[2], argv[3], argc > 4 ? atoi(argv[4]) : 20);
    if (!strcmp(c, "read-log") && argc == 4) return cmd_read_log(argv[2], argv[3]);
    if (!strcmp(c, "sim")) return cmd_sim(argv[2], argc > 3 ? atoi(argv[3]) : 1000);
    if (!strcmp(c, "ctrl") && argc >= 5 && atoi(argv[3]) >= 1)
        return cmd_ctrl(argv[2], atoi(argv[3]), atoi(argv[4]), argc > 5 ? atoi(argv[5]) : 5000);
    return usage();
}
