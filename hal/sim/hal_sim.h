/*
 * hal_sim.h — the in-process HAL back end: the controller linked to the
 * simulated arm (sim/sim.h) in the same process, in lockstep. The embedded
 * default of `weldtrack run` (no network).
 *
 * Timing. The cycle reads the sensor frame of time t_k, computes, writes the
 * voltages; wait_period() then advances the simulator by exactly one control
 * period with those voltages, which produces the frame of t_{k+1}. So the
 * plant sees one period of actuation delay, as on a drive controller that
 * samples, computes and writes once per period. now_ns() is simulated time
 * (deterministic); perf_ns() is CLOCK_MONOTONIC (for the cycle's own
 * execution time).
 *
 * Commands. The host (the supervisor role) queues commands with
 * hal_sim_push(); poll_command() hands them out in order (queue of
 * HAL_SIM_QUEUE). Status and telemetry go to optional callbacks.
 *
 * Fault injection for tests of the whole loop: hal_sim_inject() can drop
 * sensor frames, corrupt a joint's count or current with NaN/huge values,
 * or stop the frames (watchdog), for a number of cycles.
 *
 * Errors: negative errno (-EAGAIN no new sample / command, -EIO the
 * simulator diverged, -ENOSPC queue full, -EINVAL).
 */
#ifndef WT_HAL_SIM_H
#define WT_HAL_SIM_H

#include <stdint.h>

#include "hal.h"
#include "sim.h"
#include "wt_feat.h"
#include "wt_laser.h"
#include "wt_arc.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HAL_SIM_QUEUE 16

typedef enum {
    HAL_SIM_FAULT_NONE = 0,
    HAL_SIM_FAULT_DROP,        /* read_sensors returns -EAGAIN */
    HAL_SIM_FAULT_NAN_CURRENT, /* current of `joint` is NaN */
    HAL_SIM_FAULT_BIG_COUNT,   /* count of `joint` jumps by 2^30 */
    HAL_SIM_FAULT_NAN_FORCE    /* force is NaN */
} hal_sim_fault;

typedef struct {
    wt_sim *sim;
    int n;
    uint32_t seq_last;               /* last frame handed out */
    hal_command queue[HAL_SIM_QUEUE];
    unsigned q_head, q_len;
    uint8_t brake_supported;
    hal_outputs last_out;
    /* optional sinks */
    void (*on_status)(void *user, const struct wt_ctl_status *st);
    void (*on_telemetry)(void *user, const struct wt_ctl_telemetry *tm);
    void *user;
    /* fault injection */
    hal_sim_fault fault;
    int fault_joint;
    uint32_t fault_cycles;           /* remaining cycles of the injected fault */
    uint64_t periods;                /* wait_period calls */
    struct hal_sim_seam *seam;       /* the seam sensor, NULL: none (read_seam_feature -ENOTSUP) */
    struct hal_sim_proc *proc;       /* the welding process, NULL: none (write/read_process -ENOTSUP) */
} hal_sim_ctx;

/* The seam sensor: the simulated laser scanner (sim/wt_laser.h, attached
 * to the same sim) whose profiles the back end hands to the firmware's
 * feature extractor (firmware/wt_feat.h) as a smart sensor does: the
 * controller receives features (hal_seam_feature), the extractor's cost
 * stays out of the control cycle. Caller-owned (≈ 25 KiB). */
typedef struct hal_sim_seam {
    wt_laser *laser;
    wt_feat_cfg feat;
    wt_feat_work work;
    wt_laser_profile prof;
} hal_sim_seam;

/* The welding process (issue 13): the power-source model (sim/wt_arc.h)
 * fed, after every simulated period, the CTWD of the simulator's TRUE
 * torch: the first hit of the torch axis (TCP z) from the contact tip
 * (TCP − ctwd_m·z, the TCP being the wire tip at the set CTWD) on the
 * actual workpiece, through `raycast` (the host's part: laser's
 * wt_wp_raycast, a plane in tests). Caller-owned. */
typedef int (*hal_sim_raycast_fn)(void *user, const double o[3], const double d[3], double max_m, double *dist_m);
typedef struct hal_sim_proc {
    wt_arc *arc;                     /* initialised, not owned */
    hal_sim_raycast_fn raycast;      /* 1 hit (dist_m), 0 none, < 0 error */
    void *user;
    hal_process_cmd cmd;             /* the last setpoints written */
    hal_process_meas meas;           /* the latest measurement */
    uint32_t seq_read;               /* the last one handed out */
    double ctwd_m;                   /* its true CTWD (INFINITY: no surface) */
    double current_true_A;           /* its current without ripple */
} hal_sim_proc;

extern const hal_ops hal_sim_ops;

/* Bind to a simulator (not owned). */
int hal_sim_init(hal_sim_ctx *ctx, wt_sim *sim);
/* Queue a supervisor command. -ENOSPC when full. */
int hal_sim_push(hal_sim_ctx *ctx, const hal_command *cmd);
/* Give the back end a seam sensor (laser attached to ctx's sim, not owned;
 * cfg: the joint to extract). -EINVAL. */
int hal_sim_attach_seam(hal_sim_ctx *ctx, hal_sim_seam *ss, wt_laser *laser, const wt_feat_cfg *cfg);

/* Give the back end a welding process (arc initialised, raycast the
 * actual part). -EINVAL. */
int hal_sim_attach_process(hal_sim_ctx *ctx, hal_sim_proc *p, wt_arc *arc, hal_sim_raycast_fn raycast, void *user);
/* Inject a sensor fault for `cycles` reads. */
void hal_sim_inject(hal_sim_ctx *ctx, hal_sim_fault f, int joint, uint32_t cycles);
static inline hal_t hal_sim_hal(hal_sim_ctx *ctx)
{
    hal_t h = { &hal_sim_ops, ctx };
    return h;
}

#ifdef __cplusplus
}
#endif
#endif
