/*
 * jobfile.h — weld job files: `weldtrack run --job F.toml` (or `.ini`).
 *
 * One file holds what a `weldtrack run` command line holds — robot, seam (or
 * seam file), placement, torch, weave, travel speed and ramps, the run's own
 * settings — in sections (docs/run.md, "Job files"):
 *
 *     [robot]   preset = "ur5"  |  file = "cell.robot"
 *     [seam]    spec = "saddle R=0.1 r=0.05"  |  file = "seam.txt"
 *     [placement] origin = [0.45, 0.1, 0.1]   rot = [0, 0, 0]      (m, rad)
 *     [torch]   work = 45   travel = -10                            (degrees)
 *     [weave]   spec = "zigzag amp=0.002"  |  shape = "zigzag"  amp = 0.002 …
 *     [travel]  speed = 0.01  accel = 0.1  jerk = 1  overlap = 0   (m/s, m/s², m/s³, m)
 *     [run]     transport, duration, rate, out, log, model_ee_mass, force,
 *               abort_error, start_tol, start_tol_rad, lcm_url, can_if, realtime, can_dir
 *
 * Every key is one row of a table (jobfile.c) naming the `run` option it
 * stands for, its type and range: the job file is translated into those
 * options, the options given on the command line replace the file's
 * (including their alternatives: --seam replaces the file's seam file,
 * --robot-file its preset), and `run` parses the result as any command line —
 * one meaning for a key and its option. Paths in the file are relative to
 * the file's folder.
 *
 * Errors name FILE:LINE and the key: "job.toml:7: [travel] sped: unknown key
 * (did you mean 'speed'?)", "job.toml:3: [seam] spec: expected a string",
 * "job.toml:9: [travel] speed = 5: must be in (0, 2] m/s", parse errors with
 * the parser's line and column. Exit 2 (bad usage).
 *
 * Adding a section (sensor, process, …): add rows {section, key, option,
 * type, lo, hi} to `keys[]` in jobfile.c for the `run` options the section
 * sets; nothing else changes. TOML is read by toml++ (Debian
 * libtomlplusplus-dev), INI by inih (libinih-dev); both give the line of
 * every key.
 */
#ifndef WT_HOST_JOBFILE_H
#define WT_HOST_JOBFILE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One key = value of a job file, as read. */
typedef enum { WT_JF_NUM = 0, WT_JF_STR, WT_JF_BOOL, WT_JF_ARR, WT_JF_OTHER } wt_jf_type;
typedef struct {
    char section[48], key[48];
    int line;
    wt_jf_type type;
    double num;              /* NUM, BOOL (0/1) */
    char str[1024];          /* STR; INI values are strings (numbers parsed from them) */
    double arr[8];           /* ARR of numbers */
    int narr;                /* ARR: count; -1 if an element is not a number */
} wt_jf_entry;

typedef struct {
    wt_jf_entry *v;
    int n, cap;
} wt_jf_entries;

/* The readers: TOML (jobfile_toml.cpp) and INI (jobfile.c). -1 with
 * "FILE:LINE: …" in err. A key outside any section is an error. */
int wt_jf_read_toml(const char *path, wt_jf_entries *out, char *err, size_t errlen);
int wt_jf_read_ini(const char *path, wt_jf_entries *out, char *err, size_t errlen);
int wt_jf_push(wt_jf_entries *e, const wt_jf_entry *x);

/* `weldtrack run … --job F …`: read F, merge with argv (the command line
 * wins) and call run_fn on the result. Returns run_fn's exit code, or 2. */
int wt_jobfile_run(int argc, char **argv, int (*run_fn)(int, char **));

/* The merged command line (for tests): *out_argv (malloc'd, with its
 * strings) = argv[0], the file's options not given in argv, then argv's own
 * (without --job F). Free with wt_jobfile_argv_free. -1 with a message. */
int wt_jobfile_argv(int argc, char **argv, int *out_argc, char ***out_argv, char *err, size_t errlen);
void wt_jobfile_argv_free(int argc, char **argv);

#ifdef __cplusplus
}
#endif
#endif
