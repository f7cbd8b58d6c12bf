/* bench_law_m4.c — the control step (wt_law_step_f32) on the Cortex-M4F
 * instruction set: run under QEMU (mps2-an386) with `-icount shift=0`, where
 * every instruction advances virtual time by 1 ns, and timed with SysTick,
 * whose virtual clock is calibrated here against a loop of known length. The
 * result is instructions per step, the compiler's real output for the real
 * ISA and FPU (an M4F executes most of them in one cycle; VDIV/VSQRT take 14,
 * loads 2). Speed target: the 6-axis Cartesian step within a quarter of a
 * 1 kHz period at 168 MHz, i.e. ≤ 42 000 instructions; 3 axes ≤ 10 000.
 * Prints "bench: ok" or "bench: FAILED". */
#include <stdint.h>

#include "semihost.h"
#include "wt_law.h"
#include "wt_kin.h"

extern const wt_robot wt_robot_rtt, wt_robot_ur5;

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static void systick_start(void)
{
    SYST_RVR = 0x00FFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
}

static uint32_t elapsed(uint32_t from, uint32_t to) { return (from - to) & 0x00FFFFFFu; }

/* 2·n instructions: subs + bne per iteration. */
static void spin(uint32_t n)
{
    __asm volatile("1:\n\tsubs %0, %0, #1\n\tbne 1b\n\t" : "+r"(n) : : "cc");
}

static int fails;

static void bench(const char *name, const wt_robot *r, const float q0[], float ticks_per_insn, long budget)
{
    wt_law_params p;
    wt_law_params_default(&p);
    wt_law_cfg cfg;
    wt_law_state st;
    if (wt_law_cfg_init(&cfg, r, &p) != WT_OK) { semihost_write0("bench: cfg init failed\n"); ++fails; return; }
    wt_law_state_init(&st);
    float T[16];
    wt_fk_f32(r, q0, T);
    wt_law_ref ref = { 0 };
    for (int k = 0; k < 3; ++k) {
        ref.cart.p_m[k] = T[4 * k + 3] + 0.003f;
        ref.cart.v_m_s[k] = 0.01f;
    }
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) ref.cart.R[3 * a + b] = T[4 * a + b];
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS];
    for (int i = 0; i < r->n; ++i) { q[i] = q0[i]; qd[i] = 0.05f; }
    wt_law_out o;
    uint32_t worst = 0, total = 0;
    const int N = 200;
    for (int k = 0; k < N; ++k) {
        q[k % r->n] += 1e-3f; /* a moving state: the solver's work varies */
        const uint32_t t0 = SYST_CVR;
        const wt_status s = wt_law_step_f32(&cfg, &st, q, qd, &ref, 1e-3f, &o);
        const uint32_t d = elapsed(t0, SYST_CVR);
        if (s != WT_OK) { semihost_write0("bench: step failed\n"); ++fails; return; }
        total += d;
        if (d > worst) worst = d;
    }
    const long mean_i = (long)((float)total / (float)N / ticks_per_insn);
    const long worst_i = (long)((float)worst / ticks_per_insn);
    semihost_write0("bench: ");
    semihost_write0(name);
    semihost_write0(" Cartesian step: mean ");
    semihost_write_int(mean_i);
    semihost_write0(" instructions, worst ");
    semihost_write_int(worst_i);
    semihost_write0(" (budget ");
    semihost_write_int(budget);
    semihost_write0(")\n");
    if (worst_i > budget) ++fails;
}

int main(void)
{
    systick_start();
    /* calibrate: 2 instructions per iteration */
    const uint32_t n = 200000u;
    const uint32_t t0 = SYST_CVR;
    spin(n);
    const uint32_t d = elapsed(t0, SYST_CVR);
    const float ticks_per_insn = (float)d / (2.0f * (float)n);
    if (!(ticks_per_insn > 0.0f)) {
        semihost_write0("bench: SysTick does not advance (run QEMU with -icount shift=0)\nbench: FAILED\n");
        return 1;
    }
    semihost_write0("bench: SysTick ticks per instruction ");
    semihost_write_float(ticks_per_insn);
    semihost_write0("\n");
    const float q3[3] = { 0.3f, 0.45f, 0.55f };
    const float q6[6] = { 0.3f, -1.3f, 1.6f, -1.9f, -1.4f, 0.2f };
    bench("rtt (n = 3)", &wt_robot_rtt, q3, ticks_per_insn, 10000);
    bench("ur5 (n = 6)", &wt_robot_ur5, q6, ticks_per_insn, 42000);
    semihost_write0(fails ? "bench: FAILED\n" : "bench: ok\n");
    return fails ? 1 : 0;
}
