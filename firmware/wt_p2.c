#include "wt_p2.h"

#include <math.h>

void wt_p2_init(wt_p2 *s, float p)
{
    if (!(p > 0.0f && p < 1.0f)) p = p <= 0.0f ? 0.01f : 0.99f;
    s->p = p;
    s->count = 0;
    s->rejected = 0;
    for (int i = 0; i < 5; ++i) {
        s->q[i] = 0.0f;
        s->n[i] = (float)(i + 1);
    }
    s->np[0] = 1.0f;
    s->np[1] = 1.0f + 2.0f * p;
    s->np[2] = 1.0f + 4.0f * p;
    s->np[3] = 3.0f + 2.0f * p;
    s->np[4] = 5.0f;
    s->dn[0] = 0.0f;
    s->dn[1] = p / 2.0f;
    s->dn[2] = p;
    s->dn[3] = (1.0f + p) / 2.0f;
    s->dn[4] = 1.0f;
}

static float parabolic(const wt_p2 *s, int i, float d)
{
    const float *q = s->q, *n = s->n;
    return q[i] + d / (n[i + 1] - n[i - 1]) *
                      ((n[i] - n[i - 1] + d) * (q[i + 1] - q[i]) / (n[i + 1] - n[i]) +
                       (n[i + 1] - n[i] - d) * (q[i] - q[i - 1]) / (n[i] - n[i - 1]));
}

void wt_p2_add(wt_p2 *s, float x)
{
    if (!isfinite(x)) {
        ++s->rejected;
        return;
    }
    if (s->count < 5) {
        /* insertion into the sorted first five */
        int i = (int)s->count;
        while (i > 0 && s->q[i - 1] > x) {
            s->q[i] = s->q[i - 1];
            --i;
        }
        s->q[i] = x;
        ++s->count;
        return;
    }
    int k;
    if (x < s->q[0]) {
        s->q[0] = x;
        k = 0;
    } else if (x >= s->q[4]) {
        s->q[4] = x;
        k = 3;
    } else {
        k = 0;
        while (k < 3 && x >= s->q[k + 1]) ++k;
    }
    for (int i = k + 1; i < 5; ++i) s->n[i] += 1.0f;
    for (int i = 0; i < 5; ++i) s->np[i] += s->dn[i];
    for (int i = 1; i <= 3; ++i) {
        const float d = s->np[i] - s->n[i];
        if ((d >= 1.0f && s->n[i + 1] - s->n[i] > 1.0f) || (d <= -1.0f && s->n[i - 1] - s->n[i] < -1.0f)) {
            const float ds = d >= 0.0f ? 1.0f : -1.0f;
            float qn = parabolic(s, i, ds);
            if (!(s->q[i - 1] < qn && qn < s->q[i + 1])) {
                const int j = i + (int)ds;
                qn = s->q[i] + ds * (s->q[j] - s->q[i]) / (s->n[j] - s->n[i]);
            }
            s->q[i] = qn;
            s->n[i] += ds;
        }
    }
    if (s->count < UINT32_MAX) ++s->count;
}

float wt_p2_get(const wt_p2 *s)
{
    if (s->count == 0) return 0.0f;
    if (s->count < 5) {
        /* nearest rank: ceil(p·count), 1-based */
        int r = (int)ceilf(s->p * (float)s->count);
        if (r < 1) r = 1;
        return s->q[r - 1];
    }
    return s->q[2];
}
