/* fxref.h — on-target double-precision references for the fixed-point
 * self-test and benchmark (soft-float double on the M3, libm sin/cos): an
 * independent DH chain written from wt_robot.h's formula, conversions
 * double <-> Q31 and a small PRNG. Header-only, test images only. */
#ifndef WT_FXREF_H
#define WT_FXREF_H

#include <math.h>
#include <stdint.h>

#include "wt_q.h"
#include "wt_robot.h"

/* xorshift32, seeded explicitly by each image */
static uint32_t fx_rng_state = 2463534242u;
static inline uint32_t fx_rng(void)
{
    uint32_t x = fx_rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return fx_rng_state = x;
}
static inline double fx_uniform(double lo, double hi) { return lo + (hi - lo) * ((double)fx_rng() / 4294967296.0); }

static inline void fx_mul4(const double A[16], const double B[16], double C[16])
{
    double t[16];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            double s = 0.0;
            for (int k = 0; k < 4; ++k) s += A[4 * r + k] * B[4 * k + c];
            t[4 * r + c] = s;
        }
    for (int i = 0; i < 16; ++i) C[i] = t[i];
}

/* TCP position of the chain in double: base · Π Rz(θ)Tz(d)Tx(a)Rx(α) · tool */
static inline void fx_ref_pos(const wt_robot *r, const double q[], double p[3])
{
    double T[16], A[16];
    for (int i = 0; i < 16; ++i) T[i] = (double)r->base[i];
    for (int i = 0; i < r->n; ++i) {
        const wt_joint *j = &r->j[i];
        const int rev = j->type == WT_JOINT_REVOLUTE;
        const double th = (double)j->theta_offset_rad + (rev ? q[i] : 0.0);
        const double d = (double)j->d_m + (rev ? 0.0 : q[i]);
        const double ct = cos(th), st = sin(th), ca = cos((double)j->alpha_rad), sa = sin((double)j->alpha_rad);
        const double a = (double)j->a_m;
        const double D[16] = { ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1 };
        for (int k = 0; k < 16; ++k) A[k] = D[k];
        fx_mul4(T, A, T);
    }
    for (int i = 0; i < 16; ++i) A[i] = (double)r->tool[i];
    fx_mul4(T, A, T);
    p[0] = T[3];
    p[1] = T[7];
    p[2] = T[11];
}

/* double -> Q31 with exponent e (round half away from zero, saturate) */
static inline q31_t fx_to_q31(double x, int e)
{
    const double v = ldexp(x, 31 - e);
    const double r = v < 0 ? -floor(-v + 0.5) : floor(v + 0.5);
    return r >= 2147483647.0 ? INT32_MAX : (r <= -2147483648.0 ? INT32_MIN : (q31_t)r);
}
static inline double fx_from_q31(q31_t x, int e) { return ldexp((double)x, e - 31); }

#define FX_PI 3.14159265358979323846
static inline q31_t fx_rad_to_q31(double x)
{
    double t = remainder(x, 2 * FX_PI) / FX_PI;
    double r = floor(t * 2147483648.0 + 0.5);
    if (r >= 2147483648.0) r -= 4294967296.0;
    return (q31_t)r;
}
static inline double fx_q31_to_rad(q31_t x) { return (double)x * (FX_PI / 2147483648.0); }

#endif
