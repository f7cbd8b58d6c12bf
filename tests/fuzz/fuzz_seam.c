/* libFuzzer target: the seam-spec parser (host/seamspec.h) and, for what it
 * accepts, the seam's initialisation and evaluation (firmware/wt_seam.h):
 * either a status, or finite points along the seam. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "seamspec.h"

#define CAP 2048u /* table nodes: bounds the tracing time per input */

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n > 4096) return 0;
    char *t = fuzz_text(data, n);
    if (strstr(t, "file")) { /* a points seam reads (and converts) files: not from a fuzzer */
        free(t);
        return 0;
    }
    static wt_seamspec sp;
    static wt_seam_node_f64 table[CAP];
    static wt_seam_f64 sm;
    char err[600];
    if (wt_seamspec_parse(t, NULL, &sp, err, sizeof err) == 0 &&
        wt_seamspec_init_f64(&sp, &sm, table, CAP, err, sizeof err) == 0) {
        const double L = wt_seam_length_f64(&sm);
        FUZZ_ASSERT(isfinite(L) && L >= 0);
        for (int k = 0; k <= 8; ++k) {
            wt_seam_point_f64 p;
            if (wt_seam_eval_f64(&sm, L * k / 8.0, &p) != WT_OK) continue;
            for (int i = 0; i < 3; ++i) FUZZ_ASSERT(isfinite(p.p_m[i]));
        }
    }
    free(t);
    return 0;
}
