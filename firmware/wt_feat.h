/*
 * wt_feat.h — joint-feature extraction from one laser-line profile: the
 * joint's root point and its normal (the bisector of the open side) in the
 * sensor's coordinates, with a quality figure, or "no joint" with the
 * reason — never a point made up.
 *
 * ---------------------------------------------------------------- input
 * A profile is n points (x_m[i], z_m[i]) in the SENSOR frame: x across the
 * joint (the laser line), z the depth along the sensor's viewing axis (> 0,
 * away from the sensor, which sits at the origin). Any order; non-finite
 * points are skipped (a scanner's invalid columns); n <= WT_FEAT_MAX_POINTS.
 *
 * ---------------------------------------------------------------- joints
 *   CORNER   two faces meeting at a concave corner that opens toward the
 *            sensor: fillets, and the two-surface seams (saddle, curve,
 *            intersect). Root = the faces' intersection; normal = the
 *            bisector of the two faces' rays from the root.
 *   LAP      two (nearly) parallel faces at different depths: the upper
 *            plate's edge over the lower plate. Root = the upper face's
 *            last point toward the lower face, projected onto the lower
 *            face (the edge is perpendicular to the plates); normal = the
 *            bisector of the lower plate's normal and the direction off the
 *            edge. gap_m reports the step height.
 *   VGROOVE  up to four faces (top, bevel, bevel, top): the concave pair
 *            whose corner is deepest is the groove; with a root gap (the
 *            bevels' inner ends more than min_gap apart) root = on the
 *            bevels' bisector at the depth of the inner end nearer the apex
 *            (a third of a point spacing further: a bevel's last point is
 *            short of its edge by up to a spacing, never beyond), else the
 *            bevels' intersection; normal = the bisector. gap_m = the gap.
 *   BUTT     one face with a gap in it: root = the gap's centre on the
 *            face, normal = the face's normal toward the sensor; gap_m.
 *
 * ---------------------------------------------------------------- method
 * Faces are found one after the other by RANSAC on the points not yet
 * taken: cfg.hypotheses deterministic pairs (index stride by the golden
 * ratio, partner spans 1/16 … 7/16 of the list — pairs on one face are
 * likely because a profile is ordered across the joint), each scored on at
 * most WT_FEAT_SCORED of the candidates (a fixed stride), the best refined twice by
 * total least squares on every candidate within tol. Corners and grooves
 * are then refined as TWO SEGMENTS: every point goes to the nearer of the
 * two faces' segments from the corner (within tol), each face is refitted,
 * one round. Faces are least-squares fits in a frame that follows them
 * (re-framed at their middle after every fit); with cfg.curved_faces a
 * face may be a parabola — a pipe cut by the laser plane is an ellipse arc,
 * whose chord would miss the corner by its sagitta — kept only when its
 * sagitta exceeds tol/5 and its curvature is significant (> 4 σ); corners
 * of curved faces are found on the curves (Newton on their tangents).
 * Outliers (spatter, reflections) fall outside tol and are never fitted. Deterministic: the same profile gives the same result.
 *
 * Quality = (points on the joint's faces / valid points) × (1 − rms/tol),
 * in [0, 1]; rms_m the faces' residual RMS.
 *
 * Cost: O(n) per pass — faces are found on a subsample of at most
 * WT_FEAT_DETECT points (RANSAC hypotheses × WT_FEAT_SCORED residuals,
 * two fit passes), refined on every point — and no loop longer than a
 * compile-time bound (WT_FEAT_MAX_POINTS, WT_FEAT_MAX_HYP, 4 faces, 3
 * attempts). Measured for 640 points, 30 µm noise, 5 % outliers
 * (tests/feat, docs/seam-tracking.md): Cortex-M4F 180k instructions per
 * corner profile (max 190k), butt 149k, V-groove 218k, lap 290k (max 316k);
 * x86-64 159k. No heap, no recursion; the caller provides the work area
 * (wt_feat_work, 6.7 kB).
 *
 * Errors: WT_E_ARG (NULL, n > WT_FEAT_MAX_POINTS, a configuration out of
 * range); otherwise WT_OK with out->found 1 (a joint) or 0 and out->why.
 */
#ifndef WT_FEAT_H
#define WT_FEAT_H

#include <stdint.h>

#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_FEAT_MAX_POINTS 2048u
#define WT_FEAT_MAX_HYP 128u
#define WT_FEAT_SCORED 64u     /* candidates scored per hypothesis (at most) */
#define WT_FEAT_DETECT 192u    /* faces are found on at most this many points (a stride) */

typedef enum {
    WT_FEAT_CORNER = 0,
    WT_FEAT_LAP,
    WT_FEAT_VGROOVE,
    WT_FEAT_BUTT,
    WT_FEAT_JOINT_COUNT
} wt_feat_joint;

typedef enum {
    WT_FEAT_FOUND = 0,
    WT_FEAT_TOO_FEW_POINTS,  /* fewer valid points than two faces need */
    WT_FEAT_NO_FACE,         /* no line holds min_points */
    WT_FEAT_ONE_FACE,        /* one face only: a flat profile */
    WT_FEAT_ANGLE,           /* corner/groove: faces (nearly) parallel; lap: faces not parallel */
    WT_FEAT_CONVEX,          /* the corner does not open toward the sensor (a ridge, an edge) */
    WT_FEAT_FAR,             /* the root lies beyond max_extrap of a face's data */
    WT_FEAT_NO_STEP,         /* lap: the faces are one plane */
    WT_FEAT_NO_GAP,          /* butt: no gap of min_gap in the face */
    WT_FEAT_WHY_COUNT
} wt_feat_why;

typedef struct {
    float c[2];            /* a point on the face at the middle of its points (x, z), m */
    float u[2];            /* unit tangent there */
    float k;               /* shape: the face is c + t·u + k·t²·n (n = (−u_z, u_x)), 1/m; 0: straight */
    float lo, hi;          /* the points' extent along u from c, m */
    float rms_m;           /* residual RMS */
    uint16_t n;            /* inliers */
} wt_feat_line;

typedef struct {
    wt_feat_joint joint;
    float tol_m;           /* inlier band half-width, (0, 0.01] (default 2e-4) */
    float min_angle_rad;   /* corner, vgroove: the faces at least this far from parallel (10°);
                              lap: at most this far from parallel (10°). (0, π/4] */
    float max_extrap_m;    /* the root at most this far beyond a face's data (corner, lap 2 mm; vgroove 6 mm) */
    float min_step_m;      /* lap: the step between the plates at least (3e-4) */
    float min_gap_m;       /* butt: a gap at least this wide (2e-4); vgroove: a root gap counts from this
                              width (3e-4: below it the root is the bevels' intersection) */
    uint8_t curved_faces;  /* 1: a face may be curved (a pipe: a parabola when its curvature is
                              significant); 0: faces are straight. Default 1 for CORNER, else 0 */
    uint16_t min_points;   /* per face, >= 3 (15) */
    uint16_t hypotheses;   /* RANSAC pairs per face, 1 … WT_FEAT_MAX_HYP (32) */
} wt_feat_cfg;

typedef struct {
    uint8_t found;         /* 1: root/normal valid; 0: no joint (why) */
    uint8_t why;           /* a wt_feat_why */
    float root_m[2];       /* (x, z), sensor frame */
    float normal[2];       /* unit, from the root into the joint's open side (toward the torch) */
    float quality;         /* [0, 1] */
    float rms_m;           /* residual RMS of the joint's faces */
    float angle_rad;       /* corner, vgroove: included angle of the faces; else 0 */
    float gap_m;           /* vgroove, butt: root gap; lap: step height; else 0 */
    uint16_t points;       /* valid points in the profile */
    uint16_t inliers;      /* on the joint's faces */
    wt_feat_line face[2];  /* the joint's faces (butt: face[0] only) */
} wt_feat_result;

/* Caller-provided scratch (no heap); contents undefined between calls. */
typedef struct {
    uint16_t idx[WT_FEAT_MAX_POINTS];
    uint8_t lab[WT_FEAT_MAX_POINTS];
    uint8_t hist[256], hist2[256];
} wt_feat_work;

/* The defaults above for joint j. */
void wt_feat_cfg_default(wt_feat_cfg *cfg, wt_feat_joint j);

/* Check a configuration: WT_OK or WT_E_ARG. */
wt_status wt_feat_cfg_check(const wt_feat_cfg *cfg);

/* Extract the joint from one profile (see the header). */
wt_status wt_feat_extract(const wt_feat_cfg *cfg, const float *x_m, const float *z_m, uint32_t n, wt_feat_work *work,
                          wt_feat_result *out);

/* Short names: "corner", "lap", …; "found", "too few points", …. */
const char *wt_feat_joint_str(wt_feat_joint j);
const char *wt_feat_why_str(wt_feat_why w);

#ifdef __cplusplus
}
#endif
#endif
