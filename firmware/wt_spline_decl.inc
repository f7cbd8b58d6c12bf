/* wt_spline_decl.inc — declarations of wt_spline.h, written once with WT_SD_R
 * and WT_SD_N(name); included twice by wt_spline.h. Units: m, rad. */

/* One quintic span (see wt_spline.h). */
typedef struct {
    WT_SD_R c[6][3];       /* p(ξ) = Σ c[k] ξ^k, workpiece frame, m */
    WT_SD_R ang[6][2];     /* taught (work, travel) angle offsets, rad, Σ ang[k] ξ^k */
    WT_SD_R s0_m;          /* arc length at ξ = 0 from the seam start */
    WT_SD_R len_m;         /* GL5 arc length of the span, > 0 */
} WT_SD_N(wt_spline_span);

/* The curve at one arc length: p and d^k p/ds^k (|d1| = 1), the taught
 * angles and their s-derivatives (rad, rad/m, rad/m²). */
typedef struct {
    WT_SD_R p[3], d1[3], d2[3], d3[3], d4[3];
    WT_SD_R ang[2], dang[2], ddang[2];
    uint32_t span;         /* index into the table */
} WT_SD_N(wt_spline_jet);

/* Validate spans[0 … n−1] (finite, positive lengths, contiguous in s within
 * 1e-4 of a span's length and in space within 64 ulp of the coordinates).
 * O(n). *end_s = s0 + len of the last span. */
wt_status WT_SD_N(wt_spline_check)(const WT_SD_N(wt_spline_span) *spans, uint32_t n, WT_SD_R *end_s);

/* GL5 arc length of one span over [0, xi] (xi in [0, 1]). O(1). */
WT_SD_R WT_SD_N(wt_spline_arc)(const WT_SD_N(wt_spline_span) *sp, WT_SD_R xi);

/* The jets at arc length s, searching spans[0 … n−1] (s is clamped into the
 * table's range after the WT_E_RANGE check). */
wt_status WT_SD_N(wt_spline_eval)(const WT_SD_N(wt_spline_span) *spans, uint32_t n, WT_SD_R s,
                                  WT_SD_N(wt_spline_jet) *out);

/* Unit-vector jet: n = g/|g| and its first two derivatives from g, g', g''
 * (derivatives by the same parameter). WT_E_SINGULAR if |g| = 0. O(1). */
wt_status WT_SD_N(wt_unit_jet)(const WT_SD_R g[3], const WT_SD_R g1[3], const WT_SD_R g2[3], WT_SD_R n[3],
                               WT_SD_R n1[3], WT_SD_R n2[3]);
