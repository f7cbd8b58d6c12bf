/* stopsig.c — the stop request (stopsig.h). */
#include "stopsig.h"

#include <string.h>

static volatile sig_atomic_t g_caught; /* process-wide, as the signal is */

static void on_signal(int sig) { g_caught = sig; }

void wt_stopsig_install(wt_stopsig_saved *saved)
{
    struct sigaction sa, o1, o2;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    g_caught = 0;
    sigaction(SIGINT, &sa, &o1);
    sigaction(SIGTERM, &sa, &o2);
    if (saved) {
        saved->old_int = o1;
        saved->old_term = o2;
    }
}

void wt_stopsig_restore(const wt_stopsig_saved *saved)
{
    if (!saved) return;
    sigaction(SIGINT, &saved->old_int, NULL);
    sigaction(SIGTERM, &saved->old_term, NULL);
}

int wt_stopsig(void) { return (int)g_caught; }
