/* cad_cli.c — `robot --from-urdf` and `seam --from-dxf` (cad_cli.h). */
#include "cad_cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "robotfile.h"
#include "seam_points.h"
#include "urdf.h"

int cad_has_opt(int argc, char **argv, const char *opt)
{
    const size_t n = strlen(opt);
    for (int i = 1; i < argc; ++i)
        if (!strncmp(argv[i], opt, n) && (argv[i][n] == '\0' || argv[i][n] == '=')) return 1;
    return 0;
}

/* --opt V or --opt=V; 1 matched (value in *v, or NULL if missing), 0 not this option */
static int opt_val(int argc, char **argv, int *i, const char *opt, const char **v)
{
    const size_t n = strlen(opt);
    const char *a = argv[*i];
    if (strncmp(a, opt, n)) return 0;
    if (a[n] == '=') { *v = a + n + 1; return 1; }
    if (a[n] != '\0') return 0;
    *v = *i + 1 < argc ? argv[++*i] : NULL;
    return 1;
}

/* Parse `--opt V` / `--opt=V` for the options names[k] into vals[k] (each at
 * most once). 1: --help was asked (help printed), 0: parsed, -1: bad usage
 * (reported). */
static int parse_opts(int argc, char **argv, const char *cmd, const char *conv, const char *const *names,
                      const char **vals, int n, const char *help)
{
    for (int i = 1; i < argc; ++i)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) { fputs(help, stdout); return 1; } /* help wins */
    for (int k = 0; k < n; ++k) vals[k] = NULL;
    for (int i = 1; i < argc; ++i) {
        const char *v = NULL, *a = argv[i];
        int k = 0;
        while (k < n && !opt_val(argc, argv, &i, names[k], &v)) ++k;
        if (k == n) { cli_err(cmd, "%s: unknown argument '%s' (see weldtrack %s %s --help)", conv, a, cmd, conv); return -1; }
        if (!v) { cli_err(cmd, "%s needs a value", a); return -1; }
        if (vals[k]) { cli_err(cmd, "%s given twice", names[k]); return -1; }
        vals[k] = v;
    }
    return 0;
}

int cmd_robot_from_urdf(int argc, char **argv)
{
    static const char *const names[] = { "--from-urdf", "--base", "--tip", "--tool" };
    const char *v[4];
    const int pr = parse_opts(argc, argv, "robot", "--from-urdf", names, v, 4,
                              "usage: weldtrack robot --from-urdf F --base LINK --tip LINK [--tool x,y,z,rx,ry,rz]\n\n"
                              "Convert the serial chain from link --base to link --tip of a URDF file into a robot\n"
                              "file (standard DH from the joint axes' common normals, base and tool transforms,\n"
                              "limits, velocity limits, inertials lumped per moving link; motors and friction as\n"
                              "commented defaults to fill in) on stdout. --tool: the TCP in the tip link's frame\n"
                              "(m, rotation vector in rad). docs/robot-file.md, \"From URDF\".\n");
    if (pr) return pr > 0 ? WT_EXIT_OK : WT_EXIT_USAGE;
    const char *file = v[0], *base = v[1], *tip = v[2], *tool = v[3];
    if (!file || !base || !tip) {
        cli_err("robot", "--from-urdf F needs --base LINK and --tip LINK (the chain's first and last link)");
        return WT_EXIT_USAGE;
    }
    double tv[6];
    char why[200], err[800];
    if (tool && cli_parse_vec(tool, tv, 6, 6, NULL, why, sizeof why)) {
        cli_err("robot", "--tool '%s': %s (x,y,z in m, rx,ry,rz rotation vector in rad)", tool, why);
        return WT_EXIT_USAGE;
    }
    char *text = NULL;
    if (wt_urdf_to_robotfile(file, base, tip, tool ? tv : NULL, &text, err, sizeof err)) {
        cli_err("robot", "%s", err);
        return WT_EXIT_USAGE;
    }
    /* what we print must be a valid robot file */
    static wt_robot_desc d;
    if (wt_robotfile_parse(text, "<converted>", &d, err, sizeof err)) {
        cli_err("robot", "%s: the converted robot is invalid: %s", file, err);
        free(text);
        return WT_EXIT_FAIL;
    }
    fputs(text, stdout);
    free(text);
    return WT_EXIT_OK;
}

int cmd_seam_from_dxf(int argc, char **argv)
{
    static const char *const names[] = { "--from-dxf", "--entity", "--step" };
    const char *v[3];
    const int pr = parse_opts(argc, argv, "seam", "--from-dxf", names, v, 3,
                              "usage: weldtrack seam --from-dxf F.dxf [--entity NAME] [--step M] > seam.csv\n\n"
                              "Print the points CSV (x,y,z in m) of the seam drawn in a DXF file: lines, arcs,\n"
                              "circles, ellipses, polylines (2-D with bulges, 3-D) and splines, chained end to start\n"
                              "into one path, a row every M metres at most (default 0.001). --entity: a handle or a\n"
                              "layer name (default: every entity). Use it as `points file=seam.csv`, or give the\n"
                              "DXF itself: `points file=F.dxf [entity=NAME]` (docs/seams.md §11).\n");
    if (pr) return pr > 0 ? WT_EXIT_OK : WT_EXIT_USAGE;
    const char *file = v[0], *entity = v[1], *step = v[2];
    double sv;
    if (step && (cli_parse_num(step, &sv) || !(sv > 0))) {
        cli_err("seam", "--step '%s': expected a length > 0 in m", step);
        return WT_EXIT_USAGE;
    }
    char err[800];
    char *csv = wt_points_dxf_csv(file, entity, step, err, sizeof err);
    if (!csv) {
        cli_err("seam", "%s", err);
        return WT_EXIT_USAGE;
    }
    fputs(csv, stdout);
    free(csv);
    return WT_EXIT_OK;
}
