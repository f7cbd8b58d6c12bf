/* wt_drive_q31.c — the voltage law in fixed point (see wt_drive.h).
 * Integer arithmetic only: no float, no division (checked on the Cortex-M3
 * objects by hal/cortexm/backend.mk). */
#include "wt_drive.h"

/* Terms are clamped to ±2^40 in the u format (full scale 2^31): far beyond
 * any supply, and three of them cannot overflow int64. */
#define TERM_LIM ((int64_t)1 << 40)

/* m·x·2^−sh, rounded, clamped to ±TERM_LIM. */
static int64_t mulsh(q31_t m, q31_t x, int sh)
{
    const int64_t p = (int64_t)m * x; /* |p| <= 2^62 */
    int64_t v;
    if (sh >= 63) {
        v = 0; /* |p| / 2^63 < 1/2 */
    } else if (sh >= 0) {
        v = wt_q_rshift64(p, sh);
    } else {
        const int n = -sh;
        if (p == 0) return 0;
        if (n >= 40) return p > 0 ? TERM_LIM : -TERM_LIM;
        const int64_t lim = TERM_LIM >> n;
        if (p > lim) return TERM_LIM;
        if (p < -lim) return -TERM_LIM;
        v = p * ((int64_t)1 << n);
    }
    return v > TERM_LIM ? TERM_LIM : (v < -TERM_LIM ? -TERM_LIM : v);
}

wt_status wt_drive_voltage_q31(const wt_drive_cfg_q31 cfg[], int n, const q31_t tau[], const q31_t qd[],
                               q31_t u[], uint8_t saturated[])
{
    if (!cfg || !tau || !qd || !u || n < 1 || n > WT_MAX_JOINTS) return WT_E_ARG;
    for (int i = 0; i < n; ++i)
        if (cfg[i].supply < 1) return WT_E_ARG;
    for (int i = 0; i < n; ++i) {
        const wt_drive_cfg_q31 *c = &cfg[i];
        int64_t s; /* q̇/band clamped to [−1, 1], Q31 */
        if (c->pure_sign) {
            s = qd[i] > 0 ? INT32_MAX : (qd[i] < 0 ? -INT32_MAX : 0);
        } else {
            s = mulsh(c->f_m, qd[i], c->f_sh);
            s = s > INT32_MAX ? INT32_MAX : (s < -INT32_MAX ? -INT32_MAX : s);
        }
        const int64_t v = mulsh(c->a_m, tau[i], c->a_sh) + mulsh(c->b_m, qd[i], c->b_sh) +
                          mulsh(c->c_m, (q31_t)s, c->c_sh);
        uint8_t sat = 0u;
        q31_t out;
        if (v > c->supply) { out = c->supply; sat = 1u; }
        else if (v < -(int64_t)c->supply) { out = -c->supply; sat = 1u; }
        else out = (q31_t)v;
        u[i] = out;
        if (saturated) saturated[i] = sat;
    }
    return WT_OK;
}
