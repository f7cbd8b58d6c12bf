/*
 * seamspec.h — seam and weave specifications as text (docs/seams.md, "Seam
 * specs and files"): `KIND key=value …`, vectors as comma lists, e.g.
 *     line A=0.3,0,0.2 B=0.4,0.1,0.2
 *     helix R=0.05 b=0.01 turns=2
 *     saddle R=0.1 r=0.05 angle=90
 * A seam FILE holds the same words over several lines with `#` comments.
 *
 * Host only (stdio, strtod). Produces the firmware definitions (wt_seam.h) in
 * double and float, the torch angles given in the spec (wt_torch.h), and
 * whether the spec placed the seam itself: a spec without placement keys
 * (origin=, rot=, frame=) is meant to be placed at the robot's work_origin —
 * wt_seamspec_place_default() does that.
 *
 * `points file=F.csv|F.dxf [fit_tol=M] [corner=split|blend:R] …` reads and fits
 * points (host/seam_points.h); a relative file= in a seam file is relative to
 * that file's folder. The spec then owns the table: wt_seamspec_free().
 *
 * Errors: -1 with one line in err naming the offending key, e.g.
 * "helix: R=-1: must be > 0", "saddle: unknown key 'Q' (known: …)", or for
 * files "FILE:LINE: …". Angles are in degrees for keys without a unit
 * suffix (angle=90) and in radians for the `_rad` forms (angle_rad=pi/2).
 */
#ifndef WT_HOST_SEAMSPEC_H
#define WT_HOST_SEAMSPEC_H

#include <stddef.h>
#include "wt_seam.h"
#include "wt_torch.h"
#include "wt_weave.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    wt_seam_def_f64 def;         /* the seam in double (host reference) */
    wt_seam_def_f32 def32;       /* the same seam for the firmware (float) */
    wt_torch_cfg_f64 torch;      /* work_angle=, travel_angle=, bisect= (defaults per kind) */
    wt_torch_cfg_f32 torch32;
    int has_placement;           /* the spec contained origin=, rot= or frame=world */
    char kind[16];               /* the KIND word as written */
    struct wt_points_fit *points; /* `points`: the fitted table (owned; host/seam_points.h), else NULL */
} wt_seamspec;

/* Release what a `points` spec holds (the fitted table); the seams built from
 * it are unusable afterwards. Safe on any parsed or zeroed spec. */
void wt_seamspec_free(wt_seamspec *sp);

/* Parse a spec. `where` prefixes messages (a file name, or NULL). */
int wt_seamspec_parse(const char *text, const char *where, wt_seamspec *out, char *err, size_t errlen);

/* Read and parse a seam file ("FILE: cannot open: …" if unreadable). */
int wt_seamspec_load(const char *path, wt_seamspec *out, char *err, size_t errlen);

/* A seam file's text (NUL-terminated, at most 64 KiB - 1; free() it), or
 * NULL with the reason in err: what wt_seamspec_load parses. */
char *wt_seamspec_read(const char *path, char *err, size_t errlen);

/* If the spec had no placement keys, place it at work_origin (world <- work,
 * e.g. wt_robot.work_origin); otherwise leave it. Updates both precisions. */
void wt_seamspec_place_default(wt_seamspec *sp, const float work_origin[16]);

/* Initialise the double seam from the spec; on failure a message naming the
 * status and the likely keys. table/cap as for wt_seam_init_f64. */
int wt_seamspec_init_f64(const wt_seamspec *sp, wt_seam_f64 *sm, wt_seam_node_f64 *table, unsigned cap, char *err,
                         size_t errlen);
int wt_seamspec_init_f32(const wt_seamspec *sp, wt_seam_f32 *sm, wt_seam_node_f32 *table, unsigned cap, char *err,
                         size_t errlen);

/* Weave spec: `SHAPE key=value …`, SHAPE in none|zigzag|sine|circle|trapezoid,
 * keys amp= | width= (2·amp), freq= | length=, height=, bias=, dwell=
 * (all three), dwell_left=, dwell_centre=, dwell_right=, round=, ramp=.
 * The default ramp is one weave period of travel at speed_m_s. */
int wt_weavespec_parse(const char *text, double speed_m_s, wt_weave_cfg_f64 *w, wt_weave_cfg_f32 *w32, char *err,
                       size_t errlen);

/* The double definition converted to float (no callbacks: -1 if it has one). */
int wt_seam_def_to_f32(const wt_seam_def_f64 *d, wt_seam_def_f32 *f);

#ifdef __cplusplus
}
#endif
#endif
