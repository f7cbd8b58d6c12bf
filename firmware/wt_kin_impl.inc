/* wt_kin_impl.inc — template body of wt_kin.h (see wt_real_f32.h). */
#include "wt_kin.h"
#include "wt_linalg.h"

typedef WT_REAL real;

static wt_status WT_SFX(check)(const wt_robot *r, const real q[])
{
    if (!r || !q || r->n < 1 || r->n > WT_MAX_JOINTS) return WT_E_ARG;
    for (int i = 0; i < r->n; ++i)
        if (!WT_ISFINITE(q[i])) return WT_E_NONFINITE;
    return WT_OK;
}

static void WT_SFX(widen)(const float in[16], real out[16])
{
    for (int i = 0; i < 16; ++i) out[i] = (real)in[i];
}

/* C = A·B for rigid transforms (last rows 0 0 0 1): 36 multiplies instead
 * of the general product's 64. C may not alias. */
static void WT_SFX(rigid_mul)(const real A[16], const real B[16], real C[16])
{
    for (int r = 0; r < 3; ++r) {
        const real a0 = A[4 * r], a1 = A[4 * r + 1], a2 = A[4 * r + 2];
        for (int c = 0; c < 3; ++c) C[4 * r + c] = a0 * B[c] + a1 * B[4 + c] + a2 * B[8 + c];
        C[4 * r + 3] = a0 * B[3] + a1 * B[7] + a2 * B[11] + A[4 * r + 3];
    }
    C[12] = WT_C(0.0); C[13] = WT_C(0.0); C[14] = WT_C(0.0); C[15] = WT_C(1.0);
}

static void WT_SFX(dh)(const wt_joint *jt, real qi, real A[16])
{
    real theta = (real)jt->theta_offset_rad, d = (real)jt->d_m;
    if (jt->type == WT_JOINT_REVOLUTE) theta += qi; else d += qi;
    const real ct = WT_COS(theta), st = WT_SIN(theta);
    const real alpha = (real)jt->alpha_rad, a = (real)jt->a_m;
    /* α = 0 is common (and exact): no trigonometry for it */
    const int no_twist = !(WT_FABS(alpha) > WT_C(0.0));
    const real ca = no_twist ? WT_C(1.0) : WT_COS(alpha), sa = no_twist ? WT_C(0.0) : WT_SIN(alpha);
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

wt_status WT_SFX(wt_fk_frames)(const wt_robot *r, const real q[], real F[][16])
{
    const wt_status st = WT_SFX(check)(r, q);
    if (st != WT_OK) return st;
    if (!F) return WT_E_ARG;
    real A[16], tool[16];
    WT_SFX(widen)(r->base, F[0]);
    for (int i = 0; i < r->n; ++i) {
        WT_SFX(dh)(&r->j[i], q[i], A);
        WT_SFX(rigid_mul)(F[i], A, F[i + 1]);
    }
    WT_SFX(widen)(r->tool, tool);
    WT_SFX(rigid_mul)(F[r->n], tool, F[r->n + 1]);
    return WT_OK;
}

wt_status WT_SFX(wt_fk)(const wt_robot *r, const real q[], real T[16])
{
    real F[WT_MAX_JOINTS + 2][16];
    if (!T) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_fk_frames)(r, q, F);
    if (st != WT_OK) return st;
    for (int i = 0; i < 16; ++i) T[i] = F[r->n + 1][i];
    return WT_OK;
}

wt_status WT_SFX(wt_jacobian)(const wt_robot *r, const real q[], real J[], real T[16])
{
    real F[WT_MAX_JOINTS + 2][16];
    if (!J) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_fk_frames)(r, q, F);
    if (st != WT_OK) return st;
    const int n = r->n;
    const real *Tt = F[n + 1];
    const real p[3] = { Tt[3], Tt[7], Tt[11] };
    for (int j = 0; j < n; ++j) {
        const real *P = F[j];
        const real z[3] = { P[2], P[6], P[10] };
        if (r->j[j].type == WT_JOINT_REVOLUTE) {
            const real d[3] = { p[0] - P[3], p[1] - P[7], p[2] - P[11] };
            real v[3];
            WT_SFX(wt_cross3)(z, d, v);
            for (int k = 0; k < 3; ++k) { J[k * n + j] = v[k]; J[(k + 3) * n + j] = z[k]; }
        } else {
            for (int k = 0; k < 3; ++k) { J[k * n + j] = z[k]; J[(k + 3) * n + j] = WT_C(0.0); }
        }
    }
    if (T)
        for (int i = 0; i < 16; ++i) T[i] = Tt[i];
    return WT_OK;
}

wt_status WT_SFX(wt_fk_dq)(const wt_robot *r, const real q[], real dT[][16], real T[16])
{
    real F[WT_MAX_JOINTS + 2][16];
    if (!dT) return WT_E_ARG;
    const wt_status st = WT_SFX(wt_fk_frames)(r, q, F);
    if (st != WT_OK) return st;
    const int n = r->n;
    const real *Tt = F[n + 1];
    for (int j = 0; j < n; ++j) {
        /* G = P Q P⁻¹ is the world-frame twist generator of joint j:
         * revolute: [[z]x, −[z]x o; 0], prismatic: [0, z; 0]. dT = G · T. */
        const real *P = F[j];
        const real z[3] = { P[2], P[6], P[10] };
        const real o[3] = { P[3], P[7], P[11] };
        real G[16] = { WT_C(0.0) };
        if (r->j[j].type == WT_JOINT_REVOLUTE) {
            G[1] = -z[2]; G[2] = z[1];
            G[4] = z[2];  G[6] = -z[0];
            G[8] = -z[1]; G[9] = z[0];
            /* −[z]x o = o × z */
            G[3] = o[1] * z[2] - o[2] * z[1];
            G[7] = o[2] * z[0] - o[0] * z[2];
            G[11] = o[0] * z[1] - o[1] * z[0];
        } else {
            G[3] = z[0]; G[7] = z[1]; G[11] = z[2];
        }
        WT_SFX(wt_tf_mul)(G, Tt, dT[j]);
    }
    if (T)
        for (int i = 0; i < 16; ++i) T[i] = Tt[i];
    return WT_OK;
}
