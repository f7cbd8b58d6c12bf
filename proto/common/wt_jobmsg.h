/*
 * wt_jobmsg.h — the job message: everything START needs, encoded once for
 * every transport (LCM: one ctrl_cmd_t; CAN: a segmented transfer,
 * proto/can/wt_canjob.h; a file: the same bytes).
 *
 * What it carries is the firmware's job (firmware/wt_ctl.h, wt_job) field for
 * field — travel limits, overlap, torch angles, weave, force-mode parameters,
 * the start solution — plus the seam: its spec text (a `--seam` or the words
 * of a seam file) and the placement the sender resolved (world <- workpiece),
 * so the receiver's robot file need not agree on work_origin. The receiver
 * parses the seam text (host/job.h); everything else is numbers, checked
 * against the ranges below, never parsed.
 *
 * ------------------------------------------------------------ wire format
 * Little-endian, no padding, floats IEEE 754 (f32 / f64):
 *
 *     0   u8[2]  magic "WJ"
 *     2   u8     version (WT_JOBMSG_VERSION)
 *     3   u8     0
 *     4   u32    total length L in bytes (header, sections and CRC)
 *     8   sections, each:  u8 id | u8 flags | u16 length n | n bytes
 *     L-4 u32    CRC-32 (IEEE 802.3: reflected 0x04C11DB7, init and final
 *                XOR 0xFFFFFFFF; "123456789" -> 0xCBF43926) of bytes 0..L-5
 *
 * Section flags bit 0, REQUIRED: a receiver that does not know the id must
 * refuse the job; without it an unknown section is skipped (an optional
 * addition an older controller may ignore). Each id appears at most once.
 *
 *   id  section     content                                                 required
 *   1   SEAM_SPEC   the spec text, UTF-8, not NUL-terminated, 1..65535 bytes  yes
 *   2   PLACE       12 f64: world <- workpiece, rows 0..2 of the 4x4          no (absent: the
 *                   spec's own placement, else the receiving robot's work_origin)
 *   3   TRAVEL      f32 v_m_s, a_m_s2, j_m_s3, overlap_m                      yes
 *   4   TORCH       f32 work_rad, travel_rad; u8 bisect                       yes
 *   5   WEAVE       u8 shape; f32 amplitude_m, freq_hz, length_m, height_m,   yes
 *                   bias_m, dwell_left, dwell_centre, dwell_right, round, ramp_m
 *   6   FORCE       u8 force_mode; f32 N_pr, v_pr, lambda, gamma, N_max,      when force_mode
 *                   qd_band, delay_periods, band_ref; i8 dir; u8 model_ee,
 *                   coulomb_ref; f32 standoff_m, clearance_m
 *   7   Q_START     u8 has_q_start; f32 q_start[6]                            no
 *   8   POINTS      the fitted table of a `points` seam (firmware/wt_spline.h):  with a points seam
 *                   u32 nspans (1..WT_JOBMSG_POINTS_MAX_SPANS), u32 nseg
 *                   (1..WT_SEAM_MAX_SEG), u8 outward, u8 planar, f32 normal[3],
 *                   f32 plane_n[3], u32 seg_span0[nseg] (0, increasing, < nspans),
 *                   then nspans spans of WT_JOBMSG_SPAN_BYTES: f32 c[6][3],
 *                   ang[6][2], s0_m, len_m (the span's own layout, in order);
 *                   every number finite (the seam's init checks the rest:
 *                   contiguity, lengths). Needs PLACE.
 *   9   SPIN        the torch's spin profile (firmware/wt_torch_spin.h):       when the torch
 *                   u32 n (0 or 4..WT_SPIN_MAX_CTRL), f32 spin_rad (|.| <= 4π), turns (spin=free
 *                   f32 ds_m (> 0 when n > 0), then n f32 control points (rad), or spin=DEG)
 *                   every number finite. Absent: no spin (tool x along the
 *                   travel, spin=fixed).
 *  10   SEAMTRACK   u8 enabled, seek; f32 mount[12] (TCP <- sensor, rows     when seam tracking
 *                   0..2); f32 lookahead_m, latency_s, rate_hz, bin_m,
 *                   window_m, max_corr_m, max_dev_m, max_rate_m_s,
 *                   lost_after_m, watchdog_s, min_quality, seek_speed_m_s
 *                   (firmware/wt_corr.h's wt_corr_cfg)
 *   11  SCALE       the time law's slowed stretches (wt_travel.h,              when n > 0
 *                   host/plan.h): u8 n (0..WT_TRAVEL_MAX_WIN); then for each
 *                   of the WT_TRAVEL_MAX_WIN windows f32 t0_s, ramp_s, hold_s,
 *                   rate (the firmware checks the n used at START)
 * A section with fields (3..7, 11) is decoded by its row table in wt_jobmsg.c:
 * one row per field {type, offset in wt_job, min, max}; the decoder checks
 * every value (finite, within [min, max]) and refuses the job naming the
 * section and the field.
 *
 * ------------------------------------------------------------ growing it
 * The sections other issues add (laser sensor settings, welding process,
 * spin profile, speed scaling) are one section each, and adding a field is
 * one row:
 *   - a field of an existing wt_job struct: append a row to its section's
 *     table (at the end: old receivers read the fields they know and skip
 *     the rest of the section, so a longer section stays compatible);
 *   - a new wt_job member: a new id in the enum below, a row table for it in
 *     wt_jobmsg.c and one line in the section list there (its flags: REQUIRED
 *     if a controller that ignored it would weld wrongly);
 *   - variable data (a sampled seam's points): a section codec of its own,
 *     the pattern of SEAM_SPEC.
 * Bump WT_JOBMSG_VERSION only when an existing field changes meaning.
 *
 * Portable C: no heap, no stdio, no OS; encode and decode are O(length) with
 * no loop beyond the sections and their rows. Errors: negative errno —
 * -EINVAL (argument), -ENOSPC (encode: buffer too small), -EBADMSG (decode:
 * malformed: length, magic, version, a section outside the message, a
 * duplicate or an unknown required section, a missing required one),
 * -EILSEQ (decode: CRC mismatch: corrupted), -ERANGE (decode: a value out of
 * range or not finite). wt_jobmsg_err says which.
 */
#ifndef WT_JOBMSG_H
#define WT_JOBMSG_H

#include <stddef.h>
#include <stdint.h>

#include "wt_ctl.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_JOBMSG_VERSION 1
#define WT_JOBMSG_SEAM_MAX 65535   /* bytes of seam spec text (a seam file: at most 64 KiB) */
#define WT_JOBMSG_SPAN_BYTES 128   /* one spline span on the wire: 32 f32 */
#define WT_JOBMSG_POINTS_MAX_SPANS 500 /* a POINTS section within 64 KiB (a 0.63 m helix fits in 32) */
#define WT_JOBMSG_SPIN_HEAD 12   /* SPIN: u32 n, f32 spin_rad, f32 ds_m */
/* the longest message: SEAM_SPEC, POINTS, SPIN, the rest */
#define WT_JOBMSG_MAX (2 * 65535 + WT_JOBMSG_SPIN_HEAD + 4 * WT_SPIN_MAX_CTRL + 1024)

typedef enum {
    WT_JOBSEC_SEAM_SPEC = 1,
    WT_JOBSEC_PLACE = 2,
    WT_JOBSEC_TRAVEL = 3,
    WT_JOBSEC_TORCH = 4,
    WT_JOBSEC_WEAVE = 5,
    WT_JOBSEC_FORCE = 6,
    WT_JOBSEC_Q_START = 7,
    WT_JOBSEC_POINTS = 8,
    WT_JOBSEC_SPIN = 9,
    WT_JOBSEC_SEAMTRACK = 10,
    WT_JOBSEC_SCALE = 11
} wt_jobsec;

#define WT_JOBSEC_REQUIRED 0x01u

/* A `points` seam's fitted table (POINTS). Encode reads the spans from
 * `spans`; decode leaves it NULL and points `wire` at the spans as sent
 * (into the message): wt_jobmsg_points_span() reads one out. */
typedef struct {
    uint32_t nspans, nseg;
    uint32_t seg_span0[WT_SEAM_MAX_SEG];
    uint8_t outward, planar;
    float normal[3], plane_n[3];
    const wt_spline_span_f32 *spans; /* encode: nspans spans */
    const uint8_t *wire;             /* decode: nspans x WT_JOBMSG_SPAN_BYTES */
} wt_jobmsg_points;

/* A job as the message carries it. The seam text is not copied: after
 * decode it points into the message buffer (seam_len bytes, no NUL). */
typedef struct {
    const char *seam_text;
    size_t seam_len;
    double place[16];     /* world <- workpiece, row-major (row 3 = 0 0 0 1) ... */
    uint8_t has_place;    /* ... when 1 (the PLACE section); 0: the receiver places the seam */
    uint8_t has_points;   /* 1: the seam is `points` (the text names it) */
    wt_jobmsg_points points;
    const uint8_t *spin_wire; /* decode: job.spin.n control points as sent (into the message);
                                 job.spin.ctrl_rad is NULL: wt_jobmsg_spin_ctrl() copies them out */
    wt_job job;           /* every field but .seam (decode sets it NULL) and job.spin.ctrl_rad;
                             encode reads job.spin.ctrl_rad[0..n-1] */
} wt_jobmsg;

/* Why decode refused: the section and field (NULL when not about one). */
typedef struct {
    const char *what;     /* "CRC mismatch", "value out of range", ... (static) */
    const char *section;  /* "TRAVEL", ... */
    const char *field;    /* "v_m_s", ... */
    double value;         /* the offending value (out of range) */
} wt_jobmsg_err;

/* Encode m into buf (cap bytes). The number of bytes written (> 0), or
 * -EINVAL (NULL, an empty or too long seam text, a points table out of its
 * bounds), -ENOSPC. */
int wt_jobmsg_encode(const wt_jobmsg *m, uint8_t *buf, size_t cap);

/* Decode and check len bytes. 0 with *m filled, or the error above with *e
 * (may be NULL) saying why; *m is then unspecified. */
int wt_jobmsg_decode(const uint8_t *buf, size_t len, wt_jobmsg *m, wt_jobmsg_err *e);

/* The declared total length of a message whose first 8 bytes are in buf
 * (a receiver of segments learns how much is coming), or 0 if those bytes
 * are not a job message header. */
uint32_t wt_jobmsg_peek_length(const uint8_t *buf, size_t len);

/* Span i (< m->points.nspans) of a decoded POINTS section. O(1). */
void wt_jobmsg_points_span(const wt_jobmsg *m, uint32_t i, wt_spline_span_f32 *out);

/* The spin profile's m->job.spin.n control points of a decoded SPIN section
 * into out[] (the receiver's table; then point job.spin.ctrl_rad at it). O(n). */
void wt_jobmsg_spin_ctrl(const wt_jobmsg *m, float out[]);

/* CRC-32 (IEEE 802.3) of n bytes, chainable: crc = wt_crc32(crc, p, n),
 * starting from 0. */
uint32_t wt_crc32(uint32_t crc, const uint8_t *p, size_t n);

/* "SEAM_SPEC", "TRAVEL", ...; "?" for an unknown id. */
const char *wt_jobsec_name(int id);

#ifdef __cplusplus
}
#endif
#endif
