/* wt_torch_impl.inc — template body of wt_torch.h (wt_torch_f32.c,
 * wt_torch_f64.c). Not a header. */
#include <stddef.h>

#include "wt_linalg.h" /* wt_sincos */
#include "wt_torch.h"

typedef WT_REAL real;
#define ZERO WT_C(0.0)
#define ONE WT_C(1.0)
#define TCFG WT_SFX(wt_torch_cfg)
#define TTGT WT_SFX(wt_torch_target)
#define ANG_MAX WT_C(1.4835298641951802) /* 85° */

wt_status WT_SFX(wt_torch_check)(const TCFG *c)
{
    if (!c) return WT_E_ARG;
    if (!WT_ISFINITE(c->work_rad) || !WT_ISFINITE(c->travel_rad)) return WT_E_NONFINITE;
    if (!(WT_FABS(c->work_rad) < ANG_MAX) || !(WT_FABS(c->travel_rad) < ANG_MAX)) return WT_E_ARG;
    return WT_OK;
}

wt_status WT_SFX(wt_torch_target_at)(const WT_SFX(wt_seam_point) *pt, const TCFG *c, real sd, real sdd,
                                     const WT_SFX(wt_weave_offset) *wv, TTGT *o)
{
    if (!pt || !o) return WT_E_ARG;
    wt_status st = WT_SFX(wt_torch_check)(c);
    if (st != WT_OK) return st;
    if (!WT_ISFINITE(sd) || !WT_ISFINITE(sdd)) return WT_E_NONFINITE;
    const int bis = c->bisect && pt->has_corner;
    const real w = bis ? pt->corner_rad / 2 + c->work_rad : c->work_rad;
    if (!(WT_FABS(w) < ANG_MAX)) return WT_E_ARG;
    const real wd = bis ? pt->dcorner * sd / 2 : ZERO;
    const real wdd = bis ? (pt->ddcorner * sd * sd + pt->dcorner * sdd) / 2 : ZERO;
    const real sg = pt->side < ZERO ? -ONE : ONE;
    /* E⁻¹ = Rx(θ)·Ry(γ)·Rx(π), θ = −σw, γ = −travel, in closed form:
     * Rx(θ)Ry(γ) = [cγ 0 sγ; sθsγ cθ −sθcγ; −cθsγ sθ cθcγ], and Rx(π)
     * negates its last two columns */
    real sx, cx, sy, cy;
    WT_SINCOS(-sg * w, &sx, &cx);
    WT_SINCOS(-c->travel_rad, &sy, &cy);
    const real Ei[9] = { cy, ZERO, -sy, sx * sy, -cx, sx * cy, -cx * sy, -sx, -cx * cy };
    /* Rt = [t us ns]·E⁻¹ */
    real Rt[9];
    for (int r = 0; r < 3; ++r) {
        const real a = pt->t[r], b = pt->us[r], d = pt->ns[r];
        for (int k = 0; k < 3; ++k) Rt[3 * r + k] = a * Ei[k] + b * Ei[3 + k] + d * Ei[6 + k];
    }
    real p[3];
    st = WT_SFX(wt_weave_apply)(pt, sd, sdd, wv, p, o->v, o->a);
    if (st != WT_OK) return st;
    for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) o->T[4 * r + k] = Rt[3 * r + k];
        o->T[4 * r + 3] = p[r];
    }
    o->T[12] = ZERO; o->T[13] = ZERO; o->T[14] = ZERO; o->T[15] = ONE;
    real wW[3], wWd[3], wxt[3];
    for (int i = 0; i < 3; ++i) {
        wW[i] = sd * pt->dW[i];
        wWd[i] = sdd * pt->dW[i] + sd * sd * pt->ddW[i];
    }
    wxt[0] = wW[1] * pt->t[2] - wW[2] * pt->t[1];
    wxt[1] = wW[2] * pt->t[0] - wW[0] * pt->t[2];
    wxt[2] = wW[0] * pt->t[1] - wW[1] * pt->t[0];
    for (int i = 0; i < 3; ++i) {
        o->w[i] = wW[i] - sg * wd * pt->t[i];
        o->dw[i] = wWd[i] - sg * wdd * pt->t[i] - sg * wd * wxt[i];
    }
    o->work_rad = w;
    return WT_OK;
}
