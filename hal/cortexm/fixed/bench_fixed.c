/* bench_fixed.c — instruction counts of the fixed-point kernels (and their
 * float twins) on the Cortex-M3 and M4F images, `make bench`.
 *
 * Method: QEMU has no DWT cycle counter. Run with `-icount shift=0`, the
 * virtual clock advances exactly 1 ns per executed instruction, and SysTick
 * (processor clock, 25 MHz on mps2-an385/386) decrements once per 40 ns, i.e.
 * once per 40 instructions. Each kernel runs R times between two SysTick
 * reads; an identical loop around an empty function is subtracted. The
 * result is INSTRUCTIONS per call, exact to ±40/R — not cycles: on a real
 * M3 SMULL/UMULL take 3–5 cycles, UDIV 2–12, loads 2, taken branches 2–4,
 * so cycles are roughly 1.2–1.6× these counts (M4F: SMULL is 1 cycle, the
 * FPU instructions 1, VDIV/VSQRT 14). */
#include "fxref.h"
#include "semihost.h"
#include "wt_drive.h"
#include "wt_ikx.h"

extern const wt_robot wt_robot_rtt, wt_robot_rr_planar, wt_robot_pp_gantry;

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSN_PER_TICK 40u /* 1 ns per instruction / 25 MHz */
#define REPS 200

static volatile int32_t sink;
static int fails;

static uint32_t ticks_between(uint32_t t0, uint32_t t1) { return (t0 - t1) & 0xFFFFFFu; } /* down-counter */

typedef void (*work_fn)(int k);

/* instructions per call of fn (minus the empty loop), REPS calls */
static float measure(work_fn fn, work_fn empty)
{
    uint32_t t0 = SYST_CVR;
    for (int k = 0; k < REPS; ++k) fn(k);
    uint32_t t1 = SYST_CVR;
    const uint32_t full = ticks_between(t0, t1);
    t0 = SYST_CVR;
    for (int k = 0; k < REPS; ++k) empty(k);
    t1 = SYST_CVR;
    const uint32_t base = ticks_between(t0, t1);
    return (float)((int32_t)(full - base) * (int32_t)INSN_PER_TICK) / (float)REPS;
}

static void report(const char *what, float insn, const char *per)
{
    semihost_write0("bench ");
#if defined(__ARM_FP)
    semihost_write0("m4f ");
#else
    semihost_write0("m3  ");
#endif
    semihost_write0(what);
    semihost_write0(": ");
    semihost_write_int((long)(insn + 0.5f));
    semihost_write0(" instructions per ");
    semihost_write0(per);
    semihost_write0("\n");
}

/* ---------------------------------------------------------------- workloads */

static q31_t angles[REPS], nums[REPS], dens[REPS];
static float fvals2[REPS];
static volatile float fsink2;
static wt_ikx_rtt_cfg rtt_f, rtt_f1, rtt_fk;
static wt_ikx_rtt_cfg_q31 rtt_q, rtt_q1, rtt_qk;
static wt_ikx_rr_cfg rr_f, rr_f1, rr_fk;
static wt_ikx_rr_cfg_q31 rr_q, rr_q1, rr_qk;
static wt_ikx_pp_cfg pp_f;
static wt_ikx_pp_cfg_q31 pp_q;
static q31_t rtt_t[3], rtt_s[3], rtt_near[3], rr_t[2], rr_s[2], rr_near[2], pp_t[2], pp_s[2];
static float rtt_tf[3], rtt_sf[3], rtt_nearf[3], rr_tf[2], rr_sf[2], rr_nearf[2], pp_tf[2], pp_sf[2];
static wt_drive_cfg dcfg[3];
static wt_drive_cfg_q31 dq[3];
static q31_t tau_q[3], qd_q[3];
static float tau_f[3], qd_f[3];
static wt_status last;
static int last_it;

static void w_empty(int k) { sink += k; }
static void w_sincos(int k) { q31_t s, c; wt_q31_sincos(angles[k], &s, &c); sink += s + c; }
static void w_div(int k) { q31_t y; (void)wt_q31_div(nums[k], dens[k], 30, &y); sink += y; }
static float fvals[REPS];
static void w_from_f32(int k) { q31_t y; (void)wt_q31_from_f32(fvals[k], 1, &y); sink += y; }
static volatile float fsink;
static void w_to_f32(int k) { fsink = wt_q31_to_f32(nums[k], 1); }
static void w_sqrt(int k) { sink += (int32_t)wt_u64_isqrt((uint64_t)(uint32_t)nums[k] * (uint32_t)dens[k]); }

#define IK_Q31(NAME, FN, CFG, T, S, N)                                                                              \
    static void NAME(int k)                                                                                         \
    {                                                                                                               \
        q31_t q[3];                                                                                                 \
        for (int i = 0; i < (N); ++i) q[i] = (S)[i];                                                                \
        last = FN(&(CFG), (T), q, &last_it);                                                                            \
        sink += q[0] + k;                                                                                           \
    }
#define IK_F32(NAME, FN, CFG, T, S, N)                                                                              \
    static void NAME(int k)                                                                                         \
    {                                                                                                               \
        float q[3];                                                                                                 \
        for (int i = 0; i < (N); ++i) q[i] = (S)[i];                                                                \
        last = FN(&(CFG), (T), q, &last_it);                                                                            \
        sink += (int32_t)q[0] + k;                                                                                  \
    }
IK_Q31(w_rtt_q1, wt_ikx_rtt_q31, rtt_q1, rtt_t, rtt_s, 3)
IK_Q31(w_rtt_qk, wt_ikx_rtt_q31, rtt_qk, rtt_t, rtt_s, 3)
IK_Q31(w_rtt_qn, wt_ikx_rtt_q31, rtt_q, rtt_t, rtt_near, 3)
IK_F32(w_rtt_f1, wt_ikx_rtt_f32, rtt_f1, rtt_tf, rtt_sf, 3)
IK_F32(w_rtt_fk, wt_ikx_rtt_f32, rtt_fk, rtt_tf, rtt_sf, 3)
IK_F32(w_rtt_fn, wt_ikx_rtt_f32, rtt_f, rtt_tf, rtt_nearf, 3)
IK_Q31(w_rr_q1, wt_ikx_rr_q31, rr_q1, rr_t, rr_s, 2)
IK_Q31(w_rr_qk, wt_ikx_rr_q31, rr_qk, rr_t, rr_s, 2)
IK_Q31(w_rr_qn, wt_ikx_rr_q31, rr_q, rr_t, rr_near, 2)
IK_F32(w_rr_f1, wt_ikx_rr_f32, rr_f1, rr_tf, rr_sf, 2)
IK_F32(w_rr_fk, wt_ikx_rr_f32, rr_fk, rr_tf, rr_sf, 2)
IK_F32(w_rr_fn, wt_ikx_rr_f32, rr_f, rr_tf, rr_nearf, 2)
IK_Q31(w_pp_q, wt_ikx_pp_q31, pp_q, pp_t, pp_s, 2)
IK_F32(w_pp_f, wt_ikx_pp_f32, pp_f, pp_tf, pp_sf, 2)

static void w_volt_q1(int k) { q31_t u; last = wt_drive_voltage_q31(dq, 1, tau_q, qd_q, &u, NULL); sink += u + k; }
static void w_volt_q3(int k) { q31_t u[3]; uint8_t s[3]; (void)wt_drive_voltage_q31(dq, 3, tau_q, qd_q, u, s); sink += u[2] + k; }
static void w_volt_f3(int k) { float u[3]; uint8_t s[3]; (void)wt_drive_voltage_f32(dcfg, 3, tau_f, qd_f, u, s); sink += (int32_t)u[2] + k; }

/* ---------------------------------------------------------------- CORDIC, for comparison only
 * The alternative to wt_q31_sincos's polynomial (docs/fixed-point.md): rotation-
 * mode CORDIC on the same Q31-of-π angle, 30 iterations, x/y in Q30 (the
 * vector grows by 1.647 before the gain is divided out), 30-entry arctangent
 * table (built at start-up here; 120 bytes of flash in a product). */
#define CORDIC_N 30
static q31_t cordic_atan[CORDIC_N];
static q31_t cordic_k; /* Π 1/sqrt(1 + 2^−2i) in Q30 */

static void cordic_init(void)
{
    double k = 1.0;
    for (int i = 0; i < CORDIC_N; ++i) {
        cordic_atan[i] = fx_rad_to_q31(atan(ldexp(1.0, -i)));
        k /= sqrt(1.0 + ldexp(1.0, -2 * i));
    }
    cordic_k = fx_to_q31(k, 1);
}

static void cordic_sincos(q31_t a, q31_t *s, q31_t *c)
{
    int flip = 0; /* fold to [−π/2, π/2]: a ± π negates both */
    if (a > WT_Q31_PI_2) { a = wt_q31_angle_add(a, INT32_MIN); flip = 1; }
    else if (a < -WT_Q31_PI_2) { a = wt_q31_angle_add(a, INT32_MIN); flip = 1; }
    int32_t x = cordic_k, y = 0, z = a;
    for (int i = 0; i < CORDIC_N; ++i) {
        const int32_t xs = x >> i, ys = y >> i;
        if (z >= 0) { x -= ys; y += xs; z -= cordic_atan[i]; }
        else { x += ys; y -= xs; z += cordic_atan[i]; }
    }
    q31_t so = wt_q31_shl(y, 1), co = wt_q31_shl(x, 1); /* Q30 -> Q31 */
    if (flip) { so = wt_q31_neg(so); co = wt_q31_neg(co); }
    *s = so;
    *c = co;
}

static void w_sincosf(int k) { fsink2 = sinf(fvals2[k]) + cosf(fvals2[k]); }
static void w_cordic(int k) { q31_t s, c; cordic_sincos(angles[k], &s, &c); sink += s + c; }

/* worst |error| in Q31 LSB of a sincos over 8192 angles spread over the circle */
static float sincos_err(void (*fn)(q31_t, q31_t *, q31_t *))
{
    double worst = 0.0;
    for (uint32_t k = 0; k < 8192u; ++k) {
        const q31_t a = (q31_t)(k * 524309u); /* odd stride: covers every octant */
        q31_t s, c;
        fn(a, &s, &c);
        const double th = fx_q31_to_rad(a);
        const double es = fabs((double)s - sin(th) * 2147483648.0), ec = fabs((double)c - cos(th) * 2147483648.0);
        if (es > worst) worst = es;
        if (ec > worst) worst = ec;
    }
    return (float)worst;
}

#define KITER 3 /* the per-iteration figure: (T(max_iter = 1 + KITER) − T(1)) / KITER */

static void per_iteration(const char *name, work_fn f1, work_fn fk)
{
    const float t1 = measure(f1, w_empty);
    const wt_status s1 = last;
    const float tk = measure(fk, w_empty);
    if (s1 != WT_E_MAXITER || last != WT_E_MAXITER) {
        semihost_write0("bench: the per-iteration run converged early (");
        semihost_write0(name);
        semihost_write0(")\n");
        ++fails;
    }
    report(name, (tk - t1) / (float)KITER, "Newton iteration (residual + step)");
}

static float per_call(const char *name, work_fn f, const char *per)
{
    last_it = -1;
    const float t = measure(f, w_empty);
    if (last_it >= 0) {
        semihost_write0("bench      (");
        semihost_write0(name);
        semihost_write0(": ");
        semihost_write_int(last_it);
        semihost_write0(" Newton updates, converged)\n");
    }
    if (last != WT_OK) {
        semihost_write0("bench: tracking call did not converge (");
        semihost_write0(name);
        semihost_write0(")\n");
        ++fails;
    }
    report(name, t, per);
    return t;
}

static void setup(void)
{
    fx_rng_state = 777u;
    for (int k = 0; k < REPS; ++k) {
        angles[k] = (q31_t)fx_rng();
        nums[k] = (q31_t)(fx_rng() >> 1);
        dens[k] = (q31_t)(fx_rng() >> 1) | 1;
        if (nums[k] > dens[k]) { const q31_t t = nums[k]; nums[k] = dens[k]; dens[k] = t; } /* no saturation */
        fvals[k] = (float)fx_uniform(-1.9, 1.9);
        fvals2[k] = (float)fx_q31_to_rad(angles[k]);
    }
    /* rtt: the paper's target; a far seed for the per-iteration figure
     * (tolerance 0: never converges), a tracking seed for the per-call one */
    wt_ikx_rtt_cfg_init(&wt_robot_rtt, &rtt_f);
    wt_ikx_rtt_cfg_q31_init(&rtt_f, &rtt_q);
    rtt_f1 = rtt_fk = rtt_f;
    rtt_f1.max_iter = 1;
    rtt_fk.max_iter = 1 + KITER;
    rtt_f1.tol_m = rtt_fk.tol_m = 1e-30f;
    rtt_q1 = rtt_qk = rtt_q;
    rtt_q1.max_iter = 1;
    rtt_qk.max_iter = 1 + KITER;
    rtt_q1.tol2 = rtt_qk.tol2 = 0u;
    const double tr[3] = { 0.030, 0.100, 0.120 }, sr[3] = { 0.0, 0.0, 0.05 }, nr[3] = { -0.30, 0.115, 0.11 };
    for (int i = 0; i < 3; ++i) {
        rtt_t[i] = fx_to_q31(tr[i], rtt_q.pos_exp);
        rtt_tf[i] = (float)tr[i];
        rtt_s[i] = i == 0 ? fx_rad_to_q31(sr[i]) : fx_to_q31(sr[i], rtt_q.pos_exp);
        rtt_sf[i] = (float)sr[i];
        rtt_near[i] = i == 0 ? fx_rad_to_q31(nr[i]) : fx_to_q31(nr[i], rtt_q.pos_exp);
        rtt_nearf[i] = (float)nr[i];
    }
    wt_ikx_rr_cfg_init(&wt_robot_rr_planar, &rr_f);
    wt_ikx_rr_cfg_q31_init(&rr_f, &rr_q);
    rr_f1 = rr_fk = rr_f;
    rr_f1.max_iter = 1;
    rr_fk.max_iter = 1 + KITER;
    rr_f1.tol_m = rr_fk.tol_m = 1e-30f;
    rr_q1 = rr_qk = rr_q;
    rr_q1.max_iter = 1;
    rr_qk.max_iter = 1 + KITER;
    rr_q1.tol2 = rr_qk.tol2 = 0u;
    const double qt[2] = { 0.4, 1.1 }, l1 = (double)rr_f.l1_m, l2 = (double)rr_f.l2_m;
    const double trr[2] = { l1 * cos(qt[0]) + l2 * cos(qt[0] + qt[1]), l1 * sin(qt[0]) + l2 * sin(qt[0] + qt[1]) };
    const double srr[2] = { 0.0, 1.6 }, nrr[2] = { 0.43, 1.07 };
    for (int i = 0; i < 2; ++i) {
        rr_t[i] = fx_to_q31(trr[i], rr_q.pos_exp);
        rr_tf[i] = (float)trr[i];
        rr_s[i] = fx_rad_to_q31(srr[i]);
        rr_sf[i] = (float)srr[i];
        rr_near[i] = fx_rad_to_q31(nrr[i]);
        rr_nearf[i] = (float)nrr[i];
    }
    wt_ikx_pp_cfg_init(&wt_robot_pp_gantry, &pp_f);
    wt_ikx_pp_cfg_q31_init(&pp_f, &pp_q);
    const double tp[2] = { 0.21, 0.33 }, sp[2] = { 0.3, 0.2 };
    for (int i = 0; i < 2; ++i) {
        pp_t[i] = fx_to_q31(tp[i], pp_q.pos_exp);
        pp_tf[i] = (float)tp[i];
        pp_s[i] = fx_to_q31(sp[i], pp_q.pos_exp);
        pp_sf[i] = (float)sp[i];
    }
    for (int i = 0; i < 3; ++i) {
        wt_drive_cfg_from_motor(&wt_robot_rtt.j[i].motor, 0.02f, &dcfg[i]);
        wt_drive_cfg_q31_init(&dcfg[i], &dq[i]);
        tau_f[i] = 0.3f * (float)(i + 1);
        qd_f[i] = 0.01f * (float)(i + 1); /* inside the Coulomb ramp: the full formula */
        (void)wt_q31_from_f32(tau_f[i], dq[i].tau_exp, &tau_q[i]);
        (void)wt_q31_from_f32(qd_f[i], dq[i].qd_exp, &qd_q[i]);
    }
}

int main(void)
{
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
    setup();
    cordic_init();
    report("wt_q31_sincos", measure(w_sincos, w_empty), "call");
    semihost_write0("bench      wt_q31_sincos worst error ");
    semihost_write_float(sincos_err(wt_q31_sincos));
    semihost_write0(" LSB over 8192 angles\n");
    report("CORDIC sincos (30 iterations, comparison)", measure(w_cordic, w_empty), "call");
    semihost_write0("bench      CORDIC sincos worst error ");
    semihost_write_float(sincos_err(cordic_sincos));
    semihost_write0(" LSB over 8192 angles\n");
    report("sinf + cosf (newlib, comparison)", measure(w_sincosf, w_empty), "call");
    report("wt_q31_div", measure(w_div, w_empty), "call");
    report("wt_u64_isqrt", measure(w_sqrt, w_empty), "call");
    report("wt_q31_from_f32", measure(w_from_f32, w_empty), "call");
    report("wt_q31_to_f32", measure(w_to_f32, w_empty), "call");
    per_iteration("wt_ikx_rtt_q31", w_rtt_q1, w_rtt_qk);
    per_iteration("wt_ikx_rtt_f32", w_rtt_f1, w_rtt_fk);
    per_iteration("wt_ikx_rr_q31 ", w_rr_q1, w_rr_qk);
    per_iteration("wt_ikx_rr_f32 ", w_rr_f1, w_rr_fk);
    const float ik_rtt_q = per_call("wt_ikx_rtt_q31 tracking", w_rtt_qn, "call (seed 6 mm / 0.009 rad off)");
    const float ik_rtt_f = per_call("wt_ikx_rtt_f32 tracking", w_rtt_fn, "call (seed 6 mm / 0.009 rad off)");
    const float ik_rr_q = per_call("wt_ikx_rr_q31 tracking", w_rr_qn, "call (seed 0.03 rad off)");
    const float ik_rr_f = per_call("wt_ikx_rr_f32 tracking", w_rr_fn, "call (seed 0.03 rad off)");
    const float ik_pp_q = per_call("wt_ikx_pp_q31", w_pp_q, "call (one update, converged)");
    const float ik_pp_f = per_call("wt_ikx_pp_f32", w_pp_f, "call (one update, converged)");
    const float v1 = measure(w_volt_q1, w_empty), v3 = measure(w_volt_q3, w_empty);
    report("wt_drive_voltage_q31", (v3 - v1) / 2.0f, "joint");
    report("wt_drive_voltage_q31 n=3", v3, "call");
    const float f3 = measure(w_volt_f3, w_empty);
    report("wt_drive_voltage_f32 n=3", f3, "call");
    /* machine-readable, per robot: the fixed-point path's stages (the IK
     * tracking call and the voltage law, per call for the robot's joints)
     * beside their float twins on the same core (make bench:
     * build/bench/results.json, m3_instr) */
    const char *names[3] = { "rtt", "rr_planar", "pp_gantry" };
    const float ikq[3] = { ik_rtt_q, ik_rr_q, ik_pp_q }, ikf[3] = { ik_rtt_f, ik_rr_f, ik_pp_f };
    const int nj[3] = { 3, 2, 2 };
    const float vj = (v3 - v1) / 2.0f, vjf = f3 / 3.0f;
    for (int k = 0; k < 3; ++k) {
        semihost_write0("bench-fixed-json {\"robot\": \"");
        semihost_write0(names[k]);
#if defined(__ARM_FP)
        semihost_write0("\", \"core\": \"m4f\"");
#else
        semihost_write0("\", \"core\": \"m3\"");
#endif
        semihost_write0(", \"ik_q31\": ");
        semihost_write_int((long)(ikq[k] + 0.5f));
        semihost_write0(", \"ik_f32\": ");
        semihost_write_int((long)(ikf[k] + 0.5f));
        semihost_write0(", \"law_voltage_q31\": ");
        semihost_write_int((long)(v1 + vj * (float)(nj[k] - 1) + 0.5f));
        semihost_write0(", \"law_voltage_f32\": ");
        semihost_write_int((long)(vjf * (float)nj[k] + 0.5f));
        semihost_write0("}\n");
    }
    semihost_write0(fails ? "bench: FAILED\n" : "bench: done\n");
    return fails ? 1 : 0;
}
