#include "wt_robot.h"

#include <math.h>

static int finite_all(const float *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* Rigid: finite, last row (0 0 0 1), R orthonormal with det +1 to 1e-4. */
static int rigid(const float T[16])
{
    if (!finite_all(T, 16)) return 0;
    if (fabsf(T[12]) > 0.0f || fabsf(T[13]) > 0.0f || fabsf(T[14]) > 0.0f ||
        fabsf(T[15] - 1.0f) > 0.0f)
        return 0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            float s = 0.0f;
            for (int k = 0; k < 3; ++k) s += T[4 * k + a] * T[4 * k + b];
            if (fabsf(s - (a == b ? 1.0f : 0.0f)) > 1e-4f) return 0;
        }
    const float det = T[0] * (T[5] * T[10] - T[6] * T[9]) - T[1] * (T[4] * T[10] - T[6] * T[8]) +
                      T[2] * (T[4] * T[9] - T[5] * T[8]);
    return det > 0.0f;
}

/* A symmetric 3×3 (xx yy zz xy xz yz) is positive semi-definite iff ALL its
 * principal minors are >= 0 (the leading ones suffice only for definiteness:
 * diag(0, 1, 1) with yz = 2 passes them and is indefinite). tol is absolute,
 * scale the magnitude of the entries. */
static int sym3_psd(float xx, float yy, float zz, float xy, float xz, float yz, float tol, float scale)
{
    if (xx < -tol || yy < -tol || zz < -tol) return 0;
    const float t2 = tol * scale;
    if (xx * yy - xy * xy < -t2 || xx * zz - xz * xz < -t2 || yy * zz - yz * yz < -t2) return 0;
    const float det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
    return !(det < -t2 * scale);
}

/* Inertia about the COM (tensor elements). A real body's inertia is
 * I = tr(Σ)·1 − Σ with Σ = ∫ r rᵀ dm positive semi-definite, i.e.
 * Σ = ½ tr(I)·1 − I must be PSD: that is I PSD AND the triangle inequality
 * on the PRINCIPAL moments (the diagonal in arbitrary axes is not enough).
 * A body without mass has no inertia. Tolerance 1e-6 of the largest moment. */
static int inertial_ok(const wt_inertial *in)
{
    if (!isfinite(in->mass_kg) || !finite_all(in->com_m, 3) || !finite_all(in->inertia_kg_m2, 6))
        return 0;
    if (in->mass_kg < 0.0f) return 0;
    const float xx = in->inertia_kg_m2[0], yy = in->inertia_kg_m2[1], zz = in->inertia_kg_m2[2];
    const float xy = in->inertia_kg_m2[3], xz = in->inertia_kg_m2[4], yz = in->inertia_kg_m2[5];
    float scale = 0.0f;
    for (int k = 0; k < 6; ++k) scale = fmaxf(scale, fabsf(in->inertia_kg_m2[k]));
    if (!(in->mass_kg > 0.0f)) return !(scale > 0.0f);
    const float tol = 1e-6f * scale;
    if (!sym3_psd(xx, yy, zz, xy, xz, yz, tol, scale)) return 0;
    const float h = 0.5f * (xx + yy + zz);
    return sym3_psd(h - xx, h - yy, h - zz, -xy, -xz, -yz, tol, scale);
}

static int motor_ok(const wt_motor *m)
{
    const float *v = &m->R_ohm;
    if (!finite_all(v, (int)(sizeof(*m) / sizeof(float)))) return 0;
    if (m->L_H < 0.0f || m->kv < 0.0f || m->coulomb < 0.0f || m->rotor_inertia_kg_m2 < 0.0f ||
        m->encoder_cpr < 0.0f)
        return 0;
    if (!(fabsf(m->gear) > 0.0f)) return 1; /* no motor: the rest is unused */
    return m->R_ohm > 0.0f && m->kM_Nm_per_A > 0.0f && m->kw_V_s_per_rad > 0.0f &&
           m->supply_V > 0.0f;
}

wt_status wt_robot_validate(const wt_robot *r, int *bad_joint)
{
    int dummy;
    if (!bad_joint) bad_joint = &dummy;
    *bad_joint = -1;
    if (!r) return WT_E_ARG;
    if (r->n < 1 || r->n > WT_MAX_JOINTS) return WT_E_ARG;
    if (!finite_all(r->base, 16) || !finite_all(r->tool, 16) || !finite_all(r->work_origin, 16) ||
        !finite_all(r->gravity_m_s2, 3))
        return WT_E_NONFINITE;
    if (!rigid(r->base) || !rigid(r->tool) || !rigid(r->work_origin)) return WT_E_ARG;
    if (!inertial_ok(&r->torch) || !inertial_ok(&r->payload)) return WT_E_ARG;
    if (r->task_dim != 2 && r->task_dim != 3 && r->task_dim != 6) return WT_E_ARG;
    for (int k = 0; k < r->task_dim; ++k) {
        if (r->task_rows[k] > 5) return WT_E_ARG;
        for (int l = 0; l < k; ++l)
            if (r->task_rows[l] == r->task_rows[k]) return WT_E_ARG;
    }
    for (int i = 0; i < r->n; ++i) {
        const wt_joint *j = &r->j[i];
        *bad_joint = i;
        if (j->type != WT_JOINT_REVOLUTE && j->type != WT_JOINT_PRISMATIC) return WT_E_ARG;
        const float k[] = { j->a_m, j->alpha_rad, j->d_m, j->theta_offset_rad,
                            j->q_min, j->q_max, j->qd_max, j->q_home };
        if (!finite_all(k, (int)(sizeof(k) / sizeof(k[0])))) return WT_E_NONFINITE;
        if (!(j->q_min < j->q_max)) return WT_E_ARG;
        if (!(j->qd_max > 0.0f)) return WT_E_ARG;
        if (j->q_home < j->q_min || j->q_home > j->q_max) return WT_E_ARG;
        if (!inertial_ok(&j->link)) return WT_E_ARG;
        if (!motor_ok(&j->motor)) return WT_E_ARG;
    }
    *bad_joint = -1;
    return WT_OK;
}

int wt_robot_within_limits(const wt_robot *r, const float q[])
{
    for (int i = 0; i < r->n; ++i)
        if (!(q[i] >= r->j[i].q_min && q[i] <= r->j[i].q_max)) return 0;
    return 1;
}
