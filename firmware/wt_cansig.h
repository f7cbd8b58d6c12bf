/*
 * wt_cansig.h — a CAN signal's physical value <-> its raw integer, saturating.
 *
 * A DBC signal is an integer `raw` in the frame; its physical value is
 *
 *     phys = raw · factor + offset        (units in the DBC, SI here)
 *
 * The generated codec (cantools, $(BUILD)/gen/wt_can.[ch]) packs raw values
 * only; the descriptors of every signal (factor, offset and the DBC's
 * [min|max] as a raw range) are generated from can/weldtrack.dbc into
 * $(BUILD)/gen/wt_can_db.[ch] (can/gen_can_db.py), so no scale factor is
 * written by hand. These two functions are the only place float meets raw.
 *
 * Encoding rounds to nearest (ties away from zero) and SATURATES: a value
 * outside the signal's range is sent as the range's end, never wrapped into
 * the opposite sign (a wrapped voltage command would reverse a motor).
 * Raw ranges must lie within ±2^24 so every raw value is exact in float
 * (the generator checks this for the DBC).
 *
 * Cost: O(1), a handful of float operations, no libm calls.
 */
#ifndef WT_CANSIG_H
#define WT_CANSIG_H

#include <stdint.h>
#include "wt_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float factor;    /* physical units per raw step, finite, > 0 */
    float offset;    /* physical value of raw 0, finite */
    int32_t raw_min; /* the DBC's minimum, as raw; |raw| <= 2^24 */
    int32_t raw_max; /* the DBC's maximum, as raw; raw_min <= raw_max */
} wt_cansig;

/* WT_OK if the descriptor is within the ranges above, else WT_E_ARG. */
wt_status wt_cansig_check(const wt_cansig *s);

/* raw = round((phys - offset) / factor), clamped to [raw_min, raw_max].
 * WT_OK: in range. WT_E_RANGE: clamped (*raw is the range end).
 * WT_E_NONFINITE: phys is NaN/Inf; *raw is the raw value nearest physical 0
 * (the safe command), clamped. WT_E_ARG: bad descriptor or NULL (*raw untouched). */
wt_status wt_cansig_encode_f32(const wt_cansig *s, float phys, int32_t *raw);

/* phys = raw · factor + offset. WT_E_RANGE if raw is outside [raw_min,
 * raw_max] (the sender broke the DBC's range; *phys is still computed).
 * WT_E_ARG: bad descriptor or NULL. */
wt_status wt_cansig_decode_f32(const wt_cansig *s, int32_t raw, float *phys);

#ifdef __cplusplus
}
#endif
#endif
