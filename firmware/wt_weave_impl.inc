/* wt_weave_impl.inc — template body of wt_weave.h (wt_weave_f32.c,
 * wt_weave_f64.c). Not a header. */
#include <stddef.h>
#include <stdint.h>

#include "wt_weave.h"

typedef WT_REAL real;
#define ZERO WT_C(0.0)
#define ONE WT_C(1.0)
#define HALF_PI WT_C(1.5707963267948966)
#define WCFG WT_SFX(wt_weave_cfg)
#define WOFF WT_SFX(wt_weave_offset)

#if WT_REAL_INSTANCE == 32
#define WS_FLOOR floorf
const char *wt_weave_shape_str(wt_weave_shape s)
{
    switch (s) {
    case WT_WEAVE_NONE: return "none";
    case WT_WEAVE_ZIGZAG: return "zigzag";
    case WT_WEAVE_SINE: return "sine";
    case WT_WEAVE_CIRCLE: return "circle";
    case WT_WEAVE_TRAPEZOID: return "trapezoid";
    case WT_WEAVE_SHAPE_COUNT: break;
    }
    return "unknown";
}

const wt_weave_range wt_weave_ranges[WT_WEAVE_F_COUNT] = {
    [WT_WEAVE_F_AMPLITUDE] = { "amp", 1e-4f, 0.05f, 0 },
    [WT_WEAVE_F_FREQ] = { "freq", 0.01f, 20.0f, 1 },
    [WT_WEAVE_F_LENGTH] = { "length", 1e-3f, 1.0f, 1 },
    [WT_WEAVE_F_HEIGHT] = { "height", -0.05f, 0.05f, 1 },
    [WT_WEAVE_F_BIAS] = { "bias", -0.05f, 0.05f, 1 },
    [WT_WEAVE_F_DWELL_LEFT] = { "dwell_left", 0.0f, 10.0f, 1 },
    [WT_WEAVE_F_DWELL_CENTRE] = { "dwell_centre", 0.0f, 10.0f, 1 },
    [WT_WEAVE_F_DWELL_RIGHT] = { "dwell_right", 0.0f, 10.0f, 1 },
    [WT_WEAVE_F_ROUND] = { "round", 0.01f, 0.5f, 1 },
    [WT_WEAVE_F_RAMP] = { "ramp", 1e-3f, 10.0f, 1 },
};
#else
#define WS_FLOOR floor
int wt_weave_in_range(wt_weave_field f, double v)
{
    if ((unsigned)f >= (unsigned)WT_WEAVE_F_COUNT) return 0;
    const wt_weave_range *r = &wt_weave_ranges[f];
    if (r->zero_ok && !(v < 0.0) && !(v > 0.0)) return 1;
    return v >= (double)r->min && v <= (double)r->max;
}
#endif

/* Row f of the range table in this precision (float -> double is exact:
 * both precisions compare against the same bounds). */
static int in_range(int f, real v)
{
    const wt_weave_range *r = &wt_weave_ranges[f];
    if (r->zero_ok && !(v < ZERO) && !(v > ZERO)) return 1;
    return v >= (real)r->min && v <= (real)r->max;
}

wt_status WT_SFX(wt_weave_check)(const WCFG *c)
{
    if (!c) return WT_E_ARG;
    if ((unsigned)c->shape >= (unsigned)WT_WEAVE_SHAPE_COUNT) return WT_E_ARG;
    if (c->shape == WT_WEAVE_NONE) return WT_OK;
    const real v[10] = { c->amplitude_m, c->freq_hz, c->length_m, c->height_m, c->bias_m,
                         c->dwell_left, c->dwell_centre, c->dwell_right, c->round, c->ramp_m };
    for (int i = 0; i < 10; ++i)
        if (!WT_ISFINITE(v[i])) return WT_E_NONFINITE;
    for (int i = 0; i < WT_WEAVE_F_COUNT; ++i) /* v[] is in table order */
        if (!in_range(i, v[i])) return WT_E_RANGE;
    if ((c->freq_hz > ZERO) == (c->length_m > ZERO)) return WT_E_ARG; /* exactly one */
    const real P = c->freq_hz > ZERO ? ONE / c->freq_hz : c->length_m;
    real dl = c->dwell_left, dr = c->dwell_right;
    if (c->shape == WT_WEAVE_TRAPEZOID && !(dl > ZERO) && !(dr > ZERO)) dl = dr = P / 8;
    if (!(P - dl - dr - 2 * c->dwell_centre > WT_C(1e-6) * P)) return WT_E_ARG;
    return WT_OK;
}

/* Move profile g(u), u in [0,1]: g(0) = 0, g(1) = 1, trapezoidal velocity
 * with linear ramps of width rho at the ends that stop (st0, st1). */
static void profile(real u, int st0, int st1, real rho, real *g, real *g1, real *g2)
{
    if (!st0 && !st1) { *g = u; *g1 = ONE; *g2 = ZERO; return; }
    if (st0 && st1) {
        const real V = ONE / (ONE - rho);
        if (u < rho) { *g = V * u * u / (2 * rho); *g1 = V * u / rho; *g2 = V / rho; }
        else if (u <= ONE - rho) { *g = V * (u - rho / 2); *g1 = V; *g2 = ZERO; }
        else { const real w = ONE - u; *g = ONE - V * w * w / (2 * rho); *g1 = V * w / rho; *g2 = -V / rho; }
        return;
    }
    const real V = ONE / (ONE - rho / 2);
    if (st1) { /* ramp at the end */
        if (u <= ONE - rho) { *g = V * u; *g1 = V; *g2 = ZERO; }
        else { const real w = ONE - u; *g = ONE - V * w * w / (2 * rho); *g1 = V * w / rho; *g2 = -V / rho; }
    } else {   /* ramp at the start */
        if (u < rho) { *g = V * u * u / (2 * rho); *g1 = V * u / rho; *g2 = V / rho; }
        else { *g = ONE - V * (ONE - u); *g1 = V; *g2 = ZERO; }
    }
}

/* quintic smootherstep and its derivatives in x */
static void smoother(real x, real *S, real *S1, real *S2)
{
    if (x <= ZERO) { *S = ZERO; *S1 = ZERO; *S2 = ZERO; return; }
    if (x >= ONE) { *S = ONE; *S1 = ZERO; *S2 = ZERO; return; }
    *S = x * x * x * (x * (6 * x - 15) + 10);
    *S1 = 30 * x * x * (x - 1) * (x - 1);
    *S2 = 60 * x * (x - 1) * (2 * x - 1);
}

wt_status WT_SFX(wt_weave_eval)(const WCFG *c, real t, real s, real sd, real sdd, real L, WOFF *o)
{
    if (!c || !o) return WT_E_ARG;
    if (!WT_ISFINITE(t) || !WT_ISFINITE(s) || !WT_ISFINITE(sd) || !WT_ISFINITE(sdd) || !WT_ISFINITE(L))
        return WT_E_NONFINITE;
    wt_status st = WT_SFX(wt_weave_check)(c);
    if (st != WT_OK) return st;
    for (int i = 0; i < 3; ++i) { o->c[i] = ZERO; o->dc[i] = ZERO; o->ddc[i] = ZERO; }
    o->phase = ZERO;
    o->envelope = ZERO;
    if (c->shape == WT_WEAVE_NONE) return WT_OK;

    const int by_time = c->freq_hz > ZERO;
    const real P = by_time ? ONE / c->freq_hz : c->length_m;
    real dl = c->dwell_left, dr = c->dwell_right;
    const real dc = c->dwell_centre;
    if (c->shape == WT_WEAVE_TRAPEZOID && !(dl > ZERO) && !(dr > ZERO)) dl = dr = P / 8;
    const real D = (P - dl - dr - 2 * dc) / 4;
    const real rho = c->round > ZERO ? c->round : WT_C(0.2);
    const real A = c->amplitude_m;
    const real tau = by_time ? t : s;
    real tp = tau - P * WS_FLOOR(tau / P);
    if (tp < ZERO) tp = ZERO;
    o->phase = tp / P;

    /* pieces: M1 DL M2 DC M3 DR M4 DC */
    const real dur[8] = { D, dl, D, dc, D, dr, D, dc };
    int piece = 7;
    real u0 = ZERO;
    for (int k = 0; k < 8; ++k) { /* 8 fixed rounds */
        if (tp < u0 + dur[k] || k == 7) { piece = k; break; }
        u0 += dur[k];
    }
    real loc = tp - u0;
    /* pattern in τ: across y, along x (circle), derivatives wrt τ */
    real y = ZERO, y1 = ZERO, y2 = ZERO, x = ZERO, x1 = ZERO, x2 = ZERO;
    const int circle = c->shape == WT_WEAVE_CIRCLE, sine = c->shape == WT_WEAVE_SINE;
    if (piece % 2 == 0) { /* a move */
        const int m = piece / 2; /* 0: c→L, 1: L→c, 2: c→R, 3: R→c */
        if (loc > D) loc = D;
        const real u = loc / D;
        const int start_centre = (m % 2 == 0);
        const real dw_start = start_centre ? dc : (m == 1 ? dl : dr);
        const real dw_end = start_centre ? (m == 0 ? dl : dr) : dc;
        int st0, st1;
        if (circle) { st0 = dw_start > ZERO; st1 = dw_end > ZERO; }
        else if (sine) { st0 = start_centre && dc > ZERO; st1 = !start_centre && dc > ZERO; }
        else { st0 = start_centre ? dc > ZERO : 1; st1 = start_centre ? 1 : dc > ZERO; }
        real g, g1, g2;
        profile(u, st0, st1, rho, &g, &g1, &g2);
        if (circle || sine) {
            const real th = (real)m * HALF_PI + HALF_PI * g;
            const real th1 = HALF_PI * g1 / D, th2 = HALF_PI * g2 / (D * D);
            const real sn = WT_SIN(th), cs = WT_COS(th);
            y = A * sn; y1 = A * cs * th1; y2 = -A * sn * th1 * th1 + A * cs * th2;
            if (circle) { x = A * cs; x1 = -A * sn * th1; x2 = -A * cs * th1 * th1 - A * sn * th2; }
        } else {
            static const signed char ya[4] = { 0, 1, 0, -1 }, yb[4] = { 1, 0, -1, 0 };
            const real dy = (real)(yb[m] - ya[m]);
            y = A * ((real)ya[m] + dy * g); y1 = A * dy * g1 / D; y2 = A * dy * g2 / (D * D);
        }
    } else { /* a dwell: held */
        static const signed char yd[4] = { 1, 0, -1, 0 };
        y = A * (real)yd[piece / 2];
        if (circle) {
            /* angle held at π/2 (left), π (centre), 3π/2 (right), 2π (centre) */
            static const signed char xd[4] = { 0, -1, 0, 1 };
            x = A * (real)xd[piece / 2];
        }
    }
    /* height: up = H (y/A)² */
    const real Hh = c->height_m / (A * A);
    const real z = Hh * y * y, z1 = 2 * Hh * y * y1, z2 = 2 * Hh * (y1 * y1 + y * y2);
    /* to time */
    real r[3] = { x, y + c->bias_m, z }, r1[3] = { x1, y1, z1 }, r2[3] = { x2, y2, z2 };
    real rd[3], rdd[3];
    for (int i = 0; i < 3; ++i) {
        if (by_time) { rd[i] = r1[i]; rdd[i] = r2[i]; }
        else { rd[i] = r1[i] * sd; rdd[i] = r2[i] * sd * sd + r1[i] * sdd; }
    }
    /* envelope */
    real e = ONE, es = ZERO, ess = ZERO;
    if (c->ramp_m > ZERO) {
        const real ir = ONE / c->ramp_m;
        real a0, a1, a2, b0 = ONE, b1 = ZERO, b2 = ZERO;
        smoother(s * ir, &a0, &a1, &a2);
        a1 *= ir; a2 *= ir * ir;
        if (L > ZERO) {
            smoother((L - s) * ir, &b0, &b1, &b2);
            b1 *= -ir; b2 *= ir * ir;
        }
        e = a0 * b0;
        es = a1 * b0 + a0 * b1;
        ess = a2 * b0 + 2 * a1 * b1 + a0 * b2;
    }
    const real ed = es * sd, edd = ess * sd * sd + es * sdd;
    for (int i = 0; i < 3; ++i) {
        o->c[i] = e * r[i];
        o->dc[i] = ed * r[i] + e * rd[i];
        o->ddc[i] = edd * r[i] + 2 * ed * rd[i] + e * rdd[i];
    }
    o->envelope = e;
    return WT_OK;
}

static void cross3(real o[3], const real a[3], const real b[3])
{
    const real x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x; o[1] = y; o[2] = z;
}

wt_status WT_SFX(wt_weave_apply)(const WT_SFX(wt_seam_point) *pt, real sd, real sdd, const WOFF *off, real p[3],
                                 real v[3], real a[3])
{
    if (!pt || !p || !v || !a) return WT_E_ARG;
    if (!WT_ISFINITE(sd) || !WT_ISFINITE(sdd)) return WT_E_NONFINITE;
    if (!off) { /* no weave: the seam point's own motion (the terms below with c = 0) */
        for (int i = 0; i < 3; ++i) {
            p[i] = pt->p_m[i];
            v[i] = sd * pt->t[i];
            a[i] = sdd * pt->t[i] + sd * sd * pt->d2p[i];
        }
        return WT_OK;
    }
    real Rc[3], Rcd[3], Rcdd[3], w[3], wd[3];
    for (int i = 0; i < 3; ++i) {
        if (off) {
            Rc[i] = off->c[0] * pt->t[i] + off->c[1] * pt->us[i] + off->c[2] * pt->ns[i];
            Rcd[i] = off->dc[0] * pt->t[i] + off->dc[1] * pt->us[i] + off->dc[2] * pt->ns[i];
            Rcdd[i] = off->ddc[0] * pt->t[i] + off->ddc[1] * pt->us[i] + off->ddc[2] * pt->ns[i];
        } else {
            Rc[i] = ZERO; Rcd[i] = ZERO; Rcdd[i] = ZERO;
        }
        w[i] = sd * pt->dW[i];
        wd[i] = sdd * pt->dW[i] + sd * sd * pt->ddW[i];
    }
    real wxRc[3], wxRcd[3], wdxRc[3], wxwxRc[3];
    cross3(wxRc, w, Rc);
    cross3(wxRcd, w, Rcd);
    cross3(wdxRc, wd, Rc);
    cross3(wxwxRc, w, wxRc);
    for (int i = 0; i < 3; ++i) {
        p[i] = pt->p_m[i] + Rc[i];
        v[i] = sd * pt->t[i] + Rcd[i] + wxRc[i];
        a[i] = sdd * pt->t[i] + sd * sd * pt->d2p[i] + Rcdd[i] + 2 * wxRcd[i] + wdxRc[i] + wxwxRc[i];
    }
    return WT_OK;
}
