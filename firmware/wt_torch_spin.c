/* wt_torch_spin.c — the torch's spin about its own axis (wt_torch_spin.h). */
#include "wt_torch_spin.h"

#include <math.h>
#include <stddef.h>

#define SPIN0_MAX 12.566370614359172f /* 4π */

int wt_spin_active_f32(const wt_spin_profile_f32 *sp)
{
    return sp && (sp->n > 0u || fabsf(sp->spin_rad) > 0.0f);
}

wt_status wt_spin_check_f32(const wt_spin_profile_f32 *sp)
{
    if (!sp) return WT_E_ARG;
    if (!isfinite(sp->spin_rad)) return WT_E_NONFINITE;
    if (!(fabsf(sp->spin_rad) <= SPIN0_MAX)) return WT_E_ARG;
    if (sp->n == 0u) return WT_OK;
    if (sp->n < 4u || sp->n > (uint32_t)WT_SPIN_MAX_CTRL || !sp->ctrl_rad) return WT_E_ARG;
    if (!isfinite(sp->ds_m)) return WT_E_NONFINITE;
    if (!(sp->ds_m > 0.0f)) return WT_E_ARG;
    for (uint32_t i = 0; i < sp->n; ++i)
        if (!isfinite(sp->ctrl_rad[i])) return WT_E_NONFINITE;
    return WT_OK;
}

wt_status wt_spin_eval_f32(const wt_spin_profile_f32 *sp, float s_m, float *psi, float *dpsi, float *ddpsi)
{
    if (!sp) return WT_E_ARG;
    if (!isfinite(s_m) || !isfinite(sp->spin_rad)) return WT_E_NONFINITE;
    float v = sp->spin_rad, d1 = 0.0f, d2 = 0.0f;
    if (sp->n > 0u) {
        if (sp->n < 4u || sp->n > (uint32_t)WT_SPIN_MAX_CTRL || !sp->ctrl_rad || !(sp->ds_m > 0.0f)) return WT_E_ARG;
        const float umax = (float)(sp->n - 3u);
        float u = s_m / sp->ds_m;
        int hold = 0;
        if (u < 0.0f) { u = 0.0f; hold = 1; }
        if (u > umax) { u = umax; hold = 1; }
        uint32_t k = (uint32_t)u;
        if (k > sp->n - 4u) k = sp->n - 4u;
        const float t = u - (float)k, m = 1.0f - t, t2 = t * t, t3 = t2 * t;
        const float *c = sp->ctrl_rad + k;
        const float b0 = m * m * m / 6.0f, b1 = (3.0f * t3 - 6.0f * t2 + 4.0f) / 6.0f,
                    b2 = (-3.0f * t3 + 3.0f * t2 + 3.0f * t + 1.0f) / 6.0f, b3 = t3 / 6.0f;
        v += b0 * c[0] + b1 * c[1] + b2 * c[2] + b3 * c[3];
        if (!hold) {
            const float g0 = -0.5f * m * m, g1 = 0.5f * (3.0f * t2 - 4.0f * t), g2 = 0.5f * (-3.0f * t2 + 2.0f * t + 1.0f),
                        g3 = 0.5f * t2;
            d1 = (g0 * c[0] + g1 * c[1] + g2 * c[2] + g3 * c[3]) / sp->ds_m;
            d2 = (m * c[0] + (3.0f * t - 2.0f) * c[1] + (1.0f - 3.0f * t) * c[2] + t * c[3]) / (sp->ds_m * sp->ds_m);
        }
        if (!isfinite(v) || !isfinite(d1) || !isfinite(d2)) return WT_E_NONFINITE;
    }
    if (psi) *psi = v;
    if (dpsi) *dpsi = d1;
    if (ddpsi) *ddpsi = d2;
    return WT_OK;
}

wt_status wt_torch_turn_f32(wt_torch_target_f32 *tg, float psi, float psid, float psidd)
{
    if (!tg) return WT_E_ARG;
    if (!isfinite(psi) || !isfinite(psid) || !isfinite(psidd)) return WT_E_NONFINITE;
    const float c = cosf(psi), s = sinf(psi);
    float z[3], wz[3];
    for (int r = 0; r < 3; ++r) {
        const float x = tg->T[4 * r], y = tg->T[4 * r + 1];
        tg->T[4 * r] = c * x + s * y;      /* R·Rz(ψ): x' = c x + s y */
        tg->T[4 * r + 1] = -s * x + c * y; /*          y' = −s x + c y */
        z[r] = tg->T[4 * r + 2];
    }
    wz[0] = tg->w[1] * z[2] - tg->w[2] * z[1];
    wz[1] = tg->w[2] * z[0] - tg->w[0] * z[2];
    wz[2] = tg->w[0] * z[1] - tg->w[1] * z[0];
    for (int i = 0; i < 3; ++i) {
        tg->dw[i] += psidd * z[i] + psid * wz[i];
        tg->w[i] += psid * z[i];
    }
    return WT_OK;
}

wt_status wt_torch_spin_apply_f32(const wt_spin_profile_f32 *sp, float s_m, float sd, float sdd, wt_torch_target_f32 *tg,
                                  float *psi_out)
{
    if (!sp || !tg) return WT_E_ARG;
    if (psi_out) *psi_out = 0.0f;
    if (!wt_spin_active_f32(sp)) return WT_OK;
    if (!isfinite(sd) || !isfinite(sdd)) return WT_E_NONFINITE;
    float psi, d1, d2;
    const wt_status st = wt_spin_eval_f32(sp, s_m, &psi, &d1, &d2);
    if (st != WT_OK) return st;
    if (psi_out) *psi_out = psi;
    return wt_torch_turn_f32(tg, psi, d1 * sd, d2 * sd * sd + d1 * sdd);
}

/* The axis turned by e (angle θ = |e| about k = e/θ) makes with z the angle
 * α: cos α = cos θ + (1 − cos θ)(k·z)², i.e. sin(α/2) = sin(θ/2)·|k × z|
 * (Rodrigues), so α = 2 asin(x), x = (sin(θ/2)/θ)·|e × z|. Below θ = 0.1 rad
 * (every cycle of a weld: the tracking abort is at 0.05 rad) both series are
 * float-exact to the terms kept (relative error < 1e-8) and no libm function
 * is called; above, sinf and asinf. */
void wt_torch_axis_spin_err_f32(const float R[9], const float e[3], float *axis_rad, float *spin_rad)
{
    const float z[3] = { R[2], R[5], R[8] };
    const float th2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    const float cx = e[1] * z[2] - e[2] * z[1], cy = e[2] * z[0] - e[0] * z[2], cz = e[0] * z[1] - e[1] * z[0];
    const float m = sqrtf(cx * cx + cy * cy + cz * cz); /* |e × z| = θ |k × z| */
    if (axis_rad) {
        if (th2 < 0.01f) {
            const float x = 0.5f * m * (1.0f - th2 * (1.0f / 24.0f) + th2 * th2 * (1.0f / 1920.0f)), x2 = x * x;
            *axis_rad = 2.0f * x * (1.0f + x2 * (1.0f / 6.0f) + x2 * x2 * (3.0f / 40.0f));
        } else {
            const float th = sqrtf(th2);
            float x = sinf(0.5f * th) / th * m;
            if (x > 1.0f) x = 1.0f;
            *axis_rad = 2.0f * asinf(x);
        }
    }
    if (spin_rad) *spin_rad = e[0] * z[0] + e[1] * z[1] + e[2] * z[2];
}
