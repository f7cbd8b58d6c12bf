/* jobfile.c — job files for `weldtrack run --job F` (jobfile.h): the key
 * table, the INI reader, the merge with the command line. */
#include "jobfile.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "cliopts.h"
#include "seamspec.h"
#include "textfile.h"
#include "units.h"
#include "wt_weave.h" /* the weave range table: the firmware's check */

#define WT_JOBFILE_MAX (1u << 20) /* 1 MiB: a job file names its seam file, it does not hold one */

/* ------------------------------------------------------------ the keys */

typedef enum {
    K_NUM,   /* a number in [lo, hi] → OPTION VALUE */
    K_STR,   /* a string → OPTION VALUE */
    K_PATH,  /* a path, relative to the job file's folder → OPTION PATH */
    K_BOOL,  /* true/false → OPTION on|off */
    K_FLAG,  /* true: OPTION alone; false: nothing */
    K_WORD,  /* one of `words` → OPTION WORD */
    K_PLACE, /* x,y,z → appended to the seam spec as KEY=x,y,z */
    K_TORCH, /* degrees in (−85, 85) → --torch "KEY=DEG …" */
    K_SPIN,  /* "free" | "fixed" | degrees within ±720 → --torch "… spin=V" (issue 18) */
    K_WEAVE, /* a weave key → --weave "SHAPE KEY=V …" (shape: the SHAPE word) */
} ktype;

typedef struct {
    const char *section, *key, *option;
    ktype type;
    double lo, hi;           /* K_NUM: the range; lo_open: lo excluded */
    int lo_open;
    const char *words;       /* K_WORD: "a|b|c" */
    const char *group;       /* options that replace each other (the command line's wins) */
    const char *what;        /* unit / meaning, for messages */
} krow;

/* Sections other issues add (sensor, process): append rows here. */
static const krow keys[] = {
    { "robot", "preset", "--robot", K_STR, 0, 0, 0, NULL, "robot", "a preset name (weldtrack robot --list)" },
    { "robot", "file", "--robot-file", K_PATH, 0, 0, 0, NULL, "robot", "a robot file" },
    { "seam", "spec", "--seam", K_STR, 0, 0, 0, NULL, "seam", "KIND key=value …" },
    { "seam", "file", "--seam-file", K_PATH, 0, 0, 0, NULL, "seam", "a seam file" },
    { "placement", "origin", "origin", K_PLACE, 0, 0, 0, NULL, "seam", "x, y, z in m" },
    { "placement", "rot", "rot", K_PLACE, 0, 0, 0, NULL, "seam", "rotation vector rx, ry, rz in rad" },
    { "torch", "work", "work", K_TORCH, -85, 85, 1, NULL, "torch", "degrees" },
    { "torch", "travel", "travel", K_TORCH, -85, 85, 1, NULL, "torch", "degrees (> 0 push)" },
    { "torch", "spin", "spin", K_SPIN, -720, 720, 0, "free|fixed", "torch", "\"free\", \"fixed\" or degrees about the torch axis" },
    { "weave", "spec", "--weave", K_STR, 0, 0, 0, NULL, "weave", "SHAPE key=value …" },
    { "weave", "shape", "shape", K_WEAVE, 0, 0, 0, "none|zigzag|sine|circle|trapezoid", "weave", "the weave shape" },
    { "weave", "amp", "amp", K_WEAVE, 0, 0.1, 1, NULL, "weave", "m" },
    { "weave", "width", "width", K_WEAVE, 0, 0.2, 1, NULL, "weave", "m" },
    { "weave", "freq", "freq", K_WEAVE, 0, 100, 1, NULL, "weave", "Hz" },
    { "weave", "length", "length", K_WEAVE, 0, 1, 1, NULL, "weave", "m of travel per period" },
    { "weave", "height", "height", K_WEAVE, -0.1, 0.1, 0, NULL, "weave", "m" },
    { "weave", "bias", "bias", K_WEAVE, -0.1, 0.1, 0, NULL, "weave", "m" },
    { "weave", "dwell", "dwell", K_WEAVE, 0, 100, 0, NULL, "weave", "s (or m with length)" },
    { "weave", "dwell_left", "dwell_left", K_WEAVE, 0, 100, 0, NULL, "weave", "s" },
    { "weave", "dwell_centre", "dwell_centre", K_WEAVE, 0, 100, 0, NULL, "weave", "s" },
    { "weave", "dwell_right", "dwell_right", K_WEAVE, 0, 100, 0, NULL, "weave", "s" },
    { "weave", "round", "round", K_WEAVE, 0, 0.5, 1, NULL, "weave", "fraction of a move" },
    { "weave", "ramp", "ramp", K_WEAVE, 0, 10, 0, NULL, "weave", "m" },
    { "travel", "speed", "--speed", K_NUM, 0, 2, 1, NULL, NULL, "m/s" },
    { "travel", "accel", "--accel", K_NUM, 0, 100, 1, NULL, NULL, "m/s²" },
    { "travel", "jerk", "--jerk", K_NUM, 0, 10000, 1, NULL, NULL, "m/s³" },
    { "travel", "overlap", "--overlap", K_NUM, 0, 1, 0, NULL, NULL, "m past the start of a closed seam" },
    { "run", "transport", "--transport", K_WORD, 0, 0, 0, "inproc|lcm|can", NULL, "the transport" },
    { "run", "duration", "--duration", K_NUM, 0, 36000, 1, NULL, NULL, "s" },
    { "run", "rate", "--rate", K_NUM, 100, 10000, 0, NULL, NULL, "Hz" },
    { "run", "out", "--out", K_PATH, 0, 0, 0, NULL, NULL, "a directory" },
    { "run", "log", "--log", K_PATH, 0, 0, 0, NULL, NULL, "an LCM log file" },
    { "run", "model_ee_mass", "--model-ee-mass", K_BOOL, 0, 0, 0, NULL, NULL, "true or false" },
    { "run", "force", "--force", K_NUM, 0, 1000, 1, NULL, NULL, "N (force mode)" },
    { "run", "abort_error", "--abort-error", K_NUM, 0, 1, 1, NULL, NULL, "m" },
    { "run", "start_tol", "--start-tol", K_NUM, 0, 1, 1, NULL, NULL, "m" },
    { "run", "start_tol_rad", "--start-tol-rad", K_NUM, 0, 1, 1, NULL, NULL, "rad" },
    { "run", "lcm_url", "--lcm-url", K_STR, 0, 0, 0, NULL, NULL, "an LCM URL" },
    { "run", "can_if", "--can-if", K_STR, 0, 0, 0, NULL, NULL, "a CAN interface" },
    { "run", "can_dir", "--can-dir", K_PATH, 0, 0, 0, NULL, NULL, "a directory" },
    { "run", "realtime", "--realtime", K_FLAG, 0, 0, 0, NULL, NULL, "true or false" },
    { "run", "json", "--json", K_FLAG, 0, 0, 0, NULL, NULL, "true or false" },
    { "run", "quiet", "--quiet", K_FLAG, 0, 0, 0, NULL, NULL, "true or false" },
    /* the planner and the robust law (issue 11, docs/run.md) */
    { "plan", "speed_limit", "--speed-limit", K_WORD, 0, 0, 0, "auto|off", NULL, "auto: slow where the arm cannot" },
    { "plan", "singular", "--singular", K_WORD, 0, 0, 0, "refuse|warn", NULL, "near a singularity" },
    { "plan", "q0", "--q0", K_STR, 0, 0, 0, NULL, "start", "joint values \"q1,...,qn\" (rad | m)" },
    { "plan", "config", "--config", K_STR, 0, 0, 0, NULL, "start", "\"elbow=up|down,wrist=noflip|flip\"" },
    { "run", "dob", "--dob", K_STR, 0, 0, 0, NULL, NULL, "the disturbance observer's rate in 1/s, or \"off\"" },
    { "run", "plant", "--plant", K_STR, 0, 0, 0, NULL, NULL, "the simulated arm's model errors (\"mass=1.3 ...\")" },
};
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))

/* options that replace a group when given on the command line */
static const struct { const char *option, *group; } cli_groups[] = {
    { "--robot", "robot" }, { "--robot-file", "robot" }, { "--seam", "seam" }, { "--seam-file", "seam" },
    { "--torch", "torch" }, { "--weave", "weave" }, { "--q0", "start" }, { "--config", "start" },
};

/* ------------------------------------------------------------ helpers */

int wt_jf_push(wt_jf_entries *e, const wt_jf_entry *x)
{
    if (e->n == e->cap) {
        const int cap = e->cap ? 2 * e->cap : 32;
        wt_jf_entry *nv = realloc(e->v, (size_t)cap * sizeof *nv);
        if (!nv) return -1;
        e->v = nv;
        e->cap = cap;
    }
    e->v[e->n++] = *x;
    return 0;
}

static int jerr(char *err, size_t errlen, const char *path, const wt_jf_entry *e, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
static int jerr(char *err, size_t errlen, const char *path, const wt_jf_entry *e, const char *fmt, ...)
{
    char msg[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(err, errlen, "%s:%d: [%s] %s: %s", path, e->line, e->section, e->key, msg);
    return -1;
}

static int lev(const char *a, const char *b)
{
    const size_t n = strlen(a), m = strlen(b);
    if (n > 40 || m > 40) return 99;
    int d[41][41];
    for (size_t i = 0; i <= n; ++i) d[i][0] = (int)i;
    for (size_t j = 0; j <= m; ++j) d[0][j] = (int)j;
    for (size_t i = 1; i <= n; ++i)
        for (size_t j = 1; j <= m; ++j) {
            const int c = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + c < v) v = d[i - 1][j - 1] + c;
            d[i][j] = v;
        }
    return d[n][m];
}

/* " (did you mean 'x'?)" for the nearest of the candidates within 2 edits */
static void suggest(const char *word, const char *const *cand, int nc, char *out, size_t len)
{
    int best = 3, bi = -1;
    for (int i = 0; i < nc; ++i) {
        const int d = lev(word, cand[i]);
        if (d < best) { best = d; bi = i; }
    }
    if (bi >= 0) snprintf(out, len, " (did you mean '%s'?)", cand[bi]);
    else out[0] = '\0';
}

/* The quantity of a key's value (host/units.h): a K_NUM key's is its run
 * option's in the commands table (one meaning for a key and its option),
 * a torch angle's an angle (bare: degrees), a weave key's what the weave
 * spec gives it. */
static wt_qty key_qty(const krow *k)
{
    if (k->type == K_TORCH) return WT_Q_ANGLE;
    if (k->type == K_WEAVE) {
        static const char *const len[] = { "amp", "width", "length", "height", "bias", "ramp" };
        for (size_t i = 0; i < sizeof len / sizeof len[0]; ++i)
            if (!strcmp(k->key, len[i])) return WT_Q_LENGTH;
        return !strcmp(k->key, "freq") ? WT_Q_FREQUENCY : WT_Q_NONE;
    }
    const cli_opt *o = cli_opt_find("run", k->option);
    return o ? cli_kind_qty(o->kind, 0) : WT_Q_NONE;
}

/* A key's number in SI (a torch angle in degrees): a number as such, or a
 * string with a unit of the key's quantity ("10mm/s", "60cm/min", "45deg",
 * "2mm"; a bare number in a string is in the key's own unit). 0; 1 if the
 * value is no number at all; -1 with why for a wrong unit or number. */
static int key_num(const krow *k, const wt_jf_entry *e, double *x, char *why, size_t whylen)
{
    if (e->type == WT_JF_NUM) {
        *x = e->num;
        return 0;
    }
    if (e->type != WT_JF_STR) return 1;
    const wt_qty q = key_qty(k);
    const double deg = 3.14159265358979323846 / 180;
    double v;
    const int rc = wt_parse_quantity(e->str, q, k->type == K_TORCH ? deg : 1.0, &v);
    if (rc == WT_NUM_JUNK) return 1;
    if (rc) {
        wt_qty_why(rc, e->str, q, why, whylen);
        return -1;
    }
    *x = k->type == K_TORCH ? v / deg : v;
    return 0;
}

/* The row of the firmware's weave range table (firmware/wt_weave.h) a weave
 * key is checked against, and the key's scale to the row's quantity (width
 * = 2 amp; dwell = every dwell): a job the file accepts is one the
 * firmware accepts. -1 for a key without a row. */
static int weave_row(const char *key, double *scale)
{
    *scale = 1.0;
    if (!strcmp(key, "width")) {
        *scale = 2.0;
        return WT_WEAVE_F_AMPLITUDE;
    }
    if (!strcmp(key, "dwell")) return WT_WEAVE_F_DWELL_LEFT;
    for (int f = 0; f < WT_WEAVE_F_COUNT; ++f)
        if (!strcmp(key, wt_weave_ranges[f].key)) return f;
    return -1;
}

static int section_known(const char *s)
{
    for (int i = 0; i < NKEYS; ++i)
        if (!strcmp(keys[i].section, s)) return 1;
    return 0;
}

/* ------------------------------------------------------------ INI */

typedef struct {
    FILE *f;
    int line;
} ini_src;

static char *ini_read(char *str, int num, void *stream)
{
    ini_src *s = stream;
    char *r = fgets(str, num, s->f);
    if (r) s->line++;
    return r;
}

typedef struct {
    wt_jf_entries *out;
    ini_src *src;
    int bad;
} ini_ctx;

static int ini_cb(void *user, const char *section, const char *name, const char *value)
{
    ini_ctx *c = user;
    wt_jf_entry e;
    memset(&e, 0, sizeof e);
    snprintf(e.section, sizeof e.section, "%s", section);
    snprintf(e.key, sizeof e.key, "%s", name);
    e.line = c->src->line;
    char v[1024];
    snprintf(v, sizeof v, "%s", value);
    size_t L = strlen(v);
    if (L >= 2 && ((v[0] == '"' && v[L - 1] == '"') || (v[0] == '\'' && v[L - 1] == '\''))) {
        memmove(v, v + 1, L - 2);
        v[L - 2] = '\0';
        e.type = WT_JF_STR;
        snprintf(e.str, sizeof e.str, "%s", v);
    } else {
        double x;
        if (wt_parse_number(v, &x) == WT_NUM_OK) { /* the one number parser (host/units.h): no hex, inf, nan */
            e.type = WT_JF_NUM;
            e.num = x;
        } else if (!strcasecmp(v, "true") || !strcasecmp(v, "yes") || !strcasecmp(v, "on")) {
            e.type = WT_JF_BOOL;
            e.num = 1;
        } else if (!strcasecmp(v, "false") || !strcasecmp(v, "no") || !strcasecmp(v, "off")) {
            e.type = WT_JF_BOOL;
            e.num = 0;
        } else if (strchr(v, ',')) {
            e.type = WT_JF_ARR;
            char *save = NULL;
            for (char *t = strtok_r(v, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
                while (isspace((unsigned char)*t)) ++t;
                for (size_t n = strlen(t); n && isspace((unsigned char)t[n - 1]);) t[--n] = '\0';
                if (e.narr == 8 || wt_parse_number(t, &x) != WT_NUM_OK) { e.narr = -1; break; }
                e.arr[e.narr++] = x;
            }
            if (e.narr < 0) { /* not a list of numbers: a string with commas (a seam spec) */
                e.type = WT_JF_STR;
                e.narr = 0;
                snprintf(e.str, sizeof e.str, "%s", value);
            }
        } else {
            e.type = WT_JF_STR;
            snprintf(e.str, sizeof e.str, "%s", value);
        }
    }
    if (wt_jf_push(c->out, &e)) c->bad = 1;
    return c->bad ? 0 : 1;
}

int wt_jf_read_ini(const char *path, wt_jf_entries *out, char *err, size_t errlen)
{
    if (wt_check_user_file(path, WT_JOBFILE_MAX, err, errlen)) return -1; /* a FIFO cannot hang */
    ini_src src = { fopen(path, "r"), 0 };
    if (!src.f) { snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno)); return -1; }
    ini_ctx c = { out, &src, 0 };
    const int r = ini_parse_stream(ini_read, &src, ini_cb, &c);
    fclose(src.f);
    if (c.bad) { snprintf(err, errlen, "%s: out of memory", path); return -1; }
    if (r > 0) { snprintf(err, errlen, "%s:%d: not a valid INI line (expected [section] or key = value)", path, r); return -1; }
    if (r < 0) { snprintf(err, errlen, "%s: cannot read", path); return -1; }
    for (int i = 0; i < out->n; ++i)
        if (!out->v[i].section[0]) {
            snprintf(err, errlen, "%s:%d: %s: a key outside any [section] (put it under [robot], [seam], [travel], …)",
                     path, out->v[i].line, out->v[i].key);
            return -1;
        }
    return 0;
}

/* ------------------------------------------------------------ the merge */

typedef struct {
    char **v;
    int n, cap;
} sv;

static int sv_push(sv *s, const char *x)
{
    if (s->n + 1 >= s->cap) {
        const int cap = s->cap ? 2 * s->cap : 32;
        char **nv = realloc(s->v, (size_t)cap * sizeof *nv);
        if (!nv) return -1;
        s->v = nv;
        s->cap = cap;
    }
    s->v[s->n] = strdup(x);
    if (!s->v[s->n]) return -1;
    s->v[++s->n] = NULL;
    return 0;
}

void wt_jobfile_argv_free(int argc, char **argv)
{
    if (!argv) return;
    for (int i = 0; i < argc; ++i) free(argv[i]);
    free(argv);
}

/* the command line's option name of argv[i] ("--speed" of "--speed=0.01") */
static void opt_name(const char *a, char *out, size_t len)
{
    const char *eq = strchr(a, '=');
    const size_t n = eq ? (size_t)(eq - a) : strlen(a);
    snprintf(out, len, "%.*s", (int)(n < len ? n : len - 1), a);
}

static int cli_gives(int argc, char **argv, const char *option, const char *group)
{
    for (int i = 1; i < argc; ++i) {
        if (argv[i][0] != '-') continue;
        char o[64];
        opt_name(argv[i], o, sizeof o);
        if (!strcmp(o, option)) return 1;
        if (group)
            for (size_t k = 0; k < sizeof cli_groups / sizeof cli_groups[0]; ++k)
                if (!strcmp(o, cli_groups[k].option) && !strcmp(cli_groups[k].group, group)) return 1;
    }
    return 0;
}

static void fmt_num(char *b, size_t len, double v) { snprintf(b, len, "%.10g", v); }

int wt_jobfile_argv(int argc, char **argv, int *out_argc, char ***out_argv, char *err, size_t errlen)
{
    *out_argc = 0;
    *out_argv = NULL;
    const char *path = NULL;
    for (int i = 1; i < argc; ++i) {
        char o[64];
        opt_name(argv[i], o, sizeof o);
        if (strcmp(o, "--job")) continue;
        if (path) { snprintf(err, errlen, "--job given twice"); return -1; }
        path = strchr(argv[i], '=') ? strchr(argv[i], '=') + 1 : i + 1 < argc ? argv[i + 1] : NULL;
        if (!path || !*path) { snprintf(err, errlen, "--job needs a file (F.toml or F.ini)"); return -1; }
    }
    if (!path) { snprintf(err, errlen, "no --job"); return -1; }
    wt_jf_entries E = { 0 };
    const size_t pl = strlen(path);
    int rc;
    if (pl > 4 && !strcasecmp(path + pl - 4, ".ini")) rc = wt_jf_read_ini(path, &E, err, errlen);
    else if (pl > 5 && !strcasecmp(path + pl - 5, ".toml")) {
        if (wt_check_user_file(path, WT_JOBFILE_MAX, err, errlen)) return -1; /* a FIFO cannot hang */
        rc = wt_jf_read_toml(path, &E, err, errlen);
    } else {
        snprintf(err, errlen, "--job %s: a job file ends in .toml or .ini", path);
        return -1;
    }
    if (rc) { free(E.v); return -1; }
    char dir[2048] = "";
    const char *sl = strrchr(path, '/');
    if (sl) snprintf(dir, sizeof dir, "%.*s/", (int)(sl - path + 1) - 1, path);
    sv out = { 0 };
    int *order = NULL;
    char torch[256] = "", weave[1024] = "", weave_shape[32] = "", place[512] = "";
    const char *seam_spec = NULL, *seam_file = NULL;
    int seam_line = 0, have_weave_spec = 0, weave_line = 0;
    const char *weave_key = NULL;
    if (sv_push(&out, argv[0])) goto oom;
    /* the entries in the table's order (the readers' orders differ: toml++ sorts) */
    order = malloc((size_t)(E.n ? E.n : 1) * sizeof *order);
    int no = 0;
    if (!order) goto oom;
    for (int r = 0; r < NKEYS; ++r)
        for (int i = 0; i < E.n; ++i)
            if (!strcmp(keys[r].section, E.v[i].section) && !strcmp(keys[r].key, E.v[i].key)) order[no++] = i;
    for (int i = 0; i < E.n; ++i) { /* unknown keys last, in file order: reported below */
        int known = 0;
        for (int q = 0; q < no; ++q) known |= order[q] == i;
        if (!known) order[no++] = i;
    }
    /* duplicates and unknown keys first, in file order */
    for (int i = 0; i < E.n; ++i) {
        const wt_jf_entry *e = &E.v[i];
        for (int j = 0; j < i; ++j)
            if (!strcmp(E.v[j].section, e->section) && !strcmp(E.v[j].key, e->key)) {
                jerr(err, errlen, path, e, "given twice (first on line %d)", E.v[j].line);
                goto fail;
            }
        const krow *k = NULL;
        for (int r = 0; r < NKEYS; ++r)
            if (!strcmp(keys[r].section, e->section) && !strcmp(keys[r].key, e->key)) k = &keys[r];
        if (!k) {
            const char *cand[NKEYS];
            int nc = 0;
            char sug[128];
            if (!section_known(e->section)) {
                for (int r = 0; r < NKEYS; ++r) {
                    int dup = 0;
                    for (int q = 0; q < nc; ++q) dup |= !strcmp(cand[q], keys[r].section);
                    if (!dup) cand[nc++] = keys[r].section;
                }
                suggest(e->section, cand, nc, sug, sizeof sug);
                snprintf(err, errlen, "%s:%d: [%s]: unknown section%s (sections: robot seam placement torch weave travel run plan)",
                         path, e->line, e->section, sug);
                goto fail;
            }
            char list[512] = "";
            for (int r = 0; r < NKEYS; ++r)
                if (!strcmp(keys[r].section, e->section)) {
                    cand[nc++] = keys[r].key;
                    strncat(list, " ", sizeof list - strlen(list) - 1);
                    strncat(list, keys[r].key, sizeof list - strlen(list) - 1);
                }
            suggest(e->key, cand, nc, sug, sizeof sug);
            jerr(err, errlen, path, e, "unknown key%s (known:%s)", sug, list);
            goto fail;
        }
    }
    for (int oi = 0; oi < no; ++oi) {
        const int i = order[oi];
        const wt_jf_entry *e = &E.v[i];
        const krow *k = NULL;
        for (int r = 0; r < NKEYS; ++r)
            if (!strcmp(keys[r].section, e->section) && !strcmp(keys[r].key, e->key)) k = &keys[r];
        /* two alternatives in the file itself (robot preset and file, seam spec and file) */
        if (k->group && (k->type == K_STR || k->type == K_PATH) && k->option[0] == '-')
            for (int j = 0; j < E.n; ++j) {
                const wt_jf_entry *o2 = &E.v[j];
                if (j == i || o2->line > e->line || (o2->line == e->line && j > i)) continue;
                for (int r = 0; r < NKEYS; ++r)
                    if (!strcmp(keys[r].section, o2->section) && !strcmp(keys[r].key, o2->key) && &keys[r] != k &&
                        keys[r].group && !strcmp(keys[r].group, k->group) && (keys[r].type == K_STR || keys[r].type == K_PATH) &&
                        keys[r].option[0] == '-' && strcmp(keys[r].section, "weave")) {
                        jerr(err, errlen, path, e, "and %s (line %d) both given: use one", o2->key, o2->line);
                        goto fail;
                    }
            }
        /* the command line replaces this key (or its group) */
        const int torch_key = k->type == K_TORCH || k->type == K_SPIN;
        if (k->type != K_PLACE && !torch_key && k->type != K_WEAVE && cli_gives(argc, argv, k->option, k->group))
            continue;
        if (k->group && (k->type == K_PLACE || torch_key || k->type == K_WEAVE) &&
            cli_gives(argc, argv, "", k->group))
            continue;
        char val[3200];
        switch (k->type) {
        case K_NUM:
        case K_TORCH: {
            double x;
            char why[256];
            const int nr = key_num(k, e, &x, why, sizeof why);
            if (nr > 0) { jerr(err, errlen, path, e, "expected a number (%s)", k->what); goto fail; }
            if (nr < 0) { jerr(err, errlen, path, e, "%s", why); goto fail; }
            if ((k->lo_open ? !(x > k->lo) : !(x >= k->lo)) || !(x <= k->hi) ||
                (k->type == K_TORCH && !(x < k->hi))) {
                jerr(err, errlen, path, e, "%g: must be in %c%g, %g%c %s", x, k->lo_open ? '(' : '[', k->lo, k->hi,
                     k->type == K_TORCH ? ')' : ']', k->what);
                goto fail;
            }
            fmt_num(val, sizeof val, x);
            if (k->type == K_TORCH) {
                char w[64];
                snprintf(w, sizeof w, "%s%s=%.20s", torch[0] ? " " : "", k->option, val);
                strncat(torch, w, sizeof torch - strlen(torch) - 1);
            } else if (sv_push(&out, k->option) || sv_push(&out, val)) goto oom;
            break;
        }
        case K_SPIN: { /* "free" | "fixed" | degrees (a number, or "30deg"), into the --torch string */
            double x = 0;
            const double deg = 3.14159265358979323846 / 180;
            if (e->type == WT_JF_STR && (!strcmp(e->str, "free") || !strcmp(e->str, "fixed"))) {
                snprintf(val, sizeof val, "%s", e->str);
            } else if ((e->type == WT_JF_NUM && (x = e->num, 1)) ||
                       (e->type == WT_JF_STR && wt_parse_quantity(e->str, WT_Q_ANGLE, deg, &x) == WT_NUM_OK && (x /= deg, 1))) {
                if (!(x >= k->lo && x <= k->hi)) {
                    jerr(err, errlen, path, e, "%g: must be in [%g, %g] %s", x, k->lo, k->hi, k->what);
                    goto fail;
                }
                fmt_num(val, sizeof val, x);
            } else {
                jerr(err, errlen, path, e, "expected %s", k->what);
                goto fail;
            }
            char w[64];
            snprintf(w, sizeof w, "%s%s=%.20s", torch[0] ? " " : "", k->option, val);
            strncat(torch, w, sizeof torch - strlen(torch) - 1);
            break;
        }
        case K_STR:
        case K_PATH:
        case K_WORD:
            if (e->type != WT_JF_STR) { jerr(err, errlen, path, e, "expected a string (%s)", k->what); goto fail; }
            if (!e->str[0]) { jerr(err, errlen, path, e, "empty (%s)", k->what); goto fail; }
            if (k->type == K_WORD) {
                char w[128];
                snprintf(w, sizeof w, "|%s|", k->words);
                char m[64];
                snprintf(m, sizeof m, "|%.60s|", e->str);
                if (!strstr(w, m)) { jerr(err, errlen, path, e, "'%s': must be one of %s", e->str, k->words); goto fail; }
            }
            if (k->type == K_PATH && e->str[0] != '/') snprintf(val, sizeof val, "%s%s", dir, e->str);
            else snprintf(val, sizeof val, "%s", e->str);
            if (!strcmp(k->option, "--seam")) { seam_spec = e->str; seam_line = e->line; }
            if (!strcmp(k->option, "--seam-file")) { seam_file = e->str; seam_line = e->line; }
            if (!strcmp(k->option, "--weave")) { have_weave_spec = 1; weave_line = e->line; }
            if (sv_push(&out, k->option) || sv_push(&out, val)) goto oom;
            break;
        case K_BOOL:
        case K_FLAG:
            if (e->type != WT_JF_BOOL) { jerr(err, errlen, path, e, "expected true or false"); goto fail; }
            if (k->type == K_BOOL) {
                if (sv_push(&out, k->option) || sv_push(&out, e->num ? "on" : "off")) goto oom;
            } else if (e->num && sv_push(&out, k->option)) goto oom;
            break;
        case K_PLACE:
            if (e->type != WT_JF_ARR || e->narr != 3) { jerr(err, errlen, path, e, "expected [x, y, z] (%s)", k->what); goto fail; }
            {
                char w[160];
                snprintf(w, sizeof w, " %s=%.10g,%.10g,%.10g", k->option, e->arr[0], e->arr[1], e->arr[2]);
                strncat(place, w, sizeof place - strlen(place) - 1);
            }
            break;
        case K_WEAVE:
            weave_key = e->key;
            weave_line = e->line;
            if (!strcmp(e->key, "shape")) {
                if (e->type != WT_JF_STR) { jerr(err, errlen, path, e, "expected a string (%s)", k->words); goto fail; }
                char w[128], m[64];
                snprintf(w, sizeof w, "|%s|", k->words);
                snprintf(m, sizeof m, "|%.60s|", e->str);
                if (!strstr(w, m)) { jerr(err, errlen, path, e, "'%s': must be one of %s", e->str, k->words); goto fail; }
                snprintf(weave_shape, sizeof weave_shape, "%.31s", e->str);
            } else {
                double x;
                char why[256];
                const int nr = key_num(k, e, &x, why, sizeof why);
                if (nr > 0) { jerr(err, errlen, path, e, "expected a number (%s)", k->what); goto fail; }
                if (nr < 0) { jerr(err, errlen, path, e, "%s", why); goto fail; }
                double sc;
                const int f = weave_row(e->key, &sc);
                if (f >= 0 && !wt_weave_in_range((wt_weave_field)f, x / sc)) {
                    const wt_weave_range *g = &wt_weave_ranges[f];
                    jerr(err, errlen, path, e, "%g: must be %swithin [%g, %g] %s", x, g->zero_ok && g->min > 0 ? "0 or " : "",
                         sc * (double)g->min, sc * (double)g->max, k->what);
                    goto fail;
                }
                if (f < 0 && ((k->lo_open ? !(x > k->lo) : !(x >= k->lo)) || !(x <= k->hi))) {
                    jerr(err, errlen, path, e, "%g: must be in %c%g, %g] %s", x, k->lo_open ? '(' : '[', k->lo, k->hi, k->what);
                    goto fail;
                }
                char w[96];
                snprintf(w, sizeof w, " %s=%.10g", e->key, x);
                strncat(weave, w, sizeof weave - strlen(weave) - 1);
            }
            break;
        }
    }
    /* the assembled options */
    if (torch[0] && (sv_push(&out, "--torch") || sv_push(&out, torch))) goto oom;
    if (weave_key) {
        if (have_weave_spec) { snprintf(err, errlen, "%s:%d: [weave]: give spec = \"…\" or the keys (shape, amp, …), not both", path, weave_line); goto fail; }
        if (!weave_shape[0]) { snprintf(err, errlen, "%s:%d: [weave] %s: needs shape = \"zigzag\" (or sine, circle, trapezoid)", path, weave_line, weave_key); goto fail; }
        char w[1100];
        snprintf(w, sizeof w, "%s%s", weave_shape, weave);
        if (sv_push(&out, "--weave") || sv_push(&out, w)) goto oom;
    }
    if (place[0]) {
        /* placement goes into the seam text: the spec, or the seam file's words */
        for (int i = 0; i + 1 < out.n; ++i) {
            if (strcmp(out.v[i], "--seam") && strcmp(out.v[i], "--seam-file")) continue;
            char *text = NULL;
            if (!strcmp(out.v[i], "--seam")) {
                text = malloc(strlen(out.v[i + 1]) + strlen(place) + 2);
                if (!text) goto oom;
                sprintf(text, "%s %s", out.v[i + 1], place);
            } else {
                /* the one seam-file reader (regular files of at most 64 KiB: a FIFO cannot hang) */
                char why[512];
                char *file = wt_seamspec_read(out.v[i + 1], why, sizeof why);
                if (!file) { snprintf(err, errlen, "%s:%d: [seam] file: %s", path, seam_line, why); goto fail; }
                text = malloc(strlen(file) + sizeof place + 2);
                if (!text) { free(file); goto oom; }
                sprintf(text, "%s\n%s", file, place);
                free(file);
                free(out.v[i]);
                out.v[i] = strdup("--seam");
                if (!out.v[i]) { free(text); goto oom; }
            }
            free(out.v[i + 1]);
            out.v[i + 1] = text;
            break;
        }
        if (!seam_spec && !seam_file) {
            snprintf(err, errlen, "%s: [placement] places the job file's seam, but it has none (add [seam])", path);
            goto fail;
        }
    }
    /* then the command line, without --job */
    for (int i = 1; i < argc; ++i) {
        char o[64];
        opt_name(argv[i], o, sizeof o);
        if (!strcmp(o, "--job")) {
            if (!strchr(argv[i], '=')) ++i;
            continue;
        }
        if (sv_push(&out, argv[i])) goto oom;
    }
    free(E.v);
    free(order);
    *out_argc = out.n;
    *out_argv = out.v;
    return 0;
oom:
    snprintf(err, errlen, "out of memory");
fail:
    free(E.v);
    free(order);
    wt_jobfile_argv_free(out.n, out.v);
    return -1;
}

int wt_jobfile_run(int argc, char **argv, int (*run_fn)(int, char **))
{
    int n;
    char **v;
    char err[1200];
    if (wt_jobfile_argv(argc, argv, &n, &v, err, sizeof err)) {
        cli_err("run", "%s", err);
        return WT_EXIT_USAGE;
    }
    const int rc = run_fn(n, v);
    wt_jobfile_argv_free(n, v);
    return rc;
}
