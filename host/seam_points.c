/* seam_points.c — seams from points: CSV/DXF input, the quintic spline fit,
 * the span table (seam_points.h, docs/seams.md "Seams from points"). */
#include "seam_points.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "paths.h"
#include "robotfile.h" /* wt_parse_number */
#include "textfile.h"
#include "wt_linalg.h"

#define DEG (M_PI / 180.0)
#define PD 5                 /* degree */
#define LAMBDA 1e-20         /* ∫|C''|² penalty per point per metre (m³): see lsq_fit */
#define MAX_ROUNDS 40
#define MAX_POINTS 200000

static int ferr(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int ferr(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return -1;
}

void wt_points_opts_default(wt_points_opts *o)
{
    memset(o, 0, sizeof *o);
    o->fit_tol_m = 1e-4;
    o->angle_tol_rad = 1.0 * DEG;
    o->corner = WT_CORNER_NONE;
    o->corner_angle_rad = 30.0 * DEG;
}

void wt_points_free(wt_points_fit *f)
{
    if (!f) return;
    free(f->spans64);
    free(f->spans32);
    free(f);
}

/* ============================================================ B-splines */

typedef struct {
    int n;          /* control points */
    double *U;      /* n + PD + 1 knots, clamped */
} bsp;

/* span k with U[k] <= u < U[k+1] (u = U[n] maps to the last span) */
static int find_span(const bsp *b, double u)
{
    const double *U = b->U;
    const int n = b->n;
    if (u >= U[n]) return n - 1;
    if (u <= U[PD]) return PD;
    int lo = PD, hi = n;
    while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        if (U[mid] <= u) lo = mid;
        else hi = mid;
    }
    return lo;
}

/* Basis functions and derivatives 0…nd at u in span k (Piegl & Tiller A2.3):
 * ders[d][j] = d^d N_{k−PD+j}/du^d. */
static void basis_ders(const double *U, int k, double u, int nd, double ders[PD + 1][PD + 1])
{
    double ndu[PD + 1][PD + 1], left[PD + 1], right[PD + 1], a[2][PD + 1];
    ndu[0][0] = 1.0;
    for (int j = 1; j <= PD; ++j) {
        left[j] = u - U[k + 1 - j];
        right[j] = U[k + j] - u;
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            ndu[j][r] = right[r + 1] + left[j - r];
            const double t = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * t;
            saved = left[j - r] * t;
        }
        ndu[j][j] = saved;
    }
    for (int j = 0; j <= PD; ++j) ders[0][j] = ndu[j][PD];
    for (int r = 0; r <= PD; ++r) {
        int s1 = 0, s2 = 1;
        a[0][0] = 1.0;
        for (int kk = 1; kk <= nd; ++kk) {
            double d = 0.0;
            const int rk = r - kk, pk = PD - kk;
            if (r >= kk) {
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                d = a[s2][0] * ndu[rk][pk];
            }
            const int j1 = rk >= -1 ? 1 : -rk;
            const int j2 = (r - 1 <= pk) ? kk - 1 : PD - r;
            for (int j = j1; j <= j2; ++j) {
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
                d += a[s2][j] * ndu[rk + j][pk];
            }
            if (r <= pk) {
                a[s2][kk] = -a[s1][kk - 1] / ndu[pk + 1][r];
                d += a[s2][kk] * ndu[r][pk];
            }
            ders[kk][r] = d;
            const int t = s1; s1 = s2; s2 = t;
        }
    }
    double r = PD;
    for (int kk = 1; kk <= nd; ++kk) {
        for (int j = 0; j <= PD; ++j) ders[kk][j] *= r;
        r *= (PD - kk);
    }
}

/* C^(d)(u) for d = 0…nd of a curve with dim components, control points c[n·dim]. */
static void curve_ders(const bsp *b, const double *c, int dim, double u, int nd, double *out /* (nd+1)·dim */)
{
    const int k = find_span(b, u);
    double D[PD + 1][PD + 1];
    basis_ders(b->U, k, u, nd, D);
    for (int d = 0; d <= nd; ++d)
        for (int i = 0; i < dim; ++i) {
            double acc = 0.0;
            for (int j = 0; j <= PD; ++j) acc += D[d][j] * c[(k - PD + j) * dim + i];
            out[d * dim + i] = acc;
        }
}

/* ============================================================ banded SPD */

/* Solve A x = b for a symmetric positive-definite band matrix (half
 * bandwidth w, row i holds A[i][i−w … i] in a[i·(w+1) + (j−i+w)]), nrhs
 * right-hand sides (b[i·nrhs + r]). In place: a becomes L, b becomes x.
 * -1 if not positive definite. */
static int band_chol_solve(double *a, int m, int w, double *b, int nrhs)
{
    const int W = w + 1;
#define A_(i, j) a[(size_t)(i) * W + (size_t)((j) - (i) + w)]
    for (int i = 0; i < m; ++i) {
        const int j0 = i - w > 0 ? i - w : 0;
        for (int j = j0; j <= i; ++j) {
            double s = A_(i, j);
            const int k0 = (i - w > j - w ? i - w : j - w) > 0 ? (i - w > j - w ? i - w : j - w) : 0;
            for (int k = k0; k < j; ++k) s -= A_(i, k) * A_(j, k);
            if (j == i) {
                if (!(s > 0.0)) return -1;
                A_(i, i) = sqrt(s);
            } else {
                A_(i, j) = s / A_(j, j);
            }
        }
    }
    for (int r = 0; r < nrhs; ++r) {
        for (int i = 0; i < m; ++i) {
            double s = b[(size_t)i * nrhs + r];
            const int k0 = i - w > 0 ? i - w : 0;
            for (int k = k0; k < i; ++k) s -= A_(i, k) * b[(size_t)k * nrhs + r];
            b[(size_t)i * nrhs + r] = s / A_(i, i);
        }
        for (int i = m - 1; i >= 0; --i) {
            double s = b[(size_t)i * nrhs + r];
            const int k1 = i + w < m - 1 ? i + w : m - 1;
            for (int k = i + 1; k <= k1; ++k) s -= A_(k, i) * b[(size_t)k * nrhs + r];
            b[(size_t)i * nrhs + r] = s / A_(i, i);
        }
    }
#undef A_
    return 0;
}

/* Least squares fit of dim-component data y[i] at parameters u[i] (m points)
 * with the penalty; fix_ends: c[0] = y[0], c[n−1] = y[m−1] exactly. */
static int lsq_fit(const bsp *b, const double *u, const double *y, int m, int dim, int fix_ends, double *c)
{
    const int n = b->n, w = PD, W = w + 1;
    double *a = calloc((size_t)n * W, sizeof *a);
    double *rhs = calloc((size_t)n * dim, sizeof *rhs);
    if (!a || !rhs) { free(a); free(rhs); return -1; }
#define AF(i, j) a[(size_t)(i) * W + (size_t)((j) - (i) + w)]
    for (int i = 0; i < m; ++i) {
        const int k = find_span(b, u[i]);
        double D[PD + 1][PD + 1];
        basis_ders(b->U, k, u[i], 0, D);
        for (int p = 0; p <= PD; ++p) {
            const int ip = k - PD + p;
            for (int q = 0; q <= p; ++q) AF(ip, k - PD + q) += D[0][p] * D[0][q];
            for (int r = 0; r < dim; ++r) rhs[(size_t)ip * dim + r] += D[0][p] * y[(size_t)i * dim + r];
        }
    }
    /* penalty λ ∫|C''|² du: zero on a straight line at constant speed (the
     * chord-length fit), so it biases a curve by ≈ λ/(ρR³) (ρ points per
     * metre, R the radius: 1e-10 m at R = 5 cm) and keeps spans without data
     * determined. 4-point Gauss–Legendre per span is exact for N''·N'' (degree 6). */
    {
        static const double gx[4] = { -0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526 };
        static const double gw[4] = { 0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538 };
        const double U0 = b->U[PD], U1 = b->U[n];
        const double lam = LAMBDA * (double)m / (U1 - U0);
        for (int k = PD; k < n; ++k) {
            const double a0 = b->U[k], a1 = b->U[k + 1];
            if (!(a1 > a0)) continue;
            for (int g = 0; g < 4; ++g) {
                const double uu = 0.5 * (a0 + a1) + 0.5 * (a1 - a0) * gx[g], wg = 0.5 * (a1 - a0) * gw[g];
                double D[PD + 1][PD + 1];
                basis_ders(b->U, k, uu, 2, D);
                for (int p = 0; p <= PD; ++p)
                    for (int q = 0; q <= p; ++q) AF(k - PD + p, k - PD + q) += lam * wg * D[2][p] * D[2][q];
            }
        }
    }
    int rc;
    if (fix_ends && n > 2) {
        for (int r = 0; r < dim; ++r) {
            c[r] = y[r];
            c[(size_t)(n - 1) * dim + r] = y[(size_t)(m - 1) * dim + r];
        }
        /* move the fixed columns to the right-hand side */
        for (int i = 1; i < n - 1; ++i)
            for (int r = 0; r < dim; ++r) {
                if (i - 0 <= w) rhs[(size_t)i * dim + r] -= AF(i, 0) * c[r];
                if ((n - 1) - i <= w) rhs[(size_t)i * dim + r] -= AF(n - 1, i) * c[(size_t)(n - 1) * dim + r];
            }
        /* inner system: rows/cols 1 … n−2 (shift by one row: the band layout is relative) */
        rc = band_chol_solve(a + W, n - 2, w, rhs + dim, dim);
        if (!rc)
            for (int i = 1; i < n - 1; ++i)
                for (int r = 0; r < dim; ++r) c[(size_t)i * dim + r] = rhs[(size_t)i * dim + r];
    } else {
        rc = band_chol_solve(a, n, w, rhs, dim);
        if (!rc) memcpy(c, rhs, (size_t)n * dim * sizeof *c);
    }
#undef AF
    free(a);
    free(rhs);
    return rc;
}

/* ============================================================ the fit */

typedef struct {
    const double (*P)[3];
    double (*ang)[2];        /* per point (computed from rotv each round if rot) */
    const double (*rotv)[3];
    const int *rows;
    int n;
} piece;

typedef struct {
    bsp b;
    double *c;               /* n·3 */
    double *ca;              /* n·2 (angles) */
    double *u;               /* per point */
} pfit;

static int row_of(const piece *pc, int i) { return pc->rows ? abs(pc->rows[i]) : i + 1; }

/* reference normal ns at a curve point with derivatives d1 (C'), d2 (C'') */
static int frame_at(const wt_points_fit *f, const double C1[3], const double C2[3], double t[3], double us[3],
                    double ns[3])
{
    const double v = wt_norm3_f64(C1);
    if (!(v > 0)) return -1;
    for (int i = 0; i < 3; ++i) t[i] = C1[i] / v;
    if (f->outward) {
        /* e_N ∝ the part of C'' normal to t */
        const double a = wt_dot3_f64(C2, t);
        for (int i = 0; i < 3; ++i) ns[i] = -(C2[i] - a * t[i]);
    } else {
        const double a = wt_dot3_f64(f->normal, t);
        for (int i = 0; i < 3; ++i) ns[i] = f->normal[i] - a * t[i];
    }
    const double nn = wt_norm3_f64(ns);
    if (!(nn > 1e-9)) return -1;
    for (int i = 0; i < 3; ++i) ns[i] /= nn;
    wt_cross3_f64(ns, t, us);
    return 0;
}

/* taught angles from tool orientations: the torch body −z in W = (t us ns):
 * (−sin γ, cos γ sin w, cos γ cos w) (wt_torch.h) */
static int rot_angles(const wt_points_fit *f, const piece *pc, const pfit *F, char *err, size_t errlen)
{
    for (int i = 0; i < pc->n; ++i) {
        double D[3 * 3], t[3], us[3], ns[3], T[16];
        curve_ders(&F->b, F->c, 3, F->u[i], 2, D);
        if (frame_at(f, D + 3, D + 6, t, us, ns))
            return ferr(err, errlen, "row %d: no torch reference frame there (the curve runs along normal=, or is "
                                     "straight with normal=outward)", row_of(pc, i));
        const double zero[3] = { 0, 0, 0 };
        wt_tf_from_pose_f64(zero, pc->rotv[i], T);
        const double body[3] = { -T[2], -T[6], -T[10] };
        const double bt = wt_dot3_f64(body, t);
        const double gam = -asin(fmax(-1.0, fmin(1.0, bt)));
        const double w = atan2(wt_dot3_f64(body, us), wt_dot3_f64(body, ns));
        if (!(fabs(w) < 85 * DEG) || !(fabs(gam) < 85 * DEG))
            return ferr(err, errlen, "row %d: the taught torch is %.1f° (work) / %.1f° (travel) from the seam's "
                                     "reference normal: beyond ±85° (check rx,ry,rz, or normal=)",
                        row_of(pc, i), w / DEG, gam / DEG);
        pc->ang[i][0] = w;
        pc->ang[i][1] = gam;
    }
    return 0;
}

static int make_knots(bsp *b, const double *brk, int nbrk /* breakpoints incl. both ends */)
{
    b->n = nbrk - 1 + PD;
    free(b->U);
    b->U = malloc((size_t)(b->n + PD + 1) * sizeof *b->U);
    if (!b->U) return -1;
    int k = 0;
    for (int i = 0; i < PD; ++i) b->U[k++] = brk[0];
    for (int i = 0; i < nbrk; ++i) b->U[k++] = brk[i];
    for (int i = 0; i < PD; ++i) b->U[k++] = brk[nbrk - 1];
    return 0;
}

/* Fit one piece to tolerance. */
static int fit_piece(wt_points_fit *f, const piece *pc, const wt_points_opts *o, pfit *F, double *dev, int *bad_i,
                     double *adev, char *err, size_t errlen)
{
    const int m = pc->n;
    const int has_ang = pc->ang != NULL;
    F->u = malloc((size_t)m * sizeof *F->u);
    double *y = malloc((size_t)m * 3 * sizeof *y);
    double *ya = malloc((size_t)m * 2 * sizeof *ya);
    int nbrk_cap = 4 * m + 64;
    double *brk = malloc((size_t)nbrk_cap * sizeof *brk);
    double *nb = malloc((size_t)nbrk_cap * sizeof *nb);
    char *mark = NULL;
    if (!F->u || !y || !ya || !brk || !nb) goto oom;
    F->u[0] = 0;
    for (int i = 1; i < m; ++i) {
        double d[3] = { pc->P[i][0] - pc->P[i - 1][0], pc->P[i][1] - pc->P[i - 1][1], pc->P[i][2] - pc->P[i - 1][2] };
        F->u[i] = F->u[i - 1] + wt_norm3_f64(d);
    }
    const double U = F->u[m - 1];
    for (int i = 0; i < m; ++i)
        for (int r = 0; r < 3; ++r) y[i * 3 + r] = pc->P[i][r];
    /* initial breakpoints: one span per 20 mm of chord, at least one */
    int nbrk = (int)ceil(U / 0.02) + 1;
    if (nbrk < 2) nbrk = 2;
    if (nbrk > m + 1) nbrk = m + 1 > 2 ? m + 1 : 2;
    for (int i = 0; i < nbrk; ++i) brk[i] = U * i / (nbrk - 1);
    for (int round = 0;; ++round) {
        if (make_knots(&F->b, brk, nbrk)) goto oom;
        free(F->c);
        free(F->ca);
        F->c = malloc((size_t)F->b.n * 3 * sizeof *F->c);
        F->ca = calloc((size_t)F->b.n * 2, sizeof *F->ca);
        free(mark);
        mark = calloc((size_t)nbrk, 1);
        if (!F->c || !F->ca || !mark) goto oom;
        /* fit, correct the parameters, fit again (twice) */
        for (int pass = 0; pass < 3; ++pass) {
            if (lsq_fit(&F->b, F->u, y, m, 3, 1, F->c))
                { ferr(err, errlen, "the least-squares system is singular (%d points, %d spans)", m, nbrk - 1); goto fail; }
            if (pass == 2) break;
            for (int i = 1; i < m - 1; ++i) {
                double uu = F->u[i];
                for (int it = 0; it < 3; ++it) {
                    double D[9];
                    curve_ders(&F->b, F->c, 3, uu, 2, D);
                    double r[3] = { D[0] - pc->P[i][0], D[1] - pc->P[i][1], D[2] - pc->P[i][2] };
                    const double fnum = wt_dot3_f64(r, D + 3);
                    const double fden = wt_dot3_f64(D + 3, D + 3) + wt_dot3_f64(r, D + 6);
                    if (!(fden > 0)) break;
                    uu -= fnum / fden;
                    if (uu < F->u[i - 1]) uu = F->u[i - 1];
                    if (uu > U) uu = U;
                }
                F->u[i] = uu;
            }
        }
        /* deviations */
        double dmax = 0;
        int imax = 0, nbad = 0;
        for (int i = 0; i < m; ++i) {
            double C[3];
            curve_ders(&F->b, F->c, 3, F->u[i], 0, C);
            double r[3] = { C[0] - pc->P[i][0], C[1] - pc->P[i][1], C[2] - pc->P[i][2] };
            const double d = wt_norm3_f64(r);
            dev[i] = d;
            if (d > dmax) { dmax = d; imax = i; }
            if (d > o->fit_tol_m) {
                const int k = find_span(&F->b, F->u[i]) - PD;
                mark[k] = 1;
                ++nbad;
            }
        }
        double amax = 0;
        int iamax = 0;
        if (has_ang) {
            if (pc->rotv && rot_angles(f, pc, F, err, errlen)) goto fail;
            for (int i = 0; i < m; ++i) { ya[2 * i] = pc->ang[i][0]; ya[2 * i + 1] = pc->ang[i][1]; }
            if (lsq_fit(&F->b, F->u, ya, m, 2, 0, F->ca))
                { ferr(err, errlen, "the angle least-squares system is singular"); goto fail; }
            for (int i = 0; i < m; ++i) {
                double A[2];
                curve_ders(&F->b, F->ca, 2, F->u[i], 0, A);
                const double d = fmax(fabs(A[0] - pc->ang[i][0]), fabs(A[1] - pc->ang[i][1]));
                if (d > amax) { amax = d; iamax = i; }
                if (d > o->angle_tol_rad) {
                    mark[find_span(&F->b, F->u[i]) - PD] = 1;
                    ++nbad;
                }
            }
        }
        *bad_i = imax;
        *adev = amax;
        if (!nbad) break;
        /* split the marked spans that hold at least 4 points (a shorter span
         * would interpolate the points, noise included) */
        int *cnt = calloc((size_t)nbrk, sizeof *cnt);
        if (!cnt) goto oom;
        for (int i = 0; i < m; ++i) cnt[find_span(&F->b, F->u[i]) - PD]++;
        int nn = 0;
        for (int k = 0; k < nbrk - 1; ++k) {
            if (nn + 2 >= nbrk_cap) break;
            nb[nn++] = brk[k];
            if (mark[k] && cnt[k] >= 4) nb[nn++] = 0.5 * (brk[k] + brk[k + 1]);
        }
        free(cnt);
        nb[nn++] = brk[nbrk - 1];
        const int grown = nn > nbrk;
        f->knots_inserted += nn - nbrk;
        if (round >= MAX_ROUNDS || !grown || nn > 4 * m + 32) {
            if (dmax > o->fit_tol_m)
                { ferr(err, errlen, "fit deviation %.4g mm at row %d exceeds fit_tol=%.4g mm after %d knots "
                                         "(no span left with 4 points to split: the points are noisier than fit_tol, or a corner is "
                                         "not marked: see corner_angle=)",
                            dmax * 1e3, row_of(pc, imax), o->fit_tol_m * 1e3, nbrk - 1); goto fail; }
            { ferr(err, errlen, "taught angle deviation %.3g° at row %d exceeds angle_tol=%.3g°", amax / DEG,
                        row_of(pc, iamax), o->angle_tol_rad / DEG); goto fail; }
        }
        double *t = brk; brk = nb; nb = t;
        nbrk = nn;
    }
    free(y); free(ya); free(brk); free(nb); free(mark);
    return 0;
oom:
    ferr(err, errlen, "out of memory");
fail:
    free(y); free(ya); free(brk); free(nb); free(mark);
    return -1;
}

/* Taylor coefficients of the curve over [a, b] in ξ = (u − a)/(b − a). */
static void span_coeffs(const pfit *F, int has_ang, double a, double b, wt_spline_span_f64 *sp)
{
    const int k = find_span(&F->b, a + 1e-12 * (b - a)); /* the span of (a, b) */
    double D[PD + 1][PD + 1];
    basis_ders(F->b.U, k, a, PD, D);
    const double h = b - a;
    double hp = 1.0, fact = 1.0;
    for (int d = 0; d <= PD; ++d) {
        if (d) { hp *= h; fact *= d; }
        for (int i = 0; i < 3; ++i) {
            double acc = 0;
            for (int j = 0; j <= PD; ++j) acc += D[d][j] * F->c[(k - PD + j) * 3 + i];
            sp->c[d][i] = acc * hp / fact;
        }
        for (int i = 0; i < 2; ++i) {
            double acc = 0;
            if (has_ang)
                for (int j = 0; j <= PD; ++j) acc += D[d][j] * F->ca[(k - PD + j) * 2 + i];
            sp->ang[d][i] = acc * hp / fact;
        }
    }
}

static double gl_half_check(const wt_spline_span_f64 *sp)
{
    /* two GL5 panels [0, ½], [½, 1] against one */
    const double L1 = wt_spline_arc_f64(sp, 1.0), Lh = wt_spline_arc_f64(sp, 0.5);
    /* the second half: shift the polynomial to ξ' ∈ [0, 1] over [½, 1] */
    wt_spline_span_f64 q;
    memset(&q, 0, sizeof q);
    for (int i = 0; i < 3; ++i) {
        /* c'(k) = Σ_j c_j C(j, k) ½^j  (Taylor shift by ½, scale by ½) */
        for (int kk = 0; kk <= PD; ++kk) {
            double acc = 0;
            for (int j = kk; j <= PD; ++j) {
                double binom = 1;
                for (int t = 0; t < kk; ++t) binom = binom * (j - t) / (t + 1);
                acc += sp->c[j][i] * binom * pow(0.5, j - kk);
            }
            q.c[kk][i] = acc * pow(0.5, kk);
        }
    }
    const double L2 = Lh + wt_spline_arc_f64(&q, 1.0);
    return fabs(L1 - L2) / L1;
}

/* Append the spans of a fitted piece (s continues from *s). */
static int emit_spans(wt_points_fit *f, const pfit *F, int has_ang, double *s, unsigned *cap)
{
    for (int k = PD; k < F->b.n; ++k) {
        const double a = F->b.U[k], b = F->b.U[k + 1];
        if (!(b > a)) continue;
        int parts = 1;
        for (;;) {
            int ok = 1;
            for (int p = 0; p < parts && ok; ++p) {
                wt_spline_span_f64 sp;
                span_coeffs(F, has_ang, a + (b - a) * p / parts, a + (b - a) * (p + 1) / parts, &sp);
                if (gl_half_check(&sp) > 1e-10) ok = 0;
            }
            if (ok || parts >= 64) break;
            parts *= 2;
        }
        for (int p = 0; p < parts; ++p) {
            if (f->nspans == *cap) {
                *cap = *cap ? 2 * *cap : 256;
                wt_spline_span_f64 *ns = realloc(f->spans64, *cap * sizeof *ns);
                if (!ns) return -1;
                f->spans64 = ns;
            }
            wt_spline_span_f64 *sp = &f->spans64[f->nspans++];
            span_coeffs(F, has_ang, a + (b - a) * p / parts, a + (b - a) * (p + 1) / parts, sp);
            sp->s0_m = *s;
            sp->len_m = wt_spline_arc_f64(sp, 1.0);
            *s += sp->len_m;
        }
    }
    return 0;
}

/* ------------------------------------------------------------ geometry prep */

/* the eigenvector of the smallest eigenvalue of a symmetric 3×3 matrix */
static void small_eigvec(const double A[9], double lam, double v[3])
{
    double r[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i][j] = A[3 * i + j] - (i == j ? lam : 0);
    double best = -1;
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b) {
            double c[3];
            wt_cross3_f64(r[a], r[b], c);
            const double nc = wt_norm3_f64(c);
            if (nc > best) {
                best = nc;
                for (int i = 0; i < 3; ++i) v[i] = c[i] / (nc > 0 ? nc : 1);
            }
        }
    if (!(best > 0)) { v[0] = 0; v[1] = 0; v[2] = 1; }
}

/* plane of the points; 1 planar (points projected), 0 not */
static int planarise(wt_points_fit *f, double (*P)[3], int n, const wt_points_opts *o, double *hoff)
{
    double c[3] = { 0, 0, 0 }, A[9] = { 0 };
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) c[k] += P[i][k] / n;
    for (int i = 0; i < n; ++i) {
        const double d[3] = { P[i][0] - c[0], P[i][1] - c[1], P[i][2] - c[2] };
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) A[3 * a + b] += d[a] * d[b] / n;
    }
    double w[3];
    wt_sym_eig_f64(A, 3, w);
    double nrm[3];
    const double ext2 = w[2] > 0 ? w[2] : 1e-30;
    double ref[3] = { 0, 0, 1 };
    if (o->has_normal) memcpy(ref, o->normal, sizeof ref);
    if (w[1] <= 1e-20 * ext2) {
        /* collinear: the plane holding the line and the reference normal */
        double dir[3];
        small_eigvec(A, w[2], dir); /* not the largest: compute the line direction directly */
        double d0[3] = { P[n - 1][0] - P[0][0], P[n - 1][1] - P[0][1], P[n - 1][2] - P[0][2] };
        const double nd = wt_norm3_f64(d0);
        for (int k = 0; k < 3; ++k) dir[k] = d0[k] / (nd > 0 ? nd : 1);
        const double a = wt_dot3_f64(ref, dir);
        for (int k = 0; k < 3; ++k) nrm[k] = ref[k] - a * dir[k];
        double nn = wt_norm3_f64(nrm);
        if (!(nn > 1e-6)) { /* the line runs along the reference: any perpendicular */
            const double ax[3] = { 1, 0, 0 };
            wt_cross3_f64(dir, ax, nrm);
            nn = wt_norm3_f64(nrm);
            if (!(nn > 1e-6)) { const double ay[3] = { 0, 1, 0 }; wt_cross3_f64(dir, ay, nrm); nn = wt_norm3_f64(nrm); }
        }
        for (int k = 0; k < 3; ++k) nrm[k] /= nn;
    } else {
        small_eigvec(A, w[0], nrm);
    }
    double dmax = 0;
    for (int i = 0; i < n; ++i) {
        const double d[3] = { P[i][0] - c[0], P[i][1] - c[1], P[i][2] - c[2] };
        dmax = fmax(dmax, fabs(wt_dot3_f64(d, nrm)));
    }
    if (dmax > 0.5 * o->fit_tol_m) return 0;
    /* orient toward the reference normal (default +z; a vertical plane: +x, then +y) */
    double sgn = wt_dot3_f64(nrm, ref);
    if (fabs(sgn) < 1e-9) sgn = fabs(nrm[0]) > 1e-9 ? nrm[0] : nrm[1];
    if (sgn < 0)
        for (int k = 0; k < 3; ++k) nrm[k] = -nrm[k];
    for (int i = 0; i < n; ++i) {
        const double d[3] = { P[i][0] - c[0], P[i][1] - c[1], P[i][2] - c[2] };
        const double h = wt_dot3_f64(d, nrm);
        hoff[i] = h;
        for (int k = 0; k < 3; ++k) P[i][k] -= h * nrm[k];
    }
    memcpy(f->plane_n, nrm, sizeof nrm);
    f->plane_dev_m = dmax;
    return 1;
}

static void sub3(double o[3], const double a[3], const double b[3])
{
    for (int k = 0; k < 3; ++k) o[k] = a[k] - b[k];
}

static double turn_at(const double (*P)[3], int i)
{
    double a[3], b[3];
    sub3(a, P[i], P[i - 1]);
    sub3(b, P[i + 1], P[i]);
    const double c = wt_dot3_f64(a, b) / (wt_norm3_f64(a) * wt_norm3_f64(b));
    return acos(fmax(-1.0, fmin(1.0, c)));
}

/* ============================================================ entry */

typedef struct {
    double (*P)[3];
    double (*ang)[2];
    double (*rotv)[3];
    int *rows;
    int n, cap;
} pbuf;

static int pb_push(pbuf *b, const double p[3], const double *ang, const double *rv, int row)
{
    if (b->n == b->cap) {
        b->cap = b->cap ? 2 * b->cap : 256;
        double (*np)[3] = realloc(b->P, (size_t)b->cap * sizeof *np);
        if (!np) return -1;
        b->P = np;
        double (*na)[2] = realloc(b->ang, (size_t)b->cap * sizeof *na);
        if (!na) return -1;
        b->ang = na;
        double (*nr)[3] = realloc(b->rotv, (size_t)b->cap * sizeof *nr);
        if (!nr) return -1;
        b->rotv = nr;
        int *nrow = realloc(b->rows, (size_t)b->cap * sizeof *nrow);
        if (!nrow) return -1;
        b->rows = nrow;
    }
    memcpy(b->P[b->n], p, 3 * sizeof *p);
    b->ang[b->n][0] = ang ? ang[0] : 0;
    b->ang[b->n][1] = ang ? ang[1] : 0;
    for (int k = 0; k < 3; ++k) b->rotv[b->n][k] = rv ? rv[k] : 0;
    b->rows[b->n] = row;
    b->n++;
    return 0;
}

/* points strictly between a and b, at most `spacing` apart */
static int densify(pbuf *q, const double a[3], const double b[3], double spacing, const double *ang, const double *rv,
                   int row)
{
    double d[3];
    sub3(d, b, a);
    const int k = (int)ceil(wt_norm3_f64(d) / spacing);
    const double a0[3] = { a[0], a[1], a[2] };
    for (int j = 1; j < k; ++j) {
        double p[3];
        for (int i = 0; i < 3; ++i) p[i] = a0[i] + d[i] * j / k;
        if (pb_push(q, p, ang, rv, row)) return -1;
    }
    return 0;
}

static void pb_free(pbuf *b)
{
    free(b->P); free(b->ang); free(b->rotv); free(b->rows);
    memset(b, 0, sizeof *b);
}

static int check_seam(wt_points_fit *f, char *err, size_t errlen)
{
    wt_seam_def_f64 d;
    wt_seam_def_f32 d32;
    wt_seam_def_default_f64(&d, WT_SEAM_POINTS);
    wt_seam_def_default_f32(&d32, WT_SEAM_POINTS);
    for (int i = 0; i < 16; i += 5) { d.place[i] = 1; d32.place[i] = 1; }
    wt_points_def(f, &d, &d32);
    static wt_seam_f64 sm;
    static wt_seam_f32 sm32;
    wt_status st;
    st = wt_seam_init_f64(&sm, &d, NULL, 0);
    if (st != WT_OK) return ferr(err, errlen, "the fitted table is invalid (%s)", wt_status_str(st));
    st = wt_seam_init_f32(&sm32, &d32, NULL, 0);
    if (st != WT_OK) return ferr(err, errlen, "the fitted table is invalid in single precision (%s)", wt_status_str(st));
    const double L = wt_seam_length_f64(&sm);
    f->length_m = L;
    long ns = (long)ceil(L / 0.001);
    if (ns > 200000) ns = 200000;
    if (ns < 16) ns = 16;
    for (long k = 0; k <= ns; ++k) {
        const double s = L * (double)k / (double)ns;
        wt_seam_point_f64 pt;
        st = wt_seam_eval_f64(&sm, s, &pt);
        if (st != WT_OK)
            return ferr(err, errlen, "the seam has no torch frame at s = %.4f m (%.4f, %.4f, %.4f) (%s): %s", s,
                        pt.p_m[0], pt.p_m[1], pt.p_m[2], wt_status_str(st),
                        f->outward ? "normal=outward needs curvature everywhere" : "the curve runs along normal=");
        if (f->has_angles && (fabs(pt.taught_rad[0]) >= 85 * DEG || fabs(pt.taught_rad[1]) >= 85 * DEG))
            return ferr(err, errlen, "the fitted taught angles reach %.1f° / %.1f° at s = %.4f m: beyond ±85°",
                        pt.taught_rad[0] / DEG, pt.taught_rad[1] / DEG, s);
    }
    return 0;
}

int wt_points_fit_arrays(const double (*Pin)[3], const double (*angin)[2], const double (*rotin)[3], const int *rowsin,
                         int n, const wt_points_opts *o, const char *where, wt_points_fit **out, char *err,
                         size_t errlen)
{
    *out = NULL;
    char e2[400];
    if (n < 2) return ferr(err, errlen, "%s: %d point%s: a seam needs at least 2", where, n, n == 1 ? "" : "s");
    wt_points_fit *f = calloc(1, sizeof *f);
    if (!f) return ferr(err, errlen, "out of memory");
    snprintf(f->source, sizeof f->source, "%s", where);
    f->n_rows = n;
    f->outward = o->outward;
    f->has_angles = angin || rotin;
    pbuf b = { 0 }, q = { 0 };
    int rc = -1;
    pfit F;
    memset(&F, 0, sizeof F);
    double *dev = NULL, *hoff = NULL;
    /* drop duplicates */
    for (int i = 0; i < n; ++i) {
        const int row = rowsin ? rowsin[i] : i + 1;
        if (b.n) {
            double d[3];
            sub3(d, Pin[i], b.P[b.n - 1]);
            if (wt_norm3_f64(d) < 1e-9) { f->n_dup++; continue; }
        }
        if (pb_push(&b, Pin[i], angin ? angin[i] : NULL, rotin ? rotin[i] : NULL, row)) goto oom;
    }
    if (b.n < 2) { ferr(err, errlen, "%s: all points coincide", where); goto done; }
    /* corners */
    int corner_idx[WT_POINTS_MAX_CORNERS + 2], ncorner = 0;
    for (int i = 1; i + 1 < b.n; ++i) {
        const double th = turn_at((const double (*)[3])b.P, i);
        if (th > o->corner_angle_rad) {
            if (o->corner == WT_CORNER_NONE) {
                ferr(err, errlen, "%s: row %d: a corner (the path turns by %.1f°, more than corner_angle=%.0f°): "
                                  "choose corner=split (stop there) or corner=blend:R (round it with radius R), or a larger "
                                  "corner_angle= if the points are only sparse on a smooth curve",
                     where, b.rows[i], th / DEG, o->corner_angle_rad / DEG);
                goto done;
            }
            if (th > 179 * DEG) {
                ferr(err, errlen, "%s: row %d: the path reverses (%.1f°): split it into two seams", where, b.rows[i],
                     th / DEG);
                goto done;
            }
            if (ncorner == WT_POINTS_MAX_CORNERS) {
                ferr(err, errlen, "%s: more than %d corners", where, WT_POINTS_MAX_CORNERS);
                goto done;
            }
            corner_idx[ncorner] = i;
            f->corners[ncorner].row = b.rows[i];
            f->corners[ncorner].angle_rad = th;
            ++ncorner;
        }
    }
    f->n_corners = ncorner;
    /* blends: replace the polyline within R tan(θ/2) of each corner by the arc */
    if (o->corner == WT_CORNER_BLEND && ncorner) {
        const double R = o->blend_radius_m;
        double *cum = malloc((size_t)b.n * sizeof *cum), *lo = malloc((size_t)ncorner * sizeof *lo),
               *hi = malloc((size_t)ncorner * sizeof *hi);
        if (!cum || !lo || !hi) { free(cum); free(lo); free(hi); goto oom; }
        cum[0] = 0;
        for (int i = 1; i < b.n; ++i) {
            double d[3];
            sub3(d, b.P[i], b.P[i - 1]);
            cum[i] = cum[i - 1] + wt_norm3_f64(d);
        }
        for (int k = 0; k < ncorner; ++k) {
            const double delta = R * tan(f->corners[k].angle_rad / 2);
            lo[k] = cum[corner_idx[k]] - delta;
            hi[k] = cum[corner_idx[k]] + delta;
            const double before = k ? hi[k - 1] : 0.0, after = k + 1 < ncorner ? cum[corner_idx[k + 1]] : cum[b.n - 1];
            if (!(lo[k] > before + 1e-9) || !(hi[k] < after - 1e-9)) {
                ferr(err, errlen, "%s: row %d: corner=blend:%g needs %.4g mm of path on each side of the corner, "
                                  "but the %s is nearer: use a smaller radius or corner=split", where,
                     b.rows[corner_idx[k]], R, delta * 1e3,
                     lo[k] > before + 1e-9 ? (k + 1 < ncorner ? "next corner" : "end") : (k ? "previous blend" : "start"));
                free(cum); free(lo); free(hi);
                goto done;
            }
        }
        int next = 0;
        double T2[3] = { 0, 0, 0 }, t2_spacing = 0;
        for (int i = 0; i < b.n; ++i) {
            if (next < ncorner && i == corner_idx[next]) {
                const int c = i;
                const double th = f->corners[next].angle_rad, delta = R * tan(th / 2);
                double din[3], dout[3], bis[3], C[3], T1[3], ax[3], e0[3], e1[3];
                sub3(din, b.P[c], b.P[c - 1]);
                sub3(dout, b.P[c + 1], b.P[c]);
                const double ni = wt_norm3_f64(din), no = wt_norm3_f64(dout);
                for (int k = 0; k < 3; ++k) { din[k] /= ni; dout[k] /= no; bis[k] = dout[k] - din[k]; }
                const double nb = wt_norm3_f64(bis);
                for (int k = 0; k < 3; ++k) {
                    bis[k] /= nb;
                    C[k] = b.P[c][k] + R / cos(th / 2) * bis[k];
                    T1[k] = b.P[c][k] - delta * din[k];
                }
                wt_cross3_f64(din, dout, ax);
                const double na = wt_norm3_f64(ax);
                for (int k = 0; k < 3; ++k) ax[k] /= na;
                sub3(e0, T1, C);
                wt_cross3_f64(ax, e0, e1);
                int K = (int)ceil(th / (3 * DEG));
                if (K < 8) K = 8;
                /* the straight legs at the arc's spacing (a quintic needs data
                 * to turn from the line into the arc): from the last kept point
                 * to T1, and (below) from T2 to the next kept point */
                const double spacing = R * th / K;
                if (q.n && densify(&q, q.P[q.n - 1], T1, spacing, b.ang[c], b.rotv[c], -b.rows[c])) { free(cum); free(lo); free(hi); goto oom; }
                for (int j = 0; j <= K; ++j) {
                    const double ph = th * j / K;
                    double p[3];
                    for (int k = 0; k < 3; ++k) p[k] = C[k] + cos(ph) * e0[k] + sin(ph) * e1[k];
                    if (pb_push(&q, p, b.ang[c], b.rotv[c], -b.rows[c])) { free(cum); free(lo); free(hi); goto oom; }
                }
                for (int k = 0; k < 3; ++k) T2[k] = q.P[q.n - 1][k];
                t2_spacing = spacing;
                f->corners[next].cut_m = R / cos(th / 2) - R;
                f->blend_cut_max_m = fmax(f->blend_cut_max_m, f->corners[next].cut_m);
                ++next;
                continue;
            }
            int inside = 0;
            for (int k = 0; k < ncorner; ++k)
                if (cum[i] >= lo[k] - 1e-12 && cum[i] <= hi[k] + 1e-12) inside = 1;
            if (!inside && t2_spacing > 0) {
                if (densify(&q, T2, b.P[i], t2_spacing, b.ang[i], b.rotv[i], -b.rows[i])) { free(cum); free(lo); free(hi); goto oom; }
                t2_spacing = 0;
            }
            if (!inside && pb_push(&q, b.P[i], b.ang[i], b.rotv[i], b.rows[i])) { free(cum); free(lo); free(hi); goto oom; }
        }
        free(cum); free(lo); free(hi);
        pb_free(&b);
        b = q;
        memset(&q, 0, sizeof q);
        ncorner = 0; /* one piece */
    }
    /* planar? (projects the points onto the plane) */
    dev = calloc((size_t)b.n, sizeof *dev);
    hoff = calloc((size_t)b.n, sizeof *hoff);
    if (!dev || !hoff) goto oom;
    f->planar = planarise(f, b.P, b.n, o, hoff);
    if (o->has_normal) {
        memcpy(f->normal, o->normal, sizeof f->normal);
    } else if (f->planar) {
        memcpy(f->normal, f->plane_n, sizeof f->normal);
    } else {
        f->normal[0] = 0; f->normal[1] = 0; f->normal[2] = 1;
    }
    /* pieces: the in-plane tolerance leaves room for the projection */
    wt_points_opts o2 = *o;
    if (f->planar) o2.fit_tol_m = sqrt(fmax(o->fit_tol_m * o->fit_tol_m - f->plane_dev_m * f->plane_dev_m, 0.25 * o->fit_tol_m * o->fit_tol_m));
    double s = 0, sq = 0;
    unsigned cap = 0;
    int start = 0;
    f->nseg = 0;
    for (int pi = 0; pi <= ncorner; ++pi) {
        const int end = pi < ncorner ? corner_idx[pi] : b.n - 1;
        piece pc = { (const double (*)[3])(b.P + start), f->has_angles ? b.ang + start : NULL,
                     rotin ? (const double (*)[3])(b.rotv + start) : NULL, b.rows + start, end - start + 1 };
        memset(&F, 0, sizeof F);
        int bad = 0;
        double adev = 0;
        if (fit_piece(f, &pc, &o2, &F, dev + start, &bad, &adev, e2, sizeof e2)) {
            ferr(err, errlen, "%s: %s", where, e2);
            free(F.b.U); free(F.c); free(F.ca); free(F.u);
            goto done;
        }
        f->ang_dev_max_rad = fmax(f->ang_dev_max_rad, adev);
        f->seg_span0[f->nseg++] = f->nspans;
        if (emit_spans(f, &F, f->has_angles, &s, &cap)) { free(F.b.U); free(F.c); free(F.ca); free(F.u); goto oom; }
        free(F.b.U); free(F.c); free(F.ca); free(F.u);
        memset(&F, 0, sizeof F);
        start = end;
    }
    /* deviation of the given points from the curve (their projection onto the plane included) */
    {
        int cnt = 0;
        f->dev_max_row = abs(b.rows[0]);
        for (int i = 0; i < b.n; ++i) {
            if (b.rows[i] < 0) continue; /* blend arc samples */
            const double d = sqrt(dev[i] * dev[i] + hoff[i] * hoff[i]);
            if (d > f->dev_max_m) { f->dev_max_m = d; f->dev_max_row = b.rows[i]; }
            sq += d * d;
            ++cnt;
        }
        f->dev_rms_m = cnt ? sqrt(sq / cnt) : 0;
        if (f->dev_max_m > o->fit_tol_m) {
            ferr(err, errlen, "%s: fit deviation %.4g mm at row %d exceeds fit_tol=%.4g mm", where, f->dev_max_m * 1e3,
                 f->dev_max_row, o->fit_tol_m * 1e3);
            goto done;
        }
    }
    f->n_used = b.n;
    f->spans32 = malloc((size_t)f->nspans * sizeof *f->spans32);
    if (!f->spans32) goto oom;
    for (unsigned j = 0; j < f->nspans; ++j) {
        const wt_spline_span_f64 *a = &f->spans64[j];
        wt_spline_span_f32 *c = &f->spans32[j];
        for (int k = 0; k < 6; ++k) {
            for (int i = 0; i < 3; ++i) c->c[k][i] = (float)a->c[k][i];
            for (int i = 0; i < 2; ++i) c->ang[k][i] = (float)a->ang[k][i];
        }
        c->s0_m = (float)a->s0_m;
        c->len_m = wt_spline_arc_f32(c, 1.0f);
    }
    if (check_seam(f, e2, sizeof e2)) { ferr(err, errlen, "%s: %s", where, e2); goto done; }
    *out = f;
    f = NULL;
    rc = 0;
    goto done;
oom:
    ferr(err, errlen, "%s: out of memory", where);
done:
    free(dev);
    free(hoff);
    pb_free(&b);
    pb_free(&q);
    wt_points_free(f);
    return rc;
}

/* ============================================================ input */

static int is_num(const char *t)
{
    double v;
    return wt_parse_number(t, &v) == 0;
}

static char *trim(char *t)
{
    while (isspace((unsigned char)*t)) ++t;
    char *e = t + strlen(t);
    while (e > t && isspace((unsigned char)e[-1])) *--e = '\0';
    return t;
}

/* columns: 0..2 xyz, 3..4 work travel (deg), 5..7 rx ry rz */
static int parse_csv(const char *text, const char *where, const wt_points_opts *o, wt_points_fit **out, char *err,
                     size_t errlen)
{
    static const char *const names[] = { "x", "y", "z", "work", "travel", "rx", "ry", "rz" };
    int col[8], ncol = 0, have_header = 0;
    for (int k = 0; k < 8; ++k) col[k] = -1;
    double (*P)[3] = NULL, (*A)[2] = NULL, (*Rv)[3] = NULL;
    int *rows = NULL, n = 0, cap = 0, rc = -1, line = 0;
    const char *p = text;
    while (*p) {
        const char *nl = strchr(p, '\n');
        const size_t len = nl ? (size_t)(nl - p) : strlen(p);
        ++line;
        char buf[1024];
        if (len >= sizeof buf) { ferr(err, errlen, "%s:%d: line longer than %zu characters", where, line, sizeof buf - 1); goto out; }
        memcpy(buf, p, len);
        buf[len] = '\0';
        p += len + (nl ? 1 : 0);
        char *h = strchr(buf, '#');
        if (h) *h = '\0';
        char *t = trim(buf);
        if (!*t) continue;
        char *fld[16];
        int nf = 0;
        for (char *q = t;;) {
            if (nf == 16) { ferr(err, errlen, "%s:%d: more than 16 columns", where, line); goto out; }
            char *c = strchr(q, ',');
            if (c) *c = '\0';
            fld[nf++] = trim(q);
            if (!c) break;
            q = c + 1;
        }
        if (!ncol) {
            int numeric = 1;
            for (int i = 0; i < nf; ++i) numeric &= is_num(fld[i]);
            if (!numeric) { /* the header */
                for (int i = 0; i < nf; ++i) {
                    for (char *c = fld[i]; *c; ++c) *c = (char)tolower((unsigned char)*c);
                    int k = -1;
                    for (int j = 0; j < 8; ++j)
                        if (!strcmp(fld[i], names[j])) k = j;
                    if (k < 0) { ferr(err, errlen, "%s:%d: unknown column '%s' (known: x y z, work travel in degrees, or rx ry rz rotation vector in rad)", where, line, fld[i]); goto out; }
                    if (col[k] >= 0) { ferr(err, errlen, "%s:%d: column '%s' given twice", where, line, fld[i]); goto out; }
                    col[k] = i;
                }
                ncol = nf;
                have_header = 1;
                if (col[0] < 0 || col[1] < 0 || col[2] < 0) { ferr(err, errlen, "%s:%d: the header needs the columns x, y and z", where, line); goto out; }
                if ((col[3] >= 0) != (col[4] >= 0)) { ferr(err, errlen, "%s:%d: give both work and travel (degrees), or neither", where, line); goto out; }
                { const int nr = (col[5] >= 0) + (col[6] >= 0) + (col[7] >= 0); if (nr != 0 && nr != 3) { ferr(err, errlen, "%s:%d: give all of rx, ry, rz, or none", where, line); goto out; } }
                if (col[3] >= 0 && col[5] >= 0) { ferr(err, errlen, "%s:%d: work/travel and rx/ry/rz: give one orientation form", where, line); goto out; }
                continue;
            }
            if (nf == 3 || nf == 5 || nf == 6) {
                for (int k = 0; k < 3; ++k) col[k] = k;
                if (nf == 5) { col[3] = 3; col[4] = 4; }
                if (nf == 6) { col[5] = 3; col[6] = 4; col[7] = 5; }
                ncol = nf;
            } else {
                ferr(err, errlen, "%s:%d: %d columns without a header: expected x,y,z (3), x,y,z,work,travel (5) or x,y,z,rx,ry,rz (6)", where, line, nf);
                goto out;
            }
        }
        if (nf != ncol) { ferr(err, errlen, "%s:%d: %d values, expected %d (as the %s)", where, line, nf, ncol, have_header ? "header" : "first row"); goto out; }
        double v[8] = { 0 };
        for (int k = 0; k < 8; ++k) {
            if (col[k] < 0) continue;
            const int r = wt_parse_number(fld[col[k]], &v[k]);
            if (r) { ferr(err, errlen, "%s:%d: %s = '%s' is not a %snumber", where, line, names[k], fld[col[k]], r == -2 ? "finite " : ""); goto out; }
        }
        if (n == MAX_POINTS) { ferr(err, errlen, "%s:%d: more than %d points", where, line, MAX_POINTS); goto out; }
        if (n == cap) {
            cap = cap ? 2 * cap : 256;
            void *a = realloc(P, (size_t)cap * sizeof *P), *b = realloc(A, (size_t)cap * sizeof *A);
            if (a) P = a;
            if (b) A = b;
            void *c = realloc(Rv, (size_t)cap * sizeof *Rv), *d = realloc(rows, (size_t)cap * sizeof *rows);
            if (c) Rv = c;
            if (d) rows = d;
            if (!a || !b || !c || !d) { ferr(err, errlen, "%s: out of memory", where); goto out; }
        }
        for (int k = 0; k < 3; ++k) P[n][k] = v[k];
        A[n][0] = v[3] * DEG;
        A[n][1] = v[4] * DEG;
        for (int k = 0; k < 3; ++k) Rv[n][k] = v[5 + k];
        if (col[3] >= 0 && (!(fabs(v[3]) < 85) || !(fabs(v[4]) < 85))) { ferr(err, errlen, "%s:%d: work=%g travel=%g: must be within ±85 degrees", where, line, v[3], v[4]); goto out; }
        rows[n++] = line;
    }
    if (!ncol || n == 0) { ferr(err, errlen, "%s: no points", where); goto out; }
    rc = wt_points_fit_arrays((const double (*)[3])P, col[3] >= 0 ? (const double (*)[2])A : NULL,
                              col[5] >= 0 ? (const double (*)[3])Rv : NULL, rows, n, o, where, out, err, errlen);
out:
    free(P); free(A); free(Rv); free(rows);
    return rc;
}

/* A points file: the one reader of user-named files (host/textfile.h:
 * regular files only, a FIFO cannot hang), at most 64 MiB. */
static char *read_all(const char *path, char *err, size_t errlen)
{
    char *buf;
    if (wt_read_text_file(path, 64u << 20, &buf, NULL, err, errlen)) return NULL;
    return buf;
}

/* The DXF converter's CSV on stdout (scripts/dxf_points.py, ezdxf in .venv). */
char *wt_points_dxf_csv(const char *path, const char *entity, const char *step, char *err, size_t errlen)
{
    char py[4096], script[4096];
    if (wt_check_user_file(path, 64u << 20, err, errlen)) return NULL; /* a FIFO would hang the converter */
    wt_python_path(py, sizeof py);
    if (wt_data_path("scripts/dxf_points.py", script, sizeof script)) {
        ferr(err, errlen, "%s: the DXF converter %s is missing", path, script);
        return NULL;
    }
    char errpath[] = "/tmp/weldtrack-dxf-XXXXXX";
    const int efd = mkstemp(errpath);
    int pfd[2];
    if (efd < 0 || pipe(pfd)) { ferr(err, errlen, "%s: cannot start the DXF converter: %s", path, strerror(errno)); if (efd >= 0) { close(efd); unlink(errpath); } return NULL; }
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(pfd[1], 1);
        dup2(efd, 2);
        close(pfd[0]);
        close(pfd[1]);
        const char *av[8];
        int k = 0;
        av[k++] = py;
        av[k++] = script;
        av[k++] = path;
        if (entity) { av[k++] = "--entity"; av[k++] = entity; }
        if (step) { av[k++] = "--step"; av[k++] = step; }
        av[k] = NULL;
        execvp(py, (char *const *)av);
        fprintf(stderr, "dxf: cannot run %s: %s (run `make deps`, or set WELDTRACK_PYTHON)\n", py, strerror(errno));
        _exit(127);
    }
    close(pfd[1]);
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (buf && len + 4097 > cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) { free(buf); buf = NULL; }
            else buf = nb;
        }
        char tmp[4096];
        const ssize_t got = read(pfd[0], buf ? buf + len : tmp, 4096);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) break;
        if (buf) len += (size_t)got;
    }
    close(pfd[0]);
    int status = 0;
    const int w = pid > 0 ? (int)waitpid(pid, &status, 0) : -1;
    char emsg[600] = "";
    const ssize_t el = pread(efd, emsg, sizeof emsg - 1, 0);
    emsg[el > 0 ? el : 0] = '\0';
    close(efd);
    unlink(errpath);
    char *nlp = strchr(emsg, '\n');
    if (nlp) *nlp = '\0';
    if (pid < 0 || w < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        free(buf);
        ferr(err, errlen, "%s: %s", path, emsg[0] ? emsg : "the DXF converter failed");
        return NULL;
    }
    if (!buf) { ferr(err, errlen, "%s: out of memory", path); return NULL; }
    buf[len] = '\0';
    return buf;
}

static int has_suffix(const char *s, const char *suf)
{
    const size_t a = strlen(s), b = strlen(suf);
    return a >= b && !strcasecmp(s + a - b, suf);
}

int wt_points_build(const char *path, const wt_points_opts *o, wt_points_fit **out, char *err, size_t errlen)
{
    *out = NULL;
    const int dxf = has_suffix(path, ".dxf");
    char *text = dxf ? wt_points_dxf_csv(path, o->entity, NULL, err, errlen) : read_all(path, err, errlen);
    if (!text) return -1;
    char where[600];
    snprintf(where, sizeof where, dxf ? "%s (converted)" : "%s", path);
    const int rc = parse_csv(text, where, o, out, err, errlen);
    free(text);
    if (!rc) snprintf((*out)->source, sizeof (*out)->source, "%s", path);
    return rc;
}

void wt_points_def(const wt_points_fit *f, wt_seam_def_f64 *d, wt_seam_def_f32 *d32)
{
    d->kind = WT_SEAM_POINTS;
    memset(&d->u.points, 0, sizeof d->u.points);
    wt_seam_points_def_f64 *p = &d->u.points;
    p->spans = f->spans64;
    p->nspans = f->nspans;
    p->nseg = f->nseg;
    for (unsigned k = 0; k < f->nseg; ++k) p->seg_span0[k] = f->seg_span0[k];
    p->outward = f->outward;
    p->planar = f->planar;
    for (int i = 0; i < 3; ++i) { p->normal[i] = f->normal[i]; p->plane_n[i] = f->plane_n[i]; }
    if (d32) {
        d32->kind = WT_SEAM_POINTS;
        memset(&d32->u.points, 0, sizeof d32->u.points);
        wt_seam_points_def_f32 *q = &d32->u.points;
        q->spans = f->spans32;
        q->nspans = f->nspans;
        q->nseg = f->nseg;
        for (unsigned k = 0; k < f->nseg; ++k) q->seg_span0[k] = f->seg_span0[k];
        q->outward = f->outward;
        q->planar = f->planar;
        for (int i = 0; i < 3; ++i) { q->normal[i] = (float)f->normal[i]; q->plane_n[i] = (float)f->plane_n[i]; }
    }
}

void wt_points_describe(const wt_points_fit *f, char *buf, size_t len)
{
    int n = snprintf(buf, len, "points: %s: %d rows", f->source, f->n_rows);
    if (f->n_dup && n < (int)len) n += snprintf(buf + n, len - (size_t)n, " (%d duplicates dropped)", f->n_dup);
    if (n < (int)len)
        n += snprintf(buf + n, len - (size_t)n, ", %u spans in %u piece%s, %d corner%s", f->nspans, f->nseg,
                      f->nseg == 1 ? "" : "s", f->n_corners, f->n_corners == 1 ? "" : "s");
    if (f->blend_cut_max_m > 0 && n < (int)len)
        n += snprintf(buf + n, len - (size_t)n, " (blended, corner cut up to %.3f mm)", f->blend_cut_max_m * 1e3);
    if (n < (int)len)
        n += snprintf(buf + n, len - (size_t)n, "; deviation max %.3g mm (row %d), rms %.3g mm", f->dev_max_m * 1e3,
                      f->dev_max_row, f->dev_rms_m * 1e3);
    if (f->planar && n < (int)len) n += snprintf(buf + n, len - (size_t)n, "; planar (%.2g mm off the plane)", f->plane_dev_m * 1e3);
    if (f->has_angles && n < (int)len)
        n += snprintf(buf + n, len - (size_t)n, "; taught angles within %.3f deg", f->ang_dev_max_rad / DEG);
    if (n < (int)len) snprintf(buf + n, len - (size_t)n, "; length %.4f m", f->length_m);
}

int wt_seam_check_stops(const wt_seam_f32 *sm, const wt_torch_cfg_f32 *torch, char *err, size_t errlen)
{
    const uint32_t n = wt_seam_segments_f32(sm);
    for (uint32_t k = 1; k < n; ++k) {
        float s0, len;
        int link;
        if (wt_seam_segment_f32(sm, k, &s0, &len, &link) != WT_OK) return ferr(err, errlen, "seam: bad segment %u", k);
        wt_seam_point_f32 a, b;
        wt_torch_target_f32 ta, tb;
        const float before = s0 - 1e-6f * (s0 > 1.0f ? s0 : 1.0f);
        if (wt_seam_eval_f32(sm, before, &a) != WT_OK || wt_seam_eval_f32(sm, s0, &b) != WT_OK ||
            wt_torch_target_at_f32(&a, torch, 0, 0, NULL, &ta) != WT_OK ||
            wt_torch_target_at_f32(&b, torch, 0, 0, NULL, &tb) != WT_OK)
            return ferr(err, errlen, "seam: cannot evaluate the torch at the corner s = %.4f m", (double)s0);
        /* angle of Ra^T Rb */
        double tr = 0;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) tr += (double)ta.T[4 * r + c] * (double)tb.T[4 * r + c];
        const double ang = acos(fmax(-1.0, fmin(1.0, (tr - 1) / 2)));
        if (ang > 1.0 * DEG)
            return ferr(err, errlen, "the torch turns by %.1f° at the corner s = %.4f m (%.4f, %.4f, %.4f): the controller "
                                     "stops there but does not reorient in place; round it (points: corner=blend:R) "
                                     "or weld the pieces as separate jobs", ang / DEG, (double)s0, (double)b.p_m[0],
                        (double)b.p_m[1], (double)b.p_m[2]);
    }
    return 0;
}
