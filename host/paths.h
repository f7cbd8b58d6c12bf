/*
 * paths.h — where the host finds its data files and Python, installed or in
 * the source tree: scripts (plot_run.py, dxf_points.py) are looked up in
 * $WELDTRACK_DATA, then beside the executable (../share/weldtrack/, as `make
 * install` lays them out), then the source tree the binary was built from;
 * Python is $WELDTRACK_PYTHON, the source tree's .venv, or python3 on PATH.
 * Host only.
 */
#ifndef WT_HOST_PATHS_H
#define WT_HOST_PATHS_H

#include <stddef.h>

/* The first existing of the places above for `rel` (e.g. "scripts/plot_run.py");
 * 0, or -1 (out holds the source-tree path, for the message). */
int wt_data_path(const char *rel, char *out, size_t len);

/* The Python to run the scripts with (a path, or "python3" for PATH). */
void wt_python_path(char *out, size_t len);

#endif
