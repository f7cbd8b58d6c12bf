/* wt_jobmsg.c — the job message codec (wt_jobmsg.h). The sections are the
 * table `sections` below; a section of fields is its row table. */
#include "wt_jobmsg.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* ------------------------------------------------------------------ bytes */

static void put16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}
static void put32(uint8_t *p, uint32_t v)
{
    put16(p, v);
    put16(p + 2, v >> 16);
}
static uint32_t get16(const uint8_t *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8; }
static uint32_t get32(const uint8_t *p) { return get16(p) | get16(p + 2) << 16; }

uint32_t wt_crc32(uint32_t crc, const uint8_t *p, size_t n)
{
    /* reflected 0x04C11DB7, a nibble at a time */
    static const uint32_t t[16] = { 0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
                                    0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
                                    0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu };
    crc = ~crc;
    for (size_t i = 0; i < n; ++i) {
        crc ^= p[i];
        crc = (crc >> 4) ^ t[crc & 15u];
        crc = (crc >> 4) ^ t[crc & 15u];
    }
    return ~crc;
}

/* ------------------------------------------------------------------ fields */

typedef enum { T_F32 = 0, T_F64, T_U8, T_I8, T_INT_U8, T_U32_U8 } ftype; /* T_INT_U8: a C int/enum sent as a u8;
                                                                         T_U32_U8: a uint32_t sent as a u8 */

typedef struct {
    ftype type;
    const char *name;
    size_t off;           /* in wt_jobmsg */
    double lo, hi, def;   /* accepted range (inclusive) and the value when a sender did not send it */
} field_t;

static size_t wire_size(ftype t) { return t == T_F32 ? 4u : t == T_F64 ? 8u : 1u; }

#define J(member) offsetof(wt_jobmsg, job.member)
#define DEG85 1.4835298641951802 /* 85°: the torch angles' bound (wt_torch.h) */

static const field_t travel_rows[] = {
    { T_F32, "v_m_s", J(travel.v_m_s), 1e-6, 2.0, 0.01 },
    { T_F32, "a_m_s2", J(travel.a_m_s2), 1e-6, 100.0, 0.1 },
    { T_F32, "j_m_s3", J(travel.j_m_s3), 1e-6, 1e4, 1.0 },
    { T_F32, "overlap_m", J(overlap_m), 0.0, 10.0, 0.0 },
};
static const field_t torch_rows[] = {
    { T_F32, "work_rad", J(torch.work_rad), -DEG85, DEG85, 0.0 },
    { T_F32, "travel_rad", J(torch.travel_rad), -DEG85, DEG85, 0.0 },
    { T_INT_U8, "bisect", J(torch.bisect), 0, 1, 0 },
};
/* wide sanity bounds on the wire; the weave's own check (wt_weave_check,
 * inside wt_ctl_check_job) judges the values at START */
static const field_t weave_rows[] = {
    { T_INT_U8, "shape", J(weave.shape), 0, WT_WEAVE_SHAPE_COUNT - 1, 0 },
    { T_F32, "amplitude_m", J(weave.amplitude_m), 0.0, 1.0, 0.0 },
    { T_F32, "freq_hz", J(weave.freq_hz), 0.0, 1000.0, 0.0 },
    { T_F32, "length_m", J(weave.length_m), 0.0, 10.0, 0.0 },
    { T_F32, "height_m", J(weave.height_m), -1.0, 1.0, 0.0 },
    { T_F32, "bias_m", J(weave.bias_m), -1.0, 1.0, 0.0 },
    { T_F32, "dwell_left", J(weave.dwell_left), 0.0, 100.0, 0.0 },
    { T_F32, "dwell_centre", J(weave.dwell_centre), 0.0, 100.0, 0.0 },
    { T_F32, "dwell_right", J(weave.dwell_right), 0.0, 100.0, 0.0 },
    { T_F32, "round", J(weave.round), 0.0, 0.5, 0.0 },
    { T_F32, "ramp_m", J(weave.ramp_m), 0.0, 100.0, 0.0 },
};
static const field_t force_rows[] = {
    { T_U8, "force_mode", J(force_mode), 0, 1, 0 },
    { T_F32, "N_pr_N", J(contact.N_pr_N), 0.0, 1000.0, 40.0 },
    { T_F32, "v_pr_m_s", J(contact.v_pr_m_s), 0.0, 2.0, 0.01 },
    { T_F32, "lambda_per_s", J(contact.lambda_per_s), -1e4, 0.0, -20.0 },
    { T_F32, "gamma_per_s", J(contact.gamma_per_s), -1e4, 0.0, -10.0 },
    { T_F32, "N_max_N", J(contact.N_max_N), 0.0, 1e4, 200.0 },
    { T_F32, "qd_band", J(contact.qd_band), 0.0, 10.0, 0.001 },
    { T_F32, "delay_periods", J(contact.delay_periods), 0.0, 10.0, 1.0 },
    { T_F32, "band_ref_m_s", J(contact.band_ref_m_s), 0.0, 1.0, 1e-4 },
    { T_I8, "dir", J(contact.dir), -1, 1, 1 },
    { T_U8, "model_ee", J(contact.model_ee), 0, 1, 1 },
    { T_U8, "coulomb_ref", J(contact.coulomb_ref), 0, 1, 0 },
    { T_F32, "standoff_m", J(standoff_m), 0.0, 1.0, 0.005 },
    { T_F32, "clearance_m", J(clearance_m), 0.0, 1.0, 0.03 },
};
#define QROW(k) { T_F32, "q_start", J(q_start[k]), -1e3, 1e3, 0.0 }
static const field_t qstart_rows[] = {
    { T_U8, "has_q_start", J(has_q_start), 0, 1, 0 }, QROW(0), QROW(1), QROW(2), QROW(3), QROW(4), QROW(5),
};
/* seam tracking (firmware/wt_corr.h): the calibrated mount (rows 0..2 of
 * the 4x4) and the settings; wide sanity bounds, wt_corr_cfg_check judges */
#define MROW(k) { T_F32, "mount", J(seamtrack.mount[k]), -10.0, 10.0, (k) % 5 == 0 ? 1.0 : 0.0 }
static const field_t seamtrack_rows[] = {
    { T_U8, "enabled", J(seamtrack.enabled), 0, 1, 0 },
    { T_U8, "seek", J(seamtrack.seek), 0, 1, 1 },
    MROW(0), MROW(1), MROW(2), MROW(3), MROW(4), MROW(5), MROW(6), MROW(7), MROW(8), MROW(9), MROW(10), MROW(11),
    { T_F32, "lookahead_m", J(seamtrack.lookahead_m), 1e-4, 0.2, 0.03 },
    { T_F32, "latency_s", J(seamtrack.latency_s), 0.0, 0.2, 0.01 },
    { T_F32, "rate_hz", J(seamtrack.rate_hz), 1.0, 2000.0, 200.0 },
    { T_F32, "bin_m", J(seamtrack.bin_m), 1e-4, 1e-2, 1e-3 },
    { T_F32, "window_m", J(seamtrack.window_m), 1e-4, 0.05, 6e-3 },
    { T_F32, "max_corr_m", J(seamtrack.max_corr_m), 1e-6, 0.05, 0.01 },
    { T_F32, "max_dev_m", J(seamtrack.max_dev_m), 1e-6, 0.1, 0.015 },
    { T_F32, "max_rate_m_s", J(seamtrack.max_rate_m_s), 1e-6, 1.0, 0.02 },
    { T_F32, "lost_after_m", J(seamtrack.lost_after_m), 1e-4, 1.0, 0.01 },
    { T_F32, "watchdog_s", J(seamtrack.watchdog_s), 1e-3, 10.0, 0.035 },
    { T_F32, "min_quality", J(seamtrack.min_quality), 0.0, 0.999, 0.2 },
    { T_F32, "seek_speed_m_s", J(seamtrack.seek_speed_m_s), 1e-4, 1.0, 0.02 },
};
#define PROW(k) { T_F64, "place", offsetof(wt_jobmsg, place[k]), -1e4, 1e4, (k) % 5 == 0 ? 1.0 : 0.0 }
static const field_t place_rows[] = { PROW(0), PROW(1), PROW(2), PROW(3), PROW(4),  PROW(5),
                                      PROW(6), PROW(7), PROW(8), PROW(9), PROW(10), PROW(11) };
#define SROW(k)                                                                                                       \
    { T_F32, "t0_s", J(scale.w[k].t0_s), 0.0, 1e6, 0.0 }, { T_F32, "ramp_s", J(scale.w[k].ramp_s), 0.0, 1e4, 0.0 },   \
        { T_F32, "hold_s", J(scale.w[k].hold_s), 0.0, 1e6, 0.0 }, { T_F32, "rate", J(scale.w[k].rate), 0.0, 1.0, 1.0 }
static const field_t scale_rows[] = {
    { T_U32_U8, "n", J(scale.n), 0, WT_TRAVEL_MAX_WIN, 0 },
    SROW(0), SROW(1), SROW(2),  SROW(3),  SROW(4),  SROW(5),  SROW(6),  SROW(7),
    SROW(8), SROW(9), SROW(10), SROW(11), SROW(12), SROW(13), SROW(14), SROW(15),
};
_Static_assert(WT_TRAVEL_MAX_WIN == 16, "SCALE carries 16 windows: add rows");
#undef J

_Static_assert(WT_MAX_JOINTS == 6, "Q_START carries 6 joints: add rows");

static void put_field(const field_t *f, const wt_jobmsg *m, uint8_t *p)
{
    const uint8_t *src = (const uint8_t *)m + f->off;
    switch (f->type) {
    case T_F32: { uint32_t u; memcpy(&u, src, 4); put32(p, u); break; }
    case T_F64: { uint64_t u; memcpy(&u, src, 8); put32(p, (uint32_t)u); put32(p + 4, (uint32_t)(u >> 32)); break; }
    case T_U8: case T_I8: p[0] = src[0]; break;
    case T_INT_U8: { int v; memcpy(&v, src, sizeof v); p[0] = (uint8_t)v; break; }
    case T_U32_U8: { uint32_t v; memcpy(&v, src, sizeof v); p[0] = (uint8_t)v; break; }
    }
}

/* The value of a field on the wire, as a double (for the range check). */
static double wire_value(const field_t *f, const uint8_t *p)
{
    switch (f->type) {
    case T_F32: { const uint32_t u = get32(p); float v; memcpy(&v, &u, 4); return (double)v; }
    case T_F64: { const uint64_t u = (uint64_t)get32(p) | (uint64_t)get32(p + 4) << 32; double v; memcpy(&v, &u, 8); return v; }
    case T_I8: return (double)(int8_t)p[0];
    default: return (double)p[0];
    }
}

static void set_field(const field_t *f, wt_jobmsg *m, double v)
{
    uint8_t *dst = (uint8_t *)m + f->off;
    switch (f->type) {
    case T_F32: { const float x = (float)v; memcpy(dst, &x, 4); break; }
    case T_F64: memcpy(dst, &v, 8); break;
    case T_U8: dst[0] = (uint8_t)v; break;
    case T_I8: { const int8_t x = (int8_t)v; memcpy(dst, &x, 1); break; }
    case T_INT_U8: { const int x = (int)v; memcpy(dst, &x, sizeof x); break; }
    case T_U32_U8: { const uint32_t x = (uint32_t)v; memcpy(dst, &x, sizeof x); break; }
    }
}

static int in_range(double v, double lo, double hi) { return v == v && v >= lo && v <= hi; }

/* ------------------------------------------------------------------ sections */

typedef struct section section_t;
struct section {
    uint8_t id;
    const char *name;
    const field_t *rows; /* NULL: the codec functions */
    uint8_t nrows;
    int (*present)(const wt_jobmsg *m);                                    /* NULL: always sent */
    int (*enc)(const wt_jobmsg *m, uint8_t *p, size_t cap);
    int (*dec)(const section_t *s, const uint8_t *p, size_t n, wt_jobmsg *m, wt_jobmsg_err *e);
};

static int err(wt_jobmsg_err *e, int code, const char *what, const char *section, const char *field, double v)
{
    if (e) {
        e->what = what;
        e->section = section;
        e->field = field;
        e->value = v;
    }
    return code;
}

static int seam_enc(const wt_jobmsg *m, uint8_t *p, size_t cap)
{
    if (m->seam_len > cap) return -ENOSPC;
    memcpy(p, m->seam_text, m->seam_len);
    return (int)m->seam_len;
}

static int seam_dec(const section_t *s, const uint8_t *p, size_t n, wt_jobmsg *m, wt_jobmsg_err *e)
{
    if (n == 0 || n > (size_t)WT_JOBMSG_SEAM_MAX) return err(e, -EBADMSG, "seam text empty or too long", s->name, NULL, (double)n);
    for (size_t i = 0; i < n; ++i)
        if (p[i] == 0) return err(e, -EBADMSG, "NUL byte in the seam text", s->name, NULL, (double)i);
    m->seam_text = (const char *)p;
    m->seam_len = n;
    return 0;
}

static int rows_dec(const section_t *s, const uint8_t *p, size_t n, wt_jobmsg *m, wt_jobmsg_err *e)
{
    size_t at = 0;
    for (unsigned i = 0; i < s->nrows; ++i) {
        const field_t *f = &s->rows[i];
        double v = f->def; /* an older sender's shorter section: the default */
        if (at + wire_size(f->type) <= n) {
            v = wire_value(f, p + at);
            at += wire_size(f->type);
            if (!in_range(v, f->lo, f->hi)) return err(e, -ERANGE, "value out of range", s->name, f->name, v);
        } else if (at < n) {
            return err(e, -EBADMSG, "a field cut short", s->name, f->name, 0);
        }
        set_field(f, m, v);
    }
    return 0; /* bytes beyond the known rows: a newer sender's fields, skipped */
}

static int place_dec(const section_t *s, const uint8_t *p, size_t n, wt_jobmsg *m, wt_jobmsg_err *e)
{
    const int rc = rows_dec(s, p, n, m, e);
    m->has_place = rc == 0;
    return rc;
}

/* POINTS: the header, seg_span0, then the spans' 32 floats each */
#define PTS_HEAD 34u /* u32 nspans, u32 nseg, u8 outward, u8 planar, f32 normal[3], f32 plane_n[3] */

static void put_f32s(uint8_t *p, const float *v, unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        uint32_t u;
        memcpy(&u, &v[i], 4);
        put32(p + 4u * i, u);
    }
}
static int get_f32s(const uint8_t *p, float *v, unsigned n)
{
    int finite = 1;
    for (unsigned i = 0; i < n; ++i) {
        const uint32_t u = get32(p + 4u * i);
        memcpy(&v[i], &u, 4);
        finite &= (u & 0x7F800000u) != 0x7F800000u;
    }
    return finite;
}

_Static_assert(sizeof(wt_spline_span_f32) == WT_JOBMSG_SPAN_BYTES, "a span is 32 floats, in order");

static int points_enc(const wt_jobmsg *m, uint8_t *p, size_t cap)
{
    const wt_jobmsg_points *q = &m->points;
    if (!q->spans || q->nspans == 0 || q->nspans > WT_JOBMSG_POINTS_MAX_SPANS || q->nseg == 0 || q->nseg > WT_SEAM_MAX_SEG)
        return -EINVAL;
    const size_t n = PTS_HEAD + 4u * q->nseg + (size_t)WT_JOBMSG_SPAN_BYTES * q->nspans;
    if (n > cap) return -ENOSPC;
    put32(p, q->nspans);
    put32(p + 4, q->nseg);
    p[8] = q->outward;
    p[9] = q->planar;
    put_f32s(p + 10, q->normal, 3);
    put_f32s(p + 22, q->plane_n, 3);
    for (uint32_t k = 0; k < q->nseg; ++k) put32(p + PTS_HEAD + 4u * k, q->seg_span0[k]);
    uint8_t *sp = p + PTS_HEAD + 4u * q->nseg;
    for (uint32_t i = 0; i < q->nspans; ++i)
        put_f32s(sp + (size_t)WT_JOBMSG_SPAN_BYTES * i, (const float *)(const void *)&q->spans[i], WT_JOBMSG_SPAN_BYTES / 4);
    return (int)n;
}

static int points_dec(const section_t *s, const uint8_t *p, size_t n, wt_jobmsg *m, wt_jobmsg_err *e)
{
    wt_jobmsg_points *q = &m->points;
    if (n < PTS_HEAD) return err(e, -EBADMSG, "a field cut short", s->name, "nspans", 0);
    q->nspans = get32(p);
    q->nseg = get32(p + 4);
    if (q->nspans == 0 || q->nspans > WT_JOBMSG_POINTS_MAX_SPANS)
        return err(e, -ERANGE, "value out of range", s->name, "nspans", q->nspans);
    if (q->nseg == 0 || q->nseg > WT_SEAM_MAX_SEG) return err(e, -ERANGE, "value out of range", s->name, "nseg", q->nseg);
    if (n != PTS_HEAD + 4u * q->nseg + (size_t)WT_JOBMSG_SPAN_BYTES * q->nspans)
        return err(e, -EBADMSG, "length disagrees with nspans and nseg", s->name, NULL, (double)n);
    q->outward = p[8];
    q->planar = p[9];
    if (q->outward > 1 || q->planar > 1) return err(e, -ERANGE, "value out of range", s->name, q->outward > 1 ? "outward" : "planar", 2);
    if (!get_f32s(p + 10, q->normal, 3) || !get_f32s(p + 22, q->plane_n, 3))
        return err(e, -ERANGE, "value out of range", s->name, "normal", NAN);
    for (uint32_t k = 0; k < q->nseg; ++k) {
        q->seg_span0[k] = get32(p + PTS_HEAD + 4u * k);
        if (k == 0 ? q->seg_span0[0] != 0 : q->seg_span0[k] <= q->seg_span0[k - 1] || q->seg_span0[k] >= q->nspans)
            return err(e, -ERANGE, "value out of range", s->name, "seg_span0", q->seg_span0[k]);
    }
    q->wire = p + PTS_HEAD + 4u * q->nseg;
    q->spans = NULL;
    float v[WT_JOBMSG_SPAN_BYTES / 4];
    for (uint32_t i = 0; i < q->nspans; ++i)
        if (!get_f32s(q->wire + (size_t)WT_JOBMSG_SPAN_BYTES * i, v, WT_JOBMSG_SPAN_BYTES / 4))
            return err(e, -ERANGE, "value out of range", s->name, "span", i);
    m->has_points = 1;
    return 0;
}

void wt_jobmsg_points_span(const wt_jobmsg *m, uint32_t i, wt_spline_span_f32 *out)
{
    get_f32s(m->points.wire + (size_t)WT_JOBMSG_SPAN_BYTES * i, (float *)(void *)out, WT_JOBMSG_SPAN_BYTES / 4);
}

/* SEAMTRACK: the rows, and the mount's last row (not sent) */
static int seamtrack_dec(const section_t *s, const uint8_t *p, size_t n, wt_jobmsg *m, wt_jobmsg_err *e)
{
    const int rc = rows_dec(s, p, n, m, e);
    float *M = m->job.seamtrack.mount;
    M[12] = M[13] = M[14] = 0.0f;
    M[15] = 1.0f;
    return rc;
}

/* SPIN: u32 n, f32 spin_rad, f32 ds_m, n f32 control points */
static int spin_enc(const wt_jobmsg *m, uint8_t *p, size_t cap)
{
    const wt_spin_profile_f32 *sp = &m->job.spin;
    if (wt_spin_check_f32(sp) != WT_OK) return -EINVAL;
    const size_t n = (size_t)WT_JOBMSG_SPIN_HEAD + 4u * (size_t)sp->n;
    if (n > cap) return -ENOSPC;
    put32(p, sp->n);
    put_f32s(p + 4, &sp->spin_rad, 1);
    put_f32s(p + 8, &sp->ds_m, 1);
    if (sp->n) put_f32s(p + WT_JOBMSG_SPIN_HEAD, sp->ctrl_rad, sp->n);
    return (int)n;
}

static int spin_dec(const section_t *s, const uint8_t *p, size_t n, wt_jobmsg *m, wt_jobmsg_err *e)
{
    wt_spin_profile_f32 *sp = &m->job.spin;
    if (n < (size_t)WT_JOBMSG_SPIN_HEAD) return err(e, -EBADMSG, "a field cut short", s->name, "n", 0);
    sp->n = get32(p);
    if (sp->n > (uint32_t)WT_SPIN_MAX_CTRL || (sp->n > 0u && sp->n < 4u)) return err(e, -ERANGE, "value out of range", s->name, "n", sp->n);
    if (n != (size_t)WT_JOBMSG_SPIN_HEAD + 4u * (size_t)sp->n)
        return err(e, -EBADMSG, "length disagrees with n", s->name, NULL, (double)n);
    if (!get_f32s(p + 4, &sp->spin_rad, 1) || !(fabsf(sp->spin_rad) <= 12.566371f))
        return err(e, -ERANGE, "value out of range", s->name, "spin_rad", sp->spin_rad);
    if (!get_f32s(p + 8, &sp->ds_m, 1) || (sp->n > 0u && !(sp->ds_m > 0.0f)))
        return err(e, -ERANGE, "value out of range", s->name, "ds_m", sp->ds_m);
    float v;
    for (uint32_t i = 0; i < sp->n; ++i)
        if (!get_f32s(p + (size_t)WT_JOBMSG_SPIN_HEAD + 4u * i, &v, 1)) return err(e, -ERANGE, "value out of range", s->name, "ctrl_rad", i);
    sp->ctrl_rad = NULL;
    m->spin_wire = p + WT_JOBMSG_SPIN_HEAD;
    return 0;
}

void wt_jobmsg_spin_ctrl(const wt_jobmsg *m, float out[])
{
    if (m->job.spin.n) get_f32s(m->spin_wire, out, m->job.spin.n);
}

static int spin_present(const wt_jobmsg *m) { return wt_spin_active_f32(&m->job.spin); }
static int place_present(const wt_jobmsg *m) { return m->has_place != 0; }
static int points_present(const wt_jobmsg *m) { return m->has_points != 0; }
static int force_present(const wt_jobmsg *m) { return m->job.force_mode != 0; }
static int qstart_present(const wt_jobmsg *m) { return m->job.has_q_start != 0; }
static int seamtrack_present(const wt_jobmsg *m) { return m->job.seamtrack.enabled != 0; }
static int scale_present(const wt_jobmsg *m) { return m->job.scale.n != 0; }

#define ROWS(t) t, (uint8_t)(sizeof t / sizeof t[0])
static const section_t sections[] = {
    { WT_JOBSEC_SEAM_SPEC, "SEAM_SPEC", NULL, 0, NULL, seam_enc, seam_dec },
    { WT_JOBSEC_PLACE, "PLACE", ROWS(place_rows), place_present, NULL, place_dec },
    { WT_JOBSEC_TRAVEL, "TRAVEL", ROWS(travel_rows), NULL, NULL, rows_dec },
    { WT_JOBSEC_TORCH, "TORCH", ROWS(torch_rows), NULL, NULL, rows_dec },
    { WT_JOBSEC_WEAVE, "WEAVE", ROWS(weave_rows), NULL, NULL, rows_dec },
    { WT_JOBSEC_FORCE, "FORCE", ROWS(force_rows), force_present, NULL, rows_dec },
    { WT_JOBSEC_Q_START, "Q_START", ROWS(qstart_rows), qstart_present, NULL, rows_dec },
    { WT_JOBSEC_POINTS, "POINTS", NULL, 0, points_present, points_enc, points_dec },
    { WT_JOBSEC_SEAMTRACK, "SEAMTRACK", ROWS(seamtrack_rows), seamtrack_present, NULL, seamtrack_dec },
    { WT_JOBSEC_SPIN, "SPIN", NULL, 0, spin_present, spin_enc, spin_dec },
    { WT_JOBSEC_SCALE, "SCALE", ROWS(scale_rows), scale_present, NULL, rows_dec },
};
#define NSEC (sizeof sections / sizeof sections[0])
/* sent as REQUIRED: every section but the start solution (a controller
 * without it solves cold at START) */
static uint8_t sec_flags(const section_t *s) { return (uint8_t)(s->id == WT_JOBSEC_Q_START ? 0u : WT_JOBSEC_REQUIRED); }
/* absent on decode: PLACE (the receiver places the seam), FORCE (no force
 * mode), Q_START (no start solution), POINTS (the seam text says it all),
 * SEAMTRACK (no seam tracking), SCALE (the time law as planned) */
static int sec_optional(const section_t *s) { return s->present != NULL; }

const char *wt_jobsec_name(int id)
{
    for (size_t i = 0; i < NSEC; ++i)
        if (sections[i].id == id) return sections[i].name;
    return "?";
}

/* ------------------------------------------------------------------ encode */

static int section_enc(const section_t *s, const wt_jobmsg *m, uint8_t *p, size_t cap)
{
    if (cap < 4) return -ENOSPC;
    int n = 0;
    if (s->enc) {
        n = s->enc(m, p + 4, cap - 4);
        if (n < 0) return n;
    } else {
        for (unsigned i = 0; i < s->nrows; ++i) {
            const size_t w = wire_size(s->rows[i].type);
            if ((size_t)n + w > cap - 4) return -ENOSPC;
            put_field(&s->rows[i], m, p + 4 + n);
            n += (int)w;
        }
    }
    p[0] = s->id;
    p[1] = sec_flags(s);
    put16(p + 2, (uint32_t)n);
    return n + 4;
}

int wt_jobmsg_encode(const wt_jobmsg *m, uint8_t *buf, size_t cap)
{
    if (!m || !buf || !m->seam_text || m->seam_len == 0 || m->seam_len > (size_t)WT_JOBMSG_SEAM_MAX) return -EINVAL;
    if (cap < 12) return -ENOSPC;
    size_t at = 8;
    for (size_t i = 0; i < NSEC; ++i) {
        if (sections[i].present && !sections[i].present(m)) continue;
        const int n = section_enc(&sections[i], m, buf + at, cap - 4 - at);
        if (n < 0) return n;
        at += (size_t)n;
    }
    buf[0] = 'W';
    buf[1] = 'J';
    buf[2] = WT_JOBMSG_VERSION;
    buf[3] = 0;
    put32(buf + 4, (uint32_t)(at + 4));
    put32(buf + at, wt_crc32(0, buf, at));
    return (int)(at + 4);
}

/* ------------------------------------------------------------------ decode */

uint32_t wt_jobmsg_peek_length(const uint8_t *buf, size_t len)
{
    if (!buf || len < 8 || buf[0] != 'W' || buf[1] != 'J') return 0;
    return get32(buf + 4);
}

static const section_t *find_section(uint8_t id)
{
    for (size_t i = 0; i < NSEC; ++i)
        if (sections[i].id == id) return &sections[i];
    return NULL;
}

/* Absent sections: their fields' defaults; then the required ones must have come. */
static int absent_sections(unsigned seen, wt_jobmsg *m, wt_jobmsg_err *e)
{
    for (size_t i = 0; i < NSEC; ++i) {
        const section_t *s = &sections[i];
        if (seen >> i & 1u) continue;
        if (!sec_optional(s)) return err(e, -EBADMSG, "a required section is missing", s->name, NULL, 0);
        rows_dec(s, NULL, 0, m, NULL);
    }
    return 0;
}

int wt_jobmsg_decode(const uint8_t *buf, size_t len, wt_jobmsg *m, wt_jobmsg_err *e)
{
    if (!buf || !m) return err(e, -EINVAL, "no message", NULL, NULL, 0);
    if (len < 12 || buf[0] != 'W' || buf[1] != 'J') return err(e, -EBADMSG, "not a job message", NULL, NULL, 0);
    if (buf[2] != WT_JOBMSG_VERSION) return err(e, -EBADMSG, "unknown version", NULL, NULL, buf[2]);
    if (get32(buf + 4) != len) return err(e, -EBADMSG, "length mismatch", NULL, NULL, (double)get32(buf + 4));
    if (wt_crc32(0, buf, len - 4) != get32(buf + len - 4)) return err(e, -EILSEQ, "CRC mismatch", NULL, NULL, 0);
    memset(m, 0, sizeof *m); /* an absent SPIN: no spin */
    unsigned seen = 0;
    for (size_t at = 8; at < len - 4;) {
        if (at + 4 > len - 4) return err(e, -EBADMSG, "a section header cut short", NULL, NULL, (double)at);
        const uint8_t id = buf[at], flags = buf[at + 1];
        const size_t n = get16(buf + at + 2);
        if (at + 4 + n > len - 4) return err(e, -EBADMSG, "a section beyond the message", wt_jobsec_name(id), NULL, (double)n);
        const section_t *s = find_section(id);
        if (!s && (flags & WT_JOBSEC_REQUIRED)) return err(e, -EBADMSG, "an unknown required section", NULL, NULL, id);
        if (s) {
            const unsigned bit = 1u << (unsigned)(s - sections);
            if (seen & bit) return err(e, -EBADMSG, "a section twice", s->name, NULL, 0);
            seen |= bit;
            const int rc = s->dec(s, buf + at + 4, n, m, e);
            if (rc < 0) return rc;
        }
        at += 4 + n;
    }
    const int rc = absent_sections(seen, m, e);
    if (rc < 0) return rc;
    if (m->has_points && !m->has_place) return err(e, -EBADMSG, "POINTS without PLACE", "POINTS", NULL, 0);
    m->place[15] = 1.0; /* row 3 of the placement */
    m->job.seam = NULL;
    return 0;
}
