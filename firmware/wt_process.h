/*
 * wt_process.h — the welding process as the controller runs it: the job's
 * process section (wt_job_process: what `--process` / `--tast` set) and
 * one step per control cycle that sequences the arc (wt_arcseq.h), runs
 * through-arc tracking during the weld (wt_tast.h) and its correction path
 * (wt_tast_corr.h, the ARC-ADAPTER until laser's wt_corr), and gives the
 * HAL's process setpoints (hal.h hal_process_cmd). Issue 13 §2/§4. Pure:
 * the controller passes the HAL's measurement, the weave offset its
 * reference used this cycle and the arc length; it holds the torch while
 * out.travel is 0 and adds out.corr_m along (us, ns) to its target.
 *
 * Typical use in the controller's phases:
 *   ARC_START (torch settled at the start):  wt_proc_strike once, then
 *             wt_proc_step every cycle until out.travel (ignited) → WELD;
 *             out.fault (ignition failed) → abort with that reason.
 *   WELD:     wt_proc_step every cycle; out.fault (arc lost) → abort.
 *   ARC_END:  wt_proc_end once, wt_proc_step until out.step == DONE.
 *   a stop or fault of the controller: wt_proc_abort (arc off at once).
 * Without a process section (arc = 0) the step only mirrors the bare arc
 * bit: out.cmd.mode = WELD while the caller's arc_on says so.
 *
 * O(1) per cycle, no heap; sizeof(wt_proc) ≈ 1 KiB.
 */
#ifndef WT_PROCESS_H
#define WT_PROCESS_H

#include <stdint.h>

#include "hal.h"
#include "wt_arcseq.h"
#include "wt_tast.h"
#include "wt_tast_corr.h"
#include "wt_weave.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The job's welding-process section (to be appended to wt_job). */
typedef struct {
    uint8_t arc;              /* 1: the arc is sequenced (strike, crater, burnback); 0: the bare arc bit */
    wt_arcseq_cfg seq;
    uint8_t tast;             /* 1: through-arc tracking during the weld (the job must weave) */
    wt_tast_cfg tast_cfg;
    wt_tast_corr_cfg corr;
} wt_job_process;

typedef struct {
    hal_process_cmd cmd;      /* the setpoints for the HAL (seq = the step count) */
    wt_arcseq_step_id step;
    uint8_t travel;           /* the torch may travel (the arc burns in the weld) */
    uint8_t fault;            /* wt_arcseq_why != OK: ignition failed / arc lost */
    wt_arcseq_why why;
    float corr_m[2];          /* the seam correction to apply, (us, ns) */
    float corr_v_m_s[2];      /* its rate */
    uint8_t corr_lost;        /* the correction reached max_corr: the seam is lost */
    uint8_t cycle_done;       /* a weave cycle's measurement arrived this step */
} wt_proc_out;

typedef struct {
    wt_job_process cfg;
    wt_arcseq seq;
    wt_tast tast;
    wt_tast_corr corr;
    wt_tast_meas last;        /* the last weave cycle's measurement */
    uint32_t steps;
    float current_sum2;       /* the mean of I² while welding (current_rms_A) */
    uint32_t current_n;
} wt_proc;

/* Defaults: arc sequenced for wfs / voltage, TAST off (its cfg left for
 * the caller: wt_tast_cfg_default needs the joint and the weave). */
void wt_job_process_default(wt_job_process *c, float wfs_m_s, float voltage_V);
/* WT_OK, or the first sub-configuration's error (WT_E_ARG, WT_E_NONFINITE). */
wt_status wt_proc_start(wt_proc *p, const wt_job_process *cfg);
/* ARC_START: strike (WT_E_STATE unless idle). */
wt_status wt_proc_strike(wt_proc *p);
/* ARC_END: crater fill and burnback (WT_E_STATE unless welding). */
wt_status wt_proc_end(wt_proc *p);
void wt_proc_abort(wt_proc *p);
/* One cycle: m the HAL's measurement this cycle (NULL: none new), w the
 * weave offset of this cycle's reference (NULL: no weave), s_m the torch's
 * arc length, arc_on the caller's arc bit (used when cfg.arc = 0). */
void wt_proc_step(wt_proc *p, float dt_s, const hal_process_meas *m, const wt_weave_offset_f32 *w, float s_m,
                  uint8_t arc_on, wt_proc_out *out);
/* RMS of the measured current while welding, A (0 before any sample). */
float wt_proc_current_rms(const wt_proc *p);

#ifdef __cplusplus
}
#endif
#endif
