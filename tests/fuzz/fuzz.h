/* Shared by the libFuzzer targets of tests/fuzz (see tests/fuzz/tests.mk). */
#ifndef WT_FUZZ_H
#define WT_FUZZ_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A property of the code under test: abort (a crash libFuzzer reports and
 * saves) when it does not hold. */
#define FUZZ_ASSERT(c)                                                                       \
    do {                                                                                     \
        if (!(c)) {                                                                          \
            fprintf(stderr, "%s:%d: property failed: %s\n", __FILE__, __LINE__, #c);         \
            abort();                                                                         \
        }                                                                                    \
    } while (0)

/* The input as a NUL-terminated string (malloc'd; free it). */
static inline char *fuzz_text(const uint8_t *d, size_t n)
{
    char *t = (char *)malloc(n + 1);
    if (!t) abort();
    if (n) memcpy(t, d, n);
    t[n] = '\0';
    return t;
}

#endif
