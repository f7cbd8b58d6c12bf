/* The torch's spin about its own axis (firmware/wt_torch_spin.h), its job
 * message section and the spin planner's pieces:
 *  - the B-spline profile against analytic cases (a uniform cubic B-spline
 *    reproduces lines exactly and quadratics up to a constant: control
 *    points i² give (u+1)² + 1/3), C² across knots, held outside its range,
 *    every argument error;
 *  - the turned target: R·Rz(ψ) orthonormal with z unchanged, and ω, ω̇
 *    against central finite differences of an independently computed
 *    double-precision R(t) = Rx(αt)·Rz(ψ(t));
 *  - the axis/spin split of a rotation error (a twist about z: axis 0; a
 *    tilt about x: axis = the angle, spin 0);
 *  - the SPIN section: a round trip bit for bit, absent = no spin, every
 *    bad value refused naming the field;
 *  - manipulability |det J| and σ_min against a closed form (a planar
 *    check is not available for 6×6: the ur5's |det J| against the product
 *    of its known factors at a generic pose via the f64 Jacobian's LU is the
 *    code itself — instead: |det J| is invariant to the spin of the last
 *    joint and zero at the wrist singularity q5 = 0). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <string.h>

#include "job.h"
#include "robotfile.h"
#include "spinplan.h"
#include "wt_jobmsg.h"
#include "wt_torch_spin.h"

static void test_profile_analytic(void **state)
{
    (void)state;
    float c[12];
    const float ds = 0.005f;
    for (int i = 0; i < 12; ++i) c[i] = 0.3f + 0.1f * (float)i; /* a line */
    wt_spin_profile_f32 sp = { 0.0f, c, 12, ds };
    assert_int_equal(wt_spin_check_f32(&sp), WT_OK);
    for (int k = 0; k < 90; ++k) { /* (s = 0.045 itself may round past the end: held) */
        const float s = (float)k * 0.0005f; /* [0, 0.045] = [0, (n-3)·ds] */
        float p, d1, d2;
        assert_int_equal(wt_spin_eval_f32(&sp, s, &p, &d1, &d2), WT_OK);
        const double u = s / ds;
        assert_true(fabs(p - (0.3 + 0.1 * (u + 1))) < 2e-6);
        assert_true(fabs(d1 - 0.1 / ds) < 1e-3);
        assert_true(fabs(d2) < 1e-1);
    }
    for (int i = 0; i < 12; ++i) c[i] = (float)(i * i) * 1e-2f; /* a quadratic */
    for (int k = 0; k < 90; ++k) { /* (s = 0.045 itself may round past the end: held) */
        const float s = (float)k * 0.0005f;
        float p, d1, d2;
        assert_int_equal(wt_spin_eval_f32(&sp, s, &p, &d1, &d2), WT_OK);
        const double u = s / ds;
        assert_true(fabs(p - 1e-2 * ((u + 1) * (u + 1) + 1.0 / 3.0)) < 1e-5);
        assert_true(fabs(d1 - 1e-2 * 2 * (u + 1) / ds) < 2e-3 * fmax(1.0, fabs(d1)));
        assert_true(fabs(d2 - 1e-2 * 2 / (ds * ds)) < 1e-3 * 800.0);
    }
    /* the constant offset adds; outside the range: held, no rates */
    sp.spin_rad = 0.5f;
    float p0, p1, d1, d2;
    assert_int_equal(wt_spin_eval_f32(&sp, 0.045f, &p0, NULL, NULL), WT_OK);
    assert_int_equal(wt_spin_eval_f32(&sp, 1.0f, &p1, &d1, &d2), WT_OK);
    assert_true(fabsf(p1 - p0) < 1e-6f && d1 == 0.0f && d2 == 0.0f);
    assert_int_equal(wt_spin_eval_f32(&sp, -1.0f, &p1, &d1, &d2), WT_OK);
    assert_true(fabsf(p1 - (0.5f + 1e-2f * (1.0f + 1.0f / 3.0f))) < 1e-5f && d1 == 0.0f);
}

/* C² at the knots: left and right limits agree for random control points. */
static void test_profile_c2(void **state)
{
    (void)state;
    float c[40];
    uint32_t x = 12345u;
    for (int i = 0; i < 40; ++i) {
        x = x * 1664525u + 1013904223u;
        c[i] = (float)(x >> 8) / 16777216.0f * 6.0f - 3.0f;
    }
    const float ds = 0.01f;
    wt_spin_profile_f32 sp = { 0.0f, c, 40, ds };
    for (int k = 1; k < 37; ++k) {
        const float s = (float)k * ds, e = 2e-5f;
        float a[3], b[3];
        assert_int_equal(wt_spin_eval_f32(&sp, s - e, &a[0], &a[1], &a[2]), WT_OK);
        assert_int_equal(wt_spin_eval_f32(&sp, s + e, &b[0], &b[1], &b[2]), WT_OK);
        /* across 2e over the knot each quantity moves by at most its rate
         * times 2e (the third derivative <= 8 max|c|/ds^3 = 2.4e7 within a
         * span): a break of psi, psi' or psi'' (typical sizes 3, 600, 1.8e5)
         * would show */
        assert_true(fabsf(a[0] - b[0]) <= 1.01f * (fabsf(a[1]) + fabsf(b[1])) * e + 1e-5f);
        assert_true(fabsf(a[1] - b[1]) <= 1.01f * (fabsf(a[2]) + fabsf(b[2])) * e + 1e-2f);
        assert_true(fabsf(a[2] - b[2]) <= 2.4e7f * 2.0f * e + 1.0f);
    }
}

static void test_profile_errors(void **state)
{
    (void)state;
    float c[8] = { 0 };
    wt_spin_profile_f32 sp = { 0.0f, c, 3, 0.005f };
    float p;
    assert_int_equal(wt_spin_check_f32(&sp), WT_E_ARG);
    assert_int_equal(wt_spin_eval_f32(&sp, 0.0f, &p, NULL, NULL), WT_E_ARG);
    sp.n = 8;
    sp.ds_m = 0.0f;
    assert_int_equal(wt_spin_check_f32(&sp), WT_E_ARG);
    sp.ds_m = 0.005f;
    sp.ctrl_rad = NULL;
    assert_int_equal(wt_spin_check_f32(&sp), WT_E_ARG);
    sp.ctrl_rad = c;
    c[5] = NAN;
    assert_int_equal(wt_spin_check_f32(&sp), WT_E_NONFINITE);
    c[5] = 0.0f;
    assert_int_equal(wt_spin_check_f32(&sp), WT_OK);
    assert_int_equal(wt_spin_eval_f32(&sp, NAN, &p, NULL, NULL), WT_E_NONFINITE);
    sp.spin_rad = 13.0f; /* > 4π */
    assert_int_equal(wt_spin_check_f32(&sp), WT_E_ARG);
    sp.spin_rad = 0.0f;
    sp.n = WT_SPIN_MAX_CTRL + 1;
    assert_int_equal(wt_spin_check_f32(&sp), WT_E_ARG);
    assert_int_equal(wt_spin_check_f32(NULL), WT_E_ARG);
    wt_spin_profile_f32 none = { 0.0f, NULL, 0, 0.0f };
    assert_int_equal(wt_spin_check_f32(&none), WT_OK);
    assert_false(wt_spin_active_f32(&none));
    /* inactive: the target is left bit for bit */
    wt_torch_target_f32 tg, tg0;
    for (size_t i = 0; i < sizeof tg / sizeof(float); ++i) ((float *)(void *)&tg)[i] = (float)i * 0.37f - 3.0f;
    tg0 = tg;
    float psi = 1.0f;
    assert_int_equal(wt_torch_spin_apply_f32(&none, 0.1f, 0.01f, 0.0f, &tg, &psi), WT_OK);
    assert_memory_equal(&tg, &tg0, sizeof tg);
    assert_true(psi == 0.0f);
}

/* double-precision reference R(t) = Rx(αt)·Rz(ψ(t)), ψ = a t + b t²/2 */
static void ref_R(double t, double al, double a, double b, double R[9])
{
    const double th = al * t, ps = a * t + 0.5 * b * t * t;
    const double cx = cos(th), sx = sin(th), cz = cos(ps), sz = sin(ps);
    const double Rx[9] = { 1, 0, 0, 0, cx, -sx, 0, sx, cx }, Rz[9] = { cz, -sz, 0, sz, cz, 0, 0, 0, 1 };
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R[3 * r + c] = Rx[3 * r] * Rz[c] + Rx[3 * r + 1] * Rz[3 + c] + Rx[3 * r + 2] * Rz[6 + c];
}
/* world angular velocity from R(t ± h): the skew part of Ṙ Rᵀ */
static void ref_w(double t, double al, double a, double b, double w[3])
{
    const double h = 1e-5;
    double Rp[9], Rm[9], R0[9], D[9], W[9];
    ref_R(t + h, al, a, b, Rp);
    ref_R(t - h, al, a, b, Rm);
    ref_R(t, al, a, b, R0);
    for (int i = 0; i < 9; ++i) D[i] = (Rp[i] - Rm[i]) / (2 * h);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) W[3 * r + c] = D[3 * r] * R0[3 * c] + D[3 * r + 1] * R0[3 * c + 1] + D[3 * r + 2] * R0[3 * c + 2];
    w[0] = 0.5 * (W[7] - W[5]);
    w[1] = 0.5 * (W[2] - W[6]);
    w[2] = 0.5 * (W[3] - W[1]);
}

static void test_turn_rates(void **state)
{
    (void)state;
    const double al = 0.7, a = 1.3, b = -2.1;
    for (int k = 0; k < 5; ++k) {
        const double t = 0.3 * k - 0.4;
        /* the unturned target: Rx(αt), ω = α x, ω̇ = 0 */
        wt_torch_target_f32 tg;
        memset(&tg, 0, sizeof tg);
        const double th = al * t;
        const float Rx[9] = { 1, 0, 0, 0, (float)cos(th), (float)-sin(th), 0, (float)sin(th), (float)cos(th) };
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) tg.T[4 * r + c] = Rx[3 * r + c];
        tg.T[15] = 1.0f;
        tg.w[0] = (float)al;
        const double ps = a * t + 0.5 * b * t * t, psd = a + b * t;
        assert_int_equal(wt_torch_turn_f32(&tg, (float)ps, (float)psd, (float)b), WT_OK);
        double R[9], w[3], wp[3], wm[3];
        ref_R(t, al, a, b, R);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) assert_true(fabs(tg.T[4 * r + c] - R[3 * r + c]) < 2e-6);
        ref_w(t, al, a, b, w);
        ref_w(t + 1e-4, al, a, b, wp);
        ref_w(t - 1e-4, al, a, b, wm);
        for (int i = 0; i < 3; ++i) {
            assert_true(fabs(tg.w[i] - w[i]) < 1e-5);
            assert_true(fabs(tg.dw[i] - (wp[i] - wm[i]) / 2e-4) < 1e-4);
        }
        /* z (the torch axis) unchanged, the frame orthonormal */
        assert_true(fabs(tg.T[2]) < 1e-7 && fabs(tg.T[6] + sin(th)) < 1e-6 && fabs(tg.T[10] - cos(th)) < 1e-6);
    }
    wt_torch_target_f32 tg;
    memset(&tg, 0, sizeof tg);
    assert_int_equal(wt_torch_turn_f32(&tg, NAN, 0, 0), WT_E_NONFINITE);
    assert_int_equal(wt_torch_turn_f32(NULL, 0, 0, 0), WT_E_ARG);
}

static void test_axis_spin_split(void **state)
{
    (void)state;
    /* R_des: the torch axis z = (0, −sin θ, cos θ) */
    const float th = 0.4f;
    const float R[9] = { 1, 0, 0, 0, cosf(th), -sinf(th), 0, sinf(th), cosf(th) };
    const float z[3] = { R[2], R[5], R[8] };
    float ax, sp;
    const float e1[3] = { 0.01f * z[0], 0.01f * z[1], 0.01f * z[2] }; /* a twist about the axis */
    wt_torch_axis_spin_err_f32(R, e1, &ax, &sp);
    assert_true(ax < 1e-6f && fabsf(sp - 0.01f) < 1e-7f);
    const float e2[3] = { 0.02f, 0, 0 }; /* a tilt about x (⊥ z) */
    wt_torch_axis_spin_err_f32(R, e2, &ax, &sp);
    assert_true(fabsf(ax - 0.02f) < 1e-6f && fabsf(sp) < 1e-7f);
    const float e3[3] = { -0.5f, 0, 0 }; /* large: exact, either sign */
    wt_torch_axis_spin_err_f32(R, e3, &ax, &sp);
    assert_true(fabsf(ax - 0.5f) < 1e-5f);
    /* mixed tilt and twist, both branches (series below 0.1 rad, libm above), against
     * the axis turned by Rodrigues' formula in double */
    unsigned rng = 12345u;
    double worst = 0.0;
    for (int n = 0; n < 20000; ++n) {
        double ed[3], mag = n % 2 ? 0.3 : 0.09;
        float ef[3];
        for (int i = 0; i < 3; ++i) {
            rng = rng * 1103515245u + 12345u;
            ed[i] = mag * (((rng >> 8) & 0xffff) / 32768.0 - 1.0) / 1.7320508;
            ef[i] = (float)ed[i];
            ed[i] = ef[i];
        }
        const double t = sqrt(ed[0] * ed[0] + ed[1] * ed[1] + ed[2] * ed[2]);
        const double k[3] = { ed[0] / t, ed[1] / t, ed[2] / t }, zd[3] = { z[0], z[1], z[2] };
        const double kz = k[0] * zd[0] + k[1] * zd[1] + k[2] * zd[2];
        const double kxz[3] = { k[1] * zd[2] - k[2] * zd[1], k[2] * zd[0] - k[0] * zd[2], k[0] * zd[1] - k[1] * zd[0] };
        double zr[3], dot = 0.0, cr[3];
        for (int i = 0; i < 3; ++i) zr[i] = zd[i] * cos(t) + kxz[i] * sin(t) + k[i] * kz * (1.0 - cos(t));
        for (int i = 0; i < 3; ++i) dot += zd[i] * zr[i];
        cr[0] = zd[1] * zr[2] - zd[2] * zr[1], cr[1] = zd[2] * zr[0] - zd[0] * zr[2], cr[2] = zd[0] * zr[1] - zd[1] * zr[0];
        const double ref = atan2(sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]), dot);
        wt_torch_axis_spin_err_f32(R, ef, &ax, &sp);
        const double d = fabs(ax - ref) / (ref + 1e-6);
        if (d > worst) worst = d;
    }
    printf("axis error vs Rodrigues in double, 20000 errors up to 0.3 rad: worst relative %.2e\n", worst);
    assert_true(worst < 2e-5);
}

static void sample(wt_jobmsg *m, const float *ctrl, uint32_t n)
{
    memset(m, 0, sizeof *m);
    m->seam_text = "arc R=0.05 sweep=360";
    m->seam_len = strlen(m->seam_text);
    m->job.travel.v_m_s = 0.01f;
    m->job.travel.a_m_s2 = 0.1f;
    m->job.travel.j_m_s3 = 1.0f;
    m->job.spin.ctrl_rad = ctrl;
    m->job.spin.n = n;
    m->job.spin.ds_m = 0.005f;
    m->job.spin.spin_rad = 0.25f;
}

static void test_jobmsg_spin(void **state)
{
    (void)state;
    static uint8_t buf[WT_JOBMSG_MAX];
    float ctrl[100], back[100];
    for (int i = 0; i < 100; ++i) ctrl[i] = sinf((float)i * 0.1f) * 3.0f;
    wt_jobmsg m, d;
    wt_jobmsg_err e;
    sample(&m, ctrl, 100);
    int n = wt_jobmsg_encode(&m, buf, sizeof buf);
    assert_true(n > 400);
    assert_int_equal(wt_jobmsg_decode(buf, (size_t)n, &d, &e), 0);
    assert_int_equal(d.job.spin.n, 100);
    assert_true(d.job.spin.ctrl_rad == NULL && d.job.spin.ds_m == 0.005f && d.job.spin.spin_rad == 0.25f);
    wt_jobmsg_spin_ctrl(&d, back);
    assert_memory_equal(back, ctrl, sizeof ctrl);
    /* a constant spin alone */
    sample(&m, NULL, 0);
    n = wt_jobmsg_encode(&m, buf, sizeof buf);
    assert_int_equal(wt_jobmsg_decode(buf, (size_t)n, &d, &e), 0);
    assert_true(d.job.spin.n == 0 && d.job.spin.spin_rad == 0.25f);
    /* no spin: no section, decoded as none */
    m.job.spin.spin_rad = 0.0f;
    const int n0 = wt_jobmsg_encode(&m, buf, sizeof buf);
    assert_int_equal(n0, n - 16);
    assert_int_equal(wt_jobmsg_decode(buf, (size_t)n0, &d, &e), 0);
    assert_false(wt_spin_active_f32(&d.job.spin));
    /* an invalid profile is not encoded */
    sample(&m, ctrl, 2);
    assert_int_equal(wt_jobmsg_encode(&m, buf, sizeof buf), -EINVAL);
    /* bad values on the wire: refused naming the field (CRC fixed up) */
    sample(&m, ctrl, 10);
    n = wt_jobmsg_encode(&m, buf, sizeof buf);
    size_t at = 8; /* find the SPIN section */
    while (buf[at] != WT_JOBSEC_SPIN) at += 4u + (size_t)(buf[at + 2] | buf[at + 3] << 8);
    const struct { size_t off; uint32_t v; const char *field; int rc; } bad[] = {
        { 4, 3u, "n", -ERANGE },                 /* n = 3 */
        { 8, 0x7FC00000u, "spin_rad", -ERANGE }, /* NaN */
        { 12, 0xBF800000u, "ds_m", -ERANGE },    /* −1 */
        { 16 + 4 * 7, 0x7F800000u, "ctrl_rad", -ERANGE },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        uint8_t b2[2048];
        memcpy(b2, buf, (size_t)n);
        for (int i = 0; i < 4; ++i) b2[at + bad[k].off + (size_t)i] = (uint8_t)(bad[k].v >> (8 * i));
        const uint32_t crc = wt_crc32(0, b2, (size_t)n - 4);
        for (int i = 0; i < 4; ++i) b2[n - 4 + i] = (uint8_t)(crc >> (8 * i));
        memset(&e, 0, sizeof e);
        const int rc = wt_jobmsg_decode(b2, (size_t)n, &d, &e);
        assert_true(rc == bad[k].rc || (k == 0 && rc == -EBADMSG));
        if (rc == -ERANGE) {
            assert_string_equal(e.section, "SPIN");
            assert_string_equal(e.field, bad[k].field);
        }
    }
}

static void test_manipulability(void **state)
{
    (void)state;
    wt_robot_desc d;
    char err[256];
    assert_int_equal(wt_robot_preset("ur5", &d, err, sizeof err), 0);
    double q[6] = { 0.3, -1.2, 1.4, -1.7, -1.3, 0.2 };
    const double m0 = wt_spinplan_manip(&d.robot, q);
    assert_true(m0 > 1e-3);
    q[5] = 2.5; /* the last joint turns the tool about its own axis: |det J| unchanged */
    assert_true(fabs(wt_spinplan_manip(&d.robot, q) - m0) < 1e-9 * fmax(1.0, m0));
    q[4] = 0.0; /* the ur5's wrist singularity */
    assert_true(wt_spinplan_manip(&d.robot, q) < 1e-9);
    assert_true(wt_spinplan_sigma_min(&d.robot, q) < 1e-6);
    /* the limit margin: the nearest revolute limit */
    const double qm[6] = { 6.0, 0, 0, 0, 0, 0 };
    assert_true(fabs(wt_spinplan_margin(&d.robot, qm) - (2 * M_PI - 6.0)) < 1e-6);
}

/* The planner end to end on the kr5arc circle (ASan covers its buffers):
 * the profile unwinds the turn, the reach check passes with it, and the job
 * sent as a message and prepared on the "controller's" side turns the torch
 * the same at every 5 mm. */
static void test_plan_and_message(void **state)
{
    (void)state;
    wt_robot_desc d;
    char err[1024];
    assert_int_equal(wt_robotfile_load(WT_SRC_DIR "/tests/data/spin/kr5arc.robot", &d, err, sizeof err), 0);
    assert_int_equal(d.tool_symmetric, 1);
    static wt_host_job hj, rx;
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = "arc R=0.05 sweep=360";
    a.speed_m_s = 0.01;
    assert_int_equal(wt_host_job_prepare(&hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(hj.spin_mode, WT_SPIN_FREE);
    assert_int_equal(wt_host_job_plan_spin(&hj, &d.robot, NULL, err, sizeof err), 0);
    assert_true(hj.job.spin.n >= 60 && hj.job.spin.ctrl_rad && hj.job.has_q_start);
    const double range = hj.plan.spin_max_rad - hj.plan.spin_min_rad;
    assert_true(range > 300 * M_PI / 180 && range < 420 * M_PI / 180);
    assert_true(hj.plan.min_limit_margin_rad > 0.05 && hj.plan.max_speed_frac < 1.0);
    assert_int_equal(wt_host_job_check_reach(&hj, &d.robot, NULL, err, sizeof err), 0);
    static uint8_t msg[WT_JOBMSG_MAX];
    const int n = wt_host_job_encode(&hj, msg, sizeof msg, err, sizeof err);
    assert_true(n > 0);
    assert_int_equal(wt_host_job_from_msg(&rx, &d, msg, (size_t)n, err, sizeof err), 0);
    assert_int_equal(rx.job.spin.n, hj.job.spin.n);
    for (double s = 0; s <= hj.length_m; s += 0.005) {
        float p1, p2;
        assert_int_equal(wt_spin_eval_f32(&hj.job.spin, (float)s, &p1, NULL, NULL), WT_OK);
        assert_int_equal(wt_spin_eval_f32(&rx.job.spin, (float)s, &p2, NULL, NULL), WT_OK);
        assert_true(p1 == p2);
    }
    /* spin=fixed: nothing planned, no section */
    wt_host_job_free(&rx);
    wt_host_job_free(&hj);
    a.torch_spec = "spin=fixed";
    assert_int_equal(wt_host_job_prepare(&hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(wt_host_job_plan_spin(&hj, &d.robot, NULL, err, sizeof err), 0);
    assert_false(wt_spin_active_f32(&hj.job.spin));
    wt_host_job_free(&hj);
}

/* START's check of a job's spin: a valid profile on a pose task passes; a
 * spin on a position-only robot, or a bad profile, is refused. */
static void test_ctl_check_job(void **state)
{
    (void)state;
    static wt_ctl ctl;
    static wt_host_job hj;
    wt_robot_desc d;
    char err[1024];
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.speed_m_s = 0.01;
    /* kr5arc, the circle, planned */
    assert_int_equal(wt_robotfile_load(WT_SRC_DIR "/tests/data/spin/kr5arc.robot", &d, err, sizeof err), 0);
    assert_int_equal(wt_ctl_init(&ctl, &d.robot, &cfg), WT_OK);
    a.seam_spec = "arc R=0.05 sweep=360";
    assert_int_equal(wt_host_job_prepare(&hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(wt_host_job_plan_spin(&hj, &d.robot, NULL, err, sizeof err), 0);
    assert_int_equal(wt_ctl_check_job(&ctl, &hj.job), WT_OK);
    float bad[8] = { 0, 0, 0, NAN, 0, 0, 0, 0 };
    wt_job j = hj.job;
    j.spin.ctrl_rad = bad;
    j.spin.n = 8;
    assert_int_equal(wt_ctl_check_job(&ctl, &j), WT_E_ARG);
    j.spin.n = 2;
    assert_int_equal(wt_ctl_check_job(&ctl, &j), WT_E_ARG);
    wt_host_job_free(&hj);
    /* the rtt tracks x y z only: no spin to turn */
    assert_int_equal(wt_robot_preset("rtt", &d, err, sizeof err), 0);
    assert_int_equal(wt_ctl_init(&ctl, &d.robot, &cfg), WT_OK);
    a.seam_spec = "helix R=0.05 b=0.01 turns=1";
    assert_int_equal(wt_host_job_prepare(&hj, &d, &a, err, sizeof err), 0);
    assert_int_equal(hj.spin_mode, WT_SPIN_FIXED);
    assert_int_equal(wt_ctl_check_job(&ctl, &hj.job), WT_OK);
    j = hj.job;
    j.spin.spin_rad = 0.3f;
    assert_int_equal(wt_ctl_check_job(&ctl, &j), WT_E_ARG);
    wt_host_job_free(&hj);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_profile_analytic), cmocka_unit_test(test_profile_c2),
        cmocka_unit_test(test_profile_errors),   cmocka_unit_test(test_turn_rates),
        cmocka_unit_test(test_axis_spin_split),  cmocka_unit_test(test_jobmsg_spin),
        cmocka_unit_test(test_manipulability),   cmocka_unit_test(test_plan_and_message),
        cmocka_unit_test(test_ctl_check_job),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
