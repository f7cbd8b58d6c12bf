/* libFuzzer target: job files (host/jobfile.h), TOML (toml++) and INI
 * (inih), translated into `run` options. Byte 0 bit 0 picks the format
 * (set: INI, clear: TOML); the rest is the file, written to a private
 * temporary folder and read by the readers as `run --job F` would.
 * Properties: the translation either fails with a message or gives a
 * command line that starts with "run", whose every option is one of run's
 * in the commands table (host/commands.def), with its value where the table
 * says it takes one; every string is NUL-terminated (ASan sees the rest). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cliopts.h"
#include "fuzz.h"
#include "jobfile.h"

/* The commands themselves are not under test: the table's functions as stubs. */
#define WT_CMD(name, summary) \
    int cmd_##name(int argc, char **argv) { (void)argc; (void)argv; abort(); }
#define WT_OPT(cmd, name, flags, kind)
#include "commands.def"
#undef WT_CMD
#undef WT_OPT

static char dir[256], path[320];

/* every input in its own folder, removed after it (libFuzzer may end
 * without running atexit handlers) */
static void cleanup(void)
{
    unlink(path);
    rmdir(dir);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n < 1 || n > (1u << 16)) return 0;
    const char *t = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/wt-fuzz-jobfile-XXXXXX", t && *t ? t : "/tmp");
    if (!mkdtemp(dir)) abort();
    snprintf(path, sizeof path, "%s/job.%s", dir, data[0] & 1u ? "ini" : "toml");
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    if (n > 1 && fwrite(data + 1, 1, n - 1, f) != n - 1) abort();
    fclose(f);

    char *argv[] = { "run", "--job", path, NULL };
    int oc = 0;
    char **ov = NULL;
    char err[1024] = "";
    if (wt_jobfile_argv(3, argv, &oc, &ov, err, sizeof err) != 0) {
        FUZZ_ASSERT(err[0] != '\0'); /* a refusal says why */
        FUZZ_ASSERT(memchr(err, '\0', sizeof err) != NULL);
        cleanup();
        return 0;
    }
    FUZZ_ASSERT(oc >= 1 && ov && !strcmp(ov[0], "run"));
    for (int i = 1; i < oc; ++i) {
        FUZZ_ASSERT(ov[i] != NULL);
        const cli_opt *o = cli_opt_find("run", ov[i]);
        if (!o) {
            fprintf(stderr, "the job file gave run an option it does not have: '%s'\n", ov[i]);
            FUZZ_ASSERT(o != NULL);
        }
        FUZZ_ASSERT(strcmp(ov[i], "--job")); /* the file itself is not passed on */
        if (o->flags & O_VAL) {
            FUZZ_ASSERT(i + 1 < oc && ov[i + 1] != NULL);
            (void)strlen(ov[++i]);
        }
    }
    wt_jobfile_argv_free(oc, ov);
    cleanup();
    return 0;
}
