/* wt_linalg_impl.inc — template body of wt_linalg.h; instantiated by
 * wt_linalg_f32.c and wt_linalg_f64.c (see wt_real_f32.h). Not a header. */
#include "wt_linalg.h"

#include <stdint.h>

typedef WT_REAL real;

#include "wt_template.h" /* WT_LA_CORE, WT_LA_BY_SIZE */

void WT_SFX(wt_tf_mul)(const real A[16], const real B[16], real C[16])
{
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            real s = WT_C(0.0);
            for (int k = 0; k < 4; ++k) s += A[4 * r + k] * B[4 * k + c];
            C[4 * r + c] = s;
        }
}

void WT_SFX(wt_tf_identity)(real T[16])
{
    for (int i = 0; i < 16; ++i) T[i] = (i % 5 == 0) ? WT_C(1.0) : WT_C(0.0);
}

void WT_SFX(wt_tf_inv)(const real T[16], real Ti[16])
{
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Ti[4 * r + c] = T[4 * c + r];
    for (int r = 0; r < 3; ++r)
        Ti[4 * r + 3] = -(Ti[4 * r + 0] * T[3] + Ti[4 * r + 1] * T[7] + Ti[4 * r + 2] * T[11]);
    Ti[12] = WT_C(0.0); Ti[13] = WT_C(0.0); Ti[14] = WT_C(0.0); Ti[15] = WT_C(1.0);
}

void WT_SFX(wt_tf_from_pose)(const real p[3], const real r[3], real T[16])
{
    const real th2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const real th = WT_SQRT(th2);
    real a, b; /* R = I + a[r]x + b[r]x² */
    if (th < WT_C(1e-4)) {
        a = WT_C(1.0) - th2 / WT_C(6.0);
        b = WT_C(0.5) - th2 / WT_C(24.0);
    } else {
        a = WT_SIN(th) / th;
        b = (WT_C(1.0) - WT_COS(th)) / th2;
    }
    const real x = r[0], y = r[1], z = r[2];
    T[0] = WT_C(1.0) - b * (y * y + z * z);
    T[1] = -a * z + b * x * y;
    T[2] = a * y + b * x * z;
    T[4] = a * z + b * x * y;
    T[5] = WT_C(1.0) - b * (x * x + z * z);
    T[6] = -a * x + b * y * z;
    T[8] = -a * y + b * x * z;
    T[9] = a * x + b * y * z;
    T[10] = WT_C(1.0) - b * (x * x + y * y);
    T[3] = p[0]; T[7] = p[1]; T[11] = p[2];
    T[12] = WT_C(0.0); T[13] = WT_C(0.0); T[14] = WT_C(0.0); T[15] = WT_C(1.0);
}

void WT_SFX(wt_rotvec_from_tf)(const real T[16], real r[3])
{
    const real R00 = T[0], R01 = T[1], R02 = T[2];
    const real R10 = T[4], R11 = T[5], R12 = T[6];
    const real R20 = T[8], R21 = T[9], R22 = T[10];
    real c = (R00 + R11 + R22 - WT_C(1.0)) * WT_C(0.5);
    if (c > WT_C(1.0)) c = WT_C(1.0);
    if (c < WT_C(-1.0)) c = WT_C(-1.0);
    const real vx = R21 - R12, vy = R02 - R20, vz = R10 - R01; /* 2 sin θ · axis */
    const real v2 = vx * vx + vy * vy + vz * vz;              /* 4 sin² θ */
    /* Small angles (the tracking errors, every cycle): θ/(2 sin θ) =
     * asin(x)/(2x), x = sin θ, from its series — no atan2. Its first
     * omitted term, (35/1152) x⁸, is below the precision's epsilon for
     * x² < 0.01 (float) / 2e-4 (double). */
    const real x2max = WT_EPS > WT_C(1e-10) ? WT_C(1e-2) : WT_C(2e-4);
    if (c > WT_C(0.0) && v2 < WT_C(4.0) * x2max) {
        const real x2 = WT_C(0.25) * v2;
        const real k = WT_C(0.5) * (WT_C(1.0) + x2 * (WT_C(1.0) / WT_C(6.0) +
                                               x2 * (WT_C(3.0) / WT_C(40.0) + x2 * (WT_C(5.0) / WT_C(112.0)))));
        r[0] = k * vx; r[1] = k * vy; r[2] = k * vz;
        return;
    }
    const real s2 = WT_SQRT(v2); /* 2 sin θ */
    const real th = WT_ATAN2(s2, WT_C(2.0) * c);
    if (th < WT_C(1e-3)) {
        /* θ/(2 sin θ) ≈ 1/2 + θ²/12 */
        const real k = WT_C(0.5) + th * th / WT_C(12.0);
        r[0] = k * vx; r[1] = k * vy; r[2] = k * vz;
        return;
    }
    if (th < WT_C(3.14159265358979323846) - WT_C(1e-2)) {
        const real k = th / s2;
        r[0] = k * vx; r[1] = k * vy; r[2] = k * vz;
        return;
    }
    /* Near π: axis from the symmetric part, R + Rᵀ = 2cI + 2(1−c) a aᵀ.
     * Take the largest diagonal for the stable column, sign from the skew part. */
    const real omc = WT_C(1.0) - c;
    real ax, ay, az;
    if (R00 >= R11 && R00 >= R22) {
        ax = WT_SQRT(WT_FMAX((R00 - c) / omc, WT_C(0.0)));
        ay = (R01 + R10) / (WT_C(2.0) * omc * ax);
        az = (R02 + R20) / (WT_C(2.0) * omc * ax);
        if (vx < WT_C(0.0)) { ax = -ax; ay = -ay; az = -az; }
    } else if (R11 >= R22) {
        ay = WT_SQRT(WT_FMAX((R11 - c) / omc, WT_C(0.0)));
        ax = (R01 + R10) / (WT_C(2.0) * omc * ay);
        az = (R12 + R21) / (WT_C(2.0) * omc * ay);
        if (vy < WT_C(0.0)) { ax = -ax; ay = -ay; az = -az; }
    } else {
        az = WT_SQRT(WT_FMAX((R22 - c) / omc, WT_C(0.0)));
        ax = (R02 + R20) / (WT_C(2.0) * omc * az);
        ay = (R12 + R21) / (WT_C(2.0) * omc * az);
        if (vz < WT_C(0.0)) { ax = -ax; ay = -ay; az = -az; }
    }
    const real n = WT_SQRT(ax * ax + ay * ay + az * az);
    r[0] = th * ax / n; r[1] = th * ay / n; r[2] = th * az / n;
}

void WT_SFX(wt_cross3)(const real a[3], const real b[3], real c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

real WT_SFX(wt_dot3)(const real a[3], const real b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

real WT_SFX(wt_norm3)(const real a[3])
{
    return WT_SQRT(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

WT_LA_CORE wt_status WT_SFX(lu_factor_core)(real *M, int n, uint8_t piv[], real rel_tol)
{
    real amax = WT_C(0.0);
    for (int i = 0; i < n * n; ++i)
        if (WT_FABS(M[i]) > amax) amax = WT_FABS(M[i]);
    if (rel_tol <= WT_C(0.0)) rel_tol = WT_C(16.0) * WT_EPS * (real)n;
    if (!(amax > WT_C(0.0))) return WT_E_SINGULAR;
    const real tiny = rel_tol * amax;
    WT_UNROLL
    for (int k = 0; k < n; ++k) {
        int p = k;
        real best = WT_FABS(M[k * n + k]);
        WT_UNROLL
        for (int i = k + 1; i < n; ++i)
            if (WT_FABS(M[i * n + k]) > best) {
                best = WT_FABS(M[i * n + k]);
                p = i;
            }
        if (!(best > tiny)) return WT_E_SINGULAR;
        piv[k] = (uint8_t)p;
        if (p != k)
            for (int j = 0; j < n; ++j) {
                const real t = M[k * n + j]; M[k * n + j] = M[p * n + j]; M[p * n + j] = t;
            }
        const real inv = WT_C(1.0) / M[k * n + k];
        for (int i = k + 1; i < n; ++i) {
            const real f = M[i * n + k] * inv;
            M[i * n + k] = f;
            for (int j = k + 1; j < n; ++j) M[i * n + j] -= f * M[k * n + j];
        }
    }
    return WT_OK;
}

WT_LA_CORE void WT_SFX(lu_subst_core)(const real *M, int n, const uint8_t piv[], const real *b, real *x)
{
    real y[WT_LA_MAX];
    for (int i = 0; i < n; ++i) y[i] = b[i];
    /* P b first (the factorisation swapped whole rows, multipliers too), then L */
    for (int k = 0; k < n; ++k) {
        const int p = piv[k];
        if (p != k) { const real t = y[k]; y[k] = y[p]; y[p] = t; }
    }
    for (int k = 0; k < n; ++k)
        for (int i = k + 1; i < n; ++i) y[i] -= M[i * n + k] * y[k];
    for (int i = n - 1; i >= 0; --i) {
        real s = y[i];
        for (int j = i + 1; j < n; ++j) s -= M[i * n + j] * x[j];
        x[i] = s / M[i * n + i];
    }
}

WT_LA_CORE wt_status WT_SFX(chol_factor_core)(const real *A, int n, real *L)
{
    real dmax = WT_C(0.0);
    WT_UNROLL
    for (int i = 0; i < n; ++i)
        if (WT_FABS(A[i * n + i]) > dmax) dmax = WT_FABS(A[i * n + i]);
    const real tiny = WT_C(64.0) * WT_EPS * dmax;
    WT_UNROLL
    for (int j = 0; j < n; ++j) {
        real s = A[j * n + j];
        WT_UNROLL
        for (int k = 0; k < j; ++k) s -= L[j * n + k] * L[j * n + k];
        if (!(s > tiny)) return WT_E_SINGULAR;
        const real dinv = WT_C(1.0) / WT_SQRT(s);
        L[j * n + j] = dinv;
        WT_UNROLL
        for (int i = j + 1; i < n; ++i) {
            real t = A[i * n + j];
            WT_UNROLL
            for (int k = 0; k < j; ++k) t -= L[i * n + k] * L[j * n + k];
            L[i * n + j] = t * dinv;
        }
    }
    return WT_OK;
}

WT_LA_CORE void WT_SFX(chol_subst_core)(const real *L, int n, const real *b, real *x)
{
    real y[WT_LA_MAX];
    for (int i = 0; i < n; ++i) {
        real s = b[i];
        for (int k = 0; k < i; ++k) s -= L[i * n + k] * y[k];
        y[i] = s * L[i * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        real s = y[i];
        for (int k = i + 1; k < n; ++k) s -= L[k * n + i] * x[k];
        x[i] = s * L[i * n + i];
    }
}

WT_LA_CORE void WT_SFX(gram_core)(const real *J, int m, int n, real *G)
{
    if (n <= m) {
        WT_UNROLL
        for (int i = 0; i < n; ++i)
            WT_UNROLL
            for (int j = 0; j <= i; ++j) {
                real s = WT_C(0.0);
                WT_UNROLL
                for (int k = 0; k < m; ++k) s += J[k * n + i] * J[k * n + j];
                G[i * n + j] = G[j * n + i] = s;
            }
    } else {
        WT_UNROLL
        for (int i = 0; i < m; ++i)
            WT_UNROLL
            for (int j = 0; j <= i; ++j) {
                real s = WT_C(0.0);
                WT_UNROLL
                for (int k = 0; k < n; ++k) s += J[i * n + k] * J[j * n + k];
                G[i * m + j] = G[j * m + i] = s;
            }
    }
}

wt_status WT_SFX(wt_lu_factor)(real *M, int n, uint8_t piv[], real rel_tol)
{
    wt_status st;
    WT_LA_BY_SIZE(n, st = WT_SFX(lu_factor_core)(M, 2, piv, rel_tol), st = WT_SFX(lu_factor_core)(M, 3, piv, rel_tol),
                  st = WT_SFX(lu_factor_core)(M, 6, piv, rel_tol), st = WT_SFX(lu_factor_core)(M, n, piv, rel_tol));
    return st;
}

void WT_SFX(wt_lu_subst)(const real *M, int n, const uint8_t piv[], const real *b, real *x)
{
    WT_LA_BY_SIZE(n, WT_SFX(lu_subst_core)(M, 2, piv, b, x), WT_SFX(lu_subst_core)(M, 3, piv, b, x),
                  WT_SFX(lu_subst_core)(M, 6, piv, b, x), WT_SFX(lu_subst_core)(M, n, piv, b, x));
}

wt_status WT_SFX(wt_chol_factor)(const real *A, int n, real *L)
{
    wt_status st;
    WT_LA_BY_SIZE(n, st = WT_SFX(chol_factor_core)(A, 2, L), st = WT_SFX(chol_factor_core)(A, 3, L),
                  st = WT_SFX(chol_factor_core)(A, 6, L), st = WT_SFX(chol_factor_core)(A, n, L));
    return st;
}

void WT_SFX(wt_chol_subst)(const real *L, int n, const real *b, real *x)
{
    WT_LA_BY_SIZE(n, WT_SFX(chol_subst_core)(L, 2, b, x), WT_SFX(chol_subst_core)(L, 3, b, x),
                  WT_SFX(chol_subst_core)(L, 6, b, x), WT_SFX(chol_subst_core)(L, n, b, x));
}

void WT_SFX(wt_gram)(const real *J, int m, int n, real *G)
{
    if (m == n) {
        WT_LA_BY_SIZE(n, WT_SFX(gram_core)(J, 2, 2, G), WT_SFX(gram_core)(J, 3, 3, G), WT_SFX(gram_core)(J, 6, 6, G),
                      WT_SFX(gram_core)(J, n, n, G));
    } else {
        WT_SFX(gram_core)(J, m, n, G);
    }
}

wt_status WT_SFX(wt_lu_solve)(const real *A, int n, const real *b, real *x, real rel_tol)
{
    if (!A || !b || !x || n < 1 || n > WT_LA_MAX) return WT_E_ARG;
    real M[WT_LA_MAX * WT_LA_MAX];
    uint8_t piv[WT_LA_MAX];
    for (int i = 0; i < n; ++i) {
        if (!WT_ISFINITE(b[i])) return WT_E_NONFINITE;
        for (int j = 0; j < n; ++j) {
            const real v = A[i * n + j];
            if (!WT_ISFINITE(v)) return WT_E_NONFINITE;
            M[i * n + j] = v;
        }
    }
    const wt_status st = WT_SFX(wt_lu_factor)(M, n, piv, rel_tol);
    if (st != WT_OK) return st;
    WT_SFX(wt_lu_subst)(M, n, piv, b, x);
    return WT_OK;
}

wt_status WT_SFX(wt_chol_solve)(const real *A, int n, const real *b, real *x)
{
    if (!A || !b || !x || n < 1 || n > WT_LA_MAX) return WT_E_ARG;
    real L[WT_LA_MAX * WT_LA_MAX];
    for (int i = 0; i < n; ++i) {
        if (!WT_ISFINITE(b[i])) return WT_E_NONFINITE;
        for (int j = 0; j < n; ++j)
            if (!WT_ISFINITE(A[i * n + j])) return WT_E_NONFINITE;
    }
    const wt_status st = WT_SFX(wt_chol_factor)(A, n, L);
    if (st != WT_OK) return st;
    WT_SFX(wt_chol_subst)(L, n, b, x);
    return WT_OK;
}

wt_status WT_SFX(wt_dls_solve)(const real *J, int m, int n, const real *e, real lambda, real *dq)
{
    if (!J || !e || !dq || m < 1 || n < 1 || m > WT_LA_MAX || n > WT_LA_MAX) return WT_E_ARG;
    real G[WT_LA_MAX * WT_LA_MAX], L[WT_LA_MAX * WT_LA_MAX], y[WT_LA_MAX];
    const real l2 = lambda * lambda;
    const int k = n <= m ? n : m;
    WT_SFX(wt_gram)(J, m, n, G);
    for (int i = 0; i < k; ++i) G[i * k + i] += l2;
    /* G + λ²I is symmetric positive (semi)definite: Cholesky; an LU would
     * not help where it is singular */
    const wt_status st = WT_SFX(wt_chol_factor)(G, k, L);
    if (st != WT_OK) return st;
    if (n <= m) {
        /* (JᵀJ + λ²I) dq = Jᵀ e */
        for (int i = 0; i < n; ++i) {
            real s = WT_C(0.0);
            for (int r = 0; r < m; ++r) s += J[r * n + i] * e[r];
            y[i] = s;
        }
        WT_SFX(wt_chol_subst)(L, n, y, dq);
        return WT_OK;
    }
    /* dq = Jᵀ (JJᵀ + λ²I)⁻¹ e */
    WT_SFX(wt_chol_subst)(L, m, e, y);
    for (int c = 0; c < n; ++c) {
        real s = WT_C(0.0);
        for (int i = 0; i < m; ++i) s += J[i * n + c] * y[i];
        dq[c] = s;
    }
    return WT_OK;
}

void WT_SFX(wt_sym_eig)(const real *A, int n, real *w)
{
    real M[WT_LA_MAX * WT_LA_MAX];
    if (n < 1 || n > WT_LA_MAX) return;
    for (int i = 0; i < n * n; ++i) M[i] = A[i];
    for (int sweep = 0; sweep < 12; ++sweep) {
        real off = WT_C(0.0), diag = WT_C(0.0);
        for (int p = 0; p < n; ++p) {
            diag += M[p * n + p] * M[p * n + p];
            for (int q = p + 1; q < n; ++q) off += M[p * n + q] * M[p * n + q];
        }
        if (!(off > WT_EPS * WT_EPS * diag)) break;
        for (int p = 0; p < n; ++p)
            for (int q = p + 1; q < n; ++q) {
                const real apq = M[p * n + q];
                if (!(WT_FABS(apq) > WT_C(0.0))) continue;
                const real theta = (M[q * n + q] - M[p * n + p]) / (WT_C(2.0) * apq);
                const real t = (theta >= WT_C(0.0) ? WT_C(1.0) : WT_C(-1.0)) /
                               (WT_FABS(theta) + WT_SQRT(theta * theta + WT_C(1.0)));
                const real c = WT_C(1.0) / WT_SQRT(t * t + WT_C(1.0)), s = t * c;
                for (int k = 0; k < n; ++k) {
                    const real mkp = M[k * n + p], mkq = M[k * n + q];
                    M[k * n + p] = c * mkp - s * mkq;
                    M[k * n + q] = s * mkp + c * mkq;
                }
                for (int k = 0; k < n; ++k) {
                    const real mpk = M[p * n + k], mqk = M[q * n + k];
                    M[p * n + k] = c * mpk - s * mqk;
                    M[q * n + k] = s * mpk + c * mqk;
                }
            }
    }
    for (int i = 0; i < n; ++i) w[i] = M[i * n + i];
    for (int i = 1; i < n; ++i) { /* insertion sort, n <= 6 */
        const real v = w[i];
        int j = i - 1;
        while (j >= 0 && w[j] > v) { w[j + 1] = w[j]; --j; }
        w[j + 1] = v;
    }
}

real WT_SFX(wt_sigma_min)(const real *J, int m, int n)
{
    if (!J || m < 1 || n < 1 || m > WT_LA_MAX || n > WT_LA_MAX) return WT_C(0.0);
    real G[WT_LA_MAX * WT_LA_MAX], w[WT_LA_MAX];
    const int k = m < n ? m : n;
    WT_SFX(wt_gram)(J, m, n, G);
    WT_SFX(wt_sym_eig)(G, k, w);
    return w[0] > WT_C(0.0) ? WT_SQRT(w[0]) : WT_C(0.0);
}
