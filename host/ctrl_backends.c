/* ctrl_backends.c — the HAL back ends `weldtrack ctrl --hal NAME` knows.
 * Each network back end adds one entry (its open/close live in its
 * hal/<backend>/ folder). */
#include "ctrl_backend.h"

#include <stddef.h>

const wt_ctrl_backend wt_ctrl_backends[] = {
    { NULL, NULL, NULL, NULL },
};
