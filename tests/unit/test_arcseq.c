/* Arc sequencing (firmware/wt_arcseq.h) in closed loop with the power
 * source (sim/wt_arc.h, ripple 15 A): strike with run-in, ignition from the
 * measured current, the weld, crater fill at its reduced wire feed (the
 * source's current settles to k·crater_wfs), burnback, off — each step's
 * duration as configured; failed strikes retried (the source's injected
 * fail_strikes), ignition failure after the retries; the arc lost during
 * the weld (no surface below the torch) a fault within lost_s; no false
 * loss over 20 s of ripple; bad configurations refused. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wt_arc.h"
#include "wt_arcseq.h"

#define DT 1e-3

typedef struct {
    wt_arc arc;
    wt_arcseq seq;
    double t;
    double i_last_true;
    wt_arc_meas m; /* the source's last measurement */
} rig_t;

static void rig(rig_t *r, unsigned fail_strikes, double ripple)
{
    wt_arc_cfg ac;
    wt_arc_cfg_default(&ac, 8.0 / 60.0, 22.0, 0.015);
    ac.fail_strikes = fail_strikes;
    ac.ripple_A = ripple;
    assert_int_equal(wt_arc_init(&r->arc, &ac, NULL, 0), 0);
    wt_arcseq_cfg sc;
    wt_arcseq_cfg_default(&sc, 8.0f / 60.0f, 22.0f);
    assert_int_equal(wt_arcseq_init(&r->seq, &sc), WT_OK);
    r->t = 0;
    memset(&r->m, 0, sizeof r->m);
}

/* Run until the sequencer is in `until` (or time_s passes); ctwd NaN after t_lose. */
static void run(rig_t *r, wt_arcseq_step_id until, double time_s, double t_lose)
{
    wt_arc_meas *m = &r->m;
    double t_end = r->t + time_s;
    while (r->t < t_end && r->seq.step != until) {
        wt_arcseq_out o;
        wt_arcseq_step(&r->seq, (float)DT, (float)m->current_A, &o);
        if (r->seq.step == until) break; /* the source keeps the last step's state */
        wt_arc_cmd c = {o.mode == 1 ? WT_ARC_WELD : WT_ARC_OFF, o.wfs_m_s, o.voltage_V};
        wt_arc_step(&r->arc, DT, r->t >= t_lose ? NAN : 0.015, &c, m);
        r->i_last_true = m->current_true_A;
        r->t += DT;
    }
}

static void test_sequence(void **st)
{
    (void)st;
    rig_t r;
    rig(&r, 0, 0.0);
    wt_arcseq_out o;
    wt_arcseq_step(&r.seq, (float)DT, 0.0f, &o);
    assert_int_equal(o.mode, 0); /* idle: off */
    assert_int_equal(wt_arcseq_end(&r.seq), WT_E_STATE);
    assert_int_equal(wt_arcseq_strike(&r.seq), WT_OK);
    assert_int_equal(wt_arcseq_strike(&r.seq), WT_E_STATE);
    run(&r, WT_ARC_WELDING, 1.0, 1e9);
    assert_int_equal(r.seq.step, WT_ARC_WELDING);
    /* the source ignites after 20 ms, the sequencer confirms 10 ms of current */
    printf("  strike %.3f s\n", r.seq.dur_s[WT_ARC_STRIKE]);
    assert_true(fabs(r.seq.dur_s[WT_ARC_STRIKE] - 0.031) < 2.5e-3);
    run(&r, WT_ARC_FAULT, 1.0, 1e9);
    assert_int_equal(r.seq.step, WT_ARC_WELDING);
    assert_true(fabs(r.i_last_true - 248.0) < 1e-3);
    assert_int_equal(wt_arcseq_end(&r.seq), WT_OK);
    run(&r, WT_ARC_BURNBACK, 1.0, 1e9);
    /* crater fill: 0.3 s at 70 % wire: the current 20 τ later on k·0.7·wfs */
    assert_true(fabs(r.seq.dur_s[WT_ARC_CRATER] - 0.3) < 1.5e-3);
    assert_true(fabs(r.i_last_true - 0.7 * 248.0) < 1e-3);
    run(&r, WT_ARC_DONE, 1.0, 1e9);
    assert_int_equal(r.seq.step, WT_ARC_DONE);
    assert_true(fabs(r.seq.dur_s[WT_ARC_BURNBACK] - 0.05) < 1.5e-3);
    assert_true(r.i_last_true < 248.0 * 0.7); /* the wire stopped: falling */
    wt_arcseq_step(&r.seq, (float)DT, 0.0f, &o);
    assert_int_equal(o.mode, 0);
    assert_int_equal(r.seq.strikes, 1);
    assert_true(wt_arcseq_step_str(WT_ARC_CRATER)[0] == 'c');
}

static void test_retry(void **st)
{
    (void)st;
    rig_t r;
    rig(&r, 2, 15.0);
    assert_int_equal(wt_arcseq_strike(&r.seq), WT_OK);
    run(&r, WT_ARC_WELDING, 5.0, 1e9);
    assert_int_equal(r.seq.step, WT_ARC_WELDING);
    assert_int_equal(r.seq.strikes, 3);
    assert_int_equal(r.arc.strikes, 3);
    assert_true(fabs(r.seq.dur_s[WT_ARC_RETRY_OFF] - 0.4) < 2.5e-3);
    /* all strikes fail: the fault after 1 + retries strikes */
    rig(&r, 5, 15.0);
    assert_int_equal(wt_arcseq_strike(&r.seq), WT_OK);
    run(&r, WT_ARC_FAULT, 5.0, 1e9);
    assert_int_equal(r.seq.step, WT_ARC_FAULT);
    assert_int_equal(r.seq.why, WT_ARCSEQ_IGNITION_FAILED);
    assert_int_equal(r.seq.strikes, 3);
    assert_true(fabs(r.t - (3 * 0.5 + 2 * 0.2)) < 5e-3);
    wt_arcseq_abort(&r.seq);
    assert_int_equal(r.seq.step, WT_ARC_FAULT); /* a fault stays */
}

static void test_arc_lost(void **st)
{
    (void)st;
    rig_t r;
    rig(&r, 0, 15.0);
    assert_int_equal(wt_arcseq_strike(&r.seq), WT_OK);
    run(&r, WT_ARC_FAULT, 20.0, 1e9); /* 20 s of ripple: no false loss */
    assert_int_equal(r.seq.step, WT_ARC_WELDING);
    double t_lose = r.t;
    run(&r, WT_ARC_FAULT, 1.0, t_lose);
    assert_int_equal(r.seq.step, WT_ARC_FAULT);
    assert_int_equal(r.seq.why, WT_ARCSEQ_ARC_LOST);
    printf("  arc lost detected %.1f ms after the loss\n", (r.t - t_lose) * 1e3);
    assert_true(r.t - t_lose <= 0.05 + 2.5e-3);
    /* an abort in the weld: off at once */
    rig(&r, 0, 0.0);
    assert_int_equal(wt_arcseq_strike(&r.seq), WT_OK);
    run(&r, WT_ARC_WELDING, 1.0, 1e9);
    wt_arcseq_abort(&r.seq);
    wt_arcseq_out o;
    wt_arcseq_step(&r.seq, (float)DT, 200.0f, &o);
    assert_int_equal(o.mode, 0);
    assert_int_equal(r.seq.step, WT_ARC_DONE);
}

static void test_cfg(void **st)
{
    (void)st;
    wt_arcseq s;
    wt_arcseq_cfg c, b;
    wt_arcseq_cfg_default(&c, 0.1333f, 22.0f);
    assert_int_equal(wt_arcseq_init(&s, &c), WT_OK);
    b = c, b.voltage_V = 220.0f;
    assert_int_equal(wt_arcseq_init(&s, &b), WT_E_ARG);
    b = c, b.crater_s = NAN;
    assert_int_equal(wt_arcseq_init(&s, &b), WT_E_NONFINITE);
    b = c, b.retries = 11;
    assert_int_equal(wt_arcseq_init(&s, &b), WT_E_ARG);
    b = c, b.wfs_m_s = 8.0f; /* m/min typed as m/s */
    assert_int_equal(wt_arcseq_init(&s, &b), WT_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sequence),
        cmocka_unit_test(test_retry),
        cmocka_unit_test(test_arc_lost),
        cmocka_unit_test(test_cfg),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
