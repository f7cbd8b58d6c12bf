/*
 * seam_points.h — seams from points: read taught or CAD points, fit the C⁴
 * quintic spline the `points` seam kind evaluates (firmware/wt_spline.h), and
 * report how well it fits (docs/seams.md, "Seams from points").
 *
 * Input: a CSV of positions (x, y, z, m, workpiece frame), optionally with
 * taught torch angles `work,travel` (degrees) or full tool orientations
 * `rx,ry,rz` (rotation vector, rad, world ← tool in the workpiece frame);
 * the first line names the columns, or the count says which (3, 5, 6). Or a
 * DXF file, converted by scripts/dxf_points.py (ezdxf in the project's .venv).
 *
 * Fit (per piece between split corners):
 *   - consecutive duplicate points (closer than 1e-9 m) are dropped and counted;
 *   - corners: an interior point where the chord direction turns by more than
 *     corner_angle is a corner; corner=split makes it a piece boundary (the
 *     time law stops there), corner=blend:R replaces the polyline within
 *     R·tan(θ/2) of it by the circular arc of radius R tangent to both sides;
 *     a corner without a corner= choice is an error naming the row;
 *   - planar: points within fit_tol/2 of their least-squares plane are
 *     projected onto it, and the seam uses the plane's signed-curvature frame;
 *   - least squares quintic B-spline (clamped, ends interpolated exactly),
 *     chord-length parameters corrected by projecting each point onto the
 *     curve (2 rounds), a small second-difference penalty on the control
 *     points (so sparse data still gives a unique, smooth curve), knots
 *     inserted in the spans holding points farther than fit_tol until every
 *     point is within fit_tol (and every taught angle within angle_tol) —
 *     or the fit is refused, naming the worst row and its deviation;
 *   - converted to spans by arc length (each knot span split until one GL5
 *     panel agrees with two to 1e-10 relative).
 * The deviation reported is the distance of each given point from the
 * fitted curve (after the projection; blended corners report their cut
 * separately: R/cos(θ/2) − R).
 *
 * Host only (malloc, stdio). Errors: -1 and one line in err
 * ("FILE:ROW: …" for the input, "points: fit …" for the fit).
 */
#ifndef WT_HOST_SEAM_POINTS_H
#define WT_HOST_SEAM_POINTS_H

#include <stddef.h>
#include "wt_seam.h"
#include "wt_torch.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { WT_CORNER_NONE = 0, WT_CORNER_SPLIT, WT_CORNER_BLEND } wt_corner_mode;

typedef struct {
    double fit_tol_m;        /* > 0: bound on every point's deviation (default 1e-4) */
    double angle_tol_rad;    /* > 0: bound on the taught angles' deviation (default 1°) */
    wt_corner_mode corner;
    double blend_radius_m;   /* corner=blend:R */
    double corner_angle_rad; /* turn that makes a corner (default 30°) */
    int outward;             /* ns = −e_N instead of the reference normal */
    int has_normal;          /* normal given (else: the plane's normal if planar, else z) */
    double normal[3];
    const char *entity;      /* DXF: entity or layer to convert (NULL: all) */
} wt_points_opts;

typedef struct {
    int row;                 /* CSV row (1-based line) of the corner point */
    double angle_rad;        /* turn of the chord direction there */
    double cut_m;            /* blend: distance of the arc from the corner; 0 for split */
} wt_points_corner;

#define WT_POINTS_MAX_CORNERS 62

typedef struct wt_points_fit {
    /* the table, both precisions, and the definition fields */
    wt_spline_span_f64 *spans64;
    wt_spline_span_f32 *spans32;
    unsigned nspans;
    unsigned nseg;
    unsigned seg_span0[WT_SEAM_MAX_SEG];
    int planar;
    double plane_n[3];
    int outward;
    double normal[3];
    int has_angles;          /* work/travel or rx/ry/rz columns */
    /* the report */
    char source[512];        /* the file read (after path resolution) */
    int n_rows, n_used, n_dup; /* rows read, points fitted (blend arcs included), duplicates dropped */
    int n_corners;
    wt_points_corner corners[WT_POINTS_MAX_CORNERS];
    double dev_max_m, dev_rms_m; /* point-to-curve deviation of the given points */
    int dev_max_row;
    double ang_dev_max_rad;  /* taught angles (0 without) */
    double plane_dev_m;      /* planar: largest projection onto the plane */
    double blend_cut_max_m;
    double length_m;
    int knots_inserted;
} wt_points_fit;

void wt_points_opts_default(wt_points_opts *o);

/* Read `path` (CSV, or DXF by its .dxf suffix) and fit. */
int wt_points_build(const char *path, const wt_points_opts *o, wt_points_fit **out, char *err, size_t errlen);

/* Fit given arrays (row numbers for messages may be NULL: 1-based index).
 * ang: NULL, or n × 2 (work, travel offsets, rad); rotv: NULL, or n × 3
 * rotation vectors. */
int wt_points_fit_arrays(const double (*P)[3], const double (*ang)[2], const double (*rotv)[3], const int *rows,
                         int n, const wt_points_opts *o, const char *where, wt_points_fit **out, char *err,
                         size_t errlen);

/* Fill the seam definitions from a fit (spans pointers into the fit). */
void wt_points_def(const wt_points_fit *f, wt_seam_def_f64 *d, wt_seam_def_f32 *d32);

/* One line: "points: N rows, S spans, deviation max … mm (row R) rms … mm, …". */
void wt_points_describe(const wt_points_fit *f, char *buf, size_t len);

void wt_points_free(wt_points_fit *f);

/* The CSV the DXF converter prints for `path` (scripts/dxf_points.py, ezdxf
 * in the project's Python): entity NULL = every entity, step NULL = 1 mm.
 * malloc'd text, or NULL with the converter's message in err. */
char *wt_points_dxf_csv(const char *path, const char *entity, const char *step, char *err, size_t errlen);

/* A 6-axis job on a seam whose pieces meet at corners (corner=split, or
 * PASSES): the torch pose at each piece end and the next piece's start must
 * agree within 1° — the controller stops there but does not turn the torch in
 * place. -1 naming the first corner (s, position, the turn) otherwise. */
int wt_seam_check_stops(const wt_seam_f32 *sm, const wt_torch_cfg_f32 *torch, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
