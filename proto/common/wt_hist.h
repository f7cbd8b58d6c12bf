/*
 * wt_hist.h — a histogram of durations in µs for exact-enough percentiles
 * without storing samples: 1 µs bins below 4096 µs, 64 µs bins up to
 * ~266 ms, the rest in the last bin; the maximum is kept exactly. Used for
 * the step, cycle and wake-up statistics the two-process runs write.
 *
 * Portable C (no OS, no heap): 32 KiB per histogram (keep it static or in a
 * heap-allocated context, not on a small stack). O(1) per sample, O(bins)
 * per percentile.
 */
#ifndef WT_HIST_H
#define WT_HIST_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define WT_HIST_BINS 8192
typedef struct {
    uint32_t bin[WT_HIST_BINS];
    uint64_t count;
    double max_us;
} wt_hist;

/* Add one duration (NaN and negative values count as 0). */
void wt_hist_add(wt_hist *h, double us);
/* The p-quantile (0 < p <= 1), µs, the upper edge of its bin (at most the
 * maximum); 0 when empty. */
double wt_hist_pct(const wt_hist *h, double p);

#ifdef __cplusplus
}
#endif
#endif
