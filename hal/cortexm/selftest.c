/* selftest.c — the on-target self-test image (make firmware-arm; run under
 * QEMU mps2-an386 by `make test`). It exercises the float core on the real
 * instruction set and FPU: validation and forward kinematics of the rtt preset
 * against its closed form x = -q3 sin q1, y = q3 cos q1, z = q2. Prints
 * "selftest: ok" and exits 0, or names the failing check and exits 1. */
#include <math.h>

#include "semihost.h"
#include "wt_kin.h"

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
    semihost_write0("selftest: fk worst error ");
    semihost_write_float(worst * 1e6f);
    semihost_write0(" um\n");
    semihost_write0(fails ? "selftest: FAILED\n" : "selftest: ok\n");
    return fails ? 1 : 0;
}
