/* seeds.c CAN_DIR LCM_DIR JOB_DIR — writes the binary seed corpora of the
 * can, lcm and job fuzz targets (tests/fuzz/corpus/{can,lcm,job}), so they
 * can be regenerated when the protocols change: `make fuzz-seeds`.
 * Deterministic (wt_rng seed 1558).
 *   can: per DBC frame type, a frame protected at sequence s, in the input
 *        layout of fuzz_can.c (type, length, receiver state, payload), for a
 *        receiver in step (OK), searching (INITIAL), behind by 16 (WRONG_CRC);
 *   lcm: per kind, random valid messages (tests/support/wt_lcm_fill.h), encoded;
 *   job: job messages (proto/common/wt_jobmsg.h) with and without the
 *        optional sections, in the input layout of fuzz_job.c. */
#include <stdio.h>
#include <string.h>

#include "wt_can_db.h"
#include "wt_e2e.h"
#include "wt_jobmsg.h"
#include "wt_lcm_fill.h"
#include "wt_lcm_msg.h"
#include "wt_test.h"

static int put(const char *dir, const char *name, const uint8_t *b, size_t n)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(b, 1, n, f) != n) { perror(path); return 1; }
    return fclose(f) != 0;
}

int main(int argc, char **argv)
{
    if (argc != 4) { fprintf(stderr, "usage: seeds CAN_DIR LCM_DIR JOB_DIR\n"); return 2; }
    wt_rng g;
    wt_rng_seed(&g, 1558);
    int bad = 0;
    for (int i = 0; i < WT_CAN_DB_N_MSGS; ++i) {
        const wt_can_db_msg *m = &wt_can_db_msgs[i];
        for (int k = 0; k < 3; ++k) {
            uint8_t in[5 + WT_E2E_MAX_LEN];
            const uint8_t seq = (uint8_t)wt_rng_u64(&g);
            in[0] = (uint8_t)i;
            in[1] = m->length;
            in[2] = k == 1 ? 0 : 2;                              /* synced */
            in[3] = (uint8_t)(k == 2 ? seq + 15 : seq - 1);      /* the reference */
            in[4] = 0;
            for (int b = 0; b < m->length; ++b) in[5 + b] = (uint8_t)wt_rng_u64(&g);
            wt_e2e_tx tx = { seq };
            wt_e2e_protect(&m->e2e, &tx, in + 5, m->length);
            char name[64];
            snprintf(name, sizeof name, "%s-%s", m->name, k == 0 ? "ok" : k == 1 ? "initial" : "16-late");
            bad |= put(argv[1], name, in, 5u + m->length);
        }
    }
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k)
        for (int r = 0; r < 3; ++r) {
            static wt_lcm_any a;
            static uint8_t buf[1 + WT_LCM_MSG_MAX];
            wt_lcm_fill_random(&g, (wt_lcm_kind)k, &a);
            const int n = wt_lcm_encode((wt_lcm_kind)k, &a, buf + 1, WT_LCM_MSG_MAX);
            if (n <= 0) { fprintf(stderr, "encode %s failed\n", wt_lcm_kind_name((wt_lcm_kind)k)); bad = 1; continue; }
            buf[0] = (uint8_t)k;
            char name[64];
            snprintf(name, sizeof name, "%s-%d", wt_lcm_kind_name((wt_lcm_kind)k), r);
            bad |= put(argv[2], name, buf, 1u + (size_t)n);
        }
    static const char *const seams[] = { "saddle R=0.1 r=0.05 angle=45", "helix R=0.05 b=0.01 turns=2",
                                         "line A=0.3,0,0.2 B=0.4,0.1,0.2" };
    for (int k = 0; k < 6; ++k) {
        static wt_jobmsg m;
        static uint8_t buf[1 + WT_JOBMSG_MAX];
        memset(&m, 0, sizeof m);
        m.seam_text = seams[k % 3];
        m.seam_len = strlen(m.seam_text);
        m.has_place = (uint8_t)(k & 1);
        for (int i = 0; i < 16; ++i) m.place[i] = i % 5 == 0 ? 1.0 : 0.0;
        wt_job *j = &m.job;
        j->travel.v_m_s = 0.01f;
        j->travel.a_m_s2 = 0.1f;
        j->travel.j_m_s3 = 1.0f;
        j->torch.work_rad = 0.785f;
        if (k >= 2) {
            j->weave.shape = WT_WEAVE_SINE;
            j->weave.amplitude_m = 0.002f;
            j->weave.freq_hz = 2.0f;
            j->weave.ramp_m = 0.005f;
        }
        if (k >= 4) {
            j->force_mode = 1;
            wt_contact_params_default(&j->contact);
            j->has_q_start = 1;
        }
        const int n = wt_jobmsg_encode(&m, buf + 1, WT_JOBMSG_MAX);
        if (n <= 0) { fprintf(stderr, "job encode %d failed: %d\n", k, n); bad = 1; continue; }
        buf[0] = 1; /* as it is: with its own CRC */
        char name[32];
        snprintf(name, sizeof name, "job-%d", k);
        bad |= put(argv[3], name, buf, 1u + (size_t)n);
    }
    return bad;
}
