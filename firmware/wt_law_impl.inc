/* wt_law_impl.inc — the numeric cores of wt_law.h's tracking laws, written
 * once over WT_REAL. The firmware instantiates them in float (wt_law.c); the
 * operation-count test instantiates them with a counting scalar. Not a header.
 * Callers have validated every pointer, size and gain. */
#include <stdint.h>

#include "wt_linalg.h"

typedef WT_REAL real;

/* Cartesian law (wt_law.h, law 1). v_ref/a_ref are 6-vectors (linear,
 * angular). e, ed: the 6-row error and its rate (rows not computed are 0). */
static wt_status WT_SFX(ctrl_track_cart)(real l1, real l2, real sd, real dmax, int n, int m,
                                         const uint8_t rows[], const real T[16], const real J[],
                                         const real jdqd[6], const real qd[], const real p_ref[3],
                                         const real R_ref[9], const real v_ref[6], const real a_ref[6],
                                         real qdd[], real e[6], real ed[6], real *sigma, real *damp)
{
    int orient = 0, need[6] = { 0, 0, 0, 0, 0, 0 };
    for (int k = 0; k < m; ++k) {
        need[rows[k]] = 1;
        if (rows[k] >= 3) orient = 1;
    }
    /* ẋ = J q̇ on the tracked rows; errors e = x* − x, ė = ẋ* − ẋ */
    for (int r = 0; r < 6; ++r) {
        e[r] = ed[r] = WT_C(0.0);
        if (!need[r]) continue;
        real xd = WT_C(0.0);
        for (int j = 0; j < n; ++j) xd += J[r * n + j] * qd[j];
        ed[r] = v_ref[r] - xd;
    }
    for (int r = 0; r < 3; ++r)
        if (need[r]) e[r] = p_ref[r] - T[4 * r + 3];
    if (orient) {
        /* e_R = log(R* Rᵀ)^∨, world axes */
        real Te[16];
        for (int a = 0; a < 3; ++a) {
            for (int b = 0; b < 3; ++b)
                Te[4 * a + b] = R_ref[3 * a] * T[4 * b] + R_ref[3 * a + 1] * T[4 * b + 1] +
                                R_ref[3 * a + 2] * T[4 * b + 2];
            Te[4 * a + 3] = WT_C(0.0);
            Te[12 + a] = WT_C(0.0);
        }
        Te[15] = WT_C(1.0);
        real rv[3];
        WT_SFX(wt_rotvec_from_tf)(Te, rv);
        for (int a = 0; a < 3; ++a)
            if (need[3 + a]) e[3 + a] = rv[a];
    }
    /* ẍ_cmd − J̇q̇ on the task rows, and the task Jacobian */
    const real kd = l1 + l2, kp = l1 * l2;
    real Jt[WT_LA_MAX * WT_LA_MAX], b[WT_LA_MAX];
    for (int k = 0; k < m; ++k) {
        const int r = rows[k];
        b[k] = a_ref[r] + kd * ed[r] + kp * e[r] - jdqd[r];
        for (int j = 0; j < n; ++j) Jt[k * n + j] = J[r * n + j];
    }
    /* Damping is needed only where σ_min(J_task) < σ_damp. One Cholesky
     * factorisation of G − σ_damp²·I (G the smaller Gram matrix) decides that:
     * it succeeds exactly when every eigenvalue of G exceeds σ_damp², i.e. in
     * the common, well-conditioned case — then no Jacobi sweeps (≈ 4 300
     * multiplies for 6 axes) are spent. Otherwise σ_min is computed. For
     * k <= 3 the sweeps are cheaper than the test: σ_min directly. */
    real s = sd;
    const int kk = m < n ? m : n;
    if (kk <= 3) {
        s = WT_SFX(wt_sigma_min)(Jt, m, n);
    } else {
        const int k = kk;
        real G[WT_LA_MAX * WT_LA_MAX], z[WT_LA_MAX], x[WT_LA_MAX];
        for (int a = 0; a < k; ++a) {
            z[a] = WT_C(1.0);
            for (int c = 0; c < k; ++c) {
                real g = WT_C(0.0);
                if (n <= m)
                    for (int r = 0; r < m; ++r) g += Jt[r * n + a] * Jt[r * n + c];
                else
                    for (int j = 0; j < n; ++j) g += Jt[a * n + j] * Jt[c * n + j];
                G[a * k + c] = g - (a == c ? sd * sd : WT_C(0.0));
            }
        }
        if (WT_SFX(wt_chol_solve)(G, k, z, x) != WT_OK) s = WT_SFX(wt_sigma_min)(Jt, m, n);
    }
    real lam = WT_C(0.0);
    if (s < sd) {
        const real x = s / sd;
        lam = dmax * WT_SQRT(WT_C(1.0) - x * x);
    }
    wt_status st = WT_SFX(wt_dls_solve)(Jt, m, n, b, lam, qdd);
    if (st == WT_E_SINGULAR && lam < dmax) {
        lam = dmax;
        st = WT_SFX(wt_dls_solve)(Jt, m, n, b, lam, qdd);
    }
    *sigma = s;
    *damp = lam;
    return st;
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
 * acceleration the model did not explain over the last period, low-passed,
 *     r = (q̇ − q̇_prev)/dt − a,   d ← d + g (r − d),   g = 1 − e^(−ω dt)
 * (a: the acceleration the last torque was computed for), i.e. the
 * nominal-model DOB d = ω/(s + ω) · (s q̇ − a). A joint whose voltage
 * saturated in the last step keeps d (conditional integration: the drive did
 * not deliver what was asked, so the shortfall is no disturbance). |d| is
 * clamped to dmax. qd_prev becomes qd. O(n). */
static inline void WT_SFX(ctrl_dob)(int n, real g, real dt, const real qd[], const real a[], const uint8_t frozen[],
                                    const real dmax[], real qd_prev[], real d[])
{
    for (int i = 0; i < n; ++i) {
        const real r = (qd[i] - qd_prev[i]) / dt - a[i];
        qd_prev[i] = qd[i];
        if (frozen[i]) continue;
        real di = d[i] + g * (r - d[i]);
        if (di > dmax[i]) di = dmax[i];
        if (di < -dmax[i]) di = -dmax[i];
        d[i] = di;
    }
}
