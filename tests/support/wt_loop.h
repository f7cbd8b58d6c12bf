/*
 * wt_loop.h — the controller in closed loop with the simulated arm, for
 * tests of the whole loop against the simulator's truth (host only).
 *
 * wt_ctl + hal/sim + sim/ (ODE) in lockstep, as `weldtrack run` runs them
 * in process, with the job prepared by host/job.h (reach-checked, the start
 * solution given). The truth (true TCP) is the simulator's; the reference is
 * the controller's setpoint of the cycle (telemetry p_des_m), which after a
 * fault stays at the last one.
 */
#ifndef WT_LOOP_H
#define WT_LOOP_H

#include "hal_sim.h"
#include "job.h"
#include "sim.h"
#include "wt_ctl.h"

typedef struct {
    wt_robot_desc d;
    wt_sim *sim;
    hal_sim_ctx hs;
    hal_t hal;
    wt_ctl c;
    wt_ctl_cfg cfg;
    wt_host_job hj;
    uint32_t cmd_seq;
} wt_loop;

typedef struct {
    const char *robot;      /* preset */
    const char *seam;       /* seam spec */
    const char *torch;      /* NULL: the seam's default */
    double speed_m_s;
    double force_N;         /* > 0: force mode */
} wt_loop_job;

/* Build the loop (controller DISABLED, brakes on). -1 with a message. */
int wt_loop_init(wt_loop *L, const wt_loop_job *j, char *err, size_t errlen);
void wt_loop_free(wt_loop *L);
/* Queue a command (START takes the prepared job). */
int wt_loop_push(wt_loop *L, hal_cmd_kind k);
/* One control cycle and one simulated period. -1 if either failed. */
int wt_loop_cycle(wt_loop *L);
/* The true TCP position (world), and its distance from the controller's
 * setpoint of the last cycle. */
void wt_loop_tcp_true(const wt_loop *L, double p[3]);
double wt_loop_tcp_dist(const wt_loop *L);
/* Enable and start; run until phase `ph` (or a rest state): 0 when reached. */
int wt_loop_run_to_phase(wt_loop *L, wt_ctl_phase ph, int max_cycles);

#endif
