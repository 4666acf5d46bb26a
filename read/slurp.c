/* A whole input file in memory (include/matfit/slurp.h). */
#include "matfit/slurp.h"
#include "matfit/bigalloc.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int mf_slurp_changed(const char *path, size_t was, size_t read, mf_error *err)
{
    return mf_fail(err, MF_EIO, "%s: changed while it was read (%zu bytes when opened, "
                   "%zu read): expected a file that is complete; read it again once "
                   "the instrument has finished writing it", path, was, read);
}

/* fp to its end, refused once past max bytes (SIZE_MAX: no bound). */
static int slurp_bounded(FILE *fp, const char *path, size_t size_hint, size_t max, char **buf,
                         size_t *len, mf_error *err)
{
    *buf = NULL; /* on any failure too */
    /* one byte beyond a known size, so the end is seen without a regrow */
    size_t cap = size_hint ? size_hint + 1 : 65536, n = 0;
    char *b = mf_big_realloc(NULL, cap);
    if (!b)
        return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
    for (;;) {
        if (n == cap) {
            char *g = mf_big_realloc(b, 2 * cap);
            if (!g) {
                free(b);
                return mf_fail(err, MF_ENOMEM, "%s: out of memory", path);
            }
            b = g;
            cap *= 2;
        }
        size_t got = fread(b + n, 1, cap - n, fp);
        n += got;
        if (n > max) {
            free(b);
            return mf_fail(err, MF_EINPUT, "%s: more than the limit of %zu bytes (--max-bytes "
                           "or MATFIT_MAX_BYTES raises it)", path, max);
        }
        if (got == 0)
            break;
    }
    if (ferror(fp)) {
        free(b);
        return mf_fail(err, MF_EIO, "%s: read error: %s", path, strerror(errno));
    }
    /* a regular file read to another size than it had: it changed under
     * the reader (an instrument rewriting its export): no partial read */
    if (size_hint && n != size_hint) {
        free(b);
        return mf_slurp_changed(path, size_hint, n, err);
    }
    b[n] = '\0'; /* n < cap: the loop grows the buffer before each read */
    *buf = b;
    *len = n;
    return MF_OK;
}

int mf_slurp(FILE *fp, const char *path, size_t size_hint, char **buf, size_t *len,
             mf_error *err)
{
    return slurp_bounded(fp, path, size_hint, SIZE_MAX, buf, len, err);
}

size_t mf_slurp_limit(size_t max_bytes, size_t dflt)
{
    if (max_bytes)
        return max_bytes;
    const char *e = getenv("MATFIT_MAX_BYTES");
    char *end;
    unsigned long long v = e ? strtoull(e, &end, 10) : 0;
    return e && *e && !*end && v ? (size_t)v : dflt;
}

int mf_path_is_stdin(const char *path) { return path && strcmp(path, "-") == 0; }

int mf_slurp_stdin(size_t max, char **buf, size_t *len, mf_error *err)
{
    return slurp_bounded(stdin, MF_STDIN_NAME, 0, max, buf, len, err);
}

int mf_slurp_path(const char *path, size_t max_bytes, char **buf, size_t *len, mf_error *err)
{
    *buf = NULL; /* on any failure too */
    size_t max = mf_slurp_limit(max_bytes, MF_JSON_MAX_BYTES);
    if (mf_path_is_stdin(path))
        return mf_slurp_stdin(max, buf, len, err);
    struct stat st;
    if (stat(path, &st) != 0)
        return mf_fail(err, MF_EIO, "%s: cannot open: %s", path, strerror(errno));
    if (S_ISDIR(st.st_mode))
        return mf_fail(err, MF_EIO, "%s: is a folder; expected a file", path);
    if (!S_ISREG(st.st_mode))
        return mf_fail(err, MF_EIO, "%s: is not a regular file (a FIFO, a socket or a "
                       "device); expected a file", path);
    if ((unsigned long long)st.st_size > (unsigned long long)max)
        return mf_fail(err, MF_EINPUT, "%s: %lld bytes, above the limit of %zu (MATFIT_MAX_BYTES=N "
                       "raises it)", path, (long long)st.st_size, max);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return mf_fail(err, MF_EIO, "%s: cannot open: %s", path, strerror(errno));
    /* the path may have been replaced between stat and open */
    struct stat fs;
    if (fstat(fileno(fp), &fs) != 0 || !S_ISREG(fs.st_mode) ||
        (unsigned long long)fs.st_size > (unsigned long long)max) {
        fclose(fp);
        return mf_fail(err, MF_EIO, "%s: changed as it was opened; expected a regular file "
                       "of at most %zu bytes", path, max);
    }
    int rc = mf_slurp(fp, path, (size_t)fs.st_size, buf, len, err);
    fclose(fp);
    return rc;
}
