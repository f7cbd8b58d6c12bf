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
    /* taught angle offsets (POINTS seams; 0 for the others) */
    const real w = (bis ? pt->corner_rad / 2 : ZERO) + c->work_rad + pt->taught_rad[0];
    const real gam = c->travel_rad + pt->taught_rad[1];
    if (!(WT_FABS(w) < ANG_MAX) || !(WT_FABS(gam) < ANG_MAX)) return WT_E_ARG;
    const real wd = (bis ? pt->dcorner * sd / 2 : ZERO) + pt->dtaught[0] * sd;
    const real wdd = (bis ? (pt->ddcorner * sd * sd + pt->dcorner * sdd) / 2 : ZERO) + pt->ddtaught[0] * sd * sd +
                     pt->dtaught[0] * sdd;
    const real gd = pt->dtaught[1] * sd, gdd = pt->ddtaught[1] * sd * sd + pt->dtaught[1] * sdd;
    const real sg = pt->side < ZERO ? -ONE : ONE;
    /* E⁻¹ = Rx(θ)·Ry(γ)·Rx(π), θ = −σw, γ = −gam, in closed form:
     * Rx(θ)Ry(γ) = [cγ 0 sγ; sθsγ cθ −sθcγ; −cθsγ sθ cθcγ], and Rx(π)
     * negates its last two columns */
    real sx, cx, sy, cy;
    WT_SINCOS(-sg * w, &sx, &cx);
    WT_SINCOS(-gam, &sy, &cy);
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
    /* the travel-angle turn is about y1 = W·Rx(−σw)·e_y, fixed in the frame
     * turning at ω1 = ω_W − σẇ t */
    real w1[3];
    for (int i = 0; i < 3; ++i) {
        w1[i] = wW[i] - sg * wd * pt->t[i];
        o->w[i] = w1[i];
        o->dw[i] = wWd[i] - sg * wdd * pt->t[i] - sg * wd * wxt[i];
    }
    if (!(WT_FABS(gd) <= ZERO && WT_FABS(gdd) <= ZERO)) { /* only a taught travel angle turns (POINTS seams) */
        real y1[3], w1xy[3];
        for (int i = 0; i < 3; ++i) y1[i] = cx * pt->us[i] + sx * pt->ns[i];
        w1xy[0] = w1[1] * y1[2] - w1[2] * y1[1];
        w1xy[1] = w1[2] * y1[0] - w1[0] * y1[2];
        w1xy[2] = w1[0] * y1[1] - w1[1] * y1[0];
        for (int i = 0; i < 3; ++i) {
            o->w[i] -= gd * y1[i];
            o->dw[i] -= gdd * y1[i] + gd * w1xy[i];
        }
    }
    o->work_rad = w;
    return WT_OK;
}
