/* codec_probe.h — the generated table (can/gen_can_db.py --probe) that lets
 * tests/can/codec_probe.c pack/unpack any message of the DBC from/to raw
 * values in DBC signal order. Test code only. */
#ifndef CODEC_PROBE_H
#define CODEC_PROBE_H

#include <stddef.h>
#include <stdint.h>
#include "wt_can_db.h"

#define PROBE_MAX_SIGNALS 24 /* JobDataFD: 4 + 20 byte signals */

typedef struct {
    const char *name;  /* DBC message name; NULL ends the table */
    int db_index;      /* into wt_can_db_msgs */
    int n;             /* signals */
    const char *sig[PROBE_MAX_SIGNALS];
    int64_t raw_lo[PROBE_MAX_SIGNALS], raw_hi[PROBE_MAX_SIGNALS]; /* representable raw range */
    const wt_cansig *desc[PROBE_MAX_SIGNALS]; /* NULL for Crc/Alive */
    int (*pack)(const int64_t *v, uint8_t *out, size_t size);
    int (*unpack)(const uint8_t *in, size_t size, int64_t *v);
} probe_msg;

extern const probe_msg probe_msgs[];

#endif
