/* child.c — child processes of the network supervisors (child.h). */
#include "child.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "wt_clock.h"

int wt_child_spawn(wt_child *c, const char *name, const char *exe, char *const argv[], int out_fd, int err_fd)
{
    memset(c, 0, sizeof *c);
    c->name = name;
    char self[4096];
    if (!exe) { /* this very binary, by its name (so the child's comm is "weldtrack") */
        const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
        if (n > 0) self[n] = '\0';
        else snprintf(self, sizeof self, "/proc/self/exe");
        exe = self;
    }
    const pid_t parent = getpid();
    fflush(NULL);
    const pid_t pid = fork();
    if (pid < 0) return -errno;
    if (pid == 0) {
        setpgid(0, 0);
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(127);
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        if (out_fd >= 0) dup2(out_fd, STDOUT_FILENO);
        else dup2(STDERR_FILENO, STDOUT_FILENO);
        if (err_fd >= 0) dup2(err_fd, STDERR_FILENO);
        execv(exe, argv);
        fprintf(stderr, "weldtrack run: cannot start %s (%s): %s\n", name, exe, strerror(errno));
        _exit(127);
    }
    setpgid(pid, pid);
    c->pid = pid;
    c->alive = 1;
    return 0;
}

int wt_child_reap(wt_child *c)
{
    if (!c->alive) return 0;
    int st;
    if (waitpid(c->pid, &st, WNOHANG) == c->pid) {
        c->alive = 0;
        c->status = st;
        return 1;
    }
    return 0;
}

void wt_child_describe(const wt_child *c, char *buf, size_t n)
{
    if (WIFEXITED(c->status))
        snprintf(buf, n, "%s (pid %d) exited with status %d", c->name, (int)c->pid, WEXITSTATUS(c->status));
    else if (WIFSIGNALED(c->status))
        snprintf(buf, n, "%s (pid %d) was killed by signal %d (%s)", c->name, (int)c->pid, WTERMSIG(c->status),
                 strsignal(WTERMSIG(c->status)));
    else
        snprintf(buf, n, "%s (pid %d) ended (status 0x%x)", c->name, (int)c->pid, (unsigned)c->status);
}

void wt_child_teardown(wt_child *cs, int n, double wait_s)
{
    for (int i = 0; i < n; ++i) {
        wt_child *c = &cs[i];
        if (!c->alive || wt_child_reap(c)) continue;
        kill(c->pid, SIGTERM);
        c->killed_by_us = 1;
        const double t0 = wt_mono_s();
        while (c->alive && wt_mono_s() - t0 < wait_s) {
            if (wt_child_reap(c)) break;
            const struct timespec w = { 0, 10000000 };
            nanosleep(&w, NULL);
        }
        if (c->alive) {
            cli_err("run", "%s (pid %d) did not stop within %.0f s of SIGTERM: killed", c->name, (int)c->pid, wait_s);
            kill(c->pid, SIGKILL);
            waitpid(c->pid, &c->status, 0);
            c->alive = 0;
        }
    }
    for (int i = 0; i < n; ++i) {
        const wt_child *c = &cs[i];
        const int clean = (WIFEXITED(c->status) && WEXITSTATUS(c->status) == 0) ||
                          (WIFSIGNALED(c->status) && WTERMSIG(c->status) == SIGTERM);
        if (c->killed_by_us && !clean) {
            char b[200];
            wt_child_describe(c, b, sizeof b);
            cli_err("run", "%s", b);
        }
    }
}
