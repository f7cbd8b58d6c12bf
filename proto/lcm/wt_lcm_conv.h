/*
 * wt_lcm_conv.h — between the controller's records (firmware/wt_ctl.h) and
 * the LCM messages (wt_lcm_msg.h): status, per-cycle telemetry (setpoint_t),
 * motor command; and back (the supervisor rebuilds a cycle's telemetry from
 * its setpoint_t). Host only; pure functions, no LCM calls, no allocation.
 *
 * The state, phase and reason codes travel as the controller's own enums;
 * wt_lcm_conv.c checks at compile time that the constants of
 * lcmtypes/ctrl_status_t.lcm and WT_LCM_STATE_* / WT_LCM_PHASE_* equal them.
 * Non-finite values (none are expected) are sent as 0, since a message with
 * a NaN cannot be encoded.
 */
#ifndef WT_LCM_CONV_H
#define WT_LCM_CONV_H

#include <stdint.h>

#include "wt_ctl.h"
#include "wt_lcm_msg.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ctrl_status_t from the controller status: state, phase and reason as they
 * are (reason_text from wt_reason_text, proto/common/wt_reason.h), timing, tracking error,
 * progress, saturation and brakes, counters. has_orientation: the robot
 * tracks orientation (task dimension 6). The link counters
 * (lockstep_timeouts, joint_state_*) and last_cmd_seq are the caller's. */
void wt_lcm_from_status(const wt_ctl_status *st, int has_orientation, int64_t utime, wt_lcm_ctrl_status *out);

/* setpoint_t from a cycle's telemetry (n joints). The actual pose and TCP
 * velocity are p_act/R_act/v_act when given (forward kinematics of some q:
 * the controller's estimate, or the simulator's truth), else the
 * telemetry's estimates (R_act then unknown: rot_act 0). err_rot_rad is the
 * rotation vector of R_desᵀ·R_act when has_orientation and R_act, else 0.
 * joint_state_seq is the caller's (0 here). */
void wt_lcm_from_telemetry(const wt_ctl_telemetry *tm, int n, int has_orientation, const double p_act[3],
                           const double R_act[9], const double v_act[3], int64_t utime, wt_lcm_setpoint *out);

/* The telemetry back from a setpoint_t (the supervisor's record of the
 * cycle): every field setpoint_t carries, converted to float (exact for
 * values that came from float); R_des from rot_des_rad (Rodrigues: equal to
 * the controller's matrix within a few float ulps); err_pos_m / err_rot_rad
 * as the norms of the error vectors; q_ik is not carried (0). */
void wt_lcm_to_telemetry(const wt_lcm_setpoint *sp, wt_ctl_telemetry *tm);

/* motor_cmd_t from the telemetry of a cycle (voltages, saturation, arc;
 * brakes engaged when the state is DISABLED, READY or FAULT, as the
 * controller does). */
void wt_lcm_from_telemetry_cmd(const wt_ctl_telemetry *tm, int n, int64_t utime, wt_lcm_motor_cmd *out);

/* motor_cmd_t from HAL outputs (voltages, brakes, arc; saturation from
 * sat_mask, bit i = joint i). */
void wt_lcm_from_outputs(const hal_outputs *out, uint8_t sat_mask, int64_t utime, wt_lcm_motor_cmd *o);

#ifdef __cplusplus
}
#endif
#endif
