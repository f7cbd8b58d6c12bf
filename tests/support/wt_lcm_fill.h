/*
 * wt_lcm_fill.h — random weldtrack LCM messages for tests (host only).
 *
 * wt_lcm_fill_random fills the plain struct of a kind (proto/lcm/wt_lcm_msg.h)
 * with values drawn from the seeded PRNG: every field set, n_joints in 1..6,
 * unused joint entries 0 (as they travel), text of random length from the
 * printable ASCII range including spaces and '=' (the `KIND key=value`
 * syntax), doubles over many magnitudes with both signs, counters up to 2^62.
 * The struct is zeroed first, padding included, so two messages compare with
 * memcmp.
 */
#ifndef WT_LCM_FILL_H
#define WT_LCM_FILL_H

#include "wt_test.h"
#include "lcm/wt_lcm_msg.h"

void wt_lcm_fill_random(wt_rng *g, wt_lcm_kind kind, void *msg);

#endif
