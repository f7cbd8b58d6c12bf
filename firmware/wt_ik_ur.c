/* wt_ik_ur.c — the closed-form IK of the UR arm family (wt_ik_ur.h). */
#include "wt_ik_ur.h"

#include <math.h>
#include <stddef.h>

#include "wt_linalg.h"

#define PI_F 3.14159265358979f
#define TWO_PI_F 6.28318530717959f

typedef struct {
    float R[9], p[3];
} rigid;

static void rigid_mul(const rigid *a, const rigid *b, rigid *c)
{
    rigid t;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
            t.R[3 * i + j] = a->R[3 * i] * b->R[j] + a->R[3 * i + 1] * b->R[3 + j] + a->R[3 * i + 2] * b->R[6 + j];
        t.p[i] = a->R[3 * i] * b->p[0] + a->R[3 * i + 1] * b->p[1] + a->R[3 * i + 2] * b->p[2] + a->p[i];
    }
    *c = t;
}

static void rigid_inv(const rigid *a, rigid *b)
{
    rigid t;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) t.R[3 * i + j] = a->R[3 * j + i];
    for (int i = 0; i < 3; ++i) t.p[i] = -(t.R[3 * i] * a->p[0] + t.R[3 * i + 1] * a->p[1] + t.R[3 * i + 2] * a->p[2]);
    *b = t;
}

/* Rot_z(θ)·Trans_z(d)·Trans_x(a)·Rot_x(α) (wt_robot.h) */
static void dh(float th, float d, float a, float ca, float sa, rigid *o)
{
    float st, ct;
    wt_sincos_f32(th, &st, &ct);
    const float R[9] = { ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0f, sa, ca };
    for (int i = 0; i < 9; ++i) o->R[i] = R[i];
    o->p[0] = a * ct;
    o->p[1] = a * st;
    o->p[2] = d;
}

static float wrap_pi(float x)
{
    x = remainderf(x, TWO_PI_F);
    return x <= -PI_F ? x + TWO_PI_F : x;
}

/* acos/asin argument within rounding of ±1 is taken as ±1; beyond: none */
static int unit_arg(float *x)
{
    if (!(fabsf(*x) <= 1.0f + 1e-5f)) return 0;
    if (*x > 1.0f) *x = 1.0f;
    if (*x < -1.0f) *x = -1.0f;
    return 1;
}

static int near(float x, float v, float tol) { return fabsf(x - v) <= tol; }

int wt_ik_ur_solve_f32(const wt_ik_ur *u, const wt_kin_model_f32 *k, const float T[16], const float q_seed[6],
                       float q[8][6])
{
    if (!u || !u->ok || !k || !T || !q) return 0;
    /* the flange in frame 0: F = base⁻¹ · T · tool⁻¹ */
    rigid B, Tt, Tl, F;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            B.R[3 * i + j] = k->Rb[3 * i + j];
            Tl.R[3 * i + j] = k->Rt[3 * i + j];
            Tt.R[3 * i + j] = T[4 * i + j];
        }
        B.p[i] = k->pb[i];
        Tl.p[i] = k->pt[i];
        Tt.p[i] = T[4 * i + 3];
    }
    rigid Bi, Tli;
    rigid_inv(&B, &Bi);
    rigid_inv(&Tl, &Tli);
    rigid_mul(&Bi, &Tt, &F);
    rigid_mul(&F, &Tli, &F);
    const float *R = F.R, *p = F.p;
    const float ax = R[2], ay = R[5], az = R[8];
    (void)az;
    const float p5x = p[0] - u->d6 * ax, p5y = p[1] - u->d6 * ay;
    const float r5 = sqrtf(p5x * p5x + p5y * p5y);
    if (!(r5 > 1e-6f) || !(fabsf(u->doff) <= r5)) return 0; /* the wrist centre on the base axis / too close */
    const float phi = atan2f(p5y, p5x), ash = asinf(u->doff / r5);
    int cnt = 0;
    for (int i1 = 0; i1 < 2; ++i1) {
        const float t1 = i1 ? phi + PI_F - ash : phi + ash;
        float s1, c1;
        wt_sincos_f32(t1, &s1, &c1);
        float c5 = ((p[0] * s1 - p[1] * c1) - u->doff) / u->d6;
        if (!unit_arg(&c5)) continue;
        const float a5 = acosf(c5);
        for (int i5 = 0; i5 < 2; ++i5) {
            const float t5 = i5 ? -a5 : a5;
            const float s5 = sinf(t5);
            float t6;
            const float nz = R[0] * s1 - R[3] * c1, sz = R[1] * s1 - R[4] * c1;
            if (fabsf(s5) < 1e-6f) t6 = q_seed ? q_seed[5] + u->th0[5] : u->th0[5]; /* free at the singularity */
            else t6 = atan2f(-sz / s5, nz / s5);
            /* frame 4 in frame 1: T01⁻¹ · F · (T45 · T56)⁻¹ */
            rigid T01, T45, T56, T46, T46i, T01i, T14;
            dh(t1, u->d1, k->a[0], k->ca[0], k->sa[0], &T01);
            dh(t5, u->d5, k->a[4], k->ca[4], k->sa[4], &T45);
            dh(t6, k->d0[5], k->a[5], k->ca[5], k->sa[5], &T56);
            rigid_mul(&T45, &T56, &T46);
            rigid_inv(&T46, &T46i);
            rigid_inv(&T01, &T01i);
            rigid_mul(&T01i, &F, &T14);
            rigid_mul(&T14, &T46i, &T14);
            const float x = T14.p[0], y = T14.p[1];
            const float t234 = atan2f(T14.R[3], T14.R[0]);
            float c3 = (x * x + y * y - u->a2 * u->a2 - u->a3 * u->a3) / (2.0f * u->a2 * u->a3);
            if (!unit_arg(&c3)) continue;
            const float a3 = acosf(c3);
            for (int i3 = 0; i3 < 2; ++i3) {
                const float t3 = i3 ? -a3 : a3;
                const float s3 = sinf(t3);
                const float t2 = atan2f(y, x) - atan2f(u->a3 * s3, u->a2 + u->a3 * c3);
                const float t4 = t234 - t2 - t3;
                const float th[6] = { t1, t2, t3, t4, t5, t6 };
                for (int j = 0; j < 6; ++j) q[cnt][j] = wrap_pi(th[j] - u->th0[j]);
                ++cnt;
            }
        }
    }
    return cnt;
}

wt_status wt_ik_ur_recognise(const wt_robot *r, wt_ik_ur *u)
{
    if (!u) return WT_E_ARG;
    u->ok = 0;
    if (!r || r->n != 6) return WT_E_ARG;
    static const float twist[6] = { PI_F / 2, 0.0f, 0.0f, PI_F / 2, -PI_F / 2, 0.0f };
    for (int j = 0; j < 6; ++j) {
        const wt_joint *jj = &r->j[j];
        if (jj->type != WT_JOINT_REVOLUTE || !near(jj->alpha_rad, twist[j], 1e-6f)) return WT_E_ARG;
        if ((j == 0 || j >= 3) && !near(jj->a_m, 0.0f, 1e-9f)) return WT_E_ARG;
    }
    if (!(fabsf(r->j[1].a_m) > 1e-4f) || !(fabsf(r->j[2].a_m) > 1e-4f) || !(fabsf(r->j[5].d_m) > 1e-4f))
        return WT_E_ARG;
    wt_ik_ur c;
    c.ok = 1;
    c.d1 = r->j[0].d_m;
    c.a2 = r->j[1].a_m;
    c.a3 = r->j[2].a_m;
    c.doff = r->j[1].d_m + r->j[2].d_m + r->j[3].d_m;
    c.d5 = r->j[4].d_m;
    c.d6 = r->j[5].d_m;
    for (int j = 0; j < 6; ++j) c.th0[j] = r->j[j].theta_offset_rad;
    *u = c;
    return WT_OK;
}

wt_status wt_ik_ur_init(const wt_robot *r, wt_ik_ur *u)
{
    wt_ik_ur c;
    const wt_status st = wt_ik_ur_recognise(r, &c);
    if (u) u->ok = 0;
    if (st != WT_OK || !u) return WT_E_ARG;
    /* verified: each sample pose is reproduced by one of the answers */
    wt_kin_model_f32 k;
    if (wt_kin_model_init_f32(&k, r) != WT_OK) return WT_E_ARG;
    static const float qs[4][6] = { { 0.3f, -1.1f, 1.4f, -0.7f, 1.2f, 0.4f },
                                    { -2.1f, -0.4f, -1.9f, 2.2f, -0.8f, -2.5f },
                                    { 1.7f, -2.6f, 0.6f, 0.9f, 2.0f, 1.1f },
                                    { -0.6f, 0.8f, 2.3f, -1.6f, -1.9f, 2.9f } };
    for (int s = 0; s < 4; ++s) {
        float T[16], sol[8][6];
        if (wt_kin_fk_f32(&k, qs[s], T) != WT_OK) return WT_E_ARG;
        const int m = wt_ik_ur_solve_f32(&c, &k, T, qs[s], sol);
        int hit = 0;
        for (int i = 0; i < m && !hit; ++i) {
            float Ti[16];
            if (wt_kin_fk_f32(&k, sol[i], Ti) != WT_OK) return WT_E_ARG;
            hit = 1;
            for (int e = 0; e < 12; ++e)
                if (!(fabsf(Ti[e] - T[e]) <= 1e-4f)) hit = 0;
        }
        if (!hit) return WT_E_ARG;
    }
    *u = c;
    return WT_OK;
}
