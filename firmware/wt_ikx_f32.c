/* wt_ikx_f32.c — the float Newton kernels of wt_ikx.h (the reference twin of
 * wt_ikx_q31.c: same steps, same order, same statuses). */
#include "wt_ikx.h"

#include <math.h>
#include <stddef.h>

#include "wt_linalg.h" /* wt_sincos_f32: no libm in the per-cycle path */

#define PI_F 3.14159265358979f
#define TWO_PI_F 6.28318530717959f
/* Inputs beyond this (m) are rejected: keeps every square far from FLT_MAX. */
#define BIG_M 1e6f

static float wrap_pi(float a)
{
    if (!(a >= -3.0f * PI_F && a < 3.0f * PI_F)) a = remainderf(a, TWO_PI_F); /* far: the library, [−π, π] */
    if (a >= PI_F) a -= TWO_PI_F;
    else if (a < -PI_F) a += TWO_PI_F;
    return a;
}

static float clampf(float v, float m) { return v > m ? m : (v < -m ? -m : v); }

static int small_finite(const float *v, int n, wt_status *st)
{
    for (int i = 0; i < n; ++i) {
        if (!isfinite(v[i])) { *st = WT_E_NONFINITE; return 0; }
        if (fabsf(v[i]) > BIG_M) { *st = WT_E_ARG; return 0; }
    }
    return 1;
}

static int in_limits(float v, float lo, float hi, int revolute)
{
    if (revolute && hi - lo >= TWO_PI_F - 1e-5f) return 1;
    return v >= lo && v <= hi;
}

static int iter_ok(int max_iter) { return max_iter >= 1 && max_iter <= WT_IKX_MAX_ITER; }

wt_status wt_ikx_rtt_f32(const wt_ikx_rtt_cfg *c, const float target[3], float q[3], int *iters)
{
    return wt_ikx_rtt_solve_f32(c, target, q, iters, NULL);
}

wt_status wt_ikx_rtt_solve_f32(const wt_ikx_rtt_cfg *c, const float target[3], float q[3], int *iters, float err[3])
{
    if (iters) *iters = 0;
    if (!c || !target || !q || !iter_ok(c->max_iter) || !(c->tol_m > 0.0f) || !(c->sing_m > 0.0f) ||
        !(c->max_step_rad > 0.0f))
        return WT_E_ARG;
    wt_status st = WT_OK;
    if (!small_finite(target, 3, &st) || !isfinite(q[0]) || !small_finite(&q[1], 2, &st))
        return st != WT_OK ? st : WT_E_NONFINITE;
    float L[3];
    {
        const float d[3] = { target[0] - c->o_m[0], target[1] - c->o_m[1], target[2] - c->o_m[2] };
        for (int i = 0; i < 3; ++i) L[i] = c->R[i] * d[0] + c->R[3 + i] * d[1] + c->R[6 + i] * d[2];
    }
    /* reachable: q2 = z within limits, |ρ| attainable */
    const float rlo = c->q_min[2] + c->rho0_m, rhi = c->q_max[2] + c->rho0_m;
    float dlo, dhi;
    if (rlo >= 0.0f) { dlo = rlo; dhi = rhi; }
    else if (rhi <= 0.0f) { dlo = -rhi; dhi = -rlo; }
    else { dlo = 0.0f; dhi = -rlo > rhi ? -rlo : rhi; }
    const float r2 = L[0] * L[0] + L[1] * L[1];
    if (L[2] < c->q_min[1] || L[2] > c->q_max[1] || r2 < dlo * dlo || r2 > dhi * dhi) return WT_E_UNREACHABLE;
    float q1 = wrap_pi(q[0]), q2 = q[1], q3 = q[2];
    const float tol2 = c->tol_m * c->tol_m;
    for (int it = 0; it <= c->max_iter; ++it) {
        float s, co;
        wt_sincos_f32_inline(q1, &s, &co);
        const float rho = q3 + c->rho0_m;
        const float ex = L[0] + rho * s, ey = L[1] - rho * co, ez = L[2] - q2;
        q[0] = q1;
        q[1] = q2;
        q[2] = q3;
        if (iters) *iters = it;
        const int done = ex * ex + ey * ey + ez * ez <= tol2;
        if ((done || it == c->max_iter) && err) /* the residual in the world: R·(local residual) */
            for (int i = 0; i < 3; ++i) err[i] = c->R[3 * i] * ex + c->R[3 * i + 1] * ey + c->R[3 * i + 2] * ez;
        if (done) {
            for (int j = 0; j < 3; ++j)
                if (!in_limits(q[j], c->q_min[j], c->q_max[j], j == 0)) return WT_E_LIMIT;
            return WT_OK;
        }
        if (it == c->max_iter) break;
        if (!(fabsf(rho) >= c->sing_m)) return WT_E_SINGULAR;
        const float dq3 = -s * ex + co * ey;
        const float dq1 = clampf(-(co * ex + s * ey) / rho, c->max_step_rad);
        q1 = wrap_pi(q1 + dq1);
        q2 += ez;
        const float rho_new = rho + dq3; /* the radius keeps its sign (see wt_ikx_q31.c) */
        q3 = rho_new * rho > 0.0f ? q3 + dq3 : q3 - 0.5f * rho;
    }
    return WT_E_MAXITER;
}

wt_status wt_ikx_rr_f32(const wt_ikx_rr_cfg *c, const float target[2], float q[2], int *iters)
{
    return wt_ikx_rr_solve_f32(c, target, q, iters, NULL);
}

wt_status wt_ikx_rr_solve_f32(const wt_ikx_rr_cfg *c, const float target[2], float q[2], int *iters, float err[2])
{
    if (iters) *iters = 0;
    if (!c || !target || !q || !iter_ok(c->max_iter) || !(c->tol_m > 0.0f) || !(c->sing > 0.0f) ||
        !(c->max_step_rad > 0.0f) || !(c->l1_m > 0.0f) || !(c->l2_m > 0.0f))
        return WT_E_ARG;
    wt_status st = WT_OK;
    if (!small_finite(target, 2, &st)) return st;
    if (!isfinite(q[0]) || !isfinite(q[1])) return WT_E_NONFINITE;
    const float d[2] = { target[0] - c->o_m[0], target[1] - c->o_m[1] };
    const float X = c->M[0] * d[0] + c->M[2] * d[1], Y = c->M[1] * d[0] + c->M[3] * d[1];
    const float r2 = X * X + Y * Y, lo = c->l1_m - c->l2_m, hi = c->l1_m + c->l2_m;
    if (r2 < lo * lo || r2 > hi * hi) return WT_E_UNREACHABLE;
    float q1 = wrap_pi(q[0]), q2 = wrap_pi(q[1]);
    const float tol2 = c->tol_m * c->tol_m;
    for (int it = 0; it <= c->max_iter; ++it) {
        float s1, c1, s12, c12;
        wt_sincos_f32_inline(q1, &s1, &c1);
        wt_sincos_f32_inline(q1 + q2 + c->a2_rad, &s12, &c12);
        const float ex = X - (c->l1_m * c1 + c->l2_m * c12), ey = Y - (c->l1_m * s1 + c->l2_m * s12);
        q[0] = q1;
        q[1] = q2;
        if (iters) *iters = it;
        const int done = ex * ex + ey * ey <= tol2;
        if ((done || it == c->max_iter) && err) { /* in the task rows: M·(local residual) */
            err[0] = c->M[0] * ex + c->M[1] * ey;
            err[1] = c->M[2] * ex + c->M[3] * ey;
        }
        if (done) {
            for (int j = 0; j < 2; ++j)
                if (!in_limits(q[j], c->q_min[j], c->q_max[j], 1)) return WT_E_LIMIT;
            return WT_OK;
        }
        if (it == c->max_iter) break;
        const float sn = s12 * c1 - c12 * s1; /* sin(q2 + a2) */
        if (!(fabsf(sn) >= c->sing)) return WT_E_SINGULAR;
        const float u12 = c12 * ex + s12 * ey, u1 = c1 * ex + s1 * ey;
        float dq1 = u12 / (c->l1_m * sn);
        float dq2 = -u1 / (c->l2_m * sn) - dq1;
        const float big = fabsf(dq1) > fabsf(dq2) ? fabsf(dq1) : fabsf(dq2);
        if (big > c->max_step_rad) { /* shortened, direction kept */
            const float f = c->max_step_rad / big;
            dq1 *= f;
            dq2 *= f;
        }
        q1 = wrap_pi(q1 + dq1);
        q2 = wrap_pi(q2 + dq2);
    }
    return WT_E_MAXITER;
}

wt_status wt_ikx_pp_f32(const wt_ikx_pp_cfg *c, const float target[2], float q[2], int *iters)
{
    return wt_ikx_pp_solve_f32(c, target, q, iters, NULL);
}

wt_status wt_ikx_pp_solve_f32(const wt_ikx_pp_cfg *c, const float target[2], float q[2], int *iters, float err[2])
{
    if (iters) *iters = 0;
    if (!c || !target || !q || !iter_ok(c->max_iter) || !(c->tol_m > 0.0f)) return WT_E_ARG;
    wt_status st = WT_OK;
    if (!small_finite(target, 2, &st) || !small_finite(q, 2, &st)) return st;
    float q1 = q[0], q2 = q[1];
    const float tol2 = c->tol_m * c->tol_m;
    for (int it = 0; it <= c->max_iter; ++it) {
        const float ex = target[0] - (c->o_m[0] + c->A[0] * q1 + c->A[1] * q2);
        const float ey = target[1] - (c->o_m[1] + c->A[2] * q1 + c->A[3] * q2);
        q[0] = q1;
        q[1] = q2;
        if (iters) *iters = it;
        if (err) {
            err[0] = ex;
            err[1] = ey;
        }
        if (ex * ex + ey * ey <= tol2) {
            for (int j = 0; j < 2; ++j)
                if (!in_limits(q[j], c->q_min[j], c->q_max[j], 0)) return WT_E_UNREACHABLE;
            return WT_OK;
        }
        if (it == c->max_iter) break;
        q1 += c->Ainv[0] * ex + c->Ainv[1] * ey;
        q2 += c->Ainv[2] * ex + c->Ainv[3] * ey;
    }
    return WT_E_MAXITER;
}
