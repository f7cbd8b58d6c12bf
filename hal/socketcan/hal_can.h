/*
 * hal_can.h — the SocketCAN HAL back end: `weldtrack ctrl --hal can
 * --can-if IF`, the controller (firmware/wt_ctl.h) on a CAN bus with the
 * drives (in a HIL run: `weldtrack sim --io can`) and the supervisor
 * (`weldtrack run --transport can`). Protocol: can/weldtrack.dbc, docs/can.md.
 *
 * Bus: classic CAN for 1..3 joints (VoltageCmd3), CAN FD with bit-rate switch
 * for 4..6 (VoltageCmd6; the interface must have MTU 72) — wt_canbus_for.
 *
 * Receives (one raw socket, kernel filter on exactly these IDs, every frame
 * E2E-checked by the socket layer, a frame is applied only if usable):
 *  - JointState<j>: counts and current of joint j. A SAMPLE is handed out by
 *    read_sensors only when every joint has delivered a usable frame since
 *    the last sample; otherwise -EAGAIN (the controller counts it as a
 *    missing sample and dead-reckons). A bad frame (WRONG_CRC, REPEATED,
 *    WRONG_SEQUENCE, WRONG_LENGTH, or a raw value outside the DBC range) is
 *    counted and never applied. An overdue frame counts as NO_DATA
 *    (wt_e2e_rx_missed): lockstep — the exchange timed out without it; real
 *    time — no frame for more than 2 periods (once per further period).
 *    When a joint frame's E2E watchdog trips (K = 5 bad in a row, latched),
 *    read_sensors returns -EIO (no valid sample, counted in the status's
 *    hal_errors and sensor_missing) until CLEAR, so the controller's sensor
 *    watchdog faults after sensor_timeout_s (docs/can.md has the cycle
 *    counts); a Fault frame (PROTOCOL) reports the trip at once.
 *  - SupCmd: level-held; a new CommandSeq is executed once (ENABLE, START,
 *    STOP, QUICK_STOP, CLEAR, DISABLE), every usable SupCmd is also a
 *    HAL_CMD_HEARTBEAT. START names a job slot of cfg.jobs (preloaded from
 *    `ctrl --job SPEC` by the host, host/ctrl_jobs.h) and carries the
 *    travel speed (0: the job's own). An empty slot is handed to the
 *    controller as START without a job (it refuses). CLEAR also clears
 *    the back end's latches (E2E watchdogs, bus fault). A SupCmd whose E2E
 *    watchdog trips (K = 3) becomes one QUICK_STOP and a PROTOCOL Fault
 *    frame, and re-arms (a later CLEAR must still get through).
 *  - error frames: bus-off or error-passive (WT_CAN_FAULT_SEVERE) latch a bus
 *    fault: a Fault frame (CAN_BUS_OFF / CAN_ERROR_PASSIVE; Detail: reason 0,
 *    the TX/RX error counters in bits 16-23 / 8-15) at once, and
 *    write_outputs returns -ENETDOWN from then on, which the controller
 *    latches as FAULT (reason HAL) in the same cycle, until CLEAR.
 * Sends:
 *  - VoltageCmd every cycle (write_outputs): every joint's voltage, the
 *    brake bits, ArcOn, DriveEnable = any brake released;
 *  - Heartbeat every 10 ms of the control clock (and at least every 100 ms
 *    of wall time: in lockstep with a slow plant) and at once on a state
 *    change: state, CommandAck, job, latched fault code (in FAULT), arc,
 *    saturation, CommLost (an E2E watchdog tripped), progress;
 *  - Fault (EMCY) for every fault, abort and refusal of the controller
 *    (a new reason/state pair; not for the supervisor's own stop commands),
 *    for an E2E trip and a bus fault, and Code 0 when FAULT is left and once
 *    at start (so receivers know its E2E sequence before a fault); queued
 *    (8) and at least 10 ms of wall time apart (the DBC's GenMsgDelayTime,
 *    a bus-load bound). Detail: the DBC's comment on Fault.Detail.
 *
 * Clocks (host/ctrl_backend.h): lockstep — now_ns advances one period per
 * cycle; wait_period waits until every joint has answered every voltage
 * command sent (a frame of any classification is an answer), then returns:
 * the longer of 1 s of wall time from the command (a TCG guest on a loaded
 * host stalls for 100 ms and more) and 8 times the plant's slowest recent
 * answer (a decaying maximum), at most 2 s, so a slow plant is not taken for
 * a silent one; a timeout returns -ETIMEDOUT after counting the
 * missing joints as NO_DATA, and if some answers came, forgives the rest (a
 * lost command must not stall every later exchange). Real time — now_ns is
 * CLOCK_MONOTONIC; wait_period sleeps to the next period boundary; a
 * boundary already past by a whole period counts as a missed period (the
 * schedule skips it). perf_ns is the thread's CPU time (the cycle's own
 * cost), wall_ns CLOCK_MONOTONIC (the supervisor heartbeat watchdog).
 *
 * Statistics (--stats FILE, written at close; "key value" lines, host/runrec.h):
 * cycles, samples, sample gaps after the first sample, E2E results per
 * received frame type, frames lost inside the window, watchdog trips (cycle
 * of the first), bus faults, lockstep timeouts, real-time missed periods and
 * wake-up lateness, Fault frames sent, the last status's counters.
 *
 * Errors: negative errno; open fails with a message for a missing or
 * non-CAN interface, or a classic interface where FD is needed.
 *
 * The back end includes nothing of host/: the protocol is proto/can, the
 * jobs come through the hal_job_source (hal/hal.h).
 */
#ifndef WT_HAL_CAN_H
#define WT_HAL_CAN_H

#include <stddef.h>

#include "hal.h"
#include "wt_ctl.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HAL_CAN_LOCKSTEP_TIMEOUT_MS 1000     /* lockstep: wall-clock wait for the plant's answer, at least ... */
#define HAL_CAN_LOCKSTEP_TIMEOUT_MAX_MS 2000 /* ... and 8 x its slowest recent answer up to this */

typedef struct {
    const char *can_if;            /* the interface, e.g. vcan0 */
    const wt_robot_desc *robot;    /* the controller's robot */
    double rate_hz;                /* control rate */
    int lockstep;                  /* 1 lockstep, 0 real time */
    int verbose;                   /* events on stderr */
    const char *stats_path;        /* the statistics at close (NULL: none) */
    hal_job_source jobs;           /* START's JobId names one of its slots (get) */
} hal_can_cfg;

/* Open the back end: 0 with *hal and *state (for hal_can_close), or -errno
 * with a message in err. */
int hal_can_open(const hal_can_cfg *cfg, hal_t *hal, void **state, char *err, size_t errlen);
void hal_can_close(void *state);

/* The resolution the bus gives a robot of n_joints joints (1..6): one step
 * of its voltage command (V) and of its measured current (A), from the
 * DBC's scaling. The controller's encoder check allows for their rounding
 * (wt_ctl_cfg.enc_res_u_V / enc_res_i_A). -EINVAL for n outside 1..6. */
int hal_can_resolution(int n_joints, float *u_V, float *i_A);

#ifdef __cplusplus
}
#endif
#endif
