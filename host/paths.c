/* paths.c — data files and Python, installed or in the source tree (paths.h). */
#include "paths.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int exists(const char *p) { return access(p, R_OK) == 0; }

int wt_data_path(const char *rel, char *out, size_t len)
{
    const char *env = getenv("WELDTRACK_DATA");
    if (env && *env) {
        snprintf(out, len, "%s/%s", env, rel);
        if (exists(out)) return 0;
    }
    char exe[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        char *sl = strrchr(exe, '/');
        if (sl) {
            *sl = '\0';
            snprintf(out, len, "%s/../share/weldtrack/%s", exe, rel);
            if (exists(out)) return 0;
        }
    }
    snprintf(out, len, "%s/%s", WT_SRC_DIR, rel);
    return exists(out) ? 0 : -1;
}

void wt_python_path(char *out, size_t len)
{
    const char *py = getenv("WELDTRACK_PYTHON");
    if (py && *py) { snprintf(out, len, "%s", py); return; }
    snprintf(out, len, "%s/.venv/bin/python", WT_SRC_DIR);
    if (access(out, X_OK) == 0) return;
    snprintf(out, len, "python3");
}
