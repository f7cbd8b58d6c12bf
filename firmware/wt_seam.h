/*
 * wt_seam.h — welding seams: the path the torch must follow, evaluated by arc
 * length s, with its moving frame and their derivatives.
 *
 * One interface for every kind of seam. A seam is defined in its WORKPIECE
 * frame and placed in the world by a rigid transform (`place`, world <-
 * workpiece). wt_seam_eval_*() gives, at arc length s (m):
 *
 *   p                position (world, m)
 *   t, n, b          the trihedral e_T, e_N, e_B (unit, orthonormal, t × n = b)
 *   kappa, tau       curvature and torsion (1/m), and their s-derivatives
 *   ns, us           the torch reference frame: ns the surface normal the work
 *                    angle is measured from (unit, ⊥ t, pointing out of the
 *                    material toward the torch), us = ns × t (lateral, "left")
 *   dW, ddW          the angular velocity of the frame W = [t us ns] per unit
 *                    s (rad/m) and its s-derivative (rad/m²)
 *   corner           angle between the two surface normals of a two-surface
 *                    seam (saddle, intersection, planar curve on a plate) and
 *                    its s-derivatives; the bisecting work angle is corner/2.
 *
 * wt_seam_motion_*() turns a point and (ṡ, s̈) into what the control law
 * consumes: ẋ* = ṡ e_T, ẍ* = s̈ e_T + ṡ² κ e_N, the trihedral's angular
 * velocity ω = ṡ(τ e_T + κ e_B) (the Darboux vector; ERRATA §4.2 convention
 * de_T/ds = κe_N, de_N/ds = −κe_T + τe_B, de_B/ds = −τe_N) and its angular
 * acceleration ω̇ = s̈(τ e_T + κ e_B) + ṡ²(τ' e_T + κ' e_B).
 *
 * ------------------------------------------------------------------ kinds
 * LINE      A → B. Frame: e_B = the reference normal `normal` (projected ⊥ the
 *           line; default the workpiece z, or x for a line along z), e_N = e_B × e_T,
 *           κ = τ = 0. ns = e_B.
 * ARC       centre, normal (axis), radius, start angle, sweep (signed: > 0 is
 *           counter-clockwise about `normal`), or through three points P1 P2
 *           P3. Start angle is measured from `ref` (default: workpiece x
 *           projected into the plane, or y if normal ∥ x). Frame: e_B = normal,
 *           e_N = e_B × e_T, κ = ±1/R signed (+ for sweep > 0), τ = 0. ns = e_B.
 * HELIX     ERRATA §4.2: p(φ) = (R cos φ, bφ/2π, h·R sin φ) − l in the
 *           workpiece frame (axis = workpiece y), h = +1 (`right_handed` = 0,
 *           the paper's form) or −1. φ = φ0 + s/w, w = sqrt(R² + c²),
 *           c = b/2π, so at travel speed v φ̇ = v/w = 2πv/sqrt(4π²R² + b²).
 *           κ = R/(R²+c²), τ = −h·c/(R²+c²): the paper's form (h = +1) winds
 *           LEFT-handed about +y for b > 0, so its torsion is negative in a
 *           right-handed frame; |τ| = c/(R²+c²) as in ERRATA. e_N points at the
 *           axis. ns = −e_N (the pipe's outward normal). Length: turns·2πw,
 *           or length_m.
 * CURVE     implicit planar curve f(x, y) = 0 in the workpiece x–y plane
 *           (ERRATA §4.4–4.5): ELLIPSE (a circle when a = b), SUPERELLIPSE
 *           |X/a|^n + |Y/b|^n = 1 (n ≥ 4: a rounded rectangular tube), or a
 *           CALLBACK returning f, ∇f, Hess f (its z entries must be 0). Traced
 *           as the intersection of the plate z = 0 (surface 1, ns = +z) with
 *           the curve extruded along z (surface 2, the tube wall). The start
 *           point is projected onto the curve; dir = +1 runs counter-
 *           clockwise around the region f < 0 seen from +z; closure detected.
 *           Frame: e_B = +z, e_N = e_B × e_T, κ signed.
 * ISECT     intersection of two implicit surfaces φ1 = φ2 = 0 (ERRATA §4.4):
 *           PLANE, SPHERE, CYLINDER, CONE (any axis), ELLIPSE/SUPERELLIPSE
 *           (extruded along workpiece z) or CALLBACK. Tangent ∝ ∇φ2 × ∇φ1
 *           (dir = +1: surface 2's outward side is on the left, +us),
 *           Newton corrector onto both; ẋ*, ẍ* from eq. 25. Open (length_m > 0)
 *           or closed (length_m = 0: must close). ns = ∇φ1/|∇φ1|. If one
 *           surface is a plane the curve is planar: e_B = that plane's normal
 *           (surface 2's if both are), e_N = e_B × e_T, κ signed; otherwise
 *           Frenet (κ ≥ 0) with the fallback below.
 * SADDLE    main pipe radius R along workpiece x through the origin, branch
 *           pipe radius r < R with axis (cos β, 0, sin β) through (0, e, 0)
 *           (β = `angle`, e = `offset`, |e| + r < R): the outer weld (z > 0)
 *           traced as ISECT(main, branch). ns = main-pipe outward normal,
 *           corner = angle between the pipe normals (the torch bisects the
 *           fillet at work angle corner/2). Closed.
 * PASSES    a surface (PLANE, CYLINDER, SPHERE, CALLBACK …) cut by the planes
 *           normal·x = first + k·spacing (k = 0 … count−1) into passes that run
 *           between the bounds travel·x = from and travel·x = to, in
 *           serpentine order (even passes from → to, odd to → from), joined by
 *           linking moves ON the surface along the bound plane. Segments:
 *           pass 0, link 0, pass 1, … (links flagged). The seam has corners at
 *           the segment ends: the time law (wt_travel.h) stops there.
 *           ns = the surface's outward normal, e_B = the cutting plane's normal.
 * POINTS    a curve fitted to points (taught, or sampled from CAD): a table of
 *           quintic spline spans by arc length (wt_spline.h; the host fits it,
 *           host/seam_points.h), C⁴ inside a piece, pieces joined at corners
 *           where the time law stops (corner=split). ns = `normal` projected
 *           ⊥ t (default: the plane's normal for a planar curve, else z), or
 *           −e_N (`outward`, a pipe-like curve). Planar curves: signed-
 *           curvature frame; others Frenet (fallback below). Taught torch
 *           angles (work, travel offsets, and their s-derivatives) in the
 *           point's taught_rad fields; wt_torch adds them. Eval: O(log₂
 *           spans) + ≤ WT_SPLINE_NEWTON_MAX arc-length steps.
 *
 * Frenet fallback: where κ < WT_EPS·1000 on a non-planar curve the principal
 * normal is taken from the fixed reference us (so e_N = us, e_B = ns), τ = 0:
 * defined, never NaN. Planar kinds never need it: their frame is the signed-
 * curvature frame, continuous through inflections and straight stretches.
 *
 * -------------------------------------------------------- traced curves
 * CURVE, ISECT, SADDLE and PASSES are traced ONCE, at wt_seam_init, into a
 * caller-provided table of nodes spaced exactly `step_m` apart in arc length
 * (the last node of a segment closes it). Marching: predictor = classical RK4
 * on the unit tangent field t(x) = dir·(ĝ2 × ĝ1)/|ĝ2 × ĝ1| (ĝi = ∇φi/|∇φi|),
 * 4 sub-steps per node (arc-length error (κh/4)⁴/120 per unit length),
 * corrector = Newton onto both surfaces (minimum-norm step, ≤
 * WT_SEAM_NEWTON_MAX iterations). RK4 moves along the field by arc length, so
 * node i sits at s = i·h and lookup is O(1): i = floor(s/h).
 * wt_seam_eval_* predicts with one RK4 step from the NEARER node (forward from
 * i or backward from i+1, |step| <= h/2: exact at every node), then corrects
 * and evaluates the jets analytically at the corrected point, in one pass:
 *   x'   = t
 *   x''  : [ĝ1; ĝ2; t]·x''  = (−tᵀH1t, −tᵀH2t, 0)                       (eq. 25)
 *   x''' : ∇φi·x''' = −3tᵀHi x'' − Ti[t,t,t],  t·x''' = −|x''|²
 *   x'''': ∇φi·x''''= −4tᵀHi x''' − 3x''ᵀHi x'' − 6Ti[t,t,x''] − Qi[t⁴],
 *          t·x'''' = −3 x''·x'''
 * (rows normalised; T, Q third/fourth derivatives of φi: zero for the
 * quadrics, analytic for the superellipse, central differences of the
 * callback's Hessian along t for callbacks). Chosen over incremental marching
 * because it gives random access (the stop planner, the CLI and tests evaluate
 * anywhere), no drift, and a per-call cost independent of history.
 *
 * Why not march per cycle: a cycle-by-cycle march would need no table but
 * would accumulate arc-length drift and could not be evaluated backwards.
 *
 * ------------------------------------------------------------ costs (M4F)
 * wt_seam_init: analytic kinds O(1); traced kinds O(N) corrector steps for N
 * nodes (run before motion, never in the cycle), plus ≤ 60 Levenberg–Marquardt
 * iterations to project the start point and ≤ 12 secant steps per segment end.
 * wt_seam_eval: analytic kinds O(1), ≈ 150 flops and 2 sin/cos; traced kinds:
 * O(log₂ segments) lookup + one RK4 step (4 tangent-field evaluations) +
 * corrector and jets in one pass (two surface evaluations with Hessians,
 * usually no Newton step, at most WT_SEAM_NEWTON_MAX) + one 3×3 inverse for
 * the three jet solves. CALLBACK surfaces are called 12 times (RK4 8, jets 2,
 * Hessian differences 2); SUPERELLIPSE adds powf calls. Measured on the
 * Cortex-M4F instruction set (make bench, QEMU -icount): line 0.9k, arc/helix
 * 1.1k, circle 4.2k, saddle 4.1k, passes 3.6k, superellipse 7.1k instructions
 * per call; a whole cycle on the saddle (travel + eval + weave + torch) 6.2k
 * — about 50 µs at 168 MHz (cycles ≈ 1.2–1.6 × instructions).
 * No loop in eval runs longer than a compile-time constant.
 *
 * ------------------------------------------------------------------ errors
 * wt_seam_init: WT_E_ARG (NULL, R ≤ 0, zero-length line, zero normal, sweep 0,
 * r ≥ R, n < 4, step too coarse for the curvature: κ·step > 0.25, …),
 * WT_E_NONFINITE (NaN/Inf in the definition), WT_E_NO_INTERSECTION (the start
 * point cannot be projected: the surfaces do not meet near it),
 * WT_E_SINGULAR (surfaces tangent, or a zero gradient, at a traced point),
 * WT_E_NOT_CONVERGED (a corrector step failed), WT_E_CAPACITY (the table is
 * too small), WT_E_MAXITER (a closed curve did not close, or a pass did not
 * reach its bound, within the table; a closed curve must also be longer than
 * 8·step, since closure is detected after leaving the start by 4·step). The
 * seam is unusable after an error.
 * wt_seam_eval: WT_E_ARG (NULL or not initialised), WT_E_NONFINITE (s NaN),
 * WT_E_RANGE (s outside [0, length] on an open seam, more than 1e-6·length
 * away; closed seams wrap s modulo the length), WT_E_NOT_CONVERGED / SINGULAR
 * (only if the table was built for other surfaces). Outputs are written only
 * on WT_OK. Never NaN.
 *
 * Memory: wt_seam_* is a few kB (WT_SEAM_MAX_SEG segments); the node table is
 * the caller's: 12 bytes per node in f32 (e.g. a 0.35 m saddle at 2 mm: 176
 * nodes, 2.1 kB). Pointers inside: the table and callback contexts; a seam may
 * be copied only together with its table.
 *
 * _f32 is the firmware path; _f64 the same template in double for host
 * references (the CLI, tests). Type and function names end in _f32 / _f64;
 * the declarations are written once in wt_seam_decl.inc.
 */
#ifndef WT_SEAM_H
#define WT_SEAM_H

#include <stdint.h>
#include "wt_spline.h"
#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_SEAM_MAX_SEG 63         /* PASSES: count <= 32 → 32 passes + 31 links */
#define WT_SEAM_MAX_PASSES 32
#define WT_SEAM_NEWTON_MAX 4       /* corrector iterations per traced point */
#define WT_SEAM_DEFAULT_STEP_M 0.002 /* m, node spacing when def.step_m == 0 */

typedef enum {
    WT_SEAM_LINE = 0,
    WT_SEAM_ARC,
    WT_SEAM_HELIX,
    WT_SEAM_CURVE,
    WT_SEAM_ISECT,
    WT_SEAM_SADDLE,
    WT_SEAM_PASSES,
    WT_SEAM_POINTS,
    WT_SEAM_KIND_COUNT
} wt_seam_kind;

typedef enum {
    WT_SURF_PLANE = 0,    /* φ = d·(x − p)                 d: normal            */
    WT_SURF_SPHERE,       /* φ = (|x−p|² − R²)/2R          p: centre            */
    WT_SURF_CYLINDER,     /* φ = (|x−p|⊥² − R²)/2R         p on axis, d: axis   */
    WT_SURF_CONE,         /* φ = |x−p|² cos²α − ((x−p)·d)²  p: apex, d: axis, α half angle */
    WT_SURF_ELLIPSE,      /* φ = X²/a² + Y²/b² − 1 (extruded along z)           */
    WT_SURF_SUPERELLIPSE, /* φ = |X/a|^n + |Y/b|^n − 1, n in [4, 32] (extruded) */
    WT_SURF_CALLBACK,     /* φ, ∇φ, Hess φ from fn(ctx, x, …)                   */
    WT_SURF_KIND_COUNT
} wt_surface_kind;
/* (X, Y) = the in-plane coordinates of x − p rotated by −rot_rad about z.
 * Every built-in φ is negative inside (the material side) and positive outside,
 * so ∇φ is the outward normal; `flip` reverses that. */

/* Short lowercase names ("line", "saddle", …, "plane", …); "unknown" otherwise. */
const char *wt_seam_kind_str(wt_seam_kind k);
const char *wt_surface_kind_str(wt_surface_kind k);

/* ---- declarations in float (_f32) and double (_f64) ---- */
#define WT_SD_R float
#define WT_SD_N(n) n##_f32
#include "wt_seam_decl.inc"
#undef WT_SD_R
#undef WT_SD_N
#define WT_SD_R double
#define WT_SD_N(n) n##_f64
#include "wt_seam_decl.inc"
#undef WT_SD_R
#undef WT_SD_N

#ifdef __cplusplus
}
#endif
#endif
