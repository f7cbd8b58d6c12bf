/*
 * feat_synth.h — synthetic laser-line profiles with known truth, for the
 * feature extractor's tests on the host (tests/unit/test_feat.c) and its
 * instruction counts on the Cortex-M4F (tests/feat/m4f_feat.c). Header only,
 * float, no libc beyond libm: it compiles for both.
 *
 * The joint is a polyline of segments in the sensor's (x, z) plane; the
 * scanner's rays leave the origin so that at the standoff depth they are
 * spaced uniformly over the field of view; each point is the nearest
 * segment hit along its ray (so faces shadow each other as in a real
 * scanner), then Gaussian range noise, outliers (half nearer — spatter —,
 * half deeper — reflections —, up to 3 mm) and dropouts (NaN) are applied.
 * This is an independent 2-D computation, not the simulator's 3-D model.
 */
#ifndef WT_FEAT_SYNTH_H
#define WT_FEAT_SYNTH_H

#include <math.h>
#include <stdint.h>

#include "wt_rng.h"

#define FS_MAX_SEG 8

typedef struct {
    float a[FS_MAX_SEG][2], b[FS_MAX_SEG][2];
    int n;
    float root[2];   /* the truth */
    float normal[2];
} fs_joint;

typedef wt_sim_rng fs_rng; /* the plant models' splitmix64 (sim/wt_rng.h) */

static inline uint64_t fs_next(fs_rng *g) { return wt_sim_rng_u64(g); }
static inline float fs_unif(fs_rng *g) { return (float)(fs_next(g) >> 40) * (1.0f / 16777216.0f); }
static inline float fs_gauss(fs_rng *g)
{
    float u = fs_unif(g);
    if (u < 1e-7f) u = 1e-7f;
    return sqrtf(-2.0f * logf(u)) * cosf(6.2831853f * fs_unif(g));
}

static inline void fs_seg(fs_joint *j, float ax, float az, float bx, float bz)
{
    if (j->n >= FS_MAX_SEG) return;
    j->a[j->n][0] = ax; j->a[j->n][1] = az;
    j->b[j->n][0] = bx; j->b[j->n][1] = bz;
    ++j->n;
}

/* A point p rotated by `tilt` about the root r (the sensor tilted the other way). */
static inline void fs_rot(const float r[2], float tilt, float x, float z, float *ox, float *oz)
{
    const float c = cosf(tilt), s = sinf(tilt), dx = x - r[0], dz = z - r[1];
    *ox = r[0] + c * dx - s * dz;
    *oz = r[1] + s * dx + c * dz;
}

/* Build a joint from its cross-section (y, z_up) pieces around the root at
 * r (sensor coordinates), "up" = toward the sensor, rotated by tilt. */
static inline void fs_place(fs_joint *j, const float r[2], float tilt, const float (*pts)[2], int npts)
{
    /* section (y, up) -> sensor (x = y, z = −up) about the root, then the tilt */
    for (int i = 0; i + 1 < npts; ++i) {
        float ax, az, bx, bz;
        fs_rot(r, tilt, r[0] + pts[i][0], r[1] - pts[i][1], &ax, &az);
        fs_rot(r, tilt, r[0] + pts[i + 1][0], r[1] - pts[i + 1][1], &bx, &bz);
        fs_seg(j, ax, az, bx, bz);
    }
    j->root[0] = r[0];
    j->root[1] = r[1];
}

/* Corner: faces along (−1, 0) … wait: the base to +y at z_up = 0 and a wall at the included angle th. */
static inline void fs_corner(fs_joint *j, const float r[2], float th, float tilt)
{
    j->n = 0;
    const float L = 0.05f;
    const float pts[3][2] = { { L, 0.0f }, { 0.0f, 0.0f }, { L * cosf(th), L * sinf(th) } };
    fs_place(j, r, tilt, pts, 3);
    const float ny = cosf(0.5f * th), nz = sinf(0.5f * th); /* bisector (y, up) */
    const float c = cosf(tilt), s = sinf(tilt);
    j->normal[0] = c * ny + s * nz;
    j->normal[1] = s * ny - c * nz;
}

/* Lap: lower plate to +y, the upper plate (thickness T) on −y, its edge at y = 0. */
static inline void fs_lap(fs_joint *j, const float r[2], float T, float tilt)
{
    j->n = 0;
    const float L = 0.05f;
    const float pts[4][2] = { { L, 0.0f }, { 0.0f, 0.0f }, { 0.0f, T }, { -L, T } };
    fs_place(j, r, tilt, pts, 4);
    const float c = cosf(tilt), s = sinf(tilt), ny = 0.70710678f, nz = 0.70710678f;
    j->normal[0] = c * ny + s * nz;
    j->normal[1] = s * ny - c * nz;
}

/* V groove: included angle th, depth D, root gap g; the root at the bottom centre. */
static inline void fs_vgroove(fs_joint *j, const float r[2], float th, float D, float g, float tilt)
{
    j->n = 0;
    const float L = 0.05f, w = D * tanf(0.5f * th);
    const float left[3][2] = { { -L, D }, { -0.5f * g - w, D }, { -0.5f * g, 0.0f } };
    const float right[3][2] = { { 0.5f * g, 0.0f }, { 0.5f * g + w, D }, { L, D } };
    fs_place(j, r, tilt, left, 3);
    fs_place(j, r, tilt, right, 3);
    const float c = cosf(tilt), s = sinf(tilt);
    j->normal[0] = s;
    j->normal[1] = -c;
}

/* Square butt: plates at z_up = 0 with a gap g (nothing below). */
static inline void fs_butt(fs_joint *j, const float r[2], float g, float tilt)
{
    j->n = 0;
    const float L = 0.05f;
    const float left[2][2] = { { -L, 0.0f }, { -0.5f * g, 0.0f } };
    const float right[2][2] = { { 0.5f * g, 0.0f }, { L, 0.0f } };
    fs_place(j, r, tilt, left, 2);
    fs_place(j, r, tilt, right, 2);
    const float c = cosf(tilt), s = sinf(tilt);
    j->normal[0] = s;
    j->normal[1] = -c;
}

/* A flat plate (no joint) and a convex ridge (a corner seen from outside). */
static inline void fs_flat(fs_joint *j, float z0, float slope)
{
    j->n = 0;
    fs_seg(j, -0.05f, z0 - 0.05f * slope, 0.05f, z0 + 0.05f * slope);
}
static inline void fs_ridge(fs_joint *j, const float r[2], float th)
{
    j->n = 0;
    const float L = 0.05f;
    /* the corner's faces going away from the sensor: up = −… */
    const float pts[3][2] = { { L * cosf(0.5f * th), -L * sinf(0.5f * th) }, { 0.0f, 0.0f },
                              { -L * cosf(0.5f * th), -L * sinf(0.5f * th) } };
    fs_place(j, r, 0.0f, pts, 3);
}

typedef struct {
    float standoff_m, fov_m;  /* rays spaced uniformly over fov at this depth */
    int points;
    float noise_m;            /* σ along the ray */
    float outliers;           /* fraction */
    float dropout;            /* fraction (NaN points) */
} fs_scan;

/* Cast the scan against the joint: x[i], z[i] (NaN where nothing was hit or dropped). */
static inline void fs_profile(const fs_joint *j, const fs_scan *sc, fs_rng *g, float *x, float *z)
{
    for (int i = 0; i < sc->points; ++i) {
        const float xs = sc->fov_m * (((float)i + 0.5f) / (float)sc->points - 0.5f);
        float dx = xs, dz = sc->standoff_m;
        const float dn = sqrtf(dx * dx + dz * dz);
        dx /= dn;
        dz /= dn;
        float best = INFINITY;
        for (int k = 0; k < j->n; ++k) {
            /* o + t d = a + u (b − a) */
            const float ex = j->b[k][0] - j->a[k][0], ez = j->b[k][1] - j->a[k][1];
            const float den = dx * (-ez) - dz * (-ex);
            if (fabsf(den) < 1e-12f) continue;
            const float ax = j->a[k][0], az = j->a[k][1];
            const float t = (ax * (-ez) - az * (-ex)) / den, u = (dx * az - dz * ax) / den;
            if (t > 0.0f && u >= 0.0f && u <= 1.0f && t < best) best = t;
        }
        float r = best;
        if (isfinite(r)) {
            r += sc->noise_m * fs_gauss(g);
            if (fs_unif(g) < sc->outliers) r = fs_unif(g) < 0.5f ? r * (0.5f + 0.5f * fs_unif(g)) : r + 0.003f * fs_unif(g);
            if (fs_unif(g) < sc->dropout) r = NAN;
        }
        x[i] = isfinite(r) ? r * dx : NAN;
        z[i] = isfinite(r) ? r * dz : NAN;
    }
}

#endif
