/*
 * hal.h — the hardware abstraction layer the control core talks through.
 *
 * A HAL is a `const hal_ops` table plus a context pointer (Zephyr CAN drivers,
 * libcanard vtables). The firmware never knows which back end it runs on; the
 * back end is chosen by the Makefile (one folder per target: hal/sim,
 * hal/lcm, hal/socketcan, hal/cortexm) and, on the host, at run time by the
 * program that builds the `hal_t`. OS headers stay inside the back-end folders.
 *
 * Error convention: every operation returns 0 on success or a negative errno
 * value (-EAGAIN: nothing new, -ETIMEDOUT, -EIO, -EINVAL, -ENODEV, ...). The
 * control core converts these to its own status codes and counts them.
 *
 * Threading: all operations are called from the control cycle only (one
 * thread / the timer interrupt). A back end that receives asynchronously
 * (network) buffers internally and hands out the latest value.
 *
 * Timing: every operation must return in bounded time; none may block except
 * wait_period(), which the host loop (not the firmware) calls between cycles.
 */
#ifndef WT_HAL_H
#define WT_HAL_H

#include <stddef.h>
#include <stdint.h>

#include "wt_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* hal_sensors.flags */
#define HAL_SENS_CURRENT 0x1u  /* current_A[] is measured */
#define HAL_SENS_FORCE   0x2u  /* force_N[] is measured */

/* One sensor sample. Encoder counts are motor-side raw counts, absolute
 * (multi-turn): the controller decodes q = (counts + ½)·2π/(cpr·gear)
 * (firmware/wt_obs.h). seq must change with every new sample: a repeated seq
 * is not a new sample (it does not feed the sensor watchdog). */
typedef struct {
    uint64_t t_ns;                     /* sample time, HAL control clock */
    uint32_t seq;                      /* increments with every new sample */
    uint8_t n;                         /* joints in this sample */
    uint32_t flags;                    /* HAL_SENS_* */
    int32_t enc_counts[WT_MAX_JOINTS]; /* motor-side encoder counts */
    float current_A[WT_MAX_JOINTS];    /* armature currents */
    float force_N[3];                  /* tool contact force, world frame */
} hal_sensors;

/* What the controller drives each cycle. */
typedef struct {
    uint32_t seq;                      /* the cycle count that produced it */
    uint8_t n;
    float u_V[WT_MAX_JOINTS];          /* armature voltages, |u| <= supply */
    uint8_t brake;                     /* bit i: holding brake of joint i engaged */
    uint8_t arc_on;                    /* welding arc (power source) on */
} hal_outputs;

typedef enum {
    HAL_CMD_NONE = 0,
    HAL_CMD_ENABLE,      /* DISABLED -> READY */
    HAL_CMD_DISABLE,     /* READY -> DISABLED */
    HAL_CMD_START,       /* READY -> TRACKING, job = the weld to run */
    HAL_CMD_STOP,        /* TRACKING -> STOPPING (controlled, along the seam) */
    HAL_CMD_QUICK_STOP,  /* any motion -> QUICK_STOP (fast stop, then brakes) */
    HAL_CMD_CLEAR_FAULT, /* FAULT -> DISABLED */
    HAL_CMD_HEARTBEAT    /* supervisor alive (network back ends) */
} hal_cmd_kind;

struct wt_job; /* firmware/wt_ctl.h: a prepared weld job (seam, speed, torch, ...) */

typedef struct {
    hal_cmd_kind kind;
    uint32_t seq;
    const struct wt_job *job; /* START only; owned by the back end, valid until
                                 the next poll_command call */
} hal_command;

struct wt_ctl_status;     /* firmware/wt_ctl.h */
struct wt_ctl_telemetry;  /* firmware/wt_ctl.h */

typedef struct hal_ops {
    /* Control clock, ns. Monotonic. In lockstep simulation this is simulated
     * time; on hardware, the timer that paces the cycle. */
    int (*now_ns)(void *ctx, uint64_t *t_ns);
    /* Execution-time clock, ns, for measuring the cycle's own cost: a cycle
     * counter on the target (nothing preempts the control interrupt), the
     * thread's CPU time on a time-shared host. Never simulated time. */
    int (*perf_ns)(void *ctx, uint64_t *t_ns);
    /* Latest sensor sample. -EAGAIN if no new sample since the last call
     * (out is then untouched). */
    int (*read_sensors)(void *ctx, hal_sensors *out);
    /* Apply outputs. The back end must clamp nothing: the core guarantees
     * |u| <= supply and zero volts with brakes when not in motion. */
    int (*write_outputs)(void *ctx, const hal_outputs *out);
    /* Next pending supervisor command; -EAGAIN if none. */
    int (*poll_command)(void *ctx, hal_command *out);
    /* Status (decimated by the core) and per-cycle telemetry. Either may be
     * NULL in the table if the back end has nowhere to send it. */
    int (*publish_status)(void *ctx, const struct wt_ctl_status *st);
    int (*publish_telemetry)(void *ctx, const struct wt_ctl_telemetry *tm);
    /* Host loops only: block until the next cycle is due (real time) or until
     * the plant has answered the last outputs (lockstep). -ETIMEDOUT if the
     * plant did not answer in time. Never called by the firmware itself. */
    int (*wait_period)(void *ctx);
    /* Optional (may be NULL): the wall clock, ns, for the supervisor
     * heartbeat watchdog (in lockstep the control clock runs faster than
     * the supervisor's). NULL: the control clock is used. */
    int (*wall_ns)(void *ctx, uint64_t *t_ns);
} hal_ops;

typedef struct {
    const hal_ops *ops;
    void *ctx;
} hal_t;

/* ---------------------------------------------------------------- jobs
 * How a network back end turns the job message a supervisor sent (the
 * bytes of proto/common/wt_jobmsg.h: LCM carries them in START, CAN in a
 * segmented transfer) into a firmware job without knowing how a seam is
 * parsed or traced: the program that opens the back end provides the
 * preparation (on the host, `weldtrack ctrl`: host/ctrl_jobs.h; on a drive
 * controller, its own). A back end whose source has no prepare refuses
 * every START that carries a job. */
typedef struct {
    /* Prepare the job message msg[0..len) into slot (0..slots-1): 0 with
     * *job (owned by the source, valid until that slot is prepared again);
     * or -1 with *reason (a wt_ctl_reason: WT_R_BAD_JOB for a message that
     * is corrupted, malformed or invalid, WT_R_UNREACHABLE) and a one-line
     * text. May take long (the seam is traced and the whole seam's reach
     * checked): a back end calls it outside the control cycle (wait_period),
     * and never for the slot of the job the controller is running. */
    int (*prepare)(void *user, int slot, const uint8_t *msg, size_t len, const struct wt_job **job, int *reason,
                   char *text, size_t textlen);
    /* The job prepared (or preloaded) in slot, or NULL. May be NULL. */
    const struct wt_job *(*get)(void *user, int slot);
    void *user;
    int slots;               /* slots the source keeps, >= 1 */
} hal_job_source;

#ifdef __cplusplus
}
#endif
#endif
