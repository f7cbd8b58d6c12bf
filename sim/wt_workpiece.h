/*
 * wt_workpiece.h — the ACTUAL workpiece: the part as it really is, held
 * apart from the programmed (nominal) seam. The simulator's truth for the
 * sensors that look at the part — the laser line scanner (sim/wt_laser.h),
 * the welding power source's contact-tip-to-work distance and touch sensing
 * (issue 13) — and for the error to the actual seam (`seam_err_*`).
 *
 * ---------------------------------------------------------------- model
 * The nominal seam p(s) (wt_seam.h, world frame, arc length s, frame
 * [t us ns]) carries a joint made of SOLIDS whose union is the material:
 *   - section joints (line, arc, helix: fillet, lap, butt, vgroove —
 *     host/wpspec.h): convex polygons in the seam's cross-section
 *     (y along us, z along ns, the seam at the origin) swept along the seam;
 *   - surface joints (saddle, curve, intersect, passes): the seam's own
 *     implicit surfaces {φ <= 0} (wt_surface_f64, workpiece frame).
 * The actual part is the nominal one moved by
 *   1. a distortion D that shifts each cross-section within its normal
 *      plane: x -> x + δ(s*(x)), δ(s) = a(s)·us(s) + b(s)·ns(s), s*(x) the
 *      foot point of x on the nominal seam, a = bow_lat circle + wave,
 *      b = bow circle + wave_v; and for grooves the halves move apart by
 *      ±Δg(s)/2 along us (gap change, linear along the seam);
 *   2. a rigid fit-up A: x -> p0 + R·(x − p0) + offset, p0 the nominal seam's
 *      start point, R the rotation vector `rot` (world axes).
 * Because δ ⊥ t, the foot point of a world point y on the distorted part is
 * the foot point of A⁻¹(y) on the NOMINAL seam: the inverse map is one
 * scalar Newton solve, no fixed point. The actual seam (the root) is
 * c(s) = A(p(s) + δ(s)). Open seams continue straight beyond their ends
 * (the distortion held at its end value), so a sensor looking ahead past
 * the end sees a part, not a void. A distortion on a closed seam has a
 * whole number of waves (the wavelength is rounded to L/round(L/λ)).
 *
 * Each solid has an exact signed distance in its own coordinates (convex
 * polygon; φ/|∇φ| for implicit surfaces, first order); the union's is their
 * minimum. In world coordinates it is a distance to within the distortion's
 * slope (|δ'| <= 0.5 by the spec's bounds, ≈ 0.03 for a 2 mm bow over 0.3 m).
 *
 * Numerics: the nominal seam is tabulated once (creation) at stations at
 * most 1 mm apart and interpolated by cubic Hermite in p (with t) and ns
 * (with dW × ns): O(h⁴) — below 1e-12 m on the demo seams. Foot points:
 * Newton on (x − p(s))·p'(s) = 0 from a hint (the caller's last s), ≤ 16
 * iterations, 1e-13 m; without a hint (NaN) the nearest station first.
 *
 * ---------------------------------------------------------------- queries
 *   wt_wp_distance    signed distance from the surfaces (> 0 outside): the
 *                     wire tip meeting the part (touch sensing: <= 0)
 *   wt_wp_raycast     first hit of a ray (sphere tracing to 0.5 mm, then
 *                     secant/Illinois to 1e-10 m): the laser's rays, the
 *                     torch axis to the part (CTWD), a touch search's
 *                     distance to contact
 *   wt_wp_seam_at     the actual seam at a nominal arc length: point,
 *                     frame, joint bisector, gap
 *   wt_wp_seam_nearest  the actual seam's point nearest a world point
 *                     (the truth of seam_err_*: the error in [t us ns])
 *   wt_wp_seam_plane  where the actual seam crosses a plane (the laser
 *                     plane: the true root of a profile)
 *   wt_wp_set_fitup   move the part at run time (--inject offset/rot@T)
 *
 * Cost (x86, one core): distance ≈ 0.1 µs with a hint; a ray ≈ 1 µs
 * (≈ 8 distance evaluations); creation O(stations) seam evaluations.
 * Not thread-safe for writes (set_fitup); concurrent queries are fine.
 *
 * Errors: 0 / 1 as documented, or negative errno: -EINVAL (NULL, bad
 * argument, a definition the model rejects — the reason in err), -EDOM
 * (non-finite input), -ERANGE (a foot point did not converge: the point is
 * too far from the seam for its cross-section to be defined), -ENOMEM.
 */
#ifndef WT_WORKPIECE_H
#define WT_WORKPIECE_H

#include <stddef.h>

#include "wt_wpdef.h"
#include "wt_seam.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wt_wp wt_wp; /* opaque */

#define WT_WP_MAX_SOLIDS 4

/* Build the actual part of the seam `seam` (a host definition, placed in the
 * world: wt_seamspec.def after placement) with its joint and distortion.
 * dist may be NULL (the nominal part). -EINVAL with the reason in err. */
int wt_wp_create(const wt_seam_def_f64 *seam, const wt_joint_def *joint, const wt_wp_def *dist, wt_wp **out,
                 char *err, size_t errlen);
void wt_wp_destroy(wt_wp *wp);

/* The nominal seam it was built from (initialised), its length, whether closed. */
const wt_seam_f64 *wt_wp_nominal(const wt_wp *wp);
double wt_wp_length(const wt_wp *wp);
const wt_joint_def *wt_wp_joint(const wt_wp *wp);
int wt_wp_solids(const wt_wp *wp);

/* Replace the rigid fit-up (offset m, rotation vector rad, about the nominal
 * start point); the distortion is kept. -EINVAL, -EDOM. */
int wt_wp_set_fitup(wt_wp *wp, const double offset_m[3], const double rot_rad[3]);
void wt_wp_get_fitup(const wt_wp *wp, double offset_m[3], double rot_rad[3]);

/* s_hint (in/out, may be NULL): the nominal arc length of a nearby point,
 * NaN if unknown; on return the foot point of x. */

/* Signed distance of world point x from the actual part (m, > 0 outside),
 * and the solid nearest (0-based) if solid != NULL. 0, -EDOM, -ERANGE. */
int wt_wp_distance(const wt_wp *wp, const double x[3], double *s_hint, double *dist_m, int *solid);

/* Outward unit normal of the actual part at (near) x, by central
 * differences of the distance (h = 1e-6 m). 0, -EDOM, -ERANGE. */
int wt_wp_normal(const wt_wp *wp, const double x[3], double *s_hint, double n[3]);

typedef struct {
    double dist_m;         /* along the ray, m */
    double point_m[3];     /* world */
    double cos_incidence;  /* −d·∇(distance): 1 head-on, → 0 grazing (from the last secant slope) */
    int solid;             /* which solid was hit */
    int evals;             /* distance evaluations used (cost) */
} wt_wp_hit;

/* First intersection of the ray o + λ·d (d unit, λ in [0, max_m]) with the
 * actual part. 1 hit (hit filled), 0 miss, -EINVAL, -EDOM, -ERANGE. */
int wt_wp_raycast(const wt_wp *wp, const double o[3], const double d[3], double max_m, double *s_hint,
                  wt_wp_hit *hit);

/* The same from λ = from_m (0 <= from_m <= max_m) on: the caller vouches
 * that the ray is free of material before it (the laser's columns between
 * two neighbours that both hit further on). A start in the material is a hit
 * at from_m. */
int wt_wp_raycast_from(const wt_wp *wp, const double o[3], const double d[3], double from_m, double max_m,
                       double *s_hint, wt_wp_hit *hit);

/* A point of the actual seam (the root of the joint). */
typedef struct {
    double s_m;            /* nominal arc length */
    double p_m[3];         /* world */
    double t[3], us[3], ns[3]; /* the actual frame (unit, orthonormal, us = ns × t) */
    double bisector[3];    /* unit, from the root into the open side of the joint (the torch side) */
    double gap_m;          /* actual root gap (butt, vgroove), else 0 */
} wt_wp_seam_pt;

/* The actual seam at nominal arc length s (open seams: s may lie beyond the
 * ends, on the straight continuation). 0, -EDOM. */
int wt_wp_seam_at(const wt_wp *wp, double s_m, wt_wp_seam_pt *out);

/* The point of the actual seam nearest x (local search from s_hint; NaN:
 * the nearest station), and err_tun = x − p in the actual frame
 * (along t, us, ns). 0, -EDOM, -ERANGE (no convergence). */
int wt_wp_seam_nearest(const wt_wp *wp, const double x[3], double s_hint, wt_wp_seam_pt *out, double err_tun[3]);

/* The actual seam's crossing of the plane (x − o)·n = 0 nearest s_hint.
 * 0, -EDOM, -ERANGE (the seam does not cross it near s_hint). */
int wt_wp_seam_plane(const wt_wp *wp, const double o[3], const double n[3], double s_hint, wt_wp_seam_pt *out);

#ifdef __cplusplus
}
#endif
#endif
