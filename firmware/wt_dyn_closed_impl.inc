/* wt_dyn_closed_impl.inc — template body of wt_dyn_closed.h (see
 * wt_real_f32.h). The formulas are docs/dynamics.md §2, term by term. */
#include "wt_dyn_closed.h"

#include <stddef.h>

typedef WT_REAL real;
typedef WT_SFX(wt_dyn_closed_model) MODEL;
#include "wt_linalg.h" /* wt_sincos */

static int WT_SFX(cl_zero)(float v) { return !(WT_FABS((real)v) > WT_C(0.0)); }

static wt_status WT_SFX(cl_check)(const wt_robot *r, int n, const real q[], const real qd[])
{
    if (!r || !q) return WT_E_ARG;
    if (wt_robot_validate(r, NULL) != WT_OK || r->n != n) return WT_E_ARG;
    for (int i = 0; i < n; ++i)
        if (!WT_ISFINITE(q[i]) || (qd && !WT_ISFINITE(qd[i]))) return WT_E_NONFINITE;
    return WT_OK;
}

/* g0 = R_baseᵀ g (gravity in DH frame 0). */
static void WT_SFX(cl_g0)(const wt_robot *r, real g0[3])
{
    for (int k = 0; k < 3; ++k)
        g0[k] = (real)r->base[k] * (real)r->gravity_m_s2[0] + (real)r->base[4 + k] * (real)r->gravity_m_s2[1] +
                (real)r->base[8 + k] * (real)r->gravity_m_s2[2];
}

static real WT_SFX(cl_rotor)(const wt_robot *r, int i, unsigned flags)
{
    if (!(flags & WT_DYN_ROTOR)) return WT_C(0.0);
    const real g = (real)r->j[i].motor.gear;
    return g * g * (real)r->j[i].motor.rotor_inertia_kg_m2;
}

/* The bodies on the last link: the link itself, then torch and payload if flagged. */
static int WT_SFX(cl_last_bodies)(const wt_robot *r, unsigned flags, const wt_inertial *b[3])
{
    b[0] = &r->j[r->n - 1].link;
    if (!(flags & WT_DYN_EE)) return 1;
    b[1] = &r->torch;
    b[2] = &r->payload;
    return 3;
}

/* ------------------------------------------------------------------ 2R planar
 * k: 0 l1, 1 s2x, 2 s2y, 3 J1 + m2 l1² + J2 (M11's constant), 4 J2, 5 m1 r1x,
 *    6 m1 r1y, 7 m2 */

static wt_status WT_SFX(cl_init_rr)(MODEL *m, const wt_robot *r, unsigned flags)
{
    if (r->n != 2 || r->j[0].type != WT_JOINT_REVOLUTE || r->j[1].type != WT_JOINT_REVOLUTE ||
        !WT_SFX(cl_zero)(r->j[0].alpha_rad) || !WT_SFX(cl_zero)(r->j[1].alpha_rad))
        return WT_E_ARG;
    const real l1 = (real)r->j[0].a_m, l2 = (real)r->j[1].a_m;
    /* link 1: r1 = (l1 + x1, y1) from joint 1's axis; J1 = Izz1 + m1|r1|² */
    const wt_inertial *L1 = &r->j[0].link;
    const real m1 = (real)L1->mass_kg;
    const real r1x = l1 + (real)L1->com_m[0], r1y = (real)L1->com_m[1];
    const real J1 = (real)L1->inertia_kg_m2[2] + m1 * (r1x * r1x + r1y * r1y);
    /* bodies on link 2: m2 = Σm, s2 = Σ m r_k, J2 = Σ (Izz + m|r_k|²), r_k = (l2 + x_k, y_k) */
    const wt_inertial *b[3];
    const int nb = WT_SFX(cl_last_bodies)(r, flags, b);
    real m2 = WT_C(0.0), s2x = WT_C(0.0), s2y = WT_C(0.0), J2 = WT_C(0.0);
    for (int k = 0; k < nb; ++k) {
        const real mk = (real)b[k]->mass_kg;
        const real rx = l2 + (real)b[k]->com_m[0], ry = (real)b[k]->com_m[1];
        m2 += mk;
        s2x += mk * rx;
        s2y += mk * ry;
        J2 += (real)b[k]->inertia_kg_m2[2] + mk * (rx * rx + ry * ry);
    }
    m->k[0] = l1;
    m->k[1] = s2x;
    m->k[2] = s2y;
    m->k[3] = J1 + m2 * l1 * l1 + J2;
    m->k[4] = J2;
    m->k[5] = m1 * r1x;
    m->k[6] = m1 * r1y;
    m->k[7] = m2;
    return WT_OK;
}

static void WT_SFX(cl_eval_rr)(const MODEL *m, const real q[2], const real qd[2], real M[4], real c[2], real g[2])
{
    const real *k = m->k, l1 = k[0], s2x = k[1], s2y = k[2];
    real s1, c1, s2, c2;
    WT_SINCOS(q[0] + m->th[0], &s1, &c1);
    WT_SINCOS(q[1] + m->th[1], &s2, &c2);
    /* H(q2) = l1 (s2x cos φ2 − s2y sin φ2), the coupling; H' = dH/dq2 */
    const real H = l1 * (s2x * c2 - s2y * s2);
    const real Hp = -l1 * (s2x * s2 + s2y * c2);
    if (M) {
        M[0] = k[3] + WT_C(2.0) * H + m->rot[0];
        M[1] = M[2] = k[4] + H;
        M[3] = k[4] + m->rot[1];
    }
    if (c) {
        const real w1 = qd ? qd[0] : WT_C(0.0), w2 = qd ? qd[1] : WT_C(0.0);
        c[0] = Hp * (WT_C(2.0) * w1 * w2 + w2 * w2);
        c[1] = -Hp * w1 * w1;
    }
    if (g) {
        const real *g0 = m->g0, mr1x = k[5], mr1y = k[6], m2 = k[7];
        /* V = −g0·(m1 R(φ1) r1 + m2 R(φ1)(l1, 0) + R(φ1+φ2) s2);  d/dφ R(φ)v = R(φ)(−v_y, v_x) */
        const real c12 = c1 * c2 - s1 * s2, s12 = s1 * c2 + c1 * s2;
        /* R(φ)·(−v_y, v_x) = (−v_y cφ − v_x sφ, −v_y sφ + v_x cφ) */
        const real d1x = -mr1y * c1 - mr1x * s1, d1y = -mr1y * s1 + mr1x * c1; /* link 1 (× m1) */
        const real e1x = -l1 * s1, e1y = l1 * c1;                              /* elbow */
        const real d2x = -s2y * c12 - s2x * s12, d2y = -s2y * s12 + s2x * c12; /* link 2 group */
        g[1] = -(g0[0] * d2x + g0[1] * d2y);
        g[0] = -(g0[0] * (d1x + m2 * e1x) + g0[1] * (d1y + m2 * e1y)) + g[1];
    }
}

/* ------------------------------------------------------------------ RTT
 * k: 0 A0 (M11's constant part), 1 m2 + m3, 2 m3, 3 Sx, 4 Sy, 6 sα,
 *    7 cα, 8..9 the x, y first moment of links 1–2 in frame 1 */

static wt_status WT_SFX(cl_init_rtt)(MODEL *m, const wt_robot *r, unsigned flags)
{
    const wt_joint *j = r->j;
    if (r->n != 3 || j[0].type != WT_JOINT_REVOLUTE || j[1].type != WT_JOINT_PRISMATIC ||
        j[2].type != WT_JOINT_PRISMATIC || !WT_SFX(cl_zero)(j[0].a_m) || !WT_SFX(cl_zero)(j[1].a_m) ||
        !WT_SFX(cl_zero)(j[2].a_m) || !WT_SFX(cl_zero)(j[0].alpha_rad) ||
        !WT_SFX(cl_zero)(j[2].alpha_rad) || !WT_SFX(cl_zero)(j[1].theta_offset_rad) ||
        !WT_SFX(cl_zero)(j[2].theta_offset_rad))
        return WT_E_ARG;
    const real ca = WT_COS((real)j[1].alpha_rad), sa = WT_SIN((real)j[1].alpha_rad);
    /* In frame 1 (turning with φ1 about ẑ through O_1): O_3 = (0, −sα D3, D2 + cα D3),
     * a body on links 2/3 with COM c (frame 2/3 axes) sits at O + c', c' = Rot_x(α) c,
     * and its inertia about ẑ is uᵀ I u with u = (0, sα, cα). */
    real A0, m2, m3 = WT_C(0.0), Sx = WT_C(0.0), Sy = WT_C(0.0);
    real P[2]; /* Σ m p (x, y), the first moment in frame 1 */
    {
        const wt_inertial *L = &j[0].link;
        const real m1 = (real)L->mass_kg, x = (real)L->com_m[0], y = (real)L->com_m[1];
        A0 = m1 * (x * x + y * y) + (real)L->inertia_kg_m2[2];
        P[0] = m1 * x;
        P[1] = m1 * y;
    }
    {
        const wt_inertial *L = &j[1].link;
        m2 = (real)L->mass_kg;
        const real cx = (real)L->com_m[0], cy = ca * (real)L->com_m[1] - sa * (real)L->com_m[2];
        const real Izz1 = sa * sa * (real)L->inertia_kg_m2[1] + ca * ca * (real)L->inertia_kg_m2[2] +
                          WT_C(2.0) * sa * ca * (real)L->inertia_kg_m2[5];
        A0 += m2 * (cx * cx + cy * cy) + Izz1;
        P[0] += m2 * cx;
        P[1] += m2 * cy;
    }
    const wt_inertial *b[3];
    const int nb = WT_SFX(cl_last_bodies)(r, flags, b);
    for (int k = 0; k < nb; ++k) {
        const real mk = (real)b[k]->mass_kg;
        const real cx = (real)b[k]->com_m[0];
        const real cy = ca * (real)b[k]->com_m[1] - sa * (real)b[k]->com_m[2];
        const real Izz1 = sa * sa * (real)b[k]->inertia_kg_m2[1] + ca * ca * (real)b[k]->inertia_kg_m2[2] +
                          WT_C(2.0) * sa * ca * (real)b[k]->inertia_kg_m2[5];
        m3 += mk;
        Sx += mk * cx;
        Sy += mk * cy;
        A0 += mk * (cx * cx + cy * cy) + Izz1;
    }
    real *k = m->k;
    k[0] = A0;
    k[1] = m2 + m3;
    k[2] = m3;
    k[3] = Sx;
    k[4] = Sy;
    k[6] = sa;
    k[7] = ca;
    k[8] = P[0];
    k[9] = P[1];
    return WT_OK;
}

static void WT_SFX(cl_eval_rtt)(const MODEL *m, const real q[3], const real qd[3], real M[9], real c[3], real g[3])
{
    const real *k = m->k;
    const real m3 = k[2], Sx = k[3], Sy = k[4], sa = k[6], ca = k[7];
    const real D3 = q[2] + m->d[2]; /* (D2 = q2 + d2 enters no term) */
    /* group 3 at O_3 + c': px² + py² = cx² + (cy − sα D3)² summed:
     * Σ m(cx² + cy²) − 2 sα D3 Sy + m3 sα² D3² */
    const real M11 = k[0] - WT_C(2.0) * sa * D3 * Sy + m3 * sa * sa * D3 * D3 + m->rot[0];
    const real B = WT_C(2.0) * m3 * sa * sa * D3 - WT_C(2.0) * sa * Sy; /* dM11/dq3 */
    if (M) {
        M[0] = M11;
        M[1] = M[3] = WT_C(0.0);
        M[2] = M[6] = -sa * Sx;
        M[4] = k[1] + m->rot[1];
        M[5] = M[7] = ca * m3;
        M[8] = m3 + m->rot[2];
    }
    if (c) {
        const real w1 = qd ? qd[0] : WT_C(0.0), w3 = qd ? qd[2] : WT_C(0.0);
        c[0] = B * w1 * w3;
        c[1] = WT_C(0.0);
        c[2] = WT_C(-0.5) * B * w1 * w1;
    }
    if (g) {
        const real *g0 = m->g0;
        /* the first moment's x, y in frame 1 (its z does not enter: gravity's
         * moment about the column and the slides' weights do not need it) */
        const real P0 = k[8] + Sx, P1 = k[9] + Sy - m3 * sa * D3;
        real s1, c1;
        WT_SINCOS(q[0] + m->th[0], &s1, &c1);
        /* V = −g0ᵀ Rz(φ1) P;  G1 = −g0ᵀ Rz(φ1) (ẑ × P);  G2 = −(m2+m3) g0z;  G3 = −m3 g0ᵀ Rz(φ1) z2 */
        const real zx = -P1, zy = P0; /* ẑ × P */
        g[0] = -(g0[0] * (c1 * zx - s1 * zy) + g0[1] * (s1 * zx + c1 * zy));
        g[1] = -k[1] * g0[2];
        /* z2 = (0, −sα, cα) in frame 1 */
        g[2] = -m3 * (g0[0] * (s1 * sa) + g0[1] * (-c1 * sa) + g0[2] * ca);
    }
}

/* ------------------------------------------------------------------ PP gantry
 * k: 0 m1 + m2, 1 m2, 2 cα1, 3..5 z1 = Rz(θ1)Rx(α1) ẑ = (sθ sα, −cθ sα, cα) */

static wt_status WT_SFX(cl_init_pp)(MODEL *m, const wt_robot *r, unsigned flags)
{
    if (r->n != 2 || r->j[0].type != WT_JOINT_PRISMATIC || r->j[1].type != WT_JOINT_PRISMATIC) return WT_E_ARG;
    const real m1 = (real)r->j[0].link.mass_kg;
    const wt_inertial *b[3];
    const int nb = WT_SFX(cl_last_bodies)(r, flags, b);
    real m2 = WT_C(0.0);
    for (int k = 0; k < nb; ++k) m2 += (real)b[k]->mass_kg;
    /* joint 1 slides along z0, joint 2 along z1 */
    const real th = (real)r->j[0].theta_offset_rad, al = (real)r->j[0].alpha_rad;
    const real ca = WT_COS(al), sa = WT_SIN(al);
    m->k[0] = m1 + m2;
    m->k[1] = m2;
    m->k[2] = ca;
    m->k[3] = WT_SIN(th) * sa;
    m->k[4] = -WT_COS(th) * sa;
    m->k[5] = ca;
    return WT_OK;
}

static void WT_SFX(cl_eval_pp)(const MODEL *m, real M[4], real c[2], real g[2])
{
    const real *k = m->k;
    if (M) {
        M[0] = k[0] + m->rot[0];
        M[1] = M[2] = k[1] * k[2];
        M[3] = k[1] + m->rot[1];
    }
    if (c) c[0] = c[1] = WT_C(0.0);
    if (g) {
        const real *g0 = m->g0;
        g[0] = -k[0] * g0[2];
        g[1] = -k[1] * (g0[0] * k[3] + g0[1] * k[4] + g0[2] * k[5]);
    }
}

/* ------------------------------------------------------------------ the prepared form */

static wt_status WT_SFX(cl_init_kind)(MODEL *m, const wt_robot *r, unsigned flags, int kind)
{
    if (!m || !r) return WT_E_ARG;
    m->kind = 0;
    if (wt_robot_validate(r, NULL) != WT_OK || (flags & ~(unsigned)WT_DYN_TRUE)) return WT_E_ARG;
    for (int i = 0; i < 16; ++i) m->k[i] = WT_C(0.0);
    wt_status st = WT_E_ARG;
    for (int kk = WT_DYN_CLOSED_RR; kk <= WT_DYN_CLOSED_PP && st != WT_OK; ++kk) {
        if (kind && kk != kind) continue;
        st = kk == WT_DYN_CLOSED_RR ? WT_SFX(cl_init_rr)(m, r, flags)
           : kk == WT_DYN_CLOSED_RTT ? WT_SFX(cl_init_rtt)(m, r, flags)
           : WT_SFX(cl_init_pp)(m, r, flags);
        if (st == WT_OK) m->kind = (uint8_t)kk;
    }
    if (st != WT_OK) return st;
    m->n = r->n;
    WT_SFX(cl_g0)(r, m->g0);
    for (int i = 0; i < 3; ++i) {
        m->rot[i] = i < r->n ? WT_SFX(cl_rotor)(r, i, flags) : WT_C(0.0);
        m->th[i] = i < r->n ? (real)r->j[i].theta_offset_rad : WT_C(0.0);
        m->d[i] = i < r->n ? (real)r->j[i].d_m : WT_C(0.0);
    }
    return WT_OK;
}

wt_status WT_SFX(wt_dyn_closed_init)(MODEL *m, const wt_robot *r, unsigned flags)
{
    return WT_SFX(cl_init_kind)(m, r, flags, 0);
}

wt_status WT_SFX(wt_dyn_closed_eval)(const MODEL *m, const real q[], const real qd[], real M[], real c[], real g[])
{
    if (!m || !q) return WT_E_ARG;
    switch (m->kind) {
    case WT_DYN_CLOSED_RR: WT_SFX(cl_eval_rr)(m, q, qd, M, c, g); return WT_OK;
    case WT_DYN_CLOSED_RTT: WT_SFX(cl_eval_rtt)(m, q, qd, M, c, g); return WT_OK;
    case WT_DYN_CLOSED_PP: WT_SFX(cl_eval_pp)(m, M, c, g); return WT_OK;
    default: return WT_E_ARG;
    }
}

/* The per-kind functions: validate, fold, evaluate. */
static wt_status WT_SFX(cl_once)(const wt_robot *r, unsigned flags, int kind, int n, const real q[],
                                 const real qd[], real M[], real c[], real g[])
{
    MODEL m;
    wt_status st = WT_SFX(cl_check)(r, n, q, qd);
    if (st != WT_OK) return st;
    if ((st = WT_SFX(cl_init_kind)(&m, r, flags, kind)) != WT_OK) return st;
    return WT_SFX(wt_dyn_closed_eval)(&m, q, qd, M, c, g);
}

wt_status WT_SFX(wt_dyn_closed_rr)(const wt_robot *r, unsigned flags, const real q[2], const real qd[2],
                                   real M[4], real c[2], real g[2])
{
    return WT_SFX(cl_once)(r, flags, WT_DYN_CLOSED_RR, 2, q, qd, M, c, g);
}

wt_status WT_SFX(wt_dyn_closed_rtt)(const wt_robot *r, unsigned flags, const real q[3], const real qd[3],
                                    real M[9], real c[3], real g[3])
{
    return WT_SFX(cl_once)(r, flags, WT_DYN_CLOSED_RTT, 3, q, qd, M, c, g);
}

wt_status WT_SFX(wt_dyn_closed_pp)(const wt_robot *r, unsigned flags, const real q[2], const real qd[2],
                                   real M[4], real c[2], real g[2])
{
    return WT_SFX(cl_once)(r, flags, WT_DYN_CLOSED_PP, 2, q, qd, M, c, g);
}
