/* wt_weave_decl.inc — declarations of wt_weave.h (included twice). */

typedef struct {
    wt_weave_shape shape;
    WT_SD_R amplitude_m;    /* A: half the weave width, > 0 */
    WT_SD_R freq_hz;        /* time-based period 1/freq … */
    WT_SD_R length_m;       /* … or distance-based period (exactly one > 0) */
    WT_SD_R height_m;       /* lift along ns at the sides */
    WT_SD_R bias_m;         /* lateral shift of the centre (+ = left, +us) */
    WT_SD_R dwell_left, dwell_centre, dwell_right; /* s (freq) or m (length), >= 0 */
    WT_SD_R round;          /* ZIGZAG/TRAPEZOID velocity ramp, fraction of a move, (0, 0.5]; 0 = 0.2 */
    WT_SD_R ramp_m;         /* envelope fade length, >= 0 */
} WT_SD_N(wt_weave_cfg);

/* The offset in W = (along t, across us, up ns) and its time derivatives. */
typedef struct {
    WT_SD_R c[3], dc[3], ddc[3];
    WT_SD_R phase;          /* position in the period, [0, 1) */
    WT_SD_R envelope;       /* e(s) */
} WT_SD_N(wt_weave_offset);

/* Validate a configuration (shape NONE is always valid). */
wt_status WT_SD_N(wt_weave_check)(const WT_SD_N(wt_weave_cfg) *cfg);

/* The offset at time t_s (since the weave started) and arc length s_m with
 * ṡ, s̈; seam_length_m > 0 enables the fade-out before it. */
wt_status WT_SD_N(wt_weave_eval)(const WT_SD_N(wt_weave_cfg) *cfg, WT_SD_R t_s, WT_SD_R s_m, WT_SD_R sdot,
                                 WT_SD_R sddot, WT_SD_R seam_length_m, WT_SD_N(wt_weave_offset) *out);

/* World position, velocity, acceleration of the woven point (off may be NULL:
 * the seam point itself). */
wt_status WT_SD_N(wt_weave_apply)(const WT_SD_N(wt_seam_point) *pt, WT_SD_R sdot, WT_SD_R sddot,
                                  const WT_SD_N(wt_weave_offset) *off, WT_SD_R p[3], WT_SD_R v[3], WT_SD_R a[3]);
