/* wt_ikx_q31.c — the fixed-point Newton kernels of wt_ikx.h. Integer
 * arithmetic only (no float, no 64-bit division: checked on the Cortex-M3
 * objects by hal/cortexm/backend.mk). Same steps as wt_ikx_f32.c. */
#include "wt_ikx.h"

/* 2/π in Q31: a ratio in Q30 rad times this is the angle in Q31 of π. */
#define TWO_OVER_PI_Q31 1367130551

/* round((a·b + c·d) / 2^31), saturated. The callers pass at least one
 * operand of each product in [−INT32_MAX, INT32_MAX] (sin/cos), so the sum
 * fits in int64. */
static inline q31_t dot2(q31_t a, q31_t b, q31_t c, q31_t d)
{
    return wt_q31_sat64(wt_q_rshift64((int64_t)a * b + (int64_t)c * d, 31));
}

static inline uint64_t sq(q31_t a) { return (uint64_t)((int64_t)a * a); }

/* Q30 rad -> Q31 of π, then clamped to ±max (max > 0). */
static inline q31_t step_angle(q31_t w_q30, q31_t max)
{
    const q31_t a = (q31_t)wt_q_rshift64((int64_t)w_q30 * TWO_OVER_PI_Q31, 31);
    return a > max ? max : (a < -max ? -max : a);
}

static inline q31_t clamp_sym(q31_t a, q31_t max) { return a > max ? max : (a < -max ? -max : a); }

/* Q29 matrix (row-major, n×n) transposed, times (t − o) computed in 64 bits:
 * y = Mᵀ (t − o). 0 if some component does not fit q31. */
static int local_frame(const q31_t *M, int n, const q31_t *t, const q31_t *o, q31_t *y)
{
    int64_t d[3];
    for (int k = 0; k < n; ++k) d[k] = (int64_t)t[k] - o[k]; /* |d| <= 2^32 */
    for (int i = 0; i < n; ++i) {
        int64_t s = 0;
        for (int k = 0; k < n; ++k) s += (int64_t)M[n * k + i] * d[k]; /* |.| < 3·2^61 */
        s = wt_q_rshift64(s, 29);
        if (s > INT32_MAX || s < INT32_MIN) return 0;
        y[i] = (q31_t)s;
    }
    return 1;
}

static int iter_ok(int max_iter) { return max_iter >= 1 && max_iter <= WT_IKX_MAX_ITER; }

wt_status wt_ikx_rtt_q31(const wt_ikx_rtt_cfg_q31 *c, const q31_t target[3], q31_t q[3], int *iters)
{
    if (iters) *iters = 0;
    if (!c || !target || !q || !iter_ok(c->max_iter) || c->sing < 1 || c->max_step < 1) return WT_E_ARG;
    q31_t L[3];
    if (!local_frame(c->R, 3, target, c->o, L)) return WT_E_UNREACHABLE;
    const uint64_t r2 = sq(L[0]) + sq(L[1]);
    if (L[2] < c->q_min[1] || L[2] > c->q_max[1] || r2 < c->r2_lo || r2 > c->r2_hi) return WT_E_UNREACHABLE;
    q31_t q1 = q[0], q2 = q[1], q3 = q[2];
    for (int it = 0; it <= c->max_iter; ++it) {
        q31_t s, co;
        wt_q31_sincos(q1, &s, &co);
        const q31_t rho = wt_q31_add(q3, c->rho0);
        const q31_t ex = wt_q31_add(L[0], wt_q31_mul(rho, s)); /* X − (−ρ s) */
        const q31_t ey = wt_q31_sub(L[1], wt_q31_mul(rho, co));
        const q31_t ez = wt_q31_sub(L[2], q2);
        q[0] = q1;
        q[1] = q2;
        q[2] = q3;
        if (iters) *iters = it;
        if (sq(ex) + sq(ey) + sq(ez) <= c->tol2) {
            if (!c->q1_full_turn && (q1 < c->q_min[0] || q1 > c->q_max[0])) return WT_E_LIMIT;
            for (int j = 1; j < 3; ++j)
                if (q[j] < c->q_min[j] || q[j] > c->q_max[j]) return WT_E_LIMIT;
            return WT_OK;
        }
        if (it == c->max_iter) break;
        if (wt_q31_abs(rho) < c->sing) return WT_E_SINGULAR;
        const q31_t dq3 = dot2(co, ey, -s, ex);  /* −s·ex + c·ey */
        const q31_t tng = dot2(co, ex, s, ey);   /* c·ex + s·ey */
        q31_t w;
        (void)wt_q31_div(tng, rho, 30, &w);      /* tng/ρ in Q30 rad; saturation is a clamp */
        const q31_t dq1 = wt_q31_neg(step_angle(w, c->max_step));
        q1 = wt_q31_angle_add(q1, dq1);
        q2 = wt_q31_add(q2, ez);
        /* the radius keeps its sign: a target behind the arm is reached by
         * turning (q1), not by pushing ρ through the axis (singular) onto the
         * other branch; ρ halves instead */
        const q31_t rho_new = wt_q31_add(rho, dq3);
        q3 = (rho_new > 0) == (rho > 0) && rho_new != 0 ? wt_q31_add(q3, dq3) : wt_q31_sub(q3, rho / 2);
    }
    return WT_E_MAXITER;
}

wt_status wt_ikx_rr_q31(const wt_ikx_rr_cfg_q31 *c, const q31_t target[2], q31_t q[2], int *iters)
{
    if (iters) *iters = 0;
    if (!c || !target || !q || !iter_ok(c->max_iter) || c->sing < 1 || c->max_step < 1 || c->l1 < 1 || c->l2 < 1)
        return WT_E_ARG;
    q31_t L[2];
    if (!local_frame(c->M, 2, target, c->o, L)) return WT_E_UNREACHABLE;
    const uint64_t r2 = sq(L[0]) + sq(L[1]);
    if (r2 < c->r2_lo || r2 > c->r2_hi) return WT_E_UNREACHABLE;
    q31_t q1 = q[0], q2 = q[1];
    for (int it = 0; it <= c->max_iter; ++it) {
        q31_t s1, c1, s12, c12;
        wt_q31_sincos(q1, &s1, &c1);
        wt_q31_sincos(wt_q31_angle_add(wt_q31_angle_add(q1, q2), c->a2), &s12, &c12);
        const q31_t ex = wt_q31_sub(L[0], dot2(c1, c->l1, c12, c->l2));
        const q31_t ey = wt_q31_sub(L[1], dot2(s1, c->l1, s12, c->l2));
        q[0] = q1;
        q[1] = q2;
        if (iters) *iters = it;
        if (sq(ex) + sq(ey) <= c->tol2) {
            for (int j = 0; j < 2; ++j)
                if (!c->full_turn[j] && (q[j] < c->q_min[j] || q[j] > c->q_max[j])) return WT_E_LIMIT;
            return WT_OK;
        }
        if (it == c->max_iter) break;
        const q31_t sn = dot2(s12, c1, -c12, s1); /* sin(q2 + a2) */
        if (wt_q31_abs(sn) < c->sing) return WT_E_SINGULAR;
        const q31_t u12 = dot2(c12, ex, s12, ey), u1 = dot2(c1, ex, s1, ey);
        q31_t w1, w2;
        (void)wt_q31_div(u12, wt_q31_mul(c->l1, sn), 30, &w1); /* Δq1 = u12/(l1 sn) */
        (void)wt_q31_div(u1, wt_q31_mul(c->l2, sn), 30, &w2);  /* u1/(l2 sn) */
        const q31_t a1 = (q31_t)wt_q_rshift64((int64_t)w1 * TWO_OVER_PI_Q31, 31);
        const q31_t a2 = (q31_t)wt_q_rshift64((int64_t)w2 * TWO_OVER_PI_Q31, 31);
        q31_t dq1 = a1, dq2 = wt_q31_sub(wt_q31_neg(a2), a1); /* −u1/(l2 sn) − Δq1 */
        /* a step longer than max_step is shortened, direction kept */
        const q31_t big = wt_q31_abs(dq1) > wt_q31_abs(dq2) ? wt_q31_abs(dq1) : wt_q31_abs(dq2);
        if (big > c->max_step) {
            q31_t f;
            (void)wt_q31_div(c->max_step, big, 31, &f); /* < 1 in Q31 */
            dq1 = wt_q31_mul(dq1, f);
            dq2 = wt_q31_mul(dq2, f);
        }
        q1 = wt_q31_angle_add(q1, dq1);
        q2 = wt_q31_angle_add(q2, dq2);
    }
    return WT_E_MAXITER;
}

wt_status wt_ikx_pp_q31(const wt_ikx_pp_cfg_q31 *c, const q31_t target[2], q31_t q[2], int *iters)
{
    if (iters) *iters = 0;
    if (!c || !target || !q || !iter_ok(c->max_iter)) return WT_E_ARG;
    q31_t q1 = q[0], q2 = q[1];
    for (int it = 0; it <= c->max_iter; ++it) {
        /* x = o + A q (Q29 · pos: |A q| < 2^62) */
        const q31_t x = wt_q31_add(c->o[0], wt_q31_sat64(wt_q_rshift64((int64_t)c->A[0] * q1 + (int64_t)c->A[1] * q2, 29)));
        const q31_t y = wt_q31_add(c->o[1], wt_q31_sat64(wt_q_rshift64((int64_t)c->A[2] * q1 + (int64_t)c->A[3] * q2, 29)));
        const q31_t ex = wt_q31_sub(target[0], x), ey = wt_q31_sub(target[1], y);
        q[0] = q1;
        q[1] = q2;
        if (iters) *iters = it;
        if (sq(ex) + sq(ey) <= c->tol2) {
            for (int j = 0; j < 2; ++j)
                if (q[j] < c->q_min[j] || q[j] > c->q_max[j]) return WT_E_UNREACHABLE;
            return WT_OK;
        }
        if (it == c->max_iter) break;
        q1 = wt_q31_add(q1, wt_q31_sat64(wt_q_rshift64((int64_t)c->Ainv[0] * ex + (int64_t)c->Ainv[1] * ey, 29)));
        q2 = wt_q31_add(q2, wt_q31_sat64(wt_q_rshift64((int64_t)c->Ainv[2] * ex + (int64_t)c->Ainv[3] * ey, 29)));
    }
    return WT_E_MAXITER;
}
