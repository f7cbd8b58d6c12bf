/*
 * wt_test.h — helpers shared by the unit tests (host only).
 *
 *  - a seeded, portable PRNG (splitmix64) so random tests are reproducible:
 *    every test that draws numbers states its seed;
 *  - an independent double-precision DH chain (wt_ref_fk), written from the
 *    textbook formula without the firmware's code, for cross-checks;
 *  - loading presets with a hard failure.
 *
 * Include after <stdarg.h>, <stddef.h>, <setjmp.h> and <cmocka.h>.
 */
#ifndef WT_TEST_H
#define WT_TEST_H

#include <stdint.h>
#include "robotfile.h"

typedef struct { uint64_t s; } wt_rng;

void wt_rng_seed(wt_rng *g, uint64_t seed);
uint64_t wt_rng_u64(wt_rng *g);
/* uniform in [lo, hi) */
double wt_rng_uniform(wt_rng *g, double lo, double hi);

/* Load a preset or fail the current test. */
void wt_test_preset(const char *name, wt_robot_desc *d);

/* "rtt-tilt": rtt with its column axis horizontal (gravity along −x of the
 * base) and the column's COM 0.1 m off the axis, so that link 1's weight has
 * a moment about joint 1 (the simulator's cylindrical base, sim/sim.h). */
void wt_test_tilted_rtt(wt_robot_desc *d);

/* Independent reference: world <- TCP in double, 4×4 row-major. */
void wt_ref_fk(const wt_robot *r, const double q[], double T[16]);

/* max |a_i - b_i| */
double wt_max_abs_diff(const double *a, const double *b, int n);

#endif
