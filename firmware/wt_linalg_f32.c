/* Single-precision instance of wt_linalg_impl.inc. */
#include "wt_real_f32.h"
#include "wt_linalg_impl.inc"

#include <math.h>

void wt_sincos_f32(float x, float *s, float *c)
{
    if (!(fabsf(x) <= 8192.0f)) { /* rare (and NaN/Inf): the library */
        *s = sinf(x);
        *c = cosf(x);
        return;
    }
    /* k = nearest integer to x/(π/2); r = x − k·π/2 in three parts (the
     * first two exact for |k| < 2^13), |r| <= π/4 */
    const float fk = x * 0.63661977236758134f;
    const int k = (int)(fk + (fk >= 0.0f ? 0.5f : -0.5f));
    const float kf = (float)k;
    const float r = ((x - kf * 1.5703125f) - kf * 4.837512969970703125e-4f) - kf * 7.54978995489188216e-8f;
    const float z = r * r;
    const float sr = r + r * z * ((-1.9515295891e-4f * z + 8.3321608736e-3f) * z - 1.6666654611e-1f);
    const float cr = 1.0f - 0.5f * z + z * z * ((2.443315711809948e-5f * z - 1.388731625493765e-3f) * z + 4.166664568298827e-2f);
    switch ((unsigned)k & 3u) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}
