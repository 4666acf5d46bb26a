/* The parameter file's update lock: an exclusive advisory flock on the
 * directory that holds it, taken while the file is read, updated and
 * renamed into place.  Concurrent writers — the batch's parallel fits, or
 * two CI jobs adding to one file — then serialise instead of each writing
 * back a copy that lacks the other's quantities.  The directory, not the
 * file, is locked because the file is replaced by rename.  In the library,
 * so that a C or Python read-modify-write is serialised with the CLI's. */
#define _DEFAULT_SOURCE
#include "matfit/params.h"
#include "matfit/atomic.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

int mf_params_lock(const char *path)
{
    char dir[4096];
    mf_path_dir(path, dir, sizeof dir);
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return -1; /* the write itself will say what is wrong */
    while (flock(fd, LOCK_EX) != 0) {
        if (errno == EINTR)
            continue;
        close(fd);
        return -1;
    }
    return fd;
}

void mf_params_unlock(int fd)
{
    if (fd >= 0) {
        flock(fd, LOCK_UN);
        close(fd);
    }
}
