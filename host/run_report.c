/* run_report.c — the sidecar of `weldtrack run --out DIR`: DIR/run.json, what
 * scripts/plot_run.py needs beyond run.csv to draw the weld and write
 * report.html (run_report.h). */
#include "run_report.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "json.h"
#include "seam_points.h"
#include "wt_linalg.h"
#include "wt_torch.h"

static void jw_vec(jw_t *w, const char *k, const double *v, int n)
{
    jw_key(w, k);
    jw_num_arr(w, v, n);
}

static void surface(jw_t *w, const wt_surface_f64 *s)
{
    static const char *const names[] = { "plane", "sphere", "cylinder", "cone", "ellipse", "superellipse", "callback" };
    jw_obj(w);
    jw_key(w, "kind");
    jw_str(w, (unsigned)s->kind < 7 ? names[s->kind] : "unknown");
    jw_vec(w, "p", s->p_m, 3);
    jw_vec(w, "dir", s->dir, 3);
    jw_key(w, "R"); jw_num(w, s->radius_m);
    jw_vec(w, "semi", s->semi_m, 2);
    jw_key(w, "rot"); jw_num(w, s->rot_rad);
    jw_key(w, "exp"); jw_num(w, s->exponent);
    jw_end(w);
}

static void plane(jw_t *w, const double p[3], const double n[3])
{
    wt_surface_f64 s;
    memset(&s, 0, sizeof s);
    s.kind = WT_SURF_PLANE;
    memcpy(s.p_m, p, sizeof s.p_m);
    memcpy(s.dir, n, sizeof s.dir);
    surface(w, &s);
}

static void cylinder(jw_t *w, const double p[3], const double a[3], double R)
{
    wt_surface_f64 s;
    memset(&s, 0, sizeof s);
    s.kind = WT_SURF_CYLINDER;
    memcpy(s.p_m, p, sizeof s.p_m);
    memcpy(s.dir, a, sizeof s.dir);
    s.radius_m = R;
    surface(w, &s);
}

/* the workpiece around the seam, workpiece frame: pipes, plates, the two surfaces */
static void workpiece(jw_t *w, const wt_seamspec *sp)
{
    const wt_seam_def_f64 *d = &sp->def;
    const double o[3] = { 0, 0, 0 }, z[3] = { 0, 0, 1 };
    jw_key(w, "surfaces");
    jw_arr(w);
    switch (d->kind) {
    case WT_SEAM_LINE: plane(w, d->u.line.A_m, wt_norm3_f64(d->u.line.normal) > 0 ? d->u.line.normal : z); break;
    case WT_SEAM_ARC: plane(w, d->u.arc.centre_m, d->u.arc.normal); break;
    case WT_SEAM_HELIX: {
        const double p[3] = { -d->u.helix.l_m[0], -d->u.helix.l_m[1], -d->u.helix.l_m[2] }, y[3] = { 0, 1, 0 };
        cylinder(w, p, y, d->u.helix.radius_m);
        break;
    }
    case WT_SEAM_CURVE: plane(w, o, z); surface(w, &d->u.curve.shape); break;
    case WT_SEAM_ISECT: surface(w, &d->u.isect.s1); surface(w, &d->u.isect.s2); break;
    case WT_SEAM_SADDLE: {
        const double x[3] = { 1, 0, 0 }, e[3] = { 0, d->u.saddle.offset_m, 0 };
        const double a[3] = { cos(d->u.saddle.angle_rad), 0, sin(d->u.saddle.angle_rad) };
        cylinder(w, o, x, d->u.saddle.R_main_m);
        cylinder(w, e, a, d->u.saddle.r_branch_m);
        break;
    }
    case WT_SEAM_PASSES: surface(w, &d->u.passes.surf); break;
    case WT_SEAM_POINTS:
        if (d->u.points.planar) {
            const double *p0 = d->u.points.spans[0].c[0];
            plane(w, p0, d->u.points.plane_n);
        }
        break;
    default: break;
    }
    jw_end(w);
}

int wt_run_write_sidecar(const wt_run_summary *s, const wt_robot_desc *d, const wt_run_opts *o, const wt_host_job *hj)
{
    if (!o->out_dir) return 0;
    if (mkdir(o->out_dir, 0777) != 0 && errno != EEXIST) {
        cli_err("run", "--out %s: %s", o->out_dir, strerror(errno));
        return 1;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/run.json", o->out_dir);
    FILE *f = fopen(path, "w");
    if (!f) {
        cli_err("run", "%s: %s", path, strerror(errno));
        return 1;
    }
    const wt_robot *r = &d->robot;
    jw_t w;
    fprintf(f, "{\"info\":");
    jw_init(&w, f);
    jw_obj(&w);
    jw_key(&w, "robot");
    jw_obj(&w);
    jw_key(&w, "name"); jw_str(&w, d->name);
    jw_key(&w, "task_dim"); jw_int(&w, r->task_dim);
    jw_key(&w, "joints");
    jw_arr(&w);
    for (int j = 0; j < r->n; ++j) {
        jw_obj(&w);
        jw_key(&w, "name"); jw_str(&w, d->joint_name[j]);
        jw_key(&w, "type"); jw_str(&w, r->j[j].type == WT_JOINT_REVOLUTE ? "revolute" : "prismatic");
        jw_key(&w, "supply_V"); jw_num(&w, r->j[j].motor.supply_V);
        jw_end(&w);
    }
    jw_end(&w);
    jw_end(&w);
    /* the seam: what was asked and its geometry */
    const wt_seamspec *sp = &hj->spec;
    jw_key(&w, "seam");
    jw_obj(&w);
    jw_key(&w, "kind"); jw_str(&w, wt_seam_kind_str(sp->def.kind));
    jw_key(&w, "spec"); if (o->job.seam_spec) jw_str(&w, o->job.seam_spec); else jw_null(&w);
    jw_key(&w, "file"); if (o->job.seam_file) jw_str(&w, o->job.seam_file); else jw_null(&w);
    jw_key(&w, "length_m"); jw_num(&w, hj->length_m);
    jw_key(&w, "closed"); jw_bool(&w, wt_seam_is_closed_f32(&hj->seam));
    jw_vec(&w, "place", sp->def.place, 16);
    workpiece(&w, sp);
    if (sp->points) {
        char fit[1024];
        wt_points_describe(sp->points, fit, sizeof fit);
        jw_key(&w, "fit"); jw_str(&w, fit);
        jw_key(&w, "fit_dev_max_m"); jw_num(&w, sp->points->dev_max_m);
    }
    /* the programmed torch every 5 mm: TCP and the torch axis (tool z, into the work) */
    jw_key(&w, "torch_axes");
    jw_arr(&w);
    const double L = hj->length_m;
    const long np = (long)fmin(2000.0, ceil(L / 0.005)) + 1;
    for (long k = 0; k < np; ++k) {
        const float sk = (float)(L * (double)k / (double)(np - 1));
        wt_seam_point_f32 pt;
        wt_torch_target_f32 tg;
        if (wt_seam_eval_f32(&hj->seam, sk, &pt) != WT_OK ||
            wt_torch_target_at_f32(&pt, &hj->job.torch, 0, 0, NULL, &tg) != WT_OK)
            continue;
        const double v[7] = { sk, tg.T[3], tg.T[7], tg.T[11], tg.T[2], tg.T[6], tg.T[10] };
        jw_num_arr(&w, v, 7);
    }
    jw_end(&w);
    jw_end(&w);
    jw_key(&w, "torch");
    jw_obj(&w);
    jw_key(&w, "work_deg"); jw_num(&w, hj->spec.torch.work_rad * 180 / M_PI);
    jw_key(&w, "travel_deg"); jw_num(&w, hj->spec.torch.travel_rad * 180 / M_PI);
    jw_key(&w, "bisect"); jw_bool(&w, hj->spec.torch.bisect);
    jw_end(&w);
    jw_key(&w, "weave"); if (o->job.weave_spec) jw_str(&w, o->job.weave_spec); else jw_null(&w);
    jw_key(&w, "speed_m_s"); jw_num(&w, o->job.speed_m_s);
    jw_key(&w, "rate_hz"); jw_num(&w, o->rate_hz);
    jw_end(&w);
    fprintf(f, ",\"summary\":");
    wt_run_opts oj = *o;
    oj.json = 1;
    wt_run_print(s, d, &oj, f);
    fprintf(f, "}\n");
    if (fclose(f) != 0) {
        cli_err("run", "%s: write error", path);
        return 1;
    }
    return 0;
}
