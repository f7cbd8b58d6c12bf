/* wt_kin_impl.inc — template body of wt_kin.h (see wt_real_f32.h). */
#include "wt_kin.h"
#include "wt_linalg.h"

typedef WT_REAL real;
typedef WT_SFX(wt_kin_model) kmodel_t;

#include "wt_kin_step.inc"
#include "wt_template.h"

#define WT_KIN_MAGIC 0x4B494E31u /* "KIN1" */

static wt_status WT_SFX(check)(const wt_robot *r, const real q[])
{
    if (!r || !q || r->n < 1 || r->n > WT_MAX_JOINTS) return WT_E_ARG;
    for (int i = 0; i < r->n; ++i)
        if (!WT_ISFINITE(q[i])) return WT_E_NONFINITE;
    return WT_OK;
}

static wt_status WT_SFX(mcheck)(const kmodel_t *m, const real q[])
{
    if (!m || !q || m->magic != WT_KIN_MAGIC || m->n < 1 || m->n > WT_MAX_JOINTS) return WT_E_ARG;
    for (int i = 0; i < m->n; ++i)
        if (!WT_ISFINITE(q[i])) return WT_E_NONFINITE;
    return WT_OK;
}

static int WT_SFX(is_identity)(const float T[16])
{
    for (int i = 0; i < 12; ++i) {
        const float v = (i % 5 == 0) ? 1.0f : 0.0f; /* exactly: a flag, not a tolerance */
        if (T[i] < v || T[i] > v) return 0;
    }
    return 1;
}

wt_status WT_SFX(wt_kin_model_init)(kmodel_t *m, const wt_robot *r)
{
    if (!m || !r || r->n < 1 || r->n > WT_MAX_JOINTS) return WT_E_ARG;
    m->magic = 0u;
    m->n = r->n;
    for (int i = 0; i < WT_MAX_JOINTS; ++i) {
        m->prismatic[i] = 0;
        m->twist[i] = 0;
        m->a[i] = m->d0[i] = m->th0[i] = m->sa[i] = WT_C(0.0);
        m->ca[i] = WT_C(1.0);
    }
    for (int i = 0; i < r->n; ++i) {
        const wt_joint *j = &r->j[i];
        m->prismatic[i] = j->type == WT_JOINT_PRISMATIC ? 1u : 0u;
        m->a[i] = (real)j->a_m;
        m->d0[i] = (real)j->d_m;
        m->th0[i] = (real)j->theta_offset_rad;
        /* α = 0 is common (and exact): no rotation for it */
        m->twist[i] = WT_FABS((real)j->alpha_rad) > WT_C(0.0) ? 1u : 0u;
        if (m->twist[i]) WT_SINCOS((real)j->alpha_rad, &m->sa[i], &m->ca[i]);
    }
    for (int rr = 0; rr < 3; ++rr) {
        for (int c = 0; c < 3; ++c) {
            m->Rb[3 * rr + c] = (real)r->base[4 * rr + c];
            m->Rt[3 * rr + c] = (real)r->tool[4 * rr + c];
        }
        m->pb[rr] = (real)r->base[4 * rr + 3];
        m->pt[rr] = (real)r->tool[4 * rr + 3];
    }
    m->base_id = (uint8_t)WT_SFX(is_identity)(r->base);
    m->tool_id = (uint8_t)WT_SFX(is_identity)(r->tool);
    m->magic = WT_KIN_MAGIC;
    return WT_OK;
}

/* Frames 0..n (rotation, origin), q checked by the caller. */
WT_LA_CORE void WT_SFX(frames_core)(const kmodel_t *m, int n, const real q[], real R[][9], real o[][3])
{
    for (int k = 0; k < 9; ++k) R[0][k] = m->Rb[k];
    for (int k = 0; k < 3; ++k) o[0][k] = m->pb[k];
    for (int i = 0; i < n; ++i) {
        real th = m->th0[i], d = m->d0[i];
        if (m->prismatic[i]) d += q[i]; else th += q[i];
        if (m->prismatic[i] && !(WT_FABS(th) > WT_C(0.0))) { /* θ = 0 exactly: no trigonometry, no Rot_z */
            WT_SFX(kin_step_slide)(R[i], o[i], m->twist[i], m->ca[i], m->sa[i], m->a[i], d, R[i + 1], o[i + 1]);
            continue;
        }
        real st, ct;
        WT_SINCOS(th, &st, &ct);
        WT_SFX(kin_step)(R[i], o[i], ct, st, m->twist[i], m->ca[i], m->sa[i], m->a[i], d, R[i + 1], o[i + 1]);
    }
}

static void WT_SFX(frames)(const kmodel_t *m, const real q[], real R[][9], real o[][3])
{
    WT_LA_BY_SIZE(m->n, WT_SFX(frames_core)(m, 2, q, R, o), WT_SFX(frames_core)(m, 3, q, R, o),
                  WT_SFX(frames_core)(m, 6, q, R, o), WT_SFX(frames_core)(m, m->n, q, R, o));
}

/* The TCP pose from the flange frame. */
static void WT_SFX(tcp)(const kmodel_t *m, const real Rn[9], const real on[3], real T[16])
{
    if (m->tool_id) {
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) T[4 * r + c] = Rn[3 * r + c];
            T[4 * r + 3] = on[r];
        }
    } else {
        for (int r = 0; r < 3; ++r) {
            const real x = Rn[3 * r], y = Rn[3 * r + 1], z = Rn[3 * r + 2];
            for (int c = 0; c < 3; ++c) T[4 * r + c] = x * m->Rt[c] + y * m->Rt[3 + c] + z * m->Rt[6 + c];
            T[4 * r + 3] = on[r] + x * m->pt[0] + y * m->pt[1] + z * m->pt[2];
        }
    }
    T[12] = T[13] = T[14] = WT_C(0.0);
    T[15] = WT_C(1.0);
}

wt_status WT_SFX(wt_kin_frames)(const kmodel_t *m, const real q[], real R[][9], real o[][3], real T[16])
{
    const wt_status st = WT_SFX(mcheck)(m, q);
    if (st != WT_OK) return st;
    if (!R || !o) return WT_E_ARG;
    WT_SFX(frames)(m, q, R, o);
    if (T) WT_SFX(tcp)(m, R[m->n], o[m->n], T);
    return WT_OK;
}

wt_status WT_SFX(wt_kin_fk)(const kmodel_t *m, const real q[], real T[16])
{
    real R[WT_MAX_JOINTS + 1][9], o[WT_MAX_JOINTS + 1][3];
    if (!T) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_kin_frames)(m, q, R, o, T);
    return st;
}

WT_LA_CORE void WT_SFX(jac_core)(const kmodel_t *m, int n, const real R[][9], const real o[][3], const real p[3],
                                  real J[])
{
    for (int j = 0; j < n; ++j) {
        const real z0 = R[j][2], z1 = R[j][5], z2 = R[j][8];
        if (!m->prismatic[j]) {
            const real d0 = p[0] - o[j][0], d1 = p[1] - o[j][1], d2 = p[2] - o[j][2];
            J[0 * n + j] = z1 * d2 - z2 * d1;
            J[1 * n + j] = z2 * d0 - z0 * d2;
            J[2 * n + j] = z0 * d1 - z1 * d0;
            J[3 * n + j] = z0;
            J[4 * n + j] = z1;
            J[5 * n + j] = z2;
        } else {
            J[0 * n + j] = z0;
            J[1 * n + j] = z1;
            J[2 * n + j] = z2;
            J[3 * n + j] = J[4 * n + j] = J[5 * n + j] = WT_C(0.0);
        }
    }
}

void WT_SFX(wt_kin_jacobian_from_frames)(const kmodel_t *m, const real R[][9], const real o[][3], const real p[3],
                                         real J[])
{
    WT_LA_BY_SIZE(m->n, WT_SFX(jac_core)(m, 2, R, o, p, J), WT_SFX(jac_core)(m, 3, R, o, p, J),
                  WT_SFX(jac_core)(m, 6, R, o, p, J), WT_SFX(jac_core)(m, m->n, R, o, p, J));
}

static inline void WT_SFX(kcross)(const real a[3], const real b[3], real c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

WT_LA_CORE void WT_SFX(jdot_core)(const kmodel_t *m, int n, const real R[][9], const real o[][3], const real p[3],
                                   const real qd[], real jdqd[6])
{
    /* ω_i, v_i: angular velocity of frame i and velocity of its origin
     * (world); joint i turns/slides about z_i through o_i. ż_i = ω_i × z_i;
     * revolute column (z × (p − o); z): its rate is
     * (ż × (p − o) + z × (ṗ − v_i); ż); prismatic (z; 0): (ż; 0). */
    real w[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) }, v[3] = { WT_C(0.0), WT_C(0.0), WT_C(0.0) };
    real wi[WT_MAX_JOINTS][3], vi[WT_MAX_JOINTS][3];
    for (int i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) {
            wi[i][c] = w[c];
            vi[i][c] = v[c];
        }
        const real z[3] = { R[i][2], R[i][5], R[i][8] };
        if (!m->prismatic[i])
            for (int c = 0; c < 3; ++c) w[c] += z[c] * qd[i];
        else
            for (int c = 0; c < 3; ++c) v[c] += z[c] * qd[i];
        /* the next origin is fixed in link i: v += ω_{i+1} × (o_{i+1} − o_i) */
        const real d[3] = { o[i + 1][0] - o[i][0], o[i + 1][1] - o[i][1], o[i + 1][2] - o[i][2] };
        real t[3];
        WT_SFX(kcross)(w, d, t);
        for (int c = 0; c < 3; ++c) v[c] += t[c];
    }
    /* the TCP's velocity */
    real pd[3], t[3];
    {
        const real d[3] = { p[0] - o[n][0], p[1] - o[n][1], p[2] - o[n][2] };
        WT_SFX(kcross)(w, d, t);
        for (int c = 0; c < 3; ++c) pd[c] = v[c] + t[c];
    }
    for (int c = 0; c < 6; ++c) jdqd[c] = WT_C(0.0);
    for (int i = 0; i < n; ++i) {
        const real z[3] = { R[i][2], R[i][5], R[i][8] };
        real zd[3];
        WT_SFX(kcross)(wi[i], z, zd);
        const real q = qd[i];
        if (!m->prismatic[i]) {
            const real d[3] = { p[0] - o[i][0], p[1] - o[i][1], p[2] - o[i][2] };
            const real e[3] = { pd[0] - vi[i][0], pd[1] - vi[i][1], pd[2] - vi[i][2] };
            real a[3], b[3];
            WT_SFX(kcross)(zd, d, a);
            WT_SFX(kcross)(z, e, b);
            for (int c = 0; c < 3; ++c) {
                jdqd[c] += q * (a[c] + b[c]);
                jdqd[3 + c] += q * zd[c];
            }
        } else {
            for (int c = 0; c < 3; ++c) jdqd[c] += q * zd[c];
        }
    }
}

void WT_SFX(wt_kin_jdot_qdot_from_frames)(const kmodel_t *m, const real R[][9], const real o[][3], const real p[3],
                                          const real qd[], real jdqd[6])
{
    WT_LA_BY_SIZE(m->n, WT_SFX(jdot_core)(m, 2, R, o, p, qd, jdqd), WT_SFX(jdot_core)(m, 3, R, o, p, qd, jdqd),
                  WT_SFX(jdot_core)(m, 6, R, o, p, qd, jdqd), WT_SFX(jdot_core)(m, m->n, R, o, p, qd, jdqd));
}

wt_status WT_SFX(wt_kin_jacobian)(const kmodel_t *m, const real q[], real J[], real T[16])
{
    real R[WT_MAX_JOINTS + 1][9], o[WT_MAX_JOINTS + 1][3], Tt[16];
    if (!J) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_kin_frames)(m, q, R, o, Tt);
    if (st != WT_OK) return st;
    const real p[3] = { Tt[3], Tt[7], Tt[11] };
    WT_SFX(wt_kin_jacobian_from_frames)(m, R, o, p, J);
    if (T)
        for (int i = 0; i < 16; ++i) T[i] = Tt[i];
    return WT_OK;
}

/* ---------------------------------------------------------------- the robot API */

static void WT_SFX(dh)(const wt_joint *jt, real qi, real A[16])
{
    real theta = (real)jt->theta_offset_rad, d = (real)jt->d_m;
    if (jt->type == WT_JOINT_REVOLUTE) theta += qi; else d += qi;
    real ct, st;
    WT_SINCOS(theta, &st, &ct);
    const real alpha = (real)jt->alpha_rad, a = (real)jt->a_m;
    real ca = WT_C(1.0), sa = WT_C(0.0);
    if (WT_FABS(alpha) > WT_C(0.0)) WT_SINCOS(alpha, &sa, &ca);
    A[0] = ct; A[1] = -st * ca; A[2] = st * sa;  A[3] = a * ct;
    A[4] = st; A[5] = ct * ca;  A[6] = -ct * sa; A[7] = a * st;
    A[8] = WT_C(0.0); A[9] = sa; A[10] = ca;     A[11] = d;
    A[12] = WT_C(0.0); A[13] = WT_C(0.0); A[14] = WT_C(0.0); A[15] = WT_C(1.0);
}

wt_status WT_SFX(wt_dh_link)(const wt_robot *r, int i, real qi, real A[16])
{
    if (!r || !A || i < 0 || i >= r->n || r->n > WT_MAX_JOINTS) return WT_E_ARG;
    if (!WT_ISFINITE(qi)) return WT_E_NONFINITE;
    WT_SFX(dh)(&r->j[i], qi, A);
    return WT_OK;
}

static void WT_SFX(to_tf)(const real R[9], const real o[3], real T[16])
{
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) T[4 * r + c] = R[3 * r + c];
        T[4 * r + 3] = o[r];
    }
    T[12] = T[13] = T[14] = WT_C(0.0);
    T[15] = WT_C(1.0);
}

wt_status WT_SFX(wt_fk_frames)(const wt_robot *r, const real q[], real F[][16])
{
    const wt_status st = WT_SFX(check)(r, q);
    if (st != WT_OK) return st;
    if (!F) return WT_E_ARG;
    kmodel_t m;
    WT_SFX(wt_kin_model_init)(&m, r);
    real R[WT_MAX_JOINTS + 1][9], o[WT_MAX_JOINTS + 1][3];
    WT_SFX(frames)(&m, q, R, o);
    for (int k = 0; k <= r->n; ++k) WT_SFX(to_tf)(R[k], o[k], F[k]);
    WT_SFX(tcp)(&m, R[r->n], o[r->n], F[r->n + 1]);
    return WT_OK;
}

wt_status WT_SFX(wt_fk)(const wt_robot *r, const real q[], real T[16])
{
    const wt_status st = WT_SFX(check)(r, q);
    if (st != WT_OK) return st;
    if (!T) return WT_E_ARG;
    kmodel_t m;
    WT_SFX(wt_kin_model_init)(&m, r);
    return WT_SFX(wt_kin_fk)(&m, q, T);
}

wt_status WT_SFX(wt_jacobian)(const wt_robot *r, const real q[], real J[], real T[16])
{
    const wt_status st = WT_SFX(check)(r, q);
    if (st != WT_OK) return st;
    if (!J) return WT_E_ARG;
    kmodel_t m;
    WT_SFX(wt_kin_model_init)(&m, r);
    return WT_SFX(wt_kin_jacobian)(&m, q, J, T);
}

wt_status WT_SFX(wt_fk_dq)(const wt_robot *r, const real q[], real dT[][16], real T[16])
{
    const wt_status st = WT_SFX(check)(r, q);
    if (st != WT_OK) return st;
    if (!dT) return WT_E_ARG;
    kmodel_t m;
    WT_SFX(wt_kin_model_init)(&m, r);
    real R[WT_MAX_JOINTS + 1][9], o[WT_MAX_JOINTS + 1][3], Tt[16];
    WT_SFX(frames)(&m, q, R, o);
    WT_SFX(tcp)(&m, R[r->n], o[r->n], Tt);
    const int n = r->n;
    for (int j = 0; j < n; ++j) {
        /* G = P Q P⁻¹ is the world-frame twist generator of joint j:
         * revolute: [[z]x, −[z]x o; 0], prismatic: [0, z; 0]. dT = G · T. */
        const real z[3] = { R[j][2], R[j][5], R[j][8] };
        const real *oj = o[j];
        real G[16] = { WT_C(0.0) };
        if (r->j[j].type == WT_JOINT_REVOLUTE) {
            G[1] = -z[2]; G[2] = z[1];
            G[4] = z[2];  G[6] = -z[0];
            G[8] = -z[1]; G[9] = z[0];
            /* −[z]x o = o × z */
            G[3] = oj[1] * z[2] - oj[2] * z[1];
            G[7] = oj[2] * z[0] - oj[0] * z[2];
            G[11] = oj[0] * z[1] - oj[1] * z[0];
        } else {
            G[3] = z[0]; G[7] = z[1]; G[11] = z[2];
        }
        WT_SFX(wt_tf_mul)(G, Tt, dT[j]);
    }
    if (T)
        for (int i = 0; i < 16; ++i) T[i] = Tt[i];
    return WT_OK;
}
