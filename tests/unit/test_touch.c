/* Touch sensing (firmware/wt_touch.h) in closed loop with the power
 * source's search mode (sim/wt_arc.h) on a fillet corner written here: the
 * floor plate z < δz, the wall y < δy, an end plate x > δx, shifted by the
 * true offset δ. The wire (vertical, 15 mm stick-out) touches when the
 * first hit of its axis from the contact tip on the plates' union is
 * within the stick-out — the wire's tip or its side meeting a plate. The
 * torch point follows the search's setpoint through a 10 ms lag (the
 * robot) and is measured exactly (the observer's TCP).
 * Shown: the three-touch pattern finds δ within 0.1 mm at 10 mm/s (20
 * random offsets of ±2 mm per axis: measured worst printed), one and two
 * searches the 1-D / 2-D shift (nothing along the unsearched axes), a part
 * beyond the search range refused (NOT_FOUND, the torch never more than the
 * range + the braking distance past the nominal surface), a start inside the
 * part refused (AT_START), bad configurations refused. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wt_arc.h"
#include "wt_touch.h"

#define DT 1e-3

static double first_in(const double o[3], const double d[3], const double q[3], const double n[3])
{
    double g0 = n[0] * (o[0] - q[0]) + n[1] * (o[1] - q[1]) + n[2] * (o[2] - q[2]);
    double nd = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    if (g0 < 0) return 0;
    if (nd < 0) return -g0 / nd;
    return INFINITY;
}

/* CTWD: from the contact tip (tip + stickout up) down the wire */
static double ctwd(const double tip[3], const double delta[3])
{
    const double up = 0.015, d[3] = {0, 0, -1};
    double o[3] = {tip[0], tip[1], tip[2] + up};
    const double q1[3] = {0, 0, delta[2]}, n1[3] = {0, 0, 1};
    const double q2[3] = {0, delta[1], 0}, n2[3] = {0, 1, 0};
    const double q3[3] = {delta[0], 0, 0}, n3[3] = {-1, 0, 0};
    double a = first_in(o, d, q1, n1), b = first_in(o, d, q2, n2), c = first_in(o, d, q3, n3);
    return fmin(a, fmin(b, c));
}

static void pattern(wt_touch_cfg *c, int n)
{
    wt_touch_cfg_default(c);
    c->n = (uint8_t)n;
    const float st[3][3] = {{-0.010f, 0.008f, 0.005f}, {-0.010f, 0.008f, 0.003f}, {-0.008f, 0.005f, 0.003f}};
    const float dr[3][3] = {{0, 0, -1}, {0, -1, 0}, {1, 0, 0}};
    const float ex[3] = {0.005f, 0.008f, 0.008f};
    for (int i = 0; i < 3; i++) {
        memcpy(c->start_m[i], st[i], sizeof st[i]);
        memcpy(c->dir[i], dr[i], sizeof dr[i]);
        c->expect_m[i] = ex[i];
    }
}

typedef struct {
    wt_touch_phase phase;
    wt_touch_why why;
    double shift[3];
    double max_past[3];  /* the farthest travel per search beyond the nominal surface */
    double t_s;
} res_t;

static void run(const wt_touch_cfg *c, const double delta[3], res_t *r)
{
    wt_touch t;
    assert_int_equal(wt_touch_start(&t, c), WT_OK);
    wt_arc_cfg ac;
    wt_arc_cfg_default(&ac, 8.0 / 60.0, 22.0, 0.015);
    wt_arc arc;
    assert_int_equal(wt_arc_init(&arc, &ac, NULL, 0), 0);
    wt_arc_cmd se = {WT_ARC_SEARCH, -1, 0};
    double x[3] = {c->start_m[0][0], c->start_m[0][1], c->start_m[0][2]};
    wt_touch_out o;
    memset(r, 0, sizeof *r);
    uint8_t touch = 0;
    int k;
    for (k = 0; k < 20000; k++) {
        float pm[3] = {(float)x[0], (float)x[1], (float)x[2]};
        wt_touch_step(&t, (float)DT, touch, pm, &o);
        if (o.phase == WT_TOUCH_DONE || o.phase == WT_TOUCH_FAILED) break;
        double a = 1.0 - exp(-DT / 0.01);
        for (int i = 0; i < 3; i++) x[i] += (o.p_m[i] - x[i]) * a;
        if (o.phase == WT_TOUCH_SEARCH || o.phase == WT_TOUCH_RETRACT) {
            int i = o.search;
            double tr = 0;
            for (int m = 0; m < 3; m++) tr += (x[m] - c->start_m[i][m]) * c->dir[i][m];
            r->max_past[i] = fmax(r->max_past[i], tr - c->expect_m[i]);
        }
        wt_arc_meas m;
        wt_arc_step(&arc, DT, ctwd(x, delta), &se, &m);
        assert_false(m.burning);
        touch = m.touch;
    }
    r->phase = t.phase;
    r->why = t.why;
    r->t_s = k * DT;
    for (int i = 0; i < 3; i++) r->shift[i] = t.shift_m[i];
}

static unsigned long long rng = 88172645463325252ull;
static double unif(void)
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return (double)(rng >> 11) * 0x1.0p-53;
}

static void test_three_touch(void **st)
{
    (void)st;
    wt_touch_cfg c;
    pattern(&c, 3);
    double worst = 0, tmax = 0;
    for (int trial = 0; trial < 20; trial++) {
        double d[3];
        for (int i = 0; i < 3; i++) d[i] = (unif() * 2 - 1) * 0.002;
        res_t r;
        run(&c, d, &r);
        assert_int_equal(r.phase, WT_TOUCH_DONE);
        for (int i = 0; i < 3; i++) worst = fmax(worst, fabs(r.shift[i] - d[i]));
        tmax = fmax(tmax, r.t_s);
    }
    printf("  3 touches at 10 mm/s, 20 offsets of +-2 mm: worst |found - true| %.4f mm, longest %.2f s\n",
           worst * 1e3, tmax);
    assert_true(worst < 0.1e-3);
}

static void test_one_two(void **st)
{
    (void)st;
    const double d[3] = {0.0015, -0.0012, 0.0009};
    for (int n = 1; n <= 2; n++) {
        wt_touch_cfg c;
        pattern(&c, n);
        res_t r;
        run(&c, d, &r);
        assert_int_equal(r.phase, WT_TOUCH_DONE);
        assert_true(fabs(r.shift[2] - d[2]) < 0.1e-3);                 /* the floor: z */
        assert_true(n == 2 ? fabs(r.shift[1] - d[1]) < 0.1e-3 : r.shift[1] == 0.0); /* the wall: y */
        assert_true(r.shift[0] == 0.0);                                 /* x not searched */
    }
}

static void test_refusals(void **st)
{
    (void)st;
    wt_touch_cfg c;
    pattern(&c, 3);
    res_t r;
    const double low[3] = {0, 0, -0.012}; /* the floor 12 mm low: beyond 5 + 10 mm */
    run(&c, low, &r);
    assert_int_equal(r.phase, WT_TOUCH_FAILED);
    assert_int_equal(r.why, WT_TOUCH_NOT_FOUND);
    assert_true(r.max_past[0] <= c.max_m + 1e-4 + 2e-5); /* the range + one step and the lag's */
    const double high[3] = {0, 0, 0.006}; /* the floor above the search start */
    run(&c, high, &r);
    assert_int_equal(r.phase, WT_TOUCH_FAILED);
    assert_int_equal(r.why, WT_TOUCH_AT_START);
    wt_touch t;
    wt_touch_cfg b = c;
    b.dir[1][1] = -0.9f; /* not unit */
    assert_int_equal(wt_touch_start(&t, &b), WT_E_ARG);
    b = c, b.n = 0;
    assert_int_equal(wt_touch_start(&t, &b), WT_E_ARG);
    b = c, b.speed_m_s = NAN;
    assert_int_equal(wt_touch_start(&t, &b), WT_E_NONFINITE);
    b = c, b.normal[0][0] = 1.0f; /* a surface parallel to its search */
    assert_int_equal(wt_touch_start(&t, &b), WT_E_ARG);
    /* two searches on one surface: no 2-D shift (singular), refused at the end */
    b = c, b.n = 2;
    memcpy(b.dir[1], b.dir[0], sizeof b.dir[0]);
    const double zero[3] = {0, 0, 0};
    run(&b, zero, &r);
    assert_int_equal(r.phase, WT_TOUCH_FAILED);
    assert_int_equal(r.why, WT_TOUCH_SINGULAR);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_three_touch),
        cmocka_unit_test(test_one_two),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
