/*
 * textfile.h — read a whole text file the user named (a robot file, a seam
 * file), refusing what would hang or mislead instead of reading it. Host only.
 *
 * wt_read_text_file(path, max_bytes, out, len, err, errlen): the file's bytes
 * in a malloc'd NUL-terminated buffer (*out, free() it; *len without the
 * NUL). Returns 0, or -1 with one line "PATH: what" in err and *out NULL:
 *   cannot open: <strerror>          (missing, no permission, …)
 *   is a directory
 *   is not a regular file (a FIFO | a device | a socket)
 *                                    — opened non-blocking, so a FIFO without a
 *                                      writer cannot hang the command
 *   larger than N KiB                (max_bytes, checked before reading)
 *   contains a NUL byte (not a text file)
 *   read error: <strerror>
 *
 * wt_check_user_file(path, max_bytes, err, errlen): the same checks (up to
 * the size) without reading, for a file a library or a converter will read
 * itself (a job file, a URDF, a DXF): 0, or -1 with err as above. A path
 * swapped for a FIFO between the check and the library's open is not
 * caught (a command line's race, not an attack surface).
 */
#ifndef WT_HOST_TEXTFILE_H
#define WT_HOST_TEXTFILE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

int wt_read_text_file(const char *path, size_t max_bytes, char **out, size_t *len, char *err, size_t errlen);
int wt_check_user_file(const char *path, size_t max_bytes, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
