/* wt_ikx_cfg.c — building the wt_ikx configs (see wt_ikx.h): fit the class's
 * canonical model to the chain's forward kinematics, verify it, and convert
 * to fixed point. Init time, float (soft-float on the M3). */
#include "wt_ikx.h"
#include "wt_linalg.h"

#include <math.h>
#include <stddef.h>

#include "wt_kin.h"

#define PI_F 3.14159265358979f
#define TWO_PI_F 6.28318530717959f

/* Sample configurations for the structural check, as fractions of each
 * joint's range (and a few beyond it: the fit must hold everywhere). */
static const float sample_frac[][3] = {
    { 0.10f, 0.70f, 0.30f }, { 0.90f, 0.20f, 0.60f }, { 0.50f, 0.50f, 0.95f }, { 0.33f, 0.05f, 0.10f },
    { 0.77f, 0.90f, 0.50f }, { 0.00f, 1.00f, 0.00f }, { 1.00f, 0.00f, 1.00f }, { -0.2f, 1.20f, 0.45f },
};
#define N_SAMPLES ((int)(sizeof sample_frac / sizeof sample_frac[0]))

static float sample_q(const wt_robot *r, int k, int j)
{
    return r->j[j].q_min + sample_frac[k][j] * (r->j[j].q_max - r->j[j].q_min);
}

static wt_status fk3(const wt_robot *r, const float q[], float p[3])
{
    float T[16];
    const wt_status st = wt_fk_f32(r, q, T);
    if (st != WT_OK) return st;
    p[0] = T[3];
    p[1] = T[7];
    p[2] = T[11];
    return WT_OK;
}

static wt_status fk2(const wt_robot *r, const uint8_t rows[2], float q0, float q1, float f[2])
{
    const float q[2] = { q0, q1 };
    float p[3];
    const wt_status st = fk3(r, q, p);
    f[0] = p[rows[0]];
    f[1] = p[rows[1]];
    return st;
}

static float fit_tol(float extent) { return 1e-5f + 1e-6f * extent; }

static int finite_n(const float *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static wt_status common_checks(const wt_robot *r, int n, wt_joint_type t0, wt_joint_type t1, wt_joint_type t2)
{
    if (!r) return WT_E_ARG;
    const wt_status st = wt_robot_validate(r, NULL);
    if (st != WT_OK) return st;
    if (r->n != n) return WT_E_ARG;
    const wt_joint_type want[3] = { t0, t1, t2 };
    for (int i = 0; i < n; ++i)
        if (r->j[i].type != want[i]) return WT_E_ARG;
    return WT_OK;
}

/* ---------------------------------------------------------------- rtt */

void wt_ikx_rtt_fk_f32(const wt_ikx_rtt_cfg *c, const float q[3], float p[3])
{
    const float rho = q[2] + c->rho0_m;
    float s, co;
    wt_sincos_f32(q[0], &s, &co);
    const float l[3] = { -rho * s, rho * co, q[1] };
    for (int i = 0; i < 3; ++i)
        p[i] = c->o_m[i] + c->R[3 * i] * l[0] + c->R[3 * i + 1] * l[1] + c->R[3 * i + 2] * l[2];
}

wt_status wt_ikx_rtt_cfg_init(const wt_robot *r, wt_ikx_rtt_cfg *c)
{
    if (!c) return WT_E_ARG;
    wt_status st = common_checks(r, 3, WT_JOINT_REVOLUTE, WT_JOINT_PRISMATIC, WT_JOINT_PRISMATIC);
    if (st != WT_OK) return st;
    if (r->task_dim != 3 || r->task_rows[0] != 0 || r->task_rows[1] != 1 || r->task_rows[2] != 2)
        return WT_E_ARG;
    float p000[3], p010[3], p001[3], pH00[3], pH01[3], pP00[3];
    const float q000[3] = { 0, 0, 0 }, q010[3] = { 0, 1, 0 }, q001[3] = { 0, 0, 1 };
    const float qH00[3] = { PI_F / 2, 0, 0 }, qH01[3] = { PI_F / 2, 0, 1 }, qP00[3] = { PI_F, 0, 0 };
    if ((st = fk3(r, q000, p000)) != WT_OK || (st = fk3(r, q010, p010)) != WT_OK ||
        (st = fk3(r, q001, p001)) != WT_OK || (st = fk3(r, qH00, pH00)) != WT_OK ||
        (st = fk3(r, qH01, pH01)) != WT_OK || (st = fk3(r, qP00, pP00)) != WT_OK)
        return st;
    /* columns of R: x_l = −(radial direction at q1 = π/2), y_l = radial
     * direction at q1 = 0, z_l = the q2 axis; o = the axis point at q2 = 0 */
    for (int i = 0; i < 3; ++i) {
        c->R[3 * i + 0] = -(pH01[i] - pH00[i]);
        c->R[3 * i + 1] = p001[i] - p000[i];
        c->R[3 * i + 2] = p010[i] - p000[i];
        c->o_m[i] = 0.5f * (p000[i] + pP00[i]);
    }
    float rho0 = 0.0f;
    for (int i = 0; i < 3; ++i) rho0 += (p000[i] - c->o_m[i]) * c->R[3 * i + 1];
    c->rho0_m = rho0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            float d = 0.0f;
            for (int k = 0; k < 3; ++k) d += c->R[3 * k + a] * c->R[3 * k + b];
            if (fabsf(d - (a == b ? 1.0f : 0.0f)) > 1e-4f) return WT_E_ARG;
        }
    for (int j = 0; j < 3; ++j) {
        c->q_min[j] = r->j[j].q_min;
        c->q_max[j] = r->j[j].q_max;
    }
    c->tol_m = WT_IKX_DEFAULT_TOL_M;
    c->max_step_rad = WT_IKX_DEFAULT_MAX_STEP_RAD;
    c->sing_m = WT_IKX_DEFAULT_SING_M;
    c->max_iter = WT_IKX_DEFAULT_MAX_ITER;
    for (int k = 0; k < N_SAMPLES; ++k) {
        float q[3], p[3], m[3];
        for (int j = 0; j < 3; ++j) q[j] = sample_q(r, k, j);
        if ((st = fk3(r, q, p)) != WT_OK) return st;
        wt_ikx_rtt_fk_f32(c, q, m);
        const float ext = fabsf(p[0]) + fabsf(p[1]) + fabsf(p[2]);
        for (int i = 0; i < 3; ++i)
            if (!(fabsf(p[i] - m[i]) <= fit_tol(ext))) return WT_E_ARG;
    }
    return WT_OK;
}

/* ---------------------------------------------------------------- rr */

void wt_ikx_rr_fk_f32(const wt_ikx_rr_cfg *c, const float q[2], float f[2])
{
    float s1, c1, s12, c12;
    wt_sincos_f32(q[0], &s1, &c1);
    wt_sincos_f32(q[0] + q[1] + c->a2_rad, &s12, &c12);
    const float l[2] = { c->l1_m * c1 + c->l2_m * c12, c->l1_m * s1 + c->l2_m * s12 };
    f[0] = c->o_m[0] + c->M[0] * l[0] + c->M[1] * l[1];
    f[1] = c->o_m[1] + c->M[2] * l[0] + c->M[3] * l[1];
}

void wt_ikx_pp_fk_f32(const wt_ikx_pp_cfg *c, const float q[2], float f[2])
{
    f[0] = c->o_m[0] + c->A[0] * q[0] + c->A[1] * q[1];
    f[1] = c->o_m[1] + c->A[2] * q[0] + c->A[3] * q[1];
}

static wt_status task_rows2(const wt_robot *r, uint8_t rows[2])
{
    if (r->task_dim != 2 || r->task_rows[0] > 2 || r->task_rows[1] > 2) return WT_E_ARG;
    rows[0] = r->task_rows[0];
    rows[1] = r->task_rows[1];
    return WT_OK;
}

wt_status wt_ikx_rr_cfg_init(const wt_robot *r, wt_ikx_rr_cfg *c)
{
    if (!c) return WT_E_ARG;
    wt_status st = common_checks(r, 2, WT_JOINT_REVOLUTE, WT_JOINT_REVOLUTE, WT_JOINT_REVOLUTE);
    if (st != WT_OK) return st;
    if ((st = task_rows2(r, c->rows)) != WT_OK) return st;
    /* the elbow E(q1) is the midpoint of the TCP at q2 and q2 + π */
    float f00[2], f0P[2], fP0[2], fPP[2], fH0[2], fHP[2];
    if ((st = fk2(r, c->rows, 0, 0, f00)) != WT_OK || (st = fk2(r, c->rows, 0, PI_F, f0P)) != WT_OK ||
        (st = fk2(r, c->rows, PI_F, 0, fP0)) != WT_OK || (st = fk2(r, c->rows, PI_F, PI_F, fPP)) != WT_OK ||
        (st = fk2(r, c->rows, PI_F / 2, 0, fH0)) != WT_OK || (st = fk2(r, c->rows, PI_F / 2, PI_F, fHP)) != WT_OK)
        return st;
    float E0[2], EP[2], EH[2];
    for (int i = 0; i < 2; ++i) {
        E0[i] = 0.5f * (f00[i] + f0P[i]);
        EP[i] = 0.5f * (fP0[i] + fPP[i]);
        EH[i] = 0.5f * (fH0[i] + fHP[i]);
        c->o_m[i] = 0.5f * (E0[i] + EP[i]);
    }
    c->l1_m = hypotf(E0[0] - c->o_m[0], E0[1] - c->o_m[1]);
    c->l2_m = hypotf(f00[0] - E0[0], f00[1] - E0[1]);
    if (!(c->l1_m > 1e-4f) || !(c->l2_m > 1e-4f)) return WT_E_ARG;
    c->M[0] = (E0[0] - c->o_m[0]) / c->l1_m;
    c->M[2] = (E0[1] - c->o_m[1]) / c->l1_m;
    c->M[1] = (EH[0] - c->o_m[0]) / c->l1_m;
    c->M[3] = (EH[1] - c->o_m[1]) / c->l1_m;
    if (fabsf(c->M[0] * c->M[0] + c->M[2] * c->M[2] - 1.0f) > 1e-4f ||
        fabsf(c->M[1] * c->M[1] + c->M[3] * c->M[3] - 1.0f) > 1e-4f ||
        fabsf(c->M[0] * c->M[1] + c->M[2] * c->M[3]) > 1e-4f)
        return WT_E_ARG;
    const float v0 = c->M[0] * (f00[0] - E0[0]) + c->M[2] * (f00[1] - E0[1]);
    const float v1 = c->M[1] * (f00[0] - E0[0]) + c->M[3] * (f00[1] - E0[1]);
    c->a2_rad = atan2f(v1, v0);
    for (int j = 0; j < 2; ++j) {
        c->q_min[j] = r->j[j].q_min;
        c->q_max[j] = r->j[j].q_max;
    }
    c->tol_m = WT_IKX_DEFAULT_TOL_M;
    c->max_step_rad = WT_IKX_DEFAULT_MAX_STEP_RAD;
    c->sing = WT_IKX_DEFAULT_SING;
    c->max_iter = WT_IKX_DEFAULT_MAX_ITER;
    for (int k = 0; k < N_SAMPLES; ++k) {
        const float q[2] = { sample_q(r, k, 0), sample_q(r, k, 1) };
        float f[2], m[2];
        if ((st = fk2(r, c->rows, q[0], q[1], f)) != WT_OK) return st;
        wt_ikx_rr_fk_f32(c, q, m);
        const float ext = fabsf(f[0]) + fabsf(f[1]);
        if (!(fabsf(f[0] - m[0]) <= fit_tol(ext)) || !(fabsf(f[1] - m[1]) <= fit_tol(ext))) return WT_E_ARG;
    }
    return WT_OK;
}

/* ---------------------------------------------------------------- pp */

wt_status wt_ikx_pp_cfg_init(const wt_robot *r, wt_ikx_pp_cfg *c)
{
    if (!c) return WT_E_ARG;
    wt_status st = common_checks(r, 2, WT_JOINT_PRISMATIC, WT_JOINT_PRISMATIC, WT_JOINT_PRISMATIC);
    if (st != WT_OK) return st;
    if ((st = task_rows2(r, c->rows)) != WT_OK) return st;
    float f00[2], f10[2], f01[2];
    if ((st = fk2(r, c->rows, 0, 0, f00)) != WT_OK || (st = fk2(r, c->rows, 1, 0, f10)) != WT_OK ||
        (st = fk2(r, c->rows, 0, 1, f01)) != WT_OK)
        return st;
    for (int i = 0; i < 2; ++i) {
        c->o_m[i] = f00[i];
        c->A[2 * i + 0] = f10[i] - f00[i];
        c->A[2 * i + 1] = f01[i] - f00[i];
    }
    const float det = c->A[0] * c->A[3] - c->A[1] * c->A[2];
    if (!(fabsf(det) > 1e-4f)) return WT_E_SINGULAR;
    c->Ainv[0] = c->A[3] / det;
    c->Ainv[1] = -c->A[1] / det;
    c->Ainv[2] = -c->A[2] / det;
    c->Ainv[3] = c->A[0] / det;
    for (int j = 0; j < 2; ++j) {
        c->q_min[j] = r->j[j].q_min;
        c->q_max[j] = r->j[j].q_max;
    }
    c->tol_m = WT_IKX_DEFAULT_TOL_M;
    c->max_iter = WT_IKX_DEFAULT_MAX_ITER;
    for (int k = 0; k < N_SAMPLES; ++k) {
        const float q[2] = { sample_q(r, k, 0), sample_q(r, k, 1) };
        float f[2];
        if ((st = fk2(r, c->rows, q[0], q[1], f)) != WT_OK) return st;
        const float ext = fabsf(f[0]) + fabsf(f[1]);
        for (int i = 0; i < 2; ++i) {
            const float m = c->o_m[i] + c->A[2 * i] * q[0] + c->A[2 * i + 1] * q[1];
            if (!(fabsf(f[i] - m) <= fit_tol(ext))) return WT_E_ARG;
        }
    }
    return WT_OK;
}

/* ---------------------------------------------------------------- to fixed point */

/* Smallest e >= −20 with 2^e >= 2·extent. */
static wt_status pick_exp(float extent, int *e)
{
    if (!(extent >= 0.0f) || !isfinite(extent)) return WT_E_ARG;
    int k = -20;
    float fs = 9.5367431640625e-07f; /* 2^-20 */
    while (fs < 2.0f * extent) {
        if (++k > 30) return WT_E_RANGE;
        fs *= 2.0f;
    }
    *e = k;
    return WT_OK;
}

static wt_status cvt(float v, int e, q31_t *y) { return wt_q31_from_f32(v, e, y); }

/* Revolute limits into Q31 of π: the full circle is not checked; else they
 * must lie in [−π, π] (π itself maps to INT32_MAX, −π to INT32_MIN). */
static wt_status cvt_limits(float lo, float hi, q31_t *qlo, q31_t *qhi, uint8_t *full)
{
    *full = 0;
    *qlo = INT32_MIN;
    *qhi = INT32_MAX;
    if (hi - lo >= TWO_PI_F - 1e-5f) {
        *full = 1;
        return WT_OK;
    }
    if (lo < -PI_F - 1e-5f || hi > PI_F + 1e-5f) return WT_E_RANGE;
    wt_status st;
    if (lo > -PI_F && (st = wt_q31_from_rad_f32(lo, qlo)) != WT_OK) return st;
    if (hi < PI_F && (st = wt_q31_from_rad_f32(hi, qhi)) != WT_OK) return st;
    return WT_OK;
}

static wt_status cvt_tol(float tol, int e, uint64_t *tol2)
{
    q31_t t;
    const wt_status st = cvt(tol, e, &t);
    if (st != WT_OK) return st;
    if (t < 1) return WT_E_RANGE;
    *tol2 = (uint64_t)((int64_t)t * t);
    return WT_OK;
}

static wt_status cvt_sq(float v, int e, uint64_t *sq)
{
    q31_t t;
    const wt_status st = cvt(v, e, &t);
    if (st != WT_OK) return st;
    *sq = (uint64_t)((int64_t)t * t);
    return WT_OK;
}

static wt_status cvt_step(float step, q31_t *y)
{
    if (!(step > 0.0f) || !(step <= 1.5f)) return WT_E_ARG;
    return wt_q31_from_rad_f32(step, y);
}

static float absmax(const float *v, int n)
{
    float m = 0.0f;
    for (int i = 0; i < n; ++i) m = fmaxf(m, fabsf(v[i]));
    return m;
}

wt_status wt_ikx_rtt_cfg_q31_init(const wt_ikx_rtt_cfg *f, wt_ikx_rtt_cfg_q31 *q)
{
    if (!f || !q) return WT_E_ARG;
    if (!finite_n(f->o_m, 3) || !finite_n(f->R, 9) || !isfinite(f->rho0_m) || !finite_n(f->q_min, 3) ||
        !finite_n(f->q_max, 3) || !(f->tol_m > 0.0f) || !(f->sing_m > 0.0f) || f->max_iter < 1 ||
        f->max_iter > WT_IKX_MAX_ITER)
        return WT_E_ARG;
    const float rlo = f->q_min[2] + f->rho0_m, rhi = f->q_max[2] + f->rho0_m;
    float dlo, dhi; /* range of |ρ| */
    if (rlo >= 0.0f) { dlo = rlo; dhi = rhi; }
    else if (rhi <= 0.0f) { dlo = -rhi; dhi = -rlo; }
    else { dlo = 0.0f; dhi = fmaxf(-rlo, rhi); }
    const float zmax = fmaxf(fabsf(f->q_min[1]), fabsf(f->q_max[1]));
    float ext = absmax(f->o_m, 3) + sqrtf(dhi * dhi + zmax * zmax);
    ext = fmaxf(ext, fmaxf(zmax, fmaxf(fabsf(f->q_min[2]), fabsf(f->q_max[2]))));
    ext = fmaxf(ext, fabsf(f->rho0_m));
    wt_status st = pick_exp(ext, &q->pos_exp);
    if (st != WT_OK) return st;
    const int e = q->pos_exp;
    for (int i = 0; i < 3; ++i)
        if ((st = cvt(f->o_m[i], e, &q->o[i])) != WT_OK) return st;
    for (int i = 0; i < 9; ++i)
        if ((st = cvt(f->R[i], 2, &q->R[i])) != WT_OK) return st;
    if ((st = cvt(f->rho0_m, e, &q->rho0)) != WT_OK) return st;
    if ((st = cvt_limits(f->q_min[0], f->q_max[0], &q->q_min[0], &q->q_max[0], &q->q1_full_turn)) != WT_OK)
        return st;
    for (int j = 1; j < 3; ++j)
        if ((st = cvt(f->q_min[j], e, &q->q_min[j])) != WT_OK || (st = cvt(f->q_max[j], e, &q->q_max[j])) != WT_OK)
            return st;
    if ((st = cvt_tol(f->tol_m, e, &q->tol2)) != WT_OK) return st;
    if ((st = cvt_sq(dlo, e, &q->r2_lo)) != WT_OK || (st = cvt_sq(dhi, e, &q->r2_hi)) != WT_OK) return st;
    if ((st = cvt_step(f->max_step_rad, &q->max_step)) != WT_OK) return st;
    if ((st = cvt(f->sing_m, e, &q->sing)) != WT_OK) return st;
    if (q->sing < 1) return WT_E_RANGE;
    q->max_iter = f->max_iter;
    return WT_OK;
}

wt_status wt_ikx_rr_cfg_q31_init(const wt_ikx_rr_cfg *f, wt_ikx_rr_cfg_q31 *q)
{
    if (!f || !q) return WT_E_ARG;
    if (!finite_n(f->o_m, 2) || !finite_n(f->M, 4) || !(f->l1_m > 0.0f) || !(f->l2_m > 0.0f) ||
        !isfinite(f->l1_m) || !isfinite(f->l2_m) || !isfinite(f->a2_rad) || !finite_n(f->q_min, 2) ||
        !finite_n(f->q_max, 2) || !(f->tol_m > 0.0f) || !(f->sing > 0.0f) || !(f->sing < 1.0f) ||
        f->max_iter < 1 || f->max_iter > WT_IKX_MAX_ITER)
        return WT_E_ARG;
    const float ext = absmax(f->o_m, 2) + f->l1_m + f->l2_m;
    wt_status st = pick_exp(ext, &q->pos_exp);
    if (st != WT_OK) return st;
    const int e = q->pos_exp;
    q->rows[0] = f->rows[0];
    q->rows[1] = f->rows[1];
    for (int i = 0; i < 2; ++i)
        if ((st = cvt(f->o_m[i], e, &q->o[i])) != WT_OK) return st;
    for (int i = 0; i < 4; ++i)
        if ((st = cvt(f->M[i], 2, &q->M[i])) != WT_OK) return st;
    if ((st = cvt(f->l1_m, e, &q->l1)) != WT_OK || (st = cvt(f->l2_m, e, &q->l2)) != WT_OK) return st;
    if ((st = wt_q31_from_rad_f32(f->a2_rad, &q->a2)) != WT_OK) return st;
    for (int j = 0; j < 2; ++j)
        if ((st = cvt_limits(f->q_min[j], f->q_max[j], &q->q_min[j], &q->q_max[j], &q->full_turn[j])) != WT_OK)
            return st;
    if ((st = cvt_tol(f->tol_m, e, &q->tol2)) != WT_OK) return st;
    if ((st = cvt_sq(fabsf(f->l1_m - f->l2_m), e, &q->r2_lo)) != WT_OK ||
        (st = cvt_sq(f->l1_m + f->l2_m, e, &q->r2_hi)) != WT_OK)
        return st;
    if ((st = cvt_step(f->max_step_rad, &q->max_step)) != WT_OK) return st;
    if ((st = cvt(f->sing, 0, &q->sing)) != WT_OK) return st;
    if (q->sing < 1) return WT_E_RANGE;
    q->max_iter = f->max_iter;
    return WT_OK;
}

wt_status wt_ikx_pp_cfg_q31_init(const wt_ikx_pp_cfg *f, wt_ikx_pp_cfg_q31 *q)
{
    if (!f || !q) return WT_E_ARG;
    if (!finite_n(f->o_m, 2) || !finite_n(f->A, 4) || !finite_n(f->Ainv, 4) || !finite_n(f->q_min, 2) ||
        !finite_n(f->q_max, 2) || !(f->tol_m > 0.0f) || f->max_iter < 1 || f->max_iter > WT_IKX_MAX_ITER)
        return WT_E_ARG;
    float reach = 0.0f;
    for (int i = 0; i < 2; ++i) {
        float s = 0.0f;
        for (int j = 0; j < 2; ++j) s += fabsf(f->A[2 * i + j]) * fmaxf(fabsf(f->q_min[j]), fabsf(f->q_max[j]));
        reach = fmaxf(reach, s);
    }
    float ext = absmax(f->o_m, 2) + reach;
    ext = fmaxf(ext, fmaxf(absmax(f->q_min, 2), absmax(f->q_max, 2)));
    wt_status st = pick_exp(ext, &q->pos_exp);
    if (st != WT_OK) return st;
    const int e = q->pos_exp;
    q->rows[0] = f->rows[0];
    q->rows[1] = f->rows[1];
    for (int i = 0; i < 2; ++i)
        if ((st = cvt(f->o_m[i], e, &q->o[i])) != WT_OK) return st;
    for (int i = 0; i < 4; ++i)
        if ((st = cvt(f->A[i], 2, &q->A[i])) != WT_OK || (st = cvt(f->Ainv[i], 2, &q->Ainv[i])) != WT_OK)
            return st;
    for (int j = 0; j < 2; ++j)
        if ((st = cvt(f->q_min[j], e, &q->q_min[j])) != WT_OK || (st = cvt(f->q_max[j], e, &q->q_max[j])) != WT_OK)
            return st;
    if ((st = cvt_tol(f->tol_m, e, &q->tol2)) != WT_OK) return st;
    q->max_iter = f->max_iter;
    return WT_OK;
}
