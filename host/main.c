/* weldtrack — the host command line. One binary; the subcommands and their
 * options are the commands table (commands.def), the conventions every
 * subcommand gets (--opt=value, repeated options refused, unit suffixes)
 * are cliopts.h. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cliopts.h"
#include "version.h" /* generated: WT_VERSION */

static void usage(FILE *f)
{
    fprintf(f, "usage: weldtrack COMMAND [options]   (weldtrack help COMMAND, or COMMAND --help, for each)\n"
               "       weldtrack --version | version | --bash-completion\n\n"
               "Controller firmware host tool for robotized arc welding of complex seams.\n\n"
               "commands:\n");
    for (int i = 0; i < cli_n_commands; ++i) fprintf(f, "  %-8s %s\n", cli_commands[i].name, cli_commands[i].summary);
    fprintf(f, "\nOptions take --opt VALUE or --opt=VALUE; each is given once (those marked repeatable\n"
               "may be repeated). Lengths, speeds, angles, times, accelerations and rates take a unit:\n"
               "2mm, 10mm/s, 60cm/min, 45deg, 2min, 100mm/s^2, 2kHz (a bare number is SI: m, m/s, rad,\n"
               "s, m/s^2, Hz — or what the option says).\n");
    fprintf(f, "\nrobots: %s (or --robot-file F, format in docs/robot-file.md)\n", cli_robot_list());
}

/* Commands that report a usage error themselves (run --json: the one JSON
 * object on every outcome): given the command's argv and the reason, they
 * print it their way and return the exit code. */
int cmd_run_refuse(int argc, char **argv, const char *why);
static const struct {
    const char *name;
    int (*refuse)(int argc, char **argv, const char *why);
} refusers[] = { { "run", cmd_run_refuse } };

static const cli_command *find_command(const char *name)
{
    for (int i = 0; i < cli_n_commands; ++i)
        if (!strcmp(name, cli_commands[i].name)) return &cli_commands[i];
    return NULL;
}

static int version(int argc, char **argv)
{
    if (argc > 2) {
        fprintf(stderr, "weldtrack %s: takes no arguments (got '%s')\n", argv[1], argv[2]);
        return WT_EXIT_USAGE;
    }
    printf("weldtrack %s\n", WT_VERSION);
    return WT_EXIT_OK;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return WT_EXIT_USAGE;
    }
    const char *a = argv[1];
    if (!strcmp(a, "--help") || !strcmp(a, "-h") || (!strcmp(a, "help") && argc == 2)) {
        usage(stdout);
        return WT_EXIT_OK;
    }
    if (!strcmp(a, "--version") || !strcmp(a, "version")) return version(argc, argv);
    if (!strcmp(a, "--bash-completion")) {
        cli_print_bash_completion(stdout);
        return WT_EXIT_OK;
    }
    if (!strcmp(a, "help")) {
        const cli_command *c = find_command(argv[2]);
        if (!c || argc > 3) {
            fprintf(stderr, "weldtrack help: %s '%s' (commands:", c ? "one command, not" : "unknown command",
                    c ? argv[3] : argv[2]);
            for (int i = 0; i < cli_n_commands; ++i) fprintf(stderr, " %s", cli_commands[i].name);
            fprintf(stderr, ")\n");
            return WT_EXIT_USAGE;
        }
        char *hargv[] = { (char *)c->name, (char *)"--help", NULL };
        return c->fn(2, hargv);
    }
    const cli_command *c = find_command(a);
    if (!c) {
        fprintf(stderr, "weldtrack: unknown command '%s'\n\n", a);
        usage(stderr);
        return WT_EXIT_USAGE;
    }
    int nargc;
    char **nargv;
    char why[512];
    const int rc = cli_normalize(c->name, argc - 1, argv + 1, &nargc, &nargv, why, sizeof why);
    if (rc) {
        /* a command whose refusals are a JSON object (run --json) makes this one too */
        for (size_t i = 0; i < sizeof refusers / sizeof refusers[0]; ++i)
            if (!strcmp(refusers[i].name, c->name)) return refusers[i].refuse(argc - 1, argv + 1, why);
        cli_err(c->name, "%s", why);
        return rc;
    }
    return c->fn(nargc, nargv);
}
