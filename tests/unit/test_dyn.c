/* Dynamics (wt_dyn.h, wt_dyn_closed.h) against independent computations:
 * the energy-form mass matrix from every body's COM Jacobian, G = ∂V/∂q and
 * the Christoffel form of c by central differences, the kinematics module's FK
 * and Jacobian, central differences of J for J̇q̇, and the closed-form Lagrange
 * models of rr_planar, rtt and pp_gantry (derived in docs/dynamics.md).
 * Random robots perturb every inertial parameter so that no term can hide
 * behind a zero. Seeds are stated per test. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "wt_dyn.h"
#include "wt_dyn_closed.h"
#include "wt_dynref.h"
#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_test.h"

static void random_q(wt_rng *g, const wt_robot *r, double *q, double *qd, double *qdd)
{
    for (int i = 0; i < r->n; ++i) {
        double lo = r->j[i].q_min, hi = r->j[i].q_max;
        if (hi - lo > 2 * M_PI) { lo = -M_PI; hi = M_PI; }
        q[i] = wt_rng_uniform(g, lo, hi);
        if (qd) qd[i] = wt_rng_uniform(g, -r->j[i].qd_max, r->j[i].qd_max);
        if (qdd) qdd[i] = wt_rng_uniform(g, -5, 5);
    }
}

/* A physically valid random inertia: a box of random sides, rotated randomly. */
static void random_body(wt_rng *g, wt_inertial *b, double mmax, double cmax)
{
    const double m = wt_rng_uniform(g, 0.1, mmax);
    const double x = wt_rng_uniform(g, 0.02, 0.3), y = wt_rng_uniform(g, 0.02, 0.3), z = wt_rng_uniform(g, 0.02, 0.3);
    const double D[3] = { m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12 };
    double rv[3], p[3] = { 0, 0, 0 }, T[16];
    for (int k = 0; k < 3; ++k) rv[k] = wt_rng_uniform(g, -2, 2);
    wt_tf_from_pose_f64(p, rv, T);
    double I[9];
    for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += T[4 * a + k] * D[k] * T[4 * c + k];
            I[3 * a + c] = s;
        }
    b->mass_kg = (float)m;
    for (int k = 0; k < 3; ++k) b->com_m[k] = (float)wt_rng_uniform(g, -cmax, cmax);
    const float I6[6] = { (float)I[0], (float)I[4], (float)I[8], (float)I[1], (float)I[2], (float)I[5] };
    memcpy(b->inertia_kg_m2, I6, sizeof I6);
}

static void randomize_inertials(wt_rng *g, wt_robot *r)
{
    for (int i = 0; i < r->n; ++i) random_body(g, &r->j[i].link, 8, 0.3);
    random_body(g, &r->torch, 3, 0.15);
    random_body(g, &r->payload, 0.5, 0.15);
    /* float rounding of the rotated tensor can break PSD at the 1e-8 level; redraw if so */
    if (wt_robot_validate(r, NULL) != WT_OK) randomize_inertials(g, r);
}

static double max_abs(const double *a, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = fmax(m, fabs(a[i]));
    return m;
}

static void check_robot(const char *name, const wt_robot *r, wt_rng *g, int samples)
{
    const int n = r->n;
    const unsigned flag_sets[3] = { WT_DYN_TRUE, WT_DYN_ROTOR, 0u };
    for (int fs = 0; fs < 3; ++fs) {
        const unsigned flags = flag_sets[fs];
        wt_dyn_model_f64 m;
        wt_dyn_model_f32 mf;
        assert_int_equal(wt_dyn_model_init_f64(&m, r, flags), WT_OK);
        assert_int_equal(wt_dyn_model_init_f32(&mf, r, flags), WT_OK);
        for (int s = 0; s < samples; ++s) {
            double q[6], qd[6], qdd[6];
            random_q(g, r, q, qd, qdd);
            /* M: RNEA columns vs the energy form, 1e-12 relative (both double,
             * different algorithms: only rounding separates them). */
            double M[36], Mref[36];
            assert_int_equal(wt_dyn_mass_f64(&m, q, M), WT_OK);
            wt_ref_mass(r, flags, q, Mref);
            const double ms = max_abs(Mref, n * n);
            if (wt_max_abs_diff(M, Mref, n * n) > 1e-12 * ms)
                fail_msg("%s flags %u: M off by %g (scale %g)", name, flags, wt_max_abs_diff(M, Mref, n * n), ms);
            /* symmetric positive definite (rotor inertia or mass on every joint) */
            double x[6], b1[6] = { 1, 1, 1, 1, 1, 1 };
            if (flags & WT_DYN_ROTOR) assert_int_equal(wt_chol_solve_f64(M, n, b1, x), WT_OK);
            /* G: ∂V/∂q by central differences, h = 1e-5: truncation ~h²|V'''| ≈ 1e-8,
             * rounding ~eps|V|/h ≈ 5e-9 for |V| ≲ 300 J; 1e-6 N·m | N leaves 20× margin. */
            double G[6], Gref[6];
            assert_int_equal(wt_dyn_gravity_f64(&m, q, G), WT_OK);
            wt_ref_gravity_fd(r, flags, q, 1e-5, Gref);
            if (wt_max_abs_diff(G, Gref, n) > 1e-6)
                fail_msg("%s flags %u: G off by %g", name, flags, wt_max_abs_diff(G, Gref, n));
            /* c: Christoffel symbols of the reference M, central differences h = 1e-5:
             * error ~ n²|q̇|²(h²|M'''| + eps|M|/h) ≲ 1e-7 here; tolerance 1e-6·(1+|c|). */
            double c[6], cref[6];
            assert_int_equal(wt_dyn_coriolis_f64(&m, q, qd, c), WT_OK);
            wt_ref_coriolis_fd(r, flags, q, qd, 1e-5, cref);
            if (wt_max_abs_diff(c, cref, n) > 1e-6 * (1 + max_abs(cref, n)))
                fail_msg("%s flags %u: c off by %g", name, flags, wt_max_abs_diff(c, cref, n));
            /* one full pass equals the sum of its parts, M q̈ + c + G (rounding only) */
            double tau[6], sum[6];
            assert_int_equal(wt_dyn_rnea_f64(&m, q, qd, qdd, tau), WT_OK);
            for (int i = 0; i < n; ++i) {
                sum[i] = c[i] + G[i];
                for (int j = 0; j < n; ++j) sum[i] += M[i * n + j] * qdd[j];
            }
            if (wt_max_abs_diff(tau, sum, n) > 1e-11 * (1 + max_abs(sum, n)))
                fail_msg("%s: rnea != Mq''+c+G by %g", name, wt_max_abs_diff(tau, sum, n));
            /* single precision: the same τ to 2e-5 of the torque scale (float
             * has 6e-8 relative precision; a chain of n ≤ 6 links with
             * cancellation between links loses ~2 digits). */
            float qf[6], qdf[6], qddf[6], tf[6];
            for (int i = 0; i < n; ++i) { qf[i] = (float)q[i]; qdf[i] = (float)qd[i]; qddf[i] = (float)qdd[i]; }
            double qw[6], qdw[6], qddw[6], tw[6];
            for (int i = 0; i < n; ++i) { qw[i] = qf[i]; qdw[i] = qdf[i]; qddw[i] = qddf[i]; }
            assert_int_equal(wt_dyn_rnea_f64(&m, qw, qdw, qddw, tw), WT_OK);
            assert_int_equal(wt_dyn_rnea_f32(&mf, qf, qdf, qddf, tf), WT_OK);
            double tfd[6];
            for (int i = 0; i < n; ++i) tfd[i] = tf[i];
            const double ts = 1 + max_abs(tw, n) + max_abs(M, n * n);
            if (wt_max_abs_diff(tfd, tw, n) > 2e-5 * ts)
                fail_msg("%s: f32 rnea off by %g (scale %g)", name, wt_max_abs_diff(tfd, tw, n), ts);
        }
    }
}

/* Seed 20261214; every preset, 3 flag sets, 40 samples each. */
static void test_presets_vs_reference(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 20261214);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        check_robot(d.name, &d.robot, &g, 40);
    }
}

/* Seed 99; every preset's chain with every inertial parameter randomized. */
static void test_random_inertials(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 99);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        for (int k = 0; k < 5; ++k) {
            randomize_inertials(&g, &d.robot);
            check_robot(d.name, &d.robot, &g, 8);
        }
    }
}

/* Kinematics from the workspace: T and J equal wt_kin's (1e-12), J̇q̇ equals
 * the central difference (J(q + h q̇) − J(q − h q̇)) q̇ / 2h, h = 1e-6
 * (error ~h²|J'''||q̇|³ + eps/h ≈ 1e-9; tolerance 1e-7). Seed 5. */
static void test_tcp_kinematics(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 5);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        const wt_robot *r = &d.robot;
        const int n = r->n;
        wt_dyn_model_f64 m;
        assert_int_equal(wt_dyn_model_init_f64(&m, r, WT_DYN_TRUE), WT_OK);
        for (int s = 0; s < 50; ++s) {
            double q[6], qd[6], T[16], J[36], Tk[16], Jk[36], a[6];
            random_q(&g, r, q, qd, NULL);
            wt_dyn_ws_f64 ws;
            assert_int_equal(wt_dyn_prepare_f64(&m, q, qd, &ws), WT_OK);
            assert_int_equal(wt_dyn_tcp_f64(&m, &ws, T, J, a), WT_OK);
            assert_int_equal(wt_jacobian_f64(r, q, Jk, Tk), WT_OK);
            assert_true(wt_max_abs_diff(T, Tk, 16) < 1e-12);
            assert_true(wt_max_abs_diff(J, Jk, 6 * n) < 1e-12);
            const double h = 1e-6;
            double qp[6], qm[6], Jp[36], Jm[36], aref[6];
            for (int i = 0; i < n; ++i) { qp[i] = q[i] + h * qd[i]; qm[i] = q[i] - h * qd[i]; }
            wt_jacobian_f64(r, qp, Jp, NULL);
            wt_jacobian_f64(r, qm, Jm, NULL);
            for (int row = 0; row < 6; ++row) {
                double sacc = 0;
                for (int j = 0; j < n; ++j) sacc += (Jp[row * n + j] - Jm[row * n + j]) / (2 * h) * qd[j];
                aref[row] = sacc;
            }
            if (wt_max_abs_diff(a, aref, 6) > 1e-7)
                fail_msg("%s: J'q' off by %g", d.name, wt_max_abs_diff(a, aref, 6));
            double a2[6];
            assert_int_equal(wt_dyn_jdot_qdot_f64(&m, q, qd, a2), WT_OK);
            assert_true(wt_max_abs_diff(a, a2, 6) < 1e-15);
            /* the kinematic form (wt_kin.h: from the frames alone) */
            wt_kin_model_f64 km;
            double R[7][9], o[7][3], Tf[16], a3[6];
            assert_int_equal(wt_kin_model_init_f64(&km, r), WT_OK);
            assert_int_equal(wt_kin_frames_f64(&km, q, R, o, Tf), WT_OK);
            const double pt[3] = { Tf[3], Tf[7], Tf[11] };
            wt_kin_jdot_qdot_from_frames_f64(&km, (const double(*)[9])R, (const double(*)[3])o, pt, qd, a3);
            if (wt_max_abs_diff(a, a3, 6) > 1e-12)
                fail_msg("%s: J'q' from the frames off the RNEA's by %g", d.name, wt_max_abs_diff(a, a3, 6));
        }
    }
}

/* The flags: leaving the EE out equals a robot whose torch and payload have
 * no mass; the rotor flag adds exactly diag(gear² J_rotor). Seed 11. */
static void test_flags(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 11);
    for (int p = 0; wt_robot_preset_names[p]; ++p) {
        wt_robot_desc d;
        wt_test_preset(wt_robot_preset_names[p], &d);
        wt_robot bare = d.robot;
        memset(&bare.torch, 0, sizeof bare.torch);
        memset(&bare.payload, 0, sizeof bare.payload);
        const int n = d.robot.n;
        wt_dyn_model_f64 m_noee, m_bare, m_norot;
        assert_int_equal(wt_dyn_model_init_f64(&m_noee, &d.robot, WT_DYN_ROTOR), WT_OK);
        assert_int_equal(wt_dyn_model_init_f64(&m_bare, &bare, WT_DYN_TRUE), WT_OK);
        assert_int_equal(wt_dyn_model_init_f64(&m_norot, &d.robot, WT_DYN_EE), WT_OK);
        wt_dyn_model_f64 m_true;
        assert_int_equal(wt_dyn_model_init_f64(&m_true, &d.robot, WT_DYN_TRUE), WT_OK);
        for (int s = 0; s < 20; ++s) {
            double q[6], qd[6], qdd[6], t1[6], t2[6], M1[36], M2[36];
            random_q(&g, &d.robot, q, qd, qdd);
            wt_dyn_rnea_f64(&m_noee, q, qd, qdd, t1);
            wt_dyn_rnea_f64(&m_bare, q, qd, qdd, t2);
            assert_true(wt_max_abs_diff(t1, t2, n) < 1e-12);
            /* and the torch matters: τ differs by more than 1 % somewhere */
            double t3[6];
            wt_dyn_rnea_f64(&m_true, q, qd, qdd, t3);
            assert_true(wt_max_abs_diff(t1, t3, n) > 0.01 * max_abs(t3, n));
            wt_dyn_mass_f64(&m_true, q, M1);
            wt_dyn_mass_f64(&m_norot, q, M2);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const wt_motor *mo = &d.robot.j[i].motor;
                    const double want = i == j ? (double)mo->gear * mo->gear * mo->rotor_inertia_kg_m2 : 0.0;
                    assert_true(fabs(M1[i * n + j] - M2[i * n + j] - want) < 1e-12 * (1 + fabs(M1[i * n + j])));
                }
        }
    }
}

/* Closed forms equal the RNEA to 1e-9 (double), on the presets and on random
 * inertials, COM offsets, products of inertia, DH offsets where the closed
 * form allows them, and a tilted base (gravity in every frame-0 direction).
 * Seed 314. */
typedef wt_status (*closed_fn)(const wt_robot *, unsigned, const double *, const double *, double *,
                               double *, double *);

static void closed_case(const char *name, const wt_robot *r, closed_fn fn, wt_rng *g)
{
    const int n = r->n;
    const unsigned flag_sets[3] = { WT_DYN_TRUE, WT_DYN_ROTOR, WT_DYN_EE };
    for (int fs = 0; fs < 3; ++fs) {
        wt_dyn_model_f64 m;
        assert_int_equal(wt_dyn_model_init_f64(&m, r, flag_sets[fs]), WT_OK);
        for (int s = 0; s < 30; ++s) {
            double q[6], qd[6], M[9], c[3], G[3], Mr[9], cr[3], Gr[3];
            random_q(g, r, q, qd, NULL);
            assert_int_equal(fn(r, flag_sets[fs], q, qd, M, c, G), WT_OK);
            wt_dyn_mass_f64(&m, q, Mr);
            wt_dyn_coriolis_f64(&m, q, qd, cr);
            wt_dyn_gravity_f64(&m, q, Gr);
            if (wt_max_abs_diff(M, Mr, n * n) > 1e-9 || wt_max_abs_diff(c, cr, n) > 1e-9 ||
                wt_max_abs_diff(G, Gr, n) > 1e-9)
                fail_msg("%s flags %u: closed form differs: M %g c %g G %g", name, flag_sets[fs],
                         wt_max_abs_diff(M, Mr, n * n), wt_max_abs_diff(c, cr, n), wt_max_abs_diff(G, Gr, n));
        }
    }
}

/* The prepared form (init once, eval per call) is the same arithmetic as
 * the per-call functions, recognises each small preset's kind by structure
 * and refuses the others; its float instance matches the double one. */
static void test_closed_prepared(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 2718);
    const char *names[5] = { "rr_planar", "rtt", "pp_gantry", "rp_helix", "ur5" };
    const int kinds[5] = { WT_DYN_CLOSED_RR, WT_DYN_CLOSED_RTT, WT_DYN_CLOSED_PP, 0, 0 };
    for (int k = 0; k < 5; ++k) {
        wt_robot_desc d;
        wt_test_preset(names[k], &d);
        const wt_robot *r = &d.robot;
        wt_dyn_closed_model_f64 m64;
        wt_dyn_closed_model_f32 m32;
        const wt_status st = wt_dyn_closed_init_f64(&m64, r, WT_DYN_TRUE);
        if (!kinds[k]) {
            assert_int_equal(st, WT_E_ARG);
            assert_int_equal(wt_dyn_closed_init_f32(&m32, r, WT_DYN_TRUE), WT_E_ARG);
            assert_int_equal(wt_dyn_closed_eval_f32(&m32, (const float[6]){ 0 }, NULL, NULL, NULL, NULL), WT_E_ARG);
            continue;
        }
        assert_int_equal(st, WT_OK);
        assert_int_equal(m64.kind, kinds[k]);
        assert_int_equal(wt_dyn_closed_init_f32(&m32, r, WT_DYN_TRUE), WT_OK);
        wt_dyn_model_f64 dm;
        assert_int_equal(wt_dyn_model_init_f64(&dm, r, WT_DYN_TRUE), WT_OK);
        const int n = r->n;
        for (int s = 0; s < 50; ++s) {
            double q[6], qd[6], qdd[6], M[9], c[3], G[3], tau[6], t2[6];
            float qf[6], qdf[6], Mf[9], cf[3], Gf[3];
            random_q(&g, r, q, qd, qdd);
            for (int i = 0; i < n; ++i) { qf[i] = (float)q[i]; qdf[i] = (float)qd[i]; q[i] = qf[i]; qd[i] = qdf[i]; }
            assert_int_equal(wt_dyn_closed_eval_f64(&m64, q, qd, M, c, G), WT_OK);
            assert_int_equal(wt_dyn_closed_eval_f32(&m32, qf, qdf, Mf, cf, Gf), WT_OK);
            for (int i = 0; i < n; ++i) {
                tau[i] = c[i] + G[i];
                for (int j = 0; j < n; ++j) tau[i] += M[i * n + j] * qdd[j];
            }
            wt_dyn_rnea_f64(&dm, q, qd, qdd, t2);
            const double sc = 1 + max_abs(t2, n);
            if (wt_max_abs_diff(tau, t2, n) > 1e-9 * sc) fail_msg("%s: prepared closed form off the RNEA", names[k]);
            for (int i = 0; i < n * n; ++i)
                if (fabs(Mf[i] - M[i]) > 1e-5 * (1 + fabs(M[i]))) fail_msg("%s: f32 M off f64", names[k]);
            for (int i = 0; i < n; ++i)
                if (fabs(cf[i] - c[i]) > 1e-5 * sc || fabs(Gf[i] - G[i]) > 1e-5 * sc) fail_msg("%s: f32 c/G off f64", names[k]);
        }
    }
}

static void test_closed_forms(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 314);
    const char *names[3] = { "rr_planar", "rtt", "pp_gantry" };
    const closed_fn fns[3] = { wt_dyn_closed_rr_f64, wt_dyn_closed_rtt_f64, wt_dyn_closed_pp_f64 };
    for (int k = 0; k < 3; ++k) {
        wt_robot_desc d;
        wt_test_preset(names[k], &d);
        closed_case(names[k], &d.robot, fns[k], &g);
        for (int v = 0; v < 6; ++v) {
            wt_robot r = d.robot;
            randomize_inertials(&g, &r);
            /* offsets the closed form must honour */
            if (k == 0) {
                r.j[0].theta_offset_rad = (float)wt_rng_uniform(&g, -1, 1);
                r.j[1].theta_offset_rad = (float)wt_rng_uniform(&g, -1, 1);
                r.j[0].d_m = (float)wt_rng_uniform(&g, -0.2, 0.2);
                r.j[1].d_m = (float)wt_rng_uniform(&g, -0.2, 0.2);
            } else if (k == 1) {
                r.j[0].theta_offset_rad = (float)wt_rng_uniform(&g, -1, 1);
                r.j[0].d_m = (float)wt_rng_uniform(&g, -0.2, 0.2);
                r.j[1].d_m = (float)wt_rng_uniform(&g, -0.2, 0.2);
                r.j[2].d_m = (float)wt_rng_uniform(&g, -0.2, 0.2);
                r.j[1].alpha_rad = (float)wt_rng_uniform(&g, -3, 3);
            } else {
                for (int i = 0; i < 2; ++i) {
                    r.j[i].a_m = (float)wt_rng_uniform(&g, -0.2, 0.2);
                    r.j[i].alpha_rad = (float)wt_rng_uniform(&g, -3, 3);
                    r.j[i].theta_offset_rad = (float)wt_rng_uniform(&g, -3, 3);
                }
            }
            double p[3] = { 0.1, -0.2, 0.3 }, rv[3], T[16];
            for (int a = 0; a < 3; ++a) rv[a] = wt_rng_uniform(&g, -1.5, 1.5);
            wt_tf_from_pose_f64(p, rv, T);
            for (int a = 0; a < 16; ++a) r.base[a] = (float)T[a];
            if (wt_robot_validate(&r, NULL) != WT_OK) continue; /* float base not rigid to 1e-4: skip */
            closed_case(names[k], &r, fns[k], &g);
        }
    }
}

/* Single precision closed forms agree with double to float accuracy, and the
 * structure check rejects the wrong robot. */
static void test_closed_f32_and_structure(void **state)
{
    (void)state;
    wt_robot_desc rr, rtt, pp, ur5;
    wt_test_preset("rr_planar", &rr);
    wt_test_preset("rtt", &rtt);
    wt_test_preset("pp_gantry", &pp);
    wt_test_preset("ur5", &ur5);
    const float q[3] = { 0.3f, 0.5f, 0.6f }, qd[3] = { 0.4f, -0.2f, 0.3f };
    const double qw[3] = { 0.3f, 0.5f, 0.6f }, qdw[3] = { 0.4f, -0.2f, 0.3f };
    float M[9], c[3], G[3];
    double Md[9], cd[3], Gd[3];
    assert_int_equal(wt_dyn_closed_rtt_f32(&rtt.robot, WT_DYN_TRUE, q, qd, M, c, G), WT_OK);
    assert_int_equal(wt_dyn_closed_rtt_f64(&rtt.robot, WT_DYN_TRUE, qw, qdw, Md, cd, Gd), WT_OK);
    for (int i = 0; i < 9; ++i) assert_true(fabs(M[i] - Md[i]) <= 1e-5 * (1 + fabs(Md[i])));
    for (int i = 0; i < 3; ++i) assert_true(fabs(G[i] - Gd[i]) <= 1e-5 * (1 + fabs(Gd[i])));
    assert_int_equal(wt_dyn_closed_rr_f32(&rr.robot, WT_DYN_TRUE, q, qd, M, c, G), WT_OK);
    assert_int_equal(wt_dyn_closed_pp_f32(&pp.robot, WT_DYN_TRUE, q, qd, M, c, G), WT_OK);
    /* wrong structures */
    assert_int_equal(wt_dyn_closed_rr_f32(&pp.robot, WT_DYN_TRUE, q, qd, M, c, G), WT_E_ARG);
    assert_int_equal(wt_dyn_closed_pp_f32(&rr.robot, WT_DYN_TRUE, q, qd, M, c, G), WT_E_ARG);
    assert_int_equal(wt_dyn_closed_rtt_f32(&ur5.robot, WT_DYN_TRUE, q, qd, M, c, G), WT_E_ARG);
    assert_int_equal(wt_dyn_closed_rr_f32(&rtt.robot, WT_DYN_TRUE, q, qd, M, c, G), WT_E_ARG);
    const float qn[3] = { 0.3f, NAN, 0.1f };
    assert_int_equal(wt_dyn_closed_rtt_f32(&rtt.robot, WT_DYN_TRUE, qn, qd, M, c, G), WT_E_NONFINITE);
}

static void test_bad_input(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("ur5", &d);
    wt_dyn_model_f32 m;
    assert_int_equal(wt_dyn_model_init_f32(NULL, &d.robot, WT_DYN_TRUE), WT_E_ARG);
    assert_int_equal(wt_dyn_model_init_f32(&m, NULL, WT_DYN_TRUE), WT_E_ARG);
    assert_int_equal(wt_dyn_model_init_f32(&m, &d.robot, 0x80u), WT_E_ARG);
    wt_robot bad = d.robot;
    bad.j[2].link.mass_kg = -1.0f;
    assert_int_equal(wt_dyn_model_init_f32(&m, &bad, WT_DYN_TRUE), WT_E_ARG);
    assert_int_equal(wt_dyn_model_init_f32(&m, &d.robot, WT_DYN_TRUE), WT_OK);
    float q[6] = { 0, 0, 0, 0, 0, 0 }, qd[6] = { 0 }, tau[6] = { 7, 7, 7, 7, 7, 7 };
    q[3] = NAN;
    assert_int_equal(wt_dyn_rnea_f32(&m, q, qd, NULL, tau), WT_E_NONFINITE);
    for (int i = 0; i < 6; ++i) assert_true(tau[i] == 7.0f); /* not written */
    q[3] = 0;
    qd[1] = INFINITY;
    assert_int_equal(wt_dyn_coriolis_f32(&m, q, qd, tau), WT_E_NONFINITE);
    qd[1] = 0;
    float qdd[6] = { 0, 0, 0, 0, NAN, 0 };
    assert_int_equal(wt_dyn_rnea_f32(&m, q, qd, qdd, tau), WT_E_NONFINITE);
    assert_int_equal(wt_dyn_rnea_f32(&m, NULL, qd, NULL, tau), WT_E_ARG);
    assert_int_equal(wt_dyn_rnea_f32(&m, q, qd, NULL, NULL), WT_E_ARG);
    assert_int_equal(wt_dyn_mass_f32(&m, q, NULL), WT_E_ARG);
    wt_dyn_ws_f32 ws;
    assert_int_equal(wt_dyn_prepare_f32(&m, q, NULL, &ws), WT_OK);
    wt_dyn_model_f32 m3;
    wt_robot_desc rtt;
    wt_test_preset("rtt", &rtt);
    assert_int_equal(wt_dyn_model_init_f32(&m3, &rtt.robot, WT_DYN_TRUE), WT_OK);
    assert_int_equal(wt_dyn_inverse_f32(&m3, &ws, NULL, WT_DYN_GRAVITY, tau), WT_E_ARG); /* ws of another robot */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_presets_vs_reference),
        cmocka_unit_test(test_random_inertials),
        cmocka_unit_test(test_tcp_kinematics),
        cmocka_unit_test(test_flags),
        cmocka_unit_test(test_closed_forms),
        cmocka_unit_test(test_closed_prepared),
        cmocka_unit_test(test_closed_f32_and_structure),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
