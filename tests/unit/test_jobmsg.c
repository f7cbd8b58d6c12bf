/* The job message codec (proto/common/wt_jobmsg.h): the CRC's check value,
 * a round trip of every field bit for bit, every single-bit corruption of a
 * message refused (CRC), every field out of range refused naming its
 * section and field, the framing rules (unknown optional sections skipped,
 * unknown required ones refused, a missing or repeated section, a section
 * beyond the end, truncation at every length), compatibility both ways (a
 * longer section from a newer sender, a shorter one from an older sender
 * gets the defaults), and buffers too small. A `points` seam travels as
 * its fitted table (POINTS): the table bit for bit, its counts and numbers
 * checked; and a host job fitted from a file, encoded, the file deleted,
 * decoded on the "controller's" side evaluates to the same seam. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "job.h"
#include "robotfile.h"
#include "seam_points.h"
#include "wt_jobmsg.h"

static const char SEAM[] = "saddle R=0.1 r=0.05 angle=45";

/* A job with every field set to something distinct. */
static void sample(wt_jobmsg *m)
{
    memset(m, 0, sizeof *m);
    m->seam_text = SEAM;
    m->seam_len = strlen(SEAM);
    for (int i = 0; i < 16; ++i) m->place[i] = i < 12 ? 0.125 * i - 0.5 : (i == 15 ? 1.0 : 0.0);
    m->has_place = 1;
    wt_job *j = &m->job;
    j->travel.v_m_s = 0.012f;
    j->travel.a_m_s2 = 0.15f;
    j->travel.j_m_s3 = 1.5f;
    j->overlap_m = 0.004f;
    j->torch.work_rad = 0.7853982f;
    j->torch.travel_rad = -0.1745329f;
    j->torch.bisect = 1;
    j->weave.shape = WT_WEAVE_SINE;
    j->weave.amplitude_m = 0.002f;
    j->weave.freq_hz = 2.0f;
    j->weave.height_m = -0.0005f;
    j->weave.bias_m = 0.0003f;
    j->weave.dwell_left = 0.05f;
    j->weave.dwell_centre = 0.01f;
    j->weave.dwell_right = 0.06f;
    j->weave.round = 0.3f;
    j->weave.ramp_m = 0.02f;
    j->force_mode = 1;
    wt_contact_params_default(&j->contact);
    j->contact.N_pr_N = 37.5f;
    j->contact.dir = -1;
    j->contact.coulomb_ref = 1;
    j->standoff_m = 0.006f;
    j->clearance_m = 0.031f;
    j->has_q_start = 1;
    for (int k = 0; k < WT_MAX_JOINTS; ++k) j->q_start[k] = 0.1f * (float)k - 0.2f;
    /* seam tracking: every setting away from its default */
    wt_corr_cfg_default(&j->seamtrack, 0.025f, 0.03f, 250.0f);
    const float M[16] = { 0, -1, 0, 0.025f, 1, 0, 0, 0.001f, 0, 0, 1, -0.09f, 0, 0, 0, 1 };
    memcpy(j->seamtrack.mount, M, sizeof M);
    j->seamtrack.seek = 0;
    j->seamtrack.bin_m = 5e-4f;
    j->seamtrack.window_m = 8e-3f;
    j->seamtrack.max_corr_m = 4e-3f;
    j->seamtrack.max_dev_m = 7e-3f;
    j->seamtrack.max_rate_m_s = 0.03f;
    j->seamtrack.lost_after_m = 0.015f;
    j->seamtrack.min_quality = 0.3f;
    j->seamtrack.seek_speed_m_s = 0.015f;
    j->scale.n = 2; /* two slowed stretches (host/plan.h) */
    j->scale.w[0] = (wt_travel_window_f32){ 1.25f, 0.08f, 0.5f, 0.73f };
    j->scale.w[1] = (wt_travel_window_f32){ 4.0f, 0.05f, 0.0f, 0.9f };
}

static int encode(const wt_jobmsg *m, uint8_t *buf)
{
    const int n = wt_jobmsg_encode(m, buf, WT_JOBMSG_MAX);
    assert_true(n > 12);
    return n;
}

/* Recompute the CRC after a deliberate change (tests of the checks behind it). */
static void fix_crc(uint8_t *buf, int n)
{
    const uint32_t c = wt_crc32(0, buf, (size_t)n - 4);
    for (int i = 0; i < 4; ++i) buf[n - 4 + i] = (uint8_t)(c >> (8 * i));
}

/* The byte offset of section id in an encoded message, -1 if absent. */
static int find(const uint8_t *buf, int n, int id)
{
    for (int at = 8; at < n - 4; at += 4 + (buf[at + 2] | buf[at + 3] << 8))
        if (buf[at] == id) return at;
    return -1;
}

static void test_crc_check_value(void **state)
{
    (void)state;
    assert_int_equal(wt_crc32(0, (const uint8_t *)"123456789", 9), 0xCBF43926u);
    /* chainable */
    assert_int_equal(wt_crc32(wt_crc32(0, (const uint8_t *)"1234", 4), (const uint8_t *)"56789", 5), 0xCBF43926u);
}

static void test_round_trip(void **state)
{
    (void)state;
    wt_jobmsg m, d;
    sample(&m);
    uint8_t buf[WT_JOBMSG_MAX];
    const int n = encode(&m, buf);
    assert_int_equal(wt_jobmsg_peek_length(buf, 8), (uint32_t)n);
    wt_jobmsg_err e;
    assert_int_equal(wt_jobmsg_decode(buf, (size_t)n, &d, &e), 0);
    assert_int_equal(d.seam_len, m.seam_len);
    assert_memory_equal(d.seam_text, SEAM, m.seam_len);
    assert_memory_equal(d.place, m.place, sizeof m.place);
    assert_int_equal(d.has_place, 1);
    assert_null(d.job.seam);
    /* every job field bit for bit (the seam pointer aside) */
    wt_job a = m.job, b = d.job;
    a.seam = b.seam = NULL;
    assert_memory_equal(&a.travel, &b.travel, sizeof a.travel);
    assert_true(a.overlap_m == b.overlap_m);
    assert_memory_equal(&a.torch, &b.torch, sizeof a.torch);
    assert_memory_equal(&a.weave, &b.weave, sizeof a.weave);
    assert_int_equal(a.force_mode, b.force_mode);
    assert_memory_equal(&a.contact, &b.contact, sizeof a.contact);
    assert_true(a.standoff_m == b.standoff_m && a.clearance_m == b.clearance_m);
    assert_int_equal(b.has_q_start, 1);
    assert_memory_equal(a.q_start, b.q_start, sizeof a.q_start);
    assert_memory_equal(&a.seamtrack, &b.seamtrack, sizeof a.seamtrack); /* SEAMTRACK, the mount's last row too */
    assert_int_equal(wt_corr_cfg_check(&b.seamtrack), WT_OK);
    assert_int_equal(b.scale.n, 2);
    assert_memory_equal(&a.scale, &b.scale, sizeof a.scale);
}

static void test_optional_sections_absent(void **state)
{
    (void)state;
    wt_jobmsg m, d;
    sample(&m);
    m.job.force_mode = 0;
    m.job.has_q_start = 0;
    m.job.scale.n = 0;
    m.has_place = 0;
    m.job.seamtrack.enabled = 0;
    uint8_t buf[WT_JOBMSG_MAX];
    const int n = encode(&m, buf);
    assert_int_equal(find(buf, n, WT_JOBSEC_SEAMTRACK), -1);
    assert_int_equal(find(buf, n, WT_JOBSEC_SCALE), -1);
    assert_int_equal(find(buf, n, WT_JOBSEC_PLACE), -1);
    assert_int_equal(find(buf, n, WT_JOBSEC_FORCE), -1);
    assert_int_equal(find(buf, n, WT_JOBSEC_Q_START), -1);
    assert_int_equal(wt_jobmsg_decode(buf, (size_t)n, &d, NULL), 0);
    assert_int_equal(d.job.force_mode, 0);
    assert_int_equal(d.job.has_q_start, 0);
    assert_int_equal(d.has_place, 0);
    assert_true(d.place[0] == 1.0 && d.place[5] == 1.0 && d.place[10] == 1.0 && d.place[3] == 0.0);
    assert_true(d.job.contact.N_pr_N == 40.0f && d.job.standoff_m == 0.005f); /* the rows' defaults */
    assert_int_equal(d.job.seamtrack.enabled, 0);
}

static void test_every_bit_flip_refused(void **state)
{
    (void)state;
    wt_jobmsg m, d;
    sample(&m);
    uint8_t buf[WT_JOBMSG_MAX];
    const int n = encode(&m, buf);
    int refused = 0;
    for (int i = 0; i < n; ++i)
        for (int b = 0; b < 8; ++b) {
            buf[i] ^= (uint8_t)(1u << b);
            const int rc = wt_jobmsg_decode(buf, (size_t)n, &d, NULL);
            refused += rc == -EILSEQ || rc == -EBADMSG;
            buf[i] ^= (uint8_t)(1u << b);
        }
    assert_int_equal(refused, 8 * n); /* none decodes */
}

static void test_truncated_refused(void **state)
{
    (void)state;
    wt_jobmsg m, d;
    sample(&m);
    uint8_t buf[WT_JOBMSG_MAX];
    const int n = encode(&m, buf);
    for (int len = 0; len < n; ++len) assert_true(wt_jobmsg_decode(buf, (size_t)len, &d, NULL) < 0);
    assert_int_equal(wt_jobmsg_decode(buf, (size_t)n, &d, NULL), 0);
}

/* Every field of every row section, out of range (or NaN): refused naming it. */
static void test_ranges(void **state)
{
    (void)state;
    wt_jobmsg m, d;
    sample(&m);
    uint8_t buf[WT_JOBMSG_MAX];
    const int n = encode(&m, buf);
    const int at = find(buf, n, WT_JOBSEC_TRAVEL);
    assert_true(at > 0);
    const float bad[] = { 0.0f, -1.0f, 2.5f, NAN, INFINITY };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        uint8_t c[WT_JOBMSG_MAX];
        memcpy(c, buf, (size_t)n);
        memcpy(c + at + 4, &bad[k], 4); /* v_m_s, little-endian host */
        fix_crc(c, n);
        wt_jobmsg_err e;
        assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -ERANGE);
        assert_string_equal(e.section, "TRAVEL");
        assert_string_equal(e.field, "v_m_s");
    }
    /* the weave shape, a byte */
    const int w = find(buf, n, WT_JOBSEC_WEAVE);
    assert_true(w > 0);
    uint8_t c[WT_JOBMSG_MAX];
    memcpy(c, buf, (size_t)n);
    c[w + 4] = WT_WEAVE_SHAPE_COUNT;
    fix_crc(c, n);
    wt_jobmsg_err e;
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -ERANGE);
    assert_string_equal(e.field, "shape");
    /* the torch angle beyond 85° */
    const int t = find(buf, n, WT_JOBSEC_TORCH);
    assert_true(t > 0);
    memcpy(c, buf, (size_t)n);
    const float big = 1.5f;
    memcpy(c + t + 4, &big, 4);
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -ERANGE);
    assert_string_equal(e.field, "work_rad");
    /* the seam sensor's look-ahead (after enabled, seek and the mount's 12) */
    const int st = find(buf, n, WT_JOBSEC_SEAMTRACK);
    assert_true(st > 0);
    memcpy(c, buf, (size_t)n);
    const float far = 0.5f;
    memcpy(c + st + 4 + 2 + 12 * 4, &far, 4);
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -ERANGE);
    assert_string_equal(e.section, "SEAMTRACK");
    assert_string_equal(e.field, "lookahead_m");
    /* the speed scaling: more windows than the firmware holds, a rate above 1 */
    const int sc = find(buf, n, WT_JOBSEC_SCALE);
    assert_true(sc > 0);
    memcpy(c, buf, (size_t)n);
    c[sc + 4] = WT_TRAVEL_MAX_WIN + 1;
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -ERANGE);
    assert_string_equal(e.section, "SCALE");
    assert_string_equal(e.field, "n");
    memcpy(c, buf, (size_t)n);
    const float fast = 1.5f;
    memcpy(c + sc + 4 + 1 + 12, &fast, 4); /* window 0's rate: after n, t0_s, ramp_s, hold_s */
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -ERANGE);
    assert_string_equal(e.field, "rate");
}

/* Append a section (id, flags, payload) before the CRC. */
static int append(uint8_t *buf, int n, uint8_t id, uint8_t flags, const uint8_t *p, uint16_t len)
{
    const int at = n - 4;
    buf[at] = id;
    buf[at + 1] = flags;
    buf[at + 2] = (uint8_t)len;
    buf[at + 3] = (uint8_t)(len >> 8);
    memcpy(buf + at + 4, p, len);
    n += 4 + len;
    buf[4] = (uint8_t)n;
    buf[5] = (uint8_t)(n >> 8);
    buf[6] = buf[7] = 0;
    fix_crc(buf, n);
    return n;
}

static void test_framing(void **state)
{
    (void)state;
    wt_jobmsg m, d;
    sample(&m);
    uint8_t buf[WT_JOBMSG_MAX], c[WT_JOBMSG_MAX];
    const int n = encode(&m, buf);
    const uint8_t junk[5] = { 1, 2, 3, 4, 5 };
    wt_jobmsg_err e;
    /* an unknown optional section (a newer sender's): skipped */
    memcpy(c, buf, (size_t)n);
    int k = append(c, n, 200, 0, junk, 5);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)k, &d, &e), 0);
    /* an unknown required one: refused */
    memcpy(c, buf, (size_t)n);
    k = append(c, n, 200, WT_JOBSEC_REQUIRED, junk, 5);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)k, &d, &e), -EBADMSG);
    /* a known section twice */
    memcpy(c, buf, (size_t)n);
    const float v = 0.01f;
    k = append(c, n, WT_JOBSEC_TRAVEL, WT_JOBSEC_REQUIRED, (const uint8_t *)&v, 4);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)k, &d, &e), -EBADMSG);
    assert_string_equal(e.section, "TRAVEL");
    /* a required section missing: turn TRAVEL into an unknown optional id */
    memcpy(c, buf, (size_t)n);
    const int at_travel = find(c, n, WT_JOBSEC_TRAVEL);
    assert_true(at_travel > 0);
    c[at_travel] = 201;
    c[at_travel + 1] = 0;
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -EBADMSG);
    assert_string_equal(e.section, "TRAVEL");
    /* a section longer than the message */
    memcpy(c, buf, (size_t)n);
    const int at_torch = find(c, n, WT_JOBSEC_TORCH);
    assert_true(at_torch > 0);
    c[at_torch + 2] = 0xFF;
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -EBADMSG);
    /* the wrong version, the wrong length */
    memcpy(c, buf, (size_t)n);
    c[2] = WT_JOBMSG_VERSION + 1;
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -EBADMSG);
    assert_int_equal(wt_jobmsg_decode(buf, (size_t)n + 1, &d, &e), -EBADMSG);
    /* a NUL in the seam text */
    memcpy(c, buf, (size_t)n);
    const int at_seam = find(c, n, WT_JOBSEC_SEAM_SPEC);
    assert_true(at_seam > 0);
    c[at_seam + 6] = 0;
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -EBADMSG);
}

/* Compatibility: a TRAVEL section with one more field (a newer sender) and
 * a TORCH section without its last field (an older one). */
static void test_compatibility(void **state)
{
    (void)state;
    wt_jobmsg m, d;
    sample(&m);
    uint8_t buf[WT_JOBMSG_MAX], c[WT_JOBMSG_MAX];
    const int n = encode(&m, buf);
    /* rebuild the message with TRAVEL 4 bytes longer */
    const int at = find(buf, n, WT_JOBSEC_TRAVEL);
    const int len = buf[at + 2] | buf[at + 3] << 8;
    memcpy(c, buf, (size_t)(at + 4 + len));
    const float extra = 123.0f;
    memcpy(c + at + 4 + len, &extra, 4);
    memcpy(c + at + 8 + len, buf + at + 4 + len, (size_t)(n - (at + 4 + len)));
    c[at + 2] = (uint8_t)(len + 4);
    const int k = n + 4;
    c[4] = (uint8_t)k;
    c[5] = (uint8_t)(k >> 8);
    fix_crc(c, k);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)k, &d, NULL), 0);
    assert_true(d.job.travel.v_m_s == m.job.travel.v_m_s && d.job.overlap_m == m.job.overlap_m);
    /* TORCH without its bisect byte: the default (0) */
    const int t = find(buf, n, WT_JOBSEC_TORCH);
    const int tl = buf[t + 2];
    memcpy(c, buf, (size_t)(t + 4 + tl - 1));
    memcpy(c + t + 4 + tl - 1, buf + t + 4 + tl, (size_t)(n - (t + 4 + tl)));
    c[t + 2] = (uint8_t)(tl - 1);
    c[4] = (uint8_t)(n - 1);
    c[5] = (uint8_t)((n - 1) >> 8);
    fix_crc(c, n - 1);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n - 1, &d, NULL), 0);
    assert_int_equal(d.job.torch.bisect, 0);
    assert_true(d.job.torch.work_rad == m.job.torch.work_rad);
}

static void test_encode_errors(void **state)
{
    (void)state;
    wt_jobmsg m;
    sample(&m);
    uint8_t buf[WT_JOBMSG_MAX];
    const int n = encode(&m, buf);
    for (int cap = 0; cap < n; ++cap) assert_true(wt_jobmsg_encode(&m, buf, (size_t)cap) < 0);
    assert_int_equal(wt_jobmsg_encode(&m, buf, (size_t)n), n);
    m.seam_len = 0;
    assert_int_equal(wt_jobmsg_encode(&m, buf, sizeof buf), -EINVAL);
    m.seam_len = WT_JOBMSG_SEAM_MAX + 1;
    assert_int_equal(wt_jobmsg_encode(&m, buf, sizeof buf), -EINVAL);
    assert_int_equal(wt_jobmsg_encode(NULL, buf, sizeof buf), -EINVAL);
}

/* A POINTS section of n spans, deterministic numbers. */
static wt_spline_span_f32 SPANS[WT_JOBMSG_POINTS_MAX_SPANS + 1];
static void sample_points(wt_jobmsg *m, uint32_t n)
{
    sample(m);
    m->has_points = 1;
    wt_jobmsg_points *q = &m->points;
    q->nspans = n;
    q->nseg = n >= 3 ? 3 : 1;
    q->seg_span0[0] = 0;
    if (q->nseg == 3) { q->seg_span0[1] = 1; q->seg_span0[2] = n - 1; }
    q->outward = 1;
    q->planar = 0;
    q->normal[2] = 1.0f;
    q->plane_n[1] = -1.0f;
    for (uint32_t i = 0; i < n; ++i) {
        float *f = (float *)(void *)&SPANS[i];
        for (int k = 0; k < 32; ++k) f[k] = (float)(i + 1) * 0.001f + (float)k * 1e-5f;
    }
    q->spans = SPANS;
}

static void test_points_round_trip(void **state)
{
    (void)state;
    static wt_jobmsg m, d;
    static uint8_t buf[WT_JOBMSG_MAX];
    for (uint32_t n = 1; n <= WT_JOBMSG_POINTS_MAX_SPANS; n += WT_JOBMSG_POINTS_MAX_SPANS - 1) {
        sample_points(&m, n);
        const int len = encode(&m, buf);
        assert_true(find(buf, len, WT_JOBSEC_POINTS) > 0);
        assert_int_equal(wt_jobmsg_decode(buf, (size_t)len, &d, NULL), 0);
        assert_int_equal(d.has_points, 1);
        assert_int_equal(d.points.nspans, n);
        assert_int_equal(d.points.nseg, m.points.nseg);
        assert_memory_equal(d.points.seg_span0, m.points.seg_span0, m.points.nseg * sizeof(uint32_t));
        assert_int_equal(d.points.outward, 1);
        assert_memory_equal(d.points.normal, m.points.normal, sizeof m.points.normal);
        assert_memory_equal(d.points.plane_n, m.points.plane_n, sizeof m.points.plane_n);
        for (uint32_t i = 0; i < n; ++i) {
            wt_spline_span_f32 sp;
            wt_jobmsg_points_span(&d, i, &sp);
            assert_memory_equal(&sp, &SPANS[i], sizeof sp);
        }
    }
    /* the largest fits the bound the header promises */
    assert_true(encode(&m, buf) <= WT_JOBMSG_MAX);
}

static void test_points_refused(void **state)
{
    (void)state;
    static wt_jobmsg m, d;
    static uint8_t buf[WT_JOBMSG_MAX];
    wt_jobmsg_err e;
    sample_points(&m, 5);
    /* encode: counts out of bounds */
    m.points.nspans = WT_JOBMSG_POINTS_MAX_SPANS + 1;
    assert_int_equal(wt_jobmsg_encode(&m, buf, sizeof buf), -EINVAL);
    m.points.nspans = 5;
    m.points.nseg = 0;
    assert_int_equal(wt_jobmsg_encode(&m, buf, sizeof buf), -EINVAL);
    m.points.nseg = 3;
    const int n = encode(&m, buf);
    const int at = find(buf, n, WT_JOBSEC_POINTS) + 4;
    static uint8_t c[WT_JOBMSG_MAX];
    /* nspans, nseg, seg_span0 (not 0 first, not increasing, beyond the table), a NaN span, a NaN normal */
    const struct { int off; uint8_t v; const char *field; int rc; } bad[] = {
        { 0, 0, "nspans", -ERANGE },         { 4, 0, "nseg", -ERANGE },     { 4, 64, "nseg", -ERANGE },
        { 34, 1, "seg_span0", -ERANGE },     { 38, 0, "seg_span0", -ERANGE }, { 42, 5, "seg_span0", -ERANGE },
        { 8, 2, "outward", -ERANGE },        { 13, 0xFF, "normal", -ERANGE },
        { 34 + 12 + 128 * 2 + 3, 0x7F, "span", -ERANGE },
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        memcpy(c, buf, (size_t)n);
        c[at + bad[k].off] = bad[k].v;
        if (bad[k].off == 13) c[at + 12] = 0xC0; /* the float's exponent all ones: NaN */
        if (bad[k].field[0] == 's' && bad[k].field[1] == 'p') c[at + bad[k].off - 1] = 0xC0;
        fix_crc(c, n);
        memset(&e, 0, sizeof e);
        assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), bad[k].rc);
        assert_string_equal(e.section, "POINTS");
        assert_string_equal(e.field, bad[k].field);
    }
    /* nspans that disagrees with the section's length */
    memcpy(c, buf, (size_t)n);
    c[at] = 4;
    fix_crc(c, n);
    assert_int_equal(wt_jobmsg_decode(c, (size_t)n, &d, &e), -EBADMSG);
    /* POINTS needs PLACE */
    m.has_place = 0;
    const int n2 = encode(&m, buf);
    assert_int_equal(wt_jobmsg_decode(buf, (size_t)n2, &d, &e), -EBADMSG);
    assert_string_equal(e.what, "POINTS without PLACE");
}

/* A points seam fitted from a file on the sender; the receiver has only the
 * message (the file is gone) and evaluates the same seam. */
static void test_points_host_job(void **state)
{
    (void)state;
    char path[] = "/tmp/test_jobmsg_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    for (int i = 0; i <= 200; ++i) { /* a helix, R 0.05 m, pitch 0.02 m, two turns */
        const double ph = 4.0 * M_PI * i / 200.0;
        fprintf(f, "%.12f,%.12f,%.12f\n", 0.05 * cos(ph), 0.02 / (2 * M_PI) * ph, 0.05 * sin(ph));
    }
    fclose(f);
    char spec[128], err[1200];
    snprintf(spec, sizeof spec, "points file=%s normal=outward origin=0.4,0,0.3", path);
    wt_robot_desc d;
    assert_int_equal(wt_robot_preset("ur5", &d, err, sizeof err), 0);
    wt_job_args a;
    memset(&a, 0, sizeof a);
    a.seam_spec = spec;
    a.torch_spec = "work=10 travel=-5";
    a.speed_m_s = 0.01;
    static wt_host_job tx, rx;
    assert_int_equal(wt_host_job_prepare(&tx, &d, &a, err, sizeof err), 0);
    assert_non_null(tx.spec.points);
    static uint8_t buf[WT_JOBMSG_MAX];
    const int n = wt_host_job_encode(&tx, buf, sizeof buf, err, sizeof err);
    assert_true(n > 0);
    assert_true(find(buf, n, WT_JOBSEC_POINTS) > 0);
    assert_int_equal(unlink(path), 0); /* the controller has no file */
    assert_int_equal(wt_host_job_from_msg(&rx, &d, buf, (size_t)n, err, sizeof err), 0);
    assert_string_equal(rx.spec.kind, "points");
    assert_int_equal(rx.spec.def32.u.points.nspans, tx.spec.def32.u.points.nspans);
    assert_true(rx.length_m == tx.length_m);
    assert_true(rx.job.torch.work_rad == tx.job.torch.work_rad && rx.job.torch.travel_rad == tx.job.torch.travel_rad);
    for (int k = 0; k <= 50; ++k) {
        const float s = (float)(tx.length_m * k / 50.0);
        wt_seam_point_f32 p, q;
        assert_int_equal(wt_seam_eval_f32(&tx.seam, s, &p), WT_OK);
        assert_int_equal(wt_seam_eval_f32(&rx.seam, s, &q), WT_OK);
        assert_memory_equal(p.p_m, q.p_m, sizeof p.p_m); /* the same table, the same float arithmetic */
        assert_memory_equal(p.t, q.t, sizeof p.t);
        assert_memory_equal(p.ns, q.ns, sizeof p.ns);
    }
    wt_host_job_free(&tx);
    wt_host_job_free(&rx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc_check_value),  cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_optional_sections_absent), cmocka_unit_test(test_every_bit_flip_refused),
        cmocka_unit_test(test_truncated_refused), cmocka_unit_test(test_ranges),
        cmocka_unit_test(test_framing),          cmocka_unit_test(test_compatibility),
        cmocka_unit_test(test_encode_errors),    cmocka_unit_test(test_points_round_trip),
        cmocka_unit_test(test_points_refused),   cmocka_unit_test(test_points_host_job),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
