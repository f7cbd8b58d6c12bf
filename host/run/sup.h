/*
 * sup.h — the supervisor's context (sup.c): one run, everything in this
 * struct, no static state, so two runs could share a process (signals
 * excepted: SIGINT/SIGTERM interrupt every run of the process).
 *
 *   wt_sup_init(&s, robot, opts, job);   the job prepared (host/job.h)
 *   wt_sup_run(&s);                      open, the life cycle, finish, close
 *   ... s.sum (status, reason, faults, counts), s.log (every cycle) ...
 *   wt_sup_free(&s);
 */
#ifndef WT_HOST_RUN_SUP_H
#define WT_HOST_RUN_SUP_H

#include "transport.h"

struct wt_sup {
    const wt_robot_desc *d;
    const wt_run_opts *o;
    wt_host_job *hj;
    const wt_transport *tr_ops;
    void *tr;
    wt_run_log log;
    wt_run_summary sum;
    /* the life cycle */
    int started;               /* 0 not yet, 1 START sent, 2 running */
    int stop_sent;
    int ended;
    uint32_t seq, start_seq;   /* the last command's sequence number; START's */
    uint32_t enable_seq;       /* the last ENABLE's, 0 none */
    double last_enable;        /* wall s */
    double start_ack_wall;     /* START acknowledged without motion since (wall s), < 0 */
    double plant_lost_wall;    /* the plant died at (wall s), < 0 */
    double wall0, wall_open, last_status_wall;
    uint64_t nstatus;
    wt_sup_status last;
    wt_ctl_reason last_reason;
    unsigned inject_done;      /* bit k: o->inject[k] done */
    double total_est, t_limit; /* the job's duration estimate and the time limit, controller s */
    /* the progress line */
    int tty;
    double progress_last;
};

void wt_sup_init(wt_sup *s, const wt_robot_desc *d, const wt_run_opts *o, wt_host_job *hj);
int wt_sup_run(wt_sup *s);
void wt_sup_free(wt_sup *s);

#endif
