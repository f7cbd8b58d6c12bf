// Forward dynamics of the simulated arm against an independent rigid-body
// model: for random states and joint forces (seeded) ODE's joint
// accelerations agree with q̈ = M(q)⁻¹(τ − C(q, q̇)q̇ − G(q)) to 1 %, for every
// preset, with and without the reflected rotor inertia.
//
// The reference is Orocos KDL (ChainDynParam), built here from the robot's
// DH data: one fixed segment for the base transform, then per joint a
// KDL::Joint (RotZ | TransZ, inertia = gear²·J_rotor: KDL adds a joint's
// inertia to the diagonal of M), Frame::DH(a, α, d, θ) and the link's
// RigidBodyInertia (COM and inertia about the COM, in DH frame i — KDL's
// segment tip frame), with torch and payload added to the last segment.
//
// The second reference is the firmware's own model (firmware/wt_dyn.h, the
// double twin of what the controller runs): wt_dyn_model_init_f64 with
// WT_DYN_EE (torch + payload on the flange) and WT_DYN_ROTOR when the rotor
// is on, M from wt_dyn_mass_f64, c + G from one wt_dyn_rnea_f64 pass with
// q̈ = 0, q̈ = M⁻¹(τ − c − G) by Cholesky. It shares nothing with the
// simulator but the robot file and wt_fk_frames_f64 (which the simulator
// uses only to place its bodies).
//
// How ODE's acceleration is measured: set the state, apply τ, run 50 physics
// steps at the default 0.1 ms, then q̈ = (q̇_after − q̇_before)/h over one more
// step, compared with the reference evaluated at the state read just before
// that step. Why not a single step from the freshly set state: ODE enforces
// the joint constraints at velocity level on the step's starting geometry,
// so the velocity-product terms that come from the moving joint axes (the
// centripetal part of C q̇) reach the joint rates only through the next
// step's constraint projection, and the joint error correction (ERP 0.2) of
// a reset state decays over ~20 steps. Measured (docs/sim.md): one step from
// a reset is off by up to 54 % (rr_planar, fast q̇); after 50 steps the
// worst case over all presets is below 1e-3 and shrinks with h (ur5:
// 1.5e-2, 3.8e-4, 1.0e-4 at h = 100, 30, 10 µs under extreme forces): the
// O(h) difference of a forward difference, not a model error. Tolerance:
// 1 % (issue 5) of the largest |q̈| of the sample, per joint.
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

// cmocka's macros (fail, ...) clash with the C++ library: include it last.
// Neither cmocka.h nor wt_test.h declares its functions extern "C".
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
#include "wt_test.h"
}

#include "sim.h"
#include "wt_dyn.h"

namespace {

// q̈ = M(q)⁻¹(τ − C(q, q̇)q̇ − G(q)) of the robot file's model, with the
// reflected rotor inertia on M's diagonal if `rotor`.
struct ref_dynamics {
    virtual ~ref_dynamics() = default;
    virtual const char *name() const = 0;
    virtual void forward(const double q[], const double qd[], const double tau[], double qdd[]) = 0;
};

KDL::RigidBodyInertia kdl_inertia(const wt_inertial &in)
{
    const float *t = in.inertia_kg_m2; // Ixx Iyy Izz Ixy Ixz Iyz, tensor elements
    return KDL::RigidBodyInertia(in.mass_kg, KDL::Vector(in.com_m[0], in.com_m[1], in.com_m[2]),
                                 KDL::RotationalInertia(t[0], t[1], t[2], t[3], t[4], t[5]));
}

struct kdl_dynamics : ref_dynamics {
    int n;
    KDL::Chain chain;
    std::unique_ptr<KDL::ChainDynParam> dyn;

    kdl_dynamics(const wt_robot &r, bool rotor) : n(r.n)
    {
        const float *B = r.base;
        chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                      KDL::Frame(KDL::Rotation(B[0], B[1], B[2], B[4], B[5], B[6], B[8], B[9], B[10]),
                                                 KDL::Vector(B[3], B[7], B[11]))));
        for (int i = 0; i < n; ++i) {
            const wt_joint &j = r.j[i];
            const double D = rotor ? (double)j.motor.gear * j.motor.gear * j.motor.rotor_inertia_kg_m2 : 0.0;
            const KDL::Joint jt("q", j.type == WT_JOINT_REVOLUTE ? KDL::Joint::RotZ : KDL::Joint::TransZ, 1.0, 0.0, D,
                                0.0, 0.0);
            KDL::RigidBodyInertia I = kdl_inertia(j.link);
            if (i == n - 1) I = I + kdl_inertia(r.torch) + kdl_inertia(r.payload);
            chain.addSegment(KDL::Segment(jt, KDL::Frame::DH(j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad), I));
        }
        dyn.reset(new KDL::ChainDynParam(chain, KDL::Vector(r.gravity_m_s2[0], r.gravity_m_s2[1], r.gravity_m_s2[2])));
    }
    const char *name() const override { return "KDL"; }

    Eigen::MatrixXd mass(const double q[])
    {
        KDL::JntArray kq(n);
        for (int i = 0; i < n; ++i) kq(i) = q[i];
        KDL::JntSpaceInertiaMatrix M(n);
        dyn->JntToMass(kq, M);
        return M.data;
    }

    // A realistic joint-force scale for the random inputs: |G_i(q)| plus the
    // force that gives joint i alone an acceleration a_ref (M_ii a_ref).
    void force_scale(const double q[], double a_ref, double out[])
    {
        KDL::JntArray kq(n), G(n);
        for (int i = 0; i < n; ++i) kq(i) = q[i];
        dyn->JntToGravity(kq, G);
        const Eigen::MatrixXd M = mass(q);
        for (int i = 0; i < n; ++i) out[i] = std::fabs(G(i)) + M(i, i) * a_ref;
    }

    void forward(const double q[], const double qd[], const double tau[], double qdd[]) override
    {
        KDL::JntArray kq(n), kqd(n), C(n), G(n);
        for (int i = 0; i < n; ++i) kq(i) = q[i], kqd(i) = qd[i];
        KDL::JntSpaceInertiaMatrix M(n);
        dyn->JntToMass(kq, M);
        dyn->JntToCoriolis(kq, kqd, C);
        dyn->JntToGravity(kq, G);
        Eigen::VectorXd rhs(n);
        for (int i = 0; i < n; ++i) rhs(i) = tau[i] - C(i) - G(i);
        const Eigen::VectorXd a = M.data.ldlt().solve(rhs);
        for (int i = 0; i < n; ++i) qdd[i] = a(i);
    }
};

struct firmware_dynamics : ref_dynamics {
    int n;
    wt_dyn_model_f64 m;

    firmware_dynamics(const wt_robot &r, bool rotor) : n(r.n)
    {
        if (wt_dyn_model_init_f64(&m, &r, rotor ? WT_DYN_TRUE : WT_DYN_EE) != WT_OK)
            fail_msg("wt_dyn_model_init_f64 failed");
    }
    const char *name() const override { return "firmware wt_dyn"; }

    void forward(const double q[], const double qd[], const double tau[], double qdd[]) override
    {
        double M[WT_MAX_JOINTS * WT_MAX_JOINTS], cg[WT_MAX_JOINTS];
        if (wt_dyn_mass_f64(&m, q, M) != WT_OK) fail_msg("wt_dyn_mass_f64 failed");
        if (wt_dyn_rnea_f64(&m, q, qd, nullptr, cg) != WT_OK) fail_msg("wt_dyn_rnea_f64 failed"); // c + G
        Eigen::MatrixXd Me(n, n);
        Eigen::VectorXd rhs(n);
        for (int i = 0; i < n; ++i) {
            for (int k = 0; k < n; ++k) Me(i, k) = M[i * n + k];
            rhs(i) = tau[i] - cg[i];
        }
        const Eigen::VectorXd a = Me.llt().solve(rhs);
        for (int i = 0; i < n; ++i) qdd[i] = a(i);
    }
};

std::vector<std::unique_ptr<ref_dynamics>> references(const wt_robot &r, bool rotor)
{
    std::vector<std::unique_ptr<ref_dynamics>> v;
    v.emplace_back(new kdl_dynamics(r, rotor));
    v.emplace_back(new firmware_dynamics(r, rotor));
    return v;
}

} // namespace

// KDL really puts the joint inertia on M's diagonal (the reference relies on
// it), and M is symmetric positive definite. Seed 11.
static void test_reference_rotor_semantics(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 11);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot &r = d.robot;
        kdl_dynamics with(r, true), without(r, false);
        double q[WT_MAX_JOINTS];
        for (int i = 0; i < r.n; ++i) q[i] = wt_rng_uniform(&g, -1, 1);
        const Eigen::MatrixXd D = with.mass(q) - without.mass(q);
        for (int a = 0; a < r.n; ++a)
            for (int b = 0; b < r.n; ++b) {
                const wt_motor &m = r.j[a].motor;
                const double want = a == b ? (double)m.gear * m.gear * m.rotor_inertia_kg_m2 : 0.0;
                assert_true(std::fabs(D(a, b) - want) < 1e-12 * (1 + want));
            }
        const Eigen::MatrixXd M = with.mass(q);
        assert_true((M - M.transpose()).cwiseAbs().maxCoeff() < 1e-12);
        assert_true(M.ldlt().isPositive());
    }
}

static void compare_presets(bool rotor, int merged, int cyl, uint64_t seed)
{
    wt_rng g;
    wt_rng_seed(&g, seed);
    int presets = 0;
    while (wt_robot_preset_names[presets]) ++presets;
    for (int p = 0; p <= presets; ++p) {
        wt_robot_desc d;
        if (p < presets)
            wt_test_preset(wt_robot_preset_names[p], &d);
        else
            wt_test_tilted_rtt(&d); // the cylindrical base with a gravity moment
        const wt_robot &r = d.robot;
        const int n = r.n;
        wt_sim_config c;
        wt_sim_config_default(&c);
        c.friction_on = 0; // the rigid-body model has no friction terms
        c.motors_on = 0;   // joint forces come from wt_sim_set_joint_force
        c.rotor_inertia_on = rotor ? 1 : 0;
        c.brakes_engaged_at_start = 0;
        c.merge_end_effector = merged;
        c.cylindrical_base = cyl;
        wt_sim *s = nullptr;
        char err[512];
        if (wt_sim_create(&d, &c, &s, err, sizeof err)) fail_msg("%s", err);
        auto refs = references(r, rotor);
        kdl_dynamics inputs(r, rotor); // only to scale the random joint forces
        double worst[4] = {0}, sum[4] = {0}, refdiff = 0;
        int samples = 0;
        for (int k = 0; k < 100; ++k) {
            double q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], tau[WT_MAX_JOINTS];
            for (int i = 0; i < n; ++i) {
                const wt_joint &j = r.j[i];
                double lo = j.q_min, hi = j.q_max;
                if (hi - lo > 2 * M_PI) lo = -M_PI, hi = M_PI;
                const double margin = 0.1 * (hi - lo);
                q[i] = wt_rng_uniform(&g, lo + margin, hi - margin);
                qd[i] = wt_rng_uniform(&g, -0.5, 0.5) * j.qd_max;
            }
            // Forces up to gravity plus 20 rad/s² | m/s² worth on each joint:
            // a hard swing, but not the 10⁴ rad/s² that stall torque gives a
            // bare wrist without its rotor (which no arm does).
            double scale[WT_MAX_JOINTS];
            inputs.force_scale(q, 20.0, scale);
            for (int i = 0; i < n; ++i) tau[i] = wt_rng_uniform(&g, -1.5, 1.5) * scale[i];
            assert_int_equal(wt_sim_set_state(s, q, qd, nullptr, n), 0);
            assert_int_equal(wt_sim_set_joint_force(s, tau, n), 0);
            wt_sim_stats st0, st1;
            wt_sim_get_stats(s, &st0);
            assert_int_equal(wt_sim_step(s, 50), 0);
            wt_sim_truth before, after;
            wt_sim_truth_get(s, &before);
            assert_int_equal(wt_sim_step(s, 1), 0);
            wt_sim_truth_get(s, &after);
            wt_sim_get_stats(s, &st1);
            if (st1.stop_steps != st0.stop_steps) continue; // touched a stop: not free dynamics
            ++samples;
            double a0[WT_MAX_JOINTS] = {0};
            for (size_t ri = 0; ri < refs.size(); ++ri) {
                auto &ref = refs[ri];
                double a[WT_MAX_JOINTS];
                ref->forward(before.q, before.qd, tau, a);
                // The references agree with each other to roundoff (both are
                // the rigid-body model of the same file, computed in double by
                // different algorithms): 1e-9 of max |q̈|, measured ≤ 1.1e-14.
                if (ri == 0)
                    for (int i = 0; i < n; ++i) a0[i] = a[i];
                else {
                    double am = 0, em = 0;
                    for (int i = 0; i < n; ++i) {
                        am = std::fmax(am, std::fabs(a0[i]));
                        em = std::fmax(em, std::fabs(a[i] - a0[i]));
                    }
                    refdiff = std::fmax(refdiff, em / am);
                    if (em > 1e-9 * am) fail_msg("%s: %s and %s disagree by %.3g", d.name, refs[0]->name(), ref->name(), em / am);
                }
                double amax = 0, emax = 0;
                for (int i = 0; i < n; ++i) {
                    amax = std::fmax(amax, std::fabs(a[i]));
                    emax = std::fmax(emax, std::fabs(after.qdd[i] - a[i]));
                }
                const double rel = emax / amax;
                worst[ri] = std::fmax(worst[ri], rel);
                sum[ri] += rel;
                if (rel > 0.01) {
                    char buf[512];
                    int o = snprintf(buf, sizeof buf, "%s vs %s, sample %d:", d.name, ref->name(), k);
                    for (int i = 0; i < n && o < (int)sizeof buf - 40; ++i)
                        o += snprintf(buf + o, sizeof buf - o, " q̈%d %.6g/%.6g", i + 1, after.qdd[i], a[i]);
                    fail_msg("%s (rel %.3g)", buf, rel);
                }
            }
        }
        for (size_t ri = 0; ri < refs.size(); ++ri)
            print_message("%-9s rotor %s, %s, %s: %d samples, ODE vs %-15s q̈: worst %.2e, mean %.2e (relative to max |q̈|)\n",
                          d.name, rotor ? "on " : "off", merged ? "torch merged" : "torch body  ",
                          cyl ? "cyl. base" : "per link ", samples,
                          refs[ri]->name(), worst[ri], sum[ri] / samples);
        print_message("%-9s rotor %s: references agree to %.2e\n", d.name, rotor ? "on " : "off", refdiff);
        assert_true(samples >= 90);
        wt_sim_destroy(s);
    }
}

// Seeds 2026 (rotor on) and 2027 (rotor off), each with the defaults (torch
// and payload merged into link n, the cylindrical base folded), the issue's
// literal structure (a body per link and one for the end effector on a
// fixed joint, hinges and sliders) and the merged torch with a body per
// link: all are the same rigid assembly and must agree with the references
// alike.
static void test_forward_dynamics_rotor_on(void **state)
{
    (void)state;
    compare_presets(true, 1, 1, 2026);
    compare_presets(true, 0, 0, 2026);
    compare_presets(true, 1, 0, 2026);
}

static void test_forward_dynamics_rotor_off(void **state)
{
    (void)state;
    compare_presets(false, 1, 1, 2027);
    compare_presets(false, 0, 0, 2027);
    compare_presets(false, 1, 0, 2027);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_rotor_semantics),
        cmocka_unit_test(test_forward_dynamics_rotor_on),
        cmocka_unit_test(test_forward_dynamics_rotor_off),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
