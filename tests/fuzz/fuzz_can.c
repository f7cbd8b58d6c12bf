/* libFuzzer target: the CAN receive path — the E2E check (firmware/wt_e2e.h)
 * from any receiver state, then the frame decoders (proto/can/
 * wt_canmsg.h, the cantools-generated unpack) on any frame of any length.
 * Input: byte 0 the frame type (DBC index), byte 1 the length, bytes 2..4
 * the receiver state (synced, reference, bad run), the rest the payload.
 * Properties: a frame is usable only if its CRC matches its expected sequence
 * under that frame type's data ID; the receiver state stays in range; the
 * decoders of a usable frame return 0 or -ERANGE with finite values. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "fuzz.h"
#include "wt_canmsg.h"
#include "wt_can_db.h"
#include "wt_e2e.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n < 5) return 0;
    const wt_can_db_msg *m = &wt_can_db_msgs[data[0] % WT_CAN_DB_N_MSGS];
    wt_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = m->id;
    f.len = (uint8_t)(data[1] % (WT_CAN_MAX_DATA + 1));
    f.flags = f.len > 8 ? WT_CAN_FLAG_FD : 0;
    const size_t have = n - 5 < f.len ? n - 5 : f.len;
    memcpy(f.data, data + 5, have);
    wt_e2e_rx rx;
    wt_e2e_rx_init(&rx);
    rx.synced = (uint8_t)(data[2] % 3);
    rx.last_counter = data[3];
    rx.bad_in_row = data[4];
    const wt_e2e_rx before = rx;
    wt_e2e_result r;
    FUZZ_ASSERT(wt_e2e_check(&m->e2e, &rx, f.data, f.len, &r) == WT_OK);
    FUZZ_ASSERT((unsigned)r < WT_E2E_RESULT_COUNT && rx.synced <= 2);
    if (wt_e2e_usable(r)) {
        FUZZ_ASSERT(f.len == m->length && before.synced);
        FUZZ_ASSERT(f.data[0] == wt_e2e_frame_crc(m->e2e.data_id, rx.last_counter, f.data, f.len));
        const uint8_t step = (uint8_t)(rx.last_counter - before.last_counter);
        FUZZ_ASSERT(step >= 1 && step <= m->e2e.max_delta);
    }
    /* the decoders, usable or not (they must not trust the length) */
    wt_canbus b3, b6;
    FUZZ_ASSERT(wt_canbus_for(3, &b3) == 0 && wt_canbus_for(6, &b6) == 0);
    int j;
    wt_canmsg_joint js;
    if (wt_canmsg_joint_decode(&f, &j, &js) == 0) FUZZ_ASSERT(j >= 0 && j < 6 && isfinite(js.vel_counts_s) && isfinite(js.current_A));
    wt_canmsg_volt v;
    for (int k = 0; k < 2; ++k) {
        const int rc = wt_canmsg_volt_decode(k ? &b6 : &b3, &f, &v);
        if (rc == 0 || rc == -ERANGE)
            for (int i = 0; i < v.n; ++i) FUZZ_ASSERT(isfinite(v.u_V[i]));
    }
    wt_canmsg_supcmd s;
    if (wt_canmsg_supcmd_decode(&f, &s) == 0) FUZZ_ASSERT(isfinite(s.speed_m_s) && s.speed_m_s >= 0);
    wt_canmsg_heartbeat h;
    if (wt_canmsg_heartbeat_decode(&f, &h) == 0) FUZZ_ASSERT(isfinite(h.progress_pct));
    wt_canmsg_fault ft;
    (void)wt_canmsg_fault_decode(&f, &ft);
    return 0;
}
