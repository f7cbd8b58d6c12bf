/*
 * wt_e2e.h — end-to-end protection of CAN frames: a CRC-8 over a 16-bit data
 * ID of the frame type, an 8-bit sequence number and the payload, checked by
 * the receiver before it uses a frame.
 *
 * Every frame of the weldtrack protocol (can/weldtrack.dbc, docs/can.md)
 * has the same two-byte E2E header (the layout of AUTOSAR E2E profile 1):
 *
 *     byte 0        CRC-8 (below)
 *     byte 1 0..3   sequence number bits 0..3 (the alive counter on the wire)
 *     byte 1 4..7   free for the frame's own signals
 *
 * SEQUENCE NUMBER: 8 bits per sender and frame type, +1 (mod 256) per
 * transmission (wt_e2e_tx.counter). Bits 0..3 are sent; bits 4..7 are NOT
 * sent but go into the CRC. A receiver in step knows them from the frames
 * before, so a frame that comes back 16..240 transmissions later (a replay,
 * a stale buffer) fails its CRC although its 4-bit counter looks in window.
 *
 * CRC: CRC-8/SAE-J1850 — polynomial 0x1D (x^8+x^4+x^3+x^2+1, primitive),
 * initial value 0xFF, no reflection, final XOR 0xFF; check value of
 * "123456789" is 0x4B. One pass over
 *
 *     data_id & 0xFF, data_id >> 8, seq >> 4, data[1], data[2], …, data[len-1]
 *
 * DATA ID: 16 bits per frame type, from the DBC (attribute WtE2EDataId), not
 * sent. can/gen_can_db.py refuses a DBC in which two frame types of one
 * length could be mistaken for each other: for every such pair the data IDs'
 * CRC contributions differ by a value no pair of sequence numbers can make
 * up, so a frame of type A checked as type B fails its CRC for EVERY payload,
 * sequence number and receiver state (tests/unit/test_e2e_db.c checks it for
 * every pair of DBC frames). Hamming distance: a primitive CRC-8 detects
 * every 1- and 2-bit error within 255 bits; the CRC input from the
 * sequence byte on is 8·(len+1) bits, so len <= 24 (the longest legal
 * length below 31) keeps it — and with the window max_delta <= 8 a 1- or
 * 2-bit error that also changes the counter is detected too (checked
 * exhaustively per DBC frame in the test). Not bit-compatible with an
 * AUTOSAR P1 stack (P1 chains Crc_CalculateCRC8 with IsFirstCall FALSE, so
 * its register starts at 0x00 without the final XOR, and counts 0..14).
 *
 * Receiver (wt_e2e_check), per frame type. rx.synced: 0 searching (after
 * init, a watchdog trip or WT_E2E_RESYNC_AFTER bad results in a row),
 * 1 a reference learned from one frame, not yet confirmed, 2 confirmed.
 * With a reference, delta = (received bits 0..3 − reference) mod 16 names the
 * expected sequence reference + delta, and the CRC is checked with its bits
 * 4..7. Results, in this order:
 *     WRONG_LENGTH    len != cfg.length                             state unchanged
 *     WRONG_CRC       the CRC does not match the expected sequence  state unchanged
 *                     (synced 2: corrupt, another frame type, a replay); or,
 *                     searching or unconfirmed, no sequence makes it match
 *     INITIAL         searching (or unconfirmed and the expected sequence fails):
 *                     exactly one of the 16 sequences with these bits 0..3
 *                     matches — learned (synced 1), NOT used
 *     REPEATED        delta = 0: the last frame again                state unchanged
 *     OK              1 <= delta <= max_delta (delta − 1 lost, counted): USE;
 *                     reference updated, synced 2
 *     WRONG_SEQUENCE  delta > max_delta: frames were lost — learned
 *                     as the new reference (synced 1), not used
 * Resynchronisation after a loss: a loss of up to max_delta − 1 frames is OK
 * (counted in `lost`); of max_delta .. 14 frames costs one more (the
 * WRONG_SEQUENCE frame); of 15 or more, every frame is WRONG_CRC until the
 * reference is dropped (watchdog trip or WT_E2E_RESYNC_AFTER bad results in a
 * row), then INITIAL, then OK: two frames after the drop. A replay 1..240
 * frames old never moves the reference (WRONG_CRC), so it neither gets used
 * nor costs the genuine next frame. Residual: a frame exactly 256·m − j
 * transmissions old has the expected bits 4..7 again — a 4-bit-sent,
 * 8-bit-checked sequence has period 256 (0.256 s at 1 kHz) — so it is used
 * if j <= max_delta, and re-teaches the reference if j <= 15; the
 * deadline watchdog (the "timeout": wt_e2e_rx_missed for every overdue
 * frame, trip after K) bounds how long a receiver goes without a genuine
 * frame; docs/can.md has the measured rates.
 *
 * USE A FRAME ONLY IF wt_e2e_usable(result) (OK only).
 *
 * Watchdog: every result that is not usable (REPEATED, WRONG_SEQUENCE,
 * WRONG_CRC, WRONG_LENGTH, NO_DATA) counts as bad; OK resets the run; INITIAL
 * (a valid frame that only taught the sequence) does neither — so a start
 * after a few missed deadlines is not a trip, and a stream that never gets
 * in step still never gives a usable frame. cfg.trip_after (K) bad results
 * in a row set rx.tripped, which stays set (latched) until wt_e2e_rx_reset —
 * the caller reads it and takes its fault reaction (quick stop); the step
 * that trips it also drops the reference (unless that frame just gave one:
 * WRONG_SEQUENCE), so frames go on being classified and the receiver
 * resynchronises meanwhile.
 *
 * Cost: wt_e2e_protect and a check with a reference are one CRC pass,
 * len + 2 table steps (len <= 24); a search (INITIAL) is at most 16 passes,
 * 16·(len + 2) <= 416 steps. 256-byte const table, no allocation, O(1)
 * otherwise.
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

#define WT_E2E_MAX_LEN 24u       /* longest protected frame (CAN FD lengths 12, 16, 20, 24) */
#define WT_E2E_MAX_DELTA 8u      /* largest window that keeps every 2-bit error detected */
#define WT_E2E_RESYNC_AFTER 16u  /* bad results in a row after which the reference is dropped */

/* Raw CRC-8/SAE-J1850 register update over n bytes (no init, no final XOR);
 * p may be NULL only when n == 0. Chaining updates equals one pass. */
uint8_t wt_crc8_j1850_update(uint8_t reg, const uint8_t *p, size_t n);

/* Standard CRC-8/SAE-J1850 of n bytes: update(0xFF, p, n) ^ 0xFF. */
uint8_t wt_crc8_j1850(const uint8_t *p, size_t n);

/* The CRC a frame with sequence number seq must carry in byte 0: over the
 * data ID (low, high), seq >> 4 and data[1..len-1] (data[1] as given: its
 * bits 0..3 are expected to hold seq & 15). len 0 or 1: no data bytes. */
uint8_t wt_e2e_frame_crc(uint16_t data_id, uint8_t seq, const uint8_t *data, size_t len);

typedef struct {
    uint16_t data_id;   /* mixed into the CRC; weldtrack: the DBC's WtE2EDataId */
    uint8_t length;     /* exact frame length, bytes: 2..8, 12, 16, 20, 24 */
    uint8_t max_delta;  /* largest accepted sequence step, 1..8 (1: no loss tolerated) */
    uint8_t trip_after; /* K: bad results in a row that trip the watchdog, >= 1 */
} wt_e2e_cfg;

typedef enum {
    WT_E2E_OK = 0,         /* in sequence: use */
    WT_E2E_INITIAL,        /* sequence learned from this frame (searching): drop */
    WT_E2E_REPEATED,       /* same sequence as the last accepted frame: drop */
    WT_E2E_WRONG_SEQUENCE, /* sequence jumped by more than max_delta: drop, resync */
    WT_E2E_WRONG_CRC,      /* CRC mismatch: drop */
    WT_E2E_WRONG_LENGTH,   /* length differs from the configured one: drop */
    WT_E2E_NO_DATA,        /* (wt_e2e_rx_missed) an expected frame did not come */
    WT_E2E_RESULT_COUNT
} wt_e2e_result;

/* Sender state: the sequence number the next frame carries. */
typedef struct {
    uint8_t counter; /* 8-bit sequence number, 0..255; bits 0..3 go on the wire */
} wt_e2e_tx;

/* Receiver state, one per received frame type. Zero-initialised (or
 * wt_e2e_rx_init) = searching. */
typedef struct {
    uint8_t synced;       /* 0 searching, 1 reference learned (unconfirmed), 2 confirmed */
    uint8_t last_counter; /* the reference: sequence number of the last accepted or learned frame */
    uint8_t bad_in_row;   /* consecutive bad results, saturates at 255 */
    uint8_t tripped;      /* latched: bad_in_row reached trip_after */
    wt_e2e_result last;   /* the latest classification */
    uint32_t lost;        /* frames skipped inside the window (sum of delta - 1 of OK), saturating */
    uint32_t count[WT_E2E_RESULT_COUNT]; /* results seen, per kind, saturating */
} wt_e2e_rx;

/* WT_OK if every field is within its range, else WT_E_ARG. */
wt_status wt_e2e_cfg_check(const wt_e2e_cfg *c);

/* Sequence 0 / state "searching", statistics zeroed. */
wt_status wt_e2e_tx_init(wt_e2e_tx *tx);
wt_status wt_e2e_rx_init(wt_e2e_rx *rx);

/* Write the sequence's bits 0..3 into data[1] bits 0..3 (bits 4..7 kept) and
 * the CRC into data[0], then advance the sequence. The rest of data is the
 * caller's (packed signals). len must equal c->length (else WT_E_ARG, data
 * untouched). */
wt_status wt_e2e_protect(const wt_e2e_cfg *c, wt_e2e_tx *tx, uint8_t *data, size_t len);

/* Classify one received frame (see the table above) and update rx.
 * data may be NULL only when len == 0 (then WRONG_LENGTH). */
wt_status wt_e2e_check(const wt_e2e_cfg *c, wt_e2e_rx *rx, const uint8_t *data, size_t len,
                       wt_e2e_result *result);

/* Count a missing frame (deadline passed without one) as a bad result
 * (NO_DATA) towards the watchdog. */
wt_status wt_e2e_rx_missed(const wt_e2e_cfg *c, wt_e2e_rx *rx);

/* Clear the watchdog (tripped, bad_in_row). The reference is kept (the trip
 * already dropped the one it had then; a receiver resynchronised since is
 * in step), as are the statistics (count, lost); wt_e2e_rx_init starts
 * over. */
wt_status wt_e2e_rx_reset(wt_e2e_rx *rx);

/* 1 for OK, else 0. */
static inline int wt_e2e_usable(wt_e2e_result r) { return r == WT_E2E_OK; }

/* "ok", "initial", "repeated", "wrong-sequence", "wrong-crc", "wrong-length",
 * "no-data"; "unknown" otherwise. Static strings. */
const char *wt_e2e_result_str(wt_e2e_result r);

#ifdef __cplusplus
}
#endif
#endif
