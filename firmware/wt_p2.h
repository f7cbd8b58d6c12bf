/*
 * wt_p2.h — streaming quantile estimate (the P² algorithm, Jain & Chlamtac,
 * CACM 28(10), 1985) for the control cycle's p99 execution time.
 *
 * Five markers, O(1) time and 5 floats of state per sample, no allocation,
 * no sorting. Exact for the first five samples (it keeps them sorted); after
 * that a piecewise-parabolic estimate whose error for smooth distributions is
 * a few percent of the spread (tests/unit/test_p2.c measures it against the
 * exact quantile).
 *
 * Units are the caller's (the controller feeds µs). Non-finite samples are
 * ignored and counted in `rejected`.
 */
#ifndef WT_P2_H
#define WT_P2_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    float p;          /* the quantile, 0 < p < 1 */
    float q[5];       /* marker heights */
    float n[5];       /* marker positions (1-based) */
    float np[5];      /* desired positions */
    float dn[5];      /* desired position increments */
    uint32_t count;   /* samples accepted */
    uint32_t rejected;/* non-finite samples ignored */
} wt_p2;

/* p outside (0, 1) is clamped to [0.01, 0.99]. */
void wt_p2_init(wt_p2 *s, float p);
void wt_p2_add(wt_p2 *s, float x);
/* Current estimate; 0 before the first sample; for fewer than five samples,
 * the nearest-rank quantile of those seen. */
float wt_p2_get(const wt_p2 *s);

#ifdef __cplusplus
}
#endif
#endif
