/* weldtrack dyn — inverse dynamics of a robot at one state, and the motor
 * voltages for that torque. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "ikfixed.h"
#include "json.h"
#include "wt_drive.h"
#include "wt_dyn.h"

static void help(FILE *f)
{
    fprintf(f,
            "usage: weldtrack dyn (--robot NAME | --robot-file F) [--q q1,...] [--qd qd1,...]\n"
            "                     [--qdd qdd1,...] [--no-ee] [--qd-band B] [--fixed] [--json]\n\n"
            "Inverse dynamics at one state (q, q̇, q̈): tau = M(q) q̈ + c(q, q̇) + G(q), with\n"
            "c = C(q, q̇) q̇, by recursive Newton–Euler in double precision, the torch and\n"
            "payload on the flange and the reflected rotor inertias included (--no-ee leaves\n"
            "the torch and payload out: the model_ee off case). Then the DC-motor voltage\n"
            "for that torque, u = R/(k kM) (tau + friction(q̇)) + k kw q̇, saturated at the\n"
            "supply (the firmware's single-precision law; the Coulomb term ramps over\n"
            "|q̇| < B, default 0.01). Units: rad | m, N·m | N, V.\n"
            "--fixed computes u with the Q31 voltage law (wt_drive_voltage_q31, the integer-only\n"
            "Cortex-M3 path; docs/fixed-point.md) instead of the float one.\n"
            "Defaults: --q the home pose, --qd and --qdd zero.\n"
            "--json prints {\"tau\", \"M\", \"c\", \"g\", \"u\", \"saturated\"} (u and saturated\n"
            "are null for a joint without a motor).\n"
            "robots: %s\n",
            cli_robot_list());
}

/* The voltage law behind `u`: the firmware's single-precision law, or with
 * --fixed the Q31 law (wt_drive_voltage_q31, through host/ikfixed.h) exactly
 * as the integer-only Cortex-M3 image runs it. */
typedef enum { VOLT_F32 = 0, VOLT_Q31 = 1 } volt_impl;

static wt_status voltages(volt_impl impl, const wt_robot *r, double band, const wt_drive_cfg cfg[], int n,
                          const float tau[], const float qd[], float u[], uint8_t sat[])
{
    switch (impl) {
    case VOLT_F32: return wt_drive_voltage_f32(cfg, n, tau, qd, u, sat);
    case VOLT_Q31: {
        if (n != r->n) return WT_E_ARG; /* the q31 path drives every joint */
        double t[WT_MAX_JOINTS], v[WT_MAX_JOINTS], ud[WT_MAX_JOINTS];
        for (int i = 0; i < n; ++i) { t[i] = tau[i]; v[i] = qd[i]; }
        const wt_status st = wt_ikfixed_voltage(r, band, t, v, ud, sat);
        for (int i = 0; i < n; ++i) u[i] = (float)ud[i];
        return st;
    }
    }
    return WT_E_ARG;
}

static void print_vec(const char *name, const double *v, int n, const char *unit)
{
    printf("  %-4s = (", name);
    for (int i = 0; i < n; ++i) printf("%s%.6g", i ? ", " : "", v[i]);
    printf(")%s%s\n", unit[0] ? " " : "", unit);
}

int cmd_dyn(int argc, char **argv)
{
    const char *name = NULL, *file = NULL, *vs[3] = { NULL, NULL, NULL };
    const char *vnames[3] = { "--q", "--qd", "--qdd" };
    int json = 0, no_ee = 0;
    double band = 0.01;
    volt_impl impl = VOLT_F32;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { help(stdout); return WT_EXIT_OK; }
        if (!strcmp(a, "--json")) { json = 1; continue; }
        if (!strcmp(a, "--no-ee")) { no_ee = 1; continue; }
        if (!strcmp(a, "--fixed")) { impl = VOLT_Q31; continue; }
        const int takes = !strcmp(a, "--robot") || !strcmp(a, "--robot-file") || !strcmp(a, "--q") ||
                          !strcmp(a, "--qd") || !strcmp(a, "--qdd") || !strcmp(a, "--qd-band");
        if (!takes) { cli_err("dyn", "unknown argument '%s' (see --help)", a); return WT_EXIT_USAGE; }
        if (i + 1 >= argc) { cli_err("dyn", "%s needs a value", a); return WT_EXIT_USAGE; }
        const char *v = argv[++i];
        if (!strcmp(a, "--robot")) name = v;
        else if (!strcmp(a, "--robot-file")) file = v;
        else if (!strcmp(a, "--qd-band")) {
            if (cli_parse_num(v, &band) || band < 0) {
                cli_err("dyn", "--qd-band: '%s' is not a finite number >= 0", v);
                return WT_EXIT_USAGE;
            }
        } else {
            for (int k = 0; k < 3; ++k)
                if (!strcmp(a, vnames[k])) vs[k] = v;
        }
    }
    wt_robot_desc d;
    if (cli_load_robot("dyn", name, file, &d)) return WT_EXIT_USAGE;
    const wt_robot *r = &d.robot;
    const int n = r->n;
    double x[3][WT_MAX_JOINTS];
    for (int k = 0; k < 3; ++k) {
        if (vs[k]) {
            char why[256];
            if (cli_parse_vec(vs[k], x[k], n, n, NULL, why, sizeof why)) {
                cli_err("dyn", "%s: %s", vnames[k], why);
                return WT_EXIT_USAGE;
            }
        } else {
            for (int i = 0; i < n; ++i) x[k][i] = k == 0 ? r->j[i].q_home : 0.0;
        }
    }
    const double *q = x[0], *qd = x[1], *qdd = x[2];
    wt_dyn_model_f64 m;
    wt_status st = wt_dyn_model_init_f64(&m, r, no_ee ? WT_DYN_ROTOR : WT_DYN_TRUE);
    double tau[WT_MAX_JOINTS], M[WT_MAX_JOINTS * WT_MAX_JOINTS], c[WT_MAX_JOINTS], g[WT_MAX_JOINTS];
    if (st == WT_OK) st = wt_dyn_rnea_f64(&m, q, qd, qdd, tau);
    if (st == WT_OK) st = wt_dyn_mass_f64(&m, q, M);
    if (st == WT_OK) st = wt_dyn_coriolis_f64(&m, q, qd, c);
    if (st == WT_OK) st = wt_dyn_gravity_f64(&m, q, g);
    if (st != WT_OK) {
        cli_err("dyn", "dynamics failed: %s", wt_status_str(st));
        return WT_EXIT_FAIL;
    }
    /* voltages: joints with a motor, through the firmware's law */
    wt_drive_cfg cfg[WT_MAX_JOINTS];
    int motor[WT_MAX_JOINTS], nm = 0;
    float tf[WT_MAX_JOINTS], qdf[WT_MAX_JOINTS], uf[WT_MAX_JOINTS];
    uint8_t sat[WT_MAX_JOINTS];
    for (int i = 0; i < n; ++i) {
        motor[i] = wt_drive_cfg_from_motor(&r->j[i].motor, (float)band, &cfg[nm]) == WT_OK;
        if (motor[i]) {
            tf[nm] = (float)tau[i];
            qdf[nm] = (float)qd[i];
            ++nm;
        }
    }
    if (nm > 0) {
        st = voltages(impl, r, band, cfg, nm, tf, qdf, uf, sat);
        if (st != WT_OK) {
            cli_err("dyn", "voltage law failed: %s", wt_status_str(st));
            return WT_EXIT_FAIL;
        }
    }
    if (json) {
        jw_t w;
        jw_init(&w, stdout);
        jw_obj(&w);
        jw_key(&w, "robot"); jw_str(&w, d.name);
        jw_key(&w, "model_ee"); jw_bool(&w, !no_ee);
        jw_key(&w, "fixed"); jw_bool(&w, impl == VOLT_Q31);
        jw_key(&w, "q"); jw_num_arr(&w, q, n);
        jw_key(&w, "qd"); jw_num_arr(&w, qd, n);
        jw_key(&w, "qdd"); jw_num_arr(&w, qdd, n);
        jw_key(&w, "tau"); jw_num_arr(&w, tau, n);
        jw_key(&w, "M"); jw_arr(&w);
        for (int i = 0; i < n; ++i) jw_num_arr(&w, M + i * n, n);
        jw_end(&w);
        jw_key(&w, "c"); jw_num_arr(&w, c, n);
        jw_key(&w, "g"); jw_num_arr(&w, g, n);
        jw_key(&w, "u"); jw_arr(&w);
        for (int i = 0, k = 0; i < n; ++i) {
            if (motor[i]) jw_num(&w, uf[k++]);
            else jw_null(&w);
        }
        jw_end(&w);
        jw_key(&w, "saturated"); jw_arr(&w);
        for (int i = 0, k = 0; i < n; ++i) {
            if (motor[i]) jw_bool(&w, sat[k++]);
            else jw_null(&w);
        }
        jw_end(&w);
        jw_end(&w);
        jw_finish(&w);
        return WT_EXIT_OK;
    }
    printf("robot %s: %d joints; model: links%s + rotor inertias\n", d.name, n,
           no_ee ? " (torch and payload left out)" : " + torch + payload");
    print_vec("q", q, n, "rad | m");
    print_vec("qd", qd, n, "rad/s | m/s");
    print_vec("qdd", qdd, n, "rad/s^2 | m/s^2");
    print_vec("tau", tau, n, "N·m | N   (= M qdd + c + g)");
    for (int i = 0; i < n; ++i) {
        printf("  %-4s   [", i == 0 ? "M" : "");
        for (int j = 0; j < n; ++j) printf("%s%12.6g", j ? " " : "", M[i * n + j]);
        printf(" ]\n");
    }
    print_vec("c", c, n, "(Coriolis/centrifugal, C(q, qd) qd)");
    print_vec("g", g, n, "(gravity)");
    printf("  u    = (");
    for (int i = 0, k = 0; i < n; ++i) {
        if (motor[i]) printf("%s%.6g", i ? ", " : "", (double)uf[k++]);
        else printf("%s-", i ? ", " : "");
    }
    printf(") V");
    int any = 0;
    for (int i = 0, k = 0; i < n; ++i)
        if (motor[i] && sat[k++]) {
            printf("%s%d", any ? ", " : "   saturated at the supply: joint ", i + 1);
            any = 1;
        }
    printf("\n");
    return WT_EXIT_OK;
}
