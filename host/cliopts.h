/*
 * cliopts.h — the command-line conventions every subcommand gets, from the
 * commands table (host/commands.def), before the subcommand parses argv:
 *
 *   --opt=value         the same as --opt value (also --volts=J=V ...)
 *   a repeated option   a usage error naming it (exit 2), unless the table
 *                       marks it repeatable (O_REP: --inject, --volts, --job …)
 *   a flag with =value  a usage error ("--json takes no value")
 *   unit suffixes       a value of a K_LENGTH, K_SPEED, K_ANGLE, K_TIME,
 *                       K_ACCEL, K_JERK or K_FREQ option is converted to SI
 *                       by the shared parser (host/units.h): --speed 10mm/s
 *                       -> 0.01, --duration 2min -> 120, --accel 100mm/s^2
 *                       -> 0.1, --rate 2kHz -> 2000; every element of a list (x,y,z or
 *                       x,y,z:x,y,z). A bare number is passed as written.
 *   unknown options     passed through: the subcommand names them.
 *
 * Host only. The normalised argv is allocated once per process (freed at
 * exit by the OS; the subcommands keep pointers into it).
 */
#ifndef WT_HOST_CLIOPTS_H
#define WT_HOST_CLIOPTS_H

#include <stdio.h>

#include "units.h"

#define O_FLAG 0u
#define O_VAL 1u
#define O_MULTI 2u
#define O_REP 4u

/* What an option's value is: units to convert (K_LENGTH … K_POSE, K_ACCEL … K_FREQ), a file
 * (K_FILE: as given; the completion offers file names), or anything else. */
typedef enum { K_NONE = 0, K_LENGTH, K_SPEED, K_ANGLE, K_TIME, K_POSE, K_FILE, K_ACCEL, K_JERK, K_FREQ } cli_kind;

typedef struct {
    const char *cmd, *name;
    unsigned flags;
    cli_kind kind;
} cli_opt;

typedef struct {
    const char *name, *summary;
    int (*fn)(int, char **);
} cli_command;

extern const cli_command cli_commands[];
extern const int cli_n_commands;
extern const cli_opt cli_opts[];
extern const int cli_n_opts;

/* The row of option `name` of command `cmd`, or NULL. */
const cli_opt *cli_opt_find(const char *cmd, const char *name);

/* Apply the conventions to argv of command cmd (argv[0] the command name).
 * 0 with nargc and nargv set, or WT_EXIT_USAGE with the error in why (not
 * printed: the caller reports it, as the command would — run --json as
 * its one JSON object). *nargv is one allocation (the converted values
 * inside it): free(*nargv) releases everything. */
int cli_normalize(const char *cmd, int argc, char **argv, int *nargc, char ***nargv, char *why, size_t whylen);

/* The quantity (host/units.h) of element `element` of a value of kind k
 * (K_POSE: 0..2 lengths, 3..5 angles); WT_Q_NONE for K_NONE and K_FILE. */
wt_qty cli_kind_qty(cli_kind k, int element);

/* Convert one value of kind k to SI text (bare numbers kept as written).
 * 0, or -1 with the reason in why. out holds at least outlen bytes. */
int cli_convert(const char *value, cli_kind k, char *out, size_t outlen, char *why, size_t whylen);

/* A bash completion script for every command and option of the table:
 * commands, their options, file names after a K_FILE option, the preset
 * names after --robot. */
void cli_print_bash_completion(FILE *f);

#endif
