/* Tracking, computed torque and voltage laws (wt_law.h) in closed loop with
 * the plant of tests/support/wt_dynref.h: rigid-body dynamics of the TRUE
 * model (torch and payload included), Coulomb + viscous friction, DC motors
 * with inductance, control at 1 kHz, one control period of actuation delay
 * (the voltage computed from the state sampled at t_k acts over
 * [t_{k+1}, t_{k+2})), plant integrated by RK4 at 0.1 ms.
 *
 * What is shown:
 *  - the task error of the Cartesian law follows C1 e^(−λ1 t) + C2 e^(−λ2 t)
 *    with C1, C2 from the initial error and its rate (rtt, rr_planar, ur5
 *    with orientation), and its late decay rate fitted from the simulation
 *    equals λ1;
 *  - the joint-space law does the same for q* − q;
 *  - leaving the torch and payload out of the controller's model makes the
 *    tracking error of the demo motions (rtt helix, ur5 saddle-like path)
 *    much larger — the numbers are printed;
 *  - saturation is flagged and timed; bad input gives no voltage; damping
 *    engages at a singular pose.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wt_law.h"
#include "wt_dynref.h"
#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_test.h"

#define DT 1e-3
#define SUB 10

/* ---------------------------------------------------------------- references */

typedef struct {
    int kind;            /* 0 line, 1 helix, 2 saddle-like closed curve */
    double p0[3], v[3];  /* line: p0 + v t */
    double R[9];         /* constant orientation */
    double c[3], Rh, b, phid; /* helix: centre, radius, pitch, φ̇; axis along world y */
    double sad_r, sad_w; /* saddle: radius, angular rate (x, y circle with z = h cos 2φ) */
    double sad_h;
} ref_t;

/* Desired pose and derivatives at t (double). */
static void ref_eval(const ref_t *rf, double t, double p[3], double v[3], double a[3])
{
    if (rf->kind == 0) {
        for (int k = 0; k < 3; ++k) {
            p[k] = rf->p0[k] + rf->v[k] * t;
            v[k] = rf->v[k];
            a[k] = 0;
        }
    } else if (rf->kind == 1) {
        /* (R cos φ, bφ/2π, R sin φ) around c, φ = φ̇ t */
        const double ph = rf->phid * t, w = rf->phid, c = rf->b / (2 * M_PI);
        p[0] = rf->c[0] + rf->Rh * cos(ph); p[1] = rf->c[1] + c * ph; p[2] = rf->c[2] + rf->Rh * sin(ph);
        v[0] = -rf->Rh * w * sin(ph); v[1] = c * w; v[2] = rf->Rh * w * cos(ph);
        a[0] = -rf->Rh * w * w * cos(ph); a[1] = 0; a[2] = -rf->Rh * w * w * sin(ph);
    } else {
        /* pipe-saddle-like: (r cos φ, r sin φ, h cos 2φ) around c */
        const double ph = rf->sad_w * t, w = rf->sad_w, r = rf->sad_r, h = rf->sad_h;
        p[0] = rf->c[0] + r * cos(ph); p[1] = rf->c[1] + r * sin(ph); p[2] = rf->c[2] + h * cos(2 * ph);
        v[0] = -r * w * sin(ph); v[1] = r * w * cos(ph); v[2] = -2 * h * w * sin(2 * ph);
        a[0] = -r * w * w * cos(ph); a[1] = -r * w * w * sin(ph); a[2] = -4 * h * w * w * cos(2 * ph);
    }
}

static void ref_fill(const ref_t *rf, double t, wt_law_ref *out)
{
    double p[3], v[3], a[3];
    ref_eval(rf, t, p, v, a);
    memset(out, 0, sizeof *out);
    for (int k = 0; k < 3; ++k) {
        out->cart.p_m[k] = (float)p[k];
        out->cart.v_m_s[k] = (float)v[k];
        out->cart.a_m_s2[k] = (float)a[k];
    }
    for (int k = 0; k < 9; ++k) out->cart.R[k] = (float)rf->R[k];
}

/* 6-row error x* − x of the plant state (double, exact). */
static void task_error(const wt_robot *r, const ref_t *rf, double t, const double q[], const double qd[],
                       double e[6], double ed[6])
{
    double T[16], J[36], p[3], v[3], a[3];
    wt_jacobian_f64(r, q, J, T);
    ref_eval(rf, t, p, v, a);
    const int n = r->n;
    for (int k = 0; k < 3; ++k) e[k] = p[k] - T[4 * k + 3];
    double Te[16] = { 0 };
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) Te[4 * i + j] += rf->R[3 * i + k] * T[4 * j + k];
    Te[15] = 1;
    wt_rotvec_from_tf_f64(Te, e + 3);
    for (int row = 0; row < 6; ++row) {
        double xd = 0;
        for (int j = 0; j < n; ++j) xd += J[row * n + j] * qd[j];
        ed[row] = (row < 3 ? v[row] : 0.0) - xd;
    }
}

/* Newton on the task rows (and full pose for 6 rows) for an initial q. */
static void ik_task(const wt_robot *r, const double p[3], const double R[9], double q[])
{
    const int n = r->n, m = r->task_dim;
    for (int it = 0; it < 50; ++it) {
        double T[16], J[36], e6[6], Jt[36], et[6], dq[6];
        wt_jacobian_f64(r, q, J, T);
        for (int k = 0; k < 3; ++k) e6[k] = p[k] - T[4 * k + 3];
        double Te[16] = { 0 };
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k) Te[4 * i + j] += R[3 * i + k] * T[4 * j + k];
        Te[15] = 1;
        wt_rotvec_from_tf_f64(Te, e6 + 3);
        for (int k = 0; k < m; ++k) {
            et[k] = e6[r->task_rows[k]];
            for (int j = 0; j < n; ++j) Jt[k * n + j] = J[r->task_rows[k] * n + j];
        }
        assert_int_equal(wt_dls_solve_f64(Jt, m, n, et, 0.0, dq), WT_OK);
        for (int j = 0; j < n; ++j) q[j] += dq[j];
    }
}

/* q̇ that makes the task velocity equal the reference's (rows of the task). */
static void qd_for(const wt_robot *r, const double q[], const double v6[6], double qd[])
{
    const int n = r->n, m = r->task_dim;
    double J[36], Jt[36], vt[6];
    wt_jacobian_f64(r, q, J, NULL);
    for (int k = 0; k < m; ++k) {
        vt[k] = v6[r->task_rows[k]];
        for (int j = 0; j < n; ++j) Jt[k * n + j] = J[r->task_rows[k] * n + j];
    }
    assert_int_equal(wt_dls_solve_f64(Jt, m, n, vt, 0.0, qd), WT_OK);
}

/* ---------------------------------------------------------------- simulation */

typedef struct {
    int steps;
    double e[2001][6];   /* task error at each control instant */
    double ed0[6];
    double max_u_frac;   /* max |u| / supply over the run */
    wt_law_state st;
} run_t;

/* Closed loop from (q0, qd0) for `steps` periods; the plant starts with the
 * currents and voltages of steady motion (so no artificial electrical step). */
static void simulate(const wt_robot *r, const wt_law_cfg *cfg, const ref_t *rf, const double q0[],
                     const double qd0[], int steps, run_t *out)
{
    const int n = r->n;
    wt_plant pl;
    assert_int_equal(wt_plant_init(&pl, r, q0, qd0), 0);
    /* currents: the true inverse dynamics at (q0, q̇0, q̈ = 0) plus friction */
    double tau0[6];
    wt_dyn_rnea_f64(&pl.model, q0, qd0, NULL, tau0);
    double u_prev[6];
    for (int i = 0; i < n; ++i) {
        const wt_motor *m = &r->j[i].motor;
        const double tf = m->kv * qd0[i] + m->coulomb * (qd0[i] > 0 ? 1 : qd0[i] < 0 ? -1 : 0);
        pl.i_A[i] = (tau0[i] + tf) / ((double)m->gear * m->kM_Nm_per_A);
        u_prev[i] = m->R_ohm * pl.i_A[i] + (double)m->kw_V_s_per_rad * m->gear * qd0[i];
    }
    wt_law_state_init(&out->st);
    out->steps = steps;
    out->max_u_frac = 0;
    for (int k = 0; k < steps; ++k) {
        const double t = k * DT;
        double ed[6];
        task_error(r, rf, t, pl.q, pl.qd, out->e[k], ed);
        if (k == 0) memcpy(out->ed0, ed, sizeof ed);
        float qf[6], qdf[6];
        for (int i = 0; i < n; ++i) { qf[i] = (float)pl.q[i]; qdf[i] = (float)pl.qd[i]; }
        wt_law_ref ref;
        ref_fill(rf, t, &ref);
        wt_law_out o;
        assert_int_equal(wt_law_step_f32(cfg, &out->st, qf, qdf, &ref, (float)DT, &o), WT_OK);
        /* the plant applies last period's voltage (one period of delay) */
        assert_int_equal(wt_plant_run(&pl, u_prev, DT, SUB), 0);
        for (int i = 0; i < n; ++i) {
            u_prev[i] = o.u_V[i];
            out->max_u_frac = fmax(out->max_u_frac, fabs(o.u_V[i]) / r->j[i].motor.supply_V);
        }
    }
}

/* max over t and task rows of |e_sim − (C1 e^(−λ1 t) + C2 e^(−λ2 t))| / max|e0| */
static double pred_dev(const run_t *run, const wt_robot *r, double l1, double l2)
{
    double e0max = 0, dev = 0;
    for (int k = 0; k < r->task_dim; ++k) e0max = fmax(e0max, fabs(run->e[0][r->task_rows[k]]));
    for (int k = 0; k < r->task_dim; ++k) {
        const int row = r->task_rows[k];
        const double e0 = run->e[0][row], ed0 = run->ed0[row];
        const double C1 = (l2 * e0 + ed0) / (l2 - l1), C2 = e0 - C1;
        for (int s = 0; s < run->steps; ++s) {
            const double t = s * DT;
            dev = fmax(dev, fabs(run->e[s][row] - (C1 * exp(-l1 * t) + C2 * exp(-l2 * t))));
        }
    }
    return dev / e0max;
}

/* Least-squares slope of ln|e| over steps [a, b) (the norm over task rows). */
static double fit_rate(const run_t *run, const wt_robot *r, int a, int b)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const int N = b - a;
    for (int s = a; s < b; ++s) {
        double nn = 0;
        for (int k = 0; k < r->task_dim; ++k) nn += run->e[s][r->task_rows[k]] * run->e[s][r->task_rows[k]];
        const double x = s * DT, y = log(sqrt(nn));
        sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    return -(N * sxy - sx * sy) / (N * sxx - sx * sx);
}

static run_t g_run; /* large; one at a time */
static float g_delay = 1.0f; /* the controller's delay_periods (the plant's delay is 1) */
/* the disturbance observer's ω_d (wt_law_params_default's unless a test
 * isolates one of the paper's mechanisms with the observer off: 0) */
static float g_dob = -1.0f;

static void make_cfg(const wt_robot *r, double l1, double l2, int model_ee, wt_law_mode mode, wt_law_cfg *c)
{
    wt_law_params p;
    wt_law_params_default(&p);
    p.track.lambda1_per_s = (float)l1;
    p.track.lambda2_per_s = (float)l2;
    p.model_ee = (uint8_t)model_ee;
    p.mode = mode;
    p.qd_band = 1e-3f; /* close to the plant's pure sign(q̇) */
    p.delay_periods = g_delay;
    if (g_dob >= 0.0f) p.dob_per_s = g_dob;
    assert_int_equal(wt_law_cfg_init(c, r, &p), WT_OK);
}

static void ident(double R[9]) { for (int k = 0; k < 9; ++k) R[k] = (k % 4 == 0); }

static double g_last_dev, g_last_rate;

/* A line start with an initial offset e0; the robot moving at the reference
 * velocity, so ė(0) = 0 and every joint moves (friction compensated). */
static void line_case(const char *name, const double qs[], const double v[3], const double d[3],
                      const double rot_off[3], double l1, double l2, double tol_dev, double tol_rate, int fit)
{
    wt_robot_desc desc;
    wt_test_preset(name, &desc);
    const wt_robot *r = &desc.robot;
    const int n = r->n;
    double q0[6], T[16];
    memcpy(q0, qs, sizeof(double) * n);
    wt_fk_f64(r, q0, T);
    ref_t rf = { 0 };
    rf.kind = 0;
    double Rs[9], Ro[16], z[3] = { 0, 0, 0 };
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Rs[3 * i + j] = T[4 * i + j];
    wt_tf_from_pose_f64(z, rot_off, Ro);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += Ro[4 * i + k] * Rs[3 * k + j];
            rf.R[3 * i + j] = s;
        }
    for (int k = 0; k < 3; ++k) { rf.p0[k] = T[4 * k + 3] + d[k]; rf.v[k] = v[k]; }
    const double v6[6] = { v[0], v[1], v[2], 0, 0, 0 };
    double qd0[6];
    qd_for(r, q0, v6, qd0);
    wt_law_cfg cfg;
    make_cfg(r, l1, l2, 1, WT_LAW_CARTESIAN, &cfg);
    /* late window where the λ2 mode is below 1 % of the λ1 mode */
    const int a = (int)(log(100.0) / (l2 - l1) / DT) + 1, b = a + 250;
    simulate(r, &cfg, &rf, q0, qd0, b > 600 ? b : 600, &g_run);
    const double dev = pred_dev(&g_run, r, l1, l2);
    const double rate = fit ? fit_rate(&g_run, r, a, b) : l1;
    print_message("%s line, λ = (%g, %g)/s, delay compensation %g: deviation from C1e^-λ1t + C2e^-λ2t = "
                  "%.2f %% of |e0|, fitted late rate %.3f/s%s, max |u| = %.1f %% of supply\n",
                  name, l1, l2, (double)g_delay, 100 * dev, rate, fit ? "" : " (not fitted)", 100 * g_run.max_u_frac);
    g_last_dev = dev;
    g_last_rate = rate;
    if (tol_dev <= 0) return; /* the caller judges */
    if (dev > tol_dev) fail_msg("%s: deviation %.3f > %.3f", name, dev, tol_dev);
    if (fabs(rate - l1) > tol_rate * l1) fail_msg("%s: fitted rate %.3f vs λ1 %.3f", name, rate, l1);
    assert_int_equal(g_run.st.faults, 0);
    for (int i = 0; i < n; ++i) assert_int_equal(g_run.st.sat_steps[i], 0);
}

/* Tolerances: the plant differs from the law's ideal by the actuation delay
 * (compensated to first order in the back-EMF, not in the tracking law:
 * λ2·1.5 dt = 0.06 rad of phase), the motor's L/R ≈ 1.5 ms lag that the
 * steady-state voltage law ignores, Coulomb friction inside the
 * compensation ramp, and float rounding. Measured: < 1 % of |e0| and < 1 %
 * on the fitted rate. 3 % and 3 % hold that with margin and still fail for
 * a wrong sign, a missing λ term, a missing model term or the uncompensated
 * delay (each 5–60 %). */
#define TOL_DEV 0.03
#define TOL_RATE 0.03
static void test_cartesian_decay_rtt(void **state)
{
    (void)state;
    const double qs[3] = { 0.3, 0.45, 0.55 };
    const double v[3] = { -0.015, 0.01, 0.012 }, d[3] = { 0.004, -0.003, 0.005 }, z[3] = { 0, 0, 0 };
    line_case("rtt", qs, v, d, z, 10, 40, TOL_DEV, TOL_RATE, 1);
    line_case("rtt", qs, v, d, z, 15, 25, TOL_DEV, TOL_RATE, 0); /* modes too close to fit one */
}

static void test_cartesian_decay_rr(void **state)
{
    (void)state;
    const double qs[2] = { 0.3, 1.2 };
    const double v[3] = { 0.02, 0.015, 0 }, d[3] = { 0.004, -0.005, 0 }, z[3] = { 0, 0, 0 };
    line_case("rr_planar", qs, v, d, z, 10, 40, TOL_DEV, TOL_RATE, 1);
}

/* ur5: all six rows, an orientation offset of 0.03 rad about a skew axis. */
static void test_cartesian_decay_ur5(void **state)
{
    (void)state;
    const double qs[6] = { 0.3, -1.3, 1.6, -1.9, -1.4, 0.2 };
    const double v[3] = { 0.01, -0.008, 0.006 }, d[3] = { 0.003, 0.004, -0.002 };
    const double ro[3] = { 0.02, -0.015, 0.015 };
    line_case("ur5", qs, v, d, ro, 10, 40, TOL_DEV, TOL_RATE, 1);
    /* the same without the back-EMF delay compensation: the wrists' delayed
     * back-EMF acts as extra inertia and the response leaves the prediction
     * (the paper's law alone: the disturbance observer would absorb much of
     * the missing compensation) */
    g_delay = 0.0f;
    g_dob = 0.0f;
    line_case("ur5", qs, v, d, ro, 10, 40, 0, 0, 1);
    g_delay = 1.0f;
    g_dob = -1.0f;
    assert_true(g_last_dev > TOL_DEV && fabs(g_last_rate - 10) > 0.1 * 10); /* measured 5 % and 15 % */
}

/* Least squares (3 task rows, 2 joints): rp_helix on a helix of its own
 * radius, (0.05 cos φ, bφ/2π, 0.05 sin φ) with q1 = −φ, started off it in
 * both joints. The error stays on the robot's 2-D manifold, where the law's
 * rates hold to first order in the error (curvature of the manifold). */
static void test_cartesian_least_squares(void **state)
{
    (void)state;
    wt_robot_desc desc;
    wt_test_preset("rp_helix", &desc);
    const wt_robot *r = &desc.robot;
    ref_t h = { 0 };
    h.kind = 1;
    /* pitch 0.1 m at 30 mm/s, so the slide moves at 9 mm/s, well outside the
     * friction-compensation ramp (at the 10 mm pitch it would creep at 0.3 mm/s) */
    h.Rh = 0.05; h.b = 0.1;
    h.phid = 2 * M_PI * 0.030 / sqrt(4 * M_PI * M_PI * h.Rh * h.Rh + h.b * h.b);
    ident(h.R);
    const double q0[2] = { 0.04, -0.003 };
    double p[3], v[3], a[3], qd0[2];
    ref_eval(&h, 0, p, v, a);
    const double v6[6] = { v[0], v[1], v[2], 0, 0, 0 };
    qd_for(r, q0, v6, qd0);
    wt_law_cfg cfg;
    make_cfg(r, 10, 40, 1, WT_LAW_CARTESIAN, &cfg);
    simulate(r, &cfg, &h, q0, qd0, 600, &g_run);
    const double dev = pred_dev(&g_run, r, 10, 40);
    const double rate = fit_rate(&g_run, r, 160, 410);
    print_message("rp_helix (least squares, 3 rows, 2 joints): deviation %.2f %% of |e0|, fitted rate %.3f/s\n",
                  100 * dev, rate);
    assert_true(dev < TOL_DEV);
    assert_true(fabs(rate - 10) < TOL_RATE * 10);
    assert_int_equal(g_run.st.faults, 0);
}

/* Joint-space law on rr_planar and rtt: q*(t) = q_a + A sin(ωt). */
static void joint_case(const char *name, const double qa[], const double A[], double w, const double e0[],
                       double l1, double l2)
{
    wt_robot_desc desc;
    wt_test_preset(name, &desc);
    const wt_robot *r = &desc.robot;
    const int n = r->n;
    wt_law_cfg cfg;
    make_cfg(r, l1, l2, 1, WT_LAW_JOINT, &cfg);
    wt_plant pl;
    double q0[6], qd0[6];
    for (int i = 0; i < n; ++i) { q0[i] = qa[i] - e0[i]; qd0[i] = A[i] * w; }
    assert_int_equal(wt_plant_init(&pl, r, q0, qd0), 0);
    double tau0[6], u_prev[6];
    wt_dyn_rnea_f64(&pl.model, q0, qd0, NULL, tau0);
    for (int i = 0; i < n; ++i) {
        const wt_motor *m = &r->j[i].motor;
        pl.i_A[i] = (tau0[i] + m->kv * qd0[i] + m->coulomb * (qd0[i] > 0 ? 1 : -1)) / ((double)m->gear * m->kM_Nm_per_A);
        u_prev[i] = m->R_ohm * pl.i_A[i] + (double)m->kw_V_s_per_rad * m->gear * qd0[i];
    }
    wt_law_state st;
    wt_law_state_init(&st);
    double dev = 0, emax = 0;
    for (int i = 0; i < n; ++i) emax = fmax(emax, fabs(e0[i]));
    for (int k = 0; k < 400; ++k) {
        const double t = k * DT;
        wt_law_ref ref;
        memset(&ref, 0, sizeof ref);
        for (int i = 0; i < n; ++i) {
            ref.q[i] = (float)(qa[i] + A[i] * sin(w * t));
            ref.qd[i] = (float)(A[i] * w * cos(w * t));
            ref.qdd[i] = (float)(-A[i] * w * w * sin(w * t));
            const double e = qa[i] + A[i] * sin(w * t) - pl.q[i];
            /* e(0) = e0, ė(0) = 0: C1 = λ2 e0/(λ2−λ1) */
            const double C1 = l2 * e0[i] / (l2 - l1), C2 = e0[i] - C1;
            dev = fmax(dev, fabs(e - (C1 * exp(-l1 * t) + C2 * exp(-l2 * t))));
        }
        float qf[6], qdf[6];
        for (int i = 0; i < n; ++i) { qf[i] = (float)pl.q[i]; qdf[i] = (float)pl.qd[i]; }
        wt_law_out o;
        assert_int_equal(wt_law_step_f32(&cfg, &st, qf, qdf, &ref, (float)DT, &o), WT_OK);
        assert_int_equal(wt_plant_run(&pl, u_prev, DT, SUB), 0);
        for (int i = 0; i < n; ++i) u_prev[i] = o.u_V[i];
    }
    print_message("%s joint law, λ = (%g, %g)/s: deviation from the prediction %.2f %% of |e0|\n", name, l1, l2,
                  100 * dev / emax);
    assert_true(dev / emax < TOL_DEV); /* same budget as the Cartesian cases */
}

static void test_joint_decay(void **state)
{
    (void)state;
    const double qa[2] = { 0.3, 1.2 }, A[2] = { 0.2, -0.3 }, e0[2] = { 0.01, -0.015 };
    joint_case("rr_planar", qa, A, 1.0, e0, 10, 40);
    const double qa3[3] = { 0.2, 0.5, 0.6 }, A3[3] = { 0.1, 0.03, -0.04 }, e03[3] = { 0.01, 0.004, -0.003 };
    joint_case("rtt", qa3, A3, 1.0, e03, 12, 30);
}

/* The paper's point: the torch and payload in the controller's model. The
 * demo motions, tracked with and without them; after a 0.3 s settling the
 * RMS and peak position errors are compared. */
static void ee_case(const char *name, const ref_t *rf, const double qguess[], double *rms_in, double *rms_out,
                    double *pk_in, double *pk_out)
{
    wt_robot_desc desc;
    wt_test_preset(name, &desc);
    const wt_robot *r = &desc.robot;
    const int n = r->n;
    double q0[6], p[3], v[3], a[3], qd0[6];
    memcpy(q0, qguess, sizeof(double) * n);
    ref_eval(rf, 0, p, v, a);
    ik_task(r, p, rf->R, q0);
    const double v6[6] = { v[0], v[1], v[2], 0, 0, 0 };
    qd_for(r, q0, v6, qd0);
    for (int ee = 1; ee >= 0; --ee) {
        wt_law_cfg cfg;
        make_cfg(r, 15, 25, ee, WT_LAW_CARTESIAN, &cfg);
        simulate(r, &cfg, rf, q0, qd0, 2000, &g_run);
        double s2 = 0, pk = 0;
        int cnt = 0;
        for (int k = 300; k < g_run.steps; ++k) {
            const double e2 = g_run.e[k][0] * g_run.e[k][0] + g_run.e[k][1] * g_run.e[k][1] + g_run.e[k][2] * g_run.e[k][2];
            s2 += e2;
            pk = fmax(pk, sqrt(e2));
            ++cnt;
        }
        assert_int_equal(g_run.st.faults, 0);
        if (ee) { *rms_in = sqrt(s2 / cnt); *pk_in = pk; }
        else { *rms_out = sqrt(s2 / cnt); *pk_out = pk; }
        print_message("%s: model_ee %s: RMS position error %.4f mm, peak %.4f mm, max |u| %.1f %% of supply\n",
                      name, ee ? "on " : "off", 1e3 * sqrt(s2 / cnt), 1e3 * pk, 100 * g_run.max_u_frac);
    }
}

/* The small robots' closed-form path (rr, rtt, pp: closed-form M, c, G and
 * the TCP from the chain's frames) gives the RNEA path's step: the same
 * config with the closed form switched off, random states and references,
 * both modes, coulomb_ref on and off; rp_helix and ur5 have no closed form. */
static void test_closed_path_equals_rnea(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 606);
    const char *names[5] = { "rtt", "rr_planar", "pp_gantry", "rp_helix", "ur5" };
    for (int k = 0; k < 5; ++k) {
        wt_robot_desc d;
        wt_test_preset(names[k], &d);
        const wt_robot *r = &d.robot;
        const int n = r->n;
        for (int mode = 0; mode < 2; ++mode)
            for (int cref = 0; cref < 2; ++cref) {
                wt_law_params p;
                wt_law_params_default(&p);
                p.mode = mode ? WT_LAW_JOINT : WT_LAW_CARTESIAN;
                p.coulomb_ref = (uint8_t)cref;
                static wt_law_cfg a, b;
                assert_int_equal(wt_law_cfg_init(&a, r, &p), WT_OK);
                assert_int_equal(a.closed.kind != 0, k < 3);
                b = a;
                b.closed.kind = 0; /* the RNEA */
                for (int t = 0; t < 30; ++t) {
                    float q[6], qd[6], T[16];
                    for (int i = 0; i < n; ++i) {
                        double lo = r->j[i].q_min, hi = r->j[i].q_max;
                        const double mid = 0.5 * (lo + hi), half = 0.4 * (hi - lo);
                        q[i] = (float)wt_rng_uniform(&g, mid - half, mid + half);
                        qd[i] = (float)wt_rng_uniform(&g, -0.3, 0.3) * r->j[i].qd_max;
                    }
                    wt_fk_f32(r, q, T);
                    wt_law_ref ref;
                    memset(&ref, 0, sizeof ref);
                    for (int c = 0; c < 3; ++c) {
                        ref.cart.p_m[c] = T[4 * c + 3] + (float)wt_rng_uniform(&g, -1e-3, 1e-3);
                        ref.cart.v_m_s[c] = (float)wt_rng_uniform(&g, -0.02, 0.02);
                        ref.cart.a_m_s2[c] = (float)wt_rng_uniform(&g, -0.1, 0.1);
                        for (int l = 0; l < 3; ++l) ref.cart.R[3 * c + l] = T[4 * c + l];
                    }
                    for (int i = 0; i < n; ++i) {
                        ref.q[i] = q[i] + (float)wt_rng_uniform(&g, -1e-3, 1e-3);
                        ref.qd[i] = (float)wt_rng_uniform(&g, -0.1, 0.1);
                        ref.qdd[i] = (float)wt_rng_uniform(&g, -1, 1);
                    }
                    wt_law_state sa, sb;
                    wt_law_state_init(&sa);
                    wt_law_state_init(&sb);
                    wt_law_out oa, ob;
                    assert_int_equal(wt_law_step_f32(&a, &sa, q, qd, &ref, 1e-3f, &oa), WT_OK);
                    assert_int_equal(wt_law_step_f32(&b, &sb, q, qd, &ref, 1e-3f, &ob), WT_OK);
                    for (int i = 0; i < n; ++i) {
                        const double tt = fabs((double)oa.tau[i] - ob.tau[i]), tu = fabs((double)oa.u_V[i] - ob.u_V[i]);
                        if (tt > 1e-4 * (1 + fabs(ob.tau[i])) || tu > 1e-3 || oa.saturated[i] != ob.saturated[i])
                            fail_msg("%s mode %d cref %d: joint %d tau %g vs %g, u %g vs %g", names[k], mode, cref, i,
                                     (double)oa.tau[i], (double)ob.tau[i], (double)oa.u_V[i], (double)ob.u_V[i]);
                    }
                }
            }
    }
}

static void test_ee_mass_matters(void **state)
{
    (void)state;
    double ri, ro, pi_, po;
    /* rtt welding a helix R = 0.05 m, pitch 0.01 m at 10 mm/s (axis along world y,
     * around the work origin) */
    ref_t h = { 0 };
    h.kind = 1;
    h.c[0] = 0; h.c[1] = 0.6; h.c[2] = 0.4;
    h.Rh = 0.05; h.b = 0.01;
    h.phid = 2 * M_PI * 0.010 / sqrt(4 * M_PI * M_PI * h.Rh * h.Rh + h.b * h.b);
    ident(h.R);
    const double g3[3] = { -0.05, 0.4, 0.6 };
    g_dob = 0.0f; /* the paper's computed torque alone (the observer absorbs the missing torch) */
    ee_case("rtt", &h, g3, &ri, &ro, &pi_, &po);
    /* tolerances: with the torch modelled, the error is set by friction and
     * delay (micrometres); without it the uncompensated 3.3 kg·g on the
     * vertical axis alone leaves ≈ 32 N/(10 kg·375/s²) ≈ 9 mm */
    assert_true(ro > 10 * ri);
    assert_true(po > 1e-3);
    print_message("rtt helix: leaving the torch out multiplies the RMS error by %.0f\n", ro / ri);
    /* ur5 over a pipe-saddle-like curve (r = 0.05 m, h = 0.02 m) at ~10 mm/s */
    ref_t s = { 0 };
    s.kind = 2;
    s.c[0] = 0.45; s.c[1] = 0.1; s.c[2] = 0.2;
    s.sad_r = 0.05; s.sad_h = 0.02; s.sad_w = 0.2;
    /* torch pointing down: tool z along world −z */
    const double Rdown[9] = { 1, 0, 0, 0, -1, 0, 0, 0, -1 };
    memcpy(s.R, Rdown, sizeof Rdown);
    const double g6[6] = { 0.2, -1.2, 1.6, -1.9, -1.57, 0.2 };
    ee_case("ur5", &s, g6, &ri, &ro, &pi_, &po);
    assert_true(ro > 5 * ri);
    print_message("ur5 saddle: leaving the torch out multiplies the RMS error by %.0f\n", ro / ri);
    g_dob = -1.0f;
}

/* Saturation: a reference 0.5 m away demands far more than the supply; every
 * |u| stays within it, the flags and the time are reported per joint. */
static void test_saturation_reported(void **state)
{
    (void)state;
    wt_robot_desc desc;
    wt_test_preset("rtt", &desc);
    const wt_robot *r = &desc.robot;
    wt_law_cfg cfg;
    make_cfg(r, 15, 25, 1, WT_LAW_CARTESIAN, &cfg);
    wt_law_state st;
    wt_law_state_init(&st);
    const float q[3] = { 0.0f, 0.4f, 0.6f }, qd[3] = { 0, 0, 0 };
    wt_law_ref ref;
    memset(&ref, 0, sizeof ref);
    ref.cart.p_m[0] = -0.5f; ref.cart.p_m[1] = 0.3f; ref.cart.p_m[2] = 0.9f;
    wt_law_out o;
    uint32_t flagged[3] = { 0, 0, 0 };
    for (int k = 0; k < 10; ++k) {
        assert_int_equal(wt_law_step_f32(&cfg, &st, q, qd, &ref, 1e-3f, &o), WT_OK);
        for (int i = 0; i < 3; ++i) {
            assert_true(fabsf(o.u_V[i]) <= r->j[i].motor.supply_V);
            if (o.saturated[i]) {
                ++flagged[i];
                assert_true(fabsf(fabsf(o.u_V[i]) - r->j[i].motor.supply_V) < 1e-6f);
            }
        }
    }
    int any = 0;
    for (int i = 0; i < 3; ++i) {
        assert_int_equal(st.sat_steps[i], flagged[i]);
        assert_true(fabsf(st.sat_time_s[i] - 1e-3f * (float)flagged[i]) < 1e-6f);
        if (flagged[i] == 10) any = 1;
    }
    assert_true(any);
}

/* Bad input: no voltage, counted; a singular pose is damped, not garbage. */
static void test_bad_input_and_singularity(void **state)
{
    (void)state;
    wt_robot_desc desc;
    wt_test_preset("ur5", &desc);
    const wt_robot *r = &desc.robot;
    wt_law_cfg cfg;
    make_cfg(r, 15, 25, 1, WT_LAW_CARTESIAN, &cfg);
    wt_law_state st;
    wt_law_state_init(&st);
    float q[6] = { 0.3f, -1.3f, 1.6f, -1.9f, -1.4f, 0.2f }, qd[6] = { 0 };
    double qw[6], T[16];
    for (int i = 0; i < 6; ++i) qw[i] = q[i];
    wt_fk_f64(r, qw, T);
    wt_law_ref ref;
    memset(&ref, 0, sizeof ref);
    for (int k = 0; k < 3; ++k) ref.cart.p_m[k] = (float)T[4 * k + 3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) ref.cart.R[3 * i + j] = (float)T[4 * i + j];
    wt_law_out o;
    assert_int_equal(wt_law_step_f32(&cfg, &st, q, qd, &ref, 1e-3f, &o), WT_OK);
    /* at the reference, at rest: the torque is the gravity torque */
    assert_true(o.info.damping == 0.0f);
    q[2] = NAN;
    assert_int_equal(wt_law_step_f32(&cfg, &st, q, qd, &ref, 1e-3f, &o), WT_E_NONFINITE);
    for (int i = 0; i < 6; ++i) { assert_true(o.u_V[i] == 0.0f); assert_int_equal(o.saturated[i], 1); }
    assert_int_equal(st.faults, 1);
    assert_int_equal(st.last, WT_E_NONFINITE);
    q[2] = 1.6f;
    ref.cart.a_m_s2[1] = INFINITY;
    assert_int_equal(wt_law_step_f32(&cfg, &st, q, qd, &ref, 1e-3f, &o), WT_E_NONFINITE);
    ref.cart.a_m_s2[1] = 0;
    assert_int_equal(wt_law_step_f32(&cfg, &st, q, qd, &ref, 0.0f, &o), WT_E_ARG);
    assert_int_equal(wt_law_step_f32(&cfg, &st, q, qd, &ref, NAN, &o), WT_E_ARG);
    /* wrist singularity: q5 = 0 aligns the axes of joints 4 and 6 */
    q[4] = 0.0f;
    ref.cart.p_m[0] += 0.01f;
    assert_int_equal(wt_law_step_f32(&cfg, &st, q, qd, &ref, 1e-3f, &o), WT_OK);
    assert_true(o.info.sigma_min < 1e-3f);
    assert_true(o.info.damping > 0.9f * cfg.p.track.damp_max);
    for (int i = 0; i < 6; ++i) {
        assert_true(isfinite(o.qdd_cmd[i]) && fabsf(o.qdd_cmd[i]) < 1e3f);
        assert_true(fabsf(o.u_V[i]) <= r->j[i].motor.supply_V);
    }
    assert_int_equal(st.damped_steps, 1);
    /* config errors */
    wt_law_params p;
    wt_law_params_default(&p);
    p.track.lambda1_per_s = -1.0f;
    assert_int_equal(wt_law_cfg_init(&cfg, r, &p), WT_E_ARG);
    assert_int_equal(wt_law_step_f32(&cfg, &st, q, qd, &ref, 1e-3f, &o), WT_E_ARG); /* not built */
    wt_law_params_default(&p);
    wt_robot nomotor = *r;
    nomotor.j[3].motor.gear = 0.0f;
    assert_int_equal(wt_law_cfg_init(&cfg, &nomotor, &p), WT_E_ARG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cartesian_decay_rtt),
        cmocka_unit_test(test_cartesian_decay_rr),
        cmocka_unit_test(test_cartesian_decay_ur5),
        cmocka_unit_test(test_cartesian_least_squares),
        cmocka_unit_test(test_joint_decay),
        cmocka_unit_test(test_closed_path_equals_rnea),
        cmocka_unit_test(test_ee_mass_matters),
        cmocka_unit_test(test_saturation_reported),
        cmocka_unit_test(test_bad_input_and_singularity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
