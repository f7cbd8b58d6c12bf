#include "wt_cansig.h"

#include <math.h>

#define RAW_LIMIT 16777216 /* 2^24: every integer up to here is exact in float */

wt_status wt_cansig_check(const wt_cansig *s)
{
    if (!s || !isfinite(s->factor) || !(s->factor > 0.0f) || !isfinite(s->offset) ||
        s->raw_min > s->raw_max || s->raw_min < -RAW_LIMIT || s->raw_max > RAW_LIMIT)
        return WT_E_ARG;
    return WT_OK;
}

/* Round q (finite, within (raw_min - 0.5, raw_max + 0.5)) to nearest, ties
 * away from zero. Truncation then the exact fractional part: q + 0.5f would
 * round wrongly once float's spacing reaches 1 (|q| >= 2^23). */
static int32_t round_in_range(float q)
{
    int32_t t = (int32_t)q;
    const float frac = q - (float)t;
    if (frac >= 0.5f) t++;
    else if (frac <= -0.5f) t--;
    return t;
}

static wt_status encode_finite(const wt_cansig *s, float phys, int32_t *raw)
{
    const float q = (phys - s->offset) / s->factor;
    if (!(q < (float)s->raw_max + 0.5f)) { /* also catches q = +Inf after overflow */
        *raw = s->raw_max;
        return WT_E_RANGE;
    }
    if (!(q > (float)s->raw_min - 0.5f)) {
        *raw = s->raw_min;
        return WT_E_RANGE;
    }
    int32_t r = round_in_range(q);
    /* q just below raw_max + 0.5 may round to raw_max + 1 when that sum is inexact */
    if (r > s->raw_max) r = s->raw_max;
    if (r < s->raw_min) r = s->raw_min;
    *raw = r;
    return WT_OK;
}

wt_status wt_cansig_encode_f32(const wt_cansig *s, float phys, int32_t *raw)
{
    if (!raw || wt_cansig_check(s) != WT_OK) return WT_E_ARG;
    if (!isfinite(phys)) {
        (void)encode_finite(s, 0.0f, raw);
        return WT_E_NONFINITE;
    }
    return encode_finite(s, phys, raw);
}

wt_status wt_cansig_decode_f32(const wt_cansig *s, int32_t raw, float *phys)
{
    if (!phys || wt_cansig_check(s) != WT_OK) return WT_E_ARG;
    *phys = (float)raw * s->factor + s->offset;
    return (raw < s->raw_min || raw > s->raw_max) ? WT_E_RANGE : WT_OK;
}
