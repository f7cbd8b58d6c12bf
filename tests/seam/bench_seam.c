/* bench_seam.c — host timing of the seam path (f32, as in the firmware, and
 * f64): ns per wt_seam_eval with s advancing as in the control cycle, the
 * init (tracing) time, and one whole cycle on the saddle. Reports; fails only
 * on gross regressions (> 20 µs per eval on the host), the target budget is
 * bench-seam-m4f's instruction count. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "wt_seam.h"
#include "wt_torch.h"
#include "wt_travel.h"
#include "wt_weave.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static wt_seam_node_f32 tab[4000];
static wt_seam_f32 sm;
static int fails;

static void bench(const char *name, wt_seam_def_f32 *d)
{
    double t0 = now();
    if (wt_seam_init_f32(&sm, d, tab, 4000) != WT_OK) { printf("%s: init failed\n", name); ++fails; return; }
    const double tinit = now() - t0;
    const float L = wt_seam_length_f32(&sm);
    const int n = 200000;
    volatile float sink = 0;
    t0 = now();
    for (int k = 0; k < n; ++k) {
        wt_seam_point_f32 p;
        wt_seam_eval_f32(&sm, L * (float)k / (float)n, &p);
        sink += p.p_m[0];
    }
    const double per = (now() - t0) / n;
    printf("bench-seam %-24s eval %7.0f ns   init %8.1f us  (%u nodes)\n", name, per * 1e9, tinit * 1e6,
           wt_seam_nodes_used_f32(&sm));
    if (per > 20e-6) { printf("  FAIL: above 20 us per eval\n"); ++fails; }
}

int main(void)
{
    wt_seam_def_f32 d;
    const wt_seam_kind ks[] = { WT_SEAM_LINE, WT_SEAM_ARC, WT_SEAM_HELIX, WT_SEAM_CURVE, WT_SEAM_ISECT, WT_SEAM_SADDLE,
                                WT_SEAM_PASSES };
    for (int i = 0; i < 7; ++i) {
        wt_seam_def_default_f32(&d, ks[i]);
        bench(wt_seam_kind_str(ks[i]), &d);
    }
    wt_seam_def_default_f32(&d, WT_SEAM_CURVE);
    d.u.curve.shape.kind = WT_SURF_SUPERELLIPSE;
    d.u.curve.shape.semi_m[1] = 0.03f;
    d.u.curve.shape.exponent = 6.0f;
    d.step_m = 0.001f;
    bench("curve superellipse n=6", &d);
    /* one full cycle on the saddle */
    wt_seam_def_default_f32(&d, WT_SEAM_SADDLE);
    wt_seam_init_f32(&sm, &d, tab, 4000);
    static wt_travel_f32 tr;
    const wt_travel_limits_f32 lim = { 0.01f, 0.1f, 1.0f };
    wt_travel_plan_seam_f32(&tr, &lim, &sm, 0);
    const wt_weave_cfg_f32 wv = { WT_WEAVE_ZIGZAG, 0.002f, 2.0f, 0, 0, 0, 0.05f, 0.05f, 0.05f, 0.2f, 0.005f };
    const wt_torch_cfg_f32 tc = { 0, 0, 1 };
    const int n = 100000;
    volatile float sink = 0;
    const double t0 = now();
    for (int k = 0; k < n; ++k) {
        const float t = tr.total_s * (float)k / (float)n;
        wt_travel_state_f32 ts;
        wt_seam_point_f32 p;
        wt_weave_offset_f32 wo;
        wt_torch_target_f32 tg;
        wt_travel_eval_f32(&tr, t, &ts);
        wt_seam_eval_f32(&sm, ts.s_m, &p);
        wt_weave_eval_f32(&wv, t, ts.s_m, ts.sd_m_s, ts.sdd_m_s2, wt_seam_length_f32(&sm), &wo);
        wt_torch_target_at_f32(&p, &tc, ts.sd_m_s, ts.sdd_m_s2, &wo, &tg);
        sink += tg.T[3];
    }
    printf("bench-seam %-24s %7.0f ns  (travel + eval + weave + torch, f32)\n", "cycle saddle",
           (now() - t0) / n * 1e9);
    return fails ? 1 : 0;
}
