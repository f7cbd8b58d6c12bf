/* robotfile.c — the robot file reader; format in docs/robot-file.md. */
#include "robotfile.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "textfile.h"
#include "wt_linalg.h"

/* Generated from the files in robots/ by the Makefile (build/gen/presets.c). */
extern const char *const wt_robot_preset_texts[];

#define MAX_TOK 12

typedef struct {
    const char *fname;
    int line;
    char *err;
    size_t errlen;
} ctx_t;

static int fail(ctx_t *c, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->err && c->errlen) snprintf(c->err, c->errlen, "%s:%d: %s", c->fname, c->line, msg);
    return -1;
}

/* The values of a key, each a quantity of kind k[i] (NULL: all plain numbers;
 * a bare number is SI), and within float's range (the firmware's type). */
static int nums_q(ctx_t *c, char **tok, int ntok, int want, const char *what, const wt_qty *k, double *v)
{
    if (ntok - 1 != want)
        return fail(c, "'%s' expects %d value%s (%s), got %d", tok[0], want, want == 1 ? "" : "s",
                    what, ntok - 1);
    for (int i = 0; i < want; ++i) {
        const wt_qty q = k ? k[i] : WT_Q_NONE;
        const int r = wt_parse_quantity(tok[i + 1], q, 1.0, &v[i]);
        if (r == WT_NUM_RANGE) return fail(c, "'%s' value %d is not a finite number: '%s'", tok[0], i + 1, tok[i + 1]);
        if (r == WT_NUM_UNIT) {
            if (q == WT_Q_NONE) return fail(c, "'%s' value %d: '%s' takes no unit (%s)", tok[0], i + 1, tok[i + 1], what);
            return fail(c, "'%s' value %d: '%s' is not in a unit of %s (%s)", tok[0], i + 1, tok[i + 1], wt_qty_name(q),
                        wt_qty_units(q));
        }
        if (r) return fail(c, "'%s' value %d is not a number: '%s'", tok[0], i + 1, tok[i + 1]);
        if (fabs(v[i]) > FLT_MAX)
            return fail(c, "'%s' value %d is out of range: '%s' does not fit a float (|v| <= %g)", tok[0], i + 1,
                        tok[i + 1], (double)FLT_MAX);
    }
    return 0;
}

static int nums(ctx_t *c, char **tok, int ntok, int want, const char *what, double *v)
{
    return nums_q(c, tok, ntok, want, what, NULL, v);
}

/* A joint's position (rad | m by its type) and speed kinds. */
static wt_qty pos_kind(const wt_joint *j) { return j->type == WT_JOINT_REVOLUTE ? WT_Q_ANGLE : WT_Q_LENGTH; }
static wt_qty vel_kind(const wt_joint *j) { return j->type == WT_JOINT_REVOLUTE ? WT_Q_ANGULAR_SPEED : WT_Q_SPEED; }

static const wt_qty K_POSE[6] = { WT_Q_LENGTH, WT_Q_LENGTH, WT_Q_LENGTH, WT_Q_ANGLE, WT_Q_ANGLE, WT_Q_ANGLE };
static const wt_qty K_XYZ[3] = { WT_Q_LENGTH, WT_Q_LENGTH, WT_Q_LENGTH };
static const wt_qty K_DH[4] = { WT_Q_LENGTH, WT_Q_ANGLE, WT_Q_LENGTH, WT_Q_ANGLE };

/* A physical inertia about the COM: positive semi-definite and the triangle
 * inequality on the principal moments (docs/robot-file.md). Same tolerance as
 * wt_robot_validate: 1e-6 of the largest entry. */
static int inertia_check(ctx_t *c, const char *key, const double v[6])
{
    const double A[9] = { v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2] };
    double w[3], scale = 0;
    for (int k = 0; k < 6; ++k) scale = fmax(scale, fabs(v[k]));
    wt_sym_eig_f64(A, 3, w); /* ascending */
    const double tol = 1e-6 * scale;
    if (w[0] < -tol)
        return fail(c, "'%s' is not positive semi-definite (principal moments %g %g %g kg m^2)", key, w[0],
                    w[1], w[2]);
    if (w[2] > w[0] + w[1] + tol)
        return fail(c, "'%s' violates the triangle inequality: principal moment %g exceeds the sum of the "
                       "other two (%g + %g); no body has that inertia", key, w[2], w[0], w[1]);
    return 0;
}

static int nonzero6(const float v[6])
{
    for (int k = 0; k < 6; ++k)
        if (fabsf(v[k]) > 0.0f) return 1;
    return 0;
}

static void pose_to_tf(const double v[6], float T[16])
{
    double Td[16];
    wt_tf_from_pose_f64(v, v + 3, Td);
    for (int i = 0; i < 16; ++i) T[i] = (float)Td[i];
}

static void set_defaults(wt_robot_desc *d)
{
    memset(d, 0, sizeof *d);
    wt_tf_identity_f32(d->robot.base);
    wt_tf_identity_f32(d->robot.tool);
    wt_tf_identity_f32(d->robot.work_origin);
    d->robot.gravity_m_s2[2] = -9.81f;
}

typedef enum { K_ROBOT, K_JOINT } scope_t;

int wt_robotfile_parse(const char *text, const char *fname, wt_robot_desc *out, char *err,
                       size_t errlen)
{
    ctx_t c = { fname ? fname : "<robot>", 0, err, errlen };
    if (!text || !out) return fail(&c, "no input");
    set_defaults(out);
    wt_robot *r = &out->robot;
    int have_name = 0, have_task = 0, nj = 0, tool_sym = -1;
    unsigned seen_j = 0; /* bit per joint key for the current joint */
    unsigned seen_r = 0; /* bit per robot key */
    enum { JK_DH = 1, JK_LIM = 2, JK_VEL = 4, JK_HOME = 8, JK_MASS = 16, JK_COM = 32,
           JK_INER = 64, JK_MOTOR = 128, JK_FRIC = 256, JK_ROTOR = 512, JK_SUPPLY = 1024,
           JK_ENC = 2048 };
    unsigned home_set = 0;
    int iner_line[WT_MAX_JOINTS] = { 0 }, ee_iner_line[2] = { 0, 0 };
    const char *p = text;
    while (*p) {
        char line[512];
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        ++c.line;
        if (len >= sizeof line) return fail(&c, "line longer than %zu characters", sizeof line - 1);
        memcpy(line, p, len);
        line[len] = '\0';
        p += len + (nl ? 1 : 0);
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        char *tok[MAX_TOK + 1];
        int ntok = 0;
        for (char *s = strtok(line, " \t\r"); s; s = strtok(NULL, " \t\r")) {
            if (ntok == MAX_TOK) return fail(&c, "too many values on one line");
            tok[ntok++] = s;
        }
        if (ntok == 0) continue;
        const char *k = tok[0];
        double v[12];

        if (!have_name) {
            if (strcmp(k, "robot") != 0) return fail(&c, "the file must start with 'robot NAME', got '%s'", k);
        }
        /* ---- robot-level keys ---- */
        if (strcmp(k, "robot") == 0) {
            if (have_name) return fail(&c, "'robot' given twice");
            if (ntok != 2) return fail(&c, "'robot' expects 1 value (NAME), got %d", ntok - 1);
            if (strlen(tok[1]) >= WT_NAME_MAX) return fail(&c, "robot name longer than %d characters", WT_NAME_MAX - 1);
            snprintf(out->name, sizeof out->name, "%s", tok[1]);
            have_name = 1;
            continue;
        }
        static const char *const rkeys[] = { "gravity", "base", "tool", "work_origin", "task",
                                             "torch_mass", "torch_com", "torch_inertia",
                                             "payload_mass", "payload_com", "payload_inertia",
                                             "tool_symmetric", NULL };
        int ri = -1;
        for (int i = 0; rkeys[i]; ++i)
            if (strcmp(k, rkeys[i]) == 0) ri = i;
        if (ri >= 0) {
            if (seen_r & (1u << ri)) return fail(&c, "'%s' given twice", k);
            seen_r |= 1u << ri;
            if (ri == 0) {
                if (nums(&c, tok, ntok, 3, "gx gy gz in m/s^2", v)) return -1;
                for (int i = 0; i < 3; ++i) r->gravity_m_s2[i] = (float)v[i];
            } else if (ri >= 1 && ri <= 3) {
                if (nums_q(&c, tok, ntok, 6, "x y z in m, rx ry rz rotation vector in rad", K_POSE, v)) return -1;
                pose_to_tf(v, ri == 1 ? r->base : ri == 2 ? r->tool : r->work_origin);
            } else if (ri == 4) {
                static const char *const rows[] = { "x", "y", "z", "rx", "ry", "rz" };
                if (ntok == 2 && strcmp(tok[1], "pose") == 0) {
                    r->task_dim = 6;
                    for (int i = 0; i < 6; ++i) r->task_rows[i] = (uint8_t)i;
                } else {
                    if (ntok - 1 != 2 && ntok - 1 != 3 && ntok - 1 != 6)
                        return fail(&c, "'task' expects 2, 3 or 6 of x y z rx ry rz, or 'pose'; got %d values", ntok - 1);
                    r->task_dim = (uint8_t)(ntok - 1);
                    for (int i = 1; i < ntok; ++i) {
                        int f = -1;
                        for (int q = 0; q < 6; ++q)
                            if (strcmp(tok[i], rows[q]) == 0) f = q;
                        if (f < 0) return fail(&c, "'task' value '%s' is not one of x y z rx ry rz", tok[i]);
                        for (int q = 1; q < i; ++q)
                            if (strcmp(tok[q], tok[i]) == 0) return fail(&c, "'task' lists '%s' twice", tok[i]);
                        r->task_rows[i - 1] = (uint8_t)f;
                    }
                }
                have_task = 1;
            } else if (ri == 11) { /* spin: the tool is axisymmetric about its z (issue 18) */
                if (ntok != 2 || (strcmp(tok[1], "0") != 0 && strcmp(tok[1], "1") != 0))
                    return fail(&c, "'tool_symmetric' expects 0 or 1");
                tool_sym = tok[1][0] == '1';
            } else {
                wt_inertial *in = ri <= 7 ? &r->torch : &r->payload;
                const int sub = (ri - 5) % 3;
                if (sub == 0) {
                    if (nums(&c, tok, ntok, 1, "mass in kg", v)) return -1;
                    if (v[0] < 0) return fail(&c, "'%s' is negative (%g kg)", k, v[0]);
                    in->mass_kg = (float)v[0];
                } else if (sub == 1) {
                    if (nums_q(&c, tok, ntok, 3, "x y z in m, flange frame", K_XYZ, v)) return -1;
                    for (int i = 0; i < 3; ++i) in->com_m[i] = (float)v[i];
                } else {
                    if (nums(&c, tok, ntok, 6, "Ixx Iyy Izz Ixy Ixz Iyz in kg m^2", v)) return -1;
                    if (inertia_check(&c, k, v)) return -1;
                    for (int i = 0; i < 6; ++i) in->inertia_kg_m2[i] = (float)v[i];
                    ee_iner_line[ri <= 7 ? 0 : 1] = c.line;
                }
            }
            continue;
        }
        /* ---- joints ---- */
        if (strcmp(k, "joint") == 0) {
            if (nj == WT_MAX_JOINTS) return fail(&c, "more than %d joints", WT_MAX_JOINTS);
            if (ntok != 2 && ntok != 3) return fail(&c, "'joint' expects 'revolute|prismatic [NAME]', got %d values", ntok - 1);
            if (nj > 0) {
                const unsigned need = JK_DH | JK_LIM;
                if ((seen_j & need) != need) {
                    c.line = out->joint_line[nj - 1];
                    return fail(&c, "joint %d lacks '%s'", nj, (seen_j & JK_DH) ? "limits" : "dh");
                }
            }
            wt_joint *j = &r->j[nj];
            if (strcmp(tok[1], "revolute") == 0) j->type = WT_JOINT_REVOLUTE;
            else if (strcmp(tok[1], "prismatic") == 0) j->type = WT_JOINT_PRISMATIC;
            else return fail(&c, "joint type '%s' is not 'revolute' or 'prismatic'", tok[1]);
            if (ntok == 3) {
                if (strlen(tok[2]) >= WT_NAME_MAX) return fail(&c, "joint name longer than %d characters", WT_NAME_MAX - 1);
                snprintf(out->joint_name[nj], WT_NAME_MAX, "%s", tok[2]);
            } else {
                snprintf(out->joint_name[nj], WT_NAME_MAX, "q%d", nj + 1);
            }
            out->joint_line[nj] = c.line;
            j->qd_max = j->type == WT_JOINT_REVOLUTE ? 1.0f : 0.25f;
            ++nj;
            seen_j = 0;
            continue;
        }
        static const char *const jkeys[] = { "dh", "limits", "vel_max", "home", "mass", "com",
                                             "inertia", "motor", "friction", "rotor_inertia",
                                             "supply", "encoder", NULL };
        int ji = -1;
        for (int i = 0; jkeys[i]; ++i)
            if (strcmp(k, jkeys[i]) == 0) ji = i;
        if (ji < 0) return fail(&c, "unknown key '%s'", k);
        if (nj == 0) return fail(&c, "'%s' belongs to a joint, but no 'joint' line precedes it", k);
        if (seen_j & (1u << ji)) return fail(&c, "'%s' given twice for joint %d", k, nj);
        seen_j |= 1u << ji;
        wt_joint *j = &r->j[nj - 1];
        switch (ji) {
        case 0:
            if (nums_q(&c, tok, ntok, 4, "a_m alpha_rad d_m theta_rad", K_DH, v)) return -1;
            j->a_m = (float)v[0]; j->alpha_rad = (float)v[1];
            j->d_m = (float)v[2]; j->theta_offset_rad = (float)v[3];
            break;
        case 1:
            {
                const wt_qty k2[2] = { pos_kind(j), pos_kind(j) };
                if (nums_q(&c, tok, ntok, 2, "min max, rad or m", k2, v)) return -1;
            }
            if (!(v[0] < v[1])) return fail(&c, "limits min %g is not below max %g", v[0], v[1]);
            j->q_min = (float)v[0]; j->q_max = (float)v[1];
            break;
        case 2:
            {
                const wt_qty k1 = vel_kind(j);
                if (nums_q(&c, tok, ntok, 1, "rad/s or m/s", &k1, v)) return -1;
            }
            if (!(v[0] > 0)) return fail(&c, "vel_max must be positive, got %g", v[0]);
            j->qd_max = (float)v[0];
            break;
        case 3:
            {
                const wt_qty k1 = pos_kind(j);
                if (nums_q(&c, tok, ntok, 1, "rad or m", &k1, v)) return -1;
            }
            j->q_home = (float)v[0];
            home_set |= 1u << (nj - 1);
            break;
        case 4:
            if (nums(&c, tok, ntok, 1, "kg", v)) return -1;
            if (v[0] < 0) return fail(&c, "mass is negative (%g kg)", v[0]);
            j->link.mass_kg = (float)v[0];
            break;
        case 5:
            if (nums_q(&c, tok, ntok, 3, "x y z in m, DH frame of the link", K_XYZ, v)) return -1;
            for (int i = 0; i < 3; ++i) j->link.com_m[i] = (float)v[i];
            break;
        case 6:
            if (nums(&c, tok, ntok, 6, "Ixx Iyy Izz Ixy Ixz Iyz in kg m^2", v)) return -1;
            if (inertia_check(&c, "inertia", v)) return -1;
            for (int i = 0; i < 6; ++i) j->link.inertia_kg_m2[i] = (float)v[i];
            iner_line[nj - 1] = c.line;
            break;
        case 7:
            if (nums(&c, tok, ntok, 5, "R_ohm L_H kM_Nm_per_A kw_V_s_per_rad gear", v)) return -1;
            if (!(v[0] > 0)) return fail(&c, "motor R_ohm must be positive, got %g", v[0]);
            if (v[1] < 0) return fail(&c, "motor L_H must not be negative, got %g", v[1]);
            if (!(v[2] > 0)) return fail(&c, "motor kM must be positive, got %g", v[2]);
            if (!(v[3] > 0)) return fail(&c, "motor kw must be positive, got %g", v[3]);
            if (!(fabs(v[4]) > 0)) return fail(&c, "motor gear ratio must not be zero");
            j->motor.R_ohm = (float)v[0]; j->motor.L_H = (float)v[1];
            j->motor.kM_Nm_per_A = (float)v[2]; j->motor.kw_V_s_per_rad = (float)v[3];
            j->motor.gear = (float)v[4];
            break;
        case 8:
            if (nums(&c, tok, ntok, 2, "viscous, Coulomb at the joint", v)) return -1;
            if (v[0] < 0 || v[1] < 0) return fail(&c, "friction coefficients must not be negative");
            j->motor.kv = (float)v[0]; j->motor.coulomb = (float)v[1];
            break;
        case 9:
            if (nums(&c, tok, ntok, 1, "kg m^2, motor side", v)) return -1;
            if (v[0] < 0) return fail(&c, "rotor_inertia must not be negative");
            j->motor.rotor_inertia_kg_m2 = (float)v[0];
            break;
        case 10:
            if (nums(&c, tok, ntok, 1, "V", v)) return -1;
            if (!(v[0] > 0)) return fail(&c, "supply must be positive, got %g V", v[0]);
            j->motor.supply_V = (float)v[0];
            break;
        case 11:
            if (nums(&c, tok, ntok, 1, "counts per motor revolution", v)) return -1;
            if (v[0] < 0 || v[0] != floor(v[0])) return fail(&c, "encoder counts must be a non-negative integer");
            j->motor.encoder_cpr = (float)v[0];
            break;
        default: break;
        }
    }
    if (!have_name) { c.line = 0; return fail(&c, "empty file: no 'robot NAME' line"); }
    if (nj == 0) { c.line = 0; return fail(&c, "no joints"); }
    {
        const unsigned need = JK_DH | JK_LIM;
        if ((seen_j & need) != need) {
            c.line = out->joint_line[nj - 1];
            return fail(&c, "joint %d lacks '%s'", nj, (seen_j & JK_DH) ? "limits" : "dh");
        }
    }
    r->n = (uint8_t)nj;
    for (int i = 0; i < nj; ++i) {
        wt_joint *j = &r->j[i];
        if (!(home_set & (1u << i))) {
            j->q_home = (j->q_min <= 0.0f && 0.0f <= j->q_max) ? 0.0f : 0.5f * (j->q_min + j->q_max);
        } else if (j->q_home < j->q_min || j->q_home > j->q_max) {
            c.line = out->joint_line[i];
            return fail(&c, "joint %d home %g is outside its limits [%g, %g]", i + 1, (double)j->q_home,
                        (double)j->q_min, (double)j->q_max);
        }
        if (!(j->link.mass_kg > 0.0f) && nonzero6(j->link.inertia_kg_m2)) {
            c.line = iner_line[i];
            return fail(&c, "joint %d has an inertia but no mass (a body without mass has no inertia)", i + 1);
        }
        const wt_motor *m = &j->motor;
        if (fabsf(m->gear) > 0.0f && !(m->supply_V > 0.0f)) {
            c.line = out->joint_line[i];
            return fail(&c, "joint %d has a motor but no 'supply'", i + 1);
        }
    }
    for (int e = 0; e < 2; ++e) {
        const wt_inertial *in = e ? &r->payload : &r->torch;
        if (!(in->mass_kg > 0.0f) && nonzero6(in->inertia_kg_m2)) {
            c.line = ee_iner_line[e];
            return fail(&c, "'%s_inertia' given but %s_mass is 0 (a body without mass has no inertia)",
                        e ? "payload" : "torch", e ? "payload" : "torch");
        }
    }
    if (!have_task) {
        if (nj >= 6) {
            r->task_dim = 6;
            for (int i = 0; i < 6; ++i) r->task_rows[i] = (uint8_t)i;
        } else {
            r->task_dim = 3;
            for (int i = 0; i < 3; ++i) r->task_rows[i] = (uint8_t)i;
        }
    }
    /* default: a six-axis pose task that carries a torch welds with the spin free */
    /* (given as 1 on a robot without a pose task: accepted, no effect — there is no spin to choose) */
    out->tool_symmetric = (uint8_t)(tool_sym >= 0 ? tool_sym : r->task_dim == 6 && r->n == 6 && r->torch.mass_kg > 0.0f);
    int bad = -1;
    const wt_status st = wt_robot_validate(r, &bad);
    if (st != WT_OK) {
        c.line = bad >= 0 ? out->joint_line[bad] : 0;
        if (bad >= 0) return fail(&c, "joint %d is invalid (%s): check inertia (PSD, triangle inequality) and motor constants", bad + 1, wt_status_str(st));
        return fail(&c, "robot is invalid (%s): check base/tool/work_origin, torch/payload inertia and task", wt_status_str(st));
    }
    return 0;
}

int wt_robotfile_load(const char *path, wt_robot_desc *out, char *err, size_t errlen)
{
    char *buf;
    if (wt_read_text_file(path, 1u << 22, &buf, NULL, err, errlen)) return -1; /* 4 MiB */
    const int rc = wt_robotfile_parse(buf, path, out, err, errlen);
    free(buf);
    return rc;
}

const char *wt_robot_preset_text(const char *name)
{
    if (!name) return NULL;
    for (int i = 0; wt_robot_preset_names[i]; ++i)
        if (strcmp(name, wt_robot_preset_names[i]) == 0) return wt_robot_preset_texts[i];
    return NULL;
}

int wt_robot_preset(const char *name, wt_robot_desc *out, char *err, size_t errlen)
{
    const char *t = wt_robot_preset_text(name);
    if (!t) {
        char known[256] = "";
        for (int i = 0; wt_robot_preset_names[i]; ++i) {
            if (i) strncat(known, ", ", sizeof known - strlen(known) - 1);
            strncat(known, wt_robot_preset_names[i], sizeof known - strlen(known) - 1);
        }
        snprintf(err, errlen, "unknown robot '%s' (known: %s)", name ? name : "", known);
        return -1;
    }
    char fname[64];
    snprintf(fname, sizeof fname, "robots/%s.robot", name);
    return wt_robotfile_parse(t, fname, out, err, errlen);
}
