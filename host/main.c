/* weldtrack — the host command line. One binary, subcommands in commands.def. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

#define WT_CMD(name, summary) int cmd_##name(int argc, char **argv);
#include "commands.def"
#undef WT_CMD

typedef struct {
    const char *name;
    const char *summary;
    int (*fn)(int, char **);
} command_t;

static const command_t commands[] = {
#define WT_CMD(name, summary) { #name, summary, cmd_##name },
#include "commands.def"
#undef WT_CMD
};

static void usage(FILE *f)
{
    fprintf(f, "usage: weldtrack COMMAND [options]   (weldtrack COMMAND --help for each)\n\n"
               "Controller firmware host tool for robotized arc welding of complex seams.\n\n"
               "commands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i)
        fprintf(f, "  %-8s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\nrobots: %s (or --robot-file F, format in docs/robot-file.md)\n", cli_robot_list());
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return WT_EXIT_USAGE;
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return WT_EXIT_OK;
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; ++i)
        if (!strcmp(argv[1], commands[i].name)) return commands[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "weldtrack: unknown command '%s'\n\n", argv[1]);
    usage(stderr);
    return WT_EXIT_USAGE;
}
