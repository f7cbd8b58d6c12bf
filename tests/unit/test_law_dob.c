/* The robust law (wt_law.h, "Disturbance rejection", "Friction at
 * reversals") in closed loop with the plant of tests/support/wt_dynref.h
 * (the TRUE rigid-body model, friction, DC motors with inductance, one
 * period of actuation delay, RK4 at 0.1 ms), like test_law.c. Shown:
 *  - a step of joint torque the model does not know: without the observer
 *    the task error settles at the paper's law's stiffness, −J (M + D)⁻¹ τ /
 *    (λ1 λ2) (D: the delay compensation's share, see the test); with it the estimate δ̂ converges to M⁻¹ τ (M from the
 *    energy form, an independent computation) and the error returns to zero
 *    along the three-pole response of −λ1, −λ2, −ω_d (docs/dynamics.md §4.1);
 *  - anti-windup: while a joint's voltage is saturated its estimate is held,
 *    and |δ̂| never exceeds its bound;
 *  - reversal learning: on a plant with twice the model's Coulomb friction,
 *    the error peaks at the velocity reversals shrink once the mismatch is
 *    learned (and do not without it); the learned f̂ (a joint torque) is the
 *    plant's extra Coulomb friction; holding against friction the voltage
 *    does not chatter (a compensation by the sign of the measured rate does).
 * (The exponential error dynamics on a perfect model WITH the observer on
 * are test_law.c's decay tests: the observer is on by default.) */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wt_dynref.h"
#include "wt_kin.h"
#include "wt_law.h"
#include "wt_linalg.h"
#include "wt_obs.h"
#include "wt_test.h"

#define DT 1e-3
#define SUB 10

/* Plant currents and the first voltage for steady motion at (q0, q̇0): no
 * electrical transient at t = 0. */
static void plant_start(wt_plant *pl, const wt_robot *r, const double q0[], const double qd0[], double u[])
{
    assert_int_equal(wt_plant_init(pl, r, q0, qd0), 0);
    double tau0[WT_MAX_JOINTS];
    wt_dyn_rnea_f64(&pl->model, q0, qd0, NULL, tau0);
    for (int i = 0; i < r->n; ++i) {
        const wt_motor *m = &r->j[i].motor;
        const double tf = m->kv * qd0[i] + m->coulomb * (qd0[i] > 0 ? 1 : qd0[i] < 0 ? -1 : 0);
        pl->i_A[i] = (tau0[i] + tf) / ((double)m->gear * m->kM_Nm_per_A);
        u[i] = m->R_ohm * pl->i_A[i] + (double)m->kw_V_s_per_rad * m->gear * qd0[i];
    }
}

static void law_cfg(const wt_robot *r, wt_law_mode mode, float dob, float learn, wt_law_cfg *c)
{
    wt_law_params p;
    wt_law_params_default(&p);
    p.mode = mode;
    p.dob_per_s = dob;
    p.fric_learn = learn;
    p.coulomb_ref = 1; /* as the controller runs it (wt_ctl_default_cfg) */
    p.qd_band = 1e-3f;
    assert_int_equal(wt_law_cfg_init(c, r, &p), WT_OK);
}

/* 1 / ((s + a)(s + b)(s + c)), impulse response, distinct poles */
static double h3(double a, double b, double c, double t)
{
    return exp(-a * t) / ((b - a) * (c - a)) + exp(-b * t) / ((a - b) * (c - b)) + exp(-c * t) / ((a - c) * (b - c));
}

/* ---------------------------------------------------------------- step disturbance */

static void test_step_disturbance(void **state)
{
    (void)state;
    wt_robot_desc desc;
    wt_test_preset("rtt", &desc);
    /* no Coulomb friction here: at rest it would hold part of the push (the
     * plant's sign(q̇) chatters into stiction), hiding the laws' stiffness */
    for (int i = 0; i < desc.robot.n; ++i) desc.robot.j[i].motor.coulomb = 0.0f;
    const wt_robot *r = &desc.robot;
    const int n = r->n;
    const double q0[3] = { 0.2, 0.45, 0.6 }, z[3] = { 0, 0, 0 };
    double T0[16];
    wt_fk_f64(r, q0, T0);
    const double tau_ext[3] = { 3.0, 20.0, -15.0 }; /* N·m, N, N */
    /* the task acceleration the disturbance causes: J M⁻¹ τ (energy-form M) */
    double M[9], Mi_tau[3], J[18], A_task[3];
    wt_ref_mass(r, WT_DYN_EE | WT_DYN_ROTOR, q0, M);
    for (int k = 0; k < 3; ++k) Mi_tau[k] = tau_ext[k];
    double Mc[9];
    memcpy(Mc, M, sizeof M);
    assert_int_equal(wt_chol_solve_f64(Mc, 3, tau_ext, Mi_tau), WT_OK);
    wt_jacobian_f64(r, q0, J, NULL);
    for (int k = 0; k < 3; ++k) {
        A_task[k] = 0;
        for (int j = 0; j < n; ++j) A_task[k] += J[k * n + j] * Mi_tau[j];
    }
    const double l1 = 15, l2 = 25, w = 80;
    const int k_on = 100, steps = 1100;
    double e_end[2][3] = { { 0 } }, dev_max = 0, pk = 0;
    float d_end[3] = { 0 };
    for (int dob = 0; dob <= 1; ++dob) {
        wt_law_cfg cfg;
        law_cfg(r, WT_LAW_CARTESIAN, dob ? (float)w : 0.0f, 0.0f, &cfg);
        wt_plant pl;
        double u[3];
        plant_start(&pl, r, q0, z, u);
        wt_law_state st;
        wt_law_state_init(&st);
        wt_law_ref ref;
        memset(&ref, 0, sizeof ref);
        for (int k = 0; k < 3; ++k) ref.cart.p_m[k] = (float)T0[4 * k + 3];
        for (int k = 0; k < 9; ++k) ref.cart.R[k] = (float)T0[4 * (k / 3) + k % 3];
        for (int s = 0; s < steps; ++s) {
            if (s == k_on) memcpy(pl.tau_ext, tau_ext, sizeof tau_ext);
            double T[16];
            wt_fk_f64(r, pl.q, T);
            double e[3];
            for (int k = 0; k < 3; ++k) e[k] = T0[4 * k + 3] - T[4 * k + 3];
            if (dob && s > k_on) {
                /* the linear prediction: e = −A·h3(ω, λ1, λ2)(t), t from the step
                 * (the plant sees it one period later, through the delay) */
                const double t = (s - k_on) * DT;
                for (int k = 0; k < 3; ++k) {
                    const double pred = -A_task[k] * h3(w, l1, l2, t);
                    dev_max = fmax(dev_max, fabs(e[k] - pred));
                    pk = fmax(pk, fabs(pred));
                }
            }
            float qf[3], qdf[3];
            for (int i = 0; i < n; ++i) { qf[i] = (float)pl.q[i]; qdf[i] = (float)pl.qd[i]; }
            wt_law_out o;
            assert_int_equal(wt_law_step_f32(&cfg, &st, qf, qdf, &ref, (float)DT, &o), WT_OK);
            assert_int_equal(wt_plant_run(&pl, u, DT, SUB), 0);
            for (int i = 0; i < n; ++i) u[i] = o.u_V[i];
            if (s == steps - 1) {
                memcpy(e_end[dob], e, sizeof e);
                for (int i = 0; i < n; ++i) d_end[i] = o.dob_qdd[i];
            }
        }
    }
    /* the paper's law: stiff, not integral. Its steady error is that of
     * (M + D) q̈_cmd = −τ: q̈_cmd is not realised at rest, yet the delay
     * compensation evaluates back-EMF and viscous friction at the rate it
     * predicts from it, q̇_p = (d + ½) dt q̈_cmd, a torque D q̈_cmd with
     * D = diag((k_v + k² k_M k_ω / R)(d + ½) dt) — 10.6 kg on rtt's lead
     * screws. (With the observer q̈_cmd → 0 at rest and the prediction is
     * right.) */
    double MD[9], qc[3];
    memcpy(MD, M, sizeof M);
    for (int i = 0; i < n; ++i) {
        const wt_motor *m = &r->j[i].motor;
        MD[i * n + i] += ((double)m->kv + (double)m->gear * m->gear * m->kM_Nm_per_A * m->kw_V_s_per_rad / m->R_ohm) * 1.5 * DT;
    }
    assert_int_equal(wt_chol_solve_f64(MD, 3, tau_ext, qc), WT_OK);
    for (int k = 0; k < 3; ++k) {
        double want = 0;
        for (int j = 0; j < n; ++j) want -= J[k * n + j] * qc[j] / (l1 * l2);
        if (fabs(e_end[0][k] - want) > 0.03 * fabs(want) + 1e-7)
            fail_msg("no observer: e[%d] = %.4g m, predicted −J (M + D)⁻¹τ/(λ1λ2) = %.4g m", k, e_end[0][k], want);
    }
    /* the observer: the estimate is the disturbance, the error is gone */
    double emax = 0, e0 = 0;
    for (int k = 0; k < 3; ++k) {
        emax = fmax(emax, fabs(e_end[1][k]));
        e0 = fmax(e0, fabs(A_task[k] / (l1 * l2)));
        assert_float_equal(d_end[k], Mi_tau[k], 0.01 * fabs(Mi_tau[k]) + 1e-4);
    }
    print_message("rtt, step of (3 N·m, 20 N, −15 N): −J M⁻¹τ/(λ1λ2) = %.3f mm; with the observer %.2g mm after 1 s, "
                  "δ̂ = (%.4f, %.4f, %.4f) vs M⁻¹τ = (%.4f, %.4f, %.4f); transient vs the poles (−%g, −%g, −%g)/s: "
                  "max deviation %.1f %% of the peak %.3f mm\n",
                  1e3 * e0, 1e3 * emax, (double)d_end[0], (double)d_end[1], (double)d_end[2], Mi_tau[0], Mi_tau[1],
                  Mi_tau[2], l1, l2, w, 100 * dev_max / pk, 1e3 * pk);
    assert_true(emax < 1e-3 * e0);
    /* measured ≈ 7 %: one period of delay and the half-period the residual's
     * average lags by, the armature's L/R; a wrong ω_d (±25 %) or a missing
     * pole moves it to ≥ 17 % (measured: ω_d × 1.25: 17.7 %, × 0.8: 25.5 %) */
    assert_true(dev_max < 0.12 * pk);
}

/* ---------------------------------------------------------------- anti-windup */

static void test_antiwindup_and_bound(void **state)
{
    (void)state;
    wt_robot_desc desc;
    wt_test_preset("rtt", &desc);
    const wt_robot *r = &desc.robot;
    const int n = r->n;
    const double q0[3] = { 0.2, 0.45, 0.6 }, z[3] = { 0, 0, 0 };
    wt_law_cfg cfg;
    law_cfg(r, WT_LAW_JOINT, 80.0f, 0.5f, &cfg);
    wt_plant pl;
    double u[3];
    plant_start(&pl, r, q0, z, u);
    wt_law_state st;
    wt_law_state_init(&st);
    /* a 0.3 m step of the carriage's reference and a push the model does not
     * know: the carriage's drive saturates for a while */
    wt_law_ref ref;
    memset(&ref, 0, sizeof ref);
    for (int i = 0; i < n; ++i) ref.q[i] = (float)q0[i];
    ref.q[1] += 0.3f;
    pl.tau_ext[2] = 25.0;
    int sat_steps = 0, held = 0;
    float d_prev[3] = { 0 };
    uint8_t sat_prev[3] = { 0 };
    for (int s = 0; s < 1500; ++s) {
        float qf[3], qdf[3];
        for (int i = 0; i < n; ++i) { qf[i] = (float)pl.q[i]; qdf[i] = (float)pl.qd[i]; }
        wt_law_out o;
        assert_int_equal(wt_law_step_f32(&cfg, &st, qf, qdf, &ref, (float)DT, &o), WT_OK);
        for (int i = 0; i < n; ++i) {
            assert_true(fabsf(st.dob_d[i]) <= cfg.dob_max[i] && fabsf(st.fric_f[i]) <= cfg.fric_max[i]);
            /* saturated in the last step: this step's estimate is the last one */
            if (sat_prev[i]) {
                ++held;
                assert_true(st.dob_d[i] == d_prev[i]);
            }
            sat_prev[i] = o.saturated[i];
            d_prev[i] = st.dob_d[i];
            sat_steps += o.saturated[i];
        }
        assert_int_equal(wt_plant_run(&pl, u, DT, SUB), 0);
        for (int i = 0; i < n; ++i) u[i] = o.u_V[i];
    }
    print_message("rtt 0.3 m carriage step: %d saturated joint-steps, the estimate held in each; |δ̂| within its bound\n",
                  sat_steps);
    assert_true(sat_steps > 50 && held >= sat_steps - 3);
    /* and it got there: the carriage at its reference, no windup left */
    assert_float_equal(pl.q[1], q0[1] + 0.3, 1e-5);
}

/* ---------------------------------------------------------------- rr_planar through the controller's sensors */

/* rr_planar's law (the file's model) on a plant with twice its Coulomb
 * friction, measured as the controller measures: encoder counts, the α-β
 * observer fed forward with the commanded acceleration (wt_obs.h, 60 Hz). */
typedef struct {
    wt_robot_desc desc, truth;
    wt_law_cfg cfg;
    wt_law_state st;
    wt_plant pl;
    wt_obs_cfg ocfg;
    wt_obs_state obs;
    float qdd_ff[2];
    double u[2];
    int steps;
} rr_loop;

static rr_loop g_rr; /* large; one at a time */

static void rr_start(rr_loop *L, const double q0[2], const double qd0[2])
{
    wt_test_preset("rr_planar", &L->desc);
    L->truth = L->desc;
    for (int i = 0; i < L->truth.robot.n; ++i) L->truth.robot.j[i].motor.coulomb *= 2.0f;
    plant_start(&L->pl, &L->truth.robot, q0, qd0, L->u);
    wt_law_state_init(&L->st);
    L->ocfg.bandwidth_hz = 60.0f;
    wt_obs_reset(&L->obs);
    L->qdd_ff[0] = L->qdd_ff[1] = 0.0f;
    L->steps = 0;
}

/* One period; returns the law's output. */
static wt_law_out rr_step(rr_loop *L, const wt_law_ref *ref)
{
    const wt_robot *r = &L->desc.robot;
    float qm[2];
    for (int i = 0; i < 2; ++i)
        assert_int_equal(wt_enc_to_q_f32(r, i, wt_q_to_enc(r, i, L->pl.q[i]), &qm[i]), WT_OK);
    assert_int_equal(wt_obs_step_f32(&L->ocfg, &L->obs, 2, qm, L->steps ? L->qdd_ff : NULL, (float)DT), WT_OK);
    if (L->steps == 0)
        for (int i = 0; i < 2; ++i) L->obs.qd[i] = (float)L->pl.qd[i];
    wt_law_out o;
    assert_int_equal(wt_law_step_f32(&L->cfg, &L->st, L->obs.q, L->obs.qd, ref, (float)DT, &o), WT_OK);
    assert_int_equal(wt_plant_run(&L->pl, L->u, DT, SUB), 0);
    for (int i = 0; i < 2; ++i) {
        L->u[i] = o.u_V[i];
        L->qdd_ff[i] = o.qdd_cmd[i];
    }
    ++L->steps;
    return o;
}

/* ---------------------------------------------------------------- reversal learning */

typedef struct {
    double peak[16];     /* max |e| in each reversal's window */
    int npeak;
    float f[WT_MAX_JOINTS];
    double tv_ratio;     /* worst total variation of u / its net change + Coulomb voltage, per window */
} rev_t;

/* rr_planar, joint law, q_i = q0_i + A_i sin(2π f_i t): reversals of joint
 * 1 at (k + ½)/(2 f_1). The plant has twice the model's Coulomb friction. */
static void reversal_run(float learn, rev_t *out, double *mis_tau)
{
    rr_loop *L = &g_rr;
    const double q0[2] = { 0.4, 1.2 }, A[2] = { 0.15, 0.1 }, f[2] = { 0.5, 0.35 };
    const double qd0[2] = { A[0] * 2 * M_PI * f[0], A[1] * 2 * M_PI * f[1] };
    rr_start(L, q0, qd0);
    const wt_robot *r = &L->desc.robot;
    law_cfg(r, WT_LAW_JOINT, 80.0f, learn, &L->cfg);
    memset(out, 0, sizeof *out);
    double win_pk = 0, win_u0 = 0, win_tv = 0, u_last = L->u[0];
    int in_win = 0;
    for (int s = 0; s < 9000; ++s) {
        const double t = s * DT;
        wt_law_ref ref;
        memset(&ref, 0, sizeof ref);
        for (int i = 0; i < 2; ++i) {
            const double w = 2 * M_PI * f[i];
            ref.q[i] = (float)(q0[i] + A[i] * sin(w * t));
            ref.qd[i] = (float)(A[i] * w * cos(w * t));
            ref.qdd[i] = (float)(-A[i] * w * w * sin(w * t));
        }
        /* joint 1's reversal windows: ±0.15 s around (k + ½)/(2 f1) */
        const double tr = (floor(t * 2 * f[0]) + 0.5) / (2 * f[0]);
        const int w_now = fabs(t - tr) < 0.15 && tr > 0.1;
        const double u0 = L->u[0];
        if (w_now && !in_win) { win_pk = 0; win_u0 = u0; win_tv = 0; }
        if (!w_now && in_win && out->npeak < 16) {
            out->peak[out->npeak++] = win_pk;
            const wt_motor *m = &r->j[0].motor;
            const double uc = m->R_ohm / (m->gear * m->kM_Nm_per_A) * m->coulomb;
            out->tv_ratio = fmax(out->tv_ratio, win_tv / (fabs(u0 - win_u0) + 2 * uc));
        }
        in_win = w_now;
        if (in_win) {
            win_pk = fmax(win_pk, fabs((double)ref.q[0] - L->pl.q[0]));
            win_tv += fabs(u0 - u_last);
        }
        u_last = u0;
        (void)rr_step(L, &ref);
    }
    for (int i = 0; i < 2; ++i) out->f[i] = L->st.fric_f[i];
    *mis_tau = (double)r->j[0].motor.coulomb; /* Δτc: the plant's 2 τc − the model's τc */
}

static void test_reversal_learning(void **state)
{
    (void)state;
    rev_t on, off;
    double mis;
    reversal_run(0.5f, &on, &mis);
    reversal_run(0.0f, &off, &mis);
    assert_true(on.npeak >= 6 && off.npeak == on.npeak);
    double late_on = 0, late_off = 0;
    for (int k = 3; k < on.npeak; ++k) {
        late_on = fmax(late_on, on.peak[k]);
        late_off = fmax(late_off, off.peak[k]);
    }
    print_message("rr_planar, plant Coulomb 2x the model's, %d reversals of joint 1: peak error first %.1f urad, later "
                  "%.1f urad with reversal learning, %.1f urad without; learned f1 = %.3f N m vs the plant's extra "
                  "Coulomb friction %.3f N m; voltage total variation / (net change + Coulomb swing) <= %.2f\n",
                  on.npeak, 1e6 * on.peak[0], 1e6 * late_on, 1e6 * late_off, (double)on.f[0], mis, on.tv_ratio);
    /* the first reversal is the same (nothing learned yet) */
    assert_float_equal(on.peak[0], off.peak[0], 0.05 * off.peak[0]);
    /* later reversals: at most 60 % of the unlearned peak */
    assert_true(late_on < 0.6 * late_off);
    /* the learned mismatch is the plant's extra τc, within 15 % */
    assert_float_equal(on.f[0], mis, 0.15 * mis);
    /* through each reversal the voltage moves about as much as it must
     * (measured 2.2: encoder quantisation through the observer) */
    assert_true(on.tv_ratio < 3.0);
}

/* Holding still against friction (the start settle): rr_planar at rest on a
 * plant with twice the model's Coulomb friction, measured through encoder
 * counts and the α-β observer. The robust law's friction term follows the
 * reference rate (0 here) and the observer carries the rest: the voltage is
 * quiet and the joint gets there. The paper's law with a Coulomb
 * compensation by the sign of the measured rate (no ramp) switches ±τc on
 * the observer's noise around zero, and stays stuck short. */
static double hold_tv(int sign_ff, double *err_max)
{
    rr_loop *L = &g_rr;
    const double q0[2] = { 0.4, 1.2 }, z[2] = { 0, 0 };
    rr_start(L, q0, z);
    const wt_robot *r = &L->desc.robot;
    if (sign_ff) {
        wt_law_params p;
        wt_law_params_default(&p);
        p.mode = WT_LAW_JOINT;
        p.coulomb_ref = 0;
        p.qd_band = 0.0f;
        p.dob_per_s = 0.0f;
        assert_int_equal(wt_law_cfg_init(&L->cfg, r, &p), WT_OK);
    } else {
        law_cfg(r, WT_LAW_JOINT, 80.0f, 0.5f, &L->cfg);
    }
    wt_law_ref ref;
    memset(&ref, 0, sizeof ref);
    /* 0.5 mrad off in joint 1: the law must move it in against friction */
    ref.q[0] = (float)(q0[0] + 5e-4);
    ref.q[1] = (float)q0[1];
    double tv = 0, u_last = 0;
    *err_max = 0;
    for (int s = 0; s < 2000; ++s) {
        (void)rr_step(L, &ref);
        if (s >= 1000) { /* the second second: settled */
            tv += fabs(L->u[0] - u_last);
            *err_max = fmax(*err_max, fabs((double)ref.q[0] - L->pl.q[0]));
        }
        u_last = L->u[0];
    }
    const wt_motor *m = &r->j[0].motor;
    return tv / (m->R_ohm / (m->gear * m->kM_Nm_per_A) * m->coulomb); /* per second, in Coulomb voltages */
}

static void test_no_chatter_at_rest(void **state)
{
    (void)state;
    double e_rob, e_sgn;
    const double tv_rob = hold_tv(0, &e_rob), tv_sgn = hold_tv(1, &e_sgn);
    print_message("rr_planar holding 0.5 mrad in against 2x Coulomb friction, 1 s settled: voltage total variation "
                  "%.1f Coulomb voltages/s (error %.1f urad); with the sign of the measured rate %.1f (error %.1f urad)\n",
                  tv_rob, 1e6 * e_rob, tv_sgn, 1e6 * e_sgn);
    /* measured 2.5 vs 8.6 /s: what is left is the quantisation (one count
     * is 1/40 of the Coulomb voltage's worth of error through λ1λ2) */
    assert_true(tv_rob < 0.5 * tv_sgn);
    /* and it got there: within two encoder counts of the joint (2π/(4096·50));
     * the paper's law (no observer) stays stuck short of it */
    assert_true(e_rob < 2 * 2 * M_PI / (4096.0 * 50));
    assert_true(e_sgn > 10 * e_rob);
}

/* ---------------------------------------------------------------- configuration */

static void test_params(void **state)
{
    (void)state;
    wt_robot_desc desc;
    wt_test_preset("rtt", &desc);
    wt_law_params p;
    wt_law_cfg c;
    wt_law_params_default(&p);
    assert_true(p.dob_per_s == 80.0f && p.fric_learn == 0.5f);
    assert_int_equal(wt_law_cfg_init(&c, &desc.robot, &p), WT_OK);
    p.dob_per_s = -1.0f;
    assert_int_equal(wt_law_cfg_init(&c, &desc.robot, &p), WT_E_ARG);
    p.dob_per_s = NAN;
    assert_int_equal(wt_law_cfg_init(&c, &desc.robot, &p), WT_E_ARG);
    wt_law_params_default(&p);
    p.dob_max_per_s = 0.0f;
    assert_int_equal(wt_law_cfg_init(&c, &desc.robot, &p), WT_E_ARG);
    wt_law_params_default(&p);
    p.fric_learn = 1.5f;
    assert_int_equal(wt_law_cfg_init(&c, &desc.robot, &p), WT_E_ARG);
    wt_law_params_default(&p);
    p.fric_window_s = 0.0f;
    assert_int_equal(wt_law_cfg_init(&c, &desc.robot, &p), WT_E_ARG);
    /* off is allowed: the paper's law */
    wt_law_params_default(&p);
    p.dob_per_s = 0.0f;
    assert_int_equal(wt_law_cfg_init(&c, &desc.robot, &p), WT_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_step_disturbance),
        cmocka_unit_test(test_antiwindup_and_bound),
        cmocka_unit_test(test_reversal_learning),
        cmocka_unit_test(test_no_chatter_at_rest),
        cmocka_unit_test(test_params),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
