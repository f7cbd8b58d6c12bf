/* wt_lcm_msg.c — plain structs <-> lcm-gen types <-> bytes. See wt_lcm_msg.h. */
#include "wt_lcm_msg.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lcmtypes/weldtrack_ctrl_cmd_t.h"
#include "lcmtypes/weldtrack_ctrl_status_t.h"
#include "lcmtypes/weldtrack_heartbeat_t.h"
#include "lcmtypes/weldtrack_joint_state_t.h"
#include "lcmtypes/weldtrack_motor_cmd_t.h"
#include "lcmtypes/weldtrack_setpoint_t.h"

#define NJ WT_LCM_MAX_JOINTS
#define LAYOUT_BYTES_BASE 0x1000000
#define LAYOUT_BYTES(max) (-(LAYOUT_BYTES_BASE + (max)))

/* ------------------------------------------------------------ wire layouts
 * The byte layout of each type after the 8-byte fingerprint, as LCM encodes
 * it (big-endian, fields in declaration order, fixed arrays inline, a string
 * as int32 length including the NUL, then the bytes and the NUL): a positive
 * entry is that many fixed bytes, a negative entry a string whose buffer
 * holds -entry bytes, LAYOUT_BYTES(max) an int32 count 0..max then that many
 * bytes (`int32_t n; byte b[n]`). wt_lcm_decode checks a message against its layout
 * before lcm-gen's decoder sees it, because that decoder trusts the string
 * lengths it reads (a hostile length makes it malloc and copy blindly). The
 * tables must follow the .lcm files; the round-trip tests fail otherwise. */
static const int layout_joint_state[] = {8 + 8 + 8 + 1 + 4 * NJ + 8 * NJ * 3 + 1 + 8 * 3 + 8, 0};
static const int layout_motor_cmd[] = {8 + 8 + 1 + 8 * NJ + NJ + NJ + 1, 0};
static const int layout_ctrl_cmd[] = {8 + 8 + 1, LAYOUT_BYTES(WT_LCM_JOB_MAX), 0};
static const int layout_ctrl_status[] = {
    8 + 8 + 1 + 1 + 4 + 1 + 8, -WT_LCM_REASON_MAX,
    8 + 3 * 8 + 8 + 8 + 4 + 24 + 1 + 24 + 8 + 8 + 1 + NJ + NJ + 1 + 8 + 8 + 8 + 8 + 6 * 8, 0};
static const int layout_setpoint[] = {8 * 4 + 1 + 1 + 1 + 8 + 8 * 3 * 10 + 8 + 8 + 4 + 8 + 8 + 8 + 1 + 3 * 8 * NJ + NJ, 0};
static const int layout_heartbeat[] = {8 + 8, -WT_LCM_SENDER_MAX, 4 + 4, 0};

static const int *const layouts[WT_LCM_KIND_COUNT] = {
    layout_joint_state, layout_motor_cmd, layout_ctrl_cmd,
    layout_ctrl_status, layout_setpoint, layout_heartbeat,
};

static const char *const channels[WT_LCM_KIND_COUNT] = {
    WT_LCM_CH_JOINT_STATE, WT_LCM_CH_MOTOR_CMD, WT_LCM_CH_CTRL_CMD,
    WT_LCM_CH_CTRL_STATUS, WT_LCM_CH_SETPOINT, WT_LCM_CH_HEARTBEAT,
};
static const char *const names[WT_LCM_KIND_COUNT] = {
    "joint_state", "motor_cmd", "ctrl_cmd", "ctrl_status", "setpoint", "heartbeat",
};
static const size_t sizes[WT_LCM_KIND_COUNT] = {
    sizeof(wt_lcm_joint_state), sizeof(wt_lcm_motor_cmd), sizeof(wt_lcm_ctrl_cmd),
    sizeof(wt_lcm_ctrl_status), sizeof(wt_lcm_setpoint), sizeof(wt_lcm_heartbeat),
};

static int kind_ok(wt_lcm_kind k) { return (int)k >= 0 && k < WT_LCM_KIND_COUNT; }

const char *wt_lcm_channel(wt_lcm_kind kind) { return kind_ok(kind) ? channels[kind] : NULL; }
const char *wt_lcm_kind_name(wt_lcm_kind kind) { return kind_ok(kind) ? names[kind] : "?"; }
size_t wt_lcm_msg_size(wt_lcm_kind kind) { return kind_ok(kind) ? sizes[kind] : 0; }

int wt_lcm_kind_of_channel(const char *channel)
{
    if (!channel) return -1;
    for (int k = 0; k < WT_LCM_KIND_COUNT; ++k)
        if (strcmp(channel, channels[k]) == 0) return k;
    return -1;
}

int64_t wt_lcm_fingerprint(wt_lcm_kind kind)
{
    switch (kind) {
    case WT_LCM_JOINT_STATE: return __weldtrack_joint_state_t_get_hash();
    case WT_LCM_MOTOR_CMD: return __weldtrack_motor_cmd_t_get_hash();
    case WT_LCM_CTRL_CMD: return __weldtrack_ctrl_cmd_t_get_hash();
    case WT_LCM_CTRL_STATUS: return __weldtrack_ctrl_status_t_get_hash();
    case WT_LCM_SETPOINT: return __weldtrack_setpoint_t_get_hash();
    case WT_LCM_HEARTBEAT: return __weldtrack_heartbeat_t_get_hash();
    default: return 0;
    }
}

/* Every plain struct starts with utime, seq (checked below), so the header
 * can be read through a common initial sequence. */
typedef struct {
    int64_t utime;
    int64_t seq;
} hdr;
#define HDR_OK(T) _Static_assert(offsetof(T, utime) == 0 && offsetof(T, seq) == sizeof(int64_t), #T)
HDR_OK(wt_lcm_joint_state);
HDR_OK(wt_lcm_motor_cmd);
HDR_OK(wt_lcm_ctrl_cmd);
HDR_OK(wt_lcm_ctrl_status);
HDR_OK(wt_lcm_setpoint);
HDR_OK(wt_lcm_heartbeat);

int64_t wt_lcm_msg_seq(wt_lcm_kind kind, const void *msg)
{
    int64_t v = 0;
    if (kind_ok(kind) && msg) memcpy(&v, (const char *)msg + offsetof(hdr, seq), sizeof v);
    return v;
}
int64_t wt_lcm_msg_utime(wt_lcm_kind kind, const void *msg)
{
    int64_t v = 0;
    if (kind_ok(kind) && msg) memcpy(&v, (const char *)msg + offsetof(hdr, utime), sizeof v);
    return v;
}
void wt_lcm_msg_set_seq(wt_lcm_kind kind, void *msg, int64_t seq)
{
    if (kind_ok(kind) && msg) memcpy((char *)msg + offsetof(hdr, seq), &seq, sizeof seq);
}

/* ------------------------------------------------------------ validity */
static int finite_n(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}
static int text_ok(const char *s, size_t cap) { return memchr(s, '\0', cap) != NULL; }
static int nj_ok(int n) { return n >= 0 && n <= NJ; }

static int i8_ok(int v) { return v >= -128 && v <= 127; }

int wt_lcm_validate(wt_lcm_kind kind, const void *msg)
{
    if (!msg) return -EINVAL;
    switch (kind) {
    case WT_LCM_JOINT_STATE: {
        const wt_lcm_joint_state *m = msg;
        if (!nj_ok(m->n_joints)) return -EINVAL;
        if (!finite_n(m->q, m->n_joints) || !finite_n(m->qd, m->n_joints) ||
            !finite_n(m->current_A, m->n_joints) || !finite_n(m->tool_force_N, 3) || !isfinite(m->normal_force_N))
            return -EINVAL;
        return 0;
    }
    case WT_LCM_MOTOR_CMD: {
        const wt_lcm_motor_cmd *m = msg;
        if (!nj_ok(m->n_joints) || !finite_n(m->voltage_V, m->n_joints)) return -EINVAL;
        return 0;
    }
    case WT_LCM_CTRL_CMD: {
        const wt_lcm_ctrl_cmd *m = msg;
        if (!i8_ok(m->cmd) || m->job_size < 0 || m->job_size > WT_LCM_JOB_MAX) return -EINVAL;
        return 0;
    }
    case WT_LCM_CTRL_STATUS: {
        const wt_lcm_ctrl_status *m = msg;
        if (!nj_ok(m->n_joints) || !i8_ok(m->state) || !i8_ok(m->phase) || !i8_ok(m->reason_joint)) return -EINVAL;
        if (!text_ok(m->reason_text, sizeof m->reason_text)) return -EINVAL;
        if (!finite_n(m->track_err_pos_m, 3) || !finite_n(m->track_err_rot_rad, 3)) return -EINVAL;
        const double v[] = {m->reason_value,     m->cycle_last_us,        m->cycle_max_us, m->cycle_p99_us,
                            m->travel_speed_mps, m->travel_speed_set_mps, m->seam_s_m,     m->seam_length_m,
                            m->force_N,          m->force_set_N};
        return finite_n(v, (int)(sizeof v / sizeof v[0])) ? 0 : -EINVAL;
    }
    case WT_LCM_SETPOINT: {
        const wt_lcm_setpoint *m = msg;
        if (!nj_ok(m->n_joints) || !i8_ok(m->state) || !i8_ok(m->phase)) return -EINVAL;
        const double *groups[] = {m->pos_des_m, m->rot_des_rad, m->vel_des_mps, m->omega_des_radps,
                                  m->pos_act_m, m->rot_act_rad, m->vel_act_mps, m->omega_act_radps,
                                  m->err_pos_m, m->err_rot_rad};
        for (size_t g = 0; g < sizeof groups / sizeof groups[0]; ++g)
            if (!finite_n(groups[g], 3)) return -EINVAL;
        if (!finite_n(m->q_est, m->n_joints) || !finite_n(m->qd_est, m->n_joints) ||
            !finite_n(m->voltage_V, m->n_joints))
            return -EINVAL;
        const double v[] = {m->s_m, m->travel_speed_mps, m->travel_speed_set_mps, m->exec_us, m->force_N,
                            m->force_set_N};
        return finite_n(v, (int)(sizeof v / sizeof v[0])) ? 0 : -EINVAL;
    }
    case WT_LCM_HEARTBEAT: {
        const wt_lcm_heartbeat *m = msg;
        return text_ok(m->sender, sizeof m->sender) ? 0 : -EINVAL;
    }
    default: return -EINVAL;
    }
}

/* ------------------------------------------------------------ encode */
/* Copy the first n entries, zero the rest (unused entries go out as 0). */
static void put_d(double *dst, const double *src, int n)
{
    for (int i = 0; i < NJ; ++i) dst[i] = i < n ? src[i] : 0.0;
}
static void put_b(int8_t *dst, const bool *src, int n)
{
    for (int i = 0; i < NJ; ++i) dst[i] = (int8_t)(i < n && src[i]);
}
static void put_i32(int32_t *dst, const int32_t *src, int n)
{
    for (int i = 0; i < NJ; ++i) dst[i] = i < n ? src[i] : 0;
}

/* lcm-gen's encoder writes from non-const char*; it does not modify. */
static char *unconst(const char *s) { return (char *)(uintptr_t)s; }

static int enc_result(int r) { return r < 0 ? -ENOSPC : r; }

int wt_lcm_encode(wt_lcm_kind kind, const void *msg, void *buf, size_t cap)
{
    if (!buf || wt_lcm_validate(kind, msg) != 0) return -EINVAL;
    const int maxlen = cap > (size_t)WT_LCM_MSG_MAX * 16 ? WT_LCM_MSG_MAX * 16 : (int)cap;
    switch (kind) {
    case WT_LCM_JOINT_STATE: {
        const wt_lcm_joint_state *m = msg;
        weldtrack_joint_state_t w;
        memset(&w, 0, sizeof w);
        w.utime = m->utime;
        w.seq = m->seq;
        w.cmd_seq = m->cmd_seq;
        w.n_joints = (int8_t)m->n_joints;
        put_i32(w.enc_counts, m->enc_counts, m->n_joints);
        put_d(w.q, m->q, m->n_joints);
        put_d(w.qd, m->qd, m->n_joints);
        put_d(w.current_A, m->current_A, m->n_joints);
        w.has_tool_force = (int8_t)m->has_tool_force;
        memcpy(w.tool_force_N, m->tool_force_N, sizeof w.tool_force_N);
        w.normal_force_N = m->normal_force_N;
        return enc_result(weldtrack_joint_state_t_encode(buf, 0, maxlen, &w));
    }
    case WT_LCM_MOTOR_CMD: {
        const wt_lcm_motor_cmd *m = msg;
        weldtrack_motor_cmd_t w;
        memset(&w, 0, sizeof w);
        w.utime = m->utime;
        w.seq = m->seq;
        w.n_joints = (int8_t)m->n_joints;
        put_d(w.voltage_V, m->voltage_V, m->n_joints);
        put_b(w.saturated, m->saturated, m->n_joints);
        put_b(w.brake, m->brake, m->n_joints);
        w.arc_on = (int8_t)m->arc_on;
        return enc_result(weldtrack_motor_cmd_t_encode(buf, 0, maxlen, &w));
    }
    case WT_LCM_CTRL_CMD: {
        const wt_lcm_ctrl_cmd *m = msg;
        weldtrack_ctrl_cmd_t w;
        memset(&w, 0, sizeof w);
        w.utime = m->utime;
        w.seq = m->seq;
        w.cmd = (int8_t)m->cmd;
        w.job_size = m->job_size;
        w.job = (uint8_t *)(uintptr_t)m->job;
        return enc_result(weldtrack_ctrl_cmd_t_encode(buf, 0, maxlen, &w));
    }
    case WT_LCM_CTRL_STATUS: {
        const wt_lcm_ctrl_status *m = msg;
        weldtrack_ctrl_status_t w;
        memset(&w, 0, sizeof w);
        w.utime = m->utime;
        w.seq = m->seq;
        w.state = (int8_t)m->state;
        w.phase = (int8_t)m->phase;
        w.reason = m->reason;
        w.reason_joint = (int8_t)m->reason_joint;
        w.reason_value = m->reason_value;
        w.reason_text = unconst(m->reason_text);
        w.last_cmd_seq = m->last_cmd_seq;
        w.cycle_last_us = m->cycle_last_us;
        w.cycle_max_us = m->cycle_max_us;
        w.cycle_p99_us = m->cycle_p99_us;
        w.deadline_misses = m->deadline_misses;
        w.cycles = m->cycles;
        w.ik_iterations = m->ik_iterations;
        memcpy(w.track_err_pos_m, m->track_err_pos_m, sizeof w.track_err_pos_m);
        w.has_orientation = (int8_t)m->has_orientation;
        memcpy(w.track_err_rot_rad, m->track_err_rot_rad, sizeof w.track_err_rot_rad);
        w.travel_speed_mps = m->travel_speed_mps;
        w.travel_speed_set_mps = m->travel_speed_set_mps;
        w.n_joints = (int8_t)m->n_joints;
        put_b(w.saturated, m->saturated, m->n_joints);
        put_b(w.brake, m->brake, m->n_joints);
        w.arc_on = (int8_t)m->arc_on;
        w.seam_s_m = m->seam_s_m;
        w.seam_length_m = m->seam_length_m;
        w.force_N = m->force_N;
        w.force_set_N = m->force_set_N;
        w.sensor_missing = m->sensor_missing;
        w.sensor_bad = m->sensor_bad;
        w.cmd_rejected = m->cmd_rejected;
        w.lockstep_timeouts = m->lockstep_timeouts;
        w.joint_state_lost = m->joint_state_lost;
        w.joint_state_stale = m->joint_state_stale;
        return enc_result(weldtrack_ctrl_status_t_encode(buf, 0, maxlen, &w));
    }
    case WT_LCM_SETPOINT: {
        const wt_lcm_setpoint *m = msg;
        weldtrack_setpoint_t w;
        memset(&w, 0, sizeof w);
        w.utime = m->utime;
        w.seq = m->seq;
        w.cycle = m->cycle;
        w.joint_state_seq = m->joint_state_seq;
        w.state = (int8_t)m->state;
        w.phase = (int8_t)m->phase;
        w.arc_on = (int8_t)m->arc_on;
        w.s_m = m->s_m;
#define CP3(f) memcpy(w.f, m->f, sizeof w.f)
        CP3(pos_des_m); CP3(rot_des_rad); CP3(vel_des_mps); CP3(omega_des_radps);
        CP3(pos_act_m); CP3(rot_act_rad); CP3(vel_act_mps); CP3(omega_act_radps);
        CP3(err_pos_m); CP3(err_rot_rad);
#undef CP3
        w.travel_speed_mps = m->travel_speed_mps;
        w.travel_speed_set_mps = m->travel_speed_set_mps;
        w.ik_iterations = m->ik_iterations;
        w.exec_us = m->exec_us;
        w.force_N = m->force_N;
        w.force_set_N = m->force_set_N;
        w.n_joints = (int8_t)m->n_joints;
        put_d(w.q_est, m->q_est, m->n_joints);
        put_d(w.qd_est, m->qd_est, m->n_joints);
        put_d(w.voltage_V, m->voltage_V, m->n_joints);
        put_b(w.saturated, m->saturated, m->n_joints);
        return enc_result(weldtrack_setpoint_t_encode(buf, 0, maxlen, &w));
    }
    case WT_LCM_HEARTBEAT: {
        const wt_lcm_heartbeat *m = msg;
        weldtrack_heartbeat_t w;
        memset(&w, 0, sizeof w);
        w.utime = m->utime;
        w.seq = m->seq;
        w.sender = unconst(m->sender);
        w.period_us = m->period_us;
        w.timeout_us = m->timeout_us;
        return enc_result(weldtrack_heartbeat_t_encode(buf, 0, maxlen, &w));
    }
    default: return -EINVAL;
    }
}

/* ------------------------------------------------------------ decode */
static int32_t be32(const unsigned char *p)
{
    return (int32_t)(((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3]);
}
static int64_t be64(const unsigned char *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
    return (int64_t)v;
}

/* The message matches its layout: fingerprint, exact length, every string's
 * length within 1..its buffer, NUL-terminated, no NUL inside. */
static int check_layout(wt_lcm_kind kind, const unsigned char *b, size_t len)
{
    if (len < 8 || be64(b) != wt_lcm_fingerprint(kind)) return -EBADMSG;
    size_t pos = 8;
    for (const int *e = layouts[kind]; *e != 0; ++e) {
        if (*e > 0) {
            if (len - pos < (size_t)*e) return -EBADMSG;
            pos += (size_t)*e;
        } else if (*e <= -LAYOUT_BYTES_BASE) {
            if (len - pos < 4) return -EBADMSG;
            const int32_t n = be32(b + pos);
            pos += 4;
            if (n < 0 || (size_t)n > len - pos) return -EBADMSG;
            if (n > -*e - LAYOUT_BYTES_BASE) return -EMSGSIZE;
            pos += (size_t)n;
        } else {
            if (len - pos < 4) return -EBADMSG;
            const int32_t n = be32(b + pos);
            pos += 4;
            if (n < 1 || (size_t)n > len - pos) return -EBADMSG;
            if (n > -*e) return -EMSGSIZE;
            if (b[pos + (size_t)n - 1] != '\0' || memchr(b + pos, '\0', (size_t)n - 1)) return -EBADMSG;
            pos += (size_t)n;
        }
    }
    return pos == len ? 0 : -EBADMSG;
}

/* Copy the first n entries (n clamped to 0..NJ; an out-of-range n fails
 * validation afterwards), zero the rest: unused entries are 0 on both sides. */
static void get_d(double *dst, const double *src, int n)
{
    for (int i = 0; i < NJ; ++i) dst[i] = i < n ? src[i] : 0.0;
}
static void get_b(bool *dst, const int8_t *src, int n)
{
    for (int i = 0; i < NJ; ++i) dst[i] = i < n && src[i] != 0;
}
static void get_i32(int32_t *dst, const int32_t *src, int n)
{
    for (int i = 0; i < NJ; ++i) dst[i] = i < n ? src[i] : 0;
}
static void get_s(char *dst, size_t cap, const char *src)
{
    /* check_layout guaranteed strlen(src) < cap */
    size_t n = strlen(src);
    if (n >= cap) n = cap - 1;
    memcpy(dst, src, n);
    memset(dst + n, 0, cap - n);
}

int wt_lcm_decode(wt_lcm_kind kind, const void *buf, size_t len, void *msg)
{
    if (!kind_ok(kind) || !buf || !msg) return -EINVAL;
    if (len > (size_t)WT_LCM_MSG_MAX) return -EBADMSG;
    int st = check_layout(kind, buf, len);
    if (st != 0) return st;
    const int n = (int)len;
    wt_lcm_any out; /* only this kind's part is used: ctrl_cmd's job makes the union large */
    memset(&out, 0, sizes[kind]);
    int r = -1;
    switch (kind) {
    case WT_LCM_JOINT_STATE: {
        weldtrack_joint_state_t w;
        memset(&w, 0, sizeof w);
        r = weldtrack_joint_state_t_decode(buf, 0, n, &w);
        wt_lcm_joint_state *m = &out.joint_state;
        m->utime = w.utime;
        m->seq = w.seq;
        m->cmd_seq = w.cmd_seq;
        m->n_joints = w.n_joints;
        get_i32(m->enc_counts, w.enc_counts, w.n_joints);
        get_d(m->q, w.q, w.n_joints);
        get_d(m->qd, w.qd, w.n_joints);
        get_d(m->current_A, w.current_A, w.n_joints);
        m->has_tool_force = w.has_tool_force != 0;
        memcpy(m->tool_force_N, w.tool_force_N, sizeof m->tool_force_N);
        m->normal_force_N = w.normal_force_N;
        break;
    }
    case WT_LCM_MOTOR_CMD: {
        weldtrack_motor_cmd_t w;
        memset(&w, 0, sizeof w);
        r = weldtrack_motor_cmd_t_decode(buf, 0, n, &w);
        wt_lcm_motor_cmd *m = &out.motor_cmd;
        m->utime = w.utime;
        m->seq = w.seq;
        m->n_joints = w.n_joints;
        get_d(m->voltage_V, w.voltage_V, w.n_joints);
        get_b(m->saturated, w.saturated, w.n_joints);
        get_b(m->brake, w.brake, w.n_joints);
        m->arc_on = w.arc_on != 0;
        break;
    }
    case WT_LCM_CTRL_CMD: {
        weldtrack_ctrl_cmd_t w;
        memset(&w, 0, sizeof w);
        r = weldtrack_ctrl_cmd_t_decode(buf, 0, n, &w);
        if (r >= 0 && w.job_size > 0 && !w.job) r = -ENOMEM;
        if (r >= 0) {
            wt_lcm_ctrl_cmd *m = &out.ctrl_cmd;
            m->utime = w.utime;
            m->seq = w.seq;
            m->cmd = w.cmd;
            m->job_size = w.job_size; /* check_layout: 0..WT_LCM_JOB_MAX */
            if (w.job_size > 0) memcpy(m->job, w.job, (size_t)w.job_size);
        }
        free(w.job);
        break;
    }
    case WT_LCM_CTRL_STATUS: {
        weldtrack_ctrl_status_t w;
        memset(&w, 0, sizeof w);
        r = weldtrack_ctrl_status_t_decode(buf, 0, n, &w);
        if (r >= 0 && !w.reason_text) r = -ENOMEM;
        if (r >= 0) {
            wt_lcm_ctrl_status *m = &out.ctrl_status;
            m->utime = w.utime;
            m->seq = w.seq;
            m->state = w.state;
            m->phase = w.phase;
            m->reason = w.reason;
            m->reason_joint = w.reason_joint;
            m->reason_value = w.reason_value;
            get_s(m->reason_text, sizeof m->reason_text, w.reason_text);
            m->last_cmd_seq = w.last_cmd_seq;
            m->cycle_last_us = w.cycle_last_us;
            m->cycle_max_us = w.cycle_max_us;
            m->cycle_p99_us = w.cycle_p99_us;
            m->deadline_misses = w.deadline_misses;
            m->cycles = w.cycles;
            m->ik_iterations = w.ik_iterations;
            memcpy(m->track_err_pos_m, w.track_err_pos_m, sizeof m->track_err_pos_m);
            m->has_orientation = w.has_orientation != 0;
            memcpy(m->track_err_rot_rad, w.track_err_rot_rad, sizeof m->track_err_rot_rad);
            m->travel_speed_mps = w.travel_speed_mps;
            m->travel_speed_set_mps = w.travel_speed_set_mps;
            m->n_joints = w.n_joints;
            get_b(m->saturated, w.saturated, w.n_joints);
            get_b(m->brake, w.brake, w.n_joints);
            m->arc_on = w.arc_on != 0;
            m->seam_s_m = w.seam_s_m;
            m->seam_length_m = w.seam_length_m;
            m->force_N = w.force_N;
            m->force_set_N = w.force_set_N;
            m->sensor_missing = w.sensor_missing;
            m->sensor_bad = w.sensor_bad;
            m->cmd_rejected = w.cmd_rejected;
            m->lockstep_timeouts = w.lockstep_timeouts;
            m->joint_state_lost = w.joint_state_lost;
            m->joint_state_stale = w.joint_state_stale;
        }
        free(w.reason_text);
        break;
    }
    case WT_LCM_SETPOINT: {
        weldtrack_setpoint_t w;
        memset(&w, 0, sizeof w);
        r = weldtrack_setpoint_t_decode(buf, 0, n, &w);
        wt_lcm_setpoint *m = &out.setpoint;
        m->utime = w.utime;
        m->seq = w.seq;
        m->cycle = w.cycle;
        m->joint_state_seq = w.joint_state_seq;
        m->state = w.state;
        m->phase = w.phase;
        m->arc_on = w.arc_on != 0;
        m->s_m = w.s_m;
#define CP3(f) memcpy(m->f, w.f, sizeof m->f)
        CP3(pos_des_m); CP3(rot_des_rad); CP3(vel_des_mps); CP3(omega_des_radps);
        CP3(pos_act_m); CP3(rot_act_rad); CP3(vel_act_mps); CP3(omega_act_radps);
        CP3(err_pos_m); CP3(err_rot_rad);
#undef CP3
        m->travel_speed_mps = w.travel_speed_mps;
        m->travel_speed_set_mps = w.travel_speed_set_mps;
        m->ik_iterations = w.ik_iterations;
        m->exec_us = w.exec_us;
        m->force_N = w.force_N;
        m->force_set_N = w.force_set_N;
        m->n_joints = w.n_joints;
        get_d(m->q_est, w.q_est, w.n_joints);
        get_d(m->qd_est, w.qd_est, w.n_joints);
        get_d(m->voltage_V, w.voltage_V, w.n_joints);
        get_b(m->saturated, w.saturated, w.n_joints);
        break;
    }
    case WT_LCM_HEARTBEAT: {
        weldtrack_heartbeat_t w;
        memset(&w, 0, sizeof w);
        r = weldtrack_heartbeat_t_decode(buf, 0, n, &w);
        if (r >= 0 && !w.sender) r = -ENOMEM;
        if (r >= 0) {
            wt_lcm_heartbeat *m = &out.heartbeat;
            m->utime = w.utime;
            m->seq = w.seq;
            get_s(m->sender, sizeof m->sender, w.sender);
            m->period_us = w.period_us;
            m->timeout_us = w.timeout_us;
        }
        free(w.sender);
        break;
    }
    default: return -EINVAL;
    }
    if (r == -ENOMEM) return -ENOMEM;
    if (r != n) return -EBADMSG;
    if (wt_lcm_validate(kind, &out) != 0) return -EINVAL;
    memcpy(msg, &out, sizes[kind]);
    return 0;
}
