#include "json.h"

#include <math.h>

void jw_init(jw_t *w, FILE *f)
{
    w->f = f;
    w->depth = 0;
    w->first[0] = 1;
    w->after_key = 0;
}

static void sep(jw_t *w)
{
    if (w->after_key) {
        w->after_key = 0;
        return;
    }
    if (!w->first[w->depth]) fputc(',', w->f);
    w->first[w->depth] = 0;
}

static void open(jw_t *w, int c)
{
    sep(w);
    fputc(c, w->f);
    if (w->depth < 32) ++w->depth;
    w->first[w->depth] = 1;
    w->close[w->depth] = c == '{' ? '}' : ']';
}

void jw_obj(jw_t *w) { open(w, '{'); }
void jw_arr(jw_t *w) { open(w, '['); }

void jw_end(jw_t *w)
{
    if (w->depth == 0) return;
    fputc(w->close[w->depth], w->f);
    --w->depth;
}

/* Length of the well-formed UTF-8 sequence at s (RFC 3629: no overlong
 * forms, no surrogates, <= U+10FFFF), or 0 if s does not start one. */
static int utf8_len(const unsigned char *s)
{
    const unsigned c = s[0];
    int n;
    unsigned lo = 0x80, hi = 0xBF; /* the range of the second byte */
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;      /* overlong */
        else if (c == 0xED) hi = 0x9F; /* surrogates */
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;      /* overlong */
        else if (c == 0xF4) hi = 0x8F; /* > U+10FFFF */
    } else return 0;
    if (s[1] < lo || s[1] > hi) return 0;
    for (int i = 2; i < n; ++i)
        if (s[i] < 0x80 || s[i] > 0xBF) return 0;
    return n;
}

static void putstr(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; p && *p; ++p) {
        const unsigned char ch = *p;
        switch (ch) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        default:
            if (ch < 0x20 || ch == 0x7F) {
                fprintf(f, "\\u%04x", ch);
            } else if (ch < 0x80) {
                fputc(ch, f);
            } else {
                const int n = utf8_len(p);
                if (n) { /* well-formed: as is */
                    fwrite(p, 1, (size_t)n, f);
                    p += n - 1;
                } else { /* a byte that is not UTF-8: its Latin-1 reading, escaped */
                    fprintf(f, "\\u%04x", ch);
                }
            }
        }
    }
    fputc('"', f);
}

void jw_key(jw_t *w, const char *k)
{
    sep(w);
    putstr(w->f, k);
    fputc(':', w->f);
    w->after_key = 1;
}

void jw_num(jw_t *w, double v)
{
    sep(w);
    if (isfinite(v)) fprintf(w->f, "%.17g", v);
    else fputs("null", w->f);
}

void jw_int(jw_t *w, long long v)
{
    sep(w);
    fprintf(w->f, "%lld", v);
}

void jw_bool(jw_t *w, int v)
{
    sep(w);
    fputs(v ? "true" : "false", w->f);
}

void jw_null(jw_t *w)
{
    sep(w);
    fputs("null", w->f);
}

void jw_str(jw_t *w, const char *s)
{
    sep(w);
    putstr(w->f, s);
}

void jw_num_arr(jw_t *w, const double *v, int n)
{
    jw_arr(w);
    for (int i = 0; i < n; ++i) jw_num(w, v[i]);
    jw_end(w);
}

void jw_finish(jw_t *w)
{
    fputc('\n', w->f);
    fflush(w->f);
}
