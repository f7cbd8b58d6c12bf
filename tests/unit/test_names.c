/* The firmware's name tables (wt_status_str, wt_e2e_result_str,
 * wt_weave_shape_str): every value has its own documented name, a value out
 * of range is "unknown" — what logs, JSON and Fault-frame texts print. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include "wt_e2e.h"
#include "wt_status.h"
#include "wt_weave.h"

static void distinct(const char *const *names, int n)
{
    for (int i = 0; i < n; ++i) {
        assert_non_null(names[i]);
        assert_string_not_equal(names[i], "unknown");
        for (int k = 0; k < i; ++k)
            if (!strcmp(names[i], names[k])) fail_msg("values %d and %d share the name '%s'", k, i, names[i]);
    }
}

static void test_status_names(void **state)
{
    (void)state;
    const char *n[WT_STATUS_COUNT];
    for (int i = 0; i < WT_STATUS_COUNT; ++i) n[i] = wt_status_str((wt_status)i);
    distinct(n, WT_STATUS_COUNT);
    assert_string_equal(wt_status_str(WT_OK), "ok");
    assert_string_equal(wt_status_str(WT_E_NONFINITE), "non-finite-input");
    assert_string_equal(wt_status_str(WT_E_RANGE), "out-of-range");
    assert_string_equal(wt_status_str(WT_STATUS_COUNT), "unknown");
    assert_string_equal(wt_status_str((wt_status)-1), "unknown");
}

static void test_e2e_result_names(void **state)
{
    (void)state;
    static const char *const want[WT_E2E_RESULT_COUNT] = { "ok", "initial", "repeated", "wrong-sequence",
                                                           "wrong-crc", "wrong-length", "no-data" };
    const char *n[WT_E2E_RESULT_COUNT];
    for (int i = 0; i < WT_E2E_RESULT_COUNT; ++i) {
        n[i] = wt_e2e_result_str((wt_e2e_result)i);
        assert_string_equal(n[i], want[i]); /* the names the stats files and docs/can.md use */
    }
    distinct(n, WT_E2E_RESULT_COUNT);
    assert_string_equal(wt_e2e_result_str(WT_E2E_RESULT_COUNT), "unknown");
}

static void test_weave_shape_names(void **state)
{
    (void)state;
    static const char *const want[WT_WEAVE_SHAPE_COUNT] = { "none", "zigzag", "sine", "circle", "trapezoid" };
    for (int i = 0; i < WT_WEAVE_SHAPE_COUNT; ++i) assert_string_equal(wt_weave_shape_str((wt_weave_shape)i), want[i]);
    assert_string_equal(wt_weave_shape_str(WT_WEAVE_SHAPE_COUNT), "unknown");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_status_names),
        cmocka_unit_test(test_e2e_result_names),
        cmocka_unit_test(test_weave_shape_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
