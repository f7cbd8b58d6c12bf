/* Through-arc sensing on simulated robots that weave: the real controller
 * (wt_ctl) welds a line with a sine weave on the ODE arm (hal/sim), the
 * in-process back end's power source (sim/wt_arc, 15 A ripple) is fed the
 * TRUE torch's CTWD on an actual part written here (ray cast on two
 * plates placed along the programmed line in its frame (us, ns)), and
 * wt_tast reads the HAL's current each cycle with the controller's weave
 * state. The actual seam steps by E = (0.6, −0.4) mm (us, ns) 40 mm into
 * the 100 mm line; the controller does not correct (open loop: the
 * controller's correction path is laser's, not in int), so what TAST
 * measures after the step must be E — the torch is on the programmed seam
 * to its tracking error (30–60 µm). ur5: fillet (floor + wall, work angle
 * 45°, the wall on the side away from the torch's tilt); rtt (3 axes, the
 * torch vertical): a 90° V-groove. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal_sim.h"
#include "wt_loop.h"
#include "wt_tast.h"

typedef struct {
    const wt_loop *L;                /* the joint's section is taken at the torch's arc length */
    double nl[2], nr[2];             /* the plates' outward normals in (us, ns) at E = 0 */
    double x_step, E[2];             /* beyond arc length x_step the seam is offset by E */
} part_t;

static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* first λ >= 0 inside the half-space n·(x − q) < 0, in the 2-D section */
static double first_in(const double o[2], const double d[2], const double q[2], const double n[2])
{
    double g0 = n[0] * (o[0] - q[0]) + n[1] * (o[1] - q[1]), nd = n[0] * d[0] + n[1] * d[1];
    if (g0 < 0) return 0;
    return nd < 0 ? -g0 / nd : INFINITY;
}

/* The actual part: in the programmed seam's section at the torch's arc
 * length s (the torch is within millimetres of p(s)), the two plates
 * through the root p(s) + E·(us, ns). */
static int ray_part(void *user, const double o3[3], const double d3[3], double max_m, double *dist)
{
    const part_t *p = user;
    wt_seam_point_f32 pt;
    if (wt_seam_eval_f32(p->L->hj.job.seam, p->L->c.s_m, &pt) != WT_OK) return -1;
    double P[3], us[3], ns[3];
    for (int k = 0; k < 3; k++) P[k] = pt.p_m[k], us[k] = pt.us[k], ns[k] = pt.ns[k];
    double r[3] = {o3[0] - P[0], o3[1] - P[1], o3[2] - P[2]};
    double o[2] = {dot(r, us), dot(r, ns)}, d[2] = {dot(d3, us), dot(d3, ns)};
    if (!(d[0] * d[0] + d[1] * d[1] > 1e-18)) return 0;
    double q[2] = {0, 0};
    if (p->L->c.s_m >= p->x_step) q[0] = p->E[0], q[1] = p->E[1];
    /* the section coordinates of o + λ·d (d unit in 3-D) are o + λ·d_section: the same λ */
    double l = fmin(first_in(o, d, q, p->nl), first_in(o, d, q, p->nr));
    if (!(l <= max_m)) return 0;
    *dist = l;
    return 1;
}

typedef struct {
    int cycles, valid;
    double mean_err[2], rms_err, pre_rms;
} res_t;

static void weld(const char *robot, const char *seam, const char *torch, int vgroove, double ripple_A, res_t *res)
{
    static wt_loop L;
    char err[256];
    const wt_loop_job j = {robot, seam, torch, 0.01, 0};
    if (wt_loop_init(&L, &j, err, sizeof err) != 0) fail_msg("%s", err);
    /* the same job with a weave (wt_loop_job has no weave) */
    wt_host_job_free(&L.hj);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = seam;
    a.torch_spec = torch;
    a.weave_spec = "sine amp=1.5mm freq=2";
    a.speed_m_s = 0.01;
    a.overlap_m = -1;
    if (wt_host_job_prepare(&L.hj, &L.d, &a, err, sizeof err) != 0) fail_msg("%s", err);
    if (wt_host_job_check_reach(&L.hj, &L.d.robot, NULL, err, sizeof err) != 0) fail_msg("%s", err);

    /* the part: the joint in the seam's section, the V-groove opening toward the torch */
    part_t P;
    memset(&P, 0, sizeof P);
    P.L = &L;
    wt_seam_point_f32 pt;
    assert_int_equal(wt_seam_eval_f32(L.hj.job.seam, 0.0f, &pt), WT_OK);
    const double sg = pt.side >= 0 ? 1.0 : -1.0; /* the torch tilts toward sg·us: the wall is on the other side */
    if (!vgroove) {
        P.nl[0] = 0, P.nl[1] = 1;  /* floor */
        P.nr[0] = sg, P.nr[1] = 0; /* wall, facing the torch */
    } else {
        const double b = 0.7853981633974483; /* 90° V: each face at 45° */
        P.nl[0] = -sin(b), P.nl[1] = cos(b);
        P.nr[0] = sin(b), P.nr[1] = cos(b);
    }
    P.x_step = 0.04;
    P.E[0] = 0.0006, P.E[1] = -0.0004;

    static wt_arc arc;
    static hal_sim_proc proc;
    wt_arc_cfg ac;
    wt_arc_cfg_default(&ac, 8.0 / 60.0, 22.0, 0.015);
    ac.ripple_A = ripple_A;
    assert_int_equal(wt_arc_init(&arc, &ac, NULL, 0), 0);
    if (wt_loop_run_to_phase(&L, WT_PH_ARC_START, 200000) != 0) fail_msg("no arc start");
    assert_int_equal(hal_sim_attach_process(&L.hs, &proc, &arc, ray_part, &P), 0);
    /* the torch axis from the truth: the faces' sensitivities (+us = left) */
    wt_sim_truth tr;
    wt_sim_truth_get(L.sim, &tr);
    const double z[3] = {tr.tcp[2], tr.tcp[6], tr.tcp[10]};
    wt_seam_point_f32 p0;
    assert_int_equal(wt_seam_eval_f32(L.hj.job.seam, L.c.s_m, &p0), WT_OK);
    const double us0[3] = {p0.us[0], p0.us[1], p0.us[2]}, ns0[3] = {p0.ns[0], p0.ns[1], p0.ns[2]};
    const double t0[3] = {p0.t[0], p0.t[1], p0.t[2]};
    const float d[2] = {(float)dot(z, us0), (float)dot(z, ns0)};
    const float nl[2] = {(float)P.nl[0], (float)P.nl[1]}, nr[2] = {(float)P.nr[0], (float)P.nr[1]};
    float al[2], ar[2];
    printf("  %s: torch axis in (us, ns) = (%.3f, %.3f), |along t| %.3f\n", robot, d[0], d[1], dot(z, t0));
    /* left = +us: the face there is the floor when the wall is at −us (sg > 0) */
    if (vgroove || sg > 0) {
        assert_int_equal(wt_tast_sens_face(nl, d, al), WT_OK);
        assert_int_equal(wt_tast_sens_face(nr, d, ar), WT_OK);
    } else {
        assert_int_equal(wt_tast_sens_face(nr, d, al), WT_OK);
        assert_int_equal(wt_tast_sens_face(nl, d, ar), WT_OK);
    }
    wt_tast_cfg tc;
    wt_tast_cfg_default(&tc, (float)ac.slope_A_m, 0.0015f, L.cfg.period_s, al, ar);
    tc.delay_s = 0.016f; /* the source's 15 ms + the actuation period */
    wt_tast t;
    assert_int_equal(wt_tast_start(&t, &tc), WT_OK);

    memset(res, 0, sizeof *res);
    double se2 = 0, pre2 = 0;
    int npre = 0;
    const hal_process_cmd on = {0, HAL_PROC_WELD, (float)ac.wfs_m_s, (float)ac.voltage_V};
    for (int i = 0; i < 400000 && L.c.state == WT_CTL_TRACKING; i++) {
        assert_int_equal(hal_write_process(&L.hal, &on), 0);
        if (wt_loop_cycle(&L) < 0) fail_msg("cycle");
        hal_process_meas m;
        if (hal_read_process(&L.hal, &m) != 0) continue;
        if (L.c.phase != WT_PH_WELD) continue;
        wt_weave_offset_f32 off;
        assert_int_equal(wt_weave_eval_f32(&L.c.job.weave, L.c.t_s - L.c.t_weld_s, L.c.s_m, L.c.sd_m_s,
                                           L.c.sdd_m_s2, L.c.travel.length_m, &off),
                         WT_OK);
        wt_tast_in in = {m.current_A, off.c[1], off.phase, L.c.s_m, {0, 0}};
        wt_tast_meas me;
        if (!wt_tast_sample(&t, &in, &me)) continue;
        res->cycles++;
        if (!me.valid) continue;
        if (me.s_m > P.x_step + 0.006) { /* whole cycles beyond the step */
            double ex = me.e_m[0] - P.E[0], ez = me.e_m[1] - P.E[1];
            res->mean_err[0] += ex, res->mean_err[1] += ez;
            se2 += ex * ex + ez * ez;
            res->valid++;
        } else if (me.s_m < P.x_step - 0.006) {
            pre2 += me.e_m[0] * me.e_m[0] + me.e_m[1] * me.e_m[1];
            npre++;
        }
    }
    assert_true(res->valid > 0 && npre > 0);
    res->mean_err[0] /= res->valid, res->mean_err[1] /= res->valid;
    res->rms_err = sqrt(se2 / res->valid);
    res->pre_rms = sqrt(pre2 / npre);
    printf("  %s %s, ripple %.0f A: %d cycles, %d after the step: mean error (%.3f, %.3f) mm, per-cycle RMS %.3f mm; "
           "before the step |e| RMS %.3f mm (E = 0)\n",
           robot, vgroove ? "V-groove" : "fillet", ripple_A, res->cycles, res->valid, res->mean_err[0] * 1e3,
           res->mean_err[1] * 1e3, res->rms_err * 1e3, res->pre_rms * 1e3);
    wt_loop_free(&L);
}

/* Without ripple what is left is the robot: its tracking error (30–60 µm)
 * and the dynamics the delay compensation approximates. */
static void check_exact(const res_t *r)
{
    assert_true(r->valid >= 8);
    assert_true(fabs(r->mean_err[0]) < 0.05e-3 && fabs(r->mean_err[1]) < 0.05e-3);
    assert_true(r->rms_err < 0.1e-3);
    assert_true(r->pre_rms < 0.1e-3);
}

/* With 15 A ripple: per cycle as on the kinematic plant (test_tast's
 * ripple case: 0.23 mm RMS per cycle), within twice that. */
static void check_noisy(const res_t *r)
{
    assert_true(r->valid >= 8);
    assert_true(r->rms_err < 0.46e-3);
    assert_true(r->pre_rms < 0.46e-3);
}

static void test_ur5_fillet(void **st)
{
    (void)st;
    res_t r;
    weld("ur5", "line A=0,0,0 B=0.1,0,0", "work=45", 0, 0.0, &r);
    check_exact(&r);
    weld("ur5", "line A=0,0,0 B=0.1,0,0", "work=45", 0, 15.0, &r);
    check_noisy(&r);
}

/* the rtt's torch cannot tilt and points horizontally (+y at its work
 * origin): the joint is a horizontal V-groove in a vertical plate (the
 * line's plate normal −y, so the torch is along −ns and the weave, across
 * us, vertical). On the line in its default plane the torch lies along us:
 * the weave would move it along its own axis. */
static void test_rtt_vgroove(void **st)
{
    (void)st;
    res_t r;
    weld("rtt", "line A=-0.05,0,0 B=0.05,0,0 normal=0,-1,0", NULL, 1, 0.0, &r);
    check_exact(&r);
    weld("rtt", "line A=-0.05,0,0 B=0.05,0,0 normal=0,-1,0", NULL, 1, 15.0, &r);
    check_noisy(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ur5_fillet),
        cmocka_unit_test(test_rtt_vgroove),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
