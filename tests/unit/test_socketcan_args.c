/* hal/socketcan without a CAN bus: argument checks and clean failures (the
 * live-bus behaviour is tests/can/test_socketcan.c, run over vcan). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <string.h>

#include "can/wt_socketcan.h"

static const wt_socketcan_rx_cfg rx1[] = { { 0x101, { 0x101, 8, 3, 5 } } };

static void test_open_rejects_bad_arguments(void **state)
{
    (void)state;
    wt_socketcan s;
    assert_int_equal(wt_socketcan_open(NULL, "vcan0", 0, rx1, 1), -EINVAL);
    assert_int_equal(wt_socketcan_open(&s, NULL, 0, rx1, 1), -EINVAL);
    assert_int_equal(s.fd, -1);
    assert_int_equal(wt_socketcan_open(&s, "", 0, rx1, 1), -EINVAL);
    assert_int_equal(wt_socketcan_open(&s, "a-name-longer-than-ifnamsiz", 0, rx1, 1), -EINVAL);
    assert_int_equal(wt_socketcan_open(&s, "vcan0", 2, rx1, 1), -EINVAL);
    assert_int_equal(wt_socketcan_open(&s, "vcan0", 0, NULL, 1), -EINVAL);
    assert_int_equal(wt_socketcan_open(&s, "vcan0", 0, rx1, -1), -EINVAL);
    assert_int_equal(wt_socketcan_open(&s, "vcan0", 0, rx1, WT_SOCKETCAN_MAX_RX + 1), -EINVAL);
    const wt_socketcan_rx_cfg dup[] = { rx1[0], rx1[0] };
    assert_int_equal(wt_socketcan_open(&s, "vcan0", 0, dup, 2), -EINVAL);
    const wt_socketcan_rx_cfg eid[] = { { 0x800, { 0x800, 8, 3, 5 } } };
    assert_int_equal(wt_socketcan_open(&s, "vcan0", 0, eid, 1), -EINVAL);
    const wt_socketcan_rx_cfg badcfg[] = { { 0x101, { 0x101, 8, 0, 5 } } };
    assert_int_equal(wt_socketcan_open(&s, "vcan0", 0, badcfg, 1), -EINVAL);
    const wt_socketcan_rx_cfg fdcfg[] = { { 0x0C1, { 0x0C1, 16, 3, 5 } } }; /* 16 bytes on classic */
    assert_int_equal(wt_socketcan_open(&s, "vcan0", 0, fdcfg, 1), -EINVAL);
    assert_int_equal(s.fd, -1);
}

static void test_open_missing_interface_fails_cleanly(void **state)
{
    (void)state;
    wt_socketcan s;
    const int r = wt_socketcan_open(&s, "wtnosuchcan9", 0, rx1, 1);
    /* -EAFNOSUPPORT where the kernel has no CAN (as on the build machine),
     * -ENODEV where it has: either way a clean negative errno, no socket. */
    if (r != -EAFNOSUPPORT && r != -ENODEV) fail_msg("open: %d (%s)", r, strerror(-r));
    assert_int_equal(s.fd, -1);
    assert_int_equal(wt_socketcan_fileno(&s), -1);
    wt_socketcan_close(&s);
    wt_socketcan_close(&s); /* idempotent */
    wt_socketcan_close(NULL);
}

static void test_closed_socket_calls(void **state)
{
    (void)state;
    wt_socketcan s;
    (void)wt_socketcan_open(&s, "", 0, NULL, 0); /* leaves s closed */
    wt_can_frame f = { .id = 0x101, .len = 8 };
    wt_e2e_result r;
    wt_can_fault ft;
    assert_int_equal(wt_socketcan_send(&s, &f), -EINVAL);
    assert_int_equal(wt_socketcan_send(NULL, &f), -EINVAL);
    assert_int_equal(wt_socketcan_recv(&s, &f, &r, 0), -EINVAL);
    assert_int_equal(wt_socketcan_fault(&s, &ft), 0);
    assert_int_equal(ft.latched, 0);
    assert_int_equal(wt_socketcan_fault(&s, NULL), -EINVAL);
    assert_int_equal(wt_socketcan_clear_fault(NULL), -EINVAL);
    assert_null(wt_socketcan_rx_state(&s, 0));
    assert_int_equal(wt_socketcan_rx_reset(&s, 0), -EINVAL);
    assert_int_equal(wt_socketcan_fileno(NULL), -1);
}

static void test_fd_lengths(void **state)
{
    (void)state;
    int n = 0;
    for (unsigned len = 0; len <= 70; ++len) n += wt_can_fd_len_valid(len);
    assert_int_equal(n, 9 + 7); /* 0..8 and 12, 16, 20, 24, 32, 48, 64 */
    assert_true(wt_can_fd_len_valid(48));
    assert_false(wt_can_fd_len_valid(9));
    assert_false(wt_can_fd_len_valid(63));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_rejects_bad_arguments),
        cmocka_unit_test(test_open_missing_interface_fails_cleanly),
        cmocka_unit_test(test_closed_socket_calls),
        cmocka_unit_test(test_fd_lengths),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
