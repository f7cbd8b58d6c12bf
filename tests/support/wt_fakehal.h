/*
 * wt_fakehal.h — a fake HAL back end with an ideal plant, for tests of the
 * controller through hal/hal.h (host only; CMocka).
 *
 * The plant is ideal: after each cycle (wt_fake_plant) it integrates exactly
 * the joint acceleration the controller commanded (ctl->qdd_cmd) while the
 * brakes are released, and reports encoder counts the way the drives do
 * (floor(gear·q·cpr/2π)) and, at each sample, the armature currents the
 * last outputs drive through each motor's circuit at the motion since the
 * previous sample (L di/dt = u − R i − kw·gear·q̇, exact for the interval's
 * mean rate; a joint the test moves counts as moving the motor too): the state machine, the
 * setpoints and the supervision, isolated from the dynamics (the closed
 * loop on the ODE arm is tests/support/wt_loop.h).
 *
 * Failures: every operation can be made to fail, once or for a number of
 * calls (fail[op] > 0) or always (fail[op] < 0), with fail_rc (default
 * -EIO); the clocks advance by exactly one period per wt_fake_plant, so a
 * controller that replaces a failed clock by "last good + T" sees the same
 * times. Garbage (wt_fake.garbage, the soak) makes read_sensors return
 * random and non-finite samples from the fake's PRNG.
 *
 * Every write is checked (CMocka assertions): finite voltages, |u| <= supply,
 * and at rest (DISABLED, READY, FAULT) 0 V, every brake, arc off; the arc
 * only in TRACKING's arc-start (settled) and weld phases.
 */
#ifndef WT_FAKEHAL_H
#define WT_FAKEHAL_H

#include <stdint.h>

#include "hal.h"
#include "seamspec.h"
#include "wt_ctl.h"
#include "wt_test.h"

typedef enum { FH_NOW = 0, FH_PERF, FH_READ, FH_WRITE, FH_POLL, FH_STATUS, FH_TELEMETRY, FH_WALL, FH_OP_COUNT } wt_fake_op;

#define WT_FAKE_QUEUE 8

typedef struct {
    const wt_robot *r;
    const wt_ctl *ctl;          /* the controller under test (its state, at each write) */
    double T_s;
    uint64_t t_ns, wall_ns;
    uint64_t exec_ns;           /* perf clock advance during a cycle */
    double q[WT_MAX_JOINTS], qd[WT_MAX_JOINTS], i_A[WT_MAX_JOINTS];
    double q_read[WT_MAX_JOINTS]; /* q at the last sample (the circuit's interval) */
    uint32_t seq;
    int drop;                   /* read_sensors returns -EAGAIN */
    int nan_current, nan_joint;
    int no_current;             /* samples without HAL_SENS_CURRENT */
    int32_t count_offset[WT_MAX_JOINTS]; /* added to the counts (a jump) */
    uint32_t freeze_mask;       /* these joints' counts stay at their last value */
    int32_t frozen[WT_MAX_JOINTS];
    double force_N[3];
    unsigned scripted;          /* joints moved by the test, not by the controller */
    hal_command queue[WT_FAKE_QUEUE];
    int qn;
    hal_outputs out;            /* the last outputs written */
    hal_outputs out_prev;       /* the ones before */
    int late_outputs;           /* the motors' circuits see the outputs one period late (a plant paced
                                   by its own clock) */
    int outs;
    int perf_begun;
    uint64_t perf_t;            /* the period of the last perf call */
    int check_outputs;          /* CMocka: check_expected(o->brake), (o->arc_on) on every write */
    const wt_ctl_status *last_status;
    int statuses, telemetries;
    int fail[FH_OP_COUNT];      /* > 0: that many calls fail; < 0: every call */
    int fail_rc;                /* the failure's return code (0: -EIO) */
    int calls[FH_OP_COUNT];
    int garbage;                /* soak: this many samples per mille carry garbage in one field (random
                                   counts, a count step, NaN/Inf/huge current or force, wrong n, random
                                   flags, a repeated seq) */
    wt_rng rng;
} wt_fake;

/* The ops table; wall_ns is present (the heartbeat's clock). */
extern const hal_ops wt_fake_ops;
/* The same without the optional ops (perf_ns, publish_*, wall_ns NULL). */
extern const hal_ops wt_fake_ops_min;

/* Bind to robot r at its home pose; the controller (may be NULL) is read at
 * each write for the output checks. */
void wt_fake_init(wt_fake *f, const wt_robot *r, const wt_ctl *ctl, double T_s);
/* Queue a supervisor command (assert: not full). */
void wt_fake_push(wt_fake *f, hal_cmd_kind k, const wt_job *job);
/* One period of the plant after a cycle: integrate, currents, clocks. */
void wt_fake_plant(wt_fake *f);
/* The plant at rest at q (counts, currents 0). */
void wt_fake_set_q(wt_fake *f, const float q[]);
/* 1 when the last outputs written are 0 V, every brake, arc off. */
int wt_fake_outputs_safe(const wt_fake *f);

/* A test fixture: a preset, the fake HAL, the controller, a seam placed at
 * the robot's work origin and a job on it (10 mm/s, 0.1 m/s², 1 m/s³, the
 * seam's torch angles, no weave; force != 0: the force-mode parameters of
 * host/job.c at 40 N). Plain data: wt_fake_fx_copy makes an independent
 * copy (a snapshot to run from). */
#define WT_FAKE_FX_NODES 4096
typedef struct {
    wt_robot_desc d;
    wt_fake f;
    hal_t hal;
    wt_ctl c;
    wt_ctl_cfg cfg;
    wt_seamspec sp;
    wt_seam_f32 seam;
    wt_seam_node_f32 table[WT_FAKE_FX_NODES];
    wt_job job;
} wt_fake_fx;

/* cfg NULL: wt_ctl_default_cfg. The controller starts DISABLED; no cycle run. */
void wt_fake_fx_setup(wt_fake_fx *x, const char *robot, const char *seam, int force, const wt_ctl_cfg *cfg);
/* dst = src, with dst's pointers (HAL context, controller, robot, seam,
 * job, queued jobs) pointing into dst. */
void wt_fake_fx_copy(wt_fake_fx *dst, const wt_fake_fx *src);

#endif
