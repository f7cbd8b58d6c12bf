/* runrec.c — see runrec.h. */
#include "runrec.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

static int create(FILE **f, const char *path, const char magic[8], uint32_t rec_size, int n, double period_s)
{
    if (!f || !path) return -EINVAL;
    FILE *fp = fopen(path, "wb");
    if (!fp) return -errno;
    /* both headers have the same layout */
    wt_ctlrec_hdr h;
    memset(&h, 0, sizeof h);
    memcpy(h.magic, magic, 8);
    h.rec_size = rec_size;
    h.n = (uint32_t)n;
    h.period_s = period_s;
    if (fwrite(&h, sizeof h, 1, fp) != 1) {
        const int e = errno ? -errno : -EIO;
        fclose(fp);
        return e;
    }
    *f = fp;
    return 0;
}

int wt_ctlrec_create(FILE **f, const char *path, int n, double period_s)
{
    return create(f, path, "WTCTLRC1", (uint32_t)sizeof(wt_ctlrec), n, period_s);
}

int wt_truth_create(FILE **f, const char *path, int n, double period_s)
{
    return create(f, path, "WTTRUTH1", (uint32_t)sizeof(wt_truth_rec), n, period_s);
}

static int load(const char *path, const char magic[8], size_t rec_size, wt_ctlrec_hdr *h, void **v, size_t *count)
{
    *v = NULL;
    *count = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp) return -errno;
    if (fread(h, sizeof *h, 1, fp) != 1 || memcmp(h->magic, magic, 8) != 0 || h->rec_size != rec_size) {
        fclose(fp);
        return -EPROTO;
    }
    size_t cap = 4096, n = 0;
    unsigned char *buf = malloc(cap * rec_size);
    if (!buf) { fclose(fp); return -ENOMEM; }
    for (;;) {
        if (n == cap) {
            unsigned char *nb = realloc(buf, 2 * cap * rec_size);
            if (!nb) { free(buf); fclose(fp); return -ENOMEM; }
            buf = nb;
            cap *= 2;
        }
        const size_t got = fread(buf + n * rec_size, rec_size, cap - n, fp);
        n += got;
        if (got == 0) break;
    }
    const int err = ferror(fp);
    fclose(fp);
    if (err) { free(buf); return -EIO; }
    *v = buf;
    *count = n; /* a record cut off by a kill is dropped */
    return 0;
}

int wt_ctlrec_load(const char *path, wt_ctlrec_hdr *h, wt_ctlrec **v, size_t *count)
{
    void *p;
    const int rc = load(path, "WTCTLRC1", sizeof(wt_ctlrec), h, &p, count);
    *v = p;
    return rc;
}

int wt_truth_load(const char *path, wt_truth_hdr *h, wt_truth_rec **v, size_t *count)
{
    void *p;
    wt_ctlrec_hdr hh;
    const int rc = load(path, "WTTRUTH1", sizeof(wt_truth_rec), &hh, &p, count);
    memcpy(h, &hh, sizeof *h);
    *v = p;
    return rc;
}

int wt_kv_load(const char *path, wt_kv *kv)
{
    memset(kv, 0, sizeof *kv);
    FILE *fp = fopen(path, "r");
    if (!fp) return -errno;
    char line[256];
    while (fgets(line, sizeof line, fp) && kv->n < WT_KV_MAX) {
        char k[48], v[80];
        if (sscanf(line, "%47s %79s", k, v) != 2) continue;
        memcpy(kv->key[kv->n], k, sizeof k);
        memcpy(kv->val[kv->n], v, sizeof v);
        ++kv->n;
    }
    fclose(fp);
    return 0;
}

const char *wt_kv_str(const wt_kv *kv, const char *key)
{
    for (int i = kv->n - 1; i >= 0; --i)
        if (!strcmp(kv->key[i], key)) return kv->val[i];
    return NULL;
}

double wt_kv_num(const wt_kv *kv, const char *key, double def)
{
    const char *s = wt_kv_str(kv, key);
    if (!s) return def;
    char *end;
    const double x = strtod(s, &end);
    return end != s && *end == '\0' ? x : def;
}
