// Operation counts of the control step, measured rather than estimated: the
// numeric templates (wt_linalg_impl.inc, wt_dyn_impl.inc, wt_law_impl.inc)
// are instantiated here with a scalar type that counts every multiply,
// add/subtract, divide, square root and sin/cos. The step is composed exactly
// as wt_law_step_f32 composes it (prepare, tcp, Cartesian law, one RNEA pass,
// the voltage law with the delay-compensated rate). The voltage law itself
// (wt_drive.c, float-only) is re-counted from its formula below.
//
// The figures printed are the ones stated in wt_law.h and wt_dyn.h; the test
// fails if the code grows past those bounds (keep the hot path lean) or if a
// redundant pass appears. Seed 77, 100 random states per robot.
#include <cfloat>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
extern "C" {
#include <cmocka.h>
}

/* ---------------------------------------------------------------- counting scalar */
struct cnt {
    double v;
    static long mul, add, dvd, sq, trig;
    cnt() : v(0) {}
    cnt(double x) : v(x) {}
    cnt(float x) : v(x) {}
    cnt(int x) : v(x) {}
    cnt &operator+=(cnt b) { ++add; v += b.v; return *this; }
    cnt &operator-=(cnt b) { ++add; v -= b.v; return *this; }
    cnt &operator*=(cnt b) { ++mul; v *= b.v; return *this; }
    cnt &operator/=(cnt b) { ++dvd; v /= b.v; return *this; }
    static void reset() { mul = add = dvd = sq = trig = 0; }
};
long cnt::mul, cnt::add, cnt::dvd, cnt::sq, cnt::trig;
static cnt operator+(cnt a, cnt b) { ++cnt::add; return cnt(a.v + b.v); }
static cnt operator-(cnt a, cnt b) { ++cnt::add; return cnt(a.v - b.v); }
static cnt operator*(cnt a, cnt b) { ++cnt::mul; return cnt(a.v * b.v); }
static cnt operator/(cnt a, cnt b) { ++cnt::dvd; return cnt(a.v / b.v); }
static cnt operator-(cnt a) { return cnt(-a.v); }
static bool operator<(cnt a, cnt b) { return a.v < b.v; }
static bool operator>(cnt a, cnt b) { return a.v > b.v; }
static bool operator<=(cnt a, cnt b) { return a.v <= b.v; }
static bool operator>=(cnt a, cnt b) { return a.v >= b.v; }
[[maybe_unused]] static cnt c_sin(cnt a) { ++cnt::trig; return cnt(std::sin(a.v)); }
[[maybe_unused]] static cnt c_cos(cnt a) { ++cnt::trig; return cnt(std::cos(a.v)); }
[[maybe_unused]] static cnt c_atan2(cnt a, cnt b) { ++cnt::trig; return cnt(std::atan2(a.v, b.v)); }
[[maybe_unused]] static cnt c_acos(cnt a) { ++cnt::trig; return cnt(std::acos(a.v)); }
[[maybe_unused]] static cnt c_asin(cnt a) { ++cnt::trig; return cnt(std::asin(a.v)); }
[[maybe_unused]] static cnt c_tan(cnt a) { ++cnt::trig; return cnt(std::tan(a.v)); }
[[maybe_unused]] static cnt c_exp(cnt a) { ++cnt::trig; return cnt(std::exp(a.v)); }
[[maybe_unused]] static cnt c_sqrt(cnt a) { ++cnt::sq; return cnt(std::sqrt(a.v)); }
[[maybe_unused]] static void c_sincos(cnt a, cnt *s, cnt *c) { cnt::trig += 2; *s = cnt(std::sin(a.v)); *c = cnt(std::cos(a.v)); }
[[maybe_unused]] static cnt c_fabs(cnt a) { return cnt(std::fabs(a.v)); }
[[maybe_unused]] static cnt c_fmax(cnt a, cnt b) { return cnt(std::fmax(a.v, b.v)); }
[[maybe_unused]] static cnt c_fmin(cnt a, cnt b) { return cnt(std::fmin(a.v, b.v)); }

#define WT_REAL_INSTANCE 99
#define WT_REAL cnt
#define WT_SFX(n) n##_cnt
#define WT_C(x) (cnt(x))
#define WT_EPS FLT_EPSILON /* the firmware's float tolerances, so branches match f32 */
#define WT_SIN c_sin
#define WT_COS c_cos
#define WT_TAN c_tan
#define WT_ATAN2 c_atan2
#define WT_ACOS c_acos
#define WT_ASIN c_asin
#define WT_SQRT c_sqrt
#define WT_SINCOS(x, s, c) c_sincos((x), (s), (c))
#define WT_FABS c_fabs
#define WT_FMAX c_fmax
#define WT_FMIN c_fmin
#define WT_EXP c_exp
#define WT_ISFINITE(x) (std::isfinite((x).v))

#include "wt_dyn.h"
WT_KIN_DECLARE_TYPES(cnt, _cnt)
WT_DYN_DECLARE_TYPES(cnt, _cnt)

#include "wt_linalg_impl.inc"
#include "wt_kin_impl.inc"
#include "wt_dyn_impl.inc"
#include "wt_law_impl.inc"

extern "C" {
#include "wt_test.h"
}

struct tally { long mul, add, dvd, sq, trig; };
static tally take() { tally t = { cnt::mul, cnt::add, cnt::dvd, cnt::sq, cnt::trig }; cnt::reset(); return t; }
static void addto(tally &a, const tally &b) { a.mul += b.mul; a.add += b.add; a.dvd += b.dvd; a.sq += b.sq; a.trig += b.trig; }

/* wt_drive_voltage_f32's arithmetic per joint, plus the predicted rate of
 * wt_law_step_f32: q̇_p = q̇ + d·dt·q̈_prev + ½dt·q̈ (2 mul, 2 add);
 * s = q̇_p/band (1 div); τ_f = kv q̇_p + c s (2 mul, 1 add);
 * u = R/(k kM)·(τ + τ_f) + k kw q̇_p (1 mul + 1 div, 1 add + 1 mul, 2 mul, 1 add). */
static tally drive_count(int n)
{
    tally t = { 8L * n, 5L * n, 2L * n, 0, 0 };
    return t;
}

struct stepcount { tally prep, tcp, law, inv, drive, total; };

static stepcount count_step(const wt_robot *r, wt_rng *g, int cartesian)
{
    const int n = r->n;
    wt_dyn_model_cnt m;
    assert_int_equal(wt_dyn_model_init_cnt(&m, r, WT_DYN_TRUE), WT_OK);
    cnt q[6], qd[6];
    for (int i = 0; i < n; ++i) {
        double lo = r->j[i].q_min, hi = r->j[i].q_max;
        if (hi - lo > 2 * M_PI) { lo = -M_PI; hi = M_PI; }
        q[i] = wt_rng_uniform(g, lo, hi);
        qd[i] = wt_rng_uniform(g, -r->j[i].qd_max, r->j[i].qd_max);
    }
    stepcount s;
    cnt::reset();
    wt_dyn_ws_cnt ws;
    assert_int_equal(wt_dyn_prepare_cnt(&m, q, qd, &ws), WT_OK);
    s.prep = take();
    cnt qdd[6];
    if (cartesian) {
        cnt T[16], J[36], jd[6];
        assert_int_equal(wt_dyn_tcp_cnt(&m, &ws, T, J, jd), WT_OK);
        s.tcp = take();
        cnt p[3] = { T[3] + 0.01, T[7] - 0.02, T[11] + 0.005 }, R[9], v6[6], a6[6], e[6], ed[6], sig, dmp, qr[6];
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) R[3 * a + b] = T[4 * a + b];
        for (int k = 0; k < 6; ++k) { v6[k] = 0.01 * k; a6[k] = 0.1; }
        cnt::reset();
        const wt_status st = ctrl_track_cart_cnt(15.0, 25.0, 0.02f, 0.05f, n, r->task_dim, r->task_rows, T, J, jd, qd,
                                                 p, R, v6, a6, v6, qr, qdd, e, ed, &sig, &dmp);
        assert_int_equal(st, WT_OK);
        s.law = take();
    } else {
        s.tcp = take();
        cnt qr[6], qdr[6], qddr[6];
        for (int i = 0; i < n; ++i) { qr[i] = q[i] + 0.01; qdr[i] = qd[i]; qddr[i] = 0.1; }
        ctrl_track_joint_cnt(15.0, 25.0, n, q, qd, qr, qdr, qddr, qdd);
        s.law = take();
    }
    cnt tau[6];
    assert_int_equal(wt_dyn_inverse_cnt(&m, &ws, qdd, WT_DYN_VELOCITY | WT_DYN_GRAVITY, tau), WT_OK);
    s.inv = take();
    s.drive = drive_count(n);
    s.total = s.prep;
    addto(s.total, s.tcp);
    addto(s.total, s.law);
    addto(s.total, s.inv);
    addto(s.total, s.drive);
    return s;
}

static void report(const char *name, const char *mode, const stepcount &w, int n)
{
    print_message("%s (n = %d), %s step, worst of 100 states: %ld multiplies, %ld adds, %ld divides, %ld sqrt, "
                  "%ld sin/cos  [prepare %ld, tcp %ld, law %ld, inverse %ld, voltage %ld multiplies]\n",
                  name, n, mode, w.total.mul, w.total.add, w.total.dvd, w.total.sq, w.total.trig, w.prep.mul,
                  w.tcp.mul, w.law.mul, w.inv.mul, w.drive.mul);
}

static stepcount worst_of(const wt_robot *r, int cart)
{
    wt_rng g;
    wt_rng_seed(&g, 77);
    stepcount w = count_step(r, &g, cart);
    for (int k = 1; k < 100; ++k) {
        stepcount s = count_step(r, &g, cart);
        if (s.total.mul > w.total.mul) w = s;
    }
    return w;
}

/* The bounds written in wt_dyn.h and wt_law.h. */
static void test_counts(void **)
{
    wt_robot_desc rtt, ur5;
    wt_test_preset("rtt", &rtt);
    wt_test_preset("ur5", &ur5);
    const stepcount c3 = worst_of(&rtt.robot, 1), c6 = worst_of(&ur5.robot, 1);
    const stepcount j3 = worst_of(&rtt.robot, 0), j6 = worst_of(&ur5.robot, 0);
    report("rtt", "Cartesian", c3, 3);
    report("ur5", "Cartesian", c6, 6);
    report("rtt", "joint", j3, 3);
    report("ur5", "joint", j6, 6);
    /* wt_dyn.h: prepare ≤ 24 + 100 n (the base link rotates zeros: 24
     * multiplies that cost fewer instructions than a branch around them),
     * inverse ≤ 72 n, tcp ≤ 90 + 6 n multiplies */
    assert_true(c3.prep.mul <= 24 + 100 * 3 && c6.prep.mul <= 24 + 100 * 6);
    assert_true(c3.inv.mul <= 72 * 3 && c6.inv.mul <= 72 * 6);
    assert_true(c3.tcp.mul <= 90 + 6 * 3 && c6.tcp.mul <= 90 + 6 * 6);
    /* one sin/cos pair per revolute joint in the step (rtt's two prismatic
     * joints have θ = 0: none), none elsewhere except the rotation error
     * (atan2 in the log map, 6 axes only) */
    assert_true(c3.total.trig == 2 * 1);
    assert_true(c6.total.trig <= 2 * 6 + 1);
    /* wt_law.h: the whole Cartesian step */
    assert_true(c3.total.mul <= 900);
    assert_true(c6.total.mul <= 6500);
    /* joint mode: ≤ 230 n */
    assert_true(j3.total.mul <= 230 * 3 && j6.total.mul <= 230 * 6);
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_counts) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
