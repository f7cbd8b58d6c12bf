/* ikfixed.c — host wiring of the fixed-point IK and voltage law (ikfixed.h). */
#include "ikfixed.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

wt_status wt_ikfixed_to_q31(double x, int exp, q31_t *y)
{
    *y = 0;
    if (!isfinite(x)) return WT_E_NONFINITE;
    const double v = ldexp(x, 31 - exp);
    const double r = v < 0 ? -floor(-v + 0.5) : floor(v + 0.5);
    if (r > (double)INT32_MAX) { *y = INT32_MAX; return WT_E_RANGE; }
    if (r < (double)INT32_MIN) { *y = INT32_MIN; return WT_E_RANGE; }
    *y = (q31_t)r;
    return WT_OK;
}

double wt_ikfixed_from_q31(q31_t x, int exp) { return ldexp((double)x, exp - 31); }

wt_status wt_ikfixed_rad_to_q31(double x, q31_t *y)
{
    *y = 0;
    if (!isfinite(x)) return WT_E_NONFINITE;
    double t = remainder(x, 2 * M_PI) / M_PI; /* [−1, 1] half turns */
    double r = floor(t * 2147483648.0 + 0.5);
    if (r >= 2147483648.0) r -= 4294967296.0; /* +π is −π on the circle */
    if (r < -2147483648.0) r += 4294967296.0;
    *y = (q31_t)r;
    return WT_OK;
}

double wt_ikfixed_q31_to_rad(q31_t x) { return (double)x * (M_PI / 2147483648.0); }

const char *wt_ikfixed_kind_name(wt_ikfixed_kind k)
{
    switch (k) {
    case WT_IKFIXED_RTT: return "rtt";
    case WT_IKFIXED_RR: return "rr_planar";
    case WT_IKFIXED_PP: return "pp_gantry";
    }
    return "unknown";
}

int wt_ikfixed_init(const wt_robot_desc *d, wt_ikfixed *fx, char *err, size_t errlen)
{
    if (!d || !fx) {
        snprintf(err, errlen, "no robot");
        return -1;
    }
    memset(fx, 0, sizeof *fx);
    const wt_robot *r = &d->robot;
    wt_status st;
    const char *kind = NULL;
    if (wt_ikx_rtt_cfg_init(r, &fx->rtt) == WT_OK) {
        fx->kind = WT_IKFIXED_RTT;
        kind = "rtt";
        st = wt_ikx_rtt_cfg_q31_init(&fx->rtt, &fx->rtt_q);
        fx->pos_exp = fx->rtt_q.pos_exp;
        fx->n = fx->task_dim = 3;
        for (int i = 0; i < 3; ++i) fx->rows[i] = (uint8_t)i;
    } else if (wt_ikx_rr_cfg_init(r, &fx->rr) == WT_OK) {
        fx->kind = WT_IKFIXED_RR;
        kind = "rr_planar";
        st = wt_ikx_rr_cfg_q31_init(&fx->rr, &fx->rr_q);
        fx->pos_exp = fx->rr_q.pos_exp;
        fx->n = fx->task_dim = 2;
        fx->rows[0] = fx->rr.rows[0];
        fx->rows[1] = fx->rr.rows[1];
    } else if (wt_ikx_pp_cfg_init(r, &fx->pp) == WT_OK) {
        fx->kind = WT_IKFIXED_PP;
        kind = "pp_gantry";
        st = wt_ikx_pp_cfg_q31_init(&fx->pp, &fx->pp_q);
        fx->pos_exp = fx->pp_q.pos_exp;
        fx->n = fx->task_dim = 2;
        fx->rows[0] = fx->pp.rows[0];
        fx->rows[1] = fx->pp.rows[1];
    } else {
        char types[2 * WT_MAX_JOINTS + 1] = "";
        for (int i = 0; i < r->n && i < WT_MAX_JOINTS; ++i) {
            types[2 * i] = r->j[i].type == WT_JOINT_REVOLUTE ? 'R' : 'P';
            types[2 * i + 1] = i + 1 < r->n ? ' ' : '\0';
        }
        snprintf(err, errlen,
                 "robot '%s' (%d joints: %s, task of %d rows) is not an rtt, rr or pp chain: the fixed-point IK "
                 "covers only those three kinematic structures",
                 d->name, r->n, types, r->task_dim);
        return -1;
    }
    if (st != WT_OK) {
        snprintf(err, errlen, "robot '%s' is an %s chain but does not fit the fixed-point formats: %s", d->name,
                 kind, wt_status_str(st));
        return -1;
    }
    for (int i = 0; i < fx->n; ++i) fx->revolute[i] = r->j[i].type == WT_JOINT_REVOLUTE;
    return 0;
}

wt_status wt_ikfixed_solve(const wt_ikfixed *fx, const double target[], const double seed[], double q[],
                           int *iters)
{
    if (iters) *iters = 0;
    if (!fx || !target || !seed || !q) return WT_E_ARG;
    q31_t tq[3], qq[3];
    for (int i = 0; i < fx->task_dim; ++i) {
        const wt_status st = wt_ikfixed_to_q31(target[i], fx->pos_exp, &tq[i]);
        if (st == WT_E_NONFINITE) return st;
        if (st != WT_OK) return WT_E_UNREACHABLE; /* beyond the full scale: outside any workspace that fits */
    }
    for (int i = 0; i < fx->n; ++i) {
        const wt_status st = fx->revolute[i] ? wt_ikfixed_rad_to_q31(seed[i], &qq[i])
                                             : wt_ikfixed_to_q31(seed[i], fx->pos_exp, &qq[i]);
        if (st != WT_OK) return st;
    }
    wt_status st = WT_E_ARG;
    switch (fx->kind) {
    case WT_IKFIXED_RTT: st = wt_ikx_rtt_q31(&fx->rtt_q, tq, qq, iters); break;
    case WT_IKFIXED_RR: st = wt_ikx_rr_q31(&fx->rr_q, tq, qq, iters); break;
    case WT_IKFIXED_PP: st = wt_ikx_pp_q31(&fx->pp_q, tq, qq, iters); break;
    }
    for (int i = 0; i < fx->n; ++i)
        q[i] = fx->revolute[i] ? wt_ikfixed_q31_to_rad(qq[i]) : wt_ikfixed_from_q31(qq[i], fx->pos_exp);
    return st;
}

wt_status wt_ikfixed_voltage(const wt_robot *r, double qd_band, const double tau[], const double qd[],
                             double u_V[], uint8_t saturated[])
{
    if (!r || !tau || !qd || !u_V || r->n < 1 || r->n > WT_MAX_JOINTS || !(qd_band >= 0) || !isfinite(qd_band))
        return WT_E_ARG;
    const int n = r->n;
    wt_drive_cfg_q31 cq[WT_MAX_JOINTS];
    for (int i = 0; i < n; ++i) {
        wt_drive_cfg c;
        if (wt_drive_cfg_from_motor(&r->j[i].motor, (float)qd_band, &c) != WT_OK) return WT_E_ARG;
        if (wt_drive_cfg_q31_init(&c, &cq[i]) != WT_OK) return WT_E_ARG;
    }
    q31_t tq[WT_MAX_JOINTS], vq[WT_MAX_JOINTS], uq[WT_MAX_JOINTS];
    for (int i = 0; i < n; ++i) {
        if (wt_ikfixed_to_q31(tau[i], cq[i].tau_exp, &tq[i]) == WT_E_NONFINITE ||
            wt_ikfixed_to_q31(qd[i], cq[i].qd_exp, &vq[i]) == WT_E_NONFINITE) {
            for (int k = 0; k < n; ++k) {
                u_V[k] = 0.0;
                if (saturated) saturated[k] = 1u;
            }
            return WT_E_NONFINITE;
        }
    }
    const wt_status st = wt_drive_voltage_q31(cq, n, tq, vq, uq, saturated);
    if (st != WT_OK) return st;
    for (int i = 0; i < n; ++i) u_V[i] = wt_ikfixed_from_q31(uq[i], cq[i].u_exp);
    return WT_OK;
}
