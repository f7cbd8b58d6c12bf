/* kvlist.c — key=value word lists (kvlist.h). */
#include "kvlist.h"

#include <ctype.h>
#include <string.h>

int wt_kv_word(const char **s, char *word, size_t cap)
{
    const char *p = *s;
    while (*p && isspace((unsigned char)*p)) ++p;
    if (!*p) { *s = p; return 0; }
    const char *b = p;
    while (*p && !isspace((unsigned char)*p)) ++p;
    const size_t len = (size_t)(p - b);
    *s = p;
    const size_t n = len < cap ? len : cap - 1;
    memcpy(word, b, n);
    word[n] = '\0';
    return len < cap ? 1 : -1;
}

int wt_kv_split(char *word, char **key, char **val)
{
    char *eq = strchr(word, '=');
    if (!eq || eq == word || !eq[1]) return -1;
    *eq = '\0';
    *key = word;
    *val = eq + 1;
    return 0;
}

int wt_kv_find(const char *key, const char *const *names)
{
    for (int i = 0; names[i]; ++i)
        if (!strcmp(key, names[i])) return i;
    return -1;
}

void wt_kv_names(const char *const *names, char *buf, size_t cap)
{
    if (!cap) return;
    buf[0] = '\0';
    for (int i = 0; names[i]; ++i) {
        if (i) strncat(buf, " ", cap - strlen(buf) - 1);
        strncat(buf, names[i], cap - strlen(buf) - 1);
    }
}
