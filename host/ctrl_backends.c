/* ctrl_backends.c — the HAL back ends `weldtrack ctrl --hal NAME` knows.
 * Each network back end adds one entry (its open/close live in its
 * hal/<backend>/ folder). */
#include "ctrl_backend.h"

#include <stddef.h>

#include "hal_can.h"

const wt_ctrl_backend wt_ctrl_backends[] = {
    { "can", "SocketCAN (--can-if IF): the drive bus of can/weldtrack.dbc", hal_can_open, hal_can_close },
    { NULL, NULL, NULL, NULL },
};
