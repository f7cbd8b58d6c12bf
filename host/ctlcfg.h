/*
 * ctlcfg.h — the controller's configuration from the command line's
 * options, built in one place for every way the controller runs: in process
 * (`weldtrack run`), as a process (`weldtrack ctrl`), and for the check
 * `weldtrack run` makes before it starts anything.
 */
#ifndef WT_HOST_CTLCFG_H
#define WT_HOST_CTLCFG_H

#include "wt_ctl.h"

typedef struct {
    double rate_hz;          /* control rate, Hz (> 0) */
    int model_ee;            /* torch mass in the controller's model */
    double heartbeat_s;      /* supervisor heartbeat watchdog, s; 0 off */
    double abort_err_m;      /* 0: the default */
    double start_tol_m;      /* 0: the default */
    double start_tol_rad;    /* 0: the default */
    long deadline_n;         /* overruns in a row that latch FAULT; 0: the default */
    double dob_per_s;        /* the law's disturbance observer ω_d, 1/s; 0: the default; < 0: off
                                (the paper's computed torque alone) */
} wt_ctlcfg_args;

/* wt_ctl_default_cfg, then the options: period 1/rate, deadline one period. */
void wt_ctlcfg_build(const wt_ctlcfg_args *a, wt_ctl_cfg *cfg);

#endif
