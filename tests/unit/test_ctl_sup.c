/* Supervision in every motion phase, in closed loop with the simulated arm
 * (tests/support/wt_loop.h: wt_ctl + hal/sim + the ODE arm, the simulator's
 * truth): a frozen or a jumping encoder on each joint of the rtt and the
 * ur5, injected in each phase — approach, arc start, weld, arc end,
 * STOPPING, QUICK_STOP (and, for pp_gantry in force mode, contact and the
 * force-controlled weld) — must bring the arm to the safe state (0 V, brakes,
 * arc off) within the documented number of cycles, with the true TCP never
 * more than 5 mm from its reference and the arc off from the detection on.
 *
 * Each case starts from the exact state of a nominal run: the nominal run
 * forks at each phase's checkpoint and the child injects the fault and
 * reports back through a pipe (the parent's run goes on untouched).
 *
 * Bounds asserted (firmware/wt_ctl.h, "Supervision"; docs/controller.md):
 *  - a jump of at least 2× the tolerance: detected in the cycle that reads it;
 *  - a frozen count: detected within WT_TEST_FREEZE_CYCLES of the moment the
 *    joint's true motion, summed with the check's leak (enc_window_s),
 *    exceeds the threshold by 2 counts (quantisation); a joint that does not
 *    move that much is not detected, and is never wrong by more than that;
 *  - the safe state (FAULT: 0 V, brakes, arc off) in the cycle of the
 *    detection;
 *  - the true TCP within 5 mm of the controller's reference throughout;
 *  - never a fault in the nominal runs (the margins are printed). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "wt_loop.h"
#include "wt_test.h"

#define WT_TEST_FREEZE_CYCLES 2    /* detection after the true motion passed the threshold */
#define WT_TEST_TCP_MAX_M 5e-3     /* true TCP to its reference */
#define CHILD_CYCLES 800           /* a case runs at most this long after the injection */

typedef enum { K_FREEZE = 0, K_JUMP_BIG, K_JUMP_SMALL, K_KIND_COUNT } fault_kind;
static const char *const KIND_NAME[] = { "freeze", "jump", "jump<tol" };

/* What a case reports. */
typedef struct {
    int ran;
    int detect;           /* cycles from the injection to the first fault/abort (-1: none) */
    int moved_at;         /* cycles until the leaky sum of the joint's true motion (what the check
                             sees of a frozen count) passed the threshold + 2 counts (-1: never) */
    int safe;             /* cycles until 0 V + brakes + arc off (-1: never) */
    int arc_after;        /* the arc was on after the detection */
    double tcp_max_m;     /* true TCP to its reference, max over the case */
    double moved_max;     /* the joint's largest true motion since the injection, rad | m */
    double theta_counts;  /* the encoder check's threshold at the injection, counts */
    int reason;           /* the status reason at the end */
    int state;
} case_out;

typedef struct {
    const char *name;
    wt_loop_job job;
    int stop_after;       /* weld cycles before the nominal run's STOP (0: weld to the end) */
} scenario;

/* A checkpoint: where in the nominal run the faults are injected. */
typedef enum { CP_APPROACH = 0, CP_ARC_START, CP_CONTACT, CP_WELD, CP_ARC_END, CP_STOPPING, CP_QUICK_STOP,
               CP_QS_APPROACH, CP_COUNT } checkpoint;
static const char *const CP_NAME[] = { "approach", "arc-start", "contact", "weld", "arc-end", "stopping",
                                       "quick-stop", "qstop@appr" };

static int safe_outputs(const wt_loop *L)
{
    const hal_outputs *o = &L->hs.last_out;
    if (o->brake != (1u << L->d.robot.n) - 1u || o->arc_on) return 0;
    for (int j = 0; j < L->d.robot.n; ++j)
        if (!(o->u_V[j] == 0.0f)) return 0;
    return 1;
}

static double true_q(const wt_loop *L, int j)
{
    wt_sim_truth tr;
    wt_sim_truth_get(L->sim, &tr);
    return tr.q[j];
}

/* The child: inject, run, report. */
static case_out run_case(wt_loop *L, int j, fault_kind k, hal_cmd_kind cmd_first, int pre_cycles)
{
    case_out o;
    memset(&o, 0, sizeof o);
    o.ran = 1;
    o.detect = o.moved_at = o.safe = -1;
    if (cmd_first != HAL_CMD_NONE) wt_loop_push(L, cmd_first);
    for (int i = 0; i < pre_cycles; ++i) wt_loop_cycle(L);
    const wt_joint *jt = &L->d.robot.j[j];
    const double count = 6.283185307179586 / ((double)jt->motor.encoder_cpr * fabs((double)jt->motor.gear));
    const double q0 = true_q(L, j);
    const double leak = (double)L->c.enc_cfg.leak;
    double S_true = 0.0, q_prev = q0; /* the leaky sum the check sees of a frozen count: the true motion */
    const double theta = (double)L->c.enc_cfg.tol_q[j] + (double)L->c.enc.W[j];
    o.theta_counts = theta / count;
    if (k == K_FREEZE) wt_sim_set_encoder_dropout(L->sim, 1u << j, 0);
    else wt_sim_set_encoder_jump(L->sim, j, k == K_JUMP_BIG ? (int64_t)(3.0 * L->cfg.enc_tol_counts) + 1
                                                               : -(int64_t)(0.5 * L->cfg.enc_tol_counts));
    const wt_ctl_reason r0 = L->c.st.reason;
    const int n_cycles = k == K_JUMP_SMALL ? CHILD_CYCLES / 3 : CHILD_CYCLES;
    for (int i = 0; i < n_cycles; ++i) {
        if (wt_loop_cycle(L) < 0) break;
        const double qt = true_q(L, j), moved = fabs(qt - q0);
        if (moved > o.moved_max) o.moved_max = moved;
        S_true = leak * S_true + (qt - q_prev);
        q_prev = qt;
        const double theta_now = (double)L->c.enc_cfg.tol_q[j] + (double)L->c.enc.W[j];
        if (o.moved_at < 0 && fabs(S_true) > theta_now + 2.0 * count) o.moved_at = i;
        if (o.detect < 0 && L->c.st.reason != r0 && L->c.st.reason != WT_R_NONE) o.detect = i;
        if (o.detect >= 0 && L->hs.last_out.arc_on) o.arc_after = 1;
        const double d = wt_loop_tcp_dist(L);
        if (d > o.tcp_max_m) o.tcp_max_m = d;
        if (o.safe < 0 && o.detect >= 0 && safe_outputs(L)) o.safe = i;
        if (o.safe >= 0 && i > o.safe + 100) break; /* braked: watch it stay put a while */
        if (L->c.state == WT_CTL_READY) break;      /* a fault the joint's motion never revealed */
    }
    o.reason = L->c.st.reason;
    o.state = L->c.state;
    return o;
}

/* Fork: the child runs the case from this exact state. */
static case_out fork_case(wt_loop *L, int j, fault_kind k, hal_cmd_kind cmd_first, int pre_cycles)
{
    int fd[2];
    case_out o;
    memset(&o, 0, sizeof o);
    assert_int_equal(pipe(fd), 0);
    fflush(stdout);
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fd[0]);
        const case_out r = run_case(L, j, k, cmd_first, pre_cycles);
        const ssize_t w = write(fd[1], &r, sizeof r);
        _exit(w == (ssize_t)sizeof r ? 0 : 1);
    }
    close(fd[1]);
    const ssize_t rd = read(fd[0], &o, sizeof o);
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    assert_true(rd == (ssize_t)sizeof o && WIFEXITED(status) && WEXITSTATUS(status) == 0);
    return o;
}

typedef struct {
    case_out c[CP_COUNT][WT_MAX_JOINTS][K_KIND_COUNT];
    float nominal_enc_ratio, nominal_follow_ratio;
    double nominal_tcp_max_m;
} results;

static void inject_all(wt_loop *L, results *R, checkpoint cp, hal_cmd_kind cmd_first, int pre_cycles)
{
    for (int j = 0; j < L->d.robot.n; ++j)
        for (int k = 0; k < K_KIND_COUNT; ++k) R->c[cp][j][k] = fork_case(L, j, (fault_kind)k, cmd_first, pre_cycles);
}

/* The nominal run, forking the cases at each checkpoint. */
static void run_scenario(const scenario *sc, results *R)
{
    static wt_loop L;
    char err[512];
    memset(R, 0, sizeof *R);
    if (wt_loop_init(&L, &sc->job, err, sizeof err) != 0) fail_msg("%s: %s", sc->name, err);
    int started = 0, in_phase = 0, weld_cycles = 0, done_cp[CP_COUNT] = { 0 };
    wt_ctl_phase ph_prev = WT_PH_IDLE;
    float approach_T = 0.0f;
    for (int i = 0; i < 400000; ++i) {
        if (L.c.state == WT_CTL_DISABLED && L.c.have_sensor && !started) wt_loop_push(&L, HAL_CMD_ENABLE);
        if (L.c.state == WT_CTL_READY && !started) {
            wt_loop_push(&L, HAL_CMD_START);
            started = 1;
        } else if (started && L.c.state != WT_CTL_TRACKING && L.c.state != WT_CTL_STOPPING) {
            break;
        }
        assert_int_equal(wt_loop_cycle(&L), 0);
        const wt_ctl_phase ph = L.c.phase;
        in_phase = ph == ph_prev ? in_phase + 1 : 0;
        ph_prev = ph;
        if (ph == WT_PH_APPROACH && in_phase == 0) approach_T = L.c.jmove.T_s;
        const double d = wt_loop_tcp_dist(&L);
        if (L.c.state != WT_CTL_READY && L.c.state != WT_CTL_DISABLED && d > R->nominal_tcp_max_m)
            R->nominal_tcp_max_m = d;
        /* the checkpoints */
        if (ph == WT_PH_APPROACH && !done_cp[CP_APPROACH] && in_phase == (int)(0.4f * approach_T / L.cfg.period_s)) {
            done_cp[CP_APPROACH] = done_cp[CP_QS_APPROACH] = 1;
            inject_all(&L, R, CP_APPROACH, HAL_CMD_NONE, 0);
            inject_all(&L, R, CP_QS_APPROACH, HAL_CMD_QUICK_STOP, 5);
        }
        if (ph == WT_PH_ARC_START && !done_cp[CP_ARC_START] && in_phase == 20) {
            done_cp[CP_ARC_START] = 1;
            inject_all(&L, R, CP_ARC_START, HAL_CMD_NONE, 0);
        }
        if (ph == WT_PH_CONTACT && !done_cp[CP_CONTACT] && in_phase == 200) {
            done_cp[CP_CONTACT] = 1;
            inject_all(&L, R, CP_CONTACT, HAL_CMD_NONE, 0);
        }
        if (ph == WT_PH_WELD) ++weld_cycles;
        if (ph == WT_PH_WELD && !done_cp[CP_WELD] && in_phase == 300) {
            done_cp[CP_WELD] = done_cp[CP_STOPPING] = done_cp[CP_QUICK_STOP] = 1;
            inject_all(&L, R, CP_WELD, HAL_CMD_NONE, 0);
            inject_all(&L, R, CP_STOPPING, HAL_CMD_STOP, 20);
            inject_all(&L, R, CP_QUICK_STOP, HAL_CMD_QUICK_STOP, 5);
        }
        if (ph == WT_PH_ARC_END && !done_cp[CP_ARC_END] && in_phase == 20) {
            done_cp[CP_ARC_END] = 1;
            inject_all(&L, R, CP_ARC_END, HAL_CMD_NONE, 0);
        }
        if (sc->stop_after && weld_cycles == sc->stop_after) wt_loop_push(&L, HAL_CMD_STOP);
    }
    R->nominal_enc_ratio = L.c.st.enc_ratio_max;
    R->nominal_follow_ratio = L.c.st.follow_ratio_max;
    /* the nominal run: no fault, no abort */
    if (L.c.st.reason != WT_R_NONE && L.c.st.reason != WT_R_STOP_CMD)
        fail_msg("%s: nominal run ended with %s", sc->name, wt_ctl_reason_str(L.c.st.reason));
    assert_true(R->nominal_enc_ratio < 0.5f);
    assert_true(R->nominal_follow_ratio < 0.5f);
    printf("%s: nominal run: encoder check at %.2f of its threshold, following error at %.2f of its limit, "
           "true TCP within %.3f mm of its reference\n",
           sc->name, (double)R->nominal_enc_ratio, (double)R->nominal_follow_ratio, R->nominal_tcp_max_m * 1e3);
    wt_loop_free(&L);
}

static void report_and_check(const scenario *sc, const wt_loop_job *job, const results *R)
{
    wt_robot_desc d;
    wt_test_preset(job->robot, &d);
    printf("%-10s %-9s | freeze: detect(moved) safe tcp_mm | jump: detect tcp_mm | small jump: reason tcp_mm\n", sc->name,
           "phase");
    for (int cp = 0; cp < CP_COUNT; ++cp) {
        if (!R->c[cp][0][0].ran) continue;
        for (int j = 0; j < d.robot.n; ++j) {
            const case_out *f = &R->c[cp][j][K_FREEZE], *b = &R->c[cp][j][K_JUMP_BIG], *s = &R->c[cp][j][K_JUMP_SMALL];
            printf("%-10s %-9s j%d th%5.1f | %4d(%4d) %4d %6.3f %-8s | %4d %6.3f %-8s | %-8s %6.3f\n", sc->name, CP_NAME[cp],
                   j + 1, f->theta_counts, f->detect, f->moved_at, f->safe, f->tcp_max_m * 1e3,
                   f->reason == WT_R_ENCODER ? "encoder" : wt_ctl_state_str((wt_ctl_state_id)f->state), b->detect,
                   b->tcp_max_m * 1e3, b->reason == WT_R_ENCODER ? "encoder" : "OTHER", s->reason == WT_R_ENCODER ? "encoder"
                   : s->reason == WT_R_NONE || s->reason == WT_R_STOP_CMD || s->reason == WT_R_QUICK_STOP_CMD ? "-" : "other",
                   s->tcp_max_m * 1e3);
        }
    }
    for (int cp = 0; cp < CP_COUNT; ++cp) {
        if (!R->c[cp][0][0].ran) continue;
        for (int j = 0; j < d.robot.n; ++j)
            for (int k = 0; k < K_KIND_COUNT; ++k) {
                const case_out *o = &R->c[cp][j][k];
                const char *what = KIND_NAME[k];
                /* the true TCP near its reference, whatever happened */
                if (!(o->tcp_max_m <= WT_TEST_TCP_MAX_M))
                    fail_msg("%s %s joint %d %s: true TCP %.3f mm from its reference", sc->name, CP_NAME[cp], j + 1, what,
                             o->tcp_max_m * 1e3);
                if (o->arc_after) fail_msg("%s %s joint %d %s: arc on after the detection", sc->name, CP_NAME[cp], j + 1, what);
                if (k == K_JUMP_BIG) {
                    if (!(o->detect >= 0 && o->detect <= 1 && o->reason == WT_R_ENCODER && o->safe == o->detect))
                        fail_msg("%s %s joint %d jump: detect %d safe %d reason %s", sc->name, CP_NAME[cp], j + 1,
                                 o->detect, o->safe, wt_ctl_reason_str((wt_ctl_reason)o->reason));
                } else if (k == K_FREEZE) {
                    if (o->moved_at >= 0) {
                        /* the joint moved: the freeze must be caught, soon after */
                        if (!(o->detect >= 0 && o->detect <= o->moved_at + WT_TEST_FREEZE_CYCLES && o->safe >= 0 &&
                              o->safe <= o->detect + 1))
                            fail_msg("%s %s joint %d freeze: moved at %d, detect %d, safe %d (%s)", sc->name, CP_NAME[cp],
                                     j + 1, o->moved_at, o->detect, o->safe, wt_ctl_reason_str((wt_ctl_reason)o->reason));
                    }
                    /* and if it was caught, by the encoder check or the following error */
                    if (o->detect >= 0 && !(o->reason == WT_R_ENCODER || o->reason == WT_R_FOLLOWING_ERROR))
                        fail_msg("%s %s joint %d freeze: reason %s", sc->name, CP_NAME[cp], j + 1,
                                 wt_ctl_reason_str((wt_ctl_reason)o->reason));
                }
            }
    }
}

static void check_scenario(const scenario *sc)
{
    static results R;
    run_scenario(sc, &R);
    report_and_check(sc, &sc->job, &R);
}

static void test_rtt_helix(void **state)
{
    (void)state;
    const scenario sc = { "rtt", { "rtt", "helix R=0.05 b=0.01 turns=0.2", NULL, 0.01, 0 }, 0 };
    check_scenario(&sc);
}

static void test_ur5_saddle(void **state)
{
    (void)state;
    const scenario sc = { "ur5", { "ur5", "saddle R=0.1 r=0.05 angle=90", "work=45", 0.02, 0 }, 0 };
    check_scenario(&sc);
}

static void test_pp_gantry_force(void **state)
{
    (void)state;
    const scenario sc = { "pp_gantry", { "pp_gantry", "curve shape=ellipse a=0.1 b=0.07", NULL, 0.01, 40 }, 1500 };
    check_scenario(&sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rtt_helix),
        cmocka_unit_test(test_ur5_saddle),
        cmocka_unit_test(test_pp_gantry_force),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
