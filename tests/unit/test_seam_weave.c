/* Weaving: amplitude, period and dwells as configured; position and velocity
 * continuous; derivatives against finite differences; the rotating-frame
 * application against differences of the woven position along a helix; the
 * range table: a weave the host's spec parser accepts, the firmware's check
 * accepts (random specs around every bound), and the bounds named. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include <stdio.h>

#include "seam_checks.h"
#include "seamspec.h"
#include "wt_seam.h"
#include "wt_test.h"
#include "wt_weave.h"

static wt_weave_cfg_f64 cfg(wt_weave_shape sh, double A, double f, double dl, double dc, double dr)
{
    wt_weave_cfg_f64 c;
    memset(&c, 0, sizeof c);
    c.shape = sh;
    c.amplitude_m = A;
    c.freq_hz = f;
    c.dwell_left = dl;
    c.dwell_centre = dc;
    c.dwell_right = dr;
    return c;
}

static wt_weave_offset_f64 at(const wt_weave_cfg_f64 *c, double t, double s, double sd, double sdd, double L)
{
    wt_weave_offset_f64 o;
    const wt_status st = wt_weave_eval_f64(c, t, s, sd, sdd, L, &o);
    if (st != WT_OK) fail_msg("weave eval: %s", wt_status_str(st));
    return o;
}

/* time-based patterns over three periods */
static void sweep_time(const wt_weave_cfg_f64 *c, double expect_dl, double expect_dc, double expect_dr)
{
    const double P = 1 / c->freq_hz, A = c->amplitude_m;
    const int n = 15000;
    const double dt = 3 * P / n;
    double ymax = -1, ymin = 1, tl = 0, tr = 0, tc = 0, maxacc = 0;
    wt_weave_offset_f64 prev = at(c, 0, 0, 0, 0, 0);
    for (int k = 0; k < n; ++k) {
        const wt_weave_offset_f64 o = at(c, k * dt, 0, 0, 0, 0);
        maxacc = fmax(maxacc, fmax(fmax(fabs(o.ddc[0]), fabs(o.ddc[1])), fabs(o.ddc[2])));
    }
    for (int k = 1; k <= n; ++k) {
        const double t = k * dt;
        const wt_weave_offset_f64 o = at(c, t, 0, 0, 0, 0);
        const double y = o.c[1] - c->bias_m;
        ymax = fmax(ymax, y);
        ymin = fmin(ymin, y);
        /* a dwell: held still (velocity exactly 0) at the side or the centre */
        const int still = n3(o.dc) < 1e-15 * A / P;
        if (still && fabs(y - A) < 1e-12 * A) tl += dt;
        if (still && fabs(y + A) < 1e-12 * A) tr += dt;
        if (still && fabs(y) < 1e-12 * A) tc += dt;
        /* periodic */
        const wt_weave_offset_f64 q = at(c, t + P, 0, 0, 0, 0);
        for (int i = 0; i < 3; ++i) assert_true(fabs(q.c[i] - o.c[i]) < 1e-12 * A && fabs(q.dc[i] - o.dc[i]) < 1e-9 * A / P);
        /* C¹: no jumps of position or velocity between samples beyond what the acceleration allows */
        for (int i = 0; i < 3; ++i) {
            if (fabs(o.dc[i] - prev.dc[i]) > maxacc * dt * 1.01 + 1e-12) fail_msg("velocity jumps at t=%g (%d)", t, i);
            if (fabs(o.c[i] - prev.c[i]) > fmax(fabs(o.dc[i]), fabs(prev.dc[i])) * dt * 1.01 + maxacc * dt * dt)
                fail_msg("position jumps at t=%g", t);
        }
        /* dc against central differences of c (error h²·max|c⃛|/6 — tiny here) */
        const double h = dt / 10;
        const wt_weave_offset_f64 a = at(c, t - h, 0, 0, 0, 0), b = at(c, t + h, 0, 0, 0, 0);
        for (int i = 0; i < 3; ++i) {
            const double fd = (b.c[i] - a.c[i]) / (2 * h);
            if (fabs(fd - o.dc[i]) > maxacc * h + 1e-9 * A / P) fail_msg("dc vs FD at t=%g: %g vs %g", t, o.dc[i], fd);
            /* ddc where the acceleration is continuous across [t−h, t+h] */
            if (fabs(a.ddc[i] - b.ddc[i]) < 1e-9 * (1 + maxacc)) {
                const double fd2 = (b.dc[i] - a.dc[i]) / (2 * h);
                if (fabs(fd2 - o.ddc[i]) > 1e-5 * (1 + maxacc)) fail_msg("ddc vs FD at t=%g: %g vs %g", t, o.ddc[i], fd2);
            }
        }
        /* height: up = H·(y/A)² */
        assert_true(fabs(o.c[2] - c->height_m * (y / A) * (y / A)) < 1e-15);
        prev = o;
    }
    /* amplitude exactly A (1e-12 relative: the extremes are reached exactly) */
    assert_true(fabs(ymax - A) < 1e-12 * A && fabs(ymin + A) < 1e-12 * A);
    /* dwells per period, measured to the sampling step */
    if (fabs(tl / 3 - expect_dl) > 2 * dt || fabs(tr / 3 - expect_dr) > 2 * dt)
        fail_msg("%s dwell left %.6g right %.6g per period, expected %.6g %.6g", wt_weave_shape_str(c->shape), tl / 3,
                 tr / 3, expect_dl, expect_dr);
    if (fabs(tc / 3 - 2 * expect_dc) > 3 * dt)
        fail_msg("%s centre dwell %.6g per period, expected %.6g", wt_weave_shape_str(c->shape), tc / 3, 2 * expect_dc);
}

static void test_weave_shapes(void **state)
{
    (void)state;
    const wt_weave_shape shapes[] = { WT_WEAVE_ZIGZAG, WT_WEAVE_SINE, WT_WEAVE_CIRCLE, WT_WEAVE_TRAPEZOID };
    const double dw[][3] = { { 0, 0, 0 }, { 0.05, 0, 0.08 }, { 0.03, 0.02, 0.03 }, { 0, 0.04, 0 } };
    for (int s = 0; s < 4; ++s)
        for (int k = 0; k < 4; ++k) {
            wt_weave_cfg_f64 c = cfg(shapes[s], 0.003, 2.0, dw[k][0], dw[k][1], dw[k][2]);
            c.height_m = 0.001;
            c.bias_m = k == 2 ? 0.0005 : 0;
            assert_int_equal(wt_weave_check_f64(&c), WT_OK);
            double dl = dw[k][0], dr = dw[k][2];
            if (shapes[s] == WT_WEAVE_TRAPEZOID && dl == 0 && dr == 0) dl = dr = 0.5 / 8;
            sweep_time(&c, dl, dw[k][1], dr);
        }
    /* the sine without dwells is exactly A sin(2π f t) */
    const wt_weave_cfg_f64 c = cfg(WT_WEAVE_SINE, 0.002, 3.0, 0, 0, 0);
    for (int k = 0; k < 100; ++k) {
        const double t = 0.0123 * k;
        const wt_weave_offset_f64 o = at(&c, t, 0, 0, 0, 0);
        assert_true(fabs(o.c[1] - 0.002 * sin(2 * M_PI * 3 * t)) < 1e-15);
        assert_true(fabs(o.dc[1] - 0.002 * 2 * M_PI * 3 * cos(2 * M_PI * 3 * t)) < 1e-13);
    }
    /* the circle without dwells: (along, across) = A (cos, sin)(2π f t) */
    const wt_weave_cfg_f64 cc = cfg(WT_WEAVE_CIRCLE, 0.002, 3.0, 0, 0, 0);
    for (int k = 0; k < 100; ++k) {
        const double t = 0.0123 * k;
        const wt_weave_offset_f64 o = at(&cc, t, 0, 0, 0, 0);
        assert_true(fabs(o.c[0] - 0.002 * cos(2 * M_PI * 3 * t)) < 1e-15 && fabs(hypot(o.c[0], o.c[1]) - 0.002) < 1e-15);
    }
}

/* distance-based weaving: period in metres, time derivatives through ṡ, s̈ */
static void test_weave_distance(void **state)
{
    (void)state;
    wt_weave_cfg_f64 c = cfg(WT_WEAVE_ZIGZAG, 0.003, 0, 0.001, 0, 0.001);
    c.length_m = 0.006;
    assert_int_equal(wt_weave_check_f64(&c), WT_OK);
    for (int k = 0; k < 200; ++k) {
        const double s = 0.0007 * k;
        const wt_weave_offset_f64 a = at(&c, 99, s, 0.01, 0, 0), b = at(&c, 5, s + 0.006, 0.01, 0, 0);
        const double dph = fabs(a.phase - fmod(s, 0.006) / 0.006);
        assert_true(fabs(a.c[1] - b.c[1]) < 1e-13 && fmin(dph, 1 - dph) < 1e-9);
    }
    /* along s(t) = s0 + ṡt + s̈t²/2: dc/dt and d²c/dt² against differences in time */
    const double s0 = 0.0031, sd = 0.012, sdd = 0.05, h = 1e-4;
    const wt_weave_offset_f64 o = at(&c, 0, s0, sd, sdd, 0);
    wt_weave_offset_f64 P[3];
    for (int k = 0; k < 3; ++k) {
        const double t = (k - 1) * h;
        P[k] = at(&c, t, s0 + sd * t + sdd * t * t / 2, sd + sdd * t, sdd, 0);
    }
    const double v = (P[2].c[1] - P[0].c[1]) / (2 * h), a = (P[2].dc[1] - P[0].dc[1]) / (2 * h);
    assert_true(fabs(v - o.dc[1]) < 1e-9 && fabs(a - o.ddc[1]) < 1e-6);
}

/* fade in and out: zero offset, velocity and acceleration at both ends */
static void test_weave_envelope(void **state)
{
    (void)state;
    wt_weave_cfg_f64 c = cfg(WT_WEAVE_SINE, 0.003, 2.0, 0, 0, 0);
    c.ramp_m = 0.005;
    c.bias_m = 0.001;
    const double L = 0.1;
    for (double t = 0; t < 1; t += 0.0137) {
        const wt_weave_offset_f64 a = at(&c, t, 0, 0.01, 0.1, L), b = at(&c, t, L, 0.01, -0.1, L);
        for (int i = 0; i < 3; ++i) {
            assert_true(a.c[i] == 0 && a.dc[i] == 0 && a.ddc[i] == 0);
            assert_true(fabs(b.c[i]) < 1e-18 && fabs(b.dc[i]) < 1e-18);
        }
        const wt_weave_offset_f64 m = at(&c, t, 0.05, 0.01, 0, L);
        assert_true(m.envelope == 1 && fabs(m.c[1] - 0.001 - 0.003 * sin(2 * M_PI * 2 * t)) < 1e-15);
    }
    /* the envelope's contribution to the derivatives, by differences along s(t) = 0.002 + 0.01 t */
    const double h = 1e-4, t0 = 0.3;
    const wt_weave_offset_f64 o = at(&c, t0, 0.002 + 0.01 * t0, 0.01, 0, L);
    const wt_weave_offset_f64 lo = at(&c, t0 - h, 0.002 + 0.01 * (t0 - h), 0.01, 0, L),
                              hi = at(&c, t0 + h, 0.002 + 0.01 * (t0 + h), 0.01, 0, L);
    assert_true(fabs((hi.c[1] - lo.c[1]) / (2 * h) - o.dc[1]) < 1e-8);
    assert_true(fabs((hi.dc[1] - lo.dc[1]) / (2 * h) - o.ddc[1]) < 1e-5);
}

/* the woven point's velocity and acceleration in the world, along a helix */
static void test_weave_apply(void **state)
{
    (void)state;
    wt_seam_def_f64 d;
    wt_seam_def_default_f64(&d, WT_SEAM_HELIX);
    static wt_seam_f64 sm;
    assert_int_equal(wt_seam_init_f64(&sm, &d, NULL, 0), WT_OK);
    wt_weave_cfg_f64 c = cfg(WT_WEAVE_CIRCLE, 0.004, 1.5, 0, 0, 0);
    c.height_m = 0.002;
    c.ramp_m = 0.01;
    const double s0 = 0.1, sd = 0.02, sdd = -0.05, dt = 1e-3, L = wt_seam_length_f64(&sm);
    double P[5][3], V[5][3];
    double v0[3], a0[3];
    for (int k = 0; k < 5; ++k) {
        const double t = 1.0 + (k - 2) * dt, s = s0 + sd * (t - 1) + sdd * (t - 1) * (t - 1) / 2,
                     sdk = sd + sdd * (t - 1);
        const wt_seam_point_f64 p = pt_at(&sm, s);
        const wt_weave_offset_f64 o = at(&c, t, s, sdk, sdd, L);
        double a[3];
        assert_int_equal(wt_weave_apply_f64(&p, sdk, sdd, &o, P[k], V[k], a), WT_OK);
        if (k == 2) { memcpy(v0, V[k], sizeof v0); memcpy(a0, a, sizeof a0); }
    }
    double v[3], a[3];
    for (int i = 0; i < 3; ++i) {
        v[i] = (P[0][i] - 8 * P[1][i] + 8 * P[3][i] - P[4][i]) / (12 * dt);
        a[i] = (V[0][i] - 8 * V[1][i] + 8 * V[3][i] - V[4][i]) / (12 * dt);
    }
    /* 4th-order differences at 1 ms: truncation ≈ (2πf·dt)⁴ ≈ 1e-10 relative */
    expect_close(v, v0, 3, 1e-8, "woven velocity vs d/dt p", s0);
    expect_close(a, a0, 3, 1e-6, "woven acceleration vs d/dt v", s0);
    /* no weave: the seam point itself */
    const wt_seam_point_f64 p = pt_at(&sm, s0);
    double q[3], vv[3], aa[3];
    wt_seam_motion_f64 m;
    wt_seam_motion_at_f64(&p, sd, sdd, &m);
    const wt_weave_cfg_f64 none = cfg(WT_WEAVE_NONE, 0, 0, 0, 0, 0);
    const wt_weave_offset_f64 o = at(&none, 1, s0, sd, sdd, L);
    assert_int_equal(wt_weave_apply_f64(&p, sd, sdd, &o, q, vv, aa), WT_OK);
    for (int i = 0; i < 3; ++i) assert_true(q[i] == p.p_m[i] && vv[i] == m.v[i] && fabs(aa[i] - m.a[i]) < 1e-18);
    assert_int_equal(wt_weave_apply_f64(&p, sd, sdd, NULL, q, vv, aa), WT_OK);
    for (int i = 0; i < 3; ++i) assert_true(q[i] == p.p_m[i]);
}

static void test_weave_bad(void **state)
{
    (void)state;
    wt_weave_cfg_f64 c = cfg(WT_WEAVE_ZIGZAG, 0, 2, 0, 0, 0);
    assert_int_equal(wt_weave_check_f64(&c), WT_E_RANGE); /* no amplitude: outside its row of the range table */
    c = cfg(WT_WEAVE_ZIGZAG, 0.002, 0, 0, 0, 0);
    assert_int_equal(wt_weave_check_f64(&c), WT_E_ARG); /* neither freq nor length */
    c.freq_hz = 2; c.length_m = 0.01;
    assert_int_equal(wt_weave_check_f64(&c), WT_E_ARG); /* both */
    c = cfg(WT_WEAVE_ZIGZAG, 0.002, 2, 0.2, 0.1, 0.1);
    assert_int_equal(wt_weave_check_f64(&c), WT_E_ARG); /* dwells fill the 0.5 s period */
    c = cfg(WT_WEAVE_ZIGZAG, 0.002, 2, -0.01, 0, 0);
    assert_int_equal(wt_weave_check_f64(&c), WT_E_RANGE); /* a negative dwell */
    c = cfg(WT_WEAVE_ZIGZAG, 0.002, 2, 0, 0, 0);
    c.round = 0.7;
    assert_int_equal(wt_weave_check_f64(&c), WT_E_RANGE);
    c.round = 0;
    c.amplitude_m = NAN;
    assert_int_equal(wt_weave_check_f64(&c), WT_E_NONFINITE);
    c = cfg(WT_WEAVE_SHAPE_COUNT, 0.002, 2, 0, 0, 0);
    assert_int_equal(wt_weave_check_f64(&c), WT_E_ARG);
    c = cfg(WT_WEAVE_NONE, 0, 0, 0, 0, 0);
    assert_int_equal(wt_weave_check_f64(&c), WT_OK);
    /* f32 agrees with f64 (float: 1e-9 m on mm amplitudes) */
    wt_weave_cfg_f32 f;
    memset(&f, 0, sizeof f);
    f.shape = WT_WEAVE_TRAPEZOID; f.amplitude_m = 0.003f; f.freq_hz = 2.0f;
    const wt_weave_cfg_f64 g = cfg(WT_WEAVE_TRAPEZOID, 0.003, 2.0, 0, 0, 0);
    for (int k = 0; k < 500; ++k) {
        wt_weave_offset_f32 a;
        assert_int_equal(wt_weave_eval_f32(&f, 0.0031f * (float)k, 0, 0, 0, 0, &a), WT_OK);
        const wt_weave_offset_f64 b = at(&g, (double)(0.0031f * (float)k), 0, 0, 0, 0);
        assert_true(fabs(a.c[1] - b.c[1]) < 1e-9 && fabs(a.dc[1] - b.dc[1]) < 1e-6);
    }
}


/* The range table's rows at their ends: inside accepted, outside refused with
 * WT_E_RANGE, in both precisions. */
static void test_weave_range_table(void **state)
{
    (void)state;
    for (int f = 0; f < WT_WEAVE_F_COUNT; ++f) {
        const wt_weave_range *r = &wt_weave_ranges[f];
        assert_non_null(r->key);
        assert_true(r->min <= r->max);
        const double probes[4] = { r->min, r->max, (double)r->min - 1e-3 * fabs((double)r->min) - 1e-12,
                                   (double)r->max + 1e-3 * fabs((double)r->max) + 1e-12 };
        for (int k = 0; k < 4; ++k) {
            wt_weave_cfg_f64 c = cfg(WT_WEAVE_SINE, 0.002, 2, 0, 0, 0);
            double *fld[WT_WEAVE_F_COUNT] = { &c.amplitude_m, &c.freq_hz, &c.length_m, &c.height_m, &c.bias_m,
                                              &c.dwell_left, &c.dwell_centre, &c.dwell_right, &c.round, &c.ramp_m };
            *fld[f] = probes[k];
            if (f == WT_WEAVE_F_LENGTH) c.freq_hz = 0; /* exactly one of freq, length */
            if (f == WT_WEAVE_F_FREQ && !(probes[k] > 0)) continue;
            if (f >= WT_WEAVE_F_DWELL_LEFT && f <= WT_WEAVE_F_DWELL_RIGHT && k != 2) continue; /* the period bounds them */
            const int in = k < 2;
            assert_int_equal(wt_weave_in_range((wt_weave_field)f, probes[k]), in);
            const wt_status st = wt_weave_check_f64(&c);
            if (in != (st == WT_OK)) fail_msg("%s = %.9g: %s", r->key, probes[k], wt_status_str(st));
            if (!in) assert_int_equal(st, WT_E_RANGE);
        }
    }
}

/* "A job the host accepts, the firmware accepts": random weave specs, every
 * key drawn around its bounds (log-uniform over four decades each side, the
 * ends themselves, 0, negatives), through the host parser; whatever it
 * accepts converts to float and passes wt_weave_check_f32. And what it
 * refuses names the key. Seed 1557. */
static void test_weave_host_accepts_firmware_accepts(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 1557);
    static const char *const shapes[] = { "zigzag", "sine", "circle", "trapezoid" };
    int accepted = 0, refused = 0;
    for (int n = 0; n < 20000; ++n) {
        char spec[512];
        int o = snprintf(spec, sizeof spec, "%s", shapes[wt_rng_u64(&g) % 4]);
        for (int f = 0; f < WT_WEAVE_F_COUNT; ++f) {
            if (wt_rng_u64(&g) % 3) continue; /* each key in a third of the specs */
            if (f == WT_WEAVE_F_LENGTH && strstr(spec, "freq=")) continue;
            const wt_weave_range *r = &wt_weave_ranges[f];
            double v;
            const double ref = fabs((double)r->max) > 0 ? fabs((double)r->max) : 1;
            switch (wt_rng_u64(&g) % 6) {
            case 0: v = r->min; break;
            case 1: v = r->max; break;
            case 2: v = 0; break;
            case 3: v = -ref * pow(10, wt_rng_uniform(&g, -8, 1)); break;
            default: v = (fabs((double)r->min) > 0 ? fabs((double)r->min) : 1e-6 * ref) * pow(10, wt_rng_uniform(&g, -4, 8)); break;
            }
            o += snprintf(spec + o, sizeof spec - (size_t)o, " %s=%.9g", r->key, v);
        }
        wt_weave_cfg_f64 w;
        wt_weave_cfg_f32 w32;
        char err[600];
        const double speed = pow(10, wt_rng_uniform(&g, -3, 0));
        if (wt_weavespec_parse(spec, speed, &w, &w32, err, sizeof err) == 0) {
            ++accepted;
            const wt_status st = wt_weave_check_f32(&w32);
            if (st != WT_OK) fail_msg("host accepted '%s' (speed %g), firmware: %s", spec, speed, wt_status_str(st));
            assert_int_equal(wt_weave_check_f64(&w), WT_OK);
        } else {
            ++refused;
            int named = 0; /* the message names a key of the spec (or says what the dwells do) */
            for (int f = 0; f < WT_WEAVE_F_COUNT; ++f) {
                char k[32];
                snprintf(k, sizeof k, "%s=", wt_weave_ranges[f].key);
                named |= strstr(err, k) != NULL;
            }
            named |= strstr(err, "dwells") != NULL || strstr(err, "use one") != NULL;
            if (!named) fail_msg("'%s' refused without naming the key: %s", spec, err);
        }
    }
    print_message("weave specs around the range table: %d accepted (all pass the firmware's f32 check), %d refused\n",
                  accepted, refused);
    assert_true(accepted > 1000 && refused > 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_weave_shapes),   cmocka_unit_test(test_weave_distance),
        cmocka_unit_test(test_weave_envelope), cmocka_unit_test(test_weave_apply),
        cmocka_unit_test(test_weave_bad),
        cmocka_unit_test(test_weave_range_table),
        cmocka_unit_test(test_weave_host_accepts_firmware_accepts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
