/* m4f_bench.c — the f32 seam path on the Cortex-M4F instruction set (QEMU
 * mps2-an386 with -icount shift=0: one instruction per virtual nanosecond).
 * SysTick counts the virtual CPU clock; a calibration loop of known length
 * converts ticks to instructions. Per call we report the mean and the MAXIMUM
 * instruction count (the bounded-work claim), and check the results on the
 * target (on-surface residual, orthonormal frames). Cycles on silicon are
 * ≈ 1.2–1.6 × instructions (FP divide/sqrt 14 cycles, loads 2, taken branches 2–4).
 * Budgets are ≈ 1.25 × the counts measured when they were set (regression
 * guards; docs/seams.md §9 has the numbers and the 10 kHz assessment).
 * Prints "seam-m4f: correctness ok" and "seam-m4f: budget ok" (or FAIL lines). */
#include <math.h>
#include <stdint.h>

#include "semihost.h"
#include "wt_seam.h"
#include "wt_torch.h"
#include "wt_travel.h"
#include "wt_weave.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static float instr_per_tick;
static int bad_results, over_budget;

static uint32_t ticks(void) { return SYST_CVR; }
static uint32_t since(uint32_t t0) { return (t0 - SYST_CVR) & 0xFFFFFFu; } /* counts down */

static void calibrate(void)
{
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
    uint32_t n = 200000u;
    const uint32_t t0 = ticks();
    __asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n)); /* 2 instructions per round */
    const uint32_t dt = since(t0);
    instr_per_tick = 400000.0f / (float)dt;
}

static uint32_t instr(uint32_t dticks) { return (uint32_t)((float)dticks * instr_per_tick + 0.5f); }

static void report(const char *what, uint32_t mean, uint32_t max, uint32_t budget)
{
    semihost_write0("seam-m4f: ");
    semihost_write0(what);
    semihost_write0(": mean ");
    semihost_write_int((long)mean);
    semihost_write0(" instr, max ");
    semihost_write_int((long)max);
    semihost_write0(" instr (budget ");
    semihost_write_int((long)budget);
    semihost_write0(")\n");
    if (max > budget) {
        semihost_write0("seam-m4f: FAIL budget ");
        semihost_write0(what);
        semihost_write0("\n");
        ++over_budget;
    }
}

static void bad(const char *what)
{
    semihost_write0("seam-m4f: FAIL ");
    semihost_write0(what);
    semihost_write0("\n");
    ++bad_results;
}

static float n3(const float *a) { return sqrtf(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

static wt_seam_node_f32 table[1200];
static wt_seam_f32 sm;

/* Eval cost along the seam, like the control cycle: s advancing by v·1 ms. */
static void bench_kind(const char *name, wt_seam_def_f32 *d, uint32_t budget)
{
    uint32_t t0 = ticks();
    wt_status st = wt_seam_init_f32(&sm, d, table, 1200);
    const uint32_t init = instr(since(t0));
    if (st != WT_OK) { bad(name); return; }
    const float L = wt_seam_length_f32(&sm);
    const int n = 400;
    uint64_t sum = 0;
    uint32_t mx = 0;
    float worst_res = 0, worst_ortho = 0;
    for (int k = 0; k <= n; ++k) {
        const float s = L * (float)k / (float)n;
        wt_seam_point_f32 p;
        t0 = ticks();
        st = wt_seam_eval_f32(&sm, s, &p);
        const uint32_t c = instr(since(t0));
        if (st != WT_OK) { bad(name); return; }
        sum += c;
        if (c > mx) mx = c;
        float r[2];
        int nr;
        wt_seam_residual_f32(&sm, p.segment, p.p_m, r, &nr);
        for (int i = 0; i < nr; ++i) worst_res = fmaxf(worst_res, fabsf(r[i]));
        const float dtn = p.t[0] * p.n[0] + p.t[1] * p.n[1] + p.t[2] * p.n[2];
        worst_ortho = fmaxf(worst_ortho, fmaxf(fabsf(n3(p.t) - 1.0f), fabsf(dtn)));
    }
    if (worst_res > 1e-6f) bad("residual above 1e-6 m on the target");
    if (worst_ortho > 1e-5f) bad("frame not orthonormal to 1e-5 on the target");
    semihost_write0("seam-m4f: ");
    semihost_write0(name);
    semihost_write0(": init ");
    semihost_write_int((long)init);
    semihost_write0(" instr, ");
    semihost_write_int((long)wt_seam_nodes_used_f32(&sm));
    semihost_write0(" nodes, residual ");
    semihost_write_float(worst_res * 1e9f);
    semihost_write0(" nm\n");
    report(name, (uint32_t)(sum / (uint64_t)(n + 1)), mx, budget);
}

int main(void)
{
    calibrate();
    semihost_write0("seam-m4f: ");
    semihost_write_float(instr_per_tick);
    semihost_write0(" instructions per SysTick tick\n");
    wt_seam_def_f32 d;
    wt_seam_def_default_f32(&d, WT_SEAM_LINE);
    bench_kind("eval line", &d, 1200);
    wt_seam_def_default_f32(&d, WT_SEAM_ARC);
    bench_kind("eval arc", &d, 1500);
    wt_seam_def_default_f32(&d, WT_SEAM_HELIX);
    bench_kind("eval helix", &d, 1500);
    wt_seam_def_default_f32(&d, WT_SEAM_CURVE);
    bench_kind("eval curve circle", &d, 5200);
    wt_seam_def_default_f32(&d, WT_SEAM_CURVE);
    d.u.curve.shape.kind = WT_SURF_SUPERELLIPSE;
    d.u.curve.shape.semi_m[1] = 0.03f;
    d.u.curve.shape.exponent = 6.0f;
    d.step_m = 0.001f;
    bench_kind("eval curve superellipse", &d, 9000);
    wt_seam_def_default_f32(&d, WT_SEAM_ISECT);
    bench_kind("eval intersect sphere/plane", &d, 4800);
    wt_seam_def_default_f32(&d, WT_SEAM_SADDLE);
    bench_kind("eval saddle", &d, 5200);
    wt_seam_def_default_f32(&d, WT_SEAM_PASSES);
    bench_kind("eval passes", &d, 4600);

    /* the rest of one cycle on the saddle: travel, motion, weave, torch */
    wt_seam_def_default_f32(&d, WT_SEAM_SADDLE);
    if (wt_seam_init_f32(&sm, &d, table, 1200) != WT_OK) bad("saddle init");
    static wt_travel_f32 tr;
    const wt_travel_limits_f32 lim = { 0.01f, 0.1f, 1.0f };
    if (wt_travel_plan_seam_f32(&tr, &lim, &sm, 0) != WT_OK) bad("travel plan");
    wt_weave_cfg_f32 wv = { WT_WEAVE_ZIGZAG, 0.002f, 2.0f, 0, 0, 0, 0.05f, 0.05f, 0.05f, 0.2f, 0.005f };
    const wt_torch_cfg_f32 tc = { 0, 0, 1 };
    uint64_t sum = 0;
    uint32_t mx = 0;
    for (int k = 0; k < 400; ++k) {
        const float t = tr.total_s * (float)k / 400.0f;
        const uint32_t t0 = ticks();
        wt_travel_state_f32 ts;
        wt_seam_point_f32 p;
        wt_weave_offset_f32 wo;
        wt_torch_target_f32 tg;
        wt_status st = wt_travel_eval_f32(&tr, t, &ts);
        if (st == WT_OK) st = wt_seam_eval_f32(&sm, ts.s_m, &p);
        if (st == WT_OK) st = wt_weave_eval_f32(&wv, t, ts.s_m, ts.sd_m_s, ts.sdd_m_s2, wt_seam_length_f32(&sm), &wo);
        if (st == WT_OK) st = wt_torch_target_at_f32(&p, &tc, ts.sd_m_s, ts.sdd_m_s2, &wo, &tg);
        const uint32_t c = instr(since(t0));
        if (st != WT_OK) { bad("cycle"); break; }
        sum += c;
        if (c > mx) mx = c;
    }
    report("cycle saddle: travel + eval + weave + torch", (uint32_t)(sum / 400u), mx, 7800);
    /* the stop planner */
    const uint32_t t0 = ticks();
    wt_stop_f32 sp;
    if (wt_travel_stop_plan_f32(&sp, &lim, 1.0f, 0.1f, 0.01f, 0.0f) != WT_OK) bad("stop plan");
    report("stop plan", instr(since(t0)), instr(since(t0)), 400);

    semihost_write0(bad_results ? "seam-m4f: correctness FAILED\n" : "seam-m4f: correctness ok\n");
    semihost_write0(over_budget ? "seam-m4f: budget FAILED\n" : "seam-m4f: budget ok\n");
    return bad_results ? 1 : 0;
}
