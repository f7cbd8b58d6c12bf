/* ctlcfg.c — the controller's configuration from options (ctlcfg.h). */
#include "ctlcfg.h"

void wt_ctlcfg_build(const wt_ctlcfg_args *a, wt_ctl_cfg *cfg)
{
    wt_ctl_default_cfg(cfg);
    cfg->period_s = (float)(1.0 / a->rate_hz);
    cfg->deadline_s = cfg->period_s;
    cfg->law.model_ee = (uint8_t)(a->model_ee != 0);
    cfg->heartbeat_timeout_s = (float)a->heartbeat_s;
    if (a->abort_err_m > 0) cfg->err_abort_m = (float)a->abort_err_m;
    if (a->start_tol_m > 0) cfg->start_tol_m = (float)a->start_tol_m;
    if (a->start_tol_rad > 0) cfg->start_tol_rad = (float)a->start_tol_rad;
    if (a->deadline_n > 0) cfg->deadline_n = (uint16_t)a->deadline_n;
    if (a->dob_per_s > 0) cfg->law.dob_per_s = (float)a->dob_per_s;
    if (a->dob_per_s < 0) cfg->law.dob_per_s = 0.0f;
}
