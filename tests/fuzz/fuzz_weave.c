/* libFuzzer target: the weave-spec parser (host/seamspec.h) against the
 * firmware's range table: whatever the host accepts passes the firmware's
 * single-precision check (the property test_seam_weave checks on random
 * specs, here on arbitrary bytes) and evaluates to finite offsets. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "fuzz.h"
#include "seamspec.h"
#include "wt_weave.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n < 1 || n > 2048) return 0;
    const double speed = data[0] / 255.0 * 0.05; /* the travel speed for the default ramp */
    char *t = fuzz_text(data + 1, n - 1);
    wt_weave_cfg_f64 w;
    wt_weave_cfg_f32 w32;
    char err[600];
    if (wt_weavespec_parse(t, speed, &w, &w32, err, sizeof err) == 0) {
        FUZZ_ASSERT(wt_weave_check_f32(&w32) == WT_OK);
        FUZZ_ASSERT(wt_weave_check_f64(&w) == WT_OK);
        for (int k = 0; k < 6; ++k) {
            wt_weave_offset_f32 o;
            const float tt = 0.37f * (float)k;
            FUZZ_ASSERT(wt_weave_eval_f32(&w32, tt, tt * 0.01f, 0.01f, 0.0f, 0.5f, &o) == WT_OK);
            for (int i = 0; i < 3; ++i) FUZZ_ASSERT(isfinite(o.c[i]) && isfinite(o.dc[i]) && isfinite(o.ddc[i]));
        }
    }
    free(t);
    return 0;
}
