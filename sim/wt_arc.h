/*
 * wt_arc.h — the simulated welding process: a GMAW constant-voltage (CV)
 * power source and its arc, the plant through-arc seam tracking (TAST,
 * firmware/wt_tast.h) and touch sensing read. Issue 13 §1. Pure: the
 * caller gives the contact-tip-to-work distance (CTWD) each step — the
 * distance from the contact tip along the torch axis to the ACTUAL
 * workpiece surface (a ray cast on the simulator's part); nothing here
 * knows the robot or the part.
 *
 * ---------------------------------------------------------------- model
 * Static characteristic (the stick-out's self-regulation of a CV source):
 * at wire feed speed wfs the current at the set CTWD c0 is
 *     I0 = k_wfs · wfs                      (k_wfs A per m/s of wire),
 * and around it the current falls as the stick-out grows:
 *     I_s(c) = max(i_min_A, I0 + slope_A_m · (c − c0)),   slope < 0
 * (typically −5 … −10 A/mm: a longer stick-out heats the wire resistively,
 * it melts with less current). The dynamic is first order,
 *     τ dI/dt = I_s(c) − I,
 * integrated exactly for c constant over the step:
 *     I ← I + (I_s − I)(1 − e^(−dt/τ)).
 * The MEASURED current adds the short-circuit ripple as white noise,
 * σ = ripple_A, per sample (seeded: reproducible); the measured voltage is
 * the set voltage (CV) minus r_ohm·(I − I0) plus ripple_A·r_ohm noise.
 *
 * Arc states (mode WT_ARC_WELD):
 *   OFF → (weld commanded, c in (0, strike_max_m]) strike: the current
 *   rises after ignite_s; a strike with c outside that range, or one of the
 *   first fail_strikes strikes (fault injection), never ignites (current 0:
 *   the firmware's ignition detection must see it and retry);
 *   BURNING: as above; the arc is LOST (current → 0 at once) when c leaves
 *   (0, lose_m] (torch lifted off, or no surface below: c = NaN/Inf) or
 *   the weld is commanded off; a lost arc does not restrike until the weld
 *   is commanded off and on again (the controller's retry).
 * Search mode (WT_ARC_SEARCH, touch sensing): no arc; the wire is charged
 * at search_V and `touch` is 1 while the wire tip meets the surface:
 * c <= stickout_m (the wire's free length beyond the contact tip, = c0 by
 * default: the wire cut to the welding CTWD). On touch the measured voltage
 * collapses to 0 and a small sense current flows (touch_A).
 *
 * Units SI (wfs in m/s: 8 m/min = 0.1333 m/s). Cost: a few flops and one
 * normal deviate per step. Errors: wt_arc_check / wt_arc_init return -1
 * with a reason naming the field.
 */
#ifndef WT_SIM_ARC_H
#define WT_SIM_ARC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double wfs_m_s;        /* wire feed speed at the set point, (0, 0.5] (8 m/min = 0.1333) */
    double voltage_V;      /* CV set voltage, [10, 50] */
    double ctwd_m;         /* set contact-tip-to-work distance c0, [0.005, 0.04] */
    double k_wfs_A_s_m;    /* current per wire speed at c0, (0, 1e5] (1860: 1.2 mm steel, 248 A at 8 m/min) */
    double slope_A_m;      /* static dI/dCTWD, [-20000, -1000] (-7000 = -7 A/mm) */
    double tau_s;          /* first-order time constant, [0.001, 0.1] (0.015) */
    double ripple_A;       /* σ of the measured current's ripple, [0, 100] (15) */
    double r_ohm;          /* source slope for the measured voltage, [0, 0.1] (0.01) */
    double i_min_A;        /* the static current's floor while burning, [0, 100] (20) */
    double strike_max_m;   /* a strike ignites only with c in (0, strike_max_m] (2·c0) */
    double lose_m;         /* the burning arc is lost beyond this CTWD (3·c0) */
    double ignite_s;       /* strike to arc, [0, 1] (0.02) */
    double stickout_m;     /* wire beyond the contact tip in search mode (c0) */
    double search_V;       /* search (touch sensing) voltage, [5, 200] (48) */
    double touch_A;        /* sense current on touch (0.5) */
    uint32_t fail_strikes; /* the first N strikes do not ignite (fault injection; 0) */
    uint64_t seed;         /* ripple noise seed */
} wt_arc_cfg;

typedef enum { WT_ARC_OFF = 0, WT_ARC_WELD, WT_ARC_SEARCH } wt_arc_mode;

/* The power source's inputs each step (the HAL's process setpoints). */
typedef struct {
    wt_arc_mode mode;
    double wfs_m_s;        /* commanded wire feed (run-in, crater fill change it; 0: the wire
                              stopped, burnback); < 0: cfg's */
    double voltage_V;      /* commanded voltage; <= 0: cfg's */
} wt_arc_cmd;

/* What it measures (the HAL's process measurements). */
typedef struct {
    double current_A;      /* measured (with ripple), >= 0 */
    double voltage_V;      /* measured */
    double current_true_A; /* the model's current without ripple (truth, for tests and plots) */
    uint8_t burning;       /* the arc burns */
    uint8_t touch;         /* search mode: the wire touches the work */
    uint32_t strikes;      /* strikes so far */
} wt_arc_meas;

typedef struct {
    wt_arc_cfg cfg;
    double i_A;            /* the dynamic current */
    double t_strike_s;     /* time since the current strike began (-1: none) */
    uint8_t burning, striking, lost;
    uint32_t strikes;
    uint64_t rng;
} wt_arc;

/* Defaults for wfs (m/s), voltage (V) and CTWD (m), the values above. */
void wt_arc_cfg_default(wt_arc_cfg *c, double wfs_m_s, double voltage_V, double ctwd_m);
/* 0, or -1 with a one-line reason naming the field. */
int wt_arc_check(const wt_arc_cfg *c, char *why, size_t whylen);
int wt_arc_init(wt_arc *a, const wt_arc_cfg *c, char *why, size_t whylen);

/* The static characteristic I_s(c) at wire speed wfs (< 0: cfg's), A. */
double wt_arc_static_A(const wt_arc_cfg *c, double wfs_m_s, double ctwd_m);

/* Advance dt_s (> 0) with the CTWD c (m; NaN or Inf: no surface below the
 * torch) held over the step, commands cmd; out = the end-of-step
 * measurement. */
void wt_arc_step(wt_arc *a, double dt_s, double ctwd_m, const wt_arc_cmd *cmd, wt_arc_meas *out);

#ifdef __cplusplus
}
#endif
#endif
