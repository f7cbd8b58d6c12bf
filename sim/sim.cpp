// sim.cpp — the simulated arm (see sim.h and docs/sim.md).
//
// ODE (double precision) integrates the bodies; this file builds them from
// the robot file, adds the motor circuits, the joint-space rows (stops,
// Coulomb friction, viscous friction + reflected rotor inertia), the tool
// contact, the sensors and the clocks.

#include "sim.h"

#include <ode/ode.h>

#include <Eigen/Dense>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <mutex>
#include <new>
#include <vector>

#include "wt_kin.h"
#include "wt_linalg.h"

#ifndef dDOUBLE
#error "the simulator needs ODE built in double precision (dDOUBLE)"
#endif
static_assert(sizeof(dReal) == sizeof(double), "ODE must be double precision");

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kTwoPi = 2.0 * M_PI;

std::once_flag g_ode_once;

void ode_init()
{
    std::call_once(g_ode_once, [] { dInitODE2(0); });
    dAllocateODEDataForThread(dAllocateMaskAll);
}

// Mass properties in some body frame: mass, COM, inertia about the COM.
struct MassProps {
    double m = 0;
    Vec3 c = Vec3::Zero();
    Mat3 I = Mat3::Zero();
};

MassProps from_inertial(const wt_inertial &in)
{
    MassProps p;
    p.m = in.mass_kg;
    p.c = Vec3(in.com_m[0], in.com_m[1], in.com_m[2]);
    const float *t = in.inertia_kg_m2; // Ixx Iyy Izz Ixy Ixz Iyz (tensor elements)
    p.I << t[0], t[3], t[4], t[3], t[1], t[5], t[4], t[5], t[2];
    return p;
}

// Inertia of a point mass m at offset r about the origin (parallel-axis term).
Mat3 steiner(double m, const Vec3 &r) { return m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose()); }

// Two rigidly joined bodies, both expressed in the same frame.
MassProps combine(const MassProps &a, const MassProps &b)
{
    MassProps s;
    s.m = a.m + b.m;
    if (s.m <= 0) { // massless (an inertia without mass is still kept)
        s.c = a.c;
        s.I = a.I + b.I;
        return s;
    }
    s.c = (a.m * a.c + b.m * b.c) / s.m;
    s.I = a.I + steiner(a.m, a.c - s.c) + b.I + steiner(b.m, b.c - s.c);
    return s;
}

// What ODE can take: m > 0, I positive definite (see sim.h).
MassProps regularize(MassProps p)
{
    if (p.m < WT_SIM_MIN_MASS_KG) p.m = WT_SIM_MIN_MASS_KG;
    const double floor_I = 0.4 * p.m * WT_SIM_MIN_RADIUS_M * WT_SIM_MIN_RADIUS_M;
    Eigen::SelfAdjointEigenSolver<Mat3> es(p.I);
    const double lmin = es.eigenvalues().minCoeff();
    if (lmin < floor_I) p.I += (floor_I - lmin) * Mat3::Identity();
    return p;
}

bool finite_all(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

// Row-major 4x4 helpers.
Mat3 rot_of(const double T[16])
{
    Mat3 R;
    R << T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10];
    return R;
}
Vec3 pos_of(const double T[16]) { return Vec3(T[3], T[7], T[11]); }

void set_body_rotation(dBodyID b, const Mat3 &R)
{
    dMatrix3 m;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) m[4 * r + c] = R(r, c);
        m[4 * r + 3] = 0;
    }
    dBodySetRotation(b, m);
}

Mat3 body_rotation(dBodyID b)
{
    const dReal *m = dBodyGetRotation(b);
    Mat3 R;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = m[4 * r + c];
    return R;
}

Vec3 v3(const dReal *p) { return Vec3(p[0], p[1], p[2]); }

// Seeded PRNG (splitmix64) and normal deviates (Box–Muller, one per call).
struct Rng {
    uint64_t s = 1;
    uint64_t next()
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform01() { return ((double)(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0); } // (0, 1)
    double normal()
    {
        const double u1 = uniform01(), u2 = uniform01();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
    }
};

// The armature circuit L di/dt = u − R i − ke·w(t) over one step of length h
// for a rotor speed w that ramps linearly from w0 to the (unknown) w1: exact
// for that input (docs/sim.md, "Motor and gear"). With dw = w1 − w0:
//     mean current  ī  = ibar0 − kbar·dw,    end current  i(h) = i1_0 − k1·dw
// so the motor force gear·kM·ī is affine in the end-of-step joint rate, and
// its dw part goes into the implicit joint row. x = hR/L; φ = (1 − e^−x)/x is
// the mean of e^(−t/τe) over the step; a1 = 1 − φ and am = 1/2 − a1/x are the
// end value and mean of the unit ramp response (in units of h·slope). They
// depend only on h, R, L (and D), so they are computed once per joint.
struct ArmCoef {
    double e = 0, phi = 0, kbar = 0, k1 = 0; // kbar = am·ke/R, k1 = a1·ke/R
    double kt = 0, ke = 0, cm = 0;           // cm = kt·kbar, the row's motor damping
};

ArmCoef armature_coef(const wt_motor &m, double h, double D)
{
    ArmCoef a;
    const double R = m.R_ohm, L = m.L_H;
    a.kt = (double)m.gear * m.kM_Nm_per_A;
    a.ke = (double)m.gear * m.kw_V_s_per_rad;
    double a1, am;
    if (L > 0) {
        const double x = h * R / L;
        a.e = std::exp(-x);
        if (x < 1e-2) { // series: 1 − φ and 1/2 − (1 − φ)/x cancel digits for small x
            const double x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x;
            a1 = x / 2 - x2 / 6 + x3 / 24 - x4 / 120 + x5 / 720;
            am = x / 6 - x2 / 24 + x3 / 120 - x4 / 720 + x5 / 5040;
            a.phi = 1 - a1;
        } else {
            a.phi = -std::expm1(-x) / x;
            a1 = 1 - a.phi;
            am = 0.5 - a1 / x;
        }
    } else {
        // L = 0: i = (u − ke·w)/R at every instant. The ramp's mean is the
        // trapezoidal rule (am = 1/2), which for a back-EMF damping kt·ke/R
        // much stiffer than the joint's inertia (h·kt·ke/R > D) would ring;
        // then use the end-of-step speed alone (implicit Euler, am = 1).
        a.e = 0;
        a.phi = 0;
        a1 = 1;
        am = a.kt * a.ke / R * h > D ? 1.0 : 0.5;
    }
    a.kbar = am * a.ke / R;
    a.k1 = a1 * a.ke / R;
    a.cm = a.kt * a.kbar;
    return a;
}

// The step's explicit parts: ī and i(h) for dw = 0.
struct Armature {
    double ibar0 = 0, i1_0 = 0;
};

Armature armature_step(const ArmCoef &a, double u, double R, double i0, double w0)
{
    const double y0 = (u - a.ke * w0) / R; // the current the circuit tends to at speed w0
    Armature r;
    r.ibar0 = y0 + (i0 - y0) * a.phi;
    r.i1_0 = y0 + (i0 - y0) * a.e;
    return r;
}

// Set an ODE joint parameter only when it changes (the setters are not free
// and most rows keep their parameters from step to step).
inline void amotor_param(dJointID j, int param, double x, double &cache)
{
    if (x != cache) { // NaN-initialised: the first call always sets
        dJointSetAMotorParam(j, param, x);
        cache = x;
    }
}

inline void lmotor_param(dJointID j, int param, double x, double &cache)
{
    if (x != cache) {
        dJointSetLMotorParam(j, param, x);
        cache = x;
    }
}

void set_err(char *err, size_t len, const char *fmt, const char *a = "", double x = 0)
{
    if (err && len) snprintf(err, len, fmt, a, x);
}

} // namespace

struct wt_sim {
    wt_robot_desc desc;
    wt_sim_config cfg;
    int n = 0;
    long spp = 10; // physics steps per control period

    // ODE objects (rebuilt by build())
    dWorldID world = nullptr;
    dJointGroupID contacts = nullptr;
    dBodyID link[WT_MAX_JOINTS] = {};
    dBodyID ee = nullptr;               // torch + payload body (null if merged or massless)
    dJointID joint[WT_MAX_JOINTS] = {}; // hinge / slider
    dJointID rows[WT_MAX_JOINTS] = {};  // AMotor (revolute: stop, damper) / LMotor (damper)
    dJointID coul[WT_MAX_JOINTS] = {};  // AMotor / LMotor with the Coulomb row alone (its own feedback)
    dJointFeedback coul_fb[WT_MAX_JOINTS] = {};
    double q_stick[WT_MAX_JOINTS] = {}; // stiction anchor (see step_once)
    double w_rotor[WT_MAX_JOINTS] = {}; // rotor speed, joint side (see step_once)
    bool slipping[WT_MAX_JOINTS] = {};  // the Coulomb force was at its bound in the last step
    // Per joint, constant for the world (set by build()): armature coefficients,
    // the implicit row's coefficients, and the last values given to ODE.
    ArmCoef armc[WT_MAX_JOINTS];
    bool motor_on[WT_MAX_JOINTS] = {};  // a motor circuit is simulated
    double kv[WT_MAX_JOINTS] = {}, theta_kv[WT_MAX_JOINTS] = {}, row_cw[WT_MAX_JOINTS] = {},
           row_ctot[WT_MAX_JOINTS] = {};
    double row_vel[WT_MAX_JOINTS] = {};                           // cache: damper row target
    double coul_fmax[WT_MAX_JOINTS] = {}, coul_vel[WT_MAX_JOINTS] = {}; // cache: Coulomb row
    bool coul_enabled[WT_MAX_JOINTS] = {};
    bool stop_mode[WT_MAX_JOINTS] = {}; // on a stop: the stop row is on (see build)
    uint32_t brake_mask = 0;            // engaged holding brakes (bit k = joint k+1)
    double brake_hold[WT_MAX_JOINTS] = {}; // their holding torque | force (cfg, automatic values resolved)
    dJointID eefix = nullptr;
    dJointFeedback fb{};
    // Cylindrical base (cfg.cylindrical_base, see build()): joints 1 and 2
    // are one ODE piston, joint[0] == joint[1], link[0] is null and link 1's
    // axial inertia is in link[1]'s body. Link 1's gravity moment about the
    // axis: its mass and its COM from the axis point in link[1]'s body frame.
    bool fold = false;
    bool fold_moment = false; // that moment can be non-zero (COM off the axis, gravity not along it)
    double fold_m1 = 0;
    Vec3 fold_o0 = Vec3::Zero(), fold_r1 = Vec3::Zero();

    MassProps link_mp[WT_MAX_JOINTS]; // as simulated (regularised), frame of link i
    MassProps ee_mp;                  // flange frame
    dBodyID tip = nullptr;            // body carrying the TCP
    Vec3 tcp_in_tip = Vec3::Zero();   // TCP position in the tip body's frame
    Mat3 tcp_rot_in_tip = Mat3::Identity();

    wt_inertial payload{};

    // joint state
    double q[WT_MAX_JOINTS] = {}, qd[WT_MAX_JOINTS] = {}, qdd[WT_MAX_JOINTS] = {};
    double i_A[WT_MAX_JOINTS] = {}, u_V[WT_MAX_JOINTS] = {}, tau_ext[WT_MAX_JOINTS] = {};
    double tau_motor[WT_MAX_JOINTS] = {};
    double D[WT_MAX_JOINTS] = {}; // reflected rotor inertia as simulated

    // contact
    int has_wp = 0;
    wt_sim_workpiece wp{};
    int contact_now = 0;
    double depth = 0;
    Vec3 contact_n = Vec3::Zero();

    // sensors
    wt_sim_sensors frame{};
    int64_t frozen[WT_MAX_JOINTS] = {};
    int64_t enc_jump[WT_MAX_JOINTS] = {};   // wt_sim_set_encoder_jump
    uint32_t dropout_mask = 0;
    int frames_stop = 0;
    Rng rng;

    // time
    uint64_t steps = 0;
    uint64_t periods = 0;
    int rt_started = 0;
    struct timespec rt_next {};

    wt_sim_stats stats{};

    // plant-side sensors sampled at every period's end (wt_sim_add_period_hook)
    wt_sim_period_fn hook_fn[WT_SIM_MAX_HOOKS] = {};
    void *hook_user[WT_SIM_MAX_HOOKS] = {};
};

namespace {

const wt_joint &J(const wt_sim *s, int k) { return s->desc.robot.j[k]; }
bool has_motor(const wt_joint &j) { return j.motor.gear != 0.0f; }

// Joint k is a part of the cylindrical base's piston.
bool piston(const wt_sim *s, int k) { return s->fold && k < 2; }
// The body joint k moves and the one it moves against (null: the world).
dBodyID body_of(const wt_sim *s, int k) { return piston(s, k) ? s->link[1] : s->link[k]; }
dBodyID parent_of(const wt_sim *s, int k) { return (k == 0 || piston(s, k)) ? nullptr : s->link[k - 1]; }

// Joint k's axis in world now.
Vec3 joint_axis(const wt_sim *s, int k)
{
    dVector3 ax;
    if (piston(s, k))
        dJointGetPistonAxis(s->joint[k], ax);
    else if (J(s, k).type == WT_JOINT_REVOLUTE)
        dJointGetHingeAxis(s->joint[k], ax);
    else
        dJointGetSliderAxis(s->joint[k], ax);
    return v3(ax);
}

// A limit/motor parameter of joint k's own ODE joint: its hinge, its slider
// or, on the cylindrical base, the piston's rotary (parameter group 2) or
// linear part.
void joint_param(const wt_sim *s, int k, int param, double v)
{
    const dJointID j = s->joint[k];
    const bool rev = J(s, k).type == WT_JOINT_REVOLUTE;
    if (piston(s, k))
        dJointSetPistonParam(j, rev ? dParamGroup2 | param : param, v);
    else if (rev)
        dJointSetHingeParam(j, param, v);
    else
        dJointSetSliderParam(j, param, v);
}

// Joint k's angle (within ±π) | position as ODE reads it.
double joint_reading(const wt_sim *s, int k)
{
    const dJointID j = s->joint[k];
    if (J(s, k).type == WT_JOINT_REVOLUTE) return piston(s, k) ? dJointGetPistonAngle(j) : dJointGetHingeAngle(j);
    return piston(s, k) ? dJointGetPistonPosition(j) : dJointGetSliderPosition(j);
}

// Apply a joint torque | force f along the axis ax (joint_axis): +f on the
// joint's body, −f on its parent (nothing on the world).
void add_joint_force(const wt_sim *s, int k, double f, const Vec3 &ax)
{
    if (!piston(s, k)) {
        J(s, k).type == WT_JOINT_REVOLUTE ? dJointAddHingeTorque(s->joint[k], f)
                                          : dJointAddSliderForce(s->joint[k], f);
        return;
    }
    const Vec3 t = f * ax;
    if (J(s, k).type == WT_JOINT_REVOLUTE)
        dBodyAddTorque(s->link[1], t.x(), t.y(), t.z());
    else
        dBodyAddForce(s->link[1], t.x(), t.y(), t.z());
}

void destroy_world(wt_sim *s)
{
    if (s->contacts) dJointGroupDestroy(s->contacts);
    if (s->world) dWorldDestroy(s->world); // destroys bodies and joints
    s->contacts = nullptr;
    s->world = nullptr;
    for (int k = 0; k < WT_MAX_JOINTS; ++k)
        s->link[k] = nullptr, s->joint[k] = nullptr, s->rows[k] = nullptr, s->coul[k] = nullptr;
    s->ee = nullptr;
    s->eefix = nullptr;
    s->tip = nullptr;
}

void body_mass(dBodyID b, const MassProps &p)
{
    dMass m;
    dMassSetParameters(&m, p.m, 0, 0, 0, p.I(0, 0), p.I(1, 1), p.I(2, 2), p.I(0, 1), p.I(0, 2), p.I(1, 2));
    dBodySetMass(b, &m);
}

// Joint rate exactly as the joint-space rows see it (hinge: axis·(ω1 − ω2);
// slider: axis·(v1 − v2 − ω2 × (p1 − p2)), the slide rate in the parent).
double joint_rate(const wt_sim *s, int k)
{
    const dJointID j = s->joint[k];
    if (J(s, k).type == WT_JOINT_REVOLUTE)
        return piston(s, k) ? dJointGetPistonAngleRate(j) : dJointGetHingeAngleRate(j);
    const Vec3 a = joint_axis(s, k);
    const dBodyID b1 = body_of(s, k), b2 = parent_of(s, k);
    Vec3 rel = v3(dBodyGetLinearVel(b1));
    if (b2) {
        rel -= v3(dBodyGetLinearVel(b2)) +
               v3(dBodyGetAngularVel(b2)).cross(v3(dBodyGetPosition(b1)) - v3(dBodyGetPosition(b2)));
    }
    return a.dot(rel);
}

// The geometry a joint-space row is built from at the start of a step: the
// axis and (prismatic) the two body origins.
struct RowGeom {
    Vec3 ax, p1, p2;
};

RowGeom row_geom(const wt_sim *s, int k)
{
    RowGeom g;
    g.ax = joint_axis(s, k);
    const dBodyID b2 = parent_of(s, k);
    g.p1 = v3(dBodyGetPosition(body_of(s, k)));
    g.p2 = b2 ? v3(dBodyGetPosition(b2)) : Vec3::Zero();
    return g;
}

// The velocity a row of that geometry measures for the current body
// velocities — ODE's Jacobian row for an AMotor axis, and for an LMotor axis
// with its linear-torque decoupling: ax·(v1 − v2) + (c × ax)·(ω1 + ω2),
// c = (p2 − p1)/2.
double row_rate(const wt_sim *s, int k, const RowGeom &g)
{
    const dBodyID b1 = body_of(s, k), b2 = parent_of(s, k);
    if (J(s, k).type == WT_JOINT_REVOLUTE) {
        Vec3 w = v3(dBodyGetAngularVel(b1));
        if (b2) w -= v3(dBodyGetAngularVel(b2));
        return g.ax.dot(w);
    }
    Vec3 v = v3(dBodyGetLinearVel(b1));
    if (!b2) return g.ax.dot(v);
    v -= v3(dBodyGetLinearVel(b2));
    const Vec3 c = 0.5 * (g.p2 - g.p1);
    return g.ax.dot(v) + c.cross(g.ax).dot(v3(dBodyGetAngularVel(b1)) + v3(dBodyGetAngularVel(b2)));
}

// Place every body at (q, qd): poses from the firmware FK, velocities from
// the joint rates through the chain.
void place(wt_sim *s, const double q[], const double qd[])
{
    const wt_robot *r = &s->desc.robot;
    const int n = s->n;
    double F[WT_MAX_JOINTS + 2][16];
    wt_fk_frames_f64(r, q, F);
    Vec3 z[WT_MAX_JOINTS], o[WT_MAX_JOINTS];
    for (int k = 0; k < n; ++k) {
        z[k] = rot_of(F[k]).col(2);
        o[k] = pos_of(F[k]);
    }
    auto put = [&](dBodyID b, const double *T, const MassProps &mp, int upto) {
        const Mat3 R = rot_of(T);
        const Vec3 c = pos_of(T) + R * mp.c;
        Vec3 w = Vec3::Zero(), v = Vec3::Zero();
        for (int j = 0; j <= upto; ++j) {
            if (J(s, j).type == WT_JOINT_REVOLUTE) {
                w += z[j] * qd[j];
                v += z[j].cross(c - o[j]) * qd[j];
            } else {
                v += z[j] * qd[j];
            }
        }
        dBodySetPosition(b, c.x(), c.y(), c.z());
        set_body_rotation(b, R);
        dBodySetLinearVel(b, v.x(), v.y(), v.z());
        dBodySetAngularVel(b, w.x(), w.y(), w.z());
        dBodySetForce(b, 0, 0, 0);
        dBodySetTorque(b, 0, 0, 0);
    };
    for (int k = 0; k < n; ++k)
        if (s->link[k]) put(s->link[k], F[k + 1], s->link_mp[k], k);
    if (s->ee) put(s->ee, F[n], s->ee_mp, n - 1);
    for (int k = 0; k < n; ++k) {
        s->q[k] = q[k];
        s->qd[k] = qd[k];
        s->qdd[k] = 0;
        s->q_stick[k] = q[k];
        s->w_rotor[k] = qd[k];
        s->slipping[k] = false;
    }
}

// Create the world, bodies and joints at q = 0 (so every joint's zero is the
// DH zero), then place them at the current state.
int build(wt_sim *s)
{
    destroy_world(s);
    const wt_robot *r = &s->desc.robot;
    const wt_sim_config &c = s->cfg;
    const int n = s->n;
    s->world = dWorldCreate();
    s->contacts = dJointGroupCreate(0);
    if (!s->world || !s->contacts) return -ENOMEM;
    const double gs = c.gravity_on ? 1.0 : 0.0;
    dWorldSetGravity(s->world, gs * r->gravity_m_s2[0], gs * r->gravity_m_s2[1], gs * r->gravity_m_s2[2]);
    dWorldSetERP(s->world, c.erp);
    dWorldSetCFM(s->world, c.cfm);
    dWorldSetAutoDisableFlag(s->world, 0);
    dWorldSetContactSurfaceLayer(s->world, 0);

    // Mass properties: links in their DH frames; torch ⊕ payload in the flange frame.
    MassProps ee = combine(from_inertial(r->torch), from_inertial(s->payload));
    for (int k = 0; k < n; ++k) s->link_mp[k] = from_inertial(r->j[k].link);
    const bool ee_body = !c.merge_end_effector && ee.m > 0;
    if (!ee_body) s->link_mp[n - 1] = combine(s->link_mp[n - 1], ee);
    for (int k = 0; k < n; ++k) s->link_mp[k] = regularize(s->link_mp[k]);
    s->ee_mp = ee_body ? regularize(ee) : MassProps();

    const double zero[WT_MAX_JOINTS] = {0};
    double F[WT_MAX_JOINTS + 2][16];
    wt_fk_frames_f64(r, zero, F);
    // Cylindrical base: a revolute joint 1 on the base followed by a
    // prismatic joint 2 along the same axis (rtt's column and carriage,
    // rp_helix). Link 1 then only ever rotates about that world-fixed axis
    // a, with link 2's rotation: its whole dynamics is J1·q̈1 (J1 its
    // inertia about the axis) plus its gravity moment about the axis. So it
    // needs no body of its own: J1·a aᵀ is added to link 2's inertia (the
    // kinetic energy gains exactly ½·J1·q̇1², and with ω ∥ a no gyroscopic
    // term), the moment is applied as a joint torque, and the two joints are
    // one ODE piston joint between link 2 and the world: 4 constraint rows
    // and one body instead of 10 rows and two bodies. docs/sim.md.
    {
        const Vec3 z0 = rot_of(F[0]).col(2), z1 = rot_of(F[1]).col(2);
        s->fold = c.cylindrical_base && n >= 2 && r->j[0].type == WT_JOINT_REVOLUTE &&
                  r->j[1].type == WT_JOINT_PRISMATIC && z0.dot(z1) > 1.0 - 1e-12;
        s->fold_moment = false;
        if (s->fold) {
            const MassProps &m1 = s->link_mp[0];
            const Mat3 R1 = rot_of(F[1]), R2 = rot_of(F[2]);
            const Vec3 o0 = pos_of(F[0]);
            const Vec3 r1 = pos_of(F[1]) + R1 * m1.c - o0;
            const Vec3 rp = r1 - z0 * z0.dot(r1);
            const double J1 = z0.dot(R1 * m1.I * R1.transpose() * z0) + m1.m * rp.squaredNorm();
            const Vec3 a2 = R2.transpose() * z0; // the axis in link 2's frame
            s->link_mp[1].I += J1 * a2 * a2.transpose();
            s->fold_m1 = m1.m;
            s->fold_o0 = o0;
            s->fold_r1 = R2.transpose() * r1; // turns with link 2 (same rotation as link 1)
            const Vec3 g(gs * r->gravity_m_s2[0], gs * r->gravity_m_s2[1], gs * r->gravity_m_s2[2]);
            s->fold_moment = rp.norm() > 0 && (g - z0 * z0.dot(g)).norm() > 0;
        }
    }
    for (int k = 0; k < n; ++k) {
        if (s->fold && k == 0) continue;
        s->link[k] = dBodyCreate(s->world);
        body_mass(s->link[k], s->link_mp[k]);
    }
    if (ee_body) {
        s->ee = dBodyCreate(s->world);
        body_mass(s->ee, s->ee_mp);
    }
    place(s, zero, zero);

    for (int k = 0; k < n; ++k) {
        const wt_joint &j = r->j[k];
        const dBodyID body = body_of(s, k), parent = parent_of(s, k);
        const Vec3 z = rot_of(F[k]).col(2), o = pos_of(F[k]);
        if (piston(s, k) && k == 0) {
            dJointID pj = dJointCreatePiston(s->world, nullptr);
            dJointAttach(pj, body, nullptr);
            dJointSetPistonAnchor(pj, o.x(), o.y(), o.z());
            dJointSetPistonAxis(pj, z.x(), z.y(), z.z());
            s->joint[0] = s->joint[1] = pj;
        }
        if (j.type == WT_JOINT_REVOLUTE) {
            if (!piston(s, k)) {
                dJointID h = dJointCreateHinge(s->world, nullptr);
                dJointAttach(h, body, parent);
                dJointSetHingeAnchor(h, o.x(), o.y(), o.z());
                dJointSetHingeAxis(h, z.x(), z.y(), z.z());
                s->joint[k] = h;
            }
            // The stop: an AMotor in user mode with one row on the joint axis,
            // fed the unwrapped angle (ODE's hinge limits work only within
            // ±π). Enabled only while the joint is on a stop. The viscous +
            // rotor + motor row is the hinge's own motor row (build_rows).
            dJointID a = dJointCreateAMotor(s->world, nullptr);
            dJointAttach(a, body, parent);
            dJointSetAMotorMode(a, dAMotorUser);
            dJointSetAMotorNumAxes(a, 1);
            dJointSetAMotorAxis(a, 0, 1, z.x(), z.y(), z.z());
            dJointSetAMotorParam(a, dParamLoStop, j.q_min);
            dJointSetAMotorParam(a, dParamHiStop, j.q_max);
            dJointSetAMotorParam(a, dParamStopERP, c.stop_erp);
            dJointSetAMotorParam(a, dParamStopCFM, c.stop_cfm);
            dJointSetAMotorParam(a, dParamBounce, 0);
            dJointSetAMotorParam(a, dParamFMax, 0);
            s->rows[k] = a;
            // The Coulomb row alone, so its force can be read back.
            dJointID cr = dJointCreateAMotor(s->world, nullptr);
            dJointAttach(cr, body, parent);
            dJointSetAMotorMode(cr, dAMotorUser);
            dJointSetAMotorNumAxes(cr, 1);
            dJointSetAMotorAxis(cr, 0, 1, z.x(), z.y(), z.z());
            dJointSetAMotorParam(cr, dParamFMax, 0);
            dJointSetFeedback(cr, &s->coul_fb[k]);
            s->coul[k] = cr;
        } else {
            // (The piston's linear part has the slider's limit and motor rows.)
            if (!piston(s, k)) {
                dJointID sl = dJointCreateSlider(s->world, nullptr);
                dJointAttach(sl, body, parent);
                dJointSetSliderAxis(sl, z.x(), z.y(), z.z());
                s->joint[k] = sl;
            }
            joint_param(s, k, dParamLoStop, j.q_min);
            joint_param(s, k, dParamHiStop, j.q_max);
            joint_param(s, k, dParamStopERP, c.stop_erp);
            joint_param(s, k, dParamStopCFM, c.stop_cfm);
            joint_param(s, k, dParamBounce, 0);
            joint_param(s, k, dParamFMax, 0);
            // The viscous + rotor + motor row is the slider's own motor row,
            // except while the joint is on a stop: then the slider's limit
            // row is the stop (ODE would otherwise merge motor and limit into
            // one row) and this LMotor carries the same row (ODE adds the
            // same linear-torque decoupling to both, so either measures the
            // slide rate in the parent). Separately, the Coulomb row.
            dJointID l = dJointCreateLMotor(s->world, nullptr);
            dJointAttach(l, body, parent);
            dJointSetLMotorNumAxes(l, 1);
            dJointSetLMotorAxis(l, 0, 1, z.x(), z.y(), z.z());
            dJointSetLMotorParam(l, dParamFMax, 0);
            s->rows[k] = l;
            dJointID cr = dJointCreateLMotor(s->world, nullptr);
            dJointAttach(cr, body, parent);
            dJointSetLMotorNumAxes(cr, 1);
            dJointSetLMotorAxis(cr, 0, 1, z.x(), z.y(), z.z());
            dJointSetLMotorParam(cr, dParamFMax, 0);
            dJointSetFeedback(cr, &s->coul_fb[k]);
            s->coul[k] = cr;
        }
        const wt_motor &m = j.motor;
        s->D[k] = (has_motor(j) && c.rotor_inertia_on) ? (double)m.gear * m.gear * m.rotor_inertia_kg_m2 : 0.0;
        // The implicit joint row (see step_once): its damping c_tot and CFM
        // are constant; only its target velocity changes from step to step.
        const double h = c.dt_s;
        s->motor_on[k] = has_motor(j) && c.motors_on;
        s->armc[k] = s->motor_on[k] ? armature_coef(m, h, s->D[k]) : ArmCoef();
        s->kv[k] = c.friction_on ? (double)m.kv : 0.0;
        // Viscous friction −kv·w̄ with w̄ the step's mean rate (w0 + w1)/2,
        // the trapezoidal rule (second order, like the motor); if kv·h
        // exceeds the rotor inertia D (no rotor to bound the joint's inertia
        // from below: it could ring) the end rate alone (implicit Euler).
        s->theta_kv[k] = (s->kv[k] > 0 && s->kv[k] * h <= s->D[k]) ? 0.5 : 1.0;
        s->row_cw[k] = s->D[k] / h + s->armc[k].cm;
        s->row_ctot[k] = s->row_cw[k] + s->theta_kv[k] * s->kv[k];
        const double ctot = s->row_ctot[k];
        const double fmax = ctot > 0 ? dInfinity : 0.0, cfm = ctot > 0 ? 1.0 / ctot : c.cfm;
        joint_param(s, k, dParamFMax, fmax);
        joint_param(s, k, dParamCFM, cfm);
        if (j.type == WT_JOINT_REVOLUTE) {
            dJointSetAMotorParam(s->coul[k], dParamCFM, c.coulomb_cfm);
        } else {
            dJointSetLMotorParam(s->rows[k], dParamFMax, fmax);
            dJointSetLMotorParam(s->rows[k], dParamCFM, cfm);
            dJointSetLMotorParam(s->coul[k], dParamCFM, c.coulomb_cfm);
        }
        // The stop joint (revolute) or the LMotor row (prismatic) is enabled
        // only on a stop; the Coulomb joint only for the steps that need its row.
        dJointDisable(s->rows[k]);
        s->stop_mode[k] = false;
        dJointDisable(s->coul[k]);
        s->coul_enabled[k] = false;
        s->row_vel[k] = s->coul_fmax[k] = s->coul_vel[k] = NAN; // nothing cached
    }
    if (ee_body) {
        s->eefix = dJointCreateFixed(s->world, nullptr);
        dJointAttach(s->eefix, s->ee, s->link[n - 1]);
        dJointSetFixed(s->eefix);
    }
    s->stats.ode_bodies = (ee_body ? 1 : 0);
    for (int k = 0; k < n; ++k) s->stats.ode_bodies += s->link[k] ? 1 : 0;
    s->stats.cylindrical_base = s->fold ? 1 : 0;
    // The TCP in the tip body's frame (the body's axes are the flange's).
    s->tip = ee_body ? s->ee : s->link[n - 1];
    const MassProps &tm = ee_body ? s->ee_mp : s->link_mp[n - 1];
    double tool[16];
    for (int i = 0; i < 16; ++i) tool[i] = r->tool[i];
    s->tcp_in_tip = pos_of(tool) - tm.c;
    s->tcp_rot_in_tip = rot_of(tool);
    return 0;
}

// TCP pose from the tip body (what is simulated, not FK of q).
void tcp_pose(const wt_sim *s, Mat3 &R, Vec3 &p)
{
    const Mat3 Rb = body_rotation(s->tip);
    p = v3(dBodyGetPosition(s->tip)) + Rb * s->tcp_in_tip;
    R = Rb * s->tcp_rot_in_tip;
}

int wp_distance(const wt_sim *s, const Vec3 &pw, double *dist, Vec3 &nw, Vec3 &cw)
{
    const wt_sim_workpiece &w = s->wp;
    const Mat3 R = rot_of(w.pose);
    const Vec3 t = pos_of(w.pose);
    const Vec3 p = R.transpose() * (pw - t);
    Vec3 nl, cl;
    double d;
    switch (w.kind) {
    case WT_SIM_WP_PLANE:
        d = p.z();
        nl = Vec3(0, 0, 1);
        cl = Vec3(p.x(), p.y(), 0);
        break;
    case WT_SIM_WP_CYLINDER: {
        const double rr = std::hypot(p.x(), p.y());
        nl = rr > 0 ? Vec3(p.x() / rr, p.y() / rr, 0) : Vec3(1, 0, 0);
        d = rr - w.radius_m;
        cl = Vec3(nl.x() * w.radius_m, nl.y() * w.radius_m, p.z());
        break;
    }
    case WT_SIM_WP_CURVE: {
        // Foot of the perpendicular from (px, py) onto f = 0: alternate Newton
        // projections onto the curve with tangential steps toward p.
        double x = p.x(), y = p.y(), f = 0, g[2] = {0, 0};
        for (int outer = 0; outer < 8; ++outer) {
            for (int it = 0; it < 8; ++it) {
                if (w.curve(x, y, w.user, &f, g) || !std::isfinite(f) || !std::isfinite(g[0]) || !std::isfinite(g[1]))
                    return -EDOM;
                const double gg = g[0] * g[0] + g[1] * g[1];
                if (!(gg > 0)) return -EDOM;
                x -= f * g[0] / gg;
                y -= f * g[1] / gg;
                if (std::fabs(f) < 1e-12 * std::sqrt(gg)) break;
            }
            if (w.curve(x, y, w.user, &f, g)) return -EDOM;
            const double gn = std::hypot(g[0], g[1]);
            if (!(gn > 0) || !std::isfinite(gn)) return -EDOM;
            const double tx = -g[1] / gn, ty = g[0] / gn;
            const double st = (p.x() - x) * tx + (p.y() - y) * ty;
            if (std::fabs(st) < 1e-12) break;
            x += st * tx;
            y += st * ty;
        }
        if (w.curve(x, y, w.user, &f, g) || !std::isfinite(f)) return -EDOM;
        const double gn = std::hypot(g[0], g[1]);
        if (!(gn > 0) || !std::isfinite(gn)) return -EDOM;
        nl = Vec3(g[0] / gn, g[1] / gn, 0);
        cl = Vec3(x, y, p.z());
        d = (p - cl).dot(nl);
        break;
    }
    default:
        return -EINVAL;
    }
    *dist = d;
    nw = R * nl;
    cw = R * cl + t;
    return 0;
}

int64_t encoder_counts(const wt_joint &j, double q, double noise)
{
    const double g = has_motor(j) ? (double)j.motor.gear : 1.0;
    const double cpr = j.motor.encoder_cpr;
    if (!(cpr > 0)) return 0;
    double x = (g * q) * cpr / (2.0 * M_PI);
    x += noise;
    x = std::floor(x);
    if (x > 9.0e18) x = 9.0e18;
    if (x < -9.0e18) x = -9.0e18;
    return (int64_t)x;
}

// Sample a sensor frame (a new one unless frames are stopped).
void sample_frame(wt_sim *s, bool new_seq)
{
    if (s->frames_stop) return;
    wt_sim_sensors &f = s->frame;
    if (new_seq) f.seq += 1;
    f.t_s = (double)s->steps * s->cfg.dt_s;
    for (int k = 0; k < s->n; ++k) {
        const wt_joint &j = J(s, k);
        const double noise = (s->cfg.encoder_noise_counts > 0 && j.motor.encoder_cpr > 0)
                                 ? s->cfg.encoder_noise_counts * s->rng.normal()
                                 : 0.0;
        const int64_t c = encoder_counts(j, s->q[k], noise) + s->enc_jump[k];
        f.counts[k] = (s->dropout_mask >> k & 1u) ? s->frozen[k] : c;
        f.current_A[k] = s->i_A[k];
    }
    Vec3 F = Vec3::Zero();
    if (s->contact_now) F = v3(s->fb.f1);
    Mat3 R;
    Vec3 p;
    tcp_pose(s, R, p);
    const Vec3 Ft = R.transpose() * F;
    for (int i = 0; i < 3; ++i) f.force_N[i] = F[i], f.force_tcp_N[i] = Ft[i];
    f.normal_force_N = s->contact_now ? std::max(0.0, F.dot(s->contact_n)) : 0.0;
    f.in_contact = s->contact_now;
    f.dropout_mask = s->dropout_mask;
    f.stale = 0;
}

// Body states, to redo a step (see step_once).
struct Saved {
    dReal pos[3], quat[4], lvel[3], avel[3];
};

void save_body(dBodyID b, Saved &v)
{
    std::memcpy(v.pos, dBodyGetPosition(b), sizeof v.pos);
    std::memcpy(v.quat, dBodyGetQuaternion(b), sizeof v.quat);
    std::memcpy(v.lvel, dBodyGetLinearVel(b), sizeof v.lvel);
    std::memcpy(v.avel, dBodyGetAngularVel(b), sizeof v.avel);
}

void restore_body(dBodyID b, const Saved &v)
{
    dBodySetPosition(b, v.pos[0], v.pos[1], v.pos[2]);
    dBodySetQuaternion(b, v.quat);
    dBodySetLinearVel(b, v.lvel[0], v.lvel[1], v.lvel[2]);
    dBodySetAngularVel(b, v.avel[0], v.avel[1], v.avel[2]);
    dBodySetForce(b, 0, 0, 0);
    dBodySetTorque(b, 0, 0, 0);
}

// Create the tool contact for this step, if the tip touches the workpiece.
void make_contact(wt_sim *s)
{
    const wt_sim_config &c = s->cfg;
    const double h = c.dt_s;
    s->contact_now = 0;
    s->depth = 0;
    if (!s->has_wp) return;
    Mat3 R;
    Vec3 p, nw, cw;
    tcp_pose(s, R, p);
    double d;
    if (wp_distance(s, p, &d, nw, cw)) {
        s->stats.curve_errors++;
        return;
    }
    if (!(d < c.tip_radius_m)) return;
    dContact ct;
    std::memset(&ct, 0, sizeof ct);
    const double kc = c.contact_k_N_per_m, cc = c.contact_c_N_s_per_m;
    ct.surface.mode = dContactSoftERP | dContactSoftCFM | (c.contact_mu > 0 ? dContactApprox1 : 0);
    ct.surface.mu = c.contact_mu;
    // spring-damper (k, c) as ODE's ERP/CFM: at rest the force is k·depth
    ct.surface.soft_erp = h * kc / (h * kc + cc);
    ct.surface.soft_cfm = 1.0 / (h * kc + cc);
    const Vec3 at = p - c.tip_radius_m * nw;
    for (int i = 0; i < 3; ++i) ct.geom.pos[i] = at[i], ct.geom.normal[i] = nw[i];
    ct.geom.depth = c.tip_radius_m - d;
    dJointID cj = dJointCreateContact(s->world, s->contacts, &ct);
    dJointAttach(cj, s->tip, nullptr);
    dJointSetFeedback(cj, &s->fb);
    s->contact_now = 1;
    s->depth = ct.geom.depth;
    s->contact_n = nw;
}

// Cylindrical base: link 1's COM relative to the axis point, in world (it
// turns with link 2's body), and the moment of its weight about the axis.
Vec3 column_com_offset(const wt_sim *s) { return body_rotation(s->link[1]) * s->fold_r1; }

double column_gravity_moment(const wt_sim *s, const Vec3 &ax)
{
    dVector3 g;
    dWorldGetGravity(s->world, g);
    return ax.dot(column_com_offset(s).cross(s->fold_m1 * v3(g)));
}

// One physics step.
int step_once(wt_sim *s)
{
    const wt_sim_config &c = s->cfg;
    const double h = c.dt_s;
    const int n = s->n;
    double tau[WT_MAX_JOINTS], tc[WT_MAX_JOINTS], w0[WT_MAX_JOINTS];
    Armature arm[WT_MAX_JOINTS];
    RowGeom geom[WT_MAX_JOINTS];
    // Coulomb treatment per joint: 0 = the LCP row, ±1 = sliding in that
    // direction, friction applied as the force −τc·sign (see below).
    int slide[WT_MAX_JOINTS];
    bool on_stop = false, any_slide = false;
    for (int k = 0; k < n; ++k) {
        const wt_joint &j = J(s, k);
        const wt_motor &m = j.motor;
        // The rotor's speed (joint side) at the start of the step: the rate
        // the joint row measured at the end of the last one (see below).
        w0[k] = s->w_rotor[k];
        double tau_m = 0;
        if (s->motor_on[k]) {
            arm[k] = armature_step(s->armc[k], s->u_V[k], m.R_ohm, s->i_A[k], w0[k]);
            tau_m = s->armc[k].kt * arm[k].ibar0; // the explicit part; −cm·dw is in the row
        } else {
            arm[k] = Armature();
        }
        // Viscous: the explicit part of −kv·((1 − θ) w0 + θ w1) (build()).
        tau[k] = tau_m - (1.0 - s->theta_kv[k]) * s->kv[k] * w0[k] + s->tau_ext[k];
        geom[k] = row_geom(s, k);
        if (k == 0 && s->fold_moment) tau[0] += column_gravity_moment(s, geom[0].ax);
        // Dry friction at the joint: Coulomb plus an engaged holding brake
        // (two stiction elements on one joint coordinate are one with the
        // summed bound).
        // A joint that stuck in the last step must first break away: its
        // bound is the static friction stiction_ratio·τc (wt_sim_config).
        const double tcoul = c.friction_on ? (double)m.coulomb : 0.0;
        const double tbrake = (s->brake_mask >> k & 1u) ? s->brake_hold[k] : 0.0;
        tc[k] = (s->slipping[k] ? tcoul : c.stiction_ratio * tcoul) + tbrake;
        // A joint that slipped in the last step and is still moving slides on
        // with friction −τc·sign(q̇): exactly what the saturated row gives, as
        // long as the step does not reverse it (checked after the step).
        slide[k] = 0;
        if (tc[k] > 0 && s->slipping[k] && w0[k] != 0.0 && !c.coulomb_rows_always) slide[k] = w0[k] > 0 ? 1 : -1;
        if (slide[k]) any_slide = true;
        if (s->q[k] <= j.q_min || s->q[k] >= j.q_max) on_stop = true;
    }
    if (on_stop) s->stats.stop_steps++;

    Saved saved[WT_MAX_JOINTS + 1];
    if (any_slide) {
        for (int k = 0; k < n; ++k)
            if (s->link[k]) save_body(s->link[k], saved[k]);
        if (s->ee) save_body(s->ee, saved[n]);
    }
    for (int attempt = 0;; ++attempt) {
        for (int k = 0; k < n; ++k) {
            const wt_joint &j = J(s, k);
            // The implicit joint row: λ = c_tot·(v_e − q̇') with
            //   rotor      −D·(q̇' − w0)/h          (D/h)
            //   viscous    −θ·kv·q̇'                (θ·kv; the rest is explicit above)
            //   motor      −kt·kbar·(q̇' − w0)      (cm; the armature's response to dw)
            // The rotor's speed w0 is its own state (w_rotor): the joint rate
            // the row saw at the end of the previous step, on that step's
            // geometry. Using the joint rate read at the new geometry instead
            // would hand the rotor the geometric part of q̈ (a prismatic joint
            // in a rotating parent) without the arm paying for it.
            const double ctot = s->row_ctot[k];
            const double ve = ctot > 0 ? s->row_cw[k] * w0[k] / ctot : 0.0;
            // Coulomb row: target velocity 0, |force| <= τc. While it sticks
            // (force inside the bounds) the target pulls back to the anchor
            // where sticking began, so ODE's O(h) geometric drift of a joint
            // in a rotating parent cannot creep; while it slips the anchor
            // follows q. (A 1 pm | 1 prad deadband: the angle read back from
            // ODE's quaternions differs from the one set by roundoff, and
            // chasing that would keep a resting arm moving at ever smaller,
            // eventually subnormal, speeds.) A joint without dry friction, or
            // sliding (the force below instead), has its row's joint disabled.
            double stick_err = s->q[k] - s->q_stick[k];
            if (std::fabs(stick_err) < 1e-12) stick_err = 0;
            const double vc = -c.stop_erp * stick_err / h;
            const double f = tau[k] - tc[k] * slide[k];
            const double fmax_c = slide[k] ? 0.0 : tc[k];
            const dJointID cr = s->coul[k];
            if (fmax_c > 0 && !s->coul_enabled[k]) dJointEnable(cr);
            if (!(fmax_c > 0) && s->coul_enabled[k]) dJointDisable(cr);
            s->coul_enabled[k] = fmax_c > 0;
            // On a stop (the same test ODE's limit rows use): the stop row.
            const bool stop = s->q[k] <= j.q_min || s->q[k] >= j.q_max;
            const bool switch_mode = stop != s->stop_mode[k];
            s->stop_mode[k] = stop;
            add_joint_force(s, k, f, geom[k].ax);
            if (j.type == WT_JOINT_REVOLUTE) {
                if (switch_mode) stop ? dJointEnable(s->rows[k]) : dJointDisable(s->rows[k]);
                if (stop) dJointSetAMotorAngle(s->rows[k], 0, s->q[k]);
                if (ve != s->row_vel[k]) {
                    joint_param(s, k, dParamVel, ve);
                    s->row_vel[k] = ve;
                }
                if (s->coul_enabled[k]) {
                    amotor_param(cr, dParamFMax, fmax_c, s->coul_fmax[k]);
                    amotor_param(cr, dParamVel, vc, s->coul_vel[k]);
                }
            } else {
                if (switch_mode) {
                    const double ctot_fmax = ctot > 0 ? dInfinity : 0.0;
                    joint_param(s, k, dParamFMax, stop ? 0.0 : ctot_fmax);
                    stop ? dJointEnable(s->rows[k]) : dJointDisable(s->rows[k]);
                    s->row_vel[k] = NAN;
                }
                if (ve != s->row_vel[k]) {
                    if (stop)
                        dJointSetLMotorParam(s->rows[k], dParamVel, ve);
                    else
                        joint_param(s, k, dParamVel, ve);
                    s->row_vel[k] = ve;
                }
                if (s->coul_enabled[k]) {
                    lmotor_param(cr, dParamFMax, fmax_c, s->coul_fmax[k]);
                    lmotor_param(cr, dParamVel, vc, s->coul_vel[k]);
                }
            }
        }
        make_contact(s);
        dWorldStep(s->world, h);
        dJointGroupEmpty(s->contacts);
        // A sliding joint whose row velocity (same geometry as the row would
        // have had) kept its sign: (v', −τc·sign) satisfies the row's
        // complementarity conditions, so it is the LCP's (unique) solution.
        // Otherwise restore the bodies and redo the step with the row.
        bool redo = false;
        for (int k = 0; k < n; ++k)
            if (slide[k] && !(row_rate(s, k, geom[k]) * slide[k] > 0)) {
                slide[k] = 0;
                redo = true;
            }
        if (!redo || attempt >= n) break;
        for (int k = 0; k < n; ++k)
            if (s->link[k]) restore_body(s->link[k], saved[k]);
        if (s->ee) restore_body(s->ee, saved[n]);
        s->stats.redone_steps++;
    }
    if (s->contact_now) s->stats.contact_steps++;

    bool ok = true;
    for (int k = 0; k < n; ++k) {
        double q;
        if (J(s, k).type == WT_JOINT_REVOLUTE) {
            const double th = joint_reading(s, k);
            double d = th - s->q[k];
            d -= kTwoPi * std::nearbyint(d / kTwoPi);
            q = s->q[k] + d;
        } else {
            q = joint_reading(s, k);
        }
        const double qd = joint_rate(s, k);
        // The rotor's new speed: the rate the row saw (the step's geometry),
        // and the armature's end-of-step current and mean force for it.
        const double w1 = row_rate(s, k, geom[k]);
        double i1 = 0;
        s->tau_motor[k] = 0;
        if (s->motor_on[k]) {
            const ArmCoef &ac = s->armc[k];
            const double dw = w1 - w0[k];
            i1 = arm[k].i1_0 - ac.k1 * dw;
            s->tau_motor[k] = ac.kt * (arm[k].ibar0 - ac.kbar * dw);
        }
        if (!std::isfinite(q) || !std::isfinite(qd) || !std::isfinite(i1)) ok = false;
        s->qdd[k] = (qd - s->qd[k]) / h;
        // Stick or slip: the Coulomb row's force (feedback on the link, along the axis).
        // The feedback is λ·axis with the axis the row had at the start of
        // the step (not the axis now: a wrist joint's axis turns by h·|ω|
        // during the step, which would hide a saturated row).
        bool slip = true;
        if (tc[k] > 0 && !slide[k]) {
            const dJointFeedback &fb = s->coul_fb[k];
            const Vec3 f = J(s, k).type == WT_JOINT_REVOLUTE ? v3(fb.t1) : v3(fb.f1);
            slip = std::fabs(f.dot(geom[k].ax)) >= tc[k] * (1.0 - 1e-9);
        }
        // A sticking joint cannot move beyond roundoff and the row's creep;
        // if it has, it slipped (a guard: the anchor must never go stale).
        if (std::fabs(q - s->q_stick[k]) > 1e-6) slip = true;
        s->slipping[k] = slip;
        if (slip) s->q_stick[k] = q;
        s->w_rotor[k] = w1;
        s->q[k] = q;
        s->qd[k] = qd;
        s->i_A[k] = i1;
    }
    s->steps++;
    if (!ok) {
        s->stats.diverged = 1;
        return -EIO;
    }
    if (s->steps % (uint64_t)s->spp == 0) {
        s->periods++;
        sample_frame(s, true);
        for (int h = 0; h < WT_SIM_MAX_HOOKS; ++h)
            if (s->hook_fn[h]) s->hook_fn[h](s->hook_user[h], s);
    }
    return 0;
}

bool rigid(const double T[16])
{
    if (!finite_all(T, 16)) return false;
    const Mat3 R = rot_of(T);
    if ((R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9) return false;
    if (R.determinant() < 0) return false;
    return std::fabs(T[12]) + std::fabs(T[13]) + std::fabs(T[14]) + std::fabs(T[15] - 1) < 1e-12;
}

int check_config(const wt_sim_config &c, long *spp, char *err, size_t len)
{
    auto bad = [&](const char *what) {
        set_err(err, len, "sim config: %s", what);
        return -EINVAL;
    };
    const double v[] = {c.dt_s, c.period_s, c.encoder_noise_counts, c.erp, c.cfm, c.stop_erp, c.stop_cfm,
                        c.coulomb_cfm, c.contact_k_N_per_m, c.contact_c_N_s_per_m, c.contact_mu, c.tip_radius_m,
                        c.stiction_ratio};
    if (!finite_all(v, (int)(sizeof v / sizeof v[0]))) return bad("a parameter is not a finite number");
    if (!(c.dt_s > 0 && c.dt_s <= 0.01)) return bad("dt_s must be in (0, 0.01] s");
    if (!(c.period_s >= c.dt_s && c.period_s <= 1.0)) return bad("period_s must be in [dt_s, 1] s");
    const double r = c.period_s / c.dt_s;
    const long k = std::lround(r);
    if (std::fabs(k * c.dt_s - c.period_s) > 1e-9 * c.period_s) return bad("period_s must be a whole number of dt_s");
    if (c.clock != WT_SIM_LOCKSTEP && c.clock != WT_SIM_REALTIME) return bad("unknown clock");
    if (c.erp < 0 || c.erp > 1 || c.stop_erp < 0 || c.stop_erp > 1) return bad("erp and stop_erp must be in [0, 1]");
    if (c.cfm < 0 || c.stop_cfm < 0 || c.coulomb_cfm < 0) return bad("cfm values must be >= 0");
    if (!(c.contact_k_N_per_m > 0)) return bad("contact_k_N_per_m must be > 0");
    if (c.contact_c_N_s_per_m < 0 || c.contact_mu < 0 || c.tip_radius_m < 0 || c.encoder_noise_counts < 0)
        return bad("contact_c, contact_mu, tip_radius_m and encoder_noise_counts must be >= 0");
    if (!(c.stiction_ratio >= 1 && c.stiction_ratio <= 10)) return bad("stiction_ratio must be in [1, 10]");
    for (int j = 0; j < WT_MAX_JOINTS; ++j)
        if (!std::isfinite(c.brake_hold[j]) || c.brake_hold[j] < 0)
            return bad("brake_hold must be finite and >= 0 (0: automatic)");
    if (c.brakes_engaged_at_start != 0 && c.brakes_engaged_at_start != 1) return bad("brakes_engaged_at_start must be 0 or 1");
    *spp = k;
    return 0;
}

// The automatic brake rating of joint k (0-based): twice the largest static
// load its motor and gravity can put on it, 2·(stall + G_max) with
// stall = |gear·kM·supply/R| and G_max an upper bound of |G_k(q)| over all q:
// |g|·Σ m_i·r_i for a revolute joint, where r_i bounds the distance of body
// i's COM from the joint's axis by the DH offsets along the chain
// (Σ |a_j| + max|d_j| from joint k out, plus |COM|), and |g|·Σ m_i for a
// prismatic one. Bodies: links k..n and the torch + payload.
double brake_auto(const wt_robot &r, int k)
{
    const wt_joint &jk = r.j[k];
    const wt_motor &m = jk.motor;
    const double stall = m.gear != 0.0f ? std::fabs((double)m.gear * m.kM_Nm_per_A * m.supply_V / m.R_ohm) : 0.0;
    const double g = Vec3(r.gravity_m_s2[0], r.gravity_m_s2[1], r.gravity_m_s2[2]).norm();
    const bool rev = jk.type == WT_JOINT_REVOLUTE;
    double G = 0, reach = 0;
    for (int i = k; i < r.n; ++i) {
        const wt_joint &ji = r.j[i];
        double dmax = std::fabs((double)ji.d_m);
        if (ji.type == WT_JOINT_PRISMATIC)
            dmax = std::fmax(std::fabs((double)ji.d_m + ji.q_min), std::fabs((double)ji.d_m + ji.q_max));
        reach += std::fabs((double)ji.a_m) + dmax;
        const wt_inertial &L = ji.link;
        const double rc = Vec3(L.com_m[0], L.com_m[1], L.com_m[2]).norm();
        G += L.mass_kg * (rev ? reach + rc : 1.0);
    }
    const MassProps ee = combine(from_inertial(r.torch), from_inertial(r.payload));
    G += ee.m * (rev ? reach + ee.c.norm() : 1.0);
    return 2.0 * (stall + g * G);
}

bool inertial_ok(const wt_inertial &p)
{
    const float *t = p.inertia_kg_m2;
    const double v[] = {p.mass_kg, p.com_m[0], p.com_m[1], p.com_m[2], t[0], t[1], t[2], t[3], t[4], t[5]};
    if (!finite_all(v, 10)) return false;
    if (p.mass_kg < 0) return false;
    Eigen::SelfAdjointEigenSolver<Mat3> es(from_inertial(p).I);
    return es.eigenvalues().minCoeff() >= -1e-12 * (1.0 + es.eigenvalues().cwiseAbs().maxCoeff());
}

void put_bytes(std::vector<unsigned char> &b, const void *p, size_t n)
{
    const unsigned char *c = static_cast<const unsigned char *>(p);
    b.insert(b.end(), c, c + n);
}
template <class T> void put(std::vector<unsigned char> &b, const T &v) { put_bytes(b, &v, sizeof v); }

void timespec_add(struct timespec &t, double s)
{
    const long ns = (long)std::llround(s * 1e9);
    t.tv_sec += ns / 1000000000L;
    t.tv_nsec += ns % 1000000000L;
    if (t.tv_nsec >= 1000000000L) {
        t.tv_sec += 1;
        t.tv_nsec -= 1000000000L;
    }
}

bool timespec_after(const struct timespec &a, const struct timespec &b)
{
    return a.tv_sec > b.tv_sec || (a.tv_sec == b.tv_sec && a.tv_nsec > b.tv_nsec);
}

} // namespace

// ==================================================================== C API

extern "C" {

void wt_sim_config_default(wt_sim_config *c)
{
    if (!c) return;
    std::memset(c, 0, sizeof *c);
    c->dt_s = 1e-4;
    c->period_s = 1e-3;
    c->clock = WT_SIM_LOCKSTEP;
    c->gravity_on = 1;
    c->friction_on = 1;
    c->motors_on = 1;
    c->rotor_inertia_on = 1;
    c->merge_end_effector = 1;
    c->cylindrical_base = 1;
    c->encoder_noise_counts = 0;
    c->seed = 1;
    c->erp = 0.2;
    c->cfm = 1e-10;
    c->stop_erp = 0.2;
    c->stop_cfm = 1e-10;
    c->coulomb_cfm = 1e-10;
    c->contact_k_N_per_m = 2e5;
    c->contact_c_N_s_per_m = 2e3;
    c->contact_mu = 0;
    c->tip_radius_m = 1e-3;
    c->brakes_engaged_at_start = 1;
    for (int k = 0; k < WT_MAX_JOINTS; ++k) c->brake_hold[k] = 0; // automatic
    c->stiction_ratio = 1;
}

int wt_sim_create(const wt_robot_desc *d, const wt_sim_config *cfg, wt_sim **out, char *err, size_t errlen)
{
    if (out) *out = nullptr;
    if (!d || !out) {
        set_err(err, errlen, "sim: NULL argument%s");
        return -EINVAL;
    }
    int bad_joint = -1;
    if (wt_robot_validate(&d->robot, &bad_joint) != WT_OK) {
        if (bad_joint >= 0)
            set_err(err, errlen, "sim: robot '%s' is invalid (joint %g)", d->name, bad_joint + 1);
        else
            set_err(err, errlen, "sim: robot '%s' is invalid", d->name);
        return -EINVAL;
    }
    wt_sim_config c;
    if (cfg)
        c = *cfg;
    else
        wt_sim_config_default(&c);
    long spp = 0;
    const int rc = check_config(c, &spp, err, errlen);
    if (rc) return rc;
    ode_init();
    wt_sim *s = new (std::nothrow) wt_sim;
    if (!s) return -ENOMEM;
    s->desc = *d;
    s->cfg = c;
    s->n = d->robot.n;
    s->spp = spp;
    s->payload = d->robot.payload;
    s->rng.s = c.seed;
    for (int k = 0; k < s->n; ++k) {
        if (!(s->cfg.brake_hold[k] > 0)) s->cfg.brake_hold[k] = brake_auto(d->robot, k);
        s->brake_hold[k] = s->cfg.brake_hold[k];
    }
    for (int k = s->n; k < WT_MAX_JOINTS; ++k) s->cfg.brake_hold[k] = 0;
    s->brake_mask = c.brakes_engaged_at_start ? (uint32_t)((1u << s->n) - 1u) : 0u;
    const int b = build(s);
    if (b) {
        set_err(err, errlen, "sim: cannot create the ODE world%s");
        wt_sim_destroy(s);
        return b;
    }
    double q[WT_MAX_JOINTS], z[WT_MAX_JOINTS] = {0};
    for (int k = 0; k < s->n; ++k) q[k] = d->robot.j[k].q_home;
    place(s, q, z);
    sample_frame(s, false);
    *out = s;
    return 0;
}

void wt_sim_destroy(wt_sim *s)
{
    if (!s) return;
    destroy_world(s);
    delete s;
}

const wt_robot_desc *wt_sim_robot(const wt_sim *s) { return s ? &s->desc : nullptr; }
const wt_sim_config *wt_sim_get_config(const wt_sim *s) { return s ? &s->cfg : nullptr; }

int wt_sim_set_voltages(wt_sim *s, const double u_V[], int n)
{
    if (!s || !u_V || n != s->n) return -EINVAL;
    for (int k = 0; k < n; ++k) {
        const wt_motor &m = J(s, k).motor;
        double u = u_V[k];
        if (!std::isfinite(u)) {
            s->stats.nan_inputs++;
            u = 0;
        }
        if (J(s, k).motor.gear == 0.0f) u = 0;
        const double lim = m.supply_V;
        if (u > lim || u < -lim) {
            s->stats.clipped_inputs++;
            u = u > 0 ? lim : -lim;
        }
        s->u_V[k] = u;
    }
    return 0;
}

int wt_sim_set_joint_force(wt_sim *s, const double tau[], int n)
{
    if (!s || !tau || n != s->n) return -EINVAL;
    if (!finite_all(tau, n)) return -EDOM;
    for (int k = 0; k < n; ++k) s->tau_ext[k] = tau[k];
    return 0;
}

int wt_sim_set_brakes(wt_sim *s, uint32_t mask)
{
    if (!s || (mask >> s->n)) return -EINVAL;
    s->brake_mask = mask;
    return 0;
}

uint32_t wt_sim_brakes(const wt_sim *s) { return s ? s->brake_mask : 0u; }

int wt_sim_step(wt_sim *s, long n_steps)
{
    if (!s || n_steps < 0) return -EINVAL;
    if (s->stats.diverged) return -EIO;
    for (long i = 0; i < n_steps; ++i) {
        const int rc = step_once(s);
        if (rc) return rc;
    }
    return 0;
}

void wt_sim_clock_restart(wt_sim *s)
{
    if (!s) return;
    clock_gettime(CLOCK_MONOTONIC, &s->rt_next);
    s->rt_started = 1;
}

int wt_sim_step_period(wt_sim *s)
{
    if (!s) return -EINVAL;
    if (s->stats.diverged) return -EIO;
    const bool rt = s->cfg.clock == WT_SIM_REALTIME;
    if (rt && !s->rt_started) wt_sim_clock_restart(s);
    // Advance to the next period boundary (a whole period after aligned steps).
    const long todo = s->spp - (long)(s->steps % (uint64_t)s->spp);
    const int rc = wt_sim_step(s, todo);
    if (rc) return rc;
    if (rt) {
        timespec_add(s->rt_next, s->cfg.period_s);
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        if (timespec_after(now, s->rt_next)) {
            s->stats.rt_overruns++;
            s->rt_next = now;
        } else {
            while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &s->rt_next, nullptr) == EINTR) {
            }
        }
    }
    return 0;
}

int wt_sim_read(const wt_sim *s, wt_sim_sensors *out)
{
    if (!s || !out) return -EINVAL;
    *out = s->frame;
    out->dropout_mask = s->dropout_mask;
    out->stale = s->frames_stop ? 1 : 0;
    return 0;
}

int wt_sim_truth_get(const wt_sim *s, wt_sim_truth *out)
{
    if (!s || !out) return -EINVAL;
    std::memset(out, 0, sizeof *out);
    out->t_s = (double)s->steps * s->cfg.dt_s;
    out->steps = s->steps;
    for (int k = 0; k < s->n; ++k) {
        out->q[k] = s->q[k];
        out->qd[k] = s->qd[k];
        out->qdd[k] = s->qdd[k];
        out->u_V[k] = s->u_V[k];
        out->i_A[k] = s->i_A[k];
        out->tau_motor[k] = s->tau_motor[k];
    }
    Mat3 R;
    Vec3 p;
    tcp_pose(s, R, p);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) out->tcp[4 * r + c] = R(r, c);
        out->tcp[4 * r + 3] = p[r];
    }
    out->tcp[15] = 1;
    // Energy of what is simulated.
    dVector3 g;
    dWorldGetGravity(s->world, g);
    const Vec3 gv = v3(g);
    double ke = 0, pe = 0;
    auto body = [&](dBodyID b) {
        if (!b) return;
        dMass m;
        dBodyGetMass(b, &m);
        Mat3 I;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) I(r, c) = m.I[4 * r + c];
        const Mat3 Rb = body_rotation(b);
        const Vec3 w = v3(dBodyGetAngularVel(b)), v = v3(dBodyGetLinearVel(b));
        ke += 0.5 * m.mass * v.squaredNorm() + 0.5 * w.dot(Rb * I * Rb.transpose() * w);
        pe -= m.mass * gv.dot(v3(dBodyGetPosition(b)));
    };
    for (int k = 0; k < s->n; ++k) body(s->link[k]);
    body(s->ee);
    // Cylindrical base: link 1's kinetic energy is in link 2's body (its
    // axial inertia), its potential energy here.
    if (s->fold) pe -= s->fold_m1 * gv.dot(s->fold_o0 + column_com_offset(s));
    for (int k = 0; k < s->n; ++k) ke += 0.5 * s->D[k] * s->qd[k] * s->qd[k];
    out->kinetic_J = ke;
    out->potential_J = pe;
    out->contact_depth_m = s->depth;
    out->brakes = s->brake_mask;
    return 0;
}

int wt_sim_time_get(const wt_sim *s, double *t_s)
{
    if (!s || !t_s) return -EINVAL;
    *t_s = (double)s->steps * s->cfg.dt_s;
    return 0;
}

int wt_sim_get_stats(const wt_sim *s, wt_sim_stats *out)
{
    if (!s || !out) return -EINVAL;
    *out = s->stats;
    return 0;
}

int wt_sim_set_state(wt_sim *s, const double q[], const double qd[], const double i_A[], int n)
{
    if (!s || !q || n != s->n) return -EINVAL;
    if (!finite_all(q, n) || (qd && !finite_all(qd, n)) || (i_A && !finite_all(i_A, n))) return -EDOM;
    for (int k = 0; k < n; ++k)
        if (q[k] < J(s, k).q_min || q[k] > J(s, k).q_max) return -ERANGE;
    double z[WT_MAX_JOINTS] = {0};
    if (s->stats.diverged) {
        const int rc = build(s);
        if (rc) return rc;
        s->stats.diverged = 0;
    }
    place(s, q, qd ? qd : z);
    for (int k = 0; k < n; ++k) s->i_A[k] = (i_A && has_motor(J(s, k))) ? i_A[k] : 0.0;
    s->contact_now = 0;
    s->depth = 0;
    sample_frame(s, false);
    return 0;
}

size_t wt_sim_state_bytes(const wt_sim *s, void *buf, size_t len)
{
    if (!s) return 0;
    std::vector<unsigned char> b;
    b.reserve(1024);
    put(b, s->steps);
    put(b, s->periods);
    auto body = [&](dBodyID bd) {
        if (!bd) return;
        put_bytes(b, dBodyGetPosition(bd), 3 * sizeof(dReal));
        put_bytes(b, dBodyGetQuaternion(bd), 4 * sizeof(dReal));
        put_bytes(b, dBodyGetLinearVel(bd), 3 * sizeof(dReal));
        put_bytes(b, dBodyGetAngularVel(bd), 3 * sizeof(dReal));
    };
    for (int k = 0; k < s->n; ++k) body(s->link[k]);
    body(s->ee);
    for (int k = 0; k < s->n; ++k) {
        put(b, s->q[k]);
        put(b, s->qd[k]);
        put(b, s->qdd[k]);
        put(b, s->i_A[k]);
        put(b, s->u_V[k]);
        put(b, s->tau_motor[k]);
        put(b, s->frozen[k]);
        put(b, s->q_stick[k]);
        put(b, s->w_rotor[k]);
        put(b, (unsigned char)s->slipping[k]);
    }
    put(b, s->rng.s);
    put(b, s->brake_mask);
    put(b, s->contact_now);
    put(b, s->depth);
    const wt_sim_sensors &f = s->frame;
    put(b, f.seq);
    put(b, f.t_s);
    for (int k = 0; k < s->n; ++k) {
        put(b, f.counts[k]);
        put(b, f.current_A[k]);
    }
    for (int i = 0; i < 3; ++i) put(b, f.force_N[i]);
    put(b, f.normal_force_N);
    if (buf && len >= b.size()) std::memcpy(buf, b.data(), b.size());
    return b.size();
}

int wt_sim_set_workpiece(wt_sim *s, const wt_sim_workpiece *w)
{
    if (!s) return -EINVAL;
    if (!w || w->kind == WT_SIM_WP_NONE) {
        s->has_wp = 0;
        std::memset(&s->wp, 0, sizeof s->wp);
        return 0;
    }
    if (w->kind != WT_SIM_WP_PLANE && w->kind != WT_SIM_WP_CYLINDER && w->kind != WT_SIM_WP_CURVE) return -EINVAL;
    if (!finite_all(w->pose, 16)) return -EDOM;
    if (!rigid(w->pose)) return -EINVAL;
    if (w->kind == WT_SIM_WP_CYLINDER) {
        if (!std::isfinite(w->radius_m)) return -EDOM;
        if (!(w->radius_m > 0)) return -EINVAL;
    }
    if (w->kind == WT_SIM_WP_CURVE && !w->curve) return -EINVAL;
    s->wp = *w;
    s->has_wp = 1;
    return 0;
}

int wt_sim_workpiece_distance(const wt_sim *s, const double p[3], double *dist_m, double n[3], double closest[3])
{
    if (!s || !p || !dist_m) return -EINVAL;
    if (!s->has_wp) return -EINVAL;
    if (!finite_all(p, 3)) return -EDOM;
    Vec3 nw, cw;
    double d;
    const int rc = wp_distance(s, Vec3(p[0], p[1], p[2]), &d, nw, cw);
    if (rc) return rc;
    *dist_m = d;
    for (int i = 0; i < 3; ++i) {
        if (n) n[i] = nw[i];
        if (closest) closest[i] = cw[i];
    }
    return 0;
}

int wt_sim_set_payload(wt_sim *s, const wt_inertial *payload)
{
    if (!s || !payload) return -EINVAL;
    const float *t = payload->inertia_kg_m2;
    const double v[] = {payload->mass_kg, payload->com_m[0], payload->com_m[1], payload->com_m[2],
                        t[0], t[1], t[2], t[3], t[4], t[5]};
    if (!finite_all(v, 10)) return -EDOM;
    if (!inertial_ok(*payload)) return -ERANGE;
    double q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS];
    for (int k = 0; k < s->n; ++k) q[k] = s->q[k], qd[k] = s->qd[k];
    s->payload = *payload;
    const int rc = build(s);
    if (rc) return rc;
    place(s, q, qd);
    return 0;
}

int wt_sim_offset_workpiece(wt_sim *s, const double d_m[3])
{
    if (!s || !d_m) return -EINVAL;
    if (!finite_all(d_m, 3)) return -EDOM;
    if (!s->has_wp) return -EINVAL;
    s->wp.pose[3] += d_m[0];
    s->wp.pose[7] += d_m[1];
    s->wp.pose[11] += d_m[2];
    return 0;
}

int wt_sim_move_workpiece(wt_sim *s, const double M[16])
{
    if (!s || !M) return -EINVAL;
    if (!finite_all(M, 16)) return -EDOM;
    if (!rigid(M) || !s->has_wp) return -EINVAL;
    double P[16];
    wt_tf_mul_f64(M, s->wp.pose, P);
    std::copy(P, P + 16, s->wp.pose);
    return 0;
}

int wt_sim_set_encoder_dropout(wt_sim *s, uint32_t joint_mask, int frames_stop)
{
    if (!s) return -EINVAL;
    if (joint_mask >> s->n) return -EINVAL;
    for (int k = 0; k < s->n; ++k)
        if ((joint_mask >> k & 1u) && !(s->dropout_mask >> k & 1u)) s->frozen[k] = s->frame.counts[k];
    s->dropout_mask = joint_mask;
    s->frames_stop = (joint_mask && frames_stop) ? 1 : 0;
    return 0;
}

int wt_sim_set_encoder_jump(wt_sim *s, int joint, int64_t counts)
{
    if (!s || joint < 0 || joint >= s->n) return -EINVAL;
    if (counts > (INT64_C(1) << 40) || counts < -(INT64_C(1) << 40)) return -ERANGE;
    s->enc_jump[joint] = counts;
    return 0;
}

const char *wt_sim_strerror(int rc)
{
    switch (rc) {
    case 0: return "ok";
    case -EINVAL: return "invalid argument";
    case -EDOM: return "not a finite number";
    case -ERANGE: return "out of range";
    case -ENOMEM: return "out of memory";
    case -EIO: return "integration diverged";
    default: return "unknown error";
    }
}

} // extern "C"

int wt_sim_add_period_hook(wt_sim *s, wt_sim_period_fn fn, void *user)
{
    if (!s || !fn) return -EINVAL;
    for (int h = 0; h < WT_SIM_MAX_HOOKS; ++h)
        if (!s->hook_fn[h]) {
            s->hook_fn[h] = fn;
            s->hook_user[h] = user;
            return 0;
        }
    return -ENOSPC;
}

int wt_sim_remove_period_hook(wt_sim *s, wt_sim_period_fn fn, void *user)
{
    if (!s || !fn) return -EINVAL;
    for (int h = 0; h < WT_SIM_MAX_HOOKS; ++h)
        if (s->hook_fn[h] == fn && s->hook_user[h] == user) {
            s->hook_fn[h] = nullptr;
            s->hook_user[h] = nullptr;
            return 0;
        }
    return -ENOENT;
}
