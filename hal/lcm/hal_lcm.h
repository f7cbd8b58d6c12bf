/*
 * hal_lcm.h — the LCM HAL back end: the controller process
 * `weldtrack ctrl --hal lcm [--lcm-url URL] [--lockstep | --realtime]`
 * talks to the drives (or `weldtrack sim --io lcm`) and the supervisor over
 * LCM (docs/lcm.md). Host only; registered in host/ctrl_backends.c. It
 * includes nothing of host/: the protocol is proto/lcm, the jobs come
 * through a hal_job_source (hal/hal.h).
 *
 * Channels (wt_lcm_msg.h):
 *   WELDTRACK_JOINT_STATE  in   sensor samples: enc_counts, current_A,
 *                               tool_force_N (the true q/qd/normal force in
 *                               the message are never read here)
 *   WELDTRACK_MOTOR_CMD    out  one per cycle: the cycle's voltages, brakes, arc
 *   WELDTRACK_CTRL_CMD     in   every command, in order (queue of
 *                               HAL_LCM_CMD_QUEUE; a full queue drops and counts)
 *   WELDTRACK_HEARTBEAT    in   supervisor alive (coalesced: one
 *                               HAL_CMD_HEARTBEAT per cycle at most)
 *   WELDTRACK_CTRL_STATUS  out  publish_status (the controller decimates)
 *   WELDTRACK_SETPOINT     out  publish_telemetry, every cycle, with the seq
 *                               of the joint state the cycle read
 *
 * Clocks (host/ctrl_backend.h):
 *   lockstep  now_ns() is the controller's own clock: 0 at the first cycle,
 *             + one period per wait_period(). wait_period() publishes the
 *             cycle's motor command and waits for the joint state answering
 *             it (wt_lcm_lockstep_exchange), at most HAL_LCM_LOCKSTEP_TIMEOUT_US
 *             of wall time (HAL_LCM_STARTUP_TIMEOUT_US until the plant has
 *             answered once, so a controller started before its plant keeps
 *             cycling and publishing status). An unanswered command is a
 *             missing sample for the next cycle; sensor_timeout_s of missing
 *             samples trip the controller's sensor watchdog.
 *   realtime  now_ns() is CLOCK_MONOTONIC since open; wait_period() publishes
 *             the motor command, then receives until the next period boundary
 *             (absolute schedule; a late cycle restarts it from now).
 *             read_sensors() hands out the newest joint state once.
 *   perf_ns() (the cycle's own cost) is the thread's CPU time, wall_ns()
 *   (the heartbeat watchdog) CLOCK_MONOTONIC, in both.
 *
 * START: the command carries the job message (proto/common/wt_jobmsg.h).
 * wait_period() — outside the timed control cycle — hands it to the job
 * source (cfg.jobs.prepare: decode, trace, reach check) into one of two
 * slots (the running job's is never touched). If that fails the firmware
 * never sees the START: the controller stays READY and the published status
 * carries reason BAD_JOB or UNREACHABLE with the source's text as
 * reason_text ("start refused: unreachable: seam point s = …", "start
 * refused: job message: CRC mismatch (corrupted)", "start refused: --seam:
 * helix: R=-1: must be > 0"), until the next command or state change. A
 * START without a job (job_size 0) is refused the same way.
 * last_cmd_seq in the status acknowledges each command (handed to the
 * controller, or refused here).
 *
 * Errors: negative errno. Every operation returns in bounded time except
 * wait_period (bounded by the timeouts above plus a job preparation).
 * Not thread-safe (one control thread).
 */
#ifndef WT_HAL_LCM_H
#define WT_HAL_LCM_H

#include <stddef.h>
#include <stdint.h>

#include "hal.h"
#include "wt_ctl.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HAL_LCM_LOCKSTEP_TIMEOUT_US 200000  /* wait for the plant's answer, µs of wall time */
#define HAL_LCM_STARTUP_TIMEOUT_US 20000    /* ... before the plant has answered once */
#define HAL_LCM_CMD_QUEUE 32                /* ctrl_cmd messages waiting for the controller */

typedef struct hal_lcm hal_lcm; /* opaque */

typedef struct {
    const char *url;               /* LCM URL, NULL: LCM's default ($LCM_DEFAULT_URL or udpm ttl=0) */
    const wt_robot_desc *robot;    /* the controller's robot (its name for messages, the FK of setpoints) */
    const wt_ctl *ctl;             /* the controller (read only: its state, its job) */
    double period_s;               /* control period, > 0 */
    int lockstep;                  /* 1 lockstep, 0 real time */
    int verbose;                   /* commands, refusals and counters on stderr */
    hal_job_source jobs;           /* START's jobs (slots >= 2); prepare NULL: every START refused */
} hal_lcm_cfg;

/* Counters (also in the published status where it has a field). */
typedef struct {
    uint64_t cycles;               /* wait_period calls */
    uint64_t exchanges, timeouts, stale; /* lockstep */
    uint64_t samples;              /* sensor samples handed to the controller */
    uint64_t commands, heartbeats, refused, cmd_dropped;
    uint64_t js_lost, js_out_of_order, js_invalid, cmd_lost;
    uint64_t rt_overruns;          /* real time: periods that ended late */
} hal_lcm_stats;

/* Open the link (subscribed to joint states, commands, heartbeats). 0, or
 * -EINVAL / -ENOMEM / -ECONNREFUSED with a message in err. */
int hal_lcm_open(hal_lcm **out, const hal_lcm_cfg *cfg, char *err, size_t errlen);
/* Publish the last outputs once more (cmd_ctrl writes 0 V and brakes before
 * closing), then free everything. NULL is a no-op. */
void hal_lcm_close(hal_lcm *h);
hal_t hal_lcm_hal(hal_lcm *h);
void hal_lcm_get_stats(const hal_lcm *h, hal_lcm_stats *st);

#ifdef __cplusplus
}
#endif
#endif
