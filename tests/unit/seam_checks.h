/* seam_checks.h — checks shared by the seam tests (static functions, host only).
 *
 * Derivatives are checked against 4th-order central differences of the f64
 * seam, (f(s−2h) − 8f(s−h) + 8f(s+h) − f(s+2h))/12h: truncation h⁴f⁽⁵⁾/30
 * and rounding ≈ eps·|f|/h, so with h = 1e-4 m and curvatures below 50 /m both
 * stay below 1e-9 relative. Traced seams add the arc-length error of the RK4
 * predictor, which runs at most half a node spacing from the nearer node:
 * ≈ (κ·h/2)⁴·(h/2)/120, 2e-12 m at κ·h = 0.05 and 1e-10 m on the superellipse
 * corners (κ·h = 0.11); a 1e-4 m difference sees it as up to ≈ 1e-7 of the
 * derivative: hence the two tolerances below.
 *
 * Include after <cmocka.h>. */
#ifndef SEAM_CHECKS_H
#define SEAM_CHECKS_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "wt_seam.h"
#include "wt_torch.h"
#include "wt_weave.h"

#define TOL_FD_ANALYTIC 1e-8 /* relative, analytic kinds */
#define TOL_FD_TRACED 2e-7

static inline double n3(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
static inline double d3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline void x3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
static inline double dist3(const double *a, const double *b)
{
    const double d[3] = { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
    return n3(d);
}

static inline wt_seam_point_f64 pt_at(const wt_seam_f64 *sm, double s)
{
    wt_seam_point_f64 p;
    const wt_status st = wt_seam_eval_f64(sm, s, &p);
    if (st != WT_OK) fail_msg("eval at s = %.9g: %s", s, wt_status_str(st));
    return p;
}

/* |t| = |n| = |b| = |ns| = |us| = 1, mutually orthogonal, t × n = b, ns × t = us, ns ⊥ t */
static inline void check_frames_f64(const wt_seam_point_f64 *p, double tol, const char *what)
{
    const double *v[5] = { p->t, p->n, p->b, p->ns, p->us };
    for (int i = 0; i < 5; ++i)
        if (fabs(n3(v[i]) - 1) > tol) fail_msg("%s s=%g: vector %d has norm %.17g", what, p->s_m, i, n3(v[i]));
    if (fabs(d3(p->t, p->n)) > tol || fabs(d3(p->t, p->b)) > tol || fabs(d3(p->n, p->b)) > tol)
        fail_msg("%s s=%g: trihedral not orthogonal", what, p->s_m);
    double c[3];
    x3(p->t, p->n, c);
    if (dist3(c, p->b) > tol) fail_msg("%s s=%g: t × n != b (left-handed?)", what, p->s_m);
    x3(p->ns, p->t, c);
    if (dist3(c, p->us) > tol || fabs(d3(p->ns, p->t)) > tol) fail_msg("%s s=%g: W frame not orthonormal", what, p->s_m);
}

static inline void check_frames_f32(const wt_seam_point_f32 *p, double tol, const char *what)
{
    wt_seam_point_f64 q;
    q.s_m = p->s_m;
    for (int i = 0; i < 3; ++i) {
        q.t[i] = p->t[i]; q.n[i] = p->n[i]; q.b[i] = p->b[i]; q.ns[i] = p->ns[i]; q.us[i] = p->us[i];
    }
    check_frames_f64(&q, tol, what);
}

/* derivative of the field at byte offset `off` (n doubles) from 5 points */
static inline void fd5(const wt_seam_point_f64 P[5], size_t off, int n, double h, double *out)
{
    for (int i = 0; i < n; ++i) {
        double f[5];
        for (int k = 0; k < 5; ++k) f[k] = ((const double *)((const char *)&P[k] + off))[i];
        out[i] = (f[0] - 8 * f[1] + 8 * f[3] - f[4]) / (12 * h);
    }
}

static inline void expect_close(const double *got, const double *want, int n, double tol, const char *what, double s)
{
    double scale = 1, err = 0;
    for (int i = 0; i < n; ++i) {
        scale = fmax(scale, fabs(want[i]));
        err = fmax(err, fabs(got[i] - want[i]));
    }
    if (err > tol * scale) {
        if (n == 3)
            fail_msg("%s at s=%.9g: (%.12g %.12g %.12g) vs (%.12g %.12g %.12g), err %.3g > %.3g", what, s, got[0], got[1],
                     got[2], want[0], want[1], want[2], err, tol * scale);
        fail_msg("%s at s=%.9g: %.12g vs %.12g, err %.3g > %.3g", what, s, got[0], want[0], err, tol * scale);
    }
}

/* Every derivative the point reports against differences of its neighbours:
 * p' = t, t' = d2p, (d2p)' = d3p, Frenet–Serret with (κ, τ) — i.e. the
 * Darboux vector τt + κb rotates t, n, b —, κ', τ', the W frame against dW,
 * dW' = ddW, the corner angle's derivatives. s must be >= 2h from segment ends. */
static inline void check_point_fd(const wt_seam_f64 *sm, double s, double h, double tol)
{
    wt_seam_point_f64 P[5];
    for (int k = 0; k < 5; ++k) P[k] = pt_at(sm, s + (k - 2) * h);
    const wt_seam_point_f64 *p = &P[2];
    double d[3], want[3], D[3], tmp[3];
#define FD(field) fd5(P, offsetof(wt_seam_point_f64, field), (int)(sizeof p->field / sizeof(double)), h, d)
    FD(p_m); expect_close(d, p->t, 3, tol, "dp/ds vs t", s);
    FD(t); expect_close(d, p->d2p, 3, tol, "dt/ds vs d2p", s);
    FD(d2p); expect_close(d, p->d3p, 3, tol * 10, "d(d2p)/ds vs d3p", s);
    /* Darboux D = τ t + κ b: dX/ds = D × X for X = t, n, b */
    for (int i = 0; i < 3; ++i) D[i] = p->tau_per_m * p->t[i] + p->kappa_per_m * p->b[i];
    FD(t); x3(D, p->t, want); expect_close(d, want, 3, tol, "dt/ds vs (τt+κb)×t", s);
    FD(n); x3(D, p->n, want); expect_close(d, want, 3, tol, "dn/ds vs (τt+κb)×n", s);
    FD(b); x3(D, p->b, want); expect_close(d, want, 3, tol, "db/ds vs (τt+κb)×b", s);
    double k1, t1;
    fd5(P, offsetof(wt_seam_point_f64, kappa_per_m), 1, h, &k1);
    fd5(P, offsetof(wt_seam_point_f64, tau_per_m), 1, h, &t1);
    expect_close(&k1, &p->dkappa_per_m2, 1, tol * 10, "dκ/ds", s);
    expect_close(&t1, &p->dtau_per_m2, 1, tol * 100, "dτ/ds", s);
    /* W = [t us ns] rotates with dW */
    FD(us); x3(p->dW, p->us, want); expect_close(d, want, 3, tol, "dus/ds vs dW×us", s);
    FD(ns); x3(p->dW, p->ns, want); expect_close(d, want, 3, tol, "dns/ds vs dW×ns", s);
    x3(p->dW, p->t, tmp); expect_close(p->d2p, tmp, 3, tol, "d2p vs dW×t", s);
    FD(dW); expect_close(d, p->ddW, 3, tol * 10, "d(dW)/ds vs ddW", s);
    if (p->has_corner) {
        double c1, c2;
        fd5(P, offsetof(wt_seam_point_f64, corner_rad), 1, h, &c1);
        fd5(P, offsetof(wt_seam_point_f64, dcorner), 1, h, &c2);
        expect_close(&c1, &p->dcorner, 1, tol * 10, "dcorner/ds", s);
        expect_close(&c2, &p->ddcorner, 1, tol * 100, "d(dcorner)/ds", s);
    }
#undef FD
}

/* Time derivatives: x(t) = p(s(t)) along s(t) = s0 + ṡt + s̈t²/2, differenced
 * in time, against wt_seam_motion_at (v, a, Frenet ω and ω̇). */
static inline void check_motion_fd(const wt_seam_f64 *sm, double s0, double sd, double sdd, double tol)
{
    /* time step: the frame turns by ≈ 0.01 rad per step, so the 4th-order
     * difference's truncation (rate·dt)⁴/30 stays near 1e-10 */
    const wt_seam_point_f64 p0 = pt_at(sm, s0);
    const double rate = (fabs(sd) + sqrt(fabs(sdd)) * 0.1) * (fabs(p0.kappa_per_m) + fabs(p0.tau_per_m) + n3(p0.dW) + 1);
    const double dt = 0.01 / rate;
    wt_seam_point_f64 P[5];
    for (int k = 0; k < 5; ++k) {
        const double t = (k - 2) * dt;
        P[k] = pt_at(sm, s0 + sd * t + sdd * t * t / 2);
    }
    wt_seam_motion_f64 m;
    assert_int_equal(wt_seam_motion_at_f64(&P[2], sd, sdd, &m), WT_OK);
    double v[3], vv[5][3], a[3];
    fd5(P, offsetof(wt_seam_point_f64, p_m), 3, dt, v);
    expect_close(v, m.v, 3, tol, "ẋ* vs d/dt p(s(t))", s0);
    /* velocity at each sample is ṡ(t)·t(s(t)); difference it for ẍ* */
    for (int k = 0; k < 5; ++k) {
        const double sdk = sd + sdd * (k - 2) * dt;
        for (int i = 0; i < 3; ++i) vv[k][i] = sdk * P[k].t[i];
    }
    for (int i = 0; i < 3; ++i) a[i] = (vv[0][i] - 8 * vv[1][i] + 8 * vv[3][i] - vv[4][i]) / (12 * dt);
    expect_close(a, m.a, 3, tol, "ẍ* vs d/dt ẋ*", s0);
    /* ω from the trihedral: Ṙ Rᵀ = [ω]×, R = [t n b] */
    double dT[3], dN[3], dB[3], w[3];
    fd5(P, offsetof(wt_seam_point_f64, t), 3, dt, dT);
    fd5(P, offsetof(wt_seam_point_f64, n), 3, dt, dN);
    fd5(P, offsetof(wt_seam_point_f64, b), 3, dt, dB);
    /* ω = ½ Σ X × Ẋ */
    double c1[3], c2[3], c3[3];
    x3(P[2].t, dT, c1); x3(P[2].n, dN, c2); x3(P[2].b, dB, c3);
    for (int i = 0; i < 3; ++i) w[i] = 0.5 * (c1[i] + c2[i] + c3[i]);
    expect_close(w, m.w, 3, tol, "ω vs trihedral rotation rate", s0);
    /* ω̇: difference the reported ω along the path */
    double wk[5][3], dw[3];
    for (int k = 0; k < 5; ++k) {
        wt_seam_motion_f64 mk;
        assert_int_equal(wt_seam_motion_at_f64(&P[k], sd + sdd * (k - 2) * dt, sdd, &mk), WT_OK);
        memcpy(wk[k], mk.w, sizeof wk[k]);
    }
    for (int i = 0; i < 3; ++i) dw[i] = (wk[0][i] - 8 * wk[1][i] + 8 * wk[3][i] - wk[4][i]) / (12 * dt);
    expect_close(dw, m.dw, 3, tol * 10, "ω̇ vs d/dt ω", s0);
}

/* No flips: consecutive samples' frames differ by no more than the rotation
 * rate allows (|ΔX| <= max(|Ω| at both ends)·Δs·1.5 + tol) over the whole
 * seam, and positions move by no more than Δs (+1e-9 m: the RK4 predictor's
 * local arc-length error between table nodes). */
static inline void check_continuity(const wt_seam_f64 *sm, int nsamp, double tol)
{
    const double L = wt_seam_length_f64(sm);
    wt_seam_point_f64 prev = pt_at(sm, 0);
    for (int k = 1; k <= nsamp; ++k) {
        const double s = L * k / nsamp;
        wt_seam_point_f64 p = pt_at(sm, s);
        if (p.segment != prev.segment) { prev = p; continue; } /* corners between segments */
        const double ds = s - prev.s_m;
        const double rate = fmax(fmax(fabs(prev.kappa_per_m) + fabs(prev.tau_per_m), n3(prev.dW)),
                                 fmax(fabs(p.kappa_per_m) + fabs(p.tau_per_m), n3(p.dW))) + 1e-9;
        const double lim = 1.5 * rate * ds + tol;
        if (dist3(p.t, prev.t) > lim || dist3(p.n, prev.n) > lim || dist3(p.b, prev.b) > lim ||
            dist3(p.ns, prev.ns) > lim || dist3(p.us, prev.us) > lim)
            fail_msg("frame jumps between s=%g and s=%g", prev.s_m, s);
        if (dist3(p.p_m, prev.p_m) > ds + 1e-9) fail_msg("position jumps at s=%g", s);
        prev = p;
    }
}

/* ω, ω̇ of the tool frame: ½ Σ X × Ẋ over the columns, differenced in time */
static inline void check_tool_rates(const wt_seam_f64 *s, double s0, double sd, double sdd, const wt_torch_cfg_f64 *c,
                             const wt_weave_cfg_f64 *wv)
{
    const double dt = 2e-3;
    double T[5][16], W[5][3], P[5][3];
    wt_torch_target_f64 mid;
    const double L = wt_seam_length_f64(s);
    for (int k = 0; k < 5; ++k) {
        const double t = (k - 2) * dt, sk = s0 + sd * t + sdd * t * t / 2, sdk = sd + sdd * t;
        const wt_seam_point_f64 p = pt_at(s, sk);
        wt_weave_offset_f64 wo, *wop = NULL;
        if (wv) {
            assert_int_equal(wt_weave_eval_f64(wv, 1 + t, sk, sdk, sdd, L, &wo), WT_OK);
            wop = &wo;
        }
        wt_torch_target_f64 o;
        assert_int_equal(wt_torch_target_at_f64(&p, c, sdk, sdd, wop, &o), WT_OK);
        memcpy(T[k], o.T, sizeof T[k]);
        memcpy(W[k], o.w, sizeof W[k]);
        P[k][0] = o.T[3]; P[k][1] = o.T[7]; P[k][2] = o.T[11];
        if (k == 2) mid = o;
    }
    double w[3] = { 0, 0, 0 }, dw[3], v[3];
    for (int cidx = 0; cidx < 3; ++cidx) {
        double X[3], Xd[3], cr[3];
        for (int i = 0; i < 3; ++i) {
            X[i] = T[2][4 * i + cidx];
            Xd[i] = (T[0][4 * i + cidx] - 8 * T[1][4 * i + cidx] + 8 * T[3][4 * i + cidx] - T[4][4 * i + cidx]) / (12 * dt);
        }
        x3(X, Xd, cr);
        for (int i = 0; i < 3; ++i) w[i] += 0.5 * cr[i];
    }
    for (int i = 0; i < 3; ++i) {
        dw[i] = (W[0][i] - 8 * W[1][i] + 8 * W[3][i] - W[4][i]) / (12 * dt);
        v[i] = (P[0][i] - 8 * P[1][i] + 8 * P[3][i] - P[4][i]) / (12 * dt);
    }
    expect_close(w, mid.w, 3, 1e-7, "tool ω vs pose rotation rate", s0);
    expect_close(dw, mid.dw, 3, 1e-6, "tool ω̇ vs d/dt ω", s0);
    expect_close(v, mid.v, 3, 1e-7, "TCP velocity vs d/dt p", s0);
}

#endif
