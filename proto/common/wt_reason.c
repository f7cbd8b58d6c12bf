/* wt_reason.c — reason texts (wt_reason.h). */
#include "wt_reason.h"

#include <stdio.h>

void wt_reason_text(wt_ctl_reason reason, int joint, double value, char *buf, size_t cap)
{
    if (!cap) return;
    buf[0] = '\0';
    if (reason == WT_R_NONE) return;
    if (joint >= 0)
        snprintf(buf, cap, "%s (joint %d, %.4g)", wt_ctl_reason_str(reason), joint + 1, value);
    else if (reason == WT_R_TRACKING_ERROR || reason == WT_R_UNREACHABLE)
        snprintf(buf, cap, "%s (%.4g)", wt_ctl_reason_str(reason), value);
    else
        snprintf(buf, cap, "%s", wt_ctl_reason_str(reason));
}

int wt_reason_notable(wt_ctl_reason reason)
{
    return reason != WT_R_NONE && reason != WT_R_STOP_CMD && reason != WT_R_REJECTED;
}
