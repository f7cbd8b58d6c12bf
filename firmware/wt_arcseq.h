/*
 * wt_arcseq.h — arc sequencing: strike with run-in parameters, ignition
 * detected from the measured current with retries, the weld with arc-loss
 * supervision, then crater fill, burnback, arc off. Issue 13 §4. Pure: a
 * step function over the HAL's process measurement (hal.h
 * hal_process_meas) that gives the process setpoints (hal_process_cmd
 * fields) and tells the controller whether the torch must hold still
 * (strike, crater, burnback) or may travel (weld).
 *
 * Steps (wt_arcseq_step_id), each with its own duration kept:
 *   IDLE      nothing; wt_arcseq_strike() starts the sequence.
 *   STRIKE    run-in wfs/voltage, arc commanded on; ignition = the current
 *             above ignite_A for ignite_confirm_s without a break. Not
 *             ignited within strike_timeout_s: arc off for retry_off_s
 *             (RETRY_OFF, the wire is cut/cleared on a real cell), then
 *             strike again; after `retries` retries: FAULT IGNITION_FAILED.
 *   WELD      weld wfs/voltage; the arc is LOST when the current stays below
 *             lost_A for lost_s: FAULT ARC_LOST (the controller stops the
 *             weld with that reason). wt_arcseq_end() goes on to:
 *   CRATER    crater_wfs/crater_voltage for crater_s (the torch holds still),
 *   BURNBACK  wire stopped, voltage kept for burnback_s (burns the wire back
 *             from the pool so it does not freeze in),
 *   DONE      arc off.
 *   FAULT     arc off; why says which.
 * wt_arcseq_abort() from any step: arc off at once (DONE if it was not a
 * fault: a quick stop or a fault of the controller).
 *
 * Units SI (wfs m/s). O(1) per step, no heap.
 */
#ifndef WT_ARCSEQ_H
#define WT_ARCSEQ_H

#include <stdint.h>

#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float runin_wfs_m_s, runin_voltage_V;    /* strike (run-in): slower wire, (0, 0.5], [10, 50] */
    float wfs_m_s, voltage_V;                /* the weld's */
    float crater_wfs_m_s, crater_voltage_V;  /* crater fill: reduced */
    float crater_s;                          /* [0, 10] (0.3) */
    float burnback_s;                        /* [0, 1] (0.05) */
    float ignite_A;                          /* ignition: current above, (0, 500] (30) */
    float ignite_confirm_s;                  /* for this long, [0, 0.5] (0.01) */
    float strike_timeout_s;                  /* (0, 5] (0.5) */
    float retry_off_s;                       /* [0, 5] (0.2) */
    uint8_t retries;                         /* strikes after the first, [0, 10] (2) */
    float lost_A;                            /* arc lost: current below, (0, 500] (10) */
    float lost_s;                            /* for this long, (0, 1] (0.05) */
} wt_arcseq_cfg;

typedef enum {
    WT_ARC_IDLE = 0,
    WT_ARC_STRIKE,
    WT_ARC_RETRY_OFF,
    WT_ARC_WELDING,
    WT_ARC_CRATER,
    WT_ARC_BURNBACK,
    WT_ARC_DONE,
    WT_ARC_FAULT,
    WT_ARC_STEP_COUNT
} wt_arcseq_step_id;

typedef enum { WT_ARCSEQ_OK = 0, WT_ARCSEQ_IGNITION_FAILED, WT_ARCSEQ_ARC_LOST } wt_arcseq_why;

/* "idle", "strike", "retry-off", "weld", "crater", "burnback", "done", "fault" */
const char *wt_arcseq_step_str(wt_arcseq_step_id s);

typedef struct {
    uint8_t mode;          /* hal_proc_mode: 0 off, 1 weld, 2 search (never here) */
    float wfs_m_s, voltage_V;
    uint8_t hold;          /* the torch must hold still (strike, retry, crater, burnback) */
    uint8_t travel;        /* the weld may travel (the arc burns, WELD) */
} wt_arcseq_out;

typedef struct {
    wt_arcseq_cfg cfg;
    wt_arcseq_step_id step;
    wt_arcseq_why why;
    float t_step_s;                     /* time in the current step */
    float t_above_s, t_below_s;         /* ignition confirmation / loss timers */
    uint8_t strikes;                    /* strikes so far */
    float dur_s[WT_ARC_STEP_COUNT];     /* total time spent in each step */
} wt_arcseq;

/* Defaults for a weld at wfs / voltage: run-in at 60 % wire, crater at 70 %
 * wire and 90 % voltage, the values above. */
void wt_arcseq_cfg_default(wt_arcseq_cfg *c, float wfs_m_s, float voltage_V);
/* WT_E_ARG (a field out of range), WT_E_NONFINITE. Leaves s IDLE. */
wt_status wt_arcseq_init(wt_arcseq *s, const wt_arcseq_cfg *c);
/* IDLE -> STRIKE (WT_E_STATE otherwise). */
wt_status wt_arcseq_strike(wt_arcseq *s);
/* WELD -> CRATER (WT_E_STATE otherwise). */
wt_status wt_arcseq_end(wt_arcseq *s);
/* Arc off now: DONE (a FAULT stays FAULT). */
void wt_arcseq_abort(wt_arcseq *s);
/* One control period: current_A measured this period (NaN: no sample,
 * counts as no current), out = the setpoints for the next. */
void wt_arcseq_step(wt_arcseq *s, float dt_s, float current_A, wt_arcseq_out *out);

#ifdef __cplusplus
}
#endif
#endif
