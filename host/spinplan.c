/* spinplan.c — the spin planner (spinplan.h): dynamic programming over
 * sampled spins at the check points, then the smoothed profile, then the
 * measurement along it. */
#include "spinplan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wt_ik.h"
#include "wt_kin.h"
#include "wt_linalg.h"
#include "wt_torch_spin.h"

#define M_SAFE_RAD 0.5
#define SIGMA_SAFE 0.06 /* σ_min(J) (m/rad | 1) below which the state pays: 3× the control law's
                           damping threshold (wt_law.h, sigma_damp 0.02), where tracking degrades */

void wt_spinplan_default_cfg(wt_spinplan_cfg *c)
{
    c->ds_m = 0.005;
    c->step_rad = 7.5 * M_PI / 180.0;
    c->max_ddelta = 1;
    c->w_limit = 10.0;
    c->w_manip = 1.0;
    c->w_rate = 0.2;
    c->w_motion = 1.0;
    c->w_sing = 50.0;
    c->vel_frac = 0.8;
    c->jump_rad = 0.3;
    c->smooth_m = 0.03;
    c->ik_iter = 40;
}

double wt_spinplan_margin(const wt_robot *r, const double q[])
{
    double m = INFINITY;
    for (int j = 0; j < r->n; ++j) {
        if (r->j[j].type != WT_JOINT_REVOLUTE) continue;
        const double d = fmin(q[j] - r->j[j].q_min, r->j[j].q_max - q[j]);
        if (d < m) m = d;
    }
    return m;
}

/* |det A| of an n×n matrix (row-major), partial pivoting. */
static double absdet(double *A, int n)
{
    double d = 1.0;
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (fabs(A[r * n + c]) > fabs(A[p * n + c])) p = r;
        if (A[p * n + c] == 0.0) return 0.0;
        if (p != c)
            for (int k = 0; k < n; ++k) {
                const double t = A[c * n + k];
                A[c * n + k] = A[p * n + k];
                A[p * n + k] = t;
            }
        d *= A[c * n + c];
        for (int r = c + 1; r < n; ++r) {
            const double f = A[r * n + c] / A[c * n + c];
            for (int k = c; k < n; ++k) A[r * n + k] -= f * A[c * n + k];
        }
    }
    return fabs(d);
}

double wt_spinplan_manip(const wt_robot *r, const double q[])
{
    double J[36], T[16];
    if (r->n != 6 || r->task_dim != 6 || wt_jacobian_f64(r, q, J, T) != WT_OK) return 0.0;
    return absdet(J, 6);
}

double wt_spinplan_sigma_min(const wt_robot *r, const double q[])
{
    double J[36], T[16];
    if (r->n != 6 || r->task_dim != 6 || wt_jacobian_f64(r, q, J, T) != WT_OK) return 0.0;
    return wt_sigma_min_f64(J, 6, 6);
}

void wt_spinplan_free(wt_spinplan_result *res)
{
    free(res->ctrl_rad);
    res->ctrl_rad = NULL;
    res->n = 0;
}

/* One check point: the torch pose without spin and the untwisting reference. */
typedef struct {
    float T[16];
    double psi_ref;
} stage_t;

/* One DP state. */
typedef struct {
    double cost;     /* accumulated; INFINITY: infeasible */
    float q[WT_MAX_JOINTS];
    double margin, manip, sigma;
    int from;        /* predecessor state */
} state_t;

static void to_d(const float *q, int n, double *o)
{
    for (int j = 0; j < n; ++j) o[j] = q[j];
}

/* The torch target at a check point turned by ψ. */
static void turned(const stage_t *st, double psi, float T[16])
{
    wt_torch_target_f32 tg;
    memset(&tg, 0, sizeof tg);
    memcpy(tg.T, st->T, sizeof tg.T);
    wt_torch_turn_f32(&tg, (float)psi, 0.0f, 0.0f);
    memcpy(T, tg.T, sizeof tg.T);
}

static int stages_make(const wt_seam_f32 *seam, const wt_torch_cfg_f32 *torch, int M, double ds, stage_t *sg,
                       char *err, size_t errlen)
{
    double zw_prev = 0.0;
    for (int k = 0; k <= M; ++k) {
        const double s = k * ds;
        wt_seam_point_f32 pt;
        wt_torch_target_f32 tg;
        if (wt_seam_eval_f32(seam, (float)s, &pt) != WT_OK ||
            wt_torch_target_at_f32(&pt, torch, 1.0f, 0.0f, NULL, &tg) != WT_OK) {
            snprintf(err, errlen, "spin planner: the seam cannot be evaluated at s = %.4f m", s);
            return -1;
        }
        memcpy(sg[k].T, tg.T, sizeof tg.T);
        /* the torch frame's turn about its own axis per metre (ṡ = 1) */
        const double zw = (double)tg.w[0] * tg.T[2] + (double)tg.w[1] * tg.T[6] + (double)tg.w[2] * tg.T[10];
        sg[k].psi_ref = k == 0 ? 0.0 : sg[k - 1].psi_ref - 0.5 * (zw + zw_prev) * ds;
        zw_prev = zw;
    }
    return 0;
}

/* Stage costs of a solved state; the best manipulability of the stage is
 * applied once all states are known. */
static double limit_cost(const wt_spinplan_cfg *c, double m)
{
    const double x = m < M_SAFE_RAD ? (M_SAFE_RAD - m) / M_SAFE_RAD : 0.0;
    return c->w_limit * x * x;
}

static double sing_cost(const wt_spinplan_cfg *c, double sigma)
{
    const double x = sigma < SIGMA_SAFE ? (SIGMA_SAFE - sigma) / SIGMA_SAFE : 0.0;
    return c->w_sing * x * x;
}

/* The transition i -> (k, j) feasible? (speed and jump bounds) */
static int step_ok(const wt_robot *r, const wt_spinplan_cfg *c, const float *q0, const float *q1, double dt, double *dq2)
{
    double s2 = 0.0;
    for (int j = 0; j < r->n; ++j) {
        const double d = fabs((double)q1[j] - q0[j]);
        if (d > c->jump_rad || d > c->vel_frac * r->j[j].qd_max * dt) return 0;
        s2 += d * d;
    }
    *dq2 = s2;
    return 1;
}

/* The DP on one arm branch: stage 0's states chained from the branch's
 * solution at δ = 0 (j0) outward, warm (no restarts: the same branch).
 * 0, or -1 with *k_fail = the first check point no state reached. */
static int dp(const wt_robot *r, const wt_spinplan_cfg *c, const stage_t *sg, int M, int J, double ds, double v,
              const float *q_seed, state_t *S, int *k_fail, char *err, size_t errlen)
{
    wt_ik_config start, warm;
    wt_ik_tracking_config(&start, 200);
    wt_ik_tracking_config(&warm, c->ik_iter);
    const int n = r->n;
    const double dt = ds / v;
    float q0[WT_MAX_JOINTS];
    for (int j = 0; j < n; ++j) q0[j] = q_seed ? q_seed[j] : r->j[j].q_home;
    for (int k = 0; k <= M; ++k) {
        state_t *cur = S + (size_t)k * J, *prev = k ? S + (size_t)(k - 1) * J : NULL;
        double mu_best = 0.0;
        for (int jj = 0; jj < J; ++jj) {
            /* stage 0 in the order j0, j0+1, j0−1, j0+2, ...: each from its solved neighbour */
            const int j0 = J / 2, off = (jj + 1) / 2 * (jj % 2 ? 1 : -1), j = k ? jj : ((j0 + off) % J + J) % J;
            state_t *x = &cur[j];
            x->cost = INFINITY;
            x->from = -1;
            const double delta = -M_PI + j * c->step_rad;
            float T[16];
            turned(&sg[k], sg[k].psi_ref + delta, T);
            wt_ik_result res;
            if (k == 0) {
                const int nb = off > 0 ? (j - 1 + J) % J : (j + 1) % J;
                const float *seed = jj > 0 && isfinite(cur[nb].cost) ? cur[nb].q : q0;
                if (jj > 0 && !isfinite(cur[nb].cost)) continue; /* the chain broke: not this branch */
                if (wt_ik_solve_f32(r, &start, T, seed, &res, NULL, 0) != WT_OK) continue;
                x->cost = 0.0;
                memcpy(x->q, res.q, sizeof x->q);
            } else {
                /* predecessors by accumulated cost + rate cost; the first whose
                 * warm solve lands within the speed bounds wins */
                int cand[16], nc = 0;
                double cc[16];
                for (int d = -c->max_ddelta; d <= c->max_ddelta && nc < 16; ++d) {
                    const int i = (j + d + J) % J;
                    if (!isfinite(prev[i].cost)) continue;
                    cand[nc] = i;
                    cc[nc++] = prev[i].cost + c->w_rate * (double)(d * d);
                }
                for (int a = 1; a < nc; ++a) /* insertion sort, nc <= 2·max_ddelta + 1 */
                    for (int b = a; b > 0 && cc[b] < cc[b - 1]; --b) {
                        const double t = cc[b]; cc[b] = cc[b - 1]; cc[b - 1] = t;
                        const int u = cand[b]; cand[b] = cand[b - 1]; cand[b - 1] = u;
                    }
                for (int a = 0; a < nc; ++a) {
                    const state_t *p = &prev[cand[a]];
                    double dq2;
                    if (wt_ik_solve_f32(r, &warm, T, p->q, &res, NULL, 0) != WT_OK ||
                        !step_ok(r, c, p->q, res.q, dt, &dq2))
                        continue;
                    x->cost = cc[a] + c->w_motion * dq2;
                    x->from = cand[a];
                    memcpy(x->q, res.q, sizeof x->q);
                    break;
                }
                if (!isfinite(x->cost)) continue;
            }
            double qd[WT_MAX_JOINTS];
            to_d(x->q, n, qd);
            x->margin = wt_spinplan_margin(r, qd);
            x->manip = wt_spinplan_manip(r, qd);
            x->sigma = wt_spinplan_sigma_min(r, qd);
            if (x->manip > mu_best) mu_best = x->manip;
            x->cost += limit_cost(c, x->margin) + sing_cost(c, x->sigma);
        }
        int ok = 0;
        if (getenv("WT_SPINPLAN_DEBUG")) {
            int nf = 0;
            for (int j = 0; j < J; ++j) nf += isfinite(cur[j].cost) != 0;
            fprintf(stderr, "spinplan: s %.4f feasible %d/%d\n", k * ds, nf, J);
        }
        for (int j = 0; j < J; ++j) {
            if (!isfinite(cur[j].cost)) continue;
            ok = 1;
            const double rel = mu_best > 0 ? 1.0 - cur[j].manip / mu_best : 1.0;
            cur[j].cost += c->w_manip * rel * rel;
        }
        if (!ok) {
            *k_fail = k;
            snprintf(err, errlen,
                     k == 0 ? "spin planner: no spin reaches the seam's start (s = 0) inside the joint limits"
                            : "spin planner: no continuous spin within the joint limits and speeds reaches s = %.4f m",
                     k * ds);
            return -1;
        }
    }
    return 0;
}

/* Binomial smoothing of x[0..m] (ends held), passes of [1 2 1]/4. */
static void smooth(double *x, int m, int passes)
{
    if (m < 2) return;
    double *t = malloc((size_t)(m + 1) * sizeof *t);
    if (!t) return;
    for (int p = 0; p < passes; ++p) {
        memcpy(t, x, (size_t)(m + 1) * sizeof *t);
        for (int k = 1; k < m; ++k) x[k] = 0.25 * t[k - 1] + 0.5 * t[k] + 0.25 * t[k + 1];
    }
    free(t);
}

/* The IK along the final profile (as the controller solves it): what is reported. */
static int measure(const wt_robot *r, const wt_seam_f32 *seam, const wt_torch_cfg_f32 *torch, const wt_spin_profile_f32 *sp,
                   int M, double ds, double v, const float *q_first, wt_spinplan_result *res, char *err, size_t errlen)
{
    wt_ik_config warm;
    wt_ik_tracking_config(&warm, 200);
    const int n = r->n;
    float q[WT_MAX_JOINTS];
    memcpy(q, q_first, sizeof q);
    res->spin_min_rad = INFINITY;
    res->spin_max_rad = -INFINITY;
    res->min_limit_margin_rad = INFINITY;
    res->min_manipulability = INFINITY;
    res->min_sigma = INFINITY;
    res->max_speed_frac = 0.0;
    const int sub = 2; /* twice as dense as the check points */
    for (int k = 0; k <= sub * M; ++k) {
        const double s = k * ds / sub;
        wt_seam_point_f32 pt;
        wt_torch_target_f32 tg;
        float psi;
        if (wt_seam_eval_f32(seam, (float)s, &pt) != WT_OK || wt_torch_target_at_f32(&pt, torch, 0.0f, 0.0f, NULL, &tg) != WT_OK ||
            wt_torch_spin_apply_f32(sp, (float)s, 0.0f, 0.0f, &tg, &psi) != WT_OK) {
            snprintf(err, errlen, "spin planner: the profile cannot be evaluated at s = %.4f m", s);
            return -1;
        }
        wt_ik_result ir;
        const wt_status st = wt_ik_solve_f32(r, &warm, tg.T, q, &ir, NULL, 0);
        if (st != WT_OK) {
            snprintf(err, errlen, "spin planner: the smoothed profile is not reachable at s = %.4f m (%s)", s, wt_status_str(st));
            return -1;
        }
        if (k > 0)
            for (int j = 0; j < n; ++j) {
                const double f = fabs((double)ir.q[j] - q[j]) / (ds / sub / v) / r->j[j].qd_max;
                if (f > res->max_speed_frac) res->max_speed_frac = f;
            }
        memcpy(q, ir.q, sizeof q);
        double qd[WT_MAX_JOINTS];
        to_d(q, n, qd);
        res->min_limit_margin_rad = fmin(res->min_limit_margin_rad, wt_spinplan_margin(r, qd));
        res->min_manipulability = fmin(res->min_manipulability, wt_spinplan_manip(r, qd));
        res->min_sigma = fmin(res->min_sigma, wt_spinplan_sigma_min(r, qd));
        res->spin_min_rad = fmin(res->spin_min_rad, psi);
        res->spin_max_rad = fmax(res->spin_max_rad, psi);
    }
    if (res->max_speed_frac > 1.0) {
        snprintf(err, errlen, "spin planner: the profile needs %.0f %% of a joint's vel_max at %g m/s", 100 * res->max_speed_frac, v);
        return -1;
    }
    return 0;
}

#define MAX_BRANCHES 8
#define NSEEDS 48

/* The distinct IK solutions of the start pose (ψ = ψ_ref = 0) inside the
 * limits: from q_seed (or home) first, then from fixed low-discrepancy seeds
 * over the joint ranges (Halton, bases 2 3 5 7 11 13); distinct = some
 * joint more than 0.3 rad apart. At most MAX_BRANCHES. */
static int branches(const wt_robot *r, const stage_t *s0, const float *q_seed, float out[][WT_MAX_JOINTS])
{
    static const int base[6] = { 2, 3, 5, 7, 11, 13 };
    wt_ik_config cold;
    wt_ik_default_config(&cold);
    cold.dls.restarts = 0;
    float T[16];
    turned(s0, 0.0, T);
    int nb = 0;
    for (int k = 0; k <= NSEEDS && nb < MAX_BRANCHES; ++k) {
        float q0[WT_MAX_JOINTS] = { 0 };
        for (int j = 0; j < r->n; ++j) {
            if (k == 0) { q0[j] = q_seed ? q_seed[j] : r->j[j].q_home; continue; }
            double f = 1.0, h = 0.0;
            for (int i = k; i > 0; i /= base[j]) { f /= base[j]; h += f * (i % base[j]); }
            q0[j] = (float)(r->j[j].q_min + h * (r->j[j].q_max - r->j[j].q_min));
        }
        wt_ik_result res;
        if (wt_ik_solve_f32(r, &cold, T, q0, &res, NULL, 0) != WT_OK) continue;
        int dup = 0;
        for (int b = 0; b < nb && !dup; ++b) {
            double d = 0;
            for (int j = 0; j < r->n; ++j) d = fmax(d, fabs((double)res.q[j] - out[b][j]));
            dup = d < 0.3;
        }
        if (!dup) memcpy(out[nb++], res.q, sizeof out[0]);
    }
    return nb;
}

/* Every arm branch found at the start: the DP on each (into *S2), the
 * cheapest complete one kept in *S. 0, or -1 with the error of the branch
 * that got furthest. */
static int search(const wt_robot *r, const wt_spinplan_cfg *c, const stage_t *sg, int M, int J, double ds, double v,
                  const float *q_seed, state_t **S, state_t **S2, char *err, size_t errlen)
{
    float br[MAX_BRANCHES][WT_MAX_JOINTS];
    const int nbr = branches(r, &sg[0], q_seed, br);
    if (nbr == 0) {
        snprintf(err, errlen, "spin planner: the seam's start (s = 0) is not reachable inside the joint limits");
        return -1;
    }
    int best_b = -1, far = -1;
    double best_cost = INFINITY;
    char e_far[512] = "";
    for (int b = 0; b < nbr; ++b) {
        int kf = 0;
        char e2[512];
        if (dp(r, c, sg, M, J, ds, v, br[b], *S2, &kf, e2, sizeof e2)) {
            if (kf > far) { far = kf; snprintf(e_far, sizeof e_far, "%s", e2); }
            continue;
        }
        double cb = INFINITY;
        for (int i = 0; i < J; ++i) cb = fmin(cb, (*S2)[(size_t)M * J + i].cost);
        if (getenv("WT_SPINPLAN_DEBUG")) fprintf(stderr, "spinplan: branch %d: cost %.4g\n", b, cb);
        if (cb < best_cost) {
            best_cost = cb;
            best_b = b;
            state_t *t2 = *S; *S = *S2; *S2 = t2;
        }
    }
    if (best_b < 0) {
        snprintf(err, errlen, "%s (%d arm branch%s tried)", e_far, nbr, nbr == 1 ? "" : "es");
        return -1;
    }
    return 0;
}

/* The best end state of S, back along the predecessors: the spins ψ_k =
 * ψ_ref + δ_k (δ unwrapped — the grid is a circle: a step from −180° to
 * +172.5° is −7.5° — and smoothed) and the joints at s = 0. */
static void backtrack(const state_t *S, const stage_t *sg, const wt_spinplan_cfg *c, int M, int J, double ds,
                      double *psi, float q_first[WT_MAX_JOINTS])
{
    int j = -1;
    for (int i = 0; i < J; ++i) {
        const state_t *x = &S[(size_t)M * J + i];
        if (isfinite(x->cost) && (j < 0 || x->cost < S[(size_t)M * J + j].cost)) j = i;
    }
    double *delta = psi;
    for (int k = M; k >= 0; --k) {
        delta[k] = -M_PI + j * c->step_rad;
        if (k < M) { /* unwrap against the later point */
            while (delta[k] - delta[k + 1] > M_PI) delta[k] -= 2 * M_PI;
            while (delta[k] - delta[k + 1] < -M_PI) delta[k] += 2 * M_PI;
        }
        if (k > 0) j = S[(size_t)k * J + j].from;
    }
    memcpy(q_first, S[j].q, sizeof(float) * WT_MAX_JOINTS);
    int passes = (int)ceil(2.0 * (c->smooth_m / ds) * (c->smooth_m / ds) / 4.0); /* variance passes/2 = (L/ds)²/4 */
    if (passes > 2000) passes = 2000;
    smooth(delta, M, passes);
    for (int k = 0; k <= M; ++k) psi[k] = sg[k].psi_ref + delta[k];
}

/* The B-spline's control points: sample k is the curve's value at knot k
 * when c[k+1] = ψ_k and the ends are extended linearly (c[k] + 4c[k+1] +
 * c[k+2] = 6ψ_k there; elsewhere the curve smooths the samples a little
 * more, which a free spin welcomes). M + 3 points. */
static void ctrl_points(const double *psi, int M, float *ctrl)
{
    for (int k = 0; k <= M; ++k) ctrl[k + 1] = (float)psi[k];
    ctrl[0] = (float)(2 * psi[0] - psi[1]);
    ctrl[M + 2] = (float)(2 * psi[M] - psi[M - 1]);
}

int wt_spinplan_run(const wt_robot *r, const wt_seam_f32 *seam, const wt_torch_cfg_f32 *torch, double length_m,
                    double v_m_s, const float *q_seed, const wt_spinplan_cfg *cfg_in, wt_spinplan_result *res,
                    char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    wt_spinplan_cfg c;
    if (cfg_in) c = *cfg_in;
    else wt_spinplan_default_cfg(&c);
    if (!r || !seam || !torch || r->task_dim != 6 || r->n != 6) {
        snprintf(err, errlen, "spin planner: needs a six-axis robot with a pose task");
        return -1;
    }
    if (!(length_m > 0) || !(v_m_s > 0) || !(c.ds_m > 0) || !(c.step_rad > 0) || c.max_ddelta < 0 || c.max_ddelta > 7) {
        snprintf(err, errlen, "spin planner: invalid arguments");
        return -1;
    }
    int M = (int)ceil(length_m / c.ds_m - 1e-9);
    if (M < 1) M = 1;
    if ((unsigned)M + 3u > WT_SPIN_MAX_CTRL) M = (int)WT_SPIN_MAX_CTRL - 3;
    const double ds = length_m / M;
    const int J = (int)floor(2 * M_PI / c.step_rad + 0.5);
    c.step_rad = 2 * M_PI / J;
    stage_t *sg = malloc((size_t)(M + 1) * sizeof *sg);
    state_t *S = malloc((size_t)(M + 1) * (size_t)J * sizeof *S), *S2 = malloc((size_t)(M + 1) * (size_t)J * sizeof *S2);
    double *psi = malloc((size_t)(M + 1) * sizeof *psi);
    float *ctrl = malloc((size_t)(M + 3) * sizeof *ctrl);
    int rc = -1;
    if (!sg || !S || !S2 || !psi || !ctrl) {
        snprintf(err, errlen, "out of memory");
        goto out;
    }
    if (stages_make(seam, torch, M, ds, sg, err, errlen)) goto out;
    if (search(r, &c, sg, M, J, ds, v_m_s, q_seed, &S, &S2, err, errlen)) goto out;
    float qf[WT_MAX_JOINTS];
    backtrack(S, sg, &c, M, J, ds, psi, qf);
    memcpy(res->q_start, qf, sizeof res->q_start);
    ctrl_points(psi, M, ctrl);
    res->ctrl_rad = ctrl;
    res->n = (unsigned)M + 3u;
    res->ds_m = ds;
    res->stages = M + 1;
    res->states = J;
    ctrl = NULL;
    wt_spin_profile_f32 sp = { 0.0f, res->ctrl_rad, res->n, (float)ds };
    if (measure(r, seam, torch, &sp, M, ds, v_m_s, qf, res, err, errlen)) {
        wt_spinplan_free(res);
        goto out;
    }
    if (getenv("WT_SPINPLAN_DEBUG"))
        fprintf(stderr, "spinplan: %d stages x %d states: spin %.1f..%.1f deg, margin %.4f rad, |det J| %.4g, sigma_min %.4g, speed %.3f vel_max\n",
                res->stages, res->states, res->spin_min_rad * 180 / M_PI, res->spin_max_rad * 180 / M_PI,
                res->min_limit_margin_rad, res->min_manipulability, res->min_sigma, res->max_speed_frac);
    rc = 0;
out:
    free(sg);
    free(S);
    free(S2);
    free(psi);
    free(ctrl);
    return rc;
}

int wt_spinplan_given(const wt_robot *r, const wt_seam_f32 *seam, const wt_torch_cfg_f32 *torch,
                      const wt_spin_profile_f32 *sp, double length_m, double v_m_s, const float *q_seed,
                      wt_spinplan_result *res, char *err, size_t errlen)
{
    memset(res, 0, sizeof *res);
    if (!r || !seam || !torch || !sp || r->task_dim != 6 || r->n != 6 || !(length_m > 0) || !(v_m_s > 0)) {
        snprintf(err, errlen, "spin planner: needs a six-axis robot with a pose task");
        return -1;
    }
    wt_spinplan_cfg c;
    wt_spinplan_default_cfg(&c);
    int M = (int)ceil(length_m / c.ds_m - 1e-9);
    if (M < 1) M = 1;
    const double ds = length_m / M;
    /* the start pose as the profile turns it */
    wt_seam_point_f32 pt;
    wt_torch_target_f32 tg;
    if (wt_seam_eval_f32(seam, 0.0f, &pt) != WT_OK || wt_torch_target_at_f32(&pt, torch, 0.0f, 0.0f, NULL, &tg) != WT_OK ||
        wt_torch_spin_apply_f32(sp, 0.0f, 0.0f, 0.0f, &tg, NULL) != WT_OK) {
        snprintf(err, errlen, "spin planner: the seam cannot be evaluated at s = 0");
        return -1;
    }
    stage_t s0;
    memcpy(s0.T, tg.T, sizeof s0.T);
    s0.psi_ref = 0.0;
    float br[MAX_BRANCHES][WT_MAX_JOINTS];
    const int nbr = branches(r, &s0, q_seed, br);
    int best = -1;
    wt_spinplan_result tr;
    char e2[512];
    snprintf(err, errlen, "spin planner: the seam's start (s = 0) is not reachable inside the joint limits");
    for (int b = 0; b < nbr; ++b) {
        memset(&tr, 0, sizeof tr);
        if (measure(r, seam, torch, sp, M, ds, v_m_s, br[b], &tr, e2, sizeof e2)) {
            snprintf(err, errlen, "%s (%d arm branch%s tried)", e2, nbr, nbr == 1 ? "" : "es");
            continue;
        }
        if (best < 0 || tr.min_limit_margin_rad > res->min_limit_margin_rad) {
            best = b;
            *res = tr;
            memcpy(res->q_start, br[b], sizeof res->q_start);
        }
    }
    if (best < 0) return -1;
    res->stages = M + 1;
    res->states = 1;
    return 0;
}

int wt_spinplan_pose(const wt_robot *r, const wt_ik_config *cfg, const float T[16], const float q0[], double *psi_rad,
                     float T_out[16])
{
    wt_spinplan_cfg c;
    wt_spinplan_default_cfg(&c);
    enum { NS = 72 };
    double margin[NS], mu[NS], mu_best = 0.0;
    int ok[NS];
    stage_t st;
    memcpy(st.T, T, sizeof st.T);
    st.psi_ref = 0.0;
    for (int i = 0; i < NS; ++i) {
        float Ti[16];
        turned(&st, i * (2 * M_PI / NS), Ti);
        wt_ik_result res;
        ok[i] = wt_ik_solve_f32(r, cfg, Ti, q0, &res, NULL, 0) == WT_OK;
        if (!ok[i]) continue;
        double qd[WT_MAX_JOINTS];
        to_d(res.q, r->n, qd);
        margin[i] = wt_spinplan_margin(r, qd);
        mu[i] = wt_spinplan_manip(r, qd);
        margin[i] = limit_cost(&c, margin[i]) + sing_cost(&c, wt_spinplan_sigma_min(r, qd)); /* as a cost */
        if (mu[i] > mu_best) mu_best = mu[i];
    }
    int best = -1;
    double cbest = INFINITY;
    for (int i = 0; i < NS; ++i) {
        if (!ok[i]) continue;
        const double rel = mu_best > 0 ? 1.0 - mu[i] / mu_best : 1.0;
        const double cost = margin[i] + c.w_manip * rel * rel;
        if (cost < cbest) { cbest = cost; best = i; }
    }
    if (best < 0) return -1;
    *psi_rad = best * (2 * M_PI / NS);
    if (*psi_rad > M_PI) *psi_rad -= 2 * M_PI;
    turned(&st, *psi_rad, T_out);
    return 0;
}
