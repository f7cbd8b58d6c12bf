/* The fake-HAL soak: 10^5 cycles of garbage per robot — random commands
 * (any kind, in any state, at any rate), random jobs (valid ones, and ones
 * with NaN, negative, huge or absurd fields, NULL), random and non-finite
 * sensor values (counts anywhere in int32, NaN/Inf/huge currents and forces,
 * a wrong joint count, random flags, repeated samples), failing HAL
 * operations with random error codes, clocks that stall, jump ahead or go
 * back, cycles that overrun — against the ideal plant of
 * tests/support/wt_fakehal.h, which checks every write: finite voltages,
 * |u| <= supply, and at rest (DISABLED, READY, FAULT) 0 V, every brake, arc
 * off; the arc only while welding. wt_ctl_step must return WT_OK every
 * cycle and keep its status finite. Seeded (the seed per robot is printed):
 * a failure replays exactly. The supervisor's part is random too, but it
 * clears faults, enables and starts often enough that every state and
 * phase is visited (asserted), so the garbage reaches the motion code. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "job.h"
#include "wt_ctl.h"
#include "wt_fakehal.h"
#include "wt_test.h"

#define SOAK_CYCLES 100000
#define MAX_JOBS 4

typedef struct {
    wt_fake_fx x;               /* robot, fake HAL, controller (its seam unused: the jobs below) */
    wt_host_job hj[MAX_JOBS];
    int njobs;
    wt_job garbage_job;
    wt_rng g;
    /* what the soak reached */
    uint32_t state_cycles[WT_CTL_STATE_COUNT], phase_cycles[WT_PH_COUNT];
    uint32_t reasons[WT_R_COUNT];
    uint32_t starts;
    uint32_t unfreeze_at;
    uint32_t entries[WT_CTL_STATE_COUNT];
    wt_ctl_state_id prev_state;
} soak_t;

static soak_t S;

static double U(soak_t *s) { return wt_rng_uniform(&s->g, 0, 1); }

static float odd_float(soak_t *s)
{
    static const float v[] = { NAN, INFINITY, -INFINITY, 1e30f, -1e30f, 0.0f, -0.0f, 1e-40f, -1.0f, 1e6f, 3.0f };
    return v[wt_rng_u64(&s->g) % (sizeof v / sizeof v[0])];
}

/* A job to START: one of the prepared ones, as it is or with one field made
 * absurd, or NULL. */
static const wt_job *random_job(soak_t *s)
{
    const double p = U(s);
    if (p < 0.05 || s->njobs == 0) return NULL;
    const wt_job *base = &s->hj[wt_rng_u64(&s->g) % (uint64_t)s->njobs].job;
    if (p < 0.6) return base;
    wt_job *j = &s->garbage_job;
    *j = *base;
    switch (wt_rng_u64(&s->g) % 12) {
    case 0: j->travel.v_m_s = odd_float(s); break;
    case 1: j->travel.a_m_s2 = odd_float(s); break;
    case 2: j->travel.j_m_s3 = odd_float(s); break;
    case 3: j->torch.work_rad = odd_float(s); break;
    case 4: j->torch.travel_rad = odd_float(s); break;
    case 5: j->weave.shape = (wt_weave_shape)(wt_rng_u64(&s->g) % 6); j->weave.amplitude_m = odd_float(s); j->weave.ramp_m = odd_float(s); break;
    case 6: j->weave.freq_hz = odd_float(s); break;
    case 7: j->overlap_m = odd_float(s); break;
    case 8: j->q_start[wt_rng_u64(&s->g) % (uint64_t)s->x.d.robot.n] = odd_float(s); break;
    case 9: j->has_q_start = 0; break; /* the cold solve */
    case 10: j->force_mode = (uint8_t)!j->force_mode; j->standoff_m = odd_float(s); break;
    default: j->contact.N_pr_N = odd_float(s); j->clearance_m = odd_float(s); break;
    }
    return j;
}

/* The supervisor: random commands, more often the ones that keep the
 * controller going. */
static void supervise(soak_t *s)
{
    if (s->x.f.qn >= WT_FAKE_QUEUE - 1) return;
    const double p = U(s);
    const wt_ctl_state_id st = s->x.c.state;
    if (p < 0.0005) {
        /* anything, even out of the enum's range */
        const hal_cmd_kind k = (hal_cmd_kind)(wt_rng_u64(&s->g) % 10);
        wt_fake_push(&s->x.f, k, k == HAL_CMD_START ? random_job(s) : NULL);
    } else if (p < 0.05 && st == WT_CTL_FAULT) {
        wt_fake_push(&s->x.f, HAL_CMD_CLEAR_FAULT, NULL);
    } else if (p < 0.08 && st == WT_CTL_DISABLED) {
        wt_fake_push(&s->x.f, HAL_CMD_ENABLE, NULL);
    } else if (p < 0.10 && st == WT_CTL_READY) {
        ++s->starts;
        wt_fake_push(&s->x.f, HAL_CMD_START, random_job(s));
    } else if (p > 0.9998 && st == WT_CTL_TRACKING) {
        wt_fake_push(&s->x.f, U(s) < 0.5 ? HAL_CMD_STOP : HAL_CMD_QUICK_STOP, NULL);
    }
}

/* The HAL misbehaves: failures, clocks, overruns, garbage samples. The
 * rates change by segments of 5000 cycles (from calm to hostile), so that
 * welds run long enough to reach every phase and still meet every kind of
 * garbage. */
static void misbehave(soak_t *s, uint32_t k)
{
    static const int rates[] = { 0, 1, 3, 10, 30 }; /* per mille of cycles */
    const int rate = rates[(k / 5000u) % (sizeof rates / sizeof rates[0])];
    s->x.f.garbage = rate;
    s->x.f.exec_ns = 20000;
    if (k >= s->unfreeze_at) s->x.f.freeze_mask = 0;
    if (!(U(s) * 1000.0 < rate)) return;
    static const int rcs[] = { -EIO, -EAGAIN, -ETIMEDOUT, -EINVAL, -ENODEV, -1, INT_MIN };
    s->x.f.fail_rc = rcs[wt_rng_u64(&s->g) % (sizeof rcs / sizeof rcs[0])];
    switch (wt_rng_u64(&s->g) % 8) {
    case 0: s->x.f.fail[wt_rng_u64(&s->g) % FH_OP_COUNT] = 1 + (int)(wt_rng_u64(&s->g) % 30); break;
    case 1: s->x.f.t_ns += (uint64_t)(U(s) * 1e10); break;                   /* the clock jumps ahead (< 10 s) */
    case 2: s->x.f.t_ns -= (uint64_t)(U(s) * 1e8); break;                    /* ... or back */
    case 3: s->x.f.wall_ns += (uint64_t)(U(s) * 1e9); break;
    case 4: s->x.f.exec_ns = (uint64_t)(U(s) * 5e6); break;                  /* an overrun */
    case 5: s->x.f.q[wt_rng_u64(&s->g) % (uint64_t)s->x.d.robot.n] += U(s) * 0.01 - 0.005; break; /* a bump */
    case 6: s->x.f.count_offset[wt_rng_u64(&s->g) % (uint64_t)s->x.d.robot.n] += (int32_t)(wt_rng_u64(&s->g) % 41) - 20; break;
    default:                                                               /* a count freezes a while */
        s->x.f.freeze_mask = 1u << (wt_rng_u64(&s->g) % (uint64_t)s->x.d.robot.n);
        s->unfreeze_at = k + 1u + (uint32_t)(wt_rng_u64(&s->g) % 200);
        break;
    }
}

static void soak(const char *robot, const char *const seams[], int nseams, const char *weave, int force, uint64_t seed)
{
    soak_t *s = &S;
    memset(s, 0, sizeof *s);
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    cfg.heartbeat_timeout_s = 0.5f;
    wt_fake_fx_setup(&s->x, robot, seams[0], force, &cfg);
    wt_rng_seed(&s->x.f.rng, seed ^ 0x5eedu);
    wt_rng_seed(&s->g, seed);
    for (int k = 0; k < nseams + (weave != NULL); ++k) {
        wt_job_args a;
        memset(&a, 0, sizeof a);
        a.seam_spec = seams[k < nseams ? k : 0];
        a.weave_spec = k < nseams ? NULL : weave; /* the first seam once more, weaving */
        a.speed_m_s = 0.02;
        a.overlap_m = -1;
        a.force_mode = force;
        a.force_N = 40;
        char err[512];
        if (wt_host_job_prepare(&s->hj[s->njobs], &s->x.d, &a, err, sizeof err) != 0 ||
            wt_host_job_check_reach(&s->hj[s->njobs], &s->x.d.robot, NULL, err, sizeof err) != 0)
            fail_msg("%s: %s: %s", robot, a.seam_spec, err);
        ++s->njobs;
    }
    for (uint32_t k = 0; k < SOAK_CYCLES; ++k) {
        supervise(s);
        misbehave(s, k);
        if (U(s) < 0.001) wt_fake_push(&s->x.f, HAL_CMD_HEARTBEAT, NULL);
        /* force mode: the ideal plant has no workpiece; a tool force of
         * 0..80 N in a random direction while the tool is near the edge */
        if (s->x.c.job.force_mode && (s->x.c.phase == WT_PH_CONTACT || s->x.c.phase == WT_PH_WELD)) {
            const double a = U(s) * 6.283185307179586, F = 80.0 * U(s);
            s->x.f.force_N[0] = F * cos(a);
            s->x.f.force_N[1] = F * sin(a);
        } else {
            s->x.f.force_N[0] = s->x.f.force_N[1] = 0.0;
        }
        assert_int_equal(wt_ctl_step(&s->x.c, &s->x.hal), WT_OK);
        wt_fake_plant(&s->x.f);
        /* a plant that drifted far (garbage moved it) is put back home */
        for (int j = 0; j < s->x.d.robot.n; ++j)
            if (!(s->x.f.q[j] > s->x.d.robot.j[j].q_min - 0.5 && s->x.f.q[j] < s->x.d.robot.j[j].q_max + 0.5)) {
                float qh[WT_MAX_JOINTS];
                for (int i = 0; i < s->x.d.robot.n; ++i) qh[i] = s->x.d.robot.j[i].q_home;
                wt_fake_set_q(&s->x.f, qh);
            }
        const wt_ctl_status *st = wt_ctl_get_status(&s->x.c);
        assert_true(isfinite(st->err_pos_m) && isfinite(st->err_rot_rad) && isfinite(st->speed_m_s) &&
                    isfinite(st->s_m) && isfinite(st->t_s) && isfinite(st->enc_ratio_max) &&
                    isfinite(st->follow_ratio_max));
        assert_true(st->state < WT_CTL_STATE_COUNT && st->phase < WT_PH_COUNT && st->reason < WT_R_COUNT);
        if (st->state != s->prev_state) {
            ++s->entries[st->state];
            s->prev_state = st->state;
        }
        ++s->state_cycles[st->state];
        ++s->phase_cycles[st->phase];
        ++s->reasons[st->reason];
    }
    printf("soak %s (seed %llu): %d cycles; cycles per state:", robot, (unsigned long long)seed, SOAK_CYCLES);
    for (int k = 0; k < WT_CTL_STATE_COUNT; ++k)
        printf(" %s %u", wt_ctl_state_str((wt_ctl_state_id)k), s->state_cycles[k]);
    printf("; entries per state:");
    for (int k = 0; k < WT_CTL_STATE_COUNT; ++k) printf(" %u", s->entries[k]);
    printf("; per phase:");
    for (int k = 0; k < WT_PH_COUNT; ++k)
        if (s->phase_cycles[k]) printf(" %s %u", wt_ctl_phase_str((wt_ctl_phase)k), s->phase_cycles[k]);
    printf("; %u STARTs; reasons (cycles):", s->starts);
    for (int k = 0; k < WT_R_COUNT; ++k)
        if (s->reasons[k]) printf(" [%s] %u", wt_ctl_reason_str((wt_ctl_reason)k), s->reasons[k]);
    printf("\n");
    /* the soak reached the motion code: every state, every phase of its kind of job */
    for (int k = 0; k < WT_CTL_STATE_COUNT; ++k)
        if (s->state_cycles[k] == 0) fail_msg("%s: never in %s", robot, wt_ctl_state_str((wt_ctl_state_id)k));
    const wt_ctl_phase need[] = { WT_PH_APPROACH, force ? WT_PH_CONTACT : WT_PH_ARC_START, WT_PH_WELD, WT_PH_STOP };
    for (size_t k = 0; k < sizeof need / sizeof need[0]; ++k)
        if (s->phase_cycles[need[k]] == 0) fail_msg("%s: never in %s", robot, wt_ctl_phase_str(need[k]));
    for (int k = 0; k < s->njobs; ++k) wt_host_job_free(&s->hj[k]);
}

static void test_soak_rtt(void **state)
{
    (void)state;
    static const char *const seams[] = { "line A=-0.02,0,0 B=0.02,0,0", "helix R=0.05 b=0.01 turns=0.2" };
    soak("rtt", seams, 2, "zigzag amp=0.001 freq=2", 0, 15001);
}

static void test_soak_ur5(void **state)
{
    (void)state;
    static const char *const seams[] = { "saddle R=0.1 r=0.05 angle=90", "line A=-0.02,0,0 B=0.02,0,0" };
    soak("ur5", seams, 2, "sine amp=0.001 freq=1", 0, 15002);
}

static void test_soak_pp_gantry(void **state)
{
    (void)state;
    static const char *const seams[] = { "curve shape=ellipse a=0.1 b=0.07" };
    soak("pp_gantry", seams, 1, NULL, 1, 15003);
}

static void test_soak_rr_planar(void **state)
{
    (void)state;
    static const char *const seams[] = { "curve shape=circle R=0.05" };
    soak("rr_planar", seams, 1, NULL, 0, 15004);
}

static void test_soak_rp_helix(void **state)
{
    (void)state;
    static const char *const seams[] = { "helix R=0.05 b=0.01 turns=1" };
    soak("rp_helix", seams, 1, "circle amp=0.001 freq=1", 0, 15005);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_soak_rtt),       cmocka_unit_test(test_soak_ur5),
        cmocka_unit_test(test_soak_pp_gantry), cmocka_unit_test(test_soak_rr_planar),
        cmocka_unit_test(test_soak_rp_helix),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
