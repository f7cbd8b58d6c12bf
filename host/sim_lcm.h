/*
 * sim_lcm.h — `weldtrack sim --io lcm`: the simulated arm as the plant of the
 * controller process (`weldtrack ctrl --hal lcm`) over LCM (docs/lcm.md).
 *
 * Lockstep (default): each motor command (wt_lcm_lockstep_wait_cmd) is
 * applied — voltages and holding brakes — for exactly one control period,
 * then answered with the joint state (wt_lcm_lockstep_reply): encoder counts,
 * armature currents and the contact force (what the controller reads), and
 * the TRUE joint positions/velocities and normal force (for the
 * supervisor's metrics; the controller never reads them). Deterministic
 * whatever the machine's load. Exits 0 after idle_s without a command.
 *
 * Real time: the arm runs on the wall clock; every period it applies the
 * newest motor command received and publishes the joint state
 * (cmd_seq = 0, free-running).
 *
 * Both exit 0 on SIGINT/SIGTERM (within 50 ms), 1 on a failure (LCM cannot
 * be opened, the simulation diverged, a command for another joint count),
 * with the reason on stderr.
 */
#ifndef WT_HOST_SIM_LCM_H
#define WT_HOST_SIM_LCM_H

#include "robotfile.h"
#include "sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const char *url;        /* LCM URL, NULL: LCM's default */
    int realtime;           /* 0 lockstep, 1 real time */
    double idle_s;          /* lockstep: exit after this long without a command, > 0 */
    int verbose;            /* counters on stderr at exit */
} wt_sim_lcm_opts;

/* Run the sim s (built from d) until a signal, the idle timeout or a
 * failure. Returns the exit code (0, 1). */
int wt_sim_lcm_run(wt_sim *s, const wt_robot_desc *d, const wt_sim_lcm_opts *o);

#ifdef __cplusplus
}
#endif
#endif
