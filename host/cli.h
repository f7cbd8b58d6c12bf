/*
 * cli.h — shared pieces of the `weldtrack` command line.
 *
 * Exit codes (every subcommand): 0 success; 1 the computation failed (solver
 * status, unreachable target, fault) — the status is printed; 2 bad usage —
 * the offending argument is named on stderr.
 *
 * A subcommand is `int cmd_NAME(int argc, char **argv)` with argv[0] the
 * subcommand name; register it in host/commands.def.
 */
#ifndef WT_HOST_CLI_H
#define WT_HOST_CLI_H

#include <stddef.h>
#include "robotfile.h"

#define WT_EXIT_OK 0
#define WT_EXIT_FAIL 1
#define WT_EXIT_USAGE 2

/* Print "weldtrack CMD: message" to stderr. */
void cli_err(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Parse a comma-separated list of numbers ("1,2.5,-3"; the "pi" forms of
 * host/units.h), each within float's range (the firmware's type). Exactly
 * `want` values unless want < 0 (then 1..max, count in *n). Returns 0, or -1
 * with a reason naming the bad element in why ("'x' is not a number", "… is
 * out of range"). */
int cli_parse_vec(const char *s, double *v, int want, int max, int *n, char *why, size_t whylen);

/* Parse one number (host/units.h) within float's range; -1 on junk, NaN,
 * Inf, overflow or |v| > FLT_MAX. */
int cli_parse_num(const char *s, double *v);

/* Parse a positive integer within [lo, hi]; -1 otherwise. */
int cli_parse_int(const char *s, long lo, long hi, long *v);

/* Load the robot named by --robot NAME or --robot-file F (exactly one of
 * them non-NULL). On failure prints the reason and returns -1. */
int cli_load_robot(const char *cmd, const char *name, const char *file, wt_robot_desc *out);

/* The same without printing: 0, or -1 with the reason in why (the file,
 * line and key, or the unknown preset). */
int cli_load_robot_why(const char *name, const char *file, wt_robot_desc *out, char *why, size_t whylen);

/* The one-line list of preset names, for help texts. */
const char *cli_robot_list(void);

#endif
