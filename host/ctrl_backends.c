/* ctrl_backends.c — the HAL back ends `weldtrack ctrl --hal NAME` knows:
 * one entry each, adapting the command line's options to the back end's own
 * configuration (the back ends include nothing of host/). */
#include "ctrl_backend.h"

#include <stddef.h>
#include <string.h>

#include "hal_can.h"
#include "hal_lcm.h"

static int can_open(const wt_ctrl_opts *o, const wt_ctl *ctl, hal_t *hal, void **state, char *err, size_t errlen)
{
    (void)ctl;
    const hal_can_cfg cfg = { o->can_if, o->robot, o->rate_hz, o->lockstep, o->verbose, o->stats_path, o->jobs };
    return hal_can_open(&cfg, hal, state, err, errlen);
}

static int lcm_open(const wt_ctrl_opts *o, const wt_ctl *ctl, hal_t *hal, void **state, char *err, size_t errlen)
{
    hal_lcm_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.url = o->lcm_url;
    cfg.robot = o->robot;
    cfg.ctl = ctl;
    cfg.period_s = 1.0 / o->rate_hz;
    cfg.lockstep = o->lockstep;
    cfg.verbose = o->verbose;
    cfg.jobs = o->jobs;
    hal_lcm *h;
    const int rc = hal_lcm_open(&h, &cfg, err, errlen);
    if (rc < 0) return rc;
    *hal = hal_lcm_hal(h);
    *state = h;
    return 0;
}

static void lcm_close(void *state) { hal_lcm_close(state); }

const wt_ctrl_backend wt_ctrl_backends[] = {
    { "can", "SocketCAN (--can-if IF): the drive bus of can/weldtrack.dbc", can_open, hal_can_close, hal_can_resolution },
    { "lcm", "LCM over UDP multicast (hal/lcm/hal_lcm.h, docs/lcm.md)", lcm_open, lcm_close, NULL },
    { NULL, NULL, NULL, NULL, NULL },
};
