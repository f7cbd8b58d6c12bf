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

/* A stretch where the time law is slowed (time-scaling, wt_travel.h): the
 * rate r(t) = dτ/dt of the plan's clock falls smoothly from 1 to `rate` over
 * ramp_s from t0_s, holds for hold_s, rises back to 1 over ramp_s. Times in
 * real time since the plan's start. */
typedef struct {
    WT_SD_R t0_s;      /* >= 0 */
    WT_SD_R ramp_s;    /* > 0 */
    WT_SD_R hold_s;    /* >= 0 */
    WT_SD_R rate;      /* (0, 1] */
} WT_SD_N(wt_travel_window);

typedef struct {
    uint32_t n;        /* 0..WT_TRAVEL_MAX_WIN windows, in time order, not overlapping */
    WT_SD_N(wt_travel_window) w[WT_TRAVEL_MAX_WIN];
} WT_SD_N(wt_travel_scale);

typedef struct {
    WT_SD_N(wt_travel_limits) lim;
    uint32_t nseg;
    WT_SD_N(wt_scurve) seg[WT_TRAVEL_MAX_SEG];
    WT_SD_R length_m, total_s; /* total_s includes the time the scaling adds */
    WT_SD_N(wt_travel_scale) scale; /* none after wt_travel_plan; wt_travel_set_scale */
    WT_SD_R plan_total_s;      /* the unscaled plan's duration */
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

/* Time-scale a plan (sc NULL or n = 0: none). Windows must be in order,
 * t0 + 2·ramp + hold <= the next t0, and start before the plan's end.
 * total_s grows by Σ (1 − rate)(ramp + hold). WT_E_ARG, WT_E_NONFINITE. */
wt_status WT_SD_N(wt_travel_set_scale)(WT_SD_N(wt_travel) *tr, const WT_SD_N(wt_travel_scale) *sc);

/* The plan's own clock τ at real time t, and the rate r = dτ/dt with its
 * first two derivatives (1, 0, 0 outside the windows). O(windows). */
void WT_SD_N(wt_travel_scale_at)(const WT_SD_N(wt_travel_scale) *sc, WT_SD_R t_s, WT_SD_R *tau_s, WT_SD_R r[3]);

/* Plan the stop from (s0, v0 >= 0, a0) at time t0. WT_E_ARG for v0 < 0. */
wt_status WT_SD_N(wt_travel_stop_plan)(WT_SD_N(wt_stop) *stp, const WT_SD_N(wt_travel_limits) *lim, WT_SD_R t0_s,
                                       WT_SD_R s0_m, WT_SD_R v0_m_s, WT_SD_R a0_m_s2);
wt_status WT_SD_N(wt_travel_stop_eval)(const WT_SD_N(wt_stop) *stp, WT_SD_R t_s, WT_SD_N(wt_travel_state) *out);
