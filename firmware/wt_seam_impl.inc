/* wt_seam_impl.inc — template body of wt_seam.h; instantiated by
 * wt_seam_f32.c and wt_seam_f64.c (see wt_real_f32.h). Not a header.
 * The mathematics is derived in docs/seams.md. */
#include <stddef.h>
#include <stdint.h>

#include "wt_linalg.h" /* wt_sincos */
#include "wt_seam.h"

typedef WT_REAL real;

#if WT_REAL_INSTANCE == 32
#define WS_POW powf
/* floor without a libm call for the per-cycle lookups (|x| < 2^23: exact) */
static inline float ws_floorf(float x)
{
    if (!(x > -8388608.0f && x < 8388608.0f)) return floorf(x);
    const float t = (float)(int32_t)x;
    return t > x ? t - 1.0f : t;
}
#define WS_FLOOR ws_floorf
#else
#define WS_POW pow
#define WS_FLOOR floor
#endif

#define SURF WT_SFX(wt_surface)
#define SDEF WT_SFX(wt_seam_def)
#define SEAM WT_SFX(wt_seam)
#define SPT WT_SFX(wt_seam_point)
#define SNODE WT_SFX(wt_seam_node)
#define SSEG WT_SFX(wt_seam_seg)
#define SMOT WT_SFX(wt_seam_motion)

#define ZERO WT_C(0.0)
#define ONE WT_C(1.0)
#define TWO_PI WT_C(6.283185307179586)
#define PI_R WT_C(3.141592653589793)

/* ------------------------------------------------------------ 3-vectors */
static inline void v_set(real o[3], real x, real y, real z) { o[0] = x; o[1] = y; o[2] = z; }
static inline void v_copy(real o[3], const real a[3]) { o[0] = a[0]; o[1] = a[1]; o[2] = a[2]; }
static inline void v_zero(real o[3]) { o[0] = ZERO; o[1] = ZERO; o[2] = ZERO; }
static inline real v_dot(const real a[3], const real b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline real v_norm(const real a[3]) { return WT_SQRT(v_dot(a, a)); }
static inline void v_add(real o[3], const real a[3], const real b[3])
{
    o[0] = a[0] + b[0]; o[1] = a[1] + b[1]; o[2] = a[2] + b[2];
}
static inline void v_sub(real o[3], const real a[3], const real b[3])
{
    o[0] = a[0] - b[0]; o[1] = a[1] - b[1]; o[2] = a[2] - b[2];
}
static inline void v_scale(real o[3], const real a[3], real k) { o[0] = a[0] * k; o[1] = a[1] * k; o[2] = a[2] * k; }
/* o = a + k·b */
static inline void v_axpy(real o[3], const real a[3], real k, const real b[3])
{
    o[0] = a[0] + k * b[0]; o[1] = a[1] + k * b[1]; o[2] = a[2] + k * b[2];
}
static inline void v_cross(real o[3], const real a[3], const real b[3])
{
    const real x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x; o[1] = y; o[2] = z;
}
/* Normalise in place; returns the old norm (0: left unchanged). */
static inline real v_unit(real a[3])
{
    const real n = v_norm(a);
    if (n > ZERO) v_scale(a, a, ONE / n);
    return n;
}
static inline int v_finite(const real *a, int n)
{
    for (int i = 0; i < n; ++i)
        if (!WT_ISFINITE(a[i])) return 0;
    return 1;
}
/* o = M·a, M row-major 3×3 */
static inline void m_mul(real o[3], const real M[9], const real a[3])
{
    const real x = M[0] * a[0] + M[1] * a[1] + M[2] * a[2];
    const real y = M[3] * a[0] + M[4] * a[1] + M[5] * a[2];
    const real z = M[6] * a[0] + M[7] * a[1] + M[8] * a[2];
    o[0] = x; o[1] = y; o[2] = z;
}
/* aᵀ M b */
static inline real m_form(const real M[9], const real a[3], const real b[3])
{
    real Mb[3];
    m_mul(Mb, M, b);
    return v_dot(a, Mb);
}
static inline real r_abs(real x) { return WT_FABS(x); }
static inline real r_max(real a, real b) { return a > b ? a : b; }
static inline real r_sgn(real x) { return x < ZERO ? -ONE : ONE; }

/* A unit vector ⊥ u (u unit): the one closest to `pref`, or to x / y. */
static void v_perp(real o[3], const real u[3], const real pref[3])
{
    real c[3];
    v_axpy(c, pref, -v_dot(pref, u), u);
    if (v_norm(c) < WT_C(1e-3)) {
        const real ex[3] = { ONE, ZERO, ZERO }, ey[3] = { ZERO, ONE, ZERO };
        const real *alt = r_abs(u[0]) < WT_C(0.9) ? ex : ey;
        v_axpy(c, alt, -v_dot(alt, u), u);
    }
    v_unit(c);
    v_copy(o, c);
}

#if WT_REAL_INSTANCE == 32
const char *wt_seam_kind_str(wt_seam_kind k)
{
    switch (k) {
    case WT_SEAM_LINE: return "line";
    case WT_SEAM_ARC: return "arc";
    case WT_SEAM_HELIX: return "helix";
    case WT_SEAM_CURVE: return "curve";
    case WT_SEAM_ISECT: return "intersect";
    case WT_SEAM_SADDLE: return "saddle";
    case WT_SEAM_PASSES: return "passes";
    case WT_SEAM_POINTS: return "points";
    case WT_SEAM_KIND_COUNT: break;
    }
    return "unknown";
}

const char *wt_surface_kind_str(wt_surface_kind k)
{
    switch (k) {
    case WT_SURF_PLANE: return "plane";
    case WT_SURF_SPHERE: return "sphere";
    case WT_SURF_CYLINDER: return "cylinder";
    case WT_SURF_CONE: return "cone";
    case WT_SURF_ELLIPSE: return "ellipse";
    case WT_SURF_SUPERELLIPSE: return "superellipse";
    case WT_SURF_CALLBACK: return "callback";
    case WT_SURF_KIND_COUNT: break;
    }
    return "unknown";
}
#endif

/* ================================================================ surfaces */

/* Everything a traced point needs from one surface, with the rows normalised
 * by 1/|∇φ| at the point (a constant factor: the zero set and the derivative
 * identities are unchanged). Hd, Hdd: first and second directional
 * derivatives of the Hessian along t (zero for quadrics). */
typedef struct {
    real f, gn;           /* φ and |∇φ| (raw) */
    real g[3], H[9], Hd[9], Hdd[9];
} sjet;

static wt_status surf_check(const SURF *sf)
{
    if (!v_finite(sf->p_m, 3) || !v_finite(sf->dir, 3) || !WT_ISFINITE(sf->radius_m) ||
        !WT_ISFINITE(sf->half_angle_rad) || !v_finite(sf->semi_m, 2) || !WT_ISFINITE(sf->rot_rad) ||
        !WT_ISFINITE(sf->exponent) || !WT_ISFINITE(sf->fd_step_m))
        return WT_E_NONFINITE;
    switch (sf->kind) {
    case WT_SURF_PLANE:
        if (v_norm(sf->dir) <= ZERO) return WT_E_ARG;
        return WT_OK;
    case WT_SURF_SPHERE:
        return sf->radius_m > ZERO ? WT_OK : WT_E_ARG;
    case WT_SURF_CYLINDER:
        return (sf->radius_m > ZERO && v_norm(sf->dir) > ZERO) ? WT_OK : WT_E_ARG;
    case WT_SURF_CONE:
        return (sf->half_angle_rad > ZERO && sf->half_angle_rad < WT_C(1.5707963267948966) && v_norm(sf->dir) > ZERO)
                   ? WT_OK : WT_E_ARG;
    case WT_SURF_ELLIPSE:
        return (sf->semi_m[0] > ZERO && sf->semi_m[1] > ZERO) ? WT_OK : WT_E_ARG;
    case WT_SURF_SUPERELLIPSE:
        return (sf->semi_m[0] > ZERO && sf->semi_m[1] > ZERO && sf->exponent >= WT_C(4.0) &&
                sf->exponent <= WT_C(32.0)) ? WT_OK : WT_E_ARG;
    case WT_SURF_CALLBACK:
        return (sf->fn != NULL && sf->fd_step_m >= ZERO) ? WT_OK : WT_E_ARG;
    case WT_SURF_KIND_COUNT: break;
    }
    return WT_E_ARG;
}

static void surf_zero(SURF *sf)
{
    unsigned char *b = (unsigned char *)sf;
    for (size_t i = 0; i < sizeof *sf; ++i) b[i] = 0;
}

/* The plane n·x = d (n unit). */
static void surf_plane(SURF *sf, const real n[3], real d)
{
    surf_zero(sf);
    sf->kind = WT_SURF_PLANE;
    v_copy(sf->dir, n);
    v_scale(sf->p_m, n, d);
}

/* Normalise the direction fields of a checked surface (in place). */
static void surf_normalise(SURF *sf)
{
    if (sf->kind == WT_SURF_PLANE || sf->kind == WT_SURF_CYLINDER || sf->kind == WT_SURF_CONE) v_unit(sf->dir);
}

/* In-plane coordinates for the extruded shapes: X = c·dx + s·dy, Y = −s·dx + c·dy. */
static inline void plane_xy(const SURF *sf, const real x[3], real *X, real *Y, real *c, real *s)
{
    *c = WT_COS(sf->rot_rad);
    *s = WT_SIN(sf->rot_rad);
    const real dx = x[0] - sf->p_m[0], dy = x[1] - sf->p_m[1];
    *X = *c * dx + *s * dy;
    *Y = -*s * dx + *c * dy;
}

/* Local (X, Y) gradient/Hessian → workpiece (x, y); z entries zero. */
static void rot_back(real c, real s, const real gl[2], const real Hl[3] /* XX, YY, XY */, real g[3], real H[9])
{
    /* x = c X − s Y, y = s X + c Y  ⇒  ∂/∂x = c ∂X − s ∂Y … (R = [[c,−s],[s,c]], g = R gl, H = R Hl Rᵀ) */
    g[0] = c * gl[0] - s * gl[1];
    g[1] = s * gl[0] + c * gl[1];
    g[2] = ZERO;
    const real a = Hl[0], d = Hl[1], b = Hl[2];
    const real h00 = c * c * a - 2 * c * s * b + s * s * d;
    const real h11 = s * s * a + 2 * c * s * b + c * c * d;
    const real h01 = c * s * a + (c * c - s * s) * b - c * s * d;
    H[0] = h00; H[1] = h01; H[2] = ZERO;
    H[3] = h01; H[4] = h11; H[5] = ZERO;
    H[6] = ZERO; H[7] = ZERO; H[8] = ZERO;
}

/* φ, ∇φ, and (if H != NULL) the Hessian; raw, not normalised. Built-ins
 * never fail; callbacks may. */
static wt_status surf_raw(const SURF *sf, const real x[3], real *f, real g[3], real H[9])
{
    real d[3];
    wt_status st = WT_OK;
    switch (sf->kind) {
    case WT_SURF_PLANE:
        v_sub(d, x, sf->p_m);
        *f = v_dot(sf->dir, d);
        v_copy(g, sf->dir);
        if (H)
            for (int i = 0; i < 9; ++i) H[i] = ZERO;
        break;
    case WT_SURF_SPHERE: {
        const real iR = ONE / sf->radius_m;
        v_sub(d, x, sf->p_m);
        *f = WT_C(0.5) * (v_dot(d, d) - sf->radius_m * sf->radius_m) * iR;
        v_scale(g, d, iR);
        if (H)
            for (int i = 0; i < 9; ++i) H[i] = (i % 4 == 0) ? iR : ZERO;
        break;
    }
    case WT_SURF_CYLINDER: {
        const real iR = ONE / sf->radius_m;
        v_sub(d, x, sf->p_m);
        real dp[3];
        v_axpy(dp, d, -v_dot(d, sf->dir), sf->dir);
        *f = WT_C(0.5) * (v_dot(dp, dp) - sf->radius_m * sf->radius_m) * iR;
        v_scale(g, dp, iR);
        if (H)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    H[3 * r + c] = ((r == c) ? iR : ZERO) - sf->dir[r] * sf->dir[c] * iR;
        break;
    }
    case WT_SURF_CONE: {
        const real c2 = WT_COS(sf->half_angle_rad) * WT_COS(sf->half_angle_rad);
        v_sub(d, x, sf->p_m);
        const real da = v_dot(d, sf->dir);
        *f = v_dot(d, d) * c2 - da * da;
        for (int i = 0; i < 3; ++i) g[i] = 2 * c2 * d[i] - 2 * da * sf->dir[i];
        if (H)
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    H[3 * r + c] = ((r == c) ? 2 * c2 : ZERO) - 2 * sf->dir[r] * sf->dir[c];
        break;
    }
    case WT_SURF_ELLIPSE: {
        real X, Y, c, s;
        plane_xy(sf, x, &X, &Y, &c, &s);
        const real ia2 = ONE / (sf->semi_m[0] * sf->semi_m[0]), ib2 = ONE / (sf->semi_m[1] * sf->semi_m[1]);
        *f = X * X * ia2 + Y * Y * ib2 - ONE;
        const real gl[2] = { 2 * X * ia2, 2 * Y * ib2 }, Hl[3] = { 2 * ia2, 2 * ib2, ZERO };
        real Ht[9];
        rot_back(c, s, gl, Hl, g, Ht);
        if (H)
            for (int i = 0; i < 9; ++i) H[i] = Ht[i];
        break;
    }
    case WT_SURF_SUPERELLIPSE: {
        real X, Y, c, s;
        plane_xy(sf, x, &X, &Y, &c, &s);
        const real n = sf->exponent, a = sf->semi_m[0], b = sf->semi_m[1];
        const real u = X / a, v = Y / b, au = r_abs(u), av = r_abs(v);
        const real pu = WS_POW(au, n - 2), pv = WS_POW(av, n - 2); /* |u|^(n−2) */
        *f = pu * au * au + pv * av * av - ONE;
        const real gl[2] = { n * pu * u / a, n * pv * v / b };
        const real Hl[3] = { n * (n - 1) * pu / (a * a), n * (n - 1) * pv / (b * b), ZERO };
        real Ht[9];
        rot_back(c, s, gl, Hl, g, Ht);
        if (H)
            for (int i = 0; i < 9; ++i) H[i] = Ht[i];
        break;
    }
    case WT_SURF_CALLBACK: {
        real Hs[9];
        st = sf->fn(sf->ctx, x, f, g, H ? H : Hs);
        if (st != WT_OK) return st;
        if (!WT_ISFINITE(*f) || !v_finite(g, 3) || (H && !v_finite(H, 9))) return WT_E_NONFINITE;
        break;
    }
    case WT_SURF_KIND_COUNT:
    default:
        return WT_E_ARG;
    }
    if (sf->flip) {
        *f = -*f;
        v_scale(g, g, -ONE);
        if (H)
            for (int i = 0; i < 9; ++i) H[i] = -H[i];
    }
    return st;
}

/* Directional derivatives of the Hessian along unit t at x, scaled by k
 * (= 1/|∇φ| at x, as j->H already is): Hd = dH/dt, Hdd = d²H/dt². Zero for
 * the quadrics, analytic for the superellipse, central differences of the
 * Hessian for callbacks (2 more calls). */
static wt_status surf_dd(const SURF *sf, const real x[3], const real t[3], real k, sjet *j)
{
    for (int i = 0; i < 9; ++i) { j->Hd[i] = ZERO; j->Hdd[i] = ZERO; }
    if (sf->kind == WT_SURF_SUPERELLIPSE) {
        real X, Y, c, s;
        plane_xy(sf, x, &X, &Y, &c, &s);
        const real n = sf->exponent, a = sf->semi_m[0], b = sf->semi_m[1];
        const real u = X / a, v = Y / b, au = r_abs(u), av = r_abs(v);
        const real qu = WS_POW(au, n - 4), qv = WS_POW(av, n - 4); /* n >= 4: finite */
        const real tX = c * t[0] + s * t[1], tY = -s * t[0] + c * t[1];
        const real k3 = n * (n - 1) * (n - 2), k4 = k3 * (n - 3);
        /* ∂³φ/∂X³ = k3 |u|^(n−3) sgn(u) / a³ = k3 |u|^(n−4) u / a³ */
        const real TX = k3 * qu * u / (a * a * a), TY = k3 * qv * v / (b * b * b);
        const real QX = k4 * qu / (a * a * a * a), QY = k4 * qv / (b * b * b * b);
        const real g0[2] = { ZERO, ZERO };
        const real Hd_l[3] = { TX * tX, TY * tY, ZERO }, Hdd_l[3] = { QX * tX * tX, QY * tY * tY, ZERO };
        real gd[3];
        rot_back(c, s, g0, Hd_l, gd, j->Hd);
        rot_back(c, s, g0, Hdd_l, gd, j->Hdd);
        const real ks = sf->flip ? -k : k;
        for (int i = 0; i < 9; ++i) { j->Hd[i] *= ks; j->Hdd[i] *= ks; }
    } else if (sf->kind == WT_SURF_CALLBACK) {
        const real h = sf->fd_step_m > ZERO ? sf->fd_step_m : (WT_REAL_INSTANCE == 32 ? WT_C(1e-3) : WT_C(1e-4));
        real xp[3], xm[3], fp, fm, gp[3], gm[3], Hp[9], Hm[9];
        v_axpy(xp, x, h, t);
        v_axpy(xm, x, -h, t);
        wt_status st = surf_raw(sf, xp, &fp, gp, Hp);
        if (st == WT_OK) st = surf_raw(sf, xm, &fm, gm, Hm);
        if (st != WT_OK) return st;
        for (int i = 0; i < 9; ++i) {
            j->Hd[i] = (Hp[i] - Hm[i]) * k / (2 * h);
            j->Hdd[i] = ((Hp[i] + Hm[i]) * k - 2 * j->H[i]) / (h * h);
        }
    }
    return WT_OK;
}

wt_status WT_SFX(wt_surface_eval)(const SURF *sf, const real x[3], real *f, real g[3], real H[9])
{
    if (!sf || !x || !f || !g || !H) return WT_E_ARG;
    if (!v_finite(x, 3)) return WT_E_NONFINITE;
    wt_status st = surf_check(sf);
    if (st != WT_OK) return st;
    SURF c = *sf;
    surf_normalise(&c);
    return surf_raw(&c, x, f, g, H);
}

/* ===================================================== jets and the frame */

/* What a seam kind provides at one point, workpiece frame. */
typedef struct {
    real p[3], d1[3], d2[3], d3[3], d4[3]; /* p and d^k p/ds^k, |d1| = 1 */
    int planar;
    real bfix[3];                          /* planar: the fixed e_B */
    real n[3], n1[3], n2[3];               /* reference normal ns and d/ds, d²/ds² */
    int has2;
    real m[3], m1[3], m2[3];               /* second surface normal, for the corner */
} jet;

/* Unit-vector jet of a gradient field along the curve: n = g/|g| with
 * g' = H t, g'' = H x'' + Hd t (any constant scale of g cancels). */
static void normal_jet(const sjet *s, const real t[3], const real x2[3], real n[3], real n1[3], real n2[3])
{
    real g1[3], g2[3], a[3];
    m_mul(g1, s->H, t);
    m_mul(g2, s->H, x2);
    m_mul(a, s->Hd, t);
    v_add(g2, g2, a);
    v_copy(n, s->g); /* ρ = |g| = 1: surf_jet normalised g, H, Hd at the point */
    const real r1 = v_dot(n, g1);
    v_axpy(n1, g1, -r1, n);
    const real r2 = v_dot(n1, g1) + v_dot(n, g2);
    for (int i = 0; i < 3; ++i) n2[i] = g2[i] - 2 * n1[i] * r1 - n[i] * r2;
}

/* Assemble the world point from a jet. side: ±1. */
static void assemble(const SEAM *sm, const jet *J, real s, real side, int is_link, uint32_t seg, SPT *o)
{
    real t[3], nF[3], bF[3], kap, tau, dk, dt;
    v_copy(t, J->d1);
    v_unit(t);
    /* torch reference W = [t us ns] */
    real ns[3], us[3];
    v_axpy(ns, J->n, -v_dot(J->n, t), t);
    v_unit(ns);
    v_cross(us, ns, t);
    if (J->planar) {
        v_axpy(bF, J->bfix, -v_dot(J->bfix, t), t);
        v_unit(bF);
        v_cross(nF, bF, t);
        kap = v_dot(J->d2, nF);
        dk = v_dot(J->d3, nF);
        tau = ZERO;
        dt = ZERO;
    } else {
        kap = v_norm(J->d2);
        if (kap > WT_EPS * WT_C(1000.0)) {
            v_scale(nF, J->d2, ONE / kap);
            v_cross(bF, t, nF);
            tau = v_dot(bF, J->d3) / kap;
            dk = v_dot(nF, J->d3);
            dt = (v_dot(bF, J->d4) - 2 * tau * dk) / kap;
        } else { /* fallback: fixed reference */
            v_copy(nF, us);
            v_copy(bF, ns);
            tau = ZERO;
            dk = v_dot(nF, J->d3);
            dt = ZERO;
        }
    }
    /* Darboux vector of W: Ω = a t + b us + c ns, a = −ns'·us, b = −t'·ns, c = t'·us */
    real u1[3], u2[3], tmp[3];
    v_cross(u1, J->n1, t);
    v_cross(tmp, ns, J->d2);
    v_add(u1, u1, tmp); /* us' = ns'×t + ns×t' */
    v_cross(u2, J->n2, t);
    v_cross(tmp, J->n1, J->d2);
    v_axpy(u2, u2, 2, tmp);
    v_cross(tmp, ns, J->d3);
    v_add(u2, u2, tmp); /* us'' = ns''×t + 2ns'×t' + ns×t'' */
    const real a = -v_dot(J->n1, us), b = -v_dot(J->d2, ns), c = v_dot(J->d2, us);
    const real a1 = -v_dot(J->n2, us) - v_dot(J->n1, u1);
    const real b1 = -v_dot(J->d3, ns) - v_dot(J->d2, J->n1);
    const real c1 = v_dot(J->d3, us) + v_dot(J->d2, u1);
    real W[3], dW[3];
    for (int i = 0; i < 3; ++i) {
        W[i] = a * t[i] + b * us[i] + c * ns[i];
        dW[i] = a1 * t[i] + a * J->d2[i] + b1 * us[i] + b * u1[i] + c1 * ns[i] + c * J->n1[i];
    }
    /* corner between the two surface normals */
    real cor = ZERO, dcor = ZERO, ddcor = ZERO;
    if (J->has2) {
        real cr[3];
        v_cross(cr, J->n, J->m);
        const real sb = v_norm(cr), cb = v_dot(J->n, J->m);
        cor = WT_ATAN2(sb, cb);
        const real c1d = v_dot(J->n1, J->m) + v_dot(J->n, J->m1);
        const real c2d = v_dot(J->n2, J->m) + 2 * v_dot(J->n1, J->m1) + v_dot(J->n, J->m2);
        const real sbs = r_max(sb, WT_C(1e-6));
        dcor = -c1d / sbs;
        ddcor = -(c2d + cb * dcor * dcor) / sbs;
    }
    /* to the world */
    const real *Rw = sm->Rw;
    o->s_m = s;
    m_mul(o->p_m, Rw, J->p);
    v_add(o->p_m, o->p_m, sm->pw);
    m_mul(o->t, Rw, t);
    m_mul(o->n, Rw, nF);
    m_mul(o->b, Rw, bF);
    m_mul(o->d2p, Rw, J->d2);
    m_mul(o->d3p, Rw, J->d3);
    m_mul(o->ns, Rw, ns);
    m_mul(o->us, Rw, us);
    m_mul(o->dW, Rw, W);
    m_mul(o->ddW, Rw, dW);
    o->kappa_per_m = kap;
    o->tau_per_m = tau;
    o->dkappa_per_m2 = dk;
    o->dtau_per_m2 = dt;
    o->side = side;
    o->corner_rad = cor;
    o->dcorner = dcor;
    o->ddcorner = ddcor;
    o->has_corner = (uint8_t)(J->has2 ? 1 : 0);
    o->is_link = (uint8_t)(is_link ? 1 : 0);
    o->segment = (uint16_t)seg;
    for (int i = 0; i < 2; ++i) { o->taught_rad[i] = ZERO; o->dtaught[i] = ZERO; o->ddtaught[i] = ZERO; }
}

/* ============================================================ analytic */

static void jet_clear(jet *J)
{
    v_zero(J->d2); v_zero(J->d3); v_zero(J->d4);
    v_zero(J->n1); v_zero(J->n2);
    v_zero(J->m); v_zero(J->m1); v_zero(J->m2);
    J->has2 = 0;
    J->planar = 0;
}

static void line_jet(const SEAM *sm, real s, jet *J)
{
    jet_clear(J);
    v_axpy(J->p, sm->a_c, s, sm->a_e0);
    v_copy(J->d1, sm->a_e0);
    J->planar = 1;
    v_copy(J->bfix, sm->a_k);
    v_copy(J->n, sm->a_k);
}

static void arc_jet(const SEAM *sm, real s, jet *J)
{
    jet_clear(J);
    const real R = sm->a_R, sg = sm->a_sgn, th = sm->a_th0 + sg * s / R;
    real c, sn;
    WT_SINCOS(th, &sn, &c);
    real rad[3], tan_[3];
    for (int i = 0; i < 3; ++i) {
        rad[i] = c * sm->a_e0[i] + sn * sm->a_e1[i];
        tan_[i] = -sn * sm->a_e0[i] + c * sm->a_e1[i];
    }
    v_axpy(J->p, sm->a_c, R, rad);
    v_scale(J->d1, tan_, sg);
    v_scale(J->d2, rad, -ONE / R);
    v_scale(J->d3, J->d1, -ONE / (R * R));
    v_scale(J->d4, J->d2, -ONE / (R * R));
    J->planar = 1;
    v_copy(J->bfix, sm->a_k);
    v_copy(J->n, sm->a_k);
}

static void helix_jet(const SEAM *sm, real s, jet *J)
{
    jet_clear(J);
    const WT_SFX(wt_seam_helix_def) *hd = &sm->def.u.helix;
    const real R = hd->radius_m, c = sm->h_c, h = sm->h_h, w = sm->h_w;
    const real ph = hd->start_rad + s / w;
    real cp, sp;
    WT_SINCOS(ph, &sp, &cp);
    const real w2 = w * w, w3 = w2 * w, w4 = w2 * w2;
    v_set(J->p, R * cp - hd->l_m[0], c * ph - hd->l_m[1], h * R * sp - hd->l_m[2]);
    v_set(J->d1, -R * sp / w, c / w, h * R * cp / w);
    v_set(J->d2, -R * cp / w2, ZERO, -h * R * sp / w2);
    v_set(J->d3, R * sp / w3, ZERO, -h * R * cp / w3);
    v_set(J->d4, R * cp / w4, ZERO, h * R * sp / w4);
    /* ns = outward radial = −e_N */
    v_set(J->n, cp, ZERO, h * sp);
    v_set(J->n1, -sp / w, ZERO, h * cp / w);
    v_set(J->n2, -cp / w2, ZERO, -h * sp / w2);
}

/* ============================================================== tracing */

/* The two surfaces of segment `seg`. */
static void seg_surfaces(const SEAM *sm, uint32_t seg, SURF *plane_tmp, const SURF **s1, const SURF **s2)
{
    *s1 = &sm->s1;
    if (sm->def.kind == WT_SEAM_PASSES) {
        const SSEG *g = &sm->seg[seg];
        surf_plane(plane_tmp, g->plane_n, g->plane_d);
        *s2 = plane_tmp;
    } else {
        *s2 = &sm->s2;
    }
}

/* Unit tangent field dir·(ĝ2 × ĝ1)/|ĝ2 × ĝ1| (one square root, one divide). */
static wt_status tangent_at(const SURF *s1, const SURF *s2, int dir, const real x[3], real t[3])
{
    real f1, f2, g1[3], g2[3];
    wt_status st = surf_raw(s1, x, &f1, g1, NULL);
    if (st == WT_OK) st = surf_raw(s2, x, &f2, g2, NULL);
    if (st != WT_OK) return st;
    const real q1 = v_dot(g1, g1), q2 = v_dot(g2, g2);
    if (!(q1 > WT_EPS * WT_EPS) || !(q2 > WT_EPS * WT_EPS)) return WT_E_SINGULAR;
    v_cross(t, g2, g1);
    const real qt = v_dot(t, t);
    if (!(qt > WT_C(1e-8) * q1 * q2)) return WT_E_SINGULAR; /* surfaces tangent (< 0.006°) */
    v_scale(t, t, (dir < 0 ? -ONE : ONE) / WT_SQRT(qt));
    return WT_OK;
}

/* One classical RK4 step of length h along the tangent field. */
static wt_status rk4(const SURF *s1, const SURF *s2, int dir, const real x0[3], real h, real x[3])
{
    real k1[3], k2[3], k3[3], k4[3], y[3];
    wt_status st = tangent_at(s1, s2, dir, x0, k1);
    if (st != WT_OK) return st;
    v_axpy(y, x0, h / 2, k1);
    if ((st = tangent_at(s1, s2, dir, y, k2)) != WT_OK) return st;
    v_axpy(y, x0, h / 2, k2);
    if ((st = tangent_at(s1, s2, dir, y, k3)) != WT_OK) return st;
    v_axpy(y, x0, h, k3);
    if ((st = tangent_at(s1, s2, dir, y, k4)) != WT_OK) return st;
    for (int i = 0; i < 3; ++i) x[i] = x0[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return WT_OK;
}

/* Newton onto both surfaces (minimum-norm step, normalised rows), at most
 * WT_SEAM_NEWTON_MAX steps. Success when the residual is within tol (or 8·tol
 * after the last step). */
static wt_status correct(const SURF *s1, const SURF *s2, real tol, real x[3])
{
    for (int it = 0; it <= WT_SEAM_NEWTON_MAX; ++it) {
        real f1, f2, g1[3], g2[3];
        wt_status st = surf_raw(s1, x, &f1, g1, NULL);
        if (st == WT_OK) st = surf_raw(s2, x, &f2, g2, NULL);
        if (st != WT_OK) return st;
        const real n1 = v_norm(g1), n2 = v_norm(g2);
        if (!(n1 > WT_EPS) || !(n2 > WT_EPS)) return WT_E_SINGULAR;
        const real r1 = f1 / n1, r2 = f2 / n2;
        const real res = r_max(r_abs(r1), r_abs(r2));
        if (!WT_ISFINITE(res)) return WT_E_NONFINITE;
        if (res <= tol) return WT_OK;
        if (it == WT_SEAM_NEWTON_MAX) return res <= 8 * tol ? WT_OK : WT_E_NOT_CONVERGED;
        v_scale(g1, g1, ONE / n1);
        v_scale(g2, g2, ONE / n2);
        const real c = v_dot(g1, g2), den = ONE - c * c;
        if (!(den > WT_C(1e-8))) return WT_E_SINGULAR;
        const real al = (r1 - c * r2) / den, be = (r2 - c * r1) / den;
        for (int i = 0; i < 3; ++i) x[i] -= al * g1[i] + be * g2[i];
    }
    return WT_E_NOT_CONVERGED;
}

/* Cramer: solve [r0; r1; r2]·x = b. */
static int solve3(const real r0[3], const real r1[3], const real r2[3], const real b[3], real x[3])
{
    real c12[3], c20[3], c01[3];
    v_cross(c12, r1, r2);
    v_cross(c20, r2, r0);
    v_cross(c01, r0, r1);
    const real det = v_dot(r0, c12);
    const real scale = v_norm(r0) * v_norm(r1) * v_norm(r2);
    if (!(r_abs(det) > WT_C(1e-10) * scale) || !(scale > ZERO)) return -1;
    for (int i = 0; i < 3; ++i) x[i] = (b[0] * c12[i] + b[1] * c20[i] + b[2] * c01[i]) / det;
    return 0;
}

/* Levenberg–Marquardt projection of x onto m (2 or 3) surfaces: min ½Σφi²,
 * success when max |φi|/|∇φi| <= tol. ≤ 60 iterations. */
static wt_status lm_project(const SURF *const *sf, int m, real tol, real scale, real x[3])
{
    real lam = WT_C(1e-3);
    real f[3], g[3][3];
    real cost = ZERO, grad_cos = ONE;
    wt_status st;
    for (int i = 0; i < m; ++i)
        if ((st = surf_raw(sf[i], x, &f[i], g[i], NULL)) != WT_OK) return st;
    for (int i = 0; i < m; ++i) cost += f[i] * f[i];
    for (int it = 0; it < 60; ++it) {
        real res = ZERO;
        for (int i = 0; i < m; ++i) {
            const real gn = v_norm(g[i]);
            if (!(gn > WT_EPS)) { res = -ONE; break; }
            res = r_max(res, r_abs(f[i]) / gn);
        }
        if (res >= ZERO && res <= tol) return WT_OK;
        /* A = J Jᵀ + λ·tr/m·I, y = A⁻¹ f, Δx = −Jᵀ y */
        real A[9], tr = ZERO;
        for (int i = 0; i < m; ++i)
            for (int k = 0; k < m; ++k) A[3 * i + k] = v_dot(g[i], g[k]);
        for (int i = 0; i < m; ++i) tr += A[4 * i];
        if (!(tr > ZERO)) return WT_E_SINGULAR;
        real gJ[3] = { ZERO, ZERO, ZERO }; /* Jᵀf: gradient of the cost */
        for (int i = 0; i < m; ++i) v_axpy(gJ, gJ, f[i], g[i]);
        grad_cos = v_norm(gJ) / (WT_SQRT(tr) * WT_SQRT(cost) + WT_EPS);
        real y[3] = { ZERO, ZERO, ZERO };
        const real mu = lam * tr / (real)m;
        if (m == 2) {
            const real a = A[0] + mu, b = A[1], d = A[4] + mu, det = a * d - b * b;
            if (!(det > ZERO)) { lam *= 10; continue; }
            y[0] = (d * f[0] - b * f[1]) / det;
            y[1] = (a * f[1] - b * f[0]) / det;
        } else {
            real r0[3] = { A[0] + mu, A[1], A[2] }, r1[3] = { A[3], A[4] + mu, A[5] },
                 r2[3] = { A[6], A[7], A[8] + mu };
            if (solve3(r0, r1, r2, f, y)) { lam *= 10; continue; }
        }
        real dx[3] = { ZERO, ZERO, ZERO }, xn[3];
        for (int i = 0; i < m; ++i) v_axpy(dx, dx, -y[i], g[i]);
        if (v_norm(dx) <= 4 * WT_EPS * scale) break; /* no progress possible */
        v_add(xn, x, dx);
        real fn[3], gnw[3][3], cn = ZERO;
        int ok = 1;
        for (int i = 0; i < m && ok; ++i)
            if (surf_raw(sf[i], xn, &fn[i], gnw[i], NULL) != WT_OK) ok = 0;
        if (ok)
            for (int i = 0; i < m; ++i) cn += fn[i] * fn[i];
        if (ok && WT_ISFINITE(cn) && cn < cost) {
            v_copy(x, xn);
            for (int i = 0; i < m; ++i) { f[i] = fn[i]; v_copy(g[i], gnw[i]); }
            cost = cn;
            lam = r_max(lam / 10, WT_C(1e-12));
        } else {
            lam *= 10;
            if (lam > WT_C(1e12)) break;
        }
    }
    real res = ZERO;
    for (int i = 0; i < m; ++i) {
        const real gn = v_norm(g[i]);
        if (!(gn > WT_EPS)) return WT_E_SINGULAR;
        res = r_max(res, r_abs(f[i]) / gn);
    }
    if (res <= 8 * tol) return WT_OK;
    /* at a least-squares point with φ ≠ 0 the cost gradient vanishes */
    return grad_cos < WT_C(1e-2) ? WT_E_NO_INTERSECTION : WT_E_NOT_CONVERGED;
}

/* Corrector and jets in one pass: evaluate both surfaces (φ, ∇φ, H) at x;
 * while the residual exceeds tol take a Newton step (minimum-norm, normalised
 * rows, ≤ WT_SEAM_NEWTON_MAX; success within 8·tol after the last); then the
 * jets of the curve at the corrected x from the same evaluations. */
static wt_status correct_jet(const SURF *s1, const SURF *s2, int dir, real tol, real x[3], jet *J)
{
    sjet a, b;
    wt_status st;
    for (int it = 0;; ++it) {
        if ((st = surf_raw(s1, x, &a.f, a.g, a.H)) != WT_OK) return st;
        if ((st = surf_raw(s2, x, &b.f, b.g, b.H)) != WT_OK) return st;
        a.gn = v_norm(a.g);
        b.gn = v_norm(b.g);
        if (!(a.gn > WT_EPS) || !(b.gn > WT_EPS)) return WT_E_SINGULAR;
        const real r1 = a.f / a.gn, r2 = b.f / b.gn, res = r_max(r_abs(r1), r_abs(r2));
        if (!WT_ISFINITE(res)) return WT_E_NONFINITE;
        if (res <= tol) break;
        if (it == WT_SEAM_NEWTON_MAX) {
            if (res <= 8 * tol) break;
            return WT_E_NOT_CONVERGED;
        }
        real u1[3], u2[3];
        v_scale(u1, a.g, ONE / a.gn);
        v_scale(u2, b.g, ONE / b.gn);
        const real c = v_dot(u1, u2), den = ONE - c * c;
        if (!(den > WT_C(1e-8))) return WT_E_SINGULAR;
        const real al = (r1 - c * r2) / den, be = (r2 - c * r1) / den;
        for (int i = 0; i < 3; ++i) x[i] -= al * u1[i] + be * u2[i];
    }
    const real k1 = ONE / a.gn, k2 = ONE / b.gn;
    v_scale(a.g, a.g, k1);
    v_scale(b.g, b.g, k2);
    for (int i = 0; i < 9; ++i) { a.H[i] *= k1; b.H[i] *= k2; }
    real t[3];
    v_cross(t, b.g, a.g);
    const real qt = v_dot(t, t);
    if (!(qt > WT_C(1e-8))) return WT_E_SINGULAR; /* surfaces tangent */
    v_scale(t, t, (dir < 0 ? -ONE : ONE) / WT_SQRT(qt));
    if ((st = surf_dd(s1, x, t, k1, &a)) != WT_OK) return st;
    if ((st = surf_dd(s2, x, t, k2, &b)) != WT_OK) return st;
    jet_clear(J);
    v_copy(J->p, x);
    v_copy(J->d1, t);
    const real *g1 = a.g, *g2 = b.g;
    /* one inverse of [ĝ1; ĝ2; t] (unit rows) for the three right-hand sides:
     * M⁻¹ = [ĝ2×t, t×ĝ1, ĝ1×ĝ2]/det */
    real c0[3], c1[3], c2[3], rhs[3];
    v_cross(c0, g2, t);
    v_cross(c1, t, g1);
    v_cross(c2, g1, g2);
    const real det = v_dot(g1, c0);
    if (!(r_abs(det) > WT_C(1e-8))) return WT_E_SINGULAR;
    const real idet = ONE / det;
#define SOLVE(out) for (int i_ = 0; i_ < 3; ++i_) (out)[i_] = (rhs[0] * c0[i_] + rhs[1] * c1[i_] + rhs[2] * c2[i_]) * idet
    /* x'' (eq. 25) */
    rhs[0] = -m_form(a.H, t, t);
    rhs[1] = -m_form(b.H, t, t);
    rhs[2] = ZERO;
    SOLVE(J->d2);
    const real *x2 = J->d2;
    /* x''' */
    rhs[0] = -3 * m_form(a.H, t, x2) - m_form(a.Hd, t, t);
    rhs[1] = -3 * m_form(b.H, t, x2) - m_form(b.Hd, t, t);
    rhs[2] = -v_dot(x2, x2);
    SOLVE(J->d3);
    const real *x3 = J->d3;
    /* x'''' */
    rhs[0] = -4 * m_form(a.H, t, x3) - 3 * m_form(a.H, x2, x2) - 6 * m_form(a.Hd, t, x2) - m_form(a.Hdd, t, t);
    rhs[1] = -4 * m_form(b.H, t, x3) - 3 * m_form(b.H, x2, x2) - 6 * m_form(b.Hd, t, x2) - m_form(b.Hdd, t, t);
    rhs[2] = -3 * v_dot(x2, x3);
    SOLVE(J->d4);
#undef SOLVE
    normal_jet(&a, t, x2, J->n, J->n1, J->n2);
    normal_jet(&b, t, x2, J->m, J->m1, J->m2);
    J->has2 = 1;
    if (s2->kind == WT_SURF_PLANE) {
        J->planar = 1;
        v_copy(J->bfix, b.g);
    } else if (s1->kind == WT_SURF_PLANE) {
        J->planar = 1;
        v_copy(J->bfix, a.g);
    }
    return WT_OK;
}

/* Jets at a point already on the curve (x is not modified). */
static wt_status isect_jet(const SURF *s1, const SURF *s2, int dir, real tol, const real x[3], jet *J)
{
    real y[3];
    v_copy(y, x);
    return correct_jet(s1, s2, dir, tol, y, J);
}

/* The point at signed distance d (|d| <= ~h) along the curve from node x0. */
static wt_status march(const SURF *s1, const SURF *s2, int dir, real tol, const real x0[3], real d, real x[3])
{
    wt_status st = WT_OK;
    if (r_abs(d) > ZERO) st = rk4(s1, s2, dir, x0, d, x);
    else v_copy(x, x0);
    if (st != WT_OK) return st;
    return correct(s1, s2, tol, x);
}

/* The table step: WT_SEAM_BUILD_SUBSTEPS RK4 steps of h/n, then the corrector.
 * RK4's phase error on a curve of curvature κ is ≈ (hκ)⁴/120 per unit length;
 * the sub-steps divide the accumulated arc-length error by n⁴ (256). */
#define WT_SEAM_BUILD_SUBSTEPS 4
static wt_status march_build(const SURF *s1, const SURF *s2, int dir, real tol, const real x0[3], real h, real x[3])
{
    real y[3];
    v_copy(y, x0);
    for (int k = 0; k < WT_SEAM_BUILD_SUBSTEPS; ++k) {
        const wt_status st = rk4(s1, s2, dir, y, h / WT_SEAM_BUILD_SUBSTEPS, x);
        if (st != WT_OK) return st;
        v_copy(y, x);
    }
    return correct(s1, s2, tol, x);
}

/* ---- tracing one segment ---- */
enum { END_CLOSE = 0, END_LENGTH = 1, END_PLANE = 2 };
typedef struct {
    int mode;
    real L;          /* END_LENGTH */
    real q[3], qd;   /* END_PLANE: stop where q·x − qd crosses 0 upward */
} endcond;

static real plane_g(const endcond *e, const real x[3]) { return v_dot(e->q, x) - e->qd; }

/* Trace from x0 (on the curve) into table[sm->used …]; fills seg. */
static wt_status trace_seg(SEAM *sm, const SURF *s1, const SURF *s2, int dir, const real x0[3], const endcond *e,
                           SSEG *seg, int *closed)
{
    const real h = sm->step_m, tol = sm->tol_m;
    const uint32_t base = sm->used;
    *closed = 0;
    if (base >= sm->cap) return WT_E_CAPACITY;
    SNODE *tb = sm->table;
    v_copy(tb[base].p_m, x0);
    int left = 0;
    uint32_t k = 0;
    real x[3];
    v_copy(x, x0);
    for (;;) {
        /* curvature check at node k and its tangent */
        jet J;
        wt_status st = isect_jet(s1, s2, dir, tol, x, &J);
        if (st != WT_OK) return st;
        if (v_norm(J.d2) * h > WT_C(0.25)) return WT_E_ARG; /* step too coarse for the curvature */
        real xn[3];
        if ((st = march_build(s1, s2, dir, tol, x, h, xn)) != WT_OK) return st;
        const real sk = (real)k * h;
        real sig = -ONE;     /* end inside this step at x + σ */
        int fin = 0;
        if (e->mode == END_LENGTH && sk + h >= e->L) {
            sig = e->L - sk;
            fin = 1;
        } else if (e->mode == END_PLANE && plane_g(e, xn) >= ZERO) {
            /* regula falsi (Illinois) on σ in [0, h] */
            real lo = ZERO, hi = h, glo = plane_g(e, x), ghi = plane_g(e, xn);
            int side = 0;
            sig = hi;
            for (int it = 0; it < 40; ++it) {
                const real sg = r_abs(ghi - glo) > ZERO ? lo - glo * (hi - lo) / (ghi - glo) : (lo + hi) / 2;
                real xs[3];
                if ((st = march(s1, s2, dir, tol, x, sg, xs)) != WT_OK) return st;
                const real gs = plane_g(e, xs);
                sig = sg;
                if (r_abs(gs) <= tol || hi - lo <= tol) break;
                if (gs < ZERO) { lo = sg; glo = gs; if (side == -1) ghi /= 2; side = -1; }
                else { hi = sg; ghi = gs; if (side == 1) glo /= 2; side = 1; }
            }
            fin = 1;
        } else if (e->mode == END_CLOSE) {
            real d[3];
            v_sub(d, x0, x);
            if (!left && v_norm(d) > 4 * h) left = 1;
            if (left) {
                const real pr = v_dot(d, J.d1);
                real perp[3];
                v_axpy(perp, d, -pr, J.d1);
                if (pr >= -tol && pr <= WT_C(1.5) * h && v_norm(perp) < WT_C(0.5) * h) {
                    /* Newton/secant on D(σ) = (x(σ) − x0)·t(σ) */
                    real s_a = ZERO, D_a = -pr, s_b = pr < h ? pr : h, D_b;
                    real xs[3], ts[3], dd[3];
                    for (int it = 0; it < 12; ++it) {
                        if ((st = march(s1, s2, dir, tol, x, s_b, xs)) != WT_OK) return st;
                        if ((st = tangent_at(s1, s2, dir, xs, ts)) != WT_OK) return st;
                        v_sub(dd, xs, x0);
                        D_b = v_dot(dd, ts);
                        if (r_abs(D_b) <= tol / 4) break;
                        const real den = D_b - D_a;
                        const real s_n = r_abs(den) > ZERO ? s_b - D_b * (s_b - s_a) / den : s_b;
                        s_a = s_b; D_a = D_b; s_b = s_n;
                        if (!(s_b > -h) || !(s_b < 2 * h)) break;
                    }
                    v_sub(dd, xs, x0);
                    if (v_norm(dd) <= 16 * tol && s_b >= ZERO && s_b <= WT_C(1.5) * h) {
                        /* closes at sk + σ: the last node is the start itself */
                        uint32_t last;
                        if (s_b <= tol) {        /* at node k */
                            last = k;
                        } else if (s_b <= h) {   /* inside this step */
                            last = k + 1;
                        } else {                 /* just past it: keep node k+1 at exactly h */
                            if (base + k + 1 >= sm->cap) return WT_E_CAPACITY;
                            v_copy(tb[base + k + 1].p_m, xn);
                            last = k + 2;
                        }
                        if (base + last >= sm->cap) return WT_E_CAPACITY;
                        v_copy(tb[base + last].p_m, x0);
                        seg->nodes = last + 1;
                        seg->length_m = s_b <= tol ? sk : sk + s_b;
                        seg->node0 = base;
                        sm->used = base + seg->nodes;
                        *closed = 1;
                        return WT_OK;
                    }
                }
            }
        }
        if (fin) {
            if (base + k + 1 >= sm->cap) return WT_E_CAPACITY;
            real xe[3];
            if (sig < ZERO) sig = ZERO;
            if ((st = march(s1, s2, dir, tol, x, sig, xe)) != WT_OK) return st;
            if (sig <= tol && k > 0) { /* ends on node k */
                seg->nodes = k + 1;
                seg->length_m = sk;
            } else {
                v_copy(tb[base + k + 1].p_m, xe);
                seg->nodes = k + 2;
                seg->length_m = sk + sig;
            }
            seg->node0 = base;
            sm->used = base + seg->nodes;
            if (!(seg->length_m > ZERO)) return WT_E_ARG;
            return WT_OK;
        }
        if (base + k + 1 >= sm->cap) return e->mode == END_LENGTH ? WT_E_CAPACITY : WT_E_MAXITER;
        ++k;
        v_copy(tb[base + k].p_m, xn);
        v_copy(x, xn);
    }
}

/* =============================================================== init */

static void place_from(SEAM *sm)
{
    const real *P = sm->def.place;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) sm->Rw[3 * r + c] = P[4 * r + c];
        sm->pw[r] = P[4 * r + 3];
    }
}

static wt_status place_check(const real P[16])
{
    if (!v_finite(P, 16)) return WT_E_NONFINITE;
    /* rigid: RᵀR = I, det = +1, last row 0 0 0 1 */
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
            real d = ZERO;
            for (int r = 0; r < 3; ++r) d += P[4 * r + i] * P[4 * r + k];
            if (r_abs(d - (i == k ? ONE : ZERO)) > WT_C(1e-4)) return WT_E_ARG;
        }
    const real c0[3] = { P[0], P[4], P[8] }, c1[3] = { P[1], P[5], P[9] }, c2[3] = { P[2], P[6], P[10] };
    real cr[3];
    v_cross(cr, c0, c1);
    if (v_dot(cr, c2) < ZERO) return WT_E_ARG;
    if (r_abs(P[12]) > ZERO || r_abs(P[13]) > ZERO || r_abs(P[14]) > ZERO || r_abs(P[15] - ONE) > ZERO)
        return WT_E_ARG;
    return WT_OK;
}

#include "wt_seam_points.inc"

wt_status WT_SFX(wt_seam_def_default)(SDEF *def, wt_seam_kind kind)
{
    if (!def || (unsigned)kind >= (unsigned)WT_SEAM_KIND_COUNT) return WT_E_ARG;
    /* zero everything (no memset in the core: plain loop over a byte view) */
    unsigned char *b = (unsigned char *)def;
    for (size_t i = 0; i < sizeof *def; ++i) b[i] = 0;
    def->kind = kind;
    for (int i = 0; i < 16; ++i) def->place[i] = (i % 5 == 0) ? ONE : ZERO;
    switch (kind) {
    case WT_SEAM_LINE:
        v_set(def->u.line.B_m, WT_C(0.1), ZERO, ZERO);
        break;
    case WT_SEAM_ARC:
        v_set(def->u.arc.normal, ZERO, ZERO, ONE);
        def->u.arc.radius_m = WT_C(0.05);
        def->u.arc.sweep_rad = PI_R;
        break;
    case WT_SEAM_HELIX:
        def->u.helix.radius_m = WT_C(0.05);
        def->u.helix.pitch_m = WT_C(0.01);
        def->u.helix.turns = WT_C(2.0);
        break;
    case WT_SEAM_CURVE:
        def->u.curve.shape.kind = WT_SURF_ELLIPSE;
        def->u.curve.shape.semi_m[0] = WT_C(0.05);
        def->u.curve.shape.semi_m[1] = WT_C(0.05);
        def->u.curve.shape.exponent = WT_C(4.0);
        def->u.curve.start_m[0] = WT_C(0.05);
        def->u.curve.dir = 1;
        break;
    case WT_SEAM_ISECT:
        def->u.isect.s1.kind = WT_SURF_SPHERE;
        def->u.isect.s1.radius_m = WT_C(0.1);
        def->u.isect.s2.kind = WT_SURF_PLANE;
        v_set(def->u.isect.s2.p_m, ZERO, ZERO, WT_C(0.05));
        v_set(def->u.isect.s2.dir, ZERO, ZERO, ONE);
        v_set(def->u.isect.start_m, WT_C(0.08), ZERO, WT_C(0.05));
        def->u.isect.dir = 1;
        break;
    case WT_SEAM_SADDLE:
        def->u.saddle.R_main_m = WT_C(0.1);
        def->u.saddle.r_branch_m = WT_C(0.05);
        def->u.saddle.angle_rad = WT_C(1.5707963267948966);
        def->u.saddle.dir = 1;
        break;
    case WT_SEAM_PASSES:
        def->u.passes.surf.kind = WT_SURF_PLANE;
        v_set(def->u.passes.surf.dir, ZERO, ZERO, ONE);
        v_set(def->u.passes.normal, ZERO, ONE, ZERO);
        def->u.passes.spacing_m = WT_C(0.005);
        def->u.passes.count = 5;
        v_set(def->u.passes.travel, ONE, ZERO, ZERO);
        def->u.passes.to_m = WT_C(0.1);
        break;
    case WT_SEAM_POINTS: /* no default table: the host fits one */
        def->u.points.nseg = 1;
        v_set(def->u.points.normal, ZERO, ZERO, ONE);
        break;
    case WT_SEAM_KIND_COUNT: break;
    }
    return WT_OK;
}

static real pt_scale(const real *a, real s)
{
    for (int i = 0; i < 3; ++i) s = r_max(s, r_abs(a[i]));
    return s;
}

static void traced_common(SEAM *sm, real scale)
{
    sm->step_m = sm->def.step_m > ZERO ? sm->def.step_m : (real)WT_SEAM_DEFAULT_STEP_M;
    /* corrector tolerance: 16 ulp of the workpiece coordinates (f32 ≈ 1.9e-7 m at 0.1 m) */
    sm->tol_m = WT_C(16.0) * WT_EPS * r_max(scale, WT_C(0.05));
    sm->traced = 1;
}

/* Side of the second surface: sign of us·ĝ2 at x. */
static wt_status side_at(const SURF *s1, const SURF *s2, int dir, real tol, const real x[3], real *side)
{
    jet J;
    wt_status st = isect_jet(s1, s2, dir, tol, x, &J);
    if (st != WT_OK) return st;
    real us[3];
    v_cross(us, J.n, J.d1);
    *side = v_dot(us, J.m) >= ZERO ? ONE : -ONE;
    return WT_OK;
}

static wt_status init_two_surface(SEAM *sm, const real start[3], int dir, real length, real scale)
{
    const SURF *sfs[2] = { &sm->s1, &sm->s2 };
    real x[3];
    v_copy(x, start);
    traced_common(sm, scale);
    wt_status st = lm_project(sfs, 2, sm->tol_m, scale, x);
    if (st != WT_OK) return st;
    if ((st = correct(&sm->s1, &sm->s2, sm->tol_m, x)) != WT_OK) return st;
    if ((st = side_at(&sm->s1, &sm->s2, dir, sm->tol_m, x, &sm->side)) != WT_OK) return st;
    endcond e;
    e.mode = length > ZERO ? END_LENGTH : END_CLOSE;
    e.L = length;
    SSEG *g = &sm->seg[0];
    g->s0_m = ZERO;
    g->dir = (int8_t)(dir < 0 ? -1 : 1);
    g->is_link = 0;
    int closed = 0;
    if ((st = trace_seg(sm, &sm->s1, &sm->s2, dir, x, &e, g, &closed)) != WT_OK) return st;
    sm->nseg = 1;
    sm->closed = (uint8_t)closed;
    sm->length_m = g->length_m;
    sm->has_corner = 1;
    return WT_OK;
}

static wt_status init_passes(SEAM *sm)
{
    WT_SFX(wt_seam_passes_def) *pd = &sm->def.u.passes;
    if (pd->count < 1 || pd->count > WT_SEAM_MAX_PASSES) return WT_E_ARG;
    if (!(r_abs(pd->spacing_m) > ZERO) || !(r_abs(pd->to_m - pd->from_m) > ZERO)) return WT_E_ARG;
    if (!(v_unit(pd->normal) > ZERO)) return WT_E_ARG;
    v_axpy(pd->travel, pd->travel, -v_dot(pd->travel, pd->normal), pd->normal);
    if (!(v_unit(pd->travel) > WT_C(1e-6))) return WT_E_ARG;
    real scale = pt_scale(pd->seed_m, pt_scale(pd->surf.p_m, WT_C(0.05)));
    scale = r_max(scale, r_abs(pd->first_m) + r_abs(pd->spacing_m) * (real)pd->count);
    scale = r_max(scale, r_max(r_abs(pd->from_m), r_abs(pd->to_m)));
    traced_common(sm, scale);
    sm->side = ONE;
    sm->has_corner = 0;
    SURF P, B;
    surf_plane(&P, pd->normal, pd->first_m);
    surf_plane(&B, pd->travel, pd->from_m);
    real x[3];
    v_copy(x, pd->seed_m);
    real s0 = ZERO;
    uint32_t ns = 0;
    wt_status st;
    for (int k = 0; k < pd->count; ++k) {
        const real ck = pd->first_m + (real)k * pd->spacing_m;
        const real wstart = (k % 2 == 0) ? pd->from_m : pd->to_m, wend = (k % 2 == 0) ? pd->to_m : pd->from_m;
        v_scale(P.p_m, P.dir, ck);
        v_scale(B.p_m, B.dir, wstart);
        const SURF *three[3] = { &sm->s1, &P, &B };
        if ((st = lm_project(three, 3, sm->tol_m, scale, x)) != WT_OK) return st;
        /* the pass */
        SSEG *g = &sm->seg[ns];
        v_copy(g->plane_n, P.dir);
        g->plane_d = ck;
        g->is_link = 0;
        const real sgw = r_sgn(wend - wstart);
        real t[3];
        if ((st = tangent_at(&sm->s1, &P, 1, x, t)) != WT_OK) return st;
        const int dir = v_dot(t, B.dir) * sgw >= ZERO ? 1 : -1;
        g->dir = (int8_t)dir;
        endcond e;
        e.mode = END_PLANE;
        v_scale(e.q, B.dir, sgw);
        e.qd = sgw * wend;
        if ((st = correct(&sm->s1, &P, sm->tol_m, x)) != WT_OK) return st;
        int closed;
        if ((st = trace_seg(sm, &sm->s1, &P, dir, x, &e, g, &closed)) != WT_OK) return st;
        g->s0_m = s0;
        s0 += g->length_m;
        v_copy(x, sm->table[g->node0 + g->nodes - 1].p_m);
        ++ns;
        if (k == pd->count - 1) break;
        /* the link along the bound plane travel·x = wend */
        const real cn = ck + pd->spacing_m;
        v_scale(B.p_m, B.dir, wend);
        SSEG *l = &sm->seg[ns];
        v_copy(l->plane_n, B.dir);
        l->plane_d = wend;
        l->is_link = 1;
        const real sgm = r_sgn(pd->spacing_m);
        if ((st = tangent_at(&sm->s1, &B, 1, x, t)) != WT_OK) return st;
        const int ldir = v_dot(t, P.dir) * sgm >= ZERO ? 1 : -1;
        l->dir = (int8_t)ldir;
        v_scale(e.q, P.dir, sgm);
        e.qd = sgm * cn;
        if ((st = correct(&sm->s1, &B, sm->tol_m, x)) != WT_OK) return st;
        if ((st = trace_seg(sm, &sm->s1, &B, ldir, x, &e, l, &closed)) != WT_OK) return st;
        l->s0_m = s0;
        s0 += l->length_m;
        v_copy(x, sm->table[l->node0 + l->nodes - 1].p_m);
        ++ns;
    }
    sm->nseg = ns;
    sm->length_m = s0;
    sm->closed = 0;
    return WT_OK;
}

wt_status WT_SFX(wt_seam_init)(SEAM *sm, const SDEF *def, SNODE *table, uint32_t cap)
{
    if (!sm || !def) return WT_E_ARG;
    {
        unsigned char *b = (unsigned char *)sm;
        for (size_t i = 0; i < sizeof *sm; ++i) b[i] = 0;
    }
    sm->def = *def;
    SDEF *d = &sm->def;
    wt_status st = place_check(d->place);
    if (st != WT_OK) return st;
    place_from(sm);
    if (!WT_ISFINITE(d->step_m)) return WT_E_NONFINITE;
    if (d->step_m < ZERO) return WT_E_ARG;
    sm->table = table;
    sm->cap = table ? cap : 0;
    sm->side = ONE;
    switch (d->kind) {
    case WT_SEAM_LINE: {
        WT_SFX(wt_seam_line_def) *l = &d->u.line;
        if (!v_finite(l->A_m, 3) || !v_finite(l->B_m, 3) || !v_finite(l->normal, 3)) return WT_E_NONFINITE;
        real ab[3];
        v_sub(ab, l->B_m, l->A_m);
        const real L = v_unit(ab);
        if (!(L > WT_C(1e-9))) return WT_E_ARG;
        v_copy(sm->a_c, l->A_m);
        v_copy(sm->a_e0, ab);
        real pref[3];
        if (v_norm(l->normal) > ZERO) {
            v_copy(pref, l->normal);
            v_unit(pref);
            if (r_abs(v_dot(pref, ab)) > WT_C(0.999)) return WT_E_ARG; /* normal along the line */
        } else {
            v_set(pref, ZERO, ZERO, ONE);
        }
        v_perp(sm->a_k, ab, pref);
        sm->length_m = L;
        break;
    }
    case WT_SEAM_ARC: {
        WT_SFX(wt_seam_arc_def) *a = &d->u.arc;
        if (!v_finite(a->P1_m, 3) || !v_finite(a->P2_m, 3) || !v_finite(a->P3_m, 3) || !v_finite(a->centre_m, 3) ||
            !v_finite(a->normal, 3) || !v_finite(a->ref, 3) || !WT_ISFINITE(a->radius_m) ||
            !WT_ISFINITE(a->start_rad) || !WT_ISFINITE(a->sweep_rad))
            return WT_E_NONFINITE;
        if (a->three_points) {
            real u[3], w[3], nrm[3];
            v_sub(u, a->P2_m, a->P1_m);
            v_sub(w, a->P3_m, a->P1_m);
            v_cross(nrm, u, w);
            const real lu = v_norm(u), lw = v_norm(w), ln = v_norm(nrm);
            if (!(lu > WT_C(1e-9)) || !(lw > WT_C(1e-9)) || !(ln > WT_C(1e-6) * lu * lw)) return WT_E_ARG; /* collinear */
            /* circumcentre: c = P1 + (|u|²(w×n)... standard formula) */
            real wn[3], nu[3], cc[3];
            v_cross(wn, nrm, u); /* n × u */
            v_cross(nu, w, nrm); /* w × n */
            const real k = ONE / (2 * ln * ln);
            for (int i = 0; i < 3; ++i) cc[i] = a->P1_m[i] + k * (v_dot(u, u) * nu[i] + v_dot(w, w) * wn[i]);
            v_copy(a->centre_m, cc);
            v_scale(a->normal, nrm, ONE / ln);
            real e0[3], e3[3];
            v_sub(e0, a->P1_m, cc);
            a->radius_m = v_norm(e0);
            v_copy(a->ref, e0);
            a->start_rad = ZERO;
            v_sub(e3, a->P3_m, cc);
            real e1[3];
            v_cross(e1, a->normal, e0);
            real ang = WT_ATAN2(v_dot(e3, e1), v_dot(e3, e0)); /* (−π, π] */
            if (ang <= ZERO) ang += TWO_PI;                  /* ccw about n through P2 */
            a->sweep_rad = ang;
        }
        if (!(a->radius_m > ZERO)) return WT_E_ARG;
        if (!(r_abs(a->sweep_rad) > WT_C(1e-9)) || r_abs(a->sweep_rad) > 2 * TWO_PI + WT_C(1e-6)) return WT_E_ARG;
        if (!(v_unit(a->normal) > ZERO)) return WT_E_ARG;
        v_copy(sm->a_k, a->normal);
        real pref[3];
        if (v_norm(a->ref) > ZERO) v_copy(pref, a->ref);
        else if (r_abs(a->normal[0]) < WT_C(0.9)) v_set(pref, ONE, ZERO, ZERO);
        else v_set(pref, ZERO, ONE, ZERO);
        v_perp(sm->a_e0, sm->a_k, pref);
        v_cross(sm->a_e1, sm->a_k, sm->a_e0);
        v_copy(sm->a_c, a->centre_m);
        sm->a_R = a->radius_m;
        sm->a_sgn = r_sgn(a->sweep_rad);
        sm->a_th0 = a->start_rad;
        sm->length_m = a->radius_m * r_abs(a->sweep_rad);
        break;
    }
    case WT_SEAM_HELIX: {
        WT_SFX(wt_seam_helix_def) *h = &d->u.helix;
        if (!WT_ISFINITE(h->radius_m) || !WT_ISFINITE(h->pitch_m) || !WT_ISFINITE(h->start_rad) ||
            !WT_ISFINITE(h->turns) || !WT_ISFINITE(h->length_m) || !v_finite(h->l_m, 3))
            return WT_E_NONFINITE;
        if (!(h->radius_m > ZERO) || h->length_m < ZERO || h->turns < ZERO) return WT_E_ARG;
        sm->h_c = h->pitch_m / TWO_PI;
        sm->h_w = WT_SQRT(h->radius_m * h->radius_m + sm->h_c * sm->h_c);
        sm->h_h = h->right_handed ? -ONE : ONE;
        sm->length_m = h->length_m > ZERO ? h->length_m : h->turns * TWO_PI * sm->h_w;
        if (!(sm->length_m > ZERO)) return WT_E_ARG;
        break;
    }
    case WT_SEAM_CURVE: {
        WT_SFX(wt_seam_curve_def) *c = &d->u.curve;
        if (!v_finite(c->start_m, 2) || !WT_ISFINITE(c->length_m)) return WT_E_NONFINITE;
        if (c->shape.kind != WT_SURF_ELLIPSE && c->shape.kind != WT_SURF_SUPERELLIPSE &&
            c->shape.kind != WT_SURF_CALLBACK)
            return WT_E_ARG;
        if ((st = surf_check(&c->shape)) != WT_OK) return st;
        if (c->length_m < ZERO || (c->dir != 1 && c->dir != -1)) return WT_E_ARG;
        if (!table || cap < 2) return WT_E_CAPACITY;
        sm->s2 = c->shape;
        surf_normalise(&sm->s2);
        const real ez[3] = { ZERO, ZERO, ONE };
        surf_plane(&sm->s1, ez, ZERO);
        const real start[3] = { c->start_m[0], c->start_m[1], ZERO };
        real scale = pt_scale(start, pt_scale(c->shape.p_m, WT_C(0.05)));
        scale = r_max(scale, r_max(c->shape.semi_m[0], c->shape.semi_m[1]));
        if ((st = init_two_surface(sm, start, -c->dir, c->length_m, scale)) != WT_OK) return st;
        v_set(sm->bfix, ZERO, ZERO, ONE);
        sm->planar = 1;
        break;
    }
    case WT_SEAM_ISECT: {
        WT_SFX(wt_seam_isect_def) *x = &d->u.isect;
        if (!v_finite(x->start_m, 3) || !WT_ISFINITE(x->length_m)) return WT_E_NONFINITE;
        if ((st = surf_check(&x->s1)) != WT_OK) return st;
        if ((st = surf_check(&x->s2)) != WT_OK) return st;
        if (x->length_m < ZERO || (x->dir != 1 && x->dir != -1)) return WT_E_ARG;
        if (!table || cap < 2) return WT_E_CAPACITY;
        sm->s1 = x->s1;
        sm->s2 = x->s2;
        surf_normalise(&sm->s1);
        surf_normalise(&sm->s2);
        real scale = pt_scale(x->start_m, pt_scale(x->s1.p_m, pt_scale(x->s2.p_m, WT_C(0.05))));
        if ((st = init_two_surface(sm, x->start_m, x->dir, x->length_m, scale)) != WT_OK) return st;
        sm->planar = (uint8_t)(sm->s1.kind == WT_SURF_PLANE || sm->s2.kind == WT_SURF_PLANE);
        break;
    }
    case WT_SEAM_SADDLE: {
        WT_SFX(wt_seam_saddle_def) *sd = &d->u.saddle;
        if (!WT_ISFINITE(sd->R_main_m) || !WT_ISFINITE(sd->r_branch_m) || !WT_ISFINITE(sd->angle_rad) ||
            !WT_ISFINITE(sd->offset_m))
            return WT_E_NONFINITE;
        const real R = sd->R_main_m, r = sd->r_branch_m, be = sd->angle_rad, e = sd->offset_m;
        if (!(R > ZERO) || !(r > ZERO) || !(r_abs(e) + r < R) ||
            !(be >= WT_C(0.0872664626)) || !(be <= WT_C(1.5707963267948966) + WT_C(1e-6)) ||
            (sd->dir != 1 && sd->dir != -1))
            return WT_E_ARG;
        if (!table || cap < 2) return WT_E_CAPACITY;
        surf_zero(&sm->s1);
        surf_zero(&sm->s2);
        sm->s1.kind = WT_SURF_CYLINDER;
        v_set(sm->s1.dir, ONE, ZERO, ZERO);
        sm->s1.radius_m = R;
        sm->s2.kind = WT_SURF_CYLINDER;
        v_set(sm->s2.dir, WT_COS(be), ZERO, WT_SIN(be));
        v_set(sm->s2.p_m, ZERO, e, ZERO);
        sm->s2.radius_m = r;
        /* analytic point at θ = 0: P = o + r e1 + h a, e1 = (sin β, 0, −cos β) */
        const real hh = (WT_SQRT(R * R - e * e) + r * WT_COS(be)) / WT_SIN(be);
        const real start[3] = { r * WT_SIN(be) + hh * WT_COS(be), e, -r * WT_COS(be) + hh * WT_SIN(be) };
        if ((st = init_two_surface(sm, start, sd->dir, ZERO, r_max(R, hh + r))) != WT_OK) return st;
        sm->planar = 0;
        break;
    }
    case WT_SEAM_PASSES: {
        WT_SFX(wt_seam_passes_def) *pd = &d->u.passes;
        if (!v_finite(pd->normal, 3) || !v_finite(pd->travel, 3) || !v_finite(pd->seed_m, 3) ||
            !WT_ISFINITE(pd->first_m) || !WT_ISFINITE(pd->spacing_m) || !WT_ISFINITE(pd->from_m) ||
            !WT_ISFINITE(pd->to_m))
            return WT_E_NONFINITE;
        if ((st = surf_check(&pd->surf)) != WT_OK) return st;
        if (!table || cap < 2) return WT_E_CAPACITY;
        sm->s1 = pd->surf;
        surf_normalise(&sm->s1);
        if ((st = init_passes(sm)) != WT_OK) return st;
        sm->planar = 1;
        break;
    }
    case WT_SEAM_POINTS:
        if ((st = points_init(sm)) != WT_OK) return st;
        break;
    case WT_SEAM_KIND_COUNT:
    default:
        return WT_E_ARG;
    }
    if (!(sm->length_m > ZERO) || !WT_ISFINITE(sm->length_m)) return WT_E_ARG;
    if (!sm->traced && d->kind != WT_SEAM_POINTS) {
        sm->nseg = 1;
        sm->seg[0].s0_m = ZERO;
        sm->seg[0].length_m = sm->length_m;
    }
    sm->ready = 1;
    return WT_OK;
}

/* =============================================================== eval */

static uint32_t find_seg(const SEAM *sm, real s)
{
    uint32_t lo = 0, hi = sm->nseg; /* seg[lo].s0 <= s < seg[hi].s0 */
    while (hi - lo > 1) {            /* ≤ 6 rounds for 63 segments */
        const uint32_t mid = (lo + hi) / 2;
        if (sm->seg[mid].s0_m <= s) lo = mid;
        else hi = mid;
    }
    return lo;
}

static wt_status traced_point(const SEAM *sm, real s, SPT *out)
{
    const uint32_t k = find_seg(sm, s);
    const SSEG *g = &sm->seg[k];
    real sig = s - g->s0_m;
    if (sig < ZERO) sig = ZERO;
    if (sig > g->length_m) sig = g->length_m;
    const real h = sm->step_m;
    uint32_t i = 0;
    if (g->nodes >= 2) {
        const real fi = WS_FLOOR(sig / h);
        i = fi > ZERO ? (uint32_t)fi : 0u;
        if (i > g->nodes - 2) i = g->nodes - 2;
    }
    real d = sig - (real)i * h;
    if (d < ZERO) d = ZERO;
    /* predict from the nearer node (|step| <= h/2, backward RK4 from node
     * i+1 when past the middle): exact at every node, local error /32 */
    uint32_t from = i;
    if (g->nodes >= 2) {
        const real s_next = (i + 2 == g->nodes) ? g->length_m : (real)(i + 1) * h;
        if (d > (s_next - (real)i * h) / 2) {
            from = i + 1;
            d = sig - s_next; /* <= 0 */
        }
    }
    SURF ptmp;
    const SURF *s1, *s2;
    seg_surfaces(sm, k, &ptmp, &s1, &s2);
    /* predictor (RK4), then corrector and jets in one pass */
    real x[3];
    wt_status st = WT_OK;
    if (r_abs(d) > ZERO) st = rk4(s1, s2, g->dir, sm->table[g->node0 + from].p_m, d, x);
    else v_copy(x, sm->table[g->node0 + from].p_m);
    if (st != WT_OK) return st;
    jet J;
    if ((st = correct_jet(s1, s2, g->dir, sm->tol_m, x, &J)) != WT_OK) return st;
    if (sm->def.kind == WT_SEAM_CURVE) {
        J.planar = 1;
        v_copy(J.bfix, sm->bfix);
    }
    if (!sm->has_corner) J.has2 = 0;
    assemble(sm, &J, s, sm->side, g->is_link, k, out);
    return WT_OK;
}

wt_status WT_SFX(wt_seam_eval)(const SEAM *sm, real s, SPT *out)
{
    if (!sm || !out || !sm->ready) return WT_E_ARG;
    if (!WT_ISFINITE(s)) return WT_E_NONFINITE;
    const real L = sm->length_m;
    if (sm->closed) {
        s = s - L * WS_FLOOR(s / L);
        if (s < ZERO) s = ZERO;
        if (s > L) s = L;
    } else {
        const real slack = WT_C(1e-6) * L + WT_C(4.0) * WT_EPS * L;
        if (s < -slack || s > L + slack) return WT_E_RANGE;
        if (s < ZERO) s = ZERO;
        if (s > L) s = L;
    }
    jet J;
    SPT tmp;
    switch (sm->def.kind) {
    case WT_SEAM_LINE: line_jet(sm, s, &J); break;
    case WT_SEAM_ARC: arc_jet(sm, s, &J); break;
    case WT_SEAM_HELIX: helix_jet(sm, s, &J); break;
    case WT_SEAM_CURVE:
    case WT_SEAM_ISECT:
    case WT_SEAM_SADDLE:
    case WT_SEAM_PASSES:
    case WT_SEAM_POINTS: {
        const wt_status st = sm->def.kind == WT_SEAM_POINTS ? points_point(sm, s, &tmp) : traced_point(sm, s, &tmp);
        if (st != WT_OK) return st;
        if (!v_finite(tmp.p_m, 3) || !v_finite(tmp.t, 3) || !v_finite(tmp.dW, 3) || !v_finite(tmp.ddW, 3) ||
            !WT_ISFINITE(tmp.kappa_per_m) || !WT_ISFINITE(tmp.tau_per_m) || !WT_ISFINITE(tmp.dtau_per_m2))
            return WT_E_NONFINITE;
        *out = tmp;
        return WT_OK;
    }
    case WT_SEAM_KIND_COUNT:
    default:
        return WT_E_ARG;
    }
    assemble(sm, &J, s, ONE, 0, 0, out); /* cannot fail: straight into out */
    return WT_OK;
}

wt_status WT_SFX(wt_seam_motion_at)(const SPT *pt, real sd, real sdd, SMOT *o)
{
    if (!pt || !o) return WT_E_ARG;
    if (!WT_ISFINITE(sd) || !WT_ISFINITE(sdd)) return WT_E_NONFINITE;
    const real k = pt->kappa_per_m, tau = pt->tau_per_m, sd2 = sd * sd;
    for (int i = 0; i < 3; ++i) {
        o->v[i] = sd * pt->t[i];
        o->a[i] = sdd * pt->t[i] + sd2 * pt->d2p[i];
        const real D = tau * pt->t[i] + k * pt->b[i];
        const real dD = pt->dtau_per_m2 * pt->t[i] + pt->dkappa_per_m2 * pt->b[i];
        o->w[i] = sd * D;
        o->dw[i] = sdd * D + sd2 * dD;
        o->wW[i] = sd * pt->dW[i];
        o->dwW[i] = sdd * pt->dW[i] + sd2 * pt->ddW[i];
    }
    return WT_OK;
}

wt_status WT_SFX(wt_seam_residual)(const SEAM *sm, uint32_t seg, const real xw[3], real r[2], int *n)
{
    if (!sm || !xw || !r || !n || !sm->ready) return WT_E_ARG;
    *n = 0;
    if (!sm->traced) return WT_OK;
    if (seg >= sm->nseg) return WT_E_ARG;
    /* workpiece point: Rᵀ(x − p) */
    real d[3], x[3];
    v_sub(d, xw, sm->pw);
    for (int i = 0; i < 3; ++i) x[i] = sm->Rw[i] * d[0] + sm->Rw[3 + i] * d[1] + sm->Rw[6 + i] * d[2];
    SURF ptmp;
    const SURF *s1, *s2;
    seg_surfaces(sm, seg, &ptmp, &s1, &s2);
    real f, g[3];
    wt_status st = surf_raw(s1, x, &f, g, NULL);
    if (st != WT_OK) return st;
    r[0] = f / v_norm(g);
    if ((st = surf_raw(s2, x, &f, g, NULL)) != WT_OK) return st;
    r[1] = f / v_norm(g);
    *n = 2;
    return WT_OK;
}

real WT_SFX(wt_seam_length)(const SEAM *sm) { return (sm && sm->ready) ? sm->length_m : ZERO; }
int WT_SFX(wt_seam_is_closed)(const SEAM *sm) { return (sm && sm->ready) ? sm->closed : 0; }
uint32_t WT_SFX(wt_seam_segments)(const SEAM *sm) { return (sm && sm->ready) ? sm->nseg : 0u; }
uint32_t WT_SFX(wt_seam_nodes_used)(const SEAM *sm) { return (sm && sm->ready) ? sm->used : 0u; }

wt_status WT_SFX(wt_seam_segment)(const SEAM *sm, uint32_t k, real *s0, real *len, int *is_link)
{
    if (!sm || !sm->ready || k >= sm->nseg) return WT_E_ARG;
    if (s0) *s0 = sm->seg[k].s0_m;
    if (len) *len = sm->seg[k].length_m;
    if (is_link) *is_link = sm->seg[k].is_link;
    return WT_OK;
}
