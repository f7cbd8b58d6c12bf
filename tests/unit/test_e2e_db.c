/* The E2E properties over every frame of can/weldtrack.dbc (firmware/wt_e2e.h
 * with the generated database, build/gen/wt_can_db.h), and the measured
 * residual rates docs/can.md quotes:
 *
 *  - no masquerade: a frame of type A, checked as type B of the same length,
 *    is WRONG_CRC for every sequence number of A and every receiver state of
 *    B (confirmed or unconfirmed on each of the 256 references, or searching)
 *    — never used and never moving B's state; different lengths are
 *    WRONG_LENGTH. The same count under the old scheme (data ID = CAN ID, no
 *    sequence bits in the CRC) is printed for comparison.
 *  - every 1- and 2-bit error of a frame is not usable: for every reference
 *    and every in-window step (the errors that change the counter move the
 *    expected bits 4..7 too), and when searching. Error detection does not
 *    depend on the data ID (the CRC is linear), so one frame per
 *    (length, max_delta) class of the DBC is enough; the class list is printed.
 *  - replays: a frame 1..240 transmissions old is not usable and leaves the
 *    reference, so the genuine next frame is OK; a replayed pair too.
 *  - measured and bounded: the share of 3-bit errors and of error bursts
 *    that pass as OK (a perfect 8-bit check passes 1/256). Bursts of up to 8
 *    bits pass only where they hit the counter and the step they fake wraps
 *    into the unsent bits 4..7 (the price of those bits in the CRC).
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <string.h>

#include "wt_can_db.h"
#include "wt_e2e.h"
#include "wt_test.h"

#define NB(len) (8 * (int)(len)) /* transmitted bits */

static wt_e2e_result check(const wt_e2e_cfg *c, wt_e2e_rx *rx, const uint8_t *f, size_t len)
{
    wt_e2e_result r = WT_E2E_RESULT_COUNT;
    assert_int_equal(wt_e2e_check(c, rx, f, len, &r), WT_OK);
    return r;
}

static void fill(wt_rng *g, uint8_t *f, size_t len)
{
    for (size_t i = 0; i < len; ++i) f[i] = (uint8_t)wt_rng_u64(g);
}

static void protect(const wt_e2e_cfg *c, uint8_t seq, uint8_t *f)
{
    wt_e2e_tx tx = { seq };
    assert_int_equal(wt_e2e_protect(c, &tx, f, c->length), WT_OK);
}

/* Bit `bit` in transmission order: byte 0 first, most significant bit first
 * (CAN sends MSB first, and the non-reflected CRC reads it so: a burst here
 * is a burst on the wire and in the CRC). */
static void flip(uint8_t *f, int bit) { f[bit / 8] ^= (uint8_t)(0x80u >> (bit % 8)); }

/* The old scheme's CRC (data ID = CAN ID, no sequence bits): for the "before" count. */
static uint8_t old_crc(uint16_t can_id, const uint8_t *f, size_t len)
{
    const uint8_t id[2] = { (uint8_t)(can_id & 0xFFu), (uint8_t)(can_id >> 8) };
    uint8_t reg = wt_crc8_j1850_update(0xFFu, id, 2);
    reg = wt_crc8_j1850_update(reg, f + 1, len - 1);
    return (uint8_t)(reg ^ 0xFFu);
}

static void test_no_masquerade(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 1503);
    long pairs = 0, after = 0, old_pairs = 0, checks = 0;
    for (int a = 0; a < WT_CAN_DB_N_MSGS; ++a)
        for (int b = 0; b < WT_CAN_DB_N_MSGS; ++b) {
            if (a == b) continue;
            const wt_e2e_cfg *A = &wt_can_db_msgs[a].e2e, *B = &wt_can_db_msgs[b].e2e;
            assert_int_not_equal(A->data_id, B->data_id);
            uint8_t f[WT_E2E_MAX_LEN];
            if (A->length != B->length) { /* another length: never anything but WRONG_LENGTH */
                fill(&g, f, A->length);
                protect(A, 0, f);
                wt_e2e_rx rx = { .synced = 2 };
                assert_int_equal(check(B, &rx, f, A->length), WT_E2E_WRONG_LENGTH);
                continue;
            }
            ++pairs;
            /* before: the old CRC of A's frame equals B's for every payload
             * (the difference is payload-independent: the CRC is linear) */
            fill(&g, f, A->length);
            if (old_crc(wt_can_db_msgs[a].id, f, A->length) == old_crc(wt_can_db_msgs[b].id, f, A->length)) {
                ++old_pairs;
                if (a < b) print_message("  old scheme: %s (0x%03x) passes as %s (0x%03x)\n", wt_can_db_msgs[a].name,
                                         wt_can_db_msgs[a].id, wt_can_db_msgs[b].name, wt_can_db_msgs[b].id);
            }
            long bad = 0;
            for (int sa = 0; sa < 256; ++sa) {
                fill(&g, f, A->length);
                protect(A, (uint8_t)sa, f);
                wt_e2e_rx rx = { 0 };
                bad += check(B, &rx, f, A->length) != WT_E2E_WRONG_CRC; /* searching */
                ++checks;
                for (int ref = 0; ref < 256; ++ref)
                    for (uint8_t sy = 1; sy <= 2; ++sy) {
                        wt_e2e_rx r = { .synced = sy, .last_counter = (uint8_t)ref };
                        const wt_e2e_result res = check(B, &r, f, A->length);
                        ++checks;
                        if (res != WT_E2E_WRONG_CRC || r.last_counter != ref || r.synced != sy) ++bad;
                    }
            }
            if (bad) print_message("  %s passes as %s in %ld states\n", wt_can_db_msgs[a].name, wt_can_db_msgs[b].name, bad);
            after += bad;
        }
    /* all 2^11 IDs under the old scheme, 8-byte frames: how many others each collides with */
    int min_c = 1 << 11, max_c = 0;
    for (unsigned x = 0; x < 2048; x += 37) {
        int n = 0;
        uint8_t f[8] = { 0 };
        for (unsigned y = 0; y < 2048; ++y)
            if (y != x && old_crc((uint16_t)x, f, 8) == old_crc((uint16_t)y, f, 8)) ++n;
        if (n < min_c) min_c = n;
        if (n > max_c) max_c = n;
    }
    print_message("masquerade: %ld ordered same-length DBC pairs, %ld checks: %ld accepted "
                  "(old scheme: %ld pairs pass for every payload; an 11-bit ID collides with %d..%d others)\n",
                  pairs, checks, after, old_pairs, min_c, max_c);
    assert_int_equal(after, 0);
    assert_true(old_pairs > 0 && min_c == 7 && max_c == 7); /* the finding, reproduced */
}

/* One DBC frame per (length, max_delta) class. */
static int classes(const wt_e2e_cfg *out[], int cap)
{
    int n = 0;
    for (int i = 0; i < WT_CAN_DB_N_MSGS; ++i) {
        const wt_e2e_cfg *c = &wt_can_db_msgs[i].e2e;
        int seen = 0;
        for (int k = 0; k < n; ++k) seen |= out[k]->length == c->length && out[k]->max_delta == c->max_delta;
        if (!seen && n < cap) out[n++] = c;
    }
    return n;
}

static void test_one_and_two_bit_errors(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 1504);
    const wt_e2e_cfg *cls[WT_CAN_DB_N_MSGS];
    const int ncls = classes(cls, WT_CAN_DB_N_MSGS);
    long total = 0, usable = 0, moved = 0;
    for (int k = 0; k < ncls; ++k) {
        const wt_e2e_cfg *c = cls[k];
        const int nb = NB(c->length);
        long n_here = 0;
        for (int ref = 0; ref < 256; ++ref)
            for (int d = 1; d <= c->max_delta; ++d) {
                uint8_t f[WT_E2E_MAX_LEN], e[WT_E2E_MAX_LEN];
                fill(&g, f, c->length);
                protect(c, (uint8_t)(ref + d), f);
                const wt_e2e_rx r0 = { .synced = 2, .last_counter = (uint8_t)ref };
                for (int i = 0; i < nb; ++i)
                    for (int j = i; j < nb; ++j) { /* j == i: the single-bit error */
                        memcpy(e, f, c->length);
                        flip(e, i);
                        if (j != i) flip(e, j);
                        wt_e2e_rx r = r0;
                        const wt_e2e_result res = check(c, &r, e, c->length);
                        ++n_here;
                        if (wt_e2e_usable(res)) {
                            ++usable;
                            print_message("  length %u: bits %d,%d ref %d step %d pass\n", c->length, i, j, ref, d);
                        }
                        moved += r.last_counter != ref;
                        if (ref == 0 && d == 1) { /* searching: never more than INITIAL */
                            wt_e2e_rx s = { 0 };
                            if (wt_e2e_usable(check(c, &s, e, c->length))) ++usable;
                        }
                    }
            }
        print_message("  class length %u max_delta %u (e.g. data ID 0x%04x): %ld 1/2-bit errors checked\n", c->length,
                      c->max_delta, c->data_id, n_here);
        total += n_here;
    }
    print_message("1- and 2-bit errors: %ld checked, %ld usable; %ld moved the reference (WRONG_SEQUENCE, not used)\n",
                  total, usable, moved);
    assert_int_equal(usable, 0);
}

/* Flip a burst of b bits at `at`: both ends, and the inner bits given by `in`. */
static void burst(uint8_t *e, int at, int b, unsigned in)
{
    flip(e, at);
    if (b > 1) flip(e, at + b - 1);
    for (int q = 0; q < b - 2; ++q)
        if (in & (1u << q)) flip(e, at + 1 + q);
}

/* Of the errors of one kind, the share that passes as OK for the genuine next
 * frame (step 1) after the references in refs[]. kind 3: all 3-bit errors;
 * kind b (>= 1): every burst of exactly b bits (ends flipped, inside anything). */
static void rate(const wt_e2e_cfg *c, const int *refs, int nrefs, int kind, wt_rng *g, long *n, long *ok)
{
    const int nb = NB(c->length);
    for (int k = 0; k < nrefs; ++k) {
        uint8_t f[WT_E2E_MAX_LEN], e[WT_E2E_MAX_LEN];
        fill(g, f, c->length);
        protect(c, (uint8_t)(refs[k] + 1), f);
        const wt_e2e_rx r0 = { .synced = 2, .last_counter = (uint8_t)refs[k] };
        if (kind == 3) {
            for (int i = 0; i < nb; ++i)
                for (int j = i + 1; j < nb; ++j)
                    for (int l = j + 1; l < nb; ++l) {
                        memcpy(e, f, c->length);
                        flip(e, i); flip(e, j); flip(e, l);
                        wt_e2e_rx r = r0;
                        ++*n;
                        *ok += wt_e2e_usable(check(c, &r, e, c->length));
                    }
            continue;
        }
        const int b = -kind;
        for (int at = 0; at + b <= nb; ++at)
            for (unsigned in = 0; in < (b > 2 ? 1u << (b - 2) : 1u); ++in) {
                memcpy(e, f, c->length);
                burst(e, at, b, in);
                wt_e2e_rx r = r0;
                ++*n;
                *ok += wt_e2e_usable(check(c, &r, e, c->length));
            }
    }
}

/* The share of 3-bit errors and of bursts that pass as OK, measured per
 * (length, max_delta) class of the DBC. References:
 * 3-bit errors 16 (every value of bits 0..3, so the step wraps into bits
 * 4..7 in one of them), bursts up to 8 bits 32 (each value of bits 0..3
 * twice), longer bursts 2 (one wrapping). */
static void test_residual_rates(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 1505);
    int r32[32], r16[16];
    for (int i = 0; i < 16; ++i) r16[i] = i * 17;
    for (int i = 0; i < 32; ++i) r32[i] = (i * 17 + (i / 16) * 128) % 256;
    const int r2[2] = { 0x5F, 0x83 };
    const wt_e2e_cfg *cls[WT_CAN_DB_N_MSGS];
    const int ncls = classes(cls, WT_CAN_DB_N_MSGS);
    for (int k = 0; k < ncls; ++k) {
        const wt_e2e_cfg *c = cls[k];
        long n3 = 0, ok3 = 0, n8 = 0, ok8 = 0, n16 = 0, ok16 = 0, n9 = 0, ok9 = 0;
        rate(c, r16, 16, 3, &g, &n3, &ok3);
        for (int b = 1; b <= 8; ++b) rate(c, r32, 32, -b, &g, &n8, &ok8);
        rate(c, r2, 2, -9, &g, &n9, &ok9);
        for (int b = 9; b <= 16; ++b) rate(c, r2, 2, -b, &g, &n16, &ok16);
        const double q3 = (double)ok3 / (double)n3, q8 = (double)ok8 / (double)n8, q16 = (double)ok16 / (double)n16;
        print_message("residual, %u-byte frames (max_delta %u): 3-bit errors %ld of %ld pass (1/%.0f); "
                      "bursts of 1..8 bits %ld of %ld (1/%.0f); 9..16 bits %ld of %ld (1/%.0f; 9 bits: %ld of %ld)\n",
                      c->length, c->max_delta, ok3, n3, ok3 ? 1 / q3 : 0.0, ok8, n8, ok8 ? 1 / q8 : 0.0, ok16, n16,
                      ok16 ? 1 / q16 : 0.0, ok9, n9);
        /* a perfect 8-bit check passes 1/256 of random errors: bounds with a margin of 2 */
        assert_true(q3 < 1.0 / 128);
        assert_true(q8 < 1.0 / 512); /* only bursts that hit the counter and make it wrap */
        assert_true(q16 < 1.0 / 128);
    }
}

/* A sender streams; after each genuine frame the receiver sees a frame k
 * transmissions older than it (and, for pairs, the one after that), then
 * the genuine next frame. */
static void test_replay(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 1506);
    long used_old = 0, bad_next = 0, tried = 0, old_model = 0;
    for (int m = 0; m < WT_CAN_DB_N_MSGS; ++m) {
        const wt_e2e_cfg *c = &wt_can_db_msgs[m].e2e;
        static uint8_t hist[512][WT_E2E_MAX_LEN];
        wt_e2e_tx tx = { (uint8_t)wt_rng_u64(&g) };
        for (int i = 0; i < 512; ++i) {
            fill(&g, hist[i], c->length);
            assert_int_equal(wt_e2e_protect(c, &tx, hist[i], c->length), WT_OK);
        }
        for (int k = 1; k <= 300; ++k)
            for (int pair = 0; pair <= 1; ++pair) {
                const int now = 400; /* the last genuine frame */
                wt_e2e_rx rx = { 0 };
                check(c, &rx, hist[now - 1], c->length);
                assert_int_equal(check(c, &rx, hist[now], c->length), WT_E2E_OK);
                const wt_e2e_result r1 = check(c, &rx, hist[now - k], c->length);
                wt_e2e_result r2 = WT_E2E_WRONG_CRC;
                if (pair) r2 = check(c, &rx, hist[now - k + 1], c->length);
                const wt_e2e_result nx = check(c, &rx, hist[now + 1], c->length);
                ++tried;
                const int used = wt_e2e_usable(r1) || (pair && k > 1 && wt_e2e_usable(r2));
                if (k <= 240) {
                    if (used) fail_msg("%s: a replay %d old was used", wt_can_db_msgs[m].name, k);
                    if (nx != WT_E2E_OK) fail_msg("%s: after a replay %d old the genuine frame is %s",
                                                  wt_can_db_msgs[m].name, k, wt_e2e_result_str(nx));
                }
                /* exactly the replays 256·m − j old with j in the window (or the pair's second) */
                /* step of a frame k old seen after the last genuine one */
#define STEP(k) ((256 - (k) % 256) % 256)
                const int in_win = STEP(k) >= 1 && STEP(k) <= c->max_delta;
                /* a pair: its second frame is taken if the first was, or if the
                 * first moved the reference (WRONG_SEQUENCE, steps up to 15), or
                 * on its own */
                const int moved1 = STEP(k) >= 1 && STEP(k) <= 15;
                const int in_win2 = pair && k > 1 && (moved1 || (STEP(k - 1) >= 1 && STEP(k - 1) <= c->max_delta));
#undef STEP
                if (used != (in_win || in_win2)) fail_msg("%s: replay %d old (pair %d): used %d", wt_can_db_msgs[m].name, k, pair, used);
                used_old += used;
                bad_next += nx != WT_E2E_OK;
                /* the old 4-bit scheme took a replay k old iff (-k mod 16) is in the window */
                if (!pair) old_model += ((16 - k % 16) % 16) >= 1 && ((16 - k % 16) % 16) <= c->max_delta;
            }
    }
    print_message("replays 1..300 frames old (single and pairs, every DBC frame, %ld cases): replays 1..240 old never "
                  "used, genuine next always OK; over 1..300: %ld used (exactly 256 - j old with j <= max_delta, pairs j <= 15), %ld genuine next "
                  "frames lost; the old 4-bit scheme would have used %ld of the %ld single replays\n",
                  tried, used_old, bad_next, old_model, tried / 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_masquerade),
        cmocka_unit_test(test_one_and_two_bit_errors),
        cmocka_unit_test(test_residual_rates),
        cmocka_unit_test(test_replay),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
