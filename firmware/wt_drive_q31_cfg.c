/* wt_drive_q31_cfg.c — building wt_drive_cfg_q31 from wt_drive_cfg (init
 * time, float; see wt_drive.h). */
#include "wt_drive.h"

#include <math.h>

static int cfg_ok(const wt_drive_cfg *c)
{
    return c->R_ohm > 0.0f && c->kM_Nm_per_A > 0.0f && c->kw_V_s_per_rad > 0.0f && fabsf(c->gear) > 0.0f &&
           c->kv >= 0.0f && c->coulomb >= 0.0f && c->qd_band >= 0.0f && c->supply_V > 0.0f &&
           isfinite(c->gear) && isfinite(c->R_ohm) && isfinite(c->kM_Nm_per_A) && isfinite(c->kw_V_s_per_rad) &&
           isfinite(c->kv) && isfinite(c->coulomb) && isfinite(c->qd_band) && isfinite(c->supply_V);
}

/* Smallest e in [−30, 40] with 2^e >= v (v > 0), or strictly greater. */
static int exp_for(float v, int strict)
{
    int e = -30;
    float p = 9.31322574615479e-10f; /* 2^-30 */
    while (e < 40 && (strict ? !(p > v) : !(p >= v))) {
        ++e;
        p *= 2.0f;
    }
    return e;
}

/* coefficient v·2^scale as (m, sh) */
static wt_status coef(float v, int scale, q31_t *m, int *sh)
{
    const wt_status st = wt_q31_normalize_f32(v, m, sh);
    if (st != WT_OK) return WT_E_ARG;
    *sh -= scale;
    return WT_OK;
}

wt_status wt_drive_cfg_q31_init_exp(const wt_drive_cfg *c, int tau_exp, int qd_exp, wt_drive_cfg_q31 *q)
{
    if (!c || !q || !cfg_ok(c) || tau_exp < -30 || tau_exp > 40 || qd_exp < -30 || qd_exp > 40) return WT_E_ARG;
    q->tau_exp = tau_exp;
    q->qd_exp = qd_exp;
    q->u_exp = exp_for(c->supply_V, 1);
    if (q->u_exp >= 40) return WT_E_ARG;
    const float a = c->R_ohm / (c->gear * c->kM_Nm_per_A);
    const float b = a * c->kv + c->gear * c->kw_V_s_per_rad;
    const float cc = a * c->coulomb;
    if (!isfinite(a) || !isfinite(b) || !isfinite(cc)) return WT_E_ARG;
    wt_status st;
    if ((st = coef(a, tau_exp - q->u_exp, &q->a_m, &q->a_sh)) != WT_OK ||
        (st = coef(b, qd_exp - q->u_exp, &q->b_m, &q->b_sh)) != WT_OK ||
        (st = coef(cc, -q->u_exp, &q->c_m, &q->c_sh)) != WT_OK) /* s in Q31 */
        return st;
    q->pure_sign = !(c->qd_band > 0.0f);
    q->f_m = 0;
    q->f_sh = 0;
    if (!q->pure_sign) {
        const float inv = 1.0f / c->qd_band; /* s_q = q̇_q · 2^qd_exp / band */
        if (!isfinite(inv) || (st = coef(inv, qd_exp, &q->f_m, &q->f_sh)) != WT_OK) return WT_E_ARG;
    }
    if ((st = wt_q31_from_f32(c->supply_V, q->u_exp, &q->supply)) != WT_OK || q->supply < 1) return WT_E_ARG;
    return WT_OK;
}

wt_status wt_drive_cfg_q31_init(const wt_drive_cfg *c, wt_drive_cfg_q31 *q)
{
    if (!c || !q || !cfg_ok(c)) return WT_E_ARG;
    const float k = fabsf(c->gear);
    const float tau_stall = c->supply_V * k * c->kM_Nm_per_A / c->R_ohm;
    const float qd_0 = c->supply_V / (k * c->kw_V_s_per_rad);
    if (!isfinite(tau_stall) || !isfinite(qd_0)) return WT_E_ARG;
    return wt_drive_cfg_q31_init_exp(c, exp_for(2.0f * tau_stall, 0), exp_for(2.0f * qd_0, 0), q);
}
