/*
 * hal_cortexm.h — the bare-metal Cortex-M back end of hal/hal.h.
 *
 * What runs on the drive controller image: the control clock is the cycle
 * count times the period (the control interrupt fires once per period), the
 * execution clock is SysTick (extended to 64 bits; on silicon one would use
 * DWT->CYCCNT — QEMU has none, and under `-icount shift=0` SysTick's 25 MHz
 * ticks are exactly 40 instructions each, so perf_ns() then reads
 * INSTRUCTIONS, 1 ns each: the number `make bench` reports).
 *
 * The I/O side is a plant link: read_sensors/write_outputs exchange with a
 * hal_cm_plant, which on this board (QEMU mps2-an386, no CAN controller) is
 * the loopback plant below: an ideal arm that follows exactly the joint
 * acceleration the controller commanded, reporting encoder counts the way
 * the drives do and the armature currents the applied voltages drive at
 * that motion (so the controller's encoder check runs as on a drive). That makes the image a self-contained closed loop for
 * self-tests and benchmarks of the whole control cycle on the real ISA and
 * FPU. On a drive with a CAN peripheral, the same ops carry the frames of
 * can/weldtrack.dbc (the codec and E2E are in firmware/ already); that
 * driver is not part of this board support.
 *
 * No heap, no stdio; commands are queued by the application
 * (hal_cm_push). Errors: negative errno (-EAGAIN, -ENOSPC).
 */
#ifndef WT_HAL_CORTEXM_H
#define WT_HAL_CORTEXM_H

#include <stdint.h>

#include "hal.h"
#include "wt_ctl.h"

#define HAL_CM_QUEUE 8

typedef struct {
    const wt_robot *r;
    const wt_ctl *ctl;          /* loopback: the commanded acceleration is read from here */
    float period_s;
    uint64_t period_ns;         /* the period in ns (computed once: no float -> uint64 per cycle) */
    uint64_t cycles;            /* control clock: cycles × period */
    float q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS];
    float i_A[WT_MAX_JOINTS];   /* armature currents (the circuit driven by the applied voltages) */
    uint32_t seq;
    int32_t counts[WT_MAX_JOINTS]; /* encoder counts of the plant's last step */
    hal_command queue[HAL_CM_QUEUE];
    volatile unsigned q_head, q_tail; /* SPSC ring: application pushes, the control cycle pops */
    hal_outputs out;
    /* SysTick extension */
    uint32_t systick_last;
    uint64_t systick_acc;
    uint8_t systick_on;
} hal_cm_ctx;

extern const hal_ops hal_cm_ops;

/* Start SysTick (reload 2^24 − 1, processor clock) and bind the loopback
 * plant to robot r at its home pose. */
void hal_cm_init(hal_cm_ctx *c, const wt_robot *r, const wt_ctl *ctl, float period_s);
int hal_cm_push(hal_cm_ctx *c, hal_cmd_kind kind, const struct wt_job *job);

#endif
