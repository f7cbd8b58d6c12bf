/*
 * ik_cli.h — what `weldtrack ik` and `weldtrack path` share: the common
 * options (robot, seed, method, tolerance, iteration cap, output), turning
 * them into a solver configuration, the task the command line solves, and
 * printing results. Host only.
 */
#ifndef WT_HOST_IK_CLI_H
#define WT_HOST_IK_CLI_H

#include <stdio.h>

#include "cli.h"
#include "json.h"
#include "wt_ik.h"

typedef struct {
    const char *robot, *robot_file, *q0, *method, *tol, *max_iter;
    int json, trace;
} ikcli_args;

/* If argv[*i] is a common option, consume it (and its value) and return 1;
 * 0 if it is not one; -1 after printing the error (a missing value). */
int ikcli_common_arg(const char *cmd, ikcli_args *a, int argc, char **argv, int *i);

/* Load the robot, parse --q0 (default: the home configuration), --method
 * (default dls), --tol, --max-iter into cfg. 0, or -1 after printing the
 * error naming the argument (usage error). */
int ikcli_setup(const char *cmd, const ikcli_args *a, wt_robot_desc *d, wt_ik_config *cfg, float q0[WT_MAX_JOINTS]);

/* 1 if the robot's task has rotation rows. */
int ikcli_has_rot_rows(const wt_robot *r);

/* Restrict the task to its position rows (x y z among the task rows).
 * Returns the number of position rows left. */
int ikcli_position_task(wt_robot *r);

/* "x y z" of the task rows, for messages. */
const char *ikcli_task_str(const wt_robot *r);

/* Parse "x,y,z" into the target position, or, on a robot with exactly two
 * position task rows, also "a,b" for those rows (the others 0). */
int ikcli_parse_position(const char *cmd, const char *opt, const char *s, const wt_robot *r, double p[3]);

/* A short explanation of a solver status for the error line. */
const char *ikcli_status_hint(wt_status st, wt_ik_method m);

const char *ikcli_method_name(wt_ik_method m);

void ikcli_json_floats(jw_t *w, const float *v, int n);
void ikcli_json_trace(jw_t *w, float trace[][WT_MAX_JOINTS], int len, int n);
void ikcli_print_q(FILE *f, const float *q, int n);

#endif
