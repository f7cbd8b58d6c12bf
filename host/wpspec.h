/*
 * wpspec.h — the ACTUAL workpiece as text: how the real part differs from the
 * programmed seam (`--workpiece`, and `workpiece …` lines in a seam file), and
 * the joint geometry of a seam (`joint=`, `joint_angle=`, `gap=`,
 * `thickness=` in the seam spec). docs/seam-tracking.md §1 has the model.
 *
 * Host only (stdio). Plain data for the simulator's workpiece model
 * (sim/wt_workpiece.h), which builds the surfaces from it.
 *
 * ---------------------------------------------------------------- workpiece
 *     offset=dx,dy,dz      rigid fit-up translation, world, m             (0)
 *     rot=rx,ry,rz         rigid fit-up rotation, a rotation vector in
 *                          DEGREES, world axes, about the nominal seam's
 *                          start point (applied before offset)            (0)
 *     bow=A                vertical circular bow: the seam's points move
 *                          along ns by a circular arc of sagitta A over
 *                          the seam's length (0 at both ends), m          (0)
 *     bow_lat=A            the same along us (lateral)                    (0)
 *     wave=A,LAMBDA        lateral sine A·sin(2π s/LAMBDA), m, m          (0)
 *     wave_v=A,LAMBDA      vertical sine (along ns)                       (0)
 *     gap=G                root-gap change, linear from 0 at the start to
 *                          G at the end (butt and V-groove joints), m     (0)
 * All distortions vanish at s = 0, so the start point moves only with the
 * rigid fit-up. Bounds: |rot| <= 45°, |offset| <= 0.1 m (beyond that it is
 * not a fit-up error: place the seam instead), LAMBDA > 0; the bows must be
 * smaller than half the seam (checked when the model is built, where the
 * seam's length is known).
 *
 * ---------------------------------------------------------------- joints
 * In the seam's cross-section (y along us, z along ns, the seam at 0):
 *   fillet   base plate z = 0 (material below), a wall on the −us side at the
 *            included angle joint_angle (default 90°, 20…160°) to the base;
 *            the torch side (the open wedge) is +us, so a positive work angle
 *            leans the torch into it. Default for line, arc and helix.
 *   lap      lower plate z = 0, the upper plate (thickness=, 3 mm) on it on
 *            the −us side, its edge at y = 0: the seam is the corner between
 *            the lower plate and the edge.
 *   butt     square butt: two plates of thickness= (10 mm), tops at z = 0,
 *            edges at y = ±gap/2 (gap= 1 mm): the seam is the gap's centre
 *            on the top surface.
 *   vgroove  butt with a V groove: included angle joint_angle (60°, 10…150°),
 *            depth thickness= (10 mm) from the root to the top surface, root
 *            gap gap= (0): the seam is the root (the gap's centre at the
 *            bottom of the bevels).
 *   surfaces the seam's own implicit surfaces (saddle: the two pipes; curve:
 *            the plate and the tube wall; intersect: s1 and s2; passes: the
 *            one surface, no joint). The only joint of those kinds: a joint=
 *            key there is an error.
 *
 * Errors: -1 with one line naming the key, e.g. "workpiece: rot=0,0,90:
 * |rot| must be <= 45 degrees", "workpiece: unknown key 'bo' (known: …)";
 * for seam files "FILE:LINE: workpiece: …".
 */
#ifndef WT_HOST_WPSPEC_H
#define WT_HOST_WPSPEC_H

#include <stddef.h>
#include "wt_seam.h"
#include "wt_wpdef.h" /* the plain data: wt_joint_def, wt_wp_def (sim/) */

#ifdef __cplusplus
extern "C" {
#endif

/* The joint keys as given in a seam spec (presence flags + values). */
typedef struct {
    int kind_set, angle_set, gap_set, thickness_set;
    wt_joint_kind kind;
    double angle_rad, gap_m, thickness_m;
} wt_joint_given;

/* Parse a joint name; -1 if unknown. */
int wt_joint_kind_parse(const char *word, wt_joint_kind *k);

/* The joint of a seam of kind `seam` from the keys given (defaults above),
 * range-checked. -1 with the reason in why and the offending key in *key
 * ("joint", "joint_angle", "gap", "thickness"). */
int wt_joint_resolve(wt_seam_kind seam, const wt_joint_given *g, wt_joint_def *j, const char **key, char *why,
                     size_t whylen);

/* The nominal workpiece: no fit-up error, no distortion. */
void wt_wp_def_default(wt_wp_def *w);

/* 1 if w is the nominal part (every field 0). */
int wt_wp_def_is_nominal(const wt_wp_def *w);

/* Parse `key=value …` on top of *w. *seen (start at 0) carries the keys
 * already given across calls (several `workpiece` lines of one file), so a
 * key given twice is an error. where/line prefix messages (NULL/0: none). */
int wt_wpspec_parse(const char *text, const char *where, int line, wt_wp_def *w, unsigned *seen, char *err,
                    size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
