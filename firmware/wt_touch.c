/* wt_touch.c — touch sensing's search routine and shift (wt_touch.h). */
#include "wt_touch.h"

#include <math.h>

static float dot3(const float a[3], const float b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void wt_touch_cfg_default(wt_touch_cfg *c)
{
    c->n = 1;
    for (int i = 0; i < WT_TOUCH_MAX; i++) {
        for (int k = 0; k < 3; k++) c->start_m[i][k] = c->dir[i][k] = c->normal[i][k] = 0.0f;
        c->dir[i][2] = -1.0f;
        c->expect_m[i] = 0.0f;
    }
    c->max_m = 0.01f;
    c->speed_m_s = 0.01f;
    c->accel_m_s2 = 0.5f;
    c->move_speed_m_s = 0.05f;
    c->latency_s = 0.0f;
}

wt_status wt_touch_start(wt_touch *t, const wt_touch_cfg *c)
{
    if (!t || !c || c->n < 1 || c->n > WT_TOUCH_MAX) return WT_E_ARG;
    if (!isfinite(c->max_m) || !isfinite(c->speed_m_s) || !isfinite(c->accel_m_s2) || !isfinite(c->latency_s) ||
        !isfinite(c->move_speed_m_s))
        return WT_E_NONFINITE;
    if (!(c->max_m > 0.0f) || c->max_m > 0.05f || !(c->speed_m_s > 0.0f) || c->speed_m_s > 0.1f ||
        !(c->accel_m_s2 > 0.0f) || c->accel_m_s2 > 10.0f || c->latency_s < 0.0f || c->latency_s > 0.05f ||
        !(c->move_speed_m_s > 0.0f) || c->move_speed_m_s > 0.5f)
        return WT_E_ARG;
    t->cfg = *c;
    for (int i = 0; i < c->n; i++) {
        const float *d = c->dir[i];
        for (int k = 0; k < 3; k++)
            if (!isfinite(d[k]) || !isfinite(c->normal[i][k]) || !isfinite(c->start_m[i][k])) return WT_E_NONFINITE;
        if (!isfinite(c->expect_m[i])) return WT_E_NONFINITE;
        if (c->expect_m[i] < 0.0f || c->expect_m[i] > 0.1f) return WT_E_ARG;
        if (fabsf(dot3(d, d) - 1.0f) > 1e-4f) return WT_E_ARG;
        float n[3] = {c->normal[i][0], c->normal[i][1], c->normal[i][2]};
        float ln = sqrtf(dot3(n, n));
        if (!(ln > 0.0f)) {
            n[0] = -d[0], n[1] = -d[1], n[2] = -d[2];
            ln = 1.0f;
        }
        float nd = dot3(n, d) / ln;
        if (!(fabsf(nd) >= 0.2f)) return WT_E_ARG;
        for (int k = 0; k < 3; k++) t->rows[i][k] = n[k] / ln / nd;
    }
    t->i = 0;
    t->phase = WT_TOUCH_SEARCH;
    t->why = WT_TOUCH_OK;
    t->lam = t->vel = t->mu = 0.0f;
    for (int i = 0; i < WT_TOUCH_MAX; i++) t->found_m[i] = 0.0f;
    for (int k = 0; k < 3; k++) t->shift_m[k] = 0.0f;
    t->steps = 0;
    return WT_OK;
}

/* δ = Nᵀ (N Nᵀ)⁻¹ b, N the first n rows (n <= 3), by Gauss-Jordan on the
 * n×n Gram matrix with partial pivoting. */
static wt_touch_why solve_shift(wt_touch *t)
{
    const int n = t->cfg.n;
    float G[WT_TOUCH_MAX][WT_TOUCH_MAX + 1];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) G[i][j] = dot3(t->rows[i], t->rows[j]);
        G[i][n] = t->found_m[i] - t->cfg.expect_m[i];
    }
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabsf(G[r][c]) > fabsf(G[p][c])) p = r;
        if (!(fabsf(G[p][c]) > 1e-6f)) return WT_TOUCH_SINGULAR;
        if (p != c)
            for (int k = 0; k <= n; k++) {
                float x = G[c][k];
                G[c][k] = G[p][k];
                G[p][k] = x;
            }
        for (int r = 0; r < n; r++) {
            if (r == c) continue;
            float f = G[r][c] / G[c][c];
            for (int k = c; k <= n; k++) G[r][k] -= f * G[c][k];
        }
    }
    for (int k = 0; k < 3; k++) t->shift_m[k] = 0.0f;
    for (int i = 0; i < n; i++) {
        float y = G[i][n] / G[i][i];
        for (int k = 0; k < 3; k++) t->shift_m[k] += t->rows[i][k] * y;
    }
    return WT_TOUCH_OK;
}

/* Move *x toward target with |v| <= vmax, |dv/dt| <= a (a trapezoid that
 * brakes to land on the target); 1 when there, at rest. */
static int trap_step(float *x, float *v, float target, float vmax, float a, float dt)
{
    float e = target - *x;
    float dir = e >= 0.0f ? 1.0f : -1.0f;
    float vs = *v * dir; /* speed toward the target */
    float brake = vs > 0.0f ? vs * vs / (2.0f * a) : 0.0f;
    if (fabsf(e) <= brake + vs * dt)
        vs = fmaxf(vs - a * dt, 0.0f);
    else
        vs = fminf(vs + a * dt, vmax);
    float step = vs * dt;
    if (fabsf(e) <= step || (fabsf(e) < 1e-6f && vs <= a * dt)) {
        *x = target;
        *v = 0.0f;
        return 1;
    }
    *x += dir * step;
    *v = dir * vs;
    return 0;
}

static void fill(const wt_touch *t, wt_touch_out *out)
{
    const int i = t->i < t->cfg.n ? t->i : t->cfg.n - 1;
    for (int k = 0; k < 3; k++) {
        out->p_m[k] = t->cfg.start_m[i][k] + t->lam * t->cfg.dir[i][k];
        out->v_m_s[k] = t->vel * t->cfg.dir[i][k];
    }
    out->phase = t->phase;
    out->search = (uint8_t)i;
}

void wt_touch_step(wt_touch *t, float dt_s, uint8_t touch, const float p_meas_m[3], wt_touch_out *out)
{
    const wt_touch_cfg *c = &t->cfg;
    t->steps++;
    if (t->phase == WT_TOUCH_SEARCH) {
        const float *d = c->dir[t->i], *s0 = c->start_m[t->i];
        if (touch) {
            if (t->lam <= 0.0f && t->vel <= 0.0f) { /* touching before moving: the start is inside the part */
                t->phase = WT_TOUCH_FAILED;
                t->why = WT_TOUCH_AT_START;
                fill(t, out);
                return;
            }
            float r[3] = {p_meas_m[0] - s0[0], p_meas_m[1] - s0[1], p_meas_m[2] - s0[2]};
            t->found_m[t->i] = dot3(r, d) - c->speed_m_s * c->latency_s;
            t->phase = WT_TOUCH_RETRACT;
        } else if (t->lam > c->expect_m[t->i] + c->max_m) {
            t->phase = WT_TOUCH_FAILED;
            t->why = WT_TOUCH_NOT_FOUND;
            t->vel = 0.0f;
            fill(t, out);
            return;
        } else {
            t->vel = fminf(t->vel + c->accel_m_s2 * dt_s, c->speed_m_s);
            t->lam += t->vel * dt_s;
        }
    }
    if (t->phase == WT_TOUCH_RETRACT && trap_step(&t->lam, &t->vel, 0.0f, c->speed_m_s, c->accel_m_s2, dt_s)) {
        if (t->i + 1 < c->n) {
            t->phase = WT_TOUCH_TRANSIT; /* to the next start, along the straight line */
            t->mu = 0.0f;
            t->vel = 0.0f;
        } else {
            t->why = solve_shift(t);
            t->phase = t->why == WT_TOUCH_OK ? WT_TOUCH_DONE : WT_TOUCH_FAILED;
        }
    } else if (t->phase == WT_TOUCH_TRANSIT) {
        const float *a = c->start_m[t->i], *b = c->start_m[t->i + 1];
        float ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        float L = sqrtf(dot3(ab, ab));
        if (trap_step(&t->mu, &t->vel, L, c->move_speed_m_s, c->accel_m_s2, dt_s)) {
            t->i++;
            t->phase = WT_TOUCH_SEARCH;
            t->lam = 0.0f;
            t->vel = 0.0f;
        } else {
            float u = L > 0.0f ? t->mu / L : 1.0f;
            for (int k = 0; k < 3; k++) {
                out->p_m[k] = a[k] + u * ab[k];
                out->v_m_s[k] = L > 0.0f ? t->vel * ab[k] / L : 0.0f;
            }
            out->phase = t->phase;
            out->search = t->i;
            return;
        }
    }
    fill(t, out);
}
