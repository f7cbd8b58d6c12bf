/*
 * kvlist.h — `key=value` word lists as the option specs write them
 * (`--workpiece "offset=0,0.002,0 bow=0.002"`, `--sensor "laser rate=200"`):
 * words split on blanks, each `key=value` with a non-empty key and value.
 * Host only; used by host/wpspec.c and host/sensorspec.c.
 */
#ifndef WT_HOST_KVLIST_H
#define WT_HOST_KVLIST_H

#include <stddef.h>

/* The next word of *s (advanced past it): 1 with the word in word[], 0 at
 * the end, -1 if it is longer than cap − 1 (word[] holds its start). */
int wt_kv_word(const char **s, char *word, size_t cap);

/* Split word at its first '=' into key and value (in place): 0, or -1 if
 * it is not key=value (no '=', empty key or empty value). */
int wt_kv_split(char *word, char **key, char **val);

/* Index of key in the NULL-terminated list names, -1 if absent; and the
 * list as one blank-separated line (for "known: …" messages). */
int wt_kv_find(const char *key, const char *const *names);
void wt_kv_names(const char *const *names, char *buf, size_t cap);

#endif
