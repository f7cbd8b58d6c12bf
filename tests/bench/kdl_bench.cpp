// kdl_bench — weldtrack's kinematics, dynamics and IK beside Orocos KDL, in
// one process (make bench: bench-kdl). Every compared pair is checked for the
// same answer first (the program exits 1 on a mismatch, before any timing);
// then both sides are timed INTERLEAVED (repetition k runs A then B, k+1 B
// then A), each repetition a batch over the same inputs, and the ratio is of
// the MEDIANS over the repetitions (per call, the thread's CPU time). A
// ratio < 1 means weldtrack is faster.
//
// What is compared (ur5 and rtt; weldtrack's firmware path is float, KDL is
// double: the f32 numbers are the headline, the f64 twins of the same
// templates are listed beside them):
//   fk, jacobian   wt_kin_fk / wt_kin_jacobian (the model built once, as
//                  KDL's chain is; wt_fk/wt_jacobian give bit-identical
//                  answers, checked) vs ChainFkSolverPos_recursive /
//                  ChainJntToJacSolver (chain: base if not identity, the
//                  joints, the tool)
//   rnea, mass, coriolis, gravity
//                  wt_dyn_rnea / _mass / _coriolis / _gravity vs
//                  ChainIdSolver_RNE / ChainDynParam (the torch and payload
//                  merged into the last link's RigidBodyInertia on both sides,
//                  the rotor as KDL's joint inertia)
//   ik_cold        ur5, 1000 random poses of random configurations inside the
//                  limits, from a fixed seed (home) and from random seeds;
//                  success = within 1e-5 m and 1e-5 rad by double FK, inside
//                  the limits, in <= 5 ms; weldtrack with and without restarts
//                  (its float criterion at 8e-6, inside the double check's
//                  1e-5; KDL's eps 1e-7), at most 1000 iterations each
//                  vs KDL NR_JL (pinv velocity solver) and LMA
//   ik_warm        ur5 along the demo saddle (torch work 45 deg) at 1 kHz,
//                  each solver from the eq. 19 predictor of its own last two
//                  solutions: weldtrack's tracking solve vs KDL NR_JL and NR
//   host cycle     wt_ctl_step with the simulator in process (rtt helix, ur5
//                  saddle), the controller's own execution time per weld cycle
// Options: --json PATH (write the results), --quick (fewer repetitions).
#include <kdl/config.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <algorithm>
#include <array>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

extern "C" {
#include "sim/hal_sim.h"
#include "job.h"
#include "robotfile.h"
#include "sim.h"
#include "wt_ctl.h"
#include "wt_dyn.h"
#include "wt_ik.h"
#include "wt_kin.h"
#include "wt_linalg.h"
}

// ------------------------------------------------------------------ utilities

static double cpu_ns()
{
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

static volatile double g_sink;
static int g_reps = 31;

[[noreturn]] static void die(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void die(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    std::fprintf(stderr, "kdl_bench: FAIL: ");
    std::vfprintf(stderr, fmt, ap);
    std::fprintf(stderr, "\n");
    va_end(ap);
    std::exit(1);
}

struct Rng { // splitmix64
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next()
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uni(double lo, double hi) { return lo + (hi - lo) * ((double)(next() >> 11) * 0x1.0p-53); }
};

static double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double pct(std::vector<double> v, double p)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    size_t k = (size_t)(p * (double)(v.size() - 1) + 0.5);
    return v[std::min(k, v.size() - 1)];
}

// Interleaved timing of two batches (each does `count` calls); medians per call, ns.
struct Timing {
    double a_ns, b_ns;
};
static Timing time_pair(const std::function<double()> &a, const std::function<double()> &b, int count)
{
    std::vector<double> ta, tb;
    for (int w = 0; w < 2; ++w) g_sink = g_sink + a() + b(); // warm caches and branch predictors
    for (int rep = 0; rep < g_reps; ++rep) {
        for (int k = 0; k < 2; ++k) {
            const bool first_a = ((rep + k) % 2) == 0;
            const std::function<double()> &f = first_a ? a : b;
            const double t0 = cpu_ns();
            g_sink = g_sink + f();
            const double dt = (cpu_ns() - t0) / count;
            (first_a ? ta : tb).push_back(dt);
        }
    }
    return { median(ta), median(tb) };
}

// ------------------------------------------------------------------ KDL chains

static bool is_identity(const float T[16])
{
    for (int i = 0; i < 16; ++i)
        if (T[i] != (i % 5 == 0 ? 1.0f : 0.0f)) return false;
    return true;
}

static KDL::Frame frame_of(const float T[16])
{
    return KDL::Frame(KDL::Rotation(T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]),
                      KDL::Vector(T[3], T[7], T[11]));
}

static KDL::RigidBodyInertia rbi(const wt_inertial &b)
{
    const float *I = b.inertia_kg_m2;
    return KDL::RigidBodyInertia(b.mass_kg, KDL::Vector(b.com_m[0], b.com_m[1], b.com_m[2]),
                                 KDL::RotationalInertia(I[0], I[1], I[2], I[3], I[4], I[5]));
}

// Kinematic chain: base (unless identity), joints, tool.
static KDL::Chain kin_chain(const wt_robot &r)
{
    KDL::Chain c;
    if (!is_identity(r.base)) c.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), frame_of(r.base)));
    for (int i = 0; i < r.n; ++i) {
        const wt_joint &j = r.j[i];
        c.addSegment(KDL::Segment(KDL::Joint(j.type == WT_JOINT_REVOLUTE ? KDL::Joint::RotZ : KDL::Joint::TransZ),
                                  KDL::Frame::DH(j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad)));
    }
    if (!is_identity(r.tool)) c.addSegment(KDL::Segment("tool", KDL::Joint(KDL::Joint::None), frame_of(r.tool)));
    return c;
}

// Dynamic chain: base (unless identity), joints with their inertias (the
// torch and payload merged into the last link: they are rigid on frame n),
// rotor inertia gear²·J as KDL's joint inertia. No tool segment (massless).
static KDL::Chain dyn_chain(const wt_robot &r)
{
    KDL::Chain c;
    if (!is_identity(r.base)) c.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::None), frame_of(r.base)));
    for (int i = 0; i < r.n; ++i) {
        const wt_joint &j = r.j[i];
        const double Jr = (double)j.motor.gear * j.motor.gear * j.motor.rotor_inertia_kg_m2;
        const KDL::Joint jt(j.type == WT_JOINT_REVOLUTE ? KDL::Joint::RotZ : KDL::Joint::TransZ, 1.0, 0.0, Jr);
        KDL::RigidBodyInertia I = rbi(j.link);
        if (i == r.n - 1) I = I + rbi(r.torch) + rbi(r.payload);
        c.addSegment(KDL::Segment(jt, KDL::Frame::DH(j.a_m, j.alpha_rad, j.d_m, j.theta_offset_rad), I));
    }
    return c;
}

static void kdl_rowmajor(const KDL::Frame &F, double T[16])
{
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) T[4 * a + b] = F.M(a, b);
        T[4 * a + 3] = F.p(a);
    }
    T[12] = T[13] = T[14] = 0;
    T[15] = 1;
}

// ------------------------------------------------------------------ results

struct Row {
    std::string robot, op;
    double ours_ns, ours64_ns, kdl_ns;
};
static std::vector<Row> g_rows;

static void add_row(const char *robot, const char *op, double o32, double o64, double k)
{
    g_rows.push_back({ robot, op, o32, o64, k });
    std::printf("  %-5s %-10s %9.1f %9.1f %9.1f   %6.3f  %6.3f\n", robot, op, o32, o64, k, o32 / k, o64 / k);
}

static double maxdiff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
    return m;
}

// ------------------------------------------------------------------ kinematics + dynamics

static void bench_model(const char *name)
{
    wt_robot_desc d;
    char err[512];
    if (wt_robot_preset(name, &d, err, sizeof err)) die("%s", err);
    const wt_robot &r = d.robot;
    const int n = r.n;
    const int N = 256;
    Rng g(20240611u + (uint64_t)n);
    std::vector<std::array<float, 6>> qf(N), qdf(N), qddf(N);
    std::vector<std::array<double, 6>> q(N), qd(N), qdd(N);
    std::vector<KDL::JntArray> kq(N, KDL::JntArray(n)), kqd(N, KDL::JntArray(n)), kqdd(N, KDL::JntArray(n));
    for (int k = 0; k < N; ++k)
        for (int i = 0; i < n; ++i) {
            double lo = r.j[i].q_min, hi = r.j[i].q_max;
            qf[k][i] = (float)g.uni(lo, hi);
            qdf[k][i] = (float)g.uni(-r.j[i].qd_max, r.j[i].qd_max);
            qddf[k][i] = (float)g.uni(-5, 5);
            kq[k](i) = q[k][i] = qf[k][i];
            kqd[k](i) = qd[k][i] = qdf[k][i];
            kqdd[k](i) = qdd[k][i] = qddf[k][i];
        }
    KDL::Chain kc = kin_chain(r), dc = dyn_chain(r);
    KDL::ChainFkSolverPos_recursive kfk(kc);
    KDL::ChainJntToJacSolver kjac(kc);
    const KDL::Vector grav(r.gravity_m_s2[0], r.gravity_m_s2[1], r.gravity_m_s2[2]);
    KDL::ChainIdSolver_RNE krne(dc, grav);
    KDL::ChainDynParam kdp(dc, grav);
    wt_dyn_model_f32 m32;
    wt_dyn_model_f64 m64;
    if (wt_dyn_model_init_f32(&m32, &r, WT_DYN_TRUE) != WT_OK || wt_dyn_model_init_f64(&m64, &r, WT_DYN_TRUE) != WT_OK)
        die("%s: dynamics model", name);
    // the kinematic model, built once like KDL's chain (the controller's path)
    wt_kin_model_f32 k32;
    wt_kin_model_f64 k64;
    if (wt_kin_model_init_f32(&k32, &r) != WT_OK || wt_kin_model_init_f64(&k64, &r) != WT_OK) die("%s: kin model", name);

    // ---- correctness first: every input, every pair
    KDL::Wrenches fext(dc.getNrOfSegments(), KDL::Wrench::Zero());
    double e_fk = 0, e_fk64 = 0, e_j = 0, e_j64 = 0, e_t = 0, e_t64 = 0, e_m = 0, e_m64 = 0, e_c = 0, e_g = 0;
    for (int k = 0; k < N; ++k) {
        KDL::Frame F;
        if (kfk.JntToCart(kq[k], F) < 0) die("KDL FK");
        double Tk[16], T64[16], J64[36];
        kdl_rowmajor(F, Tk);
        float T32[16], J32[36];
        wt_kin_fk_f32(&k32, qf[k].data(), T32);
        wt_kin_fk_f64(&k64, q[k].data(), T64);
        {   // the robot-based entry points are the same code
            float T2[16];
            double T3[16];
            wt_fk_f32(&r, qf[k].data(), T2);
            wt_fk_f64(&r, q[k].data(), T3);
            for (int i = 0; i < 16; ++i)
                if (T2[i] != T32[i] || T3[i] != T64[i]) die("%s: wt_fk and wt_kin_fk differ", name);
        }
        for (int i = 0; i < 16; ++i) e_fk = std::max(e_fk, std::fabs(T32[i] - Tk[i]));
        e_fk64 = std::max(e_fk64, maxdiff(T64, Tk, 16));
        KDL::Jacobian JK(n);
        if (kjac.JntToJac(kq[k], JK) < 0) die("KDL Jacobian");
        wt_kin_jacobian_f32(&k32, qf[k].data(), J32, nullptr);
        wt_kin_jacobian_f64(&k64, q[k].data(), J64, nullptr);
        for (int row = 0; row < 6; ++row)
            for (int j = 0; j < n; ++j) {
                e_j = std::max(e_j, std::fabs(J32[row * n + j] - JK(row, j)));
                e_j64 = std::max(e_j64, std::fabs(J64[row * n + j] - JK(row, j)));
            }
        KDL::JntArray tk(n), ck(n), gk(n);
        KDL::JntSpaceInertiaMatrix Mk(n);
        if (krne.CartToJnt(kq[k], kqd[k], kqdd[k], fext, tk) < 0 || kdp.JntToMass(kq[k], Mk) < 0 ||
            kdp.JntToCoriolis(kq[k], kqd[k], ck) < 0 || kdp.JntToGravity(kq[k], gk) < 0)
            die("KDL dynamics");
        float t32[6], M32[36], c32[6], g32[6];
        double t64[6], M64[36], c64[6], g64[6];
        wt_dyn_rnea_f32(&m32, qf[k].data(), qdf[k].data(), qddf[k].data(), t32);
        wt_dyn_rnea_f64(&m64, q[k].data(), qd[k].data(), qdd[k].data(), t64);
        wt_dyn_mass_f32(&m32, qf[k].data(), M32);
        wt_dyn_mass_f64(&m64, q[k].data(), M64);
        wt_dyn_coriolis_f32(&m32, qf[k].data(), qdf[k].data(), c32);
        wt_dyn_gravity_f32(&m32, qf[k].data(), g32);
        wt_dyn_coriolis_f64(&m64, q[k].data(), qd[k].data(), c64);
        wt_dyn_gravity_f64(&m64, q[k].data(), g64);
        double scale = 1;
        for (int i = 0; i < n; ++i) scale = std::max(scale, std::fabs(tk(i)));
        for (int i = 0; i < n; ++i) {
            e_t = std::max(e_t, std::fabs(t32[i] - tk(i)) / scale);
            e_t64 = std::max(e_t64, std::fabs(t64[i] - tk(i)) / scale);
            e_c = std::max(e_c, std::max(std::fabs(c32[i] - ck(i)), std::fabs(c64[i] - ck(i))) / scale);
            e_g = std::max(e_g, std::max(std::fabs(g32[i] - gk(i)), std::fabs(g64[i] - gk(i))) / scale);
            for (int j = 0; j < n; ++j) {
                e_m = std::max(e_m, std::fabs(M32[i * n + j] - Mk(i, j)) / (1 + std::fabs(Mk(i, i))));
                e_m64 = std::max(e_m64, std::fabs(M64[i * n + j] - Mk(i, j)) / (1 + std::fabs(Mk(i, i))));
            }
        }
    }
    std::printf("  %s: agreement with KDL over %d states: FK %.1e (f64 %.1e), J %.1e (%.1e), RNEA %.1e (%.1e) "
                "of |tau|, M %.1e (%.1e), c %.1e, G %.1e\n",
                name, N, e_fk, e_fk64, e_j, e_j64, e_t, e_t64, e_m, e_m64, e_c, e_g);
    if (e_fk > 2e-6 || e_j > 5e-6 || e_t > 2e-5 || e_m > 2e-5 || e_c > 2e-5 || e_g > 2e-5 || e_fk64 > 1e-12 ||
        e_j64 > 1e-12 || e_t64 > 1e-10 || e_m64 > 1e-10)
        die("%s: weldtrack and KDL disagree (bounds: f32 FK 2e-6, J 5e-6, dynamics 2e-5 relative; f64 1e-12 / 1e-10)", name);

    // ---- timing
    auto fk32 = [&]() { double s = 0; float T[16]; for (int k = 0; k < N; ++k) { wt_kin_fk_f32(&k32, qf[k].data(), T); s += T[3]; } return s; };
    auto fk64 = [&]() { double s = 0; double T[16]; for (int k = 0; k < N; ++k) { wt_kin_fk_f64(&k64, q[k].data(), T); s += T[3]; } return s; };
    auto fkk = [&]() { double s = 0; KDL::Frame F; for (int k = 0; k < N; ++k) { kfk.JntToCart(kq[k], F); s += F.p(0); } return s; };
    auto j32 = [&]() { double s = 0; float J[36]; for (int k = 0; k < N; ++k) { wt_kin_jacobian_f32(&k32, qf[k].data(), J, nullptr); s += J[0]; } return s; };
    auto j64 = [&]() { double s = 0; double J[36]; for (int k = 0; k < N; ++k) { wt_kin_jacobian_f64(&k64, q[k].data(), J, nullptr); s += J[0]; } return s; };
    KDL::Jacobian JK(n);
    auto jk = [&]() { double s = 0; for (int k = 0; k < N; ++k) { kjac.JntToJac(kq[k], JK); s += JK(0, 0); } return s; };
    auto r32 = [&]() { double s = 0; float t[6]; for (int k = 0; k < N; ++k) { wt_dyn_rnea_f32(&m32, qf[k].data(), qdf[k].data(), qddf[k].data(), t); s += t[0]; } return s; };
    auto r64 = [&]() { double s = 0; double t[6]; for (int k = 0; k < N; ++k) { wt_dyn_rnea_f64(&m64, q[k].data(), qd[k].data(), qdd[k].data(), t); s += t[0]; } return s; };
    KDL::JntArray tk(n);
    auto rk = [&]() { double s = 0; for (int k = 0; k < N; ++k) { krne.CartToJnt(kq[k], kqd[k], kqdd[k], fext, tk); s += tk(0); } return s; };
    auto mm32 = [&]() { double s = 0; float M[36]; for (int k = 0; k < N; ++k) { wt_dyn_mass_f32(&m32, qf[k].data(), M); s += M[0]; } return s; };
    auto mm64 = [&]() { double s = 0; double M[36]; for (int k = 0; k < N; ++k) { wt_dyn_mass_f64(&m64, q[k].data(), M); s += M[0]; } return s; };
    KDL::JntSpaceInertiaMatrix Mk(n);
    auto mk = [&]() { double s = 0; for (int k = 0; k < N; ++k) { kdp.JntToMass(kq[k], Mk); s += Mk(0, 0); } return s; };
    auto c32 = [&]() { double s = 0; float c[6]; for (int k = 0; k < N; ++k) { wt_dyn_coriolis_f32(&m32, qf[k].data(), qdf[k].data(), c); s += c[0]; } return s; };
    auto c64 = [&]() { double s = 0; double c[6]; for (int k = 0; k < N; ++k) { wt_dyn_coriolis_f64(&m64, q[k].data(), qd[k].data(), c); s += c[0]; } return s; };
    KDL::JntArray ck(n);
    auto ckd = [&]() { double s = 0; for (int k = 0; k < N; ++k) { kdp.JntToCoriolis(kq[k], kqd[k], ck); s += ck(0); } return s; };
    auto g32 = [&]() { double s = 0; float c[6]; for (int k = 0; k < N; ++k) { wt_dyn_gravity_f32(&m32, qf[k].data(), c); s += c[0]; } return s; };
    auto g64 = [&]() { double s = 0; double c[6]; for (int k = 0; k < N; ++k) { wt_dyn_gravity_f64(&m64, q[k].data(), c); s += c[0]; } return s; };
    auto gkd = [&]() { double s = 0; for (int k = 0; k < N; ++k) { kdp.JntToGravity(kq[k], ck); s += ck(0); } return s; };

    struct Op { const char *op; std::function<double()> a, b, k; };
    const Op ops[] = {
        { "fk", fk32, fk64, fkk },           { "jacobian", j32, j64, jk },      { "rnea", r32, r64, rk },
        { "mass", mm32, mm64, mk },          { "coriolis", c32, c64, ckd },     { "gravity", g32, g64, gkd },
    };
    for (const Op &o : ops) {
        const Timing t1 = time_pair(o.a, o.k, N);
        const Timing t2 = time_pair(o.b, o.k, N);
        add_row(name, o.op, t1.a_ns, t2.a_ns, 0.5 * (t1.b_ns + t2.b_ns));
    }
}

// ------------------------------------------------------------------ IK checks

static void pose_err(const wt_robot &r, const double q[], const double Tt[16], double *ep, double *er)
{
    double T[16];
    wt_fk_f64(&r, q, T);
    *ep = std::sqrt((T[3] - Tt[3]) * (T[3] - Tt[3]) + (T[7] - Tt[7]) * (T[7] - Tt[7]) + (T[11] - Tt[11]) * (T[11] - Tt[11]));
    double E[16] = { 0 };
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            for (int c = 0; c < 3; ++c) E[4 * a + b] += Tt[4 * a + c] * T[4 * b + c];
    E[15] = 1;
    double rv[3];
    wt_rotvec_from_tf_f64(E, rv);
    *er = std::sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
}

static bool in_limits(const wt_robot &r, const double q[])
{
    for (int i = 0; i < r.n; ++i)
        if (q[i] < r.j[i].q_min || q[i] > r.j[i].q_max) return false;
    return true;
}

// A revolute answer outside the limits shifted by whole turns into them (the same pose).
static void wrap_into_limits(const wt_robot &r, double q[])
{
    for (int i = 0; i < r.n; ++i) {
        if (r.j[i].type != WT_JOINT_REVOLUTE) continue;
        while (q[i] > r.j[i].q_max && q[i] - 2 * M_PI >= r.j[i].q_min) q[i] -= 2 * M_PI;
        while (q[i] < r.j[i].q_min && q[i] + 2 * M_PI <= r.j[i].q_max) q[i] += 2 * M_PI;
    }
}

static const double TOL_P = 1e-5, TOL_R = 1e-5, CAP_NS = 5e6;

struct ColdStats {
    int ok = 0, n = 0;
    std::vector<double> t_ns;
    void add(bool good, double t)
    {
        ++n;
        t_ns.push_back(t);
        if (good && t <= CAP_NS) ++ok;
    }
    double rate() const { return n ? (double)ok / n : 0; }
    double mean() const
    {
        double s = 0;
        for (double t : t_ns) s += t;
        return t_ns.empty() ? 0 : s / (double)t_ns.size();
    }
};

struct ColdResult {
    ColdStats ours_r[2], ours_nr[2], nrjl[2], lma[2]; // [0] fixed seed, [1] random seeds
};

static ColdResult bench_ik_cold(const wt_robot &r)
{
    const int n = r.n, N = 1000;
    Rng g(0x1CC01Du), gs(0x5EED5u);
    KDL::Chain kc = kin_chain(r);
    KDL::JntArray qmin(n), qmax(n);
    for (int i = 0; i < n; ++i) { qmin(i) = r.j[i].q_min; qmax(i) = r.j[i].q_max; }
    KDL::ChainFkSolverPos_recursive kfk(kc);
    KDL::ChainIkSolverVel_pinv kvel(kc);
    KDL::ChainIkSolverPos_NR_JL knrjl(kc, qmin, qmax, kfk, kvel, WT_IK_MAX_ITER, 1e-7);
    KDL::ChainIkSolverPos_LMA klma(kc, 1e-8, WT_IK_MAX_ITER, 1e-15); // default weights (rotation 0.01): 1e-8 is < 1e-5 rad
    wt_ik_config with, without;
    wt_ik_default_config(&with);
    /* the float solver's criterion 20 % inside the 1e-5 m / 1e-5 rad that
     * the double check applies (its float FK is off by up to ~2e-6) */
    with.dls.tol_pos_m = with.dls.tol_rot_rad = 8e-6f;
    with.dls.max_iter = WT_IK_MAX_ITER; /* the cap is the 5 ms, for every solver */
    without = with;
    without.dls.restarts = 0;
    ColdResult R;
    for (int k = 0; k < N; ++k) {
        double qt[6], Tt[16];
        float Tf[16];
        for (int i = 0; i < n; ++i) qt[i] = (float)g.uni(r.j[i].q_min, r.j[i].q_max);
        wt_fk_f64(&r, qt, Tt);
        for (int i = 0; i < 16; ++i) Tf[i] = (float)Tt[i];
        for (int i = 0; i < 16; ++i) Tt[i] = Tf[i]; // the target both sides get
        KDL::Frame Fk(KDL::Rotation(Tt[0], Tt[1], Tt[2], Tt[4], Tt[5], Tt[6], Tt[8], Tt[9], Tt[10]),
                      KDL::Vector(Tt[3], Tt[7], Tt[11]));
        for (int sk = 0; sk < 2; ++sk) {
            double seed[6];
            float seedf[6];
            for (int i = 0; i < n; ++i) {
                seed[i] = sk == 0 ? r.j[i].q_home : (float)gs.uni(r.j[i].q_min, r.j[i].q_max);
                seedf[i] = (float)seed[i];
            }
            for (int w = 0; w < 2; ++w) {
                wt_ik_result res;
                const double t0 = cpu_ns();
                const wt_status st = wt_ik_dls_f32(&r, w ? &without.dls : &with.dls, Tf, seedf, &res, nullptr, 0);
                const double t = cpu_ns() - t0;
                double qa[6], ep, er;
                for (int i = 0; i < n; ++i) qa[i] = res.q[i];
                pose_err(r, qa, Tt, &ep, &er);
                const bool good = st == WT_OK && ep <= TOL_P && er <= TOL_R && in_limits(r, qa);
                (w ? R.ours_nr : R.ours_r)[sk].add(good, t);
                if (!good && std::getenv("KDL_BENCH_DEBUG"))
                    std::fprintf(stderr, "cold %d seed %d restarts %d: status %d, %.3g m %.3g rad, %d iterations, %.0f us\n", k,
                                 sk, !w, (int)st, ep, er, res.iterations, t * 1e-3);
            }
            KDL::JntArray qi(n), qo(n);
            for (int i = 0; i < n; ++i) qi(i) = seed[i];
            for (int w = 0; w < 2; ++w) {
                const double t0 = cpu_ns();
                const int rc = w ? klma.CartToJnt(qi, Fk, qo) : knrjl.CartToJnt(qi, Fk, qo);
                const double t = cpu_ns() - t0;
                double qa[6], ep, er;
                for (int i = 0; i < n; ++i) qa[i] = qo(i);
                wrap_into_limits(r, qa);
                pose_err(r, qa, Tt, &ep, &er);
                const bool good = rc >= 0 && ep <= TOL_P && er <= TOL_R && in_limits(r, qa);
                (w ? R.lma : R.nrjl)[sk].add(good, t);
            }
        }
    }
    return R;
}

// ------------------------------------------------------------------ IK along a seam

static wt_host_job g_hj;

static void prepare_job(const wt_robot_desc &d, const char *seam, const char *torch)
{
    wt_job_args a;
    std::memset(&a, 0, sizeof a);
    a.seam_spec = seam;
    a.torch_spec = torch;
    a.speed_m_s = 0.01;
    a.overlap_m = -1;
    char err[1024];
    wt_host_job_free(&g_hj);
    std::memset(&g_hj, 0, sizeof g_hj);
    if (wt_host_job_prepare(&g_hj, &d, &a, err, sizeof err)) die("job: %s", err);
    if (wt_host_job_check_reach(&g_hj, &d.robot, nullptr, err, sizeof err)) die("reach: %s", err);
}

struct WarmResult {
    double ours_ns, nrjl_ns, nr_ns;
    int points;
    double it_mean;
};

static WarmResult bench_ik_warm(const wt_robot_desc &d)
{
    const wt_robot &r = d.robot;
    const int n = r.n;
    prepare_job(d, "saddle R=0.1 r=0.05 angle=90", "work=45");
    wt_travel_f32 tr;
    if (wt_travel_plan_seam_f32(&tr, &g_hj.job.travel, g_hj.job.seam, g_hj.job.overlap_m) != WT_OK) die("travel plan");
    const int P = 4000; // 4 s of the weld at 1 kHz, from the start
    std::vector<std::array<float, 16>> Tf(P);
    for (int l = 0; l < P; ++l) {
        wt_travel_state_f32 ts;
        wt_seam_point_f32 pt;
        wt_torch_target_f32 tg;
        wt_travel_eval_f32(&tr, 1e-3f * (float)l, &ts);
        if (wt_seam_eval_f32(g_hj.job.seam, ts.s_m, &pt) != WT_OK ||
            wt_torch_target_at_f32(&pt, &g_hj.job.torch, ts.sd_m_s, ts.sdd_m_s2, nullptr, &tg) != WT_OK)
            die("seam target");
        std::memcpy(Tf[l].data(), tg.T, sizeof tg.T);
    }
    // the start: a cold solve, shared by every method
    wt_ik_config cold, track;
    wt_ik_default_config(&cold);
    wt_ik_tracking_config(&track, 4); // the controller's: tracking config, bound to the robot
    /* the float criterion 20 % inside the 1e-5 m / 1e-5 rad of the double
     * check below (the float FK is off by up to ~2e-6), as for the cold solves */
    track.dls.tol_pos_m = track.dls.tol_rot_rad = 8e-6f;
    if (wt_ik_config_bind(&track, &r) != WT_OK) die("bind");
    wt_ik_result res;
    if (wt_ik_dls_f32(&r, &cold.dls, Tf[0].data(), g_hj.job.q_start, &res, nullptr, 0) != WT_OK) die("start solve");
    double q0[6];
    for (int i = 0; i < n; ++i) q0[i] = res.q[i];
    KDL::Chain kc = kin_chain(r);
    KDL::JntArray qmin(n), qmax(n);
    for (int i = 0; i < n; ++i) { qmin(i) = r.j[i].q_min; qmax(i) = r.j[i].q_max; }
    KDL::ChainFkSolverPos_recursive kfk(kc);
    KDL::ChainIkSolverVel_pinv kvel(kc);
    KDL::ChainIkSolverPos_NR_JL knrjl(kc, qmin, qmax, kfk, kvel, 100, 1e-7);
    KDL::ChainIkSolverPos_NR knr(kc, kfk, kvel, 100, 1e-7);
    std::vector<KDL::Frame> Fk(P);
    std::vector<std::array<double, 16>> Td(P);
    for (int l = 0; l < P; ++l) {
        const float *T = Tf[l].data();
        Fk[l] = KDL::Frame(KDL::Rotation(T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]), KDL::Vector(T[3], T[7], T[11]));
        for (int i = 0; i < 16; ++i) Td[l][i] = T[i];
    }
    long iters = 0;
    auto ours = [&](bool check) {
        wt_ik_path p;
        float qs[6];
        for (int i = 0; i < n; ++i) qs[i] = (float)q0[i];
        wt_ik_path_start(&p, n, qs);
        double s = 0;
        iters = 0;
        for (int l = 1; l < P; ++l) {
            wt_ik_result rr;
            const wt_status st = wt_ik_path_step(&p, &r, &track, 1e-3f, Tf[l].data(), nullptr, &rr, nullptr, 0);
            iters += rr.iterations;
            if (check) {
                double qa[6], ep, er;
                for (int i = 0; i < n; ++i) qa[i] = rr.q[i];
                pose_err(r, qa, Td[l].data(), &ep, &er);
                if (st != WT_OK || ep > TOL_P || er > TOL_R)
                    die("weldtrack warm IK at point %d: status %d, %.2e m, %.2e rad", l, (int)st, ep, er);
            }
            s += rr.q[0];
        }
        return s;
    };
    auto kdl = [&](bool jl, bool check) {
        KDL::JntArray q1(n), q2(n), qp(n), qo(n);
        for (int i = 0; i < n; ++i) q1(i) = q2(i) = q0[i];
        double s = 0;
        for (int l = 1; l < P; ++l) {
            for (int i = 0; i < n; ++i) qp(i) = l >= 2 ? 2 * q1(i) - q2(i) : q1(i); // eq. 19, equal intervals
            const int rc = jl ? knrjl.CartToJnt(qp, Fk[l], qo) : knr.CartToJnt(qp, Fk[l], qo);
            if (check) {
                double qa[6], ep, er;
                for (int i = 0; i < n; ++i) qa[i] = qo(i);
                pose_err(r, qa, Td[l].data(), &ep, &er);
                if (rc < 0 || ep > TOL_P || er > TOL_R)
                    die("KDL %s warm IK at point %d: rc %d, %.2e m, %.2e rad", jl ? "NR_JL" : "NR", l, rc, ep, er);
            }
            q2 = q1;
            q1 = qo;
            s += qo(0);
        }
        return s;
    };
    ours(true);
    const double it_mean = (double)iters / (P - 1);
    kdl(true, true);
    kdl(false, true);
    const int reps = g_reps;
    g_reps = std::max(5, reps / 4);
    const Timing a = time_pair([&]() { return ours(false); }, [&]() { return kdl(true, false); }, P - 1);
    const Timing b = time_pair([&]() { return ours(false); }, [&]() { return kdl(false, false); }, P - 1);
    g_reps = reps;
    return { 0.5 * (a.a_ns + b.a_ns), a.b_ns, b.b_ns, P - 1, it_mean };
}

// ------------------------------------------------------------------ the control cycle on the host

struct CycleResult {
    double p50_us, p99_us, max_us;
    int cycles;
};

// The controller's execution clock for this benchmark: CLOCK_MONOTONIC (a
// vDSO read, ~30 ns). hal/sim's own perf clock is the thread's CPU time,
// which on this VM is a system call of ~1.4 us per read — two reads per
// cycle would be measured as part of the cycle. Preemption shows in p99 and
// max, not in p50.
static int mono_perf_ns(void *ctx, uint64_t *t)
{
    (void)ctx;
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    *t = (uint64_t)ts.tv_sec * 1000000000ull + (uint64_t)ts.tv_nsec;
    return 0;
}

static CycleResult bench_cycle(const char *robot, const char *seam, const char *torch)
{
    wt_robot_desc d;
    char err[1024];
    if (wt_robot_preset(robot, &d, err, sizeof err)) die("%s", err);
    prepare_job(d, seam, torch);
    wt_sim_config sc;
    wt_sim_config_default(&sc);
    wt_sim *sim;
    if (wt_sim_create(&d, &sc, &sim, err, sizeof err) < 0) die("sim: %s", err);
    static hal_sim_ctx hs;
    hal_sim_init(&hs, sim);
    static hal_ops ops;
    ops = hal_sim_ops;
    ops.perf_ns = mono_perf_ns;
    hal_t hal = { &ops, &hs };
    static wt_ctl ctl;
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    cfg.deadline_s = 1.0f; // a loaded machine must not fault the benchmark
    if (wt_ctl_init(&ctl, &d.robot, &cfg) != WT_OK) die("ctl init");
    const hal_command en = { HAL_CMD_ENABLE, 1, nullptr };
    hal_sim_push(&hs, &en);
    std::vector<double> us;
    int started = 0;
    for (long k = 0; k < 200000 && us.size() < 4000; ++k) {
        const int weld0 = ctl.state == WT_CTL_TRACKING && ctl.phase == WT_PH_WELD;
        wt_ctl_step(&ctl, &hal);
        const wt_ctl_status *st = wt_ctl_get_status(&ctl);
        if (!started && st->state == WT_CTL_READY) {
            const hal_command sc2 = { HAL_CMD_START, 2, &g_hj.job };
            hal_sim_push(&hs, &sc2);
            started = 1;
        }
        if (st->state == WT_CTL_FAULT || (started && st->state == WT_CTL_READY && st->reason != WT_R_NONE))
            die("%s: the weld failed: %s", robot, wt_ctl_reason_str(st->reason));
        if (weld0 && st->state == WT_CTL_TRACKING && st->phase == WT_PH_WELD) us.push_back(st->exec_last_us);
        hal.ops->wait_period(hal.ctx);
    }
    wt_sim_destroy(sim);
    if (us.size() < 4000) die("%s: only %zu weld cycles", robot, us.size());
    return { pct(us, 0.5), pct(us, 0.99), pct(us, 1.0), (int)us.size() };
}

// ------------------------------------------------------------------ main

int main(int argc, char **argv)
{
    const char *json = nullptr, *only = nullptr;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--json") && i + 1 < argc) json = argv[++i];
        else if (!std::strcmp(argv[i], "--quick")) g_reps = 7;
        else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
        else { std::fprintf(stderr, "usage: kdl_bench [--json PATH] [--quick] [--only model|warm|cold|cycle]\n"); return 2; }
    }
    if (only) {
        const std::string o = only;
        if (o == "model") { bench_model("ur5"); bench_model("rtt"); }
        else if (o == "warm" || o == "cold") {
            wt_robot_desc d;
            char e[512];
            if (wt_robot_preset("ur5", &d, e, sizeof e)) die("%s", e);
            if (o == "warm") {
                const WarmResult W = bench_ik_warm(d);
                std::printf("ik warm: weldtrack %.3f us (%.2f it), NR_JL %.3f us, NR %.3f us\n", W.ours_ns * 1e-3, W.it_mean,
                            W.nrjl_ns * 1e-3, W.nr_ns * 1e-3);
            } else {
                const ColdResult C = bench_ik_cold(d.robot);
                std::printf("ik cold (fixed / random seed): restarts %.3f / %.3f, none %.3f / %.3f, NR_JL %.3f / %.3f, "
                            "LMA %.3f / %.3f; mean us %.1f / %.1f / %.1f / %.1f\n",
                            C.ours_r[0].rate(), C.ours_r[1].rate(), C.ours_nr[0].rate(), C.ours_nr[1].rate(),
                            C.nrjl[0].rate(), C.nrjl[1].rate(), C.lma[0].rate(), C.lma[1].rate(), 1e-3 * C.ours_r[1].mean(),
                            1e-3 * C.ours_nr[1].mean(), 1e-3 * C.nrjl[1].mean(), 1e-3 * C.lma[1].mean());
            }
        } else if (o == "cycle") {
            const CycleResult cr = bench_cycle("rtt", "helix R=0.05 b=0.01 turns=2", nullptr);
            const CycleResult cu = bench_cycle("ur5", "saddle R=0.1 r=0.05 angle=90", "work=45");
            std::printf("host cycle: rtt p50 %.2f p99 %.2f us; ur5 p50 %.2f p99 %.2f us\n", cr.p50_us, cr.p99_us, cu.p50_us,
                        cu.p99_us);
        } else { std::fprintf(stderr, "kdl_bench: --only model|warm|cold|cycle\n"); return 2; }
        return 0;
    }
    std::printf("weldtrack vs Orocos KDL %s (ns per call, medians of %d interleaved repetitions, thread CPU time;\n"
                "ratio < 1: weldtrack faster; the machine may be shared: +-30 %% between runs)\n",
                KDL_VERSION_STRING, g_reps);
    std::printf("  %-5s %-10s %9s %9s %9s   %6s  %6s\n", "robot", "op", "wt f32", "wt f64", "KDL", "f32/K", "f64/K");
    bench_model("ur5");
    bench_model("rtt");

    wt_robot_desc ur5;
    char err[512];
    if (wt_robot_preset("ur5", &ur5, err, sizeof err)) die("%s", err);
    const WarmResult W = bench_ik_warm(ur5);
    std::printf("\n  IK warm, ur5 along the demo saddle at 1 kHz (%d points, eq. 19 predictor; weldtrack %.2f iterations "
                "per point):\n    weldtrack %.2f us, KDL NR_JL %.2f us, KDL NR %.2f us per solve; ratio to NR_JL %.3f, to NR %.3f\n",
                W.points, W.it_mean, W.ours_ns * 1e-3, W.nrjl_ns * 1e-3, W.nr_ns * 1e-3, W.ours_ns / W.nrjl_ns,
                W.ours_ns / W.nr_ns);
    const ColdResult C = bench_ik_cold(ur5.robot);
    std::printf("\n  IK cold, ur5, 1000 random reachable poses; success within 1e-5 m, 1e-5 rad, limits, 5 ms:\n");
    std::printf("    %-28s %12s %12s %12s %12s\n", "solver", "fixed seed", "random seed", "mean us", "median us");
    auto cold_line = [](const char *nm, const ColdStats *s) {
        std::printf("    %-28s %11.1f%% %11.1f%% %12.1f %12.1f\n", nm, 100 * s[0].rate(), 100 * s[1].rate(),
                    1e-3 * s[1].mean(), 1e-3 * median(s[1].t_ns));
    };
    cold_line("weldtrack (16 restarts)", C.ours_r);
    cold_line("weldtrack (no restarts)", C.ours_nr);
    cold_line("KDL NR_JL", C.nrjl);
    cold_line("KDL LMA", C.lma);
    const double cold_ratio = C.ours_r[1].mean() / C.nrjl[1].mean();
    const double cold_ratio_lma = C.ours_r[1].mean() / C.lma[1].mean();

    std::printf("\n  the control cycle on the host (in process with the simulator; weld cycles; CLOCK_MONOTONIC):\n");
    const CycleResult cr = bench_cycle("rtt", "helix R=0.05 b=0.01 turns=2", nullptr);
    std::printf("    rtt helix:  p50 %.2f us, p99 %.2f us, max %.1f us (%d cycles)\n", cr.p50_us, cr.p99_us, cr.max_us, cr.cycles);
    const CycleResult cu = bench_cycle("ur5", "saddle R=0.1 r=0.05 angle=90", "work=45");
    std::printf("    ur5 saddle: p50 %.2f us, p99 %.2f us, max %.1f us (%d cycles)\n", cu.p50_us, cu.p99_us, cu.max_us, cu.cycles);

    if (json) {
        FILE *f = std::fopen(json, "w");
        if (!f) die("cannot write %s", json);
        auto row = [](const char *robot, const char *op) -> const Row * {
            for (const Row &r : g_rows)
                if (r.robot == robot && r.op == op) return &r;
            return nullptr;
        };
        std::fprintf(f, "{\n  \"kdl_version\": \"%s\",\n  \"kdl_ratio\": {", KDL_VERSION_STRING);
        const char *ops[] = { "fk", "jacobian", "rnea", "mass", "coriolis", "gravity" };
        for (const char *op : ops) {
            const Row *r = row("ur5", op);
            std::fprintf(f, "\"%s\": %.4f, ", op, r->ours_ns / r->kdl_ns);
        }
        std::fprintf(f, "\"ik_warm\": %.4f, \"ik_warm_nr\": %.4f, \"ik_cold\": %.4f, \"ik_cold_lma\": %.4f},\n",
                     W.ours_ns / W.nrjl_ns, W.ours_ns / W.nr_ns, cold_ratio, cold_ratio_lma);
        std::fprintf(f, "  \"kdl_ns\": {");
        for (size_t i = 0; i < g_rows.size(); ++i) {
            const Row &r = g_rows[i];
            std::fprintf(f, "%s\"%s_%s\": {\"wt_f32\": %.1f, \"wt_f64\": %.1f, \"kdl\": %.1f, \"ratio\": %.4f, \"ratio_f64\": %.4f}",
                         i ? ", " : "", r.robot.c_str(), r.op.c_str(), r.ours_ns, r.ours64_ns, r.kdl_ns, r.ours_ns / r.kdl_ns,
                         r.ours64_ns / r.kdl_ns);
        }
        std::fprintf(f, "},\n  \"ik_warm_us\": %.4f,\n  \"ik_warm\": {\"points\": %d, \"iterations_mean\": %.3f, "
                        "\"kdl_nr_jl_us\": %.4f, \"kdl_nr_us\": %.4f},\n",
                     W.ours_ns * 1e-3, W.points, W.it_mean, W.nrjl_ns * 1e-3, W.nr_ns * 1e-3);
        std::fprintf(f, "  \"ik_cold_success\": {\"restarts\": %.4f, \"no_restarts\": %.4f, \"restarts_fixed_seed\": %.4f, "
                        "\"no_restarts_fixed_seed\": %.4f, \"kdl_nr_jl\": %.4f, \"kdl_lma\": %.4f, "
                        "\"kdl_nr_jl_fixed_seed\": %.4f, \"kdl_lma_fixed_seed\": %.4f},\n",
                     C.ours_r[1].rate(), C.ours_nr[1].rate(), C.ours_r[0].rate(), C.ours_nr[0].rate(), C.nrjl[1].rate(),
                     C.lma[1].rate(), C.nrjl[0].rate(), C.lma[0].rate());
        std::fprintf(f, "  \"ik_cold_us\": {\"restarts_mean\": %.2f, \"no_restarts_mean\": %.2f, \"kdl_nr_jl_mean\": %.2f, "
                        "\"kdl_lma_mean\": %.2f},\n",
                     1e-3 * C.ours_r[1].mean(), 1e-3 * C.ours_nr[1].mean(), 1e-3 * C.nrjl[1].mean(), 1e-3 * C.lma[1].mean());
        std::fprintf(f, "  \"host_cycle_us\": {\"rtt\": {\"p50\": %.3f, \"p99\": %.3f}, \"ur5\": {\"p50\": %.3f, \"p99\": %.3f}}\n}\n",
                     cr.p50_us, cr.p99_us, cu.p50_us, cu.p99_us);
        std::fclose(f);
        std::printf("\nwrote %s\n", json);
    }
    return 0;
}
