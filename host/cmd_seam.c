/* weldtrack seam — sample a seam along its time law: position, trihedral,
 * curvature, torsion, programmed velocity/acceleration, angular velocity. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cad_cli.h"
#include "cli.h"
#include "json.h"
#include "seam_points.h"
#include "seamspec.h"
#include "wt_travel.h"
#include "wt_weave.h"

#define SEAM_COLUMNS "t,s,x,y,z,tx,ty,tz,nx,ny,nz,bx,by,bz,kappa,tau,vx,vy,vz,ax,ay,az,wx,wy,wz"

enum { FMT_SUMMARY = 0, FMT_CSV, FMT_JSON };

typedef struct {
    double speed, dt, duration, accel, jerk, overlap;
    int has_duration, fmt;
    const char *seam_arg, *weave_arg;
    wt_weave_cfg_f64 w64;
    wt_weave_cfg_f32 w32;
} seam_opts;

#define N(x) x##_f64
#define R double
#define SPEC_INIT wt_seamspec_init_f64
#define WCFG(o) (&(o)->w64)
#define RUN_FN run_f64
#include "seam_run.inc"
#undef N
#undef R
#undef SPEC_INIT
#undef WCFG
#undef RUN_FN
#define N(x) x##_f32
#define R float
#define SPEC_INIT wt_seamspec_init_f32
#define WCFG(o) (&(o)->w32)
#define RUN_FN run_f32
#include "seam_run.inc"

static void help(FILE *f)
{
    fprintf(f,
            "usage: weldtrack seam (--seam SPEC | --seam-file F) --speed V --dt DT [--duration T]\n"
            "                      [--weave SPEC] [--accel A] [--jerk J] [--overlap M] [--f32] [--csv | --json]\n"
            "       weldtrack seam --from-dxf F.dxf [--entity NAME] [--step M] > seam.csv\n\n"
            "Sample a welding seam along its time law (constant travel speed V with jerk-limited\n"
            "S-curve ramps): position, trihedral, curvature, torsion, programmed velocity and\n"
            "acceleration, and the trihedral's angular velocity.\n\n"
            "  --seam SPEC       KIND key=value ..., e.g. 'helix R=0.05 b=0.01 turns=2',\n"
            "                    'saddle R=0.1 r=0.05 angle=90', 'line A=0.3,0,0.2 B=0.4,0.1,0.2'\n"
            "                    kinds: line arc helix curve intersect saddle passes points (docs/seams.md)\n"
            "  --seam-file F     the same keys in a file (# comments, any layout)\n"
            "  --speed V         travel speed along the seam, m/s (> 0)\n"
            "  --dt DT           sample period, s (> 0); rows at k·DT and a last one at T\n"
            "  --duration T      sample [0, T] s (default: the whole plan, ending at rest)\n"
            "  --weave SPEC      SHAPE key=value ...: zigzag|sine|circle|trapezoid, amp=|width=,\n"
            "                    freq=|length=, height=, bias=, dwell=, dwell_left= ... (docs/seams.md)\n"
            "  --accel A         acceleration bound of the ramps, m/s² (default 0.1)\n"
            "  --jerk J          jerk bound of the ramps, m/s³ (default 1)\n"
            "  --overlap M       extend a closed seam past its start by M metres\n"
            "  --f32             evaluate in single precision (the firmware path) instead of double\n"
            "  --csv             one row per sample, columns\n"
            "                    " SEAM_COLUMNS "\n"
            "  --json            summary, columns and rows as JSON\n\n"
            "Positions in the seam's placement frame (origin=/rot= keys); without placement keys,\n"
            "the workpiece frame. Exit 0 ok, 1 failure, 2 bad usage or a bad spec (the key named).\n");
}

static int need_num(const char *opt, const char *val, double *v, int positive)
{
    if (!val) { cli_err("seam", "%s needs a value", opt); return -1; }
    if (cli_parse_num(val, v) || (positive && !(*v > 0)) || (!positive && !(*v >= 0))) {
        cli_err("seam", "%s '%s': expected a %s number", opt, val, positive ? "positive" : "non-negative");
        return -1;
    }
    return 0;
}

int cmd_seam(int argc, char **argv)
{
    if (cad_has_opt(argc, argv, "--from-dxf")) return cmd_seam_from_dxf(argc, argv); /* cad: host/cad_cli.c */
    seam_opts o;
    memset(&o, 0, sizeof o);
    o.accel = 0.1;
    o.jerk = 1.0;
    const char *spec = NULL, *file = NULL;
    int have_speed = 0, have_dt = 0, use_f32 = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) { help(stdout); return WT_EXIT_OK; }
        else if (!strcmp(a, "--seam")) { if (!v) { cli_err("seam", "--seam needs a SPEC"); return 2; } spec = v; ++i; }
        else if (!strcmp(a, "--seam-file")) { if (!v) { cli_err("seam", "--seam-file needs a file"); return 2; } file = v; ++i; }
        else if (!strcmp(a, "--weave")) { if (!v) { cli_err("seam", "--weave needs a SPEC"); return 2; } o.weave_arg = v; ++i; }
        else if (!strcmp(a, "--speed")) { if (need_num(a, v, &o.speed, 1)) return 2; have_speed = 1; ++i; }
        else if (!strcmp(a, "--dt")) { if (need_num(a, v, &o.dt, 1)) return 2; have_dt = 1; ++i; }
        else if (!strcmp(a, "--duration")) { if (need_num(a, v, &o.duration, 1)) return 2; o.has_duration = 1; ++i; }
        else if (!strcmp(a, "--accel")) { if (need_num(a, v, &o.accel, 1)) return 2; ++i; }
        else if (!strcmp(a, "--jerk")) { if (need_num(a, v, &o.jerk, 1)) return 2; ++i; }
        else if (!strcmp(a, "--overlap")) { if (need_num(a, v, &o.overlap, 0)) return 2; ++i; }
        else if (!strcmp(a, "--f32")) use_f32 = 1;
        else if (!strcmp(a, "--csv")) { if (o.fmt == FMT_JSON) { cli_err("seam", "--csv and --json: choose one"); return 2; } o.fmt = FMT_CSV; }
        else if (!strcmp(a, "--json")) { if (o.fmt == FMT_CSV) { cli_err("seam", "--csv and --json: choose one"); return 2; } o.fmt = FMT_JSON; }
        else if (!strcmp(a, "--entity") || !strcmp(a, "--step")) {
            cli_err("seam", "%s: only with --from-dxf F (see weldtrack seam --from-dxf --help)", a);
            return WT_EXIT_USAGE;
        } else { cli_err("seam", "unknown option '%s' (see weldtrack seam --help)", a); return WT_EXIT_USAGE; }
    }
    if ((spec && file) || (!spec && !file)) {
        cli_err("seam", "give exactly one of --seam SPEC or --seam-file F");
        return WT_EXIT_USAGE;
    }
    if (!have_speed) { cli_err("seam", "--speed V is required (m/s)"); return WT_EXIT_USAGE; }
    if (!have_dt) { cli_err("seam", "--dt DT is required (s)"); return WT_EXIT_USAGE; }
    static wt_seamspec sp;
    char err[600];
    const int rc = spec ? wt_seamspec_parse(spec, NULL, &sp, err, sizeof err) : wt_seamspec_load(file, &sp, err, sizeof err);
    if (rc) {
        if (spec) cli_err("seam", "--seam: %s", err);
        else cli_err("seam", "%s", err);
        return WT_EXIT_USAGE;
    }
    o.seam_arg = spec ? "--seam" : file;
    if (o.weave_arg) {
        if (wt_weavespec_parse(o.weave_arg, o.speed, &o.w64, &o.w32, err, sizeof err)) {
            cli_err("seam", "--weave: %s", err);
            return WT_EXIT_USAGE;
        }
    }
    return use_f32 ? run_f32(&sp, &o) : run_f64(&sp, &o);
}
