/* wt_law_impl.inc — the numeric cores of wt_law.h's tracking laws, written
 * once over WT_REAL. The firmware instantiates them in float (wt_law.c); the
 * operation-count test instantiates them with a counting scalar. Not a header.
 * Callers have validated every pointer, size and gain. */
#include <stdint.h>

#include "wt_linalg.h"

typedef WT_REAL real;

#include "wt_template.h" /* WT_LA_CORE */

/* Cartesian law (wt_law.h, law 1). v_ref/a_ref are 6-vectors (linear,
 * angular). e, ed: the 6-row error and its rate (rows not computed are 0).
 * v2 (m entries, task-row order, may be NULL): a second right-hand side
 * solved with the same J_task and damping into x2 (the friction
 * feed-forward's q̇* = J_task⁺ ẋ*), sharing the factorisation. */
WT_LA_CORE wt_status WT_SFX(ctrl_track_cart_core)(real l1, real l2, real sd, real dmax, int n, int m,
                                                  const uint8_t rows[], const real T[16], const real J[],
                                                  const real jdqd[6], const real qd[], const real p_ref[3],
                                                  const real R_ref[9], const real v_ref[6], const real a_ref[6],
                                                  const real v2[], real x2[], real qdd[], real e[6], real ed[6],
                                                  real *sigma, real *damp)
{
    int orient = 0, need[6] = { 0, 0, 0, 0, 0, 0 };
    WT_UNROLL
    for (int k = 0; k < m; ++k) {
        need[rows[k]] = 1;
        if (rows[k] >= 3) orient = 1;
    }
    /* ẋ = J q̇ on the tracked rows; errors e = x* − x, ė = ẋ* − ẋ */
    WT_UNROLL
    for (int r = 0; r < 6; ++r) {
        e[r] = ed[r] = WT_C(0.0);
        if (!need[r]) continue;
        real xd = WT_C(0.0);
        WT_UNROLL
        for (int j = 0; j < n; ++j) xd += J[r * n + j] * qd[j];
        ed[r] = v_ref[r] - xd;
    }
    WT_UNROLL
    for (int r = 0; r < 3; ++r)
        if (need[r]) e[r] = p_ref[r] - T[4 * r + 3];
    if (orient) {
        /* e_R = log(R* Rᵀ)^∨, world axes */
        real Te[16];
        WT_UNROLL
        for (int a = 0; a < 3; ++a) {
            WT_UNROLL
            for (int b = 0; b < 3; ++b)
                Te[4 * a + b] = R_ref[3 * a] * T[4 * b] + R_ref[3 * a + 1] * T[4 * b + 1] +
                                R_ref[3 * a + 2] * T[4 * b + 2];
            Te[4 * a + 3] = WT_C(0.0);
            Te[12 + a] = WT_C(0.0);
        }
        Te[15] = WT_C(1.0);
        real rv[3];
        WT_SFX(wt_rotvec_from_tf)(Te, rv);
        WT_UNROLL
        for (int a = 0; a < 3; ++a)
            if (need[3 + a]) e[3 + a] = rv[a];
    }
    /* ẍ_cmd − J̇q̇ on the task rows, and the task Jacobian */
    const real kd = l1 + l2, kp = l1 * l2;
    real Jt[WT_LA_MAX * WT_LA_MAX], b[WT_LA_MAX];
    WT_UNROLL
    for (int k = 0; k < m; ++k) {
        const int r = rows[k];
        b[k] = a_ref[r] + kd * ed[r] + kp * e[r] - jdqd[r];
        WT_UNROLL
        for (int j = 0; j < n; ++j) Jt[k * n + j] = J[r * n + j];
    }
    /* Damping is needed only where σ_min(J_task) < σ_damp, i.e. where the
     * smallest eigenvalue of G (the smaller Gram matrix, formed once) is
     * below σ_damp². G's Cholesky factor L is needed for the undamped solve
     * anyway; it also bounds that eigenvalue from below for free:
     * λ_min ≥ 1/trace(G⁻¹) = 1/‖L⁻¹‖_F² (L⁻¹ is n³/6 multiply-adds). In the
     * common, well-conditioned case that settles it; otherwise one Cholesky
     * factorisation of G − σ_damp²·I decides exactly, and only where that
     * fails (near a singularity) σ_min is computed (Jacobi sweeps, ≈ 4 300
     * multiplies for 6 axes) to set the damping. The solves use the normal
     * equations (JᵀJ + λ²I) q̈ = Jᵀ b, or q̈ = Jᵀ (JJᵀ + λ²I)⁻¹ b when J_task
     * is wide; both right-hand sides share the factorisation. */
    const int kk = m < n ? m : n;
    real G[WT_LA_MAX * WT_LA_MAX], A[WT_LA_MAX * WT_LA_MAX], L[WT_LA_MAX * WT_LA_MAX];
    WT_SFX(wt_gram)(Jt, m, n, G);
    real s = sd, lam = WT_C(0.0);
    wt_status st = WT_SFX(wt_chol_factor)(G, kk, L);
    int undamped = 0;
    if (st == WT_OK) {
        /* ‖L⁻¹‖_F²: column by column of the inverse of the lower triangle
         * (L stores 1/L_jj on its diagonal) */
        real tr = WT_C(0.0);
        WT_UNROLL
        for (int j = 0; j < kk; ++j) {
            real y[WT_LA_MAX];
            WT_UNROLL
            for (int i = 0; i < j; ++i) y[i] = WT_C(0.0);
            y[j] = L[j * kk + j];
            tr += y[j] * y[j];
            WT_UNROLL
            for (int i = j + 1; i < kk; ++i) {
                real t = WT_C(0.0);
                WT_UNROLL
                for (int c = j; c < i; ++c) t -= L[i * kk + c] * y[c];
                y[i] = t * L[i * kk + i];
                tr += y[i] * y[i];
            }
        }
        undamped = tr * sd * sd <= WT_C(1.0);
        if (!undamped) {
            WT_UNROLL
            for (int i = 0; i < kk * kk; ++i) A[i] = G[i];
            WT_UNROLL
            for (int i = 0; i < kk; ++i) A[i * kk + i] -= sd * sd;
            real Ls[WT_LA_MAX * WT_LA_MAX];
            undamped = WT_SFX(wt_chol_factor)(A, kk, Ls) == WT_OK;
        }
    }
    if (!undamped) {
        s = WT_SFX(wt_sigma_min)(Jt, m, n);
        if (s < sd) {
            const real x = s / sd;
            lam = dmax * WT_SQRT(WT_C(1.0) - x * x);
        }
        st = WT_E_SINGULAR;
    }
    for (int attempt = 0; attempt < 2; ++attempt) {
        if (st != WT_OK) {
            if (attempt == 1) {
                if (!(lam < dmax)) break;
                lam = dmax;
            }
            WT_UNROLL
            for (int i = 0; i < kk * kk; ++i) A[i] = G[i];
            WT_UNROLL
            for (int i = 0; i < kk; ++i) A[i * kk + i] += lam * lam;
            st = WT_SFX(wt_chol_factor)(A, kk, L);
            if (st != WT_OK) continue;
        }
        for (int h = 0; h < (v2 ? 2 : 1); ++h) {
            const real *rhs = h ? v2 : b;
            real *x = h ? x2 : qdd, y[WT_LA_MAX];
            if (n <= m) {
                real g[WT_LA_MAX];
                WT_UNROLL
                for (int i = 0; i < n; ++i) {
                    real t = WT_C(0.0);
                    WT_UNROLL
                    for (int r = 0; r < m; ++r) t += Jt[r * n + i] * rhs[r];
                    g[i] = t;
                }
                WT_SFX(wt_chol_subst)(L, n, g, x);
            } else {
                WT_SFX(wt_chol_subst)(L, m, rhs, y);
                WT_UNROLL
                for (int c = 0; c < n; ++c) {
                    real t = WT_C(0.0);
                    WT_UNROLL
                    for (int i = 0; i < m; ++i) t += Jt[i * n + c] * y[i];
                    x[c] = t;
                }
            }
        }
        break;
    }
    *sigma = s;
    *damp = lam;
    return st;
}

/* The core instantiated for the task shapes of the presets (square 6, 3, 2;
 * least squares 3×2; and 5×6, a pose with a free spin), where the compiler
 * unrolls its small loops, and once with run-time sizes for the rest. */
static wt_status WT_SFX(ctrl_track_cart)(real l1, real l2, real sd, real dmax, int n, int m,
                                         const uint8_t rows[], const real T[16], const real J[],
                                         const real jdqd[6], const real qd[], const real p_ref[3],
                                         const real R_ref[9], const real v_ref[6], const real a_ref[6],
                                         const real v2[], real x2[], real qdd[], real e[6], real ed[6],
                                         real *sigma, real *damp)
{
#define WT_TRACK_AT(M_, N_)                                                                                      \
    WT_SFX(ctrl_track_cart_core)(l1, l2, sd, dmax, N_, M_, rows, T, J, jdqd, qd, p_ref, R_ref, v_ref, a_ref, v2, x2, \
                                 qdd, e, ed, sigma, damp)
    if (m == 6 && n == 6) return WT_TRACK_AT(6, 6);
    if (m == 3 && n == 3) return WT_TRACK_AT(3, 3);
    if (m == 2 && n == 2) return WT_TRACK_AT(2, 2);
    if (m == 3 && n == 2) return WT_TRACK_AT(3, 2);
    if (m == 5 && n == 6) return WT_TRACK_AT(5, 6);
    return WT_TRACK_AT(m, n);
#undef WT_TRACK_AT
}

/* Joint-space law. */
static void WT_SFX(ctrl_track_joint)(real l1, real l2, int n, const real q[], const real qd[],
                                     const real q_ref[], const real qd_ref[], const real qdd_ref[],
                                     real qdd[])
{
    const real kd = l1 + l2, kp = l1 * l2;
    for (int i = 0; i < n; ++i) qdd[i] = qdd_ref[i] + kd * (qd_ref[i] - qd[i]) + kp * (q_ref[i] - q[i]);
}

/* Disturbance observer (wt_law.h, "Disturbance rejection"), per joint: the
 * acceleration the model did not explain over the last update interval T,
 * low-passed,
 *     r = (q̇ − q̇_prev − ∫a)/T,   d ← d + g (r − d),   g = 1 − e^(−ω T)
 * (∫a: the acceleration the torques were computed for, integrated over T),
 * i.e. the nominal-model DOB d = ω/(s + ω) · (s q̇ − a). A joint whose
 * voltage saturated in the interval keeps d (conditional integration: the
 * drive did not deliver what was asked, so the shortfall is no disturbance).
 * |d| is clamped to dmax. d is low-passed once more into avg (gain g2: what
 * the reversal learning reads). qd_prev becomes qd. O(n). */
static inline void WT_SFX(ctrl_dob)(int n, real g, real g2, real inv_T, const real qd[], const real a_int[],
                                    const uint8_t frozen[], const real dmax[], real qd_prev[], real d[], real avg[])
{
    for (int i = 0; i < n; ++i) {
        const real r = (qd[i] - qd_prev[i] - a_int[i]) * inv_T;
        qd_prev[i] = qd[i];
        real di = d[i];
        if (!frozen[i]) {
            di += g * (r - di);
            if (di > dmax[i]) di = dmax[i];
            if (di < -dmax[i]) di = -dmax[i];
            d[i] = di;
        }
        avg[i] += g2 * (di - avg[i]);
    }
}
