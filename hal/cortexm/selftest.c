/* selftest.c — the on-target self-test image (make firmware-arm; run under
 * QEMU mps2-an386 by `make test`). It exercises the float core on the real
 * instruction set and FPU: validation and forward kinematics of the rtt preset
 * against its closed form x = -q3 sin q1, y = q3 cos q1, z = q2, and inverse
 * kinematics: the robust solver to a reachable point in metres (checked by FK
 * and the closed form q1 = atan2(-x, y), q3 = sqrt(x² + y²), q2 = z), a
 * warm-started tracking solve, and the paper's §3.2 example (unit-free,
 * limits ignored). Prints "selftest: ok" and exits 0, or names the failing
 * check and exits 1. */
#include <math.h>

#include "semihost.h"
#include "wt_ik.h"
#include "wt_kin.h"
#include "wt_linalg.h"

extern const wt_robot wt_robot_rtt;

static int fails;

static void check(const char *what, int ok)
{
    if (!ok) {
        semihost_write0("selftest FAIL: ");
        semihost_write0(what);
        semihost_write0("\n");
        ++fails;
    }
}

int main(void)
{
    const wt_robot *r = &wt_robot_rtt;
    int bad = 0;
    check("rtt validates", wt_robot_validate(r, &bad) == WT_OK);
    static const float qs[][3] = { { 0.0f, 0.4f, 0.6f }, { -0.29146f, 0.12f, 0.1044f },
                                   { 2.356f, 0.9f, 0.7071f }, { -3.0f, 0.05f, 1.0f } };
    float worst = 0.0f;
    for (unsigned k = 0; k < sizeof qs / sizeof qs[0]; ++k) {
        float T[16];
        check("fk status", wt_fk_f32(r, qs[k], T) == WT_OK);
        const float x = -qs[k][2] * sinf(qs[k][0]), y = qs[k][2] * cosf(qs[k][0]), z = qs[k][1];
        const float e = fabsf(T[3] - x) + fabsf(T[7] - y) + fabsf(T[11] - z);
        if (e > worst) worst = e;
    }
    check("fk matches closed form to 1e-6 m", worst < 1e-6f);
    const float qnan[3] = { 0.0f, NAN, 0.5f };
    float T[16];
    check("NaN joint rejected", wt_fk_f32(r, qnan, T) == WT_E_NONFINITE);

    /* IK: robust solver from home to (-0.25, 0.55, 0.6) m */
    wt_ik_config cfg;
    wt_ik_default_config(&cfg);
    float Tt[16], Tq[16];
    wt_tf_identity_f32(Tt);
    Tt[3] = -0.25f; Tt[7] = 0.55f; Tt[11] = 0.6f;
    const float home[3] = { r->j[0].q_home, r->j[1].q_home, r->j[2].q_home };
    wt_ik_result res;
    check("dls converges", wt_ik_dls_f32(r, &cfg.dls, Tt, home, &res, 0, 0) == WT_OK);
    check("dls answer in limits", res.in_limits == 1);
    check("fk of the answer", wt_fk_f32(r, res.q, Tq) == WT_OK);
    const float ik_err = fabsf(Tq[3] - Tt[3]) + fabsf(Tq[7] - Tt[7]) + fabsf(Tq[11] - Tt[11]);
    check("dls answer within 2e-5 m (tolerance 1e-5 m per norm)", ik_err < 2e-5f);
    check("dls matches the closed form", fabsf(res.q[0] - atan2f(0.25f, 0.55f)) < 1e-4f &&
                                             fabsf(res.q[1] - 0.6f) < 1e-5f &&
                                             fabsf(res.q[2] - sqrtf(0.25f * 0.25f + 0.55f * 0.55f)) < 1e-5f);
    const int dls_iters = res.iterations;
    /* a control-cycle style warm start: 2 mm further, 3 iterations at most */
    wt_ik_config trk;
    wt_ik_tracking_config(&trk, 3);
    Tt[3] += 0.002f;
    const float q_prev[3] = { res.q[0], res.q[1], res.q[2] };
    check("tracking step converges within 3 iterations", wt_ik_dls_f32(r, &trk.dls, Tt, q_prev, &res, 0, 0) == WT_OK);
    /* the paper's §3.2: from (0, 0, 50) to (30, 100, 120), unit-free */
    float Tp[16], tr[8][WT_MAX_JOINTS];
    wt_tf_identity_f32(Tp);
    Tp[3] = 30.0f; Tp[7] = 100.0f; Tp[11] = 120.0f;
    const float q50[3] = { 0.0f, 0.0f, 50.0f }, q00[3] = { 0.0f, 0.0f, 0.0f };
    check("paper method converges", wt_ik_paper_f32(r, &cfg.paper, Tp, q50, &res, tr, 8) == WT_OK);
    check("paper q(1) = (-0.600, 120, 100.00)", fabsf(tr[0][0] + 0.6f) < 1e-3f && fabsf(tr[0][2] - 100.0f) < 1e-2f);
    check("paper q(2) = (-0.283, 120, 99.47)", fabsf(tr[1][0] + 0.283f) < 1e-3f && fabsf(tr[1][2] - 99.47f) < 1e-2f);
    check("paper converged (-0.29146, 120, 104.4031)", fabsf(res.q[0] + 0.29146f) < 1e-5f &&
                                                           fabsf(res.q[1] - 120.0f) < 1e-4f &&
                                                           fabsf(res.q[2] - 104.4031f) < 1e-3f);
    check("paper singular start reported", wt_ik_paper_f32(r, &cfg.paper, Tp, q00, &res, 0, 0) == WT_E_SINGULAR);
    semihost_write0("selftest: ik error ");
    semihost_write_float(ik_err * 1e6f);
    semihost_write0(" um after ");
    semihost_write_int(dls_iters);
    semihost_write0(" iterations\n");
    semihost_write0("selftest: fk worst error ");
    semihost_write_float(worst * 1e6f);
    semihost_write0(" um\n");
    semihost_write0(fails ? "selftest: FAILED\n" : "selftest: ok\n");
    return fails ? 1 : 0;
}
