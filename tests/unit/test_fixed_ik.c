/* The explicit Newton IK (firmware/wt_ikx.h), fixed point and float, against
 * double references over each robot's whole workspace: the target is the
 * independent double FK (tests/support wt_ref_fk) of a random configuration
 * within the limits, and every answer reported WT_OK is checked by the same
 * double FK — position error <= 10 µm. Also: the paper's worked example
 * (ERRATA §3) iterate by iterate, singular seeds, unreachable and
 * out-of-limit targets, INT32_MIN/INT32_MAX targets and seeds, structural
 * recognition, and the host wiring (host/ikfixed.h). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "ikfixed.h"
#include "wt_ikx.h"
#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_test.h"

/* 10 µm: the brief's bound for the fixed-point IK against double FK. The
 * expected error is tol (1 µm) + the cfg fit in float (< 0.5 µm) + a few nm
 * of fixed-point rounding; 10 µm leaves the margin the requirement states. */
#define POS_TOL_M 10e-6

static void ref_task(const wt_robot *r, const double q[], const uint8_t rows[], int m, double out[])
{
    double T[16];
    wt_ref_fk(r, q, T);
    const double p[3] = { T[3], T[7], T[11] };
    for (int i = 0; i < m; ++i) out[i] = p[rows[i]];
}

static double dist(const double *a, const double *b, int m)
{
    double s = 0;
    for (int i = 0; i < m; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return sqrt(s);
}

static void random_q_in_limits(wt_rng *g, const wt_robot *r, double q[])
{
    for (int i = 0; i < r->n; ++i) q[i] = wt_rng_uniform(g, r->j[i].q_min, r->j[i].q_max);
}

typedef struct {
    double worst_q31, worst_f32;
    int max_iter_q31, ok_q31, ok_f32, runs;
} sweep_stats;

/* Solve target = FK(qtrue) from seed with the host wiring (q31) and with
 * the f32 kernel; check every OK answer with double FK. */
static void solve_both(const wt_ikfixed *fx, const wt_robot *r, const double target[], const double seed[],
                       sweep_stats *s, wt_status *st_q, wt_status *st_f)
{
    double q[3];
    int it;
    *st_q = wt_ikfixed_solve(fx, target, seed, q, &it);
    ++s->runs;
    if (*st_q == WT_OK) {
        double got[3];
        ref_task(r, q, fx->rows, fx->task_dim, got);
        const double e = dist(got, target, fx->task_dim);
        if (!(e <= POS_TOL_M)) fail_msg("q31 %s: OK but FK error %.3g m", wt_ikfixed_kind_name(fx->kind), e);
        if (e > s->worst_q31) s->worst_q31 = e;
        if (it > s->max_iter_q31) s->max_iter_q31 = it;
        ++s->ok_q31;
        for (int i = 0; i < fx->n; ++i)
            if (!fx->revolute[i] || !(r->j[i].q_max - r->j[i].q_min >= 2 * M_PI - 1e-5))
                assert_true(q[i] >= r->j[i].q_min && q[i] <= r->j[i].q_max);
    }
    float tf[3], qf[3];
    for (int i = 0; i < fx->task_dim; ++i) tf[i] = (float)target[i];
    for (int i = 0; i < fx->n; ++i) qf[i] = (float)seed[i];
    float qs[3], res[3] = { 0.0f, 0.0f, 0.0f }, fk[3] = { 0.0f, 0.0f, 0.0f };
    for (int i = 0; i < fx->n; ++i) qs[i] = qf[i];
    wt_status st_s;
    switch (fx->kind) {
    case WT_IKFIXED_RTT:
        *st_f = wt_ikx_rtt_f32(&fx->rtt, tf, qf, &it);
        st_s = wt_ikx_rtt_solve_f32(&fx->rtt, tf, qs, NULL, res);
        wt_ikx_rtt_fk_f32(&fx->rtt, qs, fk);
        break;
    case WT_IKFIXED_RR:
        *st_f = wt_ikx_rr_f32(&fx->rr, tf, qf, &it);
        st_s = wt_ikx_rr_solve_f32(&fx->rr, tf, qs, NULL, res);
        wt_ikx_rr_fk_f32(&fx->rr, qs, fk);
        break;
    default:
        *st_f = wt_ikx_pp_f32(&fx->pp, tf, qf, &it);
        st_s = wt_ikx_pp_solve_f32(&fx->pp, tf, qs, NULL, res);
        wt_ikx_pp_fk_f32(&fx->pp, qs, fk);
        break;
    }
    /* the _solve variant: the same answer, and its residual is target − the
     * fitted model's FK at that answer (to float rounding of the target) */
    assert_int_equal(st_s, *st_f);
    for (int i = 0; i < fx->n; ++i) assert_true(!(qs[i] < qf[i]) && !(qs[i] > qf[i]));
    if (st_s == WT_OK || st_s == WT_E_MAXITER || st_s == WT_E_LIMIT)
        for (int i = 0; i < fx->task_dim; ++i) {
            const float want = tf[i] - fk[i];
            if (!(fabsf(res[i] - want) <= 1e-6f * (1.0f + fabsf(tf[i]))))
                fail_msg("%s residual row %d: %.9g, target - fk %.9g", wt_ikfixed_kind_name(fx->kind), i, (double)res[i],
                         (double)want);
        }
    if (*st_f == WT_OK) {
        double qd[3], got[3];
        for (int i = 0; i < fx->n; ++i) qd[i] = qf[i];
        ref_task(r, qd, fx->rows, fx->task_dim, got);
        const double e = dist(got, target, fx->task_dim);
        if (!(e <= POS_TOL_M)) fail_msg("f32 %s: OK but FK error %.3g m", wt_ikfixed_kind_name(fx->kind), e);
        if (e > s->worst_f32) s->worst_f32 = e;
        ++s->ok_f32;
    }
}

static void init_fx(const char *name, wt_robot_desc *d, wt_ikfixed *fx)
{
    char err[256];
    wt_test_preset(name, d);
    if (wt_ikfixed_init(d, fx, err, sizeof err) != 0) fail_msg("%s: %s", name, err);
}

/* Whole workspace, seeds as a tracking predictor gives them (near the
 * answer): every solve must succeed. Then far seeds (home, random): any
 * answer reported OK must be right. */
static void sweep(const char *name, wt_ikfixed_kind kind, uint64_t seed, int n_targets, double far_min)
{
    wt_robot_desc d;
    wt_ikfixed fx;
    init_fx(name, &d, &fx);
    assert_int_equal(fx.kind, kind);
    const wt_robot *r = &d.robot;
    wt_rng g;
    wt_rng_seed(&g, seed);
    sweep_stats near = { 0 }, far = { 0 };
    int skipped = 0;
    for (int k = 0; k < n_targets; ++k) {
        double qt[3], target[3], s0[3];
        random_q_in_limits(&g, r, qt);
        /* near a singularity the Newton basin shrinks to nothing: a tracker
         * never seeds across it, keep the "near" set clear of it (|sin q2| >
         * 0.05 for rr; ρ > 0.1 m is always true for rtt's limits) */
        const int near_sing = kind == WT_IKFIXED_RR && fabs(sin(qt[1])) < 0.05;
        ref_task(r, qt, fx.rows, fx.task_dim, target);
        for (int i = 0; i < r->n; ++i)
            s0[i] = qt[i] + (fx.revolute[i] ? wt_rng_uniform(&g, -0.2, 0.2) : wt_rng_uniform(&g, -0.05, 0.05));
        wt_status sq, sf;
        if (!near_sing) {
            solve_both(&fx, r, target, s0, &near, &sq, &sf);
            if (sq != WT_OK || sf != WT_OK)
                fail_msg("%s near seed: q31 %s, f32 %s (q = %g %g %g)", name, wt_status_str(sq), wt_status_str(sf),
                         qt[0], qt[1], r->n > 2 ? qt[2] : 0.0);
        } else {
            ++skipped;
        }
        double home[3], rnd[3];
        for (int i = 0; i < r->n; ++i) home[i] = r->j[i].q_home;
        random_q_in_limits(&g, r, rnd);
        solve_both(&fx, r, target, home, &far, &sq, &sf);
        solve_both(&fx, r, target, rnd, &far, &sq, &sf);
    }
    print_message("%-9s pos_exp %d: near seeds %d/%d OK (q31), %d/%d (f32), worst FK error q31 %.3g m, f32 %.3g m, "
                  "max %d iterations; far seeds %d/%d OK (q31), %d/%d (f32), worst %.3g / %.3g m; %d targets with "
                  "|sin q2| < 0.05 from far seeds only\n",
                  name, fx.pos_exp, near.ok_q31, near.runs, near.ok_f32, near.runs, near.worst_q31, near.worst_f32,
                  near.max_iter_q31, far.ok_q31, far.runs, far.ok_f32, far.runs, far.worst_q31, far.worst_f32, skipped);
    /* far seeds: plain Newton has no global guarantee (rr oscillates near the
     * folded singularity q2 = ±π and reports WT_E_MAXITER); guard the
     * measured rates against regression */
    assert_true(far.ok_q31 >= far_min * far.runs && far.ok_f32 >= far_min * far.runs);
}

static void test_workspace_rtt(void **state) { (void)state; sweep("rtt", WT_IKFIXED_RTT, 20260101, 10000, 1.0); }
static void test_workspace_rr(void **state) { (void)state; sweep("rr_planar", WT_IKFIXED_RR, 20260102, 10000, 0.85); }
static void test_workspace_pp(void **state) { (void)state; sweep("pp_gantry", WT_IKFIXED_PP, 20260103, 10000, 1.0); }

/* ERRATA §3, target M = (30, 100, 120) read as millimetres: from (0, 0, 0)
 * singular; from (0, 0, 50) the iterates (−0.600, 120, 100.00),
 * (−0.283, 120, 99.47), (−0.292, 120, 104.40), converged (−0.29146, 120,
 * 104.4031). Both kernels, one update at a time (max_iter = k). */
static void test_paper_example(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_ikfixed fx;
    init_fx("rtt", &d, &fx);
    const double target[3] = { 0.030, 0.100, 0.120 };
    double q[3];
    const double seed0[3] = { 0, 0, 0 };
    assert_int_equal(wt_ikfixed_solve(&fx, target, seed0, q, NULL), WT_E_SINGULAR);
    const float tf[3] = { 0.030f, 0.100f, 0.120f };
    float qf[3] = { 0, 0, 0 };
    assert_int_equal(wt_ikx_rtt_f32(&fx.rtt, tf, qf, NULL), WT_E_SINGULAR);

    const double want[4][3] = { { -0.600, 0.120, 0.10000 }, { -0.283, 0.120, 0.09947 }, { -0.292, 0.120, 0.10440 },
                                { -0.29146, 0.120, 0.1044031 } };
    /* the paper prints 3 decimals of q1 and 2 of q3 (mm): half a unit of the
     * last printed digit */
    const double tol_q1[4] = { 5e-4, 5e-4, 5e-4, 5e-6 }, tol_q3[4] = { 5e-6, 5e-6, 5e-6, 5e-8 };
    wt_ikfixed fk = fx;
    for (int k = 1; k <= 4; ++k) {
        fk.rtt_q.max_iter = k < 4 ? k : 16;
        fk.rtt.max_iter = fk.rtt_q.max_iter;
        const double seed[3] = { 0, 0, 0.05 };
        int it;
        const wt_status st = wt_ikfixed_solve(&fk, target, seed, q, &it);
        assert_int_equal(st, k < 4 ? WT_E_MAXITER : WT_OK);
        if (k < 4) assert_int_equal(it, k);
        if (fabs(q[0] - want[k - 1][0]) > tol_q1[k - 1] || fabs(q[1] - want[k - 1][1]) > 1e-8 ||
            fabs(q[2] - want[k - 1][2]) > tol_q3[k - 1])
            fail_msg("q31 iterate %d: (%.6f, %.6f, %.7f)", k, q[0], q[1], q[2]);
        float qs[3] = { 0, 0, 0.05f };
        const wt_status sf = wt_ikx_rtt_f32(&fk.rtt, tf, qs, &it);
        assert_int_equal(sf, k < 4 ? WT_E_MAXITER : WT_OK);
        if (fabs(qs[0] - want[k - 1][0]) > tol_q1[k - 1] + 1e-6 || fabs(qs[2] - want[k - 1][2]) > tol_q3[k - 1] + 1e-7)
            fail_msg("f32 iterate %d: (%.6f, %.6f, %.7f)", k, (double)qs[0], (double)qs[1], (double)qs[2]);
    }
}

/* Singular seeds (the Jacobian's determinant is 0 there): rtt q3 = −ρ0,
 * rr q2 = 0 and q2 = π. Reported, q bounded, in both kernels. */
static void test_singular_seeds(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_ikfixed fx;
    init_fx("rr_planar", &d, &fx);
    const double target[2] = { 0.2, 0.35 };
    const double seeds[][2] = { { 0.3, 0.0 }, { -1.0, M_PI }, { 2.0, -M_PI } };
    for (int k = 0; k < 3; ++k) {
        double q[2];
        assert_int_equal(wt_ikfixed_solve(&fx, target, seeds[k], q, NULL), WT_E_SINGULAR);
        float tf[2] = { 0.2f, 0.35f }, qf[2] = { (float)seeds[k][0], (float)seeds[k][1] };
        assert_int_equal(wt_ikx_rr_f32(&fx.rr, tf, qf, NULL), WT_E_SINGULAR);
        assert_true(isfinite(qf[0]) && isfinite(qf[1]));
    }
    /* q31 seeds exactly 0 and INT32_MIN (= −π) for q2 */
    q31_t t[2], qs[2] = { 12345, 0 };
    assert_int_equal(wt_ikfixed_to_q31(0.2, fx.pos_exp, &t[0]), WT_OK);
    assert_int_equal(wt_ikfixed_to_q31(0.35, fx.pos_exp, &t[1]), WT_OK);
    assert_int_equal(wt_ikx_rr_q31(&fx.rr_q, t, qs, NULL), WT_E_SINGULAR);
    qs[1] = INT32_MIN;
    assert_int_equal(wt_ikx_rr_q31(&fx.rr_q, t, qs, NULL), WT_E_SINGULAR);

    wt_robot_desc dr;
    wt_ikfixed fr;
    init_fx("rtt", &dr, &fr);
    const double tr[3] = { 0.3, 0.4, 0.5 };
    const double sr[3] = { 1.0, 0.5, -fr.rtt.rho0_m };
    double q[3];
    assert_int_equal(wt_ikfixed_solve(&fr, tr, sr, q, NULL), WT_E_SINGULAR);
    float tf[3] = { 0.3f, 0.4f, 0.5f }, qf[3] = { 1.0f, 0.5f, -fr.rtt.rho0_m };
    assert_int_equal(wt_ikx_rtt_f32(&fr.rtt, tf, qf, NULL), WT_E_SINGULAR);
}

/* Outside the workspace: unreachable (q untouched) or, for a geometrically
 * reachable target whose converged answer breaks a limit, WT_E_LIMIT. */
static void test_outside_workspace(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_ikfixed fx;
    double q[3];
    init_fx("rtt", &d, &fx);
    const double seed[3] = { 0.1, 0.5, 0.5 };
    const double bad_rtt[][3] = { { 0, 1.5, 0.5 },  /* radius 1.5 > q3_max */
                                  { 0, 0.05, 0.5 }, /* radius 0.05 < q3_min */
                                  { 0, 0.5, 1.2 },  /* z above q2_max */
                                  { 0, 0.5, 0.0 } };
    for (int k = 0; k < 4; ++k) {
        assert_int_equal(wt_ikfixed_solve(&fx, bad_rtt[k], seed, q, NULL), WT_E_UNREACHABLE);
        const float tf[3] = { (float)bad_rtt[k][0], (float)bad_rtt[k][1], (float)bad_rtt[k][2] };
        float qf[3] = { 0.1f, 0.5f, 0.5f };
        assert_int_equal(wt_ikx_rtt_f32(&fx.rtt, tf, qf, NULL), WT_E_UNREACHABLE);
        assert_true(qf[0] == 0.1f && qf[1] == 0.5f && qf[2] == 0.5f); /* untouched */
    }
    /* rtt: a seed on the negative-radius branch converges there: q3 < 0 */
    const double t_ok[3] = { 0.2, 0.3, 0.5 }, s_neg[3] = { 2.5, 0.5, -0.3 };
    assert_int_equal(wt_ikfixed_solve(&fx, t_ok, s_neg, q, NULL), WT_E_LIMIT);
    assert_true(q[2] < 0);

    init_fx("rr_planar", &d, &fx);
    const double s2[2] = { 0.3, 1.2 };
    const double bad_rr[][2] = { { 0.8, 0.0 }, { 0.0, 0.0 }, { 0.05, 0.05 }, { -0.5, -0.5 } };
    for (int k = 0; k < 4; ++k) assert_int_equal(wt_ikfixed_solve(&fx, bad_rr[k], s2, q, NULL), WT_E_UNREACHABLE);
    /* reachable only with |q2| = 2.9 > 2.8: converges, breaks the limit */
    const double l1 = fx.rr.l1_m, l2 = fx.rr.l2_m;
    const double t29[2] = { l1 + l2 * cos(2.9), l2 * sin(2.9) };
    const double s29[2] = { 0.0, 2.7 };
    assert_int_equal(wt_ikfixed_solve(&fx, t29, s29, q, NULL), WT_E_LIMIT);
    assert_true(fabs(q[1] - 2.9) < 1e-3);
    float tf2[2] = { (float)t29[0], (float)t29[1] }, qf2[2] = { 0.0f, 2.7f };
    assert_int_equal(wt_ikx_rr_f32(&fx.rr, tf2, qf2, NULL), WT_E_LIMIT);

    init_fx("pp_gantry", &d, &fx);
    const double sp[2] = { 0.4, 0.0 };
    const double bad_pp[][2] = { { 0.6, 0.4 }, { 0.0, -0.1 }, { 0.0, 0.9 } };
    for (int k = 0; k < 3; ++k) {
        assert_int_equal(wt_ikfixed_solve(&fx, bad_pp[k], sp, q, NULL), WT_E_UNREACHABLE);
        /* q holds the (unique, out-of-limit) solution: TCP = (q2, q1) */
        assert_true(fabs(q[1] - bad_pp[k][0]) < 1e-6 && fabs(q[0] - bad_pp[k][1]) < 1e-6);
    }
}

/* INT32_MIN / 0 / INT32_MAX in every target component and seed: always a
 * status, never a wrong OK, never a wrapped iterate (UBSan checks the
 * arithmetic). */
static void test_q31_extremes(void **state)
{
    (void)state;
    const q31_t ext[3] = { INT32_MIN, 0, INT32_MAX };
    const char *names[3] = { "rtt", "rr_planar", "pp_gantry" };
    for (int p = 0; p < 3; ++p) {
        wt_robot_desc d;
        wt_ikfixed fx;
        init_fx(names[p], &d, &fx);
        const int m = fx.task_dim, n = fx.n;
        int combos_t = 1, combos_q = 1;
        for (int i = 0; i < m; ++i) combos_t *= 3;
        for (int i = 0; i < n; ++i) combos_q *= 4;
        int n_ok = 0, n_fail = 0;
        for (int a = 0; a < combos_t; ++a)
            for (int b = 0; b < combos_q; ++b) {
                q31_t t[3], q[3];
                int x = a;
                for (int i = 0; i < m; ++i, x /= 3) t[i] = ext[x % 3];
                /* seed components: INT32_MIN, 0, INT32_MAX, home */
                x = b;
                for (int i = 0; i < n; ++i, x /= 4) {
                    const int c = x % 4;
                    if (c < 3) q[i] = ext[c];
                    else if (fx.revolute[i]) assert_int_equal(wt_ikfixed_rad_to_q31(d.robot.j[i].q_home, &q[i]), WT_OK);
                    else assert_int_equal(wt_ikfixed_to_q31(d.robot.j[i].q_home, fx.pos_exp, &q[i]), WT_OK);
                }
                wt_status st;
                switch (fx.kind) {
                case WT_IKFIXED_RTT: st = wt_ikx_rtt_q31(&fx.rtt_q, t, q, NULL); break;
                case WT_IKFIXED_RR: st = wt_ikx_rr_q31(&fx.rr_q, t, q, NULL); break;
                default: st = wt_ikx_pp_q31(&fx.pp_q, t, q, NULL); break;
                }
                if (st == WT_OK) {
                    /* only possible when the target is inside the workspace: check it */
                    double qd[3], tt[3], got[3];
                    for (int i = 0; i < n; ++i)
                        qd[i] = fx.revolute[i] ? wt_ikfixed_q31_to_rad(q[i]) : wt_ikfixed_from_q31(q[i], fx.pos_exp);
                    for (int i = 0; i < m; ++i) tt[i] = wt_ikfixed_from_q31(t[i], fx.pos_exp);
                    ref_task(&d.robot, qd, fx.rows, m, got);
                    assert_true(dist(got, tt, m) <= POS_TOL_M);
                    ++n_ok;
                } else {
                    assert_true(st == WT_E_UNREACHABLE || st == WT_E_MAXITER || st == WT_E_SINGULAR ||
                                st == WT_E_LIMIT);
                    ++n_fail;
                }
            }
        /* every full-scale target is outside these workspaces (full scale is
         * at least twice the reach), except the all-zero one for rr/pp
         * (inside the inner radius / outside the limits too) */
        print_message("%s: %d extreme target/seed combinations, %d OK, %d refused\n", names[p], n_ok + n_fail, n_ok, n_fail);
    }
    /* full-scale seeds with a good target: converge or fail cleanly */
    wt_robot_desc d;
    wt_ikfixed fx;
    init_fx("rtt", &d, &fx);
    const double target[3] = { 0.2, 0.3, 0.5 };
    q31_t t[3];
    for (int i = 0; i < 3; ++i) assert_int_equal(wt_ikfixed_to_q31(target[i], fx.pos_exp, &t[i]), WT_OK);
    /* in front of the target (q1 = 0): ρ = 4 m is far, not singular, and the
     * radial step is exact: converges */
    q31_t q[3] = { 0, INT32_MAX, INT32_MAX };
    assert_int_equal(wt_ikx_rtt_q31(&fx.rtt_q, t, q, NULL), WT_OK);
    /* behind it (q1 = −π): the first residual saturates (4.3 m > full
     * scale), the radial step lands on the axis: a clean WT_E_SINGULAR with
     * a bounded iterate, not a wrapped one */
    q31_t qb[3] = { INT32_MIN, INT32_MAX, INT32_MAX };
    assert_int_equal(wt_ikx_rtt_q31(&fx.rtt_q, t, qb, NULL), WT_E_SINGULAR);
    assert_true(qb[2] >= 0 && qb[2] < 1000); /* ρ ≈ 0, not −4 m wrapped to +4 m */
}

/* Structural recognition: the three presets in their class only; the others
 * in none; a modified rtt (rotated, offset base; radial tool offset) still
 * rtt and solved to 10 µm; a tangential tool offset is not rtt. */
static void test_recognition(void **state)
{
    (void)state;
    const char *names[] = { "rtt", "rr_planar", "pp_gantry", "rp_helix", "ur5" };
    for (int p = 0; p < 5; ++p) {
        wt_robot_desc d;
        wt_test_preset(names[p], &d);
        wt_ikx_rtt_cfg a;
        wt_ikx_rr_cfg b;
        wt_ikx_pp_cfg c;
        assert_int_equal(wt_ikx_rtt_cfg_init(&d.robot, &a) == WT_OK, p == 0);
        assert_int_equal(wt_ikx_rr_cfg_init(&d.robot, &b) == WT_OK, p == 1);
        assert_int_equal(wt_ikx_pp_cfg_init(&d.robot, &c) == WT_OK, p == 2);
        wt_ikfixed fx;
        char err[256];
        assert_int_equal(wt_ikfixed_init(&d, &fx, err, sizeof err), p < 3 ? 0 : -1);
        if (p >= 3) assert_non_null(strstr(err, "is not an rtt, rr or pp chain"));
    }
    /* rtt with a general base (rotation vector (0.3, −0.2, 0.9), offset) and a
     * radial + axial tool offset: same class, other numbers */
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    const float p[3] = { 0.4f, -0.25f, 0.3f }, rv[3] = { 0.3f, -0.2f, 0.9f };
    wt_tf_from_pose_f32(p, rv, d.robot.base);
    const float tp[3] = { 0.0f, 0.0f, 0.07f }, tr[3] = { 0.0f, 0.0f, 0.0f }; /* along the arm (DH z3) */
    wt_tf_from_pose_f32(tp, tr, d.robot.tool);
    wt_ikfixed fx;
    char err[256];
    if (wt_ikfixed_init(&d, &fx, err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(fx.kind, WT_IKFIXED_RTT);
    assert_true(fabs(fx.rtt.rho0_m - 0.07) < 1e-6);
    wt_rng g;
    wt_rng_seed(&g, 99); /* seed stated: 99 */
    sweep_stats s = { 0 };
    for (int k = 0; k < 500; ++k) {
        double qt[3], target[3], seed[3];
        random_q_in_limits(&g, &d.robot, qt);
        ref_task(&d.robot, qt, fx.rows, 3, target);
        for (int i = 0; i < 3; ++i) seed[i] = qt[i] + (i == 0 ? 0.2 : 0.04);
        wt_status sq, sf;
        solve_both(&fx, &d.robot, target, seed, &s, &sq, &sf);
        assert_int_equal(sq, WT_OK);
        assert_int_equal(sf, WT_OK);
    }
    print_message("rtt with rotated base and tool offset: worst FK error q31 %.3g m, f32 %.3g m\n", s.worst_q31,
                  s.worst_f32);
    /* a sideways tool offset (DH x3) breaks the rtt structure */
    const float ts[3] = { 0.05f, 0.0f, 0.0f };
    wt_tf_from_pose_f32(ts, tr, d.robot.tool);
    wt_ikx_rtt_cfg a;
    assert_int_equal(wt_ikx_rtt_cfg_init(&d.robot, &a), WT_E_ARG);
    assert_int_equal(wt_ikfixed_init(&d, &fx, err, sizeof err), -1);
}

static void test_bad_args(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_ikfixed fx;
    init_fx("rtt", &d, &fx);
    float t[3] = { 0.2f, 0.3f, 0.5f }, q[3] = { 0, 0.5f, 0.5f };
    assert_int_equal(wt_ikx_rtt_f32(NULL, t, q, NULL), WT_E_ARG);
    assert_int_equal(wt_ikx_rtt_f32(&fx.rtt, NULL, q, NULL), WT_E_ARG);
    t[1] = NAN;
    assert_int_equal(wt_ikx_rtt_f32(&fx.rtt, t, q, NULL), WT_E_NONFINITE);
    t[1] = 0.3f;
    q[0] = INFINITY;
    assert_int_equal(wt_ikx_rtt_f32(&fx.rtt, t, q, NULL), WT_E_NONFINITE);
    q[0] = 0;
    wt_ikx_rtt_cfg_q31 bad = fx.rtt_q;
    bad.max_iter = 0;
    q31_t tq[3] = { 0 }, qq[3] = { 0 };
    assert_int_equal(wt_ikx_rtt_q31(&bad, tq, qq, NULL), WT_E_ARG);
    bad.max_iter = WT_IKX_MAX_ITER + 1;
    assert_int_equal(wt_ikx_rtt_q31(&bad, tq, qq, NULL), WT_E_ARG);
    assert_int_equal(wt_ikx_rtt_q31(&fx.rtt_q, NULL, qq, NULL), WT_E_ARG);
    /* host wiring: NaN target, unrepresentable target and seed */
    const double tn[3] = { 0.2, NAN, 0.5 }, tb[3] = { 0.2, 1e3, 0.5 }, sb[3] = { 0, 1e3, 0.5 }, s0[3] = { 0, 0.5, 0.5 };
    double qo[3];
    assert_int_equal(wt_ikfixed_solve(&fx, tn, s0, qo, NULL), WT_E_NONFINITE);
    assert_int_equal(wt_ikfixed_solve(&fx, tb, s0, qo, NULL), WT_E_UNREACHABLE);
    const double tg[3] = { 0.2, 0.3, 0.5 };
    assert_int_equal(wt_ikfixed_solve(&fx, tg, sb, qo, NULL), WT_E_RANGE);
    /* cfg conversion refuses what does not fit */
    wt_ikx_rtt_cfg f = fx.rtt;
    wt_ikx_rtt_cfg_q31 qc;
    f.tol_m = 1e-12f; /* below one LSB */
    assert_int_equal(wt_ikx_rtt_cfg_q31_init(&f, &qc), WT_E_RANGE);
    f = fx.rtt;
    f.max_step_rad = 2.0f;
    assert_int_equal(wt_ikx_rtt_cfg_q31_init(&f, &qc), WT_E_ARG);
    f = fx.rtt;
    f.q_max[2] = 1e12f;
    assert_int_equal(wt_ikx_rtt_cfg_q31_init(&f, &qc), WT_E_RANGE);
    f = fx.rtt;
    f.q_min[0] = 0.5f;
    f.q_max[0] = 4.0f; /* beyond π */
    assert_int_equal(wt_ikx_rtt_cfg_q31_init(&f, &qc), WT_E_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_example),  cmocka_unit_test(test_workspace_rtt),
        cmocka_unit_test(test_workspace_rr),   cmocka_unit_test(test_workspace_pp),
        cmocka_unit_test(test_singular_seeds), cmocka_unit_test(test_outside_workspace),
        cmocka_unit_test(test_q31_extremes),   cmocka_unit_test(test_recognition),
        cmocka_unit_test(test_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
