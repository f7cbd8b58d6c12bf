/* bench_ctl.c — the whole control cycle (wt_ctl_step) on the Cortex-M4F
 * instruction set and FPU, in closed loop with the loopback plant of
 * hal_cortexm.h: rtt on the demo helix and ur5 on the demo saddle.
 *
 * Run under QEMU with `-icount shift=0` (make bench: arm-bench-ctl): the
 * controller's execution clock then counts instructions, and each cycle's
 * count during the weld is collected; p50/p99/max are exact (sorted).
 * Instructions, not cycles: on a Cortex-M4F most FPU and integer
 * instructions take 1 cycle, VDIV/VSQRT 14, loads 2, taken branches 2–4, so
 * cycles are roughly 1.2–1.5× the count; at 168 MHz, 1000 instructions are
 * about 6–9 µs. As a check it also asserts the weld runs with no fault and
 * the controller's estimate of the tracking error stays below 0.1 mm.
 * Prints "bench-ctl: ok" at the end. */
#include <math.h>
#include <string.h>

#include "hal_cortexm.h"
#include "semihost.h"
#include "wt_ctl.h"
#include "wt_kin.h"
#include "wt_seam.h"

extern const wt_robot wt_robot_rtt, wt_robot_ur5;

#define NREC 3000
static uint32_t rec[NREC];
static wt_ctl ctl;
static hal_cm_ctx hc;
static wt_seam_f32 seam;
static wt_seam_node_f32 table[512];
static int fails;

static void sort_u32(uint32_t *v, int n)
{
    for (int i = 1; i < n; ++i) { /* insertion sort: once, 3000 entries */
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

static void run(const char *name, const wt_robot *r, wt_seam_kind kind, float work_rad)
{
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    cfg.deadline_s = 1.0f; /* instructions, not time: no deadline faults here */
    if (wt_ctl_init(&ctl, r, &cfg) != WT_OK) {
        semihost_write0("bench-ctl FAIL: init\n");
        ++fails;
        return;
    }
    wt_seam_def_f32 def;
    wt_seam_def_default_f32(&def, kind);
    memcpy(def.place, r->work_origin, sizeof def.place);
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
    job.torch.work_rad = work_rad;
    job.weave.shape = WT_WEAVE_NONE;
    hal_cm_init(&hc, r, &ctl, cfg.period_s);
    hal_t hal = { &hal_cm_ops, &hc };
    hal_cm_push(&hc, HAL_CMD_ENABLE, NULL);
    int n = 0, started = 0;
    float err_max = 0.0f;
    for (long k = 0; k < 200000 && n < NREC; ++k) {
        wt_ctl_step(&ctl, &hal);
        const wt_ctl_status *st = wt_ctl_get_status(&ctl);
        if (!started && st->state == WT_CTL_READY) {
            hal_cm_push(&hc, HAL_CMD_START, &job);
            started = 1;
        }
        if (st->state == WT_CTL_FAULT || (started && st->state == WT_CTL_READY && st->reason != WT_R_NONE)) {
            semihost_write0("bench-ctl FAIL: ");
            semihost_write0(name);
            semihost_write0(": ");
            semihost_write0(wt_ctl_reason_str(st->reason));
            semihost_write0("\n");
            ++fails;
            return;
        }
        if (st->state == WT_CTL_TRACKING && st->phase == WT_PH_WELD) {
            rec[n++] = (uint32_t)(st->exec_last_us * 1000.0f + 0.5f); /* ns = instructions */
            if (st->err_pos_m > err_max) err_max = st->err_pos_m;
        }
        hal.ops->wait_period(hal.ctx);
    }
    sort_u32(rec, n);
    semihost_write0("bench-ctl m4f ");
    semihost_write0(name);
    line(": weld cycles ", n, "");
    line(", instructions per control cycle p50 ", (long)rec[n / 2], "");
    line(" p99 ", (long)rec[(n * 99) / 100], "");
    line(" max ", (long)rec[n - 1], "\n");
    semihost_write0("bench-ctl m4f ");
    semihost_write0(name);
    semihost_write0(": controller's tracking error estimate max ");
    semihost_write_float(err_max * 1e3f);
    semihost_write0(" mm\n");
    /* where the cycle's instructions go: the pieces, at the final state */
    {
        wt_travel_state_f32 ts;
        wt_seam_point_f32 pt;
        wt_torch_target_f32 tg;
        uint64_t a, b;
        hal_cm_ops.perf_ns(&hc, &a);
        for (int k = 0; k < 20; ++k) {
            wt_travel_eval_f32(&ctl.travel, 1.0f + 0.01f * (float)k, &ts);
            wt_seam_eval_f32(&seam, ts.s_m, &pt);
            wt_torch_target_at_f32(&pt, &job.torch, ts.sd_m_s, ts.sdd_m_s2, NULL, &tg);
        }
        hal_cm_ops.perf_ns(&hc, &b);
        line("  setpoint (travel+seam+torch) ", (long)((b - a) / 20u), "");
        wt_ik_result res;
        float qk[WT_MAX_JOINTS];
        memcpy(qk, ctl.q_ik, sizeof qk);
        hal_cm_ops.perf_ns(&hc, &a);
        for (int k = 0; k < 20; ++k) wt_ik_dls_f32(r, &ctl.ik_track.dls, tg.T, qk, &res, NULL, 0);
        hal_cm_ops.perf_ns(&hc, &b);
        line(", IK (tracking cfg) ", (long)((b - a) / 20u), "");
        line(" (", res.iterations, " iter)");
        wt_law_ref ref;
        memset(&ref, 0, sizeof ref);
        for (int k = 0; k < 3; ++k) {
            ref.cart.p_m[k] = tg.T[4 * k + 3];
            for (int l = 0; l < 3; ++l) ref.cart.R[3 * k + l] = tg.T[4 * k + l];
            ref.cart.v_m_s[k] = tg.v[k];
        }
        wt_law_out lo;
        wt_law_state ls = ctl.law_state;
        hal_cm_ops.perf_ns(&hc, &a);
        for (int k = 0; k < 20; ++k) wt_law_step_f32(&ctl.law_cart, &ls, ctl.q, ctl.qd, &ref, 1e-3f, &lo);
        hal_cm_ops.perf_ns(&hc, &b);
        line(", law (Cartesian) ", (long)((b - a) / 20u), "\n");
    }
    if (!(err_max < 1e-4f)) {
        semihost_write0("bench-ctl FAIL: tracking error estimate too large\n");
        ++fails;
    }
}

static volatile float vsink;
int main(void)
{
    {
        uint64_t a, b;
        hal_cm_init(&hc, &wt_robot_rtt, &ctl, 1e-3f);
        float x = 0.1f, acc = 0.0f;
        hal_cm_ops.perf_ns(&hc, &a);
        for (int k = 0; k < 100; ++k) { acc += sinf(x); x += 0.37f; }
        hal_cm_ops.perf_ns(&hc, &b);
        vsink = acc;
        line("  sinf: ", (long)((b - a) / 100u), " instructions per call\n");
        float T[16], q[3] = { 0.1f, 0.4f, 0.6f };
        hal_cm_ops.perf_ns(&hc, &a);
        for (int k = 0; k < 100; ++k) { wt_fk_f32(&wt_robot_rtt, q, T); q[0] += 0.01f; }
        hal_cm_ops.perf_ns(&hc, &b);
        vsink = T[3];
        line("  fk rtt: ", (long)((b - a) / 100u), "");
        float J[18];
        hal_cm_ops.perf_ns(&hc, &a);
        for (int k = 0; k < 100; ++k) { wt_jacobian_f32(&wt_robot_rtt, q, J, T); q[0] += 0.01f; }
        hal_cm_ops.perf_ns(&hc, &b);
        vsink = J[3];
        line(", jacobian rtt: ", (long)((b - a) / 100u), "\n");
    }
    run("rtt helix", &wt_robot_rtt, WT_SEAM_HELIX, 0.0f);
    run("ur5 saddle", &wt_robot_ur5, WT_SEAM_SADDLE, 0.7853982f);
    semihost_write0(fails ? "bench-ctl: FAILED\n" : "bench-ctl: ok\n");
    return fails ? 1 : 0;
}
