/* minimal_fixed.c — the footprint of the fixed-point path as a Cortex-M3
 * drive controller would carry it: at start-up the q31 IK and drive configs
 * are built from the const wt_robot (soft float, once); then every control
 * cycle runs integer code only (one IK solve from the previous answer, the
 * voltage law for three joints). No console, no double, no test code: its
 * size (printed by `make firmware-arm`) is what the path costs in flash.
 * Exits 0 through semihosting when every status is WT_OK (make test runs it). */
#include <stddef.h>

#include "semihost.h"
#include "wt_drive.h"
#include "wt_ikx.h"

extern const wt_robot wt_robot_rtt;

int main(void)
{
    wt_ikx_rtt_cfg f;
    wt_ikx_rtt_cfg_q31 ik;
    wt_drive_cfg d;
    wt_drive_cfg_q31 drv[3];
    int bad = wt_ikx_rtt_cfg_init(&wt_robot_rtt, &f) != WT_OK || wt_ikx_rtt_cfg_q31_init(&f, &ik) != WT_OK;
    for (int i = 0; i < 3; ++i)
        bad |= wt_drive_cfg_from_motor(&wt_robot_rtt.j[i].motor, 0.02f, &d) != WT_OK ||
               wt_drive_cfg_q31_init(&d, &drv[i]) != WT_OK;
    /* per cycle: a target moving along z, q from the previous cycle */
    const int e = ik.pos_exp;
    q31_t q[3] = { 0, (q31_t)(1 << (31 - 2 - e)), (q31_t)(1 << (31 - 1 - e)) }; /* (0, 0.25 m, 0.5 m) */
    for (int k = 0; k < 100; ++k) {
        const q31_t t[3] = { 0, q[2], (q31_t)(q[1] + k * 4096) };
        bad |= wt_ikx_rtt_q31(&ik, t, q, NULL) != WT_OK;
        const q31_t tau[3] = { 1 << 20, -(1 << 21), 1 << 19 }, qd[3] = { k, -k, 2 * k };
        q31_t u[3];
        uint8_t sat[3];
        bad |= wt_drive_voltage_q31(drv, 3, tau, qd, u, sat) != WT_OK;
    }
    semihost_exit(bad ? 1 : 0);
}
