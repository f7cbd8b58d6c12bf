/* wt_hist.c — duration histogram (wt_hist.h). */
#include "wt_hist.h"

void wt_hist_add(wt_hist *h, double us)
{
    if (!(us >= 0)) us = 0; /* NaN and negatives: 0 */
    long b;
    if (us < 4096.0) b = (long)us;
    else b = 4096 + (long)((us - 4096.0) / 64.0);
    if (b >= WT_HIST_BINS) b = WT_HIST_BINS - 1;
    ++h->bin[b];
    ++h->count;
    if (us > h->max_us) h->max_us = us;
}

double wt_hist_pct(const wt_hist *h, double p)
{
    if (!h->count) return 0;
    uint64_t want = (uint64_t)(p * (double)h->count + 0.999999);
    if (want < 1) want = 1;
    uint64_t acc = 0;
    for (long b = 0; b < WT_HIST_BINS; ++b) {
        acc += h->bin[b];
        if (acc >= want) {
            const double edge = b < 4096 ? (double)(b + 1) : 4096.0 + 64.0 * (double)(b - 4095);
            return edge < h->max_us ? edge : h->max_us;
        }
    }
    return h->max_us;
}
