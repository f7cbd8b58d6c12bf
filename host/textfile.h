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
 */
#ifndef WT_HOST_TEXTFILE_H
#define WT_HOST_TEXTFILE_H

#include <stddef.h>

int wt_read_text_file(const char *path, size_t max_bytes, char **out, size_t *len, char *err, size_t errlen);

#endif
