/*
 * wt_e2e.h — end-to-end protection of CAN frames: CRC-8/SAE-J1850 and an
 * alive counter in every frame, checked by the receiver before it uses one.
 *
 * Every frame of the weldtrack protocol (can/weldtrack.dbc, docs/can.md)
 * has the same two-byte E2E header, the layout of AUTOSAR E2E profile 1:
 *
 *     byte 0        CRC-8 (below)
 *     byte 1 0..3   alive counter, 0..15, +1 (mod 16) per transmission
 *     byte 1 4..7   free for the frame's own signals
 *
 * CRC: CRC-8/SAE-J1850 — polynomial 0x1D (x^8+x^4+x^3+x^2+1), initial value
 * 0xFF, no reflection, final XOR 0xFF; check value of "123456789" is 0x4B.
 * It is computed in ONE pass over
 *
 *     data_id & 0xFF, data_id >> 8, data[1], data[2], …, data[len-1]
 *
 * i.e. the 16-bit data ID (low byte first, AUTOSAR's DataIDMode "BOTH") is
 * prepended to the frame without the CRC byte. The data ID is not sent; it
 * makes a frame that arrives under the wrong CAN ID (or a layout sent by a
 * misconfigured node) fail its CRC. weldtrack uses data ID = the 11-bit CAN ID.
 * Not bit-compatible with an AUTOSAR P1 stack: P1 chains Crc_CalculateCRC8
 * with start value 0xFF and IsFirstCall = FALSE, so its register effectively
 * starts at 0x00 without a final XOR, and its counter runs 0..14. Ours is
 * the plain catalogued CRC, reproducible with any CRC-8/SAE-J1850 routine.
 *
 * Receiver classification (wt_e2e_check), in this order:
 *     WRONG_LENGTH    len != cfg.length                         state unchanged
 *     WRONG_CRC       CRC mismatch (corrupt, or wrong data ID)  state unchanged
 *     INITIAL         first valid frame since init/reset        counter learned
 *     REPEATED        delta = 0 (the same counter again)        state unchanged
 *     OK              1 <= delta <= max_delta                   counter updated
 *     WRONG_SEQUENCE  delta > max_delta (frames were lost)      resync on it
 * where delta = (received - last accepted counter) mod 16. OK with delta > 1
 * adds delta - 1 to `lost`. A WRONG_SEQUENCE frame is not used, but the
 * receiver resynchronises on its counter, so the next in-sequence frame is OK
 * again (one extra frame lost, never a permanent lock-out). A 4-bit counter
 * cannot see a gap of a multiple of 16 frames: that is the deadline
 * watchdog's job (the caller calls wt_e2e_rx_missed when a cyclic frame is
 * overdue).
 *
 * USE A FRAME ONLY IF wt_e2e_usable(result) (OK or INITIAL).
 *
 * Watchdog: every result that is not usable (REPEATED, WRONG_SEQUENCE,
 * WRONG_CRC, WRONG_LENGTH, NO_DATA) counts as bad; a usable one resets the
 * run. cfg.trip_after (K) bad results in a row set rx.tripped, which stays
 * set (latched) until wt_e2e_rx_reset — the caller reads it and takes its
 * fault reaction (quick stop); frames go on being classified meanwhile.
 *
 * Cost: wt_e2e_protect/check/frame_crc are O(len) with a 256-byte const
 * table, len <= 64: at most 65 table steps, no loops beyond that, no
 * allocation. Everything else is O(1).
 * Errors: WT_E_ARG for a NULL pointer or a config outside its ranges; the
 * classification of a frame is a result, not an error.
 */
#ifndef WT_E2E_H
#define WT_E2E_H

#include <stddef.h>
#include <stdint.h>
#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_E2E_MAX_LEN 64u /* longest CAN FD frame */

/* Raw CRC-8/SAE-J1850 register update over n bytes (no init, no final XOR);
 * p may be NULL only when n == 0. Chaining updates equals one pass. */
uint8_t wt_crc8_j1850_update(uint8_t reg, const uint8_t *p, size_t n);

/* Standard CRC-8/SAE-J1850 of n bytes: update(0xFF, p, n) ^ 0xFF. */
uint8_t wt_crc8_j1850(const uint8_t *p, size_t n);

/* The CRC a frame must carry in byte 0: over the data ID (low, high) and
 * data[1..len-1]. len 0 or 1: over the data ID only. */
uint8_t wt_e2e_frame_crc(uint16_t data_id, const uint8_t *data, size_t len);

typedef struct {
    uint16_t data_id;   /* mixed into the CRC; weldtrack: the CAN ID */
    uint8_t length;     /* exact frame length, bytes: 2..8, 12, 16, 20, 24, 32, 48, 64 */
    uint8_t max_delta;  /* largest accepted counter step, 1..15 (1: no loss tolerated) */
    uint8_t trip_after; /* K: bad results in a row that trip the watchdog, >= 1 */
} wt_e2e_cfg;

typedef enum {
    WT_E2E_OK = 0,         /* in sequence: use */
    WT_E2E_INITIAL,        /* first valid frame since init/reset: use */
    WT_E2E_REPEATED,       /* same counter as the last accepted frame: drop */
    WT_E2E_WRONG_SEQUENCE, /* counter jumped by more than max_delta: drop, resync */
    WT_E2E_WRONG_CRC,      /* CRC mismatch: drop */
    WT_E2E_WRONG_LENGTH,   /* length differs from the configured one: drop */
    WT_E2E_NO_DATA,        /* (wt_e2e_rx_missed) an expected frame did not come */
    WT_E2E_RESULT_COUNT
} wt_e2e_result;

/* Sender state: the counter the next frame carries. */
typedef struct {
    uint8_t counter; /* 0..15 */
} wt_e2e_tx;

/* Receiver state, one per received frame type. Zero-initialised (or
 * wt_e2e_rx_init) = waiting for the first frame. */
typedef struct {
    uint8_t synced;       /* 1 once a valid frame gave the counter */
    uint8_t last_counter; /* counter of the last accepted (or resync) frame */
    uint8_t bad_in_row;   /* consecutive bad results, saturates at 255 */
    uint8_t tripped;      /* latched: bad_in_row reached trip_after */
    wt_e2e_result last;   /* the latest classification */
    uint32_t lost;        /* frames skipped inside the window (sum of delta - 1), saturating */
    uint32_t count[WT_E2E_RESULT_COUNT]; /* results seen, per kind, saturating */
} wt_e2e_rx;

/* WT_OK if every field is within its range, else WT_E_ARG. */
wt_status wt_e2e_cfg_check(const wt_e2e_cfg *c);

/* Counter 0 / state "waiting for the first frame", statistics zeroed. */
wt_status wt_e2e_tx_init(wt_e2e_tx *tx);
wt_status wt_e2e_rx_init(wt_e2e_rx *rx);

/* Write the counter into data[1] bits 0..3 (bits 4..7 kept) and the CRC into
 * data[0], then advance the counter. The rest of data is the caller's
 * (packed signals). len must equal c->length (else WT_E_ARG, data untouched). */
wt_status wt_e2e_protect(const wt_e2e_cfg *c, wt_e2e_tx *tx, uint8_t *data, size_t len);

/* Classify one received frame (see the table above) and update rx.
 * data may be NULL only when len == 0 (then WRONG_LENGTH). */
wt_status wt_e2e_check(const wt_e2e_cfg *c, wt_e2e_rx *rx, const uint8_t *data, size_t len,
                       wt_e2e_result *result);

/* Count a missing frame (deadline passed without one) as a bad result
 * (NO_DATA) towards the watchdog. The counter state is kept. */
wt_status wt_e2e_rx_missed(const wt_e2e_cfg *c, wt_e2e_rx *rx);

/* Clear the watchdog (tripped, bad_in_row) and wait for a new first frame
 * (the next valid frame is INITIAL). Statistics (count, lost) are kept. */
wt_status wt_e2e_rx_reset(wt_e2e_rx *rx);

/* 1 for OK and INITIAL, else 0. */
static inline int wt_e2e_usable(wt_e2e_result r) { return r == WT_E2E_OK || r == WT_E2E_INITIAL; }

/* "ok", "initial", "repeated", "wrong-sequence", "wrong-crc", "wrong-length",
 * "no-data"; "unknown" otherwise. Static strings. */
const char *wt_e2e_result_str(wt_e2e_result r);

#ifdef __cplusplus
}
#endif
#endif
