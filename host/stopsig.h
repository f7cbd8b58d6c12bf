/*
 * stopsig.h — SIGINT/SIGTERM as a request to stop, the one handler of every
 * weldtrack process that runs until told otherwise: the supervisor
 * (`weldtrack run`: end the run with its summary, "interrupted"), the
 * controller process (`weldtrack ctrl`: 0 V, brakes, exit 0) and the
 * simulator's I/O modes (`weldtrack sim --io lcm|can`: exit 0).
 *
 * A signal is process-wide, so the flag is too (the one file-scope variable
 * a signal handler needs): every loop of the process polls wt_stopsig().
 * install() clears the flag and saves the previous dispositions; restore()
 * puts them back (the supervisor does, so a caller's own handling resumes).
 * No SA_RESTART: a blocking call returns EINTR and the loop looks at the flag.
 * Host only.
 */
#ifndef WT_HOST_STOPSIG_H
#define WT_HOST_STOPSIG_H

#include <signal.h>

typedef struct {
    struct sigaction old_int, old_term;
} wt_stopsig_saved;

/* Catch SIGINT and SIGTERM; the flag is cleared. saved may be NULL (the
 * process never restores). */
void wt_stopsig_install(wt_stopsig_saved *saved);
void wt_stopsig_restore(const wt_stopsig_saved *saved);
/* The signal caught since install (SIGINT or SIGTERM), 0 if none. */
int wt_stopsig(void);

#endif
