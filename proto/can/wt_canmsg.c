/* wt_canmsg.c — see wt_canmsg.h. */
#include "wt_canmsg.h"

#include <errno.h>
#include <stddef.h>
#include <string.h>

#include "wt_can.h"
#include "wt_can_db.h"
#include "wt_cansig.h"

int wt_canbus_for(int n_joints, wt_canbus *b)
{
    if (!b || n_joints < 1 || n_joints > WT_CANMSG_MAX_JOINTS) return -EINVAL;
    memset(b, 0, sizeof *b);
    b->n = n_joints;
    b->volt_msg = WT_CAN_DB_VOLTAGE_CMD3;
    for (int i = 0; i < WT_CAN_DB_N_MSGS; ++i) {
        const wt_can_db_msg *m = &wt_can_db_msgs[i];
        if (m->fd && n_joints >= m->min_joints && n_joints <= m->max_joints) b->fd = 1;
    }
    if (wt_can_db_msgs[WT_CAN_DB_VOLTAGE_CMD6].min_joints <= n_joints) b->volt_msg = WT_CAN_DB_VOLTAGE_CMD6;
    b->flags = b->fd ? (uint8_t)(WT_CAN_FLAG_FD | WT_CAN_FLAG_BRS) : 0u;
    return 0;
}

wt_socketcan_rx_cfg wt_canmsg_rx(int idx)
{
    wt_socketcan_rx_cfg c;
    memset(&c, 0, sizeof c);
    if (idx < 0 || idx >= WT_CAN_DB_N_MSGS) return c;
    c.id = wt_can_db_msgs[idx].id;
    c.e2e = wt_can_db_msgs[idx].e2e;
    return c;
}

/* encode one physical value; counts clamps */
static int32_t enc(const wt_cansig *s, float v, int *clamped)
{
    int32_t raw = 0;
    const wt_status st = wt_cansig_encode_f32(s, v, &raw);
    if (st != WT_OK) ++*clamped;
    return raw;
}

static int32_t clamp_raw(const wt_cansig *s, int64_t v, int *clamped)
{
    if (v < s->raw_min) { ++*clamped; return s->raw_min; }
    if (v > s->raw_max) { ++*clamped; return s->raw_max; }
    return (int32_t)v;
}

static int finish(const wt_canbus *b, int idx, wt_e2e_tx *tx, wt_can_frame *f)
{
    const wt_can_db_msg *m = &wt_can_db_msgs[idx];
    f->id = m->id;
    f->len = m->length;
    f->flags = b->flags;
    if (wt_e2e_protect(&m->e2e, tx, f->data, m->length) != WT_OK) return -EINVAL;
    return 0;
}

int wt_canmsg_joint_encode(const wt_canbus *b, int j, const wt_canmsg_joint *m, wt_e2e_tx *tx, wt_can_frame *f)
{
    if (!b || !m || !tx || !f || j < 0 || j >= b->n) return -EINVAL;
    const int idx = WT_CAN_DB_JOINT_STATE0 + j;
    const wt_can_db_msg *dm = &wt_can_db_msgs[idx];
    int cl = 0;
    struct wt_can_joint_state0_t s; /* one layout for all joints (gen_can_db.py checks it) */
    wt_can_joint_state0_init(&s);
    s.position = clamp_raw(&wt_cansig_joint_state0_position, m->counts, &cl);
    s.velocity = (int16_t)enc(&wt_cansig_joint_state0_velocity, m->vel_counts_s, &cl);
    s.current = (int16_t)enc(&wt_cansig_joint_state0_current, m->current_A, &cl);
    memset(f->data, 0, sizeof f->data);
    if (wt_can_joint_state0_pack(f->data, &s, dm->length) < 0) return -EINVAL;
    const int rc = finish(b, idx, tx, f);
    return rc < 0 ? rc : cl;
}

int wt_canmsg_joint_decode(const wt_can_frame *f, int *j, wt_canmsg_joint *m)
{
    if (!f || !j || !m) return -EINVAL;
    const int k = (int)f->id - (int)WT_CAN_DB_JOINT_STATE_ID(0);
    if (k < 0 || k >= WT_CAN_DB_N_JOINT_STATES) return -EINVAL;
    if (f->len != wt_can_db_msgs[WT_CAN_DB_JOINT_STATE0 + k].length) return -EINVAL;
    struct wt_can_joint_state0_t s;
    if (wt_can_joint_state0_unpack(&s, f->data, f->len) < 0) return -EINVAL;
    *j = k;
    float v = 0, i = 0;
    int bad = wt_cansig_decode_f32(&wt_cansig_joint_state0_velocity, s.velocity, &v) != WT_OK;
    bad |= wt_cansig_decode_f32(&wt_cansig_joint_state0_current, s.current, &i) != WT_OK;
    m->counts = s.position;
    m->vel_counts_s = v;
    m->current_A = i;
    return bad ? -ERANGE : 0;
}

/* The voltage signals of both layouts, by joint. */
static const wt_cansig *const volt3[3] = { &wt_cansig_voltage_cmd3_u0, &wt_cansig_voltage_cmd3_u1,
                                           &wt_cansig_voltage_cmd3_u2 };
static const wt_cansig *const volt6[6] = { &wt_cansig_voltage_cmd6_u0, &wt_cansig_voltage_cmd6_u1,
                                           &wt_cansig_voltage_cmd6_u2, &wt_cansig_voltage_cmd6_u3,
                                           &wt_cansig_voltage_cmd6_u4, &wt_cansig_voltage_cmd6_u5 };

int wt_canmsg_volt_encode(const wt_canbus *b, const wt_canmsg_volt *m, wt_e2e_tx *tx, wt_can_frame *f)
{
    if (!b || !m || !tx || !f || m->n != b->n) return -EINVAL;
    const int mask = (1 << b->n) - 1;
    int cl = 0;
    float u[WT_CANMSG_MAX_JOINTS] = { 0 };
    for (int j = 0; j < b->n; ++j) u[j] = m->u_V[j];
    memset(f->data, 0, sizeof f->data);
    const wt_can_db_msg *dm = &wt_can_db_msgs[b->volt_msg];
    if (b->volt_msg == WT_CAN_DB_VOLTAGE_CMD3) {
        struct wt_can_voltage_cmd3_t s;
        wt_can_voltage_cmd3_init(&s);
        s.arc_on = m->arc_on ? 1u : 0u;
        s.drive_enable = m->drive_enable ? 1u : 0u;
        s.brake = (uint8_t)(m->brake & mask);
        s.u0 = (int16_t)enc(volt3[0], u[0], &cl);
        s.u1 = (int16_t)enc(volt3[1], u[1], &cl);
        s.u2 = (int16_t)enc(volt3[2], u[2], &cl);
        if (wt_can_voltage_cmd3_pack(f->data, &s, dm->length) < 0) return -EINVAL;
    } else {
        struct wt_can_voltage_cmd6_t s;
        wt_can_voltage_cmd6_init(&s);
        s.arc_on = m->arc_on ? 1u : 0u;
        s.drive_enable = m->drive_enable ? 1u : 0u;
        s.brake = (uint8_t)(m->brake & mask);
        s.u0 = (int16_t)enc(volt6[0], u[0], &cl);
        s.u1 = (int16_t)enc(volt6[1], u[1], &cl);
        s.u2 = (int16_t)enc(volt6[2], u[2], &cl);
        s.u3 = (int16_t)enc(volt6[3], u[3], &cl);
        s.u4 = (int16_t)enc(volt6[4], u[4], &cl);
        s.u5 = (int16_t)enc(volt6[5], u[5], &cl);
        if (wt_can_voltage_cmd6_pack(f->data, &s, dm->length) < 0) return -EINVAL;
    }
    const int rc = finish(b, b->volt_msg, tx, f);
    return rc < 0 ? rc : cl;
}

int wt_canmsg_volt_decode(const wt_canbus *b, const wt_can_frame *f, wt_canmsg_volt *m)
{
    if (!b || !f || !m) return -EINVAL;
    const wt_can_db_msg *dm = &wt_can_db_msgs[b->volt_msg];
    if (f->id != dm->id || f->len != dm->length) return -EINVAL;
    memset(m, 0, sizeof *m);
    m->n = b->n;
    int16_t raw[WT_CANMSG_MAX_JOINTS] = { 0 };
    const wt_cansig *const *sig = volt6;
    if (b->volt_msg == WT_CAN_DB_VOLTAGE_CMD3) {
        struct wt_can_voltage_cmd3_t s;
        if (wt_can_voltage_cmd3_unpack(&s, f->data, f->len) < 0) return -EINVAL;
        m->arc_on = s.arc_on;
        m->drive_enable = s.drive_enable;
        m->brake = s.brake;
        raw[0] = s.u0; raw[1] = s.u1; raw[2] = s.u2;
        sig = volt3;
    } else {
        struct wt_can_voltage_cmd6_t s;
        if (wt_can_voltage_cmd6_unpack(&s, f->data, f->len) < 0) return -EINVAL;
        m->arc_on = s.arc_on;
        m->drive_enable = s.drive_enable;
        m->brake = s.brake;
        raw[0] = s.u0; raw[1] = s.u1; raw[2] = s.u2; raw[3] = s.u3; raw[4] = s.u4; raw[5] = s.u5;
    }
    int bad = 0;
    for (int j = 0; j < b->n; ++j) bad |= wt_cansig_decode_f32(sig[j], raw[j], &m->u_V[j]) != WT_OK;
    m->brake = (uint8_t)(m->brake & ((1 << b->n) - 1));
    return bad ? -ERANGE : 0;
}

int wt_canmsg_supcmd_encode(const wt_canbus *b, const wt_canmsg_supcmd *m, wt_e2e_tx *tx, wt_can_frame *f)
{
    if (!b || !m || !tx || !f) return -EINVAL;
    int cl = 0;
    struct wt_can_sup_cmd_t s;
    wt_can_sup_cmd_init(&s);
    s.command = (uint8_t)clamp_raw(&wt_cansig_sup_cmd_command, m->command, &cl);
    s.command_seq = m->seq;
    s.job_id = m->job_id;
    s.travel_speed = (uint16_t)enc(&wt_cansig_sup_cmd_travel_speed, m->speed_m_s, &cl);
    memset(f->data, 0, sizeof f->data);
    if (wt_can_sup_cmd_pack(f->data, &s, wt_can_db_msgs[WT_CAN_DB_SUP_CMD].length) < 0) return -EINVAL;
    const int rc = finish(b, WT_CAN_DB_SUP_CMD, tx, f);
    return rc < 0 ? rc : cl;
}

int wt_canmsg_supcmd_decode(const wt_can_frame *f, wt_canmsg_supcmd *m)
{
    if (!f || !m) return -EINVAL;
    const wt_can_db_msg *dm = &wt_can_db_msgs[WT_CAN_DB_SUP_CMD];
    if (f->id != dm->id || f->len != dm->length) return -EINVAL;
    struct wt_can_sup_cmd_t s;
    if (wt_can_sup_cmd_unpack(&s, f->data, f->len) < 0) return -EINVAL;
    m->command = s.command;
    m->seq = s.command_seq;
    m->job_id = s.job_id;
    float v = 0;
    int bad = wt_cansig_decode_f32(&wt_cansig_sup_cmd_travel_speed, s.travel_speed, &v) != WT_OK;
    bad |= s.command > WT_CANCMD_DISABLE;
    m->speed_m_s = v;
    return bad ? -ERANGE : 0;
}

int wt_canmsg_heartbeat_encode(const wt_canbus *b, const wt_canmsg_heartbeat *m, wt_e2e_tx *tx, wt_can_frame *f)
{
    if (!b || !m || !tx || !f) return -EINVAL;
    int cl = 0;
    struct wt_can_heartbeat_t s;
    wt_can_heartbeat_init(&s);
    s.state = (uint8_t)clamp_raw(&wt_cansig_heartbeat_state, m->state, &cl);
    s.command_ack = m->ack;
    s.job_id = m->job_id;
    s.fault_code = m->fault_code;
    s.arc_on = m->arc_on ? 1u : 0u;
    s.saturated = m->saturated ? 1u : 0u;
    s.comm_lost = m->comm_lost ? 1u : 0u;
    s.progress = (uint8_t)enc(&wt_cansig_heartbeat_progress, m->progress_pct, &cl);
    memset(f->data, 0, sizeof f->data);
    if (wt_can_heartbeat_pack(f->data, &s, wt_can_db_msgs[WT_CAN_DB_HEARTBEAT].length) < 0) return -EINVAL;
    const int rc = finish(b, WT_CAN_DB_HEARTBEAT, tx, f);
    return rc < 0 ? rc : cl;
}

int wt_canmsg_heartbeat_decode(const wt_can_frame *f, wt_canmsg_heartbeat *m)
{
    if (!f || !m) return -EINVAL;
    const wt_can_db_msg *dm = &wt_can_db_msgs[WT_CAN_DB_HEARTBEAT];
    if (f->id != dm->id || f->len != dm->length) return -EINVAL;
    struct wt_can_heartbeat_t s;
    if (wt_can_heartbeat_unpack(&s, f->data, f->len) < 0) return -EINVAL;
    m->state = s.state;
    m->ack = s.command_ack;
    m->job_id = s.job_id;
    m->fault_code = s.fault_code;
    m->arc_on = s.arc_on;
    m->saturated = s.saturated;
    m->comm_lost = s.comm_lost;
    float p = 0;
    int bad = wt_cansig_decode_f32(&wt_cansig_heartbeat_progress, s.progress, &p) != WT_OK;
    bad |= s.state > WT_CANSTATE_FAULT;
    m->progress_pct = p;
    return bad ? -ERANGE : 0;
}

int wt_canmsg_fault_encode(const wt_canbus *b, const wt_canmsg_fault *m, wt_e2e_tx *tx, wt_can_frame *f)
{
    if (!b || !m || !tx || !f) return -EINVAL;
    int cl = 0;
    struct wt_can_fault_t s;
    wt_can_fault_init(&s);
    s.joint = (uint8_t)clamp_raw(&wt_cansig_fault_joint, m->joint, &cl);
    s.code = m->code;
    s.error_register = m->error_register;
    s.detail = (uint32_t)clamp_raw(&wt_cansig_fault_detail, m->detail, &cl);
    memset(f->data, 0, sizeof f->data);
    if (wt_can_fault_pack(f->data, &s, wt_can_db_msgs[WT_CAN_DB_FAULT].length) < 0) return -EINVAL;
    const int rc = finish(b, WT_CAN_DB_FAULT, tx, f);
    return rc < 0 ? rc : cl;
}

int wt_canmsg_fault_decode(const wt_can_frame *f, wt_canmsg_fault *m)
{
    if (!f || !m) return -EINVAL;
    const wt_can_db_msg *dm = &wt_can_db_msgs[WT_CAN_DB_FAULT];
    if (f->id != dm->id || f->len != dm->length) return -EINVAL;
    struct wt_can_fault_t s;
    if (wt_can_fault_unpack(&s, f->data, f->len) < 0) return -EINVAL;
    m->joint = s.joint;
    m->code = s.code;
    m->error_register = s.error_register;
    m->detail = s.detail;
    return 0;
}

/* ---------------------------------------------------------------- job transfer */

/* the segment's bytes are signals D0..Dk of one byte each, consecutive in the generated struct */
_Static_assert(offsetof(struct wt_can_job_data_t, d3) - offsetof(struct wt_can_job_data_t, d0) == 3, "JobData D0..D3");
_Static_assert(offsetof(struct wt_can_job_data_fd_t, d19) - offsetof(struct wt_can_job_data_fd_t, d0) == 19,
               "JobDataFD D0..D19");

int wt_canmsg_jobdata_msg(const wt_canbus *b) { return b && b->fd ? WT_CAN_DB_JOB_DATA_FD : WT_CAN_DB_JOB_DATA; }
int wt_canmsg_jobdata_payload(const wt_canbus *b) { return b && b->fd ? 20 : 4; }

int wt_canmsg_jobdata_encode(const wt_canbus *b, const wt_canmsg_jobdata *m, wt_e2e_tx *tx, wt_can_frame *f)
{
    if (!b || !m || !tx || !f || m->job_id > 15) return -EINVAL;
    const int idx = wt_canmsg_jobdata_msg(b);
    memset(f->data, 0, sizeof f->data);
    int rc;
    if (b->fd) {
        struct wt_can_job_data_fd_t s;
        wt_can_job_data_fd_init(&s);
        s.job_id = m->job_id;
        s.segment = m->segment;
        memcpy(&s.d0, m->data, 20);
        rc = wt_can_job_data_fd_pack(f->data, &s, wt_can_db_msgs[idx].length);
    } else {
        struct wt_can_job_data_t s;
        wt_can_job_data_init(&s);
        s.job_id = m->job_id;
        s.segment = m->segment;
        memcpy(&s.d0, m->data, 4);
        rc = wt_can_job_data_pack(f->data, &s, wt_can_db_msgs[idx].length);
    }
    if (rc < 0) return -EINVAL;
    return finish(b, idx, tx, f);
}

int wt_canmsg_jobdata_decode(const wt_canbus *b, const wt_can_frame *f, wt_canmsg_jobdata *m)
{
    if (!b || !f || !m) return -EINVAL;
    const wt_can_db_msg *dm = &wt_can_db_msgs[wt_canmsg_jobdata_msg(b)];
    if (f->id != dm->id || f->len != dm->length) return -EINVAL;
    memset(m, 0, sizeof *m);
    if (b->fd) {
        struct wt_can_job_data_fd_t s;
        if (wt_can_job_data_fd_unpack(&s, f->data, f->len) < 0) return -EINVAL;
        m->job_id = s.job_id;
        m->segment = s.segment;
        memcpy(m->data, &s.d0, 20);
    } else {
        struct wt_can_job_data_t s;
        if (wt_can_job_data_unpack(&s, f->data, f->len) < 0) return -EINVAL;
        m->job_id = s.job_id;
        m->segment = s.segment;
        memcpy(m->data, &s.d0, 4);
    }
    return 0;
}

int wt_canmsg_joback_encode(const wt_canbus *b, const wt_canmsg_joback *m, wt_e2e_tx *tx, wt_can_frame *f)
{
    if (!b || !m || !tx || !f || m->job_id > 15) return -EINVAL;
    int cl = 0;
    struct wt_can_job_ack_t s;
    wt_can_job_ack_init(&s);
    s.job_id = m->job_id;
    s.next_segment = m->next_segment;
    s.status = (uint8_t)clamp_raw(&wt_cansig_job_ack_status, m->status, &cl);
    s.job_crc = m->job_crc24 & 0xFFFFFFu;
    memset(f->data, 0, sizeof f->data);
    if (wt_can_job_ack_pack(f->data, &s, wt_can_db_msgs[WT_CAN_DB_JOB_ACK].length) < 0) return -EINVAL;
    const int rc = finish(b, WT_CAN_DB_JOB_ACK, tx, f);
    return rc < 0 ? rc : cl;
}

int wt_canmsg_joback_decode(const wt_can_frame *f, wt_canmsg_joback *m)
{
    if (!f || !m) return -EINVAL;
    const wt_can_db_msg *dm = &wt_can_db_msgs[WT_CAN_DB_JOB_ACK];
    if (f->id != dm->id || f->len != dm->length) return -EINVAL;
    struct wt_can_job_ack_t s;
    if (wt_can_job_ack_unpack(&s, f->data, f->len) < 0) return -EINVAL;
    m->job_id = s.job_id;
    m->next_segment = s.next_segment;
    m->status = s.status;
    m->job_crc24 = s.job_crc;
    return s.status > WT_CANJOB_ABORTED ? -ERANGE : 0;
}

const char *wt_canmsg_fault_code_str(uint16_t code, char buf[8])
{
    switch (code) {
    case WT_CANFAULT_NONE: return "NO_ERROR";
    case WT_CANFAULT_GENERIC: return "GENERIC";
    case WT_CANFAULT_SOFTWARE: return "SOFTWARE";
    case WT_CANFAULT_PARAMETER: return "PARAMETER";
    case WT_CANFAULT_ENCODER: return "ENCODER";
    case WT_CANFAULT_CAN_OVERRUN: return "CAN_OVERRUN";
    case WT_CANFAULT_CAN_ERROR_PASSIVE: return "CAN_ERROR_PASSIVE";
    case WT_CANFAULT_HEARTBEAT_LOST: return "HEARTBEAT_LOST";
    case WT_CANFAULT_CAN_BUS_OFF: return "CAN_BUS_OFF";
    case WT_CANFAULT_PROTOCOL: return "PROTOCOL";
    case WT_CANFAULT_FOLLOWING_ERROR: return "FOLLOWING_ERROR";
    case WT_CANFAULT_DEVICE_SPECIFIC: return "DEVICE_SPECIFIC";
    default: break;
    }
    static const char hex[] = "0123456789ABCDEF";
    buf[0] = '0';
    buf[1] = 'x';
    for (int k = 0; k < 4; ++k) buf[2 + k] = hex[(code >> (12 - 4 * k)) & 0xF];
    buf[6] = '\0';
    return buf;
}
