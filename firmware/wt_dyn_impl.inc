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
#include "wt_template.h" /* WT_LA_CORE, WT_UNROLL */

#include <stddef.h>

typedef WT_REAL real;
typedef WT_SFX(wt_dyn_model) model_t;
typedef WT_SFX(wt_dyn_ws) ws_t;

#include "wt_kin_step.inc"

/* ---------------------------------------------------------------- 3-vectors */

static inline void WT_SFX(dyn_cross)(const real a[3], const real b[3], real c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* c += a × b */
static inline void WT_SFX(dyn_cross_add)(const real a[3], const real b[3], real c[3])
{
    c[0] += a[1] * b[2] - a[2] * b[1];
    c[1] += a[2] * b[0] - a[0] * b[2];
    c[2] += a[0] * b[1] - a[1] * b[0];
}

/* y = I·w for a symmetric tensor I = (xx yy zz xy xz yz). */
static inline void WT_SFX(dyn_symv)(const real I[6], const real w[3], real y[3])
{
    y[0] = I[0] * w[0] + I[3] * w[1] + I[4] * w[2];
    y[1] = I[3] * w[0] + I[1] * w[1] + I[5] * w[2];
    y[2] = I[4] * w[0] + I[5] * w[1] + I[2] * w[2];
}

/* y = R_iᵀ v (frame i-1 → frame i): Rot_z(θ)ᵀ then Rot_x(α)ᵀ. y may alias v. */
static inline void WT_SFX(dyn_rot_in)(real ct, real st, real ca, real sa, const real v[3], real y[3])
{
    const real u0 = ct * v[0] + st * v[1];
    const real u1 = ct * v[1] - st * v[0];
    const real u2 = v[2];
    y[0] = u0;
    y[1] = ca * u1 + sa * u2;
    y[2] = ca * u2 - sa * u1;
}

/* y = R_i v (frame i → frame i-1): Rot_x(α) then Rot_z(θ). y may alias v. */
static inline void WT_SFX(dyn_rot_out)(real ct, real st, real ca, real sa, const real v[3], real y[3])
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
    if (WT_SFX(wt_kin_model_init)(&m->kin, r) != WT_OK) return WT_E_ARG;
    m->n = r->n;
    m->flags = flags;
    for (int i = 0; i < WT_MAX_JOINTS; ++i) {
        m->m[i] = m->Jr[i] = WT_C(0.0);
        for (int k = 0; k < 3; ++k) m->h[i][k] = WT_C(0.0);
        for (int k = 0; k < 6; ++k) m->Io[i][k] = WT_C(0.0);
    }
    for (int i = 0; i < n; ++i) {
        const wt_joint *j = &r->j[i];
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
    /* g0 = R_baseᵀ g_world */
    const real *Rb = m->kin.Rb;
    for (int k = 0; k < 3; ++k)
        m->g0[k] = Rb[k] * (real)r->gravity_m_s2[0] + Rb[3 + k] * (real)r->gravity_m_s2[1] +
                   Rb[6 + k] * (real)r->gravity_m_s2[2];
    return WT_OK;
}

static int WT_SFX(dyn_model_ok)(const model_t *m)
{
    return m && m->n >= 1 && m->n <= WT_MAX_JOINTS && m->kin.n == m->n;
}

/* Joint i's rotation cos/sin θ, d and p*_i = (a, d sin α, d cos α). */
static inline real WT_SFX(dyn_joint)(const model_t *m, int i, real qi, real *ct, real *st, real ps[3])
{
    const WT_SFX(wt_kin_model) *k = &m->kin;
    real th = k->th0[i], d = k->d0[i];
    if (k->prismatic[i]) d += qi; else th += qi;
    if (k->prismatic[i] && !(WT_FABS(th) > WT_C(0.0))) {
        *ct = WT_C(1.0);
        *st = WT_C(0.0);
    } else {
        WT_SINCOS(th, st, ct);
    }
    ps[0] = k->a[i];
    ps[1] = d * k->sa[i];
    ps[2] = d * k->ca[i];
    return d;
}

/* One link of the forward recursion, in frame i: from frame i-1's ω, α and
 * origin acceleration a (w_p, al_p, a_p; zeros for the base at rest) and the
 * joint's rate and acceleration, this link's
 *   revolute:  ω = Rᵀω_p + z̃q̇,  α = Rᵀα_p + (Rᵀω_p) × z̃q̇ + z̃q̈,  a = Rᵀa_p
 *   prismatic: ω = Rᵀω_p,       α = Rᵀα_p,                    a = Rᵀa_p + 2ω × z̃q̇ + z̃q̈
 *   then a += α × p* + ω × (ω × p*).
 * With no q̈ and a_p the velocity-product part these are the velocity
 * products (wt_dyn_prepare); with the full a_p (gravity as −g0 at the base)
 * and q̈ the total accelerations (the single-pass RNEA). */
static inline void WT_SFX(dyn_fwd_link)(const WT_SFX(wt_kin_model) *k, int i, real ct, real st, const real ps[3],
                                        const real *qd, const real *qdd, const real *w_p, const real *al_p,
                                        const real *a_p, real w[3], real al[3], real a[3])
{
    /* qd / qdd NULL: no joint rates (ω = 0: the velocity terms vanish) / no q̈ */
    const real ca = k->ca[i], sa = k->sa[i];
    real wp[3];
    if (qd) WT_SFX(dyn_rot_in)(ct, st, ca, sa, w_p, wp);
    WT_SFX(dyn_rot_in)(ct, st, ca, sa, al_p, al);
    WT_SFX(dyn_rot_in)(ct, st, ca, sa, a_p, a);
    if (qd) {
        const real zq[3] = { WT_C(0.0), sa * qd[i], ca * qd[i] }; /* z̃ q̇ in frame i */
        if (!k->prismatic[i]) {
            for (int c = 0; c < 3; ++c) w[c] = wp[c] + zq[c];
            WT_SFX(dyn_cross_add)(wp, zq, al);
        } else {
            for (int c = 0; c < 3; ++c) w[c] = wp[c];
            /* a += 2 ω × z̃q̇ (Coriolis of the sliding origin) */
            real t[3];
            WT_SFX(dyn_cross)(w, zq, t);
            for (int c = 0; c < 3; ++c) a[c] += WT_C(2.0) * t[c];
        }
    } else {
        w[0] = w[1] = w[2] = WT_C(0.0);
    }
    if (qdd) { /* + z̃ q̈: to α (revolute) or a (prismatic) */
        real *t = k->prismatic[i] ? a : al;
        t[1] += sa * qdd[i];
        t[2] += ca * qdd[i];
    }
    WT_SFX(dyn_cross_add)(al, ps, a);
    if (qd) {
        real wxp[3];
        WT_SFX(dyn_cross)(w, ps, wxp);
        WT_SFX(dyn_cross_add)(w, wxp, a);
    }
}

/* The velocity-only force terms of link i: F = ω × (ω × h), N = ω × (Io ω). */
static inline void WT_SFX(dyn_vel_force)(const model_t *m, int i, const real w[3], real F[3], real N[3])
{
    const real *h = m->h[i];
    real wxh[3], Iw[3];
    WT_SFX(dyn_cross)(w, h, wxh);
    WT_SFX(dyn_cross)(w, wxh, F);
    WT_SFX(dyn_symv)(m->Io[i], w, Iw);
    WT_SFX(dyn_cross)(w, Iw, N);
}

/* The acceleration terms, added: F += m a + α × h, N += Io α + h × a. */
static inline void WT_SFX(dyn_acc_force)(const model_t *m, int i, const real al[3], const real a[3], real F[3],
                                         real N[3])
{
    const real *h = m->h[i];
    real Ia[3];
    for (int c = 0; c < 3; ++c) F[c] += m->m[i] * a[c];
    WT_SFX(dyn_cross_add)(al, h, F);
    WT_SFX(dyn_symv)(m->Io[i], al, Ia);
    for (int c = 0; c < 3; ++c) N[c] += Ia[c];
    WT_SFX(dyn_cross_add)(h, a, N);
}

/* Backward: f_i = F_i + R_{i+1} f_{i+1};  n_i = N_i + R_{i+1} n_{i+1} + p*_i × f_i
 * (n_i about O_{i-1}, on joint i's axis); τ_i = z̃_i·n_i or z̃_i·f_i
 * (+ the rotor's gear²·J·q̈_i). */
WT_LA_CORE void WT_SFX(dyn_backward)(const model_t *m, int n, const real ct[], const real st[], const real ps[][3],
                                     const real F[][3], const real N[][3], const real qdd[], real tau[])
{
    const WT_SFX(wt_kin_model) *k = &m->kin;
    real f[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) }, nm[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
    WT_UNROLL
    for (int i = n - 1; i >= 0; --i) {
        if (i + 1 < n) {
            const real c1 = ct[i + 1], s1 = st[i + 1], ca = k->ca[i + 1], sa = k->sa[i + 1];
            WT_SFX(dyn_rot_out)(c1, s1, ca, sa, f, f);
            WT_SFX(dyn_rot_out)(c1, s1, ca, sa, nm, nm);
        }
        for (int c = 0; c < 3; ++c) {
            f[c] += F[i][c];
            nm[c] += N[i][c];
        }
        WT_SFX(dyn_cross_add)(ps[i], f, nm);
        const real *v = k->prismatic[i] ? f : nm;
        real t = k->sa[i] * v[1] + k->ca[i] * v[2];
        if (qdd) t += m->Jr[i] * qdd[i];
        tau[i] = t;
    }
}

/* ---------------------------------------------------------------- prepare */

/* The forward recursion of everything that depends on (q, q̇) only: ω, the
 * velocity-product parts of α and of the origin's acceleration, the
 * velocity-only force terms ω×(ω×h) and ω×(I ω), and (frames != 0) the
 * world frames. */
WT_LA_CORE void WT_SFX(dyn_prepare_core)(const model_t *m, int n, const real q[], const real qd[], ws_t *ws,
                                          int frames)
{
    const WT_SFX(wt_kin_model) *k = &m->kin;
    WT_UNROLL
    for (int i = 0; i < n; ++i) {
        real ct, st;
        real *ps = ws->ps[i];
        const real d = WT_SFX(dyn_joint)(m, i, q[i], &ct, &st, ps);
        ws->ct[i] = ct;
        ws->st[i] = st;
        const real ca = k->ca[i], sa = k->sa[i];
        if (frames)
            WT_SFX(kin_step)(ws->Rw[i], ws->ow[i], ct, st, k->twist[i], ca, sa, k->a[i], d, ws->Rw[i + 1], ws->ow[i + 1]);
        if (!qd) continue;
        static const real zero3[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
        WT_SFX(dyn_fwd_link)(k, i, ct, st, ps, qd, NULL, i ? ws->w[i - 1] : zero3, i ? ws->wd[i - 1] : zero3,
                             i ? ws->acc[i - 1] : zero3, ws->w[i], ws->wd[i], ws->acc[i]);
        WT_SFX(dyn_vel_force)(m, i, ws->w[i], ws->F[i], ws->N[i]);
    }
}

static wt_status WT_SFX(dyn_prepare)(const model_t *m, const real q[], const real qd[], ws_t *ws, int frames)
{
    if (!WT_SFX(dyn_model_ok)(m) || !q || !ws) return WT_E_ARG;
    const int n = m->n;
    for (int i = 0; i < n; ++i)
        if (!WT_ISFINITE(q[i]) || (qd && !WT_ISFINITE(qd[i]))) return WT_E_NONFINITE;
    const WT_SFX(wt_kin_model) *k = &m->kin;
    ws->n = m->n;
    ws->moving = (uint8_t)(qd != NULL);
    ws->frames_ok = (uint8_t)(frames != 0);
    if (frames) {
        for (int c = 0; c < 9; ++c) ws->Rw[0][c] = k->Rb[c];
        for (int c = 0; c < 3; ++c) ws->ow[0][c] = k->pb[c];
    }
    if (n == 6) WT_SFX(dyn_prepare_core)(m, 6, q, qd, ws, frames);
    else WT_SFX(dyn_prepare_core)(m, n, q, qd, ws, frames);
    return WT_OK;
}

wt_status WT_SFX(wt_dyn_prepare)(const model_t *m, const real q[], const real qd[], ws_t *ws)
{
    return WT_SFX(dyn_prepare)(m, q, qd, ws, 1);
}

/* ---------------------------------------------------------------- inverse */

/* The passes of wt_dyn_inverse for n links (a constant for 6: the link
 * loops unrolled, their indices folded). */
WT_LA_CORE void WT_SFX(dyn_inverse_core)(const model_t *m, int n, const ws_t *ws, const real qdd[], unsigned terms,
                                         real tau[])
{
    const WT_SFX(wt_kin_model) *k = &m->kin;
    const int vel = (terms & WT_DYN_VELOCITY) != 0u && ws->moving;
    real F[WT_MAX_JOINTS][3], N[WT_MAX_JOINTS][3];
    /* Forward: the part of α and a that is linear in q̈ and gravity
     * (a_0 = −g: gravity as an upward acceleration of the base); the total
     * is that plus the velocity-product part of prepare (VELOCITY). */
    real da[3], dw[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
    for (int c = 0; c < 3; ++c) da[c] = (terms & WT_DYN_GRAVITY) ? -m->g0[c] : WT_C(0.0);
    WT_UNROLL
    for (int i = 0; i < n; ++i) {
        const real ct = ws->ct[i], st = ws->st[i], ca = k->ca[i], sa = k->sa[i];
        const real qi = qdd ? qdd[i] : WT_C(0.0);
        WT_SFX(dyn_rot_in)(ct, st, ca, sa, dw, dw);
        WT_SFX(dyn_rot_in)(ct, st, ca, sa, da, da);
        if (!k->prismatic[i]) {
            dw[1] += sa * qi;
            dw[2] += ca * qi;
        } else {
            da[1] += sa * qi;
            da[2] += ca * qi;
        }
        WT_SFX(dyn_cross_add)(dw, ws->ps[i], da);
        real al[3], ac[3];
        for (int c = 0; c < 3; ++c) {
            al[c] = vel ? dw[c] + ws->wd[i][c] : dw[c];
            ac[c] = vel ? da[c] + ws->acc[i][c] : da[c];
            F[i][c] = vel ? ws->F[i][c] : WT_C(0.0);
            N[i][c] = vel ? ws->N[i][c] : WT_C(0.0);
        }
        /* F = m a + α × h [+ ω×(ω×h)];  N = Io α + h × a [+ ω×(Io ω)] */
        WT_SFX(dyn_acc_force)(m, i, al, ac, F[i], N[i]);
    }
    WT_SFX(dyn_backward)(m, n, ws->ct, ws->st, (const real(*)[3])ws->ps, (const real(*)[3])F, (const real(*)[3])N, qdd,
                         tau);
}

wt_status WT_SFX(wt_dyn_inverse)(const model_t *m, const ws_t *ws, const real qdd[], unsigned terms,
                                 real tau[])
{
    if (!WT_SFX(dyn_model_ok)(m) || !ws || !tau || ws->n != m->n) return WT_E_ARG;
    const int n = m->n;
    if (qdd)
        for (int i = 0; i < n; ++i)
            if (!WT_ISFINITE(qdd[i])) return WT_E_NONFINITE;
    if (n == 6) WT_SFX(dyn_inverse_core)(m, 6, ws, qdd, terms, tau);
    else WT_SFX(dyn_inverse_core)(m, n, ws, qdd, terms, tau);
    return WT_OK;
}

/* ---------------------------------------------------------------- TCP */

wt_status WT_SFX(wt_dyn_tcp)(const model_t *m, const ws_t *ws, real T[16], real J[], real jdqd[6])
{
    if (!WT_SFX(dyn_model_ok)(m) || !ws || ws->n != m->n) return WT_E_ARG;
    const int n = m->n;
    if (!ws->frames_ok) return WT_E_ARG;
    const WT_SFX(wt_kin_model) *k = &m->kin;
    const real *Rn = ws->Rw[n], *on = ws->ow[n];
    real p[3];
    for (int r = 0; r < 3; ++r)
        p[r] = on[r] + Rn[3 * r] * k->pt[0] + Rn[3 * r + 1] * k->pt[1] + Rn[3 * r + 2] * k->pt[2];
    if (T) {
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c)
                T[4 * r + c] = Rn[3 * r] * k->Rt[c] + Rn[3 * r + 1] * k->Rt[3 + c] + Rn[3 * r + 2] * k->Rt[6 + c];
            T[4 * r + 3] = p[r];
        }
        T[12] = T[13] = T[14] = WT_C(0.0);
        T[15] = WT_C(1.0);
    }
    if (J) WT_SFX(wt_kin_jacobian_from_frames)(k, (const real(*)[9])ws->Rw, (const real(*)[3])ws->ow, p, J);
    if (jdqd) {
        /* TCP at offset t from O_n: a = a_n + α_n × t + ω_n × (ω_n × t), in frame n, then to world */
        const real zero3[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
        const real *w = ws->moving ? ws->w[n - 1] : zero3, *wd = ws->moving ? ws->wd[n - 1] : zero3;
        real a[3], wxt[3];
        for (int c = 0; c < 3; ++c) a[c] = ws->moving ? ws->acc[n - 1][c] : WT_C(0.0);
        WT_SFX(dyn_cross_add)(wd, k->pt, a);
        WT_SFX(dyn_cross)(w, k->pt, wxt);
        WT_SFX(dyn_cross_add)(w, wxt, a);
        for (int r = 0; r < 3; ++r) {
            jdqd[r] = Rn[3 * r] * a[0] + Rn[3 * r + 1] * a[1] + Rn[3 * r + 2] * a[2];
            jdqd[3 + r] = Rn[3 * r] * wd[0] + Rn[3 * r + 1] * wd[1] + Rn[3 * r + 2] * wd[2];
        }
    }
    return WT_OK;
}

/* ---------------------------------------------------------------- convenience */

/* The RNEA in one forward and one backward pass, for a state given whole
 * (the convenience functions; the control step's prepare/inverse split
 * exists because J̇q̇ is needed before q̈): total accelerations, gravity as
 * the base's upward acceleration (grav), each link's force formed once. */
static wt_status WT_SFX(dyn_rnea1)(const model_t *m, const real q[], const real qd[], const real qdd[], int grav,
                                   real tau[])
{
    if (!WT_SFX(dyn_model_ok)(m) || !q || !tau) return WT_E_ARG;
    const int n = m->n;
    for (int i = 0; i < n; ++i)
        if (!WT_ISFINITE(q[i]) || (qd && !WT_ISFINITE(qd[i])) || (qdd && !WT_ISFINITE(qdd[i]))) return WT_E_NONFINITE;
    const WT_SFX(wt_kin_model) *k = &m->kin;
    real ct[WT_MAX_JOINTS], st[WT_MAX_JOINTS], ps[WT_MAX_JOINTS][3];
    real w[WT_MAX_JOINTS][3], al[WT_MAX_JOINTS][3], a[WT_MAX_JOINTS][3], F[WT_MAX_JOINTS][3], N[WT_MAX_JOINTS][3];
    const real zero3[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
    real a0[3];
    for (int c = 0; c < 3; ++c) a0[c] = grav ? -m->g0[c] : WT_C(0.0);
    for (int i = 0; i < n; ++i) {
        (void)WT_SFX(dyn_joint)(m, i, q[i], &ct[i], &st[i], ps[i]);
        WT_SFX(dyn_fwd_link)(k, i, ct[i], st[i], ps[i], qd, qdd, i ? w[i - 1] : zero3, i ? al[i - 1] : zero3,
                             i ? a[i - 1] : a0, w[i], al[i], a[i]);
        if (qd) WT_SFX(dyn_vel_force)(m, i, w[i], F[i], N[i]);
        else
            for (int c = 0; c < 3; ++c) F[i][c] = N[i][c] = WT_C(0.0);
        WT_SFX(dyn_acc_force)(m, i, al[i], a[i], F[i], N[i]);
    }
    WT_SFX(dyn_backward)(m, m->n, ct, st, (const real(*)[3])ps, (const real(*)[3])F, (const real(*)[3])N, qdd, tau);
    return WT_OK;
}

wt_status WT_SFX(wt_dyn_rnea)(const model_t *m, const real q[], const real qd[], const real qdd[],
                              real tau[])
{
    return WT_SFX(dyn_rnea1)(m, q, qd, qdd, 1, tau);
}

/* I' = R I Rᵀ for a symmetric tensor (xx yy zz xy xz yz), R = Rot_z(θ)·Rot_x(α)
 * (frame i → frame i-1). */
static void WT_SFX(dyn_rot_tensor)(real ct, real st, real ca, real sa, const real I[6], real O[6])
{
    /* columns of I, each taken to frame i-1, then the rows the same way */
    const real c0[3] = { I[0], I[3], I[4] }, c1[3] = { I[3], I[1], I[5] }, c2[3] = { I[4], I[5], I[2] };
    real r0[3], r1[3], r2[3];
    WT_SFX(dyn_rot_out)(ct, st, ca, sa, c0, r0);
    WT_SFX(dyn_rot_out)(ct, st, ca, sa, c1, r1);
    WT_SFX(dyn_rot_out)(ct, st, ca, sa, c2, r2);
    /* (R I) has columns r0 r1 r2; (R I) Rᵀ = R (R I)ᵀ: rotate its rows */
    const real x0[3] = { r0[0], r1[0], r2[0] }, x1[3] = { r0[1], r1[1], r2[1] }, x2[3] = { r0[2], r1[2], r2[2] };
    real y0[3], y1[3], y2[3];
    WT_SFX(dyn_rot_out)(ct, st, ca, sa, x0, y0);
    WT_SFX(dyn_rot_out)(ct, st, ca, sa, x1, y1);
    WT_SFX(dyn_rot_out)(ct, st, ca, sa, x2, y2);
    O[0] = y0[0];
    O[1] = y1[1];
    O[2] = y2[2];
    O[3] = y1[0];
    O[4] = y2[0];
    O[5] = y2[1];
}

/* M(q) by the composite-rigid-body algorithm (Featherstone's CRBA in this
 * per-link form): the composite body C_i = link i ⊕ C_{i+1} (mass, first
 * moment, inertia about O_i, frame i) is built tip to base; column j is the
 * force C_j needs for a unit q̈_j, carried to the base like the RNEA's
 * backward pass: M_ij = z̃_i·n_i (revolute) or z̃_i·f_i (prismatic), i <= j.
 * O(n²), no velocities, no gravity, ≈ 40 % of n RNEA passes. */
wt_status WT_SFX(wt_dyn_mass)(const model_t *m, const real q[], real M[])
{
    if (!M) return WT_E_ARG;
    if (!WT_SFX(dyn_model_ok)(m) || !q) return WT_E_ARG;
    const int n = m->n;
    for (int i = 0; i < n; ++i)
        if (!WT_ISFINITE(q[i])) return WT_E_NONFINITE;
    const WT_SFX(wt_kin_model) *k = &m->kin;
    real ct[WT_MAX_JOINTS], st[WT_MAX_JOINTS], ps[WT_MAX_JOINTS][3];
    for (int i = 0; i < n; ++i) (void)WT_SFX(dyn_joint)(m, i, q[i], &ct[i], &st[i], ps[i]);
    /* composite bodies, tip to base */
    real cm = WT_C(0.0), ch[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) }, cI[6];
    for (int c = 0; c < 6; ++c) cI[c] = WT_C(0.0);
    real Cm[WT_MAX_JOINTS], Ch[WT_MAX_JOINTS][3], CI[WT_MAX_JOINTS][6];
    for (int i = n - 1; i >= 0; --i) {
        if (i + 1 < n) {
            /* C_{i+1} (frame i+1, about O_{i+1}) into frame i about O_i:
             * rotate, then shift the origin by r = O_{i+1} − O_i = R_{i+1} p*_{i+1}:
             * h' = R h + m r,  I' = R I Rᵀ + 2(r·Rh)1 − Rh rᵀ − r (Rh)ᵀ + m(|r|² 1 − r rᵀ) */
            const real c1 = ct[i + 1], s1 = st[i + 1], ca = k->ca[i + 1], sa = k->sa[i + 1];
            real hr[3], r[3], Ir[6];
            WT_SFX(dyn_rot_out)(c1, s1, ca, sa, ch, hr);
            WT_SFX(dyn_rot_out)(c1, s1, ca, sa, ps[i + 1], r);
            WT_SFX(dyn_rot_tensor)(c1, s1, ca, sa, cI, Ir);
            const real rh = r[0] * hr[0] + r[1] * hr[1] + r[2] * hr[2];
            const real rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            cI[0] = Ir[0] + WT_C(2.0) * (rh - hr[0] * r[0]) + cm * (rr - r[0] * r[0]);
            cI[1] = Ir[1] + WT_C(2.0) * (rh - hr[1] * r[1]) + cm * (rr - r[1] * r[1]);
            cI[2] = Ir[2] + WT_C(2.0) * (rh - hr[2] * r[2]) + cm * (rr - r[2] * r[2]);
            cI[3] = Ir[3] - (hr[0] * r[1] + r[0] * hr[1]) - cm * r[0] * r[1];
            cI[4] = Ir[4] - (hr[0] * r[2] + r[0] * hr[2]) - cm * r[0] * r[2];
            cI[5] = Ir[5] - (hr[1] * r[2] + r[1] * hr[2]) - cm * r[1] * r[2];
            for (int c = 0; c < 3; ++c) ch[c] = hr[c] + cm * r[c];
        }
        cm += m->m[i];
        for (int c = 0; c < 3; ++c) ch[c] += m->h[i][c];
        for (int c = 0; c < 6; ++c) cI[c] += m->Io[i][c];
        Cm[i] = cm;
        for (int c = 0; c < 3; ++c) Ch[i][c] = ch[c];
        for (int c = 0; c < 6; ++c) CI[i][c] = cI[c];
    }
    for (int j = 0; j < n; ++j) {
        /* unit q̈_j: revolute α = z̃, a(O_j) = z̃ × p*_j; prismatic α = 0, a = z̃ */
        const real z[3] = { WT_C(0.0), k->sa[j], k->ca[j] };
        real al[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) }, ac[3];
        if (!k->prismatic[j]) {
            for (int c = 0; c < 3; ++c) al[c] = z[c];
            WT_SFX(dyn_cross)(z, ps[j], ac);
        } else {
            for (int c = 0; c < 3; ++c) ac[c] = z[c];
        }
        real f[3], nm[3];
        /* cppcheck-suppress uninitvar ; Cm[0..n-1] are written by the tip-to-base loop above, the only ones read */
        for (int c = 0; c < 3; ++c) f[c] = Cm[j] * ac[c];
        WT_SFX(dyn_cross_add)(al, Ch[j], f);
        WT_SFX(dyn_symv)(CI[j], al, nm);
        WT_SFX(dyn_cross_add)(Ch[j], ac, nm);
        for (int i = j; i >= 0; --i) {
            if (i < j) {
                WT_SFX(dyn_rot_out)(ct[i + 1], st[i + 1], k->ca[i + 1], k->sa[i + 1], f, f);
                WT_SFX(dyn_rot_out)(ct[i + 1], st[i + 1], k->ca[i + 1], k->sa[i + 1], nm, nm);
            }
            /* n about O_{i-1} */
            real nn[3] = { nm[0], nm[1], nm[2] };
            WT_SFX(dyn_cross_add)(ps[i], f, nn);
            const real *v = k->prismatic[i] ? f : nn;
            const real mij = k->sa[i] * v[1] + k->ca[i] * v[2];
            M[i * n + j] = mij;
            M[j * n + i] = mij;
            for (int c = 0; c < 3; ++c) nm[c] = nn[c];
        }
        M[j * n + j] += m->Jr[j];
    }
    return WT_OK;
}

wt_status WT_SFX(wt_dyn_coriolis)(const model_t *m, const real q[], const real qd[], real c[])
{
    if (!c || !qd) return WT_E_ARG;
    return WT_SFX(dyn_rnea1)(m, q, qd, NULL, 0, c);
}

wt_status WT_SFX(wt_dyn_gravity)(const model_t *m, const real q[], real g[])
{
    if (!g) return WT_E_ARG;
    return WT_SFX(dyn_rnea1)(m, q, NULL, NULL, 1, g);
}

wt_status WT_SFX(wt_dyn_jdot_qdot)(const model_t *m, const real q[], const real qd[], real jdqd[6])
{
    ws_t ws;
    if (!jdqd || !qd) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_dyn_prepare)(m, q, qd, &ws);
    if (st != WT_OK) return st;
    return WT_SFX(wt_dyn_tcp)(m, &ws, NULL, NULL, jdqd);
}
