/* wt_ik.c — see wt_ik.h and docs/kinematics.md. */
#include "wt_ik.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

#include "wt_kin.h"
#include "wt_linalg.h"

#define NJ WT_MAX_JOINTS
/* Damping of the Gauss–Newton retry at a stall, relative to max diag(JᵀJ). */
#define GN_MU 1e-7f

#define NEWTON_HANDOVER 1000 /* newton(): not converging by plain steps; LM takes over (not a wt_status) */
/* Newton's steps stay within this fraction of max_step (0.1 rad, 1 cm by
 * default; a tracking step at 1 kHz is ~1e-3 rad): a larger undamped step is
 * the weak direction of a near-singular J, which damping handles better. */
#define NEWTON_STEP_FRAC 0.1f

/* min/max of finite floats without libm calls (fminf/fmaxf are library
 * functions on the Cortex-M4F) */
static inline float min_f(float a, float b) { return a < b ? a : b; }
static inline float max_f(float a, float b) { return a > b ? a : b; }
static inline float clamp_f(float x, float lo, float hi) { return x < lo ? lo : x > hi ? hi : x; }



void wt_ik_default_config(wt_ik_config *cfg)
{
    if (!cfg) return;
    cfg->method = WT_IK_DLS;
    cfg->paper.tol_dq = 1e-3f;
    cfg->paper.tol_task = 1e-3f;
    cfg->paper.pivot_rel_tol = 0.0f;
    cfg->paper.max_iter = 50;
    cfg->dls.tol_pos_m = 1e-5f;
    cfg->dls.tol_rot_rad = 1e-5f;
    cfg->dls.rot_weight_m = 0.2f;
    cfg->dls.lambda0 = 1e-2f;
    cfg->dls.probe_rad = 0.1f;
    cfg->dls.probe_m = 0.01f;
    cfg->dls.max_step_rad = 1.0f;
    cfg->dls.max_step_m = 0.1f;
    cfg->dls.max_iter = 500;
    cfg->dls.restarts = 16;
    cfg->dls.respect_limits = 1;
    cfg->dls.newton = 0;
    cfg->dls.wrap_turns = 1;
    cfg->dls.bound = NULL;
    cfg->dls.kin.n = 0;
    cfg->dls.ikx_kind = 0;
    cfg->dls.ur.ok = 0;
}

wt_status wt_ik_config_bind(wt_ik_config *cfg, const wt_robot *r)
{
    if (!cfg || !r) return WT_E_ARG;
    cfg->dls.bound = NULL;
    cfg->dls.kin.n = 0;
    cfg->dls.ikx_kind = 0;
    cfg->dls.ur.ok = 0;
    const wt_status st = wt_kin_model_init_f32(&cfg->dls.kin, r);
    if (st != WT_OK) return st;
    /* a closed-form class, recognised from the structure (the builders fit
     * and verify the model); none is an answer too */
    if (wt_ikx_rtt_cfg_init(r, &cfg->dls.ikx.rtt) == WT_OK) {
        cfg->dls.ikx_kind = 1;
        /* the solve's parameters (newton_closed uses them as they are) */
        cfg->dls.ikx.rtt.tol_m = cfg->dls.tol_pos_m;
        cfg->dls.ikx.rtt.max_iter = cfg->dls.max_iter <= WT_IKX_MAX_ITER ? cfg->dls.max_iter : WT_IKX_MAX_ITER;
        cfg->dls.ikx.rtt.max_step_rad = NEWTON_STEP_FRAC * cfg->dls.max_step_rad;
    } else if (wt_ikx_rr_cfg_init(r, &cfg->dls.ikx.rr) == WT_OK) {
        cfg->dls.ikx_kind = 2;
    } else if (wt_ikx_pp_cfg_init(r, &cfg->dls.ikx.pp) == WT_OK) {
        cfg->dls.ikx_kind = 3;
    }
    (void)wt_ik_ur_init(r, &cfg->dls.ur); /* ur.ok says whether it is of that family */
    for (int j = 0; j < WT_MAX_JOINTS; ++j) {
        const float lo = j < r->n ? r->j[j].q_min : 0.0f, hi = j < r->n ? r->j[j].q_max : 0.0f;
        cfg->dls.at_lo[j] = lo + 4.0f * FLT_EPSILON * (1.0f + fabsf(lo)); /* = at_lo() below */
        cfg->dls.at_hi[j] = hi - 4.0f * FLT_EPSILON * (1.0f + fabsf(hi));
    }
    cfg->dls.bound = r;
    return WT_OK;
}

void wt_ik_tracking_config(wt_ik_config *cfg, int max_iter)
{
    if (!cfg) return;
    wt_ik_default_config(cfg);
    cfg->dls.restarts = 0;
    cfg->dls.newton = 1;
    cfg->dls.wrap_turns = 0;
    cfg->dls.max_iter = max_iter < 1 ? 1 : max_iter > WT_IK_MAX_ITER ? WT_IK_MAX_ITER : max_iter;
}

/* ------------------------------------------------------------- helpers */

static int finite_pos(float v) { return isfinite(v) && v > 0.0f; }

static wt_status check_common(const wt_robot *r, const float T[16], const float q0[], const wt_ik_result *res,
                              float trace[][NJ], int trace_cap)
{
    if (!r || !T || !q0 || !res || r->n < 1 || r->n > NJ) return WT_E_ARG;
    if (r->task_dim < 1 || r->task_dim > 6) return WT_E_ARG;
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] > 5) return WT_E_ARG;
    if (trace_cap < 0 || (trace_cap > 0 && !trace)) return WT_E_ARG;
    if (!wt_all_finite_f32(T, 16) || !wt_all_finite_f32(q0, r->n)) return WT_E_NONFINITE;
    return WT_OK;
}

/* 1 if a task row is an orientation row. */
static int task_orient(const wt_robot *r)
{
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] >= 3) return 1;
    return 0;
}

/* Position error p* − p and (orient) rotation error log(R* Rᵀ) (world
 * axes; 0 when the task has no orientation row). */
static void pose_error(const float Tt[16], const float T[16], int orient, float dp[3], float rv[3])
{
    dp[0] = Tt[3] - T[3];
    dp[1] = Tt[7] - T[7];
    dp[2] = Tt[11] - T[11];
    if (!orient) {
        rv[0] = rv[1] = rv[2] = 0.0f;
        return;
    }
    float E[16];
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            float s = 0.0f;
            for (int c = 0; c < 3; ++c) s += Tt[4 * a + c] * T[4 * b + c];
            E[4 * a + b] = s;
        }
        E[4 * a + 3] = 0.0f;
    }
    E[12] = E[13] = E[14] = 0.0f;
    E[15] = 1.0f;
    wt_rotvec_from_tf_f32(E, rv);
}

/* Norms of the task's position and rotation parts of (dp, rv). */
static void task_norms(const wt_robot *r, const float dp[3], const float rv[3], float *ep, float *er)
{
    float sp = 0.0f, sr = 0.0f;
    for (int k = 0; k < r->task_dim; ++k) {
        const int row = r->task_rows[k];
        if (row < 3) sp += dp[row] * dp[row];
        else sr += rv[row - 3] * rv[row - 3];
    }
    *ep = sqrtf(sp);
    *er = sqrtf(sr);
}

static void write_trace(float trace[][NJ], int cap, int *len, const float q[], int n)
{
    if (!trace || *len >= cap) return;
    for (int i = 0; i < n; ++i) trace[*len][i] = q[i];
    for (int i = n; i < NJ; ++i) trace[*len][i] = 0.0f;
    ++*len;
}

/* Fill the diagnostic fields of res for configuration q. */
static void finish_result(const wt_robot *r, const float Tt[16], const float q[], wt_ik_result *res)
{
    float T[16], dp[3], rv[3];
    for (int i = 0; i < NJ; ++i) res->q[i] = i < r->n ? q[i] : 0.0f;
    if (wt_fk_f32(r, q, T) != WT_OK) { /* q is finite by construction; keep the fields defined */
        res->err_pos_m = res->err_rot_rad = FLT_MAX;
        res->p_m[0] = res->p_m[1] = res->p_m[2] = 0.0f;
        res->in_limits = 0;
        return;
    }
    pose_error(Tt, T, task_orient(r), dp, rv);
    task_norms(r, dp, rv, &res->err_pos_m, &res->err_rot_rad);
    res->p_m[0] = T[3];
    res->p_m[1] = T[7];
    res->p_m[2] = T[11];
    res->in_limits = (uint8_t)wt_robot_within_limits(r, q);
}

wt_status wt_ik_task_error_f32(const wt_robot *r, const float T_target[16], const float q[],
                               float *err_pos_m, float *err_rot_rad, float p_m[3])
{
    if (!r || !T_target || !q || !err_pos_m || !err_rot_rad || r->n < 1 || r->n > NJ) return WT_E_ARG;
    if (r->task_dim < 1 || r->task_dim > 6) return WT_E_ARG;
    for (int k = 0; k < r->task_dim; ++k)
        if (r->task_rows[k] > 5) return WT_E_ARG;
    for (int i = 0; i < 16; ++i)
        if (!isfinite(T_target[i])) return WT_E_NONFINITE;
    float T[16], dp[3], rv[3];
    const wt_status st = wt_fk_f32(r, q, T);
    if (st != WT_OK) return st;
    pose_error(T_target, T, task_orient(r), dp, rv);
    task_norms(r, dp, rv, err_pos_m, err_rot_rad);
    if (p_m) { p_m[0] = T[3]; p_m[1] = T[7]; p_m[2] = T[11]; }
    return WT_OK;
}

/* ------------------------------------------------------- paper's method */

/* The T elements the paper matches: index into T[16]. Returns m or 0. */
static int paper_elements(const wt_robot *r, int idx[6])
{
    if (r->task_dim == 6) {
        /* t12 t13 t23 t14 t24 t34 (eq. 9) */
        idx[0] = 1; idx[1] = 2; idx[2] = 6; idx[3] = 3; idx[4] = 7; idx[5] = 11;
        return 6;
    }
    for (int k = 0; k < r->task_dim; ++k) {
        const int row = r->task_rows[k];
        if (row > 2) return 0;
        idx[k] = 4 * row + 3; /* t14 t24 t34 */
    }
    return r->task_dim;
}

wt_status wt_ik_paper_f32(const wt_robot *r, const wt_ik_paper_config *cfg, const float T_target[16],
                          const float q0[], wt_ik_result *res, float trace[][WT_MAX_JOINTS], int trace_cap)
{
    wt_status st = check_common(r, T_target, q0, res, trace, trace_cap);
    if (st != WT_OK) return st;
    if (!cfg || !finite_pos(cfg->tol_dq) || !finite_pos(cfg->tol_task) || !isfinite(cfg->pivot_rel_tol) ||
        cfg->max_iter < 1 || cfg->max_iter > WT_IK_MAX_ITER)
        return WT_E_ARG;
    int idx[6];
    const int m = paper_elements(r, idx), n = r->n;
    if (m == 0) return WT_E_ARG;

    float q[NJ] = { 0.0f };
    for (int i = 0; i < n; ++i) q[i] = q0[i];
    int len = 0, iters = 0;
    float resid = FLT_MAX;
    int measured = 0;
    wt_status out = WT_E_MAXITER;
    for (int k = 1; k <= cfg->max_iter; ++k) {
        float dT[NJ][16], T[16], A[36], b[6], dq[NJ];
        st = wt_fk_dq_f32(r, q, dT, T);
        if (st != WT_OK) { out = st; break; }
        for (int i = 0; i < m; ++i) {
            b[i] = T_target[idx[i]] - T[idx[i]];
            for (int j = 0; j < n; ++j) A[i * n + j] = dT[j][idx[i]];
        }
        if (m == n) st = wt_lu_solve_f32(A, n, b, dq, cfg->pivot_rel_tol);
        else st = wt_dls_solve_f32(A, m, n, b, 0.0f, dq);
        if (st != WT_OK) { out = WT_E_SINGULAR; break; }
        float qn[NJ] = { 0.0f }, step = 0.0f;
        int ok = 1;
        for (int j = 0; j < n; ++j) {
            qn[j] = q[j] + dq[j];
            if (!isfinite(qn[j])) ok = 0;
            if (fabsf(dq[j]) > step) step = fabsf(dq[j]);
        }
        if (!ok) { out = WT_E_RANGE; break; } /* the step overflowed: keep the last finite iterate */
        for (int j = 0; j < n; ++j) q[j] = qn[j];
        iters = k;
        write_trace(trace, trace_cap, &len, q, n);
        if (step <= cfg->tol_dq) {
            float Tq[16];
            st = wt_fk_f32(r, q, Tq);
            if (st != WT_OK) { out = st; break; }
            resid = 0.0f;
            measured = 1;
            for (int i = 0; i < m; ++i) {
                const float d = fabsf(T_target[idx[i]] - Tq[idx[i]]);
                if (d > resid) resid = d;
            }
            out = resid <= cfg->tol_task ? WT_OK : WT_E_UNREACHABLE;
            break;
        }
    }
    if (!measured) { /* not measured at the stop: measure now */
        float Tq[16];
        if (wt_fk_f32(r, q, Tq) == WT_OK) {
            resid = 0.0f;
            for (int i = 0; i < m; ++i) {
                const float d = fabsf(T_target[idx[i]] - Tq[idx[i]]);
                if (d > resid) resid = d;
            }
        }
    }
    finish_result(r, T_target, q, res);
    res->iterations = iters;
    res->trace_len = len;
    res->err_task = resid;
    res->at_limit = 0;
    return out;
}

/* ------------------------------------------------------------ DLS / LM */

typedef struct {
    float e[6];       /* weighted task error */
    float p[3];       /* TCP position (for accurate decreases of the position rows) */
    float c;          /* |e|² */
    float ep, er;     /* position / rotation error norms */
    float J[36];      /* weighted task Jacobian, m×n (last: eval_copy leaves it) */
} lm_eval;

/* Copy an evaluation without its Jacobian (what the results and the
 * decrease need; the 36 floats of J are not copied every accepted step). */
static inline void eval_copy(lm_eval *dst, const lm_eval *src)
{
    for (int k = 0; k < 6; ++k) dst->e[k] = src->e[k];
    dst->p[0] = src->p[0];
    dst->p[1] = src->p[1];
    dst->p[2] = src->p[2];
    dst->c = src->c;
    dst->ep = src->ep;
    dst->er = src->er;
}

/* Everything one solve needs. */
typedef struct {
    const wt_robot *r;
    const wt_kin_model_f32 *kin; /* the robot's precomputed chain */
    const wt_ik_dls_config *cfg;
    const float *Tt;
    int orient;                  /* the task has orientation rows */
    float lo[NJ], hi[NJ];
    unsigned wraps;              /* bit j: revolute joint j with a range >= 2π (see wrap_into) */
    float (*trace)[NJ];
    int trace_cap, trace_len;
    int iters; /* used so far, all attempts */
} lm_ctx;

/* The error at q (FK), keeping the frames for lm_eval_jac. */
static wt_status lm_eval_fk(const lm_ctx *cx, const float q[], lm_eval *ev, float R[][9], float o[][3])
{
    const wt_robot *r = cx->r;
    float T[16], dp[3], rv[3];
    const int m = r->task_dim;
    const float w = cx->cfg->rot_weight_m;
    const wt_status st = wt_kin_frames_f32(cx->kin, q, R, o, T);
    if (st != WT_OK) return st;
    pose_error(cx->Tt, T, cx->orient, dp, rv);
    task_norms(r, dp, rv, &ev->ep, &ev->er);
    ev->p[0] = T[3];
    ev->p[1] = T[7];
    ev->p[2] = T[11];
    float c = 0.0f;
    for (int k = 0; k < m; ++k) {
        const int row = r->task_rows[k];
        ev->e[k] = row < 3 ? dp[row] : w * rv[row - 3];
        c += ev->e[k] * ev->e[k];
    }
    ev->c = c;
    return WT_OK;
}

/* The weighted task Jacobian at the point lm_eval_fk evaluated (its frames). */
static void lm_eval_jac(const lm_ctx *cx, lm_eval *ev, const float R[][9], const float o[][3])
{
    const wt_robot *r = cx->r;
    const int n = r->n, m = r->task_dim;
    const float w = cx->cfg->rot_weight_m;
    float J6[36];
    wt_kin_jacobian_from_frames_f32(cx->kin, R, o, ev->p, J6);
    for (int k = 0; k < m; ++k) {
        const int row = r->task_rows[k];
        const float s = row < 3 ? 1.0f : w;
        for (int j = 0; j < n; ++j) ev->J[k * n + j] = s * J6[row * n + j];
    }
}

/* Error (and, want_J, the weighted task Jacobian) at q. */
static wt_status lm_evaluate(const lm_ctx *cx, const float q[], lm_eval *ev, int want_J)
{
    float R[NJ + 1][9], o[NJ + 1][3];
    const wt_status st = lm_eval_fk(cx, q, ev, R, o);
    if (st != WT_OK) return st;
    if (want_J) lm_eval_jac(cx, ev, (const float(*)[9])R, (const float(*)[3])o);
    return WT_OK;
}

/* The diagnostic fields of res from an evaluation at q. */
static void result_from_eval(const wt_robot *r, const float q[], const lm_eval *ev, wt_ik_result *res)
{
    for (int i = 0; i < NJ; ++i) res->q[i] = i < r->n ? q[i] : 0.0f;
    res->err_pos_m = ev->ep;
    res->err_rot_rad = ev->er;
    res->p_m[0] = ev->p[0];
    res->p_m[1] = ev->p[1];
    res->p_m[2] = ev->p[2];
    /* (res->in_limits: the caller's, with the at-limit flags) */
}

/* H = JᵀJ, g = Jᵀe */
static void lm_normal(const lm_eval *ev, int m, int n, float H[36], float g[6], float *dmax)
{
    *dmax = 0.0f;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j <= i; ++j) {
            float s = 0.0f;
            for (int k = 0; k < m; ++k) s += ev->J[k * n + i] * ev->J[k * n + j];
            H[i * n + j] = s;
            H[j * n + i] = s;
        }
        float s = 0.0f;
        for (int k = 0; k < m; ++k) s += ev->J[k * n + i] * ev->e[k];
        g[i] = s;
        if (H[i * n + i] > *dmax) *dmax = H[i * n + i];
    }
}

static int lm_converged(const lm_eval *ev, const wt_ik_dls_config *cfg)
{
    return ev->ep <= cfg->tol_pos_m && ev->er <= cfg->tol_rot_rad;
}

/* Solve (H_F + μI) d_F = g_F over the free joints F (mask); d = 0 elsewhere. */
static wt_status lm_solve_free(const float H[36], const float g[6], int n, unsigned mask, float mu, float d[6])
{
    int map[NJ], nf = 0;
    for (int j = 0; j < n; ++j) {
        d[j] = 0.0f;
        if (mask & (1u << j)) map[nf++] = j;
    }
    if (nf == 0) return WT_OK;
    float A[36], b[6], x[6];
    for (int a = 0; a < nf; ++a) {
        for (int c = 0; c < nf; ++c) A[a * nf + c] = H[map[a] * n + map[c]] + (a == c ? mu : 0.0f);
        b[a] = g[map[a]];
    }
    const wt_status st = wt_chol_solve_f32(A, nf, b, x);
    if (st != WT_OK) return st;
    for (int a = 0; a < nf; ++a) d[map[a]] = x[a];
    return WT_OK;
}

/* A revolute joint whose range spans a full turn (the ur5's ±2π) never
 * stops at a limit: the same pose is a turn away inside the range. A step
 * that carries it past a limit lands there (q ∓ 2π), so the solver does not
 * stall against the limit (the cold solves from random seeds: 62 % → 97 %
 * converged without restarts, kdl_bench). */
static float wrap_into(float q, float lo, float hi)
{
    const float turn = 6.28318531f;
    if (q > hi) q -= turn;
    else if (q < lo) q += turn;
    return clamp_f(q, lo, hi); /* (a turn's rounding) */
}

static int at_lo(float q, float lo) { return q <= lo + 4.0f * FLT_EPSILON * (1.0f + fabsf(lo)); }
static int at_hi(float q, float hi) { return q >= hi - 4.0f * FLT_EPSILON * (1.0f + fabsf(hi)); }

/* The LM step d over the free joints: joints at a limit that the step
 * would push outward are frozen (*blocked) and the step re-solved, at most
 * n + 1 solves. */
static wt_status lm_step(const float H[36], const float g[6], int n, float mu, const float q[], const float lo[],
                         const float hi[], unsigned wraps, float d[6], unsigned *blocked)
{
    unsigned free_mask = (1u << n) - 1u;
    *blocked = 0;
    for (int pass = 0; pass <= n; ++pass) {
        const wt_status st = lm_solve_free(H, g, n, free_mask, mu, d);
        if (st != WT_OK) return st;
        unsigned newly = 0;
        for (int j = 0; j < n; ++j)
            if ((free_mask & (1u << j)) && !(wraps & (1u << j)) &&
                ((d[j] < 0.0f && at_lo(q[j], lo[j])) || (d[j] > 0.0f && at_hi(q[j], hi[j]))))
                newly |= 1u << j;
        if (!newly) break;
        free_mask &= ~newly;
        *blocked |= newly;
    }
    return WT_OK;
}

/* Cost decrease |e|² − |e'|², summed per row as (e − e')(e + e') so that a
 * small improvement next to a large residual that cannot change (a row held
 * by a joint limit, a far target) is not lost to rounding of |e|²; for the
 * position rows e − e' = p' − p, the difference of the two TCP positions
 * (rounding eps·|p| instead of eps·|e|). */
static float lm_decrease(const wt_robot *r, const lm_eval *a, const lm_eval *b)
{
    float s = 0.0f;
    for (int k = 0; k < r->task_dim; ++k) {
        const int row = r->task_rows[k];
        const float de = row < 3 ? b->p[row] - a->p[row] : a->e[k] - b->e[k];
        s += de * (a->e[k] + b->e[k]);
    }
    return s;
}

/* Eigenvector of the smallest eigenvalue of the symmetric n×n H (cyclic
 * Jacobi with vectors, at most 12 sweeps), unit length. */
static void smallest_eigvec(const float H[36], int n, float v[6])
{
    float M[36], V[36];
    for (int i = 0; i < n * n; ++i) M[i] = H[i];
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) V[i * n + j] = i == j ? 1.0f : 0.0f;
    for (int sweep = 0; sweep < 12; ++sweep) {
        float off = 0.0f, diag = 0.0f;
        for (int p = 0; p < n; ++p) {
            /* cppcheck-suppress uninitvar ; M is written above for every index < n*n, the only ones read */
            diag += M[p * n + p] * M[p * n + p];
            for (int q = p + 1; q < n; ++q) off += M[p * n + q] * M[p * n + q];
        }
        if (!(off > FLT_EPSILON * FLT_EPSILON * diag)) break;
        for (int p = 0; p < n; ++p)
            for (int q = p + 1; q < n; ++q) {
                const float apq = M[p * n + q];
                if (!(fabsf(apq) > 0.0f)) continue;
                const float theta = (M[q * n + q] - M[p * n + p]) / (2.0f * apq);
                const float t = (theta >= 0.0f ? 1.0f : -1.0f) / (fabsf(theta) + sqrtf(theta * theta + 1.0f));
                const float c = 1.0f / sqrtf(t * t + 1.0f), sn = t * c;
                for (int k = 0; k < n; ++k) {
                    const float mkp = M[k * n + p], mkq = M[k * n + q];
                    M[k * n + p] = c * mkp - sn * mkq;
                    M[k * n + q] = sn * mkp + c * mkq;
                }
                for (int k = 0; k < n; ++k) {
                    const float mpk = M[p * n + k], mqk = M[q * n + k];
                    M[p * n + k] = c * mpk - sn * mqk;
                    M[q * n + k] = sn * mpk + c * mqk;
                }
                for (int k = 0; k < n; ++k) {
                    const float vkp = V[k * n + p], vkq = V[k * n + q];
                    V[k * n + p] = c * vkp - sn * vkq;
                    V[k * n + q] = sn * vkp + c * vkq;
                }
            }
    }
    int kmin = 0;
    for (int k = 1; k < n; ++k)
        if (M[k * n + k] < M[kmin * n + kmin]) kmin = k;
    for (int i = 0; i < n; ++i) v[i] = V[i * n + kmin];
}

static float probe_size(const wt_robot *r, const wt_ik_dls_config *cfg, const float lo[], const float hi[], int j)
{
    const float base = r->j[j].type == WT_JOINT_REVOLUTE ? cfg->probe_rad : cfg->probe_m;
    const float range = hi[j] - lo[j];
    return range < 4.0f * base ? 0.25f * range : base;
}

/* Saddle probe at a stationary point: ± each joint by its probe size, and ±
 * the weakest direction of JᵀJ (the null space at a singular configuration,
 * where a combination of joints is needed: a stretched elbow whose shoulder
 * must turn back), scaled to the probe sizes. 2n + 2 FK evaluations.
 * Returns 1 and the best probe in q_out if it lowers the cost by > 0.1 %. */
static int lm_probe(const lm_ctx *cx, const float q[], const lm_eval *ev, const float H[36], float q_out[NJ])
{
    const wt_robot *r = cx->r;
    const int n = r->n;
    float dirs[NJ + 1][NJ], size[NJ + 1];
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) dirs[j][i] = i == j ? 1.0f : 0.0f;
        size[j] = probe_size(r, cx->cfg, cx->lo, cx->hi, j);
    }
    smallest_eigvec(H, n, dirs[n]);
    size[n] = FLT_MAX;
    for (int i = 0; i < n; ++i)
        if (fabsf(dirs[n][i]) > 0.0f) size[n] = min_f(size[n], probe_size(r, cx->cfg, cx->lo, cx->hi, i) / fabsf(dirs[n][i]));
    float best = 1e-3f * ev->c;
    int found = 0;
    for (int k = 0; k <= n; ++k) {
        if (!(size[k] > 0.0f) || !(size[k] < FLT_MAX)) continue;
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            float qp[NJ] = { 0.0f };
            for (int i = 0; i < n; ++i)
                qp[i] = clamp_f(q[i] + (float)sgn * size[k] * dirs[k][i], cx->lo[i], cx->hi[i]);
            lm_eval t;
            if (lm_evaluate(cx, qp, &t, 0) != WT_OK) continue;
            const float dec = lm_decrease(r, ev, &t);
            if (dec > best) {
                best = dec;
                for (int i = 0; i < n; ++i) q_out[i] = qp[i];
                found = 1;
            }
        }
    }
    return found;
}

/* One Levenberg–Marquardt run from q (projected into the limits by the
 * caller) until convergence, a classified stall, or cx->iters reaches
 * cfg->max_iter. q is updated to the best point; *cost_out its |e|². */
/* An attempt that has restarts left gives up when crawling: its cost not
 * halved over the last LM_CRAWL_ITERS iterations (a valley along a
 * near-singular configuration, where LM creeps at the damping's pace) —
 * another seed converges in ~15. The restart budget then fits inside
 * max_iter (kdl_bench: 99.6 % → 100 % with restarts). */
#define LM_CRAWL_ITERS 40

static wt_status lm_attempt(lm_ctx *cx, float q[NJ], float mu_rel, int may_quit, lm_eval *ev_out,
                            uint8_t *blocked_out)
{
    const wt_robot *r = cx->r;
    const wt_ik_dls_config *cfg = cx->cfg;
    const int n = r->n, m = r->task_dim;
    const float *lo = cx->lo, *hi = cx->hi;
    lm_eval ev, trial;
    wt_status st = lm_evaluate(cx, q, &ev, 1);
    if (st != WT_OK) return st;
    float H[36], g[6], dmax;
    lm_normal(&ev, m, n, H, g, &dmax);
    float mu = mu_rel * dmax, nu = 2.0f;
    unsigned blocked = 0; /* joints held by a limit in the last step */
    int probes_left = cfg->probe_rad > 0.0f || cfg->probe_m > 0.0f ? 2 : 0, gn_tried = 0;
    wt_status out = WT_E_MAXITER;

    if (lm_converged(&ev, cfg)) {
        out = WT_OK;
        goto done;
    }
    int checkpoint = cx->iters;
    float c_checkpoint = ev.c;
    while (cx->iters < cfg->max_iter) {
        if (may_quit && cx->iters - checkpoint >= LM_CRAWL_ITERS) {
            if (!(ev.c < 0.5f * c_checkpoint)) {
                out = blocked ? WT_E_LIMIT : WT_E_UNREACHABLE; /* classified as a stall */
                goto done;
            }
            checkpoint = cx->iters;
            c_checkpoint = ev.c;
        }
        ++cx->iters;
        float d[6] = { 0.0f };
        int stationary = 0;
        blocked = 0;
        if (!(dmax > 0.0f)) {
            stationary = 1;
        } else if (lm_step(H, g, n, mu, q, lo, hi, cx->wraps, d, &blocked) != WT_OK) {
            /* H_F + μI not numerically positive definite: damp more */
            mu *= nu;
            nu = min_f(nu * 2.0f, 1e6f);
            if (!(mu < 1e30f)) stationary = 1;
            else continue;
        }
        if (!stationary) {
            /* scale the whole step back (direction kept) so that no joint
             * moves more than the step cap and every joint stays inside */
            float alpha = 1.0f;
            int hit = -1;
            for (int j = 0; j < n; ++j) {
                const float cap = r->j[j].type == WT_JOINT_REVOLUTE ? cfg->max_step_rad : cfg->max_step_m;
                if (fabsf(d[j]) * alpha > cap) alpha = cap / fabsf(d[j]);
            }
            for (int j = 0; j < n; ++j) {
                const float sj = alpha * d[j];
                if (cx->wraps & (1u << j)) continue; /* crosses its limit by a turn instead */
                if (sj > 0.0f && q[j] + sj > hi[j]) {
                    alpha = (hi[j] - q[j]) / d[j];
                    hit = j;
                } else if (sj < 0.0f && q[j] + sj < lo[j]) {
                    alpha = (lo[j] - q[j]) / d[j];
                    hit = j;
                }
            }
            if (alpha < 0.0f) alpha = 0.0f;
            int tiny = 1;
            float qn[NJ] = { 0.0f }, s[6] = { 0.0f };
            for (int j = 0; j < n; ++j) {
                s[j] = alpha * d[j];
                if (fabsf(s[j]) > 4.0f * FLT_EPSILON * (1.0f + fabsf(q[j]))) tiny = 0;
                qn[j] = (cx->wraps & (1u << j)) ? wrap_into(q[j] + s[j], lo[j], hi[j]) : clamp_f(q[j] + s[j], lo[j], hi[j]);
            }
            if (hit >= 0) qn[hit] = d[hit] > 0.0f ? hi[hit] : lo[hit];
            if (tiny) {
                stationary = 1;
            } else {
                st = lm_evaluate(cx, qn, &trial, 1);
                if (st != WT_OK) { out = st; goto done; }
                /* model decrease of |e − J s|²: 2 gᵀs − sᵀHs */
                float gs = 0.0f, sHs = 0.0f;
                for (int i = 0; i < n; ++i) {
                    gs += g[i] * s[i];
                    for (int j = 0; j < n; ++j) sHs += s[i] * H[i * n + j] * s[j];
                }
                const float pred = 2.0f * gs - sHs, dec = lm_decrease(r, &ev, &trial);
                if (dec > 0.0f) {
                    const float rho = pred > 0.0f ? dec / pred : 1.0f;
                    const float t = 2.0f * rho - 1.0f;
                    mu *= max_f(1.0f / 3.0f, 1.0f - t * t * t);
                    nu = 2.0f;
                    for (int j = 0; j < n; ++j) q[j] = qn[j];
                    ev = trial;
                    lm_normal(&ev, m, n, H, g, &dmax);
                    if (mu < FLT_MIN) mu = cfg->lambda0 * dmax * 1e-6f;
                    write_trace(cx->trace, cx->trace_cap, &cx->trace_len, q, n);
                    if (lm_converged(&ev, cfg)) { out = WT_OK; goto done; }
                } else {
                    mu *= nu;
                    nu = min_f(nu * 2.0f, 1e6f);
                    if (!(mu < 1e30f)) stationary = 1;
                }
            }
        }
        if (!stationary) continue;

        /* Stationary above tolerance. First retry with almost no damping:
         * near a singular configuration the damping itself stops progress
         * along the weak direction (a Gauss–Newton step, within the caps). */
        if (!gn_tried && dmax > 0.0f) {
            gn_tried = 1;
            mu = GN_MU * dmax;
            nu = 2.0f;
            continue;
        }
        /* Then probe for a saddle, else classify. */
        float qp[NJ] = { 0.0f };
        if (probes_left > 0 && (--probes_left, lm_probe(cx, q, &ev, H, qp))) {
            for (int j = 0; j < n; ++j) q[j] = qp[j];
            st = lm_evaluate(cx, q, &ev, 1);
            if (st != WT_OK) { out = st; goto done; }
            lm_normal(&ev, m, n, H, g, &dmax);
            mu = cfg->lambda0 * dmax;
            nu = 2.0f;
            gn_tried = 0;
            write_trace(cx->trace, cx->trace_cap, &cx->trace_len, q, n);
            if (lm_converged(&ev, cfg)) { out = WT_OK; goto done; }
            continue;
        }
        if (blocked) out = WT_E_LIMIT;
        else if (!(dmax > 64.0f * FLT_MIN) || sqrtf(dmax) <= 8.0f * FLT_EPSILON * sqrtf(ev.c)) out = WT_E_SINGULAR;
        else out = WT_E_UNREACHABLE;
        goto done;
    }
done:
    *ev_out = ev;
    *blocked_out = (uint8_t)blocked;
    return out;
}

/* Restart seed k >= 1: an additive-recurrence (Roberts' R_6) low-discrepancy
 * point in the joint ranges (revolute ranges wider than 2π: the 2π window
 * centred on the middle of the limits). Deterministic. */
static void restart_seed(const wt_robot *r, int k, float q[NJ])
{
    static const float alpha[NJ] = { 0.898653713f, 0.807578495f, 0.725733413f,
                                     0.652183026f, 0.586086698f, 0.526688987f };
    for (int j = 0; j < r->n; ++j) {
        float lo = r->j[j].q_min, hi = r->j[j].q_max;
        if (r->j[j].type == WT_JOINT_REVOLUTE && hi - lo > 6.28318531f) {
            const float c = 0.5f * (lo + hi);
            lo = c - 3.14159265f;
            hi = c + 3.14159265f;
        }
        float u = 0.5f + (float)k * alpha[j];
        u -= floorf(u);
        q[j] = lo + u * (hi - lo);
    }
}



/* Plain Newton steps from q — the warm start of a tracking solve, where the
 * predictor is already close: FK at the seed (converged: no Jacobian at
 * all), then per step the task Jacobian from the same frames and one solve
 * (LU when square, else least squares / minimum norm), no damping, no gain
 * ratio. The first step that meets a singular J, exceeds NEWTON_STEP_FRAC of the step cap, would
 * leave the limits or does not lower the error hands over to LM (q, *ev the
 * best point; the tried step counted); so does one that lowers |e|² by less
 * than 4× (kept: progress too slow for Newton's region). Returns WT_OK, WT_E_MAXITER (the
 * cycle's cap) or NEWTON_HANDOVER. */
static int newton(lm_ctx *cx, float q[NJ], lm_eval *ev_out)
{
    const wt_robot *r = cx->r;
    const wt_ik_dls_config *cfg = cx->cfg;
    const int n = r->n, m = r->task_dim;
    float R[2][NJ + 1][9], o[2][NJ + 1][3];
    lm_eval evs[2];
    int cur = 0, out = WT_E_MAXITER;
    if (lm_eval_fk(cx, q, &evs[0], R[0], o[0]) != WT_OK) return NEWTON_HANDOVER;
    if (lm_converged(&evs[0], cfg)) {
        out = WT_OK;
        goto done;
    }
    while (cx->iters < cfg->max_iter) {
        lm_eval *ev = &evs[cur], *trial = &evs[1 - cur];
        lm_eval_jac(cx, ev, (const float(*)[9])R[cur], (const float(*)[3])o[cur]);
        ++cx->iters;
        /* J d = e: LU in place when square (J is not needed afterwards), else
         * least squares / minimum norm (J and e are finite: FK of a finite q) */
        float d[6];
        if (m == n) {
            uint8_t piv[NJ];
            if (wt_lu_factor_f32(ev->J, n, piv, 0.0f) != WT_OK) { out = NEWTON_HANDOVER; break; }
            wt_lu_subst_f32(ev->J, n, piv, ev->e, d);
        } else if (wt_dls_solve_f32(ev->J, m, n, ev->e, 0.0f, d) != WT_OK) {
            out = NEWTON_HANDOVER;
            break;
        }
        float qn[NJ] = { 0.0f };
        int ok = 1;
        for (int j = 0; j < n; ++j) {
            const float cap = NEWTON_STEP_FRAC * (r->j[j].type == WT_JOINT_REVOLUTE ? cfg->max_step_rad : cfg->max_step_m);
            qn[j] = q[j] + d[j];
            if (!(fabsf(d[j]) <= cap) || qn[j] < cx->lo[j] || qn[j] > cx->hi[j]) ok = 0;
        }
        if (!ok || lm_eval_fk(cx, qn, trial, R[1 - cur], o[1 - cur]) != WT_OK || !(trial->c < ev->c)) {
            out = NEWTON_HANDOVER;
            break;
        }
        const int slow = !(trial->c <= 0.25f * ev->c); /* near a solution Newton's error drops quadratically */
        cur = 1 - cur;
        for (int j = 0; j < n; ++j) q[j] = qn[j];
        write_trace(cx->trace, cx->trace_cap, &cx->trace_len, q, n);
        if (lm_converged(trial, cfg)) { out = WT_OK; break; }
        if (slow) { out = NEWTON_HANDOVER; break; } /* far from one, or near a singularity: LM from this better point */
    }
done:
    eval_copy(ev_out, &evs[cur]);
    return out;
}

/* a == b for finite floats (no -Wfloat-equal: neither is less) */
static inline int same_f(float a, float b) { return !(a < b) && !(a > b); }

/* The closed-form Newton of the bound robot's class (wt_ikx.h) from q, with
 * the solve's tolerance and cap (the class's fitted model is the robot's
 * chain to float rounding; its step is clamped to NEWTON_STEP_FRAC of
 * max_step). Returns WT_OK / WT_E_MAXITER with q the solution / last
 * iterate and *ev its error (position rows; the classes have no
 * orientation row), or NEWTON_HANDOVER (q unchanged). */
static int newton_closed(lm_ctx *cx, float q[NJ], lm_eval *ev)
{
    const wt_robot *r = cx->r;
    const wt_ik_dls_config *cfg = cx->cfg;
    const float *Tt = cx->Tt;
    float qk[3] = { q[0], q[1], r->n > 2 ? q[2] : 0.0f }, p[3] = { 0.0f, 0.0f, 0.0f };
    int it = 0;
    wt_status st;
    const int left = cfg->max_iter - cx->iters;
    if (left < 1 || left > WT_IKX_MAX_ITER) return NEWTON_HANDOVER;
    if (cfg->ikx_kind == 1) {
        /* the bound cfg carries the solve's parameters (wt_ik_config_bind);
         * a copy only if they were changed since */
        const wt_ikx_rtt_cfg *c = &cfg->ikx.rtt;
        wt_ikx_rtt_cfg cc;
        if (!same_f(c->tol_m, cfg->tol_pos_m) || c->max_iter != left ||
            !same_f(c->max_step_rad, NEWTON_STEP_FRAC * cfg->max_step_rad)) {
            cc = *c;
            cc.tol_m = cfg->tol_pos_m;
            cc.max_iter = left;
            cc.max_step_rad = NEWTON_STEP_FRAC * cfg->max_step_rad;
            c = &cc;
        }
        const float t[3] = { Tt[3], Tt[7], Tt[11] };
        float e[3] = { 0.0f, 0.0f, 0.0f }; /* the kernel's residual at its q: p = t − e, no FK again */
        st = wt_ikx_rtt_solve_f32(c, t, qk, &it, e);
        for (int i = 0; i < 3; ++i) p[i] = t[i] - e[i];
    } else {
        const uint8_t *rows = cfg->ikx_kind == 2 ? cfg->ikx.rr.rows : cfg->ikx.pp.rows;
        const float t[2] = { Tt[4 * rows[0] + 3], Tt[4 * rows[1] + 3] };
        float e[2] = { 0.0f, 0.0f };
        if (cfg->ikx_kind == 2) {
            wt_ikx_rr_cfg c = cfg->ikx.rr;
            c.tol_m = cfg->tol_pos_m;
            c.max_iter = left;
            c.max_step_rad = NEWTON_STEP_FRAC * cfg->max_step_rad;
            st = wt_ikx_rr_solve_f32(&c, t, qk, &it, e);
        } else {
            wt_ikx_pp_cfg c = cfg->ikx.pp;
            c.tol_m = cfg->tol_pos_m;
            c.max_iter = left;
            st = wt_ikx_pp_solve_f32(&c, t, qk, &it, e);
        }
        /* the task rows measured; the third position row is not tracked */
        p[0] = Tt[3];
        p[1] = Tt[7];
        p[2] = Tt[11];
        p[rows[0]] = t[0] - e[0];
        p[rows[1]] = t[1] - e[1];
    }
    if (st != WT_OK && st != WT_E_MAXITER) return NEWTON_HANDOVER; /* limit, singular, unreachable: LM decides */
    for (int j = 0; j < r->n; ++j)
        if (qk[j] < cx->lo[j] || qk[j] > cx->hi[j]) return NEWTON_HANDOVER;
    cx->iters += it;
    for (int j = 0; j < r->n; ++j) q[j] = qk[j];
    if (it > 0) write_trace(cx->trace, cx->trace_cap, &cx->trace_len, q, r->n);
    float sp = 0.0f;
    ev->c = 0.0f;
    for (int k = 0; k < r->task_dim; ++k) {
        const int row = r->task_rows[k];
        ev->e[k] = Tt[4 * row + 3] - p[row];
        sp += ev->e[k] * ev->e[k];
    }
    ev->c = sp;
    ev->ep = sqrtf(sp);
    ev->er = 0.0f;
    ev->p[0] = p[0];
    ev->p[1] = p[1];
    ev->p[2] = p[2];
    return st;
}

/* A cold solve of a UR-family arm (wt_ik_ur.h): its closed-form answers,
 * each joint moved by whole turns to the value nearest the seed's inside
 * the limits (an answer with a joint that fits nowhere is dropped), tried
 * nearest first, each polished by newton() (float answers near a
 * singularity are off by up to ~1e-4; Newton also verifies them). Returns
 * WT_OK with q, *ev the solution, or NEWTON_HANDOVER (q unchanged). */
static int closed_ur(lm_ctx *cx, const wt_ik_ur *ur, float q[NJ], lm_eval *ev)
{
    float sol[8][6], cand[8][6], dist[8];
    int order[8], nc = 0;
    const int m = wt_ik_ur_solve_f32(ur, cx->kin, cx->Tt, q, sol);
    for (int i = 0; i < m; ++i) {
        float d2 = 0.0f;
        int ok = 1;
        for (int j = 0; j < 6 && ok; ++j) {
            const float v = sol[i][j];
            const float k0 = roundf((q[j] - v) * 0.159154943f);
            float best = 0.0f, bd = FLT_MAX;
            for (int dk = -1; dk <= 1; ++dk) {
                const float x = v + (k0 + (float)dk) * 6.28318531f;
                if (x < cx->lo[j] || x > cx->hi[j]) continue;
                if (fabsf(x - q[j]) < bd) {
                    bd = fabsf(x - q[j]);
                    best = x;
                }
            }
            if (!(bd < FLT_MAX)) ok = 0;
            cand[nc][j] = best;
            d2 += bd * bd;
        }
        if (!ok) continue;
        dist[nc] = d2;
        int at = nc++;
        while (at > 0 && dist[order[at - 1]] > d2) {
            order[at] = order[at - 1];
            --at;
        }
        order[at] = nc - 1;
    }
    for (int c = 0; c < nc; ++c) {
        if (cx->iters >= cx->cfg->max_iter) break;
        float qq[NJ] = { 0.0f };
        for (int j = 0; j < 6; ++j) qq[j] = cand[order[c]][j];
        write_trace(cx->trace, cx->trace_cap, &cx->trace_len, qq, 6); /* the closed form's jump: an iterate */
        if (newton(cx, qq, ev) == WT_OK) {
            for (int j = 0; j < 6; ++j) q[j] = qq[j];
            return WT_OK;
        }
    }
    return NEWTON_HANDOVER;
}

static wt_status dls_check(const wt_ik_dls_config *cfg)
{
    if (!cfg || !finite_pos(cfg->tol_pos_m) || !finite_pos(cfg->tol_rot_rad) || !finite_pos(cfg->rot_weight_m) ||
        !finite_pos(cfg->lambda0) || !finite_pos(cfg->max_step_rad) || !finite_pos(cfg->max_step_m) ||
        !isfinite(cfg->probe_rad) || cfg->probe_rad < 0.0f || !isfinite(cfg->probe_m) || cfg->probe_m < 0.0f ||
        cfg->max_iter < 1 || cfg->max_iter > WT_IK_MAX_ITER || cfg->restarts < 0 || cfg->restarts > WT_IK_MAX_ITER)
        return WT_E_ARG;
    return WT_OK;
}

wt_status wt_ik_dls_f32(const wt_robot *r, const wt_ik_dls_config *cfg, const float T_target[16],
                        const float q0[], wt_ik_result *res, float trace[][WT_MAX_JOINTS], int trace_cap)
{
    wt_status st = check_common(r, T_target, q0, res, trace, trace_cap);
    if (st != WT_OK) return st;
    if (dls_check(cfg) != WT_OK) return WT_E_ARG;
    const int n = r->n;
    lm_ctx cx;
    wt_kin_model_f32 kin_local;
    if (cfg->bound == r && cfg->kin.n == r->n) {
        cx.kin = &cfg->kin; /* precomputed by wt_ik_config_bind */
    } else {
        if (wt_kin_model_init_f32(&kin_local, r) != WT_OK) return WT_E_ARG;
        cx.kin = &kin_local;
    }
    cx.r = r;
    cx.cfg = cfg;
    cx.Tt = T_target;
    cx.orient = task_orient(r);
    cx.trace = trace;
    cx.trace_cap = trace_cap;
    cx.trace_len = 0;
    cx.iters = 0;
    cx.wraps = 0u;
    for (int j = 0; j < n; ++j) {
        cx.lo[j] = cfg->respect_limits ? r->j[j].q_min : -FLT_MAX;
        cx.hi[j] = cfg->respect_limits ? r->j[j].q_max : FLT_MAX;
        if (cfg->wrap_turns && cfg->respect_limits && r->j[j].type == WT_JOINT_REVOLUTE &&
            r->j[j].q_max - r->j[j].q_min >= 6.28318531f)
            cx.wraps |= 1u << j;
    }
    float q[NJ] = { 0.0f }, best_q[NJ] = { 0.0f };
    lm_eval best_ev, ev;
    for (int k = 0; k < 6; ++k) best_ev.e[k] = 0.0f; /* (written by the first attempt) */
    best_ev.c = best_ev.ep = best_ev.er = FLT_MAX;
    best_ev.p[0] = best_ev.p[1] = best_ev.p[2] = 0.0f;
    eval_copy(&ev, &best_ev);
    wt_status best_st = WT_E_MAXITER;
    for (int j = 0; j < n; ++j) q[j] = clamp_f(q0[j], cx.lo[j], cx.hi[j]); /* project into the limits */
    int k = 0, bounces_left = cfg->probe_rad > 0.0f || cfg->probe_m > 0.0f ? 2 : 0, first = 1;
    /* the first attempt's initial damping; after Newton's steps (it was
     * making progress undamped) LM starts 1000× lighter */
    float mu_rel = cfg->lambda0;
    if (cfg->newton) {
        const int it0 = cx.iters;
        int ns = NEWTON_HANDOVER;
        if (cfg->ikx_kind && cx.kin == &cfg->kin) ns = newton_closed(&cx, q, &ev);
        if (ns == NEWTON_HANDOVER) ns = newton(&cx, q, &ev);
        if (ns != NEWTON_HANDOVER) {
            best_st = (wt_status)ns;
            eval_copy(&best_ev, &ev);
            for (int j = 0; j < n; ++j) best_q[j] = q[j];
            goto out;
        }
        if (cx.iters > it0 + 1) mu_rel = 1e-3f * cfg->lambda0;
    } else if (r->task_dim == 6) {
        /* a cold solve of a UR-family arm: the closed form first */
        wt_ik_ur ur_local;
        const wt_ik_ur *ur = NULL;
        if (cx.kin == &cfg->kin) ur = cfg->ur.ok ? &cfg->ur : NULL;
        else if (wt_ik_ur_recognise(r, &ur_local) == WT_OK) ur = &ur_local;
        if (ur && closed_ur(&cx, ur, q, &ev) == WT_OK) {
            best_st = WT_OK;
            eval_copy(&best_ev, &ev);
            for (int j = 0; j < n; ++j) best_q[j] = q[j];
            goto out;
        }
    }
    for (;;) {
        for (int j = 0; j < n; ++j) q[j] = clamp_f(q[j], cx.lo[j], cx.hi[j]); /* project into the limits */
        uint8_t blocked = 0;
        st = lm_attempt(&cx, q, mu_rel, k < cfg->restarts, &ev, &blocked);
        mu_rel = cfg->lambda0;
        if (st == WT_E_ARG || st == WT_E_NONFINITE) return st; /* cannot happen for checked input */
        if (first || st == WT_OK || (best_st != WT_OK && ev.c < best_ev.c)) {
            eval_copy(&best_ev, &ev);
            best_st = st;
            for (int j = 0; j < n; ++j) best_q[j] = q[j];
        }
        first = 0;
        if (st == WT_OK || cx.iters >= cfg->max_iter) break;
        if (st == WT_E_LIMIT && blocked && bounces_left > 0) {
            /* held at a limit: step the held joints back inside by a probe
             * and try again from there (a local retry, not a new branch) */
            --bounces_left;
            for (int j = 0; j < n; ++j) {
                if (!(blocked & (1u << j))) continue;
                const float base = r->j[j].type == WT_JOINT_REVOLUTE ? cfg->probe_rad : cfg->probe_m;
                const float range = cx.hi[j] - cx.lo[j];
                const float delta = range < 4.0f * base ? 0.25f * range : base;
                q[j] = at_hi(q[j], cx.hi[j]) ? q[j] - delta : q[j] + delta;
            }
            continue;
        }
        if (k >= cfg->restarts) break;
        ++k;
        restart_seed(r, k, q);
    }
out:
    result_from_eval(r, best_q, &best_ev, res);
    res->iterations = cx.iters;
    res->trace_len = cx.trace_len;
    res->err_task = sqrtf(best_ev.c);
    /* in_limits (q_min <= q <= q_max) and the at-limit flags in one pass; a
     * bound robot's thresholds were computed at bind */
    unsigned at = 0u;
    int in = 1;
    const int pre = cfg->respect_limits && cx.kin == &cfg->kin;
    for (int j = 0; j < n; ++j) {
        const float v = best_q[j];
        in &= v >= r->j[j].q_min && v <= r->j[j].q_max;
        if (pre) {
            if (v <= cfg->at_lo[j] || v >= cfg->at_hi[j]) at |= 1u << j;
        } else if (cfg->respect_limits && (at_lo(v, cx.lo[j]) || at_hi(v, cx.hi[j]))) {
            at |= 1u << j;
        }
    }
    res->in_limits = (uint8_t)in;
    res->at_limit = (uint8_t)at;
    return best_st;
}

wt_status wt_ik_solve_f32(const wt_robot *r, const wt_ik_config *cfg, const float T_target[16],
                          const float q0[], wt_ik_result *res, float trace[][WT_MAX_JOINTS], int trace_cap)
{
    if (!cfg) return WT_E_ARG;
    switch (cfg->method) {
    case WT_IK_PAPER: return wt_ik_paper_f32(r, &cfg->paper, T_target, q0, res, trace, trace_cap);
    case WT_IK_DLS: return wt_ik_dls_f32(r, &cfg->dls, T_target, q0, res, trace, trace_cap);
    }
    return WT_E_ARG;
}

/* ----------------------------------------------------------------- path */

static int dt_ok(float dt) { return isfinite(dt) && dt > 0.0f; }

wt_status wt_ik_path_start(wt_ik_path *p, int n, const float q_t0[])
{
    if (!p || !q_t0 || n < 1 || n > NJ) return WT_E_ARG;
    for (int i = 0; i < n; ++i)
        if (!isfinite(q_t0[i])) return WT_E_NONFINITE;
    p->n = n;
    p->count = 1;
    p->dt_last_s = 0.0f;
    for (int i = 0; i < NJ; ++i) {
        p->q1[i] = i < n ? q_t0[i] : 0.0f;
        p->q2[i] = p->q1[i];
    }
    return WT_OK;
}

wt_status wt_ik_path_predict(const wt_ik_path *p, float dt_s, float q_pred[])
{
    if (!p || !q_pred || p->n < 1 || p->n > NJ || p->count < 1) return WT_E_ARG;
    if (!dt_ok(dt_s)) return isfinite(dt_s) ? WT_E_ARG : WT_E_NONFINITE;
    if (p->count < 2) {
        for (int i = 0; i < p->n; ++i) q_pred[i] = p->q1[i];
        return WT_OK;
    }
    const float ratio = dt_s / p->dt_last_s; /* (t_l − t_{l−1}) / (t_{l−1} − t_{l−2}) */
    for (int i = 0; i < p->n; ++i) q_pred[i] = p->q1[i] + (p->q1[i] - p->q2[i]) * ratio;
    return wt_all_finite_f32(q_pred, p->n) ? WT_OK : WT_E_RANGE;
}

wt_status wt_ik_path_push(wt_ik_path *p, float dt_s, const float q[])
{
    if (!p || !q || p->n < 1 || p->n > NJ || p->count < 1) return WT_E_ARG;
    if (!dt_ok(dt_s)) return isfinite(dt_s) ? WT_E_ARG : WT_E_NONFINITE;
    if (!wt_all_finite_f32(q, p->n)) return WT_E_NONFINITE;
    for (int i = 0; i < p->n; ++i) {
        p->q2[i] = p->q1[i];
        p->q1[i] = q[i];
    }
    p->dt_last_s = dt_s;
    if (p->count < 65535) ++p->count;
    return WT_OK;
}

wt_status wt_ik_path_step(wt_ik_path *p, const wt_robot *r, const wt_ik_config *cfg, float dt_s,
                          const float T_target[16], float q_pred[], wt_ik_result *res,
                          float trace[][WT_MAX_JOINTS], int trace_cap)
{
    if (!p || !r || p->n != r->n) return WT_E_ARG;
    float qp[NJ] = { 0.0f };
    wt_status st = wt_ik_path_predict(p, dt_s, qp);
    if (st != WT_OK) return st;
    if (q_pred)
        for (int i = 0; i < p->n; ++i) q_pred[i] = qp[i];
    st = wt_ik_solve_f32(r, cfg, T_target, qp, res, trace, trace_cap);
    if (st != WT_OK) return st;
    return wt_ik_path_push(p, dt_s, res->q);
}

wt_status wt_ik_path_solve_f32(const wt_robot *r, const wt_ik_config *cfg, const wt_ik_target targets[],
                               int count, const float q_seed[], wt_ik_point out[],
                               float traces[][WT_MAX_JOINTS], int trace_cap, int *done)
{
    if (done) *done = 0;
    if (!r || !cfg || !targets || !out || !q_seed || count < 1 || count > 65535 || r->n < 1 || r->n > NJ ||
        trace_cap < 0 || (trace_cap > 0 && !traces))
        return WT_E_ARG;
    for (int l = 0; l < count; ++l) {
        if (!isfinite(targets[l].t_s)) return WT_E_NONFINITE;
        if (l > 0 && !(targets[l].t_s > targets[l - 1].t_s)) return WT_E_ARG;
    }
    const int n = r->n;
    wt_ik_path path;
    wt_ik_config along = *cfg; /* after point 0: no restarts, no turn jumps (they would break continuity) */
    along.dls.restarts = 0;
    along.dls.wrap_turns = 0;
    for (int l = 0; l < count; ++l) {
        float (*tr)[NJ] = trace_cap > 0 ? traces + (long)l * trace_cap : NULL;
        wt_status st;
        wt_ik_result *rs = &out[l].res; /* defined even if a solver rejects its arguments */
        for (int i = 0; i < NJ; ++i) rs->q[i] = 0.0f;
        rs->iterations = rs->trace_len = 0;
        rs->err_pos_m = rs->err_rot_rad = rs->err_task = 0.0f;
        rs->p_m[0] = rs->p_m[1] = rs->p_m[2] = 0.0f;
        rs->in_limits = rs->at_limit = 0;
        if (l == 0) {
            for (int i = 0; i < NJ; ++i) out[0].q_pred[i] = i < n ? q_seed[i] : 0.0f;
            st = wt_ik_solve_f32(r, cfg, targets[0].T, q_seed, &out[0].res, tr, trace_cap);
            if (st == WT_OK) st = wt_ik_path_start(&path, n, out[0].res.q);
        } else {
            for (int i = 0; i < NJ; ++i) out[l].q_pred[i] = 0.0f;
            st = wt_ik_path_step(&path, r, &along, targets[l].t_s - targets[l - 1].t_s, targets[l].T,
                                 out[l].q_pred, &out[l].res, tr, trace_cap);
        }
        out[l].status = st;
        if (st != WT_OK) return st;
        if (done) *done = l + 1;
    }
    return WT_OK;
}
