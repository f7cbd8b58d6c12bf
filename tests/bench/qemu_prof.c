/* qemu_prof.c — a QEMU TCG plugin: instructions executed per function of a
 * bare-metal image, and calls of each function, counted only between two
 * marker functions (the weld cycles of a benchmark, not its start-up).
 * Built for the host as a shared object (tests/bench/tests.mk); used by
 * `make prof-m4f` and by the per-cycle library-call check of the M4F bench.
 *
 *   qemu-system-arm … -icount shift=0 \
 *     -plugin build/bench/qemu_prof.so,syms=IMAGE.nm,on=A:B:…,off=SYM,per=SYM,out=FILE
 *
 *   syms  `arm-none-eabi-nm -S -n IMAGE` output (function symbols t/T/W)
 *   on    counting starts when one of these functions is entered; each is a
 *         section of its own in the output (default: one section, count all)
 *   off   counting stops when this function is entered
 *   per   divide every count by the calls of this function (e.g. wt_ctl_step)
 *   out   write the tables here (default: QEMU's plugin log, stderr)
 *   blocks FUNC: also list that function's translated blocks (start address,
 *         instructions, executions per PER-call) for addr2line
 *   edges =1: also list, per section, the calls by caller (caller -> callee:
 *         calls per PER-call; the caller is the function of the block that ran
 *         just before the callee's entry)
 *
 * Output, per section: "qemu_prof section NAME: TOTAL instructions, CALLS x PER",
 * then one line per function, sorted: instructions per PER-call, calls per
 * PER-call, share, name.
 *
 * Method: every translated block is attributed to the function containing
 * its first instruction; its instruction count is added when it executes,
 * and a block that starts at a function's first instruction counts a call
 * (a loop branching back to a function's entry would count as calls; gcc
 * does not emit that at -O2 for these functions). Exclusive counts: a
 * caller's count does not include its callees.
 *
 * Only the plugin API of QEMU 7.2 (version 1) is used; its few declarations
 * are repeated below because Debian ships no qemu-plugin.h. */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the QEMU plugin API (include/qemu/qemu-plugin.h, version 1) ---- */
typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t;
struct qemu_plugin_tb;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void *userdata);
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
void qemu_plugin_register_vcpu_tb_exec_cb(struct qemu_plugin_tb *tb, qemu_plugin_vcpu_udata_cb_t cb,
                                          enum qemu_plugin_cb_flags flags, void *userdata);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
uint64_t qemu_plugin_tb_vaddr(const struct qemu_plugin_tb *tb);
void qemu_plugin_outs(const char *string);
__attribute__((visibility("default"))) int qemu_plugin_version = 1;
__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                                               int argc, char **argv);
/* ---------------------------------------------------------------------- */

#define MAX_SEC 16

typedef struct {
    uint64_t addr, end;
    char name[64];
} func;

typedef struct {
    uint64_t insns, calls;
    int f;
} count;

typedef struct {
    int f;          /* function index, -1: none */
    uint32_t n;     /* instructions in the block */
    uint8_t entry;  /* the block starts at the function's first instruction */
    int rec;        /* blocks=FUNC: its record, else -1 */
} block;

static func *funcs;
static int nfuncs;
static int f_on[MAX_SEC], n_on, f_off = -1, f_per = -1;
static int sec = 0;         /* the section being counted, -1: none */
static count *cnt[MAX_SEC]; /* [section][function] */
static uint64_t total[MAX_SEC], outside[MAX_SEC];
static char out_path[512];
static int want_edges, last_f = -1, f_blocks = -1;
#define BLK_CAP 4096
typedef struct { uint64_t pc; uint32_t n; uint64_t execs[MAX_SEC]; } blk_rec;
static blk_rec *blks;
static int nblks;
#define EDGE_CAP 8192
typedef struct { int from, to; uint64_t n; } edge;
static edge *edges[MAX_SEC]; /* open addressing on (from, to) */

static void edge_add(int s, int from, int to)
{
    edge *t = edges[s];
    unsigned h = ((unsigned)from * 2654435761u ^ (unsigned)to * 40503u) & (EDGE_CAP - 1);
    for (int k = 0; k < EDGE_CAP; ++k, h = (h + 1) & (EDGE_CAP - 1)) {
        if (t[h].n && t[h].from == from && t[h].to == to) { ++t[h].n; return; }
        if (!t[h].n) { t[h].from = from; t[h].to = to; t[h].n = 1; return; }
    }
}

static int cmp_edge(const void *a, const void *b)
{
    const edge *x = a, *y = b;
    return x->n < y->n ? 1 : x->n > y->n ? -1 : 0;
}

static int find(uint64_t a)
{
    int lo = 0, hi = nfuncs - 1;
    while (lo <= hi) {
        const int mid = (lo + hi) / 2;
        if (a < funcs[mid].addr) hi = mid - 1;
        else if (a >= funcs[mid].end) lo = mid + 1;
        else return mid;
    }
    return -1;
}

/* The function named s; without one, its only compiler clone "s.SUFFIX"
 * (an -flto or -O3 build may keep only e.g. wt_ctl_step.part.0.isra.0, the
 * body whose argument checks were inlined into the caller: one call per
 * call of s). Several clones: ambiguous, never matches. */
static int by_name(const char *s)
{
    for (int i = 0; i < nfuncs; ++i)
        if (!strcmp(funcs[i].name, s)) return i;
    const size_t n = strlen(s);
    int found = -2;
    for (int i = 0; i < nfuncs; ++i)
        if (!strncmp(funcs[i].name, s, n) && funcs[i].name[n] == '.') {
            if (found >= 0) return -2;
            found = i;
        }
    return found; /* -2: unknown name, never matches */
}

static void exec_cb(unsigned int vcpu, void *ud)
{
    (void)vcpu;
    const block *b = ud;
    if (b->entry) {
        if (b->f == f_off) sec = -1;
        else
            for (int i = 0; i < n_on; ++i)
                if (b->f == f_on[i]) sec = i;
    }
    if (sec < 0) { last_f = b->f; return; }
    if (want_edges && b->entry) edge_add(sec, last_f, b->f);
    last_f = b->f;
    total[sec] += b->n;
    if (b->f < 0) {
        outside[sec] += b->n;
        return;
    }
    cnt[sec][b->f].insns += b->n;
    if (b->entry) ++cnt[sec][b->f].calls;
    if (b->rec >= 0) ++blks[b->rec].execs[sec];
}

static void tb_trans(qemu_plugin_id_t id, struct qemu_plugin_tb *tb)
{
    (void)id;
    block *b = malloc(sizeof *b); /* lives as long as the translation; a few thousand */
    if (!b) return;
    const uint64_t pc = qemu_plugin_tb_vaddr(tb);
    b->f = find(pc);
    b->n = (uint32_t)qemu_plugin_tb_n_insns(tb);
    b->entry = (uint8_t)(b->f >= 0 && funcs[b->f].addr == pc);
    b->rec = -1;
    if (b->f >= 0 && b->f == f_blocks && blks) {
        for (int i = 0; i < nblks; ++i)
            if (blks[i].pc == pc && blks[i].n == b->n) { b->rec = i; break; }
        if (b->rec < 0 && nblks < BLK_CAP) {
            blks[nblks].pc = pc;
            blks[nblks].n = b->n;
            b->rec = nblks++;
        }
    }
    qemu_plugin_register_vcpu_tb_exec_cb(tb, exec_cb, QEMU_PLUGIN_CB_NO_REGS, b);
}

static int cmp_insns(const void *a, const void *b)
{
    const count *x = a, *y = b;
    return x->insns < y->insns ? 1 : x->insns > y->insns ? -1 : 0;
}

static void emit(FILE *o, const char *line)
{
    if (o) fputs(line, o);
    else qemu_plugin_outs(line);
}

static void at_exit(qemu_plugin_id_t id, void *ud)
{
    (void)id;
    (void)ud;
    FILE *o = out_path[0] ? fopen(out_path, "w") : NULL;
    char line[256];
    for (int s = 0; s < (n_on ? n_on : 1); ++s) {
        const double per = f_per >= 0 && cnt[s][f_per].calls ? (double)cnt[s][f_per].calls : 1.0;
        const char *per_name = f_per >= 0 ? funcs[f_per].name : "run";
        const double all = (double)(total[s] ? total[s] : 1);
        snprintf(line, sizeof line, "qemu_prof section %s: %" PRIu64 " instructions, %.0f x %s\n",
                 n_on ? funcs[f_on[s]].name : "all", total[s], per, per_name);
        emit(o, line);
        snprintf(line, sizeof line, "%12s %10s %6s  %s (per %s)\n", "instr", "calls", "%", "function", per_name);
        emit(o, line);
        qsort(cnt[s], (size_t)nfuncs, sizeof *cnt[s], cmp_insns);
        for (int i = 0; i < nfuncs; ++i) {
            const count *c = &cnt[s][i];
            if (!c->insns) continue;
            snprintf(line, sizeof line, "%12.1f %10.2f %6.2f  %s\n", (double)c->insns / per, (double)c->calls / per,
                     100.0 * (double)c->insns / all, funcs[c->f].name);
            emit(o, line);
        }
        if (outside[s]) {
            snprintf(line, sizeof line, "%12.1f %10s %6.2f  (no symbol)\n", (double)outside[s] / per, "",
                     100.0 * (double)outside[s] / all);
            emit(o, line);
        }
        for (int i = 0; i < nblks; ++i)
            if (blks[i].execs[s]) {
                snprintf(line, sizeof line, "block 0x%08" PRIx64 " %4u %10.2f %10.1f\n", blks[i].pc, blks[i].n,
                         (double)blks[i].execs[s] / per, (double)blks[i].execs[s] * blks[i].n / per);
                emit(o, line);
            }
        if (want_edges) {
            qsort(edges[s], EDGE_CAP, sizeof *edges[s], cmp_edge);
            for (int k = 0; k < EDGE_CAP && edges[s][k].n; ++k) {
                const edge *e = &edges[s][k];
                snprintf(line, sizeof line, "edge %10.2f  %s -> %s\n", (double)e->n / per,
                         e->from >= 0 ? funcs[e->from].name : "?", funcs[e->to].name);
                emit(o, line);
            }
        }
    }
    if (o) fclose(o);
}

static int cmp_addr(const void *a, const void *b)
{
    const func *x = a, *y = b;
    return x->addr < y->addr ? -1 : x->addr > y->addr ? 1 : 0;
}

static int load_syms(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char ln[512];
    int cap = 0;
    while (fgets(ln, sizeof ln, f)) {
        char a[32], b[32], c[32], d[256];
        unsigned long long addr, size = 0;
        char type, *name;
        const int k = sscanf(ln, "%31s %31s %31s %255s", a, b, c, d);
        if (k == 4) { addr = strtoull(a, NULL, 16); size = strtoull(b, NULL, 16); type = c[0]; name = d; }
        else if (k == 3) { addr = strtoull(a, NULL, 16); type = b[0]; name = c; }
        else continue;
        if (type != 't' && type != 'T' && type != 'W' && type != 'w') continue;
        if (name[0] == '$') continue; /* mapping symbols */
        if (nfuncs == cap) {
            cap = cap ? 2 * cap : 1024;
            func *nf = realloc(funcs, (size_t)cap * sizeof *funcs);
            if (!nf) { fclose(f); return -1; }
            funcs = nf;
        }
        func *fn = &funcs[nfuncs++];
        memset(fn, 0, sizeof *fn);
        fn->addr = addr & ~1ull;
        fn->end = size ? fn->addr + size : 0;
        snprintf(fn->name, sizeof fn->name, "%.63s", name);
    }
    fclose(f);
    qsort(funcs, (size_t)nfuncs, sizeof *funcs, cmp_addr);
    for (int s = 0; s < MAX_SEC; ++s) {
        cnt[s] = calloc((size_t)nfuncs + 1, sizeof *cnt[s]);
        if (!cnt[s]) return -1;
        for (int i = 0; i < nfuncs; ++i) cnt[s][i].f = i;
    }
    /* a symbol without a size (assembly) ends where the next one begins */
    for (int i = 0; i < nfuncs; ++i) {
        const uint64_t next = i + 1 < nfuncs ? funcs[i + 1].addr : funcs[i].addr + 4;
        if (!funcs[i].end || funcs[i].end > next) funcs[i].end = next > funcs[i].addr ? next : funcs[i].addr + 2;
    }
    return 0;
}

int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc, char **argv)
{
    (void)info;
    const char *syms = NULL, *on = NULL, *off = NULL, *per = NULL, *blocks_name = NULL;
    for (int i = 0; i < argc; ++i) {
        if (!strncmp(argv[i], "syms=", 5)) syms = argv[i] + 5;
        else if (!strncmp(argv[i], "on=", 3)) on = argv[i] + 3;
        else if (!strncmp(argv[i], "off=", 4)) off = argv[i] + 4;
        else if (!strncmp(argv[i], "per=", 4)) per = argv[i] + 4;
        else if (!strncmp(argv[i], "blocks=", 7)) blocks_name = argv[i] + 7;
        else if (!strncmp(argv[i], "edges=", 6)) want_edges = atoi(argv[i] + 6);
        else if (!strncmp(argv[i], "out=", 4)) snprintf(out_path, sizeof out_path, "%s", argv[i] + 4);
        else { fprintf(stderr, "qemu_prof: unknown argument '%s'\n", argv[i]); return -1; }
    }
    if (!syms || load_syms(syms) != 0) {
        fprintf(stderr, "qemu_prof: syms=FILE (nm -S -n output) is required and must be readable\n");
        return -1;
    }
    if (blocks_name) {
        if ((f_blocks = by_name(blocks_name)) < 0) { fprintf(stderr, "qemu_prof: no function '%s'\n", blocks_name); return -1; }
        if (!(blks = calloc(BLK_CAP, sizeof *blks))) return -1;
    }
    if (want_edges)
        for (int s = 0; s < MAX_SEC; ++s)
            if (!(edges[s] = calloc(EDGE_CAP, sizeof *edges[s]))) return -1;
    if (on) {
        char buf[512];
        snprintf(buf, sizeof buf, "%s", on);
        for (char *t = strtok(buf, ":"); t; t = strtok(NULL, ":")) {
            if (n_on == MAX_SEC) { fprintf(stderr, "qemu_prof: at most %d on= functions\n", MAX_SEC); return -1; }
            if ((f_on[n_on++] = by_name(t)) < 0) { fprintf(stderr, "qemu_prof: no function '%s'\n", t); return -1; }
        }
        sec = -1;
    }
    if (off) f_off = by_name(off);
    if (per) f_per = by_name(per);
    if ((off && f_off < 0) || (per && f_per < 0)) {
        fprintf(stderr, "qemu_prof: off/per names a function the image does not have\n");
        return -1;
    }
    qemu_plugin_register_vcpu_tb_trans_cb(id, tb_trans);
    qemu_plugin_register_atexit_cb(id, at_exit, NULL);
    return 0;
}
