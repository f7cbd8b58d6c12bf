/* wt_dyn_impl.inc — template body of wt_dyn.h; instantiated by wt_dyn_f32.c
 * and wt_dyn_f64.c (see wt_real_f32.h). Not a header.
 *
 * Notation (docs/dynamics.md §1): link i is between joint i and joint i+1 and
 * carries DH frame i, whose origin O_i lies on the axis of joint i+1.
 * R_i = Rot_z(θ_i)·Rot_x(α_i) takes frame i to frame i-1; z̃_i = R_iᵀ·ẑ =
 * (0, sin α_i, cos α_i) is joint i's axis seen from frame i;
 * p*_i = O_i − O_{i-1} in frame i = (a_i, d_i sin α_i, d_i cos α_i).
 * Every per-link vector below is in its own frame i. */
#include "wt_dyn.h"
#include "wt_linalg.h"

#include <stddef.h>

typedef WT_REAL real;
typedef WT_SFX(wt_dyn_model) model_t;
typedef WT_SFX(wt_dyn_ws) ws_t;

/* ---------------------------------------------------------------- 3-vectors */

static void WT_SFX(dyn_cross)(const real a[3], const real b[3], real c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* c += a × b */
static void WT_SFX(dyn_cross_add)(const real a[3], const real b[3], real c[3])
{
    c[0] += a[1] * b[2] - a[2] * b[1];
    c[1] += a[2] * b[0] - a[0] * b[2];
    c[2] += a[0] * b[1] - a[1] * b[0];
}

/* y = I·w for a symmetric tensor I = (xx yy zz xy xz yz). */
static void WT_SFX(dyn_symv)(const real I[6], const real w[3], real y[3])
{
    y[0] = I[0] * w[0] + I[3] * w[1] + I[4] * w[2];
    y[1] = I[3] * w[0] + I[1] * w[1] + I[5] * w[2];
    y[2] = I[4] * w[0] + I[5] * w[1] + I[2] * w[2];
}

/* y = R_iᵀ v (frame i-1 → frame i): Rot_z(θ)ᵀ then Rot_x(α)ᵀ. y may alias v. */
static void WT_SFX(dyn_rot_in)(real ct, real st, real ca, real sa, const real v[3], real y[3])
{
    const real u0 = ct * v[0] + st * v[1];
    const real u1 = ct * v[1] - st * v[0];
    const real u2 = v[2];
    y[0] = u0;
    y[1] = ca * u1 + sa * u2;
    y[2] = ca * u2 - sa * u1;
}

/* y = R_i v (frame i → frame i-1): Rot_x(α) then Rot_z(θ). y may alias v. */
static void WT_SFX(dyn_rot_out)(real ct, real st, real ca, real sa, const real v[3], real y[3])
{
    const real u0 = v[0];
    const real u1 = ca * v[1] - sa * v[2];
    const real u2 = sa * v[1] + ca * v[2];
    y[0] = ct * u0 - st * u1;
    y[1] = st * u0 + ct * u1;
    y[2] = u2;
}

/* ---------------------------------------------------------------- model */

/* Add a body (mass, COM c, inertia about the COM) to an accumulating
 * (m, h = Σ m c, Io = inertia about the frame origin):
 * Io += I_c + m (|c|² 1 − c cᵀ) as a tensor. */
static void WT_SFX(dyn_add_body)(const wt_inertial *b, real *m, real h[3], real Io[6])
{
    const real mb = (real)b->mass_kg;
    const real c0 = (real)b->com_m[0], c1 = (real)b->com_m[1], c2 = (real)b->com_m[2];
    *m += mb;
    h[0] += mb * c0;
    h[1] += mb * c1;
    h[2] += mb * c2;
    Io[0] += (real)b->inertia_kg_m2[0] + mb * (c1 * c1 + c2 * c2);
    Io[1] += (real)b->inertia_kg_m2[1] + mb * (c0 * c0 + c2 * c2);
    Io[2] += (real)b->inertia_kg_m2[2] + mb * (c0 * c0 + c1 * c1);
    Io[3] += (real)b->inertia_kg_m2[3] - mb * c0 * c1;
    Io[4] += (real)b->inertia_kg_m2[4] - mb * c0 * c2;
    Io[5] += (real)b->inertia_kg_m2[5] - mb * c1 * c2;
}

wt_status WT_SFX(wt_dyn_model_init)(model_t *m, const wt_robot *r, unsigned flags)
{
    if (!m || !r) return WT_E_ARG;
    if (wt_robot_validate(r, NULL) != WT_OK) return WT_E_ARG;
    if (flags & ~(unsigned)WT_DYN_TRUE) return WT_E_ARG;
    const int n = r->n;
    m->n = r->n;
    m->flags = flags;
    for (int i = 0; i < WT_MAX_JOINTS; ++i) {
        m->prismatic[i] = 0;
        m->a[i] = m->d0[i] = m->th0[i] = m->sa[i] = WT_C(0.0);
        m->ca[i] = WT_C(1.0);
        m->m[i] = m->Jr[i] = WT_C(0.0);
        for (int k = 0; k < 3; ++k) m->h[i][k] = WT_C(0.0);
        for (int k = 0; k < 6; ++k) m->Io[i][k] = WT_C(0.0);
    }
    for (int i = 0; i < n; ++i) {
        const wt_joint *j = &r->j[i];
        m->prismatic[i] = j->type == WT_JOINT_PRISMATIC ? 1u : 0u;
        m->a[i] = (real)j->a_m;
        m->d0[i] = (real)j->d_m;
        m->th0[i] = (real)j->theta_offset_rad;
        m->ca[i] = WT_COS((real)j->alpha_rad);
        m->sa[i] = WT_SIN((real)j->alpha_rad);
        WT_SFX(dyn_add_body)(&j->link, &m->m[i], m->h[i], m->Io[i]);
        if (flags & WT_DYN_ROTOR) {
            const real g = (real)j->motor.gear;
            m->Jr[i] = g * g * (real)j->motor.rotor_inertia_kg_m2;
        }
    }
    if (flags & WT_DYN_EE) {
        WT_SFX(dyn_add_body)(&r->torch, &m->m[n - 1], m->h[n - 1], m->Io[n - 1]);
        WT_SFX(dyn_add_body)(&r->payload, &m->m[n - 1], m->h[n - 1], m->Io[n - 1]);
    }
    for (int rr = 0; rr < 3; ++rr) {
        for (int c = 0; c < 3; ++c) {
            m->Rb[3 * rr + c] = (real)r->base[4 * rr + c];
            m->Rt[3 * rr + c] = (real)r->tool[4 * rr + c];
        }
        m->pb[rr] = (real)r->base[4 * rr + 3];
        m->pt[rr] = (real)r->tool[4 * rr + 3];
    }
    /* g0 = R_baseᵀ g_world */
    for (int k = 0; k < 3; ++k)
        m->g0[k] = m->Rb[k] * (real)r->gravity_m_s2[0] + m->Rb[3 + k] * (real)r->gravity_m_s2[1] +
                   m->Rb[6 + k] * (real)r->gravity_m_s2[2];
    return WT_OK;
}

static int WT_SFX(dyn_model_ok)(const model_t *m)
{
    return m && m->n >= 1 && m->n <= WT_MAX_JOINTS;
}

/* ---------------------------------------------------------------- prepare */

wt_status WT_SFX(wt_dyn_prepare)(const model_t *m, const real q[], const real qd[], ws_t *ws)
{
    if (!WT_SFX(dyn_model_ok)(m) || !q || !ws) return WT_E_ARG;
    const int n = m->n;
    for (int i = 0; i < n; ++i)
        if (!WT_ISFINITE(q[i]) || (qd && !WT_ISFINITE(qd[i]))) return WT_E_NONFINITE;
    ws->n = m->n;
    for (int k = 0; k < 9; ++k) ws->Rw[0][k] = m->Rb[k];
    for (int k = 0; k < 3; ++k) ws->ow[0][k] = m->pb[k];
    const real zero3[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
    const real *w_p = zero3, *wd_p = zero3, *a_p = zero3; /* ω, α_vp, a_vp of frame i-1 */
    for (int i = 0; i < n; ++i) {
        const real qdi = qd ? qd[i] : WT_C(0.0);
        const real ca = m->ca[i], sa = m->sa[i];
        real th = m->th0[i], d = m->d0[i];
        if (m->prismatic[i]) d += q[i]; else th += q[i];
        const real ct = WT_COS(th), st = WT_SIN(th);
        ws->ct[i] = ct;
        ws->st[i] = st;
        real *ps = ws->ps[i];
        ps[0] = m->a[i];
        ps[1] = d * sa;
        ps[2] = d * ca;
        /* z̃ q̇: the joint rate along the joint axis, in frame i */
        const real zq[3] = { WT_C(0.0), sa * qdi, ca * qdi };
        real *w = ws->w[i], *wd = ws->wd[i], *acc = ws->acc[i];
        real wp[3];
        WT_SFX(dyn_rot_in)(ct, st, ca, sa, w_p, wp);
        WT_SFX(dyn_rot_in)(ct, st, ca, sa, wd_p, wd);
        WT_SFX(dyn_rot_in)(ct, st, ca, sa, a_p, acc);
        if (!m->prismatic[i]) {
            /* ω_i = R_iᵀω_{i-1} + z̃q̇;  α_i = R_iᵀα_{i-1} + (R_iᵀω_{i-1}) × z̃q̇ */
            for (int k = 0; k < 3; ++k) w[k] = wp[k] + zq[k];
            WT_SFX(dyn_cross_add)(wp, zq, wd);
        } else {
            for (int k = 0; k < 3; ++k) w[k] = wp[k];
            /* a_i += 2 ω_i × z̃q̇ (Coriolis of the sliding origin) */
            real t[3];
            WT_SFX(dyn_cross)(w, zq, t);
            for (int k = 0; k < 3; ++k) acc[k] += WT_C(2.0) * t[k];
        }
        /* a_i += α_i × p* + ω_i × (ω_i × p*) */
        real wxp[3];
        WT_SFX(dyn_cross_add)(wd, ps, acc);
        WT_SFX(dyn_cross)(w, ps, wxp);
        WT_SFX(dyn_cross_add)(w, wxp, acc);
        /* Link force and moment about O_i (velocity-product part):
         * F = m a + α × h + ω × (ω × h);  N = Io α + ω × (Io ω) + h × a */
        const real *h = m->h[i];
        real *F = ws->F[i], *N = ws->N[i];
        real wxh[3], Iw[3];
        for (int k = 0; k < 3; ++k) F[k] = m->m[i] * acc[k];
        WT_SFX(dyn_cross_add)(wd, h, F);
        WT_SFX(dyn_cross)(w, h, wxh);
        WT_SFX(dyn_cross_add)(w, wxh, F);
        WT_SFX(dyn_symv)(m->Io[i], wd, N);
        WT_SFX(dyn_symv)(m->Io[i], w, Iw);
        WT_SFX(dyn_cross_add)(w, Iw, N);
        WT_SFX(dyn_cross_add)(h, acc, N);
        /* World frame i: Rw_i = Rw_{i-1} Rot_z(θ) Rot_x(α); ow_i = ow_{i-1} + Rw_{i-1}(a cθ, a sθ, d) */
        const real *Rp = ws->Rw[i], *op = ws->ow[i];
        real *Rn = ws->Rw[i + 1], *on = ws->ow[i + 1];
        const real la[3] = { m->a[i] * ct, m->a[i] * st, d };
        for (int r = 0; r < 3; ++r) {
            const real x = Rp[3 * r + 0], y = Rp[3 * r + 1], z = Rp[3 * r + 2];
            const real c0 = ct * x + st * y;  /* row r of Rw_{i-1} Rot_z(θ) */
            const real c1 = ct * y - st * x;
            Rn[3 * r + 0] = c0;
            Rn[3 * r + 1] = ca * c1 + sa * z;
            Rn[3 * r + 2] = ca * z - sa * c1;
            on[r] = op[r] + x * la[0] + y * la[1] + z * la[2];
        }
        w_p = w;
        wd_p = wd;
        a_p = acc;
    }
    return WT_OK;
}

/* ---------------------------------------------------------------- inverse */

wt_status WT_SFX(wt_dyn_inverse)(const model_t *m, const ws_t *ws, const real qdd[], unsigned terms,
                                 real tau[])
{
    if (!WT_SFX(dyn_model_ok)(m) || !ws || !tau || ws->n != m->n) return WT_E_ARG;
    const int n = m->n;
    if (qdd)
        for (int i = 0; i < n; ++i)
            if (!WT_ISFINITE(qdd[i])) return WT_E_NONFINITE;
    const int vel = (terms & WT_DYN_VELOCITY) != 0u;
    real F[WT_MAX_JOINTS][3], N[WT_MAX_JOINTS][3];
    /* Forward: the part of α and a that is linear in q̈ and gravity
     * (a_0 = −g: gravity as an upward acceleration of the base). */
    real da[3], dw[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
    for (int k = 0; k < 3; ++k) da[k] = (terms & WT_DYN_GRAVITY) ? -m->g0[k] : WT_C(0.0);
    for (int i = 0; i < n; ++i) {
        const real ct = ws->ct[i], st = ws->st[i], ca = m->ca[i], sa = m->sa[i];
        const real qi = qdd ? qdd[i] : WT_C(0.0);
        WT_SFX(dyn_rot_in)(ct, st, ca, sa, dw, dw);
        WT_SFX(dyn_rot_in)(ct, st, ca, sa, da, da);
        if (!m->prismatic[i]) {
            dw[1] += sa * qi;
            dw[2] += ca * qi;
        } else {
            da[1] += sa * qi;
            da[2] += ca * qi;
        }
        WT_SFX(dyn_cross_add)(dw, ws->ps[i], da);
        /* δF = m δa + δα × h;  δN = Io δα + h × δa */
        const real *h = m->h[i];
        for (int k = 0; k < 3; ++k) F[i][k] = m->m[i] * da[k];
        WT_SFX(dyn_cross_add)(dw, h, F[i]);
        WT_SFX(dyn_symv)(m->Io[i], dw, N[i]);
        WT_SFX(dyn_cross_add)(h, da, N[i]);
        if (vel)
            for (int k = 0; k < 3; ++k) {
                F[i][k] += ws->F[i][k];
                N[i][k] += ws->N[i][k];
            }
    }
    /* Backward: f_i = F_i + R_{i+1} f_{i+1};  n_i = N_i + R_{i+1} n_{i+1} + p*_i × f_i
     * (n_i about O_{i-1}, on joint i's axis); τ_i = z̃_i·n_i or z̃_i·f_i. */
    real f[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) }, nm[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
    for (int i = n - 1; i >= 0; --i) {
        if (i + 1 < n) {
            const real ct = ws->ct[i + 1], st = ws->st[i + 1], ca = m->ca[i + 1], sa = m->sa[i + 1];
            WT_SFX(dyn_rot_out)(ct, st, ca, sa, f, f);
            WT_SFX(dyn_rot_out)(ct, st, ca, sa, nm, nm);
        }
        for (int k = 0; k < 3; ++k) {
            f[k] += F[i][k];
            nm[k] += N[i][k];
        }
        WT_SFX(dyn_cross_add)(ws->ps[i], f, nm);
        const real *v = m->prismatic[i] ? f : nm;
        real t = m->sa[i] * v[1] + m->ca[i] * v[2];
        if (qdd) t += m->Jr[i] * qdd[i];
        tau[i] = t;
    }
    return WT_OK;
}

/* ---------------------------------------------------------------- TCP */

wt_status WT_SFX(wt_dyn_tcp)(const model_t *m, const ws_t *ws, real T[16], real J[], real jdqd[6])
{
    if (!WT_SFX(dyn_model_ok)(m) || !ws || ws->n != m->n) return WT_E_ARG;
    const int n = m->n;
    const real *Rn = ws->Rw[n], *on = ws->ow[n];
    real p[3];
    for (int r = 0; r < 3; ++r)
        p[r] = on[r] + Rn[3 * r] * m->pt[0] + Rn[3 * r + 1] * m->pt[1] + Rn[3 * r + 2] * m->pt[2];
    if (T) {
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c)
                T[4 * r + c] = Rn[3 * r] * m->Rt[c] + Rn[3 * r + 1] * m->Rt[3 + c] +
                               Rn[3 * r + 2] * m->Rt[6 + c];
            T[4 * r + 3] = p[r];
        }
        T[12] = T[13] = T[14] = WT_C(0.0);
        T[15] = WT_C(1.0);
    }
    if (J) {
        for (int j = 0; j < n; ++j) {
            const real *R = ws->Rw[j], *o = ws->ow[j];
            const real z[3] = { R[2], R[5], R[8] };
            if (!m->prismatic[j]) {
                const real dd[3] = { p[0] - o[0], p[1] - o[1], p[2] - o[2] };
                real v[3];
                WT_SFX(dyn_cross)(z, dd, v);
                for (int k = 0; k < 3; ++k) {
                    J[k * n + j] = v[k];
                    J[(k + 3) * n + j] = z[k];
                }
            } else {
                for (int k = 0; k < 3; ++k) {
                    J[k * n + j] = z[k];
                    J[(k + 3) * n + j] = WT_C(0.0);
                }
            }
        }
    }
    if (jdqd) {
        /* TCP at offset t from O_n: a = a_n + α_n × t + ω_n × (ω_n × t), in frame n, then to world */
        const real *w = ws->w[n - 1], *wd = ws->wd[n - 1];
        real a[3], wxt[3];
        for (int k = 0; k < 3; ++k) a[k] = ws->acc[n - 1][k];
        WT_SFX(dyn_cross_add)(wd, m->pt, a);
        WT_SFX(dyn_cross)(w, m->pt, wxt);
        WT_SFX(dyn_cross_add)(w, wxt, a);
        for (int r = 0; r < 3; ++r) {
            jdqd[r] = Rn[3 * r] * a[0] + Rn[3 * r + 1] * a[1] + Rn[3 * r + 2] * a[2];
            jdqd[3 + r] = Rn[3 * r] * wd[0] + Rn[3 * r + 1] * wd[1] + Rn[3 * r + 2] * wd[2];
        }
    }
    return WT_OK;
}

/* ---------------------------------------------------------------- convenience */

wt_status WT_SFX(wt_dyn_rnea)(const model_t *m, const real q[], const real qd[], const real qdd[],
                              real tau[])
{
    ws_t ws;
    if (!tau) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_dyn_prepare)(m, q, qd, &ws);
    if (st != WT_OK) return st;
    return WT_SFX(wt_dyn_inverse)(m, &ws, qdd, WT_DYN_VELOCITY | WT_DYN_GRAVITY, tau);
}

wt_status WT_SFX(wt_dyn_mass)(const model_t *m, const real q[], real M[])
{
    ws_t ws;
    if (!M) return WT_E_ARG;
    wt_status st = WT_SFX(wt_dyn_prepare)(m, q, NULL, &ws);
    if (st != WT_OK) return st;
    const int n = m->n;
    real e[WT_MAX_JOINTS], col[WT_MAX_JOINTS];
    for (int i = 0; i < n; ++i) e[i] = WT_C(0.0);
    for (int j = 0; j < n; ++j) {
        e[j] = WT_C(1.0);
        st = WT_SFX(wt_dyn_inverse)(m, &ws, e, 0u, col);
        if (st != WT_OK) return st;
        e[j] = WT_C(0.0);
        for (int i = 0; i < n; ++i) M[i * n + j] = col[i];
    }
    /* symmetric by construction up to rounding: make it exactly so */
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const real s = WT_C(0.5) * (M[i * n + j] + M[j * n + i]);
            M[i * n + j] = M[j * n + i] = s;
        }
    return WT_OK;
}

wt_status WT_SFX(wt_dyn_coriolis)(const model_t *m, const real q[], const real qd[], real c[])
{
    ws_t ws;
    if (!c || !qd) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_dyn_prepare)(m, q, qd, &ws);
    if (st != WT_OK) return st;
    return WT_SFX(wt_dyn_inverse)(m, &ws, NULL, WT_DYN_VELOCITY, c);
}

wt_status WT_SFX(wt_dyn_gravity)(const model_t *m, const real q[], real g[])
{
    ws_t ws;
    if (!g) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_dyn_prepare)(m, q, NULL, &ws);
    if (st != WT_OK) return st;
    return WT_SFX(wt_dyn_inverse)(m, &ws, NULL, WT_DYN_GRAVITY, g);
}

wt_status WT_SFX(wt_dyn_jdot_qdot)(const model_t *m, const real q[], const real qd[], real jdqd[6])
{
    ws_t ws;
    if (!jdqd || !qd) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_dyn_prepare)(m, q, qd, &ws);
    if (st != WT_OK) return st;
    return WT_SFX(wt_dyn_tcp)(m, &ws, NULL, NULL, jdqd);
}
