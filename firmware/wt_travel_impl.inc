/* wt_travel_impl.inc — template body of wt_travel.h (wt_travel_f32.c,
 * wt_travel_f64.c). Not a header. Derivations in docs/seams.md. */
#include <stddef.h>
#include <stdint.h>

#include "wt_travel.h"

typedef WT_REAL real;
#define ZERO WT_C(0.0)
#define ONE WT_C(1.0)
#define LIM WT_SFX(wt_travel_limits)
#define SCURVE WT_SFX(wt_scurve)
#define TSTATE WT_SFX(wt_travel_state)
#define TRAVEL WT_SFX(wt_travel)
#define TSTOP WT_SFX(wt_stop)
#define TSCALE WT_SFX(wt_travel_scale)
#define TWIN WT_SFX(wt_travel_window)

#if WT_REAL_INSTANCE == 32
#define WT_CBRT cbrtf
#define WT_TCOS cosf
#define WT_TSIN sinf
#else
#define WT_CBRT cbrt
#define WT_TCOS cos
#define WT_TSIN sin
#endif
#define WT_TPI WT_C(3.14159265358979323846)

static wt_status lim_check(const LIM *l)
{
    if (!l) return WT_E_ARG;
    if (!WT_ISFINITE(l->v_m_s) || !WT_ISFINITE(l->a_m_s2) || !WT_ISFINITE(l->j_m_s3)) return WT_E_NONFINITE;
    if (!(l->v_m_s > ZERO) || !(l->a_m_s2 > ZERO) || !(l->j_m_s3 > ZERO)) return WT_E_ARG;
    return WT_OK;
}

/* Advance (s, v, a) by a constant-jerk phase of duration T. */
static void phase(real *s, real *v, real *a, real j, real T)
{
    const real T2 = T * T;
    *s += *v * T + *a * T2 / 2 + j * T2 * T / 6;
    *v += *a * T + j * T2 / 2;
    *a += j * T;
}

wt_status WT_SFX(wt_scurve_plan)(SCURVE *c, const LIM *lim, real s0, real L, real t0)
{
    if (!c) return WT_E_ARG;
    wt_status st = lim_check(lim);
    if (st != WT_OK) return st;
    if (!WT_ISFINITE(s0) || !WT_ISFINITE(L) || !WT_ISFINITE(t0)) return WT_E_NONFINITE;
    if (!(L > ZERO)) return WT_E_ARG;
    const real v = lim->v_m_s, A = lim->a_m_s2, J = lim->j_m_s3;
    real tj, ta, vp;
    if (v * J >= A * A) { tj = A / J; ta = v / A - A / J; }
    else { tj = WT_SQRT(v / J); ta = ZERO; }
    vp = v;
    real dacc = v * (2 * tj + ta) / 2;
    real tv;
    if (2 * dacc <= L) {
        tv = (L - 2 * dacc) / v;
    } else {
        tv = ZERO;
        const real b = A * A / J;
        vp = (-b + WT_SQRT(b * b + 4 * A * L)) / 2;
        if (vp >= b) {
            tj = A / J;
            ta = vp / A - A / J;
            if (ta < ZERO) ta = ZERO;
        } else {
            vp = WT_CBRT(L * L * J / 4); /* v'^{3/2} = L sqrt(J)/2 */
            tj = WT_SQRT(vp / J);
            ta = ZERO;
        }
    }
    c->s0_m = s0;
    c->length_m = L;
    c->t0_s = t0;
    c->tj_s = tj;
    c->ta_s = ta;
    c->tv_s = tv;
    c->j_m_s3 = J;
    c->v_peak_m_s = vp;
    c->a_peak_m_s2 = J * tj;
    c->dur_s = 4 * tj + 2 * ta + tv;
    return WT_OK;
}

wt_status WT_SFX(wt_scurve_eval)(const SCURVE *c, real t, TSTATE *o)
{
    if (!c || !o) return WT_E_ARG;
    if (!WT_ISFINITE(t)) return WT_E_NONFINITE;
    real tau = t - c->t0_s;
    o->t_s = t;
    o->segment = 0;
    o->done = 0;
    if (!(tau > ZERO)) {
        o->s_m = c->s0_m; o->sd_m_s = ZERO; o->sdd_m_s2 = ZERO;
        o->jerk_m_s3 = tau < ZERO ? ZERO : c->j_m_s3;
        return WT_OK;
    }
    if (tau >= c->dur_s) {
        o->s_m = c->s0_m + c->length_m; o->sd_m_s = ZERO; o->sdd_m_s2 = ZERO; o->jerk_m_s3 = ZERO;
        o->done = 1;
        return WT_OK;
    }
    const real J = c->j_m_s3;
    const real dur[7] = { c->tj_s, c->ta_s, c->tj_s, c->tv_s, c->tj_s, c->ta_s, c->tj_s };
    const real jk[7] = { J, ZERO, -J, ZERO, -J, ZERO, J };
    real s = ZERO, v = ZERO, a = ZERO, jj = ZERO;
    for (int k = 0; k < 7; ++k) {
        jj = jk[k];
        if (tau <= dur[k] || k == 6) {
            phase(&s, &v, &a, jj, tau < dur[k] ? tau : dur[k]);
            break;
        }
        phase(&s, &v, &a, jj, dur[k]);
        tau -= dur[k];
    }
    if (v < ZERO) v = ZERO;           /* rounding at the very end */
    if (s > c->length_m) s = c->length_m;
    o->s_m = c->s0_m + s;
    o->sd_m_s = v;
    o->sdd_m_s2 = a;
    o->jerk_m_s3 = jj;
    return WT_OK;
}

wt_status WT_SFX(wt_travel_plan)(TRAVEL *tr, const LIM *lim, const real *b, uint32_t n)
{
    if (!tr || !b || n < 1 || n > WT_TRAVEL_MAX_SEG) return WT_E_ARG;
    wt_status st = lim_check(lim);
    if (st != WT_OK) return st;
    for (uint32_t k = 0; k <= n; ++k)
        if (!WT_ISFINITE(b[k])) return WT_E_NONFINITE;
    for (uint32_t k = 0; k < n; ++k)
        if (!(b[k + 1] > b[k])) return WT_E_ARG;
    real t = ZERO;
    for (uint32_t k = 0; k < n; ++k) {
        if ((st = WT_SFX(wt_scurve_plan)(&tr->seg[k], lim, b[k], b[k + 1] - b[k], t)) != WT_OK) return st;
        t += tr->seg[k].dur_s;
    }
    tr->lim = *lim;
    tr->nseg = n;
    tr->length_m = b[n] - b[0];
    tr->total_s = t;
    tr->plan_total_s = t;
    tr->scale.n = 0u;
    return WT_OK;
}

void WT_SFX(wt_travel_scale_at)(const TSCALE *sc, real t, real *tau, real r[3])
{
    real lost = ZERO;
    r[0] = ONE;
    r[1] = r[2] = ZERO;
    const uint32_t n = sc ? sc->n : 0u;
    for (uint32_t k = 0; k < n; ++k) {
        const TWIN *w = &sc->w[k];
        if (t <= w->t0_s) break;
        const real d = ONE - w->rate, T = w->ramp_s, x = t - w->t0_s;
        if (x >= 2 * T + w->hold_s) { /* past it */
            lost += d * (T + w->hold_s);
            continue;
        }
        if (x < T) { /* falling: r = 1 − d·b(u) */
            const real u = x / T, c = WT_TCOS(WT_TPI * u), sn = WT_TSIN(WT_TPI * u);
            lost += d * T * (u / 2 - sn / (2 * WT_TPI));
            r[0] = ONE - d * (ONE - c) / 2;
            r[1] = -d * WT_TPI * sn / (2 * T);
            r[2] = -d * WT_TPI * WT_TPI * c / (2 * T * T);
        } else if (x < T + w->hold_s) { /* held */
            lost += d * (T / 2 + (x - T));
            r[0] = w->rate;
        } else { /* rising: r = rate + d·b(u) */
            const real u = (x - T - w->hold_s) / T, c = WT_TCOS(WT_TPI * u), sn = WT_TSIN(WT_TPI * u);
            lost += d * (T / 2 + w->hold_s) + d * T * (u / 2 + sn / (2 * WT_TPI));
            r[0] = w->rate + d * (ONE - c) / 2;
            r[1] = d * WT_TPI * sn / (2 * T);
            r[2] = d * WT_TPI * WT_TPI * c / (2 * T * T);
        }
        break; /* windows do not overlap */
    }
    *tau = t - lost;
}

wt_status WT_SFX(wt_travel_set_scale)(TRAVEL *tr, const TSCALE *sc)
{
    if (!tr || tr->nseg < 1) return WT_E_ARG;
    const uint32_t n = sc ? sc->n : 0u;
    if (n > WT_TRAVEL_MAX_WIN) return WT_E_ARG;
    real end_prev = ZERO, lost = ZERO;
    for (uint32_t k = 0; k < n; ++k) {
        const TWIN *w = &sc->w[k];
        if (!WT_ISFINITE(w->t0_s) || !WT_ISFINITE(w->ramp_s) || !WT_ISFINITE(w->hold_s) || !WT_ISFINITE(w->rate))
            return WT_E_NONFINITE;
        if (!(w->t0_s >= end_prev) || !(w->ramp_s > ZERO) || !(w->hold_s >= ZERO) || !(w->rate > ZERO) ||
            !(w->rate <= ONE))
            return WT_E_ARG;
        /* it must begin while the plan still runs (its plan time then) */
        if (!(w->t0_s - lost < tr->plan_total_s)) return WT_E_ARG;
        end_prev = w->t0_s + 2 * w->ramp_s + w->hold_s;
        lost += (ONE - w->rate) * (w->ramp_s + w->hold_s);
    }
    if (n) tr->scale = *sc;
    tr->scale.n = n;
    tr->total_s = tr->plan_total_s + lost;
    return WT_OK;
}

wt_status WT_SFX(wt_travel_plan_seam)(TRAVEL *tr, const LIM *lim, const WT_SFX(wt_seam) *sm, real overlap)
{
    if (!tr || !sm) return WT_E_ARG;
    if (!WT_ISFINITE(overlap)) return WT_E_NONFINITE;
    const uint32_t n = WT_SFX(wt_seam_segments)(sm);
    if (n < 1 || n > WT_TRAVEL_MAX_SEG || overlap < ZERO) return WT_E_ARG;
    if (overlap > ZERO && !WT_SFX(wt_seam_is_closed)(sm)) return WT_E_ARG;
    real b[WT_TRAVEL_MAX_SEG + 1];
    for (uint32_t k = 0; k < n; ++k) {
        real s0, len;
        int link;
        wt_status st = WT_SFX(wt_seam_segment)(sm, k, &s0, &len, &link);
        if (st != WT_OK) return st;
        b[k] = s0;
        b[k + 1] = s0 + len;
    }
    b[n] += overlap;
    return WT_SFX(wt_travel_plan)(tr, lim, b, n);
}

wt_status WT_SFX(wt_travel_eval)(const TRAVEL *tr, real t, TSTATE *o)
{
    if (!tr || !o || tr->nseg < 1) return WT_E_ARG;
    if (!WT_ISFINITE(t)) return WT_E_NONFINITE;
    real tau = t, r[3] = { ONE, ZERO, ZERO };
    if (tr->scale.n) WT_SFX(wt_travel_scale_at)(&tr->scale, t, &tau, r);
    uint32_t lo = 0, hi = tr->nseg;
    while (hi - lo > 1) {
        const uint32_t mid = (lo + hi) / 2;
        if (tr->seg[mid].t0_s <= tau) lo = mid;
        else hi = mid;
    }
    wt_status st = WT_SFX(wt_scurve_eval)(&tr->seg[lo], tau, o);
    if (st != WT_OK) return st;
    o->segment = lo;
    o->done = (uint8_t)(o->done && lo == tr->nseg - 1);
    if (tr->scale.n) {
        /* s(t) = S(τ(t)): the chain rule through the rate */
        const real S1 = o->sd_m_s, S2 = o->sdd_m_s2, S3 = o->jerk_m_s3;
        o->sd_m_s = S1 * r[0];
        o->sdd_m_s2 = S2 * r[0] * r[0] + S1 * r[1];
        o->jerk_m_s3 = S3 * r[0] * r[0] * r[0] + 3 * S2 * r[0] * r[1] + S1 * r[2];
        o->t_s = t;
    }
    return WT_OK;
}

wt_status WT_SFX(wt_travel_stop_plan)(TSTOP *p, const LIM *lim, real t0, real s0, real v0, real a0)
{
    if (!p) return WT_E_ARG;
    wt_status st = lim_check(lim);
    if (st != WT_OK) return st;
    if (!WT_ISFINITE(t0) || !WT_ISFINITE(s0) || !WT_ISFINITE(v0) || !WT_ISFINITE(a0)) return WT_E_NONFINITE;
    if (v0 < ZERO) return WT_E_ARG;
    const real A = lim->a_m_s2, J = lim->j_m_s3;
    p->t0_s = t0; p->s0_m = s0; p->v0_m_s = v0; p->a0_m_s2 = a0;
    for (int k = 0; k < 3; ++k) { p->dur_s[k] = ZERO; p->jerk_m_s3[k] = ZERO; }
    p->j_used_m_s3 = J;
    if (a0 < ZERO && v0 * 2 * J < a0 * a0) {
        /* too late for jerk J: one phase of +j' = a0²/2v0 ends at ṡ = s̈ = 0 */
        if (v0 > ZERO) {
            const real jp = a0 * a0 / (2 * v0);
            p->dur_s[2] = -a0 / jp;
            p->jerk_m_s3[2] = jp;
            p->j_used_m_s3 = jp;
        }
    } else if (v0 > ZERO || a0 > ZERO) {
        /* a1 = −A with a hold, or a shallower a1 without one */
        real a1 = -A;
        const real dv1 = (a0 >= a1) ? (a0 * a0 - a1 * a1) / (2 * J) : (a1 * a1 - a0 * a0) / (2 * J);
        real T2 = (v0 + dv1 - A * A / (2 * J)) / A;
        if (T2 < ZERO) {
            a1 = -WT_SQRT(J * v0 + a0 * a0 / 2);
            T2 = ZERO;
        }
        p->dur_s[0] = WT_FABS(a0 - a1) / J;
        p->jerk_m_s3[0] = a0 >= a1 ? -J : J;
        p->dur_s[1] = T2;
        p->dur_s[2] = -a1 / J;
        p->jerk_m_s3[2] = J;
    }
    real s = ZERO, v = v0, a = a0;
    for (int k = 0; k < 3; ++k) phase(&s, &v, &a, p->jerk_m_s3[k], p->dur_s[k]);
    p->duration_s = p->dur_s[0] + p->dur_s[1] + p->dur_s[2];
    p->distance_m = s;
    return WT_OK;
}

wt_status WT_SFX(wt_travel_stop_eval)(const TSTOP *p, real t, TSTATE *o)
{
    if (!p || !o) return WT_E_ARG;
    if (!WT_ISFINITE(t)) return WT_E_NONFINITE;
    real tau = t - p->t0_s;
    real s = ZERO, v = p->v0_m_s, a = p->a0_m_s2, jj = ZERO;
    o->t_s = t;
    o->segment = 0;
    o->done = 0;
    if (tau < ZERO) tau = ZERO;
    if (tau >= p->duration_s) {
        o->s_m = p->s0_m + p->distance_m; o->sd_m_s = ZERO; o->sdd_m_s2 = ZERO; o->jerk_m_s3 = ZERO;
        o->done = 1;
        return WT_OK;
    }
    for (int k = 0; k < 3; ++k) {
        jj = p->jerk_m_s3[k];
        if (tau <= p->dur_s[k]) {
            phase(&s, &v, &a, jj, tau);
            break;
        }
        phase(&s, &v, &a, jj, p->dur_s[k]);
        tau -= p->dur_s[k];
    }
    if (v < ZERO) v = ZERO;
    o->s_m = p->s0_m + s;
    o->sd_m_s = v;
    o->sdd_m_s2 = a;
    o->jerk_m_s3 = jj;
    return WT_OK;
}
