/*
 * wt_lcm_msg.h — weldtrack's LCM messages as plain C structs, their channels,
 * and the conversion to and from the wire (host only).
 *
 * The wire format is defined by the lcmtypes/ files (package `weldtrack`,
 * documented field by field in docs/lcm.md); lcm-gen's C code does the
 * encoding. This header mirrors each type as a plain struct with fixed-size
 * arrays and fixed-size text buffers, so the users of the LCM link — the
 * controller's `hal/lcm/` back end and the simulator's `--io lcm` mode — never
 * include an LCM header, never own heap memory from a decoder, and can copy a
 * message by assignment. The mapping is field for field, same names, same
 * units (SI, µs for times); booleans are `bool`, counts are `int`.
 *
 * Every message starts with `utime` (µs, the sender's clock) and `seq`
 * (+1 per message from one sender on one channel, the first is 1; the link
 * stamps it, see wt_lcm_link.h).
 *
 * Joint arrays have WT_LCM_MAX_JOINTS entries; n_joints says how many are
 * valid (1..6; a status sent before a robot is loaded may carry 0). Encoding
 * sends the unused entries as 0 whatever the struct holds.
 *
 * Validity (checked by both wt_lcm_encode and wt_lcm_decode, so a bad value
 * can neither leave nor enter a process): n_joints in 0..6, every double
 * finite, every text NUL-terminated within its buffer, every int8 field
 * (state, phase, cmd, reason_joint) within -128..127, ctrl_cmd.job_size
 * within 0..WT_LCM_JOB_MAX (the job's own content is the job codec's to
 * check, at START). A received message that fails is rejected whole
 * (-EINVAL), never half-applied.
 *
 * Cost: encode and decode are O(size of the message) (< 1 KiB but for
 * ctrl_cmd, which carries a job of up to WT_LCM_JOB_MAX bytes); decode of a
 * type with text or bytes mallocs inside lcm-gen's decoder and frees before
 * returning. No global state; thread-safe.
 * Errors are negative errno values (the HAL convention).
 */
#ifndef WT_LCM_MSG_H
#define WT_LCM_MSG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "wt_jobmsg.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_LCM_MAX_JOINTS 6

/* Text buffer sizes, including the terminating NUL. */
#define WT_LCM_REASON_MAX 256   /* ctrl_status.reason_text */
#define WT_LCM_SENDER_MAX 64    /* heartbeat.sender */

/* ctrl_cmd.job: a job message (proto/common/wt_jobmsg.h), bytes. */
#define WT_LCM_JOB_MAX WT_JOBMSG_MAX

/* Upper bound of any encoded weldtrack message (fingerprint included), bytes. */
#define WT_LCM_MSG_MAX (WT_LCM_JOB_MAX + 1024)

/* The channels: the one place their names are spelled. */
#define WT_LCM_CH_JOINT_STATE "WELDTRACK_JOINT_STATE"
#define WT_LCM_CH_MOTOR_CMD   "WELDTRACK_MOTOR_CMD"
#define WT_LCM_CH_CTRL_CMD    "WELDTRACK_CTRL_CMD"
#define WT_LCM_CH_CTRL_STATUS "WELDTRACK_CTRL_STATUS"
#define WT_LCM_CH_SETPOINT    "WELDTRACK_SETPOINT"
#define WT_LCM_CH_HEARTBEAT   "WELDTRACK_HEARTBEAT"

/* One kind per message type; each type travels on exactly one channel. */
typedef enum {
    WT_LCM_JOINT_STATE = 0, /* weldtrack.joint_state_t on WELDTRACK_JOINT_STATE */
    WT_LCM_MOTOR_CMD,       /* weldtrack.motor_cmd_t   on WELDTRACK_MOTOR_CMD */
    WT_LCM_CTRL_CMD,        /* weldtrack.ctrl_cmd_t    on WELDTRACK_CTRL_CMD */
    WT_LCM_CTRL_STATUS,     /* weldtrack.ctrl_status_t on WELDTRACK_CTRL_STATUS */
    WT_LCM_SETPOINT,        /* weldtrack.setpoint_t    on WELDTRACK_SETPOINT */
    WT_LCM_HEARTBEAT,       /* weldtrack.heartbeat_t   on WELDTRACK_HEARTBEAT */
    WT_LCM_KIND_COUNT
} wt_lcm_kind;

/* Bit of a kind in a mask of kinds. */
#define WT_LCM_BIT(kind) (1u << (unsigned)(kind))
#define WT_LCM_ALL_KINDS ((1u << (unsigned)WT_LCM_KIND_COUNT) - 1u)

/* ctrl_cmd.cmd */
enum {
    WT_LCM_CMD_ENABLE = 1,      /* DISABLED -> READY */
    WT_LCM_CMD_START = 2,       /* READY -> TRACKING: weld the seam in the command */
    WT_LCM_CMD_STOP = 3,        /* controlled stop along the seam, arc off */
    WT_LCM_CMD_QUICK_STOP = 4,  /* fastest safe stop, arc off at once */
    WT_LCM_CMD_CLEAR_FAULT = 5, /* FAULT -> DISABLED */
    WT_LCM_CMD_DISABLE = 6      /* READY -> DISABLED */
};

/* ctrl_status.state and setpoint.state: the controller's wt_ctl_state_id
 * (firmware/wt_ctl.h; wt_lcm_conv.c checks they agree at compile time). */
enum {
    WT_LCM_STATE_DISABLED = 0,
    WT_LCM_STATE_READY = 1,
    WT_LCM_STATE_TRACKING = 2,
    WT_LCM_STATE_STOPPING = 3,
    WT_LCM_STATE_QUICK_STOP = 4,
    WT_LCM_STATE_FAULT = 5
};

/* ctrl_status.phase and setpoint.phase: wt_ctl_phase. */
enum {
    WT_LCM_PHASE_IDLE = 0,
    WT_LCM_PHASE_APPROACH = 1,
    WT_LCM_PHASE_CONTACT = 2,
    WT_LCM_PHASE_ARC_START = 3,
    WT_LCM_PHASE_WELD = 4,
    WT_LCM_PHASE_ARC_END = 5,
    WT_LCM_PHASE_STOP = 6
};
/* ctrl_status.reason is a wt_ctl_reason (0 none .. 21, see ctrl_status_t.lcm). */
#define WT_LCM_REASON_COUNT 22

/* weldtrack.joint_state_t — measured state, at the control rate. q, qd and
 * normal_force_N are the plant's true state (the supervisor's metrics); the
 * controller reads only enc_counts, current_A and tool_force_N. */
typedef struct {
    int64_t utime;                            /* sample time, µs */
    int64_t seq;
    int64_t cmd_seq;                          /* lockstep: seq of the motor_cmd answered, 0 = none */
    int n_joints;
    int32_t enc_counts[WT_LCM_MAX_JOINTS];    /* raw encoder, counts (32-bit, wraps) */
    double q[WT_LCM_MAX_JOINTS];              /* true position, rad | m */
    double qd[WT_LCM_MAX_JOINTS];             /* true velocity, rad/s | m/s */
    double current_A[WT_LCM_MAX_JOINTS];      /* A */
    bool has_tool_force;
    double tool_force_N[3];                   /* on the tool at the TCP, world frame, N */
    double normal_force_N;                    /* true normal contact force, N */
} wt_lcm_joint_state;

/* weldtrack.motor_cmd_t — voltages and brakes, at the control rate. */
typedef struct {
    int64_t utime;                            /* µs */
    int64_t seq;
    int n_joints;
    double voltage_V[WT_LCM_MAX_JOINTS];      /* V */
    bool saturated[WT_LCM_MAX_JOINTS];
    bool brake[WT_LCM_MAX_JOINTS];            /* holding brake engaged */
    bool arc_on;
} wt_lcm_motor_cmd;

/* weldtrack.ctrl_cmd_t — operator command, event-driven. */
typedef struct {
    int64_t utime;                            /* µs */
    int64_t seq;
    int cmd;                                  /* WT_LCM_CMD_* */
    int32_t job_size;                         /* START: bytes of job, 0..WT_LCM_JOB_MAX */
    uint8_t job[WT_LCM_JOB_MAX];              /* START: the job message (wt_jobmsg.h) */
} wt_lcm_ctrl_cmd;

/* weldtrack.ctrl_status_t — controller status, decimated (50 Hz). */
typedef struct {
    int64_t utime;                            /* µs */
    int64_t seq;
    int state;                                /* WT_LCM_STATE_* */
    int phase;                                /* WT_LCM_PHASE_* */
    int32_t reason;                           /* wt_ctl_reason, 0 = none */
    int reason_joint;                         /* 0-based, -1 = none */
    double reason_value;
    char reason_text[WT_LCM_REASON_MAX];
    int64_t last_cmd_seq;                     /* seq of the last ctrl_cmd handled */
    double cycle_last_us, cycle_max_us, cycle_p99_us;  /* µs */
    int64_t deadline_misses;
    int64_t cycles;
    int32_t ik_iterations;
    double track_err_pos_m[3];                /* m */
    bool has_orientation;
    double track_err_rot_rad[3];              /* rotation vector, rad */
    double travel_speed_mps;                  /* m/s */
    double travel_speed_set_mps;              /* m/s */
    int n_joints;
    bool saturated[WT_LCM_MAX_JOINTS];
    bool brake[WT_LCM_MAX_JOINTS];
    bool arc_on;
    double seam_s_m;                          /* m */
    double seam_length_m;                     /* m */
    double force_N, force_set_N;              /* N */
    int64_t sensor_missing, sensor_bad, cmd_rejected;
    int64_t lockstep_timeouts, joint_state_lost, joint_state_stale;
} wt_lcm_ctrl_status;

/* weldtrack.setpoint_t — telemetry of one control cycle. */
typedef struct {
    int64_t utime;                            /* µs */
    int64_t seq;
    int64_t cycle;                            /* the controller's cycle count */
    int64_t joint_state_seq;                  /* joint_state read this cycle, 0 = none new */
    int state, phase;                         /* WT_LCM_STATE_*, WT_LCM_PHASE_* */
    bool arc_on;
    double s_m;                               /* m */
    double pos_des_m[3], rot_des_rad[3], vel_des_mps[3], omega_des_radps[3];
    double pos_act_m[3], rot_act_rad[3], vel_act_mps[3], omega_act_radps[3];
    double err_pos_m[3], err_rot_rad[3];
    double travel_speed_mps, travel_speed_set_mps;  /* m/s */
    int32_t ik_iterations;
    double exec_us;                           /* µs */
    double force_N, force_set_N;              /* N */
    int n_joints;
    double q_est[WT_LCM_MAX_JOINTS];          /* rad | m */
    double qd_est[WT_LCM_MAX_JOINTS];         /* rad/s | m/s */
    double voltage_V[WT_LCM_MAX_JOINTS];      /* V */
    bool saturated[WT_LCM_MAX_JOINTS];
} wt_lcm_setpoint;

/* weldtrack.heartbeat_t — supervisor heartbeat (10 Hz). */
typedef struct {
    int64_t utime;                            /* µs */
    int64_t seq;
    char sender[WT_LCM_SENDER_MAX];
    int32_t period_us;                        /* µs */
    int32_t timeout_us;                       /* µs */
} wt_lcm_heartbeat;

/* Storage for a message of any kind. */
typedef union {
    wt_lcm_joint_state joint_state;
    wt_lcm_motor_cmd motor_cmd;
    wt_lcm_ctrl_cmd ctrl_cmd;
    wt_lcm_ctrl_status ctrl_status;
    wt_lcm_setpoint setpoint;
    wt_lcm_heartbeat heartbeat;
} wt_lcm_any;

/* Channel of a kind ("WELDTRACK_…"), NULL for an invalid kind. O(1). */
const char *wt_lcm_channel(wt_lcm_kind kind);
/* Kind travelling on a channel, or -1 if the channel is not weldtrack's. O(kinds). */
int wt_lcm_kind_of_channel(const char *channel);
/* Short name of a kind ("joint_state", …), "?" for an invalid kind. */
const char *wt_lcm_kind_name(wt_lcm_kind kind);
/* sizeof the plain struct of a kind, 0 for an invalid kind. */
size_t wt_lcm_msg_size(wt_lcm_kind kind);
/* The LCM fingerprint of a kind's type (the first 8 bytes on the wire). */
int64_t wt_lcm_fingerprint(wt_lcm_kind kind);

/* utime and seq of any message (msg points at the kind's plain struct). */
int64_t wt_lcm_msg_seq(wt_lcm_kind kind, const void *msg);
int64_t wt_lcm_msg_utime(wt_lcm_kind kind, const void *msg);
void wt_lcm_msg_set_seq(wt_lcm_kind kind, void *msg, int64_t seq);

/* Check the validity rules above: 0 or -EINVAL (-EINVAL also for a bad kind
 * or NULL). */
int wt_lcm_validate(wt_lcm_kind kind, const void *msg);

/* Encode msg (the kind's plain struct) into buf[0..cap). Returns the number of
 * bytes written (> 0), -EINVAL (bad kind, NULL, or msg invalid), -ENOSPC (cap
 * too small; WT_LCM_MSG_MAX always suffices). */
int wt_lcm_encode(wt_lcm_kind kind, const void *msg, void *buf, size_t cap);

/* Decode len bytes into msg (the kind's plain struct; fully written on
 * success, untouched otherwise). Returns 0, -EBADMSG (wrong fingerprint,
 * truncated or trailing bytes), -EMSGSIZE (a text longer than its buffer),
 * -EINVAL (bad kind, NULL, or the message breaks a validity rule),
 * -ENOMEM (the generated decoder could not allocate a string). */
int wt_lcm_decode(wt_lcm_kind kind, const void *buf, size_t len, void *msg);

#ifdef __cplusplus
}
#endif
#endif
