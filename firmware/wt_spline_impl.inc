/* wt_spline_impl.inc — template body of wt_spline.h (wt_spline_f32.c,
 * wt_spline_f64.c). Not a header. */
#include <stddef.h>
#include <stdint.h>

#include "wt_spline.h"

typedef WT_REAL real;
#define SPAN WT_SFX(wt_spline_span)
#define SJET WT_SFX(wt_spline_jet)
#define ZERO WT_C(0.0)
#define ONE WT_C(1.0)

/* 5-point Gauss–Legendre on [0, 1]: nodes and weights */
static const real gl_x[5] = { WT_C(0.04691007703066800), WT_C(0.2307653449471585), WT_C(0.5),
                              WT_C(0.7692346550528415), WT_C(0.9530899229693320) };
static const real gl_w[5] = { WT_C(0.1184634425280945), WT_C(0.2393143352496832), WT_C(0.2844444444444444),
                              WT_C(0.2393143352496832), WT_C(0.1184634425280945) };

static inline real dot3(const real a[3], const real b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static int finite_n(const real *a, int n)
{
    for (int i = 0; i < n; ++i)
        if (!WT_ISFINITE(a[i])) return 0;
    return 1;
}

/* |dp/dξ| at ξ */
static real speed_at(const SPAN *sp, real x)
{
    real d[3];
    for (int i = 0; i < 3; ++i)
        d[i] = sp->c[1][i] + x * (2 * sp->c[2][i] + x * (3 * sp->c[3][i] + x * (4 * sp->c[4][i] + x * 5 * sp->c[5][i])));
    return WT_SQRT(dot3(d, d));
}

real WT_SFX(wt_spline_arc)(const SPAN *sp, real xi)
{
    real acc = ZERO;
    for (int k = 0; k < 5; ++k) acc += gl_w[k] * speed_at(sp, xi * gl_x[k]);
    return xi * acc;
}

/* p and its ξ-derivatives P1…P4 at ξ */
static void derivs(const SPAN *sp, real x, real P[5][3])
{
    const real (*c)[3] = sp->c;
    for (int i = 0; i < 3; ++i) {
        P[0][i] = c[0][i] + x * (c[1][i] + x * (c[2][i] + x * (c[3][i] + x * (c[4][i] + x * c[5][i]))));
        P[1][i] = c[1][i] + x * (2 * c[2][i] + x * (3 * c[3][i] + x * (4 * c[4][i] + x * 5 * c[5][i])));
        P[2][i] = 2 * c[2][i] + x * (6 * c[3][i] + x * (12 * c[4][i] + x * 20 * c[5][i]));
        P[3][i] = 6 * c[3][i] + x * (24 * c[4][i] + x * 60 * c[5][i]);
        P[4][i] = 24 * c[4][i] + x * 120 * c[5][i];
    }
}

wt_status WT_SFX(wt_spline_check)(const SPAN *spans, uint32_t n, real *end_s)
{
    if (!spans || n == 0 || !end_s) return WT_E_ARG;
    real prev_end = ZERO, prev_p[3] = { ZERO, ZERO, ZERO };
    for (uint32_t j = 0; j < n; ++j) {
        const SPAN *sp = &spans[j];
        if (!finite_n(&sp->c[0][0], 18) || !finite_n(&sp->ang[0][0], 12) || !WT_ISFINITE(sp->s0_m) ||
            !WT_ISFINITE(sp->len_m))
            return WT_E_NONFINITE;
        const real L = WT_SFX(wt_spline_arc)(sp, ONE);
        if (!(sp->len_m > ZERO) || !(L > ZERO)) return WT_E_ARG;
        if (WT_FABS(L - sp->len_m) > WT_C(1e-4) * sp->len_m) return WT_E_ARG; /* not this span's length */
        real scale = WT_C(0.05);
        for (int i = 0; i < 3; ++i) scale = WT_FMAX(scale, WT_FABS(sp->c[0][i]));
        if (j > 0) {
            if (WT_FABS(sp->s0_m - prev_end) > WT_C(1e-4) * sp->len_m + WT_C(16.0) * WT_EPS * prev_end)
                return WT_E_ARG;
            for (int i = 0; i < 3; ++i)
                if (WT_FABS(sp->c[0][i] - prev_p[i]) > (WT_C(64.0) * WT_EPS + WT_C(1e-10)) * scale) return WT_E_ARG;
        }
        for (int i = 0; i < 3; ++i)
            prev_p[i] = sp->c[0][i] + sp->c[1][i] + sp->c[2][i] + sp->c[3][i] + sp->c[4][i] + sp->c[5][i];
        prev_end = sp->s0_m + sp->len_m;
    }
    *end_s = prev_end;
    return WT_OK;
}

wt_status WT_SFX(wt_unit_jet)(const real g[3], const real g1[3], const real g2[3], real n[3], real n1[3],
                              real n2[3])
{
    const real rho = WT_SQRT(dot3(g, g));
    if (!(rho > ZERO)) return WT_E_SINGULAR;
    const real ir = ONE / rho;
    for (int i = 0; i < 3; ++i) n[i] = g[i] * ir;
    const real r1 = dot3(n, g1);                 /* ρ' */
    for (int i = 0; i < 3; ++i) n1[i] = (g1[i] - n[i] * r1) * ir;
    const real r2 = dot3(n1, g1) + dot3(n, g2);  /* ρ'' */
    for (int i = 0; i < 3; ++i) n2[i] = (g2[i] - 2 * n1[i] * r1 - n[i] * r2) * ir;
    return WT_OK;
}

wt_status WT_SFX(wt_spline_eval)(const SPAN *spans, uint32_t n, real s, SJET *o)
{
    if (!spans || n == 0 || !o) return WT_E_ARG;
    if (!WT_ISFINITE(s)) return WT_E_NONFINITE;
    const real s_begin = spans[0].s0_m, s_end = spans[n - 1].s0_m + spans[n - 1].len_m;
    const real slack = WT_C(1e-6) * (s_end - s_begin) + WT_C(4.0) * WT_EPS * WT_FMAX(WT_FABS(s_end), WT_FABS(s_begin));
    if (s < s_begin - slack || s > s_end + slack) return WT_E_RANGE;
    /* the last span with s0 <= s: ⌈log₂ n⌉ rounds */
    uint32_t lo = 0, hi = n;
    while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (spans[mid].s0_m <= s) lo = mid;
        else hi = mid;
    }
    const SPAN *sp = &spans[lo];
    real sig = s - sp->s0_m;
    if (sig < ZERO) sig = ZERO;
    if (sig > sp->len_m) sig = sp->len_m;
    /* Newton on GL5(0, ξ) = σ */
    real x = sig / sp->len_m;
    const real tol = WT_C(8.0) * WT_EPS * (sp->len_m + WT_FABS(sp->s0_m));
    for (int it = 0; it < WT_SPLINE_NEWTON_MAX; ++it) {
        const real F = WT_SFX(wt_spline_arc)(sp, x) - sig;
        if (WT_FABS(F) <= tol) break;
        const real v = speed_at(sp, x);
        if (!(v > ZERO)) return WT_E_SINGULAR;
        x -= F / v;
        if (x < ZERO) x = ZERO;
        if (x > ONE) x = ONE;
    }
    real P[5][3];
    derivs(sp, x, P);
    const real v2 = dot3(P[1], P[1]);
    if (!(v2 > ZERO)) return WT_E_SINGULAR;
    const real v = WT_SQRT(v2), iv = ONE / v, iv2 = iv * iv, iv4 = iv2 * iv2, iv6 = iv4 * iv2, iv8 = iv4 * iv4;
    const real a = dot3(P[1], P[2]);
    const real au = dot3(P[2], P[2]) + dot3(P[1], P[3]);
    const real auu = 3 * dot3(P[2], P[3]) + dot3(P[1], P[4]);
    const real u1 = iv, u2 = -a * iv4;
    const real B = -au * iv4 + 4 * a * a * iv6;
    const real u3 = B * iv;
    const real Bu = -auu * iv4 + 12 * a * au * iv6 - 24 * a * a * a * iv8;
    const real u4 = (Bu - B * a * iv2) * iv2;
    const real u1s = u1 * u1;
    for (int i = 0; i < 3; ++i) {
        o->p[i] = P[0][i];
        o->d1[i] = P[1][i] * u1;
        o->d2[i] = P[2][i] * u1s + P[1][i] * u2;
        o->d3[i] = P[3][i] * u1s * u1 + 3 * P[2][i] * u1 * u2 + P[1][i] * u3;
        o->d4[i] = P[4][i] * u1s * u1s + 6 * P[3][i] * u1s * u2 + P[2][i] * (3 * u2 * u2 + 4 * u1 * u3) + P[1][i] * u4;
    }
    for (int k = 0; k < 2; ++k) {
        const real (*c)[2] = sp->ang;
        const real A0 = c[0][k] + x * (c[1][k] + x * (c[2][k] + x * (c[3][k] + x * (c[4][k] + x * c[5][k]))));
        const real A1 = c[1][k] + x * (2 * c[2][k] + x * (3 * c[3][k] + x * (4 * c[4][k] + x * 5 * c[5][k])));
        const real A2 = 2 * c[2][k] + x * (6 * c[3][k] + x * (12 * c[4][k] + x * 20 * c[5][k]));
        o->ang[k] = A0;
        o->dang[k] = A1 * u1;
        o->ddang[k] = A2 * u1s + A1 * u2;
    }
    o->span = lo;
    return WT_OK;
}
