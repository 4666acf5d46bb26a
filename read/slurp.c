/* A whole input file in memory (include/matfit/slurp.h). */
#include "matfit/slurp.h"

#include <stdlib.h>

int mf_slurp(FILE *fp, const char *path, size_t size_hint, char **buf, size_t *len,
             mf_error *err)
{
    /* one byte beyond a known size, so the end is seen without a regrow */
    size_t cap = size_hint ? size_hint + 1 : 65536, n = 0;
    char *b = malloc(cap);
    if (!b)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    for (;;) {
        if (n == cap) {
            char *g = realloc(b, 2 * cap);
            if (!g) {
                free(b);
                return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
            }
            b = g;
            cap *= 2;
        }
        size_t got = fread(b + n, 1, cap - n, fp);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(fp)) {
        free(b);
        return mf_fail(err, MF_EIO, "%s: read error", path);
    }
    *buf = b;
    *len = n;
    return MF_OK;
}
