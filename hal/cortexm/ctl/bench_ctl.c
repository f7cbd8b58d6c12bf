/* bench_ctl.c — the whole control cycle (wt_ctl_step) on the Cortex-M4F
 * instruction set and FPU, in closed loop with the loopback plant of
 * hal_cortexm.h: rtt on the demo helix and ur5 on the demo saddle at 1 kHz,
 * and both at 10 kHz with the IK decimated to 1 kHz (ik_every = 10).
 *
 * Run under QEMU with `-icount shift=0` (make bench: arm-bench-ctl; make
 * test: arm-ctl-check, which also holds the counts to the gates in
 * hal/cortexm/ctl/gates.txt): the controller's execution clock then counts
 * instructions (SysTick, 40 per tick), and each weld cycle's count is
 * collected; p50/p99/max/mean are exact (sorted). Instructions, not cycles:
 * on a Cortex-M4F most FPU and integer instructions take 1 cycle, VDIV/VSQRT
 * 14, loads 2, taken branches 2–4, so cycles are roughly 1.2–1.5× the count;
 * at 168 MHz, 1000 instructions are about 6–9 µs.
 *
 * Per-stage split. After each weld cycle the bench replays the cycle's
 * three numeric stages on copies of the state they started from — the
 * setpoint (travel time law, seam point, torch pose), the IK (the path
 * predictor and the bounded solve, on a copy of the path state from before
 * the cycle) and the law (on a copy of the law state from before the cycle,
 * at the state estimate the cycle used) — each timed alone. The same inputs
 * give the same work, so these are the stages' counts inside the cycle (to
 * the 40-instruction tick); "rest" is the cycle minus the three (sensors,
 * observer, commands, checks, outputs, status). Each stage's p50/p99 is over
 * the weld cycles (they need not be the same cycles as the total's p99).
 *
 * Checks: the weld runs with no fault and the controller's estimate of the
 * tracking error stays below 0.1 mm. Output: a table, one line
 * "bench-ctl-json {…}" per run for scripts (make bench collects them into
 * build/bench/results.json), and "bench-ctl: ok" at the end. */
#include <math.h>
#include <string.h>

#include "hal_cortexm.h"
#include "semihost.h"
#include "wt_ctl.h"
#include "wt_kin.h"
#include "wt_seam.h"

extern const wt_robot wt_robot_rtt, wt_robot_ur5;

/* BENCH_NREC weld cycles per run; BENCH_RUNS a mask of runs[] (the
 * Cortex-M3 build, soft float, runs fewer: hal/cortexm/backend.mk) */
#ifndef BENCH_NREC
#define BENCH_NREC 3000
#endif
#ifndef BENCH_RUNS
#define BENCH_RUNS 0xFu
#endif
#define NREC BENCH_NREC
enum { ST_TOTAL, ST_SETPOINT, ST_IK, ST_LAW, ST_REST, ST_N };
static const char *const stage_name[ST_N] = { "total", "setpoint", "ik", "law", "rest" };
static uint32_t rec[ST_N][NREC];
static uint8_t iters[NREC];
static wt_ctl ctl;
static hal_cm_ctx hc;
static wt_seam_f32 seam;
static wt_seam_node_f32 table[512];
static int fails;

/* Profiling markers (tests/bench/qemu_prof.c counts between an on= and the
 * off= function): the weld cycles of one run, nothing else. noipa keeps
 * each a function of its own that every call enters at its first
 * instruction. */
#define PROF_MARK(name) static __attribute__((noipa)) void name(void) { __asm volatile("" ::: "memory"); }
PROF_MARK(prof_on_rtt)
PROF_MARK(prof_on_ur5)
PROF_MARK(prof_on_rtt_10khz)
PROF_MARK(prof_on_ur5_10khz)
PROF_MARK(prof_off)
/* the stages of the 1 kHz runs, in the replay */
PROF_MARK(prof_on_rtt_setpoint)
PROF_MARK(prof_on_rtt_ik)
PROF_MARK(prof_on_rtt_law)
PROF_MARK(prof_on_ur5_setpoint)
PROF_MARK(prof_on_ur5_ik)
PROF_MARK(prof_on_ur5_law)

static void sort_u32(uint32_t *v, int n)
{
    for (int i = 1; i < n; ++i) { /* insertion sort: once per run, 3000 entries */
        const uint32_t x = v[i];
        int j = i - 1;
        while (j >= 0 && v[j] > x) { v[j + 1] = v[j]; --j; }
        v[j + 1] = x;
    }
}

static void line(const char *a, long v, const char *b)
{
    semihost_write0(a);
    semihost_write_int(v);
    semihost_write0(b);
}

static uint64_t perf(void)
{
    uint64_t t;
    hal_cm_ops.perf_ns(&hc, &t);
    return t;
}

/* The law's reference from a torch target (as the controller builds it). */
static void ref_from(const wt_torch_target_f32 *tg, wt_law_ref *ref)
{
    memset(ref, 0, sizeof *ref);
    wt_cart_ref_set(&ref->cart, tg->T, tg->v, tg->a, tg->w, tg->dw);
}

/* The stage profiling markers of a run (NULL: none). */
typedef struct {
    void (*setpoint)(void), (*ik)(void), (*law)(void);
} stage_marks;
static void mark(void (*f)(void))
{
    if (f) f();
}

/* Replay the numeric stages of the weld cycle just run (see the top). */
static void replay(int k, const wt_ik_path *ikp0, const wt_law_state *law0, const stage_marks *sm)
{
    mark(sm->setpoint);
    uint64_t a = perf();
    wt_travel_state_f32 ts;
    wt_seam_point_f32 pt;
    wt_torch_target_f32 tg;
    const float tw = ctl.t_s - ctl.t_weld_s;
    wt_travel_eval_f32(&ctl.travel, tw, &ts);
    wt_seam_eval_f32(ctl.job.seam, ts.s_m, &pt);
    wt_torch_target_at_f32(&pt, &ctl.job.torch, ts.sd_m_s, ts.sdd_m_s2, NULL, &tg);
    uint64_t b = perf();
    prof_off();
    rec[ST_SETPOINT][k] = (uint32_t)(b - a);
    iters[k] = 0;
    rec[ST_IK][k] = 0;
    if (ctl.st.cycles % ctl.cfg.ik_every == 0) {
        wt_ik_path p = *ikp0;
        wt_ik_result res;
        float q_pred[WT_MAX_JOINTS];
        const float dt = ctl.cfg.period_s * (float)ctl.cfg.ik_every;
        mark(sm->ik);
        a = perf();
        (void)wt_ik_path_step(&p, ctl.robot, &ctl.ik_track, dt, tg.T, q_pred, &res, NULL, 0);
        b = perf();
        prof_off();
        rec[ST_IK][k] = (uint32_t)(b - a);
        iters[k] = (uint8_t)(res.iterations > 255 ? 255 : res.iterations);
    }
    wt_law_ref ref;
    ref_from(&tg, &ref);
    wt_law_state ls = *law0;
    wt_law_out lo;
    mark(sm->law);
    a = perf();
    (void)wt_law_step_f32(&ctl.law_cart, &ls, ctl.q, ctl.qd, &ref, ctl.cfg.period_s, &lo);
    b = perf();
    prof_off();
    rec[ST_LAW][k] = (uint32_t)(b - a);
    const uint32_t parts = rec[ST_SETPOINT][k] + rec[ST_IK][k] + rec[ST_LAW][k];
    rec[ST_REST][k] = rec[ST_TOTAL][k] > parts ? rec[ST_TOTAL][k] - parts : 0u;
}

typedef struct {
    const char *key;       /* the JSON name of the run */
    const char *title;
    const wt_robot *r;
    wt_seam_kind kind;
    float work_rad;
    float period_s;
    uint16_t ik_every;
    void (*prof_on)(void);
    stage_marks stages;
} run_def;

static void run(const run_def *d)
{
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    cfg.period_s = d->period_s;
    cfg.ik_every = d->ik_every;
    cfg.deadline_s = 1.0f; /* instructions, not time: no deadline faults here */
    if (wt_ctl_init(&ctl, d->r, &cfg) != WT_OK) {
        semihost_write0("bench-ctl FAIL: init\n");
        ++fails;
        return;
    }
    wt_seam_def_f32 def;
    wt_seam_def_default_f32(&def, d->kind);
    memcpy(def.place, d->r->work_origin, sizeof def.place);
    if (wt_seam_init_f32(&seam, &def, table, 512) != WT_OK) {
        semihost_write0("bench-ctl FAIL: seam init\n");
        ++fails;
        return;
    }
    static wt_job job;
    memset(&job, 0, sizeof job);
    job.seam = &seam;
    job.travel.v_m_s = 0.01f;
    job.travel.a_m_s2 = 0.1f;
    job.travel.j_m_s3 = 1.0f;
    job.torch.work_rad = d->work_rad;
    job.weave.shape = WT_WEAVE_NONE;
    hal_cm_init(&hc, d->r, &ctl, cfg.period_s);
    hal_t hal = { &hal_cm_ops, &hc };
    hal_cm_push(&hc, HAL_CMD_ENABLE, NULL);
    int n = 0, started = 0;
    float err_max = 0.0f;
    static wt_ik_path ikp0;
    static wt_law_state law0;
    for (long k = 0; k < 400000 && n < NREC; ++k) {
        const int weld0 = ctl.state == WT_CTL_TRACKING && ctl.phase == WT_PH_WELD;
        if (weld0) {
            ikp0 = ctl.ikp;
            law0 = ctl.law_state;
            d->prof_on();
        }
        wt_ctl_step(&ctl, &hal);
        if (weld0) prof_off();
        const wt_ctl_status *st = wt_ctl_get_status(&ctl);
        if (!started && st->state == WT_CTL_READY) {
            hal_cm_push(&hc, HAL_CMD_START, &job);
            started = 1;
        }
        if (st->state == WT_CTL_FAULT || (started && st->state == WT_CTL_READY && st->reason != WT_R_NONE)) {
            semihost_write0("bench-ctl FAIL: ");
            semihost_write0(d->title);
            semihost_write0(": ");
            semihost_write0(wt_ctl_reason_str(st->reason));
            semihost_write0("\n");
            ++fails;
            return;
        }
        if (weld0 && st->state == WT_CTL_TRACKING && st->phase == WT_PH_WELD) {
            rec[ST_TOTAL][n] = (uint32_t)(st->exec_last_us * 1000.0f + 0.5f); /* ns = instructions */
            replay(n, &ikp0, &law0, &d->stages);
            ++n;
            if (st->err_pos_m > err_max) err_max = st->err_pos_m;
        }
        hal.ops->wait_period(hal.ctx);
    }
    if (n < NREC) {
        semihost_write0("bench-ctl FAIL: ");
        semihost_write0(d->title);
        line(": only ", n, " weld cycles recorded\n");
        ++fails;
        return;
    }
    long it_sum = 0, it_calls = 0, it_max = 0;
    for (int k = 0; k < n; ++k)
        if (rec[ST_IK][k]) {
            it_sum += iters[k];
            ++it_calls;
            if (iters[k] > it_max) it_max = iters[k];
        }
    uint32_t p50[ST_N], p99[ST_N], mx[ST_N];
    unsigned long long sum[ST_N];
    for (int s = 0; s < ST_N; ++s) {
        sum[s] = 0;
        for (int k = 0; k < n; ++k) sum[s] += rec[s][k];
        sort_u32(rec[s], n);
        p50[s] = rec[s][n / 2];
        p99[s] = rec[s][(n * 99) / 100];
        mx[s] = rec[s][n - 1];
    }
#if defined(__ARM_FP)
    semihost_write0("bench-ctl m4f ");
#else
    semihost_write0("bench-ctl m3 (soft float) ");
#endif
    semihost_write0(d->title);
    line(": ", n, " weld cycles; instructions per control cycle p50 / p99 / max / mean:\n");
    for (int s = 0; s < ST_N; ++s) {
        semihost_write0("    ");
        semihost_write0(stage_name[s]);
        line(" ", (long)p50[s], "");
        line(" / ", (long)p99[s], "");
        line(" / ", (long)mx[s], "");
        line(" / ", (long)(sum[s] / (unsigned long long)n), "\n");
    }
    line("    IK calls ", it_calls, "");
    semihost_write0(", iterations mean ");
    semihost_write_float(it_calls ? (float)it_sum / (float)it_calls : 0.0f);
    line(" max ", it_max, "");
    semihost_write0("; controller's tracking error estimate max ");
    semihost_write_float(err_max * 1e3f);
    semihost_write0(" mm\n");
    /* machine-readable: one line per run */
    semihost_write0("bench-ctl-json {\"run\": \"");
    semihost_write0(d->key);
    line("\", \"period_us\": ", (long)(d->period_s * 1e6f + 0.5f), "");
    line(", \"ik_every\": ", d->ik_every, "");
    line(", \"cycles\": ", n, "");
    for (int s = 0; s < ST_N; ++s) {
        semihost_write0(", \"");
        semihost_write0(stage_name[s]);
        line("\": {\"p50\": ", (long)p50[s], "");
        line(", \"p99\": ", (long)p99[s], "");
        line(", \"max\": ", (long)mx[s], "");
        line(", \"mean\": ", (long)(sum[s] / (unsigned long long)n), "}");
    }
    semihost_write0(", \"ik_iter_mean\": ");
    semihost_write_float(it_calls ? (float)it_sum / (float)it_calls : 0.0f);
    line(", \"ik_iter_max\": ", it_max, "");
    semihost_write0(", \"err_max_mm\": ");
    semihost_write_float(err_max * 1e3f);
    semihost_write0("}\n");
    if (!(err_max < 1e-4f)) {
        semihost_write0("bench-ctl FAIL: tracking error estimate too large\n");
        ++fails;
    }
}

static volatile float vsink;
/* Stack high-water mark: the free stack (from _sstack, the linker script's
 * bottom, to below the current frame) is painted at start; after the runs
 * the first word from the bottom that changed is the deepest the stack went.
 * The stack is _stack_size (mps2_an386.ld); an overflow runs into .bss. */
extern uint32_t _sstack, _estack;
#define STACK_PAINT 0xA5A5A5A5u
static void stack_paint(void)
{
    volatile uint32_t *p = &_sstack;
    const volatile uint32_t *top = (const volatile uint32_t *)__builtin_frame_address(0) - 64;
    while (p < top) *p++ = STACK_PAINT;
}
/* the stack's words by index from _sstack: one region the linker script
 * bounds by two symbols (as addresses: no pointer arithmetic across objects) */
static long stack_words(void) { return (long)(((uintptr_t)&_estack - (uintptr_t)&_sstack) / sizeof(uint32_t)); }
static long stack_used(void)
{
    const volatile uint32_t *p = (const volatile uint32_t *)(uintptr_t)&_sstack; /* the region's start */
    const long n = stack_words();
    long i = 0;
    /* cppcheck-suppress objectIndex ; _sstack is the linker script's stack bottom, the region runs to _estack */
    while (i < n && p[i] == STACK_PAINT) ++i;
    return (n - i) * (long)sizeof(uint32_t);
}

int main(void)
{
    stack_paint();
    {
        hal_cm_init(&hc, &wt_robot_rtt, &ctl, 1e-3f);
        float x = 0.1f, acc = 0.0f;
        uint64_t a = perf();
        for (int k = 0; k < 100; ++k) { acc += sinf(x); x += 0.37f; }
        uint64_t b = perf();
        vsink = acc;
        line("  sinf: ", (long)((b - a) / 100u), " instructions per call\n");
        const wt_robot *rs[2] = { &wt_robot_rtt, &wt_robot_ur5 };
        const char *names[2] = { "rtt", "ur5" };
        for (int i = 0; i < 2; ++i) {
            float T[16], J[36], q[6] = { 0.1f, 0.4f, 0.6f, 0.2f, -0.3f, 0.5f };
            a = perf();
            for (int k = 0; k < 100; ++k) { wt_fk_f32(rs[i], q, T); q[0] += 0.01f; }
            b = perf();
            vsink = T[3];
            semihost_write0("  ");
            semihost_write0(names[i]);
            line(": fk ", (long)((b - a) / 100u), "");
            a = perf();
            for (int k = 0; k < 100; ++k) { wt_jacobian_f32(rs[i], q, J, T); q[0] += 0.01f; }
            b = perf();
            vsink = J[3];
            line(", jacobian ", (long)((b - a) / 100u), " instructions\n");
        }
    }
    static const run_def runs[] = {
        { "rtt", "rtt helix, 1 kHz", &wt_robot_rtt, WT_SEAM_HELIX, 0.0f, 1e-3f, 1, prof_on_rtt,
          { prof_on_rtt_setpoint, prof_on_rtt_ik, prof_on_rtt_law } },
        { "ur5", "ur5 saddle, 1 kHz", &wt_robot_ur5, WT_SEAM_SADDLE, 0.7853982f, 1e-3f, 1, prof_on_ur5,
          { prof_on_ur5_setpoint, prof_on_ur5_ik, prof_on_ur5_law } },
        { "rtt_10khz", "rtt helix, 10 kHz, IK every 10th cycle", &wt_robot_rtt, WT_SEAM_HELIX, 0.0f, 1e-4f, 10, prof_on_rtt_10khz, { NULL, NULL, NULL } },
        { "ur5_10khz", "ur5 saddle, 10 kHz, IK every 10th cycle", &wt_robot_ur5, WT_SEAM_SADDLE, 0.7853982f, 1e-4f, 10, prof_on_ur5_10khz, { NULL, NULL, NULL } },
    };
    for (unsigned i = 0; i < sizeof runs / sizeof runs[0]; ++i)
        if (BENCH_RUNS & (1u << i)) run(&runs[i]);
    {
        const long used = stack_used(), size = stack_words() * (long)sizeof(uint32_t);
        line("  stack: ", used, " bytes used (high-water mark)");
        line(" of ", size, "\n");
        if (used >= size) { /* the paint's last word is gone: it overflowed into .bss */
            semihost_write0("bench-ctl FAIL: the stack overflowed\n");
            ++fails;
        }
    }
    semihost_write0(fails ? "bench-ctl: FAILED\n" : "bench-ctl: ok\n");
    return fails ? 1 : 0;
}
