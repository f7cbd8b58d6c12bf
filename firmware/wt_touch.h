/*
 * wt_touch.h — touch sensing: find the actual part before the arc by
 * touching it with the wire at the search voltage (HAL_PROC_SEARCH, the
 * HAL's `touch` input). Issue 13 §3. Pure: a step function that gives the
 * torch point's setpoint each control period and reads the touch signal
 * and the measured torch point; the controller moves the torch there (the
 * TCP is the wire tip) and applies the found shift to the programmed seam.
 *
 * One to WT_TOUCH_MAX searches, in order. Search i: from start_i (the
 * torch is there when the module starts the search: the controller's
 * approach brings it), along the unit direction dir_i, accelerating at
 * accel to speed, until the touch input is 1 (the first sample) or the
 * travel exceeds expect_i + max_m (the nominal distance to the surface
 * plus the search range) — then the search FAILS (WT_TOUCH_FAILED, why
 * NOT_FOUND: refuse to weld; also TOUCH_AT_START if the wire touches
 * before moving). On touch the measured torch point is recorded (the
 * travel found_i = (p_meas − start_i)·dir_i, less speed·latency_s for the
 * touch input's delay), the torch decelerates at accel and retracts to
 * start_i at speed, moves straight to start_i+1 at move_speed (a
 * trapezoid at accel), and the next search begins.
 *
 * The shift: the surface hit by search i has the (unit) normal n_i
 * (default −dir_i); a part shifted by δ changes the travel by
 *     Δλ_i = found_i − expect_i = (n_i·δ)/(n_i·dir_i),
 * one row per search of N δ = Δλ. Three searches on independent surfaces
 * (the fillet-corner pattern: floor, wall, end plate) solve δ exactly; one
 * or two give the least-norm δ (the shift along the searched directions,
 * nothing along the others): δ = Nᵀ (N Nᵀ)⁻¹ Δλ.
 *
 * Accuracy: the touch is seen at the first sample after contact, so the
 * recorded point is at most speed·period past it (10 µm at 10 mm/s,
 * 1 kHz) plus the measurement's error. Cost O(1) per step, no heap.
 */
#ifndef WT_TOUCH_H
#define WT_TOUCH_H

#include <stdint.h>

#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_TOUCH_MAX 3

typedef struct {
    uint8_t n;                        /* searches, 1..WT_TOUCH_MAX */
    float start_m[WT_TOUCH_MAX][3];   /* search start points (world), nominal part */
    float dir[WT_TOUCH_MAX][3];       /* search directions (unit) */
    float normal[WT_TOUCH_MAX][3];    /* the surfaces' outward normals (zero: −dir) */
    float expect_m[WT_TOUCH_MAX];     /* nominal travel to the surface, [0, 0.1] */
    float max_m;                      /* search range beyond expect, (0, 0.05] (0.01) */
    float speed_m_s;                  /* (0, 0.1] (0.01) */
    float accel_m_s2;                 /* (0, 10] (0.5) */
    float move_speed_m_s;             /* between the searches' starts, (0, 0.5] (0.05) */
    float latency_s;                  /* the touch input's delay, [0, 0.05] (0) */
} wt_touch_cfg;

typedef enum {
    WT_TOUCH_SEARCH = 0,   /* moving along dir_i */
    WT_TOUCH_RETRACT,      /* back to start_i */
    WT_TOUCH_TRANSIT,      /* start_i to start_i+1, straight, at move_speed */
    WT_TOUCH_DONE,         /* every search touched: shift valid */
    WT_TOUCH_FAILED        /* why says which search and how */
} wt_touch_phase;

typedef enum { WT_TOUCH_OK = 0, WT_TOUCH_NOT_FOUND, WT_TOUCH_AT_START, WT_TOUCH_SINGULAR } wt_touch_why;

typedef struct {
    wt_touch_cfg cfg;
    float rows[WT_TOUCH_MAX][3];      /* n_i/(n_i·dir_i) */
    uint8_t i;                        /* current search */
    wt_touch_phase phase;
    wt_touch_why why;
    float lam, vel;                   /* travel along dir_i and its rate */
    float mu;                         /* TRANSIT: distance from start_i */
    float found_m[WT_TOUCH_MAX];      /* measured travels */
    float shift_m[3];                 /* the found shift (DONE) */
    uint32_t steps;
} wt_touch;

typedef struct {
    float p_m[3];                     /* the torch point's setpoint (world) */
    float v_m_s[3];                   /* its velocity */
    wt_touch_phase phase;
    uint8_t search;                   /* the current search's index */
} wt_touch_out;

/* Defaults: speed 10 mm/s, accel 0.5 m/s², range 10 mm, latency 0; the
 * caller sets n, start, dir, expect (normals zero). */
void wt_touch_cfg_default(wt_touch_cfg *c);
/* WT_E_ARG (out of range, a direction not unit, a surface parallel to its
 * search: |n̂·dir| < 0.2), WT_E_NONFINITE. */
wt_status wt_touch_start(wt_touch *t, const wt_touch_cfg *c);
/* One control period dt_s: touch (the HAL's input this period), p_meas the
 * measured torch point (world); out = the next setpoint. */
void wt_touch_step(wt_touch *t, float dt_s, uint8_t touch, const float p_meas_m[3], wt_touch_out *out);

#ifdef __cplusplus
}
#endif
#endif
