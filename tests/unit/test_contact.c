/* Contact tracking with regulated normal force and speed (wt_contact.h) on
 * pp_gantry, in closed loop with a plant written here:
 *  - the TRUE joint-space dynamics (wt_dyn_*_f64, WT_DYN_TRUE: torch,
 *    payload, rotors), Coulomb + viscous friction, DC motors with
 *    inductance (L di/dt = u − R i − k k_ω q̇), RK4 at 0.1 ms;
 *  - the tool held on the edge f(x, y) = 0 by a rigid contact: the normal
 *    force N is the constraint's multiplier, solved each derivative
 *    evaluation from d²f/dt² = −2ζω ḟ − ω² f (Baumgarte, so rounding drift
 *    is pulled back); or, in one test, a compliant edge N = k·δ + c·δ̇;
 *  - one control period of actuation delay; the measured N is the plant's
 *    contact force at the sampling instant.
 * Shown: N − N_pr follows (N0 − N_pr)e^(λt) and settles within 5 % of N_pr,
 * the speed follows v_pr + (v0 − v_pr)e^(γt) and is regulated to v_pr, on a
 * circle and on a sine edge; the force still settles on a compliant edge;
 * leaving the torch out of the law's model costs speed accuracy; saturation
 * freezes the integrator; bad input gives no voltage. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>
#include <stdlib.h>

#include "wt_contact.h"
#include "wt_dyn.h"
#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_test.h"

#define DT 1e-3
#define SUB 10

/* ---------------------------------------------------------------- curves */

typedef struct {
    int kind;                  /* 0 circle (workpiece inside), 1 sine edge (workpiece below) */
    double xc, yc, R;          /* circle */
    double y0, A, k;           /* y = y0 + A sin(k x) */
} curve_t;

static void curve_d(const curve_t *c, double x, double y, double *f, double g[2], double H[3])
{
    if (c->kind == 0) {
        *f = (x - c->xc) * (x - c->xc) + (y - c->yc) * (y - c->yc) - c->R * c->R;
        g[0] = 2 * (x - c->xc);
        g[1] = 2 * (y - c->yc);
        H[0] = 2; H[1] = 0; H[2] = 2;
    } else {
        *f = y - c->y0 - c->A * sin(c->k * x);
        g[0] = -c->A * c->k * cos(c->k * x);
        g[1] = 1;
        H[0] = c->A * c->k * c->k * sin(c->k * x); H[1] = 0; H[2] = 0;
    }
}

/* the controller's callback (float) */
static wt_status curve_f(void *ctx, float x, float y, float *f, float g[2], float H[3])
{
    double fd, gd[2], Hd[3];
    curve_d((const curve_t *)ctx, x, y, &fd, gd, Hd);
    *f = (float)fd;
    g[0] = (float)gd[0]; g[1] = (float)gd[1];
    H[0] = (float)Hd[0]; H[1] = (float)Hd[1]; H[2] = (float)Hd[2];
    return WT_OK;
}

/* ---------------------------------------------------------------- plant */

typedef struct {
    const wt_robot *r;
    wt_dyn_model_f64 m;
    const curve_t *cv;
    double J[4], p0[2];
    double q[2], qd[2], i[2];
    int compliant;
    double kc, cc;             /* compliant edge: N/m, N·s/m */
    double N;                  /* contact force at the last evaluation */
    double N_min;              /* the smallest N seen (a rigid contact must stay in compression) */
} cplant;

static double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

static void cplant_init(cplant *p, const wt_robot *r, const curve_t *cv)
{
    memset(p, 0, sizeof *p);
    p->r = r;
    p->cv = cv;
    assert_int_equal(wt_dyn_model_init_f64(&p->m, r, WT_DYN_TRUE), WT_OK);
    double q0[2] = { 0, 0 }, T[16], J6[12];
    wt_jacobian_f64(r, q0, J6, T);
    for (int k = 0; k < 2; ++k) {
        const int row = r->task_rows[k];
        p->p0[k] = T[4 * row + 3];
        p->J[2 * k] = J6[2 * row];
        p->J[2 * k + 1] = J6[2 * row + 1];
    }
    p->N_min = 1e30;
}

/* ds/dt for s = (q, q̇, i); also p->N. */
static void cplant_deriv(cplant *p, const double *s, const double u[2], double *ds)
{
    const double *q = s, *qd = s + 2, *cur = s + 4;
    double M[4], h[2], rhs[2];
    wt_dyn_mass_f64(&p->m, q, M);
    wt_dyn_rnea_f64(&p->m, q, qd, NULL, h);
    for (int i = 0; i < 2; ++i) {
        const wt_motor *mo = &p->r->j[i].motor;
        rhs[i] = (double)mo->gear * mo->kM_Nm_per_A * cur[i] - mo->kv * qd[i] - mo->coulomb * sgn(qd[i]) - h[i];
    }
    const double *J = p->J;
    const double x = p->p0[0] + J[0] * q[0] + J[1] * q[1], y = p->p0[1] + J[2] * q[0] + J[3] * q[1];
    const double xd[2] = { J[0] * qd[0] + J[1] * qd[1], J[2] * qd[0] + J[3] * qd[1] };
    double f, g[2], H[3];
    curve_d(p->cv, x, y, &f, g, H);
    const double Gn = hypot(g[0], g[1]), n[2] = { g[0] / Gn, g[1] / Gn };
    const double Jtn[2] = { J[0] * n[0] + J[2] * n[1], J[1] * n[0] + J[3] * n[1] }; /* Jᵀ n */
    double N;
    if (!p->compliant) {
        /* g·J q̈ = −ẋᵀHẋ − 2ζω g·ẋ − ω² f, q̈ = M⁻¹(rhs + Jᵀn N) */
        const double wb = 200, zb = 1;
        const double xHx = xd[0] * (H[0] * xd[0] + H[1] * xd[1]) + xd[1] * (H[1] * xd[0] + H[2] * xd[1]);
        const double gxd = g[0] * xd[0] + g[1] * xd[1];
        const double R = -xHx - 2 * zb * wb * gxd - wb * wb * f;
        double a0[2], a1[2];
        wt_chol_solve_f64(M, 2, rhs, a0);
        wt_chol_solve_f64(M, 2, Jtn, a1);
        const double gJa0 = g[0] * (J[0] * a0[0] + J[1] * a0[1]) + g[1] * (J[2] * a0[0] + J[3] * a0[1]);
        const double gJa1 = g[0] * (J[0] * a1[0] + J[1] * a1[1]) + g[1] * (J[2] * a1[0] + J[3] * a1[1]);
        N = (R - gJa0) / gJa1;
    } else {
        /* penetration δ = −f/|∇f| (first order), rate −n·ẋ */
        const double del = -f / Gn, deld = -(n[0] * xd[0] + n[1] * xd[1]);
        N = del > 0 ? fmax(0.0, p->kc * del + p->cc * deld) : 0.0;
    }
    p->N = N;
    for (int i = 0; i < 2; ++i) rhs[i] += Jtn[i] * N;
    double qdd[2];
    wt_chol_solve_f64(M, 2, rhs, qdd);
    for (int i = 0; i < 2; ++i) {
        const wt_motor *mo = &p->r->j[i].motor;
        ds[i] = qd[i];
        ds[2 + i] = qdd[i];
        ds[4 + i] = (u[i] - mo->R_ohm * cur[i] - (double)mo->kw_V_s_per_rad * mo->gear * qd[i]) / mo->L_H;
    }
}

/* The contact force at the current state (what a force sensor reads). */
static double cplant_force(cplant *p, const double u[2])
{
    double s[6] = { p->q[0], p->q[1], p->qd[0], p->qd[1], p->i[0], p->i[1] }, ds[6];
    cplant_deriv(p, s, u, ds);
    return p->N;
}

static void cplant_run(cplant *p, const double u[2], double T)
{
    const double h = T / SUB;
    double s[6] = { p->q[0], p->q[1], p->qd[0], p->qd[1], p->i[0], p->i[1] }, k1[6], k2[6], k3[6], k4[6], tmp[6];
    for (int st = 0; st < SUB; ++st) {
        cplant_deriv(p, s, u, k1);
        p->N_min = fmin(p->N_min, p->N);
        for (int e = 0; e < 6; ++e) tmp[e] = s[e] + 0.5 * h * k1[e];
        cplant_deriv(p, tmp, u, k2);
        for (int e = 0; e < 6; ++e) tmp[e] = s[e] + 0.5 * h * k2[e];
        cplant_deriv(p, tmp, u, k3);
        for (int e = 0; e < 6; ++e) tmp[e] = s[e] + h * k3[e];
        cplant_deriv(p, tmp, u, k4);
        for (int e = 0; e < 6; ++e) s[e] += h / 6 * (k1[e] + 2 * k2[e] + 2 * k3[e] + k4[e]);
    }
    p->q[0] = s[0]; p->q[1] = s[1]; p->qd[0] = s[2]; p->qd[1] = s[3]; p->i[0] = s[4]; p->i[1] = s[5];
}

/* Put the tool on the curve at task point (x, y), moving along the tangent
 * t = dir·(−n_y, n_x) at speed v0, with motor currents that hold gravity,
 * overcome friction, supply the centripetal acceleration and press with N0
 * (so N(0) = N0 and the motion is steady). u gets the matching voltages. */
static void cplant_place(cplant *p, double x, double y, double N0, double v0, int dir, double u[2])
{
    const double *J = p->J, det = J[0] * J[3] - J[1] * J[2];
    const double Ji[4] = { J[3] / det, -J[1] / det, -J[2] / det, J[0] / det };
    const double bx = x - p->p0[0], by = y - p->p0[1];
    p->q[0] = Ji[0] * bx + Ji[1] * by;
    p->q[1] = Ji[2] * bx + Ji[3] * by;
    double f, g[2], H[3];
    curve_d(p->cv, x, y, &f, g, H);
    const double Gn = hypot(g[0], g[1]), n[2] = { g[0] / Gn, g[1] / Gn };
    const double t[2] = { -dir * n[1], dir * n[0] };
    const double xd[2] = { v0 * t[0], v0 * t[1] };
    p->qd[0] = Ji[0] * xd[0] + Ji[1] * xd[1];
    p->qd[1] = Ji[2] * xd[0] + Ji[3] * xd[1];
    /* ẍ = a_n n (steady speed on the curve), q̈ = J⁻¹ ẍ; Q = M q̈ + h − Jᵀ n N0 + friction */
    const double xHx = xd[0] * (H[0] * xd[0] + H[1] * xd[1]) + xd[1] * (H[1] * xd[0] + H[2] * xd[1]);
    const double an = -xHx / Gn, xdd[2] = { an * n[0], an * n[1] };
    const double qdd[2] = { Ji[0] * xdd[0] + Ji[1] * xdd[1], Ji[2] * xdd[0] + Ji[3] * xdd[1] };
    double tau[2];
    wt_dyn_rnea_f64(&p->m, p->q, p->qd, qdd, tau);
    for (int i = 0; i < 2; ++i) {
        const wt_motor *mo = &p->r->j[i].motor;
        const double Jtn = J[i] * n[0] + J[2 + i] * n[1];
        const double Q = tau[i] - Jtn * N0 + mo->kv * p->qd[i] + mo->coulomb * sgn(p->qd[i]);
        p->i[i] = Q / ((double)mo->gear * mo->kM_Nm_per_A);
        u[i] = mo->R_ohm * p->i[i] + (double)mo->kw_V_s_per_rad * mo->gear * p->qd[i];
    }
}

/* ---------------------------------------------------------------- runs */

typedef struct {
    int steps;
    double N[3001], v[3001], dist[3001];
    uint32_t frozen, sat0, sat1;
    float Nc_end;
} crun_t;

static crun_t g_cr;

static void run_contact(const wt_robot *r, const curve_t *cv, const wt_contact_params *prm, double x0, double y0,
                        double N0, double v0, int compliant, int steps, crun_t *out)
{
    cplant pl;
    cplant_init(&pl, r, cv);
    pl.compliant = compliant;
    pl.kc = 2e5;
    pl.cc = 3e3;
    double u_prev[2];
    cplant_place(&pl, x0, y0, N0, v0, prm->dir, u_prev);
    if (compliant) {
        /* start pressed in by N0/k so the spring carries N0 */
        double f, g[2], H[3];
        curve_d(cv, x0, y0, &f, g, H);
        const double Gn = hypot(g[0], g[1]), d = N0 / pl.kc;
        cplant_place(&pl, x0 - d * g[0] / Gn, y0 - d * g[1] / Gn, N0, v0, prm->dir, u_prev);
    }
    wt_contact_cfg cfg;
    assert_int_equal(wt_contact_cfg_init(&cfg, r, prm), WT_OK);
    wt_contact_state st;
    wt_contact_state_init(&st);
    out->steps = steps;
    for (int k = 0; k < steps; ++k) {
        const double N = cplant_force(&pl, u_prev);
        const double *J = pl.J;
        const double xd[2] = { J[0] * pl.qd[0] + J[1] * pl.qd[1], J[2] * pl.qd[0] + J[3] * pl.qd[1] };
        const double x = pl.p0[0] + J[0] * pl.q[0] + J[1] * pl.q[1], y = pl.p0[1] + J[2] * pl.q[0] + J[3] * pl.q[1];
        double f, g[2], H[3];
        curve_d(cv, x, y, &f, g, H);
        const double Gn = hypot(g[0], g[1]);
        const double tx = -prm->dir * g[1] / Gn, ty = prm->dir * g[0] / Gn;
        out->N[k] = N;
        out->v[k] = tx * xd[0] + ty * xd[1];
        out->dist[k] = f / Gn;
        const float qf[2] = { (float)pl.q[0], (float)pl.q[1] }, qdf[2] = { (float)pl.qd[0], (float)pl.qd[1] };
        wt_contact_out o;
        assert_int_equal(wt_contact_step_f32(&cfg, &st, curve_f, (void *)cv, qf, qdf, (float)N, (float)DT, &o),
                         WT_OK);
        cplant_run(&pl, u_prev, DT);
        for (int i = 0; i < 2; ++i) {
            assert_true(fabsf(o.u_V[i]) <= r->j[i].motor.supply_V);
            u_prev[i] = o.u_V[i];
        }
    }
    out->frozen = st.frozen_steps;
    out->Nc_end = st.N_c_N;
    out->sat0 = st.sat_steps[0];
    out->sat1 = st.sat_steps[1];
    if (!compliant) assert_true(pl.N_min > 0); /* the rigid contact never pulled */
}

/* max_t |y(t) − (y_end + (y0 − y_end) e^(rate t))| / |y0 − y_end| */
static double exp_dev(const double *y, int steps, double y0, double y_end, double rate)
{
    double dev = 0;
    for (int k = 0; k < steps; ++k) dev = fmax(dev, fabs(y[k] - (y_end + (y0 - y_end) * exp(rate * k * DT))));
    return dev / fabs(y0 - y_end);
}

/* slope of ln|y − y_end| over [a, b) */
static double fit(const double *y, double y_end, int a, int b)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = a; k < b; ++k) {
        const double t = k * DT, l = log(fabs(y[k] - y_end));
        sx += t; sy += l; sxx += t * t; sxy += t * l;
    }
    const int N = b - a;
    return (N * sxy - sx * sy) / (N * sxx - sx * sx);
}

/* Tolerances. The rigid plant realises the law's model except for the
 * actuation delay (λ·1.5 dt = 0.03), the electrical lag that the k1 term
 * cancels only to first order, and Coulomb friction inside the ramp while
 * the tool starts from rest. Measured deviations are ≲ 2 %; 5 % of the
 * initial error bounds them and would fail for a wrong rate, sign or a
 * missing term (the torch mass alone shifts the speed by > 20 %). Settling:
 * |N − N_pr| < 5 % of N_pr after 4/|λ| (the brief's criterion), speed
 * within 2 % of v_pr after 6/|γ|. */
static void check_run(const char *what, const crun_t *cr, const wt_contact_params *p, double N0, double v0,
                      int shape)
{
    const double devN = exp_dev(cr->N, cr->steps, N0, p->N_pr_N, p->lambda_per_s);
    const double devV = exp_dev(cr->v, cr->steps, v0, p->v_pr_m_s, p->gamma_per_s);
    const int a = (int)(0.5 / -p->lambda_per_s / DT), b = (int)(3.0 / -p->lambda_per_s / DT);
    const double rN = fit(cr->N, p->N_pr_N, a, b);
    const int av = (int)(0.5 / -p->gamma_per_s / DT), bv = (int)(3.0 / -p->gamma_per_s / DT);
    const double rV = fit(cr->v, p->v_pr_m_s, av, bv);
    double worstN = 0, worstV = 0, worstD = 0;
    for (int k = (int)(4.0 / -p->lambda_per_s / DT); k < cr->steps; ++k)
        worstN = fmax(worstN, fabs(cr->N[k] - p->N_pr_N));
    for (int k = (int)(6.0 / -p->gamma_per_s / DT); k < cr->steps; ++k)
        worstV = fmax(worstV, fabs(cr->v[k] - p->v_pr_m_s));
    for (int k = 0; k < cr->steps; ++k) worstD = fmax(worstD, fabs(cr->dist[k]));
    print_message("%s: N %.1f → %.1f N, v %.1f → %.1f mm/s: deviation from e^(λt) %.2f %%, fitted rate %.2f/s (λ = %.0f), "
                  "settled within %.2f %%; speed: deviation from e^(γt) %.2f %%, fitted rate %.2f/s "
                  "(γ = %.0f), settled within %.2f %%; off the curve ≤ %.2g m\n",
                  what, N0, (double)p->N_pr_N, 1e3 * v0, 1e3 * p->v_pr_m_s, 100 * devN, rN, (double)p->lambda_per_s,
                  100 * worstN / p->N_pr_N, 100 * devV, rV, (double)p->gamma_per_s,
                  100 * worstV / p->v_pr_m_s, worstD);
    if (shape) {
        assert_true(devN < 0.05);
        assert_true(devV < 0.05);
    }
    assert_true(fabs(rN - p->lambda_per_s) < 0.05 * fabs(p->lambda_per_s));
    assert_true(fabs(rV - p->gamma_per_s) < 0.05 * fabs(p->gamma_per_s));
    assert_true(worstN < 0.05 * p->N_pr_N);
    assert_true(worstV < 0.02 * p->v_pr_m_s);
    assert_int_equal(cr->frozen, 0);
}

static void test_circle(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("pp_gantry", &d);
    curve_t cv = { .kind = 0, .xc = 0.0, .yc = 0.2, .R = 0.2 };
    wt_contact_params p;
    wt_contact_params_default(&p);
    p.v_pr_m_s = 0.02f;
    p.dir = -1; /* t = (n_y, −n_x): clockwise, over the top toward +x */
    /* start 0.3 rad past the top, so no joint rate crosses zero */
    const double th = 0.3;
    run_contact(&d.robot, &cv, &p, cv.xc + cv.R * sin(th), cv.yc + cv.R * cos(th), 5.0, 0.005, 0, 1500, &g_cr);
    check_run("circle R 0.2 m", &g_cr, &p, 5.0, 0.005, 1);
    /* from above the programmed force, and other rates */
    p.lambda_per_s = -30.0f;
    p.gamma_per_s = -15.0f;
    p.N_pr_N = 25.0f;
    run_contact(&d.robot, &cv, &p, cv.xc + cv.R * sin(th), cv.yc + cv.R * cos(th), 60.0, 0.04, 0, 1500, &g_cr);
    check_run("circle, from above", &g_cr, &p, 60.0, 0.04, 1);
    /* from rest: Coulomb friction inside the compensation ramp holds the
     * first millimetres back (the shape is not the law's), but the rates and
     * the settling are */
    wt_contact_params_default(&p);
    p.v_pr_m_s = 0.02f;
    p.dir = -1;
    run_contact(&d.robot, &cv, &p, cv.xc + cv.R * sin(th), cv.yc + cv.R * cos(th), 5.0, 0.0, 0, 1500, &g_cr);
    check_run("circle, from rest", &g_cr, &p, 5.0, 0.0, 0);
}

static void test_sine_edge(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("pp_gantry", &d);
    /* y = 0.3 + 0.02 sin(10 x): curvature up to 2 /m, H varies (∂H/∂x ≠ 0) */
    curve_t cv = { .kind = 1, .y0 = 0.3, .A = 0.02, .k = 10 };
    wt_contact_params p;
    wt_contact_params_default(&p);
    p.dir = -1; /* t = (n_y, −n_x) ≈ +x */
    p.v_pr_m_s = 0.03f;
    const double x0 = 0.05;
    run_contact(&d.robot, &cv, &p, x0, cv.y0 + cv.A * sin(cv.k * x0), 10.0, 0.01, 0, 2000, &g_cr);
    check_run("sine edge", &g_cr, &p, 10.0, 0.01, 1);
}

/* A compliant edge (2e5 N/m, 3e3 N·s/m): N is no longer set by the applied
 * force alone, N_c acts as an integral force controller; the force still
 * settles to N_pr within 5 % and the speed to v_pr within 2 %. */
static void test_compliant_edge(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("pp_gantry", &d);
    curve_t cv = { .kind = 0, .xc = 0.0, .yc = 0.2, .R = 0.2 };
    wt_contact_params p;
    wt_contact_params_default(&p);
    p.dir = -1;
    p.v_pr_m_s = 0.02f;
    const double th = 0.3;
    run_contact(&d.robot, &cv, &p, cv.xc + cv.R * sin(th), cv.yc + cv.R * cos(th), 5.0, 0.0, 1, 2000, &g_cr);
    double worstN = 0, worstV = 0;
    for (int k = 1000; k < g_cr.steps; ++k) {
        worstN = fmax(worstN, fabs(g_cr.N[k] - p.N_pr_N));
        worstV = fmax(worstV, fabs(g_cr.v[k] - p.v_pr_m_s));
    }
    print_message("compliant edge: after 1 s |N − N_pr| ≤ %.2f %% of N_pr, |v − v_pr| ≤ %.2f %% of v_pr\n",
                  100 * worstN / p.N_pr_N, 100 * worstV / p.v_pr_m_s);
    assert_true(worstN < 0.05 * p.N_pr_N);
    assert_true(worstV < 0.02 * p.v_pr_m_s);
}

/* The torch (2.7 kg with the payload) left out of the law's M_x and G_x:
 * the force still settles (N_c integrates the error) but the speed law,
 * which has no integral action, misses v_pr by the torch's weight along the
 * tangent divided by γ·m. */
static void test_ee_mass_in_contact_law(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("pp_gantry", &d);
    curve_t cv = { .kind = 0, .xc = 0.0, .yc = 0.2, .R = 0.2 };
    wt_contact_params p;
    wt_contact_params_default(&p);
    p.dir = -1;
    p.v_pr_m_s = 0.02f;
    const double th = 0.3;
    double verr[2];
    for (int ee = 1; ee >= 0; --ee) {
        p.model_ee = (uint8_t)ee;
        run_contact(&d.robot, &cv, &p, cv.xc + cv.R * sin(th), cv.yc + cv.R * cos(th), 5.0, 0.01, 0, 1500, &g_cr);
        double s = 0;
        for (int k = 1000; k < g_cr.steps; ++k) s += fabs(g_cr.v[k] - p.v_pr_m_s);
        verr[ee] = s / (g_cr.steps - 1000);
        print_message("contact law, model_ee %s: mean |v − v_pr| after 1 s %.3f mm/s (v_pr %.0f mm/s), final N %.2f N\n",
                      ee ? "on " : "off", 1e3 * verr[ee], 1e3 * p.v_pr_m_s, g_cr.N[g_cr.steps - 1]);
        assert_true(fabs(g_cr.N[g_cr.steps - 1] - p.N_pr_N) < 0.05 * p.N_pr_N);
    }
    assert_true(verr[0] > 10 * verr[1]);
}

/* Saturation freezes the force integrator: with a 0.4 V supply the x axis
 * cannot push 150 N·sin(0.3) ≈ 44 N (it needs k2·44 N ≈ 0.47 V). */
static void test_antiwindup(void **state)
{
    (void)state;
    wt_robot_desc d;
    wt_test_preset("pp_gantry", &d);
    d.robot.j[1].motor.supply_V = 0.4f; /* the x axis only */
    curve_t cv = { .kind = 0, .xc = 0.0, .yc = 0.2, .R = 0.2 };
    wt_contact_params p;
    wt_contact_params_default(&p);
    p.dir = -1;
    p.N_pr_N = 150.0f;
    p.N_max_N = 400.0f;
    const double th = 0.3;
    run_contact(&d.robot, &cv, &p, cv.xc + cv.R * sin(th), cv.yc + cv.R * cos(th), 5.0, 0.0, 0, 600, &g_cr);
    print_message("anti-windup: %u of %d steps saturated (joint 1: %u, joint 2: %u), integrator frozen in them; "
                  "max N %.1f N\n", g_cr.frozen, g_cr.steps, g_cr.sat0, g_cr.sat1, g_cr.N[g_cr.steps - 1]);
    assert_true(g_cr.frozen > 100);
    assert_true(g_cr.sat0 + g_cr.sat1 >= g_cr.frozen);
    /* frozen where saturation began, not wound up toward N_max */
    print_message("anti-windup: N_c at the end %.1f N (N_max %.0f N)\n", (double)g_cr.Nc_end, (double)p.N_max_N);
    assert_true(g_cr.Nc_end < 150.0f);
}

static wt_status curve_bad(void *ctx, float x, float y, float *f, float g[2], float H[3])
{
    (void)ctx; (void)x; (void)y;
    *f = 0; g[0] = g[1] = 0; H[0] = H[1] = H[2] = 0;
    return WT_OK;
}

static wt_status curve_fails(void *ctx, float x, float y, float *f, float g[2], float H[3])
{
    (void)ctx; (void)x; (void)y; (void)f; (void)g; (void)H;
    return WT_E_RANGE;
}

static void test_bad_input(void **state)
{
    (void)state;
    wt_robot_desc d, rr;
    wt_test_preset("pp_gantry", &d);
    wt_test_preset("rr_planar", &rr);
    wt_contact_params p;
    wt_contact_params_default(&p);
    wt_contact_cfg cfg;
    assert_int_equal(wt_contact_cfg_init(&cfg, &rr.robot, &p), WT_E_ARG); /* not a PP robot */
    p.lambda_per_s = 5.0f;
    assert_int_equal(wt_contact_cfg_init(&cfg, &d.robot, &p), WT_E_ARG); /* λ must be < 0 */
    wt_contact_params_default(&p);
    p.N_max_N = 10.0f;
    assert_int_equal(wt_contact_cfg_init(&cfg, &d.robot, &p), WT_E_ARG);
    wt_contact_params_default(&p);
    assert_int_equal(wt_contact_cfg_init(&cfg, &d.robot, &p), WT_OK);
    /* k1, k2 from the motor: L/(k kM), R/(k kM) */
    const wt_motor *m = &d.robot.j[0].motor;
    assert_true(fabsf(cfg.k1[0] - m->L_H / (m->gear * m->kM_Nm_per_A)) < 1e-9f);
    assert_true(fabsf(cfg.k2[0] - m->R_ohm / (m->gear * m->kM_Nm_per_A)) < 1e-7f);
    wt_contact_state st;
    wt_contact_state_init(&st);
    curve_t cv = { .kind = 0, .xc = 0.0, .yc = 0.2, .R = 0.2 };
    const float q[2] = { 0.4f, 0.0f }, qd[2] = { 0, 0 };
    wt_contact_out o;
    assert_int_equal(wt_contact_step_f32(&cfg, &st, curve_f, &cv, q, qd, 10.0f, 1e-3f, &o), WT_OK);
    assert_int_equal(wt_contact_step_f32(&cfg, &st, curve_f, &cv, q, qd, NAN, 1e-3f, &o), WT_E_NONFINITE);
    for (int i = 0; i < 2; ++i) { assert_true(o.u_V[i] == 0.0f); assert_int_equal(o.saturated[i], 1); }
    assert_int_equal(wt_contact_step_f32(&cfg, &st, curve_f, &cv, q, qd, 10.0f, 0.0f, &o), WT_E_ARG);
    assert_int_equal(wt_contact_step_f32(&cfg, &st, curve_f, &cv, q, qd, 10.0f, 0.1f, &o), WT_E_ARG); /* |λ|dt */
    assert_int_equal(wt_contact_step_f32(&cfg, &st, curve_bad, NULL, q, qd, 10.0f, 1e-3f, &o), WT_E_SINGULAR);
    assert_int_equal(wt_contact_step_f32(&cfg, &st, curve_fails, NULL, q, qd, 10.0f, 1e-3f, &o), WT_E_RANGE);
    assert_int_equal(wt_contact_step_f32(&cfg, &st, NULL, NULL, q, qd, 10.0f, 1e-3f, &o), WT_E_ARG);
    assert_int_equal(st.faults, 6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_circle),
        cmocka_unit_test(test_sine_edge),
        cmocka_unit_test(test_compliant_edge),
        cmocka_unit_test(test_ee_mass_in_contact_law),
        cmocka_unit_test(test_antiwindup),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
