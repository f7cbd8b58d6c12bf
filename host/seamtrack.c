/* seamtrack.c — seam tracking on the host side of `weldtrack run` (seamtrack.h). */
#include "seamtrack.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "wt_corr.h"
#include "wt_laser.h"
#include "wt_workpiece.h"

static int fail(char *err, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *err, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, n, fmt, ap);
    va_end(ap);
    return -1;
}

/* The extractor's joint for the part's joint. */
static wt_feat_joint feat_joint(wt_joint_kind k)
{
    switch (k) {
    case WT_JOINT_LAP: return WT_FEAT_LAP;
    case WT_JOINT_BUTT: return WT_FEAT_BUTT;
    case WT_JOINT_VGROOVE: return WT_FEAT_VGROOVE;
    default: return WT_FEAT_CORNER; /* fillet, and the two-surface seams */
    }
}

int wt_seamtrack_setup(const wt_robot_desc *d, wt_host_job *hj, const char *sensor, const char *workpiece,
                       wt_seamtrack_spec *sp, char *err, size_t errlen)
{
    memset(sp, 0, sizeof *sp);
    memset(&hj->job.seamtrack, 0, sizeof hj->job.seamtrack);
    sp->joint = hj->spec.joint;
    sp->part = hj->spec.workpiece;
    char why[400];
    if (workpiece) {
        if (hj->spec.has_workpiece)
            return fail(err, errlen, "--workpiece: the seam file has workpiece lines too: give the actual part once");
        wt_wp_def_default(&sp->part);
        unsigned seen = 0;
        if (wt_wpspec_parse(workpiece, NULL, 0, &sp->part, &seen, why, sizeof why))
            return fail(err, errlen, "--workpiece: %s", why);
    }
    sp->has_part = workpiece || hj->spec.has_workpiece || sensor;
    if (!sensor) return 0;
    if (hj->job.force_mode) return fail(err, errlen, "--sensor: seam tracking is for position-controlled welds, not --force");
    if (hj->spin_mode != WT_SPIN_FIXED) /* the sensor is fixed to the torch: a turned torch looks off the seam */
        return fail(err, errlen, "--sensor: the laser is fixed to the torch, so the torch's spin about its axis would turn "
                                 "its line off the seam: give --torch spin=fixed (or a robot file with tool_symmetric 0)");
    if (wt_sensorspec_parse(sensor, &sp->laser, why, sizeof why)) return fail(err, errlen, "--sensor: %s", why);
    if (wt_sensorspec_mount(&sp->laser, d, why, sizeof why)) return fail(err, errlen, "--sensor: %s", why);
    sp->has_sensor = 1;
    wt_feat_cfg_default(&sp->feat, feat_joint(sp->joint.kind));
    wt_corr_cfg *c = &hj->job.seamtrack;
    wt_corr_cfg_default(c, (float)sp->laser.lookahead_m, (float)sp->laser.latency_s, (float)sp->laser.rate_hz);
    for (int i = 0; i < 16; ++i) c->mount[i] = (float)sp->laser.mount[i];
    if (!(c->lookahead_m > 0.0f)) c->lookahead_m = 0.03f; /* a mount whose axis misses the TCP's plane */
    c->max_corr_m = (float)sp->laser.max_corr_m;
    c->max_dev_m = c->max_corr_m * 1.5f;
    c->lost_after_m = (float)sp->laser.lost_after_m;
    c->seek = (uint8_t)sp->laser.seek;
    if (wt_corr_cfg_check(c) != WT_OK)
        return fail(err, errlen, "--sensor: the controller cannot track with this sensor (look-ahead %g m, latency %g s, "
                                 "rate %g Hz, or a non-rigid mount)",
                    sp->laser.lookahead_m, sp->laser.latency_s, sp->laser.rate_hz);
    return 0;
}

struct wt_seamtrack_sim {
    wt_wp *wp;
    wt_laser *laser;
    wt_sim *sim;
    double s_hint;
    double v_set;          /* the travel speed: the start ramp ends when the setpoint reaches it */
    int past_ramp;
    /* the weld's errors to the actual seam */
    double sum2, max, t0, t_last_out, t_last;
    size_t n;
    int measured;
};

int wt_seamtrack_sim_open(const wt_seamtrack_spec *sp, const wt_host_job *hj, wt_sim *sim, wt_seamtrack_sim **out,
                          char *err, size_t errlen)
{
    *out = NULL;
    if (!sp->has_part) return 0;
    wt_seamtrack_sim *st = calloc(1, sizeof *st);
    if (!st) return fail(err, errlen, "out of memory");
    char why[400];
    if (wt_wp_create(&hj->spec.def, &sp->joint, &sp->part, &st->wp, why, sizeof why) < 0) {
        free(st);
        return fail(err, errlen, "%s", why);
    }
    if (sp->has_sensor) {
        if (wt_laser_create(&sp->laser, st->wp, &st->laser, why, sizeof why) < 0 || wt_laser_attach(st->laser, sim) < 0) {
            wt_seamtrack_sim_close(st);
            return fail(err, errlen, "laser: %s", why);
        }
        st->sim = sim;
    }
    st->s_hint = NAN;
    st->v_set = hj->job.travel.v_m_s;
    st->t0 = -1;
    st->t_last_out = -1;
    *out = st;
    return 0;
}

struct wt_laser *wt_seamtrack_sim_laser(wt_seamtrack_sim *st) { return st ? st->laser : NULL; }

void wt_seamtrack_sim_measure(wt_seamtrack_sim *st, wt_run_rec *rec)
{
    if (!st) return;
    const wt_ctl_telemetry *tm = &rec->tm;
    if (!(tm->state == WT_CTL_TRACKING && tm->phase == WT_PH_WELD && tm->arc_on)) return;
    wt_wp_seam_pt q;
    double e[3];
    double hint = isfinite(st->s_hint) ? st->s_hint : (double)tm->s_m;
    if (wt_wp_seam_nearest(st->wp, rec->p_true, hint, &q, e) < 0) {
        st->s_hint = NAN;
        return; /* too far from the seam for a foot point: not a number to average */
    }
    st->s_hint = q.s_m;
    memcpy(rec->seam_act, q.p_m, sizeof rec->seam_act);
    rec->has_seam_act = 1;
    const double err = sqrt(e[1] * e[1] + e[2] * e[2]);
    if (st->t0 < 0) st->t0 = tm->t_s;
    if (err > WT_SEAMTRACK_CONVERGED_M) st->t_last_out = tm->t_s;
    st->t_last = tm->t_s;
    /* RMS and max after the start ramp, as pos_err_* (run.h) */
    if (tm->speed_set_m_s >= 0.999 * st->v_set) st->past_ramp = 1;
    if (!st->past_ramp) return;
    st->sum2 += err * err;
    if (err > st->max) st->max = err;
    ++st->n;
    st->measured = 1;
}

void wt_seamtrack_sim_summary(const wt_seamtrack_sim *st, const wt_ctl_status *cs, wt_run_summary *sum)
{
    if (!st) return;
    if (st->measured) {
        sum->seam_err_rms_m = sqrt(st->sum2 / (double)st->n);
        sum->seam_err_max_m = st->max;
        /* converged: from the weld's start until the last cycle outside the band, if the weld ended inside it */
        sum->seam_err_converge_s = st->t_last_out < 0 ? 0.0 : st->t_last_out < st->t_last ? st->t_last_out - st->t0 : NAN;
    }
    if (st->laser && cs) {
        sum->correction_max_m = cs->seam_corr_max_m;
        sum->sensor_profiles = cs->seam_msgs;
        sum->sensor_features = cs->seam_features;
        sum->sensor_rejected = cs->seam_rejected;
        wt_laser_stats ls;
        wt_laser_get_stats(st->laser, &ls);
        sum->sensor_dropped = (double)cs->seam_dropped + (double)ls.queue_overflows; /* late, or lost in the sensor */
    }
}

void wt_seamtrack_sim_close(wt_seamtrack_sim *st)
{
    if (!st) return;
    if (st->laser) {
        if (st->sim) wt_laser_detach(st->laser, st->sim);
        wt_laser_destroy(st->laser);
    }
    wt_wp_destroy(st->wp);
    free(st);
}
