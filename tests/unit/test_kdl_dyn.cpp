// The RNEA (wt_dyn_*_f64) against Orocos KDL: ChainIdSolver_RNE for τ,
// ChainDynParam for M (JntToMass), c (JntToCoriolis) and G (JntToGravity),
// and ChainJntToJacDotSolver for J̇q̇. The KDL chain is built from the
// wt_robot with KDL's own DH frames and rigid-body inertias:
//   - a fixed segment for `base` (so KDL gets gravity in world, untransformed);
//   - per joint: Joint RotZ/TransZ with the reflected rotor inertia gear²·J as
//     KDL's joint inertia, f_tip = Frame::DH(a, α, d, θ), and the link's
//     RigidBodyInertia at its COM expressed in the segment (tip) frame i;
//   - the torch and the payload as two fixed segments on the flange, so the
//     merge into link n that wt_dyn does is checked, not repeated;
//   - a fixed segment for `tool` (for J̇q̇ at the TCP).
// Both sides are double with the same (float-widened) parameters; only
// rounding separates them: tolerance 1e-10 of the torque scale.
// KDL (and its iostream) before cmocka, whose macros collide with the C++ library.
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cmath>
#include <cstring>
extern "C" {
#include <cmocka.h>
}

#include "wt_dyn.h"
extern "C" { /* wt_test.h has no C++ guards of its own */
#include "wt_test.h"
}

static KDL::RigidBodyInertia rbi(const wt_inertial &b)
{
    const float *I = b.inertia_kg_m2;
    return KDL::RigidBodyInertia(b.mass_kg, KDL::Vector(b.com_m[0], b.com_m[1], b.com_m[2]),
                                 KDL::RotationalInertia(I[0], I[1], I[2], I[3], I[4], I[5]));
}

static KDL::Frame frame_of(const float T[16])
{
    return KDL::Frame(KDL::Rotation(T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]),
                      KDL::Vector(T[3], T[7], T[11]));
}

static KDL::Chain build_chain(const wt_robot &r, bool with_ee)
{
    KDL::Chain ch;
    ch.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), frame_of(r.base)));
    for (int i = 0; i < r.n; ++i) {
        const wt_joint &j = r.j[i];
        const double Jr = (double)j.motor.gear * j.motor.gear * j.motor.rotor_inertia_kg_m2;
        const KDL::Joint jt(j.type == WT_JOINT_REVOLUTE ? KDL::Joint::RotZ : KDL::Joint::TransZ, 1.0, 0.0, Jr);
        ch.addSegment(KDL::Segment(jt, KDL::Frame::DH(j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad), rbi(j.link)));
    }
    if (with_ee) {
        ch.addSegment(KDL::Segment("torch", KDL::Joint(KDL::Joint::None), KDL::Frame::Identity(), rbi(r.torch)));
        ch.addSegment(KDL::Segment("payload", KDL::Joint(KDL::Joint::None), KDL::Frame::Identity(), rbi(r.payload)));
    }
    ch.addSegment(KDL::Segment("tool", KDL::Joint(KDL::Joint::None), frame_of(r.tool)));
    return ch;
}

static double max_abs(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = std::fmax(m, std::fabs(a[i]));
    return m;
}

static void compare(const char *name, const wt_robot &r, wt_rng &g, int samples)
{
    const int n = r.n;
    for (int ee = 0; ee < 2; ++ee) {
        KDL::Chain ch = build_chain(r, ee != 0);
        assert_int_equal((int)ch.getNrOfJoints(), n);
        const KDL::Vector grav(r.gravity_m_s2[0], r.gravity_m_s2[1], r.gravity_m_s2[2]);
        KDL::ChainIdSolver_RNE rne(ch, grav);
        KDL::ChainDynParam dp(ch, grav);
        KDL::ChainJntToJacDotSolver jd(ch);
        wt_dyn_model_f64 m;
        assert_int_equal(wt_dyn_model_init_f64(&m, &r, ee ? WT_DYN_TRUE : WT_DYN_ROTOR), WT_OK);
        for (int s = 0; s < samples; ++s) {
            KDL::JntArray q(n), qd(n), qdd(n), tk(n), ck(n), gk(n);
            double qa[6], qda[6], qdda[6];
            for (int i = 0; i < n; ++i) {
                double lo = r.j[i].q_min, hi = r.j[i].q_max;
                if (hi - lo > 2 * M_PI) { lo = -M_PI; hi = M_PI; }
                q(i) = qa[i] = wt_rng_uniform(&g, lo, hi);
                qd(i) = qda[i] = wt_rng_uniform(&g, -r.j[i].qd_max, r.j[i].qd_max);
                qdd(i) = qdda[i] = wt_rng_uniform(&g, -5, 5);
            }
            KDL::Wrenches fext(ch.getNrOfSegments(), KDL::Wrench::Zero());
            assert_int_equal(rne.CartToJnt(q, qd, qdd, fext, tk), 0);
            KDL::JntSpaceInertiaMatrix Mk(n);
            assert_int_equal(dp.JntToMass(q, Mk), 0);
            assert_int_equal(dp.JntToCoriolis(q, qd, ck), 0);
            assert_int_equal(dp.JntToGravity(q, gk), 0);
            double tau[6], M[36], c[6], G[6];
            assert_int_equal(wt_dyn_rnea_f64(&m, qa, qda, qdda, tau), WT_OK);
            assert_int_equal(wt_dyn_mass_f64(&m, qa, M), WT_OK);
            assert_int_equal(wt_dyn_coriolis_f64(&m, qa, qda, c), WT_OK);
            assert_int_equal(wt_dyn_gravity_f64(&m, qa, G), WT_OK);
            double tkv[6], ckv[6], gkv[6], Mkv[36];
            for (int i = 0; i < n; ++i) {
                tkv[i] = tk(i);
                ckv[i] = ck(i);
                gkv[i] = gk(i);
                for (int j = 0; j < n; ++j) Mkv[i * n + j] = Mk(i, j);
            }
            const double scale = 1 + max_abs(tkv, n) + max_abs(Mkv, n * n);
            const double et = wt_max_abs_diff(tau, tkv, n), eM = wt_max_abs_diff(M, Mkv, n * n);
            const double ec = wt_max_abs_diff(c, ckv, n), eg = wt_max_abs_diff(G, gkv, n);
            if (et > 1e-10 * scale || eM > 1e-10 * scale || ec > 1e-10 * scale || eg > 1e-10 * scale)
                fail_msg("%s ee=%d: vs KDL tau %g M %g c %g G %g (scale %g)", name, ee, et, eM, ec, eg, scale);
            /* J̇q̇ at the TCP (hybrid: TCP point, world axes) */
            KDL::JntArrayVel qv(q, qd);
            KDL::Twist jdq;
            assert_int_equal(jd.JntToJacDot(qv, jdq), 0);
            double a[6];
            assert_int_equal(wt_dyn_jdot_qdot_f64(&m, qa, qda, a), WT_OK);
            const double ak[6] = { jdq.vel.x(), jdq.vel.y(), jdq.vel.z(), jdq.rot.x(), jdq.rot.y(), jdq.rot.z() };
            if (wt_max_abs_diff(a, ak, 6) > 1e-10 * (1 + max_abs(ak, 6)))
                fail_msg("%s: J'q' vs KDL off by %g", name, wt_max_abs_diff(a, ak, 6));
        }
    }
}

/* ur5 (the brief's cross-check), seed 2718, 200 samples. */
static void test_ur5_vs_kdl(void **)
{
    wt_rng g;
    wt_rng_seed(&g, 2718);
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    compare("ur5", d.robot, g, 200);
}

/* every other preset too (prismatic joints, tilted bases), seed 1618. */
static void test_presets_vs_kdl(void **)
{
    wt_rng g;
    wt_rng_seed(&g, 1618);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        compare(d.name, d.robot, g, 50);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ur5_vs_kdl),
        cmocka_unit_test(test_presets_vs_kdl),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
