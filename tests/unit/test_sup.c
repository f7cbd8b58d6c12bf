/* The supervisor's life cycle (host/run/sup.c) over a scripted transport
 * defined here: the fourth transport, one table of ops in this file, nothing
 * else. The fake controller answers commands like wt_ctl does (ENABLE ->
 * READY, START -> TRACKING or a refusal, STOP -> STOPPING -> READY), its
 * clock advances 0.1 s per poll, and each case scripts one ending: completed,
 * stopped at --duration, refused, aborted, fault, timeout, interrupted, a
 * dead controller, a silent one, a failed open: every end state of docs/run.md.
 * Each case is a fresh supervisor in the same process (all its state is in
 * its wt_sup). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run/sup.h"
#include "wt_reason.h"
#include "wt_test.h"

typedef enum { END_COMPLETE, END_REFUSE, END_ABORT, END_FAULT, END_NEVER, END_DIE, END_SILENT, END_SIGINT } fake_end;

typedef struct {
    fake_end end;
    double end_t;              /* controller time of the scripted event */
    int fail_open;
    /* the fake controller */
    wt_sup_status st;
    int stopping_polls;
    int polls;
    /* what the supervisor did */
    int sent[4];
    uint32_t last_seq;
    int records;
    int finished, closed;
    wt_sup *sup;
} fake_t;

static fake_t g_fake; /* the script of the current case (a test fixture, not production state) */

static int f_open(wt_sup *s, void **tr)
{
    *tr = &g_fake;
    g_fake.sup = s;
    if (g_fake.fail_open) {
        wt_sup_error(s, "fake: cannot open");
        return -1;
    }
    g_fake.st.state = WT_CTL_DISABLED;
    g_fake.st.can_enable = 1;
    g_fake.st.length_m = 0.05;
    return 0;
}

static void set_reason(fake_t *f, wt_ctl_reason r)
{
    f->st.reason = r;
    wt_reason_text(r, -1, 0.0021, f->st.reason_text, sizeof f->st.reason_text);
}

static int f_send(void *tr, wt_sup_cmd cmd, uint32_t seq)
{
    fake_t *f = tr;
    ++f->sent[cmd];
    assert_true(seq == f->last_seq + 1); /* consecutive sequence numbers */
    f->last_seq = seq;
    f->st.ack = seq;
    if (cmd == WT_SUP_ENABLE && f->st.state == WT_CTL_DISABLED) f->st.state = WT_CTL_READY;
    else if (cmd == WT_SUP_START && f->end == END_REFUSE) set_reason(f, WT_R_UNREACHABLE);
    else if (cmd == WT_SUP_START) f->st.state = WT_CTL_TRACKING;
    else if (cmd == WT_SUP_STOP && f->st.state == WT_CTL_TRACKING) {
        f->st.state = WT_CTL_STOPPING;
        set_reason(f, WT_R_STOP_CMD);
    }
    return 0;
}

static int f_poll(void *tr, wt_sup_status *st)
{
    fake_t *f = tr;
    ++f->polls;
    if (f->end == END_SILENT) return 0;
    f->st.t_s += 0.1;
    if (f->st.state == WT_CTL_TRACKING || f->st.state == WT_CTL_STOPPING) f->st.s_m += 0.001;
    if (f->st.state == WT_CTL_STOPPING && ++f->stopping_polls > 3) f->st.state = WT_CTL_READY;
    if (f->st.state == WT_CTL_TRACKING && f->st.t_s > f->end_t) {
        switch (f->end) {
        case END_COMPLETE: f->st.state = WT_CTL_READY; break;
        case END_ABORT: f->st.state = WT_CTL_STOPPING; set_reason(f, WT_R_TRACKING_ERROR); break;
        case END_FAULT: f->st.state = WT_CTL_FAULT; set_reason(f, WT_R_SENSOR_TIMEOUT); break;
        case END_DIE: wt_sup_lost(f->sup, WT_SUP_CONTROLLER, "weldtrack ctrl (pid 1) was killed by signal 9 (Killed)"); return -1;
        case END_SIGINT: raise(SIGINT); break;
        default: break;
        }
    }
    *st = f->st;
    return 1;
}

static int f_finish(void *tr)
{
    ((fake_t *)tr)->finished = 1;
    return 0;
}

static void f_close(void *tr) { ((fake_t *)tr)->closed = 1; }

static const wt_transport fake_transport = {
    .name = "fake",
    .summary = "a scripted controller (tests/unit/test_sup.c)",
    .first_status_s = 0.2,
    .silence_s = 0.2,
    .open = f_open,
    .poll = f_poll,
    .send = f_send,
    .finish = f_finish,
    .close = f_close,
};

/* One run of the supervisor over the fake; the summary in *sum. */
static void run_case(fake_end end, double end_t, double duration_s, wt_run_summary *sum)
{
    memset(&g_fake, 0, sizeof g_fake);
    g_fake.end = end;
    g_fake.end_t = end_t;
    g_fake.fail_open = end == END_NEVER && end_t < 0;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_run_opts o;
    wt_run_opts_default(&o);
    o.transport = &fake_transport;
    o.quiet = 1;
    o.duration_s = duration_s;
    wt_host_job hj;
    memset(&hj, 0, sizeof hj);
    hj.duration_s = 5.0;
    hj.length_m = 0.05;
    wt_sup *s = malloc(sizeof *s);
    assert_non_null(s);
    wt_sup_init(s, &d, &o, &hj);
    assert_int_equal(wt_sup_run(s), 0);
    *sum = s->sum;
    wt_sup_free(s);
    free(s);
}

static void test_completed(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_COMPLETE, 3.0, 0, &s);
    assert_string_equal(s.status, "completed");
    assert_string_equal(s.reason, "");
    assert_int_equal(s.nfaults, 0);
    assert_int_equal(g_fake.sent[WT_SUP_ENABLE], 1);
    assert_int_equal(g_fake.sent[WT_SUP_START], 1);
    assert_int_equal(g_fake.sent[WT_SUP_STOP], 0);
    assert_true(g_fake.finished && g_fake.closed);
    assert_true(isfinite(s.deadline_misses) && s.deadline_misses == 0); /* from the status */
    assert_true(isnan(s.pos_err_rms_m));                                /* no record: not measured */
}

static void test_stopped_at_duration(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_COMPLETE, 100.0, 2.0, &s);
    assert_string_equal(s.status, "stopped");
    assert_int_equal(g_fake.sent[WT_SUP_STOP], 1);
    assert_int_equal(s.nfaults, 0); /* the supervisor's own stop is no fault */
}

static void test_refused(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_REFUSE, 0, 0, &s);
    assert_string_equal(s.status, "refused");
    assert_non_null(strstr(s.reason, wt_ctl_reason_str(WT_R_UNREACHABLE)));
    assert_int_equal(g_fake.sent[WT_SUP_START], 1);
}

static void test_aborted(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_ABORT, 2.0, 0, &s);
    assert_string_equal(s.status, "aborted");
    assert_int_equal(s.nfaults, 1);
    assert_non_null(strstr(s.faults[0], "(0.0021)"));
    assert_string_equal(s.reason, s.faults[0]); /* the reason: the last fault noted */
}

static void test_fault(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_FAULT, 2.0, 0, &s);
    assert_string_equal(s.status, "fault");
    assert_string_equal(s.reason, wt_ctl_reason_str(WT_R_SENSOR_TIMEOUT));
}

static void test_timeout(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_COMPLETE, 1e9, 0, &s); /* never ends: the limit is the job's 5 s + 75 s */
    assert_string_equal(s.status, "timeout");
    assert_non_null(strstr(s.reason, "80 s of simulated time"));
}

static void test_interrupted(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_SIGINT, 1.0, 0, &s);
    assert_string_equal(s.status, "interrupted");
    assert_non_null(strstr(s.reason, "signal 2"));
    assert_true(g_fake.finished); /* the records are still collected */
}

static void test_controller_lost(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_DIE, 1.0, 0, &s);
    assert_string_equal(s.status, "fault");
    assert_non_null(strstr(s.reason, "killed by signal 9"));
    assert_int_equal(s.nfaults, 1);
}

static void test_silent(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_SILENT, 0, 0, &s);
    assert_string_equal(s.status, "fault");
    assert_non_null(strstr(s.reason, "no status from the controller"));
    assert_int_equal(g_fake.sent[WT_SUP_ENABLE], 0);
}

static void test_open_fails(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_NEVER, -1, 0, &s);
    assert_string_equal(s.status, "error");
    assert_string_equal(s.reason, "fake: cannot open");
    assert_false(g_fake.finished); /* nothing to finish */
    assert_true(g_fake.closed);
}

static void test_fault_dedup(void **state)
{
    (void)state;
    wt_run_summary s;
    run_case(END_ABORT, 2.0, 0, &s);
    /* the same text noted again, and more than the summary keeps: no duplicate, at most 8 */
    wt_sup sup;
    memset(&sup, 0, sizeof sup);
    sup.sum = s;
    wt_sup_note_fault(&sup, s.faults[0]);
    assert_int_equal(sup.sum.nfaults, 1);
    char t[sizeof sup.sum.faults[0] + 64];
    for (int i = 0; i < 20; ++i) {
        snprintf(t, sizeof t, "fault %d", i);
        wt_sup_note_fault(&sup, t);
    }
    assert_int_equal(sup.sum.nfaults, WT_RUN_MAX_FAULTS);
    memset(t, 'x', sizeof t - 1); /* longer than a fault's slot */
    t[sizeof t - 1] = '\0';
    sup.sum.nfaults = 0;
    wt_sup_note_fault(&sup, t); /* long: cut with "..." */
    assert_int_equal(strlen(sup.sum.faults[0]), sizeof sup.sum.faults[0] - 1);
    assert_string_equal(sup.sum.faults[0] + sizeof sup.sum.faults[0] - 4, "...");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_completed),       cmocka_unit_test(test_stopped_at_duration),
        cmocka_unit_test(test_refused),         cmocka_unit_test(test_aborted),
        cmocka_unit_test(test_fault),           cmocka_unit_test(test_timeout),
        cmocka_unit_test(test_interrupted),     cmocka_unit_test(test_controller_lost),
        cmocka_unit_test(test_silent),          cmocka_unit_test(test_open_fails),
        cmocka_unit_test(test_fault_dedup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
