/* plantspec.c — the plant's model errors (plantspec.h). */
#include "plantspec.h"

#include <stdio.h>
#include <string.h>

#include "cli.h"

void wt_plantspec_default(wt_plantspec *p)
{
    memset(p, 0, sizeof *p);
    for (int j = 0; j < WT_MAX_JOINTS; ++j)
        p->mass[j] = p->inertia[j] = p->coulomb[j] = p->viscous[j] = p->kt[j] = 1.0;
    p->stiction = 1.0;
    p->payload_kg = -1.0;
}

/* One KEY=VALUE word. */
typedef struct {
    const char *key;
    double *dst;      /* WT_MAX_JOINTS slots (list keys) or one */
    int list;         /* 1: F or F1,…,Fn */
    double lo, hi;    /* accepted range */
    const char *unit;
} plant_key;

static int set_key(const plant_key *k, const char *val, wt_plantspec *p, char *why, size_t whylen)
{
    double v[WT_MAX_JOINTS];
    int n = 1;
    if (k->list) {
        if (cli_parse_vec(val, v, -1, WT_MAX_JOINTS, &n, why, whylen)) return -1;
    } else if (cli_parse_num(val, &v[0])) {
        snprintf(why, whylen, "'%s' is not a finite number", val);
        return -1;
    }
    for (int i = 0; i < n; ++i)
        if (!(v[i] >= k->lo && v[i] <= k->hi)) {
            snprintf(why, whylen, "%g is outside [%g, %g]%s", v[i], k->lo, k->hi, k->unit);
            return -1;
        }
    if (!k->list) {
        *k->dst = v[0];
        return 0;
    }
    for (int j = 0; j < WT_MAX_JOINTS; ++j) k->dst[j] = n == 1 ? v[0] : (j < n ? v[j] : 1.0);
    if (n > 1 && n > p->n_per_joint) p->n_per_joint = n;
    return 0;
}

int wt_plantspec_parse(const char *spec, wt_plantspec *p, char *err, size_t errlen)
{
    wt_plantspec_default(p);
    if (!spec || strlen(spec) >= sizeof p->spec) {
        snprintf(err, errlen, "--plant: %s", spec ? "the spec is too long" : "missing");
        return -1;
    }
    snprintf(p->spec, sizeof p->spec, "%s", spec);
    double friction = 1.0;
    double fr_c[WT_MAX_JOINTS], fr_v[WT_MAX_JOINTS];
    for (int j = 0; j < WT_MAX_JOINTS; ++j) fr_c[j] = fr_v[j] = 1.0;
    const plant_key keys[] = {
        { "mass", p->mass, 1, 0.1, 10, "" },         { "inertia", p->inertia, 1, 0.1, 10, "" },
        { "friction", &friction, 0, 0.1, 10, "" },   { "coulomb", fr_c, 1, 0.1, 10, "" },
        { "viscous", fr_v, 1, 0.1, 10, "" },         { "stiction", &p->stiction, 0, 1, 10, "" },
        { "kt", p->kt, 1, 0.1, 10, "" },             { "payload", &p->payload_kg, 0, 0, 99.999, " kg" },
        { "noise", &p->noise_counts, 0, 0, 100, " counts" },
    };
    const int nkeys = (int)(sizeof keys / sizeof keys[0]);
    unsigned seen = 0;
    char buf[256];
    snprintf(buf, sizeof buf, "%s", spec);
    int words = 0;
    for (char *save = NULL, *w = strtok_r(buf, " \t\n", &save); w; w = strtok_r(NULL, " \t\n", &save)) {
        ++words;
        char *eq = strchr(w, '=');
        if (!eq || eq == w || !eq[1]) {
            snprintf(err, errlen, "--plant: '%s': expected KEY=VALUE (keys: mass inertia friction coulomb viscous "
                                  "stiction kt payload noise)", w);
            return -1;
        }
        *eq = '\0';
        int k = 0;
        while (k < nkeys && strcmp(keys[k].key, w) != 0) ++k;
        if (k == nkeys) {
            snprintf(err, errlen, "--plant: unknown key '%s' (keys: mass inertia friction coulomb viscous stiction kt "
                                  "payload noise)", w);
            return -1;
        }
        if (seen >> k & 1u) {
            snprintf(err, errlen, "--plant: '%s' given twice", w);
            return -1;
        }
        seen |= 1u << k;
        char why[160];
        if (set_key(&keys[k], eq + 1, p, why, sizeof why)) {
            snprintf(err, errlen, "--plant: %s=%s: %s", w, eq + 1, why);
            return -1;
        }
    }
    if (!words) {
        snprintf(err, errlen, "--plant: empty spec (e.g. \"mass=1.3 friction=2 stiction=1.5 kt=0.9\")");
        return -1;
    }
    for (int j = 0; j < WT_MAX_JOINTS; ++j) {
        p->coulomb[j] = friction * fr_c[j];
        p->viscous[j] = friction * fr_v[j];
        if (p->mass[j] != 1.0 || p->inertia[j] != 1.0 || p->coulomb[j] != 1.0 || p->viscous[j] != 1.0 ||
            p->kt[j] != 1.0)
            p->any = 1;
    }
    if (p->stiction != 1.0 || p->payload_kg >= 0 || p->noise_counts > 0) p->any = 1;
    return 0;
}

int wt_plantspec_apply_robot(const wt_plantspec *p, const wt_robot_desc *in, wt_robot_desc *out, char *err, size_t errlen)
{
    const int n = in->robot.n;
    if (p->n_per_joint > n) {
        snprintf(err, errlen, "--plant: a per-joint list has %d values but %s has %d joints", p->n_per_joint,
                 in->name, n);
        return -1;
    }
    if (p->n_per_joint > 0 && p->n_per_joint < n) {
        snprintf(err, errlen, "--plant: a per-joint list has %d values; %s has %d joints (give one factor or %d)",
                 p->n_per_joint, in->name, n, n);
        return -1;
    }
    wt_robot_desc d = *in;
    for (int j = 0; j < n; ++j) {
        wt_joint *jt = &d.robot.j[j];
        jt->link.mass_kg *= (float)p->mass[j];
        for (int k = 0; k < 6; ++k) jt->link.inertia_kg_m2[k] *= (float)p->inertia[j];
        jt->motor.coulomb *= (float)p->coulomb[j];
        jt->motor.kv *= (float)p->viscous[j];
        jt->motor.kM_Nm_per_A *= (float)p->kt[j];
    }
    if (p->payload_kg >= 0) d.robot.payload.mass_kg = (float)p->payload_kg;
    int bad = -1;
    if (wt_robot_validate(&d.robot, &bad) != WT_OK) {
        snprintf(err, errlen, "--plant: the perturbed %s is not a valid robot (joint %d)", in->name, bad + 1);
        return -1;
    }
    *out = d;
    return 0;
}

void wt_plantspec_apply_sim(const wt_plantspec *p, wt_sim_config *c)
{
    c->stiction_ratio = p->stiction;
    c->encoder_noise_counts = p->noise_counts;
}
