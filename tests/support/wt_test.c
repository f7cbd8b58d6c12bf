#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "wt_test.h"

void wt_rng_seed(wt_rng *g, uint64_t seed) { g->s = seed; }

uint64_t wt_rng_u64(wt_rng *g)
{
    uint64_t z = (g->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double wt_rng_uniform(wt_rng *g, double lo, double hi)
{
    return lo + (hi - lo) * ((double)(wt_rng_u64(g) >> 11) * (1.0 / 9007199254740992.0));
}

void wt_test_preset(const char *name, wt_robot_desc *d)
{
    char err[512];
    if (wt_robot_preset(name, d, err, sizeof err) != 0) fail_msg("preset %s: %s", name, err);
}

void wt_test_tilted_rtt(wt_robot_desc *d)
{
    wt_test_preset("rtt", d);
    d->robot.gravity_m_s2[0] = -9.81f;
    d->robot.gravity_m_s2[1] = 0;
    d->robot.gravity_m_s2[2] = 0;
    d->robot.j[0].link.com_m[0] = 0.1f;
    snprintf(d->name, sizeof d->name, "rtt-tilt");
}

static void mul4(const double A[16], const double B[16], double C[16])
{
    double t[16];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += A[4 * r + k] * B[4 * k + c];
            t[4 * r + c] = s;
        }
    memcpy(C, t, sizeof t);
}

/* Rot_z(θ)·Trans_z(d)·Trans_x(a)·Rot_x(α), multiplied out factor by factor. */
static void dh_ref(double a, double alpha, double d, double theta, double A[16])
{
    const double Rz[16] = { cos(theta), -sin(theta), 0, 0, sin(theta), cos(theta), 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    const double Tz[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, d, 0, 0, 0, 1 };
    const double Tx[16] = { 1, 0, 0, a, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
    const double Rx[16] = { 1, 0, 0, 0, 0, cos(alpha), -sin(alpha), 0, 0, sin(alpha), cos(alpha), 0, 0, 0, 0, 1 };
    mul4(Rz, Tz, A);
    mul4(A, Tx, A);
    mul4(A, Rx, A);
}

void wt_ref_fk(const wt_robot *r, const double q[], double T[16])
{
    for (int i = 0; i < 16; ++i) T[i] = r->base[i];
    for (int i = 0; i < r->n; ++i) {
        const wt_joint *j = &r->j[i];
        double A[16];
        const int rev = j->type == WT_JOINT_REVOLUTE;
        dh_ref(j->a_m, j->alpha_rad, j->d_m + (rev ? 0.0 : q[i]), j->theta_offset_rad + (rev ? q[i] : 0.0), A);
        mul4(T, A, T);
    }
    double tool[16];
    for (int i = 0; i < 16; ++i) tool[i] = r->tool[i];
    mul4(T, tool, T);
}

double wt_max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) {
        const double d = fabs(a[i] - b[i]);
        if (!(d <= m)) m = d; /* NaN propagates as a failure */
    }
    return m;
}
