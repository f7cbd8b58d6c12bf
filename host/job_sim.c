/* job_sim.c — the job's workpiece edge in the simulator (job_sim.h). */
#include "job_sim.h"

#include <string.h>

/* The edge: the seam's planar curve f(x, y) in the workpiece frame, placed. */
int wt_host_job_edge(double x, double y, void *user, double *f, double grad[2])
{
    const wt_host_job *hj = user;
    const wt_seam_f32 *sm = &hj->seam;
    const double dx = x - sm->pw[0], dy = y - sm->pw[1];
    const double xp[3] = { sm->Rw[0] * dx + sm->Rw[3] * dy, sm->Rw[1] * dx + sm->Rw[4] * dy, 0 };
    wt_surface_f64 sf;
    memset(&sf, 0, sizeof sf);
    const wt_surface_f32 *s32 = &sm->def.u.curve.shape;
    sf.kind = s32->kind;
    for (int k = 0; k < 3; ++k) { sf.p_m[k] = s32->p_m[k]; sf.dir[k] = s32->dir[k]; }
    sf.radius_m = s32->radius_m;
    sf.semi_m[0] = s32->semi_m[0];
    sf.semi_m[1] = s32->semi_m[1];
    sf.rot_rad = s32->rot_rad;
    sf.exponent = s32->exponent;
    sf.flip = s32->flip;
    double fv, g[3], H[9];
    if (wt_surface_eval_f64(&sf, xp, &fv, g, H) != WT_OK) return -1;
    *f = fv;
    grad[0] = sm->Rw[0] * g[0] + sm->Rw[1] * g[1];
    grad[1] = sm->Rw[3] * g[0] + sm->Rw[4] * g[1];
    return 0;
}

int wt_host_job_sim_edge(wt_sim *sim, const wt_host_job *hj)
{
    wt_sim_workpiece w;
    memset(&w, 0, sizeof w);
    w.kind = WT_SIM_WP_CURVE;
    for (int i = 0; i < 16; ++i) w.pose[i] = i % 5 == 0 ? 1.0 : 0.0;
    w.curve = wt_host_job_edge;
    w.user = (void *)hj;
    return wt_sim_set_workpiece(sim, &w);
}
