/*
 * wt_reason.h — the one text of a controller reason (firmware/wt_ctl.h
 * wt_ctl_reason) with its joint and value, as every transport shows it: the
 * controller's LCM status (reason_text), the CAN supervisor decoding a Fault
 * frame, and the in-process run all format through here, so a fault reads
 * the same whichever way it travelled:
 *
 *     "tracking error above the abort limit (0.002134)"
 *     "joint beyond its limit (joint 2, 1.572)"
 *     "sensor watchdog: no valid sample"
 *
 * i.e. wt_ctl_reason_str, then " (joint J, VALUE)" (J 1-based) when the
 * reason names a joint, or " (VALUE)" for a tracking error and an
 * unreachable start; "" for WT_R_NONE. Host only (snprintf).
 */
#ifndef WT_REASON_H
#define WT_REASON_H

#include <stddef.h>

#include "wt_ctl.h"

#ifdef __cplusplus
extern "C" {
#endif

/* joint: 0-based, < 0 none. buf always NUL-terminated (cap > 0). */
void wt_reason_text(wt_ctl_reason reason, int joint, double value, char *buf, size_t cap);

/* The same with the units and the context a person needs, where the
 * controller's configuration, its status at that moment and the robot are
 * at hand (the in-process run):
 *     "tracking error above the abort threshold (position 2.13 mm > 2.00 mm)"
 *     "joint faster than its velocity limit (joint wrist_1 at 3.775 rad/s, limit 3.14 rad/s)"
 *     "the torch did not settle at the seam's start pose (still 0.37 mm / 4.7 mrad off after
 *      3 s; tolerance 0.25 mm / 1 mrad: --start-tol, --start-tol-rad; ...)"
 * joint_name may be NULL ("joint J"); st->err_rot_rad NAN: not known (the
 * position alone is reported). */
void wt_reason_text_units(const wt_ctl_status *st, const wt_ctl_cfg *cfg, const wt_robot *r, const char *joint_name,
                          char *buf, size_t cap);

/* 1 for a reason the run's summary lists among its faults: every fault,
 * abort and refusal except the supervisor's own stop commands and a
 * rejected command (WT_R_NONE, WT_R_STOP_CMD, WT_R_REJECTED: 0). */
int wt_reason_notable(wt_ctl_reason reason);

#ifdef __cplusplus
}
#endif
#endif
