// Robots from URDF (host/urdf.h) against KDL's own tree of the same file
// (kdl_parser::treeFromFile — an independent reading of the URDF, the whole
// tree with its branches): FK of the converted DH robot file (wt_fk_f64) vs
// TreeFkSolverPos_recursive at the tip, and joint torques (wt_dyn_rnea_f64)
// vs TreeIdSolver_RNE (the off-chain branches held at q = 0, as the
// converter freezes them), at random states, for the committed UR5-like and
// KUKA-class URDFs. The robot file holds float parameters (wt_robot): the
// tolerances are ≈ 3× the float rounding of the parameters measured here (FK
// 9e-8 m and 1.6e-7 in the rotation, torques 1.8e-6 and 3.9e-7 of the largest).
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>
extern "C" {
#include <cmocka.h>
}

#include "robotfile.h"
#include "urdf.h"
#include "wt_dyn.h"
#include "wt_kin.h"
extern "C" {
#include "wt_test.h"
}

struct Case {
    const char *file, *base, *tip;
    double fk_tol_m, fk_tol_rad, tau_tol_rel;
};

static void compare(const Case &c, int samples)
{
    const std::string path = c.file; /* the tests run from the source root */
    char *text = nullptr, err[600];
    if (wt_urdf_to_robotfile(path.c_str(), c.base, c.tip, nullptr, &text, err, sizeof err)) fail_msg("convert: %s", err);
    wt_robot_desc d;
    if (wt_robotfile_parse(text, c.file, &d, err, sizeof err)) fail_msg("parse: %s\n%s", err, text);
    std::free(text);
    const wt_robot &r = d.robot;
    KDL::Tree tree;
    assert_true(kdl_parser::treeFromFile(path, tree));
    KDL::TreeFkSolverPos_recursive fk(tree);
    KDL::TreeIdSolver_RNE id(tree, KDL::Vector(0, 0, -9.81));
    const unsigned nj = tree.getNrOfJoints();
    // the tree's index of each chain joint: the joint of the segment named after its child link
    std::vector<int> qi;
    for (auto l = std::string(c.tip); l != c.base;) {
        const auto it = tree.getSegment(l);
        const KDL::Segment &seg = GetTreeElementSegment(it->second);
        if (seg.getJoint().getType() != KDL::Joint::None) qi.insert(qi.begin(), (int)GetTreeElementQNr(it->second));
        l = GetTreeElementParent(it->second)->first;
    }
    assert_int_equal((int)qi.size(), r.n);
    wt_dyn_model_f64 m;
    assert_int_equal(wt_dyn_model_init_f64(&m, &r, 0), WT_OK);
    wt_rng g;
    wt_rng_seed(&g, 4242);
    double efk = 0, erot = 0, etau = 0;
    for (int s = 0; s < samples; ++s) {
        KDL::JntArray q(nj), qd(nj), qdd(nj), tk(nj);
        double qa[6], qda[6], qdda[6];
        for (int i = 0; i < r.n; ++i) {
            double lo = r.j[i].q_min, hi = r.j[i].q_max;
            if (hi - lo > 2 * M_PI) { lo = -M_PI; hi = M_PI; }
            q(qi[i]) = qa[i] = wt_rng_uniform(&g, lo, hi);
            qd(qi[i]) = qda[i] = wt_rng_uniform(&g, -r.j[i].qd_max, r.j[i].qd_max);
            qdd(qi[i]) = qdda[i] = wt_rng_uniform(&g, -5, 5);
        }
        KDL::Frame F;
        assert_true(fk.JntToCart(q, F, c.tip) >= 0);
        KDL::Frame Fb;
        assert_true(fk.JntToCart(q, Fb, c.base) >= 0);
        F = Fb.Inverse() * F; // base ← tip
        double T[16];
        assert_int_equal(wt_fk_f64(&r, qa, T), WT_OK);
        for (int k = 0; k < 3; ++k) {
            efk = std::fmax(efk, std::fabs(T[4 * k + 3] - F.p(k)));
            for (int l = 0; l < 3; ++l) erot = std::fmax(erot, std::fabs(T[4 * k + l] - F.M(k, l)));
        }
        KDL::WrenchMap fext;
        assert_true(id.CartToJnt(q, qd, qdd, fext, tk) >= 0);
        double tau[6];
        assert_int_equal(wt_dyn_rnea_f64(&m, qa, qda, qdda, tau), WT_OK);
        double scale = 1;
        for (int i = 0; i < r.n; ++i) scale = std::fmax(scale, std::fabs(tk(qi[i])));
        for (int i = 0; i < r.n; ++i) etau = std::fmax(etau, std::fabs(tau[i] - tk(qi[i])) / scale);
    }
    print_message("%s: %d states: FK %.3g m, %.3g (rotation entries); torques %.3g of the largest\n", c.file, samples, efk,
                  erot, etau);
    assert_true(efk < c.fk_tol_m);
    assert_true(erot < c.fk_tol_rad);
    assert_true(etau < c.tau_tol_rel);
}

static void test_ur5_like(void **)
{
    compare({ "robots/urdf/ur5_like.urdf", "base_link", "tool0", 3e-7, 5e-7, 5e-6 }, 300);
}

static void test_kuka_class(void **)
{
    compare({ "robots/urdf/kuka_class.urdf", "base_link", "tool0", 3e-7, 5e-7, 2e-6 }, 300);
}

/* bad input: no such link, wrong order, a floating joint, not XML */
static void test_refusals(void **)
{
    const std::string dir = "robots/urdf/";
    char *text = nullptr, err[600];
    const std::string ur = dir + "ur5_like.urdf";
    assert_int_not_equal(wt_urdf_to_robotfile(ur.c_str(), "base_link", "nope", nullptr, &text, err, sizeof err), 0);
    assert_non_null(std::strstr(err, "--tip nope: no such link"));
    assert_int_not_equal(wt_urdf_to_robotfile(ur.c_str(), "tool0", "base_link", nullptr, &text, err, sizeof err), 0);
    assert_non_null(std::strstr(err, "is not below link tool0"));
    const char *tmp = "build/tests/bad.urdf";
    FILE *f = std::fopen(tmp, "w");
    std::fputs("<robot name='x'><link name='a'/><link name='b'/><joint name='j' type='floating'><parent link='a'/>"
               "<child link='b'/></joint></robot>", f);
    std::fclose(f);
    assert_int_not_equal(wt_urdf_to_robotfile(tmp, "a", "b", nullptr, &text, err, sizeof err), 0);
    assert_non_null(std::strstr(err, "joint j is floating"));
    f = std::fopen(tmp, "w");
    std::fputs("this is not xml", f);
    std::fclose(f);
    assert_int_not_equal(wt_urdf_to_robotfile(tmp, "a", "b", nullptr, &text, err, sizeof err), 0);
    assert_non_null(std::strstr(err, "not a valid URDF"));
    assert_null(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ur5_like),
        cmocka_unit_test(test_kuka_class),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
