/*
 * wt_canmsg.h — the weldtrack CAN messages in physical units <-> protected
 * frames: the one place where the controller's HAL back end (hal_can.h),
 * the simulator's CAN mode (sim_can.h) and the supervisor
 * (`weldtrack run --transport can`) turn values into frames and back.
 *
 * Layouts, scaling and E2E parameters all come from can/weldtrack.dbc through
 * the generated codec (wt_can.h: pack/unpack of raw values) and database
 * (wt_can_db.h: IDs, lengths, E2E configs, wt_cansig descriptors); nothing
 * here repeats a bit position or a scale factor. Physical values are
 * rounded and SATURATED into their signal's range (wt_cansig.h): an
 * encoder returns how many signals it had to clamp, never a wrapped value.
 *
 * Which bus: a robot with 1..3 joints is on classic CAN (VoltageCmd3, 8-byte
 * frames), one with 4..6 on CAN FD (VoltageCmd6, every frame FD with
 * bit-rate switch) — the DBC's WtMinJoints/WtMaxJoints (wt_canbus_for).
 *
 * No OS headers, no heap, no stdio; every function O(n_joints) or O(1). The
 * code is portable (it would run on the drive controller as it is); it
 * lives with the socket layer in proto/can/, whose frame type it uses.
 * Errors: negative errno (-EINVAL: NULL, joint index or count out of range,
 * wrong frame ID or length).
 */
#ifndef WT_CANMSG_H
#define WT_CANMSG_H

#include <stdint.h>

#include "wt_e2e.h"
#include "wt_socketcan.h"

#ifdef __cplusplus
extern "C" {
#endif

#define WT_CANMSG_MAX_JOINTS 6

/* The bus of a robot with n joints. */
typedef struct {
    int n;           /* joints, 1..6 */
    int fd;          /* 1: CAN FD (n >= 4) */
    int volt_msg;    /* WT_CAN_DB_VOLTAGE_CMD3 or _CMD6 */
    uint8_t flags;   /* frame flags for every frame on this bus: 0, or WT_CAN_FLAG_FD | WT_CAN_FLAG_BRS */
} wt_canbus;

/* 0, or -EINVAL for n outside 1..6. */
int wt_canbus_for(int n_joints, wt_canbus *b);

/* Supervisor commands (SupCmd.Command). */
enum {
    WT_CANCMD_NONE = 0,
    WT_CANCMD_ENABLE = 1,
    WT_CANCMD_START = 2,
    WT_CANCMD_STOP = 3,
    WT_CANCMD_QUICK_STOP = 4,
    WT_CANCMD_CLEAR = 5,
    WT_CANCMD_DISABLE = 6
};

/* Heartbeat.State. */
enum {
    WT_CANSTATE_BOOT = 0,
    WT_CANSTATE_DISABLED = 1,
    WT_CANSTATE_READY = 2,
    WT_CANSTATE_RUNNING = 3,
    WT_CANSTATE_STOPPING = 4,
    WT_CANSTATE_QUICK_STOP = 5,
    WT_CANSTATE_FAULT = 6
};

/* Fault.Code values used (CiA 301/402 where one fits; the DBC's VAL_ table). */
enum {
    WT_CANFAULT_NONE = 0x0000,
    WT_CANFAULT_GENERIC = 0x1000,
    WT_CANFAULT_SOFTWARE = 0x6100,
    WT_CANFAULT_PARAMETER = 0x6320,
    WT_CANFAULT_ENCODER = 0x7305,
    WT_CANFAULT_CAN_OVERRUN = 0x8110,
    WT_CANFAULT_CAN_ERROR_PASSIVE = 0x8120,
    WT_CANFAULT_HEARTBEAT_LOST = 0x8130,
    WT_CANFAULT_CAN_BUS_OFF = 0x8140,
    WT_CANFAULT_PROTOCOL = 0x8200,
    WT_CANFAULT_FOLLOWING_ERROR = 0x8611,
    WT_CANFAULT_DEVICE_SPECIFIC = 0xFF00
};

/* Fault.ErrorRegister bits (CANopen). */
#define WT_CANERR_GENERIC 0x01u
#define WT_CANERR_CURRENT 0x02u
#define WT_CANERR_VOLTAGE 0x04u
#define WT_CANERR_COMM 0x10u
#define WT_CANERR_PROFILE 0x20u
#define WT_CANERR_MANUFACTURER 0x80u

/* JointState<j>: one drive's sample. */
typedef struct {
    int32_t counts;        /* motor-side encoder counts (22-bit signal) */
    float vel_counts_s;    /* counts/s (16 counts/s steps) */
    float current_A;       /* armature current (20 mA steps) */
} wt_canmsg_joint;

/* VoltageCmd3/6: the controller's outputs for every joint. */
typedef struct {
    int n;                                  /* joints */
    float u_V[WT_CANMSG_MAX_JOINTS];        /* armature voltages */
    uint8_t brake;                          /* bit j: brake of joint j engaged */
    uint8_t arc_on;
    uint8_t drive_enable;                   /* 0: power stages off, voltages ignored */
} wt_canmsg_volt;

typedef struct {
    uint8_t command;       /* WT_CANCMD_* */
    uint8_t seq;           /* CommandSeq */
    uint8_t job_id;
    float speed_m_s;       /* START: travel speed (0.1 mm/s steps), 0 = the job's own */
} wt_canmsg_supcmd;

typedef struct {
    uint8_t state;         /* WT_CANSTATE_* */
    uint8_t ack;           /* CommandSeq of the last command executed or rejected */
    uint8_t job_id;
    uint16_t fault_code;   /* the latched fault's Fault.Code, 0 none */
    uint8_t arc_on, saturated, comm_lost;
    float progress_pct;    /* 0..100, 0.5 % steps */
} wt_canmsg_heartbeat;

typedef struct {
    uint8_t joint;         /* 0..5, 15 = none */
    uint16_t code;         /* WT_CANFAULT_* */
    uint8_t error_register;
    uint32_t detail;       /* 24 bits: see the DBC's comment on Fault.Detail */
} wt_canmsg_fault;

/* JobData (classic, 4 bytes a segment) / JobDataFD (20): one segment of a
 * job transfer (proto/can/wt_canjob.h). */
#define WT_CANMSG_JOB_SEG_MAX 20
typedef struct {
    uint8_t job_id;        /* the job slot, 0..15 */
    uint16_t segment;      /* k: bytes [k·payload, (k+1)·payload) of the job message */
    uint8_t data[WT_CANMSG_JOB_SEG_MAX]; /* payload bytes (past the message's end: 0) */
} wt_canmsg_jobdata;

/* JobAck.Status */
enum {
    WT_CANJOB_RECEIVING = 0,
    WT_CANJOB_READY = 1,        /* complete, CRC right, prepared: START may run it */
    WT_CANJOB_CORRUPTED = 2,    /* the job message's CRC-32 is wrong: refused */
    WT_CANJOB_INVALID = 3,      /* malformed, or a value out of range: refused */
    WT_CANJOB_UNREACHABLE = 4,  /* refused */
    WT_CANJOB_TOO_LONG = 5,     /* longer than a job message may be: refused */
    WT_CANJOB_BUSY = 6,         /* the slot holds the job being welded */
    WT_CANJOB_NO_JOBS = 7,      /* this controller takes no job transfers */
    WT_CANJOB_ABORTED = 8       /* a new transfer (segment 0) replaced this one */
};

typedef struct {
    uint8_t job_id;
    uint16_t next_segment; /* the next segment expected: all before it arrived, in order */
    uint8_t status;        /* WT_CANJOB_* */
    uint32_t job_crc24;    /* low 24 bits of the job message's CRC-32 (complete jobs) */
} wt_canmsg_joback;

/* The payload bytes of one JobData segment on bus b (4 or 20), and its
 * database message (WT_CAN_DB_JOB_DATA or _FD). */
int wt_canmsg_jobdata_payload(const wt_canbus *b);
int wt_canmsg_jobdata_msg(const wt_canbus *b);

/* Encoders: pack the signals, then E2E-protect (counter from tx, advanced)
 * into *f with the bus's frame flags. Return the number of signals clamped
 * into their range (>= 0), or -EINVAL. */
int wt_canmsg_joint_encode(const wt_canbus *b, int j, const wt_canmsg_joint *m, wt_e2e_tx *tx, wt_can_frame *f);
int wt_canmsg_volt_encode(const wt_canbus *b, const wt_canmsg_volt *m, wt_e2e_tx *tx, wt_can_frame *f);
int wt_canmsg_supcmd_encode(const wt_canbus *b, const wt_canmsg_supcmd *m, wt_e2e_tx *tx, wt_can_frame *f);
int wt_canmsg_heartbeat_encode(const wt_canbus *b, const wt_canmsg_heartbeat *m, wt_e2e_tx *tx, wt_can_frame *f);
int wt_canmsg_fault_encode(const wt_canbus *b, const wt_canmsg_fault *m, wt_e2e_tx *tx, wt_can_frame *f);
int wt_canmsg_jobdata_encode(const wt_canbus *b, const wt_canmsg_jobdata *m, wt_e2e_tx *tx, wt_can_frame *f);
int wt_canmsg_joback_encode(const wt_canbus *b, const wt_canmsg_joback *m, wt_e2e_tx *tx, wt_can_frame *f);

/* Decoders of a frame that passed its E2E check (the caller checks
 * wt_e2e_usable first; these only unpack and scale). 0, -EINVAL (wrong ID or
 * length), or -ERANGE (a raw value outside the DBC's range: the sender broke
 * the protocol; *m is still filled). The joint decoder takes any of
 * JointState0..5 and returns the joint index in *j. */
int wt_canmsg_joint_decode(const wt_can_frame *f, int *j, wt_canmsg_joint *m);
int wt_canmsg_volt_decode(const wt_canbus *b, const wt_can_frame *f, wt_canmsg_volt *m);
int wt_canmsg_supcmd_decode(const wt_can_frame *f, wt_canmsg_supcmd *m);
int wt_canmsg_heartbeat_decode(const wt_can_frame *f, wt_canmsg_heartbeat *m);
int wt_canmsg_fault_decode(const wt_can_frame *f, wt_canmsg_fault *m);
int wt_canmsg_jobdata_decode(const wt_canbus *b, const wt_can_frame *f, wt_canmsg_jobdata *m);
int wt_canmsg_joback_decode(const wt_can_frame *f, wt_canmsg_joback *m);

/* The receive table entry (ID + E2E config) of database message idx
 * (WT_CAN_DB_*), for wt_socketcan_open. */
wt_socketcan_rx_cfg wt_canmsg_rx(int idx);

/* Fault.Code name ("PROTOCOL", "CAN_BUS_OFF", ...; "0x1234" style for an
 * unknown code written into buf, which must hold 8 bytes). */
const char *wt_canmsg_fault_code_str(uint16_t code, char buf[8]);

#ifdef __cplusplus
}
#endif
#endif
