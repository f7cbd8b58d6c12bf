/* libFuzzer target: the number and quantity parser (host/units.h) and the
 * JSON string writer (host/json.h). Accepted numbers are finite; a quantity
 * is the number times one of its kind's factors; JSON output of any bytes is
 * a valid JSON string in valid UTF-8. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz.h"
#include "json.h"
#include "units.h"

/* Strict UTF-8 (no overlong forms, surrogates, > U+10FFFF) and JSON string
 * syntax: quotes, escapes, no raw control bytes. */
static int json_string_ok(const unsigned char *s, size_t n)
{
    if (n < 2 || s[0] != '"' || s[n - 1] != '"') return 0;
    for (size_t i = 1; i + 1 < n;) {
        const unsigned c = s[i];
        if (c == '"' || c < 0x20) return 0;
        if (c == '\\') {
            const unsigned e = s[i + 1];
            if (e == 'u') {
                for (int k = 2; k < 6; ++k) {
                    const unsigned h = i + (size_t)k < n ? s[i + (size_t)k] : 0;
                    if (!((h >= '0' && h <= '9') || (h >= 'a' && h <= 'f') || (h >= 'A' && h <= 'F'))) return 0;
                }
                i += 6;
            } else if (strchr("\"\\/bfnrt", (int)e) && e) {
                i += 2;
            } else {
                return 0;
            }
            continue;
        }
        int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
        if (!len || (len == 2 && c < 0xC2) || i + (size_t)len >= n) return 0;
        unsigned cp = len == 1 ? c : (c & (0x7Fu >> len));
        for (int k = 1; k < len; ++k) {
            if ((s[i + (size_t)k] & 0xC0) != 0x80) return 0;
            cp = (cp << 6) | (s[i + (size_t)k] & 0x3Fu);
        }
        if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF))
            return 0;
        i += (size_t)len;
    }
    return 1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n > 512) return 0;
    char *t = fuzz_text(data, n);
    double v, q;
    if (wt_parse_number(t, &v) == WT_NUM_OK) FUZZ_ASSERT(isfinite(v));
    for (int k = 0; k < WT_Q_KIND_COUNT; ++k) {
        const int r = wt_parse_quantity(t, (wt_qty)k, 1.0, &q);
        FUZZ_ASSERT(r == WT_NUM_OK || r == WT_NUM_JUNK || r == WT_NUM_RANGE || r == WT_NUM_UNIT);
        if (r == WT_NUM_OK) FUZZ_ASSERT(isfinite(q));
        char why[300];
        wt_qty_why(r, t, (wt_qty)k, why, sizeof why);
    }
    /* JSON: the bytes up to the first NUL, as a string */
    char buf[4096];
    FILE *f = fmemopen(buf, sizeof buf, "w");
    if (f) {
        jw_t w;
        jw_init(&w, f);
        jw_str(&w, t);
        const long len = ftell(f);
        fclose(f);
        if (len > 0 && (size_t)len < sizeof buf) FUZZ_ASSERT(json_string_ok((const unsigned char *)buf, (size_t)len));
    }
    free(t);
    return 0;
}
