/*
 * outputs.h — the files of `weldtrack run` (docs/run.md, "--out DIR"):
 * checked before anything moves, written after the run.
 */
#ifndef WT_HOST_RUN_OUTPUTS_H
#define WT_HOST_RUN_OUTPUTS_H

#include <stddef.h>

#include "run.h"

/* Before anything moves: --out DIR exists or is made now and is a writable
 * directory; --log FILE can be created (its directory is writable) or is a
 * writable regular file. 0, or -1 with "--out DIR: why" in err. */
int wt_run_check_outputs(const wt_run_opts *o, char *err, size_t errlen);

/* After the run: --log FILE (an LCM log of the records, unless the transport
 * wrote it live), --out DIR/run.csv, run.lcmlog, the plots. 0, or 1 when a
 * file could not be written (said on stderr). */
int wt_run_write_outputs(const wt_run_log *L, const wt_robot_desc *d, const wt_run_opts *o);

#endif
