/*
 * ctrl_backend.h — how a HAL back end plugs into the controller process
 * `weldtrack ctrl --hal NAME` (host/cmd_ctrl.c): the firmware (wt_ctl) as a
 * Linux process, exactly what is flashed, with the HAL provided by a
 * network back end (hal/lcm, hal/socketcan).
 *
 * cmd_ctrl parses the common options, builds the controller, asks the back
 * end for a hal_t, then runs
 *     for (;;) { wt_ctl_step(&ctl, &hal); hal.ops->wait_period(hal.ctx); }
 * until SIGINT/SIGTERM (then one last cycle with 0 V and brakes is written
 * through write_outputs, and close() is called).
 *
 * A back end gets the prepared robot and options, and the jobs as a
 * hal_job_source (host/ctrl_jobs.h: the job messages a supervisor sends are
 * prepared there, `--job SPEC` preloaded there). The HAL back ends
 * themselves include nothing of host/: the entries of the table below
 * (host/ctrl_backends.c) adapt these options to each back end's own
 * configuration. Clock rules the back ends follow (docs/controller.md):
 *  - lockstep: now_ns() advances by exactly one period per cycle (the
 *    controller's own clock), wait_period() exchanges the cycle's outputs
 *    for the plant's next sample with a bounded wall-clock timeout; a silent
 *    plant therefore shows as missing samples and trips the sensor watchdog
 *    after sensor_timeout_s of controller time;
 *  - realtime: now_ns() is CLOCK_MONOTONIC, wait_period() sleeps to the next
 *    period boundary;
 *  - perf_ns() measures the cycle's execution time: in lockstep the thread's
 *    CPU time (a time-shared host must not count other processes' time as
 *    the controller's, and the plant waits anyway); in real time
 *    CLOCK_MONOTONIC (a preempted cycle is late);
 *  - wall_ns() is CLOCK_MONOTONIC: the supervisor heartbeat watchdog.
 */
#ifndef WT_HOST_CTRL_BACKEND_H
#define WT_HOST_CTRL_BACKEND_H

#include "hal.h"
#include "robotfile.h"
#include "wt_ctl.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const wt_robot_desc *robot;
    double rate_hz;
    int lockstep;              /* 1: lockstep with the plant, 0: real time */
    const char *lcm_url;       /* --lcm-url (NULL: default) */
    const char *can_if;        /* --can-if (e.g. vcan0) */
    const char *stats_path;    /* --stats FILE: the back end's link statistics at close (NULL: none) */
    int verbose;
    hal_job_source jobs;       /* START's jobs (host/ctrl_jobs.h) */
} wt_ctrl_opts;

typedef struct {
    const char *name;
    const char *summary;
    /* Build the HAL; *state is the back end's, passed back to close. 0 or
     * -errno with a message in err. */
    int (*open)(const wt_ctrl_opts *o, const wt_ctl *ctl, hal_t *hal, void **state, char *err, size_t errlen);
    void (*close)(void *state);
    /* Optional (NULL: values travel as floats): the resolution of the voltage
     * command and of the measured current on this back end's drive path, V
     * and A, for a robot of n joints (the encoder check allows for them). */
    int (*resolution)(int n_joints, float *u_V, float *i_A);
} wt_ctrl_backend;

/* The table (host/ctrl_backends.c); NULL-terminated by name. */
extern const wt_ctrl_backend wt_ctrl_backends[];

#ifdef __cplusplus
}
#endif
#endif
