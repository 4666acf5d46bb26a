/* matfit — atomic output files: written to a temporary file beside the
 * target, then renamed over it, so a failure never leaves a half-written
 * file behind. */
#ifndef MATFIT_ATOMIC_H
#define MATFIT_ATOMIC_H

#include <stdio.h>
#include "matfit/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mf_atomic {
    FILE *fp;
    char *path;
    char *tmp;
} mf_atomic;

/* Opens a temporary file beside path for a->fp (the caller's a); commit
 * renames it over path, abort removes it; on error nothing is created. */
int mf_atomic_open(mf_atomic *a, const char *path, mf_error *err);
/* Flushes, syncs and renames; on failure removes the temporary file. */
int mf_atomic_commit(mf_atomic *a, mf_error *err);
/* Discards the temporary file. */
void mf_atomic_abort(mf_atomic *a);
/* The folder of path into dir (n bytes): "." for a bare name, "/" for a
 * file in the root; returns the name within it (a pointer into path). */
const char *mf_path_dir(const char *path, char *dir, size_t n);
/* Removes the temporary files beside path that runs killed before their
 * commit left behind (path.tmp.PID.*, PID no longer running); what is
 * not such a file is never touched. */
void mf_atomic_sweep(const char *path);
/* Commits n files together: every one flushed, synced and closed first,
 * then renamed back to back (a failure before the first rename commits
 * none and removes every temporary file; one at a rename commits none
 * after it); entries whose fp is NULL are skipped.  A kill -9 between two
 * renames is the one way to leave two runs' outputs side by side: POSIX
 * renames one path at a time, so the window is kept to consecutive system
 * calls.  MF_OK, or MF_EIO with err naming the file that failed. */
int mf_atomic_commit_all(mf_atomic *a, size_t n, mf_error *err);

#ifdef __cplusplus
}
#endif

#endif
