/* wt_laser.c — the simulated laser line scanner (wt_laser.h). */
#include "wt_laser.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wt_linalg.h"
#include "wt_rng.h"

struct wt_laser {
    wt_laser_cfg cfg;
    const wt_wp *wp;
    wt_sim_rng rng;
    double cos_max_inc;
    double next_acq_s;     /* the next acquisition is due at this time */
    int started;
    double s_last;         /* the nominal arc length seen last (the next scan's hint) */
    uint64_t seq;
    wt_laser_profile *q;   /* latency queue (ring) */
    double *lam, *cinc, *sft; /* per column: hit distance, incidence, foot point (scan scratch) */
    signed char *hit;         /* per column: 1 hit, 0 none, −1 cast error */
    int qcap, qhead, qn;
    wt_laser_stats st;
};

static int lfail(char *err, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int lfail(char *err, size_t n, const char *fmt, ...)
{
    if (err && n) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, n, fmt, ap);
        va_end(ap);
    }
    return -EINVAL;
}

static int rigid(const double T[16])
{
    for (int i = 0; i < 16; ++i)
        if (!isfinite(T[i])) return 0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += T[4 * k + a] * T[4 * k + b];
            if (fabs(d - (a == b)) > 1e-6) return 0;
        }
    return fabs(T[12]) + fabs(T[13]) + fabs(T[14]) + fabs(T[15] - 1) < 1e-12;
}

int wt_laser_create(const wt_laser_cfg *cfg, const wt_wp *wp, wt_laser **out, char *err, size_t errlen)
{
    if (!cfg || !wp || !out) return lfail(err, errlen, "laser: NULL argument");
    *out = NULL;
    if (!cfg->has_mount || !rigid(cfg->mount)) return lfail(err, errlen, "laser: no rigid sensor mount");
    if (cfg->points < 16 || cfg->points > WT_LASER_MAX_POINTS || !(cfg->rate_hz > 0) || !(cfg->latency_s >= 0) ||
        !(cfg->standoff_m > 0) || !(cfg->range_m > 0) || !(cfg->fov_m > 0) || !(cfg->noise_m >= 0))
        return lfail(err, errlen, "laser: configuration out of range");
    wt_laser *L = calloc(1, sizeof *L);
    if (!L) return -ENOMEM;
    L->cfg = *cfg;
    L->wp = wp;
    L->rng.s = cfg->seed;
    L->cos_max_inc = cos(cfg->max_incidence_rad);
    L->s_last = NAN;
    L->qcap = (int)ceil(cfg->latency_s * cfg->rate_hz) + 4;
    L->q = malloc((size_t)L->qcap * sizeof *L->q);
    const size_t np = (size_t)cfg->points;
    L->lam = malloc(np * sizeof *L->lam);
    L->cinc = malloc(np * sizeof *L->cinc);
    L->sft = malloc(np * sizeof *L->sft);
    L->hit = malloc(np);
    if (!L->q || !L->lam || !L->cinc || !L->sft || !L->hit) {
        wt_laser_destroy(L);
        return -ENOMEM;
    }
    *out = L;
    return 0;
}

void wt_laser_destroy(wt_laser *L)
{
    if (!L) return;
    free(L->q);
    free(L->lam);
    free(L->cinc);
    free(L->sft);
    free(L->hit);
    free(L);
}

const wt_laser_cfg *wt_laser_config(const wt_laser *L) { return L ? &L->cfg : NULL; }

/* R^T (p − o) for the pose T */
static void to_sensor(const double T[16], const double p[3], double o[3])
{
    const double d[3] = { p[0] - T[3], p[1] - T[7], p[2] - T[11] };
    for (int i = 0; i < 3; ++i) o[i] = T[i] * d[0] + T[4 + i] * d[1] + T[8 + i] * d[2];
}

int wt_laser_scan(wt_laser *L, const double T[16], double s_hint, wt_laser_profile *out)
{
    if (!L || !T || !out) return -EINVAL;
    for (int i = 0; i < 16; ++i)
        if (!isfinite(T[i])) return -EDOM;
    const wt_laser_cfg *c = &L->cfg;
    const double o[3] = { T[3], T[7], T[11] };
    const double zmin = c->standoff_m - 0.5 * c->range_m, zmax = c->standoff_m + 0.5 * c->range_m;
    out->columns = c->points;
    out->n = 0;
    out->dropped = 0;
    memcpy(out->world_sensor, T, sizeof out->world_sensor);
    /* The geometry, in two passes: every COARSE-th column (and the last) is cast from the sensor; a
     * column between two that both hit within 2 mm of each other starts 1 mm before the nearer of
     * their hits (nothing can stand in front of it that they both missed but a feature narrower
     * than COARSE columns), else it is cast from the sensor too. Then noise etc. in column order. */
    enum { COARSE = 8 };
    const int N = c->points;
    double s = s_hint;
    for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i < N; ++i) {
            const int coarse = i % COARSE == 0 || i == N - 1;
            if (coarse != (pass == 0)) continue;
            const double xs = c->fov_m * ((i + 0.5) / N - 0.5);
            const double dn = sqrt(xs * xs + c->standoff_m * c->standoff_m);
            const double ds[3] = { xs / dn, 0, c->standoff_m / dn }; /* sensor frame */
            const double dw[3] = { T[0] * ds[0] + T[2] * ds[2], T[4] * ds[0] + T[6] * ds[2], T[8] * ds[0] + T[10] * ds[2] };
            double from = 0;
            if (pass == 1) {
                const int a = i - i % COARSE, b = a + COARSE < N - 1 ? a + COARSE : N - 1;
                s = L->sft[a];
                if (L->hit[a] == 1 && L->hit[b] == 1 && fabs(L->lam[a] - L->lam[b]) < 2e-3)
                    from = fmax(0.0, fmin(L->lam[a], L->lam[b]) - 1e-3);
            }
            wt_wp_hit h = { 0 };
            const int rc = wt_wp_raycast_from(L->wp, o, dw, from, zmax / ds[2], &s, &h);
            L->hit[i] = (signed char)(rc < 0 ? -1 : rc);
            L->lam[i] = h.dist_m;
            L->cinc[i] = h.cos_incidence;
            L->sft[i] = s;
            L->st.ray_evals += (uint64_t)h.evals;
        }
    for (int i = 0; i < N; ++i) {
        const double xs = c->fov_m * ((i + 0.5) / N - 0.5);
        const double dn = sqrt(xs * xs + c->standoff_m * c->standoff_m);
        const double dx = xs / dn, dz = c->standoff_m / dn;
        if (L->hit[i] < 0) ++L->st.ray_errors;
        double lam = L->lam[i];
        const int ok = L->hit[i] == 1 && lam * dz >= zmin && L->cinc[i] >= L->cos_max_inc &&
                       !(wt_sim_rng_unif(&L->rng) < c->dropout);
        if (!ok) {
            ++out->dropped;
            continue;
        }
        lam += c->noise_m * wt_sim_rng_normal(&L->rng);
        if (c->outliers > 0 && wt_sim_rng_unif(&L->rng) < c->outliers) {
            ++L->st.outliers;
            lam = wt_sim_rng_unif(&L->rng) < 0.5 ? lam * (0.6 + 0.4 * wt_sim_rng_unif(&L->rng))
                                                 : lam + 0.003 * wt_sim_rng_unif(&L->rng);
        }
        out->x_m[out->n] = (float)(lam * dx);
        out->z_m[out->n] = (float)(lam * dz);
        ++out->n;
    }
    const double s_mid = L->sft[N / 2];
    L->st.points += (uint64_t)out->n;
    L->st.dropped += (uint64_t)out->dropped;
    /* the truth: the actual seam's crossing of the laser plane (normal = sensor y) */
    out->truth_valid = 0;
    double sh = isfinite(s_mid) ? s_mid : isfinite(s) ? s : L->s_last;
    if (!isfinite(sh)) { /* nothing seen: the foot of the sensor's axis point at the standoff */
        const double pa[3] = { o[0] + c->standoff_m * T[2], o[1] + c->standoff_m * T[6], o[2] + c->standoff_m * T[10] };
        double dd;
        double sf = NAN;
        if (wt_wp_distance(L->wp, pa, &sf, &dd, NULL) == 0) sh = sf;
    }
    if (isfinite(sh)) {
        const double ny[3] = { T[1], T[5], T[9] };
        wt_wp_seam_pt sp;
        if (wt_wp_seam_plane(L->wp, o, ny, sh, &sp) == 0) {
            out->truth_valid = 1;
            out->truth_s_m = sp.s_m;
            to_sensor(T, sp.p_m, out->truth_root_m);
            for (int i = 0; i < 3; ++i)
                out->truth_normal[i] = T[i] * sp.bisector[0] + T[4 + i] * sp.bisector[1] + T[8 + i] * sp.bisector[2];
            L->s_last = sp.s_m;
        }
    }
    return 0;
}

int wt_laser_update(wt_laser *L, double t_s, const double world_tcp[16])
{
    if (!L || !world_tcp) return -EINVAL;
    if (!isfinite(t_s)) return -EDOM;
    if (!L->started) {
        L->started = 1;
        L->next_acq_s = t_s;
    }
    if (L->st.silent || t_s + 1e-12 < L->next_acq_s) return 0;
    /* one acquisition per call; the schedule stays on its grid */
    const double per = 1.0 / L->cfg.rate_hz;
    while (L->next_acq_s <= t_s + 1e-12) L->next_acq_s += per;
    double T[16];
    wt_tf_mul_f64(world_tcp, L->cfg.mount, T);
    if (L->qn == L->qcap) { /* cannot happen with the sized queue unless nobody takes: drop the oldest */
        L->qhead = (L->qhead + 1) % L->qcap;
        --L->qn;
        ++L->st.queue_overflows;
    }
    wt_laser_profile *p = &L->q[(L->qhead + L->qn) % L->qcap];
    const int rc = wt_laser_scan(L, T, L->s_last, p);
    if (rc) return rc;
    p->seq = ++L->seq;
    p->t_acq_s = t_s;
    p->t_deliver_s = t_s + L->cfg.latency_s;
    ++L->qn;
    ++L->st.acquired;
    return 0;
}

int wt_laser_take(wt_laser *L, double t_s, wt_laser_profile *out)
{
    if (!L || !out) return -EINVAL;
    if (L->qn == 0 || L->q[L->qhead].t_deliver_s > t_s + 1e-12) return 0;
    *out = L->q[L->qhead];
    L->qhead = (L->qhead + 1) % L->qcap;
    --L->qn;
    ++L->st.delivered;
    return 1;
}

void wt_laser_set_silent(wt_laser *L, int silent)
{
    if (L) L->st.silent = silent ? 1 : 0;
}

void wt_laser_get_stats(const wt_laser *L, wt_laser_stats *out)
{
    if (L && out) *out = L->st;
}

static void hook(void *user, const wt_sim *s)
{
    wt_sim_truth tr;
    if (wt_sim_truth_get(s, &tr) == 0) wt_laser_update((wt_laser *)user, tr.t_s, tr.tcp);
}

int wt_laser_attach(wt_laser *L, wt_sim *s)
{
    if (!L || !s) return -EINVAL;
    return wt_sim_add_period_hook(s, hook, L);
}

int wt_laser_detach(wt_laser *L, wt_sim *s)
{
    if (!L || !s) return -EINVAL;
    return wt_sim_remove_period_hook(s, hook, L);
}

int wt_laser_take_feature(wt_laser *L, double t_s, const wt_feat_cfg *cfg, wt_feat_work *work, wt_laser_profile *prof,
                          wt_feat_result *fr)
{
    if (wt_laser_take(L, t_s, prof) != 1) return 0;
    if (wt_feat_extract(cfg, prof->x_m, prof->z_m, (uint32_t)prof->n, work, fr) != WT_OK) {
        memset(fr, 0, sizeof *fr);
        fr->found = 0;
        fr->why = WT_FEAT_TOO_FEW_POINTS;
    }
    return 1;
}
