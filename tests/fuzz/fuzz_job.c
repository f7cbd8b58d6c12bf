/* libFuzzer target: the job-message decoder (proto/common/wt_jobmsg.h), on
 * any bytes. Byte 0 bit 0 set: the rest is decoded as it is (the CRC-32 and
 * the length check first); clear: the fuzzer's bytes get a correct length
 * field and CRC first, so it explores the sections behind them.
 * Properties: a decoded job encodes again, that message decodes, and its
 * encoding is a fixed point; the decoded seam text lies inside the input;
 * the weave that passes the wire's bounds is what the firmware's check then
 * judges (wt_weave_check_f32 returns a status, never crashes). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "wt_jobmsg.h"
#include "wt_weave.h"

static uint8_t buf[WT_JOBMSG_MAX], e1[WT_JOBMSG_MAX], e2[WT_JOBMSG_MAX];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n < 1 || n - 1 > sizeof buf) return 0;
    const size_t len = n - 1;
    memcpy(buf, data + 1, len);
    if (!(data[0] & 1u) && len >= 12) { /* make length and CRC right */
        buf[0] = 'W';
        buf[1] = 'J';
        const uint32_t L = (uint32_t)len;
        for (int i = 0; i < 4; ++i) buf[4 + i] = (uint8_t)(L >> (8 * i));
        const uint32_t c = wt_crc32(0, buf, len - 4);
        for (int i = 0; i < 4; ++i) buf[len - 4 + (size_t)i] = (uint8_t)(c >> (8 * i));
    }
    static wt_jobmsg m, m2;
    wt_jobmsg_err e;
    if (wt_jobmsg_decode(buf, len, &m, &e) != 0) return 0;
    FUZZ_ASSERT(m.seam_text && m.seam_len > 0 && (const uint8_t *)m.seam_text >= buf &&
                (const uint8_t *)m.seam_text + m.seam_len <= buf + len);
    (void)wt_weave_check_f32(&m.job.weave);
    /* the points of a decoded POINTS section are read out of the message for encode */
    static wt_spline_span_f32 spans[WT_JOBMSG_POINTS_MAX_SPANS];
    if (m.has_points) {
        FUZZ_ASSERT(m.points.nspans <= WT_JOBMSG_POINTS_MAX_SPANS);
        for (uint32_t i = 0; i < m.points.nspans; ++i) wt_jobmsg_points_span(&m, i, &spans[i]);
        m.points.spans = spans;
    }
    const int n1 = wt_jobmsg_encode(&m, e1, sizeof e1);
    FUZZ_ASSERT(n1 > 0);
    FUZZ_ASSERT(wt_jobmsg_decode(e1, (size_t)n1, &m2, &e) == 0);
    if (m2.has_points) m2.points.spans = spans; /* the same spans */
    const int n2 = wt_jobmsg_encode(&m2, e2, sizeof e2);
    FUZZ_ASSERT(n2 == n1 && memcmp(e1, e2, (size_t)n1) == 0);
    return 0;
}
