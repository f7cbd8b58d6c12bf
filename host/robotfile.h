/*
 * robotfile.h — read robot files (docs/robot-file.md) into a wt_robot.
 *
 * Host side only (uses stdio). The firmware never parses: it gets the filled,
 * validated `wt_robot`.
 *
 * Errors are reported as one line "FILE:LINE: what is wrong" in err (a line
 * of 0 means the whole file, e.g. "no joints"). Every error returns -1 and
 * leaves *out unspecified; success returns 0 with a robot that passed
 * wt_robot_validate().
 *
 * The presets (rtt, rr_planar, pp_gantry, rp_helix, ur5, ir16) are the files in
 * robots/, embedded in the binary at build time, so `--robot NAME` and
 * `--robot-file robots/NAME.robot` are the same robot by construction.
 */
#ifndef WT_HOST_ROBOTFILE_H
#define WT_HOST_ROBOTFILE_H

#include <stddef.h>
#include "wt_robot.h"
#include "units.h" /* wt_parse_number, wt_parse_quantity: the numbers robot files hold */

#ifdef __cplusplus
extern "C" {
#endif

/* wt_robot_desc (the model and the file's names) is in firmware/wt_robot.h. */

/* Parse text (NUL-terminated). fname is used only in messages. */
int wt_robotfile_parse(const char *text, const char *fname, wt_robot_desc *out, char *err,
                       size_t errlen);

/* Read and parse a file. An unreadable file is "FILE: cannot open: <strerror>". */
int wt_robotfile_load(const char *path, wt_robot_desc *out, char *err, size_t errlen);

/* A preset by name; unknown names give "unknown robot 'X' (known: …)". */
int wt_robot_preset(const char *name, wt_robot_desc *out, char *err, size_t errlen);

/* The embedded text of a preset, or NULL. */
const char *wt_robot_preset_text(const char *name);

/* NULL-terminated list of preset names. */
extern const char *const wt_robot_preset_names[];

#ifdef __cplusplus
}
#endif
#endif
