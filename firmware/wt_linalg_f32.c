/* Single-precision instance of wt_linalg_impl.inc. */
#include "wt_real_f32.h"
#include "wt_linalg_impl.inc"

#include <math.h>

void wt_sincos_f32(float x, float *s, float *c) { wt_sincos_f32_inline(x, s, c); }
