/* Atomic output files (include/matfit/atomic.h). */
#define _GNU_SOURCE
#include "matfit/atomic.h"

#include <dirent.h>
#include <assert.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int mf_atomic_open(mf_atomic *a, const char *path, mf_error *err)
{
    memset(a, 0, sizeof *a);
    const char *orig = path;
    /* a symbolic link is written through: the temporary file beside its
     * target and renamed over the target, so the link stays a link (a
     * rename over the link itself would replace it with a regular file
     * and leave the target as it was) */
    struct stat ls;
    char *target = NULL;
    if (lstat(path, &ls) == 0 && S_ISLNK(ls.st_mode)) {
        target = realpath(path, NULL);
        if (!target)
            return mf_fail(err, MF_EIO, "%s: a symbolic link to nothing (%s); expected a "
                           "link to a file, or a plain path", path, strerror(errno));
        path = target;
    }
    size_t n = strlen(path);
    a->path = strdup(path);
    free(target);
    /* messages name the file as the caller gave it, which outlives a */
    path = orig;
    a->tmp = malloc(n + 40);
    if (!a->path || !a->tmp) {
        mf_atomic_abort(a);
        return mf_fail(err, MF_ENOMEM, "out of memory");
    }
    /* the temporaries of runs that were killed (kill -9 leaves them) go
     * first; this run's carries its pid for the next one to tell */
    mf_atomic_sweep(a->path);
    snprintf(a->tmp, n + 40, "%s.tmp.%ld.XXXXXX", a->path, (long)getpid());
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

int mf_atomic_commit_all(mf_atomic *a, size_t n, mf_error *err)
{
    /* Everything that can take time or fail first (flush, fsync, close),
     * then the renames back to back: a kill between two renames is the one
     * way to leave outputs of two runs side by side, and POSIX has no
     * rename of several paths at once, so that window is kept to
     * consecutive system calls. */
    size_t bad = n;
    int e = 0;
    for (size_t i = 0; i < n; i++) {
        /* open sets both, commit and abort clear both: an entry without
         * its stream has no temporary file either (skipped) */
        assert(a[i].fp || !a[i].tmp);
        if (!a[i].fp)
            continue;
        errno = 0;
        int fail = fflush(a[i].fp) != 0 || ferror(a[i].fp) || fsync(fileno(a[i].fp)) != 0;
        if (fail && bad == n) {
            bad = i;
            e = errno ? errno : EIO;
        }
        if (fclose(a[i].fp) != 0 && bad == n) {
            bad = i;
            e = errno ? errno : EIO;
        }
        a[i].fp = NULL;
    }
    if (bad < n) {
        int rc = mf_fail(err, MF_EIO, "%s: cannot write: %s", a[bad].path, strerror(e));
        for (size_t i = 0; i < n; i++)
            mf_atomic_abort(&a[i]);
        return rc;
    }
    int rc = MF_OK;
    for (size_t i = 0; i < n; i++) {
        if (!a[i].tmp)
            continue;
        if (rc == MF_OK && rename(a[i].tmp, a[i].path) != 0) {
            rc = mf_fail(err, MF_EIO, "%s: cannot write: %s", a[i].path, strerror(errno));
            mf_atomic_abort(&a[i]);
            continue;
        }
        if (rc != MF_OK) {
            mf_atomic_abort(&a[i]);
            continue;
        }
        free(a[i].tmp);
        free(a[i].path);
        a[i].tmp = a[i].path = NULL;
    }
    return rc;
}

const char *mf_path_dir(const char *path, char *dir, size_t n)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, n, ".");
    else if (slash == path)
        snprintf(dir, n, "/");
    else
        snprintf(dir, n, "%.*s", (int)(slash - path), path);
    return slash ? slash + 1 : path;
}

void mf_atomic_sweep(const char *path)
{
    char dir[4096];
    const char *base = mf_path_dir(path, dir, sizeof dir);
    DIR *d = opendir(dir);
    if (!d)
        return;
    size_t bl = strlen(base);
    struct dirent *e;
    while ((e = readdir(d))) {
        const char *nm = e->d_name;
        if (strncmp(nm, base, bl) != 0 || strncmp(nm + bl, ".tmp.", 5) != 0)
            continue;
        char *end;
        long pid = strtol(nm + bl + 5, &end, 10);
        if (end == nm + bl + 5 || *end != '.' || pid <= 0)
            continue; /* not one of ours (or of an older matfit's naming) */
        if (kill((pid_t)pid, 0) == 0 || errno != ESRCH)
            continue; /* its run is alive (or not ours to tell) */
        char p[4400];
        snprintf(p, sizeof p, "%s/%s", dir, nm);
        unlink(p);
    }
    closedir(d);
}
