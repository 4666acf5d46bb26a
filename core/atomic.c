/* Atomic output files (include/matfit/atomic.h). */
#define _GNU_SOURCE
#include "matfit/atomic.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int mf_atomic_open(mf_atomic *a, const char *path, mf_error *err)
{
    memset(a, 0, sizeof *a);
    size_t n = strlen(path);
    a->path = strdup(path);
    a->tmp = malloc(n + 16);
    if (!a->path || !a->tmp) {
        mf_atomic_abort(a);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    snprintf(a->tmp, n + 16, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(a->tmp);
    if (fd < 0) {
        int e = errno;
        free(a->tmp);
        a->tmp = NULL;
        mf_atomic_abort(a);
        return mf_fail(err, MF_EIO, "%s: cannot create: %s", path,
                       strerror(e));
    }
    /* the mode a plain create would give (0666 less the umask), or the
     * mode of the file it replaces: mkstemp's 0600 is for the temporary
     * name only */
    struct stat st;
    mode_t mode;
    if (stat(path, &st) == 0)
        mode = st.st_mode & 07777;
    else {
        mode_t um = umask(0);
        umask(um);
        mode = 0666 & ~um;
    }
    if (fchmod(fd, mode) != 0) {
        int e = errno;
        close(fd);
        mf_atomic_abort(a);
        return mf_fail(err, MF_EIO, "%s: cannot set its mode: %s", path, strerror(e));
    }
    a->fp = fdopen(fd, "w");
    if (!a->fp) {
        close(fd);
        mf_atomic_abort(a);
        int e = errno;
        return mf_fail(err, MF_EIO, "%s: cannot open for writing: %s", path, strerror(e));
    }
    return MF_OK;
}

int mf_atomic_commit(mf_atomic *a, mf_error *err)
{
    int bad = 0;
    if (fflush(a->fp) != 0 || ferror(a->fp) || fsync(fileno(a->fp)) != 0)
        bad = errno ? errno : EIO;
    if (fclose(a->fp) != 0 && !bad)
        bad = errno ? errno : EIO;
    a->fp = NULL;
    if (!bad && rename(a->tmp, a->path) != 0)
        bad = errno;
    if (bad) {
        int rc = mf_fail(err, MF_EIO, "%s: cannot write: %s", a->path,
                         strerror(bad));
        mf_atomic_abort(a);
        return rc;
    }
    free(a->tmp);
    free(a->path);
    a->tmp = a->path = NULL;
    return MF_OK;
}

void mf_atomic_abort(mf_atomic *a)
{
    if (a->fp)
        fclose(a->fp);
    if (a->tmp)
        unlink(a->tmp);
    free(a->tmp);
    free(a->path);
    memset(a, 0, sizeof *a);
}
