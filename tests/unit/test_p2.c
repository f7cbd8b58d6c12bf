/* P² quantile estimate against the exact quantile of the same samples. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "wt_p2.h"
#include "wt_test.h"

static int cmpf(const void *a, const void *b)
{
    const float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y;
}

static float exact(float *v, int n, float p)
{
    qsort(v, (size_t)n, sizeof *v, cmpf);
    int r = (int)ceil(p * n);
    return v[r < 1 ? 0 : r - 1];
}

/* Cycle-time-like data: a base cost plus exponential tails (seed 11). The
 * estimate must lie within 5 % of the exact p99 and p50 (P² on 20 000
 * samples of a smooth distribution is typically within 1–2 %). */
static void test_against_exact(void **state)
{
    (void)state;
    enum { N = 20000 };
    static float v[N];
    const float ps[] = { 0.5f, 0.9f, 0.99f };
    for (size_t k = 0; k < sizeof ps / sizeof ps[0]; ++k) {
        wt_rng g;
        wt_rng_seed(&g, 11);
        wt_p2 s;
        wt_p2_init(&s, ps[k]);
        for (int i = 0; i < N; ++i) {
            v[i] = (float)(50.0 + 10.0 * -log(1.0 - wt_rng_uniform(&g, 0, 1)));
            wt_p2_add(&s, v[i]);
        }
        const float want = exact(v, N, ps[k]), got = wt_p2_get(&s);
        if (fabsf(got - want) > 0.05f * want) fail_msg("p%.2f: P2 %g vs exact %g", ps[k], got, want);
    }
}

static void test_small_and_bad(void **state)
{
    (void)state;
    wt_p2 s;
    wt_p2_init(&s, 0.99f);
    assert_true(wt_p2_get(&s) == 0.0f);
    wt_p2_add(&s, 3.0f);
    wt_p2_add(&s, NAN);
    wt_p2_add(&s, 1.0f);
    wt_p2_add(&s, INFINITY);
    assert_int_equal(s.count, 2);
    assert_int_equal(s.rejected, 2);
    assert_true(wt_p2_get(&s) == 3.0f); /* nearest rank of {1, 3} at 0.99 */
    /* a constant stream estimates the constant */
    for (int i = 0; i < 1000; ++i) wt_p2_add(&s, 7.0f);
    assert_true(fabsf(wt_p2_get(&s) - 7.0f) < 1e-6f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_exact),
        cmocka_unit_test(test_small_and_bad),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
