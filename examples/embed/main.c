/* main.c — the example drive controller (docs/embedding.md): the weldtrack
 * firmware core on its own HAL back end. Enables the robot, starts a weld
 * along a 40 mm line at 10 mm/s, runs the control cycle until the weld is
 * done, and prints what the controller reported. Exit 0 when the weld
 * completed without a fault within 0.5 mm. */
#include <math.h>
#include <stdio.h>

#include <wt_ctl.h>
#include <wt_seam.h>

#include "hal_mydrive.h"

extern const wt_robot my_robot; /* generated: weldtrack robot --robot rr_planar --emit-c my_robot */

static wt_ctl ctl;
static mydrive drv;
static wt_seam_f32 seam;

int main(void)
{
    wt_ctl_cfg cfg;
    wt_ctl_default_cfg(&cfg);
    cfg.period_s = 0.001f;
    if (wt_ctl_init(&ctl, &my_robot, &cfg) != WT_OK || mydrive_init(&drv, &my_robot, cfg.period_s)) {
        puts("embed: init failed");
        return 1;
    }
    const hal_t hal = { &mydrive_ops, &drv };
    /* the job: a line in the arm's plane (x, y), 40 mm at 10 mm/s */
    wt_seam_def_f32 def;
    wt_seam_def_default_f32(&def, WT_SEAM_LINE);
    def.u.line.A_m[0] = 0.42f; def.u.line.A_m[1] = 0.20f;
    def.u.line.B_m[0] = 0.46f; def.u.line.B_m[1] = 0.20f;
    for (int i = 0; i < 16; i += 5) def.place[i] = 1.0f;
    if (wt_seam_init_f32(&seam, &def, NULL, 0) != WT_OK) { puts("embed: seam"); return 1; }
    static wt_job job;
    job.seam = &seam;
    job.travel.v_m_s = 0.01f;
    job.travel.a_m_s2 = 0.1f;
    job.travel.j_m_s3 = 1.0f;
    job.weave.shape = WT_WEAVE_NONE;
    mydrive_push(&drv, HAL_CMD_ENABLE, NULL);
    float err_max = 0.0f;
    int started = 0, welded = 0;
    long k;
    for (k = 0; k < 20000; ++k) { /* 20 s of control at 1 kHz at most */
        if (wt_ctl_step(&ctl, &hal) != WT_OK) { puts("embed: step failed"); return 1; }
        mydrive_advance(&drv);
        const wt_ctl_status *st = &drv.status;
        if (!started && st->state == WT_CTL_READY) { mydrive_push(&drv, HAL_CMD_START, &job); started = 1; }
        if (st->state == WT_CTL_TRACKING && st->phase == WT_PH_WELD) {
            welded = 1;
            if (st->err_pos_m > err_max) err_max = st->err_pos_m;
        }
        if (st->state == WT_CTL_FAULT) break;
        if (welded && st->state == WT_CTL_READY) break;
    }
    const wt_ctl_status *st = &drv.status;
    printf("embed: %ld cycles, state %s, reason %s, seam %.4f of %.4f m, weld error max %.4f mm, %u status messages\n",
           k, wt_ctl_state_str(st->state), wt_ctl_reason_str(st->reason), (double)st->s_m, (double)st->length_m,
           (double)err_max * 1e3, drv.n_status);
    const int ok = welded && st->state == WT_CTL_READY && err_max < 0.5e-3f;
    puts(ok ? "embed: weld completed" : "embed: FAILED");
    return ok ? 0 : 1;
}
