/* Inverse kinematics (firmware/wt_ik.h):
 *  - the paper's worked examples (§3.2 iterates, the singular start, Table 1
 *    per ERRATA), against the printed numbers AND an independent
 *    double-precision Newton / closed-form IK written here from ERRATA §3;
 *  - the robust DLS solver on every preset, its statuses (unreachable with
 *    the best point, joint limit, singular, max-iterations), the saddle probe,
 *    determinism, bad input;
 *  - 1000 seeded random reachable ur5 poses (success rates, FK error in double);
 *  - the path predictor (corrected eq. 19) and the generic path API.
 * The paper's examples are unit-free numbers on the rtt kinematics; they use
 * the rtt preset unchanged because the paper method ignores joint limits
 * (a DLS run on them uses a copy with respect_limits = 0, said where). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "wt_ik.h"
#include "wt_ik_ur.h"
#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_test.h"

/* ---------------------------------------------------------------- helpers */

static void target_pos(float T[16], double x, double y, double z)
{
    wt_tf_identity_f32(T);
    T[3] = (float)x;
    T[7] = (float)y;
    T[11] = (float)z;
}

/* The printed numbers carry 3 decimals for q1 and 2 for q2, q3: ±0.001 and
 * ±0.01 are "equal to the printed digits" (brief, ERRATA). */
#define PAPER_Q1 1e-3
#define PAPER_Q3 1e-2
/* Table 1 is compared at ±0.002 rad / ±0.01 (ERRATA; its last digit is rounded
 * from iterates that were themselves rounded). */
#define TABLE_Q1 2e-3
#define TABLE_Q3 1e-2

/* Independent reference for the rtt (ERRATA §3): x = −q3 sin q1,
 * y = q3 cos q1, z = q2; the Newton step solves the corrected eq. 16:
 *   x* − x = −q3 cos q1 Δq1 − sin q1 Δq3,  y* − y = −q3 sin q1 Δq1 + cos q1 Δq3,
 *   z* − z = Δq2  — by Cramer's rule (determinant −q3). */
static int ref_rtt_newton_step(const double q[3], const double t[3], double qn[3])
{
    const double s = sin(q[0]), c = cos(q[0]);
    const double ex = t[0] + q[2] * s, ey = t[1] - q[2] * c;
    const double a11 = -q[2] * c, a12 = -s, a21 = -q[2] * s, a22 = c;
    const double det = a11 * a22 - a12 * a21; /* = −q3 */
    if (fabs(det) < 1e-12) return -1;
    qn[0] = q[0] + (ex * a22 - a12 * ey) / det;
    qn[2] = q[2] + (a11 * ey - a21 * ex) / det;
    qn[1] = t[2];
    return 0;
}

static void ref_rtt_closed(const double t[3], double q[3])
{
    q[0] = atan2(-t[0], t[1]);
    q[1] = t[2];
    q[2] = sqrt(t[0] * t[0] + t[1] * t[1]);
}

static void check_near(const char *what, double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol)) fail_msg("%s: %.6f, want %.6f ± %g", what, got, want, tol);
}

/* ------------------------------------------------------ §3.2 worked example */

static void test_paper_32_iterates(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    float T[16], tr[20][WT_MAX_JOINTS];
    target_pos(T, 30, 100, 120);
    const float q0[3] = { 0, 0, 50 };
    wt_ik_result res;
    assert_int_equal(wt_ik_paper_f32(&d.robot, &cfg.paper, T, q0, &res, tr, 20), WT_OK);

    /* the printed iterates (ERRATA §3) */
    static const double paper[3][3] = { { -0.600, 120, 100.00 }, { -0.283, 120, 99.47 }, { -0.292, 120, 104.40 } };
    assert_true(res.trace_len >= 4);
    for (int k = 0; k < 3; ++k) {
        check_near("q1 iterate", tr[k][0], paper[k][0], PAPER_Q1);
        check_near("q2 iterate", tr[k][1], paper[k][1], PAPER_Q3);
        check_near("q3 iterate", tr[k][2], paper[k][2], PAPER_Q3);
    }
    /* converged (−0.29146, 120, 104.4031), to the printed digits */
    check_near("q1", res.q[0], -0.29146, 1e-5);
    check_near("q2", res.q[1], 120, 1e-4);
    check_near("q3", res.q[2], 104.4031, 1e-4);
    /* the 4th iterate is already the converged value (the paper stops there);
     * with an absolute |Δq| <= 1e-3 the 5th step (|Δq3| = 3.8e-3 at k = 4)
     * confirms it: 5 iterations. */
    check_near("q1(4)", tr[3][0], -0.29146, 1e-5);
    check_near("q3(4)", tr[3][2], 104.4031, 1e-3);
    assert_int_equal(res.iterations, 5);
    assert_int_equal(res.trace_len, 5);

    /* every iterate against the independent double Newton on the closed form;
     * float vs double: q3 ~ 100 carries ~1e-5 rounding per step, 1e-4 is 10× that */
    double q[3] = { 0, 0, 50 };
    const double t[3] = { 30, 100, 120 };
    for (int k = 0; k < res.trace_len; ++k) {
        double qn[3] = { 0, 0, 0 };
        assert_int_equal(ref_rtt_newton_step(q, t, qn), 0);
        memcpy(q, qn, sizeof q);
        check_near("iterate vs reference q1", tr[k][0], q[0], 1e-5);
        check_near("iterate vs reference q2", tr[k][1], q[1], 1e-4);
        check_near("iterate vs reference q3", tr[k][2], q[2], 1e-4);
    }
    double qc[3];
    ref_rtt_closed(t, qc);
    check_near("closed-form q1", res.q[0], qc[0], 1e-5);
    check_near("closed-form q3", res.q[2], qc[2], 1e-4);
    /* the paper method ignores limits: this unit-free answer is outside the rtt's */
    assert_int_equal(res.in_limits, 0);
    assert_true(res.err_pos_m < 1e-3f);

    /* with |Δq| <= 5e-3 it stops after the paper's 4 iterations */
    cfg.paper.tol_dq = 5e-3f;
    assert_int_equal(wt_ik_paper_f32(&d.robot, &cfg.paper, T, q0, &res, tr, 20), WT_OK);
    assert_int_equal(res.iterations, 4);
}

static void test_paper_singular_start(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    float T[16], tr[4][WT_MAX_JOINTS];
    target_pos(T, 30, 100, 120);
    const float q0[3] = { 0, 0, 0 };
    wt_ik_result res;
    /* q3 = 0: turning joint 1 does not move the point — the system is singular */
    assert_int_equal(wt_ik_paper_f32(&d.robot, &cfg.paper, T, q0, &res, tr, 4), WT_E_SINGULAR);
    assert_int_equal(res.iterations, 0);
    assert_int_equal(res.trace_len, 0);
    for (int i = 0; i < 3; ++i) assert_true(isfinite(res.q[i]) && res.q[i] == q0[i]);
    /* the distance reported is the start's: |(30, 100, 120)| */
    check_near("distance", res.err_pos_m, sqrt(30. * 30 + 100 * 100 + 120 * 120), 1e-3);

    /* The robust solver leaves the singular start (unit-free model: limits
     * off, steps scaled to the example's size). */
    cfg.dls.respect_limits = 0;
    cfg.dls.max_step_m = 1000.0f;
    cfg.dls.tol_pos_m = 1e-3f;
    assert_int_equal(wt_ik_dls_f32(&d.robot, &cfg.dls, T, q0, &res, NULL, 0), WT_OK);
    double qc[3];
    const double t[3] = { 30, 100, 120 };
    ref_rtt_closed(t, qc);
    check_near("dls q1", res.q[0], qc[0], 1e-4);
    check_near("dls q2", res.q[1], qc[1], 1e-3);
    check_near("dls q3", fabsf(res.q[2]), qc[2], 1e-3);

    /* with the rtt's real limits the same target is out of reach: joint limit */
    wt_ik_default_config(&cfg);
    assert_int_equal(wt_ik_dls_f32(&d.robot, &cfg.dls, T, q0, &res, NULL, 0), WT_E_LIMIT);
    assert_int_equal(res.in_limits, 1);
    assert_true(res.q[1] == d.robot.j[1].q_max && res.q[2] == d.robot.j[2].q_max);
    assert_true(res.at_limit == 6); /* joints 2 and 3 */
    /* the best point inside the limits: q2 = q3 = 1 and q1 pointing at the
     * target, atan2(−30, 100) (to float resolution next to a 158 residual) */
    check_near("best q1", res.q[0], atan2(-30.0, 100.0), 1e-4);
}

/* ------------------------------------------------------------- Table 1 */

static void test_paper_table1(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    cfg.method = WT_IK_PAPER;
    enum { N = 10, CAP = 10 };
    wt_ik_target tg[N + 1];
    const double A[3] = { 30, 100, 120 }, B[3] = { -50, -50, 60 };
    for (int l = 0; l <= N; ++l) {
        tg[l].t_s = (float)l; /* equal intervals; only the ratio of intervals matters */
        target_pos(tg[l].T, A[0] + l * (B[0] - A[0]) / N, A[1] + l * (B[1] - A[1]) / N, A[2] + l * (B[2] - A[2]) / N);
    }
    wt_ik_point pt[N + 1];
    static float tr[(N + 1) * CAP][WT_MAX_JOINTS];
    int done = -1;
    const float q0[3] = { 0, 0, 50 };
    assert_int_equal(wt_ik_path_solve_f32(&d.robot, &cfg, tg, N + 1, q0, pt, tr, CAP, &done), WT_OK);
    assert_int_equal(done, N + 1);

    /* converged values (ERRATA §4.1), q2 = z */
    static const struct { int l; double q1, q3; } conv[] = {
        { 1, -0.253, 87.80 }, { 2, -0.197, 71.39 }, { 3, -0.109, 55.33 }, { 4, 0.050, 40.05 },
        { 6, 1.064, 20.59 },  { 8, 2.103, 39.45 },  { 10, 2.356, 70.71 },
    };
    for (size_t k = 0; k < sizeof conv / sizeof conv[0]; ++k) {
        const wt_ik_point *p = &pt[conv[k].l];
        assert_int_equal(p->status, WT_OK);
        check_near("Table 1 q1", p->res.q[0], conv[k].q1, TABLE_Q1);
        check_near("Table 1 q3", p->res.q[2], conv[k].q3, TABLE_Q3);
        check_near("Table 1 q2 = z", p->res.q[1], A[2] + conv[k].l * (B[2] - A[2]) / N, 1e-4);
    }
    /* predictions q1⁽⁰⁾ (corrected eq. 19); l = 1 starts from q(t0) = −0.292 */
    static const struct { int l; double q1; } pred[] = {
        { 1, -0.292 }, { 2, -0.215 }, { 6, 0.711 }, { 8, 2.458 }, { 10, 2.429 },
    };
    for (size_t k = 0; k < sizeof pred / sizeof pred[0]; ++k)
        check_near("Table 1 q1(0)", pt[pred[k].l].q_pred[0], pred[k].q1, TABLE_Q1);
    /* q3⁽⁰⁾ where the table is consistent: l = 2, 3, 4, 8, 10 */
    static const struct { int l; double q3; } pred3[] = {
        { 2, 71.20 }, { 3, 54.97 }, { 4, 39.26 }, { 8, 32.36 }, { 10, 69.89 },
    };
    for (size_t k = 0; k < sizeof pred3 / sizeof pred3[0]; ++k)
        check_near("Table 1 q3(0)", pt[pred3[k].l].q_pred[2], pred3[k].q3, TABLE_Q3);
    /* first iterates q⁽¹⁾ the table prints consistently */
    static const struct { int l, k; double q1, q3; } it[] = {
        { 1, 0, -0.259, 87.74 }, { 1, 1, -0.253, 87.80 }, { 2, 0, -0.197, 71.38 }, { 3, 0, -0.108, 55.30 },
        { 4, 1, 0.050, 40.05 },  { 6, 0, 1.226, 19.32 },  { 6, 1, 1.054, 20.32 },  { 8, 0, 2.034, 36.98 },
        { 10, 0, 2.355, 70.53 }, { 10, 1, 2.356, 70.71 },
    };
    for (size_t k = 0; k < sizeof it / sizeof it[0]; ++k) {
        const float *row = tr[it[k].l * CAP + it[k].k];
        assert_true(pt[it[k].l].res.trace_len > it[k].k);
        check_near("Table 1 iterate q1", row[0], it[k].q1, TABLE_Q1);
        check_near("Table 1 iterate q3", row[2], it[k].q3, TABLE_Q3);
    }

    /* Independent reference: closed-form solutions and eq. 19 on them, in
     * double. Float path vs double reference: 2e-5 rad / 2e-4 (the solver
     * stops on |Δq| <= 1e-3 after a quadratically converging step, so the
     * converged values are exact to float rounding of q3 ~ 100). */
    double qref[N + 1][3];
    for (int l = 0; l <= N; ++l) {
        const double t[3] = { tg[l].T[3], tg[l].T[7], tg[l].T[11] };
        ref_rtt_closed(t, qref[l]);
        check_near("q1 vs closed form", pt[l].res.q[0], qref[l][0], 2e-5);
        check_near("q3 vs closed form", pt[l].res.q[2], qref[l][2], 2e-4);
        if (l >= 2)
            for (int i = 0; i < 3; ++i)
                check_near("prediction vs eq. 19 on the closed form", pt[l].q_pred[i],
                           qref[l - 1][i] + (qref[l - 1][i] - qref[l - 2][i]) * 1.0, 3e-4);
        assert_true(pt[l].res.iterations >= 2 && pt[l].res.iterations <= 6);
    }
    /* the table's l = 6 prediction q3⁽⁰⁾ = 13.30 is a misprint: eq. 19 gives 13.80 */
    check_near("l=6 q3(0)", pt[6].q_pred[2], 13.80, 0.01);
}

/* --------------------------------------------------------- predictor API */

static void test_path_predictor(void **state)
{
    (void)state;
    wt_ik_path p;
    const float qa[2] = { 1.0f, -2.0f }, qb[2] = { 1.5f, -1.0f };
    float qp[2];
    assert_int_equal(wt_ik_path_start(&p, 2, qa), WT_OK);
    /* one point known: the prediction is that point */
    assert_int_equal(wt_ik_path_predict(&p, 0.5f, qp), WT_OK);
    assert_true(qp[0] == qa[0] && qp[1] == qa[1]);
    assert_int_equal(wt_ik_path_push(&p, 0.5f, qb), WT_OK);
    /* uneven intervals: t = 0, 0.5, 2.0: ratio (2.0−0.5)/(0.5−0) = 3 */
    assert_int_equal(wt_ik_path_predict(&p, 1.5f, qp), WT_OK);
    check_near("pred q1", qp[0], 1.5 + (1.5 - 1.0) * 3.0, 1e-6);
    check_near("pred q2", qp[1], -1.0 + (-1.0 + 2.0) * 3.0, 1e-6);
    /* the printed denominator t_l − t_{l−2} would give ratio 1.5/2.0 = 0.75 — not this */
    assert_true(fabs(qp[0] - (1.5 + 0.5 * 0.75)) > 0.1);
    /* bad intervals */
    assert_int_equal(wt_ik_path_predict(&p, 0.0f, qp), WT_E_ARG);
    assert_int_equal(wt_ik_path_predict(&p, -1.0f, qp), WT_E_ARG);
    assert_int_equal(wt_ik_path_predict(&p, NAN, qp), WT_E_NONFINITE);
    assert_int_equal(wt_ik_path_push(&p, 1.0f, (const float[]){ NAN, 0 }), WT_E_NONFINITE);
    assert_int_equal(wt_ik_path_start(&p, 0, qa), WT_E_ARG);
    assert_int_equal(wt_ik_path_start(&p, 7, qa), WT_E_ARG);
}

/* The predictor is a linear extrapolation: on a smooth path its error is
 * O(h²), so halving the interval quarters it (ratio checked in [3, 5]),
 * and warm starts from it need fewer iterations than from the last point. */
static void test_path_predictor_order(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_ik_config cfg;
    wt_ik_tracking_config(&cfg, 50);
    double err_h[2];
    for (int pass = 0; pass < 2; ++pass) {
        const int N = pass == 0 ? 20 : 40;
        wt_ik_path p;
        double worst = 0;
        float q[3] = { 0.3f, 0.5f, 0.6f };
        for (int l = 0; l <= N; ++l) {
            const double s = (double)l / N; /* a circle arc of radius 0.2 m around (0, 0.6) at z = 0.5 + 0.2 s */
            float T[16];
            target_pos(T, 0.2 * sin(2.0 * s), 0.6 - 0.2 * cos(2.0 * s), 0.5 + 0.2 * s);
            wt_ik_result res;
            if (l == 0) {
                assert_int_equal(wt_ik_solve_f32(&d.robot, &cfg, T, q, &res, NULL, 0), WT_OK);
                assert_int_equal(wt_ik_path_start(&p, 3, res.q), WT_OK);
                continue;
            }
            float qp[3];
            assert_int_equal(wt_ik_path_step(&p, &d.robot, &cfg, 0.01f, T, qp, &res, NULL, 0), WT_OK);
            if (l >= 2)
                for (int i = 0; i < 3; ++i) worst = fmax(worst, fabs(qp[i] - res.q[i]));
        }
        err_h[pass] = worst;
    }
    const double ratio = err_h[0] / err_h[1];
    if (!(ratio > 3.0 && ratio < 5.0)) fail_msg("predictor error ratio %g (h: %g, h/2: %g), want ~4", ratio, err_h[0], err_h[1]);
}

/* A failed point leaves the path state unchanged. */
static void test_path_failure_keeps_state(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    wt_ik_path p;
    const float qa[3] = { 0, 0.4f, 0.6f };
    assert_int_equal(wt_ik_path_start(&p, 3, qa), WT_OK);
    const wt_ik_path before = p;
    float T[16], qp[3];
    target_pos(T, 0, 5.0, 0.5); /* radius 5 m > 1 m */
    wt_ik_result res;
    assert_int_equal(wt_ik_path_step(&p, &d.robot, &cfg, 0.01f, T, qp, &res, NULL, 0), WT_E_LIMIT);
    assert_memory_equal(&p, &before, sizeof p);
    /* the array driver stops at the failed point and says how far it got */
    wt_ik_target tg[3];
    target_pos(tg[0].T, 0, 0.6, 0.4);
    target_pos(tg[1].T, 0, 0.7, 0.4);
    target_pos(tg[2].T, 0, 5.0, 0.4);
    for (int l = 0; l < 3; ++l) tg[l].t_s = 0.1f * (float)l;
    wt_ik_point pt[3];
    int done = -1;
    assert_int_equal(wt_ik_path_solve_f32(&d.robot, &cfg, tg, 3, qa, pt, NULL, 0, &done), WT_E_LIMIT);
    assert_int_equal(done, 2);
    assert_int_equal(pt[2].status, WT_E_LIMIT);
    /* times must increase */
    tg[2].t_s = tg[1].t_s;
    assert_int_equal(wt_ik_path_solve_f32(&d.robot, &cfg, tg, 3, qa, pt, NULL, 0, &done), WT_E_ARG);
}

/* ------------------------------------------------------------- DLS solver */

static void random_q(wt_rng *g, const wt_robot *r, double *q)
{
    for (int i = 0; i < r->n; ++i) q[i] = wt_rng_uniform(g, r->j[i].q_min, r->j[i].q_max);
}

/* Position and rotation distance of FK_f64(q) from the target, in double. */
static void fk_error64(const wt_robot *r, const float qf[], const float Tt[16], double *ep, double *er)
{
    double q[6], T[16], E[16] = { 0 }, rv[3];
    for (int i = 0; i < r->n; ++i) q[i] = qf[i];
    wt_ref_fk(r, q, T);
    double sp = 0;
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] < 3) sp += pow(Tt[4 * r->task_rows[k] + 3] - T[4 * r->task_rows[k] + 3], 2);
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double s = 0;
            for (int c = 0; c < 3; ++c) s += (double)Tt[4 * a + c] * T[4 * b + c];
            E[4 * a + b] = s;
        }
    E[15] = 1;
    wt_rotvec_from_tf_f64(E, rv);
    double sr = 0;
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] >= 3) sr += rv[r->task_rows[k] - 3] * rv[r->task_rows[k] - 3];
    *ep = sqrt(sp);
    *er = sqrt(sr);
}

/* The target as the firmware gets it: the double FK rounded to float. */
static void target_from_q(const wt_robot *r, const double q[], float Tt[16])
{
    double T[16];
    wt_ref_fk(r, q, T);
    for (int i = 0; i < 16; ++i) Tt[i] = (float)T[i];
}

/* Acceptance tolerance for a converged DLS answer checked in double:
 * the solver's own float criterion (tol 1e-5 m / 1e-5 rad) plus the float FK
 * error against double (< 2e-6 for every preset, tests/unit/test_kin.c),
 * plus the rounding of the float target (< 1e-7). */
#define DLS_ACCEPT_POS (1e-5 + 2e-6 + 1e-7)
#define DLS_ACCEPT_ROT (1e-5 + 2e-6 + 1e-7)

static void test_dls_all_presets(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 31337);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot *r = &d.robot;
        wt_ik_config cfg;
        wt_ik_default_config(&cfg);
        float home[6];
        for (int i = 0; i < r->n; ++i) home[i] = r->j[i].q_home;
        int ok = 0;
        const int N = 100;
        for (int k = 0; k < N; ++k) {
            double q[6], ep, er;
            float Tt[16];
            random_q(&g, r, q);
            target_from_q(r, q, Tt);
            wt_ik_result res;
            const wt_status st = wt_ik_dls_f32(r, &cfg.dls, Tt, home, &res, NULL, 0);
            if (st != WT_OK) continue;
            ++ok;
            assert_int_equal(res.in_limits, 1);
            fk_error64(r, res.q, Tt, &ep, &er);
            if (ep > DLS_ACCEPT_POS || er > DLS_ACCEPT_ROT)
                fail_msg("%s: FK of the answer %g m / %g rad from the target", d.name, ep, er);
        }
        /* 2–3 axis presets: every reachable target from home */
        if (r->n < 6 && ok != N) fail_msg("%s: %d/%d reachable targets solved", d.name, ok, N);
        if (r->n == 6 && ok < 99) fail_msg("%s: %d/%d reachable targets solved", d.name, ok, N);
    }
}

static void test_dls_unreachable(void **state)
{
    (void)state;
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    wt_ik_result res;
    float T[16];
    /* rp_helix (m = 3 > n = 2): the reachable set is the cylinder of radius
     * 0.05 m about world y; (0.08, 0.1, 0) is 0.03 m off it, the best point is
     * (0.05, 0.1, 0). */
    wt_robot_desc hx;
    wt_test_preset("rp_helix", &hx);
    target_pos(T, 0.08, 0.1, 0.0);
    const float q0[2] = { 0.3f, 0.0f };
    assert_int_equal(wt_ik_dls_f32(&hx.robot, &cfg.dls, T, q0, &res, NULL, 0), WT_E_UNREACHABLE);
    check_near("helix distance", res.err_pos_m, 0.03, 1e-5);
    check_near("helix best x", res.p_m[0], 0.05, 1e-5);
    check_near("helix best y", res.p_m[1], 0.1, 1e-5);
    check_near("helix best z", res.p_m[2], 0.0, 1e-5);
    /* on the cylinder it is reached: (0.05 cos 1, 0.2, −0.05 sin 1) */
    target_pos(T, 0.05 * cos(1.0), 0.2, -0.05 * sin(1.0));
    assert_int_equal(wt_ik_dls_f32(&hx.robot, &cfg.dls, T, q0, &res, NULL, 0), WT_OK);
    check_near("helix q1", res.q[0], 1.0, 1e-3);
    check_near("helix q2", res.q[1], 0.2, 1e-5);
    /* the paper method (Gauss–Newton for m > n) agrees */
    assert_int_equal(wt_ik_paper_f32(&hx.robot, &cfg.paper, T, q0, &res, NULL, 0), WT_OK);
    check_near("helix paper q1", res.q[0], 1.0, 1e-3);
    target_pos(T, 0.08, 0.1, 0.0);
    cfg.paper.tol_task = 1e-4f;
    assert_int_equal(wt_ik_paper_f32(&hx.robot, &cfg.paper, T, q0, &res, NULL, 0), WT_E_UNREACHABLE);
    check_near("helix paper distance", res.err_pos_m, 0.03, 1e-5);

    /* rr_planar: reach 0.7 m; (1, 0) is 0.3 m beyond, best point (0.7, 0) */
    wt_robot_desc rr;
    wt_test_preset("rr_planar", &rr);
    target_pos(T, 1.0, 0.0, 0.0);
    const float h[2] = { 0.3f, 1.2f };
    assert_int_equal(wt_ik_dls_f32(&rr.robot, &cfg.dls, T, h, &res, NULL, 0), WT_E_UNREACHABLE);
    check_near("planar distance", res.err_pos_m, 0.3, 1e-4);
    check_near("planar best x", res.p_m[0], 0.7, 1e-4);
}

/* A stretched elbow is a saddle of the distance: from q = (0, 0) and a target
 * on the same ray the gradient vanishes. The probe leaves it; without probes
 * the solver reports the stationary point. */
static void test_dls_saddle_probe(void **state)
{
    (void)state;
    wt_robot_desc rr;
    wt_test_preset("rr_planar", &rr);
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    cfg.dls.restarts = 0;
    float T[16];
    target_pos(T, 0.5, 0.0, 0.0);
    const float q0[2] = { 0, 0 };
    wt_ik_result res;
    assert_int_equal(wt_ik_dls_f32(&rr.robot, &cfg.dls, T, q0, &res, NULL, 0), WT_OK);
    assert_true(res.err_pos_m <= cfg.dls.tol_pos_m);
    cfg.dls.probe_rad = cfg.dls.probe_m = 0.0f;
    assert_int_equal(wt_ik_dls_f32(&rr.robot, &cfg.dls, T, q0, &res, NULL, 0), WT_E_UNREACHABLE);
    check_near("stuck at the start", res.q[1], 0.0, 1e-6);
}

static void test_dls_singular_and_maxiter(void **state)
{
    (void)state;
    /* one revolute joint whose axis passes through the TCP: no joint moves the task */
    wt_robot_desc d;
    char err[256];
    const char *txt = "robot axis\ntask x y\njoint revolute\n dh 0 0 0 0\n limits -pi pi\n";
    if (wt_robotfile_parse(txt, "axis", &d, err, sizeof err)) fail_msg("%s", err);
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    float T[16];
    target_pos(T, 0.1, 0.0, 0.0);
    const float q0[1] = { 0.2f };
    wt_ik_result res;
    assert_int_equal(wt_ik_dls_f32(&d.robot, &cfg.dls, T, q0, &res, NULL, 0), WT_E_SINGULAR);
    assert_true(isfinite(res.q[0]));
    check_near("singular distance", res.err_pos_m, 0.1, 1e-6);
    assert_int_equal(wt_ik_paper_f32(&d.robot, &cfg.paper, T, q0, &res, NULL, 0), WT_E_SINGULAR);

    /* ur5, one iteration from far away: max-iterations with the best point so far
     * (LM: wrist-2's twist off by 1e-3 rad, so that it is not a UR-family arm
     * whose closed form would answer at once — tested below) */
    wt_robot_desc u;
    wt_test_preset("ur5", &u);
    u.robot.j[4].alpha_rad += 1e-3f;
    const double qt[6] = { 1.0, -1.0, 1.5, -0.5, 1.2, 0.3 };
    target_from_q(&u.robot, qt, T);
    const float qs[6] = { 0 };
    cfg.dls.max_iter = 1;
    float tr[4][WT_MAX_JOINTS];
    assert_int_equal(wt_ik_dls_f32(&u.robot, &cfg.dls, T, qs, &res, tr, 4), WT_E_MAXITER);
    assert_int_equal(res.iterations, 1);
    for (int i = 0; i < 6; ++i) assert_true(isfinite(res.q[i]));
    /* paper method: same (from a regular seed: at q = 0 the ur5's six-element
     * system is singular — the wrist is stretched — and says so) */
    assert_int_equal(wt_ik_paper_f32(&u.robot, &cfg.paper, T, qs, &res, NULL, 0), WT_E_SINGULAR);
    const float qr[6] = { 0.8f, -0.8f, 1.2f, -0.3f, 1.0f, 0.1f };
    cfg.paper.max_iter = 1;
    assert_int_equal(wt_ik_paper_f32(&u.robot, &cfg.paper, T, qr, &res, NULL, 0), WT_E_MAXITER);
    assert_int_equal(res.iterations, 1);
    cfg.paper.max_iter = 50;
    assert_int_equal(wt_ik_paper_f32(&u.robot, &cfg.paper, T, qr, &res, NULL, 0), WT_OK);
}

/* Limits: the step is scaled back, never clamped joint by joint, so the
 * answer is inside the limits and the unconstrained rows are still solved. */
static void test_dls_limits(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    float T[16];
    target_pos(T, -0.3, 0.5, 1.5); /* z above the carriage's 1.0 m */
    const float q0[3] = { 0, 0.4f, 0.6f };
    wt_ik_result res;
    float tr[300][WT_MAX_JOINTS];
    assert_int_equal(wt_ik_dls_f32(&d.robot, &cfg.dls, T, q0, &res, tr, 300), WT_E_LIMIT);
    assert_true(res.q[1] == 1.0f);
    assert_true(res.at_limit == 2);
    check_near("x still matched", res.p_m[0], -0.3, 1e-5);
    check_near("y still matched", res.p_m[1], 0.5, 1e-5);
    check_near("distance = z excess", res.err_pos_m, 0.5, 1e-5);
    /* every accepted iterate is inside the limits */
    for (int k = 0; k < res.trace_len; ++k) assert_int_equal(wt_robot_within_limits(&d.robot, tr[k]), 1);
    /* a seed outside the limits is projected first */
    const float qo[3] = { 5.0f, -1.0f, 3.0f };
    target_pos(T, -0.3, 0.5, 0.7);
    assert_int_equal(wt_ik_dls_f32(&d.robot, &cfg.dls, T, qo, &res, tr, 300), WT_OK);
    assert_int_equal(res.in_limits, 1);
}

static void test_determinism_and_bad_input(void **state)
{
    (void)state;
    wt_robot_desc u;
    wt_test_preset("ur5", &u);
    const wt_robot *r = &u.robot;
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    const double qt[6] = { 0.5, -1.2, 1.1, 0.4, -0.9, 2.0 };
    float T[16], tr1[50][WT_MAX_JOINTS], tr2[50][WT_MAX_JOINTS];
    target_from_q(r, qt, T);
    const float q0[6] = { 0 };
    wt_ik_result a, b;
    memset(&a, 0, sizeof a); /* padding bytes are not written: start equal */
    memset(&b, 0, sizeof b);
    memset(tr1, 0, sizeof tr1);
    memset(tr2, 0, sizeof tr2);
    assert_int_equal(wt_ik_dls_f32(r, &cfg.dls, T, q0, &a, tr1, 50), WT_OK);
    assert_int_equal(wt_ik_dls_f32(r, &cfg.dls, T, q0, &b, tr2, 50), WT_OK);
    assert_memory_equal(&a, &b, sizeof a);
    assert_memory_equal(tr1, tr2, sizeof tr1);
    /* the trace ends at the answer */
    assert_true(a.trace_len > 0);
    assert_memory_equal(tr1[a.trace_len - 1], a.q, 6 * sizeof(float));

    float Tn[16];
    memcpy(Tn, T, sizeof Tn);
    Tn[7] = NAN;
    assert_int_equal(wt_ik_dls_f32(r, &cfg.dls, Tn, q0, &a, NULL, 0), WT_E_NONFINITE);
    assert_int_equal(wt_ik_paper_f32(r, &cfg.paper, Tn, q0, &a, NULL, 0), WT_E_NONFINITE);
    const float qn[6] = { 0, 0, INFINITY, 0, 0, 0 };
    assert_int_equal(wt_ik_dls_f32(r, &cfg.dls, T, qn, &a, NULL, 0), WT_E_NONFINITE);
    assert_int_equal(wt_ik_dls_f32(NULL, &cfg.dls, T, q0, &a, NULL, 0), WT_E_ARG);
    assert_int_equal(wt_ik_dls_f32(r, NULL, T, q0, &a, NULL, 0), WT_E_ARG);
    assert_int_equal(wt_ik_dls_f32(r, &cfg.dls, T, q0, NULL, NULL, 0), WT_E_ARG);
    assert_int_equal(wt_ik_dls_f32(r, &cfg.dls, T, q0, &a, NULL, 3), WT_E_ARG);
    assert_int_equal(wt_ik_dls_f32(r, &cfg.dls, T, q0, &a, tr1, -1), WT_E_ARG);
    wt_ik_config bad = cfg;
    bad.dls.max_iter = 0;
    assert_int_equal(wt_ik_dls_f32(r, &bad.dls, T, q0, &a, NULL, 0), WT_E_ARG);
    bad = cfg;
    bad.dls.tol_pos_m = NAN;
    assert_int_equal(wt_ik_dls_f32(r, &bad.dls, T, q0, &a, NULL, 0), WT_E_ARG);
    bad = cfg;
    bad.paper.tol_dq = -1;
    assert_int_equal(wt_ik_paper_f32(r, &bad.paper, T, q0, &a, NULL, 0), WT_E_ARG);
    bad = cfg;
    bad.method = (wt_ik_method)7;
    assert_int_equal(wt_ik_solve_f32(r, &bad, T, q0, &a, NULL, 0), WT_E_ARG);
    /* the paper method cannot match a partial task with rotation rows */
    wt_robot pr = *r;
    pr.task_dim = 3;
    pr.task_rows[0] = 0; pr.task_rows[1] = 1; pr.task_rows[2] = 5;
    assert_int_equal(wt_ik_paper_f32(&pr, &cfg.paper, T, q0, &a, NULL, 0), WT_E_ARG);
    /* …but DLS can (position x, y and the rotation about z) */
    assert_int_equal(wt_ik_dls_f32(&pr, &cfg.dls, T, q0, &a, NULL, 0), WT_OK);
    /* trace shorter than the iterations: filled up to its capacity (LM: the
     * ur5 with wrist-2's twist off by 1e-3 rad, not a UR-family arm) */
    wt_robot lm = *r;
    lm.j[4].alpha_rad += 1e-3f;
    assert_int_equal(wt_ik_dls_f32(&lm, &cfg.dls, T, q0, &a, tr1, 2), WT_OK);
    assert_true(a.trace_len == 2 && a.iterations >= 2);
}

/* ------------------------------------------------- paper method, 6 axes */

static void test_paper_ur5_six_elements(void **state)
{
    (void)state;
    wt_robot_desc u;
    wt_test_preset("ur5", &u);
    const wt_robot *r = &u.robot;
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    cfg.paper.tol_dq = 1e-5f;
    cfg.paper.tol_task = 1e-5f;
    wt_rng g;
    wt_rng_seed(&g, 4242);
    int ok = 0, same_pose = 0;
    const int N = 200;
    for (int k = 0; k < N; ++k) {
        double q[6];
        float Tt[16], q0[6];
        random_q(&g, r, q);
        target_from_q(r, q, Tt);
        for (int i = 0; i < 6; ++i) q0[i] = (float)(q[i] + wt_rng_uniform(&g, -0.05, 0.05));
        wt_ik_result res;
        const wt_status st = wt_ik_paper_f32(r, &cfg.paper, Tt, q0, &res, NULL, 0);
        if (st != WT_OK) continue;
        ++ok;
        /* the six elements match (res.err_task is their max deviation) */
        assert_true(res.err_task <= cfg.paper.tol_task);
        double ep, er;
        fk_error64(r, res.q, Tt, &ep, &er);
        if (ep < 1e-4 && er < 1e-4) ++same_pose;
    }
    print_message("paper method on ur5 (six T elements), seeds within 0.05 rad: %d/%d converged, "
                  "%d of them the full pose\n", ok, N, same_pose);
    /* Newton from within 0.05 rad: converges except next to a singularity */
    assert_true(ok >= 0.95 * N);
    /* the six elements t12 t13 t23 t14 t24 t34 fix the pose near the seed */
    assert_true(same_pose >= 0.95 * ok);
}

/* ------------------------------------------------- 1000 random ur5 poses */

static void test_ur5_random_1000(void **state)
{
    (void)state;
    wt_robot_desc u;
    wt_test_preset("ur5", &u);
    const wt_robot *r = &u.robot;
    wt_ik_config glob, near;
    wt_ik_default_config(&glob);      /* restarts 8, max_iter 300 */
    wt_ik_tracking_config(&near, 50); /* a warm start: no restarts, 50 iterations */
    float mid[6];
    for (int i = 0; i < 6; ++i) mid[i] = 0.5f * (r->j[i].q_min + r->j[i].q_max);
    wt_rng g;
    wt_rng_seed(&g, 20240601); /* seed stated: the numbers below are reproducible */
    const int N = 1000;
    int ok_mid = 0, ok_mid_single = 0, ok_near = 0;
    double worst_p = 0, worst_r = 0;
    long it_mid = 0, it_near = 0;
    wt_ik_config single = glob;
    single.dls.restarts = 0;
    for (int k = 0; k < N; ++k) {
        double q[6], ep, er;
        float Tt[16], qn[6];
        random_q(&g, r, q);
        target_from_q(r, q, Tt);
        for (int i = 0; i < 6; ++i) qn[i] = (float)(q[i] + wt_rng_uniform(&g, -0.1, 0.1));
        wt_ik_result res;
        if (wt_ik_dls_f32(r, &glob.dls, Tt, mid, &res, NULL, 0) == WT_OK) {
            ++ok_mid;
            it_mid += res.iterations;
            assert_int_equal(res.in_limits, 1);
            fk_error64(r, res.q, Tt, &ep, &er);
            worst_p = fmax(worst_p, ep);
            worst_r = fmax(worst_r, er);
        }
        if (wt_ik_dls_f32(r, &single.dls, Tt, mid, &res, NULL, 0) == WT_OK) ++ok_mid_single;
        const wt_status st = wt_ik_dls_f32(r, &near.dls, Tt, qn, &res, NULL, 0);
        if (st == WT_OK) {
            ++ok_near;
            it_near += res.iterations;
            assert_int_equal(res.in_limits, 1);
            fk_error64(r, res.q, Tt, &ep, &er);
            worst_p = fmax(worst_p, ep);
            worst_r = fmax(worst_r, er);
        } else {
            print_message("near seed failed: pose %d status %s, %g m / %g rad\n", k, wt_status_str(st),
                          (double)res.err_pos_m, (double)res.err_rot_rad);
        }
    }
    print_message("ur5, %d random reachable poses (seed 20240601):\n"
                  "  from the mid-limit seed: %d ok with restarts (mean %.1f iterations), %d ok without\n"
                  "  from a seed within 0.1 rad: %d ok (mean %.1f iterations)\n"
                  "  worst FK error of an answer (double): %.4g m, %.4g rad\n",
                  N, ok_mid, (double)it_mid / ok_mid, ok_mid_single, ok_near, (double)it_near / ok_near, worst_p,
                  worst_r);
    assert_true(ok_mid >= 0.99 * N);
    assert_int_equal(ok_near, N);
    assert_true(worst_p <= DLS_ACCEPT_POS);
    assert_true(worst_r <= DLS_ACCEPT_ROT);
}

/* The UR family's closed form (wt_ik_ur.h): recognised for the ur5 preset
 * only; for random configurations every answer it gives reproduces the pose
 * (double FK of the float answer) and one of them is the configuration the
 * pose came from (mod 2π). */
static void test_ur_closed_form(void **state)
{
    (void)state;
    const char *others[] = { "rtt", "rr_planar", "pp_gantry", "rp_helix" };
    wt_ik_ur u;
    for (unsigned i = 0; i < sizeof others / sizeof others[0]; ++i) {
        wt_robot_desc d;
        wt_test_preset(others[i], &d);
        assert_int_equal(wt_ik_ur_init(&d.robot, &u), WT_E_ARG);
        assert_int_equal(u.ok, 0);
    }
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    const wt_robot *r = &d.robot;
    assert_int_equal(wt_ik_ur_init(r, &u), WT_OK);
    wt_kin_model_f32 k;
    assert_int_equal(wt_kin_model_init_f32(&k, r), WT_OK);
    wt_rng g;
    wt_rng_seed(&g, 20261221);
    double worst_p = 0.0, worst_r = 0.0;
    int found = 0, total = 0, coarse = 0;
    const int N = 2000;
    for (int n = 0; n < N; ++n) {
        double q[6];
        float Tt[16], qf[6], sol[8][6];
        random_q(&g, r, q);
        for (int i = 0; i < 6; ++i) qf[i] = (float)q[i];
        target_from_q(r, q, Tt);
        const int m = wt_ik_ur_solve_f32(&u, &k, Tt, qf, sol);
        assert_true(m >= 0 && m <= 8);
        total += m;
        int hit = 0;
        for (int i = 0; i < m; ++i) {
            double ep, er;
            fk_error64(r, sol[i], Tt, &ep, &er);
            worst_p = fmax(worst_p, ep);
            worst_r = fmax(worst_r, er);
            if (ep > 1e-5 || er > 1e-5) ++coarse;
            double dmax = 0.0;
            for (int j = 0; j < 6; ++j) {
                const double dq = remainder((double)sol[i][j] - q[j], 2.0 * M_PI);
                dmax = fmax(dmax, fabs(dq));
            }
            if (dmax < 1e-3) hit = 1;
        }
        found += hit;
    }
    print_message("ur closed form, %d random configurations (seed 20261221): %.2f answers per pose, the original "
                  "among them %d times; worst FK error of an answer %.3g m, %.3g rad (%d answers above 1e-5: "
                  "near a singularity, where float cannot do better; the solver polishes them)\n",
                  N, (double)total / N, found, worst_p, worst_r, coarse);
    assert_true(found >= N - 2); /* a wrist/shoulder singularity may hide it */
    assert_true(worst_p < 1e-3 && worst_r < 1e-2);
    assert_true(coarse <= 3 * total / 100);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_paper_32_iterates),
        cmocka_unit_test(test_paper_singular_start),
        cmocka_unit_test(test_paper_table1),
        cmocka_unit_test(test_path_predictor),
        cmocka_unit_test(test_path_predictor_order),
        cmocka_unit_test(test_path_failure_keeps_state),
        cmocka_unit_test(test_dls_all_presets),
        cmocka_unit_test(test_dls_unreachable),
        cmocka_unit_test(test_dls_saddle_probe),
        cmocka_unit_test(test_dls_singular_and_maxiter),
        cmocka_unit_test(test_dls_limits),
        cmocka_unit_test(test_determinism_and_bad_input),
        cmocka_unit_test(test_paper_ur5_six_elements),
        cmocka_unit_test(test_ur5_random_1000),
        cmocka_unit_test(test_ur_closed_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
