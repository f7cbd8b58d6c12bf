/* cliopts.c — the command-line conventions from the commands table (cliopts.h). */
#include "cliopts.h"

#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "robotfile.h" /* wt_robot_preset_names */
#include "units.h"

#define WT_CMD(name, summary) int cmd_##name(int argc, char **argv);
#define WT_OPT(cmd, name, flags, kind)
#include "commands.def"
#undef WT_CMD
#undef WT_OPT

const cli_command cli_commands[] = {
#define WT_CMD(name, summary) { #name, summary, cmd_##name },
#define WT_OPT(cmd, name, flags, kind)
#include "commands.def"
#undef WT_CMD
#undef WT_OPT
};
const int cli_n_commands = (int)(sizeof cli_commands / sizeof cli_commands[0]);

const cli_opt cli_opts[] = {
#define WT_CMD(name, summary)
#define WT_OPT(cmd, name, flags, kind) { #cmd, name, flags, kind },
#include "commands.def"
#undef WT_CMD
#undef WT_OPT
};
const int cli_n_opts = (int)(sizeof cli_opts / sizeof cli_opts[0]);

const cli_opt *cli_opt_find(const char *cmd, const char *name)
{
    for (int i = 0; i < cli_n_opts; ++i)
        if (!strcmp(cli_opts[i].cmd, cmd) && !strcmp(cli_opts[i].name, name)) return &cli_opts[i];
    return NULL;
}

wt_qty cli_kind_qty(cli_kind k, int element)
{
    switch (k) {
    case K_LENGTH: return WT_Q_LENGTH;
    case K_SPEED: return WT_Q_SPEED;
    case K_ANGLE: return WT_Q_ANGLE;
    case K_TIME: return WT_Q_TIME;
    case K_POSE: return element < 3 ? WT_Q_LENGTH : WT_Q_ANGLE;
    case K_ACCEL: return WT_Q_ACCEL;
    case K_JERK: return WT_Q_JERK;
    case K_FREQ: return WT_Q_FREQUENCY;
    case K_NONE:
    case K_FILE: break;
    }
    return WT_Q_NONE;
}

int cli_convert(const char *value, cli_kind k, char *out, size_t outlen, char *why, size_t whylen)
{
    if (strlen(value) >= outlen / 2) { /* conversions can lengthen a token to %.17g */
        snprintf(why, whylen, "value too long");
        return -1;
    }
    size_t o = 0;
    int element = 0;
    const char *p = value;
    for (;;) {
        const size_t n = strcspn(p, ",:");
        char tok[256];
        if (n >= sizeof tok) { snprintf(why, whylen, "value too long"); return -1; }
        memcpy(tok, p, n);
        tok[n] = '\0';
        double v;
        const wt_qty q = cli_kind_qty(k, element);
        int wrote;
        /* a bare number (or what is no number at all) as written: the command judges it */
        if (k == K_NONE || k == K_FILE || wt_parse_number(tok, &v) == WT_NUM_OK || wt_parse_quantity(tok, q, 1.0, &v) == WT_NUM_JUNK) {
            wrote = snprintf(out + o, outlen - o, "%s", tok);
        } else {
            const int r = wt_parse_quantity(tok, q, 1.0, &v);
            if (r) {
                wt_qty_why(r, tok, q, why, whylen);
                return -1;
            }
            wrote = snprintf(out + o, outlen - o, "%.17g", v);
        }
        if (wrote < 0 || (size_t)wrote >= outlen - o) { snprintf(why, whylen, "value too long"); return -1; }
        o += (size_t)wrote;
        p += n;
        if (!*p) break;
        if (o + 1 >= outlen) { snprintf(why, whylen, "value too long"); return -1; }
        out[o++] = *p++;
        out[o] = '\0';
        ++element;
    }
    return 0;
}

int cli_normalize(const char *cmd, int argc, char **argv, int *nargc, char ***nargv, char *why, size_t whylen)
{
    /* each argument yields at most two (--opt=value), plus the terminating NULL;
     * converted values live behind the pointers in the same block (one free) */
    const size_t nptr = (size_t)(2 * argc + 1), conv_max = 1024;
    char **out = calloc(1, nptr * sizeof *out + (size_t)argc * conv_max);
    char *arena = (char *)(out + nptr);
    unsigned char *seen = calloc((size_t)cli_n_opts + 1, 1);
    if (!out || !seen) {
        snprintf(why, whylen, "out of memory");
        free(out);
        free(seen);
        return WT_EXIT_USAGE;
    }
    int n = 0;
    out[n++] = argv[0];
    for (int i = 1; i < argc; ++i) {
        char *a = argv[i];
        if (strncmp(a, "--", 2) != 0 || !strcmp(a, "--") || !strcmp(a, "--help")) {
            out[n++] = a;
            continue;
        }
        char name[64];
        const char *eq = strchr(a, '=');
        const size_t len = eq ? (size_t)(eq - a) : strlen(a);
        if (len >= sizeof name) {
            out[n++] = a;
            continue;
        }
        memcpy(name, a, len);
        name[len] = '\0';
        const cli_opt *o = cli_opt_find(cmd, name);
        if (!o) { /* not in the table: the command reports it */
            out[n++] = a;
            continue;
        }
        const int idx = (int)(o - cli_opts);
        if (seen[idx] && !(o->flags & O_REP)) {
            snprintf(why, whylen, "%s given twice: give it once (see weldtrack %s --help)", name, cmd);
            goto usage;
        }
        seen[idx] = 1;
        out[n++] = (char *)o->name;
        if (!(o->flags & (O_VAL | O_MULTI))) {
            if (eq) {
                snprintf(why, whylen, "%s takes no value (got '%s')", name, eq + 1);
                goto usage;
            }
            continue;
        }
        if (o->flags & O_MULTI) {
            if (eq) out[n++] = (char *)eq + 1;
            continue; /* the values follow as separate arguments, as before */
        }
        const char *v = eq ? eq + 1 : (i + 1 < argc ? argv[++i] : NULL);
        if (!v) continue; /* the command says it needs a value */
        if (o->kind == K_NONE || o->kind == K_FILE) {
            out[n++] = (char *)v;
            continue;
        }
        char buf[1024], cwhy[300]; /* sizeof buf == conv_max */
        if (cli_convert(v, o->kind, buf, sizeof buf, cwhy, sizeof cwhy)) {
            snprintf(why, whylen, "%s: %s", name, cwhy);
            goto usage;
        }
        const size_t vlen = strlen(buf) + 1; /* <= conv_max: one argument's share of the arena */
        memcpy(arena, buf, vlen);
        out[n++] = arena;
        arena += vlen;
    }
    out[n] = NULL;
    free(seen);
    *nargc = n;
    *nargv = out;
    return 0;
usage:
    free(seen);
    free(out);
    return WT_EXIT_USAGE;
}

void cli_print_bash_completion(FILE *f)
{
    fprintf(f, "# bash completion for weldtrack — generated from host/commands.def by `weldtrack --bash-completion`\n"
               "_weldtrack() {\n"
               "    local cur=\"${COMP_WORDS[COMP_CWORD]}\" prev=\"${COMP_WORDS[COMP_CWORD-1]}\" cmd=\"${COMP_WORDS[1]:-}\" opts\n"
               "    if [ \"$COMP_CWORD\" -eq 1 ]; then\n"
               "        COMPREPLY=( $(compgen -W \"");
    for (int i = 0; i < cli_n_commands; ++i) fprintf(f, "%s ", cli_commands[i].name);
    fprintf(f, "help version --help --version --bash-completion\" -- \"$cur\") )\n"
               "        return\n"
               "    fi\n"
               "    case \"$cmd\" in\n");
    for (int i = 0; i < cli_n_commands; ++i) {
        const char *c = cli_commands[i].name;
        /* the value of the previous word's option: a file, a preset */
        int files = 0;
        for (int k = 0; k < cli_n_opts; ++k) files |= !strcmp(cli_opts[k].cmd, c) && cli_opts[k].kind == K_FILE;
        if (files) {
            fprintf(f, "        %s) case \"$prev\" in ", c);
            int first = 1;
            for (int k = 0; k < cli_n_opts; ++k)
                if (!strcmp(cli_opts[k].cmd, c) && cli_opts[k].kind == K_FILE) {
                    fprintf(f, "%s%s", first ? "" : "|", cli_opts[k].name);
                    first = 0;
                }
            fprintf(f, ") COMPREPLY=( $(compgen -f -- \"$cur\") ); return ;; esac ;;\n");
        }
    }
    fprintf(f, "    esac\n"
               "    if [ \"$prev\" = --robot ]; then\n"
               "        COMPREPLY=( $(compgen -W \"");
    for (int i = 0; wt_robot_preset_names[i]; ++i) fprintf(f, "%s ", wt_robot_preset_names[i]);
    fprintf(f, "\" -- \"$cur\") )\n"
               "        return\n"
               "    fi\n"
               "    case \"$cmd\" in\n");
    for (int i = 0; i < cli_n_commands; ++i) {
        fprintf(f, "        %s) opts=\"", cli_commands[i].name);
        for (int k = 0; k < cli_n_opts; ++k)
            if (!strcmp(cli_opts[k].cmd, cli_commands[i].name)) fprintf(f, "%s ", cli_opts[k].name);
        fprintf(f, "--help\" ;;\n");
    }
    fprintf(f, "        help) COMPREPLY=( $(compgen -W \"");
    for (int i = 0; i < cli_n_commands; ++i) fprintf(f, "%s ", cli_commands[i].name);
    fprintf(f, "\" -- \"$cur\") ); return ;;\n"
               "        *) return ;;\n"
               "    esac\n"
               "    case \"$cur\" in\n"
               "        -*) COMPREPLY=( $(compgen -W \"$opts\" -- \"$cur\") ) ;;\n"
               "        *) COMPREPLY=( $(compgen -f -- \"$cur\") ) ;;\n"
               "    esac\n"
               "}\n"
               "complete -F _weldtrack weldtrack\n");
}
