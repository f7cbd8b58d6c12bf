/* libFuzzer target: the LCM message decoders (proto/lcm/wt_lcm_msg.h) on any
 * bytes as any kind. A decoded message is valid, and encoding it and
 * decoding that again gives the same encoding (a fixed point). Input: byte 0
 * the kind, the rest the message as on the wire. */
#include <stdint.h>
#include <string.h>

#include "fuzz.h"
#include "wt_lcm_msg.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n < 1 || n > 4 * WT_LCM_MSG_MAX) return 0;
    const wt_lcm_kind k = (wt_lcm_kind)(data[0] % WT_LCM_KIND_COUNT);
    static wt_lcm_any a, b;
    static uint8_t e1[WT_LCM_MSG_MAX], e2[WT_LCM_MSG_MAX];
    if (wt_lcm_decode(k, data + 1, n - 1, &a) != 0) return 0;
    FUZZ_ASSERT(wt_lcm_validate(k, &a) == 0);
    const int n1 = wt_lcm_encode(k, &a, e1, sizeof e1);
    FUZZ_ASSERT(n1 > 0);
    FUZZ_ASSERT(wt_lcm_decode(k, e1, (size_t)n1, &b) == 0);
    const int n2 = wt_lcm_encode(k, &b, e2, sizeof e2);
    FUZZ_ASSERT(n2 == n1 && memcmp(e1, e2, (size_t)n1) == 0);
    return 0;
}
