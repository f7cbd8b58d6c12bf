/* Forward kinematics, Jacobian and dT/dq against independent computations:
 * a separately written double DH chain, central finite differences, the
 * closed forms of the paper's robots, and the identity dT/dq_j = [ω_j]×R | v_j. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_test.h"

static void random_q(wt_rng *g, const wt_robot *r, double *q)
{
    for (int i = 0; i < r->n; ++i) {
        double lo = r->j[i].q_min, hi = r->j[i].q_max;
        if (hi - lo > 2 * M_PI) { lo = -M_PI; hi = M_PI; }
        q[i] = wt_rng_uniform(g, lo, hi);
    }
}

/* f64 FK equals the reference chain to 1e-12; f32 FK to 2e-6 m / 2e-6. */
static void test_fk_vs_reference(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 20261213);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot *r = &d.robot;
        for (int k = 0; k < 200; ++k) {
            double q[6], Tref[16], T[16];
            float qf[6], Tf[16];
            random_q(&g, r, q);
            for (int i = 0; i < r->n; ++i) { qf[i] = (float)q[i]; q[i] = qf[i]; }
            wt_ref_fk(r, q, Tref);
            assert_int_equal(wt_fk_f64(r, q, T), WT_OK);
            assert_true(wt_max_abs_diff(T, Tref, 16) < 1e-12);
            assert_int_equal(wt_fk_f32(r, qf, Tf), WT_OK);
            double Td[16];
            for (int i = 0; i < 16; ++i) Td[i] = Tf[i];
            if (wt_max_abs_diff(Td, Tref, 16) > 2e-6)
                fail_msg("%s: f32 FK off by %g", d.name, wt_max_abs_diff(Td, Tref, 16));
        }
    }
}

/* The paper's closed forms (ERRATA §3, robot file comments). */
static void test_closed_forms(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 7);
    wt_robot_desc rtt, rr, pp, rp;
    wt_test_preset("rtt", &rtt);
    wt_test_preset("rr_planar", &rr);
    wt_test_preset("pp_gantry", &pp);
    wt_test_preset("rp_helix", &rp);
    for (int k = 0; k < 100; ++k) {
        double q[3], T[16];
        random_q(&g, &rtt.robot, q);
        wt_fk_f64(&rtt.robot, q, T);
        assert_true(fabs(T[3] + q[2] * sin(q[0])) < 1e-7);
        assert_true(fabs(T[7] - q[2] * cos(q[0])) < 1e-7);
        assert_true(fabs(T[11] - q[1]) < 1e-7);
        random_q(&g, &rr.robot, q);
        wt_fk_f64(&rr.robot, q, T);
        const double l1 = rr.robot.j[0].a_m, l2 = rr.robot.j[1].a_m;
        assert_true(fabs(T[3] - (l1 * cos(q[0]) + l2 * cos(q[0] + q[1]))) < 1e-12);
        assert_true(fabs(T[7] - (l1 * sin(q[0]) + l2 * sin(q[0] + q[1]))) < 1e-12);
        random_q(&g, &pp.robot, q);
        wt_fk_f64(&pp.robot, q, T);
        assert_true(fabs(T[3] - q[1]) < 1e-7 && fabs(T[7] - q[0]) < 1e-7 && fabs(T[11]) < 1e-7);
        random_q(&g, &rp.robot, q);
        wt_fk_f64(&rp.robot, q, T);
        const double R = rp.robot.j[1].a_m;
        assert_true(fabs(T[3] - R * cos(q[0])) < 1e-7 && fabs(T[7] - q[1]) < 1e-7 &&
                    fabs(T[11] + R * sin(q[0])) < 1e-7);
    }
}

/* Jacobian columns against central differences of the reference FK:
 * linear part from the position, angular part from (dR/dq) Rᵀ. */
static void test_jacobian_fd(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 99);
    const double h = 1e-6;
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot *r = &d.robot;
        const int n = r->n;
        for (int k = 0; k < 50; ++k) {
            double q[6], J[36], T[16];
            random_q(&g, r, q);
            assert_int_equal(wt_jacobian_f64(r, q, J, T), WT_OK);
            float qf[6], Jf[36];
            for (int i = 0; i < n; ++i) qf[i] = (float)q[i];
            assert_int_equal(wt_jacobian_f32(r, qf, Jf, NULL), WT_OK);
            double dT[6][16];
            assert_int_equal(wt_fk_dq_f64(r, q, dT, NULL), WT_OK);
            for (int j = 0; j < n; ++j) {
                double qp[6], qm[6], Tp[16], Tm[16], D[16];
                memcpy(qp, q, sizeof qp); memcpy(qm, q, sizeof qm);
                qp[j] += h; qm[j] -= h;
                wt_ref_fk(r, qp, Tp);
                wt_ref_fk(r, qm, Tm);
                for (int i = 0; i < 16; ++i) D[i] = (Tp[i] - Tm[i]) / (2 * h);
                /* dT/dq_j vs finite differences */
                if (wt_max_abs_diff(D, dT[j], 16) > 1e-7)
                    fail_msg("%s dT/dq%d off by %g", d.name, j + 1, wt_max_abs_diff(D, dT[j], 16));
                /* linear velocity column */
                const double v[3] = { D[3], D[7], D[11] };
                /* angular: W = D_R · Rᵀ is skew, ω = (W21, W02, W10) */
                double W[9];
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) {
                        double s = 0;
                        for (int c = 0; c < 3; ++c) s += D[4 * a + c] * T[4 * b + c];
                        W[3 * a + b] = s;
                    }
                const double w[3] = { W[7], W[2], W[3] };
                for (int a = 0; a < 3; ++a) {
                    if (fabs(J[a * n + j] - v[a]) > 1e-7 || fabs(J[(a + 3) * n + j] - w[a]) > 1e-7)
                        fail_msg("%s J col %d row %d: %g vs fd %g / %g vs %g", d.name, j, a,
                                 J[a * n + j], v[a], J[(a + 3) * n + j], w[a]);
                    if (fabs(Jf[a * n + j] - J[a * n + j]) > 5e-6 || fabs(Jf[(a + 3) * n + j] - J[(a + 3) * n + j]) > 5e-6)
                        fail_msg("%s f32 J differs from f64", d.name);
                }
            }
        }
    }
}

static void test_bad_input(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("rtt", &d);
    float q[3] = { 0, NAN, 0.5f }, T[16], J[18];
    assert_int_equal(wt_fk_f32(&d.robot, q, T), WT_E_NONFINITE);
    assert_int_equal(wt_jacobian_f32(&d.robot, q, J, T), WT_E_NONFINITE);
    q[1] = INFINITY;
    assert_int_equal(wt_fk_f32(&d.robot, q, T), WT_E_NONFINITE);
    assert_int_equal(wt_fk_f32(NULL, q, T), WT_E_ARG);
    wt_robot bad = d.robot;
    bad.n = 7;
    q[1] = 0.5f;
    assert_int_equal(wt_fk_f32(&bad, q, T), WT_E_ARG);
    bad.n = 0;
    assert_int_equal(wt_fk_f32(&bad, q, T), WT_E_ARG);
}

/* Rotation vector round trip, including angles near 0 and π. */
static void test_rotvec(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 5);
    const double angles[] = { 0, 1e-9, 1e-5, 0.3, 1.0, 2.5, M_PI - 1e-3, M_PI - 1e-7, M_PI };
    for (size_t a = 0; a < sizeof angles / sizeof angles[0]; ++a)
        for (int k = 0; k < 20; ++k) {
            double ax[3] = { wt_rng_uniform(&g, -1, 1), wt_rng_uniform(&g, -1, 1), wt_rng_uniform(&g, -1, 1) };
            const double nn = wt_norm3_f64(ax);
            double r[3], p[3] = { 0, 0, 0 }, T[16], r2[3], T2[16];
            for (int i = 0; i < 3; ++i) r[i] = ax[i] / nn * angles[a];
            wt_tf_from_pose_f64(p, r, T);
            wt_rotvec_from_tf_f64(T, r2);
            wt_tf_from_pose_f64(p, r2, T2);
            /* the rotation matrices agree (r and -r are the same rotation at π) */
            if (wt_max_abs_diff(T, T2, 16) > 1e-9)
                fail_msg("angle %g: rotation round trip off by %g", angles[a], wt_max_abs_diff(T, T2, 16));
            assert_true(wt_norm3_f64(r2) <= M_PI + 1e-12);
        }
    /* f32 (the series for small angles, atan2 beyond) against f64 of the
     * same float matrix: within the float rounding of the matrix entries */
    const double small[] = { 1e-7, 1e-5, 1e-3, 0.02, 0.0999, 0.1001, 0.15, 0.3 };
    for (size_t a = 0; a < sizeof small / sizeof small[0]; ++a)
        for (int k = 0; k < 50; ++k) {
            double ax[3] = { wt_rng_uniform(&g, -1, 1), wt_rng_uniform(&g, -1, 1), wt_rng_uniform(&g, -1, 1) };
            const double nn = wt_norm3_f64(ax);
            double r[3], p[3] = { 0, 0, 0 }, T[16], Td[16], rd[3];
            for (int i = 0; i < 3; ++i) r[i] = ax[i] / nn * small[a];
            wt_tf_from_pose_f64(p, r, T);
            float Tf[16], rf[3];
            for (int i = 0; i < 16; ++i) { Tf[i] = (float)T[i]; Td[i] = Tf[i]; }
            wt_rotvec_from_tf_f32(Tf, rf);
            wt_rotvec_from_tf_f64(Td, rd);
            for (int i = 0; i < 3; ++i)
                if (fabs(rf[i] - rd[i]) > 2e-7 * (1 + small[a]))
                    fail_msg("angle %g: f32 rotation vector off f64 by %g", small[a], fabs(rf[i] - rd[i]));
        }
}

/* wt_sincos_f32 against double sin/cos: <= 1.2e-7 absolute on [-8192, 8192]
 * (a dense sweep near 0 and the quadrant boundaries, and random points),
 * exact quadrant signs, and the library's answers beyond (incl. NaN). */
static void test_sincos(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 31337);
    double worst = 0, worst_x = 0;
    for (int k = 0; k < 400000; ++k) {
        float x;
        if (k < 100000) x = (float)(-7.0 + 14.0 * k / 100000.0);                        /* dense near 0 */
        else if (k < 120000) x = (float)((k - 110000) * (M_PI / 4)) + (float)wt_rng_uniform(&g, -1e-6, 1e-6);
        else x = (float)wt_rng_uniform(&g, -8192, 8192);
        float s, c;
        wt_sincos_f32(x, &s, &c);
        const double es = fabs((double)s - sin((double)x)), ec = fabs((double)c - cos((double)x));
        if (es > worst) { worst = es; worst_x = x; }
        if (ec > worst) { worst = ec; worst_x = x; }
    }
    if (worst > 1.2e-7) fail_msg("wt_sincos_f32: error %g at x = %.9g", worst, worst_x);
    float s, c;
    wt_sincos_f32(0.0f, &s, &c);
    assert_true(s == 0.0f && c == 1.0f);
    wt_sincos_f32(1e6f, &s, &c); /* beyond the reduction: libm */
    assert_true(fabs(s - sin(1e6)) < 1e-6 && fabs(c - cos(1e6)) < 1e-6);
    wt_sincos_f32(NAN, &s, &c);
    assert_true(isnan(s) && isnan(c));
    /* wt_all_finite_f32: every non-finite class anywhere in the vector */
    float v[16];
    for (int i = 0; i < 16; ++i) v[i] = (i % 2 ? 1.0f : -1.0f) * (i % 3 ? FLT_MAX : 1e-45f);
    assert_true(wt_all_finite_f32(v, 16));
    assert_true(wt_all_finite_f32(v, 0));
    const float bad[3] = { NAN, INFINITY, -INFINITY };
    for (int b = 0; b < 3; ++b)
        for (int i = 0; i < 16; ++i) {
            const float keep = v[i];
            v[i] = bad[b];
            assert_false(wt_all_finite_f32(v, 16));
            v[i] = keep;
        }
    /* wt_u64_to_f32: the compiler's (correctly rounded) conversion, at every
     * magnitude, at the rounding ties and next to them, and random values */
    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (int k = 0; k < 200000; ++k) {
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        const int sh = k % 64;
        uint64_t u = x >> sh;
        if (k % 5 == 1) u = (u | 1ull) << (sh / 2); /* near powers of two */
        if (k % 5 == 2 && sh < 40) u = ((u >> 8) << 8) | 0x80u; /* a tie at 2^8 spacing */
        const float want = (float)u, got = wt_u64_to_f32(u);
        if (!(got == want)) fail_msg("wt_u64_to_f32(%llu) = %.9g, want %.9g", (unsigned long long)u, (double)got, (double)want);
    }
    const uint64_t edge[] = { 0u, 1u, 0xFFFFFFFFull, 0x100000000ull, 0x100000001ull, 0xFFFFFFFFFFFFFFFFull,
                              0x8000000000000000ull, (1ull << 24) + 1u, ((1ull << 24) + 1u) << 20, 0x1000000800000000ull,
                              0x1000000800000001ull, 0x1000001800000000ull };
    for (unsigned k = 0; k < sizeof edge / sizeof edge[0]; ++k) assert_true(wt_u64_to_f32(edge[k]) == (float)edge[k]);
    double sd, cd;
    wt_sincos_f64(0.7, &sd, &cd);
    assert_true(sd == sin(0.7) && cd == cos(0.7));
}

/* wt_lu_factor/subst and wt_chol_factor/subst against the residual, random
 * systems that need pivoting (a zero leading entry), several right-hand
 * sides per factorisation; wt_dls_solve against its normal equations. */
static void test_factorisations(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 4242);
    for (int trial = 0; trial < 500; ++trial) {
        const int n = 1 + trial % 6;
        double A[36], S[36];
        for (int i = 0; i < n * n; ++i) A[i] = wt_rng_uniform(&g, -1, 1);
        A[0] = 0.0; /* forces a row swap at the first step */
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                double t = i == j ? 0.5 : 0.0;
                for (int k = 0; k < n; ++k) t += A[k * n + i] * A[k * n + j];
                S[i * n + j] = t; /* symmetric positive definite */
            }
        double M[36], L[36];
        float Mf[36];
        uint8_t piv[6];
        for (int i = 0; i < n * n; ++i) { M[i] = A[i]; Mf[i] = (float)A[i]; }
        if (wt_lu_factor_f64(M, n, piv, 0.0) != WT_OK) continue; /* a random singular draw */
        assert_int_equal(wt_lu_factor_f32(Mf, n, piv, 0.0f), WT_OK);
        assert_int_equal(wt_chol_factor_f64(S, n, L), WT_OK);
        for (int rhs = 0; rhs < 3; ++rhs) {
            double b[6], x[6], y[6];
            float bf[6], xf[6];
            for (int i = 0; i < n; ++i) { b[i] = wt_rng_uniform(&g, -1, 1); bf[i] = (float)b[i]; }
            wt_lu_subst_f64(M, n, piv, b, x);
            wt_lu_subst_f32(Mf, n, piv, bf, xf);
            wt_chol_subst_f64(L, n, b, y);
            double r = 0, rs = 0, xn = 0, rf = 0;
            for (int i = 0; i < n; ++i) {
                double t = -b[i], ts = -b[i], tf = -b[i];
                for (int j = 0; j < n; ++j) {
                    t += A[i * n + j] * x[j];
                    ts += S[i * n + j] * y[j];
                    tf += A[i * n + j] * xf[j];
                }
                r = fmax(r, fabs(t));
                rs = fmax(rs, fabs(ts));
                rf = fmax(rf, fabs(tf));
                xn = fmax(xn, fabs(x[i]));
            }
            if (r > 1e-10 * (1 + xn) || rs > 1e-10 || rf > 1e-4 * (1 + xn))
                fail_msg("n %d: residuals LU %g, Cholesky %g, LU f32 %g", n, r, rs, rf);
        }
    }
    /* dls: (JᵀJ + λ²I) x = Jᵀ e for tall, square and wide J */
    for (int trial = 0; trial < 200; ++trial) {
        const int m = 1 + trial % 6, n = 1 + (trial / 6) % 6;
        double J[36], e[6], x[6];
        for (int i = 0; i < m * n; ++i) J[i] = wt_rng_uniform(&g, -1, 1);
        for (int i = 0; i < m; ++i) e[i] = wt_rng_uniform(&g, -1, 1);
        const double lam = 0.3;
        assert_int_equal(wt_dls_solve_f64(J, m, n, e, lam, x), WT_OK);
        for (int i = 0; i < n; ++i) {
            double t = lam * lam * x[i];
            for (int r = 0; r < m; ++r) {
                double jx = 0;
                for (int c = 0; c < n; ++c) jx += J[r * n + c] * x[c];
                t += J[r * n + i] * (jx - e[r]);
            }
            if (fabs(t) > 1e-10) fail_msg("dls %dx%d: normal-equation residual %g", m, n, t);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_factorisations),
        cmocka_unit_test(test_sincos),
        cmocka_unit_test(test_fk_vs_reference),
        cmocka_unit_test(test_closed_forms),
        cmocka_unit_test(test_jacobian_fd),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_rotvec),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
