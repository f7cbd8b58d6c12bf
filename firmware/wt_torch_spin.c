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

void wt_torch_axis_spin_err_f32(const float R[9], const float e[3], float *axis_rad, float *spin_rad)
{
    const float z[3] = { R[2], R[5], R[8] };
    const float th = sqrtf(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    /* Rodrigues: z' = z cos θ + (k × z) sin θ + k (k·z)(1 − cos θ), k = e/θ */
    float zr[3] = { z[0], z[1], z[2] };
    if (th > 0.0f) {
        const float k[3] = { e[0] / th, e[1] / th, e[2] / th };
        const float kz = k[0] * z[0] + k[1] * z[1] + k[2] * z[2], ct = cosf(th), st = sinf(th);
        const float kxz[3] = { k[1] * z[2] - k[2] * z[1], k[2] * z[0] - k[0] * z[2], k[0] * z[1] - k[1] * z[0] };
        for (int i = 0; i < 3; ++i) zr[i] = z[i] * ct + kxz[i] * st + k[i] * kz * (1.0f - ct);
    }
    const float cx = z[1] * zr[2] - z[2] * zr[1], cy = z[2] * zr[0] - z[0] * zr[2], cz = z[0] * zr[1] - z[1] * zr[0];
    if (axis_rad) *axis_rad = atan2f(sqrtf(cx * cx + cy * cy + cz * cz), z[0] * zr[0] + z[1] * zr[1] + z[2] * zr[2]);
    if (spin_rad) *spin_rad = e[0] * z[0] + e[1] * z[1] + e[2] * z[2];
}
