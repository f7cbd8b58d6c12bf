/* wt_dynref.c — see wt_dynref.h. Deliberately plain and separate from the
 * firmware: 4×4 DH products, explicit Jacobians, finite differences. */
#include "wt_dynref.h"

#include <math.h>
#include <string.h>

#include "wt_linalg.h"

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

static void dh(double a, double alpha, double d, double theta, double A[16])
{
    const double ct = cos(theta), st = sin(theta), ca = cos(alpha), sa = sin(alpha);
    const double T[16] = { ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st,
                           0, sa, ca, d, 0, 0, 0, 1 };
    memcpy(A, T, sizeof T);
}

void wt_ref_frames(const wt_robot *r, const double q[], double F[][16])
{
    for (int i = 0; i < 16; ++i) F[0][i] = r->base[i];
    for (int i = 0; i < r->n; ++i) {
        const wt_joint *j = &r->j[i];
        const int rev = j->type == WT_JOINT_REVOLUTE;
        double A[16];
        dh(j->a_m, j->alpha_rad, j->d_m + (rev ? 0.0 : q[i]), j->theta_offset_rad + (rev ? q[i] : 0.0), A);
        mul4(F[i], A, F[i + 1]);
    }
    double tool[16];
    for (int i = 0; i < 16; ++i) tool[i] = r->tool[i];
    mul4(F[r->n], tool, F[r->n + 1]);
}

typedef struct {
    int frame; /* 1..n */
    const wt_inertial *in;
} body_t;

static int bodies(const wt_robot *r, unsigned flags, body_t b[])
{
    int nb = 0;
    for (int i = 0; i < r->n; ++i) b[nb++] = (body_t){ i + 1, &r->j[i].link };
    if (flags & WT_DYN_EE) {
        b[nb++] = (body_t){ r->n, &r->torch };
        b[nb++] = (body_t){ r->n, &r->payload };
    }
    return nb;
}

static void com_world(const double F[16], const wt_inertial *in, double p[3])
{
    for (int k = 0; k < 3; ++k)
        p[k] = F[4 * k + 3] + F[4 * k] * in->com_m[0] + F[4 * k + 1] * in->com_m[1] + F[4 * k + 2] * in->com_m[2];
}

void wt_ref_mass(const wt_robot *r, unsigned flags, const double q[], double M[])
{
    const int n = r->n;
    double F[WT_MAX_JOINTS + 2][16];
    wt_ref_frames(r, q, F);
    body_t b[WT_MAX_JOINTS + 2];
    const int nb = bodies(r, flags, b);
    memset(M, 0, sizeof(double) * (size_t)(n * n));
    for (int k = 0; k < nb; ++k) {
        const double *Fk = F[b[k].frame];
        const wt_inertial *in = b[k].in;
        double p[3];
        com_world(Fk, in, p);
        /* world inertia about the COM: R I Rᵀ */
        const float *I6 = in->inertia_kg_m2;
        const double Ib[9] = { I6[0], I6[3], I6[4], I6[3], I6[1], I6[5], I6[4], I6[5], I6[2] };
        double Iw[9];
        for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) {
                double s = 0;
                for (int u = 0; u < 3; ++u)
                    for (int v = 0; v < 3; ++v) s += Fk[4 * a + u] * Ib[3 * u + v] * Fk[4 * c + v];
                Iw[3 * a + c] = s;
            }
        double Jv[3][WT_MAX_JOINTS] = { { 0 } }, Jw[3][WT_MAX_JOINTS] = { { 0 } };
        for (int j = 0; j < b[k].frame; ++j) {
            const double z[3] = { F[j][2], F[j][6], F[j][10] };
            if (r->j[j].type == WT_JOINT_REVOLUTE) {
                const double d[3] = { p[0] - F[j][3], p[1] - F[j][7], p[2] - F[j][11] };
                Jv[0][j] = z[1] * d[2] - z[2] * d[1];
                Jv[1][j] = z[2] * d[0] - z[0] * d[2];
                Jv[2][j] = z[0] * d[1] - z[1] * d[0];
                for (int a = 0; a < 3; ++a) Jw[a][j] = z[a];
            } else {
                for (int a = 0; a < 3; ++a) Jv[a][j] = z[a];
            }
        }
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                double s = 0;
                for (int a = 0; a < 3; ++a) s += in->mass_kg * Jv[a][i] * Jv[a][j];
                for (int a = 0; a < 3; ++a)
                    for (int c = 0; c < 3; ++c) s += Jw[a][i] * Iw[3 * a + c] * Jw[c][j];
                M[i * n + j] += s;
            }
    }
    if (flags & WT_DYN_ROTOR)
        for (int i = 0; i < n; ++i) {
            const double g = r->j[i].motor.gear;
            M[i * n + i] += g * g * r->j[i].motor.rotor_inertia_kg_m2;
        }
}

double wt_ref_potential(const wt_robot *r, unsigned flags, const double q[])
{
    double F[WT_MAX_JOINTS + 2][16];
    wt_ref_frames(r, q, F);
    body_t b[WT_MAX_JOINTS + 2];
    const int nb = bodies(r, flags, b);
    double V = 0;
    for (int k = 0; k < nb; ++k) {
        double p[3];
        com_world(F[b[k].frame], b[k].in, p);
        for (int a = 0; a < 3; ++a) V -= (double)b[k].in->mass_kg * (double)r->gravity_m_s2[a] * p[a];
    }
    return V;
}

void wt_ref_gravity_fd(const wt_robot *r, unsigned flags, const double q[], double h, double g[])
{
    double qq[WT_MAX_JOINTS];
    for (int i = 0; i < r->n; ++i) {
        memcpy(qq, q, sizeof(double) * r->n);
        qq[i] = q[i] + h;
        const double vp = wt_ref_potential(r, flags, qq);
        qq[i] = q[i] - h;
        const double vm = wt_ref_potential(r, flags, qq);
        g[i] = (vp - vm) / (2 * h);
    }
}

void wt_ref_coriolis_fd(const wt_robot *r, unsigned flags, const double q[], const double qd[],
                        double h, double c[])
{
    const int n = r->n;
    double dM[WT_MAX_JOINTS][WT_MAX_JOINTS * WT_MAX_JOINTS]; /* dM[k] = ∂M/∂q_k */
    double qq[WT_MAX_JOINTS], Mp[36], Mm[36];
    for (int k = 0; k < n; ++k) {
        memcpy(qq, q, sizeof(double) * n);
        qq[k] = q[k] + h;
        wt_ref_mass(r, flags, qq, Mp);
        qq[k] = q[k] - h;
        wt_ref_mass(r, flags, qq, Mm);
        for (int e = 0; e < n * n; ++e) dM[k][e] = (Mp[e] - Mm[e]) / (2 * h);
    }
    for (int i = 0; i < n; ++i) {
        double s = 0;
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                s += (dM[k][i * n + j] - 0.5 * dM[i][j * n + k]) * qd[j] * qd[k];
        c[i] = s;
    }
}

/* ---------------------------------------------------------------- plant */

int wt_plant_init(wt_plant *p, const wt_robot *r, const double q0[], const double qd0[])
{
    memset(p, 0, sizeof *p);
    p->r = r;
    p->n = r->n;
    if (wt_dyn_model_init_f64(&p->model, r, WT_DYN_TRUE) != WT_OK) return -1;
    for (int i = 0; i < r->n; ++i) {
        p->q[i] = q0[i];
        p->qd[i] = qd0 ? qd0[i] : 0.0;
    }
    return 0;
}

void wt_plant_hold_gravity(wt_plant *p)
{
    double g[WT_MAX_JOINTS];
    wt_dyn_gravity_f64(&p->model, p->q, g);
    for (int i = 0; i < p->n; ++i) {
        const wt_motor *m = &p->r->j[i].motor;
        p->i_A[i] = g[i] / ((double)m->gear * m->kM_Nm_per_A);
    }
}

static double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

/* State s = (q, q̇, i); ds/dt. */
static int deriv(wt_plant *p, const double *s, const double u[], double *ds)
{
    const int n = p->n;
    const double *q = s, *qd = s + n, *cur = s + 2 * n;
    double M[36], h[WT_MAX_JOINTS], rhs[WT_MAX_JOINTS], qdd[WT_MAX_JOINTS];
    if (wt_dyn_mass_f64(&p->model, q, M) != WT_OK) return -1;
    if (wt_dyn_rnea_f64(&p->model, q, qd, NULL, h) != WT_OK) return -1; /* c + G */
    for (int i = 0; i < n; ++i) {
        const wt_motor *m = &p->r->j[i].motor;
        const double tau_m = (double)m->gear * m->kM_Nm_per_A * cur[i];
        const double tau_f = (double)m->kv * qd[i] + (double)m->coulomb * sgn(qd[i]);
        rhs[i] = tau_m - tau_f + p->tau_ext[i] - h[i];
    }
    if (wt_chol_solve_f64(M, n, rhs, qdd) != WT_OK) return -1;
    for (int i = 0; i < n; ++i) {
        const wt_motor *m = &p->r->j[i].motor;
        ds[i] = qd[i];
        ds[n + i] = qdd[i];
        p->qdd[i] = qdd[i];
        ds[2 * n + i] = (u[i] - (double)m->R_ohm * cur[i] - (double)m->kw_V_s_per_rad * m->gear * qd[i]) /
                        (double)m->L_H;
    }
    return 0;
}

int wt_plant_run(wt_plant *p, const double u_V[], double T, int sub)
{
    const int n = p->n, ns = 3 * n;
    const double h = T / sub;
    double s[18], k1[18], k2[18], k3[18], k4[18], tmp[18];
    for (int i = 0; i < n; ++i) {
        s[i] = p->q[i];
        s[n + i] = p->qd[i];
        s[2 * n + i] = p->i_A[i];
        if (!(p->r->j[i].motor.L_H > 0.0f)) return -1; /* the plant needs L > 0 */
    }
    for (int step = 0; step < sub; ++step) {
        if (deriv(p, s, u_V, k1)) return -1;
        for (int e = 0; e < ns; ++e) tmp[e] = s[e] + 0.5 * h * k1[e];
        if (deriv(p, tmp, u_V, k2)) return -1;
        for (int e = 0; e < ns; ++e) tmp[e] = s[e] + 0.5 * h * k2[e];
        if (deriv(p, tmp, u_V, k3)) return -1;
        for (int e = 0; e < ns; ++e) tmp[e] = s[e] + h * k3[e];
        if (deriv(p, tmp, u_V, k4)) return -1;
        for (int e = 0; e < ns; ++e) {
            s[e] += h / 6.0 * (k1[e] + 2 * k2[e] + 2 * k3[e] + k4[e]);
            if (!isfinite(s[e])) return -1;
        }
    }
    for (int i = 0; i < n; ++i) {
        p->q[i] = s[i];
        p->qd[i] = s[n + i];
        p->i_A[i] = s[2 * n + i];
    }
    p->t_s += T;
    return 0;
}
