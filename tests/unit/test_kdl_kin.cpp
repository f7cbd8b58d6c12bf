/* Forward kinematics, the geometric Jacobian and dT/dq of every preset
 * against Orocos KDL (an independent implementation): the KDL chain is built
 * from the wt_robot DH data — base as a fixed segment, one segment per joint
 * (Joint RotZ | TransZ followed by KDL::Frame::DH(a, alpha, d, theta)), the
 * tool as a fixed segment — and compared with wt_fk / wt_jacobian / wt_fk_dq
 * (f64 and f32). IK answers of the robust solver are then checked with KDL's
 * FK, so no wt_kin code judges its own IK. */
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cstring>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

extern "C" {
#include <cmocka.h>
#include "wt_ik.h"
#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_test.h"
}

static KDL::Frame to_kdl(const float T[16])
{
    return KDL::Frame(KDL::Rotation(T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]),
                      KDL::Vector(T[3], T[7], T[11]));
}

static KDL::Chain chain_of(const wt_robot *r)
{
    KDL::Chain c;
    c.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), to_kdl(r->base)));
    for (int i = 0; i < r->n; ++i) {
        const wt_joint &j = r->j[i];
        const KDL::Joint::JointType t = j.type == WT_JOINT_REVOLUTE ? KDL::Joint::RotZ : KDL::Joint::TransZ;
        c.addSegment(KDL::Segment(KDL::Joint(t), KDL::Frame::DH(j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad)));
    }
    c.addSegment(KDL::Segment("tool", KDL::Joint(KDL::Joint::None), to_kdl(r->tool)));
    return c;
}

static void kdl_frame_rowmajor(const KDL::Frame &F, double T[16])
{
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) T[4 * a + b] = F.M(a, b);
        T[4 * a + 3] = F.p(a);
    }
    T[12] = T[13] = T[14] = 0;
    T[15] = 1;
}

static void random_q(wt_rng *g, const wt_robot *r, double *q)
{
    for (int i = 0; i < r->n; ++i) q[i] = wt_rng_uniform(g, r->j[i].q_min, r->j[i].q_max);
}

/* f64 against KDL (both double): 1e-12 (a few ulps of a ~1 m chain of 8
 * products). f32 against KDL: 2e-6 for FK (the f32 bound of test_kin.c) and
 * 5e-6 for the Jacobian (one more cross product). */
static void test_fk_jacobian_vs_kdl(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 8675309);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot *r = &d.robot;
        const int n = r->n;
        KDL::Chain chain = chain_of(r);
        assert_int_equal((int)chain.getNrOfJoints(), n);
        KDL::ChainFkSolverPos_recursive fk(chain);
        KDL::ChainJntToJacSolver jac(chain);
        for (int k = 0; k < 200; ++k) {
            double q[6];
            random_q(&g, r, q);
            float qf[6];
            for (int i = 0; i < n; ++i) { qf[i] = (float)q[i]; q[i] = qf[i]; }
            KDL::JntArray jq(n);
            for (int i = 0; i < n; ++i) jq(i) = q[i];
            KDL::Frame F;
            assert_true(fk.JntToCart(jq, F) >= 0);
            KDL::Jacobian JK(n);
            assert_true(jac.JntToJac(jq, JK) >= 0);
            double Tk[16], T[16], J[36], dT[6][16];
            kdl_frame_rowmajor(F, Tk);
            assert_int_equal(wt_fk_f64(r, q, T), WT_OK);
            if (wt_max_abs_diff(T, Tk, 16) > 1e-12)
                fail_msg("%s: f64 FK differs from KDL by %g", d.name, wt_max_abs_diff(T, Tk, 16));
            float Tf[16], Jf[36];
            assert_int_equal(wt_fk_f32(r, qf, Tf), WT_OK);
            for (int i = 0; i < 16; ++i)
                if (std::fabs(Tf[i] - Tk[i]) > 2e-6) fail_msg("%s: f32 FK element %d off KDL by %g", d.name, i, Tf[i] - Tk[i]);
            assert_int_equal(wt_jacobian_f64(r, q, J, NULL), WT_OK);
            assert_int_equal(wt_jacobian_f32(r, qf, Jf, NULL), WT_OK);
            assert_int_equal(wt_fk_dq_f64(r, q, dT, NULL), WT_OK);
            for (int j = 0; j < n; ++j) {
                for (int row = 0; row < 6; ++row) {
                    const double jk = JK(row, j);
                    if (std::fabs(J[row * n + j] - jk) > 1e-12)
                        fail_msg("%s: J(%d,%d) = %.15g, KDL %.15g", d.name, row, j, J[row * n + j], jk);
                    if (std::fabs(Jf[row * n + j] - jk) > 5e-6)
                        fail_msg("%s: f32 J(%d,%d) = %g, KDL %g", d.name, row, j, Jf[row * n + j], jk);
                }
                /* dT/dq_j from KDL's twist: [ [ω]× R , v ] */
                const double v[3] = { JK(0, j), JK(1, j), JK(2, j) }, w[3] = { JK(3, j), JK(4, j), JK(5, j) };
                const double W[9] = { 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0 };
                double D[16] = { 0 };
                for (int a = 0; a < 3; ++a) {
                    for (int b = 0; b < 3; ++b)
                        for (int c = 0; c < 3; ++c) D[4 * a + b] += W[3 * a + c] * Tk[4 * c + b];
                    D[4 * a + 3] = v[a];
                }
                if (wt_max_abs_diff(D, dT[j], 16) > 1e-12)
                    fail_msg("%s: dT/dq%d differs from KDL's twist by %g", d.name, j + 1, wt_max_abs_diff(D, dT[j], 16));
            }
        }
    }
}

/* Robust IK answers on ur5, judged by KDL's FK in double. Acceptance:
 * the solver's float tolerance (1e-5 m / 1e-5 rad) + the f32 FK error
 * (< 2e-6) + the target's rounding to float (< 1e-7). */
static void test_ik_answers_by_kdl(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    const wt_robot *r = &d.robot;
    KDL::Chain chain = chain_of(r);
    KDL::ChainFkSolverPos_recursive fk(chain);
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    float mid[6];
    for (int i = 0; i < 6; ++i) mid[i] = 0.5f * (r->j[i].q_min + r->j[i].q_max);
    wt_rng g;
    wt_rng_seed(&g, 777);
    const int N = 1000;
    int ok = 0;
    double worst_p = 0, worst_r = 0;
    for (int k = 0; k < N; ++k) {
        double q[6];
        random_q(&g, r, q);
        KDL::JntArray jq(6);
        for (int i = 0; i < 6; ++i) jq(i) = q[i];
        KDL::Frame Ft;
        fk.JntToCart(jq, Ft);
        double Td[16];
        float Tt[16];
        kdl_frame_rowmajor(Ft, Td);
        for (int i = 0; i < 16; ++i) Tt[i] = (float)Td[i];
        wt_ik_result res;
        if (wt_ik_dls_f32(r, &cfg.dls, Tt, mid, &res, NULL, 0) != WT_OK) continue;
        ++ok;
        for (int i = 0; i < 6; ++i) jq(i) = res.q[i];
        KDL::Frame F;
        fk.JntToCart(jq, F);
        KDL::Frame Tf = to_kdl(Tt);
        const double ep = (F.p - Tf.p).Norm();
        const KDL::Vector rot = KDL::diff(F.M, Tf.M);
        worst_p = std::fmax(worst_p, ep);
        worst_r = std::fmax(worst_r, rot.Norm());
    }
    print_message("ur5 IK answers by KDL FK: %d/%d solved, worst %.4g m, %.4g rad\n", ok, N, worst_p, worst_r);
    assert_true(ok >= 0.99 * N);
    assert_true(worst_p <= 1e-5 + 2e-6 + 1e-7);
    assert_true(worst_r <= 1e-5 + 2e-6 + 1e-7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fk_jacobian_vs_kdl),
        cmocka_unit_test(test_ik_answers_by_kdl),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
