/* textfile.c — read a text file the user named (textfile.h). */
#include "textfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int refuse(char *err, size_t errlen, const char *path, const char *what, int fd)
{
    snprintf(err, errlen, "%s: %s", path, what);
    if (fd >= 0) close(fd);
    return -1;
}

/* Open path non-blocking (a FIFO without a writer cannot hang) and check it
 * is a regular file of at most max_bytes: the fd (blocking again), or -1
 * with err set. */
static int open_checked(const char *path, size_t max_bytes, size_t *size, char *err, size_t errlen)
{
    if (!path || !*path) return refuse(err, errlen, path ? path : "", "cannot open: empty file name", -1);
    /* O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer */
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        char m[160];
        snprintf(m, sizeof m, "cannot open: %s", strerror(errno));
        return refuse(err, errlen, path, m, -1);
    }
    struct stat st;
    if (fstat(fd, &st) != 0) {
        char m[160];
        snprintf(m, sizeof m, "cannot open: %s", strerror(errno));
        return refuse(err, errlen, path, m, fd);
    }
    if (S_ISDIR(st.st_mode)) return refuse(err, errlen, path, "is a directory, not a file", fd);
    if (!S_ISREG(st.st_mode)) {
        const char *k = S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISSOCK(st.st_mode) ? "a socket"
                        : (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) ? "a device" : "not a file";
        char m[96];
        snprintf(m, sizeof m, "is not a regular file (%s)", k);
        return refuse(err, errlen, path, m, fd);
    }
    if ((unsigned long long)st.st_size > (unsigned long long)max_bytes) {
        char m[96];
        snprintf(m, sizeof m, "larger than %zu KiB (%lld bytes)", max_bytes / 1024, (long long)st.st_size);
        return refuse(err, errlen, path, m, fd);
    }
    const int fl = fcntl(fd, F_GETFL);
    if (fl >= 0) (void)fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    if (size) *size = (size_t)st.st_size;
    return fd;
}

int wt_check_user_file(const char *path, size_t max_bytes, char *err, size_t errlen)
{
    const int fd = open_checked(path, max_bytes, NULL, err, errlen);
    if (fd < 0) return -1;
    close(fd);
    return 0;
}

int wt_read_text_file(const char *path, size_t max_bytes, char **out, size_t *len, char *err, size_t errlen)
{
    *out = NULL;
    if (len) *len = 0;
    size_t size = 0;
    const int fd = open_checked(path, max_bytes, &size, err, errlen);
    if (fd < 0) return -1;
    /* the buffer: the file's size and one byte more (a file that grows while
     * we read is then seen), grown up to max_bytes + 1 */
    size_t cap = size + 2 < max_bytes + 1 ? size + 2 : max_bytes + 1;
    char *buf = malloc(cap);
    if (!buf) return refuse(err, errlen, path, "out of memory", fd);
    size_t n = 0;
    for (;;) { /* a file that grows while we read is cut at max_bytes + 1: then too large */
        if (n == cap) {
            const size_t nc = cap > (max_bytes + 1) / 2 ? max_bytes + 1 : 2 * cap;
            char *nb = realloc(buf, nc);
            if (!nb) {
                free(buf);
                return refuse(err, errlen, path, "out of memory", fd);
            }
            buf = nb;
            cap = nc;
        }
        const ssize_t r = read(fd, buf + n, cap - n);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            char m[160];
            snprintf(m, sizeof m, "read error: %s", strerror(errno));
            free(buf);
            return refuse(err, errlen, path, m, fd);
        }
        if (r == 0) break;
        n += (size_t)r;
        if (n > max_bytes) {
            char m[96];
            snprintf(m, sizeof m, "larger than %zu KiB", max_bytes / 1024);
            free(buf);
            return refuse(err, errlen, path, m, fd);
        }
    }
    close(fd);
    buf[n] = '\0';
    if (memchr(buf, '\0', n)) {
        free(buf);
        return refuse(err, errlen, path, "contains a NUL byte (not a text file)", -1);
    }
    *out = buf;
    if (len) *len = n;
    return 0;
}
