#include "wt_e2e.h"

/* crc_table[b] = b·x^8 mod (x^8+x^4+x^3+x^2+1), MSB first (poly 0x1D).
 * tests/unit/test_e2e.c checks every entry against a bitwise computation. */
static const uint8_t crc_table[256] = {
    0x00, 0x1D, 0x3A, 0x27, 0x74, 0x69, 0x4E, 0x53, 0xE8, 0xF5, 0xD2, 0xCF,
    0x9C, 0x81, 0xA6, 0xBB, 0xCD, 0xD0, 0xF7, 0xEA, 0xB9, 0xA4, 0x83, 0x9E,
    0x25, 0x38, 0x1F, 0x02, 0x51, 0x4C, 0x6B, 0x76, 0x87, 0x9A, 0xBD, 0xA0,
    0xF3, 0xEE, 0xC9, 0xD4, 0x6F, 0x72, 0x55, 0x48, 0x1B, 0x06, 0x21, 0x3C,
    0x4A, 0x57, 0x70, 0x6D, 0x3E, 0x23, 0x04, 0x19, 0xA2, 0xBF, 0x98, 0x85,
    0xD6, 0xCB, 0xEC, 0xF1, 0x13, 0x0E, 0x29, 0x34, 0x67, 0x7A, 0x5D, 0x40,
    0xFB, 0xE6, 0xC1, 0xDC, 0x8F, 0x92, 0xB5, 0xA8, 0xDE, 0xC3, 0xE4, 0xF9,
    0xAA, 0xB7, 0x90, 0x8D, 0x36, 0x2B, 0x0C, 0x11, 0x42, 0x5F, 0x78, 0x65,
    0x94, 0x89, 0xAE, 0xB3, 0xE0, 0xFD, 0xDA, 0xC7, 0x7C, 0x61, 0x46, 0x5B,
    0x08, 0x15, 0x32, 0x2F, 0x59, 0x44, 0x63, 0x7E, 0x2D, 0x30, 0x17, 0x0A,
    0xB1, 0xAC, 0x8B, 0x96, 0xC5, 0xD8, 0xFF, 0xE2, 0x26, 0x3B, 0x1C, 0x01,
    0x52, 0x4F, 0x68, 0x75, 0xCE, 0xD3, 0xF4, 0xE9, 0xBA, 0xA7, 0x80, 0x9D,
    0xEB, 0xF6, 0xD1, 0xCC, 0x9F, 0x82, 0xA5, 0xB8, 0x03, 0x1E, 0x39, 0x24,
    0x77, 0x6A, 0x4D, 0x50, 0xA1, 0xBC, 0x9B, 0x86, 0xD5, 0xC8, 0xEF, 0xF2,
    0x49, 0x54, 0x73, 0x6E, 0x3D, 0x20, 0x07, 0x1A, 0x6C, 0x71, 0x56, 0x4B,
    0x18, 0x05, 0x22, 0x3F, 0x84, 0x99, 0xBE, 0xA3, 0xF0, 0xED, 0xCA, 0xD7,
    0x35, 0x28, 0x0F, 0x12, 0x41, 0x5C, 0x7B, 0x66, 0xDD, 0xC0, 0xE7, 0xFA,
    0xA9, 0xB4, 0x93, 0x8E, 0xF8, 0xE5, 0xC2, 0xDF, 0x8C, 0x91, 0xB6, 0xAB,
    0x10, 0x0D, 0x2A, 0x37, 0x64, 0x79, 0x5E, 0x43, 0xB2, 0xAF, 0x88, 0x95,
    0xC6, 0xDB, 0xFC, 0xE1, 0x5A, 0x47, 0x60, 0x7D, 0x2E, 0x33, 0x14, 0x09,
    0x7F, 0x62, 0x45, 0x58, 0x0B, 0x16, 0x31, 0x2C, 0x97, 0x8A, 0xAD, 0xB0,
    0xE3, 0xFE, 0xD9, 0xC4,
};

uint8_t wt_crc8_j1850_update(uint8_t reg, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; ++i) reg = crc_table[(uint8_t)(reg ^ p[i])];
    return reg;
}

uint8_t wt_crc8_j1850(const uint8_t *p, size_t n)
{
    return (uint8_t)(wt_crc8_j1850_update(0xFFu, p, n) ^ 0xFFu);
}

uint8_t wt_e2e_frame_crc(uint16_t data_id, uint8_t seq, const uint8_t *data, size_t len)
{
    const uint8_t pre[3] = { (uint8_t)(data_id & 0xFFu), (uint8_t)(data_id >> 8), (uint8_t)(seq >> 4) };
    uint8_t reg = wt_crc8_j1850_update(0xFFu, pre, 3);
    if (len > 1) reg = wt_crc8_j1850_update(reg, data + 1, len - 1);
    return (uint8_t)(reg ^ 0xFFu);
}

static int valid_length(unsigned len)
{
    if (len >= 2u && len <= 8u) return 1;
    switch (len) {
    case 12u: case 16u: case 20u: case 24u: return 1;
    default: return 0;
    }
}

wt_status wt_e2e_cfg_check(const wt_e2e_cfg *c)
{
    if (!c || !valid_length(c->length) || c->max_delta < 1u || c->max_delta > WT_E2E_MAX_DELTA ||
        c->trip_after < 1u)
        return WT_E_ARG;
    return WT_OK;
}

wt_status wt_e2e_tx_init(wt_e2e_tx *tx)
{
    if (!tx) return WT_E_ARG;
    tx->counter = 0;
    return WT_OK;
}

wt_status wt_e2e_rx_init(wt_e2e_rx *rx)
{
    if (!rx) return WT_E_ARG;
    *rx = (wt_e2e_rx){ 0 };
    return WT_OK;
}

wt_status wt_e2e_protect(const wt_e2e_cfg *c, wt_e2e_tx *tx, uint8_t *data, size_t len)
{
    if (!tx || !data || wt_e2e_cfg_check(c) != WT_OK || len != c->length) return WT_E_ARG;
    data[1] = (uint8_t)((data[1] & 0xF0u) | (tx->counter & 0x0Fu));
    data[0] = wt_e2e_frame_crc(c->data_id, tx->counter, data, len);
    tx->counter = (uint8_t)(tx->counter + 1u);
    return WT_OK;
}

static uint32_t sat_add(uint32_t a, uint32_t b) { return a > UINT32_MAX - b ? UINT32_MAX : a + b; }

/* The watchdog and the statistics, for every result. The step that trips
 * the watchdog (or makes WT_E2E_RESYNC_AFTER bad results in a row) also
 * drops the reference — unless this very frame just gave it
 * (WRONG_SEQUENCE): the receiver searches again. INITIAL counts neither way. */
static void account(const wt_e2e_cfg *c, wt_e2e_rx *rx, wt_e2e_result r)
{
    rx->last = r;
    rx->count[r] = sat_add(rx->count[r], 1u);
    if (wt_e2e_usable(r)) {
        rx->bad_in_row = 0;
        return;
    }
    if (r == WT_E2E_INITIAL) return; /* a valid frame that only taught the sequence: neither */
    if (rx->bad_in_row == UINT8_MAX) return;
    rx->bad_in_row++;
    if ((rx->bad_in_row == c->trip_after || rx->bad_in_row == WT_E2E_RESYNC_AFTER) && r != WT_E2E_WRONG_SEQUENCE)
        rx->synced = 0;
    if (rx->bad_in_row >= c->trip_after) rx->tripped = 1;
}

/* Searching: the one sequence with these bits 0..3 whose bits 4..7 make the
 * CRC match. Returns 1 and the sequence, or 0. At most one can match for an
 * intact frame: the 16 candidates change the CRC by 16 distinct values (the
 * CRC is linear and detects every burst within 8 bits). */
static int search(const wt_e2e_cfg *c, const uint8_t *data, size_t len, uint8_t *seq)
{
    const uint8_t id[2] = { (uint8_t)(c->data_id & 0xFFu), (uint8_t)(c->data_id >> 8) };
    const uint8_t reg_id = wt_crc8_j1850_update(0xFFu, id, 2);
    const uint8_t lo = (uint8_t)(data[1] & 0x0Fu);
    const uint8_t want = (uint8_t)(data[0] ^ 0xFFu); /* the register before the final XOR */
    for (unsigned hi = 0; hi < 16u; ++hi) {
        const uint8_t h = (uint8_t)hi;
        uint8_t reg = wt_crc8_j1850_update(reg_id, &h, 1);
        reg = wt_crc8_j1850_update(reg, data + 1, len - 1);
        if (reg == want) {
            *seq = (uint8_t)((hi << 4) | lo);
            return 1;
        }
    }
    return 0;
}

wt_status wt_e2e_check(const wt_e2e_cfg *c, wt_e2e_rx *rx, const uint8_t *data, size_t len,
                       wt_e2e_result *result)
{
    if (!rx || !result || (!data && len) || wt_e2e_cfg_check(c) != WT_OK) return WT_E_ARG;
    wt_e2e_result r = WT_E2E_WRONG_CRC;
    int decided = 0;
    if (len != c->length) {
        r = WT_E2E_WRONG_LENGTH;
        decided = 1;
    } else if (rx->synced) {
        const uint8_t delta = (uint8_t)(((data[1] & 0x0Fu) - rx->last_counter) & 0x0Fu);
        const uint8_t expect = (uint8_t)(rx->last_counter + delta);
        if (data[0] == wt_e2e_frame_crc(c->data_id, expect, data, len)) {
            decided = 1;
            if (delta == 0u) {
                r = WT_E2E_REPEATED;
            } else if (delta <= c->max_delta) {
                r = WT_E2E_OK;
                rx->lost = sat_add(rx->lost, (uint32_t)delta - 1u);
                rx->last_counter = expect;
                rx->synced = 2;
            } else {
                r = WT_E2E_WRONG_SEQUENCE;
                rx->last_counter = expect;
                rx->synced = 1;
            }
        } else if (rx->synced == 2) {
            decided = 1; /* confirmed: a mismatch never moves the reference */
        }
    }
    if (!decided) { /* searching, or the unconfirmed reference did not fit */
        uint8_t seq;
        if (search(c, data, len, &seq)) {
            r = WT_E2E_INITIAL;
            rx->last_counter = seq;
            rx->synced = 1;
        }
    }
    account(c, rx, r);
    *result = r;
    return WT_OK;
}

wt_status wt_e2e_rx_missed(const wt_e2e_cfg *c, wt_e2e_rx *rx)
{
    if (!rx || wt_e2e_cfg_check(c) != WT_OK) return WT_E_ARG;
    account(c, rx, WT_E2E_NO_DATA);
    return WT_OK;
}

wt_status wt_e2e_rx_reset(wt_e2e_rx *rx)
{
    if (!rx) return WT_E_ARG;
    rx->bad_in_row = 0;
    rx->tripped = 0;
    return WT_OK;
}

const char *wt_e2e_result_str(wt_e2e_result r)
{
    switch (r) {
    case WT_E2E_OK: return "ok";
    case WT_E2E_INITIAL: return "initial";
    case WT_E2E_REPEATED: return "repeated";
    case WT_E2E_WRONG_SEQUENCE: return "wrong-sequence";
    case WT_E2E_WRONG_CRC: return "wrong-crc";
    case WT_E2E_WRONG_LENGTH: return "wrong-length";
    case WT_E2E_NO_DATA: return "no-data";
    case WT_E2E_RESULT_COUNT: break;
    }
    return "unknown";
}
