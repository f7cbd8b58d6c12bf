/*
 * wt_lcm_conv.h — between the controller's records (firmware/wt_ctl.h) and
 * the LCM messages (wt_lcm_msg.h): status, setpoint/tracking error, motor
 * command. Host only; pure functions, no LCM calls.
 */
#ifndef WT_LCM_CONV_H
#define WT_LCM_CONV_H

#include <stdint.h>

#include "wt_ctl.h"
#include "wt_lcm_msg.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ctrl_status_t from the controller status. The LCM state constants map
 * DISABLED→DISABLED, READY→ENABLED, TRACKING→RUNNING, STOPPING and
 * QUICK_STOP→STOPPING, FAULT→FAULT. fault_text is the reason text. */
void wt_lcm_from_status(const wt_ctl_status *st, int64_t utime, wt_lcm_ctrl_status *out);

/* setpoint_t from a cycle's telemetry; the actual pose/velocity are the
 * given ones when p_act != NULL (e.g. the simulator's truth), else the
 * controller's estimate. */
void wt_lcm_from_telemetry(const wt_ctl_telemetry *tm, const double p_act[3], const double R_act[9],
                           const double v_act[3], int64_t utime, wt_lcm_setpoint *out);

/* motor_cmd_t from the telemetry of a cycle (voltages, saturation, arc). */
void wt_lcm_from_telemetry_cmd(const wt_ctl_telemetry *tm, int n, int64_t utime, wt_lcm_motor_cmd *out);

/* motor_cmd_t from HAL outputs. */
void wt_lcm_from_outputs(const hal_outputs *o, int64_t utime, wt_lcm_motor_cmd *out);

#ifdef __cplusplus
}
#endif
#endif
