/*
 * child.h — the child processes of `weldtrack run` over a network transport
 * (the controller and the simulator as two processes): start, watch, stop.
 *
 * A child runs this very binary (/proc/self/exe, so it is the same build)
 * or an explicit path, in its own process group (a terminal Ctrl-C goes to
 * the supervisor, which stops the children in order: the controller first,
 * so it writes 0 V with brakes), and dies with SIGTERM if the supervisor
 * dies (PR_SET_PDEATHSIG), which lets the controller still write 0 V.
 * Host only; negative errno on failure.
 */
#ifndef WT_HOST_CHILD_H
#define WT_HOST_CHILD_H

#include <stddef.h>
#include <sys/types.h>

typedef struct {
    pid_t pid;
    const char *name;   /* for messages: "weldtrack ctrl" */
    int alive;
    int status;         /* waitpid status once dead */
    int killed_by_us;   /* the supervisor sent SIGTERM/SIGKILL */
} wt_child;

/* Start argv (argv[0] is only the displayed name when exe is NULL: the
 * child runs this binary). out_fd/err_fd (>= 0) replace the child's stdout /
 * stderr; -1 keeps the supervisor's (stdout then goes to stderr, so the
 * supervisor's own stdout stays its JSON/summary). */
int wt_child_spawn(wt_child *c, const char *name, const char *exe, char *const argv[], int out_fd, int err_fd);

/* 1 if the child has died since the last look (status filled), else 0. */
int wt_child_reap(wt_child *c);

/* "weldtrack sim (pid 123) exited with status 2" / "... was killed by signal 9 (Killed)". */
void wt_child_describe(const wt_child *c, char *buf, size_t n);

/* Stop the children in the given order: SIGTERM, wait up to wait_s for it,
 * then SIGKILL (said on stderr). A child that then ended other than by exit
 * 0 or our SIGTERM is reported on stderr. */
void wt_child_teardown(wt_child *cs, int n, double wait_s);

#endif
