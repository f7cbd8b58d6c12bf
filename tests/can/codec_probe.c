/* codec_probe — drives the firmware's CAN codec (cantools-generated
 * pack/unpack, wt_cansig scaling, wt_e2e protection) from a line protocol,
 * so tests/can/test_codec.py can compare it with cantools in Python.
 *
 * One command per input line, one answer line (gen: several, then "end"):
 *   pack MSG v1 .. vN          -> HEX                 (raw values, DBC signal order)
 *   unpack MSG HEX             -> v1 .. vN
 *   encode MSG SIG PHYS        -> RAW STATUS          (wt_cansig_encode_f32)
 *   decode MSG SIG RAW         -> PHYS STATUS         (wt_cansig_decode_f32, %.9g)
 *   protect MSG COUNTER HEX    -> HEX                 (wt_e2e_protect, data ID from the db)
 *   check MSG HEX [REF]        -> RESULT              (wt_e2e_check, fresh receiver, or
 *                                                     one in step after sequence REF)
 *   gen SEED N                 -> N lines per message "MSG HEX v1 .. vN": raw values
 *                                 drawn with the seeded wt_rng, packed, protected
 * Errors answer "ERR what". Exit 0 at end of input. */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "codec_probe.h"
#include "wt_test.h"

static const probe_msg *find_msg(const char *name)
{
    for (const probe_msg *m = probe_msgs; name && m->name; ++m)
        if (!strcmp(m->name, name)) return m;
    return NULL;
}

static int find_sig(const probe_msg *m, const char *name)
{
    for (int i = 0; name && i < m->n; ++i)
        if (!strcmp(m->sig[i], name)) return i;
    return -1;
}

static int parse_hex(const char *s, uint8_t *out, size_t max)
{
    size_t n = s ? strlen(s) : 0;
    if (n % 2 || n / 2 > max) return -1;
    for (size_t i = 0; i < n / 2; ++i) {
        unsigned x;
        if (sscanf(s + 2 * i, "%2x", &x) != 1) return -1;
        out[i] = (uint8_t)x;
    }
    return (int)(n / 2);
}

static void print_hex(const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; ++i) printf("%02X", b[i]);
}

static int pack_protected(const probe_msg *m, const int64_t *v, uint8_t ctr, uint8_t *buf)
{
    const wt_can_db_msg *d = &wt_can_db_msgs[m->db_index];
    if (m->pack(v, buf, d->length) != (int)d->length) return -1;
    wt_e2e_tx tx = { ctr };
    return wt_e2e_protect(&d->e2e, &tx, buf, d->length) == WT_OK ? 0 : -1;
}

static void gen(uint64_t seed, int count)
{
    wt_rng g;
    wt_rng_seed(&g, seed);
    for (const probe_msg *m = probe_msgs; m->name; ++m) {
        const wt_can_db_msg *d = &wt_can_db_msgs[m->db_index];
        for (int k = 0; k < count; ++k) {
            int64_t v[PROBE_MAX_SIGNALS];
            for (int i = 0; i < m->n; ++i) {
                const uint64_t span = (uint64_t)(m->raw_hi[i] - m->raw_lo[i]) + 1u;
                /* the range ends first, then uniform draws */
                v[i] = k == 0 ? m->raw_lo[i] : k == 1 ? m->raw_hi[i] : m->raw_lo[i] + (int64_t)(wt_rng_u64(&g) % span);
            }
            uint8_t buf[64];
            if (pack_protected(m, v, (uint8_t)(k * 37), buf) != 0 || m->unpack(buf, d->length, v) != 0) {
                printf("ERR %s pack\n", m->name);
                continue;
            }
            printf("%s ", m->name);
            print_hex(buf, d->length);
            for (int i = 0; i < m->n; ++i) printf(" %" PRId64, v[i]);
            printf("\n");
        }
    }
    printf("end\n");
}

static void command(char *line)
{
    char *save = NULL;
    const char *cmd = strtok_r(line, " \t\n", &save);
    if (!cmd) return;
    if (!strcmp(cmd, "gen")) {
        const char *s = strtok_r(NULL, " \t\n", &save), *n = strtok_r(NULL, " \t\n", &save);
        if (!s || !n) { printf("ERR usage\n"); return; }
        gen(strtoull(s, NULL, 10), atoi(n));
        return;
    }
    const probe_msg *m = find_msg(strtok_r(NULL, " \t\n", &save));
    if (!m) { printf("ERR unknown message\n"); return; }
    const wt_can_db_msg *d = &wt_can_db_msgs[m->db_index];
    uint8_t buf[64];
    int64_t v[PROBE_MAX_SIGNALS];
    if (!strcmp(cmd, "pack")) {
        for (int i = 0; i < m->n; ++i) {
            const char *t = strtok_r(NULL, " \t\n", &save);
            if (!t) { printf("ERR too few values\n"); return; }
            v[i] = strtoll(t, NULL, 10);
        }
        if (m->pack(v, buf, d->length) != (int)d->length) { printf("ERR pack\n"); return; }
        print_hex(buf, d->length);
        printf("\n");
    } else if (!strcmp(cmd, "unpack")) {
        const int n = parse_hex(strtok_r(NULL, " \t\n", &save), buf, sizeof buf);
        if (n < 0 || m->unpack(buf, (size_t)n, v) != 0) { printf("ERR unpack\n"); return; }
        for (int i = 0; i < m->n; ++i) printf(i ? " %" PRId64 : "%" PRId64, v[i]);
        printf("\n");
    } else if (!strcmp(cmd, "encode") || !strcmp(cmd, "decode")) {
        const int i = find_sig(m, strtok_r(NULL, " \t\n", &save));
        const char *t = strtok_r(NULL, " \t\n", &save);
        if (i < 0 || !m->desc[i] || !t) { printf("ERR signal\n"); return; }
        if (cmd[0] == 'e') {
            int32_t raw = 0;
            const wt_status st = wt_cansig_encode_f32(m->desc[i], strtof(t, NULL), &raw);
            printf("%" PRId32 " %s\n", raw, wt_status_str(st));
        } else {
            float p = 0;
            const wt_status st = wt_cansig_decode_f32(m->desc[i], (int32_t)strtol(t, NULL, 10), &p);
            printf("%.9g %s\n", (double)p, wt_status_str(st));
        }
    } else if (!strcmp(cmd, "protect")) {
        const char *c = strtok_r(NULL, " \t\n", &save);
        const int n = parse_hex(strtok_r(NULL, " \t\n", &save), buf, sizeof buf);
        wt_e2e_tx tx = { (uint8_t)(c ? atoi(c) : 0) };
        if (!c || n < 0 || wt_e2e_protect(&d->e2e, &tx, buf, (size_t)n) != WT_OK) { printf("ERR protect\n"); return; }
        print_hex(buf, (size_t)n);
        printf("\n");
    } else if (!strcmp(cmd, "check")) {
        const int n = parse_hex(strtok_r(NULL, " \t\n", &save), buf, sizeof buf);
        const char *ref = strtok_r(NULL, " \t\n", &save);
        wt_e2e_rx rx = { 0 };
        if (ref) { /* a receiver in step, its last frame sequence REF */
            rx.synced = 2;
            rx.last_counter = (uint8_t)atoi(ref);
        }
        wt_e2e_result r;
        if (n < 0 || wt_e2e_check(&d->e2e, &rx, buf, (size_t)n, &r) != WT_OK) { printf("ERR check\n"); return; }
        printf("%s\n", wt_e2e_result_str(r));
    } else {
        printf("ERR unknown command %s\n", cmd);
    }
}

int main(void)
{
    char line[4096];
    while (fgets(line, sizeof line, stdin)) command(line);
    return 0;
}
