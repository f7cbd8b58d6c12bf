/*
 * sim_can.h — the simulator on the CAN bus: `weldtrack sim … --io can
 * --can-if IF [--lockstep | --realtime] [--truth-out FILE] [--stats FILE]
 * [--inject SPEC]`. The simulated arm (sim/sim.h) plays the drives of
 * can/weldtrack.dbc: it receives the controller's VoltageCmd and sends one
 * JointState frame per joint (encoder counts, velocity in counts/s, armature
 * current), E2E-protected, every period.
 *
 *  - lockstep: one period per VoltageCmd received, answered at once with the
 *    joint states of the period's end. Time is simulated; nothing is sent
 *    until the first command, nothing is waited for but the next one.
 *  - real time: a period every period_s of CLOCK_MONOTONIC (absolute
 *    deadlines; the frames go out when the period's physics is done); the
 *    commands received meanwhile are applied at the next period start, the
 *    last usable one wins. A period that cannot even start within its own
 *    slot (the boundary is a whole period past) counts as a missed period.
 *
 * The drive side of the protocol: a command is applied only if its E2E
 * check passes (wt_e2e_usable). DriveEnable 0: 0 V; the brake bits engage
 * the holding brakes (wt_sim_set_brakes). An unusable command keeps the last
 * good one; when the command's E2E watchdog trips (K = 5 bad or — real time —
 * missing periods in a row) the drives go safe (0 V, brakes) until the next
 * usable command re-arms them.
 *
 * Truth (--truth-out, host/runrec.h): one record per period with the TRUE
 * state (t, q, q̇, contact force) — what the supervisor measures the
 * tracking against; the bus carries only the encoder counts — plus the wall
 * time of the send and the step's own wall time. A record for the initial
 * state (period 0, t = 0) is written before the first command.
 *
 * Fault injection (--inject, repeatable up to 6): "KIND[,joint=J][,at=T][,count=N]"
 * from the first sample whose time is >= T (default 0), for N consecutive
 * samples (default 1; silent: 0 = for good), on joint J (1-based, default 1):
 *   flip    one bit of joint J's frame flipped after protection  -> WRONG_CRC
 *   repeat  joint J's previous frame sent again instead of the new one
 *           (the sender's counter still advanced)                -> REPEATED
 *   jump    joint J's alive counter advanced by 5 extra          -> WRONG_SEQUENCE
 *   silent  no joint frames at all (the drives keep running)     -> NO_DATA
 *   busoff, passive  the error frame of a controller going bus-off /
 *           error-passive, once, before that sample's frames
 *
 * Stats (--stats, key value lines): periods, step time p50/p99/max (µs),
 * real-time missed periods and wake-up lateness, the command's E2E results,
 * trips and re-arms, what was injected at which sample time, the sim's own
 * counters (clipped voltages, overruns).
 *
 * Runs until SIGINT/SIGTERM (or --duration of simulated time when given);
 * exit 0, or 1 on a socket or simulation failure (the reason on stderr).
 */
#ifndef WT_SIM_CAN_H
#define WT_SIM_CAN_H

#include <stddef.h>

#include "robotfile.h"
#include "sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    WT_SIMCAN_FLIP = 0,
    WT_SIMCAN_REPEAT,
    WT_SIMCAN_JUMP,
    WT_SIMCAN_SILENT,
    WT_SIMCAN_BUSOFF,
    WT_SIMCAN_PASSIVE,
    WT_SIMCAN_KIND_COUNT
} wt_simcan_kind;

typedef struct {
    wt_simcan_kind kind;
    int joint;     /* 0-based */
    double at_s;
    int count;     /* samples; 0 with silent: for good */
} wt_simcan_inject;

#define WT_SIMCAN_MAX_INJECT 6

typedef struct {
    const char *can_if;
    int lockstep;            /* 1 lockstep, 0 real time */
    const char *truth_path;  /* NULL: none */
    const char *stats_path;  /* NULL: none */
    double duration_s;       /* > 0: stop after this much simulated time; 0: run until a signal */
    wt_simcan_inject inj[WT_SIMCAN_MAX_INJECT];
    int ninj;
} wt_simcan_opts;

/* Parse one --inject SPEC for a robot with n joints. 0, or -1 with err. */
int wt_simcan_parse_inject(const char *spec, int n, wt_simcan_inject *out, char *err, size_t errlen);

/* Run the CAN mode on sim s (built from d; its period is the bus period).
 * Returns the exit code. */
int wt_simcan_run(wt_sim *s, const wt_robot_desc *d, const wt_simcan_opts *o);

#ifdef __cplusplus
}
#endif
#endif
