/* wt_travel_decl.inc — declarations of wt_travel.h, written once with WT_SD_R
 * and WT_SD_N(name); included twice by wt_travel.h. Units: m, s. */

typedef struct {
    WT_SD_R v_m_s;    /* cruise travel speed, > 0 */
    WT_SD_R a_m_s2;   /* acceleration bound, > 0 */
    WT_SD_R j_m_s3;   /* jerk bound, > 0 */
} WT_SD_N(wt_travel_limits);

/* One rest-to-rest S-curve. */
typedef struct {
    WT_SD_R s0_m, length_m, t0_s;
    WT_SD_R tj_s, ta_s, tv_s;  /* jerk, constant-acceleration, cruise phase durations */
    WT_SD_R j_m_s3;            /* jerk of the jerk phases */
    WT_SD_R v_peak_m_s, a_peak_m_s2;
    WT_SD_R dur_s;             /* 4·tj + 2·ta + tv */
} WT_SD_N(wt_scurve);

/* The kinematic state at a time. */
typedef struct {
    WT_SD_R t_s, s_m, sd_m_s, sdd_m_s2, jerk_m_s3;
    uint32_t segment;
    uint8_t done;              /* t >= the end: at rest at the end */
} WT_SD_N(wt_travel_state);

typedef struct {
    WT_SD_N(wt_travel_limits) lim;
    uint32_t nseg;
    WT_SD_N(wt_scurve) seg[WT_TRAVEL_MAX_SEG];
    WT_SD_R length_m, total_s;
} WT_SD_N(wt_travel);

/* A planned stop: up to three constant-jerk phases from (t0, s0, v0, a0). */
typedef struct {
    WT_SD_R t0_s, s0_m, v0_m_s, a0_m_s2;
    WT_SD_R dur_s[3], jerk_m_s3[3];
    WT_SD_R duration_s, distance_m;
    WT_SD_R j_used_m_s3;       /* max |jerk| used (= the bound except in the case above) */
} WT_SD_N(wt_stop);

/* Plan one S-curve over [s0, s0 + length], starting at t0. */
wt_status WT_SD_N(wt_scurve_plan)(WT_SD_N(wt_scurve) *c, const WT_SD_N(wt_travel_limits) *lim, WT_SD_R s0_m,
                                  WT_SD_R length_m, WT_SD_R t0_s);
/* State at time t (absolute, same clock as t0). */
wt_status WT_SD_N(wt_scurve_eval)(const WT_SD_N(wt_scurve) *c, WT_SD_R t_s, WT_SD_N(wt_travel_state) *out);

/* Segments [bounds[k], bounds[k+1]] for k < n (n <= WT_TRAVEL_MAX_SEG,
 * bounds strictly increasing), starting at t = 0. */
wt_status WT_SD_N(wt_travel_plan)(WT_SD_N(wt_travel) *tr, const WT_SD_N(wt_travel_limits) *lim,
                                  const WT_SD_R *bounds_m, uint32_t n);
/* The same from a seam's segments; overlap_m >= 0 extends the last segment
 * (closed seams only, else WT_E_ARG when > 0). */
wt_status WT_SD_N(wt_travel_plan_seam)(WT_SD_N(wt_travel) *tr, const WT_SD_N(wt_travel_limits) *lim,
                                       const WT_SD_N(wt_seam) *sm, WT_SD_R overlap_m);
wt_status WT_SD_N(wt_travel_eval)(const WT_SD_N(wt_travel) *tr, WT_SD_R t_s, WT_SD_N(wt_travel_state) *out);

/* Plan the stop from (s0, v0 >= 0, a0) at time t0. WT_E_ARG for v0 < 0. */
wt_status WT_SD_N(wt_travel_stop_plan)(WT_SD_N(wt_stop) *stp, const WT_SD_N(wt_travel_limits) *lim, WT_SD_R t0_s,
                                       WT_SD_R s0_m, WT_SD_R v0_m_s, WT_SD_R a0_m_s2);
wt_status WT_SD_N(wt_travel_stop_eval)(const WT_SD_N(wt_stop) *stp, WT_SD_R t_s, WT_SD_N(wt_travel_state) *out);
