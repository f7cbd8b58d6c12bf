/* m4f_feat.c — joint-feature extraction (firmware/wt_feat.h) on the
 * Cortex-M4F instruction set: QEMU mps2-an386 with -icount shift=0, SysTick
 * calibrated to instructions (hal/cortexm/icount.h). For each joint kind, 50
 * synthetic 640-point profiles (tests/feat/feat_synth.h: 20 mm field of view
 * at 80 mm, 30 µm noise, 5 % outliers, 2 % dropouts) are generated ON the
 * target, extracted, timed (mean and maximum instructions per profile) and
 * checked against their truth (root within 50 µm, found every time).
 * Budgets ≈ 1.25 × the counts measured when they were set (regression
 * guards; docs/seam-tracking.md has the numbers). Prints
 * "feat-m4f: correctness ok" and "feat-m4f: budget ok" (or FAIL lines). */
#include <math.h>
#include <stdint.h>

#include "feat_synth.h"
#include "icount.h"
#include "semihost.h"
#include "wt_feat.h"

#define NPTS 640
#define NPROF 50

static float X[NPTS], Z[NPTS];
static wt_feat_work work;
static float ipt;
static int bad_results, over_budget;

static uint32_t instr(uint32_t t) { return (uint32_t)((float)t * ipt + 0.5f); }

static void line(const char *a, const char *b)
{
    semihost_write0("feat-m4f: ");
    semihost_write0(a);
    semihost_write0(b);
    semihost_write0("\n");
}

static void bench(const char *name, int kind, uint32_t budget)
{
    fs_rng g = { 1000u + (uint64_t)kind };
    const fs_scan sc = { 0.08f, 0.02f, NPTS, 3e-5f, 0.05f, 0.02f };
    wt_feat_cfg c;
    wt_feat_cfg_default(&c, kind == 0 ? WT_FEAT_CORNER : kind == 1 ? WT_FEAT_LAP : kind == 2 ? WT_FEAT_VGROOVE
                                                                                              : WT_FEAT_BUTT);
    uint64_t sum = 0;
    uint32_t mx = 0;
    float worst = 0;
    int found = 0;
    for (int k = 0; k < NPROF; ++k) {
        const float r[2] = { 0.006f * (fs_unif(&g) - 0.5f), 0.08f + 0.01f * (fs_unif(&g) - 0.5f) };
        const float dev = 0.26f * (2.0f * fs_unif(&g) - 1.0f);
        fs_joint j;
        if (kind == 0) fs_corner(&j, r, 1.5707963f, -0.7853982f + dev);
        else if (kind == 1) fs_lap(&j, r, 0.003f, -0.7853982f + dev);
        else if (kind == 2) fs_vgroove(&j, r, 1.0471976f, 0.01f, 0.0f, dev);
        else fs_butt(&j, r, 0.001f, dev);
        fs_profile(&j, &sc, &g, X, Z);
        wt_feat_result res;
        const uint32_t t0 = icount_ticks();
        const wt_status st = wt_feat_extract(&c, X, Z, NPTS, &work, &res);
        const uint32_t n = instr(icount_since(t0));
        if (st != WT_OK) { line("FAIL status ", name); ++bad_results; return; }
        sum += n;
        if (n > mx) mx = n;
        if (res.found) {
            ++found;
            const float e = sqrtf((res.root_m[0] - j.root[0]) * (res.root_m[0] - j.root[0]) +
                                  (res.root_m[1] - j.root[1]) * (res.root_m[1] - j.root[1]));
            if (e > worst) worst = e;
        }
    }
    semihost_write0("feat-m4f: ");
    semihost_write0(name);
    semihost_write0(": mean ");
    semihost_write_int((long)(sum / NPROF));
    semihost_write0(" instr, max ");
    semihost_write_int((long)mx);
    semihost_write0(" instr per 640-point profile (budget ");
    semihost_write_int((long)budget);
    semihost_write0("), found ");
    semihost_write_int(found);
    semihost_write0("/50, root error max ");
    semihost_write_float(worst * 1e6f);
    semihost_write0(" um\n");
    if (found != NPROF || !(worst <= 5e-5f)) { line("FAIL accuracy ", name); ++bad_results; }
    if (mx > budget) { line("FAIL budget ", name); ++over_budget; }
}

int main(void)
{
    ipt = icount_start();
    if (!(ipt > 0.0f)) {
        semihost_write0("feat-m4f: SysTick does not advance\nfeat-m4f: correctness FAILED\n");
        return 1;
    }
    bench("corner 90 deg", 0, 240000);
    bench("lap 3 mm", 1, 400000);
    bench("vgroove 60 deg", 2, 300000);
    bench("butt gap 1 mm", 3, 190000);
    semihost_write0(bad_results ? "feat-m4f: correctness FAILED\n" : "feat-m4f: correctness ok\n");
    semihost_write0(over_budget ? "feat-m4f: budget FAILED\n" : "feat-m4f: budget ok\n");
    return bad_results ? 1 : 0;
}
