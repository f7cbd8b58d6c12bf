/*
 * runrec.h — the files a two-process run leaves for its supervisor: the
 * controller's per-cycle record, the simulator's true trajectory, and the
 * key/value statistics both processes write at exit. `weldtrack run
 * --transport can` merges the first two into a wt_run_log (by time) for
 * wt_run_summarise; a bus carries only encoder counts, so the truth must
 * come from the simulator's own file.
 *
 * Record file (`weldtrack ctrl --record FILE`, written by the controller
 * process's host loop, never by the firmware): a header, then one record per
 * control cycle:
 *     wt_ctlrec_hdr   magic "WTCTLRC1", record size, joints, period
 *     wt_ctlrec       CLOCK_MONOTONIC at the start of the cycle + the cycle's
 *                     wt_ctl_telemetry (the struct as compiled: the file is
 *                     for the same build on the same machine)
 * Truth file (`weldtrack sim --io can --truth-out FILE`): a header, then one
 * record per simulated period, taken when that period's joint states are sent:
 *     wt_truth_hdr    magic "WTTRUTH1", record size, joints, period
 *     wt_truth_rec    CLOCK_MONOTONIC of the send, sim time, q, q̇, the tool's
 *                     contact force, the step's wall time, the command applied
 * Stats files: text, one "key value" per line (value: a number or a word);
 * wt_kv_* read them.
 *
 * Host only (stdio). Errors: -errno, or -EPROTO for a file that is not of
 * the kind (bad magic, record size or truncated header).
 */
#ifndef WT_HOST_RUNREC_H
#define WT_HOST_RUNREC_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "wt_ctl.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    char magic[8];          /* "WTCTLRC1" */
    uint32_t rec_size;      /* sizeof(wt_ctlrec) */
    uint32_t n;             /* joints */
    double period_s;
} wt_ctlrec_hdr;

typedef struct {
    uint64_t mono_ns;       /* CLOCK_MONOTONIC when the cycle started */
    wt_ctl_telemetry tm;
} wt_ctlrec;

typedef struct {
    char magic[8];          /* "WTTRUTH1" */
    uint32_t rec_size;      /* sizeof(wt_truth_rec) */
    uint32_t n;
    double period_s;
} wt_truth_hdr;

typedef struct {
    uint64_t mono_ns;            /* CLOCK_MONOTONIC when this period's joint states went out */
    uint64_t period;             /* 0, 1, ...: periods stepped */
    double t_s;                  /* simulation time of the sample (end of the period) */
    double q[WT_MAX_JOINTS];     /* rad | m */
    double qd[WT_MAX_JOINTS];    /* rad/s | m/s */
    double force_N[3];           /* contact force on the tool, world */
    double normal_force_N;       /* along the workpiece normal */
    float step_us;               /* wall time from the command's arrival (lockstep) or the period's
                                    start (real time) to the last joint frame sent */
    uint8_t drive_enable, arc_on, brake, cmd_ok; /* the command applied; cmd_ok 0: none usable */
} wt_truth_rec;

/* Open for writing and write the header. */
int wt_ctlrec_create(FILE **f, const char *path, int n, double period_s);
int wt_truth_create(FILE **f, const char *path, int n, double period_s);

/* Read a whole file into a malloc'd array (*v, *count). Free with free(). */
int wt_ctlrec_load(const char *path, wt_ctlrec_hdr *h, wt_ctlrec **v, size_t *count);
int wt_truth_load(const char *path, wt_truth_hdr *h, wt_truth_rec **v, size_t *count);

/* Key/value stats. A file is read into a wt_kv (up to WT_KV_MAX entries). */
#define WT_KV_MAX 256
typedef struct {
    int n;
    char key[WT_KV_MAX][48];
    char val[WT_KV_MAX][80];
} wt_kv;

int wt_kv_load(const char *path, wt_kv *kv);
/* The value of key as a number (def if missing or not a number), or the text (NULL if missing). */
double wt_kv_num(const wt_kv *kv, const char *key, double def);
const char *wt_kv_str(const wt_kv *kv, const char *key);

#ifdef __cplusplus
}
#endif
#endif
