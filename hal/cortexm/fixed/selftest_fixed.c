/* selftest_fixed.c — the on-target self-test of the fixed-point path, built
 * for the Cortex-M3 (no FPU; run under QEMU mps2-an385) and the Cortex-M4F
 * (mps2-an386) by `make firmware-arm`, run by `make test`.
 *
 * On the real instruction set it builds the q31 IK configs of the rtt,
 * rr_planar and pp_gantry presets from their wt_robot (init-time float),
 * solves targets spread over each workspace from nearby seeds with the q31
 * kernels, and checks each answer with an independent double-precision DH
 * chain computed on target (fxref.h): position error <= 10 µm. It checks the
 * singular seeds of the paper, an unreachable target, and the q31 voltage law
 * against the double formula (<= 1 mV) with INT32_MIN/INT32_MAX inputs.
 * Prints "selftest-fixed: ok" and exits 0, or names the failing check. */
#include "fxref.h"
#include "semihost.h"
#include "wt_drive.h"
#include "wt_ikx.h"

extern const wt_robot wt_robot_rtt, wt_robot_rr_planar, wt_robot_pp_gantry;

static int fails;

static void check(const char *what, int ok)
{
    if (!ok) {
        semihost_write0("selftest-fixed FAIL: ");
        semihost_write0(what);
        semihost_write0("\n");
        ++fails;
    }
}

typedef struct {
    int kind; /* 0 rtt, 1 rr, 2 pp */
    const char *name;
    const wt_robot *r;
    wt_ikx_rtt_cfg_q31 rtt;
    wt_ikx_rr_cfg_q31 rr;
    wt_ikx_pp_cfg_q31 pp;
    int pos_exp, n, m;
    uint8_t rows[3];
} robot_case;

static int build(robot_case *c)
{
    wt_status st;
    if (c->kind == 0) {
        wt_ikx_rtt_cfg f;
        st = wt_ikx_rtt_cfg_init(c->r, &f);
        if (st == WT_OK) st = wt_ikx_rtt_cfg_q31_init(&f, &c->rtt);
        c->pos_exp = c->rtt.pos_exp;
        c->n = c->m = 3;
        c->rows[0] = 0; c->rows[1] = 1; c->rows[2] = 2;
    } else if (c->kind == 1) {
        wt_ikx_rr_cfg f;
        st = wt_ikx_rr_cfg_init(c->r, &f);
        if (st == WT_OK) st = wt_ikx_rr_cfg_q31_init(&f, &c->rr);
        c->pos_exp = c->rr.pos_exp;
        c->n = c->m = 2;
        c->rows[0] = c->rr.rows[0]; c->rows[1] = c->rr.rows[1];
    } else {
        wt_ikx_pp_cfg f;
        st = wt_ikx_pp_cfg_init(c->r, &f);
        if (st == WT_OK) st = wt_ikx_pp_cfg_q31_init(&f, &c->pp);
        c->pos_exp = c->pp.pos_exp;
        c->n = c->m = 2;
        c->rows[0] = c->pp.rows[0]; c->rows[1] = c->pp.rows[1];
    }
    return st == WT_OK;
}

static wt_status solve(const robot_case *c, const q31_t t[], q31_t q[], int *it)
{
    switch (c->kind) {
    case 0: return wt_ikx_rtt_q31(&c->rtt, t, q, it);
    case 1: return wt_ikx_rr_q31(&c->rr, t, q, it);
    default: return wt_ikx_pp_q31(&c->pp, t, q, it);
    }
}

static int revolute(const robot_case *c, int j) { return c->r->j[j].type == WT_JOINT_REVOLUTE; }

static void ik_workspace(robot_case *c)
{
    double worst = 0.0;
    int max_it = 0, n_ok = 0, n_run = 0;
    for (int k = 0; k < 200; ++k) {
        double qt[3], p[3], qs[3];
        for (int j = 0; j < c->n; ++j) qt[j] = fx_uniform((double)c->r->j[j].q_min, (double)c->r->j[j].q_max);
        /* cppcheck-suppress uninitvar ; kind 1 (rr_planar) has n = 2: qt[1] was drawn above */
        if (c->kind == 1 && fabs(sin(qt[1])) < 0.05) continue; /* no tracker seeds across a singularity */
        fx_ref_pos(c->r, qt, p);
        q31_t t[3], q[3];
        for (int i = 0; i < c->m; ++i) t[i] = fx_to_q31(p[c->rows[i]], c->pos_exp);
        for (int j = 0; j < c->n; ++j) {
            qs[j] = qt[j] + (revolute(c, j) ? fx_uniform(-0.2, 0.2) : fx_uniform(-0.05, 0.05));
            q[j] = revolute(c, j) ? fx_rad_to_q31(qs[j]) : fx_to_q31(qs[j], c->pos_exp);
        }
        int it = 0;
        const wt_status st = solve(c, t, q, &it);
        ++n_run;
        if (st != WT_OK) continue;
        ++n_ok;
        double qd[3], pr[3];
        for (int j = 0; j < c->n; ++j) qd[j] = revolute(c, j) ? fx_q31_to_rad(q[j]) : fx_from_q31(q[j], c->pos_exp);
        fx_ref_pos(c->r, qd, pr);
        double e2 = 0.0;
        for (int i = 0; i < c->m; ++i) {
            const double d = pr[c->rows[i]] - p[c->rows[i]];
            e2 += d * d;
        }
        const double e = sqrt(e2);
        if (e > worst) worst = e;
        if (it > max_it) max_it = it;
    }
    check("q31 IK converges from every nearby seed", n_ok == n_run);
    check("q31 IK position error <= 10 um (double FK on target)", worst <= 10e-6);
    semihost_write0("selftest-fixed: ");
    semihost_write0(c->name);
    semihost_write0(" q31 IK ");
    semihost_write_int(n_ok);
    semihost_write0("/");
    semihost_write_int(n_run);
    semihost_write0(" solved, worst position error ");
    semihost_write_float((float)(worst * 1e6));
    semihost_write0(" um, max ");
    semihost_write_int(max_it);
    semihost_write0(" iterations\n");
}

static void ik_edges(robot_case *rtt, robot_case *rr)
{
    /* ERRATA §3: target (30, 100, 120) mm from (0, 0, 0) is singular (q3 = 0) */
    q31_t t[3], q[3] = { 0, 0, 0 };
    const double M[3] = { 0.030, 0.100, 0.120 };
    for (int i = 0; i < 3; ++i) t[i] = fx_to_q31(M[i], rtt->pos_exp);
    check("rtt seed q3 = 0 is singular", wt_ikx_rtt_q31(&rtt->rtt, t, q, NULL) == WT_E_SINGULAR);
    /* from (0, 0, 50) it converges to (−0.29146, 120, 104.4031) */
    q[0] = 0;
    q[1] = 0;
    q[2] = fx_to_q31(0.050, rtt->pos_exp);
    check("rtt paper example converges", wt_ikx_rtt_q31(&rtt->rtt, t, q, NULL) == WT_OK);
    check("rtt paper example q1", fabs(fx_q31_to_rad(q[0]) + 0.29146) < 5e-6);
    check("rtt paper example q3", fabs(fx_from_q31(q[2], rtt->pos_exp) - 0.1044031) < 5e-8);
    /* rr: q2 = 0 is singular; a target out of reach is refused */
    q31_t t2[2] = { fx_to_q31(0.2, rr->pos_exp), fx_to_q31(0.35, rr->pos_exp) }, q2[2] = { 100, 0 };
    check("rr seed q2 = 0 is singular", wt_ikx_rr_q31(&rr->rr, t2, q2, NULL) == WT_E_SINGULAR);
    t2[0] = INT32_MAX;
    t2[1] = INT32_MIN;
    check("rr full-scale target unreachable", wt_ikx_rr_q31(&rr->rr, t2, q2, NULL) == WT_E_UNREACHABLE);
}

static double ref_u(const wt_drive_cfg *c, double tau, double qd)
{
    double s = (double)c->qd_band > 0.0 ? qd / (double)c->qd_band : (qd > 0.0 ? 1.0 : (qd < 0.0 ? -1.0 : 0.0));
    s = s > 1.0 ? 1.0 : (s < -1.0 ? -1.0 : s);
    const double a = (double)c->R_ohm / ((double)c->gear * (double)c->kM_Nm_per_A);
    const double u = a * (tau + (double)c->kv * qd + (double)c->coulomb * s) + (double)c->gear * (double)c->kw_V_s_per_rad * qd;
    return u > (double)c->supply_V ? (double)c->supply_V : (u < -(double)c->supply_V ? -(double)c->supply_V : u);
}

static void voltage(const wt_robot *const robots[], int nrob)
{
    double worst = 0.0;
    int n = 0;
    for (int p = 0; p < nrob; ++p)
        for (int j = 0; j < robots[p]->n; ++j) {
            wt_drive_cfg c;
            wt_drive_cfg_q31 cq;
            check("drive cfg", wt_drive_cfg_from_motor(&robots[p]->j[j].motor, 0.01f, &c) == WT_OK);
            check("drive cfg q31", wt_drive_cfg_q31_init(&c, &cq) == WT_OK);
            for (int k = 0; k < 300; ++k) {
                q31_t tq = (q31_t)fx_rng(), vq = (q31_t)fx_rng(), u;
                if (k % 2) { /* the unsaturated region */
                    tq /= 4;
                    vq /= 64;
                }
                if (k < 4) { tq = k % 2 ? INT32_MIN : INT32_MAX; vq = k / 2 ? INT32_MIN : INT32_MAX; }
                uint8_t sat;
                check("voltage status", wt_drive_voltage_q31(&cq, 1, &tq, &vq, &u, &sat) == WT_OK);
                const double want = ref_u(&c, fx_from_q31(tq, cq.tau_exp), fx_from_q31(vq, cq.qd_exp));
                const double got = fx_from_q31(u, cq.u_exp);
                const double e = fabs(got - want);
                if (e > worst) worst = e;
                check("|u| <= supply", fabs(got) <= (double)c.supply_V);
                if (fabs(fabs(want) - (double)c.supply_V) > 1e-6 && fabs(want) < (double)c.supply_V) check("not flagged", sat == 0u);
                ++n;
            }
        }
    check("q31 voltage error <= 1 mV (double on target)", worst <= 1e-3);
    semihost_write0("selftest-fixed: q31 voltage law ");
    semihost_write_int(n);
    semihost_write0(" evaluations, worst error ");
    semihost_write_float((float)(worst * 1e6));
    semihost_write0(" uV\n");
}

int main(void)
{
    fx_rng_state = 20261213u;
    robot_case cases[3] = { { .kind = 0, .name = "rtt", .r = &wt_robot_rtt },
                            { .kind = 1, .name = "rr_planar", .r = &wt_robot_rr_planar },
                            { .kind = 2, .name = "pp_gantry", .r = &wt_robot_pp_gantry } };
    for (int i = 0; i < 3; ++i) {
        check("cfg built from the wt_robot", build(&cases[i]));
        ik_workspace(&cases[i]);
    }
    ik_edges(&cases[0], &cases[1]);
    const wt_robot *const robots[3] = { &wt_robot_rtt, &wt_robot_rr_planar, &wt_robot_pp_gantry };
    voltage(robots, 3);
#if defined(__ARM_FP)
    semihost_write0("selftest-fixed: built with FPU (Cortex-M4F)\n");
#else
    semihost_write0("selftest-fixed: built without FPU (soft float only at init)\n");
#endif
    semihost_write0(fails ? "selftest-fixed: FAILED\n" : "selftest-fixed: ok\n");
    return fails ? 1 : 0;
}
