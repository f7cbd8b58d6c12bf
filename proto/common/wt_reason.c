/* wt_reason.c — reason texts (wt_reason.h). */
#include "wt_reason.h"

#include <math.h>
#include <stdio.h>

void wt_reason_text(wt_ctl_reason reason, int joint, double value, char *buf, size_t cap)
{
    if (!cap) return;
    buf[0] = '\0';
    if (reason == WT_R_NONE) return;
    if (joint >= 0)
        snprintf(buf, cap, "%s (joint %d, %.4g)", wt_ctl_reason_str(reason), joint + 1, value);
    else if (reason == WT_R_TRACKING_ERROR || reason == WT_R_UNREACHABLE || reason == WT_R_SEAM_LOST ||
             reason == WT_R_SEAM_SENSOR_TIMEOUT)
        snprintf(buf, cap, "%s (%.4g)", wt_ctl_reason_str(reason), value);
    else
        snprintf(buf, cap, "%s", wt_ctl_reason_str(reason));
}

int wt_reason_notable(wt_ctl_reason reason)
{
    return reason != WT_R_NONE && reason != WT_R_STOP_CMD && reason != WT_R_REJECTED;
}

void wt_reason_text_units(const wt_ctl_status *st, const wt_ctl_cfg *cfg, const wt_robot *r, const char *joint_name,
                          char *buf, size_t cap)
{
    if (!cap) return;
    const wt_ctl_reason reason = st->reason;
    const int j = st->reason_joint;
    const double v = st->reason_value;
    const char *text = wt_ctl_reason_str(reason);
    char jn[48];
    if (j >= 0 && joint_name) snprintf(jn, sizeof jn, "%s", joint_name);
    else snprintf(jn, sizeof jn, "%d", j + 1);
    const int rev = r && j >= 0 && j < r->n && r->j[j].type == WT_JOINT_REVOLUTE;
    const char *u = rev ? "rad" : "m";
    switch (reason) {
    case WT_R_NONE: buf[0] = '\0'; return;
    case WT_R_TRACKING_ERROR:
    case WT_R_FOLLOWING_ERROR:
        if (r && j >= 0 && j < r->n) { /* joint space (the approach, the stops): wt_ctl.h "Supervision" */
            snprintf(buf, cap, "%s (joint %s %.3f %s off its reference: beyond %s%.3f mm at the TCP over the joint's "
                               "longest reach, --abort-error)",
                     text, jn, 1e3 * fabs(v), rev ? "mrad" : "mm", reason == WT_R_FOLLOWING_ERROR ? "twice " : "",
                     1e3 * cfg->err_abort_m);
            return;
        }
        if (reason == WT_R_FOLLOWING_ERROR) break;
        if (r && r->task_dim == 6 && st->err_rot_rad >= cfg->err_abort_rad)
            snprintf(buf, cap, "%s (orientation %.2f mrad > %.2f mrad; position %.3f mm)", text, 1e3 * st->err_rot_rad,
                     1e3 * cfg->err_abort_rad, 1e3 * st->err_pos_m);
        else
            snprintf(buf, cap, "%s (position %.3f mm > %.3f mm)", text, 1e3 * v, 1e3 * cfg->err_abort_m);
        return;
    case WT_R_JOINT_LIMIT:
        if (r && j >= 0 && j < r->n) {
            snprintf(buf, cap, "%s (joint %s at %.4g %s, limits [%.4g, %.4g] %s)", text, jn, v, u, (double)r->j[j].q_min,
                     (double)r->j[j].q_max, u);
            return;
        }
        break;
    case WT_R_VELOCITY_LIMIT:
        if (r && j >= 0 && j < r->n) {
            snprintf(buf, cap, "%s (joint %s at %.4g %s/s, limit %.4g %s/s)", text, jn, fabs(v), u, (double)r->j[j].qd_max, u);
            return;
        }
        break;
    case WT_R_NOT_SETTLED:
        if (r && r->task_dim == 6 && isfinite(st->err_rot_rad))
            snprintf(buf, cap,
                     "%s (still %.3f mm / %.2f mrad off after %.1f s; tolerance %.3f mm / %.2f mrad: --start-tol, "
                     "--start-tol-rad; a load, masses or friction the law cannot overcome: the robot file's "
                     "payload, mass and friction values, --dob)",
                     text, 1e3 * st->err_pos_m, 1e3 * st->err_rot_rad, (double)cfg->settle_timeout_s, 1e3 * cfg->start_tol_m,
                     1e3 * cfg->start_tol_rad);
        else
            snprintf(buf, cap,
                     "%s (still %.3f mm off after %.1f s; tolerance %.3f mm: --start-tol; a load, masses or friction "
                     "the law cannot overcome: the robot file's payload, mass and friction values, --dob)",
                     text, 1e3 * v, (double)cfg->settle_timeout_s, 1e3 * cfg->start_tol_m);
        return;
    case WT_R_LIMIT_AHEAD:
        snprintf(buf, cap, "%s (joint %s; best distance %.3f mm)", text, jn, 1e3 * v);
        return;
    case WT_R_UNREACHABLE:
        snprintf(buf, cap, "%s (best distance %.3f mm)", text, 1e3 * v);
        return;
    case WT_R_CONTACT_LOST:
        snprintf(buf, cap, "%s (force %.2f N)", text, v);
        return;
    default:
        break;
    }
    wt_reason_text(reason, j, v, buf, cap);
}
