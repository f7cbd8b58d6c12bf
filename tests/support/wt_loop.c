/* wt_loop.c — the controller in closed loop with the simulated arm (wt_loop.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "job_sim.h"
#include "run.h"
#include "wt_kin.h"
#include "wt_loop.h"

int wt_loop_init(wt_loop *L, const wt_loop_job *j, char *err, size_t errlen)
{
    memset(L, 0, sizeof *L);
    if (wt_robot_preset(j->robot, &L->d, err, errlen) != 0) return -1;
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = j->seam;
    a.torch_spec = j->torch;
    a.speed_m_s = j->speed_m_s;
    a.overlap_m = -1;
    a.force_mode = j->force_N > 0;
    a.force_N = j->force_N;
    if (wt_host_job_prepare(&L->hj, &L->d, &a, err, errlen) != 0) return -1;
    if (wt_host_job_check_reach(&L->hj, &L->d.robot, NULL, err, errlen) != 0) return -1;
    wt_sim_config sc;
    wt_sim_config_default(&sc);
    if (wt_sim_create(&L->d, &sc, &L->sim, err, errlen) < 0) return -1;
    if (L->hj.job.force_mode && wt_host_job_sim_edge(L->sim, &L->hj) < 0) {
        snprintf(err, errlen, "cannot install the workpiece");
        return -1;
    }
    hal_sim_init(&L->hs, L->sim);
    L->hal = hal_sim_hal(&L->hs);
    wt_ctl_default_cfg(&L->cfg);
    if (wt_ctl_init(&L->c, &L->d.robot, &L->cfg) != WT_OK) {
        snprintf(err, errlen, "controller init");
        return -1;
    }
    return 0;
}

void wt_loop_free(wt_loop *L)
{
    wt_sim_destroy(L->sim);
    L->sim = NULL;
    wt_host_job_free(&L->hj);
}

int wt_loop_push(wt_loop *L, hal_cmd_kind k)
{
    const hal_command c = { k, ++L->cmd_seq, k == HAL_CMD_START ? &L->hj.job : NULL };
    return hal_sim_push(&L->hs, &c);
}

int wt_loop_cycle(wt_loop *L)
{
    if (wt_ctl_step(&L->c, &L->hal) != WT_OK) return -1;
    return L->hal.ops->wait_period(L->hal.ctx) < 0 ? -1 : 0;
}

void wt_loop_tcp_true(const wt_loop *L, double p[3])
{
    wt_sim_truth tr;
    wt_sim_truth_get(L->sim, &tr);
    for (int k = 0; k < 3; ++k) p[k] = tr.tcp[4 * k + 3];
}

double wt_loop_tcp_dist(const wt_loop *L)
{
    double p[3], s = 0;
    wt_loop_tcp_true(L, p);
    for (int k = 0; k < 3; ++k) {
        const double e = p[k] - (double)L->c.tm.p_des_m[k];
        s += e * e;
    }
    return sqrt(s);
}

int wt_loop_run_to_phase(wt_loop *L, wt_ctl_phase ph, int max_cycles)
{
    int started = 0;
    for (int i = 0; i < max_cycles; ++i) {
        if (L->c.state == WT_CTL_DISABLED && L->c.have_sensor && !started) wt_loop_push(L, HAL_CMD_ENABLE);
        if (L->c.state == WT_CTL_READY && !started) {
            wt_loop_push(L, HAL_CMD_START);
            started = 1;
        }
        if (wt_loop_cycle(L) < 0) return -1;
        if (L->c.phase == ph) return 0;
        if (started && L->c.state != WT_CTL_TRACKING) return -1;
    }
    return -1;
}
