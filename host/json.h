/*
 * json.h — a small streaming JSON writer for the command line's --json output.
 *
 * Commas and nesting are tracked for you (depth <= 32). Numbers: finite values
 * print with %.17g (round-trip exact for double), non-finite values print as
 * null (JSON has no NaN). Strings are escaped per RFC 8259, and the output is
 * always valid JSON in UTF-8: well-formed UTF-8 passes as is, control bytes
 * and DEL as \u00XX, and a byte that is not part of well-formed UTF-8 (a
 * Latin-1 file name, a truncated sequence, an overlong form, a surrogate) as
 * \u00XX of its value — its Latin-1 reading, so nothing is dropped.
 *
 *   jw_t w; jw_init(&w, stdout);
 *   jw_obj(&w); jw_key(&w, "q"); jw_arr(&w); jw_num(&w, 1.5); jw_end(&w); jw_end(&w);
 *   jw_finish(&w);   // newline
 */
#ifndef WT_HOST_JSON_H
#define WT_HOST_JSON_H

#include <stdio.h>

typedef struct {
    FILE *f;
    int depth;
    unsigned char first[33]; /* no element written yet at this depth */
    char close[33];          /* closing bracket of the container at this depth */
    unsigned char after_key;
} jw_t;

void jw_init(jw_t *w, FILE *f);
void jw_obj(jw_t *w);
void jw_arr(jw_t *w);
void jw_end(jw_t *w);
void jw_key(jw_t *w, const char *k);
void jw_num(jw_t *w, double v);
void jw_int(jw_t *w, long long v);
void jw_bool(jw_t *w, int v);
void jw_null(jw_t *w);
void jw_str(jw_t *w, const char *s);
void jw_num_arr(jw_t *w, const double *v, int n);
void jw_finish(jw_t *w);

#endif
