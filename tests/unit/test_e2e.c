/* End-to-end protection (firmware/wt_e2e.h): CRC-8/SAE-J1850 against its
 * catalogued check values and a bitwise reference, the data-ID and sequence
 * inclusion, every sequence case, the search, the watchdog (K bad in a row)
 * and the reference drop, bad arguments. The properties over the DBC's
 * frames (no masquerade, bit flips, replays, residual rates) are
 * tests/unit/test_e2e_db.c. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <string.h>

#include "wt_e2e.h"
#include "wt_test.h"

/* Bitwise CRC-8, MSB first, poly 0x1D — written from the definition,
 * independent of the table in wt_e2e.c. */
static uint8_t ref_crc8(uint8_t reg, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        reg ^= p[i];
        for (int b = 0; b < 8; ++b) reg = (uint8_t)((reg & 0x80u) ? (unsigned)(reg << 1) ^ 0x1Du : (unsigned)(reg << 1));
    }
    return reg;
}

static void test_crc_check_values(void **state)
{
    (void)state;
    /* The catalogue check value of CRC-8/SAE-J1850 ("123456789"). */
    assert_int_equal(wt_crc8_j1850((const uint8_t *)"123456789", 9), 0x4B);
    /* The AUTOSAR CRC library's SAE-J1850 test vectors (SWS_Crc, 8-bit table). */
    static const struct { const char *hex; uint8_t crc; } v[] = {
        { "00000000", 0x59 }, { "F20183", 0x37 }, { "0FAA0055", 0x79 }, { "00FF5511", 0xB8 },
        { "332255AABBCCDDEEFF", 0xCB }, { "926B55", 0x8C }, { "FFFFFFFF", 0x74 },
    };
    for (size_t k = 0; k < sizeof v / sizeof v[0]; ++k) {
        uint8_t b[16];
        size_t n = strlen(v[k].hex) / 2;
        for (size_t i = 0; i < n; ++i) {
            unsigned x;
            sscanf(v[k].hex + 2 * i, "%2x", &x);
            b[i] = (uint8_t)x;
        }
        assert_int_equal(wt_crc8_j1850(b, n), v[k].crc);
        assert_int_equal(ref_crc8(0xFF, b, n) ^ 0xFF, v[k].crc); /* the reference agrees too */
    }
    /* the empty message: init ^ xorout */
    assert_int_equal(wt_crc8_j1850(NULL, 0), 0x00);
}

static void test_crc_table_and_chaining(void **state)
{
    (void)state;
    /* every table entry, through every register value */
    for (int r = 0; r < 256; ++r)
        for (int b = 0; b < 256; ++b) {
            const uint8_t x = (uint8_t)b;
            if (wt_crc8_j1850_update((uint8_t)r, &x, 1) != ref_crc8((uint8_t)r, &x, 1))
                fail_msg("reg %02x byte %02x", r, b);
        }
    wt_rng g;
    wt_rng_seed(&g, 8111);
    for (int k = 0; k < 200; ++k) {
        uint8_t buf[64];
        const size_t n = (size_t)(wt_rng_u64(&g) % 65), cut = n ? (size_t)(wt_rng_u64(&g) % (n + 1)) : 0;
        for (size_t i = 0; i < n; ++i) buf[i] = (uint8_t)wt_rng_u64(&g);
        const uint8_t one = wt_crc8_j1850_update(0xFF, buf, n);
        const uint8_t two = wt_crc8_j1850_update(wt_crc8_j1850_update(0xFF, buf, cut), buf + cut, n - cut);
        assert_int_equal(one, two);
        assert_int_equal(wt_crc8_j1850(buf, n), ref_crc8(0xFF, buf, n) ^ 0xFF);
    }
}

/* The inclusion as documented: data ID low byte, high byte, seq >> 4, data[1..]. */
static void test_frame_crc_layout(void **state)
{
    (void)state;
    wt_rng g;
    wt_rng_seed(&g, 4242);
    for (int k = 0; k < 500; ++k) {
        uint8_t f[24], seq[27];
        const size_t len = 2 + (size_t)(wt_rng_u64(&g) % 23);
        const uint16_t id = (uint16_t)wt_rng_u64(&g);
        const uint8_t sq = (uint8_t)wt_rng_u64(&g);
        for (size_t i = 0; i < len; ++i) f[i] = (uint8_t)wt_rng_u64(&g);
        seq[0] = (uint8_t)(id & 0xFF);
        seq[1] = (uint8_t)(id >> 8);
        seq[2] = (uint8_t)(sq >> 4);
        memcpy(seq + 3, f + 1, len - 1);
        assert_int_equal(wt_e2e_frame_crc(id, sq, f, len), ref_crc8(0xFF, seq, len + 2) ^ 0xFF);
        /* byte 0 and the sequence's bits 0..3 (sent in data[1]) do not take part otherwise */
        const uint8_t c = wt_e2e_frame_crc(id, sq, f, len);
        f[0] ^= 0x5A;
        assert_int_equal(wt_e2e_frame_crc(id, (uint8_t)(sq ^ 0x0F), f, len), c);
        /* bits 4..7 do */
        assert_int_not_equal(wt_e2e_frame_crc(id, (uint8_t)(sq ^ 0x10), f, len), c);
    }
}

static wt_e2e_cfg cfg8(uint8_t max_delta, uint8_t k)
{
    return (wt_e2e_cfg){ .data_id = 0x101, .length = 8, .max_delta = max_delta, .trip_after = k };
}

/* A protected frame with counter ctr and payload byte p. */
static void make(const wt_e2e_cfg *c, uint8_t ctr, uint8_t p, uint8_t f[8])
{
    wt_e2e_tx tx = { ctr };
    memset(f, p, 8);
    assert_int_equal(wt_e2e_protect(c, &tx, f, 8), WT_OK);
}

static wt_e2e_result check(const wt_e2e_cfg *c, wt_e2e_rx *rx, const uint8_t *f, size_t len)
{
    wt_e2e_result r = WT_E2E_RESULT_COUNT;
    assert_int_equal(wt_e2e_check(c, rx, f, len, &r), WT_OK);
    return r;
}

static void test_protect(void **state)
{
    (void)state;
    const wt_e2e_cfg c = cfg8(2, 3);
    wt_e2e_tx tx;
    assert_int_equal(wt_e2e_tx_init(&tx), WT_OK);
    uint8_t f[8];
    for (int k = 0; k < 600; ++k) {
        memset(f, 0xA7, sizeof f); /* high nibble of byte 1 is 0xA: kept */
        assert_int_equal(wt_e2e_protect(&c, &tx, f, 8), WT_OK);
        assert_int_equal(f[1], 0xA0 | (k % 16));
        assert_int_equal(f[0], wt_e2e_frame_crc(0x101, (uint8_t)(k % 256), f, 8));
        for (int i = 2; i < 8; ++i) assert_int_equal(f[i], 0xA7);
        assert_int_equal(tx.counter, (k + 1) % 256);
    }
    /* wrong length: refused, frame untouched */
    memset(f, 0x11, sizeof f);
    assert_int_equal(wt_e2e_protect(&c, &tx, f, 7), WT_E_ARG);
    for (int i = 0; i < 8; ++i) assert_int_equal(f[i], 0x11);
}

/* Every (reference, received) sequence pair for every max_delta, against the
 * step-counting definition: a receiver confirmed on `last` (INITIAL, then
 * OK), then a frame with sequence `got`. */
static void test_sequence_cases_exhaustive(void **state)
{
    (void)state;
    for (uint8_t md = 1; md <= WT_E2E_MAX_DELTA; ++md) {
        const wt_e2e_cfg c = cfg8(md, 255);
        for (int last = 0; last < 256; last += 7)
            for (int got = 0; got < 256; ++got) {
                wt_e2e_rx rx;
                wt_e2e_rx_init(&rx);
                uint8_t f[8];
                make(&c, (uint8_t)(last - 1), 0x33, f);
                assert_int_equal(check(&c, &rx, f, 8), WT_E2E_INITIAL);
                make(&c, (uint8_t)last, 0x33, f);
                assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);
                assert_int_equal(rx.synced, 2);
                const int steps = (got - last + 256) % 256;
                const wt_e2e_result want = steps == 0 ? WT_E2E_REPEATED
                                           : steps <= md ? WT_E2E_OK
                                           : steps < 16  ? WT_E2E_WRONG_SEQUENCE
                                                         : WT_E2E_WRONG_CRC; /* bits 4..7 differ */
                make(&c, (uint8_t)got, 0x44, f);
                const wt_e2e_result r = check(&c, &rx, f, 8);
                if (r != want) fail_msg("max_delta %d last %d got %d: %s, want %s", md, last, got,
                                        wt_e2e_result_str(r), wt_e2e_result_str(want));
                assert_int_equal(rx.lost, want == WT_E2E_OK ? (uint32_t)(steps - 1) : 0u);
                assert_int_equal(rx.count[want], want == WT_E2E_OK ? 2 : 1);
                /* the reference: moved by OK and WRONG_SEQUENCE only */
                const int ref = (want == WT_E2E_OK || want == WT_E2E_WRONG_SEQUENCE) ? got : last;
                assert_int_equal(rx.last_counter, ref);
                assert_int_equal(rx.synced, want == WT_E2E_WRONG_SEQUENCE ? 1 : 2);
                /* the sender's next frame after the reference is accepted: no lock-out */
                make(&c, (uint8_t)(ref + 1), 0x55, f);
                assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);
            }
    }
}

/* Searching: a frame of any sequence is INITIAL, learns that sequence (all
 * 8 bits, from the CRC), and the next one is OK; unconfirmed, a frame that
 * does not fit the reference is searched again. */
static void test_search(void **state)
{
    (void)state;
    const wt_e2e_cfg c = cfg8(3, 255);
    for (int s = 0; s < 256; ++s) {
        wt_e2e_rx rx = { 0 };
        uint8_t f[8];
        make(&c, (uint8_t)s, (uint8_t)(s * 7), f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_INITIAL);
        assert_int_equal(rx.last_counter, s);
        assert_int_equal(rx.synced, 1);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_REPEATED);
        /* unconfirmed: a frame 100 transmissions later is searched: INITIAL again */
        make(&c, (uint8_t)(s + 100), 0x11, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_INITIAL);
        assert_int_equal(rx.last_counter, (s + 100) % 256);
        make(&c, (uint8_t)(s + 101), 0x12, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);
        assert_int_equal(rx.synced, 2);
        /* confirmed: a frame 100 later is not searched, and does not move the reference */
        make(&c, (uint8_t)(s + 201), 0x13, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_WRONG_CRC);
        assert_int_equal(rx.last_counter, (s + 101) % 256);
    }
}

static void test_bad_frames_leave_state(void **state)
{
    (void)state;
    const wt_e2e_cfg c = cfg8(2, 100);
    wt_e2e_rx rx = { 0 };
    uint8_t f[8], g[8];
    make(&c, 2, 0x10, f);
    assert_int_equal(check(&c, &rx, f, 8), WT_E2E_INITIAL);
    make(&c, 3, 0x10, f);
    assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);
    /* a corrupted copy of the next frame, then the next frame itself: OK */
    make(&c, 4, 0x20, g);
    for (int bit = 0; bit < 64; ++bit) {
        uint8_t h[8];
        memcpy(h, g, 8);
        h[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        wt_e2e_rx r1 = rx;
        assert_int_equal(check(&c, &r1, h, 8), WT_E2E_WRONG_CRC); /* every single-bit error */
        assert_int_equal(r1.last_counter, 3);
    }
    assert_int_equal(check(&c, &rx, g, 7), WT_E2E_WRONG_LENGTH);
    assert_int_equal(check(&c, &rx, NULL, 0), WT_E2E_WRONG_LENGTH);
    assert_int_equal(rx.last_counter, 3);
    assert_int_equal(check(&c, &rx, g, 8), WT_E2E_OK);
    /* the same frame under another data ID fails: every single-bit ID error */
    for (int bit = 0; bit < 16; ++bit) {
        wt_e2e_cfg other = c;
        other.data_id = (uint16_t)(c.data_id ^ (1u << bit));
        wt_e2e_rx r2 = rx;
        r2.last_counter = 3;
        assert_int_equal(check(&other, &r2, g, 8), WT_E2E_WRONG_CRC);
    }
    /* all single-bit errors in frames of every legal length */
    static const uint8_t lens[] = { 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24 };
    for (size_t k = 0; k < sizeof lens; ++k) {
        const wt_e2e_cfg cl = { 0x0C1, lens[k], 3, 5 };
        uint8_t b[24];
        memset(b, 0x6D, sizeof b);
        wt_e2e_tx tx = { 9 };
        assert_int_equal(wt_e2e_protect(&cl, &tx, b, lens[k]), WT_OK);
        const wt_e2e_rx r3 = { .synced = 2, .last_counter = 8 };
        for (int bit = 0; bit < 8 * lens[k]; ++bit) {
            wt_e2e_rx r = r3;
            b[bit / 8] ^= (uint8_t)(1u << (bit % 8));
            assert_false(wt_e2e_usable(check(&cl, &r, b, lens[k])));
            b[bit / 8] ^= (uint8_t)(1u << (bit % 8));
        }
        wt_e2e_rx r = r3;
        assert_int_equal(check(&cl, &r, b, lens[k]), WT_E2E_OK);
        wt_e2e_rx r4 = { 0 };
        assert_int_equal(check(&cl, &r4, b, lens[k]), WT_E2E_INITIAL);
    }
}

static void test_watchdog_k_in_a_row(void **state)
{
    (void)state;
    for (uint8_t k = 1; k <= 6; ++k) {
        const wt_e2e_cfg c = cfg8(2, k);
        wt_e2e_rx rx;
        wt_e2e_rx_init(&rx);
        uint8_t f[8], bad[8];
        uint8_t ctr = 0;
        make(&c, ctr, 1, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_INITIAL);
        assert_int_equal(rx.bad_in_row, 0); /* INITIAL only taught the sequence: not bad */
        make(&c, ++ctr, 1, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);
        /* k-1 bad ones of mixed kinds, then a good one: no trip */
        for (int round = 0; round < 3; ++round) {
            for (int i = 0; i < k - 1; ++i) {
                switch (i % 4) {
                case 0: memcpy(bad, f, 8); bad[5] ^= 4; check(&c, &rx, bad, 8); break;   /* crc */
                case 1: check(&c, &rx, f, 8); break;                                     /* repeated */
                case 2: check(&c, &rx, f, 6); break;                                     /* length */
                case 3: assert_int_equal(wt_e2e_rx_missed(&c, &rx), WT_OK); break;       /* no data */
                }
                assert_false(wt_e2e_usable(rx.last));
                assert_int_equal(rx.bad_in_row, i + 1);
                assert_int_equal(rx.tripped, 0);
            }
            make(&c, ++ctr, 2, f);
            assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);
            assert_int_equal(rx.bad_in_row, 0);
        }
        /* k bad in a row (sequence jumps of 5): trips, and stays tripped */
        for (int i = 0; i < k; ++i) {
            ctr = (uint8_t)(ctr + 5);
            make(&c, ctr, 3, f);
            assert_int_equal(check(&c, &rx, f, 8), WT_E2E_WRONG_SEQUENCE);
            assert_int_equal(rx.tripped, i + 1 >= k);
            assert_int_equal(rx.synced, 1); /* each one the new reference */
        }
        make(&c, ++ctr, 4, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK); /* usable again */
        assert_int_equal(rx.tripped, 1);                   /* but the latch holds */
        /* K missing frames trip it and drop the reference: INITIAL, then OK */
        wt_e2e_rx_reset(&rx);
        for (int i = 0; i < k; ++i) {
            assert_int_equal(rx.synced, 2);
            wt_e2e_rx_missed(&c, &rx);
        }
        assert_int_equal(rx.tripped, 1);
        assert_int_equal(rx.synced, 0);
        make(&c, ++ctr, 4, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_INITIAL);
        make(&c, ++ctr, 4, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);
        assert_int_equal(wt_e2e_rx_reset(&rx), WT_OK);
        assert_int_equal(rx.tripped, 0);
        make(&c, ++ctr, 5, f);
        assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);  /* the reference kept */
        assert_int_equal(rx.count[WT_E2E_WRONG_SEQUENCE], k); /* statistics kept */
    }
}

/* A loss of L frames (the caller calls rx_missed for each overdue one): how
 * many genuine frames after it are not usable, as documented in wt_e2e.h. */
static void test_loss_resync(void **state)
{
    (void)state;
    for (uint8_t md = 1; md <= WT_E2E_MAX_DELTA; ++md)
        for (uint8_t k = 2; k <= 40; k = (uint8_t)(k + 19))
            for (int L = 0; L <= 300; ++L) {
                const wt_e2e_cfg c = cfg8(md, k);
                wt_e2e_rx rx = { 0 };
                wt_e2e_tx tx = { (uint8_t)(L * 31) };
                uint8_t f[8];
                memset(f, 0, sizeof f);
                wt_e2e_protect(&c, &tx, f, 8);
                check(&c, &rx, f, 8);
                wt_e2e_protect(&c, &tx, f, 8);
                assert_int_equal(check(&c, &rx, f, 8), WT_E2E_OK);
                for (int i = 0; i < L; ++i) {
                    wt_e2e_protect(&c, &tx, f, 8); /* sent, lost */
                    wt_e2e_rx_missed(&c, &rx);
                }
                int unusable = 0;
                while (1) {
                    wt_e2e_protect(&c, &tx, f, 8);
                    if (check(&c, &rx, f, 8) == WT_E2E_OK) break;
                    if (++unusable > 40) fail_msg("md %d K %d loss %d: no resync", md, k, L);
                }
                /* a loss the window covers: nothing more lost; up to 14: one more
                 * (WRONG_SEQUENCE); longer: WRONG_CRC until the reference is
                 * dropped at the trip (or after 16 bad in a row), then INITIAL;
                 * dropped during the loss: INITIAL */
                const int drop = k < WT_E2E_RESYNC_AFTER ? k : (int)WT_E2E_RESYNC_AFTER;
                int want;
                if (L >= drop) want = 1;                     /* dropped during the loss: INITIAL */
                else if (L + 1 <= md) want = 0;
                else if (L + 1 < 16) want = 1;               /* WRONG_SEQUENCE */
                else want = drop - L + 1;                    /* WRONG_CRC until the drop, then INITIAL */
                if (unusable != want) fail_msg("md %d K %d loss %d: %d unusable, want %d", md, k, L, unusable, want);
                assert_int_equal(rx.lost, L < drop && L + 1 <= md ? (uint32_t)L : 0u);
            }
}

static void test_bad_arguments(void **state)
{
    (void)state;
    const wt_e2e_cfg ok = cfg8(2, 3);
    wt_e2e_cfg bad[] = { ok, ok, ok, ok, ok, ok };
    bad[0].length = 1;
    bad[1].length = 9;
    bad[2].length = 32;
    bad[3].max_delta = 0;
    bad[4].max_delta = WT_E2E_MAX_DELTA + 1;
    bad[5].trip_after = 0;
    uint8_t f[8] = { 0 };
    wt_e2e_rx rx = { 0 };
    wt_e2e_tx tx = { 0 };
    wt_e2e_result r;
    assert_int_equal(wt_e2e_cfg_check(&ok), WT_OK);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        assert_int_equal(wt_e2e_cfg_check(&bad[i]), WT_E_ARG);
        assert_int_equal(wt_e2e_protect(&bad[i], &tx, f, 8), WT_E_ARG);
        assert_int_equal(wt_e2e_check(&bad[i], &rx, f, 8, &r), WT_E_ARG);
        assert_int_equal(wt_e2e_rx_missed(&bad[i], &rx), WT_E_ARG);
    }
    assert_int_equal(wt_e2e_cfg_check(NULL), WT_E_ARG);
    assert_int_equal(wt_e2e_protect(&ok, NULL, f, 8), WT_E_ARG);
    assert_int_equal(wt_e2e_protect(&ok, &tx, NULL, 8), WT_E_ARG);
    assert_int_equal(wt_e2e_check(&ok, NULL, f, 8, &r), WT_E_ARG);
    assert_int_equal(wt_e2e_check(&ok, &rx, f, 8, NULL), WT_E_ARG);
    assert_int_equal(wt_e2e_check(&ok, &rx, NULL, 8, &r), WT_E_ARG);
    assert_int_equal(wt_e2e_tx_init(NULL), WT_E_ARG);
    assert_int_equal(wt_e2e_rx_init(NULL), WT_E_ARG);
    assert_int_equal(wt_e2e_rx_reset(NULL), WT_E_ARG);
    assert_string_equal(wt_e2e_result_str(WT_E2E_WRONG_SEQUENCE), "wrong-sequence");
    assert_string_equal(wt_e2e_result_str(WT_E2E_RESULT_COUNT), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_values),
        cmocka_unit_test(test_crc_table_and_chaining),
        cmocka_unit_test(test_frame_crc_layout),
        cmocka_unit_test(test_protect),
        cmocka_unit_test(test_sequence_cases_exhaustive),
        cmocka_unit_test(test_search),
        cmocka_unit_test(test_bad_frames_leave_state),
        cmocka_unit_test(test_watchdog_k_in_a_row),
        cmocka_unit_test(test_loss_resync),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
