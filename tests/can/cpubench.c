/* cpubench — how fast this machine (or a TCG guest) runs the controller's
 * kind of work, and how punctual a 1 ms periodic wake-up is. Run on the host
 * and in the vcan VM by tests/can/vcan_test.sh; the ratio is the real-time
 * margin the VM leaves a hardware-in-the-loop test (docs/can.md).
 *
 * Work unit ("cycle"): the ur5 Jacobian (float, firmware) plus packing,
 * E2E-protecting and E2E-checking the 8 frames of a 6-joint control period
 * (6 joint states, the voltage command, the heartbeat). Repeated for at least
 * 1 s of wall time. Then 500 periods of clock_nanosleep(TIMER_ABSTIME, 1 ms):
 * lateness median / p99 / max.
 *
 * Output, one line each (parsed by vcan_test.sh):
 *   cpubench cycle_ns <ns per cycle> cycles <n>
 *   cpubench period_late_us <median> <p99> <max>
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "robotfile.h"
#include "wt_can_db.h"
#include "wt_kin.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static int cmp_d(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(void)
{
    wt_robot_desc d;
    char err[256];
    if (wt_robot_preset("ur5", &d, err, sizeof err) != 0) {
        fprintf(stderr, "cpubench: %s\n", err);
        return 1;
    }
    const int frames[] = { WT_CAN_DB_JOINT_STATE0, WT_CAN_DB_JOINT_STATE1, WT_CAN_DB_JOINT_STATE2,
                           WT_CAN_DB_JOINT_STATE3, WT_CAN_DB_JOINT_STATE4, WT_CAN_DB_JOINT_STATE5,
                           WT_CAN_DB_VOLTAGE_CMD6, WT_CAN_DB_HEARTBEAT };
    wt_e2e_tx tx[8] = { { 0 } };
    wt_e2e_rx rx[8];
    memset(rx, 0, sizeof rx);
    float q[6] = { 0.1f, -0.4f, 0.7f, 0.2f, -0.3f, 0.5f }, J[36], T[16];
    volatile float sink = 0;
    unsigned bad = 0;
    long cycles = 0;
    const double t0 = now_s();
    double t1 = t0;
    while (t1 - t0 < 1.0 || cycles < 100) {
        for (int rep = 0; rep < 50; ++rep, ++cycles) {
            q[cycles % 6] += 1e-4f;
            if (wt_jacobian_f32(&d.robot, q, J, T) != WT_OK) bad++;
            for (int k = 0; k < 8; ++k) {
                const wt_can_db_msg *m = &wt_can_db_msgs[frames[k]];
                uint8_t buf[64] = { 0 };
                struct wt_can_joint_state0_t js = { 0, 0, (int32_t)(cycles & 0xFFFF), (int16_t)k, (int16_t)rep };
                if (k < 6) wt_can_joint_state0_pack(buf, &js, m->length);
                else buf[2] = (uint8_t)cycles;
                wt_e2e_result r;
                if (wt_e2e_protect(&m->e2e, &tx[k], buf, m->length) != WT_OK ||
                    wt_e2e_check(&m->e2e, &rx[k], buf, m->length, &r) != WT_OK ||
                    (!wt_e2e_usable(r) && !(cycles == 0 && r == WT_E2E_INITIAL))) /* the first teaches the sequence */
                    bad++;
            }
            sink += J[7] + T[3];
        }
        t1 = now_s();
    }
    if (bad) {
        fprintf(stderr, "cpubench: %u failed calls\n", bad);
        return 1;
    }
    printf("cpubench cycle_ns %.1f cycles %ld\n", (t1 - t0) * 1e9 / (double)cycles, cycles);

    enum { N = 500 };
    static double late[N];
    struct timespec next;
    clock_gettime(CLOCK_MONOTONIC, &next);
    for (int i = 0; i < N; ++i) {
        next.tv_nsec += 1000000;
        if (next.tv_nsec >= 1000000000) { next.tv_nsec -= 1000000000; next.tv_sec++; }
        clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
        struct timespec now;
        clock_gettime(CLOCK_MONOTONIC, &now);
        late[i] = (double)(now.tv_sec - next.tv_sec) * 1e6 + (double)(now.tv_nsec - next.tv_nsec) / 1e3;
    }
    qsort(late, N, sizeof late[0], cmp_d);
    printf("cpubench period_late_us %.0f %.0f %.0f\n", late[N / 2], late[N * 99 / 100], late[N - 1]);
    return sink > 1e30f; /* keep the work */
}
