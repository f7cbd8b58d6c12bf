/*
 * wt_linalg.h — the small dense linear algebra the control core needs.
 *
 * Every routine exists as _f32 (what the firmware runs; the Cortex-M4F FPU is
 * single precision) and _f64 (same source instantiated in double, used by the
 * host for references and by the simulator's validation). One template,
 * firmware/wt_linalg_impl.inc, so the two cannot drift apart.
 *
 * Storage: matrices are row-major arrays, A[r*cols + c]. Sizes are bounded by
 * WT_LA_MAX (= 6); every routine is O(n³) or less in that bound, loop counts
 * fixed by the arguments, no allocation, no recursion. Outputs may not alias
 * inputs unless a routine says so.
 *
 * Transforms: 4×4 homogeneous, row-major, last row (0 0 0 1) (see wt_robot.h).
 * Rotation vector r: axis·angle, |r| = angle in [0, π].
 */
#ifndef WT_LINALG_H
#define WT_LINALG_H

#include <math.h> /* sinf, cosf: wt_sincos_f32_inline's fallback */
#include <stdint.h>

#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_LA_MAX 6

/* C = A·B for 4×4 homogeneous transforms (general 4×4 product). C may not alias. */
void wt_tf_mul_f32(const float A[16], const float B[16], float C[16]);
void wt_tf_mul_f64(const double A[16], const double B[16], double C[16]);

/* Ti = T⁻¹ for a rigid transform: [Rᵀ, −Rᵀp]. Ti may not alias T. */
void wt_tf_inv_f32(const float T[16], float Ti[16]);
void wt_tf_inv_f64(const double T[16], double Ti[16]);

/* T = identity. */
void wt_tf_identity_f32(float T[16]);
void wt_tf_identity_f64(double T[16]);

/* Rigid transform from position p and rotation vector r (Rodrigues). Exact
 * at r = 0 (series for small angles). */
void wt_tf_from_pose_f32(const float p[3], const float r[3], float T[16]);
void wt_tf_from_pose_f64(const double p[3], const double r[3], double T[16]);

/* Rotation vector of the rotation part of T (log map). Stable near 0 and
 * near π (uses the symmetric part there). |r| <= π. */
void wt_rotvec_from_tf_f32(const float T[16], float r[3]);
void wt_rotvec_from_tf_f64(const double T[16], double r[3]);

/* sin x and cos x at once (x in rad). _f32: Cody–Waite reduction by π/2
 * (three-part constant, exact for |x| <= 8192) and the minimax polynomials
 * of Cephes' sinf/cosf on [−π/4, π/4]; measured error against double
 * <= 1.2e-7 absolute on [−8192, 8192] (tests/unit/test_kin.c); |x| > 8192
 * and NaN/Inf fall back to libm's sinf/cosf (a NaN gives NaN). About 40
 * instructions on the Cortex-M4F, against ~210 for newlib's sinf + cosf.
 * _f64: libm's sin and cos. */
void wt_sincos_f32(float x, float *s, float *c);
void wt_sincos_f64(double x, double *s, double *c);
/* The same, inline (the control cycle's callers: no call, the results in
 * registers; WT_SINCOS of the float templates is this one). */
static inline void wt_sincos_f32_inline(float x, float *s, float *c)
{
    if (!(fabsf(x) <= 8192.0f)) { /* rare (and NaN/Inf): the library */
        *s = sinf(x);
        *c = cosf(x);
        return;
    }
    /* k = nearest integer to x/(π/2); r = x − k·π/2 in three parts (the
     * first two exact for |k| < 2^13), |r| <= π/4 */
    const float fk = x * 0.63661977236758134f;
    const int k = (int)(fk + (fk >= 0.0f ? 0.5f : -0.5f));
    const float kf = (float)k;
    const float r = ((x - kf * 1.5703125f) - kf * 4.837512969970703125e-4f) - kf * 7.54978995489188216e-8f;
    const float z = r * r;
    const float sr = r + r * z * ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f);
    const float cr = 1.0f - 0.5f * z + z * z * ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f);
    switch ((unsigned)k & 3u) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}


/* 1 if every v[i] (n >= 0) is finite: x·0 is NaN exactly for an infinite
 * or NaN x, and a NaN survives the sum — one compare for the whole vector
 * (input validation in the control cycle). Valid under FP contraction, not
 * under -ffinite-math-only. */
static inline int wt_all_finite_f32(const float *v, int n)
{
    float z = 0.0f;
    for (int i = 0; i < n; ++i) z += v[i] * 0.0f;
    return !__builtin_isnan(z);
}

/* (float)v, correctly rounded, without the soft 64-bit conversion
 * (__floatundisf, ~35 instructions on a Cortex-M4F): a value that fits 32
 * bits converts in one instruction; a larger one is shifted into 32 bits
 * with a sticky bit for what was shifted out (round to odd: 32 >= 24 + 2
 * bits, so the one rounding of the float conversion is the correct one) and
 * scaled back by an exact power of two. */
static inline float wt_u64_to_f32(uint64_t v)
{
    const uint32_t hi = (uint32_t)(v >> 32);
    if (!hi) return (float)(uint32_t)v;
#if defined(__GNUC__)
    const int s = 32 - __builtin_clz(hi); /* shift so that v >> s fits 32 bits: s = bits of hi */
#else
    int s = 1;
    for (uint32_t h = hi >> 1; h; h >>= 1) ++s;
#endif
    const uint32_t y = (uint32_t)(v >> s) | (uint32_t)((v & ((1ull << s) - 1u)) != 0u);
    union { uint32_t u; float f; } p2;
    p2.u = (uint32_t)(127 + s) << 23; /* 2^s, s <= 32 */
    return (float)y * p2.f;
}

/* 3-vectors. */
void wt_cross3_f32(const float a[3], const float b[3], float c[3]);
void wt_cross3_f64(const double a[3], const double b[3], double c[3]);
float wt_dot3_f32(const float a[3], const float b[3]);
double wt_dot3_f64(const double a[3], const double b[3]);
float wt_norm3_f32(const float a[3]);
double wt_norm3_f64(const double a[3]);

/* Solve A x = b (n×n, n <= WT_LA_MAX) by LU with partial pivoting.
 * A and b are not modified. A pivot smaller than rel_tol · max|A_ij| (or an
 * all-zero A) returns WT_E_SINGULAR and leaves x unspecified; rel_tol <= 0
 * uses 16·eps·n. Non-finite input returns WT_E_NONFINITE. */
wt_status wt_lu_solve_f32(const float *A, int n, const float *b, float *x, float rel_tol);
wt_status wt_lu_solve_f64(const double *A, int n, const double *b, double *x, double rel_tol);

/* Solve A x = b for symmetric positive-definite A (n <= WT_LA_MAX) by
 * Cholesky. Returns WT_E_SINGULAR when A is not numerically PD. */
wt_status wt_chol_solve_f32(const float *A, int n, const float *b, float *x);
wt_status wt_chol_solve_f64(const double *A, int n, const double *b, double *x);

/* The same in two steps, to solve several right-hand sides with one
 * factorisation. No finiteness checks (the caller's inputs are finite);
 * sizes as above. wt_lu_factor: M (n×n, row-major) is overwritten by its LU
 * factors (unit-lower multipliers below the diagonal), piv[k] the row
 * swapped with k; WT_E_SINGULAR as wt_lu_solve. wt_lu_subst: x = A⁻¹ b.
 * wt_chol_factor: L (n×n, lower triangle used) with L_jj stored as 1/L_jj;
 * WT_E_SINGULAR as wt_chol_solve (A need not be finite-checked again).
 * wt_chol_subst: x = A⁻¹ b. Cost n³/3 resp. n³/6 multiply-adds, then n² per
 * right-hand side. */
wt_status wt_lu_factor_f32(float *M, int n, uint8_t piv[], float rel_tol);
wt_status wt_lu_factor_f64(double *M, int n, uint8_t piv[], double rel_tol);
void wt_lu_subst_f32(const float *M, int n, const uint8_t piv[], const float *b, float *x);
void wt_lu_subst_f64(const double *M, int n, const uint8_t piv[], const double *b, double *x);
wt_status wt_chol_factor_f32(const float *A, int n, float *L);
wt_status wt_chol_factor_f64(const double *A, int n, double *L);
void wt_chol_subst_f32(const float *L, int n, const float *b, float *x);
void wt_chol_subst_f64(const double *L, int n, const double *b, double *x);

/* G = the smaller Gram matrix of J (m×n): JᵀJ (n <= m, n×n) or JJᵀ (m×m),
 * symmetric, computed once per pair. */
void wt_gram_f32(const float *J, int m, int n, float *G);
void wt_gram_f64(const double *J, int m, int n, double *G);

/* Damped least squares for J (m×n, m, n <= WT_LA_MAX):
 *     dq = argmin |J dq − e|² + λ²|dq|²  = (JᵀJ + λ²I)⁻¹ Jᵀ e
 * solved in whichever of the m×m / n×n forms is smaller (Cholesky). λ = 0
 * gives the least-squares / minimum-norm solution and can return
 * WT_E_SINGULAR. */
wt_status wt_dls_solve_f32(const float *J, int m, int n, const float *e, float lambda, float *dq);
wt_status wt_dls_solve_f64(const double *J, int m, int n, const double *e, double lambda, double *dq);

/* Smallest singular value estimate of J (m×n): sqrt of the smallest
 * eigenvalue of the smaller Gram matrix, by Jacobi sweeps (fixed count).
 * Used to decide damping near singularities. */
float wt_sigma_min_f32(const float *J, int m, int n);
double wt_sigma_min_f64(const double *J, int m, int n);

/* Eigenvalues of a symmetric n×n matrix (n <= WT_LA_MAX) by cyclic Jacobi,
 * at most 12 sweeps; ascending order in w. */
void wt_sym_eig_f32(const float *A, int n, float *w);
void wt_sym_eig_f64(const double *A, int n, double *w);

#ifdef __cplusplus
}
#endif
#endif
