/* wt_tast.c — through-arc seam tracking's per-cycle estimator (wt_tast.h). */
#include "wt_tast.h"

#include <math.h>

static int finite2(const float v[2]) { return isfinite(v[0]) && isfinite(v[1]); }

void wt_tast_cfg_default(wt_tast_cfg *c, float slope_A_m, float amp_m, float dt_s, const float a_left[2],
                         const float a_right[2])
{
    c->slope_A_m = slope_A_m;
    c->a_left[0] = a_left[0];
    c->a_left[1] = a_left[1];
    c->a_right[0] = a_right[0];
    c->a_right[1] = a_right[1];
    c->window = 0.6f;
    c->amp_m = amp_m;
    c->delay_s = 0.015f;
    c->dt_s = dt_s;
    c->learn_cycles = 2;
    c->ref_left_A = 0.0f;
    c->ref_right_A = 0.0f;
    c->min_samples = 10;
    c->i_min_A = 15.0f;
    c->max_se_m = 0.002f;
}

static float det2(const float l[2], const float r[2]) { return l[0] * r[1] - l[1] * r[0]; }

wt_status wt_tast_cfg_check(const wt_tast_cfg *c)
{
    if (!c) return WT_E_ARG;
    if (!isfinite(c->slope_A_m) || !finite2(c->a_left) || !finite2(c->a_right) || !isfinite(c->window) ||
        !isfinite(c->amp_m) || !isfinite(c->delay_s) || !isfinite(c->dt_s) || !isfinite(c->ref_left_A) ||
        !isfinite(c->ref_right_A) || !isfinite(c->i_min_A) || !isfinite(c->max_se_m))
        return WT_E_NONFINITE;
    if (c->slope_A_m < -20000.0f || c->slope_A_m > -1000.0f) return WT_E_ARG;
    if (c->window < 0.3f || c->window > 0.98f) return WT_E_ARG;
    if (!(c->amp_m > 0.0f) || !(c->dt_s > 0.0f) || c->dt_s > 0.01f) return WT_E_ARG;
    if (c->delay_s < 0.0f || c->delay_s / c->dt_s > (float)(WT_TAST_DELAY_MAX - 1)) return WT_E_ARG;
    if (c->learn_cycles == 0 && (!(c->ref_left_A > 0.0f) || !(c->ref_right_A > 0.0f))) return WT_E_ARG;
    if (c->min_samples < 1 || !(c->max_se_m > 0.0f) || c->i_min_A < 0.0f) return WT_E_ARG;
    if (fabsf(det2(c->a_left, c->a_right)) < 0.05f) return WT_E_ARG;
    return WT_OK;
}

wt_status wt_tast_sens_face(const float n[2], const float d[2], float a[2])
{
    if (!n || !d || !a) return WT_E_ARG;
    if (!finite2(n) || !finite2(d)) return WT_E_NONFINITE;
    float ln = sqrtf(n[0] * n[0] + n[1] * n[1]);
    float ld = sqrtf(d[0] * d[0] + d[1] * d[1]);
    if (!(ln > 0.0f) || !(ld > 0.0f)) return WT_E_ARG;
    float nd = (n[0] * d[0] + n[1] * d[1]) / (ln * ld); /* cos of the incidence, < 0 */
    if (nd > -0.1f) return WT_E_ARG;
    /* a = n̂ / (n̂·d̂): CTWD is measured along the unit axis */
    a[0] = n[0] / ln / nd;
    a[1] = n[1] / ln / nd;
    return WT_OK;
}

static wt_status sens_pair(const float nl[2], const float nr[2], float work_rad, float a_l[2], float a_r[2])
{
    const float d[2] = {-sinf(work_rad), -cosf(work_rad)};
    wt_status st = wt_tast_sens_face(nl, d, a_l);
    return st != WT_OK ? st : wt_tast_sens_face(nr, d, a_r);
}

wt_status wt_tast_sens_fillet(float angle_rad, float work_rad, float a_left[2], float a_right[2])
{
    if (!isfinite(angle_rad) || !isfinite(work_rad)) return WT_E_NONFINITE;
    if (angle_rad < 0.5235987f || angle_rad > 2.6179938f || !a_left || !a_right) return WT_E_ARG;
    const float nf[2] = {0.0f, 1.0f}, nw[2] = {sinf(angle_rad), -cosf(angle_rad)};
    return sens_pair(nf, nw, work_rad, a_left, a_right);
}

wt_status wt_tast_sens_vgroove(float angle_rad, float work_rad, float a_left[2], float a_right[2])
{
    if (!isfinite(angle_rad) || !isfinite(work_rad)) return WT_E_NONFINITE;
    if (angle_rad < 0.3490658f || angle_rad > 2.7925268f || !a_left || !a_right) return WT_E_ARG;
    const float b = 0.5f * (3.14159265f - angle_rad); /* each face's slope from us */
    const float nl[2] = {-sinf(b), cosf(b)}, nr[2] = {sinf(b), cosf(b)};
    return sens_pair(nl, nr, work_rad, a_left, a_right);
}

static void win_clear(wt_tast_win *w)
{
    w->n = 0;
    w->sum = 0.0f;
    w->sum2 = 0.0f;
    w->s = 0.0f;
    w->corr[0] = 0.0f;
    w->corr[1] = 0.0f;
}

static void cycle_clear(wt_tast *t)
{
    win_clear(&t->left);
    win_clear(&t->right);
    t->cyc_sum = 0.0f;
    t->cyc_n = 0;
    t->bad_sample = 0;
}

wt_status wt_tast_start(wt_tast *t, const wt_tast_cfg *cfg)
{
    if (!t) return WT_E_ARG;
    wt_status st = wt_tast_cfg_check(cfg);
    if (st != WT_OK) return st;
    t->cfg = *cfg;
    float det = det2(cfg->a_left, cfg->a_right);
    /* [a_L; a_R] = [[lx, ly], [rx, ry]]; inverse = [[ry, -ly], [-rx, lx]]/det */
    t->minv[0] = cfg->a_right[1] / det;
    t->minv[1] = -cfg->a_left[1] / det;
    t->minv[2] = -cfg->a_right[0] / det;
    t->minv[3] = cfg->a_left[0] / det;
    t->delay_n = (uint32_t)(cfg->delay_s / cfg->dt_s + 0.5f);
    t->hist_n = 0;
    t->hist_head = 0;
    t->last_phase = -1.0f;
    t->started = 0;
    cycle_clear(t);
    t->learned = 0;
    t->ref_acc[0] = t->ref_acc[1] = 0.0f;
    t->ref[0] = cfg->ref_left_A;
    t->ref[1] = cfg->ref_right_A;
    t->s_first = 0.0f;
    t->s_learn_acc = 0.0f;
    t->s_ref = 0.0f;
    t->n_cycles = t->n_valid = t->n_invalid = 0;
    return WT_OK;
}

/* Shifted sums (the reference or the first sample as the shift) keep the
 * variance exact in float: Σ(x−K)² of 500 samples of 250 A would lose it. */
static void win_add(wt_tast_win *w, float shift, float i, const wt_tast_hist *h)
{
    float x = i - shift;
    w->n++;
    w->sum += x;
    w->sum2 += x * x;
    w->s += h->s;
    w->corr[0] += h->corr[0];
    w->corr[1] += h->corr[1];
}

static void finish_cycle(wt_tast *t, wt_tast_meas *out)
{
    const wt_tast_cfg *c = &t->cfg;
    const wt_tast_win *L = &t->left, *R = &t->right;
    const float nl = (float)L->n, nr = (float)R->n;
    float shift_l = t->ref[0], shift_r = t->ref[1];
    out->valid = 0;
    out->learning = 0;
    out->e_m[0] = out->e_m[1] = 0.0f;
    out->e_rel_m[0] = out->e_rel_m[1] = 0.0f;
    out->quality = 0.0f;
    out->n_left = (uint16_t)(L->n < 65535u ? L->n : 65535u);
    out->n_right = (uint16_t)(R->n < 65535u ? R->n : 65535u);
    out->i_left_A = L->n ? shift_l + L->sum / nl : 0.0f;
    out->i_right_A = R->n ? shift_r + R->sum / nr : 0.0f;
    out->i_mean_A = t->cyc_n ? t->cyc_sum / (float)t->cyc_n : 0.0f;
    float ns = nl + nr;
    out->s_m = ns > 0.0f ? (L->s + R->s) / ns : 0.0f;
    out->s_ref_m = t->s_ref;
    t->n_cycles++;
    int ok = !t->bad_sample && L->n >= c->min_samples && R->n >= c->min_samples;
    if (!ok) {
        t->n_invalid++;
        return;
    }
    if (t->learned < c->learn_cycles) {
        t->ref_acc[0] += out->i_left_A;
        t->ref_acc[1] += out->i_right_A;
        t->s_learn_acc += out->s_m;
        t->learned++;
        if (t->learned == c->learn_cycles) {
            t->ref[0] = t->ref_acc[0] / (float)c->learn_cycles;
            t->ref[1] = t->ref_acc[1] / (float)c->learn_cycles;
            t->s_ref = t->s_learn_acc / (float)c->learn_cycles - t->s_first;
        }
        out->learning = 1;
        return;
    }
    float dl = (out->i_left_A - t->ref[0]) / c->slope_A_m;
    float dr = (out->i_right_A - t->ref[1]) / c->slope_A_m;
    out->e_rel_m[0] = t->minv[0] * dl + t->minv[1] * dr;
    out->e_rel_m[1] = t->minv[2] * dl + t->minv[3] * dr;
    out->e_m[0] = (L->corr[0] + R->corr[0]) / ns + out->e_rel_m[0];
    out->e_m[1] = (L->corr[1] + R->corr[1]) / ns + out->e_rel_m[1];
    /* standard errors of the side means (in CTWD), then through M⁻¹ */
    float ml = L->sum / nl, mr = R->sum / nr;
    float vl = L->n > 1u ? (L->sum2 - nl * ml * ml) / (nl - 1.0f) : 0.0f;
    float vr = R->n > 1u ? (R->sum2 - nr * mr * mr) / (nr - 1.0f) : 0.0f;
    float sel = sqrtf((vl > 0.0f ? vl : 0.0f) / nl), ser = sqrtf((vr > 0.0f ? vr : 0.0f) / nr);
    float se_side = (sel > ser ? sel : ser) / fabsf(c->slope_A_m);
    float nf = sqrtf(t->minv[0] * t->minv[0] + t->minv[1] * t->minv[1] + t->minv[2] * t->minv[2] +
                     t->minv[3] * t->minv[3]);
    float q = 1.0f - nf * se_side / c->max_se_m;
    out->quality = q < 0.0f ? 0.0f : (q > 1.0f ? 1.0f : q);
    if (!finite2(out->e_m)) {
        t->n_invalid++;
        return;
    }
    out->valid = out->quality > 0.0f;
    if (out->valid)
        t->n_valid++;
    else
        t->n_invalid++;
}

int wt_tast_sample(wt_tast *t, const wt_tast_in *in, wt_tast_meas *out)
{
    const wt_tast_cfg *c = &t->cfg;
    wt_tast_hist *slot = &t->hist[t->hist_head];
    slot->y = in->y_m;
    slot->phase = in->phase;
    slot->s = in->s_m;
    slot->corr[0] = in->corr_m[0];
    slot->corr[1] = in->corr_m[1];
    t->hist_head = (t->hist_head + 1u) % WT_TAST_DELAY_MAX;
    if (t->hist_n < WT_TAST_DELAY_MAX) t->hist_n++;
    if (t->hist_n <= t->delay_n) return 0; /* the weave state the current belongs to is not known yet */
    const wt_tast_hist *h = &t->hist[(t->hist_head + WT_TAST_DELAY_MAX - 1u - t->delay_n) % WT_TAST_DELAY_MAX];

    int ended = 0;
    if (!isfinite(h->phase) || !isfinite(h->y)) {
        t->bad_sample = 1;
        return 0;
    }
    if (t->last_phase < 0.0f) {
        t->started = h->phase < 0.02f; /* started at the cycle's beginning */
        t->s_first = h->s;
    } else if (h->phase < t->last_phase - 0.5f) { /* the phase wrapped: a cycle ended */
        if (t->started) {
            finish_cycle(t, out);
            ended = 1;
        }
        t->started = 1;
        cycle_clear(t);
    }
    t->last_phase = h->phase;

    float i = in->current_A;
    if (!isfinite(i) || i < c->i_min_A) {
        t->bad_sample = 1;
        return ended;
    }
    t->cyc_sum += i;
    t->cyc_n++;
    float yn = h->y / c->amp_m;
    /* the shift: the reference once known, else the window's first sample */
    if (yn >= c->window) {
        if (t->left.n == 0 && t->learned < c->learn_cycles) t->ref[0] = i;
        win_add(&t->left, t->ref[0], i, h);
    } else if (yn <= -c->window) {
        if (t->right.n == 0 && t->learned < c->learn_cycles) t->ref[1] = i;
        win_add(&t->right, t->ref[1], i, h);
    }
    return ended;
}
