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

static void putstr(FILE *f, const char *s)
{
    fputc('"', f);
    for (; s && *s; ++s) {
        const unsigned char ch = (unsigned char)*s;
        switch (ch) {
        case '"': fputs("\\\"", f); break;
        case '\\': fputs("\\\\", f); break;
        case '\n': fputs("\\n", f); break;
        case '\r': fputs("\\r", f); break;
        case '\t': fputs("\\t", f); break;
        default:
            if (ch < 0x20) fprintf(f, "\\u%04x", ch);
            else fputc(ch, f);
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
