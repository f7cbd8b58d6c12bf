/* Through-arc seam tracking (firmware/wt_tast.h, the ARC-ADAPTER
 * wt_tast_corr.h) on synthetic currents and in closed loop with the power
 * source (sim/wt_arc.h) and an analytic joint written here.
 *
 * The joint, in the seam's cross-section (us, ns): laser's fillet — the
 * floor plate below ns = E_z, the wall plate at us < E_y (the wall on the
 * −us side), E = the actual seam's offset from the programmed one; or a
 * symmetric V-groove (faces at ±β, material below both). The CTWD is the
 * first hit of the torch axis d from the contact tip (TCP − c0·d) on the
 * union of the plates' half-spaces: min over the two planes (a ray from
 * outside enters the union where it enters the first half-space).
 *
 * Shown:
 *  - static current, exact weave (wt_weave), no noise: e recovered to 1e-6 m
 *    (fillet with a leaning torch and V-groove), with learned and with set
 *    references (the set ones computed here in double);
 *  - the source's first-order lag (15 ms) compensated by delay_s: within 3 %;
 *  - ripple σ 15 A: the per-cycle scatter matches the reported standard
 *    error (quality), an arc outage invalidates its cycle only;
 *  - closed loop (the case): the fillet's actual seam drifting 3 mm
 *    laterally and 2 mm in height over 300 mm at 10 mm/s, weave 3 mm wide
 *    (and 3 mm amplitude) at 2 Hz, the torch following its reference with a
 *    20 ms lag: lateral and CTWD error RMS <= 0.5 mm after the first 3 weave
 *    cycles; without TAST the error is the drift (3 mm / 2 mm at the end).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wt_arc.h"
#include "wt_process.h"
#include "wt_tast.h"
#include "wt_tast_corr.h"
#include "wt_weave.h"

#define DT 1e-3
#define C0 0.015
#define PI 3.14159265358979323846

typedef struct {
    int vgroove;        /* 0 fillet (floor +us side, wall −us), 1 symmetric V */
    double beta;        /* V: the faces' slope angle from us; fillet: the included angle (0: 90°) */
    double d[2];        /* torch axis (toward the work), unit */
} joint_t;

static joint_t fillet(double work_deg)
{
    joint_t j = {0, 0, {-sin(work_deg * PI / 180), -cos(work_deg * PI / 180)}};
    return j;
}

/* plane (point q, outward normal n): λ where o + λd enters n·(x − q) < 0 */
static double hit(const double o[2], const double d[2], const double q[2], const double n[2])
{
    double nd = n[0] * d[0] + n[1] * d[1];
    if (nd >= 0) return INFINITY;
    return (n[0] * (q[0] - o[0]) + n[1] * (q[1] - o[1])) / nd;
}

static void faces(const joint_t *j, double nl[2], double nr[2])
{
    if (!j->vgroove) { /* left (+us) sees the floor, right the wall */
        double th = j->beta > 0 ? j->beta : PI / 2;
        nl[0] = 0, nl[1] = 1;
        nr[0] = sin(th), nr[1] = -cos(th);
    } else {            /* the +us face rises to +us: its normal points to −us */
        nl[0] = -sin(j->beta), nl[1] = cos(j->beta);
        nr[0] = sin(j->beta), nr[1] = cos(j->beta);
    }
}

/* CTWD of the torch tip at p (us, ns) over the joint with its root at E */
static double ctwd(const joint_t *j, const double p[2], const double E[2])
{
    double o[2] = {p[0] - C0 * j->d[0], p[1] - C0 * j->d[1]}, nl[2], nr[2];
    faces(j, nl, nr);
    double a = hit(o, j->d, E, nl), b = hit(o, j->d, E, nr);
    return a < b ? a : b;
}

static void sens(const joint_t *j, float al[2], float ar[2])
{
    double nl[2], nr[2];
    faces(j, nl, nr);
    float fl[2] = {(float)nl[0], (float)nl[1]}, fr[2] = {(float)nr[0], (float)nr[1]};
    float d[2] = {(float)j->d[0], (float)j->d[1]};
    assert_int_equal(wt_tast_sens_face(fl, d, al), WT_OK);
    assert_int_equal(wt_tast_sens_face(fr, d, ar), WT_OK);
}

static wt_weave_cfg_f32 weave(float amp, float freq)
{
    wt_weave_cfg_f32 w;
    memset(&w, 0, sizeof w);
    w.shape = WT_WEAVE_SINE;
    w.amplitude_m = amp;
    w.freq_hz = freq;
    return w;
}

static const double I0 = 1860.0 * 8.0 / 60.0, S = -7000.0;

/* ---------------------------------------------------------------- sensitivities */

static void test_sens_face(void **st)
{
    (void)st;
    /* a = ∂CTWD/∂E by central differences on the ray cast */
    joint_t js[2] = {fillet(45), fillet(30)};
    for (int k = 0; k < 2; k++) {
        float al[2], ar[2];
        sens(&js[k], al, ar);
        double pl[2] = {0.0015, 0}, pr[2] = {-0.0015, 0}, h = 1e-5;
        for (int c = 0; c < 2; c++) {
            double Ep[2] = {0, 0}, Em[2] = {0, 0};
            Ep[c] = h, Em[c] = -h;
            double fl = (ctwd(&js[k], pl, Ep) - ctwd(&js[k], pl, Em)) / (2 * h);
            double fr = (ctwd(&js[k], pr, Ep) - ctwd(&js[k], pr, Em)) / (2 * h);
            assert_true(fabs(fl - al[c]) < 1e-5);
            assert_true(fabs(fr - ar[c]) < 1e-5);
        }
    }
    float a[2], n[2] = {0, 1}, dg[2] = {1, -0.05f};
    assert_int_equal(wt_tast_sens_face(n, dg, a), WT_E_ARG); /* grazing */
    float up[2] = {0, 1};
    assert_int_equal(wt_tast_sens_face(n, up, a), WT_E_ARG); /* facing away */
}

/* The standard joints' sensitivities (wt_tast_sens_fillet / _vgroove)
 * against central differences of the ray cast on that joint: fillets of
 * 60°, 90°, 120° with the torch bisecting (work = 90° − θ/2) and off it,
 * V-grooves of 60° and 90° with a vertical and a tilted torch. */
static void test_sens_joints(void **st)
{
    (void)st;
    const double th[3] = {60, 90, 120}, dw[2] = {0, 10};
    for (int v = 0; v < 2; v++)
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 2; k++) {
                if (v && i == 2) continue;
                double ang = (v ? (i == 0 ? 60 : 90) : th[i]) * PI / 180;
                double w = v ? dw[k] * PI / 180 : (PI / 2 - ang / 2) + dw[k] * PI / 180;
                joint_t j = {v, v ? (PI - ang) / 2 : ang, {-sin(w), -cos(w)}};
                float al[2], ar[2];
                wt_status r = v ? wt_tast_sens_vgroove((float)ang, (float)w, al, ar)
                                : wt_tast_sens_fillet((float)ang, (float)w, al, ar);
                assert_int_equal(r, WT_OK);
                double pl[2] = {0.0015, 0}, pr[2] = {-0.0015, 0}, h = 1e-6;
                for (int c = 0; c < 2; c++) {
                    double Ep[2] = {0, 0}, Em[2] = {0, 0};
                    Ep[c] = h, Em[c] = -h;
                    double fl = (ctwd(&j, pl, Ep) - ctwd(&j, pl, Em)) / (2 * h);
                    double fr = (ctwd(&j, pr, Ep) - ctwd(&j, pr, Em)) / (2 * h);
                    assert_true(fabs(fl - al[c]) < 1e-4 * (1 + fabs(fl)));
                    assert_true(fabs(fr - ar[c]) < 1e-4 * (1 + fabs(fr)));
                }
            }
    float a[2], b[2];
    assert_int_equal(wt_tast_sens_fillet(0.2f, 0.0f, a, b), WT_E_ARG);
    assert_int_equal(wt_tast_sens_fillet(NAN, 0.0f, a, b), WT_E_NONFINITE);
    assert_int_equal(wt_tast_sens_fillet(1.5707963f, 1.5f, a, b), WT_E_ARG); /* torch along the floor */
}

/* ---------------------------------------------------------------- open loop */

typedef struct {
    double tau;        /* 0: static current */
    double ripple;
    int outage_cycle;  /* current 0 for 30 ms in this cycle (0: none) */
    double E_after[2]; /* the seam's offset from t = 1 s (2 learning cycles before) */
} synth_t;

/* Runs 20 s; returns the number of valid cycles; err_max/err_rms of e vs E
 * (valid cycles), mean quality and mean reported se via quality. */
static int run_synth(const joint_t *j, const synth_t *sy, wt_tast_cfg *tc, double *err_max, double *err_rms,
                     double *q_mean, int *invalid)
{
    wt_tast t;
    assert_int_equal(wt_tast_start(&t, tc), WT_OK);
    wt_weave_cfg_f32 w = weave(tc->amp_m, 2.0f);
    uint64_t seed = 12345;
    double I = I0, emax = 0, e2 = 0, qs = 0;
    int nv = 0, ninv = 0;
    wt_arc_cfg ac;
    wt_arc_cfg_default(&ac, 8.0 / 60.0, 22.0, C0);
    ac.ripple_A = sy->ripple;
    ac.tau_s = sy->tau > 0 ? sy->tau : 0.015;
    ac.ignite_s = 0;
    ac.seed = seed;
    wt_arc arc;
    assert_int_equal(wt_arc_init(&arc, &ac, NULL, 0), 0);
    wt_arc_cmd on = {WT_ARC_WELD, -1, 0};
    for (int k = 0; k < 20000; k++) {
        double tt = k * DT;
        wt_weave_offset_f32 off;
        assert_int_equal(wt_weave_eval_f32(&w, (float)tt, 0, 0, 0, 0, &off), WT_OK);
        double E[2] = {0, 0};
        if (tt >= 1.0) E[0] = sy->E_after[0], E[1] = sy->E_after[1];
        double p[2] = {off.c[1], 0};
        double c = ctwd(j, p, E);
        if (sy->tau > 0 || sy->ripple > 0) {
            wt_arc_meas m;
            wt_arc_step(&arc, DT, c, &on, &m);
            I = m.current_A;
        } else {
            I = I0 + S * (c - C0);
        }
        int cyc = (int)(tt * 2.0) + 1;
        if (cyc == sy->outage_cycle && fmod(tt * 2.0, 1.0) > 0.3 && fmod(tt * 2.0, 1.0) < 0.36) I = 0;
        wt_tast_in in = {(float)I, off.c[1], off.phase, (float)(0.01 * tt), {0, 0}};
        wt_tast_meas m;
        if (wt_tast_sample(&t, &in, &m)) {
            if (!m.valid) {
                if (!m.learning) ninv++;
                continue;
            }
            double ex = m.e_m[0] - E[0], ez = m.e_m[1] - E[1], e = sqrt(ex * ex + ez * ez);
            if (tt < 1.6) continue; /* the cycle that straddles the step */
            emax = fmax(emax, e);
            e2 += e * e;
            qs += m.quality;
            nv++;
        }
    }
    *err_max = emax;
    *err_rms = nv ? sqrt(e2 / nv) : NAN;
    *q_mean = nv ? qs / nv : 0;
    if (invalid) *invalid = ninv;
    return nv;
}

static void cfg_for(const joint_t *j, wt_tast_cfg *tc, float amp, float delay)
{
    float al[2], ar[2];
    sens(j, al, ar);
    wt_tast_cfg_default(tc, (float)S, amp, (float)DT, al, ar);
    tc->delay_s = delay;
}

static void test_static_exact(void **st)
{
    (void)st;
    joint_t js[3] = {fillet(45), fillet(30), {1, 30 * PI / 180, {0, -1}}};
    for (int k = 0; k < 3; k++) {
        wt_tast_cfg tc;
        cfg_for(&js[k], &tc, 0.0015f, 0.0f);
        synth_t sy = {0, 0, 0, {0.0004, -0.0003}};
        double emax, erms, q;
        int nv = run_synth(&js[k], &sy, &tc, &emax, &erms, &q, NULL);
        printf("  joint %d: %d cycles, |e - E| max %.3g m\n", k, nv, emax);
        assert_true(nv >= 36);
        assert_true(emax < 1e-6);
    }
}

static void test_set_reference(void **st)
{
    (void)st;
    /* the references computed here in double: the mean static current over
     * the window samples of one weave cycle at E = 0 */
    joint_t j = fillet(45);
    const double A = 0.0015, win = 0.6;
    double sl = 0, sr = 0;
    int nl = 0, nr = 0;
    for (int k = 0; k < 500; k++) {
        double y = A * sin(2 * PI * 2.0 * k * DT), E[2] = {0, 0}, p[2] = {y, 0};
        double I = I0 + S * (ctwd(&j, p, E) - C0);
        if (y / A >= win) sl += I, nl++;
        if (y / A <= -win) sr += I, nr++;
    }
    wt_tast_cfg tc;
    cfg_for(&j, &tc, (float)A, 0.0f);
    tc.learn_cycles = 0;
    tc.ref_left_A = (float)(sl / nl);
    tc.ref_right_A = (float)(sr / nr);
    assert_true(fabs(tc.ref_left_A - I0) < 1e-3); /* the floor: CTWD c0 all across */
    synth_t sy = {0, 0, 0, {-0.0005, 0.0002}};
    double emax, erms, q;
    int nv = run_synth(&j, &sy, &tc, &emax, &erms, &q, NULL);
    assert_true(nv >= 36);
    assert_true(emax < 2e-6);
    /* a set reference 7 A off: a 1 mm CTWD bias on the floor's side, seen as
     * the floor 1 mm / a_L = 0.707 mm lower */
    tc.ref_left_A += 7.0f;
    run_synth(&j, &sy, &tc, &emax, &erms, &q, NULL);
    assert_true(fabs(emax - 0.001 / sqrt(2.0)) < 2e-6);
}

static void test_lag_compensated(void **st)
{
    (void)st;
    joint_t j = fillet(45);
    wt_tast_cfg tc;
    double emax0, emax, erms, q;
    synth_t sy = {0.015, 0, 0, {0.0005, 0.0005}};
    cfg_for(&j, &tc, 0.0015f, 0.0f);
    run_synth(&j, &sy, &tc, &emax0, &erms, &q, NULL);
    cfg_for(&j, &tc, 0.0015f, 0.015f);
    run_synth(&j, &sy, &tc, &emax, &erms, &q, NULL);
    printf("  tau 15 ms: |e - E| max %.3g m without the delay, %.3g m with (|E| 0.71 mm)\n", emax0, emax);
    assert_true(emax < 0.03 * 0.000707);
}

static void test_noise_and_outage(void **st)
{
    (void)st;
    joint_t j = fillet(45);
    wt_tast_cfg tc;
    cfg_for(&j, &tc, 0.0015f, 0.015f);
    synth_t sy = {0.015, 15.0, 0, {0.0005, 0.0005}};
    double emax, erms, q;
    int inval;
    int nv = run_synth(&j, &sy, &tc, &emax, &erms, &q, &inval);
    /* the quality's standard error: se = (1 − q)·max_se */
    double se = (1 - q) * tc.max_se_m;
    printf("  ripple 15 A: %d cycles, |e - E| RMS %.3g m max %.3g m, reported se %.3g m (q %.2f)\n", nv, erms,
           emax, se, q);
    assert_int_equal(inval, 0);
    assert_true(nv >= 36);
    assert_true(erms < 0.25e-3);
    assert_true(erms < 2.0 * se && erms > 0.3 * se); /* the quality means what it says */
    sy.outage_cycle = 10;
    int nv2 = run_synth(&j, &sy, &tc, &emax, &erms, &q, &inval);
    assert_int_equal(inval, 1);
    assert_int_equal(nv2, nv - 1);
}

static void test_cfg_check(void **st)
{
    (void)st;
    joint_t j = fillet(45);
    wt_tast_cfg tc, b;
    cfg_for(&j, &tc, 0.0015f, 0.015f);
    assert_int_equal(wt_tast_cfg_check(&tc), WT_OK);
    b = tc, b.slope_A_m = 7000.0f;
    assert_int_equal(wt_tast_cfg_check(&b), WT_E_ARG);
    b = tc, b.delay_s = 0.2f; /* beyond the history */
    assert_int_equal(wt_tast_cfg_check(&b), WT_E_ARG);
    b = tc, b.a_right[0] = b.a_left[0], b.a_right[1] = b.a_left[1]; /* one face seen twice */
    assert_int_equal(wt_tast_cfg_check(&b), WT_E_ARG);
    b = tc, b.amp_m = NAN;
    assert_int_equal(wt_tast_cfg_check(&b), WT_E_NONFINITE);
    b = tc, b.learn_cycles = 0; /* set references missing */
    assert_int_equal(wt_tast_cfg_check(&b), WT_E_ARG);
    wt_tast_corr_cfg kc;
    wt_tast_corr k;
    wt_tast_corr_cfg_default(&kc);
    kc.gain_lat = 1.5f;
    assert_int_equal(wt_tast_corr_start(&k, &kc), WT_E_ARG);
    wt_tast_corr_cfg_default(&kc);
    kc.gain_h = 0.0f;
    assert_int_equal(wt_tast_corr_start(&k, &kc), WT_E_ARG);
}

/* The correction path on synthetic measurements: the α-β tracker follows a
 * ramp without lag (a first-order filter, beta = 0, lags it by
 * (1 − g)/g cycles), adds back the drift the learned references absorbed
 * (slope · s_ref), clamps to max_corr (lost), and rate-limits the applied
 * correction. */
static void test_corr_path(void **st)
{
    (void)st;
    for (int b = 0; b < 2; b++) {
        wt_tast_corr_cfg kc;
        wt_tast_corr_cfg_default(&kc);
        if (b) kc.beta = 0.0f;
        wt_tast_corr k;
        assert_int_equal(wt_tast_corr_start(&k, &kc), WT_OK);
        const float slope = 0.01f, s_ref = 0.01f, ds = 0.005f; /* 10 mm/m, a cycle every 5 mm */
        float s = 0.0f;
        for (int c = 0; c < 60; c++) {
            s += ds;
            /* what TAST reports: the seam's offset minus what the references absorbed */
            wt_tast_meas m = {1, 0, {slope * (s - s_ref), -0.5f * slope * (s - s_ref)}, {0, 0}, 1.0f, s, s_ref, 0, 0, 0, 0, 0};
            wt_tast_corr_measure(&k, &m);
            for (int i = 0; i < 100; i++) wt_tast_corr_step(&k, 0.001f, s + (float)i * ds / 100.0f);
        }
        float want = slope * (s + 0.99f * ds), err = fabsf(k.target_m[0] - want);
        printf("  ramp 10 mm/m, beta %.2f: target error %.2g m\n", kc.beta, err);
        if (!b)
            assert_true(err < 2e-6);
        else /* the first-order filter's lag: slope·ds·(1 − g)/g + the missed s_ref, ~0.2 mm */
            assert_true(err > 0.1e-3);
        assert_int_equal(k.lost, 0);
        assert_int_equal(k.n_used, 60);
    }
    /* beyond max_corr: clamped and lost; the applied moves at max_rate */
    wt_tast_corr_cfg kc;
    wt_tast_corr_cfg_default(&kc);
    wt_tast_corr k;
    assert_int_equal(wt_tast_corr_start(&k, &kc), WT_OK);
    for (int c = 0; c < 40; c++) {
        wt_tast_meas m = {1, 0, {0.03f, 0.0f}, {0, 0}, 1.0f, 0.005f * (float)c, 0, 0, 0, 0, 0, 0};
        wt_tast_corr_measure(&k, &m);
        float before = k.applied_m[0];
        wt_tast_corr_step(&k, 0.001f, 0.005f * (float)c);
        assert_true(k.applied_m[0] - before <= kc.max_rate_m_s * 0.001f * 1.0001f);
    }
    assert_int_equal(k.lost, 1);
    assert_true(fabsf(k.target_m[0] - kc.max_corr_m) < 1e-7f);
    /* invalid and low-quality measurements are ignored */
    wt_tast_meas bad = {0, 0, {0.001f, 0}, {0, 0}, 1.0f, 0.3f, 0, 0, 0, 0, 0, 0};
    wt_tast_corr_measure(&k, &bad);
    bad.valid = 1, bad.quality = 0.1f;
    wt_tast_corr_measure(&k, &bad);
    assert_int_equal(k.n_ignored, 2);
}

/* ---------------------------------------------------------------- closed loop */

typedef struct {
    double lat_rms, lat_max, ctwd_rms, ctwd_max, h_max, lat_end;
    int cycles;
} loop_res;

static void run_loop(int tast_on, double amp, wt_weave_shape shape, float dwell_side, uint64_t seed, loop_res *r)
{
    joint_t j = fillet(45);
    const double L = 0.3, v = 0.01, f = 2.0, tau_robot = 0.02, T = L / v;
    wt_weave_cfg_f32 w = weave((float)amp, (float)f);
    w.shape = shape;
    w.dwell_left = w.dwell_right = dwell_side;
    w.ramp_m = (float)(v / f); /* one period of travel (the host's default) */
    wt_tast_cfg tc;
    cfg_for(&j, &tc, (float)amp, 0.035f); /* the source's 15 ms + the robot's 20 ms */
    wt_tast t;
    assert_int_equal(wt_tast_start(&t, &tc), WT_OK);
    wt_tast_corr_cfg kc;
    wt_tast_corr_cfg_default(&kc);
    wt_tast_corr k;
    assert_int_equal(wt_tast_corr_start(&k, &kc), WT_OK);
    wt_arc_cfg ac;
    wt_arc_cfg_default(&ac, 8.0 / 60.0, 22.0, C0);
    ac.ignite_s = 0;
    ac.seed = seed;
    wt_arc arc;
    assert_int_equal(wt_arc_init(&arc, &ac, NULL, 0), 0);
    wt_arc_cmd on = {WT_ARC_WELD, -1, 0};
    /* the torch point (us, ns) relative to the programmed seam = its weave
     * centre xc + its weave xw, each the reference through the robot's lag
     * (linear: the lag of the sum is the sum of the lags) */
    double xc[2] = {0, 0}, xw[2] = {0, 0}, x[2];
    double s_lat = 0, s_ct = 0;
    int n = 0;
    memset(r, 0, sizeof *r);
    const double t_from = 3.0 / f; /* after the first 3 weave cycles */
    for (int kk = 0; kk * DT < T; kk++) {
        double tt = kk * DT, s = v * tt;
        double E[2] = {0.003 * s / L, 0.002 * s / L};
        wt_weave_offset_f32 off;
        assert_int_equal(wt_weave_eval_f32(&w, (float)tt, (float)s, (float)v, 0, (float)L, &off), WT_OK);
        double a = 1.0 - exp(-DT / tau_robot);
        for (int c = 0; c < 2; c++) {
            xc[c] += (k.applied_m[c] - xc[c]) * a;
            xw[c] += (off.c[1 + c] - xw[c]) * a;
            x[c] = xc[c] + xw[c];
        }
        wt_arc_meas m;
        wt_arc_step(&arc, DT, ctwd(&j, x, E), &on, &m);
        assert_true(m.burning);
        if (tast_on) {
            wt_tast_in in = {(float)m.current_A, off.c[1], off.phase, (float)s, {k.applied_m[0], k.applied_m[1]}};
            wt_tast_meas me;
            if (wt_tast_sample(&t, &in, &me)) {
                wt_tast_corr_measure(&k, &me);
                r->cycles++;
            }
            wt_tast_corr_step(&k, (float)DT, (float)s);
        }
        /* the errors to the actual seam, of the torch's weave centre */
        double lat = xc[0] - E[0], h = xc[1] - E[1], ct = ctwd(&j, xc, E) - C0;
        if (tt >= t_from) {
            s_lat += lat * lat;
            s_ct += ct * ct;
            n++;
            r->lat_max = fmax(r->lat_max, fabs(lat));
            r->ctwd_max = fmax(r->ctwd_max, fabs(ct));
            r->h_max = fmax(r->h_max, fabs(h));
        }
        r->lat_end = lat;
    }
    r->lat_rms = sqrt(s_lat / n);
    r->ctwd_rms = sqrt(s_ct / n);
}

static void test_closed_loop_drift(void **st)
{
    (void)st;
    const double amps[2] = {0.0015, 0.003}; /* "weave 3 mm": as width and as amplitude */
    double worst[4] = {0, 0, 0, 0};
    for (int i = 0; i < 2; i++)
        for (uint64_t seed = 1; seed <= 4; seed++) {
            loop_res on, off;
            run_loop(1, amps[i], WT_WEAVE_SINE, 0.0f, seed, &on);
            run_loop(0, amps[i], WT_WEAVE_SINE, 0.0f, seed, &off);
            if (seed == 1)
                printf("  A %.1f mm: TAST lat RMS %.3f max %.3f mm, CTWD RMS %.3f max %.3f mm (%d cycles); "
                       "without: lat max %.3f, height max %.3f, CTWD max %.3f mm\n",
                       amps[i] * 1e3, on.lat_rms * 1e3, on.lat_max * 1e3, on.ctwd_rms * 1e3, on.ctwd_max * 1e3,
                       on.cycles, off.lat_max * 1e3, off.h_max * 1e3, off.ctwd_max * 1e3);
            /* the bound (RMS after the first 3 weave cycles); the
             * maxima are printed (the worst CTWD maximum exceeds 0.5 mm:
             * the references learned over 2 cycles carry the ripple's noise) */
            assert_true(on.lat_rms <= 0.5e-3);
            assert_true(on.ctwd_rms <= 0.5e-3);
            worst[0] = fmax(worst[0], on.lat_rms), worst[1] = fmax(worst[1], on.lat_max);
            worst[2] = fmax(worst[2], on.ctwd_rms), worst[3] = fmax(worst[3], on.ctwd_max);
            /* without TAST the error is the drift: 3 mm lateral, 2 mm height at the end */
            assert_true(fabs(fabs(off.lat_end) - 0.003) < 0.02e-3);
            assert_true(fabs(off.h_max - 0.002) < 0.02e-3);
            assert_true(off.lat_rms > 3.0 * on.lat_rms);
        }
    printf("  worst of 8 runs (2 widths x 4 ripple seeds): lat RMS %.3f max %.3f, CTWD RMS %.3f max %.3f mm\n",
           worst[0] * 1e3, worst[1] * 1e3, worst[2] * 1e3, worst[3] * 1e3);
}

/* The whole process through wt_process (the controller's glue): strike at
 * the start (the torch held), the weld with TAST on the drifting fillet
 * (travel only once ignited), crater fill and burnback at the end; and the
 * part ending under the torch (arc lost): a fault, the travel stopped. */
typedef struct {
    double lat_rms, ctwd_rms, current_rms, current_rms_ref, dur[WT_ARC_STEP_COUNT];
    double s_end, t_fault_after;
    int fault, done;
} proc_res;

static void run_process(double s_lose, proc_res *r)
{
    joint_t j = fillet(45);
    const double L = 0.3, v = 0.01, f = 2.0, tau_robot = 0.02;
    wt_weave_cfg_f32 w = weave(0.0015f, (float)f);
    w.ramp_m = (float)(v / f);
    wt_job_process jp;
    wt_job_process_default(&jp, 8.0f / 60.0f, 22.0f);
    jp.tast = 1;
    cfg_for(&j, &jp.tast_cfg, 0.0015f, 0.035f);
    wt_proc p;
    assert_int_equal(wt_proc_start(&p, &jp), WT_OK);
    wt_arc_cfg ac;
    wt_arc_cfg_default(&ac, 8.0 / 60.0, 22.0, C0);
    wt_arc arc;
    assert_int_equal(wt_arc_init(&arc, &ac, NULL, 0), 0);
    memset(r, 0, sizeof *r);
    double xc[2] = {0, 0}, xw[2] = {0, 0}, x[2] = {0, 0}, s = 0, t_w = -1, s_lat = 0, s_ct = 0, si2 = 0, t_lost = -1;
    int n = 0, ni = 0, ended = 0;
    hal_process_meas hm = {0, 0, 0, 0, 0, 0};
    const hal_process_meas *mp = NULL;
    assert_int_equal(wt_proc_strike(&p), WT_OK);
    for (int kk = 0; kk < 60000; kk++) {
        double tt = kk * DT;
        wt_weave_offset_f32 off;
        memset(&off, 0, sizeof off);
        if (t_w >= 0) assert_int_equal(wt_weave_eval_f32(&w, (float)t_w, (float)s, (float)v, 0, (float)L, &off), WT_OK);
        wt_proc_out o;
        wt_proc_step(&p, (float)DT, mp, t_w >= 0 ? &off : NULL, (float)s, 0, &o);
        if (o.step == WT_ARC_DONE || o.step == WT_ARC_FAULT) {
            r->done = o.step == WT_ARC_DONE;
            r->fault = o.fault;
            if (o.fault && t_lost >= 0) r->t_fault_after = tt - t_lost;
            break;
        }
        if (o.travel && !ended) { /* the weld travels */
            if (t_w < 0) t_w = 0;
            else t_w += DT;
            s = v * t_w;
            if (s >= L) {
                assert_int_equal(wt_proc_end(&p), WT_OK);
                ended = 1;
            }
        }
        double E[2] = {0.003 * s / L, 0.002 * s / L};
        double a = 1.0 - exp(-DT / tau_robot);
        for (int c = 0; c < 2; c++) {
            xc[c] += (o.corr_m[c] - xc[c]) * a;
            xw[c] += ((t_w >= 0 && !ended ? off.c[1 + c] : 0.0f) - xw[c]) * a;
            x[c] = xc[c] + xw[c];
        }
        double c_now = s >= s_lose ? NAN : ctwd(&j, x, E);
        if (s >= s_lose && t_lost < 0) t_lost = tt;
        wt_arc_cmd cmd = {o.cmd.mode == HAL_PROC_WELD ? WT_ARC_WELD : WT_ARC_OFF, o.cmd.wfs_m_s, o.cmd.voltage_V};
        wt_arc_meas m;
        wt_arc_step(&arc, DT, c_now, &cmd, &m);
        hm.t_ns = (uint64_t)((tt + DT) * 1e9);
        hm.seq++;
        hm.current_A = (float)m.current_A;
        hm.voltage_V = (float)m.voltage_V;
        hm.arc = m.burning;
        mp = &hm;
        if (o.step == WT_ARC_WELDING && o.travel) { /* the reference RMS: what the process saw while welding */
            si2 += (double)hm.current_A * hm.current_A;
            ni++;
        }
        if (t_w >= 3.0 / f && !ended && o.travel) {
            double lat = xc[0] - E[0], ct = ctwd(&j, xc, E) - C0;
            if (isfinite(ct)) {
                s_lat += lat * lat;
                s_ct += ct * ct;
                n++;
            }
        }
    }
    for (int i = 0; i < WT_ARC_STEP_COUNT; i++) r->dur[i] = p.seq.dur_s[i];
    r->lat_rms = n ? sqrt(s_lat / n) : NAN;
    r->ctwd_rms = n ? sqrt(s_ct / n) : NAN;
    r->current_rms = wt_proc_current_rms(&p);
    r->current_rms_ref = ni ? sqrt(si2 / ni) : 0;
    r->s_end = s;
}

static void test_process_sequence(void **st)
{
    (void)st;
    proc_res r;
    run_process(1e9, &r);
    printf("  strike %.3f s, weld %.2f s, crater %.3f s, burnback %.3f s; lat RMS %.3f mm, CTWD RMS %.3f mm, "
           "current RMS %.1f A\n",
           r.dur[WT_ARC_STRIKE], r.dur[WT_ARC_WELDING], r.dur[WT_ARC_CRATER], r.dur[WT_ARC_BURNBACK], r.lat_rms * 1e3,
           r.ctwd_rms * 1e3, r.current_rms);
    assert_true(r.done);
    assert_false(r.fault);
    assert_true(fabs(r.dur[WT_ARC_STRIKE] - 0.031) < 2.5e-3);
    assert_true(fabs(r.dur[WT_ARC_WELDING] - 30.0) < 0.01);
    assert_true(fabs(r.dur[WT_ARC_CRATER] - 0.3) < 1.5e-3 && fabs(r.dur[WT_ARC_BURNBACK] - 0.05) < 1.5e-3);
    assert_true(r.lat_rms <= 0.5e-3 && r.ctwd_rms <= 0.5e-3);
    assert_true(fabs(r.current_rms - r.current_rms_ref) < 1e-3 * r.current_rms_ref);
    assert_true(r.current_rms > 240.0 && r.current_rms < 270.0);
    /* the part ends under the torch at s = 0.1 m: the arc is lost, a fault, no travel after it */
    run_process(0.1, &r);
    printf("  part ending at 0.1 m: fault %.1f ms after, the torch stopped at s = %.4f m\n", r.t_fault_after * 1e3,
           r.s_end);
    assert_true(r.fault);
    assert_false(r.done);
    assert_true(r.t_fault_after <= 0.05 + 2.5e-3);
    assert_true(r.s_end < 0.1 + 0.01 * 0.06);
}

/* Without a process section the step mirrors the bare arc bit; an abort
 * turns the arc off at once; a non-finite weave sample invalidates its
 * cycle; a cycle too noisy for max_se is measured but not valid. */
static void test_process_bare(void **st)
{
    (void)st;
    wt_job_process jp;
    wt_job_process_default(&jp, 8.0f / 60.0f, 22.0f);
    jp.arc = 0;
    wt_proc p;
    assert_int_equal(wt_proc_start(&p, &jp), WT_OK);
    assert_int_equal(wt_proc_strike(&p), WT_OK);
    wt_proc_out o;
    hal_process_meas m = {0, 1, 250.0f, 22.0f, 0, 1};
    wt_proc_step(&p, 0.001f, &m, NULL, 0.0f, 1, &o);
    assert_int_equal(o.cmd.mode, HAL_PROC_WELD);
    assert_true(o.travel && !o.fault && o.corr_m[0] == 0.0f);
    assert_true(fabsf(wt_proc_current_rms(&p) - 250.0f) < 1e-3f);
    wt_proc_step(&p, 0.001f, NULL, NULL, 0.0f, 0, &o);
    assert_int_equal(o.cmd.mode, HAL_PROC_OFF);
    assert_int_equal(wt_proc_end(&p), WT_OK);
    /* sequenced: abort in the weld */
    jp.arc = 1;
    assert_int_equal(wt_proc_start(&p, &jp), WT_OK);
    assert_true(wt_proc_current_rms(&p) == 0.0f);
    assert_int_equal(wt_proc_strike(&p), WT_OK);
    for (int i = 0; i < 20; i++) wt_proc_step(&p, 0.001f, &m, NULL, 0.0f, 0, &o);
    assert_int_equal(o.step, WT_ARC_WELDING);
    wt_proc_abort(&p);
    wt_proc_step(&p, 0.001f, &m, NULL, 0.0f, 0, &o);
    assert_int_equal(o.cmd.mode, HAL_PROC_OFF);
    assert_int_equal(o.step, WT_ARC_DONE);
    jp.seq.voltage_V = 99.0f;
    assert_int_equal(wt_proc_start(&p, &jp), WT_E_ARG);
    jp.seq.voltage_V = 22.0f;
    jp.tast = 1;
    jp.tast_cfg.window = 2.0f;
    assert_int_equal(wt_proc_start(&p, &jp), WT_E_ARG);

    /* the estimator: a NaN weave sample, then a too-strict max_se */
    joint_t j = fillet(45);
    wt_tast_cfg tc;
    cfg_for(&j, &tc, 0.0015f, 0.0f);
    for (int pass = 0; pass < 2; pass++) {
        if (pass) tc.max_se_m = 1e-9f;
        wt_tast t;
        assert_int_equal(wt_tast_start(&t, &tc), WT_OK);
        wt_weave_cfg_f32 w = weave(0.0015f, 2.0f);
        int seen = 0, valid = 0;
        uint64_t sd = 5;
        for (int k = 0; k < 4000; k++) {
            wt_weave_offset_f32 off;
            assert_int_equal(wt_weave_eval_f32(&w, (float)(k * DT), 0, 0, 0, 0, &off), WT_OK);
            double E[2] = {0, 0}, pp[2] = {off.c[1], 0};
            sd = sd * 6364136223846793005ull + 1442695040888963407ull;
            double noise = ((double)(sd >> 11) * 0x1.0p-53 - 0.5) * 20.0;
            wt_tast_in in = {(float)(I0 + S * (ctwd(&j, pp, E) - C0) + noise), off.c[1], off.phase, 0.0f, {0, 0}};
            if (!pass && k == 2700) in.phase = NAN; /* in the 6th cycle */
            wt_tast_meas me;
            if (wt_tast_sample(&t, &in, &me)) {
                seen++;
                valid += me.valid;
                if (!pass && seen == 6) assert_false(me.valid);
            }
        }
        assert_int_equal(seen, 7);
        assert_int_equal(valid, pass ? 0 : 4); /* 2 learning, 1 NaN */
    }
}

/* The weave module's other patterns: zigzag with side dwells (the usual
 * TAST weave: the windows fill with dwell samples), trapezoid. */
static void test_closed_loop_shapes(void **st)
{
    (void)st;
    const wt_weave_shape sh[2] = {WT_WEAVE_ZIGZAG, WT_WEAVE_TRAPEZOID};
    for (int i = 0; i < 2; i++) {
        loop_res on;
        run_loop(1, 0.0015, sh[i], i == 0 ? 0.05f : 0.0f, 1, &on);
        printf("  %s: lat RMS %.3f max %.3f mm, CTWD RMS %.3f max %.3f mm\n", wt_weave_shape_str(sh[i]),
               on.lat_rms * 1e3, on.lat_max * 1e3, on.ctwd_rms * 1e3, on.ctwd_max * 1e3);
        assert_true(on.lat_rms <= 0.5e-3);
        assert_true(on.ctwd_rms <= 0.5e-3);
    }
}

/* A weave too narrow for the windows' threshold never fills them: every
 * cycle invalid, no correction at all (not a wrong one). */
static void test_no_windows(void **st)
{
    (void)st;
    joint_t j = fillet(45);
    wt_tast_cfg tc;
    cfg_for(&j, &tc, 0.003f, 0.015f); /* configured for 3 mm, woven at 1.5 mm: |y|/A <= 0.5 < 0.6 */
    wt_tast t;
    assert_int_equal(wt_tast_start(&t, &tc), WT_OK);
    wt_weave_cfg_f32 w = weave(0.0015f, 2.0f);
    int cycles = 0;
    for (int k = 0; k < 5000; k++) {
        wt_weave_offset_f32 off;
        assert_int_equal(wt_weave_eval_f32(&w, (float)(k * DT), 0, 0, 0, 0, &off), WT_OK);
        wt_tast_in in = {248.0f, off.c[1], off.phase, 0.0f, {0, 0}};
        wt_tast_meas m;
        if (wt_tast_sample(&t, &in, &m)) {
            cycles++;
            assert_false(m.valid);
            assert_false(m.learning);
            assert_int_equal(m.n_left, 0);
        }
    }
    assert_true(cycles >= 9);
    assert_int_equal(t.n_valid, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sens_face),        cmocka_unit_test(test_sens_joints),
        cmocka_unit_test(test_static_exact),
        cmocka_unit_test(test_set_reference),    cmocka_unit_test(test_lag_compensated),
        cmocka_unit_test(test_noise_and_outage), cmocka_unit_test(test_cfg_check),
        cmocka_unit_test(test_corr_path),
        cmocka_unit_test(test_closed_loop_drift), cmocka_unit_test(test_closed_loop_shapes),
        cmocka_unit_test(test_no_windows),       cmocka_unit_test(test_process_sequence),
        cmocka_unit_test(test_process_bare),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
