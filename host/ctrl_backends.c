/* ctrl_backends.c — the HAL back ends `weldtrack ctrl --hal NAME` knows.
 * Each network back end adds one entry (its open/close live in its
 * hal/<backend>/ folder). */
#include "ctrl_backend.h"

#include <stddef.h>

#include "hal_can.h"
#include "hal_lcm.h"

const wt_ctrl_backend wt_ctrl_backends[] = {
    { "can", "SocketCAN (--can-if IF): the drive bus of can/weldtrack.dbc", hal_can_open, hal_can_close },
    { "lcm", "LCM over UDP multicast (hal/lcm/hal_lcm.h, docs/lcm.md)", hal_lcm_backend_open, hal_lcm_backend_close },
    { NULL, NULL, NULL, NULL },
};
